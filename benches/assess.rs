//! Wall time of the default assessment (goal: under 1 s on a 2-core machine) with and without
//! the early exits (docs/method.md, "Early exit"): `ships/coaster45.toml` as shipped, 11 wave
//! heights, 200 x 200 grid, 2000 s, dt <= 0.05 s, real ship per height plus the IMO minimum
//! ship in calm water, on all cores. Before timing, prints the RK4 point-steps of the forced
//! basins in both modes and their ratio, and checks that both give the same safe cells.
//! (The configured heights only: the limit search, which `assess` adds by default, is not
//! part of it.)
//! Then the wall time of three whole commands, run as the binary (`interactive_studies`): the
//! default capsize `diagram` of `ships/coaster45.toml` (17 periods), the JONSWAP `assess` of
//! `ships/coaster52_jonswap.toml` on a 60 x 60 grid over 600 s, and the README's default
//! bilge-keel `sweep`.
//! Run with `cargo bench --bench assess`.

use std::path::Path;

use capsize::basin::{BasinCache, Options};
use capsize::monitor::Silent;
use capsize::roll::RollModel;
use capsize::ship::Ship;
use capsize::study::assess::{self, Assessment};

use criterion::{Criterion, criterion_group, criterion_main};

fn run(ship: &Ship, model: &RollModel, options: Options) -> Assessment {
    // A fresh cache each time: every basin is computed, nothing reused.
    let mut cache = BasinCache::with_options(options);
    let a = assess::assess(ship, model, &mut cache, &Silent, None).expect("assessment runs");
    assert_eq!(cache.computed(), 12);
    a
}

/// RK4 point-steps of the forced basins (H > 0) of an assessment.
fn forced_steps(a: &Assessment) -> u64 {
    a.records
        .iter()
        .filter(|r| r.wave_height_m > 0.0 && !r.reused)
        .map(|r| r.point_steps)
        .sum()
}

fn default_assess(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/coaster45.toml");
    let ship = capsize::ship::load(&path, &mut Default::default())
        .expect("the default ship loads")
        .conditions
        .remove(0)
        .ship;
    let model = RollModel::build(&ship).expect("the default ship has a roll model");

    let fast = run(&ship, &model, Options::default());
    let full = run(&ship, &model, Options::full());
    for (a, b) in fast.real.iter().zip(&full.real) {
        assert_eq!(a.safe, b.safe, "the early exit changed a cell");
    }
    let (sf, sn) = (forced_steps(&fast), forced_steps(&full));
    println!(
        "forced-basin RK4 point-steps: early exit {sf:.4e}, --no-early-exit {sn:.4e}, ratio {:.1}",
        sn as f64 / sf as f64
    );

    let mut group = c.benchmark_group("assess");
    group.sample_size(10);
    group.measurement_time(std::time::Duration::from_secs(20));
    group.bench_function("coaster45_default_11_heights_200x200_2000s", |b| {
        b.iter(|| {
            run(&ship, &model, Options::default())
                .survivability
                .rows
                .len()
        })
    });
    group.bench_function("coaster45_no_early_exit", |b| {
        b.iter(|| run(&ship, &model, Options::full()).survivability.rows.len())
    });
    group.finish();
}

/// The commands of `interactive_studies`, as run from the repository root (`--out` and
/// `--quiet` added).
const COMMANDS: [(&str, &[&str]); 3] = [
    (
        "diagram_coaster45_default",
        &["diagram", "ships/coaster45.toml"],
    ),
    (
        "assess_coaster52_jonswap_60x60_600s",
        &[
            "assess",
            "ships/coaster52_jonswap.toml",
            "--grid",
            "60",
            "--duration",
            "600",
        ],
    ),
    (
        "sweep_readme_bilge_keel",
        &[
            "sweep",
            "ships/coaster45.toml",
            "--set",
            "bilge_keel.breadth_ratio=0,0.02,0.04,0.06",
            "--heights",
            "0:20:2",
        ],
    ),
];

fn interactive_studies(c: &mut Criterion) {
    let bin = env!("CARGO_BIN_EXE_capsize");
    let root = env!("CARGO_MANIFEST_DIR");
    let out = tempfile::tempdir().expect("a temporary output directory");
    let mut group = c.benchmark_group("studies");
    // Tens of seconds each: criterion's minimum of 10 samples, one run per sample.
    group.sample_size(10);
    group.sampling_mode(criterion::SamplingMode::Flat);
    group.measurement_time(std::time::Duration::from_secs(1));
    for (name, args) in COMMANDS {
        let dir = out.path().join(name);
        group.bench_function(name, |b| {
            b.iter(|| {
                let status = std::process::Command::new(bin)
                    .args(args)
                    .arg("--out")
                    .arg(&dir)
                    .arg("--quiet")
                    .current_dir(root)
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::null())
                    .status()
                    .expect("the binary runs");
                assert!(status.success(), "{name} failed");
            })
        });
    }
    group.finish();
}

// No plots: criterion's plotters backend needs system fonts, which a CI machine may lack.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = default_assess, interactive_studies
}
criterion_main!(benches);
