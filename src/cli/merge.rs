//! `capsize merge DIR...`: the partial results of `--shard I/N` runs put back together into the
//! files the unsharded command writes. Reads `partial.json` of every directory, hands them to the
//! command that wrote them (by the command its header records, in [`STUDIES`]), which checks
//! them (one study, one ship file, every shard once) and writes its usual outputs.

use std::path::Path;

use super::partial::{RawParts, read_partial};
use crate::cli::MergeArgs;
use crate::{Result, input_err};

/// How a sharded command merges its partial results: (directory, JSON) of every shard, the
/// output directory, `--json`, `--quiet`.
pub type MergeFn = fn(RawParts, Option<&Path>, bool, bool) -> Result<()>;

/// The sharded studies, by the command their partial results record.
pub const STUDIES: [(&str, MergeFn); 4] = [
    (super::sweep::COMMAND, super::sweep::merge),
    (super::diagram::COMMAND, super::diagram::merge),
    (super::kg_limit::COMMAND, super::kg_limit::merge),
    (super::assess_files::COMMAND, super::spectral::merge),
];

/// Run `capsize merge`.
pub fn run(args: MergeArgs) -> Result<()> {
    let mut parts = Vec::with_capacity(args.dirs.len());
    let mut command: Option<(String, String)> = None;
    for dir in &args.dirs {
        let (name, value, header) = read_partial(dir)?;
        match &command {
            None => command = Some((name.clone(), header.command.clone())),
            Some((first, c)) if *c != header.command => {
                return Err(input_err!(
                    "`{first}` is a shard of `{c}` but `{name}` a shard of `{}`: not one study",
                    header.command
                ));
            }
            Some(_) => {}
        }
        parts.push((name, value));
    }
    let Some((_, command)) = command else {
        return Err(input_err!(
            "`merge` needs the partial result directories of a `--shard` study"
        ));
    };
    let out = args.out.as_deref();
    match STUDIES.iter().find(|(c, _)| *c == command) {
        Some((_, merge)) => merge(parts, out, args.json, args.quiet),
        None => Err(input_err!(
            "`{}` holds a partial result of `{command}`, which this capsize cannot merge",
            parts[0].0
        )),
    }
}
