//! `capsize check`: recompute a design's survivability curve and compare it with a baseline
//! `survivability.csv`, column by column and height by height; exit 3 beyond the tolerance.
//! The grid and integration settings come from the baseline's `summary.json` when it sits beside
//! it (flags override), so a CI job compares like with like.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::load::{Conditions, origin, overrides, to_json};
use crate::basin::BasinCache;
use crate::cli::CheckArgs;
use crate::cli::progress::Progress;
use crate::ship::{self, file as shipfile};
use crate::study::assess;
use crate::study::survival::COLUMNS;
use crate::{Error, Result, input_err};

/// The columns a baseline must have: those of docs/cli.md (`lim`, written since, is compared
/// when present).
const REQUIRED: &[&str] = COLUMNS.split_at(8).0;

/// A baseline survivability table.
#[derive(Debug, Clone)]
pub struct Baseline {
    /// Column names of the file.
    pub header: Vec<String>,
    /// Rows of numbers, in header order.
    pub rows: Vec<Vec<f64>>,
}

/// What to do with a table of `sweep` instead of one design's survivability.csv.
const SWEEP_ADVICE: &str = "`check` compares one design: run `capsize assess SHIP --set KEY=VALUE` for the case to keep as the baseline and give its `survivability.csv`, or compare sweeps by running the sweep again and diffing `sweep.csv` (the same inputs give the same bytes)";

/// Parse a baseline `survivability.csv`; anything else is an input error saying why (a table
/// of `sweep` says what to do instead).
pub fn parse_baseline(text: &str, name: &str) -> Result<Baseline> {
    let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| input_err!("`{name}` is not a CSV file: {e}"))?
        .iter()
        .map(str::to_string)
        .collect();
    // sweep.csv: the swept keys, then the survivability columns; sweep_limits.csv: the keys,
    // then the limits of each case.
    let at = |c: &str| header.iter().position(|h| h == c);
    if let Some(i) = at("wave_height_m").filter(|&i| i > 0) {
        return Err(input_err!(
            "`{name}` is a sweep table (`sweep.csv`: one row per case and wave height, swept keys {} before `wave_height_m`); {SWEEP_ADVICE}",
            keys(&header[..i])
        ));
    }
    if let (Some(i), Some(_)) = (at("limiting_wave_height_m"), at("criteria_pass")) {
        return Err(input_err!(
            "`{name}` is a sweep table (`sweep_limits.csv`: one row per case, swept keys {}); {SWEEP_ADVICE}",
            keys(&header[..i])
        ));
    }
    for c in REQUIRED {
        if !header.iter().any(|h| h == c) {
            return Err(input_err!(
                "`{name}` is not a capsize survivability.csv: column `{c}` is missing (expected columns {})",
                REQUIRED.join(", ")
            ));
        }
    }
    let mut rows = Vec::new();
    for (i, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| input_err!("`{name}` row {}: {e}", i + 2))?;
        let row = rec
            .iter()
            .zip(&header)
            .map(|(v, h)| {
                v.trim().parse::<f64>().map_err(|_| {
                    input_err!(
                        "`{name}` row {}, column `{h}`: `{v}` is not a number",
                        i + 2
                    )
                })
            })
            .collect::<Result<Vec<f64>>>()?;
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(input_err!("`{name}` has a header but no rows"));
    }
    Ok(Baseline { header, rows })
}

