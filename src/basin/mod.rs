//! Safe basins of the roll equation (docs/method.md section 4): for every cell centre of a grid of
//! initial conditions, integrate with fixed-step RK4 and flag the cell capsized as soon as
//! |phi| > phi_v. Vectorised across cells, parallel over chunks of cells, bit-identical for any
//! thread count, and with an exact early exit for cells trapped below the separatrix energy in
//! calm water (docs/method.md section 6). The kernels themselves live in [`kernel`].

mod affine;
mod batch;
pub mod cache;
mod enclose;
pub mod forcing;
pub mod kernel;
pub mod region;
pub mod step;
pub mod trap;

use rayon::prelude::*;
use serde::Serialize;

use crate::Result;
use crate::input_err;
use crate::monitor::{Monitor, Silent};
pub use crate::roll::equation::{Equation, MomentComponent};
use crate::stability::gz::OddPolynomial;

pub use batch::{one_cell_steps, one_cell_steps_together};
pub use cache::BasinCache;
pub use forcing::TimeGrid;
pub use kernel::Isa;

/// A cell-centred grid of initial conditions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// Cells along roll.
    pub n_phi: usize,
    /// Cells along roll rate.
    pub n_rate: usize,
    /// Roll range, rad.
    #[serde(rename = "phi_range_rad")]
    pub phi_range: [f64; 2],
    /// Roll-rate range, rad/s.
    #[serde(rename = "rate_range_rad_s")]
    pub rate_range: [f64; 2],
}

/// Time integration settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Integration {
    /// Simulated time, s.
    #[serde(rename = "duration_s")]
    pub duration: f64,
    /// RK4 step, s.
    #[serde(rename = "dt_s")]
    pub dt: f64,
}

/// A computed safe basin.
#[derive(Debug, Clone)]
pub struct Basin {
    /// The grid it was computed on.
    pub grid: Grid,
    /// Safe flag per cell; index = rate_row * n_phi + phi_col, lowest rate row first.
    pub safe: Vec<bool>,
    /// Time of capsize per cell, s (`f64::INFINITY` for safe cells): the end of the first step
    /// after which |phi| > phi_v, i.e. (1-based step number) * dt.
    pub capsize_time: Vec<f64>,
    /// Number of safe cells.
    pub safe_cells: usize,
    /// The integration settings actually used: the requested duration and the RK4 step of
    /// [`step_used`] (a whole number of steps per forcing period).
    pub integration: Integration,
    /// RK4 point-steps actually integrated (work measure): the sum over cells of the steps each
    /// one needed (to its capsize, its calm exit, or the end). Dead lanes idling in a tile are not
    /// counted, so it is the same for every kernel and thread count. Includes the probe
    /// trajectories that located the trapping regions.
    pub point_steps: u64,
    /// The certified trapping regions used by the early exit, if any.
    pub traps: Option<region::Traps>,
    /// RK4 point-steps of the probe trajectories that searched for trapping regions (part of
    /// `point_steps`), spent whether or not a region was certified.
    pub probe_steps: u64,
}

/// Which kernel integrates the cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kernel {
    /// The lane kernel on the best instruction set of this CPU.
    #[default]
    Auto,
    /// The scalar reference kernel, one trajectory at a time.
    Scalar,
    /// The lane kernel on a given instruction set (an error if this CPU lacks it).
    Lanes(Isa),
}

/// How a basin is computed. None of these change the result, only the time it takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Options {
    /// The kernel.
    #[serde(skip)]
    pub kernel: Kernel,
    /// Stop integrating calm-water cells whose energy is below the separatrix energy (exact:
    /// such a cell can never capsize; see [`step::CALM_MARGIN`]).
    pub calm_exit: bool,
    /// Stop integrating forced cells whose strobe state enters a certified trapping region
    /// (exact: such a cell can never capsize; see [`trap`]).
    pub trap_exit: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            kernel: Kernel::Auto,
            calm_exit: true,
            trap_exit: true,
        }
    }
}

impl Options {
    /// Full integration of every cell: no early exit of any kind (the reference the exits are
    /// tested against, `--no-early-exit`).
    pub fn full() -> Options {
        Options {
            calm_exit: false,
            trap_exit: false,
            ..Options::default()
        }
    }
}

/// The canonical comparison case of docs/method.md 12.1 (the IMO 3-degree minimum ship
/// under resonant forcing; `ships/imo3_exact.toml` states the same model as a ship file): the
/// equation at excitation amplitude `m0` (N m), its 200 x 200 grid and its integration settings.
/// Tests, benchmarks and the peer comparison all use it, so they solve the same problem.
pub fn canonical_case(m0: f64) -> (Equation, Grid, Integration) {
    (
        Equation {
            inertia: 1.1e7,
            b1: 5.78e5,
            b2: 1.1e6,
            b3: 0.0,
            weight: 6.867e6,
            gz: OddPolynomial::new(vec![0.44226, -0.29933]),
            phi_v: 1.2155244750478769,
            m0,
            omega: 0.5254,
            heel_moment: 0.0,
            flooding_angle: None,
            wave_gz: None,
        },
        Grid {
            n_phi: 200,
            n_rate: 200,
            phi_range: [-1.5, 1.5],
            rate_range: [-0.8, 0.8],
        },
        Integration {
            duration: 2000.0,
            dt: 0.1,
        },
    )
}

