//! The reliability suite of the `capsize` binary: a table of bad inputs (each must exit 1 or 2
//! with a message naming the key or flag and the value, never panic, and leave the output
//! directory as it was), interrupts and a full disk (no partial file, earlier results whole),
//! randomly mutated ship files (load or error, never panic), warnings that reach both stderr and
//! summary.json, and a run repeated from its own summary.json.
//!
//! Expected exit codes and file behaviour come from docs/cli.md ("Exit codes", "Files are
//! written atomically"); the message fragments are the key paths of docs/ship-file.md.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use proptest::prelude::*;

/// The binary, with report.html's time fixed (`SOURCE_DATE_EPOCH`) so that two runs of the same
/// inputs write the same bytes.
fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_capsize"));
    c.env("SOURCE_DATE_EPOCH", "1797638400");
    c
}

fn ship_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("ships")
        .join(name)
}

fn coaster45() -> String {
    fs::read_to_string(ship_path("coaster45.toml")).expect("ships/coaster45.toml is readable")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every file of a directory tree with its bytes (names relative to `dir`); empty if absent.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        let Ok(entries) = fs::read_dir(dir) else {
            return;
        };
        for e in entries {
            let p = e.expect("directory entry").path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).expect("inside root");
                out.insert(
                    rel.display().to_string(),
                    fs::read(&p).expect("readable file"),
                );
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Assert two snapshots are equal, naming the files that differ (not dumping their bytes).
fn assert_same(now: &BTreeMap<String, Vec<u8>>, before: &BTreeMap<String, Vec<u8>>, what: &str) {
    let differ: Vec<&String> = now
        .keys()
        .chain(before.keys())
        .filter(|k| now.get(*k) != before.get(*k))
        .collect();
    assert!(
        differ.is_empty(),
        "{what}: files added, removed or changed: {differ:?}"
    );
}

/// Where a case's ship file comes from.
enum Src {
    /// ships/coaster45.toml as it is.
    Coaster,
    /// ships/coaster45.toml with each `(from, to)` replaced once (`from` must occur).
    Edit(&'static [(&'static str, &'static str)]),
    /// These exact bytes.
    Raw(&'static [u8]),
    /// A path that does not exist.
    Missing,
    /// A directory.
    Directory,
}

/// One bad input and what the program must answer.
struct Case {
    name: &'static str,
    src: Src,
    /// Command line; `{ship}` is the ship file, `{out}` the output directory (checked twice: absent
    /// before, and pre-populated with a sentinel file), `{tmp}` the case's temporary directory.
    args: &'static [&'static str],
    code: i32,
    /// Fragments stderr must contain: the key or flag and the bad value.
    expect: &'static [&'static str],
}

/// The usual small run of the table.
const RUN: &[&str] = &[
    "assess",
    "{ship}",
    "--out",
    "{out}",
    "--grid",
    "20",
    "--duration",
    "50",
    "--quiet",
];

/// The same without `--grid` or `--duration`, for cases about `basin.grid` or
/// `basin.duration_s` in the file (a flag would override the file).
const RUN_FILE_GRID: &[&str] = &["assess", "{ship}", "--out", "{out}", "--duration", "50"];
const RUN_FILE_DURATION: &[&str] = &["assess", "{ship}", "--out", "{out}", "--grid", "20"];

const CASES: &[Case] = &[
    Case {
        name: "missing file",
        src: Src::Missing,
        args: RUN,
        code: 1,
        expect: &["ship.toml", "ship file not found"],
    },
    Case {
        name: "directory instead of a file",
        src: Src::Directory,
        args: RUN,
        code: 1,
        expect: &["ship.toml", "is a directory"],
    },
    Case {
        name: "invalid utf-8",
        src: Src::Raw(b"name = \"Coaster \xff\xfe\"\n"),
        args: RUN,
        code: 1,
        expect: &["ship.toml", "not valid UTF-8", "offset 16"],
    },
    Case {
        name: "toml syntax error",
        src: Src::Raw(b"name = \"x\"\n[hull]\nlpp_m = = 45.0\n"),
        args: RUN,
        code: 1,
        expect: &["ship.toml", "line 3, column 9"],
    },
    Case {
        name: "unknown key",
        src: Src::Edit(&[("lpp_m = 45.0", "lpp_m = 45.0\nlbp_m = 45.0")]),
        args: RUN,
        code: 1,
        expect: &["`lbp_m`", "in `hull`", "expected one of `lpp_m`"],
    },
    Case {
        name: "misspelled table",
        src: Src::Edit(&[("[bilge_keel]", "[bilge_keels]")]),
        args: RUN,
        code: 1,
        expect: &["`bilge_keels`", "`bilge_keel`"],
    },
    Case {
        name: "wrong type",
        src: Src::Edit(&[("breadth_m = 9.0", "breadth_m = \"9.0\"")]),
        args: RUN,
        code: 1,
        expect: &["`hull.breadth_m`", "\"9.0\"", "expected f64"],
    },
    Case {
        name: "missing required key",
        src: Src::Edit(&[("gm_m = 0.9", "")]),
        args: RUN,
        code: 1,
        expect: &["missing field `gm_m`", "`hull`"],
    },
    Case {
        name: "negative dimension",
        src: Src::Edit(&[("breadth_m = 9.0", "breadth_m = -9.0")]),
        args: RUN,
        code: 1,
        expect: &["`hull.breadth_m`", "positive", "-9"],
    },
    Case {
        name: "zero dimension",
        src: Src::Edit(&[("draft_m = 2.6", "draft_m = 0.0")]),
        args: RUN,
        code: 1,
        expect: &["`hull.draft_m`", "positive", "found 0"],
    },
    Case {
        name: "block coefficient above 1",
        src: Src::Edit(&[("block_coefficient = 0.64", "block_coefficient = 1.2")]),
        args: RUN,
        code: 1,
        expect: &["`hull.block_coefficient`", "(0, 1]", "1.2"],
    },
    Case {
        name: "gm zero",
        src: Src::Edit(&[("gm_m = 0.9", "gm_m = 0.0")]),
        args: RUN,
        code: 1,
        expect: &["`hull.gm_m`", "found 0"],
    },
    Case {
        name: "gm negative",
        src: Src::Edit(&[("gm_m = 0.9", "gm_m = -0.3")]),
        args: RUN,
        code: 1,
        expect: &["`hull.gm_m`", "-0.3"],
    },
    Case {
        name: "nan",
        src: Src::Edit(&[("depth_m = 4.0", "depth_m = nan")]),
        args: RUN,
        code: 1,
        expect: &["`hull.depth_m`", "finite", "NaN"],
    },
    Case {
        name: "infinity",
        src: Src::Edit(&[("kg_m = 2.9", "kg_m = inf")]),
        args: RUN,
        code: 1,
        expect: &["`hull.kg_m`", "finite", "inf"],
    },
    Case {
        name: "gz heel not increasing",
        src: Src::Edit(&[("heel_deg = [0, 10, 20, 30,", "heel_deg = [0, 10, 30, 20,")]),
        args: RUN,
        code: 1,
        expect: &["`gz.heel_deg`", "strictly increasing", "20 after 30"],
    },
    Case {
        name: "gz lengths differ",
        src: Src::Edit(&[("gz_m = [0.0, 0.155,", "gz_m = [0.155,")]),
        args: RUN,
        code: 1,
        expect: &["`gz.gz_m`", "`gz.heel_deg` (9)", "found 8"],
    },
    Case {
        name: "too few gz points for the degree",
        // Degree 15 with c1 pinned has 7 free coefficients; 6 angles above 0 deg cannot fix them.
        src: Src::Edit(&[
            (
                "heel_deg = [0, 10, 20, 30, 40, 50, 60, 70, 80]",
                "heel_deg = [0, 10, 20, 30, 40, 50, 60]",
            ),
            (
                "gz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]",
                "gz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, -0.1]",
            ),
            ("fit_degree = 7", "fit_degree = 15"),
        ]),
        args: RUN,
        code: 1,
        expect: &[
            "`gz.heel_deg` has 6 points",
            "degree 15",
            "`gz.fit_degree`",
            "at least 7",
        ],
    },
    Case {
        name: "even fit degree",
        src: Src::Edit(&[("fit_degree = 7", "fit_degree = 4")]),
        args: RUN,
        code: 1,
        expect: &["`gz.fit_degree`", "odd", "found 4"],
    },
    Case {
        name: "gz table with no vanishing angle",
        src: Src::Edit(&[
            (
                "gz_m = [0.0, 0.155, 0.300, 0.405, 0.445, 0.400, 0.270, 0.090, -0.120]",
                "gz_m = [0.0, 0.155, 0.300, 0.405, 0.5, 0.6, 0.7, 0.8, 0.9]",
            ),
            ("fit_degree = 7", "fit_degree = 5"),
        ]),
        args: RUN,
        code: 1,
        expect: &[
            "`gz.heel_deg`",
            "`gz.gz_m`",
            "never returns to GZ = 0",
            "0.9 m",
        ],
    },
    Case {
        name: "both table and polynomial",
        src: Src::Edit(&[("fit_degree = 7", "polynomial = [0.9, -0.5]")]),
        args: RUN,
        code: 1,
        expect: &["`gz.heel_deg`", "`gz.polynomial`", "not both"],
    },
    Case {
        name: "negative wave height",
        src: Src::Edit(&[(
            "heights_m = { start = 0.0, stop = 2.5, step = 0.25 }",
            "heights_m = [0.5, -1.0]",
        )]),
        args: RUN,
        code: 1,
        expect: &["`waves.heights_m[1]`", "-1"],
    },
    Case {
        name: "unsorted wave heights",
        src: Src::Edit(&[(
            "heights_m = { start = 0.0, stop = 2.5, step = 0.25 }",
            "heights_m = [1.0, 0.5]",
        )]),
        args: RUN,
        code: 1,
        expect: &["`waves.heights_m`", "increasing", "0.5 after 1"],
    },
    Case {
        name: "empty wave heights",
        src: Src::Edit(&[(
            "heights_m = { start = 0.0, stop = 2.5, step = 0.25 }",
            "heights_m = []",
        )]),
        args: RUN,
        code: 1,
        expect: &["`waves.heights_m`", "at least one", "[]"],
    },
    Case {
        name: "negative wave height flag",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--heights=-1,2",
        ],
        code: 1,
        expect: &["`waves.heights_m[0]`", "-1"],
    },
    Case {
        name: "grid of 0 in the file",
        src: Src::Edit(&[("grid = [200, 200]", "grid = [0, 20]")]),
        args: RUN_FILE_GRID,
        code: 1,
        expect: &["`basin.grid`", "[0, 20]"],
    },
    Case {
        name: "grid of 1 by flag",
        src: Src::Coaster,
        args: &["assess", "{ship}", "--out", "{out}", "--grid", "1"],
        code: 1,
        expect: &["`--grid`", "`1`"],
    },
    Case {
        name: "absurd grid in the file",
        src: Src::Edit(&[("grid = [200, 200]", "grid = [1000000, 1000000]")]),
        args: RUN_FILE_GRID,
        code: 1,
        expect: &["`basin.grid`", "[1000000, 1000000]", "9000.0 GB"],
    },
    Case {
        name: "absurd grid by flag",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "1000000x1000000",
        ],
        code: 1,
        expect: &["`--grid`", "1000000x1000000", "9000.0 GB"],
    },
    Case {
        name: "zero duration in the file",
        src: Src::Edit(&[("duration_s = 2000.0", "duration_s = 0.0")]),
        args: RUN_FILE_DURATION,
        code: 1,
        expect: &["`basin.duration_s`", "positive", "found 0"],
    },
    Case {
        name: "negative duration by flag",
        src: Src::Coaster,
        args: &["assess", "{ship}", "--out", "{out}", "--duration=-5"],
        code: 1,
        expect: &["`--duration`", "-5"],
    },
    Case {
        name: "time step too large",
        src: Src::Edit(&[("time_step_s = 0.05", "time_step_s = 2.0")]),
        args: RUN,
        code: 1,
        expect: &["`basin.time_step_s`", "= 2 s", "T/20"],
    },
    Case {
        name: "heading 360",
        src: Src::Edit(&[("heading_deg = 90.0", "heading_deg = 360.0")]),
        args: RUN,
        code: 1,
        expect: &["`waves.heading_deg`", "[0, 360)", "found 360"],
    },
    Case {
        name: "heading negative",
        src: Src::Edit(&[("heading_deg = 90.0", "heading_deg = -10.0")]),
        args: RUN,
        code: 1,
        expect: &["`waves.heading_deg`", "found -10"],
    },
    Case {
        name: "unknown criterion id",
        src: Src::Edit(&[(
            "\"area_0_30\", \"area_0_40\"]",
            "\"area_0_30\", \"area_0_99\"]",
        )]),
        args: RUN,
        code: 1,
        expect: &["`imo.criteria`", "`area_0_99`", "valid ids"],
    },
    Case {
        name: "singular criteria set",
        src: Src::Edit(&[(
            "\"area_0_30\", \"area_0_40\"]",
            "\"area_0_30\", \"area_0_40\", \"area_30_40\"]",
        )]),
        args: RUN,
        code: 1,
        expect: &["`imo.criteria`", "\"area_30_40\"", "singular"],
    },
    Case {
        name: "unknown flag",
        src: Src::Coaster,
        args: &["assess", "{ship}", "--out", "{out}", "--gird", "20"],
        code: 1,
        expect: &["'--gird'", "--grid"],
    },
    Case {
        name: "zero threads",
        src: Src::Coaster,
        args: &["assess", "{ship}", "--out", "{out}", "--threads", "0"],
        code: 1,
        expect: &["`--threads`", "found 0"],
    },
    Case {
        // 100000 threads would exhaust the machine before any work is done.
        name: "absurd thread count",
        src: Src::Coaster,
        args: &["assess", "{ship}", "--out", "{out}", "--threads", "100000"],
        code: 1,
        expect: &["`--threads`", "found 100000", "256"],
    },
    Case {
        name: "negative basin height",
        src: Src::Coaster,
        args: &["basin", "{ship}", "--height=-1", "--out", "{out}/basin.csv"],
        code: 1,
        expect: &["`--height`", "-1"],
    },
    Case {
        name: "criteria of a ship with nan",
        src: Src::Edit(&[("lpp_m = 45.0", "lpp_m = nan")]),
        args: &["criteria", "{ship}"],
        code: 1,
        expect: &["`hull.lpp_m`", "NaN"],
    },
    Case {
        name: "output under a regular file",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "{tmp}/ship.toml/sub",
            "--grid",
            "20",
            "--duration",
            "50",
        ],
        code: 2,
        expect: &[
            "cannot create output directory",
            "ship.toml/sub`",
            "Not a directory",
        ],
    },
    Case {
        name: "output is a regular file",
        src: Src::Coaster,
        args: &["assess", "{ship}", "--out", "{tmp}/ship.toml"],
        code: 1,
        expect: &["ship.toml`", "is not a directory"],
    },
    Case {
        name: "output in /proc",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "/proc/capsize-test",
            "--grid",
            "20",
            "--duration",
            "50",
        ],
        code: 2,
        expect: &["cannot create output directory `/proc/capsize-test`"],
    },
    Case {
        name: "read-only output directory",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "/proc/self",
            "--grid",
            "20",
            "--duration",
            "50",
        ],
        code: 2,
        expect: &["cannot write in output directory `/proc/self`"],
    },
    // Issue 23 item 8: the IMO roll-period coefficient C = 0.373 + 0.023 B/d - 0.043 Lwl/100 is
    // -1.70 at Lwl = 5000 m; its sign was dropped (T_n = 32 s, "survives up to 77.7 m").
    Case {
        name: "negative IMO roll-period coefficient",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--set",
            "hull.lwl_m=5000",
        ],
        code: 1,
        expect: &["`hull.lwl_m` = 5000", "-1.6974", "not positive"],
    },
    // Issue 23 item 8: a 1000 s wave period gave a limiting height of 117 km.
    Case {
        name: "wave period far outside any sea",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--set",
            "waves.period_s=1000",
        ],
        code: 1,
        expect: &["`waves.period_s`", "between 1 and 40 s", "1000"],
    },
    Case {
        name: "diagram period far outside any sea",
        src: Src::Coaster,
        args: &[
            "diagram",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--periods",
            "5,1000",
        ],
        code: 1,
        expect: &["`--periods`", "between 1 and 40 s", "1000"],
    },
    // Issue 23 item 9: raw control characters in `name` reached the terminal and the HTML.
    Case {
        name: "control characters in the ship name",
        src: Src::Edit(&[("name = \"", "name = \"\\u001b[2J\\u0007")]),
        args: RUN,
        code: 1,
        expect: &["`name` contains the control character U+001B"],
    },
    // Issue 23 items 3 and 4: a 1 MB name delayed SIGTERM by 9.8 s in the rendering.
    Case {
        name: "overlong ship name",
        src: Src::Edit(&[(
            "name = \"",
            "name = \"xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx",
        )]),
        args: RUN,
        code: 1,
        expect: &["`name` is ", "bytes long", "at most 200 bytes"],
    },
    // Issue 23 item 3: the width of [-9e307, 9e307] overflows to infinity; the run was accepted
    // and looped for ever in the plotting code, and the first SIGTERM was swallowed.
    Case {
        name: "roll range whose width overflows",
        src: Src::Edit(&[(
            "roll_range_rad = [-2.0, 2.0]",
            "roll_range_rad = [-9e307, 9e307]",
        )]),
        args: RUN,
        code: 1,
        expect: &[
            "`basin.roll_range_rad`",
            "[-3.1416, 3.1416] rad",
            "[-9e307, 9e307]",
        ],
    },
    Case {
        name: "rate range beyond any roll rate",
        src: Src::Edit(&[(
            "rate_range_rad_s = [-2.0, 2.0]",
            "rate_range_rad_s = [-1e300, 1e300]",
        )]),
        args: RUN,
        code: 1,
        expect: &[
            "`basin.rate_range_rad_s`",
            "[-100.0000, 100.0000] rad/s",
            "[-1e300, 1e300]",
        ],
    },
    Case {
        name: "roll range too narrow for its cells",
        src: Src::Edit(&[(
            "roll_range_rad = [-2.0, 2.0]",
            "roll_range_rad = [0.5, 0.5000000000001]",
        )]),
        args: RUN,
        code: 1,
        expect: &["`basin.roll_range_rad`", "too narrow for 20 cells"],
    },
    // Issue 23 item 9: wind values of 1e308 overflowed the wind lever and ended in exit 2
    // "internal error" from the weather picture.
    Case {
        name: "wind pressure that overflows the wind lever",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--set",
            "wind.pressure_pa=1e308",
        ],
        code: 1,
        expect: &["`wind.pressure_pa` = 1e308", "not a finite length"],
    },
    Case {
        name: "wind area that overflows the wind lever",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--set",
            "wind.lateral_area_m2=1e308",
        ],
        code: 1,
        expect: &["`wind.lateral_area_m2`", "not a finite length"],
    },
    // Issue 23 item 9: an overflowing roll moment was named "`excitation moment m0`", a
    // quantity no ship file has.
    Case {
        name: "excitation that overflows the roll moment",
        src: Src::Coaster,
        args: &[
            "assess",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--set",
            "waves.excitation_per_height=1e308",
        ],
        code: 1,
        expect: &["`waves.excitation_per_height`", "M0 = inf N m"],
    },
    // Issue 23 item 9: a period or a sweep value listed twice was computed twice.
    Case {
        name: "duplicate diagram periods",
        src: Src::Coaster,
        args: &[
            "diagram",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--periods",
            "5,6,5",
        ],
        code: 1,
        expect: &["`--periods` lists 5 twice"],
    },
    Case {
        name: "duplicate sweep values",
        src: Src::Coaster,
        args: &[
            "sweep",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--set",
            "hull.kg_m=3,3.2,3",
        ],
        code: 1,
        expect: &["`--set hull.kg_m` lists 3 twice"],
    },
    // Session 22 audit: polar wrote duplicate rows for a heading or speed given twice, and a
    // frequency ratio whose period leaves 1 to 40 s was blamed on `waves.period_s`, a key the
    // user never wrote.
    Case {
        name: "duplicate polar headings",
        src: Src::Coaster,
        args: &[
            "polar",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--headings",
            "90,90",
        ],
        code: 1,
        expect: &["`--headings` lists 90 twice"],
    },
    Case {
        name: "a frequency ratio beyond ocean-wave periods",
        src: Src::Coaster,
        args: &[
            "diagram",
            "{ship}",
            "--out",
            "{out}",
            "--grid",
            "20",
            "--duration",
            "50",
            "--frequency-ratios",
            "100",
        ],
        code: 1,
        expect: &["`--frequency-ratios` 100", "outside 1 to 40 s"],
    },
];

