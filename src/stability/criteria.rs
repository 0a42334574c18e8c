//! IMO 2008 IS Code Part A 2.2 (same numbers as A.749(18)): the criterion ids, their required
//! values, and the check of a real ship's GZ table (docs/method.md 2.2 and 2.3).
//!
//! A table is checked through its own monotone cubic interpolant, never extrapolated: a
//! criterion the table does not reach is N/A, with the reason. A polynomial GZ is evaluated
//! exactly. Values are reported in m rad, m and deg (`Criterion::unit`); inside, SI.

use serde::Serialize;

use crate::rulebook::Criterion;
use crate::ship::{GzInput, Ship};
use crate::stability::gz::{GzCurve, OddPolynomial};
use crate::stability::pchip::Pchip;

/// The outcome of one criterion on the real ship, in reporting units ([`Criterion::unit`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriterionResult {
    /// Criterion id (`area_0_30`, ...).
    pub id: String,
    /// IS Code clause.
    pub clause: String,
    /// What is required, in words.
    pub description: String,
    /// Required minimum, in `unit`.
    pub required: f64,
    /// The ship's value, in `unit`; `None` when it cannot be evaluated (see `note`).
    pub actual: Option<f64>,
    /// "m rad", "m" or "deg".
    pub unit: String,
    /// `Some(true)` PASS, `Some(false)` FAIL, `None` N/A.
    pub pass: Option<bool>,
    /// `actual - required`, in `unit`.
    pub margin: Option<f64>,
    /// Why a value is N/A, capped, or a bound.
    pub note: Option<String>,
}

impl CriterionResult {
    /// Decimals to print this result with, `dec` the usual ones: a FAIL whose shortfall rounds
    /// to zero (KG 3.311 m on the 45 m coaster: GZ 0.1995 m against 0.2) gets up to four more
    /// digits, so that actual and required differ and the margin shows its sign.
    pub fn decimals(&self, dec: usize) -> usize {
        if let (Some(false), Some(m), Some(a)) = (self.pass, self.margin, self.actual) {
            let shown = |d: usize| {
                signed(m, d).starts_with('-')
                    && format!("{a:.d$}") != format!("{:.d$}", self.required)
            };
            if let Some(d) = (dec..=dec + 4).find(|&d| shown(d)) {
                return d;
            }
        }
        dec
    }
}

/// The criteria check of the real ship (docs/method.md 2.3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriteriaReport {
    /// How GZ was evaluated (interpolant and integration, or exact polynomial).
    pub method: String,
    /// One result per criterion, in the order of [`Criterion::ALL`].
    pub results: Vec<CriterionResult>,
    /// True when every criterion passes (N/A counts as not passed).
    pub all_pass: bool,
}

/// Relative slack on `actual >= required`, so a curve built to meet a criterion exactly (the IMO
/// minimum ship) is not failed by rounding in the last digits.
const PASS_SLACK: f64 = 1e-9;

/// Slack on "the table reaches angle a", rad: heel angles come from degrees and may round.
const REACH_SLACK: f64 = 1e-9;

/// Evaluate all six criteria of IMO 2008 IS Code Part A 2.2 on the real ship.
///
/// A table is read through its monotone cubic (PCHIP) interpolant, integrated exactly, never
/// extrapolated; a polynomial is evaluated exactly. `flooding_angle` (rad) replaces the 40 deg
/// limit of the areas, and the end of the range of the GZ criterion, when it is smaller.
pub fn check(
    gz: &GzInput,
    curve: &GzCurve,
    gm: f64,
    flooding_angle: Option<f64>,
) -> CriteriaReport {
    check_at(gz, curve, gm, flooding_angle, 0.0)
}

/// [`check`] at a loading condition whose KG lies `kg_shift` (m) above the KG the table was given
/// for: the table's interpolant minus kg_shift sin(phi), so every area moves by exactly
/// -kg_shift (cos a - cos b) (docs/method.md section 7). A polynomial `curve` is
/// expected to be at the condition already ([`crate::stability::gz::real_ship_curve`]).
pub fn check_at(
    gz: &GzInput,
    curve: &GzCurve,
    gm: f64,
    flooding_angle: Option<f64>,
    kg_shift: f64,
) -> CriteriaReport {
    let (method, source) = match gz {
        GzInput::Table { heel, gz, .. } => {
            let pchip = Pchip::with_origin(heel, gz);
            let mut method = "GZ table read through a monotone cubic interpolant (PCHIP, \
                              Fritsch-Carlson), integrated exactly per interval; no \
                              extrapolation beyond the table"
                .to_string();
            if kg_shift != 0.0 {
                method.push_str(&format!(
                    "; moved to the loading condition's KG: interpolant - ({kg_shift:+.4} m) \
                     sin(phi), areas corrected exactly by -({kg_shift:+.4} m)(cos a - cos b)"
                ));
            }
            (method, Source::Table(pchip, kg_shift))
        }
        GzInput::Polynomial(_) => (
            "GZ polynomial of the ship file evaluated exactly (analytic areas)".to_string(),
            Source::Polynomial(&curve.polynomial, curve.phi_v),
        ),
    };
    report(method, &source, gm, flooding_angle)
}

/// The criteria of `ship` at its own loading condition without building the roll model (the
/// limiting-KG search evaluates many conditions): a table through its interpolant moved by the
/// KG shift, a polynomial moved by the sine series of
/// [`crate::stability::gz::real_ship_curve`].
pub fn check_ship(ship: &Ship) -> crate::Result<CriteriaReport> {
    let h = &ship.hull;
    match &ship.gz {
        GzInput::Table { .. } => {
            let placeholder = GzCurve {
                polynomial: OddPolynomial::new(vec![h.gm]),
                phi_v: f64::NAN,
                source: String::new(),
                rms_residual: None,
                max_residual: None,
                condition_number: None,
            };
            // The table path reads the table, never the curve.
            Ok(check_at(
                &ship.gz,
                &placeholder,
                h.gm,
                h.flooding_angle,
                ship.kg_shift(),
            ))
        }
        GzInput::Polynomial(_) => {
            let curve = crate::stability::gz::real_ship_curve(&ship.gz, h.gm, ship.kg_shift())?;
            Ok(check(&ship.gz, &curve, h.gm, h.flooding_angle))
        }
    }
}

