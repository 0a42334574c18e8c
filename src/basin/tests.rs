//! Tests of the basin engine against docs/method.md section 6 (exact separatrix area, RK4 order,
//! symmetry, calm-water energy argument), the peer solver's masks, and kernel/thread invariance.

use super::*;
use proptest::prelude::*;

/// Undamped, unforced cubic oscillator with I = W = 1, GZ = phi - phi^3: phi_v = 1, natural
/// period 2 pi, separatrix area 2 sqrt(1/2) (4/3) (docs/method.md section 6).
fn cubic_undamped() -> Equation {
    Equation {
        inertia: 1.0,
        b1: 0.0,
        b2: 0.0,
        b3: 0.0,
        weight: 1.0,
        gz: OddPolynomial::new(vec![1.0, -1.0]),
        phi_v: 1.0,
        m0: 0.0,
        omega: 0.0,
        heel_moment: 0.0,
        flooding_angle: None,
        wave_gz: None,
    }
}

/// The canonical comparison case of docs/method.md 12.1.
fn canonical(m0: f64) -> Equation {
    super::canonical_case(m0).0
}

/// The canonical case's ranges on a smaller grid.
fn canonical_grid(n_phi: usize, n_rate: usize) -> Grid {
    Grid {
        n_phi,
        n_rate,
        ..super::canonical_case(0.0).1
    }
}

pub(super) fn with(
    eq: &Equation,
    grid: &Grid,
    integ: &Integration,
    kernel: Kernel,
    calm: bool,
) -> Basin {
    let opts = Options {
        kernel,
        calm_exit: calm,
        trap_exit: calm,
    };
    compute_with(eq, grid, integ, &opts, &Silent).expect("valid test case")
}

/// One step of 1 s.
fn unit_step() -> Integration {
    Integration {
        duration: 1.0,
        dt: 1.0,
    }
}

/// Bitwise equality of two basins, capsize times included.
pub(super) fn assert_same(a: &Basin, b: &Basin, what: &str) {
    assert_eq!(a.safe, b.safe, "{what}: safe flags differ");
    let ta: Vec<u64> = a.capsize_time.iter().map(|t| t.to_bits()).collect();
    let tb: Vec<u64> = b.capsize_time.iter().map(|t| t.to_bits()).collect();
    assert_eq!(ta, tb, "{what}: capsize times differ");
    assert_eq!(a.safe_cells, b.safe_cells, "{what}");
}

fn separatrix_area_error(n: usize) -> f64 {
    let eq = cubic_undamped();
    // Max rate on the separatrix: sqrt(2 P(1)) = sqrt(0.5) = 0.707; the grid covers it with room.
    let grid = Grid {
        n_phi: n,
        n_rate: n,
        phi_range: [-1.1, 1.1],
        rate_range: [-0.8, 0.8],
    };
    // 60 s is ~10 periods: a cell outside the separatrix by the energy of one cell (~1e-3)
    // leaves the saddle region (eigenvalue sqrt 2) within ln(1e3)/sqrt(2) + T/2 < 10 s.
    let integ = Integration {
        duration: 60.0,
        dt: 0.05,
    };
    let b = compute(&eq, &grid, &integ).unwrap();
    let exact = 2.0 * (0.5f64).sqrt() * 4.0 / 3.0;
    (b.safe_area() - exact).abs() / exact
}

#[test]
fn separatrix_area_matches_method_section_6() {
    // docs/method.md section 6: area 2 sqrt(W(-c3)/(2I)) (4/3) phi_v^3 = 1.885618 for I = W = 1.
    let e400 = separatrix_area_error(400);
    assert!(e400 < 0.005, "400 x 400 relative area error {e400}");
    // Refinement: the boundary error of a cell count falls with the cell size.
    let e50 = separatrix_area_error(50);
    let e100 = separatrix_area_error(100);
    assert!(
        e400 < e100 && e100 < e50,
        "errors 50/100/400: {e50} {e100} {e400}"
    );
}

#[test]
fn unforced_basin_is_symmetric_cell_by_cell() {
    // docs/method.md section 6: zero forcing => symmetric under (phi, rate) -> (-phi, -rate).
    // Dyadic cell sizes (1/16) make the mirrored centres exact negatives, so the trajectories
    // are exact mirrors in floating point and the symmetry must hold for every cell.
    for eq in [canonical(0.0), cubic_undamped()] {
        let grid = Grid {
            n_phi: 64,
            n_rate: 32,
            phi_range: [-2.0, 2.0],
            rate_range: [-1.0, 1.0],
        };
        let integ = Integration {
            duration: 300.0,
            dt: 0.1,
        };
        let b = compute(&eq, &grid, &integ).unwrap();
        let (np, nr) = (grid.n_phi, grid.n_rate);
        let mut mismatches = 0;
        for j in 0..nr {
            for i in 0..np {
                let a = j * np + i;
                let m = (nr - 1 - j) * np + (np - 1 - i);
                mismatches +=
                    usize::from(b.capsize_time[a].to_bits() != b.capsize_time[m].to_bits());
            }
        }
        assert_eq!(mismatches, 0);
        // Not a vacuous symmetry: both safe and capsized cells are present.
        assert!(
            b.safe_cells > 100 && b.safe_cells < np * nr - 100,
            "{}",
            b.safe_cells
        );
    }
}

