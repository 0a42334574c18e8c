//! `capsize diagram`: the capsize diagram over wave periods (one row per period of the limiting
//! height, GIM 50 %, capsize from rest, Melnikov onset and breaking height), its picture and
//! the worst period. One basin cache serves every period, so the calm basins are computed once.
//!
//! With `--shard I/N` the run computes only block I of N of the periods and writes a partial
//! result; `capsize merge` turns the N partial results into the files written here. Both go
//! through [`write_merged`], so the sharded and unsharded files are the same bytes; wall times
//! and thread counts are in `timings.json`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use super::load::{
    self as load, Conditions, build_model, condition_suffix, default_out, origin, study_out,
    to_json,
};
use crate::basin::BasinCache;
use crate::cli::progress::Progress;
use crate::cli::{self, DiagramArgs, partial};
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::roll::wave_frequency_for_encounter;
use crate::roll::wave_slope as ws;
use crate::ship::{self, file as shipfile};
use crate::study::diagram::{self, Axis, DiagramCase, DiagramRow, DiagramStudy};
use crate::study::shard::{self, Header, Merged, Partial, Shard, Timing};
use crate::{Result, input_err};

/// Default frequency ratios omega_e / omega_n: 0.6 to 1.4 in steps of 0.05 (17 periods).
pub const DEFAULT_RATIOS: &str = "0.6:1.4:0.05";

/// The command name partial results of a diagram carry.
pub const COMMAND: &str = "diagram";

/// `summary.json` of a diagram: results only, nothing that depends on how it was run.
#[derive(Serialize)]
struct Summary<'a> {
    program: &'static str,
    version: &'static str,
    command: &'static str,
    ship_file: &'a str,
    overrides: &'a BTreeMap<String, String>,
    conventions: super::load::Conventions,
    axis: Axis,
    natural_period_s: f64,
    omega_n_rad_s: f64,
    height_tolerance_m: f64,
    levels: BTreeMap<&'static str, &'static str>,
    rows: &'a [DiagramRow],
    /// The period with the smallest limit relative to breaking among those neither
    /// breaking-limited nor unresolved; `null` when there is none, or when an unresolved period
    /// may be worse (docs/method.md 13).
    worst_period_s: Option<f64>,
    worst_frequency_ratio: Option<f64>,
    /// The worst period's limiting height, m.
    smallest_limiting_height_m: Option<f64>,
    /// Its resolution, m.
    limit_uncertainty_m: Option<f64>,
    /// Periods with no limit below breaking or a limit within its uncertainty of breaking, s.
    breaking_limited_periods_s: Vec<f64>,
    /// Every period is breaking-limited: no dangerous period below breaking in the range.
    all_breaking_limited: bool,
    /// Periods whose survivability became undefined before a limit was found, s.
    undefined_periods_s: Vec<f64>,
    /// Periods whose limit is unresolved (its uncertainty above half the limit):
    /// neither ranked nor breaking-limited, s.
    unresolved_periods_s: Vec<f64>,
    /// A warning per period whose limit is resolved more coarsely than 10 times
    /// `--height-tolerance` by the grid.
    resolution_warnings: Vec<String>,
    /// Limits whose wave slope k H/2 leaves the linear range (docs/method.md 3.3).
    wave_slope_warnings: Vec<String>,
    /// The ship file's and the roll model's warnings (the same at every period).
    warnings: &'a [String],
    verdict: String,
    basins_computed: usize,
    basins_reused: usize,
    reuse: String,
    timings: &'static str,
}

/// A row's limit with its uncertainty, m ("3 +- 1"; NaN without a limit, never printed then).
fn limit_text(r: &DiagramRow) -> String {
    crate::study::limit::with_uncertainty(
        r.limiting_height_m.unwrap_or(f64::NAN),
        r.limit_uncertainty_m,
    )
}

