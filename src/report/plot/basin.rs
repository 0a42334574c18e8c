//! The basin picture of one wave height (paper Figs. 7-15), in the four colours of
//! docs/method.md, "Safe basin".

use std::f64::consts::PI;

use plotters::element::{Rectangle, Text};
use plotters::prelude::{BitMapBackend, ChartBuilder, IntoDrawingArea};
use plotters::style::{Color, RGBColor, WHITE};

use super::*;
use crate::basin::Grid;
use crate::{Error, Result};
/// Cell safe for neither ship (method.md section 5: white).
pub const CAPSIZE_BOTH: RGBColor = RGBColor(255, 255, 255);
/// Cell safe for the real ship only (green).
pub const REAL_ONLY: RGBColor = RGBColor(77, 175, 74);
/// Cell safe for both ships (blue).
pub const SAFE_BOTH: RGBColor = RGBColor(55, 126, 184);
/// Cell safe for the IMO minimum ship only (red).
pub const IMO_ONLY: RGBColor = RGBColor(228, 26, 28);

/// Everything the basin picture of one wave height shows.
#[derive(Debug, Clone, Copy)]
pub struct BasinPicture<'a> {
    /// Ship name, for the title.
    pub ship_name: &'a str,
    /// Wave height H, m.
    pub wave_height: f64,
    /// The grid both safe arrays live on.
    pub grid: Grid,
    /// Real ship's safe cells, index `j * n_phi + i` (row j = rate from the lowest up).
    pub real_safe: &'a [bool],
    /// IMO minimum ship's safe cells, same indexing.
    pub imo_safe: &'a [bool],
    /// Which IMO basin is compared (e.g. "IMO minimum ship, calm water").
    pub imo_label: &'a str,
    /// The forcing convention (e.g. "M0 cos(omega t), T = 7.8 s").
    pub forcing: &'a str,
}

/// The plotting-area pixel rectangle of a basin picture (half-open ranges), for the tests.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PixelFrame {
    pub(crate) x0: i32,
    pub(crate) x1: i32,
    pub(crate) y0: i32,
    pub(crate) y1: i32,
}

/// The four cell classes of method.md section 5, in legend order.
pub(crate) fn classify(real: bool, imo: bool) -> usize {
    match (real, imo) {
        (true, true) => 0,
        (true, false) => 1,
        (false, true) => 2,
        (false, false) => 3,
    }
}
pub(crate) const CLASS_COLOURS: [RGBColor; 4] = [SAFE_BOTH, REAL_ONLY, IMO_ONLY, CAPSIZE_BOTH];
pub(crate) const CLASS_NAMES: [&str; 4] = [
    "safe for both ships",
    "safe for the real ship only",
    "safe for the IMO minimum ship only",
    "capsize for both ships",
];

/// Percent of the cells in each class, in the order of [`CLASS_COLOURS`].
pub(crate) fn class_shares(real: &[bool], imo: &[bool]) -> [f64; 4] {
    let mut counts = [0usize; 4];
    for (&r, &m) in real.iter().zip(imo) {
        counts[classify(r, m)] += 1;
    }
    let n = real.len().max(1) as f64;
    counts.map(|c| 100.0 * c as f64 / n)
}

pub(crate) fn check_grid(p: &BasinPicture) -> Result<()> {
    let g = &p.grid;
    let n = g.n_phi.saturating_mul(g.n_rate);
    if g.n_phi == 0 || g.n_rate == 0 {
        return Err(Error::Internal(format!(
            "basin picture: empty grid {} x {}",
            g.n_phi, g.n_rate
        )));
    }
    if p.real_safe.len() != n || p.imo_safe.len() != n {
        return Err(Error::Internal(format!(
            "basin picture: safe arrays have {} (real) and {} (imo) cells, the grid {} x {} has {n}",
            p.real_safe.len(),
            p.imo_safe.len(),
            g.n_phi,
            g.n_rate
        )));
    }
    let ok = |r: [f64; 2]| r[0].is_finite() && r[1].is_finite() && r[1] > r[0];
    if !ok(g.phi_range) || !ok(g.rate_range) {
        return Err(Error::Internal(format!(
            "basin picture: grid ranges {:?} x {:?} must be finite and increasing",
            g.phi_range, g.rate_range
        )));
    }
    Ok(())
}

