//! Bracketed root finders for the hull balances: a safeguarded Newton step (the derivative of a
//! volume with respect to the waterline height is the waterplane area, known exactly) and Brent's
//! method where no derivative is at hand (the trim balance). Both keep a sign-changing bracket,
//! so they cannot diverge, and stop on a fixed iteration budget: deterministic and panic-free.

/// A root of `f` in [lo, hi] given f(lo) <= 0 <= f(hi) and a nondecreasing f, from `start`.
/// `f` returns (value, derivative). Newton steps that leave the bracket or stall are replaced by
/// bisection. Stops when |f| <= `ftol`, when the bracket is narrower than `xtol`, or after 200
/// steps (bisection alone needs about 60 on doubles).
pub(crate) fn newton_bracketed(
    mut f: impl FnMut(f64) -> (f64, f64),
    mut lo: f64,
    mut hi: f64,
    start: f64,
    xtol: f64,
    ftol: f64,
) -> f64 {
    let mut x = if start > lo && start < hi {
        start
    } else {
        0.5 * (lo + hi)
    };
    // As Numerical Recipes' rtsafe: bisect when Newton would leave the bracket, is undefined,
    // or the step before did not shrink fast enough (|2 f| > |dx_old f'|, near a kink).
    let mut dx_old = hi - lo;
    for _ in 0..200 {
        let (fx, dfx) = f(x);
        if fx.abs() <= ftol {
            return x;
        }
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if hi - lo <= xtol {
            return 0.5 * (lo + hi);
        }
        let newton = x - fx / dfx;
        let next = if dfx > 0.0
            && newton > lo
            && newton < hi
            && (2.0 * fx).abs() <= (dx_old * dfx).abs()
        {
            newton
        } else {
            0.5 * (lo + hi)
        };
        dx_old = next - x;
        if dx_old.abs() <= 0.5 * xtol {
            return next;
        }
        x = next;
    }
    x
}

/// Brent's method (inverse quadratic interpolation, secant and bisection) for a root of `f` in
/// [a, b] with f(a) and f(b) of opposite signs (or one zero). Returns the root to within `xtol`,
/// or the best point after 200 evaluations. Errors of `f` are passed through.
pub(crate) fn brent<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    xtol: f64,
) -> Result<f64, E> {
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_finders_reach_a_known_root() {
        // x^3 = 2 on [0, 3]: the cube root of 2.
        let root = 2f64.cbrt();
        let x = newton_bracketed(
            |x| (x * x * x - 2.0, 3.0 * x * x),
            0.0,
            3.0,
            0.0,
            1e-15,
            0.0,
        );
        assert!((x - root).abs() < 1e-14, "{x}");
        let x = brent::<()>(|x| Ok(x * x * x - 2.0), 0.0, 3.0, -2.0, 25.0, 1e-15).unwrap();
        assert!((x - root).abs() < 1e-14, "{x}");
        // A flat start (f' = 0 at lo) and a kink: bisection takes over.
        let g = |x: f64| {
            if x < 1.0 { (-1.0, 0.0) } else { (x - 1.5, 1.0) }
        };
        let x = newton_bracketed(g, 0.0, 4.0, 0.0, 1e-14, 0.0);
        assert!((x - 1.5).abs() < 1e-13, "{x}");
    }
}
