//! The per-basin constants of the roll equation ([`Prepared`]: coefficients over the inertia,
//! the forcing table, the early exits) and the one RK4 step that the kernels, the enclosures and
//! the trap certification all follow, operation for operation.

use super::forcing::{ForcingTable, ROUND, TimeGrid};
use super::region::Traps;

/// Smallest relative margin below the separatrix energy for the calm-water exit.
///
/// RK4 does not conserve energy exactly: along a nonlinear orbit its discrete energy wobbles,
/// and can rise above an earlier value by a relative amount of order theta^4 / 500, theta =
/// omega_max dt, with omega_max^2 = max |W GZ'(phi) / I| over |phi| <= phi_v (measured in the
/// tests on the cubic and the IMO 9-degree curve, on orbits within 1e-4 of the separatrix).
/// The margin used is the larger of this floor and theta^4 / 10 ([`calm_margin`]), at least 20
/// times that rise. It costs almost nothing: a damped cell's energy falls like exp(-b1 t / I),
/// so it crosses the extra 0.1 % within a fraction of a second of simulated time; undamped, only
/// cells within the margin of the separatrix energy are integrated to the end.
pub const CALM_MARGIN: f64 = 1e-3;

/// omega_max^2 = max |d(accel)/dphi| = max |sum k c_k phi^(k-1)| over 0 <= phi <= phi_v (the
/// fastest local time scale of the restoring term), on a fine sampling.
pub fn max_stiffness(coef: &[f64], phi_v: f64) -> f64 {
    const SAMPLES: usize = 2000;
    (0..=SAMPLES)
        .map(|i| {
            let x = phi_v * i as f64 / SAMPLES as f64;
            let p = x * x;
            let mut d = 0.0;
            for (j, c) in coef.iter().enumerate().rev() {
                d = d * p + (2 * j + 1) as f64 * c;
            }
            d.abs()
        })
        .fold(0.0, f64::max)
}

/// The relative calm-exit margin for restoring coefficients `coef` (W c_k / I), capsize angle
/// `phi_v` and step `dt`: max([`CALM_MARGIN`], theta^4 / 10), theta = omega_max dt. A margin
/// >= 1 switches the exit off (the step is too coarse for the energy argument).
pub fn calm_margin(coef: &[f64], phi_v: f64, dt: f64) -> f64 {
    let theta = max_stiffness(coef, phi_v).sqrt() * dt;
    CALM_MARGIN.max(theta.powi(4) / 10.0)
}

/// Coefficients of the acceleration, scaled by a time step (see [`Prepared::half`]).
#[derive(Debug, Clone)]
pub(crate) struct Terms {
    /// scale W c_k / I, k = 1, 3, 5, ...
    pub coef: Vec<f64>,
    /// scale B1 / I.
    pub b1: f64,
    /// scale B2 / I.
    pub b2: f64,
    /// scale B3 / I (0: the cubic term is left out of the arithmetic, see [`Prepared::cubic`]).
    pub b3: f64,
}

impl Terms {
    fn new(eq: &super::Equation, scale: f64) -> Terms {
        let si = scale / eq.inertia;
        Terms {
            coef: eq
                .gz
                .coefficients
                .iter()
                .map(|c| si * eq.weight * c)
                .collect(),
            b1: si * eq.b1,
            b2: si * eq.b2,
            b3: si * eq.b3,
        }
    }
}

