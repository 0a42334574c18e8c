//! The RK4 kernels behind [`super::compute_with`]: the scalar reference kernel (one trajectory
//! at a time) and the lane kernel (structure-of-arrays tiles of cells, compacted every
//! [`ROUND`](super::forcing::ROUND) steps), compiled for AVX-512, AVX2 and the baseline target
//! and chosen at run time.
//!
//! Both kernels perform the same IEEE operations in the same order (plain `a * b + c`, never
//! fused), so they agree bit for bit on every target.

use super::forcing::{ForcingTable, ROUND};
use super::step::{Prepared, accel, rk4_step};
use crate::monitor::Monitor;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// What the kernels report while they run: cells decided (for progress) and whether the caller
/// wants to stop. Polled after every round of every chunk (at most
/// [`ROUND`](super::forcing::ROUND) steps of a few thousand cells, about a millisecond), so an interrupt is honoured at once even in a large
/// basin. It never changes a result: a stopped computation is discarded.
pub(crate) struct Watch<'a> {
    monitor: &'a dyn Monitor,
    decided: AtomicU64,
    total: u64,
    stop: AtomicBool,
}

impl<'a> Watch<'a> {
    /// A watch over `total` cells.
    pub fn new(monitor: &'a dyn Monitor, total: u64) -> Self {
        Watch {
            monitor,
            decided: AtomicU64::new(0),
            total,
            stop: AtomicBool::new(false),
        }
    }

    /// Record `n` more cells decided; true if the computation must stop.
    #[inline]
    pub fn decided(&self, n: u64) -> bool {
        let d = self.decided.fetch_add(n, Ordering::Relaxed) + n;
        self.monitor.cells(d, self.total);
        if self.monitor.cancelled() {
            self.stop.store(true, Ordering::Relaxed);
        }
        self.stop.load(Ordering::Relaxed)
    }

    /// Whether the computation was stopped.
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// Outcome of one cell: capsize step (1-based, 0 = safe) and the steps integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct CellResult {
    pub capsize_step: u64,
    pub steps: u64,
}

/// The scalar reference kernel: one trajectory, capsize test after every step, early exits on
/// the same schedule as the lane kernel ([`Prepared::exits`]).
pub(crate) fn scalar_cell(k: &Prepared, x0: f64, v0: f64) -> CellResult {
    let (mut x, mut v) = (x0, v0);
    for s in 0..k.n_steps {
        (x, v) = rk4_step(k, x, v, s);
        let done = (s + 1) as u64;
        // NaN compares false: an overflowing trajectory counts as capsized.
        let inside = x <= k.phi_v && x >= k.phi_low;
        if !inside {
            return CellResult {
                capsize_step: done,
                steps: done,
            };
        }
        if s + 1 < k.n_steps && k.exits(s + 1, x, v) {
            return CellResult {
                capsize_step: 0,
                steps: done,
            };
        }
    }
    CellResult {
        capsize_step: 0,
        steps: k.n_steps as u64,
    }
}

/// The scalar kernel over the cells `start .. start + out.len()`.
pub(crate) fn scalar_chunk(
    k: &Prepared,
    cells: &super::CellCentres,
    start: usize,
    out: &mut [u64],
    watch: &Watch,
) -> u64 {
    let mut work = 0;
    for (i, slot) in out.iter_mut().enumerate() {
        let (x0, v0) = cells.centre(start + i);
        let r = scalar_cell(k, x0, v0);
        *slot = r.capsize_step;
        work += r.steps;
        if watch.decided(1) {
            break;
        }
    }
    work
}

/// `ROUND` (or fewer) steps of L lanes in lockstep from step `s0` to `s1`. `alive` is 1.0 / 0.0;
/// `cnt` counts the steps each lane survived. Dead lanes are frozen, so they never overflow.
///
/// `WAVE` true reads the restoring coefficients of each stage from the basin's
/// [`RestoringTable`](super::step::RestoringTable) (a lever that changes with the passing
/// wave, `NC` its width) instead of the constant `half` and `full`. `forcing` holds the wave
/// forcing of the round's steps: one value per half step shared by every lane (a basin), or
/// one per lane (several equations that differ only in their forcing, [`lanes_batch`]).
#[inline(always)]
fn lanes_round<
    const L: usize,
    const NC: usize,
    const CUBIC: bool,
    const WAVE: bool,
    F: LaneForcing<L>,
