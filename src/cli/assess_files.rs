//! The files and text of one assessment (summary.json, the survivability CSV, the pictures,
//! report.html, the table on stdout), staged for one transaction; shared by the regular-wave
//! `assess` and the spectral assessment, which does not import `assess`.
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

use serde::Serialize;

use super::load::*;
use crate::Result;
use crate::cli::{self};
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::roll::RollModel;
use crate::ship::{self, Ship};
use crate::stability::criteria::CriteriaReport;
use crate::stability::intact::with_warnings;
use crate::stability::weather::WeatherReport;
use crate::study::assess::{self, Assessment};
use crate::study::shard::Timing;

/// `summary.json` of `assess`.
#[derive(Serialize)]
struct Summary<'a> {
    program: &'static str,
    version: &'static str,
    command: String,
    ship_file: String,
    /// SHA-256 of the ship file's bytes (`check` refuses a baseline of another ship by it).
    ship_sha256: String,
    /// The `[[condition]]` assessed (absent when the file lists none).
    #[serde(skip_serializing_if = "Option::is_none")]
    condition: Option<&'a str>,
    overrides: &'a BTreeMap<String, String>,
    conventions: Conventions,
    ship: &'a Ship,
    model: &'a RollModel,
    criteria: &'a CriteriaReport,
    /// IS Code 2008 A 2.3 (`null` without `[wind]`).
    weather: Option<&'a WeatherReport>,
    survivability: &'a crate::study::survival::Survivability,
    /// Largest error (%) of the roll damping against simplified Ikeda over 5 deg to 0.8 phi_v
    /// (`model.damping.fit_error` has the range; `null` when no coefficient comes from Ikeda).
    damping_fit_max_error_pct: Option<f64>,
    limiting_wave_height_m: Option<f64>,
    /// How far the limit can move with the grid, m (`limit_search.limit_uncertainty_m`).
    limit_uncertainty_m: Option<f64>,
    zero_survivability_height_m: Option<f64>,
    limit_search: Option<&'a assess::LimitSearch>,
    /// The wave slope of the limit and how it is measured (docs/method.md 3.3).
    wave_slope: WaveSlope,
    verdict: &'a str,
    basins: &'a [assess::BasinRecord],
    basins_computed: usize,
    basins_reused: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    irregular_sea: Option<SeaSummary<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    calm_water_explanation: Option<String>,
    warnings: Vec<String>,
    timings: &'static str,
}

/// `summary.json` `wave_slope`: the slope k H / 2 of the limit (k_p Hs / 2 in an irregular sea).
#[derive(Serialize)]
pub(crate) struct WaveSlope {
    /// How the slope is measured.
    pub basis: &'static str,
    /// The wave number used, rad/m.
    pub wave_number_rad_m: f64,
    /// The largest slope the linear excitation is meant for, deg.
    pub linear_slope_limit_deg: f64,
    /// The height at which the slope reaches it, m.
    pub linear_limit_height_m: f64,
    /// The slope at the limiting height, deg (`null` without a limit).
    pub limiting_wave_slope_deg: Option<f64>,
    /// Whether that slope is within the linear range (`null` without a limit).
    pub limit_in_linear_range: Option<bool>,
}

impl WaveSlope {
    pub(crate) fn of(k: f64, irregular: bool, limit: Option<f64>) -> WaveSlope {
        use crate::roll::wave_slope as ws;
        let slope = limit.map(|h| ws::slope_deg(k, h));
        WaveSlope {
            basis: ws::slope_basis(irregular),
            wave_number_rad_m: k,
            linear_slope_limit_deg: ws::LINEAR_SLOPE_LIMIT_DEG,
            linear_limit_height_m: ws::linear_limit_height(k),
            limiting_wave_slope_deg: slope,
            limit_in_linear_range: slope.map(ws::in_linear_range),
        }
    }
}

/// The irregular-sea part of `summary.json`.
#[derive(Serialize)]
struct SeaSummary<'a> {
    convention: String,
    sea: &'a crate::roll::seaway::Sea,
    exposure_convention: &'static str,
    per_significant_height: Vec<crate::study::stochastic::StochasticRow>,
    upright_capsize: Vec<crate::study::stochastic::CapsizeRate>,
    regular_waves_same_heights: &'a crate::study::survival::Survivability,
}

