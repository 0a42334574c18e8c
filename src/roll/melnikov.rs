//! Melnikov onset of basin erosion (docs/method.md, "Melnikov onset of basin erosion"): the
//! excitation moment at which, to first order in damping and forcing, the stable and unstable
//! manifolds of the capsize saddles at +-phi_v first touch and fractal erosion of the safe basin
//! begins (Guckenheimer & Holmes 1983; for ship roll Kan & Taguchi, Jiang, Troesch & Shaw 1996).
//!
//! For `I phi'' + B1 phi' + B2 phi'|phi'| + B3 phi'^3 + W GZ(phi) = M0 cos(omega t)` with any odd GZ
//! polynomial, along the undamped, unforced heteroclinic orbit phi0(t) from -phi_v to phi_v:
//!
//! ```text
//! M0c(omega) = (B1 I1 + B2 I3 + B3 I4) / J(omega)
//! I1 = int phi0'^2 dt = 2 int_0^phi_v v dphi,   I3 = int |phi0'|^3 dt = 2 int_0^phi_v v^2 dphi
//! I4 = int phi0'^4 dt = 2 int_0^phi_v v^3 dphi
//! J  = int phi0'(t) cos(omega t) dt = 2 int_0^phi_v cos(omega t(phi)) dphi
//! v(phi) = sqrt(2 (V(phi_v) - V(phi)) / I),  V' = W GZ,  t(phi) = int_0^phi dphi / v
//! ```
//!
//! The endpoint phi_v is a hyperbolic saddle: v vanishes linearly there and t(phi) diverges
//! logarithmically. Everything is therefore written in the distance to the saddle,
//! `delta = phi_v - phi`, with the potential drop expanded exactly around phi_v (a polynomial in
//! delta with no constant or linear term, so no cancellation near the saddle), and J is
//! integrated in `s = -ln(delta / phi_v)`, where `dt/ds = delta / v` is smooth and tends to
//! 1/lambda (lambda = the saddle's eigenvalue) and the integrand decays as exp(-s).

use serde::Serialize;

use crate::stability::gz::OddPolynomial;

/// Gauss-Legendre nodes per panel.
const GAUSS_NODES: usize = 16;
/// Upper end of the s = -ln(delta/phi_v) range: the neglected tail of J is below
/// 2 phi_v exp(-S_MAX), about 1e-17 phi_v.
const S_MAX: f64 = 40.0;
/// Panels over [0, S_MAX] for t(s) and J; 0.25 wide, so cos(omega t) turns by well under a
/// radian per panel for any forcing below several times the natural frequency.
const S_PANELS: usize = 160;
/// Panels over delta in [0, phi_v] for I1 and I3 (smooth integrands).
const DELTA_PANELS: usize = 16;

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence, to machine
/// precision).
fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            // P_n(z) and P_n'(z) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

/// Composite Gauss-Legendre nodes and weights over [a, b] in `panels` equal panels.
fn composite(a: f64, b: f64, panels: usize, rule: &(Vec<f64>, Vec<f64>)) -> Vec<(f64, f64)> {
    let h = (b - a) / panels as f64;
    let mut out = Vec::with_capacity(panels * rule.0.len());
    for p in 0..panels {
        let lo = a + p as f64 * h;
        for (x, w) in rule.0.iter().zip(&rule.1) {
            out.push((lo + 0.5 * h * (x + 1.0), 0.5 * h * w));
        }
    }
    out
}

/// The heteroclinic orbit of one roll equation and its Melnikov integrals.
#[derive(Debug, Clone, Serialize)]
pub struct Separatrix {
    /// Capsize angle (the saddle), rad.
    #[serde(rename = "phi_v_rad")]
    pub phi_v: f64,
    /// Saddle eigenvalue sqrt(-W GZ'(phi_v) / I), 1/s.
    #[serde(rename = "saddle_eigenvalue_1_s")]
    pub lambda: f64,
    /// I1 = int phi0'^2 dt, rad^2/s (half the area inside the separatrix).
    #[serde(rename = "i1_rad2_s")]
    pub i1: f64,
    /// I3 = int |phi0'|^3 dt, rad^3/s^2.
    #[serde(rename = "i3_rad3_s2")]
    pub i3: f64,
    /// I4 = int phi0'^4 dt, rad^4/s^3 (the cubic damping's integral).
    #[serde(rename = "i4_rad4_s3")]
    pub i4: f64,
    /// Quadrature nodes in s: (t(s), weight * 2 phi_v exp(-s)), so J(omega) = sum w cos(omega t).
    #[serde(skip)]
    j_nodes: Vec<(f64, f64)>,
}

