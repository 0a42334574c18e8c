//! Tests of the hull module against closed forms (derived in the comments) and against
//! independent computations written here.

use super::*;
use std::f64::consts::PI;

const RHO: f64 = 1025.0;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A box barge: length l, beam b, depth d; `nz` waterlines and `nx` stations, evenly spaced.
fn box_hull(l: f64, b: f64, d: f64, nx: usize, nz: usize) -> Hull {
    let xs: Vec<f64> = (0..nx).map(|i| l * i as f64 / (nx - 1) as f64).collect();
    let zs: Vec<f64> = (0..nz).map(|j| d * j as f64 / (nz - 1) as f64).collect();
    let hb = vec![vec![0.5 * b; nz]; nx];
    Hull::new(Offsets::new(xs, zs, hb).unwrap()).unwrap()
}

/// The Wigley hull y = (B/2)(1 - xi^2)(1 - zeta^2), xi = 2x/L - 1 from the aft perpendicular,
/// zeta = (T - z)/T the depth below the waterline over T, tabulated on n x n points with the
/// top waterline at z = T (the deck).
fn wigley(l: f64, b: f64, t: f64, n: usize) -> Hull {
    let xs: Vec<f64> = (0..n).map(|i| l * i as f64 / (n - 1) as f64).collect();
    let zs: Vec<f64> = (0..n).map(|j| t * j as f64 / (n - 1) as f64).collect();
    let hb = xs
        .iter()
        .map(|&x| {
            let xi = 2.0 * x / l - 1.0;
            zs.iter()
                .map(|&z| {
                    let zeta = (t - z) / t;
                    0.5 * b * (1.0 - xi * xi) * (1.0 - zeta * zeta)
                })
                .collect()
        })
        .collect();
    Hull::new(Offsets::new(xs, zs, hb).unwrap()).unwrap()
}

#[test]
fn wigley_hull_volume_kb_bm_against_the_analytic_values() {
    // Closed forms (L, B, T; xi = 2x/L - 1 in [-1, 1], zeta = depth / T in [0, 1]):
    //   V   = 2 int int y dx dz = B (L/2) int (1-xi^2) dxi * T int (1-zeta^2) dzeta
    //       = B (L/2)(4/3) T (2/3) = 4 L B T / 9.
    //   The centroid depth below the waterline is T int zeta (1-zeta^2) / int (1-zeta^2)
    //       = T (1/4)/(2/3) = 3 T / 8, so KB above the keel (base line) is T - 3T/8 = 5 T / 8:
    //       the notes' 5T/8 is the keel convention; 3T/8 is the depth below the waterline.
    //   A_w = 2 (B/2)(L/2) int (1-xi^2) dxi = 2 L B / 3.
    //   I_T = (2/3) int y^3 dx = (2/3)(B/2)^3 (L/2) int (1-xi^2)^3 dxi = (2/3)(B^3/8)(L/2)(32/35)
    //       = 4 B^3 L / 105, so BM = I_T / V = 3 B^2 / (35 T).
    //   I_L = 2 int x'^2 y dx' = B (L/2)^3 int xi^2 (1-xi^2) dxi = B L^3 / 30 (about LCF = L/2),
    //       so BM_L = 3 L^2 / (40 T).
    //   CB = V / (L B T) = 4/9.
    //
    // The discrete values on the table are known exactly too. Each section is a polygon, its
    // area the trapezoidal rule in z on 1 - zeta^2 (quadratic): trapezoid - exact = -h^2/6 on
    // [0, 1] (Euler-Maclaurin, exact for a quadratic), relative -h_z^2 / 4. Along x the
    // trapezoidal rule on 1 - xi^2 with step h_xi = 2/(n-1): relative -h_xi^2 / 4. Separable,
    // so V_table = V (1 - h_z^2/4)(1 - h_xi^2/4). The z-moment of the linear interpolant of
    // u(2-u) (u = z/T) is 5/12 - h_z^2/12, so KB_table = T (5 - h_z^2)/(8 - 2 h_z^2).
    // I_T: trapezoid on (1-xi^2)^3 has f' = 0 at both ends, error h^4/720 * 96 (relative 9e-7).
    let (l, b, t, n) = (100.0, 10.0, 6.25, 41);
    let hull = wigley(l, b, t, n);
    let h = hull.upright(t, RHO).unwrap();
    let (hz, hxi) = (1.0 / (n - 1) as f64, 2.0 / (n - 1) as f64);
    let v = 4.0 * l * b * t / 9.0;
    let v_table = v * (1.0 - hz * hz / 4.0) * (1.0 - hxi * hxi / 4.0);
    let kb = 5.0 * t / 8.0;
    let kb_table = t * (5.0 - hz * hz) / (8.0 - 2.0 * hz * hz);
    let it_table = 4.0 * b.powi(3) * l / 105.0 * (1.0 + hxi.powi(4) * 96.0 / 720.0 / (32.0 / 35.0));
    let bm = 3.0 * b * b / (35.0 * t);
    let aw = 2.0 * l * b / 3.0;
    let bml = 3.0 * l * l / (40.0 * t);
    println!(
        "wigley 41x41: V err {:.2e}, KB err {:.2e}, BM err {:.2e}, Aw err {:.2e}, BM_L err {:.2e}, CB err {:.2e}",
        rel(h.volume_m3, v),
        rel(h.kb_m, kb),
        rel(h.bm_m, bm),
        rel(h.waterplane_area_m2, aw),
        rel(h.bml_m, bml),
        rel(h.block_coefficient, 4.0 / 9.0)
    );
    // BM_L: the waterline is linear between stations and integrated exactly, which errs by
    // -(h_xi^2/6)(2/3) / (4/15) = -1.04e-3 in I_L, so BM_L = I_L / V by -2.6e-4.
    // Against the analytic values, tolerances from the error terms above (h = 1/40, 1/20):
    // V -7.8e-4, KB +3.1e-5, BM +7.8e-4, A_w -6.3e-4, BM_L -2.6e-4.
    assert!(rel(h.volume_m3, v) < 1e-3);
    assert!(rel(h.kb_m, kb) < 5e-5);
    assert!(rel(h.bm_m, bm) < 1e-3);
    assert!(rel(h.waterplane_area_m2, aw) < 1e-3);
    assert!(rel(h.bml_m, bml) < 4e-4);
    assert!(rel(h.block_coefficient, 4.0 / 9.0) < 1e-3);
    // Against the predicted discrete values: rounding only.
    assert!(rel(h.volume_m3, v_table) < 1e-12, "{}", h.volume_m3);
    assert!(rel(h.kb_m, kb_table) < 1e-12, "{}", h.kb_m);
    assert!(rel(h.bm_m * h.volume_m3, it_table) < 1e-7, "{}", h.bm_m);
    assert!(rel(h.waterplane_area_m2, aw * (1.0 - hxi * hxi / 4.0)) < 1e-12);
    // Fore-aft symmetric: LCB = LCF = L/2.
    assert!((h.lcb_m - 50.0).abs() < 1e-10 && (h.lcf_m - 50.0).abs() < 1e-10);
    assert!((h.km_m - h.kb_m - h.bm_m).abs() < 1e-14);
    assert_eq!(h.breadth_m, b);
    assert_eq!(h.displacement_kg, RHO * h.volume_m3);
}

