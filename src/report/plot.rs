//! PNG pictures (plotters, bitmap backend, embedded DejaVu Sans font: no system fonts needed).
//!
//! Owns the pictures of docs/cli.md, one room each: the basin picture per wave height (paper
//! Figs. 7-15, colours of docs/method.md section 5) in `basin`, the survivability curves (paper
//! Fig. 16) in `survivability`, the GZ curves in `gz`, the sweep comparison in `sweep`, and the
//! diagram, KG-limit, weather, polar and irregular-sea pictures. This file holds what they share:
//! the embedded font, sizes, colours and palettes, legends, axes, markers and the clipped
//! percent chart. Every function renders into an in-memory RGB buffer and returns PNG bytes;
//! writing the file (atomically) is the caller's job.

use std::error::Error as StdError;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Rectangle, Text};
use plotters::prelude::{
    BitMapBackend, ChartBuilder, DashedLineSeries, DrawingArea, IntoDrawingArea,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{BLACK, Color, FontStyle, IntoFont, RGBColor, ShapeStyle, TextStyle, WHITE};

mod basin;
mod diagram;
mod gz;
mod hydrostatics;
mod kg_limit;
pub mod polar;
pub mod sea;
mod survivability;
mod sweep;
mod weather;

pub use basin::{BASIN_SIZE, BasinPicture, basin_png};
pub use diagram::diagram_png;
pub use gz::{GzPicture, GzWind, gz_png};
pub use hydrostatics::{HYDROSTATICS_SIZE, HydrostaticsPicture, hydrostatics_png};
pub use kg_limit::{KgLimitPicture, kg_limit_png};
pub use survivability::survivability_png;
pub use sweep::sweep_png;
pub use weather::{WeatherPicture, weather_png};

use super::raster::{self, Clip, Mapping, Stroke};
use crate::{Error, Result};

/// Cell safe for neither ship (docs/method.md section 5: white).
pub const CAPSIZE_BOTH: RGBColor = RGBColor(255, 255, 255);
/// Cell safe for the real ship only (green).
pub const REAL_ONLY: RGBColor = RGBColor(77, 175, 74);
/// Cell safe for both ships (blue).
pub const SAFE_BOTH: RGBColor = RGBColor(55, 126, 184);
/// Cell safe for the IMO minimum ship only (red).
pub const IMO_ONLY: RGBColor = RGBColor(228, 26, 28);

/// The colours of the four basin classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Palette {
    /// Hasanudin & Chen's colours: white, green, blue, red (docs/method.md 5).
    #[default]
    Paper,
    /// Okabe & Ito's colour-blind-safe colours: white, yellow, blue, vermillion. Green and red,
    /// which protanopes and deuteranopes confuse, are replaced by colours that differ in
    /// lightness as well as hue, so the classes also survive a grey-scale print.
    ColourBlind,
}

impl Palette {
    /// Colours of the classes in legend order: safe for both, real only, IMO only, neither.
    pub fn class_colours(self) -> [RGBColor; 4] {
        match self {
            Palette::Paper => [SAFE_BOTH, REAL_ONLY, IMO_ONLY, CAPSIZE_BOTH],
            Palette::ColourBlind => [
                RGBColor(0, 114, 178),
                RGBColor(240, 228, 66),
                RGBColor(213, 94, 0),
                CAPSIZE_BOTH,
            ],
        }
    }

    /// Name as written in outputs (`paper`, `colourblind`).
    pub fn id(self) -> &'static str {
        match self {
            Palette::Paper => "paper",
            Palette::ColourBlind => "colourblind",
        }
    }
}

/// Width x height of the line charts (survivability, GZ, sweep), px.
pub const CHART_SIZE: (u32, u32) = (1000, 650);

/// The font family every text uses; the embedded DejaVu Sans is registered under this name.
const FONT: &str = "sans-serif";
const TITLE_PX: f64 = 22.0;
const AXIS_DESC_PX: f64 = 19.0;
const LABEL_PX: f64 = 17.0;
const LEGEND_PX: f64 = 17.0;
const CAPTION_PX: f64 = 16.0;
/// Width of the legend panel at the right of every picture, px: legends never cover data.
const LEGEND_W: u32 = 260;