/// Largest number of RK4 steps of one basin: an aperiodic forcing table holds 2 n + 1 values,
/// so 1e7 steps (e.g. 5e5 s at 0.05 s, 250 times the paper's 2000 s) take 160 MB; a periodic
/// table holds one period.
const MAX_STEPS: f64 = 1e7;

/// Smallest basin whose trapping regions are certified: below it the probes and the certificate
/// cost more than integrating the cells themselves (a 1 x 1 basin, the diagram's capsize from
/// rest, is one trajectory, and its probe was that trajectory again).
const TRAP_MIN_CELLS: usize = 64;
/// Fewest cells for which certified regions are also grown by rings (docs/method.md 9.1).
const RING_MIN_CELLS: u64 = 10_000;

/// Largest number of cells of one basin.
const MAX_CELLS: usize = 1 << 30;

/// Cell centres of a grid: phi = lo + (i + 0.5) dphi, rate = lo + (j + 0.5) drate.
#[derive(Debug, Clone, Copy)]
pub struct CellCentres {
    n_phi: usize,
    phi_lo: f64,
    dphi: f64,
    rate_lo: f64,
    drate: f64,
}

impl CellCentres {
    /// The centres of `grid`.
    pub fn new(grid: &Grid) -> CellCentres {
        CellCentres {
            n_phi: grid.n_phi,
            phi_lo: grid.phi_range[0],
            dphi: (grid.phi_range[1] - grid.phi_range[0]) / grid.n_phi as f64,
            rate_lo: grid.rate_range[0],
            drate: (grid.rate_range[1] - grid.rate_range[0]) / grid.n_rate as f64,
        }
    }

    /// The cell (`rate_row * n_phi + phi_col`) of a grid with `n_rate` rows that holds the
    /// state (phi, rate), or `None` outside the grid.
    pub fn cell_of(&self, n_rate: usize, phi: f64, rate: f64) -> Option<usize> {
        let col = ((phi - self.phi_lo) / self.dphi).floor();
        let row = ((rate - self.rate_lo) / self.drate).floor();
        let inside = (0.0..self.n_phi as f64).contains(&col) && (0.0..n_rate as f64).contains(&row);
        inside.then(|| row as usize * self.n_phi + col as usize)
    }

    /// (phi, rate) of cell `id` = rate_row * n_phi + phi_col.
    #[inline]
    pub fn centre(&self, id: usize) -> (f64, f64) {
        let (row, col) = (id / self.n_phi, id % self.n_phi);
        (
            self.phi_lo + (col as f64 + 0.5) * self.dphi,
            self.rate_lo + (row as f64 + 0.5) * self.drate,
        )
    }
}

/// Compute the safe basin on the current rayon pool.
pub fn compute(eq: &Equation, grid: &Grid, integ: &Integration) -> Result<Basin> {
    compute_with(eq, grid, integ, &Options::default(), &Silent)
}

/// Compute the safe basin on the current rayon pool with explicit options.
///
/// Validates the equation, grid and time step first ([`check_time_step`]; its warnings are not
/// repeated here). The cells are split into chunks of contiguous indices; each rayon task owns
/// its chunk's output slots, so the result is the same for any thread count and chunk size.
pub fn compute_with(
    eq: &Equation,
    grid: &Grid,
    integ: &Integration,
    opts: &Options,
    monitor: &dyn Monitor,
) -> Result<Basin> {
    compute_driven(
        eq,
        &[MomentComponent::regular(eq)],
        grid,
        integ,
        opts,
        monitor,
    )
}

/// The safe basin of `eq` driven by the roll moment `moment` (a sum of harmonics, e.g. one
/// realisation of an irregular sea) instead of the equation's own regular wave; `eq.m0` and
/// `eq.omega` then serve only the time-step check. One harmonic of phase 0 is the regular-wave
/// path exactly (periodic step and one-period table); several harmonics make an aperiodic
/// table over the whole run at `integ.dt`, where the only early exit is a cell's capsize.
pub fn compute_driven(
    eq: &Equation,
    moment: &[MomentComponent],
    grid: &Grid,
    integ: &Integration,
    opts: &Options,
    monitor: &dyn Monitor,
) -> Result<Basin> {
    compute_driven_with_start(eq, moment, grid, integ, opts, monitor, None).map(|(b, _)| b)
}

