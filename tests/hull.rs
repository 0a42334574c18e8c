//! End-to-end tests of a ship given by its hull (`[geometry]`, issue 24): `hydrostatics` against
//! the Wigley closed forms, `gz` and the criteria of a box given as offsets against the exact box
//! cross curves of ships/box_barge.toml, `assess` of a geometry-only file, and the errors of bad
//! tables (exit 1, the key, row and value named, nothing written).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn ships() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ships")
}

fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_capsize"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("json on stdout")
}

fn list(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", s.join(", "))
}

/// A `[geometry]` table (full precision) with heels 0 to 90 every 5 deg.
fn geometry(xs: &[f64], zs: &[f64], hb: &[Vec<f64>], fit_degree: usize) -> String {
    let rows: Vec<String> = hb.iter().map(|r| format!("    {},", list(r))).collect();
    let heels: Vec<f64> = (0..=18).map(|k| 5.0 * k as f64).collect();
    format!(
        "[geometry]\nstations_m = {}\nwaterlines_m = {}\nheel_deg = {}\nfit_degree = {fit_degree}\nhalf_breadths_m = [\n{}\n]\n",
        list(xs),
        list(zs),
        list(&heels),
        rows.join("\n")
    )
}

/// The Wigley hull L x B x T on n stations and n waterlines from the keel to the waterline.
fn wigley(l: f64, b: f64, t: f64, n: usize) -> String {
    let xs: Vec<f64> = (0..n).map(|i| l * i as f64 / (n - 1) as f64).collect();
    let zs: Vec<f64> = (0..n).map(|j| t * j as f64 / (n - 1) as f64).collect();
    let hb: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let xi = (2 * i) as f64 / (n - 1) as f64 - 1.0;
            zs.iter()
                .map(|&z| {
                    let zeta = (t - z) / t;
                    0.5 * b * (1.0 - xi * xi) * (1.0 - zeta * zeta)
                })
                .collect()
        })
        .collect();
    format!(
        "name = \"Wigley {n} x {n}\"\n[hull]\nlpp_m = {l:?}\nbreadth_m = {b:?}\ndepth_m = {t:?}\ndraft_m = {t:?}\nkg_m = 3.0\n[roll]\nradius_of_gyration_m = 4.0\nlinear_damping = 1.0e6\nquadratic_damping = 1.0e6\n{}",
        geometry(&xs, &zs, &hb, 5)
    )
}

