//! Parametric roll end to end: the linear Mathieu threshold reproduced by `simulate` on a ship
//! file whose lever changes in head seas through a `[gz_in_waves]` table, verdicts and polar
//! rows with a lever in waves, and an oblique sea where the hull's lever and the wave moment act
//! together.

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_capsize"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

const G: f64 = 9.81;
/// Displacement 700 t, GM 1 m, I chosen for omega_n = 0.5 rad/s: W GM / omega_n^2.
const WEIGHT: f64 = 700.0e3 * G;
const OMEGA_N: f64 = 0.5;
const ZETA: f64 = 0.05;
/// The table's wave: lambda = 100 m, H = 2 m, GM 0.5 m with the crest amidships and 1.5 m in
/// the trough (h = 0.5 at the table's height).
const LAMBDA: f64 = 100.0;
const TABLE_H: f64 = 2.0;
const TABLE_SWING: f64 = 0.5;

/// A ship whose calm lever is GZ = phi - 0.2 phi^3 (phi in rad) and whose GM swings by
/// +-TABLE_SWING in the table's wave, met in head seas at the speed that makes the encounter
/// frequency twice the natural one.
fn ship_file() -> String {
    let inertia = WEIGHT * 1.0 / (OMEGA_N * OMEGA_N);
    let b1 = 2.0 * ZETA * inertia * OMEGA_N;
    let k = 2.0 * std::f64::consts::PI / LAMBDA;
    let omega = (G * k).sqrt();
    // Head seas: omega_e = omega + k U.
    let speed = (2.0 * OMEGA_N - omega) / k;
    let heels: Vec<f64> = (0..=8).map(|i| 5.0 * i as f64).collect();
    let lever = |gm: f64| -> Vec<String> {
        heels
            .iter()
            .map(|h| {
                let p = h.to_radians();
                format!("{}", gm * p - 0.2 * p * p * p)
            })
            .collect()
    };
    let list = |v: &[String]| v.join(", ");
    let heel_list: Vec<String> = heels.iter().map(|h| format!("{h}")).collect();
    format!(
        r#"name = "Mathieu test ship"
[hull]
lpp_m = 45.0
breadth_m = 9.0
depth_m = 4.0
draft_m = 2.6
block_coefficient = 0.65
displacement_t = 700.0
kg_m = 2.6
gm_m = 1.0
speed_kn = {speed_kn}
[gz]
polynomial = [1.0, -0.2]
[gz_in_waves]
wave_length_m = {LAMBDA}
wave_height_m = {TABLE_H}
heel_deg = [{heels}]
crest_gz_m = [{crest}]
trough_gz_m = [{trough}]
[roll]
inertia_kg_m2 = {inertia}
linear_damping = {b1}
quadratic_damping = 0.0
[waves]
heights_m = [0.0, 1.0]
period_s = {period}
heading_deg = 180.0
[basin]
grid = [10, 10]
duration_s = 450.0
time_step_s = 0.05
"#,
        speed_kn = speed / 0.514444,
        heels = list(&heel_list),
        crest = list(&lever(1.0 - TABLE_SWING)),
        trough = list(&lever(1.0 + TABLE_SWING)),
        period = 2.0 * std::f64::consts::PI / omega,
    )
}