/// Per-basin constants of the roll equation divided by the inertia, and the forcing table.
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    /// W c_k / I for k = 1, 3, 5, ... (restoring acceleration per power of phi).
    pub coef: Vec<f64>,
    /// W c_k / (I (k + 1)): the potential energy per unit inertia in powers of phi^2.
    pub pot: Vec<f64>,
    /// The restoring, linear and quadratic damping terms divided by I and multiplied by dt/2
    /// (`half`) or dt (`full`): the RK4 stages then produce velocity increments directly, which
    /// saves one multiplication per stage and lane.
    pub half: Terms,
    pub full: Terms,
    /// Whether the equation has a cubic damping term (B3 != 0). Without one the kernels run the
    /// linear-plus-quadratic acceleration, operation for operation the same as before B3
    /// existed, so their results are bit-identical to it.
    pub cubic: bool,
    /// Capsize angle to leeward (phi_v), rad: a cell capsizes when phi > phi_v.
    pub phi_v: f64,
    /// Capsize angle to windward, rad (negative): a cell capsizes when phi < phi_low. It is
    /// -phi_v without a steady heeling moment; with one, the windward unstable equilibrium
    /// W GZ(phi) = W lw1 beyond -phi_v, since between the two the wind pushes the ship back.
    pub phi_low: f64,
    /// Steady heeling moment per unit inertia, W lw1 / I (1/s^2); the calm exit subtracts its
    /// work from the energy.
    pub tilt: f64,
    /// Upper roll angle of the calm exit's potential well (+inf without a heeling moment).
    pub calm_upper: f64,
    /// (dt/2) M(t) / I at the half steps (one period when periodic).
    pub forcing: ForcingTable,
    /// Number of RK4 steps.
    pub n_steps: usize,
    /// dt, dt / 2, dt / 6.
    pub h: f64,
    pub h2: f64,
    pub h6: f64,
    /// 1/3, weighting the velocity increments (dt/6 (k1 + 2 k2 + 2 k3 + k4) in dt/2 units).
    pub third: f64,
    /// Energy per unit inertia below which a calm-water cell can never capsize (None: no exit).
    pub calm_limit: Option<f64>,
    /// Certified trapping regions of a forced basin, tested at every strobe (None: no exit).
    pub traps: Option<Traps>,
    /// The restoring coefficients at every half step when the lever changes with the passing
    /// wave (`Equation::wave_gz`; None: `half.coef` and `full.coef` at every stage).
    pub restoring: Option<RestoringTable>,
}

/// The restoring coefficients W (c_k + d_k(omega t)) / I of a lever that changes with the
/// passing wave ([`super::Equation::wave_gz`]), scaled like [`Terms`] and tabulated at the half
/// steps the RK4 stages read: one encounter period when the time grid is periodic (dt = T / N,
/// so every period reads the same values and stays one floating-point map), else the whole run.
#[derive(Debug, Clone)]
pub(crate) struct RestoringTable {
    /// Coefficients per half step (the longer of the calm and the wave polynomial).
    pub nc: usize,
    /// Steps per period (None: the table covers the whole run).
    period_steps: Option<usize>,
    /// (dt/2) W (c_k + d_k) / I at half steps j = 0 ..= 2 N, `nc` each; in a periodic table
    /// the last (j = 2 N) is the first again.
    half: Vec<f64>,
    /// dt W (c_k + d_k) / I at the step midpoints j = 2 s + 1, s = 0 .. N - 1.
    full: Vec<f64>,
}

impl RestoringTable {
    /// The table of `eq` on `time`, or None when the lever does not change with time.
    fn new(eq: &super::Equation, time: &TimeGrid) -> Option<RestoringTable> {
        let wave = eq.wave_gz.as_ref()?;
        let calm = &eq.gz.coefficients;
        let (n, periodic) = match time.period_steps {
            Some(n) => (n, true),
            None => (time.n_steps, false),
        };
        let nc = wave
            .samples
            .iter()
            .map(Vec::len)
            .chain([calm.len()])
            .max()
            .unwrap_or(0);
        let dt = time.dt;
        let (sh, sf) = (0.5 * dt / eq.inertia, dt / eq.inertia);
        // W (c_k + d_k) at half step j, scaled by `si` as Terms::new scales the calm lever.
        let lever = |j: usize| -> Vec<f64> {
            let d = wave.at(eq.omega * (0.5 * dt * j as f64));
            (0..nc)
                .map(|k| calm.get(k).copied().unwrap_or(0.0) + d.get(k).copied().unwrap_or(0.0))
                .collect()
        };
        let mut half = Vec::with_capacity((2 * n + 1) * nc);
        let mut full = Vec::with_capacity(n * nc);
        for j in 0..2 * n {
            let c = lever(j);
            half.extend(c.iter().map(|c| sh * eq.weight * c));
            if j % 2 == 1 {
                full.extend(c.iter().map(|c| sf * eq.weight * c));
            }
        }
        if periodic {
            half.extend_from_within(0..nc);
        } else {
            let c = lever(2 * n);
            half.extend(c.iter().map(|c| sh * eq.weight * c));
        }
        Some(RestoringTable {
            nc,
            period_steps: periodic.then_some(n),
            half,
            full,
        })
    }

    /// The coefficients of the four RK4 stages of step `s`: (dt/2)-scaled at its start and
    /// midpoint, dt-scaled at its midpoint, (dt/2)-scaled at its end.
    #[inline(always)]
    pub fn stage(&self, s: usize) -> [&[f64]; 4] {
        let p = match self.period_steps {
            Some(n) => s % n,
            None => s,
        };
        let nc = self.nc;
        let at = |j: usize| &self.half[j * nc..(j + 1) * nc];
        [
            at(2 * p),
            at(2 * p + 1),
            &self.full[p * nc..(p + 1) * nc],
            at(2 * p + 2),
        ]
    }
}

