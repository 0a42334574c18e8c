//! Limiting KG: the largest centre of gravity at which a loading condition still meets a
//! requirement, found by bisection (docs/method.md section 7). Raising KG lowers GM
//! and every GZ by the same lever (GZ - dKG sin(phi)), so each requirement here is met below
//! one KG and missed above it.
//!
//! The requirements are a list of [`Requirement`] objects, each searched on its own: the six
//! criteria of IMO 2008 IS Code Part A 2.2 ([`IsCodeCriterion`]) and the survivability of the
//! method at one wave height ([`Survivability`]). Another criterion (the weather criterion of
//! A 2.3, say) is one more implementation of the trait. The work is a flat list of independent
//! cases (one requirement of one ship), so it can be split between processes.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::basin::BasinCache;
use crate::monitor::{self, Monitor};
use crate::roll::RollModel;
use crate::rulebook::Criterion;
use crate::ship::{self, Ship, file as shipfile};
use crate::stability::criteria::CriteriaReport;
use crate::stability::intact::IntactStability;
use crate::stability::weather::Rules;
use crate::study::assess;
use crate::{Error, Result, input_err};

/// Width of the final bracket, m: the limit is known to within half a millimetre.
pub const KG_TOLERANCE_M: f64 = 0.5e-3;

/// Smallest GM searched, m: KG is bracketed below KM - this.
pub const MIN_GM_M: f64 = 1e-3;

/// Whether a loading condition meets a requirement. Not serialised: outputs carry the outcome
/// of a search as [`KgLimit::status`], a plain string, and the reason in [`KgLimit::note`].
#[derive(Debug, Clone, PartialEq)]
pub enum Meets {
    /// Met.
    Yes,
    /// Not met.
    No,
    /// Cannot be evaluated at this condition, with the reason (e.g. the GZ table ends before
    /// 40 deg): no KG can make it pass.
    NotApplicable(String),
    /// Evaluated, but the model gives no verdict, with the reason (survivability where nothing
    /// excites roll: every basin is the calm one): no limit is stated.
    NoVerdict(String),
}

/// One requirement a loading condition must meet.
pub trait Requirement: Sync {
    /// Short id, e.g. `area_0_30` or `survivability_H1.50m`.
    fn id(&self) -> String;
    /// What is required, in words with units.
    fn description(&self) -> String;
    /// Evaluate the requirement on `ship` (its loading condition already set).
    fn meets(&self, ship: &Ship, monitor: &dyn Monitor) -> Result<Meets>;
}

/// One criterion of IMO 2008 IS Code Part A 2.2, read on the real ship's GZ table as `criteria`
/// reads it.
#[derive(Debug, Clone, Copy)]
pub struct IsCodeCriterion(pub Criterion);

impl IsCodeCriterion {
    /// All six criteria of A 2.2, in the order of [`Criterion::ALL`].
    pub fn all() -> Vec<IsCodeCriterion> {
        Criterion::ALL.iter().map(|&c| IsCodeCriterion(c)).collect()
    }
}

impl Requirement for IsCodeCriterion {
    fn id(&self) -> String {
        self.0.id().to_string()
    }

    fn description(&self) -> String {
        format!(
            "{}: {} >= {} {}",
            self.0.clause(),
            self.0.description(),
            self.0.to_report(self.0.required()),
            self.0.unit()
        )
    }

    fn meets(&self, ship: &Ship, _monitor: &dyn Monitor) -> Result<Meets> {
        let report = IntactStability::evaluate(ship, Rules::IsCode2008)?.is_code_2_2;
        Ok(criterion_meets(&report, self.0))
    }
}

fn criterion_meets(report: &CriteriaReport, c: Criterion) -> Meets {
    let r = report
        .results
        .iter()
        .find(|r| r.id == c.id())
        .expect("a report holds every criterion");
    match r.pass {
        Some(true) => Meets::Yes,
        Some(false) => Meets::No,
        None => Meets::NotApplicable(
            r.note
                .clone()
                .unwrap_or_else(|| "cannot be evaluated".to_string()),
        ),
    }
}

