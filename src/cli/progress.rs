//! What the command line means by progress and cancellation: an indicatif bar on stderr (hidden
//! with `--quiet` or when stderr is not a terminal) and the SIGINT/SIGTERM flag set by the
//! signal handler. Both reach the computation only through [`crate::monitor::Monitor`].

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::monitor::Monitor;
use crate::{Error, Result};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Mark the run as interrupted (called from the signal handler).
pub fn request_interrupt() {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Whether SIGINT or SIGTERM has arrived.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// `Err(Error::Interrupted)` once SIGINT or SIGTERM has arrived: called before any file is
/// written, so an interrupted run leaves the earlier results whole.
pub fn check_interrupt() -> Result<()> {
    if interrupted() {
        Err(Error::Interrupted)
    } else {
        Ok(())
    }
}

/// Progress over a known number of basins, on stderr, with ETA; silent when `quiet` or when
/// stderr is not a terminal.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    /// A progress display for `total` units of work.
    pub fn new(total: u64, quiet: bool) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = indicatif::ProgressBar::with_draw_target(
                Some(total),
                indicatif::ProgressDrawTarget::stderr(),
            );
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} basins, ETA {eta} {msg}",
                )
                .expect("the template is a valid indicatif template"),
            );
            bar
        });
        Progress { bar }
    }
    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Monitor for Progress {
    fn cancelled(&self) -> bool {
        interrupted()
    }
    fn message(&self, msg: &str) {
        if let Some(b) = &self.bar {
            b.set_message(msg.to_string());
        }
    }
    fn unit_done(&self) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }
}
