//! Sweep studies: survivability for every combination of values of one or more numeric ship-file
//! keys (the paper's bilge keel study, Fig. 17). Each combination is a case; cases are
//! independent, so a sweep can be split into shards ([`super::shard`]) and merged exactly.
//!
//! Basins are shared through one cache keyed by their exact inputs, so whatever does not change
//! between cases (an IMO calm basin whose damping and inertia stay the same) is computed once per
//! process. What the outputs say about reuse is counted from those keys over the whole study, so
//! it does not depend on how the study was split.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::assess;
use super::shard::{self, Exact};
use super::survival::SurvivabilityRow;
use crate::Result;
use crate::basin::BasinCache;
use crate::monitor::Monitor;
use crate::roll::RollModel;
use crate::ship::{Reference, Ship};

/// One swept key and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepAxis {
    /// Dotted ship-file key.
    pub key: String,
    /// Values in the order given.
    pub values: Vec<f64>,
}

/// Every combination of the axes' values (the first axis varies slowest).
pub fn cartesian(axes: &[SweepAxis]) -> Vec<Vec<f64>> {
    axes.iter().fold(vec![Vec::new()], |cases, axis| {
        cases
            .iter()
            .flat_map(|prefix| {
                axis.values.iter().map(move |&v| {
                    let mut c = prefix.clone();
                    c.push(v);
                    c
                })
            })
            .collect()
    })
}

/// `key=value` of every axis, the case's name in tables and messages.
pub fn case_label(axes: &[SweepAxis], case: &[f64]) -> String {
    axes.iter()
        .zip(case)
        .map(|(a, v)| format!("{}={v}", a.key))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The definition of a sweep, recorded by every shard and compared by a merge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepStudy {
    /// The swept keys and their values.
    pub axes: Vec<SweepAxis>,
    /// Command-line overrides applied to every case (flag -> value as given).
    pub overrides: BTreeMap<String, String>,
    /// Name of the first case's ship (the title of the picture).
    pub ship_name: String,
    /// Survivability reference of the first case.
    pub reference: Reference,
    /// Bisection tolerance of the limit search past the configured heights, m (`None`: no
    /// search, `--no-search`).
    pub height_tolerance_m: Option<f64>,
}

/// One validated case, ready to compute.
pub struct Case {
    /// The value of each axis.
    pub values: Vec<f64>,
    /// [`case_label`].
    pub label: String,
    /// The ship with the case's values set.
    pub ship: Ship,
    /// Its roll model.
    pub model: RollModel,
}

/// Estimated cost of a case, to balance shards: basin requests x grid cells x RK4 steps (the
/// work of the basins it asks for, before the cache removes any).
pub fn cost(ship: &Ship) -> u128 {
    let steps = (ship.basin.duration / ship.basin.time_step).ceil().max(1.0) as u128;
    let cells = ship.basin.grid[0] as u128 * ship.basin.grid[1] as u128;
    assess::basin_requests(ship) as u128 * cells * steps
}

/// SHA-256 of the study definition and every case's validated ship, as the program resolved
/// them (SI units, defaults filled in): equal hashes mean the same computation.
pub fn inputs_sha256(study: &SweepStudy, cases: &[Case]) -> String {
    let ships: Vec<&Ship> = cases.iter().map(|c| &c.ship).collect();
    let text =
        serde_json::to_string(&(crate::VERSION, study, ships)).expect("validated inputs serialise");
    shard::sha256_hex(text.as_bytes())
}

/// One basin of a case, as the summary lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseBasin {
    /// Wave height, m.
    pub wave_height_m: f64,
    /// "real" or "imo".
    pub ship: String,
    /// Safe cells.
    pub safe_cells: usize,
    /// All cells.
    pub cells: usize,
    /// Safe area, rad^2/s.
    pub safe_area_rad2_s: f64,
    /// RK4 point-steps integrated (the work, independent of the machine).
    pub point_steps: u64,
    /// The RK4 step used, s.
    pub dt_s: f64,
    /// SHA-256 of the basin's exact inputs (its cache key).
    pub key_sha256: String,
}

