//! The `capsize` binary: parse the command line, run the library, report errors with their
//! exit code (0 success, 1 input, 2 I/O or internal, 3 `check` deviation).

use clap::Parser;

fn main() {
    let cli = match capsize::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // A wrong flag is wrong input: exit 1 (docs/cli.md), not clap's usage code 2.
            // `--help` and `--version` also arrive here, on stdout, with success.
            let code = if e.use_stderr() { 1 } else { 0 };
            let _ = e.print();
            std::process::exit(code);
        }
    };
    // Like other Unix filters, end quietly when the reader of stdout goes away
    // (`capsize basin ... | head -1`) instead of panicking in `println!`. Output files are
    // complete by the time anything is printed.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE at start-up, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // The first SIGINT or SIGTERM only raises a flag: computations stop within a fraction of a
    // second (it is polled inside every basin) and nothing is written, so an earlier run's
    // files stay whole; a second one exits at once.
    if let Err(e) = capsize::cli::progress::install_signal_handlers() {
        eprintln!("warning: cannot install the interrupt handler: {e}");
    }
    if let Err(e) = capsize::cli::run::run(cli) {
        // Printed with `Display`, not as an anyhow chain: every variant's message already ends
        // with its cause (an `Io` error shows the OS error), which a chain would print twice.
        eprintln!("error: {e}");
        let code = match e {
            // The shell convention: 128 + the signal number (130 SIGINT, 143 SIGTERM).
            capsize::Error::Interrupted | capsize::Error::InterruptedIn(_) => {
                capsize::cli::progress::interrupted_exit_code()
            }
            _ => e.exit_code(),
        };
        std::process::exit(code);
    }
}
