//! The roll model: a validated ship turned into the coefficients of the roll equation
//! (docs/method.md sections 1 and 3): displacement, inertia, GZ curves of both ships, damping, wave
//! excitation. One serialisable object feeds `capsize coefficients` and `summary.json`. Here the
//! model and its building (inertia, restoring, wind, findings); the damping in [`damping`], the
//! wave excitation in [`excitation`], the `coefficients` text in `text.rs`.

pub mod damping;
pub mod equation;
pub mod excitation;
pub mod ikeda;
pub mod melnikov;
pub mod sea;
pub mod seaway;
mod text;
pub mod wave_gz;
pub mod wave_slope;

use std::f64::consts::PI;

use serde::Serialize;

use crate::rulebook::Criterion;
use crate::ship::{CapsizeAngle, GzInput, Ship, WindMode};
use crate::stability::criteria;
use crate::stability::gz::{self, GzCurve};
use crate::stability::intact::IntactStability;
use crate::stability::weather::{self, Rules, WeatherReport};
use crate::{G, Result};
use equation::Equation;
use ikeda::IkedaDamping;

use damping::resolve_damping;
pub use damping::{
    DAMPING_FIT_REACH, DEFAULT_MIDSHIP_COEFFICIENT, DampingModel, KINEMATIC_VISCOSITY,
    MAX_PLAUSIBLE_DAMPING_RATIO, ikeda_hull,
};
use excitation::resolve_excitation;
pub use excitation::{
    BREAKING_STEEPNESS, Excitation, breaking_height, effective_slope_coefficient,
    wave_frequency_for_encounter,
};

/// A value and where it came from.
#[derive(Debug, Clone, Serialize)]
pub struct Sourced {
    /// The value, in SI units.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// "given in the ship file" or the formula that estimated it.
    pub source: String,
}

impl Sourced {
    fn new(value: f64, unit: &'static str, source: impl Into<String>) -> Self {
        Sourced {
            value,
            unit,
            source: source.into(),
        }
    }
}

/// Which of the two ships of the method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Which {
    /// The real ship, with its own GZ curve.
    Real,
    /// The IMO minimum ship: the real ship's hull, inertia, damping and excitation with the
    /// criteria polynomial as its righting lever.
    Imo,
}

impl Which {
    /// "real" or "imo".
    pub fn id(self) -> &'static str {
        match self {
            Which::Real => "real",
            Which::Imo => "imo",
        }
    }
}

/// One ship's restoring side of the roll equation.
#[derive(Debug, Clone, Serialize)]
pub struct RestoringModel {
    /// The GZ curve (polynomial, phi_v, fit quality).
    pub gz: GzCurve,
    /// Natural frequency sqrt(W c1 / I), rad/s.
    #[serde(rename = "omega_n_rad_s")]
    pub omega_n: f64,
    /// Natural period 2 pi / omega_n, s.
    #[serde(rename = "period_n_s")]
    pub period_n: f64,
}

/// The complete, resolved roll model of a ship.
#[derive(Debug, Clone, Serialize)]
pub struct RollModel {
    /// Ship name.
    pub ship_name: String,
    /// Displacement mass, kg.
    #[serde(rename = "displacement_kg")]
    pub displacement: f64,
    /// Weight W = Delta g, N.
    #[serde(rename = "weight_n")]
    pub weight: f64,
    /// GM used for the real ship, m.
    #[serde(rename = "gm_m")]
    pub gm: f64,
    /// I44 + A44, kg m^2.
    pub inertia: Sourced,
    /// Virtual radius of gyration k' = sqrt(I / Delta), m.
    #[serde(rename = "radius_of_gyration_m")]
    pub radius_of_gyration: f64,
    /// Moulded breadth B, m (k'/B is how the radius of gyration is usually quoted).
    #[serde(rename = "breadth_m")]
    pub breadth: f64,
    /// The real ship's restoring model.
    pub real: RestoringModel,
    /// The IMO minimum ship's restoring model.
    pub imo: RestoringModel,
    /// Criteria ids that define the IMO minimum polynomial.
    pub imo_criteria: Vec<String>,
    /// Damping.
    pub damping: DampingModel,
    /// Excitation.
    pub excitation: Excitation,
    /// Everything outside a formula's validity or otherwise worth a look.
    pub warnings: Vec<String>,
    /// IMO 2008 IS Code Part A 2.2 on the real ship (docs/method.md 2.3), computed once here; the
    /// summaries write it at their top level, not inside the model.
    #[serde(skip)]
    pub criteria: criteria::CriteriaReport,
    /// IMO 2008 IS Code Part A 2.3 on the real ship (`None` without `[wind]`), computed once
    /// here and, like `criteria`, written at the summaries' top level.
    #[serde(skip)]
    pub weather: Option<WeatherReport>,
    /// The steady beam wind on the right side of the roll equation (`waves.wind = "steady"`).
    pub wind: Option<WindHeel>,
    /// The flooding angle as a capsize angle (`basin.capsize_angle = "flooding"`), rad; the
    /// basins of each ship end at the lower of it and that ship's phi_v. Written only when set.
    #[serde(
        rename = "flooding_capsize_angle_rad",
        skip_serializing_if = "Option::is_none"
    )]
    pub flooding_angle: Option<f64>,
    /// The file's flooding angle, rad, whatever the capsize rule (for [`RollModel::capsize_note`]).
    #[serde(skip)]
    pub hull_flooding_angle: Option<f64>,
    /// The restoring in waves of the regular wave case (head, following and oblique seas with
    /// `[gz_in_waves]` or `[geometry]`; docs/method.md, "Restoring in waves"), the same for both
    /// ships. Written only when set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wave_restoring: Option<wave_gz::WaveGzModel>,
}

/// The steady wind heeling moment of the roll equation, the same for both ships
/// (docs/method.md, "Weather criterion").
#[derive(Debug, Clone, Serialize)]
pub struct WindHeel {
    /// lw1 = P A Z / (g Delta), m (IS Code 2008 A 2.3.2).
    #[serde(rename = "lever_m")]
    pub lever: f64,
    /// W lw1, N m.
    #[serde(rename = "moment_n_m")]
    pub moment: f64,
    /// Static heel of the real ship's fitted GZ under lw1, rad (`None`: lw1 exceeds it).
    #[serde(rename = "heel_real_rad")]
    pub heel_real: Option<f64>,
    /// Static heel of the IMO minimum ship under lw1, rad.
    #[serde(rename = "heel_imo_rad")]
    pub heel_imo: Option<f64>,
}

/// IMO weather-criterion roll period coefficient C = 0.373 + 0.023 B/d - 0.043 Lwl/100
/// (IS Code 2008 Part A 2.3.4; docs/method.md 3.1).
pub fn imo_period_coefficient(breadth: f64, draft: f64, lwl: f64) -> f64 {
    weather::period_coefficient(breadth, draft, lwl)
}