/// Run the diagram.
pub fn run(args: DiagramArgs) -> Result<()> {
    let start = Instant::now();
    let tolerance = args.height_tolerance;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(input_err!(
            "`--height-tolerance` must be a positive height in m; found {tolerance}"
        ));
    }
    let name = origin(&args.ship);
    let one = Conditions::One(args.case.condition.name());
    let mut loaded = ship::load(
        &args.ship,
        &mut load::overrides(&args.case.run, None, &args.case.set, one),
    )?;
    let c = loaded.conditions.swap_remove(0);
    let (text, base, overrides, ship0) = (loaded.text, c.table, c.applied, c.ship);
    let model0 = build_model(&ship0, &args.ship)?;
    let omega_n = model0.real.omega_n;

    let (axis, periods) = match (&args.periods, &args.frequency_ratios) {
        (Some(p), _) => {
            let values = cli::parse_values("--periods", p)?;
            let [lo, hi] = crate::ship::WAVE_PERIOD_RANGE_S;
            if let Some(&t) = values.iter().find(|&&t| !(t >= lo && t <= hi)) {
                return Err(input_err!(
                    "`--periods` must be between {lo} and {hi} s (the periods of ocean waves); found {t}"
                ));
            }
            cli::no_repeats("--periods", &values)?;
            (Axis::Period, values)
        }
        (None, r) => {
            let ratios =
                cli::parse_values("--frequency-ratios", r.as_deref().unwrap_or(DEFAULT_RATIOS))?;
            cli::no_repeats("--frequency-ratios", &ratios)?;
            let mut periods = Vec::with_capacity(ratios.len());
            for ratio in ratios {
                if ratio <= 0.0 {
                    return Err(input_err!(
                        "`--frequency-ratios` must be positive; found {ratio}"
                    ));
                }
                let omega = wave_frequency_for_encounter(
                    ratio * omega_n,
                    ship0.hull.speed,
                    ship0.waves.heading,
                )
                .ok_or_else(|| {
                    input_err!(
                        "`--frequency-ratios` {ratio}: no wave meets the ship at omega_e = {:.4} rad/s in these following seas",
                        ratio * omega_n
                    )
                })?;
                let t = 2.0 * std::f64::consts::PI / omega;
                let [lo, hi] = crate::ship::WAVE_PERIOD_RANGE_S;
                if !(t >= lo && t <= hi) {
                    return Err(input_err!(
                        "`--frequency-ratios` {ratio} asks for waves of period {t:.3} s (omega_e = {ratio} x omega_n = {:.4} rad/s), outside {lo} to {hi} s, the periods of ocean waves",
                        ratio * omega_n
                    ));
                }
                periods.push(t);
            }
            (Axis::FrequencyRatio, periods)
        }
    };

    // Validate every period before computing any basin.
    let mut cases = Vec::with_capacity(periods.len());
    for &t in &periods {
        let mut table = base.clone();
        shipfile::set_key(&mut table, "waves.period_s", t)?;
        let ship = ship::from_table(table, &name).map_err(|e| input_err!("period {t} s: {e}"))?;
        let model = build_model(&ship, &args.ship).map_err(|e| input_err!("period {t} s: {e}"))?;
        cases.push((ship, model));
    }
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let study = DiagramStudy {
        ship_name: ship0.name.clone(),
        reference: ship0.imo.reference,
        axis,
        periods_s: periods.clone(),
        overrides,
        natural_period_s: model0.real.period_n,
        omega_n_rad_s: omega_n,
        height_tolerance_m: tolerance,
        warnings: model0.warnings.clone(),
        capsize_note: model0.capsize_note(),
        unexcited: model0.roll_unexcited(),
    };
    let this = shard.unwrap_or(Shard::WHOLE);
    let costs: Vec<u128> = cases
        .iter()
        .map(|(s, m)| diagram::cost(s, m, tolerance))
        .collect();
    let range = shard::partition(&costs, this.count)[this.index].clone();
    crate::cli::memory::check(
        cases[range.clone()]
            .iter()
            .map(|(ship, _)| crate::study::memory::case_bytes(ship, true))
            .sum::<u128>()
            + crate::study::memory::working_bytes(&ship0),
        args.case.run.max_memory_gb,
        &format!(
            "`diagram` of {} period(s) on {} x {} cells",
            range.len(),
            ship0.basin.grid[0],
            ship0.basin.grid[1]
        ),
    )?;
    let ships: Vec<&ship::Ship> = cases.iter().map(|(s, _)| s).collect();
    let header = Header::new(
        COMMAND,
        this,
        &range,
        cases.len(),
        &name,
        &text,
        diagram::inputs_sha256(&study, &ships),
    );
    let cond = condition_suffix(&study.overrides);
    let out = study_out(
        args.out.as_deref(),
        &args.ship,
        &format!("{cond}-diagram"),
        shard,
    );
    let _lock = files::lock_dir(&out)?;
    for w in &study.warnings {
        eprintln!("warning: {w}");
    }

    let estimate = cases[range.clone()]
        .iter()
        .map(|(s, m)| diagram::expected_requests(s, m, tolerance))
        .sum();
    let progress = Progress::estimated(estimate, 0, args.case.run.quiet);
    let mut cache = BasinCache::with_options(args.case.run.basin_options());
    let rows = diagram::rows(&cases[range.clone()], &mut cache, &progress, tolerance);
    progress.finish();
    let results: Vec<DiagramCase> = rows?.iter().map(DiagramCase::from).collect();
    crate::cli::progress::check_interrupt()?;
    let partial = Partial {
        header,
        study,
        results,
        timing: Timing::new(this, range.len(), start, cache.computed(), cache.reused),
    };
    if shard.is_some() {
        return partial::finish_shard(&out, &partial, &costs, args.json);
    }
    let merged = shard::whole(partial)?;
    let done = write_merged(&merged, &out)?;
    // Periods run in parallel on forks of one cache, which counts as a serial run would.
    if (done.computed, done.reused) != (cache.computed(), cache.reused) {
        return Err(crate::Error::Internal(format!(
            "the basin keys count ({}, {}) (distinct, reused) but the cache did ({}, {})",
            done.computed,
            done.reused,
            cache.computed(),
            cache.reused
        )));
    }
    done.print(args.json, &out, start.elapsed().as_secs_f64());
    Ok(())
}