fn report(method: String, source: &Source, gm: f64, flooding_angle: Option<f64>) -> CriteriaReport {
    let results = Criterion::ALL
        .iter()
        .map(|&c| evaluate(c, source, gm, flooding_angle))
        .collect::<Vec<_>>();
    let all_pass = results.iter().all(|r| r.pass == Some(true));
    CriteriaReport {
        method,
        results,
        all_pass,
    }
}

/// The GZ table as the criteria read it (its PCHIP interpolant through the origin), sampled at
/// `n + 1` evenly spaced heel angles from 0 to `up_to` (rad; capped at the table's last angle,
/// never extrapolated): (heel rad, GZ m). Pictures shade the criterion areas under this curve.
pub fn table_samples(heel: &[f64], gz: &[f64], up_to: f64, n: usize) -> Vec<(f64, f64)> {
    let p = Pchip::with_origin(heel, gz);
    let end = up_to.min(p.end());
    if end.is_nan() || end <= 0.0 || n == 0 {
        return Vec::new();
    }
    (0..=n)
        .map(|k| {
            let t = end * k as f64 / n as f64;
            (t, p.eval(t))
        })
        .collect()
}

/// The GZ being checked.
enum Source<'a> {
    /// Interpolated table and the KG shift subtracted as shift sin(phi).
    Table(Pchip, f64),
    /// Exact polynomial and its vanishing angle.
    Polynomial(&'a OddPolynomial, f64),
}

impl Source<'_> {
    /// Largest angle at which GZ is known, rad.
    fn end(&self) -> f64 {
        match self {
            Source::Table(p, _) => p.end(),
            Source::Polynomial(..) => f64::INFINITY,
        }
    }

    fn area(&self, a: f64, b: f64) -> f64 {
        match self {
            Source::Table(p, shift) => p.integral(a, b) - shift * (a.cos() - b.cos()),
            Source::Polynomial(p, _) => p.area(a, b),
        }
    }

    /// (angle, GZ) of the maximum over [a, b].
    fn max_on(&self, a: f64, b: f64) -> (f64, f64) {
        match self {
            Source::Table(p, shift) if *shift == 0.0 => p.max_on(a, b),
            Source::Table(p, shift) => p.shifted_max_on(*shift, a, b),
            Source::Polynomial(p, _) => polynomial_max_on(p, a, b),
        }
    }

    /// Whether GZ still rises at the end of the known range (its maximum may lie beyond).
    fn rising_at_end(&self) -> bool {
        match self {
            Source::Table(p, shift) => p.d.last().is_some_and(|&d| d - shift * p.end().cos() > 0.0),
            Source::Polynomial(..) => false,
        }
    }

    /// When `x` is an interior table angle (a discrete maximum of the table), the vertex of the
    /// parabola through it and its two neighbours, kept within the neighbours.
    fn parabolic_peak(&self, x: f64) -> Option<(f64, f64)> {
        let Source::Table(p, shift) = self else {
            return None;
        };
        let y = |k: usize| p.y[k] - shift * p.x[k].sin();
        let k = if *shift == 0.0 {
            p.x.iter().position(|&t| t == x)?
        } else {
            // Moved by a KG shift the interpolant's flat top no longer sits on a knot: take the
            // highest moved table point within the range of positive stability, if the
            // continuous maximum lies next to it.
            let range = self.vanishing();
            let k = (0..p.x.len())
                .filter(|&i| p.x[i] <= range)
                .max_by(|&i, &j| y(i).total_cmp(&y(j)))?;
            let near = k > 0 && k + 1 < p.x.len() && x > p.x[k - 1] && x < p.x[k + 1];
            if !near {
                return None;
            }
            k
        };
        if k == 0 || k + 1 >= p.x.len() {
            return None;
        }
        let (x0, x1, x2) = (p.x[k - 1], p.x[k], p.x[k + 1]);
        let (y0, y1, y2) = (y(k - 1), y(k), y(k + 1));
        // Vertex of the interpolating parabola (divided differences).
        let d01 = (y1 - y0) / (x1 - x0);
        let d12 = (y2 - y1) / (x2 - x1);
        let curvature = (d12 - d01) / (x2 - x0);
        if curvature >= 0.0 {
            return Some((x1, x1));
        }
        let vertex = 0.5 * (x0 + x1) - d01 / (2.0 * curvature);
        Some((vertex.clamp(x0, x2), x1))
    }

    /// The natural end of the GZ range for maxima: the end of the range of positive stability
    /// from upright ([`Source::vanishing`]), within the table for a table.
    fn max_end(&self) -> f64 {
        self.vanishing()
    }

    /// Whether GZ is positive again somewhere past `vanish`, within the known range (a second
    /// hump beyond the angle of vanishing stability).
    fn positive_again(&self, vanish: f64) -> bool {
        // A polynomial's GZ past phi_v is the fit's extrapolation, not the ship's.
        if let Source::Polynomial(..) = self {
            return false;
        }
        let end = self.end();
        let n = 2000;
        (1..=n).any(|i| self.gz(vanish + (end - vanish) * i as f64 / n as f64) > 0.0)
    }

    /// GZ at heel `phi` (rad), m, at the condition's KG.
    fn gz(&self, phi: f64) -> f64 {
        match self {
            Source::Table(p, shift) => p.eval(phi) - shift * phi.sin(),
            Source::Polynomial(p, _) => p.eval(phi),
        }
    }

    /// The end of the range of positive stability from upright, rad: the first heel above 0 at
    /// which GZ is no longer positive (phi_v for a polynomial; the table's end when its GZ
    /// stays positive to there; 0 when GZ is not positive at the table's first angle above
    /// upright). A GZ that turns positive again further on (a second hump) lies beyond the
    /// angle of vanishing stability: the ship capsizes before it reaches it, so no criterion
    /// reads it as a maximum. Below the table's first angle the interpolant's end slope, not
    /// data, sets the sign; GM speaks for that range, so the search starts at the first angle.
    fn vanishing(&self) -> f64 {
        match self {
            Source::Polynomial(_, phi_v) => *phi_v,
            Source::Table(p, _) => {
                let end = self.end();
                let Some(&lo) = p.x.iter().find(|&&x| x > 0.0) else {
                    return 0.0;
                };
                if self.gz(lo) <= 0.0 || self.gz(lo).is_nan() {
                    return 0.0;
                }
                crate::roots::first_non_positive(|x| self.gz(x), lo, end).unwrap_or(end)
            }
        }
    }
}

