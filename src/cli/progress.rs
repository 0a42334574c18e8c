//! What the command line means by progress and cancellation: an indicatif bar on stderr (hidden
//! with `--quiet` or when stderr is not a terminal) and the SIGINT/SIGTERM flag set by the
//! signal handler. Both reach the computation only through [`crate::monitor::Monitor`].

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

use crate::monitor::Monitor;
use crate::{Error, Result};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// The signal that interrupted the run (0: none yet).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Mark the run as interrupted (also what the signal handler does).
pub fn request_interrupt() {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Whether SIGINT or SIGTERM has arrived.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// The exit status of an interrupted run, by the shell convention 128 + signal number: 130
/// after SIGINT (Ctrl-C), 143 after SIGTERM; 130 when interrupted otherwise.
pub fn interrupted_exit_code() -> i32 {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => 130,
        sig => 128 + sig,
    }
}

#[cfg(unix)]
extern "C" fn on_signal(sig: libc::c_int) {
    // Async-signal-safe only: atomics and `_exit`. A second signal ends the process at once,
    // without writing anything (files are only ever replaced by atomic renames).
    if INTERRUPTED.swap(true, Ordering::SeqCst) {
        // SAFETY: `_exit` is async-signal-safe.
        unsafe { libc::_exit(128 + sig) };
    }
    SIGNAL.store(sig, Ordering::SeqCst);
}

/// Install the SIGINT/SIGTERM handlers: the first signal asks the computation to stop (it is
/// polled inside every basin, so this takes a fraction of a second) and nothing is written;
/// the second exits at once.
pub fn install_signal_handlers() -> std::io::Result<()> {
    #[cfg(unix)]
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: a handler that only touches atomics and calls `_exit`, installed with
        // `sigaction` (SA_RESTART so interrupted system calls are resumed).
        let rc = unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            action.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(sig, &action, std::ptr::null_mut())
        };
        if rc != 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok(())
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

/// Progress over a known number of basins (or the cells of one basin), on stderr, with ETA;
/// silent when `quiet` or when stderr is not a terminal.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    /// Whether the bar counts the cells of one basin rather than basins.
    cells: bool,
    /// Basins announced so far (the first total and every [`Monitor::more_units`]): the bar's
    /// length is the larger of this and its estimate.
    announced: std::sync::Mutex<u64>,
}

impl Progress {
    /// A progress display for `total` basins.
    pub fn new(total: u64, quiet: bool) -> Self {
        Progress {
            bar: Self::bar(total, quiet, "basins"),
            cells: false,
            announced: std::sync::Mutex::new(total),
        }
    }

    /// A progress display for a study whose basins are only known as it goes (searches): the
    /// bar starts at the `estimate`, so its ETA means something from the start, and grows if
    /// more are announced than estimated: `known` basins the study will not announce (its
    /// configured ones) and every [`Monitor::more_units`].
    pub fn estimated(estimate: u64, known: u64, quiet: bool) -> Self {
        Progress {
            bar: Self::bar(estimate.max(known), quiet, "basins (estimated)"),
            cells: false,
            announced: std::sync::Mutex::new(known),
        }
    }

    /// A progress display for the `total` cells of one basin (decided = capsized, certainly
    /// safe, or integrated to the end).
    pub fn cells(total: u64, quiet: bool) -> Self {
        Progress {
            bar: Self::bar(total, quiet, "cells decided"),
            cells: true,
            announced: std::sync::Mutex::new(0),
        }
    }

    fn bar(total: u64, quiet: bool, unit: &str) -> Option<indicatif::ProgressBar> {
        (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = indicatif::ProgressBar::with_draw_target(
                Some(total),
                indicatif::ProgressDrawTarget::stderr(),
            );
            bar.set_style(
                indicatif::ProgressStyle::with_template(&format!(
                    "{{spinner}} [{{elapsed_precise}}] {{bar:30}} {{pos}}/{{len}} {unit}, ETA {{eta}} {{msg}}"
                ))
                .expect("the template is a valid indicatif template"),
            );
            bar
        })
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
        if let Some(b) = &self.bar
            && !self.cells
        {
            b.inc(1);
        }
    }
    fn cells(&self, done: u64, _total: u64) {
        if let Some(b) = &self.bar
            && self.cells
        {
            b.set_position(done);
        }
    }
    fn more_units(&self, n: u64) {
        // One lock for the count and the length: parallel studies announce at once, and the
        // bar must never be shortened below what was announced.
        let mut announced = self
            .announced
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *announced += n;
        if let Some(b) = &self.bar
            && b.length().is_some_and(|len| *announced > len)
        {
            b.set_length(*announced);
        }
    }
}
