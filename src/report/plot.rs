//! PNG pictures (plotters, bitmap backend, embedded DejaVu Sans font: no system fonts needed).
//!
//! Owns the four pictures of docs/cli.md: the basin picture per wave height (paper Figs. 7-15,
//! colours of docs/method.md section 5), the survivability curves (paper Fig. 16), the GZ curves and
//! the sweep comparison. Every function renders into an in-memory RGB buffer and returns PNG
//! bytes; writing the file (atomically) is the caller's job.

mod kg_limit;

pub use kg_limit::{KgLimitPicture, kg_limit_png};

use std::error::Error as StdError;
use std::f64::consts::PI;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Rectangle, Text};
use plotters::prelude::{
    BitMapBackend, ChartBuilder, DashedLineSeries, DrawingArea, IntoDrawingArea, LineSeries,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{BLACK, Color, FontStyle, IntoFont, RGBColor, ShapeStyle, TextStyle, WHITE};

mod diagram;
pub mod polar;
pub mod sea;
pub use diagram::diagram_png;
mod weather;
pub use weather::{WeatherPicture, weather_png};

use super::raster::{self, Clip, Mapping, Stroke};
use crate::basin::Grid;
use crate::stability::criteria::{self, CriteriaReport};
use crate::stability::gz::GzCurve;
use crate::study::survival::SurvivabilityRow;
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

/// Width x height of the basin picture, px.
pub const BASIN_SIZE: (u32, u32) = (900, 800);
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
const TOTAL_COLOUR: RGBColor = RGBColor(0, 114, 178);
const COVERED_COLOUR: RGBColor = RGBColor(230, 159, 0);
const MEAN_COLOUR: RGBColor = RGBColor(0, 0, 0);
const LIMIT_COLOUR: RGBColor = RGBColor(213, 94, 0);
const BREAKING_COLOUR: RGBColor = RGBColor(0, 158, 115);
const REAL_GZ_COLOUR: RGBColor = RGBColor(0, 114, 178);
const IMO_GZ_COLOUR: RGBColor = RGBColor(213, 94, 0);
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
    /// Colours of the four classes.
    pub palette: Palette,
    /// Equilibria to mark at zero roll rate (roll angle rad, legend text, hollow), e.g. each
    /// ship's heel under a steady wind (`waves.wind = "steady"`): a hollow ring or a solid dot.
    pub equilibria: &'a [(f64, String, bool)],
}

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

/// Encodes an RGB8 buffer as PNG.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>> {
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

/// The plotting-area pixel rectangle of a basin picture (half-open ranges), for the tests.
#[derive(Debug, Clone, Copy)]
struct PixelFrame {
    x0: i32,
    x1: i32,
    y0: i32,
    y1: i32,
}

/// The four cell classes of docs/method.md section 5, in legend order.
fn classify(real: bool, imo: bool) -> usize {
    match (real, imo) {
        (true, true) => 0,
        (true, false) => 1,
        (false, true) => 2,
        (false, false) => 3,
    }
}
const CLASS_NAMES: [&str; 4] = [
    "safe for both ships",
    "safe for the real ship only",
    "safe for the IMO minimum ship only",
    "capsize for both ships",
];

/// Percent of the cells in each class, in the order of [`Palette::class_colours`].
fn class_shares(real: &[bool], imo: &[bool]) -> [f64; 4] {
    let mut counts = [0usize; 4];
    for (&r, &m) in real.iter().zip(imo) {
        counts[classify(r, m)] += 1;
    }
    let n = real.len().max(1) as f64;
    counts.map(|c| 100.0 * c as f64 / n)
}

fn check_grid(p: &BasinPicture) -> Result<()> {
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
fn render_basin(p: &BasinPicture) -> DrawResult<(Vec<u8>, PixelFrame)> {
    ensure_font()?;
    let (w, h) = BASIN_SIZE;
    let g = p.grid;
    let mut buf = vec![255u8; (w * h * 3) as usize];

    let shares = class_shares(p.real_safe, p.imo_safe);
    let colours = p.palette.class_colours();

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

        let mut entries: Vec<(Mark, Vec<String>)> = (0..4)
            .map(|k| {
                (
                    Mark::Swatch(colours[k]),
                    vec![
                        CLASS_NAMES[k].to_string(),
                        format!("{:.1} % of the grid", shares[k]),
                    ],
                )
            })
            .collect();
        for (_, text, hollow) in p.equilibria {
            entries.push((Mark::Ring(*hollow), vec![text.clone()]));
        }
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
            let c = colours[classify(p.real_safe[idx], p.imo_safe[idx])];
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
        // Equilibria: black, with a white centre when hollow, visible on every class colour.
        let (xr, yr) = (g.phi_range, g.rate_range);
        let y_zero = frame.y1 as f64 - (0.0 - yr[0]) / (yr[1] - yr[0]) * ph;
        for (phi, _, hollow) in p.equilibria {
            let x = frame.x0 as f64 + (phi - xr[0]) / (xr[1] - xr[0]) * pw;
            if (frame.x0 as f64..frame.x1 as f64).contains(&x)
                && (frame.y0 as f64..frame.y1 as f64).contains(&y_zero)
            {
                let at = (x.round() as i32, y_zero.round() as i32);
                root.draw(&Circle::new(at, 7, BLACK.filled()))?;
                if *hollow {
                    root.draw(&Circle::new(at, 4, WHITE.filled()))?;
                }
            }
        }
        root.present()?;
    }
    Ok((buf, frame))
}

