//! Linear spectral prediction of roll in an irregular sea (docs/method.md, "Irregular seas and
//! heading"), the textbook estimate every simulation is compared with:
//!
//! ```text
//! I phi'' + B_eq phi' + K phi = M(t),   K = W GM,
//! sigma_phi^2  = integral |H(w_e)|^2 M_a(w)^2 S(w) dw,   |H|^2 = 1 / ((K - I w_e^2)^2 + (B_eq w_e)^2)
//! sigma_phi'^2 = integral w_e^2 |H(w_e)|^2 M_a(w)^2 S(w) dw
//! ```
//!
//! with M_a(w) the roll moment per metre of wave amplitude and w_e(w) the encounter frequency
//! of the wave frequency w (integrating in w keeps following seas, where several w share one
//! w_e, regular). The quadratic damping is replaced by its equivalent stochastic linearisation
//! for a Gaussian roll rate (Roberts & Spanos, Random Vibration and Statistical Linearization):
//! B_eq = B1 + sqrt(8/pi) B2 sigma_phi' + 3 B3 sigma_phi'^2 (E[phi'^4] / E[phi'^2] = 3 sigma^2 for
//! the cubic term), solved by bisection since sigma_phi' depends on B_eq.
//! Mean zero-crossing period of roll T_z = 2 pi sigma_phi / sigma_phi'; Rice's mean up-crossing
//! rate of a level phi_v: nu = (1 / 2 pi) (sigma_phi' / sigma_phi) exp(-phi_v^2 / (2 sigma_phi^2)).

use std::f64::consts::PI;

use serde::Serialize;

use super::spectrum::{Spectrum, integrate_band};

/// The linearised roll equation's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearRoll {
    /// I44 + A44, kg m^2.
    pub inertia: f64,
    /// B1, N m s/rad.
    pub b1: f64,
    /// B2, N m s^2/rad^2.
    pub b2: f64,
    /// B3, N m s^3/rad^3.
    pub b3: f64,
    /// Restoring stiffness W c1 = W GM, N m/rad.
    pub stiffness: f64,
}

/// How a wave of frequency w (rad/s) drives the roll: (moment per metre of wave amplitude,
/// N m/m; encounter frequency, rad/s).
pub type Drive<'a> = &'a dyn Fn(f64) -> (f64, f64);

/// The linear prediction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Prediction {
    /// Standard deviation of roll, rad.
    #[serde(rename = "sigma_phi_spectral_rad")]
    pub sigma_phi: f64,
    /// Standard deviation of roll rate, rad/s.
    #[serde(rename = "sigma_phi_rate_spectral_rad_s")]
    pub sigma_rate: f64,
    /// Equivalent linear damping B1 + sqrt(8/pi) B2 sigma_phi', N m s/rad.
    #[serde(rename = "equivalent_damping_n_m_s_rad")]
    pub b_eq: f64,
    /// Mean zero-crossing period of roll, s.
    #[serde(rename = "zero_crossing_period_spectral_s")]
    pub zero_crossing_period: f64,
    /// Rice mean up-crossing rate of the capsize angle phi_v, 1/s.
    #[serde(rename = "upcrossing_rate_phi_v_per_s")]
    pub upcrossing_rate: f64,
}

/// Log-spaced Simpson intervals per unit of ln w (relative step 5e-4: a resonance of damping
/// ratio 0.02 spans 40 of them).
const PER_UNIT: f64 = 2000.0;

/// A one-sided wave spectrum S(w), m^2 s/rad.
pub type Density<'a> = &'a dyn Fn(f64) -> f64;

fn moments(
    roll: &LinearRoll,
    density: Density,
    drive: Drive,
    band: [f64; 2],
    b_eq: f64,
) -> (f64, f64) {
    let n = (PER_UNIT * (band[1] / band[0]).ln()).ceil() as usize;
    let response = |w: f64| {
        let (m, we) = drive(w);
        let re = roll.stiffness - roll.inertia * we * we;
        let im = b_eq * we;
        (m * m * density(w) / (re * re + im * im), we)
    };
    let var = integrate_band(band[0], band[1], n, |w| response(w).0);
    let var_rate = integrate_band(band[0], band[1], n, |w| {
        let (r, we) = response(w);
        we * we * r
    });
    (var, var_rate)
}

