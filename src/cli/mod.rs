//! The command line (clap): subcommands, flags and their help text. Parsing of flag values that
//! need more than clap's types (grids, height lists) lives here too, with input-error messages
//! that name the flag.

pub mod assess;
pub mod assess_files;
pub mod basin;
pub mod check;
pub mod coefficients;
pub mod criteria;
pub mod diagram;
pub mod gz;
pub mod hydrostatics;
pub mod kg_limit;
pub mod load;
pub mod memory;
pub mod merge;
pub mod partial;
pub mod polar;
pub mod progress;
pub mod run;
pub mod shell;
pub mod simulate;
pub mod spectral;
pub mod sweep;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

pub use crate::ship::flags::{no_repeats, parse_grid, parse_values};

/// How much wave does this ship survive?
///
/// capsize reads a ship file (hull, GZ table, bilge keels), builds the nonlinear roll model,
/// computes safe basins of the roll equation in regular beam waves for each wave height, and
/// compares them with the "IMO minimum ship" whose righting lever just meets the IMO 2008 IS Code
/// criteria (Hasanudin & Chen 2015). Start with `capsize assess ships/coaster45.toml`.
///
/// Exit codes: 0 success, 1 wrong input (the message names the file, key or flag),
/// 2 I/O or internal failure, 3 `check` found a deviation, 4 `criteria --fail-on-criteria`
/// found a failing criterion.
#[derive(Debug, Parser)]
#[command(name = "capsize", version, about, long_about, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands (docs/cli.md).
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The whole method: criteria, both GZ polynomials, the roll model, safe basins for every wave
    /// height (real and IMO minimum ship), survivability curves and pictures, in an output directory.
    Assess(AssessArgs),
    /// IMO 2008 IS Code Part A 2.2 criteria table for the real ship.
    Criteria(CriteriaArgs),
    /// The resolved roll model: inertia, GZ fits, damping components, B1/B2, excitation.
    Coefficients(CoefficientsArgs),
    /// One safe basin as a CSV grid (1 safe, 0 capsized) and its area.
    Basin(BasinArgs),
    /// Survivability for every combination of values of one or more ship-file keys.
    Sweep(SweepArgs),
    /// Recompute a survivability CSV and fail (exit 3) on any deviation beyond the tolerance.
    Check(CheckArgs),
    /// Largest KG meeting IMO 2008 IS Code Part A 2.2 (naming the governing criterion) and, with
    /// `--height H`, survivability >= 100 % at H; bisection to 0.5 mm.
    KgLimit(KgLimitArgs),
    /// The capsize diagram over wave periods: limiting height, GIM 50 %, capsize from rest,
    /// Melnikov onset and breaking height per period, and the worst period.
    Diagram(DiagramArgs),
    /// Roll time histories of the real ship from one start, in regular waves or realisations of
    /// the irregular sea: CSV, pictures (roll against time, phase plane over the safe basin),
    /// statistics beside the linear prediction.
    Simulate(SimulateArgs),
    /// The limiting (significant) wave height against heading, per speed: CSV and a polar
    /// picture, with the cases where the 1-DOF model is not valid flagged.
    Polar(PolarArgs),
    /// Combine the partial results of `--shard I/N` runs into the files the unsharded command
    /// writes (byte for byte), refusing shards of different studies, missing or duplicated ones.
    Merge(MergeArgs),
    /// Shell completions on stdout: `capsize completions bash > /etc/bash_completion.d/capsize`.
    Completions(CompletionsArgs),
    /// The man page capsize(1) in roff on stdout: `capsize man | man -l -`.
    Man,
    /// Upright hydrostatics of a `[geometry]` hull per draught: table, CSV and picture.
    Hydrostatics(hydrostatics::HydrostaticsArgs),
    /// The GZ curve of the loading condition, in calm water or on a regular wave (`[geometry]`).
    Gz(gz::GzArgs),
}

/// `capsize completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    pub shell: CompletionShell,
}

/// Shells with completions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CompletionShell {
    /// GNU bash.
    Bash,
    /// Z shell.
    Zsh,
    /// fish.
    Fish,
}

/// Colours of the basin pictures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum PaletteChoice {
    /// Hasanudin & Chen's white, green, blue, red.
    #[default]
    Paper,
    /// Colour-blind safe (Okabe & Ito): white, yellow, blue, vermillion.
    Colourblind,
}