#[test]
fn hydrostatics_of_a_wigley_hull_are_the_closed_forms_and_quick() {
    // Closed forms (docs/hull.md; Wigley's analytic form): V = 4 L B T / 9, KB = 5 T / 8 above
    // the keel, BM = 3 B^2 / (35 T). The 41 x 41 table integrates them with the trapezoidal
    // rule in both directions: V is low by (h_z^2 + h_xi^2) / 4 = (1/40^2 + 1/20^2) / 4 =
    // 7.8e-4 relative, KB by 1e-4, BM high by the same 7.8e-4 (I_T is exact to 1e-6):
    // tolerance 1e-3 relative for each.
    let dir = tempfile::tempdir().unwrap();
    let (l, b, t) = (100.0, 10.0, 6.25);
    let file = dir.path().join("wigley41.toml");
    std::fs::write(&file, wigley(l, b, t, 41)).unwrap();
    let start = std::time::Instant::now();
    let o = run(
        &[
            "hydrostatics",
            file.to_str().unwrap(),
            "--drafts",
            "6.25",
            "--json",
            "--out",
            "out",
        ],
        dir.path(),
    );
    let elapsed = start.elapsed().as_secs_f64();
    let rows = json(&o);
    let r = &rows[0];
    let v = 4.0 * l * b * t / 9.0;
    let close = |got: f64, want: f64, what: &str| {
        assert!(
            (got - want).abs() <= 1e-3 * want,
            "{what}: {got} against {want}"
        );
    };
    close(r["volume_m3"].as_f64().unwrap(), v, "volume");
    close(
        r["displacement_t"].as_f64().unwrap(),
        1.025 * v,
        "displacement",
    );
    close(r["kb_m"].as_f64().unwrap(), 5.0 * t / 8.0, "KB");
    close(r["bm_m"].as_f64().unwrap(), 3.0 * b * b / (35.0 * t), "BM");
    // LCB and LCF amidships by symmetry (to rounding); A_w = 2 L B / 3 (trapezoid: 6.25e-4).
    assert!((r["lcb_m"].as_f64().unwrap() - 50.0).abs() < 1e-9);
    assert!((r["lcf_m"].as_f64().unwrap() - 50.0).abs() < 1e-9);
    close(
        r["waterplane_area_m2"].as_f64().unwrap(),
        2.0 * l * b / 3.0,
        "A_w",
    );
    // TPC = rho A_w / 100 in t/cm.
    close(
        r["tpc_t_cm"].as_f64().unwrap(),
        1.025 * r["waterplane_area_m2"].as_f64().unwrap() / 100.0,
        "TPC",
    );
    for f in ["hydrostatics.csv", "hydrostatics.png"] {
        assert!(dir.path().join("out").join(f).is_file(), "{f}");
    }
    // The whole run (load with the cross curves, 1 draught, the picture): measured about
    // 0.05 s; the issue asks for well under a second.
    assert!(elapsed < 1.0, "41 x 41 hydrostatics took {elapsed} s");

    // The default: 20 draughts, one CSV row each.
    let o = run(
        &["hydrostatics", file.to_str().unwrap(), "--out", "all"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("all/hydrostatics.csv")).unwrap();
    assert!(csv.starts_with("draft_m,displacement_t,volume_m3,kb_m,bm_m,km_m,lcb_m,lcf_m,waterplane_area_m2,tpc_t_cm,mct_t_m_cm"));
    assert_eq!(csv.lines().count(), 21);
}

#[test]
fn the_series_60_hull_reproduces_its_published_block_coefficient_and_lcb() {
    // ships/series60.toml: the Series 60 parent CB 0.60 (Todd 1963, DTMB Report 1712, Table 3)
    // at Lpp 121.92 m, B 16.256 m, T 6.5024 m. Published: CB 0.600, LCB 1.5 % Lpp aft of
    // amidships. The offsets are tabulated at 0, 0.075, 0.25, 0.5, 0.75 and 1.0 T only, and the
    // hull is straight between waterlines and between stations (docs/hull.md 2): the chords cut
    // the convex bilge and ends, so the computed volume is below the fair form's. The midship
    // section alone integrates to 0.9692 against the published CM 0.977 (-0.8 %) and the ends
    // lose 0.3 % (CP 0.6122 against 0.614): CB 0.5934, -1.1 %. Tolerance: CB below 0.600 and
    // within 1.5 % of it (a station read from the wrong column or a row dropped moves it by
    // more). LCB: computed 1.556 % aft (the source's own sectional-area column gives 1.48 %);
    // within 0.15 % Lpp of 1.5 % aft, which a table run the wrong way (1.5 % forward) or a
    // shifted station fails by far. Displacement = rho CB Lpp B T with rho 1.025.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("series60.toml");
    let rows = json(&run(
        &[
            "hydrostatics",
            ship.to_str().unwrap(),
            "--drafts",
            "6.5024",
            "--json",
            "--out",
            "h",
        ],
        dir.path(),
    ));
    let r = &rows[0];
    let (l, b, t) = (121.92, 16.256, 6.5024);
    let cb = r["block_coefficient"].as_f64().unwrap();
    assert!(
        cb < 0.600 && cb > 0.600 * (1.0 - 0.015),
        "CB {cb} against 0.600"
    );
    let lcb_aft_pct = (l / 2.0 - r["lcb_m"].as_f64().unwrap()) / l * 100.0;
    assert!(
        (lcb_aft_pct - 1.5).abs() < 0.15,
        "LCB {lcb_aft_pct} % Lpp aft against 1.5 %"
    );
    let displacement = r["displacement_t"].as_f64().unwrap();
    assert!(
        (displacement - 1.025 * cb * l * b * t).abs() < 1e-6 * displacement,
        "displacement {displacement} t against rho CB L B T"
    );
}

#[test]
fn gz_fit_messages_of_a_geometry_ship_name_its_geometry_keys() {
    // A `[geometry]` file has no `gz.fit_degree`, `gz.heel_deg` or `gz.gz_m`: its GZ table is
    // computed at `geometry.heel_deg` and fitted to `geometry.fit_degree`, and the warnings and
    // errors of the fit name those. ships/series60.toml with heels 0 to 70 every 10 deg: degree
    // 5 misses the areas (warnings), degree 7 never vanishes (error), degree 9 vanishes just
    // past 70 deg (warning: extrapolated).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(ships().join("series60.toml")).unwrap();
    let heels = text.lines().find(|l| l.starts_with("heel_deg = ")).unwrap();
    let text = text.replace(
        heels,
        "heel_deg = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0]",
    );
    let file = dir.path().join("s70.toml");
    for (degree, ok, fragment) in [
        (5, true, "consider another `geometry.fit_degree`"),
        (
            7,
            false,
            "extend `geometry.heel_deg` up to the angle where GZ vanishes",
        ),
        (9, true, "extend `geometry.heel_deg` to where GZ vanishes"),
    ] {
        let t = text.replace("fit_degree = 11", &format!("fit_degree = {degree}"));
        std::fs::write(&file, t).unwrap();
        let o = run(&["coefficients", file.to_str().unwrap()], dir.path());
        let err = stderr(&o);
        assert_eq!(o.status.success(), ok, "degree {degree}: {err}");
        assert!(err.contains(fragment), "degree {degree}: {err}");
        assert!(!err.contains("`gz."), "degree {degree}: {err}");
    }
}

#[test]
fn a_small_computed_gm_is_not_called_a_gm_of_another_condition() {
    // ships/series60.toml at KG 6.6 m: GM = KM - KG = 0.008 m from the hull, and the hull's
    // GZ / sin(phi) at 5 deg is 0.011 m (the curve's own rise, BM tan^2(phi) / 2, dominates a
    // GM this small). Both come from the same offsets: no plausibility warning that the GM
    // belongs to another loading condition or that `gz.reference_kg_m` should say which.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("series60.toml");
    let o = run(
        &["criteria", ship.to_str().unwrap(), "--set", "hull.kg_m=6.6"],
        dir.path(),
    );
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("another loading condition"), "{err}");
    assert!(!err.contains("gz.reference_kg_m"), "{err}");
}