#[test]
fn box_barge_upright_hydrostatics_are_exact() {
    // L B T box: V = L B T, KB = T/2, BM = B^2/(12 T), BM_L = L^2/(12 T), A_w = L B, CB = 1,
    // TPC = rho L B / 1e5 t/cm, MCT = rho V BM_L / L / 1e5 t m/cm. Exact on any table of a box.
    let (l, b, d, t) = (20.0, 10.0, 8.0, 5.0);
    for (nx, nz) in [(2, 2), (5, 17)] {
        let hull = box_hull(l, b, d, nx, nz);
        let h = hull.upright(t, RHO).unwrap();
        let close = |a: f64, e: f64| assert!(rel(a, e) < 1e-13, "{a} {e}");
        close(h.volume_m3, l * b * t);
        close(h.kb_m, t / 2.0);
        close(h.bm_m, b * b / (12.0 * t));
        close(h.bml_m, l * l / (12.0 * t));
        close(h.waterplane_area_m2, l * b);
        close(h.lcb_m, l / 2.0);
        close(h.lcf_m, l / 2.0);
        close(h.block_coefficient, 1.0);
        close(h.tpc_t_cm(), RHO * l * b / 1e5);
        close(
            h.mct_t_m_cm(),
            RHO * l * b * t * (l * l / (12.0 * t)) / l / 1e5,
        );
        close(
            h.mct_t_m_cm_with_kg(4.0),
            RHO * l * b * t * (t / 2.0 + l * l / (12.0 * t) - 4.0) / l / 1e5,
        );
        // The draught for the displacement returns the draught.
        let back = hull
            .draught_for_displacement(h.displacement_kg, RHO)
            .unwrap();
        assert!((back - t).abs() < 1e-12, "{back}");
    }
}

