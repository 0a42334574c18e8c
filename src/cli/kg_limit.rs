//! `capsize kg-limit`: the largest KG at which the ship still meets IMO 2008 IS Code Part A 2.2
//! (each criterion searched on its own, the lowest governing), and with `--height H` the
//! method's survivability at H; one search per loading condition, and for a file with
//! `[cross_curves]` the limiting-KG curve against displacement (CSV and PNG). The searches are
//! in [`crate::study::kg_limit`].
//!
//! The work is a flat list of independent cases (condition or displacement) x requirement.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::load::{Conditions, default_out, origin, overrides, study_out, to_json};
use crate::cli::progress::Progress;
use crate::cli::{KgLimitArgs, partial};
use crate::monitor::Monitor;
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::ship::{self, file as shipfile};
use crate::study::kg_limit::{
    self, Condition, IsCodeCriterion, KG_TOLERANCE_M, KgLimits, Requirement, Survivability,
};
use crate::study::shard::{self, Header, Merged, Partial, Shard, Timing};
use crate::{Result, input_err};

/// The command name partial results of kg-limit carry.
pub const COMMAND: &str = "kg-limit";

/// One searched case: a loading condition, or one displacement of the cross curves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct CaseOut {
    name: String,
    #[serde(rename = "displacement_t")]
    displacement: f64,
    /// KG of the condition (the search's start), m.
    file_kg_m: f64,
    /// Free-surface correction FSM / displacement, m (added to KG as a virtual rise).
    free_surface_correction_m: f64,
    km_m: f64,
    #[serde(flatten)]
    result: KgLimits,
}

/// The definition of a kg-limit run, recorded by every shard and compared by a merge. Its cases
/// are the loading conditions, then the displacements of the cross curves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct KgStudy {
    /// Name of the ship.
    ship_name: String,
    /// The first (or only) condition as validated, as its JSON.
    ship: serde_json::Value,
    /// Command-line overrides (flag -> value as given).
    overrides: BTreeMap<String, String>,
    /// Whether the file lists `[[condition]]`s.
    listed: bool,
    /// The conditions searched (the first cases).
    conditions: Vec<String>,
    /// The displacements of the cross curves searched (the cases after the conditions).
    displacements: Vec<String>,
    /// The requirement ids, in the order searched.
    requirements: Vec<String>,
    /// Warnings of the validated conditions.
    warnings: Vec<String>,
}

#[derive(Serialize)]
struct KgLimitOut<'a> {
    program: &'static str,
    version: &'static str,
    ship_file: &'a str,
    ship_name: &'a str,
    /// The first (or only) condition as validated.
    ship: &'a serde_json::Value,
    overrides: &'a BTreeMap<String, String>,
    tolerance_m: f64,
    method: &'static str,
    /// The first (or only) condition's result at the top level.
    #[serde(flatten)]
    first: &'a CaseOut,
    /// Every loading condition of the file (`[[condition]]`), when it lists any.
    #[serde(skip_serializing_if = "<[CaseOut]>::is_empty")]
    conditions: &'a [CaseOut],
    /// The limiting KG at each displacement of `[cross_curves]`.
    #[serde(skip_serializing_if = "<[CaseOut]>::is_empty")]
    displacement_curve: &'a [CaseOut],
    warnings: &'a [String],
}

const METHOD: &str = "bisection on KG between a condition that meets the requirement and one that does not; GM = KM - KG and GZ(phi) - (KG - KG_ref) sin(phi) at every step (docs/method.md section 7)";

