//! Cross curves of stability (KN by heel and displacement) with the hydrostatics by
//! displacement (draught, KM), as a stability booklet gives them. A loading condition is then
//! (displacement, KG, free-surface moment): KN, draught and KM are interpolated linearly in
//! displacement, never extrapolated, and GZ = KN - (KG + FSM / displacement) sin(phi),
//! GM = KM - KG - FSM / displacement (docs/method.md section 7).

use serde::Serialize;

use super::Check;
use super::file::CrossCurvesFile;
use crate::Result;

/// Validated cross curves and hydrostatics (SI: rad, m, kg).
#[derive(Debug, Clone, Serialize)]
pub struct CrossCurves {
    /// Heel angles, rad, strictly increasing from 0 or above.
    #[serde(rename = "heel_rad")]
    pub heel: Vec<f64>,
    /// Displacements, kg, strictly increasing.
    #[serde(rename = "displacement_kg")]
    pub displacement: Vec<f64>,
    /// KN, m: one row per displacement, one value per heel.
    #[serde(rename = "kn_m")]
    pub kn: Vec<Vec<f64>>,
    /// Mean draught per displacement, m.
    #[serde(rename = "draft_m")]
    pub draft: Vec<f64>,
    /// KM (transverse metacentre above keel) per displacement, m.
    #[serde(rename = "km_m")]
    pub km: Vec<f64>,
    /// Odd degree of the GZ fit (default 5).
    pub fit_degree: usize,
}

/// The hydrostatics of one displacement.
#[derive(Debug, Clone)]
pub struct Hydrostatics {
    /// Draught, m.
    pub draft: f64,
    /// KM, m.
    pub km: f64,
    /// KN per heel of the table, m.
    pub kn: Vec<f64>,
}

impl CrossCurves {
    /// Linear interpolation weight of `displacement` (kg): (index, fraction) of the bracketing
    /// pair, or `None` outside the table. A one-row table holds exactly one displacement.
    fn bracket(&self, displacement: f64) -> Option<(usize, f64)> {
        let d = &self.displacement;
        let (first, last) = (d[0], d[d.len() - 1]);
        // Within 1 g of either end counts as the end (values come from tonnes).
        let slack = 1.0;
        if displacement < first - slack || displacement > last + slack {
            return None;
        }
        if d.len() == 1 {
            return Some((0, 0.0));
        }
        let x = displacement.clamp(first, last);
        let k = d.partition_point(|&v| v <= x).clamp(1, d.len() - 1) - 1;
        Some((k, (x - d[k]) / (d[k + 1] - d[k])))
    }

    fn lerp(values: &[f64], k: usize, t: f64) -> f64 {
        if t == 0.0 {
            values[k]
        } else {
            values[k] + t * (values[k + 1] - values[k])
        }
    }

    /// Hydrostatics at `displacement` (kg), or `None` outside the table's range.
    pub fn at(&self, displacement: f64) -> Option<Hydrostatics> {
        let (k, t) = self.bracket(displacement)?;
        let kn = (0..self.heel.len())
            .map(|j| {
                if t == 0.0 {
                    self.kn[k][j]
                } else {
                    self.kn[k][j] + t * (self.kn[k + 1][j] - self.kn[k][j])
                }
            })
            .collect();
        Some(Hydrostatics {
            draft: Self::lerp(&self.draft, k, t),
            km: Self::lerp(&self.km, k, t),
            kn,
        })
    }

    /// Displacement (kg) at draught `draft` (m), by inverse linear interpolation of the
    /// (strictly increasing) draughts; `None` outside the table.
    pub fn displacement_at_draft(&self, draft: f64) -> Option<f64> {
        let d = &self.draft;
        let (first, last) = (d[0], d[d.len() - 1]);
        if draft < first - 1e-9 || draft > last + 1e-9 {
            return None;
        }
        if d.len() == 1 {
            return Some(self.displacement[0]);
        }
        let x = draft.clamp(first, last);
        let k = d.partition_point(|&v| v <= x).clamp(1, d.len() - 1) - 1;
        let t = (x - d[k]) / (d[k + 1] - d[k]);
        Some(Self::lerp(&self.displacement, k, t))
    }