/// [`compute_driven`], and with `start` = (phi0, rate0) also [`capsize_time_driven`] of that
/// start, on the one forcing table both need (an irregular sea's table sums every harmonic at
/// every half step: tabulating it once for the basin and its upright start halves that work).
/// The capsize time is `f64::INFINITY` without a start or if it survives.
pub fn compute_driven_with_start(
    eq: &Equation,
    moment: &[MomentComponent],
    grid: &Grid,
    integ: &Integration,
    opts: &Options,
    monitor: &dyn Monitor,
    start: Option<(f64, f64)>,
) -> Result<(Basin, f64)> {
    validate_grid(grid)?;
    check_time_step_on(eq, integ, grid)?;
    let (time, mut prepared) = prepare(eq, moment, integ, opts.calm_exit)?;
    // The start as `capsize_time_driven` integrates it: no early exit (the calm exit is the
    // only one that `prepare` can have set here; the trapping regions come below).
    let start_time = start.map_or(f64::INFINITY, |(x0, v0)| {
        let r = if prepared.calm_limit.is_none() {
            kernel::scalar_cell(&prepared, x0, v0)
        } else {
            let mut k = prepared.clone();
            k.calm_limit = None;
            kernel::scalar_cell(&k, x0, v0)
        };
        if r.capsize_step == 0 {
            f64::INFINITY
        } else {
            r.capsize_step as f64 * time.dt
        }
    });
    let cells = CellCentres::new(grid);
    let n = grid.n_phi * grid.n_rate;
    // Certified trapping regions need a periodic map: only the regular path (one harmonic of
    // phase 0) has `period_steps`; an irregular sea keeps the capsize exit alone.
    let mut probe_steps = 0;
    if opts.trap_exit && time.period_steps.is_some() && n >= TRAP_MIN_CELLS {
        let found = find_traps(&prepared, &cells, grid, &time);
        probe_steps = found.as_ref().map_or(0, |t| t.probe_steps);
        prepared.traps = found.filter(|t| !t.regions.is_empty());
    }

    let isa = kernel_isa(opts.kernel)?;
    // Chunks: about 16 per thread for load balance (rows differ wildly in cost), at least a few
    // tiles each so the compaction keeps tiles full. The size never changes a result.
    let lanes = isa.map_or(8, kernel::lane_width);
    let per_chunk = (n / (16 * rayon::current_num_threads())).clamp(8 * lanes, 4096);
    let per_chunk = per_chunk.div_ceil(lanes) * lanes;

    let watch = kernel::Watch::new(monitor, n as u64);
    let mut steps = vec![0u64; n];
    let point_steps: u64 = steps
        .par_chunks_mut(per_chunk)
        .enumerate()
        .map(|(c, out)| {
            if watch.stopped() {
                return 0;
            }
            match isa {
                Some(isa) => kernel::lanes(isa, &prepared, &cells, c * per_chunk, out, &watch),
                None => kernel::scalar_chunk(&prepared, &cells, c * per_chunk, out, &watch),
            }
        })
        .sum();
    if watch.stopped() {
        return Err(crate::Error::Interrupted);
    }

    let point_steps = point_steps + probe_steps;
    let safe: Vec<bool> = steps.iter().map(|&s| s == 0).collect();
    let capsize_time = steps
        .iter()
        .map(|&s| {
            if s == 0 {
                f64::INFINITY
            } else {
                s as f64 * time.dt
            }
        })
        .collect();
    let safe_cells = safe.iter().filter(|&&s| s).count();
    let basin = Basin {
        grid: *grid,
        integration: Integration {
            duration: integ.duration,
            dt: time.dt,
        },
        safe,
        capsize_time,
        safe_cells,
        point_steps,
        traps: prepared.traps,
        probe_steps,
    };
    Ok((basin, start_time))
}

/// The instruction set of the lane kernel `kernel` asks for (None: the scalar kernel), or an
/// error when this CPU lacks it.
fn kernel_isa(kernel: Kernel) -> Result<Option<Isa>> {
    match kernel {
        Kernel::Auto => Ok(Some(Isa::detect())),
        Kernel::Scalar => Ok(None),
        Kernel::Lanes(isa) if isa.available() => Ok(Some(isa)),
        Kernel::Lanes(isa) => Err(input_err!(
            "kernel `{isa:?}` is not available on this CPU; use `Auto`"
        )),
    }
}

