//! Verdicts a naval architect can sign: every command that states whether a loading condition
//! meets the criteria states the same, conditions or not; impossible inputs give no PASS and no
//! limit without `--allow-implausible`; the capsize angle rule is stated and applied.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_capsize"))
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

fn ships() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ships")
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("JSON ({e}): {}\n{}", stdout(o), stderr(o)))
}

/// ships/coaster45.toml with 420 m^2 of windage (2.36 times its own) and two loading conditions:
/// at KG 2.8 m it meets 2.3 (b/a = 1.49), at KG 3.1 m it fails it (b/a = 0.70), and both meet 2.2
/// (the file's 2.2 limit is KG 3.31 m, `gz_30`). The same windage without conditions, at the
/// file's KG 2.9 m, is also written, to compare the two code paths.
fn windy_files(dir: &Path) -> (PathBuf, PathBuf) {
    let text = std::fs::read_to_string(ships().join("coaster45.toml"))
        .unwrap()
        .replace("lateral_area_m2 = 178.0", "lateral_area_m2 = 420.0");
    let plain = dir.join("windy.toml");
    std::fs::write(&plain, &text).unwrap();
    let listed = dir.join("windy_conditions.toml");
    std::fs::write(
        &listed,
        format!(
            "{text}\n[[condition]]\nname = \"Ballast\"\nkg_m = 2.8\n\n[[condition]]\nname = \"Loaded\"\nkg_m = 3.1\n"
        ),
    )
    .unwrap();
    (plain, listed)
}

