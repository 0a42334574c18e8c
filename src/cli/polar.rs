//! `capsize polar`: the limiting (significant) wave height against heading at each speed
//! (docs/method.md 11.2), `polar.csv`, `polar.png` and `summary.json`. At zero speed every
//! heading is the beam-sea limit rescaled by the beam-sea moment over the moment at that heading,
//! 1/|sin(mu) sin(X)/X| with the ship-length factor (exact, no new basin) where that holds;
//! at speed each heading is its own assessment. The wave period is the same for every case: the
//! ship file's `waves.period_s`, or the resonant period of beam seas (the natural roll period);
//! in an irregular sea the peak period.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::time::Instant;

use serde::Serialize;

use super::load::{
    self as load, Conditions, Conventions, build_model, conventions, default_out, origin, to_json,
};
use crate::basin::BasinCache;
use crate::cli::progress::Progress;
use crate::cli::{self, PolarArgs};
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::roll::RollModel;
use crate::roll::seaway::Sea;
use crate::ship::{self, KNOT, Ship, file as shipfile};
use crate::study::limit;
use crate::study::polar::{self, Method, PolarRow};
use crate::{Result, input_err};

#[derive(Serialize)]
struct Summary<'a> {
    program: &'static str,
    version: &'static str,
    command: &'static str,
    ship_file: String,
    overrides: &'a BTreeMap<String, String>,
    conventions: Conventions,
    heading_convention: &'static str,
    sea: String,
    /// Wave period (regular) or peak period (irregular), s.
    wave_period_s: f64,
    wave_length_m: f64,
    /// Breaking height lambda/7 of the regular wave, m (`null` in an irregular sea).
    breaking_height_m: Option<f64>,
    natural_roll_period_s: f64,
    lpp_m: f64,
    height_tolerance_m: f64,
    thresholds: BTreeMap<&'static str, String>,
    rows: &'a [PolarRow],
    basins_computed: usize,
    basins_reused: usize,
    threads: usize,
    run_time_s: f64,
}

/// The heading convention every output states.
pub const HEADING_CONVENTION: &str = "mu = heading of the ship relative to the waves, deg: 0 following seas, 90 beam seas from starboard, 180 head seas, 270 beam seas from port; encounter frequency omega_e = |omega - (omega^2/g) U cos mu| (deep water)";

