//! One `run` per subcommand: load, validate, compute, write. Each reads like a table of contents;
//! the work is done by the modules it calls.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::basin::BasinCache;
use crate::cli::progress::Progress;
use crate::cli::{self, Cli, Command, RunFlags, ShipChoice};
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::roll::{RollModel, Which};
use crate::ship::file as shipfile;
use crate::ship::{self, Reference, Ship};
use crate::stability::criteria::CriteriaReport;
use crate::study::assess::{self, Assessment};
use crate::{Error, Result, input_err};

/// The forcing-phase convention, written into every output that depends on it.
pub const FORCING_CONVENTION: &str = "M0 cos(omega_e t), phase 0 at t = 0; initial conditions at cell centres; capsize when |phi| > phi_v after any RK4 step (the initial state itself is not tested: docs/method.md section 4, as peer_c2)";

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    let threads = match &cli.command {
        Command::Assess(a) => a.run.threads,
        Command::Basin(a) => a.run.threads,
        Command::Sweep(a) => a.run.threads,
        Command::Check(a) => a.run.threads,
        Command::Criteria(_)
        | Command::Coefficients(_)
        | Command::Completions(_)
        | Command::Man => None,
    };
    let pool = thread_pool(threads)?;
    pool.install(|| match cli.command {
        Command::Assess(a) => assess(a),
        Command::Criteria(a) => criteria_cmd(a),
        Command::Coefficients(a) => coefficients(a),
        Command::Basin(a) => basin_cmd(a),
        Command::Sweep(a) => crate::cli::sweep::run(a),
        Command::Check(a) => crate::cli::check::run(a),
        Command::Completions(a) => cli::shell::print(&cli::shell::completions_text(a.shell)),
        Command::Man => cli::shell::print(&cli::shell::man_page()?),
    })
}

/// Most worker threads accepted: more than a few per core only costs memory and scheduling.
const MAX_THREADS: usize = 256;

fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    if let Some(n) = threads
        && !(1..=MAX_THREADS).contains(&n)
    {
        return Err(input_err!(
            "`--threads` must be between 1 and {MAX_THREADS}; found {n}"
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Internal(format!("cannot start the thread pool: {e}")))
}

/// The ship file name as used in messages.
pub(crate) fn origin(path: &Path) -> String {
    path.display().to_string()
}

/// Read a ship file into a TOML table (the layer where overrides are applied).
pub fn read_table(path: &Path) -> Result<toml::Table> {
    let text = ship::read_text(path)?;
    shipfile::parse_table(&text, &origin(path))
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

/// Load and validate a ship with command-line overrides.
pub fn load_ship(
    path: &Path,
    run: &RunFlags,
    heights: Option<&str>,
) -> Result<(Ship, BTreeMap<String, String>)> {
    let mut table = read_table(path)?;
    let applied = apply_overrides(&mut table, run, heights)?;
    let ship = ship::from_table(table, &origin(path)).map_err(|e| name_flags(e, &applied))?;
    Ok((ship, applied))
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
fn name_flags(e: Error, applied: &BTreeMap<String, String>) -> Error {
    match e {
        Error::Input(mut msg) => {
            for (flag, key) in FLAG_KEYS {
                if let Some(value) = applied.get(flag)
                    && msg.contains(&format!("`{key}"))
                {
                    msg.push_str(&format!(" (`{key}` was set by `{flag}` {value})"));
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
        Error::Input(msg) => Error::Input(format!("{}: {msg}", origin(path))),
        other => other,
    })
}

pub(crate) fn default_out(path: &Path, suffix: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "ship".into());
    PathBuf::from("capsize-out").join(format!("{stem}{suffix}"))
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

/// `summary.json` of `assess`.
#[derive(Serialize)]
struct Summary<'a> {
    program: &'static str,
    version: &'static str,
    command: String,
    ship_file: String,
    overrides: &'a BTreeMap<String, String>,
    threads: usize,
    run_time_s: f64,
    conventions: Conventions,
    ship: &'a Ship,
    model: &'a RollModel,
    criteria: &'a CriteriaReport,
    survivability: &'a crate::study::survival::Survivability,
    limiting_wave_height_m: Option<f64>,
    zero_survivability_height_m: Option<f64>,
    verdict: &'a str,
    basins: &'a [assess::BasinRecord],
    basins_computed: usize,
    basins_reused: usize,
    warnings: Vec<String>,
}

fn assess(args: cli::AssessArgs) -> Result<()> {
    let start = Instant::now();
    let (ship, overrides) = load_ship(&args.ship, &args.run, args.heights.as_deref())?;
    let model = build_model(&ship, &args.ship)?;
    let criteria = &model.criteria;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.ship, ""));
    let _lock = files::lock_dir(&out)?;
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }

    let progress = Progress::new(assess::basin_requests(&ship) as u64, args.run.quiet);
    let mut cache = BasinCache::new();
    let result = assess::assess(&ship, &model, &mut cache, &progress);
    progress.finish();
    let a = result?;
    for w in &a.warnings {
        eprintln!("warning: {w}");
    }

    let mut files = OutputSet::new();
    files.add(
        out.join("survivability.csv"),
        a.survivability.to_csv().into_bytes(),
    );
    files.add(out.join("criteria.csv"), criteria.to_csv().into_bytes());
    let palette = match args.palette {
        cli::PaletteChoice::Paper => plot::Palette::Paper,
        cli::PaletteChoice::Colourblind => plot::Palette::ColourBlind,
    };
    let pictures = add_pictures(&mut files, &out, &ship, &model, &a, palette)?;
    let warnings: Vec<String> = model.warnings.iter().chain(&a.warnings).cloned().collect();
    let report = crate::report::html::report_html(&crate::report::html::ReportInput {
        version: crate::VERSION,
        ship_file: &origin(&args.ship),
        overrides: &overrides,
        ship: &ship,
        model: &model,
        criteria,
        survivability: &a.survivability,
        reference: reference_label(ship.imo.reference),
        conventions: FORCING_CONVENTION,
        warnings: &warnings,
        gz_png: &pictures.gz,
        survivability_png: &pictures.survivability,
        basin_pngs: &pictures.basins,
    });
    files.add(out.join("report.html"), report.into_bytes());
    let summary = Summary {
        program: "capsize",
        version: crate::VERSION,
        command: "assess".into(),
        ship_file: origin(&args.ship),
        overrides: &overrides,
        threads: rayon::current_num_threads(),
        run_time_s: start.elapsed().as_secs_f64(),
        conventions: conventions(ship.imo.reference),
        ship: &ship,
        model: &model,
        criteria,
        survivability: &a.survivability,
        limiting_wave_height_m: a.survivability.limiting_height,
        zero_survivability_height_m: a.survivability.zero_height,
        verdict: &a.survivability.verdict,
        basins: &a.records,
        basins_computed: cache.computed,
        basins_reused: cache.reused,
        warnings,
    };
    let json = to_json(&summary)?;
    files.add(out.join("summary.json"), json.clone().into_bytes());
    crate::cli::progress::check_interrupt()?;
    let written = files.write()?;
    let stale = files::remove_stale(&out, "basin_H", "m.png", &written)?;

    if args.json {
        print!("{json}");
    } else {
        println!("capsize {}: {}", crate::VERSION, ship.name);
        println!(
            "IMO 2008 IS Code Part A 2.2: {} ({} of {} criteria pass)",
            if criteria.all_pass { "PASS" } else { "FAIL" },
            criteria
                .results
                .iter()
                .filter(|r| r.pass == Some(true))
                .count(),
            criteria.results.len()
        );
        println!(
            "Survivability ({}; {}x{} grid, {} s): {}",
            reference_label(ship.imo.reference),
            ship.basin.grid[0],
            ship.basin.grid[1],
            ship.basin.duration,
            a.survivability.verdict
        );
        print!(
            "{}",
            a.survivability
                .to_table(reference_label(ship.imo.reference))
        );
        println!(
            "{} files written to {} in {:.1} s{}",
            written.len(),
            out.display(),
            start.elapsed().as_secs_f64(),
            if stale.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} basin picture(s) of an earlier run's heights removed",
                    stale.len()
                )
            }
        );
    }
    Ok(())
}