/// Write the case's ship file into `tmp` and return its path.
fn make_ship(case: &Case, tmp: &Path) -> PathBuf {
    let path = tmp.join("ship.toml");
    match &case.src {
        Src::Coaster => fs::write(&path, coaster45()).expect("write ship"),
        Src::Edit(edits) => {
            let mut text = coaster45();
            for (from, to) in *edits {
                assert!(
                    text.contains(from),
                    "{}: `{from}` not in coaster45.toml",
                    case.name
                );
                text = text.replacen(from, to, 1);
            }
            fs::write(&path, text).expect("write ship");
        }
        Src::Raw(bytes) => fs::write(&path, bytes).expect("write ship"),
        Src::Missing => {}
        Src::Directory => fs::create_dir(&path).expect("make directory"),
    }
    path
}

fn run_case(case: &Case, tmp: &Path, ship: &Path, out: &Path) -> Output {
    let args: Vec<String> = case
        .args
        .iter()
        .map(|a| {
            a.replace("{ship}", &ship.display().to_string())
                .replace("{out}", &out.display().to_string())
                .replace("{tmp}", &tmp.display().to_string())
        })
        .collect();
    bin()
        .args(&args)
        .current_dir(tmp)
        .output()
        .expect("the binary runs")
}

fn check_answer(case: &Case, o: &Output, variant: &str) {
    let err = stderr(o);
    assert_eq!(
        o.status.code(),
        Some(case.code),
        "{} ({variant}): exit code; stderr:\n{err}",
        case.name
    );
    assert!(
        !err.contains("panicked"),
        "{} ({variant}) panicked:\n{err}",
        case.name
    );
    assert!(
        err.contains("error: "),
        "{} ({variant}): no error line:\n{err}",
        case.name
    );
    for frag in case.expect {
        assert!(
            err.contains(frag),
            "{} ({variant}): stderr lacks {frag:?}:\n{err}",
            case.name
        );
    }
    assert!(
        o.stdout.is_empty(),
        "{} ({variant}): stdout should be empty on error, got:\n{}",
        case.name,
        String::from_utf8_lossy(&o.stdout)
    );
}

