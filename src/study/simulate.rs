//! Roll time histories (docs/method.md 11.1): the real ship started at one
//! state (phi0, phi0') and driven by the regular wave of height H or by realisations of the
//! irregular sea of significant height Hs, integrated with the basin kernel's own RK4 step,
//! forcing table and capsize test ([`basin::simulate_driven`]), so the trajectory from a basin
//! cell's centre capsizes exactly when that cell does.
//!
//! Statistics are taken after the start-up transient (three free-decay times 1/(zeta omega_n),
//! at most half the run, as for the Poisson fit of [`stochastic`]) up to the end or the
//! capsize: sigma of roll and roll rate about their means, the largest |roll| of the whole run,
//! and the mean zero up-crossing period of roll about its mean. Over several realisations the
//! variances are pooled (weighted by samples) in realisation order. Beside them stands the
//! linear prediction: the spectral integral with stochastic linearisation in an irregular sea,
//! the steady harmonic response with the equal-energy linearisation in a regular wave.

use rayon::prelude::*;
use serde::Serialize;

use crate::Result;
use crate::basin::{self, Integration, MomentComponent, Trajectory};
use crate::input_err;
use crate::roll::sea::linear::{self, Prediction};
use crate::roll::seaway::{self, Sea};
use crate::roll::{RollModel, Which};
use crate::study::stochastic;

/// What to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Wave height H (regular) or significant height Hs (irregular), m.
    pub height: f64,
    /// Start (phi0, phi0'), rad and rad/s.
    pub start: [f64; 2],
    /// Duration and largest RK4 step, s.
    pub integration: Integration,
    /// Realisations of an irregular sea (1 in a regular wave).
    pub realisations: usize,
}

/// Statistics of one run, or pooled over runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Statistics {
    /// Mean roll over the statistics window, rad (non-zero with a steady wind).
    pub mean_phi_rad: f64,
    /// Standard deviation of roll about its mean over the window, rad.
    pub sigma_phi_rad: f64,
    /// Standard deviation of roll rate about its mean over the window, rad/s.
    pub sigma_phi_rate_rad_s: f64,
    /// Largest |roll| of the whole run, start included, rad.
    pub max_abs_phi_rad: f64,
    /// Mean period between zero up-crossings of roll about its mean in the window, s
    /// (`None`: fewer than two up-crossings).
    pub zero_crossing_period_s: Option<f64>,
    /// Time of capsize, s (`None`: survived the duration). Pooled: the earliest.
    pub capsize_time_s: Option<f64>,
    /// Samples (RK4 steps) in the window.
    pub samples: usize,
}

/// One simulated run.
#[derive(Debug, Clone)]
pub struct Run {
    /// Realisation number (1-based) in an irregular sea, `None` in a regular wave.
    pub realisation: Option<usize>,
    /// Start (phi0, phi0') at t = 0, rad and rad/s.
    pub start: [f64; 2],
    /// The roll moment driving it.
    pub moment: Vec<MomentComponent>,
    /// The trajectory.
    pub trajectory: Trajectory,
    /// Its statistics.
    pub statistics: Statistics,
}

/// Everything `simulate` computes.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The runs, in realisation order.
    pub runs: Vec<Run>,
    /// Statistics pooled over the runs.
    pub pooled: Statistics,
    /// The linear prediction for the same wave.
    pub prediction: Prediction,
    /// Start of the statistics window (end of the transient), s.
    pub transient: f64,
    /// The irregular sea, if any.
    pub sea: Option<Sea>,
    /// Capsize angles (windward phi_low < 0, leeward phi_v), rad.
    pub capsize_angles: [f64; 2],
}

