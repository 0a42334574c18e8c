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

/// Basin requests a limit search is expected to add past heights up to `from` (m): half the
/// scan steps to the `ceiling`, the bisections of the limit and of the zero height to
/// `tolerance`, each `per_height` requests, and the two basins of the resolution estimate. An
/// estimate for progress bars (the search decides as it goes), never used for a result.
pub fn expected_search_requests(
    from: f64,
    step: f64,
    ceiling: f64,
    tolerance: f64,
    per_height: u64,
) -> u64 {
    if !(step > 0.0 && tolerance > 0.0 && ceiling > from) {
        return 0;
    }
    let scan = ((ceiling - from) / step / 2.0).ceil() as u64;
    let halvings = (step / tolerance).log2().ceil().max(0.0) as u64;
    per_height * (scan + 2 * halvings) + 2
}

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
    /// With no crossing: the lowest height where the value is undefined (NaN), where the scan
    /// stopped, m. The search then says nothing from there up: "not crossed up to the
    /// ceiling" would be a verdict read from NaN.
    #[serde(rename = "undefined_from_m")]
    pub undefined: Option<f64>,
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

/// The scan height after `h` in steps of `step` up to `ceiling`: a whole step up, the ceiling
/// itself as the last point (a height within 1e-9 of it relative is the ceiling).
pub fn next_scan_height(h: f64, step: f64, ceiling: f64) -> f64 {
    let h = (h + step).min(ceiling);
    if (ceiling - h) < 1e-9 * ceiling {
        ceiling
    } else {
        h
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
    eval: impl FnMut(f64) -> Result<f64>,
) -> Result<Bracket> {
    first_crossing_ahead(points, crossed, step, ceiling, tolerance, 0, |_| {}, eval)
}

/// [`first_crossing`], announcing ahead of every evaluation the heights it may evaluate next:
/// `announce` gets the height about to be evaluated first, then up to `ahead - 1` more in the
/// order the search would ask for them (the next scan heights; in the bisection the midpoints
/// of the bracket's halves, quarters, ... breadth first, down to the tolerance), none of them
/// already in `points`. A caller whose evaluations are cheaper together (the diagram's capsize
/// from rest: one trajectory per height, many trajectories per run of the lane kernel) computes
/// them in one batch and answers `eval` from it. The search itself is unchanged, height for
/// height: only `eval` decides, and a height announced but never evaluated is never in
/// `points`. `ahead` 0 announces nothing.
pub fn first_crossing_ahead(
    points: &mut Vec<(f64, f64)>,
    crossed: impl Fn(f64) -> bool,
    step: f64,
    ceiling: f64,
    tolerance: f64,
    ahead: usize,
    mut announce: impl FnMut(&[f64]),
    mut eval: impl FnMut(f64) -> Result<f64>,
) -> Result<Bracket> {
    // The scan height after `h`: a whole step up, the ceiling itself as the last point.
    let next_scan = |h: f64| next_scan_height(h, step, ceiling);
    let scan_from = |h: f64| {
        std::iter::successors(Some(h), |&h| (h < ceiling).then(|| next_scan(h)))
            .take(ahead)
            .collect::<Vec<f64>>()
    };
    let mut add =
        |points: &mut Vec<(f64, f64)>, h: f64, next: &dyn Fn() -> Vec<f64>| -> Result<f64> {
            if let Some(p) = points.iter().find(|p| p.0 == h) {
                return Ok(p.1);
            }
            if ahead > 0 {
                let mut heights = next();
                heights.retain(|&g| !points.iter().any(|p| p.0 == g));
                announce(&heights);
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
            let v = add(points, 0.0, &|| scan_from(0.0))?;
            if v.is_finite() && crossed(v) {
                h = ceiling;
            }
        }
        while h < ceiling {
            h = next_scan(h);
            let v = add(points, h, &|| scan_from(h))?;
            // An undefined value ends the scan: nothing above it can be claimed.
            if !v.is_finite() || crossed(v) {
                break;
            }
        }
        at = first(points);
    }
    let Some(i) = at else {
        let n = below_ceiling(points);
        // The lowest undefined height: no claim at or above it.
        let undefined = points[..n].iter().find(|p| !p.1.is_finite()).map(|p| p.0);
        let lower = points[..n]
            .iter()
            .rev()
            .find(|p| p.1.is_finite() && undefined.is_none_or(|u| p.0 < u))
            .map(|p| p.0);
        return Ok(Bracket {
            lower,
            upper: None,
            undefined,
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
            undefined: None,
        });
    };
    while upper - lower > tolerance {
        let mid = 0.5 * (lower + upper);
        if mid <= lower || mid >= upper {
            break;
        }
        let v = add(points, mid, &|| midpoints(lower, upper, tolerance, ahead))?;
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
        undefined: None,
    })
}