impl Separatrix {
    /// The separatrix of `inertia phi'' + weight GZ(phi) = 0` through the saddles at +-phi_v
    /// (phi_v the first positive root of GZ). `None` when there is no hyperbolic saddle there
    /// (GZ'(phi_v) >= 0) or GZ is not positive on (0, phi_v), so no heteroclinic orbit exists.
    pub fn new(inertia: f64, weight: f64, gz: &OddPolynomial, phi_v: f64) -> Option<Separatrix> {
        if !(inertia > 0.0 && weight > 0.0 && phi_v > 0.0 && phi_v.is_finite()) {
            return None;
        }
        // Taylor coefficients of GZ about phi_v in x = phi_v - phi: GZ(phi_v - x) = sum a_k x^k.
        // a_0 = GZ(phi_v) = 0 by definition of the saddle (the root is known to rounding).
        let degree = gz.degree();
        let mut a = vec![0.0; degree + 1];
        for (i, &c) in gz.coefficients.iter().enumerate() {
            let n = 2 * i + 1;
            let mut binom = 1.0; // C(n, k)
            for (k, ak) in a.iter_mut().enumerate().take(n + 1) {
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                *ak += c * binom * phi_v.powi((n - k) as i32) * sign;
                binom *= (n - k) as f64 / (k + 1) as f64;
            }
        }
        a[0] = 0.0;
        // A root where GZ' vanishes too (to rounding) is no hyperbolic saddle.
        let size = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if a[1] <= 1e-12 * size {
            return None;
        }
        let scale = 2.0 * weight / inertia;
        // v^2 = scale delta^2 p(delta), p = sum_{k>=1} a_k delta^(k-1)/(k+1), p(0) = a_1/2 > 0.
        let p = |delta: f64| {
            a.iter()
                .enumerate()
                .skip(1)
                .rev()
                .fold(0.0, |acc, (k, &ak)| acc * delta + ak / (k + 1) as f64)
        };
        let rule = gauss_legendre(GAUSS_NODES);

        // I1 = 2 int_0^phi_v v ddelta, I3 = 2 int_0^phi_v v^2 ddelta, I4 = 2 int v^3 ddelta.
        let (mut i1, mut i3, mut i4) = (0.0, 0.0, 0.0);
        for (delta, w) in composite(0.0, phi_v, DELTA_PANELS, &rule) {
            let pv = p(delta);
            if pv <= 0.0 {
                return None;
            }
            let v = delta * (scale * pv).sqrt();
            i1 += w * delta * (scale * pv).sqrt();
            i3 += w * delta * delta * scale * pv;
            i4 += w * v * v * v;
        }
        i1 *= 2.0;
        i3 *= 2.0;
        i4 *= 2.0;

        // t(s) = int_0^s delta/v ds' with delta/v = 1/sqrt(scale p(delta)), delta = phi_v e^-s.
        let dtds = |s: f64| {
            let pv = p(phi_v * (-s).exp());
            (pv > 0.0).then(|| 1.0 / (scale * pv).sqrt())
        };
        let h = S_MAX / S_PANELS as f64;
        let mut j_nodes = Vec::with_capacity(S_PANELS * GAUSS_NODES);
        let mut t0 = 0.0;
        for panel in 0..S_PANELS {
            let lo = panel as f64 * h;
            for (x, w) in rule.0.iter().zip(&rule.1) {
                let s = lo + 0.5 * h * (x + 1.0);
                // t at this node: t(lo) + int_lo^s, by the same rule on [lo, s].
                let mut t = t0;
                for (y, u) in rule.0.iter().zip(&rule.1) {
                    t += 0.5 * (s - lo) * u * dtds(lo + 0.5 * (s - lo) * (y + 1.0))?;
                }
                j_nodes.push((t, 0.5 * h * w * 2.0 * phi_v * (-s).exp()));
            }
            for (y, u) in rule.0.iter().zip(&rule.1) {
                t0 += 0.5 * h * u * dtds(lo + 0.5 * h * (y + 1.0))?;
            }
        }
        Some(Separatrix {
            phi_v,
            lambda: (weight * a[1] / inertia).sqrt(),
            i1,
            i3,
            i4,
            j_nodes,
        })
    }

