//! The IMO rule book: the criterion ids of IMO 2008 IS Code Part A 2.2 (same numbers as
//! A.749(18)), their clauses, required values and reporting units.
//!
//! This is shared vocabulary at the bottom of the crate: the ship file names criteria by these
//! ids, the GZ fits build the IMO minimum ship from them and the criteria check reports them, so
//! nothing here imports anything else of capsize. See docs/method.md, "IMO minimum ship".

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

impl Criterion {
    /// The clause of IMO 2008 IS Code Part A that states it.
    pub fn clause(self) -> &'static str {
        match self {
            Criterion::Area0To30 | Criterion::Area0To40 | Criterion::Area30To40 => {
                "IS Code 2008 A 2.2.1"
            }
            Criterion::Gz30 => "IS Code 2008 A 2.2.2",
            Criterion::AngleGzMax => "IS Code 2008 A 2.2.3",
            Criterion::Gm => "IS Code 2008 A 2.2.4",
        }
    }

    /// The required minimum in SI: m rad for areas, m for GZ and GM, rad for the angle.
    pub fn required(self) -> f64 {
        match self {
            Criterion::Area0To30 => 0.055,
            Criterion::Area0To40 => 0.090,
            Criterion::Area30To40 => 0.030,
            Criterion::Gm => 0.15,
            Criterion::Gz30 => 0.20,
            Criterion::AngleGzMax => 25.0_f64.to_radians(),
        }
    }

    /// What the criterion asks, in words.
    pub fn description(self) -> &'static str {
        match self {
            Criterion::Area0To30 => "area under GZ from 0 to 30 deg",
            Criterion::Area0To40 => "area under GZ from 0 to 40 deg or the flooding angle",
            Criterion::Area30To40 => "area under GZ from 30 to 40 deg or the flooding angle",
            Criterion::Gm => "initial metacentric height GM0",
            Criterion::Gz30 => "maximum GZ at 30 deg or more",
            Criterion::AngleGzMax => "angle of maximum GZ",
        }
    }

    /// The unit of the reported values: "m rad" for areas, "m" for lengths, "deg" for the angle.
    pub fn unit(self) -> &'static str {
        match self {
            Criterion::Area0To30 | Criterion::Area0To40 | Criterion::Area30To40 => "m rad",
            Criterion::Gm | Criterion::Gz30 => "m",
            Criterion::AngleGzMax => "deg",
        }
    }

    /// An SI value in the reporting unit of [`Criterion::unit`] (only angles change).
    pub fn to_report(self, si: f64) -> f64 {
        match self {
            Criterion::AngleGzMax => si.to_degrees(),
            _ => si,
        }
    }

    /// Decimals shown in the text table: 0.1 mm rad, 1 mm, 0.1 deg.
    pub fn decimals(self) -> usize {
        match self {
            Criterion::Area0To30 | Criterion::Area0To40 | Criterion::Area30To40 => 4,
            Criterion::Gm | Criterion::Gz30 => 3,
            Criterion::AngleGzMax => 1,
        }
    }
}
