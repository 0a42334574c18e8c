//! Pictures of irregular seas: the survival-probability map P_s(phi0, phi0') of one significant
//! height, the stochastic survivability curves (realisation mean with the 10-90 % band, beside
//! the regular-wave curve when given) and a roll time history with its phase-plane trajectory.

use std::f64::consts::PI;

use plotters::element::Rectangle;
use plotters::prelude::{BitMapBackend, ChartBuilder, IntoDrawingArea, LineSeries};
use plotters::style::{Color, RGBColor, WHITE};

use super::{
    AXIS_DESC_PX, CAPTION_PX, CHART_SIZE, Curve, DrawResult, FRAME, LABEL_PX, LEGEND_W, Mark,
    PercentChart, SAFE_BOTH, TITLE_PX, draw_legend, encode_png, ensure_font, font, internal,
    phase_chart, render_percent_chart,
};
use crate::basin::Grid;
use crate::study::survival::SurvivabilityRow;
use crate::{Error, Result};

/// Width x height of the probability map, px.
pub const MAP_SIZE: (u32, u32) = (900, 800);

/// Colour of survival probability p: white (0) to the basin pictures' "safe" blue (1).
fn shade(p: f64) -> RGBColor {
    let p = p.clamp(0.0, 1.0);
    let mix = |a: u8, b: u8| (a as f64 + p * (b as f64 - a as f64)).round() as u8;
    RGBColor(
        mix(255, SAFE_BOTH.0),
        mix(255, SAFE_BOTH.1),
        mix(255, SAFE_BOTH.2),
    )
}

/// The survival-probability map of one significant height.
pub struct ProbabilityMap<'a> {
    /// Ship name.
    pub ship_name: &'a str,
    /// Significant height, m.
    pub hs: f64,
    /// Grid.
    pub grid: Grid,
    /// P_s per cell (basin order), 0..1.
    pub probability: &'a [f64],
    /// Realisations behind it.
    pub realisations: usize,
    /// Caption (the sea).
    pub caption: &'a str,
}

/// `probability_Hs{h:.2}m.png`: P_s(phi0, phi0') as shades from white (capsizes in every
/// realisation) to blue (survives every one), axes in deg and deg/s.
pub fn probability_png(p: &ProbabilityMap) -> Result<Vec<u8>> {
    let g = p.grid;
    if p.probability.len() != g.n_phi * g.n_rate || g.n_phi == 0 || g.n_rate == 0 {
        return Err(Error::Internal(format!(
            "probability map: {} values for a {} x {} grid",
            p.probability.len(),
            g.n_phi,
            g.n_rate
        )));
    }
    ensure_font()?;
    let rgb = render_map(p).map_err(|e| internal("the probability map", e))?;
    encode_png(&rgb, MAP_SIZE)
}

fn render_map(p: &ProbabilityMap) -> DrawResult<Vec<u8>> {
    let (w, h) = MAP_SIZE;
    let g = p.grid;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let d = 180.0 / PI;
    let (x0, x1, y0, y1) = {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let title = format!(
            "{}: survival probability, Hs = {:.2} m ({} realisations)",
            p.ship_name, p.hs, p.realisations
        );
        let body = root.titled(&title, font(TITLE_PX))?;
        let (body, caption) = body.split_vertically(body.dim_in_pixel().1 - 56);
        let (chart_area, legend_area) = body.split_horizontally(w - LEGEND_W);
        let chart = phase_chart(
            &chart_area,
            (g.phi_range[0] * d)..(g.phi_range[1] * d),
            (g.rate_range[0] * d)..(g.rate_range[1] * d),
            "initial roll angle (deg)",
            "initial roll rate (deg/s)",
        )?;
        let (px, py) = chart.plotting_area().get_pixel_range();
        let mean = p.probability.iter().fold(0.0, |a, b| a + b) / p.probability.len() as f64;
        let mut entries: Vec<(Mark, Vec<String>)> = [1.0, 0.75, 0.5, 0.25, 0.0]
            .iter()
            .map(|&q| {
                (
                    Mark::Swatch(shade(q)),
                    vec![format!("P_s = {:.0} %", 100.0 * q)],
                )
            })
            .collect();
        entries.push((
            Mark::Swatch(WHITE),
            vec![
                "P_s = share of the wave trains in which the start survives".to_string(),
                format!("grid mean {:.1} %", 100.0 * mean),
            ],
        ));
        draw_legend(&legend_area, py.start + 10, &entries)?;
        caption.draw(&plotters::element::Text::new(
            p.caption.to_string(),
            (20, 6),
            font(CAPTION_PX),
        ))?;
        root.present()?;
        (px.start, px.end, py.start, py.end)
    };
    let (pw, ph) = ((x1 - x0) as f64, (y1 - y0) as f64);
    for y in y0..y1 {
        let from_top =
            ((((y - y0) as f64 + 0.5) / ph * g.n_rate as f64) as usize).min(g.n_rate - 1);
        let j = g.n_rate - 1 - from_top;
        for x in x0..x1 {
            let i = ((((x - x0) as f64 + 0.5) / pw * g.n_phi as f64) as usize).min(g.n_phi - 1);
            let c = shade(p.probability[j * g.n_phi + i]);
            let o = (y as usize * w as usize + x as usize) * 3;
            buf[o..o + 3].copy_from_slice(&[c.0, c.1, c.2]);
        }
    }
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.draw(&Rectangle::new(
            [(x0 - 1, y0 - 1), (x1, y1)],
            FRAME.stroke_width(1),
        ))?;
        root.present()?;
    }
    Ok(buf)
}