/// The probe search for certified trapping regions of a forced basin, with the probes' point-steps
/// (None if the forcing is not periodic; no regions if none was certified). Probes cost at most
/// 1 % of the basin's full integration.
fn find_traps(
    k: &step::Prepared,
    cells: &CellCentres,
    grid: &Grid,
    time: &TimeGrid,
) -> Option<region::Traps> {
    let strobe = time.period_steps?;
    let probes: Vec<(f64, f64)> = trap::probe_cells(grid.n_phi, grid.n_rate)
        .into_iter()
        .map(|id| cells.centre(id))
        .collect();
    let cells_total = (grid.n_phi * grid.n_rate) as u64;
    let budget = (cells_total * time.n_steps as u64 / 100).max(time.n_steps as u64);
    // Rings grow a region at a cost per basin that pays back only over many safe cells: on 60 x
    // 60 grids they made the README's polar 1.7x slower, on 200 x 200 the diagram 1.7x faster.
    let rings = cells_total >= RING_MIN_CELLS;
    Some(trap::discover(
        k,
        strobe,
        &probes,
        time.n_steps / strobe,
        budget,
        rings,
    ))
}

impl Basin {
    /// Area of one cell, rad^2/s.
    pub fn cell_area(&self) -> f64 {
        let g = &self.grid;
        (g.phi_range[1] - g.phi_range[0]) / g.n_phi as f64 * (g.rate_range[1] - g.rate_range[0])
            / g.n_rate as f64
    }

    /// Safe area, rad^2/s: safe cells times the cell area (an integer count, so it does not
    /// depend on summation order).
    pub fn safe_area(&self) -> f64 {
        self.safe_cells as f64 * self.cell_area()
    }

    /// The basin as CSV (docs/cli.md): one row per rate, top row = highest rate, columns = roll
    /// from lowest to highest, 1 safe / 0 capsized, no header.
    pub fn to_csv(&self) -> String {
        let (np, nr) = (self.grid.n_phi, self.grid.n_rate);
        let mut s = String::with_capacity(nr * (2 * np + 1));
        for row in (0..nr).rev() {
            for (i, &safe) in self.safe[row * np..(row + 1) * np].iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                s.push(if safe { '1' } else { '0' });
            }
            s.push('\n');
        }
        s
    }
}

/// Number of cells safe in both basins (same grid; paper Fig. 16 "covered" area).
///
/// # Panics
/// If the grids differ: the caller compares basins of one configuration, so that is a bug.
pub fn intersection_cells(a: &Basin, b: &Basin) -> usize {
    assert_eq!(a.grid, b.grid, "intersection of basins on different grids");
    a.safe
        .iter()
        .zip(&b.safe)
        .filter(|&(&x, &y)| x && y)
        .count()
}

/// Validate the equation and the time step. The step must resolve the shortest of the natural
/// roll period 2 pi sqrt(I / (W c1)) and the forcing period 2 pi / omega (when forced):
/// dt > T/20 is an error naming `basin.time_step_s`, dt > T/50 gives a warning (returned).
pub fn check_time_step(eq: &Equation, integ: &Integration) -> Result<Vec<String>> {
    check_time_step_to(eq, integ, 0.0)
}

/// [`check_time_step`] for a basin whose roll rates reach `rate_max` rad/s (the largest |rate|
/// of its grid): the quadratic damping's stability limit is checked at the larger of that and
/// omega_n phi_v.
pub fn check_time_step_on(eq: &Equation, integ: &Integration, grid: &Grid) -> Result<Vec<String>> {
    let rate = grid.rate_range[0].abs().max(grid.rate_range[1].abs());
    check_time_step_to(eq, integ, rate)
}

fn check_time_step_to(eq: &Equation, integ: &Integration, rate_max: f64) -> Result<Vec<String>> {
    validate_equation(eq)?;
    validate_integration(integ)?;
    let c1 = eq.gz.coefficients[0];
    if c1 <= 0.0 {
        return Err(input_err!(
            "the GZ slope at upright `c1` (GM) must be > 0 for a roll period; found {c1}"
        ));
    }
    let natural = 2.0 * std::f64::consts::PI * (eq.inertia / (eq.weight * c1)).sqrt();
    let (period, what) = if (eq.m0 != 0.0 || eq.wave_gz.is_some()) && eq.omega > 0.0 {
        let forcing = 2.0 * std::f64::consts::PI / eq.omega;
        if forcing < natural {
            (forcing, "wave encounter period")
        } else {
            (natural, "natural roll period")
        }
    } else {
        (natural, "natural roll period")
    };
    let dt = integ.dt;
    if dt > period / 20.0 {
        return Err(input_err!(
            "`basin.time_step_s` = {dt} s is too large for RK4: it must be at most T/20 = {:.4} s \
             (T = {period:.4} s, the {what})",
            period / 20.0
        ));
    }
    let mut warnings = Vec::new();
    rk4_damping_stability(eq, dt, rate_max)?;
    // A high-degree GZ (e.g. the IMO 9-degree curve) can be far stiffer near phi_v than at
    // upright: its local period 2 pi / omega_max, omega_max^2 = max |W GZ'(phi) / I|, may be
    // several times shorter than T_n.
    let coef: Vec<f64> = eq
        .gz
        .coefficients
        .iter()
        .map(|c| eq.weight / eq.inertia * c)
        .collect();
    let local = 2.0 * std::f64::consts::PI / step::max_stiffness(&coef, eq.phi_v).sqrt();
    if dt > local / 20.0 {
        warnings.push(format!(
            "`basin.time_step_s` = {dt} s is coarse for the GZ curve's stiffest part: its local \
             period near large heel is {local:.4} s, so steps above {:.4} s (1/20 of it) may \
             misplace basin boundaries",
            local / 20.0
        ));
    }
    if dt > period / 50.0 {
        warnings.push(format!(
            "`basin.time_step_s` = {dt} s is coarse: above T/50 = {:.4} s (T = {period:.4} s, the \
             {what}); basin boundaries may shift, consider a smaller step",
            period / 50.0
        ));
    }
    Ok(warnings)
}

