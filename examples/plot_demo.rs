//! Renders every capsize picture from synthetic data, to look at them without running a full
//! assessment: `cargo run --release --example plot_demo -- OUT_DIR`.
//!
//! The basins are energy regions inside the separatrix of the undamped, unforced roll equation
//! (docs/method.md section 6) for the real ship and the IMO minimum ship of docs/method.md 2.2, the real
//! one eroded and shifted with the wave height to imitate forcing; the GZ curves are the
//! docs/ship-file.md example table with c1 pinned to GM and the paper's IMO polynomials.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::time::Instant;

use capsize::basin::Grid;
use capsize::report::plot::{
    BasinPicture, GzPicture, Palette, basin_png, gz_png, survivability_png, sweep_png,
};
use capsize::stability::gz::{GzCurve, OddPolynomial};
use capsize::study::survival::SurvivabilityRow;

fn eval(c: &[f64], phi: f64) -> f64 {
    c.iter()
        .enumerate()
        .map(|(k, ck)| ck * phi.powi(2 * k as i32 + 1))
        .sum()
}

/// Integral of the odd polynomial from 0 to phi.
fn potential(c: &[f64], phi: f64) -> f64 {
    c.iter()
        .enumerate()
        .map(|(k, ck)| ck * phi.powi(2 * k as i32 + 2) / (2 * k + 2) as f64)
        .sum()
}

/// First positive root by bisection on a fine scan.
fn vanishing(c: &[f64]) -> f64 {
    let n = 10_000;
    for k in 1..n {
        let (a, b) = (PI * k as f64 / n as f64, PI * (k + 1) as f64 / n as f64);
        if eval(c, a) > 0.0 && eval(c, b) <= 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if eval(c, m) > 0.0 { lo = m } else { hi = m }
            }
            return 0.5 * (lo + hi);
        }
    }
    PI
}

fn curve(c: Vec<f64>, source: &str) -> GzCurve {
    let phi_v = vanishing(&c);
    GzCurve {
        polynomial: OddPolynomial::new(c),
        phi_v,
        source: source.to_string(),
        rms_residual: None,
        max_residual: None,
        condition_number: None,
    }
}

