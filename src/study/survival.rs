//! Survivability curves (docs/method.md section 5): per wave height, the real ship's safe area against
//! the IMO minimum ship's, total/covered/mean percentages, GIM, and the limiting wave heights.

use serde::Serialize;

/// One row of `survivability.csv`.
#[derive(Debug, Clone, Serialize)]
pub struct SurvivabilityRow {
    /// Wave height H, m.
    pub wave_height_m: f64,
    /// A(S_ship(H)), rad^2/s.
    pub safe_area_ship: f64,
    /// A(S_imo), rad^2/s (calm or the same H, per the reference).
    pub safe_area_imo: f64,
    /// A(S_ship(H) and S_imo), rad^2/s.
    pub covered_area: f64,
    /// 100 A(S_ship(H)) / A(S_imo).
    pub total_pct: f64,
    /// 100 A(S_ship(H) and S_imo) / A(S_imo).
    pub covered_pct: f64,
    /// (total_pct + covered_pct) / 2.
    pub mean_pct: f64,
    /// A(S_ship(H)) / A(S_ship(0)).
    pub gim: f64,
    /// Local integrity: radius of the largest safe disc around the upright state, in coordinates
    /// normalised by phi_v and omega_n phi_v of the real ship, relative to its calm value.
    pub lim: f64,
}

/// The columns of `survivability.csv`, in order (docs/cli.md, plus `lim`).
pub const COLUMNS: [&str; 9] = [
    "wave_height_m",
    "safe_area_ship",
    "safe_area_imo",
    "covered_area",
    "total_pct",
    "covered_pct",
    "mean_pct",
    "gim",
    "lim",
];

impl SurvivabilityRow {
    /// The row's values in the order of [`COLUMNS`].
    pub fn values(&self) -> [f64; 9] {
        [
            self.wave_height_m,
            self.safe_area_ship,
            self.safe_area_imo,
            self.covered_area,
            self.total_pct,
            self.covered_pct,
            self.mean_pct,
            self.gim,
            self.lim,
        ]
    }

    /// The row from its values in the order of [`COLUMNS`] (the inverse of [`Self::values`]), as
    /// a partial result of a sharded study stores it.
    pub fn from_values(v: [f64; 9]) -> Self {
        let [
            wave_height_m,
            safe_area_ship,
            safe_area_imo,
            covered_area,
            total_pct,
            covered_pct,
            mean_pct,
            gim,
            lim,
        ] = v;
        SurvivabilityRow {
            wave_height_m,
            safe_area_ship,
            safe_area_imo,
            covered_area,
            total_pct,
            covered_pct,
            mean_pct,
            gim,
            lim,
        }
    }

    /// The row as CSV fields ([`crate::numbers::csv`]).
    pub fn csv_fields(&self) -> String {
        self.values().map(crate::numbers::csv).join(",")
    }
}

use crate::basin::{self, Basin};
use crate::roll::wave_slope;

/// The survivability curves of one assessment and what they say.
#[derive(Debug, Clone, Serialize)]
pub struct Survivability {
    /// One row per wave height, in increasing H.
    pub rows: Vec<SurvivabilityRow>,
    /// Where mean_pct first falls below 100 %, interpolated linearly, m.
    pub limiting_height: Option<f64>,
    /// Where mean_pct reaches 0 %, interpolated linearly, m.
    pub zero_height: Option<f64>,
    /// The verdict in words, including "not reached within the heights computed".
    pub verdict: String,
}