/// Everything the sweep's outputs need of one case.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseResult {
    /// The value of each axis.
    pub values: Vec<f64>,
    /// [`case_label`].
    pub label: String,
    /// Survivability rows, values in the order of [`super::survival::COLUMNS`] (NaN where the
    /// reference basin is empty).
    pub rows: Vec<Vec<Exact>>,
    /// Limiting wave height (mean survivability < 100 %), m.
    pub limiting_wave_height_m: Option<f64>,
    /// Height of zero survivability, m.
    pub zero_survivability_height_m: Option<f64>,
    /// The verdict in words.
    pub verdict: String,
    /// Why the case has no survivability verdict (then `limiting_wave_height_m` and
    /// `zero_survivability_height_m` are `None`): nothing excites roll at its heading
    /// ([`crate::roll::RollModel::roll_unexcited`]); `None` when the verdict stands.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_verdict: Option<String>,
    /// Whether every IS Code 2.2 criterion passes.
    pub criteria_pass: bool,
    /// Linear damping B1, N m s/rad.
    pub b1: f64,
    /// Quadratic damping B2, N m s^2/rad^2.
    pub b2: f64,
    /// Cubic damping B3, N m s^3/rad^3 (0 unless the Ikeda fit or the ship file gives one).
    #[serde(default)]
    pub b3: f64,
    /// Largest error (%) of the damping against simplified Ikeda over 5 deg to 0.8 phi_v
    /// (`None` when no coefficient comes from Ikeda).
    #[serde(default)]
    pub fit_max_error_pct: Option<f64>,
    /// Natural roll frequency of the real ship, rad/s.
    pub omega_n: f64,
    /// Model and assessment warnings.
    pub warnings: Vec<String>,
    /// The wave period of the case, s (the natural roll period of the case's real ship when
    /// the file sets no `waves.period_s`).
    #[serde(default)]
    pub wave_period_s: f64,
    /// The file sets no `waves.period_s`: the period follows the case's natural period.
    #[serde(default)]
    pub period_follows_natural: bool,
    /// The wave number the case's wave slopes are measured with, rad/m (k of the regular wave,
    /// k_p of an irregular sea; docs/method.md 3.3).
    #[serde(default)]
    pub wave_number_rad_m: f64,
    /// What the limit search found (`None` with `--no-search`).
    pub search: Option<CaseSearch>,
    /// Every basin request of the case, in order.
    pub basins: Vec<CaseBasin>,
}

/// The limit search of one case (the columns `search_*` and `breaking_height_m` of
/// `sweep_limits.csv`; the fields of `limit_search` in the summary of `assess`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSearch {
    /// Highest height below the limit where mean >= 100 % was computed, m.
    pub lower_m: Option<f64>,
    /// Lowest height where mean < 100 % was computed, m (`None`: survives every non-breaking
    /// wave of the period).
    pub upper_m: Option<f64>,
    /// Bisection tolerance, m.
    pub tolerance_m: f64,
    /// Basins the search computed beyond those of the configured heights.
    pub basins: usize,
    /// Breaking height of regular waves of the case's period (lambda/7), m: the scan's ceiling.
    pub breaking_height_m: f64,
    /// Heights above the limit where mean is back at >= 100 % (not monotone in H), m.
    pub recoveries_m: Vec<f64>,
    /// No crossing, and survivability undefined from this height (an empty reference basin), m.
    #[serde(default)]
    pub undefined_from_m: Option<f64>,
    /// How far the limit can move with the grid, m (`limit_uncertainty_m` of `assess`).
    #[serde(default)]
    pub limit_uncertainty_m: Option<f64>,
}

impl From<&assess::LimitSearch> for CaseSearch {
    fn from(s: &assess::LimitSearch) -> Self {
        CaseSearch {
            lower_m: s.lower_m,
            upper_m: s.upper_m,
            tolerance_m: s.tolerance_m,
            basins: s.basins,
            breaking_height_m: s.breaking_height_m,
            recoveries_m: s.recoveries_m.clone(),
            undefined_from_m: s.undefined_from_m,
            limit_uncertainty_m: s.limit_uncertainty_m,
        }
    }
}

impl CaseResult {
    /// The survivability rows. A partial result whose rows do not have the columns of this
    /// version is refused when merged (the version check), so the width always matches.
    pub fn survivability_rows(&self) -> Result<Vec<SurvivabilityRow>> {
        self.rows
            .iter()
            .map(|r| {
                let v: Vec<f64> = r.iter().map(|x| x.0).collect();
                let v: [f64; 9] = v.try_into().map_err(|v: Vec<f64>| {
                    crate::input_err!(
                        "case {}: a survivability row has {} values, not {}",
                        self.label,
                        v.len(),
                        super::survival::COLUMNS.len()
                    )
                })?;
                Ok(SurvivabilityRow::from_values(v))
            })
            .collect()
    }
}