/// Least squares for c3, c5 with c1 = GM (docs/method.md 2.1), by the 2 x 2 normal equations.
fn fit_table(heel: &[f64], gz: &[f64], gm: f64) -> Vec<f64> {
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&x, &y) in heel.iter().zip(gz) {
        let (p3, p5, r) = (x.powi(3), x.powi(5), y - gm * x);
        a11 += p3 * p3;
        a12 += p3 * p5;
        a22 += p5 * p5;
        b1 += p3 * r;
        b2 += p5 * r;
    }
    let det = a11 * a22 - a12 * a12;
    vec![gm, (b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det]
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> std::io::Result<()> {
    let path = dir.join(name);
    std::fs::write(&path, bytes)?;
    println!("wrote {}", path.display());
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "plot-demo".into()),
    );
    std::fs::create_dir_all(&dir)?;

    let heel: Vec<f64> = (0..8).map(|k| (10 * k) as f64 * PI / 180.0).collect();
    let gz_table = [0.0, 0.15, 0.31, 0.41, 0.40, 0.30, 0.15, -0.02];
    let gm = 0.9;
    let real = curve(
        fit_table(&heel, &gz_table, gm),
        "least-squares odd fit of degree 5, c1 pinned to GM",
    );
    // docs/method.md 2.2, paper eq. (5) and the nine-degree curve.
    let imo = curve(vec![0.4422670, -0.2993560], "area_0_30, area_0_40");
    let imo9 = curve(
        vec![0.15, 10.126061, -96.342658, 327.57737, -363.40040],
        "five criteria",
    );
    write(
        &dir,
        "gz.png",
        &gz_png(&GzPicture {
            ship_name: "Coaster 45 m",
            table: Some((&heel, &gz_table)),
            real: &real,
            imo: &imo,
            gm,
            flooding_angle: Some(40f64.to_radians()),
            criteria: None,
            wind: None,
        })?,
    )?;
    write(
        &dir,
        "gz_imo9.png",
        &gz_png(&GzPicture {
            ship_name: "Coaster 45 m",
            table: Some((&heel, &gz_table)),
            real: &real,
            imo: &imo9,
            gm,
            flooding_angle: Some(40f64.to_radians()),
            criteria: None,
            wind: None,
        })?,
    )?;
    write(
        &dir,
        "gz_notable.png",
        &gz_png(&GzPicture {
            ship_name: "Polynomial ship",
            table: None,
            real: &real,
            imo: &imo,
            gm,
            flooding_angle: Some(40f64.to_radians()),
            criteria: None,
            wind: None,
        })?,
    )?;

    // Basins: omega_n = 1.2 rad/s gives W/I = omega_n^2 / GM.
    let grid = Grid {
        n_phi: 200,
        n_rate: 200,
        phi_range: [-2.0, 2.0],
        rate_range: [-2.0, 2.0],
    };
    let w_over_i = 1.44 / gm;
    let centre =
        |n: usize, r: [f64; 2], k: usize| r[0] + (k as f64 + 0.5) * (r[1] - r[0]) / n as f64;
    let basin = |c: &[f64], phi_v: f64, h: f64| -> Vec<bool> {
        let e_sep = w_over_i * potential(c, phi_v);
        let mut safe = vec![false; grid.n_phi * grid.n_rate];
        for j in 0..grid.n_rate {
            for i in 0..grid.n_phi {
                let phi = centre(grid.n_phi, grid.phi_range, i) - 0.12 * h;
                let rate = centre(grid.n_rate, grid.rate_range, j) + 0.1 * h;
                let e = 0.5 * rate * rate + w_over_i * potential(c, phi);
                let striation = (9.0 * phi + 5.0 * rate).sin() > 1.0 - 0.4 * h;
                safe[j * grid.n_phi + i] =
                    phi.abs() < phi_v && e < e_sep * (1.0 - 0.3 * h) && !striation;
            }
        }
        safe
    };
    let imo_safe = basin(&imo.polynomial.coefficients, imo.phi_v, 0.0);
    for h in [0.0, 1.25, 2.0] {
        let real_safe = basin(&real.polynomial.coefficients, real.phi_v, h);
        let pic = BasinPicture {
            ship_name: "Coaster 45 m",
            wave_height: h,
            grid,
            real_safe: &real_safe,
            imo_safe: &imo_safe,
            imo_label: "IMO minimum ship, calm water",
            forcing: "M0 cos(omega t), phase 0 at t = 0, T = 7.85 s",
            palette: Palette::Paper,
            equilibria: &[],
        };
        let t = Instant::now();
        let png = basin_png(&pic)?;
        println!(
            "basin H = {h:.2} m: {:.1} ms",
            t.elapsed().as_secs_f64() * 1e3
        );
        write(&dir, &format!("basin_H{h:.2}m.png"), &png)?;
    }

    // Survivability: smooth decreasing logistic curves, limit where mean crosses 100.
    let rows: Vec<SurvivabilityRow> = (0..11)
        .map(|k| {
            let h = 0.25 * k as f64;
            let total = 135.0 / (1.0 + ((h - 1.9) / 0.22).exp());
            let covered = 100.0 / (1.0 + ((h - 1.7) / 0.2).exp());
            SurvivabilityRow {
                wave_height_m: h,
                safe_area_ship: total * 0.01 * 3.0,
                safe_area_imo: 3.0,
                covered_area: covered * 0.01 * 3.0,
                total_pct: total,
                covered_pct: covered,
                mean_pct: 0.5 * (total + covered),
                gim: total / 135.0,
                lim: total / 135.0,
            }
        })
        .collect();
    let limit = rows.windows(2).find_map(|w| {
        (w[0].mean_pct >= 100.0 && w[1].mean_pct < 100.0).then(|| {
            let f = (w[0].mean_pct - 100.0) / (w[0].mean_pct - w[1].mean_pct);
            w[0].wave_height_m + f * (w[1].wave_height_m - w[0].wave_height_m)
        })
    });
    write(
        &dir,
        "survivability.png",
        &survivability_png(
            "Coaster 45 m",
            &rows,
            limit,
            Some(2.375),
            None,
            "IMO minimum ship in calm water (H = 0)",
        )?,
    )?;

    let curves: Vec<(String, Vec<(f64, f64)>)> = [0.0, 0.02, 0.04, 0.06]
        .iter()
        .map(|&b| {
            let pts = (0..11)
                .map(|k| {
                    let h = 0.25 * k as f64;
                    (h, 118.0 / (1.0 + ((h - 1.6 - 8.0 * b) / 0.25).exp()))
                })
                .collect();
            (format!("bilge_keel.breadth_ratio = {b}"), pts)
        })
        .collect();
    write(
        &dir,
        "sweep.png",
        &sweep_png(
            "Coaster 45 m: sweep of bilge_keel.breadth_ratio",
            "IMO minimum ship in calm water (H = 0)",
            &curves,
        )?,
    )?;
    Ok(())
}