/// `a`, `b` in backticks.
fn keys(k: &[String]) -> String {
    k.iter()
        .map(|k| format!("`{k}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Baseline {
    fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.header.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// One compared value.
#[derive(Debug, Clone, Serialize)]
pub struct Deviation {
    /// Wave height, m.
    pub wave_height_m: f64,
    /// Column.
    pub column: String,
    /// Baseline value.
    pub baseline: f64,
    /// Recomputed value.
    pub current: f64,
    /// Deviation in percentage points (areas as % of the baseline IMO area; gim/lim x 100).
    pub deviation_pct_points: f64,
    /// Within the tolerance?
    pub ok: bool,
}

#[derive(Serialize)]
struct CheckOut<'a> {
    program: &'static str,
    version: &'static str,
    ship: &'a str,
    ship_file: String,
    ship_sha256: &'a str,
    baseline: String,
    /// The ship file named by the baseline's summary.json, when it is there.
    baseline_ship_file: Option<&'a str>,
    /// Its SHA-256 as recorded there (absent in summaries written before it was recorded).
    baseline_ship_sha256: Option<&'a str>,
    /// The ship file's bytes differ from those the baseline was computed from (same ship name):
    /// deviations may come from that edit.
    ship_file_changed: bool,
    tolerance_pct_points: f64,
    settings_from: &'a str,
    #[serde(flatten)]
    compared: &'a Compared<'a>,
    deviations: &'a [Deviation],
    failures: usize,
    /// No value beyond the tolerance (the exit code is 0).
    pass: bool,
}

/// Who wrote a baseline, from its summary.json.
#[derive(Debug, Default)]
struct Provenance<'a> {
    ship: Option<&'a str>,
    ship_file: Option<&'a str>,
    ship_sha256: Option<&'a str>,
    /// The `[[condition]]` the baseline was computed for.
    condition: Option<&'a str>,
}

impl<'a> Provenance<'a> {
    fn of(summary: &'a serde_json::Value) -> Self {
        let text = |v: Option<&'a serde_json::Value>| v.and_then(serde_json::Value::as_str);
        Provenance {
            ship: text(summary.get("ship").and_then(|s| s.get("name"))),
            ship_file: text(summary.get("ship_file")),
            ship_sha256: text(summary.get("ship_sha256")),
            condition: text(summary.get("condition")),
        }
    }
}

/// A baseline made for another ship is refused, naming both: its summary.json names a ship
/// other than the ship file's `name`. The same ship with other bytes (an edited file) is
/// compared, and said (returns true).
fn same_ship(base: &Provenance, baseline: &str, ship: &str, file: &str, sha: &str) -> Result<bool> {
    let base_sha = base.ship_sha256.unwrap_or("not recorded");
    let base_file = base.ship_file.unwrap_or("not recorded");
    match base.ship {
        Some(name) if name != ship => Err(input_err!(
            "`{baseline}` was made for the ship \"{name}\" (ship file `{base_file}`, SHA-256 {base_sha}), not for \"{ship}\" (`{file}`, SHA-256 {sha}); give the ship file the baseline was made for, or make a baseline for this ship with `capsize assess {file}`"
        )),
        _ => Ok(base.ship_sha256.is_some_and(|b| b != sha)),
    }
}

/// Copy the grid and integration settings recorded in a `summary.json` into the ship table;
/// `None` when it records none, else the heights its limit search added (exactly as computed),
/// which are not configured heights and stay out of `waves.heights_m`.
fn settings_from_summary(
    table: &mut toml::Table,
    summary: &serde_json::Value,
) -> Result<Option<Vec<f64>>> {
    let Some(basin) = summary.get("ship").and_then(|s| s.get("basin")) else {
        return Ok(None);
    };
    // The `--set KEY=VALUE` of the run that wrote the baseline: the same loading condition.
    if let Some(o) = summary.get("overrides").and_then(|o| o.as_object()) {
        let sets: Vec<(String, f64)> = o
            .iter()
            .filter_map(|(k, v)| {
                Some((
                    k.strip_prefix("--set ")?.to_string(),
                    v.as_str()?.parse().ok()?,
                ))
            })
            .collect();
        shipfile::set_keys(table, &sets)?;
    }
    let num = |v: &serde_json::Value| v.as_f64();
    let pair = |k: &str| -> Option<[f64; 2]> {
        let a = basin.get(k)?.as_array()?;
        Some([num(a.first()?)?, num(a.get(1)?)?])
    };
    if let Some([a, b]) = pair("grid") {
        shipfile::set_value(
            table,
            "basin.grid",
            toml::Value::Array(vec![(a as i64).into(), (b as i64).into()]),
        )?;
    }
    for (field, key) in [
        ("roll_range_rad", "basin.roll_range_rad"),
        ("rate_range_rad_s", "basin.rate_range_rad_s"),
    ] {
        if let Some([a, b]) = pair(field) {
            shipfile::set_value(table, key, toml::Value::Array(vec![a.into(), b.into()]))?;
        } else if basin.get(field).and_then(|v| v.as_str()) == Some("auto") {
            shipfile::set_value(table, key, toml::Value::String("auto".into()))?;
        }
    }
    for (field, key) in [
        ("duration_s", "basin.duration_s"),
        ("time_step_s", "basin.time_step_s"),
    ] {
        if let Some(v) = basin.get(field).and_then(num) {
            shipfile::set_key(table, key, v)?;
        }
    }
    // The heights the baseline was computed for (they may have come from `--heights`); those its
    // limit search added are returned apart: bisection heights can be closer than the configured
    // heights may be (two of them would share a picture name).
    let list = |v: Option<&serde_json::Value>| {
        v.and_then(|h| h.as_array()).and_then(|h| {
            h.iter()
                .map(serde_json::Value::as_f64)
                .collect::<Option<Vec<f64>>>()
        })
    };
    let heights = list(
        summary
            .get("ship")
            .and_then(|s| s.get("waves"))
            .and_then(|w| w.get("heights_m")),
    );
    if let Some(values) = heights {
        shipfile::set_value(
            table,
            "waves.heights_m",
            toml::Value::Array(values.into_iter().map(toml::Value::Float).collect()),
        )?;
    }
    let added = list(
        summary
            .get("limit_search")
            .and_then(|s| s.get("added_heights_m")),
    );
    Ok(Some(added.unwrap_or_default()))
}

/// Two wave heights are one row: equal to 1e-9 relative (the CSV keeps 15 significant digits).
fn same_height(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// `[a, b]` of heights, m, to 3 decimals (all digits when 3 would merge two).
fn height_list(h: &[f64]) -> String {
    let short: Vec<String> = h.iter().map(|v| format!("{v:.3}")).collect();
    let distinct = short.windows(2).all(|w| w[0] != w[1]);
    if distinct {
        short.join(", ")
    } else {
        h.iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Where the settings come from without a summary.json.
const NO_SUMMARY: &str = "the ship file (no summary.json beside the baseline; flags override)";

/// Which rows and which loading condition were compared (the JSON output and the report).
#[derive(Debug, Serialize)]
struct Compared<'a> {
    /// The `[[condition]]` recomputed (`None`: the file's own `[hull]`).
    condition: Option<&'a str>,
    /// Where the condition came from.
    condition_from: &'static str,
    /// The configured heights, m (every one has a row in the baseline).
    configured_heights_m: Vec<f64>,
    /// The baseline's other rows, the heights of its limit search, m, recomputed as such.
    search_heights_m: Vec<f64>,
    /// Rows of the baseline that cannot be recomputed (search heights in an irregular sea), m.
    not_compared_heights_m: Vec<f64>,
}

impl Compared<'_> {
    fn describe(&self) -> String {
        let mut s = format!(
            "compared the rows at the {} configured height(s) ({} m)",
            self.configured_heights_m.len(),
            height_list(&self.configured_heights_m)
        );
        if !self.search_heights_m.is_empty() {
            let _ = write!(
                s,
                " and at the {} limit-search height(s) of the baseline ({} m)",
                self.search_heights_m.len(),
                height_list(&self.search_heights_m)
            );
        }
        if !self.not_compared_heights_m.is_empty() {
            let _ = write!(
                s,
                "; not compared: the {} row(s) at {} m, which are not configured heights and cannot be recomputed in an irregular sea (no limit search there)",
                self.not_compared_heights_m.len(),
                height_list(&self.not_compared_heights_m)
            );
        }
        match self.condition {
            Some(c) => {
                let _ = write!(
                    s,
                    "; loading condition \"{c}\" (from {})",
                    self.condition_from
                );
            }
            None => s.push_str("; loading condition: the ship file's own `[hull]`"),
        }
        s
    }
}

/// Run the check.
pub fn run(args: CheckArgs) -> Result<()> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        return Err(input_err!(
            "`--tolerance` must be >= 0 percentage points; found {}",
            args.tolerance
        ));
    }
    let name = args.baseline.display().to_string();
    let text = read_baseline(&args.baseline)?;
    let baseline = parse_baseline(&text, &name)?;
    let heights = baseline
        .column("wave_height_m")
        .expect("checked by parse_baseline");

    let source = ship::load::Source::read(&args.ship)?;
    let ship_name = source
        .table
        .get("name")
        .and_then(|v| v.as_str())
        .unwrap_or("ship")
        .to_string();
    let sha = source.sha256.clone();
    let summary_path = args.baseline.with_file_name("summary.json");
    let summary = read_summary(&summary_path)?;
    let base = summary.as_ref().map(Provenance::of).unwrap_or_default();
    let changed = same_ship(&base, &name, &ship_name, &origin(&args.ship), &sha)?;
    // The loading condition: `--condition`, else the one the baseline's summary records.
    let (condition, condition_from) = match (args.case.condition.name(), base.condition) {
        (Some(c), _) => (Some(c), "`--condition`"),
        (None, Some(c)) => (Some(c), "the baseline's summary.json"),
        (None, None) => (None, "the ship file"),
    };
    // The baseline's settings go in under the flags, which override them.
    let mut found = (NO_SUMMARY, Vec::new());
    let mut recorded = |table: &mut toml::Table| -> Result<()> {
        if let Some(s) = &summary
            && let Some(added) = settings_from_summary(table, s)?
        {
            found = ("the baseline's summary.json (flags override)", added);
        }
        Ok(())
    };
    let mut o = overrides(
        &args.case.run,
        None,
        &args.case.set,
        Conditions::One(condition),
    );
    o.recorded = Some(&mut recorded);
    let ship = source.load(&mut o)?.into_first().ship;
    let (settings_from, added) = found;
    let configured = ship.waves.heights.clone();
    if let Some(&h) = configured
        .iter()
        .find(|&&c| !heights.iter().any(|&b| same_height(b, c)))
    {
        return Err(input_err!(
            "`{name}` has no row at the configured wave height {h} m: it has wave heights {heights:?} m but the settings ({settings_from}) give {configured:?} m; a baseline must be for the same heights"
        ));
    }
    // The baseline's other rows are limit-search heights: recomputed as the search computed
    // them (at the exact heights summary.json records) in regular waves; an irregular sea has
    // no search, so such rows cannot be recomputed there and are only listed.
    let irregular = ship.waves.spectrum.is_irregular();
    let mut search_heights = Vec::new();
    let mut not_compared = Vec::new();
    for &b in heights
        .iter()
        .filter(|&&b| !configured.iter().any(|&c| same_height(b, c)))
    {
        if irregular {
            not_compared.push(b);
        } else {
            let exact = added.iter().copied().find(|&a| same_height(a, b));
            search_heights.push(exact.unwrap_or(b));
        }
    }
    let model = super::load::build_model(&ship, &args.ship)?;
    let progress = Progress::new(
        (assess::basin_requests(&ship) + search_heights.len()) as u64,
        args.case.run.quiet,
    );
    let mut cache = BasinCache::with_options(args.case.run.basin_options());
    let result = assess::assess_at(&ship, &model, &mut cache, &progress, &search_heights);
    progress.finish();
    let a = result?;
    let compared = Compared {
        condition,
        condition_from,
        configured_heights_m: configured,
        search_heights_m: search_heights,
        not_compared_heights_m: not_compared,
    };
    let deviations = compare(&baseline, &a.survivability, args.tolerance);
    let failures = deviations.iter().filter(|d| !d.ok).count();
    if args.json {
        print!(
            "{}",
            to_json(&CheckOut {
                program: "capsize",
                version: crate::VERSION,
                ship: &ship.name,
                ship_file: origin(&args.ship),
                ship_sha256: &sha,
                baseline: name.clone(),
                baseline_ship_file: base.ship_file,
                baseline_ship_sha256: base.ship_sha256,
                ship_file_changed: changed,
                tolerance_pct_points: args.tolerance,
                settings_from,
                compared: &compared,
                deviations: &deviations,
                failures,
                pass: failures == 0,
            })?
        );
    } else {
        if changed {
            println!(
                "note: `{}` has changed since the baseline was made (SHA-256 {sha}, the baseline's summary.json records {}); deviations may come from that edit",
                origin(&args.ship),
                base.ship_sha256.unwrap_or_default()
            );
        }
        print!("{}", report(&deviations, args.tolerance, settings_from));
        println!("{}", compared.describe());
    }
    if failures > 0 {
        return Err(Error::Deviation(format!(
            "{failures} value(s) of `{name}` deviate by more than {} percentage points",
            args.tolerance
        )));
    }
    Ok(())
}