/// Simulate the real ship of `model` (regular waves unless `sea` is given).
pub fn run(model: &RollModel, sea: Option<&Sea>, s: &Settings) -> Result<Simulation> {
    if !(s.height.is_finite() && s.height >= 0.0) {
        return Err(input_err!(
            "`--height` must be a finite wave height >= 0 m; found {}",
            s.height
        ));
    }
    if !s.start.iter().all(|v| v.is_finite()) {
        return Err(input_err!(
            "`--initial` must be finite; found {:?}",
            s.start
        ));
    }
    let n = match sea {
        Some(_) if s.realisations == 0 => {
            return Err(input_err!("`--realisations` must be at least 1; found 0"));
        }
        Some(_) => s.realisations,
        None => 1,
    };
    let (eq, moments): (_, Vec<(Option<usize>, Vec<MomentComponent>)>) = match sea {
        None => {
            let eq = model.equation(Which::Real, s.height)?;
            let m = vec![MomentComponent::regular(&eq)];
            (eq, vec![(None, m)])
        }
        Some(sea) => (
            sea.equation(model, Which::Real, s.height),
            (0..n)
                .map(|j| (Some(j + 1), sea.moment(model, s.height, j)))
                .collect(),
        ),
    };
    let transient = stochastic::transient(model, s.integration.duration);
    // Each run owns its slot; the pooled numbers are combined below in realisation order.
    let runs: Vec<Run> = moments
        .into_par_iter()
        .map(|(realisation, moment)| {
            let trajectory =
                basin::simulate_driven(&eq, &moment, s.start[0], s.start[1], &s.integration)?;
            let statistics = statistics_of(&[(&trajectory, s.start)], transient);
            Ok(Run {
                realisation,
                start: s.start,
                moment,
                trajectory,
                statistics,
            })
        })
        .collect::<Result<_>>()?;
    let all: Vec<(&Trajectory, [f64; 2])> = runs.iter().map(|r| (&r.trajectory, s.start)).collect();
    let pooled = statistics_of(&all, transient);
    let prediction = match sea {
        Some(sea) => sea.prediction(model, Which::Real, s.height),
        None => {
            let (roll, phi_v) = seaway::linear_roll(model, Which::Real);
            linear::harmonic(&roll, eq.m0, eq.omega, phi_v)
        }
    };
    let capsize_angles = runs
        .first()
        .map_or([-eq.phi_v, eq.phi_v], |r| r.trajectory.capsize_range);
    Ok(Simulation {
        runs,
        pooled,
        prediction,
        transient,
        sea: sea.cloned(),
        capsize_angles,
    })
}

/// The states of `t` at times >= `t0` before the capsize step (state k is at (k + 1) dt).
fn window_of(t: &Trajectory, t0: f64) -> &[[f64; 2]] {
    let first = ((t0 / t.dt).ceil() as usize).saturating_sub(1);
    let end = t.capsize_step.map_or(t.states.len(), |c| c - 1);
    &t.states[first.min(end)..end]
}

/// Pooled statistics of the trajectories `runs` (each with its start) after `t0` seconds.
fn statistics_of(runs: &[(&Trajectory, [f64; 2])], t0: f64) -> Statistics {
    let mut samples = 0usize;
    let (mut sum_x, mut sum_v) = (0.0, 0.0);
    for (t, _) in runs {
        for s in window_of(t, t0) {
            sum_x += s[0];
            sum_v += s[1];
        }
        samples += window_of(t, t0).len();
    }
    let (mean_x, mean_v) = if samples > 0 {
        (sum_x / samples as f64, sum_v / samples as f64)
    } else {
        (f64::NAN, f64::NAN)
    };
    // Two passes about the pooled mean, summed in a fixed order.
    let (mut ssx, mut ssv) = (0.0, 0.0);
    let (mut crossings, mut span) = (0usize, 0.0);
    for (t, _) in runs {
        let w = window_of(t, t0);
        let mut first_up: Option<usize> = None;
        let mut last_up = 0usize;
        let mut ups = 0usize;
        for (i, s) in w.iter().enumerate() {
            let (dx, dv) = (s[0] - mean_x, s[1] - mean_v);
            ssx += dx * dx;
            ssv += dv * dv;
            if i > 0 && w[i - 1][0] < mean_x && s[0] >= mean_x {
                ups += 1;
                first_up.get_or_insert(i);
                last_up = i;
            }
        }
        if let Some(f) = first_up.filter(|_| ups >= 2) {
            crossings += ups - 1;
            span += (last_up - f) as f64 * t.dt;
        }
    }
    let max_abs = runs.iter().fold(0.0f64, |m, (t, start)| {
        t.states
            .iter()
            .fold(m.max(start[0].abs()), |m, s| m.max(s[0].abs()))
    });
    let capsize = runs
        .iter()
        .filter_map(|(t, _)| t.capsize_time())
        .fold(None, |m: Option<f64>, c| Some(m.map_or(c, |m| m.min(c))));
    let var = |ss: f64| {
        if samples > 1 {
            (ss / samples as f64).sqrt()
        } else {
            f64::NAN
        }
    };
    Statistics {
        mean_phi_rad: mean_x,
        sigma_phi_rad: var(ssx),
        sigma_phi_rate_rad_s: var(ssv),
        max_abs_phi_rad: max_abs,
        zero_crossing_period_s: (crossings > 0).then(|| span / crossings as f64),
        capsize_time_s: capsize,
        samples,
    }
}

