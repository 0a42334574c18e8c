//! An assessment in an irregular sea (docs/method.md, "Irregular seas and heading") as a list of
//! independent cases, so that `assess --shard I/N` can split it over processes:
//!
//! - the (Hs, realisation) pairs, heights outer, realisations inner: one basin of the real ship
//!   (and one of the IMO minimum ship with the `same-waves` reference) in that realisation of
//!   the sea, and the capsize time of the upright start;
//! - then one case per height for the comparison in regular waves, H = Hs at T = T_p.
//!
//! Every case starts from the two calm basins (the reference and the GIM denominator), which
//! each process computes for itself; the first case also records them for the outputs. A case's
//! result ([`CaseResult`]) holds exactly what the outputs read: its survivability row, the real
//! ship's safe cells, the upright capsize time and the cache keys of its basins. [`assemble`]
//! turns the results of every case, in case order, into the [`Assessment`] the writers consume.
//! A realisation is reproducible from the seed, so a case computed in any shard gives the same
//! bits as in one process, and [`assess`] (the whole list in one process) is what every library
//! caller gets.

use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::shard::{self, Exact};
use crate::basin::{self, Basin, BasinCache, Grid, Integration, Options};
use crate::monitor::{self, Monitor};
use crate::roll::equation::{Equation, MomentComponent};
use crate::roll::seaway::Sea;
use crate::roll::{RollModel, Which};
use crate::ship::{Reference, SeaSpectrum, Ship};
use crate::study::assessment::{Assessment, BasinRecord, SeaStudy, grid_of, integration_of};
use crate::study::limit;
use crate::study::stochastic::{self, SeaHeight};
use crate::study::survival::{self, Survivability, SurvivabilityRow};
use crate::{Result, input_err};

/// One case of a spectral assessment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Case {
    /// Realisation `realisation` (0-based) of the sea at the `height`-th significant height of
    /// `waves.heights_m`.
    Realisation {
        /// Index into the heights.
        height: usize,
        /// Realisation, 0-based.
        realisation: usize,
    },
    /// The regular wave H = Hs of the `height`-th height at T = T_p, for comparison.
    Regular {
        /// Index into the heights.
        height: usize,
    },
}

/// The cases of `ship`'s spectral assessment, in order.
pub fn cases(ship: &Ship) -> Vec<Case> {
    let n = ship.waves.heights.len();
    let mut cases = Vec::with_capacity(n * (ship.waves.realisations + 1));
    for height in 0..n {
        for realisation in 0..ship.waves.realisations {
            cases.push(Case::Realisation {
                height,
                realisation,
            });
        }
    }
    cases.extend((0..n).map(|height| Case::Regular { height }));
    cases
}

/// Basins per ship and case: the real ship, and the IMO minimum ship with `same-waves`.
fn per_case(reference: Reference) -> u128 {
    match reference {
        Reference::Calm => 1,
        Reference::SameWaves => 2,
    }
}

/// Estimated cost of a case, to balance shards: basins times grid cells times RK4 steps, plus
/// the upright trajectory of a realisation. At H = 0 the basins are the calm ones every shard
/// computes anyway, so the case costs nothing (counted as 1). A regular wave is counted in full
/// although its periodic early exit usually makes it cheaper.
pub fn cost(ship: &Ship, case: Case) -> u128 {
    let (Case::Realisation { height, .. } | Case::Regular { height }) = case;
    if ship.waves.heights[height] == 0.0 {
        return 1;
    }
    let steps = (ship.basin.duration / ship.basin.time_step).ceil().max(1.0) as u128;
    let cells = ship.basin.grid[0] as u128 * ship.basin.grid[1] as u128;
    let basins = per_case(ship.imo.reference) * cells * steps;
    match case {
        Case::Realisation { .. } => basins + steps,
        Case::Regular { .. } => basins,
    }
}

/// Basin requests of `case` (for progress).
pub fn requests(ship: &Ship, case: Case) -> usize {
    let (Case::Realisation { height, .. } | Case::Regular { height }) = case;
    if ship.waves.heights[height] == 0.0 {
        0
    } else {
        per_case(ship.imo.reference) as usize
    }
}