/// Virtual radius of gyration k' = C B sqrt(g) / pi, from T = 2 C B / sqrt(GM) (docs/method.md 3.1).
pub fn imo_radius_of_gyration(breadth: f64, draft: f64, lwl: f64) -> f64 {
    imo_period_coefficient(breadth, draft, lwl) * breadth * G.sqrt() / PI
}

/// The IMO roll period coefficient C of `hull`, refused when it is not positive: the formula is
/// a regression over ordinary hulls, and outside them (`hull.lwl_m` = 5000 m on a 12 m beam gives
/// C = -1.70) its sign would be dropped by k'^2 and the roll model silently built on nonsense.
fn checked_period_coefficient(hull: &crate::ship::Hull) -> Result<f64> {
    let c = imo_period_coefficient(hull.breadth, hull.draft, hull.lwl);
    if c > 0.0 {
        return Ok(c);
    }
    Err(crate::input_err!(
        "the IMO roll period coefficient C = 0.373 + 0.023 B/d - 0.043 Lwl/100 (IS Code 2008 A 2.3.4) is {c:.4}, not positive, for `hull.breadth_m` = {}, `hull.draft_m` = {} and `hull.lwl_m` = {}: no roll period or inertia follows from it; check `hull.lwl_m` (C > 0 needs Lwl < {:.1} m at this B/d), or give the roll inertia (`roll.natural_period_s`, `roll.radius_of_gyration_m` or `roll.inertia_kg_m2`)",
        hull.breadth,
        hull.draft,
        hull.lwl,
        (0.373 + 0.023 * hull.breadth / hull.draft) / 0.043 * 100.0
    ))
}

impl RollModel {
    /// Resolve every coefficient of the roll equation for `ship` (docs/method.md section 3).
    pub fn build(ship: &Ship) -> Result<RollModel> {
        let hull = &ship.hull;
        let mut warnings = ship.warnings.clone();
        let displacement = hull.displacement;
        let weight = displacement * G;

        let real_gz = gz::real_ship_curve(&ship.gz, hull.gm, ship.kg_shift())?;
        let imo_gz = gz::imo_minimum_curve(&ship.imo.criteria)?;
        warnings.extend(imo_curve_findings(&imo_gz, &ship.imo.criteria));
        // The criteria of this loading condition as every command reports them.
        // The weather criterion's roll period (IS Code 2008 A 2.3.4) uses the same C.
        if ship.wind.is_some() {
            checked_period_coefficient(hull)?;
        }
        let intact = IntactStability::evaluate(ship, Rules::IsCode2008)?;
        let criteria = intact.is_code_2_2;
        warnings.extend(fit_against_table(ship, &real_gz, &criteria));
        if let GzInput::Table {
            heel,
            gz: table,
            from,
            ..
        } = &ship.gz
        {
            let moved = gz::shifted_table(heel, table, ship.kg_shift());
            warnings.extend(gz::fit_findings(heel, &moved, &real_gz, *from));
        }
        let weather = intact.weather;
        if let Some(w) = &weather {
            warnings.extend(w.warnings.iter().cloned());
        }

        // GM of the condition the measured roll data belong to: the lever's reference KG.
        let gm_reference = hull.gm + ship.kg_shift();
        let inertia = match (ship.roll.inertia, ship.roll.radius_of_gyration) {
            _ if ship.roll.natural_period.is_some() => {
                let t = ship.roll.natural_period.expect("checked by the guard");
                Sourced::new(
                    weight * gm_reference * (t / (2.0 * PI)).powi(2),
                    "kg m^2",
                    format!(
                        "measured natural roll period `roll.natural_period_s` = {t} s: I = W GM (T / 2 pi)^2 with GM = {gm_reference:.4} m at the KG it was measured for ({:.4} m)",
                        ship.gz_reference_kg
                    ),
                )
            }
            (Some(i), _) => {
                Sourced::new(i, "kg m^2", "given in the ship file (`roll.inertia_kg_m2`)")
            }
            (None, Some(k)) => Sourced::new(
                displacement * k * k,
                "kg m^2",
                format!(
                    "Delta k'^2 with k' = {k:.4} m given in the ship file (`roll.radius_of_gyration_m`)"
                ),
            ),
            (None, None) => {
                let c = checked_period_coefficient(hull)?;
                let k = imo_radius_of_gyration(hull.breadth, hull.draft, hull.lwl);
                Sourced::new(
                    displacement * k * k,
                    "kg m^2",
                    format!(
                        "IMO roll period formula (IS Code 2008 A 2.3.4): C = 0.373 + 0.023 B/d - 0.043 Lwl/100 = {c:.4}, k' = C B sqrt(g)/pi = {k:.4} m, I = Delta k'^2"
                    ),
                )
            }
        };
        let radius_of_gyration = (inertia.value / displacement).sqrt();

        let restoring = |gz: GzCurve| {
            let c1 = gz.polynomial.coefficients[0];
            let omega_n = (weight * c1 / inertia.value).sqrt();
            RestoringModel {
                gz,
                omega_n,
                period_n: 2.0 * PI / omega_n,
            }
        };
        let real = restoring(real_gz);
        let imo = restoring(imo_gz);

        let wind = match (ship.waves.wind, &weather) {
            (WindMode::Steady, Some(w)) => {
                let lever = w.lw1_m;
                let heel = |r: &RestoringModel| {
                    weather::equilibrium_heel(&r.gz.polynomial, lever, r.gz.phi_v)
                };
                let wind = WindHeel {
                    lever,
                    moment: weight * lever,
                    heel_real: heel(&real),
                    heel_imo: heel(&imo),
                };
                for (who, h) in [
                    ("real ship", wind.heel_real),
                    ("IMO minimum ship", wind.heel_imo),
                ] {
                    if h.is_none() {
                        warnings.push(format!(
                            "wind: the steady wind lever lw1 = {lever:.4} m exceeds the {who}'s fitted GZ: it has no equilibrium and every cell capsizes"
                        ));
                    }
                }
                Some(wind)
            }
            _ => None,
        };
        let omega_reference = (weight * gm_reference / inertia.value).sqrt();
        // The largest roll rate a basin cell of either ship starts from (the grid of
        // `study::assessment::grid_of`), for the damping fit's RK4 check.
        let reach = [&real, &imo]
            .iter()
            .map(|r| r.omega_n * r.gz.phi_v)
            .fold(0.0, f64::max);
        let rate_reach = match ship.basin.rate_range {
            crate::ship::Range::Fixed(r) => r[0].abs().max(r[1].abs()),
            crate::ship::Range::Auto => crate::ship::AUTO_WINDOW * reach,
        }
        .max(reach);
        let damping = resolve_damping(
            ship,
            &inertia,
            [real.omega_n, imo.omega_n, omega_reference],
            real.gz.phi_v,
            rate_reach,
            &mut warnings,
        )?;
        let excitation = resolve_excitation(ship, weight, real.period_n, &mut warnings)?;
        let reach = real.gz.phi_v.max(imo.gz.phi_v);
        let wave_restoring = wave_gz::resolve(ship, &real.gz, reach, &excitation, &mut warnings)?;
        warnings.extend(roll_plausibility(ship, &damping, &excitation));
        warnings.extend(encounter_period_warning(ship, &excitation));

        Ok(RollModel {
            ship_name: ship.name.clone(),
            displacement,
            weight,
            gm: hull.gm,
            inertia,
            radius_of_gyration,
            breadth: hull.breadth,
            real,
            imo,
            imo_criteria: ship
                .imo
                .criteria
                .iter()
                .map(|c| c.id().to_string())
                .collect(),
            damping,
            excitation,
            warnings,
            criteria,
            weather,
            wind,
            flooding_angle: match ship.basin.capsize_angle {
                CapsizeAngle::Flooding => hull.flooding_angle,
                CapsizeAngle::Vanishing => None,
            },
            hull_flooding_angle: hull.flooding_angle,
            wave_restoring,
        })
    }

