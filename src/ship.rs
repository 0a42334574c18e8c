//! The validated ship: every value of the ship file in SI units (m, kg, s, rad, N), defaults
//! filled in, ranges checked. Nothing after this module sees degrees, knots or tonnes.
//!
//! OWNER NOTE (skeleton): the types below are the contract other modules build on. The
//! conversion `Ship::from_file` and `load` are to be implemented in this module.

use std::path::Path;

use serde::Serialize;

use crate::Result;
use crate::criteria::Criterion;
use crate::shipfile::ShipFile;

/// A ship, validated and in SI units.
#[derive(Debug, Clone, Serialize)]
pub struct Ship {
    /// Name from the file.
    pub name: String,
    /// Hull and loading condition.
    pub hull: Hull,
    /// Bilge keels, if the ship has them.
    pub bilge_keel: Option<BilgeKeel>,
    /// The righting lever as given: a table to fit or a polynomial.
    pub gz: GzInput,
    /// Overrides of the estimated roll coefficients.
    pub roll: RollOverrides,
    /// Wave heights and wave period.
    pub waves: Waves,
    /// The IMO minimum ship's criteria and the survivability reference.
    pub imo: ImoSettings,
    /// The safe-basin grid and integration settings.
    pub basin: BasinSettings,
}

/// Hull dimensions and loading condition (SI).
#[derive(Debug, Clone, Serialize)]
pub struct Hull {
    /// Length between perpendiculars, m.
    pub lpp: f64,
    /// Moulded breadth, m.
    pub breadth: f64,
    /// Depth, m.
    pub depth: f64,
    /// Mean draught, m.
    pub draft: f64,
    /// Block coefficient CB.
    pub block_coefficient: f64,
    /// Midship coefficient CM, if given.
    pub midship_coefficient: Option<f64>,
    /// Length over all, m (information only).
    pub loa: Option<f64>,
    /// Waterline length, m (default lpp).
    pub lwl: f64,
    /// Displacement mass, kg (default rho * CB * Lpp * B * d).
    pub displacement: f64,
    /// Water density, kg/m^3 (default 1025).
    pub water_density: f64,
    /// Ship speed, m/s (0 = dead ship).
    pub speed: f64,
    /// Centre of gravity above keel, m.
    pub kg: f64,
    /// Initial metacentric height GM (free-surface corrected), m.
    pub gm: f64,
    /// Flooding angle, rad, if given (caps the area criteria).
    pub flooding_angle: Option<f64>,
}

/// Bilge keel proportions in Ikeda's sense.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BilgeKeel {
    /// bBK / B.
    pub breadth_ratio: f64,
    /// lBK / Lpp.
    pub length_ratio: f64,
}

/// The righting lever as the file gives it.
#[derive(Debug, Clone, Serialize)]
pub enum GzInput {
    /// A table to be fitted by an odd polynomial of `fit_degree`.
    Table {
        /// Heel angles, rad, strictly increasing, starting at or above 0.
        heel: Vec<f64>,
        /// Righting levers, m.
        gz: Vec<f64>,
        /// Odd degree of the fit (default 5).
        fit_degree: usize,
    },
    /// Odd coefficients c1, c3, c5, ... (GZ in m, heel in rad).
    Polynomial(Vec<f64>),
}

/// `[roll]` overrides (SI). `None` means "estimate it".
#[derive(Debug, Clone, Serialize)]
pub struct RollOverrides {
    /// Virtual radius of gyration k' (rigid + added), m.
    pub radius_of_gyration: Option<f64>,
    /// Total roll inertia I44 + A44, kg m^2 (wins over `radius_of_gyration`).
    pub inertia: Option<f64>,
    /// B1, N m s/rad.
    pub linear_damping: Option<f64>,
    /// B2, N m s^2/rad^2.
    pub quadratic_damping: Option<f64>,
    /// Reference roll amplitude for the Ikeda two-amplitude split, rad (default 10 deg).
    pub damping_amplitude: f64,
}

/// `[waves]` (SI).
#[derive(Debug, Clone, Serialize)]
pub struct Waves {
    /// Wave heights H, m, non-negative and strictly increasing.
    pub heights: Vec<f64>,
    /// Wave period, s; `None` = the real ship's natural roll period.
    pub period: Option<f64>,
    /// Heading, rad (pi/2 = beam seas).
    pub heading: f64,
    /// Override: M0 = this * H, N m per m of wave height.
    pub excitation_per_height: Option<f64>,
}

/// What the survivability percentages are measured against (method.md section 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reference {
    /// The IMO minimum ship in calm water (the paper's reading).
    Calm,
    /// The IMO minimum ship in the same waves.
    SameWaves,
}

/// `[imo]`.
#[derive(Debug, Clone, Serialize)]
pub struct ImoSettings {
    /// Criteria that define the IMO minimum polynomial (default area_0_30, area_0_40).
    pub criteria: Vec<Criterion>,
    /// Survivability reference.
    pub reference: Reference,
}

/// `[basin]` (SI).
#[derive(Debug, Clone, Serialize)]
pub struct BasinSettings {
    /// Cells along roll and along roll rate.
    pub grid: [usize; 2],
    /// Initial roll range, rad.
    pub roll_range: [f64; 2],
    /// Initial roll-rate range, rad/s.
    pub rate_range: [f64; 2],
    /// Simulated time, s.
    pub duration: f64,
    /// RK4 time step, s.
    pub time_step: f64,
}

impl Ship {
    /// Validate a parsed ship file and convert it to SI. `origin` names the file in messages.
    pub fn from_file(_file: ShipFile, _origin: &str) -> Result<Ship> {
        unimplemented!("skeleton")
    }
}

/// Read, parse and validate a ship file.
pub fn load(_path: &Path) -> Result<Ship> {
    unimplemented!("skeleton")
}

/// stub
pub fn read_text(_path: &Path) -> Result<String> {
    unimplemented!("skeleton")
}
/// stub
pub fn from_table(_table: toml::Table, _origin: &str) -> Result<Ship> {
    unimplemented!("skeleton")
}