/// What every case of one ship's spectral assessment shares, found without computing a basin.
pub struct Setup {
    /// The sea.
    pub sea: Sea,
    /// The basin grid.
    pub grid: Grid,
    /// The integration settings.
    pub integ: Integration,
    /// Time-step and steepness warnings.
    pub warnings: Vec<String>,
    /// The same ship in regular waves of period T_p (the comparison).
    pub regular_ship: Ship,
    /// Its roll model.
    pub regular_model: RollModel,
}

/// The sea, grid, warnings and regular-wave comparison model of `ship`.
pub fn setup(ship: &Ship, model: &RollModel) -> Result<Setup> {
    let grid = grid_of(ship, model);
    let integ = integration_of(ship);
    let heights = &ship.waves.heights;
    let h_max = heights.last().copied().unwrap_or(0.0);
    let sea = Sea::new(ship, model, h_max)?;
    let mut warnings = Vec::new();
    for which in [Which::Real, Which::Imo] {
        for w in basin::check_time_step_on(&sea.equation(model, which, h_max), &integ, &grid)? {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
    }
    // The limiting average steepness of a sea state (DNV-RP-C205, docs/method.md 11): one
    // warning per significant height above it.
    let tp = sea.peak_period;
    let limit = crate::roll::seaway::limiting_steepness(tp);
    let lambda_p = 2.0 * std::f64::consts::PI * crate::G / sea.unit.omega_p.powi(2);
    for &h in heights.iter().filter(|&&h| h / lambda_p > limit) {
        warnings.push(format!(
            "sea state Hs = {h:.2} m at T_p = {tp:.2} s has an average steepness S_p = 2 pi Hs/(g T_p^2) = 1/{:.1}, steeper than the limit 1/{:.1} of DNV-RP-C205 (1/15 for T_p <= 8 s, 1/25 for T_p >= 15 s, linear between): such a sea does not develop (it breaks first); its result describes the model, not a sea the ship can meet",
            lambda_p / h,
            1.0 / limit
        ));
    }
    let mut regular_ship = ship.clone();
    regular_ship.waves.spectrum = SeaSpectrum::Regular;
    regular_ship.waves.period = Some(sea.peak_period);
    let regular_model = RollModel::build(&regular_ship)?;
    Ok(Setup {
        sea,
        grid,
        integ,
        warnings,
        regular_ship,
        regular_model,
    })
}

/// The calm basins every case starts from, with their records.
pub struct Calm {
    /// The IMO minimum ship's.
    pub imo: Arc<Basin>,
    /// The real ship's.
    pub real: Arc<Basin>,
    /// One record each (IMO first).
    pub records: Vec<BasinRecord>,
}

/// Compute (or take from `cache`) the calm basins of both ships.
pub fn calm(
    model: &RollModel,
    setup: &Setup,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
) -> Result<Calm> {
    let mut records = Vec::with_capacity(2);
    let mut get = |which: Which| -> Result<Arc<Basin>> {
        monitor.message(&format!("{} ship, calm water", which.id()));
        let eq = model.equation(which, 0.0)?;
        let (b, seconds, reused) = cache.get(&eq, &setup.grid, &setup.integ, monitor)?;
        records.push(BasinRecord::of(
            0.0,
            which.id(),
            &b,
            (seconds, reused),
            &eq,
            &setup.grid,
            &setup.integ,
        ));
        monitor.unit_done();
        Ok(b)
    };
    let imo = get(Which::Imo)?;
    if let Some(why) = survival::undefined_reference(&imo, &setup.grid, model) {
        return Err(crate::input_err!("{why}"));
    }
    let real = get(Which::Real)?;
    Ok(Calm { imo, real, records })
}

/// A calm basin's record as a partial result stores it.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalmRecord {
    /// "real" or "imo".
    pub ship: String,
    /// Safe cells.
    pub safe_cells: usize,
    /// All cells.
    pub cells: usize,
    /// Safe area, rad^2/s.
    pub safe_area_rad2_s: Exact,
    /// RK4 point-steps integrated.
    pub point_steps: u64,
    /// RK4 step, s.
    pub dt_s: Exact,
    /// Wall time of this shard's computation, s (not written to the merged files).
    pub seconds: Exact,
    /// Whether this shard's cache already held it.
    pub reused: bool,
    /// Its cache key.
    pub key: String,
}