impl Prepared {
    /// Tabulate everything that is shared by all cells of a basin.
    pub fn new(eq: &super::Equation, time: &TimeGrid, calm_exit: bool) -> Prepared {
        let (dt, n_steps) = (time.dt, time.n_steps);
        let inv = 1.0 / eq.inertia;
        let wi = eq.weight * inv;
        let coef: Vec<f64> = eq.gz.coefficients.iter().map(|c| wi * c).collect();
        let pot: Vec<f64> = coef
            .iter()
            .enumerate()
            .map(|(i, c)| c / (2 * i + 2) as f64)
            .collect();
        let tilt = eq.heel_moment * inv;
        let forcing =
            ForcingTable::harmonic(0.5 * dt * eq.m0 * inv, eq.omega, 0.5 * dt * tilt, time);
        let windward = if tilt == 0.0 {
            -eq.phi_v
        } else {
            -restoring_root(&coef, -tilt, eq.phi_v).unwrap_or(eq.phi_v)
        };
        // A flooding angle below the vanishing angles ends the safe range on both sides; every
        // exit below (energy well, trapping regions) is then bounded by it as well.
        let cap = eq.flooding_angle.unwrap_or(f64::INFINITY);
        let phi_v = eq.phi_v.min(cap);
        let phi_low = windward.max(-cap);
        let mut prepared = Prepared {
            coef,
            pot,
            half: Terms::new(eq, 0.5 * dt),
            full: Terms::new(eq, dt),
            cubic: eq.b3 != 0.0,
            phi_v,
            phi_low,
            tilt,
            calm_upper: f64::INFINITY,
            forcing,
            n_steps,
            h: dt,
            h2: 0.5 * dt,
            h6: dt / 6.0,
            third: 1.0 / 3.0,
            calm_limit: None,
            traps: None,
            restoring: RestoringTable::new(eq, time),
        };
        // docs/method.md section 6: unforced, non-negative damping => dE/dt =
        // -(b1 + b2|v| + b3 v^2) v^2 <= 0 (each of b1, b2, b3 >= 0 makes its term non-positive
        // for every v), so a cell inside |phi| < phi_v with E < P(phi_v) can never reach
        // |phi| = phi_v.
        // A lever that changes with time pumps energy in (parametric excitation): no calm exit.
        let dissipative =
            eq.b1 >= 0.0 && eq.b2 >= 0.0 && eq.b3 >= 0.0 && prepared.restoring.is_none();
        if calm_exit && eq.m0 == 0.0 && dissipative && tilt == 0.0 {
            let barrier = prepared.potential(phi_v);
            let margin = calm_margin(&prepared.coef, eq.phi_v, dt);
            if barrier > 0.0 && barrier.is_finite() && margin < 1.0 {
                prepared.calm_limit = Some(barrier * (1.0 - margin));
            }
        }
        // With a steady heeling moment the energy E = v^2/2 + P(phi) - tilt phi still never rises,
        // but the well is tilted: its bottom is the wind heel phi0 (restoring = tilt), its rim the
        // lower of the leeward unstable equilibrium phic (the next restoring = tilt, falling) and
        // the windward capsize angle phi_low (E is falling in phi all the way from phi_low to
        // phi0, since the restoring stays below tilt there). A cell between phi_low and phic with
        // E below the rim can never leave the well.
        if calm_exit && eq.m0 == 0.0 && dissipative && tilt > 0.0 {
            let c = &prepared.coef;
            let rest = |x: f64| x * c.iter().rev().fold(0.0, |g, &ck| g * x * x + ck);
            let bottom = first_crossing(&rest, tilt, 0.0, eq.phi_v, true);
            let rim = bottom
                .and_then(|b| first_crossing(&rest, tilt, b + 1e-9, eq.phi_v, false))
                .map(|r| r.min(phi_v));
            if let (Some(bottom), Some(upper)) = (bottom, rim)
                && bottom < upper
            {
                let well = |x: f64| prepared.potential(x) - tilt * x;
                let floor = well(bottom);
                let barrier = well(upper).min(well(phi_low));
                let margin = calm_margin(c, eq.phi_v.max(-phi_low), dt);
                if barrier > floor && barrier.is_finite() && margin < 1.0 {
                    prepared.calm_limit = Some(floor + (barrier - floor) * (1.0 - margin));
                    prepared.calm_upper = upper;
                }
            }
        }
        prepared
    }