/// The midpoints the bisection of `[lower, upper]` to `tolerance` may evaluate, breadth first
/// (the middle, then the middles of both halves, ...), at most `count`: each by the bisection's
/// own formula 0.5 (lo + up) and test, so every height it evaluates is one of these, bit for bit.
fn midpoints(lower: f64, upper: f64, tolerance: f64, count: usize) -> Vec<f64> {
    let mut brackets = std::collections::VecDeque::from([(lower, upper)]);
    let mut out = Vec::new();
    while out.len() < count
        && let Some((lo, up)) = brackets.pop_front()
    {
        let mid = 0.5 * (lo + up);
        if up - lo > tolerance && mid > lo && mid < up {
            out.push(mid);
            brackets.push_back((lo, mid));
            brackets.push_back((mid, up));
        }
    }
    out
}

/// A limit whose uncertainty exceeds this many height tolerances is coarsely resolved: it is
/// printed with its uncertainty and warned about ([`coarse`]).
pub const RESOLUTION_FACTOR: f64 = 10.0;

/// Whether a limit of uncertainty `u` (m) is resolved more coarsely than [`RESOLUTION_FACTOR`]
/// height tolerances `tolerance` (m): a warning to refine the grid before relying on it.
pub fn coarse(u: f64, tolerance: f64) -> bool {
    u > RESOLUTION_FACTOR * tolerance
}

/// Largest uncertainty, as a fraction of the limit itself, of a limit a verdict may rest on.
pub const UNRESOLVED_FRACTION: f64 = 0.5;

/// Whether a limit `l` (m) of uncertainty `u` (m) is unresolved: `u` above
/// [`UNRESOLVED_FRACTION`] of `l`, so that the grid cannot place it within half its own value
/// (2.4 +- 2.4 m could lie anywhere from 0 up). No verdict is read from such a limit: a diagram
/// neither ranks its period nor calls it breaking-limited (that it reaches breaking within its
/// uncertainty says nothing then). NaN counts as unresolved.
pub fn unresolved(l: f64, u: f64) -> bool {
    u.is_nan() || l.is_nan() || u > UNRESOLVED_FRACTION * l
}

/// Coarsening factor of the grid that estimates a limit's resolution: half the cells along
/// each axis (docs/method.md, "Resolution of a limit").
pub const COARSE_FACTOR: usize = 2;

/// The grid of the resolution estimate: `grid` with [`COARSE_FACTOR`] times fewer cells along
/// each axis (at least 2), over the same window.
pub fn coarse_grid(grid: &crate::basin::Grid) -> crate::basin::Grid {
    crate::basin::Grid {
        n_phi: (grid.n_phi / COARSE_FACTOR).max(2),
        n_rate: (grid.n_rate / COARSE_FACTOR).max(2),
        ..*grid
    }
}

/// The mean survivability at `h` on the coarse grid (real basin `real`, reference `imo`) and
/// the error it bounds: its distance from 100 % plus one coarse cell's share of the reference
/// (the coarse mean cannot resolve less, so a coarse mean that happens to equal 100 % is no
/// proof). (coarse mean %, error in percentage points).
pub fn coarse_error(h: f64, real: &crate::basin::Basin, imo: &crate::basin::Basin) -> (f64, f64) {
    let mean = crate::study::survival::row(h, real, imo, real, 0.0).mean_pct;
    (mean, (mean - 100.0).abs() + 100.0 / imo.safe_cells as f64)
}

