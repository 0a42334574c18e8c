//! The ship file as written: serde structs that mirror the TOML of docs/ship-file.md exactly, with
//! `deny_unknown_fields` everywhere. Units live in the key names; conversion and range checks
//! happen in [`crate::ship`].
//!
//! Also the raw-table layer used by `sweep` and by CLI overrides: parse a file into a
//! [`toml::Table`], set numeric keys by dotted path ([`set_key`]), then deserialize
//! ([`ship_file_from_table`]).

use std::fmt;

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};

use crate::{Result, input_err};

/// The whole ship file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ShipFile {
    /// `name`.
    pub name: String,
    /// `[hull]`.
    pub hull: HullFile,
    /// `[bilge_keel]`; absent = no bilge keels.
    pub bilge_keel: Option<BilgeKeelFile>,
    /// `[gz]`: a table or a polynomial (or `[cross_curves]` instead).
    pub gz: Option<GzFile>,
    /// `[cross_curves]`: KN by heel and displacement with the hydrostatics, instead of `[gz]`.
    pub cross_curves: Option<CrossCurvesFile>,
    /// `[geometry]`: the hull as an offsets table, instead of `[gz]` or `[cross_curves]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geometry: Option<GeometryFile>,
    /// `[gz_in_waves]`: the righting lever with a wave crest and a wave trough amidships, for
    /// the restoring in head and following seas (with `[gz]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gz_in_waves: Option<GzInWavesFile>,
    /// `[[condition]]`: named loading conditions, as in a stability booklet.
    pub condition: Option<Vec<ConditionFile>>,
    /// `[roll]` overrides of the estimates.
    pub roll: Option<RollFile>,
    /// `[waves]`.
    pub waves: Option<WavesFile>,
    /// `[imo]`.
    pub imo: Option<ImoFile>,
    /// `[basin]`.
    pub basin: Option<BasinFile>,
    /// `[wind]`: windage for the weather criterion and the steady wind heel.
    pub wind: Option<WindFile>,
    /// `[polar]`: settings of `capsize polar`.
    pub polar: Option<PolarFile>,
    /// `--allow-implausible` on the command line (never read from a file).
    #[serde(skip)]
    pub allow_implausible: bool,
}

/// `[hull]`, units as in the key names.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HullFile {
    /// `lpp_m`: length between perpendiculars, m.
    pub lpp_m: f64,
    /// `breadth_m`: moulded breadth, m.
    pub breadth_m: f64,
    /// `depth_m`, m.
    pub depth_m: f64,
    /// `draft_m`: mean draught, m (from the hydrostatics with `[cross_curves]`).
    pub draft_m: Option<f64>,
    /// `block_coefficient` (default with `[cross_curves]`: displacement / (rho Lpp B d)).
    pub block_coefficient: Option<f64>,
    /// `midship_coefficient`.
    pub midship_coefficient: Option<f64>,
    /// `loa_m`: length over all, m (information).
    pub loa_m: Option<f64>,
    /// `lwl_m`: waterline length, m (default `lpp_m`).
    pub lwl_m: Option<f64>,
    /// `displacement_t`, t (default rho CB Lpp B d).
    pub displacement_t: Option<f64>,
    /// `water_density_t_m3`, t/m^3 (default 1.025).
    pub water_density_t_m3: Option<f64>,
    /// `speed_kn`, kn (default 0 = dead ship).
    pub speed_kn: Option<f64>,
    /// `kg_m`: centre of gravity above keel, m.
    pub kg_m: f64,
    /// `gm_m`: initial GM (free-surface corrected), m; with `[cross_curves]` it is
    /// KM - KG - FSM / displacement and must not be given.
    pub gm_m: Option<f64>,
    /// `free_surface_moment_t_m`: free-surface moment of the tanks, t m (`[cross_curves]` only).
    pub free_surface_moment_t_m: Option<f64>,
    /// `flooding_angle_deg`, deg.
    pub flooding_angle_deg: Option<f64>,
    /// `bilge`: `"round"` (default) or `"sharp"` (weather criterion factor k).
    pub bilge: Option<String>,
    /// `deck_edge_angle_deg`, deg (default: the wall-sided estimate atan(2 (D - d) / B)).
    pub deck_edge_angle_deg: Option<f64>,
}

/// `[bilge_keel]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BilgeKeelFile {
    /// `breadth_ratio`: bBK / B.
    pub breadth_ratio: f64,
    /// `length_ratio`: lBK / Lpp.
    pub length_ratio: f64,
    /// `area_m2`: total bilge keel area Ak of the weather criterion, m^2 (default: two keels,
    /// 2 lBK bBK).
    pub area_m2: Option<f64>,
}

