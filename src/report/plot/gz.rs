//! The GZ picture: table points, the fitted real-ship curve and the IMO minimum curve.

use std::f64::consts::PI;

use plotters::element::{Circle, Text};
use plotters::prelude::{
    BitMapBackend, ChartBuilder, DashedLineSeries, IntoDrawingArea, LineSeries,
};
use plotters::style::{BLACK, Color, RGBColor, WHITE};

use super::*;
use crate::stability::gz::GzCurve;
use crate::{Error, Result};
pub(crate) fn render_gz(
    ship_name: &str,
    table: Option<(&[f64], &[f64])>,
    real: &GzCurve,
    imo: &GzCurve,
) -> DrawResult<Vec<u8>> {
    let (w, h) = CHART_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let to_deg = 180.0 / PI;
    let good_phi = |v: f64| v.is_finite() && v > 0.0;
    let table_pts: Vec<(f64, f64)> = table
        .map(|(x, y)| {
            x.iter()
                .zip(y)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .map(|(&a, &b)| (a * to_deg, b))
                .collect()
        })
        .unwrap_or_default();
    let phi_max = [real.phi_v, imo.phi_v]
        .into_iter()
        .filter(|v| good_phi(*v))
        .fold(0.0, f64::max);
    let table_max = table_pts.iter().map(|p| p.0).fold(0.0, f64::max);
    let x_hi = if phi_max > 0.0 {
        phi_max * to_deg * 1.12
    } else {
        table_max.max(90.0)
    };
    let x_hi = x_hi.max(table_max).max(10.0);

    const N: usize = 200;
    let sample = |c: &GzCurve| -> Vec<(f64, f64)> {
        (0..=N)
            .map(|k| {
                let deg = x_hi * k as f64 / N as f64;
                (deg, c.polynomial.eval(deg / to_deg))
            })
            .collect()
    };
    let real_pts = sample(real);
    let imo_pts = sample(imo);
    let all_y = real_pts
        .iter()
        .chain(&imo_pts)
        .chain(&table_pts)
        .map(|p| p.1);
    let y_top = all_y.clone().filter(|v| v.is_finite()).fold(0.0, f64::max);
    let y_top = if y_top > 0.0 { y_top * 1.1 } else { 1.0 };
    // Beyond phi_v a high-degree polynomial plunges; show only a band below zero so the
    // positive part, the one the criteria judge, stays readable.
    let table_min = table_pts.iter().map(|p| p.1).fold(0.0, f64::min);
    let y_bottom = (-0.3 * y_top).min(table_min * 1.1);
    // Keep the curve up to where it leaves the y band, ending exactly on the band's edge.
    let clip = |pts: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = Vec::with_capacity(pts.len());
        for p in pts {
            if p.1.is_finite() && (y_bottom..=y_top).contains(&p.1) {
                out.push(p);
                continue;
            }
            if let Some(&q) = out.last()
                && p.1.is_finite()
            {
                let edge = if p.1 < y_bottom { y_bottom } else { y_top };
                let f = (edge - q.1) / (p.1 - q.1);
                out.push((q.0 + f * (p.0 - q.0), edge));
            }
            break;
        }
        out
    };
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let lay = chart_layout(&root, &format!("{ship_name}: righting lever GZ"))?;
        let mut chart = ChartBuilder::on(&lay.chart)
            .margin(14)
            .margin_top(36)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(0.0..x_hi, y_bottom..y_top)?;
        chart
            .configure_mesh()
            .x_desc("heel angle (deg)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_desc("GZ (m)")
            // Two decimals (cm) and no "-0.00" from the rounding of the zero tick.
            .y_label_formatter(&|v| format!("{:.2}", if v.abs() < 1e-9 { 0.0 } else { *v }))
            .axis_desc_style(font(AXIS_DESC_PX))
            .label_style(font(LABEL_PX))
            .light_line_style(WHITE)
            .bold_line_style(light_grid())
            .draw()?;
        chart.draw_series(LineSeries::new(
            vec![(0.0, 0.0), (x_hi, 0.0)],
            BLACK.stroke_width(1),
        ))?;
        chart.draw_series(LineSeries::new(
            clip(real_pts),
            REAL_GZ_COLOUR.stroke_width(3),
        ))?;
        chart.draw_series(DashedLineSeries::new(
            clip(imo_pts),
            10,
            6,
            IMO_GZ_COLOUR.stroke_width(3),
        ))?;
        chart.draw_series(table_pts.iter().map(|&p| Circle::new(p, 5, BLACK.filled())))?;
        let markers: Vec<(f64, String, RGBColor)> = [
            (real.phi_v, REAL_GZ_COLOUR, "real"),
            (imo.phi_v, IMO_GZ_COLOUR, "IMO"),
        ]
        .into_iter()
        .filter(|m| good_phi(m.0))
        .map(|(phi_v, colour, who)| {
            let deg = phi_v * to_deg;
            (deg, format!("φv {who} = {deg:.1}°"), colour)
        })
        .collect();
        vertical_markers(&mut chart, &lay.chart, &markers)?;
        let (_, py) = chart.plotting_area().get_pixel_range();
        let mut entries = Vec::new();
        if !table_pts.is_empty() {
            entries.push((Mark::Dot(BLACK), vec!["GZ table".to_string()]));
        }
        entries.push((
            Mark::Line(REAL_GZ_COLOUR, false),
            vec![
                "real ship".to_string(),
                format!("(degree {})", degree(real)),
            ],
        ));
        entries.push((
            Mark::Line(IMO_GZ_COLOUR, true),
            vec![
                "IMO minimum ship".to_string(),
                format!("(degree {})", degree(imo)),
                imo.source.clone(),
            ],
        ));
        draw_legend(&lay.legend, py.start, &entries)?;
        lay.caption.draw(&Text::new(
            format!("real ship: {}", real.source),
            (20, 6),
            font(CAPTION_PX),
        ))?;
        root.present()?;
    }
    Ok(buf)
}

pub(crate) fn degree(c: &GzCurve) -> usize {
    (2 * c.polynomial.coefficients.len()).saturating_sub(1)
}

/// GZ curves (interface.md `gz.png`): the table points, the fitted real-ship polynomial and the
/// IMO minimum polynomial to slightly beyond the larger phi_v, with each phi_v marked.
/// `table` is (heel, rad; GZ, m).
pub fn gz_png(
    ship_name: &str,
    table: Option<(&[f64], &[f64])>,
    real: &GzCurve,
    imo: &GzCurve,
) -> Result<Vec<u8>> {
    if let Some((x, y)) = table
        && x.len() != y.len()
    {
        return Err(Error::Internal(format!(
            "gz picture: {} heel angles but {} GZ values",
            x.len(),
            y.len()
        )));
    }
    ensure_font()?;
    let rgb = render_gz(ship_name, table, real, imo).map_err(|e| internal("the gz picture", e))?;
    encode_png(&rgb, CHART_SIZE)
}
