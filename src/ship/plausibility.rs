//! Plausibility of a validated ship: values that are each valid on their own but together point
//! to wrong units or a mixed-up loading condition (GZ in cm, heel in radians, a displacement ten
//! times too large). These are warnings, not errors: each names the key and the likely cause,
//! and reaches stderr and `summary.json`.

use std::f64::consts::PI;

use super::{GzInput, Ship};

/// Displacement and rho CB Lpp B d further apart than this (relative) are flagged.
pub const DISPLACEMENT_TOLERANCE: f64 = 0.10;
/// GM and the GZ table's initial slope further apart than this (relative) are flagged.
pub const GM_SLOPE_TOLERANCE: f64 = 0.15;
/// The table's first point above 0 must lie at or below this heel (deg) to estimate the slope.
const SLOPE_HEEL_MAX_DEG: f64 = 15.0;
/// Area 0-30 deg above this fraction of B (m rad) is absurd: even a GZ of B/4 over the whole
/// 30 deg gives 0.13 B.
const AREA_0_30_PER_BREADTH: f64 = 0.15;

/// Every plausibility warning of `ship`, in a fixed order.
pub fn warnings(ship: &Ship) -> Vec<String> {
    let mut out = Vec::new();
    let h = &ship.hull;
    let deg = |r: f64| r.to_degrees();

    let hull_volume = h.block_coefficient * h.lpp * h.breadth * h.draft;
    let implied = h.water_density * hull_volume;
    let ratio = h.displacement / implied;
    if (ratio - 1.0).abs() > DISPLACEMENT_TOLERANCE {
        out.push(format!(
            "plausibility: `hull.displacement_t` = {:.1} t is {ratio:.2} times rho CB Lpp B d = {:.1} t (more than {:.0} % apart): likely a displacement in kg or long tons, dimensions in feet, or a wrong `hull.block_coefficient`",
            h.displacement / 1000.0,
            implied / 1000.0,
            100.0 * DISPLACEMENT_TOLERANCE
        ));
    }

    if let Some(f) = h.flooding_angle
        && deg(f) < 5.0
    {
        out.push(format!(
            "plausibility: `hull.flooding_angle_deg` = {:.3} deg is below 5 deg: likely given in radians ({:.3} rad would be {:.1} deg)",
            deg(f),
            deg(f),
            deg(f).to_degrees()
        ));
    }

    let heading = deg(ship.waves.heading);
    if ship.waves.excitation_per_height.is_none()
        && ((heading - 0.0).abs() < 1e-9 || (heading - 180.0).abs() < 1e-9)
    {
        out.push(format!(
            "plausibility: `waves.heading_deg` = {heading:.0} deg is head or following seas, but the roll excitation is a beam-sea model (M0 ~ sin mu = 0): the ship gets no roll moment at all; likely meant 90 (beam seas)"
        ));
    }

    if let GzInput::Table { heel, gz, .. } = &ship.gz {
        let last = heel.last().copied().unwrap_or(0.0);
        if deg(last) < 10.0 {
            let looks_radians = last > 0.0 && deg(last) <= PI + 1e-9;
            out.push(format!(
                "plausibility: `gz.heel_deg` ends at {:.3} deg, below 10 deg{}",
                deg(last),
                if looks_radians {
                    format!(
                        ": it looks like radians ({:.3} rad = {:.1} deg); give the heel in degrees",
                        deg(last),
                        deg(last).to_degrees()
                    )
                } else {
                    ": the table cannot describe the range the criteria and capsizing need"
                        .to_string()
                }
            ));
        }
        // The table at the loading condition's KG, as the fit and the criteria read it.
        let shift = ship.kg_shift();
        let moved: Vec<f64> = heel
            .iter()
            .zip(gz)
            .map(|(&p, &g)| g - shift * p.sin())
            .collect();
        let gz_max = moved.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if gz_max > h.breadth / 2.0 {
            out.push(format!(
                "plausibility: `gz.gz_m` reaches {gz_max:.3} m, more than half the breadth (B/2 = {:.3} m), which no upright hull can: likely GZ in cm or mm",
                h.breadth / 2.0
            ));
        }
        let area = trapezoid_to(heel, &moved, 30f64.to_radians());
        if let Some(a) = area
            && a > AREA_0_30_PER_BREADTH * h.breadth
        {
            out.push(format!(
                "plausibility: `gz.gz_m` gives an area 0-30 deg of {a:.3} m rad, absurd for a breadth of {:.2} m (at most about {:.2} m rad): likely GZ in cm or mm",
                h.breadth,
                AREA_0_30_PER_BREADTH * h.breadth
            ));
        }
        if let Some((p, g)) = heel
            .iter()
            .zip(&moved)
            .find(|&(&p, _)| p > 0.0)
            .map(|(&p, &g)| (p, g))
            && deg(p) <= SLOPE_HEEL_MAX_DEG
        {
            // GZ / sin(phi) is GM plus the wall-sided term BM tan^2(phi)/2, a few per cent at
            // 10 deg: well inside the tolerance.
            let slope = g / p.sin();
            if h.gm > 0.0 && ((slope - h.gm) / h.gm).abs() > GM_SLOPE_TOLERANCE {
                out.push(format!(
                    "plausibility: `hull.gm_m` = {:.3} m but the GZ table's initial slope GZ/sin(phi) at {:.1} deg is {slope:.3} m ({:+.0} %, more than {:.0} % apart): likely a GM of another loading condition, a GM not corrected for free surface, or a table at another KG (say which in `gz.reference_kg_m`)",
                    h.gm,
                    deg(p),
                    100.0 * (slope - h.gm) / h.gm,
                    100.0 * GM_SLOPE_TOLERANCE
                ));
            }
        }
    }
    out
}

/// Trapezoidal area of the table from 0 to `to` (rad), if the table reaches it; (0, 0) is the
/// implied first point when the table starts above 0.
fn trapezoid_to(heel: &[f64], gz: &[f64], to: f64) -> Option<f64> {
    if heel.last().is_none_or(|&l| l < to) {
        return None;
    }
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(heel.len() + 1);
    if heel.first().is_some_and(|&h| h > 0.0) {
        pts.push((0.0, 0.0));
    }
    pts.extend(heel.iter().copied().zip(gz.iter().copied()));
    let mut area = 0.0;
    for w in pts.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x0 >= to {
            break;
        }
        let x1c = x1.min(to);
        let y1c = y0 + (y1 - y0) * (x1c - x0) / (x1 - x0);
        area += 0.5 * (y0 + y1c) * (x1c - x0);
    }
    Some(area)
}
