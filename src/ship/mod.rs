//! The validated ship: every value of the ship file in SI units (m, kg, s, rad, N), defaults
//! filled in, ranges checked. Nothing after this module sees degrees, knots or tonnes.
//!
//! Validation happens once, here: every float is checked finite, every range of docs/ship-file.md
//! is enforced, and each message starts with the file name and names the key path, the bad
//! value and what would be valid. Conversions: deg -> rad, t -> kg, t/m^3 -> kg/m^3,
//! kn -> m/s.

pub mod cross_curves;
pub mod file;
pub mod flags;
pub mod load;
pub mod plausibility;

pub use load::{Conditions, Loaded, Overrides, load};

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::rulebook::Criterion;
use crate::{Error, Result, input_err};
use cross_curves::{CrossCurves, Hydrostatics};
use file::{
    BasinFile, GzFile, Heights, HullFile, ImoFile, RollFile, ShipFile, WavesFile, WindFile,
};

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
    /// The KG the `gz` lever belongs to, m (`gz.reference_kg_m`, default `hull.kg_m`). When the
    /// loading condition's KG differs, GZ(phi) becomes GZ(phi) - (KG - this) sin(phi).
    #[serde(rename = "gz_reference_kg_m")]
    pub gz_reference_kg: f64,
    /// The cross curves the lever came from, if the file gave `[cross_curves]`.
    pub cross_curves: Option<CrossCurves>,
    /// Overrides of the estimated roll coefficients.
    pub roll: RollOverrides,
    /// Wave heights and wave period.
    pub waves: Waves,
    /// The IMO minimum ship's criteria and the survivability reference.
    pub imo: ImoSettings,
    /// The safe-basin grid and integration settings.
    pub basin: BasinSettings,
    /// Plausibility warnings ([`plausibility`]): each names the key and the likely cause.
    #[serde(skip)]
    pub warnings: Vec<String>,
    /// Windage for the weather criterion and the steady wind heel, if the file gives it.
    pub wind: Option<Wind>,
    /// Impossible inputs were accepted as warnings by `--allow-implausible` (recorded with every
    /// verdict; written only when set).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub allow_implausible: bool,
}

/// `[wind]` (SI): the steady beam wind of IS Code 2008 A 2.3.2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Wind {
    /// Wind pressure P, Pa (default 504).
    #[serde(rename = "pressure_pa")]
    pub pressure: f64,
    /// Projected lateral area A above the waterline, m^2.
    #[serde(rename = "lateral_area_m2")]
    pub lateral_area: f64,
    /// Z: centre of A to the centre of the underwater lateral area, m.
    #[serde(rename = "lever_m")]
    pub lever: f64,
    /// Height of the centre of A above the baseline when the file gave it instead of Z
    /// (then Z = this - d/2), m.
    #[serde(rename = "centroid_height_m")]
    pub centroid_height: Option<f64>,
}

/// Bilge form, for the factor k of the weather criterion (IS Code 2008 A 2.3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bilge {
    /// Round bilge (the default).
    Round,
    /// Sharp (hard-chine) bilge: k = 0.7.
    Sharp,
}

impl Bilge {
    /// `"round"` or `"sharp"`.
    pub fn id(self) -> &'static str {
        match self {
            Bilge::Round => "round",
            Bilge::Sharp => "sharp",
        }
    }
}

/// Whether the roll equation carries a steady wind heeling moment (`waves.wind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WindMode {
    /// No wind moment (the default).
    None,
    /// The constant heeling moment W lw1 on the right side of the roll equation.
    Steady,
}

/// Hull dimensions and loading condition (SI).
#[derive(Debug, Clone, Serialize)]
pub struct Hull {
    /// Length between perpendiculars, m.
    #[serde(rename = "lpp_m")]
    pub lpp: f64,
    /// Moulded breadth, m.
    #[serde(rename = "breadth_m")]
    pub breadth: f64,
    /// Depth, m.
    #[serde(rename = "depth_m")]
    pub depth: f64,
    /// Mean draught, m.
    #[serde(rename = "draft_m")]
    pub draft: f64,
    /// Block coefficient CB.
    pub block_coefficient: f64,
    /// Midship coefficient CM, if given.
    pub midship_coefficient: Option<f64>,
    /// Length over all, m (information only).
    #[serde(rename = "loa_m")]
    pub loa: Option<f64>,
    /// Waterline length, m (default lpp).
    #[serde(rename = "lwl_m")]
    pub lwl: f64,
    /// Displacement mass, kg (default rho * CB * Lpp * B * d).
    #[serde(rename = "displacement_kg")]
    pub displacement: f64,
    /// Water density, kg/m^3 (default 1025).
    #[serde(rename = "water_density_kg_m3")]
    pub water_density: f64,
    /// Ship speed, m/s (0 = dead ship).
    #[serde(rename = "speed_m_s")]
    pub speed: f64,
    /// Centre of gravity above keel, m.
    #[serde(rename = "kg_m")]
    pub kg: f64,
    /// Initial metacentric height GM (free-surface corrected), m.
    #[serde(rename = "gm_m")]
    pub gm: f64,
    /// Flooding angle, rad, if given (caps the area criteria).
    #[serde(rename = "flooding_angle_rad")]
    pub flooding_angle: Option<f64>,
    /// Free-surface correction FSM / displacement, m (a virtual rise of G; cross curves only).
    #[serde(rename = "free_surface_correction_m")]
    pub free_surface_correction: f64,
    /// KM from the hydrostatics, m (cross curves only).
    #[serde(rename = "km_m")]
    pub km: Option<f64>,
    /// Bilge form (default round).
    pub bilge: Bilge,
    /// Deck-edge immersion angle, rad, if given.
    #[serde(rename = "deck_edge_angle_rad")]
    pub deck_edge_angle: Option<f64>,
}

/// Bilge keel proportions in Ikeda's sense.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BilgeKeel {
    /// bBK / B.
    pub breadth_ratio: f64,
    /// lBK / Lpp.
    pub length_ratio: f64,
    /// Total area Ak of the weather criterion, m^2, if given (`bilge_keel.area_m2`).
    #[serde(rename = "area_m2")]
    pub area: Option<f64>,
}

impl BilgeKeel {
    /// Ak, m^2: as given, or two keels of lBK x bBK (2 lBK bBK).
    pub fn area(&self, lpp: f64, breadth: f64) -> f64 {
        self.area
            .unwrap_or(2.0 * (self.length_ratio * lpp) * (self.breadth_ratio * breadth))
    }
}

/// The righting lever as the file gives it. Serialised without a Rust enum tag: a `source`
/// string (`"table"` or `"polynomial"`) beside the fields of that source.
#[derive(Debug, Clone)]
pub enum GzInput {
    /// A table to be fitted by an odd polynomial of `fit_degree`.
    Table {
        /// Heel angles, rad, strictly increasing, starting at or above 0 (`heel_rad`).
        heel: Vec<f64>,
        /// Righting levers, m (`gz_m`).
        gz: Vec<f64>,
        /// Odd degree of the fit (default 5).
        fit_degree: usize,
    },
    /// Odd coefficients c1, c3, c5, ... (GZ in m, heel in rad; `coefficients`).
    Polynomial(Vec<f64>),
}

impl Serialize for GzInput {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        match self {
            GzInput::Table {
                heel,
                gz,
                fit_degree,
            } => {
                let mut m = s.serialize_struct("GzInput", 4)?;
                m.serialize_field("source", "table")?;
                m.serialize_field("heel_rad", heel)?;
                m.serialize_field("gz_m", gz)?;
                m.serialize_field("fit_degree", fit_degree)?;
                m.end()
            }
            GzInput::Polynomial(c) => {
                let mut m = s.serialize_struct("GzInput", 2)?;
                m.serialize_field("source", "polynomial")?;
                m.serialize_field("coefficients", c)?;
                m.end()
            }
        }
    }
}

/// `[roll]` overrides (SI). `None` means "estimate it".
#[derive(Debug, Clone, Serialize)]
pub struct RollOverrides {
    /// Virtual radius of gyration k' (rigid + added), m.
    #[serde(rename = "radius_of_gyration_m")]
    pub radius_of_gyration: Option<f64>,
    /// Total roll inertia I44 + A44, kg m^2 (wins over `radius_of_gyration`).
    #[serde(rename = "inertia_kg_m2")]
    pub inertia: Option<f64>,
    /// B1, N m s/rad.
    #[serde(rename = "linear_damping_n_m_s_rad")]
    pub linear_damping: Option<f64>,
    /// B2, N m s^2/rad^2.
    #[serde(rename = "quadratic_damping_n_m_s2_rad2")]
    pub quadratic_damping: Option<f64>,
    /// Reference roll amplitude for the Ikeda two-amplitude split, rad (default 10 deg).
    #[serde(rename = "damping_amplitude_rad")]
    pub damping_amplitude: f64,
    /// Whether `roll.damping_amplitude_deg` was given: then B1, B2 come from the two-amplitude
    /// split at it; otherwise from the least-squares fit up to 0.8 phi_v.
    pub damping_amplitude_given: bool,
    /// Measured natural roll period at the lever's reference KG, s: I = W GM (T / 2 pi)^2.
    #[serde(rename = "natural_period_s")]
    pub natural_period: Option<f64>,
    /// Measured damping ratio zeta: B1 = 2 zeta I omega_n.
    pub damping_ratio: Option<f64>,
    /// Roll-back angle phi1 of the weather criterion from a model test, rad.
    #[serde(rename = "roll_back_angle_rad")]
    pub roll_back_angle: Option<f64>,
}

/// `[waves]` (SI).
#[derive(Debug, Clone, Serialize)]
pub struct Waves {
    /// Wave heights H, m, non-negative and strictly increasing.
    #[serde(rename = "heights_m")]
    pub heights: Vec<f64>,
    /// Wave period, s; `None` = the real ship's natural roll period.
    #[serde(rename = "period_s")]
    pub period: Option<f64>,
    /// Heading, rad (pi/2 = beam seas).
    #[serde(rename = "heading_rad")]
    pub heading: f64,
    /// Override: M0 = this * H, N m per m of wave height.
    #[serde(rename = "excitation_per_height_n_m_per_m")]
    pub excitation_per_height: Option<f64>,
    /// Regular waves or an irregular sea (then the heights are significant heights Hs).
    pub spectrum: SeaSpectrum,
    /// Spectral peak period T_p, s; `None` = the real ship's natural roll period.
    #[serde(rename = "peak_period_s")]
    pub peak_period: Option<f64>,
    /// Wave trains per significant height.
    pub realisations: usize,
    /// Seed of the wave trains.
    pub seed: u64,
    /// Wave components per train.
    pub components: usize,
    /// Steady wind heeling moment in the roll equation.
    pub wind: WindMode,
}

/// `waves.spectrum`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SeaSpectrum {
    /// Regular waves of height H and period `waves.period_s` (the paper's case).
    Regular,
    /// JONSWAP with peak enhancement `gamma`.
    Jonswap {
        /// `waves.gamma`.
        gamma: f64,
    },
    /// ITTC two-parameter (Pierson-Moskowitz family).
    PiersonMoskowitz,
}