/// Where the range of positive stability from upright ends ([`Source::vanishing`]), in words.
fn positive_range_note(vanish: f64) -> String {
    if vanish <= 0.0 {
        "GZ is not positive at the table's first angle above upright: no range of positive \
         stability (the GZ contradicts a positive GM, or the ship lolls)"
            .to_string()
    } else {
        format!(
            "GZ vanishes at {}, the end of the range of positive stability from upright",
            fmt_deg(vanish)
        )
    }
}

fn fmt_deg(rad: f64) -> String {
    format!("{:.1} deg", rad.to_degrees())
}

fn evaluate(c: Criterion, src: &Source, gm: f64, flooding: Option<f64>) -> CriterionResult {
    let d25 = 25.0_f64.to_radians();
    let d30 = 30.0_f64.to_radians();
    let d40 = 40.0_f64.to_radians();
    let end = src.end();
    let reaches = |a: f64| end >= a - REACH_SLACK;
    let ends_note = || format!("table ends at {}", fmt_deg(end));
    // The 40 deg limit of the areas becomes the flooding angle when that is smaller.
    let upper = flooding.map_or(d40, |f| f.min(d40));
    let capped_note =
        || (upper < d40).then(|| format!("capped at the flooding angle {}", fmt_deg(upper)));

    // An area reaching past the angle of vanishing stability counts the negative GZ there
    // against itself (the integral of GZ as the Code defines it); the note says so.
    let area_note = |b: f64, note: Option<String>| -> Option<String> {
        let vanish = src.vanishing();
        if vanish >= b.min(end) - REACH_SLACK {
            return note;
        }
        let v = if vanish <= 0.0 {
            positive_range_note(vanish)
        } else {
            format!(
                "{}; GZ from there to {} is integrated as it is (negative GZ counts against the area)",
                positive_range_note(vanish),
                fmt_deg(b.min(end))
            )
        };
        Some(match note {
            Some(n) => format!("{n}; {v}"),
            None => v,
        })
    };
    let (actual_si, note): (Option<f64>, Option<String>) = match c {
        Criterion::Gm => (Some(gm), None),
        Criterion::Area0To30 => {
            if reaches(d30) {
                (Some(src.area(0.0, d30)), area_note(d30, None))
            } else {
                (None, Some(ends_note()))
            }
        }
        Criterion::Area0To40 => {
            if reaches(upper) {
                (
                    Some(src.area(0.0, upper.min(end))),
                    area_note(upper, capped_note()),
                )
            } else {
                (None, Some(ends_note()))
            }
        }
        Criterion::Area30To40 => {
            if upper <= d30 {
                (
                    Some(0.0),
                    Some(format!(
                        "flooding angle {} is below 30 deg: no area 30-40 deg counts",
                        fmt_deg(upper)
                    )),
                )
            } else if reaches(upper) {
                (
                    Some(src.area(d30, upper.min(end))),
                    area_note(upper, capped_note()),
                )
            } else {
                (None, Some(ends_note()))
            }
        }
        Criterion::Gz30 => {
            let flood_end = flooding.unwrap_or(f64::INFINITY);
            if flood_end < d30 {
                return result(
                    c,
                    None,
                    Some(false),
                    Some(format!(
                        "flooding angle {} is below 30 deg: no GZ at 30 deg or more counts (A 2.2.2 has \
                         no flooding clause; capping at the flooding angle is the conservative reading)",
                        fmt_deg(flood_end)
                    )),
                );
            }
            let vanish = src.vanishing();
            // Known to fail once GZ vanishes inside the table below 30 deg, wherever it ends.
            let vanishes_early = vanish < d30 && (vanish < end - REACH_SLACK || reaches(d30));
            if vanishes_early {
                return result(
                    c,
                    None,
                    Some(false),
                    Some(if vanish <= 0.0 {
                        positive_range_note(vanish)
                    } else {
                        format!(
                            "{}, below 30 deg: no GZ at 30 deg or more lies within it",
                            positive_range_note(vanish)
                        )
                    }),
                );
            } else if !reaches(d30) {
                (None, Some(ends_note()))
            } else {
                let hi = src.max_end().max(d30).min(flood_end).min(end);
                let (x, y) = src.max_on(d30, hi);
                let note = if hi < src.max_end() && hi == flood_end {
                    Some(format!(
                        "maximum over 30 deg to the flooding angle {}, at {} (A 2.2.2 has no flooding \
                         clause; capping is the conservative reading)",
                        fmt_deg(hi),
                        fmt_deg(x)
                    ))
                } else if x >= end - REACH_SLACK && src.rising_at_end() {
                    Some(format!(
                        "GZ still rises where the table ends ({}): a lower bound",
                        fmt_deg(end)
                    ))
                } else if vanish < end - REACH_SLACK && src.positive_again(vanish) {
                    Some(format!(
                        "maximum at {}, within the range of positive stability ({}; GZ beyond it is not counted)",
                        fmt_deg(x),
                        positive_range_note(vanish)
                    ))
                } else {
                    Some(format!("maximum at {}", fmt_deg(x)))
                };
                (Some(y), note)
            }
        }
        Criterion::AngleGzMax => {
            let vanish = src.vanishing();
            if vanish <= 0.0 {
                return result(c, None, Some(false), Some(positive_range_note(vanish)));
            }
            let (x, _) = src.max_on(0.0, src.max_end());
            let beyond = (vanish < end - REACH_SLACK && src.positive_again(vanish)).then(|| {
                format!(
                    "maximum within the range of positive stability ({}; GZ beyond it is not counted)",
                    positive_range_note(vanish)
                )
            });
            let (actual, note) = if x >= end - REACH_SLACK && src.rising_at_end() {
                let note = format!(
                    "GZ still rises where the table ends ({}): the maximum is at or beyond it",
                    fmt_deg(end)
                );
                if end >= d25 - REACH_SLACK {
                    (Some(x), Some(note))
                } else {
                    (None, Some(note))
                }
            } else if let Some((vertex, knot)) = src.parabolic_peak(x) {
                // PCHIP sets the slope to zero at a discrete local maximum of the data, so its
                // maximum always sits on a table angle. The parabola through that point and its
                // two neighbours places the peak between table angles, as a booklet's finer
                // hydrostatics would.
                (
                    Some(vertex),
                    Some(format!(
                        "refined by the parabola through the highest table point ({}) and its \
                         neighbours; only as good as the table spacing there",
                        fmt_deg(knot)
                    )),
                )
            } else {
                (Some(x), None)
            };
            let note = match (beyond, note) {
                (Some(b), Some(n)) => Some(format!("{b}; {n}")),
                (b, n) => b.or(n),
            };
            (actual, note)
        }
    };
    let pass = actual_si.map(|a| a >= c.required() - PASS_SLACK * c.required().abs());
    result(c, actual_si, pass, note)
}