/// The basin picture of one wave height (docs/cli.md `basin_H{h:.2}m.png`): each grid cell in
/// the paper's colours (white capsize for both, green real ship only, blue both, red IMO
/// minimum ship only), axes in deg and deg/s, a legend with each class's share of the grid and
/// the forcing convention as caption.
pub fn basin_png(p: &BasinPicture) -> Result<Vec<u8>> {
    check_grid(p)?;
    ensure_font()?;
    let (rgb, _) = render_basin(p).map_err(|e| internal("the basin picture", e))?;
    encode_png(&rgb, BASIN_SIZE)
}

/// Axis range `lo..hi` padded when degenerate.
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

fn render_survivability(
    ship_name: &str,
    rows: &[SurvivabilityRow],
    heights: (f64, f64),
    limiting_height: Option<f64>,
    zero_height: Option<f64>,
    breaking_height: Option<f64>,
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
    let mut caption = format!("reference: {reference}");
    if let Some(hb) = breaking_height.filter(|v| v.is_finite() && *v > 0.0) {
        if hb <= heights.1 {
            markers.push((hb, format!("waves break {hb:.2} m"), BREAKING_COLOUR));
            legend_tail.push((
                Mark::Line(BREAKING_COLOUR, true),
                vec!["breaking height".to_string(), "H = λ/7".to_string()],
            ));
        } else {
            caption.push_str(&format!(
                "; waves of this period break at H = λ/7 = {hb:.2} m, beyond the right edge"
            ));
        }
    }
    render_percent_chart(&PercentChart {
        x_desc: "wave height H (m)",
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
        caption,
    })
}

/// Survivability curves (docs/cli.md `survivability.png`, paper Fig. 16): total, covered and
/// mean percentages against wave height, the 100 % line and markers at the limiting height and
/// the height where the mean reaches zero, and the breaking height of the waves (on the axis
/// when it is at most a quarter beyond the highest row, otherwise stated in the caption).
pub fn survivability_png(
    ship_name: &str,
    rows: &[SurvivabilityRow],
    limiting_height: Option<f64>,
    zero_height: Option<f64>,
    breaking_height: Option<f64>,
    reference: &str,
) -> Result<Vec<u8>> {
    let mut heights = finite_extent(rows.iter().map(|r| r.wave_height_m)).ok_or_else(|| {
        Error::Internal("survivability picture: no row with a finite wave height".into())
    })?;
    if let Some(hb) = breaking_height.filter(|&hb| hb > heights.1 && hb <= 1.25 * heights.1) {
        heights.1 = hb;
    }
    ensure_font()?;
    let rgb = render_survivability(
        ship_name,
        rows,
        heights,
        limiting_height,
        zero_height,
        breaking_height,
        reference,
    )
    .map_err(|e| internal("the survivability picture", e))?;
    encode_png(&rgb, CHART_SIZE)
}

/// Everything the GZ picture shows.
#[derive(Debug, Clone, Copy)]
pub struct GzPicture<'a> {
    /// Ship name, for the title.
    pub ship_name: &'a str,
    /// The GZ table of the ship file, (heel rad, GZ m), if it gives one.
    pub table: Option<(&'a [f64], &'a [f64])>,
    /// The real ship's fitted (or given) polynomial.
    pub real: &'a GzCurve,
    /// The IMO minimum ship's polynomial.
    pub imo: &'a GzCurve,
    /// GM, m: the slope of GZ at upright, drawn as the tangent reaching GM at 1 rad.
    pub gm: f64,
    /// Flooding angle, rad, if the ship file gives one (caps the area criteria).
    pub flooding_angle: Option<f64>,
    /// The criteria check, whose area values label the shaded areas.
    pub criteria: Option<&'a CriteriaReport>,
    /// The wind levers of the weather criterion, if the ship file gives `[wind]`.
    pub wind: Option<GzWind>,
}