/// Build one survivability row from the real ship's basin at H, the reference IMO basin
/// (calm, or the same H), the real ship's calm basin (for GIM) and the LIM already measured.
pub fn row(
    height: f64,
    ship: &Basin,
    imo: &Basin,
    ship_calm: &Basin,
    lim: f64,
) -> SurvivabilityRow {
    let cell = ship.cell_area();
    let safe_area_ship = ship.safe_cells as f64 * cell;
    let safe_area_imo = imo.safe_cells as f64 * cell;
    let covered_cells = basin::intersection_cells(ship, imo);
    let covered_area = covered_cells as f64 * cell;
    // An empty reference (possible with `same-waves` at large H) makes the percentages
    // undefined, not zero: the ship is not dead because the reference is. The percentages are
    // ratios of whole cell counts (the cell area cancels), formed as 100 n / d: a mean of
    // exactly 100 % (n_ship + n_covered = 2 n_imo) is then exactly 100, not 99.99999999999999
    // from rounded areas, so a tie is the pass that the rule ">= 100 %" says it is.
    let pct = |n: usize, d: usize| {
        if imo.safe_cells == 0 {
            f64::NAN
        } else {
            100.0 * n as f64 / d as f64
        }
    };
    let total_pct = pct(ship.safe_cells, imo.safe_cells);
    let covered_pct = pct(covered_cells, imo.safe_cells);
    SurvivabilityRow {
        wave_height_m: height,
        safe_area_ship,
        safe_area_imo,
        covered_area,
        total_pct,
        covered_pct,
        mean_pct: pct(ship.safe_cells + covered_cells, 2 * imo.safe_cells),
        gim: if ship_calm.safe_cells == 0 {
            0.0
        } else {
            ship.safe_cells as f64 / ship_calm.safe_cells as f64
        },
        lim,
    }
}

/// Why every survivability percentage is undefined, or `None` when it is not: the reference, the
/// IMO minimum ship's calm basin, has no safe cell, so each A(S_ship) / A(S_imo) is 0/0. Such a
/// run must end in an error naming the cause and the key (issue: NaN never becomes a verdict);
/// a reference that is empty only in waves (`same-waves`) leaves its heights undefined instead.
pub fn undefined_reference(
    imo_calm: &Basin,
    grid: &basin::Grid,
    model: &crate::roll::RollModel,
) -> Option<String> {
    if imo_calm.safe_cells > 0 {
        return None;
    }
    let [p0, p1] = grid.phi_range;
    let [r0, r1] = grid.rate_range;
    let contains_upright = p0 <= 0.0 && 0.0 <= p1 && r0 <= 0.0 && 0.0 <= r1;
    let cause = if !contains_upright {
        format!(
            "the basin window, roll [{p0}, {p1}] rad x rate [{r0}, {r1}] rad/s (`basin.roll_range_rad`, `basin.rate_range_rad_s`), does not contain the upright state (0, 0), so no cell of it can stay upright; give ranges around 0 (or \"auto\")"
        )
    } else {
        let (b1, b2, b3) = (
            model.damping.b1.value,
            model.damping.b2.value,
            model.damping.b3.value,
        );
        format!(
            "every cell of the window roll [{p0}, {p1}] rad x rate [{r0}, {r1}] rad/s capsizes in calm water, which a ship with positive stability does not do; the roll damping B1 = {b1:e} N m s/rad, B2 = {b2:e} N m s^2/rad^2, B3 = {b3:e} N m s^3/rad^3 (`roll.linear_damping`, `roll.quadratic_damping`, `roll.cubic_damping`, `roll.damping_ratio`, or the Ikeda estimate from `hull`) is the likely cause: a damping this large makes the RK4 step unstable (`basin.time_step_s`) or the arithmetic overflow"
        )
    };
    Some(format!(
        "survivability is undefined: the IMO minimum ship has no safe cell in calm water, so every percentage of its safe area is 0/0; {cause}"
    ))
}