/// Assemble a result from an SI value, converting to the reporting unit.
fn result(
    c: Criterion,
    actual_si: Option<f64>,
    pass: Option<bool>,
    note: Option<String>,
) -> CriterionResult {
    let required = c.to_report(c.required());
    let actual = actual_si.map(|a| c.to_report(a));
    CriterionResult {
        id: c.id().to_string(),
        clause: c.clause().to_string(),
        description: c.description().to_string(),
        required,
        actual,
        unit: c.unit().to_string(),
        pass,
        margin: actual.map(|a| a - required),
        note,
    }
}

/// `+x` / `-x` to `dec` decimals, with no `-0.000` for a margin that rounds to zero.
/// `+x` to `dec` decimals, with no `-0.000` (a margin of a criteria table).
pub(crate) fn signed(x: f64, dec: usize) -> String {
    let s = format!("{x:+.dec$}");
    if s[1..].chars().all(|ch| ch == '0' || ch == '.') {
        format!("+{}", &s[1..])
    } else {
        s
    }
}

/// PASS, FAIL or N/A (not evaluated) in the criteria tables.
pub(crate) fn verdict_word(pass: Option<bool>) -> &'static str {
    match pass {
        Some(true) => "PASS",
        Some(false) => "FAIL",
        None => "N/A",
    }
}

/// Why a criteria table does not pass, from each criterion's id and result (`None`: not
/// evaluated): "failed: a, b; not evaluated: c", either part left out when empty.
pub(crate) fn shortfall(results: &[(&str, Option<bool>)]) -> String {
    let ids = |want: Option<bool>| -> Vec<&str> {
        results
            .iter()
            .filter(|r| r.1 == want)
            .map(|r| r.0)
            .collect()
    };
    let mut parts = Vec::new();
    let failed = ids(Some(false));
    if !failed.is_empty() {
        parts.push(format!("failed: {}", failed.join(", ")));
    }
    let na = ids(None);
    if !na.is_empty() {
        parts.push(format!("not evaluated: {}", na.join(", ")));
    }
    parts.join("; ")
}

/// The lines of an aligned text table, the header first: cells two spaces apart, the `numeric`
/// columns right-aligned and the others left-aligned, each as wide as its widest cell, trailing
/// blanks cut. The criteria tables of 2.2 and 2.3 are written with it.
pub(crate) fn aligned_lines<const N: usize>(
    header: [&str; N],
    rows: &[[String; N]],
    numeric: [bool; N],
) -> Vec<String> {
    let mut width = header.map(str::len);
    for row in rows {
        for (w, cell) in width.iter_mut().zip(row) {
            *w = (*w).max(cell.len());
        }
    }
    let line = |cells: &[String; N]| {
        let parts: Vec<String> = cells
            .iter()
            .enumerate()
            .map(|(i, s)| {
                if numeric[i] {
                    format!("{s:>w$}", w = width[i])
                } else {
                    format!("{s:<w$}", w = width[i])
                }
            })
            .collect();
        parts.join("  ").trim_end().to_string()
    };
    std::iter::once(line(&header.map(String::from)))
        .chain(rows.iter().map(line))
        .collect()
}

impl CriteriaReport {
    /// Aligned text table: id, clause, required, actual, unit, result, margin, then notes and
    /// a final verdict line.
    pub fn to_table(&self) -> String {
        let header = [
            "id", "clause", "required", "actual", "unit", "result", "margin",
        ];
        let rows: Vec<[String; 7]> = self
            .results
            .iter()
            .map(|r| {
                let dec = r.decimals(Criterion::from_id(&r.id).map_or(4, Criterion::decimals));
                [
                    r.id.clone(),
                    r.clause.clone(),
                    format!("{:.dec$}", r.required),
                    r.actual.map_or("-".into(), |a| format!("{a:.dec$}")),
                    r.unit.clone(),
                    verdict_word(r.pass).to_string(),
                    r.margin.map_or("-".into(), |m| signed(m, dec)),
                ]
            })
            .collect();
        // Text columns left-aligned, numbers right-aligned.
        let numeric = [false, false, true, true, false, false, true];
        let mut out = String::new();
        out.push_str("IMO 2008 IS Code Part A 2.2 intact stability criteria\n");
        out.push_str(&format!("method: {}\n", self.method));
        out.push_str("units: areas in m rad, GZ and GM in m, angles in deg\n\n");
        for line in aligned_lines(header, &rows, numeric) {
            out.push_str(&line);
            out.push('\n');
        }
        let notes: Vec<String> = self
            .results
            .iter()
            .filter_map(|r| r.note.as_ref().map(|n| format!("  {}: {n}", r.id)))
            .collect();
        if !notes.is_empty() {
            out.push_str("\nnotes:\n");
            for n in notes {
                out.push_str(&n);
                out.push('\n');
            }
        }
        out.push('\n');
        out.push_str(&self.verdict());
        out.push('\n');
        out
    }

    /// One line: PASS when every criterion passes, otherwise which failed or could not be checked.
    pub fn verdict(&self) -> String {
        if self.all_pass {
            return format!("verdict: PASS, all {} criteria are met", self.results.len());
        }
        let results: Vec<(&str, Option<bool>)> = self
            .results
            .iter()
            .map(|r| (r.id.as_str(), r.pass))
            .collect();
        format!("verdict: FAIL ({})", shortfall(&results))
    }

