//! The monotone cubic interpolant of a GZ table (Fritsch & Carlson 1980), for criteria and weather.

/// Monotone piecewise cubic Hermite interpolant (Fritsch & Carlson 1980; derivatives by the
/// weighted harmonic mean of Fritsch & Butland 1984, as in SciPy's `PchipInterpolator`): it
/// never overshoots the table, so a criterion is not passed by an invented bump.
#[derive(Debug, Clone)]
pub(crate) struct Pchip {
    pub(crate) x: Vec<f64>,
    pub(crate) y: Vec<f64>,
    pub(crate) d: Vec<f64>,
}

impl Pchip {
    /// From a table, adding (0, 0) when it starts above 0: GZ(0) = 0 for an upright ship is a
    /// fact, not an extrapolation.
    pub(crate) fn with_origin(heel: &[f64], gz: &[f64]) -> Pchip {
        let n = heel.len().min(gz.len());
        let mut x = Vec::with_capacity(n + 1);
        let mut y = Vec::with_capacity(n + 1);
        if heel.first().is_none_or(|&h| h > 0.0) {
            x.push(0.0);
            y.push(0.0);
        }
        x.extend_from_slice(&heel[..n]);
        y.extend_from_slice(&gz[..n]);
        Pchip::new(x, y)
    }

    pub(crate) fn new(x: Vec<f64>, y: Vec<f64>) -> Pchip {
        let n = x.len();
        let mut d = vec![0.0; n];
        if n >= 2 {
            let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
            let delta: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
            if n == 2 {
                d[0] = delta[0];
                d[1] = delta[0];
            } else {
                for k in 1..n - 1 {
                    if delta[k - 1] * delta[k] > 0.0 {
                        let w1 = 2.0 * h[k] + h[k - 1];
                        let w2 = h[k] + 2.0 * h[k - 1];
                        d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
                    }
                }
                d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
                d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
            }
        }
        Pchip { x, y, d }
    }

    pub(crate) fn end(&self) -> f64 {
        self.x.last().copied().unwrap_or(0.0)
    }

    /// Index k of the interval [x_k, x_k+1] holding t (clamped to the table).
    pub(crate) fn interval(&self, t: f64) -> usize {
        let k = self.x.partition_point(|&xi| xi <= t);
        k.saturating_sub(1).min(self.x.len().saturating_sub(2))
    }

    /// Cubic of interval k in s = (t - x_k)/h: coefficients [a0, a1, a2, a3].
    pub(crate) fn cubic(&self, k: usize) -> (f64, [f64; 4]) {
        let h = self.x[k + 1] - self.x[k];
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let (m0, m1) = (h * self.d[k], h * self.d[k + 1]);
        (
            h,
            [
                y0,
                m0,
                -3.0 * y0 - 2.0 * m0 + 3.0 * y1 - m1,
                2.0 * y0 + m0 - 2.0 * y1 + m1,
            ],
        )
    }

    pub(crate) fn eval(&self, t: f64) -> f64 {
        if self.x.len() < 2 {
            return self.y.first().copied().unwrap_or(0.0);
        }
        let k = self.interval(t);
        let (h, a) = self.cubic(k);
        let s = (t - self.x[k]) / h;
        ((a[3] * s + a[2]) * s + a[1]) * s + a[0]
    }

    /// Exact integral of interval k's cubic from x_k to x_k + s h.
    pub(crate) fn partial(&self, k: usize, s: f64) -> f64 {
        let (h, a) = self.cubic(k);
        h * s * (a[0] + s * (a[1] / 2.0 + s * (a[2] / 3.0 + s * a[3] / 4.0)))
    }

    /// Exact integral of the interpolant from x_0 to t.
    pub(crate) fn primitive(&self, t: f64) -> f64 {
        if self.x.len() < 2 {
            return 0.0;
        }
        let k = self.interval(t);
        let whole: f64 = (0..k).map(|i| self.partial(i, 1.0)).sum();
        whole + self.partial(k, (t - self.x[k]) / (self.x[k + 1] - self.x[k]))
    }

    pub(crate) fn integral(&self, a: f64, b: f64) -> f64 {
        self.primitive(b) - self.primitive(a)
    }