/// |R(z)| of the classical RK4 amplification R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 for both
/// eigenvalues z = lambda dt of phi'' + beta phi' + omega^2 phi = 0.
fn rk4_growth(beta: f64, omega2: f64, dt: f64) -> f64 {
    let disc = 0.25 * beta * beta - omega2;
    let roots = if disc >= 0.0 {
        let r = disc.sqrt();
        [(-0.5 * beta + r, 0.0), (-0.5 * beta - r, 0.0)]
    } else {
        let r = (-disc).sqrt();
        [(-0.5 * beta, r), (-0.5 * beta, -r)]
    };
    roots
        .iter()
        .map(|&(re, im)| {
            let z = (re * dt, im * dt);
            let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
            let (mut sum, mut term) = ((1.0, 0.0), (1.0, 0.0));
            for k in 1..=4 {
                term = mul(term, z);
                term = (term.0 / k as f64, term.1 / k as f64);
                sum = (sum.0 + term.0, sum.1 + term.1);
            }
            sum.0.hypot(sum.1)
        })
        // NaN-propagating: `f64::max` would drop an overflowed (NaN) root and keep the other,
        // so a damping of 1e120 passed the check (an overflow must fail closed).
        .fold(0.0, |m: f64, g: f64| {
            if m.is_nan() || g.is_nan() {
                f64::NAN
            } else {
                m.max(g)
            }
        })
}

/// The largest step <= dt at which RK4 is stable for (beta, omega^2) (bisection).
fn rk4_stable_step(beta: f64, omega2: f64, dt: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, dt);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if rk4_growth(beta, omega2, mid) <= 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// RK4 must be stable for the damped motion about upright: the amplification |R(lambda dt)|
/// of both eigenvalues of phi'' + (B1/I) phi' + (W GM / I) phi = 0 at most 1 (on the negative
/// real axis RK4 is stable for |lambda dt| <= 2.785). A heavy linear damping that breaks this
/// is an error (every trajectory would blow up and count as capsized). So is a quadratic damping
/// whose linearisation B1 + 2 B2 |phi'| breaks it at the largest rate a basin cell starts from
/// (the grid's rate range, at least omega_n phi_v): there trajectories that should decay blow up
/// and count as capsized (issue 23: B2 = 3e8 left 848 safe cells of the 986 a stable step gives,
/// with only a warning). The message gives the largest stable step.
fn rk4_damping_stability(eq: &Equation, dt: f64, rate_max: f64) -> Result<()> {
    let omega2 = eq.weight * eq.gz.coefficients[0] / eq.inertia;
    let beta = eq.b1 / eq.inertia;
    let growth = rk4_growth(beta, omega2, dt);
    // A NaN growth (overflowing damping) fails closed.
    if growth.is_nan() || growth > 1.0 {
        return Err(input_err!(
            "`basin.time_step_s` = {dt} s makes RK4 unstable for the linear roll damping B1 = \
             {:e} N m s/rad (`roll.linear_damping` or the Ikeda estimate): B1/I = {beta:.4} 1/s \
             amplifies the motion about upright by {growth:.4} per step; the step must be below \
             {:.4e} s, or the damping is too large",
            eq.b1,
            rk4_stable_step(beta, omega2, dt)
        ));
    }
    let rate = (omega2.sqrt() * eq.phi_v).max(rate_max);
    let beta_q = beta + 2.0 * eq.b2 / eq.inertia * rate;
    let growth = rk4_growth(beta_q, omega2, dt);
    if eq.b2 > 0.0 && eq.b3 == 0.0 && (growth.is_nan() || growth > 1.0) {
        let stable = rk4_stable_step(beta_q, omega2, dt);
        return Err(input_err!(
            "`basin.time_step_s` = {dt} s makes RK4 unstable for the quadratic roll damping B2 = \
             {:e} N m s^2/rad^2 (`roll.quadratic_damping` or the Ikeda estimate) at the roll rates \
             of the basin, up to {rate:.4} rad/s: there (B1 + 2 B2 |rate|)/I = {beta_q:.4} 1/s \
             amplifies the motion by {growth:.4} per step, and cells that should stay safe would \
             count as capsized; {}, or a smaller damping",
            eq.b2,
            step_advice(stable)
        ));
    }
    // With a cubic term the linearisation at rate |v| is B1 + 2 B2 |v| + 3 B3 v^2.
    let beta_c = beta_q + 3.0 * eq.b3 / eq.inertia * rate * rate;
    let growth = rk4_growth(beta_c, omega2, dt);
    if eq.b3 > 0.0 && (growth.is_nan() || growth > 1.0) {
        let stable = rk4_stable_step(beta_c, omega2, dt);
        return Err(input_err!(
            "`basin.time_step_s` = {dt} s makes RK4 unstable for the roll damping B2 = {:e} N m \
             s^2/rad^2, B3 = {:e} N m s^3/rad^3 (`roll.quadratic_damping`, `roll.cubic_damping` \
             or the Ikeda estimate) at the roll rates of the basin, up to {rate:.4} rad/s: there \
             (B1 + 2 B2 |rate| + 3 B3 rate^2)/I = {beta_c:.4} 1/s amplifies the motion by \
             {growth:.4} per step, and cells that should stay safe would count as capsized; {}, \
             or a smaller damping",
            eq.b2,
            eq.b3,
            step_advice(stable)
        ));
    }
    Ok(())
}

