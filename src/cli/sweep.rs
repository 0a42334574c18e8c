//! `capsize sweep`: survivability for every combination of values of one or more numeric
//! ship-file keys (the study itself is [`crate::study::sweep`]).
//!
//! With `--shard I/N` the run computes only block I of N of the cases and writes a partial result
//! (`partial.json`); `capsize merge` turns the N partial results into the files written here.
//! Without it the run is the merge of one shard of 1, in memory: both go through
//! [`write_merged`], so the sharded and unsharded files are the same bytes. Wall times are not in
//! those files but in `timings.json`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use super::load::{condition_suffix, default_out, origin, reference_label, study_out, to_json};
use crate::basin::BasinCache;
use crate::cli::progress::Progress;
use crate::cli::{self, SweepArgs, partial};
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::roll::wave_slope as ws;
use crate::ship::{self, file as shipfile};
use crate::study::shard::{self, Header, Merged, Partial, Shard, Timing};
use crate::study::sweep::{self, Case, CaseResult, SweepAxis, SweepStudy};
use crate::study::{assess, limit, survival};
use crate::{Result, input_err};

/// The columns of `sweep_limits.csv` after the swept keys.
pub const LIMIT_COLUMNS: &str = "limiting_wave_height_m,zero_survivability_height_m,criteria_pass,search_lower_m,search_upper_m,search_tolerance_m,search_basins,breaking_height_m,limit_uncertainty_m,wave_slope_deg,linear_range,no_verdict";

/// The command name partial results of a sweep carry.
pub const COMMAND: &str = "sweep";

/// Parse `KEY=V1,V2,...` or `KEY=start:stop:step`.
pub fn parse_set(s: &str) -> Result<SweepAxis> {
    let (key, values) = s.split_once('=').ok_or_else(|| {
        input_err!("`--set` must be `KEY=V1,V2,...` or `KEY=start:stop:step`; found `{s}`")
    })?;
    let key = key.trim();
    if key.is_empty() {
        return Err(input_err!("`--set` has no key before `=` in `{s}`"));
    }
    let flag = format!("--set {key}");
    let values = cli::parse_values(&flag, values)?;
    cli::no_repeats(&flag, &values)?;
    Ok(SweepAxis {
        key: key.to_string(),
        values,
    })
}

