//! What every command does first: its flags as the overrides of [`crate::ship::load`], the roll
//! model; and the conventions and helpers their outputs share.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::cli::{self, RunFlags};
use crate::roll::RollModel;
pub use crate::ship::load::Condition;
use crate::ship::{Overrides, Reference, Ship};
use crate::{Error, Result};

/// The forcing-phase convention, written into every output that depends on it.
pub const FORCING_CONVENTION: &str = "M0 cos(omega_e t), phase 0 at t = 0; initial conditions at cell centres; capsize when |phi| > phi_v after any RK4 step (the initial state itself is not tested: docs/method.md section 4, the convention of the independent C safe-basin solver capsize is validated against, section 12); with `waves.wind = \"steady\"` the constant heeling moment W lw1 (heel positive to leeward) is added to the right side and the windward capsize angle is the windward unstable equilibrium, beyond -phi_v";

pub use crate::ship::Conditions;
pub use crate::stability::intact::NO_WIND;

pub(crate) fn origin(path: &Path) -> String {
    path.display().to_string()
}

/// The command line's overrides of a ship file, for [`ship::load`].
pub fn overrides<'a>(
    run: &'a RunFlags,
    heights: Option<&'a str>,
    sets: &'a cli::SetFlags,
    conditions: Conditions<'a>,
) -> Overrides<'a> {
    Overrides {
        conditions,
        recorded: None,
        grid: run.grid.as_deref(),
        duration_s: run.duration,
        time_step_s: run.time_step,
        heights,
        sets: &sets.set,
        allow_implausible: sets.allow_implausible,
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

/// The output folder of a command that can run sharded: `--out` when given, else
/// [`default_out`] with `suffix`, and for block I of N `-shard-I-of-N` after it.
pub(crate) fn study_out(
    out: Option<&Path>,
    path: &Path,
    suffix: &str,
    shard: Option<crate::study::shard::Shard>,
) -> PathBuf {
    out.map_or_else(
        || match shard {
            Some(s) => default_out(path, &format!("{suffix}-shard-{}-of-{}", s.index, s.count)),
            None => default_out(path, suffix),
        },
        Path::to_path_buf,
    )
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
