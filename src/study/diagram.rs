//! The capsize diagram (docs/method.md, "Limit search, capsize diagram and Melnikov onset"):
//! for one wave period, the wave heights at which the ship reaches each level of loss, found by
//! the same upward scan and bisection as the limit search of `assess`:
//!
//! - the limiting height, where mean survivability against the IMO minimum ship first falls
//!   below 100 %;
//! - the "Dover cliff", where the real ship's own integrity GIM = A(S(H)) / A(S(0)) first falls
//!   to 50 % (Soliman & Thompson 1989);
//! - the height where the upright ship at rest, (phi, phi') = (0, 0) at t = 0, first capsizes
//!   within the basin duration (the transient capsize diagram of Rainey & Thompson 1991);
//! - the Melnikov onset of erosion (moment and height), and the breaking height lambda/7.
//!
//! Run over periods, the smallest limiting height marks the worst period: for a softening GZ
//! it lies below resonance, where the large-amplitude backbone of the roll response sits.

use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::shard::{self, Exact};
use crate::Result;
use crate::basin::cache::cache_key;
use crate::basin::{self, Basin, BasinCache, Grid};
use crate::monitor::{self, Monitor};
use crate::roll::{RollModel, Which, melnikov, wave_slope};
use crate::ship::{Reference, Ship};
use crate::study::assess::{grid_of, integration_of};
use crate::study::limit;
use crate::study::survival;

/// Scan steps from H = 0 to the breaking height for the basin measures.
pub const SCAN_STEPS: f64 = 16.0;
/// Scan steps for capsize from rest (one trajectory per height, so a finer scan is cheap).
pub const REST_SCAN_STEPS: f64 = 128.0;
/// GIM level of the "Dover cliff".
pub const GIM_LEVEL: f64 = 0.5;

/// The columns of `diagram.csv`, in order.
pub const COLUMNS: [&str; 13] = [
    "period_s",
    "omega_rad_s",
    "frequency_ratio",
    "limiting_height_m",
    "gim50_height_m",
    "rest_capsize_height_m",
    "melnikov_moment_n_m",
    "melnikov_height_m",
    "breaking_height_m",
    "limit_uncertainty_m",
    "limit_over_breaking",
    "breaking_limited",
    "limit_undefined_from_m",
];

/// The x axis of the diagram: what the user gave.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// Wave period, s.
    Period,
    /// omega_e / omega_n.
    FrequencyRatio,
}

/// The definition of a diagram, recorded by every shard and compared by a merge. Its cases are
/// the wave periods, one row each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiagramStudy {
    /// Name of the ship (the title of the picture).
    pub ship_name: String,
    /// Survivability reference.
    pub reference: Reference,
    /// What the user gave: periods or frequency ratios.
    pub axis: Axis,
    /// The wave periods, s, in the order of the rows.
    pub periods_s: Vec<f64>,
    /// Command-line overrides (flag -> value as given).
    pub overrides: BTreeMap<String, String>,
    /// Natural roll period of the real ship, s.
    pub natural_period_s: f64,
    /// Natural roll frequency of the real ship, rad/s.
    pub omega_n_rad_s: f64,
    /// Width to which each height is bisected, m.
    pub height_tolerance_m: f64,
    /// Warnings of the roll model (the same at every period).
    pub warnings: Vec<String>,
    /// Which capsize angle the basins use, when it needs saying
    /// ([`crate::roll::RollModel::capsize_note`]).
    pub capsize_note: Option<String>,
    /// Nothing excites roll at the study's heading ([`crate::roll::RollModel::roll_unexcited`]):
    /// no verdict (written only when set).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unexcited: bool,
}

/// SHA-256 of the study definition and every period's validated ship, as the program resolved
/// them: equal hashes mean the same computation.
pub fn inputs_sha256(study: &DiagramStudy, ships: &[&Ship]) -> String {
    let text =
        serde_json::to_string(&(crate::VERSION, study, ships)).expect("validated inputs serialise");
    shard::sha256_hex(text.as_bytes())
}

