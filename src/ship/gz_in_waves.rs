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
    // A ship loses stability with a crest amidships (the waterplane narrows where the ends
    // come out of the water) and gains it in a trough, over most of the heel range; a hull
    // that is wall-sided amidships may have the crest curve above at small heel (the Wigley
    // form does up to 15 deg), but a crest curve above the trough curve at every heel points to
    // exchanged columns.
    let above: Vec<usize> = (0..heel.len()).filter(|&i| heel[i] > 0.0).collect();
    if above
        .iter()
        .all(|&i| w.crest_gz_m[i] > w.trough_gz_m[i] + 1e-4)
    {
        let i = above[0];
        warnings.push(format!(
            "gz_in_waves: `gz_in_waves.crest_gz_m` lies above `gz_in_waves.trough_gz_m` at every heel above 0 (at {} deg {} m against {} m); a ship usually loses stability with the crest amidships and gains it in the trough: are the two columns swapped?",
            heel[i], w.crest_gz_m[i], w.trough_gz_m[i]
        ));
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

#[cfg(test)]
mod tests {
    use super::super::parse_str;

    /// A [gz] ship with a `[gz_in_waves]` table made of `table`'s lines.
    fn ship(table: &str) -> std::result::Result<super::super::Ship, String> {
        let text = format!(
            "name = \"t\"\n[hull]\nlpp_m = 45.0\nbreadth_m = 9.0\ndepth_m = 4.0\ndraft_m = 2.6\nblock_coefficient = 0.64\nkg_m = 2.9\ngm_m = 0.9\n[gz]\nheel_deg = [0, 10, 20, 30, 40, 50, 60, 70, 80]\ngz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]\n[gz_in_waves]\n{table}\n"
        );
        parse_str(&text, "t.toml").map_err(|e| e.to_string())
    }

    const OK: &str = "wave_length_m = 45.0\nwave_height_m = 2.0\nheel_deg = [0, 10, 20, 30, 40]\ncrest_gz_m = [0.0, 0.12, 0.24, 0.33, 0.36]\ntrough_gz_m = [0.0, 0.18, 0.35, 0.46, 0.50]";

    #[test]
    fn a_valid_table_is_read_in_si() {
        let s = ship(OK).unwrap();
        let t = s.gz_in_waves.as_ref().unwrap();
        assert_eq!((t.wave_length, t.wave_height), (45.0, 2.0));
        assert!((t.heel[2] - 20f64.to_radians()).abs() < 1e-15);
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    }

    #[test]
    fn errors_name_the_key_and_the_value() {
        for (from, to, want) in [
            (
                "crest_gz_m = [0.0, 0.12, 0.24, 0.33, 0.36]",
                "crest_gz_m = [0.0, 0.12]",
                "`gz_in_waves.crest_gz_m` must have as many values as `gz_in_waves.heel_deg` (5); found 2",
            ),
            (
                "trough_gz_m = [0.0, 0.18, 0.35, 0.46, 0.50]",
                "trough_gz_m = [0.0, 0.18, nan, 0.46, 0.50]",
                "`gz_in_waves.trough_gz_m[2]` must be a finite number; found NaN",
            ),
            (
                "heel_deg = [0, 10, 20, 30, 40]",
                "heel_deg = [0, 10, 30, 20, 40]",
                "`gz_in_waves.heel_deg` must be strictly increasing; found 20 after 30",
            ),
            (
                "heel_deg = [0, 10, 20, 30, 40]",
                "heel_deg = [-5, 10, 20, 30, 40]",
                "`gz_in_waves.heel_deg` must start at 0 or above; found -5",
            ),
            (
                "wave_length_m = 45.0",
                "wave_length_m = 0.0",
                "`gz_in_waves.wave_length_m` must be positive; found 0",
            ),
            (
                "wave_height_m = 2.0",
                "wave_height_m = 7.0",
                "`gz_in_waves.wave_height_m` = 7 m is above the breaking height lambda/7 = 6.429 m",
            ),
            (
                "heel_deg = [0, 10, 20, 30, 40]\ncrest_gz_m = [0.0, 0.12, 0.24, 0.33, 0.36]\ntrough_gz_m = [0.0, 0.18, 0.35, 0.46, 0.50]",
                "heel_deg = [0, 10, 20]\ncrest_gz_m = [0.0, 0.12, 0.24]\ntrough_gz_m = [0.0, 0.18, 0.35]",
                "`gz_in_waves.heel_deg` has 2 angles above 0 deg; the change of GZ in waves is fitted with the calm lever's degree 5 and a free slope, which needs at least 3",
            ),
        ] {
            let e = ship(&OK.replace(from, to)).unwrap_err();
            assert!(e.starts_with("t.toml: ") && e.contains(want), "{want}\n{e}");
        }
        let e = ship(&format!("{OK}\nwave_period_s = 5.0")).unwrap_err();
        assert!(e.contains("wave_period_s"), "{e}");
    }

    #[test]
    fn swapped_columns_are_warned() {
        // The columns of OK exchanged: the crest curve above the trough curve at every heel.
        let swapped = OK
            .replace("crest_gz_m", "x")
            .replace("trough_gz_m", "crest_gz_m")
            .replace("x =", "trough_gz_m =");
        let s = ship(&swapped).unwrap();
        assert!(
            s.warnings
                .iter()
                .any(|w| w.contains("swapped") && w.contains("at 10 deg 0.18 m against 0.12 m")),
            "{:?}",
            s.warnings
        );
    }

    #[test]
    fn one_source_of_gz_in_waves() {
        let geometry = "name = \"b\"\n[hull]\nlpp_m = 60.0\nbreadth_m = 12.0\ndepth_m = 7.0\ndraft_m = 4.0\nkg_m = 4.0\n[geometry]\nstations_m = [0.0, 60.0]\nwaterlines_m = [0.0, 7.0]\nhalf_breadths_m = [[6.0, 6.0], [6.0, 6.0]]\n[gz_in_waves]\n";
        let e = parse_str(&format!("{geometry}{OK}\n"), "b.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`gz_in_waves` and `[geometry]` both give the righting lever in waves"),
            "{e}"
        );
        let cross = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/box_barge.toml"),
        )
        .unwrap();
        let e = parse_str(&format!("{cross}\n[gz_in_waves]\n{OK}\n"), "x.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`gz_in_waves` needs the calm lever as `[gz]`"),
            "{e}"
        );
    }
}