/// What the capsize probability of an irregular sea means.
const EXPOSURE_CONVENTION: &str = "upright ship at rest at t = 0 in each realisation; capsize probability P_c = 1 - exp(-r T) over the exposure time T = basin.duration_s, with the Poisson rate r fitted (censored exponential likelihood) to the capsizes after the start-up transient of 3 / (zeta omega_n); undefined when every start capsized within the transient (no time at risk)";

fn sea_summary(study: &assess::SeaStudy) -> SeaSummary<'_> {
    SeaSummary {
        convention: crate::study::stochastic::convention(&study.sea),
        sea: &study.sea,
        exposure_convention: EXPOSURE_CONVENTION,
        per_significant_height: study.heights.iter().map(|h| h.row()).collect(),
        upright_capsize: study.heights.iter().map(|h| h.rate).collect(),
        regular_waves_same_heights: &study.regular,
    }
}

/// The command name partial results of a spectral assessment carry.
pub const COMMAND: &str = "assess";

/// Say on stderr what a lock found of an earlier, killed run.
pub(crate) fn note_recovered(lock: &files::DirLock, dir: &Path) {
    let r = &lock.recovered;
    if r.completed > 0 {
        eprintln!(
            "note: `{}`: completed the renames of an earlier run that was killed while writing its results",
            dir.display()
        );
    }
    if r.discarded > 0 {
        eprintln!(
            "note: `{}`: removed {} staging folder(s) of an earlier run that was stopped before writing",
            dir.display(),
            r.discarded
        );
    }
}

/// One condition computed and its files built, not yet written.
pub(crate) struct Staged {
    /// Its files (with the folder's manifest).
    pub files: OutputSet,
    /// What to print on stdout once the files are in place.
    pub text: String,
}

/// The picture palette of a `--palette` choice.
pub(crate) fn palette(choice: cli::PaletteChoice) -> plot::Palette {
    match choice {
        cli::PaletteChoice::Paper => plot::Palette::Paper,
        cli::PaletteChoice::Colourblind => plot::Palette::ColourBlind,
    }
}

/// Everything the files of `assess` are written from: the same for one process and for the
/// merge of a sharded spectral assessment.
pub(crate) struct Outputs<'a> {
    /// The ship file as named on the command line.
    pub ship_file: &'a str,
    /// SHA-256 of its bytes.
    pub ship_sha256: &'a str,
    /// The `[[condition]]` assessed.
    pub condition: Option<&'a str>,
    /// Command-line overrides.
    pub overrides: &'a BTreeMap<String, String>,
    /// The validated ship.
    pub ship: &'a Ship,
    /// Its roll model.
    pub model: &'a RollModel,
    /// The assessment.
    pub a: &'a Assessment,
    /// Colours of the basin pictures.
    pub palette: plot::Palette,
    /// Distinct basins of the study.
    pub basins_computed: usize,
    /// Basin requests answered by an earlier one.
    pub basins_reused: usize,
    /// Wall time of each shard (one for a run in one process).
    pub timings: &'a [Timing],
    /// The names for report.html's signature block.
    pub signoff: &'a Signoff,
}

/// `--prepared-by` and `--checked-by`: the names in report.html's signature block (blank lines
/// to sign by hand when not given).
#[derive(Debug, Clone, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Signoff {
    /// Who prepared the assessment.
    pub prepared_by: Option<String>,
    /// Who checked it.
    pub checked_by: Option<String>,
}

impl Signoff {
    /// The names of `assess`'s flags.
    pub fn of(args: &cli::AssessArgs) -> Signoff {
        Signoff {
            prepared_by: args.prepared_by.clone(),
            checked_by: args.checked_by.clone(),
        }
    }
}

/// What [`stage_outputs`] staged.
pub(crate) struct Done {
    /// `summary.json`.
    pub json: String,
    /// Files to write (the manifest not counted).
    pub files: usize,
    /// Files of an earlier run (listed in its manifest) that this one does not write again and
    /// removes.
    pub stale: Vec<String>,
    /// The calm-water explanation, if any.
    pub calm_explanation: Option<String>,
}

