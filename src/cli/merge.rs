//! `capsize merge DIR...`: the partial results of `--shard I/N` runs put back together into the
//! files the unsharded command writes. Reads `partial.json` of every directory, hands them to the
//! command that wrote them, which checks them (one study, one ship file, every shard once) and
//! writes its usual outputs.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use super::load::to_json;
use crate::cli::MergeArgs;
use crate::report::files::OutputSet;
use crate::study::shard::{self, Header, Partial};
use crate::{Error, Result, input_err};

/// The file a `--shard` run writes in its output directory.
pub const PARTIAL_FILE: &str = "partial.json";

/// Write `partial` as `DIR/partial.json` (atomically); returns the JSON written.
pub fn write_partial<S: Serialize, R: Serialize>(
    dir: &Path,
    partial: &Partial<S, R>,
) -> Result<String> {
    let json = to_json(partial)?;
    let mut files = OutputSet::new();
    files.add(dir.join(PARTIAL_FILE), json.clone().into_bytes());
    crate::cli::progress::check_interrupt()?;
    files.write()?;
    Ok(json)
}

/// Only the header of a partial result, to learn which command wrote it.
#[derive(serde::Deserialize)]
struct Probe {
    header: Header,
}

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
    match command.as_str() {
        super::sweep::COMMAND => super::sweep::merge(parts, out, args.json),
        other => Err(input_err!(
            "`{}` holds a partial result of `{other}`, which this capsize cannot merge",
            parts[0].0
        )),
    }
}

/// Read `DIR/partial.json`: (the directory as named, the JSON, its header).
fn read_partial(dir: &Path) -> Result<(String, serde_json::Value, Header)> {
    let name = dir.display().to_string();
    if !dir.is_dir() {
        return Err(input_err!(
            "`{name}` is not a directory: give the output directories of the `--shard I/N` runs"
        ));
    }
    let path = dir.join(PARTIAL_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(input_err!(
                "`{name}` has no {PARTIAL_FILE}: it is not the output of a `--shard I/N` run"
            ));
        }
        Err(e) => return Err(Error::io("cannot read", &path, e)),
    };
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| input_err!("`{}` is not valid JSON: {e}", path.display()))?;
    let probe: Probe = serde_json::from_value(value.clone())
        .map_err(|e| input_err!("`{}` is not a capsize partial result: {e}", path.display()))?;
    if probe.header.format != shard::FORMAT {
        return Err(input_err!(
            "`{name}` is a partial result in format `{}`; this capsize reads `{}`",
            probe.header.format,
            shard::FORMAT
        ));
    }
    Ok((name, value, probe.header))
}

/// The partial results as the command's types; an error names the directory.
pub fn typed<S: DeserializeOwned, R: DeserializeOwned>(
    parts: Vec<(String, serde_json::Value)>,
) -> Result<Vec<(String, Partial<S, R>)>> {
    parts
        .into_iter()
        .map(|(name, v)| {
            serde_json::from_value(v)
                .map(|p| (name.clone(), p))
                .map_err(|e| input_err!("`{name}/{PARTIAL_FILE}` is damaged: {e}"))
        })
        .collect()
}
