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
use crate::roll::wave_slope as ws;
use crate::ship::{self, KNOT, Ship, file as shipfile};
use crate::study::limit;
use crate::study::polar::{self, Method, PolarRow};
use crate::study::shard::{Shard, Timing};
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
    /// Closeness tolerance of the MSC.1/Circ.1228 4.2.3 screens (fraction).
    screen_tolerance: f64,
    /// Where it came from; the default is capsize's choice, not the circular's.
    screen_tolerance_source: String,
    /// T_W of Circ.1228 4.2.2, s: the regular wave's period, or T_z of the sea.
    mean_wave_period_s: f64,
    mean_wave_period_kind: &'static str,
    /// How `wave_slope_deg` is measured, and the linear range's bound.
    wave_slope_basis: &'static str,
    linear_slope_limit_deg: f64,
    thresholds: BTreeMap<&'static str, String>,
    rows: &'a [PolarRow],
    basins_computed: usize,
    basins_reused: usize,
    /// The ship file's and the beam roll model's warnings, the sea's, then each case's (its roll
    /// model's and assessment's, prefixed by its speed and heading), as printed on stderr.
    warnings: &'a [String],
    /// Where the wall time and thread count went.
    timings: &'static str,
}

/// What `summary.json` says of the wall time and thread count, which `timings.json` holds.
const TIMINGS_NOTE: &str = "wall time and thread count are in timings.json beside this file, so that this file is the same however the polar was run";

/// The heading convention every output states.
pub const HEADING_CONVENTION: &str = "mu = heading of the ship relative to the waves, deg: 0 following seas, 90 beam seas from starboard, 180 head seas, 270 beam seas from port; encounter frequency omega_e = |omega - (omega^2/g) U cos mu| (deep water)";

/// A case of the plan: its values, how it is computed, and its ship and model where it is built.
type PlanCase<A, B, C> = (A, B, C, Method, Option<(Ship, RollModel)>);

/// The cases of the plan computed directly (an assessment with its limit search each), in order.
fn direct_cases<A, B, C>(plan: &[PlanCase<A, B, C>]) -> Vec<(&Ship, &RollModel)> {
    plan.iter()
        .filter(|p| p.3 == Method::Direct)
        .filter_map(|p| p.4.as_ref().map(|(s, m)| (s, m)))
        .collect()
}

/// The warnings of one case (`what` names it) that the polar has not said already: its roll
/// model's beyond the beam model's (`said`), then its assessment's, each prefixed by the case.
fn case_warnings(
    what: &str,
    model: &RollModel,
    assessed: Vec<String>,
    said: &[String],
) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for w in model
        .warnings
        .iter()
        .filter(|w| !said.contains(w))
        .chain(&assessed)
    {
        let w = format!("{what}: {w}");
        if !out.contains(&w) {
            out.push(w);
        }
    }
    out
}

