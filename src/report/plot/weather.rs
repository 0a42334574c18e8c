//! The picture of the severe wind and rolling criterion (IS Code 2008 Part A 2.3, Fig. 2.3.1):
//! the righting lever on both sides of upright, the steady and gust wind levers lw1 and lw2,
//! the angles phi0, phiR, phic1 and phi2, and the areas a (lw2 above GZ, from the roll-back
//! angle to the first intercept) and b (GZ above lw2, from there to phi2) shaded.

use plotters::element::{Polygon, Text};
use plotters::prelude::{BitMapBackend, IntoDrawingArea, LineSeries};
use plotters::style::{BLACK, Color, RGBColor, WHITE};

use super::raster::{self, Stroke};
use super::{
    AREA_ALPHA, CAPTION_PX, CHART_SIZE, DrawResult, FLOODING_COLOUR, GREY, Mark, REAL_GZ_COLOUR,
    chart_layout, draw_legend, encode_png, ensure_font, font, heel_chart, internal, over_white,
    raster_frame, rgb, span, vertical_markers,
};
use crate::stability::weather::{Lever, Rules, WeatherReport};
use crate::{Error, Result};

const AREA_A_COLOUR: RGBColor = RGBColor(213, 94, 0);
const AREA_B_COLOUR: RGBColor = RGBColor(0, 158, 115);
const LW1_COLOUR: RGBColor = RGBColor(110, 110, 110);
const LW2_COLOUR: RGBColor = RGBColor(0, 0, 0);
const ANGLE_COLOUR: RGBColor = RGBColor(204, 121, 167);

/// What the weather picture shows.
pub struct WeatherPicture<'a> {
    /// Ship name, for the title.
    pub ship_name: &'a str,
    /// The righting lever the criterion read (at the loading condition's KG, odd extension).
    pub lever: &'a Lever,
    /// The evaluated criterion.
    pub report: &'a WeatherReport,
}

/// `weather.png`: GZ, lw1, lw2, phi0, phiR, phic1, phi2 and the areas a and b, in the layout of
/// the Code's figure (heel to leeward positive, to windward negative).
pub fn weather_png(p: &WeatherPicture) -> Result<Vec<u8>> {
    let r = p.report;
    if !(r.lw1_m.is_finite() && r.lw2_m.is_finite()) {
        return Err(Error::Internal(format!(
            "weather picture: wind levers lw1 = {}, lw2 = {}",
            r.lw1_m, r.lw2_m
        )));
    }
    ensure_font()?;
    let rgb = render(p).map_err(|e| internal("the weather picture", e))?;
    encode_png(&rgb, CHART_SIZE)
}

/// The region between two curves from `a` to `b` (deg), `top` above `bottom`, as a polygon.
fn band(a: f64, b: f64, top: impl Fn(f64) -> f64, bottom: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    const N: usize = 160;
    let xs: Vec<f64> = (0..=N).map(|k| a + (b - a) * k as f64 / N as f64).collect();
    let mut poly: Vec<(f64, f64)> = xs.iter().map(|&x| (x, top(x))).collect();
    poly.extend(xs.iter().rev().map(|&x| (x, bottom(x))));
    poly
}

