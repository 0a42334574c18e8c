//! IMO 2008 IS Code Part A 2.2 (same numbers as A.749(18)): the criterion ids, their required
//! values, and the check of a real ship's GZ table (method.md 2.2 and 2.3).
//!
//! OWNER NOTE (skeleton): the signatures below are the contract; bodies to be implemented.

use serde::{Deserialize, Serialize};

/// One criterion of IMO 2008 IS Code Part A 2.2, by its capsize id.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Criterion {
    /// `area_0_30`: area under GZ 0-30 deg >= 0.055 m rad.
    #[serde(rename = "area_0_30")]
    Area0To30,
    /// `area_0_40`: area under GZ 0-40 deg (or flooding) >= 0.090 m rad.
    #[serde(rename = "area_0_40")]
    Area0To40,
    /// `area_30_40`: area under GZ 30-40 deg (or flooding) >= 0.030 m rad.
    #[serde(rename = "area_30_40")]
    Area30To40,
    /// `gm`: GM0 >= 0.15 m.
    #[serde(rename = "gm")]
    Gm,
    /// `gz_30`: GZ >= 0.20 m at 30 deg or more.
    #[serde(rename = "gz_30")]
    Gz30,
    /// `angle_gz_max`: maximum GZ at >= 25 deg.
    #[serde(rename = "angle_gz_max")]
    AngleGzMax,
}

impl Criterion {
    /// All six, in the order of the code.
    pub const ALL: [Criterion; 6] = [
        Criterion::Area0To30,
        Criterion::Area0To40,
        Criterion::Area30To40,
        Criterion::Gm,
        Criterion::Gz30,
        Criterion::AngleGzMax,
    ];

    /// The id used in ship files and outputs.
    pub fn id(self) -> &'static str {
        match self {
            Criterion::Area0To30 => "area_0_30",
            Criterion::Area0To40 => "area_0_40",
            Criterion::Area30To40 => "area_30_40",
            Criterion::Gm => "gm",
            Criterion::Gz30 => "gz_30",
            Criterion::AngleGzMax => "angle_gz_max",
        }
    }

    /// Parse an id; `None` if unknown.
    pub fn from_id(id: &str) -> Option<Criterion> {
        Criterion::ALL.into_iter().find(|c| c.id() == id)
    }
}

use crate::gz::GzCurve;
use crate::ship::GzInput;

/// stub
#[derive(Debug, Clone, Serialize)]
pub struct CriterionResult {
    /// pass
    pub pass: Option<bool>,
}
/// stub
#[derive(Debug, Clone, Serialize)]
pub struct CriteriaReport {
    /// results
    pub results: Vec<CriterionResult>,
    /// all
    pub all_pass: bool,
}
impl CriteriaReport {
    /// stub
    pub fn to_table(&self) -> String {
        unimplemented!("skeleton")
    }
    /// stub
    pub fn to_csv(&self) -> String {
        unimplemented!("skeleton")
    }
}
/// stub
pub fn check(_gz: &GzInput, _curve: &GzCurve, _gm: f64, _flooding: Option<f64>) -> CriteriaReport {
    unimplemented!("skeleton")
}