/// Final-state error of RK4 after about 10 s against an analytic solution, for a step of at
/// most dt (forced: the step that divides the wave period, so the end time is n dt_used).
fn rk4_error(eq: &Equation, dt: f64, exact: impl Fn(f64) -> f64) -> f64 {
    let integ = Integration { duration: 10.0, dt };
    let time = time_grid(eq, &integ).unwrap();
    let traj = rk4_trajectory(eq, 0.0, 0.0, &integ).unwrap();
    let last = traj.last().unwrap();
    (last[0] - exact(time.n_steps as f64 * time.dt)).abs()
}

#[test]
fn rk4_is_fourth_order_on_linear_oscillators() {
    // docs/method.md section 6: the RK4 error falls 16x when dt halves. Analytic solutions:
    // x'' + x = 0, x(0) = 1 => cos t;  x'' + x = F cos(w t), x(0) = x'(0) = 0 =>
    // F (cos w t - cos t) / (1 - w^2) (the forced case also checks the cos, phase-0 forcing
    // table at half steps).
    let free = Equation {
        gz: OddPolynomial::new(vec![1.0]),
        phi_v: 1e9,
        ..cubic_undamped()
    };
    let integ = |dt| Integration { duration: 10.0, dt };
    let err_free = |dt: f64| {
        let traj = rk4_trajectory(&free, 1.0, 0.0, &integ(dt)).unwrap();
        (traj.last().unwrap()[0] - 10f64.cos()).abs()
    };
    let (f, w) = (0.5, 0.6);
    let forced = Equation {
        m0: f,
        omega: w,
        ..free.clone()
    };
    let exact = |t: f64| f * ((w * t).cos() - t.cos()) / (1.0 - w * w);
    for (name, e1, e2, e3) in [
        ("free", err_free(0.1), err_free(0.05), err_free(0.025)),
        (
            "forced",
            rk4_error(&forced, 0.1, exact),
            rk4_error(&forced, 0.05, exact),
            rk4_error(&forced, 0.025, exact),
        ),
    ] {
        for ratio in [e1 / e2, e2 / e3] {
            assert!(
                (14.0..18.0).contains(&ratio),
                "{name}: ratio {ratio} ({e1} {e2} {e3})"
            );
        }
    }
}

#[test]
fn calm_exit_changes_no_result() {
    // docs/method.md section 6: with damping >= 0 and no forcing, energy never rises. The exit must
    // leave every flag and capsize time unchanged; checked on undamped, linearly and
    // quadratically damped cases, a quintic GZ, and at the largest allowed step (T/20).
    let quintic = Equation {
        // GZ = phi (1 - 0.5 phi^2 - 0.5 phi^4): root at phi = 1.
        gz: OddPolynomial::new(vec![1.0, -0.5, -0.5]),
        b2: 0.02,
        ..cubic_undamped()
    };
    let light = Equation {
        b1: 0.005,
        ..cubic_undamped()
    };
    // Cubic damping (B3 phi'^3, docs/method.md 3.2): dE/dt = -(b1 + b2|v| + b3 v^2) v^2 <= 0.
    let cubic = Equation {
        b1: 0.002,
        b3: 0.03,
        ..cubic_undamped()
    };
    let grid = Grid {
        n_phi: 48,
        n_rate: 40,
        phi_range: [-1.2, 1.2],
        rate_range: [-1.0, 1.0],
    };
    let t_over_20 = 2.0 * std::f64::consts::PI / 20.0;
    let cases = [
        (cubic_undamped(), 0.05, grid),
        (cubic_undamped(), t_over_20, grid),
        (light, 0.1, grid),
        (quintic, t_over_20, grid),
        (cubic, t_over_20, grid),
        (canonical(0.0), 0.1, canonical_grid(40, 40)),
    ];
    for (i, (eq, dt, grid)) in cases.iter().enumerate() {
        let integ = Integration {
            duration: 400.0,
            dt: *dt,
        };
        let fast = with(eq, grid, &integ, Kernel::Auto, true);
        let full = with(eq, grid, &integ, Kernel::Auto, false);
        assert_same(&fast, &full, &format!("case {i}"));
        // The exit did fire: at least a third of the work is saved.
        assert!(
            fast.point_steps * 3 < full.point_steps * 2,
            "case {i}: {} vs {}",
            fast.point_steps,
            full.point_steps
        );
    }
}

#[test]
fn rk4_energy_rise_is_far_below_the_calm_margin() {
    // Justifies step::calm_margin. On undamped orbits up to 1e-4 below the separatrix energy,
    // at the largest allowed steps and over ~160 natural periods, the discrete energy
    // never rises above any earlier value of the same orbit by more than a twentieth of the
    // margin. (The exit test may see any state of the orbit, so this is the rise that matters.)
    let imo9 = Equation {
        // docs/method.md 2.2, five criteria, degree 9: phi_v = 0.68037.
        gz: OddPolynomial::new(vec![0.15, 10.126061, -96.342658, 327.57737, -363.40040]),
        phi_v: 0.680_37,
        ..cubic_undamped()
    };
    // Steps: T_n / 20 (the largest check_time_step allows) and 2 pi / (20 omega_max).
    let t20 = |eq: &Equation| 2.0 * std::f64::consts::PI / eq.gz.coefficients[0].sqrt() / 20.0;
    let stiff = |eq: &Equation| {
        let k = step::Prepared::new(eq, &time_grid(eq, &unit_step()).unwrap(), false);
        2.0 * std::f64::consts::PI / step::max_stiffness(&k.coef, eq.phi_v).sqrt() / 20.0
    };
    let cases = [
        (cubic_undamped(), t20(&cubic_undamped())),
        (cubic_undamped(), stiff(&cubic_undamped())),
        (imo9.clone(), stiff(&imo9)),
    ];
    for (eq, dt) in cases {
        let tn = 20.0 * t20(&eq);
        let integ = Integration {
            duration: 160.0 * tn,
            dt,
        };
        let k = step::Prepared::new(
            &eq,
            &time_grid(&eq, &Integration { duration: dt, dt }).unwrap(),
            false,
        );
        let margin = step::calm_margin(&k.coef, eq.phi_v, dt);
        let barrier = k.potential(eq.phi_v);
        let mut worst: f64 = 0.0;
        for frac in [0.5f64, 0.9, 0.99, 0.999, 0.9999] {
            // Start upright with energy frac * barrier.
            let v0 = (2.0 * frac * barrier).sqrt();
            let mut lowest = k.energy(0.0, v0);
            for s in rk4_trajectory(&eq, 0.0, v0, &integ).unwrap() {
                assert!(s[0].abs() < eq.phi_v, "escaped at energy fraction {frac}");
                let e = k.energy(s[0], s[1]);
                lowest = lowest.min(e);
                worst = worst.max((e - lowest) / barrier);
            }
        }
        assert!(
            worst < margin / 20.0,
            "energy rise {worst}, margin {margin}"
        );
    }
}

