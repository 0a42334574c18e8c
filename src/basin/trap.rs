//! Certified trapping regions: the exact early exit of forced basins (docs/method.md, "Early
//! exit").
//!
//! With a periodic forcing table, one wave period of RK4 steps is a fixed floating-point map P.
//! Around a stable periodic response (strobe point s*, period p periods) a small parallelogram X
//! is certified once per basin: the rigorous enclosures of [`super::enclose`] show that after
//! p k periods every state of X is back inside X, and that no intermediate RK4 state of those
//! periods leaves |phi| <= phi_v. By induction a lane whose strobe state lies in X never
//! capsizes: it is stopped and labelled safe, exactly the label full integration gives.
//!
//! The attractors are found from probe trajectories started at a coarse lattice of the basin's
//! own cell centres, in a fixed order, so the regions (and the work saved) are the same for any
//! thread count and kernel. Coexisting responses (resonant and non-resonant branches) and
//! subharmonic ones (p > 1) are certified each. Where no certificate is found nothing changes.

// `!(a <= b)` on purpose throughout: a NaN anywhere must reject, never certify.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::affine::{Aff, Lanes, Num, State, add_up, ulp};
use super::enclose;
use super::kernel::Isa;
use super::region::{Region, Traps};
use super::step::{Prepared, rk4_step};

/// Probes per axis of the basin grid.
const PROBES: usize = 10;
/// Most regions per basin.
const MAX_REGIONS: usize = 8;
/// Longest subharmonic period searched, in wave periods.
const MAX_PERIOD: usize = 8;
/// Strobe states closer than this (rad, rad/s, max norm) p periods apart mark a p-periodic
/// response.
const CONVERGED: f64 = 1e-10;
/// Strobe points of a p-periodic response are at least this far apart.
const DISTINCT: f64 = 1e-6;
/// Strobe states closer than this p periods apart start a Newton refinement of the p-periodic
/// response ([`refine`]): weakly damped responses contract by only a few per cent per period,
/// and would not reach `CONVERGED` within the run.
const NEWTON_START: f64 = 1e-3;
/// Newton iterations per refinement, and refinements per probe.
const NEWTON_ITERATIONS: usize = 6;
const NEWTON_TRIES: usize = 3;
/// Largest spectral radius of DP^p accepted (slower contraction needs too many periods).
const MAX_RHO: f64 = 0.98;
/// Region sizes tried, largest first: `DELTA_MAX` * 0.5^i down to `DELTA_MIN` (rad scale).
const DELTA_MAX: f64 = 0.25;
const DELTA_MIN: f64 = 1e-6;

/// P^m from (x, v) at the strobe phase: None if it capsizes (|phi| > phi_v after a step, as the
/// kernel tests) or is not finite.
fn periods(k: &Prepared, strobe: usize, m: usize, x: f64, v: f64) -> Option<[f64; 2]> {
    let (mut x, mut v) = (x, v);
    for _ in 0..m {
        for s in 0..strobe {
            (x, v) = rk4_step(k, x, v, s);
            if !(x.abs() <= k.phi_v) {
                return None;
            }
        }
    }
    v.is_finite().then_some([x, v])
}