/// Run the sweep, or one shard of it.
pub fn run(args: SweepArgs) -> Result<()> {
    let start = Instant::now();
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let axes: Vec<SweepAxis> = args
        .set
        .iter()
        .map(|s| parse_set(s))
        .collect::<Result<_>>()?;
    for (i, a) in axes.iter().enumerate() {
        if axes[..i].iter().any(|b| b.key == a.key) {
            return Err(input_err!(
                "`--set {}` is given twice; give all its values in one `--set {}=V1,V2,...`",
                a.key,
                a.key
            ));
        }
    }
    shipfile::check_condition_keys(axes.iter().map(|a| a.key.as_str()))?;
    let name = origin(&args.ship);
    // The base table of every case; the axes' `--set` complete it, so it is not validated alone.
    let source = ship::load::Source::read(&args.ship)?;
    let mut o = ship::Overrides {
        conditions: ship::Conditions::One(args.condition.name()),
        grid: args.run.grid.as_deref(),
        duration_s: args.run.duration,
        time_step_s: args.run.time_step,
        heights: args.heights.as_deref(),
        allow_implausible: args.allow_implausible,
        ..Default::default()
    };
    let resolved = source.resolve(&mut o)?.swap_remove(0);
    let (text, base, overrides) = (source.text, resolved.table, resolved.applied);

    // Validate every case before computing any basin, so a bad value fails at once (in every
    // shard: each also needs every case's cost to find its block).
    let mut cases = Vec::new();
    for values in sweep::cartesian(&axes) {
        let mut table = base.clone();
        for (axis, &v) in axes.iter().zip(&values) {
            shipfile::set_key(&mut table, &axis.key, v)?;
        }
        let label = sweep::case_label(&axes, &values);
        let ship =
            ship::from_table(table, &name).map_err(|e| input_err!("sweep case {label}: {e}"))?;
        let model = super::load::build_model(&ship, &args.ship)
            .map_err(|e| input_err!("sweep case {label}: {e}"))?;
        cases.push(Case {
            values,
            label,
            ship,
            model,
        });
    }
    let search = args.search.settings()?;
    let first = &cases.first().expect("`--set` has at least one value").ship;
    let study = SweepStudy {
        axes,
        overrides,
        ship_name: first.name.clone(),
        reference: first.imo.reference,
        height_tolerance_m: search.map(|s| s.tolerance),
    };
    let header_of = |shard: Shard, range: &std::ops::Range<usize>| {
        Header::new(
            COMMAND,
            shard,
            range,
            cases.len(),
            &name,
            &text,
            sweep::inputs_sha256(&study, &cases),
        )
    };
    let this = shard.unwrap_or(Shard::WHOLE);
    let costs: Vec<u128> = cases.iter().map(|c| sweep::cost(&c.ship)).collect();
    let range = shard::partition(&costs, this.count)[this.index].clone();
    crate::cli::memory::check(
        cases[range.clone()]
            .iter()
            .map(|c| crate::study::memory::case_bytes(&c.ship, search.is_some()))
            .sum::<u128>()
            + crate::study::memory::working_bytes(first),
        args.run.max_memory_gb,
        &format!(
            "`sweep` of {} case(s) on {} x {} cells",
            range.len(),
            first.basin.grid[0],
            first.basin.grid[1]
        ),
    )?;
    let header = header_of(this, &range);
    let cond = condition_suffix(&study.overrides);
    let out = study_out(
        args.out.as_deref(),
        &args.ship,
        &format!("{cond}-sweep"),
        shard,
    );
    let _lock = files::lock_dir(&out)?;

    let mine = &cases[range.clone()];
    let progress = match study.height_tolerance_m {
        Some(tol) => Progress::estimated(
            mine.iter()
                .map(|c| assess::expected_requests(&c.ship, &c.model, tol))
                .sum(),
            mine.iter()
                .map(|c| assess::basin_requests(&c.ship) as u64)
                .sum(),
            args.run.quiet,
        ),
        None => Progress::new(
            mine.iter()
                .map(|c| assess::basin_requests(&c.ship) as u64)
                .sum(),
            args.run.quiet,
        ),
    };
    let mut cache = BasinCache::with_options(args.run.basin_options());
    let results = sweep::compute(&study, mine, &mut cache, &progress);
    progress.finish();
    let results = results?;
    print_warnings(&results, cases.len());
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
    let counted = sweep::reuse_counts(&sweep::reuse(&merged.results));
    // Cases run in parallel on forks of one cache, which counts as a serial run would.
    if counted != (cache.computed(), cache.reused) {
        return Err(crate::Error::Internal(format!(
            "the basin keys count {counted:?} (distinct, reused) but the cache did ({}, {})",
            cache.computed(),
            cache.reused
        )));
    }
    let done = write_merged(&merged, &out)?;
    done.print(args.json, &out, start.elapsed().as_secs_f64());
    Ok(())
}

/// Every case's warnings on stderr, each text once with the cases it concerns ("every case"
/// when it concerns all `total` of the study).
fn print_warnings(results: &[CaseResult], total: usize) {
    let mut texts: Vec<(&str, Vec<&str>)> = Vec::new();
    for c in results {
        for w in &c.warnings {
            match texts.iter_mut().find(|(t, _)| *t == w.as_str()) {
                Some((_, cases)) => {
                    if !cases.contains(&c.label.as_str()) {
                        cases.push(&c.label)
                    }
                }
                None => texts.push((w, vec![&c.label])),
            }
        }
    }
    for (w, cases) in texts {
        if cases.len() == total && total > 1 {
            eprintln!("warning (every case): {w}");
        } else {
            eprintln!("warning ({}): {w}", cases.join("; "));
        }
    }
}

