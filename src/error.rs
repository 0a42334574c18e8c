//! The library's error type and the exit codes of the command-line contract
//! (docs/cli.md: 1 input, 2 I/O or internal, 3 `check` deviation, 4 a failing criterion under
//! `criteria --fail-on-criteria`).

use std::path::{Path, PathBuf};

/// Everything that can go wrong in capsize, sorted by who must act.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input is wrong: a ship file, a key, a value or a flag. The message names it.
    #[error("{0}")]
    Input(String),
    /// Reading or writing a file failed.
    #[error("{action} `{path}`: {source}", path = path.display())]
    Io {
        /// What was being done ("cannot write", "cannot read").
        action: &'static str,
        /// The file concerned.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A failure inside capsize that is not the user's input (a bug or a resource limit).
    #[error("internal error: {0}")]
    Internal(String),
    /// The run was interrupted (SIGINT or SIGTERM) before it finished; nothing was written.
    #[error("interrupted; no output was written")]
    Interrupted,
    /// The same, with what the run was doing and which results are therefore as they were.
    #[error("interrupted {0}")]
    InterruptedIn(String),
    /// `capsize check` found deviations beyond the tolerance.
    #[error("{0}")]
    Deviation(String),
    /// `capsize criteria --fail-on-criteria` found a criterion that does not pass.
    #[error("{0}")]
    CriteriaFailed(String),
}

/// Shorthand used throughout the library.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// The process exit code for this error (docs/cli.md, "Exit codes").
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 1,
            Error::Io { .. } | Error::Internal(_) => 2,
            // The shell's SIGINT status; the binary reports 143 after SIGTERM.
            Error::Interrupted | Error::InterruptedIn(_) => 130,
            Error::Deviation(_) => 3,
            Error::CriteriaFailed(_) => 4,
        }
    }

    /// An I/O error on `path`.
    pub fn io(action: &'static str, path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            action,
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Build an [`Error::Input`] from a format string.
#[macro_export]
macro_rules! input_err {
    ($($arg:tt)*) => { $crate::error::Error::Input(format!($($arg)*)) };
}
