//! The `[gz_in_waves]` table, validated: the righting lever on one regular wave with a crest and
//! with a trough amidships, the source of the restoring in head and following seas for a ship
//! given by its `[gz]` lever (docs/method.md, "Restoring in waves"; docs/ship-file.md).

use super::*;
use file::GzInWavesFile;

/// GZ on one regular wave with the crest and with the trough amidships, in SI units. The levers
/// belong to the loading condition of the `[gz]` lever (its displacement and KG,
/// `gz.reference_kg_m`): when the condition's KG differs they move with the calm lever, by
/// -(KG - KG_ref) sin(phi), so their difference from the calm lever does not change.
#[derive(Debug, Clone, Serialize)]
pub struct GzInWaves {
    /// Wave length along the ship, m.
    #[serde(rename = "wave_length_m")]
    pub wave_length: f64,
    /// Wave height, crest to trough, m.
    #[serde(rename = "wave_height_m")]
    pub wave_height: f64,
    /// Heels, rad, strictly increasing from 0 or above.
    #[serde(rename = "heel_rad")]
    pub heel: Vec<f64>,
    /// GZ with a crest amidships, m.
    #[serde(rename = "crest_gz_m")]
    pub crest: Vec<f64>,
    /// GZ with a trough amidships, m.
    #[serde(rename = "trough_gz_m")]
    pub trough: Vec<f64>,
}

/// Heels up to which a crest lever above the trough lever is called suspicious, deg: there the
/// ends of a ship immersed by the crests of a trough amidships widen the waterplane, so GZ with
/// the trough amidships is the larger one for ordinary hull forms (docs/method.md, "Restoring in
/// waves").
const SWAP_CHECK_DEG: f64 = 20.0;

/// Validate `[gz_in_waves]` against the `[gz]` lever (`gz`): the fit of the wave-induced change
/// has the calm fit's degree with c1 free, so it needs (degree + 1) / 2 heels above 0.
/// Returns the table and its warnings.
pub(super) fn validate(
    c: &Check,
    w: &GzInWavesFile,
    gz: &GzInput,
) -> Result<(GzInWaves, Vec<String>)> {
    let length = c.positive("gz_in_waves.wave_length_m", w.wave_length_m)?;
    let height = c.positive("gz_in_waves.wave_height_m", w.wave_height_m)?;
    let breaking = length * crate::BREAKING_STEEPNESS;
    if height > breaking {
        return Err(c.err(
            "gz_in_waves.wave_height_m",
            format_args!(
                "= {height} m is above the breaking height lambda/7 = {} m of `gz_in_waves.wave_length_m` = {length} m: such a regular wave does not exist",
                crate::numbers::short(breaking, 3)
            ),
        ));
    }
    let key = "gz_in_waves.heel_deg";
    let heel = &w.heel_deg;
    if heel.len() < 2 {
        return Err(c.err(
            key,
            format_args!("needs at least 2 angles; found {}", heel.len()),
        ));
    }
    for (k, v) in [
        ("gz_in_waves.crest_gz_m", &w.crest_gz_m),
        ("gz_in_waves.trough_gz_m", &w.trough_gz_m),
    ] {
        if v.len() != heel.len() {
            return Err(c.err(
                k,
                format_args!(
                    "must have as many values as `{key}` ({}); found {}",
                    heel.len(),
                    v.len()
                ),
            ));
        }
    }
    c.finite_list(key, heel)?;
    c.finite_list("gz_in_waves.crest_gz_m", &w.crest_gz_m)?;
    c.finite_list("gz_in_waves.trough_gz_m", &w.trough_gz_m)?;
    if heel[0] < 0.0 {
        return Err(c.err(
            key,
            format_args!("must start at 0 or above; found {}", heel[0]),
        ));
    }
    c.increasing(key, heel)?;
    let last = heel[heel.len() - 1];
    if last > 180.0 {
        return Err(c.err(key, format_args!("must not exceed 180; found {last}")));
    }
    let degree = fit_degree(gz);
    let unknowns = degree.div_ceil(2);
    let informative = heel.iter().filter(|&&h| h > 0.0).count();
    if informative < unknowns {
        return Err(c.err(
            key,
            format_args!(
                "has {informative} angles above 0 deg; the change of GZ in waves is fitted with the calm lever's degree {degree} and a free slope, which needs at least {unknowns}"
            ),
        ));
    }
    let mut warnings = Vec::new();
    if let Some(i) = heel.iter().position(|&h| h > 0.0)
        && heel[i] <= SWAP_CHECK_DEG
    {
        let (cr, tr) = (w.crest_gz_m[i], w.trough_gz_m[i]);
        if cr - tr > 0.01 * tr.abs() + 1e-4 {
            warnings.push(format!(
                "gz_in_waves: at {} deg `gz_in_waves.crest_gz_m` = {cr} m lies above `gz_in_waves.trough_gz_m` = {tr} m; for ordinary hull forms GZ with the trough amidships is the larger at small heel (the crests immerse the flared ends): are the two columns swapped?",
                heel[i]
            ));
        }
    }
    Ok((
        GzInWaves {
            wave_length: length,
            wave_height: height,
            heel: heel.iter().map(|h| h.to_radians()).collect(),
            crest: w.crest_gz_m.clone(),
            trough: w.trough_gz_m.clone(),
        },
        warnings,
    ))
}

/// The odd degree of the calm lever: the table's fit degree, or the given polynomial's.
pub fn fit_degree(gz: &GzInput) -> usize {
    match gz {
        GzInput::Table { fit_degree, .. } => *fit_degree,
        GzInput::Polynomial(c) => (2 * c.len() - 1).max(3),
    }
}
