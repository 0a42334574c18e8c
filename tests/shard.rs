//! Sharded studies end to end: `--shard I/N` runs merged with `capsize merge` give the unsharded
//! command's files byte for byte, whatever the order of the shards and the thread counts; a
//! merge refuses incomplete, duplicated or foreign sets of shards and writes nothing then.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Every run writes report.html with the same time (`SOURCE_DATE_EPOCH`), so that a merged
/// report can equal the unsharded one byte for byte.
fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_capsize"))
        .env("SOURCE_DATE_EPOCH", "1797638400")
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn coaster() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/coaster45.toml")
}

/// The files of a sweep that must not depend on the sharding (timings.json does).
const SWEEP_FILES: [&str; 4] = ["sweep.csv", "sweep_limits.csv", "summary.json", "sweep.png"];

fn same_files(a: &Path, b: &Path, names: &[&str]) {
    for name in names {
        let x = std::fs::read(a.join(name)).unwrap_or_else(|e| panic!("{name} in {a:?}: {e}"));
        let y = std::fs::read(b.join(name)).unwrap_or_else(|e| panic!("{name} in {b:?}: {e}"));
        assert!(x == y, "{name} differs between {a:?} and {b:?}");
    }
}

/// Run `study` unsharded into `whole`, and as `n` shards (threads `t`) into `parts/shard-I`.
fn unsharded_and_shards(dir: &Path, study: &[&str], n: usize, threads: &str) -> Vec<String> {
    let mut args = study.to_vec();
    args.extend(["--out", "whole", "--quiet", "--threads", "2"]);
    let o = run(&args, dir);
    assert!(o.status.success(), "{}", stderr(&o));
    (0..n)
        .map(|i| {
            let shard = format!("{i}/{n}");
            let out = format!("parts/shard-{i}");
            let mut args = study.to_vec();
            args.extend([
                "--shard",
                &shard,
                "--out",
                &out,
                "--quiet",
                "--threads",
                threads,
            ]);
            let o = run(&args, dir);
            assert!(o.status.success(), "shard {shard}: {}", stderr(&o));
            assert!(dir.join(&out).join("partial.json").is_file());
            out
        })
        .collect()
}

#[test]
fn a_sweep_whose_cases_share_search_basins_merges_byte_for_byte() {
    // Two cases with the same basins, split over two shards (the wind pressure changes only the
    // weather criterion: `waves.wind` is "none", so the roll equation is the same; a value given
    // twice is refused): the unsharded run answers the second case's search from its cache,
    // each shard computes it. `search_basins` counts the distinct basins
    // a case's search asked for itself, so it is the same number in both rows and in both runs.
    let dir = tempfile::tempdir().unwrap();
    let ship = coaster();
    let study = [
        "sweep",
        ship.to_str().unwrap(),
        "--set",
        "wind.pressure_pa=504,505",
        "--heights",
        "0:2:1",
        "--grid",
        "14",
        "--duration",
        "200",
    ];
    let parts = unsharded_and_shards(dir.path(), &study, 2, "1");
    let o = run(
        &["merge", &parts[0], &parts[1], "--out", "merged"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    same_files(
        &dir.path().join("whole"),
        &dir.path().join("merged"),
        &SWEEP_FILES,
    );
    let limits = std::fs::read_to_string(dir.path().join("whole/sweep_limits.csv")).unwrap();
    let column = |line: &str| line.split(',').nth(7).unwrap().to_string();
    let mut lines = limits.lines();
    assert_eq!(column(lines.next().unwrap()), "search_basins");
    let counts: Vec<String> = lines.map(column).collect();
    assert_eq!(counts.len(), 2);
    assert_eq!(counts[0], counts[1], "{limits}");
    assert!(counts[0].parse::<usize>().unwrap() > 0, "{limits}");
}

#[test]
fn sweep_shards_merged_are_the_unsharded_sweep_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let ship = coaster();
    // Unequal case costs (the duration triples) so the blocks are not of equal case counts, and
    // two axes so that the case order matters.
    let study = [
        "sweep",
        ship.to_str().unwrap(),
        "--set",
        "basin.duration_s=30,90",
        "--set",
        "bilge_keel.breadth_ratio=0,0.02,0.04",
        "--heights",
        "0:2:1",
        "--grid",
        "14",
    ];
    let parts = unsharded_and_shards(dir.path(), &study, 3, "1");
    // Estimated costs (basins x cells x steps) in the ratio 1, 1, 1, 3, 3, 3: the case
    // midpoints 0.5, 1.5, 2.5, 4.5, 7.5, 10.5 of 12 fall in the thirds 0, 0, 0, 1, 1, 2, so the
    // blocks hold 3, 2 and 1 cases (costs 3, 6, 3; no contiguous split does better than 6).
    let blocks: Vec<(u64, u64)> = parts
        .iter()
        .map(|p| {
            let v: serde_json::Value = serde_json::from_slice(
                &std::fs::read(dir.path().join(p).join("partial.json")).unwrap(),
            )
            .unwrap();
            let c = &v["header"]["cases"];
            (c["start"].as_u64().unwrap(), c["end"].as_u64().unwrap())
        })
        .collect();
    assert_eq!(blocks, vec![(0, 3), (3, 5), (5, 6)]);

    // Merged in a shuffled order.
    let o = run(
        &["merge", &parts[2], &parts[0], &parts[1], "--out", "merged"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    same_files(
        &dir.path().join("whole"),
        &dir.path().join("merged"),
        &SWEEP_FILES,
    );
    // The merged summary counts the distinct basins as the single process did.
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("merged/summary.json")).unwrap())
            .unwrap();
    let timings: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("merged/timings.json")).unwrap())
            .unwrap();
    assert_eq!(timings["shards"].as_array().unwrap().len(), 3);
    assert!(
        summary.get("run_time_s").is_none(),
        "no wall time in the summary"
    );
    assert_eq!(summary["cases"].as_array().unwrap().len(), 6);
}

