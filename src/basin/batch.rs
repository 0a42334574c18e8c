//! One start state under several equations that differ only in their wave forcing (the
//! diagram's capsize from rest at many wave heights), one equation per lane of the lane kernel.
//!
//! A single trajectory is latency-bound (each RK4 step waits for the previous one), so one
//! 1 x 1 basin runs about twenty times slower per step than a lane of a full tile. Putting the
//! equations side by side in the lanes fills the tiles without changing any lane's arithmetic.

use super::kernel::{self, Isa, Watch};
use super::step::Prepared;
use super::{
    CellCentres, Equation, Grid, Integration, MomentComponent, Options, check_time_step_on,
    kernel_isa, prepare, validate_grid,
};
use crate::Result;
use crate::input_err;
use crate::monitor::Silent;

/// The capsize step (1-based; 0 = safe) of the one cell of the 1 x 1 grid `grid` under each
/// equation of `eqs`: for each, exactly the step after which [`super::compute_with`] on that
/// grid with `opts` flags the cell capsized, or the error it returns for that equation (its
/// checks in its order). A grid of more than one cell is an error for every equation.
///
/// The equations that differ from the first valid one only in their forcing table (the same
/// roll model at several wave heights) share one run of the lane kernel, one equation per
/// lane; any other (different coefficients, damping, capsize angles, lever in waves, calm exit,
/// time grid), and every equation under the scalar kernel or a lever too long for the lanes,
/// is integrated on its own, as `compute_with` would.
pub fn one_cell_steps(
    eqs: &[Equation],
    grid: &Grid,
    integ: &Integration,
    opts: &Options,
) -> Vec<Result<u64>> {
    let cells = CellCentres::new(grid);
    steps_together(eqs, grid, integ, opts)
        .into_iter()
        .map(|(p, step)| {
            let (isa, k) = p?;
            Ok(step.unwrap_or_else(|| alone(isa, &k, &cells)))
        })
        .collect()
}

/// [`one_cell_steps`] for the equations that share the lanes only: `None` for a valid
/// equation that would have to be integrated on its own. For a caller that computes ahead
/// (the diagram's capsize from rest), where a trajectory on its own is worth computing only
/// when it is asked for.
pub fn one_cell_steps_together(
    eqs: &[Equation],
    grid: &Grid,
    integ: &Integration,
    opts: &Options,
) -> Vec<Option<Result<u64>>> {
    steps_together(eqs, grid, integ, opts)
        .into_iter()
        .map(|(p, step)| match p {
            Err(e) => Some(Err(e)),
            Ok(_) => step.map(Ok),
        })
        .collect()
}

/// A validated equation: the kernel `compute_with` would run (None: scalar) and its constants.
type Checked = Result<(Option<Isa>, Prepared)>;

/// Every equation checked as `compute_with` checks it, with its capsize step where it shared
/// the lanes of the first valid one.
fn steps_together(
    eqs: &[Equation],
    grid: &Grid,
    integ: &Integration,
    opts: &Options,
) -> Vec<(Checked, Option<u64>)> {
    let cells = CellCentres::new(grid);
    let prepared: Vec<Checked> = eqs
        .iter()
        .map(|eq| {
            validate_grid(grid)?;
            check_time_step_on(eq, integ, grid)?;
            let (_, k) = prepare(eq, &[MomentComponent::regular(eq)], integ, opts.calm_exit)?;
            let isa = kernel_isa(opts.kernel)?;
            if grid.n_phi * grid.n_rate != 1 {
                return Err(input_err!(
                    "one start under several equations needs a 1 x 1 grid; found [{}, {}]",
                    grid.n_phi,
                    grid.n_rate
                ));
            }
            Ok((isa, k))
        })
        .collect();
    // The equations that can share the lanes of the first valid one.
    let first = prepared.iter().find_map(|p| match p {
        Ok((Some(isa), k)) => Some((*isa, k)),
        _ => None,
    });
    let shared: Vec<usize> = match first {
        Some((_, k0)) => (0..eqs.len())
            .filter(|&i| matches!(&prepared[i], Ok((Some(_), k)) if k0.same_but_forcing(k)))
            .collect(),
        None => Vec::new(),
    };
    let mut together = vec![None; eqs.len()];
    if let Some((isa, k0)) = first {
        let tables: Vec<_> = shared
            .iter()
            .filter_map(|&i| prepared[i].as_ref().ok().map(|(_, k)| &k.forcing))
            .collect();
        let mut out = vec![0u64; tables.len()];
        let watch = Watch::new(&Silent, tables.len() as u64);
        if kernel::lanes_batch(isa, k0, cells.centre(0), &tables, &mut out, &watch).is_some() {
            for (&i, &step) in shared.iter().zip(&out) {
                together[i] = Some(step);
            }
        }
    }
    prepared.into_iter().zip(together).collect()
}