/// `[gz]`: either `heel_deg` + `gz_m` (+ `fit_degree`) or `polynomial`; exclusivity is checked
/// in validation so that the message can name both keys.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GzFile {
    /// `heel_deg`: table heel angles, deg.
    pub heel_deg: Option<Vec<f64>>,
    /// `gz_m`: table righting levers, m.
    pub gz_m: Option<Vec<f64>>,
    /// `fit_degree`: odd degree of the fit (default 5). Signed so that a negative value gets
    /// a range message rather than a serde type error.
    pub fit_degree: Option<i64>,
    /// `polynomial`: odd coefficients c1, c3, ... (GZ in m, heel in rad).
    pub polynomial: Option<Vec<f64>>,
    /// `reference_kg_m`: the KG the lever above belongs to, m (default `hull.kg_m`).
    pub reference_kg_m: Option<f64>,
}

/// `[cross_curves]`: KN by heel (columns) and displacement (rows), with the hydrostatics.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CrossCurvesFile {
    /// `heel_deg`: heel angles, deg.
    pub heel_deg: Vec<f64>,
    /// `displacement_t`: displacements, t, increasing.
    pub displacement_t: Vec<f64>,
    /// `kn_m`: one row of KN (m) per displacement, one value per heel.
    pub kn_m: Vec<Vec<f64>>,
    /// `draft_m`: mean draught per displacement, m.
    pub draft_m: Vec<f64>,
    /// `km_m`: KM per displacement, m.
    pub km_m: Vec<f64>,
    /// `fit_degree`: odd degree of the GZ fit (default 5).
    pub fit_degree: Option<i64>,
}

/// `[geometry]`: the hull as an offsets table (docs/ship-file.md, docs/hull.md).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryFile {
    /// Station positions x from the aft perpendicular, m, strictly increasing.
    pub stations_m: Vec<f64>,
    /// Waterline heights z above the base line, m, strictly increasing up to the deck.
    pub waterlines_m: Vec<f64>,
    /// One row per station, one half-breadth per waterline, m.
    pub half_breadths_m: Vec<Vec<f64>>,
    /// Heel angles of the computed KN / GZ table, deg (default 0 to 90 every 5).
    pub heel_deg: Option<Vec<f64>>,
    /// Odd degree of the GZ fit (default 5).
    pub fit_degree: Option<i64>,
}

/// `[gz_in_waves]`: GZ on one regular wave with the crest and the trough amidships
/// (docs/ship-file.md, docs/method.md "Restoring in waves").
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GzInWavesFile {
    /// Length of the wave along the ship, m.
    pub wave_length_m: f64,
    /// Height (crest to trough) of that wave, m.
    pub wave_height_m: f64,
    /// Heel angles, deg, increasing from 0.
    pub heel_deg: Vec<f64>,
    /// GZ with a crest amidships, m, one per heel.
    pub crest_gz_m: Vec<f64>,
    /// GZ with a trough amidships, m, one per heel.
    pub trough_gz_m: Vec<f64>,
}

/// One `[[condition]]`: a named loading condition.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionFile {
    /// `name`: as in the booklet ("Full load departure").
    pub name: String,
    /// `displacement_t`, t (`[cross_curves]` files; or `draft_m`).
    pub displacement_t: Option<f64>,
    /// `draft_m`, m (`[cross_curves]` files; or `displacement_t`).
    pub draft_m: Option<f64>,
    /// `kg_m`: centre of gravity above keel, m.
    pub kg_m: f64,
    /// `free_surface_moment_t_m`, t m (`[cross_curves]` files).
    pub free_surface_moment_t_m: Option<f64>,
}

/// `[roll]` overrides.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RollFile {
    /// `radius_of_gyration_m`: virtual k' (rigid + added), m.
    pub radius_of_gyration_m: Option<f64>,
    /// `inertia_kg_m2`: total I44 + A44, kg m^2.
    pub inertia_kg_m2: Option<f64>,
    /// `linear_damping`: B1, N m s/rad.
    pub linear_damping: Option<f64>,
    /// `quadratic_damping`: B2, N m s^2/rad^2.
    pub quadratic_damping: Option<f64>,
    /// `cubic_damping`: B3, N m s^3/rad^3 (optional; 0 when B1 and B2 are given without it).
    pub cubic_damping: Option<f64>,
    /// `damping_amplitude_deg`: reference amplitude for the Ikeda split, deg.
    pub damping_amplitude_deg: Option<f64>,
    /// `natural_period_s`: measured natural roll period at the lever's reference KG, s.
    pub natural_period_s: Option<f64>,
    /// `damping_ratio`: measured linear damping ratio zeta (roll decay test).
    pub damping_ratio: Option<f64>,
    /// `roll_back_angle_deg`: phi1 of the weather criterion from a model test, deg.
    pub roll_back_angle_deg: Option<f64>,
}

