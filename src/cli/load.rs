//! What every command does first: read the ship file, apply `--set` overrides, validate, build
//! the roll model; and the conventions and helpers their outputs share.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::cli::{self, RunFlags};
use crate::roll::RollModel;
use crate::ship::file as shipfile;
use crate::ship::{self, Reference, Ship};
use crate::{Error, Result, input_err};

/// The forcing-phase convention, written into every output that depends on it.
pub const FORCING_CONVENTION: &str = "M0 cos(omega_e t), phase 0 at t = 0; initial conditions at cell centres; capsize when |phi| > phi_v after any RK4 step (the initial state itself is not tested: docs/method.md section 4, the convention of the independent C safe-basin solver capsize is validated against, section 12); with `waves.wind = \"steady\"` the constant heeling moment W lw1 (heel positive to leeward) is added to the right side and the windward capsize angle is the windward unstable equilibrium, beyond -phi_v";

pub use crate::stability::intact::NO_WIND;

pub(crate) fn origin(path: &Path) -> String {
    path.display().to_string()
}

/// Read a ship file into a TOML table (the layer where overrides are applied).
/// Lower-case hex SHA-256 of the ship file's bytes, as `summary.json` records it
/// (`ship_sha256`) and `check` compares it.
pub fn ship_sha256(path: &Path) -> Result<String> {
    Ok(crate::study::shard::sha256_hex(
        ship::read_text(path)?.as_bytes(),
    ))
}

pub fn read_table(path: &Path) -> Result<toml::Table> {
    let text = ship::read_text(path)?;
    shipfile::parse_file_table(&text, &origin(path))
}

/// `--allow-implausible`: mark the table (see [`shipfile::ALLOW_IMPLAUSIBLE_KEY`]) and record
/// the flag among the overrides.
pub fn apply_allow_implausible(
    table: &mut toml::Table,
    allow: bool,
    applied: &mut BTreeMap<String, String>,
) {
    if allow {
        shipfile::allow_implausible(table);
        applied.insert("--allow-implausible".into(), "true".into());
    }
}

/// Apply command-line overrides to the ship-file table, so the ship file's own validation checks
/// them; the flags' formats were checked by the parsers in [`cli`].
pub fn apply_overrides(
    table: &mut toml::Table,
    run: &RunFlags,
    heights: Option<&str>,
) -> Result<BTreeMap<String, String>> {
    let mut applied = BTreeMap::new();
    if let Some(g) = &run.grid {
        // The cell-count limit (and the memory it would need) is checked with the ship file's
        // own `basin.grid` rule.
        let [a, b] = cli::parse_grid(g)?;
        shipfile::set_value(
            table,
            "basin.grid",
            toml::Value::Array(vec![(a as i64).into(), (b as i64).into()]),
        )?;
        applied.insert("--grid".into(), g.clone());
    }
    if let Some(d) = run.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(input_err!(
                "`--duration` must be a positive number of seconds; found {d}"
            ));
        }
        shipfile::set_key(table, "basin.duration_s", d)?;
        applied.insert("--duration".into(), d.to_string());
    }
    if let Some(dt) = run.time_step {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(input_err!(
                "`--time-step` must be a positive number of seconds; found {dt}"
            ));
        }
        shipfile::set_key(table, "basin.time_step_s", dt)?;
        applied.insert("--time-step".into(), dt.to_string());
    }
    if let Some(h) = heights {
        let values = cli::parse_values("--heights", h)?;
        shipfile::set_value(
            table,
            "waves.heights_m",
            toml::Value::Array(values.into_iter().map(toml::Value::Float).collect()),
        )?;
        applied.insert("--heights".into(), h.to_string());
    }
    Ok(applied)
}

/// Parse one `--set KEY=VALUE` of a single-case command.
pub fn parse_single_set(s: &str) -> Result<(String, f64)> {
    let (key, value) = s.split_once('=').ok_or_else(|| {
        input_err!("`--set` must be `KEY=VALUE` (e.g. `hull.kg_m=3.2`); found `{s}`")
    })?;
    let key = key.trim();
    if key.is_empty() {
        return Err(input_err!("`--set` has no key before `=` in `{s}`"));
    }
    if value.contains([',', ':']) {
        return Err(input_err!(
            "`--set {key}` takes one value here; found `{}` (several values are a study: `capsize sweep`)",
            value.trim()
        ));
    }
    let values = cli::parse_values(&format!("--set {key}"), value)?;
    Ok((key.to_string(), values[0]))
}

