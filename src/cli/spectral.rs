//! `capsize assess` of a ship in an irregular sea, in one process or as `--shard I/N`, and
//! `capsize merge` of its shards. The cases are the (Hs, realisation) pairs and the regular-wave
//! comparison per height ([`crate::study::spectral`]). A shard computes its block of cases and
//! writes a partial result that records the resolved ship-file table; a merge rebuilds the ship
//! from it and writes the files of `assess` from the results of every case. The run in one
//! process is the merge of one shard of 1, through the same [`write_merged`], so the sharded and
//! unsharded files are the same bytes; wall times and thread counts are in `timings.json`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::assess_files::{
    COMMAND, Done, Outputs, Signoff, Staged, note_recovered, palette, render_result, stage_outputs,
};
use super::load::{Condition, build_model, default_out, folder_name, origin, study_out};
use crate::basin::BasinCache;
use crate::cli::progress::Progress;
use crate::cli::{self, partial};
use crate::report::files;
use crate::ship::{self, Ship, file as shipfile};
use crate::study::shard::{self, Header, Merged, Partial, Shard, Timing};
use crate::study::spectral::{self, CaseResult};
use crate::{Result, input_err};

/// The definition of a spectral assessment, recorded by every shard and compared by a merge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpectralStudy {
    /// Name of the ship.
    pub ship_name: String,
    /// The `[[condition]]` assessed (`None` when the file lists none).
    pub condition: Option<String>,
    /// Command-line overrides (flag -> value as given).
    pub overrides: BTreeMap<String, String>,
    /// The significant heights, m.
    pub significant_heights_m: Vec<f64>,
    /// Realisations per height.
    pub realisations: usize,
    /// Whether the limit search was asked for (it changes only the verdict in an irregular sea).
    pub search_asked: bool,
    /// Colours of the basin pictures ("paper" or "colourblind").
    pub palette: String,
    /// The names for report.html's signature block.
    pub signoff: Signoff,
    /// The ship-file table with the condition and the overrides applied (TOML), from which a
    /// merge rebuilds the ship the shards computed.
    pub ship_table: String,
}

/// SHA-256 of the study definition and the validated ship, as the program resolved them.
fn inputs_sha256(study: &SpectralStudy, ship: &Ship) -> String {
    let text =
        serde_json::to_string(&(crate::VERSION, study, ship)).expect("validated inputs serialise");
    shard::sha256_hex(text.as_bytes())
}

/// `assess --shard I/N`: one condition, in an irregular sea, or a clear refusal.
pub fn run_shard(
    args: &cli::AssessArgs,
    (text, _): (&str, &str),
    listed: bool,
    conditions: Vec<Condition>,
    shard: Shard,
) -> Result<()> {
    let name = origin(&args.ship);
    if conditions.len() > 1 {
        let names: Vec<String> = conditions
            .iter()
            .map(|c| format!("\"{}\"", c.name))
            .collect();
        return Err(input_err!(
            "`--shard` splits one assessment: {name} lists {} loading conditions ({}); choose one with `--condition NAME` and shard each separately",
            conditions.len(),
            names.join(", ")
        ));
    }
    let c = conditions.into_iter().next().expect("one condition");
    if !c.ship.waves.spectrum.is_irregular() {
        return Err(input_err!(
            "`--shard` on `assess` splits the (Hs, realisation) cases of an irregular sea, but {name} has regular waves (`waves.spectrum` = \"regular\"); shard regular-wave studies with `sweep`, `diagram` or `kg-limit`, which take `--shard I/N` too"
        ));
    }
    let out = study_out(args.out.as_deref(), &args.ship, "", Some(shard));
    let condition = listed.then(|| c.name.clone());
    let lock = files::lock_dir(&out)?;
    note_recovered(&lock, &out);
    run(args, text, condition.as_deref(), c, out, shard).map(|_| ())
}

/// Compute block `this` of the cases of a spectral assessment: with `Shard::WHOLE` stage the
/// files of `assess` for `out` and return them (the caller writes them), otherwise write the
/// partial result. The caller holds the lock on `out`.
pub(crate) fn run(
    args: &cli::AssessArgs,
    text: &str,
    condition: Option<&str>,
    c: Condition,
    out: PathBuf,
    this: Shard,
) -> Result<Option<Staged>> {
    let start = Instant::now();
    let name = origin(&args.ship);
    let ship = c.ship;
    let model = build_model(&ship, &args.ship)?;
    let study = SpectralStudy {
        ship_name: ship.name.clone(),
        condition: condition.map(str::to_string),
        overrides: c.applied,
        significant_heights_m: ship.waves.heights.clone(),
        realisations: ship.waves.realisations,
        search_asked: !args.search.no_search,
        palette: match args.palette {
            cli::PaletteChoice::Paper => "paper",
            cli::PaletteChoice::Colourblind => "colourblind",
        }
        .to_string(),
        signoff: Signoff::of(args),
        ship_table: toml::to_string(&c.table).map_err(|e| {
            crate::Error::Internal(format!("cannot write the ship-file table: {e}"))
        })?,
    };
    let cases = spectral::cases(&ship);
    let costs: Vec<u128> = cases.iter().map(|&k| spectral::cost(&ship, k)).collect();
    let range = shard::partition(&costs, this.count)[this.index].clone();
    let header = Header::new(
        COMMAND,
        this,
        &range,
        cases.len(),
        &name,
        text,
        inputs_sha256(&study, &ship),
    );
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    let setup = spectral::setup(&ship, &model)?;
    for w in &setup.warnings {
        eprintln!("warning: {w}");
    }
    let units: usize = 2 + cases[range.clone()]
        .iter()
        .map(|&k| spectral::requests(&ship, k))
        .sum::<usize>();
    let progress = Progress::new(units as u64, args.run.quiet);
    let mut cache = BasinCache::with_options(args.run.basin_options());
    let result = spectral::compute(&ship, &model, &setup, range.clone(), &mut cache, &progress);
    progress.finish();
    let (results, driven) = result?;
    crate::cli::progress::check_interrupt()?;
    let partial = Partial {
        header,
        study,
        results,
        timing: Timing::new(
            this,
            range.len(),
            start,
            cache.computed() + driven,
            cache.reused,
        ),
    };
    if this != Shard::WHOLE {
        return partial::finish_shard(&out, &partial, &costs, args.json).map(|_| None);
    }
    let merged = shard::whole(partial)?;
    let (files, done, outputs) = write_merged(&merged, &out)?;
    // What only the combined results show (capsizes within the transient); the setup's warnings
    // were printed above.
    for w in outputs
        .a
        .warnings
        .iter()
        .filter(|w| !setup.warnings.contains(w))
    {
        eprintln!("warning: {w}");
    }
    let text = outputs.render(&done, args.json, &out, start.elapsed().as_secs_f64());
    Ok(Some(Staged { files, text }))
}

