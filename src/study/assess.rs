//! The whole method for one ship (docs/method.md sections 4 and 5): every basin the survivability
//! curves need, computed once each through a cache keyed by the exact equation, grid and
//! integration settings, then the survivability rows and limiting heights.
//! Used by `assess`, `sweep` (where the cache reuses basins across cases) and `check`.

use std::cell::RefCell;
use std::sync::Arc;

use crate::Result;
use crate::basin::{self, Basin, BasinCache, Grid, Integration};
use crate::monitor::Monitor;
use crate::roll::equation::Equation;
use crate::roll::wave_slope;
use crate::roll::{RollModel, Which};
use crate::ship::{Reference, Ship};
use crate::study::limit;
use crate::study::spectral;
use crate::study::survival::{self, Survivability, SurvivabilityRow};

pub use crate::study::assessment::{
    AUTO_WINDOW, Assessment, BasinRecord, DEFAULT_HEIGHT_TOLERANCE, LimitSearch, SeaStudy,
    SearchSettings, grid_of, integration_of,
};

/// Number of basin requests an assessment of `ship` makes at its configured heights (for
/// progress; the limit search adds its own as it goes).
pub fn basin_requests(ship: &Ship) -> usize {
    let n = ship.waves.heights.len();
    if ship.waves.spectrum.is_irregular() {
        let positive = ship.waves.heights.iter().filter(|&&h| h > 0.0).count();
        let per = match ship.imo.reference {
            Reference::Calm => 1,
            Reference::SameWaves => 2,
        };
        // The calm pair, the realisations, then the regular-wave comparison (calm basins reused).
        return 2 + positive * ship.waves.realisations * per + positive * per;
    }
    let calm_in = ship.waves.heights.first().is_some_and(|&h| h == 0.0);
    let imo = match ship.imo.reference {
        Reference::Calm => 1,
        Reference::SameWaves => n + usize::from(!calm_in),
    };
    n + usize::from(!calm_in) + imo
}

/// Basin requests an assessment with the limit search is expected to make: the configured ones
/// ([`basin_requests`]) and, in regular waves, an estimate of the search's
/// ([`limit::expected_search_requests`]); for progress bars only.
pub fn expected_requests(ship: &Ship, model: &RollModel, tolerance: f64) -> u64 {
    let configured = basin_requests(ship) as u64;
    if ship.waves.spectrum.is_irregular() {
        return configured;
    }
    let breaking = limit::breaking_height(model.excitation.wave_frequency);
    let heights = &ship.waves.heights;
    let per_height = match ship.imo.reference {
        Reference::Calm => 1,
        Reference::SameWaves => 2,
    };
    let from = heights.last().copied().unwrap_or(0.0);
    let step = limit::scan_step(heights, breaking);
    configured + limit::expected_search_requests(from, step, breaking, tolerance, per_height)
}

/// Compute every basin of the method for `ship` and the survivability curves; with `search`,
/// continue past the configured heights to the limiting and zero-survivability heights.
pub fn assess(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    search: Option<SearchSettings>,
) -> Result<Assessment> {
    assess_with(ship, model, cache, monitor, search, &[])
}

/// [`assess`] without a search, with survivability rows also at `extra` heights (regular waves
/// only): the heights a limit search of an earlier run added, computed exactly as that search
/// computed them (`check` recomputes a baseline this way). An irregular sea has no search
/// heights; `extra` must then be empty.
pub fn assess_at(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    extra: &[f64],
) -> Result<Assessment> {
    if !extra.is_empty() && ship.waves.spectrum.is_irregular() {
        return Err(crate::input_err!(
            "an irregular sea has no limit-search heights to recompute ({} given)",
            extra.len()
        ));
    }
    assess_with(ship, model, cache, monitor, None, extra)
}

fn assess_with(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    search: Option<SearchSettings>,
    extra: &[f64],
) -> Result<Assessment> {
    let mut a = assess_heights(ship, model, cache, monitor, search, extra)?;
    if let Some(w) = slope_warning(&a, model) {
        a.warnings.push(w);
    }
    Ok(a)
}