/// The weather criterion of IMO 2008 IS Code Part A 2.3 (needs the file's `[wind]`).
#[derive(Debug, Clone, Copy)]
pub struct WeatherCriterion;

impl Requirement for WeatherCriterion {
    fn id(&self) -> String {
        "weather_2_3".to_string()
    }

    fn description(&self) -> String {
        "IS Code 2008 A 2.3: severe wind and rolling (area b >= area a, steady heel limits)"
            .to_string()
    }

    fn meets(&self, ship: &Ship, _monitor: &dyn Monitor) -> Result<Meets> {
        Ok(
            match IntactStability::evaluate(ship, Rules::IsCode2008)?.weather {
                None => Meets::NotApplicable("the ship file has no `[wind]` table".to_string()),
                Some(r) if r.all_pass => Meets::Yes,
                Some(_) => Meets::No,
            },
        )
    }
}

/// The method's survivability at one wave height: mean_pct >= 100 (docs/method.md
/// section 5), with the ship file's reference, grid and integration settings.
#[derive(Debug, Clone, Copy)]
pub struct Survivability {
    /// Wave height H, m.
    pub height: f64,
}

impl Requirement for Survivability {
    fn id(&self) -> String {
        format!("survivability_H{:.2}m", self.height)
    }

    fn description(&self) -> String {
        format!(
            "mean survivability >= 100 % at wave height H = {} m",
            self.height
        )
    }

    fn meets(&self, ship: &Ship, monitor: &dyn Monitor) -> Result<Meets> {
        let mut at = ship.clone();
        at.waves.heights = vec![self.height];
        let model = match RollModel::build(&at) {
            Ok(m) => m,
            // A condition whose GZ curve cannot be fitted (it has hardly any stability left)
            // does not survive; the bracket search keeps the reason.
            Err(Error::Input(msg)) => return Ok(Meets::NotApplicable(msg)),
            Err(e) => return Err(e),
        };
        // Regular waves higher than lambda/7 break: no survivability to meet there (the period
        // may follow the natural period, so the breaking height moves with KG).
        let breaking = crate::study::limit::breaking_height(model.excitation.wave_frequency);
        if !at.waves.spectrum.is_irregular() && self.height > breaking {
            return Ok(Meets::NotApplicable(format!(
                "H = {} m is above the breaking height lambda/7 = {breaking:.2} m of regular waves of period {:.2} s: such waves do not exist",
                self.height, model.excitation.wave_period.value
            )));
        }
        // Nothing excites roll at this heading (it does not depend on KG): the basins would be
        // the calm ones, and a limit from them no verdict.
        if model.roll_unexcited() {
            return Ok(Meets::NoVerdict(
                crate::study::assessment::UNEXCITED.to_string(),
            ));
        }
        let a = assess::assess(&at, &model, &mut BasinCache::new(), monitor, None)?;
        let mean = a.survivability.rows.first().map(|r| r.mean_pct);
        Ok(match mean {
            Some(m) if m.is_finite() && m >= 100.0 => Meets::Yes,
            Some(m) if m.is_finite() => Meets::No,
            _ => Meets::NotApplicable(
                "the reference IMO minimum ship has no safe area: survivability is undefined"
                    .to_string(),
            ),
        })
    }
}

/// How a search ended, serialised as a plain snake_case string (`"limit"`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitStatus {
    /// Met at the bracket's lower end and not at its upper end: `limiting_kg_m` is the limit.
    Limit,
    /// Still met at GM = [`MIN_GM_M`]: the requirement does not limit KG.
    MetUpToKm,
    /// Not met at any KG searched (down to KG = 0): no limit.
    NotMet,
    /// Cannot be evaluated at the file's condition (e.g. the GZ table ends before 40 deg and
    /// no flooding angle caps the area): no limit, the reason is in `note`.
    NotApplicable,
    /// Evaluated, but the model gives no verdict (survivability where nothing excites roll):
    /// no limit, the reason is in `note`.
    NoVerdict,
}

