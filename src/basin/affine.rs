//! Outward-rounded affine arithmetic for sets of roll states: affine forms with two shared noise
//! symbols and an interval remainder (Comba & Stolfi; de Figueiredo & Stolfi's remainder;
//! Lohner's wrapping in [`State::absorb`]). The numbers below the enclosures of
//! [`super::enclose`] and the trapping regions of [`super::region`].
//!
//! The operations of a form bound every rounding by its relative size: the remainder of a result
//! is evaluated in round to nearest from non-negative terms and widened by the factor
//! 1 + 2^-40 and the floor `f64::MIN_POSITIVE` ([`remainder`]), which covers the rounding of the
//! bound's own evaluation (a bound of depth d is at least (1 - u)^d of its exact value) and any
//! underflow; no `next_up` per term. That is four times cheaper than rounding every bound up
//! bit by bit, with bounds wider by a relative 1e-12 at most. The parallelogram update, the
//! determinant and the membership tests keep the exact `next_up` rounding.

// `!(a <= b)` on purpose throughout: a NaN anywhere must reject, never certify.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// Unit roundoff of round-to-nearest f64 doubled: a margin of one ulp per operation.
const U: f64 = f64::EPSILON;
/// Relative widening of a bound computed in round to nearest: a bound evaluated by at most a
/// few dozen additions and multiplications of non-negative floats is at least (1 - u)^d times
/// its exact value (d the depth, u = 2^-53), and (1 - u)^(d + 2) (1 + 2^-40) > 1 for any d
/// below 2^12, so [`remainder`] and [`up`] round every bound up.
const GROW: f64 = 1.0 + 1.0 / (1u64 << 40) as f64;
/// Absolute floor of every remainder: it covers the absolute error (at most 2^-1075 each) of
/// the few products of one operation that may underflow, in the kernel's operation and in the
/// bound's own evaluation. Later operations propagate the remainder as a bound, so the floor is
/// needed once per operation only.
const TINY: f64 = f64::MIN_POSITIVE;

/// An upper bound of a non-negative sum computed in round to nearest (see [`GROW`]).
#[inline]
fn up(x: f64) -> f64 {
    x * GROW
}

/// An upper bound of a remainder computed in round to nearest: the floor [`TINY`] added, then
/// widened by [`GROW`].
#[inline]
fn remainder(x: f64) -> f64 {
    (x + TINY) * GROW
}

/// An upper bound of |fl(w) - w| for any real w that rounds to the float z (round to nearest):
/// the spacing of the floats just above |z|. Infinite or NaN for z infinite or NaN.
#[inline]
pub fn ulp(z: f64) -> f64 {
    let a = z.abs();
    a.next_up() - a
}

/// a + b rounded up (a, b >= 0).
#[inline]
pub fn add_up(a: f64, b: f64) -> f64 {
    (a + b).next_up()
}

/// a * b rounded up (a, b >= 0).
#[inline]
pub fn mul_up(a: f64, b: f64) -> f64 {
    (a * b).next_up()
}

/// a / b rounded up (a >= 0, b > 0).
#[inline]
pub fn div_up(a: f64, b: f64) -> f64 {
    (a / b).next_up()
}

/// An affine form c + a[0] r1 + a[1] r2 + [-e, e].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aff {
    pub c: f64,
    pub a: [f64; 2],
    pub e: f64,
}

impl Aff {
    /// A constant (an exact float).
    pub fn constant(c: f64) -> Aff {
        Aff {
            c,
            a: [0.0; 2],
            e: 0.0,
        }
    }

    /// Radius of the noise part, an upper bound.
    #[inline]
    pub fn radius(&self) -> f64 {
        up(self.a[0].abs() + self.a[1].abs() + self.e)
    }

    /// An upper bound of |x| over the set.
    #[inline]
    pub fn mag(&self) -> f64 {
        up(self.c.abs() + self.a[0].abs() + self.a[1].abs() + self.e)
    }