/// The baseline CSV's text; a missing or unreadable baseline is an input error that says so.
fn read_baseline(path: &Path) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| input_err!("cannot read the baseline `{}`: {e}", path.display()))
}

/// The `summary.json` beside the baseline: `None` if there is none; a file that is there but is
/// not JSON is an input error (silently falling back to other settings would mislead).
fn read_summary(path: &Path) -> Result<Option<serde_json::Value>> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None);
    };
    serde_json::from_str(&text).map(Some).map_err(|e| {
        input_err!(
            "`{}` beside the baseline is not valid JSON: {e}",
            path.display()
        )
    })
}

/// Compare every column per wave height. Areas are compared as a percentage of the baseline IMO
/// area, GIM and LIM as x100, percentages directly: all in percentage points.
pub fn compare(
    baseline: &Baseline,
    now: &crate::study::survival::Survivability,
    tolerance: f64,
) -> Vec<Deviation> {
    let columns: Vec<Option<Vec<f64>>> = COLUMNS.iter().map(|c| baseline.column(c)).collect();
    let imo_area = baseline.column("safe_area_imo").unwrap_or_default();
    let heights = baseline.column("wave_height_m").unwrap_or_default();
    let mut out = Vec::new();
    for r in &now.rows {
        // The baseline's row at this height (rows are matched by height, not position).
        let Some(i) = heights
            .iter()
            .position(|&h| same_height(h, r.wave_height_m))
        else {
            continue;
        };
        for (k, (column, current)) in COLUMNS.iter().zip(r.values()).enumerate().skip(1) {
            let Some(base) = columns[k].as_ref().map(|c| c[i]) else {
                continue;
            };
            let scale = match *column {
                "safe_area_ship" | "safe_area_imo" | "covered_area" if imo_area[i] > 0.0 => {
                    100.0 / imo_area[i]
                }
                "safe_area_ship" | "safe_area_imo" | "covered_area" | "gim" | "lim" => 100.0,
                _ => 1.0,
            };
            // Undefined on both sides (an empty reference basin) is agreement.
            let dev = if current.is_nan() && base.is_nan() {
                0.0
            } else {
                (current - base) * scale
            };
            out.push(Deviation {
                wave_height_m: r.wave_height_m,
                column: column.to_string(),
                baseline: base,
                current,
                deviation_pct_points: dev,
                ok: dev.abs() <= tolerance + 1e-9,
            });
        }
    }
    out
}

