//! The capsize diagram picture (`diagram.png`): per wave period (or frequency ratio), the
//! heights of each level of loss, the breaking height and the worst period.

use plotters::element::{Circle, Text};
use plotters::prelude::{
    BitMapBackend, ChartBuilder, DashedLineSeries, IntoDrawingArea, LineSeries,
};
use plotters::style::{Color, RGBColor, WHITE};

use super::{
    AXIS_DESC_PX, BREAKING_COLOUR, CAPTION_PX, CHART_SIZE, DrawResult, GREY, LABEL_PX,
    LIMIT_COLOUR, Mark, chart_layout, draw_legend, encode_png, ensure_font, finite_extent, font,
    internal, light_grid, runs, span, vertical_markers,
};
use crate::Result;
use crate::study::diagram::DiagramRow;

/// Reads one level's height from a row.
type Level = fn(&DiagramRow) -> Option<f64>;

const GIM_COLOUR: RGBColor = RGBColor(0, 114, 178);
const REST_COLOUR: RGBColor = RGBColor(204, 121, 167);
const MELNIKOV_COLOUR: RGBColor = RGBColor(110, 110, 110);

fn render(
    ship_name: &str,
    rows: &[DiagramRow],
    by_period: bool,
    worst: Option<&DiagramRow>,
) -> DrawResult<Vec<u8>> {
    let (w, h) = CHART_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let x_of = |r: &DiagramRow| {
        if by_period {
            r.period_s
        } else {
            r.frequency_ratio
        }
    };
    let (x0, x1) = finite_extent(rows.iter().map(x_of)).unwrap_or((0.0, 1.0));
    let pad = 0.03 * (x1 - x0).max(1e-9);
    let y_top = rows
        .iter()
        .flat_map(|r| {
            [
                Some(r.breaking_height_m),
                r.limiting_height_m,
                r.gim50_height_m,
                r.rest_capsize_height_m,
                r.melnikov_height_m,
            ]
        })
        .flatten()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        * 1.05;
    let y_top = if y_top > 0.0 { y_top } else { 1.0 };
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let lay = chart_layout(
            &root,
            &format!("{ship_name}: capsize diagram in regular beam waves"),
        )?;
        let mut chart = ChartBuilder::on(&lay.chart)
            .margin(14)
            .margin_top(36)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(span(x0 - pad, x1 + pad), 0.0..y_top)?;
        chart
            .configure_mesh()
            .x_desc(if by_period {
                "wave period T (s)"
            } else {
                "frequency ratio ωe / ωn (real ship)"
            })
            .y_desc("wave height H (m)")
            .axis_desc_style(font(AXIS_DESC_PX))
            .label_style(font(LABEL_PX))
            .light_line_style(WHITE)
            .bold_line_style(light_grid())
            .draw()?;
        let breaking: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (x_of(r), r.breaking_height_m))
            .collect();
        chart.draw_series(DashedLineSeries::new(
            breaking,
            10,
            6,
            BREAKING_COLOUR.stroke_width(3),
        ))?;
        let series: [(&str, RGBColor, u32, Level); 4] = [
            ("survivability < 100 %", LIMIT_COLOUR, 3, |r| {
                r.limiting_height_m
            }),
            ("GIM < 50 %", GIM_COLOUR, 2, |r| r.gim50_height_m),
            ("capsize from rest", REST_COLOUR, 2, |r| {
                r.rest_capsize_height_m
            }),
            ("Melnikov onset", MELNIKOV_COLOUR, 2, |r| {
                r.melnikov_height_m
            }),
        ];
        let mut entries = Vec::new();
        for (label, colour, width, get) in series {
            let pts: Vec<(f64, Option<f64>)> = rows.iter().map(|r| (x_of(r), get(r))).collect();
            for run in runs(&pts) {
                chart.draw_series(LineSeries::new(
                    run.iter().copied(),
                    colour.stroke_width(width),
                ))?;
                chart.draw_series(run.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
            }
            entries.push((Mark::LineDot(colour), vec![label.to_string()]));
        }
        entries.push((
            Mark::Line(BREAKING_COLOUR, true),
            vec!["waves break".to_string(), "H = λ/7".to_string()],
        ));
        let mut markers = Vec::new();
        if let Some(wr) = worst {
            let x = x_of(wr);
            let label = format!(
                "worst: T = {:.2} s, H = {:.2} m",
                wr.period_s,
                wr.limiting_height_m.unwrap_or(f64::NAN)
            );
            markers.push((x, label, GREY));
            if let Some(y) = wr.limiting_height_m {
                chart.draw_series(std::iter::once(Circle::new(
                    (x, y),
                    9,
                    LIMIT_COLOUR.stroke_width(3),
                )))?;
            }
            entries.push((Mark::Line(GREY, true), vec!["worst period".to_string()]));
        }
        vertical_markers(&mut chart, &lay.chart, &markers)?;
        let (_, py) = chart.plotting_area().get_pixel_range();
        draw_legend(&lay.legend, py.start, &entries)?;
        lay.caption.draw(&Text::new(
            "one point per period; a gap = level not reached below the breaking height; mean survivability against the IMO minimum ship",
            (20, 6),
            font(CAPTION_PX),
        ))?;
        root.present()?;
    }
    Ok(buf)
}

/// `diagram.png`: heights of the levels of loss against wave period (`by_period`) or frequency
/// ratio, the breaking line and the worst period (smallest limiting height) marked.
pub fn diagram_png(
    ship_name: &str,
    rows: &[DiagramRow],
    by_period: bool,
    worst_period: Option<f64>,
) -> Result<Vec<u8>> {
    ensure_font()?;
    let worst = worst_period.and_then(|t| rows.iter().find(|r| r.period_s == t));
    let rgb = render(ship_name, rows, by_period, worst)
        .map_err(|e| internal("the capsize diagram", e))?;
    encode_png(&rgb, CHART_SIZE)
}