fn add_pictures(
    files: &mut OutputSet,
    out: &Path,
    ship: &Ship,
    model: &RollModel,
    a: &Assessment,
    palette: plot::Palette,
) -> Result<Pictures> {
    let mut pictures = Pictures::default();
    let grid = assess::grid_of(ship);
    let forcing = format!(
        "M0 cos(omega_e t), phase 0 at t = 0, T = {:.3} s, heading {:.0} deg",
        model.excitation.wave_period.value,
        model.excitation.heading * 180.0 / PI
    );
    let imo_label = reference_label(ship.imo.reference);
    for ((&h, real), imo) in ship.waves.heights.iter().zip(&a.real).zip(&a.imo) {
        let forcing = format!(
            "{forcing}; RK4 step {} s (real), {} s (IMO), {} s",
            real.integration.dt, imo.integration.dt, real.integration.duration
        );
        let png = plot::basin_png(&plot::BasinPicture {
            ship_name: &ship.name,
            wave_height: h,
            grid,
            real_safe: &real.safe,
            imo_safe: &imo.safe,
            imo_label,
            forcing: &forcing,
            palette,
        })?;
        files.add(out.join(format!("basin_H{h:.2}m.png")), png.clone());
        pictures.basins.push((h, png));
    }
    let surv = &a.survivability;
    pictures.survivability = plot::survivability_png(
        &ship.name,
        &surv.rows,
        surv.limiting_height,
        surv.zero_height,
        imo_label,
    )?;
    files.add(
        out.join("survivability.png"),
        pictures.survivability.clone(),
    );
    let table = match &ship.gz {
        ship::GzInput::Table { heel, gz, .. } => Some((heel.as_slice(), gz.as_slice())),
        ship::GzInput::Polynomial(_) => None,
    };
    pictures.gz = plot::gz_png(&plot::GzPicture {
        ship_name: &ship.name,
        table,
        real: &model.real.gz,
        imo: &model.imo.gz,
        gm: ship.hull.gm,
        flooding_angle: ship.hull.flooding_angle,
        criteria: Some(&model.criteria),
    })?;
    files.add(out.join("gz.png"), pictures.gz.clone());
    Ok(pictures)
}

/// The PNG bytes of the pictures, for `report.html`.
#[derive(Default)]
struct Pictures {
    gz: Vec<u8>,
    survivability: Vec<u8>,
    basins: Vec<(f64, Vec<u8>)>,
}

fn criteria_cmd(args: cli::CriteriaArgs) -> Result<()> {
    let ship = ship::load(&args.ship)?;
    let model = build_model(&ship, &args.ship)?;
    let report = &model.criteria;
    if args.json {
        print!("{}", to_json(&report)?);
    } else {
        println!("{} ({})", ship.name, origin(&args.ship));
        print!("{}", report.to_table());
    }
    Ok(())
}

#[derive(Serialize)]
struct CoefficientsOut<'a> {
    program: &'static str,
    version: &'static str,
    conventions: Conventions,
    ship: &'a Ship,
    model: &'a RollModel,
    #[serde(skip_serializing_if = "Option::is_none")]
    ikeda_at_request: Option<crate::roll::ikeda::IkedaDamping>,
}