>(
    k: &Prepared,
    forcing: &F,
    half: &[f64; NC],
    full: &[f64; NC],
    x: &mut [f64; L],
    v: &mut [f64; L],
    alive: &mut [f64; L],
    cnt: &mut [f64; L],
    s0: usize,
    s1: usize,
) {
    let ht = [k.half.b1, k.half.b2, k.half.b3];
    let ft = [k.full.b1, k.full.b2, k.full.b3];
    let (h, h2, h6, third, phi_v, phi_low) = (k.h, k.h2, k.h6, k.third, k.phi_v, k.phi_low);
    let mut xs = [0.0; L];
    let mut vs = [0.0; L];
    let mut a1 = [0.0; L];
    let mut a2 = [0.0; L];
    let mut a3 = [0.0; L];
    let mut v2 = [0.0; L];
    let mut v3 = [0.0; L];
    for s in 0..s1 - s0 {
        let step = forcing.step(s);
        let [c0, c1, cf, c2]: [&[f64; NC]; 4] = if WAVE {
            let t = k
                .restoring
                .as_ref()
                .expect("WAVE kernels run with a restoring table");
            t.stage(s0 + s).map(|c| {
                c.try_into()
                    .expect("stage coefficients of the table's width")
            })
        } else {
            [half, half, full, half]
        };
        for l in 0..L {
            let f0 = forcing.lane(&step, l)[0];
            a1[l] = accel::<CUBIC>(c0, ht, x[l], v[l], f0);
            xs[l] = x[l] + h2 * v[l];
            vs[l] = v[l] + a1[l];
        }
        for l in 0..L {
            let f1 = forcing.lane(&step, l)[1];
            v2[l] = vs[l];
            a2[l] = accel::<CUBIC>(c1, ht, xs[l], vs[l], f1);
            xs[l] = x[l] + h2 * v2[l];
            vs[l] = v[l] + a2[l];
        }
        for l in 0..L {
            let f1f = forcing.lane(&step, l)[2];
            v3[l] = vs[l];
            a3[l] = accel::<CUBIC>(cf, ft, xs[l], vs[l], f1f);
            xs[l] = x[l] + h * v3[l];
            vs[l] = v[l] + a3[l];
        }
        for l in 0..L {
            let f2 = forcing.lane(&step, l)[3];
            let a4 = accel::<CUBIC>(c2, ht, xs[l], vs[l], f2);
            let xn = x[l] + h6 * ((v[l] + vs[l]) + 2.0 * (v2[l] + v3[l]));
            let vn = v[l] + third * ((a1[l] + a4) + (a3[l] + 2.0 * a2[l]));
            let live = alive[l] != 0.0;
            let ok = live & (xn <= phi_v) & (xn >= phi_low);
            x[l] = if live { xn } else { x[l] };
            v[l] = if live { vn } else { v[l] };
            let a = if ok { 1.0 } else { 0.0 };
            alive[l] = a;
            cnt[l] += a;
        }
    }
}

/// Where the lanes of a tile read the wave forcing of the steps of one round: the one generic
/// point of [`lanes_round`], so the basin kernel and the per-lane kernel are one piece of
/// arithmetic, operation for operation.
trait LaneForcing<const L: usize> {
    /// The values of one step, as [`LaneForcing::lane`] reads them.
    type Step;
    /// The values of step `s` of the round (counted from its first step).
    fn step(&self, s: usize) -> Self::Step;
    /// (f0, f1, f1 + f1, f2) of lane `l`: the (dt/2)-scaled forcing at the start, the midpoint
    /// (doubled for the full-step stage) and the end of the step.
    fn lane(&self, step: &Self::Step, l: usize) -> [f64; 4];
}

/// One forcing window read by every lane: the cells of a basin share one equation. The values
/// of a step do not depend on the lane, so they are read (and f1 doubled) once per step.
struct Shared<'a>(&'a [f64]);