#[test]
fn more_shards_than_cases_and_undefined_survivability_merge_exactly() {
    // With `same-waves` and very high waves the IMO basin is empty and survivability is NaN:
    // the partial results must carry NaN through JSON and back. 2 cases in 3 shards leave one
    // shard empty.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(coaster())
        .unwrap()
        .replace("reference = \"calm\"", "reference = \"same-waves\"");
    std::fs::write(dir.path().join("sw.toml"), text).unwrap();
    let study = [
        "sweep",
        "sw.toml",
        "--set",
        "hull.kg_m=2.9,3.1",
        "--heights",
        "50,80",
        "--grid",
        "8",
        "--duration",
        "100",
    ];
    let parts = unsharded_and_shards(dir.path(), &study, 3, "2");
    let csv = std::fs::read_to_string(dir.path().join("whole/sweep.csv")).unwrap();
    assert!(csv.contains("NaN"), "the case this test is for: {csv}");
    let mut args = vec!["merge"];
    args.extend(parts.iter().map(String::as_str));
    args.extend(["--out", "merged"]);
    let o = run(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    same_files(
        &dir.path().join("whole"),
        &dir.path().join("merged"),
        &SWEEP_FILES,
    );
}

#[test]
fn merge_refuses_incomplete_duplicated_and_foreign_shards_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let ship = coaster();
    let other = d.join("other.toml");
    std::fs::write(
        &other,
        std::fs::read_to_string(&ship).unwrap() + "\n# the same ship, another file\n",
    )
    .unwrap();
    let shard = |ship: &Path, set: &str, shard: &str, out: &str| {
        let o = run(
            &[
                "sweep",
                ship.to_str().unwrap(),
                "--set",
                set,
                "--heights",
                "0,1",
                "--grid",
                "8",
                "--duration",
                "30",
                "--shard",
                shard,
                "--out",
                out,
                "--quiet",
            ],
            d,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    };
    let set = "bilge_keel.breadth_ratio=0,0.04";
    shard(&ship, set, "0/2", "a0");
    shard(&ship, set, "1/2", "a1");
    shard(&ship, "bilge_keel.breadth_ratio=0,0.03", "1/2", "b1");
    shard(&other, set, "1/2", "c1");
    shard(&ship, set, "1/3", "d1");
    std::fs::create_dir(d.join("empty")).unwrap();

    let refused = |dirs: &[&str], expect: &[&str]| {
        let mut args = vec!["merge"];
        args.extend(dirs);
        args.extend(["--out", "merged"]);
        let o = run(&args, d);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{dirs:?}: {e}");
        for x in expect {
            assert!(e.contains(x), "{dirs:?}: `{x}` not in: {e}");
        }
        assert!(!d.join("merged").exists(), "{dirs:?}: nothing written");
    };
    refused(&["a0"], &["missing shard 1/2", "0/2 in `a0`"]);
    refused(&["a0", "a1", "a1"], &["shard 1/2 is given twice", "`a1`"]);
    refused(
        &["a0", "b1"],
        &["different studies", "`a0` and `b1`", "axes"],
    );
    refused(
        &["a0", "c1"],
        &["different ship files", "coaster45.toml", "other.toml"],
    );
    refused(&["a0", "d1"], &["shard 0/2", "shard 1/3"]);
    refused(&["a0", "empty"], &["`empty` has no partial.json"]);
    refused(&["a0", "nowhere"], &["`nowhere` is not a directory"]);

    // The complete set merges.
    let o = run(&["merge", "a1", "a0", "--out", "merged"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("merged/sweep.csv").is_file());
}

#[test]
fn bad_shard_flags_name_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let ship = coaster();
    for bad in ["2/2", "x/3", "1/0"] {
        let o = run(
            &[
                "sweep",
                ship.to_str().unwrap(),
                "--set",
                "hull.kg_m=2.8",
                "--shard",
                bad,
                "--out",
                "o",
            ],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(1), "{bad}: {}", stderr(&o));
        assert!(stderr(&o).contains("`--shard`"), "{bad}: {}", stderr(&o));
        assert!(!dir.path().join("o").exists());
    }
}

/// The start and end case of every shard's partial result.
fn blocks(dir: &Path, parts: &[String]) -> Vec<(u64, u64)> {
    parts
        .iter()
        .map(|p| {
            let v: serde_json::Value =
                serde_json::from_slice(&std::fs::read(dir.join(p).join("partial.json")).unwrap())
                    .unwrap();
            let c = &v["header"]["cases"];
            (c["start"].as_u64().unwrap(), c["end"].as_u64().unwrap())
        })
        .collect()
}

#[test]
fn diagram_shards_merged_are_the_unsharded_diagram_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let ship = coaster();
    // Four periods in three shards; at omega_e/omega_n = 0.8 the coaster has a limiting height
    // below breaking on this grid, at the higher ratios none: both kinds of row are merged.
    let study = [
        "diagram",
        ship.to_str().unwrap(),
        "--frequency-ratios",
        "0.8,0.95,1.1,1.25",
        "--grid",
        "16",
        "--duration",
        "60",
    ];
    let parts = unsharded_and_shards(dir.path(), &study, 3, "1");
    // The estimated costs are nearly equal (the same grid and duration; longer bisections at
    // the long periods), so every one of the three blocks holds at least one period and the
    // blocks tile the four in order.
    let b = blocks(dir.path(), &parts);
    assert_eq!(b.first().unwrap().0, 0);
    assert_eq!(b.last().unwrap().1, 4);
    for w in b.windows(2) {
        assert_eq!(w[0].1, w[1].0, "{b:?}");
    }
    assert!(b.iter().all(|(s, e)| e > s), "{b:?}");

    let o = run(
        &["merge", &parts[1], &parts[2], &parts[0], "--out", "merged"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    same_files(
        &dir.path().join("whole"),
        &dir.path().join("merged"),
        &["diagram.csv", "diagram.png", "summary.json"],
    );
    let read = |p: &str| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(dir.path().join(p)).unwrap()).unwrap()
    };
    let summary = read("merged/summary.json");
    assert!(summary.get("run_time_s").is_none() && summary.get("threads").is_none());
    assert_eq!(summary["rows"].as_array().unwrap().len(), 4);
    let t = summary["rows"][0]["limiting_height_m"].as_f64();
    assert!(t.is_some(), "the case this test is for: {summary}");
    // The shards computed more basins between them than the whole run (each its own calm
    // pair); the summary counts the study's distinct basins, which the whole run computed.
    let whole = read("whole/timings.json");
    let shards = read("merged/timings.json");
    let sum = |v: &serde_json::Value| -> u64 {
        v["shards"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["basins_computed"].as_u64().unwrap())
            .sum()
    };
    assert_eq!(summary["basins_computed"].as_u64(), Some(sum(&whole)));
    assert!(sum(&shards) > sum(&whole));
    assert_eq!(shards["shards"].as_array().unwrap().len(), 3);
}