    /// Which capsize angle the basins use, in words for every verdict: the vanishing angle by
    /// default, and when the flooding angle lies below it, that downflooding is then not counted
    /// and which key counts it; or the flooding angle under `basin.capsize_angle = "flooding"`.
    pub fn capsize_note(&self) -> Option<String> {
        let deg = f64::to_degrees;
        let phi_v = self.real.gz.phi_v;
        match (self.flooding_angle, self.hull_flooding_angle) {
            (Some(f), _) => Some(format!(
                "capsize angle: the flooding angle {:.1} deg (`basin.capsize_angle = \"flooding\"`) where it lies below phi_v (real ship {:.1} deg, IMO minimum ship {:.1} deg)",
                deg(f),
                deg(phi_v),
                deg(self.imo.gz.phi_v)
            )),
            (None, Some(f)) if f < phi_v => Some(format!(
                "capsize angle: phi_v = {:.1} deg, although the flooding angle {:.1} deg is lower: water entering the hull between the two is not counted as a loss; `basin.capsize_angle = \"flooding\"` counts it",
                deg(phi_v),
                deg(f)
            )),
            _ => None,
        }
    }

    /// The restoring model of `which` ship.
    pub fn restoring(&self, which: Which) -> &RestoringModel {
        match which {
            Which::Real => &self.real,
            Which::Imo => &self.imo,
        }
    }

    /// The roll equation of `which` ship in regular waves of height `height` (m). In head,
    /// following and oblique seas with a source of GZ in waves it carries the change of GZ over
    /// the encounter period, the same for both ships (`None` at H = 0: calm water); computing it
    /// balances the hull on the wave, which can fail (the hull cannot float there).
    pub fn equation(&self, which: Which, height: f64) -> Result<Equation> {
        let restoring = self.restoring(which);
        let wave_gz = match &self.wave_restoring {
            Some(w) if height > 0.0 => Some(w.case(height, self.gm)?.restoring.clone()),
            _ => None,
        };
        Ok(Equation {
            inertia: self.inertia.value,
            b1: self.damping.b1.value,
            b2: self.damping.b2.value,
            b3: self.damping.b3.value,
            weight: self.weight,
            gz: restoring.gz.polynomial.clone(),
            phi_v: restoring.gz.phi_v,
            m0: self.excitation.moment_per_height.value * height,
            omega: self.excitation.encounter_frequency,
            heel_moment: self.wind.as_ref().map_or(0.0, |w| w.moment),
            flooding_angle: self.flooding_capsize_angle(which),
            wave_gz,
        })
    }

    /// Whether nothing in the waves excites roll: no wave roll moment (below 1e-9 of W GM per
    /// metre of height, the rounding of sin(mu) at 0 and 180 deg) and a lever that does not
    /// change with the wave. Every basin is then the calm-water one, and a survivability
    /// verdict would only restate the calm basin.
    pub fn roll_unexcited(&self) -> bool {
        self.wave_restoring.is_none()
            && self.excitation.moment_per_height.value.abs() <= 1e-9 * self.weight * self.gm.abs()
    }

    /// GM in waves, its variation and the linear parametric-roll threshold at wave height
    /// `height` (m), with `height_source` saying why that height; `None` without restoring in
    /// waves.
    pub fn wave_checks(
        &self,
        height: f64,
        height_source: String,
    ) -> Result<Option<wave_gz::WaveChecks>> {
        let Some(w) = &self.wave_restoring else {
            return Ok(None);
        };
        let case = w.case(height, self.gm)?;
        let (lo, hi) = (case.gm_min_m(), case.gm_max_m());
        let h = (hi - lo) / (2.0 * self.gm);
        let n = case.gm_m.len();
        let samples = match w.source {
            "geometry" => format!(
                "the {n} crest positions along one wave length that the roll equation's lever in waves is sampled at (and interpolated between)"
            ),
            _ => format!(
                "the {n} phases of one encounter period that the roll equation's lever in waves is sampled at (crest, trough and the two between; exact for the table's a + b cos(theta))"
            ),
        };
        Ok(Some(wave_gz::WaveChecks {
            source: w.description.clone(),
            wave_height_m: height,
            height_source,
            gm_calm_m: self.gm,
            gm_min_m: lo,
            gm_max_m: hi,
            phase_samples: n,
            samples,
            gm_variation_ratio: h,
            fit_max_residual_m: case.fit_max_residual_m,
            mathieu: wave_gz::Mathieu::new(
                &case.gm_m,
                self.gm,
                self.real.omega_n,
                self.damping.b1.value,
                self.inertia.value,
            ),
            frequency_ratio: self.excitation.encounter_frequency / self.real.omega_n,
            note: wave_gz::NO_RULES_NOTE,
        }))
    }

    /// The flooding angle where it ends the basins of `which` ship: under
    /// `basin.capsize_angle = "flooding"`, when it lies below that ship's vanishing angle.
    pub fn flooding_capsize_angle(&self, which: Which) -> Option<f64> {
        let f = self.flooding_angle?;
        (f < self.restoring(which).gz.phi_v).then_some(f)
    }

    /// The roll angle at which `which` ship's basin cells are lost to leeward, rad.
    pub fn capsize_angle(&self, which: Which) -> f64 {
        let phi_v = self.restoring(which).gz.phi_v;
        self.flooding_capsize_angle(which)
            .map_or(phi_v, |f| f.min(phi_v))
    }

