//! The booklet picture of limiting KG against displacement: one curve per requirement, the
//! governing envelope (the lowest) in bold, KM for orientation, and the file's loading
//! conditions as points (inside the envelope they meet every requirement).

use plotters::element::{Circle, Text};
use plotters::prelude::{BitMapBackend, ChartBuilder, IntoDrawingArea, LineSeries};
use plotters::style::{BLACK, Color, WHITE};

use super::{
    AXIS_DESC_PX, CAPTION_PX, CHART_SIZE, DrawResult, GREY, LABEL_PX, Mark, PALETTE, chart_layout,
    draw_legend, encode_png, ensure_font, font, internal, light_grid, runs, span,
};
use crate::Result;

/// What the picture shows. Displacements in t, KG in m.
pub struct KgLimitPicture<'a> {
    /// Ship name for the title.
    pub ship_name: &'a str,
    /// Displacement of each column, t.
    pub displacement_t: &'a [f64],
    /// KM at each displacement, m.
    pub km_m: &'a [f64],
    /// (requirement id, limiting KG per displacement; NaN where none).
    pub limits: &'a [(String, Vec<f64>)],
    /// The governing (lowest) limiting KG per displacement, m (NaN where none).
    pub envelope: &'a [f64],
    /// (condition name, displacement t, KG + free-surface correction m).
    pub conditions: &'a [(String, f64, f64)],
}

/// The PNG of [`KgLimitPicture`].
pub fn kg_limit_png(p: &KgLimitPicture) -> Result<Vec<u8>> {
    ensure_font()?;
    let rgb = render(p).map_err(|e| internal("the limiting-KG picture", e))?;
    encode_png(&rgb, CHART_SIZE)
}

