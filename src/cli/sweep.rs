//! `capsize sweep`: survivability for every combination of values of one or more numeric
//! ship-file keys (the paper's bilge keel study, Fig. 17). Basins are shared through one cache
//! keyed by their exact inputs, so whatever does not change between cases (an IMO calm basin,
//! the real ship's calm basin when only the wave period changes) is computed once.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use serde::Serialize;

use super::run::{apply_overrides, default_out, origin, read_table, reference_label, to_json};
use crate::basin::BasinCache;
use crate::cli::progress::Progress;
use crate::cli::{self, SweepArgs};
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::ship::{self, file as shipfile};
use crate::study::assess;
use crate::{Result, input_err};

/// One swept key and its values.
#[derive(Debug, Clone, Serialize)]
pub struct SweepAxis {
    /// Dotted ship-file key.
    pub key: String,
    /// Values in the order given.
    pub values: Vec<f64>,
}

/// Parse `KEY=V1,V2,...` or `KEY=start:stop:step`.
pub fn parse_set(s: &str) -> Result<SweepAxis> {
    let (key, values) = s.split_once('=').ok_or_else(|| {
        input_err!("`--set` must be `KEY=V1,V2,...` or `KEY=start:stop:step`; found `{s}`")
    })?;
    let key = key.trim();
    if key.is_empty() {
        return Err(input_err!("`--set` has no key before `=` in `{s}`"));
    }
    let values = cli::parse_values(&format!("--set {key}"), values)?;
    Ok(SweepAxis {
        key: key.to_string(),
        values,
    })
}

/// Every combination of the axes' values (the first axis varies slowest).
pub fn cartesian(axes: &[SweepAxis]) -> Vec<Vec<f64>> {
    axes.iter().fold(vec![Vec::new()], |cases, axis| {
        cases
            .iter()
            .flat_map(|prefix| {
                axis.values.iter().map(move |&v| {
                    let mut c = prefix.clone();
                    c.push(v);
                    c
                })
            })
            .collect()
    })
}

#[derive(Serialize)]
struct CaseSummary {
    values: BTreeMap<String, f64>,
    label: String,
    limiting_wave_height_m: Option<f64>,
    zero_survivability_height_m: Option<f64>,
    verdict: String,
    criteria_pass: bool,
    b1: f64,
    b2: f64,
    omega_n: f64,
    warnings: Vec<String>,
    basins: Vec<assess::BasinRecord>,
}

#[derive(Serialize)]
struct SweepSummary<'a> {
    program: &'static str,
    version: &'static str,
    ship_file: String,
    axes: &'a [SweepAxis],
    overrides: &'a BTreeMap<String, String>,
    conventions: super::run::Conventions,
    cases: Vec<CaseSummary>,
    basins_computed: usize,
    basins_reused: usize,
    reuse: String,
    run_time_s: f64,
}