    /// (t, value) of the maximum over [a, b] within the table: ends, knots and the stationary
    /// points of each cubic piece (roots of its quadratic derivative).
    pub(crate) fn max_on(&self, a: f64, b: f64) -> (f64, f64) {
        let mut best = (a, self.eval(a));
        let mut consider = |t: f64| {
            let v = self.eval(t);
            if v > best.1 {
                best = (t, v);
            }
        };
        consider(b);
        if self.x.len() < 2 {
            return best;
        }
        for k in 0..self.x.len() - 1 {
            let (x0, x1) = (self.x[k], self.x[k + 1]);
            if x1 < a || x0 > b {
                continue;
            }
            if x0 > a {
                consider(x0);
            }
            let (h, c) = self.cubic(k);
            for s in quadratic_roots(3.0 * c[3], 2.0 * c[2], c[1]) {
                let t = x0 + s * h;
                if (0.0..=1.0).contains(&s) && t >= a && t <= b {
                    consider(t);
                }
            }
        }
        best
    }
}

impl Pchip {
    /// Slope of the interpolant at t, per rad.
    pub(crate) fn slope(&self, t: f64) -> f64 {
        if self.x.len() < 2 {
            return 0.0;
        }
        let k = self.interval(t);
        let (h, a) = self.cubic(k);
        let s = (t - self.x[k]) / h;
        (a[1] + s * (2.0 * a[2] + 3.0 * s * a[3])) / h
    }

    /// (t, value) of the maximum of the interpolant minus `shift` sin(t) over [a, b]: ends,
    /// knots, and the stationary points of each piece (its slope scanned on a fine grid for a
    /// change from rising to falling, then bisected to machine precision).
    pub(crate) fn shifted_max_on(&self, shift: f64, a: f64, b: f64) -> (f64, f64) {
        const CELLS_PER_PIECE: usize = 64;
        let value = |t: f64| self.eval(t) - shift * t.sin();
        let slope = |t: f64| self.slope(t) - shift * t.cos();
        let mut best = (a, value(a));
        let mut consider = |t: f64| {
            let v = value(t);
            if v > best.1 {
                best = (t, v);
            }
        };
        consider(b);
        if self.x.len() < 2 || b <= a {
            return best;
        }
        for k in 0..self.x.len() - 1 {
            let (lo, hi) = (self.x[k].max(a), self.x[k + 1].min(b));
            if hi <= lo {
                continue;
            }
            consider(lo);
            let h = (hi - lo) / CELLS_PER_PIECE as f64;
            let mut t0 = lo;
            let mut s0 = slope(lo + 1e-12 * h);
            for i in 1..=CELLS_PER_PIECE {
                let t1 = if i == CELLS_PER_PIECE {
                    hi
                } else {
                    lo + i as f64 * h
                };
                // Inside the piece: at a knot the slope of the next piece may differ.
                let s1 = slope(t1 - 1e-12 * h);
                if s0 > 0.0 && s1 <= 0.0 {
                    let (mut l, mut r) = (t0, t1);
                    loop {
                        let m = 0.5 * (l + r);
                        if m <= l || m >= r {
                            break;
                        }
                        if slope(m) > 0.0 {
                            l = m;
                        } else {
                            r = m;
                        }
                    }
                    consider(l);
                }
                t0 = t1;
                s0 = s1;
            }
        }
        best
    }
}

/// Three-point one-sided end derivative with the shape-preserving limits of Fritsch-Carlson.
pub(crate) fn end_slope(h0: f64, h1: f64, del0: f64, del1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * del0 - h0 * del1) / (h0 + h1);
    if d.signum() != del0.signum() || del0 == 0.0 {
        0.0
    } else if del0.signum() != del1.signum() && d.abs() > 3.0 * del0.abs() {
        3.0 * del0
    } else {
        d
    }
}

/// Real roots of a x^2 + b x + c (any of a, b may be zero).
pub(crate) fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a == 0.0 {
        return if b == 0.0 { vec![] } else { vec![-c / b] };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return vec![];
    }
    // Citardauq form for the second root avoids cancellation.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return vec![0.0];
    }
    vec![q / a, c / q]
}