fn render(p: &WeatherPicture) -> DrawResult<Vec<u8>> {
    let r = p.report;
    let (w, h) = CHART_SIZE;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let gz = |deg: f64| p.lever.eval(deg.to_radians());
    let end = p.lever.end().to_degrees();
    // From a little windward of the roll-back angle to beyond phi2 (and the second intercept
    // of lw2, where it is near), within the lever's range.
    let left = r.phi_r_deg.unwrap_or(0.0).min(0.0) - 8.0;
    let right_of = [r.phi2_deg, r.phi_c_deg, Some(r.deck_edge_angle_deg)]
        .into_iter()
        .flatten()
        .fold(30.0_f64, f64::max);
    let x0 = left.max(-end);
    let x1 = (right_of + 8.0).min(end).min(90.0);
    const N: usize = 500;
    let curve: Vec<(f64, f64)> = (0..=N)
        .map(|k| {
            let x = x0 + (x1 - x0) * k as f64 / N as f64;
            (x, gz(x))
        })
        .collect();
    let finite = curve.iter().map(|q| q.1).filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((0.0_f64, r.lw2_m), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.08 * (hi - lo).max(0.01);
    let (y0, y1) = (lo - pad, hi + pad);

    // (outline, fill colour, legend lines) per shaded area.
    type Shaded = (Vec<(f64, f64)>, RGBColor, Vec<String>);
    let mut shaded: Vec<Shaded> = Vec::new();
    if let (Some(a0), Some(a1), Some(area)) = (r.phi_r_deg, r.phi_c1_deg, r.area_a_m_rad) {
        shaded.push((
            band(a0, a1, |_| r.lw2_m, |x| gz(x).max(y0)),
            AREA_A_COLOUR,
            vec![
                "area a (lw2 above GZ)".to_string(),
                format!("{area:.4} m rad"),
            ],
        ));
    }
    if let (Some(b0), Some(b1), Some(area)) = (r.phi_c1_deg, r.phi2_deg, r.area_b_m_rad) {
        shaded.push((
            band(b0, b1, gz, |_| r.lw2_m),
            AREA_B_COLOUR,
            vec![
                "area b (GZ above lw2)".to_string(),
                format!("{area:.4} m rad"),
            ],
        ));
    }

    let mut strokes = Vec::new();
    let clip = {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let lay = chart_layout(
            &root,
            &format!(
                "{}: {}",
                p.ship_name,
                match r.rules {
                    Rules::IsCode2008 => "weather criterion, IS Code 2008 A 2.3",
                    Rules::SgiscDeadShipL1 => "dead ship Level 1, MSC.1/Circ.1627",
                }
            ),
        )?;
        let x_desc = "heel angle (deg; + to leeward, - to windward)";
        let mut chart = heel_chart(&lay.chart, span(x0, x1), span(y0, y1), x_desc, "lever (m)")?;
        for (poly, colour, _) in &shaded {
            chart.draw_series(std::iter::once(Polygon::new(
                poly.clone(),
                colour.mix(AREA_ALPHA).filled(),
            )))?;
        }
        chart.draw_series(LineSeries::new(
            vec![(x0, 0.0), (x1, 0.0)],
            BLACK.stroke_width(1),
        ))?;
        let (mapping, clip) = raster_frame(&chart);
        strokes.push(Stroke::line(
            mapping.map_all(&[(x0, r.lw1_m), (x1, r.lw1_m)]),
            2.0,
            rgb(LW1_COLOUR),
        ));
        strokes.push(Stroke {
            dash: Some((12.0, 7.0)),
            ..Stroke::line(
                mapping.map_all(&[(x0, r.lw2_m), (x1, r.lw2_m)]),
                2.0,
                rgb(LW2_COLOUR),
            )
        });
        strokes.push(Stroke::line(
            mapping.map_all(&curve),
            3.0,
            rgb(REAL_GZ_COLOUR),
        ));
        let mut markers: Vec<(f64, String, RGBColor)> = Vec::new();
        for (angle, name, colour) in [
            (r.phi0_deg, "φ0", GREY),
            (r.phi_r_deg, "φR", ANGLE_COLOUR),
            (r.phi_c1_deg, "φc1", ANGLE_COLOUR),
            (r.phi2_deg, "φ2", FLOODING_COLOUR),
        ] {
            if let Some(a) = angle.filter(|a| (x0..=x1).contains(a)) {
                markers.push((a, format!("{name} {a:.1}°"), colour));
            }
        }
        vertical_markers(&mut chart, &lay.chart, &markers)?;
        let (_, py) = chart.plotting_area().get_pixel_range();
        let mut entries = vec![
            (
                Mark::Line(REAL_GZ_COLOUR, false),
                vec!["GZ (as the criteria".to_string(), "read it)".to_string()],
            ),
            (
                Mark::Line(LW1_COLOUR, false),
                vec![format!("lw1 = {:.4} m (steady)", r.lw1_m)],
            ),
            (
                Mark::Line(LW2_COLOUR, true),
                vec![format!("lw2 = {:.4} m (gust)", r.lw2_m)],
            ),
        ];
        for (_, colour, text) in &shaded {
            entries.push((Mark::Swatch(over_white(*colour, AREA_ALPHA)), text.clone()));
        }
        if let Some(ratio) = r.ratio_b_a {
            entries.push((
                Mark::Swatch(WHITE),
                vec![
                    format!("b/a = {ratio:.3} (>= 1)"),
                    if r.all_pass { "PASS" } else { "FAIL" }.to_string(),
                ],
            ));
        }
        draw_legend(&lay.legend, py.start, &entries)?;
        lay.caption.draw(&Text::new(
            format!(
                "φ1 = {} deg ({}); φ2 = {}; deck edge {:.1} deg",
                r.phi1_deg.map_or("-".into(), |v| format!("{v:.2}")),
                r.phi1_source,
                match (r.phi2_deg, &r.phi2_limited_by) {
                    (Some(v), Some(by)) => format!("{v:.1} deg ({by})"),
                    (Some(v), None) => format!("{v:.1} deg"),
                    _ => "-".into(),
                },
                r.deck_edge_angle_deg
            ),
            (20, 6),
            font(CAPTION_PX),
        ))?;
        root.present()?;
        clip
    };
    raster::paint(&mut buf, w, clip, &strokes);
    Ok(buf)
}