/// Run the search, or one shard of its cases.
pub fn run(args: KgLimitArgs) -> Result<()> {
    let start = Instant::now();
    if let Some(h) = args.height
        && !(h.is_finite() && h >= 0.0)
    {
        return Err(input_err!(
            "`--height` must be a wave height >= 0 m; found {h}"
        ));
    }
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let name = origin(&args.ship);
    let every = Conditions::Every(args.condition.name());
    let loaded = ship::load(
        &args.ship,
        &mut overrides(&args.run, None, &args.set, every),
    )?;
    let (text, listed) = (loaded.text, loaded.listed);
    // The same flags apply to every condition.
    let applied = loaded.conditions[0].applied.clone();
    let cases: Vec<_> = (loaded.conditions.into_iter())
        .map(|c| (c.name, c.table, c.ship))
        .collect();
    let first_ship = cases[0].2.clone();
    let mut warnings: Vec<String> = Vec::new();
    for (_, _, s) in &cases {
        for w in &s.warnings {
            if !warnings.contains(w) {
                warnings.push(w.clone());
            }
        }
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    // The cross curves' displacements, each at the first condition's KG (or below KM).
    let mut curve_cases = Vec::new();
    if let Some(cross) = &first_ship.cross_curves {
        for (k, &d) in cross.displacement.iter().enumerate() {
            let mut t = cases[0].1.clone();
            if let Some(h) = t.get_mut("hull").and_then(|h| h.as_table_mut()) {
                h.remove("draft_m");
                h.remove("free_surface_moment_t_m");
            }
            shipfile::set_key(&mut t, "hull.displacement_t", d / 1000.0)?;
            let km = cross.km[k];
            let kg = if first_ship.hull.kg < km {
                first_ship.hull.kg
            } else {
                0.5 * km
            };
            shipfile::set_key(&mut t, "hull.kg_m", kg)?;
            curve_cases.push((format!("{:.1} t", d / 1000.0), t));
        }
    }

    let criteria = IsCodeCriterion::all();
    let survival = args.height.map(|height| Survivability { height });
    let mut requirements: Vec<&dyn Requirement> =
        criteria.iter().map(|c| c as &dyn Requirement).collect();
    // IS Code 2.3 joins the set when the file gives the windage.
    let weather = kg_limit::WeatherCriterion;
    if first_ship.wind.is_some() {
        requirements.push(&weather);
    }
    if let Some(s) = &survival {
        requirements.push(s);
    }

    // The study's cases: every condition, then every displacement of the curve.
    let all: Vec<(&str, &toml::Table, bool)> = cases
        .iter()
        .map(|(n, t, _)| (n.as_str(), t, true))
        .chain(curve_cases.iter().map(|(n, t)| (n.as_str(), t, false)))
        .collect();
    let conditions = all
        .iter()
        .map(|&(n, t, is_condition)| {
            let c = Condition::new(t.clone(), &name);
            if is_condition {
                c.map_err(|e| in_condition(e, listed.then_some(n)))
            } else {
                c
            }
        })
        .collect::<Result<Vec<_>>>()?;
    let mut costs = Vec::with_capacity(all.len());
    for c in &conditions {
        costs.push(kg_limit::cost(
            c,
            &c.at(c.kg)?,
            requirements.len(),
            survival.is_some(),
        ));
    }
    let study = KgStudy {
        ship_name: first_ship.name.clone(),
        ship: serde_json::to_value(&first_ship)
            .map_err(|e| crate::Error::Internal(format!("cannot serialise the ship: {e}")))?,
        overrides: applied,
        listed,
        conditions: cases.iter().map(|(n, _, _)| n.clone()).collect(),
        displacements: curve_cases.iter().map(|(n, _)| n.clone()).collect(),
        requirements: requirements.iter().map(|r| r.id()).collect(),
        warnings,
    };
    let this = shard.unwrap_or(Shard::WHOLE);
    let range = shard::partition(&costs, this.count)[this.index].clone();
    let tables: Vec<&toml::Table> = all.iter().map(|(_, t, _)| *t).collect();
    let inputs = serde_json::to_string(&(crate::VERSION, &study, &tables))
        .map_err(|e| crate::Error::Internal(format!("cannot serialise the inputs: {e}")))?;
    let header = Header::new(
        COMMAND,
        this,
        &range,
        all.len(),
        &name,
        &text,
        shard::sha256_hex(inputs.as_bytes()),
    );
    let shard_out = shard.map(|s| study_out(args.out.as_deref(), &args.ship, "-kg-limit", Some(s)));
    let _lock = shard_out.as_deref().map(files::lock_dir).transpose()?;

    let progress = Progress::new(0, args.run.quiet || survival.is_none());
    let solve = |label: &str, cond: &Condition, monitor: &dyn Monitor| -> Result<CaseOut> {
        monitor.message(label);
        let ship = cond.at(cond.kg)?;
        let result = kg_limit::limiting_kgs(cond, &requirements, monitor)?;
        Ok(CaseOut {
            name: label.to_string(),
            displacement: ship.hull.displacement / 1000.0,
            file_kg_m: cond.kg,
            free_surface_correction_m: ship.hull.free_surface_correction,
            km_m: cond.km + ship.hull.free_surface_correction,
            result,
        })
    };
    let results = range
        .clone()
        .map(|i| {
            let (n, _, is_condition) = all[i];
            let r = solve(n, &conditions[i], &progress);
            if is_condition {
                r.map_err(|e| in_condition(e, listed.then_some(n)))
            } else {
                r
            }
        })
        .collect::<Result<Vec<_>>>();
    progress.finish();
    let results = results?;
    crate::cli::progress::check_interrupt()?;
    let partial = Partial {
        header,
        study,
        results,
        // Each survivability evaluation uses its own basin cache; basins are not counted.
        timing: Timing::new(this, range.len(), start, 0, 0),
    };
    if let Some(out) = shard_out {
        let json = partial::write_partial(&out, &partial)?;
        if args.json {
            print!("{json}");
        } else {
            let share = 100.0 * costs[range.clone()].iter().sum::<u128>() as f64
                / costs.iter().sum::<u128>().max(1) as f64;
            println!(
                "shard {this}: cases {}..{} of {} ({share:.1} % of the estimated cost) in {:.1} s; partial result written to {}",
                range.start,
                range.end,
                all.len(),
                start.elapsed().as_secs_f64(),
                out.join(partial::PARTIAL_FILE).display()
            );
        }
        return Ok(());
    }
    let merged = shard::whole(partial)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.ship, "-kg-limit"));
    if args.out.is_some() && merged.results.len() == merged.study.conditions.len() {
        eprintln!(
            "note: `--out {}`: nothing to write there: the limiting-KG curve (kg_limit.csv, kg_limit.png) needs `[cross_curves]`, KN over displacement; a `[gz]` table belongs to one displacement, so the result is the table below",
            out.display()
        );
    }
    write_merged(&merged, &out, args.json, false)?;
    // With `--height` the basins decide a limit too: say which capsize angle they use.
    if args.height.is_some()
        && !args.json
        && let Some(note) = crate::roll::RollModel::build(&first_ship)
            .ok()
            .and_then(|m| m.capsize_note())
    {
        println!("note: {note}");
    }
    Ok(())
}

