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
    assert_eq!(rows.len(), 4);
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
    for f in ["gz.png", "survivability.png"] {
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
    // URI (4 basins + gz + survivability = 6), no external resource, every criterion id, the
    // survivability verdict as printed in summary.json, the print CSS.
    let html = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), 6);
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
    // No temporary or lock files are left behind.
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left over: {name}");
    }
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
            assert_eq!(v["results"].as_array().unwrap().len(), 6);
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
        "bilge_keel.breadth_ratio,limiting_wave_height_m,zero_survivability_height_m,criteria_pass"
    );
    assert_eq!(lines.len(), 3, "one row per case: {limits}");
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
    assert!(csv.lines().nth(1).unwrap().contains("NaN"), "{csv}");
    assert_eq!(
        png_size(&dir.path().join("w/sweep.png")),
        capsize::report::plot::CHART_SIZE
    );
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