fn render(p: &KgLimitPicture) -> DrawResult<Vec<u8>> {
    let (w, h) = CHART_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let xs = p.displacement_t;
    let (x0, x1) = (xs[0], xs[xs.len() - 1]);
    let ys = p
        .km_m
        .iter()
        .chain(p.limits.iter().flat_map(|(_, v)| v.iter()))
        .chain(p.conditions.iter().map(|c| &c.2))
        .copied()
        .filter(|v| v.is_finite());
    let (mut y0, mut y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !y0.is_finite() {
        (y0, y1) = (0.0, 1.0);
    }
    let pad = 0.08 * (y1 - y0).max(0.1);
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let lay = chart_layout(
            &root,
            &format!("{}: limiting KG against displacement", p.ship_name),
        )?;
        let xpad = 0.03 * (x1 - x0).max(1.0);
        let mut chart = ChartBuilder::on(&lay.chart)
            .margin(14)
            .margin_top(30)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(span(x0 - xpad, x1 + xpad), span(y0 - pad, y1 + pad))?;
        chart
            .configure_mesh()
            .x_desc("displacement (t)")
            .y_desc("KG above keel (m)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.2}"))
            .axis_desc_style(font(AXIS_DESC_PX))
            .label_style(font(LABEL_PX))
            .light_line_style(WHITE)
            .bold_line_style(light_grid())
            .draw()?;
        let mut entries = Vec::new();
        // Where a requirement has no limiting KG (met up to KM, or no verdict: an empty cell of
        // kg_limit.csv) its line stops and starts again after (runs), never bridging the gap
        // with a limit it does not have; a dot marks every defined value, a lone one included.
        let segments = |values: &[f64]| -> Vec<Vec<(f64, f64)>> {
            let points: Vec<(f64, Option<f64>)> =
                xs.iter().zip(values).map(|(&x, &v)| (x, Some(v))).collect();
            runs(&points)
        };
        for run in segments(p.km_m) {
            chart.draw_series(LineSeries::new(run, GREY.stroke_width(2)))?;
        }
        entries.push((Mark::Line(GREY, false), vec!["KM".to_string()]));
        for (k, (id, values)) in p.limits.iter().enumerate() {
            let colour = PALETTE[k % PALETTE.len()];
            for run in segments(values) {
                chart.draw_series(LineSeries::new(run.clone(), colour.stroke_width(2)))?;
                chart.draw_series(run.into_iter().map(|q| Circle::new(q, 3, colour.filled())))?;
            }
            entries.push((Mark::Line(colour, false), vec![format!("limit: {id}")]));
        }
        for run in segments(p.envelope) {
            chart.draw_series(LineSeries::new(run.clone(), BLACK.stroke_width(5)))?;
            chart.draw_series(run.into_iter().map(|q| Circle::new(q, 5, BLACK.filled())))?;
        }
        entries.push((
            Mark::LineDot(BLACK),
            vec![
                "maximum permissible KG".to_string(),
                "(governing envelope)".to_string(),
            ],
        ));
        for (name, x, y) in p.conditions {
            chart.draw_series(std::iter::once(Circle::new(
                (*x, *y),
                7,
                super::LIMIT_COLOUR.filled(),
            )))?;
            let at = chart.backend_coord(&(*x, *y));
            chart.plotting_area().strip_coord_spec().draw(&Text::new(
                name.clone(),
                (
                    at.0 + 10 - chart.plotting_area().get_base_pixel().0,
                    at.1 - 22 - chart.plotting_area().get_base_pixel().1,
                ),
                font(LABEL_PX),
            ))?;
        }
        if !p.conditions.is_empty() {
            entries.push((
                Mark::Dot(super::LIMIT_COLOUR),
                vec![
                    "loading conditions".to_string(),
                    "(KG + FSM/displacement)".to_string(),
                ],
            ));
        }
        let (_, py) = chart.plotting_area().get_pixel_range();
        draw_legend(&lay.legend, py.start, &entries)?;
        lay.caption.draw(&Text::new(
            "IS Code 2008 A 2.2 (and any --height survivability); bisection to 0.5 mm at each cross-curve displacement; a gap: no limiting KG there",
            (20, 6),
            font(CAPTION_PX),
        ))?;
        root.present()?;
    }
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::super::test_png::{decode, pixel};
    use super::*;

    /// Whether some pixel of the band has exactly `colour`.
    fn has(rgb: &[u8], colour: plotters::style::RGBColor, x: std::ops::Range<i32>) -> bool {
        (63..547).any(|j| x.clone().any(|i| pixel(rgb, CHART_SIZE.0, i, j) == colour))
    }

    #[test]
    fn a_requirement_without_a_limit_at_some_displacements_leaves_a_gap() {
        // One requirement limits at 1000, 2000 and 5000 t and not at 3000 and 4000 t (no limit
        // below KM there). With the padding of 3 % the axis spans 880..5120 t over the plot's
        // 88..725 px, so pixels 400..560 show 2957..4022 t, inside the gap between the runs
        // (their dots, at most 5 px, stay out of it). The old single polyline crossed it; now
        // nothing of the requirement's colour may be there. Control: with the two values
        // defined the same band holds the line's colour, so the check can fail.
        let d = [1000.0, 2000.0, 3000.0, 4000.0, 5000.0];
        let km = [9.0; 5];
        let picture = |limit: Vec<f64>| {
            // The envelope 1.5 m below, so that it does not cover the requirement's line.
            let envelope: Vec<f64> = limit.iter().map(|v| v - 1.5).collect();
            let limits = vec![("gz_30".to_string(), limit)];
            let png = kg_limit_png(&KgLimitPicture {
                ship_name: "gap test",
                displacement_t: &d,
                km_m: &km,
                limits: &limits,
                envelope: &envelope,
                conditions: &[],
            })
            .expect("picture");
            let (w, h, rgb) = decode(&png);
            assert_eq!((w, h), CHART_SIZE);
            rgb
        };
        let nan = f64::NAN;
        let gap = picture(vec![6.0, 6.5, nan, nan, 7.0]);
        let whole = picture(vec![6.0, 6.5, 6.7, 6.8, 7.0]);
        // The requirement's line and the governing envelope (black) alike.
        for colour in [PALETTE[0], BLACK] {
            assert!(
                has(&whole, colour, 400..560),
                "control: {colour:?} crosses the band"
            );
            assert!(!has(&gap, colour, 400..560), "{colour:?} bridges the gap");
        }
    }

    #[test]
    fn runs_split_at_undefined_values() {
        let pts = [
            (1.0, Some(1.0)),
            (2.0, Some(f64::NAN)),
            (3.0, None),
            (4.0, Some(4.0)),
            (5.0, Some(5.0)),
        ];
        assert_eq!(
            runs(&pts),
            vec![vec![(1.0, 1.0)], vec![(4.0, 4.0), (5.0, 5.0)]]
        );
        assert!(runs(&[(1.0, None)]).is_empty());
    }
}