/// Estimated cost of one period, to balance shards: an upper bound of the basins its row
/// computes (the two calm basins, the scan of [`SCAN_STEPS`] heights and the bisections of the
/// limiting and GIM heights, each a real basin and, with the `same-waves` reference, an IMO one)
/// times grid cells times RK4 steps, plus the single trajectories of the scan from rest. The
/// bisections are longer where the breaking height is larger (long periods).
pub fn cost(ship: &Ship, model: &RollModel, tolerance: f64) -> u128 {
    let steps = (ship.basin.duration / ship.basin.time_step).ceil().max(1.0) as u128;
    let cells = ship.basin.grid[0] as u128 * ship.basin.grid[1] as u128;
    let breaking = limit::breaking_height(model.excitation.wave_frequency);
    let halvings = |width: f64| (width / tolerance).log2().ceil().max(0.0) as u128;
    let per_height = match ship.imo.reference {
        Reference::Calm => 1,
        Reference::SameWaves => 2,
    };
    let scan = SCAN_STEPS as u128 + 2 * halvings(breaking / SCAN_STEPS);
    let rest = REST_SCAN_STEPS as u128 + halvings(breaking / REST_SCAN_STEPS);
    (2 + per_height * scan) * cells * steps + rest * steps
}

/// Basin requests one period's row is expected to make, for progress bars only: the calm pair,
/// H = 0, half the scan of [`SCAN_STEPS`] heights, the bisections of the limit and of the GIM
/// 50 % height, and the two coarse basins of the resolution.
pub fn expected_requests(ship: &Ship, model: &RollModel, tolerance: f64) -> u64 {
    let breaking = limit::breaking_height(model.excitation.wave_frequency);
    let per_height = match ship.imo.reference {
        Reference::Calm => 1,
        Reference::SameWaves => 2,
    };
    3 + limit::expected_search_requests(0.0, breaking / SCAN_STEPS, breaking, tolerance, per_height)
}

/// One period of the diagram as a partial result stores it: every number exactly (NaN and
/// infinities included) and the cache key of every basin the row asked for.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiagramCase {
    /// The values of [`COLUMNS`], in order (`None` where empty).
    pub values: Vec<Option<Exact>>,
    /// SHA-256 of each basin request's cache key, in order.
    pub basin_keys: Vec<String>,
}

impl From<&DiagramRow> for DiagramCase {
    fn from(r: &DiagramRow) -> Self {
        let values = [
            Some(r.period_s),
            Some(r.omega_rad_s),
            Some(r.frequency_ratio),
            r.limiting_height_m,
            r.gim50_height_m,
            r.rest_capsize_height_m,
            r.melnikov_moment_n_m,
            r.melnikov_height_m,
            Some(r.breaking_height_m),
            r.limit_uncertainty_m,
            r.limit_over_breaking,
            r.breaking_limited.map(|b| if b { 1.0 } else { 0.0 }),
            r.limit_undefined_from_m,
        ];
        DiagramCase {
            values: values.iter().map(|v| v.map(Exact)).collect(),
            basin_keys: r.basin_keys.clone(),
        }
    }
}

impl DiagramCase {
    /// The row back. A partial result of another version is refused when merged (the version
    /// check); a damaged one is refused here.
    pub fn row(&self) -> Result<DiagramRow> {
        let v: Vec<Option<f64>> = self.values.iter().map(|v| v.map(|x| x.0)).collect();
        let [
            t,
            w,
            ratio,
            limiting,
            gim50,
            rest,
            m0c,
            melnikov,
            breaking,
            uncertainty,
            over_breaking,
            breaking_limited,
            undefined,
        ]: [Option<f64>; 13] = v.try_into().map_err(|v: Vec<Option<f64>>| {
            crate::input_err!(
                "a diagram row has {} values, not {}",
                v.len(),
                COLUMNS.len()
            )
        })?;
        let need = |x: Option<f64>, column: &str| {
            x.ok_or_else(|| crate::input_err!("a diagram row has no `{column}`"))
        };
        Ok(DiagramRow {
            period_s: need(t, COLUMNS[0])?,
            omega_rad_s: need(w, COLUMNS[1])?,
            frequency_ratio: need(ratio, COLUMNS[2])?,
            limiting_height_m: limiting,
            gim50_height_m: gim50,
            rest_capsize_height_m: rest,
            melnikov_moment_n_m: m0c,
            melnikov_height_m: melnikov,
            breaking_height_m: need(breaking, COLUMNS[8])?,
            limit_uncertainty_m: uncertainty,
            limit_over_breaking: over_breaking,
            breaking_limited: Some(need(breaking_limited, COLUMNS[11])? != 0.0),
            limit_undefined_from_m: undefined,
            wave_slope_deg: slope_of(need(w, COLUMNS[1])?, limiting),
            linear_range: slope_of(need(w, COLUMNS[1])?, limiting).map(wave_slope::in_linear_range),
            basin_keys: self.basin_keys.clone(),
        })
    }
}