/// Build every file of `assess` for `out`: the CSVs, pictures, `report.html` and
/// `summary.json` (none of them depends on how or where the run was made), `timings.json` and
/// the folder's manifest; nothing is written yet.
pub(crate) fn stage_outputs(o: &Outputs, out: &Path) -> Result<(OutputSet, Done)> {
    let (ship, model, a) = (o.ship, o.model, o.a);
    let criteria = &model.criteria;
    let mut files = OutputSet::new();
    files.add(
        out.join("survivability.csv"),
        a.survivability
            .to_csv(assess::slope_wave_number(a, model))
            .into_bytes(),
    );
    files.add(out.join("criteria.csv"), criteria.to_csv().into_bytes());
    let mut pictures = add_pictures(&mut files, out, ship, model, a, o.palette)?;
    if let Some(study) = &a.sea {
        (pictures.survivability, pictures.probability) =
            add_sea_outputs(&mut files, out, ship, model, study)?;
    }
    let sea_convention = a
        .sea
        .as_ref()
        .map(|study| crate::study::stochastic::convention(&study.sea));
    let warnings: Vec<String> = model.warnings.iter().chain(&a.warnings).cloned().collect();
    let calm_explanation = assess::calm_water_explanation(model, &a.survivability);
    let report = crate::report::html::report_html(&crate::report::html::ReportInput {
        version: crate::VERSION,
        generated_utc: &crate::report::html::generated_utc()?,
        ship_sha256: o.ship_sha256,
        prepared_by: o.signoff.prepared_by.as_deref(),
        checked_by: o.signoff.checked_by.as_deref(),
        ship_file: o.ship_file,
        condition: o.condition,
        overrides: o.overrides,
        ship,
        model,
        criteria,
        weather: model.weather.as_ref(),
        no_weather: NO_WIND,
        grid: assess::grid_of(ship, model),
        survivability: &a.survivability,
        search: a.search.as_ref(),
        slope_wave_number: assess::slope_wave_number(a, model),
        sea: a
            .sea
            .as_ref()
            .zip(sea_convention.as_deref())
            .map(|(study, convention)| crate::report::html::SeaReport {
                study,
                convention,
                probability_pngs: &pictures.probability,
            }),
        calm_explanation: calm_explanation.as_deref(),
        reference: reference_label(ship.imo.reference),
        conventions: FORCING_CONVENTION,
        warnings: &warnings,
        gz_png: &pictures.gz,
        weather_png: pictures.weather.as_deref(),
        survivability_png: &pictures.survivability,
        basin_pngs: &pictures.basins,
    });
    files.add(out.join("report.html"), report.into_bytes());
    let summary = Summary {
        program: "capsize",
        version: crate::VERSION,
        command: COMMAND.into(),
        ship_file: o.ship_file.to_string(),
        ship_sha256: o.ship_sha256.to_string(),
        condition: o.condition,
        overrides: o.overrides,
        conventions: conventions(ship.imo.reference),
        ship,
        model,
        criteria,
        weather: model.weather.as_ref(),
        survivability: &a.survivability,
        damping_fit_max_error_pct: model.damping.fit_max_error_pct,
        limiting_wave_height_m: a.survivability.limiting_height,
        limit_uncertainty_m: a.search.as_ref().and_then(|s| s.limit_uncertainty_m),
        zero_survivability_height_m: a.survivability.zero_height,
        limit_search: a.search.as_ref(),
        wave_slope: WaveSlope::of(
            assess::slope_wave_number(a, model),
            a.sea.is_some(),
            a.survivability.limiting_height,
        ),
        verdict: &a.survivability.verdict,
        basins: &a.records,
        basins_computed: o.basins_computed,
        basins_reused: o.basins_reused,
        irregular_sea: a.sea.as_ref().map(sea_summary),
        calm_water_explanation: calm_explanation.clone(),
        warnings,
        timings: "wall times and thread counts are in timings.json beside this file, so that this file is the same however the assessment was run (sharded or not, on any machine)",
    };
    let json = to_json(&summary)?;
    files.add(out.join("summary.json"), json.clone().into_bytes());
    let (timings, _) = super::partial::timings_json(o.timings)?;
    files.add(out.join("timings.json"), timings.into_bytes());
    crate::cli::progress::check_interrupt()?;
    let count = files.len();
    let stale = files.manifest(out, is_assess_output)?;
    Ok((
        files,
        Done {
            json,
            files: count,
            stale,
            calm_explanation,
        },
    ))
}

