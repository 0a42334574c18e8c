//! The command dispatcher: pick the thread pool, run the subcommand. Each subcommand lives in a
//! file of its own and reads like a table of contents: load, validate, compute, write.

use crate::cli::{Cli, Command};
use crate::{Error, Result, input_err};

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    let threads = match &cli.command {
        Command::Assess(a) => a.run.threads,
        Command::Basin(a) => a.case.run.threads,
        Command::Sweep(a) => a.run.threads,
        Command::Check(a) => a.case.run.threads,
        Command::KgLimit(a) => a.run.threads,
        Command::Diagram(a) => a.case.run.threads,
        Command::Simulate(a) => a.case.run.threads,
        Command::Polar(a) => a.run.threads,
        Command::Criteria(_)
        | Command::Coefficients(_)
        | Command::Merge(_)
        | Command::Completions(_)
        | Command::Hydrostatics(_)
        | Command::Gz(_)
        | Command::Man => None,
    };
    let pool = thread_pool(threads)?;
    pool.install(|| match cli.command {
        Command::Assess(a) => super::assess::run(a),
        Command::Criteria(a) => super::criteria::run(a),
        Command::Coefficients(a) => super::coefficients::run(a),
        Command::Basin(a) => super::basin::run(a),
        Command::Sweep(a) => crate::cli::sweep::run(a),
        Command::Check(a) => crate::cli::check::run(a),
        Command::Merge(a) => crate::cli::merge::run(a),
        Command::KgLimit(a) => crate::cli::kg_limit::run(a),
        Command::Diagram(a) => crate::cli::diagram::run(a),
        Command::Simulate(a) => crate::cli::simulate::run(a),
        Command::Polar(a) => crate::cli::polar::run(a),
        Command::Completions(a) => super::shell::print(&super::shell::completions_text(a.shell)),
        Command::Man => super::shell::print(&super::shell::man_page()?),
        Command::Hydrostatics(a) => crate::cli::hydrostatics::run(a),
        Command::Gz(a) => crate::cli::gz::run(a),
    })
}

/// Most worker threads accepted: more than a few per core only costs memory and scheduling.
const MAX_THREADS: usize = 256;

fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    if let Some(n) = threads
        && !(1..=MAX_THREADS).contains(&n)
    {
        return Err(input_err!(
            "`--threads` must be between 1 and {MAX_THREADS}; found {n}"
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Internal(format!("cannot start the thread pool: {e}")))
}