    /// J(omega) = int phi0'(t) cos(omega t) dt along the orbit (t = 0 at phi = 0), rad.
    pub fn j(&self, omega: f64) -> f64 {
        // Summed in a fixed order: the same bits every time.
        self.j_nodes
            .iter()
            .map(|&(t, w)| w * (omega * t).cos())
            .sum()
    }

    /// Melnikov onset moment M0c = (B1 I1 + B2 I3 + B3 I4) / J(omega), N m; `None` where
    /// J <= 0 (no first-order tangency at that frequency). B3 = 0 adds nothing, not even rounding.
    pub fn onset_moment(&self, b1: f64, b2: f64, b3: f64, omega: f64) -> Option<f64> {
        let j = self.j(omega);
        let work = b1 * self.i1 + b2 * self.i3;
        let work = if b3 == 0.0 { work } else { work + b3 * self.i4 };
        (j > 0.0).then(|| work / j)
    }
}

/// The Melnikov onset of one ship at one forcing frequency, as reported.
#[derive(Debug, Clone, Serialize)]
pub struct Onset {
    /// Forcing (encounter) frequency, rad/s.
    #[serde(rename = "omega_rad_s")]
    pub omega: f64,
    /// J(omega), rad.
    #[serde(rename = "j_rad")]
    pub j: f64,
    /// Onset excitation moment M0c, N m (`None` where J <= 0).
    #[serde(rename = "moment_n_m")]
    pub moment: Option<f64>,
    /// Onset wave height M0c / (M0 per metre of wave height), m.
    #[serde(rename = "height_m")]
    pub height: Option<f64>,
    /// The separatrix integrals behind it.
    pub separatrix: Separatrix,
    /// Why the onset says nothing about this case, when it does not (a lever that changes with
    /// the wave, or no wave moment in head and following seas); `height` is then `None`.
    #[serde(rename = "not_applicable", skip_serializing_if = "Option::is_none")]
    pub not_applicable: Option<&'static str>,
}

/// The onset theory here is the forcing-only one: a lever that varies with the wave is a
/// parametric excitation it does not contain.
pub const PARAMETRIC_NOTE: &str = "not applicable: the righting lever changes with the passing wave (parametric excitation), which this forcing-only Melnikov integral does not contain; the basins include it";

/// In head and following seas the beam-sea moment vanishes (sin mu = 0): no onset height.
pub const NO_MOMENT_NOTE: &str = "not applicable: no wave roll moment at this heading (M0 ~ sin mu = 0), so no height reaches M0c";

/// The onset of the roll equation `inertia phi'' + b1 phi' + b2 phi'|phi'| + b3 phi'^3 + weight GZ = M0 cos(omega t)`
/// at `omega`, with the wave height that gives M0c for an excitation of `moment_per_height` N m
/// per metre of wave height. `None` when the GZ curve has no hyperbolic saddle at phi_v.
pub fn onset(
    inertia: f64,
    weight: f64,
    gz: &OddPolynomial,
    phi_v: f64,
    [b1, b2, b3]: [f64; 3],
    omega: f64,
    moment_per_height: f64,
) -> Option<Onset> {
    let separatrix = Separatrix::new(inertia, weight, gz, phi_v)?;
    let moment = separatrix.onset_moment(b1, b2, b3, omega);
    Some(Onset {
        omega,
        j: separatrix.j(omega),
        moment,
        height: moment
            .filter(|_| moment_per_height > 0.0)
            .map(|m| m / moment_per_height),
        separatrix,
        not_applicable: None,
    })
}

/// Closed form for cubic GZ = c1 phi + c3 phi^3 (c1 > 0 > c3), omega0^2 = W c1 / I,
/// phi_v^2 = -c1/c3 (Jiang, Troesch & Shaw 1996 in this notation):
/// `M0c = [(2/3) B1 phi_v omega0^2 + (4 sqrt(2)/15) B2 phi_v^2 omega0^3] sinh(pi omega/(sqrt(2) omega0)) / (pi omega)`.
pub fn cubic_onset_moment(
    inertia: f64,
    weight: f64,
    c1: f64,
    c3: f64,
    b1: f64,
    b2: f64,
    omega: f64,
) -> f64 {
    let omega0 = (weight * c1 / inertia).sqrt();
    let phi_v = (-c1 / c3).sqrt();
    let x = std::f64::consts::PI * omega / (std::f64::consts::SQRT_2 * omega0);
    (2.0 / 3.0 * b1 * phi_v * omega0 * omega0
        + 4.0 * std::f64::consts::SQRT_2 / 15.0 * b2 * phi_v * phi_v * omega0.powi(3))
        * x.sinh()
        / (std::f64::consts::PI * omega)
}