    /// Whether `self` and `other` are the same equation on the same time grid but for the
    /// values of their wave forcing: every constant the kernels read (compared bit for bit, so
    /// that -0 and 0 or two NaNs are never taken for one another), no trapping regions, and
    /// forcing tables of the same shape. Under that condition a lane that reads `other`'s
    /// forcing with `self`'s constants runs `other`'s arithmetic exactly
    /// ([`super::kernel::lanes_batch`]).
    pub(crate) fn same_but_forcing(&self, other: &Prepared) -> bool {
        let same = |a: &[f64], b: &[f64]| bits(a).eq(bits(b));
        let terms = |a: &Terms, b: &Terms| {
            same(&a.coef, &b.coef) && same(&[a.b1, a.b2, a.b3], &[b.b1, b.b2, b.b3])
        };
        let restoring = match (&self.restoring, &other.restoring) {
            (None, None) => true,
            (Some(a), Some(b)) => {
                a.nc == b.nc
                    && a.period_steps == b.period_steps
                    && same(&a.half, &b.half)
                    && same(&a.full, &b.full)
            }
            _ => false,
        };
        let scalars = |k: &Prepared| {
            [
                k.phi_v,
                k.phi_low,
                k.tilt,
                k.calm_upper,
                k.h,
                k.h2,
                k.h6,
                k.third,
            ]
        };
        same(&self.coef, &other.coef)
            && same(&self.pot, &other.pot)
            && terms(&self.half, &other.half)
            && terms(&self.full, &other.full)
            && self.cubic == other.cubic
            && same(&scalars(self), &scalars(other))
            && self.n_steps == other.n_steps
            && self.calm_limit.map(f64::to_bits) == other.calm_limit.map(f64::to_bits)
            && self.traps.is_none()
            && other.traps.is_none()
            && restoring
            && self.forcing.period_steps() == other.forcing.period_steps()
            && self.forcing.values_held() == other.forcing.values_held()
    }

    /// Potential energy per unit inertia, W P(phi) / I, P(phi) = sum c_k phi^(k+1) / (k+1).
    #[inline(always)]
    pub fn potential(&self, x: f64) -> f64 {
        let p = x * x;
        let mut g = 0.0;
        for c in self.pot.iter().rev() {
            g = g * p + c;
        }
        g * p
    }

    /// Energy per unit inertia.
    #[inline(always)]
    pub fn energy(&self, x: f64, v: f64) -> f64 {
        0.5 * v * v + self.potential(x)
    }

    /// Whether a live cell at (x, v) is certainly safe for the rest of the run.
    #[inline(always)]
    fn calm_safe(&self, x: f64, v: f64) -> bool {
        match self.calm_limit {
            Some(limit) if self.tilt == 0.0 => self.energy(x, v) < limit,
            Some(limit) => self.energy(x, v) - self.tilt * x < limit && x < self.calm_upper,
            None => false,
        }
    }

    /// Whether a live cell at (x, v) after `done` steps (0 < done < n_steps) may stop, safe:
    /// the calm exit after every [`ROUND`] steps, the trapping regions at every strobe.
    #[inline(always)]
    pub(crate) fn exits(&self, done: usize, x: f64, v: f64) -> bool {
        (done.is_multiple_of(ROUND) && self.calm_safe(x, v))
            || self
                .traps
                .as_ref()
                .is_some_and(|t| done.is_multiple_of(t.strobe) && t.contains(x, v))
    }

    /// End of the round that starts at step s: the next multiple of [`ROUND`], cut at the end
    /// of the run and, with trapping regions, at the next strobe.
    #[inline(always)]
    pub(crate) fn round_end(&self, s: usize) -> usize {
        let mut end = ((s / ROUND + 1) * ROUND).min(self.n_steps);
        if let Some(t) = &self.traps {
            end = end.min((s / t.strobe + 1) * t.strobe);
        }
        end
    }
}

/// The bit patterns of `values`.
fn bits(values: &[f64]) -> impl Iterator<Item = u64> + '_ {
    values.iter().map(|v| v.to_bits())
}

/// The first x in (lo, hi] where f(x) - level changes sign in the given direction, by a scan
/// of 2000 cells and bisection to rounding.
fn first_crossing(
    f: &impl Fn(f64) -> f64,
    level: f64,
    lo: f64,
    hi: f64,
    rising: bool,
) -> Option<f64> {
    const CELLS: usize = 2000;
    let below = |x: f64| if rising { f(x) < level } else { f(x) > level };
    crate::roots::first_change(below, lo, hi, CELLS, (hi - lo) / CELLS as f64)
}