/// `[waves]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WavesFile {
    /// `heights_m`: a range or a list, m.
    pub heights_m: Option<Heights>,
    /// `period_s`, s (default: the real ship's natural roll period).
    pub period_s: Option<f64>,
    /// `heading_deg`, deg (default 90 = beam seas).
    pub heading_deg: Option<f64>,
    /// `excitation_per_height`: M0 = this * H, N m per m.
    pub excitation_per_height: Option<f64>,
    /// `spectrum`: `"regular"` (default), `"jonswap"` or `"pierson-moskowitz"`.
    pub spectrum: Option<String>,
    /// `peak_period_s`: spectral peak period T_p, s (default: the natural roll period).
    pub peak_period_s: Option<f64>,
    /// `gamma`: JONSWAP peak enhancement (default 3.3).
    pub gamma: Option<f64>,
    /// `realisations`: wave trains per significant height (default 20).
    pub realisations: Option<i64>,
    /// `seed`: seed of the wave trains (default 1).
    pub seed: Option<i64>,
    /// `components`: wave components per train (default 200).
    pub components: Option<i64>,
    /// `wind`: `"none"` (default) or `"steady"` (constant heeling moment W lw1 in the roll
    /// equation).
    pub wind: Option<String>,
}

/// `[wind]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WindFile {
    /// `lateral_area_m2`: projected lateral area A above the waterline, m^2.
    pub lateral_area_m2: f64,
    /// `lever_m`: Z, centre of A to the centre of the underwater lateral area, m.
    pub lever_m: Option<f64>,
    /// `centroid_height_m`: centre of A above the baseline, m (then Z = this - d/2).
    pub centroid_height_m: Option<f64>,
    /// `pressure_pa`: wind pressure P, Pa (default 504).
    pub pressure_pa: Option<f64>,
}

/// `waves.heights_m`: `{ start, stop, step }` or a list of numbers.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum Heights {
    /// `{ start, stop, step }`, m; `stop` included.
    Range(HeightRange),
    /// An explicit list, m.
    List(Vec<f64>),
}

/// `waves.heights_m = { start, stop, step }`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HeightRange {
    /// First height, m.
    pub start: f64,
    /// Last height, m (included within 1e-9 step).
    pub stop: f64,
    /// Increment, m.
    pub step: f64,
}

// Hand-written rather than `#[serde(untagged)]`: untagged enums replace every inner error
// (an unknown key in the range, a string in the list) by "did not match any variant".
impl<'de> Deserialize<'de> for Heights {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct HeightsVisitor;
        impl<'de> Visitor<'de> for HeightsVisitor {
            type Value = Heights;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a list of heights or a table `{ start, stop, step }`")
            }
            fn visit_seq<A: SeqAccess<'de>>(
                self,
                seq: A,
            ) -> std::result::Result<Heights, A::Error> {
                Vec::<f64>::deserialize(de::value::SeqAccessDeserializer::new(seq))
                    .map(Heights::List)
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                map: A,
            ) -> std::result::Result<Heights, A::Error> {
                HeightRange::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(Heights::Range)
            }
        }
        deserializer.deserialize_any(HeightsVisitor)
    }
}

/// `[imo]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ImoFile {
    /// `criteria`: ids of docs/method.md 2.2, checked against `Criterion::from_id` in validation.
    pub criteria: Option<Vec<String>>,
    /// `reference`: `"calm"` or `"same-waves"`.
    pub reference: Option<String>,
}

/// `[basin]`.
/// A basin range as written: two numbers, or a word (only "auto" is valid).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum RangeFile {
    /// [low, high].
    Values(Vec<f64>),
    /// "auto".
    Word(String),
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BasinFile {
    // Vectors, not `[_; 2]`: toml's deserializer silently drops extra elements of a fixed
    // array, so the length is checked in validation instead.
    /// `grid`: [n_roll, n_rate]. Signed so that a negative count gets a range message.
    pub grid: Option<Vec<i64>>,
    /// `roll_range_rad`: [low, high], rad, or "auto".
    pub roll_range_rad: Option<RangeFile>,
    /// `rate_range_rad_s`: [low, high], rad/s, or "auto".
    pub rate_range_rad_s: Option<RangeFile>,
    /// `duration_s`, s.
    pub duration_s: Option<f64>,
    /// `time_step_s`, s.
    pub time_step_s: Option<f64>,
    /// `capsize_angle`: "vanishing" (default) or "flooding".
    pub capsize_angle: Option<String>,
}

/// `[polar]`: settings of `capsize polar`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PolarFile {
    /// `screen_tolerance`: closeness tolerance of the MSC.1/Circ.1228 4.2.3 screens (fraction).
    pub screen_tolerance: Option<f64>,
}

/// What kind of value a key holds, for [`set_key`] and [`set_value`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyKind {
    /// A float.
    Number,
    /// An integer.
    Integer,
    /// Anything else (string, array, table): settable only through [`set_value`].
    Other,
}

