//! Speed of the basin engine (criterion): kernel throughput in RK4 point-steps per second, on
//! every instruction set this CPU offers and on the scalar reference kernel, and one 200 x 200
//! basin of the canonical comparison case (docs/method.md 12.1) at m0 = 1e6 and m0 = 0.
//!
//! Run: `cargo bench --bench basin`

use std::hint::black_box;
use std::time::Duration;

use capsize::basin::{self, Grid, Integration, Isa, Kernel, Options};
use capsize::roll::equation::Equation;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn canonical(m0: f64) -> Equation {
    basin::canonical_case(m0).0
}

/// Throughput: a forced case on a grid around upright where every cell stays safe for the whole
/// run, so every lane does useful work and the count of point-steps is exact.
fn kernel_throughput(c: &mut Criterion) {
    let eq = canonical(1e6);
    let grid = Grid {
        n_phi: 64,
        n_rate: 64,
        phi_range: [-0.2, 0.2],
        rate_range: [-0.1, 0.1],
    };
    let integ = Integration {
        duration: 200.0,
        dt: 0.1,
    };
    let steps = basin::compute(&eq, &grid, &integ)
        .expect("valid case")
        .point_steps;
    let mut group = c.benchmark_group("kernel_point_steps");
    group.throughput(Throughput::Elements(steps));
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(2));
    let mut kernels = vec![("scalar", Kernel::Scalar)];
    for (name, isa) in [
        ("avx512", Isa::Avx512),
        ("avx2", Isa::Avx2),
        ("baseline", Isa::Baseline),
    ] {
        if isa.available() {
            kernels.push((name, Kernel::Lanes(isa)));
        }
    }
    for (name, kernel) in kernels {
        let opts = Options {
            kernel,
            ..Options::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                basin::compute_with(
                    black_box(&eq),
                    &grid,
                    &integ,
                    &opts,
                    &capsize::monitor::Silent,
                )
                .expect("valid")
            })
        });
    }
    group.finish();
}

/// The canonical 200 x 200 basin, 2000 s at dt 0.1 (20 000 steps), on the default pool.
fn canonical_basin(c: &mut Criterion) {
    let grid = Grid {
        n_phi: 200,
        n_rate: 200,
        phi_range: [-1.5, 1.5],
        rate_range: [-0.8, 0.8],
    };
    let integ = Integration {
        duration: 2000.0,
        dt: 0.1,
    };
    let mut group = c.benchmark_group("canonical_200x200");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(4));
    for (name, m0) in [("m0_1e6", 1e6), ("m0_0", 0.0)] {
        let eq = canonical(m0);
        group.bench_function(name, |b| {
            b.iter(|| basin::compute(black_box(&eq), &grid, &integ).expect("valid"))
        });
    }
    group.finish();
}

// No plots: criterion's plotters backend needs system fonts, which a CI machine may lack.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = kernel_throughput, canonical_basin
}
criterion_main!(benches);