/// A note when the worst period is the shortest or the longest of several computed: the limit
/// may fall further outside the range, which the user can only learn by extending it.
fn range_end_note(rows: &[DiagramRow], worst_period: f64) -> String {
    let periods = || rows.iter().map(|r| r.period_s);
    let shortest = periods().fold(f64::INFINITY, f64::min);
    let longest = periods().fold(f64::NEG_INFINITY, f64::max);
    if rows.len() < 2 {
        return String::new();
    }
    let end = if worst_period == shortest {
        "shortest"
    } else if worst_period == longest {
        "longest"
    } else {
        return String::new();
    };
    format!(
        "; this is the {end} period computed, so the limit may be lower beyond the range: extend `--frequency-ratios` or `--periods` to find the worst period"
    )
}

/// Write the diagram's files from the rows of every period: `diagram.csv`, `diagram.png`,
/// `summary.json` (all identical however the study was sharded) and `timings.json`. Used by
/// the unsharded run and by `capsize merge`.
pub fn write_merged(
    merged: &Merged<DiagramStudy, DiagramCase>,
    out: &Path,
) -> Result<partial::Written> {
    let study = &merged.study;
    let rows = merged
        .results
        .iter()
        .map(|c| {
            c.row()
                .map(|r| if study.unexcited { r.withheld() } else { r })
        })
        .collect::<Result<Vec<_>>>()?;
    let reuse = shard::reuse(rows.iter().map(|r| r.basin_keys.iter().map(String::as_str)));
    let (computed, reused) = shard::reuse_counts(&reuse);
    let unresolved: Vec<&DiagramRow> = rows.iter().filter(|r| diagram::unresolved(r)).collect();
    // The worst resolved period is the worst period only if no unresolved one could lie lower
    // relative to breaking: an unresolved limit l +- u may be as low as l - u.
    let ranked = diagram::worst(&rows);
    let contested = ranked.filter(|w| {
        unresolved.iter().any(|r| {
            let low =
                r.limiting_height_m.unwrap_or(f64::NAN) - r.limit_uncertainty_m.unwrap_or(f64::NAN);
            let w_ratio = w.limit_over_breaking.unwrap_or(f64::NAN);
            low.is_nan() || w_ratio.is_nan() || low / r.breaking_height_m < w_ratio
        })
    });
    let worst = ranked.filter(|_| contested.is_none());
    let limited: Vec<f64> = rows
        .iter()
        .filter(|r| r.breaking_limited == Some(true))
        .map(|r| r.period_s)
        .collect();
    let undefined: Vec<&DiagramRow> = rows
        .iter()
        .filter(|r| r.limit_undefined_from_m.is_some())
        .collect();
    let all_limited = !rows.is_empty() && limited.len() == rows.len();
    let mut verdict = match worst {
        Some(w) => format!(
            "worst period T = {:.2} s (omega_e/omega_n = {:.2}): mean survivability falls below 100 % at H = {} m, {:.0} % of the breaking height lambda/7 = {:.2} m of that period (periods ranked by limit over breaking height){}",
            w.period_s,
            w.frequency_ratio,
            limit_text(w),
            100.0 * w.limit_over_breaking.unwrap_or(f64::NAN),
            w.breaking_height_m,
            range_end_note(&rows, w.period_s)
        ),
        None if all_limited => format!(
            "every period computed is breaking-limited: at each of the {} periods the ship survives (mean >= 100 %) every non-breaking regular wave or its limit lies within its uncertainty of the breaking height lambda/7, so there is no dangerous period below breaking in this range (no worst period); this describes the model, not the ship: above a wave slope k H/2 of {} deg (H = lambda/18) the linear wave excitation is outside its range",
            rows.len(),
            ws::LINEAR_SLOPE_LIMIT_DEG
        ),
        None if contested.is_some() => {
            let w = contested.expect("checked");
            format!(
                "no worst period: the worst resolved period, T = {:.2} s with a limit of H = {} m ({:.0} % of its breaking height), may not be the worst, since the limit of an unresolved period (listed below) may lie lower relative to breaking; refine `basin.grid` to rank them",
                w.period_s,
                limit_text(w),
                100.0 * w.limit_over_breaking.unwrap_or(f64::NAN)
            )
        }
        None if undefined.is_empty() && unresolved.is_empty() => {
            "no period has a limit below breaking that can be ranked".to_string()
        }
        None if undefined.is_empty() => {
            "no worst period: no period has a resolved limit below breaking that can be ranked"
                .to_string()
        }
        None => {
            "no worst period: survivability is undefined at the periods without a limit (see below)"
                .to_string()
        }
    };
    if worst.is_some() && !limited.is_empty() {
        let list: Vec<String> = limited.iter().map(|t| format!("{t:.2}")).collect();
        verdict.push_str(&format!(
            "; {} of {} periods are breaking-limited (no limit below breaking, or the limit within its uncertainty of it) and not ranked: T = {} s",
            limited.len(),
            rows.len(),
            list.join(", ")
        ));
    }
    if !unresolved.is_empty() {
        let list: Vec<String> = unresolved
            .iter()
            .map(|r| format!("T = {:.2} s (H = {} m)", r.period_s, limit_text(r)))
            .collect();
        verdict.push_str(&format!(
            "; unresolved (the limit's uncertainty exceeds {:.0} % of the limit, so the grid, not the ship, places it: not ranked, not breaking-limited, no verdict; refine `basin.grid`): {}",
            100.0 * crate::study::limit::UNRESOLVED_FRACTION,
            list.join(", ")
        ));
    }
    if !undefined.is_empty() {
        let list: Vec<String> = undefined
            .iter()
            .map(|r| {
                format!(
                    "T = {:.2} s from H = {:.2} m",
                    r.period_s,
                    r.limit_undefined_from_m.unwrap_or_default()
                )
            })
            .collect();
        verdict.push_str(&format!(
            "; undefined (the IMO minimum ship has no safe cell, no verdict): {}",
            list.join(", ")
        ));
    }
    if study.unexcited {
        verdict = crate::study::assessment::unexcited_verdict(&verdict);
    }
    if let Some(note) = &study.capsize_note {
        verdict.push_str(&format!("; {note}"));
    }
    let resolution_warnings: Vec<String> = rows
        .iter()
        .filter_map(|r| {
            let (h, u) = (r.limiting_height_m?, r.limit_uncertainty_m?);
            crate::study::limit::coarse(u, study.height_tolerance_m).then(|| {
                format!(
                    "T = {:.2} s: the limiting height {} m is resolved only to +- {u:.2} m by the grid (more than 10 times `--height-tolerance` {} m); refine `basin.grid` before relying on it",
                    r.period_s,
                    crate::study::limit::with_uncertainty(h, Some(u)),
                    study.height_tolerance_m
                )
            })
        })
        .collect();
    // A limit whose wave slope leaves the linear range (docs/method.md 3.3).
    let slope_warnings: Vec<String> = rows
        .iter()
        .filter_map(|r| {
            let (h, v) = (r.limiting_height_m?, r.wave_slope_deg?);
            (!ws::in_linear_range(v)).then(|| {
                format!(
                    "T = {:.2} s: * the limiting height {h:.2} m has a wave slope k H/2 of {v:.1} deg, above the {} deg the linear wave excitation is meant for: it describes the model, not the ship",
                    r.period_s,
                    ws::LINEAR_SLOPE_LIMIT_DEG
                )
            })
        })
        .collect();
    let levels = BTreeMap::from([
        (
            "limiting_height_m",
            "mean survivability against the IMO minimum ship first below 100 % (first crossing of an upward scan, bisected)",
        ),
        (
            "gim50_height_m",
            "GIM = A(S(H))/A(S(0)) of the real ship first below 0.5 (the Dover cliff)",
        ),
        (
            "rest_capsize_height_m",
            "the upright ship at rest, (0, 0) at t = 0, first capsizes within the basin duration",
        ),
        (
            "melnikov_moment_n_m",
            "Melnikov onset of basin erosion, M0c = (B1 I1 + B2 I3)/J(omega_e), real ship",
        ),
        (
            "melnikov_height_m",
            "M0c over the excitation per metre of wave height (empty above the breaking height)",
        ),
        (
            "breaking_height_m",
            "lambda/7, lambda = 2 pi g/omega^2 of the wave frequency",
        ),
        (
            "limit_uncertainty_m",
            "how far the limiting height can move with the grid: the mean at the limit on a grid twice as coarse, carried along the mean curve (docs/method.md, Resolution of a limit)",
        ),
        (
            "limit_over_breaking",
            "limiting height over breaking height: the periods are ranked by it",
        ),
        (
            "breaking_limited",
            "1 when there is no limit below breaking or the limit lies within limit_uncertainty_m of the breaking height (never the worst period), else 0 (also for an unresolved limit, one whose uncertainty exceeds half of it, which is not ranked either); empty, with the limit columns, where nothing excites roll (no verdict)",
        ),
        (
            "limit_undefined_from_m",
            "no limit found and survivability undefined from this height (the IMO minimum ship has no safe cell): no verdict above it",
        ),
        (
            "wave_slope_deg",
            "k H/2 of the limiting height in deg, k = omega^2/g of the period (docs/method.md 3.3)",
        ),
        (
            "linear_range",
            "1 when wave_slope_deg is at most 10 deg, the range the linear wave excitation is meant for, else 0 (empty without a limit)",
        ),
        ("empty", "a level not reached below the breaking height"),
    ]);
    let summary = Summary {
        program: "capsize",
        version: crate::VERSION,
        command: COMMAND,
        ship_file: &merged.header.ship_file,
        overrides: &study.overrides,
        conventions: super::load::conventions(study.reference),
        axis: study.axis,
        natural_period_s: study.natural_period_s,
        omega_n_rad_s: study.omega_n_rad_s,
        height_tolerance_m: study.height_tolerance_m,
        levels,
        rows: &rows,
        worst_period_s: worst.map(|w| w.period_s),
        worst_frequency_ratio: worst.map(|w| w.frequency_ratio),
        smallest_limiting_height_m: worst.and_then(|w| w.limiting_height_m),
        limit_uncertainty_m: worst.and_then(|w| w.limit_uncertainty_m),
        breaking_limited_periods_s: limited.clone(),
        all_breaking_limited: all_limited,
        undefined_periods_s: undefined.iter().map(|r| r.period_s).collect(),
        unresolved_periods_s: unresolved.iter().map(|r| r.period_s).collect(),
        resolution_warnings: resolution_warnings.clone(),
        wave_slope_warnings: slope_warnings.clone(),
        warnings: &study.warnings,
        verdict: verdict.clone(),
        basins_computed: computed,
        basins_reused: reused,
        reuse: format!(
            "basins are cached by their exact equation, grid and integration settings: the diagram has {computed} distinct basins and {reused} requests for one already computed (the calm IMO and real basins are the same at every period); one process computes each distinct basin once, a sharded run once per shard that needs it"
        ),
        timings: "wall times and thread counts are in timings.json beside this file, so that this file is the same however the diagram was run (sharded or not, on any machine)",
    };
    let json = to_json(&summary)?;
    let mut set = OutputSet::new();
    set.add(out.join("diagram.csv"), diagram::to_csv(&rows).into_bytes());
    set.add(
        out.join("diagram.png"),
        plot::diagram_png(
            &study.ship_name,
            &rows,
            study.axis == Axis::Period,
            worst.map(|w| w.period_s),
        )?,
    );

    let mut t = format!(
        "Capsize diagram of {} (T_n = {:.3} s; heights in m, empty = not reached below breaking)\n",
        study.ship_name, study.natural_period_s
    );
    let _ = writeln!(
        t,
        "{:>8} {:>7} {:>9} {:>7} {:>9} {:>9} {:>12} {:>9} {:>9} {:>5} {:>11}",
        "T [s]",
        "we/wn",
        "limit",
        "+-",
        "GIM 50%",
        "rest",
        "M0c [N m]",
        "Melnikov",
        "breaking",
        "b-lim",
        "slope [deg]"
    );
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
    for r in &rows {
        let _ = writeln!(
            t,
            "{:>8.3} {:>7.3} {:>9} {:>7} {:>9} {:>9} {:>12} {:>9} {:>9.2} {:>5} {:>11}",
            r.period_s,
            r.frequency_ratio,
            r.limiting_height_m.map_or("-".to_string(), |h| {
                format!(
                    "{h:.*}",
                    crate::study::limit::decimals(r.limit_uncertainty_m)
                )
            }),
            r.limit_uncertainty_m.map_or("-".to_string(), |u| format!(
                "{u:.*}",
                crate::study::limit::decimals(Some(u))
            )),
            f(r.gim50_height_m),
            f(r.rest_capsize_height_m),
            r.melnikov_moment_n_m
                .map_or("-".to_string(), |m| format!("{m:.4e}")),
            f(r.melnikov_height_m),
            r.breaking_height_m,
            match r.breaking_limited {
                _ if diagram::unresolved(r) => "unres",
                Some(true) => "yes",
                Some(false) => "no",
                None => "-",
            },
            r.wave_slope_deg.map_or("-".to_string(), |v| format!(
                "{v:.1}{}",
                if ws::in_linear_range(v) { "" } else { "*" }
            ))
        );
    }
    for w in &resolution_warnings {
        let _ = writeln!(t, "warning: {w}");
    }
    for w in &slope_warnings {
        let _ = writeln!(t, "warning: {w}");
    }
    let _ = writeln!(t, "{verdict}");
    partial::write_study(set, out, json, &merged.timings, t, (computed, reused))
}