#[test]
fn thread_count_does_not_change_the_result() {
    // docs/method.md section 4, determinism: 1 and 3 threads give bit-identical basins.
    let eq = canonical(1e6);
    let grid = canonical_grid(60, 50);
    let integ = Integration {
        duration: 300.0,
        dt: 0.1,
    };
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| compute(&eq, &grid, &integ).unwrap())
    };
    let (one, three) = (run(1), run(3));
    assert_same(&one, &three, "1 vs 3 threads");
    assert_eq!(one.point_steps, three.point_steps);
    assert!(
        one.safe_cells > 0 && one.safe_cells < 3000,
        "{}",
        one.safe_cells
    );
}

fn read_peer_mask(text: &str) -> Vec<bool> {
    text.lines()
        .flat_map(|l| l.bytes().map(|b| b == b'1'))
        .collect()
}

#[test]
fn agrees_with_peer_c2_on_the_canonical_case() {
    // tests/data/README.md: peer_c2's masks; docs/method.md 12.1: 9275 and 16968 safe cells.
    let cases = [
        (
            1e6,
            include_str!("../../tests/data/peer_c2_imo3_m0_1e6.txt"),
            9275,
        ),
        (
            0.0,
            include_str!("../../tests/data/peer_c2_imo3_m0_0.txt"),
            16968,
        ),
    ];
    let integ = Integration {
        duration: 2000.0,
        dt: 0.1,
    };
    for (m0, text, peer_safe) in cases {
        let peer = read_peer_mask(text);
        assert_eq!(peer.len(), 40_000);
        assert_eq!(peer.iter().filter(|&&s| s).count(), peer_safe);
        let b = compute(&canonical(m0), &canonical_grid(200, 200), &integ).unwrap();
        let differ = peer.iter().zip(&b.safe).filter(|&(p, s)| p != s).count();
        // At least 99.9 % identical cells; the counts differ by no more than the differing cells.
        assert!(differ <= 40, "m0 = {m0}: {differ} cells differ");
        assert!(
            b.safe_cells.abs_diff(peer_safe) <= differ,
            "m0 = {m0}: {}",
            b.safe_cells
        );
    }
}

#[test]
fn capsize_time_is_the_end_of_the_first_step_beyond_phi_v() {
    // A cell starting beyond phi_v and moving outward capsizes on step 1: time = 1 dt. The
    // 1 x 1 grid's only centre is (phi, rate) = (1.1, 0.5) for the cubic (phi_v = 1).
    let grid = Grid {
        n_phi: 1,
        n_rate: 1,
        phi_range: [1.0, 1.2],
        rate_range: [0.4, 0.6],
    };
    let integ = Integration {
        duration: 10.0,
        dt: 0.05,
    };
    for kernel in [Kernel::Auto, Kernel::Scalar] {
        let b = with(&cubic_undamped(), &grid, &integ, kernel, true);
        assert_eq!(b.capsize_time, vec![0.05]);
        assert_eq!((b.safe_cells, b.point_steps), (0, 1));
    }
    // And the upright cell at rest is safe for the whole run: 200 steps integrated (undamped,
    // so it is also exited early: the energy 0 < the barrier; the exit fires after 32 steps).
    let rest = Grid {
        phi_range: [-0.1, 0.1],
        rate_range: [-0.1, 0.1],
        ..grid
    };
    let b = with(&cubic_undamped(), &rest, &integ, Kernel::Auto, true);
    assert_eq!(b.capsize_time, vec![f64::INFINITY]);
    assert_eq!((b.safe_cells, b.point_steps), (1, forcing::ROUND as u64));
}

#[test]
fn csv_has_the_highest_rate_on_top() {
    // docs/cli.md: one row per rate, top row = highest rate, roll columns low to high.
    let grid = Grid {
        n_phi: 3,
        n_rate: 2,
        phi_range: [-1.0, 1.0],
        rate_range: [-1.0, 1.0],
    };
    let safe = vec![true, false, false, false, false, true];
    let b = Basin {
        grid,
        integration: unit_step(),
        capsize_time: safe
            .iter()
            .map(|&s| if s { f64::INFINITY } else { 1.0 })
            .collect(),
        safe,
        safe_cells: 2,
        point_steps: 0,
        traps: None,
        probe_steps: 0,
    };
    assert_eq!(b.to_csv(), "0,0,1\n1,0,0\n");
    // Cell area (2/3) * (2/2); safe area = 2 cells.
    assert!((b.cell_area() - 2.0 / 3.0).abs() < 1e-15);
    assert!((b.safe_area() - 4.0 / 3.0).abs() < 1e-15);
    assert_eq!(intersection_cells(&b, &b), 2);
}

