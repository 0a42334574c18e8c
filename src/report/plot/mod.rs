//! PNG pictures (plotters, bitmap backend, embedded DejaVu Sans font: no system fonts needed).
//!
//! Owns the four pictures of interface.md: the basin picture per wave height (paper Figs. 7-15,
//! colours of method.md section 5), the survivability curves (paper Fig. 16), the GZ curves and
//! the sweep comparison. Every function renders into an in-memory RGB buffer and returns PNG
//! bytes; writing the file (atomically) is the caller's job.

mod basin;
mod charts;
mod gz;
#[cfg(test)]
mod tests;

pub use basin::{BasinPicture, CAPSIZE_BOTH, IMO_ONLY, REAL_ONLY, SAFE_BOTH, basin_png};
pub use charts::{survivability_png, sweep_png};
pub use gz::gz_png;

use std::error::Error as StdError;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Rectangle, Text};
use plotters::prelude::{BitMapBackend, DashedLineSeries, DrawingArea};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{BLACK, Color, FontStyle, IntoFont, RGBColor, ShapeStyle, TextStyle, WHITE};

use crate::{Error, Result};
/// Width x height of the basin picture, px.
pub const BASIN_SIZE: (u32, u32) = (900, 800);
/// Width x height of the line charts (survivability, GZ, sweep), px.
pub const CHART_SIZE: (u32, u32) = (1000, 650);

/// The font family every text uses; the embedded DejaVu Sans is registered under this name.
pub(crate) const FONT: &str = "sans-serif";
pub(crate) const TITLE_PX: f64 = 22.0;
pub(crate) const AXIS_DESC_PX: f64 = 19.0;
pub(crate) const LABEL_PX: f64 = 17.0;
pub(crate) const LEGEND_PX: f64 = 17.0;
pub(crate) const CAPTION_PX: f64 = 16.0;
/// Width of the legend panel at the right of every picture, px: legends never cover data.
pub(crate) const LEGEND_W: u32 = 260;

pub(crate) const GREY: RGBColor = RGBColor(110, 110, 110);
pub(crate) const FRAME: RGBColor = RGBColor(40, 40, 40);
pub(crate) const TOTAL_COLOUR: RGBColor = RGBColor(0, 114, 178);
pub(crate) const COVERED_COLOUR: RGBColor = RGBColor(230, 159, 0);
pub(crate) const MEAN_COLOUR: RGBColor = RGBColor(0, 0, 0);
pub(crate) const LIMIT_COLOUR: RGBColor = RGBColor(213, 94, 0);
pub(crate) const REAL_GZ_COLOUR: RGBColor = RGBColor(0, 114, 178);
pub(crate) const IMO_GZ_COLOUR: RGBColor = RGBColor(213, 94, 0);
/// Okabe-Ito colours (colour-blind safe, readable in print), cycled over the sweep cases.
pub(crate) const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

pub(crate) type DrawResult<T> = std::result::Result<T, Box<dyn StdError>>;

/// Registers the embedded DejaVu Sans once per process; plotters' ab_glyph backend has no
/// system fonts to fall back on.
pub(crate) fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "the embedded DejaVu Sans font cannot be loaded".to_string())
        })
        .clone()
        .map_err(Error::Internal)
}

pub(crate) fn internal(what: &str, e: Box<dyn StdError>) -> Error {
    Error::Internal(format!("cannot draw {what}: {e}"))
}

pub(crate) fn font(px: f64) -> TextStyle<'static> {
    (FONT, px).into_font().color(&BLACK)
}

/// Encodes an RGB8 buffer as PNG.
pub(crate) fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let png_err = |e: png::EncodingError| Error::Internal(format!("cannot encode png: {e}"));
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(png_err)?;
        writer.write_image_data(rgb).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
    }
    Ok(out)
}

/// How a legend entry is drawn.
#[derive(Clone, Copy)]
pub(crate) enum Mark {
    /// A line sample; `true` = dashed.
    Line(RGBColor, bool),
    /// A line with a circle marker.
    LineDot(RGBColor),
    /// A filled circle.
    Dot(RGBColor),
    /// A filled square with a dark outline (visible for white too).
    Swatch(RGBColor),
}

/// Draws a legend (one entry per mark, text lines under one another) in its own panel, so it
/// can never hide data.
pub(crate) fn draw_legend(
    area: &DrawingArea<BitMapBackend, Shift>,
    top: i32,
    entries: &[(Mark, Vec<String>)],
) -> DrawResult<()> {
    let style = font(LEGEND_PX);
    let line_h = (LEGEND_PX * 1.3) as i32;
    let (range_x, _) = area.get_pixel_range();
    let max_text = range_x.end - range_x.start - 64;
    let mut y = top;
    for (mark, lines) in entries {
        let cy = y + line_h / 2;
        match *mark {
            Mark::Line(c, dashed) => {
                let s = c.stroke_width(3);
                if dashed {
                    area.draw(&PathElement::new(vec![(8, cy), (20, cy)], s))?;
                    area.draw(&PathElement::new(vec![(28, cy), (40, cy)], s))?;
                } else {
                    area.draw(&PathElement::new(vec![(8, cy), (40, cy)], s))?;
                }
            }
            Mark::LineDot(c) => {
                area.draw(&PathElement::new(
                    vec![(8, cy), (40, cy)],
                    c.stroke_width(3),
                ))?;
                area.draw(&Circle::new((24, cy), 5, c.filled()))?;
            }
            Mark::Dot(c) => area.draw(&Circle::new((24, cy), 6, c.filled()))?,
            Mark::Swatch(c) => {
                area.draw(&Rectangle::new([(12, cy - 9), (36, cy + 9)], c.filled()))?;
                area.draw(&Rectangle::new(
                    [(12, cy - 9), (36, cy + 9)],
                    FRAME.stroke_width(1),
                ))?;
            }
        }
        for line in lines {
            for text in wrap_text(area, line, &style, max_text)? {
                let anchor = style.pos(Pos::new(HPos::Left, VPos::Center));
                area.draw(&Text::new(text, (50, y + line_h / 2), anchor))?;
                y += line_h;
            }
        }
        y += line_h / 2;
    }
    Ok(())
}