/// One period of the diagram (a row of `diagram.csv`); `None` where the level is not reached
/// below the breaking height.
#[derive(Debug, Clone, Serialize)]
pub struct DiagramRow {
    /// Wave period, s.
    pub period_s: f64,
    /// Wave frequency 2 pi / T, rad/s.
    pub omega_rad_s: f64,
    /// Encounter frequency over the real ship's natural frequency, omega_e / omega_n.
    pub frequency_ratio: f64,
    /// Mean survivability first below 100 %, m (interpolated in the bisected bracket).
    pub limiting_height_m: Option<f64>,
    /// GIM first below 50 %, m.
    pub gim50_height_m: Option<f64>,
    /// The upright ship at rest first capsizes, m.
    pub rest_capsize_height_m: Option<f64>,
    /// Melnikov onset moment M0c at the encounter frequency, N m.
    pub melnikov_moment_n_m: Option<f64>,
    /// M0c over the excitation per metre of wave height, m (empty above the breaking height).
    pub melnikov_height_m: Option<f64>,
    /// lambda / 7, m.
    pub breaking_height_m: f64,
    /// How far the limiting height can move with the grid, m (docs/method.md, "Resolution of
    /// a limit"); empty without a limit.
    pub limit_uncertainty_m: Option<f64>,
    /// The limiting height over the breaking height, the measure the periods are ranked by.
    pub limit_over_breaking: Option<f64>,
    /// No limit below breaking, or the limit within its uncertainty of breaking: the period
    /// is limited by breaking, not by the ship, and is never the worst period. `None` where
    /// nothing excites roll ([`DiagramRow::withheld`]).
    pub breaking_limited: Option<bool>,
    /// No limit found and survivability undefined (the IMO minimum ship has no safe cell) from
    /// this height, m: no verdict for the period from there up.
    pub limit_undefined_from_m: Option<f64>,
    /// The wave slope k H / 2 of the limiting height, deg (docs/method.md 3.3; derived from
    /// `omega_rad_s` and `limiting_height_m`, not stored in partial results).
    pub wave_slope_deg: Option<f64>,
    /// Whether that slope is within the range the linear wave excitation is meant for.
    pub linear_range: Option<bool>,
    /// SHA-256 of the cache key of every basin request of this period, in order (not in the
    /// CSV or the summary): the study counts its distinct basins from them.
    #[serde(skip)]
    pub basin_keys: Vec<String>,
}

impl DiagramRow {
    /// This row where nothing excites roll ([`crate::roll::RollModel::roll_unexcited`]): the
    /// heights its calm-water basins crossed are no wave heights the ship can meet, so the
    /// limit, the GIM 50 % height and what follows from them are left empty; the breaking
    /// height, the Melnikov columns and the capsize from rest stay, as computed.
    pub fn withheld(self) -> DiagramRow {
        DiagramRow {
            limiting_height_m: None,
            limit_uncertainty_m: None,
            limit_over_breaking: None,
            breaking_limited: None,
            gim50_height_m: None,
            wave_slope_deg: None,
            linear_range: None,
            ..self
        }
    }

    /// The row as CSV fields ([`crate::numbers::csv`], empty for `None`).
    pub fn csv_fields(&self) -> String {
        use crate::numbers::{csv, csv_opt as f};
        [
            csv(self.period_s),
            csv(self.omega_rad_s),
            csv(self.frequency_ratio),
            f(self.limiting_height_m),
            f(self.gim50_height_m),
            f(self.rest_capsize_height_m),
            f(self.melnikov_moment_n_m),
            f(self.melnikov_height_m),
            csv(self.breaking_height_m),
            f(self.limit_uncertainty_m),
            f(self.limit_over_breaking),
            self.breaking_limited
                .map_or(String::new(), |b| u8::from(b).to_string()),
            f(self.limit_undefined_from_m),
            f(self.wave_slope_deg),
            self.linear_range
                .map_or(String::new(), |b| u8::from(b).to_string()),
        ]
        .join(",")
    }
}

