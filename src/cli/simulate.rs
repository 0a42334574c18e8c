//! `capsize simulate`: roll time histories of the real ship from one start (docs/cli.md), in
//! the regular wave of the ship file or realisations of its irregular sea; `roll.csv`,
//! `roll.png` (roll against time, and the phase-plane trajectory over the safe basin of the same
//! wave train and duration) and `summary.json` with the statistics beside the linear prediction.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::time::Instant;

use serde::Serialize;

use super::load::{
    self as load, Conventions, build_model, condition_suffix, conventions, default_out, origin,
    to_json,
};
use crate::basin::{self, CellCentres, Grid, Integration};
use crate::cli::progress::Progress;
use crate::cli::{self, SimulateArgs};
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::roll::Which;
use crate::roll::sea::linear::Prediction;
use crate::roll::seaway::Sea;
use crate::ship::Conditions;
use crate::study::assess;
use crate::study::simulate::{self, Settings, Statistics};
use crate::study::stochastic;
use crate::{Result, input_err};

#[derive(Serialize)]
struct Summary<'a> {
    program: &'static str,
    version: &'static str,
    command: &'static str,
    ship_file: String,
    overrides: &'a BTreeMap<String, String>,
    conventions: Conventions,
    /// "regular" or the irregular sea's conventions.
    sea: String,
    /// H (regular) or Hs (irregular), m.
    wave_height_m: f64,
    initial_roll_rad: f64,
    initial_roll_rate_rad_s: f64,
    integration: Integration,
    realisations: usize,
    statistics_window_s: [f64; 2],
    capsize_angles_rad: [f64; 2],
    /// Pooled over the realisations.
    sigma_phi_rad: f64,
    sigma_phi_rate_rad_s: f64,
    mean_phi_rad: f64,
    max_abs_phi_rad: f64,
    zero_crossing_period_s: Option<f64>,
    capsize_time_s: Option<f64>,
    capsized_realisations: usize,
    /// The linear prediction (`sigma_phi_spectral_rad`, `sigma_phi_rate_spectral_rad_s`, ...).
    linear_prediction: &'a Prediction,
    linear_prediction_method: &'static str,
    per_realisation: Vec<RunOut>,
    basin: BasinOut,
    warnings: &'a [String],
    /// Where the wall time and thread count went.
    timings: &'static str,
}

#[derive(Serialize)]
struct RunOut {
    /// 1-based; `null` in a regular wave.
    realisation: Option<usize>,
    statistics: Statistics,
}

/// The safe basin drawn behind the phase-plane trajectory.
#[derive(Serialize)]
struct BasinOut {
    what: String,
    grid: Grid,
    safe_cells: usize,
    cells: usize,
    /// The cell holding the start, and whether it is safe (its centre's trajectory capsizes
    /// exactly when that cell does; the start itself need not be a centre).
    start_cell: Option<usize>,
    start_cell_safe: Option<bool>,
}

