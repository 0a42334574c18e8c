//! The GZ picture: the ship file's table, the fitted real-ship and the IMO minimum-ship
//! polynomials, phi_v and the flooding angle, the GM tangent, the wind levers and the criterion
//! areas 0-30 deg and 30-40 deg shaded (IS Code 2008 Part A 2.2), a diverging fit clipped.

use std::f64::consts::PI;

use plotters::element::Text;
use plotters::prelude::{BitMapBackend, IntoDrawingArea, LineSeries};
use plotters::style::{BLACK, Color, RGBColor};

use super::raster::{self, Clip, Stroke};
use super::{
    AREA_ALPHA, CAPTION_PX, CHART_SIZE, DrawResult, FLOODING_COLOUR, FRAME, GREY, Mark,
    REAL_GZ_COLOUR, chart_layout, draw_legend, encode_png, ensure_font, font, heel_chart, internal,
    over_white, raster_frame, rgb, vertical_markers,
};
use crate::stability::criteria::{self, CriteriaReport};
use crate::stability::gz::GzCurve;
use crate::{Error, Result};

const IMO_GZ_COLOUR: RGBColor = RGBColor(213, 94, 0);
const AREA_0_30_COLOUR: RGBColor = RGBColor(86, 180, 233);
const AREA_30_40_COLOUR: RGBColor = RGBColor(0, 158, 115);
const WIND_COLOUR: RGBColor = RGBColor(204, 121, 167);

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
        let x = 0.0..x_hi;
        let mut chart = heel_chart(&lay.chart, x, y_bottom..y_top, "heel angle (deg)", "GZ (m)")?;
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

#[cfg(test)]
mod tests {
    use super::super::test_png::{decode, pixel};
    use super::*;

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
}