/// Breaks `text` at spaces into lines no wider than `max_px`; a single word that is still too
/// wide is broken between characters, so nothing is lost and nothing leaves the panel.
pub(crate) fn wrap_text(
    area: &DrawingArea<BitMapBackend, Shift>,
    text: &str,
    style: &TextStyle,
    max_px: i32,
) -> DrawResult<Vec<String>> {
    let width = |s: &str| -> DrawResult<i32> { Ok(area.estimate_text_size(s, style)?.0 as i32) };
    let mut lines = Vec::new();
    let mut current = String::new();
    for word in text.split_whitespace() {
        let candidate = if current.is_empty() {
            word.to_string()
        } else {
            format!("{current} {word}")
        };
        if width(&candidate)? <= max_px {
            current = candidate;
            continue;
        }
        if !current.is_empty() {
            lines.push(std::mem::take(&mut current));
        }
        for ch in word.chars() {
            let mut next = current.clone();
            next.push(ch);
            if !current.is_empty() && width(&next)? > max_px {
                lines.push(std::mem::take(&mut current));
                next = ch.to_string();
            }
            current = next;
        }
    }
    if !current.is_empty() || lines.is_empty() {
        lines.push(current);
    }
    Ok(lines)
}

/// Axis range `lo..hi` padded when degenerate.
pub(crate) fn span(lo: f64, hi: f64) -> std::ops::Range<f64> {
    if hi > lo {
        lo..hi
    } else {
        (lo - 0.5)..(hi + 0.5)
    }
}

/// A chart with f64 axes on the bitmap backend.
pub(crate) type XyChart<'c, 'b> = plotters::chart::ChartContext<
    'c,
    BitMapBackend<'b>,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf64,
    >,
>;

/// Vertical dashed markers at the given x over the whole y range, each labelled in the strip
/// above the plot (never over data): the lower one's label ends at its line, the higher one's
/// starts at it, and labels are pushed apart when they would still touch.
pub(crate) fn vertical_markers(
    chart: &mut XyChart<'_, '_>,
    panel: &DrawingArea<BitMapBackend, Shift>,
    markers: &[(f64, String, RGBColor)],
) -> DrawResult<()> {
    let ys = chart.y_range();
    let mut markers: Vec<&(f64, String, RGBColor)> = markers.iter().collect();
    markers.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (base_x, base_y) = panel.get_base_pixel();
    let panel_w = panel.dim_in_pixel().0 as i32;
    let (_, py) = chart.plotting_area().get_pixel_range();
    let strip_y = py.start - base_y - 15;
    let n = markers.len();
    let mut placed: Vec<(i32, i32)> = Vec::with_capacity(n);
    for (k, (x, label, colour)) in markers.iter().enumerate() {
        chart.draw_series(DashedLineSeries::new(
            vec![(*x, ys.start), (*x, ys.end)],
            8,
            6,
            colour.stroke_width(2),
        ))?;
        let style = font(LABEL_PX);
        let w = panel.estimate_text_size(label, &style)?.0 as i32;
        let px = chart.backend_coord(&(*x, ys.end)).0 - base_x;
        let mut left = match (n, k) {
            (1, _) => px - w / 2,
            (_, 0) => px - 5 - w,
            _ => px + 5,
        };
        left = left.clamp(0, (panel_w - w).max(0));
        if let Some(&(_, prev_right)) = placed.last() {
            left = left.max(prev_right + 10);
        }
        placed.push((left, left + w));
    }
    for ((_, label, colour), (left, _)) in markers.iter().zip(placed) {
        let style = font(LABEL_PX)
            .color(colour)
            .pos(Pos::new(HPos::Left, VPos::Center));
        panel.draw(&Text::new(label.clone(), (left, strip_y), style))?;
    }
    Ok(())
}

/// Common frame of the line charts: title, chart area, legend panel, caption strip.
pub(crate) struct ChartLayout<'a> {
    pub(crate) chart: DrawingArea<BitMapBackend<'a>, Shift>,
    pub(crate) legend: DrawingArea<BitMapBackend<'a>, Shift>,
    pub(crate) caption: DrawingArea<BitMapBackend<'a>, Shift>,
}

pub(crate) fn chart_layout<'a>(
    root: &DrawingArea<BitMapBackend<'a>, Shift>,
    title: &str,
) -> DrawResult<ChartLayout<'a>> {
    root.fill(&WHITE)?;
    let body = root.titled(title, font(TITLE_PX))?;
    let (body, caption) = body.split_vertically(body.dim_in_pixel().1 - 34);
    let (chart, legend) = body.split_horizontally(CHART_SIZE.0 - LEGEND_W);
    Ok(ChartLayout {
        chart,
        legend,
        caption,
    })
}

pub(crate) fn light_grid() -> ShapeStyle {
    RGBColor(225, 225, 225).stroke_width(1)
}