impl SeaSpectrum {
    /// Whether the sea is irregular.
    pub fn is_irregular(&self) -> bool {
        !matches!(self, SeaSpectrum::Regular)
    }
}

/// Default JONSWAP peak enhancement (Hasselmann et al. 1973, mean North Sea value).
pub const DEFAULT_GAMMA: f64 = 3.3;
/// Default wave trains per significant height.
pub const DEFAULT_REALISATIONS: usize = 20;
/// Default seed of the wave trains.
pub const DEFAULT_SEED: u64 = 1;
/// Default wave components per train (random frequencies inside equal bins never repeat, so a
/// few hundred suffice).
pub const DEFAULT_COMPONENTS: usize = 200;
/// Most realisations or components accepted.
pub const MAX_SEA_COUNT: i64 = 100_000;

/// What the survivability percentages are measured against (docs/method.md section 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
    #[serde(rename = "roll_range_rad")]
    pub roll_range: Range,
    /// Initial roll-rate range, rad/s.
    #[serde(rename = "rate_range_rad_s")]
    pub rate_range: Range,
    /// Simulated time, s.
    #[serde(rename = "duration_s")]
    pub duration: f64,
    /// RK4 time step, s.
    #[serde(rename = "time_step_s")]
    pub time_step: f64,
    /// Where a basin cell is lost (`basin.capsize_angle`).
    pub capsize_angle: CapsizeAngle,
}

/// `basin.capsize_angle`: the roll angle past which a basin cell counts as lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CapsizeAngle {
    /// The angle of vanishing stability phi_v of each ship's GZ curve (Hasanudin & Chen 2015):
    /// past it the righting lever is negative and the ship capsizes.
    #[default]
    Vanishing,
    /// The flooding angle `hull.flooding_angle_deg` where it is below phi_v: past it water
    /// enters the hull, which the roll model does not follow, so the cell counts as lost.
    Flooding,
}

/// A basin window along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Range {
    /// [low, high] as given.
    Fixed([f64; 2]),
    /// Sized from the ships' capsize angles and natural frequencies when the roll model is
    /// known (docs/method.md, "Safe basin"): serialised as "auto".
    #[serde(serialize_with = "auto_word")]
    Auto,
}

fn auto_word<S: serde::Serializer>(s: S) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_str("auto")
}

/// Default wind pressure of the weather criterion, Pa (IS Code 2008 A 2.3.2: 504 Pa, i.e.
/// 1/2 rho_air Cm U^2 at 26 m/s).
pub const DEFAULT_WIND_PRESSURE_PA: f64 = 504.0;
/// Default sea-water density, t/m^3 (docs/method.md, preamble).
pub const DEFAULT_WATER_DENSITY_T_M3: f64 = 1.025;
/// Default reference amplitude of the Ikeda two-amplitude split, deg (docs/method.md 3.2).
pub const DEFAULT_DAMPING_AMPLITUDE_DEG: f64 = 10.0;
/// Default odd degree of the GZ table fit (docs/method.md 2.1).
pub const DEFAULT_FIT_DEGREE: usize = 5;
/// Default wave heights, m: `{ start = 0, stop = 2.5, step = 0.25 }` (11 heights).
pub const DEFAULT_HEIGHTS_M: (f64, f64, f64) = (0.0, 2.5, 0.25);
/// Default basin grid, paper section 4: 200 x 200.
pub const DEFAULT_GRID: [usize; 2] = [200, 200];
/// Default initial roll range, rad (paper).
pub const DEFAULT_ROLL_RANGE: [f64; 2] = [-2.0, 2.0];
/// Default initial roll-rate range, rad/s (paper).
pub const DEFAULT_RATE_RANGE: [f64; 2] = [-2.0, 2.0];
/// Default simulated time, s (paper).
pub const DEFAULT_DURATION: f64 = 2000.0;
/// Default RK4 step, s.
pub const DEFAULT_TIME_STEP: f64 = 0.05;
/// Largest basin grid accepted, cells: beyond this the masks alone need gigabytes.
pub const MAX_GRID_CELLS: u128 = 100_000_000;
/// Largest number of wave heights a range may expand to (guards against a tiny `step`).
pub const MAX_HEIGHTS: usize = 10_000;
/// Knot in m/s (1852 m per hour).
pub const KNOT: f64 = 1852.0 / 3600.0;
/// Memory per basin cell used to size the refusal message, bytes (mask + work arrays).
const BYTES_PER_CELL: f64 = 9.0;

impl Ship {
    /// Validate a parsed ship file and convert it to SI. `origin` names the file in messages.
    pub fn from_file(file: ShipFile, origin: &str) -> Result<Ship> {
        let c = Check { origin };
        let cross = match (&file.gz, &file.cross_curves) {
            (Some(_), Some(_)) => {
                return Err(c.err(
                    "gz",
                    "and `[cross_curves]` both give the righting lever; give one of them",
                ));
            }
            (None, None) => {
                return Err(c.err(
                    "gz",
                    "is missing: give the righting lever as `[gz]` (a table or a polynomial) or as `[cross_curves]` (KN by displacement)",
                ));
            }
            (_, Some(x)) => Some(cross_curves::validate(&c, x)?),
            (Some(_), None) => None,
        };
        let (hull, hydro) = hull(&c, &file.hull, cross.as_ref())?;
        let bilge_keel = match &file.bilge_keel {
            None => None,
            Some(bk) => {
                let breadth_ratio = c.non_negative("bilge_keel.breadth_ratio", bk.breadth_ratio)?;
                let length_ratio = c.non_negative("bilge_keel.length_ratio", bk.length_ratio)?;
                if length_ratio > 1.0 {
                    return Err(c.err(
                        "bilge_keel.length_ratio",
                        format_args!("must be at most 1 (lBK / Lpp); found {length_ratio}"),
                    ));
                }
                // A keel of zero breadth or zero length is no keel; `None` keeps the damping
                // model free of a degenerate bilge-keel term (and makes `sweep` over 0 honest).
                let area = c.opt_non_negative("bilge_keel.area_m2", bk.area_m2)?;
                (breadth_ratio > 0.0 && length_ratio > 0.0).then_some(BilgeKeel {
                    breadth_ratio,
                    length_ratio,
                    area,
                })
            }
        };
        let (gz, gz_reference_kg) = match (&file.gz, hydro, &cross) {
            (Some(g), _, _) => (
                gz(&c, g)?,
                g.reference_kg_m
                    .map(|v| c.finite("gz.reference_kg_m", v))
                    .transpose()?
                    .unwrap_or(hull.kg),
            ),
            // KN is the lever about the keel: GZ = KN - (KG + FSM / displacement) sin(phi),
            // the same correction as a table given at KG_ref = -FSM / displacement.
            (None, Some(h), Some(x)) => (
                GzInput::Table {
                    heel: x.heel.clone(),
                    gz: h.kn,
                    fit_degree: x.fit_degree,
                },
                -hull.free_surface_correction,
            ),
            (None, _, _) => unreachable!("`[gz]` or `[cross_curves]` was checked above"),
        };
        let wind = wind(&c, file.wind.as_ref(), hull.draft)?;
        let waves = waves(&c, file.waves.as_ref())?;
        if waves.wind == WindMode::Steady && wind.is_none() {
            return Err(c.err(
                "waves.wind",
                "= \"steady\" needs a `[wind]` table (`wind.lateral_area_m2` and `wind.lever_m` or `wind.centroid_height_m`); found none",
            ));
        }
        check_label(origin, "name", &file.name)?;
        let basin_settings = basin(&c, file.basin.as_ref(), hull.flooding_angle)?;
        let mut ship = Ship {
            name: file.name,
            hull,
            bilge_keel,
            gz,
            gz_reference_kg,
            cross_curves: cross,
            roll: roll(&c, file.roll.as_ref())?,
            waves,
            imo: imo(&c, file.imo.as_ref())?,
            basin: basin_settings,
            warnings: Vec::new(),
            allow_implausible: false,
            wind,
        };
        let found = plausibility::findings(&ship);
        if !found.impossible.is_empty() && !file.allow_implausible {
            return Err(input_err!(
                "{origin}: impossible input: {}; if these values are really meant, pass `--allow-implausible` (it is recorded with every verdict)",
                found.impossible.join("; ")
            ));
        }
        ship.allow_implausible = file.allow_implausible;
        ship.warnings = found
            .impossible
            .into_iter()
            .map(|w| format!("{w} (accepted with `--allow-implausible`)"))
            .chain(found.suspect)
            .collect();
        Ok(ship)
    }
}

impl Ship {
    /// KG - KG_ref, m: how far the loading condition's centre of gravity lies above the one the
    /// `[gz]` lever was given for (docs/method.md section 7).
    pub fn kg_shift(&self) -> f64 {
        self.hull.kg - self.gz_reference_kg
    }
}

/// Parse and validate ship-file text. `origin` names the file in messages; syntax and type
/// errors carry the line and column.
pub fn parse_str(text: &str, origin: &str) -> Result<Ship> {
    Ship::from_file(file::parse_ship_file(text, origin)?, origin)
}

/// Validate a raw TOML table (as edited by `sweep` or CLI overrides).
pub fn from_table(table: toml::Table, origin: &str) -> Result<Ship> {
    Ship::from_file(file::ship_file_from_table(table, origin)?, origin)
}