/// Apply `--set KEY=VALUE` flags to the ship-file table (each key once; `hull.kg_m` and
/// `hull.gm_m` not both), recording them in `applied` as `--set KEY`, and
/// `--allow-implausible`.
pub fn apply_sets(
    table: &mut toml::Table,
    flags: &cli::SetFlags,
    applied: &mut BTreeMap<String, String>,
) -> Result<()> {
    apply_allow_implausible(table, flags.allow_implausible, applied);
    let parsed: Vec<(String, f64)> = flags
        .set
        .iter()
        .map(|s| parse_single_set(s))
        .collect::<Result<_>>()?;
    for (i, (k, _)) in parsed.iter().enumerate() {
        if parsed[..i].iter().any(|(j, _)| j == k) {
            return Err(input_err!("`--set {k}` is given twice"));
        }
    }
    shipfile::set_keys(table, &parsed)?;
    for (k, v) in parsed {
        applied.insert(format!("--set {k}"), v.to_string());
    }
    Ok(())
}

/// Load and validate a ship with command-line overrides.
pub fn load_ship(
    path: &Path,
    run: &RunFlags,
    heights: Option<&str>,
    sets: &cli::SetFlags,
    condition: Option<&str>,
) -> Result<(Ship, BTreeMap<String, String>)> {
    let mut applied = BTreeMap::new();
    let mut table = select_condition(read_table(path)?, &origin(path), condition, &mut applied)?;
    applied.extend(apply_overrides(&mut table, run, heights)?);
    apply_sets(&mut table, sets, &mut applied)?;
    let ship = ship::from_table(table, &origin(path)).map_err(|e| name_flags(e, &applied))?;
    Ok((ship, applied))
}

/// The ship-file table of the loading condition `only` (a `[[condition]]` by name, recorded in
/// `applied` as `--condition`), or the file's own condition, its `[hull]`, when `only` is None.
/// Overrides and `--set` apply on top of it.
pub fn select_condition(
    table: toml::Table,
    origin: &str,
    only: Option<&str>,
    applied: &mut BTreeMap<String, String>,
) -> Result<toml::Table> {
    let Some(name) = only else {
        return Ok(table);
    };
    let (_, t) = shipfile::condition_tables(&table, origin, Some(name))?
        .into_iter()
        .next()
        .ok_or_else(|| crate::input_err!("{origin}: `--condition {name}` names no condition"))?;
    applied.insert("--condition".to_string(), name.to_string());
    Ok(t)
}

/// The ship-file key each override flag sets.
const FLAG_KEYS: [(&str, &str); 4] = [
    ("--grid", "basin.grid"),
    ("--duration", "basin.duration_s"),
    ("--time-step", "basin.time_step_s"),
    ("--heights", "waves.heights_m"),
];

/// A validation error about a key that a flag set names the flag too, so the user knows which
/// of their inputs to change.
pub(crate) fn name_flags(e: Error, applied: &BTreeMap<String, String>) -> Error {
    match e {
        Error::Input(mut msg) => {
            for (flag, key) in FLAG_KEYS {
                if let Some(value) = applied.get(flag)
                    && msg.contains(&format!("`{key}"))
                {
                    msg.push_str(&format!(" (`{key}` was set by `{flag}` {value})"));
                }
            }
            for (flag, value) in applied {
                let Some(key) = flag.strip_prefix("--set ") else {
                    continue;
                };
                if msg.contains(&format!("`{key}`")) {
                    msg.push_str(&format!(" (`{key}` was set by `--set {key}={value}`)"));
                }
                let partner = shipfile::CONDITION_KEYS.iter().find(|k| **k != key);
                if shipfile::CONDITION_KEYS.contains(&key)
                    && let Some(p) = partner
                    && msg.contains(&format!("`{p}`"))
                {
                    msg.push_str(&format!(
                        " (`{p}` follows `--set {key}={value}`: GM = GM0 - (KG - KG0))"
                    ));
                }
            }
            Error::Input(msg)
        }
        other => other,
    }
}

/// Build the roll model; input errors found there (a GZ fit without a vanishing angle, a
/// singular criteria set) name the ship file like every other input error.
pub fn build_model(ship: &Ship, path: &Path) -> Result<RollModel> {
    RollModel::build(ship).map_err(|e| match e {
        // A plausibility warning is often the cause (heel in radians, GZ in cm): say it here,
        // since the warnings of a model that was never built reach no other output.
        Error::Input(msg) if !ship.warnings.is_empty() => Error::Input(format!(
            "{}: {msg} (likely cause: {})",
            origin(path),
            ship.warnings.join("; ")
        )),
        Error::Input(msg) => Error::Input(format!("{}: {msg}", origin(path))),
        other => other,
    })
}