/// The wave slope k H / 2 (deg) of a limit `h` in deep-water waves of frequency `omega`.
pub fn slope_of(omega: f64, h: Option<f64>) -> Option<f64> {
    h.map(|h| wave_slope::slope_deg(omega * omega / crate::G, h))
}

/// `diagram.csv`: the columns of [`COLUMNS`], then `wave_slope_deg` and `linear_range` of the
/// limit (1/0, empty without a limit).
pub fn to_csv(rows: &[DiagramRow]) -> String {
    let mut s = COLUMNS.join(",");
    s.push_str(",wave_slope_deg,linear_range");
    s.push('\n');
    for r in rows {
        s.push_str(&r.csv_fields());
        s.push('\n');
    }
    s
}

/// Whether the limit of `r` is unresolved ([`limit::unresolved`]).
pub fn unresolved(r: &DiagramRow) -> bool {
    match (r.limiting_height_m, r.limit_uncertainty_m) {
        (Some(l), Some(u)) => limit::unresolved(l, u),
        _ => false,
    }
}

/// The worst period: the row with the smallest limiting height relative to its breaking
/// height among the periods not limited by breaking whose limit is resolved ([`unresolved`]);
/// `None` when every period is breaking-limited (no dangerous period below breaking in the
/// range), unresolved or undefined.
pub fn worst(rows: &[DiagramRow]) -> Option<&DiagramRow> {
    rows.iter()
        .filter(|r| {
            r.breaking_limited == Some(false) && r.limit_over_breaking.is_some() && !unresolved(r)
        })
        .min_by(|a, b| {
            let h = |r: &DiagramRow| r.limit_over_breaking.unwrap_or(f64::INFINITY);
            h(a).total_cmp(&h(b))
        })
}

/// The 1 x 1 grid centred on the origin of the capsize from rest.
const REST_GRID: Grid = Grid {
    n_phi: 1,
    n_rate: 1,
    phi_range: [-1e-3, 1e-3],
    rate_range: [-1e-3, 1e-3],
};

/// Whether the upright ship at rest capsizes in waves of height `h`: one trajectory from (0, 0),
/// integrated and tested exactly like a basin cell (a 1 x 1 grid centred on the origin).
fn rest_capsizes(model: &RollModel, ship: &Ship, h: f64) -> Result<bool> {
    let b = basin::compute(
        &model.equation(Which::Real, h)?,
        &REST_GRID,
        &integration_of(ship),
    )?;
    Ok(b.safe_cells == 0)
}

/// The capsize-from-rest search of one period: the scan of [`REST_SCAN_STEPS`] heights to the
/// breaking height and the bisection of the first capsize, with every height evaluated (1
/// capsized, 0 safe). The search announces the heights it may ask for next (a lane tile of
/// them, [`limit::first_crossing_ahead`]); those are integrated together, one per lane
/// ([`basin::one_cell_steps_together`], the same bits as [`rest_capsizes`] height by height),
/// and each evaluation reads its answer from them. A height whose equation or integration fails
/// is left out of the batch, so its evaluation runs [`rest_capsizes`] and fails as it always
/// did; so does every height of a model whose heights cannot share the lanes (a lever in
/// waves). The heights computed ahead and never asked for are dropped with the memo.
fn rest_search(
    model: &RollModel,
    ship: &Ship,
    breaking: f64,
    tolerance: f64,
    monitor: &dyn Monitor,
) -> Result<(limit::Bracket, Vec<(f64, f64)>)> {
    let integ = integration_of(ship);
    let memo = RefCell::new(HashMap::<u64, bool>::new());
    // Off once a batch leaves a height out: its equations differ in more than the forcing (a
    // lever in waves changes with H), so every trajectory runs on its own, only when asked for.
    let mut batching = true;
    let announce = |heights: &[f64]| {
        let mut memo = memo.borrow_mut();
        if !batching
            || heights
                .first()
                .is_none_or(|h| memo.contains_key(&h.to_bits()))
        {
            return;
        }
        let (hs, eqs): (Vec<f64>, Vec<_>) = heights
            .iter()
            .filter(|h| !memo.contains_key(&h.to_bits()))
            .filter_map(|&h| Some((h, model.equation(Which::Real, h).ok()?)))
            .unzip();
        let opts = basin::Options::default();
        let steps = basin::one_cell_steps_together(&eqs, &REST_GRID, &integ, &opts);
        for (h, step) in hs.iter().zip(steps) {
            match step {
                Some(Ok(step)) => {
                    memo.insert(h.to_bits(), step != 0);
                }
                Some(Err(_)) => {}
                None => batching = false,
            }
        }
    };
    let mut rest = vec![(0.0, 0.0)];
    let from_rest = limit::first_crossing_ahead(
        &mut rest,
        |v| v > 0.5,
        breaking / REST_SCAN_STEPS,
        breaking,
        tolerance,
        basin::kernel::lane_width(basin::Isa::detect()),
        announce,
        |h| {
            monitor::check(monitor)?;
            let known = memo.borrow().get(&h.to_bits()).copied();
            let capsized = match known {
                Some(c) => c,
                None => rest_capsizes(model, ship, h)?,
            };
            Ok(if capsized { 1.0 } else { 0.0 })
        },
    )?;
    Ok((from_rest, rest))
}

