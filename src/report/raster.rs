//! Anti-aliased strokes straight into an RGB8 buffer, for the curves of the line charts.
//!
//! plotters' bitmap backend draws lines and circles without anti-aliasing, so a sloped curve
//! comes out as a staircase. The charts therefore let plotters draw frame, axes, grid and text,
//! and stroke their data curves here afterwards: every pixel gets the curve's colour blended by
//! the fraction of it the stroke covers, estimated from the distance of the pixel centre to
//! the stroke's centre line (coverage = clamp(width/2 + 1/2 - distance, 0, 1)). Coverage of
//! one stroke is accumulated as a maximum before blending, so joints and overlapping segments
//! of the same curve are not darkened twice.

/// A pixel rectangle, half-open: x in `x0..x1`, y in `y0..y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Clip {
    /// Left edge, px.
    pub x0: i32,
    /// Right edge (exclusive), px.
    pub x1: i32,
    /// Top edge, px.
    pub y0: i32,
    /// Bottom edge (exclusive), px.
    pub y1: i32,
}

/// One anti-aliased stroke: a polyline in pixel coordinates (sub-pixel precision), its width,
/// colour, dash pattern and the disc markers drawn on its vertices.
#[derive(Debug, Clone)]
pub struct Stroke {
    /// Vertices, px (x right, y down); non-finite vertices split the line.
    pub points: Vec<(f64, f64)>,
    /// Line width, px; 0 draws no line (markers only).
    pub width: f64,
    /// Colour (r, g, b).
    pub colour: (u8, u8, u8),
    /// `Some((on, off))`: dashed, lengths in px along the line.
    pub dash: Option<(f64, f64)>,
    /// Radius of a filled disc on every vertex, px; 0 for none.
    pub marker_radius: f64,
    /// Opacity in (0, 1]: 1 paints the colour, less lets the background show through.
    pub opacity: f64,
}

impl Stroke {
    /// A solid, opaque line without markers.
    pub fn line(points: Vec<(f64, f64)>, width: f64, colour: (u8, u8, u8)) -> Stroke {
        Stroke {
            points,
            width,
            colour,
            dash: None,
            marker_radius: 0.0,
            opacity: 1.0,
        }
    }
}

/// Affine map from data coordinates to pixels, fixed by two reference points (typically the
/// chart's corners as plotters maps them), so strokes sit exactly on plotters' axes.
#[derive(Debug, Clone, Copy)]
pub struct Mapping {
    sx: f64,
    ox: f64,
    sy: f64,
    oy: f64,
}

impl Mapping {
    /// `a` and `b` are (data x, data y) -> (pixel x, pixel y) pairs with distinct x and y.
    pub fn through(a: ((f64, f64), (f64, f64)), b: ((f64, f64), (f64, f64))) -> Mapping {
        let ((ax, ay), (apx, apy)) = a;
        let ((bx, by), (bpx, bpy)) = b;
        let sx = (bpx - apx) / (bx - ax);
        let sy = (bpy - apy) / (by - ay);
        Mapping {
            sx,
            ox: apx - sx * ax,
            sy,
            oy: apy - sy * ay,
        }
    }

    /// Pixel position of a data point.
    pub fn map(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (self.ox + self.sx * x, self.oy + self.sy * y)
    }

    /// Pixel positions of data points.
    pub fn map_all(&self, points: &[(f64, f64)]) -> Vec<(f64, f64)> {
        points.iter().map(|&p| self.map(p)).collect()
    }
}

/// Paints `strokes` in order into `rgb` (RGB8, `width` px per row), inside `clip` only.
pub fn paint(rgb: &mut [u8], width: u32, clip: Clip, strokes: &[Stroke]) {
    let w = (clip.x1 - clip.x0).max(0) as usize;
    let h = (clip.y1 - clip.y0).max(0) as usize;
    if w == 0 || h == 0 {
        return;
    }
    let mut coverage = vec![0f32; w * h];
    for s in strokes {
        coverage.iter_mut().for_each(|c| *c = 0.0);
        let mut cov = Coverage {
            data: &mut coverage,
            clip,
            w,
        };
        if s.width > 0.0 {
            for run in s.points.split(|p| !(p.0.is_finite() && p.1.is_finite())) {
                for piece in dashes(run, s.dash) {
                    for seg in piece.windows(2) {
                        cov.segment(seg[0], seg[1], s.width);
                    }
                    if piece.len() == 1 {
                        cov.disc(piece[0], s.width / 2.0);
                    }
                }
            }
        }
        if s.marker_radius > 0.0 {
            for &p in s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
            {
                cov.disc(p, s.marker_radius);
            }
        }
        let opacity = s.opacity.clamp(0.0, 1.0) as f32;
        for (k, &c) in coverage.iter().enumerate() {
            if c <= 0.0 {
                continue;
            }
            let (x, y) = (clip.x0 as usize + k % w, clip.y0 as usize + k / w);
            let o = (y * width as usize + x) * 3;
            let a = c.min(1.0) * opacity;
            for (ch, target) in rgb[o..o + 3]
                .iter_mut()
                .zip([s.colour.0, s.colour.1, s.colour.2])
            {
                let v = *ch as f32 * (1.0 - a) + target as f32 * a;
                *ch = v.round().clamp(0.0, 255.0) as u8;
            }
        }
    }
}