/// Whether RK4 with step `dt` is stable for the damping `b` = [B1, B2, B3] of a ship of
/// inertia `inertia` and natural frequency `omega_n` about upright and at roll rates up to
/// `rate` (the checks of [`check_time_step`], without an equation): the damping fit uses it
/// to keep a cubic term that the basin could not integrate out of the model.
pub fn damping_is_rk4_stable(inertia: f64, omega_n: f64, b: [f64; 3], dt: f64, rate: f64) -> bool {
    let omega2 = omega_n * omega_n;
    let beta = b[0] / inertia;
    let slope = beta + 2.0 * b[1] / inertia * rate + 3.0 * b[2] / inertia * rate * rate;
    [beta, slope]
        .iter()
        .all(|&s| rk4_growth(s, omega2, dt) <= 1.0)
}

/// `x` > 0 rounded down to 3 significant digits (a step to suggest that is still stable).
fn floor_3_digits(x: f64) -> f64 {
    let scale = 10f64.powf(x.log10().floor() - 2.0);
    (x / scale).floor() * scale
}

/// The largest stable step `stable` (s) as the time-step advice of an error: "at most X s", or,
/// where the bisection found none above zero (or none finite), that no usable step exists.
fn step_advice(stable: f64) -> String {
    if stable > 0.0 && stable.is_finite() {
        format!(
            "give `basin.time_step_s` (or `--time-step`) of at most {} s",
            crate::numbers::csv(floor_3_digits(stable))
        )
    } else {
        "no usable time step exists (the damping is too large for any step RK4 can take)"
            .to_string()
    }
}

/// The states (phi, rate) after each RK4 step from (phi0, rate0), with no capsize test: the
/// scalar kernel's own step on the basin's time grid ([`step_used`]: under regular waves the
/// step divides the wave period), exposed for convergence checks and plots.
pub fn rk4_trajectory(
    eq: &Equation,
    phi0: f64,
    rate0: f64,
    integ: &Integration,
) -> Result<Vec<[f64; 2]>> {
    rk4_trajectory_driven(eq, &[MomentComponent::regular(eq)], phi0, rate0, integ)
}

/// The time grid and per-basin constants of `eq` under the roll moment `moment`.
fn prepare(
    eq: &Equation,
    moment: &[MomentComponent],
    integ: &Integration,
    calm_exit: bool,
) -> Result<(TimeGrid, step::Prepared)> {
    validate_equation(eq)?;
    validate_integration(integ)?;
    for (i, m) in moment.iter().enumerate() {
        if !(m.amplitude.is_finite() && m.omega.is_finite() && m.phase.is_finite()) {
            return Err(input_err!(
                "roll-moment component {i} must have a finite amplitude, frequency and phase; found {m:?}"
            ));
        }
    }
    if let [one] = moment
        && one.phase == 0.0
    {
        let regular = Equation {
            m0: one.amplitude,
            omega: one.omega,
            ..eq.clone()
        };
        let time = time_grid(&regular, integ)?;
        let k = step::Prepared::new(&regular, &time, calm_exit);
        return Ok((time, k));
    }
    let unforced = Equation {
        m0: 0.0,
        ..eq.clone()
    };
    let steps = time_grid(&unforced, integ)?;
    let time = TimeGrid {
        period_steps: None,
        ..steps
    };
    let calm = calm_exit && moment.iter().all(|m| m.amplitude == 0.0);
    let mut k = step::Prepared::new(&unforced, &time, calm);
    let inv = 1.0 / eq.inertia;
    let dt = time.dt;
    let scaled: Vec<(f64, f64, f64)> = moment
        .iter()
        .map(|m| (0.5 * dt * m.amplitude * inv, m.omega, m.phase))
        .collect();
    // A steady heeling moment (wind) is added as in the harmonic table.
    let steady = 0.5 * dt * (eq.heel_moment * inv);
    // Each value sums its components in their order: the table is the same on any thread.
    k.forcing = forcing::ForcingTable::aperiodic(time.n_steps, |j| {
        let t = 0.5 * dt * j as f64;
        let wave = scaled
            .iter()
            .fold(0.0, |acc, &(fi, w, e)| acc + fi * (w * t + e).cos());
        if steady == 0.0 { wave } else { wave + steady }
    });
    Ok((time, k))
}

