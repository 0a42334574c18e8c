//! The survivability curves (paper Fig. 16): total, covered and mean percentages of the IMO
//! minimum ship's safe area against wave height, with the limiting, zero and breaking heights.

use plotters::style::RGBColor;

use super::{
    BREAKING_COLOUR, CHART_SIZE, Curve, DrawResult, GREY, LIMIT_COLOUR, Mark, PercentChart,
    encode_png, ensure_font, finite_extent, internal, render_percent_chart,
};
use crate::study::survival::SurvivabilityRow;
use crate::{Error, Result};

const TOTAL_COLOUR: RGBColor = RGBColor(0, 114, 178);
const COVERED_COLOUR: RGBColor = RGBColor(230, 159, 0);
const MEAN_COLOUR: RGBColor = RGBColor(0, 0, 0);

fn render_survivability(
    ship_name: &str,
    rows: &[SurvivabilityRow],
    heights: (f64, f64),
    limiting_height: Option<f64>,
    zero_height: Option<f64>,
    breaking_height: Option<f64>,
    reference: &str,
) -> DrawResult<Vec<u8>> {
    let column = |get: fn(&SurvivabilityRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.wave_height_m, get(r))).collect()
    };
    let curve = |get, colour, width, legend: &[&str]| Curve {
        points: column(get),
        colour,
        width,
        legend: legend.iter().map(|s| s.to_string()).collect(),
    };
    let mut markers = Vec::new();
    let mut legend_tail = Vec::new();
    if let Some(hl) = limiting_height.filter(|v| v.is_finite()) {
        markers.push((hl, format!("limit {hl:.2} m"), LIMIT_COLOUR));
        legend_tail.push((
            Mark::Line(LIMIT_COLOUR, true),
            vec!["limiting wave height".to_string()],
        ));
    }
    if let Some(hz) = zero_height.filter(|v| v.is_finite()) {
        markers.push((hz, format!("zero at {hz:.2} m"), GREY));
        legend_tail.push((Mark::Line(GREY, true), vec!["mean reaches 0 %".to_string()]));
    }
    let mut caption = format!("reference: {reference}");
    if let Some(hb) = breaking_height.filter(|v| v.is_finite() && *v > 0.0) {
        if hb <= heights.1 {
            markers.push((hb, format!("waves break {hb:.2} m"), BREAKING_COLOUR));
            legend_tail.push((
                Mark::Line(BREAKING_COLOUR, true),
                vec!["breaking height".to_string(), "H = λ/7".to_string()],
            ));
        } else {
            caption.push_str(&format!(
                "; waves of this period break at H = λ/7 = {hb:.2} m, beyond the right edge"
            ));
        }
    }
    render_percent_chart(&PercentChart {
        x_desc: "wave height H (m)",
        title: &format!("{ship_name}: survivability against the IMO minimum ship"),
        y_desc: "survivability (% of IMO safe area)",
        heights,
        curves: vec![
            curve(|r| r.total_pct, TOTAL_COLOUR, 2, &["total"]),
            curve(|r| r.covered_pct, COVERED_COLOUR, 2, &["covered"]),
            curve(
                |r| r.mean_pct,
                MEAN_COLOUR,
                3,
                &["mean (survives while", "≥ 100 %)"],
            ),
        ],
        markers,
        legend_tail,
        caption,
    })
}

/// Survivability curves (docs/cli.md `survivability.png`, paper Fig. 16): total, covered and
/// mean percentages against wave height, the 100 % line and markers at the limiting height and
/// the height where the mean reaches zero, and the breaking height of the waves (on the axis
/// when it is at most a quarter beyond the highest row, otherwise stated in the caption).
pub fn survivability_png(
    ship_name: &str,
    rows: &[SurvivabilityRow],
    limiting_height: Option<f64>,
    zero_height: Option<f64>,
    breaking_height: Option<f64>,
    reference: &str,
) -> Result<Vec<u8>> {
    let mut heights = finite_extent(rows.iter().map(|r| r.wave_height_m)).ok_or_else(|| {
        Error::Internal("survivability picture: no row with a finite wave height".into())
    })?;
    if let Some(hb) = breaking_height.filter(|&hb| hb > heights.1 && hb <= 1.25 * heights.1) {
        heights.1 = hb;
    }
    ensure_font()?;
    let rgb = render_survivability(
        ship_name,
        rows,
        heights,
        limiting_height,
        zero_height,
        breaking_height,
        reference,
    )
    .map_err(|e| internal("the survivability picture", e))?;
    encode_png(&rgb, CHART_SIZE)
}

#[cfg(test)]
mod tests {
    use super::super::test_png::{decode, pixel};
    use super::*;
    use plotters::style::WHITE;

    fn rows() -> Vec<SurvivabilityRow> {
        (0..11)
            .map(|k| {
                let h = 0.25 * k as f64;
                let t = 130.0 - 50.0 * h;
                let c = 100.0 - 45.0 * h;
                SurvivabilityRow {
                    wave_height_m: h,
                    safe_area_ship: t,
                    safe_area_imo: 100.0,
                    covered_area: c,
                    total_pct: t.max(0.0),
                    covered_pct: c.max(0.0),
                    mean_pct: (0.5 * (t + c)).max(0.0),
                    gim: 1.0,
                    lim: 1.0,
                }
            })
            .collect()
    }

    #[test]
    fn survivability_png_decodes() {
        // mean = 115 - 47.5 H crosses 100 at H = 15 / 47.5 (analytic, straight lines).
        let bytes = survivability_png(
            "Test ship",
            &rows(),
            Some(15.0 / 47.5),
            Some(115.0 / 47.5),
            Some(2.6),
            "IMO minimum ship, calm water",
        )
        .expect("picture");
        let (w, h, rgb) = decode(&bytes);
        assert_eq!((w, h), CHART_SIZE);
        assert_eq!(pixel(&rgb, w, 2, 2), WHITE, "white background");
        let none = survivability_png("Test ship", &[], None, None, None, "calm");
        assert!(matches!(none, Err(Error::Internal(_))));
    }

    #[test]
    fn survivability_png_with_nan_percentages_decodes() {
        let mut all_nan = rows();
        for r in &mut all_nan {
            (r.total_pct, r.covered_pct, r.mean_pct) = (f64::NAN, f64::NAN, f64::NAN);
        }
        let mut part_nan = rows();
        for r in part_nan.iter_mut().skip(6) {
            (r.total_pct, r.covered_pct, r.mean_pct) = (f64::NAN, f64::NAN, f64::NAN);
        }
        part_nan[2].covered_pct = f64::NAN;
        for (rows, limit) in [(all_nan, None), (part_nan, Some(15.0 / 47.5))] {
            let bytes = survivability_png("Test ship", &rows, limit, None, None, "same waves")
                .expect("picture");
            let (w, h, _) = decode(&bytes);
            assert_eq!((w, h), CHART_SIZE);
        }
    }
}
