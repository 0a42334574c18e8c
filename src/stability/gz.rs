//! Righting-lever curves (docs/method.md section 2): the odd polynomial type, the least-squares fit
//! of a GZ table with c1 pinned to GM, the angle of vanishing stability, and the IMO minimum
//! ship's polynomial solved from the chosen criteria.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::Result;
use crate::input_err;
use crate::numbers::short;
use crate::rulebook::Criterion;
use crate::ship::{GzInput, TableSource};

/// Grid cells scanned for the first sign change in (0, pi). Fine enough that two roots of a
/// degree-9 curve closer than 0.04 deg are the only ones that could slip through together.
const ROOT_SCAN_CELLS: usize = 20_000;

/// Condition number above which the criteria matrix is treated as singular (docs/method.md 2.2).
const MAX_CONDITION: f64 = 1e12;

/// A fit's vanishing angle may lie at most this factor beyond the last table heel when the
/// table itself never reaches GZ = 0 (beyond that the angle is extrapolation, not data).
const MAX_EXTRAPOLATION_FACTOR: f64 = 1.5;

/// How far the fit's vanishing angle may fall short of the table's last positive GZ before that
/// is an input error rather than a warning, rad (1 deg).
const VANISHING_SLACK: f64 = std::f64::consts::PI / 180.0;

/// Largest distance between the fit's vanishing angle and the table's own zero crossing, rad.
const MAX_ROOT_MISMATCH: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// GZ(phi) = c1 phi + c3 phi^3 + ... (GZ in m, phi in rad). `coefficients[i]` is c_(2i+1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OddPolynomial {
    /// c1, c3, c5, ...
    pub coefficients: Vec<f64>,
}

impl OddPolynomial {
    /// From odd coefficients c1, c3, ...
    pub fn new(coefficients: Vec<f64>) -> Self {
        OddPolynomial { coefficients }
    }

    /// GZ(phi), m.
    pub fn eval(&self, phi: f64) -> f64 {
        // Horner in phi^2, then one factor phi: odd by construction.
        let p2 = phi * phi;
        phi * self
            .coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, &c| acc * p2 + c)
    }

    /// dGZ/dphi, m/rad.
    pub fn slope(&self, phi: f64) -> f64 {
        let p2 = phi * phi;
        self.coefficients
            .iter()
            .enumerate()
            .rev()
            .fold(0.0, |acc, (i, &c)| acc * p2 + (2 * i + 1) as f64 * c)
    }

    /// Highest power n (odd).
    pub fn degree(&self) -> usize {
        2 * self.coefficients.len() - 1
    }

    /// Integral of GZ from a to b (rad), m rad.
    pub fn area(&self, a: f64, b: f64) -> f64 {
        self.antiderivative(b) - self.antiderivative(a)
    }

    /// The even antiderivative sum c_j phi^(j+1)/(j+1), zero at 0.
    fn antiderivative(&self, phi: f64) -> f64 {
        let p2 = phi * phi;
        p2 * self
            .coefficients
            .iter()
            .enumerate()
            .rev()
            .fold(0.0, |acc, (i, &c)| acc * p2 + c / (2 * i + 2) as f64)
    }

    /// First positive root in (0, pi), rad, if any.
    ///
    /// Scans a fine grid for the first change of sign away from the sign the curve has just
    /// above 0, then bisects to machine precision. A root where the curve only touches zero
    /// without crossing is not a loss of stability and is not reported.
    pub fn vanishing_angle(&self) -> Option<f64> {
        // The sign just above 0 is the sign of the lowest non-zero coefficient; taking it from
        // the coefficients avoids missing a root inside the first grid cell.
        let initial = self.coefficients.iter().copied().find(|&c| c != 0.0)?;
        let positive = initial > 0.0;
        let same_side = |v: f64| if positive { v > 0.0 } else { v < 0.0 };
        let h = std::f64::consts::PI / ROOT_SCAN_CELLS as f64;
        let mut lo = 0.0;
        for k in 1..=ROOT_SCAN_CELLS {
            let x = k as f64 * h;
            let v = self.eval(x);
            if v == 0.0 {
                return Some(x);
            }
            if !same_side(v) {
                return Some(self.bisect(lo, x, positive));
            }
            lo = x;
        }
        None
    }

    /// Bisection on [lo, hi] where the curve is on the initial side at lo and not at hi.
    fn bisect(&self, mut lo: f64, mut hi: f64, positive: bool) -> f64 {
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return hi;
            }
            let v = self.eval(mid);
            if v == 0.0 {
                return mid;
            }
            if (v > 0.0) == positive {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
}