    /// Exact negation.
    #[inline]
    pub fn neg(self) -> Aff {
        Aff {
            c: -self.c,
            a: [-self.a[0], -self.a[1]],
            e: self.e,
        }
    }

    /// A form with centre `c`, linear part `a` (all as computed, in round to nearest) and the
    /// remainder `prop` propagated from the operands: the remainder becomes
    /// `prop (1 + U) + 2 U s`, s = |c| + |a0| + |a1| + `terms`, bounded by [`remainder`]. One
    /// U s covers the rounding of the form's own floats (c, a and the products in `terms`, each
    /// within u of its value), the other U (s + prop) the kernel's own rounding of its result,
    /// whose exact value the form encloses (within u |z|, z bounded by the form's magnitude).
    #[inline]
    fn with_rounding(c: f64, a: [f64; 2], prop: f64, terms: f64) -> Aff {
        let s = c.abs() + a[0].abs() + a[1].abs() + terms;
        Aff {
            c,
            a,
            e: remainder(prop + U * (prop + s + s)),
        }
    }

    /// The kernel's fl(x + y).
    #[inline]
    pub fn add(self, o: Aff) -> Aff {
        let c = self.c + o.c;
        let a = [self.a[0] + o.a[0], self.a[1] + o.a[1]];
        Aff::with_rounding(c, a, self.e + o.e, 0.0)
    }

    /// The kernel's fl(x - y).
    #[inline]
    pub fn sub(self, o: Aff) -> Aff {
        self.add(o.neg())
    }

    /// The kernel's fl(k x) for a float constant k.
    #[inline]
    pub fn scale(self, k: f64) -> Aff {
        let c = k * self.c;
        let a = [k * self.a[0], k * self.a[1]];
        Aff::with_rounding(c, a, k.abs() * self.e, 0.0)
    }

    /// The kernel's fl(x y): linear part cx ay + cy ax, remainder
    /// |cx| ey + |cy| ex + (Rx + ex)(Ry + ey) (R: radius of the linear part).
    #[inline]
    pub fn mul(self, o: Aff) -> Aff {
        let c = self.c * o.c;
        let p = [self.c * o.a[0], self.c * o.a[1]];
        let q = [o.c * self.a[0], o.c * self.a[1]];
        let a = [p[0] + q[0], p[1] + q[1]];
        let rx = self.a[0].abs() + self.a[1].abs() + self.e;
        let ry = o.a[0].abs() + o.a[1].abs() + o.e;
        let prop = rx * ry + (self.c.abs() * o.e + o.c.abs() * self.e);
        let products = (p[0].abs() + q[0].abs()) + (p[1].abs() + q[1].abs());
        Aff::with_rounding(c, a, prop, products)
    }

    /// The kernel's fl(x x), tighter than `mul(x, x)`: with A = a r, |A| <= R, the square A^2
    /// lies in [0, R^2], so it is enclosed as R^2 / 2 +- R^2 / 2 (the centre moves by R^2 / 2)
    /// instead of +- R^2; the remainder is R^2 / 2 + 2 (|c| + R) e + e^2.
    #[inline]
    pub fn square(self) -> Aff {
        let cc = self.c * self.c;
        let r = up(self.a[0].abs() + self.a[1].abs());
        let h = 0.5 * (r * r);
        let c = cc + h;
        let twice = 2.0 * self.c;
        let a = [twice * self.a[0], twice * self.a[1]];
        let prop = h + (2.0 * (self.c.abs() + r) * self.e + self.e * self.e);
        Aff::with_rounding(c, a, prop, cc + h)
    }

    /// |x| (exact in the kernel, no rounding): x itself where the set has one sign; across 0,
    /// |x| in sgn(c) x + [0, 2 d], d = radius - |c|, enclosed as sgn(c) x + d + [-d, d].
    #[inline]
    pub fn abs(self) -> Aff {
        let m = self.radius();
        let s = if self.c < 0.0 { self.neg() } else { self };
        let d = (m - s.c).next_up();
        if !(d > 0.0) {
            return s;
        }
        let c = s.c + d;
        Aff {
            c,
            a: s.a,
            e: add_up(add_up(s.e, d), ulp(c)),
        }
    }
}