/// Every table of the ship file with its keys; `""` is the top level. Kept beside the structs
/// above: a test checks that each listed key deserializes, so the two cannot drift apart.
pub const SCHEMA: &[(&str, &[(&str, KeyKind)])] = {
    use KeyKind::{Integer as I, Number as N, Other as O};
    &[
        ("", &[("name", O)]),
        (
            "hull",
            &[
                ("lpp_m", N),
                ("breadth_m", N),
                ("depth_m", N),
                ("draft_m", N),
                ("block_coefficient", N),
                ("midship_coefficient", N),
                ("loa_m", N),
                ("lwl_m", N),
                ("displacement_t", N),
                ("water_density_t_m3", N),
                ("speed_kn", N),
                ("kg_m", N),
                ("gm_m", N),
                ("flooding_angle_deg", N),
                ("free_surface_moment_t_m", N),
                ("bilge", O),
                ("deck_edge_angle_deg", N),
            ],
        ),
        (
            "cross_curves",
            &[
                ("heel_deg", O),
                ("displacement_t", O),
                ("kn_m", O),
                ("draft_m", O),
                ("km_m", O),
                ("fit_degree", I),
            ],
        ),
        (
            "geometry",
            &[
                ("stations_m", O),
                ("waterlines_m", O),
                ("half_breadths_m", O),
                ("heel_deg", O),
                ("fit_degree", I),
            ],
        ),
        (
            "gz_in_waves",
            &[
                ("wave_length_m", N),
                ("wave_height_m", N),
                ("heel_deg", O),
                ("crest_gz_m", O),
                ("trough_gz_m", O),
            ],
        ),
        (
            "bilge_keel",
            &[("breadth_ratio", N), ("length_ratio", N), ("area_m2", N)],
        ),
        (
            "gz",
            &[
                ("heel_deg", O),
                ("gz_m", O),
                ("fit_degree", I),
                ("polynomial", O),
                ("reference_kg_m", N),
            ],
        ),
        (
            "roll",
            &[
                ("radius_of_gyration_m", N),
                ("inertia_kg_m2", N),
                ("linear_damping", N),
                ("quadratic_damping", N),
                ("cubic_damping", N),
                ("damping_amplitude_deg", N),
                ("natural_period_s", N),
                ("damping_ratio", N),
                ("roll_back_angle_deg", N),
            ],
        ),
        (
            "waves",
            &[
                ("heights_m", O),
                ("period_s", N),
                ("heading_deg", N),
                ("excitation_per_height", N),
                ("spectrum", O),
                ("peak_period_s", N),
                ("gamma", N),
                ("realisations", I),
                ("seed", I),
                ("components", I),
                ("wind", O),
            ],
        ),
        ("imo", &[("criteria", O), ("reference", O)]),
        (
            "basin",
            &[
                ("grid", O),
                ("roll_range_rad", O),
                ("rate_range_rad_s", O),
                ("duration_s", N),
                ("time_step_s", N),
                ("capsize_angle", O),
            ],
        ),
        (
            "wind",
            &[
                ("lateral_area_m2", N),
                ("lever_m", N),
                ("centroid_height_m", N),
                ("pressure_pa", N),
            ],
        ),
        ("polar", &[("screen_tolerance", N)]),
    ]
};

/// The loading conditions of a ship-file table: one `(name, table)` per `[[condition]]`, the
/// table being the file with that condition's displacement (or draught), KG and free-surface
/// moment in `[hull]` and the `[[condition]]` list removed; or the file itself, named by its
/// `name`, when it lists none. `only` keeps the condition of that name.
///
/// With `[cross_curves]` a condition may give any displacement of the table; a `[gz]` table
/// belongs to one displacement, so its conditions may change KG only (GM and GZ follow, as with
/// `--set hull.kg_m`).
pub fn condition_tables(
    root: &toml::Table,
    origin: &str,
    only: Option<&str>,
) -> Result<Vec<(String, toml::Table)>> {
    let file_name = root
        .get("name")
        .and_then(|v| v.as_str())
        .unwrap_or("ship")
        .to_string();
    let Some(list) = root.get("condition") else {
        if let Some(n) = only {
            return Err(input_err!(
                "{origin}: `--condition {n}`: the file lists no `[[condition]]`"
            ));
        }
        return Ok(vec![(file_name, root.clone())]);
    };
    let Some(items) = list.as_array() else {
        return Err(input_err!(
            "{origin}: `condition` must be an array of tables `[[condition]]`; found a {}",
            list.type_str()
        ));
    };
    if items.is_empty() {
        return Err(input_err!(
            "{origin}: `[[condition]]` is empty; give at least one condition or none at all"
        ));
    }
    // `[geometry]` gives KN over displacement as `[cross_curves]` do.
    let cross = root.contains_key("cross_curves") || root.contains_key("geometry");
    let mut out: Vec<(String, toml::Table)> = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let cond: ConditionFile = item.clone().try_into().map_err(|e: toml::de::Error| {
            input_err!(
                "{origin}: `condition[{i}]`: {}",
                e.to_string().trim_end().replace('\n', " ")
            )
        })?;
        crate::ship::check_label(origin, &format!("condition[{i}].name"), &cond.name)?;
        let at = |key: &str| format!("{origin}: `condition[{i}].{key}` (\"{}\")", cond.name);
        if out.iter().any(|(n, _)| *n == cond.name) {
            return Err(input_err!(
                "{}: the name is used twice; each condition needs its own",
                at("name")
            ));
        }
        if !(cond.kg_m.is_finite() && cond.kg_m > 0.0) {
            return Err(input_err!(
                "{} must be positive; found {}",
                at("kg_m"),
                cond.kg_m
            ));
        }
        let mut t = root.clone();
        t.remove("condition");
        if cross {
            match (cond.displacement_t, cond.draft_m) {
                (Some(_), Some(_)) => {
                    return Err(input_err!(
                        "{} and `draft_m` both fix the condition; give one of them",
                        at("displacement_t")
                    ));
                }
                (None, None) => {
                    return Err(input_err!(
                        "{} (or `draft_m`) is missing",
                        at("displacement_t")
                    ));
                }
                _ => {}
            }
            if let Some(h) = t.get_mut("hull").and_then(|h| h.as_table_mut()) {
                h.remove("displacement_t");
                h.remove("draft_m");
                h.remove("free_surface_moment_t_m");
            }
            if let Some(v) = cond.displacement_t {
                set_plain_key(&mut t, "hull.displacement_t", v)?;
            }
            if let Some(v) = cond.draft_m {
                set_plain_key(&mut t, "hull.draft_m", v)?;
            }
            if let Some(v) = cond.free_surface_moment_t_m {
                set_plain_key(&mut t, "hull.free_surface_moment_t_m", v)?;
            }
            set_plain_key(&mut t, "hull.kg_m", cond.kg_m)?;
        } else {
            for (key, given) in [
                ("displacement_t", cond.displacement_t.is_some()),
                ("draft_m", cond.draft_m.is_some()),
                (
                    "free_surface_moment_t_m",
                    cond.free_surface_moment_t_m.is_some(),
                ),
            ] {
                if given {
                    return Err(input_err!(
                        "{} needs `[cross_curves]`: a `[gz]` table belongs to one displacement and its GM is already free-surface corrected, so a condition can only change `kg_m`",
                        at(key)
                    ));
                }
            }
            set_key(&mut t, "hull.kg_m", cond.kg_m)?;
        }
        out.push((cond.name, t));
    }
    if let Some(n) = only {
        let names: Vec<String> = out.iter().map(|(k, _)| format!("\"{k}\"")).collect();
        out.retain(|(k, _)| k == n);
        if out.is_empty() {
            return Err(input_err!(
                "{origin}: `--condition {n}` names no `[[condition]]`; the file has {}",
                names.join(", ")
            ));
        }
    }
    Ok(out)
}

