//! `capsize assess`: the whole method for one ship, written to an output directory.

use std::path::{Path, PathBuf};
use std::time::Instant;

pub use super::assess_files::COMMAND;
use super::assess_files::{
    Outputs, Signoff, Staged, note_recovered, palette, render_result, stage_outputs,
};
use super::load::*;
use crate::basin::BasinCache;
use crate::cli::progress::Progress;
use crate::cli::{self};
use crate::report::files::{self, OutputSet};
use crate::study::assess;
use crate::study::shard::{Shard, Timing};
use crate::{Result, input_err};

pub fn run(args: cli::AssessArgs) -> Result<()> {
    let search = args.search.settings()?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let every = Conditions::Every(args.condition.name());
    let heights = args.heights.as_deref();
    let loaded = crate::ship::load(
        &args.ship,
        &mut overrides(&args.run, heights, &args.set, every),
    )?;
    let (listed, conditions) = (loaded.listed, loaded.conditions);
    let file = (loaded.text.as_str(), loaded.sha256.as_str());
    let first = &conditions[0].ship;
    crate::cli::memory::check(
        crate::study::memory::conditions_bytes(
            conditions.iter().map(|c| &c.ship),
            search.is_some(),
        ),
        args.run.max_memory_gb,
        &format!(
            "`assess` of {} condition(s) on {} x {} cells with {} height(s){}",
            conditions.len(),
            first.basin.grid[0],
            first.basin.grid[1],
            first.waves.heights.len(),
            if search.is_some() {
                " and the limit search"
            } else {
                ""
            }
        ),
    )?;
    if let Some(shard) = shard {
        return super::spectral::run_shard(&args, file, listed, conditions, shard);
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.ship, ""));
    // One output folder per loading condition, named after it.
    let mut targets: Vec<(Option<String>, PathBuf)> = Vec::new();
    if listed {
        for c in &conditions {
            let f = condition_folder(&c.name, &args.ship)?;
            if targets.iter().any(|(_, d)| d == &out.join(&f)) {
                return Err(input_err!(
                    "{}: two conditions share the output folder `{f}`; give them names that differ in letters or digits",
                    origin(&args.ship)
                ));
            }
            targets.push((Some(c.name.clone()), out.join(f)));
        }
    } else {
        targets.push((None, out.clone()));
    }
    // Every folder is locked before any work, so a second run cannot start on one of them
    // half-way through this one (and what a killed run left there is completed or removed).
    let mut locks = Vec::with_capacity(targets.len());
    for (_, dir) in &targets {
        let lock = files::lock_dir(dir)?;
        note_recovered(&lock, dir);
        locks.push(lock);
    }
    // Every condition is computed and staged in memory; the files of all of them are written in
    // one transaction at the end, so an interrupt or an error in a later condition leaves every
    // folder as the earlier run left it.
    let n = conditions.len();
    let mut set = OutputSet::new();
    let mut texts = Vec::with_capacity(n);
    for (i, (c, (name, dir))) in conditions.into_iter().zip(&targets).enumerate() {
        let staged = assess_one(&args, file, name.as_deref(), c, dir, search)
            .and_then(|s| crate::cli::progress::check_interrupt().map(|_| s))
            .map_err(|e| in_condition(e, name.as_deref(), i, n, &out))?;
        let mut text = String::new();
        if name.is_some() && !args.json {
            text.push_str(&format!("== condition \"{}\" ==\n", c_name(name)));
        }
        text.push_str(&staged.text);
        set.append(staged.files);
        texts.push(text);
    }
    crate::cli::progress::check_interrupt().map_err(|e| in_condition(e, None, n, n, &out))?;
    set.write()?;
    drop(locks);
    for t in texts {
        print!("{t}");
    }
    Ok(())
}

fn c_name(name: &Option<String>) -> &str {
    name.as_deref().unwrap_or("")
}

