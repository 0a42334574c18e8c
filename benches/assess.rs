//! Wall time of the default assessment (goal: under 1 s on a 2-core machine) with and without
//! the early exits (docs/method.md, "Early exit"): `ships/coaster45.toml` as shipped, 11 wave
//! heights, 200 x 200 grid, 2000 s, dt <= 0.05 s, real ship per height plus the IMO minimum
//! ship in calm water, on all cores. Before timing, prints the RK4 point-steps of the forced
//! basins in both modes and their ratio, and checks that both give the same safe cells.
//! (The configured heights only: the limit search, which `assess` adds by default, is not
//! part of it.)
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
    assert_eq!(cache.computed, 12);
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

// No plots: criterion's plotters backend needs system fonts, which a CI machine may lack.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = default_assess
}
criterion_main!(benches);
