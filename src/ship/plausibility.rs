//! Plausibility of a validated ship: values that are each valid on their own but together point
//! to wrong units or a mixed-up loading condition. Two kinds, each naming the key, the value and
//! the likely cause:
//! - impossible: no ship can have them (GZ above half the breadth, a heel table in radians, a
//!   displacement a factor of 3 or more from rho CB Lpp B d, which is kg, lb or cubic feet, not a
//!   block coefficient). They are input errors; `--allow-implausible` turns them into warnings
//!   and is recorded wherever the verdict is printed.
//! - suspect: possible but likely wrong (a GM of another condition, 10 % off the displacement,
//!   head seas in a beam-sea model). They are warnings, printed next to the verdict.

use std::f64::consts::PI;

use super::{GzInput, Ship, TableSource};

/// Displacement and rho CB Lpp B d further apart than this (relative) are flagged.
pub const DISPLACEMENT_TOLERANCE: f64 = 0.10;
/// Displacement and rho CB Lpp B d a factor of this or more apart are impossible: a block
/// coefficient between 0.35 and 1 cannot explain it, a unit can (kg 1000, lb 2205, ft^3 35).
pub const DISPLACEMENT_IMPOSSIBLE_FACTOR: f64 = 3.0;
/// GM and the GZ table's initial slope further apart than this (relative) are flagged.
pub const GM_SLOPE_TOLERANCE: f64 = 0.15;
/// The table's first point above 0 must lie at or below this heel (deg) to estimate the slope.
const SLOPE_HEEL_MAX_DEG: f64 = 15.0;
/// Area 0-30 deg above this fraction of B (m rad) is absurd: even a GZ of B/4 over the whole
/// 30 deg gives 0.13 B.
const AREA_0_30_PER_BREADTH: f64 = 0.15;

/// What the plausibility checks found in one ship, each list in a fixed order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Findings {
    /// Values no ship can have: input errors unless `--allow-implausible`.
    pub impossible: Vec<String>,
    /// Possible but likely wrong: warnings.
    pub suspect: Vec<String>,
}

