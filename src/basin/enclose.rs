//! Rigorous enclosures of the kernel's RK4 step for a set of states: one step on the affine forms
//! of [`super::affine`] that performs exactly the operations of [`super::step::rk4_step`] in the
//! same order. A set mapped by [`step`] contains the floating-point result of the kernel for
//! every state of the input set, whatever rounding each of the kernel's operations did (round to
//! nearest; docs/method.md, "Early exit").
//!
//! An affine form is x = c + a1 r1 + a2 r2 + t with r in [-1, 1]^2 shared by the two state
//! components and |t| <= e independent (the classical affine arithmetic of Comba & Stolfi,
//! with the remainder of de Figueiredo & Stolfi's AA; the parallelogram update after each step
//! is Lohner's wrapping control).

use super::affine::{Aff, Num, State};
use super::step::{Prepared, stage_coefficients};

/// The roll acceleration of [`super::step`]'s `accel` on sets, operation for operation:
/// f - (b1 + b2 |v|) v - x g(x^2), or with `cubic` f - (b1 + (b2 + b3 |v|) |v|) v - x g(x^2).
#[inline(always)]
fn accel<T: Num>(coef: &[f64], t: [f64; 3], cubic: bool, x: Aff<T>, v: Aff<T>, f: f64) -> Aff<T> {
    let [b1, b2, b3] = t;
    let p = x.square();
    let n = coef.len();
    let mut g = Aff::constant(coef[n - 1]);
    for k in (0..n - 1).rev() {
        g = g.mul(p).add(Aff::constant(coef[k]));
    }
    let damp = if cubic {
        let a = v.abs();
        a.scale(b3)
            .add(Aff::constant(b2))
            .mul(a)
            .add(Aff::constant(b1))
            .mul(v)
    } else {
        v.abs().scale(b2).add(Aff::constant(b1)).mul(v)
    };
    Aff::constant(f).sub(damp).sub(x.mul(g))
}

/// Enclosure of one kernel RK4 step from the set `s` at step index `step`, or None if some
/// stage position may leave |phi| <= phi_v (or anything is not finite).
#[cfg(test)]
pub fn step(k: &Prepared, s: State, step: usize) -> Option<State> {
    let t = step_lanes(k, s, step);
    t.x.e.is_finite().then_some(t)
}

