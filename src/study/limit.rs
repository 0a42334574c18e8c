//! The limit search (docs/method.md, "Limit search, capsize diagram and Melnikov onset"): find
//! where a measure computed at wave height H (mean survivability, GIM, capsize from rest) first
//! crosses a level, by an upward scan from the heights already computed to the breaking height
//! of the waves, then bisection of the first crossing to a height tolerance.
//!
//! Survivability is not always monotone in H (eroded basins are fractal, and capsize from rest
//! can go safe -> unsafe -> safe). The limit is therefore defined as the first crossing found by
//! the scan; bisection refines that bracket only, and every height evaluated is kept so the
//! caller can show them.

use serde::Serialize;

use crate::Result;

/// Steepness at which deep-water regular waves break, H/lambda = 1/7 (Michell 1893), and the
/// breaking height lambda/7 of a wave frequency: one definition, in the roll model.
pub use crate::roll::{BREAKING_STEEPNESS, breaking_height};

/// Most scan steps between the lowest height and the breaking height: the scan step is at least
/// the breaking height divided by this.
pub const MAX_SCAN_STEPS: f64 = 32.0;

/// The scan step past the configured heights: their last spacing, but at least
/// `ceiling / MAX_SCAN_STEPS` so a scan to the breaking height stays affordable.
pub fn scan_step(heights: &[f64], ceiling: f64) -> f64 {
    let spacing = match heights {
        [.., a, b] if b > a => b - a,
        _ => 0.0,
    };
    spacing.max(ceiling / MAX_SCAN_STEPS)
}

/// A bracket of the first crossing: `lower` where the level was not crossed, `upper` where it
/// was (each computed), `upper - lower <= tolerance` after refinement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bracket {
    /// Highest height below the crossing where the level was not crossed, m (`None` when the
    /// lowest height computed is already past it).
    #[serde(rename = "lower_m")]
    pub lower: Option<f64>,
    /// Lowest height where it was crossed, m (`None` when not crossed up to the ceiling).
    #[serde(rename = "upper_m")]
    pub upper: Option<f64>,
}

impl Bracket {
    /// The crossing height, linearly interpolated inside the bracket between the two values, m.
    /// `None` when not crossed; the upper end when no lower end exists.
    pub fn interpolated(&self, points: &[(f64, f64)], level: f64) -> Option<f64> {
        let up = self.upper?;
        let Some(lo) = self.lower else {
            return Some(up);
        };
        let value = |h: f64| points.iter().find(|p| p.0 == h).map(|p| p.1);
        match (value(lo), value(up)) {
            (Some(a), Some(b)) if a != b => {
                let t = ((a - level) / (a - b)).clamp(0.0, 1.0);
                Some(lo + t * (up - lo))
            }
            _ => Some(up),
        }
    }
}

