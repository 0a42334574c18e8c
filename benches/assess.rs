//! Wall time of the default assessment (issue goal: under 10 s on a 2-core machine):
//! `ships/coaster45.toml` as shipped, 11 wave heights, 200 x 200 grid, 2000 s, dt 0.05 s,
//! real ship per height plus the IMO minimum ship in calm water, on all cores.
//! Run with `cargo bench --bench assess`.

use std::path::Path;

use capsize::basin::BasinCache;
use capsize::monitor::Silent;
use capsize::roll::RollModel;
use capsize::study::assess;

use criterion::{Criterion, criterion_group, criterion_main};

fn default_assess(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/coaster45.toml");
    let ship = capsize::ship::load(&path).expect("the default ship loads");
    let model = RollModel::build(&ship).expect("the default ship has a roll model");
    let mut group = c.benchmark_group("assess");
    group.sample_size(10);
    group.measurement_time(std::time::Duration::from_secs(30));
    group.bench_function("coaster45_default_11_heights_200x200_2000s", |b| {
        b.iter(|| {
            // A fresh cache each time: every basin is computed, nothing reused.
            let mut cache = BasinCache::new();
            let a = assess::assess(&ship, &model, &mut cache, &Silent).expect("assessment runs");
            assert_eq!(cache.computed, 12);
            a.survivability.rows.len()
        })
    });
    group.finish();
}

criterion_group!(benches, default_assess);
criterion_main!(benches);