/// The capsize step of the one cell of `cells` under `k` alone, on the kernel `compute_with`
/// runs for it.
fn alone(isa: Option<Isa>, k: &Prepared, cells: &CellCentres) -> u64 {
    let watch = Watch::new(&Silent, 1);
    let mut out = [0u64];
    match isa {
        Some(isa) => kernel::lanes(isa, k, cells, 0, &mut out, &watch),
        None => kernel::scalar_chunk(k, cells, 0, &mut out, &watch),
    };
    out[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basin::{Kernel, canonical_case, compute_with};

    /// The 1 x 1 grid centred on the origin (the diagram's capsize from rest).
    const ORIGIN: Grid = Grid {
        n_phi: 1,
        n_rate: 1,
        phi_range: [-1e-3, 1e-3],
        rate_range: [-1e-3, 1e-3],
    };

    /// What `compute_with` gives for the one cell: its capsize step (0 safe), read back from
    /// the capsize time (step x dt, exact for these step counts), or its error message.
    fn single(
        eq: &Equation,
        integ: &Integration,
        opts: &Options,
    ) -> std::result::Result<u64, String> {
        let b = compute_with(eq, &ORIGIN, integ, opts, &Silent).map_err(|e| e.to_string())?;
        let t = b.capsize_time[0];
        if t.is_infinite() {
            return Ok(0);
        }
        let step = (t / b.integration.dt).round() as u64;
        assert_eq!(t.to_bits(), (step as f64 * b.integration.dt).to_bits());
        Ok(step)
    }

    #[test]
    fn one_start_under_many_wave_heights_is_the_single_path_bit_for_bit() {
        // The canonical ship at rest under 70 excitation amplitudes m0 = 0, 0.1e6 .. 6.9e6 N m
        // for 300 s: the small ones stay safe, the large ones capsize, at steps that differ
        // from amplitude to amplitude; 70 lanes fill more than two tiles of 32 (and eight of 8).
        // m0 = 0 is calm water (its own time grid and the calm exit), one equation has another
        // damping and one is invalid: those three go the single path. Expected: every result,
        // on every kernel this CPU has, equal to `compute_with` on the 1 x 1 grid (the capsize
        // step exactly, the error message word for word).
        let integ = Integration {
            duration: 300.0,
            dt: 0.1,
        };
        let mut eqs: Vec<Equation> = (0..70).map(|i| canonical_case(1e5 * i as f64).0).collect();
        eqs[40].b1 *= 1.1;
        eqs[50].inertia = -1.0;
        let mut kernels = vec![Kernel::Auto, Kernel::Scalar];
        for isa in [Isa::Avx512, Isa::Avx2, Isa::Baseline] {
            if isa.available() {
                kernels.push(Kernel::Lanes(isa));
            }
        }
        for kernel in kernels {
            let opts = Options {
                kernel,
                ..Options::default()
            };
            let got: Vec<_> = one_cell_steps(&eqs, &ORIGIN, &integ, &opts)
                .into_iter()
                .map(|r| r.map_err(|e| e.to_string()))
                .collect();
            let expected: Vec<_> = eqs.iter().map(|eq| single(eq, &integ, &opts)).collect();
            assert_eq!(got, expected, "{kernel:?}");
            let steps: std::collections::BTreeSet<u64> =
                got.iter().filter_map(|r| r.clone().ok()).collect();
            assert!(steps.contains(&0) && steps.len() > 3, "{steps:?}");
        }
        // Together only, from m0 = 0.1e6 on (the first valid equation leads): the same steps
        // for those that share its lanes, the same errors, and nothing for the other damping.
        let opts = Options::default();
        let together = one_cell_steps_together(&eqs[1..], &ORIGIN, &integ, &opts);
        let all = one_cell_steps(&eqs[1..], &ORIGIN, &integ, &opts);
        for (i, (t, a)) in together.iter().zip(&all).enumerate() {
            match (i + 1, t) {
                (40, None) => {}
                (_, Some(Ok(s))) => assert_eq!(s, a.as_ref().unwrap(), "{i}"),
                (50, Some(Err(e))) => {
                    assert_eq!(e.to_string(), a.as_ref().unwrap_err().to_string())
                }
                _ => panic!("equation {}: {t:?}", i + 1),
            }
        }
        // The amplitudes share the lanes (only their forcing differs); calm water, the other
        // damping and a different time step do not.
        let time = super::super::time_grid(&eqs[1], &integ).unwrap();
        let k = |eq: &Equation| Prepared::new(eq, &time, true);
        assert!(k(&eqs[1]).same_but_forcing(&k(&eqs[69])));
        assert!(!k(&eqs[1]).same_but_forcing(&k(&eqs[40])));
        let calm = super::super::time_grid(&eqs[0], &integ).unwrap();
        assert!(!k(&eqs[1]).same_but_forcing(&Prepared::new(&eqs[0], &calm, true)));
    }

    #[test]
    fn a_grid_of_more_than_one_cell_is_refused() {
        // Expected: an error per equation, no panic, for a 2 x 1 grid.
        let eq = canonical_case(1e6).0;
        let grid = Grid { n_phi: 2, ..ORIGIN };
        let integ = Integration {
            duration: 10.0,
            dt: 0.1,
        };
        let r = one_cell_steps(&[eq.clone(), eq], &grid, &integ, &Options::default());
        assert_eq!(r.len(), 2);
        assert!(r.iter().all(|r| r.is_err()));
    }
}