/// The table of bad inputs (docs/ship-file.md ranges): exit code, message, no panic, no output touched.
#[test]
fn bad_input_table() {
    assert!(CASES.len() >= 25, "the issue asks for at least 25 cases");
    for case in CASES {
        let tmp = tempfile::tempdir().expect("temp dir");
        let ship = make_ship(case, tmp.path());
        let ship_before = fs::read(&ship).ok();
        let uses_out = case.args.iter().any(|a| a.contains("{out}"));

        // Variant 1: the output directory does not exist and must not be created.
        let out = tmp.path().join("out");
        let o = run_case(case, tmp.path(), &ship, &out);
        check_answer(case, &o, "fresh output");
        assert!(!out.exists(), "{}: created {}", case.name, out.display());

        // Variant 2: an earlier run's file is there and must stay byte-identical, alone.
        if uses_out {
            fs::create_dir(&out).expect("make out");
            fs::write(out.join("survivability.csv"), b"earlier run\n").expect("sentinel");
            let before = snapshot(&out);
            let o = run_case(case, tmp.path(), &ship, &out);
            check_answer(case, &o, "earlier output");
            assert_same(&snapshot(&out), &before, case.name);
        }
        // Nothing else appeared beside the ship file, and the ship file is untouched.
        let names: Vec<String> = fs::read_dir(tmp.path())
            .expect("read tmp")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .filter(|n| n != "out")
            .collect();
        let expected: Vec<String> = if matches!(case.src, Src::Missing) {
            vec![]
        } else {
            vec!["ship.toml".into()]
        };
        assert_eq!(names, expected, "{}: stray files", case.name);
        assert_eq!(
            fs::read(&ship).ok(),
            ship_before,
            "{}: ship file",
            case.name
        );
    }
}