/// The wave number the wave slopes of an assessment are measured with, rad/m: k of the regular
/// wave, or k_p of the spectral peak (docs/method.md 3.3).
pub fn slope_wave_number(a: &Assessment, model: &RollModel) -> f64 {
    wave_slope::study_wave_number(
        model.excitation.wave_number,
        a.sea.as_ref().map(|s| s.sea.peak_period),
    )
}

/// The wave slope at the limit, or where there is none at the largest height computed, when it
/// leaves the range the linear wave excitation is meant for.
fn slope_warning(a: &Assessment, model: &RollModel) -> Option<String> {
    let k = slope_wave_number(a, model);
    let irregular = a.sea.is_some();
    let (what, basis) = if irregular {
        ("Hs", "k_p Hs/2")
    } else {
        ("H", "k H/2")
    };
    let limit = wave_slope::LINEAR_SLOPE_LIMIT_DEG;
    match a.survivability.limiting_height {
        Some(h) => {
            let slope = wave_slope::slope_deg(k, h);
            (!wave_slope::in_linear_range(slope)).then(|| {
                format!(
                    "the limiting height {what} = {h:.2} m has a wave slope {basis} = {slope:.1} deg, above the {limit} deg the linear wave excitation is meant for (docs/method.md 3.3): the limit describes the model there, not the ship"
                )
            })
        }
        None => {
            let top = a
                .survivability
                .rows
                .iter()
                .map(|r| r.wave_height_m)
                .fold(0.0, f64::max);
            let slope = wave_slope::slope_deg(k, top);
            (!wave_slope::in_linear_range(slope)).then(|| {
                format!(
                    "no limit found, but above {what} = {:.2} m the wave slope {basis} exceeds the {limit} deg the linear wave excitation is meant for ({slope:.1} deg at {top:.2} m; docs/method.md 3.3): survival there describes the model, not the ship",
                    wave_slope::linear_limit_height(k)
                )
            })
        }
    }
}