/// Run the polar.
pub fn run(args: PolarArgs) -> Result<()> {
    let start = Instant::now();
    let tolerance = args.height_tolerance;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(input_err!(
            "`--height-tolerance` must be a positive height in m; found {tolerance}"
        ));
    }
    let headings = cli::parse_values("--headings", &args.headings)?;
    if let Some(h) = headings.iter().find(|h| !(0.0..360.0).contains(*h)) {
        return Err(input_err!(
            "`--headings` must lie in [0, 360) deg (0 following, 90 beam, 180 head seas); found {h}"
        ));
    }
    let own = Conditions::One(None);
    let c = ship::load(
        &args.ship,
        &mut load::overrides(&args.run, None, &args.set, own),
    )?
    .into_first();
    let (mut base, overrides, ship0) = (c.table, c.applied, c.ship);
    let name = origin(&args.ship);
    let speeds = match &args.speeds_kn {
        Some(s) => cli::parse_values("--speeds-kn", s)?,
        None => vec![ship0.hull.speed / KNOT],
    };
    if let Some(u) = speeds.iter().find(|u| **u < 0.0) {
        return Err(input_err!(
            "`--speeds-kn` must be speeds >= 0 kn; found {u}"
        ));
    }
    if ship0.waves.excitation_per_height.is_some() {
        return Err(input_err!(
            "{name}: `waves.excitation_per_height` fixes M0 per metre whatever the heading; `polar` needs the excitation estimated from the hull (W GM r k H/2 sin mu), so remove that key"
        ));
    }
    let irregular = ship0.waves.spectrum.is_irregular();
    // One wave period for every case: the beam-sea one of the ship file (its resonant period
    // when `waves.period_s` is not given, which at 90 deg does not depend on speed).
    let mut beam_table = base.clone();
    shipfile::set_key(&mut beam_table, "waves.heading_deg", 90.0)?;
    let beam_ship = ship::from_table(beam_table, &name)?;
    let beam_model = build_model(&beam_ship, &args.ship)?;
    let (period, sea_text) = if irregular {
        let sea = Sea::new(&beam_ship, &beam_model, 1.0)?;
        (sea.peak_period, crate::study::stochastic::convention(&sea))
    } else {
        (
            beam_model.excitation.wave_period.value,
            "regular waves".to_string(),
        )
    };
    if !irregular {
        shipfile::set_key(&mut base, "waves.period_s", period)?;
    }
    let omega = 2.0 * PI / period;
    let breaking = (!irregular).then(|| limit::breaking_height(omega));
    let (lpp, lwl) = (ship0.hull.lpp, ship0.hull.lwl);
    let t_roll = beam_model.real.period_n;
    let wind = beam_model.wind.is_some();

    let build = |speed: f64, heading: f64| -> Result<(Ship, RollModel)> {
        let mut t = base.clone();
        shipfile::set_key(&mut t, "hull.speed_kn", speed)?;
        shipfile::set_key(&mut t, "waves.heading_deg", heading)?;
        let case = |e: crate::Error| {
            input_err!(
                "speed {} kn, heading {} deg: {e}",
                crate::numbers::csv(speed),
                crate::numbers::csv(heading)
            )
        };
        let s = ship::from_table(t, &name).map_err(case)?;
        let m = build_model(&s, &args.ship).map_err(case)?;
        Ok((s, m))
    };
    // Validate every case that will be built before computing any basin.
    let mut plan = Vec::new();
    for &u in &speeds {
        for &mu_deg in &headings {
            let mu = mu_deg.to_radians();
            let s = polar::screen(omega, mu, u * KNOT, lpp, lwl, t_roll);
            let method = if s.overtaking {
                Method::Overtaking
            } else if s.moment_factor().abs() <= polar::NO_EXCITATION {
                Method::NoExcitation
            } else if u == 0.0 && polar::rescaling_applies(s.moment_factor(), wind) {
                Method::BeamRescaling
            } else {
                Method::Direct
            };
            let built = match method {
                Method::Direct => Some(build(u, mu_deg)?),
                _ => None,
            };
            plan.push((u, mu_deg, s, method, built));
        }
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.ship, "-polar"));
    let _lock = files::lock_dir(&out)?;
    for w in &beam_model.warnings {
        eprintln!("warning: {w}");
    }

    let progress = Progress::new(0, args.run.quiet);
    let mut cache = BasinCache::with_options(args.run.basin_options());
    let result = (|| -> Result<Vec<PolarRow>> {
        let needs_beam = plan.iter().any(|p| p.3 == Method::BeamRescaling);
        let beam_limit = if needs_beam {
            let (s, m) = build(0.0, 90.0)?;
            polar::limit_of(&s, &m, &mut cache, &progress, tolerance)?
        } else {
            None
        };
        let mut rows = Vec::with_capacity(plan.len());
        for (u, mu_deg, s, method, built) in &plan {
            let limit = match (method, built) {
                (Method::BeamRescaling, _) => {
                    polar::rescaled(beam_limit, s.moment_factor(), breaking)
                }
                (Method::Direct, Some((ship, model))) => {
                    polar::limit_of(ship, model, &mut cache, &progress, tolerance)?
                }
                _ => None,
            };
            let valid = !(s.parametric_roll
                || s.surf_riding
                || matches!(method, Method::NoExcitation | Method::Overtaking));
            rows.push(PolarRow {
                speed_kn: *u,
                heading_deg: *mu_deg,
                screening: *s,
                limiting_height_m: limit,
                method: *method,
                model_valid: valid,
                note: polar::note_of(s, *method, limit, irregular),
            });
        }
        Ok(rows)
    })();
    progress.finish();
    let rows = result?;
    crate::cli::progress::check_interrupt()?;

    let thresholds = BTreeMap::from([
        (
            "parametric_roll",
            format!(
                "|cos mu| >= {}, lambda/L_pp in [{}, {}], T_roll/T_e within {} % of 2 (screening, not a rule)",
                polar::thresholds::PARAMETRIC_COS,
                polar::thresholds::PARAMETRIC_WAVELENGTH[0],
                polar::thresholds::PARAMETRIC_WAVELENGTH[1],
                100.0 * polar::thresholds::PARAMETRIC_RATIO_BAND
            ),
        ),
        (
            "surf_riding",
            format!(
                "following and quartering seas (cos mu >= cos 45 deg) with U cos mu > {} sqrt(L_pp) kn (MSC.1/Circ.1228; Fn about 0.3)",
                polar::thresholds::SURF_KNOTS_PER_SQRT_M
            ),
        ),
    ]);
    let wave_length = 2.0 * PI * crate::G / (omega * omega);
    let summary = Summary {
        program: "capsize",
        version: crate::VERSION,
        command: "polar",
        ship_file: name,
        overrides: &overrides,
        conventions: conventions(ship0.imo.reference),
        heading_convention: HEADING_CONVENTION,
        sea: sea_text,
        wave_period_s: period,
        wave_length_m: wave_length,
        breaking_height_m: breaking,
        natural_roll_period_s: t_roll,
        lpp_m: lpp,
        height_tolerance_m: tolerance,
        thresholds,
        rows: &rows,
        basins_computed: cache.computed,
        basins_reused: cache.reused,
        threads: rayon::current_num_threads(),
        run_time_s: start.elapsed().as_secs_f64(),
    };
    let json = to_json(&summary)?;
    let mut set = OutputSet::new();
    set.add(out.join("polar.csv"), polar::to_csv(&rows).into_bytes());
    set.add(
        out.join("polar.png"),
        plot::polar::polar_png(&plot::polar::PolarPicture {
            ship_name: &ship0.name,
            rows: &rows,
            irregular,
            breaking_height: breaking,
            caption: format!(
                "{} T = {period:.2} s (lambda = {wave_length:.0} m, L_pp = {lpp:.0} m); T_roll = {t_roll:.2} s; reference: {}",
                if irregular { "peak period" } else { "regular waves," },
                super::load::reference_label(ship0.imo.reference)
            ),
        })?,
    );
    set.add(out.join("summary.json"), json.clone().into_bytes());
    let written = set.write()?;
    if args.json {
        print!("{json}");
        return Ok(());
    }
    print!("{}", table(&ship0.name, &rows, irregular, period));
    if let Some(note) = beam_model.capsize_note() {
        println!("note: {note}");
    }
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

