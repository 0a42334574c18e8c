//! The polar picture of `capsize polar` (`polar.png`): the limiting (significant) wave height
//! against heading, one curve per speed, head seas at the top and starboard beam seas to the
//! right, the breaking height as a dashed ring, and the headings where the 1-DOF model is not
//! valid marked.

use plotters::element::{Circle, Cross, Text};
use plotters::prelude::{
    BitMapBackend, ChartBuilder, DashedLineSeries, IntoDrawingArea, LineSeries,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, RGBColor, WHITE};

use super::{
    BREAKING_COLOUR, CAPTION_PX, DrawResult, LABEL_PX, LEGEND_W, Mark, PALETTE, TITLE_PX,
    draw_legend, encode_png, ensure_font, font, internal,
};
use crate::Result;
use crate::study::polar::{Method, PolarRow};

/// Width x height of the polar picture, px.
pub const POLAR_SIZE: (u32, u32) = (1100, 900);

/// Marks the headings where the 1-DOF model is flagged not valid.
const FLAG_COLOUR: RGBColor = RGBColor(213, 0, 0);
const RING_COLOUR: RGBColor = RGBColor(215, 215, 215);
/// The line-chart palette without the breaking ring's green.
const CURVE_COLOURS: [RGBColor; 6] = [
    PALETTE[0], PALETTE[1], PALETTE[3], PALETTE[4], PALETTE[5], PALETTE[6],
];

/// What the polar picture shows.
pub struct PolarPicture<'a> {
    /// Ship name.
    pub ship_name: &'a str,
    /// The rows (any order of speeds; headings in the order computed).
    pub rows: &'a [PolarRow],
    /// Heights are significant heights.
    pub irregular: bool,
    /// Breaking height of the regular wave, m.
    pub breaking_height: Option<f64>,
    /// Caption (wave period, lengths, reference).
    pub caption: String,
}

/// `polar.png`.
pub fn polar_png(p: &PolarPicture) -> Result<Vec<u8>> {
    ensure_font()?;
    let (w, h) = POLAR_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    render(p, &mut buf).map_err(|e| internal("the polar picture", e))?;
    encode_png(&buf, POLAR_SIZE)
}

/// Marks the headings where only MSC.1/Circ.1228 4.2.3 synchronous rolling fires (the resonance
/// the model computes).
const SYNC_COLOUR: RGBColor = RGBColor(255, 145, 0);

/// The colour of a row's screening mark: red where a Circ.1228 screen whose mechanism is outside
/// the 1-DOF model fires, orange where only synchronous rolling does.
fn flagged(r: &PolarRow) -> Option<RGBColor> {
    if r.screening.outside_model() {
        Some(FLAG_COLOUR)
    } else if r.screening.synchronous_roll {
        Some(SYNC_COLOUR)
    } else {
        None
    }
}

/// A round step giving 3 to 6 rings up to `r`.
fn ring_step(r: f64) -> f64 {
    let mag = 10f64.powf((r / 4.0).log10().floor());
    for m in [1.0, 2.0, 2.5, 5.0, 10.0] {
        if r / (m * mag) <= 6.0 {
            return m * mag;
        }
    }
    10.0 * mag
}

/// Position of radius `r` at heading `mu_deg`: head seas (180) up, starboard beam (90) right.
fn at(r: f64, mu_deg: f64) -> (f64, f64) {
    let mu = mu_deg.to_radians();
    (r * mu.sin(), -r * mu.cos())
}