/// Read a ship file as UTF-8 text. A missing file, a directory or invalid UTF-8 are input
/// errors naming the path; other failures (permissions, device errors) are I/O errors.
pub fn read_text(path: &Path) -> Result<String> {
    let shown = path.display();
    if path.is_dir() {
        return Err(input_err!("{shown}: is a directory, not a ship file"));
    }
    let file = std::fs::File::open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => input_err!("{shown}: ship file not found"),
        _ => Error::io("cannot read", path, e),
    })?;
    let mut bytes = Vec::new();
    use std::io::Read;
    file.take(MAX_SHIP_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io("cannot read", path, e))?;
    if bytes.len() as u64 > MAX_SHIP_FILE_BYTES {
        return Err(input_err!(
            "{shown}: larger than {} MiB, which no ship file is; give the ship's TOML file",
            MAX_SHIP_FILE_BYTES >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        input_err!(
            "{shown}: ship file is not valid UTF-8 (first bad byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

/// Longest name of a ship or a loading condition, bytes: it is printed on the terminal, in
/// every picture and in the report, and a condition's names its output folder.
pub const MAX_LABEL_BYTES: usize = 200;

/// A ship or condition name: at most [`MAX_LABEL_BYTES`] and no control characters (a raw
/// escape sequence in `name` reached the terminal and the HTML report; a 1 MB name held up the
/// rendering, and with it an interrupt, for seconds).
pub fn check_label(origin: &str, key: &str, text: &str) -> Result<()> {
    let shown: String = text.chars().take(40).flat_map(char::escape_debug).collect();
    if text.len() > MAX_LABEL_BYTES {
        return Err(input_err!(
            "{origin}: `{key}` is {} bytes long (\"{shown}...\"); give at most {MAX_LABEL_BYTES} bytes",
            text.len()
        ));
    }
    if let Some(ch) = text.chars().find(|c| c.is_control()) {
        return Err(input_err!(
            "{origin}: `{key}` contains the control character U+{:04X} (\"{shown}\"); names are printed on terminals and in the report, so give printable text only",
            ch as u32
        ));
    }
    Ok(())
}

/// Largest ship file read, bytes: a real ship file is a few kB (a long cross-curve table tens of
/// kB); anything far larger is not one (a device, a log file given by mistake).
pub const MAX_SHIP_FILE_BYTES: u64 = 4 << 20;

/// Message builder: every message starts with the origin and names the key path.
struct Check<'a> {
    origin: &'a str,
}

impl Check<'_> {
    fn err(&self, key: &str, what: impl std::fmt::Display) -> Error {
        input_err!("{}: `{key}` {what}", self.origin)
    }

    fn finite(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(key, format_args!("must be a finite number; found {v}")))
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64> {
        if self.finite(key, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format_args!("must be positive; found {v}")))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<f64> {
        if self.finite(key, v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format_args!("must be zero or positive; found {v}")))
        }
    }

    /// `v` in `(lo, hi]`.
    fn in_open_closed(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
        if self.finite(key, v)? > lo && v <= hi {
            Ok(v)
        } else {
            Err(self.err(key, format_args!("must be in ({lo}, {hi}]; found {v}")))
        }
    }

    fn opt_positive(&self, key: &str, v: Option<f64>) -> Result<Option<f64>> {
        v.map(|v| self.positive(key, v)).transpose()
    }

    fn opt_non_negative(&self, key: &str, v: Option<f64>) -> Result<Option<f64>> {
        v.map(|v| self.non_negative(key, v)).transpose()
    }

    /// Every element finite, naming the element's index.
    fn finite_list(&self, key: &str, values: &[f64]) -> Result<()> {
        for (i, &v) in values.iter().enumerate() {
            self.finite(&format!("{key}[{i}]"), v)?;
        }
        Ok(())
    }

    /// Strictly increasing, in the style "found 30 after 35".
    fn increasing(&self, key: &str, values: &[f64]) -> Result<()> {
        for w in values.windows(2) {
            if w[1] <= w[0] {
                return Err(self.err(
                    key,
                    format_args!("must be strictly increasing; found {} after {}", w[1], w[0]),
                ));
            }
        }
        Ok(())
    }

    /// `[lo, hi]` with both finite and lo < hi.
    fn range(&self, key: &str, r: &[f64]) -> Result<[f64; 2]> {
        let &[lo, hi] = r else {
            return Err(self.err(
                key,
                format_args!("must be [low, high]; found {} values", r.len()),
            ));
        };
        let r = [lo, hi];
        self.finite_list(key, &r)?;
        if r[0] < r[1] {
            Ok(r)
        } else {
            Err(self.err(
                key,
                format_args!(
                    "must be [low, high] with low < high; found [{}, {}]",
                    r[0], r[1]
                ),
            ))
        }
    }
}

/// `hull.KEY` is required (without `[cross_curves]`), in serde's words so that the message
/// reads like the other missing keys.
fn required(c: &Check, key: &str, v: Option<f64>) -> Result<f64> {
    v.ok_or_else(|| input_err!("{}: missing field `{key}` in `hull`", c.origin))
}

/// The hull and loading condition; with cross curves also the hydrostatics at the condition's
/// displacement (from `hull.displacement_t`, or `hull.draft_m` read backwards).
fn hull(
    c: &Check,
    h: &HullFile,
    cross: Option<&CrossCurves>,
) -> Result<(Hull, Option<Hydrostatics>)> {
    let lpp = c.positive("hull.lpp_m", h.lpp_m)?;
    let breadth = c.positive("hull.breadth_m", h.breadth_m)?;
    let depth = c.positive("hull.depth_m", h.depth_m)?;
    let rho_t = c
        .opt_positive("hull.water_density_t_m3", h.water_density_t_m3)?
        .unwrap_or(DEFAULT_WATER_DENSITY_T_M3);
    let kg = c.positive("hull.kg_m", h.kg_m)?;
    let Some(cross) = cross else {
        if let Some(v) = h.free_surface_moment_t_m {
            return Err(c.err(
                "hull.free_surface_moment_t_m",
                format_args!(
                    "applies to `[cross_curves]` files; with a `[gz]` table give the free-surface corrected `hull.gm_m` and GZ; found {v}"
                ),
            ));
        }
        let draft = c.positive("hull.draft_m", required(c, "draft_m", h.draft_m)?)?;
        let cb = c.in_open_closed(
            "hull.block_coefficient",
            required(c, "block_coefficient", h.block_coefficient)?,
            0.0,
            1.0,
        )?;
        let gm = c.positive("hull.gm_m", required(c, "gm_m", h.gm_m)?)?;
        let hull = hull_rest(c, h, [lpp, breadth, depth, draft, cb, rho_t, kg, gm], None)?;
        return Ok((hull, None));
    };
    let (lo, hi) = cross.range();
    let displacement = match (h.displacement_t, h.draft_m) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                "hull.draft_m",
                "and `hull.displacement_t` both fix the condition with `[cross_curves]`; give one of them",
            ));
        }
        (None, None) => {
            return Err(c.err(
                "hull.displacement_t",
                "is missing: with `[cross_curves]` the condition needs `hull.displacement_t` or `hull.draft_m`",
            ));
        }
        (Some(v), None) => c.positive("hull.displacement_t", v)? * 1000.0,
        (None, Some(d)) => {
            let d = c.positive("hull.draft_m", d)?;
            cross.displacement_at_draft(d).ok_or_else(|| {
                c.err(
                    "hull.draft_m",
                    format_args!(
                        "= {d} lies outside the draughts of `cross_curves.draft_m` ({} to {} m)",
                        cross.draft[0],
                        cross.draft[cross.draft.len() - 1]
                    ),
                )
            })?
        }
    };
    let hydro = cross.at(displacement).ok_or_else(|| {
        c.err(
            "hull.displacement_t",
            format_args!(
                "= {} t lies outside `cross_curves.displacement_t` ({} to {} t); the cross curves are not extrapolated",
                displacement / 1000.0,
                lo / 1000.0,
                hi / 1000.0
            ),
        )
    })?;
    if let Some(v) = h.gm_m {
        return Err(c.err(
            "hull.gm_m",
            format_args!(
                "follows from `[cross_curves]` (KM - KG - FSM / displacement = {:.4} m); set `hull.kg_m` instead; found {v}",
                hydro.km - kg - h.free_surface_moment_t_m.unwrap_or(0.0) * 1000.0 / displacement
            ),
        ));
    }
    let fsm = c
        .opt_non_negative("hull.free_surface_moment_t_m", h.free_surface_moment_t_m)?
        .unwrap_or(0.0);
    let fs = fsm * 1000.0 / displacement;
    let gm = hydro.km - kg - fs;
    if gm <= 0.0 || gm.is_nan() {
        return Err(c.err(
            "hull.kg_m",
            format_args!(
                "= {kg} gives GM = KM - KG - FSM / displacement = {:.4} - {kg} - {fs:.4} = {gm:.4} m at {:.1} t; GM must be positive",
                hydro.km,
                displacement / 1000.0
            ),
        ));
    }
    let draft = hydro.draft;
    let cb = match h.block_coefficient {
        Some(v) => c.in_open_closed("hull.block_coefficient", v, 0.0, 1.0)?,
        None => displacement / 1000.0 / (rho_t * lpp * breadth * draft),
    };
    if !(cb > 0.0 && cb <= 1.0) {
        return Err(c.err(
            "cross_curves.draft_m",
            format_args!(
                "gives a block coefficient displacement / (rho Lpp B d) = {cb:.3} at {:.1} t (draught {draft:.3} m); it must be in (0, 1]",
                displacement / 1000.0
            ),
        ));
    }
    let mut file = h.clone();
    file.displacement_t = Some(displacement / 1000.0);
    let mut hull = hull_rest(
        c,
        &file,
        [lpp, breadth, depth, draft, cb, rho_t, kg, gm],
        Some(hydro.km),
    )?;
    hull.free_surface_correction = fs;
    Ok((hull, Some(hydro)))
}

/// The rest of the hull, once the condition's draught, CB and GM are known.
fn hull_rest(
    c: &Check,
    h: &HullFile,
    [lpp, breadth, depth, draft, cb, rho_t, kg, gm]: [f64; 8],
    km: Option<f64>,
) -> Result<Hull> {
    if draft > depth {
        return Err(c.err(
            "hull.draft_m",
            format_args!("must not exceed `hull.depth_m` ({depth}); found {draft}"),
        ));
    }
    let cm = h
        .midship_coefficient
        .map(|v| c.in_open_closed("hull.midship_coefficient", v, 0.0, 1.0))
        .transpose()?;
    let loa = c.opt_positive("hull.loa_m", h.loa_m)?;
    let lwl = c.opt_positive("hull.lwl_m", h.lwl_m)?.unwrap_or(lpp);
    // Default displacement: rho CB Lpp B d (docs/ship-file.md), in t before conversion to kg.
    let displacement_t = match h.displacement_t {
        Some(v) => c.positive("hull.displacement_t", v)?,
        None => rho_t * cb * lpp * breadth * draft,
    };
    let speed_kn = c
        .opt_non_negative("hull.speed_kn", h.speed_kn)?
        .unwrap_or(0.0);
    let flooding_angle = h
        .flooding_angle_deg
        .map(|v| c.in_open_closed("hull.flooding_angle_deg", v, 0.0, 90.0))
        .transpose()?
        .map(f64::to_radians);
    let bilge = match h.bilge.as_deref() {
        None | Some("round") => Bilge::Round,
        Some("sharp") => Bilge::Sharp,
        Some(other) => {
            return Err(c.err(
                "hull.bilge",
                format_args!("must be \"round\" or \"sharp\"; found \"{other}\""),
            ));
        }
    };
    let deck_edge_angle = h
        .deck_edge_angle_deg
        .map(|v| c.in_open_closed("hull.deck_edge_angle_deg", v, 0.0, 90.0))
        .transpose()?
        .map(f64::to_radians);
    Ok(Hull {
        lpp,
        breadth,
        depth,
        draft,
        block_coefficient: cb,
        midship_coefficient: cm,
        loa,
        lwl,
        displacement: displacement_t * 1000.0,
        water_density: rho_t * 1000.0,
        speed: speed_kn * KNOT,
        kg,
        gm,
        flooding_angle,
        free_surface_correction: 0.0,
        km,
        bilge,
        deck_edge_angle,
    })
}

