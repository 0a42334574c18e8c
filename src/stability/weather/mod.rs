//! The severe wind and rolling criterion (weather criterion) of IMO 2008 IS Code Part A 2.3, and
//! its dead-ship variant, Level 1 of the second-generation intact stability criteria
//! (MSC.1/Circ.1627), which differs only in its wave steepness table (docs/method.md, "Weather
//! criterion").
//!
//! A steady beam wind heels the ship by lw1 = P A Z / (g Delta) to phi0; waves roll it to
//! windward by phi1 to phiR = phi0 - phi1; a gust lw2 = 1.5 lw1 strikes there. Area a lies
//! between lw2 and GZ from phiR to the first intercept phic1, area b between GZ and lw2 from
//! phic1 to phi2 = min(50 deg, flooding angle, second intercept phic). The criterion asks
//! b >= a and phi0 <= min(16 deg, 0.8 deck-edge angle).
//!
//! GZ is read through the odd extension GZ(-phi) = -GZ(phi): area a reaches into windward heel,
//! where a table that starts at 0 deg says nothing. A table is read through the same monotone
//! cubic interpolant as the 2.2 criteria; a polynomial exactly. Everything is SI inside; the
//! report gives angles in deg and areas in m rad.

use serde::Serialize;

use crate::G;
use crate::ship::{Bilge, GzInput, Ship, Wind};
use crate::stability::gz::OddPolynomial;
use crate::stability::pchip::Pchip;
use crate::{Result, input_err};

pub use crate::ship::DEFAULT_WIND_PRESSURE_PA as DEFAULT_PRESSURE_PA;

/// Which steepness table the roll-back angle uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Rules {
    /// IMO 2008 IS Code Part A 2.3, Table 2.3.4-4 (T up to 20 s).
    #[serde(rename = "is-code-2008")]
    IsCode2008,
    /// MSC.1/Circ.1627 dead-ship condition Level 1: the same chain with the extended steepness
    /// table (T up to 30 s).
    #[serde(rename = "sgisc-dead-ship-l1")]
    SgiscDeadShipL1,
}

impl Rules {
    /// The id used on the command line (`--rules`).
    pub fn id(self) -> &'static str {
        match self {
            Rules::IsCode2008 => "is-code-2008",
            Rules::SgiscDeadShipL1 => "sgisc-dead-ship-l1",
        }
    }

    /// Title of the report.
    pub fn title(self) -> &'static str {
        match self {
            Rules::IsCode2008 => "IMO 2008 IS Code Part A 2.3 severe wind and rolling criterion",
            Rules::SgiscDeadShipL1 => {
                "MSC.1/Circ.1627 dead-ship stability failure mode, Level 1 (IS Code 2.3 chain, extended steepness table)"
            }
        }
    }

    /// The steepness table, (T s, s) rows.
    pub fn steepness_table(self) -> &'static [(f64, f64)] {
        match self {
            Rules::IsCode2008 => &S_TABLE,
            Rules::SgiscDeadShipL1 => &S_TABLE_SGISC,
        }
    }

    fn clause(self, is_code: &str) -> String {
        match self {
            Rules::IsCode2008 => format!("IS Code 2008 A {is_code}"),
            Rules::SgiscDeadShipL1 => format!("MSC.1/Circ.1627 2.2.2 (IS Code A {is_code})"),
        }
    }
}

/// Table 2.3.4-1: X1 against B/d (the 3.3 row of A.562(14) included; it lies on the line).
pub const X1_TABLE: [(f64, f64); 12] = [
    (2.4, 1.00),
    (2.5, 0.98),
    (2.6, 0.96),
    (2.7, 0.95),
    (2.8, 0.93),
    (2.9, 0.91),
    (3.0, 0.90),
    (3.1, 0.88),
    (3.2, 0.86),
    (3.3, 0.84),
    (3.4, 0.82),
    (3.5, 0.80),
];

/// Table 2.3.4-2: X2 against the block coefficient.
pub const X2_TABLE: [(f64, f64); 6] = [
    (0.45, 0.75),
    (0.50, 0.82),
    (0.55, 0.89),
    (0.60, 0.95),
    (0.65, 0.97),
    (0.70, 1.00),
];

/// Table 2.3.4-3: k against Ak 100 / (L B) for a round-bilged ship with bilge keels or a bar
/// keel.
pub const K_TABLE: [(f64, f64); 8] = [
    (0.0, 1.00),
    (1.0, 0.98),
    (1.5, 0.95),
    (2.0, 0.88),
    (2.5, 0.79),
    (3.0, 0.74),
    (3.5, 0.72),
    (4.0, 0.70),
];