/// The folder of a `[[condition]]`, refused (exit 1) when the name makes one longer than a file
/// system allows.
pub(crate) fn condition_folder(name: &str, ship: &Path) -> Result<String> {
    let f = folder_name(name);
    if f.len() > MAX_FOLDER_BYTES {
        let shown: String = name.chars().take(40).collect();
        return Err(input_err!(
            "{}: `condition.name` \"{shown}...\" ({} bytes) makes an output folder name of {} bytes; give a name of at most {MAX_FOLDER_BYTES} letters and digits",
            origin(ship),
            name.len(),
            f.len()
        ));
    }
    Ok(f)
}

/// Longest folder name of a condition (file systems allow 255 bytes; the rest is headroom).
const MAX_FOLDER_BYTES: usize = 200;

/// An error of condition `i` of `n`: since nothing is written before every condition has
/// succeeded, say so, and which folders are therefore untouched.
fn in_condition(
    e: crate::Error,
    name: Option<&str>,
    i: usize,
    n: usize,
    out: &Path,
) -> crate::Error {
    let whole = if n > 1 {
        format!(
            "no output was written: the {n} conditions are written together, so every file under `{}` is as it was before this run",
            out.display()
        )
    } else {
        format!(
            "no output was written: every file in `{}` is as it was before this run",
            out.display()
        )
    };
    let during = match name {
        Some(c) => format!("during condition \"{c}\" ({} of {n})", i + 1),
        None if i >= n => "before writing".to_string(),
        None => "during the computation".to_string(),
    };
    match e {
        crate::Error::Interrupted => crate::Error::InterruptedIn(format!("{during}; {whole}")),
        crate::Error::Input(m) => match name {
            Some(c) if !m.starts_with("condition \"") => {
                crate::Error::Input(format!("condition \"{c}\": {m}\n{whole}"))
            }
            _ => crate::Error::Input(format!("{m}\n{whole}")),
        },
        crate::Error::Internal(m) => crate::Error::Internal(format!("{m}; {whole}")),
        e => e,
    }
}

fn assess_one(
    args: &cli::AssessArgs,
    (text, sha256): (&str, &str),
    condition: Option<&str>,
    c: Condition,
    out: &Path,
    search: Option<assess::SearchSettings>,
) -> Result<Staged> {
    if c.ship.waves.spectrum.is_irregular() {
        return super::spectral::run(args, text, condition, c, out.to_path_buf(), Shard::WHOLE)
            .map(|s| s.expect("an unsharded run stages its files"));
    }
    let start = Instant::now();
    let (ship, overrides) = (c.ship, c.applied);
    let model = build_model(&ship, &args.ship)?;
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }

    let progress = match search {
        Some(s) => Progress::estimated(
            assess::expected_requests(&ship, &model, s.tolerance),
            assess::basin_requests(&ship) as u64,
            args.run.quiet,
        ),
        None => Progress::new(assess::basin_requests(&ship) as u64, args.run.quiet),
    };
    let mut cache = BasinCache::with_options(args.run.basin_options());
    let result = assess::assess(&ship, &model, &mut cache, &progress, search);
    progress.finish();
    let a = result?;
    for w in &a.warnings {
        eprintln!("warning: {w}");
    }
    let timing = Timing {
        shard: Shard::WHOLE,
        cases: 1,
        wall_s: start.elapsed().as_secs_f64(),
        basins_computed: cache.computed(),
        basins_reused: cache.reused,
        threads: rayon::current_num_threads(),
    };
    let outputs = Outputs {
        ship_file: &origin(&args.ship),
        ship_sha256: sha256,
        condition,
        overrides: &overrides,
        ship: &ship,
        model: &model,
        a: &a,
        palette: palette(args.palette),
        basins_computed: cache.computed(),
        basins_reused: cache.reused,
        timings: std::slice::from_ref(&timing),
        signoff: &Signoff::of(args),
    };
    let (files, done) = stage_outputs(&outputs, out)?;
    let text = render_result(
        &outputs,
        &done,
        args.json,
        out,
        start.elapsed().as_secs_f64(),
    );
    Ok(Staged { files, text })
}
