//! Safe basins of the roll equation (method.md section 4): for every cell centre of a grid of
//! initial conditions, integrate with fixed-step RK4 and flag the cell capsized as soon as
//! |phi| > phi_v. Vectorised across cells, parallel over tiles, bit-identical for any thread count.
//!
//! OWNER NOTE (skeleton): the types and signatures below are the contract; bodies to be implemented.

use serde::Serialize;

use crate::Result;
use crate::gz::OddPolynomial;

/// The roll equation of method.md section 1, in SI:
/// `inertia phi'' + b1 phi' + b2 phi'|phi'| + weight GZ(phi) = m0 cos(omega t)`.
#[derive(Debug, Clone, Serialize)]
pub struct Equation {
    /// I44 + A44, kg m^2.
    pub inertia: f64,
    /// B1, N m s/rad.
    pub b1: f64,
    /// B2, N m s^2/rad^2.
    pub b2: f64,
    /// W = Delta g, N.
    pub weight: f64,
    /// GZ polynomial (m, rad).
    pub gz: OddPolynomial,
    /// Capsize angle, rad.
    pub phi_v: f64,
    /// Excitation amplitude, N m.
    pub m0: f64,
    /// Forcing (encounter) frequency, rad/s.
    pub omega: f64,
}

/// A cell-centred grid of initial conditions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// Cells along roll.
    pub n_phi: usize,
    /// Cells along roll rate.
    pub n_rate: usize,
    /// Roll range, rad.
    pub phi_range: [f64; 2],
    /// Roll-rate range, rad/s.
    pub rate_range: [f64; 2],
}

/// Time integration settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Integration {
    /// Simulated time, s.
    pub duration: f64,
    /// RK4 step, s.
    pub dt: f64,
}

/// A computed safe basin.
#[derive(Debug, Clone)]
pub struct Basin {
    /// The grid it was computed on.
    pub grid: Grid,
    /// Safe flag per cell; index = rate_row * n_phi + phi_col, lowest rate row first.
    pub safe: Vec<bool>,
    /// Time of capsize per cell, s (`f64::INFINITY` for safe cells).
    pub capsize_time: Vec<f64>,
    /// Number of safe cells.
    pub safe_cells: usize,
    /// RK4 point-steps actually integrated (work measure).
    pub point_steps: u64,
}

/// Compute the safe basin on the current rayon pool.
pub fn compute(_eq: &Equation, _grid: &Grid, _integ: &Integration) -> Result<Basin> {
    unimplemented!("skeleton")
}

impl Basin {
    /// Area of one cell, rad^2/s.
    pub fn cell_area(&self) -> f64 {
        unimplemented!("skeleton")
    }
    /// Safe area, rad^2/s.
    pub fn safe_area(&self) -> f64 {
        unimplemented!("skeleton")
    }
    /// CSV grid.
    pub fn to_csv(&self) -> String {
        unimplemented!("skeleton")
    }
}

/// Cells safe in both basins.
pub fn intersection_cells(_a: &Basin, _b: &Basin) -> usize {
    unimplemented!("skeleton")
}

/// Time-step check.
pub fn check_time_step(_eq: &Equation, _integ: &Integration) -> Result<Vec<String>> {
    unimplemented!("skeleton")
}