/// Table 2.3.4-4: wave steepness s against the roll period T (s).
pub const S_TABLE: [(f64, f64); 8] = [
    (6.0, 0.100),
    (7.0, 0.098),
    (8.0, 0.093),
    (12.0, 0.065),
    (14.0, 0.053),
    (16.0, 0.044),
    (18.0, 0.038),
    (20.0, 0.035),
];

/// The extended steepness table of the SGISC dead-ship Level 1 check, as recalled: identical to
/// Table 2.3.4-4 up to 18 s, then 0.032 at 20 s down to 0.020 at 30 s. It has not been checked
/// against the printed circular; every report that uses it says so.
pub const S_TABLE_SGISC: [(f64, f64); 13] = [
    (6.0, 0.100),
    (7.0, 0.098),
    (8.0, 0.093),
    (12.0, 0.065),
    (14.0, 0.053),
    (16.0, 0.044),
    (18.0, 0.038),
    (20.0, 0.032),
    (22.0, 0.028),
    (24.0, 0.025),
    (26.0, 0.023),
    (28.0, 0.021),
    (30.0, 0.020),
];

/// The caution printed with every SGISC Level 1 result.
pub const SGISC_TABLE_CAUTION: &str = "the extended steepness table (0.032 at 20 s to 0.020 at 30 s) is recalled, not verified: check it against MSC.1/Circ.1627 before relying on this result";