fn wind(c: &Check, w: Option<&WindFile>, draft: f64) -> Result<Option<Wind>> {
    let Some(w) = w else {
        return Ok(None);
    };
    let lateral_area = c.positive("wind.lateral_area_m2", w.lateral_area_m2)?;
    let pressure = c
        .opt_positive("wind.pressure_pa", w.pressure_pa)?
        .unwrap_or(DEFAULT_WIND_PRESSURE_PA);
    let (lever, centroid_height) = match (w.lever_m, w.centroid_height_m) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                "wind",
                "takes `wind.lever_m` or `wind.centroid_height_m`, not both",
            ));
        }
        (None, None) => {
            return Err(c.err(
                "wind",
                "needs `wind.lever_m` (Z, centre of the windage to the centre of the underwater lateral area) or `wind.centroid_height_m` (centre of the windage above the baseline); found neither",
            ));
        }
        (Some(z), None) => (c.positive("wind.lever_m", z)?, None),
        (None, Some(hc)) => {
            let hc = c.finite("wind.centroid_height_m", hc)?;
            if hc <= draft {
                return Err(c.err(
                    "wind.centroid_height_m",
                    format_args!(
                        "must lie above the waterline (`hull.draft_m` = {draft} m): the windage is the area above it; found {hc}"
                    ),
                ));
            }
            (hc - 0.5 * draft, Some(hc))
        }
    };
    Ok(Some(Wind {
        pressure,
        lateral_area,
        lever,
        centroid_height,
    }))
}

fn gz(c: &Check, g: &GzFile) -> Result<GzInput> {
    match (&g.heel_deg, &g.gz_m, &g.polynomial) {
        (None, None, None) => Err(c.err(
            "gz",
            "needs a table (`gz.heel_deg` and `gz.gz_m`) or `gz.polynomial`; found neither",
        )),
        (Some(_), _, Some(_)) | (_, Some(_), Some(_)) => Err(c.err(
            "gz",
            "takes a table (`gz.heel_deg`, `gz.gz_m`) or `gz.polynomial`, not both",
        )),
        (Some(_), None, None) => Err(c.err("gz.gz_m", "is missing; `gz.heel_deg` needs it")),
        (None, Some(_), None) => Err(c.err("gz.heel_deg", "is missing; `gz.gz_m` needs it")),
        (None, None, Some(p)) => {
            if let Some(d) = g.fit_degree {
                return Err(c.err(
                    "gz.fit_degree",
                    format_args!(
                        "applies to a table (`gz.heel_deg`, `gz.gz_m`), not to `gz.polynomial`; \
                         found {d}"
                    ),
                ));
            }
            if p.is_empty() {
                return Err(c.err("gz.polynomial", "must list c1, c3, ...; found []"));
            }
            c.finite_list("gz.polynomial", p)?;
            if p[0] <= 0.0 {
                return Err(c.err(
                    "gz.polynomial",
                    format_args!("must start with c1 = GM > 0; found c1 = {}", p[0]),
                ));
            }
            Ok(GzInput::Polynomial(p.clone()))
        }
        (Some(heel), Some(lever), None) => {
            if heel.len() != lever.len() {
                return Err(c.err(
                    "gz.gz_m",
                    format_args!(
                        "must have as many values as `gz.heel_deg` ({}); found {}",
                        heel.len(),
                        lever.len()
                    ),
                ));
            }
            if heel.len() < 2 {
                return Err(c.err(
                    "gz.heel_deg",
                    format_args!("needs at least 2 points; found {}", heel.len()),
                ));
            }
            c.finite_list("gz.heel_deg", heel)?;
            c.finite_list("gz.gz_m", lever)?;
            if heel[0] < 0.0 {
                return Err(c.err(
                    "gz.heel_deg",
                    format_args!("must start at 0 or above; found {}", heel[0]),
                ));
            }
            c.increasing("gz.heel_deg", heel)?;
            let last = heel[heel.len() - 1];
            if last > 180.0 {
                return Err(c.err(
                    "gz.heel_deg",
                    format_args!("must not exceed 180; found {last}"),
                ));
            }
            let degree = match g.fit_degree {
                None => DEFAULT_FIT_DEGREE,
                Some(d) if (3..=15).contains(&d) && d % 2 == 1 => d as usize,
                Some(d) => {
                    return Err(c.err(
                        "gz.fit_degree",
                        format_args!("must be odd and in 3..=15; found {d}"),
                    ));
                }
            };
            // c1 is pinned to GM (docs/method.md 2.1), so the fit has (degree - 1) / 2 unknowns and
            // the point at 0 (where every odd term vanishes) carries no information.
            let free = (degree - 1) / 2;
            let informative = heel.iter().filter(|&&h| h > 0.0).count();
            if informative < free {
                return Err(c.err(
                    "gz.heel_deg",
                    format_args!(
                        "has {informative} points above 0 deg; a fit of degree {degree} \
                         (`gz.fit_degree`) needs at least {free}"
                    ),
                ));
            }
            Ok(GzInput::Table {
                heel: heel.iter().map(|h| h.to_radians()).collect(),
                gz: lever.clone(),
                fit_degree: degree,
            })
        }
    }
}

fn roll(c: &Check, r: Option<&RollFile>) -> Result<RollOverrides> {
    let Some(r) = r else {
        return Ok(RollOverrides {
            radius_of_gyration: None,
            inertia: None,
            linear_damping: None,
            quadratic_damping: None,
            damping_amplitude: DEFAULT_DAMPING_AMPLITUDE_DEG.to_radians(),
            damping_amplitude_given: false,
            natural_period: None,
            damping_ratio: None,
            roll_back_angle: None,
        });
    };
    let natural_period = c.opt_positive("roll.natural_period_s", r.natural_period_s)?;
    if natural_period.is_some() {
        for (key, given) in [
            ("roll.inertia_kg_m2", r.inertia_kg_m2.is_some()),
            (
                "roll.radius_of_gyration_m",
                r.radius_of_gyration_m.is_some(),
            ),
        ] {
            if given {
                return Err(c.err(
                    "roll.natural_period_s",
                    format_args!("and `{key}` both fix the roll inertia; give one of them"),
                ));
            }
        }
    }
    let damping_ratio = match r.damping_ratio {
        None => None,
        Some(z) if (0.0..1.0).contains(&c.finite("roll.damping_ratio", z)?) => Some(z),
        Some(z) => {
            return Err(c.err(
                "roll.damping_ratio",
                format_args!("must be in [0, 1) (a fraction of critical damping); found {z}"),
            ));
        }
    };
    if damping_ratio.is_some() && r.linear_damping.is_some() {
        return Err(c.err(
            "roll.damping_ratio",
            "and `roll.linear_damping` both fix B1; give one of them",
        ));
    }
    let amplitude_deg = r
        .damping_amplitude_deg
        .map(|v| c.in_open_closed("roll.damping_amplitude_deg", v, 0.0, 90.0))
        .transpose()?
        .unwrap_or(DEFAULT_DAMPING_AMPLITUDE_DEG);
    Ok(RollOverrides {
        radius_of_gyration: c.opt_positive("roll.radius_of_gyration_m", r.radius_of_gyration_m)?,
        inertia: c.opt_positive("roll.inertia_kg_m2", r.inertia_kg_m2)?,
        linear_damping: c.opt_non_negative("roll.linear_damping", r.linear_damping)?,
        quadratic_damping: c.opt_non_negative("roll.quadratic_damping", r.quadratic_damping)?,
        damping_amplitude: amplitude_deg.to_radians(),
        damping_amplitude_given: r.damping_amplitude_deg.is_some(),
        natural_period,
        damping_ratio,
        roll_back_angle: r
            .roll_back_angle_deg
            .map(|v| c.in_open_closed("roll.roll_back_angle_deg", v, 0.0, 90.0))
            .transpose()?
            .map(f64::to_radians),
    })
}

/// Heights `start + i step` up to `stop` included within 1e-9 step (so 0..2.5 step 0.25 gives
/// 11 heights despite rounding).
fn height_range(c: &Check, start: f64, stop: f64, step: f64) -> Result<Vec<f64>> {
    let key = "waves.heights_m";
    c.non_negative(&format!("{key}.start"), start)?;
    c.finite(&format!("{key}.stop"), stop)?;
    c.positive(&format!("{key}.step"), step)?;
    if stop < start {
        return Err(c.err(
            &format!("{key}.stop"),
            format_args!("must be at least `{key}.start` ({start}); found {stop}"),
        ));
    }
    let intervals = ((stop - start) / step + 1e-9).floor();
    if intervals >= MAX_HEIGHTS as f64 {
        return Err(c.err(
            key,
            format_args!(
                "expands to {} heights; at most {MAX_HEIGHTS} are allowed (raise `step`)",
                intervals + 1.0
            ),
        ));
    }
    Ok(expand_range(start, stop, step))
}

/// `start + i step` for i = 0, 1, ... up to `stop` included within 1e-9 step, each rounded to
/// 10 decimals so that a range such as 0:1:0.1 gives 0.3, not 0.30000000000000004. The caller
/// checks step > 0, stop >= start and the count.
pub fn expand_range(start: f64, stop: f64, step: f64) -> Vec<f64> {
    let intervals = ((stop - start) / step + 1e-9).floor().max(0.0) as usize;
    (0..=intervals)
        .map(|i| ((start + i as f64 * step) * 1e10).round() / 1e10)
        .collect()
}

/// Output pictures are named `basin_H{h:.2}m.png` (docs/ship-file.md): two heights that print the
/// same at two decimals would overwrite each other's picture.
fn distinct_picture_names(c: &Check, key: &str, heights: &[f64]) -> Result<()> {
    for w in heights.windows(2) {
        if format!("{:.2}", w[0]) == format!("{:.2}", w[1]) {
            return Err(c.err(
                key,
                format_args!(
                    "has {} and {}, which share the picture name `basin_H{:.2}m.png`; wave heights must differ at the second decimal (0.01 m)",
                    w[0], w[1], w[0]
                ),
            ));
        }
    }
    Ok(())
}

/// Shortest and longest wave period accepted, s: ocean wind seas and swell lie between about
/// 2 and 25 s (the longest swell recorded is near 30 s); a period far outside any sea (1000 s
/// made a "limiting height" of 117 km, issue 23) is an input error, not a result.
pub const WAVE_PERIOD_RANGE_S: [f64; 2] = [1.0, 40.0];

/// A wave period given in the ship file: finite and inside [`WAVE_PERIOD_RANGE_S`].
fn sea_period(c: &Check, key: &str, v: Option<f64>) -> Result<Option<f64>> {
    let [lo, hi] = WAVE_PERIOD_RANGE_S;
    match v {
        None => Ok(None),
        Some(t) if c.finite(key, t)? >= lo && t <= hi => Ok(Some(t)),
        Some(t) => Err(c.err(
            key,
            format_args!(
                "must be between {lo} and {hi} s (the periods of ocean waves, wind sea and swell); found {t}"
            ),
        )),
    }
}

