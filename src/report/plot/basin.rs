//! The basin picture of one wave height (paper Figs. 7-15): every grid cell in the colour of its
//! class (docs/method.md section 5), painted straight into the pixels, with the class shares in
//! the legend, equilibria marked at zero roll rate and the forcing convention as caption.

use std::f64::consts::PI;

use plotters::element::{Circle, Rectangle, Text};
use plotters::prelude::{BitMapBackend, IntoDrawingArea};
use plotters::style::{BLACK, Color, WHITE};

use super::{
    CAPTION_PX, DrawResult, FRAME, LEGEND_W, Mark, Palette, TITLE_PX, draw_legend, encode_png,
    ensure_font, font, internal, phase_chart,
};
use crate::basin::Grid;
use crate::{Error, Result};

/// Width x height of the basin picture, px.
pub const BASIN_SIZE: (u32, u32) = (900, 800);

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

        let chart = phase_chart(&chart_area, xr, yr, "roll angle (deg)", "roll rate (deg/s)")?;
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

#[cfg(test)]
mod tests {
    use super::super::test_png::{decode, pixel};
    use super::super::{IMO_ONLY, SAFE_BOTH};
    use super::*;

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
}