#[test]
fn kg_limit_shards_merged_are_the_unsharded_search_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let ship = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/box_barge.toml");
    // 8 cases: the 3 loading conditions, then the 5 displacements of the cross curves; with
    // `--height` each also searches the survivability at 1 m on a tiny grid.
    let study = [
        "kg-limit",
        ship.to_str().unwrap(),
        "--height",
        "1",
        "--grid",
        "8",
        "--duration",
        "30",
        "--json",
    ];
    let mut args = study.to_vec();
    args.extend(["--out", "whole", "--quiet"]);
    let whole = run(&args, d);
    assert!(whole.status.success(), "{}", stderr(&whole));
    let parts: Vec<String> = (0..3)
        .map(|i| {
            let shard = format!("{i}/3");
            let out = format!("parts/shard-{i}");
            let mut args = study.to_vec();
            args.extend([
                "--shard",
                &shard,
                "--out",
                &out,
                "--quiet",
                "--threads",
                "1",
            ]);
            let o = run(&args, d);
            assert!(o.status.success(), "shard {shard}: {}", stderr(&o));
            out
        })
        .collect();
    // Nearly equal estimated costs (the same grid; the bisection widths KM - KG differ by a
    // few halvings at most): 8 cases in blocks of 2 or 3, tiling them in order.
    let b = blocks(d, &parts);
    assert_eq!(b.first().unwrap().0, 0);
    assert_eq!(b.last().unwrap().1, 8);
    for w in b.windows(2) {
        assert_eq!(w[0].1, w[1].0, "{b:?}");
    }
    assert!(b.iter().all(|(s, e)| (2..=3).contains(&(e - s))), "{b:?}");

    let o = run(
        &[
            "merge", &parts[2], &parts[0], &parts[1], "--out", "merged", "--json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        o.stdout == whole.stdout,
        "the merged JSON differs from the unsharded run's"
    );
    same_files(
        &d.join("whole"),
        &d.join("merged"),
        &["kg_limit.csv", "kg_limit.png"],
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["conditions"].as_array().unwrap().len(), 3);
    assert_eq!(v["displacement_curve"].as_array().unwrap().len(), 5);
    assert!(
        v["limits"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["requirement"] == "survivability_H1.00m"),
        "{v}"
    );
    // A kg-limit shard does not merge with a sweep's.
    let o = run(
        &[
            "sweep",
            coaster().to_str().unwrap(),
            "--set",
            "hull.kg_m=2.9",
            "--heights",
            "0",
            "--grid",
            "8",
            "--duration",
            "30",
            "--no-search",
            "--shard",
            "0/1",
            "--out",
            "sweep0",
            "--quiet",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["merge", &parts[0], "sweep0", "--out", "mixed"], d);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not one study"), "{}", stderr(&o));
    assert!(!d.join("mixed").exists());
}

fn jonswap() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/coaster52_jonswap.toml")
}