/// The calm basins as the first case's result records them.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalmResult {
    /// The records, IMO first.
    pub records: Vec<CalmRecord>,
    /// The IMO minimum ship's safe cells ([`mask_hex`]), the reference of the basin pictures.
    pub imo_safe: String,
}

/// One case's result: everything the outputs read, every number exactly.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseResult {
    /// Its survivability row, in the order of [`survival::COLUMNS`].
    pub row: Vec<Exact>,
    /// A realisation's real-ship safe cells ([`mask_hex`]); `None` for a regular wave.
    pub safe: Option<String>,
    /// The RK4 step of that basin, s.
    pub dt_s: Option<Exact>,
    /// With the `same-waves` reference at Hs > 0: the IMO minimum ship's safe cells in this
    /// realisation and the RK4 step of its basin, s.
    pub imo: Option<(String, Exact)>,
    /// A realisation's capsize time of the upright start at rest, s ("inf": survived).
    pub upright_capsize_s: Option<Exact>,
    /// SHA-256 of the cache key of each basin the case computed (none at H = 0, where the
    /// calm basins serve), so that the distinct basins are counted alike however the study
    /// was split.
    pub basin_keys: Vec<String>,
    /// The calm basins (the first case of the study only).
    pub calm: Option<CalmResult>,
}

/// Safe cells as hexadecimal text, four cells per digit, the first cell in the highest bit.
pub fn mask_hex(safe: &[bool]) -> String {
    safe.chunks(4)
        .map(|c| {
            let v = c
                .iter()
                .enumerate()
                .fold(0u32, |v, (i, &s)| v | (u32::from(s) << (3 - i)));
            char::from_digit(v, 16).expect("four bits are one hex digit")
        })
        .collect()
}

/// The `cells` safe flags of [`mask_hex`] text.
pub fn mask_from_hex(text: &str, cells: usize) -> Result<Vec<bool>> {
    if text.len() != cells.div_ceil(4) {
        return Err(input_err!(
            "a safe-cell mask has {} digits for {cells} cells: the partial result is damaged",
            text.len()
        ));
    }
    let mut out = Vec::with_capacity(cells);
    for c in text.chars() {
        let v = c.to_digit(16).ok_or_else(|| {
            input_err!("a safe-cell mask holds `{c}`: the partial result is damaged")
        })?;
        for i in 0..4 {
            if out.len() < cells {
                out.push(v >> (3 - i) & 1 == 1);
            }
        }
    }
    Ok(out)
}

/// The cache key of a basin driven by the moment `m` of a realisation: the equation, grid and
/// integration as the cache keys them, and every component.
fn driven_key(eq: &Equation, m: &[MomentComponent], grid: &Grid, integ: &Integration) -> String {
    let key = format!(
        "{}|{}",
        basin::cache::cache_key(eq, grid, integ),
        serde_json::to_string(m).expect("plain numbers serialise")
    );
    shard::sha256_hex(key.as_bytes())
}

/// LIM of a basin: its largest safe disc around upright over the real ship's calm one.
fn lim(model: &RollModel, b: &Basin, real_calm: &Basin) -> f64 {
    let phi_scale = model.real.gz.phi_v;
    let rate_scale = model.real.omega_n * model.real.gz.phi_v;
    let calm_disc = survival::safe_disc_radius(real_calm, phi_scale, rate_scale);
    let disc = survival::safe_disc_radius(b, phi_scale, rate_scale);
    if calm_disc > 0.0 {
        disc / calm_disc
    } else {
        0.0
    }
}