const GREY: RGBColor = RGBColor(110, 110, 110);
const FRAME: RGBColor = RGBColor(40, 40, 40);
const LIMIT_COLOUR: RGBColor = RGBColor(213, 94, 0);
const BREAKING_COLOUR: RGBColor = RGBColor(0, 158, 115);
const REAL_GZ_COLOUR: RGBColor = RGBColor(0, 114, 178);
/// Okabe-Ito colours (colour-blind safe, readable in print), cycled over the sweep cases.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

type DrawResult<T> = std::result::Result<T, Box<dyn StdError>>;

/// Registers the embedded DejaVu Sans once per process; plotters' ab_glyph backend has no
/// system fonts to fall back on.
fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "the embedded DejaVu Sans font cannot be loaded".to_string())
        })
        .clone()
        .map_err(Error::Internal)
}

fn internal(what: &str, e: Box<dyn StdError>) -> Error {
    Error::Internal(format!("cannot draw {what}: {e}"))
}

fn font(px: f64) -> TextStyle<'static> {
    (FONT, px).into_font().color(&BLACK)
}

/// Encodes an RGB8 buffer as PNG: deflate level 1 with the "up" filter on every row. On the
/// pictures of an assessment this is 4 times faster than the crate's default (level 6, a filter
/// chosen per row) for files about 1.3 times larger (a 200 x 200 basin picture: 2.6 against
/// 12.7 ms, 64 against 48 kB), and the pixels are the same.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let png_err = |e: png::EncodingError| Error::Internal(format!("cannot encode png: {e}"));
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_deflate_compression(png::DeflateCompression::Level(1));
        encoder.set_filter(png::Filter::Up);
        let mut writer = encoder.write_header().map_err(png_err)?;
        writer.write_image_data(rgb).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
    }
    Ok(out)
}

/// How a legend entry is drawn.
#[derive(Clone, Copy)]
enum Mark {
    /// A line sample; `true` = dashed.
    Line(RGBColor, bool),
    /// A line with a circle marker.
    LineDot(RGBColor),
    /// A filled circle.
    Dot(RGBColor),
    /// A filled square with a dark outline (visible for white too).
    Swatch(RGBColor),
    /// A black ring around a white dot (`true`) or a solid black dot (an equilibrium on a basin).
    Ring(bool),
    /// A diagonal cross (a flagged point).
    Cross(RGBColor),
}

/// Draws a legend (one entry per mark, text lines under one another) in its own panel, so it
/// can never hide data.
fn draw_legend(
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
            Mark::Ring(hollow) => {
                area.draw(&Circle::new((24, cy), 7, BLACK.filled()))?;
                if hollow {
                    area.draw(&Circle::new((24, cy), 4, WHITE.filled()))?;
                }
            }
            Mark::Cross(c) => {
                let s = c.stroke_width(3);
                area.draw(&PathElement::new(vec![(16, cy - 8), (32, cy + 8)], s))?;
                area.draw(&PathElement::new(vec![(16, cy + 8), (32, cy - 8)], s))?;
            }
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
fn wrap_text(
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

fn span(lo: f64, hi: f64) -> std::ops::Range<f64> {
    if hi > lo {
        lo..hi
    } else {
        (lo - 0.5)..(hi + 0.5)
    }
}

/// A chart with f64 axes on the bitmap backend.
type XyChart<'c, 'b> = plotters::chart::ChartContext<
    'c,
    BitMapBackend<'b>,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf64,
    >,
>;

/// The chart of a heel-angle picture (gz, weather): whole degrees along x, a lever in m along y
/// to two decimals (cm, and no "-0.00" from the rounding of the zero tick), on the light grid.
fn heel_chart<'c, 'b>(
    area: &'c DrawingArea<BitMapBackend<'b>, Shift>,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &str,
    y_desc: &str,
) -> DrawResult<XyChart<'c, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .margin_top(36)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_desc(y_desc)
        .y_label_formatter(&|v| format!("{:.2}", if v.abs() < 1e-9 { 0.0 } else { *v }))
        .axis_desc_style(font(AXIS_DESC_PX))
        .label_style(font(LABEL_PX))
        .light_line_style(WHITE)
        .bold_line_style(light_grid())
        .draw()?;
    Ok(chart)
}

/// The chart of a phase-plane picture (basin, sea): roll angle along x and roll rate along y,
/// both in whole degrees, with no grid over the cells.
fn phase_chart<'c, 'b>(
    area: &'c DrawingArea<BitMapBackend<'b>, Shift>,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &str,
    y_desc: &str,
) -> DrawResult<XyChart<'c, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(55)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style(font(AXIS_DESC_PX))
        .label_style(font(LABEL_PX))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()?;
    Ok(chart)
}

