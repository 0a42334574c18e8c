//! The sweep comparison (`capsize sweep`): one mean-survivability curve per case.

use super::{
    CHART_SIZE, Curve, PALETTE, PercentChart, encode_png, ensure_font, finite_extent, internal,
    render_percent_chart,
};
use crate::{Error, Result};

/// Sweep comparison (`capsize sweep`): one mean-survivability curve per case (label = the swept
/// values) against wave height, with the 100 % line. Undefined (NaN) values leave gaps; with
/// none defined the axes carry a note saying why.
pub fn sweep_png(
    title: &str,
    reference_label: &str,
    curves: &[(String, Vec<(f64, f64)>)],
) -> Result<Vec<u8>> {
    let heights = finite_extent(curves.iter().flat_map(|(_, c)| c.iter().map(|p| p.0)))
        .ok_or_else(|| Error::Internal("sweep picture: no finite wave height".into()))?;
    ensure_font()?;
    let curves = curves
        .iter()
        .enumerate()
        .map(|(k, (label, points))| Curve {
            points: points.clone(),
            colour: PALETTE[k % PALETTE.len()],
            width: 3,
            legend: vec![label.clone()],
        })
        .collect();
    let rgb = render_percent_chart(&PercentChart {
        x_desc: "wave height H (m)",
        title,
        y_desc: "mean survivability (%)",
        heights,
        curves,
        markers: Vec::new(),
        legend_tail: Vec::new(),
        caption: format!("reference: {reference_label}"),
    })
    .map_err(|e| internal("the sweep picture", e))?;
    encode_png(&rgb, CHART_SIZE)
}

#[cfg(test)]
mod tests {
    use super::super::test_png::{decode, pixel};
    use super::*;
    use plotters::style::{RGBColor, WHITE};

    #[test]
    fn sweep_png_decodes() {
        let curves: Vec<(String, Vec<(f64, f64)>)> = (0..3)
            .map(|k| {
                let pts = (0..6)
                    .map(|i| (0.5 * i as f64, 120.0 - 20.0 * i as f64))
                    .collect();
                (format!("bilge_keel.breadth_ratio = 0.0{k}"), pts)
            })
            .collect();
        let bytes = sweep_png("Sweep", "IMO minimum ship, calm water", &curves).expect("picture");
        let (w, h, _) = decode(&bytes);
        assert_eq!((w, h), CHART_SIZE);
        assert!(sweep_png("Sweep", "calm", &[]).is_err());
    }

    /// Sweep curves over H = 0, 0.5, ..., 2.5 m with the mean NaN where `undefined(i)`.
    fn sweep_curves(undefined: impl Fn(usize) -> bool) -> Vec<(String, Vec<(f64, f64)>)> {
        (0..2)
            .map(|k| {
                let pts = (0..6)
                    .map(|i| {
                        let y = if undefined(i) {
                            f64::NAN
                        } else {
                            120.0 - 20.0 * i as f64
                        };
                        (0.5 * i as f64, y)
                    })
                    .collect();
                (format!("case {k}"), pts)
            })
            .collect()
    }

    /// Whether any pixel of the plot area of a chart differs from white and the light grid.
    fn inked(rgb: &[u8], x: std::ops::Range<i32>, y: std::ops::Range<i32>) -> bool {
        let grid = RGBColor(225, 225, 225);
        y.flat_map(|j| x.clone().map(move |i| (i, j)))
            .map(|(i, j)| pixel(rgb, CHART_SIZE.0, i, j))
            .any(|c| c != WHITE && c != grid)
    }

    #[test]
    fn sweep_png_with_every_value_undefined_draws_the_note() {
        // Same-waves reference at large H: every mean is NaN. The picture still decodes at the
        // chart size, and dark note text sits in a band through the centre of the plot area
        // (x 88..725, y 63..547 px; two lines near y = 290 and 315), while a band further down,
        // with only background and light grid, stays blank.
        let bytes = sweep_png("Sweep", "same waves", &sweep_curves(|_| true)).expect("picture");
        let (w, h, rgb) = decode(&bytes);
        assert_eq!((w, h), CHART_SIZE);
        assert!(inked(&rgb, 300..520, 300..340), "no note at the centre");
        assert!(
            !inked(&rgb, 300..520, 380..420),
            "a band below the note is blank"
        );
        let empty = sweep_png("Sweep", "calm", &[("c".into(), vec![(f64::NAN, 1.0)])]);
        assert!(matches!(empty, Err(Error::Internal(_))), "no finite height");
    }

    #[test]
    fn sweep_png_with_some_values_undefined_decodes() {
        // NaN at H = 1.0 and 2.5 m: two runs, no note and no error.
        let curves = sweep_curves(|i| i == 2 || i == 5);
        let (w, h, _) = decode(&sweep_png("Sweep", "same waves", &curves).expect("picture"));
        assert_eq!((w, h), CHART_SIZE);
    }
}
