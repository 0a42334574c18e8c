//! What an assessment holds (its basin records, limit search and irregular-sea part) and the
//! grid and integration settings of a ship's `[basin]`: the vocabulary `assess` and `spectral`
//! share.

use std::sync::Arc;

use serde::Serialize;

use crate::basin::{self, Basin, Grid, Integration};
use crate::roll::RollModel;
use crate::roll::seaway::Sea;
use crate::ship::{Range, Ship};
use crate::study::stochastic::SeaHeight;
use crate::study::survival::Survivability;

/// One basin of an assessment, for the summary.
#[derive(Debug, Clone, Serialize)]
pub struct BasinRecord {
    /// Wave height, m.
    pub wave_height_m: f64,
    /// "real" or "imo".
    pub ship: &'static str,
    /// Safe cells.
    pub safe_cells: usize,
    /// All cells.
    pub cells: usize,
    /// Safe area, rad^2/s.
    #[serde(rename = "safe_area_rad2_s")]
    pub safe_area: f64,
    /// RK4 point-steps integrated.
    pub point_steps: u64,
    /// The RK4 step used, s (under waves: a whole number of steps per wave period).
    pub dt_s: f64,
    /// Wall time, s (0 when reused from the cache). Not written to the summary, which is the
    /// same on any machine; `timings.json` has the run's wall time.
    #[serde(skip)]
    pub seconds: f64,
    /// Whether it came from the cache.
    pub reused: bool,
    /// The basin's exact inputs as the cache keys them ([`basin::cache::cache_key`]): equal keys,
    /// bit-identical basins. Not written to the summary.
    #[serde(skip)]
    pub key: String,
}

impl BasinRecord {
    /// The record of basin `b` of the equation `eq` on `grid` with `integ`, as the cache
    /// returned it (`seconds` of wall time, `reused` or computed), at wave height `h` (m).
    pub fn of(
        h: f64,
        ship: &'static str,
        b: &Basin,
        (seconds, reused): (f64, bool),
        eq: &crate::roll::equation::Equation,
        grid: &Grid,
        integ: &Integration,
    ) -> BasinRecord {
        BasinRecord {
            wave_height_m: h,
            ship,
            safe_cells: b.safe_cells,
            cells: b.safe.len(),
            safe_area: b.safe_area(),
            point_steps: b.point_steps,
            dt_s: b.integration.dt,
            seconds,
            reused,
            key: basin::cache::cache_key(eq, grid, integ),
        }
    }
}

pub use crate::ship::AUTO_WINDOW;

/// The grid of a ship's `[basin]` settings; an "auto" range is sized from the larger of the
/// two ships' (real and IMO minimum) phi_v and omega_n phi_v (docs/method.md, "Safe basin").
pub fn grid_of(ship: &Ship, model: &RollModel) -> Grid {
    let ships = [&model.real, &model.imo];
    let phi = ships.iter().map(|r| r.gz.phi_v).fold(0.0, f64::max);
    let rate = ships
        .iter()
        .map(|r| r.omega_n * r.gz.phi_v)
        .fold(0.0, f64::max);
    let resolve = |r: Range, scale: f64| match r {
        Range::Fixed(r) => r,
        Range::Auto => [-AUTO_WINDOW * scale, AUTO_WINDOW * scale],
    };
    Grid {
        n_phi: ship.basin.grid[0],
        n_rate: ship.basin.grid[1],
        phi_range: resolve(ship.basin.roll_range, phi),
        rate_range: resolve(ship.basin.rate_range, rate),
    }
}

/// The integration settings of a ship's `[basin]`.
pub fn integration_of(ship: &Ship) -> Integration {
    Integration {
        duration: ship.basin.duration,
        dt: ship.basin.time_step,
    }
}

/// Settings of the limit search past the configured heights (docs/method.md, "Limit search,
/// capsize diagram and Melnikov onset").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    /// Bisection stops when the bracket is at most this wide, m.
    pub tolerance: f64,
}

/// Default `--height-tolerance`, m.
pub const DEFAULT_HEIGHT_TOLERANCE: f64 = 0.01;