/// Find the first crossing of `crossed` among `points` (height, value), extending them by an
/// upward scan in steps of `step` up to `ceiling` (evaluated exactly as the last scan point) if
/// none is crossed yet, then bisect it until the bracket is at most `tolerance` wide. `eval`
/// computes a value; every evaluation is added to `points` (kept sorted by height). Values that
/// are NaN (undefined) are skipped by the scan and end the bisection.
///
/// The ceiling is the breaking height of the waves: points above it (configured heights of
/// waves that cannot exist) are kept in `points` but never bracket a crossing, so a limit is
/// never above the ceiling. When no point at or below it is crossed, the scan runs to the
/// ceiling itself even if a configured height above it was crossed.
pub fn first_crossing(
    points: &mut Vec<(f64, f64)>,
    crossed: impl Fn(f64) -> bool,
    step: f64,
    ceiling: f64,
    tolerance: f64,
    mut eval: impl FnMut(f64) -> Result<f64>,
) -> Result<Bracket> {
    let mut add = |points: &mut Vec<(f64, f64)>, h: f64| -> Result<f64> {
        if let Some(p) = points.iter().find(|p| p.0 == h) {
            return Ok(p.1);
        }
        let v = eval(h)?;
        let at = points.partition_point(|p| p.0 < h);
        points.insert(at, (h, v));
        Ok(v)
    };
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let below_ceiling = |points: &[(f64, f64)]| points.partition_point(|p| p.0 <= ceiling);
    let first = |points: &[(f64, f64)]| {
        points[..below_ceiling(points)]
            .iter()
            .position(|p| p.1.is_finite() && crossed(p.1))
    };
    let mut at = first(points);
    if at.is_none() && step > 0.0 {
        let n = below_ceiling(points);
        let mut h = if n == 0 { 0.0 } else { points[n - 1].0 };
        if n == 0 {
            // Nothing computed at or below the ceiling yet: start at the bottom.
            let v = add(points, 0.0)?;
            if v.is_finite() && crossed(v) {
                h = ceiling;
            }
        }
        while h < ceiling {
            // Whole steps from the last height, the ceiling itself as the last point.
            h = (h + step).min(ceiling);
            if (ceiling - h) < 1e-9 * ceiling {
                h = ceiling;
            }
            let v = add(points, h)?;
            if v.is_finite() && crossed(v) {
                break;
            }
        }
        at = first(points);
    }
    let Some(i) = at else {
        let n = below_ceiling(points);
        return Ok(Bracket {
            lower: points[..n]
                .iter()
                .rev()
                .find(|p| p.1.is_finite())
                .map(|p| p.0),
            upper: None,
        });
    };
    let mut upper = points[i].0;
    let Some(mut lower) = points[..i]
        .iter()
        .rev()
        .find(|p| p.1.is_finite())
        .map(|p| p.0)
    else {
        return Ok(Bracket {
            lower: None,
            upper: Some(upper),
        });
    };
    while upper - lower > tolerance {
        let mid = 0.5 * (lower + upper);
        if mid <= lower || mid >= upper {
            break;
        }
        let v = add(points, mid)?;
        if !v.is_finite() {
            break;
        }
        if crossed(v) {
            upper = mid;
        } else {
            lower = mid;
        }
    }
    Ok(Bracket {
        lower: Some(lower),
        upper: Some(upper),
    })
}

