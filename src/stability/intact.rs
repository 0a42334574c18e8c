//! The intact-stability verdict of one loading condition: IMO 2008 IS Code Part A 2.2 and the
//! weather criterion (2.3, or its SGISC dead-ship Level 1 variant). `criteria`, `assess`,
//! `kg-limit` and the report all take a condition's criteria from [`IntactStability::evaluate`],
//! so they cannot disagree about which criteria a condition meets.

use serde::Serialize;

use crate::Result;
use crate::ship::Ship;
use crate::stability::criteria::{self, CriteriaReport};
use crate::stability::weather::{self, Rules, WeatherReport};

/// Said when the ship file has no `[wind]`.
pub const NO_WIND: &str = "not evaluated: the ship file has no `[wind]` table (`wind.lateral_area_m2` and `wind.lever_m` or `wind.centroid_height_m`)";

/// Every intact-stability criterion of one loading condition.
#[derive(Debug, Clone, Serialize)]
pub struct IntactStability {
    /// IS Code 2.2 (areas, GZ at 30 deg, angle of maximum GZ, GM).
    pub is_code_2_2: CriteriaReport,
    /// The weather criterion under `rules`, `None` without `[wind]`.
    pub weather: Option<WeatherReport>,
    /// Which steepness table the weather criterion used.
    #[serde(skip)]
    pub rules: Rules,
}

impl IntactStability {
    /// The criteria of `ship` at its own loading condition (KG, displacement, free surface).
    pub fn evaluate(ship: &Ship, rules: Rules) -> Result<IntactStability> {
        Ok(IntactStability {
            is_code_2_2: criteria::check_ship(ship)?,
            weather: weather::check(ship, rules)?,
            rules,
        })
    }

    /// One line per rule set that is not met (FAIL or not evaluable); empty when every criterion
    /// that the file allows to evaluate passes. A missing `[wind]` is not a failure: the weather
    /// criterion is then reported as not evaluated, never as passed.
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        if !self.is_code_2_2.all_pass {
            out.push(self.is_code_2_2.verdict());
        }
        if let Some(w) = self.weather.as_ref().filter(|w| !w.all_pass) {
            out.push(w.verdict());
        }
        out
    }

    /// The weather criterion's line for a summary: `PASS (b/a = ..., phi0 = ... deg)`, `FAIL
    /// (...)` or why it was not evaluated.
    pub fn weather_line(&self) -> String {
        match &self.weather {
            Some(w) => format!(
                "{} (b/a = {}, phi0 = {} deg)",
                if w.all_pass { "PASS" } else { "FAIL" },
                w.ratio_b_a.map_or("-".into(), |r| format!("{r:.3}")),
                w.phi0_deg.map_or("-".into(), |p| format!("{p:.2}"))
            ),
            None => NO_WIND.to_string(),
        }
    }
}

impl IntactStability {
    /// The condition's verdict in one line: `IS Code 2.2 PASS; weather criterion (2.3) FAIL`,
    /// with `warnings` (the ship file's plausibility warnings) beside it.
    pub fn overall_line(&self, warnings: &[String]) -> String {
        let word = |pass: bool| if pass { "PASS" } else { "FAIL" };
        let weather = match &self.weather {
            Some(w) => format!("{}: {}", self.rules.title(), word(w.all_pass)),
            None => format!("{}: not evaluated (no `[wind]`)", self.rules.title()),
        };
        with_warnings(
            format!(
                "IMO 2008 IS Code Part A 2.2: {}; {weather}",
                word(self.is_code_2_2.all_pass)
            ),
            warnings,
        )
    }
}

/// `verdict`, then `, with N warnings: w1; w2` when there are any: a verdict is never printed
/// apart from what casts doubt on it.
pub fn with_warnings(verdict: String, warnings: &[String]) -> String {
    match warnings.len() {
        0 => verdict,
        1 => format!("{verdict}, with 1 warning: {}", warnings[0]),
        n => format!("{verdict}, with {n} warnings: {}", warnings.join("; ")),
    }
}