/// Radius of the largest disc around the upright state (0, 0) that touches no capsized cell, in
/// normalised coordinates (phi / phi_scale, rate / rate_scale): the distance to the nearest
/// point of any capsized cell, so 0 when a cell at the origin capsizes (and for an empty basin).
pub fn safe_disc_radius(basin: &Basin, phi_scale: f64, rate_scale: f64) -> f64 {
    let g = &basin.grid;
    let dphi = (g.phi_range[1] - g.phi_range[0]) / g.n_phi as f64;
    let drate = (g.rate_range[1] - g.rate_range[0]) / g.n_rate as f64;
    let (half_phi, half_rate) = (0.5 * dphi / phi_scale, 0.5 * drate / rate_scale);
    let mut nearest = f64::INFINITY;
    for j in 0..g.n_rate {
        let rate = (g.rate_range[0] + (j as f64 + 0.5) * drate) / rate_scale;
        let gap_rate = (rate.abs() - half_rate).max(0.0);
        for i in 0..g.n_phi {
            if !basin.safe[j * g.n_phi + i] {
                let phi = (g.phi_range[0] + (i as f64 + 0.5) * dphi) / phi_scale;
                nearest = nearest.min((phi.abs() - half_phi).max(0.0).hypot(gap_rate));
            }
        }
    }
    // A disc can never reach past the grid edge: cells beyond it were not computed.
    let edge = [
        -g.phi_range[0] / phi_scale,
        g.phi_range[1] / phi_scale,
        -g.rate_range[0] / rate_scale,
        g.rate_range[1] / rate_scale,
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min)
    .max(0.0);
    nearest.min(edge)
}

/// Heights where `mean_pct` first falls below `level`, linearly interpolated between the last
/// row at or above it and the first below it. `Some(h0)` if the first row is already below.
pub fn crossing(rows: &[SurvivabilityRow], level: f64, strict: bool) -> Option<f64> {
    crossing_bracket(rows, level, strict).map(|(h, _)| h)
}

/// The (height, mean %) of the two computed rows a crossing was interpolated between.
type Bracket = [(f64, f64); 2];

/// [`crossing`] with the bracket it was interpolated in: the (height, mean %) of the last row
/// at or above `level` and of the first below it (`None` when the first row is already below).
fn crossing_bracket(
    rows: &[SurvivabilityRow],
    level: f64,
    strict: bool,
) -> Option<(f64, Option<Bracket>)> {
    // Rows with an empty reference (mean_pct NaN) say nothing about the crossing.
    let rows: Vec<&SurvivabilityRow> = rows.iter().filter(|r| r.mean_pct.is_finite()).collect();
    let below = |m: f64| if strict { m < level } else { m <= level };
    let first = rows.iter().position(|r| below(r.mean_pct))?;
    if first == 0 {
        return Some((rows[0].wave_height_m, None));
    }
    let (a, b) = (rows[first - 1], rows[first]);
    let bracket = Some([(a.wave_height_m, a.mean_pct), (b.wave_height_m, b.mean_pct)]);
    let span = a.mean_pct - b.mean_pct;
    if span <= 0.0 {
        return Some((b.wave_height_m, bracket));
    }
    let t = (a.mean_pct - level) / span;
    Some((
        a.wave_height_m + t.clamp(0.0, 1.0) * (b.wave_height_m - a.wave_height_m),
        bracket,
    ))
}

