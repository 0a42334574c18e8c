//! Roll damping by the simplified Ikeda method (Kawahara, Maekawa & Ikeda 2012), following
//! `../shared/reference/ikeda-simplified.md`: friction, wave, eddy, bilge keel, and hull lift
//! with forward speed; validity ranges checked per parameter.
//!
//! OWNER NOTE (skeleton): the signatures below are the contract; bodies to be implemented.

use serde::Serialize;

/// Hull data the regression needs (SI).
#[derive(Debug, Clone, Serialize)]
pub struct IkedaHull {
    /// Lpp, m.
    pub lpp: f64,
    /// B, m.
    pub breadth: f64,
    /// d, m.
    pub draft: f64,
    /// CB.
    pub block_coefficient: f64,
    /// CM.
    pub midship_coefficient: f64,
    /// OG, m, from the waterline *down* to G: OG = d - KG.
    pub og: f64,
    /// Bilge keels as (lBK/Lpp, bBK/B), if any.
    pub bilge_keel: Option<(f64, f64)>,
    /// Forward speed, m/s.
    pub speed: f64,
    /// Water density, kg/m^3.
    pub water_density: f64,
    /// Kinematic viscosity, m^2/s (1.14e-6).
    pub kinematic_viscosity: f64,
}

/// One value per damping component.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Components {
    /// Skin friction B_F.
    pub friction: f64,
    /// Wave making B_W.
    pub wave: f64,
    /// Eddy making B_E.
    pub eddy: f64,
    /// Bilge keel B_BK.
    pub bilge_keel: f64,
    /// Hull lift B_L (0 at zero speed).
    pub lift: f64,
}

impl Components {
    /// Sum of all components.
    pub fn total(&self) -> f64 {
        self.friction + self.wave + self.eddy + self.bilge_keel + self.lift
    }
}

/// A validity-range finding.
#[derive(Debug, Clone, Serialize)]
pub struct RangeWarning {
    /// Parameter name, e.g. "B/d".
    pub parameter: String,
    /// Its value.
    pub value: f64,
    /// Valid range [lo, hi].
    pub range: [f64; 2],
    /// What was done: "clamped to 4.5" or "extrapolated".
    pub action: String,
}

/// The damping at one roll amplitude and frequency.
#[derive(Debug, Clone, Serialize)]
pub struct IkedaDamping {
    /// Roll amplitude, rad.
    pub roll_amplitude: f64,
    /// Roll frequency, rad/s.
    pub frequency: f64,
    /// omega^ = omega sqrt(B / 2g).
    pub frequency_hat: f64,
    /// Nondimensional B44^ components.
    pub nondimensional: Components,
    /// Dimensional equivalent linear B44 components, N m s/rad.
    pub dimensional: Components,
    /// Findings outside the regression's validity ranges.
    pub warnings: Vec<RangeWarning>,
}

/// Equivalent linear roll damping at amplitude `roll_amplitude` (rad) and frequency `omega` (rad/s).
pub fn damping(_hull: &IkedaHull, _roll_amplitude: f64, _omega: f64) -> IkedaDamping {
    unimplemented!("skeleton")
}

/// B1/B2 from two amplitudes (lead's stub; implemented on the ikeda branch).
#[derive(Debug, Clone, Serialize)]
pub struct DampingSplit {
    /// B1, N m s/rad.
    pub b1: f64,
    /// B2, N m s^2/rad^2.
    pub b2: f64,
    /// At half the amplitude.
    pub at_half: IkedaDamping,
    /// At the amplitude.
    pub at_full: IkedaDamping,
    /// Note.
    pub note: String,
}

/// Two-amplitude split (stub).
pub fn split(_hull: &IkedaHull, _amplitude: f64, _omega: f64) -> DampingSplit {
    unimplemented!("skeleton")
}

/// B_eq = B1 + 8/(3 pi) omega phi_a B2.
pub fn equivalent_linear(b1: f64, b2: f64, omega: f64, amplitude: f64) -> f64 {
    b1 + 8.0 / (3.0 * std::f64::consts::PI) * omega * amplitude * b2
}