/// Linear interpolation in a table of (x, y) rows sorted by x; the end rows apply beyond them;
/// NaN for a NaN `x`.
pub fn lookup(table: &[(f64, f64)], x: f64) -> f64 {
    // NaN (from a degenerate input upstream) has no row: it propagates, it never indexes.
    if x.is_nan() {
        return f64::NAN;
    }
    let (first, last) = (table[0], table[table.len() - 1]);
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let k = table.partition_point(|&(t, _)| t <= x);
    let ((x0, y0), (x1, y1)) = (table[k - 1], table[k]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// Roll period coefficient C = 0.373 + 0.023 B/d - 0.043 Lwl/100 (IS Code 2008 A 2.3.4).
pub fn period_coefficient(breadth: f64, draft: f64, lwl: f64) -> f64 {
    0.373 + 0.023 * (breadth / draft) - 0.043 * (lwl / 100.0)
}

/// r = 0.73 + 0.6 OG/d with OG = KG - d, positive when G is above the waterline
/// (IS Code 2008 A 2.3.4; the same r scales the effective wave slope of the roll model).
pub fn effective_slope_coefficient(kg: f64, draft: f64) -> f64 {
    0.73 + 0.6 * (kg - draft) / draft
}

/// Everything the criterion reads besides GZ, SI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WeatherInput {
    /// The wind.
    pub wind: Wind,
    /// Displacement mass, kg.
    #[serde(rename = "displacement_kg")]
    pub displacement: f64,
    /// Moulded breadth B, m.
    #[serde(rename = "breadth_m")]
    pub breadth: f64,
    /// Mean moulded draught d, m.
    #[serde(rename = "draft_m")]
    pub draft: f64,
    /// Waterline length, m.
    #[serde(rename = "lwl_m")]
    pub lwl: f64,
    /// Block coefficient.
    pub block_coefficient: f64,
    /// KG, m.
    #[serde(rename = "kg_m")]
    pub kg: f64,
    /// GM (free-surface corrected), m.
    #[serde(rename = "gm_m")]
    pub gm: f64,
    /// Bilge form.
    pub bilge: Bilge,
    /// Ak, total area of the bilge keels (or bar keel), m^2; 0 for none.
    #[serde(rename = "bilge_keel_area_m2")]
    pub bilge_keel_area: f64,
    /// phi1 from a model or roll test, rad, replacing the formula.
    #[serde(rename = "roll_back_angle_rad")]
    pub roll_back_angle: Option<f64>,
    /// Down-flooding angle, rad.
    #[serde(rename = "flooding_angle_rad")]
    pub flooding_angle: Option<f64>,
    /// Deck-edge immersion angle, rad, and whether it is the wall-sided estimate.
    #[serde(rename = "deck_edge_angle_rad")]
    pub deck_edge_angle: f64,
    /// True when `deck_edge_angle` is atan(2 (D - d) / B), not a given value.
    pub deck_edge_estimated: bool,
}

/// The righting lever on both sides of upright: the odd extension of a table or polynomial,
/// optionally for a KG moved by `dkg` (GZ - dkg sin phi, docs/method.md "Loading condition").
#[derive(Debug, Clone)]
pub struct Lever {
    base: Base,
    dkg: f64,
}

#[derive(Debug, Clone)]
enum Base {
    Table(Pchip),
    Polynomial(OddPolynomial),
}

impl Lever {
    /// The ship's GZ as given, at its own KG.
    pub fn new(gz: &GzInput) -> Lever {
        let base = match gz {
            GzInput::Table { heel, gz, .. } => Base::Table(Pchip::with_origin(heel, gz)),
            GzInput::Polynomial(c) => Base::Polynomial(OddPolynomial::new(c.clone())),
        };
        Lever { base, dkg: 0.0 }
    }

    /// The same lever with KG raised by `dkg` m.
    pub fn with_kg_shift(mut self, dkg: f64) -> Lever {
        self.dkg = dkg;
        self
    }

    /// Largest |heel| at which GZ is known, rad (pi for a polynomial).
    pub fn end(&self) -> f64 {
        match &self.base {
            Base::Table(p) => p.end(),
            Base::Polynomial(_) => std::f64::consts::PI,
        }
    }

    /// GZ(phi), m, for |phi| <= end; odd in phi.
    pub fn eval(&self, phi: f64) -> f64 {
        let y = phi.abs();
        let base = match &self.base {
            Base::Table(p) => p.eval(y),
            Base::Polynomial(p) => p.eval(y),
        };
        let v = base - self.dkg * y.sin();
        if phi < 0.0 { -v } else { v }
    }

    /// End of the range of positive stability from upright, rad: the first heel above
    /// upright where GZ is no longer positive, found from the table's first angle above
    /// upright (a polynomial: from 1e-4 rad) by a scan of 2000 cells and bisection; the end of
    /// the lever where GZ stays positive, and also where GZ is not positive at that first
    /// angle (GM <= 0 after the KG shift, which fails the criterion on its own).
    pub fn positive_end(&self) -> f64 {
        let end = self.end();
        let lo = match &self.base {
            Base::Table(p) => p.x.iter().copied().find(|&x| x > 0.0).unwrap_or(end),
            Base::Polynomial(_) => 1e-4f64.min(end),
        };
        let g = self.eval(lo);
        if g.is_nan() || g <= 0.0 {
            return end;
        }
        crate::roots::first_non_positive(|x| self.eval(x), lo, end).unwrap_or(end)
    }

    /// Integral of GZ from 0 to phi, m rad: even in phi, since GZ is odd.
    pub fn primitive(&self, phi: f64) -> f64 {
        let y = phi.abs();
        let base = match &self.base {
            Base::Table(p) => p.integral(0.0, y),
            Base::Polynomial(p) => p.area(0.0, y),
        };
        base - self.dkg * (1.0 - y.cos())
    }

    /// Integral of GZ from a to b, m rad.
    pub fn area(&self, a: f64, b: f64) -> f64 {
        self.primitive(b) - self.primitive(a)
    }

    /// First angle in (lo, hi] where GZ - level changes sign in the given direction (rising: from
    /// below to at-or-above), by a 0.05 deg scan and bisection to rounding.
    fn crossing(&self, level: f64, lo: f64, hi: f64, rising: bool) -> Option<f64> {
        const STEP: f64 = 0.05 * std::f64::consts::PI / 180.0;
        let below = |x: f64| {
            let f = self.eval(x) - level;
            if rising { f < 0.0 } else { f > 0.0 }
        };
        let n = ((hi - lo) / STEP).ceil().max(1.0) as usize;
        crate::roots::first_change(below, lo, hi, n, STEP)
    }
}

/// The factors of the roll-back angle phi1 = 109 k X1 X2 sqrt(r s) (IS Code 2008 A 2.3.4).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RollBackFactors {
    /// B/d.
    pub breadth_draft_ratio: f64,
    /// X1 from Table 2.3.4-1.
    pub x1: f64,
    /// Block coefficient CB.
    pub block_coefficient: f64,
    /// X2 from Table 2.3.4-2.
    pub x2: f64,
    /// Bilge form.
    pub bilge: Bilge,
    /// Ak, m^2.
    pub bilge_keel_area_m2: f64,
    /// Ak 100 / (Lwl B), the argument of Table 2.3.4-3.
    pub bilge_keel_area_pct: f64,
    /// k: 1.0 round bilge without keels, 0.7 sharp bilge, else Table 2.3.4-3.
    pub k: f64,
    /// OG = KG - d, m (positive when G is above the waterline).
    pub og_m: f64,
    /// KG/d - 1, the quantity of the 2.3.5 validity band.
    pub kg_draft_minus_one: f64,
    /// r = 0.73 + 0.6 OG/d.
    pub r: f64,
    /// C = 0.373 + 0.023 B/d - 0.043 Lwl/100.
    pub c: f64,
    /// T = 2 C B / sqrt(GM), s; `None` when GM <= 0.
    pub period_s: Option<f64>,
    /// s from the steepness table at T.
    pub s: Option<f64>,
    /// 109 k X1 X2 sqrt(r s), deg.
    pub phi1_formula_deg: Option<f64>,
}