/// Every plausibility finding of `ship`.
pub fn findings(ship: &Ship) -> Findings {
    let mut found = Findings::default();
    let out = &mut found.suspect;
    let mut impossible = Vec::new();
    let h = &ship.hull;
    let deg = |r: f64| r.to_degrees();

    let hull_volume = h.block_coefficient * h.lpp * h.breadth * h.draft;
    let implied = h.water_density * hull_volume;
    let ratio = h.displacement / implied;
    let far =
        !(1.0 / DISPLACEMENT_IMPOSSIBLE_FACTOR..DISPLACEMENT_IMPOSSIBLE_FACTOR).contains(&ratio);
    if (ratio - 1.0).abs() > DISPLACEMENT_TOLERANCE {
        let list = if far { &mut impossible } else { &mut *out };
        list.push(format!(
            "plausibility: `hull.displacement_t` = {:.1} t is {ratio:.2} times rho CB Lpp B d = {:.1} t ({}): {}",
            h.displacement / 1000.0,
            implied / 1000.0,
            if far {
                format!("a factor of {DISPLACEMENT_IMPOSSIBLE_FACTOR} or more, which no block coefficient explains")
            } else {
                format!("more than {:.0} % apart", 100.0 * DISPLACEMENT_TOLERANCE)
            },
            if far {
                "likely a displacement in kg or lb, or dimensions in feet"
            } else {
                "likely a displacement in long tons, a wrong `hull.block_coefficient`, or a draught of another condition"
            }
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
        // With a restoring that varies in waves the ship is still excited, parametrically: the
        // roll model says so (`roll::wave_gz`), this is no plausibility finding then.
        let varies = (ship.geometry.is_some() || ship.gz_in_waves.is_some())
            && !ship.waves.spectrum.is_irregular();
        if !varies {
            out.push(format!(
                "plausibility: `waves.heading_deg` = {heading:.0} deg is head or following seas, but the roll excitation is a beam-sea model (M0 ~ sin mu = 0): the ship gets no roll moment at all; likely meant 90 (beam seas)"
            ));
        }
    }

    if let GzInput::Polynomial(c) = &ship.gz {
        // The polynomial at the loading condition (less the KG shift), sampled each degree to 90:
        // the same bound as a table's, so GZ in cm cannot pass as a polynomial either.
        let shift = ship.kg_shift();
        let gz_at = |p: f64| {
            let x2 = p * p;
            p * c.iter().rev().fold(0.0, |g, &ck| g * x2 + ck) - shift * p.sin()
        };
        let (at, gz_max) = (0..=90)
            .map(|d| (d as f64).to_radians())
            .map(|p| (p, gz_at(p)))
            .fold(
                (0.0, f64::NEG_INFINITY),
                |m, x| if x.1 > m.1 { x } else { m },
            );
        if gz_max > h.breadth / 2.0 {
            impossible.push(format!(
                "plausibility: `gz.polynomial` reaches GZ = {gz_max:.3} m at {:.0} deg, more than half the breadth (B/2 = {:.3} m), which no upright hull can: likely coefficients for GZ in cm or mm",
                deg(at),
                h.breadth / 2.0
            ));
        }
        if let Some(&c1) = c.first()
            && h.gm > 0.0
            && ((c1 - h.gm) / h.gm).abs() > GM_SLOPE_TOLERANCE
        {
            out.push(format!(
                "plausibility: `hull.gm_m` = {:.3} m but the first coefficient of `gz.polynomial` (the initial slope, GM) is {c1:.3} m ({:+.0} %, more than {:.0} % apart): likely a GM of another loading condition or coefficients in other units",
                h.gm,
                100.0 * (c1 - h.gm) / h.gm,
                100.0 * GM_SLOPE_TOLERANCE
            ));
        }
    }
    if let GzInput::Table { heel, gz, from, .. } = &ship.gz {
        let last = heel.last().copied().unwrap_or(0.0);
        if deg(last) < 10.0 {
            let looks_radians = last > 0.0 && deg(last) <= PI + 1e-9;
            let list = if looks_radians {
                &mut impossible
            } else {
                &mut *out
            };
            list.push(format!(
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
            impossible.push(format!(
                "plausibility: `gz.gz_m` reaches {gz_max:.3} m, more than half the breadth (B/2 = {:.3} m), which no upright hull can: likely GZ in cm or mm",
                h.breadth / 2.0
            ));
        }
        let area = trapezoid_to(heel, &moved, 30f64.to_radians());
        if let Some(a) = area
            && a > AREA_0_30_PER_BREADTH * h.breadth
        {
            impossible.push(format!(
                "plausibility: `gz.gz_m` gives an area 0-30 deg of {a:.3} m rad, absurd for a breadth of {:.2} m (at most about {:.2} m rad): likely GZ in cm or mm",
                h.breadth,
                AREA_0_30_PER_BREADTH * h.breadth
            ));
        }
        // A table computed from the hull has GM and GZ from the same offsets (KM - KG is its
        // exact initial slope, docs/hull.md 2): a difference at the first heel is the curve's
        // own shape (a small GM), not a GM of another condition.
        if let Some((p, g)) = heel
            .iter()
            .zip(&moved)
            .find(|&(&p, _)| p > 0.0)
            .map(|(&p, &g)| (p, g))
            && deg(p) <= SLOPE_HEEL_MAX_DEG
            && *from != TableSource::Geometry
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
    found.impossible = impossible;
    found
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

#[cfg(test)]
mod tests {
    use super::super::parse_str;

    /// ships/coaster45.toml's hull and table: plausible, no warning.
    const GOOD: &str = r#"
name = "t"
[hull]
lpp_m = 45.0
breadth_m = 9.0
depth_m = 4.0
draft_m = 2.6
block_coefficient = 0.64
displacement_t = 687.0
kg_m = 2.9
gm_m = 0.9
[gz]
heel_deg = [0, 10, 20, 30, 40, 50, 60, 70, 80]
gz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]
"#;

    /// Every finding, impossible ones first (the ship is built with `--allow-implausible`).
    fn warnings_of(text: &str) -> Vec<String> {
        let mut table = crate::ship::file::parse_table(text, "t.toml").unwrap();
        crate::ship::file::allow_implausible(&mut table);
        let ship = crate::ship::from_table(table, "t.toml").unwrap_or_else(|e| panic!("{e}"));
        let f = super::findings(&ship);
        f.impossible.into_iter().chain(f.suspect).collect()
    }

    /// The error without `--allow-implausible`.
    fn refused(text: &str) -> String {
        parse_str(text, "t.toml")
            .map(|_| ())
            .expect_err("an impossible input is an error")
            .to_string()
    }

    /// Exactly one warning, naming `key` and containing `cause`.
    fn one(text: &str, key: &str, cause: &str) {
        let w = warnings_of(text);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains(key) && w[0].contains(cause), "{}", w[0]);
    }

    #[test]
    fn a_plausible_ship_has_no_warning() {
        // 687 t against 1.025 x 0.64 x 45 x 9 x 2.6 = 690.8 t (0.5 %); slope 0.155 / sin 10 deg
        // = 0.893 m against GM 0.9 m (0.8 %).
        assert!(warnings_of(GOOD).is_empty(), "{:?}", warnings_of(GOOD));
    }

    #[test]
    fn a_displacement_ten_times_too_large() {
        // 6870 t is 9.945 times rho CB Lpp B d = 690.8 t.
        one(
            &GOOD.replace("displacement_t = 687.0", "displacement_t = 6870.0"),
            "`hull.displacement_t`",
            "9.95 times",
        );
        let e = refused(&GOOD.replace("displacement_t = 687.0", "displacement_t = 6870.0"));
        assert!(
            e.contains("`hull.displacement_t`") && e.contains("--allow-implausible"),
            "{e}"
        );
        // In kg: 687000 "t" is 994.55 times, refused; 15 % off (a wrong CB) is a warning only.
        let e = refused(&GOOD.replace("displacement_t = 687.0", "displacement_t = 687000.0"));
        assert!(e.contains("994.55 times") && e.contains("in kg"), "{e}");
        let w = parse_str(
            &GOOD.replace("displacement_t = 687.0", "displacement_t = 790.0"),
            "t.toml",
        )
        .unwrap()
        .warnings;
        assert!(w.len() == 1 && w[0].contains("1.14 times"), "{w:?}");
    }

    #[test]
    fn a_gm_of_another_condition() {
        // 1.2 m against the table's 0.893 m: 26 % apart, more than 15 %.
        one(
            &GOOD.replace("gm_m = 0.9", "gm_m = 1.2"),
            "`hull.gm_m`",
            "initial slope",
        );
    }

    #[test]
    fn gz_in_centimetres() {
        // 44.5 "m" of GZ on a 9 m beam: above B/2, and an area 0-30 deg of 11.5 m rad.
        let text = GOOD
            .replace(
                "gz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]",
                "gz_m = [0.0, 15.5, 30.0, 40.5, 44.5, 40.0, 27.0, 9.0, -12.0]",
            )
            .replace("gm_m = 0.9", "gm_m = 89.3");
        let w = warnings_of(&text);
        assert!(
            w.iter()
                .any(|w| w.contains("`gz.gz_m` reaches 44.500 m") && w.contains("cm")),
            "{w:?}"
        );
        assert!(
            w.iter()
                .any(|w| w.contains("area 0-30 deg") && w.contains("absurd")),
            "{w:?}"
        );
        let e = refused(&text);
        assert!(
            e.contains("`gz.gz_m` reaches 44.500 m") && e.contains("--allow-implausible"),
            "{e}"
        );
    }

    #[test]
    fn a_polynomial_in_centimetres() {
        // coaster45's degree-3 lever times 100: max GZ about 44 "m" on a 9 m beam; with GM kept
        // at 0.9 m its c1 = 90 is also 99 times GM.
        let poly = GOOD
            .replace(
                "heel_deg = [0, 10, 20, 30, 40, 50, 60, 70, 80]\n",
                "polynomial = [90.0, -49.31, -16.734, 8.272]\n",
            )
            .replace(
                "gz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]\n",
                "",
            );
        let e = refused(&poly);
        assert!(
            e.contains("`gz.polynomial` reaches GZ =") && e.contains("cm"),
            "{e}"
        );
        assert!(
            warnings_of(&poly)
                .iter()
                .any(|w| w.contains("first coefficient of `gz.polynomial`")),
            "{:?}",
            warnings_of(&poly)
        );
    }

    #[test]
    fn heel_given_in_radians() {
        // 0, 10, ..., 80 deg written in radians: the table ends at "1.396 deg".
        let rad: Vec<String> = (0..=8)
            .map(|k| format!("{:.4}", (10.0 * k as f64).to_radians()))
            .collect();
        let text = GOOD.replace(
            "heel_deg = [0, 10, 20, 30, 40, 50, 60, 70, 80]",
            &format!("heel_deg = [{}]", rad.join(", ")),
        );
        let w = warnings_of(&text);
        assert!(
            w.iter()
                .any(|w| w.contains("`gz.heel_deg` ends at 1.396 deg") && w.contains("radians")),
            "{w:?}"
        );
        assert!(refused(&text).contains("`gz.heel_deg` ends at 1.396 deg"));
    }

    #[test]
    fn a_flooding_angle_in_radians() {
        // 0.52 "deg" is 30 deg written in radians.
        one(
            &GOOD.replace("gm_m = 0.9", "gm_m = 0.9\nflooding_angle_deg = 0.52"),
            "`hull.flooding_angle_deg`",
            "radians (0.520 rad would be 29.8 deg)",
        );
    }

    #[test]
    fn head_seas_in_a_beam_sea_model() {
        for heading in ["0.0", "180.0"] {
            one(
                &format!("{GOOD}[waves]\nheading_deg = {heading}\n"),
                "`waves.heading_deg`",
                "no roll moment",
            );
        }
    }
}
