//! Basins already computed, keyed by their exact inputs, so a study that asks for the same basin
//! twice (the calm IMO reference of every sweep case, the calm real ship at every period) gets
//! it once.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;

use super::{Basin, Grid, Integration};
use crate::Result;
use crate::monitor::{self, Monitor};
use crate::roll::equation::Equation;

/// Basins already computed, keyed by their exact inputs. Two requests with the same equation,
/// grid and integration settings get the same basin, computed once.
#[derive(Default)]
pub struct BasinCache {
    basins: HashMap<String, Arc<Basin>>,
    /// How the basins are computed (the early exits); never changes a result, so it is not
    /// part of the key.
    pub options: super::Options,
    /// Requests answered from the cache.
    pub reused: usize,
    /// Whether a limit search on this cache asks for its scan heights one at a time instead of
    /// two at a time (`study::assess`): set on a fork, whose search already runs beside
    /// others, where a basin computed ahead in vain would take a core from them. Never changes
    /// a result or a count.
    pub serial_scan: bool,
    /// Basins [`BasinCache::prefetch`] computed (each counted in [`BasinCache::computed`] only when asked
    /// for), on this cache, not its forks.
    pub computed_ahead: usize,
    /// Basins computed ahead by [`BasinCache::prefetch`] and not yet asked for, with their
    /// compute times: counted as computed when first asked for, as a serial run counts them.
    ahead: HashMap<String, (Arc<Basin>, f64)>,
    /// Keys of the basins this cache computed itself, in order (a fork's, for
    /// [`BasinCache::join`]).
    fresh: Vec<String>,
}

/// The key of a basin: its equation as an ODE (the forcing frequency does not matter without
/// forcing or a lever that changes with the wave), the grid and the integration settings, serialised exactly (shortest round-trip
/// floats), so equal keys mean bit-identical basins. Public so that a study split over several
/// processes can count its distinct basins exactly as one process's cache would.
pub fn cache_key(eq: &Equation, grid: &Grid, integ: &Integration) -> String {
    let mut eq = eq.clone();
    if eq.m0 == 0.0 && eq.wave_gz.is_none() {
        eq.omega = 0.0;
    }
    serde_json::to_string(&(eq, grid, integ)).expect("plain numbers serialise")
}

impl BasinCache {
    /// Basins this cache computed (its forks' once taken back), each counted at its first
    /// request.
    pub fn computed(&self) -> usize {
        self.fresh.len()
    }

    /// A new, empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// A new, empty cache computing its basins with `options`.
    pub fn with_options(options: super::Options) -> Self {
        BasinCache {
            options,
            ..Self::default()
        }
    }

    /// A cache for one of several parallel tasks: it knows every basin known here now and
    /// counts its own requests from zero. [`BasinCache::join`] takes it back.
    pub fn fork(&self) -> Self {
        BasinCache {
            basins: self.basins.clone(),
            options: self.options,
            reused: 0,
            serial_scan: true,
            computed_ahead: 0,
            // What was computed ahead here is there for every fork; each counts it at its first
            // request, and `join` counts it once.
            ahead: self.ahead.clone(),
            fresh: Vec::new(),
        }
    }

    /// Take back a fork: the basins it computed and the counts of its requests. A basin the
    /// fork computed that is known here already (another fork, taken back earlier, computed it
    /// too) counts as reused, so forks taken back in the order of their items count exactly as
    /// the items run one after the other would.
    pub fn join(&mut self, mut fork: BasinCache) {
        let mut again = 0;
        for key in std::mem::take(&mut fork.fresh) {
            if self.basins.contains_key(&key) {
                again += 1;
            } else if let Some(b) = fork.basins.get(&key) {
                self.ahead.remove(&key);
                self.basins.insert(key.clone(), Arc::clone(b));
                self.fresh.push(key);
            }
        }
        self.reused += fork.reused + again;
    }

    /// `f` on every item, results in order: the first item alone on this cache (it leaves there
    /// what the items share, such as the calm basins), the others in parallel, each on a fork
    /// of it, taken back in order. For items that are independent searches (the periods of a
    /// diagram, the cases of a sweep): each item's basins are exact whatever cache it ran on,
    /// so the results, and the counts ([`BasinCache::join`]), are those of one item after the
    /// other, for any thread count; a basin two later items share is computed by both, once in
    /// vain.
    pub fn map_forked<T: Sync, R: Send>(
        &mut self,
        items: &[T],
        f: impl Fn(&T, &mut BasinCache) -> Result<R> + Sync,
    ) -> Result<Vec<R>> {
        let Some((first, rest)) = items.split_first() else {
            return Ok(Vec::new());
        };
        let mut results = vec![f(first, self)?];
        results.extend(self.map_all_forked(rest, f)?);
        Ok(results)
    }

    /// Whether the basin of these inputs is known here (computed, or computed ahead).
    pub fn knows(&self, eq: &Equation, grid: &Grid, integ: &Integration) -> bool {
        let key = cache_key(eq, grid, integ);
        self.basins.contains_key(&key) || self.ahead.contains_key(&key)
    }