    /// CSV with header `id,clause,description,required,actual,unit,result,margin`; N/A leaves
    /// `actual` and `margin` empty and writes `N/A` as the result.
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let num = |v: Option<f64>, d: usize| v.map_or(String::new(), |x| format!("{x:.d$}"));
        w.write_record([
            "id",
            "clause",
            "description",
            "required",
            "actual",
            "unit",
            "result",
            "margin",
        ])
        .expect("writing to memory cannot fail");
        for r in &self.results {
            let d = r.decimals(6);
            w.write_record([
                r.id.as_str(),
                r.clause.as_str(),
                r.description.as_str(),
                &num(Some(r.required), d),
                &num(r.actual, d),
                r.unit.as_str(),
                verdict_word(r.pass),
                &num(r.margin, d),
            ])
            .expect("writing to memory cannot fail");
        }
        let bytes = w.into_inner().expect("flushing to memory cannot fail");
        String::from_utf8(bytes).expect("all fields are UTF-8 strings")
    }
}

/// Stationary points of an odd polynomial on [a, b]: scan the slope for sign changes, bisect,
/// keep the largest value among them and the ends.
fn polynomial_max_on(p: &OddPolynomial, a: f64, b: f64) -> (f64, f64) {
    const CELLS: usize = 4000;
    let mut best = (a, p.eval(a));
    if p.eval(b) > best.1 {
        best = (b, p.eval(b));
    }
    if b <= a {
        return best;
    }
    let h = (b - a) / CELLS as f64;
    let mut x0 = a;
    let mut s0 = p.slope(a);
    for k in 1..=CELLS {
        let x1 = if k == CELLS { b } else { a + k as f64 * h };
        let s1 = p.slope(x1);
        if s0 > 0.0 && s1 <= 0.0 {
            let (mut lo, mut hi) = (x0, x1);
            loop {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if p.slope(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let v = p.eval(lo);
            if v > best.1 {
                best = (lo, v);
            }
        }
        x0 = x1;
        s0 = s1;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = 0.8;

    /// GZ = A sin(2 phi) every 5 deg from 0 to `last_deg`.
    fn sine_table(last_deg: u32) -> GzInput {
        let heel: Vec<f64> = (0..=last_deg / 5)
            .map(|k| (5.0 * k as f64).to_radians())
            .collect();
        let gz = heel.iter().map(|&h| A * (2.0 * h).sin()).collect();
        GzInput::Table {
            heel,
            gz,
            fit_degree: 5,
            from: crate::ship::TableSource::Gz,
        }
    }

    /// Exact area of A sin(2 phi) from a to b deg: A/2 (cos 2a - cos 2b).
    fn sine_area(a_deg: f64, b_deg: f64) -> f64 {
        let c = |d: f64| (2.0 * d.to_radians()).cos();
        A / 2.0 * (c(a_deg) - c(b_deg))
    }

    fn dummy_curve() -> GzCurve {
        // The table path of `check` reads the table, not this curve.
        GzCurve {
            polynomial: OddPolynomial::new(vec![2.0 * A, -4.0 * A / 3.0]),
            phi_v: 1.2,
            source: String::new(),
            rms_residual: None,
            max_residual: None,
            condition_number: None,
        }
    }

    fn get(r: &CriteriaReport, c: Criterion) -> &CriterionResult {
        r.results
            .iter()
            .find(|x| x.id == c.id())
            .expect("all six present")
    }

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn pchip_areas_of_sine_table() {
        let r = check(&sine_table(80), &dummy_curve(), 1.6, None);
        assert_eq!(r.results.len(), 6);
        // Exact areas A/4, A/2 (1 - cos 80 deg), A/2 (cos 60 - cos 80). PCHIP with 5 deg
        // spacing, measured relative errors 1.2e-4, 1.6e-4, 2.3e-4 (most of it from the
        // three-point end slope of the first interval); tolerance 5e-4 relative.
        for (c, exact) in [
            (Criterion::Area0To30, A / 4.0),
            (Criterion::Area0To40, sine_area(0.0, 40.0)),
            (Criterion::Area30To40, sine_area(30.0, 40.0)),
        ] {
            let got = get(&r, c).actual.unwrap();
            assert!(rel(got, exact) < 5e-4, "{:?}: {got} vs {exact}", c);
            assert_eq!(get(&r, c).pass, Some(got >= c.required()));
        }
        // The maximum of A sin(2 phi) is A at 45 deg, a table point: PCHIP gives it to
        // rounding (1e-9 deg, 1e-12 m).
        let ang = get(&r, Criterion::AngleGzMax);
        assert!((ang.actual.unwrap() - 45.0).abs() < 1e-9);
        assert!((ang.margin.unwrap() - 20.0).abs() < 1e-9);
        assert_eq!(ang.unit, "deg");
        assert_eq!(ang.required, 25.0);
        let gz30 = get(&r, Criterion::Gz30);
        assert!((gz30.actual.unwrap() - A).abs() < 1e-12);
        let gm = get(&r, Criterion::Gm);
        assert_eq!((gm.actual, gm.pass), (Some(1.6), Some(true)));
        assert!(r.all_pass);
        assert!(r.method.contains("PCHIP"));
    }

    #[test]
    fn flooding_angle_caps_areas_and_gz_range() {
        // Flooding at 35 deg: areas to 35 deg, A/2 (1 - cos 70) and A/2 (cos 60 - cos 70),
        // 5e-4 relative as above (measured 1.2e-4); max GZ over 30-35 deg is A sin 70 deg at 35 deg (a table
        // point, 1e-12 m).
        let r = check(
            &sine_table(80),
            &dummy_curve(),
            1.6,
            Some(35f64.to_radians()),
        );
        let a040 = get(&r, Criterion::Area0To40);
        assert!(rel(a040.actual.unwrap(), sine_area(0.0, 35.0)) < 5e-4);
        assert!(a040.note.as_deref().unwrap().contains("flooding"));
        let a3040 = get(&r, Criterion::Area30To40);
        assert!(rel(a3040.actual.unwrap(), sine_area(30.0, 35.0)) < 5e-4);
        // The 30-35 deg area, A/2 (cos 60 - cos 70) = 0.0632 m rad, passes 0.030; margin is
        // actual - required to rounding.
        assert_eq!(a3040.pass, Some(true));
        assert!((a3040.margin.unwrap() - (a3040.actual.unwrap() - 0.030)).abs() < 1e-15);
        let gz30 = get(&r, Criterion::Gz30);
        assert!((gz30.actual.unwrap() - A * 70f64.to_radians().sin()).abs() < 1e-12);
        // 0-30 deg is not capped: still A/4.
        assert!(rel(get(&r, Criterion::Area0To30).actual.unwrap(), A / 4.0) < 5e-4);
    }

    fn deg_table(gz: &[f64]) -> GzInput {
        GzInput::Table {
            heel: (0..gz.len())
                .map(|k| (10.0 * k as f64).to_radians())
                .collect(),
            gz: gz.to_vec(),
            fit_degree: 5,
            from: crate::ship::TableSource::Gz,
        }
    }

    #[test]
    fn gz_beyond_the_angle_of_vanishing_stability_is_not_a_maximum() {
        // GZ turns negative between 40 and 50 deg and rises again to 0.40 m at 60 deg (a second
        // hump). The ship capsizes at the first vanishing angle, so A 2.2.2 and 2.2.3 read the
        // curve up to there only. GZ falls monotonically from 20 to 50 deg (PCHIP keeps it
        // monotone), so the largest GZ at 30 deg or more within the range is the table's
        // 0.195 m at 30 deg (FAIL); the peak is the vertex of the parabola through
        // (10, 0.20), (20, 0.36), (30, 0.195): 15 - 0.016 / (2 (-0.001625)) = 19.923 deg (FAIL).
        // Before the range was respected both read the second hump: 0.400 m and 61 deg, PASS.
        let t = deg_table(&[0.0, 0.20, 0.36, 0.195, 0.17, -0.10, 0.40, 0.10, -0.10]);
        // (checked to fail before the range was respected: gz_30 read 0.400 m, PASS)
        let r = check(&t, &dummy_curve(), 1.15, None);
        let gz = get(&r, Criterion::Gz30);
        assert!((gz.actual.unwrap() - 0.195).abs() < 1e-12, "{gz:?}");
        assert_eq!(gz.pass, Some(false));
        let note = gz.note.as_deref().unwrap();
        assert!(note.contains("GZ vanishes at 4"), "{note}");
        let ang = get(&r, Criterion::AngleGzMax);
        assert!((ang.actual.unwrap() - 19.923).abs() < 1e-3, "{ang:?}");
        assert_eq!(ang.pass, Some(false));
        // The vanishing angle itself: PCHIP is monotone on [40, 50] deg between 0.17 and -0.10.
        let heel: Vec<f64> = (0..9).map(|k| (10.0 * k as f64).to_radians()).collect();
        let gz = [0.0, 0.20, 0.36, 0.195, 0.17, -0.10, 0.40, 0.10, -0.10];
        let src = Source::Table(Pchip::with_origin(&heel, &gz), 0.0);
        let v = src.vanishing().to_degrees();
        assert!(v > 40.0 && v < 50.0, "{v}");
        assert!(src.gz(v.to_radians()).abs() < 1e-12 && src.gz((v - 1e-6).to_radians()) > 0.0);
        // A table that stays positive is read to its end as before.
        let plain = check(&sine_table(90), &dummy_curve(), 1.6, None);
        assert!((get(&plain, Criterion::AngleGzMax).actual.unwrap() - 45.0).abs() < 0.5);
    }

    #[test]
    fn gz_30_fails_when_gz_vanishes_below_30_deg_in_a_short_table() {
        // GZ vanishes between 10 and 20 deg and the table ends at 25 deg: before 30 deg is
        // reached, so "table ends" (N/A) would hide a known FAIL: no GZ at 30 deg or more lies
        // within the range of positive stability. The 0-30 deg area stays N/A (not reached).
        let t = GzInput::Table {
            heel: [0.0, 10.0, 20.0, 25.0]
                .iter()
                .map(|d: &f64| d.to_radians())
                .collect(),
            gz: vec![0.0, 0.05, -0.02, -0.05],
            fit_degree: 3,
            from: crate::ship::TableSource::Gz,
        };
        let r = check(&t, &dummy_curve(), 0.3, None);
        let gz = get(&r, Criterion::Gz30);
        assert_eq!((gz.actual, gz.pass), (None, Some(false)), "{gz:?}");
        assert!(
            gz.note.as_deref().unwrap().contains("below 30 deg"),
            "{gz:?}"
        );
        assert_eq!(get(&r, Criterion::Area0To30).pass, None);
    }

    #[test]
    fn gz_not_positive_above_upright_has_no_range_to_read() {
        // GZ -0.01 m at 5 deg with GM 0.9 m declared: no range of positive stability from
        // upright, so the GZ-range criteria fail with the reason instead of reading the loll.
        let t = GzInput::Table {
            heel: [0.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0]
                .iter()
                .map(|d: &f64| d.to_radians())
                .collect(),
            gz: vec![0.0, -0.01, 0.02, 0.25, 0.405, 0.445, 0.400],
            fit_degree: 5,
            from: crate::ship::TableSource::Gz,
        };
        let r = check(&t, &dummy_curve(), 0.9, None);
        for c in [Criterion::Gz30, Criterion::AngleGzMax] {
            let x = get(&r, c);
            assert_eq!((x.actual, x.pass), (None, Some(false)), "{c:?}");
            assert!(
                x.note
                    .as_deref()
                    .unwrap()
                    .contains("GZ is not positive at the table's first angle above upright"),
                "{x:?}"
            );
        }
        assert!(!r.all_pass);
    }

    #[test]
    fn short_table_gives_not_applicable() {
        // A table ending at 35 deg cannot give the 0-40 or 30-40 deg areas: N/A with the reason.
        let r = check(&sine_table(35), &dummy_curve(), 1.6, None);
        for c in [Criterion::Area0To40, Criterion::Area30To40] {
            let x = get(&r, c);
            assert_eq!((x.actual, x.pass, x.margin), (None, None, None));
            assert!(
                x.note
                    .as_deref()
                    .unwrap()
                    .contains("table ends at 35.0 deg")
            );
        }
        assert!(rel(get(&r, Criterion::Area0To30).actual.unwrap(), A / 4.0) < 5e-4);
        // GZ still rises at 35 deg: the maximum is at or beyond it, which is >= 25 deg.
        let ang = get(&r, Criterion::AngleGzMax);
        assert!((ang.actual.unwrap() - 35.0).abs() < 1e-9);
        assert_eq!(ang.pass, Some(true));
        assert!(!r.all_pass, "N/A counts as not passed");
        assert!(
            r.to_table()
                .contains("not evaluated: area_0_40, area_30_40")
        );
    }

    #[test]
    fn polynomial_is_evaluated_exactly() {
        // GZ = c1 phi + c3 phi^3: areas c1 x^2/2 + c3 x^4/4 (by hand) to 1e-12; maximum at
        // sqrt(-c1 / (3 c3)) with value (2/3) c1 sqrt(-c1 / (3 c3)), to 1e-9.
        let (c1, c3) = (0.8, -0.9);
        let p = OddPolynomial::new(vec![c1, c3]);
        let curve = GzCurve {
            phi_v: p.vanishing_angle().unwrap(),
            polynomial: p,
            source: String::new(),
            rms_residual: None,
            max_residual: None,
            condition_number: None,
        };
        let r = check(&GzInput::Polynomial(vec![c1, c3]), &curve, c1, None);
        let prim = |d: f64| {
            let x = d.to_radians();
            c1 * x * x / 2.0 + c3 * x.powi(4) / 4.0
        };
        let act = |c| get(&r, c).actual.unwrap();
        assert!((act(Criterion::Area0To30) - prim(30.0)).abs() < 1e-12);
        assert!((act(Criterion::Area0To40) - prim(40.0)).abs() < 1e-12);
        assert!((act(Criterion::Area30To40) - (prim(40.0) - prim(30.0))).abs() < 1e-12);
        let x_max = (-c1 / (3.0 * c3)).sqrt();
        assert!((act(Criterion::AngleGzMax) - x_max.to_degrees()).abs() < 1e-9);
        assert!((act(Criterion::Gz30) - 2.0 / 3.0 * c1 * x_max).abs() < 1e-9);
        assert!(r.method.contains("exactly"));
    }

    #[test]
    fn table_samples_follow_the_table_and_stop_at_its_end() {
        // PCHIP passes through every table point and is never extrapolated: samples at the
        // table's 10 deg spacing reproduce the table exactly (to rounding of the angles), and
        // a request beyond 30 deg stops at the last point, 30 deg.
        let heel = [0.0, 10.0, 20.0, 30.0].map(|d: f64| d.to_radians());
        let gz = [0.0, 0.15, 0.31, 0.41];
        let s = table_samples(&heel, &gz, 1.0, 3);
        assert_eq!(s.len(), 4);
        for (k, (t, g)) in s.iter().enumerate() {
            assert!((t - heel[k]).abs() < 1e-15, "{t}");
            assert!((g - gz[k]).abs() < 1e-12, "{g} vs {}", gz[k]);
        }
        assert!(table_samples(&heel, &gz, 0.0, 3).is_empty());
    }

    #[test]
    fn coaster_table_against_booklet() {
        // ships/coaster52.toml, the published Maxsurf output: it gives max GZ 0.599 m at 28.2 deg. A
        // monotone interpolant keeps the table's own maximum, 0.598 m at the 30 deg point.
        let heel = [0.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0]
            .map(|d: f64| d.to_radians())
            .to_vec();
        let gz = vec![0.000, 0.139, 0.273, 0.518, 0.598, 0.507, 0.327, 0.102];
        let input = GzInput::Table {
            heel,
            gz,
            fit_degree: 5,
            from: crate::ship::TableSource::Gz,
        };
        let r = check(&input, &dummy_curve(), 1.598, None);
        assert!((get(&r, Criterion::Gz30).actual.unwrap() - 0.598).abs() < 1e-12);
        let ang = get(&r, Criterion::AngleGzMax);
        // Parabola through (20, 0.518), (30, 0.598), (40, 0.507): vertex at
        // 30 - 10 (0.507 - 0.518) / (2 (0.507 - 2 0.598 + 0.518)) = 29.678 deg (booklet: 28.2).
        let vertex = 30.0 - 10.0 * (0.507 - 0.518) / (2.0 * (0.507 - 2.0 * 0.598 + 0.518));
        assert!(
            (ang.actual.unwrap() - vertex).abs() < 1e-9,
            "{:?}",
            ang.actual
        );
        assert!(ang.note.as_deref().unwrap().contains("parabola"));
        // Trapezoid areas of the table, by hand: 0.1905 (0-30) and 0.2869 m rad (0-40); the
        // smooth interpolant lies within 3 % of them (measured 0.1943, +2 %).
        let a030 = get(&r, Criterion::Area0To30).actual.unwrap();
        let a040 = get(&r, Criterion::Area0To40).actual.unwrap();
        assert!(rel(a030, 0.1905) < 0.03, "{a030}");
        assert!(rel(a040, 0.2869) < 0.03, "{a040}");
        assert!(r.all_pass);
    }

    #[test]
    fn csv_and_table_formats() {
        let r = check(&sine_table(35), &dummy_curve(), 0.1, None);
        let csv = r.to_csv();
        let mut lines = csv.lines();
        assert_eq!(
            lines.next(),
            Some("id,clause,description,required,actual,unit,result,margin")
        );
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), 6);
        // area_0_40 is N/A: empty actual and margin.
        assert!(rows[1].starts_with("area_0_40,IS Code 2008 A 2.2.1,"));
        assert!(rows[1].ends_with(",0.090000,,m rad,N/A,"), "{}", rows[1]);
        // GM 0.1 against 0.15: FAIL, margin -0.05.
        assert!(
            rows[3].ends_with(",0.150000,0.100000,m,FAIL,-0.050000"),
            "{}",
            rows[3]
        );
        let table = r.to_table();
        assert!(table.contains("verdict: FAIL (failed: gm; not evaluated: area_0_40, area_30_40)"));
        assert!(table.contains("m rad") && table.contains("PCHIP"));
    }

    #[test]
    fn margin_rounding_to_zero_has_no_minus() {
        // -4e-6 m rad shows as +0.0000 at 4 decimals; a real deficit keeps its sign.
        assert_eq!(signed(-4e-6, 4), "+0.0000");
        assert_eq!(signed(-0.0012, 3), "-0.001");
        assert_eq!(signed(0.0271, 4), "+0.0271");
    }

    #[test]
    fn a_fail_by_less_than_the_last_digit_shows_more_digits() {
        // GZ 0.1995 m at 30 deg against 0.2 m (the 45 m coaster at KG 3.311 m): at 3 decimals
        // both read 0.200 with margin +0.000 beside FAIL; one more digit shows the shortfall.
        let mut r = check(&sine_table(90), &dummy_curve(), 1.6, None);
        let k = r.results.iter().position(|x| x.id == "gz_30").unwrap();
        r.results[k].actual = Some(0.1995);
        r.results[k].margin = Some(-0.0005);
        r.results[k].pass = Some(false);
        let t = r.to_table();
        let line = t.lines().find(|l| l.starts_with("gz_30")).unwrap();
        assert!(
            line.contains("0.2000") && line.contains("0.1995") && line.contains("-0.0005"),
            "{line}"
        );
        // A PASS keeps the criterion's own decimals.
        let line = t.lines().find(|l| l.starts_with("area_0_30")).unwrap();
        assert!(
            line.contains(" 0.0550 ") && !line.contains("0.05500"),
            "{line}"
        );
    }

    #[test]
    fn the_csv_shows_a_fail_by_less_than_its_sixth_decimal() {
        // Area 0.05499995 m rad against 0.055 (5e-8 short): at the CSV's 6 decimals both read
        // 0.055000 and the margin -0.000000; one more digit shows the shortfall (0.0549999 and
        // -0.0000001). A PASS and the other rows keep 6 decimals.
        let mut r = check(&sine_table(90), &dummy_curve(), 1.6, None);
        let k = r.results.iter().position(|x| x.id == "area_0_30").unwrap();
        r.results[k].actual = Some(0.05499995);
        r.results[k].margin = Some(0.05499995 - 0.055);
        r.results[k].pass = Some(false);
        let csv = r.to_csv();
        let line = csv.lines().find(|l| l.starts_with("area_0_30")).unwrap();
        assert!(
            line.contains(",0.0550000,0.0549999,m rad,FAIL,-0.0000001"),
            "{line}"
        );
        let line = csv.lines().find(|l| l.starts_with("area_0_40")).unwrap();
        assert!(line.contains(",0.090000,"), "{line}");
        assert_eq!(r.results[k].decimals(6), 7);
        // At the text table's 4 decimals: 0.0550 / 0.0550 / -0.0000 until 7 decimals too.
        assert_eq!(r.results[k].decimals(4), 7);
    }

    #[test]
    fn clauses_and_required_values() {
        // IMO 2008 IS Code Part A 2.2.1-2.2.4 (docs/method.md 2.2).
        assert_eq!(Criterion::Area30To40.clause(), "IS Code 2008 A 2.2.1");
        assert_eq!(Criterion::Gz30.clause(), "IS Code 2008 A 2.2.2");
        assert_eq!(Criterion::AngleGzMax.clause(), "IS Code 2008 A 2.2.3");
        assert_eq!(Criterion::Gm.clause(), "IS Code 2008 A 2.2.4");
        assert!((Criterion::AngleGzMax.required() - 0.436_332_312_998_582_4).abs() < 1e-15);
        // 3.151 m deg = 0.055 m rad (docs/method.md), to the 4 digits printed.
        assert!((Criterion::Area0To30.required().to_degrees() - 3.151).abs() < 5e-4);
    }

    #[test]
    fn kg_shift_moves_areas_by_the_analytic_correction() {
        // docs/method.md section 7: GZ - dKG sin(phi), so the area from a to b
        // changes by -dKG (cos a - cos b), the area from 0 by -dKG (1 - cos phi), GM by -dKG.
        // Same table, KG raised by 0.25 m and lowered by 0.4 m; exact to rounding (1e-12).
        let base = check(&sine_table(80), &dummy_curve(), 1.6, None);
        for dkg in [0.25, -0.4] {
            let moved = check_at(&sine_table(80), &dummy_curve(), 1.6 - dkg, None, dkg);
            for (c, a, b) in [
                (Criterion::Area0To30, 0.0, 30.0),
                (Criterion::Area0To40, 0.0, 40.0),
                (Criterion::Area30To40, 30.0, 40.0),
            ] {
                let (a, b) = (f64::to_radians(a), f64::to_radians(b));
                let change = get(&moved, c).actual.unwrap() - get(&base, c).actual.unwrap();
                let want = -dkg * (a.cos() - b.cos());
                assert!((change - want).abs() < 1e-12, "{c:?}: {change} vs {want}");
            }
            let gm = get(&moved, Criterion::Gm).actual.unwrap();
            assert!((gm - (1.6 - dkg)).abs() < 1e-12);
            // The maximum of A sin(2 phi) - dKG sin(phi) is where 2 A cos(2 phi) = dKG cos(phi);
            // the moved table's maximum (parabola through the highest moved points, 5 deg apart)
            // lies within 0.5 deg of it.
            let f = |phi: f64| 2.0 * A * (2.0 * phi).cos() - dkg * phi.cos();
            let (mut lo, mut hi) = (0.3_f64, 1.2_f64);
            for _ in 0..100 {
                let m = 0.5 * (lo + hi);
                if f(m) > 0.0 { lo = m } else { hi = m }
            }
            let angle = get(&moved, Criterion::AngleGzMax).actual.unwrap();
            assert!(
                (angle - lo.to_degrees()).abs() < 0.5,
                "{angle} vs {}",
                lo.to_degrees()
            );
            let gz_max = A * (2.0 * lo).sin() - dkg * lo.sin();
            let gz30 = get(&moved, Criterion::Gz30).actual.unwrap();
            assert!((gz30 - gz_max).abs() < 2e-3, "{gz30} vs {gz_max}");
        }
    }
}