/// The wind levers drawn on the GZ picture (IS Code 2008 A 2.3).
#[derive(Debug, Clone, Copy)]
pub struct GzWind {
    /// Steady wind lever lw1, m.
    pub lw1: f64,
    /// Gust lever lw2 = 1.5 lw1, m.
    pub lw2: f64,
    /// Heel under the steady wind (first intercept of lw1 with GZ), rad.
    pub phi0: Option<f64>,
}

/// What [`render_gz`] drew, for the tests.
#[cfg_attr(not(test), allow(dead_code))]
#[derive(Debug, Clone, Copy)]
struct GzFrame {
    /// The y axis, m.
    y_range: (f64, f64),
    /// The plotting area, px.
    clip: Clip,
}

const AREA_0_30_COLOUR: RGBColor = RGBColor(86, 180, 233);
const AREA_30_40_COLOUR: RGBColor = RGBColor(0, 158, 115);
const FLOODING_COLOUR: RGBColor = RGBColor(120, 60, 160);
const WIND_COLOUR: RGBColor = RGBColor(204, 121, 167);
/// Opacity of the shaded criterion areas.
const AREA_ALPHA: f64 = 0.35;

/// `c` at opacity `a` over white, for legend swatches of translucent fills.
fn over_white(c: RGBColor, a: f64) -> RGBColor {
    let mix = |v: u8| (v as f64 * a + 255.0 * (1.0 - a)).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

fn render_gz(p: &GzPicture) -> DrawResult<(Vec<u8>, GzFrame)> {
    let (real, imo) = (p.real, p.imo);
    let (w, h) = CHART_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let to_deg = 180.0 / PI;
    let good_phi = |v: f64| v.is_finite() && v > 0.0;
    let table_pts: Vec<(f64, f64)> = p
        .table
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
    // Room for the GM tangent's end at 1 rad (57.3 deg) when the curves end before it.
    let x_hi = x_hi.max(table_max).max(10.0).max(62.0);

    const N: usize = 400;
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
    let y_top = real_pts
        .iter()
        .chain(&imo_pts)
        .chain(&table_pts)
        .map(|p| p.1)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let y_top = if y_top > 0.0 { y_top * 1.1 } else { 1.0 };
    // Beyond phi_v a high-degree polynomial plunges; show only a band below zero so the
    // positive part, the one the criteria judge, stays readable.
    let table_min = table_pts.iter().map(|p| p.1).fold(0.0, f64::min);
    let y_bottom = (-0.3 * y_top).min(table_min * 1.1);
    // Keep a curve up to where it leaves the y band, ending exactly on the band's edge: a
    // diverging fit is cut there, not drawn off the chart.
    let clip_band = |pts: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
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

    // The criterion areas, under the curve the criteria integrate: the table's interpolant,
    // or the ship file's polynomial (docs/method.md 2.3).
    let d30 = 30.0_f64.to_radians();
    let upper = p
        .flooding_angle
        .map_or(40f64.to_radians(), |f| f.min(40f64.to_radians()));
    let under = |a: f64, b: f64| -> Vec<(f64, f64)> {
        let pts: Vec<(f64, f64)> = match p.table {
            Some((x, y)) => criteria::table_samples(x, y, b, 200)
                .into_iter()
                .filter(|q| q.0 >= a - 1e-12)
                .collect(),
            None => (0..=200)
                .map(|k| {
                    let t = a + (b - a) * k as f64 / 200.0;
                    (t, real.polynomial.eval(t))
                })
                .collect(),
        };
        pts.into_iter()
            .map(|(t, g)| (t * to_deg, g.clamp(y_bottom, y_top)))
            .collect()
    };
    let actual = |id: &str| {
        p.criteria
            .and_then(|r| r.results.iter().find(|x| x.id == id))
            .map(|x| (x.actual, x.required))
    };
    // (outline under the curve in deg and m, fill colour, legend lines) per shaded area.
    type Shaded = (Vec<(f64, f64)>, RGBColor, Vec<String>);
    let mut areas: Vec<Shaded> = Vec::new();
    let area_text = |label: &str, id: &str| -> Vec<String> {
        let mut lines = vec![label.to_string()];
        if let Some((value, required)) = actual(id) {
            lines.push(match value {
                Some(v) => format!("{v:.4} m rad (min {required:.3})"),
                None => "not reached by the table".to_string(),
            });
        }
        lines
    };
    let upper_deg = upper * to_deg;
    areas.push((
        under(0.0, d30.min(upper)),
        AREA_0_30_COLOUR,
        area_text("area 0-30°", "area_0_30"),
    ));
    if upper > d30 {
        areas.push((
            under(d30, upper),
            AREA_30_40_COLOUR,
            area_text(&format!("area 30-{upper_deg:.0}°"), "area_30_40"),
        ));
    }

    let mut strokes = Vec::new();
    let clip = {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let lay = chart_layout(&root, &format!("{}: righting lever GZ", p.ship_name))?;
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
        for (pts, colour, _) in &areas {
            if pts.len() >= 2 {
                let mut polygon = Vec::with_capacity(pts.len() + 2);
                polygon.push((pts[0].0, 0.0));
                polygon.extend_from_slice(pts);
                polygon.push((pts[pts.len() - 1].0, 0.0));
                chart.draw_series(std::iter::once(plotters::element::Polygon::new(
                    polygon,
                    colour.mix(AREA_ALPHA).filled(),
                )))?;
            }
        }
        chart.draw_series(LineSeries::new(
            vec![(0.0, 0.0), (x_hi, 0.0)],
            BLACK.stroke_width(1),
        ))?;
        let (mapping, clip) = raster_frame(&chart);
        let one_rad = to_deg;
        strokes.push(Stroke {
            dash: Some((6.0, 5.0)),
            ..Stroke::line(
                mapping.map_all(&clip_band(vec![(0.0, 0.0), (one_rad, p.gm)])),
                1.5,
                rgb(GREY),
            )
        });
        if (y_bottom..=y_top).contains(&p.gm) {
            strokes.push(Stroke {
                marker_radius: 4.0,
                ..Stroke::line(mapping.map_all(&[(one_rad, p.gm)]), 0.0, rgb(GREY))
            });
        }
        strokes.push(Stroke::line(
            mapping.map_all(&clip_band(real_pts)),
            3.0,
            rgb(REAL_GZ_COLOUR),
        ));
        strokes.push(Stroke {
            dash: Some((12.0, 7.0)),
            ..Stroke::line(
                mapping.map_all(&clip_band(imo_pts)),
                3.0,
                rgb(IMO_GZ_COLOUR),
            )
        });
        if let Some((x, y)) = p.table {
            let read: Vec<(f64, f64)> = criteria::table_samples(x, y, f64::INFINITY, 400)
                .into_iter()
                .map(|(t, g)| (t * to_deg, g))
                .collect();
            strokes.push(Stroke::line(
                mapping.map_all(&clip_band(read)),
                1.2,
                rgb(FRAME),
            ));
        }
        strokes.push(Stroke {
            marker_radius: 5.0,
            ..Stroke::line(mapping.map_all(&table_pts), 0.0, (0, 0, 0))
        });
        let mut markers: Vec<(f64, String, RGBColor)> = [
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
        if let Some(f) = p.flooding_angle.filter(|f| good_phi(*f)) {
            let deg = f * to_deg;
            markers.push((deg, format!("flooding {deg:.1}°"), FLOODING_COLOUR));
        }
        if let Some(wind) = p.wind {
            for (lever, dash) in [(wind.lw1, None), (wind.lw2, Some((12.0, 7.0)))] {
                if (y_bottom..=y_top).contains(&lever) {
                    strokes.push(Stroke {
                        dash,
                        ..Stroke::line(
                            mapping.map_all(&[(0.0, lever), (x_hi, lever)]),
                            1.5,
                            rgb(WIND_COLOUR),
                        )
                    });
                }
            }
            if let Some(phi0) = wind.phi0.filter(|f| good_phi(*f)) {
                let deg = phi0 * to_deg;
                markers.push((deg, format!("φ0 {deg:.1}°"), WIND_COLOUR));
            }
        }
        vertical_markers(&mut chart, &lay.chart, &markers)?;
        let (_, py) = chart.plotting_area().get_pixel_range();
        let mut entries = Vec::new();
        if !table_pts.is_empty() {
            entries.push((Mark::Dot(BLACK), vec!["GZ table".to_string()]));
            entries.push((
                Mark::Line(FRAME, false),
                vec![
                    "table as the criteria".to_string(),
                    "read it (PCHIP)".to_string(),
                ],
            ));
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
            ],
        ));
        entries.push((
            Mark::Line(GREY, true),
            vec![
                "GM tangent".to_string(),
                format!("(GM = {:.3} m at 1 rad)", p.gm),
            ],
        ));
        for (_, colour, text) in &areas {
            entries.push((Mark::Swatch(over_white(*colour, AREA_ALPHA)), text.clone()));
        }
        if p.flooding_angle.is_some() {
            entries.push((
                Mark::Line(FLOODING_COLOUR, true),
                vec!["flooding angle".to_string()],
            ));
        }
        if let Some(wind) = p.wind {
            entries.push((
                Mark::Line(WIND_COLOUR, false),
                vec![
                    "steady wind lever".to_string(),
                    format!("lw1 = {:.4} m", wind.lw1),
                ],
            ));
            entries.push((
                Mark::Line(WIND_COLOUR, true),
                vec!["gust lever".to_string(), format!("lw2 = {:.4} m", wind.lw2)],
            ));
        }
        draw_legend(&lay.legend, py.start, &entries)?;
        lay.caption.draw(&Text::new(
            format!("real ship: {}", real.source),
            (20, 6),
            font(CAPTION_PX),
        ))?;
        root.present()?;
        clip
    };
    raster::paint(&mut buf, w, clip, &strokes);
    Ok((
        buf,
        GzFrame {
            y_range: (y_bottom, y_top),
            clip,
        },
    ))
}