    /// Compute ahead, side by side, the basins of `eqs` not yet known, for the [`BasinCache::get`]
    /// requests that follow: a serial part of one basin (finding and certifying its trapping
    /// regions) then overlaps another's lanes. Each basin is exact whatever ran beside it, and
    /// the requests see the results and counts of computing them one after the other.
    pub fn prefetch(
        &mut self,
        eqs: &[Equation],
        grid: &Grid,
        integ: &Integration,
        monitor: &dyn Monitor,
    ) -> Result<()> {
        use rayon::prelude::*;
        let mut todo: Vec<(String, &Equation)> = Vec::new();
        for eq in eqs {
            let key = cache_key(eq, grid, integ);
            if !self.basins.contains_key(&key)
                && !self.ahead.contains_key(&key)
                && !todo.iter().any(|(k, _)| *k == key)
            {
                todo.push((key, eq));
            }
        }
        monitor::check(monitor)?;
        let options = self.options;
        let done: Vec<Result<(Arc<Basin>, f64)>> = todo
            .par_iter()
            .map(|(_, eq)| timed(eq, grid, integ, &options, monitor))
            .collect();
        // The first error in request order, whichever thread met one first.
        let done = done.into_iter().collect::<Result<Vec<_>>>()?;
        self.computed_ahead += done.len();
        for ((key, _), d) in todo.into_iter().zip(done) {
            self.ahead.insert(key, d);
        }
        Ok(())
    }

    /// [`BasinCache::map_forked`] with every item on a fork, the first too: for items whose
    /// shared basins were computed ahead ([`BasinCache::prefetch`]), so that nothing waits for
    /// the first item. Results and counts as one item after the other.
    pub fn map_all_forked<T: Sync, R: Send>(
        &mut self,
        items: &[T],
        f: impl Fn(&T, &mut BasinCache) -> Result<R> + Sync,
    ) -> Result<Vec<R>> {
        use rayon::prelude::*;
        let seed: &BasinCache = self;
        let done: Vec<Result<(R, BasinCache)>> = items
            .par_iter()
            .map(|item| {
                let mut fork = seed.fork();
                let r = f(item, &mut fork)?;
                Ok((r, fork))
            })
            .collect();
        let done = done.into_iter().collect::<Result<Vec<_>>>()?;
        let mut results = Vec::with_capacity(items.len());
        for (r, fork) in done {
            self.join(fork);
            results.push(r);
        }
        Ok(results)
    }

    /// The basin for these inputs, computed if not already known.
    pub fn get(
        &mut self,
        eq: &Equation,
        grid: &Grid,
        integ: &Integration,
        monitor: &dyn Monitor,
    ) -> Result<(Arc<Basin>, f64, bool)> {
        let key = cache_key(eq, grid, integ);
        if let Some(b) = self.basins.get(&key) {
            self.reused += 1;
            return Ok((Arc::clone(b), 0.0, true));
        }
        let (b, seconds) = match self.ahead.remove(&key) {
            Some(done) => done,
            None => {
                monitor::check(monitor)?;
                timed(eq, grid, integ, &self.options, monitor)?
            }
        };
        self.fresh.push(key.clone());
        self.basins.insert(key, Arc::clone(&b));
        Ok((b, seconds, false))
    }
}

/// A basin computed, and its compute time in s.
fn timed(
    eq: &Equation,
    grid: &Grid,
    integ: &Integration,
    options: &super::Options,
    monitor: &dyn Monitor,
) -> Result<(Arc<Basin>, f64)> {
    let start = Instant::now();
    let b = super::compute_with(eq, grid, integ, options, monitor)?;
    Ok((Arc::new(b), start.elapsed().as_secs_f64()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monitor::Silent;

    /// The canonical case on an n x n grid and a short run at dt 0.1 s.
    fn small_case(n: usize, duration: f64) -> (Equation, Grid, Integration) {
        let (base, grid, _) = crate::basin::canonical_case(0.0);
        let grid = Grid {
            n_phi: n,
            n_rate: n,
            ..grid
        };
        (base, grid, Integration { duration, dt: 0.1 })
    }

    #[test]
    fn calm_basins_are_shared_whatever_the_wave_frequency() {
        let (base, grid, integ) = small_case(8, 20.0);
        let eq = |m0: f64, omega: f64| Equation {
            m0,
            omega,
            ..base.clone()
        };
        let mut cache = BasinCache::new();
        let (a, _, _) = cache.get(&eq(0.0, 0.5), &grid, &integ, &Silent).unwrap();
        let (b, _, reused) = cache.get(&eq(0.0, 0.7), &grid, &integ, &Silent).unwrap();
        assert!(reused, "without forcing the frequency is irrelevant");
        assert_eq!(a.safe, b.safe);
        let (_, _, reused) = cache.get(&eq(1e5, 0.7), &grid, &integ, &Silent).unwrap();
        assert!(!reused);
        let (_, _, reused) = cache.get(&eq(1e5, 0.5), &grid, &integ, &Silent).unwrap();
        assert!(!reused, "with forcing the frequency matters");
        assert_eq!((cache.computed(), cache.reused), (3, 1));
    }

    #[test]
    fn prefetched_basins_are_counted_and_equal_as_if_computed_on_request() {
        let (base, grid, integ) = small_case(12, 30.0);
        let eq = |m0: f64| Equation { m0, ..base.clone() };
        let mut serial = BasinCache::new();
        let mut ahead = BasinCache::new();
        // Three requests, one of them twice: prefetched together, then asked for in order.
        let order = [eq(1e5), eq(2e5), eq(1e5), eq(3e5)];
        ahead.prefetch(&order[..3], &grid, &integ, &Silent).unwrap();
        assert_eq!(
            (ahead.computed(), ahead.reused),
            (0, 0),
            "nothing counted before asked"
        );
        for e in &order {
            let (a, _, ra) = serial.get(e, &grid, &integ, &Silent).unwrap();
            let (b, _, rb) = ahead.get(e, &grid, &integ, &Silent).unwrap();
            assert_eq!(
                (a.safe.clone(), a.point_steps, ra),
                (b.safe.clone(), b.point_steps, rb)
            );
        }
        assert_eq!((ahead.computed(), ahead.reused), (3, 1));
        assert_eq!((serial.computed(), serial.reused), (3, 1));
    }
}