/// Flags shared by the commands that compute basins.
#[derive(Debug, Clone, Args, Default)]
pub struct RunFlags {
    /// Worker threads for the basin grid (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// No progress display on stderr.
    #[arg(long, short)]
    pub quiet: bool,
    /// Basin grid, `N` (N x N cells) or `N1xN2` (roll x rate); overrides `basin.grid`.
    #[arg(long, value_name = "N|N1xN2")]
    pub grid: Option<String>,
    /// Simulated time per trajectory, s; overrides `basin.duration_s`.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// RK4 time step, s; overrides `basin.time_step_s`.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub time_step: Option<f64>,
    /// Integrate every cell to the end: no calm-water energy exit and no certified trapping
    /// regions (the reference the early exits are exact against; the same results, slower).
    #[arg(long)]
    pub no_early_exit: bool,
    /// Refuse a run whose estimated memory (grid x basins kept x conditions, realisations,
    /// pictures) is above this many GB; default half of the physical memory (or of the
    /// container's limit).
    #[arg(long, value_name = "GB", allow_negative_numbers = true)]
    pub max_memory_gb: Option<f64>,
}

impl RunFlags {
    /// How basins are computed under these flags.
    pub fn basin_options(&self) -> crate::basin::Options {
        if self.no_early_exit {
            crate::basin::Options::full()
        } else {
            crate::basin::Options::default()
        }
    }
}

/// `--set KEY=VALUE`, one value per key: any single case of a `sweep`, reproduced alone.
#[derive(Debug, Clone, Args, Default)]
pub struct SetFlags {
    /// `KEY=VALUE`: set a numeric ship-file key by dotted path for this run (e.g.
    /// `hull.kg_m=3.2`), as one case of `sweep`. `hull.kg_m` and `hull.gm_m` are one loading
    /// condition: setting one moves the other (GM = GM0 - (KG - KG0)) and the GZ curve follows.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Accept inputs that no ship can have (GZ above half the breadth, a heel table in radians,
    /// a displacement in kg) as warnings instead of errors; recorded with every verdict.
    #[arg(long)]
    pub allow_implausible: bool,
}

/// `--no-search` and `--height-tolerance`: the limit search past the configured heights
/// (docs/method.md 13).
#[derive(Debug, Clone, Args)]
pub struct SearchFlags {
    /// Do not search past the configured heights for the limiting and zero-survivability heights.
    #[arg(long)]
    pub no_search: bool,
    /// Width to which the limit search bisects the limiting and zero heights, m.
    #[arg(long, value_name = "M", default_value_t = crate::study::assess::DEFAULT_HEIGHT_TOLERANCE, allow_negative_numbers = true)]
    pub height_tolerance: f64,
}

impl SearchFlags {
    /// The limit-search settings; `None` with `--no-search`.
    pub fn settings(&self) -> crate::Result<Option<crate::study::assess::SearchSettings>> {
        search_settings(self.no_search, self.height_tolerance)
    }
}

/// `--condition NAME`: one `[[condition]]` of the ship file.
#[derive(Debug, Clone, Args)]
pub struct ConditionFlag {
    /// Only this `[[condition]]` of the file (by name); default: every condition.
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
}

impl ConditionFlag {
    /// The condition asked for, if any.
    pub fn name(&self) -> Option<&str> {
        self.condition.as_deref()
    }
}

/// `--condition NAME` for a command that computes one loading condition.
#[derive(Debug, Clone, Args, Default)]
pub struct OneConditionFlag {
    /// Compute this `[[condition]]` of the file (by name) instead of the file's own loading
    /// condition (its `[hull]`); `--set` applies on top of it.
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
}

impl OneConditionFlag {
    /// The condition asked for, if any.
    pub fn name(&self) -> Option<&str> {
        self.condition.as_deref()
    }
}

/// How basins are run, `--set` and `--condition NAME`: the flags, in this order, of every
/// command that computes one loading condition.
#[derive(Debug, Clone, Args, Default)]
pub struct CaseFlags {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub run: RunFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub set: SetFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub condition: OneConditionFlag,
}

/// `capsize assess`.
#[derive(Debug, Args)]
pub struct AssessArgs {
    /// Ship file (TOML, see the README).
    pub ship: PathBuf,
    /// Output directory (default: capsize-out/<file stem>).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Wave heights, `start:stop:step` or a list `0,0.5,1` (m); overrides `waves.heights_m`.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub heights: Option<String>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub search: SearchFlags,
    /// Print summary.json to stdout instead of the short human summary.
    #[arg(long)]
    pub json: bool,
    /// Colours of the basin pictures.
    #[arg(long, value_enum, default_value_t = PaletteChoice::Paper)]
    pub palette: PaletteChoice,
    /// Name for the "prepared by" line of report.html's signature block.
    #[arg(long, value_name = "NAME")]
    pub prepared_by: Option<String>,
    /// Name for the "checked by" line of report.html's signature block.
    #[arg(long, value_name = "NAME")]
    pub checked_by: Option<String>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub run: RunFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub set: SetFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub condition: ConditionFlag,
    /// In an irregular sea: compute only block I of N (0-based) of the (Hs, realisation) cases,
    /// blocks contiguous and balanced by estimated cost, and write a partial result
    /// (`partial.json`; default directory capsize-out/<file stem>-shard-I-of-N) for
    /// `capsize merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
}