fn small_assess(ship: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "assess".to_string(),
        ship.display().to_string(),
        "--out".into(),
        out.display().to_string(),
        "--quiet".into(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    bin().args(&args).output().expect("the binary runs")
}

/// No file whose name starts with '.' (the staging folders of the writer) in `dir` but the
/// manifest of `assess`.
fn assert_no_temporaries(dir: &Path) {
    for e in fs::read_dir(dir).expect("read dir") {
        let name = e.expect("entry").file_name().to_string_lossy().into_owned();
        assert!(
            !name.starts_with('.') || name == ".capsize-manifest.json",
            "temporary left: {name}"
        );
    }
}

/// docs/cli.md: an interrupted run leaves no partial file and the earlier run's files whole;
/// the exit status follows the shell convention, 128 + the signal number.
#[test]
fn interrupt_keeps_earlier_results() {
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let tmp = tempfile::tempdir().expect("temp dir");
        let out = tmp.path().join("out");
        let ship = ship_path("coaster45.toml");
        let first = small_assess(&ship, &out, &["--grid", "20", "--duration", "50"]);
        assert!(first.status.success(), "{}", stderr(&first));
        let before = snapshot(&out);
        assert_eq!(
            before.len(),
            20,
            "11 basin pictures, 8 other files (report.html, timings.json; weather.png: the ship gives `[wind]`) and the manifest"
        );

        // The paper's grid and duration without the early exit: tens of seconds of work, far
        // more than the wait below (with the exit the whole assessment takes under a second).
        let child = bin()
            .args(["assess", &ship.display().to_string(), "--out"])
            .arg(&out)
            .args([
                "--grid",
                "200",
                "--duration",
                "2000",
                "--no-early-exit",
                "--quiet",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        std::thread::sleep(Duration::from_millis(1000));
        let killed = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .expect("kill runs");
        assert!(killed.success(), "kill {signal}");
        let o = child.wait_with_output().expect("wait");
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{signal}: {err}");
        assert!(err.contains("interrupted"), "{signal}: {err}");
        assert!(!err.contains("panicked"), "{signal}: {err}");
        assert_same(&snapshot(&out), &before, signal);
        assert_no_temporaries(&out);
    }
}

/// An interrupt is honoured inside one large basin, not only between basins: a 2000 x 2000
/// basin of 2000 s (minutes of work without the early exit) stops well within a second of
/// SIGINT (bound 1.5 s: the machine may be loaded), with status 130 and no file written.
#[test]
fn interrupt_inside_one_large_basin_is_prompt() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let csv = tmp.path().join("basin.csv");
    let ship = ship_path("coaster45.toml");
    let child = bin()
        .args([
            "basin",
            &ship.display().to_string(),
            "--height",
            "2",
            "--out",
        ])
        .arg(&csv)
        .args(["--grid", "2000", "--no-early-exit", "--quiet"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    std::thread::sleep(Duration::from_millis(1500));
    let sent = std::time::Instant::now();
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let o = child.wait_with_output().expect("wait");
    let waited = sent.elapsed().as_secs_f64();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(waited < 1.5, "exit {waited:.3} s after SIGINT");
    assert!(!csv.exists(), "nothing written");
}

/// Unmounts a test file system when dropped, even when the test fails.
struct Mount(PathBuf);

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// docs/cli.md: a full disk is an I/O failure (exit 2) with a clear message, and it must not
/// leave a mix of new and earlier files. Needs a small tmpfs, so it runs only where `mount` is
/// permitted (root in the project's container) and says so when it skips.
#[test]
fn full_disk_is_exit_2_and_keeps_earlier_results() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let disk = tmp.path().join("disk");
    fs::create_dir(&disk).expect("mount point");
    // 1 MiB: room for a one-height run (about 650 kB, 360 kB of it report.html with its embedded
    // pictures), not for the 11-height run's 1.75 MB beside it.
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=1m", "tmpfs"])
        .arg(&disk)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here (not root?)");
        return;
    }
    let _guard = Mount(disk.clone());
    let out = disk.join("out");
    let ship = ship_path("coaster45.toml");
    let grid = ["--grid", "20", "--duration", "50"];
    let first = small_assess(&ship, &out, &[&grid[..], &["--heights", "0"]].concat());
    assert!(first.status.success(), "{}", stderr(&first));
    let before = snapshot(&out);
    assert_eq!(
        before.len(),
        10,
        "one basin picture, 8 other files (report.html, timings.json; weather.png: the ship gives `[wind]`) and the manifest"
    );

    let o = small_assess(&ship, &out, &grid);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert!(err.contains("cannot write"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_same(&snapshot(&out), &before, "full disk");
    assert_no_temporaries(&out);
}

fn read_summary(dir: &Path) -> serde_json::Value {
    let text = fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// The `warning: ` lines of stderr.
fn stderr_warnings(o: &Output) -> Vec<String> {
    stderr(o)
        .lines()
        .filter_map(|l| l.strip_prefix("warning: "))
        .map(str::to_string)
        .collect()
}

/// Warnings are never silent: every one printed on stderr is in summary.json `warnings` and
/// the other way round; an Ikeda range (B/d = 9.0 / 1.8 = 5, above the regression's 4.5)
/// and a coarse step (above T/50, below the T/20 limit) each give one.
#[test]
fn warnings_reach_stderr_and_summary() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let ship = tmp.path().join("wide.toml");
    fs::write(
        &ship,
        coaster45().replacen("draft_m = 2.6", "draft_m = 1.8", 1),
    )
    .expect("write ship");
    let out = tmp.path().join("out");
    // T_n of this hull is about 8.9 s: T/50 = 0.178 s < 0.25 s < T/20 = 0.445 s.
    let o = small_assess(
        &ship,
        &out,
        &[
            "--grid",
            "20",
            "--duration",
            "50",
            "--time-step",
            "0.25",
            "--heights",
            "0,1",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = stderr_warnings(&o);
    let summary = read_summary(&out);
    let recorded: Vec<String> = summary["warnings"]
        .as_array()
        .expect("`warnings` is a list")
        .iter()
        .map(|w| w.as_str().expect("warning text").to_string())
        .collect();
    let ikeda = |w: &String| w.contains("B/d = 5.0000") && w.contains("outside");
    let step = |w: &String| w.contains("`basin.time_step_s` = 0.25 s is coarse");
    for (what, pred) in [
        ("ikeda", &ikeda as &dyn Fn(&String) -> bool),
        ("step", &step),
    ] {
        assert!(
            printed.iter().any(pred),
            "{what} not on stderr: {printed:?}"
        );
        assert!(
            recorded.iter().any(pred),
            "{what} not in summary: {recorded:?}"
        );
    }
    let mut a = printed.clone();
    let mut b = recorded.clone();
    a.sort();
    b.sort();
    assert_eq!(a, b, "stderr and summary.json list the same warnings");
}

/// summary.json holds what is needed to repeat a run: the program version, the resolved ship
/// and the basin settings; a second run from those settings alone, on another thread count,
/// gives a byte-identical survivability.csv.
#[test]
fn run_repeats_from_its_summary() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let first = tmp.path().join("first");
    let ship = ship_path("coaster45.toml");
    let o = small_assess(
        &ship,
        &first,
        &[
            "--grid",
            "24x18",
            "--duration",
            "60",
            "--heights",
            "0,1.5,2.5",
            "--threads",
            "1",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = read_summary(&first);
    assert_eq!(s["version"].as_str(), Some(env!("CARGO_PKG_VERSION")));
    // Resolved inputs in SI units: coaster45.toml's lpp_m and its 90 deg heading in rad.
    assert_eq!(s["ship"]["hull"]["lpp_m"].as_f64(), Some(45.0));
    let heading = s["ship"]["waves"]["heading_rad"].as_f64().expect("heading");
    assert!(
        (heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
        "{heading}"
    );

    let basin = &s["ship"]["basin"];
    let grid: Vec<u64> = basin["grid"]
        .as_array()
        .expect("grid")
        .iter()
        .map(|v| v.as_u64().expect("count"))
        .collect();
    assert_eq!(grid, [24, 18]);
    let num = |v: &serde_json::Value| v.as_f64().expect("number").to_string();
    let heights: Vec<String> = s["ship"]["waves"]["heights_m"]
        .as_array()
        .expect("heights")
        .iter()
        .map(num)
        .collect();
    assert_eq!(heights, ["0", "1.5", "2.5"]);
    let again = tmp.path().join("again");
    let o = small_assess(
        &ship,
        &again,
        &[
            "--grid",
            &format!("{}x{}", grid[0], grid[1]),
            "--duration",
            &num(&basin["duration_s"]),
            "--time-step",
            &num(&basin["time_step_s"]),
            "--heights",
            &heights.join(","),
            "--threads",
            "2",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let a = fs::read(first.join("survivability.csv")).expect("first csv");
    let b = fs::read(again.join("survivability.csv")).expect("second csv");
    assert_eq!(a, b, "survivability.csv differs between the two runs");
    assert_eq!(
        read_summary(&again)["ship"],
        s["ship"],
        "same resolved inputs"
    );
}

/// One way to damage a ship file.
#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    /// Replace the n-th number with this text.
    ReplaceNumber(usize, String),
    FlipChar(usize, char),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let number = prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:?}")),
        (-1e3..1e3f64).prop_map(|v| format!("{v}")),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("-1".to_string()),
        Just("0".to_string()),
        Just("1e308".to_string()),
        Just("-1e-308".to_string()),
        Just("99999999999".to_string()),
    ];
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), number).prop_map(|(i, v)| Mutation::ReplaceNumber(i, v)),
        (
            any::<usize>(),
            prop::sample::select(vec!['[', ']', '=', '"', '.', '-', 'x', '#', '\n', ',', '0'])
        )
            .prop_map(|(i, c)| Mutation::FlipChar(i, c)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    // An earlier truncation may have left nothing, or no number, to mutate.
    if text.is_empty() {
        return String::new();
    }
    let lines: Vec<&str> = text.lines().collect();
    match m {
        Mutation::DeleteLine(i) => {
            let i = i % lines.len();
            lines
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != i)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n")
        }
        Mutation::DuplicateLine(i) => {
            let i = i % lines.len();
            let mut v = lines.clone();
            v.insert(i, lines[i]);
            v.join("\n")
        }
        Mutation::ReplaceNumber(i, value) => {
            // Maximal runs of digits, '.', 'e' and signs that start with a digit.
            let bytes = text.as_bytes();
            let mut spans = Vec::new();
            let mut k = 0;
            while k < bytes.len() {
                if bytes[k].is_ascii_digit() {
                    let s = k;
                    while k < bytes.len()
                        && (bytes[k].is_ascii_digit() || b".eE+-".contains(&bytes[k]))
                    {
                        k += 1;
                    }
                    spans.push((s, k));
                } else {
                    k += 1;
                }
            }
            let Some(&(s, e)) = spans.get(i % spans.len().max(1)) else {
                return text.to_string();
            };
            format!("{}{}{}", &text[..s], value, &text[e..])
        }
        Mutation::FlipChar(i, c) => {
            let chars: Vec<char> = text.chars().collect();
            let i = i % chars.len();
            chars
                .iter()
                .enumerate()
                .map(|(k, &x)| if k == i { *c } else { x })
                .collect()
        }
        Mutation::Truncate(i) => text.chars().take(i % (text.len() + 1)).collect(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Mutated example ships either load (and build a roll model or fail with an error) or
    /// are refused with an error; nothing panics (proptest reports a panic as a failure).
    #[test]
    fn mutated_ship_files_never_panic(
        file in prop::sample::select(vec!["coaster45.toml", "coaster52.toml", "imo3_exact.toml"]),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let mut text = fs::read_to_string(ship_path(file)).expect("example ship");
        for m in &mutations {
            text = apply(&text, m);
        }
        match capsize::ship::parse_str(&text, "mutated.toml") {
            Ok(ship) => {
                if let Err(e) = capsize::roll::RollModel::build(&ship) {
                    prop_assert!(!e.to_string().is_empty());
                    prop_assert_eq!(e.exit_code(), 1, "build error is an input error: {}", e);
                }
            }
            Err(e) => {
                prop_assert!(e.to_string().contains("mutated.toml"), "message names the file: {}", e);
                prop_assert_eq!(e.exit_code(), 1, "{}", e);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Issue 23: outputs as one transaction, bounded inputs, refused impossible models.

/// The small multi-condition run of these tests: ships/box_barge.toml lists three
/// `[[condition]]`, each written into its own folder (about 0.5 s on the 2-core machine).
fn barge_run(ship: &Path, out: &Path, heights: &str, extra: &[&str]) -> Command {
    let mut c = bin();
    c.arg("assess")
        .arg(ship)
        .arg("--out")
        .arg(out)
        .args([
            "--grid",
            "20",
            "--duration",
            "50",
            "--heights",
            heights,
            "--no-search",
            "--quiet",
        ])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

/// A snapshot without `timings.json` (wall times differ between two runs of the same inputs by
/// design, docs/cli.md) and without capsize's own staging folders.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    snapshot(dir)
        .into_iter()
        .filter(|(k, _)| {
            !k.ends_with("timings.json")
                && !k.ends_with(".capsize.lock")
                && !k.contains(".capsize-staging-")
        })
        .collect()
}

/// The staging folders (`.capsize-staging-*`) anywhere under `dir`.
fn stagings(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        let Ok(entries) = fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                if e.file_name()
                    .to_string_lossy()
                    .starts_with(".capsize-staging-")
                {
                    found.push(p);
                } else {
                    todo.push(p);
                }
            }
        }
    }
    found
}

const BARGE_FOLDERS: [&str; 3] = ["light", "half_load", "full_load"];

/// Issue 23 item 1: an error in a later condition of a multi-condition `assess` (here `--set
/// hull.kg_m=4.1`, which the second condition's GZ fit refuses) used to leave the first
/// folder with the new results; now all conditions are written together or not at all, so every
/// file is byte-identical to the earlier run, and the message says so.
#[test]
fn later_condition_error_leaves_every_earlier_result() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    let ship = ship_path("box_barge.toml");
    let first = barge_run(&ship, &out, "0,1", &[]).output().expect("runs");
    assert!(first.status.success(), "{}", stderr(&first));
    let before = snapshot(&out);
    let o = barge_run(&ship, &out, "0,1.5", &["--set", "hull.kg_m=4.1"])
        .output()
        .expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("condition \"Half load\""), "{err}");
    assert!(
        err.contains("no output was written: the 3 conditions are written together"),
        "{err}"
    );
    assert!(o.stdout.is_empty(), "nothing printed as if written");
    assert_same(&snapshot(&out), &before, "kg_m=4.1");
}

/// Issue 23 item 1: a condition name whose folder would pass the 255-byte limit of file names
/// failed with exit 2 at write time, after the first conditions' folders had been replaced. Now it
/// is an input error (exit 1) naming `condition[2].name`, found before any work; nothing changes.
#[test]
fn overlong_condition_name_is_refused_before_any_work() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    let text = fs::read_to_string(ship_path("box_barge.toml")).expect("box_barge");
    assert!(text.contains("name = \"Full load\""));
    let long = "F".repeat(300);
    let ship = tmp.path().join("barge.toml");
    fs::write(
        &ship,
        text.replacen("name = \"Full load\"", &format!("name = \"{long}\""), 1),
    )
    .expect("write ship");
    let first = barge_run(&ship_path("box_barge.toml"), &out, "0,1", &[])
        .output()
        .expect("runs");
    assert!(first.status.success(), "{}", stderr(&first));
    let before = snapshot(&out);
    let o = barge_run(&ship, &out, "0,1.5", &[]).output().expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("`condition[2].name` is 300 bytes long"),
        "{err}"
    );
    assert_same(&snapshot(&out), &before, "long condition name");
}

/// Issue 23 items 1 and 9: fault injection. A multi-condition `assess` over an earlier result is
/// killed at 6 moments spread over its run (computation, rendering, staging, renaming) by SIGINT,
/// SIGTERM and SIGKILL. Every time, each folder holds either exactly the earlier results or
/// exactly the new ones, and all three folders agree (one transaction). SIGINT/SIGTERM before the
/// end exit 130/143 with every earlier file byte-identical and no staging folder left. After a
/// SIGKILL a staging folder may remain; the next run completes or removes it before it works, and
/// then leaves none. Heights differ between the two runs (0,1 then 0,1.5) so that the old and
/// new results differ in every folder.
///
/// The kill moments are fractions of a reference run's wall time. Other tests of this binary run
/// beside it, so a later run can be much faster than the reference one (a CI run had 11 of 18
/// finish before their signal): a run that finishes first halves the fractions that follow and is
/// tried again, up to three times per signal, so that every signal interrupts at least three runs.
#[test]
fn killed_multi_condition_assess_keeps_results_whole() {
    let ship = ship_path("box_barge.toml");
    let tmp = tempfile::tempdir().expect("temp dir");
    // The two complete states, for reference.
    let old_dir = tmp.path().join("old");
    let new_dir = tmp.path().join("new");
    let o = barge_run(&ship, &old_dir, "0,1", &[])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", stderr(&o));
    let start = std::time::Instant::now();
    let o = barge_run(&ship, &new_dir, "0,1.5", &[])
        .output()
        .expect("runs");
    let run_ms = start.elapsed().as_millis() as u64;
    assert!(o.status.success(), "{}", stderr(&o));
    let old = results(&old_dir);
    let new = results(&new_dir);
    let folder = |all: &BTreeMap<String, Vec<u8>>, f: &str| -> BTreeMap<String, Vec<u8>> {
        all.iter()
            .filter(|(k, _)| k.starts_with(&format!("{f}/")))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect()
    };
    for f in BARGE_FOLDERS {
        assert_ne!(folder(&old, f), folder(&new, f), "{f}: the runs differ");
    }
    let mut outcomes: BTreeMap<&str, usize> = BTreeMap::new();
    for (signal, code) in [("-INT", 130), ("-TERM", 143), ("-KILL", -1)] {
        // Delays are 10 ms + k/8 of the reference run, times `scale`.
        let mut scale = 1.0f64;
        let mut retries = 0;
        let mut stopped = 0;
        let mut k = 0u64;
        let mut attempt = 0;
        while k < 6 {
            attempt += 1;
            let out = tmp.path().join(format!("out{signal}{attempt}"));
            fs::create_dir(&out).expect("out");
            for f in BARGE_FOLDERS {
                fs::create_dir(out.join(f)).expect("folder");
            }
            for (name, bytes) in snapshot(&old_dir) {
                fs::write(out.join(name), bytes).expect("copy");
            }
            let child = barge_run(&ship, &out, "0,1.5", &[]).spawn().expect("spawn");
            let delay = 10 + (k as f64 * run_ms as f64 * scale / 8.0) as u64;
            std::thread::sleep(Duration::from_millis(delay));
            let _ = Command::new("kill")
                .args([signal, &child.id().to_string()])
                .status();
            let sent = std::time::Instant::now();
            let o = child.wait_with_output().expect("wait");
            // Issue 23 item 3: every signal stops the run within a second, rendering included.
            let waited = sent.elapsed().as_secs_f64();
            assert!(
                waited < 1.0,
                "{signal} {k}: exit {waited:.3} s after the signal"
            );
            let err = stderr(&o);
            assert!(!err.contains("panicked"), "{signal} {k}: {err}");
            let now = results(&out);
            let whole_old = now == old;
            let whole_new = now == new;
            let state = match (o.status.code(), signal) {
                (Some(0), _) => {
                    assert!(whole_new, "{signal} {k}: finished, so the new results");
                    "finished"
                }
                (Some(c), "-INT" | "-TERM") => {
                    assert_eq!(c, code, "{signal} {k}: {err}");
                    assert!(err.contains("no output was written"), "{err}");
                    assert!(whole_old, "{signal} {k}: earlier results byte-identical");
                    assert!(stagings(&out).is_empty(), "{signal} {k}: staging left");
                    "interrupted"
                }
                (None, "-KILL") => {
                    // Either state whole, or in the middle of the renames with a committed
                    // journal that the next run completes.
                    if !(whole_old || whole_new) {
                        assert!(
                            !stagings(&out).is_empty(),
                            "{signal} {k}: mixed folders without a journal to complete them"
                        );
                    }
                    // The next run recovers first, then writes its own results whole.
                    let again = barge_run(&ship, &out, "0,1.5", &[]).output().expect("runs");
                    assert!(again.status.success(), "{}", stderr(&again));
                    assert_eq!(results(&out), new, "{signal} {k}: after the next run");
                    assert!(stagings(&out).is_empty(), "{signal} {k}: staging left");
                    "killed"
                }
                (c, _) => panic!("{signal} {k}: unexpected status {c:?}: {err}"),
            };
            *outcomes.entry(state).or_default() += 1;
            if state == "finished" && retries < 3 {
                // The signal came after the end: this run was faster than the reference one.
                // Try the same kill point again, earlier in the run.
                retries += 1;
                scale *= 0.5;
                continue;
            }
            if state != "finished" {
                stopped += 1;
            }
            k += 1;
        }
        // The kill points are spread over the first 5/8 of the run: most land before its end.
        assert!(
            stopped >= 3,
            "{signal}: only {stopped} of {attempt} runs stopped by the signal: {outcomes:?}"
        );
    }
    eprintln!("outcomes: {outcomes:?}");
}

/// Issue 23 item 6: `assess` removed every `basin_H*m.png` and `probability_Hs*m.png` of its
/// output folder that it did not write this time, a user's own files included. Now it removes only
/// the files its manifest says an earlier run wrote: the user's picture and notes stay, the earlier
/// run's 1 m picture (not computed again) goes.
#[test]
fn assess_removes_only_files_it_wrote_before() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    let ship = ship_path("coaster45.toml");
    let grid = ["--grid", "10", "--duration", "20", "--no-search"];
    let first = small_assess(&ship, &out, &[&grid[..], &["--heights", "0,1"]].concat());
    assert!(first.status.success(), "{}", stderr(&first));
    fs::write(out.join("basin_H9.00m.png"), b"the user's own picture").expect("user file");
    fs::write(out.join("probability_Hs2.00m.png"), b"another").expect("user file");
    let o = small_assess(&ship, &out, &[&grid[..], &["--heights", "0"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !out.join("basin_H1.00m.png").exists(),
        "the earlier run's own"
    );
    assert_eq!(
        fs::read(out.join("basin_H9.00m.png")).expect("kept"),
        b"the user's own picture"
    );
    assert!(out.join("probability_Hs2.00m.png").exists());
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("basin_H1.00m.png"), "{said}");
}

/// Issue 23 item 9: a regular-wave run into the folder of an irregular-sea run left its
/// `stochastic.csv` and probability maps beside results they no longer belong to. The manifest
/// of the first run lists them, so the second removes them.
#[test]
fn a_regular_run_removes_the_earlier_irregular_sea_files() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    let jonswap = ship_path("coaster52_jonswap.toml");
    let grid = [
        "--grid",
        "10",
        "--duration",
        "30",
        "--no-search",
        "--heights",
        "0,1",
    ];
    let first = small_assess(&jonswap, &out, &grid);
    assert!(first.status.success(), "{}", stderr(&first));
    assert!(out.join("stochastic.csv").is_file());
    assert!(out.join("probability_Hs1.00m.png").is_file());
    let text = fs::read_to_string(&jonswap).expect("ship");
    let regular = tmp.path().join("regular.toml");
    fs::write(
        &regular,
        text.replacen("spectrum = \"jonswap\"", "spectrum = \"regular\"", 1)
            .replacen("gamma = 3.3\n", "", 1)
            .replacen("realisations = 20\n", "", 1)
            .replacen("seed = 1\n", "", 1)
            .replacen("components = 200\n", "", 1)
            .lines()
            .filter(|l| !l.starts_with("peak_period_s"))
            .collect::<Vec<_>>()
            .join("\n"),
    )
    .expect("write ship");
    let o = small_assess(&regular, &out, &grid);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!out.join("stochastic.csv").exists(), "stale stochastic.csv");
    assert!(!out.join("probability_Hs1.00m.png").exists());
}

/// Issue 23 item 6: a ship file named `.toml` or `..toml` made the default output folder
/// `capsize-out/.toml` (hidden) or `capsize-out/.` (the parent of every other ship's folder,
/// whose files the stale-picture removal then deleted). Leading dots are dropped from the stem.
#[test]
fn default_output_folder_of_a_dot_named_ship() {
    let tmp = tempfile::tempdir().expect("temp dir");
    for (file, folder) in [(".toml", "toml"), ("..toml", "ship")] {
        fs::write(tmp.path().join(file), coaster45()).expect("ship");
        let o = bin()
            .args([
                "assess",
                file,
                "--grid",
                "10",
                "--duration",
                "20",
                "--heights",
                "0",
                "--no-search",
                "--quiet",
            ])
            .current_dir(tmp.path())
            .output()
            .expect("runs");
        assert!(o.status.success(), "{}", stderr(&o));
        let dir = tmp.path().join("capsize-out").join(folder);
        assert!(
            dir.join("summary.json").is_file(),
            "{file}: {}",
            dir.display()
        );
    }
    assert!(!tmp.path().join("capsize-out/summary.json").exists());
    assert!(!tmp.path().join("summary.json").exists());
}

/// Issue 23 item 5: `roll.quadratic_damping` = 3e8 / 4e8 / 6e8 at the default 0.05 s step gave
/// 848 / 651 / 452 safe cells of a 40 x 40 basin at H = 1 m, exit 0 with only a warning, where a
/// stable step (0.005 s) gives 984 / 1001 / 1002: RK4 was unstable at the basin's larger roll
/// rates, so decaying trajectories blew up and counted as capsized. Now the run is refused
/// (exit 1, naming the key and the largest stable step), and at that step the basin agrees with
/// the fine step to 1 % of its safe cells.
#[test]
fn quadratic_damping_past_the_rk4_limit_is_refused() {
    let ship = ship_path("coaster45.toml");
    let safe_cells = |q: &str, dt: Option<&str>| -> (Option<i32>, String, Option<u64>) {
        let mut c = bin();
        c.arg("basin")
            .arg(&ship)
            .args([
                "--height",
                "1",
                "--grid",
                "40",
                "--duration",
                "100",
                "--json",
            ])
            .args([
                "--out",
                "-",
                "--set",
                &format!("roll.quadratic_damping={q}"),
            ]);
        if let Some(dt) = dt {
            c.args(["--time-step", dt]);
        }
        let o = c.output().expect("runs");
        let cells = serde_json::from_slice::<serde_json::Value>(&o.stdout)
            .ok()
            .and_then(|v| v["safe_cells"].as_u64());
        (o.status.code(), stderr(&o), cells)
    };
    for (q, fine) in [("3e8", 984u64), ("4e8", 1001), ("6e8", 1002)] {
        let (code, err, _) = safe_cells(q, None);
        assert_eq!(code, Some(1), "{q}: {err}");
        assert!(err.contains("`roll.quadratic_damping`"), "{err}");
        let step = err
            .split("of at most ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .expect("the message gives the stable step")
            .to_string();
        let (code, err, cells) = safe_cells(q, Some(&step));
        assert_eq!(code, Some(0), "{q} at {step} s: {err}");
        let cells = cells.expect("safe_cells");
        assert!(
            cells.abs_diff(fine) * 100 <= fine,
            "{q}: {cells} safe cells at the suggested {step} s, {fine} at 0.005 s"
        );
        let (_, _, check) = safe_cells(q, Some("0.005"));
        assert_eq!(check, Some(fine), "{q}: the fine-step reference");
    }
}

/// Issue 23 item 4: a 100M-cell grid passed the grid check ("about 0.9 GB") although `assess`
/// keeps every basin of the run (5.2 GB with 4 heights), and exhaustion aborted (exit 134).
/// Now the whole run is estimated before any work and refused above the bound (exit 1, the
/// estimate in the message, nothing written); the same run on a small grid passes the same bound.
#[test]
fn memory_is_estimated_for_the_whole_run_and_bounded() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    let ship = ship_path("coaster45.toml");
    let o = small_assess(
        &ship,
        &out,
        &[
            "--grid",
            "10000",
            "--heights",
            "0,1,2,3",
            "--max-memory-gb",
            "4",
        ],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    // 4 real + 1 IMO basins + the search's bound + the one being computed, 10 bytes per cell.
    assert!(
        err.contains("10000 x 10000 cells with 4 height(s)"),
        "{err}"
    );
    assert!(err.contains("needs about 70.02 GB"), "{err}");
    assert!(err.contains("`--max-memory-gb`"), "{err}");
    assert!(!out.exists(), "nothing written");
    // Without the search: (5 + 1) basins of 1e8 cells, 10 bytes each, and the pictures.
    let o = small_assess(
        &ship,
        &out,
        &[
            "--grid",
            "10000",
            "--heights",
            "0,1,2,3",
            "--no-search",
            "--max-memory-gb",
            "4",
        ],
    );
    assert!(stderr(&o).contains("needs about 6.02 GB"), "{}", stderr(&o));
    // Three conditions: the largest condition's basins plus every condition's pictures.
    let o = small_assess(
        &ship_path("box_barge.toml"),
        &out,
        &[
            "--grid",
            "5000",
            "--heights",
            "0,1",
            "--no-search",
            "--max-memory-gb",
            "1",
        ],
    );
    let err = stderr(&o);
    assert!(err.contains("`assess` of 3 condition(s)"), "{err}");
    assert!(err.contains("needs about 1.04 GB"), "{err}");
    let o = small_assess(
        &ship,
        &out,
        &["--grid", "20", "--duration", "50", "--max-memory-gb", "4"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Studies keep every case's basins in one cache: the sum over the cases (2 sweep cases and
    // 17 diagram periods of (11 + 1 + 64) basins of 1e8 cells), plus one basin in work.
    for (args, expect) in [
        (
            vec!["sweep", "--set", "hull.kg_m=3,3.1"],
            "`sweep` of 2 case(s) on 10000 x 10000 cells needs about 153.00 GB",
        ),
        (
            vec!["diagram"],
            "`diagram` of 17 period(s) on 10000 x 10000 cells needs about 1293.00 GB",
        ),
    ] {
        let o = bin()
            .arg(args[0])
            .arg(&ship)
            .args(&args[1..])
            .args([
                "--grid",
                "10000",
                "--max-memory-gb",
                "1",
                "--quiet",
                "--out",
            ])
            .arg(tmp.path().join("study"))
            .output()
            .expect("runs");
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains(expect), "{}", stderr(&o));
    }
    assert!(!tmp.path().join("study").exists(), "nothing written");
    let o = small_assess(&ship, &out, &["--grid", "20", "--max-memory-gb", "-1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("`--max-memory-gb` must be a positive"));
}

/// Issue 23 item 4: an allocation that fails (here under a 400 MB address-space limit, with the
/// estimate's bound lifted) ended in Rust's abort (SIGABRT, exit 134). Now it is exit 2 with a
/// message, and no file is written.
#[test]
fn allocation_failure_is_exit_2_with_a_message() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let csv = tmp.path().join("big.csv");
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 400000 && exec {} basin {} --height 1 --grid 6000 --duration 1 --quiet --max-memory-gb 100 --out {}",
            env!("CARGO_BIN_EXE_capsize"),
            ship_path("coaster45.toml").display(),
            csv.display()
        ))
        .output()
        .expect("sh runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("error: out of memory: could not allocate"),
        "{err}"
    );
    assert!(err.contains("no output was written"), "{err}");
    assert!(!csv.exists());
}

/// Issue 23 item 4: `simulate --realisations` had no cap (1e8 aborted under a 6 GB limit), and
/// the height lists and the ship file's size none either. Each is now an input error naming the
/// flag or key and the limit.
#[test]
fn realisations_height_lists_and_file_size_are_capped() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    let jonswap = ship_path("coaster52_jonswap.toml");
    let run = |args: &[&str]| {
        let o = bin()
            .args(args)
            .arg("--out")
            .arg(&out)
            .output()
            .expect("runs");
        (o.status.code(), stderr(&o))
    };
    let j = jonswap.display().to_string();
    let (code, err) = run(&[
        "simulate",
        &j,
        "--height",
        "1",
        "--realisations",
        "100000000",
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("`--realisations` must be at most 100000; found 100000000"),
        "{err}"
    );
    // Within the count cap, the memory of roll.csv (steps x runs x 3 numbers) is the bound.
    let (code, err) = run(&[
        "simulate",
        &j,
        "--height",
        "1",
        "--realisations",
        "100000",
        "--duration",
        "10000",
        "--max-memory-gb",
        "8",
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("`simulate` of 100000 run(s)"), "{err}");
    assert!(err.contains("needs about 1920.01 GB"), "{err}");
    let c45 = ship_path("coaster45.toml").display().to_string();
    let many: String = (0..10_001)
        .map(|i| format!("{}", i as f64 * 0.01))
        .collect::<Vec<_>>()
        .join(",");
    let (code, err) = run(&["assess", &c45, "--heights", &many, "--quiet"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("`--heights` lists 10001 values; at most 10000"),
        "{err}"
    );
    let big = tmp.path().join("big.toml");
    let mut text = coaster45();
    text.push_str(&format!("# {}\n", "x".repeat(5 << 20)));
    fs::write(&big, text).expect("write");
    let o = bin()
        .args(["criteria", &big.display().to_string()])
        .output()
        .expect("runs");
    let (code, err) = (o.status.code(), stderr(&o));
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("larger than 4 MiB"), "{err}");
    assert!(!out.exists());
}

/// Issue 23 item 9: every command panicked (exit 101) when stdout was `/dev/full`. Writing
/// stdout is an I/O failure like any other: exit 2 with a message naming standard output.
#[test]
fn a_full_stdout_is_exit_2_not_a_panic() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let c45 = ship_path("coaster45.toml").display().to_string();
    let out = tmp.path().join("out").display().to_string();
    let small = ["--grid", "10", "--duration", "20", "--quiet"];
    let commands: Vec<Vec<&str>> = vec![
        vec!["criteria", &c45],
        vec!["criteria", &c45, "--json"],
        vec!["coefficients", &c45],
        vec!["basin", &c45, "--height", "1", "--out", "-"],
        vec![
            "assess",
            &c45,
            "--heights",
            "0",
            "--no-search",
            "--out",
            &out,
        ],
        vec!["simulate", &c45, "--height", "1", "--out", &out],
        vec!["man"],
        vec!["completions", "bash"],
    ];
    for args in commands {
        let full = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let mut c = bin();
        c.args(&args);
        if !matches!(args[0], "criteria" | "coefficients" | "man" | "completions") {
            c.args(small);
        }
        let o = c.stdout(full).output().expect("runs");
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(err.contains("No space left on device"), "{args:?}: {err}");
    }
}

/// Issue 23 item 9: `coefficients` gave the GZ-fit warnings only inside its table on stdout
/// (or its JSON), not as the `warning: ` lines on stderr every other command prints, so a
/// `coefficients --json > model.json` showed none. box_barge's "Full load" fit misses the
/// table's area 0-30 by 18.5 %.
#[test]
fn coefficients_prints_the_gz_fit_warnings_on_stderr() {
    let o = bin()
        .arg("coefficients")
        .arg(ship_path("box_barge.toml"))
        .args(["--condition", "Full load", "--json"])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", stderr(&o));
    let warnings = stderr_warnings(&o);
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with("gz fit: for `area_0_30`") && w.contains("-18.5 %")),
        "{warnings:?}"
    );
}

