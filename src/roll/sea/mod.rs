//! Irregular seas (docs/method.md, "Irregular seas and heading"): wave spectra normalised to
//! their significant height ([`spectrum`]), random-phase synthesis of wave trains from a seed
//! ([`synthesis`]) and the linear spectral prediction of roll that every simulation is
//! compared with ([`linear`]). Pure numerics on plain numbers: the roll model turns wave
//! components into roll-moment components, the basin engine integrates them.

pub mod linear;
pub mod spectrum;
pub mod synthesis;