/// What the limit search found (summary.json `limit_search`).
#[derive(Debug, Clone, Serialize)]
pub struct LimitSearch {
    /// Highest height below the limit where mean >= 100 % was computed, m.
    pub lower_m: Option<f64>,
    /// Lowest height where mean < 100 % was computed, m (`None`: survives every non-breaking wave).
    pub upper_m: Option<f64>,
    /// Bisection tolerance, m.
    pub tolerance_m: f64,
    /// Basins the search computed beyond those of the configured heights.
    pub basins: usize,
    /// Breaking height of regular waves of this period, lambda/7 with lambda = 2 pi g / omega^2
    /// of the wave (not encounter) frequency, m: the scan's ceiling.
    pub breaking_height_m: f64,
    /// Scan step past the configured heights, m.
    pub scan_step_m: f64,
    /// The same bracket for the zero-survivability height (mean > 0 at the lower end, <= 0 at
    /// the upper), m.
    pub zero_lower_m: Option<f64>,
    /// See `zero_lower_m`.
    pub zero_upper_m: Option<f64>,
    /// Heights above the limit where mean is back at >= 100 % (survivability not monotone in H).
    pub recoveries_m: Vec<f64>,
    /// No crossing found, and survivability undefined (the IMO minimum ship has no safe cell)
    /// from this height, where the scan stopped, m: no verdict from there up.
    pub undefined_from_m: Option<f64>,
    /// Heights the search added to the configured ones, m, in increasing order.
    pub added_heights_m: Vec<f64>,
    /// How far the limit can move with the grid, m (docs/method.md, "Resolution of a limit"):
    /// the mean at the limit recomputed on a grid with half the cells along each axis differs
    /// from 100 % by delta; this is the distance from the limit to where the mean curve leaves
    /// 100 +- delta. `None` without a limit (or when the coarse mean is undefined).
    pub limit_uncertainty_m: Option<f64>,
    /// The mean survivability at the limit on the coarse grid, %.
    pub resolution_coarse_mean_pct: Option<f64>,
    /// The error delta given to every mean of the curve, percentage points: |coarse mean -
    /// 100| plus 100 / (IMO safe cells on the coarse grid).
    pub resolution_delta_pct: Option<f64>,
    /// The coarse grid (roll x rate cells).
    pub resolution_coarse_grid: Option<[usize; 2]>,
    /// How the limit is defined.
    pub rule: String,
    /// The refined limiting height (interpolated inside the bracket), m.
    #[serde(skip)]
    pub limiting_height: Option<f64>,
    /// The refined zero-survivability height, m.
    #[serde(skip)]
    pub zero_height: Option<f64>,
}

/// Everything computed for one ship.
pub struct Assessment {
    /// Real ship's basin per configured wave height (same order as the heights); empty in an
    /// irregular sea (see [`SeaStudy`]).
    pub real: Vec<Arc<Basin>>,
    /// Reference IMO basin per configured wave height (the calm one repeated for
    /// `Reference::Calm`); empty in an irregular sea.
    pub imo: Vec<Arc<Basin>>,
    /// Survivability curves: the configured heights and those the search added, in increasing H.
    pub survivability: Survivability,
    /// The limit search, when it ran.
    pub search: Option<LimitSearch>,
    /// One record per basin request.
    pub records: Vec<BasinRecord>,
    /// Time-step and range warnings.
    pub warnings: Vec<String>,
    /// In an irregular sea (then the survivability rows are the realisation means).
    pub sea: Option<SeaStudy>,
}

/// The irregular-sea part of an assessment.
pub struct SeaStudy {
    /// The sea.
    pub sea: Sea,
    /// Every realisation's results per significant height.
    pub heights: Vec<SeaHeight>,
    /// The same ship in regular waves of height H = Hs and period T_p, for comparison.
    pub regular: Survivability,
    /// The IMO minimum ship's calm safe cells (the reference of the basin pictures).
    pub calm_imo_safe: Vec<bool>,
    /// The RK4 step of that basin, s.
    pub calm_imo_dt: f64,
}

/// Why a case in which nothing excites roll ([`crate::roll::RollModel::roll_unexcited`]) has no
/// verdict, short and without commas: the `no_verdict` column of `sweep_limits.csv` and
/// `kg_limit.csv`, and the note of `kg-limit`'s survivability requirement.
pub const UNEXCITED: &str = "nothing excites roll at this heading (no beam-sea wave moment and no righting lever in waves): every basin is the calm-water one";

/// The verdict of a case in which nothing excites roll ([`crate::roll::RollModel::roll_unexcited`]): no
/// verdict, since "survives every wave" would only restate the calm-water basin; what the
/// basins computed follows, for the record.
pub fn unexcited_verdict(computed: &str) -> String {
    format!(
        "no verdict: at this heading nothing in the model excites roll: the beam-sea wave moment vanishes (M0 ~ sin mu = 0 in head and following seas) and no righting lever in waves applies (the file gives none, `[geometry]` or `[gz_in_waves]`, or the sea is irregular, where the calm lever is used), so parametric roll is not modelled and every basin is the calm-water one (the basins computed: {computed})"
    )
}

/// Withhold the verdict of a case in which nothing excites roll: [`unexcited_verdict`] in words,
/// and no limiting or zero-survivability height, since the calm basins' crossing of 100 % (or
/// none) is not a wave height the ship can meet; the rows stay, as what the basins computed.
pub fn withhold_unexcited(survivability: &mut Survivability) {
    survivability.verdict = unexcited_verdict(&survivability.verdict);
    survivability.limiting_height = None;
    survivability.zero_height = None;
}
