//! Wave spectra of an irregular sea (docs/method.md, "Irregular seas and heading"): the ITTC
//! two-parameter (Bretschneider / Pierson-Moskowitz) spectrum and JONSWAP, one-sided, in
//! rad/s, both normalised numerically so that the zeroth moment is exactly m0 = Hs^2/16, and
//! their spectral moments.
//!
//! ITTC two-parameter, written with the peak frequency omega_p = 2 pi / T_p:
//!
//! ```text
//! S_PM(w) = (5/16) Hs^2 w_p^4 w^-5 exp(-5/4 (w_p / w)^4)
//! ```
//!
//! (the ITTC form 173 Hs^2 T1^-4 w^-5 exp(-691 T1^-4 w^-4) with T1 = 0.772 T_p, Tz = 0.710 T_p).
//! JONSWAP (Hasselmann et al. 1973): `S_J = C(gamma) S_PM gamma^exp(-(w - w_p)^2 / (2 s^2 w_p^2))`
//! with s = 0.07 below the peak and 0.09 above. The usual approximation C = 1 - 0.287 ln gamma is
//! 0.24 % off at gamma = 3.3, so C is found by quadrature instead.

use std::f64::consts::PI;

use serde::Serialize;

use crate::Result;
use crate::input_err;

/// Lower and upper limits of the log-frequency quadrature, y = ln(w / w_p). At y = -2.5 the
/// PM factor exp(-5/4 e^(4 * 2.5)) underflows to zero; at y = 25 the tail w^(n-4) of the n-th
/// moment (n <= 2) has fallen by e^-50.
const Y_LO: f64 = -2.5;
const Y_HI: f64 = 25.0;
/// Simpson intervals per unit of y (the JONSWAP peak, relative width 0.07, spans 140 of them);
/// y = 0, where the JONSWAP width switches, is a node.
const PER_UNIT: usize = 2000;

/// Composite Simpson rule for the integral of `f(w)` dw over (0, inf), on a uniform grid in
/// y = ln(w / w_ref) from [`Y_LO`] to [`Y_HI`] (dw = w dy). `f` must vanish faster than any
/// power at 0 and decay at least like w^-2 at infinity, as spectra and their moments do.
pub fn integrate_log(w_ref: f64, f: impl Fn(f64) -> f64) -> f64 {
    let n = ((Y_HI - Y_LO) * PER_UNIT as f64).round() as usize;
    let h = (Y_HI - Y_LO) / n as f64;
    let g = |i: usize| {
        let w = w_ref * (Y_LO + h * i as f64).exp();
        w * f(w)
    };
    let mut sum = g(0) + g(n);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * g(i);
    }
    sum * h / 3.0
}

/// Composite Simpson rule for the integral of `f(w)` dw over [lo, hi] (0 < lo < hi), on
/// `n` (even) intervals uniform in ln w.
pub fn integrate_band(lo: f64, hi: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let n = n + n % 2;
    let (a, b) = (lo.ln(), hi.ln());
    let h = (b - a) / n as f64;
    let g = |i: usize| {
        let w = (a + h * i as f64).exp();
        w * f(w)
    };
    let mut sum = g(0) + g(n);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * g(i);
    }
    sum * h / 3.0
}

/// The shape of a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Shape {
    /// ITTC two-parameter (Bretschneider, Pierson-Moskowitz family).
    PiersonMoskowitz,
    /// JONSWAP with peak enhancement `gamma` >= 1.
    Jonswap {
        /// Peak enhancement factor.
        gamma: f64,
    },
}

/// A one-sided wave-elevation spectrum S(w), m^2 s/rad, normalised to m0 = Hs^2 / 16.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spectrum {
    /// The shape.
    pub shape: Shape,
    /// Significant wave height Hs = 4 sqrt(m0), m.
    #[serde(rename = "significant_height_m")]
    pub hs: f64,
    /// Peak frequency w_p = 2 pi / T_p, rad/s.
    #[serde(rename = "peak_frequency_rad_s")]
    pub omega_p: f64,
    /// Factor C that makes m0 = Hs^2 / 16 (1 for Pierson-Moskowitz, whose m0 is exact in closed
    /// form).
    #[serde(rename = "normalisation")]
    pub scale: f64,
}

impl Spectrum {
    /// A spectrum of significant height `hs` (m, >= 0) and peak period `tp` (s, > 0).
    pub fn new(shape: Shape, hs: f64, tp: f64) -> Result<Spectrum> {
        if !(hs.is_finite() && hs >= 0.0) {
            return Err(input_err!(
                "the significant wave height must be a finite number >= 0 m; found {hs}"
            ));
        }
        if !(tp.is_finite() && tp > 0.0) {
            return Err(input_err!(
                "`waves.peak_period_s` must be a finite number > 0 s; found {tp}"
            ));
        }
        if let Shape::Jonswap { gamma } = shape
            && !(gamma.is_finite() && (1.0..=20.0).contains(&gamma))
        {
            return Err(input_err!(
                "`waves.gamma` must be between 1 and 20 (JONSWAP peak enhancement; 3.3 is the mean North Sea value); found {gamma}"
            ));
        }
        let mut s = Spectrum {
            shape,
            hs,
            omega_p: 2.0 * PI / tp,
            scale: 1.0,
        };
        if let Shape::Jonswap { .. } = shape {
            // Normalise the unit-height shape, so the factor does not depend on Hs (Hs = 0 too).
            let unit = Spectrum { hs: 1.0, ..s };
            s.scale = (1.0 / 16.0) / integrate_log(s.omega_p, |w| unit.density(w));
        }
        Ok(s)
    }