/// `capsize merge` of diagram shards: check them, then write what the unsharded diagram writes.
pub fn merge(parts: partial::RawParts, out: Option<&Path>, json: bool, quiet: bool) -> Result<()> {
    partial::merge_study(
        parts,
        out,
        (json, quiet),
        |m: &Merged<DiagramStudy, DiagramCase>| {
            let cond = condition_suffix(&m.study.overrides);
            default_out(Path::new(&m.header.ship_file), &format!("{cond}-diagram"))
        },
        |m| {
            for w in &m.study.warnings {
                eprintln!("warning: {w}");
            }
        },
        write_merged,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(period_s: f64) -> DiagramRow {
        let omega = 2.0 * std::f64::consts::PI / period_s;
        DiagramRow {
            period_s,
            omega_rad_s: omega,
            frequency_ratio: omega,
            limiting_height_m: Some(2.0),
            gim50_height_m: None,
            rest_capsize_height_m: None,
            melnikov_moment_n_m: None,
            melnikov_height_m: None,
            breaking_height_m: 10.0,
            limit_uncertainty_m: Some(0.1),
            limit_over_breaking: Some(0.2),
            breaking_limited: Some(false),
            limit_undefined_from_m: None,
            wave_slope_deg: None,
            linear_range: None,
            basin_keys: Vec::new(),
        }
    }

    #[test]
    fn a_worst_period_at_an_end_of_the_range_is_flagged_and_only_there() {
        // Periods 9, 7, 5 s in the order of a frequency-ratio axis (longest first).
        let rows = [row(9.0), row(7.0), row(5.0)];
        assert!(range_end_note(&rows, 5.0).contains("shortest period computed"));
        assert!(range_end_note(&rows, 9.0).contains("longest period computed"));
        assert_eq!(range_end_note(&rows, 7.0), "");
        // One period is no range.
        assert_eq!(range_end_note(&rows[..1], 9.0), "");
    }
}