/// Run the sweep.
pub fn run(args: SweepArgs) -> Result<()> {
    let start = Instant::now();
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
    let mut base = read_table(&args.ship)?;
    let overrides = apply_overrides(&mut base, &args.run, args.heights.as_deref())?;
    let name = origin(&args.ship);

    // Validate every case before computing any basin, so a bad value fails at once.
    let mut ships = Vec::new();
    for case in cartesian(&axes) {
        let mut table = base.clone();
        for (axis, &v) in axes.iter().zip(&case) {
            shipfile::set_key(&mut table, &axis.key, v)?;
        }
        let label = case_label(&axes, &case);
        let ship =
            ship::from_table(table, &name).map_err(|e| input_err!("sweep case {label}: {e}"))?;
        let model = super::run::build_model(&ship, &args.ship)
            .map_err(|e| input_err!("sweep case {label}: {e}"))?;
        ships.push((case, label, ship, model));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.ship, "-sweep"));
    let _lock = files::lock_dir(&out)?;

    let total: usize = ships
        .iter()
        .map(|(_, _, s, _)| assess::basin_requests(s))
        .sum();
    let progress = Progress::new(total as u64, args.run.quiet);
    let mut cache = BasinCache::new();
    let mut results = Vec::new();
    for (case, label, ship, model) in &ships {
        crate::monitor::Monitor::message(&progress, label);
        let a = assess::assess(ship, model, &mut cache, &progress);
        let a = match a {
            Ok(a) => a,
            Err(e) => {
                progress.finish();
                return Err(e);
            }
        };
        results.push((case, label, model, a));
    }
    progress.finish();

    let reference = ships
        .first()
        .map_or("", |(_, _, s, _)| reference_label(s.imo.reference));
    let mut long = String::new();
    let mut limits = String::new();
    for axis in &axes {
        let _ = write!(long, "{},", axis.key);
        let _ = write!(limits, "{},", axis.key);
    }
    long.push_str(&crate::study::survival::COLUMNS.join(","));
    long.push('\n');
    limits.push_str("limiting_wave_height_m,zero_survivability_height_m,criteria_pass\n");
    let mut curves = Vec::new();
    let mut cases = Vec::new();
    let mut table = format!(
        "Limiting wave height per case (mean survivability >= 100 % of the {reference}; m)\n"
    );
    let _ = writeln!(
        table,
        "{:<48} {:>14} {:>12} {:>9}",
        "case", "limit H [m]", "zero H [m]", "criteria"
    );
    for (case, label, model, a) in &results {
        let label: &String = label;
        let values: String = case.iter().map(|v| format!("{v},")).collect();
        for r in &a.survivability.rows {
            let _ = writeln!(long, "{values}{}", r.csv_fields());
        }
        let s = &a.survivability;
        let fmt = |h: Option<f64>| h.map_or(String::new(), |h| h.to_string());
        let criteria = &model.criteria;
        let _ = writeln!(
            limits,
            "{values}{},{},{}",
            fmt(s.limiting_height),
            fmt(s.zero_height),
            criteria.all_pass
        );
        let shown = |h: Option<f64>| h.map_or("not reached".to_string(), |h| format!("{h:.3}"));
        let _ = writeln!(
            table,
            "{label:<48} {:>14} {:>12} {:>9}",
            shown(s.limiting_height),
            shown(s.zero_height),
            if criteria.all_pass { "PASS" } else { "FAIL" }
        );
        curves.push((
            label.clone(),
            s.rows
                .iter()
                .map(|r| (r.wave_height_m, r.mean_pct))
                .collect(),
        ));
        cases.push(CaseSummary {
            values: axes
                .iter()
                .map(|a| a.key.clone())
                .zip(case.iter().copied())
                .collect(),
            label: (*label).clone(),
            limiting_wave_height_m: s.limiting_height,
            zero_survivability_height_m: s.zero_height,
            verdict: s.verdict.clone(),
            criteria_pass: criteria.all_pass,
            b1: model.damping.b1.value,
            b2: model.damping.b2.value,
            omega_n: model.real.omega_n,
            warnings: model.warnings.iter().chain(&a.warnings).cloned().collect(),
            basins: a.records.clone(),
        });
    }
    let title = format!(
        "{}: sweep of {}",
        ships.first().map_or("", |(_, _, s, _)| s.name.as_str()),
        axes.iter()
            .map(|a| a.key.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let summary = SweepSummary {
        program: "capsize",
        version: crate::VERSION,
        ship_file: name,
        axes: &axes,
        overrides: &overrides,
        conventions: super::run::conventions(
            ships
                .first()
                .map_or(ship::Reference::Calm, |(_, _, s, _)| s.imo.reference),
        ),
        cases,
        basins_computed: cache.computed,
        basins_reused: cache.reused,
        reuse: format!(
            "basins are cached by their exact equation, grid and integration settings: {} computed, {} reused across cases and heights (e.g. an IMO calm basin whose damping and inertia do not change between cases)",
            cache.computed, cache.reused
        ),
        run_time_s: start.elapsed().as_secs_f64(),
    };
    let json = to_json(&summary)?;
    let mut files = OutputSet::new();
    files.add(out.join("sweep.csv"), long.into_bytes());
    files.add(out.join("sweep_limits.csv"), limits.into_bytes());
    files.add(
        out.join("sweep.png"),
        plot::sweep_png(&title, reference, &curves)?,
    );
    files.add(out.join("summary.json"), json.clone().into_bytes());
    crate::cli::progress::check_interrupt()?;
    let written: Vec<PathBuf> = files.write()?;
    if args.json {
        print!("{json}");
    } else {
        print!("{table}");
        println!(
            "{} basins computed, {} reused; {} files written to {} in {:.1} s",
            cache.computed,
            cache.reused,
            written.len(),
            out.display(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

fn case_label(axes: &[SweepAxis], case: &[f64]) -> String {
    axes.iter()
        .zip(case)
        .map(|(a, v)| format!("{}={v}", a.key))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_parse_and_multiply() {
        let a = parse_set("bilge_keel.breadth_ratio=0,0.02,0.04").unwrap();
        assert_eq!(a.values, vec![0.0, 0.02, 0.04]);
        let b = parse_set("hull.kg_m=2.5:2.7:0.1").unwrap();
        assert_eq!(b.values.len(), 3);
        let cases = cartesian(&[a, b]);
        // 3 x 3 combinations, first axis slowest.
        assert_eq!(cases.len(), 9);
        assert_eq!(cases[1], vec![0.0, 2.6]);
        assert!(parse_set("nokey").is_err());
        assert!(
            parse_set("a.b=1,x")
                .unwrap_err()
                .to_string()
                .contains("`x`")
        );
    }
}