/// `capsize criteria`.
#[derive(Debug, Args)]
pub struct CriteriaArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub set: SetFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub condition: ConditionFlag,
    /// Which rules the weather criterion follows: IS Code 2008 A 2.3, or the SGISC dead-ship
    /// Level 1 check (MSC.1/Circ.1627: the same chain with the extended steepness table).
    #[arg(long, value_enum, default_value_t = WeatherRules::IsCode2008)]
    pub rules: WeatherRules,
    /// Exit with code 4 when any criterion fails (2.2, or 2.3 when the ship file has `[wind]`).
    #[arg(long)]
    pub fail_on_criteria: bool,
}

/// `--rules` of `capsize criteria`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum WeatherRules {
    /// IMO 2008 IS Code Part A 2.3 (Table 2.3.4-4).
    #[value(name = "is-code-2008")]
    IsCode2008,
    /// MSC.1/Circ.1627 dead-ship Level 1 (extended steepness table, recalled: check it).
    #[value(name = "sgisc-dead-ship-l1")]
    SgiscDeadShipL1,
}

/// `capsize coefficients`.
#[derive(Debug, Args)]
pub struct CoefficientsArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// JSON instead of a report.
    #[arg(long)]
    pub json: bool,
    /// Also evaluate the Ikeda components at this roll amplitude (deg).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub roll_amplitude_deg: Option<f64>,
    /// Also evaluate the Ikeda components at this roll frequency (rad/s; default omega_n).
    #[arg(long, value_name = "RAD_S", allow_negative_numbers = true)]
    pub frequency_rad_s: Option<f64>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub set: SetFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub condition: OneConditionFlag,
}

/// Which ship of the method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ShipChoice {
    /// The real ship.
    Real,
    /// The IMO minimum ship.
    Imo,
}

/// `capsize basin`.
#[derive(Debug, Args)]
pub struct BasinArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// Wave height H, m.
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub height: f64,
    /// Which ship.
    #[arg(long = "ship", value_enum, default_value_t = ShipChoice::Real)]
    pub ship_kind: ShipChoice,
    /// Write the grid CSV here (one row per rate, top row = highest rate; 1 safe, 0 capsized);
    /// `-` writes it to stdout (with `--json`, as the `csv` field of the JSON).
    #[arg(long, value_name = "FILE|-")]
    pub out: Option<PathBuf>,
    /// JSON on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub case: CaseFlags,
}

/// `capsize sweep`.
#[derive(Debug, Args)]
#[command(mut_arg("no_search", |a| a.help(
    "Do not search past the configured heights for each case's limiting and zero-survivability heights"
)))]
pub struct SweepArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// `KEY=V1,V2,...` or `KEY=start:stop:step`, KEY a numeric ship-file key by dotted path
    /// (e.g. `bilge_keel.breadth_ratio=0,0.02,0.04`). Several give the cartesian product.
    #[arg(
        long = "set",
        value_name = "KEY=VALUES",
        required = true,
        allow_hyphen_values = true
    )]
    pub set: Vec<String>,
    /// Accept inputs that no ship can have (GZ above half the breadth, a heel table in radians,
    /// a displacement in kg) as warnings instead of errors; recorded with every verdict.
    #[arg(long)]
    pub allow_implausible: bool,
    /// Output directory (default: capsize-out/<file stem>-sweep).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Wave heights, `start:stop:step` or a list (m); overrides `waves.heights_m`.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub heights: Option<String>,
    /// JSON on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub search: SearchFlags,
    /// Compute only block I of N (0-based) of the cases, blocks contiguous and balanced by
    /// estimated cost, and write a partial result (`partial.json`; default directory
    /// capsize-out/<file stem>-sweep-shard-I-of-N) for `capsize merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub run: RunFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub condition: OneConditionFlag,
}

/// `capsize diagram`.
#[derive(Debug, Args)]
pub struct DiagramArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// Wave periods, s: a list `6,7,8` or `start:stop:step`.
    #[arg(
        long,
        value_name = "LIST|a:b:c",
        allow_hyphen_values = true,
        conflicts_with = "frequency_ratios"
    )]
    pub periods: Option<String>,
    /// Encounter frequency over the real ship's natural roll frequency, omega_e / omega_n: a list
    /// or `start:stop:step` (default 0.6:1.4:0.05, 17 periods).
    #[arg(long, value_name = "LIST|a:b:c", allow_hyphen_values = true)]
    pub frequency_ratios: Option<String>,
    /// Output directory (default: capsize-out/<file stem>-diagram).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Width to which each height is bisected, m.
    #[arg(long, value_name = "M", default_value_t = crate::study::assess::DEFAULT_HEIGHT_TOLERANCE, allow_negative_numbers = true)]
    pub height_tolerance: f64,
    /// Print summary.json to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Compute only block I of N (0-based) of the periods, blocks contiguous and balanced by
    /// estimated cost, and write a partial result (`partial.json`; default directory
    /// capsize-out/<file stem>-diagram-shard-I-of-N) for `capsize merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub case: CaseFlags,
}