/// ships/box_barge.toml as an offsets table: a box 60 x 12 x 7 m (two stations, two
/// waterlines), its own condition d = 4 m, KG = 4 m, the same roll, waves and basin.
fn box_geometry() -> String {
    let text = std::fs::read_to_string(ships().join("box_barge.toml")).unwrap();
    let roll = &text[text.find("[roll]").unwrap()..];
    format!(
        "name = \"Box barge 60 x 12 x 7 m\"\n[hull]\nlpp_m = 60.0\nbreadth_m = 12.0\ndepth_m = 7.0\nmidship_coefficient = 0.99\ndraft_m = 4.0\nkg_m = 4.0\n{}\n{roll}",
        geometry(
            &[0.0, 60.0],
            &[0.0, 7.0],
            &[vec![6.0, 6.0], vec![6.0, 6.0]],
            9
        )
    )
}

#[test]
fn a_box_given_as_offsets_matches_the_box_barge_cross_curves() {
    // ships/box_barge.toml tabulates the exact box KN to 4 decimals (its header), so the two
    // files agree to the rounding: GZ within 1e-4 m at every tabulated heel, GM within 1e-4 m
    // (the file's KM 5.0000 against B^2 / (12 d) + d / 2 = 5 exactly), and every IS Code 2.2
    // value within 2e-4 relative (measured: GZ 4.6e-5 m, criteria 7e-5; the rounding to 5e-5 m).
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("box_geometry.toml");
    std::fs::write(&file, box_geometry()).unwrap();
    let barge = ships().join("box_barge.toml");
    let a = json(&run(&["gz", file.to_str().unwrap(), "--json"], dir.path()));
    let b = json(&run(
        &[
            "gz",
            barge.to_str().unwrap(),
            "--json",
            "--condition",
            "Half load",
            "--set",
            "hull.free_surface_moment_t_m=0",
        ],
        dir.path(),
    ));
    assert!(
        (a["gm_m"].as_f64().unwrap() - 1.0).abs() < 1e-12,
        "{}",
        a["gm_m"]
    );
    assert!((a["gm_m"].as_f64().unwrap() - b["gm_m"].as_f64().unwrap()).abs() < 1e-4);
    let (ra, rb) = (a["rows"].as_array().unwrap(), b["rows"].as_array().unwrap());
    assert_eq!(ra.len(), 19);
    assert_eq!(ra.len(), rb.len());
    for (x, y) in ra.iter().zip(rb) {
        assert_eq!(x["heel_deg"], y["heel_deg"]);
        let (gx, gy) = (x["gz_m"].as_f64().unwrap(), y["gz_m"].as_f64().unwrap());
        assert!(
            (gx - gy).abs() < 1e-4,
            "heel {}: {gx} against {gy}",
            x["heel_deg"]
        );
    }
    let ca = json(&run(
        &["criteria", file.to_str().unwrap(), "--json"],
        dir.path(),
    ));
    let cb = json(&run(
        &[
            "criteria",
            barge.to_str().unwrap(),
            "--json",
            "--condition",
            "Half load",
            "--set",
            "hull.free_surface_moment_t_m=0",
        ],
        dir.path(),
    ));
    let results = |v: &serde_json::Value| -> Vec<(String, f64)> {
        // A file with `[[condition]]`s reports per condition.
        let v = v.get("conditions").map_or(v, |c| &c[0]["criteria"]);
        v["results"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|r| Some((r["id"].as_str()?.to_string(), r["actual"].as_f64()?)))
            .collect()
    };
    let (xa, xb) = (results(&ca), results(&cb));
    assert!(xa.len() >= 6, "{xa:?}");
    assert_eq!(xa.len(), xb.len());
    for ((ia, va), (ib, vb)) in xa.iter().zip(&xb) {
        assert_eq!(ia, ib);
        assert!(
            (va - vb).abs() <= 1e-3 * vb.abs().max(1e-3),
            "{ia}: {va} against {vb}"
        );
    }
}

