//! End-to-end tests of the `capsize` binary, run in temporary directories on small grids.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_capsize"))
}

fn ships() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ships")
}

fn run(args: &[&str], cwd: &Path) -> Output {
    bin()
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Parse survivability.csv into (header, rows).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("csv exists");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().expect("number"))
                .collect()
        })
        .collect();
    (header, rows)
}

fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).expect("png exists"),
    ));
    let reader = decoder.read_info().expect("valid png");
    let info = reader.info();
    (info.width, info.height)
}

const SMALL: [&str; 6] = [
    "--grid",
    "40",
    "--duration",
    "300",
    "--heights",
    "0,0.5,1,1.5",
];

fn assess_small(dir: &Path, out: &str, threads: &str) -> Output {
    let ship = ships().join("coaster45.toml");
    let mut args = vec![
        "assess",
        ship.to_str().unwrap(),
        "--out",
        out,
        "--quiet",
        "--threads",
        threads,
    ];
    args.extend(SMALL);
    run(&args, dir)
}

#[test]
fn assess_writes_every_output_consistently() {
    let dir = tempfile::tempdir().unwrap();
    let o = assess_small(dir.path(), "out", "2");
    assert!(o.status.success(), "assess failed: {}", stderr(&o));
    let out = dir.path().join("out");
    let (header, rows) = read_csv(&out.join("survivability.csv"));
    assert_eq!(
        &header[..8],
        [
            "wave_height_m",
            "safe_area_ship",
            "safe_area_imo",
            "covered_area",
            "total_pct",
            "covered_pct",
            "mean_pct",
            "gim"
        ]
    );
    // The four configured heights, then those the limit search added (summary.json says which).
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let added = summary["limit_search"]["added_heights_m"]
        .as_array()
        .unwrap();
    assert_eq!(rows.len(), 4 + added.len());
    for h in [0.0, 0.5, 1.0, 1.5] {
        assert!(
            rows.iter().any(|r| r[0] == h),
            "configured height {h} missing"
        );
    }
    assert!(rows.windows(2).all(|w| w[0][0] < w[1][0]), "increasing H");
    // wave_slope_deg = k H / 2 in deg, k = omega^2 / g of the wave (summary.json), and
    // linear_range 1 up to 10 deg (docs/method.md 3.3).
    assert_eq!(&header[9..], ["wave_slope_deg", "linear_range"]);
    let k = summary["wave_slope"]["wave_number_rad_m"].as_f64().unwrap();
    let omega = summary["model"]["excitation"]["wave_frequency_rad_s"]
        .as_f64()
        .or_else(|| summary["model"]["excitation"]["wave_frequency"].as_f64())
        .unwrap();
    assert!((k - omega * omega / 9.81).abs() < 1e-12 * k, "{k} {omega}");
    for r in &rows {
        let slope = (k * r[0] / 2.0).to_degrees();
        assert!((r[9] - slope).abs() <= 1e-12 * slope.max(1.0), "{r:?}");
        assert_eq!(r[10], if slope <= 10.0 { 1.0 } else { 0.0 }, "{r:?}");
    }
    if let Some(h) = summary["limiting_wave_height_m"].as_f64() {
        let v = summary["wave_slope"]["limiting_wave_slope_deg"]
            .as_f64()
            .unwrap();
        assert!((v - (k * h / 2.0).to_degrees()).abs() < 1e-9);
        assert_eq!(summary["wave_slope"]["linear_slope_limit_deg"], 10.0);
    }
    for r in &rows {
        let (total, covered, mean) = (r[4], r[5], r[6]);
        // covered <= min(total, 100), mean = average (docs/method.md section 5), to rounding.
        assert!(covered <= total.min(100.0) + 1e-9, "{r:?}");
        assert!((mean - 0.5 * (total + covered)).abs() < 1e-9, "{r:?}");
        // covered area <= both areas
        assert!(r[3] <= r[1].min(r[2]) + 1e-12);
    }
    // GIM of the calm row is 1 by definition.
    assert!((rows[0][7] - 1.0).abs() < 1e-12);
    for f in [
        "criteria.csv",
        "summary.json",
        "gz.png",
        "survivability.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    for h in ["0.00", "0.50", "1.00", "1.50"] {
        let p = out.join(format!("basin_H{h}m.png"));
        assert_eq!(png_size(&p), capsize::report::plot::BASIN_SIZE, "{p:?}");
    }
    // coaster45 gives `[wind]`: the weather criterion's picture is written beside gz.png.
    for f in ["gz.png", "survivability.png", "weather.png"] {
        assert_eq!(
            png_size(&out.join(f)),
            capsize::report::plot::CHART_SIZE,
            "{f}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["version"], env!("CARGO_PKG_VERSION"));
    assert!(
        summary["conventions"]["forcing"]
            .as_str()
            .unwrap()
            .contains("cos")
    );
    assert_eq!(summary["overrides"]["--grid"], "40");
    assert!(summary["model"]["damping"]["b1"]["value"].as_f64().unwrap() > 0.0);
    assert!(stdout(&o).contains("files written"));
    // report.html: one self-contained page. Expected content: every picture embedded as a data
    // URI (4 basins + gz + weather + survivability = 7), no external resource, every criterion
    // id, the survivability verdict as printed in summary.json, the print CSS.
    let html = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), 7);
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    assert!(!html.contains("<script"));
    for id in [
        "area_0_30",
        "area_0_40",
        "area_30_40",
        "gm",
        "gz_30",
        "angle_gz_max",
    ] {
        assert!(html.contains(&format!("<code>{id}</code>")), "{id}");
    }
    let verdict = summary["verdict"].as_str().unwrap().replace('>', "&gt;");
    assert!(html.contains(&verdict), "{verdict}");
    assert!(html.contains("@media print") && html.contains("@page"));
    assert!(html.contains("Caveats") && html.contains("Warnings"));
    // The coaster has `[wind]`: the 2.3 verdicts; the limit search ran: its breaking height.
    for id in [
        "weather_area_b_a",
        "weather_phi0_16",
        "weather_phi0_deck_edge",
    ] {
        assert!(html.contains(&format!("<code>{id}</code>")), "{id}");
    }
    let breaking = summary["limit_search"]["breaking_height_m"]
        .as_f64()
        .unwrap();
    assert!(html.contains(&format!("<td class=\"num\">{breaking:.3}</td>")));
    for w in summary["warnings"].as_array().unwrap() {
        let w = w
            .as_str()
            .unwrap()
            .replace('&', "&amp;")
            .replace('<', "&lt;");
        assert!(
            html.contains(&w.replace('>', "&gt;").replace('"', "&quot;")),
            "{w}"
        );
    }
    // No staging folder or lock file is left behind; the only hidden file is the manifest of
    // what this run wrote (docs/cli.md), which lists exactly the other files.
    let mut written = Vec::new();
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if name == ".capsize-manifest.json" {
            continue;
        }
        assert!(!name.starts_with('.'), "left over: {name}");
        written.push(name);
    }
    written.sort();
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join(".capsize-manifest.json")).unwrap())
            .unwrap();
    let listed: Vec<&str> = manifest["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(listed, written, "the manifest lists the files written");
}

#[test]
fn assess_is_deterministic_across_runs_and_threads() {
    let dir = tempfile::tempdir().unwrap();
    assert!(assess_small(dir.path(), "a", "1").status.success());
    assert!(assess_small(dir.path(), "b", "2").status.success());
    let a = std::fs::read(dir.path().join("a/survivability.csv")).unwrap();
    let b = std::fs::read(dir.path().join("b/survivability.csv")).unwrap();
    assert_eq!(a, b, "same inputs, same bytes, whatever the thread count");
}

#[test]
fn criteria_runs_on_every_ship() {
    let dir = tempfile::tempdir().unwrap();
    for entry in std::fs::read_dir(ships()).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let o = run(&["criteria", p.to_str().unwrap()], dir.path());
            assert!(o.status.success(), "{p:?}: {}", stderr(&o));
            let s = stdout(&o);
            assert!(s.contains("area_0_30") && s.contains("gm"), "{s}");
            let j = run(&["criteria", p.to_str().unwrap(), "--json"], dir.path());
            let v: serde_json::Value = serde_json::from_slice(&j.stdout).expect("json");
            // A file with `[[condition]]` gives one report per condition.
            let reports: Vec<&serde_json::Value> = match v["conditions"].as_array() {
                Some(c) => c.iter().map(|c| &c["criteria"]).collect(),
                None => vec![&v],
            };
            for r in reports {
                assert_eq!(r["results"].as_array().unwrap().len(), 6, "{p:?}");
            }
        }
    }
}

#[test]
fn coefficients_reports_the_exact_model_of_the_comparison_case() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("imo3_exact.toml");
    let o = run(
        &["coefficients", ship.to_str().unwrap(), "--json"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let m = &v["model"];
    // Given in the file (ships/imo3_exact.toml, docs/method.md 12.1): the overrides win over every estimate.
    assert_eq!(m["inertia"]["value"].as_f64().unwrap(), 1.1e7);
    assert_eq!(m["damping"]["b1"]["value"].as_f64().unwrap(), 5.78e5);
    assert_eq!(m["damping"]["b2"]["value"].as_f64().unwrap(), 1.1e6);
    assert_eq!(
        m["excitation"]["moment_per_height"]["value"]
            .as_f64()
            .unwrap(),
        1.0e6
    );
    // W = 700 t * 1000 * 9.81 = 6.867e6 N.
    assert!((m["weight_n"].as_f64().unwrap() - 6.867e6).abs() < 1e-3);
    // omega = 2 pi / 11.958860500912802 s = 0.5254 rad/s.
    assert!(
        (m["excitation"]["encounter_frequency_rad_s"]
            .as_f64()
            .unwrap()
            - 0.5254)
            .abs()
            < 1e-9
    );
}

#[test]
fn basin_writes_the_grid_csv() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("imo3_exact.toml");
    let o = run(
        &[
            "basin",
            ship.to_str().unwrap(),
            "--height",
            "1",
            "--grid",
            "30x20",
            "--duration",
            "200",
            "--out",
            "b.csv",
            "--json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("b.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 20, "one row per rate");
    assert!(
        rows.iter().all(|r| r.split(',').count() == 30),
        "one column per roll"
    );
    let ones: usize = rows
        .iter()
        .map(|r| r.split(',').filter(|c| *c == "1").count())
        .sum();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["safe_cells"].as_u64().unwrap() as usize, ones);
}

#[test]
fn sweep_and_check_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let s = ship.to_str().unwrap();
    let o = run(
        &[
            "sweep",
            s,
            "--set",
            "bilge_keel.breadth_ratio=0,0.04",
            "--out",
            "sw",
            "--quiet",
            "--grid",
            "24",
            "--duration",
            "150",
            "--heights",
            "0,1,2",
            // The configured heights only: the rows are checked one by one below.
            "--no-search",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&dir.path().join("sw/sweep.csv"));
    assert_eq!(header[0], "bilge_keel.breadth_ratio");
    assert_eq!(rows.len(), 2 * 3, "one row per case and wave height");
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[5][0], 0.04);
    let limits = std::fs::read_to_string(dir.path().join("sw/sweep_limits.csv")).unwrap();
    let lines: Vec<&str> = limits.lines().collect();
    assert_eq!(
        lines[0],
        "bilge_keel.breadth_ratio,limiting_wave_height_m,zero_survivability_height_m,criteria_pass,search_lower_m,search_upper_m,search_tolerance_m,search_basins,breaking_height_m,limit_uncertainty_m,wave_slope_deg,linear_range,no_verdict"
    );
    assert_eq!(lines.len(), 3, "one row per case: {limits}");
    // wave_slope_deg = k H / 2 (deg) of each case's limit, k = omega^2 / g of its period
    // (summary.json), empty without a limit (docs/method.md 3.3).
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("sw/summary.json")).unwrap())
            .unwrap();
    for (line, case) in lines[1..].iter().zip(summary["cases"].as_array().unwrap()) {
        let f: Vec<&str> = line.split(',').collect();
        match case["limiting_wave_height_m"].as_f64() {
            Some(h) => {
                let k = (2.0 * std::f64::consts::PI / case["wave_period_s"].as_f64().unwrap())
                    .powi(2)
                    / 9.81;
                let v: f64 = f[10].parse().unwrap();
                assert!((v - (k * h / 2.0).to_degrees()).abs() < 1e-9, "{line}");
                assert_eq!(f[11], if v <= 10.0 { "1" } else { "0" });
                assert_eq!(case["limiting_wave_slope_deg"].as_f64().unwrap(), v);
            }
            None => assert_eq!((f[10], f[11]), ("", ""), "{line}"),
        }
    }
    assert!(lines[1].starts_with("0,") && lines[2].starts_with("0.04,"));
    assert_eq!(
        png_size(&dir.path().join("sw/sweep.png")),
        capsize::report::plot::CHART_SIZE
    );

    let bad = run(
        &["sweep", s, "--set", "hull.nonsense=1,2", "--quiet"],
        dir.path(),
    );
    assert_eq!(bad.status.code(), Some(1), "{}", stderr(&bad));
    assert!(stderr(&bad).contains("nonsense"));

    // check against its own output passes, against a doctored baseline fails with 3.
    let a = assess_small(dir.path(), "base", "2");
    assert!(a.status.success());
    let base = dir.path().join("base/survivability.csv");
    let c = run(
        &["check", s, "--baseline", base.to_str().unwrap(), "--quiet"],
        dir.path(),
    );
    assert_eq!(c.status.code(), Some(0), "{}{}", stdout(&c), stderr(&c));
    // A baseline written before `wave_slope_deg` and `linear_range` (the first 9 columns, its
    // summary.json beside it) still checks and passes.
    let text = std::fs::read_to_string(&base).unwrap();
    let old: String = text
        .lines()
        .map(|l| l.split(',').take(9).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    assert!(old.starts_with("wave_height_m,") && !old.contains("wave_slope"));
    let old_dir = dir.path().join("old");
    std::fs::create_dir(&old_dir).unwrap();
    std::fs::write(old_dir.join("survivability.csv"), old).unwrap();
    std::fs::copy(
        dir.path().join("base/summary.json"),
        old_dir.join("summary.json"),
    )
    .unwrap();
    let c = run(
        &[
            "check",
            s,
            "--baseline",
            old_dir.join("survivability.csv").to_str().unwrap(),
            "--quiet",
        ],
        dir.path(),
    );
    assert_eq!(c.status.code(), Some(0), "{}{}", stdout(&c), stderr(&c));

    let text = std::fs::read_to_string(&base).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<String> = lines[2].split(',').map(str::to_string).collect();
    let mean: f64 = cells[6].parse().unwrap();
    cells[6] = (mean + 5.0).to_string();
    lines[2] = cells.join(",");
    let doctored = dir.path().join("base/doctored.csv");
    std::fs::write(&doctored, lines.join("\n") + "\n").unwrap();
    let c = run(
        &[
            "check",
            s,
            "--baseline",
            doctored.to_str().unwrap(),
            "--tolerance",
            "1",
            "--quiet",
        ],
        dir.path(),
    );
    assert_eq!(c.status.code(), Some(3), "{}{}", stdout(&c), stderr(&c));
    assert!(stdout(&c).contains("mean_pct"));

    // Without its summary.json the baseline is compared at the ship file's own heights
    // (0..2.5 m, 11 of them): a baseline for 4 heights is the wrong baseline, exit 1.
    let alone = dir.path().join("alone");
    std::fs::create_dir(&alone).unwrap();
    std::fs::copy(&base, alone.join("survivability.csv")).unwrap();
    let c = run(
        &[
            "check",
            s,
            "--baseline",
            alone.join("survivability.csv").to_str().unwrap(),
            "--quiet",
        ],
        dir.path(),
    );
    assert_eq!(c.status.code(), Some(1), "{}", stderr(&c));
    assert!(stderr(&c).contains("same heights"), "{}", stderr(&c));
    // A summary.json that is there but broken is named, not silently ignored.
    std::fs::write(alone.join("summary.json"), "{broken").unwrap();
    let c = run(
        &[
            "check",
            s,
            "--baseline",
            alone.join("survivability.csv").to_str().unwrap(),
            "--quiet",
        ],
        dir.path(),
    );
    assert_eq!(c.status.code(), Some(1), "{}", stderr(&c));
    assert!(stderr(&c).contains("summary.json"), "{}", stderr(&c));
}

