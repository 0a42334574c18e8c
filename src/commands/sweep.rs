//! `capsize sweep`: survivability for every combination of ship-file values.

use crate::Result;
use crate::cli::SweepArgs;

/// Run the sweep.
pub fn run(_args: SweepArgs) -> Result<()> {
    Err(crate::Error::Internal("sweep: not yet built".into()))
}