#[test]
fn a_geometry_only_ship_assesses_end_to_end() {
    // ships/wigley100.toml has no `[gz]`, no CB, no displacement and no GM: all from the hull.
    // GM = KM - KG with KM from `hydrostatics` at the file's draught 6 m (to the CSV's 4
    // decimals); survivability 100 % in calm water (H = 0: real ship and IMO ship keep their
    // own basins, docs/method.md 5, the total is the ratio, so only covered_pct is fixed): the
    // run must write every row.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("wigley100.toml");
    let o = run(
        &[
            "assess",
            ship.to_str().unwrap(),
            "--grid",
            "16",
            "--duration",
            "40",
            "--heights",
            "0,1",
            "--no-search",
            "--quiet",
            "--out",
            "a",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("a/survivability.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("a/summary.json")).unwrap()).unwrap();
    let text = summary.to_string();
    assert!(
        text.contains("\"geometry\""),
        "the summary records the geometry"
    );
    // The report says where KN, KM and GZ come from: the offsets table, not "cross curves"
    // (which the file does not have).
    let html = std::fs::read_to_string(dir.path().join("a/report.html")).unwrap();
    for said in [
        "with KN computed from the offsets table ([geometry]) at the displacement",
        "m computed from the offsets table ([geometry])",
        "KN computed from the offsets table ([geometry]) at 15 heels, fitted by an odd polynomial of degree 9 (geometry.fit_degree)",
        "GZ, KN computed from the offsets table ([geometry]) at this displacement (m)",
    ] {
        assert!(html.contains(said), "report.html lacks {said:?}");
    }
    assert!(
        !html.contains("cross curves"),
        "report.html names cross curves"
    );
    let h = json(&run(
        &[
            "hydrostatics",
            ship.to_str().unwrap(),
            "--drafts",
            "6",
            "--json",
            "--out",
            "h",
        ],
        dir.path(),
    ));
    let km = h[0]["km_m"].as_f64().unwrap();
    let c = json(&run(
        &["criteria", ship.to_str().unwrap(), "--json"],
        dir.path(),
    ));
    let gm = c["results"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "gm")
        .and_then(|r| r["actual"].as_f64())
        .unwrap();
    assert!(
        (gm - (km - 5.2)).abs() < 1e-9,
        "GM {gm} against KM {km} - KG 5.2"
    );
    // kg-limit draws a curve over the computed cross curves' displacements.
    let o = run(
        &["kg-limit", ship.to_str().unwrap(), "--out", "k", "--quiet"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let curve = std::fs::read_to_string(dir.path().join("k/kg_limit.csv")).unwrap();
    assert!(curve.lines().count() >= 9, "{curve}");
}

#[test]
fn gz_and_coefficients_print_gm_in_waves_over_the_same_crest_positions() {
    // The Series 60 hull in head seas of T = 8.838 s, H = 6 m (the README's case). `coefficients`
    // prints GM in waves from the roll model's own samples (16 crest positions, the lever the
    // basins use); `gz` took 24 positions and printed a larger maximum (1.5457 m on the 121.92 m
    // wave, against 1.5022 m). Now it samples the same 16 positions (starting from amidships, in the
    // other order in head seas), so both print the same extremes, to the rounding of the crest
    // positions (1e-9 m; the unit test of roll::wave_gz compares the samples themselves).
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("series60.toml");
    let c = json(&run(
        &[
            "coefficients",
            ship.to_str().unwrap(),
            "--set",
            "waves.heading_deg=180",
            "--set",
            "hull.speed_kn=11.15",
            "--set",
            "waves.period_s=8.838",
            "--json",
        ],
        dir.path(),
    ));
    let r = &c["restoring_in_waves"];
    assert_eq!(r["phase_samples"], 16);
    assert_eq!(c["model"]["wave_restoring"]["phase_samples"], 16);
    assert_eq!(r["wave_height_m"].as_f64().unwrap(), 6.0);
    let (lo, hi) = (
        r["gm_min_m"].as_f64().unwrap(),
        r["gm_max_m"].as_f64().unwrap(),
    );
    // Measured, as the README prints them (0.8722 and 1.5022 m).
    assert!(
        (lo - 0.8722).abs() < 5e-5 && (hi - 1.5022).abs() < 5e-5,
        "{lo} {hi}"
    );
    let length = c["model"]["wave_restoring"]["wave_length_along_ship_m"]
        .as_f64()
        .unwrap();
    let g = json(&run(
        &[
            "gz",
            ship.to_str().unwrap(),
            "--wave-length",
            &format!("{length:?}"),
            "--wave-height",
            "6",
            "--set",
            "hull.speed_kn=11.15",
            "--heels",
            "0:40:20",
            "--json",
            "--out",
            "g",
        ],
        dir.path(),
    ));
    let w = &g["wave"];
    assert_eq!(w["crest_positions_m"].as_array().unwrap().len(), 16);
    assert!((w["gm_min_m"].as_f64().unwrap() - lo).abs() < 1e-9, "{w}");
    assert!((w["gm_max_m"].as_f64().unwrap() - hi).abs() < 1e-9, "{w}");
    let mean = |m: &serde_json::Value| m["mathieu"]["gm_mean_m"].as_f64().unwrap();
    assert!((mean(w) - mean(r)).abs() < 1e-9, "{} {}", mean(w), mean(r));
    let text = String::from_utf8_lossy(
        &run(
            &[
                "gz",
                ship.to_str().unwrap(),
                "--wave-length",
                &format!("{length:?}"),
                "--wave-height",
                "6",
                "--heels",
                "0:40:20",
                "--out",
                "g",
            ],
            dir.path(),
        )
        .stdout,
    )
    .into_owned();
    assert!(
        text.contains("16 crest positions over one wave length, those the roll equation's lever in waves is sampled at"),
        "{text}"
    );
}

#[test]
fn gz_on_a_wave_needs_geometry_and_reports_gm_in_waves() {
    // A wave as long as the Wigley hull, 5 m high. Where the crest is decides GM (measured:
    // 0.569 m to 0.816 m with the crest amidships, calm 0.614 m); the calm GM lies within the
    // range over the 16 crest positions (the mean surface is a crest position's average), and
    // h = (max - min) / (2 GM) is what the JSON says, to rounding (1e-12).
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("wigley100.toml");
    let v = json(&run(
        &[
            "gz",
            ship.to_str().unwrap(),
            "--wave-length",
            "100",
            "--wave-height",
            "5",
            "--heels",
            "0:40:10",
            "--json",
        ],
        dir.path(),
    ));
    let w = &v["wave"];
    let (lo, hi, calm) = (
        w["gm_min_m"].as_f64().unwrap(),
        w["gm_max_m"].as_f64().unwrap(),
        v["gm_m"].as_f64().unwrap(),
    );
    assert!(lo < calm && calm < hi, "{lo} {calm} {hi}");
    let h = w["gm_variation_ratio"].as_f64().unwrap();
    assert!((h - (hi - lo) / (2.0 * calm)).abs() < 1e-12);
    assert!(w["mathieu"]["threshold_h"].as_f64().unwrap() > 0.0);
    assert!(w["note"].as_str().unwrap().contains("not included"));
    assert_eq!(v["rows"].as_array().unwrap().len(), 5);
    // A table has no hull to put on a wave: a clear error, exit 1.
    let o = run(
        &[
            "gz",
            ships().join("coaster45.toml").to_str().unwrap(),
            "--wave-length",
            "45",
            "--wave-height",
            "2",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("needs the hull as `[geometry]`"),
        "{}",
        stderr(&o)
    );
}

/// Replace `from` by `to` in the Wigley 5 x 5 file, run `hydrostatics` into `out`: exit 1, every
/// fragment in the message, nothing written.
fn refused(from: &str, to: &str, fragments: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let text = wigley(100.0, 10.0, 6.25, 5);
    assert!(text.contains(from), "{from} not in the file");
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, text.replacen(from, to, 1)).unwrap();
    let o = run(
        &["hydrostatics", file.to_str().unwrap(), "--out", "out"],
        dir.path(),
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    for f in fragments {
        assert!(e.contains(f), "`{f}` not in: {e}");
    }
    assert!(!dir.path().join("out").exists(), "nothing may be written");
}

#[test]
fn bad_tables_are_refused_naming_key_row_and_value() {
    // Wigley 5 x 5: stations 0, 25, 50, 75, 100; waterlines 0, 1.5625, ...; row 1 (x = 25) is
    // [0.0, 1.640625, 2.8125, 3.515625, 3.75] (B/2 (1 - 0.25) (1 - zeta^2)).
    refused(
        "stations_m = [0.0, 25.0, 50.0",
        "stations_m = [0.0, 25.0, 20.0",
        &[
            "`geometry.stations_m`",
            "strictly increasing",
            "20",
            "index 2",
            "after 25",
        ],
    );
    refused(
        "[0.0, 1.640625, 2.8125, 3.515625, 3.75]",
        "[0.0, 1.640625, 2.8125, 3.515625]",
        &[
            "`geometry.half_breadths_m[1]`",
            "x = 25 m",
            "one value per waterline",
            "(5)",
            "found 4",
        ],
    );
    refused(
        "[0.0, 1.640625, 2.8125, 3.515625, 3.75]",
        "[0.0, 1.640625, -2.8125, 3.515625, 3.75]",
        &[
            "`geometry.half_breadths_m[1][2]`",
            "-2.8125",
            "zero or positive",
        ],
    );
    // V = 4 L B T / 9 = 1736 m^3 on this table (less by the trapezoids); 5000 t cannot float.
    refused(
        "draft_m = 6.25\n",
        "displacement_t = 5000.0\n",
        &["`hull.displacement_t`", "5000", "cannot float"],
    );
}

#[test]
fn gz_beyond_the_fit_s_vanishing_angle_is_a_dash_not_nan() {
    // wigley100's degree-9 fit vanishes below 55 deg while the hull's GZ goes on to 70 deg: the
    // fit column printed NaN there (text and gz.csv). Expected: "-" in the table with its
    // legend, an empty field in the CSV, null in JSON; no "-0.0000" at 0 deg.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("wigley100.toml");
    let o = run(&["gz", ship.to_str().unwrap(), "--out", "g"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("NaN") && !text.contains("-0.0000"), "{text}");
    assert!(
        text.contains("-: beyond its vanishing angle phi_v"),
        "{text}"
    );
    let csv = std::fs::read_to_string(dir.path().join("g/gz.csv")).unwrap();
    assert!(!csv.contains("NaN"), "{csv}");
    let last = csv.lines().last().unwrap();
    assert!(last.starts_with("70,") && last.ends_with(','), "{last}");
    let v = json(&run(&["gz", ship.to_str().unwrap(), "--json"], dir.path()));
    let rows = v["rows"].as_array().unwrap();
    assert!(rows.last().unwrap()["gz_fit_m"].is_null(), "{v}");
}