fn waves(c: &Check, w: Option<&WavesFile>) -> Result<Waves> {
    let (s0, s1, ds) = DEFAULT_HEIGHTS_M;
    let heights = match w.and_then(|w| w.heights_m.as_ref()) {
        None => height_range(c, s0, s1, ds)?,
        Some(Heights::Range(r)) => height_range(c, r.start, r.stop, r.step)?,
        Some(Heights::List(list)) => {
            let key = "waves.heights_m";
            if list.is_empty() {
                return Err(c.err(key, "must list at least one wave height; found []"));
            }
            if list.len() > MAX_HEIGHTS {
                return Err(c.err(
                    key,
                    format_args!(
                        "lists {} heights; at most {MAX_HEIGHTS} are allowed",
                        list.len()
                    ),
                ));
            }
            for (i, &h) in list.iter().enumerate() {
                c.non_negative(&format!("{key}[{i}]"), h)?;
            }
            c.increasing(key, list)?;
            list.clone()
        }
    };
    distinct_picture_names(c, "waves.heights_m", &heights)?;
    let Some(w) = w else {
        return Ok(Waves {
            heights,
            period: None,
            heading: std::f64::consts::FRAC_PI_2,
            excitation_per_height: None,
            spectrum: SeaSpectrum::Regular,
            peak_period: None,
            realisations: DEFAULT_REALISATIONS,
            seed: DEFAULT_SEED,
            components: DEFAULT_COMPONENTS,
            wind: WindMode::None,
        });
    };
    let spectrum = match w.spectrum.as_deref() {
        None | Some("regular") => SeaSpectrum::Regular,
        Some("jonswap") => {
            let gamma = w.gamma.unwrap_or(DEFAULT_GAMMA);
            if !(c.finite("waves.gamma", gamma)? >= 1.0 && gamma <= 20.0) {
                return Err(c.err(
                    "waves.gamma",
                    format_args!("must be between 1 and 20 (JONSWAP peak enhancement, 3.3 the mean North Sea value); found {gamma}"),
                ));
            }
            SeaSpectrum::Jonswap { gamma }
        }
        Some("pierson-moskowitz") => SeaSpectrum::PiersonMoskowitz,
        Some(other) => {
            return Err(c.err(
                "waves.spectrum",
                format_args!(
                    "must be \"regular\", \"jonswap\" or \"pierson-moskowitz\"; found \"{other}\""
                ),
            ));
        }
    };
    if let Some(g) = w.gamma
        && !matches!(spectrum, SeaSpectrum::Jonswap { .. })
    {
        return Err(c.err(
            "waves.gamma",
            format_args!("= {g} applies only to `waves.spectrum = \"jonswap\"`; remove it or choose that spectrum"),
        ));
    }
    if spectrum.is_irregular() && w.period_s.is_some() {
        return Err(c.err(
            "waves.period_s",
            "is the period of regular waves; an irregular sea takes `waves.peak_period_s`",
        ));
    }
    if !spectrum.is_irregular() && w.peak_period_s.is_some() {
        return Err(c.err(
            "waves.peak_period_s",
            "applies to an irregular sea (`waves.spectrum = \"jonswap\"` or \"pierson-moskowitz\"); regular waves take `waves.period_s`",
        ));
    }
    let count = |key: &str, v: Option<i64>, default: usize| -> Result<usize> {
        match v {
            None => Ok(default),
            Some(n) if (1..=MAX_SEA_COUNT).contains(&n) => Ok(n as usize),
            Some(n) => Err(c.err(
                key,
                format_args!("must be between 1 and {MAX_SEA_COUNT}; found {n}"),
            )),
        }
    };
    let seed = match w.seed {
        None => DEFAULT_SEED,
        Some(s) if s >= 0 => s as u64,
        Some(s) => {
            return Err(c.err(
                "waves.seed",
                format_args!("must be a whole number >= 0; found {s}"),
            ));
        }
    };
    let heading_deg = match w.heading_deg {
        None => 90.0,
        Some(v) if (0.0..360.0).contains(&c.finite("waves.heading_deg", v)?) => v,
        Some(v) => {
            return Err(c.err(
                "waves.heading_deg",
                format_args!("must be in [0, 360) deg (90 = beam seas); found {v}"),
            ));
        }
    };
    Ok(Waves {
        heights,
        period: sea_period(c, "waves.period_s", w.period_s)?,
        heading: heading_deg.to_radians(),
        excitation_per_height: c
            .opt_non_negative("waves.excitation_per_height", w.excitation_per_height)?,
        spectrum,
        peak_period: sea_period(c, "waves.peak_period_s", w.peak_period_s)?,
        realisations: count("waves.realisations", w.realisations, DEFAULT_REALISATIONS)?,
        seed,
        components: count("waves.components", w.components, DEFAULT_COMPONENTS)?,
        wind: match w.wind.as_deref() {
            None | Some("none") => WindMode::None,
            Some("steady") => WindMode::Steady,
            Some(other) => {
                return Err(c.err(
                    "waves.wind",
                    format_args!("must be \"none\" or \"steady\"; found \"{other}\""),
                ));
            }
        },
    })
}

