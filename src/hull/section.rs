//! One station of the hull as a closed polygon in its own plane (y to starboard, z up), and the
//! exact area and first moments of the part below a straight waterline (docs/hull.md 2).

/// A station: the polygon runs up the starboard half-breadths from the lowest to the top
/// waterline, across the deck to port, down the mirrored port side, and closes along the bottom
/// (the lowest waterline). That is counter-clockwise in (y, z), so the shoelace area is >= 0.
#[derive(Debug, Clone)]
pub(crate) struct Section {
    ys: Vec<f64>,
    zs: Vec<f64>,
}

/// The part of a section below a waterline: area and first moments (m^2, m^3), and the chord,
/// the length of the waterline inside the section (m), which is d(area)/d(height) for a unit
/// normal (the waterplane breadth of this station).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Cut {
    pub area: f64,
    pub moment_y: f64,
    pub moment_z: f64,
    pub chord: f64,
}

/// Twice the area and six times the first moments, summed edge by edge (Green's theorem for a
/// polygon: the shoelace formula and its moment forms).
#[derive(Default)]
struct Green {
    a2: f64,
    my6: f64,
    mz6: f64,
}

impl Green {
    #[inline]
    fn edge(&mut self, py: f64, pz: f64, qy: f64, qz: f64, sign: f64) {
        let cross = sign * (py * qz - pz * qy);
        self.a2 += cross;
        self.my6 += (py + qy) * cross;
        self.mz6 += (pz + qz) * cross;
    }
}

impl Section {
    /// The polygon of one row of the offsets table.
    pub fn new(waterlines: &[f64], half_breadths: &[f64]) -> Self {
        let n = waterlines.len();
        let mut ys = Vec::with_capacity(2 * n);
        let mut zs = Vec::with_capacity(2 * n);
        for j in 0..n {
            ys.push(half_breadths[j]);
            zs.push(waterlines[j]);
        }
        for j in (0..n).rev() {
            ys.push(-half_breadths[j]);
            zs.push(waterlines[j]);
        }
        Self { ys, zs }
    }

