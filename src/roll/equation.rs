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