/// The onset of the real ship of `model` at the model's own wave: its encounter frequency and its
/// moment per metre of wave height.
pub fn real_ship_onset(model: &super::RollModel) -> Option<Onset> {
    onset(
        model.inertia.value,
        model.weight,
        &model.real.gz.polynomial,
        model.real.gz.phi_v,
        [
            model.damping.b1.value,
            model.damping.b2.value,
            model.damping.b3.value,
        ],
        model.excitation.encounter_frequency,
        model.excitation.moment_per_height.value,
    )
    .map(|mut o| {
        o.not_applicable = if model.wave_restoring.is_some() {
            Some(PARAMETRIC_NOTE)
        } else if model.roll_unexcited() {
            Some(NO_MOMENT_NOTE)
        } else {
            None
        };
        if o.not_applicable.is_some() {
            o.height = None;
        }
        o
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, SQRT_2};

    /// The check case of the team's derivation (inertia 3, W 20, c1 0.9, c3 -1.6, B1 0.35,
    /// B2 0.8, omega 0.8): closed form and quadrature both give M0c = 1.11525818464.
    #[test]
    fn cubic_closed_form_matches_the_check_value() {
        let m = cubic_onset_moment(3.0, 20.0, 0.9, -1.6, 0.35, 0.8, 0.8);
        assert!((m - 1.11525818464).abs() < 1e-10, "{m}");
    }

    #[test]
    fn quadrature_matches_the_cubic_closed_form() {
        // Closed forms: I1 = (2 sqrt2/3) phi_v^2 w0, I3 = (8/15) phi_v^3 w0^2,
        // J = pi sqrt2 (w/w0) phi_v / sinh(pi w/(sqrt2 w0)); tolerance 1e-6 relative (the
        // quadrature itself is good to ~1e-13).
        for &(inertia, weight, c1, c3) in &[
            (3.0, 20.0, 0.9, -1.6),
            (1.1e7, 6.74e6, 0.4422670, -0.2993560),
            (1.0, 1.0, 1.0, -1.0),
        ] {
            let gz = OddPolynomial::new(vec![c1, c3]);
            let phi_v = (-c1 / c3).sqrt();
            let s = Separatrix::new(inertia, weight, &gz, phi_v).expect("cubic has a saddle");
            let w0 = (weight * c1 / inertia).sqrt();
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            assert!(rel(s.i1, 2.0 * SQRT_2 / 3.0 * phi_v * phi_v * w0) < 1e-6);
            assert!(rel(s.i3, 8.0 / 15.0 * phi_v.powi(3) * w0 * w0) < 1e-6);
            // I4 = 2 int_0^phi_v v^3 dphi with v = w0 (phi_v^2 - phi^2) / (sqrt 2 phi_v):
            // (8 sqrt(2) / 35) w0^3 phi_v^4 (int_0^1 (1 - x^2)^3 dx = 16/35).
            assert!(rel(s.i4, 8.0 * 2f64.sqrt() / 35.0 * phi_v.powi(4) * w0.powi(3)) < 1e-6);
            assert!(rel(s.lambda, SQRT_2 * w0) < 1e-6);
            for ratio in [0.3, 0.6, 0.8, 1.0, 1.2, 1.4, 2.0] {
                let w = ratio * w0;
                let j = PI * SQRT_2 * ratio * phi_v / (PI * ratio / SQRT_2).sinh();
                assert!(rel(s.j(w), j) < 1e-6, "J at {ratio}: {} vs {j}", s.j(w));
                let (b1, b2) = (0.05 * inertia * w0, 0.1 * inertia);
                let m = s.onset_moment(b1, b2, 0.0, w).unwrap();
                let closed = cubic_onset_moment(inertia, weight, c1, c3, b1, b2, w);
                assert!(rel(m, closed) < 1e-6, "M0c at {ratio}: {m} vs {closed}");
            }
        }
    }

    /// Integrates the separatrix in time with RK4 (the equation itself, no potential), from
    /// phi = 0 at the separatrix speed, carrying I1, I3 and J as extra state components, until
    /// lambda t = 18: the neglected tail is below 2 (phi_v - phi(T)), ~1e-7 of phi_v.
    fn time_domain(
        inertia: f64,
        weight: f64,
        gz: &OddPolynomial,
        phi_v: f64,
        omega: f64,
    ) -> [f64; 3] {
        let v0 = (2.0 * weight * gz.area(0.0, phi_v) / inertia).sqrt();
        let lambda = (-weight * gz.slope(phi_v) / inertia).sqrt();
        let dt = 0.002 / lambda;
        let steps = (18.0 / (lambda * dt)).round() as usize;
        let f = |t: f64, y: [f64; 5]| {
            [
                y[1],
                -weight * gz.eval(y[0]) / inertia,
                y[1] * y[1],
                y[1].abs().powi(3),
                y[1] * (omega * t).cos(),
            ]
        };
        let mut y = [0.0, v0, 0.0, 0.0, 0.0];
        for n in 0..steps {
            let t = n as f64 * dt;
            let add = |y: [f64; 5], k: [f64; 5], h: f64| std::array::from_fn(|i| y[i] + h * k[i]);
            let k1 = f(t, y);
            let k2 = f(t + dt / 2.0, add(y, k1, dt / 2.0));
            let k3 = f(t + dt / 2.0, add(y, k2, dt / 2.0));
            let k4 = f(t + dt, add(y, k3, dt));
            y = std::array::from_fn(|i| {
                y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        // The orbit is symmetric in t: twice the half from phi = 0 to the saddle.
        [2.0 * y[2], 2.0 * y[3], 2.0 * y[4]]
    }

    #[test]
    fn quintic_quadrature_matches_time_integration_of_the_separatrix() {
        // A softening quintic of the 45 m coaster's kind: GZ = 0.9 phi + 0.4 phi^3 - 0.9 phi^5
        // (hardening at small heel, then vanishing at phi_v = 1.1165 rad), I = 1.04e7 kg m^2,
        // W = 6.74e6 N. Expected: the time-domain integrals within 1e-6 relative (its tail
        // truncation and RK4 error are ~1e-8).
        let gz = OddPolynomial::new(vec![0.9, 0.4, -0.9]);
        let phi_v = gz.vanishing_angle().unwrap();
        let (inertia, weight) = (1.04e7, 6.74e6);
        let s = Separatrix::new(inertia, weight, &gz, phi_v).unwrap();
        let w0 = (weight * 0.9 / inertia).sqrt();
        for ratio in [0.6, 1.0, 1.4] {
            let [i1, i3, j] = time_domain(inertia, weight, &gz, phi_v, ratio * w0);
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            assert!(rel(s.i1, i1) < 1e-6, "I1 {} vs {i1}", s.i1);
            assert!(rel(s.i3, i3) < 1e-6, "I3 {} vs {i3}", s.i3);
            assert!(
                rel(s.j(ratio * w0), j) < 1e-6,
                "J {} vs {j}",
                s.j(ratio * w0)
            );
        }
        // And it is not the cubic: the cubic with the same c1 and phi_v differs by far more.
        let cubic = -0.9 / (phi_v * phi_v);
        let c = Separatrix::new(
            inertia,
            weight,
            &OddPolynomial::new(vec![0.9, cubic]),
            phi_v,
        )
        .unwrap();
        assert!(((c.i1 - s.i1) / s.i1).abs() > 0.05);
    }

    #[test]
    fn onset_height_divides_by_the_excitation_per_metre() {
        let gz = OddPolynomial::new(vec![0.9, -1.6]);
        let o = onset(3.0, 20.0, &gz, 0.75, [0.35, 0.8, 0.0], 0.8, 0.5).unwrap();
        assert!((o.moment.unwrap() - 1.11525818464).abs() < 1e-6);
        assert!((o.height.unwrap() - 2.0 * 1.11525818464).abs() < 2e-6);
    }

    #[test]
    fn no_saddle_no_onset() {
        // GZ = phi (1 - phi^2)^2 = phi - 2 phi^3 + phi^5 touches zero at 1 with GZ'(1) = 0: no
        // hyperbolic saddle. And no positive phi_v at all.
        assert!(
            Separatrix::new(1.0, 1.0, &OddPolynomial::new(vec![1.0, -2.0, 1.0]), 1.0).is_none()
        );
        assert!(Separatrix::new(1.0, 1.0, &OddPolynomial::new(vec![1.0, -1.0]), 0.0).is_none());
    }
}