/// Compute the cases `range` of [`cases`] (the calm basins first). Also returns the basins
/// computed outside `cache` (the realisations').
pub fn compute(
    ship: &Ship,
    model: &RollModel,
    setup: &Setup,
    range: std::ops::Range<usize>,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
) -> Result<(Vec<CaseResult>, usize)> {
    let calm = calm(model, setup, cache, monitor)?;
    let all = cases(ship);
    let mut out = Vec::with_capacity(range.len());
    let mut driven = 0;
    // The realisations are independent basins outside the cache: computed side by side, so the
    // serial parts of each (its forcing table's share, its upright start) overlap with the
    // lanes of another; collected in case order, so every result is the serial run's.
    let realisations: Vec<Option<Result<CaseResult>>> = range
        .clone()
        .into_par_iter()
        .map(|i| match all[i] {
            Case::Realisation {
                height,
                realisation,
            } => Some(realisation_case(
                ship,
                model,
                setup,
                &calm,
                height,
                realisation,
                monitor,
            )),
            Case::Regular { .. } => None,
        })
        .collect();
    for (i, done) in range.zip(realisations) {
        let mut r = match (done, &all[i]) {
            (Some(r), _) => r?,
            (None, Case::Regular { height }) => regular_case(ship, setup, cache, *height, monitor)?,
            (None, Case::Realisation { .. }) => unreachable!("realisations are computed above"),
        };
        if matches!(all[i], Case::Realisation { .. }) {
            driven += r.basin_keys.len();
        }
        if i == 0 {
            r.calm = Some(CalmResult {
                records: calm
                    .records
                    .iter()
                    .map(|b| CalmRecord {
                        ship: b.ship.to_string(),
                        safe_cells: b.safe_cells,
                        cells: b.cells,
                        safe_area_rad2_s: Exact(b.safe_area),
                        point_steps: b.point_steps,
                        dt_s: Exact(b.dt_s),
                        seconds: Exact(b.seconds),
                        reused: b.reused,
                        key: b.key.clone(),
                    })
                    .collect(),
                imo_safe: mask_hex(&calm.imo.safe),
            });
        }
        out.push(r);
    }
    Ok((out, driven))
}

/// One realisation at one significant height.
fn realisation_case(
    ship: &Ship,
    model: &RollModel,
    setup: &Setup,
    calm: &Calm,
    height: usize,
    j: usize,
    monitor: &dyn Monitor,
) -> Result<CaseResult> {
    let hs = ship.waves.heights[height];
    let (grid, integ, sea) = (&setup.grid, &setup.integ, &setup.sea);
    let mut keys = Vec::new();
    let mut imo_waves = None;
    let (b, imo, upright) = if hs == 0.0 {
        (Arc::clone(&calm.real), Arc::clone(&calm.imo), f64::INFINITY)
    } else {
        monitor::check(monitor)?;
        monitor.message(&format!(
            "real ship, Hs = {hs:.3} m, realisation {} of {}",
            j + 1,
            ship.waves.realisations
        ));
        let opts = Options::default();
        let eq = sea.equation(model, Which::Real, hs);
        let m = sea.moment(model, hs, j);
        // The upright start at rest on the basin's own forcing table.
        let (b, upright) = basin::compute_driven_with_start(
            &eq,
            &m,
            grid,
            integ,
            &opts,
            monitor,
            Some((0.0, 0.0)),
        )?;
        keys.push(driven_key(&eq, &m, grid, integ));
        monitor.unit_done();
        let imo = match ship.imo.reference {
            Reference::Calm => Arc::clone(&calm.imo),
            Reference::SameWaves => {
                let eq_imo = sea.equation(model, Which::Imo, hs);
                let i = basin::compute_driven(&eq_imo, &m, grid, integ, &opts, monitor)?;
                keys.push(driven_key(&eq_imo, &m, grid, integ));
                monitor.unit_done();
                imo_waves = Some((mask_hex(&i.safe), Exact(i.integration.dt)));
                Arc::new(i)
            }
        };
        (Arc::new(b), imo, upright)
    };
    let row = survival::row(hs, &b, &imo, &calm.real, lim(model, &b, &calm.real));
    Ok(CaseResult {
        row: row.values().into_iter().map(Exact).collect(),
        safe: Some(mask_hex(&b.safe)),
        dt_s: Some(Exact(b.integration.dt)),
        imo: imo_waves,
        upright_capsize_s: Some(Exact(upright)),
        basin_keys: keys,
        calm: None,
    })
}