/// What [`write_merged`] rebuilt, kept for the summary on stdout.
pub(crate) struct Rebuilt {
    ship: Ship,
    model: crate::roll::RollModel,
    a: crate::study::assess::Assessment,
    overrides: BTreeMap<String, String>,
    ship_file: String,
    ship_sha256: String,
    condition: Option<String>,
    palette: crate::report::plot::Palette,
    computed: usize,
    reused: usize,
    timings: Vec<Timing>,
    signoff: Signoff,
}

impl Rebuilt {
    fn outputs(&self) -> Outputs<'_> {
        Outputs {
            ship_file: &self.ship_file,
            ship_sha256: &self.ship_sha256,
            condition: self.condition.as_deref(),
            overrides: &self.overrides,
            ship: &self.ship,
            model: &self.model,
            a: &self.a,
            palette: self.palette,
            basins_computed: self.computed,
            basins_reused: self.reused,
            timings: &self.timings,
            signoff: &self.signoff,
        }
    }

    fn render(&self, done: &Done, json: bool, out: &Path, seconds: f64) -> String {
        render_result(&self.outputs(), done, json, out, seconds)
    }
}

/// Rebuild the ship from the merged study, assemble the assessment from every case's result
/// and stage the files of `assess` for `out` (the caller writes them). Used by the run in one
/// process and by `capsize merge`.
pub(crate) fn write_merged(
    merged: &Merged<SpectralStudy, CaseResult>,
    out: &Path,
) -> Result<(files::OutputSet, Done, Rebuilt)> {
    let study = &merged.study;
    let name = &merged.header.ship_file;
    let table = shipfile::parse_table(&study.ship_table, name)?;
    let ship = ship::from_table(table, name)?;
    if inputs_sha256(study, &ship) != merged.header.inputs_sha256 {
        return Err(crate::Error::Internal(format!(
            "the ship rebuilt from the partial results of `{name}` is not the one the shards computed (inputs hash)"
        )));
    }
    let model = build_model(&ship, Path::new(name))?;
    let setup = spectral::setup(&ship, &model)?;
    let a = spectral::assemble(&ship, &model, setup, &merged.results, study.search_asked)?;
    // Every basin request in case order, the calm pair with the first case.
    let keys: Vec<Vec<String>> = merged
        .results
        .iter()
        .map(|r| {
            let calm = r.calm.iter().flat_map(|c| &c.records);
            calm.map(|b| shard::sha256_hex(b.key.as_bytes()))
                .chain(r.basin_keys.iter().cloned())
                .collect()
        })
        .collect();
    let reuse = shard::reuse(keys.iter().map(|k| k.iter().map(String::as_str)));
    let (computed, reused) = shard::reuse_counts(&reuse);
    let rebuilt = Rebuilt {
        ship,
        model,
        a,
        overrides: study.overrides.clone(),
        ship_file: name.clone(),
        ship_sha256: merged.header.ship_sha256.clone(),
        condition: study.condition.clone(),
        palette: palette(match study.palette.as_str() {
            "colourblind" => cli::PaletteChoice::Colourblind,
            _ => cli::PaletteChoice::Paper,
        }),
        computed,
        reused,
        timings: merged.timings.clone(),
        signoff: study.signoff.clone(),
    };
    let (files, done) = stage_outputs(&rebuilt.outputs(), out)?;
    Ok((files, done, rebuilt))
}

/// `capsize merge` of the shards of a spectral assessment: check them, then write what the
/// unsharded `assess` writes (into `--out`, default capsize-out/<file stem>, and there into the
/// condition's folder when the file lists `[[condition]]`).
pub fn merge(parts: partial::RawParts, out: Option<&Path>, json: bool, quiet: bool) -> Result<()> {
    let start = Instant::now();
    let parts: Vec<(String, Partial<SpectralStudy, CaseResult>)> = partial::typed(parts)?;
    let merged = shard::merge(parts)?;
    let mut out = out.map_or_else(
        || default_out(Path::new(&merged.header.ship_file), ""),
        Path::to_path_buf,
    );
    if let Some(c) = &merged.study.condition {
        out = out.join(folder_name(c));
    }
    let lock = files::lock_dir(&out)?;
    note_recovered(&lock, &out);
    let (set, done, rebuilt) = write_merged(&merged, &out)?;
    crate::cli::progress::check_interrupt()?;
    set.write()?;
    for w in rebuilt.model.warnings.iter().chain(&rebuilt.a.warnings) {
        eprintln!("warning: {w}");
    }
    if json || !quiet {
        print!(
            "{}",
            rebuilt.render(&done, json, &out, start.elapsed().as_secs_f64())
        );
    }
    Ok(())
}
