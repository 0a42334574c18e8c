//! Tests of a lever that changes with the passing wave (`Equation::wave_gz`): the linear
//! Mathieu threshold, kernel agreement, and the certified early exit on parametric basins, in
//! head seas and in an oblique sea with a wave moment too.

use super::tests::{assert_same, exit_matches_full, nondim, with};
use super::*;
use crate::roll::equation::WaveRestoring;

/// dGZ = -h c1 cos(theta) phi on four phase samples: the lever's GM is (1 - h) c1 with the
/// crest amidships (theta = 0) and (1 + h) c1 in the trough.
fn mathieu_wave(h: f64, c1: f64) -> WaveRestoring {
    WaveRestoring {
        samples: (0..4)
            .map(|j| vec![-h * c1 * (std::f64::consts::FRAC_PI_2 * j as f64).cos()])
            .collect(),
    }
}

/// Largest |phi| over the steps of the time window [t0, t1) of an RK4 trajectory.
fn amplitude(t: &[[f64; 2]], dt: f64, t0: f64, t1: f64) -> f64 {
    t.iter()
        .enumerate()
        .filter(|(k, _)| (t0..t1).contains(&((*k + 1) as f64 * dt)))
        .map(|(_, s)| s[0].abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_linear_mathieu_threshold_is_h_equal_four_zeta_at_twice_the_natural_frequency() {
    // phi'' + 2 zeta omega_n phi' + omega_n^2 (1 - h cos(omega_e t)) phi = 0 with omega_n = 1,
    // zeta = 0.05, omega_e = 2 omega_n, no wave moment. First-order theory (the Ince-Strutt
    // principal region; e.g. Nayfeh & Mook, Nonlinear Oscillations, 1979, ch. 5): the motion
    // grows like exp(sigma t), sigma = omega_n (h / 4 - zeta), so it grows above h = 4 zeta =
    // 0.2 and decays below. h = 0.25 gives sigma = +0.0125 1/s, h = 0.15 gives -0.0125 1/s:
    // over 400 s a factor e^(+-5) = 148 or 1/148. Checked: the amplitude ratio between the
    // windows [0, 50) s and [400, 450) s against exp(sigma 400 s) within a factor 2 (the
    // first-order rate, the windows' phase), and the sign of growth on both sides of 4 zeta.
    let zeta = 0.05;
    let integ = Integration {
        duration: 450.0,
        dt: 0.05,
    };
    for (h, grows) in [(0.25, true), (0.15, false), (0.21, true), (0.19, false)] {
        let eq = Equation {
            wave_gz: Some(mathieu_wave(h, 1.0)),
            ..nondim(2.0 * zeta, 0.0, vec![1.0], 10.0, 0.0, 2.0)
        };
        let t = rk4_trajectory(&eq, 0.01, 0.0, &integ).unwrap();
        let dt = time_grid(&eq, &integ).unwrap().dt;
        let a0 = amplitude(&t, dt, 0.0, 50.0);
        let a1 = amplitude(&t, dt, 400.0, 450.0);
        let ratio = a1 / a0;
        assert_eq!(ratio > 1.0, grows, "h = {h}: amplitude ratio {ratio}");
        let sigma: f64 = h / 4.0 - zeta;
        let expected = (sigma * 400.0).exp();
        if (h - 4.0 * zeta).abs() > 0.03 {
            assert!(
                ratio / expected < 2.0 && expected / ratio < 2.0,
                "h = {h}: ratio {ratio}, first-order theory {expected}"
            );
        }
    }
}

#[test]
fn a_zero_change_of_gz_in_waves_changes_no_cell_of_a_forced_basin() {
    // A restoring table of zero dGZ holds the calm coefficients scaled by the same operations:
    // every stage reads the same numbers, so the forced basin is bit for bit the calm-lever
    // one, with and without the early exits, on the lane and scalar kernels.
    let eq = nondim(0.1, 0.05, vec![1.0, -1.0], 1.0, 0.08, 0.85);
    let zero = Equation {
        wave_gz: Some(WaveRestoring {
            samples: vec![vec![0.0, 0.0]; 5],
        }),
        ..eq.clone()
    };
    let grid = Grid {
        n_phi: 30,
        n_rate: 30,
        phi_range: [-1.0, 1.0],
        rate_range: [-1.0, 1.0],
    };
    let integ = Integration {
        duration: 200.0,
        dt: 0.05,
    };
    for opts in [Options::full(), Options::default()] {
        let a = compute_with(&eq, &grid, &integ, &opts, &Silent).unwrap();
        let b = compute_with(&zero, &grid, &integ, &opts, &Silent).unwrap();
        assert_same(&a, &b, "zero dGZ");
    }
}

#[test]
fn parametric_basins_keep_the_early_exit_exact_and_the_kernels_equal() {
    // Three parametric cases at omega_e = 2 (twice the natural frequency: the principal region),
    // capsize at |phi| = 1:
    // - a hardening lever x + 0.5 x^3, 20 % linear damping (threshold h = 4 zeta = 0.4), GM
    //   swinging by +-50 %: the upright state is unstable and the motion saturates on the
    //   period-2 (subharmonic) parametric response, which the exit must certify (the hardening
    //   detunes the growing motion out of the region; found by a scan of damping, swing and
    //   hardening, where most saturating cases certify it);
    // - the softening lever x - x^3 with 40 % damping and a +-15 % swing, far below the
    //   threshold (upright stable), in head seas and under a small beam moment on top. Nearer
    //   the threshold the parametric swing slows the decay (rate omega_n (zeta - h / 4) at
    //   exact tuning), the probes do not settle within the run and nothing is certified: the
    //   basin is then integrated in full, still exact.
    // Early exit against full integration cell for cell (lane and scalar kernels), and every
    // instruction set against the scalar kernel.
    let grid = Grid {
        n_phi: 30,
        n_rate: 30,
        phi_range: [-1.0, 1.0],
        rate_range: [-1.0, 1.0],
    };
    let integ = Integration {
        duration: 300.0,
        dt: 0.05,
    };
    let wave = |h: f64, c3: f64| WaveRestoring {
        samples: (0..8)
            .map(|j| {
                let c = (std::f64::consts::FRAC_PI_4 * j as f64).cos();
                vec![-h * c, c3 * h * c]
            })
            .collect(),
    };
    let cases = [
        (0.2, vec![1.0, 0.5], wave(0.5, 0.0), 0.0, Some(2)),
        (0.4, vec![1.0, -1.0], wave(0.15, 0.3), 0.0, Some(1)),
        (0.4, vec![1.0, -1.0], wave(0.15, 0.3), 0.02, None),
    ];
    for (b1, gz, wave, f, period) in cases {
        let eq = Equation {
            wave_gz: Some(wave),
            ..nondim(b1, 0.0, gz.clone(), 1.0, f, 2.0)
        };
        let (regions, fast, full) = exit_matches_full(&eq, &grid, &integ);
        assert!(regions >= 1, "{gz:?}, F = {f}: nothing certified");
        assert!(fast < full, "{gz:?}, F = {f}: {fast} vs {full} point-steps");
        if let Some(p) = period {
            let b = compute_with(&eq, &grid, &integ, &Options::default(), &Silent).unwrap();
            let periods: Vec<usize> = b.traps.unwrap().regions.iter().map(|r| r.period).collect();
            assert!(
                periods.contains(&p),
                "{gz:?}: periods {periods:?}, expected {p}"
            );
        }
        // Full integration (no exits) on every kernel: the basins' `with` helper.
        let scalar = with(&eq, &grid, &integ, Kernel::Scalar, false);
        for isa in [Isa::Avx512, Isa::Avx2, Isa::Baseline] {
            if isa.available() {
                let lanes = with(&eq, &grid, &integ, Kernel::Lanes(isa), false);
                assert_same(&scalar, &lanes, "lanes vs scalar, parametric");
            }
        }
    }
}

#[test]
fn the_gz_change_makes_a_head_sea_basin_erode_where_the_calm_lever_is_safe() {
    // Without a wave moment the calm-lever basin is the unforced one; with GM swinging by
    // +-60 % at omega_e = 2 omega_n (far above 4 zeta = 0.4) the upright state is unstable
    // and cells near it capsize or settle on the parametric response: fewer safe cells.
    let grid = Grid {
        n_phi: 24,
        n_rate: 24,
        phi_range: [-1.0, 1.0],
        rate_range: [-1.0, 1.0],
    };
    let integ = Integration {
        duration: 300.0,
        dt: 0.05,
    };
    let calm = nondim(0.1, 0.0, vec![1.0, -1.0], 1.0, 0.0, 2.0);
    let wavy = Equation {
        wave_gz: Some(mathieu_wave(0.6, 1.0)),
        ..calm.clone()
    };
    let a = compute_with(&calm, &grid, &integ, &Options::default(), &Silent).unwrap();
    let b = compute_with(&wavy, &grid, &integ, &Options::default(), &Silent).unwrap();
    assert!(
        b.safe_cells < a.safe_cells,
        "{} vs {} safe cells",
        b.safe_cells,
        a.safe_cells
    );
    let mid = (grid.n_rate / 2) * grid.n_phi + grid.n_phi / 2;
    assert!(a.safe[mid]);
}

/// The roll equation of the Series 60 hull (`ships/series60.toml`, its lever in waves from
/// `[geometry]`) in bow seas, mu = 150 deg, at 12.9 kn in waves of T = 8.838 s (lambda = Lpp,
/// 140.8 m along the ship), H = 8 m: omega_e = 1.007 rad/s = 1.985 omega_w (the principal
/// parametric region, h_w = 0.288 > 4 zeta_w = 0.119; `capsize coefficients`), with a wave
/// moment M0 = 4.77e5 N m (ship-length factor 0.15).
fn series60_bow_seas() -> Equation {
    let text = include_str!("../../ships/series60.toml")
        .replace("speed_kn = 0.0 ", "speed_kn = 12.9 ")
        .replace(
            "heading_deg = 90.0",
            "heading_deg = 150.0\nperiod_s = 8.838",
        );
    let ship = crate::ship::parse_str(&text, "series60.toml").expect("the ship file");
    let model = crate::roll::RollModel::build(&ship).expect("its roll model");
    assert_eq!(
        model.wave_restoring.as_ref().map(|w| w.crest_phase),
        Some(-std::f64::consts::FRAC_PI_2)
    );
    model
        .equation(crate::roll::Which::Real, 8.0)
        .expect("the hull floats on the wave")
}

#[test]
fn an_oblique_sea_with_a_lever_keeps_the_exit_exact_and_the_sign_of_the_quarter_period_matters() {
    // Series 60 in bow seas (above), 24 x 32 cells of 0.125 rad x 0.0625 rad/s (dyadic, so
    // mirrored centres are exact negatives), 200 s.
    // 1. The certified early exit equals full integration cell for cell (lane and scalar
    //    kernels) with the moment and the lever in waves acting together, for the crest
    //    amidships at omega_e t = -pi/2 (the physical phase, docs/method.md 14.1) and at +pi/2
    //    (the other sign: the 16 samples rotated by 8, half a period).
    // 2. The claim that the safe area does not depend on that sign (a mirror argument) fails:
    //    phi -> -phi maps the equation with +M0 to the one with -M0 and the same lever, which is
    //    the other sign's equation half an encounter period later; the basin is taken at t = 0,
    //    so the two signs' basins are mirror images only of each other at starting phases half
    //    a period apart. Measured: 490 safe cells of 768 at -pi/2, 424 at +pi/2 (and 458 with the
    //    crest amidships at t = 0, the phase before the correction). Checked: the counts within
    //    5 cells of those, the two signs more than 50 apart, and the mirror identity itself
    //    exactly (the -M0 basin is the mirror of the +M0 one, cell for cell).
    let eq = series60_bow_seas();
    assert!(eq.m0 > 4.0e5 && eq.m0 < 5.5e5, "M0 {}", eq.m0);
    let grid = Grid {
        n_phi: 24,
        n_rate: 32,
        phi_range: [-1.5, 1.5],
        rate_range: [-1.0, 1.0],
    };
    let integ = Integration {
        duration: 200.0,
        dt: 0.05,
    };
    let rotated = |by: usize| {
        let mut w = eq.wave_gz.clone().expect("a lever in waves");
        w.samples.rotate_left(by);
        Equation {
            wave_gz: Some(w),
            ..eq.clone()
        }
    };
    let other = rotated(8);
    let before = rotated(12);
    let full = |e: &Equation| compute_with(e, &grid, &integ, &Options::full(), &Silent).unwrap();
    let mut counts = Vec::new();
    for (what, e) in [
        ("-pi/2", &eq),
        ("+pi/2", &other),
        ("crest at t = 0", &before),
    ] {
        let (regions, fast, slow) = exit_matches_full(e, &grid, &integ);
        eprintln!("crest amidships at {what}: {regions} regions, point-steps {fast} / {slow}");
        counts.push(full(e).safe_cells);
    }
    eprintln!("safe cells {counts:?}");
    // Within 5 cells of the measured counts (a libm of another platform may move a cell or two
    // of the fractal boundary); the two signs differ by 66, far beyond that.
    for (got, want) in counts.iter().zip([490usize, 424, 458]) {
        assert!(got.abs_diff(want) <= 5, "safe cells {counts:?}");
    }
    assert!(counts[0].abs_diff(counts[1]) > 50, "safe cells {counts:?}");
    // The mirror identity: -M0 with the same lever is the +M0 basin turned by (phi, rate) ->
    // (-phi, -rate), exactly.
    let a = full(&eq);
    let b = full(&Equation {
        m0: -eq.m0,
        ..eq.clone()
    });
    let n = a.safe.len();
    assert!((0..n).all(|i| a.safe[i] == b.safe[n - 1 - i]));
}