/// Whether `name` is a file `assess` writes: the only files a later run may remove from a
/// folder (and only when the folder's manifest says an earlier run wrote them).
pub(crate) fn is_assess_output(name: &str) -> bool {
    const FIXED: &[&str] = &[
        "survivability.csv",
        "criteria.csv",
        "summary.json",
        "survivability.png",
        "gz.png",
        "weather.png",
        "report.html",
        "timings.json",
        "stochastic.csv",
    ];
    let picture = |prefix: &str| {
        name.strip_prefix(prefix)
            .and_then(|r| r.strip_suffix("m.png"))
            .is_some_and(|h| h.parse::<f64>().is_ok())
    };
    FIXED.contains(&name) || picture("basin_H") || picture("probability_Hs")
}

/// The human summary for stdout, or `summary.json` with `--json`.
pub(crate) fn render_result(
    o: &Outputs,
    done: &Done,
    json: bool,
    out: &Path,
    seconds: f64,
) -> String {
    use std::fmt::Write as _;
    if json {
        return done.json.clone();
    }
    let mut w = String::new();
    let (ship, model, a) = (o.ship, o.model, o.a);
    let criteria = &model.criteria;
    let _ = writeln!(w, "capsize {}: {}", crate::VERSION, ship.name);
    let _ = writeln!(
        w,
        "{}",
        with_warnings(
            format!(
                "IMO 2008 IS Code Part A 2.2: {} ({} of {} criteria pass)",
                if criteria.all_pass { "PASS" } else { "FAIL" },
                criteria
                    .results
                    .iter()
                    .filter(|r| r.pass == Some(true))
                    .count(),
                criteria.results.len()
            ),
            &ship.warnings
        )
    );
    // The weather criterion's own warnings (table ranges, the roll period) stand beside its
    // verdict, as the ship file's stand beside 2.2.
    let weather_warnings: Vec<String> = model
        .warnings
        .iter()
        .filter(|m| m.starts_with("weather: "))
        .cloned()
        .collect();
    let _ = match &model.weather {
        Some(weather) => writeln!(
            w,
            "{}",
            with_warnings(
                format!(
                    "IMO 2008 IS Code Part A 2.3 (weather): {} (b/a = {}, phi0 = {} deg)",
                    if weather.all_pass { "PASS" } else { "FAIL" },
                    weather.ratio_b_a.map_or("-".into(), |r| format!("{r:.3}")),
                    weather.phi0_deg.map_or("-".into(), |p| format!("{p:.2}"))
                ),
                &weather_warnings
            )
        ),
        None => writeln!(w, "IMO 2008 IS Code Part A 2.3 (weather): {NO_WIND}"),
    };
    if let Some(e) = &model.damping.fit_error {
        let _ = writeln!(
            w,
            "Roll damping: largest error of B1 + B2 + B3 against simplified Ikeda {} % over {:.1} to {:.1} deg (at {:.1} deg)",
            crate::numbers::percent(e.max_pct, 2),
            e.range_deg[0],
            e.range_deg[1],
            e.at_deg
        );
    }
    // The model's and the run's own warnings (the ship file's stand beside the criteria).
    let model_warnings: Vec<String> = model
        .warnings
        .iter()
        .skip(ship.warnings.len())
        .chain(&a.warnings)
        .cloned()
        .collect();
    let _ = writeln!(
        w,
        "Survivability ({}; {}x{} grid, {} s): {}",
        reference_label(ship.imo.reference),
        ship.basin.grid[0],
        ship.basin.grid[1],
        ship.basin.duration,
        with_warnings(a.survivability.verdict.clone(), &model_warnings)
    );
    let _ = write!(
        w,
        "{}",
        a.survivability.to_table(
            reference_label(ship.imo.reference),
            assess::slope_wave_number(a, model)
        )
    );
    if let Some(study) = &a.sea {
        w.push_str(&sea_table(study));
    }
    if let Some(why) = &done.calm_explanation {
        let _ = writeln!(w, "Calm water: {why}");
    }
    let shards = if o.timings.len() > 1 {
        format!(
            " from {} shards (their wall times add up to {:.1} s)",
            o.timings.len(),
            o.timings.iter().map(|t| t.wall_s).sum::<f64>()
        )
    } else {
        String::new()
    };
    let _ = writeln!(
        w,
        "{} files written to {}{shards} in {seconds:.1} s{}",
        done.files,
        out.display(),
        if done.stale.is_empty() {
            String::new()
        } else {
            format!(
                "; {} file(s) of an earlier run that this one does not write again removed ({})",
                done.stale.len(),
                done.stale.join(", ")
            )
        }
    );
    w
}

