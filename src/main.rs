//! The `capsize` binary: parse the command line, run the library, report errors with their
//! exit code (0 success, 1 input, 2 I/O or internal, 3 `check` deviation).

use clap::Parser;

fn main() {
    let cli = capsize::cli::Cli::parse();
    // SIGINT and SIGTERM only raise a flag: computations stop at the next basin and nothing is
    // written, so an earlier run's files stay whole.
    if let Err(e) = ctrlc::set_handler(capsize::output::request_interrupt) {
        eprintln!("warning: cannot install the interrupt handler: {e}");
    }
    if let Err(e) = capsize::commands::run(cli) {
        let err = anyhow::Error::new(e);
        eprintln!("error: {err:#}");
        let code = err
            .downcast_ref::<capsize::Error>()
            .map_or(2, capsize::Error::exit_code);
        std::process::exit(code);
    }
}
