//! `capsize basin`: one safe basin as CSV, with its area.

use std::time::Instant;

use serde::Serialize;

use super::load::*;
use crate::cli::progress::Progress;
use crate::cli::{self, ShipChoice};
use crate::report::files::{self, OutputSet};
use crate::roll::Which;
use crate::study::assess::{self};
use crate::{Result, input_err};

#[derive(Serialize)]
struct BasinOut<'a> {
    ship_name: &'a str,
    ship: &'static str,
    wave_height_m: f64,
    safe_cells: usize,
    cells: usize,
    safe_area_rad2_s: f64,
    cell_area_rad2_s: f64,
    point_steps: u64,
    seconds: f64,
    threads: usize,
    equation: &'a crate::roll::equation::Equation,
    grid: crate::basin::Grid,
    integration: crate::basin::Integration,
    early_exit: EarlyExitOut,
    conventions: Conventions,
    warnings: &'a [String],
    /// The grid CSV, with `--out -` (stdout carries the JSON, so the grid goes inside it).
    #[serde(skip_serializing_if = "Option::is_none")]
    csv: Option<String>,
}

/// The early exits of one basin, for `basin --json`.
#[derive(Serialize)]
struct EarlyExitOut {
    /// Calm-water energy exit and certified trapping regions enabled (`--no-early-exit` off).
    enabled: bool,
    /// Trapping regions certified (forced basins).
    trapping_regions: usize,
    /// Their periods, in wave periods.
    region_periods: Vec<usize>,
    /// RK4 point-steps of the probe trajectories that searched for them (part of
    /// `point_steps`), also when none was certified.
    probe_point_steps: u64,
}

pub fn run(args: cli::BasinArgs) -> Result<()> {
    if !(args.height.is_finite() && args.height >= 0.0) {
        return Err(input_err!(
            "`--height` must be a wave height >= 0 m; found {}",
            args.height
        ));
    }
    let one = Conditions::One(args.case.condition.name());
    let ship = crate::ship::load(
        &args.ship,
        &mut overrides(&args.case.run, None, &args.case.set, one),
    )?
    .into_first()
    .ship;
    crate::cli::memory::check(
        crate::study::memory::basin_bytes(&ship),
        args.case.run.max_memory_gb,
        &format!(
            "`basin` on {} x {} cells",
            ship.basin.grid[0], ship.basin.grid[1]
        ),
    )?;
    let model = build_model(&ship, &args.ship)?;
    let which = match args.ship_kind {
        ShipChoice::Real => Which::Real,
        ShipChoice::Imo => Which::Imo,
    };
    let eq = model.equation(which, args.height)?;
    let grid = assess::grid_of(&ship, &model);
    let integ = assess::integration_of(&ship);
    let warnings = crate::basin::check_time_step_on(&eq, &integ, &grid)?;
    for w in model.warnings.iter().chain(&warnings) {
        eprintln!("warning: {w}");
    }
    // `--out -`: the grid is the single stream on stdout (inside the JSON with `--json`).
    let to_stdout = args.out.as_deref() == Some(std::path::Path::new("-"));
    let file_out = args.out.as_ref().filter(|_| !to_stdout);
    if let Some(out) = file_out {
        if out.is_dir() {
            return Err(input_err!(
                "`--out` `{}` is a directory; give the path of the CSV file to write",
                out.display()
            ));
        }
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            files::ensure_writable_dir(dir)?;
        }
    }
    let start = Instant::now();
    let progress = Progress::cells((grid.n_phi * grid.n_rate) as u64, args.case.run.quiet);
    let b = crate::basin::compute_with(
        &eq,
        &grid,
        &integ,
        &args.case.run.basin_options(),
        &progress,
    );
    progress.finish();
    let b = b?;
    let seconds = start.elapsed().as_secs_f64();
    crate::cli::progress::check_interrupt()?;
    if let Some(out) = file_out {
        // Through an `OutputSet`, which creates the directory checked above.
        let mut files = OutputSet::new();
        files.add(out.clone(), b.to_csv().into_bytes());
        crate::cli::progress::check_interrupt()?;
        files.write()?;
    }
    if args.json {
        let o = BasinOut {
            ship_name: &ship.name,
            ship: which.id(),
            wave_height_m: args.height,
            safe_cells: b.safe_cells,
            cells: b.safe.len(),
            safe_area_rad2_s: b.safe_area(),
            cell_area_rad2_s: b.cell_area(),
            point_steps: b.point_steps,
            seconds,
            threads: rayon::current_num_threads(),
            equation: &eq,
            grid,
            integration: b.integration,
            early_exit: EarlyExitOut {
                enabled: !args.case.run.no_early_exit,
                trapping_regions: b.traps.as_ref().map_or(0, |t| t.regions.len()),
                region_periods: b
                    .traps
                    .iter()
                    .flat_map(|t| t.regions.iter().map(|r| r.period))
                    .collect(),
                probe_point_steps: b.probe_steps,
            },
            conventions: conventions(ship.imo.reference),
            warnings: &warnings,
            csv: to_stdout.then(|| b.to_csv()),
        };
        print!("{}", to_json(&o)?);
    } else {
        let summary = format!(
            "{} ship, H = {} m: {} safe cells of {}, safe area {:.6} rad^2/s ({}x{} grid, {} s, dt {} s; {})",
            which.id(),
            args.height,
            b.safe_cells,
            b.safe.len(),
            b.safe_area(),
            grid.n_phi,
            grid.n_rate,
            b.integration.duration,
            b.integration.dt,
            FORCING_CONVENTION
        ) + &format!(
            "\ntime {:.3} s on {} threads ({:.3e} point-steps/s)",
            seconds,
            rayon::current_num_threads(),
            b.point_steps as f64 / seconds.max(1e-9)
        );
        if to_stdout {
            // stdout is the grid alone, so the summary goes to stderr.
            print!("{}", b.to_csv());
            eprintln!("{summary}");
        } else {
            println!("{summary}");
            if let Some(out) = file_out {
                println!("grid written to {}", out.display());
            }
        }
    }
    Ok(())
}