/// Run the simulation.
pub fn run(args: SimulateArgs) -> Result<()> {
    let t_start = Instant::now();
    if !(args.height.is_finite() && args.height >= 0.0) {
        return Err(input_err!(
            "`--height` must be a wave height >= 0 m; found {}",
            args.height
        ));
    }
    let start = match &args.initial {
        None => [0.0, 0.0],
        Some(s) => parse_initial(s)?,
    };
    let one = Conditions::One(args.case.condition.name());
    let c = crate::ship::load(
        &args.ship,
        &mut load::overrides(&args.case.run, None, &args.case.set, one),
    )?
    .into_first();
    let (ship, overrides) = (c.ship, c.applied);
    let model = build_model(&ship, &args.ship)?;
    let irregular = ship.waves.spectrum.is_irregular();
    let realisations = match (irregular, args.realisations) {
        (false, Some(n)) => {
            return Err(input_err!(
                "`--realisations` {n} needs an irregular sea (`waves.spectrum = \"jonswap\"` or \"pierson-moskowitz\"); {} has regular waves",
                origin(&args.ship)
            ));
        }
        (false, None) => 1,
        (true, Some(0)) => {
            return Err(input_err!("`--realisations` must be at least 1; found 0"));
        }
        (true, Some(n)) if n as i64 > crate::ship::MAX_SEA_COUNT => {
            return Err(input_err!(
                "`--realisations` must be at most {}; found {n}",
                crate::ship::MAX_SEA_COUNT
            ));
        }
        (true, n) => n.unwrap_or(ship.waves.realisations),
    };
    crate::cli::memory::check(
        crate::study::memory::simulate_bytes(&ship, realisations),
        args.case.run.max_memory_gb,
        &format!(
            "`simulate` of {realisations} run(s) of {} s at {} s steps",
            ship.basin.duration, ship.basin.time_step
        ),
    )?;
    let sea = if irregular {
        Some(Sea::new(&ship, &model, args.height)?)
    } else {
        None
    };
    let eq = match &sea {
        Some(s) => s.equation(&model, Which::Real, args.height),
        None => model.equation(Which::Real, args.height)?,
    };
    let integ = assess::integration_of(&ship);
    let mut warnings: Vec<String> = model.warnings.clone();
    warnings.extend(basin::check_time_step_on(
        &eq,
        &integ,
        &assess::grid_of(&ship, &model),
    )?);
    warnings.extend(implausible_run(
        &ship,
        &model,
        sea.as_ref(),
        args.height,
        start,
    ));
    let out = args.out.clone().unwrap_or_else(|| {
        default_out(
            &args.ship,
            &format!("{}-simulate", condition_suffix(&overrides)),
        )
    });
    let _lock = files::lock_dir(&out)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }

    let settings = Settings {
        height: args.height,
        start,
        integration: integ,
        realisations,
    };
    let sim = simulate::run(&model, sea.as_ref(), &settings)?;
    // The capsize angles the runs used (the wind's windward angle and a flooding angle included).
    let [phi_low, phi_v] = sim.capsize_angles;
    if start[0].is_nan() || start[0] > phi_v || start[0] < phi_low {
        let w = format!(
            "`--initial` roll {:.2} deg lies beyond the capsize angles ({:.2} deg to windward, {:.2} deg to leeward): the run counts as capsized at its first step",
            start[0].to_degrees(),
            phi_low.to_degrees(),
            phi_v.to_degrees()
        );
        eprintln!("warning: {w}");
        warnings.push(w);
    }
    // The safe basin of the first run's wave train over the same duration: the trajectory's
    // own cell is safe exactly when a trajectory from its centre survives.
    let grid = assess::grid_of(&ship, &model);
    let first = sim.runs.first().expect("at least one run");
    let progress = Progress::cells((grid.n_phi * grid.n_rate) as u64, args.case.run.quiet);
    let b = basin::compute_driven(
        &eq,
        &first.moment,
        &grid,
        &integ,
        &args.case.run.basin_options(),
        &progress,
    );
    progress.finish();
    let b = b?;
    crate::cli::progress::check_interrupt()?;
    let start_cell = CellCentres::new(&grid).cell_of(grid.n_rate, start[0], start[1]);

    let d = 180.0 / PI;
    let wave = match &sea {
        None => format!(
            "regular wave H = {} m, T = {:.3} s (omega_e = {:.4} rad/s)",
            args.height, model.excitation.wave_period.value, eq.omega
        ),
        Some(s) => format!(
            "irregular sea Hs = {} m, T_p = {:.3} s, realisation 1 of {realisations}",
            args.height, s.peak_period
        ),
    };
    let caption = format!(
        "filled dot: start ({:.2} deg, {:.2} deg/s) at t = 0; ring: {}; RK4 step {:.5} s; heading {:.0} deg (90 = beam)\nlight cells: the safe basin of this wave train over {} s (starts that do not capsize)",
        start[0] * d,
        start[1] * d,
        match first.trajectory.capsize_time() {
            Some(t) => format!("capsize at {t:.2} s"),
            None => format!("state at {} s", integ.duration),
        },
        first.trajectory.dt,
        model.excitation.heading * d,
        integ.duration
    );
    let png = plot::sea::history_png(&plot::sea::History {
        ship_name: &ship.name,
        wave: &wave,
        dt: first.trajectory.dt,
        start,
        states: &first.trajectory.states,
        phi_v: sim.capsize_angles[1],
        phi_low: sim.capsize_angles[0],
        basin: Some((grid, &b.safe)),
        caption,
    })?;

    let p = &sim.pooled;
    let summary = Summary {
        program: "capsize",
        version: crate::VERSION,
        command: "simulate",
        ship_file: origin(&args.ship),
        overrides: &overrides,
        conventions: conventions(ship.imo.reference),
        sea: sea
            .as_ref()
            .map_or("regular waves".to_string(), stochastic::convention),
        wave_height_m: args.height,
        initial_roll_rad: start[0],
        initial_roll_rate_rad_s: start[1],
        integration: Integration {
            duration: integ.duration,
            dt: first.trajectory.dt,
        },
        realisations,
        statistics_window_s: [sim.transient, integ.duration],
        capsize_angles_rad: sim.capsize_angles,
        sigma_phi_rad: p.sigma_phi_rad,
        sigma_phi_rate_rad_s: p.sigma_phi_rate_rad_s,
        mean_phi_rad: p.mean_phi_rad,
        max_abs_phi_rad: p.max_abs_phi_rad,
        zero_crossing_period_s: p.zero_crossing_period_s,
        capsize_time_s: p.capsize_time_s,
        capsized_realisations: sim
            .runs
            .iter()
            .filter(|r| r.trajectory.capsize_step.is_some())
            .count(),
        linear_prediction: &sim.prediction,
        linear_prediction_method: if sea.is_some() {
            "spectral integral of the linearised roll over the synthesised band, quadratic damping by stochastic linearisation B_eq = B1 + sqrt(8/pi) B2 sigma_phi' (docs/method.md, Irregular seas and heading)"
        } else {
            "steady harmonic response of the linearised roll, quadratic damping by equal energy per cycle B_eq = B1 + 8/(3 pi) B2 omega Phi; sigma = Phi/sqrt 2 (docs/method.md 11.1)"
        },
        per_realisation: sim
            .runs
            .iter()
            .map(|r| RunOut {
                realisation: r.realisation,
                statistics: r.statistics,
            })
            .collect(),
        basin: BasinOut {
            what: "safe basin of the real ship under the first run's wave train, same duration and step (light cells of roll.png)".into(),
            grid,
            safe_cells: b.safe_cells,
            cells: b.safe.len(),
            start_cell,
            start_cell_safe: start_cell.map(|c| b.safe[c]),
        },
        warnings: &warnings,
        timings: "wall time and thread count are in timings.json beside this file, so that this file is the same however the simulation was run",
    };
    let json = to_json(&summary)?;
    let mut set = OutputSet::new();
    let timing = crate::study::shard::Timing::new(
        crate::study::shard::Shard::WHOLE,
        realisations,
        t_start,
        1,
        0,
    );
    set.add(
        out.join("timings.json"),
        super::partial::timings_json(&[timing])?.0.into_bytes(),
    );
    set.add(out.join("roll.csv"), simulate::to_csv(&sim).into_bytes());
    set.add(out.join("roll.png"), png);
    set.add(out.join("summary.json"), json.clone().into_bytes());
    crate::cli::progress::check_interrupt()?;
    let written = set.write()?;
    if args.json {
        print!("{json}");
        return Ok(());
    }
    print!("{}", table(&ship.name, &wave, &sim, realisations));
    println!(
        "{} files written to {} in {:.1} s",
        written.len(),
        out.display(),
        t_start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// What makes a simulation describe the model rather than the ship, as `assess` warns for its
/// heights: a regular wave above its breaking height lambda/7 (or a sea steeper than the DNV
/// limit), a start outside the basin window (its cell cannot be shown or looked up).
fn implausible_run(
    ship: &crate::ship::Ship,
    model: &crate::roll::RollModel,
    sea: Option<&Sea>,
    height: f64,
    start: [f64; 2],
) -> Vec<String> {
    let mut w = Vec::new();
    match sea {
        None => {
            let breaking = crate::study::limit::breaking_height(model.excitation.wave_frequency);
            if height > breaking {
                w.push(format!(
                    "`--height` {height} m is above the breaking height lambda/7 = {breaking:.2} m of regular waves of period {:.2} s (lambda = {:.1} m): such waves do not exist, and the run describes the model, not the ship",
                    model.excitation.wave_period.value, model.excitation.wave_length
                ));
            }
        }
        Some(s) => {
            let h_steep = crate::roll::seaway::limiting_significant_height(s.peak_period);
            if height > h_steep {
                w.push(format!(
                    "`--height` Hs = {height} m is above Hs = {h_steep:.2} m, the steepest sea state of T_p = {:.2} s (DNV-RP-C205): such a sea does not develop (it breaks first), and the run describes the model, not a sea the ship can meet",
                    s.peak_period
                ));
            }
        }
    }
    let d = 180.0 / PI;
    let g = assess::grid_of(ship, model);
    let inside = |x: f64, [a, b]: [f64; 2]| x >= a && x <= b;
    if !(inside(start[0], g.phi_range) && inside(start[1], g.rate_range)) {
        w.push(format!(
            "`--initial` ({:.2} deg, {:.2} deg/s) lies outside the basin window, roll [{:.2}, {:.2}] deg x rate [{:.2}, {:.2}] deg/s: roll.png draws it at the window's edge and summary.json has no start cell",
            start[0] * d,
            start[1] * d,
            g.phi_range[0] * d,
            g.phi_range[1] * d,
            g.rate_range[0] * d,
            g.rate_range[1] * d
        ));
    }
    w
}

/// `--initial ROLL_DEG,RATE_DEG_S` in rad and rad/s.
fn parse_initial(s: &str) -> Result<[f64; 2]> {
    let v = cli::parse_values("--initial", s)?;
    match v.as_slice() {
        [roll, rate] => Ok([roll.to_radians(), rate.to_radians()]),
        _ => Err(input_err!(
            "`--initial` must be two numbers `ROLL_DEG,RATE_DEG_S` (e.g. `10,0`); found `{s}`"
        )),
    }
}

/// The human summary.
fn table(name: &str, wave: &str, sim: &simulate::Simulation, realisations: usize) -> String {
    let d = 180.0 / PI;
    let mut t = format!("capsize {}: {name}, {wave}\n", crate::VERSION);
    let p = &sim.pooled;
    let lp = &sim.prediction;
    let _ = writeln!(
        t,
        "statistics after the transient ({:.1} s), pooled over {realisations} run(s); linear prediction beside:",
        sim.transient
    );
    // A statistic with no sample (every run capsized before the window) is undefined: NaN in
    // the numbers, null in summary.json, "undefined" here.
    let num = |v: f64, decimals: usize| {
        if v.is_finite() {
            format!("{v:.decimals$}")
        } else {
            "undefined".to_string()
        }
    };
    let _ = writeln!(
        t,
        "  sigma_phi      {:>9} deg    linear {:>9} deg",
        num(p.sigma_phi_rad * d, 4),
        num(lp.sigma_phi * d, 4)
    );
    let _ = writeln!(
        t,
        "  sigma_phi'     {:>9} deg/s  linear {:>9} deg/s",
        num(p.sigma_phi_rate_rad_s * d, 4),
        num(lp.sigma_rate * d, 4)
    );
    let _ = writeln!(
        t,
        "  T_z            {:>9} s      linear {:>9} s",
        p.zero_crossing_period_s
            .map_or("-".to_string(), |v| format!("{v:.3}")),
        num(lp.zero_crossing_period, 3)
    );
    let _ = writeln!(
        t,
        "  max |phi|      {:>9} deg (whole run); mean phi {} deg",
        num(p.max_abs_phi_rad * d, 3),
        num(p.mean_phi_rad * d, 4)
    );
    let capsized: Vec<String> = sim
        .runs
        .iter()
        .filter_map(|r| {
            r.trajectory.capsize_time().map(|c| match r.realisation {
                Some(j) => format!("realisation {j} at {c:.2} s"),
                None => format!("at {c:.2} s"),
            })
        })
        .collect();
    if capsized.is_empty() {
        let _ = writeln!(t, "  no capsize within the duration");
    } else {
        let _ = writeln!(t, "  capsized: {}", capsized.join(", "));
    }
    t
}