/// Box KN in closed form for beam b, depth d, draught t at heel phi (rad) while the bilge
/// stays immersed: wall-sided until the deck edge reaches the water (tan phi <= 2 (d - t) / b),
/// then with the emerged triangle at the high deck edge. None outside those two regimes.
fn box_kn_closed_form(b: f64, d: f64, t: f64, phi: f64) -> Option<f64> {
    let tan = phi.tan();
    if tan <= 2.0 * (d - t) / b && tan <= 2.0 * t / b {
        // Wall-sided: KN = sin(phi) (KB + BM (1 + tan^2(phi) / 2)), KB = t/2, BM = b^2/(12 t).
        return Some(phi.sin() * (t / 2.0 + b * b / (12.0 * t) * (1.0 + 0.5 * tan * tan)));
    }
    // Deck edge immersed: the dry part is the triangle at the port deck corner (-b/2, d) with
    // legs p along the deck and q = p tan(phi) down the side, area p q / 2 = b (d - t), so
    // p = sqrt(2 b (d - t) / tan(phi)); valid while p <= b and q <= d (bilge still wet).
    let p = (2.0 * b * (d - t) / tan).sqrt();
    let q = p * tan;
    if p > b || q > d {
        return None;
    }
    let at = 0.5 * p * q;
    let a = b * t;
    // Centroid = (rectangle moment - triangle moment) / immersed area; the triangle's centroid
    // is (-b/2 + p/3, d - q/3), the rectangle's (0, d/2).
    let yb = -at * (-0.5 * b + p / 3.0) / a;
    let zb = (b * d * 0.5 * d - at * (d - q / 3.0)) / a;
    Some(yb * phi.cos() + zb * phi.sin())
}

/// Independent clip of a rectangle section of beam b and depth d below n . (y, z) = c: the four
/// corners clipped explicitly, (area, int y dA, int z dA) by the shoelace formula (no code
/// shared with the module).
fn rect_clip(b: f64, d: f64, ny: f64, nz: f64, c: f64) -> (f64, f64, f64) {
    let rect = [(0.5 * b, 0.0), (0.5 * b, d), (-0.5 * b, d), (-0.5 * b, 0.0)];
    let mut out: Vec<(f64, f64)> = Vec::new();
    for k in 0..4 {
        let p = rect[(k + 3) % 4];
        let q = rect[k];
        let dp = ny * p.0 + nz * p.1 - c;
        let dq = ny * q.0 + nz * q.1 - c;
        let x = |s: f64| (p.0 + s * (q.0 - p.0), p.1 + s * (q.1 - p.1));
        if dp <= 0.0 && dq <= 0.0 {
            out.push(q);
        } else if dp <= 0.0 {
            out.push(x(dp / (dp - dq)));
        } else if dq <= 0.0 {
            out.push(x(dp / (dp - dq)));
            out.push(q);
        }
    }
    let (mut a, mut my, mut mz) = (0.0, 0.0, 0.0);
    for k in 0..out.len() {
        let (p, q) = (out[k], out[(k + 1) % out.len()]);
        let cr = p.0 * q.1 - q.0 * p.1;
        a += cr / 2.0;
        my += (p.0 + q.0) * cr / 6.0;
        mz += (p.1 + q.1) * cr / 6.0;
    }
    (a, my, mz)
}

/// Independent KN of a box of beam b, depth d, draught t at heel phi: the rectangle clip and a
/// bisection on the waterline height for the area b t.
fn box_kn_shoelace(b: f64, d: f64, t: f64, phi: f64) -> f64 {
    let (ny, nz) = (-phi.sin(), phi.cos());
    let (mut lo, mut hi) = (-b - d, b + d);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if rect_clip(b, d, ny, nz, m).0 < b * t {
            lo = m;
        } else {
            hi = m;
        }
    }
    let (a, my, mz) = rect_clip(b, d, ny, nz, 0.5 * (lo + hi));
    (my / a) * phi.cos() + (mz / a) * phi.sin()
}