/// Iterations of the bisection for B_eq (each halves the bracket: 60 reach the last bit).
const BISECTIONS: usize = 60;

/// The linear prediction over the band [lo, hi] of wave frequencies (rad/s), with the capsize
/// angle `phi_v` for the up-crossing rate.
pub fn predict(
    roll: &LinearRoll,
    spectrum: &Spectrum,
    drive: Drive,
    band: [f64; 2],
    phi_v: f64,
) -> Prediction {
    predict_density(roll, &|w| spectrum.density(w), drive, band, phi_v)
}

/// [`predict`] for any wave spectrum `density`.
pub fn predict_density(
    roll: &LinearRoll,
    density: Density,
    drive: Drive,
    band: [f64; 2],
    phi_v: f64,
) -> Prediction {
    let k = (8.0 / PI).sqrt() * roll.b2;
    let rate_at = |b: f64| moments(roll, density, drive, band, b).1.sqrt();
    // The cubic term's share 3 B3 sigma'^2 (exactly nothing when B3 = 0).
    let cubic = |r: f64| {
        if roll.b3 == 0.0 {
            0.0
        } else {
            3.0 * roll.b3 * r * r
        }
    };
    // g(B) = B - B1 - k sigma'(B) - 3 B3 sigma'(B)^2 increases with B; the root lies in
    // [B1, B1 + k sigma'(B1) + 3 B3 sigma'(B1)^2].
    let r1 = rate_at(roll.b1);
    let (mut lo, mut hi) = (roll.b1, roll.b1 + k * r1 + cubic(r1));
    let b_eq = if (k == 0.0 && roll.b3 == 0.0) || !hi.is_finite() {
        roll.b1
    } else {
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            let r = rate_at(mid);
            if mid - roll.b1 - k * r - cubic(r) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let (var, var_rate) = moments(roll, density, drive, band, b_eq);
    let (s, sr) = (var.sqrt(), var_rate.sqrt());
    Prediction {
        sigma_phi: s,
        sigma_rate: sr,
        b_eq,
        zero_crossing_period: 2.0 * PI * s / sr,
        upcrossing_rate: sr / (2.0 * PI * s) * (-phi_v * phi_v / (2.0 * s * s)).exp(),
    }
}

/// The linear prediction in a regular wave M0 cos(omega t): the steady response amplitude
/// Phi = M0 / sqrt((K - I omega^2)^2 + (B_eq omega)^2) with the equal-energy (Krylov-Bogoliubov)
/// linearisation of the quadratic and cubic damping over one cycle,
/// B_eq = B1 + 8/(3 pi) B2 omega Phi + (3/4) B3 omega^2 Phi^2, solved by bisection; then sigma_phi = Phi / sqrt 2, sigma_phi' = omega Phi / sqrt 2, the
/// zero-crossing period is the wave period 2 pi / omega, and a sinusoid up-crosses phi_v once per
/// period if Phi > phi_v, never otherwise.
pub fn harmonic(roll: &LinearRoll, m0: f64, omega: f64, phi_v: f64) -> Prediction {
    let k = 8.0 / (3.0 * PI) * roll.b2 * omega;
    let kc = 0.75 * roll.b3 * omega * omega;
    // B_eq at amplitude Phi (the cubic term left out of the arithmetic when B3 = 0).
    let b_at = |phi: f64| {
        if roll.b3 == 0.0 {
            roll.b1 + k * phi
        } else {
            roll.b1 + k * phi + kc * phi * phi
        }
    };
    let re = roll.stiffness - roll.inertia * omega * omega;
    let amplitude_at = |b: f64| m0.abs() / (re * re + (b * omega).powi(2)).sqrt();
    // h(Phi) = Phi - amplitude(B_eq(Phi)) increases with Phi; the root lies in [0, amplitude(B1)].
    let (mut lo, mut hi) = (0.0, amplitude_at(roll.b1));
    let phi = if (k == 0.0 && roll.b3 == 0.0) || !hi.is_finite() {
        hi
    } else {
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if mid - amplitude_at(b_at(mid)) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let s = phi / 2f64.sqrt();
    Prediction {
        sigma_phi: s,
        sigma_rate: omega * s,
        b_eq: b_at(phi),
        zero_crossing_period: 2.0 * PI / omega,
        upcrossing_rate: if phi > phi_v { omega / (2.0 * PI) } else { 0.0 },
    }
}

/// Lowest wave frequency synthesised, as a fraction of the peak frequency: below 0.5 w_p the
/// Pierson-Moskowitz family holds a fraction e^-20 of its energy.
pub const LOW_CUTOFF: f64 = 0.5;

/// Upper cut-off candidates, multiples of w_p.
const CUTOFF_LADDER: [f64; 12] = [
    2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 16.0, 20.0,
];

/// Relative change of sigma_phi allowed when the upper cut-off is doubled.
pub const CUTOFF_TOLERANCE: f64 = 1e-3;

/// The band [w_lo, w_hi] of wave frequencies to synthesise: w_lo = 0.5 w_p and w_hi the
/// smallest candidate of 2, 2.5, ... 20 w_p for which doubling w_hi changes the linear
/// sigma_phi by less than 0.1 % (the slope spectrum falls only like 1/w, the roll transfer
/// like 1/w^4, so the cut-off follows the roll response, not the wave energy). The damping is
/// linearised once on the widest band.
pub fn band(roll: &LinearRoll, spectrum: &Spectrum, drive: Drive, phi_v: f64) -> [f64; 2] {
    let wp = spectrum.omega_p;
    let lo = LOW_CUTOFF * wp;
    let top = 2.0 * CUTOFF_LADDER[CUTOFF_LADDER.len() - 1] * wp;
    let b_eq = predict(roll, spectrum, drive, [lo, top], phi_v).b_eq;
    let density = |w: f64| spectrum.density(w);
    let sigma = |hi: f64| moments(roll, &density, drive, [lo, hi], b_eq).0.sqrt();
    for c in CUTOFF_LADDER {
        let (a, b) = (sigma(c * wp), sigma(2.0 * c * wp));
        if (b - a).abs() <= CUTOFF_TOLERANCE * b {
            return [lo, c * wp];
        }
    }
    [lo, CUTOFF_LADDER[CUTOFF_LADDER.len() - 1] * wp]
}

#[cfg(test)]
mod tests {
    use super::super::spectrum::Shape;
    use super::*;

    /// A ship-like oscillator: T_n = 8 s, damping ratio 0.05 (linear), M_a = 1e6 N m/m.
    fn roll(b2: f64) -> LinearRoll {
        let inertia = 1e7;
        let wn = 2.0 * PI / 8.0;
        LinearRoll {
            inertia,
            b1: 2.0 * 0.05 * inertia * wn,
            b2,
            b3: 0.0,
            stiffness: inertia * wn * wn,
        }
    }

    #[test]
    fn white_noise_limit_of_the_linear_oscillator() {
        // For a flat moment spectrum S_M = M_a^2 S0 the variance is pi S0 M_a^2 / (2 B K) (one-
        // sided S, Crandall & Mark 1963) and sigma'^2 = pi S0 M_a^2 / (2 B I). Emulate it with
        // S0 = 0.01 m^2 s over [0.005, 100] rad/s: tolerance 1e-3 (the band misses 4e-4 of the
        // variance below 0.005 rad/s and 1.2e-4 of the rate variance above 100 rad/s).
        let r = roll(0.0);
        let drive = |w: f64| (1e6, w);
        let p = predict_density(&r, &|_| 0.01, &drive, [0.005, 100.0], 1.0);
        let var = PI * 0.01 * 1e12 / (2.0 * r.b1 * r.stiffness);
        let var_rate = PI * 0.01 * 1e12 / (2.0 * r.b1 * r.inertia);
        assert!(
            (p.sigma_phi.powi(2) / var - 1.0).abs() < 1e-3,
            "{}",
            p.sigma_phi
        );
        assert!((p.sigma_rate.powi(2) / var_rate - 1.0).abs() < 2e-3);
        // T_z = 2 pi sqrt(I / K) = T_n for white noise.
        assert!((p.zero_crossing_period / 8.0 - 1.0).abs() < 2e-3);
    }

    #[test]
    fn stochastic_linearisation_is_self_consistent() {
        let r = roll(5e6);
        let s = Spectrum::new(Shape::Jonswap { gamma: 3.3 }, 3.0, 8.0).unwrap();
        let drive = |w: f64| (1e6 * w * w / crate::G, w);
        let p = predict(&r, &s, &drive, [0.3, 10.0], 0.8);
        // B_eq = B1 + sqrt(8/pi) B2 sigma' to the bisection's precision.
        let expected = r.b1 + (8.0 / PI).sqrt() * 5e6 * p.sigma_rate;
        assert!(
            (p.b_eq / expected - 1.0).abs() < 1e-12,
            "{} {expected}",
            p.b_eq
        );
        assert!(p.b_eq > r.b1);
        // Rice: nu = sigma' / (2 pi sigma) exp(-phi_v^2 / (2 sigma^2)).
        let nu =
            p.sigma_rate / (2.0 * PI * p.sigma_phi) * (-0.64 / (2.0 * p.sigma_phi.powi(2))).exp();
        assert!((p.upcrossing_rate / nu - 1.0).abs() < 1e-12);
    }

    #[test]
    fn cutoff_converges_the_roll_variance() {
        let r = roll(5e6);
        let s = Spectrum::new(Shape::PiersonMoskowitz, 3.0, 8.0).unwrap();
        let drive = |w: f64| (1e6 * w * w / crate::G, w);
        let b = band(&r, &s, &drive, 0.8);
        assert_eq!(b[0], 0.5 * s.omega_p);
        let full = predict(&r, &s, &drive, [b[0], 40.0 * s.omega_p], 0.8);
        let cut = predict(&r, &s, &drive, b, 0.8);
        // The cut band misses less than the 0.1 % tolerance (plus the re-linearisation).
        assert!((cut.sigma_phi / full.sigma_phi - 1.0).abs() < 2e-3);
        assert!(b[1] > s.omega_p);
    }

    #[test]
    fn harmonic_response_is_the_textbook_amplitude() {
        // Linear damping at resonance: Phi = M0 / (B1 omega_n) exactly (to rounding).
        let r = roll(0.0);
        let wn = 2.0 * PI / 8.0;
        let p = harmonic(&r, 1e6, wn, 1.0);
        let phi = 1e6 / (r.b1 * wn);
        assert!((p.sigma_phi * 2f64.sqrt() / phi - 1.0).abs() < 1e-12);
        assert!((p.sigma_rate / (wn * p.sigma_phi) - 1.0).abs() < 1e-15);
        assert!((p.zero_crossing_period - 8.0).abs() < 1e-12);
        // Quadratic damping: Phi solves Phi (B1 + 8/(3 pi) B2 omega Phi) omega = M0 at resonance,
        // a quadratic with the positive root below (bisection to the last bits: 1e-12).
        let r = roll(5e6);
        let p = harmonic(&r, 1e6, wn, 1.0);
        let a = 8.0 / (3.0 * PI) * 5e6 * wn * wn;
        let b = r.b1 * wn;
        let phi = (-b + (b * b + 4.0 * a * 1e6).sqrt()) / (2.0 * a);
        assert!((p.sigma_phi * 2f64.sqrt() / phi - 1.0).abs() < 1e-12);
        assert_eq!(p.upcrossing_rate, 0.0);
    }
}
