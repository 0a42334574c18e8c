//! The memory bound of a run: the estimate of [`crate::study::memory`] against
//! `--max-memory-gb` (default: half of the physical memory, or of the container's limit when
//! that is lower).

use crate::study::memory::describe;
use crate::{Result, input_err};

/// Fraction of the machine's memory a run may plan to use by default.
pub const DEFAULT_FRACTION: f64 = 0.5;

/// Physical memory, bytes, lowered to the cgroup limit when there is one (Linux).
pub fn available_bytes() -> Option<u128> {
    let mut best: Option<u128> = None;
    let mut take = |v: u128| best = Some(best.map_or(v, |b| b.min(v)));
    #[cfg(unix)]
    {
        // SAFETY: sysconf only reads system configuration.
        let (pages, size) = unsafe {
            (
                libc::sysconf(libc::_SC_PHYS_PAGES),
                libc::sysconf(libc::_SC_PAGESIZE),
            )
        };
        if pages > 0 && size > 0 {
            take(pages as u128 * size as u128);
        }
    }
    for path in [
        "/sys/fs/cgroup/memory.max",
        "/sys/fs/cgroup/memory/memory.limit_in_bytes",
    ] {
        if let Some(v) = std::fs::read_to_string(path)
            .ok()
            .and_then(|t| t.trim().parse::<u128>().ok())
        {
            take(v);
        }
    }
    best
}

/// Refuse (exit 1) a run whose estimated memory `bytes` is above the bound: `--max-memory-gb`
/// when given, else [`DEFAULT_FRACTION`] of [`available_bytes`]. `what` names the run ("assess
/// of 3 conditions, 200 x 200 cells, 11 heights").
pub fn check(bytes: u128, max_gb: Option<f64>, what: &str) -> Result<()> {
    let bound = match max_gb {
        Some(gb) if gb.is_finite() && gb > 0.0 => (gb * 1e9) as u128,
        Some(gb) => {
            return Err(input_err!(
                "`--max-memory-gb` must be a positive number of GB; found {gb}"
            ));
        }
        None => match available_bytes() {
            Some(b) => (b as f64 * DEFAULT_FRACTION) as u128,
            None => return Ok(()),
        },
    };
    if bytes > bound {
        let from = match max_gb {
            Some(_) => "`--max-memory-gb`".to_string(),
            None => format!(
                "half of this machine's memory ({}; raise it with `--max-memory-gb`)",
                describe(available_bytes().unwrap_or(0))
            ),
        };
        return Err(input_err!(
            "{what} needs about {} of memory, more than the bound of {} set by {from}; use a smaller `--grid`, fewer heights or realisations",
            describe(bytes),
            describe(bound)
        ));
    }
    Ok(())
}