/// Assess every case, with the limit search of `study` (if any); the results in case order.
///
/// The cases are independent, so they run in parallel (each case's basins are themselves
/// computed in parallel, and side by side the cases also spread the serial part of each basin
/// over the cores). The first case runs alone and leaves in `cache` what many cases share (the
/// IMO minimum ship's calm basin); the others work on forks of it. Nothing of a result depends
/// on which basins a cache already held (the search counts the basins it asked for itself), so
/// the results are those of one case after the other, bit for bit, for any thread count, and
/// so are the counts of `cache` ([`BasinCache::join`]); the study's own counts come from the
/// basin keys.
pub fn compute(
    study: &SweepStudy,
    cases: &[Case],
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
) -> Result<Vec<CaseResult>> {
    let search = study
        .height_tolerance_m
        .map(|tolerance| assess::SearchSettings { tolerance });
    cache.map_forked(cases, |case, c| case_result(case, c, monitor, search))
}

/// One case assessed, as the sweep's outputs need it.
fn case_result(
    case: &Case,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    search: Option<assess::SearchSettings>,
) -> Result<CaseResult> {
    monitor.message(&case.label);
    let a = assess::assess(&case.ship, &case.model, cache, monitor, search)?;
    let s = &a.survivability;
    Ok(CaseResult {
        values: case.values.clone(),
        label: case.label.clone(),
        rows: s
            .rows
            .iter()
            .map(|r| r.values().into_iter().map(Exact).collect())
            .collect(),
        limiting_wave_height_m: s.limiting_height,
        zero_survivability_height_m: s.zero_height,
        verdict: s.verdict.clone(),
        no_verdict: case
            .model
            .roll_unexcited()
            .then(|| super::assessment::UNEXCITED.to_string()),
        criteria_pass: case.model.criteria.all_pass,
        b1: case.model.damping.b1.value,
        b2: case.model.damping.b2.value,
        b3: case.model.damping.b3.value,
        fit_max_error_pct: case.model.damping.fit_max_error_pct,
        omega_n: case.model.real.omega_n,
        wave_period_s: case.model.excitation.wave_period.value,
        period_follows_natural: case.ship.waves.period.is_none(),
        wave_number_rad_m: assess::slope_wave_number(&a, &case.model),
        search: a.search.as_ref().map(CaseSearch::from),
        warnings: case
            .model
            .warnings
            .iter()
            .chain(&a.warnings)
            .cloned()
            .collect(),
        basins: a
            .records
            .iter()
            .map(|r| CaseBasin {
                wave_height_m: r.wave_height_m,
                ship: r.ship.to_string(),
                safe_cells: r.safe_cells,
                cells: r.cells,
                safe_area_rad2_s: r.safe_area,
                point_steps: r.point_steps,
                dt_s: r.dt_s,
                key_sha256: shard::sha256_hex(r.key.as_bytes()),
            })
            .collect(),
    })
}

/// Which basin requests of the whole study, in case order, one cache would have answered from
/// earlier ones: per case, per request, `true` when reused. The count of `false` is the number of
/// distinct basins, what an unsharded run computes.
pub fn reuse(results: &[CaseResult]) -> Vec<Vec<bool>> {
    shard::reuse(
        results
            .iter()
            .map(|c| c.basins.iter().map(|b| b.key_sha256.as_str())),
    )
}