/// `capsize simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// Wave height H, m (a significant height Hs when `waves.spectrum` is irregular).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub height: f64,
    /// Start at t = 0: roll angle (deg) and roll rate (deg/s), e.g. `10,0` (default `0,0`, the
    /// upright ship at rest).
    #[arg(long, value_name = "ROLL_DEG,RATE_DEG_S", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Realisations of the irregular sea (default `waves.realisations`; irregular seas only).
    #[arg(long, value_name = "N")]
    pub realisations: Option<usize>,
    /// Output directory (default: capsize-out/<file stem>-simulate).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print summary.json to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub case: CaseFlags,
}

/// `capsize polar`.
#[derive(Debug, Args)]
pub struct PolarArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// Headings mu, deg (0 following, 90 beam from starboard, 180 head seas): a list
    /// `0,45,90` or `start:stop:step`, each in [0, 360).
    #[arg(long, value_name = "LIST|a:b:c", allow_hyphen_values = true)]
    pub headings: String,
    /// Ship speeds, kn: a list (default: `hull.speed_kn`).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub speeds_kn: Option<String>,
    /// Output directory (default: capsize-out/<file stem>-polar).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Width to which each limiting height of regular waves is bisected, m.
    #[arg(long, value_name = "M", default_value_t = crate::study::assess::DEFAULT_HEIGHT_TOLERANCE, allow_negative_numbers = true)]
    pub height_tolerance: f64,
    /// Closeness tolerance of the MSC.1/Circ.1228 4.2.3 screens, a fraction in (0, 1): T_E
    /// counts as close to T_R (synchronous) or T_R/2 (parametric) within this share of it. The
    /// circular gives no number; the default 0.15 is capsize's choice (overrides
    /// `polar.screen_tolerance`).
    #[arg(long, value_name = "FRACTION", allow_negative_numbers = true)]
    pub screen_tolerance: Option<f64>,
    /// Print summary.json to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub run: RunFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub set: SetFlags,
}

/// `capsize merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The output directories of the `--shard I/N` runs of one study, every shard once, in any
    /// order.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output directory (default: the unsharded command's, e.g. capsize-out/<file stem>-sweep).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the merged summary.json to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Nothing on stdout but the JSON of `--json` (errors and warnings still go to stderr).
    #[arg(long, short)]
    pub quiet: bool,
}

/// `capsize check`.
#[derive(Debug, Args)]
#[command(mut_arg("condition", |a| a.help("Recompute this `[[condition]]` of the file (by name); default: the condition recorded in the baseline's summary.json, else the file's own `[hull]`")))]
pub struct CheckArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// A survivability.csv written by `capsize assess` (its summary.json beside it, if present,
    /// supplies the grid and settings).
    #[arg(long, value_name = "FILE")]
    pub baseline: PathBuf,
    /// Allowed deviation, percentage points (areas are compared as percentages of the IMO area).
    #[arg(
        long,
        value_name = "PCT",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub tolerance: f64,
    /// JSON on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub case: CaseFlags,
}

/// `capsize kg-limit`.
#[derive(Debug, Args)]
#[command(mut_arg("condition", |a| a.help("Only this `[[condition]]` of the file (by name)")))]
pub struct KgLimitArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// Also find the largest KG at which mean survivability is >= 100 % at this wave height, m
    /// (two basins per step: the ship file's grid and duration apply).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub height: Option<f64>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub condition: ConditionFlag,
    /// Output directory of the limiting-KG curve of a `[cross_curves]` file
    /// (default: capsize-out/<file stem>-kg-limit).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Compute only block I of N (0-based) of the cases (the conditions, then the displacements
    /// of the cross curves), blocks contiguous and balanced by estimated cost, and write a
    /// partial result (`partial.json`; default directory
    /// capsize-out/<file stem>-kg-limit-shard-I-of-N) for `capsize merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub run: RunFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub set: SetFlags,
}

/// The limit-search settings of `--no-search` and `--height-tolerance`.
pub fn search_settings(
    no_search: bool,
    tolerance: f64,
) -> crate::Result<Option<crate::study::assess::SearchSettings>> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(crate::input_err!(
            "`--height-tolerance` must be a positive height in m; found {tolerance}"
        ));
    }
    Ok((!no_search).then_some(crate::study::assess::SearchSettings { tolerance }))
}
