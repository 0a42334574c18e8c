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

use super::affine::{Aff, State};
use super::enclose;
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

/// Try to certify the parallelogram s* + delta V r: its image after `periods` wave periods must
/// lie inside it with every RK4 stage within |phi| <= phi_v.
fn certify(
    k: &Prepared,
    strobe: usize,
    s: [f64; 2],
    v: [[f64; 2]; 2],
    delta: f64,
    periods: usize,
) -> Option<Region> {
    let b0 = [
        [delta * v[0][0], delta * v[0][1]],
        [delta * v[1][0], delta * v[1][1]],
    ];
    let region = Region::new(s, b0)?;
    let mut set = State {
        x: Aff {
            c: s[0],
            a: b0[0],
            e: 0.0,
        },
        v: Aff {
            c: s[1],
            a: b0[1],
            e: 0.0,
        },
    };
    let start = set.x.radius().max(set.v.radius());
    for _ in 0..periods {
        for step in 0..strobe {
            set = enclose::step(k, set, step)?.absorb()?;
        }
        // A set that has grown tenfold will not come back inside: stop early.
        if !(set.x.radius().max(set.v.radius()) < 10.0 * start) {
            return None;
        }
    }
    region.contains_set(&set).then_some(region)
}

/// Certify the largest region the size ladder allows around the p-periodic strobe point s.
fn certify_attractor(k: &Prepared, strobe: usize, p: usize, s: [f64; 2]) -> Option<Region> {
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
            // Twice this size failed (or this is the largest): refine between delta and
            // 2 delta to a quarter octave, two more attempts (the rung's size is all that
            // changes; every region is certified on its own).
            if delta == DELTA_MAX {
                return Some(found);
            }
            let fine = 2f64.powf(0.25);
            let mut best = found;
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
                    match certify_attractor(k, strobe, p, s) {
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