/// One row of the diagram: `ship` and `model` are built for the wave period of the row.
/// Basins go through `cache`, so the calm basins (the IMO reference, the real ship's calm basin)
/// are computed once for all periods.
pub fn row(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    tolerance: f64,
) -> Result<DiagramRow> {
    let grid = grid_of(ship, model);
    let integ = integration_of(ship);
    let omega = model.excitation.wave_frequency;
    let breaking = limit::breaking_height(omega);
    let keys = RefCell::new(Vec::new());
    let get = |which: Which, h: f64, cache: &mut BasinCache| -> Result<Arc<Basin>> {
        monitor.message(&format!(
            "T = {:.3} s, {} ship, H = {h:.3} m",
            model.excitation.wave_period.value,
            which.id()
        ));
        monitor.more_units(1);
        let eq = model.equation(which, h)?;
        keys.borrow_mut()
            .push(shard::sha256_hex(cache_key(&eq, &grid, &integ).as_bytes()));
        let (b, _, _) = cache.get(&eq, &grid, &integ, monitor)?;
        monitor.unit_done();
        Ok(b)
    };
    let imo_calm = get(Which::Imo, 0.0, cache)?;
    if let Some(why) = survival::undefined_reference(&imo_calm, &grid, model) {
        return Err(crate::input_err!("{why}"));
    }
    let real_calm = get(Which::Real, 0.0, cache)?;
    // (mean %, GIM) at H.
    let measure = |h: f64, cache: &mut BasinCache| -> Result<(f64, f64)> {
        let real = get(Which::Real, h, cache)?;
        let imo = match ship.imo.reference {
            Reference::Calm => Arc::clone(&imo_calm),
            Reference::SameWaves => get(Which::Imo, h, cache)?,
        };
        let r = survival::row(h, &real, &imo, &real_calm, f64::NAN);
        Ok((r.mean_pct, r.gim))
    };
    let step = breaking / SCAN_STEPS;
    let (mean0, gim0) = measure(0.0, cache)?;
    let mut gims = vec![(0.0, gim0)];
    let mut means = vec![(0.0, mean0)];
    let limit = limit::first_crossing(
        &mut means,
        |v| v < 100.0,
        step,
        breaking,
        tolerance,
        |h| {
            let (m, g) = measure(h, cache)?;
            gims.push((h, g));
            Ok(m)
        },
    )?;
    let mut more_means = Vec::new();
    let gim50 = limit::first_crossing(
        &mut gims,
        |v| v < GIM_LEVEL,
        step,
        breaking,
        tolerance,
        |h| {
            let (m, g) = measure(h, cache)?;
            more_means.push((h, m));
            Ok(g)
        },
    )?;
    // The means the GIM search computed (higher up) sample the curve past the limit too, which
    // the resolution estimate follows.
    for p in more_means {
        if !means.iter().any(|q| q.0 == p.0) {
            means.push(p);
        }
    }
    means.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (from_rest, _) = rest_search(model, ship, breaking, tolerance, monitor)?;
    // The limit's resolution, as in `assess`: the mean at the limit on a grid twice as
    // coarse, and where the fine curve leaves 100 % +- that error.
    let limiting = limit.interpolated(&means, 100.0);
    let uncertainty = match limiting.filter(|_| limit.lower.is_some()) {
        Some(l) => {
            let coarse = limit::coarse_grid(&grid);
            let get_coarse = |which: Which, h: f64, cache: &mut BasinCache| -> Result<Arc<Basin>> {
                monitor.more_units(1);
                let eq = model.equation(which, h)?;
                keys.borrow_mut().push(shard::sha256_hex(
                    cache_key(&eq, &coarse, &integ).as_bytes(),
                ));
                let (b, _, _) = cache.get(&eq, &coarse, &integ, monitor)?;
                monitor.unit_done();
                Ok(b)
            };
            let real_c = get_coarse(Which::Real, l, cache)?;
            let imo_c = match ship.imo.reference {
                Reference::Calm => get_coarse(Which::Imo, 0.0, cache)?,
                Reference::SameWaves => get_coarse(Which::Imo, l, cache)?,
            };
            let (_, delta) = limit::coarse_error(l, &real_c, &imo_c);
            let half = 0.5 * (limit.upper.unwrap_or(l) - limit.lower.unwrap_or(l));
            delta
                .is_finite()
                .then(|| limit::uncertainty(&means, l, 100.0, delta, breaking, half))
        }
        None => None,
    };
    // An unresolved limit (2.4 +- 2.4 m below a breaking height of 4.8 m) reaches breaking
    // within its uncertainty only because the grid cannot place it: that is no claim that the
    // ship survives to breaking, so the period is not breaking-limited (nor ranked, [`worst`]).
    let breaking_limited = match (limiting, limit.undefined) {
        (_, Some(_)) => false,
        (None, None) => true,
        (Some(l), None) if uncertainty.is_some_and(|u| limit::unresolved(l, u)) => false,
        (Some(l), None) => l + uncertainty.unwrap_or(0.0) >= breaking,
    };
    let onset = melnikov::real_ship_onset(model);
    Ok(DiagramRow {
        period_s: model.excitation.wave_period.value,
        omega_rad_s: omega,
        frequency_ratio: model.excitation.encounter_frequency / model.real.omega_n,
        limiting_height_m: limiting,
        limit_uncertainty_m: uncertainty,
        limit_over_breaking: limiting.map(|l| l / breaking),
        breaking_limited: Some(breaking_limited),
        limit_undefined_from_m: limit.undefined,
        gim50_height_m: gim50.interpolated(&gims, GIM_LEVEL),
        // A step function: the crossing is the bracket's upper end (first capsize computed).
        rest_capsize_height_m: from_rest.upper,
        melnikov_moment_n_m: onset.as_ref().and_then(|o| o.moment),
        melnikov_height_m: onset
            .as_ref()
            .and_then(|o| o.height)
            .filter(|&h| h <= breaking),
        breaking_height_m: breaking,
        wave_slope_deg: slope_of(omega, limiting),
        linear_range: slope_of(omega, limiting).map(wave_slope::in_linear_range),
        basin_keys: keys.into_inner(),
    })
}