#[test]
fn criteria_assess_and_kg_limit_agree_on_every_condition_weather_included() {
    let dir = tempfile::tempdir().unwrap();
    let (plain, listed) = windy_files(dir.path());
    let listed_s = listed.to_str().unwrap();

    // `criteria --json`: per condition, 2.2 and the weather criterion.
    let c = json(&run(&["criteria", listed_s, "--json"], dir.path()));
    let rows = c["conditions"].as_array().expect("conditions");
    assert_eq!(rows.len(), 2);
    let verdict = |r: &serde_json::Value| {
        (
            r["name"].as_str().unwrap().to_string(),
            r["criteria"]["all_pass"].as_bool().unwrap(),
            r["weather"]["all_pass"]
                .as_bool()
                .expect("weather per condition"),
        )
    };
    let from_criteria: Vec<_> = rows.iter().map(verdict).collect();
    assert_eq!(
        from_criteria,
        vec![
            ("Ballast".to_string(), true, true),
            ("Loaded".to_string(), true, false)
        ]
    );
    // b/a by the independent route of the file without conditions at the same KG (`--set`).
    let loaded = json(&run(
        &[
            "criteria",
            plain.to_str().unwrap(),
            "--json",
            "--set",
            "hull.kg_m=3.1",
        ],
        dir.path(),
    ));
    let ba = |v: &serde_json::Value| v["ratio_b_a"].as_f64().unwrap();
    assert_eq!(ba(&loaded["weather"]), ba(&rows[1]["weather"]));

    // The text names the 2.3 verdict per condition.
    let o = run(&["criteria", listed_s], dir.path());
    let text = stdout(&o);
    assert!(text.contains("2.3 severe wind"), "{text}");
    let line = text
        .lines()
        .find(|l| l.starts_with("Loaded") && l.contains("weather_area_b_a"))
        .unwrap_or_else(|| panic!("a weather row for Loaded: {text}"));
    assert!(line.contains("FAIL"), "{line}");

    // --fail-on-criteria counts the failing condition (exit 4), with and without --condition.
    let o = run(&["criteria", listed_s, "--fail-on-criteria"], dir.path());
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("condition \"Loaded\""),
        "{}",
        stderr(&o)
    );
    let o = run(
        &[
            "criteria",
            listed_s,
            "--condition",
            "Loaded",
            "--fail-on-criteria",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let o = run(
        &[
            "criteria",
            listed_s,
            "--condition",
            "Ballast",
            "--fail-on-criteria",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run(
        &["criteria", listed_s, "--condition", "Loaded", "--json"],
        dir.path(),
    );
    assert_eq!(json(&o)["conditions"][0]["weather"]["all_pass"], false);

    // `assess`: each condition's summary states the same verdicts.
    let out = dir.path().join("a");
    let o = run(
        &[
            "assess",
            listed_s,
            "--grid",
            "8",
            "--duration",
            "10",
            "--heights",
            "0",
            "--no-search",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for (name, p22, p23) in &from_criteria {
        let folder = out.join(name.to_lowercase());
        let s: serde_json::Value =
            serde_json::from_slice(&std::fs::read(folder.join("summary.json")).unwrap()).unwrap();
        assert_eq!(s["criteria"]["all_pass"], *p22, "{name}");
        assert_eq!(s["weather"]["all_pass"], *p23, "{name}");
    }

    // SGISC dead-ship Level 1 per condition too.
    let l1 = json(&run(
        &[
            "criteria",
            listed_s,
            "--json",
            "--rules",
            "sgisc-dead-ship-l1",
        ],
        dir.path(),
    ));
    for row in l1["conditions"].as_array().unwrap() {
        assert_eq!(row["weather"]["rules"], "sgisc-dead-ship-l1", "{row}");
    }

    // The file without conditions (KG 2.9 m): the three commands agree there as well.
    let plain_s = plain.to_str().unwrap();
    let c = json(&run(&["criteria", plain_s, "--json"], dir.path()));
    let out_plain = dir.path().join("p");
    let o = run(
        &[
            "assess",
            plain_s,
            "--grid",
            "8",
            "--duration",
            "10",
            "--heights",
            "0",
            "--no-search",
            "--quiet",
            "--out",
            out_plain.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_plain.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["criteria"]["all_pass"], c["all_pass"]);
    assert_eq!(s["weather"]["all_pass"], c["weather"]["all_pass"]);
    let k = json(&run(&["kg-limit", plain_s, "--json"], dir.path()));
    let weather_limit = k["limits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["requirement"] == "weather_2_3")
        .and_then(|l| l["limiting_kg_m"].as_f64())
        .unwrap();
    assert_eq!(
        2.9 <= weather_limit,
        c["weather"]["all_pass"].as_bool().unwrap(),
        "plain file: 2.3 at KG 2.9 m against the limit {weather_limit}"
    );

    // `kg-limit`: a condition meets a requirement exactly when its KG is at or below the
    // requirement's limiting KG.
    let k = json(&run(&["kg-limit", listed_s, "--json"], dir.path()));
    for (row, (name, p22, p23)) in k["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&from_criteria)
    {
        assert_eq!(row["name"], name.as_str());
        let kg = row["file_kg_m"].as_f64().unwrap();
        let limit_of = |id: &str| {
            row["limits"]
                .as_array()
                .unwrap()
                .iter()
                .find(|l| l["requirement"] == id)
                .and_then(|l| l["limiting_kg_m"].as_f64())
                .unwrap()
        };
        let ids22 = [
            "area_0_30",
            "area_0_40",
            "area_30_40",
            "gm",
            "gz_30",
            "angle_gz_max",
        ];
        let meets22 = ids22.iter().all(|id| kg <= limit_of(id));
        assert_eq!(meets22, *p22, "{name}: 2.2 at KG {kg}");
        assert_eq!(
            kg <= limit_of("weather_2_3"),
            *p23,
            "{name}: 2.3 at KG {kg}"
        );
    }
}

/// ships/coaster45.toml with one unit mistake (`from` replaced by `to`).
fn mistaken(dir: &Path, file: &str, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(ships().join("coaster45.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    let p = dir.join(file);
    std::fs::write(&p, text.replace(from, to)).unwrap();
    p
}

#[test]
fn impossible_inputs_give_no_pass_and_no_limit_without_allow_implausible() {
    let dir = tempfile::tempdir().unwrap();
    let heel_rad: Vec<String> = (0..=8)
        .map(|k| format!("{:.4}", (10.0 * k as f64).to_radians()))
        .collect();
    // Each mistake, the key the error must name and the likely cause it must give.
    let cases = [
        (
            mistaken(
                dir.path(),
                "cm.toml",
                "gz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]",
                "gz_m = [0.0, 15.5, 30.0, 40.5, 44.5, 40.0, 27.0, 9.0, -12.0]",
            ),
            "`gz.gz_m` reaches 44.500 m",
            "cm",
        ),
        (
            mistaken(
                dir.path(),
                "rad.toml",
                "heel_deg = [0, 10, 20, 30, 40, 50, 60, 70, 80]",
                &format!("heel_deg = [{}]", heel_rad.join(", ")),
            ),
            "`gz.heel_deg` ends at 1.396 deg",
            "radians",
        ),
        (
            mistaken(
                dir.path(),
                "kg.toml",
                "displacement_t = 687.0",
                "displacement_t = 687000.0",
            ),
            "`hull.displacement_t` = 687000.0 t",
            "in kg",
        ),
    ];
    for (file, key, cause) in &cases {
        let f = file.to_str().unwrap();
        for args in [
            vec!["criteria", f],
            vec!["criteria", f, "--fail-on-criteria", "--json"],
            vec!["coefficients", f],
            vec!["kg-limit", f],
        ] {
            let o = run(&args, dir.path());
            assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stdout(&o));
            let e = stderr(&o);
            assert!(
                e.contains(key) && e.contains(cause) && e.contains("--allow-implausible"),
                "{args:?}: {e}"
            );
            assert!(!stdout(&o).contains("PASS"), "{args:?}");
        }
        let out = dir.path().join("out");
        let o = run(
            &[
                "assess",
                f,
                "--grid",
                "8",
                "--duration",
                "10",
                "--heights",
                "0",
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(!out.exists(), "nothing written for an impossible input");
    }

    // With the flag: a result, and the flag recorded beside the verdict.
    let f = cases[0].0.to_str().unwrap();
    let o = run(&["criteria", f, "--allow-implausible"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let last = text.lines().last().unwrap();
    assert!(
        last.contains("PASS, with 3 warnings")
            && last.contains("accepted with `--allow-implausible`"),
        "{last}"
    );
    let j = json(&run(
        &["criteria", f, "--allow-implausible", "--json"],
        dir.path(),
    ));
    assert_eq!(j["allow_implausible"], true);
    assert_eq!(j["warnings"].as_array().unwrap().len(), 3);
    let out = dir.path().join("allowed");
    let o = run(
        &[
            "assess",
            f,
            "--allow-implausible",
            "--grid",
            "8",
            "--duration",
            "10",
            "--heights",
            "0",
            "--no-search",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["overrides"]["--allow-implausible"], "true");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("--allow-implausible"),
        "the report records it"
    );

    // A ship file cannot set the flag for itself.
    let sneaky = dir.path().join("sneaky.toml");
    std::fs::write(
        &sneaky,
        format!(
            "\"--allow-implausible\" = true\n{}",
            std::fs::read_to_string(&cases[0].0).unwrap()
        ),
    )
    .unwrap();
    let o = run(&["criteria", sneaky.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("command-line flag"), "{}", stderr(&o));
}

#[test]
fn the_capsize_angle_rule_is_stated_and_applied_to_both_ships() {
    let dir = tempfile::tempdir().unwrap();
    // coaster45 with a flooding angle of 45 deg, below its phi_v (73.7 deg for the degree-7 fit; the IMO minimum ship 69.6 deg).
    let flood = mistaken(
        dir.path(),
        "flood.toml",
        "gm_m = 0.9 ",
        "flooding_angle_deg = 45.0\ngm_m = 0.9 ",
    );
    let flooding = dir.path().join("flooding.toml");
    std::fs::write(
        &flooding,
        std::fs::read_to_string(&flood).unwrap().replace(
            "time_step_s = 0.05",
            "time_step_s = 0.05\ncapsize_angle = \"flooding\"",
        ),
    )
    .unwrap();
    let assess = |file: &Path, out: &str| {
        let out = dir.path().join(out);
        let o = run(
            &[
                "assess",
                file.to_str().unwrap(),
                "--grid",
                "24",
                "--duration",
                "40",
                "--heights",
                "0",
                "--no-search",
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let s: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        (stdout(&o), s)
    };
    // Default: phi_v, and the verdict says the flooding angle is lower and names the key.
    let (text, s) = assess(&flood, "v");
    let verdict = s["verdict"].as_str().unwrap();
    assert!(
        verdict.contains("flooding angle 45.0 deg is lower")
            && verdict.contains("`basin.capsize_angle = \"flooding\"`"),
        "{verdict}"
    );
    assert!(text.contains("flooding angle 45.0 deg is lower"), "{text}");
    // "flooding": both ships lose their cells past 45 deg, so both calm-water areas shrink, and
    // the summary records the angle.
    let (_, f) = assess(&flooding, "f");
    assert_eq!(f["model"]["flooding_capsize_angle_rad"], 45f64.to_radians());
    assert_eq!(f["ship"]["basin"]["capsize_angle"], "flooding");
    let area = |s: &serde_json::Value, ship: &str| {
        s["basins"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["ship"] == ship && b["wave_height_m"] == 0.0)
            .and_then(|b| b["safe_cells"].as_u64())
            .unwrap()
    };
    for ship in ["real", "imo"] {
        assert!(
            area(&f, ship) < area(&s, ship),
            "{ship}: {} flooding vs {} vanishing",
            area(&f, ship),
            area(&s, ship)
        );
    }
    assert!(
        f["verdict"]
            .as_str()
            .unwrap()
            .contains("capsize angle: the flooding angle 45.0 deg")
    );

    // The note stands beside the limits of kg-limit --height, sweep and polar too.
    let f = flood.to_str().unwrap();
    for args in [
        vec![
            "kg-limit",
            f,
            "--height",
            "1",
            "--grid",
            "8",
            "--duration",
            "20",
        ],
        vec![
            "sweep",
            f,
            "--set",
            "hull.kg_m=2.9",
            "--heights",
            "0,1",
            "--grid",
            "8",
            "--duration",
            "20",
            "--no-search",
            "--quiet",
            "--out",
            "sw",
        ],
        vec![
            "polar",
            f,
            "--headings",
            "90",
            "--grid",
            "8",
            "--duration",
            "20",
            "--height-tolerance",
            "0.5",
            "--quiet",
            "--out",
            "po",
        ],
    ] {
        let o = run(&args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(
            stdout(&o).contains("flooding angle 45.0 deg is lower"),
            "{args:?}: {}",
            stdout(&o)
        );
    }

    // "flooding" without a flooding angle, and an unknown rule, are errors naming the key.
    let none = dir.path().join("none.toml");
    std::fs::write(
        &none,
        std::fs::read_to_string(ships().join("coaster45.toml"))
            .unwrap()
            .replace(
                "time_step_s = 0.05",
                "time_step_s = 0.05\ncapsize_angle = \"flooding\"",
            ),
    )
    .unwrap();
    let o = run(&["criteria", none.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("`basin.capsize_angle`")
            && stderr(&o).contains("hull.flooding_angle_deg"),
        "{}",
        stderr(&o)
    );
}

/// Significant digits of a CSV number as written (`0.49999999999999994` has 17).
fn digits(field: &str) -> usize {
    let mantissa = field.split(['e', 'E']).next().unwrap_or("");
    mantissa
        .chars()
        .filter(char::is_ascii_digit)
        .collect::<String>()
        .trim_start_matches('0')
        .len()
}

#[test]
fn small_things_polar_without_float_noise_merge_quiet_kg_limit_out() {
    let dir = tempfile::tempdir().unwrap();
    let coaster52 = ships().join("coaster52.toml");
    let c52 = coaster52.to_str().unwrap();
    // polar.csv: no number carries the binary noise of its computation (15 significant digits
    // at most; before, sin 45 deg and 135 deg came out as 0.7071067811865475 and ...476).
    let p = dir.path().join("p");
    let o = run(
        &[
            "polar",
            c52,
            "--headings",
            "0:180:45",
            "--speeds-kn",
            "0",
            "--grid",
            "12",
            "--duration",
            "60",
            "--height-tolerance",
            "0.5",
            "--quiet",
            "--out",
            p.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(p.join("polar.csv")).unwrap();
    for line in csv.lines().skip(1) {
        for field in line.split(',') {
            if field.parse::<f64>().is_ok() {
                assert!(digits(field) <= 15, "{field} in {line}");
            }
        }
    }
    assert!(!csv.contains("0.7071067811865475"), "{csv}");

    // merge --quiet: the files, nothing on stdout.
    let s = dir.path().join("s0");
    let o = run(
        &[
            "sweep",
            c52,
            "--set",
            "hull.kg_m=3.0",
            "--heights",
            "0,1",
            "--grid",
            "8",
            "--duration",
            "20",
            "--no-search",
            "--quiet",
            "--shard",
            "0/1",
            "--out",
            s.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let m = dir.path().join("m");
    let o = run(
        &[
            "merge",
            s.to_str().unwrap(),
            "--quiet",
            "--out",
            m.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o), "", "merge --quiet prints nothing");
    assert!(m.join("sweep.csv").is_file());

    // kg-limit --out on a `[gz]` file says why nothing is written there.
    let k = dir.path().join("k");
    let o = run(&["kg-limit", c52, "--out", k.to_str().unwrap()], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("needs `[cross_curves]`"),
        "{}",
        stderr(&o)
    );
    assert!(!k.exists());
}

/// Findings of the review of this work, each a way a verdict could still come from an input the
/// model cannot support.
#[test]
fn review_findings_fail_closed() {
    let dir = tempfile::tempdir().unwrap();
    // 1. A GZ polynomial in cm (coaster45's lever times 100) is refused like a table in cm.
    let poly = mistaken(
        dir.path(),
        "poly_cm.toml",
        "heel_deg = [0, 10, 20, 30, 40, 50, 60, 70, 80]\ngz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]\nfit_degree = 7",
        "polynomial = [90.0, -49.31, -16.734, 8.272]\n#",
    );
    for args in [
        vec!["criteria", poly.to_str().unwrap(), "--fail-on-criteria"],
        vec!["kg-limit", poly.to_str().unwrap()],
    ] {
        let o = run(&args, dir.path());
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stdout(&o));
        assert!(
            stderr(&o).contains("`gz.polynomial` reaches GZ ="),
            "{}",
            stderr(&o)
        );
    }
    // 2. Without the search, a configured height above breaking (30 m; lambda/7 = 6.85 m)
    //    brackets no limit: main interpolated "up to H = 5.500 m" between 2 and 30 m.
    let c52 = ships().join("coaster52.toml");
    let o = run(
        &[
            "assess",
            c52.to_str().unwrap(),
            "--no-search",
            "--heights",
            "0,2,30",
            "--grid",
            "12",
            "--duration",
            "60",
            "--quiet",
            "--out",
            "ns",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("ns/summary.json")).unwrap())
            .unwrap();
    if let Some(h) = s["limiting_wave_height_m"].as_f64() {
        assert!(
            h <= 2.0,
            "a limit bracketed by a height above breaking: {h}"
        );
    }
    if let Some(z) = s["zero_survivability_height_m"].as_f64() {
        assert!(z <= 6.85, "a zero height above breaking: {z}");
    }
    assert!(
        s["verdict"].as_str().unwrap().contains("bracket no limit"),
        "{}",
        s["verdict"]
    );
    // 3. A linear damping so large that the RK4 check overflows (1e120) fails closed: before,
    //    one root's NaN was dropped by `max` and `basin` reported 0 safe cells, exit 0.
    let c45 = ships().join("coaster45.toml");
    let o = run(
        &[
            "basin",
            c45.to_str().unwrap(),
            "--height",
            "1",
            "--set",
            "roll.linear_damping=1e120",
            "--grid",
            "8",
            "--duration",
            "10",
            "--out",
            "-",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    assert!(stderr(&o).contains("makes RK4 unstable"), "{}", stderr(&o));
}

/// The reason every output gives where nothing excites roll (`study::assessment::UNEXCITED`).
const UNEXCITED: &str = "nothing excites roll at this heading (no beam-sea wave moment and no righting lever in waves): every basin is the calm-water one";

/// The fields of one `sweep_limits.csv` row by column name.
fn csv_row<'a>(header: &'a str, line: &'a str) -> std::collections::HashMap<&'a str, &'a str> {
    header.split(',').zip(line.split(',')).collect()
}

#[test]
fn sweep_gives_no_verdict_where_nothing_excites_roll() {
    // ships/coaster52.toml on a 20 x 20 grid over 100 s, at 90 and 180 deg. In beam seas the
    // case has a limit (2.957 m measured on this grid, +- 0.01 m the bisection tolerance; the
    // README's 2.49 m is on 200 x 200 cells over 2000 s). In head seas the file has neither
    // `[geometry]` nor `[gz_in_waves]`, so every basin is the calm one: before, the table said
    // "none < H_b" (survives every non-breaking wave); now no limit and no zero height, and the
    // reason in the `no_verdict` column, the summary and the text.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let out = dir.path().join("sw");
    let o = run(
        &[
            "sweep",
            ship.to_str().unwrap(),
            "--set",
            "waves.heading_deg=90,180",
            "--grid",
            "20",
            "--duration",
            "100",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("sweep_limits.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(lines[0].ends_with(",linear_range,no_verdict"), "{csv}");
    let beam = csv_row(lines[0], lines[1]);
    let head = csv_row(lines[0], lines[2]);
    let limit: f64 = beam["limiting_wave_height_m"].parse().unwrap();
    assert!((limit - 2.957).abs() < 0.01, "{limit}");
    assert_eq!(beam["no_verdict"], "");
    assert_eq!(head["limiting_wave_height_m"], "");
    assert_eq!(head["zero_survivability_height_m"], "");
    assert_eq!(head["wave_slope_deg"], "");
    assert_eq!(head["limit_uncertainty_m"], "");
    assert_eq!(head["no_verdict"], UNEXCITED);
    // The calm-water criteria are a verdict of their own and stay.
    assert_eq!(head["criteria_pass"], "true");

    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let cases = s["cases"].as_array().unwrap();
    assert!(cases[0].get("no_verdict").is_none(), "{}", cases[0]);
    assert_eq!(cases[1]["no_verdict"], UNEXCITED);
    assert!(cases[1]["limiting_wave_height_m"].is_null());
    assert!(
        cases[1]["verdict"]
            .as_str()
            .unwrap()
            .starts_with("no verdict: at this heading nothing in the model excites roll"),
        "{}",
        cases[1]["verdict"]
    );
    let text = stdout(&o);
    let row = text
        .lines()
        .find(|l| l.starts_with("waves.heading_deg=180 "))
        .unwrap_or_else(|| panic!("{text}"));
    assert_eq!(row.matches("no verdict").count(), 2, "{row}");
    assert!(
        text.contains(&format!(
            "note (waves.heading_deg=180): no verdict: {UNEXCITED}"
        )),
        "{text}"
    );
}

#[test]
fn kg_limit_gives_no_survivability_verdict_where_nothing_excites_roll() {
    let dir = tempfile::tempdir().unwrap();
    let kg_limit = |ship: &str, height: &str, extra: &[&str]| {
        let path = ships().join(ship);
        let mut args = vec![
            "kg-limit",
            path.to_str().unwrap(),
            "--height",
            height,
            "--grid",
            "16",
            "--duration",
            "100",
            "--quiet",
        ];
        args.extend_from_slice(extra);
        let o = run(&args, dir.path());
        assert!(o.status.success(), "{ship}: {}", stderr(&o));
        o
    };
    // coaster45 in head seas: before, survivability at H = 1 m "governed" at KG 3.144 m, the
    // KG where the calm basin falls below the IMO minimum ship's calm basin. Now it has no
    // verdict, the set has no limiting KG, and the 2.2 limits stand on their own: 3.310 m from
    // `gz_30` (README, the file's 2.2 limit; to the 0.5 mm bisection).
    let head = ["--set", "waves.heading_deg=180"];
    let v = json(&kg_limit(
        "coaster45.toml",
        "1",
        &[&head[..], &["--json"]].concat(),
    ));
    let surv = v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["requirement"] == "survivability_H1.00m")
        .expect("the survivability requirement");
    assert_eq!(surv["status"], "no_verdict");
    assert!(surv["limiting_kg_m"].is_null());
    assert_eq!(surv["note"], UNEXCITED);
    assert_eq!(surv["evaluations"], 1, "decided at the file's KG");
    assert!(v["limiting_kg_m"].is_null(), "{}", v["limiting_kg_m"]);
    assert!(v["governing"].is_null(), "{}", v["governing"]);
    assert_eq!(
        v["no_verdict"],
        format!("`survivability_H1.00m` has no verdict: {UNEXCITED}")
    );
    let gz30 = v["limits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["requirement"] == "gz_30")
        .unwrap();
    assert!((gz30["limiting_kg_m"].as_f64().unwrap() - 3.310).abs() < 1e-3);
    let text = stdout(&kg_limit("coaster45.toml", "1", &head));
    assert!(
        text.contains("survivability_H1.00m         no verdict"),
        "{text}"
    );
    assert!(
        text.contains(&format!(
            "Limiting KG: none stated: `survivability_H1.00m` has no verdict: {UNEXCITED}; the other requirements alone limit KG to 3.310 m, governed by `gz_30`"
        )),
        "{text}"
    );

    // The box barge's limiting-KG curve in head seas: the survivability column and the
    // envelope empty at every displacement, the reason in `no_verdict`.
    let k = dir.path().join("k");
    kg_limit(
        "box_barge.toml",
        "1",
        &[&head[..], &["--out", k.to_str().unwrap()]].concat(),
    );
    let csv = std::fs::read_to_string(k.join("kg_limit.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 6, "five displacements: {csv}");
    for line in &lines[1..] {
        let r = csv_row(lines[0], line);
        assert_eq!(r["limiting_kg_survivability_H1.00m_m"], "", "{line}");
        assert_eq!(r["limiting_kg_m"], "", "{line}");
        assert_eq!(r["governing"], "", "{line}");
        assert_eq!(
            r["no_verdict"],
            format!("`survivability_H1.00m` has no verdict: {UNEXCITED}")
        );
    }

    // With a lever in waves the head-sea basins model parametric roll, and the verdict is
    // given: ships/wigley100_head_seas.toml (`[gz_in_waves]`, heading 180) at H = 4 m limits
    // KG to 5.007 m (measured on this 16 x 16 grid over 100 s, to the bisection's 0.5 mm and
    // the grid: +- 0.01 m), below the file's 5.2 m.
    let v = json(&kg_limit("wigley100_head_seas.toml", "4", &["--json"]));
    assert!(v.get("no_verdict").is_none(), "{v}");
    assert_eq!(v["governing"], "survivability_H4.00m");
    let kg = v["limiting_kg_m"].as_f64().unwrap();
    assert!((kg - 5.007).abs() < 0.01, "{kg}");
}

#[test]
fn assess_states_no_limit_where_nothing_excites_roll() {
    // coaster45 at KG 3.2 m in head seas: its calm basin is 81.8 % of the IMO minimum ship's
    // on 16 x 16 cells, so the calm curve is below 100 % from H = 0 and `summary.json` gave
    // `limiting_wave_height_m` = 0 beside "no verdict". Now both heights are null.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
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
            "hull.kg_m=3.2",
            "--out",
            "a",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("a/summary.json")).unwrap()).unwrap();
    let mean = s["survivability"]["rows"][0]["mean_pct"].as_f64().unwrap();
    assert!((mean - 81.82).abs() < 0.01, "{mean}");
    assert!(
        s["limiting_wave_height_m"].is_null(),
        "{}",
        s["limiting_wave_height_m"]
    );
    assert!(s["zero_survivability_height_m"].is_null());
    assert!(s["limit_uncertainty_m"].is_null());
    assert!(
        s["verdict"]
            .as_str()
            .unwrap()
            .starts_with("no verdict: at this heading nothing in the model excites roll")
    );
}

#[test]
fn assess_warns_when_the_encounter_period_is_longer_than_the_run() {
    // coaster45 in quartering following seas, mu = 15 deg at 22 kn, T = 8 s: omega_e = omega -
    // (omega^2 / g) U cos(mu) = 0.0980 rad/s (g = 9.81), T_e = 64.1 s. A run of 60 s sees less
    // than one encounter period; one of 100 s does not.
    let omega = 2.0 * std::f64::consts::PI / 8.0;
    let u = 22.0 * 1852.0 / 3600.0 * 15f64.to_radians().cos();
    let te = 2.0 * std::f64::consts::PI / (omega - omega * omega / 9.81 * u);
    assert!((te - 64.1).abs() < 0.05, "{te}");
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster45.toml");
    let assess = |duration: &str| {
        let out = format!("a{duration}");
        let o = run(
            &[
                "assess",
                ship.to_str().unwrap(),
                "--set",
                "waves.heading_deg=15",
                "--set",
                "hull.speed_kn=22",
                "--set",
                "waves.period_s=8",
                "--grid",
                "8",
                "--duration",
                duration,
                "--no-search",
                "--out",
                &out,
                "--quiet",
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let s: serde_json::Value = serde_json::from_slice(
            &std::fs::read(dir.path().join(&out).join("summary.json")).unwrap(),
        )
        .unwrap();
        let warned: Vec<String> = s["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|w| w.as_str())
            .filter(|w| w.starts_with("the encounter period"))
            .map(str::to_string)
            .collect();
        (o, warned)
    };
    let (o, warned) = assess("60");
    assert_eq!(warned.len(), 1, "{warned:?}");
    let w = &warned[0];
    for part in [
        &format!("T_e = 2 pi / omega_e = {te:.1} s") as &str,
        "`basin.duration_s` = 60 s",
        "less than one encounter period",
        "a following sea (`waves.heading_deg` = 15.0) at nearly the waves' speed",
    ] {
        assert!(w.contains(part), "{part}: {w}");
    }
    assert!(
        stderr(&o).contains(&format!("warning: {w}")),
        "{}",
        stderr(&o)
    );
    assert!(assess("100").1.is_empty());
}

#[test]
fn diagram_gives_no_limit_where_nothing_excites_roll() {
    // ships/coaster52.toml in head seas (no `[geometry]`, no `[gz_in_waves]`): every basin is the
    // calm one at every period, so no limit, GIM 50 % height, wave slope or breaking-limited flag
    // is given, and no worst period; the breaking height lambda/7 (2 pi g / omega^2 / 7) and
    // the Melnikov column stay, as computed.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("coaster52.toml");
    let o = run(
        &[
            "diagram",
            ship.to_str().unwrap(),
            "--set",
            "waves.heading_deg=180",
            "--frequency-ratios",
            "0.8,1.0",
            "--grid",
            "20",
            "--duration",
            "100",
            "--height-tolerance",
            "0.1",
            "--quiet",
            "--out",
            "dg",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("dg/diagram.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    for line in &lines[1..] {
        let r = csv_row(lines[0], line);
        for c in [
            "limiting_height_m",
            "gim50_height_m",
            "limit_uncertainty_m",
            "limit_over_breaking",
            "breaking_limited",
            "wave_slope_deg",
            "linear_range",
        ] {
            assert_eq!(r[c], "", "{c}: {line}");
        }
        let omega: f64 = r["omega_rad_s"].parse().unwrap();
        let hb: f64 = r["breaking_height_m"].parse().unwrap();
        assert!((hb - 2.0 * std::f64::consts::PI * 9.81 / (omega * omega) / 7.0).abs() < 1e-9);
    }
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("dg/summary.json")).unwrap())
            .unwrap();
    assert!(s["worst_period_s"].is_null(), "{}", s["worst_period_s"]);
    assert_eq!(s["all_breaking_limited"], false);
    assert!(
        s["verdict"]
            .as_str()
            .unwrap()
            .starts_with("no verdict: at this heading nothing in the model excites roll"),
        "{}",
        s["verdict"]
    );
    let text = stdout(&o);
    assert!(!text.contains(" yes "), "{text}");
}

#[test]
fn a_gm_set_on_a_hull_is_refused_not_ignored() {
    // ships/series60.toml computes GM from its hull: KM - KG = 0.9077 m at KG 5.7 m. A
    // `--set hull.gm_m=0.1` used to be warned about and replaced by the hull's 0.908 m, so
    // `criteria` printed "gm ... 0.908 m PASS" and exited 0 for a GM that fails 2.2.4
    // (0.10 < 0.15 m). It is now refused, naming the key, and KG is the way to move GM.
    let dir = tempfile::tempdir().unwrap();
    let ship = ships().join("series60.toml");
    let o = run(
        &[
            "criteria",
            ship.to_str().unwrap(),
            "--set",
            "hull.gm_m=0.1",
            "--fail-on-criteria",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("`hull.gm_m` = 0.1 cannot be set on a ship with `[geometry]`")
            && err.contains("set `hull.kg_m` instead"),
        "{err}"
    );
    assert!(!stdout(&o).contains("PASS"), "{}", stdout(&o));
    // The same GM through KG: 5.7 + (0.9077 - 0.1) = 6.5077 m gives GM 0.100 m and 2.2.4 fails
    // (exit 4), as the hull's KM = 6.6077 m from `hydrostatics` says.
    let o = run(
        &[
            "criteria",
            ship.to_str().unwrap(),
            "--set",
            "hull.kg_m=6.5077",
            "--json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let gm = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == "gm")
        .unwrap_or_else(|| panic!("{v}"));
    let actual = gm["actual"].as_f64().unwrap();
    assert!((actual - 0.100).abs() < 0.001, "{gm}");
    assert_eq!(gm["pass"], false, "{gm}");
    // A sweep over GM on that ship is refused the same way (it gave identical rows).
    let o = run(
        &[
            "sweep",
            ship.to_str().unwrap(),
            "--set",
            "hull.gm_m=0.1,0.5",
            "--grid",
            "8",
            "--duration",
            "20",
            "--out",
            "s",
            "--quiet",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(!dir.path().join("s").exists());
}