/// How far a crossing of `level` at `limit` can move when every value of the curve carries an
/// error of `delta` (docs/method.md, "Resolution of a limit"): the curve through `points`
/// (piecewise linear, undefined values skipped) is followed from `limit` downward until it
/// rises above `level + delta` and upward until it falls below `level - delta`; the
/// uncertainty is the larger distance from `limit` to those heights, at least `half_bracket`.
/// A curve that never leaves the band below the limit gives the distance to the lowest height
/// computed, one that never leaves it above gives the distance to `ceiling` (the breaking
/// height): a flat curve near the level puts the limit anywhere along it.
pub fn uncertainty(
    points: &[(f64, f64)],
    limit: f64,
    level: f64,
    delta: f64,
    ceiling: f64,
    half_bracket: f64,
) -> f64 {
    let finite: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.1.is_finite() && p.0 <= ceiling)
        .collect();
    let cross = |a: (f64, f64), b: (f64, f64), v: f64| {
        if a.1 == b.1 {
            b.0
        } else {
            a.0 + ((v - a.1) / (b.1 - a.1)).clamp(0.0, 1.0) * (b.0 - a.0)
        }
    };
    // Downward from (limit, level).
    let mut prev = (limit, level);
    let mut low = finite.first().map_or(limit, |p| p.0.min(limit));
    for &p in finite.iter().rev().filter(|p| p.0 < limit) {
        if p.1 > level + delta {
            low = cross(prev, p, level + delta);
            break;
        }
        prev = p;
    }
    // Upward.
    let mut prev = (limit, level);
    let mut high = ceiling.max(limit);
    for &p in finite.iter().filter(|p| p.0 > limit) {
        if p.1 < level - delta {
            high = cross(prev, p, level - delta);
            break;
        }
        prev = p;
    }
    (limit - low).max(high - limit).max(half_bracket)
}

/// Decimals to print a height with an uncertainty `u`, m: down to the uncertainty's first
/// significant digit, at most 2 (centimetres) and at least 0.
pub fn decimals(u: Option<f64>) -> usize {
    match u {
        Some(u) if u.is_finite() && u > 0.0 => (-u.log10().floor()).clamp(0.0, 2.0) as usize,
        _ => 2,
    }
}