/// The key under which `--allow-implausible` travels in a ship-file table from the command line
/// to validation (as `--grid` travels in `basin.grid`), so every case built from the table (sweep
/// cases, kg-limit displacements, shards) carries it. A ship file cannot set it: accepting an
/// impossible input is a choice made on the command line, where it is recorded.
pub const ALLOW_IMPLAUSIBLE_KEY: &str = "--allow-implausible";

/// Mark a table so that impossible inputs are accepted as warnings (`--allow-implausible`).
pub fn allow_implausible(table: &mut toml::Table) {
    table.insert(
        ALLOW_IMPLAUSIBLE_KEY.to_string(),
        toml::Value::Boolean(true),
    );
}

/// Parse the text of a ship file (as a user wrote it) into a raw table: [`parse_table`], and the
/// command-line-only key [`ALLOW_IMPLAUSIBLE_KEY`] refused.
pub fn parse_file_table(text: &str, origin: &str) -> Result<toml::Table> {
    let table = parse_table(text, origin)?;
    if table.contains_key(ALLOW_IMPLAUSIBLE_KEY) {
        return Err(input_err!(
            "{origin}: `{ALLOW_IMPLAUSIBLE_KEY}` is a command-line flag, not a ship-file key: remove it from the file and pass it on the command line"
        ));
    }
    Ok(table)
}

/// Parse TOML text into a raw table. Syntax errors carry `origin` and toml's line and column.
pub fn parse_table(text: &str, origin: &str) -> Result<toml::Table> {
    text.parse::<toml::Table>()
        .map_err(|e| input_err!("{origin}: {}", e.to_string().trim_end()))
}

/// Parse TOML text straight into a [`ShipFile`]. Unlike going through [`parse_table`], type
/// errors and unknown keys then also carry the line and column.
pub fn parse_ship_file(text: &str, origin: &str) -> Result<ShipFile> {
    toml::from_str::<ShipFile>(text)
        .map_err(|e| input_err!("{origin}: {}", e.to_string().trim_end()))
}

/// Deserialize a raw table (possibly edited with [`set_key`]) into a [`ShipFile`].
pub fn ship_file_from_table(mut table: toml::Table, origin: &str) -> Result<ShipFile> {
    let allow = table
        .remove(ALLOW_IMPLAUSIBLE_KEY)
        .is_some_and(|v| v.as_bool() == Some(true));
    // toml's Display of a value-deserialization error is "message\nin `key.path`".
    let mut file = table
        .try_into::<ShipFile>()
        .map_err(|e| input_err!("{origin}: {}", e.to_string().trim_end().replace('\n', " ")))?;
    file.allow_implausible = allow;
    Ok(file)
}

