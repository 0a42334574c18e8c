//! The forcing of a basin as the RK4 stages read it, and the time grid it lives on.
//!
//! The stages of step s need the forcing at t = s dt, s dt + dt/2 and (s + 1) dt, so the table
//! holds (dt/2) M(t) / I at every half step t = j dt / 2. Periodic forcing is tabulated for one
//! period only: with dt = T / N (docs/method.md, "Time step of forced basins") every period then
//! reads the same values, so each period is the same floating-point map, which is what makes the
//! certified early exit of [`super::trap`] exact. Aperiodic forcing (an irregular sea) is a
//! table over the whole run.

use rayon::prelude::*;
use std::f64::consts::PI;

/// Steps between compactions of a tile, "all lanes done" checks and calm-water exit tests, and
/// the longest window of this table one read asks for ([`ForcingTable::window`]). Capsize is still tested (and the lane frozen) after every step; the round length only bounds
/// how long a dead lane idles before it is dropped. Results do not depend on it except through
/// the calm exit schedule, which both kernels share.
pub const ROUND: usize = 32;

/// Steps, step and forcing period of one basin's integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    /// The RK4 step actually used, s.
    pub dt: f64,
    /// Number of RK4 steps.
    pub n_steps: usize,
    /// Steps per forcing period when the forcing is periodic with a period of whole steps.
    pub period_steps: Option<usize>,
}

impl TimeGrid {
    /// The time grid of a run of `duration` s with steps of at most `dt_max` s under forcing of
    /// angular frequency `omega` (rad/s; `None` or 0: steady or no forcing).
    ///
    /// Regular waves: dt = T / N, N = ceil(T / dt_max), T = 2 pi / omega, so a period is a whole
    /// number of steps. Steady forcing (calm water, a constant moment) keeps dt_max and is
    /// periodic with a period of one step. A forcing period longer than the run is treated as
    /// aperiodic, at dt_max: no period would ever repeat. Returns None when the run does not
    /// give between 1 and `max_steps` steps.
    pub fn new(duration: f64, dt_max: f64, omega: Option<f64>, max_steps: f64) -> Option<TimeGrid> {
        let steps_of = |dt: f64| {
            let n = (duration / dt).round();
            (1.0..=max_steps).contains(&n).then_some(n as usize)
        };
        let n_max = steps_of(dt_max)?;
        let Some(omega) = omega.filter(|&w| w > 0.0) else {
            return Some(TimeGrid {
                dt: dt_max,
                n_steps: n_max,
                period_steps: Some(1),
            });
        };
        let period = 2.0 * PI / omega;
        let n_period = (period / dt_max).ceil();
        if !(n_period.is_finite() && n_period <= n_max as f64) {
            return Some(TimeGrid {
                dt: dt_max,
                n_steps: n_max,
                period_steps: None,
            });
        }
        let dt = period / n_period;
        Some(TimeGrid {
            dt,
            n_steps: steps_of(dt)?,
            period_steps: Some(n_period as usize),
        })
    }
}

/// (dt/2) M(t) / I at the half steps t = j dt / 2, as the RK4 stages read it.
#[derive(Debug, Clone)]
pub struct ForcingTable {
    /// Periodic: the 2 N values of one period, then the first 2 [`ROUND`] + 1 again, so that the
    /// values of any [`ROUND`] consecutive steps are one slice. Aperiodic: 2 n_steps + 1 values.
    values: Vec<f64>,
    /// Steps per period (None: aperiodic, the table covers the whole run).
    period_steps: Option<usize>,
}

impl ForcingTable {
    /// A periodic table of `period_steps` steps; `value(j)` is the forcing at half step
    /// j = 0 .. 2 period_steps.
    pub fn periodic(period_steps: usize, value: impl Fn(usize) -> f64) -> ForcingTable {
        assert!(period_steps > 0, "a period of at least one step");
        let one: Vec<f64> = (0..2 * period_steps).map(value).collect();
        let values = (0..2 * period_steps + 2 * ROUND + 1)
            .map(|j| one[j % one.len()])
            .collect();
        ForcingTable {
            values,
            period_steps: Some(period_steps),
        }
    }