/// One verdict of the criterion, in reporting units. `margin` is positive when it passes:
/// actual - limit for `>=`, limit - actual for `<=`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// `weather_area_b_a`, `weather_phi0_16` or `weather_phi0_deck_edge`.
    pub id: &'static str,
    /// The clause that states it.
    pub clause: String,
    /// What is required, in words.
    pub description: String,
    /// `>=` or `<=`.
    pub relation: &'static str,
    /// The limit, in `unit` (NaN where it is undefined: area a without a first intercept).
    pub limit: f64,
    /// The ship's value, in `unit`; `None` when it cannot be evaluated.
    pub actual: Option<f64>,
    /// "m rad" or "deg".
    pub unit: &'static str,
    /// `Some(true)` PASS, `Some(false)` FAIL, `None` N/A.
    pub pass: Option<bool>,
    /// Positive when passing, in `unit`.
    pub margin: Option<f64>,
    /// Why a value is missing, or what it rests on.
    pub note: Option<String>,
}

/// The weather criterion on one loading condition: every intermediate and the verdicts.
/// Angles in deg (heel positive to leeward, windward negative), levers in m, areas in m rad.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WeatherReport {
    /// Which steepness table.
    pub rules: Rules,
    /// Title of the report.
    pub title: String,
    /// How GZ was read and the areas integrated.
    pub method: String,
    /// The inputs, SI.
    pub input: WeatherInput,
    /// Steady wind lever lw1 = P A Z / (g Delta), m.
    pub lw1_m: f64,
    /// Gust lever lw2 = 1.5 lw1, m.
    pub lw2_m: f64,
    /// The roll-back factors (always computed, even when phi1 is given).
    pub factors: RollBackFactors,
    /// phi1 as used, deg.
    pub phi1_deg: Option<f64>,
    /// Where phi1 comes from.
    pub phi1_source: String,
    /// Heel under steady wind: first intercept of lw1 with GZ, deg.
    pub phi0_deg: Option<f64>,
    /// Roll-back angle phiR = phi0 - phi1, deg (negative = to windward).
    pub phi_r_deg: Option<f64>,
    /// First (rising) intercept of lw2 with GZ, deg.
    pub phi_c1_deg: Option<f64>,
    /// Second (falling) intercept of lw2 with GZ, deg.
    pub phi_c_deg: Option<f64>,
    /// phi2 = min(50 deg, flooding angle, phic), deg.
    pub phi2_deg: Option<f64>,
    /// Which of the three (or the end of the GZ table) sets phi2.
    pub phi2_limited_by: Option<String>,
    /// Deck-edge immersion angle, deg.
    pub deck_edge_angle_deg: f64,
    /// Where the deck-edge angle comes from.
    pub deck_edge_source: String,
    /// Area a between lw2 and GZ from phiR to phic1, m rad.
    pub area_a_m_rad: Option<f64>,
    /// Area b between GZ and lw2 from phic1 to phi2, m rad.
    pub area_b_m_rad: Option<f64>,
    /// b / a.
    pub ratio_b_a: Option<f64>,
    /// b >= a, phi0 <= 16 deg, phi0 <= 0.8 deck-edge angle.
    pub verdicts: Vec<Verdict>,
    /// True when every verdict passes (N/A counts as not passed).
    pub all_pass: bool,
    /// Inputs outside the 2.3.5 validity band and other cautions.
    pub warnings: Vec<String>,
}

/// The static heel under a steady lever `lever` (m) of an odd GZ polynomial: its first
/// intercept with the lever (rad), `None` when the lever exceeds GZ up to `phi_v`.
pub fn equilibrium_heel(gz: &OddPolynomial, lever: f64, phi_v: f64) -> Option<f64> {
    Lever {
        base: Base::Polynomial(gz.clone()),
        dkg: 0.0,
    }
    .crossing(lever, 0.0, phi_v, true)
}