/// `h` m, with its uncertainty when known: "5.0 +- 0.7" (decimals from [`decimals`]).
pub fn with_uncertainty(h: f64, u: Option<f64>) -> String {
    let d = decimals(u);
    match u {
        Some(u) if u.is_finite() => format!("{h:.d$} +- {u:.d$}"),
        _ => format!("{h:.d$}"),
    }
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
                upper: None,
                undefined: None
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
                upper: None,
                undefined: None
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
    fn an_undefined_value_ends_the_scan_without_a_verdict() {
        // Issue 23 item 2: the measure is 120 (never crossed) up to 2.5 and undefined (NaN, an
        // empty reference basin) from 3; the scan in steps of 1 from 1 evaluates 2 and 3 and
        // stops. Expected: no crossing, lower 2, undefined from 3, nothing above 3 evaluated.
        let f = |h: f64| if h < 2.5 { 120.0 } else { f64::NAN };
        let mut pts = vec![(0.0, 150.0), (1.0, 140.0)];
        let b = first_crossing(&mut pts, |v| v < 100.0, 1.0, 10.0, 0.1, |h| Ok(f(h))).unwrap();
        assert_eq!(
            b,
            Bracket {
                lower: Some(2.0),
                upper: None,
                undefined: Some(3.0)
            }
        );
        assert_eq!(pts.last().unwrap().0, 3.0);
    }

    #[test]
    fn the_uncertainty_of_a_limit_follows_the_slope_and_the_flatness_of_the_curve() {
        // A straight curve 150 - 20 H crosses 100 at 2.5 with slope -20 %/m: an error of 1 % in
        // the values moves the limit by 1/20 = 0.05 m either way (expected 0.05, to 1e-12).
        let pts: Vec<(f64, f64)> = [0.0, 1.0, 2.0, 3.0, 4.0]
            .iter()
            .map(|&h| (h, 150.0 - 20.0 * h))
            .collect();
        let u = uncertainty(&pts, 2.5, 100.0, 1.0, 7.0, 0.005);
        assert!((u - 0.05).abs() < 1e-12, "{u}");
        // Flat near 100 %: within 0.6 points of 100 from 0 to 6 m, then falling 10 %/m; limit
        // at 6 m, error 1 %. Downward the curve never leaves 100 +- 1: the limit can be anywhere
        // down to 0 (6 m); upward it leaves 99 at 6.1 m. Expected 6 m.
        let flat = vec![
            (0.0, 100.6),
            (2.0, 100.4),
            (4.0, 100.5),
            (6.0, 100.0),
            (8.0, 80.0),
        ];
        let u = uncertainty(&flat, 6.0, 100.0, 1.0, 14.0, 0.005);
        assert!((u - 6.0).abs() < 1e-12, "{u}");
        // No error: half the bracket.
        assert_eq!(uncertainty(&pts, 2.5, 100.0, 0.0, 7.0, 0.005), 0.005);
        // Never leaving the band above: up to the ceiling 3.0 (0.5 m above the limit).
        let u = uncertainty(&pts[..3], 2.5, 100.0, 100.0, 3.0, 0.0);
        assert!((u - 2.5).abs() < 1e-12, "{u}"); // down to 0: 2.5 m
        assert_eq!(with_uncertainty(5.004, Some(0.7)), "5.0 +- 0.7");
        assert_eq!(with_uncertainty(2.4871, Some(0.03)), "2.49 +- 0.03");
        assert_eq!(with_uncertainty(12.4, Some(3.2)), "12 +- 3");
        assert_eq!(with_uncertainty(2.4871, None), "2.49");
    }

    #[test]
    fn scan_step_follows_the_configured_spacing_with_a_floor() {
        assert_eq!(scan_step(&[0.0, 0.25, 0.5], 4.0), 0.25);
        assert_eq!(scan_step(&[0.0, 0.25, 0.5], 16.0), 0.5);
        assert_eq!(scan_step(&[0.0], 16.0), 0.5);
    }

    #[test]
    fn announcing_ahead_changes_no_evaluation_and_announces_every_one() {
        // The searches of the tests above (a crossing in the scan, none up to the ceiling, a
        // non-monotone measure, a crossing among given points, a scan from no points at all), run
        // with announcements of 1, 3, 8 and 32 heights and answered from a memo of every
        // announced height: expected the same bracket and the same points, bit for bit, as
        // without, and every evaluated height announced just before it is evaluated, first in
        // its announcement.
        // (given points, scan step, ceiling, tolerance, measure).
        type Case = (Vec<(f64, f64)>, f64, f64, f64, fn(f64) -> f64);
        let cases: Vec<Case> = vec![
            (vec![(0.0, 150.0), (1.0, 140.0)], 1.0, 10.0, 0.1, |h| {
                if h < 4.2 { 120.0 } else { 80.0 }
            }),
            (vec![(0.0, 150.0), (1.0, 140.0)], 1.0, 3.5, 0.1, |_| 120.0),
            (vec![(0.0, 120.0)], 0.5, 5.0, 0.01, |h| {
                if (1.3..1.6).contains(&h) || h > 3.0 {
                    50.0
                } else {
                    120.0
                }
            }),
            (vec![(0.0, 150.0), (3.0, 90.0)], 1.0, 10.0, 0.001, |h| {
                150.0 - 20.0 * h
            }),
            (
                vec![],
                0.3,
                7.7,
                1e-6,
                |h| if h > 5.55 { 50.0 } else { 120.0 },
            ),
        ];
        for (start, step, ceiling, tol, f) in cases {
            let mut plain = start.clone();
            let expected =
                first_crossing(&mut plain, |v| v < 100.0, step, ceiling, tol, |h| Ok(f(h)))
                    .unwrap();
            for ahead in [1, 3, 8, 32] {
                let memo = std::cell::RefCell::new(std::collections::HashMap::new());
                let head = std::cell::Cell::new(None);
                let mut pts = start.clone();
                let got = first_crossing_ahead(
                    &mut pts,
                    |v| v < 100.0,
                    step,
                    ceiling,
                    tol,
                    ahead,
                    |hs: &[f64]| {
                        assert!(!hs.is_empty() && hs.len() <= ahead, "{hs:?}");
                        head.set(Some(hs[0].to_bits()));
                        for &h in hs {
                            memo.borrow_mut().insert(h.to_bits(), f(h));
                        }
                    },
                    |h| {
                        assert_eq!(
                            head.take(),
                            Some(h.to_bits()),
                            "announced first, just before"
                        );
                        let v = memo.borrow_mut().remove(&h.to_bits());
                        Ok(v.expect("announced before it is evaluated"))
                    },
                )
                .unwrap();
                assert_eq!(got, expected, "ahead {ahead}");
                let bits =
                    |p: &[(f64, f64)]| -> Vec<u64> { p.iter().map(|q| q.0.to_bits()).collect() };
                assert_eq!(bits(&pts), bits(&plain), "ahead {ahead}");
            }
        }
    }
}