/// The result of one search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KgLimit {
    /// Requirement id.
    pub requirement: String,
    /// What it requires.
    pub description: String,
    /// How the search ended.
    pub status: LimitStatus,
    /// Largest KG found to meet it, m (within [`KG_TOLERANCE_M`]); `None` with `note` when none,
    /// also when it is met up to KM - [`MIN_GM_M`] (`met_up_to_km`: it does not limit KG).
    #[serde(rename = "limiting_kg_m")]
    pub limiting_kg: Option<f64>,
    /// GM at that KG, m.
    #[serde(rename = "gm_at_limit_m")]
    pub gm_at_limit: Option<f64>,
    /// True when the requirement is still met at GM = [`MIN_GM_M`]: it does not limit KG.
    pub met_up_to_km: bool,
    /// Conditions evaluated.
    pub evaluations: usize,
    /// Why there is no limit, or what bounded the search.
    pub note: Option<String>,
}

/// A ship file as a raw table, ready to be set to any KG.
pub struct Condition {
    table: toml::Table,
    origin: String,
    /// KG of the file, m.
    pub kg: f64,
    /// KM = KG + GM of the file, m.
    pub km: f64,
}

impl fmt::Debug for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Condition")
            .field("origin", &self.origin)
            .field("kg", &self.kg)
            .field("km", &self.km)
            .finish()
    }
}

impl Condition {
    /// From a raw ship-file table (with any overrides applied); validates it once.
    pub fn new(table: toml::Table, origin: &str) -> Result<Condition> {
        let ship = ship::from_table(table.clone(), origin)?;
        Ok(Condition {
            table,
            origin: origin.to_string(),
            kg: ship.hull.kg,
            km: ship.hull.kg + ship.hull.gm,
        })
    }

    /// The validated ship at centre of gravity `kg` (m): GM and GZ move with it.
    pub fn at(&self, kg: f64) -> Result<Ship> {
        let mut t = self.table.clone();
        shipfile::set_key(&mut t, "hull.kg_m", kg)?;
        ship::from_table(t, &self.origin)
    }
}

/// Estimated cost of searching one condition, to balance shards: per requirement, an upper
/// bound of the conditions the bisection evaluates (the two ends, then halvings of KM - KG
/// down to [`KG_TOLERANCE_M`]); a criterion costs one unit per evaluation, the survivability
/// requirement (`survivability`) two basins of the ship's grid cells x RK4 steps.
pub fn cost(cond: &Condition, ship: &Ship, requirements: usize, survivability: bool) -> u128 {
    let width = (cond.km - MIN_GM_M - cond.kg).abs().max(KG_TOLERANCE_M);
    let evaluations = 2 + (width / KG_TOLERANCE_M).log2().ceil().max(0.0) as u128;
    let steps = (ship.basin.duration / ship.basin.time_step).ceil().max(1.0) as u128;
    let cells = ship.basin.grid[0] as u128 * ship.basin.grid[1] as u128;
    let basins = if survivability { 2 * cells * steps } else { 0 };
    evaluations * (requirements as u128 + basins)
}