/// A set of states: the two components share the noise symbols.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub x: Aff,
    pub v: Aff,
}

/// Rigorous lower bound of |det| of the 2 x 2 matrix [[a, b], [c, d]] (0 when not certain).
#[inline]
pub fn det_lower(m: [[f64; 2]; 2]) -> f64 {
    let p = m[0][0] * m[1][1];
    let q = m[0][1] * m[1][0];
    let d = p - q;
    let err = add_up(add_up(ulp(p), ulp(q)), ulp(d));
    let lo = (d.abs() - err).next_down();
    if lo > 0.0 { lo } else { 0.0 }
}

impl State {
    /// The linear part [[x.a], [v.a]].
    pub fn matrix(&self) -> [[f64; 2]; 2] {
        [self.x.a, self.v.a]
    }

    /// Lohner's step: absorb the interval remainders into the parallelogram, c + B r + t with
    /// |t| <= e lies in c + B diag(1 + w) r', w = |B^-1| e; the rounding of the rescaled B is
    /// the new (tiny) remainder. None if B is not certainly invertible.
    pub fn absorb(self) -> Option<State> {
        let b = self.matrix();
        let det = det_lower(b);
        if !(det > 0.0) {
            return None;
        }
        let (ex, ev) = (self.x.e, self.v.e);
        // adj B = [[b11, -b01], [-b10, b00]].
        let w = [
            div_up(
                add_up(mul_up(b[1][1].abs(), ex), mul_up(b[0][1].abs(), ev)),
                det,
            ),
            div_up(
                add_up(mul_up(b[1][0].abs(), ex), mul_up(b[0][0].abs(), ev)),
                det,
            ),
        ];
        let s = [add_up(1.0, w[0]), add_up(1.0, w[1])];
        if !(s[0].is_finite() && s[1].is_finite()) {
            return None;
        }
        let row = |c: f64, a: [f64; 2]| {
            let a = [a[0] * s[0], a[1] * s[1]];
            Aff {
                c,
                a,
                e: add_up(ulp(a[0]), ulp(a[1])),
            }
        };
        Some(State {
            x: row(self.x.c, b[0]),
            v: row(self.v.c, b[1]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Points of the set of `f`: a lattice of the noise symbols and the remainder at its
    /// bounds and centre.
    fn points(f: &Aff, g: &Aff) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for i in 0..=6 {
            for j in 0..=6 {
                let r = [i as f64 / 3.0 - 1.0, j as f64 / 3.0 - 1.0];
                for t in [-1.0, 0.0, 1.0] {
                    let x = f.c + f.a[0] * r[0] + f.a[1] * r[1] + t * f.e;
                    let y = g.c + g.a[0] * r[0] + g.a[1] * r[1] - t * g.e;
                    out.push((x, y));
                }
            }
        }
        out
    }

    /// Whether every kernel result `z` at the sampled points lies in the enclosure `h`: with
    /// the sample's own noise symbols, |z - c - a r| <= e, up to the rounding of the samples'
    /// own evaluation (a few ulps of the operands' magnitudes, which sampling cannot resolve;
    /// the remainders tested are of order R^2 >> 1e-15).
    fn encloses(h: &Aff, f: &Aff, g: &Aff, op: impl Fn(f64, f64) -> f64) -> bool {
        let margin = 16.0 * U * (f.mag() + 1.0) * (g.mag() + 1.0) * 4.0;
        let pts = points(f, g);
        let mut k = 0;
        for i in 0..=6 {
            for j in 0..=6 {
                let r = [i as f64 / 3.0 - 1.0, j as f64 / 3.0 - 1.0];
                for _ in 0..3 {
                    let (x, y) = pts[k];
                    k += 1;
                    let z = op(x, y);
                    let lin = h.c + h.a[0] * r[0] + h.a[1] * r[1];
                    if !((z - lin).abs() <= h.e + margin) {
                        return false;
                    }
                }
            }
        }
        true
    }

    fn form() -> impl Strategy<Value = Aff> {
        (-2.0..2.0f64, -0.3..0.3f64, -0.3..0.3f64, 0.0..1e-3f64).prop_map(|(c, a0, a1, e)| Aff {
            c,
            a: [a0, a1],
            e,
        })
    }

    proptest! {
        #[test]
        fn every_operation_encloses_the_kernel_operation(
            f in form(), g in form(), k in -3.0..3.0f64
        ) {
            prop_assert!(encloses(&f.add(g), &f, &g, |x, y| x + y));
            prop_assert!(encloses(&f.sub(g), &f, &g, |x, y| x - y));
            prop_assert!(encloses(&f.mul(g), &f, &g, |x, y| x * y));
            prop_assert!(encloses(&f.scale(k), &f, &g, |x, _| k * x));
            prop_assert!(encloses(&f.square(), &f, &g, |x, _| x * x));
            prop_assert!(encloses(&f.abs(), &f, &g, |x, _| x.abs()));
            let mag = f.mag();
            for (x, _) in points(&f, &g) {
                prop_assert!(x.abs() <= mag);
            }
        }
    }

    /// One of the kernel's floating-point operations on two operands.
    type KernelOp<'a> = dyn Fn(f64, f64) -> f64 + 'a;

    #[test]
    fn the_rounding_terms_cover_the_kernel_on_exact_intervals() {
        // Intervals c +- e (no linear part) with e up to a few ulps of c in [1, 1.9): their ends
        // are floats, every kernel result z lies within a factor 2 of the enclosure's centre,
        // so z - c is computed exactly (Sterbenz) and the test resolves the rounding terms
        // themselves: bounds with a quarter of them fail here (checked by hand).
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let interval = |uniform: &mut dyn FnMut() -> f64| {
            let c = 1.0 + 0.9 * uniform();
            let e = 8.0 * U * c * uniform();
            let (lo, hi) = (c - e, c + e);
            // The set's half-width: the larger distance of the rounded ends (exact).
            let e = (hi - c).max(c - lo);
            (Aff { c, a: [0.0; 2], e }, [lo, c, hi])
        };
        for _ in 0..20_000 {
            let (f, xs) = interval(&mut uniform);
            let (g, ys) = interval(&mut uniform);
            let k = 0.5 + uniform();
            let ops: [(Aff, &KernelOp<'_>); 5] = [
                (f.add(g), &|x, y| x + y),
                (f.sub(g), &|x, y| x - y),
                (f.mul(g), &|x, y| x * y),
                (f.scale(k), &|x, _| k * x),
                (f.square(), &|x, _| x * x),
            ];
            for (i, (h, op)) in ops.iter().enumerate() {
                for &x in &xs {
                    for &y in &ys {
                        let z = op(x, y);
                        assert!(
                            (z - h.c).abs() <= h.e,
                            "operation {i} at ({x:e}, {y:e}): |{z:e} - {:e}| > {:e}",
                            h.c,
                            h.e
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_square_is_tighter_than_the_product_and_exact_at_a_point() {
        // x in 0.5 + 0.1 r1: x^2 in [0.16, 0.36]; the product's remainder is 0.01 (R^2), the
        // square's 0.005 (R^2 / 2) around the centre 0.255, plus rounding and the widening of
        // every bound by 2^-40 (relative 1e-12).
        let x = Aff {
            c: 0.5,
            a: [0.1, 0.0],
            e: 0.0,
        };
        let (p, s) = (x.mul(x), x.square());
        assert!((p.e - 0.01).abs() < 1e-13, "{}", p.e);
        assert!(
            (s.e - 0.005).abs() < 1e-13 && (s.c - 0.255).abs() < 1e-13,
            "{s:?}"
        );
        // A point: the enclosure of 3^2 is 9 within rounding (a few ulps of 9).
        let q = Aff::constant(3.0).square();
        assert!(q.c == 9.0 && q.e < 1e-14, "{q:?}");
    }
}