/// Coverage of one stroke over the clip rectangle, kept as the maximum over its pieces.
struct Coverage<'a> {
    data: &'a mut [f32],
    clip: Clip,
    w: usize,
}

impl Coverage<'_> {
    /// Pixels whose centres lie within `reach` of the box `lo..hi`, clipped.
    fn bounds(&self, lo: (f64, f64), hi: (f64, f64), reach: f64) -> (i32, i32, i32, i32) {
        let c = self.clip;
        let x0 = ((lo.0 - reach).floor() as i32).max(c.x0);
        let x1 = ((hi.0 + reach).ceil() as i32 + 1).min(c.x1);
        let y0 = ((lo.1 - reach).floor() as i32).max(c.y0);
        let y1 = ((hi.1 + reach).ceil() as i32 + 1).min(c.y1);
        (x0, x1, y0, y1)
    }

    fn put(&mut self, x: i32, y: i32, value: f64) {
        if value > 0.0 {
            let k = (y - self.clip.y0) as usize * self.w + (x - self.clip.x0) as usize;
            self.data[k] = self.data[k].max(value.min(1.0) as f32);
        }
    }

    fn segment(&mut self, a: (f64, f64), b: (f64, f64), width: f64) {
        let half = width / 2.0;
        let reach = half + 1.0;
        let lo = (a.0.min(b.0), a.1.min(b.1));
        let hi = (a.0.max(b.0), a.1.max(b.1));
        // Far outside the picture (a diverging fit): nothing to paint, and no huge loop.
        if hi.0 + reach < self.clip.x0 as f64
            || lo.0 - reach > self.clip.x1 as f64
            || hi.1 + reach < self.clip.y0 as f64
            || lo.1 - reach > self.clip.y1 as f64
        {
            return;
        }
        let (x0, x1, y0, y1) = self.bounds(lo, hi, reach);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        for y in y0..y1 {
            for x in x0..x1 {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let t = if len2 > 0.0 {
                    (((px - a.0) * dx + (py - a.1) * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = (px - a.0 - t * dx).hypot(py - a.1 - t * dy);
                self.put(x, y, half + 0.5 - d);
            }
        }
    }

    fn disc(&mut self, c: (f64, f64), radius: f64) {
        let (x0, x1, y0, y1) = self.bounds(c, c, radius + 1.0);
        for y in y0..y1 {
            for x in x0..x1 {
                let d = (x as f64 + 0.5 - c.0).hypot(y as f64 + 0.5 - c.1);
                self.put(x, y, radius + 0.5 - d);
            }
        }
    }
}

/// The pieces of a polyline that are drawn: the whole line, or its dashes.
fn dashes(run: &[(f64, f64)], dash: Option<(f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let Some((on, off)) = dash.filter(|&(on, off)| on > 0.0 && off >= 0.0) else {
        return vec![run.to_vec()];
    };
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let (mut drawing, mut left) = (true, on);
    for seg in run.windows(2) {
        let (mut a, b) = (seg[0], seg[1]);
        let mut len = (b.0 - a.0).hypot(b.1 - a.1);
        while len > 0.0 {
            let step = left.min(len);
            let f = step / len;
            let next = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
            if drawing {
                if current.is_empty() {
                    current.push(a);
                }
                current.push(next);
            }
            len -= step;
            left -= step;
            a = next;
            if left <= 0.0 {
                if drawing {
                    pieces.push(std::mem::take(&mut current));
                }
                drawing = !drawing;
                left = if drawing { on } else { off };
            }
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: u32 = 40;
    const H: u32 = 30;

    fn canvas() -> Vec<u8> {
        vec![255; (W * H * 3) as usize]
    }

    fn full() -> Clip {
        Clip {
            x0: 0,
            x1: W as i32,
            y0: 0,
            y1: H as i32,
        }
    }

    fn at(rgb: &[u8], x: u32, y: u32) -> [u8; 3] {
        let o = ((y * W + x) * 3) as usize;
        [rgb[o], rgb[o + 1], rgb[o + 2]]
    }

    #[test]
    fn sloped_line_has_blended_edges() {
        // A black line of width 2 from (2, 5) to (38, 25): pixels on the centre line are fully
        // black, pixels about one width away are untouched, and in between there are grey
        // levels (the anti-aliasing). A staircase line would have only 0 and 255.
        let mut rgb = canvas();
        paint(
            &mut rgb,
            W,
            full(),
            &[Stroke::line(vec![(2.0, 5.0), (38.0, 25.0)], 2.0, (0, 0, 0))],
        );
        // (20, 15) lies on the line: y = 5 + (20 - 2) * 20/36 = 15.0 at the pixel's left edge;
        // its centre (20.5, 15.5) is 0.19 px from the line, inside the 1 px half width.
        assert_eq!(at(&rgb, 20, 15), [0, 0, 0]);
        assert_eq!(at(&rgb, 20, 25), [255, 255, 255]);
        let greys = rgb.chunks(3).filter(|p| p[0] > 10 && p[0] < 245).count();
        assert!(greys > 30, "{greys} grey pixels");
    }

    #[test]
    fn clip_keeps_paint_inside() {
        let mut rgb = canvas();
        let clip = Clip {
            x0: 10,
            x1: 30,
            y0: 10,
            y1: 20,
        };
        // A line far beyond the picture (a diverging polynomial) paints nothing outside.
        let line = Stroke::line(
            vec![(0.0, 15.0), (40.0, 15.0), (41.0, -1e12)],
            3.0,
            (0, 0, 0),
        );
        paint(&mut rgb, W, clip, &[line]);
        for y in 0..H {
            for x in 0..W {
                let inside = (10..30).contains(&x) && (10..20).contains(&y);
                if !inside {
                    assert_eq!(at(&rgb, x, y), [255, 255, 255], "({x}, {y})");
                }
            }
        }
        assert_eq!(at(&rgb, 20, 14), [0, 0, 0]);
    }

    #[test]
    fn a_non_finite_vertex_splits_the_line() {
        // Undefined survivability (NaN) leaves a gap: nothing is painted between the vertices
        // on either side of it, at x = 15 and x = 25.
        let nan = f64::NAN;
        let pts = vec![
            (5.0, 10.5),
            (15.0, 10.5),
            (20.0, nan),
            (25.0, 10.5),
            (35.0, 10.5),
        ];
        let mut rgb = canvas();
        paint(&mut rgb, W, full(), &[Stroke::line(pts, 2.0, (0, 0, 0))]);
        assert_eq!(at(&rgb, 10, 10), [0, 0, 0]);
        assert_eq!(at(&rgb, 30, 10), [0, 0, 0]);
        assert_eq!(at(&rgb, 20, 10), [255, 255, 255]);
    }

    #[test]
    fn dashes_alternate_on_and_off() {
        // A 20 px line dashed 4 on, 2 off: pieces start at 0, 6, 12, 18 px.
        let pieces = dashes(&[(0.0, 0.0), (20.0, 0.0)], Some((4.0, 2.0)));
        let starts: Vec<f64> = pieces.iter().map(|p| p[0].0).collect();
        assert_eq!(starts, vec![0.0, 6.0, 12.0, 18.0]);
        assert_eq!(pieces[0].last().unwrap().0, 4.0);
        assert_eq!(pieces[3].last().unwrap().0, 20.0);
    }

    #[test]
    fn opacity_blends_with_the_background() {
        // Half opacity of black on white: 255 * 0.5 = 127.5, rounded to 128.
        let mut rgb = canvas();
        let mut s = Stroke::line(vec![(0.0, 10.5), (40.0, 10.5)], 4.0, (0, 0, 0));
        s.opacity = 0.5;
        paint(&mut rgb, W, full(), &[s]);
        assert_eq!(at(&rgb, 20, 10), [128, 128, 128]);
    }

    #[test]
    fn mapping_through_two_points() {
        let m = Mapping::through(((0.0, 0.0), (100.0, 500.0)), ((10.0, 2.0), (600.0, 100.0)));
        assert_eq!(m.map((5.0, 1.0)), (350.0, 300.0));
    }
}