/// Largest KG at which `req` is met, by bisection to [`KG_TOLERANCE_M`] between a KG that meets
/// it and one that does not. The search starts at the file's KG; it goes down (in steps that
/// double from 0.1 m) when the file's condition does not meet the requirement, and its upper end
/// is KM - [`MIN_GM_M`].
pub fn limiting_kg(
    cond: &Condition,
    req: &dyn Requirement,
    monitor: &dyn Monitor,
) -> Result<KgLimit> {
    let mut evaluations = 0usize;
    let mut last_reason: Option<String> = None;
    let mut eval = |kg: f64| -> Result<Meets> {
        monitor::check(monitor)?;
        evaluations += 1;
        let m = req.meets(&cond.at(kg)?, monitor)?;
        if let Meets::NotApplicable(r) = &m {
            last_reason = Some(format!("at KG = {kg:.4} m: {r}"));
        }
        Ok(m)
    };
    let hi_end = cond.km - MIN_GM_M;
    let result =
        |status: LimitStatus, limit: Option<f64>, evaluations: usize, note: Option<String>| {
            KgLimit {
                requirement: req.id(),
                description: req.description(),
                status,
                limiting_kg: limit,
                gm_at_limit: limit.map(|kg| cond.km - kg),
                met_up_to_km: status == LimitStatus::MetUpToKm,
                evaluations,
                note,
            }
        };
    if hi_end <= 0.0 || hi_end.is_nan() {
        return Err(input_err!(
            "{}: KM = KG + GM = {:.4} m leaves no KG to search",
            cond.origin,
            cond.km
        ));
    }
    let start = cond.kg.min(hi_end);
    // A verdict withheld at any KG evaluated ends the search without a limit.
    let no_verdict = |kg: f64, why: String, n: usize| {
        let at = if kg == start {
            String::new()
        } else {
            format!(" (at KG = {kg:.4} m)")
        };
        result(LimitStatus::NoVerdict, None, n, Some(format!("{why}{at}")))
    };
    let (mut lo, mut hi) = match eval(start)? {
        Meets::NoVerdict(why) => return Ok(no_verdict(start, why, evaluations)),
        Meets::Yes => {
            let top = eval(hi_end)?;
            if let Meets::NoVerdict(why) = top {
                return Ok(no_verdict(hi_end, why, evaluations));
            }
            if top == Meets::Yes {
                let n = evaluations;
                // Met up to the end of the search: no limit (null in JSON, not KM - 1 mm).
                return Ok(result(
                    LimitStatus::MetUpToKm,
                    None,
                    n,
                    Some(format!(
                        "still met at GM = {MIN_GM_M} m (KG = KM - {MIN_GM_M} m): this requirement does not limit KG"
                    )),
                ));
            }
            (start, hi_end)
        }
        Meets::NotApplicable(reason) if req.id().starts_with("survivability") => {
            // The model at the file's KG cannot be built: nothing to bracket from.
            return Err(input_err!("{}: {reason}", cond.origin));
        }
        Meets::NotApplicable(reason) => {
            let n = evaluations;
            return Ok(result(LimitStatus::NotApplicable, None, n, Some(reason)));
        }
        Meets::No => {
            let mut step = 0.1;
            let mut kg = start - step;
            loop {
                if kg <= 0.0 {
                    let n = evaluations;
                    return Ok(result(
                        LimitStatus::NotMet,
                        None,
                        n,
                        Some(format!(
                            "not met at any KG searched down to {:.3} m",
                            (kg + step).max(0.0)
                        )),
                    ));
                }
                match eval(kg)? {
                    Meets::Yes => break (kg, kg + step),
                    Meets::NoVerdict(why) => return Ok(no_verdict(kg, why, evaluations)),
                    _ => {}
                }
                step *= 2.0;
                kg -= step;
            }
        }
    };
    while hi - lo > KG_TOLERANCE_M {
        let mid = 0.5 * (lo + hi);
        match eval(mid)? {
            Meets::Yes => lo = mid,
            Meets::NoVerdict(why) => return Ok(no_verdict(mid, why, evaluations)),
            _ => hi = mid,
        }
    }
    let n = evaluations;
    Ok(result(LimitStatus::Limit, Some(lo), n, last_reason))
}

/// The limits of every requirement and which one governs (the lowest limiting KG).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KgLimits {
    /// One search per requirement, in the order given.
    pub limits: Vec<KgLimit>,
    /// The requirement with the lowest limiting KG, if any has one (`None` with `no_verdict`).
    pub governing: Option<String>,
    /// Its limiting KG, m.
    #[serde(rename = "limiting_kg_m")]
    pub limiting_kg: Option<f64>,
    /// Why there is no limiting KG of the set: a requirement has no verdict (its id and the
    /// reason); absent when every requirement has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_verdict: Option<String>,
}