/// One case in `summary.json`.
#[derive(Serialize)]
struct CaseSummary<'a> {
    values: BTreeMap<&'a str, f64>,
    label: &'a str,
    limiting_wave_height_m: Option<f64>,
    zero_survivability_height_m: Option<f64>,
    verdict: &'a str,
    /// Why the case has no survivability verdict (absent when it has one).
    #[serde(skip_serializing_if = "Option::is_none")]
    no_verdict: Option<&'a str>,
    criteria_pass: bool,
    /// The limit search (`null` with `--no-search`).
    limit_search: Option<&'a sweep::CaseSearch>,
    b1: f64,
    b2: f64,
    /// Cubic damping B3, N m s^3/rad^3.
    b3: f64,
    /// Largest error (%) of the damping against Ikeda over 5 deg to 0.8 phi_v.
    fit_max_error_pct: Option<f64>,
    omega_n: f64,
    /// The wave period of the case, s.
    wave_period_s: f64,
    /// The wave slope k H / 2 of the limit, deg, and whether it is in the linear range.
    limiting_wave_slope_deg: Option<f64>,
    limit_in_linear_range: Option<bool>,
    warnings: &'a [String],
    basins: Vec<BasinSummary<'a>>,
}

/// One basin request in `summary.json`.
#[derive(Serialize)]
struct BasinSummary<'a> {
    wave_height_m: f64,
    ship: &'a str,
    safe_cells: usize,
    cells: usize,
    safe_area_rad2_s: f64,
    point_steps: u64,
    dt_s: f64,
    /// Whether an earlier request of the study (in case order) asked for the same basin.
    reused: bool,
}

/// `summary.json` of a sweep: results only, nothing that depends on how it was run.
#[derive(Serialize)]
struct SweepSummary<'a> {
    program: &'static str,
    version: &'static str,
    ship_file: &'a str,
    axes: &'a [SweepAxis],
    overrides: &'a BTreeMap<String, String>,
    conventions: super::load::Conventions,
    cases: Vec<CaseSummary<'a>>,
    basins_computed: usize,
    basins_reused: usize,
    reuse: String,
    timings: &'static str,
}