/// Run the polar.
pub fn run(args: PolarArgs) -> Result<()> {
    let start = Instant::now();
    let tolerance = args.height_tolerance;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(input_err!(
            "`--height-tolerance` must be a positive height in m; found {tolerance}"
        ));
    }
    if let Some(t) = args.screen_tolerance {
        ship::check_screen_tolerance("--screen-tolerance", t)?;
    }
    let headings = cli::parse_values("--headings", &args.headings)?;
    if let Some(h) = headings.iter().find(|h| !(0.0..360.0).contains(*h)) {
        return Err(input_err!(
            "`--headings` must lie in [0, 360) deg (0 following, 90 beam, 180 head seas); found {h}"
        ));
    }
    cli::no_repeats("--headings", &headings)?;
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
    cli::no_repeats("--speeds-kn", &speeds)?;
    if ship0.waves.excitation_per_height.is_some() {
        return Err(input_err!(
            "{name}: `waves.excitation_per_height` fixes M0 per metre whatever the heading; `polar` needs the excitation estimated from the hull (W GM r k H/2 sin mu), so remove that key"
        ));
    }
    let irregular = ship0.waves.spectrum.is_irregular();
    let (screen_tolerance, screen_tolerance_source) =
        match (args.screen_tolerance, ship0.polar.screen_tolerance) {
            (Some(t), _) => (t, "--screen-tolerance".to_string()),
            (None, Some(t)) => (t, "polar.screen_tolerance".to_string()),
            (None, None) => (
                polar::DEFAULT_SCREEN_TOLERANCE,
                "capsize's default (MSC.1/Circ.1228 gives no number)".to_string(),
            ),
        };
    // One wave period for every case: the beam-sea one of the ship file (its resonant period
    // when `waves.period_s` is not given, which at 90 deg does not depend on speed).
    let mut beam_table = base.clone();
    shipfile::set_key(&mut beam_table, "waves.heading_deg", 90.0)?;
    let beam_ship = ship::from_table(beam_table, &name)?;
    let beam_model = build_model(&beam_ship, &args.ship)?;
    // T_W of Circ.1228 4.2.2: the wave itself, or the sea's mean zero-crossing period T_z (the
    // period an observer counts between zero up-crossings, which is what the master's guidance
    // describes; docs/method.md 11.2).
    let (period, sea_text, mean_period) = if irregular {
        let sea = Sea::new(&beam_ship, &beam_model, 1.0)?;
        (
            sea.peak_period,
            crate::study::stochastic::convention(&sea),
            sea.unit.zero_crossing_period(),
        )
    } else {
        let t = beam_model.excitation.wave_period.value;
        (t, "regular waves".to_string(), t)
    };
    if !irregular {
        shipfile::set_key(&mut base, "waves.period_s", period)?;
    }
    let omega = 2.0 * PI / period;
    let breaking = (!irregular).then(|| limit::breaking_height(omega));
    let (lpp, lwl) = (ship0.hull.lpp, ship0.hull.lwl);
    let t_roll = beam_model.real.period_n;
    // 4.2.2 is screened at the row's limit, or where there is none at the largest height
    // studied: the breaking height of a regular wave, the largest configured Hs of a sea.
    let ceiling = if irregular {
        ship0.waves.heights.last().copied()
    } else {
        breaking
    };
    // Warnings of the whole polar (beyond the ship file's and the beam model's): kept for
    // summary.json as they are printed.
    let mut sea_warnings: Vec<String> = Vec::new();
    if irregular {
        let n = ship0.waves.realisations;
        sea_warnings.push(format!(
            "irregular sea: each limiting Hs is interpolated between the configured `waves.heights_m` from realisation means of {n} wave train(s), with no limit search and no sampling error given{}",
            if n < 10 {
                format!(
                    "; with {n} realisation(s) a limit is the chance of so few trains: raise `waves.realisations`"
                )
            } else {
                String::new()
            }
        ));
        if tolerance != crate::study::assess::DEFAULT_HEIGHT_TOLERANCE {
            sea_warnings.push(format!(
                "`--height-tolerance` {tolerance} m has no effect in an irregular sea (no limit search; the limits are interpolated between `waves.heights_m`)"
            ));
        }
    }
    let wind = beam_model.wind.is_some();
    // A righting lever that varies in waves (`[geometry]` or `[gz_in_waves]`, regular seas)
    // makes every heading with a wave along the ship its own equation (docs/method.md 14.1):
    // the beam-sea rescaling does not hold there, and head and following seas are excited
    // parametrically although M0 = 0.
    let varies = !irregular && (ship0.geometry.is_some() || ship0.gz_in_waves.is_some());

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
            let k = omega * omega / crate::G;
            let e = &beam_model.excitation;
            let s = polar::screen(&polar::ScreenInput {
                omega,
                mean_omega: 2.0 * PI / mean_period,
                heading_deg: mu_deg,
                speed: u * KNOT,
                lpp,
                lwl,
                t_roll,
                tolerance: screen_tolerance,
            })
            .with_short_wave_ratio(e.short_wave_at(k, mu) / e.short_wave_at(k, PI / 2.0));
            // The beam-sea rescaling needs a beam moment at least as large as this heading's:
            // |M0(mu)/M0(90 deg)| <= 1. Past the first zero of the beam section factor the
            // ratio can exceed 1 (or be undefined), and a beam limit that is not reached would
            // then read as "no limit" at a heading with the larger moment: computed directly.
            let rescalable = s.moment_factor().abs() <= 1.0;
            let method = if s.overtaking {
                Method::Overtaking
            } else if varies && crate::roll::wave_gz::along_ship(mu) {
                Method::Direct
            } else if if irregular {
                // Each component has its own length and short-wave factors: only a heading
                // without a beam component has no moment at all.
                mu.sin().abs() <= polar::NO_EXCITATION
            } else {
                s.moment_factor().abs() <= polar::NO_EXCITATION
            } {
                Method::NoExcitation
            } else if u == 0.0
                && !irregular
                && rescalable
                && polar::rescaling_applies(s.moment_factor(), wind)
            {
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
    for w in beam_model.warnings.iter().chain(&sea_warnings) {
        eprintln!("warning: {w}");
    }

    // Each direct case is an assessment with its limit search (the rescaled ones reuse the beam
    // case's): the estimate the bar starts from, and the configured basins it will not announce.
    let mut assessed = direct_cases(&plan);
    if plan.iter().any(|p| p.3 == Method::BeamRescaling) {
        assessed.push((&beam_ship, &beam_model));
    }
    let estimate = assessed
        .iter()
        .map(|(s, m)| crate::study::assess::expected_requests(s, m, tolerance))
        .sum();
    let known = assessed
        .iter()
        .map(|(s, _)| crate::study::assess::basin_requests(s) as u64)
        .sum();
    let progress = Progress::estimated(estimate, known, args.run.quiet);
    let mut cache = BasinCache::with_options(args.run.basin_options());
    // Warnings of the cases themselves (their roll models and assessments), in plan order.
    let mut warnings: Vec<String> = Vec::new();
    let result = (|| -> Result<Vec<PolarRow>> {
        let needs_beam = plan.iter().any(|p| p.3 == Method::BeamRescaling);
        let beam = if needs_beam {
            let (s, m) = build(0.0, 90.0)?;
            let mut c = polar::limit_of(&s, &m, &mut cache, &progress, tolerance)?;
            c.warnings = case_warnings(
                "U = 0.00 kn, mu = 90.0 deg (the beam case the zero-speed headings are rescaled from)",
                &m,
                c.warnings,
                &beam_model.warnings,
            );
            c
        } else {
            polar::CaseLimit::default()
        };
        let beam_limit = (beam.limit, beam.uncertainty);
        warnings.extend(beam.warnings);
        // The direct cases side by side, each on a fork of the cache (results and counts as
        // one after the other, `BasinCache::map_forked`).
        let direct = direct_cases(&plan);
        let mut limits = cache
            .map_forked(&direct, |(ship, model), c| {
                polar::limit_of(ship, model, c, &progress, tolerance)
            })?
            .into_iter();
        let mut rows = Vec::with_capacity(plan.len());
        for (u, mu_deg, s, method, built) in &plan {
            let (limit, uncertainty) = match (method, built) {
                (Method::BeamRescaling, _) => {
                    let l = polar::rescaled(beam_limit.0, s.moment_factor(), breaking);
                    // H_mu = H_beam / |f|: the beam limit's uncertainty scales the same way.
                    let u = beam_limit
                        .1
                        .filter(|_| l.is_some())
                        .map(|u| u / s.moment_factor().abs());
                    (l, u)
                }
                (Method::Direct, Some((_, m))) => {
                    let c = limits.next().unwrap_or_default();
                    warnings.extend(case_warnings(
                        &format!("U = {u:.2} kn, mu = {mu_deg:.1} deg"),
                        m,
                        c.warnings,
                        &beam_model.warnings,
                    ));
                    (c.limit, c.uncertainty)
                }
                _ => (None, None),
            };
            // No verdict from a limit the grid cannot place (u above half of it): a rescaled
            // heading inherits the beam limit's, even where l_b/|f| lies above breaking (its
            // lower end (l_b - u_b)/|f| may not).
            let unresolved = match method {
                Method::BeamRescaling => {
                    matches!(beam_limit, (Some(l), Some(u)) if limit::unresolved(l, u))
                }
                _ => matches!((limit, uncertainty), (Some(l), Some(u)) if limit::unresolved(l, u)),
            };
            let mut s = s.at_height(limit.or(ceiling), lpp);
            s.wave_lever = built
                .as_ref()
                .is_some_and(|(_, m)| m.wave_restoring.is_some());
            // k of the wave, or k_p of the peak: omega is the one wave (peak) frequency.
            let slope = limit.map(|h| ws::slope_deg(omega * omega / crate::G, h));
            let valid =
                !(s.outside_model() || matches!(method, Method::NoExcitation | Method::Overtaking));
            rows.push(PolarRow {
                speed_kn: *u,
                heading_deg: *mu_deg,
                screening: s,
                limiting_height_m: limit,
                limit_uncertainty_m: uncertainty,
                limit_unresolved: unresolved,
                wave_slope_deg: slope,
                method: *method,
                model_valid: valid,
                note: {
                    let note = polar::note_of(
                        &s,
                        *method,
                        limit,
                        slope,
                        irregular,
                        built
                            .as_ref()
                            .is_some_and(|(_, m)| m.wave_restoring.is_some()),
                    );
                    if unresolved {
                        format!(
                            "limit unresolved on this grid ({} uncertainty exceeds half of it): no verdict for this heading, refine basin.grid; {note}",
                            if *method == Method::BeamRescaling {
                                "the beam-sea limit it is rescaled from has an"
                            } else {
                                "its"
                            }
                        )
                    } else {
                        note
                    }
                },
            });
        }
        Ok(rows)
    })();
    progress.finish();
    let rows = result?;
    crate::cli::progress::check_interrupt()?;
    // As the diagram warns: a limit the grid cannot place is shown with its uncertainty, and
    // said to be unresolved.
    // A direct case's own assessment gave its warnings (resolution, slope, run length, ...): say
    // them, each naming its case, before the rescaled rows' resolution.
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    // (The starboard beam-sea row is the beam case itself, whose warning is said above.)
    for r in rows
        .iter()
        .filter(|r| r.method == Method::BeamRescaling && r.heading_deg != 90.0)
    {
        if let (Some(h), Some(u)) = (r.limiting_height_m, r.limit_uncertainty_m)
            && crate::study::limit::coarse(u, tolerance)
        {
            warnings.push(format!(
                "U = {:.2} kn, mu = {:.1} deg: the limiting height {} m is resolved only to +- {u:.2} m by the grid (more than {} times `--height-tolerance` {tolerance} m); refine `basin.grid` before relying on it",
                r.speed_kn,
                r.heading_deg,
                crate::study::limit::with_uncertainty(h, Some(u)),
                crate::study::limit::RESOLUTION_FACTOR
            ));
            eprintln!("warning: {}", warnings[warnings.len() - 1]);
        }
    }

    let thresholds = thresholds(screen_tolerance, &screen_tolerance_source, lpp, irregular);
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
        screen_tolerance,
        screen_tolerance_source: screen_tolerance_source.clone(),
        mean_wave_period_s: mean_period,
        mean_wave_period_kind: if irregular {
            "zero-crossing period T_z = 2 pi sqrt(m0/m2) of the spectrum"
        } else {
            "the regular wave's period"
        },
        wave_slope_basis: ws::slope_basis(irregular),
        linear_slope_limit_deg: ws::LINEAR_SLOPE_LIMIT_DEG,
        thresholds,
        rows: &rows,
        basins_computed: cache.computed(),
        basins_reused: cache.reused,
        warnings: &beam_model
            .warnings
            .iter()
            .chain(&sea_warnings)
            .chain(&warnings)
            .cloned()
            .collect::<Vec<_>>(),
        timings: TIMINGS_NOTE,
    };
    let json = to_json(&summary)?;
    let mut set = OutputSet::new();
    let timing = Timing::new(
        Shard::WHOLE,
        rows.len(),
        start,
        cache.computed(),
        cache.reused,
    );
    set.add(
        out.join("timings.json"),
        super::partial::timings_json(&[timing])?.0.into_bytes(),
    );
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
    if rows
        .iter()
        .any(|r| r.wave_slope_deg.is_some_and(|v| !ws::in_linear_range(v)))
    {
        println!(
            "warning: * the limit's wave slope {} is above the {} deg the linear wave excitation is meant for (docs/method.md 3.3): those limits describe the model, not the ship",
            if irregular { "k_p Hs/2" } else { "k H/2" },
            ws::LINEAR_SLOPE_LIMIT_DEG
        );
    }
    println!(
        "screens: MSC.1/Circ.1228 4.2.1 surf-riding, 4.2.2 high-wave attack (T_W = {mean_period:.2} s{}), 4.2.3 synchronous and parametric rolling (T_R = {t_roll:.2} s, closeness tolerance {:.0} %, {screen_tolerance_source}); synchronous rolling is the resonance the model computes{}",
        if irregular { ", T_z of the sea" } else { "" },
        100.0 * screen_tolerance,
        if rows.iter().any(|r| r.screening.wave_lever) {
            "; with the file's righting lever in waves so is parametric rolling, and the others lie outside the 1-DOF model"
        } else {
            ", the others lie outside the 1-DOF model"
        }
    );
    if let Some(note) = beam_model.capsize_note() {
        println!("note: {note}");
    }
    println!(
        "{} basins computed, {} reused; {} files written to {} in {:.1} s",
        cache.computed(),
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
        "{:>7} {:>8} {:>9} {:>8} {:>6} {:>17} {:>11} {:>15}  flags",
        "U [kn]", "mu [deg]", "we [r/s]", "M0/M0b", "Fn", "limit [m]", "slope [deg]", "method"
    );
    for r in rows {
        let s = &r.screening;
        let flags = s.fired();
        let method = match r.method {
            Method::BeamRescaling => "beam/|M0/M0b|",
            Method::Direct => "direct",
            Method::NoExcitation => "no excitation",
            Method::Overtaking => "overtaking",
        };
        let _ = writeln!(
            t,
            "{:>7.2} {:>8.1} {:>9.4} {:>8.4} {:>6.3} {:>17} {:>11} {:>15}  {}",
            r.speed_kn,
            r.heading_deg,
            s.encounter_frequency_rad_s,
            s.moment_factor(),
            s.froude_number,
            match (r.limiting_height_m, r.limit_unresolved) {
                (None, true) => "unresolved".to_string(),
                (None, false) => "-".to_string(),
                (Some(v), unres) => format!(
                    "{}{}",
                    match r.limit_uncertainty_m {
                        Some(_) => crate::study::limit::with_uncertainty(v, r.limit_uncertainty_m),
                        None => format!("{v:.3}"),
                    },
                    if unres { " unres" } else { "" }
                ),
            },
            r.wave_slope_deg.map_or("-".to_string(), |v| format!(
                "{v:.1}{}",
                if ws::in_linear_range(v) { "" } else { "*" }
            )),
            method,
            if flags.is_empty() {
                String::new()
            } else if s.outside_model() {
                format!("{} (outside the 1-DOF model)", flags.join(", "))
            } else {
                flags.join(", ")
            }
        );
    }
    t
}