fn degree(c: &GzCurve) -> usize {
    (2 * c.polynomial.coefficients.len()).saturating_sub(1)
}

/// GZ curves (`gz.png`): the table points, the fitted real-ship polynomial and the IMO minimum
/// polynomial to slightly beyond the larger phi_v, each phi_v and the flooding angle marked, the
/// GM tangent, and the criterion areas 0-30 deg and 30-40 deg (or to the flooding angle) shaded
/// under the curve the criteria integrate, with their values.
pub fn gz_png(p: &GzPicture) -> Result<Vec<u8>> {
    if let Some((x, y)) = p.table
        && x.len() != y.len()
    {
        return Err(Error::Internal(format!(
            "gz picture: {} heel angles but {} GZ values",
            x.len(),
            y.len()
        )));
    }
    ensure_font()?;
    let (rgb, _) = render_gz(p).map_err(|e| internal("the gz picture", e))?;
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
        x_desc: "wave height H (m)",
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Decodes PNG bytes into (width, height, RGB8 pixels).
    fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().expect("valid png header");
        let mut buf = vec![0; reader.output_buffer_size().expect("buffer size")];
        let info = reader.next_frame(&mut buf).expect("valid png data");
        assert_eq!(info.color_type, png::ColorType::Rgb);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    fn pixel(rgb: &[u8], width: u32, x: i32, y: i32) -> RGBColor {
        let o = (y as usize * width as usize + x as usize) * 3;
        RGBColor(rgb[o], rgb[o + 1], rgb[o + 2])
    }

    /// 4 x 3 grid holding every class: (real, imo) per cell, row j = rate from the lowest up.
    fn small_basin() -> (Grid, Vec<bool>, Vec<bool>) {
        let grid = Grid {
            n_phi: 4,
            n_rate: 3,
            phi_range: [-2.0, 2.0],
            rate_range: [-1.0, 2.0],
        };
        let classes = [
            (true, true),
            (true, false),
            (false, true),
            (false, false),
            (false, false),
            (true, true),
            (true, false),
            (false, true),
            (false, true),
            (false, false),
            (true, true),
            (true, true),
        ];
        (
            grid,
            classes.iter().map(|c| c.0).collect(),
            classes.iter().map(|c| c.1).collect(),
        )
    }

    fn picture<'a>(grid: Grid, real: &'a [bool], imo: &'a [bool]) -> BasinPicture<'a> {
        BasinPicture {
            ship_name: "Test ship",
            wave_height: 1.25,
            grid,
            real_safe: real,
            imo_safe: imo,
            imo_label: "IMO minimum ship, calm water",
            forcing: "M0 cos(omega t), T = 7.8 s",
            palette: Palette::Paper,
            equilibria: &[],
        }
    }

    #[test]
    fn basin_cell_centres_have_the_paper_colours() {
        // Expected colours: docs/method.md 5 (blue both, green real only, red IMO only, white
        // neither), and for the colour-blind palette Okabe & Ito's blue, yellow, vermillion and
        // white, compared exactly at each cell centre.
        let (grid, real, imo) = small_basin();
        for palette in [Palette::Paper, Palette::ColourBlind] {
            let p = BasinPicture {
                palette,
                ..picture(grid, &real, &imo)
            };
            check_cell_colours(&p, &real, &imo, grid);
        }
    }

    /// Every cell centre of `p` has its class's colour in `p.palette`.
    fn check_cell_colours(p: &BasinPicture, real: &[bool], imo: &[bool], grid: Grid) {
        let palette = p.palette;
        let bytes = basin_png(p).expect("basin picture");
        let (w, h, rgb) = decode(&bytes);
        assert_eq!((w, h), BASIN_SIZE);
        let (_, frame) = render_basin(p).expect("render");
        let (pw, ph) = ((frame.x1 - frame.x0) as f64, (frame.y1 - frame.y0) as f64);
        for j in 0..grid.n_rate {
            for i in 0..grid.n_phi {
                let x = frame.x0 + ((i as f64 + 0.5) * pw / grid.n_phi as f64) as i32;
                let row_from_top = grid.n_rate - 1 - j;
                let y = frame.y0 + ((row_from_top as f64 + 0.5) * ph / grid.n_rate as f64) as i32;
                let k = j * grid.n_phi + i;
                let expected = palette.class_colours()[classify(real[k], imo[k])];
                assert_eq!(
                    pixel(&rgb, w, x, y),
                    expected,
                    "{palette:?}, cell i = {i}, j = {j}"
                );
            }
        }
    }

    #[test]
    fn basin_rows_run_from_the_lowest_rate_at_the_bottom() {
        let (grid, real, imo) = small_basin();
        let p = picture(grid, &real, &imo);
        let (w, _, rgb) = decode(&basin_png(&p).expect("basin picture"));
        let (_, frame) = render_basin(&p).expect("render");
        // The lowest-rate row is drawn at the bottom: the bottom-left cell (j = 0, i = 0) is
        // safe for both, the top-left (j = 2, i = 0) is IMO only.
        assert_eq!(pixel(&rgb, w, frame.x0 + 2, frame.y1 - 3), SAFE_BOTH);
        assert_eq!(pixel(&rgb, w, frame.x0 + 2, frame.y0 + 2), IMO_ONLY);
    }

    #[test]
    fn basin_plot_area_is_large_and_framed_by_the_axes() {
        // Layout check: the 200 x 200 cells need a plot area of at least ~500 px per side to
        // show single cells (2.5 px each); ranges of the frame are pixel counts, exact integers.
        let (grid, real, imo) = small_basin();
        let (_, frame) = render_basin(&picture(grid, &real, &imo)).expect("render");
        assert!(frame.x1 - frame.x0 >= 500, "width {}", frame.x1 - frame.x0);
        assert!(frame.y1 - frame.y0 >= 500, "height {}", frame.y1 - frame.y0);
        assert!(frame.x1 <= (BASIN_SIZE.0 - LEGEND_W) as i32);
    }

    #[test]
    fn class_shares_count_cells() {
        // small_basin has 4 both, 2 real only, 3 IMO only, 3 neither out of 12 cells.
        let (_, real, imo) = small_basin();
        let s = class_shares(&real, &imo);
        let expected = [400.0 / 12.0, 200.0 / 12.0, 300.0 / 12.0, 300.0 / 12.0];
        for k in 0..4 {
            assert!((s[k] - expected[k]).abs() < 1e-12, "class {k}: {}", s[k]);
        }
    }

    #[test]
    fn basin_rejects_mismatched_arrays() {
        let (grid, real, imo) = small_basin();
        let short = &real[..11];
        let err = basin_png(&picture(grid, short, &imo)).expect_err("11 cells for a 4 x 3 grid");
        assert!(matches!(err, Error::Internal(_)), "{err}");
        let mut bad = grid;
        bad.rate_range = [1.0, 1.0];
        assert!(basin_png(&picture(bad, &real, &imo)).is_err());
    }

    #[test]
    fn basin_renders_a_full_grid_fast_enough_to_decode() {
        // 200 x 200 is the paper's default grid (docs/method.md section 4); a checkerboard is the
        // worst case for run lengths. The picture decodes at the stated size.
        let grid = Grid {
            n_phi: 200,
            n_rate: 200,
            phi_range: [-2.0, 2.0],
            rate_range: [-2.0, 2.0],
        };
        let real: Vec<bool> = (0..40_000).map(|k| (k / 200 + k % 200) % 2 == 0).collect();
        let imo: Vec<bool> = (0..40_000).map(|k| k % 3 == 0).collect();
        let (w, h, _) = decode(&basin_png(&picture(grid, &real, &imo)).expect("picture"));
        assert_eq!((w, h), BASIN_SIZE);
    }

    fn rows() -> Vec<SurvivabilityRow> {
        (0..11)
            .map(|k| {
                let h = 0.25 * k as f64;
                let t = 130.0 - 50.0 * h;
                let c = 100.0 - 45.0 * h;
                SurvivabilityRow {
                    wave_height_m: h,
                    safe_area_ship: t,
                    safe_area_imo: 100.0,
                    covered_area: c,
                    total_pct: t.max(0.0),
                    covered_pct: c.max(0.0),
                    mean_pct: (0.5 * (t + c)).max(0.0),
                    gim: 1.0,
                    lim: 1.0,
                }
            })
            .collect()
    }

    #[test]
    fn survivability_png_decodes() {
        // mean = 115 - 47.5 H crosses 100 at H = 15 / 47.5 (analytic, straight lines).
        let bytes = survivability_png(
            "Test ship",
            &rows(),
            Some(15.0 / 47.5),
            Some(115.0 / 47.5),
            Some(2.6),
            "IMO minimum ship, calm water",
        )
        .expect("picture");
        let (w, h, rgb) = decode(&bytes);
        assert_eq!((w, h), CHART_SIZE);
        assert_eq!(pixel(&rgb, w, 2, 2), WHITE, "white background");
        let none = survivability_png("Test ship", &[], None, None, None, "calm");
        assert!(matches!(none, Err(Error::Internal(_))));
    }

    fn gz_curve(c: Vec<f64>, phi_v: f64) -> GzCurve {
        GzCurve {
            polynomial: crate::stability::gz::OddPolynomial::new(c),
            phi_v,
            source: "test".into(),
            rms_residual: None,
            max_residual: None,
            condition_number: None,
        }
    }

    fn gz_picture<'a>(
        table: Option<(&'a [f64], &'a [f64])>,
        real: &'a GzCurve,
        imo: &'a GzCurve,
    ) -> GzPicture<'a> {
        GzPicture {
            ship_name: "Test ship",
            table,
            real,
            imo,
            gm: 0.9,
            flooding_angle: Some(35f64.to_radians()),
            criteria: None,
            wind: None,
        }
    }

    #[test]
    fn gz_png_decodes_with_and_without_table() {
        let real = gz_curve(vec![0.9, -0.2, -0.35], 1.2);
        let imo = gz_curve(vec![0.4422670, -0.2993560], 1.21548);
        let heel = [0.0, 0.35, 0.7, 1.05];
        let gz = [0.0, 0.30, 0.40, 0.20];
        for table in [Some((&heel[..], &gz[..])), None] {
            let (w, h, _) = decode(&gz_png(&gz_picture(table, &real, &imo)).expect("picture"));
            assert_eq!((w, h), CHART_SIZE);
        }
        let bad = gz_png(&gz_picture(Some((&heel[..], &gz[..3])), &real, &imo));
        assert!(matches!(bad, Err(Error::Internal(_))));
    }

    #[test]
    fn gz_picture_shades_the_areas_and_clips_a_diverging_fit() {
        // GZ = 0.9 phi - 60 phi^5 vanishes at (0.9/60)^(1/4) = 0.34996 rad (20.05 deg) and falls
        // to -60 * 1.2^5 = -149 m at 1.2 rad. The y axis must still be the readable band: top
        // 1.1 x the largest GZ drawn, bottom -0.3 x the top (the table has no negative value).
        let real = gz_curve(vec![0.9, 0.0, -60.0], (0.9f64 / 60.0).powf(0.25));
        let imo = gz_curve(vec![0.4422670, -0.2993560], 1.21548);
        let p = gz_picture(None, &real, &imo);
        ensure_font().expect("embedded font");
        let (rgb, frame) = render_gz(&p).expect("render");
        let (lo, hi) = frame.y_range;
        assert!(hi < 1.0, "top {hi}");
        assert!((lo + 0.3 * hi).abs() < 1e-12, "bottom {lo}, top {hi}");
        // The area 0-30 deg is shaded with AREA_0_30_COLOUR at AREA_ALPHA over white: a pixel
        // inside it, at 10 deg and a third of the curve's height there, has that blend (the grid
        // lines are light grey, so pick a pixel off them by scanning a small patch).
        let (w, _) = CHART_SIZE;
        let c = frame.clip;
        let deg_px = |deg: f64| {
            c.x0 + ((deg / (real.phi_v.to_degrees() * 1.12).max(62.0)) * (c.x1 - c.x0) as f64)
                as i32
        };
        let zero_y = c.y0 + ((hi / (hi - lo)) * (c.y1 - c.y0) as f64) as i32;
        let shade = over_white(AREA_0_30_COLOUR, AREA_ALPHA);
        let x = deg_px(8.0);
        // plotters blends in integers: allow 1 unit per channel against the rounded blend.
        let near = |c: RGBColor| {
            [(c.0, shade.0), (c.1, shade.1), (c.2, shade.2)]
                .iter()
                .all(|&(a, b)| a.abs_diff(b) <= 1)
        };
        let found =
            (x - 4..x + 4).any(|x| (zero_y - 12..zero_y - 4).any(|y| near(pixel(&rgb, w, x, y))));
        assert!(
            found,
            "no shaded pixel near ({x}, {zero_y}): {:?} wanted {shade:?}",
            pixel(&rgb, w, x, zero_y - 8)
        );
    }

    #[test]
    fn sweep_png_decodes() {
        let curves: Vec<(String, Vec<(f64, f64)>)> = (0..3)
            .map(|k| {
                let pts = (0..6)
                    .map(|i| (0.5 * i as f64, 120.0 - 20.0 * i as f64))
                    .collect();
                (format!("bilge_keel.breadth_ratio = 0.0{k}"), pts)
            })
            .collect();
        let bytes = sweep_png("Sweep", "IMO minimum ship, calm water", &curves).expect("picture");
        let (w, h, _) = decode(&bytes);
        assert_eq!((w, h), CHART_SIZE);
        assert!(sweep_png("Sweep", "calm", &[]).is_err());
    }

    /// Sweep curves over H = 0, 0.5, ..., 2.5 m with the mean NaN where `undefined(i)`.
    fn sweep_curves(undefined: impl Fn(usize) -> bool) -> Vec<(String, Vec<(f64, f64)>)> {
        (0..2)
            .map(|k| {
                let pts = (0..6)
                    .map(|i| {
                        let y = if undefined(i) {
                            f64::NAN
                        } else {
                            120.0 - 20.0 * i as f64
                        };
                        (0.5 * i as f64, y)
                    })
                    .collect();
                (format!("case {k}"), pts)
            })
            .collect()
    }

    /// Whether any pixel of the plot area of a chart differs from white and the light grid.
    fn inked(rgb: &[u8], x: std::ops::Range<i32>, y: std::ops::Range<i32>) -> bool {
        let grid = RGBColor(225, 225, 225);
        y.flat_map(|j| x.clone().map(move |i| (i, j)))
            .map(|(i, j)| pixel(rgb, CHART_SIZE.0, i, j))
            .any(|c| c != WHITE && c != grid)
    }

    #[test]
    fn sweep_png_with_every_value_undefined_draws_the_note() {
        // Same-waves reference at large H: every mean is NaN. The picture still decodes at the
        // chart size, and dark note text sits in a band through the centre of the plot area
        // (x 88..725, y 63..547 px; two lines near y = 290 and 315), while a band further down,
        // with only background and light grid, stays blank.
        let bytes = sweep_png("Sweep", "same waves", &sweep_curves(|_| true)).expect("picture");
        let (w, h, rgb) = decode(&bytes);
        assert_eq!((w, h), CHART_SIZE);
        assert!(inked(&rgb, 300..520, 300..340), "no note at the centre");
        assert!(
            !inked(&rgb, 300..520, 380..420),
            "a band below the note is blank"
        );
        let empty = sweep_png("Sweep", "calm", &[("c".into(), vec![(f64::NAN, 1.0)])]);
        assert!(matches!(empty, Err(Error::Internal(_))), "no finite height");
    }

    #[test]
    fn sweep_png_with_some_values_undefined_decodes() {
        // NaN at H = 1.0 and 2.5 m: two runs, no note and no error.
        let curves = sweep_curves(|i| i == 2 || i == 5);
        let (w, h, _) = decode(&sweep_png("Sweep", "same waves", &curves).expect("picture"));
        assert_eq!((w, h), CHART_SIZE);
    }

    #[test]
    fn survivability_png_with_nan_percentages_decodes() {
        let mut all_nan = rows();
        for r in &mut all_nan {
            (r.total_pct, r.covered_pct, r.mean_pct) = (f64::NAN, f64::NAN, f64::NAN);
        }
        let mut part_nan = rows();
        for r in part_nan.iter_mut().skip(6) {
            (r.total_pct, r.covered_pct, r.mean_pct) = (f64::NAN, f64::NAN, f64::NAN);
        }
        part_nan[2].covered_pct = f64::NAN;
        for (rows, limit) in [(all_nan, None), (part_nan, Some(15.0 / 47.5))] {
            let bytes = survivability_png("Test ship", &rows, limit, None, None, "same waves")
                .expect("picture");
            let (w, h, _) = decode(&bytes);
            assert_eq!((w, h), CHART_SIZE);
        }
    }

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