/// The regular wave H = Hs at T = T_p: the row [`crate::study::assess::assess`] computes there.
fn regular_case(
    ship: &Ship,
    setup: &Setup,
    cache: &mut BasinCache,
    height: usize,
    monitor: &dyn Monitor,
) -> Result<CaseResult> {
    let h = ship.waves.heights[height];
    let (rship, rmodel) = (&setup.regular_ship, &setup.regular_model);
    let grid = grid_of(rship, rmodel);
    let integ = integration_of(rship);
    let mut keys = Vec::new();
    let mut get = |which: Which, h: f64, cache: &mut BasinCache| -> Result<Arc<Basin>> {
        let eq = rmodel.equation(which, h)?;
        if h > 0.0 {
            monitor.message(&format!(
                "{} ship, regular wave H = {h:.3} m at T_p",
                which.id()
            ));
        }
        let (b, _, _) = cache.get(&eq, &grid, &integ, monitor)?;
        if h > 0.0 {
            keys.push(shard::sha256_hex(
                basin::cache::cache_key(&eq, &grid, &integ).as_bytes(),
            ));
            monitor.unit_done();
        }
        Ok(b)
    };
    // The calm basins of the comparison are the same basins as the sea's (equal cache keys).
    let imo_calm = get(Which::Imo, 0.0, cache)?;
    let real_calm = get(Which::Real, 0.0, cache)?;
    let real = if h == 0.0 {
        Arc::clone(&real_calm)
    } else {
        get(Which::Real, h, cache)?
    };
    let imo = match rship.imo.reference {
        Reference::SameWaves if h > 0.0 => get(Which::Imo, h, cache)?,
        _ => Arc::clone(&imo_calm),
    };
    let row = survival::row(h, &real, &imo, &real_calm, lim(rmodel, &real, &real_calm));
    Ok(CaseResult {
        row: row.values().into_iter().map(Exact).collect(),
        safe: None,
        dt_s: None,
        imo: None,
        upright_capsize_s: None,
        basin_keys: keys,
        calm: None,
    })
}