/// A basis adapted to DP^p at s* (the real and imaginary parts of an eigenvector, or the two
/// real eigenvectors), scaled to unit largest column, and the spectral radius.
fn basis(k: &Prepared, strobe: usize, p: usize, s: [f64; 2]) -> Option<([[f64; 2]; 2], f64)> {
    let h = 1e-6;
    let mut a = [[0.0; 2]; 2];
    for j in 0..2 {
        let mut plus = s;
        let mut minus = s;
        plus[j] += h;
        minus[j] -= h;
        let fp = periods(k, strobe, p, plus[0], plus[1])?;
        let fm = periods(k, strobe, p, minus[0], minus[1])?;
        for i in 0..2 {
            a[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let tr = a[0][0] + a[1][1];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let disc = 0.25 * tr * tr - det;
    let (v, rho) = if disc < 0.0 {
        let re = 0.5 * tr;
        let im = (-disc).sqrt();
        // Eigenvector (A01, lambda - A00) of lambda = re + i im: columns Re, Im.
        ([[a[0][1], 0.0], [re - a[0][0], im]], det.max(0.0).sqrt())
    } else {
        let r = disc.sqrt();
        let l = [0.5 * tr + r, 0.5 * tr - r];
        let vec = |lam: f64| {
            if a[0][1].abs() >= a[1][0].abs() {
                [a[0][1], lam - a[0][0]]
            } else {
                [lam - a[1][1], a[1][0]]
            }
        };
        let (v1, v2) = (vec(l[0]), vec(l[1]));
        ([[v1[0], v2[0]], [v1[1], v2[1]]], l[0].abs().max(l[1].abs()))
    };
    let norm = |c: usize| v[0][c].hypot(v[1][c]);
    let scale = norm(0).max(norm(1));
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }
    let v = [
        [v[0][0] / scale, v[0][1] / scale],
        [v[1][0] / scale, v[1][1] / scale],
    ];
    // A nearly defective pair gives nearly parallel columns: use the state axes instead.
    let vdet = (v[0][0] * v[1][1] - v[0][1] * v[1][0]).abs();
    let v = if vdet < 1e-3 {
        [[1.0, 0.0], [0.0, 1.0]]
    } else {
        v
    };
    rho.is_finite().then_some((v, rho))
}

/// Newton's method on P^p(s) - s = 0 from s (Jacobian by central differences): the p-periodic
/// strobe point to within `CONVERGED`, and the point-steps spent, or None (with the steps) if
/// it does not converge. Only where the certificate is centred depends on it: the certificate
/// itself is checked by the enclosures, however accurate the point is.
fn refine(k: &Prepared, strobe: usize, p: usize, s: [f64; 2]) -> (Option<[f64; 2]>, u64) {
    let per = (strobe * p) as u64;
    let mut steps = 0;
    let mut s = s;
    for _ in 0..NEWTON_ITERATIONS {
        steps += 5 * per;
        let Some(f) = periods(k, strobe, p, s[0], s[1]) else {
            return (None, steps);
        };
        let r = [f[0] - s[0], f[1] - s[1]];
        if r[0].abs().max(r[1].abs()) < CONVERGED {
            return (Some(f), steps);
        }
        let h = 1e-7;
        let mut a = [[0.0; 2]; 2];
        for j in 0..2 {
            let (mut plus, mut minus) = (s, s);
            plus[j] += h;
            minus[j] -= h;
            let (Some(fp), Some(fm)) = (
                periods(k, strobe, p, plus[0], plus[1]),
                periods(k, strobe, p, minus[0], minus[1]),
            ) else {
                return (None, steps);
            };
            for i in 0..2 {
                a[i][j] = (fp[i] - fm[i]) / (2.0 * h) - if i == j { 1.0 } else { 0.0 };
            }
        }
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if !(det.abs() > 1e-12) {
            return (None, steps);
        }
        let dx = (a[1][1] * r[0] - a[0][1] * r[1]) / det;
        let dv = (a[0][0] * r[1] - a[1][0] * r[0]) / det;
        s = [s[0] - dx, s[1] - dv];
        if !(s[0].abs() <= k.phi_v && s[1].is_finite()) {
            return (None, steps);
        }
    }
    (None, steps)
}

/// A region X = s + B0 r, |r| <= 1, to certify over `periods` wave periods of `strobe` steps.
struct Job<'a> {
    k: &'a Prepared,
    strobe: usize,
    s: [f64; 2],
    b0: [[f64; 2]; 2],
    periods: usize,
    region: &'a Region,
}

/// Pieces enclosed side by side: a vector of f64 of AVX-512 holds 8, of AVX2 4; the baseline
/// build does best with 4 too (measured: 0.08, 0.12 and 0.25 us per piece and RK4 step on the
/// 2-core AVX-512 machine, against 0.32 us for one piece alone).
fn piece_lanes() -> usize {
    match Isa::detect() {
        Isa::Avx512 => 8,
        _ => 4,
    }
}

/// Whether each piece s + B0 (rc + hw r'), |r'| <= 1, of `pieces` (their centres rc in the
/// region's own coordinates) maps inside the job's region after its periods, every RK4 stage
/// within |phi| <= phi_v; `None` when some piece's centre maps outside the region (no
/// subdivision can then certify it). At most [`piece_lanes`] pieces; a single one is enclosed
/// alone, several side by side on the best instruction set of this CPU (the same operations
/// on every one, so the same answers).
fn pieces_inside(job: &Job, pieces: &[[f64; 2]], hw: f64) -> Option<Vec<bool>> {
    if pieces.len() == 1 {
        return pieces_in::<1>(job, pieces, hw);
    }
    match Isa::detect() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `detect` returned Avx512 only after checking the CPU features.
        Isa::Avx512 => unsafe { pieces_avx512(job, pieces, hw) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above, for AVX2.
        Isa::Avx2 => unsafe { pieces_avx2(job, pieces, hw) },
        _ => pieces_in::<4>(job, pieces, hw),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
fn pieces_avx512(job: &Job, pieces: &[[f64; 2]], hw: f64) -> Option<Vec<bool>> {
    pieces_in::<8>(job, pieces, hw)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn pieces_avx2(job: &Job, pieces: &[[f64; 2]], hw: f64) -> Option<Vec<bool>> {
    pieces_in::<4>(job, pieces, hw)
}

/// [`pieces_inside`] on L lanes (the last piece repeated in the lanes left over).
#[inline(always)]
fn pieces_in<const L: usize>(job: &Job, pieces: &[[f64; 2]], hw: f64) -> Option<Vec<bool>> {
    let Job {
        k,
        strobe,
        s,
        b0,
        periods,
        region,
    } = *job;
    let rc = |l: usize| pieces[l.min(pieces.len() - 1)];
    // The piece's centre s + B0 rc as computed, and a bound of its rounding (two products, a
    // sum and the shift by s, each within an ulp of its value); hw is a power of two, so
    // B0 hw is exact (the ulps added cover an underflow).
    let row = |i: usize| {
        let mut c = [0.0; L];
        let mut e = [0.0; L];
        for (l, (c, e)) in c.iter_mut().zip(e.iter_mut()).enumerate() {
            let r = rc(l);
            let (p, q) = (b0[i][0] * r[0], b0[i][1] * r[1]);
            let sum = p + q;
            *c = s[i] + sum;
            *e = add_up(add_up(ulp(p), ulp(q)), add_up(ulp(sum), ulp(*c)));
        }
        let a = [b0[i][0] * hw, b0[i][1] * hw];
        let e = e.map(|e| add_up(e, add_up(ulp(a[0]), ulp(a[1]))));
        Aff {
            c: Lanes(c),
            a: [Lanes::splat(a[0]), Lanes::splat(a[1])],
            e: Lanes(e),
        }
    };
    let mut set = State {
        x: row(0),
        v: row(1),
    };
    let start = set.x.radius().0[0].max(set.v.radius().0[0]);
    for _ in 0..periods {
        for step in 0..strobe {
            set = enclose::step_lanes(k, set, step).absorb_lanes();
        }
        // A set that has grown tenfold will not come back inside: poison it.
        let (rx, rv) = (set.x.radius().0, set.v.radius().0);
        let size = Lanes(std::array::from_fn(|l| rx[l].max(rv[l])));
        set = set.poison(size.within(10.0 * start));
        if set.x.e.0.iter().all(|e| e.is_nan()) {
            break;
        }
    }
    let mut ok = Vec::with_capacity(pieces.len());
    for l in 0..pieces.len() {
        let one = set.lane(l);
        if one.x.c.is_finite() && !region.contains(one.x.c, one.v.c) {
            return None;
        }
        ok.push(region.contains_set(&one));
    }
    Some(ok)
}

/// Whether the pieces s + B0 (rc + hw r') of `level` (and, where one fails, its quarters, down
/// to `depth` halvings) all map inside the job's region. The remainder of an enclosure grows
/// with the square of the set's size, so a piece too coarse to certify can have quarters that
/// do.
fn cover(job: &Job, mut level: Vec<[f64; 2]>, mut hw: f64, depth: usize) -> bool {
    let width = piece_lanes();
    for d in 0..=depth {
        let mut failed = Vec::new();
        for chunk in level.chunks(width) {
            let Some(ok) = pieces_inside(job, chunk, hw) else {
                return false;
            };
            for (rc, ok) in chunk.iter().zip(ok) {
                if !ok {
                    if d == depth {
                        return false;
                    }
                    failed.push(*rc);
                }
            }
        }
        if failed.is_empty() {
            return true;
        }
        hw *= 0.5;
        level = failed
            .iter()
            .flat_map(|c| {
                [[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, 1.0]]
                    .map(|q| [c[0] + q[0] * hw, c[1] + q[1] * hw])
            })
            .collect();
    }
    false
}

/// The parallelogram s + delta V r, |r| <= 1: its matrix B0 = delta V and its region.
fn parallelogram(s: [f64; 2], v: [[f64; 2]; 2], delta: f64) -> Option<([[f64; 2]; 2], Region)> {
    let b0 = [
        [delta * v[0][0], delta * v[0][1]],
        [delta * v[1][0], delta * v[1][1]],
    ];
    Some((b0, Region::new(s, b0)?))
}

/// Try to certify the parallelogram X = s* + delta V r whole: its image after `periods` wave
/// periods must lie inside it with every RK4 stage within |phi| <= phi_v.
fn certify(
    k: &Prepared,
    strobe: usize,
    s: [f64; 2],
    v: [[f64; 2]; 2],
    delta: f64,
    periods: usize,
) -> Option<Region> {
    certify_pieces(k, strobe, (s, v, delta), periods, vec![[0.0, 0.0]], 1.0, 0)
}

/// Whether the parallelogram s + delta V r maps into itself after `periods` periods, enclosed
/// as the pieces `level` of half-width `hw` (and their quarters, down to `depth` halvings;
/// [`cover`]): the region if so.
fn certify_pieces(
    k: &Prepared,
    strobe: usize,
    (s, v, delta): ([f64; 2], [[f64; 2]; 2], f64),
    periods: usize,
    level: Vec<[f64; 2]>,
    hw: f64,
    depth: usize,
) -> Option<Region> {
    let (b0, region) = parallelogram(s, v, delta)?;
    let job = Job {
        k,
        strobe,
        s,
        b0,
        periods,
        region: &region,
    };
    cover(&job, level, hw, depth).then_some(region)
}

/// The twelve quarters of [-1, 1]^2 outside [-1/2, 1/2]^2: their centres (half-width 1/4).
const RING: [[f64; 2]; 12] = [
    [-0.75, -0.75],
    [-0.25, -0.75],
    [0.25, -0.75],
    [0.75, -0.75],
    [-0.75, -0.25],
    [0.75, -0.25],
    [-0.75, 0.25],
    [0.75, 0.25],
    [-0.75, 0.75],
    [-0.25, 0.75],
    [0.25, 0.75],
    [0.75, 0.75],
];
/// Halvings of a ring quarter that fails whole.
const RING_DEPTH: usize = 1;
/// Largest region grown by rings (rad scale).
const GROWN_MAX: f64 = 2.0;

/// Grow the certified region X = s + delta V r (mapping into itself after `periods` periods) to
/// twice its size: the doubled region X' maps into itself when the ring X' \ X does, because X
/// already maps into X. The ring is enclosed as the twelve quarters of X' outside X (X is the
/// inner four, exactly: 2 delta V = 2 (delta V) in floating point).
fn grow(
    k: &Prepared,
    strobe: usize,
    s: [f64; 2],
    v: [[f64; 2]; 2],
    delta: f64,
    periods: usize,
) -> Option<Region> {
    certify_pieces(
        k,
        strobe,
        (s, v, 2.0 * delta),
        periods,
        RING.to_vec(),
        0.25,
        RING_DEPTH,
    )
}

/// Certify the largest region the size ladder allows around the p-periodic strobe point s.
fn certify_attractor(
    k: &Prepared,
    strobe: usize,
    p: usize,
    s: [f64; 2],
    rings: bool,
) -> Option<Region> {
    let (v, rho) = basis(k, strobe, p, s)?;
    if !(rho < MAX_RHO) {
        return None;
    }
    // rho^j 1.5 < 0.8 bounds the linear image well inside the region (in the eigenbasis the
    // norm of the j-th power is at most sqrt 2 rho^j).
    let j = ((0.8f64 / 1.5).ln() / rho.ln()).floor() as usize + 1;
    let periods = p * j.max(1);
    let attempt = |delta: f64| {
        certify(k, strobe, s, v, delta, periods).map(|mut r| {
            r.period = p;
            r.periods = periods;
            r.delta = delta;
            r
        })
    };
    let mut delta = DELTA_MAX;
    while delta >= DELTA_MIN {
        if let Some(found) = attempt(delta) {
            let mut best = found;
            if delta < DELTA_MAX {
                // Twice this size failed: refine between delta and 2 delta to a quarter
                // octave, two more attempts (every region is certified on its own).
                let fine = 2f64.powf(0.25);
                let last = match attempt(delta * fine * fine) {
                    Some(r) => {
                        best = r;
                        delta * fine * fine * fine
                    }
                    None => delta * fine,
                };
                if let Some(r) = attempt(last) {
                    best = r;
                }
            }
            // Then grow it ring by ring while the rings certify.
            while rings && 2.0 * best.delta <= GROWN_MAX {
                match grow(k, strobe, s, v, best.delta, periods) {
                    Some(mut r) => {
                        r.period = p;
                        r.periods = periods;
                        r.delta = 2.0 * best.delta;
                        best = r;
                    }
                    None => break,
                }
            }
            return Some(best);
        }
        delta *= 0.5;
    }
    None
}

/// Find and certify the attracting periodic responses of a forced basin. `probes` are the
/// initial states tried, in order; `max_periods` bounds each probe (the run's length in wave
/// periods) and `budget` all probes together, in RK4 point-steps.
pub(crate) fn discover(
    k: &Prepared,
    strobe: usize,
    probes: &[(f64, f64)],
    max_periods: usize,
    budget: u64,
    rings: bool,
) -> Traps {
    let mut traps = Traps {
        strobe,
        regions: Vec::new(),
        probe_steps: 0,
    };
    let per = strobe as u64;
    // Responses that failed to certify: a later probe converging to one is not tried again.
    let mut failed: Vec<[f64; 2]> = Vec::new();
    'probe: for &(x0, v0) in probes {
        if traps.regions.len() >= MAX_REGIONS {
            break;
        }
        let mut ring = [[f64::NAN; 2]; MAX_PERIOD + 1];
        let mut s = [x0, v0];
        let mut tries = 0;
        for m in 1..=max_periods {
            if traps.probe_steps + per > budget {
                break 'probe;
            }
            traps.probe_steps += per;
            let Some(next) = periods(k, strobe, 1, s[0], s[1]) else {
                continue 'probe;
            };
            s = next;
            if traps.contains(s[0], s[1]) {
                continue 'probe;
            }
            ring[m % ring.len()] = s;
            let dist = |p: usize| {
                let old = ring[(m - p) % ring.len()];
                (s[0] - old[0]).abs().max((s[1] - old[1]).abs())
            };
            // A p-periodic response has p distinct strobe points; a slowly decaying transient
            // near a multiple of the natural period can pass the p-test before the 1-test.
            let periodic = |tol: f64| {
                (1..=MAX_PERIOD.min(m - 1))
                    .find(|&p| dist(p) < tol && (1..p).all(|q| dist(q) > DISTINCT))
            };
            let mut found = periodic(CONVERGED).map(|p| (p, s));
            if found.is_none()
                && tries < NEWTON_TRIES
                && let Some(p) = periodic(NEWTON_START)
            {
                tries += 1;
                let (point, spent) = refine(k, strobe, p, s);
                traps.probe_steps += spent;
                // The refined point may be a response of a shorter period q dividing p (a
                // slow rotation about a 1-periodic point passes the p-test): refine for q.
                if let Some(f) = point {
                    let q = (1..p)
                        .filter(|q| p.is_multiple_of(*q))
                        .find(|&q| {
                            periods(k, strobe, q, f[0], f[1]).is_some_and(|g| {
                                (g[0] - f[0]).abs().max((g[1] - f[1]).abs()) < DISTINCT
                            })
                        })
                        .unwrap_or(p);
                    found = if q == p {
                        Some((p, f))
                    } else {
                        let (again, spent) = refine(k, strobe, q, f);
                        traps.probe_steps += spent;
                        again.map(|g| (q, g))
                    };
                }
            }
            if let Some((p, s)) = found {
                let known = failed
                    .iter()
                    .any(|f| (s[0] - f[0]).abs().max((s[1] - f[1]).abs()) < 1e-6);
                if !known && !traps.contains(s[0], s[1]) {
                    match certify_attractor(k, strobe, p, s, rings) {
                        Some(r) => traps.regions.push(r),
                        None => failed.push(s),
                    }
                }
                continue 'probe;
            }
        }
    }
    traps
}

/// The probe states: a `PROBES` x `PROBES` lattice of the grid's cell centres, the upright
/// cell first.
pub fn probe_cells(n_phi: usize, n_rate: usize) -> Vec<usize> {
    let pick = |n: usize, i: usize| ((2 * i + 1) * n / (2 * PROBES)).min(n - 1);
    let mut ids = vec![(n_rate / 2) * n_phi + n_phi / 2];
    for j in 0..PROBES {
        for i in 0..PROBES {
            let id = pick(n_rate, j) * n_phi + pick(n_phi, i);
            if !ids.contains(&id) {
                ids.push(id);
            }
        }
    }
    ids
}
