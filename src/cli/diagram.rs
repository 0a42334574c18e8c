//! `capsize diagram`: the capsize diagram over wave periods (one row per period of the limiting
//! height, GIM 50 %, capsize from rest, Melnikov onset and breaking height), its picture and
//! the worst period. One basin cache serves every period, so the calm basins are computed once.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::time::Instant;

use serde::Serialize;

use super::load::{
    apply_overrides, apply_sets, build_model, default_out, origin, read_table, to_json,
};
use crate::basin::BasinCache;
use crate::cli::progress::Progress;
use crate::cli::{self, DiagramArgs};
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::roll::wave_frequency_for_encounter;
use crate::ship::{self, file as shipfile};
use crate::study::diagram::{self, DiagramRow};
use crate::{Result, input_err};

/// Default frequency ratios omega_e / omega_n: 0.6 to 1.4 in steps of 0.05 (17 periods).
pub const DEFAULT_RATIOS: &str = "0.6:1.4:0.05";

/// The x axis of the diagram: what the user gave.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// Wave period, s.
    Period,
    /// omega_e / omega_n.
    FrequencyRatio,
}

#[derive(Serialize)]
struct Summary<'a> {
    program: &'static str,
    version: &'static str,
    command: &'static str,
    ship_file: String,
    overrides: &'a BTreeMap<String, String>,
    conventions: super::load::Conventions,
    axis: Axis,
    natural_period_s: f64,
    omega_n_rad_s: f64,
    height_tolerance_m: f64,
    levels: BTreeMap<&'static str, &'static str>,
    rows: &'a [DiagramRow],
    worst_period_s: Option<f64>,
    worst_frequency_ratio: Option<f64>,
    smallest_limiting_height_m: Option<f64>,
    verdict: String,
    basins_computed: usize,
    basins_reused: usize,
    threads: usize,
    run_time_s: f64,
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
    let mut base = read_table(&args.ship)?;
    let mut overrides = apply_overrides(&mut base, &args.run, None)?;
    apply_sets(&mut base, &args.set.set, &mut overrides)?;
    let name = origin(&args.ship);
    let ship0 = ship::from_table(base.clone(), &name)?;
    let model0 = build_model(&ship0, &args.ship)?;
    let omega_n = model0.real.omega_n;

    let (axis, periods) = match (&args.periods, &args.frequency_ratios) {
        (Some(p), _) => {
            let values = cli::parse_values("--periods", p)?;
            if let Some(&t) = values.iter().find(|&&t| t <= 0.0) {
                return Err(input_err!("`--periods` must be positive (s); found {t}"));
            }
            (Axis::Period, values)
        }
        (None, r) => {
            let ratios =
                cli::parse_values("--frequency-ratios", r.as_deref().unwrap_or(DEFAULT_RATIOS))?;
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
                periods.push(2.0 * std::f64::consts::PI / omega);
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
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.ship, "-diagram"));
    let _lock = files::lock_dir(&out)?;
    for w in &model0.warnings {
        eprintln!("warning: {w}");
    }

    let progress = Progress::new(0, args.run.quiet);
    let mut cache = BasinCache::with_options(args.run.basin_options());
    let mut rows = Vec::with_capacity(cases.len());
    for (ship, model) in &cases {
        match diagram::row(ship, model, &mut cache, &progress, tolerance) {
            Ok(r) => rows.push(r),
            Err(e) => {
                progress.finish();
                return Err(e);
            }
        }
    }
    progress.finish();
    crate::cli::progress::check_interrupt()?;

    let worst = diagram::worst(&rows);
    let verdict = match worst {
        Some(w) => format!(
            "worst period T = {:.2} s (omega_e/omega_n = {:.2}): mean survivability falls below 100 % at H = {:.2} m",
            w.period_s,
            w.frequency_ratio,
            w.limiting_height_m.unwrap_or(f64::NAN)
        ),
        None => "the ship survives (mean >= 100 %) every non-breaking regular wave at every period computed".to_string(),
    };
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
        ("empty", "a level not reached below the breaking height"),
    ]);
    let summary = Summary {
        program: "capsize",
        version: crate::VERSION,
        command: "diagram",
        ship_file: name,
        overrides: &overrides,
        conventions: super::load::conventions(ship0.imo.reference),
        axis,
        natural_period_s: model0.real.period_n,
        omega_n_rad_s: omega_n,
        height_tolerance_m: tolerance,
        levels,
        rows: &rows,
        worst_period_s: worst.map(|w| w.period_s),
        worst_frequency_ratio: worst.map(|w| w.frequency_ratio),
        smallest_limiting_height_m: worst.and_then(|w| w.limiting_height_m),
        verdict: verdict.clone(),
        basins_computed: cache.computed,
        basins_reused: cache.reused,
        threads: rayon::current_num_threads(),
        run_time_s: start.elapsed().as_secs_f64(),
    };
    let json = to_json(&summary)?;
    let mut set = OutputSet::new();
    set.add(out.join("diagram.csv"), diagram::to_csv(&rows).into_bytes());
    set.add(
        out.join("diagram.png"),
        plot::diagram_png(
            &ship0.name,
            &rows,
            axis == Axis::Period,
            worst.map(|w| w.period_s),
        )?,
    );
    set.add(out.join("summary.json"), json.clone().into_bytes());
    let written = set.write()?;
    if args.json {
        print!("{json}");
        return Ok(());
    }
    let mut t = format!(
        "Capsize diagram of {} (T_n = {:.3} s; heights in m, empty = not reached below breaking)\n",
        ship0.name, model0.real.period_n
    );
    let _ = writeln!(
        t,
        "{:>8} {:>7} {:>9} {:>9} {:>9} {:>12} {:>9} {:>9}",
        "T [s]", "we/wn", "limit", "GIM 50%", "rest", "M0c [N m]", "Melnikov", "breaking"
    );
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
    for r in &rows {
        let _ = writeln!(
            t,
            "{:>8.3} {:>7.3} {:>9} {:>9} {:>9} {:>12} {:>9} {:>9.2}",
            r.period_s,
            r.frequency_ratio,
            f(r.limiting_height_m),
            f(r.gim50_height_m),
            f(r.rest_capsize_height_m),
            r.melnikov_moment_n_m
                .map_or("-".to_string(), |m| format!("{m:.4e}")),
            f(r.melnikov_height_m),
            r.breaking_height_m
        );
    }
    print!("{t}");
    println!("{verdict}");
    println!(
        "{} basins computed, {} reused; {} files written to {} in {:.1} s",
        cache.computed,
        cache.reused,
        written.len(),
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