/// The rows of several periods, in order, each `(ship, model)` built for its period.
///
/// The periods are independent searches, so they run in parallel (each period's basins are
/// themselves computed in parallel; running periods side by side also spreads the serial part
/// of each basin, the certification of its trapping regions, over the cores). The calm basins
/// every period shares are computed first, ahead ([`BasinCache::prefetch`]); then every period
/// works on a fork of the cache. No two periods share a forced basin (their frequencies differ), so the rows
/// and the basins are those of a serial run, bit for bit, for any thread count; so are the
/// counts of `cache` ([`BasinCache::join`]).
pub fn rows(
    cases: &[(Ship, RollModel)],
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    tolerance: f64,
) -> Result<Vec<DiagramRow>> {
    // The calm basins every period shares (the IMO reference and the real ship's calm basin:
    // no forcing, so one key for all periods), computed ahead; then every period at once.
    for (ship, model) in cases {
        let pair = [
            model.equation(Which::Imo, 0.0)?,
            model.equation(Which::Real, 0.0)?,
        ];
        cache.prefetch(&pair, &grid_of(ship, model), &integration_of(ship), monitor)?;
    }
    cache.map_all_forked(cases, |(ship, model), c| {
        row(ship, model, c, monitor, tolerance)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monitor::Silent;

    /// A softening cubic ship: GZ = 0.9 phi - 0.5 phi^3 (phi_v = 1.342 rad), the 45 m coaster's
    /// hull and Ikeda damping, on a small grid and a short run.
    fn cubic_ship(period: Option<f64>) -> (Ship, RollModel) {
        cubic_ship_on(period, 24)
    }

    /// [`cubic_ship`] on an n x n grid.
    fn cubic_ship_on(period: Option<f64>, n: usize) -> (Ship, RollModel) {
        let period = period.map_or(String::new(), |t| format!("period_s = {t}"));
        let text = format!(
            r#"
name = "softening cubic"
[hull]
lpp_m = 45.0
breadth_m = 9.0
depth_m = 4.0
draft_m = 2.6
block_coefficient = 0.64
midship_coefficient = 0.98
displacement_t = 687.0
kg_m = 2.9
gm_m = 0.9
[gz]
polynomial = [0.9, -0.5]
[waves]
heights_m = [0.0]
{period}
[basin]
grid = [{n}, {n}]
roll_range_rad = [-2.0, 2.0]
rate_range_rad_s = [-2.0, 2.0]
duration_s = 250.0
time_step_s = 0.05
"#
        );
        let ship = crate::ship::parse_str(&text, "cubic.toml").expect("valid test ship");
        let model = RollModel::build(&ship).expect("model");
        (ship, model)
    }

    #[test]
    fn the_worst_period_of_a_softening_ship_lies_below_resonance() {
        // Expected (Gendelman & Karmi 2019; the softening backbone): the smallest limiting
        // height at omega_e / omega_n < 1. Ratios 0.7 .. 1.3 in steps of 0.1, 0.05 m tolerance.
        let (_, base) = cubic_ship(None);
        let omega_n = base.real.omega_n;
        let mut cache = BasinCache::new();
        let mut rows = Vec::new();
        for ratio in [0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3] {
            let (ship, model) = cubic_ship(Some(2.0 * std::f64::consts::PI / (ratio * omega_n)));
            rows.push(row(&ship, &model, &mut cache, &Silent, 0.05).unwrap());
        }
        let w = worst(&rows).expect("a limit at some period");
        assert!(
            w.frequency_ratio < 0.95,
            "worst at {}: {rows:#?}",
            w.frequency_ratio
        );
        // The calm IMO and real basins are shared across periods: computed once each.
        let calm = rows.len() * 2 - 2;
        assert!(cache.reused >= calm, "{} reused", cache.reused);
        for r in &rows {
            assert!((r.breaking_height_m - limit::breaking_height(r.omega_rad_s)).abs() < 1e-12);
            if let Some(h) = r.limiting_height_m {
                assert!(h <= r.breaking_height_m);
            }
        }
    }

    #[test]
    fn periods_in_parallel_give_the_serial_rows_and_counts_for_any_thread_count() {
        // The serial loop over periods is the reference: `rows` must return the same rows bit
        // for bit (compared through their exact JSON, shortest round-trip floats) and the same
        // (computed, reused) counts, on 1 and on 3 threads.
        let (_, base) = cubic_ship(None);
        let omega_n = base.real.omega_n;
        let cases: Vec<(Ship, RollModel)> = [0.8, 1.0, 1.2]
            .iter()
            .map(|r| cubic_ship(Some(2.0 * std::f64::consts::PI / (r * omega_n))))
            .collect();
        let mut serial = BasinCache::new();
        let expected: Vec<String> = cases
            .iter()
            .map(|(s, m)| {
                let r = row(s, m, &mut serial, &Silent, 0.05).unwrap();
                serde_json::to_string(&DiagramCase::from(&r)).unwrap()
            })
            .collect();
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut cache = BasinCache::new();
            let got: Vec<String> = pool
                .install(|| rows(&cases, &mut cache, &Silent, 0.05))
                .unwrap()
                .iter()
                .map(|r| serde_json::to_string(&DiagramCase::from(r)).unwrap())
                .collect();
            assert_eq!(got, expected, "{threads} threads");
            assert_eq!(
                (cache.computed(), cache.reused),
                (serial.computed(), serial.reused),
                "{threads} threads"
            );
        }
    }

    #[test]
    fn a_two_period_diagram_is_the_same_without_early_exits() {
        // The early exits (calm energy, certified trapping regions with their Newton-refined
        // centres) only stop cells whose label is known: every row and every basin mask must
        // be those of full integration, on a 60 x 60 grid at two periods.
        let (_, base) = cubic_ship(None);
        let omega_n = base.real.omega_n;
        let cases: Vec<(Ship, RollModel)> = [0.8, 1.0]
            .iter()
            .map(|r| cubic_ship_on(Some(2.0 * std::f64::consts::PI / (r * omega_n)), 60))
            .collect();
        let run = |opts: crate::basin::Options| {
            let mut cache = BasinCache::with_options(opts);
            let got = rows(&cases, &mut cache, &Silent, 0.05).unwrap();
            let json: Vec<String> = got
                .iter()
                .map(|r| serde_json::to_string(&DiagramCase::from(r)).unwrap())
                .collect();
            (got, json)
        };
        let (fast, fast_json) = run(crate::basin::Options::default());
        let (full, full_json) = run(crate::basin::Options::full());
        assert_eq!(fast_json, full_json);
        assert!(fast.iter().any(|r| r.limiting_height_m.is_some()));
        // The basins at each limit, both ways, cell for cell.
        for ((ship, model), r) in cases.iter().zip(&full) {
            let h = r.limiting_height_m.unwrap_or(0.5 * r.breaking_height_m);
            let eq = model.equation(Which::Real, h).unwrap();
            let (grid, integ) = (grid_of(ship, model), integration_of(ship));
            let mask = |opts| {
                crate::basin::compute_with(&eq, &grid, &integ, &opts, &Silent)
                    .unwrap()
                    .safe
            };
            assert_eq!(
                mask(crate::basin::Options::default()),
                mask(crate::basin::Options::full()),
                "T = {} s, H = {h} m",
                r.period_s
            );
        }
    }

    #[test]
    fn the_batched_rest_search_is_the_height_by_height_search() {
        // The search from rest with its heights integrated a lane tile at a time must be the
        // old search, one `rest_capsizes` per height: the same bracket (so the same
        // `rest_capsize_height_m`) and the same heights evaluated with the same answers, bit for
        // bit, with none of the heights computed ahead among them. Periods at 0.6 .. 1.4 of the
        // natural frequency: some capsize from rest below breaking, some never do.
        let (_, base) = cubic_ship(None);
        let omega_n = base.real.omega_n;
        let mut crossed = 0;
        let mut safe = 0;
        for ratio in [0.6, 0.8, 1.0, 1.4] {
            let (ship, model) = cubic_ship(Some(2.0 * std::f64::consts::PI / (ratio * omega_n)));
            let breaking = limit::breaking_height(model.excitation.wave_frequency);
            let (bracket, points) = rest_search(&model, &ship, breaking, 0.05, &Silent).unwrap();
            let mut old = vec![(0.0, 0.0)];
            let old_bracket = limit::first_crossing(
                &mut old,
                |v| v > 0.5,
                breaking / REST_SCAN_STEPS,
                breaking,
                0.05,
                |h| {
                    Ok(if rest_capsizes(&model, &ship, h)? {
                        1.0
                    } else {
                        0.0
                    })
                },
            )
            .unwrap();
            assert_eq!(bracket, old_bracket, "ratio {ratio}");
            let bits = |p: &[(f64, f64)]| -> Vec<(u64, u64)> {
                p.iter().map(|q| (q.0.to_bits(), q.1.to_bits())).collect()
            };
            assert_eq!(bits(&points), bits(&old), "ratio {ratio}");
            match bracket.upper {
                Some(_) => crossed += 1,
                None => safe += 1,
            }
        }
        assert!(crossed > 0 && safe > 0, "{crossed} crossed, {safe} safe");
    }
}