/// The criterion's inputs from a validated ship, or `None` when the ship file has no `[wind]`.
pub fn input_from_ship(ship: &Ship) -> Option<WeatherInput> {
    let wind = ship.wind?;
    let h = &ship.hull;
    let bilge_keel_area = ship.bilge_keel.map_or(0.0, |bk| bk.area(h.lpp, h.breadth));
    let (deck_edge_angle, deck_edge_estimated) = match h.deck_edge_angle {
        Some(a) => (a, false),
        None => (wall_sided_deck_edge(h.depth, h.draft, h.breadth), true),
    };
    Some(WeatherInput {
        wind,
        displacement: h.displacement,
        breadth: h.breadth,
        draft: h.draft,
        lwl: h.lwl,
        block_coefficient: h.block_coefficient,
        kg: h.kg,
        gm: h.gm,
        bilge: h.bilge,
        bilge_keel_area,
        roll_back_angle: ship.roll.roll_back_angle,
        flooding_angle: h.flooding_angle,
        deck_edge_angle,
        deck_edge_estimated,
    })
}

/// Deck-edge immersion angle of a wall-sided section, atan(2 (D - d) / B), rad: an estimate for
/// ships whose file gives no `hull.deck_edge_angle_deg`.
pub fn wall_sided_deck_edge(depth: f64, draft: f64, breadth: f64) -> f64 {
    (2.0 * (depth - draft) / breadth).atan()
}

/// The weather criterion of `ship` at its own KG; `None` when the file has no `[wind]`.
pub fn check(ship: &Ship, rules: Rules) -> Result<Option<WeatherReport>> {
    let Some(input) = input_from_ship(ship) else {
        return Ok(None);
    };
    evaluate(&input, &ship_lever(ship), rules).map(Some)
}

/// The righting lever the criterion reads for `ship`: its GZ at the loading condition's KG
/// (docs/method.md section 7), odd-extended to windward heel.
pub fn ship_lever(ship: &Ship) -> Lever {
    Lever::new(&ship.gz).with_kg_shift(ship.kg_shift())
}

/// The weather criterion of `ship` with KG moved to `kg` (m): GZ - (KG - KG0) sin phi and
/// GM - (KG - KG0), r and T follow (docs/method.md, "Loading condition"). For `kg-limit`.
pub fn check_at_kg(ship: &Ship, kg: f64, rules: Rules) -> Result<Option<WeatherReport>> {
    let Some(mut input) = input_from_ship(ship) else {
        return Ok(None);
    };
    let dkg = kg - ship.hull.kg;
    input.kg = kg;
    input.gm = ship.hull.gm - dkg;
    evaluate(
        &input,
        &Lever::new(&ship.gz).with_kg_shift(ship.kg_shift() + dkg),
        rules,
    )
    .map(Some)
}

/// The largest KG (m) at which the weather criterion passes, by bisection to 1 mm between a
/// passing and a failing KG; `None` when the file has no `[wind]` or no KG in (0, KG0 + GM0)
/// passes. The criterion only gets harder as KG rises (GZ falls, r rises), so the passing set
/// is an interval from below.
pub fn limiting_kg(ship: &Ship, rules: Rules) -> Result<Option<f64>> {
    let passes =
        |kg: f64| -> Result<bool> { Ok(check_at_kg(ship, kg, rules)?.is_some_and(|r| r.all_pass)) };
    if ship.wind.is_none() {
        return Ok(None);
    }
    let h = &ship.hull;
    // GM reaches zero at KG0 + GM0: T is undefined there and the criterion fails.
    let mut fail = h.kg + h.gm;
    // r = 0.73 + 0.6 (KG - d)/d stays positive above 0.22 d.
    let mut pass = 0.25 * h.draft;
    if !passes(pass)? {
        return Ok(None);
    }
    while fail - pass > 1e-3 {
        let mid = 0.5 * (pass + fail);
        if passes(mid)? {
            pass = mid;
        } else {
            fail = mid;
        }
    }
    Ok(Some(pass))
}

