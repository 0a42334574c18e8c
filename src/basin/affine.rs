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

/// The numbers an affine form is made of: one f64, or a [`Lanes`] of them, so that several
/// independent sets (the pieces of a subdivided region) are enclosed together, lane by lane,
/// with the operations of one set each. Every operation is the f64 operation per lane.
pub trait Num:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// The next float up ([`f64::next_up`]).
    fn next_up(self) -> Self;
    /// The next float down ([`f64::next_down`]).
    fn next_down(self) -> Self;
    /// -self where `sign` < 0, else self.
    fn flip_if_negative(self, sign: Self) -> Self;
    /// `then` where self > 0, else `otherwise` (NaN: `otherwise`).
    fn positive_or(self, then: Self, otherwise: Self) -> Self;
    /// 1 where self <= `limit`, NaN elsewhere (NaN included): multiplied into a form, it
    /// poisons the lanes that fail a test, and a poisoned lane fails every later test.
    fn within(self, limit: f64) -> Self;
}

impl Num for f64 {
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn next_up(self) -> f64 {
        f64::next_up(self)
    }
    #[inline(always)]
    fn next_down(self) -> f64 {
        f64::next_down(self)
    }
    #[inline(always)]
    fn flip_if_negative(self, sign: f64) -> f64 {
        if sign < 0.0 { -self } else { self }
    }
    #[inline(always)]
    fn positive_or(self, then: f64, otherwise: f64) -> f64 {
        if self > 0.0 { then } else { otherwise }
    }
    #[inline(always)]
    fn within(self, limit: f64) -> f64 {
        if self <= limit { 1.0 } else { f64::NAN }
    }
}

/// L independent f64 lanes: [`Num`] lane by lane (the loops vectorise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

macro_rules! lanes_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> std::ops::$tr for Lanes<L> {
            type Output = Lanes<L>;
            #[inline(always)]
            fn $f(self, o: Lanes<L>) -> Lanes<L> {
                let mut r = [0.0; L];
                for l in 0..L {
                    r[l] = self.0[l] $op o.0[l];
                }
                Lanes(r)
            }
        }
    };
}
lanes_op!(Add, add, +);
lanes_op!(Sub, sub, -);
lanes_op!(Mul, mul, *);
lanes_op!(Div, div, /);

impl<const L: usize> std::ops::Neg for Lanes<L> {
    type Output = Lanes<L>;
    #[inline(always)]
    fn neg(self) -> Lanes<L> {
        self.map(|x| -x)
    }
}

impl<const L: usize> Lanes<L> {
    /// f applied lane by lane.
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut r = [0.0; L];
        for l in 0..L {
            r[l] = f(self.0[l]);
        }
        Lanes(r)
    }

    /// f applied lane by lane to (self, a, b).
    #[inline(always)]
    fn zip3(self, a: Self, b: Self, f: impl Fn(f64, f64, f64) -> f64) -> Self {
        let mut r = [0.0; L];
        for l in 0..L {
            r[l] = f(self.0[l], a.0[l], b.0[l]);
        }
        Lanes(r)
    }
}

/// [`f64::next_up`] without branches, so that it vectorises: the bits step up by one for
/// x >= +0, down by one for x < 0; -0 and +0 give the smallest subnormal; NaN and +inf stay.
#[inline(always)]
fn next_up_bits(x: f64) -> f64 {
    const TINY_BITS: u64 = 1;
    let b = x.to_bits();
    let abs = b & !(1 << 63);
    let stepped = if b >> 63 == 0 {
        b.wrapping_add(1)
    } else {
        b.wrapping_sub(1)
    };
    let r = if abs == 0 { TINY_BITS } else { stepped };
    // NaN (abs above the infinity's bits) and +inf keep their bits.
    let keep = abs > 0x7ff0_0000_0000_0000 || b == 0x7ff0_0000_0000_0000;
    f64::from_bits(if keep { b } else { r })
}

impl<const L: usize> Num for Lanes<L> {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes([x; L])
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn next_up(self) -> Self {
        self.map(next_up_bits)
    }
    #[inline(always)]
    fn next_down(self) -> Self {
        self.map(|x| -next_up_bits(-x))
    }
    #[inline(always)]
    fn flip_if_negative(self, sign: Self) -> Self {
        self.zip3(sign, sign, |x, s, _| if s < 0.0 { -x } else { x })
    }
    #[inline(always)]
    fn positive_or(self, then: Self, otherwise: Self) -> Self {
        self.zip3(then, otherwise, |x, t, o| if x > 0.0 { t } else { o })
    }
    #[inline(always)]
    fn within(self, limit: f64) -> Self {
        self.map(|x| if x <= limit { 1.0 } else { f64::NAN })
    }
}