/// A spectral assessment on a tiny grid: 3 heights x 3 realisations and the regular-wave
/// comparison at the 3 heights, 12 cases.
const SPECTRAL: [&str; 10] = [
    "--grid",
    "12",
    "--duration",
    "60",
    "--heights",
    "0,1,2",
    "--set",
    "waves.realisations=3",
    "--palette",
    "colourblind",
];

/// Every file of `dir` but timings.json, by name.
fn files_but_timings(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "timings.json")
        .collect();
    names.sort();
    names
}

#[test]
fn spectral_assess_shards_merged_are_the_unsharded_assessment_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let ship = jonswap();
    let mut study = vec!["assess", ship.to_str().unwrap()];
    study.extend(SPECTRAL);
    let parts = unsharded_and_shards(d, &study, 3, "1");
    // Estimated costs: 1 for each realisation at Hs = 0 (the calm basins, which every shard
    // computes anyway), cells x steps + steps = 144 x 1200 + 1200 for each of the 6 others,
    // 1 and 144 x 1200 for the regular waves at 0, 1 and 2 m. The case midpoints fall in the
    // thirds 0 (cases 0..6), 1 (6..8) and 2 (8..12) of the total.
    assert_eq!(blocks(d, &parts), vec![(0, 6), (6, 8), (8, 12)]);

    let o = run(
        &["merge", &parts[1], &parts[2], &parts[0], "--out", "merged"],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Every file, pictures and report.html included: they are drawn from the same numbers.
    let names = files_but_timings(&d.join("whole"));
    assert_eq!(names, files_but_timings(&d.join("merged")));
    for must in [
        "survivability.csv",
        "stochastic.csv",
        "criteria.csv",
        "summary.json",
        "report.html",
        "probability_Hs2.00m.png",
        "basin_H1.00m.png",
    ] {
        assert!(names.iter().any(|n| n == must), "{must} in {names:?}");
    }
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    same_files(&d.join("whole"), &d.join("merged"), &names);

    let read = |p: &str| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(d.join(p)).unwrap()).unwrap()
    };
    let summary = read("merged/summary.json");
    assert!(summary.get("run_time_s").is_none() && summary.get("threads").is_none());
    assert!(summary["basins"][0].get("seconds").is_none());
    // Distinct basins: the calm pair, one per realisation at 1 and 2 m (6), one regular wave
    // at each of 1 and 2 m (the `calm` reference needs no IMO basin in waves).
    assert_eq!(summary["basins_computed"].as_u64(), Some(10));
    assert_eq!(summary["basins_reused"].as_u64(), Some(0));
    let rows = summary["irregular_sea"]["per_significant_height"]
        .as_array()
        .unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[2]["realisations"].as_u64(), Some(3));
    let timings = read("merged/timings.json");
    assert_eq!(timings["shards"].as_array().unwrap().len(), 3);
    assert_eq!(timings["shards"][1]["threads"].as_u64(), Some(1));
    // The unsharded run's timings.json: one shard, two threads.
    assert_eq!(read("whole/timings.json")["shards"][0]["threads"], 2);
}