/// Heights above `limit` where the measure is back on the uncrossed side: survivability that is
/// not monotone in H.
pub fn recoveries(points: &[(f64, f64)], limit: f64, crossed: impl Fn(f64) -> bool) -> Vec<f64> {
    points
        .iter()
        .filter(|p| p.0 > limit && p.1.is_finite() && !crossed(p.1))
        .map(|p| p.0)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn breaking_height_is_a_seventh_of_the_deep_water_wave_length() {
        // T = 8 s: lambda = g T^2 / (2 pi) = 9.81 * 64 / 6.2832 = 99.924 m, H = 14.275 m.
        let omega = 2.0 * std::f64::consts::PI / 8.0;
        let h = breaking_height(omega);
        assert!((h - 9.81 * 64.0 / (2.0 * std::f64::consts::PI) / 7.0).abs() < 1e-12);
        assert!((h - 14.275).abs() < 1e-3, "{h}");
    }

    #[test]
    fn a_crossing_in_the_given_points_is_bisected_to_the_tolerance() {
        // value = 150 - 20 H crosses 100 at H = 2.5, between the given 2 and 3.
        let f = |h: f64| 150.0 - 20.0 * h;
        let mut pts: Vec<(f64, f64)> = [0.0, 1.0, 2.0, 3.0].iter().map(|&h| (h, f(h))).collect();
        let mut calls = 0;
        let b = first_crossing(
            &mut pts,
            |v| v < 100.0,
            1.0,
            10.0,
            0.01,
            |h| {
                calls += 1;
                Ok(f(h))
            },
        )
        .unwrap();
        let (lo, up) = (b.lower.unwrap(), b.upper.unwrap());
        assert!(up - lo <= 0.01 && lo <= 2.5 && 2.5 < up, "{b:?}");
        // 1 m halved to <= 0.01 m: 7 bisections (2^-7 = 0.0078), no scan.
        assert_eq!(calls, 7);
        assert!((b.interpolated(&pts, 100.0).unwrap() - 2.5).abs() < 1e-12);
        assert!(pts.windows(2).all(|w| w[0].0 < w[1].0), "sorted");
    }

    #[test]
    fn the_scan_stops_at_the_first_crossing_or_the_ceiling() {
        let mut pts = vec![(0.0, 150.0), (1.0, 140.0)];
        // Crossing at 4.2; steps of 1 from 1: 2, 3, 4, 5 (crossed), then bisect [4, 5].
        let b = first_crossing(
            &mut pts,
            |v| v < 100.0,
            1.0,
            10.0,
            0.1,
            |h| Ok(if h < 4.2 { 120.0 } else { 80.0 }),
        )
        .unwrap();
        assert!(b.lower.unwrap() < 4.2 && 4.2 <= b.upper.unwrap());
        assert!(b.upper.unwrap() - b.lower.unwrap() <= 0.1);
        assert!(!pts.iter().any(|p| p.0 > 5.0), "no scan past the crossing");
        // Never crossed: the scan ends exactly at the ceiling 3.5 (after 2 and 3).
        let mut pts = vec![(0.0, 150.0), (1.0, 140.0)];
        let b = first_crossing(&mut pts, |v| v < 100.0, 1.0, 3.5, 0.1, |_| Ok(120.0)).unwrap();
        assert_eq!(
            b,
            Bracket {
                lower: Some(3.5),
                upper: None
            }
        );
        assert_eq!(
            pts.iter().map(|p| p.0).collect::<Vec<_>>(),
            [0.0, 1.0, 2.0, 3.0, 3.5]
        );
    }

    #[test]
    fn a_non_monotone_measure_gives_the_scan_s_first_crossing() {
        // Below 100 only on (1.3, 1.6) and above 3: the scan in steps of 0.5 from 0 sees 1.5 first.
        let f = |h: f64| {
            if (1.3..1.6).contains(&h) || h > 3.0 {
                50.0
            } else {
                120.0
            }
        };
        let mut pts = vec![(0.0, f(0.0))];
        let b = first_crossing(&mut pts, |v| v < 100.0, 0.5, 5.0, 0.01, |h| Ok(f(h))).unwrap();
        assert!((b.upper.unwrap() - 1.3).abs() <= 0.01, "{b:?}");
        // Back above 100 higher up: said by `recoveries`.
        pts.push((2.0, f(2.0)));
        assert_eq!(recoveries(&pts, 1.3, |v| v < 100.0), vec![2.0]);
    }

    #[test]
    fn heights_above_the_ceiling_never_bracket_a_crossing() {
        // Issue 21 item 4: configured heights 16 and 20 m, breaking at 18.42 m; the measure
        // 100 + 10 (18.49 - H) crosses 100 at 18.49 m, above breaking. Expected: no crossing
        // (upper None), the scan evaluates the ceiling 18.42 exactly, nothing in (18.42, 20)
        // is evaluated, and the lower end is the ceiling.
        let f = |h: f64| 100.0 + 10.0 * (18.49 - h);
        let mut pts = vec![(16.0, f(16.0)), (20.0, f(20.0))];
        let mut evaluated = Vec::new();
        let b = first_crossing(
            &mut pts,
            |v| v < 100.0,
            4.0,
            18.42,
            0.01,
            |h| {
                evaluated.push(h);
                Ok(f(h))
            },
        )
        .unwrap();
        assert_eq!(
            b,
            Bracket {
                lower: Some(18.42),
                upper: None
            }
        );
        assert_eq!(evaluated, vec![18.42]);
        // Crossing at 18.0 m, below breaking: bracketed by 16 and the ceiling 18.42, never by
        // 20, and bisected to within 0.01 m of 18.0 (exact for this linear measure).
        let g = |h: f64| 100.0 + 10.0 * (18.0 - h);
        let mut pts = vec![(16.0, g(16.0)), (20.0, g(20.0))];
        let b = first_crossing(&mut pts, |v| v < 100.0, 4.0, 18.42, 0.01, |h| Ok(g(h))).unwrap();
        let (lo, up) = (b.lower.unwrap(), b.upper.unwrap());
        assert!(
            up <= 18.42 && lo < 18.0 && 18.0 <= up && up - lo <= 0.01,
            "{b:?}"
        );
        let h = b.interpolated(&pts, 100.0).unwrap();
        assert!((h - 18.0).abs() < 1e-9, "{h}");
        // Only heights above the ceiling computed: the scan starts at 0.
        let mut pts = vec![(20.0, 50.0)];
        let b = first_crossing(&mut pts, |v| v < 100.0, 10.0, 18.42, 0.01, |_| Ok(120.0)).unwrap();
        assert_eq!(b.upper, None);
        assert_eq!(b.lower, Some(18.42));
    }

    #[test]
    fn scan_step_follows_the_configured_spacing_with_a_floor() {
        assert_eq!(scan_step(&[0.0, 0.25, 0.5], 4.0), 0.25);
        assert_eq!(scan_step(&[0.0, 0.25, 0.5], 16.0), 0.5);
        assert_eq!(scan_step(&[0.0], 16.0), 0.5);
    }
}