impl<const L: usize> LaneForcing<L> for Shared<'_> {
    type Step = [f64; 4];

    #[inline(always)]
    fn step(&self, s: usize) -> [f64; 4] {
        let (f0, f1, f2) = (self.0[2 * s], self.0[2 * s + 1], self.0[2 * s + 2]);
        [f0, f1, f1 + f1, f2]
    }

    #[inline(always)]
    fn lane(&self, step: &[f64; 4], _l: usize) -> [f64; 4] {
        *step
    }
}

/// Each lane's own forcing window, stored per half step across the lanes (`rows[j][l]` is half
/// step j of the round for lane l) so a stage reads its lanes' values side by side.
struct PerLane<const L: usize> {
    rows: [[f64; L]; 2 * ROUND + 1],
}

impl<const L: usize> LaneForcing<L> for PerLane<L> {
    type Step = usize;

    #[inline(always)]
    fn step(&self, s: usize) -> usize {
        s
    }

    #[inline(always)]
    fn lane(&self, &s: &usize, l: usize) -> [f64; 4] {
        let f1 = self.rows[2 * s + 1][l];
        [self.rows[2 * s][l], f1, f1 + f1, self.rows[2 * s + 2][l]]
    }
}

/// What one run of the lane kernel integrates: where each of its cells starts and the forcing
/// its lanes read.
trait Job {
    /// The start (phi, rate) of cell `i`.
    fn start(&self, i: usize) -> (f64, f64);
    /// The forcing of steps `s0 .. s1` for a tile whose live lanes hold the cells `ids` (the
    /// lanes past them are dead: frozen, whatever they read).
    fn forcing<const L: usize>(&self, ids: &[usize], s0: usize, s1: usize) -> impl LaneForcing<L>;
}

/// The cells `start ..` of a basin's grid, all under the basin's one forcing table.
struct GridCells<'a> {
    cells: &'a super::CellCentres,
    start: usize,
    table: &'a ForcingTable,
}

impl Job for GridCells<'_> {
    #[inline(always)]
    fn start(&self, i: usize) -> (f64, f64) {
        self.cells.centre(self.start + i)
    }

    #[inline(always)]
    fn forcing<const L: usize>(&self, _: &[usize], s0: usize, s1: usize) -> impl LaneForcing<L> {
        Shared(self.table.window(s0, s1))
    }
}

/// One start under several equations that differ only in their forcing: cell `i` is the start
/// under `tables[i]`.
struct OneStart<'a> {
    start: (f64, f64),
    tables: &'a [&'a ForcingTable],
}

impl Job for OneStart<'_> {
    #[inline(always)]
    fn start(&self, _: usize) -> (f64, f64) {
        self.start
    }

    #[inline(always)]
    fn forcing<const L: usize>(&self, ids: &[usize], s0: usize, s1: usize) -> impl LaneForcing<L> {
        let mut rows = [[0.0; L]; 2 * ROUND + 1];
        for (l, &id) in ids.iter().enumerate() {
            for (j, &f) in self.tables[id].window(s0, s1).iter().enumerate() {
                rows[j][l] = f;
            }
        }
        PerLane { rows }
    }
}

