//! The roll equation as the basin engine integrates it: every coefficient resolved to SI
//! (docs/method.md, "Roll equation"). The roll model builds one per ship and wave case.

use serde::Serialize;

use crate::stability::gz::OddPolynomial;

/// The roll equation of docs/method.md section 1, in SI:
/// `inertia phi'' + b1 phi' + b2 phi'|phi'| + b3 phi'^3 + weight GZ(phi) = m0 cos(omega t) + heel_moment`.
/// With `b3 == 0` the kernels leave the cubic term out of their arithmetic entirely, so the
/// results are bit for bit those of the linear-plus-quadratic equation.
#[derive(Debug, Clone, Serialize)]
pub struct Equation {
    /// I44 + A44, kg m^2.
    #[serde(rename = "inertia_kg_m2")]
    pub inertia: f64,
    /// B1, N m s/rad.
    #[serde(rename = "b1_n_m_s_rad")]
    pub b1: f64,
    /// B2, N m s^2/rad^2.
    #[serde(rename = "b2_n_m_s2_rad2")]
    pub b2: f64,
    /// B3, N m s^3/rad^3 (0: no cubic term; written only when set, so the JSON and cache keys of
    /// linear-plus-quadratic equations are unchanged).
    #[serde(rename = "b3_n_m_s3_rad3", skip_serializing_if = "is_zero")]
    pub b3: f64,
    /// W = Delta g, N.
    #[serde(rename = "weight_n")]
    pub weight: f64,
    /// GZ polynomial (m, rad).
    pub gz: OddPolynomial,
    /// Capsize angle, rad.
    #[serde(rename = "phi_v_rad")]
    pub phi_v: f64,
    /// Excitation amplitude, N m.
    #[serde(rename = "m0_n_m")]
    pub m0: f64,
    /// Forcing (encounter) frequency, rad/s.
    #[serde(rename = "omega_rad_s")]
    pub omega: f64,
    /// Steady heeling moment W lw1 of a beam wind on the right side, N m (0: no wind;
    /// docs/method.md, "Weather criterion").
    #[serde(rename = "heel_moment_n_m")]
    pub heel_moment: f64,
    /// A capsize angle below the vanishing angles, rad: a cell is also lost when |phi| exceeds
    /// it, to either side (the flooding angle under `basin.capsize_angle = "flooding"`; `None`:
    /// the vanishing angles alone, written only when set).
    #[serde(
        rename = "flooding_capsize_angle_rad",
        skip_serializing_if = "Option::is_none"
    )]
    pub flooding_angle: Option<f64>,
    /// The change of the righting lever while a regular wave passes along the hull at the
    /// encounter frequency `omega` (parametric excitation; docs/method.md, "Restoring in
    /// waves"). `None`: the calm-water lever at every instant (written only when set, so the JSON
    /// and cache keys of calm-restoring equations are unchanged).
    #[serde(rename = "wave_restoring", skip_serializing_if = "Option::is_none")]
    pub wave_gz: Option<WaveRestoring>,
}

/// The wave-induced change of the righting lever over one encounter period:
/// GZ(phi, t) = GZ(phi) + dGZ(phi, theta), theta = omega t (the [`Equation`]'s encounter
/// frequency), dGZ(phi, theta) = sum_k d_k(theta) phi^(2k+1), the wave crest amidships at
/// theta = 0 in head and following seas and at theta = -pi/2 where there is a wave moment
/// (`WaveGzModel::crest_phase`, docs/method.md 14.1). The same change applies to the real ship and to
/// the IMO minimum ship: both are the same hull in the same wave, and at a given displacement a
/// wave changes KN, not KG sin(phi).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WaveRestoring {
    /// dGZ odd-polynomial coefficients (m; powers phi, phi^3, ... of phi in rad) at M >= 1
    /// evenly spaced phases theta_j = 2 pi j / M, j = 0 .. M - 1; between them the
    /// trigonometric interpolant of degree < M / 2 + 1 ([`WaveRestoring::at`]), exact for a
    /// lever that varies as a + b cos(theta) once M >= 3.
    #[serde(rename = "delta_gz_coefficients_m")]
    pub samples: Vec<Vec<f64>>,
}

impl WaveRestoring {
    /// The dGZ coefficients at phase `theta` (rad): the trigonometric interpolant of the
    /// samples (for even M the Nyquist term is the cosine alone, so the interpolant is real and
    /// passes through every sample). The result has as many coefficients as the longest sample.
    pub fn at(&self, theta: f64) -> Vec<f64> {
        let m = self.samples.len();
        let nc = self.samples.iter().map(Vec::len).max().unwrap_or(0);
        let mut out = vec![0.0; nc];
        if m == 0 {
            return out;
        }
        let coef = |j: usize, k: usize| self.samples[j].get(k).copied().unwrap_or(0.0);
        let mf = m as f64;
        // Interpolation weights w_j(theta) = (1/M) [1 + 2 sum_{n=1}^{<M/2} cos(n (theta -
        // theta_j)) + (even M) cos(M/2 (theta - theta_j))], the Dirichlet kernel.
        for j in 0..m {
            let d = theta - 2.0 * std::f64::consts::PI * j as f64 / mf;
            let mut w = 1.0;
            let half = m / 2;
            for n in 1..=half {
                let c = (n as f64 * d).cos();
                w += if 2 * n == m { c } else { 2.0 * c };
            }
            w /= mf;
            for (k, o) in out.iter_mut().enumerate() {
                *o += w * coef(j, k);
            }
        }
        out
    }

    /// dGZ at heel `phi` (rad) and phase `theta` (rad), m.
    pub fn delta_gz(&self, phi: f64, theta: f64) -> f64 {
        OddPolynomial::new(self.at(theta)).eval(phi)
    }
}

/// Whether the cubic damping is absent (serde's skip test).
fn is_zero(b3: &f64) -> bool {
    *b3 == 0.0
}

/// One harmonic of a roll moment, `amplitude cos(omega t + phase)`: the regular wave of an
/// [`Equation`] is one of them, an irregular sea a sum of them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MomentComponent {
    /// Moment amplitude, N m.
    #[serde(rename = "amplitude_n_m")]
    pub amplitude: f64,
    /// Encounter frequency, rad/s.
    #[serde(rename = "omega_rad_s")]
    pub omega: f64,
    /// Phase at t = 0, rad.
    #[serde(rename = "phase_rad")]
    pub phase: f64,
}

impl MomentComponent {
    /// The equation's own regular forcing, M0 cos(omega t).
    pub fn regular(eq: &Equation) -> MomentComponent {
        MomentComponent {
            amplitude: eq.m0,
            omega: eq.omega,
            phase: 0.0,
        }
    }
}
