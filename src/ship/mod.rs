//! The validated ship: every value of the ship file in SI units (m, kg, s, rad, N), defaults
//! filled in, ranges checked. Nothing after this module sees degrees, knots or tonnes.
//!
//! Validation happens once, here: every float is checked finite, every range of docs/ship-file.md
//! is enforced, and each message starts with the file name and names the key path, the bad
//! value and what would be valid. Conversions: deg -> rad, t -> kg, t/m^3 -> kg/m^3,
//! kn -> m/s.

mod basin;
mod check;
pub mod cross_curves;
pub mod file;
pub mod flags;
pub mod geometry;
mod gz;
pub mod gz_in_waves;
mod hull;
mod imo;
pub mod load;
pub mod plausibility;
mod polar;
mod roll;
mod waves;

pub use basin::*;
use check::*;
pub use gz::*;
pub use hull::*;
pub use imo::*;
pub use polar::*;
pub use roll::*;
pub use waves::*;

pub use load::{Conditions, Loaded, Overrides, load};

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::rulebook::Criterion;
use crate::{Error, Result, input_err};
use cross_curves::{CrossCurves, Hydrostatics};
use file::{
    BasinFile, GzFile, Heights, HullFile, ImoFile, PolarFile, RollFile, ShipFile, WavesFile,
    WindFile,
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
    /// `[polar]` settings (written only when the file gives them).
    #[serde(skip_serializing_if = "PolarSettings::is_unset")]
    pub polar: PolarSettings,
    /// Impossible inputs were accepted as warnings by `--allow-implausible` (recorded with every
    /// verdict; written only when set).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub allow_implausible: bool,
    /// The hull as an offsets table, when the file gives `[geometry]` (then `cross_curves` and
    /// `gz` were computed from it; written only when given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geometry: Option<geometry::Geometry>,
    /// GZ on one regular wave with a crest and a trough amidships (`[gz_in_waves]`, with `[gz]`
    /// only; written only when given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gz_in_waves: Option<gz_in_waves::GzInWaves>,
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
        if let Some(g) = &file.geometry {
            return Self::from_geometry(file.clone(), g, &c);
        }
        Self::assemble(file, &c, None, None, Vec::new())
    }

    /// A ship whose hull is an offsets table: its hydrostatics and cross curves computed
    /// ([`geometry`]), then the cross-curve path.
    fn from_geometry(file: ShipFile, g: &file::GeometryFile, c: &Check) -> Result<Ship> {
        if file.gz_in_waves.is_some() {
            return Err(c.err(
                "gz_in_waves",
                "and `[geometry]` both give the righting lever in waves; with `[geometry]` it is computed from the hull for every wave, so leave `[gz_in_waves]` out (docs/ship-file.md)",
            ));
        }
        for (given, key) in [
            (file.gz.is_some(), "gz"),
            (file.cross_curves.is_some(), "cross_curves"),
        ] {
            if given {
                return Err(c.err(
                    key,
                    "and `[geometry]` both give the righting lever; with `[geometry]` it is computed from the hull, so give one of them",
                ));
            }
        }
        let (geo, heel, fit_degree) = geometry::validate(c, g)?;
        let (hull, hydro, cross, warnings) =
            geometry::condition(c, &file.hull, &geo, heel, fit_degree)?;
        Self::assemble(file, c, Some((hull, hydro, cross)), Some(geo), warnings)
    }

    /// The rest of the validation, with the hull, its hydrostatics and cross curves already
    /// computed from `[geometry]` (`from_hull`) or to be read from `[hull]` and the lever's table.
    fn assemble(
        file: ShipFile,
        c: &Check,
        from_hull: Option<(Hull, Hydrostatics, CrossCurves)>,
        geometry: Option<geometry::Geometry>,
        hull_warnings: Vec<String>,
    ) -> Result<Ship> {
        let origin = c.origin;
        let c = Check { origin };
        let (cross, (hull, hydro)) = match from_hull {
            Some((hull, hydro, cross)) => (Some(cross), (hull, Some(hydro))),
            None => {
                let cross = Self::lever_tables(&file, &c)?;
                let hh = hull(&c, &file.hull, cross.as_ref())?;
                (cross, hh)
            }
        };
        Self::finish(file, &c, cross, hull, hydro, geometry, hull_warnings)
    }

    /// `[gz]` or `[cross_curves]`, exactly one; the cross curves validated.
    fn lever_tables(file: &ShipFile, c: &Check) -> Result<Option<CrossCurves>> {
        Ok(match (&file.gz, &file.cross_curves) {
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
            (_, Some(x)) => Some(cross_curves::validate(c, x)?),
            (Some(_), None) => None,
        })
    }

    fn finish(
        file: ShipFile,
        c: &Check,
        cross: Option<CrossCurves>,
        hull: Hull,
        hydro: Option<Hydrostatics>,
        geometry: Option<geometry::Geometry>,
        hull_warnings: Vec<String>,
    ) -> Result<Ship> {
        let origin = c.origin;
        let c = Check { origin };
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
                    from: if geometry.is_some() {
                        TableSource::Geometry
                    } else {
                        TableSource::CrossCurves
                    },
                },
                -hull.free_surface_correction,
            ),
            (None, _, _) => unreachable!("`[gz]` or `[cross_curves]` was checked above"),
        };
        let mut hull_warnings = hull_warnings;
        let in_waves = match (&file.gz_in_waves, &file.gz) {
            (None, _) => None,
            (Some(w), Some(_)) => {
                let (t, found) = gz_in_waves::validate(&c, w, &gz)?;
                hull_warnings.extend(found);
                Some(t)
            }
            (Some(_), None) => {
                return Err(c.err(
                    "gz_in_waves",
                    "needs the calm lever as `[gz]`: `[cross_curves]` span displacements and a wave table belongs to one; give `[gz]` for that loading condition, or `[geometry]` to compute GZ in waves at any displacement",
                ));
            }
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
            polar: polar(&c, file.polar.as_ref())?,
            geometry,
            gz_in_waves: in_waves,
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
            .chain(hull_warnings)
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
        rejects(
            "roll.cubic_damping",
            -2.5,
            &["`roll.cubic_damping`", "zero or positive", "-2.5"],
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
