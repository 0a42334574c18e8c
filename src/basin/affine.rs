//! Outward-rounded affine arithmetic for sets of roll states: affine forms with two shared noise
//! symbols and an interval remainder, every bound rounded up with `f64::next_up` (Comba & Stolfi;
//! de Figueiredo & Stolfi's remainder; Lohner's wrapping in [`State::absorb`]). The numbers
//! below the enclosures of [`super::enclose`] and the trapping regions of [`super::region`].

// `!(a <= b)` on purpose throughout: a NaN anywhere must reject, never certify.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// Unit roundoff of round-to-nearest f64 doubled: a margin of one ulp per operation.
const U: f64 = f64::EPSILON;
/// Bound of the absolute rounding error of a result in the subnormal range.
const ETA: f64 = f64::MIN_POSITIVE * f64::EPSILON;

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

    /// Radius of the noise part, rounded up.
    #[inline]
    pub fn radius(&self) -> f64 {
        add_up(add_up(self.a[0].abs(), self.a[1].abs()), self.e)
    }

    /// An upper bound of |x| over the set.
    #[inline]
    pub fn mag(&self) -> f64 {
        add_up(self.c.abs(), self.radius())
    }

    /// Widen by the rounding of the kernel's own operation whose exact result this encloses.
    #[inline]
    fn rounded(mut self) -> Aff {
        self.e = add_up(add_up(self.e, mul_up(U, self.mag())), ETA);
        self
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

    /// The kernel's fl(x + y).
    #[inline]
    pub fn add(self, o: Aff) -> Aff {
        let c = self.c + o.c;
        let a0 = self.a[0] + o.a[0];
        let a1 = self.a[1] + o.a[1];
        let err = add_up(add_up(ulp(c), ulp(a0)), ulp(a1));
        Aff {
            c,
            a: [a0, a1],
            e: add_up(add_up(self.e, o.e), err),
        }
        .rounded()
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
        let a0 = k * self.a[0];
        let a1 = k * self.a[1];
        let err = add_up(add_up(ulp(c), ulp(a0)), ulp(a1));
        Aff {
            c,
            a: [a0, a1],
            e: add_up(mul_up(k.abs(), self.e), err),
        }
        .rounded()
    }

    /// The kernel's fl(x y): linear part cx ay + cy ax, remainder
    /// |cx| ey + |cy| ex + (Rx + ex)(Ry + ey) (R: radius of the linear part).
    #[inline]
    pub fn mul(self, o: Aff) -> Aff {
        let c = self.c * o.c;
        let mut err = ulp(c);
        let mut a = [0.0; 2];
        for i in 0..2 {
            let p = self.c * o.a[i];
            let q = o.c * self.a[i];
            a[i] = p + q;
            err = add_up(err, add_up(add_up(ulp(p), ulp(q)), ulp(a[i])));
        }
        let rx = add_up(self.a[0].abs(), self.a[1].abs());
        let ry = add_up(o.a[0].abs(), o.a[1].abs());
        let quad = mul_up(add_up(rx, self.e), add_up(ry, o.e));
        let cross = add_up(mul_up(self.c.abs(), o.e), mul_up(o.c.abs(), self.e));
        Aff {
            c,
            a,
            e: add_up(add_up(quad, cross), err),
        }
        .rounded()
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