/// The irregular-sea table of the human summary.
fn sea_table(study: &assess::SeaStudy) -> String {
    let mut s = format!(
        "{}\n{:>7} {:>9} {:>9} {:>9} {:>9} {:>6} {:>6} {:>6} {:>9} {:>18} {:>10} {:>9}\n",
        crate::study::stochastic::convention(&study.sea),
        "Hs [m]",
        "mean %",
        "p10 %",
        "p50 %",
        "p90 %",
        "GIM",
        "p10",
        "p90",
        "capsized",
        "rate [1/h]",
        "P_c(T)",
        "sig_phi",
    );
    for h in &study.heights {
        let r = h.row();
        s.push_str(&format!(
            "{:>7.3} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>6.3} {:>6.3} {:>6.3} {:>6}/{:<2} {:>18} {:>10} {:>6.2} deg\n",
            r.significant_height_m,
            r.mean_pct,
            r.mean_pct_p10,
            r.mean_pct_p50,
            r.mean_pct_p90,
            r.gim,
            r.gim_p10,
            r.gim_p90,
            r.upright_capsized,
            r.realisations,
            h.rate.rate_text(),
            h.rate.probability_text(),
            r.sigma_phi_spectral_rad.to_degrees(),
        ));
    }
    s.push_str("capsized: upright starts at rest that capsized within T; rate: Poisson rate after the transient (with no capsize after it, 0 and its 95 % upper bound; undefined with no time at risk); P_c(T) = 1 - exp(-rate T), T = basin.duration_s; sig_phi: linear spectral prediction\n");
    s
}

/// `stochastic.csv`, the probability maps and the irregular-sea survivability picture; returns
/// the picture and the maps (Hs m, PNG) for the report.
fn add_sea_outputs(
    files: &mut OutputSet,
    out: &Path,
    ship: &Ship,
    model: &RollModel,
    study: &assess::SeaStudy,
) -> Result<(Vec<u8>, PerHeight)> {
    files.add(
        out.join("stochastic.csv"),
        crate::study::stochastic::to_csv(&study.heights).into_bytes(),
    );
    let grid = assess::grid_of(ship, model);
    let caption = format!(
        "{} spectrum, T_p = {:.2} s, seed {}, {} components; start at t = 0",
        match ship.waves.spectrum {
            ship::SeaSpectrum::Jonswap { gamma } => format!("JONSWAP gamma {gamma}"),
            _ => "ITTC two-parameter".to_string(),
        },
        study.sea.peak_period,
        study.sea.seed,
        study.sea.components
    );
    let mut maps = Vec::new();
    for h in study.heights.iter().filter(|h| h.hs > 0.0) {
        // An interrupt stops the run between pictures too (each takes a fraction of a second).
        crate::cli::progress::check_interrupt()?;
        let png = plot::sea::probability_png(&plot::sea::ProbabilityMap {
            ship_name: &ship.name,
            hs: h.hs,
            grid,
            probability: &h.probability,
            realisations: h.rows.len(),
            caption: &caption,
        })?;
        files.add(
            out.join(format!("probability_Hs{:.2}m.png", h.hs)),
            png.clone(),
        );
        maps.push((h.hs, png));
    }
    let curve: Vec<(f64, f64, f64, f64)> = study
        .heights
        .iter()
        .map(|h| {
            let r = h.row();
            (h.hs, r.mean_pct, r.mean_pct_p10, r.mean_pct_p90)
        })
        .collect();
    crate::cli::progress::check_interrupt()?;
    let png = plot::sea::sea_survivability_png(&plot::sea::SeaCurves {
        ship_name: &ship.name,
        sea: &curve,
        regular: Some(&study.regular.rows),
        caption: format!(
            "{caption}; reference: {}",
            reference_label(ship.imo.reference)
        ),
    })?;
    files.add(out.join("survivability.png"), png.clone());
    Ok((png, maps))
}