#[test]
fn time_step_check_limits_and_warnings() {
    // Canonical case: T_n = 2 pi sqrt(1.1e7 / (6.867e6 * 0.44226)) = 11.9579 s is shorter than
    // the forcing period 2 pi / 0.5254 = 11.9589 s: limit T/20 = 0.5979 s, warning above
    // T/50 = 0.2392 s.
    let eq = canonical(1e6);
    let check = |dt| {
        check_time_step(
            &eq,
            &Integration {
                duration: 100.0,
                dt,
            },
        )
    };
    assert_eq!(check(0.1).unwrap().len(), 0);
    assert_eq!(check(0.3).unwrap().len(), 1);
    match check(0.6) {
        Err(crate::Error::Input(msg)) => {
            assert!(
                msg.contains("`basin.time_step_s`") && msg.contains("0.5979"),
                "{msg}"
            );
        }
        other => panic!("expected an input error, got {other:?}"),
    }
    // Forcing period shorter than the natural one: omega = 2 => T = pi, limit 0.157 s.
    let fast_waves = Equation {
        omega: 2.0,
        ..canonical(1e6)
    };
    assert!(
        check_time_step(
            &fast_waves,
            &Integration {
                duration: 100.0,
                dt: 0.16
            }
        )
        .is_err()
    );
    assert!(
        check_time_step(
            &fast_waves,
            &Integration {
                duration: 100.0,
                dt: 0.15
            }
        )
        .is_ok()
    );
}

#[test]
fn invalid_inputs_are_input_errors_naming_the_key() {
    let integ = Integration {
        duration: 10.0,
        dt: 0.1,
    };
    let grid = canonical_grid(4, 4);
    let bad_inertia = Equation {
        inertia: -1.0,
        ..canonical(0.0)
    };
    let bad_grid = Grid { n_phi: 0, ..grid };
    let bad_range = Grid {
        phi_range: [1.0, -1.0],
        ..grid
    };
    let bad_dt = Integration { dt: 0.0, ..integ };
    for (err, key) in [
        (compute(&bad_inertia, &grid, &integ), "`roll.inertia_kg_m2`"),
        (compute(&canonical(0.0), &bad_grid, &integ), "`basin.grid`"),
        (
            compute(&canonical(0.0), &bad_range, &integ),
            "`basin.roll_range_rad`",
        ),
        (
            compute(&canonical(0.0), &grid, &bad_dt),
            "`basin.time_step_s`",
        ),
    ] {
        match err {
            Err(crate::Error::Input(msg)) => assert!(msg.contains(key), "{msg}"),
            other => panic!("expected an input error naming {key}, got {other:?}"),
        }
    }
}