const SEA_MEAN: RGBColor = RGBColor(0, 0, 0);
const SEA_BAND: RGBColor = RGBColor(120, 120, 120);
const REGULAR: RGBColor = RGBColor(0, 114, 178);

/// The stochastic survivability picture: per significant height the realisation mean of
/// mean_pct with its 10 and 90 % quantiles, and, when given, the regular-wave mean_pct at
/// H = Hs.
pub struct SeaCurves<'a> {
    /// Ship name.
    pub ship_name: &'a str,
    /// (Hs, mean, p10, p90) of mean_pct, %.
    pub sea: &'a [(f64, f64, f64, f64)],
    /// The regular-wave rows at H = Hs.
    pub regular: Option<&'a [SurvivabilityRow]>,
    /// Caption.
    pub caption: String,
}

/// `survivability.png` in an irregular sea.
pub fn sea_survivability_png(c: &SeaCurves) -> Result<Vec<u8>> {
    ensure_font()?;
    let hs = |f: fn(&(f64, f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
        c.sea.iter().map(|r| (r.0, f(r))).collect()
    };
    let mut curves = vec![
        Curve {
            points: hs(|r| r.1),
            colour: SEA_MEAN,
            width: 3,
            legend: vec!["irregular sea: mean over".into(), "realisations".into()],
        },
        Curve {
            points: hs(|r| r.2),
            colour: SEA_BAND,
            width: 1,
            legend: vec!["10 % quantile".into()],
        },
        Curve {
            points: hs(|r| r.3),
            colour: SEA_BAND,
            width: 1,
            legend: vec!["90 % quantile".into()],
        },
    ];
    if let Some(rows) = c.regular {
        curves.push(Curve {
            points: rows.iter().map(|r| (r.wave_height_m, r.mean_pct)).collect(),
            colour: REGULAR,
            width: 2,
            legend: vec!["regular waves, H = Hs,".into(), "T = T_p".into()],
        });
    }
    let lo = c.sea.first().map_or(0.0, |r| r.0);
    let hi = c.sea.last().map_or(1.0, |r| r.0);
    let chart = PercentChart {
        title: &format!("{}: survivability in an irregular sea", c.ship_name),
        y_desc: "mean survivability (% of IMO safe area)",
        heights: (lo, hi),
        curves,
        markers: Vec::new(),
        legend_tail: Vec::new(),
        caption: c.caption.clone(),
        x_desc: "significant wave height Hs (m); regular waves: H (m)",
    };
    let rgb = render_percent_chart(&chart).map_err(|e| internal("the survivability chart", e))?;
    encode_png(&rgb, CHART_SIZE)
}

/// A roll time history: roll angle against time (top) and the phase-plane trajectory over the
/// calm-water safe basin of the ship (bottom).
pub struct History<'a> {
    /// Ship name.
    pub ship_name: &'a str,
    /// Title detail (the wave).
    pub wave: &'a str,
    /// Time step, s (sample k is at (k + 1) dt; the start at 0).
    pub dt: f64,
    /// Start (phi, rate).
    pub start: [f64; 2],
    /// States after each step (rad, rad/s).
    pub states: &'a [[f64; 2]],
    /// Capsize angle phi_v, rad.
    pub phi_v: f64,
    /// Windward capsize angle (phi_v without a steady heeling moment; negative), rad.
    pub phi_low: f64,
    /// Safe basin behind the trajectory, and its grid.
    pub basin: Option<(Grid, &'a [bool])>,
    /// Caption, one or more lines separated by `\n`.
    pub caption: String,
}

/// Width x height of the time-history picture, px.
pub const HISTORY_SIZE: (u32, u32) = (1000, 1100);

/// `roll.png` of `simulate`.
pub fn history_png(p: &History) -> Result<Vec<u8>> {
    ensure_font()?;
    let rgb = render_history(p).map_err(|e| internal("the roll history", e))?;
    encode_png(&rgb, HISTORY_SIZE)
}

fn render_history(p: &History) -> DrawResult<Vec<u8>> {
    let (w, h) = HISTORY_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    draw_history(p, &mut buf, (w, h))?;
    Ok(buf)
}

fn draw_history(p: &History, buf: &mut [u8], (w, h): (u32, u32)) -> DrawResult<()> {
    let d = 180.0 / PI;
    let root = BitMapBackend::with_buffer(buf, (w, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let body = root.titled(&format!("{}: roll motion", p.ship_name), font(TITLE_PX))?;
    let lines: Vec<&str> = std::iter::once(p.wave).chain(p.caption.lines()).collect();
    let caption_h = 10 + 22 * lines.len() as u32;
    let (body, caption) = body.split_vertically(body.dim_in_pixel().1 - caption_h);
    let (top, bottom) = body.split_vertically(400);
    let mut pts: Vec<(f64, f64, f64)> = Vec::with_capacity(p.states.len() + 1);
    pts.push((0.0, p.start[0] * d, p.start[1] * d));
    for (k, s) in p.states.iter().enumerate() {
        pts.push(((k + 1) as f64 * p.dt, s[0] * d, s[1] * d));
    }
    let t_end = pts.last().map_or(1.0, |q| q.0).max(p.dt);
    let pv = p.phi_v * d;
    let pl = p.phi_low * d;
    let clip = |v: f64| v.clamp(-1.3 * pv, 1.3 * pv);
    let mut chart = ChartBuilder::on(&top)
        .margin(14)
        .x_label_area_size(50)
        .y_label_area_size(75)
        .build_cartesian_2d(0.0..t_end, (-1.3 * pv)..(1.3 * pv))?;
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .y_desc("roll angle (deg)")
        .axis_desc_style(font(AXIS_DESC_PX))
        .label_style(font(LABEL_PX))
        .light_line_style(WHITE)
        .draw()?;
    let capsize_colour = RGBColor(213, 94, 0);
    for (level, name) in [(pv, "phi_v"), (pl.max(-1.3 * pv), "windward capsize angle")] {
        chart.draw_series(LineSeries::new(
            vec![(0.0, level), (t_end, level)],
            capsize_colour.stroke_width(2),
        ))?;
        let label = if name == "phi_v" {
            format!("capsize angle phi_v = {pv:.1} deg")
        } else {
            format!("capsize angle {pl:.1} deg")
        };
        chart.draw_series(std::iter::once(plotters::element::Text::new(
            label,
            (
                0.01 * t_end,
                level + if level > 0.0 { -0.04 } else { 0.12 } * pv,
            ),
            font(LABEL_PX).color(&capsize_colour),
        )))?;
    }
    chart.draw_series(LineSeries::new(
        pts.iter().map(|q| (q.0, clip(q.1))),
        SEA_MEAN.stroke_width(1),
    ))?;
    // Phase plane: the calm basin as light cells, the trajectory on top.
    let (xr, yr) = match p.basin {
        Some((g, _)) => (
            (g.phi_range[0] * d)..(g.phi_range[1] * d),
            (g.rate_range[0] * d)..(g.rate_range[1] * d),
        ),
        None => {
            let r = pts.iter().fold(1.0f64, |m, q| m.max(q.2.abs()));
            ((-1.3 * pv)..(1.3 * pv), (-1.1 * r)..(1.1 * r))
        }
    };
    let (xlo, xhi, ylo, yhi) = (xr.start, xr.end, yr.start, yr.end);
    let mut phase = ChartBuilder::on(&bottom)
        .margin(14)
        .x_label_area_size(50)
        .y_label_area_size(75)
        .build_cartesian_2d(xr, yr)?;
    phase
        .configure_mesh()
        .x_desc("roll angle (deg)")
        .y_desc("roll rate (deg/s)")
        .axis_desc_style(font(AXIS_DESC_PX))
        .label_style(font(LABEL_PX))
        .light_line_style(WHITE)
        .draw()?;
    if let Some((g, safe)) = p.basin {
        let (dx, dy) = (
            (g.phi_range[1] - g.phi_range[0]) * d / g.n_phi as f64,
            (g.rate_range[1] - g.rate_range[0]) * d / g.n_rate as f64,
        );
        let light = RGBColor(200, 222, 240);
        phase.draw_series(safe.iter().enumerate().filter(|(_, s)| **s).map(|(k, _)| {
            let (j, i) = (k / g.n_phi, k % g.n_phi);
            let x = g.phi_range[0] * d + i as f64 * dx;
            let y = g.rate_range[0] * d + j as f64 * dy;
            Rectangle::new([(x, y), (x + dx, y + dy)], light.filled())
        }))?;
    }
    let inside = |q: &&(f64, f64, f64)| q.1 >= xlo && q.1 <= xhi && q.2 >= ylo && q.2 <= yhi;
    phase.draw_series(LineSeries::new(
        pts.iter().filter(inside).map(|q| (q.1, q.2)),
        SEA_MEAN.stroke_width(1),
    ))?;
    // The start as a filled dot, the last state (capsize or end) as a ring.
    let start = (p.start[0] * d, p.start[1] * d);
    phase.draw_series(std::iter::once(plotters::element::Circle::new(
        start,
        6,
        capsize_colour.filled(),
    )))?;
    if let Some(last) = pts.last().filter(|q| inside(q)) {
        phase.draw_series(std::iter::once(plotters::element::Circle::new(
            (last.1, last.2),
            6,
            capsize_colour.stroke_width(2),
        )))?;
    }
    for (i, line) in lines.iter().enumerate() {
        caption.draw(&plotters::element::Text::new(
            line.to_string(),
            (20, 6 + 22 * i as i32),
            font(CAPTION_PX),
        ))?;
    }
    root.present()?;
    Ok(())
}