/// Write the sweep's files from the results of every case: `sweep.csv`, `sweep_limits.csv`,
/// `sweep.png`, `summary.json` (all identical however the study was sharded) and
/// `timings.json`. Used by the unsharded run and by `capsize merge`.
pub fn write_merged(
    merged: &Merged<SweepStudy, CaseResult>,
    out: &Path,
) -> Result<partial::Written> {
    let study = &merged.study;
    let axes = &study.axes;
    let reference = reference_label(study.reference);
    let reuse = sweep::reuse(&merged.results);
    let (computed, reused) = sweep::reuse_counts(&reuse);

    let mut long = String::new();
    let mut limits = String::new();
    for axis in axes {
        let _ = write!(long, "{},", axis.key);
        let _ = write!(limits, "{},", axis.key);
    }
    long.push_str(&survival::COLUMNS.join(","));
    long.push('\n');
    limits.push_str(LIMIT_COLUMNS);
    limits.push('\n');
    let searched = study.height_tolerance_m.is_some();
    let mut table = format!(
        "Limiting wave height per case (mean survivability >= 100 % of the {reference}; m){}\n",
        match study.height_tolerance_m {
            Some(t) => format!(
                "; each limit searched past the configured heights up to the breaking height H_b = lambda/7 and bisected to {t} m (\"none < H_b\": the level is not reached in any non-breaking wave of the case's period, which describes the model, not the ship: above a wave slope k H/2 of {} deg, H = lambda/18, the linear wave excitation is outside its range)", ws::LINEAR_SLOPE_LIMIT_DEG
            ),
            None => "; no limit search (`--no-search`): \"not reached\" means not within the configured heights".into(),
        }
    );
    let _ = writeln!(
        table,
        "{:<48} {:>14} {:>12} {:>12} {:>9} {:>11}",
        "case", "limit H [m]", "zero H [m]", "breaking [m]", "criteria", "slope [deg]"
    );
    let mut curves = Vec::new();
    let mut cases = Vec::new();
    let mut notes: Vec<String> = Vec::new();
    let mut outside: Vec<String> = Vec::new();
    for (c, reused) in merged.results.iter().zip(&reuse) {
        let rows = c.survivability_rows()?;
        let values: String = c
            .values
            .iter()
            .map(|&v| crate::numbers::csv(v) + ",")
            .collect();
        for r in &rows {
            let _ = writeln!(long, "{values}{}", r.csv_fields());
        }
        let fmt = crate::numbers::csv_opt;
        let s = c.search.as_ref();
        // The wave slope k H / 2 of the limit (docs/method.md 3.3).
        let slope = c
            .limiting_wave_height_m
            .map(|h| ws::slope_deg(c.wave_number_rad_m, h));
        if let Some(v) = slope.filter(|v| !ws::in_linear_range(*v)) {
            outside.push(format!("{} ({v:.1} deg)", c.label));
        }
        let _ = writeln!(
            limits,
            "{values}{},{},{},{},{},{},{},{},{},{},{},{}",
            fmt(c.limiting_wave_height_m),
            fmt(c.zero_survivability_height_m),
            c.criteria_pass,
            fmt(s.and_then(|s| s.lower_m)),
            fmt(s.and_then(|s| s.upper_m)),
            fmt(s.map(|s| s.tolerance_m)),
            s.map_or(String::new(), |s| s.basins.to_string()),
            fmt(s.map(|s| s.breaking_height_m)),
            fmt(s.and_then(|s| s.limit_uncertainty_m)),
            fmt(slope),
            slope.map_or(String::new(), |v| u8::from(ws::in_linear_range(v))
                .to_string()),
            c.no_verdict.as_deref().unwrap_or(""),
        );
        // Without a level: "breaks" when the search reached the breaking height, else "not
        // reached" (within the configured heights).
        let undefined = s.and_then(|s| s.undefined_from_m);
        let uncertainty = s.and_then(|s| s.limit_uncertainty_m);
        let shown_limit = |h: Option<f64>| match h {
            Some(h) if uncertainty.is_some() => limit::with_uncertainty(h, uncertainty),
            _ => String::new(),
        };
        let shown = |h: Option<f64>| match (h, searched) {
            _ if c.no_verdict.is_some() => "no verdict".to_string(),
            (Some(h), _) => format!("{h:.3}"),
            (None, true) if undefined.is_some() => {
                format!("undef >= {:.2}", undefined.unwrap_or_default())
            }
            (None, true) => "none < H_b".to_string(),
            (None, false) => "not reached".to_string(),
        };
        let _ = writeln!(
            table,
            "{:<48} {:>14} {:>12} {:>12} {:>9} {:>11}",
            c.label,
            match shown_limit(c.limiting_wave_height_m) {
                l if l.is_empty() => shown(c.limiting_wave_height_m),
                l => l,
            },
            shown(c.zero_survivability_height_m),
            s.map_or("-".to_string(), |s| format!("{:.2}", s.breaking_height_m)),
            if c.criteria_pass { "PASS" } else { "FAIL" },
            slope.map_or("-".to_string(), |v| format!(
                "{v:.1}{}",
                if ws::in_linear_range(v) { "" } else { "*" }
            ))
        );
        if let Some(why) = &c.no_verdict {
            let note = format!("note ({}): no verdict: {why}\n", c.label);
            if !notes.contains(&note) {
                notes.push(note);
            }
        }
        // The capsize-angle rule, when it needs saying, stands beside the limits too.
        if let Some(i) = c.verdict.find("capsize angle:") {
            let note = format!("note ({}): {}\n", c.label, &c.verdict[i..]);
            if !notes.contains(&note) {
                notes.push(note);
            }
        }
        curves.push((
            c.label.clone(),
            rows.iter().map(|r| (r.wave_height_m, r.mean_pct)).collect(),
        ));
        cases.push(CaseSummary {
            values: axes
                .iter()
                .map(|a| a.key.as_str())
                .zip(c.values.iter().copied())
                .collect(),
            label: &c.label,
            limiting_wave_height_m: c.limiting_wave_height_m,
            zero_survivability_height_m: c.zero_survivability_height_m,
            verdict: &c.verdict,
            no_verdict: c.no_verdict.as_deref(),
            criteria_pass: c.criteria_pass,
            limit_search: c.search.as_ref(),
            b1: c.b1,
            b2: c.b2,
            b3: c.b3,
            fit_max_error_pct: c.fit_max_error_pct,
            omega_n: c.omega_n,
            wave_period_s: c.wave_period_s,
            limiting_wave_slope_deg: slope,
            limit_in_linear_range: slope.map(ws::in_linear_range),
            warnings: &c.warnings,
            basins: c
                .basins
                .iter()
                .zip(reused)
                .map(|(b, &reused)| BasinSummary {
                    wave_height_m: b.wave_height_m,
                    ship: &b.ship,
                    safe_cells: b.safe_cells,
                    cells: b.cells,
                    safe_area_rad2_s: b.safe_area_rad2_s,
                    point_steps: b.point_steps,
                    dt_s: b.dt_s,
                    reused,
                })
                .collect(),
        });
    }
    // Cases that change GM (or anything else of the natural period) without `waves.period_s`
    // meet waves of different periods: said, with the period per case.
    let periods: Vec<f64> = merged.results.iter().map(|c| c.wave_period_s).collect();
    let spread = periods.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - periods.iter().copied().fold(f64::INFINITY, f64::min);
    if merged.results.iter().any(|c| c.period_follows_natural) && spread > 1e-9 {
        let list: Vec<String> = merged
            .results
            .iter()
            .map(|c| {
                format!(
                    "{} s ({})",
                    crate::numbers::csv((c.wave_period_s * 1e3).round() / 1e3),
                    c.label
                )
            })
            .collect();
        let _ = writeln!(
            table,
            "note: the ship file sets no `waves.period_s`, so the wave period follows each case's natural roll period (the cases change GM and with it T_n): the cases are compared at different periods, T = {}; set `waves.period_s` to compare them in one wave",
            list.join(", ")
        );
    }
    for n in &notes {
        table.push_str(n);
    }
    if !outside.is_empty() {
        let _ = writeln!(
            table,
            "warning: * the limit's wave slope k H/2 is above the {} deg the linear wave excitation is meant for (docs/method.md 3.3), so it describes the model, not the ship: {}",
            ws::LINEAR_SLOPE_LIMIT_DEG,
            outside.join(", ")
        );
    }
    let title = format!(
        "{}: sweep of {}",
        study.ship_name,
        axes.iter()
            .map(|a| a.key.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let summary = SweepSummary {
        program: "capsize",
        version: crate::VERSION,
        ship_file: &merged.header.ship_file,
        axes,
        overrides: &study.overrides,
        conventions: super::load::conventions(study.reference),
        cases,
        basins_computed: computed,
        basins_reused: reused,
        reuse: format!(
            "basins are cached by their exact equation, grid and integration settings: the study has {computed} distinct basins and {reused} requests for one already computed (across cases and heights, e.g. an IMO calm basin whose damping and inertia do not change between cases); one process computes each distinct basin once, a sharded run once per shard that needs it"
        ),
        timings: "wall times are in timings.json beside this file, so that this file is the same however the study was run (sharded or not, on any machine)",
    };
    let json = to_json(&summary)?;
    let mut files = OutputSet::new();
    files.add(out.join("sweep.csv"), long.into_bytes());
    files.add(out.join("sweep_limits.csv"), limits.into_bytes());
    files.add(
        out.join("sweep.png"),
        plot::sweep_png(&title, reference, &curves)?,
    );
    partial::write_study(files, out, json, &merged.timings, table, (computed, reused))
}

/// `capsize merge` of sweep shards: check them, then write what the unsharded sweep writes.
pub fn merge(parts: partial::RawParts, out: Option<&Path>, json: bool, quiet: bool) -> Result<()> {
    partial::merge_study(
        parts,
        out,
        (json, quiet),
        |m: &Merged<SweepStudy, CaseResult>| {
            let cond = condition_suffix(&m.study.overrides);
            default_out(Path::new(&m.header.ship_file), &format!("{cond}-sweep"))
        },
        |m| print_warnings(&m.results, m.results.len()),
        write_merged,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_parse() {
        let a = parse_set("bilge_keel.breadth_ratio=0,0.02,0.04").unwrap();
        assert_eq!(a.values, vec![0.0, 0.02, 0.04]);
        let b = parse_set("hull.kg_m=2.5:2.7:0.1").unwrap();
        assert_eq!(b.values.len(), 3);
        assert!(parse_set("nokey").is_err());
        assert!(
            parse_set("a.b=1,x")
                .unwrap_err()
                .to_string()
                .contains("`x`")
        );
    }
}