pub(crate) fn default_out(path: &Path, suffix: &str) -> PathBuf {
    PathBuf::from("capsize-out").join(format!("{}{suffix}", out_stem(path)))
}

/// The file stem a default output folder is named after: leading dots dropped, so that a ship
/// file named `.toml` or `..toml` cannot make the folder `capsize-out/.` (the parent of every
/// other ship's folder) or a hidden one; `ship` when nothing is left.
fn out_stem(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = stem.trim_start_matches('.');
    if stem.is_empty() {
        "ship".to_string()
    } else {
        stem.to_string()
    }
}

pub(crate) fn to_json<T: Serialize>(value: &T) -> Result<String> {
    serde_json::to_string_pretty(value)
        .map(|mut s| {
            s.push('\n');
            s
        })
        .map_err(|e| Error::Internal(format!("cannot serialise JSON: {e}")))
}

pub(crate) fn reference_label(reference: Reference) -> &'static str {
    match reference {
        Reference::Calm => "IMO minimum ship in calm water (H = 0)",
        Reference::SameWaves => "IMO minimum ship in the same waves",
    }
}

/// The conventions every summary states.
#[derive(Debug, Serialize)]
pub struct Conventions {
    forcing: &'static str,
    reference: &'static str,
    units: &'static str,
    grid: &'static str,
    g_m_s2: f64,
    survival_rule: &'static str,
}

pub(crate) fn conventions(reference: Reference) -> Conventions {
    Conventions {
        forcing: FORCING_CONVENTION,
        reference: reference_label(reference),
        units: "SI inside (m, kg, s, rad, N); areas of safe sets in rad^2/s; percentages of the IMO minimum ship's safe area",
        grid: "cell-centred grid; CSV rows by roll rate (top row = highest rate), columns by roll (lowest first)",
        g_m_s2: crate::G,
        survival_rule: "the ship survives at H while mean_pct = (total_pct + covered_pct)/2 >= 100 (docs/method.md section 5)",
    }
}

/// `-<condition>` for a default output directory when `--condition` chose a loading condition
/// (so that two conditions of one file do not write to one folder), else empty.
pub(crate) fn condition_suffix(applied: &BTreeMap<String, String>) -> String {
    applied
        .get("--condition")
        .map_or(String::new(), |n| format!("-{}", folder_name(n)))
}

/// A condition name as a folder name: letters and digits kept, everything else `_`.
pub(crate) fn folder_name(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    let s = s.trim_matches('_').to_string();
    if s.is_empty() {
        "condition".to_string()
    } else {
        s
    }
}

/// Every loading condition of a ship file (or the file itself when it lists none), each with
/// the command-line overrides applied and validated; `true` when the file lists `[[condition]]`.
#[allow(clippy::type_complexity)]
pub fn load_conditions(
    path: &Path,
    run: &RunFlags,
    heights: Option<&str>,
    sets: &cli::SetFlags,
    only: Option<&str>,
) -> Result<(bool, Vec<(String, Ship, BTreeMap<String, String>)>)> {
    let (listed, all) = load_condition_tables(path, run, heights, sets, only)?;
    Ok((
        listed,
        all.into_iter()
            .map(|c| (c.name, c.ship, c.overrides))
            .collect(),
    ))
}

/// One loading condition as [`load_condition_tables`] resolves it.
pub struct Condition {
    /// Its name (the file's `name` when it lists no `[[condition]]`).
    pub name: String,
    /// The ship-file table with the condition and the overrides applied, as validated.
    pub table: toml::Table,
    /// The validated ship.
    pub ship: Ship,
    /// The overrides applied (flag -> value as given).
    pub overrides: BTreeMap<String, String>,
}

/// [`load_conditions`] with the resolved ship-file table of each condition (what a partial
/// result records to rebuild the same ship).
pub fn load_condition_tables(
    path: &Path,
    run: &RunFlags,
    heights: Option<&str>,
    sets: &cli::SetFlags,
    only: Option<&str>,
) -> Result<(bool, Vec<Condition>)> {
    let root = read_table(path)?;
    let listed = root.contains_key("condition");
    let mut out = Vec::new();
    for (name, mut table) in shipfile::condition_tables(&root, &origin(path), only)? {
        let mut applied = apply_overrides(&mut table, run, heights)?;
        apply_sets(&mut table, sets, &mut applied)?;
        let ship = ship::from_table(table.clone(), &origin(path))
            .map_err(|e| name_flags(e, &applied))
            .map_err(|e| match e {
                Error::Input(m) if listed => Error::Input(format!("condition \"{name}\": {m}")),
                e => e,
            })?;
        out.push(Condition {
            name,
            table,
            ship,
            overrides: applied,
        });
    }
    Ok((listed, out))
}