impl Survivability {
    /// Assemble the curves and read off the limiting heights (docs/method.md section 5).
    pub fn new(rows: Vec<SurvivabilityRow>) -> Survivability {
        let limit = crossing_bracket(&rows, 100.0, true);
        let limiting_height = limit.map(|(h, _)| h);
        let zero_height = crossing(&rows, 0.0, false);
        // The highest height with a defined mean: an undefined row above it supports no
        // "survives up to" (it is listed as undefined below).
        let last = rows
            .iter()
            .rev()
            .find(|r| r.mean_pct.is_finite())
            .map_or(0.0, |r| r.wave_height_m);
        let first = rows.first().map_or(0.0, |r| r.wave_height_m);
        let mut verdict = match limiting_height {
            Some(h) if rows.first().is_some_and(|r| r.mean_pct < 100.0) => format!(
                "mean survivability is below 100 % already at the lowest height computed (H = {h:.3} m)"
            ),
            // Between two computed heights the limit is only known to lie in their bracket:
            // say which, so the interpolated value is not read as exact.
            Some(h) => match limit.and_then(|(_, b)| b) {
                Some([(ha, ma), (hb, mb)]) => format!(
                    "survives (mean >= 100 %) up to H = {h:.3} m (interpolated linearly between the computed heights {ha:.3} m, mean {ma:.2} %, and {hb:.3} m, mean {mb:.2} %: the limit lies in that bracket)"
                ),
                None => format!("survives (mean >= 100 %) up to H = {h:.3} m"),
            },
            // Calm water alone is no wave: "survives up to H = 0.000 m" would be a verdict on
            // nothing.
            None if last.is_nan() || last <= 0.0 => format!(
                "no wave height above 0 was computed (highest H = {last:.3} m): no verdict on survivability in waves; give `waves.heights_m` above 0"
            ),
            None => format!(
                "survives (mean >= 100 %) at every height computed, up to H = {last:.3} m; the limit was not reached"
            ),
        };
        match zero_height {
            None if last.is_nan() || last <= 0.0 => {}
            Some(h) if h <= first && rows.first().is_some_and(|r| r.mean_pct <= 0.0) => {
                verdict.push_str(&format!("; mean is 0 % already at H = {h:.3} m"))
            }
            Some(h) => verdict.push_str(&format!("; mean reaches 0 % at H = {h:.3} m")),
            None => verdict.push_str(&format!(
                "; mean stays above 0 % up to H = {last:.3} m (0 % not reached)"
            )),
        }
        let empty: Vec<String> = rows
            .iter()
            .filter(|r| !r.mean_pct.is_finite())
            .map(|r| format!("{:.3}", r.wave_height_m))
            .collect();
        if !empty.is_empty() {
            verdict.push_str(&format!(
                "; the IMO minimum ship has no safe cell at H = {} m, so the percentages there are undefined (NaN) and left out",
                empty.join(", ")
            ));
        }
        Survivability {
            rows,
            limiting_height,
            zero_height,
            verdict,
        }
    }

    /// `survivability.csv`: the columns of docs/cli.md (areas in rad^2/s) plus `lim`, then
    /// `wave_slope_deg` (k H / 2 of each height with the study's wave number `k`, rad/m; k_p and Hs
    /// in an irregular sea) and `linear_range` (1 where that slope is within the range the linear
    /// excitation is meant for, docs/method.md 3.3).
    pub fn to_csv(&self, k: f64) -> String {
        let mut s = COLUMNS.join(",");
        s.push_str(",wave_slope_deg,linear_range\n");
        for r in &self.rows {
            let slope = wave_slope::slope_deg(k, r.wave_height_m);
            s.push_str(&r.csv_fields());
            s.push_str(&format!(
                ",{},{}\n",
                crate::numbers::csv(slope),
                u8::from(wave_slope::in_linear_range(slope))
            ));
        }
        s
    }