    /// Smallest and largest displacement of the table, kg.
    pub fn range(&self) -> (f64, f64) {
        (
            self.displacement[0],
            self.displacement[self.displacement.len() - 1],
        )
    }
}

/// Validate `[cross_curves]`.
pub(super) fn validate(c: &Check, x: &CrossCurvesFile) -> Result<CrossCurves> {
    let key = |k: &str| format!("cross_curves.{k}");
    let heel = &x.heel_deg;
    if heel.len() < 2 {
        return Err(c.err(
            &key("heel_deg"),
            format_args!("needs at least 2 angles; found {}", heel.len()),
        ));
    }
    c.finite_list(&key("heel_deg"), heel)?;
    if heel[0] < 0.0 {
        return Err(c.err(
            &key("heel_deg"),
            format_args!("must start at 0 or above; found {}", heel[0]),
        ));
    }
    c.increasing(&key("heel_deg"), heel)?;
    if heel[heel.len() - 1] > 180.0 {
        return Err(c.err(
            &key("heel_deg"),
            format_args!("must not exceed 180; found {}", heel[heel.len() - 1]),
        ));
    }
    let disp = &x.displacement_t;
    if disp.is_empty() {
        return Err(c.err(
            &key("displacement_t"),
            "must list at least one displacement; found []",
        ));
    }
    for (i, &v) in disp.iter().enumerate() {
        c.positive(&format!("{}[{i}]", key("displacement_t")), v)?;
    }
    c.increasing(&key("displacement_t"), disp)?;
    let n = disp.len();
    for (name, values) in [("draft_m", &x.draft_m), ("km_m", &x.km_m)] {
        if values.len() != n {
            return Err(c.err(
                &key(name),
                format_args!(
                    "must have one value per displacement of `cross_curves.displacement_t` ({n}); found {}",
                    values.len()
                ),
            ));
        }
        for (i, &v) in values.iter().enumerate() {
            c.positive(&format!("{}[{i}]", key(name)), v)?;
        }
    }
    c.increasing(&key("draft_m"), &x.draft_m)?;
    if x.kn_m.len() != n {
        return Err(c.err(
            &key("kn_m"),
            format_args!(
                "must have one row per displacement of `cross_curves.displacement_t` ({n}); found {} rows",
                x.kn_m.len()
            ),
        ));
    }
    for (i, row) in x.kn_m.iter().enumerate() {
        let k = format!("{}[{i}]", key("kn_m"));
        if row.len() != heel.len() {
            return Err(c.err(
                &k,
                format_args!(
                    "must have one KN per angle of `cross_curves.heel_deg` ({}); found {}",
                    heel.len(),
                    row.len()
                ),
            ));
        }
        c.finite_list(&k, row)?;
    }
    let fit_degree = match x.fit_degree {
        None => super::DEFAULT_FIT_DEGREE,
        Some(d) if (3..=15).contains(&d) && d % 2 == 1 => d as usize,
        Some(d) => {
            return Err(c.err(
                &key("fit_degree"),
                format_args!("must be odd and in 3..=15; found {d}"),
            ));
        }
    };
    let free = (fit_degree - 1) / 2;
    let informative = heel.iter().filter(|&&h| h > 0.0).count();
    if informative < free {
        return Err(c.err(
            &key("heel_deg"),
            format_args!(
                "has {informative} angles above 0 deg; a fit of degree {fit_degree} (`cross_curves.fit_degree`) needs at least {free}"
            ),
        ));
    }
    Ok(CrossCurves {
        heel: heel.iter().map(|h| h.to_radians()).collect(),
        displacement: disp.iter().map(|d| d * 1000.0).collect(),
        kn: x.kn_m.clone(),
        draft: x.draft_m.clone(),
        km: x.km_m.clone(),
        fit_degree,
    })
}