/// The lane kernel over the cells of `job` (`out.len()` of them): all cells start together, are
/// integrated in tiles of L lanes, and every [`ROUND`] steps the capsized (and calm-safe) cells
/// are retired and the survivors compacted, so the tiles stay full.
#[inline(always)]
fn lanes_chunk<const L: usize, const NC: usize, const CUBIC: bool, const WAVE: bool, J: Job>(
    k: &Prepared,
    job: &J,
    out: &mut [u64],
    watch: &Watch,
) -> u64 {
    // With a restoring table (WAVE) NC is the table's width and these go unused.
    let half: [f64; NC] = std::array::from_fn(|i| k.half.coef.get(i).copied().unwrap_or(0.0));
    let full: [f64; NC] = std::array::from_fn(|i| k.full.coef.get(i).copied().unwrap_or(0.0));
    let m = out.len();
    let cap = m.div_ceil(L) * L;
    let mut ids: Vec<usize> = (0..m).collect();
    let mut xs = vec![0.0; cap];
    let mut vs = vec![0.0; cap];
    let mut cnts = vec![0.0; cap];
    for i in 0..m {
        (xs[i], vs[i]) = job.start(i);
    }
    out.fill(0);
    let mut work = 0u64;
    let mut n_act = m;
    let mut s = 0;
    while n_act > 0 && s < k.n_steps {
        let s1 = k.round_end(s);
        for b in (0..n_act).step_by(L) {
            let lanes = L.min(n_act - b);
            let forcing = job.forcing::<L>(&ids[b..b + lanes], s, s1);
            let x: &mut [f64; L] = (&mut xs[b..b + L]).try_into().expect("tile of L lanes");
            let v: &mut [f64; L] = (&mut vs[b..b + L]).try_into().expect("tile of L lanes");
            let cnt: &mut [f64; L] = (&mut cnts[b..b + L]).try_into().expect("tile of L lanes");
            let mut alive = [0.0; L];
            for l in 0..L {
                alive[l] = if l < lanes { 1.0 } else { 0.0 };
                cnt[l] = 0.0;
            }
            lanes_round::<L, NC, CUBIC, WAVE, _>(
                k, &forcing, &half, &full, x, v, &mut alive, cnt, s, s1,
            );
        }
        let full = (s1 - s) as f64;
        let mut w = 0;
        for i in 0..n_act {
            if cnts[i] < full {
                let step = (s + cnts[i] as usize + 1) as u64;
                out[ids[i]] = step;
                work += step;
            } else if s1 < k.n_steps && k.exits(s1, xs[i], vs[i]) {
                work += s1 as u64;
            } else {
                ids[w] = ids[i];
                xs[w] = xs[i];
                vs[w] = vs[i];
                w += 1;
            }
        }
        let retired = (n_act - w) as u64;
        n_act = w;
        s = s1;
        if watch.decided(retired) {
            return work;
        }
    }
    watch.decided(n_act as u64);
    work + (n_act as u64) * (k.n_steps as u64)
}

/// Instruction sets the lane kernel is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// AVX-512 F/DQ/VL, 32 lanes (four 512-bit vectors in flight per stage).
    Avx512,
    /// AVX2, 16 lanes.
    Avx2,
    /// The build's baseline target (SSE2 on x86_64), 8 lanes.
    Baseline,
}

impl Isa {
    /// The best instruction set of this CPU.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512vl")
            {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }

    /// Whether this CPU can run the kernel compiled for `self`.
    pub fn available(self) -> bool {
        match self {
            Isa::Baseline => true,
            Isa::Avx2 => matches!(Isa::detect(), Isa::Avx2 | Isa::Avx512),
            Isa::Avx512 => Isa::detect() == Isa::Avx512,
        }
    }
}