#[test]
fn box_barge_on_a_steep_wave_past_deck_edge_immersion_against_an_independent_sum() {
    // L 60, B 10, D 6, T 3.5 on a wave 60 m long and 4 m high, crest at 15 m, heels to 60 deg:
    // deck edges under water and bilges out along parts of the length. The independent model
    // is the same discrete one built from scratch: each of 31 stations clipped by rect_clip at
    // c0 + eta(x_i), the trapezoidal rule along x, c0 by bisection on the volume.
    let (l, b, d, t) = (60.0, 10.0, 6.0, 3.5);
    let n = 31;
    let hull = box_hull(l, b, d, n, 2);
    let kg = 3.0;
    let loading = Loading::at_draught(&hull, t, kg, false).unwrap();
    let wave = Wave::new(60.0, 4.0, 15.0).unwrap();
    let xs: Vec<f64> = (0..n).map(|i| l * i as f64 / (n - 1) as f64).collect();
    let h = l / (n - 1) as f64;
    let w = |i: usize| if i == 0 || i == n - 1 { h / 2.0 } else { h };
    let eta = |x: f64| 2.0 * (2.0 * PI / 60.0 * (x - 15.0)).cos();
    let v = l * b * t;
    let mut worst: f64 = 0.0;
    for deg in [10.0, 25.0, 40.0, 60.0] {
        let phi = f64::to_radians(deg);
        let (ny, nz) = (-phi.sin(), phi.cos());
        let sums = |c0: f64| {
            (0..n).fold((0.0, 0.0, 0.0), |(a, my, mz), i| {
                let (sa, sy, sz) = rect_clip(b, d, ny, nz, c0 + eta(xs[i]));
                (a + w(i) * sa, my + w(i) * sy, mz + w(i) * sz)
            })
        };
        let (mut lo, mut hi) = (-30.0, 30.0);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if sums(m).0 < v {
                lo = m;
            } else {
                hi = m;
            }
        }
        let (a, my, mz) = sums(0.5 * (lo + hi));
        let kn = my / a * phi.cos() + mz / a * phi.sin();
        let f = hull.float(&loading, phi, Some(&wave)).unwrap();
        worst = worst.max((f.kn_m - kn).abs());
        assert!((f.kn_m - kn).abs() < 1e-9, "{deg}: {} {kn}", f.kn_m);
        assert!((f.height_m - 0.5 * (lo + hi)).abs() < 1e-9, "{deg}");
    }
    println!("box on a steep wave, 10 .. 60 deg: KN max err {worst:.2e} m");
}