/// Evaluate the criterion on `lever` (IS Code 2008 A 2.3, or its SGISC Level 1 variant).
pub fn evaluate(inp: &WeatherInput, lever: &Lever, rules: Rules) -> Result<WeatherReport> {
    let deg = |x: f64| x.to_degrees();
    let mut warnings = Vec::new();
    let w = &inp.wind;
    let lw1 = w.pressure * w.lateral_area * w.lever / (G * inp.displacement);
    let lw2 = 1.5 * lw1;
    // `!(finite)`: wind values near f64::MAX overflow the lever (1e308 Pa gave an "internal
    // error" from the pictures); name the keys instead.
    if !(lw2.is_finite() && lw1 >= 0.0) {
        return Err(crate::input_err!(
            "the wind heeling lever lw1 = P A Z / (g Delta) = {lw1:e} m is not a finite length for `wind.pressure_pa` = {:e} Pa, `wind.lateral_area_m2` = {} m^2 and Z = {:.3} m (`wind.lever_m`, or from `wind.centroid_height_m`); give the ship's real windage",
            w.pressure,
            w.lateral_area,
            w.lever
        ));
    }

    let factors = roll_back_factors(inp, rules, &mut warnings)?;
    let (phi1, phi1_source) = match inp.roll_back_angle {
        Some(a) => (
            Some(a),
            format!(
                "given in the ship file (`roll.roll_back_angle_deg`); the formula would give {}",
                factors
                    .phi1_formula_deg
                    .map_or("nothing (GM <= 0)".to_string(), |p| format!("{p:.2} deg"))
            ),
        ),
        None => (
            factors.phi1_formula_deg.map(f64::to_radians),
            format!(
                "109 k X1 X2 sqrt(r s) (IS Code 2008 A 2.3.4{})",
                match rules {
                    Rules::IsCode2008 => ", Table 2.3.4-4",
                    Rules::SgiscDeadShipL1 => "; s from the extended SGISC Level 1 table",
                }
            ),
        ),
    };

    let end = lever.end();
    // The heel under steady wind and the first intercept of lw2 lie on the curve's rise from
    // upright: a table that rises again past its angle of vanishing stability (a second hump)
    // offers no equilibrium there, since the ship capsizes on the way.
    let positive_end = lever.positive_end();
    let phi0 = lever.crossing(lw1, 0.0, positive_end, true);
    let phi_c1 = lever.crossing(lw2, 0.0, positive_end, true);
    let over = if positive_end < end {
        format!(
            "up to the angle of vanishing stability {:.1} deg",
            deg(positive_end)
        )
    } else {
        "over the whole curve".to_string()
    };
    // From just past phic1, where GZ - lw2 is zero to rounding.
    let phi_c = phi_c1.and_then(|c1| lever.crossing(lw2, c1 + 1e-9, end, false));
    let d50 = 50f64.to_radians();
    let mut phi2 = d50;
    let mut limited_by = "50 deg".to_string();
    if let Some(f) = inp.flooding_angle
        && f < phi2
    {
        phi2 = f;
        limited_by = "the flooding angle".into();
    }
    if let Some(c) = phi_c
        && c < phi2
    {
        phi2 = c;
        limited_by = "the second intercept phic".into();
    }
    if end < phi2 {
        phi2 = end;
        limited_by = "the end of the GZ table".into();
        warnings.push(format!(
            "weather: the GZ table ends at {:.1} deg, before phi2 would: area b is taken to the table end, a lower bound",
            deg(end)
        ));
    }
    let phi_r = match (phi0, phi1) {
        (Some(p0), Some(p1)) => Some(p0 - p1),
        _ => None,
    };
    if let Some(r) = phi_r
        && let Some(v) = phi0.and_then(|p0| lever.crossing(0.0, p0, end, false))
        && r < -v
    {
        warnings.push(format!(
                "weather: the roll-back angle phiR = {:.1} deg lies beyond the windward vanishing angle -{:.1} deg; area a still follows the odd extension of GZ",
                deg(r),
                deg(v)
            ));
    }

    let area_a = match (phi_r, phi_c1) {
        (Some(r), Some(c1)) if -r <= end => Some(lw2 * (c1 - r) - lever.area(r, c1)),
        _ => None,
    };
    let area_b = phi_c1.map(|c1| {
        if phi2 > c1 {
            lever.area(c1, phi2) - lw2 * (phi2 - c1)
        } else {
            0.0
        }
    });
    let ratio = match (area_a, area_b) {
        (Some(a), Some(b)) if a > 0.0 => Some(b / a),
        _ => None,
    };

    let no_equilibrium = || {
        Outcome::Fail(format!(
            "no equilibrium under steady wind: lw1 = {lw1:.4} m exceeds GZ {over}"
        ))
    };
    let area_outcome = if phi1.is_none() {
        Outcome::Fail("GM <= 0: the roll period T, and with it phi1, is undefined".into())
    } else if phi0.is_none() {
        no_equilibrium()
    } else if phi_c1.is_none() {
        Outcome::Fail(format!("lw2 = {lw2:.4} m exceeds GZ {over}: no area b"))
    } else if let (Some(b), Some(_)) = (area_b, area_a) {
        let note = (phi2 <= phi_c1.unwrap_or(0.0))
            .then(|| format!("phi2 (set by {limited_by}) is below phic1: no area b"));
        Outcome::Value(b, note)
    } else {
        Outcome::NotEvaluated(format!(
            "phiR lies beyond the GZ table mirrored to windward (-{:.1} deg)",
            deg(end)
        ))
    };
    let de_deg = deg(inp.deck_edge_angle);
    let deck_edge_source = if inp.deck_edge_estimated {
        format!(
            "estimated as atan(2 (D - d) / B) = {de_deg:.2} deg (wall-sided section; give `hull.deck_edge_angle_deg` for the real value)"
        )
    } else {
        "given in the ship file (`hull.deck_edge_angle_deg`)".to_string()
    };
    let phi0_deg = phi0.map(deg);
    let heel_outcome = |note: Option<String>| match phi0_deg {
        Some(p) => Outcome::Value(p, note),
        None => no_equilibrium(),
    };
    let verdicts = vec![
        verdict(
            "weather_area_b_a",
            rules.clause("2.3.1.4"),
            "area b (GZ above lw2, phic1 to phi2) at least area a (lw2 above GZ, phiR to phic1)",
            ">=",
            // No area a (no first intercept phic1): the requirement has no value (NaN, null in
            // JSON), never a made-up 0.
            area_a.unwrap_or(f64::NAN),
            "m rad",
            area_outcome,
        ),
        verdict(
            "weather_phi0_16",
            rules.clause("2.3.1.2"),
            "heel under steady wind phi0 at most 16 deg",
            "<=",
            16.0,
            "deg",
            heel_outcome(None),
        ),
        verdict(
            "weather_phi0_deck_edge",
            rules.clause("2.3.1.2"),
            "heel under steady wind phi0 at most 80 % of the deck-edge immersion angle",
            "<=",
            0.8 * de_deg,
            "deg",
            heel_outcome(inp.deck_edge_estimated.then(|| {
                format!(
                    "deck-edge angle {de_deg:.2} deg is the wall-sided estimate atan(2 (D - d) / B)"
                )
            })),
        ),
    ];
    if rules == Rules::SgiscDeadShipL1 {
        warnings.push(format!("sgisc: {SGISC_TABLE_CAUTION}"));
    }
    let all_pass = verdicts.iter().all(|v| v.pass == Some(true));
    let method = match &lever.base {
        Base::Table(_) => {
            "GZ table read through a monotone cubic interpolant (PCHIP, Fritsch-Carlson) and its odd extension GZ(-phi) = -GZ(phi) to windward; intercepts by a 0.05 deg scan and bisection; areas integrated exactly on the interpolant"
        }
        Base::Polynomial(_) => {
            "GZ polynomial of the ship file (odd, so it covers windward heel); intercepts by a 0.05 deg scan and bisection; analytic areas"
        }
    };
    Ok(WeatherReport {
        rules,
        title: rules.title().to_string(),
        method: if lever.dkg != 0.0 {
            format!(
                "{method}; GZ - (KG - KG0) sin phi for KG moved by {:+.3} m",
                lever.dkg
            )
        } else {
            method.to_string()
        },
        input: inp.clone(),
        lw1_m: lw1,
        lw2_m: lw2,
        factors,
        phi1_deg: phi1.map(deg),
        phi1_source,
        phi0_deg,
        phi_r_deg: phi_r.map(deg),
        phi_c1_deg: phi_c1.map(deg),
        phi_c_deg: phi_c.map(deg),
        phi2_deg: phi_c1.map(|_| deg(phi2)),
        phi2_limited_by: phi_c1.map(|_| limited_by),
        deck_edge_angle_deg: de_deg,
        deck_edge_source,
        area_a_m_rad: area_a,
        area_b_m_rad: area_b,
        ratio_b_a: ratio,
        verdicts,
        all_pass,
        warnings,
    })
}

