//! Tests of the pictures: sizes, colours, robustness to undefined values.

use super::basin::*;
use super::charts::*;
use super::gz::*;
use super::*;
use crate::basin::Grid;
use crate::stability::gz::GzCurve;
use crate::study::survival::SurvivabilityRow;
use plotters::prelude::{BitMapBackend, IntoDrawingArea};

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
    }
}

#[test]
fn basin_cell_centres_have_the_paper_colours() {
    // Expected colours: method.md section 5 (blue both, green real only, red IMO only,
    // white neither), compared exactly at each cell centre.
    let (grid, real, imo) = small_basin();
    let p = picture(grid, &real, &imo);
    let bytes = basin_png(&p).expect("basin picture");
    let (w, h, rgb) = decode(&bytes);
    assert_eq!((w, h), BASIN_SIZE);
    let (_, frame) = render_basin(&p).expect("render");
    let (pw, ph) = ((frame.x1 - frame.x0) as f64, (frame.y1 - frame.y0) as f64);
    for j in 0..grid.n_rate {
        for i in 0..grid.n_phi {
            let x = frame.x0 + ((i as f64 + 0.5) * pw / grid.n_phi as f64) as i32;
            let row_from_top = grid.n_rate - 1 - j;
            let y = frame.y0 + ((row_from_top as f64 + 0.5) * ph / grid.n_rate as f64) as i32;
            let k = j * grid.n_phi + i;
            let expected = CLASS_COLOURS[classify(real[k], imo[k])];
            assert_eq!(pixel(&rgb, w, x, y), expected, "cell i = {i}, j = {j}");
        }
    }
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
    // 200 x 200 is the paper's default grid (method.md section 4); a checkerboard is the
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
        "IMO minimum ship, calm water",
    )
    .expect("picture");
    let (w, h, rgb) = decode(&bytes);
    assert_eq!((w, h), CHART_SIZE);
    assert_eq!(pixel(&rgb, w, 2, 2), WHITE, "white background");
    let none = survivability_png("Test ship", &[], None, None, "calm");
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

#[test]
fn gz_png_decodes_with_and_without_table() {
    let real = gz_curve(vec![0.9, -0.2, -0.35], 1.2);
    let imo = gz_curve(vec![0.4422670, -0.2993560], 1.21548);
    let heel = [0.0, 0.35, 0.7, 1.05];
    let gz = [0.0, 0.30, 0.40, 0.20];
    for table in [Some((&heel[..], &gz[..])), None] {
        let (w, h, _) = decode(&gz_png("Test ship", table, &real, &imo).expect("picture"));
        assert_eq!((w, h), CHART_SIZE);
    }
    let bad = gz_png("Test ship", Some((&heel[..], &gz[..3])), &real, &imo);
    assert!(matches!(bad, Err(Error::Internal(_))));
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

#[test]
fn finite_runs_split_at_nan_and_never_join_across() {
    let nan = f64::NAN;
    let pts = [
        (0.0, 1.0),
        (1.0, 2.0),
        (2.0, nan),
        (3.0, 4.0),
        (nan, 5.0),
        (5.0, nan),
    ];
    let runs: Vec<&[(f64, f64)]> = finite_runs(&pts).collect();
    assert_eq!(runs, [&pts[0..2], &pts[3..4]]);
    assert_eq!(finite_runs(&[(0.0, nan), (1.0, nan)]).count(), 0);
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
        let bytes =
            survivability_png("Test ship", &rows, limit, None, "same waves").expect("picture");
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