#[test]
fn same_waves_reference_and_heights_without_calm() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(ships().join("coaster45.toml"))
        .unwrap()
        .replace("reference = \"calm\"", "reference = \"same-waves\"");
    assert!(
        text.contains("same-waves"),
        "the default ship states its reference"
    );
    let ship = dir.path().join("sw.toml");
    std::fs::write(&ship, text).unwrap();
    let o = run(
        &[
            "assess",
            ship.to_str().unwrap(),
            "--out",
            "o",
            "--quiet",
            "--grid",
            "40",
            "--duration",
            "300",
            "--heights",
            "6,14",
            "--no-search",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = read_csv(&dir.path().join("o/survivability.csv"));
    assert_eq!(rows.len(), 2);
    // The IMO reference is recomputed at each height, so its area changes with H
    // (docs/method.md section 5, option "same waves"), and GIM is measured against the real ship's
    // calm basin even though H = 0 is not among the heights.
    assert_ne!(
        rows[0][2], rows[1][2],
        "IMO area must depend on H: {rows:?}"
    );
    assert!(
        rows[1][7] < 1.0 && rows[1][7] > 0.0,
        "GIM at 14 m: {}",
        rows[1][7]
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("o/summary.json")).unwrap())
            .unwrap();
    assert!(
        summary["conventions"]["reference"]
            .as_str()
            .unwrap()
            .contains("same waves")
    );
    // 2 real + real calm + IMO calm + 2 IMO in waves.
    assert_eq!(summary["basins_computed"], 6);
}

#[test]
fn basin_command_reproduces_the_peer_solver_counts() {
    // docs/method.md 12.1: on the canonical case (ships/imo3_exact.toml, 200 x 200, 2000 s,
    // dt 0.1 s) peer_c2 finds 9275 safe cells of 40000 at m0 = 1e6 N m (H = 1 m) and 16968 at
    // m0 = 0. Tolerance: 0.1 % of the cells (40), the agreement the basin issue asks for.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("imo3_exact.toml");
    for (h, expected) in [("1", 9275i64), ("0", 16968)] {
        let o = run(
            &["basin", ship.to_str().unwrap(), "--height", h, "--json"],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["cells"], 40000);
        let safe = v["safe_cells"].as_i64().unwrap();
        assert!(
            (safe - expected).abs() <= 40,
            "H = {h} m: {safe} safe cells, peer {expected}"
        );
        // Safe area = cells x cell area, (3 / 200) (1.6 / 200) rad^2/s per cell.
        let area = v["safe_area_rad2_s"].as_f64().unwrap();
        assert!((area - safe as f64 * 0.015 * 0.008).abs() < 1e-9);
        // The step used (docs/method.md, "Time step of forced basins"): in waves the largest
        // step <= time_step_s = 0.1 s dividing T = 2 pi / omega into whole steps (120 for
        // omega = 0.5254 rad/s), in calm water 0.1 s itself.
        let dt = v["integration"]["dt_s"].as_f64().unwrap();
        let omega = v["equation"]["omega_rad_s"].as_f64().unwrap();
        let period = 2.0 * std::f64::consts::PI / omega;
        let expected_dt = if h == "0" {
            0.1
        } else {
            period / (period / 0.1).ceil()
        };
        assert!((dt - expected_dt).abs() < 1e-15, "H = {h} m: dt {dt}");
        if h == "1" {
            assert_eq!((period / dt).round(), 120.0, "omega {omega}");
        }
    }
}