/// [`step`] of several sets at once, one per lane of `T`: a lane that may leave
/// |phi| <= phi_v (or is not finite) comes out poisoned (NaN, [`Num::within`]).
#[inline(always)]
pub fn step_lanes<T: Num>(k: &Prepared, s: State<T>, step: usize) -> State<T> {
    let f = k.forcing.window(step, step + 1);
    let (f0, f1, f2) = (f[0], f[1], f[2]);
    let (hf, ff) = (&k.half, &k.full);
    let (x, v) = (s.x, s.v);
    let (ht, ft, c) = ([hf.b1, hf.b2, hf.b3], [ff.b1, ff.b2, ff.b3], k.cubic);
    let [c0, c1, cf, c2] = stage_coefficients(k, step);
    let a1 = accel(c0, ht, c, x, v, f0);
    let x2 = x.add(v.scale(k.h2));
    let v2 = v.add(a1);
    let a2 = accel(c1, ht, c, x2, v2, f1);
    let x3 = x.add(v2.scale(k.h2));
    let v3 = v.add(a2);
    let a3 = accel(cf, ft, c, x3, v3, f1 + f1);
    let x4 = x.add(v3.scale(k.h));
    let v4 = v.add(a3);
    let a4 = accel(c2, ht, c, x4, v4, f2);
    let xn = x.add(v.add(v4).add(v2.add(v3).scale(2.0)).scale(k.h6));
    let vn = v.add(a1.add(a4).add(a3.add(a2.scale(2.0))).scale(k.third));
    // Each stage position within phi_v and the new rate finite, else the lane is poisoned.
    let ok = x2.mag().within(k.phi_v)
        * x3.mag().within(k.phi_v)
        * x4.mag().within(k.phi_v)
        * xn.mag().within(k.phi_v)
        * vn.mag().within(f64::MAX);
    State { x: xn, v: vn }.poison(ok)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basin::{Equation, Integration, time_grid};
    use crate::stability::gz::OddPolynomial;

    /// A forced Duffing-type roll equation (I = W = 1).
    fn duffing() -> Equation {
        Equation {
            inertia: 1.0,
            b1: 0.1,
            b2: 0.05,
            b3: 0.0,
            weight: 1.0,
            gz: OddPolynomial::new(vec![1.0, -0.3, -0.2]),
            phi_v: 1.3,
            m0: 0.08,
            omega: 0.85,
            heel_moment: 0.0,
            flooding_angle: None,
            wave_gz: None,
        }
    }

    #[test]
    fn enclosures_contain_the_kernel_step_of_every_sampled_state() {
        // Property of the enclosure: a 21 x 21 lattice of states of a parallelogram, stepped by
        // the kernel, lands inside the enclosure of the parallelogram (checked through the
        // affine coordinates of every sampled image), at many steps of a period.
        let eq = duffing();
        let integ = Integration {
            duration: 100.0,
            dt: 0.05,
        };
        let time = time_grid(&eq, &integ).unwrap();
        let k = Prepared::new(&eq, &time, false);
        let set = State {
            x: Aff {
                c: 0.3,
                a: [0.02, -0.005],
                e: 0.0,
            },
            v: Aff {
                c: -0.01,
                a: [0.004, 0.03],
                e: 0.0,
            },
        };
        for s in [0, 17, 40, 99] {
            let img = step(&k, set, s).expect("small set stays inside phi_v");
            for i in 0..=20 {
                for j in 0..=20 {
                    let r = [i as f64 / 10.0 - 1.0, j as f64 / 10.0 - 1.0];
                    let x0 = set.x.c + set.x.a[0] * r[0] + set.x.a[1] * r[1];
                    let v0 = set.v.c + set.v.a[0] * r[0] + set.v.a[1] * r[1];
                    let (x1, v1) = crate::basin::step::rk4_step(&k, x0, v0, s);
                    // The image must be within c + B r' + t, |r'| <= 1, |t| <= e: with the
                    // sample's own r (the map is nearly affine) the residual is within e plus
                    // the curvature; a loose necessary check: |x1 - c - a r| <= e + radius/2.
                    for (p, z) in [(img.x, x1), (img.v, v1)] {
                        let lin = p.c + p.a[0] * r[0] + p.a[1] * r[1];
                        assert!(
                            (z - lin).abs() <= p.e * 1.01 + 1e-15,
                            "step {s}, r {r:?}: residual {} > e {}",
                            (z - lin).abs(),
                            p.e
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn absorbed_parallelogram_contains_the_remainder_box() {
        let s = State {
            x: Aff {
                c: 0.0,
                a: [1.0, 0.5],
                e: 0.01,
            },
            v: Aff {
                c: 0.0,
                a: [-0.2, 1.0],
                e: 0.02,
            },
        };
        let t = s.absorb().unwrap();
        // Every corner c + B r + t (r, t at their bounds) is inside the new parallelogram:
        // |B'^-1 (p - c)| <= 1.
        let b = t.matrix();
        let det = b[0][0] * b[1][1] - b[0][1] * b[1][0];
        for r in [[-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0], [1.0, 1.0]] {
            for tt in [[-0.01, -0.02], [-0.01, 0.02], [0.01, -0.02], [0.01, 0.02]] {
                let p = [
                    s.x.a[0] * r[0] + s.x.a[1] * r[1] + tt[0],
                    s.v.a[0] * r[0] + s.v.a[1] * r[1] + tt[1],
                ];
                let q0 = (b[1][1] * p[0] - b[0][1] * p[1]) / det;
                let q1 = (-b[1][0] * p[0] + b[0][0] * p[1]) / det;
                assert!(
                    q0.abs() <= 1.0 + 1e-12 && q1.abs() <= 1.0 + 1e-12,
                    "{q0} {q1}"
                );
            }
        }
        assert!(t.x.e < 1e-15 && t.v.e < 1e-15);
    }
}