    /// A readable table (percentages of the IMO minimum ship's safe area; the wave slope k H / 2
    /// of each height with the study's wave number `k`, rad/m, marked `*` outside the linear range).
    pub fn to_table(&self, reference: &str, k: f64) -> String {
        let mut s = format!(
            "Survivability against the IMO minimum ship ({reference}); areas in rad^2/s, percentages of the IMO safe area\n{:>8} {:>11} {:>11} {:>11} {:>9} {:>9} {:>9} {:>7} {:>7} {:>10}\n",
            "H [m]",
            "A_ship",
            "A_imo",
            "A_covered",
            "total %",
            "covered %",
            "mean %",
            "GIM",
            "LIM",
            "slope [deg]"
        );
        let mut outside = false;
        for r in &self.rows {
            let slope = wave_slope::slope_deg(k, r.wave_height_m);
            let mark = if wave_slope::in_linear_range(slope) {
                " "
            } else {
                outside = true;
                "*"
            };
            s.push_str(&format!(
                "{:>8.3} {:>11.5} {:>11.5} {:>11.5} {:>9.2} {:>9.2} {:>9.2} {:>7.3} {:>7.3} {:>10.2}{mark}\n",
                r.wave_height_m,
                r.safe_area_ship,
                r.safe_area_imo,
                r.covered_area,
                r.total_pct,
                r.covered_pct,
                r.mean_pct,
                r.gim,
                r.lim,
                slope
            ));
        }
        if outside {
            s.push_str(&format!(
                "* wave slope k H/2 above {} deg: beyond the range the linear wave excitation is meant for (docs/method.md 3.3); those rows describe the model, not the ship\n",
                wave_slope::LINEAR_SLOPE_LIMIT_DEG
            ));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(h: f64, mean: f64) -> SurvivabilityRow {
        SurvivabilityRow {
            wave_height_m: h,
            safe_area_ship: 0.0,
            safe_area_imo: 1.0,
            covered_area: 0.0,
            total_pct: mean,
            covered_pct: mean,
            mean_pct: mean,
            gim: 1.0,
            lim: 1.0,
        }
    }

    #[test]
    fn limiting_height_is_interpolated() {
        // mean 120 at 1.0 m and 80 at 1.5 m: 100 % is crossed half way, at 1.25 m.
        let rows = vec![
            r(0.0, 150.0),
            r(1.0, 120.0),
            r(1.5, 80.0),
            r(2.0, 20.0),
            r(2.5, 0.0),
        ];
        let s = Survivability::new(rows);
        assert!((s.limiting_height.unwrap() - 1.25).abs() < 1e-12);
        // 20 at 2.0 and 0 at 2.5: zero reached at 2.5 exactly.
        assert!((s.zero_height.unwrap() - 2.5).abs() < 1e-12);
        // The verdict names the bracket the limit was interpolated in.
        assert!(
            s.verdict.contains(
                "up to H = 1.250 m (interpolated linearly between the computed heights 1.000 m, mean 120.00 %, and 1.500 m, mean 80.00 %"
            ),
            "{}",
            s.verdict
        );
    }

    #[test]
    fn an_empty_reference_is_undefined_not_zero() {
        // With `same-waves` the IMO basin can vanish; those rows must not read as 0 %.
        let rows = vec![r(0.0, 150.0), r(1.0, 120.0), r(2.0, f64::NAN), r(3.0, 90.0)];
        let s = Survivability::new(rows);
        // 100 % is crossed between 1.0 m (120) and 3.0 m (90), skipping the NaN row:
        // 1 + 2 (120 - 100)/(120 - 90) = 2.3333 m.
        assert!((s.limiting_height.unwrap() - (1.0 + 2.0 * 20.0 / 30.0)).abs() < 1e-12);
        assert_eq!(s.zero_height, None);
        assert!(s.verdict.contains("undefined"), "{}", s.verdict);
    }

    fn basin(n: usize, safe: impl Fn(f64, f64) -> bool) -> Basin {
        // n x n cells over [-1, 1] x [-1, 1].
        let d = 2.0 / n as f64;
        let mut cells = Vec::new();
        for j in 0..n {
            for i in 0..n {
                cells.push(safe(
                    -1.0 + (i as f64 + 0.5) * d,
                    -1.0 + (j as f64 + 0.5) * d,
                ));
            }
        }
        Basin {
            grid: crate::basin::Grid {
                n_phi: n,
                n_rate: n,
                phi_range: [-1.0, 1.0],
                rate_range: [-1.0, 1.0],
            },
            integration: crate::basin::Integration {
                duration: 1.0,
                dt: 1.0,
            },
            safe_cells: cells.iter().filter(|&&s| s).count(),
            capsize_time: vec![0.0; n * n],
            safe: cells,
            point_steps: 0,
            traps: None,
            probe_steps: 0,
        }
    }

    #[test]
    fn safe_disc_radius_is_measured_to_capsized_cells() {
        // All capsized: no disc at all, even on an even grid with no cell centre at the origin.
        assert_eq!(safe_disc_radius(&basin(6, |_, _| false), 1.0, 1.0), 0.0);
        // All safe: limited by the grid edge, 1.
        assert_eq!(safe_disc_radius(&basin(6, |_, _| true), 1.0, 1.0), 1.0);
        // Safe inside radius 0.5 (by cell centre) on a 40 x 40 grid (cells 0.05 wide): the
        // nearest capsized cell's edge lies between 0.5 - 0.05 and 0.5 (grid resolution).
        let r = safe_disc_radius(&basin(40, |p, q| p.hypot(q) < 0.5), 1.0, 1.0);
        assert!((0.45..=0.5).contains(&r), "{r}");
        // Scales: halving the rate scale doubles the normalised rate distances.
        let r2 = safe_disc_radius(&basin(40, |p, q| p.hypot(q) < 0.5), 1.0, 0.5);
        assert!((0.45..=0.5).contains(&r2), "limited along roll: {r2}");
    }

    #[test]
    fn a_mean_of_exactly_100_percent_is_a_tie_not_a_failure() {
        // Audit finding (session 23): ship 58 safe cells, IMO 52, both 46, so the mean is
        // (58/52 + 46/52)/2 = 104/104 = 100 % exactly; from areas of 0.04 rad^2/s cells it came
        // out 99.99999999999999 and the verdict read "below 100 % already at the lowest height".
        let with = |range: std::ops::Range<usize>| {
            let mut b = basin(10, |_, _| false);
            for i in range {
                b.safe[i] = true;
            }
            b.safe_cells = b.safe.iter().filter(|&&s| s).count();
            b
        };
        let (ship, imo) = (with(0..58), with(12..64));
        let row = super::row(0.0, &ship, &imo, &ship, f64::NAN);
        assert_eq!(row.mean_pct, 100.0);
        assert_eq!(row.total_pct, 100.0 * 58.0 / 52.0);
        assert_eq!(row.covered_pct, 100.0 * 46.0 / 52.0);
        // The areas keep the cell area: 58 cells of (2/10)^2.
        assert_eq!(row.safe_area_ship, 58.0 * ship.cell_area());
        let mut again = row.clone();
        again.wave_height_m = 1.0;
        let s = Survivability::new(vec![row, again]);
        assert_eq!(s.limiting_height, None, "{}", s.verdict);
    }

    #[test]
    fn limits_not_reached_are_said() {
        let rows = vec![r(0.0, 150.0), r(1.0, 120.0)];
        let s = Survivability::new(rows);
        assert_eq!(s.limiting_height, None);
        assert_eq!(s.zero_height, None);
        assert!(s.verdict.contains("not reached"), "{}", s.verdict);
    }

    #[test]
    fn calm_water_alone_gives_no_verdict_on_waves() {
        // Audit finding (session 22): heights [0] read "survives (mean >= 100 %) at every height
        // computed, up to Hs = 0.000 m". Expected: no "survives", and why.
        let s = Survivability::new(vec![r(0.0, 130.0)]);
        assert_eq!(s.limiting_height, None);
        assert!(!s.verdict.contains("survives"), "{}", s.verdict);
        assert!(s.verdict.contains("no verdict"), "{}", s.verdict);
        // Nor does a row above it whose mean is undefined (an empty same-waves reference):
        // review finding, session 22 ("survives ... up to H = 2.000 m" rested on the NaN row).
        let s = Survivability::new(vec![r(0.0, 130.0), r(2.0, f64::NAN)]);
        assert!(!s.verdict.contains("survives"), "{}", s.verdict);
        assert!(!s.verdict.contains("2.000 m;"), "{}", s.verdict);
        let s = Survivability::new(vec![r(0.0, 130.0), r(1.0, 120.0), r(2.0, f64::NAN)]);
        assert!(s.verdict.contains("up to H = 1.000 m"), "{}", s.verdict);
    }
}
