//! Progress and cancellation, passed into long computations as a parameter.
//!
//! The library never reaches for a global flag or a terminal: a caller hands in a [`Monitor`]
//! and decides what "progress" and "stop" mean. The command line shows a progress bar and stops
//! on SIGINT/SIGTERM; a test or a library user can pass [`Silent`], or a monitor of its own.

use crate::{Error, Result};

/// What a long computation reports to, and asks, its caller.
///
/// Every method has a do-nothing default, so a monitor implements only what it needs. Methods
/// take `&self` and the trait is `Sync`: basins call [`Monitor::cancelled`] from worker threads.
pub trait Monitor: Sync {
    /// True once the caller wants the computation to stop. Polled between units of work and
    /// inside a basin; a computation that sees it returns [`Error::Interrupted`] and writes
    /// nothing.
    fn cancelled(&self) -> bool {
        false
    }
    /// The unit of work now being computed, in words ("real ship, H = 1.250 m").
    fn message(&self, _msg: &str) {}
    /// One unit of work (one basin) finished.
    fn unit_done(&self) {}
    /// `n` more units of work than first announced (a search that decides as it goes).
    fn more_units(&self, _n: u64) {}
    /// Within the current unit: `done` of `total` cells decided (for a single large basin).
    fn cells(&self, _done: u64, _total: u64) {}
}

/// A monitor that shows nothing and never cancels.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Monitor for Silent {}

/// `Err(Error::Interrupted)` when `monitor` asks to stop, else `Ok(())`.
pub fn check(monitor: &dyn Monitor) -> Result<()> {
    if monitor.cancelled() {
        Err(Error::Interrupted)
    } else {
        Ok(())
    }
}