/// A GZ curve ready for the roll model, with how it was obtained.
#[derive(Debug, Clone, Serialize)]
pub struct GzCurve {
    /// The polynomial.
    pub polynomial: OddPolynomial,
    /// Angle of vanishing stability, rad.
    #[serde(rename = "phi_v_rad")]
    pub phi_v: f64,
    /// How it was obtained, in words (e.g. "least-squares odd fit of degree 5, c1 pinned to GM").
    pub source: String,
    /// RMS residual of the fit against the table, m (table fits only).
    #[serde(rename = "rms_residual_m")]
    pub rms_residual: Option<f64>,
    /// Largest absolute residual of the fit, m (table fits only).
    #[serde(rename = "max_residual_m")]
    pub max_residual: Option<f64>,
    /// 2-norm condition number of the criteria matrix (IMO curve only).
    pub condition_number: Option<f64>,
}

/// The real ship's GZ curve from the file's `[gz]` (fit with c1 = GM, or the given polynomial)
/// at a loading condition whose KG lies `kg_shift` (m) above the lever's reference KG:
/// GZ(phi) - kg_shift sin(phi) (docs/method.md section 7). `gm` is the condition's
/// GM, already moved by the same shift.
pub fn real_ship_curve(gz: &GzInput, gm: f64, kg_shift: f64) -> Result<GzCurve> {
    match gz {
        GzInput::Table {
            heel,
            gz,
            fit_degree,
            from,
        } => {
            if kg_shift == 0.0 {
                return fit_table(heel, gz, *fit_degree, gm, *from);
            }
            // The table moved to the condition's KG point by point, then fitted as if the file
            // had given it so: a file written at the new KG gives the same polynomial.
            let moved = shifted_table(heel, gz, kg_shift);
            let mut curve = fit_table(heel, &moved, *fit_degree, gm, *from)?;
            curve.source.push_str(&format!(
                "; table moved to the loading condition's KG: GZ - ({kg_shift:+.4} m) sin(phi)"
            ));
            Ok(curve)
        }
        GzInput::Polynomial(c) => {
            if kg_shift == 0.0 {
                return given_polynomial(c, gm);
            }
            let moved = subtract_sine(c, kg_shift);
            let mut curve = given_polynomial(&moved, gm)?;
            curve.source.push_str(&format!(
                "; moved to the loading condition's KG: minus ({kg_shift:+.4} m) sin(phi), sin \
                 expanded to degree {} (truncation below {SINE_TRUNCATION_M:e} m up to 180 deg)",
                2 * moved.len() - 1
            ));
            Ok(curve)
        }
    }
}

/// GZ_i - kg_shift sin(heel_i): a GZ table moved to another KG (docs/method.md, "Loading
/// condition").
pub fn shifted_table(heel: &[f64], gz: &[f64], kg_shift: f64) -> Vec<f64> {
    heel.iter()
        .zip(gz)
        .map(|(&h, &g)| g - kg_shift * h.sin())
        .collect()
}

/// Largest truncation error of the sine series in [`subtract_sine`], m, anywhere in [0, pi].
pub const SINE_TRUNCATION_M: f64 = 1e-9;

/// An odd polynomial minus `kg_shift` sin(phi), with sin expanded in its Taylor series
/// phi - phi^3/3! + ... up to the first odd degree (at least the polynomial's own) whose next
/// term, |kg_shift| pi^(n+2)/(n+2)!, is below [`SINE_TRUNCATION_M`] (the series alternates, so
/// that term bounds the error on [0, pi]). c1 drops by exactly kg_shift, as GM does.
pub fn subtract_sine(c: &[f64], kg_shift: f64) -> Vec<f64> {
    let pi = std::f64::consts::PI;
    let mut out = c.to_vec();
    // term = pi^n / n! for n = 1, 3, 5, ...
    let mut n = 1usize;
    let mut term_at_pi = pi;
    let mut factorial_sign = 1.0; // (-1)^((n-1)/2) / n!
    loop {
        let k = (n - 1) / 2;
        if out.len() <= k {
            out.push(0.0);
        }
        out[k] -= kg_shift * factorial_sign;
        let next = term_at_pi * pi * pi / ((n + 1) * (n + 2)) as f64;
        if n + 2 > 2 * c.len() - 1 && kg_shift.abs() * next < SINE_TRUNCATION_M {
            break;
        }
        factorial_sign *= -1.0 / ((n + 1) * (n + 2)) as f64;
        term_at_pi = next;
        n += 2;
    }
    out
}

fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// docs/method.md 2.1: odd least-squares fit with c1 = GM, then the plausibility checks on phi_v.
/// Messages name the keys of the table the fit came `from`.
fn fit_table(
    heel: &[f64],
    gz: &[f64],
    fit_degree: usize,
    gm: f64,
    from: TableSource,
) -> Result<GzCurve> {
    let (degree_key, table_keys) = (from.fit_degree_key(), from.table_keys());
    if heel.len() != gz.len() {
        return Err(input_err!(
            "`gz.heel_deg` has {} values but `gz.gz_m` has {}; give one GZ per heel angle",
            heel.len(),
            gz.len()
        ));
    }
    if fit_degree < 3 || fit_degree.is_multiple_of(2) {
        return Err(input_err!(
            "`{degree_key}` must be odd and at least 3 (c1 is pinned to GM, so degree 1 has no \
             free coefficient and never vanishes); found {fit_degree}"
        ));
    }
    if !(gm > 0.0 && gm.is_finite()) {
        return Err(input_err!(
            "`hull.gm_m` must be positive to fit the GZ table with c1 = GM; found {gm}"
        ));
    }
    let coefficients = least_squares_odd(heel, gz, fit_degree, Some(gm))?;
    let polynomial = OddPolynomial::new(coefficients);

    let residuals: Vec<f64> = heel
        .iter()
        .zip(gz)
        .map(|(&h, &g)| polynomial.eval(h) - g)
        .collect();
    let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt();
    let max = residuals.iter().fold(0.0_f64, |m, r| m.max(r.abs()));

    let last = *heel
        .last()
        .expect("least_squares_odd rejected an empty table");
    let last_gz = *gz.last().expect("same length as heel");
    let phi_v = polynomial.vanishing_angle().ok_or_else(|| {
        input_err!(
            "the degree-{fit_degree} fit of the GZ table (c1 pinned to GM = {gm:.4} m) never returns \
             to GZ = 0 below 180 deg; the table ends at {:.1} deg with GZ = {} m: extend \
             {table_keys} up to the angle where GZ vanishes",
            deg(last),
            short(last_gz, 4)
        )
    })?;

    let crossing = table_crossing(heel, gz);
    // The last heel of the table's initial run of positive GZ: the fit must still be positive
    // there, or it would capsize the ship where the table says it still rights itself.
    let last_positive = heel
        .iter()
        .zip(gz)
        .filter(|&(&h, _)| h > 0.0)
        .take_while(|&(_, &g)| g > 0.0)
        .last()
        .map(|(&h, &g)| (h, g));
    // Missing the table's last positive point by a fraction of a degree is a fit's rounding,
    // reported by `fit_findings`, not an abort.
    if let Some((h, g)) = last_positive
        && phi_v < h - VANISHING_SLACK
    {
        return Err(input_err!(
            "the degree-{fit_degree} fit of the GZ table vanishes at {:.1} deg, but the \
             table still has GZ = {} m at {:.1} deg; try another `{degree_key}` or add \
             points to {table_keys} where GZ falls to zero",
            deg(phi_v),
            short(g, 4),
            deg(h)
        ));
    }
    match crossing {
        Some(x) if (phi_v - x).abs() > MAX_ROOT_MISMATCH => {
            return Err(input_err!(
                "the degree-{fit_degree} fit of the GZ table vanishes at {:.1} deg, but the \
                 table's GZ changes sign at {:.1} deg (more than {:.0} deg apart); add points to \
                 {table_keys} around the angle where GZ vanishes or change `{degree_key}`",
                deg(phi_v),
                deg(x),
                deg(MAX_ROOT_MISMATCH)
            ));
        }
        None if phi_v > MAX_EXTRAPOLATION_FACTOR * last => {
            return Err(input_err!(
                "the degree-{fit_degree} fit of the GZ table vanishes at {:.1} deg, far beyond \
                 the table's last angle {:.1} deg (GZ = {} m there); extend {table_keys} up to \
                 the angle where GZ vanishes",
                deg(phi_v),
                deg(last),
                short(last_gz, 4)
            ));
        }
        _ => {}
    }

    Ok(GzCurve {
        polynomial,
        phi_v,
        source: format!(
            "least-squares odd fit of degree {fit_degree} to {} table points, c1 pinned to \
             GM = {gm:.4} m (SVD on the residual GZ - GM phi)",
            heel.len()
        ),
        rms_residual: Some(rms),
        max_residual: Some(max),
        condition_number: None,
    })
}

/// Warnings about where the fitted vanishing angle lies against the table it was fitted to (the
/// table at the loading condition's KG): beyond the table's last point (extrapolated, and
/// phi_v decides capsize), or just short of its last positive GZ. The advice names the keys of
/// the table the fit came `from`.
pub fn fit_findings(heel: &[f64], gz: &[f64], curve: &GzCurve, from: TableSource) -> Vec<String> {
    let mut out = Vec::new();
    let (Some(&last), Some(&last_gz)) = (heel.last(), gz.last()) else {
        return out;
    };
    let phi_v = curve.phi_v;
    if table_crossing(heel, gz).is_none() && phi_v > last {
        out.push(format!(
            "gz fit: phi_v = {:.2} deg lies {:.2} deg beyond the table's last point ({:.1} deg, GZ = {} m): it is extrapolated by the fit, and phi_v decides capsize; extend {} to where GZ vanishes",
            deg(phi_v),
            deg(phi_v - last),
            deg(last),
            short(last_gz, 4),
            from.table_keys()
        ));
    }
    let last_positive = heel
        .iter()
        .zip(gz)
        .filter(|&(&h, _)| h > 0.0)
        .take_while(|&(_, &g)| g > 0.0)
        .last();
    if let Some((&h, &g)) = last_positive
        && phi_v < h
    {
        out.push(format!(
            "gz fit: phi_v = {:.2} deg falls {:.2} deg short of the table's last positive point ({:.1} deg, GZ = {} m); within {:.0} deg this is accepted",
            deg(phi_v),
            deg(h - phi_v),
            deg(h),
            short(g, 4),
            deg(VANISHING_SLACK)
        ));
    }
    out
}