/// What a verdict found: a value (and a note), a failure without a value, or nothing.
enum Outcome {
    Value(f64, Option<String>),
    Fail(String),
    NotEvaluated(String),
}

fn verdict(
    id: &'static str,
    clause: String,
    description: &str,
    relation: &'static str,
    limit: f64,
    unit: &'static str,
    outcome: Outcome,
) -> Verdict {
    let (actual, pass, margin, note) = match outcome {
        Outcome::Value(a, note) => {
            let margin = if relation == ">=" {
                a - limit
            } else {
                limit - a
            };
            // Relative slack: a value equal to its limit up to rounding passes.
            let pass = margin >= -1e-12 * limit.abs().max(1e-300);
            (Some(a), Some(pass), Some(margin), note)
        }
        Outcome::Fail(why) => (None, Some(false), None, Some(why)),
        Outcome::NotEvaluated(why) => (None, None, None, Some(why)),
    };
    Verdict {
        id,
        clause,
        description: description.to_string(),
        relation,
        limit,
        actual,
        unit,
        pass,
        margin,
        note,
    }
}

/// X1, X2, k, r, C, T, s and the formula's phi1, with the 2.3.5 validity warnings.
fn roll_back_factors(
    inp: &WeatherInput,
    rules: Rules,
    warnings: &mut Vec<String>,
) -> Result<RollBackFactors> {
    let bd = inp.breadth / inp.draft;
    let x1 = lookup(&X1_TABLE, bd);
    let x2 = lookup(&X2_TABLE, inp.block_coefficient);
    let pct = 100.0 * inp.bilge_keel_area / (inp.lwl * inp.breadth);
    let k = match inp.bilge {
        Bilge::Sharp => {
            if inp.bilge_keel_area > 0.0 {
                warnings.push(
                    "weather: a sharp-bilged ship with bilge keels is not covered by IS Code 2008 A 2.3.4; k = 0.7 (sharp bilge) is used".to_string(),
                );
            }
            0.7
        }
        Bilge::Round if inp.bilge_keel_area > 0.0 => lookup(&K_TABLE, pct),
        Bilge::Round => 1.0,
    };
    let og = inp.kg - inp.draft;
    let r = effective_slope_coefficient(inp.kg, inp.draft);
    if r <= 0.0 {
        return Err(input_err!(
            "`hull.kg_m` = {} gives r = 0.73 + 0.6 (KG - d)/d = {r:.4} <= 0 in the weather criterion (IS Code 2008 A 2.3.4); KG must exceed {:.3} m",
            inp.kg,
            inp.draft * (1.0 - 0.73 / 0.6)
        ));
    }
    let c = period_coefficient(inp.breadth, inp.draft, inp.lwl);
    let period = (inp.gm > 0.0).then(|| 2.0 * c * inp.breadth / inp.gm.sqrt());
    let s = period.map(|t| lookup(rules.steepness_table(), t));
    let phi1 = s.map(|s| 109.0 * k * x1 * x2 * (r * s).sqrt());

    let band = "outside the range of IS Code 2008 A 2.3.5 (the tables come from ships with B/d < 3.5, -0.3 <= KG/d - 1 <= 0.5, T < 20 s): the table lookups are clamped to their end rows; the Code allows phi1 from model tests (MSC.1/Circ.1200) instead";
    if bd >= 3.5 {
        warnings.push(format!("weather: B/d = {bd:.3} is {band}"));
    }
    let kgd = inp.kg / inp.draft - 1.0;
    if !(-0.3..=0.5).contains(&kgd) {
        warnings.push(format!("weather: KG/d - 1 = {kgd:.3} is {band}"));
    }
    if let Some(t) = period {
        match rules {
            Rules::IsCode2008 if t >= 20.0 => {
                warnings.push(format!("weather: roll period T = {t:.2} s is {band}"));
            }
            Rules::SgiscDeadShipL1 if t > 30.0 => warnings.push(format!(
                "weather: roll period T = {t:.2} s lies beyond the extended steepness table (30 s); s = 0.020 is used"
            )),
            Rules::SgiscDeadShipL1 if t >= 20.0 => warnings.push(format!(
                "weather: roll period T = {t:.2} s is beyond the 20 s of IS Code 2008 A 2.3.5; the extended table covers it, but whether Level 1 lifts the 2.3.5 limits must be checked against MSC.1/Circ.1627"
            )),
            _ => {}
        }
    }
    Ok(RollBackFactors {
        breadth_draft_ratio: bd,
        x1,
        block_coefficient: inp.block_coefficient,
        x2,
        bilge: inp.bilge,
        bilge_keel_area_m2: inp.bilge_keel_area,
        bilge_keel_area_pct: pct,
        k,
        og_m: og,
        kg_draft_minus_one: kgd,
        r,
        c,
        period_s: period,
        s,
        phi1_formula_deg: phi1,
    })
}

mod text;

#[cfg(test)]
mod tests;