    /// Smallest and largest value of `ny y + nz z` over the vertices: the waterline heights
    /// (along the normal) at which the section is just dry and just wholly immersed.
    pub fn extent(&self, ny: f64, nz: f64) -> (f64, f64) {
        self.ys
            .iter()
            .zip(&self.zs)
            .map(|(&y, &z)| ny * y + nz * z)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            })
    }

    /// The part of the section where `ny y + nz z <= c` (below the waterline whose unit upward
    /// normal in the section plane is (ny, nz) and whose height along that normal is c).
    ///
    /// The clip follows Sutherland-Hodgman edge by edge, but adds the pieces of the waterline
    /// itself without pairing exits with entries: the polygon edge from an exit point E to the
    /// next entry point N lies on the waterline, so its Green term equals term(O, N) -
    /// term(O, E) for the foot point O = c (ny, nz) on the same line (the triangle O, E, N is
    /// degenerate, and every term is antisymmetric). Each entry adds term(O, N), each exit
    /// subtracts term(O, E). This is exact for any simple polygon, convex or not; the chord is
    /// the same sum of the points' positions along the line.
    pub fn cut(&self, ny: f64, nz: f64, c: f64) -> Cut {
        let n = self.ys.len();
        let (oy, oz) = (c * ny, c * nz);
        let (ty, tz) = (-nz, ny);
        let mut g = Green::default();
        let mut chord = 0.0;
        let (mut ya, mut za) = (self.ys[n - 1], self.zs[n - 1]);
        let mut da = ny * ya + nz * za - c;
        for k in 0..n {
            let (yb, zb) = (self.ys[k], self.zs[k]);
            let db = ny * yb + nz * zb - c;
            if da <= 0.0 {
                if db <= 0.0 {
                    g.edge(ya, za, yb, zb, 1.0);
                } else {
                    // Exit: the edge leaves the water between a and b.
                    let t = da / (da - db);
                    let (yi, zi) = (ya + t * (yb - ya), za + t * (zb - za));
                    g.edge(ya, za, yi, zi, 1.0);
                    g.edge(oy, oz, yi, zi, -1.0);
                    chord -= ty * yi + tz * zi;
                }
            } else if db <= 0.0 {
                // Entry.
                let t = da / (da - db);
                let (yi, zi) = (ya + t * (yb - ya), za + t * (zb - za));
                g.edge(oy, oz, yi, zi, 1.0);
                chord += ty * yi + tz * zi;
                g.edge(yi, zi, yb, zb, 1.0);
            }
            (ya, za, da) = (yb, zb, db);
        }
        Cut {
            area: 0.5 * g.a2,
            moment_y: g.my6 / 6.0,
            moment_z: g.mz6 / 6.0,
            chord: chord.abs(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent check: build the clipped polygon explicitly (Sutherland-Hodgman, valid for
    /// convex polygons) and take its shoelace area and centroid.
    fn clip_shoelace(poly: &[(f64, f64)], ny: f64, nz: f64, c: f64) -> (f64, f64, f64) {
        let mut out = Vec::new();
        for k in 0..poly.len() {
            let a = poly[(k + poly.len() - 1) % poly.len()];
            let b = poly[k];
            let da = ny * a.0 + nz * a.1 - c;
            let db = ny * b.0 + nz * b.1 - c;
            let cross = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            match (da <= 0.0, db <= 0.0) {
                (true, true) => out.push(b),
                (true, false) => out.push(cross(da / (da - db))),
                (false, true) => {
                    out.push(cross(da / (da - db)));
                    out.push(b)
                }
                (false, false) => {}
            }
        }
        let (mut a, mut cy, mut cz) = (0.0, 0.0, 0.0);
        for k in 0..out.len() {
            let p = out[k];
            let q = out[(k + 1) % out.len()];
            let cr = p.0 * q.1 - q.0 * p.1;
            a += cr / 2.0;
            cy += (p.0 + q.0) * cr / 6.0;
            cz += (p.1 + q.1) * cr / 6.0;
        }
        (a, cy, cz)
    }

    #[test]
    fn a_rectangle_cut_at_any_angle_matches_the_explicit_clip() {
        // Beam 10 m, depth 8 m, given as three waterlines so the polygon has collinear points.
        let s = Section::new(&[0.0, 3.0, 8.0], &[5.0, 5.0, 5.0]);
        let rect = [(5.0, 0.0), (5.0, 8.0), (-5.0, 8.0), (-5.0, 0.0)];
        for deg in (0..=360).step_by(7) {
            let phi = (deg as f64).to_radians();
            let (ny, nz) = (-phi.sin(), phi.cos());
            let (lo, hi) = s.extent(ny, nz);
            for f in [0.0, 0.1, 0.37, 0.5, 0.81, 1.0] {
                let c = lo + f * (hi - lo);
                let cut = s.cut(ny, nz, c);
                let (a, my, mz) = clip_shoelace(&rect, ny, nz, c);
                assert!(
                    (cut.area - a).abs() < 1e-12 * 80.0,
                    "{deg} {f}: {cut:?} {a}"
                );
                assert!((cut.moment_y - my).abs() < 1e-11 * 400.0, "{deg} {f}");
                assert!((cut.moment_z - mz).abs() < 1e-11 * 400.0, "{deg} {f}");
            }
        }
    }

    #[test]
    fn a_non_convex_section_cut_matches_a_sum_of_clipped_triangles() {
        // Independent exact area and moments of a non-convex polygon below a line: the signed
        // fan of triangles (0, 0), p_k, p_k+1 covers the polygon with signs that add up to its
        // indicator; each triangle is convex, so the explicit clip above applies to it.
        let zs = [0.0, 1.0, 2.0, 3.0, 4.0];
        let hb = [2.0, 4.0, 1.0, 4.0, 3.0];
        let s = Section::new(&zs, &hb);
        let mut poly: Vec<(f64, f64)> = zs.iter().zip(&hb).map(|(&z, &y)| (y, z)).collect();
        poly.extend(zs.iter().zip(&hb).rev().map(|(&z, &y)| (-y, z)));
        for deg in [0.0_f64, 15.0, 40.0, 90.0, 150.0, 200.0, 300.0] {
            let phi = deg.to_radians();
            let (ny, nz) = (-phi.sin(), phi.cos());
            let (lo, hi) = s.extent(ny, nz);
            for f in [0.2, 0.45, 0.7, 0.95] {
                let c = lo + f * (hi - lo);
                let (mut a, mut my, mut mz) = (0.0, 0.0, 0.0);
                for k in 0..poly.len() {
                    let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
                    let orient = p.0 * q.1 - p.1 * q.0;
                    if orient == 0.0 {
                        continue;
                    }
                    let tri = if orient > 0.0 {
                        [(0.0, 0.0), p, q]
                    } else {
                        [(0.0, 0.0), q, p]
                    };
                    let (ta, ty, tz) = clip_shoelace(&tri, ny, nz, c);
                    let sign = orient.signum();
                    a += sign * ta;
                    my += sign * ty;
                    mz += sign * tz;
                }
                let cut = s.cut(ny, nz, c);
                assert!((cut.area - a).abs() < 1e-12, "{deg} {f}: {} {a}", cut.area);
                assert!((cut.moment_y - my).abs() < 1e-11, "{deg} {f}");
                assert!((cut.moment_z - mz).abs() < 1e-11, "{deg} {f}");
            }
        }
    }

    #[test]
    fn the_chord_is_the_derivative_of_the_area() {
        // A non-convex section (a tumblehome above a narrow waist): the chord must still be the
        // waterline length inside, d(area)/dc, by central differences (area is piecewise
        // quadratic in c, so the difference is exact away from vertices up to rounding).
        let s = Section::new(&[0.0, 1.0, 2.0, 3.0, 4.0], &[2.0, 4.0, 1.0, 4.0, 3.0]);
        for deg in [0.0_f64, 20.0, 65.0, 90.0, 135.0, 180.0, 250.0] {
            let phi = deg.to_radians();
            let (ny, nz) = (-phi.sin(), phi.cos());
            let (lo, hi) = s.extent(ny, nz);
            for f in [0.13, 0.29, 0.44, 0.61, 0.77, 0.93] {
                let c = lo + f * (hi - lo);
                let h = 1e-6;
                let d = (s.cut(ny, nz, c + h).area - s.cut(ny, nz, c - h).area) / (2.0 * h);
                assert!((s.cut(ny, nz, c).chord - d).abs() < 1e-6, "{deg} {f}");
            }
        }
        // Upright: the chord of a symmetric section is twice the half-breadth.
        let cut = s.cut(0.0, 1.0, 2.5);
        assert!((cut.chord - 5.0).abs() < 1e-14, "{cut:?}");
        // Fully immersed and dry.
        assert_eq!(s.cut(0.0, 1.0, 5.0).chord, 0.0);
        assert_eq!(s.cut(0.0, 1.0, -1.0).area, 0.0);
    }
}