/// A random equation with its natural period, for the kernel-equality property.
fn arb_case() -> impl Strategy<Value = (Equation, Grid, Integration)> {
    (
        0.5f64..2.0,                               // inertia
        0.5f64..2.0,                               // weight
        0.0f64..0.3,                               // b1 (zero included by the range start)
        -0.05f64..0.3,                             // b2 (some negative: exit off)
        prop_oneof![Just(0.0), -0.5f64..0.5],      // m0
        0.2f64..1.5,                               // omega
        prop::collection::vec(-1.0f64..0.5, 0..4), // c3, c5, ...
        0.5f64..1.5,                               // phi_v
        (1usize..24, 1usize..20),
        20.0f64..60.0,                       // steps per period
        prop_oneof![Just(0.0), 0.0f64..0.3], // b3 (half the cases without the cubic term)
    )
        .prop_map(
            |(i, w, b1, b2, m0, omega, rest, phi_v, (np, nr), per, b3)| {
                let mut c = vec![1.0];
                c.extend(rest);
                let eq = Equation {
                    inertia: i,
                    b1,
                    b2,
                    b3,
                    weight: w,
                    gz: OddPolynomial::new(c),
                    phi_v,
                    m0,
                    omega,
                    heel_moment: 0.0,
                    flooding_angle: None,
                    wave_gz: None,
                };
                let tn = 2.0 * std::f64::consts::PI * (i / w).sqrt();
                let tf = 2.0 * std::f64::consts::PI / omega;
                let t = if m0 != 0.0 { tn.min(tf) } else { tn };
                let grid = Grid {
                    n_phi: np,
                    n_rate: nr,
                    phi_range: [-1.6, 1.5],
                    rate_range: [-1.2, 1.3],
                };
                (
                    eq,
                    grid,
                    Integration {
                        duration: 150.0,
                        dt: t / per,
                    },
                )
            },
        )
        // Negative B2 with a small B3 can make the step unstable at the basin's rates, which
        // the basin refuses (`check_time_step_on`): such draws are no kernel comparison.
        .prop_filter("a step the basin accepts", |(eq, grid, integ)| {
            check_time_step_on(eq, integ, grid).is_ok()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// style.md: the fast kernel equals the scalar reference bit for bit, on every instruction
    /// set this CPU offers.
    #[test]
    fn lane_kernels_equal_the_scalar_kernel((eq, grid, integ) in arb_case(), calm in any::<bool>()) {
        let scalar = with(&eq, &grid, &integ, Kernel::Scalar, calm);
        for isa in [Isa::Avx512, Isa::Avx2, Isa::Baseline] {
            if !isa.available() {
                continue;
            }
            let lanes = with(&eq, &grid, &integ, Kernel::Lanes(isa), calm);
            prop_assert_eq!(&scalar.safe, &lanes.safe);
            let ts: Vec<u64> = scalar.capsize_time.iter().map(|t| t.to_bits()).collect();
            let tl: Vec<u64> = lanes.capsize_time.iter().map(|t| t.to_bits()).collect();
            prop_assert_eq!(ts, tl);
            prop_assert_eq!(scalar.point_steps, lanes.point_steps);
        }
    }
}

/// A forced case: full integration against the early exit, cell for cell and time for time,
/// on the lane and scalar kernels; returns (regions, point-steps with exit, without).
pub(super) fn exit_matches_full(
    eq: &Equation,
    grid: &Grid,
    integ: &Integration,
) -> (usize, u64, u64) {
    let full = compute_with(eq, grid, integ, &Options::full(), &Silent).unwrap();
    let fast = compute_with(eq, grid, integ, &Options::default(), &Silent).unwrap();
    assert_same(&fast, &full, "early exit vs full integration");
    let scalar = compute_with(
        eq,
        grid,
        integ,
        &Options {
            kernel: Kernel::Scalar,
            ..Options::default()
        },
        &Silent,
    )
    .unwrap();
    assert_same(&scalar, &full, "scalar early exit vs full integration");
    assert_eq!(scalar.point_steps, fast.point_steps);
    let regions = fast.traps.as_ref().map_or(0, |t| t.regions.len());
    (regions, fast.point_steps, full.point_steps)
}

/// The nondimensional forced oscillator x'' + b1 x' + b2 x'|x'| + GZ(x) = F cos(omega t)
/// (I = W = 1), capsize at `phi_v`.
pub(super) fn nondim(b1: f64, b2: f64, gz: Vec<f64>, phi_v: f64, f: f64, omega: f64) -> Equation {
    Equation {
        inertia: 1.0,
        b1,
        b2,
        b3: 0.0,
        weight: 1.0,
        gz: OddPolynomial::new(gz),
        phi_v,
        m0: f,
        omega,
        heel_moment: 0.0,
        flooding_angle: None,
        wave_gz: None,
    }
}

#[test]
fn trapping_regions_change_no_cell_on_the_canonical_case() {
    // The canonical peer case (m0 = 1e6 N m, resonant), 60 x 60 cells of its window, 2000 s;
    // and 100 x 100, where the regions are also grown by rings (RING_MIN_CELLS).
    let (eq, _, integ) = super::canonical_case(1e6);
    let (regions, fast, full) = exit_matches_full(&eq, &canonical_grid(100, 100), &integ);
    assert!(
        regions >= 1 && fast * 3 < full,
        "{regions} regions: {fast} vs {full}"
    );
    let grown = compute_with(
        &eq,
        &canonical_grid(100, 100),
        &integ,
        &Options::default(),
        &Silent,
    )
    .unwrap()
    .traps
    .unwrap();
    assert!(
        grown.regions.iter().any(|r| r.delta > 0.1),
        "{:?}",
        grown.regions
    );
    let (regions, fast, full) = exit_matches_full(&eq, &canonical_grid(60, 60), &integ);
    assert!(regions >= 1, "no region certified");
    eprintln!("canonical: {regions} regions, {fast} vs {full} point-steps");
    assert!(fast * 3 < full, "{fast} vs {full}");
}

#[test]
fn grown_regions_map_into_themselves_under_the_kernel() {
    // The rings that grow a region (trap.rs, `grow`) are certified by enclosures; here a
    // 41 x 41 lattice of each region's states (its border included) is mapped by the kernel's
    // own RK4 step for the region's `periods` wave periods: every state stays within phi_v and
    // lands back inside. The canonical case at three wave moments, its own probes: with the
    // rings the largest region is at least twice the whole-region ladder's (measured: 0.105 ->
    // 0.210, 0.088 -> 0.177, 0.026 -> 0.105).
    for m0 in [1e5, 3e5, 1e6] {
        let (eq, _, integ) = super::canonical_case(m0);
        let grid = canonical_grid(60, 60);
        let time = time_grid(&eq, &integ).unwrap();
        let k = step::Prepared::new(&eq, &time, false);
        let cells = CellCentres::new(&grid);
        let probes: Vec<(f64, f64)> = trap::probe_cells(60, 60)
            .into_iter()
            .map(|id| cells.centre(id))
            .collect();
        let strobe = time.period_steps.unwrap();
        let max = time.n_steps / strobe;
        let traps = trap::discover(&k, strobe, &probes, max, u64::MAX, true);
        let whole = trap::discover(&k, strobe, &probes, max, u64::MAX, false);
        let largest = |t: &region::Traps| t.regions.iter().map(|r| r.delta).fold(0.0, f64::max);
        assert!(
            largest(&traps) >= 2.0 * largest(&whole),
            "m0 {m0:e}: {} vs {}",
            largest(&traps),
            largest(&whole)
        );
        for r in &traps.regions {
            for i in 0..=40 {
                for j in 0..=40 {
                    let (mut x, mut v) = r.point([i as f64 / 20.0 - 1.0, j as f64 / 20.0 - 1.0]);
                    for s in 0..r.periods * strobe {
                        (x, v) = step::rk4_step(&k, x, v, s % strobe);
                        assert!(x.abs() <= k.phi_v, "left phi_v from {i}, {j} of {r:?}");
                    }
                    assert!(r.contains(x, v), "({x}, {v}) from {i}, {j} outside {r:?}");
                }
            }
        }
    }
}

#[test]
fn rk4_unstable_damping_is_refused_with_the_bound() {
    // The canonical case with B1 = 3.2e8 N m s/rad: B1/I = 29.09 1/s, so at dt = 0.1 s the fast
    // eigenvalue -B1/I + omega_n^2 I/B1 ~ -29.08 1/s gives z = -2.908, beyond RK4's real
    // stability limit -2.785: |R(z)| = 1.22 > 1. The largest stable step is 2.785/29.08 =
    // 0.0958 s (to 1 %).
    let eq = Equation {
        b1: 3.2e8,
        ..canonical(1e6)
    };
    let integ = |dt| Integration {
        duration: 100.0,
        dt,
    };
    match check_time_step(&eq, &integ(0.1)) {
        Err(crate::Error::Input(msg)) => {
            assert!(
                msg.contains("`roll.linear_damping`") && msg.contains("unstable"),
                "{msg}"
            );
            assert!(msg.contains("9.5") || msg.contains("9.6"), "{msg}");
        }
        other => panic!("expected an input error, got {other:?}"),
    }
    let bound = rk4_stable_step(3.2e8 / 1.1e7, 6.867e6 * 0.44226 / 1.1e7, 0.1);
    assert!((bound - 2.785 / 29.08).abs() < 0.01 * bound, "{bound}");
    assert!(check_time_step(&eq, &integ(0.09)).is_ok());
    // The canonical damping itself is far from the limit: no warning at dt = 0.1 s.
    assert!(
        check_time_step(&canonical(1e6), &integ(0.1))
            .unwrap()
            .is_empty()
    );
}

#[test]
fn trapping_regions_change_no_cell_on_kan_taguchi_and_quintic_cases() {
    // Nondimensional cases of the trapping-region literature (Kan & Taguchi's lightly damped
    // cubic; a quintic GZ with quadratic damping), 40 x 40 cells, 1000 s at dt <= 0.05: cell
    // for cell equal to full integration; the exit fires (a region is certified and the work
    // falls at least 3x).
    let integ = Integration {
        duration: 1000.0,
        dt: 0.05,
    };
    let window = |phi: f64, rate: f64| Grid {
        n_phi: 40,
        n_rate: 40,
        phi_range: [-phi, phi],
        rate_range: [-rate, rate],
    };
    // Quintic GZ = phi (1 - 0.3 phi^2 - 0.2 phi^4): phi_v^2 = (-0.3 + sqrt(0.89)) / 0.4.
    let phi_v5 = ((0.89f64.sqrt() - 0.3) / 0.4).sqrt();
    let cases = [
        (
            "Kan-Taguchi",
            nondim(0.04455, 0.0, vec![1.0, -1.0], 1.0, 0.08, 0.905),
            window(1.1, 0.8),
        ),
        (
            "quintic",
            nondim(0.1, 0.05, vec![1.0, -0.3, -0.2], phi_v5, 0.1, 0.85),
            window(2.0, 2.0),
        ),
        (
            "quintic, cubic damping",
            Equation {
                b3: 0.08,
                ..nondim(0.05, 0.03, vec![1.0, -0.3, -0.2], phi_v5, 0.1, 0.85)
            },
            window(2.0, 2.0),
        ),
    ];
    for (name, eq, grid) in cases {
        let (regions, fast, full) = exit_matches_full(&eq, &grid, &integ);
        assert!(regions >= 1, "{name}: no region certified");
        assert!(fast * 3 < full, "{name}: {fast} vs {full} point-steps");
    }
}

/// Random forced equations (the kernel-equality generator with forcing always on).
fn arb_forced() -> impl Strategy<Value = (Equation, Grid, Integration)> {
    (arb_case(), 0.02f64..0.5, any::<bool>())
        .prop_map(|((eq, grid, integ), f, neg)| {
            let m0 = if neg { -f } else { f } * eq.weight;
            // At least 20 steps per forcing period (the generator sized the step for the natural
            // period when it drew no forcing).
            let dt = integ.dt.min(2.0 * std::f64::consts::PI / eq.omega / 20.5);
            (
                Equation { m0, ..eq },
                grid,
                Integration {
                    duration: 400.0,
                    dt,
                },
            )
        })
        .prop_filter("a step the basin accepts", |(eq, grid, integ)| {
            check_time_step_on(eq, integ, grid).is_ok()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// docs/method.md, "Early exit": on random forced equations (damping of either sign, GZ up
    /// to degree 7, any forcing frequency) the certified exit never changes a cell or a
    /// capsize time, on the lane and scalar kernels.
    #[test]
    fn trapping_regions_never_change_a_cell((eq, grid, integ) in arb_forced()) {
        exit_matches_full(&eq, &grid, &integ);
    }
}

/// GZ = phi - phi^3 (phi_v = 1) with W = I = 1 and a steady heeling moment 0.2: the wind
/// heel is the root of phi - phi^3 = 0.2 near 0.2 rad, the leeward unstable equilibrium the
/// root near 0.88 rad, the windward one the root of phi - phi^3 = -0.2 beyond 1 rad.
fn windy(b1: f64) -> Equation {
    Equation {
        b1,
        heel_moment: 0.2,
        flooding_angle: None,
        wave_gz: None,
        ..cubic_undamped()
    }
}

#[test]
fn steady_heel_moment_calm_exit_changes_no_result() {
    // The tilted-well exit (energy minus the wind's work, rim at the lower of the two unstable
    // equilibria) must leave every flag and capsize time as the full integration has them,
    // on every kernel, and still save work.
    let grid = Grid {
        n_phi: 48,
        n_rate: 40,
        phi_range: [-1.2, 1.2],
        rate_range: [-1.0, 1.0],
    };
    let integ = Integration {
        duration: 300.0,
        dt: 0.05,
    };
    for b1 in [0.05, 0.2] {
        let eq = windy(b1);
        let fast = with(&eq, &grid, &integ, Kernel::Auto, true);
        let full = with(&eq, &grid, &integ, Kernel::Auto, false);
        let scalar = with(&eq, &grid, &integ, Kernel::Scalar, true);
        assert_same(&fast, &full, &format!("b1 {b1}: exit"));
        assert_same(&fast, &scalar, &format!("b1 {b1}: scalar"));
        assert!(
            fast.point_steps * 3 < full.point_steps * 2,
            "b1 {b1}: exit saved little"
        );
        // The wind breaks the (phi, rate) -> (-phi, -rate) symmetry: fewer cells survive to
        // leeward; the basin is not symmetric.
        let mirror = |i: usize| grid.n_phi * grid.n_rate - 1 - i;
        assert!((0..fast.safe.len()).any(|i| fast.safe[i] != fast.safe[mirror(i)]));
    }
}

#[test]
fn steady_heel_moment_sets_the_equilibrium_and_the_windward_capsize_angle() {
    // With b1 = 0.2 a cell released at rest near the wind heel (the root of x - x^3 = 0.2,
    // 0.209149 rad by a separate hand computation) settles on it: after 200 s within 1e-9 rad.
    let eq = windy(0.2);
    let x0 = 0.2;
    let integ = Integration {
        duration: 200.0,
        dt: 0.05,
    };
    let path = rk4_trajectory(&eq, x0, 0.0, &integ).unwrap();
    let last = path.last().unwrap();
    let exact = bisect_root(|x| x - x.powi(3) - 0.2, 0.0, 0.5);
    assert!(
        (last[0] - exact).abs() < 1e-9 && last[1].abs() < 1e-9,
        "{last:?}"
    );
    // At rest at -1.05 rad, beyond -phi_v but inside the windward unstable equilibrium
    // (root of x - x^3 = -0.2 at 1.0880 rad), the wind pushes the ship back: with b1 = 1
    // (overdamped near there) it is not capsized; without wind the same cell is.
    let grid = Grid {
        n_phi: 1,
        n_rate: 1,
        phi_range: [-1.06, -1.04],
        rate_range: [-0.01, 0.01],
    };
    let heavy = Equation {
        b1: 1.0,
        ..windy(0.0)
    };
    let wind = with(&heavy, &grid, &integ, Kernel::Scalar, false);
    let calm = with(
        &Equation {
            heel_moment: 0.0,
            flooding_angle: None,
            wave_gz: None,
            ..heavy.clone()
        },
        &grid,
        &integ,
        Kernel::Scalar,
        false,
    );
    assert!(wind.safe[0] && !calm.safe[0]);
    assert!((bisect_root(|x| x - x.powi(3) + 0.2, 1.0, 1.5) - 1.088_034).abs() < 1e-6);
    assert!((exact - 0.209_149).abs() < 1e-6);
}

fn bisect_root(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (f(m) < 0.0) == (fa < 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn subharmonic_and_coexisting_responses_are_certified_each() {
    // The softening cubic x'' + 0.1 x' + x - x^3 = F cos(omega t) + 0.05 (a steady heel moment
    // breaks the symmetry), 24 x 24 cells of [-1, 1]^2, 800 s at dt <= 0.05. Found by a scan of
    // omega 0.6-1.04 and F 0.04-0.19: at omega = 0.88, F = 0.15 the only attracting response
    // the probes find is a period-2 subharmonic (strobe points alternate), and at omega = 0.76,
    // F = 0.07 a non-resonant and a resonant period-1 response coexist with a period-3 one. Each
    // is certified, and the basins stay cell for cell those of full integration.
    let integ = Integration {
        duration: 800.0,
        dt: 0.05,
    };
    let grid = Grid {
        n_phi: 24,
        n_rate: 24,
        phi_range: [-1.0, 1.0],
        rate_range: [-1.0, 1.0],
    };
    let heeled = |f: f64, omega: f64| Equation {
        heel_moment: 0.05,
        flooding_angle: None,
        wave_gz: None,
        ..nondim(0.1, 0.0, vec![1.0, -1.0], 1.0, f, omega)
    };
    let periods = |eq: &Equation| -> Vec<usize> {
        let (_, fast, full) = exit_matches_full(eq, &grid, &integ);
        assert!(fast < full, "{fast} vs {full} point-steps");
        let b = compute_with(eq, &grid, &integ, &Options::default(), &Silent).unwrap();
        b.traps.unwrap().regions.iter().map(|r| r.period).collect()
    };
    let p = periods(&heeled(0.15, 0.88));
    assert!(p.contains(&2), "period-2 response not certified: {p:?}");
    let p = periods(&heeled(0.07, 0.76));
    assert!(p.len() >= 3, "coexisting responses: {p:?}");
    assert!(p.iter().filter(|&&q| q == 1).count() >= 2, "{p:?}");
    assert!(p.contains(&3), "period-3 response not certified: {p:?}");
}

/// The flooding rule (`basin.capsize_angle = "flooding"`) against a plain reading of it: a cell
/// is safe exactly when the RK4 trajectory from its centre (the same steps, no capsize test)
/// stays within both capsize ranges, the vanishing angles' and |phi| <= the flooding angle, at
/// every step. Checked in calm water (the energy exit), in resonant waves (the trapping
/// regions) and under a steady heeling moment (the tilted well), with the exits on.
#[test]
fn a_flooding_angle_ends_the_safe_range_on_both_sides() {
    let grid = canonical_grid(24, 24);
    let integ = Integration {
        duration: 120.0,
        dt: 0.1,
    };
    let windy_grid = Grid {
        n_phi: 24,
        n_rate: 20,
        phi_range: [-1.2, 1.2],
        rate_range: [-1.0, 1.0],
    };
    let cases = [
        ("calm", canonical(0.0), grid, 0.8),
        ("resonant", canonical(2.0e6), grid, 0.8),
        ("wind", windy(0.1), windy_grid, 0.6),
    ];
    for (what, eq, grid, flooding) in cases {
        let flooded = Equation {
            flooding_angle: Some(flooding),
            wave_gz: None,
            ..eq.clone()
        };
        let basin = with(&flooded, &grid, &integ, Kernel::Auto, true);
        let vanishing = with(&eq, &grid, &integ, Kernel::Auto, true);
        let k = step::Prepared::new(&eq, &time_grid(&eq, &integ).unwrap(), false);
        let layout = CellCentres::new(&grid);
        let mut lost_to_flooding = 0;
        for id in 0..grid.n_phi * grid.n_rate {
            let (x0, v0) = layout.centre(id);
            let states = rk4_trajectory(&eq, x0, v0, &integ).unwrap();
            let safe = states
                .iter()
                .all(|&[x, _]| x <= k.phi_v && x >= k.phi_low && x.abs() <= flooding);
            assert_eq!(basin.safe[id], safe, "{what}: cell {id} at ({x0}, {v0})");
            if vanishing.safe[id] && !safe {
                lost_to_flooding += 1;
            }
        }
        assert!(
            lost_to_flooding > 0,
            "{what}: the flooding angle must cost cells"
        );
        let full = with(&flooded, &grid, &integ, Kernel::Scalar, false);
        assert_same(&basin, &full, &format!("{what}: exits and kernels"));
    }
}

#[test]
fn cubic_damping_changes_the_basin_and_zero_b3_changes_nothing() {
    // B3 = 0 (or -0) is the linear-plus-quadratic equation: same cache key and the same
    // kernel path, so the canonical basin is bit for bit what it was (the peer masks above pin
    // it). A positive B3 damps large rates more: on the calm canonical case the safe set can
    // only grow, and it does.
    let base = canonical(0.0);
    let key = crate::basin::cache::cache_key(&base, &canonical_grid(20, 20), &unit_step());
    assert!(!key.contains("b3"), "{key}");
    let minus = Equation {
        b3: -0.0,
        ..base.clone()
    };
    let grid = canonical_grid(40, 40);
    let integ = Integration {
        duration: 200.0,
        dt: 0.1,
    };
    let a = with(&base, &grid, &integ, Kernel::Auto, true);
    let b = with(&minus, &grid, &integ, Kernel::Auto, true);
    assert_same(&a, &b, "b3 = -0");
    let cubic = Equation { b3: 2.0e6, ..base };
    let c = with(&cubic, &grid, &integ, Kernel::Auto, true);
    let s = with(&cubic, &grid, &integ, Kernel::Scalar, false);
    assert_same(&c, &s, "cubic: lanes with exit vs scalar without");
    assert!(
        c.safe_cells > a.safe_cells,
        "{} vs {}",
        c.safe_cells,
        a.safe_cells
    );
    assert!(a.safe.iter().zip(&c.safe).all(|(x, y)| !*x || *y));
}

#[test]
fn rk4_unstable_cubic_damping_is_refused_naming_the_key() {
    // (B1 + 2 B2 |rate| + 3 B3 rate^2)/I at the grid's largest rate (2 rad/s) far beyond RK4's
    // stability at dt = 0.1: an input error naming `roll.cubic_damping`.
    let (eq, grid, integ) = super::canonical_case(0.0);
    let heavy = Equation { b3: 3.0e8, ..eq };
    let msg = compute_with(&heavy, &grid, &integ, &Options::default(), &Silent)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("`roll.cubic_damping`"), "{msg}");
}

#[test]
fn probe_steps_count_when_no_region_is_certified() {
    // Undamped forced oscillator: every periodic response has |det DP| = 1, so no response
    // contracts (spectral radius >= 0.98 is refused) and no region can be certified. The probes
    // still ran: their steps are part of the work, and the kernel did exactly what full
    // integration does, so point_steps = full integration's + the probes'. (They were dropped
    // when nothing was certified.)
    let eq = nondim(0.0, 0.0, vec![1.0, -1.0], 1.0, 0.05, 0.8);
    let grid = Grid {
        n_phi: 12,
        n_rate: 12,
        phi_range: [-1.2, 1.2],
        rate_range: [-1.0, 1.0],
    };
    let integ = Integration {
        duration: 200.0,
        dt: 0.05,
    };
    let full = compute_with(&eq, &grid, &integ, &Options::full(), &Silent).unwrap();
    let fast = compute_with(&eq, &grid, &integ, &Options::default(), &Silent).unwrap();
    assert_same(&fast, &full, "no region vs full integration");
    assert!(
        fast.traps.is_none(),
        "a region was certified: {:?}",
        fast.traps
    );
    assert_eq!(full.probe_steps, 0);
    assert!(fast.probe_steps > 0, "no probe steps counted");
    assert_eq!(fast.point_steps, full.point_steps + fast.probe_steps);
}