    /// Evaluate the Ikeda components at a chosen amplitude (rad) and frequency (rad/s), for
    /// comparison with another damping tool.
    pub fn ikeda_at(ship: &Ship, amplitude: f64, omega: f64) -> IkedaDamping {
        ikeda::damping(&ikeda_hull(ship), amplitude, omega)
    }
}

/// Relative difference above which the fitted curve is said to misrepresent its table.
const FIT_TOLERANCE: f64 = 0.05;

/// The criteria check reads the table, the roll equation the fitted polynomial: say where the two
/// disagree by more than [`FIT_TOLERANCE`] on the quantities that matter for capsizing (areas
/// and maximum GZ), so a weak or strong fit does not go unnoticed.
fn fit_against_table(ship: &Ship, fit: &GzCurve, table: &criteria::CriteriaReport) -> Vec<String> {
    let GzInput::Table { from, .. } = ship.gz else {
        return Vec::new();
    };
    let h = &ship.hull;
    let poly = GzInput::Polynomial(fit.polynomial.coefficients.clone());
    let fitted = criteria::check(&poly, fit, h.gm, h.flooding_angle);
    let mut out = Vec::new();
    for c in [Criterion::Area0To30, Criterion::Area0To40, Criterion::Gz30] {
        let get = |r: &criteria::CriteriaReport| {
            r.results
                .iter()
                .find(|x| x.id == c.id())
                .and_then(|x| x.actual)
        };
        if let (Some(t), Some(f)) = (get(table), get(&fitted))
            && t > 0.0
            && ((f - t) / t).abs() > FIT_TOLERANCE
        {
            out.push(format!(
                "gz fit: for `{}` the fitted polynomial that drives the roll equation gives {f:.4} {}, the table {t:.4} ({:+.1} %); consider another `{}`",
                c.id(),
                c.unit(),
                100.0 * (f - t) / t,
                from.fit_degree_key()
            ));
        }
    }
    out
}

/// What a naval architect would object to in an IMO minimum curve that solves its equations:
/// the criteria as equalities say nothing about the curve between the points they constrain.
fn imo_curve_findings(curve: &GzCurve, criteria: &[Criterion]) -> Vec<String> {
    let mut out = Vec::new();
    let c = &curve.polynomial.coefficients;
    let deg = |x: f64| x.to_degrees();
    if criteria.contains(&Criterion::AngleGzMax) {
        let a = 25f64.to_radians();
        // GZ'' = sum_k (2k+1)(2k) c_(2k+1) phi^(2k-1).
        let curvature: f64 = c
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, ck)| {
                let n = (2 * k + 1) as f64;
                n * (n - 1.0) * ck * a.powi(2 * k as i32 - 1)
            })
            .sum();
        if curvature >= 0.0 {
            out.push(format!(
                "imo curve: `angle_gz_max` makes 25 deg a stationary point of GZ, but there GZ'' = {curvature:.3} m/rad^2 >= 0: it is not a maximum"
            ));
        }
    }
    let phi_v = curve.phi_v;
    let needs_40 = criteria
        .iter()
        .any(|c| matches!(c, Criterion::Area0To40 | Criterion::Area30To40));
    if needs_40 && phi_v < 40f64.to_radians() {
        out.push(format!(
            "imo curve: it vanishes at {:.2} deg, before 40 deg, so its area criteria to 40 deg count negative GZ; the curve is not a physical minimum ship",
            deg(phi_v)
        ));
    }
    out
}

/// Plausibility of the resolved damping and waves: each warning names the key and the likely
/// cause.
fn roll_plausibility(ship: &Ship, damping: &DampingModel, e: &Excitation) -> Vec<String> {
    let mut out = Vec::new();
    if damping.damping_ratio > MAX_PLAUSIBLE_DAMPING_RATIO {
        let keys = match (ship.roll.linear_damping, ship.roll.quadratic_damping) {
            (None, None) => "the Ikeda estimate (check `hull` dimensions and `bilge_keel`)",
            _ => "`roll.linear_damping`/`roll.quadratic_damping`",
        };
        out.push(format!(
            "plausibility: damping ratio {:.3} at {:.1} deg from {keys} is above {MAX_PLAUSIBLE_DAMPING_RATIO}: roll would die out within a cycle; likely wrong units (N m s/rad expected; kN or tonne-force give 1000 or 9810 times less, feet skew the hull)",
            damping.damping_ratio,
            damping.reference_amplitude.to_degrees()
        ));
    }
    let breaking = breaking_height(e.wave_frequency);
    let highest = ship.waves.heights.iter().copied().fold(0.0, f64::max);
    if highest > breaking {
        let key = if ship.waves.period.is_some() {
            "`waves.period_s`"
        } else {
            "the default wave period (the natural roll period)"
        };
        out.push(format!(
            "plausibility: {key} = {:.3} s gives waves of length {:.2} m that break above H = lambda/7 = {breaking:.2} m, but `waves.heights_m` goes up to {highest} m: those waves cannot exist; likely a period in the wrong unit or heights in feet",
            e.wave_period.value, e.wave_length
        ));
    }
    out
}

/// A warning when one encounter period of a regular wave is longer than the run
/// (`basin.duration_s`): every trajectory then sees less than one period of the forcing, so a
/// cell that would capsize later in the cycle counts as safe. Its usual cause is a following
/// sea at nearly the waves' speed, where the encounter slows down (docs/method.md 9 and 11.2);
/// otherwise the run is short for the wave period itself.
fn encounter_period_warning(ship: &Ship, e: &Excitation) -> Option<String> {
    let waved = ship.waves.heights.iter().any(|&h| h > 0.0);
    if ship.waves.spectrum.is_irregular() || !waved || e.encounter_frequency <= 0.0 {
        return None;
    }
    let period = 2.0 * PI / e.encounter_frequency;
    let duration = ship.basin.duration;
    if period <= duration {
        return None;
    }
    let kn = 3600.0 / 1852.0;
    // The ship's speed along the wave's direction against the wave's phase speed g / omega.
    let along = ship.hull.speed * e.heading.cos();
    let celerity = G / e.wave_frequency;
    let cause = if along > 0.0 && e.encounter_frequency < 0.5 * e.wave_frequency {
        format!(
            "likely cause: a following sea (`waves.heading_deg` = {:.1}) at nearly the waves' speed: the ship runs at {:.2} kn along them, the waves at g / omega = {:.2} kn, so a wave of period {:.3} s is met only every {period:.1} s",
            e.heading.to_degrees(),
            along * kn,
            celerity * kn,
            e.wave_period.value
        )
    } else {
        format!(
            "likely cause: a run short for the wave period itself ({:.3} s)",
            e.wave_period.value
        )
    };
    Some(format!(
        "the encounter period T_e = 2 pi / omega_e = {period:.1} s (omega_e = {:.4} rad/s) is longer than the run, `basin.duration_s` = {duration} s: each basin sees less than one encounter period of the forcing, so a cell that would capsize later in the cycle counts as safe; {cause}; make `basin.duration_s` (or `--duration`) several encounter periods long",
        e.encounter_frequency
    ))
}