/// Lanes per tile for each instruction set.
const L512: usize = 32;
const L256: usize = 16;
const LBASE: usize = 8;

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
fn chunk_avx512<const NC: usize, const CUBIC: bool, const WAVE: bool, J: Job>(
    k: &Prepared,
    job: &J,
    out: &mut [u64],
    watch: &Watch,
) -> u64 {
    lanes_chunk::<L512, NC, CUBIC, WAVE, J>(k, job, out, watch)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn chunk_avx2<const NC: usize, const CUBIC: bool, const WAVE: bool, J: Job>(
    k: &Prepared,
    job: &J,
    out: &mut [u64],
    watch: &Watch,
) -> u64 {
    lanes_chunk::<L256, NC, CUBIC, WAVE, J>(k, job, out, watch)
}

fn chunk_baseline<const NC: usize, const CUBIC: bool, const WAVE: bool, J: Job>(
    k: &Prepared,
    job: &J,
    out: &mut [u64],
    watch: &Watch,
) -> u64 {
    lanes_chunk::<LBASE, NC, CUBIC, WAVE, J>(k, job, out, watch)
}

fn chunk_isa<const NC: usize, const CUBIC: bool, const WAVE: bool, J: Job>(
    isa: Isa,
    k: &Prepared,
    job: &J,
    out: &mut [u64],
    watch: &Watch,
) -> u64 {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` is only Avx512 when `Isa::available` confirmed the CPU features.
        Isa::Avx512 => unsafe { chunk_avx512::<NC, CUBIC, WAVE, J>(k, job, out, watch) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above, for AVX2.
        Isa::Avx2 => unsafe { chunk_avx2::<NC, CUBIC, WAVE, J>(k, job, out, watch) },
        _ => chunk_baseline::<NC, CUBIC, WAVE, J>(k, job, out, watch),
    }
}

/// The lane kernel on the instruction set `isa` (which must be available), or the scalar
/// kernel for polynomials of more than 8 coefficients (degree > 15). Returns the steps integrated.
pub(crate) fn lanes(
    isa: Isa,
    k: &Prepared,
    cells: &super::CellCentres,
    start: usize,
    out: &mut [u64],
    watch: &Watch,
) -> u64 {
    let job = GridCells {
        cells,
        start,
        table: &k.forcing,
    };
    lanes_job(isa, k, &job, out, watch).unwrap_or_else(|| scalar_chunk(k, cells, start, out, watch))
}

/// The lane kernel for one start (phi, rate) = `start` under several equations that differ
/// only in their forcing: `k` is the first equation's [`Prepared`], `tables[i]` the forcing of
/// equation i, each lane reading its own. `out[i]` becomes equation i's capsize step (0 safe),
/// the one a cell of `k` with forcing `tables[i]` gets in [`lanes`], bit for bit: every lane
/// runs the same operations on its own values, and the retirement after each round tests the
/// same exits. The caller checks that the equations differ in nothing else
/// ([`Prepared::same_but_forcing`]). None (nothing computed) for polynomials of more than 8
/// coefficients, which only the scalar kernel integrates.
pub(crate) fn lanes_batch(
    isa: Isa,
    k: &Prepared,
    start: (f64, f64),
    tables: &[&ForcingTable],
    out: &mut [u64],
    watch: &Watch,
) -> Option<u64> {
    debug_assert_eq!(tables.len(), out.len());
    lanes_job(isa, k, &OneStart { start, tables }, out, watch)
}

/// The lane kernel over `job` with the damping form and the restoring source fixed at compile
/// time; None for polynomials of more than 8 coefficients.
fn lanes_job<J: Job>(
    isa: Isa,
    k: &Prepared,
    job: &J,
    out: &mut [u64],
    watch: &Watch,
) -> Option<u64> {
    debug_assert!(isa.available());
    match (k.cubic, k.restoring.is_some()) {
        (true, true) => lanes_with::<true, true, J>(isa, k, job, out, watch),
        (true, false) => lanes_with::<true, false, J>(isa, k, job, out, watch),
        (false, true) => lanes_with::<false, true, J>(isa, k, job, out, watch),
        (false, false) => lanes_with::<false, false, J>(isa, k, job, out, watch),
    }
}

/// [`lanes_job`] with the damping form and the restoring source fixed at compile time.
fn lanes_with<const CUBIC: bool, const WAVE: bool, J: Job>(
    isa: Isa,
    k: &Prepared,
    job: &J,
    out: &mut [u64],
    watch: &Watch,
) -> Option<u64> {
    let width = match &k.restoring {
        Some(t) => t.nc,
        None => k.coef.len(),
    };
    Some(match width {
        1 => chunk_isa::<1, CUBIC, WAVE, J>(isa, k, job, out, watch),
        2 => chunk_isa::<2, CUBIC, WAVE, J>(isa, k, job, out, watch),
        3 => chunk_isa::<3, CUBIC, WAVE, J>(isa, k, job, out, watch),
        4 => chunk_isa::<4, CUBIC, WAVE, J>(isa, k, job, out, watch),
        5 => chunk_isa::<5, CUBIC, WAVE, J>(isa, k, job, out, watch),
        6 => chunk_isa::<6, CUBIC, WAVE, J>(isa, k, job, out, watch),
        7 => chunk_isa::<7, CUBIC, WAVE, J>(isa, k, job, out, watch),
        8 => chunk_isa::<8, CUBIC, WAVE, J>(isa, k, job, out, watch),
        _ => return None,
    })
}

/// Lanes per tile of `isa`, for chunk sizing.
pub(crate) fn lane_width(isa: Isa) -> usize {
    match isa {
        Isa::Avx512 => L512,
        Isa::Avx2 => L256,
        Isa::Baseline => LBASE,
    }
}