fn assess_heights(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    search: Option<SearchSettings>,
    extra: &[f64],
) -> Result<Assessment> {
    let grid = grid_of(ship, model);
    let integ = integration_of(ship);
    let heights = &ship.waves.heights;
    let breaking = limit::breaking_height(model.excitation.wave_frequency);
    let h_max = heights
        .last()
        .copied()
        .unwrap_or(0.0)
        .max(if search.is_some() { breaking } else { 0.0 })
        .max(extra.iter().copied().fold(0.0, f64::max));

    if ship.waves.spectrum.is_irregular() {
        return spectral::assess(ship, model, cache, monitor, search.is_some());
    }
    let mut warnings = Vec::new();
    for which in [Which::Real, Which::Imo] {
        for w in basin::check_time_step_on(
            &model.equation(which, h_max)?,
            &integ,
            &grid_of(ship, model),
        )? {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
    }

    // Linear regular-wave excitation stops meaning anything where such waves cannot exist:
    // deep-water waves break at a steepness H/lambda of about 1/7 (Michell 1893).
    let lambda = model.excitation.wave_length;
    if let Some(&h) = heights.iter().find(|&&h| h > breaking) {
        warnings.push(format!(
            "wave steepness H/lambda exceeds the breaking limit 1/7 from H = {h:.2} m (breaking height lambda/7 = {breaking:.2} m, lambda = {lambda:.1} m at T = {:.2} s): such regular waves do not exist, results there are outside the model's range and never bracket a limit",
            model.excitation.wave_period.value
        ));
    }

    let records = RefCell::new(Vec::new());
    let request = |which: Which, h: f64, cache: &mut BasinCache| -> Result<Arc<Basin>> {
        monitor.message(&format!("{} ship, H = {h:.3} m", which.id()));
        let eq = model.equation(which, h)?;
        let (b, seconds, reused) = cache.get(&eq, &grid, &integ, monitor)?;
        records.borrow_mut().push(BasinRecord::of(
            h,
            which.id(),
            &b,
            (seconds, reused),
            &eq,
            &grid,
            &integ,
        ));
        monitor.unit_done();
        Ok(b)
    };

    let imo_calm = request(Which::Imo, 0.0, cache)?;
    if let Some(why) = survival::undefined_reference(&imo_calm, &grid, model) {
        return Err(crate::input_err!("{why}"));
    }
    // The other basins of the configured heights side by side, requested below in the serial
    // order (so are the records and counts).
    let mut ahead = vec![model.equation(Which::Real, 0.0)?];
    for &h in heights {
        ahead.push(model.equation(Which::Real, h)?);
        if ship.imo.reference == Reference::SameWaves {
            ahead.push(model.equation(Which::Imo, h)?);
        }
    }
    cache.prefetch(&ahead, &grid, &integ, monitor)?;
    let real_calm = request(Which::Real, 0.0, cache)?;
    let mut real = Vec::with_capacity(heights.len());
    let mut imo = Vec::with_capacity(heights.len());
    for &h in heights {
        real.push(if h == 0.0 {
            Arc::clone(&real_calm)
        } else {
            request(Which::Real, h, cache)?
        });
        imo.push(match ship.imo.reference {
            Reference::Calm => Arc::clone(&imo_calm),
            Reference::SameWaves if h == 0.0 => Arc::clone(&imo_calm),
            Reference::SameWaves => request(Which::Imo, h, cache)?,
        });
    }

    // LIM: the largest safe disc around the upright state, normalised by the real ship's
    // separatrix scales (phi_v, omega_n phi_v) and by its calm value.
    let phi_scale = model.real.gz.phi_v;
    let rate_scale = model.real.omega_n * model.real.gz.phi_v;
    let calm_disc = survival::safe_disc_radius(&real_calm, phi_scale, rate_scale);
    let row_of = |h: f64, r: &Basin, i: &Basin| {
        let disc = survival::safe_disc_radius(r, phi_scale, rate_scale);
        let lim = if calm_disc > 0.0 {
            disc / calm_disc
        } else {
            0.0
        };
        survival::row(h, r, i, &real_calm, lim)
    };
    let mut rows: Vec<SurvivabilityRow> = heights
        .iter()
        .zip(real.iter().zip(&imo))
        .map(|(&h, (r, i))| row_of(h, r, i))
        .collect();
    for &h in extra.iter().filter(|h| !heights.contains(h)) {
        monitor.more_units(match ship.imo.reference {
            Reference::Calm => 1,
            Reference::SameWaves => 2,
        });
        let r = request(Which::Real, h, cache)?;
        let i = match ship.imo.reference {
            Reference::Calm => Arc::clone(&imo_calm),
            Reference::SameWaves => request(Which::Imo, h, cache)?,
        };
        rows.push(row_of(h, &r, &i));
    }
    rows.sort_by(|a, b| a.wave_height_m.total_cmp(&b.wave_height_m));

    let mut found = match search {
        None => None,
        Some(settings) => {
            let before = records.borrow().len();
            let per_height = match ship.imo.reference {
                Reference::Calm => 1,
                Reference::SameWaves => 2,
            };
            let mut extra: Vec<SurvivabilityRow> = Vec::new();
            // The search's requests and its basins computed ahead share the cache.
            let shared = RefCell::new(&mut *cache);
            let mut eval = |h: f64| -> Result<f64> {
                monitor.more_units(per_height);
                let r = request(Which::Real, h, &mut shared.borrow_mut())?;
                let i = match ship.imo.reference {
                    Reference::Calm => Arc::clone(&imo_calm),
                    Reference::SameWaves => request(Which::Imo, h, &mut shared.borrow_mut())?,
                };
                let row = row_of(h, &r, &i);
                let mean = row.mean_pct;
                extra.push(row);
                Ok(mean)
            };
            let mut points: Vec<(f64, f64)> =
                rows.iter().map(|r| (r.wave_height_m, r.mean_pct)).collect();
            let step = limit::scan_step(heights, breaking);
            let tol = settings.tolerance;
            let below = |v: f64| v < 100.0;
            // The scan's heights are computed two at a time (so one basin's serial part, its
            // trapping regions, overlaps the other's lanes): when the search announces a scan
            // height not computed yet and then the scan height after it, both are computed
            // ahead together. Anything else (the bisection's midpoints) is asked for one
            // height at a time, and so is every height on a fork of the cache (a search beside
            // others: `serial_scan`). Heights, results and counts are the serial search's: a
            // basin computed ahead is counted when asked for, and one never asked for (above
            // the crossing) only cost time.
            let mut ahead = |heights: &[f64]| {
                let [h, next, ..] = heights else { return };
                if *next != limit::next_scan_height(*h, step, breaking) {
                    return;
                }
                let eqs = |h: f64| -> Result<Vec<Equation>> {
                    let mut eqs = vec![model.equation(Which::Real, h)?];
                    if ship.imo.reference == Reference::SameWaves {
                        eqs.push(model.equation(Which::Imo, h)?);
                    }
                    Ok(eqs)
                };
                let mut cache = shared.borrow_mut();
                if cache.serial_scan {
                    return;
                }
                // An error here is met again, in order, when the search asks for the height.
                let (Ok(first), Ok(second)) = (eqs(*h), eqs(*next)) else {
                    return;
                };
                if first.iter().all(|eq| !cache.knows(eq, &grid, &integ)) {
                    let both: Vec<Equation> = first.into_iter().chain(second).collect();
                    let _ = cache.prefetch(&both, &grid, &integ, monitor);
                }
            };
            let limit = limit::first_crossing_ahead(
                &mut points,
                below,
                step,
                breaking,
                tol,
                2,
                &mut ahead,
                &mut eval,
            )?;
            let zero = if limit.upper.is_some() {
                limit::first_crossing_ahead(
                    &mut points,
                    |v| v <= 0.0,
                    step,
                    breaking,
                    tol,
                    2,
                    &mut ahead,
                    &mut eval,
                )?
            } else {
                limit::Bracket {
                    lower: limit.lower,
                    upper: None,
                    undefined: limit.undefined,
                }
            };
            // The limit's resolution: the mean at the limit on a grid twice as coarse; its
            // distance from 100 % is the grid error, carried to heights along the fine curve.
            let refined = limit.interpolated(&points, 100.0);
            // Only for a crossing between two computed heights: the fine mean is then 100 % at
            // the limit by construction (below 100 % already at the lowest height, it is not).
            let resolution = match refined.filter(|_| limit.lower.is_some()) {
                Some(l) => {
                    let coarse = limit::coarse_grid(&grid);
                    let get = |which: Which, h: f64, cache: &mut BasinCache| {
                        coarse_request(&records, model, which, h, &coarse, &integ, cache, monitor)
                    };
                    monitor.more_units(2);
                    let real_c = get(Which::Real, l, cache)?;
                    let imo_c = match ship.imo.reference {
                        Reference::Calm => get(Which::Imo, 0.0, cache)?,
                        Reference::SameWaves => get(Which::Imo, l, cache)?,
                    };
                    let (mean_c, delta) = limit::coarse_error(l, &real_c, &imo_c);
                    let half = 0.5 * (limit.upper.unwrap_or(l) - limit.lower.unwrap_or(l));
                    Some(Resolution {
                        coarse_mean_pct: mean_c,
                        delta_pct: delta,
                        uncertainty_m: delta
                            .is_finite()
                            .then(|| limit::uncertainty(&points, l, 100.0, delta, breaking, half)),
                        coarse_grid: [coarse.n_phi, coarse.n_rate],
                    })
                }
                None => None,
            };
            let mut added: Vec<f64> = extra.iter().map(|r| r.wave_height_m).collect();
            added.sort_by(f64::total_cmp);
            rows.extend(extra);
            rows.sort_by(|a, b| a.wave_height_m.total_cmp(&b.wave_height_m));
            Some(LimitSearch {
                limit_uncertainty_m: resolution.as_ref().and_then(|r| r.uncertainty_m),
                resolution_coarse_mean_pct: resolution.as_ref().map(|r| r.coarse_mean_pct),
                resolution_delta_pct: resolution.as_ref().map(|r| r.delta_pct),
                resolution_coarse_grid: resolution.as_ref().map(|r| r.coarse_grid),
                lower_m: limit.lower,
                upper_m: limit.upper,
                tolerance_m: tol,
                basins: new_basins(&records.borrow(), before),
                breaking_height_m: breaking,
                scan_step_m: step,
                zero_lower_m: zero.lower,
                zero_upper_m: zero.upper,
                undefined_from_m: limit.undefined,
                recoveries_m: refined
                    .map(|l| limit::recoveries(&points, l, below))
                    .unwrap_or_default(),
                added_heights_m: added,
                limiting_height: refined,
                zero_height: zero.interpolated(&points, 0.0),
                rule: format!(
                    "the limiting height is the first crossing of mean = 100 % found by scanning upward from the configured heights in steps of {step:.3} m to the breaking height lambda/7 = {breaking:.2} m, then bisecting that bracket to {tol} m and interpolating linearly inside it; survivability is not always monotone in H, so a higher crossing can exist"
                ),
            })
        }
    };

    if let Some(s) = &found
        && let (Some(u), Some(h)) = (s.limit_uncertainty_m, s.limiting_height)
        && limit::coarse(u, s.tolerance_m)
    {
        warnings.push(format!(
                    "the limiting height {} m is resolved only to +- {u:.2} m by the {}x{} grid (more than 10 times `--height-tolerance` {} m): on a grid of {}x{} cells the mean at the limit is {:.2} % instead of 100 % (with one coarse cell, an error of {:.2} percentage points), and the mean curve stays within that distance of 100 % over this range of heights; refine `basin.grid` before relying on the limit",
                    limit::with_uncertainty(h, Some(u)),
                    grid.n_phi,
                    grid.n_rate,
                    s.tolerance_m,
                    s.resolution_coarse_grid.map_or(0, |g| g[0]),
                    s.resolution_coarse_grid.map_or(0, |g| g[1]),
                    s.resolution_coarse_mean_pct.unwrap_or(f64::NAN),
                    s.resolution_delta_pct.unwrap_or(f64::NAN),
                ));
    }
    let mut survivability = Survivability::new(rows);
    match &found {
        Some(s) => {
            survivability.limiting_height = s.limiting_height;
            survivability.zero_height = s.zero_height;
            survivability.verdict = search_verdict(s, &survivability);
        }
        None => {
            // Without the search the crossings are interpolated between configured heights, and
            // only between heights at or below the breaking height: a height above it (such
            // regular waves do not exist) is computed and listed but never brackets a limit.
            let within: Vec<SurvivabilityRow> = survivability
                .rows
                .iter()
                .filter(|r| r.wave_height_m <= breaking)
                .cloned()
                .collect();
            let above = within.len() < survivability.rows.len();
            let capped = Survivability::new(within);
            survivability.limiting_height = capped.limiting_height;
            survivability.zero_height = capped.zero_height;
            survivability.verdict = capped.verdict;
            if above {
                survivability.verdict.push_str(&format!(
                    "; heights above the breaking height H = lambda/7 = {breaking:.2} m are listed but bracket no limit (such regular waves do not exist; run without `--no-search` to search up to the breaking height)"
                ));
            } else {
                survivability.verdict.push_str(&format!(
                    " (regular waves of this period break at H = lambda/7 = {breaking:.2} m)"
                ));
            }
        }
    }
    if model.roll_unexcited() {
        crate::study::assessment::withhold_unexcited(&mut survivability);
        // The search's record stays (its bracket is what the basins computed); the resolution
        // of a limit that is withheld is not a number to report.
        if let Some(s) = &mut found {
            s.limiting_height = None;
            s.zero_height = None;
            s.limit_uncertainty_m = None;
        }
    }
    if let Some(note) = model.capsize_note() {
        survivability.verdict.push_str(&format!("; {note}"));
    }
    Ok(Assessment {
        real,
        imo,
        survivability,
        search: found,
        records: records.into_inner(),
        warnings,
        sea: None,
    })
}

/// The resolution estimate of a limit.
struct Resolution {
    coarse_mean_pct: f64,
    delta_pct: f64,
    uncertainty_m: Option<f64>,
    coarse_grid: [usize; 2],
}

/// A basin of the resolution estimate, on the coarse grid, recorded like every other basin
/// (ship "real-coarse" or "imo-coarse").
#[allow(clippy::too_many_arguments)]
fn coarse_request(
    records: &RefCell<Vec<BasinRecord>>,
    model: &RollModel,
    which: Which,
    h: f64,
    grid: &Grid,
    integ: &Integration,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
) -> Result<Arc<Basin>> {
    monitor.message(&format!("{} ship, H = {h:.3} m, coarse grid", which.id()));
    let eq = model.equation(which, h)?;
    let (b, seconds, reused) = cache.get(&eq, grid, integ, monitor)?;
    let ship = match which {
        Which::Real => "real-coarse",
        Which::Imo => "imo-coarse",
    };
    records.borrow_mut().push(BasinRecord::of(
        h,
        ship,
        &b,
        (seconds, reused),
        &eq,
        grid,
        integ,
    ));
    monitor.unit_done();
    Ok(b)
}

/// The distinct basins requested from `records[before..]` that none of `records[..before]` is:
/// the basins a limit search added to an assessment. Counted from the requests themselves, not
/// from what a cache happened to hold, so a case of a sweep counts the same alone, after other
/// cases, in a shard or in parallel.
fn new_basins(records: &[BasinRecord], before: usize) -> usize {
    let (old, new) = records.split_at(before.min(records.len()));
    let old: std::collections::HashSet<&str> = old.iter().map(|r| r.key.as_str()).collect();
    let new: std::collections::HashSet<&str> = new
        .iter()
        .map(|r| r.key.as_str())
        .filter(|k| !old.contains(k))
        .collect();
    new.len()
}

/// Why a ship that passes IS Code 2.2 keeps less than 100 % in calm water (H = 0), or `None`
/// when it does not need explaining. Without waves the safe basin is bounded by the separatrix
/// through the vanishing angles, so its size follows phi_v and the energy barrier
/// W * (area under GZ from 0 to phi_v), not the areas to 30 and 40 deg that the criteria read.
pub fn calm_water_explanation(model: &RollModel, survivability: &Survivability) -> Option<String> {
    if !model.criteria.all_pass {
        return None;
    }
    let calm = survivability.rows.iter().find(|r| r.wave_height_m == 0.0)?;
    if calm.mean_pct >= 100.0 || calm.mean_pct.is_nan() {
        return None;
    }
    let (real, imo) = (&model.real.gz, &model.imo.gz);
    let barrier = |c: &crate::stability::gz::GzCurve| c.polynomial.area(0.0, c.phi_v);
    let (br, bi) = (barrier(real), barrier(imo));
    let mut why = Vec::new();
    if real.phi_v < imo.phi_v {
        why.push(format!(
            "its vanishing angle phi_v = {:.2} deg is below the IMO minimum ship's {:.2} deg",
            real.phi_v.to_degrees(),
            imo.phi_v.to_degrees()
        ));
    }
    if br < bi {
        why.push(format!(
            "its area under GZ from 0 to phi_v ({br:.4} m rad) is below the IMO minimum ship's ({bi:.4} m rad), so less energy keeps it from capsizing"
        ));
    }
    if why.is_empty() {
        why.push(format!(
            "phi_v {:.2} vs {:.2} deg and area to phi_v {br:.4} vs {bi:.4} m rad favour the ship, so the difference lies in the shape of the curve between (a steeper rise to an early peak); the damping is the same for both",
            real.phi_v.to_degrees(),
            imo.phi_v.to_degrees()
        ));
    }
    Some(format!(
        "the ship passes IS Code 2.2 but keeps {:.1} % of the IMO minimum ship's safe basin in calm water (H = 0): {}. The criteria read the curve only up to 40 deg; without waves the safe basin is bounded by the separatrix through +-phi_v",
        calm.mean_pct,
        why.join(", and ")
    ))
}

/// The verdict in words when the limit search ran.
fn search_verdict(s: &LimitSearch, surv: &Survivability) -> String {
    let b = s.breaking_height_m;
    // The wave of the breaking height b = lambda / 7: k = 2 pi / lambda = 2 pi / (7 b).
    let k = 2.0 * std::f64::consts::PI / (7.0 * b);
    let mut v = match (s.lower_m, s.upper_m, surv.limiting_height) {
        (lower, None, _) if s.undefined_from_m.is_some() => format!(
            "undefined: survivability cannot be computed from H = {:.3} m, where the IMO minimum ship (the reference) has no safe cell, so no verdict is given from there up{}; regular waves of this period break at H = lambda/7 = {b:.2} m",
            s.undefined_from_m.unwrap_or_default(),
            lower.map_or(String::new(), |l| format!(
                " (mean >= 100 % up to H = {l:.3} m)"
            ))
        ),
        (_, None, _) => format!(
            "survives every non-breaking regular wave of this period: mean >= 100 % up to the breaking height H = lambda/7 = {b:.2} m; this describes the model, not the ship: above H = {:.2} m the wave slope k H/2 exceeds {} deg (breaking: {:.1} deg), beyond the range the linear wave excitation is meant for",
            wave_slope::linear_limit_height(k),
            wave_slope::LINEAR_SLOPE_LIMIT_DEG,
            wave_slope::slope_deg(k, b)
        ),
        (None, Some(u), _) => format!(
            "mean survivability is below 100 % already at the lowest height computed (H = {u:.3} m)"
        ),
        (Some(lo), Some(up), Some(h)) => {
            format!(
                "survives (mean >= 100 %) up to H = {} m (first crossing of 100 % in an upward scan, bisected to {} m: >= 100 % at {lo:.3} m, < 100 % at {up:.3} m{}); regular waves of this period break at H = lambda/7 = {b:.2} m",
                limit::with_uncertainty(h, s.limit_uncertainty_m),
                s.tolerance_m,
                s.limit_uncertainty_m.map_or(String::new(), |u| format!(
                    "; +- {u:.*} m is how far the limit can move with the grid",
                    limit::decimals(Some(u))
                ))
            ) + &format!(
                "; at the limit {}",
                wave_slope::slope_note(wave_slope::slope_deg(k, h))
            )
        }
        (Some(_), Some(up), None) => format!("mean falls below 100 % at H = {up:.3} m"),
    };
    // As the capsize diagram calls such a period breaking-limited: the grid cannot tell the
    // limit from the breaking height.
    if let (Some(h), Some(u)) = (surv.limiting_height, s.limit_uncertainty_m)
        && s.upper_m.is_some()
        && h + u >= b
    {
        v.push_str(&format!(
            "; within its uncertainty the limit reaches the breaking height ({} + {} >= {b:.2} m): on this grid it cannot be told from \"survives every non-breaking wave\"; refine `basin.grid`",
            crate::numbers::short(h, 2),
            crate::numbers::short(u, 2)
        ));
    }
    if !s.recoveries_m.is_empty() {
        let list: Vec<String> = s.recoveries_m.iter().map(|h| format!("{h:.3}")).collect();
        v.push_str(&format!(
            "; not monotone: mean is back at >= 100 % at H = {} m above the limit",
            list.join(", ")
        ));
    }
    if s.upper_m.is_some() {
        match (s.zero_upper_m, surv.zero_height) {
            (Some(_), Some(z)) => v.push_str(&format!("; mean reaches 0 % at H = {z:.2} m")),
            _ => v.push_str(&format!(
                "; mean stays above 0 % up to the breaking height H = {b:.2} m"
            )),
        }
    }
    let empty: Vec<String> = surv
        .rows
        .iter()
        .filter(|r| !r.mean_pct.is_finite())
        .map(|r| format!("{:.3}", r.wave_height_m))
        .collect();
    if !empty.is_empty() {
        v.push_str(&format!(
            "; the IMO minimum ship has no safe cell at H = {} m, so the percentages there are undefined (NaN) and left out",
            empty.join(", ")
        ));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monitor::Silent;

    /// The 45 m coaster at T = 10.3 s (about 0.8 omega_n, where its limit lies below the
    /// breaking height) on a small grid, with the IMO reference `reference`.
    fn coaster(reference: &str) -> (Ship, RollModel) {
        let text = include_str!("../../ships/coaster45.toml")
            .replace("heading_deg = 90.0", "heading_deg = 90.0\nperiod_s = 10.3")
            .replace(
                "reference = \"calm\"",
                &format!("reference = \"{reference}\""),
            )
            .replace("grid = [200, 200]", "grid = [30, 30]")
            .replace("duration_s = 2000.0", "duration_s = 200.0");
        assert!(text.contains("period_s = 10.3") && text.contains("grid = [30, 30]"));
        let ship = crate::ship::parse_str(&text, "coaster45.toml").expect("valid ship");
        let model = RollModel::build(&ship).expect("valid model");
        (ship, model)
    }

    #[test]
    fn the_scan_computed_two_heights_at_a_time_is_the_serial_search() {
        // The scans compute two heights ahead at a time; the assessment must be the one a
        // cache asking for one height at a time gives (`serial_scan`), bit for bit: every
        // survivability row, every basin record in order (key, reused, safe cells, work) and
        // the counts (that a basin computed ahead and never asked for is not counted is
        // `basin::cache`'s test). The scans did compute basins ahead. And the serial search
        // itself, `limit::first_crossing` on the assessment's means from its configured rows,
        // evaluates the heights the assessment added.
        for reference in ["calm", "same-waves"] {
            let (ship, model) = coaster(reference);
            assert_eq!(
                ship.imo.reference == Reference::SameWaves,
                reference == "same-waves"
            );
            let tol = 0.01;
            let search = Some(SearchSettings { tolerance: tol });
            let mut ahead = BasinCache::new();
            let a = assess(&ship, &model, &mut ahead, &Silent, search).unwrap();
            let mut serial = BasinCache::new();
            serial.serial_scan = true;
            let b = assess(&ship, &model, &mut serial, &Silent, search).unwrap();
            let json = |a: &Assessment| serde_json::to_string(&a.survivability.rows).unwrap();
            assert_eq!(json(&a), json(&b), "{reference}");
            let records = |a: &Assessment| -> Vec<(String, bool, usize, u64, u64)> {
                a.records
                    .iter()
                    .map(|r| {
                        (
                            r.key.clone(),
                            r.reused,
                            r.safe_cells,
                            r.point_steps,
                            r.wave_height_m.to_bits(),
                        )
                    })
                    .collect()
            };
            assert_eq!(records(&a), records(&b), "{reference}");
            assert_eq!(
                (ahead.computed(), ahead.reused),
                (serial.computed(), serial.reused)
            );
            // (Both compute the configured heights side by side; only one the scans.)
            let scanned_ahead = ahead.computed_ahead - serial.computed_ahead;
            assert!(scanned_ahead >= 10, "{reference}: {scanned_ahead}");

            let s = a.search.as_ref().unwrap();
            assert!(
                s.upper_m.is_some(),
                "the limit lies below breaking at T = 10.3 s"
            );
            let mean = |h: f64| {
                a.survivability
                    .rows
                    .iter()
                    .find(|r| r.wave_height_m == h)
                    .map(|r| r.mean_pct)
                    .unwrap()
            };
            let mut points: Vec<(f64, f64)> =
                ship.waves.heights.iter().map(|&h| (h, mean(h))).collect();
            let breaking = limit::breaking_height(model.excitation.wave_frequency);
            let step = limit::scan_step(&ship.waves.heights, breaking);
            let mut asked = Vec::new();
            let mut eval = |h: f64| {
                asked.push(h);
                Ok(mean(h))
            };
            let lim =
                limit::first_crossing(&mut points, |v| v < 100.0, step, breaking, tol, &mut eval)
                    .unwrap();
            let zero =
                limit::first_crossing(&mut points, |v| v <= 0.0, step, breaking, tol, &mut eval)
                    .unwrap();
            assert_eq!(
                (lim.lower, lim.upper),
                (s.lower_m, s.upper_m),
                "{reference}"
            );
            assert_eq!((zero.lower, zero.upper), (s.zero_lower_m, s.zero_upper_m));
            // (`added_heights_m` lists them by height.)
            asked.sort_by(f64::total_cmp);
            assert_eq!(asked, s.added_heights_m, "{reference}");
        }
    }
}
