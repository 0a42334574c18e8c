//! `capsize check`: recompute a survivability CSV and compare.

use crate::Result;
use crate::cli::CheckArgs;

/// Run the check.
pub fn run(_args: CheckArgs) -> Result<()> {
    Err(crate::Error::Internal("check: not yet built".into()))
}