/// Look up `table.key` in [`SCHEMA`]; the error names the key and lists the valid ones.
fn key_kind(dotted: &str) -> Result<(&str, &str, KeyKind)> {
    let tables = || {
        SCHEMA
            .iter()
            .filter(|(t, _)| !t.is_empty())
            .map(|(t, _)| format!("`{t}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some((table, key)) = dotted.split_once('.') else {
        return Err(input_err!(
            "`{dotted}`: expected a key of the form `table.key`; tables: {}",
            tables()
        ));
    };
    let Some((_, keys)) = SCHEMA.iter().find(|(t, _)| !t.is_empty() && *t == table) else {
        return Err(input_err!(
            "`{dotted}`: unknown table `{table}`; valid tables: {}",
            tables()
        ));
    };
    match keys.iter().find(|(k, _)| *k == key) {
        Some((_, kind)) => Ok((table, key, *kind)),
        None => Err(input_err!(
            "`{dotted}`: unknown key `{key}` in `[{table}]`; valid keys: {}",
            keys.iter()
                .map(|(k, _)| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

/// Set `table.key` to `value` (any TOML value), creating the table if absent. The key must be
/// one of [`SCHEMA`]; the value's type is checked later, when the table is deserialized.
pub fn set_value(root: &mut toml::Table, dotted: &str, value: toml::Value) -> Result<()> {
    let (table, key, _) = key_kind(dotted)?;
    let entry = root
        .entry(table.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let Some(sub) = entry.as_table_mut() else {
        return Err(input_err!(
            "`{table}` must be a table to set `{dotted}`; found a {}",
            entry.type_str()
        ));
    };
    sub.insert(key.to_string(), value);
    Ok(())
}

/// The two keys of the loading condition that move together (docs/method.md, "Loading
/// condition"): setting one sets the other, GM - GM0 = -(KG - KG0).
pub const CONDITION_KEYS: [&str; 2] = ["hull.kg_m", "hull.gm_m"];

/// Set a numeric key by dotted path (`bilge_keel.breadth_ratio`, `hull.kg_m`, `gz.fit_degree`),
/// creating the table if absent. Unknown or non-numeric keys are rejected with the list of the
/// table's numeric keys; integer keys get a TOML integer.
///
/// `hull.kg_m` and `hull.gm_m` are one loading condition: setting either moves the other by the
/// same amount the other way (GM = GM0 - (KG - KG0)), and the `[gz]` lever is first pinned to
/// the KG it was given for (`gz.reference_kg_m`, if the file does not say), so the GZ curve
/// follows too. Nothing keeps a stale GM or GZ.
pub fn set_key(root: &mut toml::Table, dotted: &str, value: f64) -> Result<()> {
    // A hull's GM is computed (KM - KG - FSM / displacement): a GM set here would only be
    // warned about and replaced by the hull's, and the run would answer for another GM.
    if dotted == "hull.gm_m" && root.contains_key("geometry") {
        return Err(input_err!(
            "`hull.gm_m` = {value} cannot be set on a ship with `[geometry]`: its GM is computed from the hull as KM - KG - FSM / displacement, so the value would be ignored; set `hull.kg_m` instead (KG = KM - GM - FSM / displacement, with KM from `capsize hydrostatics`)"
        ));
    }
    if CONDITION_KEYS.contains(&dotted) && value.is_finite() {
        set_condition(root, dotted, value)?;
    }
    set_plain_key(root, dotted, value)
}

/// A number from the raw table (integers count: `kg_m = 3` means 3.0 m).
fn number_at(root: &toml::Table, table: &str, key: &str) -> Option<f64> {
    let v = root.get(table)?.as_table()?.get(key)?;
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// The partner of a loading-condition key and the reference pin (see [`set_key`]).
fn set_condition(root: &mut toml::Table, dotted: &str, value: f64) -> Result<()> {
    let (Some(kg0), Some(gm0)) = (
        number_at(root, "hull", "kg_m"),
        number_at(root, "hull", "gm_m"),
    ) else {
        // Validation names whichever of the two is missing or not a number.
        return Ok(());
    };
    if root.get("gz").and_then(|g| g.as_table()).is_some()
        && number_at(root, "gz", "reference_kg_m").is_none()
    {
        set_plain_key(root, "gz.reference_kg_m", kg0)?;
    }
    if dotted == "hull.kg_m" {
        set_plain_key(root, "hull.gm_m", gm0 - (value - kg0))
    } else {
        set_plain_key(root, "hull.kg_m", kg0 - (value - gm0))
    }
}

/// Set several numeric keys of one case. `hull.kg_m` and `hull.gm_m` describe one loading
/// condition, so at most one of them may be set.
pub fn set_keys(root: &mut toml::Table, sets: &[(String, f64)]) -> Result<()> {
    check_condition_keys(sets.iter().map(|(k, _)| k.as_str()))?;
    for (key, value) in sets {
        set_key(root, key, *value)?;
    }
    Ok(())
}

/// Refuse a case that sets both `hull.kg_m` and `hull.gm_m`: they are one quantity
/// (GM = KM - KG), so the second would silently undo the first.
pub fn check_condition_keys<'a>(keys: impl IntoIterator<Item = &'a str>) -> Result<()> {
    let keys: Vec<&str> = keys.into_iter().collect();
    if CONDITION_KEYS.iter().all(|k| keys.contains(k)) {
        return Err(input_err!(
            "`hull.kg_m` and `hull.gm_m` are set together; they are one loading condition \
             (GM = GM0 - (KG - KG0)), so set only one of them"
        ));
    }
    Ok(())
}

fn set_plain_key(root: &mut toml::Table, dotted: &str, value: f64) -> Result<()> {
    let (table, _, kind) = key_kind(dotted)?;
    let numeric = || {
        SCHEMA
            .iter()
            .find(|(t, _)| *t == table)
            .map(|(_, keys)| {
                keys.iter()
                    .filter(|(_, k)| *k != KeyKind::Other)
                    .map(|(k, _)| format!("`{table}.{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default()
    };
    let toml_value = match kind {
        KeyKind::Number => {
            if !value.is_finite() {
                return Err(input_err!(
                    "`{dotted}` must be a finite number; found {value}"
                ));
            }
            toml::Value::Float(value)
        }
        KeyKind::Integer => {
            // 2^53: beyond this an f64 no longer holds every integer exactly.
            if !value.is_finite() || value.fract() != 0.0 || value.abs() > 9.007_199_254_740_992e15
            {
                return Err(input_err!("`{dotted}` must be an integer; found {value}"));
            }
            toml::Value::Integer(value as i64)
        }
        KeyKind::Other => {
            let list = numeric();
            return Err(input_err!(
                "`{dotted}` is not a numeric key; numeric keys of `[{table}]`: {}",
                if list.is_empty() {
                    "none".to_string()
                } else {
                    list
                }
            ));
        }
    };
    set_value(root, dotted, toml_value)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
name = "t"
[hull]
lpp_m = 45
breadth_m = 9.0
depth_m = 4.0
draft_m = 2.6
block_coefficient = 0.65
kg_m = 2.9
gm_m = 0.9
[gz]
polynomial = [0.9, -0.5]
"#;

    #[test]
    fn integers_are_accepted_for_floats() {
        // `lpp_m = 45` is a TOML integer; a naval architect expects it to mean 45.0 m.
        let f = parse_ship_file(MINIMAL, "t.toml").expect("minimal file parses");
        assert_eq!(f.hull.lpp_m, 45.0);
        assert!(f.waves.is_none() && f.basin.is_none());
    }

    #[test]
    fn syntax_error_carries_file_line_and_column() {
        let text = "name = \"t\"\n[hull\n";
        let e = parse_table(text, "bad.toml").unwrap_err().to_string();
        assert!(e.starts_with("bad.toml: "), "{e}");
        assert!(e.contains("line 2"), "{e}");
        assert!(e.contains("column"), "{e}");
    }

    #[test]
    fn unknown_key_names_table_and_valid_keys() {
        let text = MINIMAL.replace("lpp_m = 45", "lpp = 45");
        let e = parse_ship_file(&text, "t.toml").unwrap_err().to_string();
        assert!(
            e.contains("unknown field `lpp`") && e.contains("`lpp_m`"),
            "{e}"
        );
        assert!(e.contains("line 4"), "{e}");

        let mut table = parse_table(&text, "t.toml").unwrap();
        let e = ship_file_from_table(table.clone(), "t.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("t.toml: ") && e.contains("`lpp`") && e.contains("in `hull`"),
            "{e}"
        );
        assert!(!e.contains('\n'), "{e}");

        // A missing required table is named.
        table.remove("hull");
        let e = ship_file_from_table(table, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing field `hull`"), "{e}");
    }

    #[test]
    fn heights_range_or_list() {
        let with = |h: &str| format!("{MINIMAL}[waves]\nheights_m = {h}\n");
        let f = parse_ship_file(&with("{ start = 0.0, stop = 2.0, step = 0.5 }"), "t").unwrap();
        match f.waves.unwrap().heights_m.unwrap() {
            Heights::Range(r) => assert_eq!((r.start, r.stop, r.step), (0.0, 2.0, 0.5)),
            other => panic!("expected a range, got {other:?}"),
        }
        let f = parse_ship_file(&with("[0, 0.5, 1.25]"), "t").unwrap();
        match f.waves.unwrap().heights_m.unwrap() {
            Heights::List(l) => assert_eq!(l, vec![0.0, 0.5, 1.25]),
            other => panic!("expected a list, got {other:?}"),
        }
        // Inner errors survive (an untagged enum would hide them).
        let e = parse_ship_file(&with("{ start = 0.0, stop = 2.0, stap = 0.5 }"), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `stap`"), "{e}");
        let e = parse_ship_file(&with("\"big\""), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("a list of heights"), "{e}");
    }

    #[test]
    fn set_key_creates_tables_and_types_integers() {
        let mut t = parse_table(MINIMAL, "t").unwrap();
        set_key(&mut t, "bilge_keel.breadth_ratio", 0.02).unwrap();
        set_key(&mut t, "bilge_keel.length_ratio", 0.25).unwrap();
        set_key(&mut t, "hull.kg_m", 3.1).unwrap();
        set_key(&mut t, "gz.fit_degree", 7.0).unwrap();
        set_key(&mut t, "waves.period_s", 7.8).unwrap();
        set_key(&mut t, "roll.linear_damping", 5.0e5).unwrap();
        assert_eq!(t["gz"]["fit_degree"], toml::Value::Integer(7));
        let f = ship_file_from_table(t, "t").unwrap();
        assert_eq!(f.bilge_keel.as_ref().unwrap().breadth_ratio, 0.02);
        assert_eq!(f.hull.kg_m, 3.1);
        assert_eq!(f.gz.unwrap().fit_degree, Some(7));
        assert_eq!(f.waves.unwrap().period_s, Some(7.8));
        assert_eq!(f.roll.unwrap().linear_damping, Some(5.0e5));
    }

    #[test]
    fn kg_and_gm_move_together_and_pin_the_lever() {
        // MINIMAL: KG 2.9 m, GM 0.9 m. Raising KG by 0.6 m lowers GM by 0.6 m (docs/method.md
        // section 7), and the lever stays at the KG it was given for.
        let mut t = parse_table(MINIMAL, "t").unwrap();
        set_key(&mut t, "hull.kg_m", 3.5).unwrap();
        let f = ship_file_from_table(t, "t").unwrap();
        assert_eq!(f.hull.kg_m, 3.5);
        let gm = f.hull.gm_m.unwrap();
        assert!((gm - 0.3).abs() < 1e-12, "{gm}");
        assert_eq!(f.gz.as_ref().unwrap().reference_kg_m, Some(2.9));

        // A GM change alone is the same thing: dKG = -dGM.
        let mut t = parse_table(MINIMAL, "t").unwrap();
        set_key(&mut t, "hull.gm_m", 1.2).unwrap();
        let f = ship_file_from_table(t, "t").unwrap();
        assert!((f.hull.kg_m - 2.6).abs() < 1e-12, "{}", f.hull.kg_m);
        assert_eq!(f.gz.as_ref().unwrap().reference_kg_m, Some(2.9));

        // A reference the file gives is kept.
        let mut t = parse_table(
            &MINIMAL.replace("[gz]\n", "[gz]\nreference_kg_m = 3.0\n"),
            "t",
        )
        .unwrap();
        set_key(&mut t, "hull.kg_m", 3.2).unwrap();
        assert_eq!(
            ship_file_from_table(t, "t")
                .unwrap()
                .gz
                .unwrap()
                .reference_kg_m,
            Some(3.0)
        );

        let e = set_keys(
            &mut parse_table(MINIMAL, "t").unwrap(),
            &[("hull.kg_m".into(), 3.0), ("hull.gm_m".into(), 0.8)],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`hull.kg_m` and `hull.gm_m`") && e.contains("only one"),
            "{e}"
        );
    }

    #[test]
    fn set_key_rejections_name_the_key() {
        let mut t = parse_table(MINIMAL, "t").unwrap();
        let e = set_key(&mut t, "bilge_keel.breadth", 0.02)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`bilge_keel.breadth`") && e.contains("`breadth_ratio`"),
            "{e}"
        );
        let e = set_key(&mut t, "keel.breadth_ratio", 0.02)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown table `keel`") && e.contains("`bilge_keel`"),
            "{e}"
        );
        let e = set_key(&mut t, "gz.fit_degree", 5.5)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`gz.fit_degree` must be an integer; found 5.5"),
            "{e}"
        );
        let e = set_key(&mut t, "imo.reference", 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a numeric key") && e.contains("none"), "{e}");
        let e = set_key(&mut t, "gz.polynomial", 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`gz.fit_degree`"), "{e}");
        let e = set_key(&mut t, "hull.kg_m", f64::NAN)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`hull.kg_m` must be a finite number; found NaN"),
            "{e}"
        );
        let e = set_key(&mut t, "name", 1.0).unwrap_err().to_string();
        assert!(e.contains("`table.key`"), "{e}");
    }

    #[test]
    fn schema_matches_structs() {
        // Every numeric key of SCHEMA must deserialize into the structs: set each to 1 on the
        // minimal file and check the file still parses (an unknown field would fail).
        for (table, keys) in SCHEMA {
            for (key, kind) in *keys {
                if *kind == KeyKind::Other {
                    continue;
                }
                let mut t = parse_table(MINIMAL, "t").unwrap();
                let dotted = format!("{table}.{key}");
                set_key(&mut t, &dotted, 1.0).unwrap();
                if let Err(e) = ship_file_from_table(t, "t") {
                    // `[bilge_keel]` needs both ratios, `[wind]` its area and `[cross_curves]`
                    // its tables; anything else is a drift.
                    assert!(e.to_string().contains("missing field"), "{dotted}: {e}");
                    assert!(
                        [
                            "bilge_keel",
                            "wind",
                            "cross_curves",
                            "geometry",
                            "gz_in_waves"
                        ]
                        .contains(table),
                        "{dotted}: {e}"
                    );
                }
            }
        }
    }
}
