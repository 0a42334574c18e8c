//! End-to-end tests of the irregular-sea and heading commands (`simulate`, `polar`), run in
//! temporary directories on small grids and short durations.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_capsize"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

fn ships() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ships")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file exists")).expect("JSON")
}

/// coaster52.toml in a JONSWAP sea of `realisations` trains, written into `dir`.
fn jonswap_coaster(dir: &Path, realisations: usize) -> PathBuf {
    let text = std::fs::read_to_string(ships().join("coaster52.toml")).unwrap();
    let text = text.replacen(
        "[waves]",
        &format!("[waves]\nspectrum = \"jonswap\"\nrealisations = {realisations}\ncomponents = 80"),
        1,
    );
    let path = dir.join("c52_jonswap.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn simulate_writes_histories_statistics_and_the_prediction() {
    let dir = tempfile::tempdir().unwrap();
    let ship = jonswap_coaster(dir.path(), 2);
    let o = run(
        &[
            "simulate",
            ship.to_str().unwrap(),
            "--height",
            "3",
            "--initial",
            "5,-2",
            "--duration",
            "200",
            "--grid",
            "16",
            "--out",
            "s",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = json(&dir.path().join("s/summary.json"));
    for key in [
        "sigma_phi_rad",
        "sigma_phi_rate_rad_s",
        "max_abs_phi_rad",
        "zero_crossing_period_s",
    ] {
        assert!(s[key].as_f64().unwrap() > 0.0, "{key}: {}", s[key]);
    }
    assert!(s.get("capsize_time_s").is_some());
    let lp = &s["linear_prediction"];
    assert!(lp["sigma_phi_spectral_rad"].as_f64().unwrap() > 0.0);
    assert!(lp["sigma_phi_rate_spectral_rad_s"].as_f64().unwrap() > 0.0);
    assert_eq!(s["realisations"], 2);
    assert_eq!(s["per_realisation"].as_array().unwrap().len(), 2);
    // The start in rad: 5 deg, -2 deg/s.
    assert!((s["initial_roll_rad"].as_f64().unwrap() - 5f64.to_radians()).abs() < 1e-15);
    assert!((s["initial_roll_rate_rad_s"].as_f64().unwrap() + 2f64.to_radians()).abs() < 1e-15);
    // roll.csv: the start at t = 0, then one row per RK4 step of 0.05 s over 200 s.
    let csv = std::fs::read_to_string(dir.path().join("s/roll.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,roll_rad_r1,roll_rate_rad_s_r1,roll_moment_n_m_r1,roll_rad_r2,roll_rate_rad_s_r2,roll_moment_n_m_r2"
    );
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first[0], 0.0);
    // CSV numbers carry 15 significant digits (docs/cli.md).
    assert!(
        (first[1] - 5f64.to_radians()).abs() <= 1e-15,
        "{}",
        first[1]
    );
    assert_eq!(csv.lines().count(), 1 + 1 + 4000);
    let png = dir.path().join("s/roll.png");
    assert!(std::fs::metadata(png).unwrap().len() > 10_000);
}

#[test]
fn simulate_in_regular_waves_reports_the_harmonic_prediction_and_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let ship = ship.to_str().unwrap();
    let o = run(
        &[
            "simulate",
            ship,
            "--height",
            "1",
            "--duration",
            "300",
            "--grid",
            "12",
            "--out",
            "r",
            "--json",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(s["realisations"], 1);
    assert!(s["per_realisation"][0]["realisation"].is_null());
    // Regular wave at the natural period: the zero-crossing period is the wave period (the
    // steady response), within the 1 % a non-integer number of periods in the window allows.
    let tz = s["zero_crossing_period_s"].as_f64().unwrap();
    let tz_lin = s["linear_prediction"]["zero_crossing_period_spectral_s"]
        .as_f64()
        .unwrap();
    assert!((tz / tz_lin - 1.0).abs() < 0.01, "{tz} {tz_lin}");
    // Bad input: exit 1, a message naming the flag, nothing written.
    for (args, needle) in [
        (
            vec!["--height", "1", "--realisations", "3"],
            "--realisations",
        ),
        (vec!["--height", "1", "--initial", "10"], "--initial"),
        (vec!["--height", "-1"], "--height"),
    ] {
        let mut all = vec!["simulate", ship, "--out", "bad", "--quiet"];
        all.extend(args);
        let o = run(&all, dir.path());
        assert_eq!(o.status.code(), Some(1), "{all:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{}", stderr(&o));
        assert!(!dir.path().join("bad").exists());
    }
}

/// polar.csv as (header, rows of fields).
fn polar_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("polar.csv");
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    // The note is the last field, quoted, and may hold commas.
    let rows = lines
        .map(|l| {
            let (head, note) = l.split_once(",\"").unwrap();
            let mut f: Vec<String> = head.split(',').map(str::to_string).collect();
            f.push(note.trim_end_matches('"').to_string());
            f
        })
        .collect();
    (header, rows)
}

#[test]
fn polar_rescales_the_beam_limit_at_zero_speed_and_flags_the_invalid_cases() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(
        &[
            "polar",
            ship.to_str().unwrap(),
            "--headings",
            "0,30,90,150,210",
            "--speeds-kn",
            "0,14",
            "--grid",
            "16",
            "--duration",
            "120",
            "--height-tolerance",
            "0.2",
            "--out",
            "p",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = polar_csv(&dir.path().join("p/polar.csv"));
    assert_eq!(
        header.join(","),
        "speed_kn,heading_deg,encounter_frequency_rad_s,encounter_period_s,beam_slope_factor,length_factor,short_wave_ratio,froude_number,wave_length_over_lpp,roll_over_encounter_period,limiting_height_m,wave_slope_deg,linear_range,method,encounter_angle_deg,mean_wave_period_s,mean_wave_length_over_lpp,encounter_over_mean_wave_period,surf_riding_speed_kn,screened_height_m,screen_tolerance,synchronous_roll,parametric_roll,surf_riding,high_wave_attack,model_valid,note,limit_uncertainty_m"
    );
    assert_eq!(rows.len(), 10);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (lim, method, surf, valid) = (
        col("limiting_height_m"),
        col("method"),
        col("surf_riding"),
        col("model_valid"),
    );
    // Zero speed: following and head seas have no excitation; 30, 150 and 210 deg are the beam
    // limit over |f|, f = sin(mu) sin(X)/X (the ship-length factor, X = k Lwl cos(mu) / 2, here
    // computed by hand from the wave period), or not reached above the breaking height.
    assert_eq!(rows[0][method], "no-excitation");
    assert_eq!(rows[2][method], "beam-rescaling");
    let beam: f64 = rows[2][lim]
        .parse()
        .expect("the coaster has a beam-sea limit");
    let breaking = json(&dir.path().join("p/summary.json"))["breaking_height_m"]
        .as_f64()
        .unwrap();
    let period = json(&dir.path().join("p/summary.json"))["wave_period_s"]
        .as_f64()
        .unwrap();
    let k = (2.0 * std::f64::consts::PI / period).powi(2) / 9.81;
    for (i, mu) in [(1, 30f64), (3, 150.0), (4, 210.0)] {
        assert_eq!(rows[i][method], "beam-rescaling");
        let x = k * 49.547 * mu.to_radians().cos() / 2.0;
        let f = mu.to_radians().sin() * x.sin() / x;
        let lf: f64 = rows[i][col("length_factor")].parse().unwrap();
        assert!((lf - x.sin() / x).abs() < 1e-12, "{:?}", rows[i]);
        if beam / f.abs() <= breaking {
            let l: f64 = rows[i][lim].parse().unwrap();
            assert!((l * f.abs() / beam - 1.0).abs() < 1e-12, "{:?}", rows[i]);
            // The beam limit's uncertainty scales as the limit: u_mu = u_beam / |f| (session
            // 22: polar printed limits to the millimetre with no resolution at all).
            let u: f64 = rows[i][col("limit_uncertainty_m")].parse().unwrap();
            let u_beam: f64 = rows[2][col("limit_uncertainty_m")].parse().unwrap();
            assert!((u * f.abs() / u_beam - 1.0).abs() < 1e-12, "{:?}", rows[i]);
        } else {
            assert_eq!(rows[i][lim], "", "above the breaking height");
        }
    }
    // MSC.1/Circ.1228 4.2.1 (alpha = 180 - mu): 14 kn in following seas (alpha 180) is above
    // 1.8 sqrt(L_pp) = 1.8 sqrt(49.547 m) = 12.67 kn, surf-riding flagged; at 30 deg off following
    // (alpha 150) the rule is 12.67 / cos 30 deg = 14.63 kn > 14, not flagged. Beam and head seas never.
    assert_eq!(rows[5][surf], "1");
    assert_eq!(rows[5][valid], "false");
    assert_eq!(rows[6][surf], "0");
    assert_eq!(rows[7][surf], "0");
    assert_eq!(rows[6][col("encounter_angle_deg")], "150");
    let v30: f64 = rows[6][col("surf_riding_speed_kn")].parse().unwrap();
    assert!(
        (v30 - 1.8 * 49.547f64.sqrt() / 30f64.to_radians().cos()).abs() < 1e-9,
        "{v30}"
    );
    // 4.2.3 at every heading: the resonant wave at zero speed meets the ship at T_E = T_R
    // (synchronous) whatever the heading, and the 15 % tolerance is capsize's default.
    let sync = col("synchronous_roll");
    for r in &rows[..5] {
        assert_eq!(r[sync], "1", "{r:?}");
        assert_eq!(r[col("screen_tolerance")], "0.15");
    }
    let s = json(&dir.path().join("p/summary.json"));
    assert_eq!(s["screen_tolerance"], 0.15);
    assert!(
        s["screen_tolerance_source"]
            .as_str()
            .unwrap()
            .contains("capsize's default"),
        "{}",
        s["screen_tolerance_source"]
    );
    assert_eq!(rows[7][method], "direct");
    assert!(rows[7][lim].parse::<f64>().is_ok(), "{:?}", rows[7]);
    // Encounter frequency at 14 kn, 150 deg: omega + omega^2/g U cos 30 deg.
    let s = json(&dir.path().join("p/summary.json"));
    let omega = 2.0 * std::f64::consts::PI / s["wave_period_s"].as_f64().unwrap();
    let we: f64 = rows[8][col("encounter_frequency_rad_s")].parse().unwrap();
    let u = 14.0 * 1852.0 / 3600.0;
    let expected = omega + omega * omega / 9.81 * u * (30f64).to_radians().cos();
    assert!((we / expected - 1.0).abs() < 1e-3, "{we} {expected}");
    assert!(
        std::fs::metadata(dir.path().join("p/polar.png"))
            .unwrap()
            .len()
            > 10_000
    );
    // Bad input: exit 1, the flag named, nothing written.
    for (flag, value) in [
        ("--headings", "0,360"),
        ("--speeds-kn", "-2"),
        ("--screen-tolerance", "0"),
        ("--screen-tolerance", "1"),
        ("--screen-tolerance", "-0.1"),
    ] {
        let mut args = vec!["polar", ship.to_str().unwrap(), flag, value, "--out", "bad"];
        if flag != "--headings" {
            args.extend(["--headings", "90"]);
        }
        let o = run(&args, dir.path());
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains(flag), "{}", stderr(&o));
        assert!(!dir.path().join("bad").exists());
    }
}

#[test]
fn spectral_report_embeds_the_probability_maps_and_the_sea_statistics() {
    // coaster52 in a JONSWAP sea of 3 realisations, Hs = 0, 2, 4 m on a 12 x 12 grid: report.html
    // carries, besides the realisation-mean survivability, the sea in words (seed 1, the
    // default, and 3 realisations), one statistics row per Hs whose capsize counts are those of
    // stochastic.csv, and the survival-probability map of each positive Hs as the very bytes of
    // probability_Hs*.png; its caveat is the irregular-sea one.
    use base64::Engine as _;
    let dir = tempfile::tempdir().unwrap();
    let ship = jonswap_coaster(dir.path(), 3);
    let o = run(
        &[
            "assess",
            ship.to_str().unwrap(),
            "--grid",
            "12",
            "--duration",
            "60",
            "--heights",
            "0,2,4",
            "--out",
            "a",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("a");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<h3>Irregular sea</h3>"));
    assert!(html.contains("(ChaCha8, seed 1), 3 realisations per significant height"));
    assert!(html.contains("<h3>Survival-probability maps</h3>"));
    assert!(html.contains("share of the 3 realisations (seed 1)"));
    assert!(
        !html.contains("Regular waves of one period"),
        "regular caveat"
    );
    assert!(html.contains("long-crested irregular sea"));
    for hs in ["2.00", "4.00"] {
        let png = std::fs::read(out.join(format!("probability_Hs{hs}m.png"))).unwrap();
        let uri = base64::engine::general_purpose::STANDARD.encode(&png);
        assert!(
            html.contains(&uri),
            "probability_Hs{hs}m.png is not embedded"
        );
        assert!(html.contains(&format!("alt=\"survival probability at Hs = {hs} m\"")));
    }
    assert_eq!(
        html.matches("alt=\"survival probability at Hs = ").count(),
        2
    );
    assert!(html.contains("Hs = 2.00 m, realisation 1</figcaption>"));
    let csv = std::fs::read_to_string(out.join("stochastic.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 3, "{csv}");
    for r in &rows {
        let hs: f64 = r[col("significant_height_m")].parse().unwrap();
        let cell = format!("<tr><td class=\"num\">{hs:.3}</td>");
        let row = html
            .split(&cell)
            .last()
            .filter(|_| html.matches(&cell).count() == 2)
            .unwrap_or_else(|| panic!("Hs {hs}: a survivability row and a sea row"));
        let row = &row[..row.find("</tr>").unwrap()];
        let capsized = format!(
            "<td class=\"num\">{}/{}</td>",
            r[col("upright_capsized")],
            r[col("realisations")]
        );
        assert!(row.contains(&capsized), "Hs {hs}: {row} lacks {capsized}");
    }
}

/// `coefficients --json` of `ships/coaster52.toml` at `heading_deg`: (M0 per metre, length factor).
fn moment_at(heading_deg: f64) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let ship = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/coaster52.toml");
    let set = format!("waves.heading_deg={heading_deg}");
    let o = run(
        &[
            "coefficients",
            ship.to_str().unwrap(),
            "--json",
            "--set",
            &set,
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let e = &v["model"]["excitation"];
    (
        e["moment_per_height"]["value"].as_f64().unwrap(),
        e["length_factor"].as_f64().unwrap(),
    )
}

#[test]
fn oblique_moments_carry_the_ship_length_factor() {
    // The 52 m coaster in its resonant wave (T = T_n = 5.54 s, lambda = 47.97 m, Lwl = 49.547 m,
    // k = 0.13097 rad/m). By hand: X = k Lwl cos(mu) / 2 = 1.6223 at 60 deg and 2.2943 at 45 deg,
    // sin(X)/X = 0.6156 and 0.3267, so M0(mu) / M0(beam) = sin(mu) sin(X)/X = 0.533 and 0.231
    // (sin mu alone: 0.866 and 0.707).
    let (beam, one) = moment_at(90.0);
    assert_eq!(one, 1.0);
    for (mu, ratio, factor) in [(60.0, 0.533, 0.6156), (45.0, 0.231, 0.3267)] {
        let (m, f) = moment_at(mu);
        assert!((f - factor).abs() < 5e-4, "{mu} deg: factor {f}");
        assert!(
            (m / beam - ratio).abs() < 1e-3,
            "{mu} deg: ratio {}",
            m / beam
        );
        let rad = f64::to_radians(mu);
        assert!(
            (m / beam - rad.sin() * f).abs() < 1e-12,
            "{mu} deg: M0 = sin(mu) f M0_beam"
        );
    }
}

/// Simpson's rule with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// The Froude-Krylov roll moment of a beam wave (unit rho g a) on a box B x d whose G gives it
/// the metacentric height `gm`, integrated numerically over the bottom and the sides, over the
/// long-wave moment B d GM k (written for this test, independently of the library's closed form).
fn box_factor(k: f64, breadth: f64, draft: f64, gm: f64) -> f64 {
    let b = breadth / 2.0;
    // KG of the box: KB + BM - GM = d/2 + B^2/(12 d) - GM; z_G is its height above the waterline.
    let z_g = draft / 2.0 + breadth * breadth / (12.0 * draft) - gm - draft;
    // p = e^(kz) sin(k y) (the part in phase with the wave slope at y = 0).
    let bottom = simpson(|y| y * (-k * draft).exp() * (k * y).sin(), -b, b, 2000);
    let sides = simpson(
        |z| (z - z_g) * (k * z).exp() * 2.0 * (k * b).sin(),
        -draft,
        0.0,
        2000,
    );
    (bottom + sides) / (breadth * draft * gm * k)
}

#[test]
fn short_waves_get_the_froude_krylov_share_of_the_resonant_moment() {
    // The 52 m coaster (B 8.125 m, d 2.35 m, GM 1.598 m) in beam waves of 3, 4, 5.543 (its
    // natural roll period) and 8 s. S = min(1, F(k) / F(k_R)) with F the box integral above:
    // 1 at the roll period and in the longer 8 s wave, below 1 in the 3 and 4 s waves; the
    // moment is the long-wave W GM r k / 2 times S.
    let (b, d, gm) = (8.125, 2.35, 1.598);
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let coefficients = |period: Option<f64>| {
        let mut args = vec![
            "coefficients".to_string(),
            ship.to_str().unwrap().to_string(),
            "--json".to_string(),
        ];
        if let Some(t) = period {
            args.extend(["--set".to_string(), format!("waves.period_s={t}")]);
        }
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run(&a, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["model"].clone()
    };
    let resonant = coefficients(None);
    let t_n = resonant["real"]["period_n_s"].as_f64().unwrap();
    let k_r = (2.0 * std::f64::consts::PI / t_n).powi(2) / 9.81;
    let f_r = box_factor(k_r, b, d, gm);
    // By hand for the resonant wave: F_R = 0.696 (docs/method.md 3.3).
    assert!((f_r - 0.696).abs() < 1e-3, "{f_r}");
    for (period, expected_s) in [(3.0, Some(0.359)), (4.0, Some(0.692)), (8.0, None)] {
        let m = coefficients(Some(period));
        let e = &m["excitation"];
        let k = (2.0 * std::f64::consts::PI / period).powi(2) / 9.81;
        let s = e["short_wave_factor"].as_f64().unwrap();
        let direct = (box_factor(k, b, d, gm) / f_r).min(1.0);
        assert!((s - direct).abs() < 1e-8, "T {period}: S {s} vs {direct}");
        match expected_s {
            Some(x) => assert!((s - x).abs() < 1e-3, "T {period}: S {s}"),
            None => assert_eq!(s, 1.0, "T {period}"),
        }
        let r = e["effective_slope_coefficient"].as_f64().unwrap();
        let w = m["weight_n"].as_f64().unwrap();
        let long_wave = w * m["gm_m"].as_f64().unwrap() * r * k / 2.0;
        let m0 = e["moment_per_height"]["value"].as_f64().unwrap();
        assert!(
            (m0 / (long_wave * s) - 1.0).abs() < 1e-9,
            "T {period}: M0 {m0} vs {}",
            long_wave * s
        );
    }
    assert_eq!(
        resonant["excitation"]["short_wave_factor"].as_f64(),
        Some(1.0)
    );
}

#[test]
fn every_sea_state_steeper_than_dnv_rp_c205_is_named_in_the_output_and_the_summary() {
    // T_p = 5.543 s (the 52 m coaster's roll period): lambda_p = g T_p^2 / (2 pi) = 47.97 m and
    // the limit S_p = 1/15 gives Hs = 3.20 m, so 3.5 and 4 m are too steep and 3 m is not. At
    // T_p = 6.5 s (lambda_p = 65.97 m, Hs up to 4.40 m) none of them is.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52_jonswap.toml");
    for (tp, too_steep) in [("5.543", vec!["3.50", "4.00"]), ("6.5", vec![])] {
        let out = dir.path().join(format!("out{tp}"));
        let set = format!("waves.peak_period_s={tp}");
        let o = run(
            &[
                "assess",
                ship.to_str().unwrap(),
                "--grid",
                "8",
                "--duration",
                "20",
                "--heights",
                "0,3,3.5,4",
                "--set",
                "waves.realisations=2",
                "--set",
                &set,
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let summary = json(&out.join("summary.json"));
        let warned: Vec<String> = summary["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|w| w.as_str())
            .filter(|w| w.contains("DNV-RP-C205"))
            .map(|w| w["sea state Hs = ".len()..][..4].to_string())
            .collect();
        assert_eq!(warned, too_steep, "T_p {tp}");
        for h in &too_steep {
            assert!(
                stderr(&o).contains(&format!("sea state Hs = {h} m"))
                    || String::from_utf8_lossy(&o.stdout)
                        .contains(&format!("sea state Hs = {h} m"))
            );
        }
        let report = std::fs::read_to_string(out.join("report.html")).unwrap();
        assert_eq!(
            report.matches("steeper than the limit").count(),
            too_steep.len(),
            "T_p {tp}"
        );
    }
}

#[test]
fn polar_screen_tolerance_from_the_ship_file_or_the_flag_and_the_sea_mean_period() {
    // `[polar] screen_tolerance` sets the MSC.1/Circ.1228 4.2.3 closeness; `--screen-tolerance`
    // wins over it; a value outside (0, 1) is refused naming the key and the value, nothing
    // written. In an irregular sea 4.2.2's T_W is the spectrum's zero-crossing period T_z
    // (JONSWAP gamma 3.3: T_z / T_p = 0.78, within 1 % of Goda's 0.779 for gamma 3.3).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(ships().join("coaster52.toml")).unwrap();
    let write = |name: &str, extra: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, format!("{text}\n[polar]\n{extra}\n")).unwrap();
        p
    };
    let good = write("tol.toml", "screen_tolerance = 0.05");
    let args = |ship: &Path, out: &str| -> Vec<String> {
        [
            "polar",
            ship.to_str().unwrap(),
            "--headings",
            "90",
            "--grid",
            "8",
            "--duration",
            "60",
            "--height-tolerance",
            "0.5",
            "--quiet",
            "--out",
            out,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let a = args(&good, "f");
    let o = run(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = json(&dir.path().join("f/summary.json"));
    assert_eq!(s["screen_tolerance"], 0.05);
    assert_eq!(s["screen_tolerance_source"], "polar.screen_tolerance");
    assert!(
        s["thresholds"]["synchronous_roll"]
            .as_str()
            .unwrap()
            .contains("within 5 %")
    );
    let mut a = args(&good, "g");
    a.extend(["--screen-tolerance".into(), "0.2".into()]);
    let o = run(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = json(&dir.path().join("g/summary.json"));
    assert_eq!(s["screen_tolerance"], 0.2);
    assert_eq!(s["screen_tolerance_source"], "--screen-tolerance");
    for bad in ["0.0", "1.5", "-0.2"] {
        let p = write("bad.toml", &format!("screen_tolerance = {bad}"));
        let a = args(&p, "bad");
        let o = run(
            &a.iter().map(String::as_str).collect::<Vec<_>>(),
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("polar.screen_tolerance")
                && e.contains(&format!("found {}", bad.trim_end_matches(".0"))),
            "{e}"
        );
        assert!(!dir.path().join("bad").exists());
    }
    // The irregular sea.
    let sea = jonswap_coaster(dir.path(), 2);
    let a = args(&sea, "j");
    let o = run(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = json(&dir.path().join("j/summary.json"));
    let (tz, tp) = (
        s["mean_wave_period_s"].as_f64().unwrap(),
        s["wave_period_s"].as_f64().unwrap(),
    );
    assert!((tz / tp - 0.779).abs() < 0.008, "{tz} {tp}");
    assert!(
        s["mean_wave_period_kind"]
            .as_str()
            .unwrap()
            .contains("zero-crossing")
    );
}

#[test]
fn polar_computes_directly_where_the_heading_moment_exceeds_the_beam_moment() {
    // The 45 m coaster in a 1.716 s wave (lambda 4.6 m, about half its 9 m beam): the beam
    // section factor is near its first zero, so M0 at 56 deg is 9.6 times the beam moment.
    // Rescaling the beam limit by 1/|f| assumes |f| <= 1; here it would turn a beam "no limit"
    // into "no limit" at the heading with the larger moment, so that row is computed directly.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let o = run(
        &[
            "polar",
            ship.to_str().unwrap(),
            "--set",
            "waves.period_s=1.716",
            "--headings",
            "56,90",
            "--speeds-kn",
            "0",
            "--grid",
            "8",
            "--duration",
            "20",
            "--quiet",
            "--out",
            "p",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = polar_csv(&dir.path().join("p/polar.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let f: f64 = rows[0][col("short_wave_ratio")].parse().unwrap();
    assert!(f > 10.0, "short-wave ratio at 56 deg: {f}");
    assert_eq!(rows[0][col("method")], "direct", "{:?}", rows[0]);
    assert_eq!(rows[1][col("method")], "beam-rescaling", "{:?}", rows[1]);
}

#[test]
fn polar_says_each_case_s_own_warnings_naming_the_case() {
    // At 10 kn and mu = 30 deg the 5.543 s wave meets coaster52 at omega_e = omega - k U cos mu
    // = 1.1335 - 0.13098 x 5.1444 x 0.86603 = 0.5500 rad/s: an encounter period of
    // 2 pi / 0.5500 = 11.4 s, longer than a 10 s run. `assess` of that case warns that every
    // basin sees less than one encounter period (so "no limit" means little); the polar
    // dropped its cases' own warnings and printed "-" without a word.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(
        &[
            "polar",
            ship.to_str().unwrap(),
            "--headings",
            "30",
            "--speeds-kn",
            "10",
            "--grid",
            "16",
            "--duration",
            "10",
            "--out",
            "p",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    let wanted = "U = 10.00 kn, mu = 30.0 deg: the encounter period T_e = 2 pi / omega_e = 11.4 s (omega_e = 0.5500 rad/s) is longer than the run";
    assert!(err.contains(&format!("warning: {wanted}")), "{err}");
    let summary = json(&dir.path().join("p/summary.json"));
    let warnings: Vec<&str> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        warnings.iter().any(|w| w.starts_with(wanted)),
        "{warnings:?}"
    );
    // Said once, not once per basin.
    assert_eq!(err.matches(wanted).count(), 1, "{err}");
}