/// `roll.csv`: one row per time step (the start at t = 0 first), per run the roll angle, the
/// roll rate and the roll moment, empty after a capsize.
pub fn to_csv(sim: &Simulation) -> String {
    use crate::numbers::csv;
    let mut out = String::from("time_s");
    let suffix = |r: &Run| r.realisation.map_or(String::new(), |j| format!("_r{j}"));
    for r in &sim.runs {
        let sfx = suffix(r);
        out.push_str(&format!(
            ",roll_rad{sfx},roll_rate_rad_s{sfx},roll_moment_n_m{sfx}"
        ));
    }
    out.push('\n');
    let Some(first) = sim.runs.first() else {
        return out;
    };
    let (dt, n) = (first.trajectory.dt, first.trajectory.n_steps);
    for k in 0..=n {
        let t = k as f64 * dt;
        out.push_str(&csv(t));
        for r in &sim.runs {
            let state = match k {
                0 => Some(r.start),
                _ => r.trajectory.states.get(k - 1).copied(),
            };
            match state {
                Some([x, v]) => {
                    let m = moment_at(&r.moment, t);
                    out.push_str(&format!(",{},{},{}", csv(x), csv(v), csv(m)));
                }
                None => out.push_str(",,,"),
            }
        }
        out.push('\n');
    }
    out
}

