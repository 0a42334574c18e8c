//! What a `--shard I/N` run writes and `merge` reads: `partial.json` (with the SHA-256 of its
//! results), `timings.json`, and the common end of writing a merged study. Every sharded command
//! uses it; none of them imports `merge`.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use super::load::to_json;
use crate::report::files::OutputSet;
use crate::study::shard::{self, Header, Partial, Timing};
use crate::{Error, Result, input_err};

/// The shards of a merge as read, before their types are known: each directory's name and its
/// `partial.json`.
pub type RawParts = Vec<(String, serde_json::Value)>;

/// The file a `--shard` run writes in its output directory.
pub const PARTIAL_FILE: &str = "partial.json";

/// Write `partial` as `DIR/partial.json` (atomically); returns the JSON written.
/// Key of the SHA-256 of a partial result's `results` (their JSON, keys sorted), written beside
/// them and checked by `merge`: an edited number or case value in a partial is refused.
const RESULTS_SHA256: &str = "results_sha256";

fn results_sha256(results: &serde_json::Value) -> String {
    crate::study::shard::sha256_hex(results.to_string().as_bytes())
}

pub fn write_partial<S: Serialize, R: Serialize>(
    dir: &Path,
    partial: &Partial<S, R>,
) -> Result<String> {
    let mut value = serde_json::to_value(partial)
        .map_err(|e| crate::Error::Internal(format!("cannot serialise the partial result: {e}")))?;
    let hash = results_sha256(&value["results"]);
    if let Some(obj) = value.as_object_mut() {
        obj.insert(RESULTS_SHA256.into(), serde_json::Value::String(hash));
    }
    let json = to_json(&value)?;
    let mut files = OutputSet::new();
    files.add(dir.join(PARTIAL_FILE), json.clone().into_bytes());
    crate::cli::progress::check_interrupt()?;
    files.write()?;
    Ok(json)
}

/// Write a `--shard` run's `partial.json` and say on stdout what the shard did (or print the
/// partial result with `--json`). `costs` are the estimated costs of every case of the study.
pub fn finish_shard<S: Serialize, R: Serialize>(
    out: &Path,
    partial: &Partial<S, R>,
    costs: &[u128],
    json: bool,
) -> Result<()> {
    let text = write_partial(out, partial)?;
    if json {
        print!("{text}");
        return Ok(());
    }
    let (h, t) = (&partial.header, &partial.timing);
    let range = h.cases.start..h.cases.end;
    let share = 100.0 * costs[range.clone()].iter().sum::<u128>() as f64
        / costs.iter().sum::<u128>().max(1) as f64;
    println!(
        "shard {}: cases {}..{} of {} ({share:.1} % of the estimated cost), {} basins computed, {} reused, in {:.1} s; partial result written to {}",
        h.shard,
        range.start,
        range.end,
        h.cases.total,
        t.basins_computed,
        t.basins_reused,
        t.wall_s,
        out.join(PARTIAL_FILE).display()
    );
    if range.is_empty() {
        println!(
            "this shard has no case: the study has {} cases for {} shards",
            h.cases.total, h.shard.count
        );
    }
    Ok(())
}

/// `timings.json`: how long each shard took. Not part of the results: it differs between runs.
#[derive(Serialize)]
struct Timings<'a> {
    program: &'static str,
    version: &'static str,
    note: &'static str,
    shards: &'a [Timing],
    wall_s_sum: f64,
}

/// The text of `timings.json` for the shards of a merged study, and the sum of their wall
/// times, s.
pub fn timings_json(timings: &[Timing]) -> Result<(String, f64)> {
    let wall_s_sum = timings.iter().map(|t| t.wall_s).sum();
    let text = to_json(&Timings {
        program: "capsize",
        version: crate::VERSION,
        note: "wall time and basin counts of each shard of the run (one shard for an unsharded run); a shard computes again the basins it shares with others",
        shards: timings,
        wall_s_sum,
    })?;
    Ok((text, wall_s_sum))
}