/// Vertical dashed markers at the given x over the whole y range, each labelled in the strip
/// above the plot (never over data): the lower one's label ends at its line, the higher one's
/// starts at it, and labels are pushed apart when they would still touch.
fn vertical_markers(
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
    // (left, right, row) of each label; row 1 sits above row 0, for labels that would
    // otherwise be pushed away from their line.
    let mut placed: Vec<(i32, i32, i32)> = Vec::with_capacity(n);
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
        let right_of = |row: i32| {
            placed
                .iter()
                .filter(|p| p.2 == row)
                .map(|p| p.1 + 10)
                .max()
                .unwrap_or(i32::MIN)
        };
        let row = if left >= right_of(0) || left < right_of(1) {
            0
        } else {
            1
        };
        left = left.max(right_of(row)).min((panel_w - w).max(0));
        placed.push((left, left + w, row));
    }
    for ((_, label, colour), (left, _, row)) in markers.iter().zip(placed) {
        let style = font(LABEL_PX)
            .color(colour)
            .pos(Pos::new(HPos::Left, VPos::Center));
        let y = strip_y - row * (LABEL_PX as i32 + 2);
        panel.draw(&Text::new(label.clone(), (left, y), style))?;
    }
    Ok(())
}

/// The pixel mapping of a chart's data coordinates and its plotting area, for the
/// anti-aliased strokes of [`raster`], which sit exactly where plotters would put them (its
/// pixel i covers [i, i + 1), so its coordinates are shifted to pixel centres).
fn raster_frame(chart: &XyChart<'_, '_>) -> (Mapping, Clip) {
    let (xs, ys) = (chart.x_range(), chart.y_range());
    let centre = |p: (i32, i32)| (p.0 as f64 + 0.5, p.1 as f64 + 0.5);
    let lo = (xs.start, ys.start);
    let hi = (xs.end, ys.end);
    let mapping = Mapping::through(
        (lo, centre(chart.backend_coord(&lo))),
        (hi, centre(chart.backend_coord(&hi))),
    );
    let (px, py) = chart.plotting_area().get_pixel_range();
    let clip = Clip {
        x0: px.start,
        x1: px.end,
        y0: py.start,
        y1: py.end,
    };
    (mapping, clip)
}

fn rgb(c: RGBColor) -> (u8, u8, u8) {
    (c.0, c.1, c.2)
}

/// Common frame of the line charts: title, chart area, legend panel, caption strip.
struct ChartLayout<'a> {
    chart: DrawingArea<BitMapBackend<'a>, Shift>,
    legend: DrawingArea<BitMapBackend<'a>, Shift>,
    caption: DrawingArea<BitMapBackend<'a>, Shift>,
}

fn chart_layout<'a>(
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