/// [`rk4_trajectory`] under the roll moment `moment` (see [`compute_driven`]).
pub fn rk4_trajectory_driven(
    eq: &Equation,
    moment: &[MomentComponent],
    phi0: f64,
    rate0: f64,
    integ: &Integration,
) -> Result<Vec<[f64; 2]>> {
    let (time, k) = prepare(eq, moment, integ, false)?;
    let (mut x, mut v) = (phi0, rate0);
    Ok((0..time.n_steps)
        .map(|s| {
            (x, v) = step::rk4_step(&k, x, v, s);
            [x, v]
        })
        .collect())
}

/// One roll trajectory as a basin cell integrates it ([`simulate_driven`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Time step, s (state k is at time (k + 1) dt; the start is at 0).
    pub dt: f64,
    /// (phi, rate) after each step (rad, rad/s), up to and including the capsize step.
    pub states: Vec<[f64; 2]>,
    /// The 1-based step after which |phi| left the safe range (a basin cell's capsize step),
    /// or `None` if the start survives the duration.
    pub capsize_step: Option<usize>,
    /// Steps of the whole duration.
    pub n_steps: usize,
    /// The safe roll range [phi_low, phi_v], rad (phi_low = -phi_v without a steady heeling
    /// moment, the windward unstable equilibrium with one).
    pub capsize_range: [f64; 2],
}

impl Trajectory {
    /// Capsize time, s: exactly a basin cell's `capsize_time` from the same start.
    pub fn capsize_time(&self) -> Option<f64> {
        self.capsize_step.map(|s| s as f64 * self.dt)
    }
}

/// The trajectory from (phi0, rate0) under the roll moment `moment` with the scalar reference
/// kernel's step, forcing table and capsize test (`phi_low <= phi <= phi_v` after every step),
/// stopped at capsize: a basin cell centred on (phi0, rate0) capsizes at the same step.
pub fn simulate_driven(
    eq: &Equation,
    moment: &[MomentComponent],
    phi0: f64,
    rate0: f64,
    integ: &Integration,
) -> Result<Trajectory> {
    let (time, k) = prepare(eq, moment, integ, false)?;
    let (mut x, mut v) = (phi0, rate0);
    let mut states = Vec::with_capacity(time.n_steps);
    let mut capsize_step = None;
    for s in 0..time.n_steps {
        (x, v) = step::rk4_step(&k, x, v, s);
        states.push([x, v]);
        // NaN compares false: an overflowing trajectory counts as capsized, as in the kernel.
        if !(x <= k.phi_v && x >= k.phi_low) {
            capsize_step = Some(s + 1);
            break;
        }
    }
    Ok(Trajectory {
        dt: time.dt,
        states,
        capsize_step,
        n_steps: time.n_steps,
        capsize_range: [k.phi_low, k.phi_v],
    })
}

/// Capsize time (s) of the single start (phi0, rate0) under the roll moment `moment`, with the
/// scalar reference kernel (the same steps and capsize test as a basin cell): the end of the
/// first step after which |phi| > phi_v, or `f64::INFINITY` if it survives the duration.
pub fn capsize_time_driven(
    eq: &Equation,
    moment: &[MomentComponent],
    phi0: f64,
    rate0: f64,
    integ: &Integration,
) -> Result<f64> {
    let (time, k) = prepare(eq, moment, integ, false)?;
    let r = kernel::scalar_cell(&k, phi0, rate0);
    Ok(if r.capsize_step == 0 {
        f64::INFINITY
    } else {
        r.capsize_step as f64 * time.dt
    })
}

/// The integration settings a basin of `eq` actually uses: `integ.duration`, and as step
/// `integ.dt` in calm water or the largest step <= `integ.dt` that divides the wave period
/// T = 2 pi / omega into whole steps (docs/method.md, "Time step of forced basins"): then every
/// period is the same floating-point map.
pub fn step_used(eq: &Equation, integ: &Integration) -> Result<Integration> {
    validate_integration(integ)?;
    Ok(Integration {
        duration: integ.duration,
        dt: time_grid(eq, integ)?.dt,
    })
}