/// An upper bound of a non-negative sum computed in round to nearest (see [`GROW`]).
#[inline(always)]
fn up<T: Num>(x: T) -> T {
    x * T::splat(GROW)
}

/// An upper bound of a remainder computed in round to nearest: the floor [`TINY`] added, then
/// widened by [`GROW`].
#[inline(always)]
fn remainder<T: Num>(x: T) -> T {
    (x + T::splat(TINY)) * T::splat(GROW)
}

/// An upper bound of |fl(w) - w| for any real w that rounds to the float z (round to nearest):
/// the spacing of the floats just above |z|. Infinite or NaN for z infinite or NaN.
#[inline(always)]
pub fn ulp<T: Num>(z: T) -> T {
    let a = z.abs();
    a.next_up() - a
}

/// a + b rounded up (a, b >= 0).
#[inline(always)]
pub fn add_up<T: Num>(a: T, b: T) -> T {
    (a + b).next_up()
}

/// a * b rounded up (a, b >= 0).
#[inline(always)]
pub fn mul_up<T: Num>(a: T, b: T) -> T {
    (a * b).next_up()
}

/// a / b rounded up (a >= 0, b > 0).
#[inline(always)]
pub fn div_up<T: Num>(a: T, b: T) -> T {
    (a / b).next_up()
}

/// An affine form c + a[0] r1 + a[1] r2 + [-e, e] (of one set, or of one set per lane).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aff<T = f64> {
    pub c: T,
    pub a: [T; 2],
    pub e: T,
}

impl<T: Num> Aff<T> {
    /// A constant (an exact float).
    #[inline(always)]
    pub fn constant(c: f64) -> Aff<T> {
        let z = T::splat(0.0);
        Aff {
            c: T::splat(c),
            a: [z; 2],
            e: z,
        }
    }

    /// Radius of the noise part, an upper bound.
    #[inline(always)]
    pub fn radius(&self) -> T {
        up(self.a[0].abs() + self.a[1].abs() + self.e)
    }

    /// An upper bound of |x| over the set.
    #[inline(always)]
    pub fn mag(&self) -> T {
        up(self.c.abs() + self.a[0].abs() + self.a[1].abs() + self.e)
    }

    /// Exact negation.
    #[inline(always)]
    pub fn neg(self) -> Aff<T> {
        Aff {
            c: -self.c,
            a: [-self.a[0], -self.a[1]],
            e: self.e,
        }
    }

    /// The form times `m` lane by lane (1 keeps a lane, NaN poisons it; see [`Num::within`]).
    #[inline(always)]
    pub fn poison(self, m: T) -> Aff<T> {
        Aff {
            c: self.c * m,
            a: [self.a[0] * m, self.a[1] * m],
            e: self.e * m,
        }
    }

    /// A form with centre `c`, linear part `a` (all as computed, in round to nearest) and the
    /// remainder `prop` propagated from the operands: the remainder becomes
    /// `prop (1 + U) + 2 U s`, s = |c| + |a0| + |a1| + `terms`, bounded by [`remainder`]. One
    /// U s covers the rounding of the form's own floats (c, a and the products in `terms`, each
    /// within u of its value), the other U (s + prop) the kernel's own rounding of its result,
    /// whose exact value the form encloses (within u |z|, z bounded by the form's magnitude).
    #[inline(always)]
    fn with_rounding(c: T, a: [T; 2], prop: T, terms: T) -> Aff<T> {
        let s = c.abs() + a[0].abs() + a[1].abs() + terms;
        Aff {
            c,
            a,
            e: remainder(prop + T::splat(U) * (prop + s + s)),
        }
    }

    /// The kernel's fl(x + y).
    #[inline(always)]
    pub fn add(self, o: Aff<T>) -> Aff<T> {
        let c = self.c + o.c;
        let a = [self.a[0] + o.a[0], self.a[1] + o.a[1]];
        Aff::with_rounding(c, a, self.e + o.e, T::splat(0.0))
    }

    /// The kernel's fl(x - y).
    #[inline(always)]
    pub fn sub(self, o: Aff<T>) -> Aff<T> {
        self.add(o.neg())
    }

    /// The kernel's fl(k x) for a float constant k.
    #[inline(always)]
    pub fn scale(self, k: f64) -> Aff<T> {
        let kk = T::splat(k);
        let c = kk * self.c;
        let a = [kk * self.a[0], kk * self.a[1]];
        Aff::with_rounding(c, a, T::splat(k.abs()) * self.e, T::splat(0.0))
    }