/// The screens as `summary.json` states them, with their paragraphs of MSC.1/Circ.1228.
fn thresholds(
    tolerance: f64,
    source: &str,
    lpp: f64,
    irregular: bool,
) -> BTreeMap<&'static str, String> {
    use polar::circ1228::*;
    let pct = 100.0 * tolerance;
    BTreeMap::from([
        (
            "synchronous_roll",
            format!(
                "MSC.1/Circ.1228 4.2.3: T_E close to T_R, at every heading; close = within {pct} % of T_R ({source}; the circular gives no number)"
            ),
        ),
        (
            "parametric_roll",
            format!(
                "MSC.1/Circ.1228 4.2.3: T_E close to T_R/2, at every heading; close = within {pct} % of T_R/2 ({source}; the circular gives no number)"
            ),
        ),
        (
            "surf_riding",
            format!(
                "MSC.1/Circ.1228 4.2.1: {} < alpha < {} deg (strict; alpha = 180 - mu, 0 head seas) and V > {} sqrt(L) / cos(180 - alpha) kn, L = L_pp = {lpp} m",
                SURF_ALPHA_DEG[0], SURF_ALPHA_DEG[1], SURF_KNOTS_PER_SQRT_M
            ),
        ),
        (
            "high_wave_attack",
            format!(
                "MSC.1/Circ.1228 4.2.2: average wave length > {} L, {} > {} L = {} m and T_E within {}-{} T_W; {}; screened at the row's limiting height, or the largest height studied where none",
                HIGH_WAVE_LENGTH_OVER_L,
                if irregular { "Hs" } else { "H" },
                HIGH_WAVE_HEIGHT_OVER_L,
                crate::numbers::csv(HIGH_WAVE_HEIGHT_OVER_L * lpp),
                HIGH_WAVE_PERIOD_RATIO[0],
                HIGH_WAVE_PERIOD_RATIO[1],
                if irregular {
                    "T_W = T_z of the spectrum, average wave length g T_z^2/(2 pi)"
                } else {
                    "T_W and the wave length of the regular wave itself"
                }
            ),
        ),
    ])
}