    /// An aperiodic table over `n_steps` steps; `value(j)` is the forcing at half step
    /// j = 0 ..= 2 n_steps. The values are independent of each other, so they are computed on
    /// the rayon pool (an irregular sea sums hundreds of harmonics per value: serial, that
    /// was most of an irregular-sea basin); each is the same number on any thread.
    pub fn aperiodic(n_steps: usize, value: impl Fn(usize) -> f64 + Sync + Send) -> ForcingTable {
        ForcingTable {
            values: (0..=2 * n_steps).into_par_iter().map(value).collect(),
            period_steps: None,
        }
    }

    /// The harmonic forcing (dt/2) (m0 / I) cos(omega t) of a time grid, phase 0 at t = 0
    /// (docs/method.md, "Roll equation"), on top of the steady (dt/2) (W lw1 / I) of a beam
    /// wind (`scaled_steady`, docs/method.md "Weather criterion"); steady (omega = 0) or zero
    /// forcing included. A zero steady term leaves every value bit for bit as without it.
    pub fn harmonic(
        scaled_m0: f64,
        omega: f64,
        scaled_steady: f64,
        time: &TimeGrid,
    ) -> ForcingTable {
        let dt = time.dt;
        let value = |j: usize| {
            let wave = scaled_m0 * (omega * (0.5 * dt * j as f64)).cos();
            if scaled_steady == 0.0 {
                wave
            } else {
                wave + scaled_steady
            }
        };
        match time.period_steps {
            Some(n) => ForcingTable::periodic(n, value),
            None => ForcingTable::aperiodic(time.n_steps, value),
        }
    }

    /// Values held (half steps of one period and the wrap-around, or of the whole run).
    pub fn values_held(&self) -> usize {
        self.values.len()
    }

    /// Steps per period, if periodic.
    pub fn period_steps(&self) -> Option<usize> {
        self.period_steps
    }

    /// The 2 (s1 - s0) + 1 half-step values of steps s0 .. s1, s1 - s0 <= [`ROUND`].
    #[inline(always)]
    pub fn window(&self, s0: usize, s1: usize) -> &[f64] {
        debug_assert!(s0 <= s1 && s1 - s0 <= ROUND);
        let start = match self.period_steps {
            Some(n) => 2 * (s0 % n),
            None => 2 * s0,
        };
        &self.values[start..=start + 2 * (s1 - s0)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periodic_step_divides_the_period() {
        // The canonical case: T = 2 pi / 0.5254 = 11.95886 s, dt_max 0.1 => N = 120,
        // dt = 0.0996572 s, 2000 s => 20069 steps.
        let t = TimeGrid::new(2000.0, 0.1, Some(0.5254), 1e7).unwrap();
        assert_eq!(t.period_steps, Some(120));
        assert!((t.dt - 2.0 * PI / 0.5254 / 120.0).abs() < 1e-15);
        assert!(t.dt <= 0.1);
        assert_eq!(t.n_steps, 20069);
        // Calm water keeps dt_max; a period longer than the run is aperiodic at dt_max.
        let calm = TimeGrid::new(2000.0, 0.1, None, 1e7).unwrap();
        assert_eq!(
            (calm.dt, calm.n_steps, calm.period_steps),
            (0.1, 20000, Some(1))
        );
        let slow = TimeGrid::new(10.0, 0.1, Some(0.1), 1e7).unwrap();
        assert_eq!((slow.dt, slow.n_steps, slow.period_steps), (0.1, 100, None));
        assert!(TimeGrid::new(10.0, 1e-7, None, 1e7).is_none());
    }

    #[test]
    fn every_period_reads_the_same_values() {
        let time = TimeGrid::new(100.0, 0.1, Some(0.7), 1e7).unwrap();
        let n = time.period_steps.unwrap();
        let f = ForcingTable::harmonic(0.3, 0.7, 0.0, &time);
        for s0 in [0, 5, n - 3, n - 1] {
            let a = f.window(s0, s0 + ROUND);
            let b = f.window(s0 + 7 * n, s0 + 7 * n + ROUND);
            assert_eq!(a, b);
            // Step s0 starts at half step 2 s0 of the period: 0.3 cos(0.7 (s0 dt)).
            let t = (s0 % n) as f64 * time.dt;
            assert!((a[0] - 0.3 * (0.7 * t).cos()).abs() < 1e-15);
        }
        // The end of the last step of a period is the start of the next: cos(0) exactly.
        assert_eq!(f.window(n - 1, n)[2], 0.3);
        let ap = ForcingTable::aperiodic(10, |j| j as f64);
        assert_eq!(ap.window(3, 5), &[6.0, 7.0, 8.0, 9.0, 10.0]);
    }
}