/// Write the limiting-KG curve's files (`kg_limit.csv`, `kg_limit.png`, when the file has
/// cross curves) from the results of every case, and print the table or the JSON, the same
/// however the run was sharded. Used by the unsharded run and by `capsize merge`.
fn write_merged(
    merged: &Merged<KgStudy, CaseOut>,
    out: &Path,
    json: bool,
    quiet: bool,
) -> Result<()> {
    let study = &merged.study;
    let (conds, curve) = merged.results.split_at(study.conditions.len());
    if !curve.is_empty() {
        write_curve(out, &study.ship_name, &study.requirements, curve, conds)?;
        if !json && !quiet {
            println!(
                "limiting-KG curve at {} displacements written to {} (kg_limit.csv, kg_limit.png)",
                curve.len(),
                out.display()
            );
        }
    }
    if json {
        print!(
            "{}",
            to_json(&KgLimitOut {
                program: "capsize",
                version: crate::VERSION,
                ship_file: &merged.header.ship_file,
                ship_name: &study.ship_name,
                ship: &study.ship,
                overrides: &study.overrides,
                tolerance_m: KG_TOLERANCE_M,
                method: METHOD,
                first: &conds[0],
                conditions: if study.listed { conds } else { &[] },
                displacement_curve: curve,
                warnings: &study.warnings,
            })?
        );
    } else if !quiet {
        for c in conds {
            print!("{}", text(&study.ship_name, study.listed, c));
        }
    }
    Ok(())
}

/// `capsize merge` of kg-limit shards: check them, then write and print what the unsharded
/// run does.
pub fn merge(parts: partial::RawParts, out: Option<&Path>, json: bool, quiet: bool) -> Result<()> {
    let parts: Vec<(String, Partial<KgStudy, CaseOut>)> = partial::typed(parts)?;
    let merged = shard::merge(parts)?;
    if merged.study.conditions.is_empty()
        || merged.results.len() != merged.study.conditions.len() + merged.study.displacements.len()
    {
        return Err(input_err!(
            "the kg-limit shards hold {} cases for {} conditions and {} displacements: the partial results are damaged",
            merged.results.len(),
            merged.study.conditions.len(),
            merged.study.displacements.len()
        ));
    }
    for w in &merged.study.warnings {
        eprintln!("warning: {w}");
    }
    let out = out.map_or_else(
        || default_out(Path::new(&merged.header.ship_file), "-kg-limit"),
        Path::to_path_buf,
    );
    write_merged(&merged, &out, json, quiet)
}