/// The assessment from the results of every case, in case order; `search_asked` only changes
/// the verdict (there is no limit search in an irregular sea, see [`assess`]).
pub fn assemble(
    ship: &Ship,
    model: &RollModel,
    setup: Setup,
    results: &[CaseResult],
    search_asked: bool,
) -> Result<Assessment> {
    let all = cases(ship);
    if results.len() != all.len() {
        return Err(input_err!(
            "a spectral assessment of {} cases has {} results: the partial results are damaged",
            all.len(),
            results.len()
        ));
    }
    let damaged = |what: &str| input_err!("a case has no {what}: the partial results are damaged");
    let calm = results[0]
        .calm
        .as_ref()
        .ok_or_else(|| damaged("calm basins"))?;
    let records = calm
        .records
        .iter()
        .map(|r| {
            let ship = match r.ship.as_str() {
                "real" => Which::Real.id(),
                "imo" => Which::Imo.id(),
                _ => return Err(damaged("known ship")),
            };
            Ok(BasinRecord {
                wave_height_m: 0.0,
                ship,
                safe_cells: r.safe_cells,
                cells: r.cells,
                safe_area: r.safe_area_rad2_s.0,
                point_steps: r.point_steps,
                dt_s: r.dt_s.0,
                seconds: r.seconds.0,
                reused: r.reused,
                key: r.key.clone(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let cells = setup.grid.n_phi * setup.grid.n_rate;
    let calm_imo_safe = mask_from_hex(&calm.imo_safe, cells)?;
    let row_of = |r: &CaseResult| -> Result<SurvivabilityRow> {
        let v: [f64; 9] = r
            .row
            .iter()
            .map(|x| x.0)
            .collect::<Vec<_>>()
            .try_into()
            .map_err(|_| damaged("survivability row of 9 values"))?;
        Ok(SurvivabilityRow::from_values(v))
    };

    let n = ship.waves.realisations;
    let integ = &setup.integ;
    let t0 = stochastic::transient(model, integ.duration);
    let mut heights = Vec::with_capacity(ship.waves.heights.len());
    for (i, &hs) in ship.waves.heights.iter().enumerate() {
        let block = &results[i * n..(i + 1) * n];
        let mut rows = Vec::with_capacity(n);
        let mut counts = vec![0u32; cells];
        let mut upright = Vec::with_capacity(n);
        let mut first = None;
        for r in block {
            rows.push(row_of(r)?);
            let safe = mask_from_hex(
                r.safe.as_deref().ok_or_else(|| damaged("safe cells"))?,
                cells,
            )?;
            for (c, &s) in counts.iter_mut().zip(&safe) {
                *c += u32::from(s);
            }
            upright.push(
                r.upright_capsize_s
                    .ok_or_else(|| damaged("upright capsize time"))?
                    .0,
            );
            if first.is_none() {
                let imo = match &r.imo {
                    Some((mask, dt)) => Some((mask_from_hex(mask, cells)?, dt.0)),
                    None => None,
                };
                first = Some((safe, r.dt_s.ok_or_else(|| damaged("time step"))?.0, imo));
            }
        }
        let (first_safe, first_dt, first_imo) = first.ok_or_else(|| damaged("realisation"))?;
        heights.push(SeaHeight {
            hs,
            rows,
            probability: counts.iter().map(|&c| c as f64 / n as f64).collect(),
            rate: stochastic::capsize_rate(&upright, integ.duration, t0),
            prediction: setup.sea.prediction(model, Which::Real, hs),
            upright,
            first_safe,
            first_dt,
            first_imo,
        });
    }

    let mut survivability = Survivability::new(heights.iter().map(SeaHeight::mean_row).collect());
    survivability.verdict = format!(
        "realisation means in an irregular sea: {}",
        survivability.verdict.replace("H = ", "Hs = ")
    );
    let tp = setup.sea.peak_period;
    let h_steep = crate::roll::seaway::limiting_significant_height(tp);
    survivability.verdict.push_str(&match survivability.limiting_height {
        Some(h) if h > h_steep => format!(
            "; that Hs lies above Hs = {h_steep:.2} m, the steepest sea state of T_p = {tp:.2} s (DNV-RP-C205): no sea of this peak period that develops is that steep, so in this model the ship survives every realistic sea of this period"
        ),
        Some(_) => format!(
            " (the steepest sea state of T_p = {tp:.2} s has Hs = {h_steep:.2} m, DNV-RP-C205)"
        ),
        None => format!(
            "; the steepest sea state of T_p = {tp:.2} s has Hs = {h_steep:.2} m (DNV-RP-C205)"
        ),
    });
    if model.roll_unexcited() {
        super::assessment::withhold_unexcited(&mut survivability);
    }
    if let Some(note) = model.capsize_note() {
        survivability.verdict.push_str(&format!("; {note}"));
    }
    if search_asked {
        survivability.verdict.push_str(
            "; no limit search in an irregular sea (each trial Hs costs `waves.realisations` basins per ship and the mean has a sampling error): the limiting Hs is interpolated between the configured `waves.heights`, add heights there to refine it",
        );
    }
    let regular_rows = results[ship.waves.heights.len() * n..]
        .iter()
        .map(row_of)
        .collect::<Result<Vec<_>>>()?;
    let mut regular = Survivability::new(regular_rows);
    // As `assess` words a regular-wave curve without a limit search.
    let breaking = limit::breaking_height(setup.regular_model.excitation.wave_frequency);
    regular.verdict.push_str(&format!(
        " (regular waves of this period break at H = lambda/7 = {breaking:.2} m)"
    ));
    let mut warnings = setup.warnings;
    warnings.extend(heights.iter().filter_map(|h| h.rate.warning(h.hs, n)));
    Ok(Assessment {
        real: Vec::new(),
        imo: Vec::new(),
        survivability,
        search: None,
        records,
        warnings,
        sea: Some(SeaStudy {
            sea: setup.sea,
            heights,
            regular,
            calm_imo_safe,
            calm_imo_dt: calm
                .records
                .iter()
                .find(|r| r.ship == "imo")
                .map_or(f64::NAN, |r| r.dt_s.0),
        }),
    })
}

/// [`crate::study::assess::assess`] in an irregular sea: every case in one process.
///
/// There is no limit search here (`search_asked` only changes the verdict): every trial Hs would
/// cost `realisations` basins per ship without the periodic early exit, and the realisation mean
/// carries a sampling error that a bisection to centimetres would only chase. The limiting Hs is
/// interpolated between the configured heights (docs/method.md, "Irregular seas and heading").
pub fn assess(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    search_asked: bool,
) -> Result<Assessment> {
    let setup = setup(ship, model)?;
    let (results, _) = compute(ship, model, &setup, 0..cases(ship).len(), cache, monitor)?;
    assemble(ship, model, setup, &results, search_asked)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monitor::Silent;

    /// The 45 m coaster in a JONSWAP sea, `same-waves` reference, on a tiny grid.
    fn sea_ship() -> Ship {
        let text = format!(
            "{}\n[waves]\nheights_m = [0.0, 2.0, 3.0]\nspectrum = \"jonswap\"\nrealisations = 2\nseed = 4\ncomponents = 60\n[imo]\nreference = \"same-waves\"\n[basin]\ngrid = [10, 10]\nduration_s = 60.0\n",
            include_str!("../../ships/coaster45.toml")
                .split("[waves]")
                .next()
                .expect("text before [waves]")
        );
        crate::ship::parse_str(&text, "sea.toml").expect("valid ship")
    }

    #[test]
    fn cases_are_the_realisations_then_the_regular_waves_costed_by_their_basins() {
        let ship = sea_ship();
        let all = cases(&ship);
        assert_eq!(all.len(), 3 * 2 + 3);
        assert_eq!(
            all[3],
            Case::Realisation {
                height: 1,
                realisation: 1
            }
        );
        assert_eq!(all[6], Case::Regular { height: 0 });
        // Two basins (same-waves) of 100 cells x 1200 steps, plus the upright trajectory's
        // 1200 steps; at Hs = 0 nothing but the calm basins, counted as 1.
        assert_eq!(cost(&ship, all[0]), 1);
        assert_eq!(cost(&ship, all[2]), 2 * 100 * 1200 + 1200);
        assert_eq!(cost(&ship, all[7]), 2 * 100 * 1200);
        assert_eq!(requests(&ship, all[7]), 2);
    }

    /// Every number an output reads, as bits.
    fn bits(a: &Assessment) -> Vec<u64> {
        let s = a.sea.as_ref().expect("an irregular sea");
        let mut v: Vec<u64> = a
            .survivability
            .rows
            .iter()
            .chain(&s.regular.rows)
            .flat_map(|r| r.values())
            .map(f64::to_bits)
            .collect();
        for h in &s.heights {
            v.extend(h.probability.iter().map(|p| p.to_bits()));
            v.extend(h.upright.iter().map(|t| t.to_bits()));
            v.extend(h.first_safe.iter().map(|&c| u64::from(c)));
            if let Some((imo, dt)) = &h.first_imo {
                v.extend(imo.iter().map(|&c| u64::from(c)));
                v.push(dt.to_bits());
            }
        }
        v
    }

    #[test]
    fn cases_computed_in_separate_blocks_assemble_to_the_whole_assessment() {
        let ship = sea_ship();
        let model = RollModel::build(&ship).unwrap();
        let whole = assess(&ship, &model, &mut BasinCache::new(), &Silent, true).unwrap();
        // Three blocks, each in its own process (a fresh cache), one of them empty.
        let mut results = Vec::new();
        for range in [0..4, 4..4, 4..9] {
            let st = setup(&ship, &model).unwrap();
            let (r, _) =
                compute(&ship, &model, &st, range, &mut BasinCache::new(), &Silent).unwrap();
            results.extend(r);
        }
        let st = setup(&ship, &model).unwrap();
        let merged = assemble(&ship, &model, st, &results, true).unwrap();
        assert_eq!(bits(&whole), bits(&merged));
        assert_eq!(whole.survivability.verdict, merged.survivability.verdict);
        let s = merged.sea.as_ref().unwrap();
        // With `same-waves` the pictures compare against the IMO basin in the same wave train.
        assert!(s.heights[0].first_imo.is_none() && s.heights[1].first_imo.is_some());
        // A block that lacks the first case has no calm basins to give the outputs.
        let st = setup(&ship, &model).unwrap();
        assert!(assemble(&ship, &model, st, &results[1..], true).is_err());
    }

    #[test]
    fn masks_survive_hex_exactly() {
        // 6 cells: 1011 -> b, 01(00) -> 4.
        let m = [true, false, true, true, false, true];
        assert_eq!(mask_hex(&m), "b4");
        assert_eq!(mask_from_hex("b4", 6).unwrap(), m);
        assert!(mask_from_hex("b4", 9).is_err());
        assert!(mask_from_hex("bx", 6).is_err());
        let long: Vec<bool> = (0..37).map(|i| (i * 7) % 3 == 0).collect();
        assert_eq!(mask_from_hex(&mask_hex(&long), 37).unwrap(), long);
    }
}