fn imo(c: &Check, i: Option<&ImoFile>) -> Result<ImoSettings> {
    let criteria = match i.and_then(|i| i.criteria.as_ref()) {
        // Paper eq. (5): the degree-3 curve from the two area criteria.
        None => vec![Criterion::Area0To30, Criterion::Area0To40],
        Some(ids) => {
            let valid = || {
                Criterion::ALL
                    .iter()
                    .map(|k| format!("`{}`", k.id()))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            if ids.is_empty() {
                return Err(c.err(
                    "imo.criteria",
                    format_args!("must name at least one criterion; valid ids: {}", valid()),
                ));
            }
            let mut out = Vec::with_capacity(ids.len());
            for id in ids {
                let Some(k) = Criterion::from_id(id) else {
                    return Err(c.err(
                        "imo.criteria",
                        format_args!("has unknown id `{id}`; valid ids: {}", valid()),
                    ));
                };
                if out.contains(&k) {
                    return Err(c.err("imo.criteria", format_args!("lists `{id}` twice")));
                }
                out.push(k);
            }
            out
        }
    };
    let reference = match i.and_then(|i| i.reference.as_deref()) {
        None | Some("calm") => Reference::Calm,
        Some("same-waves") => Reference::SameWaves,
        Some(other) => {
            return Err(c.err(
                "imo.reference",
                format_args!("must be \"calm\" or \"same-waves\"; found \"{other}\""),
            ));
        }
    };
    Ok(ImoSettings {
        criteria,
        reference,
    })
}

/// Largest |roll| a basin window may reach, rad: a half turn (no ship rolls further).
pub const MAX_ROLL_RAD: f64 = std::f64::consts::PI;
/// Largest |roll rate| a basin window may reach, rad/s (about 5700 deg/s, far beyond any
/// ship's roll).
pub const MAX_RATE_RAD_S: f64 = 100.0;
/// Smallest cell width of a basin window (rad or rad/s): narrower cells than this have no
/// distinct centres in floating point near the window's ends.
const MIN_CELL_WIDTH: f64 = 1e-9;

/// A fixed window inside [-max, max] whose cells are wide enough to be distinct: so its width and
/// every quantity derived from it (cell size, cell area, the plot's axis ticks) are finite and
/// positive. `[-9e307, 9e307]` overflowed the width and hung the plotting (issue 23).
fn bounded_window(
    c: &Check,
    key: &str,
    r: &Range,
    max: f64,
    unit: &str,
    cells: usize,
) -> Result<()> {
    let Range::Fixed([lo, hi]) = *r else {
        return Ok(());
    };
    if lo < -max || hi > max {
        return Err(c.err(
            key,
            format_args!(
                "must lie within [-{max:.4}, {max:.4}] {unit}; found [{}, {}]",
                short(lo),
                short(hi)
            ),
        ));
    }
    let width = (hi - lo) / cells as f64;
    if !(width.is_finite() && width >= MIN_CELL_WIDTH) {
        return Err(c.err(
            key,
            format_args!(
                "[{}, {}] is too narrow for {cells} cells (each must be at least {MIN_CELL_WIDTH} {unit} wide)",
                short(lo),
                short(hi)
            ),
        ));
    }
    Ok(())
}

/// A number as a message shows it: exponent form when very large or small (`9e307`, not 308
/// digits).
fn short(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn basin(c: &Check, b: Option<&BasinFile>, flooding_angle: Option<f64>) -> Result<BasinSettings> {
    let grid = match b.and_then(|b| b.grid.as_deref()) {
        None => DEFAULT_GRID,
        Some(g) => {
            let &[n_roll, n_rate] = g else {
                return Err(c.err(
                    "basin.grid",
                    format_args!("must be [n_roll, n_rate]; found {} values", g.len()),
                ));
            };
            if n_roll < 2 || n_rate < 2 {
                return Err(c.err(
                    "basin.grid",
                    format_args!("needs at least 2 cells each way; found [{n_roll}, {n_rate}]"),
                ));
            }
            let cells = n_roll as u128 * n_rate as u128;
            if cells > MAX_GRID_CELLS {
                return Err(c.err(
                    "basin.grid",
                    format_args!(
                        "[{n_roll}, {n_rate}] is {cells} cells, about {:.1} GB of memory; at \
                         most {MAX_GRID_CELLS} cells are allowed",
                        cells as f64 * BYTES_PER_CELL / 1e9
                    ),
                ));
            }
            [n_roll as usize, n_rate as usize]
        }
    };
    let window = |key: &str, r: Option<&file::RangeFile>, default| match r {
        None => Ok(Range::Fixed(default)),
        Some(file::RangeFile::Values(r)) => c.range(key, r).map(Range::Fixed),
        Some(file::RangeFile::Word(w)) if w == "auto" => Ok(Range::Auto),
        Some(file::RangeFile::Word(w)) => Err(c.err(
            key,
            format_args!("must be [low, high] or \"auto\"; found \"{w}\""),
        )),
    };
    let roll_range = window(
        "basin.roll_range_rad",
        b.and_then(|b| b.roll_range_rad.as_ref()),
        DEFAULT_ROLL_RANGE,
    )?;
    let rate_range = window(
        "basin.rate_range_rad_s",
        b.and_then(|b| b.rate_range_rad_s.as_ref()),
        DEFAULT_RATE_RANGE,
    )?;
    bounded_window(
        c,
        "basin.roll_range_rad",
        &roll_range,
        MAX_ROLL_RAD,
        "rad",
        grid[0],
    )?;
    bounded_window(
        c,
        "basin.rate_range_rad_s",
        &rate_range,
        MAX_RATE_RAD_S,
        "rad/s",
        grid[1],
    )?;
    let duration = c
        .opt_positive("basin.duration_s", b.and_then(|b| b.duration_s))?
        .unwrap_or(DEFAULT_DURATION);
    let time_step = c
        .opt_positive("basin.time_step_s", b.and_then(|b| b.time_step_s))?
        .unwrap_or(DEFAULT_TIME_STEP);
    if time_step > duration {
        return Err(c.err(
            "basin.time_step_s",
            format_args!("must not exceed `basin.duration_s` ({duration}); found {time_step}"),
        ));
    }
    let capsize_angle = match b.and_then(|b| b.capsize_angle.as_deref()) {
        None | Some("vanishing") => CapsizeAngle::Vanishing,
        Some("flooding") if flooding_angle.is_some() => CapsizeAngle::Flooding,
        Some("flooding") => {
            return Err(c.err(
                "basin.capsize_angle",
                "is \"flooding\" but the file gives no `hull.flooding_angle_deg`",
            ));
        }
        Some(other) => {
            return Err(c.err(
                "basin.capsize_angle",
                format_args!("must be \"vanishing\" or \"flooding\"; found \"{other}\""),
            ));
        }
    };
    Ok(BasinSettings {
        grid,
        roll_range,
        rate_range,
        duration,
        time_step,
        capsize_angle,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use toml::Value;

    const ORIGIN: &str = "test.toml";

    /// Read, parse and validate a ship file straight from its text (what `ship::load` was
    /// before it took overrides): serde's errors carry the TOML line.
    fn load(path: &Path) -> Result<Ship> {
        parse_str(&read_text(path)?, &path.display().to_string())
    }

    /// Required keys only: everything else takes its default.
    const MINIMAL: &str = r#"
name = "minimal"
[hull]
lpp_m = 45.0
breadth_m = 9.0
depth_m = 4.0
draft_m = 2.6
block_coefficient = 0.65
kg_m = 2.9
gm_m = 0.9
[gz]
heel_deg = [0, 10, 20, 30, 40, 50, 60, 70, 80]
gz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]
"#;

    fn table() -> toml::Table {
        file::parse_table(MINIMAL, ORIGIN).expect("MINIMAL is valid TOML")
    }

    fn with(dotted: &str, value: impl Into<Value>) -> Result<Ship> {
        let mut t = table();
        file::set_value(&mut t, dotted, value.into()).expect("known key");
        from_table(t, ORIGIN)
    }

    /// Set `dotted` and expect an input error whose message starts with the origin and
    /// contains every fragment.
    fn rejects(dotted: &str, value: impl Into<Value>, fragments: &[&str]) {
        match with(dotted, value) {
            Ok(_) => panic!("`{dotted}` accepted"),
            Err(Error::Input(msg)) => {
                assert!(msg.starts_with("test.toml: "), "{msg}");
                for f in fragments {
                    assert!(msg.contains(f), "`{f}` not in: {msg}");
                }
            }
            Err(e) => panic!("not an input error: {e}"),
        }
    }

    fn list(values: &[f64]) -> Value {
        Value::Array(values.iter().map(|&v| Value::Float(v)).collect())
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn defaults() {
        let s = parse_str(MINIMAL, ORIGIN).unwrap();
        // docs/ship-file.md: displacement = 1.025 t/m^3 * CB Lpp B d = 1.025 * 0.65 * 45 * 9 * 2.6
        // = 701.56125 t.
        assert!(
            close(s.hull.displacement, 701_561.25, 1e-12),
            "{}",
            s.hull.displacement
        );
        assert_eq!(s.hull.water_density, 1025.0);
        assert_eq!(s.hull.lwl, 45.0);
        assert_eq!(s.hull.speed, 0.0);
        assert!(s.hull.flooding_angle.is_none() && s.hull.midship_coefficient.is_none());
        assert!(s.bilge_keel.is_none());
        assert!(close(s.waves.heading, std::f64::consts::FRAC_PI_2, 1e-15));
        assert!(s.waves.period.is_none() && s.waves.excitation_per_height.is_none());
        // 0..2.5 step 0.25: 11 heights, the last exactly 2.5 (10 * 0.25 is exact in binary).
        assert_eq!(s.waves.heights.len(), 11);
        assert_eq!(s.waves.heights[10], 2.5);
        assert_eq!(s.waves.heights[3], 0.75);
        assert!(close(s.roll.damping_amplitude, 10f64.to_radians(), 1e-15));
        assert!(s.roll.inertia.is_none() && s.roll.linear_damping.is_none());
        assert_eq!(
            s.imo.criteria,
            vec![Criterion::Area0To30, Criterion::Area0To40]
        );
        assert_eq!(s.imo.reference, Reference::Calm);
        assert_eq!(s.basin.grid, [200, 200]);
        assert_eq!(s.basin.roll_range, Range::Fixed([-2.0, 2.0]));
        assert_eq!(s.basin.rate_range, Range::Fixed([-2.0, 2.0]));
        assert_eq!(s.basin.duration, 2000.0);
        assert_eq!(s.basin.time_step, 0.05);
        match s.gz {
            GzInput::Table { fit_degree, .. } => assert_eq!(fit_degree, 5),
            other => panic!("expected a table, got {other:?}"),
        }
    }

    #[test]
    fn conversions_to_si() {
        let mut t = table();
        for (k, v) in [
            ("hull.displacement_t", 687.0),
            ("hull.water_density_t_m3", 1.0),
            ("hull.speed_kn", 12.0),
            ("hull.flooding_angle_deg", 40.0),
            ("waves.heading_deg", 45.0),
            ("roll.damping_amplitude_deg", 20.0),
        ] {
            file::set_key(&mut t, k, v).unwrap();
        }
        let s = from_table(t, ORIGIN).unwrap();
        assert!(close(s.hull.displacement, 687_000.0, 1e-15)); // t -> kg, x1000
        assert!(close(s.hull.water_density, 1000.0, 1e-15)); // t/m^3 -> kg/m^3
        // 1 kn = 1852 m / 3600 s: 12 kn = 6.17333... m/s.
        assert!(close(s.hull.speed, 12.0 * 1852.0 / 3600.0, 1e-15));
        assert!(close(s.hull.speed, 6.173_333_333_333_333, 1e-14));
        assert!(close(
            s.hull.flooding_angle.unwrap(),
            0.698_131_700_797_731_8,
            1e-15
        ));
        assert!(close(s.waves.heading, std::f64::consts::FRAC_PI_4, 1e-15));
        assert!(close(
            s.roll.damping_amplitude,
            0.349_065_850_398_865_9,
            1e-15
        ));
        match s.gz {
            GzInput::Table { heel, .. } => {
                assert!(close(heel[3], std::f64::consts::FRAC_PI_6, 1e-15)); // 30 deg
            }
            other => panic!("expected a table, got {other:?}"),
        }
    }

    #[test]
    fn default_displacement_uses_the_given_density() {
        // rho CB Lpp B d with rho = 1.0 t/m^3: 0.65 * 45 * 9 * 2.6 = 684.45 t.
        let s = with("hull.water_density_t_m3", 1.0).unwrap();
        assert!(close(s.hull.displacement, 684_450.0, 1e-12));
    }

    #[test]
    fn hull_rules() {
        for key in ["lpp_m", "breadth_m", "depth_m", "draft_m", "kg_m", "gm_m"] {
            let k = format!("hull.{key}");
            rejects(&k, 0.0, &[&format!("`{k}`"), "must be positive; found 0"]);
            rejects(&k, -1.0, &[&format!("`{k}`"), "found -1"]);
        }
        for key in ["displacement_t", "water_density_t_m3", "lwl_m", "loa_m"] {
            let k = format!("hull.{key}");
            rejects(&k, 0.0, &[&format!("`{k}`"), "must be positive"]);
        }
        rejects(
            "hull.draft_m",
            4.5,
            &["`hull.draft_m`", "`hull.depth_m` (4)", "4.5"],
        );
        assert!(
            with("hull.draft_m", 4.0).is_ok(),
            "draft = depth is allowed"
        );
        for key in ["block_coefficient", "midship_coefficient"] {
            let k = format!("hull.{key}");
            rejects(&k, 0.0, &[&format!("`{k}`"), "(0, 1]", "found 0"]);
            rejects(&k, 1.01, &[&format!("`{k}`"), "found 1.01"]);
            assert!(with(&k, 1.0).is_ok());
        }
        rejects(
            "hull.speed_kn",
            -1.0,
            &["`hull.speed_kn`", "zero or positive"],
        );
        rejects(
            "hull.flooding_angle_deg",
            0.0,
            &["`hull.flooding_angle_deg`", "(0, 90]"],
        );
        rejects(
            "hull.flooding_angle_deg",
            91.0,
            &["`hull.flooding_angle_deg`", "91"],
        );
    }

    #[test]
    fn non_finite_values_are_named() {
        rejects("hull.lpp_m", f64::NAN, &["`hull.lpp_m`", "finite", "NaN"]);
        rejects(
            "hull.gm_m",
            f64::INFINITY,
            &["`hull.gm_m`", "finite", "inf"],
        );
        rejects("waves.period_s", f64::NAN, &["`waves.period_s`", "NaN"]);
        rejects(
            "gz.gz_m",
            list(&[0.0, 0.1, f64::NAN, 0.3, 0.3, 0.2, 0.1, 0.0, -0.1]),
            &["`gz.gz_m[2]`", "NaN"],
        );
        rejects(
            "basin.roll_range_rad",
            list(&[f64::NEG_INFINITY, 1.0]),
            &["`basin.roll_range_rad[0]`", "-inf"],
        );
    }

    #[test]
    fn bilge_keel_rules() {
        let mut t = table();
        file::set_key(&mut t, "bilge_keel.breadth_ratio", 0.02).unwrap();
        file::set_key(&mut t, "bilge_keel.length_ratio", 0.25).unwrap();
        let s = from_table(t.clone(), ORIGIN).unwrap();
        let bk = s.bilge_keel.expect("bilge keels given");
        assert_eq!((bk.breadth_ratio, bk.length_ratio), (0.02, 0.25));

        // breadth_ratio = 0 means no bilge keels (docs/ship-file.md; what `sweep` relies on).
        file::set_key(&mut t, "bilge_keel.breadth_ratio", 0.0).unwrap();
        assert!(from_table(t.clone(), ORIGIN).unwrap().bilge_keel.is_none());

        file::set_key(&mut t, "bilge_keel.breadth_ratio", -0.01).unwrap();
        let e = from_table(t.clone(), ORIGIN).unwrap_err().to_string();
        assert!(
            e.contains("`bilge_keel.breadth_ratio`") && e.contains("-0.01"),
            "{e}"
        );
        file::set_key(&mut t, "bilge_keel.breadth_ratio", 0.02).unwrap();
        file::set_key(&mut t, "bilge_keel.length_ratio", -0.1).unwrap();
        let e = from_table(t.clone(), ORIGIN).unwrap_err().to_string();
        assert!(
            e.contains("`bilge_keel.length_ratio`") && e.contains("-0.1"),
            "{e}"
        );
        file::set_key(&mut t, "bilge_keel.length_ratio", 1.5).unwrap();
        let e = from_table(t, ORIGIN).unwrap_err().to_string();
        assert!(
            e.contains("`bilge_keel.length_ratio` must be at most 1"),
            "{e}"
        );
    }

    #[test]
    fn gz_table_rules() {
        rejects(
            "gz.gz_m",
            list(&[0.0, 0.1]),
            &["`gz.gz_m`", "as many values", "(9)", "found 2"],
        );
        let mut t = table();
        file::set_value(&mut t, "gz.heel_deg", list(&[10.0])).unwrap();
        file::set_value(&mut t, "gz.gz_m", list(&[0.15])).unwrap();
        let e = from_table(t, ORIGIN).unwrap_err().to_string();
        assert!(
            e.contains("`gz.heel_deg` needs at least 2 points; found 1"),
            "{e}"
        );

        let heel = |h: &[f64]| {
            let mut t = table();
            let g: Vec<f64> = h.iter().map(|x| 0.01 * x).collect();
            file::set_value(&mut t, "gz.heel_deg", list(h)).unwrap();
            file::set_value(&mut t, "gz.gz_m", list(&g)).unwrap();
            from_table(t, ORIGIN).unwrap_err().to_string()
        };
        // The style.md example message, verbatim.
        let e = heel(&[0.0, 10.0, 20.0, 35.0, 30.0]);
        assert!(
            e.contains("`gz.heel_deg` must be strictly increasing; found 30 after 35"),
            "{e}"
        );
        let e = heel(&[0.0, 10.0, 10.0, 30.0]);
        assert!(e.contains("found 10 after 10"), "{e}");
        let e = heel(&[-5.0, 10.0, 20.0, 30.0]);
        assert!(
            e.contains("`gz.heel_deg` must start at 0 or above; found -5"),
            "{e}"
        );
        let e = heel(&[0.0, 60.0, 120.0, 190.0]);
        assert!(
            e.contains("`gz.heel_deg` must not exceed 180; found 190"),
            "{e}"
        );
    }

    #[test]
    fn gz_fit_degree_rules() {
        for bad in [1, 4, 17, -5] {
            rejects(
                "gz.fit_degree",
                bad,
                &[
                    "`gz.fit_degree`",
                    "odd and in 3..=15",
                    &format!("found {bad}"),
                ],
            );
        }
        assert!(
            with("gz.fit_degree", 15).is_ok(),
            "15 needs 7 points above 0; 8 are given"
        );
        assert!(with("gz.fit_degree", 3).is_ok());
        // Degree 15 needs (15 - 1) / 2 = 7 points above 0 (c1 pinned): give 6.
        let mut t = table();
        let h = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0];
        file::set_value(&mut t, "gz.heel_deg", list(&h)).unwrap();
        file::set_value(
            &mut t,
            "gz.gz_m",
            list(&[0.0, 0.15, 0.3, 0.4, 0.4, 0.3, 0.1]),
        )
        .unwrap();
        file::set_key(&mut t, "gz.fit_degree", 15.0).unwrap();
        let e = from_table(t.clone(), ORIGIN).unwrap_err().to_string();
        assert!(
            e.contains("`gz.heel_deg` has 6 points above 0 deg") && e.contains("at least 7"),
            "{e}"
        );
        file::set_key(&mut t, "gz.fit_degree", 13.0).unwrap();
        assert!(from_table(t, ORIGIN).is_ok(), "6 points for 6 unknowns");
    }

    #[test]
    fn gz_polynomial_rules() {
        let poly = |p: &[f64], keep_table: bool| {
            let mut t = table();
            if !keep_table {
                let gz = t["gz"].as_table_mut().unwrap();
                gz.remove("heel_deg");
                gz.remove("gz_m");
            }
            file::set_value(&mut t, "gz.polynomial", list(p)).unwrap();
            from_table(t, ORIGIN)
        };
        match poly(&[0.44226, -0.29933], false).unwrap().gz {
            GzInput::Polynomial(c) => assert_eq!(c, vec![0.44226, -0.29933]),
            other => panic!("expected a polynomial, got {other:?}"),
        }
        let e = poly(&[], false).unwrap_err().to_string();
        assert!(e.contains("`gz.polynomial` must list c1"), "{e}");
        let e = poly(&[-0.1, 0.3], false).unwrap_err().to_string();
        assert!(
            e.contains("`gz.polynomial`") && e.contains("c1 = -0.1"),
            "{e}"
        );
        let e = poly(&[0.4, f64::NAN], false).unwrap_err().to_string();
        assert!(e.contains("`gz.polynomial[1]`") && e.contains("NaN"), "{e}");
        let e = poly(&[0.4, -0.3], true).unwrap_err().to_string();
        assert!(e.contains("`gz`") && e.contains("not both"), "{e}");

        let mut t = table();
        t.insert("gz".into(), Value::Table(toml::Table::new()));
        let e = from_table(t.clone(), ORIGIN).unwrap_err().to_string();
        assert!(e.contains("`gz`") && e.contains("found neither"), "{e}");
        file::set_value(&mut t, "gz.heel_deg", list(&[0.0, 10.0])).unwrap();
        let e = from_table(t.clone(), ORIGIN).unwrap_err().to_string();
        assert!(e.contains("`gz.gz_m` is missing"), "{e}");
        t.insert("gz".into(), Value::Table(toml::Table::new()));
        file::set_value(&mut t, "gz.gz_m", list(&[0.0, 0.1])).unwrap();
        let e = from_table(t.clone(), ORIGIN).unwrap_err().to_string();
        assert!(e.contains("`gz.heel_deg` is missing"), "{e}");
        t.insert("gz".into(), Value::Table(toml::Table::new()));
        file::set_value(&mut t, "gz.polynomial", list(&[0.4, -0.3])).unwrap();
        file::set_key(&mut t, "gz.fit_degree", 5.0).unwrap();
        let e = from_table(t, ORIGIN).unwrap_err().to_string();
        assert!(e.contains("`gz.fit_degree` applies to a table"), "{e}");
    }

    #[test]
    fn roll_rules() {
        rejects(
            "roll.radius_of_gyration_m",
            0.0,
            &["`roll.radius_of_gyration_m`", "positive"],
        );
        rejects(
            "roll.inertia_kg_m2",
            -1.0e7,
            &["`roll.inertia_kg_m2`", "-10000000"],
        );
        rejects(
            "roll.linear_damping",
            -1.0,
            &["`roll.linear_damping`", "zero or positive"],
        );
        rejects(
            "roll.quadratic_damping",
            -1.0,
            &["`roll.quadratic_damping`", "zero or positive"],
        );
        assert_eq!(
            with("roll.linear_damping", 0.0)
                .unwrap()
                .roll
                .linear_damping,
            Some(0.0)
        );
        rejects(
            "roll.damping_amplitude_deg",
            0.0,
            &["`roll.damping_amplitude_deg`", "(0, 90]"],
        );
        rejects(
            "roll.damping_amplitude_deg",
            95.0,
            &["`roll.damping_amplitude_deg`", "95"],
        );
        let s = with("roll.inertia_kg_m2", 1.1e7).unwrap();
        assert_eq!(s.roll.inertia, Some(1.1e7));
        assert!(close(s.roll.damping_amplitude, 10f64.to_radians(), 1e-15));
    }

    #[test]
    fn heights_rules() {
        let range = |start: f64, stop: f64, step: f64| {
            let mut r = toml::Table::new();
            r.insert("start".into(), start.into());
            r.insert("stop".into(), stop.into());
            r.insert("step".into(), step.into());
            with("waves.heights_m", Value::Table(r))
        };
        // 0.1 is inexact in binary: 0..0.3 step 0.1 must still give 4 heights (stop included
        // within 1e-9 step), each start + i step rounded to 10 decimals: 0.3, not
        // 0.30000000000000004 (which would print in sweep labels and file names).
        let h = range(0.0, 0.3, 0.1).unwrap().waves.heights;
        assert_eq!(h.len(), 4);
        assert_eq!(h[3], 0.3);
        assert_eq!(range(0.5, 0.5, 0.25).unwrap().waves.heights, vec![0.5]);
        assert_eq!(
            range(0.0, 1.1, 0.5).unwrap().waves.heights,
            vec![0.0, 0.5, 1.0]
        );
        let e = range(0.0, 1.0, 0.0).unwrap_err().to_string();
        assert!(
            e.contains("`waves.heights_m.step` must be positive; found 0"),
            "{e}"
        );
        let e = range(2.0, 1.0, 0.5).unwrap_err().to_string();
        assert!(
            e.contains("`waves.heights_m.stop` must be at least") && e.contains("found 1"),
            "{e}"
        );
        let e = range(-1.0, 1.0, 0.5).unwrap_err().to_string();
        assert!(e.contains("`waves.heights_m.start`"), "{e}");
        let e = range(0.0, 10.0, 1e-6).unwrap_err().to_string();
        assert!(
            e.contains("`waves.heights_m` expands to 10000001 heights"),
            "{e}"
        );

        assert_eq!(
            with("waves.heights_m", list(&[0.0, 1.0]))
                .unwrap()
                .waves
                .heights,
            vec![0.0, 1.0]
        );
        rejects(
            "waves.heights_m",
            list(&[]),
            &["`waves.heights_m`", "at least one"],
        );
        rejects(
            "waves.heights_m",
            list(&[0.0, -1.0]),
            &["`waves.heights_m[1]`", "-1"],
        );
        rejects(
            "waves.heights_m",
            list(&[0.0, 1.0, 0.5]),
            &["`waves.heights_m` must be strictly increasing; found 0.5 after 1"],
        );
    }

    #[test]
    fn irregular_sea_rules() {
        let s = with("waves.spectrum", "jonswap").unwrap();
        assert_eq!(s.waves.spectrum, SeaSpectrum::Jonswap { gamma: 3.3 });
        assert_eq!(
            (s.waves.realisations, s.waves.seed, s.waves.components),
            (20, 1, 200)
        );
        rejects(
            "waves.spectrum",
            "bretschneider",
            &["`waves.spectrum`", "bretschneider"],
        );
        // gamma without JONSWAP, peak period with regular waves: named, not ignored.
        rejects("waves.gamma", 2.0, &["`waves.gamma`", "jonswap"]);
        rejects(
            "waves.peak_period_s",
            8.0,
            &["`waves.peak_period_s`", "regular"],
        );
        rejects(
            "waves.realisations",
            0,
            &["`waves.realisations`", "found 0"],
        );
        rejects("waves.seed", -1, &["`waves.seed`", "-1"]);
        rejects(
            "waves.components",
            100_001,
            &["`waves.components`", "100001"],
        );
    }

    #[test]
    fn waves_rules() {
        rejects(
            "waves.period_s",
            0.0,
            &["`waves.period_s`", "between 1 and 40 s", "0"],
        );
        // Issue 23: a 1000 s "wave" gave a limiting height of 117 km.
        rejects("waves.period_s", 1000.0, &["`waves.period_s`", "1000"]);
        assert_eq!(
            with("waves.period_s", 40.0).unwrap().waves.period,
            Some(40.0)
        );
        rejects(
            "waves.heading_deg",
            360.0,
            &["`waves.heading_deg`", "[0, 360)", "360"],
        );
        rejects("waves.heading_deg", -1.0, &["`waves.heading_deg`", "-1"]);
        assert_eq!(with("waves.heading_deg", 0.0).unwrap().waves.heading, 0.0);
        rejects(
            "waves.excitation_per_height",
            -1.0,
            &["`waves.excitation_per_height`"],
        );
        let s = with("waves.period_s", 7.8).unwrap();
        assert_eq!(s.waves.period, Some(7.8));
        // A `[waves]` table without `heights_m` keeps the default heights.
        assert_eq!(s.waves.heights.len(), 11);
    }

    #[test]
    fn imo_rules() {
        let ids = |v: &[&str]| Value::Array(v.iter().map(|s| Value::from(*s)).collect());
        let s = with("imo.criteria", ids(&["area_0_30", "area_0_40", "gm"])).unwrap();
        assert_eq!(
            s.imo.criteria,
            vec![Criterion::Area0To30, Criterion::Area0To40, Criterion::Gm]
        );
        rejects(
            "imo.criteria",
            ids(&["area_0_30", "area_0_50"]),
            &[
                "`imo.criteria`",
                "`area_0_50`",
                "`area_30_40`",
                "`angle_gz_max`",
            ],
        );
        rejects(
            "imo.criteria",
            ids(&["gm", "gm"]),
            &["`imo.criteria` lists `gm` twice"],
        );
        rejects(
            "imo.criteria",
            ids(&[]),
            &["`imo.criteria`", "at least one", "`gz_30`"],
        );
        let s = with("imo.reference", "same-waves").unwrap();
        assert_eq!(s.imo.reference, Reference::SameWaves);
        rejects(
            "imo.reference",
            "still",
            &["`imo.reference`", "\"calm\"", "\"still\""],
        );
    }

    #[test]
    fn basin_rules() {
        let grid = |a: i64, b: i64| Value::Array(vec![a.into(), b.into()]);
        assert_eq!(with("basin.grid", grid(2, 3)).unwrap().basin.grid, [2, 3]);
        rejects(
            "basin.grid",
            grid(1, 200),
            &["`basin.grid`", "at least 2", "[1, 200]"],
        );
        rejects("basin.grid", grid(200, -4), &["`basin.grid`", "[200, -4]"]);
        // 20000^2 = 4e8 cells at ~9 bytes each = 3.6 GB.
        rejects(
            "basin.grid",
            grid(20_000, 20_000),
            &["`basin.grid`", "400000000 cells", "3.6 GB"],
        );
        assert!(
            with("basin.grid", grid(10_000, 10_000)).is_ok(),
            "1e8 cells is the limit"
        );
        rejects(
            "basin.roll_range_rad",
            list(&[1.0, 1.0]),
            &["`basin.roll_range_rad`", "low < high", "[1, 1]"],
        );
        rejects(
            "basin.rate_range_rad_s",
            list(&[2.0, -2.0]),
            &["`basin.rate_range_rad_s`"],
        );
        // Extra elements are an error, not silently dropped.
        rejects(
            "basin.rate_range_rad_s",
            list(&[-2.0, 2.0, 3.0]),
            &["`basin.rate_range_rad_s` must be [low, high]; found 3 values"],
        );
        let three = Value::Array(vec![200.into(), 200.into(), 3.into()]);
        rejects(
            "basin.grid",
            three,
            &["`basin.grid` must be [n_roll, n_rate]; found 3 values"],
        );
        rejects(
            "basin.duration_s",
            0.0,
            &["`basin.duration_s` must be positive"],
        );
        rejects(
            "basin.time_step_s",
            0.0,
            &["`basin.time_step_s` must be positive"],
        );
        rejects(
            "basin.time_step_s",
            2500.0,
            &["`basin.time_step_s` must not exceed `basin.duration_s` (2000); found 2500"],
        );
        let s = with("basin.time_step_s", 0.1).unwrap();
        assert_eq!(s.basin.time_step, 0.1);
    }

    #[test]
    fn load_reports_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nope.toml");
        let e = load(&missing).unwrap_err();
        assert!(matches!(e, Error::Input(_)));
        assert!(
            e.to_string().starts_with(&missing.display().to_string())
                && e.to_string().ends_with(": ship file not found")
        );

        let e = load(dir.path()).unwrap_err();
        assert!(
            matches!(e, Error::Input(_)) && e.to_string().contains("is a directory"),
            "{e}"
        );

        let bad = dir.path().join("bad.toml");
        // `name = "` is 8 bytes: the stray 0xff is at offset 8.
        std::fs::write(&bad, b"name = \"\xff\"\n").unwrap();
        let e = load(&bad).unwrap_err();
        assert!(matches!(e, Error::Input(_)), "{e}");
        assert!(
            e.to_string().starts_with(&bad.display().to_string())
                && e.to_string().contains("UTF-8 (first bad byte at offset 8)")
        );

        let typo = dir.path().join("typo.toml");
        std::fs::write(&typo, MINIMAL.replace("kg_m", "kg")).unwrap();
        let e = load(&typo).unwrap_err().to_string();
        assert!(e.starts_with(&typo.display().to_string()), "{e}");
        assert!(
            e.contains("unknown field `kg`") && e.contains("line 9"),
            "{e}"
        );
    }

    #[test]
    fn example_ships_load() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("ships");
        let mut names = Vec::new();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let ship = load(&path).unwrap_or_else(|e| panic!("{e}"));
                names.push((
                    path.file_stem().unwrap().to_string_lossy().into_owned(),
                    ship,
                ));
            }
        }
        assert!(names.len() >= 3, "found {} ship files", names.len());
        for (stem, ship) in &names {
            match stem.as_str() {
                "coaster45" => {
                    // ships/coaster45.toml (Hasanudin & Chen 2015, section 4): 687 t, dead ship; bilge keels 0.02 / 0.25.
                    assert_eq!(ship.hull.displacement, 687_000.0);
                    assert_eq!(ship.hull.speed, 0.0);
                    assert_eq!(ship.hull.lwl, 45.0);
                    let bk = ship.bilge_keel.expect("coaster45 has bilge keels");
                    assert_eq!((bk.breadth_ratio, bk.length_ratio), (0.02, 0.25));
                    assert!(ship.roll.inertia.is_none(), "IMO period formula by default");
                }
                "coaster52" => {
                    // Maxsurf output: 539.21 t, GM 1.598 m, Lwl 49.547 m, 8 table points.
                    assert!(close(ship.hull.displacement, 539_210.0, 1e-12));
                    assert_eq!(ship.hull.gm, 1.598);
                    assert_eq!(ship.hull.lwl, 49.547);
                    assert!(ship.bilge_keel.is_none());
                    match &ship.gz {
                        GzInput::Table { heel, .. } => assert_eq!(heel.len(), 8),
                        other => panic!("expected a table, got {other:?}"),
                    }
                }
                "imo3_exact" => {
                    // docs/method.md 12.1: omega = 2 pi / T = 0.5254 rad/s.
                    let omega = 2.0 * std::f64::consts::PI / ship.waves.period.unwrap();
                    assert!(close(omega, 0.5254, 1e-12), "{omega}");
                    assert_eq!(ship.roll.inertia, Some(1.1e7));
                    assert_eq!(ship.waves.excitation_per_height, Some(1.0e6));
                    assert_eq!(ship.basin.time_step, 0.1);
                }
                _ => {}
            }
        }
    }

    #[test]
    fn wind_and_weather_keys() {
        let s = parse_str(MINIMAL, ORIGIN).unwrap();
        assert!(s.wind.is_none() && s.roll.roll_back_angle.is_none());
        assert_eq!((s.hull.bilge, s.waves.wind), (Bilge::Round, WindMode::None));
        assert!(s.hull.deck_edge_angle.is_none());

        // Z from the centroid height: 4.0 - 2.6 / 2 = 2.7 m; P defaults to 504 Pa.
        let text = format!(
            "{MINIMAL}[wind]\nlateral_area_m2 = 180.0\ncentroid_height_m = 4.0\n\
             [bilge_keel]\nbreadth_ratio = 0.02\nlength_ratio = 0.25\n"
        );
        let s = parse_str(&text, ORIGIN).unwrap();
        let w = s.wind.unwrap();
        assert!(close(w.lever, 2.7, 1e-15) && w.pressure == 504.0 && w.lateral_area == 180.0);
        // Two keels of 0.25 x 45 m by 0.02 x 9 m: Ak = 2 x 11.25 x 0.18 = 4.05 m^2.
        assert!(close(s.bilge_keel.unwrap().area(45.0, 9.0), 4.05, 1e-15));
        let s = parse_str(
            &text.replace("length_ratio = 0.25", "length_ratio = 0.25\narea_m2 = 6.0"),
            ORIGIN,
        )
        .unwrap();
        assert_eq!(s.bilge_keel.unwrap().area(45.0, 9.0), 6.0);

        rejects(
            "hull.bilge",
            "flat",
            &["`hull.bilge`", "\"round\" or \"sharp\"", "\"flat\""],
        );
        assert_eq!(
            with("hull.bilge", "sharp").unwrap().hull.bilge,
            Bilge::Sharp
        );
        rejects(
            "hull.deck_edge_angle_deg",
            0.0,
            &["`hull.deck_edge_angle_deg`", "(0, 90]", "found 0"],
        );
        rejects(
            "roll.roll_back_angle_deg",
            95.0,
            &["`roll.roll_back_angle_deg`", "found 95"],
        );
        let e = parse_str(
            &text.replace("length_ratio = 0.25", "length_ratio = 0.25\narea_m2 = -1.0"),
            ORIGIN,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`bilge_keel.area_m2`") && e.contains("found -1"),
            "{e}"
        );
        rejects(
            "waves.wind",
            "gusty",
            &["`waves.wind`", "\"steady\"", "\"gusty\""],
        );
        rejects(
            "waves.wind",
            "steady",
            &["`waves.wind`", "needs a `[wind]` table"],
        );

        let wind = |extra: &str| {
            let t = format!("{MINIMAL}[wind]\nlateral_area_m2 = 180.0\n{extra}\n");
            parse_str(&t, ORIGIN).map(|s| s.wind)
        };
        for (extra, needles) in [
            ("lever_m = -1.0", vec!["`wind.lever_m`", "found -1"]),
            ("", vec!["`wind`", "found neither"]),
            ("lever_m = 2.0\ncentroid_height_m = 4.0", vec!["not both"]),
            (
                "centroid_height_m = 2.0",
                vec!["`wind.centroid_height_m`", "above the waterline", "found 2"],
            ),
            (
                "lever_m = 2.0\npressure_pa = 0.0",
                vec!["`wind.pressure_pa`", "found 0"],
            ),
        ] {
            let e = wind(extra).unwrap_err().to_string();
            for n in needles {
                assert!(e.contains(n), "`{n}` not in: {e}");
            }
        }
        let e = parse_str(
            &format!("{MINIMAL}[wind]\nlateral_area_m2 = 0.0\nlever_m = 2.0\n"),
            ORIGIN,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`wind.lateral_area_m2` must be positive; found 0"),
            "{e}"
        );
        let w = wind("lever_m = 2.5\npressure_pa = 350.0").unwrap().unwrap();
        assert_eq!((w.lever, w.pressure, w.centroid_height), (2.5, 350.0, None));
    }
}