/// Largest |roll| (rad) of roll.csv in the time window [t0, t1).
fn amplitude(csv: &str, t0: f64, t1: f64) -> f64 {
    csv.lines()
        .skip(1)
        .filter_map(|l| {
            let mut f = l.split(',');
            let t: f64 = f.next()?.parse().ok()?;
            let x: f64 = f.next()?.parse().ok()?;
            (t0..t1).contains(&t).then_some(x.abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn simulate_reproduces_the_linear_mathieu_threshold_in_head_seas() {
    // phi'' + 2 zeta omega_n phi' + omega_n^2 (1 - h cos(omega_e t)) phi = 0 at omega_e =
    // 2 omega_n (the sin(mu) = 0 beam-sea moment vanishes in head seas) grows when h > 4 zeta
    // = 0.2 and decays below it (first-order Ince-Strutt principal region; the exact Floquet
    // threshold is within 0.5 % of 4 zeta for zeta <= 0.1). h = TABLE_SWING H / TABLE_H: the
    // table's change of GZ scales with the wave height. At 1 deg the cubic term is 1e-5 of
    // the linear one. Growth rate to first order omega_n (h/4 - zeta) = 0.00625 1/s at
    // h = 0.25 (H = 1.0 m): e^2.5 = 12 in 400 s; h = 0.15 (H = 0.6 m) decays by the same;
    // checked within a factor 2, and the direction at h = 0.22 and 0.18 (H = 0.88, 0.72 m).
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mathieu.toml"), ship_file()).unwrap();
    // The model's encounter frequency is twice its natural frequency.
    let o = run(&["coefficients", "mathieu.toml", "--json"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let omega_e = json["model"]["excitation"]["encounter_frequency_rad_s"]
        .as_f64()
        .expect("encounter frequency in the coefficients JSON");
    assert!((omega_e - 2.0 * OMEGA_N).abs() < 1e-4, "omega_e {omega_e}");
    // The forcing-only Melnikov onset gives no height for a parametric case (M0 is ~1e-16 of
    // the beam-sea value here, which would put the onset at an absurd 1e20 m or so).
    let m = &json["melnikov"];
    assert!(m["height_m"].is_null(), "{m}");
    assert!(
        m["not_applicable"].as_str().unwrap().contains("parametric"),
        "{m}"
    );
    for (h, grows) in [(0.25, true), (0.15, false), (0.22, true), (0.18, false)] {
        let height = h * TABLE_H / TABLE_SWING;
        let out = format!("h{h}");
        let o = run(
            &[
                "simulate",
                "mathieu.toml",
                "--height",
                &format!("{height}"),
                "--initial",
                "1,0",
                "--out",
                &out,
                "-q",
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let csv = std::fs::read_to_string(dir.path().join(&out).join("roll.csv")).unwrap();
        let ratio = amplitude(&csv, 400.0, 450.0) / amplitude(&csv, 0.0, 50.0);
        let expected = (OMEGA_N * (h / 4.0 - ZETA) * 400.0).exp();
        eprintln!("h = {h}: amplitude ratio {ratio:.4}, first-order theory {expected:.4}");
        assert_eq!(ratio > 1.0, grows, "h = {h}: amplitude ratio {ratio}");
        if (h - 4.0 * ZETA).abs() > 0.03 {
            assert!(
                ratio / expected < 2.0 && expected / ratio < 2.0,
                "h = {h}: ratio {ratio}, first-order theory {expected}"
            );
        }
    }
}

#[test]
fn head_seas_without_a_lever_in_waves_give_no_verdict_and_with_one_a_verdict() {
    // coaster45 met in head seas: the beam-sea moment is ~sin(180 deg) = 1.2e-16 of the beam
    // value and the file has no GZ in waves, so every basin is the calm one; "survives every
    // non-breaking wave" would be a verdict with nothing behind it. The Series 60 hull in the
    // same seas has its lever in waves from `[geometry]`: parametric roll is modelled and the
    // verdict is given.
    let dir = tempfile::tempdir().unwrap();
    let ships = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships");
    for (file, modelled) in [("coaster45.toml", false), ("series60.toml", true)] {
        let ship = ships.join(file);
        let o = run(
            &[
                "assess",
                ship.to_str().unwrap(),
                "--grid",
                "16",
                "--duration",
                "100",
                "--set",
                "waves.heading_deg=180",
                "--set",
                "hull.speed_kn=10",
                "--out",
                file,
                "-q",
            ],
            dir.path(),
        );
        assert!(
            o.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let json: serde_json::Value = serde_json::from_slice(
            &std::fs::read(dir.path().join(file).join("summary.json")).unwrap(),
        )
        .unwrap();
        let verdict = json["verdict"].as_str().unwrap();
        assert_eq!(
            verdict.starts_with("no verdict: at this heading nothing in the model excites roll"),
            !modelled,
            "{file}: {verdict}"
        );
    }
}

#[test]
fn polar_counts_parametric_roll_inside_the_model_when_the_hull_gives_the_lever() {
    // Series 60 at 11.15 kn in head seas of T = 8.838 s (lambda = Lpp): T_E = 6.24 s lies
    // within 15 % of T_R / 2 = 6.84 s, so the Circ.1228 4.2.3 parametric screen fires; with
    // the hull's lever in waves in the roll equation the row is inside the model (valid), and
    // its note says the basins include parametric roll.
    let dir = tempfile::tempdir().unwrap();
    let ship = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/series60.toml");
    let o = run(
        &[
            "polar",
            ship.to_str().unwrap(),
            "--headings",
            "180",
            "--speeds-kn",
            "11.15",
            "--set",
            "waves.period_s=8.838",
            "--grid",
            "16",
            "--duration",
            "100",
            "--out",
            "p",
            "--json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let row = &json["rows"][0];
    assert_eq!(row["screening"]["parametric_roll"], true, "{row}");
    assert_eq!(row["screening"]["wave_lever"], true, "{row}");
    assert_eq!(row["model_valid"], true, "{row}");
    assert!(
        row["note"]
            .as_str()
            .unwrap()
            .contains("its basins include parametric roll"),
        "{row}"
    );
}

#[test]
fn the_imo_minimum_ship_gets_a_change_of_gz_fitted_over_its_own_range() {
    // ships/wigley100_head_seas.toml: the real ship vanishes at 53.4 deg, the IMO minimum ship
    // at 69.6 deg, and both get the same dGZ. Fitted only up to the real ship's phi_v, the
    // degree-9 dGZ on the crest grew to +3.3 m at 69.6 deg (against a calm GZ of 0.001 m) and
    // the IMO ship's basin grew with the wave (58 -> 156 safe cells from H = 0 to 10 m on
    // 24 x 24 cells, 200 s). Fitted up to the larger phi_v it erodes (measured 58 -> 42): a
    // higher wave must not enlarge the reference basin.
    let dir = tempfile::tempdir().unwrap();
    let ship = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/wigley100_head_seas.toml");
    let safe = |h: &str| -> u64 {
        let out = format!("b{h}.csv");
        let o = run(
            &[
                "basin",
                ship.to_str().unwrap(),
                "--ship",
                "imo",
                "--height",
                h,
                "--grid",
                "24",
                "--duration",
                "200",
                "--json",
                "--out",
                &out,
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        json["safe_cells"].as_u64().expect("safe_cells")
    };
    let (calm, wave) = (safe("0"), safe("10"));
    assert!(
        wave <= calm,
        "IMO safe cells {calm} at H = 0, {wave} at H = 10 m"
    );
}

#[test]
fn bow_seas_with_the_hull_lever_give_the_same_basin_with_and_without_the_early_exit() {
    // Series 60 at mu = 150 deg, 12.9 kn, T = 8.838 s, H = 8 m: the wave moment (ship-length
    // factor 0.15) and the hull's lever in waves act together, the crest amidships a quarter
    // encounter period before the moment's peak (docs/method.md 14.1): the model says so in its
    // JSON (crest_amidships_phase_rad = -pi/2) and no longer warns of a simplified phase. The
    // certified early exit gives the same grid, byte for byte, as `--no-early-exit`.
    let dir = tempfile::tempdir().unwrap();
    let ship = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/series60.toml");
    let case = [
        "--set",
        "waves.heading_deg=150",
        "--set",
        "hull.speed_kn=12.9",
        "--set",
        "waves.period_s=8.838",
    ];
    let mut args = vec!["coefficients", ship.to_str().unwrap(), "--json"];
    args.extend(case);
    let o = run(&args, dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let phase = json["model"]["wave_restoring"]["crest_amidships_phase_rad"]
        .as_f64()
        .expect("the crest phase in the model JSON");
    assert!(
        (phase + std::f64::consts::FRAC_PI_2).abs() < 1e-15,
        "{phase}"
    );
    let basin = |out: &str, exit: bool| -> (String, u64, String) {
        let mut args = vec![
            "basin",
            ship.to_str().unwrap(),
            "--height",
            "8",
            "--grid",
            "16",
            "--duration",
            "100",
            "--json",
            "--out",
            out,
        ];
        args.extend(case);
        if !exit {
            args.push("--no-early-exit");
        }
        let o = run(&args, dir.path());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        (
            std::fs::read_to_string(dir.path().join(out)).unwrap(),
            json["safe_cells"].as_u64().expect("safe_cells"),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (fast, n_fast, err) = basin("exit.csv", true);
    let (full, n_full, _) = basin("full.csv", false);
    assert_eq!(fast, full);
    assert_eq!(n_fast, n_full);
    assert!(n_full > 0 && n_full < 256, "{n_full} safe cells of 256");
    assert!(!err.contains("phase is simplified"), "{err}");
}
