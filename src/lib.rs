//! capsize: how much wave does this ship survive?
//!
//! The library behind the `capsize` command. Its folders follow the data, one way only:
//!
//! | layer | module | owns |
//! |---|---|---|
//! | vocabulary | [`error`], [`rulebook`], [`monitor`], [`numbers`] | errors, IMO criterion ids, progress/cancellation, how numbers are written |
//! | ship input | [`ship`] | the ship file as written, overrides, the validated ship in SI |
//! | stability rules | [`stability`] | GZ fits, the IMO minimum ship, the IS Code criteria check |
//! | roll model | [`roll`] | inertia, Ikeda damping, wave excitation, irregular seas, the roll equation, the Melnikov onset |
//! | basin engine | [`basin`] | the SIMD/rayon RK4 kernel, grids, the basin cache |
//! | studies | [`study`] | the assessment of one ship, survivability curves, stochastic basins, the limit search, the capsize diagram |
//! | reports | [`report`] | atomic file writes, pictures |
//! | command line | [`cli`] | argument parsing, the commands, progress on a terminal |
//!
//! No module imports from a layer above its own. `src/main.rs` only parses and reports.
//! The method is Hasanudin & Chen (2015), "Modification of the Intact Stability Criteria to
//! Assess the Ship Survivability from Capsizing"; docs/method.md states every formula and
//! convention capsize uses.

pub mod basin;
pub mod cli;
pub mod error;
pub mod hull;
pub mod monitor;
pub mod numbers;
pub mod report;
pub mod roll;
pub mod roots;
pub mod rulebook;
pub mod ship;
pub mod stability;
pub mod study;

pub use error::{Error, Result};

/// Gravitational acceleration used everywhere (m/s^2): the value of the IMO code and the Ikeda
/// regressions (docs/method.md, "Units and constants").
pub const G: f64 = 9.81;

/// Limiting steepness of a regular deep-water wave, H / lambda: 1/7 (Michell 1893 gives 0.142).
/// The one value of every breaking height capsize prints (`study::limit::breaking_height`) and
/// the limit of every wave a ship file or a flag gives.
pub const BREAKING_STEEPNESS: f64 = 1.0 / 7.0;

/// Program version recorded in every summary.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