#[cfg(test)]
pub(crate) mod fixtures;

#[cfg(test)]
mod tests {
    use super::*;

    /// The ship of the file at `path`, read and validated as `parse_str` does.
    fn load_ship(path: &std::path::Path) -> Result<Ship> {
        crate::ship::parse_str(&crate::ship::read_text(path)?, &path.display().to_string())
    }

    /// The paper's coaster (docs/method.md 3.1) with a cubic GZ, so every number is checkable by hand.
    fn ship(extra_hull: &str, roll: &str, waves: &str) -> Ship {
        let text = format!(
            r#"
name = "test coaster"
[hull]
lpp_m = 45.0
breadth_m = 9.0
depth_m = 4.0
draft_m = 2.6
block_coefficient = 0.64
midship_coefficient = 0.98
displacement_t = 687.0
kg_m = 2.9
gm_m = 0.9
{extra_hull}
[bilge_keel]
breadth_ratio = 0.02
length_ratio = 0.25
[gz]
polynomial = [0.9, -0.5]
[roll]
{roll}
[waves]
heights_m = [0.0, 1.0]
{waves}
"#
        );
        crate::ship::parse_str(&text, "test.toml").expect("test ship is valid")
    }

    #[test]
    fn an_encounter_period_longer_than_the_run_is_warned_with_its_cause() {
        // T = 8 s, 22 kn in following seas (mu = 0): omega = 2 pi / 8, k = omega^2 / g,
        // omega_e = omega - k U = 0.0737 rad/s (g = 9.81, U = 22 * 1852 / 3600 m/s), so
        // T_e = 85.2 s: longer than a run of 60 s, shorter than one of 100 s.
        let omega = 2.0 * PI / 8.0;
        let u = 22.0 * 1852.0 / 3600.0;
        let te = 2.0 * PI / (omega - omega * omega / G * u);
        assert!((te - 85.2).abs() < 0.05, "{te}");
        let warned = |speed: &str, waves: &str| {
            let m = RollModel::build(&ship(speed, "", waves)).unwrap();
            m.warnings
                .into_iter()
                .filter(|w| w.starts_with("the encounter period"))
                .collect::<Vec<_>>()
        };
        let following = "period_s = 8.0\nheading_deg = 0.0\n[basin]\nduration_s =";
        let w = warned("speed_kn = 22.0", &format!("{following} 60.0"));
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains(&format!("T_e = 2 pi / omega_e = {te:.1} s"))
                && w[0].contains("`basin.duration_s` = 60 s")
                && w[0].contains(
                    "a following sea (`waves.heading_deg` = 0.0) at nearly the waves' speed"
                )
                && w[0].contains("the waves at g / omega = 24.28 kn"),
            "{}",
            w[0]
        );
        assert!(warned("speed_kn = 22.0", &format!("{following} 100.0")).is_empty());
        // Beam seas at zero speed: T_e = T = 8 s against a run of 5 s, the run is short.
        let w = warned("", "period_s = 8.0\n[basin]\nduration_s = 5.0");
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("T_e = 2 pi / omega_e = 8.0 s")
                && w[0].contains("a run short for the wave period itself (8.000 s)"),
            "{}",
            w[0]
        );
        // Calm water only: no forcing, no warning.
        let calm = "period_s = 8.0\n[basin]\nduration_s = 5.0";
        let mut s = ship("", "", calm);
        s.waves.heights = vec![0.0];
        let m = RollModel::build(&s).unwrap();
        assert!(
            !m.warnings
                .iter()
                .any(|w| w.starts_with("the encounter period"))
        );
    }

    #[test]
    fn imo_period_formula_on_the_paper_coaster() {
        // docs/method.md 3.1: L 45, B 9, d 2.6 gives C = 0.4333, k' = 3.888 m.
        let c = imo_period_coefficient(9.0, 2.6, 45.0);
        assert!((c - 0.4333).abs() < 5e-5, "C = {c}");
        let k = imo_radius_of_gyration(9.0, 2.6, 45.0);
        assert!((k - 3.888).abs() < 5e-4, "k' = {k}");
        let m = RollModel::build(&ship("", "", "")).unwrap();
        // I = Delta k'^2 with Delta = 687 t.
        assert!((m.inertia.value / (687e3 * k * k) - 1.0).abs() < 1e-12);
        assert!((m.radius_of_gyration - k).abs() < 1e-9);
        assert!(m.inertia.source.contains("IMO roll period formula"));
    }

    #[test]
    fn natural_frequencies_use_each_ship_s_own_slope() {
        let m = RollModel::build(&ship("", "", "")).unwrap();
        let w = 687e3 * G;
        assert!((m.weight - w).abs() < 1e-6);
        // omega_n = sqrt(W GM / I); the IMO ship has c1 = 0.4422670 (docs/method.md 2.2).
        let real = (w * 0.9 / m.inertia.value).sqrt();
        assert!((m.real.omega_n / real - 1.0).abs() < 1e-12);
        assert!((m.real.period_n - 2.0 * PI / real).abs() < 1e-9);
        let imo = (w * m.imo.gz.polynomial.coefficients[0] / m.inertia.value).sqrt();
        assert!((m.imo.omega_n / imo - 1.0).abs() < 1e-12);
        assert!((m.imo.gz.polynomial.coefficients[0] - 0.4422670).abs() < 1e-6);
    }

    #[test]
    fn overrides_win_over_estimates() {
        let m = RollModel::build(&ship("", "radius_of_gyration_m = 4.0", "")).unwrap();
        assert!((m.inertia.value - 687e3 * 16.0).abs() < 1e-6);
        let m = RollModel::build(&ship(
            "",
            "radius_of_gyration_m = 4.0\ninertia_kg_m2 = 1.2e7\nlinear_damping = 3.0e5\nquadratic_damping = 7.0e5",
            "excitation_per_height = 2.0e5\nperiod_s = 9.0",
        ))
        .unwrap();
        // docs/ship-file.md: inertia_kg_m2 wins over radius_of_gyration_m.
        assert_eq!(m.inertia.value, 1.2e7);
        assert_eq!(m.damping.b1.value, 3.0e5);
        assert_eq!(m.damping.b2.value, 7.0e5);
        assert!(
            m.damping.ikeda.is_none(),
            "no Ikeda estimate when both are given"
        );
        assert_eq!(m.excitation.moment_per_height.value, 2.0e5);
        assert!((m.excitation.wave_frequency - 2.0 * PI / 9.0).abs() < 1e-12);
        let eq = m.equation(Which::Imo, 1.5).unwrap();
        assert_eq!(eq.m0, 3.0e5);
        assert_eq!(eq.inertia, 1.2e7);
        assert_eq!(eq.phi_v, m.imo.gz.phi_v);
    }

    #[test]
    fn one_damping_override_keeps_the_other_estimate() {
        let est = RollModel::build(&ship("", "", "")).unwrap();
        let m = RollModel::build(&ship("", "linear_damping = 1.0e5", "")).unwrap();
        assert_eq!(m.damping.b1.value, 1.0e5);
        assert_eq!(m.damping.b2.value, est.damping.b2.value);
        assert!(m.damping.b2.source.contains("Ikeda"));
    }

    #[test]
    fn excitation_follows_the_effective_wave_slope_formula() {
        let m = RollModel::build(&ship("", "", "")).unwrap();
        // docs/method.md 3.3: r = 0.73 + 0.6 (KG - d)/d, k = omega^2/g, M0/H = W GM r k / 2 sin(mu).
        let r = 0.73 + 0.6 * (2.9 - 2.6) / 2.6;
        assert!((m.excitation.effective_slope_coefficient - r).abs() < 1e-12);
        let omega = m.real.omega_n; // default wave period: the real ship's natural period
        let k = omega * omega / G;
        let expected = m.weight * 0.9 * r * k / 2.0;
        assert!((m.excitation.moment_per_height.value / expected - 1.0).abs() < 1e-12);
        assert!(
            (m.excitation.encounter_frequency - omega).abs() < 1e-12,
            "dead ship"
        );
        assert_eq!(m.equation(Which::Real, 0.0).unwrap().m0, 0.0);
    }

    #[test]
    fn forward_speed_shifts_the_encounter_frequency_and_adds_lift() {
        // 6 kn in bow-quartering seas (mu = 135 deg): omega_e = omega - k U cos(mu) > omega.
        let m = RollModel::build(&ship(
            "speed_kn = 6.0",
            "",
            "heading_deg = 135.0\nperiod_s = 8.0",
        ))
        .unwrap();
        let omega = 2.0 * PI / 8.0;
        let k = omega * omega / G;
        let u = 6.0 * 1852.0 / 3600.0;
        let expected = omega - k * u * (135f64).to_radians().cos();
        assert!((m.excitation.encounter_frequency - expected).abs() < 1e-12);
        let split = m.damping.ikeda.as_ref().unwrap();
        assert!(split.at_full.dimensional.lift > 0.0);
        assert!(m.damping.components_included.contains("lift"));
    }

    #[test]
    fn the_nine_degree_imo_curve_is_flagged() {
        // docs/method.md 2.2, five criteria: c = 0.15, 10.126061, -96.342658, 327.57737, -363.40040,
        // phi_v = 0.68037 rad = 38.98 deg < 40 deg, and GZ''(25 deg) > 0 (a minimum).
        let mut s = ship("", "", "");
        s.imo.criteria = vec![
            Criterion::Area0To30,
            Criterion::Area0To40,
            Criterion::Gm,
            Criterion::Gz30,
            Criterion::AngleGzMax,
        ];
        let m = RollModel::build(&s).unwrap();
        assert!((m.imo.gz.phi_v - 0.68037).abs() < 1e-5);
        assert!(
            m.warnings.iter().any(|w| w.contains("not a maximum")),
            "{:?}",
            m.warnings
        );
        assert!(
            m.warnings.iter().any(|w| w.contains("38.98 deg")),
            "{:?}",
            m.warnings
        );
        // The default curve (paper eq. 5) raises neither.
        assert!(
            RollModel::build(&ship("", "", ""))
                .unwrap()
                .warnings
                .is_empty()
        );
    }

    #[test]
    fn default_period_is_resonant_in_encounter_frequency() {
        // 10 kn in head seas (mu = 180 deg): omega_e = omega + k U; the default wave period is
        // chosen so that omega_e equals the real ship's omega_n exactly.
        let m = RollModel::build(&ship("speed_kn = 10.0", "", "heading_deg = 180.0")).unwrap();
        assert!((m.excitation.encounter_frequency / m.real.omega_n - 1.0).abs() < 1e-12);
        assert!(m.excitation.wave_frequency < m.real.omega_n);
        // Following seas at 10 kn: 1 - 4 c omega_n < 0 for this ship, so the highest encounter
        // frequency is used, with a warning.
        let f = RollModel::build(&ship("speed_kn = 10.0", "", "heading_deg = 0.0")).unwrap();
        assert!(
            f.warnings.iter().any(|w| w.contains("following seas")),
            "{:?}",
            f.warnings
        );
        assert!(f.excitation.encounter_frequency < f.real.omega_n);
    }

    #[test]
    fn ikeda_range_warnings_reach_the_model() {
        // B/d = 9 / 1.8 = 5 is outside the Ikeda range 2.5..4.5 (docs/method.md 3.2).
        let mut narrow = ship("", "", "");
        narrow.hull.draft = 1.8;
        narrow.hull.kg = 2.1;
        let m = RollModel::build(&narrow).unwrap();
        assert!(
            m.warnings
                .iter()
                .any(|w| w.contains("B/d") && w.contains("clamped")),
            "{:?}",
            m.warnings
        );
        let ok = RollModel::build(&ship("", "", "")).unwrap();
        assert!(ok.warnings.is_empty(), "{:?}", ok.warnings);
    }

    #[test]
    fn measured_roll_data_win_over_the_estimates() {
        // T = 8 s, zeta = 0.05 at GM 0.9 m, 687 t: I = W GM (T / 2 pi)^2 and B1 = 2 zeta I omega_n
        // with omega_n = 2 pi / T; B2 = 0 unless given.
        let s = ship("", "natural_period_s = 8.0\ndamping_ratio = 0.05", "");
        let m = RollModel::build(&s).unwrap();
        let w = 687_000.0 * G;
        let i = w * 0.9 * (8.0 / (2.0 * PI)).powi(2);
        assert!(
            (m.inertia.value - i).abs() < 1e-6 * i,
            "{}",
            m.inertia.value
        );
        assert!(m.inertia.source.contains("`roll.natural_period_s`"));
        assert!((m.real.period_n - 8.0).abs() < 1e-9, "{}", m.real.period_n);
        let b1 = 2.0 * 0.05 * i * (2.0 * PI / 8.0);
        assert!((m.damping.b1.value - b1).abs() < 1e-6 * b1);
        assert!(m.damping.b1.source.contains("`roll.damping_ratio`"));
        assert_eq!(m.damping.b2.value, 0.0);
        assert!(m.damping.ikeda.is_none(), "no estimate is needed");
        assert!((m.damping.damping_ratio - 0.05).abs() < 1e-9);
        // A KG 0.3 m higher keeps the inertia (a mass property); the period follows GM.
        let mut t = crate::ship::file::parse_table(
            "name = \"t\"\n[hull]\nlpp_m = 45.0\nbreadth_m = 9.0\ndepth_m = 4.0\ndraft_m = 2.6\nblock_coefficient = 0.64\ndisplacement_t = 687.0\nkg_m = 2.9\ngm_m = 0.9\n[gz]\npolynomial = [0.9, -0.5]\n[roll]\nnatural_period_s = 8.0\n",
            "t",
        )
        .unwrap();
        crate::ship::file::set_key(&mut t, "hull.kg_m", 3.2).unwrap();
        let high = RollModel::build(&crate::ship::from_table(t, "t").unwrap()).unwrap();
        assert!((high.inertia.value - i).abs() < 1e-6 * i);
        let t_high = 2.0 * PI / (w * 0.6 / i).sqrt();
        assert!(
            (high.real.period_n - t_high).abs() < 1e-9,
            "{}",
            high.real.period_n
        );
    }

    #[test]
    fn the_least_squares_fit_follows_ikeda_over_the_explored_range() {
        // Default: B1, B2 (and B3) fitted to Ikeda's B_eq at 12 amplitudes from 5 deg to
        // 0.8 phi_v, relative errors weighted alike (docs/method.md 3.2).
        let m = RollModel::build(&ship("", "", "")).unwrap();
        let split = m.damping.ikeda.as_ref().unwrap();
        let curve = &split.equivalent_curve;
        assert_eq!(curve.len(), ikeda::FIT_POINTS);
        assert!((curve[0].amplitude_deg - 5.0).abs() < 1e-12);
        let reach = DAMPING_FIT_REACH * m.real.gz.phi_v.to_degrees();
        assert!((curve[curve.len() - 1].amplitude_deg - reach).abs() < 1e-9);
        assert!(split.warnings.is_empty(), "{:?}", split.warnings);
        // The bilge keels make B_eq grow faster than linearly: B3 > 0, every coefficient >= 0.
        let d = &m.damping;
        assert!(d.b1.value >= 0.0 && d.b2.value >= 0.0 && d.b3.value > 0.0);
        assert!(d.b3.source.contains("simplified Ikeda"), "{}", d.b3.source);
        // The reported error is that of the model the equation uses, measured over the range.
        let e = d.fit_error.unwrap();
        assert_eq!(d.fit_max_error_pct, Some(e.max_pct));
        assert!((e.range_deg[0] - 5.0).abs() < 1e-12 && (e.range_deg[1] - reach).abs() < 1e-9);
        assert!(e.max_pct < 10.0, "{e:?}");
        // Over the amplitudes the basin explores the fit is closer to Ikeda than the
        // two-amplitude split at 5 and 10 deg (the reason for the fit).
        let two = RollModel::build(&ship("", "damping_amplitude_deg = 10.0", "")).unwrap();
        assert!(
            two.damping
                .ikeda
                .as_ref()
                .unwrap()
                .equivalent_curve
                .is_empty()
        );
        assert!(two.damping.b1.source.contains("two-amplitude"));
        assert_eq!(two.damping.b3.value, 0.0);
        let two_error = two.damping.fit_max_error_pct.unwrap();
        assert!(e.max_pct < two_error, "{} vs {two_error}", e.max_pct);
    }

    /// The fit error of every damping model capsize derives from Ikeda for `path` (relative to
    /// the crate root), or `None` when the file gives the damping.
    fn fit_error_of(path: &str) -> Option<f64> {
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        let ship = load_ship(&file).unwrap();
        let m = RollModel::build(&ship).unwrap();
        assert!(
            !m.warnings.iter().any(|w| w.starts_with("damping fit")),
            "{path}: {:?}",
            m.warnings
        );
        m.damping.fit_max_error_pct
    }

    #[test]
    fn every_shipped_ship_and_the_trawler_fit_ikeda_within_10_pct() {
        // Issue 22: the damping model follows simplified Ikeda within 10 % over 5 deg to
        // 0.8 phi_v. Measured (this fit): coaster45 3.67 %, coaster52 0.00 % (no bilge keels:
        // Ikeda's B_eq is exactly B1 + B2), the 36 m trawler 1.39 %; the former fit (absolute
        // least squares from 2 deg, B1 clamped to 0) gave 12.6 % on coaster45 and 14.7 % on the trawler over the same range (and -49 % at 2 deg).
        // box_barge and imo3_exact give B1 and B2 in the file: no fit, no error.
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("ships");
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".toml"))
            .collect();
        names.sort();
        assert!(names.len() >= 5, "{names:?}");
        for name in &names {
            let error = fit_error_of(&format!("ships/{name}"));
            match name.as_str() {
                "box_barge.toml" | "imo3_exact.toml" => assert_eq!(error, None, "{name}"),
                _ => assert!(error.unwrap() <= 10.0, "{name}: {error:?} %"),
            }
        }
        let trawler = fit_error_of("tests/data/trawler36.toml").unwrap();
        assert!(trawler <= 10.0, "trawler: {trawler} %");
        // B3 is needed there: the best two-term model, minimax in relative error, is 10.8 % off
        // (measured with a scan over B1 >= 0), so B1 + B2 alone cannot meet 10 %; the two-term
        // relative least squares is 15 % off.
        let ship = load_ship(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/trawler36.toml"),
        )
        .unwrap();
        let m = RollModel::build(&ship).unwrap();
        assert!(m.damping.b3.value > 0.0);
        let two = ikeda::fit_curve(
            &m.damping
                .ikeda
                .as_ref()
                .unwrap()
                .equivalent_curve
                .iter()
                .map(|p| p.amplitude_deg.to_radians())
                .collect::<Vec<_>>(),
            &m.damping
                .ikeda
                .as_ref()
                .unwrap()
                .equivalent_curve
                .iter()
                .map(|p| p.ikeda_n_m_s_rad)
                .collect::<Vec<_>>(),
            m.damping.frequency,
            false,
        );
        let e2 = ikeda::fit_error(
            &ikeda_hull(&ship),
            two,
            m.damping.frequency,
            ikeda::fit_range(DAMPING_FIT_REACH * m.real.gz.phi_v),
        );
        assert!(e2.max_pct > 10.0, "two-term {e2:?}");
    }

    #[test]
    fn a_damping_far_from_ikeda_is_warned_beside_the_verdicts() {
        // The trawler with the two-amplitude split at 5 and 10 deg (`roll.damping_amplitude_deg`):
        // the line through those two points, extrapolated to 0.8 phi_v = 63.5 deg, is about
        // 31 % below Ikeda there (measured 30.9 %) (B_eq grows faster than linearly with bilge keels), above the
        // 15 % of the warning.
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/trawler36.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        let text = format!("{text}\n[roll]\ndamping_amplitude_deg = 10.0\n");
        let ship = crate::ship::parse_str(&text, "trawler.toml").unwrap();
        let m = RollModel::build(&ship).unwrap();
        let e = m.damping.fit_error.unwrap();
        assert!(e.max_pct > ikeda::FIT_WARNING_PCT, "{e:?}");
        let w: Vec<&String> = m
            .warnings
            .iter()
            .filter(|w| w.starts_with("damping fit"))
            .collect();
        assert_eq!(w.len(), 1, "{:?}", m.warnings);
        assert!(w[0].contains("above 15 %"), "{}", w[0]);
        assert!(w[0].contains("`roll.damping_amplitude_deg`"), "{}", w[0]);
        assert!(m.to_text(&ship).contains("above 15 %: see the warnings"));
    }

    #[test]
    fn a_cubic_term_the_basin_step_cannot_integrate_falls_back_to_two_terms() {
        // The trawler with cells started at up to 3 rad/s and a 0.3 s step: there
        // (B1 + 2 B2 v + 3 B3 v^2) dt / I is about 3.4, beyond RK4's 2.785 on the real axis,
        // while B1 + 2 B2 v alone is about 0.7. B3 is then 0, B1 and B2 are the two-term fit,
        // a warning says why, and the reported error is the two-term model's (15 %, measured).
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/trawler36.toml");
        let text = std::fs::read_to_string(&path)
            .unwrap()
            .replace(
                "rate_range_rad_s = [-1.0, 1.0]",
                "rate_range_rad_s = [-3.0, 3.0]",
            )
            .replace("time_step_s = 0.05", "time_step_s = 0.3");
        let ship = crate::ship::parse_str(&text, "trawler.toml").unwrap();
        let m = RollModel::build(&ship).unwrap();
        assert_eq!(m.damping.b3.value, 0.0);
        assert!(
            m.warnings.iter().any(|w| w.contains("B3 set to 0")),
            "{:?}",
            m.warnings
        );
        let e = m.damping.fit_max_error_pct.unwrap();
        assert!(e > 10.0 && e < 20.0, "{e}");
        // At the file's own step and rates the cubic term stays.
        let ship = load_ship(&path).unwrap();
        assert!(RollModel::build(&ship).unwrap().damping.b3.value > 0.0);
    }

    #[test]
    fn a_file_with_b1_and_b2_keeps_its_damping_and_may_add_b3() {
        // Ship files that give B1 and B2 are unchanged: B3 = 0, no Ikeda, no fit error.
        let m = RollModel::build(&ship(
            "",
            "linear_damping = 3.0e5\nquadratic_damping = 7.0e5",
            "",
        ))
        .unwrap();
        assert_eq!(m.damping.b3.value, 0.0);
        assert!(m.damping.ikeda.is_none() && m.damping.fit_max_error_pct.is_none());
        assert_eq!(m.equation(Which::Real, 1.0).unwrap().b3, 0.0);
        // `roll.cubic_damping` is taken as given and reaches the equation.
        let c = RollModel::build(&ship(
            "",
            "linear_damping = 3.0e5\nquadratic_damping = 7.0e5\ncubic_damping = 2.0e6",
            "",
        ))
        .unwrap();
        assert_eq!(c.damping.b3.value, 2.0e6);
        assert!(c.damping.b3.source.contains("`roll.cubic_damping`"));
        assert_eq!(c.equation(Which::Real, 1.0).unwrap().b3, 2.0e6);
        // B_eq at the reference amplitude includes (3/4) omega^2 phi_a^2 B3.
        let w = c.damping.frequency;
        let a = c.damping.reference_amplitude;
        let expected = 3.0e5 + 8.0 / (3.0 * PI) * w * a * 7.0e5 + 0.75 * w * w * a * a * 2.0e6;
        assert!((c.damping.equivalent_linear - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn implausible_damping_and_breaking_waves_are_flagged() {
        // B1 = 1e9 N m s/rad on this coaster is a damping ratio far above 0.3 (kN m s taken
        // for N m s would do it).
        let m = RollModel::build(&ship(
            "",
            "linear_damping = 1.0e9\nquadratic_damping = 0.0",
            "",
        ))
        .unwrap();
        assert!(m.damping.damping_ratio > MAX_PLAUSIBLE_DAMPING_RATIO);
        assert!(
            m.warnings
                .iter()
                .any(|w| w.contains("damping ratio") && w.contains("`roll.linear_damping`")),
            "{:?}",
            m.warnings
        );
        // T = 1 s: lambda = g T^2 / (2 pi) = 1.561 m, breaking at lambda/7 = 0.223 m, but
        // the heights go to 1 m.
        let m = RollModel::build(&ship("", "", "period_s = 1.0")).unwrap();
        assert!(
            m.warnings
                .iter()
                .any(|w| w.contains("`waves.period_s`") && w.contains("lambda/7 = 0.22 m")),
            "{:?}",
            m.warnings
        );
        let m = RollModel::build(&ship("", "", "")).unwrap();
        assert!(
            !m.warnings.iter().any(|w| w.contains("plausibility")),
            "{:?}",
            m.warnings
        );
    }

    #[test]
    fn a_vanishing_angle_beyond_the_table_is_reported() {
        // The coaster's table cut at 60 deg (GZ still 0.270 m): the degree-7 fit vanishes
        // beyond it, and the warning says by how much.
        let text = "name = \"t\"\n[hull]\nlpp_m = 45.0\nbreadth_m = 9.0\ndepth_m = 4.0\ndraft_m = 2.6\nblock_coefficient = 0.64\nmidship_coefficient = 0.98\ndisplacement_t = 687.0\nkg_m = 2.9\ngm_m = 0.9\n[gz]\nheel_deg = [0, 10, 20, 30, 40, 50, 60]\ngz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270]\nfit_degree = 5\n";
        let s = crate::ship::parse_str(text, "t").unwrap();
        let m = RollModel::build(&s).unwrap();
        let beyond = m.real.gz.phi_v.to_degrees() - 60.0;
        assert!(beyond > 0.0);
        let w = m
            .warnings
            .iter()
            .find(|w| w.contains("beyond the table's last point"))
            .unwrap_or_else(|| panic!("{:?}", m.warnings));
        assert!(w.contains(&format!("lies {beyond:.2} deg beyond")), "{w}");
    }
}