/// The wave roll moment sum_j a_j cos(w_j t + e_j) at time `t`, N m (the wind's steady moment
/// not included).
pub fn moment_at(moment: &[MomentComponent], t: f64) -> f64 {
    moment.iter().fold(0.0, |acc, m| {
        acc + m.amplitude * (m.omega * t + m.phase).cos()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basin::{CellCentres, Grid};
    use crate::monitor::Silent;
    use crate::ship::Ship;

    /// The 45 m coaster with `extra` appended to its text before `[waves]` and `waves` as its
    /// `[waves]` table.
    fn coaster(extra: &str, waves: &str) -> (Ship, RollModel) {
        crate::roll::fixtures::coaster45(&format!("{extra}\n"), waves)
    }

    fn settings(height: f64, start: [f64; 2], duration: f64, realisations: usize) -> Settings {
        Settings {
            height,
            start,
            integration: Integration { duration, dt: 0.05 },
            realisations,
        }
    }

    #[test]
    fn trajectories_from_cell_centres_capsize_as_their_basin_cells() {
        // Hs = 3 m erodes the coaster's basin in 150 s: some centres capsize, some do not, and
        // every one must do so at the basin cell's step (the same kernel, exact to the bit).
        let grid = Grid {
            n_phi: 14,
            n_rate: 12,
            phi_range: [-1.3, 1.3],
            rate_range: [-0.9, 0.9],
        };
        for waves in ["", "spectrum = \"jonswap\"\ncomponents = 60\nseed = 3"] {
            let (ship, model) = coaster("", waves);
            let sea = ship
                .waves
                .spectrum
                .is_irregular()
                .then(|| Sea::new(&ship, &model, 3.0).unwrap());
            let h = if sea.is_some() { 3.0 } else { 1.2 };
            let s = settings(h, [0.0, 0.0], 150.0, 2);
            let sim = run(&model, sea.as_ref(), &s).unwrap();
            let eq = match &sea {
                Some(sea) => sea.equation(&model, Which::Real, h),
                None => model.equation(Which::Real, h).unwrap(),
            };
            let r = &sim.runs[0];
            let b = basin::compute_driven(
                &eq,
                &r.moment,
                &grid,
                &s.integration,
                &basin::Options::default(),
                &Silent,
            )
            .unwrap();
            assert!(b.safe_cells > 0 && b.safe_cells < b.safe.len(), "{waves}");
            let centres = CellCentres::new(&grid);
            for id in 0..b.safe.len() {
                let (x, v) = centres.centre(id);
                let t = basin::simulate_driven(&eq, &r.moment, x, v, &s.integration).unwrap();
                let time = t.capsize_time().unwrap_or(f64::INFINITY);
                assert_eq!(time.to_bits(), b.capsize_time[id].to_bits(), "cell {id}");
                assert_eq!(centres.cell_of(grid.n_rate, x, v), Some(id));
            }
            // The study itself, started at one capsizing centre, reports the cell's time.
            let id = (0..b.safe.len()).find(|&i| !b.safe[i]).unwrap();
            let (x, v) = centres.centre(id);
            let one = run(&model, sea.as_ref(), &Settings { start: [x, v], ..s }).unwrap();
            assert_eq!(
                one.runs[0].trajectory.capsize_time(),
                Some(b.capsize_time[id])
            );
        }
    }

    #[test]
    fn simulated_sigma_of_a_nearly_linear_ship_converges_to_the_spectral_integral() {
        // Linear damping only (measured zeta = 0.08, B2 = 0) and Hs = 0.5 m: the roll stays at a
        // few degrees, where the GZ curve's cubic term changes the stiffness by < 0.5 %, so the
        // linear spectral integral is the exact variance of the simulated process (random
        // frequencies inside the bins make the component sum unbiased). The estimator's standard
        // error is taken from the spread of the 24 realisations' variances; the mean must lie
        // within 3 standard errors plus 1 % (cut-off 0.2 %, stiffness 1 %) of the integral, and
        // the standard error must itself be below 4 % for the test to be able to fail.
        let (ship, model) = coaster(
            "[roll]\ndamping_ratio = 0.08",
            "spectrum = \"jonswap\"\ncomponents = 120\nseed = 11",
        );
        assert_eq!(model.damping.b2.value, 0.0);
        let sea = Sea::new(&ship, &model, 0.5).unwrap();
        let sim = run(&model, Some(&sea), &settings(0.5, [0.0, 0.0], 1000.0, 24)).unwrap();
        assert!(sim.runs.iter().all(|r| r.trajectory.capsize_step.is_none()));
        let var: Vec<f64> = sim
            .runs
            .iter()
            .map(|r| r.statistics.sigma_phi_rad.powi(2))
            .collect();
        let n = var.len() as f64;
        let mean = var.iter().sum::<f64>() / n;
        let sd = (var.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let se = sd / n.sqrt();
        let target = sim.prediction.sigma_phi.powi(2);
        assert!(se / target < 0.04, "standard error {}", se / target);
        assert!(
            (mean - target).abs() < 3.0 * se + 0.01 * target,
            "simulated {mean:e}, spectral {target:e}, se {se:e}"
        );
        // Roll rate the same way, and the pooled sigma (one long record) agrees too.
        let var_rate: Vec<f64> = sim
            .runs
            .iter()
            .map(|r| r.statistics.sigma_phi_rate_rad_s.powi(2))
            .collect();
        let mean_rate = var_rate.iter().sum::<f64>() / n;
        let sd_rate = (var_rate
            .iter()
            .map(|v| (v - mean_rate).powi(2))
            .sum::<f64>()
            / (n - 1.0))
            .sqrt();
        let target_rate = sim.prediction.sigma_rate.powi(2);
        assert!(
            (mean_rate - target_rate).abs() < 3.0 * sd_rate / n.sqrt() + 0.01 * target_rate,
            "simulated {mean_rate:e}, spectral {target_rate:e}"
        );
        assert!((sim.pooled.sigma_phi_rad.powi(2) / mean - 1.0).abs() < 0.01);
        // The zero-crossing period of the record, against 2 pi sigma / sigma' of the integral.
        let tz = sim.pooled.zero_crossing_period_s.unwrap();
        assert!(
            (tz / sim.prediction.zero_crossing_period - 1.0).abs() < 0.05,
            "{tz}"
        );
    }

    #[test]
    fn regular_wave_settles_on_the_harmonic_response() {
        // Linear damping, H = 0.1 m at resonance: after the transient the roll is the steady
        // harmonic of amplitude M0 / (B1 omega) to within the GZ cubic (< 0.5 %) and the
        // sampling of a sinusoid on the RK4 grid (< 0.5 %): tolerance 1 %.
        let (_, model) = coaster("[roll]\ndamping_ratio = 0.08", "");
        let sim = run(&model, None, &settings(0.1, [0.0, 0.0], 400.0, 1)).unwrap();
        let p = &sim.pooled;
        assert!((p.sigma_phi_rad / sim.prediction.sigma_phi - 1.0).abs() < 0.01);
        assert!((p.sigma_phi_rate_rad_s / sim.prediction.sigma_rate - 1.0).abs() < 0.01);
        let period = model.excitation.wave_period.value;
        assert!((p.zero_crossing_period_s.unwrap() / period - 1.0).abs() < 1e-3);
        assert_eq!(p.capsize_time_s, None);
    }

    #[test]
    fn realisations_do_not_depend_on_threads() {
        let (ship, model) = coaster("", "spectrum = \"jonswap\"\ncomponents = 40\nseed = 5");
        let sea = Sea::new(&ship, &model, 2.5).unwrap();
        let s = settings(2.5, [0.3, 0.1], 200.0, 4);
        let bits = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let sim = pool.install(|| run(&model, Some(&sea), &s).unwrap());
            let mut b: Vec<u64> = sim
                .runs
                .iter()
                .flat_map(|r| r.trajectory.states.iter().flatten().map(|v| v.to_bits()))
                .collect();
            let p = sim.pooled;
            b.extend(
                [p.sigma_phi_rad, p.sigma_phi_rate_rad_s, p.max_abs_phi_rad].map(f64::to_bits),
            );
            (b, to_csv(&sim))
        };
        let one = bits(1);
        assert_eq!(one, bits(2));
        // Four realisations, three columns each, one row per step plus the start.
        let header = one.1.lines().next().unwrap();
        assert_eq!(header.split(',').count(), 1 + 4 * 3);
        assert!(header.starts_with("time_s,roll_rad_r1,roll_rate_rad_s_r1,roll_moment_n_m_r1"));
        assert_eq!(one.1.lines().count(), 1 + 4001);
    }
}