#[test]
fn box_barge_kn_at_any_heel_against_closed_forms_and_an_independent_clip() {
    // Beam 10, depth 8, draught 5: the deck edge immerses at atan(0.6) = 31.0 deg, the bilge
    // emerges in the wall-sided regime at 45 deg, with the deck edge wet from 31 deg on.
    let (l, b, d, t) = (20.0, 10.0, 8.0, 5.0);
    let hull = box_hull(l, b, d, 3, 9);
    let loading = Loading::at_draught(&hull, t, 4.0, false).unwrap();
    let mut worst_closed: f64 = 0.0;
    let mut closed_count = 0;
    for deg in [5.0, 10.0, 20.0, 30.0, 33.0, 35.0, 40.0, 45.0] {
        let phi = f64::to_radians(deg);
        let f = hull.float(&loading, phi, None).unwrap();
        let e = box_kn_closed_form(b, d, t, phi).expect("regime covered");
        worst_closed = worst_closed.max((f.kn_m - e).abs());
        closed_count += 1;
        assert!((f.kn_m - e).abs() < 1e-10, "{deg}: {} vs {e}", f.kn_m);
        assert!((f.gz_m - (e - 4.0 * phi.sin())).abs() < 1e-10);
        assert!(rel(f.volume_m3, l * b * t) < 1e-12);
    }
    // Lying on its side: KN(90) = D/2 exactly (immersed width b t / d = 6.25 < b); capsized
    // upside down: KN(180) = 0.
    let f90 = hull.float(&loading, PI / 2.0, None).unwrap();
    assert!((f90.kn_m - d / 2.0).abs() < 1e-10, "{}", f90.kn_m);
    let f180 = hull.float(&loading, PI, None).unwrap();
    assert!(f180.kn_m.abs() < 1e-10, "{}", f180.kn_m);
    // Every 5 degrees from -180 to 180 against the independent clip (deck edge under water,
    // bilge out, both).
    let mut worst: f64 = 0.0;
    for k in -36..=36 {
        let phi = f64::to_radians(5.0 * k as f64);
        let f = hull.float(&loading, phi, None).unwrap();
        let e = box_kn_shoelace(b, d, t, phi);
        worst = worst.max((f.kn_m - e).abs());
    }
    println!(
        "box KN: {closed_count} closed-form heels max err {worst_closed:.2e} m; 73 heels vs independent clip max err {worst:.2e} m"
    );
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn cross_curves_of_a_box_are_the_closed_forms() {
    // KN by displacement and heel; each row is the box at its draught T = V / (L B), wall-sided
    // at 10 deg for every draught here (tan 10 deg = 0.18 < 2 min(T, D - T) / B).
    let (l, b, d) = (20.0, 10.0, 8.0);
    let hull = box_hull(l, b, d, 2, 2);
    let volumes = [400.0, 800.0, 1000.0];
    let heels = [f64::to_radians(10.0), f64::to_radians(40.0), PI / 2.0];
    for free in [false, true] {
        let kn = hull.cross_curves(&volumes, &heels, free).unwrap();
        for (row, &v) in kn.iter().zip(&volumes) {
            let t = v / (l * b);
            let e = box_kn_closed_form(b, d, t, heels[0]).unwrap();
            assert!((row[0] - e).abs() < 1e-10, "{v}: {} {e}", row[0]);
            assert!((row[1] - box_kn_shoelace(b, d, t, heels[1])).abs() < 1e-10);
            // On its side KN = D/2 while the immersed width b t / d stays below b.
            assert!((row[2] - d / 2.0).abs() < 1e-10, "{v}: {}", row[2]);
        }
    }
    assert!(hull.cross_curves(&[2000.0], &heels, false).is_err());
}

#[test]
fn gz_is_odd_in_heel() {
    // Port-starboard symmetry: GZ(-phi) = -GZ(phi), calm water and on a wave, fixed and free
    // trim (the Wigley hull is fore-aft symmetric; the wave crest off amidships is not).
    let hull = wigley(100.0, 10.0, 6.25, 21);
    let wave = Wave::new(90.0, 3.0, 30.0).unwrap();
    for free in [false, true] {
        let loading = Loading::at_draught(&hull, 5.0, 4.0, free).unwrap();
        for w in [None, Some(&wave)] {
            for deg in [3.0, 17.0, 45.0, 80.0, 120.0, 170.0] {
                let phi = f64::to_radians(deg);
                let p = hull.float(&loading, phi, w).unwrap().gz_m;
                let m = hull.float(&loading, -phi, w).unwrap().gz_m;
                assert!((p + m).abs() < 1e-9, "{free} {deg}: {p} {m}");
            }
        }
        let f = hull.float(&loading, 0.0, None).unwrap();
        assert!(f.gz_m.abs() < 1e-12);
    }
}

#[test]
fn gm_is_km_minus_kg_and_the_initial_slope_of_gz() {
    let hull = wigley(100.0, 10.0, 6.25, 41);
    let h = hull.upright(5.0, RHO).unwrap();
    let kg = 3.0;
    let loading = Loading::at_draught(&hull, 5.0, kg, false).unwrap();
    let gm = hull.gm(&loading, None).unwrap();
    assert!((gm - (h.km_m - kg)).abs() < 1e-12, "{gm} {}", h.km_m - kg);
    // GZ = GM phi + O(phi^3): central slope at 0.001 rad.
    let e = 1e-3;
    let slope = (hull.float(&loading, e, None).unwrap().gz_m
        - hull.float(&loading, -e, None).unwrap().gz_m)
        / (2.0 * e);
    assert!((slope - gm).abs() < 1e-4 * gm, "{slope} {gm}");
    // On a wave the same holds with the wave's waterline: GM in waves is the slope of GZ in
    // waves (free trim, crest off amidships).
    let free = Loading::at_draught(&hull, 5.0, kg, true).unwrap();
    let wave = Wave::new(100.0, 4.0, 20.0).unwrap();
    let gmw = hull.gm(&free, Some(&wave)).unwrap();
    let slope = (hull.float(&free, e, Some(&wave)).unwrap().gz_m
        - hull.float(&free, -e, Some(&wave)).unwrap().gz_m)
        / (2.0 * e);
    assert!((slope - gmw).abs() < 1e-3 * gm, "{slope} {gmw}");
}

#[test]
fn the_waterplane_is_the_derivative_of_the_volume() {
    // dV/dT = A_w (so TPC is consistent with the volume curve); V(T) is piecewise quadratic in T
    // between waterlines, so a central difference inside one layer is exact up to rounding.
    let hull = wigley(100.0, 10.0, 6.25, 41);
    let t = 4.1; // between waterlines 4.0625 and 4.21875
    let dt = 1e-3;
    let dv = (hull.upright(t + dt, RHO).unwrap().volume_m3
        - hull.upright(t - dt, RHO).unwrap().volume_m3)
        / (2.0 * dt);
    let aw = hull.upright(t, RHO).unwrap().waterplane_area_m2;
    assert!(rel(dv, aw) < 1e-9, "{dv} {aw}");
    // And the draught for a displacement inverts the volume curve.
    let m = hull.upright(t, RHO).unwrap().displacement_kg;
    let back = hull.draught_for_displacement(m, RHO).unwrap();
    assert!((back - t).abs() < 1e-11, "{back}");
}

/// Box of beam b on a wave along it: the closed-form balance and centre of buoyancy while every
/// section stays wall-sided. With the waterline plane at height c(x) = c0 + s (x - x_ref) +
/// a cos(k (x - x_c)) along the inclined normal, the local draught at the centre line is
/// h(x) = c(x) / cos(phi); a wall-sided rectangle section has area b h, centroid
/// y = b^2 tan(phi) / (12 h), z = h/2 + b^2 tan^2(phi) / (24 h). Integrals over [0, L] of
/// cos(k (x - x_c)), cos^2 and x cos are elementary.
struct BoxOnWave {
    l: f64,
    b: f64,
    a: f64,
    k: f64,
    xc: f64,
}

impl BoxOnWave {
    fn s1(&self) -> f64 {
        let (k, xc, l) = (self.k, self.xc, self.l);
        ((k * (l - xc)).sin() + (k * xc).sin()) / k
    }
    fn s2(&self) -> f64 {
        let (k, xc, l) = (self.k, self.xc, self.l);
        l / 2.0 + ((2.0 * k * (l - xc)).sin() + (2.0 * k * xc).sin()) / (4.0 * k)
    }
    fn sx(&self) -> f64 {
        // int_0^L x cos(k (x - xc)) dx = [x sin(k(x-xc))/k + cos(k(x-xc))/k^2]_0^L
        let (k, xc, l) = (self.k, self.xc, self.l);
        l * (k * (l - xc)).sin() / k + ((k * (l - xc)).cos() - (k * xc).cos()) / (k * k)
    }
    /// (c0, KN, GM) at heel phi for volume v, trim fixed at zero slope, centre of gravity kg.
    fn fixed(&self, v: f64, phi: f64, kg: f64) -> (f64, f64, f64) {
        let (l, b, a) = (self.l, self.b, self.a);
        let (cos, tan) = (phi.cos(), phi.tan());
        // V = b int h = b (c0 L + a S1) / cos(phi)
        let c0 = (v * cos / b - a * self.s1()) / l;
        let int_h2 = (c0 * c0 * l + 2.0 * c0 * a * self.s1() + a * a * self.s2()) / (cos * cos);
        let yb = b.powi(3) * l * tan / 12.0 / v;
        let zb = (0.5 * b * int_h2 + b.powi(3) * l * tan * tan / 24.0) / v;
        let kn = yb * cos + zb * phi.sin();
        // GM upright on the wave: KB + I_T / V - KG, I_T = b^3 L / 12.
        let int_h2_0 = c0 * c0 * l + 2.0 * c0 * a * self.s1() + a * a * self.s2();
        let gm = 0.5 * b * int_h2_0 / v + b.powi(3) * l / 12.0 / v - kg;
        (c0, kn, gm)
    }
    /// (c0, slope) upright with free trim: V / b = c0 L + a S1 (the slope term integrates to
    /// zero about x_ref = L/2), LCG V / b = c0 L^2/2 + s L^3/12 + a Sx.
    fn free(&self, v: f64, lcg: f64) -> (f64, f64) {
        let (l, b, a) = (self.l, self.b, self.a);
        let c0 = (v / b - a * self.s1()) / l;
        let s = (lcg * v / b - c0 * l * l / 2.0 - a * self.sx()) * 12.0 / l.powi(3);
        (c0, s)
    }
}

#[test]
fn box_barge_on_a_wave_against_the_closed_form_integrals() {
    // L 100, B 10, D 8, T 4; wave 80 m long, 2 m high, crest at x = 30 m (not symmetric about
    // amidships). 401 stations: the trapezoidal rule on the cosine profile errs by about
    // (h^2/12) a k^2 per unit length, 1e-6 relative here; tolerances 1e-5 m.
    let (l, b, d, t) = (100.0, 10.0, 8.0, 4.0);
    let hull = box_hull(l, b, d, 401, 3);
    let kg = 3.5;
    let wave = Wave::new(80.0, 2.0, 30.0).unwrap();
    let cf = BoxOnWave {
        l,
        b,
        a: 1.0,
        k: 2.0 * PI / 80.0,
        xc: 30.0,
    };
    let v = l * b * t;
    let fixed = Loading::at_draught(&hull, t, kg, false).unwrap();
    let mut worst: f64 = 0.0;
    for deg in [0.0, 5.0, 10.0, 15.0] {
        // Wall-sided throughout: h in [3, 5] / cos(phi), (b/2) tan(15 deg) = 1.34.
        let phi = f64::to_radians(deg);
        let f = hull.float(&fixed, phi, Some(&wave)).unwrap();
        let (c0, kn, _) = cf.fixed(v, phi, kg);
        assert!((f.height_m - c0).abs() < 1e-5, "{deg}: {} {c0}", f.height_m);
        assert!((f.kn_m - kn).abs() < 1e-5, "{deg}: {} {kn}", f.kn_m);
        worst = worst.max((f.kn_m - kn).abs());
    }
    let gm = hull.gm(&fixed, Some(&wave)).unwrap();
    let (_, _, gm_cf) = cf.fixed(v, 0.0, kg);
    println!(
        "box on wave: KN max err {worst:.2e} m, GM {gm:.6} vs {gm_cf:.6} (err {:.2e})",
        (gm - gm_cf).abs()
    );
    assert!((gm - gm_cf).abs() < 1e-5);
    // Free trim, LCG amidships: the wave trims the box; slope and height in closed form.
    let free = Loading::new(v, kg, Trim::Free { lcg_m: 50.0 }).unwrap();
    let f = hull.float(&free, 0.0, Some(&wave)).unwrap();
    let (c0, s) = cf.free(v, 50.0);
    assert!((f.height_m - c0).abs() < 1e-5, "{} {c0}", f.height_m);
    // The slope is a small difference of moments; its trapezoidal error (h^2/12) times the
    // end derivatives of the wave moment is about 5e-7 here.
    assert!((f.trim_slope - s).abs() < 2e-6, "{} {s}", f.trim_slope);
    assert!((f.centre_of_buoyancy_m[0] - 50.0).abs() < 1e-9);
    assert!(s.abs() > 1e-4, "the case must trim: {s}");
}

#[test]
fn free_trim_balances_the_longitudinal_moment() {
    // A hull fuller aft than forward (breadth falls linearly to the bow): at heel the LCB must
    // stay at LCG, with a trim the fixed-trim run does not have.
    let xs: Vec<f64> = (0..21).map(|i| 5.0 * i as f64).collect();
    let zs: Vec<f64> = (0..9).map(|j| j as f64).collect();
    let hb = xs
        .iter()
        .map(|&x| {
            zs.iter()
                .map(|&z| (6.0 - 4.0 * x / 100.0) * (z / 8.0).sqrt())
                .collect()
        })
        .collect();
    let hull = Hull::new(Offsets::new(xs, zs, hb).unwrap()).unwrap();
    let free = Loading::at_draught(&hull, 4.0, 3.0, true).unwrap();
    let Trim::Free { lcg_m } = free.trim else {
        unreachable!()
    };
    let upright = hull.float(&free, 0.0, None).unwrap();
    assert!(upright.trim_slope.abs() < 1e-12, "{}", upright.trim_slope);
    assert!((upright.height_m - 4.0).abs() < 1e-10);
    for deg in [20.0, 50.0, 100.0] {
        let f = hull.float(&free, f64::to_radians(deg), None).unwrap();
        assert!((f.centre_of_buoyancy_m[0] - lcg_m).abs() < 1e-9, "{deg}");
        assert!(rel(f.volume_m3, free.volume_m3) < 1e-12);
        assert!(f.trim_slope.abs() > 1e-5, "{deg}: {}", f.trim_slope);
    }
    // An LCG outside the hull cannot be balanced: an error naming it.
    let bad = Loading::new(free.volume_m3, 3.0, Trim::Free { lcg_m: -30.0 }).unwrap();
    let e = hull.float(&bad, 0.3, None).unwrap_err().to_string();
    assert!(
        e.starts_with("no trim balances LCG = -30 m (heel 17.189 deg"),
        "{e}"
    );
}

#[test]
fn the_joint_newton_trim_balance_agrees_with_the_nested_search() {
    // Two ways to the same floating position with free trim: Newton on (c0, s) with the exact
    // Jacobian (the default) and Brent on s around the bracketed heave balance (the fallback).
    let hull = wigley(100.0, 10.0, 6.25, 41);
    let free = Loading::at_draught(&hull, 4.5, 3.0, true).unwrap();
    let wave = Wave::new(120.0, 4.0, 10.0).unwrap();
    for w in [None, Some(&wave)] {
        for deg in [0.0, 12.0, 35.0, 70.0, 110.0, 165.0] {
            let phi = f64::to_radians(deg);
            let a = hull.float_with(&free, phi, w, true).unwrap();
            let b = hull.float_with(&free, phi, w, false).unwrap();
            assert!(
                (a.trim_slope - b.trim_slope).abs() < 1e-10,
                "{deg}: {a:?} {b:?}"
            );
            assert!((a.height_m - b.height_m).abs() < 1e-9, "{deg}");
            assert!((a.gz_m - b.gz_m).abs() < 1e-9, "{deg}");
        }
    }
}

#[test]
fn gm_in_waves_over_one_wave_length() {
    // Wigley hull in a wave as long as the ship: GM in calm water lies between GM with the
    // crest and the trough amidships; one row per crest position, GZ(0) = 0 on every wave.
    let hull = wigley(100.0, 10.0, 6.25, 41);
    let loading = Loading::at_draught(&hull, 4.0, 3.0, true).unwrap();
    let heels: Vec<f64> = (0..=8).map(|k| f64::to_radians(5.0 * k as f64)).collect();
    let table = hull.gz_in_waves(&loading, 100.0, 2.0, &heels, 8).unwrap();
    let calm = hull.gm(&loading, None).unwrap();
    assert_eq!(table.gz_m.len(), 8);
    assert_eq!(table.crest_x_m[0], 50.0);
    assert!(table.gm_min_m() < calm && calm < table.gm_max_m());
    // Crest amidships (j = 0) and trough amidships (j = 4) are the extremes by fore-aft
    // symmetry. The Wigley sections widen upwards everywhere (no wall sides), so the crest
    // amidships, which lifts the waterline where the hull is widest, raises GM, and the trough
    // lowers it: the reverse of a wall-sided ship with flared ends.
    assert_eq!(table.gm_m[0], table.gm_max_m());
    assert_eq!(table.gm_m[4], table.gm_min_m());
    for row in &table.gz_m {
        assert!(row[0].abs() < 1e-12, "{}", row[0]);
    }
    println!(
        "wigley in a 100 m x 2 m wave: GM calm {calm:.4} m, crest amidships {:.4} m, trough {:.4} m",
        table.gm_max_m(),
        table.gm_min_m()
    );
}

#[test]
fn bad_conditions_are_errors() {
    let hull = box_hull(20.0, 10.0, 8.0, 2, 2);
    let cap = hull.capacity_m3();
    assert_eq!(cap, 1600.0);
    let e = hull
        .draught_for_displacement(1700.0 * RHO, RHO)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "the hull cannot float 1700.000000 m^3 (upright): it displaces at most 1600.000000 m^3 \
         up to the deck (top waterline)"
    );
    let heavy = Loading::new(1700.0, 3.0, Trim::Fixed { slope: 0.0 }).unwrap();
    assert!(matches!(
        hull.float(&heavy, 0.5, None),
        Err(HullError::CannotFloat { .. })
    ));
    assert!(hull.upright(8.5, RHO).is_err());
    assert!(hull.upright(0.0, RHO).is_err());
    assert!(hull.upright(4.0, -1.0).is_err());
    assert!(hull.upright(f64::NAN, RHO).is_err());
    let ok = Loading::new(800.0, 3.0, Trim::Fixed { slope: 0.0 }).unwrap();
    assert!(hull.float(&ok, f64::NAN, None).is_err());
    assert!(Loading::new(f64::NAN, 3.0, Trim::Fixed { slope: 0.0 }).is_err());
    assert!(
        Loading::new(
            800.0,
            3.0,
            Trim::Free {
                lcg_m: f64::INFINITY
            }
        )
        .is_err()
    );
    assert!(Wave::new(0.0, 1.0, 0.0).is_err());
    assert!(Wave::new(100.0, -1.0, 0.0).is_err());
    assert!(hull.gz_in_waves(&ok, 100.0, 1.0, &[0.1], 0).is_err());
    // A table of zero breadths floats nothing.
    let flat = Offsets::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![vec![0.0; 2]; 2]).unwrap();
    assert_eq!(Hull::new(flat).unwrap_err(), HullError::NoVolume);
    // The library error carries the message as an input error.
    let e: crate::Error = HullError::NoVolume.into();
    assert_eq!(e.exit_code(), 1);
}