/// (distinct basins, reused requests) of a [`reuse`] table.
pub use shard::reuse_counts;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_multiply_first_slowest() {
        let a = SweepAxis {
            key: "a".into(),
            values: vec![0.0, 0.02, 0.04],
        };
        let b = SweepAxis {
            key: "b".into(),
            values: vec![2.5, 2.6, 2.7],
        };
        let cases = cartesian(&[a.clone(), b.clone()]);
        // 3 x 3 combinations, first axis slowest.
        assert_eq!(cases.len(), 9);
        assert_eq!(cases[1], vec![0.0, 2.6]);
        assert_eq!(case_label(&[a, b], &cases[5]), "a=0.02 b=2.7");
    }

    #[test]
    fn reuse_counts_each_key_once_in_case_order() {
        let basin = |k: &str| CaseBasin {
            wave_height_m: 0.0,
            ship: "imo".into(),
            safe_cells: 1,
            cells: 4,
            safe_area_rad2_s: 0.5,
            point_steps: 10,
            dt_s: 0.05,
            key_sha256: k.into(),
        };
        let case = |keys: &[&str]| CaseResult {
            values: vec![],
            label: String::new(),
            rows: vec![],
            limiting_wave_height_m: None,
            zero_survivability_height_m: None,
            verdict: String::new(),
            no_verdict: None,
            criteria_pass: true,
            b1: 0.0,
            b2: 0.0,
            b3: 0.0,
            fit_max_error_pct: None,
            omega_n: 1.0,
            wave_period_s: 6.0,
            period_follows_natural: false,
            wave_number_rad_m: 0.1,
            search: None,
            warnings: vec![],
            basins: keys.iter().map(|k| basin(k)).collect(),
        };
        // The IMO calm basin "i" is shared by both cases; "a" repeats within the first.
        let r = reuse(&[case(&["i", "a", "a"]), case(&["i", "b"])]);
        assert_eq!(r, vec![vec![false, false, true], vec![true, false]]);
        assert_eq!(reuse_counts(&r), (3, 2));
    }

    /// A softening cubic ship GZ = c1 phi - 0.5 phi^3 on the 45 m coaster's hull, small grid.
    fn cubic_case(c1: f64) -> Case {
        let text = format!(
            r#"
name = "cubic {c1}"
[hull]
lpp_m = 45.0
breadth_m = 9.0
depth_m = 4.0
draft_m = 2.6
block_coefficient = 0.64
midship_coefficient = 0.98
displacement_t = 687.0
kg_m = 2.9
gm_m = {c1}
[gz]
polynomial = [{c1}, -0.5]
[waves]
heights_m = [0.0, 2.0, 4.0]
[basin]
grid = [16, 16]
roll_range_rad = [-2.0, 2.0]
rate_range_rad_s = [-2.0, 2.0]
duration_s = 150.0
time_step_s = 0.05
"#
        );
        let ship = crate::ship::parse_str(&text, "cubic.toml").expect("valid test ship");
        let model = RollModel::build(&ship).expect("model");
        Case {
            values: vec![c1],
            label: format!("c1={c1}"),
            ship,
            model,
        }
    }

    #[test]
    fn cases_in_parallel_give_the_serial_results_for_any_thread_count() {
        // The reference is one case after the other on one cache. The last two cases are the
        // same ship, so a serial run answers the third entirely from the cache while the
        // parallel run computes it on its own fork: the results (compared through their exact
        // JSON) must not show it, the search's basin count included.
        use crate::monitor::Silent;
        let cases: Vec<Case> = [0.9, 0.7, 0.7].into_iter().map(cubic_case).collect();
        let study = SweepStudy {
            axes: vec![SweepAxis {
                key: "gz.c1".into(),
                values: vec![0.9, 0.7, 0.7],
            }],
            overrides: BTreeMap::new(),
            ship_name: "cubic".into(),
            reference: Reference::Calm,
            height_tolerance_m: Some(0.05),
        };
        let search = Some(assess::SearchSettings { tolerance: 0.05 });
        let mut serial = BasinCache::new();
        let expected: Vec<String> = cases
            .iter()
            .map(|c| {
                let r = case_result(c, &mut serial, &Silent, search).unwrap();
                serde_json::to_string(&r).unwrap()
            })
            .collect();
        assert_eq!(expected[1], expected[2], "the same ship twice");
        let counted = reuse_counts(&reuse(
            &cases
                .iter()
                .map(|c| case_result(c, &mut BasinCache::new(), &Silent, search).unwrap())
                .collect::<Vec<_>>(),
        ));
        assert_eq!(counted, (serial.computed(), serial.reused));
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut cache = BasinCache::new();
            let got: Vec<String> = pool
                .install(|| compute(&study, &cases, &mut cache, &Silent))
                .unwrap()
                .iter()
                .map(|r| serde_json::to_string(r).unwrap())
                .collect();
            assert_eq!(got, expected, "{threads} threads");
            // Every request counted as a serial run counts it: the duplicate case computed on
            // its fork too, but taken back as reused (`BasinCache::join`).
            assert_eq!(
                (cache.computed(), cache.reused),
                (serial.computed(), serial.reused),
                "{threads} threads"
            );
        }
    }
}