fn report(deviations: &[Deviation], tolerance: f64, settings_from: &str) -> String {
    let mut s = format!(
        "Check against the baseline (tolerance {tolerance} percentage points; settings from {settings_from})\n"
    );
    let _ = writeln!(
        s,
        "{:>8} {:<16} {:>14} {:>14} {:>12} {:>6}",
        "H [m]", "column", "baseline", "now", "dev [pp]", "ok"
    );
    let failures: Vec<&Deviation> = deviations.iter().filter(|d| !d.ok).collect();
    let worst = deviations.iter().max_by(|a, b| {
        a.deviation_pct_points
            .abs()
            .total_cmp(&b.deviation_pct_points.abs())
    });
    let shown: Vec<&Deviation> = if failures.is_empty() {
        worst.into_iter().collect()
    } else {
        failures
    };
    for d in shown {
        let _ = writeln!(
            s,
            "{:>8.3} {:<16} {:>14.6} {:>14.6} {:>12.4} {:>6}",
            d.wave_height_m,
            d.column,
            d.baseline,
            d.current,
            d.deviation_pct_points,
            if d.ok { "yes" } else { "NO" }
        );
    }
    let n_fail = deviations.iter().filter(|d| !d.ok).count();
    let _ = writeln!(
        s,
        "{} values compared, {} beyond the tolerance{}",
        deviations.len(),
        n_fail,
        if n_fail == 0 {
            " (largest deviation shown)"
        } else {
            ""
        }
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn baselines_of_another_format_are_input_errors() {
        let e = parse_baseline("a,b\n1,2\n", "x.csv").unwrap_err();
        assert_eq!(e.exit_code(), 1);
        assert!(e.to_string().contains("`wave_height_m`"), "{e}");
        let ok = "wave_height_m,safe_area_ship,safe_area_imo,covered_area,total_pct,covered_pct,mean_pct,gim\n0,1,2,1,50,50,50,1\n";
        let b = parse_baseline(ok, "s.csv").unwrap();
        assert_eq!(b.rows.len(), 1);
        assert_eq!(b.column("mean_pct").unwrap(), vec![50.0]);
        let bad = ok.replace(",50,1\n", ",zz,1\n");
        assert!(
            parse_baseline(&bad, "s.csv")
                .unwrap_err()
                .to_string()
                .contains("`zz`")
        );
    }
}