/// Consecutive runs of defined points, one polyline each: an undefined value (None or not
/// finite: a level not reached, a requirement that does not limit) leaves a gap, never a line
/// across it.
fn runs(points: &[(f64, Option<f64>)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for &(x, y) in points {
        match y.filter(|v| v.is_finite()) {
            Some(y) => out.last_mut().expect("never empty").push((x, y)),
            None => {
                if !out.last().expect("never empty").is_empty() {
                    out.push(Vec::new());
                }
            }
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

fn light_grid() -> ShapeStyle {
    RGBColor(225, 225, 225).stroke_width(1)
}

/// Shown instead of curves when no survivability value is finite: with an empty reference
/// basin every percentage divides by zero.
const UNDEFINED_NOTE: &str =
    "survivability undefined: the IMO minimum ship has no safe cell (empty reference basin)";

/// One line of a percent chart: points (non-finite ones leave gaps), style and legend text.
struct Curve {
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    width: u32,
    legend: Vec<String>,
}

/// What a percent-against-wave-height chart (survivability, sweep) shows.
struct PercentChart<'a> {
    title: &'a str,
    y_desc: &'a str,
    /// The x axis title.
    x_desc: &'a str,
    /// Smallest and largest wave height, m: the x axis, also when no value is finite.
    heights: (f64, f64),
    curves: Vec<Curve>,
    /// Vertical markers: (H, label above the plot, colour).
    markers: Vec<(f64, String, RGBColor)>,
    /// Legend entries after the curves and the 100 % line.
    legend_tail: Vec<(Mark, Vec<String>)>,
    caption: String,
}

fn finite_point(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

/// Smallest and largest finite value, or `None` when there is none.
fn finite_extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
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
fn render_percent_chart(c: &PercentChart) -> DrawResult<Vec<u8>> {
    let (w, h) = CHART_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let finite_y = c
        .curves
        .iter()
        .flat_map(|k| k.points.iter().filter(|p| finite_point(p)).map(|p| p.1));
    let y_max_data = finite_y.clone().fold(0.0, f64::max);
    let defined = finite_y.count() > 0;
    let y_top = (y_max_data * 1.05).max(110.0);
    let mut strokes = Vec::new();
    let clip = {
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
            .x_desc(c.x_desc)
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
        let (mapping, clip) = raster_frame(&chart);
        for curve in &c.curves {
            // Non-finite points stay non-finite after the mapping and split the stroke.
            strokes.push(Stroke {
                marker_radius: 4.5,
                ..Stroke::line(
                    mapping.map_all(&curve.points),
                    curve.width as f64,
                    rgb(curve.colour),
                )
            });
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
        clip
    };
    raster::paint(&mut buf, w, clip, &strokes);
    Ok(buf)
}

const FLOODING_COLOUR: RGBColor = RGBColor(120, 60, 160);
/// Opacity of the shaded criterion areas.
const AREA_ALPHA: f64 = 0.35;

/// `c` at opacity `a` over white, for legend swatches of translucent fills.
fn over_white(c: RGBColor, a: f64) -> RGBColor {
    let mix = |v: u8| (v as f64 * a + 255.0 * (1.0 - a)).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// PNG decoding and pixel access for the picture tests of every room.
#[cfg(test)]
mod test_png {
    use plotters::style::RGBColor;

    /// Decodes PNG bytes into (width, height, RGB8 pixels).
    pub(super) fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().expect("valid png header");
        let mut buf = vec![0; reader.output_buffer_size().expect("buffer size")];
        let info = reader.next_frame(&mut buf).expect("valid png data");
        assert_eq!(info.color_type, png::ColorType::Rgb);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    pub(super) fn pixel(rgb: &[u8], width: u32, x: i32, y: i32) -> RGBColor {
        let o = (y as usize * width as usize + x as usize) * 3;
        RGBColor(rgb[o], rgb[o + 1], rgb[o + 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_legend_text_is_wrapped_not_cut() {
        // Every wrapped line fits the 196 px text column and the words survive in order.
        ensure_font().expect("font");
        let mut buf = vec![255u8; 300 * 100 * 3];
        let area = BitMapBackend::with_buffer(&mut buf, (300, 100)).into_drawing_area();
        let style = font(LEGEND_PX);
        let text = "bilge_keel.breadth_ratio = 0.025, bilge_keel.length_ratio = 0.25";
        let lines = wrap_text(&area, text, &style, 196).expect("wrap");
        assert!(lines.len() >= 3, "{lines:?}");
        for l in &lines {
            let w = area.estimate_text_size(l, &style).expect("size").0;
            assert!(w <= 196, "{l}: {w} px");
        }
        assert_eq!(lines.concat().replace(' ', ""), text.replace(' ', ""));
    }
}
