//! The hydrostatic curves of a `[geometry]` hull: one small panel per quantity against the
//! draught (draught up the page, as a booklet draws them), the loading condition's draught dashed.

use plotters::element::{Circle, Text};
use plotters::prelude::{
    BitMapBackend, ChartBuilder, DashedLineSeries, IntoDrawingArea, LineSeries,
};
use plotters::style::{Color, WHITE};

use super::{
    CAPTION_PX, DrawResult, GREY, LABEL_PX, PALETTE, TITLE_PX, encode_png, ensure_font, font,
    internal, light_grid, span,
};
use crate::Result;

/// Picture size, px.
pub const HYDROSTATICS_SIZE: (u32, u32) = (1200, 820);

/// What the picture shows.
pub struct HydrostaticsPicture<'a> {
    /// Ship name for the title.
    pub ship_name: &'a str,
    /// Draughts, m.
    pub draft_m: &'a [f64],
    /// (name, unit, value per draught); KB, BM, KM share a panel, as do LCB and LCF.
    pub columns: &'a [(&'static str, &'static str, Vec<f64>)],
    /// The loading condition's draught, m, drawn as a dashed line.
    pub condition_draft_m: Option<f64>,
}

/// The PNG of [`HydrostaticsPicture`].
pub fn hydrostatics_png(p: &HydrostaticsPicture) -> Result<Vec<u8>> {
    ensure_font()?;
    let rgb = render(p).map_err(|e| internal("the hydrostatics picture", e))?;
    encode_png(&rgb, HYDROSTATICS_SIZE)
}

/// The panels: title, x unit, the column names drawn in it.
const PANELS: [(&str, &str, &[&str]); 6] = [
    ("displacement", "t", &["displacement"]),
    ("waterplane area", "m^2", &["waterplane area"]),
    ("KB, BM, KM", "m", &["KB", "BM", "KM"]),
    ("LCB, LCF (from AP)", "m", &["LCB", "LCF"]),
    ("tonnes per cm immersion", "t/cm", &["TPC"]),
    ("moment to change trim 1 cm", "t m/cm", &["MCT 1 cm"]),
];

fn render(p: &HydrostaticsPicture) -> DrawResult<Vec<u8>> {
    let (w, h) = HYDROSTATICS_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let d = p.draft_m;
    let (d0, d1) = d
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (d0, d1) = if d0.is_finite() {
        (0.0_f64.min(d0), d1)
    } else {
        (0.0, 1.0)
    };
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let body = root.titled(
            &format!("{}: hydrostatic curves (upright, even keel)", p.ship_name),
            font(TITLE_PX),
        )?;
        let (body, caption) = body.split_vertically(body.dim_in_pixel().1 - 30);
        let panels = body.split_evenly((2, 3));
        for (area, (title, unit, names)) in panels.iter().zip(PANELS) {
            let series: Vec<(&str, &Vec<f64>)> = names
                .iter()
                .filter_map(|n| p.columns.iter().find(|c| c.0 == *n).map(|c| (*n, &c.2)))
                .collect();
            let xs = series
                .iter()
                .flat_map(|s| s.1.iter())
                .copied()
                .filter(|v| v.is_finite());
            let (mut x0, mut x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            if !x0.is_finite() {
                (x0, x1) = (0.0, 1.0);
            }
            // Quantities that grow from zero start at zero; positions (LCB, LCF) keep their span.
            let from_zero = !title.starts_with("LCB");
            if from_zero {
                x0 = x0.min(0.0);
            }
            let pad = if from_zero {
                0.05 * (x1 - x0).max(1e-3)
            } else {
                (0.1 * (x1 - x0)).max(0.5)
            };
            let mut chart = ChartBuilder::on(area)
                .caption(title, font(LABEL_PX + 1.0))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d(span(x0 - pad, x1 + pad), span(d0, d1 + 0.03 * (d1 - d0)))?;
            chart
                .configure_mesh()
                .x_desc(unit)
                .y_desc("draught (m)")
                .x_labels(5)
                .y_labels(6)
                .x_label_formatter(&|v| short(*v))
                .y_label_formatter(&|v| format!("{v:.1}"))
                .axis_desc_style(font(LABEL_PX))
                .label_style(font(LABEL_PX - 2.0))
                .light_line_style(WHITE)
                .bold_line_style(light_grid())
                .draw()?;
            if let Some(t) = p.condition_draft_m.filter(|t| t.is_finite()) {
                chart.draw_series(DashedLineSeries::new(
                    [(x0 - pad, t), (x1 + pad, t)],
                    6,
                    4,
                    GREY.stroke_width(1),
                ))?;
            }
            for (k, (n, values)) in series.iter().enumerate() {
                let colour = PALETTE[k % PALETTE.len()];
                let pts: Vec<(f64, f64)> = values
                    .iter()
                    .zip(d)
                    .filter(|(v, t)| v.is_finite() && t.is_finite())
                    .map(|(&v, &t)| (v, t))
                    .collect();
                chart.draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))?;
                chart.draw_series(pts.iter().map(|&q| Circle::new(q, 2, colour.filled())))?;
                if series.len() > 1 {
                    // A label at the curve's top end, in its colour.
                    if let Some(&(x, y)) = pts.last() {
                        let at = chart.backend_coord(&(x, y));
                        let base = chart.plotting_area().get_base_pixel();
                        chart.plotting_area().strip_coord_spec().draw(&Text::new(
                            n.to_string(),
                            // Stacked downwards so that curves ending together stay legible.
                            (at.0 - base.0 + 4, at.1 - base.1 - 4 + 18 * k as i32),
                            font(LABEL_PX).color(&colour),
                        ))?;
                    }
                }
            }
        }
        caption.draw(&Text::new(
            "from the offsets table ([geometry]): sections exact polygons, trapezoidal along the ship (docs/hull.md); dashed: the loading condition's draught",
            (20, 6),
            font(CAPTION_PX),
        ))?;
        root.present()?;
    }
    Ok(buf)
}

/// A tick label without needless digits.
fn short(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}