/// Renders the basin picture into RGB pixels; returns them with the plotting-area rectangle.
pub(crate) fn render_basin(p: &BasinPicture) -> DrawResult<(Vec<u8>, PixelFrame)> {
    ensure_font()?;
    let (w, h) = BASIN_SIZE;
    let g = p.grid;
    let mut buf = vec![255u8; (w * h * 3) as usize];

    let shares = class_shares(p.real_safe, p.imo_safe);

    let to_deg = 180.0 / PI;
    let xr = (g.phi_range[0] * to_deg)..(g.phi_range[1] * to_deg);
    let yr = (g.rate_range[0] * to_deg)..(g.rate_range[1] * to_deg);

    let frame = {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let title = format!("{}: safe basins, H = {:.2} m", p.ship_name, p.wave_height);
        let body = root.titled(&title, font(TITLE_PX))?;
        let (body, caption) = body.split_vertically(body.dim_in_pixel().1 - 56);
        let (chart_area, legend_area) = body.split_horizontally(w - LEGEND_W);

        let mut chart = ChartBuilder::on(&chart_area)
            .margin(12)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(xr, yr)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("roll angle (deg)")
            .y_desc("roll rate (deg/s)")
            .axis_desc_style(font(AXIS_DESC_PX))
            .label_style(font(LABEL_PX))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()?;
        let (px, py) = chart.plotting_area().get_pixel_range();

        let entries: Vec<(Mark, Vec<String>)> = (0..4)
            .map(|k| {
                (
                    Mark::Swatch(CLASS_COLOURS[k]),
                    vec![
                        CLASS_NAMES[k].to_string(),
                        format!("{:.1} % of the grid", shares[k]),
                    ],
                )
            })
            .collect();
        draw_legend(&legend_area, py.start + 10, &entries)?;

        let cap = font(CAPTION_PX);
        caption.draw(&Text::new(
            format!("forcing: {}", p.forcing),
            (20, 6),
            cap.clone(),
        ))?;
        caption.draw(&Text::new(
            format!(
                "reference: {}; grid {} x {} cells",
                p.imo_label, g.n_phi, g.n_rate
            ),
            (20, 30),
            cap,
        ))?;
        root.present()?;
        PixelFrame {
            x0: px.start,
            x1: px.end,
            y0: py.start,
            y1: py.end,
        }
    };

    // Cells straight into the pixels: one pass over the plotting area, colour of the cell under
    // each pixel centre (40 000 plotters rectangles would be slower and overlap at the edges).
    let (pw, ph) = ((frame.x1 - frame.x0) as f64, (frame.y1 - frame.y0) as f64);
    let cols: Vec<usize> = (frame.x0..frame.x1)
        .map(|x| ((((x - frame.x0) as f64 + 0.5) / pw * g.n_phi as f64) as usize).min(g.n_phi - 1))
        .collect();
    for y in frame.y0..frame.y1 {
        let from_top =
            ((((y - frame.y0) as f64 + 0.5) / ph * g.n_rate as f64) as usize).min(g.n_rate - 1);
        let j = g.n_rate - 1 - from_top;
        let row = (y as usize * w as usize + frame.x0 as usize) * 3;
        for (k, &i) in cols.iter().enumerate() {
            let idx = j * g.n_phi + i;
            let c = CLASS_COLOURS[classify(p.real_safe[idx], p.imo_safe[idx])];
            let o = row + 3 * k;
            buf[o..o + 3].copy_from_slice(&[c.0, c.1, c.2]);
        }
    }

    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.draw(&Rectangle::new(
            [(frame.x0 - 1, frame.y0 - 1), (frame.x1, frame.y1)],
            FRAME.stroke_width(1),
        ))?;
        root.present()?;
    }
    Ok((buf, frame))
}

/// The basin picture of one wave height (interface.md `basin_H{h:.2}m.png`): each grid cell in
/// the paper's colours (white capsize for both, green real ship only, blue both, red IMO
/// minimum ship only), axes in deg and deg/s, a legend with each class's share of the grid and
/// the forcing convention as caption.
pub fn basin_png(p: &BasinPicture) -> Result<Vec<u8>> {
    check_grid(p)?;
    ensure_font()?;
    let (rgb, _) = render_basin(p).map_err(|e| internal("the basin picture", e))?;
    encode_png(&rgb, BASIN_SIZE)
}