    /// The kernel's fl(x y): linear part cx ay + cy ax, remainder
    /// |cx| ey + |cy| ex + (Rx + ex)(Ry + ey) (R: radius of the linear part).
    #[inline(always)]
    pub fn mul(self, o: Aff<T>) -> Aff<T> {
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
    #[inline(always)]
    pub fn square(self) -> Aff<T> {
        let cc = self.c * self.c;
        let r = up(self.a[0].abs() + self.a[1].abs());
        let h = T::splat(0.5) * (r * r);
        let c = cc + h;
        let twice = T::splat(2.0) * self.c;
        let a = [twice * self.a[0], twice * self.a[1]];
        let prop = h + (T::splat(2.0) * (self.c.abs() + r) * self.e + self.e * self.e);
        Aff::with_rounding(c, a, prop, cc + h)
    }

    /// |x| (exact in the kernel, no rounding): x itself where the set has one sign; across 0,
    /// |x| in sgn(c) x + [0, 2 d], d = radius - |c|, enclosed as sgn(c) x + d + [-d, d].
    #[inline(always)]
    pub fn abs(self) -> Aff<T> {
        let m = self.radius();
        let s = Aff {
            c: self.c.flip_if_negative(self.c),
            a: [
                self.a[0].flip_if_negative(self.c),
                self.a[1].flip_if_negative(self.c),
            ],
            e: self.e,
        };
        let d = (m - s.c).next_up();
        let c = s.c + d;
        let e = add_up(add_up(s.e, d), ulp(c));
        Aff {
            c: d.positive_or(c, s.c),
            a: s.a,
            e: d.positive_or(e, s.e),
        }
    }
}

/// A set of states: the two components share the noise symbols.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<T = f64> {
    pub x: Aff<T>,
    pub v: Aff<T>,
}

/// Rigorous lower bound of |det| of the 2 x 2 matrix [[a, b], [c, d]] (0 when not certain).
#[inline(always)]
pub fn det_lower<T: Num>(m: [[T; 2]; 2]) -> T {
    let p = m[0][0] * m[1][1];
    let q = m[0][1] * m[1][0];
    let d = p - q;
    let err = add_up(add_up(ulp(p), ulp(q)), ulp(d));
    let lo = (d.abs() - err).next_down();
    lo.positive_or(lo, T::splat(0.0))
}

impl<T: Num> State<T> {
    /// The linear part [[x.a], [v.a]].
    #[inline(always)]
    pub fn matrix(&self) -> [[T; 2]; 2] {
        [self.x.a, self.v.a]
    }

    /// Both components times `m` (see [`Aff::poison`]).
    #[inline(always)]
    pub fn poison(self, m: T) -> State<T> {
        State {
            x: self.x.poison(m),
            v: self.v.poison(m),
        }
    }

    /// Lohner's step: absorb the interval remainders into the parallelogram, c + B r + t with
    /// |t| <= e lies in c + B diag(1 + w) r', w = |B^-1| e; the rounding of the rescaled B is
    /// the new (tiny) remainder. A set whose B is not certainly invertible comes out NaN
    /// (poisoned, [`Num::within`]): it fails every later test.
    #[inline(always)]
    pub fn absorb_lanes(self) -> State<T> {
        let b = self.matrix();
        let det = det_lower(b);
        let (ex, ev) = (self.x.e, self.v.e);
        // adj B = [[b11, -b01], [-b10, b00]]. A det of 0 makes w infinite (or NaN).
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
        let one = T::splat(1.0);
        let s = [add_up(one, w[0]), add_up(one, w[1])];
        // Finite scale factors pass; infinite or NaN ones poison the lane.
        let ok = (s[0] + s[1]).within(f64::MAX);
        let row = |c: T, a: [T; 2]| {
            let a = [a[0] * s[0], a[1] * s[1]];
            Aff {
                c,
                a,
                e: add_up(ulp(a[0]), ulp(a[1])),
            }
        };
        State {
            x: row(self.x.c, b[0]),
            v: row(self.v.c, b[1]),
        }
        .poison(ok)
    }
}

impl State {
    /// [`State::absorb_lanes`] of one set: None if B is not certainly invertible.
    #[cfg(test)]
    pub fn absorb(self) -> Option<State> {
        let t = self.absorb_lanes();
        t.x.e.is_finite().then_some(t)
    }
}

impl<const L: usize> State<Lanes<L>> {
    /// The set of lane `l`.
    pub fn lane(&self, l: usize) -> State {
        let one = |f: &Aff<Lanes<L>>| Aff {
            c: f.c.0[l],
            a: [f.a[0].0[l], f.a[1].0[l]],
            e: f.e.0[l],
        };
        State {
            x: one(&self.x),
            v: one(&self.v),
        }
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
        let q = Aff::<f64>::constant(3.0).square();
        assert!(q.c == 9.0 && q.e < 1e-14, "{q:?}");
    }
}