/// The human summary.
fn table(name: &str, rows: &[PolarRow], irregular: bool, period: f64) -> String {
    let mut t = format!(
        "Limiting {} against heading for {name} ({} T = {period:.3} s; {HEADING_CONVENTION})\n",
        if irregular {
            "significant height Hs"
        } else {
            "wave height H"
        },
        if irregular {
            "peak period"
        } else {
            "wave period"
        }
    );
    let _ = writeln!(
        t,
        "{:>7} {:>8} {:>9} {:>8} {:>6} {:>9} {:>15}  flags",
        "U [kn]", "mu [deg]", "we [r/s]", "M0/M0b", "Fn", "limit [m]", "method"
    );
    for r in rows {
        let s = &r.screening;
        let mut flags = Vec::new();
        if s.parametric_roll {
            flags.push("parametric roll");
        }
        if s.surf_riding {
            flags.push("surf-riding");
        }
        let method = match r.method {
            Method::BeamRescaling => "beam/|M0/M0b|",
            Method::Direct => "direct",
            Method::NoExcitation => "no excitation",
            Method::Overtaking => "overtaking",
        };
        let _ = writeln!(
            t,
            "{:>7.2} {:>8.1} {:>9.4} {:>8.4} {:>6.3} {:>9} {:>15}  {}",
            r.speed_kn,
            r.heading_deg,
            s.encounter_frequency_rad_s,
            s.moment_factor(),
            s.froude_number,
            r.limiting_height_m
                .map_or("-".to_string(), |v| format!("{v:.3}")),
            method,
            if flags.is_empty() {
                String::new()
            } else {
                format!("{}: 1-DOF not valid", flags.join(", "))
            }
        );
    }
    t
}
