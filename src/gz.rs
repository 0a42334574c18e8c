//! Righting-lever curves (method.md section 2): the odd polynomial type, the least-squares fit
//! of a GZ table with c1 pinned to GM, the angle of vanishing stability, and the IMO minimum
//! ship's polynomial solved from the chosen criteria.
//!
//! OWNER NOTE (skeleton): the signatures below are the contract; bodies to be implemented.

use serde::Serialize;

use crate::Result;
use crate::criteria::Criterion;
use crate::ship::GzInput;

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
    pub fn eval(&self, _phi: f64) -> f64 {
        unimplemented!("skeleton")
    }
    /// dGZ/dphi, m/rad.
    pub fn slope(&self, _phi: f64) -> f64 {
        unimplemented!("skeleton")
    }
    /// Highest power n (odd).
    pub fn degree(&self) -> usize {
        2 * self.coefficients.len() - 1
    }
    /// Integral of GZ from a to b (rad), m rad.
    pub fn area(&self, _a: f64, _b: f64) -> f64 {
        unimplemented!("skeleton")
    }
    /// First positive root in (0, pi), rad, if any.
    pub fn vanishing_angle(&self) -> Option<f64> {
        unimplemented!("skeleton")
    }
}

/// A GZ curve ready for the roll model, with how it was obtained.
#[derive(Debug, Clone, Serialize)]
pub struct GzCurve {
    /// The polynomial.
    pub polynomial: OddPolynomial,
    /// Angle of vanishing stability, rad.
    pub phi_v: f64,
    /// How it was obtained, in words (e.g. "least-squares odd fit of degree 5, c1 pinned to GM").
    pub source: String,
    /// RMS residual of the fit against the table, m (table fits only).
    pub rms_residual: Option<f64>,
    /// Largest absolute residual of the fit, m (table fits only).
    pub max_residual: Option<f64>,
    /// 2-norm condition number of the criteria matrix (IMO curve only).
    pub condition_number: Option<f64>,
}

/// The real ship's GZ curve from the file's `[gz]` (fit with c1 = GM, or the given polynomial).
pub fn real_ship_curve(_gz: &GzInput, _gm: f64) -> Result<GzCurve> {
    unimplemented!("skeleton")
}

/// The IMO minimum ship's curve: the square criteria system of method.md 2.2, solved by inversion.
pub fn imo_minimum_curve(_criteria: &[Criterion]) -> Result<GzCurve> {
    unimplemented!("skeleton")
}
