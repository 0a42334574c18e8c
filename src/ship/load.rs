//! One way in for a ship file: read it once, hash those bytes, choose the loading condition,
//! apply the command line's overrides and validate (docs/ship-file.md).

use std::collections::BTreeMap;
use std::path::Path;

use sha2::{Digest, Sha256};

use super::file as shipfile;
use super::flags::{parse_grid, parse_values};
use super::{Ship, from_table, read_text};
use crate::{Error, Result, input_err};

/// Which loading conditions of a ship file a command loads.
#[derive(Debug, Clone, Copy)]
pub enum Conditions<'a> {
    /// One ship: the `[[condition]]` of this name (recorded among the overrides as
    /// `--condition`), or with `None` the file's own condition, its `[hull]`.
    One(Option<&'a str>),
    /// Every `[[condition]]` of the file (only the one named, if any), or the file itself when
    /// it lists none; a validation error names its condition.
    Every(Option<&'a str>),
}

impl Default for Conditions<'_> {
    fn default() -> Self {
        Conditions::One(None)
    }
}

/// Applies the settings an earlier run recorded to a condition's table.
pub type Recorded<'a> = &'a mut dyn FnMut(&mut toml::Table) -> Result<()>;

/// The command line's changes to a ship file, as given; [`load`] checks them, in this order:
/// the condition, `recorded`, `--grid`, `--duration`, `--time-step`, `--heights`,
/// `--allow-implausible`, `--set`.
#[derive(Default)]
pub struct Overrides<'a> {
    /// The loading condition(s).
    pub conditions: Conditions<'a>,
    /// Settings an earlier run recorded (`check`'s baseline), applied to each condition's table
    /// before the flags, which override them.
    pub recorded: Option<Recorded<'a>>,
    /// `--grid N|N1xN2`: `basin.grid`.
    pub grid: Option<&'a str>,
    /// `--duration S`: `basin.duration_s`.
    pub duration_s: Option<f64>,
    /// `--time-step S`: `basin.time_step_s`.
    pub time_step_s: Option<f64>,
    /// `--heights LIST|a:b:c`: `waves.heights_m`.
    pub heights: Option<&'a str>,
    /// `--set KEY=VALUE`, one value each (a study's multi-valued `--set` are its own axes).
    pub sets: &'a [String],
    /// `--allow-implausible`.
    pub allow_implausible: bool,
}

/// A ship file as read: its text, the SHA-256 of those bytes and its TOML table.
pub struct Source {
    /// The path as given, the way messages name the file.
    pub origin: String,
    /// The file's text.
    pub text: String,
    /// Lower-case hex SHA-256 of the text, as `summary.json` records it (`ship_sha256`).
    pub sha256: String,
    /// The parsed table, before any condition is chosen or override applied.
    pub table: toml::Table,
}

/// One loading condition's table with the overrides applied, not yet validated.
pub struct Resolved {
    /// Its name (the file's `name` when the file lists no `[[condition]]`).
    pub name: String,
    /// The ship-file table with the condition and the overrides applied.
    pub table: toml::Table,
    /// The overrides applied (flag -> value as given).
    pub applied: BTreeMap<String, String>,
}

/// One loading condition, validated.
#[derive(Debug)]
pub struct Condition {
    /// Its name (the file's `name` when the file lists no `[[condition]]`).
    pub name: String,
    /// The ship-file table with the condition and the overrides applied, as validated (what a
    /// partial result records to rebuild the same ship).
    pub table: toml::Table,
    /// The validated ship.
    pub ship: Ship,
    /// The overrides applied (flag -> value as given).
    pub applied: BTreeMap<String, String>,
}

/// A loaded ship file: what [`load`] returns.
#[derive(Debug)]
pub struct Loaded {
    /// The file's text, read once.
    pub text: String,
    /// Lower-case hex SHA-256 of `text`.
    pub sha256: String,
    /// `true` when the file lists `[[condition]]`.
    pub listed: bool,
    /// The conditions loaded, at least one (exactly one for [`Conditions::One`]).
    pub conditions: Vec<Condition>,
}

impl Loaded {
    /// The first (with [`Conditions::One`] the only) condition, taken out.
    pub fn into_first(mut self) -> Condition {
        self.conditions.swap_remove(0)
    }

    /// The first (with [`Conditions::One`] the only) condition.
    pub fn first(&self) -> &Condition {
        self.conditions
            .first()
            .expect("a loaded ship file has at least one condition")
    }
}

/// Read, hash, override and validate a ship file: every command's way in.
pub fn load(path: &Path, overrides: &mut Overrides) -> Result<Loaded> {
    Source::read(path)?.load(overrides)
}

impl Source {
    /// Read and parse a ship file (once: the text, its hash and its table come from one read).
    pub fn read(path: &Path) -> Result<Source> {
        let origin = path.display().to_string();
        let text = read_text(path)?;
        let sha256 = sha256_hex(text.as_bytes());
        let table = shipfile::parse_file_table(&text, &origin)?;
        Ok(Source {
            origin,
            text,
            sha256,
            table,
        })
    }

    /// `true` when the file lists `[[condition]]`.
    pub fn listed(&self) -> bool {
        self.table.contains_key("condition")
    }