fn render(p: &PolarPicture, buf: &mut [u8]) -> DrawResult<()> {
    let (w, h) = POLAR_SIZE;
    let root = BitMapBackend::with_buffer(buf, (w, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let what = if p.irregular {
        "limiting significant height Hs"
    } else {
        "limiting wave height H"
    };
    let body = root.titled(
        &format!("{}: {what} against heading", p.ship_name),
        font(TITLE_PX),
    )?;
    let (body, caption) = body.split_vertically(body.dim_in_pixel().1 - 56);
    let (chart_area, legend) = body.split_horizontally(w - LEGEND_W);

    let finite: Vec<f64> = p
        .rows
        .iter()
        .filter_map(|r| r.limiting_height_m)
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    let smallest = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let largest = finite.iter().copied().fold(0.0, f64::max);
    // The outer ring in an irregular sea: every limit, or three times the smallest when a few
    // headings (near head or following seas) lie far out; those are drawn on the rim.
    // Regular-wave limits stop at the breaking height, which is always shown.
    let mut outer = largest.min(3.0 * smallest);
    if let Some(b) = p.breaking_height {
        outer = if finite.is_empty() { b } else { largest.max(b) };
    }
    if !(outer.is_finite() && outer > 0.0) {
        outer = 1.0;
    }
    let step = ring_step(outer);
    let rmax = (outer / step).ceil() * step;
    let lim = 1.16 * rmax;
    let side = chart_area.dim_in_pixel().0.min(chart_area.dim_in_pixel().1);
    let (square, _) = chart_area.split_horizontally(side);
    let mut chart = ChartBuilder::on(&square)
        .margin(10)
        .build_cartesian_2d(-lim..lim, -lim..lim)?;

    // Rings with their heights, spokes every 30 deg with the heading.
    let circle = |r: f64| -> Vec<(f64, f64)> { (0..=180).map(|i| at(r, i as f64 * 2.0)).collect() };
    let mut r = step;
    while r <= rmax + 1e-9 * rmax {
        chart.draw_series(LineSeries::new(circle(r), RING_COLOUR.stroke_width(1)))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("{r} m"),
            at(r, 135.0),
            font(LABEL_PX).color(&RGBColor(120, 120, 120)),
        )))?;
        r += step;
    }
    for k in 0..12 {
        let mu = 30.0 * k as f64;
        chart.draw_series(LineSeries::new(
            vec![(0.0, 0.0), at(rmax, mu)],
            RING_COLOUR.stroke_width(1),
        ))?;
        let label = match k {
            0 => "0 following".to_string(),
            3 => "90 beam".to_string(),
            6 => "180 head".to_string(),
            9 => "270 beam".to_string(),
            _ => format!("{mu:.0}"),
        };
        chart.draw_series(std::iter::once(Text::new(
            label,
            at(1.08 * rmax, mu),
            font(LABEL_PX).pos(Pos::new(HPos::Center, VPos::Center)),
        )))?;
    }
    if let Some(b) = p.breaking_height.filter(|b| *b <= rmax) {
        chart.draw_series(DashedLineSeries::new(
            circle(b),
            10,
            6,
            BREAKING_COLOUR.stroke_width(2),
        ))?;
    }

    // One curve per speed, in the order the speeds first appear.
    let mut speeds: Vec<f64> = Vec::new();
    for r in p.rows {
        if !speeds.contains(&r.speed_kn) {
            speeds.push(r.speed_kn);
        }
    }
    let mut entries = Vec::new();
    let mut fired: std::collections::BTreeSet<&'static str> = std::collections::BTreeSet::new();
    let mut any_rim = false;
    let mut any_unreached = false;
    for (i, &u) in speeds.iter().enumerate() {
        let colour = CURVE_COLOURS[i % CURVE_COLOURS.len()];
        let rows: Vec<&PolarRow> = p.rows.iter().filter(|r| r.speed_kn == u).collect();
        let mut run: Vec<(f64, f64)> = Vec::new();
        let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
        for r in &rows {
            let point = match (r.limiting_height_m, r.method) {
                // No verdict, no point: a gap in the curve (the caption says so).
                _ if r.limit_unresolved => None,
                (Some(l), _) => Some(l.min(rmax)),
                // Not reached below breaking: at least the breaking height.
                (None, Method::BeamRescaling | Method::Direct) => {
                    p.breaking_height.map(|b| b.min(rmax))
                }
                _ => None,
            };
            match point {
                Some(v) => {
                    let xy = at(v, r.heading_deg);
                    run.push(xy);
                    let hollow = r.limiting_height_m.is_none();
                    let rim = r.limiting_height_m.is_some_and(|l| l > rmax);
                    any_unreached |= hollow;
                    any_rim |= rim;
                    if let Some(c) = flagged(r) {
                        fired.extend(r.screening.fired());
                        chart.draw_series(std::iter::once(Cross::new(
                            xy,
                            11,
                            c.stroke_width(3),
                        )))?;
                    }
                    let style = if hollow || rim {
                        colour.stroke_width(2)
                    } else {
                        colour.filled()
                    };
                    chart.draw_series(std::iter::once(Circle::new(xy, 5, style)))?;
                }
                None => {
                    if !run.is_empty() {
                        runs.push(std::mem::take(&mut run));
                    }
                    if let Some(c) = flagged(r) {
                        fired.extend(r.screening.fired());
                        chart.draw_series(std::iter::once(Cross::new(
                            at(rmax, r.heading_deg),
                            11,
                            c.stroke_width(3),
                        )))?;
                    }
                }
            }
        }
        if !run.is_empty() {
            runs.push(run);
        }
        for run in runs {
            chart.draw_series(LineSeries::new(run, colour.stroke_width(3)))?;
        }
        entries.push((Mark::LineDot(colour), vec![format!("U = {u} kn")]));
    }
    if let Some(b) = p.breaking_height {
        entries.push((
            Mark::Line(BREAKING_COLOUR, true),
            vec!["waves break".to_string(), format!("H = λ/7 = {b:.2} m")],
        ));
    }
    if any_unreached || any_rim {
        let mut lines = vec![if p.irregular {
            "hollow: not reached at the configured Hs".to_string()
        } else {
            "hollow: not reached below breaking".to_string()
        }];
        lines.push("(in the model, not the ship)".to_string());
        if any_rim {
            lines.push("or beyond the outer ring".to_string());
        }
        entries.push((Mark::Ring(true), lines));
    }
    let outside: Vec<&str> = fired
        .iter()
        .copied()
        .filter(|f| *f != "synchronous roll")
        .collect();
    if !outside.is_empty() {
        let mut lines = vec![
            "MSC.1/Circ.1228 screen,".to_string(),
            "outside the 1-DOF model:".to_string(),
        ];
        lines.extend(outside.iter().map(|f| f.to_string()));
        entries.push((Mark::Cross(FLAG_COLOUR), lines));
    }
    if fired.contains("synchronous roll") {
        entries.push((
            Mark::Cross(SYNC_COLOUR),
            vec![
                "Circ.1228 4.2.3 synchronous".to_string(),
                "roll (the resonance the".to_string(),
                "model computes)".to_string(),
            ],
        ));
    }
    draw_legend(&legend, 40, &entries)?;
    let first = if p.rows.iter().any(|r| r.limit_unresolved) {
        "head seas (180 deg) at the top, starboard beam (90 deg) to the right; radius: limiting height (m); no point: unexcited (0, 180 deg) or unresolved limit"
    } else {
        "head seas (180 deg) at the top, starboard beam (90 deg) to the right; radius: limiting height (m); no point at 0 and 180 deg: no beam excitation"
    };
    let lines = [first.to_string(), p.caption.clone()];
    for (k, line) in lines.iter().enumerate() {
        caption.draw(&Text::new(
            line.clone(),
            (20, 4 + 24 * k as i32),
            font(CAPTION_PX),
        ))?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_are_round_numbers_and_head_seas_point_up() {
        assert_eq!(ring_step(4.0), 1.0);
        assert_eq!(ring_step(11.0), 2.0);
        assert_eq!(ring_step(0.9), 0.2);
        let (x, y) = at(2.0, 180.0);
        assert!(x.abs() < 1e-12 && (y - 2.0).abs() < 1e-12);
        let (x, y) = at(2.0, 90.0);
        assert!((x - 2.0).abs() < 1e-12 && y.abs() < 1e-12);
    }
}