    /// Peak period T_p, s.
    pub fn peak_period(&self) -> f64 {
        2.0 * PI / self.omega_p
    }

    /// S(w), m^2 s/rad (0 for w <= 0).
    pub fn density(&self, w: f64) -> f64 {
        if w <= 0.0 {
            return 0.0;
        }
        let u = self.omega_p / w;
        let u4 = (u * u) * (u * u);
        let pm = (5.0 / 16.0) * self.hs * self.hs * u4 / w * (-1.25 * u4).exp();
        match self.shape {
            Shape::PiersonMoskowitz => pm,
            Shape::Jonswap { gamma } => {
                let sigma = if w <= self.omega_p { 0.07 } else { 0.09 };
                let d = (w - self.omega_p) / (sigma * self.omega_p);
                self.scale * pm * gamma.powf((-0.5 * d * d).exp())
            }
        }
    }

    /// Spectral moment m_n = integral of w^n S(w) dw, n = 0, 1 or 2 (higher moments of an
    /// w^-5 spectrum diverge).
    pub fn moment(&self, n: i32) -> f64 {
        assert!((0..=2).contains(&n), "spectral moment m{n} is not finite");
        integrate_log(self.omega_p, |w| w.powi(n) * self.density(w))
    }

    /// Mean zero-crossing period of the elevation, Tz = 2 pi sqrt(m0 / m2), s.
    pub fn zero_crossing_period(&self) -> f64 {
        2.0 * PI * (self.moment(0) / self.moment(2)).sqrt()
    }

    /// Mean period T1 = 2 pi m0 / m1, s.
    pub fn mean_period(&self) -> f64 {
        2.0 * PI * self.moment(0) / self.moment(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        ((a - b) / b).abs() <= rel
    }

    #[test]
    fn pierson_moskowitz_moments_are_exact() {
        // Closed form: m_n = (Hs^2/16) w_p^n (5/4)^(n/4) Gamma(1 - n/4), so m0 = Hs^2/16,
        // Tz = T_p / ((5/4)^(1/4) pi^(1/4)) = 0.710 T_p and T1 = T_p / ((5/4)^(1/4) Gamma(3/4))
        // = 0.772 T_p (the ITTC relations). Gamma(3/4) = 1.2254167024651776.
        let s = Spectrum::new(Shape::PiersonMoskowitz, 3.0, 9.0).unwrap();
        assert!(
            close(s.moment(0), 9.0 / 16.0, 1e-10),
            "m0 = {}",
            s.moment(0)
        );
        let tz = 9.0 / (1.25f64.powf(0.25) * PI.powf(0.25));
        assert!(close(s.zero_crossing_period(), tz, 1e-9), "Tz");
        assert!((tz / 9.0 - 0.7104).abs() < 1e-4);
        let t1 = 9.0 / (1.25f64.powf(0.25) * 1.2254167024651776);
        assert!(close(s.mean_period(), t1, 1e-9), "T1");
        // ITTC: 173 Hs^2 T1^-4 w^-5 exp(-691 T1^-4 w^-4), the same curve to the 3 digits of
        // its constants.
        let w: f64 = 0.8;
        let ittc = 173.0 * 9.0 / t1.powi(4) / w.powi(5) * (-691.0 / (t1.powi(4) * w.powi(4))).exp();
        assert!(
            close(s.density(w), ittc, 3e-3),
            "{} vs {ittc}",
            s.density(w)
        );
    }

    #[test]
    fn jonswap_is_normalised_numerically() {
        // m0 = Hs^2/16 to quadrature accuracy, and C(3.3) = 0.6558 (the approximation
        // 1 - 0.287 ln 3.3 = 0.6573 is 0.24 % high).
        let s = Spectrum::new(Shape::Jonswap { gamma: 3.3 }, 2.0, 8.0).unwrap();
        assert!(
            close(s.moment(0), 4.0 / 16.0, 1e-10),
            "m0 = {}",
            s.moment(0)
        );
        assert!((s.scale - 0.6558).abs() < 1e-4, "C = {}", s.scale);
        // The peak stays at w_p and is higher than the PM peak by gamma C.
        let pm = Spectrum::new(Shape::PiersonMoskowitz, 2.0, 8.0).unwrap();
        let ratio = s.density(s.omega_p) / pm.density(pm.omega_p);
        assert!(close(ratio, 3.3 * s.scale, 1e-12), "{ratio}");
        // gamma = 1 is Pierson-Moskowitz.
        let one = Spectrum::new(Shape::Jonswap { gamma: 1.0 }, 2.0, 8.0).unwrap();
        assert!((one.scale - 1.0).abs() < 1e-10);
        // A peakier spectrum has a longer Tz for the same T_p (PM: 0.710 T_p).
        assert!(s.zero_crossing_period() / 8.0 > 0.75);
    }

    #[test]
    fn bad_parameters_name_the_key() {
        let e = Spectrum::new(Shape::Jonswap { gamma: 0.5 }, 1.0, 8.0).unwrap_err();
        assert!(e.to_string().contains("`waves.gamma`"), "{e}");
        let e = Spectrum::new(Shape::PiersonMoskowitz, 1.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("`waves.peak_period_s`"), "{e}");
    }
}