/// First zero crossing of the table read as a broken line (heel > 0 only), rad.
fn table_crossing(heel: &[f64], gz: &[f64]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = heel
        .iter()
        .zip(gz)
        .filter(|&(&h, _)| h > 0.0)
        .map(|(&h, &g)| (h, g))
        .collect();
    let first = *pts.first()?;
    if first.1 <= 0.0 {
        return Some(first.0);
    }
    pts.windows(2)
        .find(|w| w[1].1 <= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
}

/// Least-squares odd polynomial through (heel, gz), rad and m. With `c1 = Some(GM)` the slope at
/// 0 is pinned and only c3..cn are fitted to the residual gz - GM phi (docs/method.md 2.1).
pub(crate) fn least_squares_odd(
    heel: &[f64],
    gz: &[f64],
    degree: usize,
    c1: Option<f64>,
) -> Result<Vec<f64>> {
    let n_coef = degree.div_ceil(2);
    let first_power = if c1.is_some() { 1 } else { 0 };
    let n_free = n_coef - first_power;
    let nonzero = heel.iter().filter(|&&h| h != 0.0).count();
    if nonzero < n_free {
        return Err(input_err!(
            "`gz.heel_deg` has {nonzero} non-zero angles, but a fit of degree {degree} needs at \
             least {n_free}; add table points or lower `gz.fit_degree`"
        ));
    }
    if heel.iter().chain(gz).any(|v| !v.is_finite()) {
        return Err(input_err!(
            "`gz.heel_deg` and `gz.gz_m` must hold finite numbers"
        ));
    }
    let power = |j: usize| 2 * (j + first_power) + 1;
    // Columns scaled to unit max so high powers of small angles do not swamp the SVD.
    let scale: Vec<f64> = (0..n_free)
        .map(|j| {
            heel.iter()
                .map(|h| h.abs().powi(power(j) as i32))
                .fold(0.0, f64::max)
        })
        .collect();
    let a = DMatrix::from_fn(heel.len(), n_free, |i, j| {
        heel[i].powi(power(j) as i32) / scale[j]
    });
    let pinned = c1.unwrap_or(0.0);
    let b = DVector::from_iterator(
        heel.len(),
        heel.iter().zip(gz).map(|(&h, &g)| g - pinned * h),
    );
    let svd = a.svd(true, true);
    let s_max = svd.singular_values.max();
    let s_min = svd.singular_values.min();
    // NaN singular values fail this test too.
    if s_min.is_nan() || s_min <= s_max * 1e-13 {
        return Err(input_err!(
            "the GZ table cannot determine a fit of degree {degree} (too few distinct angles); \
             add points to `gz.heel_deg`/`gz.gz_m` or lower `gz.fit_degree`"
        ));
    }
    let x = svd
        .solve(&b, 0.0)
        .map_err(|e| crate::Error::Internal(format!("least-squares solve of the GZ fit: {e}")))?;
    let mut out = Vec::with_capacity(n_coef);
    if let Some(c) = c1 {
        out.push(c);
    }
    out.extend((0..n_free).map(|j| x[j] / scale[j]));
    Ok(out)
}

/// `gz.polynomial` used as given; c1 is expected to equal GM (noted in `source` if not).
fn given_polynomial(c: &[f64], gm: f64) -> Result<GzCurve> {
    if c.is_empty() || c.iter().any(|v| !v.is_finite()) {
        return Err(input_err!(
            "`gz.polynomial` must hold at least one finite coefficient [c1, c3, ...]; found {c:?}"
        ));
    }
    if c[0] <= 0.0 {
        return Err(input_err!(
            "`gz.polynomial` must start with a positive c1 (the slope at 0, equal to GM); found \
             c1 = {}",
            c[0]
        ));
    }
    let polynomial = OddPolynomial::new(c.to_vec());
    let phi_v = polynomial.vanishing_angle().ok_or_else(|| {
        input_err!(
            "`gz.polynomial` {c:?} has no vanishing angle below 180 deg (GZ never returns to 0); \
             give a curve that loses stability"
        )
    })?;
    let mut source = format!(
        "polynomial of degree {} given in the ship file",
        polynomial.degree()
    );
    if (c[0] - gm).abs() > 0.01 * gm.abs() {
        source.push_str(&format!(
            "; note: c1 = {} differs from GM = {gm:.4} m by {:.1} %",
            c[0],
            100.0 * (c[0] - gm) / gm
        ));
    }
    Ok(GzCurve {
        polynomial,
        phi_v,
        source,
        rms_residual: None,
        max_residual: None,
        condition_number: None,
    })
}

/// The linear row of one criterion, taken as an equality, in c1, c3, ..., c_(2k-1)
/// (docs/method.md 2.2), and its right-hand side in SI.
fn criterion_row(c: Criterion, k: usize) -> (Vec<f64>, f64) {
    let d30 = 30.0_f64.to_radians();
    let d40 = 40.0_f64.to_radians();
    let power = |i: usize| (2 * i + 1) as i32;
    let prim = |a: f64, i: usize| a.powi(power(i) + 1) / (power(i) + 1) as f64;
    let row: Vec<f64> = (0..k)
        .map(|i| match c {
            Criterion::Area0To30 => prim(d30, i),
            Criterion::Area0To40 => prim(d40, i),
            Criterion::Area30To40 => prim(d40, i) - prim(d30, i),
            Criterion::Gm => {
                if i == 0 {
                    1.0
                } else {
                    0.0
                }
            }
            Criterion::Gz30 => d30.powi(power(i)),
            // The maximum sits at the required angle: dGZ/dphi = 0 there.
            Criterion::AngleGzMax => power(i) as f64 * c.required().powi(power(i) - 1),
        })
        .collect();
    let rhs = match c {
        Criterion::AngleGzMax => 0.0,
        _ => c.required(),
    };
    (row, rhs)
}

/// The IMO minimum ship's curve: the square criteria system of docs/method.md 2.2, solved by inversion.
pub fn imo_minimum_curve(criteria: &[Criterion]) -> Result<GzCurve> {
    let ids: Vec<&str> = criteria.iter().map(|c| c.id()).collect();
    let k = criteria.len();
    if k == 0 {
        return Err(input_err!(
            "`imo.criteria` is empty; give at least one of {:?}",
            Criterion::ALL.map(|c| c.id())
        ));
    }
    let mut m = DMatrix::zeros(k, k);
    let mut v = DVector::zeros(k);
    for (r, &c) in criteria.iter().enumerate() {
        let (row, rhs) = criterion_row(c, k);
        for (j, x) in row.into_iter().enumerate() {
            m[(r, j)] = x;
        }
        v[r] = rhs;
    }
    let sv = m.clone().singular_values();
    let condition = sv.max() / sv.min();
    let singular = || {
        input_err!(
            "`imo.criteria` {ids:?} give a singular system (condition number {condition:.3e}); \
             choose criteria that fix independent properties of the curve, each once"
        )
    };
    if condition.is_nan() || condition > MAX_CONDITION {
        return Err(singular());
    }
    let inverse = m.try_inverse().ok_or_else(singular)?;
    let c = inverse * v;
    let polynomial = OddPolynomial::new(c.iter().copied().collect());
    let unphysical = |why: String| {
        input_err!(
            "`imo.criteria` {ids:?} give an unphysical curve ({why}); coefficients {:?}",
            polynomial.coefficients
        )
    };
    if polynomial.coefficients[0].is_nan() || polynomial.coefficients[0] <= 0.0 {
        return Err(unphysical(format!(
            "c1 = {:.6} is not positive",
            polynomial.coefficients[0]
        )));
    }
    let phi_v = polynomial
        .vanishing_angle()
        .ok_or_else(|| unphysical("no vanishing angle below 180 deg".into()))?;
    Ok(GzCurve {
        source: format!(
            "IMO minimum curve of degree {} from criteria {ids:?} as equalities (matrix inversion)",
            polynomial.degree()
        ),
        polynomial,
        phi_v,
        rms_residual: None,
        max_residual: None,
        condition_number: Some(condition),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    fn check_imo(criteria: &[Criterion], expected: &[f64], phi_v: f64) {
        let curve = imo_minimum_curve(criteria).expect("valid criteria set");
        assert_eq!(curve.polynomial.coefficients.len(), expected.len());
        for (c, e) in curve.polynomial.coefficients.iter().zip(expected) {
            // docs/method.md 2.2 prints 8 significant digits: 1e-6 relative.
            assert!(rel(*c, *e) < 1e-6, "coefficient {c} vs {e}");
        }
        // docs/method.md prints phi_v to 1e-5 rad.
        assert!(
            (curve.phi_v - phi_v).abs() < 1e-5,
            "phi_v {} vs {phi_v}",
            curve.phi_v
        );
        let cond = curve.condition_number.expect("IMO curve reports it");
        assert!(cond.is_finite() && cond >= 1.0);
    }

    #[test]
    fn imo_degree_3_paper_eq5() {
        // docs/method.md 2.2, first row.
        check_imo(
            &[Criterion::Area0To30, Criterion::Area0To40],
            &[0.4422670, -0.2993560],
            1.21548,
        );
    }

    #[test]
    fn imo_degree_5_with_gm() {
        // docs/method.md 2.2, second row.
        check_imo(
            &[Criterion::Area0To30, Criterion::Area0To40, Criterion::Gm],
            &[0.15, 3.0320879, -6.5618912],
            0.71214,
        );
    }

    #[test]
    fn imo_degree_9_five_criteria() {
        // docs/method.md 2.2, third row.
        check_imo(
            &[
                Criterion::Area0To30,
                Criterion::Area0To40,
                Criterion::Gm,
                Criterion::Gz30,
                Criterion::AngleGzMax,
            ],
            &[0.15, 10.126061, -96.342658, 327.57737, -363.40040],
            0.68037,
        );
    }

    #[test]
    fn imo_curve_meets_its_criteria_exactly() {
        // The solution of M c = v must satisfy every row to rounding (1e-12 m rad / m).
        let curve = imo_minimum_curve(&[
            Criterion::Area0To30,
            Criterion::Area0To40,
            Criterion::Gm,
            Criterion::Gz30,
            Criterion::AngleGzMax,
        ])
        .unwrap();
        let p = &curve.polynomial;
        let r = |d: f64| d.to_radians();
        assert!((p.area(0.0, r(30.0)) - 0.055).abs() < 1e-12);
        assert!((p.area(0.0, r(40.0)) - 0.090).abs() < 1e-12);
        assert!((p.slope(0.0) - 0.15).abs() < 1e-12);
        assert!((p.eval(r(30.0)) - 0.20).abs() < 1e-12);
        assert!(p.slope(r(25.0)).abs() < 1e-11);
    }

    #[test]
    fn imo_repeated_criterion_is_singular() {
        // Two identical rows: rank 1, so the inversion must be refused as an input error.
        let err = imo_minimum_curve(&[Criterion::Area0To30, Criterion::Area0To30]).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, crate::Error::Input(_)));
        assert!(
            msg.contains("singular") && msg.contains("area_0_30"),
            "{msg}"
        );
    }

    #[test]
    fn imo_four_criteria_of_the_note_is_unphysical() {
        // docs/method.md 2.2 note: criteria 1, 2, 5, 6 give degree 7 with a negative c1.
        let err = imo_minimum_curve(&[
            Criterion::Area0To30,
            Criterion::Area0To40,
            Criterion::Gz30,
            Criterion::AngleGzMax,
        ])
        .unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, crate::Error::Input(_)));
        assert!(
            msg.contains("unphysical") && msg.contains("c1 = -"),
            "{msg}"
        );
    }

    #[test]
    fn polynomial_eval_slope_area_analytic() {
        // GZ = phi - phi^3/6: eval, slope 1 - phi^2/2, area phi^2/2 - phi^4/24 (by hand), 1e-15.
        let p = OddPolynomial::new(vec![1.0, -1.0 / 6.0]);
        let x: f64 = 0.7;
        assert!((p.eval(x) - (x - x.powi(3) / 6.0)).abs() < 1e-15);
        assert!((p.eval(-x) + p.eval(x)).abs() < 1e-15);
        assert!((p.slope(x) - (1.0 - x * x / 2.0)).abs() < 1e-15);
        let prim = |t: f64| t * t / 2.0 - t.powi(4) / 24.0;
        assert!((p.area(0.2, x) - (prim(x) - prim(0.2))).abs() < 1e-15);
        assert_eq!(p.degree(), 3);
    }

    #[test]
    fn vanishing_angle_of_cubic_is_sqrt() {
        // c1 phi + c3 phi^3 vanishes at sqrt(-c1/c3) (docs/method.md section 6); to 1e-15 rad.
        let p = OddPolynomial::new(vec![0.44226, -0.29933]);
        let expected = (0.44226_f64 / 0.29933).sqrt();
        assert!((p.vanishing_angle().unwrap() - expected).abs() < 1e-15);
        // A hardening curve never vanishes.
        assert_eq!(OddPolynomial::new(vec![1.0, 0.5]).vanishing_angle(), None);
    }

    #[test]
    fn fit_recovers_known_odd_quintic() {
        // Samples of GZ = phi - 0.5 phi^3 + 0.05 phi^5 every 5 deg to 100 deg; the pinned fit
        // must return the same coefficients (1e-9 absolute) and a zero residual.
        let truth = OddPolynomial::new(vec![1.0, -0.5, 0.05]);
        let heel: Vec<f64> = (0..=20).map(|k| (5.0 * k as f64).to_radians()).collect();
        let gz: Vec<f64> = heel.iter().map(|&h| truth.eval(h)).collect();
        let input = GzInput::Table {
            heel,
            gz,
            fit_degree: 5,
            from: TableSource::Gz,
        };
        let curve = real_ship_curve(&input, 1.0, 0.0).unwrap();
        for (c, e) in curve
            .polynomial
            .coefficients
            .iter()
            .zip(&truth.coefficients)
        {
            assert!((c - e).abs() < 1e-9, "{c} vs {e}");
        }
        assert!(curve.rms_residual.unwrap() < 1e-12);
        // Root of 1 - 0.5 x + 0.05 x^2 in x = phi^2 (by hand): x = 5 - sqrt(5).
        let phi_v = (5.0 - 5.0_f64.sqrt()).sqrt();
        assert!((curve.phi_v - phi_v).abs() < 1e-9);
    }

    fn coaster_52m() -> (Vec<f64>, Vec<f64>) {
        // ships/coaster52.toml: the published Maxsurf output, 52 m coaster, full load.
        let heel = [0.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0]
            .map(|d: f64| d.to_radians())
            .to_vec();
        let gz = vec![0.000, 0.139, 0.273, 0.518, 0.598, 0.507, 0.327, 0.102];
        (heel, gz)
    }

    #[test]
    fn coaster_fit_pins_slope_to_gm() {
        let (heel, gz) = coaster_52m();
        let curve = real_ship_curve(
            &GzInput::Table {
                heel: heel.clone(),
                gz: gz.clone(),
                fit_degree: 5,
                from: TableSource::Gz,
            },
            1.598,
            0.0,
        )
        .unwrap();
        // Pinned: the slope at 0 is GM exactly (c1 is not fitted).
        assert_eq!(curve.polynomial.slope(0.0), 1.598);
        // docs/method.md 2.1: the unpinned quintic slope is about 1.74 (+-0.01).
        let free = OddPolynomial::new(least_squares_odd(&heel, &gz, 5, None).unwrap());
        assert!((free.slope(0.0) - 1.74).abs() < 0.01, "{}", free.slope(0.0));
        // The table's last point is 0.102 m at 60 deg, so the fit vanishes beyond 60 deg but
        // well within 1.5 x 60 deg.
        assert!(curve.phi_v > 60f64.to_radians() && curve.phi_v < 90f64.to_radians());
        let rms = curve.rms_residual.unwrap();
        let max = curve.max_residual.unwrap();
        // Measured: rms 0.0208 m, max 0.0446 m (pinning costs accuracy near the GZ peak);
        // bounds of 0.025 / 0.05 m catch a regression of the fit.
        assert!(
            rms > 0.0 && rms < 0.025 && max < 0.05,
            "rms {rms} max {max}"
        );
        // Measured phi_v 64.09 deg (to 0.01 deg).
        assert!(
            (curve.phi_v.to_degrees() - 64.09).abs() < 0.01,
            "{}",
            curve.phi_v
        );
    }

    #[test]
    fn table_that_stops_early_is_an_input_error() {
        // A table to 20 deg only: any fit root would be extrapolation far beyond it.
        let heel = [0.0, 5.0, 10.0, 15.0, 20.0]
            .map(|d: f64| d.to_radians())
            .to_vec();
        let gz = vec![0.0, 0.09, 0.18, 0.26, 0.33];
        let err = real_ship_curve(
            &GzInput::Table {
                heel,
                gz,
                fit_degree: 5,
                from: TableSource::Gz,
            },
            1.0,
            0.0,
        )
        .unwrap_err();
        assert!(matches!(err, crate::Error::Input(_)));
        assert!(err.to_string().contains("gz.heel_deg"), "{err}");
    }

    #[test]
    fn given_polynomial_notes_gm_mismatch() {
        // c1 = 0.5 against GM 0.44: 13.6 % off, noted, not an error; phi_v = sqrt(0.5/0.3).
        let curve = real_ship_curve(&GzInput::Polynomial(vec![0.5, -0.3]), 0.44, 0.0).unwrap();
        assert!(curve.source.contains("differs from GM"));
        assert!((curve.phi_v - (0.5_f64 / 0.3).sqrt()).abs() < 1e-15);
        let same =
            real_ship_curve(&GzInput::Polynomial(vec![0.44226, -0.29933]), 0.44226, 0.0).unwrap();
        assert!(!same.source.contains("differs"));
        assert!(real_ship_curve(&GzInput::Polynomial(vec![0.5, 0.3]), 0.5, 0.0).is_err());
    }

    #[test]
    fn a_polynomial_moves_with_kg_by_the_sine_series() {
        // GZ = 0.9 phi - 0.5 phi^3 at KG_ref, KG raised by 0.3 m: the moved polynomial must equal
        // GZ - 0.3 sin(phi) within the stated truncation on [0, pi], and c1 = GM - 0.3 exactly.
        let c = [0.9, -0.5];
        let moved = subtract_sine(&c, 0.3);
        assert_eq!(moved[0], 0.9 - 0.3);
        let p = OddPolynomial::new(moved.clone());
        let q = OddPolynomial::new(c.to_vec());
        for k in 0..=180 {
            let phi = (k as f64).to_radians();
            let want = q.eval(phi) - 0.3 * phi.sin();
            assert!(
                (p.eval(phi) - want).abs() < 2.0 * SINE_TRUNCATION_M,
                "{k} deg"
            );
        }
        // Areas follow -dKG (1 - cos phi) (docs/method.md section 7).
        let a30 = 30f64.to_radians();
        let d = p.area(0.0, a30) - q.area(0.0, a30);
        assert!((d + 0.3 * (1.0 - a30.cos())).abs() < 1e-9, "{d}");
        // Through real_ship_curve: the given GM is the condition's; no "differs" note.
        let curve = real_ship_curve(&GzInput::Polynomial(c.to_vec()), 0.6, 0.3).unwrap();
        assert!(!curve.source.contains("differs"), "{}", curve.source);
        assert!(curve.source.contains("sin(phi)"), "{}", curve.source);
        // Lower KG: phi_v rises (GZ + 0.2 sin(phi) has its root beyond sqrt(0.9 / 0.5)).
        let lower = real_ship_curve(&GzInput::Polynomial(c.to_vec()), 1.1, -0.2).unwrap();
        assert!(lower.phi_v > (0.9_f64 / 0.5).sqrt());
        assert!(lower.polynomial.eval(lower.phi_v).abs() < 1e-9);
    }

    #[test]
    fn a_table_moves_with_kg_point_by_point() {
        // The table fitted at KG + 0.2 equals the fit of the table written at that KG by hand.
        let heel: Vec<f64> = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0]
            .iter()
            .map(|d: &f64| d.to_radians())
            .collect();
        let gz = vec![0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120];
        let table = |gz: Vec<f64>| GzInput::Table {
            heel: heel.clone(),
            gz,
            fit_degree: 7,
            from: TableSource::Gz,
        };
        let moved = real_ship_curve(&table(gz.clone()), 0.7, 0.2).unwrap();
        let by_hand = real_ship_curve(&table(shifted_table(&heel, &gz, 0.2)), 0.7, 0.0).unwrap();
        assert_eq!(moved.polynomial, by_hand.polynomial);
        assert_eq!(moved.phi_v, by_hand.phi_v);
        assert_eq!(moved.polynomial.coefficients[0], 0.7);
    }

    #[test]
    fn missing_the_last_positive_point_by_a_fraction_of_a_degree_is_a_warning() {
        // Exact cubic GZ = 0.9 phi - 0.5 phi^3 (phi_v = sqrt(1.8) = 76.87 deg) sampled every
        // 10 deg, plus a point at 77.2 deg with GZ = +0.001 m: the fit vanishes about 0.3 deg
        // before it. That is accepted, with a warning.
        let phi_v = (1.8_f64).sqrt();
        let mut heel: Vec<f64> = (0..=7).map(|k| (10.0 * k as f64).to_radians()).collect();
        let p = OddPolynomial::new(vec![0.9, -0.5]);
        let mut gz: Vec<f64> = heel.iter().map(|&h| p.eval(h)).collect();
        heel.push(77.2_f64.to_radians());
        gz.push(0.001);
        let input = GzInput::Table {
            heel: heel.clone(),
            gz: gz.clone(),
            fit_degree: 3,
            from: TableSource::Gz,
        };
        let curve = real_ship_curve(&input, 0.9, 0.0).unwrap();
        assert!((curve.phi_v - phi_v).abs() < 0.5_f64.to_radians());
        let w = fit_findings(&heel, &gz, &curve, TableSource::Gz);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("short of the table's last positive point (77.2 deg"),
            "{}",
            w[0]
        );
        // Several degrees short is still an input error: GZ = 0.05 m at 85 deg.
        heel[8] = 85.0_f64.to_radians();
        gz[8] = 0.05;
        let input = GzInput::Table {
            heel,
            gz,
            fit_degree: 3,
            from: TableSource::Gz,
        };
        assert!(real_ship_curve(&input, 0.9, 0.0).is_err());
    }

    #[test]
    fn fit_messages_name_the_keys_of_the_table_the_gz_came_from() {
        // GZ = 0.9 phi - 0.5 phi^3 to 60 deg (vanishes at 76.9 deg): the fit extrapolates past
        // the table, and an even degree is refused. A `[geometry]` ship's table is computed
        // at `geometry.heel_deg` and fitted to `geometry.fit_degree`: those are the keys the
        // user can change, not `gz.*` (which the file does not have).
        let heel: Vec<f64> = (0..=6).map(|k| (10.0 * k as f64).to_radians()).collect();
        let p = OddPolynomial::new(vec![0.9, -0.5]);
        let gz: Vec<f64> = heel.iter().map(|&h| p.eval(h)).collect();
        let table = |fit_degree, from| GzInput::Table {
            heel: heel.clone(),
            gz: gz.clone(),
            fit_degree,
            from,
        };
        for (from, degree_key, table_key) in [
            (
                TableSource::Gz,
                "`gz.fit_degree`",
                "`gz.heel_deg`/`gz.gz_m`",
            ),
            (
                TableSource::CrossCurves,
                "`cross_curves.fit_degree`",
                "`cross_curves.heel_deg`/`cross_curves.kn_m`",
            ),
            (
                TableSource::Geometry,
                "`geometry.fit_degree`",
                "`geometry.heel_deg`",
            ),
        ] {
            let err = real_ship_curve(&table(4, from), 0.9, 0.0)
                .unwrap_err()
                .to_string();
            assert!(err.contains(degree_key), "{err}");
            let curve = real_ship_curve(&table(3, from), 0.9, 0.0).unwrap();
            let w = fit_findings(&heel, &gz, &curve, from);
            assert_eq!(w.len(), 1, "{w:?}");
            assert!(w[0].contains(&format!("extend {table_key} to")), "{}", w[0]);
            if from != TableSource::Gz {
                assert!(
                    !err.contains("gz.") && !w[0].contains("gz."),
                    "{err} / {}",
                    w[0]
                );
            }
        }
    }
}