#[test]
fn inputs_that_would_clash_in_the_outputs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let s = ship.to_str().unwrap();
    // 0 and 0.001 m would both be `basin_H0.00m.png`.
    let o = run(
        &["assess", s, "--heights", "0,0.001", "--out", "o", "--quiet"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("basin_H0.00m.png"), "{}", stderr(&o));
    assert!(!dir.path().join("o").exists(), "nothing written");
    // The same key twice in a sweep.
    let o = run(
        &[
            "sweep",
            s,
            "--set",
            "hull.kg_m=2.5",
            "--set",
            "hull.kg_m=2.9",
            "--out",
            "w",
            "--quiet",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("given twice"), "{}", stderr(&o));
    // `basin --out` naming a directory.
    std::fs::create_dir(dir.path().join("d")).unwrap();
    let o = run(
        &["basin", s, "--height", "1", "--grid", "10", "--out", "d"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
}

#[test]
fn a_later_run_with_fewer_heights_removes_the_stale_pictures() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let s = ship.to_str().unwrap();
    let small = ["--grid", "12", "--duration", "60", "--out", "o", "--quiet"];
    let mut args = vec!["assess", s, "--heights", "0,1,2"];
    args.extend(small);
    assert!(run(&args, dir.path()).status.success());
    let mut args = vec!["assess", s, "--heights", "0,1"];
    args.extend(small);
    assert!(run(&args, dir.path()).status.success());
    assert!(dir.path().join("o/basin_H1.00m.png").is_file());
    assert!(
        !dir.path().join("o/basin_H2.00m.png").exists(),
        "the 2 m picture is stale"
    );
}

#[test]
fn sweep_with_an_empty_reference_reports_undefined_survivability() {
    // With `same-waves` the IMO minimum ship's basin vanishes in very high waves: survivability
    // is then undefined (NaN), not 0 %, and every output is still written.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(ships().join("coaster45.toml"))
        .unwrap()
        .replace("reference = \"calm\"", "reference = \"same-waves\"");
    let ship = dir.path().join("sw.toml");
    std::fs::write(&ship, text).unwrap();
    let o = run(
        &[
            "sweep",
            ship.to_str().unwrap(),
            "--set",
            "hull.kg_m=2.9",
            "--heights",
            "50,80",
            "--grid",
            "8",
            "--duration",
            "100",
            "--out",
            "w",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("w/sweep.csv")).unwrap();
    // The rows at the configured 50 and 80 m (above the breaking height, so the limit search
    // scans from 0 to it and adds those rows first) are the undefined ones.
    assert!(
        csv.lines().filter(|l| l.contains("NaN")).count() == 2,
        "{csv}"
    );
    assert_eq!(
        png_size(&dir.path().join("w/sweep.png")),
        capsize::report::plot::CHART_SIZE
    );
}

/// `criteria --json` of a ship file with `--set` flags, as parsed JSON.
fn criteria_json(dir: &Path, ship: &Path, sets: &[String]) -> serde_json::Value {
    let mut args = vec![
        "criteria".to_string(),
        ship.display().to_string(),
        "--json".into(),
    ];
    for s in sets {
        args.push("--set".into());
        args.push(s.clone());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run(&args, dir);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_slice(&o.stdout).expect("criteria json")
}

fn actual(report: &serde_json::Value, id: &str) -> f64 {
    report["results"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == id)
        .and_then(|r| r["actual"].as_f64())
        .unwrap_or_else(|| panic!("no value for {id}"))
}

#[test]
fn a_kg_sweep_moves_gm_and_areas_by_the_correction_and_fails_past_the_limit() {
    // docs/method.md section 7: GM(KG) = GM0 - dKG, area 0-a changes by
    // -dKG (1 - cos a). coaster45: KG0 = 2.9 m, GM0 = 0.9 m. Exact to rounding (1e-9).
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let base = criteria_json(dir.path(), &ship, &[]);
    let limit = run(&["kg-limit", ship.to_str().unwrap(), "--json"], dir.path());
    assert!(limit.status.success(), "{}", stderr(&limit));
    let limit: serde_json::Value = serde_json::from_slice(&limit.stdout).unwrap();
    // The IS Code 2.2 limit: the lowest of the six criteria (2.3 has its own table).
    let kg_limit = limit["limits"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| {
            [
                "area_0_30",
                "area_0_40",
                "area_30_40",
                "gm",
                "gz_30",
                "angle_gz_max",
            ]
            .contains(&l["requirement"].as_str().unwrap())
                && l["met_up_to_km"] == false
        })
        .map(|l| l["limiting_kg_m"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert!(kg_limit > 2.9 && kg_limit < 3.8, "{kg_limit}");
    let mut last_gm = f64::INFINITY;
    for kg in [2.9, 3.0, 3.1, 3.2, 3.3, 3.4, 3.5] {
        let r = criteria_json(dir.path(), &ship, &[format!("hull.kg_m={kg}")]);
        let dkg = kg - 2.9;
        let gm = actual(&r, "gm");
        assert!((gm - (0.9 - dkg)).abs() < 1e-9, "KG {kg}: GM {gm}");
        assert!(gm < last_gm);
        last_gm = gm;
        for (id, a, b) in [
            ("area_0_30", 0.0_f64, 30.0_f64),
            ("area_0_40", 0.0, 40.0),
            ("area_30_40", 30.0, 40.0),
        ] {
            let change = actual(&r, id) - actual(&base, id);
            let want = -dkg * (a.to_radians().cos() - b.to_radians().cos());
            assert!(
                (change - want).abs() < 1e-9,
                "KG {kg} {id}: {change} vs {want}"
            );
        }
        // The verdict follows the limiting KG (0.5 mm bracket; no case lies that close).
        let pass = r["all_pass"].as_bool().unwrap();
        assert_eq!(pass, kg <= kg_limit, "KG {kg}, limit {kg_limit}");
    }
    // Setting GM alone is the same condition as the KG it implies.
    let by_gm = criteria_json(dir.path(), &ship, &["hull.gm_m=0.6".into()]);
    let by_kg = criteria_json(dir.path(), &ship, &["hull.kg_m=3.2".into()]);
    for id in ["gm", "area_0_30", "area_0_40", "gz_30"] {
        assert!(
            (actual(&by_gm, id) - actual(&by_kg, id)).abs() < 1e-9,
            "{id}"
        );
    }
    // Both at once is refused, naming both keys.
    let o = run(
        &[
            "criteria",
            ship.to_str().unwrap(),
            "--set",
            "hull.kg_m=3.2",
            "--set",
            "hull.gm_m=0.6",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("`hull.kg_m` and `hull.gm_m`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_limiting_wave_height_falls_with_kg() {
    // A KG sweep of coaster45 on a small grid: the higher KG, the lower GM, GZ and safe
    // basin, so the limiting wave height must not rise with KG and must fall over the range.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let o = run(
        &[
            "sweep",
            ship.to_str().unwrap(),
            "--set",
            "hull.kg_m=2.9,3.1,3.3,3.5",
            "--grid",
            "40",
            "--duration",
            "200",
            "--heights",
            "0:4:0.25",
            "--out",
            "kg",
            "--quiet",
            "--json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let limits: Vec<f64> = v["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            c["limiting_wave_height_m"]
                .as_f64()
                .unwrap_or(f64::INFINITY)
        })
        .collect();
    for w in limits.windows(2) {
        assert!(w[1] <= w[0], "limits {limits:?}");
    }
    assert!(limits[3] < limits[0], "limits {limits:?}");
    // The limit search of every case: a bracket of at most the tolerance (0.01 m) around the
    // refined limit, written to sweep_limits.csv beside the limits.
    let csv = std::fs::read_to_string(dir.path().join("kg/sweep_limits.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "hull.kg_m,limiting_wave_height_m,zero_survivability_height_m,criteria_pass,search_lower_m,search_upper_m,search_tolerance_m,search_basins,breaking_height_m,limit_uncertainty_m,wave_slope_deg,linear_range,no_verdict"
    );
    for (line, &limit) in lines.zip(&limits) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 13, "{line}");
        assert_eq!(f[12], "", "a verdict in beam seas: {line}");
        assert_eq!(f[6], "0.01", "{line}");
        let breaking: f64 = f[8].parse().unwrap();
        if limit.is_finite() {
            let (lo, up) = (f[4].parse::<f64>(), f[5].parse::<f64>().unwrap());
            // The CSV carries 15 significant digits (`numbers::csv`), the JSON every bit: a limit
            // on a bracket end may differ from the CSV's rounding of it by 5e-15 relative.
            let digits = 1e-14 * limit;
            assert!(limit <= up + digits && up <= breaking, "{line}");
            if let Ok(lo) = lo {
                assert!(lo <= limit + digits && up - lo <= 0.01 + 1e-12, "{line}");
            }
        } else {
            // Survives every non-breaking wave: no upper bracket.
            assert_eq!(f[5], "", "{line}");
        }
    }
}

/// Exact wall-sided GZ of a box: sin(phi) (KB + BM (1 + tan^2(phi)/2) - KG).
fn wall_sided(phi: f64, kb: f64, bm: f64, kg: f64) -> f64 {
    phi.sin() * (kb + bm * (1.0 + phi.tan().powi(2) / 2.0) - kg)
}

#[test]
fn kg_limit_of_a_box_agrees_with_the_wall_sided_formula() {
    // A deep box pontoon B 12 m, d 5.5 m, D 11.5 m: the bilge emerges at atan(2 d / B) = 42.5
    // deg and the deck edge immerses at atan(2 (D - d) / B) = 45 deg, so the wall-sided formula is
    // exact over the whole 0-40 deg range of IS Code 2.2; the table runs to 42.5 deg. KB = 2.75 m,
    // BM = B^2/(12 d) = 2.1818 m.
    let (b, d, depth) = (12.0_f64, 5.5_f64, 11.5_f64);
    let (kb, bm) = (d / 2.0, b * b / (12.0 * d));
    let km = kb + bm;
    let kg_ref = 4.0;
    let heel: Vec<f64> = (0..=17).map(|k| 2.5 * k as f64).collect();
    let gz: Vec<String> = heel
        .iter()
        .map(|h| format!("{:.9}", wall_sided(h.to_radians(), kb, bm, kg_ref)))
        .collect();
    let text = format!(
        "name = \"deep box\"\n[hull]\nlpp_m = 60.0\nbreadth_m = {b}\ndepth_m = {depth}\ndraft_m = {d}\nblock_coefficient = 1.0\nkg_m = {kg_ref}\ngm_m = {}\n[gz]\nheel_deg = {heel:?}\ngz_m = [{}]\n[roll]\nlinear_damping = 1.0e6\nquadratic_damping = 1.0e6\n",
        km - kg_ref,
        gz.join(", ")
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("box.toml");
    std::fs::write(&path, text).unwrap();
    let o = run(&["kg-limit", path.to_str().unwrap(), "--json"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();

    // Independent limits. Area from 0 to a of the wall-sided GZ:
    // (KM - KG)(1 - cos a) + (BM / 2)(sec a + cos a - 2), since the integral of
    // sin^3 / cos^2 is sec + cos.
    let area_term = |a: f64| {
        let a = a.to_radians();
        (1.0 - a.cos(), bm / 2.0 * (1.0 / a.cos() + a.cos() - 2.0))
    };
    let area_limit = |a: f64, required: f64| {
        let (lin, fixed) = area_term(a);
        km - (required - fixed) / lin
    };
    let expected = [
        ("area_0_30", Some(area_limit(30.0, 0.055))),
        ("area_0_40", Some(area_limit(40.0, 0.090))),
        ("gm", Some(km - 0.15)),
    ];
    let limits = v["limits"].as_array().unwrap();
    let get = |id: &str| limits.iter().find(|l| l["requirement"] == id).unwrap();
    for (id, want) in expected {
        let got = get(id)["limiting_kg_m"].as_f64().unwrap();
        let want = want.unwrap();
        assert!((got - want).abs() < 1e-3, "{id}: {got} vs {want} m");
    }
    // Area 30-40 deg: the wall-sided term alone, (BM / 2)(sec + cos) from 30 to 40 deg =
    // 0.0553 m rad, exceeds 0.030 at any GM: it does not limit KG; nor do GZ >= 0.2 m beyond
    // 30 deg (GZ(42.5) = sin 42.5 tan^2 42.5 BM / 2 = 0.62 m at GM = 0) or the angle of maximum
    // GZ (GZ still rises where the table ends, 42.5 deg >= 25 deg).
    for id in ["area_30_40", "gz_30", "angle_gz_max"] {
        assert_eq!(get(id)["met_up_to_km"], true, "{id}");
    }
    let want = area_limit(30.0, 0.055);
    assert_eq!(v["governing"], "area_0_30");
    assert!((v["limiting_kg_m"].as_f64().unwrap() - want).abs() < 1e-3);
    // The text names the governing criterion.
    let t = run(&["kg-limit", path.to_str().unwrap()], dir.path());
    assert!(
        stdout(&t).contains("governed by `area_0_30`"),
        "{}",
        stdout(&t)
    );
}

/// The IMO 3-degree minimum ship (KG 2.6 m) sits on A 2.2.1's 0-30 deg area at its own KG:
/// `criteria` prints `area_0_30` FAIL by 0.0000005 m rad, so its limiting KG lies
/// within the 0.5 mm bisection tolerance below 2.6 m. Printed to 1 mm, limit and condition both read 2.600 while the text said "ABOVE it";
/// now one more digit shows the side, and the verdict names the requirement evaluated at the
/// condition's KG.
#[test]
fn kg_limit_on_the_boundary_shows_which_side_the_condition_is_on() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("imo3_exact.toml");
    let o = run(&["kg-limit", ship.to_str().unwrap(), "--json"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["governing"], "area_0_30");
    let limit = v["limiting_kg_m"].as_f64().unwrap();
    // Within one bisection tolerance (0.5 mm) below the file's KG, and below it (FAIL there).
    assert!((2.6 - 0.5e-3..2.6).contains(&limit), "{limit}");
    // `criteria` at the file's KG: the area falls short of 0.055 m rad by 4.7e-7 m rad (the
    // GZ 0.44226 phi - 0.29933 phi^3 of docs/method.md 12.1 is the minimum ship with its
    // coefficients rounded to 5 digits), so the condition lies above its limit.
    let c = criteria_json(dir.path(), &ship, &[]);
    let row = c["results"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "area_0_30")
        .expect("area_0_30 row");
    assert_eq!(row["pass"], false, "{row}");
    let t = run(&["kg-limit", ship.to_str().unwrap()], dir.path());
    let text = stdout(&t);
    let want = format!(
        "Limiting KG {limit:.4} m (GM {:.3} m), governed by `area_0_30`; the condition's KG 2.6000 m is ABOVE it: `area_0_30` is not met at that KG",
        v["limits"][0]["gm_at_limit_m"].as_f64().unwrap()
    );
    assert!(text.contains(&want), "{text}");
    assert!(text.contains("Limiting KG 2.5996 m"), "{text}");
    // The table's row prints the limit with the summary's digits (it read 2.600 beside the
    // summary's 2.5996).
    let row = text
        .lines()
        .find(|l| l.starts_with("area_0_30 "))
        .expect("area_0_30 row");
    assert!(row.contains(&format!(" {limit:.4} ")), "{row}");
    // A condition clear of its limit keeps 1 mm (coaster45: KG 2.9 m, limit above 3 m).
    let t = run(
        &["kg-limit", ships().join("coaster45.toml").to_str().unwrap()],
        dir.path(),
    );
    let text = stdout(&t);
    assert!(
        text.contains(
            "the condition's KG 2.900 m is within it: every requirement is met at that KG"
        ),
        "{text}"
    );
}

/// Panics on an externally tagged enum anywhere in `v`: a key spelt like a Rust variant
/// (capitalised) or an object whose only key is one of `variants` (a snake_case tag).
fn assert_no_enum_tags(v: &serde_json::Value, variants: &[&str], path: &str) {
    match v {
        serde_json::Value::Object(m) => {
            if m.len() == 1 {
                let k = m.keys().next().expect("one key");
                assert!(!variants.contains(&k.as_str()), "tag {k:?} at {path}: {v}");
            }
            for (k, x) in m {
                assert!(
                    !k.starts_with(|c: char| c.is_ascii_uppercase()),
                    "{path}.{k}"
                );
                assert_no_enum_tags(x, variants, &format!("{path}.{k}"));
            }
        }
        serde_json::Value::Array(a) => a
            .iter()
            .for_each(|x| assert_no_enum_tags(x, variants, path)),
        _ => {}
    }
}

#[test]
fn kg_limit_json_says_not_applicable_in_plain_fields() {
    // The deep box of the wall-sided test, its table cut at 35 deg and no `[wind]`: the 0-40 and
    // 30-40 deg areas cannot be evaluated at any KG (docs/cli.md, kg-limit JSON), the 0-30 deg
    // area and GM limit KG, GZ at 30-35 deg (>= 0.31 m at GM = 0 by the wall-sided formula)
    // and the angle of maximum GZ (still rising at 35 deg) do not. No weather requirement.
    let (b, d, depth) = (12.0_f64, 5.5_f64, 11.5_f64);
    let (kb, bm) = (d / 2.0, b * b / (12.0 * d));
    let kg_ref = 4.0;
    let heel: Vec<f64> = (0..=14).map(|k| 2.5 * k as f64).collect();
    let gz: Vec<String> = heel
        .iter()
        .map(|h| format!("{:.9}", wall_sided(h.to_radians(), kb, bm, kg_ref)))
        .collect();
    let text = format!(
        "name = \"short box\"\n[hull]\nlpp_m = 60.0\nbreadth_m = {b}\ndepth_m = {depth}\ndraft_m = {d}\nblock_coefficient = 1.0\nkg_m = {kg_ref}\ngm_m = {}\n[gz]\nheel_deg = {heel:?}\ngz_m = [{}]\n[roll]\nlinear_damping = 1.0e6\nquadratic_damping = 1.0e6\n",
        kb + bm - kg_ref,
        gz.join(", ")
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("short_box.toml");
    std::fs::write(&path, text).unwrap();
    let o = run(&["kg-limit", path.to_str().unwrap(), "--json"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_no_enum_tags(
        &v,
        &[
            "yes",
            "no",
            "not_applicable",
            "limit",
            "met_up_to_km",
            "not_met",
        ],
        "",
    );
    let limits = v["limits"].as_array().unwrap();
    let ids: Vec<&str> = limits
        .iter()
        .map(|l| l["requirement"].as_str().unwrap())
        .collect();
    assert_eq!(
        ids,
        [
            "area_0_30",
            "area_0_40",
            "area_30_40",
            "gm",
            "gz_30",
            "angle_gz_max"
        ]
    );
    let get = |id: &str| limits.iter().find(|l| l["requirement"] == id).unwrap();
    for id in ["area_0_40", "area_30_40"] {
        let l = get(id);
        assert_eq!(l["status"], "not_applicable", "{id}");
        assert_eq!(l["limiting_kg_m"], serde_json::Value::Null, "{id}");
        assert_eq!(l["met_up_to_km"], false, "{id}");
        assert_eq!(l["note"], "table ends at 35.0 deg", "{id}");
    }
    for id in ["area_0_30", "gm"] {
        assert_eq!(get(id)["status"], "limit", "{id}");
        assert!(get(id)["limiting_kg_m"].is_f64(), "{id}");
    }
    for id in ["gz_30", "angle_gz_max"] {
        assert_eq!(get(id)["status"], "met_up_to_km", "{id}");
        assert_eq!(get(id)["met_up_to_km"], true, "{id}");
        // No limit: null, as documented (it gave KM - 1 mm and GM 0.001 m, which a script
        // would read as a limit).
        assert_eq!(get(id)["limiting_kg_m"], serde_json::Value::Null, "{id}");
        assert_eq!(get(id)["gm_at_limit_m"], serde_json::Value::Null, "{id}");
    }
    // A requirement with no limit governs with no KG: the condition cannot meet the set.
    assert_eq!(v["governing"], "area_0_40");
    assert_eq!(v["limiting_kg_m"], serde_json::Value::Null);
    // The text says the same as the JSON: not evaluated, so no verdict (it said "not met" and
    // "No KG meets every requirement", a verdict the JSON's not_applicable does not give).
    let t = run(&["kg-limit", path.to_str().unwrap()], dir.path());
    let text = stdout(&t);
    for id in ["area_0_40", "area_30_40"] {
        let line = text
            .lines()
            .find(|l| l.starts_with(id))
            .unwrap_or_else(|| panic!("{id}: {text}"));
        assert!(line.contains("not evaluated"), "{line}");
    }
    assert!(!text.contains("not met"), "{text}");
    assert!(
        text.contains(
            "Limiting KG: none stated: `area_0_40` cannot be evaluated (table ends at 35.0 deg), so the set has no verdict"
        ),
        "{text}"
    );
}

#[test]
fn kg_limit_curve_says_why_an_empty_limit_has_no_verdict() {
    // box_barge with its cross curves cut at 35 deg: the 0-40 deg area cannot be evaluated at
    // any displacement, so no row has a limiting KG. An empty `limiting_kg_<id>_m` cell alone
    // reads "does not limit below KM" (docs/cli.md); `no_verdict` now says the governing
    // requirement cannot be evaluated, as the JSON's `not_applicable` does.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(ships().join("box_barge.toml")).unwrap();
    let mut cut = String::new();
    for line in text.lines() {
        if line.starts_with("heel_deg = [0, 5, 10") {
            cut.push_str("heel_deg = [0, 5, 10, 15, 20, 25, 30, 35]\n");
        } else if let Some(rest) = line.strip_prefix("    [0.0000,") {
            let (values, comment) = rest.split_once(']').expect("a KN row");
            let kept: Vec<&str> = values.split(',').take(7).collect();
            cut.push_str(&format!("    [0.0000,{}]{comment}\n", kept.join(",")));
        } else if line == "fit_degree = 9" {
            cut.push_str("fit_degree = 5\n");
        } else {
            cut.push_str(line);
            cut.push('\n');
        }
    }
    assert!(cut.contains("3.5024],  # d = 3.0 m"), "{cut}");
    let path = dir.path().join("barge35.toml");
    std::fs::write(&path, cut).unwrap();
    let o = run(
        &["kg-limit", path.to_str().unwrap(), "--out", "k", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("k/kg_limit.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    assert_eq!(rows.len(), 5);
    for r in &rows {
        assert_eq!(r[col("limiting_kg_area_0_40_m")], "", "{r:?}");
        assert_eq!(r[col("limiting_kg_m")], "", "{r:?}");
        assert_eq!(r[col("governing")], "area_0_40", "{r:?}");
        assert_eq!(
            r[col("no_verdict")],
            "`area_0_40` cannot be evaluated: table ends at 35.0 deg",
            "{r:?}"
        );
    }
}

#[test]
fn early_exit_changes_no_cell_on_both_coasters() {
    // docs/method.md, "Early exit": the certified trapping regions (and the calm energy exit)
    // give exactly the labels of full integration. Both coasters, 40 x 40 cells of their own
    // windows, the full 2000 s, at heights within and far past their survivability limits
    // (coaster52's limit is below 3 m; coaster45 keeps a safe core even at 10 m): the CSV
    // masks must be byte for byte the same, and the exit must save at least 10x the RK4 work
    // of the forced basins.
    let dir = tempfile::tempdir().unwrap();
    for (name, heights) in [
        ("coaster45.toml", ["1", "3", "10"]),
        ("coaster52.toml", ["2", "3", "5"]),
    ] {
        let ship = ships().join(name);
        let s = ship.to_str().unwrap();
        for h in heights {
            let mut masks = Vec::new();
            let mut steps = Vec::new();
            for flag in [None, Some("--no-early-exit")] {
                let csv = format!("{name}_{h}_{}.csv", flag.is_some());
                let mut args = vec!["basin", s, "--height", h, "--grid", "40", "--json"];
                args.extend(["--out", csv.as_str()]);
                args.extend(flag);
                let o = run(&args, dir.path());
                assert!(o.status.success(), "{}", stderr(&o));
                let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
                assert_eq!(v["early_exit"]["enabled"], flag.is_none());
                steps.push(v["point_steps"].as_u64().unwrap());
                masks.push(std::fs::read(dir.path().join(&csv)).unwrap());
            }
            assert_eq!(masks[0], masks[1], "{name} H = {h} m: masks differ");
            assert!(
                steps[0] * 10 <= steps[1],
                "{name} H = {h} m: {} vs {} point-steps",
                steps[0],
                steps[1]
            );
        }
    }
}

#[test]
fn weather_criterion_report_rules_and_exit_code() {
    let dir = tempfile::tempdir().unwrap();
    let coaster = ships().join("coaster45.toml");
    let o = run(&["criteria", coaster.to_str().unwrap()], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    let (p22, p23) = (s.find("Part A 2.2").unwrap(), s.find("Part A 2.3").unwrap());
    assert!(p22 < p23, "2.3 follows 2.2");
    for needle in [
        "X1 =", "X2 =", "k  =", "r  =", "C  =", "T  =", "s  =", "phic1", "b/a",
    ] {
        assert!(s.contains(needle), "{needle}: {s}");
    }
    // --json carries every intermediate beside the 2.2 results.
    let j = run(
        &["criteria", coaster.to_str().unwrap(), "--json"],
        dir.path(),
    );
    let v: serde_json::Value = serde_json::from_slice(&j.stdout).unwrap();
    assert_eq!(v["results"].as_array().unwrap().len(), 6);
    let w = &v["weather"];
    for key in [
        "lw1_m",
        "lw2_m",
        "phi0_deg",
        "phi1_deg",
        "phi_r_deg",
        "phi_c1_deg",
        "phi2_deg",
    ] {
        assert!(w[key].is_number(), "{key}");
    }
    for key in ["x1", "x2", "k", "r", "c", "period_s", "s"] {
        assert!(w["factors"][key].is_number(), "factors.{key}");
    }
    // SGISC Level 1: the same chain, the extended table, and the caution.
    let l1 = run(
        &[
            "criteria",
            coaster.to_str().unwrap(),
            "--rules",
            "sgisc-dead-ship-l1",
        ],
        dir.path(),
    );
    let s = stdout(&l1);
    assert!(
        s.contains("MSC.1/Circ.1627") && s.contains("recalled"),
        "{s}"
    );
    // A ship that passes exits 0 under --fail-on-criteria; ten times the windage fails 2.3
    // and exits 4 (the stdout report is still printed).
    let o = run(
        &["criteria", coaster.to_str().unwrap(), "--fail-on-criteria"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&coaster)
        .unwrap()
        .replace("lateral_area_m2 = 178.0", "lateral_area_m2 = 1780.0");
    let windy = dir.path().join("windy.toml");
    std::fs::write(&windy, text).unwrap();
    let o = run(
        &["criteria", windy.to_str().unwrap(), "--fail-on-criteria"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(stderr(&o).contains("weather"), "{}", stderr(&o));
    assert!(stdout(&o).contains("FAIL"));
    let o = run(&["criteria", windy.to_str().unwrap()], dir.path());
    assert_eq!(
        o.status.code(),
        Some(0),
        "without the flag a failing criterion is a result"
    );
}

/// Every file of the repository a reader gets: sources, ship files, docs, tests, README.
fn repository_text_files() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    let mut stack: Vec<PathBuf> = ["src", "ships", "docs", "tests", "benches", "examples"]
        .iter()
        .map(|d| root.join(d))
        .collect();
    for f in ["README.md", "CHANGELOG.md", "Cargo.toml"] {
        stack.push(root.join(f));
    }
    while let Some(p) = stack.pop() {
        if p.is_dir() {
            for e in std::fs::read_dir(&p).expect("readable directory") {
                stack.push(e.expect("directory entry").path());
            }
        } else if let Ok(text) = std::fs::read_to_string(&p) {
            out.push((p.strip_prefix(root).expect("inside").to_path_buf(), text));
        }
    }
    out
}

/// Section numbers of docs/method.md ("3.2" from "### 3.2 ...", "5" from "## 5. ...").
fn method_sections() -> Vec<String> {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/method.md"))
            .expect("docs/method.md exists");
    text.lines()
        .filter(|l| l.starts_with("## ") || l.starts_with("### "))
        .filter_map(|l| l.split_whitespace().nth(1))
        .map(|n| n.trim_end_matches('.').to_string())
        .filter(|n| n.chars().next().is_some_and(|c| c.is_ascii_digit()))
        .collect()
}

#[test]
fn the_repository_cites_only_its_own_docs_and_the_literature() {
    // The product stands alone: no citation of the team's notes outside the repository, no bare
    // cite of the method file without `docs/`, and every docs/method.md section cited exists. The
    // patterns are assembled so that this test does not find itself.
    let forbidden = [
        concat!("..", "/shared"),
        concat!("shared", "/method"),
        concat!("shared", "/interface"),
        concat!("shared", "/reference"),
        concat!("shared", "/ships-data"),
        concat!("interface", ".md"),
        concat!("reference", "/ikeda"),
        concat!("reference", "/case_imo3"),
        concat!("reference", "/README"),
        concat!("reference", "/weather"),
        concat!("reference", "/diagrams"),
        concat!("ships", "-data/README"),
    ];
    let sections = method_sections();
    assert!(sections.contains(&"3.2".to_string()) && sections.contains(&"12.1".to_string()));
    let name = concat!("method", ".md");
    let mut problems = Vec::new();
    for (path, text) in repository_text_files() {
        for (n, line) in text.lines().enumerate() {
            let at = format!("{}:{}", path.display(), n + 1);
            for f in forbidden {
                if line.contains(f) {
                    problems.push(format!("{at}: cites `{f}`: {line}"));
                }
            }
            for (k, _) in line.match_indices(name) {
                let before = &line[..k];
                // A markdown link inside docs/ (`](method.md)`) is relative to docs/ itself.
                if !(before.ends_with("docs/") || before.ends_with("](")) {
                    problems.push(format!("{at}: `{name}` without `docs/`: {line}"));
                    continue;
                }
                // "docs/method.md 3.2", "docs/method.md section 5", "docs/method.md sections 4 and 5".
                let rest = line[k + name.len()..].trim_start_matches([',', ' ']);
                let rest = rest
                    .strip_prefix("sections ")
                    .or_else(|| rest.strip_prefix("section "))
                    .unwrap_or(rest);
                let number: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_digit() || *c == '.')
                    .collect();
                let number = number.trim_end_matches('.');
                if !number.is_empty() && !sections.iter().any(|s| s == number) {
                    problems.push(format!(
                        "{at}: docs/method.md has no section {number}: {line}"
                    ));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn completions_and_man_page_come_from_the_parser() {
    let dir = tempfile::tempdir().unwrap();
    for shell in ["bash", "zsh", "fish"] {
        let o = run(&["completions", shell], dir.path());
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        let text = stdout(&o);
        assert!(
            text.contains("assess") && text.contains("baseline"),
            "{shell}"
        );
    }
    let o = run(&["completions", "tcsh"], dir.path());
    assert_eq!(o.status.code(), Some(1), "an unknown shell is wrong input");
    let o = run(&["man"], dir.path());
    assert!(o.status.success());
    assert!(stdout(&o).contains(".TH capsize 1"));
}

#[test]
fn colour_blind_palette_recolours_the_basins() {
    // The same small assessment with both palettes: the basin pictures differ, the GZ picture
    // (no basin colours) does not; the colour-blind one contains Okabe & Ito's yellow
    // (240, 228, 66) for the cells safe for the real ship only, which the paper palette lacks.
    let dir = tempfile::tempdir().unwrap();
    let args = |out: &str, palette: &str| {
        let mut a = vec![
            "assess".to_string(),
            ships().join("coaster52.toml").display().to_string(),
        ];
        for x in [
            "--grid",
            "40",
            "--duration",
            "100",
            "--heights",
            "3",
            "--quiet",
            "--out",
            out,
            "--palette",
            palette,
        ] {
            a.push(x.to_string());
        }
        a
    };
    for (out, palette) in [("p", "paper"), ("c", "colourblind")] {
        let a = args(out, palette);
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = run(&refs, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let read = |p: &str| std::fs::read(dir.path().join(p)).unwrap();
    assert_ne!(read("p/basin_H3.00m.png"), read("c/basin_H3.00m.png"));
    assert_eq!(read("p/gz.png"), read("c/gz.png"));
    let has_yellow = |p: &str| {
        let decoder = png::Decoder::new(std::io::Cursor::new(read(p)));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        buf.chunks(3).any(|c| c == [240, 228, 66])
    };
    assert!(has_yellow("c/basin_H3.00m.png"));
    assert!(!has_yellow("p/basin_H3.00m.png"));
}

/// A deep box pontoon (B 12 m, L 60 m, D 11.5 m) as cross curves at draughts 5.0, 5.5 and
/// 6.0 m: KN = sin(phi) (KB + BM (1 + tan^2(phi)/2)) (wall-sided, KB = d/2, BM = B^2/(12 d)),
/// KM = KB + BM, displacement = 1.025 x 60 x 12 x d t. Heel 0 to 40 deg every 5 deg.
fn box_cross_curves(extra_hull: &str, conditions: &str) -> String {
    let heel: Vec<f64> = (0..=8).map(|k| 5.0 * k as f64).collect();
    let drafts = [5.0_f64, 5.5, 6.0];
    let rows: Vec<String> = drafts
        .iter()
        .map(|&d| {
            let (kb, bm) = (d / 2.0, 144.0 / (12.0 * d));
            let kn: Vec<String> = heel
                .iter()
                .map(|h| format!("{:.9}", wall_sided(h.to_radians(), kb, bm, 0.0)))
                .collect();
            format!("[{}]", kn.join(", "))
        })
        .collect();
    let disp: Vec<String> = drafts
        .iter()
        .map(|d| format!("{}", 1.025 * 720.0 * d))
        .collect();
    let km: Vec<String> = drafts
        .iter()
        .map(|d| format!("{}", d / 2.0 + 144.0 / (12.0 * d)))
        .collect();
    format!(
        "name = \"box\"\n[hull]\nlpp_m = 60.0\nbreadth_m = 12.0\ndepth_m = 11.5\nkg_m = 4.0\n{extra_hull}\n[cross_curves]\nheel_deg = {heel:?}\ndisplacement_t = [{}]\ndraft_m = {drafts:?}\nkm_m = [{}]\nkn_m = [{}]\n[roll]\nlinear_damping = 1.0e6\nquadratic_damping = 1.0e6\n{conditions}",
        disp.join(", "),
        km.join(", "),
        rows.join(", ")
    )
}

#[test]
fn a_cross_curve_ship_equals_the_same_ship_given_as_a_gz_table() {
    // At the middle displacement (draught 5.5 m, 4059 t), KG 4.0 m, FSM 406 t m
    // (FSM / displacement = 0.1 m): GZ = KN - (KG + 0.1) sin(phi), GM = KM - 4.1.
    let dir = tempfile::tempdir().unwrap();
    let delta = 1.025 * 720.0 * 5.5;
    let fsm = 0.1 * delta;
    let cross = dir.path().join("cross.toml");
    std::fs::write(
        &cross,
        box_cross_curves(
            &format!("displacement_t = {delta}\nfree_surface_moment_t_m = {fsm}"),
            "",
        ),
    )
    .unwrap();
    let (kb, bm) = (2.75, 144.0 / 66.0);
    let km: f64 = kb + bm;
    let heel: Vec<f64> = (0..=8).map(|k| 5.0 * k as f64).collect();
    let gz_file = |gz: &[f64], reference: Option<f64>| {
        let gz: Vec<String> = gz.iter().map(|g| format!("{g:.12}")).collect();
        format!(
            "name = \"box\"\n[hull]\nlpp_m = 60.0\nbreadth_m = 12.0\ndepth_m = 11.5\ndraft_m = 5.5\nblock_coefficient = 1.0\ndisplacement_t = {delta}\nkg_m = 4.0\ngm_m = {}\n[gz]\nheel_deg = {heel:?}\ngz_m = [{}]\n{}\n[roll]\nlinear_damping = 1.0e6\nquadratic_damping = 1.0e6\n",
            km - 4.0 - 0.1,
            gz.join(", "),
            reference.map_or(String::new(), |r| format!("reference_kg_m = {r}"))
        )
    };
    // The same lever as a KN table at reference KG = -FSM / displacement: identical numbers.
    let kn: Vec<f64> = heel
        .iter()
        .map(|h| wall_sided(h.to_radians(), kb, bm, 0.0))
        .collect();
    let as_kn = dir.path().join("kn.toml");
    std::fs::write(&as_kn, gz_file(&kn, Some(-0.1))).unwrap();
    // Written out by hand at KG + FS = 4.1 m.
    let by_hand: Vec<f64> = heel
        .iter()
        .map(|h| wall_sided(h.to_radians(), kb, bm, 4.1))
        .collect();
    let hand = dir.path().join("hand.toml");
    std::fs::write(&hand, gz_file(&by_hand, None)).unwrap();

    let c = criteria_json(dir.path(), &cross, &[]);
    let k = criteria_json(dir.path(), &as_kn, &[]);
    let h = criteria_json(dir.path(), &hand, &[]);
    for id in ["area_0_30", "area_0_40", "area_30_40", "gm", "gz_30"] {
        // Same interpolant and correction: equal to rounding of the printed table (1e-9).
        assert!((actual(&c, id) - actual(&k, id)).abs() < 1e-9, "{id}");
        // The hand-corrected table is interpolated after the correction, not before: the
        // monotone cubic is not linear, so allow 2e-4 m rad (m for GZ).
        assert!(
            (actual(&c, id) - actual(&h, id)).abs() < 2e-4,
            "{id}: {} vs {}",
            actual(&c, id),
            actual(&h, id)
        );
    }
    assert!((actual(&c, "gm") - (km - 4.1)).abs() < 1e-9);

    // Between rows KN, draught and KM are linear in displacement: at 3874.5 t (halfway between
    // the 5.0 and 5.5 m rows) KM is the mean of the two rows.
    let mid = dir.path().join("mid.toml");
    let half = 1.025 * 720.0 * 5.25;
    std::fs::write(
        &mid,
        box_cross_curves(&format!("displacement_t = {half}"), ""),
    )
    .unwrap();
    let km_mid = 0.5 * ((2.5 + 144.0 / 60.0) + km);
    let m = criteria_json(dir.path(), &mid, &[]);
    assert!((actual(&m, "gm") - (km_mid - 4.0)).abs() < 1e-9);

    // Outside the table the cross curves are not extrapolated.
    let far = dir.path().join("far.toml");
    std::fs::write(&far, box_cross_curves("displacement_t = 9000.0", "")).unwrap();
    let o = run(&["criteria", far.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("`hull.displacement_t`") && stderr(&o).contains("not extrapolated"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn loading_conditions_give_one_row_and_one_folder_each() {
    let dir = tempfile::tempdir().unwrap();
    // A booklet of three conditions on the cross-curve box: by displacement, by draught, with a
    // free-surface moment.
    let conditions = format!(
        "[[condition]]\nname = \"Light\"\ndisplacement_t = {}\nkg_m = 4.2\n[[condition]]\nname = \"Full load\"\ndraft_m = 6.0\nkg_m = 4.5\nfree_surface_moment_t_m = 443.0\n[[condition]]\nname = \"Too high\"\ndraft_m = 5.5\nkg_m = 4.85\n",
        1.025 * 720.0 * 5.0
    );
    let path = dir.path().join("booklet.toml");
    std::fs::write(&path, box_cross_curves("", &conditions)).unwrap();
    let v = {
        let o = run(&["criteria", path.to_str().unwrap(), "--json"], dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let rows = v["conditions"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    // Full load: 1.025 x 720 x 6 = 4428 t, FS = 443 / 4428 = 0.1000 m, KM(6.0) = 3 + 2 = 5.0 m,
    // GM = 5.0 - 4.5 - 0.1 = 0.4 m.
    let full = &rows[1];
    assert_eq!(full["name"], "Full load");
    assert!((full["displacement_t"].as_f64().unwrap() - 4428.0).abs() < 1e-9);
    let fs = 443.0 / 4428.0;
    assert!((full["gm_m"].as_f64().unwrap() - (5.0 - 4.5 - fs)).abs() < 1e-9);
    // KG 4.85 m at 5.5 m: GM = 4.932 - 4.85 = 0.082 m < 0.15 m fails.
    assert_eq!(rows[2]["criteria"]["all_pass"], false);
    assert_eq!(rows[0]["criteria"]["all_pass"], true);
    let text = stdout(&run(&["criteria", path.to_str().unwrap()], dir.path()));
    assert!(
        text.contains("Light") && text.contains("Full load") && text.contains("FAIL"),
        "{text}"
    );
    // One condition by name.
    let o = run(
        &[
            "criteria",
            path.to_str().unwrap(),
            "--condition",
            "Light",
            "--json",
        ],
        dir.path(),
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["conditions"].as_array().unwrap().len(), 1);
    let o = run(
        &["criteria", path.to_str().unwrap(), "--condition", "Heavy"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("\"Light\", \"Full load\", \"Too high\""),
        "{}",
        stderr(&o)
    );

    // assess: one folder per condition (coaster45 at two KGs; the box's GZ never vanishes
    // within its table, so it has no roll model).
    let coaster = std::fs::read_to_string(ships().join("coaster45.toml")).unwrap()
        + "\n[[condition]]\nname = \"Departure\"\nkg_m = 2.9\n[[condition]]\nname = \"Arrival, 10 % stores\"\nkg_m = 3.2\n";
    let two = dir.path().join("two.toml");
    std::fs::write(&two, coaster).unwrap();
    let o = run(
        &[
            "assess",
            two.to_str().unwrap(),
            "--out",
            "b",
            "--grid",
            "16",
            "--duration",
            "40",
            "--heights",
            "0,1",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for (folder, gm) in [("departure", 0.9), ("arrival__10___stores", 0.6)] {
        let summary = dir.path().join("b").join(folder).join("summary.json");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
        assert!(
            (v["ship"]["hull"]["gm_m"].as_f64().unwrap() - gm).abs() < 1e-9,
            "{folder}"
        );
        let html =
            std::fs::read_to_string(dir.path().join("b").join(folder).join("report.html")).unwrap();
        let name = v["condition"].as_str().unwrap();
        assert!(
            html.contains(&format!(
                "<td>loading condition</td><td class=\"num\">{name}</td>"
            )),
            "{folder}"
        );
    }

    // kg-limit: one search per condition and the limiting-KG curve over the cross curves.
    let o = run(
        &["kg-limit", path.to_str().unwrap(), "--out", "k", "--json"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["conditions"].as_array().unwrap().len(), 3);
    let curve = v["displacement_curve"].as_array().unwrap();
    assert_eq!(curve.len(), 3);
    // At each draught, gm limits at KM - 0.15 unless an area governs lower: the envelope never
    // exceeds KM - 0.15 m.
    for c in curve {
        let km = c["km_m"].as_f64().unwrap();
        assert!(
            c["limiting_kg_m"].as_f64().unwrap() <= km - 0.15 + 1e-3,
            "{c}"
        );
    }
    let csv = std::fs::read_to_string(dir.path().join("k/kg_limit.csv")).unwrap();
    assert!(
        csv.starts_with("displacement_t,km_m,limiting_kg_area_0_30_m"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 4);
    assert_eq!(
        png_size(&dir.path().join("k/kg_limit.png")),
        capsize::report::plot::CHART_SIZE
    );
}

/// Safe mask of `capsize basin` (1 safe, 0 capsized) on the test grid.
fn mask(ship: &Path, height: f64, which: &str, dir: &Path, args: &[&str]) -> Vec<bool> {
    let file = format!("mask_{which}_{height}.csv");
    let h = height.to_string();
    let mut a = vec![
        "basin",
        ship.to_str().unwrap(),
        "--height",
        &h,
        "--ship",
        which,
        "--out",
        &file,
    ];
    a.extend(args);
    let o = run(&a, dir);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::read_to_string(dir.join(&file))
        .unwrap()
        .split([',', '\n'])
        .filter(|c| !c.is_empty())
        .map(|c| c == "1")
        .collect()
}

#[test]
fn the_limit_search_bracket_holds_when_its_heights_are_computed_directly() {
    // docs/method.md 13: `lower_m` has mean >= 100 %, `upper_m` < 100 %, at most the tolerance
    // apart. Checked on both example coasters by computing the real ship's basin at the two
    // bracket heights and the IMO calm basin with `capsize basin`, and the mean from the masks
    // (docs/method.md section 5). The 52 m coaster at its resonant default period; the 45 m
    // coaster survives every non-breaking resonant wave (its bilge keels), so it is assessed at
    // T = 10.3 s, about 0.8 omega_n, where its limit lies below the breaking height.
    let dir = tempfile::tempdir().unwrap();
    let c45 = std::fs::read_to_string(ships().join("coaster45.toml"))
        .unwrap()
        .replace("heading_deg = 90.0", "heading_deg = 90.0\nperiod_s = 10.3");
    assert!(c45.contains("period_s = 10.3"));
    let c45_path = dir.path().join("coaster45_T10.toml");
    std::fs::write(&c45_path, c45).unwrap();
    let small = ["--grid", "30", "--duration", "200", "--quiet"];
    for (k, ship) in [ships().join("coaster52.toml"), c45_path]
        .iter()
        .enumerate()
    {
        let out = format!("o{k}");
        let mut a = vec![
            "assess",
            ship.to_str().unwrap(),
            "--out",
            &out,
            "--heights",
            "0,1,2",
        ];
        a.extend(small);
        let o = run(&a, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(&out).join("summary.json")).unwrap(),
        )
        .unwrap();
        let s = &summary["limit_search"];
        let (lo, up) = (
            s["lower_m"].as_f64().unwrap(),
            s["upper_m"].as_f64().unwrap(),
        );
        let limit = summary["limiting_wave_height_m"].as_f64().unwrap();
        assert_eq!(s["tolerance_m"].as_f64(), Some(0.01));
        assert!(lo < up && up - lo <= 0.01 + 1e-12, "{s}");
        assert!((lo..=up).contains(&limit), "{limit} outside {s}");
        assert!(up <= s["breaking_height_m"].as_f64().unwrap());
        // Printed to the first digit of its uncertainty (at most 0.01 m).
        let u = summary["limit_uncertainty_m"].as_f64().unwrap();
        let d = (-u.log10().floor()).clamp(0.0, 2.0) as usize;
        assert!(
            stdout(&o).contains(&format!("up to H = {limit:.d$} +- {u:.d$} m")),
            "{}",
            stdout(&o)
        );
        let imo = mask(ship, 0.0, "imo", dir.path(), &small);
        let imo_cells = imo.iter().filter(|&&x| x).count() as f64;
        let mean = |h: f64| {
            let real = mask(ship, h, "real", dir.path(), &small);
            let total = real.iter().filter(|&&x| x).count() as f64;
            let covered = real.iter().zip(&imo).filter(|(a, b)| **a && **b).count() as f64;
            50.0 * (total + covered) / imo_cells
        };
        let (m_lo, m_up) = (mean(lo), mean(up));
        assert!(
            m_lo >= 100.0,
            "{}: mean {m_lo} at lower_m {lo}",
            ship.display()
        );
        assert!(
            m_up < 100.0,
            "{}: mean {m_up} at upper_m {up}",
            ship.display()
        );
        // And survivability.csv holds both rows with the same means.
        let (_, rows) = read_csv(&dir.path().join(&out).join("survivability.csv"));
        for (h, m) in [(lo, m_lo), (up, m_up)] {
            let r = rows.iter().find(|r| r[0] == h).expect("bracket row");
            assert!((r[6] - m).abs() < 1e-9, "{} vs {m}", r[6]);
        }
    }
}

#[test]
fn diagram_writes_its_columns_and_the_worst_period() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(
        &[
            "diagram",
            ship.to_str().unwrap(),
            "--frequency-ratios",
            "0.8,1.0,1.2",
            // 30 x 30: on 20 x 20 the 1.0 and 1.2 limits are unresolved (3 +- 3 m) and may be
            // worse than 0.8's, so no worst period is named (session 22).
            "--grid",
            "30",
            "--duration",
            "150",
            "--height-tolerance",
            "0.1",
            "--out",
            "d",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("d/diagram.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "period_s,omega_rad_s,frequency_ratio,limiting_height_m,gim50_height_m,rest_capsize_height_m,melnikov_moment_n_m,melnikov_height_m,breaking_height_m,limit_uncertainty_m,limit_over_breaking,breaking_limited,limit_undefined_from_m,wave_slope_deg,linear_range"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    for (r, ratio) in rows.iter().zip([0.8, 1.0, 1.2]) {
        // Dead ship: omega = omega_e = ratio omega_n, T = 2 pi / omega, H_b = 2 pi g / omega^2 / 7.
        let omega: f64 = r[1].parse().unwrap();
        let period: f64 = r[0].parse().unwrap();
        assert!((omega * period - 2.0 * std::f64::consts::PI).abs() < 1e-9);
        assert!((r[2].parse::<f64>().unwrap() - ratio).abs() < 1e-9);
        let hb: f64 = r[8].parse().unwrap();
        assert!((hb - 2.0 * std::f64::consts::PI * 9.81 / (omega * omega) / 7.0).abs() < 1e-9);
        for c in [3, 4, 5, 7] {
            if !r[c].is_empty() {
                assert!(
                    r[c].parse::<f64>().unwrap() <= hb,
                    "level above breaking: {r:?}"
                );
            }
        }
        assert!(r[6].parse::<f64>().unwrap() > 0.0, "Melnikov moment: {r:?}");
        // The wave slope of the limit, k H / 2 in deg with k = omega^2 / g (docs/method.md 3.3),
        // and its linear-range flag at 10 deg; both empty without a limit.
        if r[3].is_empty() {
            assert_eq!((r[13], r[14]), ("", ""), "{r:?}");
        } else {
            let h: f64 = r[3].parse().unwrap();
            let slope = (omega * omega / 9.81 * h / 2.0).to_degrees();
            let v: f64 = r[13].parse().unwrap();
            assert!((v - slope).abs() < 1e-9 * slope, "{v} {slope}");
            assert_eq!(r[14], if slope <= 10.0 { "1" } else { "0" });
        }
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("d/summary.json")).unwrap())
            .unwrap();
    let worst = summary["worst_period_s"].as_f64().expect("a worst period");
    let smallest = summary["smallest_limiting_height_m"].as_f64().unwrap();
    // The worst period is the smallest limit over breaking (`limit_over_breaking`) among the
    // rows not breaking-limited; `smallest_limiting_height_m` is that period's limit.
    let min = rows
        .iter()
        .filter(|r| !r[3].is_empty() && r[11] == "0")
        .map(|r| {
            (
                r[10].parse::<f64>().unwrap(),
                r[0].parse::<f64>().unwrap(),
                r[3].parse::<f64>().unwrap(),
            )
        })
        .fold(
            (f64::INFINITY, 0.0, 0.0),
            |a, b| if b.0 < a.0 { b } else { a },
        );
    let min = (min.2, min.1);
    // CSV numbers carry 15 significant digits (docs/cli.md), summary.json every bit.
    assert!(
        (smallest - min.0).abs() <= 1e-14 * smallest,
        "{smallest} vs {}",
        min.0
    );
    assert!(
        (worst - min.1).abs() <= 1e-14 * worst,
        "{worst} vs {}",
        min.1
    );
    // A worst period at either end of the range is flagged (the limit may be lower beyond it),
    // one inside the range is not.
    let periods: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    let at_end = [0, periods.len() - 1]
        .iter()
        .any(|&i| (periods[i] - worst).abs() <= 1e-14 * worst);
    let verdict = summary["verdict"].as_str().unwrap();
    assert_eq!(
        verdict.contains("the limit may be lower beyond the range"),
        at_end,
        "{verdict}"
    );
    assert_eq!(
        png_size(&dir.path().join("d/diagram.png")),
        capsize::report::plot::CHART_SIZE
    );
}

#[test]
fn basin_out_dash_writes_the_grid_to_stdout() {
    // docs/cli.md: `--out -` is the single stream on stdout; the same bytes as `--out FILE`,
    // the summary line moves to stderr; with `--json` the grid is the `csv` field.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let s = ship.to_str().unwrap();
    let args = [
        "--height",
        "1",
        "--grid",
        "12",
        "--duration",
        "30",
        "--quiet",
    ];
    let with = |extra: &[&str]| {
        let mut a = vec!["basin", s];
        a.extend(args);
        a.extend(extra);
        let o = run(&a, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        o
    };
    with(&["--out", "grid.csv"]);
    let file = std::fs::read_to_string(dir.path().join("grid.csv")).unwrap();
    assert_eq!(file.lines().count(), 12, "one row per roll rate");
    let o = with(&["--out", "-"]);
    assert_eq!(stdout(&o), file);
    assert!(stderr(&o).contains("safe cells of 144"), "{}", stderr(&o));
    assert!(!dir.path().join("-").exists(), "no file named `-`");
    let o = with(&["--out", "-", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["csv"].as_str(), Some(file.as_str()));
}

/// Every number field of a CSV is already in the form `capsize::numbers::csv` writes (15
/// significant digits at most, no representation noise).
fn assert_tidy_numbers(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut numbers = 0;
    for field in text.lines().skip(1).flat_map(|l| l.split(',')) {
        if let Ok(x) = field.parse::<f64>() {
            numbers += 1;
            assert_eq!(field, capsize::numbers::csv(x), "{}", path.display());
            let digits = field.trim_start_matches(['-', '0', '.']).replace('.', "");
            assert!(digits.len() <= 15, "{field} in {}", path.display());
        }
    }
    assert!(numbers > 0, "{} has numbers", path.display());
}

#[test]
fn check_refuses_other_ships_and_sweep_tables_and_reports_pass() {
    let dir = tempfile::tempdir().unwrap();
    let c45 = ships().join("coaster45.toml");
    let small = [
        "--grid",
        "16",
        "--duration",
        "40",
        "--heights",
        "0,1",
        "--no-search",
        "--quiet",
    ];
    let mut a = vec!["assess", c45.to_str().unwrap(), "--out", "base"];
    a.extend(small);
    let o = run(&a, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let base = dir.path().join("base/survivability.csv");
    let b = base.to_str().unwrap();
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("base/summary.json")).unwrap(),
    )
    .unwrap();
    // SHA-256 of the file's bytes: 64 hex digits.
    let sha = summary["ship_sha256"].as_str().unwrap();
    assert_eq!(sha.len(), 64);
    assert!(sha.chars().all(|c| c.is_ascii_hexdigit()));
    // No Rust enum tags: the GZ input is a `source` string beside its fields, and no key
    // anywhere is a capitalised variant name.
    assert_eq!(summary["ship"]["gz"]["source"], "table");
    assert_eq!(summary["ship"]["gz"]["fit_degree"], 7);
    fn keys_lower(v: &serde_json::Value, path: &str) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    assert!(
                        !k.starts_with(|c: char| c.is_ascii_uppercase()),
                        "{path}.{k}"
                    );
                    keys_lower(x, &format!("{path}.{k}"));
                }
            }
            serde_json::Value::Array(a) => a.iter().for_each(|x| keys_lower(x, path)),
            _ => {}
        }
    }
    keys_lower(&summary, "");
    assert_tidy_numbers(&base);

    // The same ship passes, and says so in JSON.
    let o = run(
        &["check", c45.to_str().unwrap(), "--baseline", b, "--json"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["pass"], true);
    assert_eq!(v["failures"], 0);
    assert_eq!(v["ship_file_changed"], false);
    assert_eq!(v["ship"], "Coaster 45 m (illustrative GZ)");
    assert_eq!(v["program"], "capsize");
    // A doctored baseline: pass false, exit 3.
    let text = std::fs::read_to_string(&base).unwrap();
    let doctored: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i != 2 {
                return l.to_string();
            }
            let mut c: Vec<String> = l.split(',').map(str::to_string).collect();
            c[6] = (c[6].parse::<f64>().unwrap() + 5.0).to_string();
            c.join(",")
        })
        .collect();
    let dd = dir.path().join("base/doctored.csv");
    std::fs::write(&dd, doctored.join("\n") + "\n").unwrap();
    let o = run(
        &[
            "check",
            c45.to_str().unwrap(),
            "--baseline",
            dd.to_str().unwrap(),
            "--json",
            "--quiet",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["pass"], false);
    assert_eq!(v["failures"], 1, "one mean_pct value moved by 5 points");

    // Another ship: refused (exit 1) naming both ships and both files, nothing computed.
    let c52 = ships().join("coaster52.toml");
    let o = run(
        &["check", c52.to_str().unwrap(), "--baseline", b],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    for needle in [
        "\"Coaster 45 m (illustrative GZ)\"",
        "\"Coaster 52 m (Maxsurf full load)\"",
        "coaster45.toml",
        "coaster52.toml",
        sha,
    ] {
        assert!(e.contains(needle), "{needle}: {e}");
    }
    // The same ship with other bytes (a comment added) is compared and the edit is said.
    let edited = dir.path().join("coaster45.toml");
    std::fs::write(
        &edited,
        std::fs::read_to_string(&c45).unwrap() + "\n# edited\n",
    )
    .unwrap();
    let o = run(
        &["check", edited.to_str().unwrap(), "--baseline", b],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("has changed since the baseline"),
        "{}",
        stdout(&o)
    );

    // Sweep tables say what to do instead.
    let mut a = vec![
        "sweep",
        c45.to_str().unwrap(),
        "--set",
        "hull.kg_m=2.9,3.0",
        "--out",
        "sw",
    ];
    a.extend(small);
    let o = run(&a, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    for (file, kind) in [
        ("sweep.csv", "sweep.csv"),
        ("sweep_limits.csv", "sweep_limits.csv"),
    ] {
        let p = dir.path().join("sw").join(file);
        let o = run(
            &[
                "check",
                c45.to_str().unwrap(),
                "--baseline",
                p.to_str().unwrap(),
            ],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(1), "{file}");
        let e = stderr(&o);
        assert!(
            e.contains(&format!("is a sweep table (`{kind}`"))
                && e.contains("`hull.kg_m`")
                && e.contains("capsize assess SHIP --set KEY=VALUE"),
            "{e}"
        );
    }
    assert_tidy_numbers(&dir.path().join("sw/sweep.csv"));
    assert_tidy_numbers(&dir.path().join("sw/sweep_limits.csv"));
}

#[test]
fn criteria_json_says_what_made_it() {
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(&["criteria", ship.to_str().unwrap(), "--json"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["program"], "capsize");
    assert_eq!(v["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(v["ship"], "Coaster 52 m (Maxsurf full load)");
    assert!(v["ship_file"].as_str().unwrap().ends_with("coaster52.toml"));
    assert_eq!(v["results"].as_array().unwrap().len(), 6);
}

#[test]
fn coefficients_print_the_ikeda_total_beside_its_components() {
    // The total is the sum of friction, wave, eddy, bilge keel and lift (docs/method.md 3.2):
    // checked on the printed numbers, to their rounding (5 significant digits in the model
    // table, 7 at `--roll-amplitude-deg`).
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let o = run(
        &[
            "coefficients",
            ship.to_str().unwrap(),
            "--roll-amplitude-deg",
            "15",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let nums = |l: &str| -> Vec<f64> {
        l.split_whitespace()
            .filter_map(|w| w.parse::<f64>().ok())
            .collect()
    };
    let mut rows = 0;
    for line in text.lines() {
        let n = nums(line);
        let tagged =
            line.contains("(nondimensional B44^)") || line.contains("(N m s/rad)") && n.len() >= 6;
        if tagged {
            // [phi_a,] B_F, B_W, B_E, B_BK, B_L, total
            let v = &n[n.len() - 6..];
            let sum: f64 = v[..5].iter().sum();
            assert!((v[5] - sum).abs() <= 3e-4 * v[5], "{line}");
            rows += 1;
        }
    }
    assert_eq!(
        rows, 4,
        "two amplitudes, nondimensional and dimensional: {text}"
    );
    let at = text
        .split("Simplified Ikeda at phi_a = 15.000 deg")
        .nth(1)
        .expect("the table at the requested amplitude");
    let component = |name: &str| -> [f64; 2] {
        let line = at
            .lines()
            .find(|l| l.trim_start().starts_with(name) && nums(l).len() == 2)
            .unwrap_or_else(|| panic!("{name} row: {text}"));
        let n = nums(line);
        [n[0], n[1]]
    };
    let total = component("total");
    let parts = ["friction", "wave", "eddy", "bilge keel", "lift"].map(component);
    for k in 0..2 {
        let sum: f64 = parts.iter().map(|p| p[k]).sum();
        assert!(
            (total[k] - sum).abs() <= 3e-6 * total[k],
            "{total:?} vs {sum}"
        );
    }
}

#[test]
fn one_condition_commands_take_a_condition_by_name() {
    // `basin`, `coefficients`, `simulate`, `sweep` and `diagram` compute one loading condition:
    // the file's own `[hull]` by default, or the `[[condition]]` named by `--condition`. The
    // expected displacement and GM of each condition are those `criteria` reports for it (the
    // same loader, so equal to rounding).
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("box_barge.toml");
    let ship = ship.to_str().unwrap();
    let o = run(&["criteria", ship, "--json"], dir.path());
    let criteria: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let conditions = criteria["conditions"].as_array().unwrap();
    assert_eq!(conditions.len(), 3);
    for c in conditions {
        let name = c["name"].as_str().unwrap();
        let o = run(
            &["coefficients", ship, "--condition", name, "--json"],
            dir.path(),
        );
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let delta = v["model"]["displacement_kg"].as_f64().unwrap();
        let gm = v["model"]["gm_m"].as_f64().unwrap();
        let want_delta = c["displacement_t"].as_f64().unwrap() * 1000.0;
        let want_gm = c["gm_m"].as_f64().unwrap();
        assert!(
            (delta - want_delta).abs() <= 1e-9 * want_delta,
            "{name}: {delta}"
        );
        assert!(
            (gm - want_gm).abs() <= 1e-12,
            "{name}: GM {gm} vs {want_gm}"
        );
    }
    // The default output folder names the condition, so two conditions do not share one.
    let o = run(
        &[
            "diagram",
            ship,
            "--condition",
            "Full load",
            "--frequency-ratios",
            "1.0",
            "--grid",
            "8",
            "--duration",
            "40",
            "--height-tolerance",
            "0.5",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("capsize-out/box_barge-full_load-diagram");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["overrides"]["--condition"], "Full load");
    // An unknown name: exit 1, the names the file has, nothing written.
    let o = run(
        &[
            "sweep",
            ship,
            "--condition",
            "Ballast",
            "--set",
            "hull.kg_m=4,4.2",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("`--condition Ballast`") && err.contains("\"Half load\""),
        "{err}"
    );
    assert!(!dir.path().join("capsize-out/box_barge-sweep").exists());
}

/// `sweep_limits.csv` as (header, rows of fields).
fn read_fields(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("csv exists");
    let mut lines = text.lines();
    let split = |l: &str| l.split(',').map(str::to_string).collect::<Vec<_>>();
    let header = split(lines.next().expect("header"));
    (header, lines.map(split).collect())
}

#[test]
fn no_limit_above_the_breaking_height() {
    // Issue 21 item 4. The 52 m coaster in waves of T = 3.1 s (breaking height lambda/7 =
    // 9.81 * 3.1^2 / (2 pi 7) = 2.143 m), configured heights 1.5 and 3 m: mean >= 100 % at 1.5
    // m and < 100 % at 3 m. On main the bisection between the configured heights gave a limit of
    // 2.326 m, above breaking. Expected now: no limit ("none < H_b", empty column), the search's
    // lower end exactly the breaking height (evaluated there), and no added height above it.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(
        &[
            "sweep",
            ship.to_str().unwrap(),
            "--set",
            "waves.period_s=3.1",
            "--heights",
            "1.5,3",
            "--grid",
            "30",
            "--duration",
            "150",
            "--out",
            "w",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("none < H_b"), "{}", stdout(&o));
    let (h, rows) = read_fields(&dir.path().join("w/sweep_limits.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let r = &rows[0];
    let breaking: f64 = r[col("breaking_height_m")].parse().unwrap();
    let expected = 9.81 * 3.1 * 3.1 / (2.0 * std::f64::consts::PI * 7.0);
    assert!((breaking - expected).abs() < 1e-9, "{breaking}");
    assert_eq!(r[col("limiting_wave_height_m")], "", "{r:?}");
    assert_eq!(r[col("search_upper_m")], "", "{r:?}");
    assert_eq!(r[col("search_lower_m")], r[col("breaking_height_m")]);
    assert_eq!(r[col("wave_slope_deg")], "", "no limit, no slope: {r:?}");
    // The same through `assess`: no limit, the verdict says so, nothing bisected above breaking.
    let o = run(
        &[
            "assess",
            ship.to_str().unwrap(),
            "--set",
            "waves.period_s=3.1",
            "--heights",
            "1.5,3",
            "--grid",
            "30",
            "--duration",
            "150",
            "--out",
            "a",
            "--quiet",
            "--json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("a/summary.json")).unwrap())
            .unwrap();
    assert!(
        s["limiting_wave_height_m"].is_null(),
        "{}",
        s["limiting_wave_height_m"]
    );
    let added = s["limit_search"]["added_heights_m"].as_array().unwrap();
    assert!(
        added.iter().all(|v| v.as_f64().unwrap() <= breaking),
        "{added:?}"
    );
    assert!(
        s["verdict"]
            .as_str()
            .unwrap()
            .contains("survives every non-breaking"),
        "{}",
        s["verdict"]
    );
    // Issue 22 item 3: that verdict describes the model, not the ship. T = 3.1 s: k = (2 pi /
    // 3.1)^2 / g = 0.4187 rad/m, so the 10 deg slope of the linear range is reached at
    // H = 2 (10 pi / 180) / k = 0.834 m; breaking (2.14 m) is at 25.7 deg.
    let v = s["verdict"].as_str().unwrap();
    assert!(
        v.contains("this describes the model, not the ship: above H = 0.83 m the wave slope k H/2 exceeds 10 deg (breaking: 25.7 deg)"),
        "{v}"
    );
    assert!(
        s["warnings"].as_array().unwrap().iter().any(|w| w
            .as_str()
            .unwrap()
            .contains("no limit found, but above H = 0.83 m")),
        "{}",
        s["warnings"]
    );
    // Without the search the interpolated crossing between 1.5 and 3 m is above breaking too:
    // no limit either.
    let o = run(
        &[
            "assess",
            ship.to_str().unwrap(),
            "--set",
            "waves.period_s=3.1",
            "--heights",
            "1.5,3",
            "--grid",
            "30",
            "--duration",
            "150",
            "--out",
            "n",
            "--quiet",
            "--no-search",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("n/summary.json")).unwrap())
            .unwrap();
    assert!(
        s["limiting_wave_height_m"].is_null(),
        "{}",
        s["limiting_wave_height_m"]
    );
}

/// Every `survivability.csv` under `dir` (one per loading condition), sorted.
fn baselines_under(dir: &Path) -> Vec<PathBuf> {
    let top = dir.join("survivability.csv");
    if top.exists() {
        return vec![top];
    }
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path().join("survivability.csv"))
        .filter(|p| p.exists())
        .collect();
    v.sort();
    v
}

#[test]
fn assess_then_check_at_tolerance_zero_passes_on_every_ship() {
    // Issue 21 item 2, issue 23 item 7. For every ship in ships/ and two small grids, `check
    // --tolerance 0` against the survivability.csv that `assess` has just written exits 0: the
    // limit search's heights (bisection heights closer than picture names allow) are recomputed
    // as search heights, and a file with `[[condition]]` is checked at the condition its
    // baseline's summary records. Expected deviation: exactly 0 (the same inputs give the same
    // bits). The irregular-sea ship has no limit search (only its configured Hs rows, which it
    // recomputes); it runs on two heights to keep the suite fast.
    let dir = tempfile::tempdir().unwrap();
    let mut ship_files: Vec<PathBuf> = std::fs::read_dir(ships())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    ship_files.sort();
    assert!(ship_files.len() >= 5, "{ship_files:?}");
    let mut checked = 0;
    let mut with_search_rows = 0;
    for ship in &ship_files {
        let stem = ship.file_stem().unwrap().to_str().unwrap().to_string();
        let irregular = std::fs::read_to_string(ship).unwrap().contains("spectrum");
        for grid in ["12", "16"] {
            let out = format!("{stem}-{grid}");
            let mut args = vec![
                "assess",
                ship.to_str().unwrap(),
                "--grid",
                grid,
                "--duration",
                "100",
                "--out",
                &out,
                "--quiet",
            ];
            if irregular {
                args.extend(["--heights", "0,1.5"]);
            }
            let o = run(&args, dir.path());
            assert!(o.status.success(), "{stem} {grid}: {}", stderr(&o));
            let baselines = baselines_under(&dir.path().join(&out));
            assert!(!baselines.is_empty(), "{stem}");
            for b in baselines {
                let o = run(
                    &[
                        "check",
                        ship.to_str().unwrap(),
                        "--baseline",
                        b.to_str().unwrap(),
                        "--tolerance",
                        "0",
                        "--quiet",
                        "--json",
                    ],
                    dir.path(),
                );
                assert!(
                    o.status.success(),
                    "{stem} grid {grid} {}: exit {:?}\n{}\n{}",
                    b.display(),
                    o.status.code(),
                    stdout(&o),
                    stderr(&o)
                );
                let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
                let (_, rows) = read_csv(&b);
                let searched = j["search_heights_m"].as_array().unwrap().len();
                let configured = j["configured_heights_m"].as_array().unwrap().len();
                // Every row of the baseline compared, 8 columns each (lim included).
                assert_eq!(configured + searched, rows.len(), "{stem} {}", b.display());
                assert_eq!(j["deviations"].as_array().unwrap().len(), 8 * rows.len());
                assert_eq!(j["failures"], 0);
                with_search_rows += usize::from(searched > 0);
                checked += 1;
            }
        }
    }
    // 7 regular-wave ships (box_barge with 3 conditions; series60 and wigley100 from their
    // hulls; wigley100_head_seas with its restoring in waves) and the irregular one, on 2 grids.
    assert_eq!(checked, 2 * (3 + 7), "{checked}");
    assert!(with_search_rows >= 2 * 7, "{with_search_rows}");
}

#[test]
fn check_accepts_the_bisection_heights_of_the_issue_and_follows_the_condition() {
    // Issue 21 item 2 as reported: `assess ships/coaster52.toml --grid 30 --heights 0:1:0.5
    // --duration 150` bisects to 2.40625 and 2.4140625 m (which would share the picture name
    // basin_H2.41m.png as configured heights); `check` exited 1 on main. Expected: exit 0 and the
    // report names the configured and the search heights it compared.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let s = ship.to_str().unwrap();
    let o = run(
        &[
            "assess",
            s,
            "--grid",
            "30",
            "--heights",
            "0:1:0.5",
            "--duration",
            "150",
            "--out",
            "a",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(
        &["check", s, "--baseline", "a/survivability.csv", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}\n{}", stdout(&o), stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("3 configured height(s) (0.000, 0.500, 1.000 m)"),
        "{text}"
    );
    assert!(text.contains("2.406, 2.414"), "{text}");
    // Issue 23 item 7: box_barge's conditions. By default the condition recorded in the
    // baseline's summary (exit 0); `--condition` with another condition recomputes that one,
    // and its survivability differs (exit 3, deviations); `--condition` naming none is exit 1.
    let barge = ships().join("box_barge.toml");
    let b = barge.to_str().unwrap();
    let o = run(
        &[
            "assess",
            b,
            "--grid",
            "12",
            "--duration",
            "100",
            "--out",
            "bb",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let light = "bb/light/survivability.csv";
    let o = run(&["check", b, "--baseline", light, "--quiet"], dir.path());
    assert!(o.status.success(), "{}", stdout(&o));
    assert!(stdout(&o).contains("loading condition \"Light\" (from the baseline's summary.json)"));
    let o = run(
        &[
            "check",
            b,
            "--baseline",
            light,
            "--quiet",
            "--condition",
            "Light",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stdout(&o));
    let o = run(
        &[
            "check",
            b,
            "--baseline",
            light,
            "--quiet",
            "--condition",
            "Full load",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(3), "{}\n{}", stdout(&o), stderr(&o));
    let o = run(
        &[
            "check",
            b,
            "--baseline",
            light,
            "--quiet",
            "--condition",
            "nope",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
}

#[test]
fn undefined_survivability_is_never_a_verdict() {
    // Issue 23 item 2. Each trigger empties the IMO minimum ship's calm basin, so every
    // percentage is 0/0. On main `assess` said "survives (mean >= 100 %)", `sweep` "none < H_b"
    // and `diagram` "survives every non-breaking regular wave", exit 0. Expected now: exit 1, the
    // message says survivability is undefined and names the key of the cause, and nothing says
    // "survives".
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let s = ship.to_str().unwrap();
    let window = std::fs::read_to_string(&ship).unwrap().replace(
        "roll_range_rad = [-2.0, 2.0]",
        "roll_range_rad = [1.4, 2.0]",
    );
    assert!(window.contains("[1.4, 2.0]"));
    let shifted = dir.path().join("window.toml");
    std::fs::write(&shifted, window).unwrap();
    let small = ["--grid", "12", "--duration", "100", "--quiet"];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "assess",
                s,
                "--set",
                "roll.linear_damping=1e300",
                "--out",
                "a1",
            ],
            "`roll.linear_damping`",
        ),
        (
            vec![
                "assess",
                s,
                "--set",
                "roll.quadratic_damping=1e12",
                "--out",
                "a2",
            ],
            "`roll.quadratic_damping`",
        ),
        (
            vec!["assess", shifted.to_str().unwrap(), "--out", "a3"],
            "`basin.roll_range_rad`",
        ),
        (
            vec![
                "sweep",
                s,
                "--set",
                "roll.quadratic_damping=1e12",
                "--out",
                "s1",
            ],
            "`roll.quadratic_damping`",
        ),
        (
            vec![
                "diagram",
                s,
                "--set",
                "roll.linear_damping=1e300",
                "--periods",
                "5,6",
                "--out",
                "d1",
            ],
            "`roll.linear_damping`",
        ),
    ];
    for (mut args, key) in cases {
        args.extend(small);
        let o = run(&args, dir.path());
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        // Either the empty reference basin is named, or the RK4 step check refuses the damping
        // before any basin is computed; both fail closed and name the key.
        assert!(
            e.contains("survivability is undefined") || e.contains("makes RK4 unstable"),
            "{args:?}: {e}"
        );
        assert!(e.contains(key), "{args:?}: {e}");
        assert!(!stdout(&o).contains("survives"), "{args:?}: {}", stdout(&o));
    }
}

#[test]
fn the_diagram_ranks_periods_relative_to_breaking_and_marks_breaking_limited_ones() {
    // Issue 21 item 5. The 52 m coaster on a 30 x 30 grid: at T = 3.0 and 3.1 s it survives
    // every non-breaking wave (H_b = 2.01, 2.14 m), at 3.2 s its limit (about 2.24 m) lies
    // within its uncertainty (about 0.27 m) of breaking (2.28 m). On main the worst period was
    // 3.2 s, an artefact. Expected: `breaking_limited` 1, 1, 1 and 0 at 5.5 s (limit about
    // 2.4 m, a third of breaking), worst period 5.5 s; without 5.5 s every period is
    // breaking-limited and `worst_period_s` is null.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let s = ship.to_str().unwrap();
    let diagram = |periods: &str, out: &str| {
        let o = run(
            &[
                "diagram",
                s,
                "--periods",
                periods,
                "--grid",
                "30",
                "--duration",
                "150",
                "--out",
                out,
                "--quiet",
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let j: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(out).join("summary.json")).unwrap(),
        )
        .unwrap();
        (
            stdout(&o),
            read_fields(&dir.path().join(out).join("diagram.csv")),
            j,
        )
    };
    let (_, (h, rows), j) = diagram("3.0,3.1,3.2,5.5", "d1");
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let limited: Vec<&str> = rows
        .iter()
        .map(|r| r[col("breaking_limited")].as_str())
        .collect();
    assert_eq!(limited, ["1", "1", "1", "0"]);
    // The rule, from the CSV alone: limit + uncertainty >= breaking for a resolved limit
    // (uncertainty at most half the limit), or no limit.
    for r in &rows {
        let num = |c: &str| r[col(c)].parse::<f64>().ok();
        let b = num("breaking_height_m").unwrap();
        let expected = match (num("limiting_height_m"), num("limit_uncertainty_m")) {
            (Some(l), Some(u)) => l + u >= b && u <= 0.5 * l,
            (None, _) => true,
            (Some(_), None) => false,
        };
        assert_eq!(r[col("breaking_limited")] == "1", expected, "{r:?}");
        if let (Some(l), Some(ratio)) = (num("limiting_height_m"), num("limit_over_breaking")) {
            assert!((ratio - l / b).abs() < 1e-12, "{r:?}");
        }
    }
    assert_eq!(j["worst_period_s"], 5.5);
    assert_eq!(j["all_breaking_limited"], false);
    let (text, _, j) = diagram("3.0,3.1,3.2", "d2");
    assert!(j["worst_period_s"].is_null(), "{}", j["worst_period_s"]);
    assert_eq!(j["all_breaking_limited"], true);
    assert!(
        text.contains("every period computed is breaking-limited"),
        "{text}"
    );
    assert!(
        j["verdict"]
            .as_str()
            .unwrap()
            .contains("no dangerous period below breaking"),
        "{}",
        j["verdict"]
    );
}

#[test]
fn a_diagram_limit_the_grid_cannot_place_is_neither_breaking_limited_nor_ranked() {
    // Audit finding (session 22): the 52 m coaster at omega_e/omega_n = 1.2 on a 28 x 28 grid
    // has a limit of about 2.4 m with an uncertainty of about 2.4 m, half the 4.76 m breaking
    // height. Limit + uncertainty reached breaking, so the period was called breaking-limited
    // and the verdict read "no dangerous period below breaking", while a 30 x 30 grid gives
    // 2.9 +- 0.9 m, ranked. Expected: uncertainty above half the limit (the rule checked from
    // the CSV), `breaking_limited` 0, no worst period, the period in `unresolved_periods_s` and
    // named "unresolved" in the verdict, never "no dangerous period".
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(
        &[
            "diagram",
            ship.to_str().unwrap(),
            "--grid",
            "28",
            "--frequency-ratios",
            "1.2",
            "--out",
            "d",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_fields(&dir.path().join("d/diagram.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let num = |c: &str| rows[0][col(c)].parse::<f64>().unwrap();
    let (l, u, b) = (
        num("limiting_height_m"),
        num("limit_uncertainty_m"),
        num("breaking_height_m"),
    );
    assert!(
        u > 0.5 * l && l + u >= b && l < 0.6 * b,
        "{l} +- {u}, H_b {b}"
    );
    assert_eq!(rows[0][col("breaking_limited")], "0");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("d/summary.json")).unwrap())
            .unwrap();
    assert!(j["worst_period_s"].is_null());
    assert_eq!(j["all_breaking_limited"], false);
    assert_eq!(j["unresolved_periods_s"][0].as_f64(), Some(num("period_s")));
    let verdict = j["verdict"].as_str().unwrap();
    assert!(verdict.contains("unresolved"), "{verdict}");
    assert!(!verdict.contains("no dangerous period"), "{verdict}");
}

#[test]
fn no_worst_period_is_named_while_an_unresolved_one_may_be_worse() {
    // Review finding (session 22): the 52 m coaster at nine frequency ratios on a 20 x 20 grid
    // and 100 s. Dropping unresolved periods from the ranking named T = 6.16 s (3 +- 1 m, 35 % of
    // breaking) the worst period, while unresolved periods at 9.24, 7.92 and 6.93 s have
    // limits of 18 to 25 % of breaking. Expected: no worst period, because some unresolved
    // period's (limit - uncertainty) / breaking lies below the best-ranked one's limit /
    // breaking (checked from the CSV), and the table marks unresolved rows `unres`.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(
        &[
            "diagram",
            ship.to_str().unwrap(),
            "--frequency-ratios",
            "0.6,0.7,0.8,0.9,1.0,1.1,1.2,1.3,1.5",
            "--grid",
            "20",
            "--duration",
            "100",
            "--out",
            "d",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_fields(&dir.path().join("d/diagram.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let num = |r: &Vec<String>, c: &str| r[col(c)].parse::<f64>().ok();
    let (mut best_resolved, mut lowest_unresolved) = (f64::INFINITY, f64::INFINITY);
    for r in &rows {
        let (Some(l), Some(u), Some(b)) = (
            num(r, "limiting_height_m"),
            num(r, "limit_uncertainty_m"),
            num(r, "breaking_height_m"),
        ) else {
            continue;
        };
        if u > 0.5 * l {
            lowest_unresolved = lowest_unresolved.min((l - u) / b);
        } else if r[col("breaking_limited")] == "0" {
            best_resolved = best_resolved.min(l / b);
        }
    }
    assert!(
        best_resolved.is_finite() && lowest_unresolved < best_resolved,
        "{best_resolved} {lowest_unresolved}"
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("d/summary.json")).unwrap())
            .unwrap();
    assert!(j["worst_period_s"].is_null(), "{}", j["worst_period_s"]);
    let verdict = j["verdict"].as_str().unwrap();
    assert!(verdict.contains("may not be the worst"), "{verdict}");
    assert!(stdout(&o).contains(" unres "), "{}", stdout(&o));
}

#[test]
fn an_irregular_sea_rate_with_no_time_at_risk_is_undefined_not_zero() {
    // Audit finding (session 22): both upright starts capsize within the 121 s start-up
    // transient at Hs = 4.25 m (a sea that can exist: the DNV limit is 4.40 m), so the Poisson
    // rate is 0 events over 0 s. It was printed as rate 0.000 and P_c(T) 0.0000. Expected:
    // "undefined" in the table, NaN in stochastic.csv, null in summary.json, and a warning
    // naming the cause.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52_jonswap.toml");
    let o = run(
        &[
            "assess",
            ship.to_str().unwrap(),
            "--grid",
            "10",
            "--set",
            "waves.realisations=2",
            "--set",
            "waves.seed=1",
            "--heights",
            "0,4.25",
            "--out",
            "a",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_fields(&dir.path().join("a/stochastic.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    assert_eq!(rows[1][col("upright_capsized")], "2");
    assert_eq!(rows[1][col("capsize_rate_per_h")], "NaN");
    assert_eq!(rows[1][col("capsize_probability")], "NaN");
    let line = stdout(&o)
        .lines()
        .find(|l| l.trim_start().starts_with("4.250") && l.contains("2/2"))
        .map(str::to_string)
        .unwrap_or_default();
    assert!(line.contains("undefined  undefined"), "{line}");
    assert!(stderr(&o).contains("undefined (not 0)"), "{}", stderr(&o));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("a/summary.json")).unwrap())
            .unwrap();
    let text = j.to_string();
    assert!(text.contains("\"capsize_rate_per_h\":null"), "{text}");
}

#[test]
fn a_limit_on_a_flat_mean_curve_carries_its_uncertainty_and_a_warning() {
    // Issue 21 item 6. The comparison case (the IMO 3-degree minimum ship against itself) on a
    // 40 x 40 grid: mean survivability stays within 1.3 points of 100 % from 0 to 0.25 m, and
    // the limit is about 0.03 m; main printed it to 0.01 m with no word about sensitivity.
    // Expected: `limit_uncertainty_m` equal, to 1e-9 m, to an independent recomputation from
    // survivability.csv and the summary's delta (where the mean curve, followed from the limit,
    // leaves 100 +- delta; the lowest height 0 below, a linear crossing above), larger than 10
    // times the 0.01 m tolerance, hence a warning, and the verdict prints the limit to 0.1 m.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("imo3_exact.toml");
    let o = run(
        &[
            "assess",
            ship.to_str().unwrap(),
            "--grid",
            "40",
            "--duration",
            "150",
            "--out",
            "f",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("f/summary.json")).unwrap())
            .unwrap();
    let l = j["limiting_wave_height_m"].as_f64().unwrap();
    let u = j["limit_uncertainty_m"].as_f64().unwrap();
    let delta = j["limit_search"]["resolution_delta_pct"].as_f64().unwrap();
    assert_eq!(
        j["limit_search"]["limit_uncertainty_m"],
        j["limit_uncertainty_m"]
    );
    let (_, rows) = read_csv(&dir.path().join("f/survivability.csv"));
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[6])).collect();
    // Below the limit the curve stays under 100 + delta down to H = 0?
    assert!(pts.iter().filter(|p| p.0 < l).all(|p| p.1 <= 100.0 + delta));
    let low = 0.0;
    // Above: the first computed point under 100 - delta, crossed linearly from the point before
    // (or from (l, 100)).
    let i = pts
        .iter()
        .position(|p| p.0 > l && p.1 < 100.0 - delta)
        .unwrap();
    let (a, b) = if pts[i - 1].0 > l {
        (pts[i - 1], pts[i])
    } else {
        ((l, 100.0), pts[i])
    };
    let high = a.0 + (100.0 - delta - a.1) / (b.1 - a.1) * (b.0 - a.0);
    let expected = (l - low).max(high - l);
    assert!((u - expected).abs() < 1e-9, "{u} vs {expected}");
    assert!(u > 0.1, "{u}");
    let warnings = j["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("is resolved only to")),
        "{warnings:?}"
    );
    let verdict = j["verdict"].as_str().unwrap();
    assert!(
        verdict.contains(&format!("up to H = {l:.1} +- {u:.1} m")),
        "{verdict}"
    );
}

#[test]
fn a_sweep_that_changes_gm_says_the_period_follows_each_case() {
    // Issue 21 (small). coaster45.toml sets no `waves.period_s`, so each KG case meets waves of
    // its own natural roll period. Expected: the note lists one period per case, each equal to
    // 2 pi / omega_n of that case (summary.json, to 1e-9 s), and the periods differ.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let o = run(
        &[
            "sweep",
            ship.to_str().unwrap(),
            "--set",
            "hull.kg_m=2.8,3.0",
            "--grid",
            "12",
            "--duration",
            "100",
            "--out",
            "w",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("the wave period follows each case's natural roll period"),
        "{text}"
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("w/summary.json")).unwrap())
            .unwrap();
    let cases = j["cases"].as_array().unwrap();
    let periods: Vec<f64> = cases
        .iter()
        .map(|c| {
            let t = c["wave_period_s"].as_f64().unwrap();
            let tn = 2.0 * std::f64::consts::PI / c["omega_n"].as_f64().unwrap();
            assert!((t - tn).abs() < 1e-9, "{t} vs {tn}");
            assert!(
                text.contains(&format!("{} s (hull.kg_m=", (t * 1e3).round() / 1e3)),
                "{text}"
            );
            t
        })
        .collect();
    assert!((periods[0] - periods[1]).abs() > 0.1, "{periods:?}");
    // With `waves.period_s` set, no note.
    let o = run(
        &[
            "sweep",
            ship.to_str().unwrap(),
            "--set",
            "hull.kg_m=2.8,3.0",
            "--set",
            "waves.period_s=7",
            "--grid",
            "12",
            "--duration",
            "100",
            "--out",
            "w2",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !stdout(&o).contains("follows each case's natural"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn kg_limit_refuses_a_height_above_breaking() {
    // Issue 21 item 4 for `kg-limit --height`. T = 5.5 s: H_b = 9.81 * 5.5^2 / (2 pi 7) = 6.747
    // m, so H = 9 m regular waves do not exist and no limiting KG can be read from them (main
    // searched one). Expected: exit 1 naming the breaking height to 0.01 m.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(
        &[
            "kg-limit",
            ship.to_str().unwrap(),
            "--height",
            "9",
            "--set",
            "waves.period_s=5.5",
            "--grid",
            "12",
            "--duration",
            "100",
            "--quiet",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}\n{}", stdout(&o), stderr(&o));
    let hb = 9.81 * 5.5 * 5.5 / (2.0 * std::f64::consts::PI * 7.0);
    assert!(
        stderr(&o).contains(&format!("above the breaking height lambda/7 = {hb:.2} m")),
        "{}",
        stderr(&o)
    );
}

fn trawler() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/trawler36.toml")
}

#[test]
fn coefficients_report_the_damping_fit_error() {
    // Issue 22: the largest relative error of the fitted B1 + B2 + B3 against simplified Ikeda
    // over 5 deg to 0.8 phi_v, in the text and as `fit_max_error_pct` in the JSON damping
    // object. The 36 m trawler with bilge keels: measured 1.39 % (within 10 %), with B3 > 0.
    let dir = tempfile::tempdir().unwrap();
    let t = trawler();
    let o = run(&["coefficients", t.to_str().unwrap(), "--json"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let d = &v["model"]["damping"];
    let e = d["fit_max_error_pct"].as_f64().unwrap();
    assert!(e > 0.0 && e <= 10.0, "{e}");
    assert!(d["b3"]["value"].as_f64().unwrap() > 0.0);
    assert_eq!(d["fit_error"]["range_deg"][0].as_f64().unwrap(), 5.0);
    let o = run(&["coefficients", t.to_str().unwrap()], dir.path());
    let text = stdout(&o);
    assert!(text.contains("fit max error"), "{text}");
    assert!(text.contains("B3 "), "{text}");
    assert!(!stderr(&o).contains("damping fit"), "{}", stderr(&o));
    // A file that gives B1 and B2: no fit, `null`.
    let ship = ships().join("imo3_exact.toml");
    let o = run(
        &["coefficients", ship.to_str().unwrap(), "--json"],
        dir.path(),
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["model"]["damping"]["fit_max_error_pct"].is_null());
    assert_eq!(v["model"]["damping"]["b3"]["value"].as_f64().unwrap(), 0.0);
}

#[test]
fn assess_warns_of_a_damping_far_from_ikeda_in_summary_and_report() {
    // The trawler with the two-amplitude split at 5 and 10 deg: 30.9 % from Ikeda at 63.5 deg
    // (measured), above the 15 % warning: beside the verdict, in summary.json and report.html.
    let dir = tempfile::tempdir().unwrap();
    let t = trawler();
    let o = run(
        &[
            "assess",
            t.to_str().unwrap(),
            "--set",
            "roll.damping_amplitude_deg=10",
            "--grid",
            "16",
            "--duration",
            "60",
            "--heights",
            "0,0.5",
            "--no-search",
            "--out",
            "o",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let verdict = stdout(&o);
    assert!(
        verdict.lines().any(|l| l.starts_with("Survivability")
            && l.contains("damping fit:")
            && l.contains("above 15 %")),
        "{verdict}"
    );
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("o/summary.json")).unwrap()).unwrap();
    let e = v["damping_fit_max_error_pct"].as_f64().unwrap();
    assert!(e > 15.0, "{e}");
    assert_eq!(
        v["model"]["damping"]["fit_max_error_pct"].as_f64().unwrap(),
        e
    );
    assert!(
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().starts_with("damping fit"))
    );
    let html = std::fs::read_to_string(dir.path().join("o/report.html")).unwrap();
    assert!(
        html.contains("damping fit: largest error against Ikeda"),
        "report"
    );
    assert!(html.contains("above 15 %"), "report");
}

#[test]
fn the_weather_verdict_carries_its_own_warnings() {
    // coaster45 at a draught of 2.0 m has B/d = 9.0 / 2.0 = 4.5, outside the B/d < 3.5 of the
    // IS Code 2008 A 2.3.5 tables: the 2.3 line must say so beside its PASS/FAIL, as the 2.2
    // line carries the ship file's warnings.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let o = run(
        &[
            "assess",
            ship.to_str().unwrap(),
            "--grid",
            "12",
            "--duration",
            "60",
            "--no-search",
            "--set",
            "hull.draft_m=2.0",
            "--out",
            "o",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let line = out
        .lines()
        .find(|l| l.starts_with("IMO 2008 IS Code Part A 2.3"))
        .expect("a 2.3 line");
    assert!(
        line.contains("with 1 warning: weather: B/d = 4.500"),
        "{line}"
    );
}

#[test]
fn coefficients_prints_the_restoring_in_waves_of_head_seas() {
    // ships/wigley100_head_seas.toml: the `[gz_in_waves]` table of the 100 m wave 4 m high.
    // At H = 4 m the table's GM (calm 0.6136 m plus the fitted slope of the change) spans
    // 0.5987 .. 0.7420 m (measured; the hull itself gives 0.626 .. 0.745 m: the free slope of
    // the table fit, over the heels up to the IMO minimum ship's phi_v of 69.6 deg, is less
    // exact), so h = 0.1168 (to 1e-3), above 4 zeta = 0.010.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("wigley100_head_seas.toml");
    let o = run(
        &["coefficients", ship.to_str().unwrap(), "--json"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let r = &v["restoring_in_waves"];
    assert_eq!(r["wave_height_m"].as_f64().unwrap(), 4.0);
    // The table's lever a + b cos(theta) is sampled at 4 phases (roll::wave_gz::TABLE_SAMPLES),
    // and GM min and max are taken over those.
    assert_eq!(r["phase_samples"], 4);
    assert!(r["samples"].as_str().unwrap().starts_with("the 4 phases"));
    let h = r["gm_variation_ratio"].as_f64().unwrap();
    assert!((h - 0.1168).abs() < 1e-3, "{h}");
    assert_eq!(r["mathieu"]["above_threshold"], true);
    assert!(r["note"].as_str().unwrap().contains("MSC.1/Circ.1627"));
    assert_eq!(v["model"]["wave_restoring"]["source"], "gz_in_waves");
    let t = run(&["coefficients", ship.to_str().unwrap()], dir.path());
    let s = stdout(&t);
    assert!(s.contains("Restoring in waves at H = 4.000 m"), "{s}");
    assert!(s.contains("omega_e / omega_n = 1.5360"), "{s}");
    // Another wave period: the table describes another wave, exit 1 naming both lengths.
    let e = run(
        &[
            "coefficients",
            ship.to_str().unwrap(),
            "--set",
            "waves.period_s=9",
        ],
        dir.path(),
    );
    assert_eq!(e.status.code(), Some(1));
    let msg = stderr(&e);
    assert!(
        msg.contains("`gz_in_waves.wave_length_m` = 100 m") && msg.contains("126.466 m"),
        "{msg}"
    );
}