    /// The chosen conditions' tables with the overrides applied, not validated: for a study
    /// whose own axes complete each table (`sweep`).
    pub fn resolve(&self, o: &mut Overrides) -> Result<Vec<Resolved>> {
        let tables = match o.conditions {
            Conditions::One(None) => {
                let name = self.table.get("name").and_then(|v| v.as_str());
                let name = name.unwrap_or("ship").to_string();
                vec![(name, self.table.clone(), None)]
            }
            Conditions::One(Some(name)) => {
                let (n, t) = shipfile::condition_tables(&self.table, &self.origin, Some(name))?
                    .into_iter()
                    .next()
                    .ok_or_else(|| {
                        input_err!("{}: `--condition {name}` names no condition", self.origin)
                    })?;
                vec![(n, t, Some(name))]
            }
            Conditions::Every(only) => shipfile::condition_tables(&self.table, &self.origin, only)?
                .into_iter()
                .map(|(n, t)| (n, t, None))
                .collect(),
        };
        let mut out = Vec::with_capacity(tables.len());
        for (name, mut table, chosen) in tables {
            let mut applied = BTreeMap::new();
            if let Some(c) = chosen {
                applied.insert("--condition".to_string(), c.to_string());
            }
            if let Some(recorded) = o.recorded.as_mut() {
                recorded(&mut table)?;
            }
            apply_flags(&mut table, o, &mut applied)?;
            apply_sets(&mut table, o, &mut applied)?;
            out.push(Resolved {
                name,
                table,
                applied,
            });
        }
        Ok(out)
    }

    /// [`Source::resolve`], then validate each condition.
    pub fn load(self, o: &mut Overrides) -> Result<Loaded> {
        let listed = self.listed();
        let every = matches!(o.conditions, Conditions::Every(_));
        let mut conditions = Vec::new();
        for r in self.resolve(o)? {
            let ship = from_table(r.table.clone(), &self.origin)
                .map_err(|e| name_flags(e, &r.applied))
                .map_err(|e| match e {
                    Error::Input(m) if every && listed => {
                        Error::Input(format!("condition \"{}\": {m}", r.name))
                    }
                    e => e,
                })?;
            conditions.push(Condition {
                name: r.name,
                table: r.table,
                ship,
                applied: r.applied,
            });
        }
        Ok(Loaded {
            text: self.text,
            sha256: self.sha256,
            listed,
            conditions,
        })
    }
}

/// Lower-case hex SHA-256 of some bytes.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// `--grid`, `--duration`, `--time-step` and `--heights` into the table, so the ship file's own
/// validation checks them (the cell-count limit of `--grid` with `basin.grid`'s rule).
fn apply_flags(
    table: &mut toml::Table,
    o: &Overrides,
    applied: &mut BTreeMap<String, String>,
) -> Result<()> {
    if let Some(g) = o.grid {
        let [a, b] = parse_grid(g)?;
        shipfile::set_value(
            table,
            "basin.grid",
            toml::Value::Array(vec![(a as i64).into(), (b as i64).into()]),
        )?;
        applied.insert("--grid".into(), g.to_string());
    }
    if let Some(d) = o.duration_s {
        if !(d.is_finite() && d > 0.0) {
            return Err(input_err!(
                "`--duration` must be a positive number of seconds; found {d}"
            ));
        }
        shipfile::set_key(table, "basin.duration_s", d)?;
        applied.insert("--duration".into(), d.to_string());
    }
    if let Some(dt) = o.time_step_s {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(input_err!(
                "`--time-step` must be a positive number of seconds; found {dt}"
            ));
        }
        shipfile::set_key(table, "basin.time_step_s", dt)?;
        applied.insert("--time-step".into(), dt.to_string());
    }
    if let Some(h) = o.heights {
        let values = parse_values("--heights", h)?;
        shipfile::set_value(
            table,
            "waves.heights_m",
            toml::Value::Array(values.into_iter().map(toml::Value::Float).collect()),
        )?;
        applied.insert("--heights".into(), h.to_string());
    }
    Ok(())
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
    let values = parse_values(&format!("--set {key}"), value)?;
    Ok((key.to_string(), values[0]))
}

/// `--allow-implausible` (see [`shipfile::ALLOW_IMPLAUSIBLE_KEY`]) and `--set KEY=VALUE` (each
/// key once; `hull.kg_m` and `hull.gm_m` not both), recorded as `--set KEY`.
fn apply_sets(
    table: &mut toml::Table,
    o: &Overrides,
    applied: &mut BTreeMap<String, String>,
) -> Result<()> {
    if o.allow_implausible {
        shipfile::allow_implausible(table);
        applied.insert("--allow-implausible".into(), "true".into());
    }
    let parsed: Vec<(String, f64)> = o
        .sets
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

/// The ship-file key each override flag sets.
const FLAG_KEYS: [(&str, &str); 4] = [
    ("--grid", "basin.grid"),
    ("--duration", "basin.duration_s"),
    ("--time-step", "basin.time_step_s"),
    ("--heights", "waves.heights_m"),
];

/// A validation error about a key that a flag set names the flag too, so the user knows which
/// of their inputs to change.
pub fn name_flags(e: Error, applied: &BTreeMap<String, String>) -> Error {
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