/// Issue 23 item 9: `merge` accepted a partial result whose numbers or case values had been
/// edited after the shard wrote them (only the study and the inputs were hashed). Each partial
/// now carries the SHA-256 of its results; an edit anywhere in them is refused (exit 1, naming
/// the file), and the untouched shards still merge.
#[test]
fn merge_refuses_edited_partial_results() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let ship = ship_path("coaster45.toml").display().to_string();
    let mut parts = Vec::new();
    for i in 0..2 {
        let dir = tmp.path().join(format!("s{i}"));
        let o = bin()
            .args([
                "sweep",
                &ship,
                "--set",
                "hull.kg_m=3.0,3.2",
                "--heights",
                "0,1",
            ])
            .args(["--grid", "10", "--duration", "20", "--no-search", "--quiet"])
            .args(["--shard", &format!("{i}/2"), "--out"])
            .arg(&dir)
            .output()
            .expect("runs");
        assert!(o.status.success(), "{}", stderr(&o));
        parts.push(dir);
    }
    let merge = |out: &str| {
        bin()
            .arg("merge")
            .args(&parts)
            .arg("--out")
            .arg(tmp.path().join(out))
            .output()
            .expect("runs")
    };
    let o = merge("whole");
    assert!(o.status.success(), "{}", stderr(&o));
    let file = parts[1].join("partial.json");
    let original = fs::read_to_string(&file).expect("partial");
    // Change the first number in the results, then (separately) the case's swept value.
    fn first_number(v: &mut serde_json::Value) -> Option<&mut serde_json::Value> {
        match v {
            serde_json::Value::Number(_) => Some(v),
            serde_json::Value::Array(a) => a.iter_mut().find_map(first_number),
            serde_json::Value::Object(o) => o.values_mut().find_map(first_number),
            _ => None,
        }
    }
    let mut edited: serde_json::Value = serde_json::from_str(&original).expect("JSON");
    let n = first_number(&mut edited["results"]).expect("a number in the results");
    *n = serde_json::json!(n.as_f64().expect("number") + 1.0);
    fs::write(&file, edited.to_string()).expect("write");
    let o = merge("edited");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("do not match their `results_sha256`"), "{err}");
    assert!(err.contains("s1/partial.json"), "{err}");
    assert!(!tmp.path().join("edited").exists());
    let tampered = original.replacen("3.2", "3.3", 1);
    assert_ne!(tampered, original);
    fs::write(&file, &tampered).expect("write");
    let o = merge("edited");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
}