#[test]
fn a_41_by_41_table_is_fast() {
    // Speed is measured here and printed; the assertion is loose (issue 24: "well under a
    // second"), the benches are the place for precise timing.
    let hull = wigley(100.0, 10.0, 6.25, 41);
    let start = std::time::Instant::now();
    let drafts: Vec<f64> = (1..=40).map(|j| 6.25 * j as f64 / 40.0).collect();
    let mut sum = 0.0;
    for &t in &drafts {
        sum += hull.upright(t, RHO).unwrap().km_m;
    }
    let dt = hull.draught_for_displacement(1500.0 * RHO, RHO).unwrap();
    let hydro = start.elapsed();
    let start = std::time::Instant::now();
    let fixed = Loading::at_draught(&hull, 5.0, 3.0, false).unwrap();
    let heels: Vec<f64> = (0..=36).map(|k| f64::to_radians(5.0 * k as f64)).collect();
    let gz = hull.gz_curve(&fixed, &heels, None).unwrap();
    let calm_fixed = start.elapsed();
    let start = std::time::Instant::now();
    let free = Loading::at_draught(&hull, 5.0, 3.0, true).unwrap();
    let gz_free = hull.gz_curve(&free, &heels, None).unwrap();
    let calm_free = start.elapsed();
    let start = std::time::Instant::now();
    let table = hull.gz_in_waves(&free, 100.0, 3.0, &heels, 16).unwrap();
    let waves = start.elapsed();
    println!(
        "41x41: 40 upright hydrostatics + draught search {hydro:?}; GZ 0..180 by 5 deg fixed trim \
         {calm_fixed:?}, free trim {calm_free:?}; in waves, 16 crests x 37 heels, free trim {waves:?}"
    );
    assert!(sum.is_finite() && dt > 0.0 && gz[1] > 0.0 && gz_free[1] > 0.0);
    assert_eq!(table.gz_m.len(), 16);
    assert!(hydro.as_secs_f64() < 0.5, "{hydro:?}");
}
