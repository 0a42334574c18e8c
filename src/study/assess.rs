//! The whole method for one ship (docs/method.md sections 4 and 5): every basin the survivability
//! curves need, computed once each through a cache keyed by the exact equation, grid and
//! integration settings, then the survivability rows and limiting heights.
//! Used by `assess`, `sweep` (where the cache reuses basins across cases) and `check`.

use std::sync::Arc;

use serde::Serialize;

use crate::Result;
use crate::basin::{self, Basin, BasinCache, Grid, Integration};
use crate::monitor::Monitor;
use crate::roll::{RollModel, Which};
use crate::ship::{Reference, Ship};
use crate::study::survival::{self, Survivability};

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
    /// Wall time, s (0 when reused from the cache).
    pub seconds: f64,
    /// Whether it came from the cache.
    pub reused: bool,
    /// The basin's exact inputs as the cache keys them ([`basin::cache::cache_key`]): equal keys,
    /// bit-identical basins. Not written to the summary.
    #[serde(skip)]
    pub key: String,
}

/// The grid of a ship's `[basin]` settings.
pub fn grid_of(ship: &Ship) -> Grid {
    Grid {
        n_phi: ship.basin.grid[0],
        n_rate: ship.basin.grid[1],
        phi_range: ship.basin.roll_range,
        rate_range: ship.basin.rate_range,
    }
}

/// The integration settings of a ship's `[basin]`.
pub fn integration_of(ship: &Ship) -> Integration {
    Integration {
        duration: ship.basin.duration,
        dt: ship.basin.time_step,
    }
}

/// Everything computed for one ship.
pub struct Assessment {
    /// Real ship's basin per wave height (same order as the heights).
    pub real: Vec<Arc<Basin>>,
    /// Reference IMO basin per wave height (the calm one repeated for `Reference::Calm`).
    pub imo: Vec<Arc<Basin>>,
    /// Survivability curves.
    pub survivability: Survivability,
    /// One record per basin request.
    pub records: Vec<BasinRecord>,
    /// Time-step warnings.
    pub warnings: Vec<String>,
}

/// Number of basin requests an assessment of `ship` makes (for progress).
pub fn basin_requests(ship: &Ship) -> usize {
    let n = ship.waves.heights.len();
    let calm_in = ship.waves.heights.first().is_some_and(|&h| h == 0.0);
    let imo = match ship.imo.reference {
        Reference::Calm => 1,
        Reference::SameWaves => n + usize::from(!calm_in),
    };
    n + usize::from(!calm_in) + imo
}

/// Compute every basin of the method for `ship` and the survivability curves.
pub fn assess(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
) -> Result<Assessment> {
    let grid = grid_of(ship);
    let integ = integration_of(ship);
    let heights = &ship.waves.heights;
    let h_max = heights.last().copied().unwrap_or(0.0);

    let mut warnings = Vec::new();
    for which in [Which::Real, Which::Imo] {
        for w in basin::check_time_step(&model.equation(which, h_max), &integ)? {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
    }

    // Linear regular-wave excitation stops meaning anything where such waves cannot exist:
    // deep-water waves break at a steepness H/lambda of about 1/7 (Michell 1893).
    let lambda = model.excitation.wave_length;
    if let Some(&h) = heights.iter().find(|&&h| h / lambda > 1.0 / 7.0) {
        warnings.push(format!(
            "wave steepness H/lambda exceeds the breaking limit 1/7 from H = {h:.2} m (lambda = {lambda:.1} m at T = {:.2} s): such regular waves do not exist, results there are outside the model's range",
            model.excitation.wave_period.value
        ));
    }

    let mut records = Vec::new();
    let mut request = |which: Which, h: f64, cache: &mut BasinCache| -> Result<Arc<Basin>> {
        monitor.message(&format!("{} ship, H = {h:.3} m", which.id()));
        let eq = model.equation(which, h);
        let (b, seconds, reused) = cache.get(&eq, &grid, &integ, monitor)?;
        records.push(BasinRecord {
            wave_height_m: h,
            ship: which.id(),
            safe_cells: b.safe_cells,
            cells: b.safe.len(),
            safe_area: b.safe_area(),
            point_steps: b.point_steps,
            dt_s: b.integration.dt,
            seconds,
            reused,
            key: basin::cache::cache_key(&eq, &grid, &integ),
        });
        monitor.unit_done();
        Ok(b)
    };

    let imo_calm = request(Which::Imo, 0.0, cache)?;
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
    let rows = heights
        .iter()
        .zip(real.iter().zip(&imo))
        .map(|(&h, (r, i))| {
            let disc = survival::safe_disc_radius(r, phi_scale, rate_scale);
            let lim = if calm_disc > 0.0 {
                disc / calm_disc
            } else {
                0.0
            };
            survival::row(h, r, i, &real_calm, lim)
        })
        .collect();
    let mut survivability = Survivability::new(rows);
    survivability.verdict.push_str(&format!(
        " (regular waves of this period break at about H = lambda/7 = {:.1} m)",
        lambda / 7.0
    ));
    Ok(Assessment {
        real,
        imo,
        survivability,
        records,
        warnings,
    })
}