/// Name the condition in an input error about it.
fn in_condition(e: crate::Error, condition: Option<&str>) -> crate::Error {
    match (e, condition) {
        (crate::Error::Input(msg), Some(c)) => {
            crate::Error::Input(format!("condition \"{c}\": {msg}"))
        }
        (e, _) => e,
    }
}

/// Decimals for a limiting KG (and its GM): 3, or 4 where the limit and the condition's KG
/// would print alike at 1 mm but differ, so the reader sees which side the condition is on.
fn kg_decimals(kg: f64, file_kg: f64) -> usize {
    if format!("{kg:.3}") == format!("{file_kg:.3}") && kg != file_kg {
        4
    } else {
        3
    }
}

fn text(ship_name: &str, listed: bool, c: &CaseOut) -> String {
    let mut s = String::new();
    let r = &c.result;
    let what = if listed {
        format!("{ship_name}, condition \"{}\"", c.name)
    } else {
        ship_name.to_string()
    };
    let fs = if c.free_surface_correction_m > 0.0 {
        format!(
            " (KG is solid; FSM / displacement = {:.3} m is added as a virtual rise)",
            c.free_surface_correction_m
        )
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "Limiting KG of {what} at {:.1} t: the largest KG (m above keel) meeting each requirement; GM = KM - KG with KM = {:.3} m; the condition's KG = {:.3} m{fs}; bisection to {} mm",
        c.displacement,
        c.km_m,
        c.file_kg_m,
        KG_TOLERANCE_M * 1000.0
    );
    let _ = writeln!(
        s,
        "{:<22} {:>16} {:>12}  requirement",
        "id", "limit KG [m]", "GM [m]"
    );
    for l in &r.limits {
        let (kg, gm) = match (l.limiting_kg, l.gm_at_limit) {
            _ if l.status == kg_limit::LimitStatus::NoVerdict => {
                ("no verdict".to_string(), "-".to_string())
            }
            _ if l.met_up_to_km => ("none below KM".to_string(), "-".to_string()),
            (Some(kg), Some(gm)) => {
                let d = kg_decimals(kg, c.file_kg_m);
                (format!("{kg:.d$}"), format!("{gm:.d$}"))
            }
            _ if l.status == kg_limit::LimitStatus::NotApplicable => {
                ("not evaluated".to_string(), "-".to_string())
            }
            _ => ("not met".to_string(), "-".to_string()),
        };
        let _ = writeln!(
            s,
            "{:<22} {kg:>16} {gm:>12}  {}",
            l.requirement, l.description
        );
        if let Some(n) = &l.note
            && l.limiting_kg.is_none()
            && !l.met_up_to_km
        {
            let _ = writeln!(s, "{:<22} note: {n}", "");
        }
    }
    match (&r.governing, r.limiting_kg) {
        _ if r.no_verdict.is_some() => {
            let why = r.no_verdict.as_deref().unwrap_or_default();
            // What the requirements with a verdict give on their own, named as such.
            let others = kg_limit::governing(
                r.limits
                    .iter()
                    .filter(|l| l.status != kg_limit::LimitStatus::NoVerdict)
                    .cloned()
                    .collect(),
            );
            let rest = match (&others.governing, others.limiting_kg) {
                (Some(g), Some(kg)) => format!(
                    "; the other requirements alone limit KG to {kg:.3} m, governed by `{g}`"
                ),
                (Some(g), None) => {
                    format!("; of the other requirements `{g}` is not met at any KG searched")
                }
                _ => "; no other requirement limits KG below KM".to_string(),
            };
            let _ = writeln!(s, "Limiting KG: none stated: {why}{rest}");
        }
        (Some(g), Some(kg)) => {
            // Every search starts at the condition's own KG, so the comparison is a verdict
            // evaluated there, not read off the rounded limit. When the two print alike at
            // 1 mm, one more digit shows which side the condition is on.
            let file = c.file_kg_m;
            let d = kg_decimals(kg, file);
            let top = c.km_m - c.free_surface_correction_m - kg_limit::MIN_GM_M;
            let verdict = if file <= kg {
                "within it: every requirement is met at that KG".to_string()
            } else if file <= top {
                format!("ABOVE it: `{g}` is not met at that KG")
            } else {
                format!(
                    "ABOVE it: its GM is below the {} m at which every search stops",
                    kg_limit::MIN_GM_M
                )
            };
            let _ = writeln!(
                s,
                "Limiting KG {kg:.d$} m (GM {:.3} m), governed by `{g}`; the condition's KG {file:.d$} m is {verdict}",
                c.km_m - c.free_surface_correction_m - kg,
            );
        }
        (Some(g), None) => {
            let _ = writeln!(s, "{}", unmet_line(r, g));
        }
        _ => {
            let _ = writeln!(s, "No requirement limits KG below KM");
        }
    }
    s
}

