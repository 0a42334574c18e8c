//! The `[gz]` table, validated: the righting-lever curve as a table or polynomial coefficients.

use super::*;

/// The righting lever as the file gives it. Serialised without a Rust enum tag: a `source`
/// string (`"table"` or `"polynomial"`) beside the fields of that source.
#[derive(Debug, Clone)]
pub enum GzInput {
    /// A table to be fitted by an odd polynomial of `fit_degree`.
    Table {
        /// Heel angles, rad, strictly increasing, starting at or above 0 (`heel_rad`).
        heel: Vec<f64>,
        /// Righting levers, m (`gz_m`).
        gz: Vec<f64>,
        /// Odd degree of the fit (default 5).
        fit_degree: usize,
        /// The ship-file table it came from, for the keys its fit's messages name (not
        /// serialised).
        from: TableSource,
    },
    /// Odd coefficients c1, c3, c5, ... (GZ in m, heel in rad; `coefficients`).
    Polynomial(Vec<f64>),
}

/// The ship-file table a GZ table came from: `[gz]` as given, or computed from `[cross_curves]`
/// or from the hull (`[geometry]`). Messages about the fit name the keys the user can change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableSource {
    /// `gz.heel_deg` and `gz.gz_m`.
    Gz,
    /// KN of `[cross_curves]` at the loading condition.
    CrossCurves,
    /// KN computed from the offsets table (`[geometry]`) at the loading condition.
    Geometry,
}

impl TableSource {
    /// The key of the fit's degree: `gz.fit_degree`, `cross_curves.fit_degree` or
    /// `geometry.fit_degree`.
    pub fn fit_degree_key(self) -> &'static str {
        match self {
            TableSource::Gz => "gz.fit_degree",
            TableSource::CrossCurves => "cross_curves.fit_degree",
            TableSource::Geometry => "geometry.fit_degree",
        }
    }

    /// The keys that extend the table, quoted: "`gz.heel_deg`/`gz.gz_m`",
    /// "`cross_curves.heel_deg`/`cross_curves.kn_m`" or "`geometry.heel_deg`" (the hull gives GZ
    /// at any heel asked for).
    pub fn table_keys(self) -> &'static str {
        match self {
            TableSource::Gz => "`gz.heel_deg`/`gz.gz_m`",
            TableSource::CrossCurves => "`cross_curves.heel_deg`/`cross_curves.kn_m`",
            TableSource::Geometry => "`geometry.heel_deg`",
        }
    }
}

impl Serialize for GzInput {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        match self {
            GzInput::Table {
                heel,
                gz,
                fit_degree,
                from: _,
            } => {
                let mut m = s.serialize_struct("GzInput", 4)?;
                m.serialize_field("source", "table")?;
                m.serialize_field("heel_rad", heel)?;
                m.serialize_field("gz_m", gz)?;
                m.serialize_field("fit_degree", fit_degree)?;
                m.end()
            }
            GzInput::Polynomial(c) => {
                let mut m = s.serialize_struct("GzInput", 2)?;
                m.serialize_field("source", "polynomial")?;
                m.serialize_field("coefficients", c)?;
                m.end()
            }
        }
    }
}

pub(super) fn gz(c: &Check, g: &GzFile) -> Result<GzInput> {
    match (&g.heel_deg, &g.gz_m, &g.polynomial) {
        (None, None, None) => Err(c.err(
            "gz",
            "needs a table (`gz.heel_deg` and `gz.gz_m`) or `gz.polynomial`; found neither",
        )),
        (Some(_), _, Some(_)) | (_, Some(_), Some(_)) => Err(c.err(
            "gz",
            "takes a table (`gz.heel_deg`, `gz.gz_m`) or `gz.polynomial`, not both",
        )),
        (Some(_), None, None) => Err(c.err("gz.gz_m", "is missing; `gz.heel_deg` needs it")),
        (None, Some(_), None) => Err(c.err("gz.heel_deg", "is missing; `gz.gz_m` needs it")),
        (None, None, Some(p)) => {
            if let Some(d) = g.fit_degree {
                return Err(c.err(
                    "gz.fit_degree",
                    format_args!(
                        "applies to a table (`gz.heel_deg`, `gz.gz_m`), not to `gz.polynomial`; \
                         found {d}"
                    ),
                ));
            }
            if p.is_empty() {
                return Err(c.err("gz.polynomial", "must list c1, c3, ...; found []"));
            }
            c.finite_list("gz.polynomial", p)?;
            if p[0] <= 0.0 {
                return Err(c.err(
                    "gz.polynomial",
                    format_args!("must start with c1 = GM > 0; found c1 = {}", p[0]),
                ));
            }
            Ok(GzInput::Polynomial(p.clone()))
        }
        (Some(heel), Some(lever), None) => {
            if heel.len() != lever.len() {
                return Err(c.err(
                    "gz.gz_m",
                    format_args!(
                        "must have as many values as `gz.heel_deg` ({}); found {}",
                        heel.len(),
                        lever.len()
                    ),
                ));
            }
            if heel.len() < 2 {
                return Err(c.err(
                    "gz.heel_deg",
                    format_args!("needs at least 2 points; found {}", heel.len()),
                ));
            }
            c.finite_list("gz.heel_deg", heel)?;
            c.finite_list("gz.gz_m", lever)?;
            if heel[0] < 0.0 {
                return Err(c.err(
                    "gz.heel_deg",
                    format_args!("must start at 0 or above; found {}", heel[0]),
                ));
            }
            c.increasing("gz.heel_deg", heel)?;
            let last = heel[heel.len() - 1];
            if last > 180.0 {
                return Err(c.err(
                    "gz.heel_deg",
                    format_args!("must not exceed 180; found {last}"),
                ));
            }
            let degree = match g.fit_degree {
                None => DEFAULT_FIT_DEGREE,
                Some(d) if (3..=15).contains(&d) && d % 2 == 1 => d as usize,
                Some(d) => {
                    return Err(c.err(
                        "gz.fit_degree",
                        format_args!("must be odd and in 3..=15; found {d}"),
                    ));
                }
            };
            // c1 is pinned to GM (docs/method.md 2.1), so the fit has (degree - 1) / 2 unknowns and
            // the point at 0 (where every odd term vanishes) carries no information.
            let free = (degree - 1) / 2;
            let informative = heel.iter().filter(|&&h| h > 0.0).count();
            if informative < free {
                return Err(c.err(
                    "gz.heel_deg",
                    format_args!(
                        "has {informative} points above 0 deg; a fit of degree {degree} \
                         (`gz.fit_degree`) needs at least {free}"
                    ),
                ));
            }
            Ok(GzInput::Table {
                heel: heel.iter().map(|h| h.to_radians()).collect(),
                gz: lever.clone(),
                fit_degree: degree,
                from: TableSource::Gz,
            })
        }
    }
}