fn coefficients(args: cli::CoefficientsArgs) -> Result<()> {
    let ship = ship::load(&args.ship)?;
    let model = build_model(&ship, &args.ship)?;
    let at = match (args.roll_amplitude_deg, args.frequency_rad_s) {
        (None, None) => None,
        (a, w) => {
            let amplitude = a.map_or(ship.roll.damping_amplitude, f64::to_radians);
            let omega = w.unwrap_or(model.real.omega_n);
            if !(amplitude.is_finite() && amplitude > 0.0 && amplitude < PI / 2.0) {
                return Err(input_err!(
                    "`--roll-amplitude-deg` must be in (0, 90); found {}",
                    a.unwrap_or_default()
                ));
            }
            if !(omega.is_finite() && omega > 0.0) {
                return Err(input_err!(
                    "`--frequency-rad-s` must be positive; found {omega}"
                ));
            }
            Some(RollModel::ikeda_at(&ship, amplitude, omega))
        }
    };
    if args.json {
        let out = CoefficientsOut {
            program: "capsize",
            version: crate::VERSION,
            conventions: conventions(ship.imo.reference),
            ship: &ship,
            model: &model,
            ikeda_at_request: at,
        };
        print!("{}", to_json(&out)?);
        return Ok(());
    }
    print!("{}", model.to_text(&ship));
    if let Some(d) = at {
        let n = &d.nondimensional;
        let m = &d.dimensional;
        println!(
            "\nSimplified Ikeda at phi_a = {:.3} deg, omega = {:.5} rad/s (omega^ = {:.4}):",
            d.roll_amplitude.to_degrees(),
            d.frequency,
            d.frequency_hat
        );
        println!(
            "  {:<12} {:>14} {:>16}",
            "component", "B44^ [-]", "B44 [N m s/rad]"
        );
        for (name, a, b) in [
            ("friction", n.friction, m.friction),
            ("wave", n.wave, m.wave),
            ("eddy", n.eddy, m.eddy),
            ("bilge keel", n.bilge_keel, m.bilge_keel),
            ("lift", n.lift, m.lift),
            ("total", n.total(), m.total()),
        ] {
            println!("  {name:<12} {a:>14.6e} {b:>16.6e}");
        }
        for w in &d.warnings {
            println!(
                "  warning: {} = {:.4} outside [{}, {}]: {}",
                w.parameter, w.value, w.range[0], w.range[1], w.action
            );
        }
    }
    Ok(())
}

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
    conventions: Conventions,
    warnings: &'a [String],
    #[serde(skip_serializing_if = "Option::is_none")]
    csv: Option<String>,
}

fn basin_cmd(args: cli::BasinArgs) -> Result<()> {
    if !(args.height.is_finite() && args.height >= 0.0) {
        return Err(input_err!(
            "`--height` must be a wave height >= 0 m; found {}",
            args.height
        ));
    }
    let (ship, _) = load_ship(&args.ship, &args.run, None)?;
    let model = build_model(&ship, &args.ship)?;
    let which = match args.ship_kind {
        ShipChoice::Real => Which::Real,
        ShipChoice::Imo => Which::Imo,
    };
    let eq = model.equation(which, args.height);
    let grid = assess::grid_of(&ship);
    let integ = assess::integration_of(&ship);
    let warnings = crate::basin::check_time_step(&eq, &integ)?;
    for w in model.warnings.iter().chain(&warnings) {
        eprintln!("warning: {w}");
    }
    if let Some(out) = &args.out {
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
    let b = crate::basin::compute(&eq, &grid, &integ)?;
    let seconds = start.elapsed().as_secs_f64();
    crate::cli::progress::check_interrupt()?;
    if let Some(out) = &args.out {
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
            conventions: conventions(ship.imo.reference),
            warnings: &warnings,
            csv: None,
        };
        print!("{}", to_json(&o)?);
    } else {
        println!(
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
        );
        println!(
            "time {:.3} s on {} threads ({:.3e} point-steps/s)",
            seconds,
            rayon::current_num_threads(),
            b.point_steps as f64 / seconds.max(1e-9)
        );
        if let Some(out) = &args.out {
            println!("grid written to {}", out.display());
        }
    }
    Ok(())
}