fn add_pictures(
    files: &mut OutputSet,
    out: &Path,
    ship: &Ship,
    model: &RollModel,
    a: &Assessment,
    palette: plot::Palette,
) -> Result<Pictures> {
    let mut pictures = Pictures::default();
    let grid = assess::grid_of(ship, model);
    let forcing = match &a.sea {
        None if model.wave_restoring.is_some() => format!(
            "M0 cos(omega_e t), wave GZ(phi, t), T = {:.3} s, heading {:.0} deg",
            model.excitation.wave_period.value,
            model.excitation.heading * 180.0 / PI
        ),
        None => format!(
            "M0 cos(omega_e t), phase 0 at t = 0, T = {:.3} s, heading {:.0} deg",
            model.excitation.wave_period.value,
            model.excitation.heading * 180.0 / PI
        ),
        Some(s) => format!(
            "sea realisation 1 (seed {}), Hs = H, T_p = {:.3} s, heading {:.0} deg",
            s.sea.seed,
            s.sea.peak_period,
            model.excitation.heading * 180.0 / PI
        ),
    };
    let imo_label = reference_label(ship.imo.reference);
    // The heeled equilibria under a steady wind, both ships (docs/method.md, "Weather
    // criterion"): the basins are centred on them, not on upright.
    let mut equilibria = Vec::new();
    let mut basin_label = imo_label.to_string();
    if let Some(wind) = &model.wind {
        basin_label.push_str(&format!(
            "; steady wind heel moment W lw1 = {:.1} kN m",
            wind.moment / 1e3
        ));
        for (heel, who, hollow) in [
            (wind.heel_real, "real ship", true),
            (wind.heel_imo, "IMO minimum ship", false),
        ] {
            if let Some(phi) = heel {
                equilibria.push((
                    phi,
                    format!(
                        "{who}: heel under steady wind φ0 = {:.2}°",
                        phi.to_degrees()
                    ),
                    hollow,
                ));
            }
        }
    }
    let basins: Vec<BasinView> = match &a.sea {
        None => ship
            .waves
            .heights
            .iter()
            .zip(a.real.iter().zip(&a.imo))
            .map(|(&h, (r, i))| BasinView {
                h,
                real_safe: &r.safe,
                imo_safe: &i.safe,
                real_dt: r.integration.dt,
                imo_dt: i.integration.dt,
            })
            .collect(),
        Some(s) => s
            .heights
            .iter()
            .map(|h| {
                // The reference the survivability rows use: the same wave train with
                // `same-waves`, calm water otherwise.
                let (imo_safe, imo_dt) = match &h.first_imo {
                    Some((safe, dt)) => (&safe[..], *dt),
                    None => (&s.calm_imo_safe[..], s.calm_imo_dt),
                };
                BasinView {
                    h: h.hs,
                    real_safe: &h.first_safe,
                    imo_safe,
                    real_dt: h.first_dt,
                    imo_dt,
                }
            })
            .collect(),
    };
    let surv = &a.survivability;
    // The table at the loading condition's KG, as the fit and the criteria see it.
    let table = match &ship.gz {
        ship::GzInput::Table { heel, gz, .. } => Some((
            heel.as_slice(),
            crate::stability::gz::shifted_table(heel, gz, ship.kg_shift()),
        )),
        ship::GzInput::Polynomial(_) => None,
    };
    // The survivability, GZ and weather pictures, drawn side by side with the basins below
    // and added after them in this order.
    let survivability = || -> Result<Option<Vec<u8>>> {
        // In an irregular sea `add_sea_outputs` draws its own survivability picture.
        if a.sea.is_some() {
            return Ok(None);
        }
        crate::cli::progress::check_interrupt()?;
        plot::survivability_png(
            &ship.name,
            &surv.rows,
            surv.limiting_height,
            surv.zero_height,
            Some(crate::study::limit::breaking_height(
                model.excitation.wave_frequency,
            )),
            imo_label,
        )
        .map(Some)
    };
    let gz = || -> Result<Vec<u8>> {
        crate::cli::progress::check_interrupt()?;
        plot::gz_png(&plot::GzPicture {
            ship_name: &ship.name,
            table: table.as_ref().map(|(h, g)| (*h, g.as_slice())),
            real: &model.real.gz,
            imo: &model.imo.gz,
            gm: ship.hull.gm,
            flooding_angle: ship.hull.flooding_angle,
            criteria: Some(&model.criteria),
            wind: model.weather.as_ref().map(|w| plot::GzWind {
                lw1: w.lw1_m,
                lw2: w.lw2_m,
                phi0: w.phi0_deg.map(f64::to_radians),
            }),
        })
    };
    let weather = || -> Result<Option<Vec<u8>>> {
        let Some(report) = &model.weather else {
            return Ok(None);
        };
        crate::cli::progress::check_interrupt()?;
        plot::weather_png(&plot::WeatherPicture {
            ship_name: &ship.name,
            lever: &crate::stability::weather::ship_lever(ship),
            report,
        })
        .map(Some)
    };
    // The pictures are independent: encoded side by side (PNG compression is most of their
    // cost), then added in order, so the files are the same bytes as one at a time.
    let basin_pictures = || -> Vec<Result<Vec<u8>>> {
        basins
            .par_iter()
            .map(|b| {
                let forcing = format!(
                    "{forcing}; RK4 step {:.5} s (real), {:.5} s (IMO); {} s",
                    b.real_dt, b.imo_dt, ship.basin.duration
                );
                crate::cli::progress::check_interrupt()?;
                plot::basin_png(&plot::BasinPicture {
                    ship_name: &ship.name,
                    wave_height: b.h,
                    grid,
                    real_safe: b.real_safe,
                    imo_safe: b.imo_safe,
                    imo_label: &basin_label,
                    forcing: &forcing,
                    palette,
                    equilibria: &equilibria,
                })
            })
            .collect()
    };
    let (rendered, (survivability, (gz, weather))) = rayon::join(basin_pictures, || {
        rayon::join(survivability, || rayon::join(gz, weather))
    });
    for (b, png) in basins.iter().zip(rendered) {
        let (h, png) = (b.h, png?);
        files.add(out.join(format!("basin_H{h:.2}m.png")), png.clone());
        pictures.basins.push((h, png));
    }
    if let Some(png) = survivability? {
        files.add(out.join("survivability.png"), png.clone());
        pictures.survivability = png;
    }
    pictures.gz = gz?;
    files.add(out.join("gz.png"), pictures.gz.clone());
    if let Some(png) = weather? {
        files.add(out.join("weather.png"), png.clone());
        pictures.weather = Some(png);
    }
    Ok(pictures)
}

/// One basin picture's data: the basins in regular waves, the first realisation's against the
/// calm IMO basin in an irregular sea.
struct BasinView<'a> {
    /// Wave height (significant height in an irregular sea), m.
    h: f64,
    real_safe: &'a [bool],
    imo_safe: &'a [bool],
    /// RK4 steps of the two basins, s.
    real_dt: f64,
    imo_dt: f64,
}

/// The PNG bytes of the pictures, for `report.html`.
#[derive(Default)]
struct Pictures {
    gz: Vec<u8>,
    weather: Option<Vec<u8>>,
    survivability: Vec<u8>,
    basins: Vec<(f64, Vec<u8>)>,
    /// Survival-probability maps of an irregular sea.
    probability: PerHeight,
}

/// One picture per (significant) wave height: (height m, PNG).
type PerHeight = Vec<(f64, Vec<u8>)>;