/// The common end of a study's `write_merged` (sweep, diagram): add `summary` as `summary.json`
/// and the shards' `timings.json` to `files`, write them all in `out` (unless interrupted) and
/// say what was written; `table` is the text for stdout, `basins` the (computed, reused) counts.
pub fn write_study(
    mut files: OutputSet,
    out: &Path,
    summary: String,
    timings: &[Timing],
    table: String,
    (computed, reused): (usize, usize),
) -> Result<Written> {
    let (timings_text, wall_s_sum) = timings_json(timings)?;
    files.add(out.join("summary.json"), summary.clone().into_bytes());
    files.add(out.join("timings.json"), timings_text.into_bytes());
    crate::cli::progress::check_interrupt()?;
    let written = files.write()?;
    Ok(Written {
        table,
        json: summary,
        files: written.len(),
        computed,
        reused,
        shards: timings.len(),
        wall_s_sum,
    })
}

/// `capsize merge` of a study whose merged files one call builds (sweep, diagram): check the
/// shards, say their warnings (`warn`), lock the output folder (`--out`, else `default_out`),
/// write what the unsharded command writes and say so unless `--quiet`.
pub fn merge_study<S, R>(
    parts: RawParts,
    out: Option<&Path>,
    (json, quiet): (bool, bool),
    default_out: impl Fn(&shard::Merged<S, R>) -> std::path::PathBuf,
    warn: impl Fn(&shard::Merged<S, R>),
    write_merged: impl Fn(&shard::Merged<S, R>, &Path) -> Result<Written>,
) -> Result<()>
where
    S: DeserializeOwned + PartialEq + Serialize,
    R: DeserializeOwned,
{
    let start = std::time::Instant::now();
    let parts: Vec<(String, Partial<S, R>)> = typed(parts)?;
    let merged = shard::merge(parts)?;
    warn(&merged);
    let out = out.map_or_else(|| default_out(&merged), Path::to_path_buf);
    let _lock = crate::report::files::lock_dir(&out)?;
    let done = write_merged(&merged, &out)?;
    if json || !quiet {
        done.print(json, &out, start.elapsed().as_secs_f64());
    }
    Ok(())
}

/// What a command's `write_merged` wrote, for the message on stdout.
pub struct Written {
    /// The table for stdout (ending in a newline).
    pub table: String,
    /// `summary.json`, printed instead with `--json`.
    pub json: String,
    /// Files written.
    pub files: usize,
    /// Distinct basins of the study (what one process computes).
    pub computed: usize,
    /// Basin requests answered by an earlier one.
    pub reused: usize,
    /// Shards merged (1 for an unsharded run).
    pub shards: usize,
    /// Their wall times added up, s.
    pub wall_s_sum: f64,
}

impl Written {
    /// The summary (or the table and a closing line) on stdout.
    pub fn print(&self, json: bool, out: &Path, seconds: f64) {
        if json {
            print!("{}", self.json);
            return;
        }
        print!("{}", self.table);
        let shards = if self.shards > 1 {
            format!(
                " from {} shards (their wall times add up to {:.1} s)",
                self.shards, self.wall_s_sum
            )
        } else {
            String::new()
        };
        println!(
            "{} basins computed, {} reused; {} files written to {}{shards} in {seconds:.1} s",
            self.computed,
            self.reused,
            self.files,
            out.display(),
        );
    }
}

/// Only the header of a partial result, to learn which command wrote it.
#[derive(serde::Deserialize)]
struct Probe {
    header: Header,
}

/// Read `DIR/partial.json`: (the directory as named, the JSON, its header).
pub fn read_partial(dir: &Path) -> Result<(String, serde_json::Value, Header)> {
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
    parts: RawParts,
) -> Result<Vec<(String, Partial<S, R>)>> {
    parts
        .into_iter()
        .map(|(name, mut v)| {
            let recorded = v
                .as_object_mut()
                .and_then(|o| o.remove(RESULTS_SHA256))
                .and_then(|h| h.as_str().map(str::to_string));
            let Some(recorded) = recorded else {
                return Err(input_err!(
                    "`{name}/{PARTIAL_FILE}` has no `{RESULTS_SHA256}`: it was not written by this capsize, or was edited; recompute the shard"
                ));
            };
            let now = results_sha256(&v["results"]);
            if now != recorded {
                return Err(input_err!(
                    "`{name}/{PARTIAL_FILE}`: its results do not match their `{RESULTS_SHA256}` (recorded {}, now {}): the numbers or case values were changed after the shard wrote them; recompute the shard",
                    &recorded[..recorded.len().min(12)],
                    &now[..12]
                ));
            }
            serde_json::from_value(v)
                .map(|p| (name.clone(), p))
                .map_err(|e| input_err!("`{name}/{PARTIAL_FILE}` is damaged: {e}"))
        })
        .collect()
}