/// Why a set whose governing requirement `g` has no limit has no limiting KG: `g` is met at no
/// KG searched (a verdict), or cannot be evaluated (none).
fn unmet_line(r: &kg_limit::KgLimits, g: &str) -> String {
    match r.limits.iter().find(|l| l.requirement == g) {
        Some(l) if l.status == kg_limit::LimitStatus::NotApplicable => format!(
            "Limiting KG: none stated: `{g}` cannot be evaluated ({}), so the set has no verdict",
            l.note.as_deref().unwrap_or("no reason recorded")
        ),
        _ => format!("No KG meets every requirement: `{g}` is not met at any KG searched"),
    }
}

/// The `no_verdict` field of a `kg_limit.csv` row: the set's own reason, or that its governing
/// requirement cannot be evaluated there (an empty limit then means no verdict, not "no limit
/// below KM").
fn no_verdict_field(r: &kg_limit::KgLimits) -> String {
    if let Some(why) = &r.no_verdict {
        return why.clone();
    }
    match (&r.governing, r.limiting_kg) {
        (Some(g), None) => r
            .limits
            .iter()
            .find(|l| &l.requirement == g && l.status == kg_limit::LimitStatus::NotApplicable)
            .map(|l| {
                format!(
                    "`{g}` cannot be evaluated: {}",
                    l.note.as_deref().unwrap_or("no reason recorded")
                )
            })
            .unwrap_or_default(),
        _ => String::new(),
    }
}

/// kg_limit.csv and kg_limit.png of the displacement curve.
fn write_curve(
    out: &Path,
    ship_name: &str,
    ids: &[String],
    curve: &[CaseOut],
    conds: &[CaseOut],
) -> Result<()> {
    let _lock = files::lock_dir(out)?;
    let mut csv = String::from("displacement_t,km_m");
    for id in ids {
        let _ = write!(csv, ",limiting_kg_{id}_m");
    }
    csv.push_str(",limiting_kg_m,governing,no_verdict\n");
    let fmt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.4}"));
    for c in curve {
        let _ = write!(csv, "{},{:.4}", c.displacement, c.km_m);
        for l in &c.result.limits {
            let v = if l.met_up_to_km { None } else { l.limiting_kg };
            let _ = write!(csv, ",{}", fmt(v));
        }
        // The reason, without its commas (a CSV field).
        let _ = writeln!(
            csv,
            ",{},{},{}",
            fmt(c.result.limiting_kg),
            c.result.governing.as_deref().unwrap_or(""),
            no_verdict_field(&c.result).replace(',', ";")
        );
    }
    let displacement: Vec<f64> = curve.iter().map(|c| c.displacement).collect();
    let km: Vec<f64> = curve.iter().map(|c| c.km_m).collect();
    let limits: Vec<(String, Vec<f64>)> = ids
        .iter()
        .enumerate()
        .filter_map(|(k, id)| {
            let values: Vec<f64> = curve
                .iter()
                .map(|c| {
                    let l = &c.result.limits[k];
                    if l.met_up_to_km {
                        f64::NAN
                    } else {
                        l.limiting_kg.unwrap_or(f64::NAN)
                    }
                })
                .collect();
            values
                .iter()
                .any(|v| v.is_finite())
                .then(|| (id.clone(), values))
        })
        .collect();
    let envelope: Vec<f64> = curve
        .iter()
        .map(|c| c.result.limiting_kg.unwrap_or(f64::NAN))
        .collect();
    let points: Vec<(String, f64, f64)> = conds
        .iter()
        .filter(|c| conds.len() > 1 || c.name != ship_name)
        .map(|c| {
            (
                c.name.clone(),
                c.displacement,
                c.file_kg_m + c.free_surface_correction_m,
            )
        })
        .collect();
    let png = plot::kg_limit_png(&plot::KgLimitPicture {
        ship_name,
        displacement_t: &displacement,
        km_m: &km,
        limits: &limits,
        envelope: &envelope,
        conditions: &points,
    })?;
    let mut files = OutputSet::new();
    files.add(out.join("kg_limit.csv"), csv.into_bytes());
    files.add(out.join("kg_limit.png"), png);
    files.write()?;
    Ok(())
}