/// Search every requirement (each an independent case) and name the one that governs.
/// A requirement with no limit at all (not met at any KG, or not applicable) governs with no
/// KG: the condition cannot meet the set.
pub fn limiting_kgs(
    cond: &Condition,
    requirements: &[&dyn Requirement],
    monitor: &dyn Monitor,
) -> Result<KgLimits> {
    let limits = requirements
        .iter()
        .map(|r| limiting_kg(cond, *r, monitor))
        .collect::<Result<Vec<_>>>()?;
    Ok(governing(limits))
}

/// Combine independent searches: the lowest limit governs; a requirement that cannot be met
/// at all governs with no KG. A requirement without a verdict leaves the set without one: no
/// requirement governs and no KG is the limit (`no_verdict` says why).
pub fn governing(limits: Vec<KgLimit>) -> KgLimits {
    if let Some(l) = limits.iter().find(|l| l.status == LimitStatus::NoVerdict) {
        let why = format!(
            "`{}` has no verdict: {}",
            l.requirement,
            l.note.as_deref().unwrap_or("no reason recorded")
        );
        return KgLimits {
            limits,
            governing: None,
            limiting_kg: None,
            no_verdict: Some(why),
        };
    }
    // A requirement met at no KG decides the set (it fails at every KG) before one that
    // cannot be evaluated (which alone would leave the set without a verdict).
    let unmet = limits
        .iter()
        .find(|l| l.status == LimitStatus::NotMet)
        .or_else(|| {
            limits
                .iter()
                .find(|l| l.limiting_kg.is_none() && !l.met_up_to_km)
        });
    let (governing, limiting_kg) = match unmet {
        Some(l) => (Some(l.requirement.clone()), None),
        None => limits
            .iter()
            .filter(|l| !l.met_up_to_km)
            .min_by(|a, b| {
                let kg = |l: &KgLimit| l.limiting_kg.unwrap_or(f64::INFINITY);
                kg(a).total_cmp(&kg(b))
            })
            .map_or((None, None), |l| {
                (Some(l.requirement.clone()), l.limiting_kg)
            }),
    };
    KgLimits {
        limits,
        governing,
        limiting_kg,
        no_verdict: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limit(id: &str, status: LimitStatus, kg: Option<f64>) -> KgLimit {
        KgLimit {
            requirement: id.into(),
            description: String::new(),
            status,
            limiting_kg: kg,
            gm_at_limit: None,
            met_up_to_km: status == LimitStatus::MetUpToKm,
            evaluations: 1,
            note: None,
        }
    }

    #[test]
    fn a_requirement_met_at_no_kg_governs_before_one_not_evaluated() {
        // A table ending at 35 deg (area_0_40 not applicable) whose gz_30 is met at no KG: the
        // set fails at every KG, whatever the order of the requirements; it governed by order
        // before, as "cannot be evaluated", which reads as no verdict.
        let set = governing(vec![
            limit("area_0_30", LimitStatus::Limit, Some(3.2)),
            limit("area_0_40", LimitStatus::NotApplicable, None),
            limit("gz_30", LimitStatus::NotMet, None),
        ]);
        assert_eq!(set.governing.as_deref(), Some("gz_30"));
        assert_eq!(set.limiting_kg, None);
        // Without a requirement met at no KG, the one not evaluated governs with no KG.
        let set = governing(vec![
            limit("area_0_30", LimitStatus::Limit, Some(3.2)),
            limit("area_0_40", LimitStatus::NotApplicable, None),
        ]);
        assert_eq!(set.governing.as_deref(), Some("area_0_40"));
        assert_eq!(set.limiting_kg, None);
        // Limits alone: the lowest.
        let set = governing(vec![
            limit("area_0_30", LimitStatus::Limit, Some(3.2)),
            limit("gm", LimitStatus::Limit, Some(3.1)),
            limit("gz_30", LimitStatus::MetUpToKm, None),
        ]);
        assert_eq!(
            (set.governing.as_deref(), set.limiting_kg),
            (Some("gm"), Some(3.1))
        );
    }
}