/// The time grid of `eq` under `integ` (see [`step_used`]).
pub fn time_grid(eq: &Equation, integ: &Integration) -> Result<TimeGrid> {
    // A lever that changes with the passing wave is periodic at the encounter frequency too.
    let omega = (eq.m0 != 0.0 || eq.wave_gz.is_some()).then_some(eq.omega);
    TimeGrid::new(integ.duration, integ.dt, omega, MAX_STEPS).ok_or_else(|| {
        input_err!(
            "`basin.duration_s` / `basin.time_step_s` = {} / {} gives {} steps; it must give \
             between 1 and {MAX_STEPS:e}",
            integ.duration,
            integ.dt,
            (integ.duration / integ.dt).round()
        )
    })
}

fn validate_integration(integ: &Integration) -> Result<()> {
    if !(integ.duration.is_finite() && integ.duration > 0.0) {
        return Err(input_err!(
            "`basin.duration_s` must be a finite number > 0; found {}",
            integ.duration
        ));
    }
    if !(integ.dt.is_finite() && integ.dt > 0.0) {
        return Err(input_err!(
            "`basin.time_step_s` must be a finite number > 0; found {}",
            integ.dt
        ));
    }
    let n = (integ.duration / integ.dt).round();
    if !(1.0..=MAX_STEPS).contains(&n) {
        return Err(input_err!(
            "`basin.duration_s` / `basin.time_step_s` = {} / {} gives {n} steps; it must give \
             between 1 and {MAX_STEPS:e}",
            integ.duration,
            integ.dt
        ));
    }
    Ok(())
}

fn validate_grid(grid: &Grid) -> Result<()> {
    if grid.n_phi == 0 || grid.n_rate == 0 {
        return Err(input_err!(
            "`basin.grid` must have at least 1 cell each way; found [{}, {}]",
            grid.n_phi,
            grid.n_rate
        ));
    }
    if grid
        .n_phi
        .checked_mul(grid.n_rate)
        .is_none_or(|n| n > MAX_CELLS)
    {
        return Err(input_err!(
            "`basin.grid` = [{}, {}] has too many cells; at most {MAX_CELLS} are supported",
            grid.n_phi,
            grid.n_rate
        ));
    }
    for (key, r) in [
        ("basin.roll_range_rad", grid.phi_range),
        ("basin.rate_range_rad_s", grid.rate_range),
    ] {
        if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
            return Err(input_err!(
                "`{key}` must be two finite numbers [low, high] with low < high; found [{}, {}]",
                r[0],
                r[1]
            ));
        }
    }
    Ok(())
}

fn validate_equation(eq: &Equation) -> Result<()> {
    let positive = [
        ("roll.inertia_kg_m2", eq.inertia),
        ("hull.displacement_t (weight W)", eq.weight),
        ("phi_v (angle of vanishing stability)", eq.phi_v),
    ];
    for (name, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return Err(input_err!(
                "`{name}` must be a finite number > 0; found {value}"
            ));
        }
    }
    let finite = [
        ("roll.linear_damping", eq.b1),
        ("roll.quadratic_damping", eq.b2),
        ("roll.cubic_damping", eq.b3),
    ];
    for (name, value) in finite {
        if !value.is_finite() {
            return Err(input_err!("`{name}` must be finite; found {value}"));
        }
    }
    if !eq.m0.is_finite() {
        return Err(input_err!(
            "the wave roll moment M0 = {} N m is not finite: `waves.excitation_per_height` x H, or W GM r k H/2 sin(mu) from `hull.*` and `waves.*`, overflows; give realistic values for those keys",
            eq.m0
        ));
    }
    if !(eq.omega.is_finite() && eq.omega >= 0.0) {
        return Err(input_err!(
            "wave frequency `omega` must be a finite number >= 0 rad/s; found {}",
            eq.omega
        ));
    }
    let c = &eq.gz.coefficients;
    if c.is_empty() || c.iter().any(|c| !c.is_finite()) {
        return Err(input_err!(
            "`gz.polynomial` must be a non-empty list of finite coefficients [c1, c3, ...]; \
             found {c:?}"
        ));
    }
    if let Some(w) = &eq.wave_gz {
        if w.samples.is_empty() || w.samples.iter().flatten().any(|d| !d.is_finite()) {
            return Err(input_err!(
                "the change of GZ in waves must have at least one phase sample, every \
                 coefficient finite; found {:?}",
                w.samples
            ));
        }
        if eq.omega == 0.0 {
            return Err(input_err!(
                "a GZ that changes with the passing wave needs an encounter frequency > 0 rad/s; \
                 found {} (the ship rides with the wave: no encounter, no change)",
                eq.omega
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod wave_tests;