/// The first x > phi_v at which the restoring acceleration sum c_k x^k falls to `level` (< 0),
/// searched up to 4 phi_v: the windward unstable equilibrium under a steady heeling moment.
fn restoring_root(coef: &[f64], level: f64, phi_v: f64) -> Option<f64> {
    let rest = |x: f64| x * coef.iter().rev().fold(0.0, |g, &ck| g * x * x + ck);
    first_crossing(&rest, level, phi_v, 4.0 * phi_v, false)
}

/// Roll acceleration (M0 cos - B1 v - B2 v|v| - B3 v^3 - W GZ(x)) / I, GZ = x (c1 + p (c3 + ...)),
/// times the step scale of `coef`, `b1`, `b2`, `b3` and `f`: a velocity increment.
///
/// `CUBIC` false is the linear-plus-quadratic acceleration `f - (b1 + b2 |v|) v - x g` with no
/// trace of `b3`; `CUBIC` true evaluates the damping as `(b1 + (b2 + b3 |v|) |v|) v` (v^3 =
/// v |v|^2). Both are plain IEEE operations in a fixed order, never fused, so every target
/// gives the same bits.
#[inline(always)]
pub(crate) fn accel<const CUBIC: bool>(coef: &[f64], t: [f64; 3], x: f64, v: f64, f: f64) -> f64 {
    let [b1, b2, b3] = t;
    let p = x * x;
    let n = coef.len();
    let mut g = coef[n - 1];
    for k in (0..n - 1).rev() {
        g = g * p + coef[k];
    }
    if CUBIC {
        let a = v.abs();
        f - (b1 + (b2 + b3 * a) * a) * v - x * g
    } else {
        f - (b1 + b2 * v.abs()) * v - x * g
    }
}

/// One classical RK4 step from (x, v) at step index `s` (time s dt). The stage accelerations
/// are carried as velocity increments a1 = dt/2 k1, a2 = dt/2 k2, a3 = dt k3, a4 = dt/2 k4, so
/// v_new = v + (a1 + 2 a2 + a3 + a4) / 3 is the classical dt/6 (k1 + 2 k2 + 2 k3 + k4).
#[inline(always)]
pub(crate) fn rk4_step(k: &Prepared, x: f64, v: f64, s: usize) -> (f64, f64) {
    if k.cubic {
        rk4_step_with::<true>(k, x, v, s)
    } else {
        rk4_step_with::<false>(k, x, v, s)
    }
}

/// The restoring coefficients of the four RK4 stages of step `s` (see
/// [`RestoringTable::stage`]): the constant `half`, `half`, `full`, `half` of a calm-water
/// lever, or the table's values when the lever changes with the passing wave.
#[inline(always)]
pub(crate) fn stage_coefficients(k: &Prepared, s: usize) -> [&[f64]; 4] {
    match &k.restoring {
        Some(t) => t.stage(s),
        None => [&k.half.coef, &k.half.coef, &k.full.coef, &k.half.coef],
    }
}

/// [`rk4_step`] with the damping form fixed at compile time.
#[inline(always)]
fn rk4_step_with<const CUBIC: bool>(k: &Prepared, x: f64, v: f64, s: usize) -> (f64, f64) {
    let f = k.forcing.window(s, s + 1);
    let (f0, f1, f2) = (f[0], f[1], f[2]);
    let (hf, ff) = (&k.half, &k.full);
    let (ht, ft) = ([hf.b1, hf.b2, hf.b3], [ff.b1, ff.b2, ff.b3]);
    let [c0, c1, cf, c2] = stage_coefficients(k, s);
    let a1 = accel::<CUBIC>(c0, ht, x, v, f0);
    let x2 = x + k.h2 * v;
    let v2 = v + a1;
    let a2 = accel::<CUBIC>(c1, ht, x2, v2, f1);
    let x3 = x + k.h2 * v2;
    let v3 = v + a2;
    let a3 = accel::<CUBIC>(cf, ft, x3, v3, f1 + f1);
    let x4 = x + k.h * v3;
    let v4 = v + a3;
    let a4 = accel::<CUBIC>(c2, ht, x4, v4, f2);
    let xn = x + k.h6 * ((v + v4) + 2.0 * (v2 + v3));
    let vn = v + k.third * ((a1 + a4) + (a3 + 2.0 * a2));
    (xn, vn)
}