#[test]
fn spectral_merge_refuses_missing_duplicated_and_foreign_shards() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let ship = jonswap();
    let other = d.join("other.toml");
    std::fs::write(
        &other,
        std::fs::read_to_string(&ship).unwrap() + "\n# the same ship, another file\n",
    )
    .unwrap();
    let shard = |ship: &Path, grid: &str, shard: &str, out: &str| {
        let mut args = vec!["assess", ship.to_str().unwrap()];
        // SPECTRAL on another grid.
        args.extend(SPECTRAL.iter().map(|&a| if a == "12" { grid } else { a }));
        args.extend(["--shard", shard, "--out", out, "--quiet"]);
        let o = run(&args, d);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    shard(&ship, "8", "0/2", "a0");
    shard(&ship, "8", "1/2", "a1");
    shard(&ship, "10", "1/2", "b1");
    shard(&other, "8", "1/2", "c1");
    let refused = |dirs: &[&str], expect: &[&str]| {
        let mut args = vec!["merge"];
        args.extend(dirs);
        args.extend(["--out", "merged"]);
        let o = run(&args, d);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{dirs:?}: {e}");
        for x in expect {
            assert!(e.contains(x), "{dirs:?}: `{x}` not in: {e}");
        }
        assert!(!d.join("merged").exists(), "{dirs:?}: nothing written");
    };
    refused(&["a0"], &["missing shard 1/2", "0/2 in `a0`"]);
    refused(&["a0", "a1", "a1"], &["shard 1/2 is given twice", "`a1`"]);
    refused(
        &["a0", "b1"],
        &["different studies", "`a0` and `b1`", "--grid"],
    );
    refused(
        &["a0", "c1"],
        &[
            "different ship files",
            "coaster52_jonswap.toml",
            "other.toml",
        ],
    );
    let o = run(&["merge", "a1", "a0", "--out", "merged"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("merged/stochastic.csv").is_file());
}

#[test]
fn assess_shards_only_one_condition_in_an_irregular_sea() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let refused = |ship: &Path, extra: &[&str], expect: &[&str]| {
        let mut args = vec!["assess", ship.to_str().unwrap(), "--shard", "0/2"];
        args.extend(extra);
        args.extend(["--out", "o", "--quiet"]);
        let o = run(&args, d);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{e}");
        for x in expect {
            assert!(e.contains(x), "`{x}` not in: {e}");
        }
        assert!(!d.join("o").exists(), "nothing written");
    };
    // Regular waves: the flag and the commands that shard them are named.
    refused(
        &coaster(),
        &[],
        &[
            "`--shard`",
            "regular waves",
            "`sweep`",
            "`diagram`",
            "`kg-limit`",
        ],
    );
    // Three loading conditions: choose one.
    let barge = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/box_barge.toml");
    refused(
        &barge,
        &[],
        &["`--shard`", "3 loading conditions", "`--condition NAME`"],
    );
    // One condition of an irregular sea shards, and its merge writes into the condition's
    // folder as the unsharded run does.
    let text = std::fs::read_to_string(&barge).unwrap().replace(
        "[waves]\n",
        "[waves]\nspectrum = \"jonswap\"\nrealisations = 2\ncomponents = 40\n",
    );
    std::fs::write(d.join("sea_barge.toml"), text).unwrap();
    let study = [
        "assess",
        "sea_barge.toml",
        "--condition",
        "Half load",
        "--grid",
        "8",
        "--duration",
        "30",
        "--heights",
        "0,1",
        "--quiet",
    ];
    let mut args = study.to_vec();
    args.extend(["--out", "whole"]);
    let o = run(&args, d);
    assert!(o.status.success(), "{}", stderr(&o));
    for i in 0..2 {
        let (shard, out) = (format!("{i}/2"), format!("s{i}"));
        let mut args = study.to_vec();
        args.extend(["--shard", &shard, "--out", &out]);
        let o = run(&args, d);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let o = run(&["merge", "s0", "s1", "--out", "merged"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    same_files(
        &d.join("whole/half_load"),
        &d.join("merged/half_load"),
        &[
            "survivability.csv",
            "stochastic.csv",
            "summary.json",
            "report.html",
        ],
    );
}
