//! Curves against wave height: the survivability chart (paper Fig. 16) and the sweep chart.

use plotters::element::{Circle, Text};
use plotters::prelude::{
    BitMapBackend, ChartBuilder, DashedLineSeries, IntoDrawingArea, LineSeries,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, RGBColor, WHITE};

use super::*;
use crate::study::survival::SurvivabilityRow;
use crate::{Error, Result};
/// Shown instead of curves when no survivability value is finite: with an empty reference
/// basin every percentage divides by zero.
pub(crate) const UNDEFINED_NOTE: &str =
    "survivability undefined: the IMO minimum ship has no safe cell (empty reference basin)";

/// One line of a percent chart: points (non-finite ones leave gaps), style and legend text.
pub(crate) struct Curve {
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) colour: RGBColor,
    pub(crate) width: u32,
    pub(crate) legend: Vec<String>,
}

/// What a percent-against-wave-height chart (survivability, sweep) shows.
pub(crate) struct PercentChart<'a> {
    pub(crate) title: &'a str,
    pub(crate) y_desc: &'a str,
    /// Smallest and largest wave height, m: the x axis, also when no value is finite.
    pub(crate) heights: (f64, f64),
    pub(crate) curves: Vec<Curve>,
    /// Vertical markers: (H, label above the plot, colour).
    pub(crate) markers: Vec<(f64, String, RGBColor)>,
    /// Legend entries after the curves and the 100 % line.
    pub(crate) legend_tail: Vec<(Mark, Vec<String>)>,
    pub(crate) caption: String,
}

pub(crate) fn finite_point(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// The runs of finite points of a curve: a non-finite value (undefined survivability) splits
/// the line instead of being joined across.
pub(crate) fn finite_runs(points: &[(f64, f64)]) -> impl Iterator<Item = &[(f64, f64)]> {
    points
        .split(|p| !finite_point(p))
        .filter(|run| !run.is_empty())
}

/// Smallest and largest finite value, or `None` when there is none.
pub(crate) fn finite_extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Renders a percent chart: axes from the heights and 0 to at least 110 %, the dashed 100 %
/// line, each curve as lines through its finite points with a dot on each, the markers, the
/// legend and the caption. With no finite point at all the axes carry [`UNDEFINED_NOTE`].
pub(crate) fn render_percent_chart(c: &PercentChart) -> DrawResult<Vec<u8>> {
    let (w, h) = CHART_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let finite_y = c
        .curves
        .iter()
        .flat_map(|k| k.points.iter().filter(|p| finite_point(p)).map(|p| p.1));
    let y_max_data = finite_y.clone().fold(0.0, f64::max);
    let defined = finite_y.count() > 0;
    let y_top = (y_max_data * 1.05).max(110.0);
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let lay = chart_layout(&root, c.title)?;
        let mut chart = ChartBuilder::on(&lay.chart)
            .margin(14)
            .margin_top(36)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(span(c.heights.0, c.heights.1), 0.0..y_top)?;
        chart
            .configure_mesh()
            .x_desc("wave height H (m)")
            .y_desc(c.y_desc)
            .y_label_formatter(&|v| format!("{v:.0}"))
            .axis_desc_style(font(AXIS_DESC_PX))
            .label_style(font(LABEL_PX))
            .light_line_style(WHITE)
            .bold_line_style(light_grid())
            .draw()?;
        let xs = chart.x_range();
        chart.draw_series(DashedLineSeries::new(
            vec![(xs.start, 100.0), (xs.end, 100.0)],
            10,
            6,
            GREY.stroke_width(2),
        ))?;
        let mut entries = Vec::new();
        for curve in &c.curves {
            let style = curve.colour.stroke_width(curve.width);
            for run in finite_runs(&curve.points) {
                chart.draw_series(LineSeries::new(run.iter().copied(), style))?;
                chart.draw_series(
                    run.iter()
                        .map(|&p| Circle::new(p, 4, curve.colour.filled())),
                )?;
            }
            entries.push((Mark::LineDot(curve.colour), curve.legend.clone()));
        }
        if !defined {
            let plot = chart.plotting_area().strip_coord_spec();
            let (pw, ph) = plot.dim_in_pixel();
            let style = font(AXIS_DESC_PX).color(&FRAME);
            let lines = wrap_text(&plot, UNDEFINED_NOTE, &style, pw as i32 - 80)?;
            let line_h = (AXIS_DESC_PX * 1.4) as i32;
            let top = ph as i32 / 2 - line_h * (lines.len() as i32 - 1) / 2;
            let centred = style.pos(Pos::new(HPos::Center, VPos::Center));
            for (k, line) in lines.into_iter().enumerate() {
                let at = (pw as i32 / 2, top + k as i32 * line_h);
                plot.draw(&Text::new(line, at, centred.clone()))?;
            }
        }
        vertical_markers(&mut chart, &lay.chart, &c.markers)?;
        entries.push((Mark::Line(GREY, true), vec!["100 %".to_string()]));
        entries.extend(c.legend_tail.iter().cloned());
        let (_, py) = chart.plotting_area().get_pixel_range();
        draw_legend(&lay.legend, py.start, &entries)?;
        lay.caption
            .draw(&Text::new(c.caption.as_str(), (20, 6), font(CAPTION_PX)))?;
        root.present()?;
    }
    Ok(buf)
}

pub(crate) fn render_survivability(
    ship_name: &str,
    rows: &[SurvivabilityRow],
    heights: (f64, f64),
    limiting_height: Option<f64>,
    zero_height: Option<f64>,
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
    render_percent_chart(&PercentChart {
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
        caption: format!("reference: {reference}"),
    })
}

/// Survivability curves (interface.md `survivability.png`, paper Fig. 16): total, covered and
/// mean percentages against wave height, the 100 % line and markers at the limiting height and
/// the height where the mean reaches zero.
pub fn survivability_png(
    ship_name: &str,
    rows: &[SurvivabilityRow],
    limiting_height: Option<f64>,
    zero_height: Option<f64>,
    reference: &str,
) -> Result<Vec<u8>> {
    let heights = finite_extent(rows.iter().map(|r| r.wave_height_m)).ok_or_else(|| {
        Error::Internal("survivability picture: no row with a finite wave height".into())
    })?;
    ensure_font()?;
    let rgb = render_survivability(
        ship_name,
        rows,
        heights,
        limiting_height,
        zero_height,
        reference,
    )
    .map_err(|e| internal("the survivability picture", e))?;
    encode_png(&rgb, CHART_SIZE)
}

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
