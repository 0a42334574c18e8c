//! `capsize criteria`: the IS Code 2.2 criteria table of the real ship, then the 2.3 weather
//! criterion (or its SGISC dead-ship Level 1 variant); `--fail-on-criteria` makes a failing
//! criterion exit 4. A file with `[[condition]]` gives one 2.2 row per loading condition.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::load::*;
use crate::cli::{self, RunFlags};
use crate::ship::Ship;
use crate::stability::criteria::CriteriaReport;
use crate::stability::criteria::{aligned_lines, verdict_word};
use crate::stability::intact::IntactStability;
use crate::stability::weather::{Rules, WeatherReport};
use crate::{Error, Result};

/// `capsize criteria --json`: what made it (`program`, `version`, `ship`, `ship_file`, as every
/// JSON output), the 2.2 report's fields at the top level, as before 2.3 existed, then the
/// weather criterion.
#[derive(Serialize)]
struct CriteriaOut<'a> {
    program: &'static str,
    version: &'static str,
    ship: &'a str,
    ship_file: String,
    #[serde(flatten)]
    is_code_2_2: &'a CriteriaReport,
    /// 2.3 (or SGISC Level 1), `null` without `[wind]`.
    weather: Option<&'a WeatherReport>,
    /// Why `weather` is null.
    #[serde(skip_serializing_if = "Option::is_none")]
    weather_note: Option<&'static str>,
    /// The ship file's plausibility warnings, which belong beside the verdict.
    warnings: &'a [String],
    /// Impossible inputs were accepted as warnings (`--allow-implausible`).
    allow_implausible: bool,
}

pub fn run(args: cli::CriteriaArgs) -> Result<()> {
    let run = RunFlags::default();
    let every = Conditions::Every(args.condition.name());
    let loaded = crate::ship::load(&args.ship, &mut overrides(&run, None, &args.set, every))?;
    let listed = loaded.listed;
    let ships: Vec<_> = loaded
        .conditions
        .into_iter()
        .map(|c| (c.name, c.ship, c.applied))
        .collect();
    let rules = match args.rules {
        cli::WeatherRules::IsCode2008 => Rules::IsCode2008,
        cli::WeatherRules::SgiscDeadShipL1 => Rules::SgiscDeadShipL1,
    };
    // Every condition's criteria, by the one code path `assess` and `kg-limit` use too.
    let mut verdicts = Vec::new();
    for (name, ship, _) in &ships {
        let v = intact_of(ship, &args.ship, rules).map_err(|e| match e {
            Error::Input(m) if listed => Error::Input(format!("condition \"{name}\": {m}")),
            e => e,
        })?;
        for w in &ship.warnings {
            if listed {
                eprintln!("warning: condition \"{name}\": {w}");
            } else {
                eprintln!("warning: {w}");
            }
        }
        verdicts.push(v);
    }
    if listed {
        criteria_of_conditions(&args, &ships, &verdicts, rules)?;
    } else {
        let (_, ship, _) = ships.first().expect("one condition");
        let v = verdicts.first().expect("one verdict");
        if args.json {
            let out = CriteriaOut {
                program: "capsize",
                version: crate::VERSION,
                ship: &ship.name,
                ship_file: origin(&args.ship),
                is_code_2_2: &v.is_code_2_2,
                weather: v.weather.as_ref(),
                weather_note: v.weather.is_none().then_some(NO_WIND),
                warnings: &ship.warnings,
                allow_implausible: ship.allow_implausible,
            };
            print!("{}", to_json(&out)?);
        } else {
            println!("{} ({})", ship.name, origin(&args.ship));
            print!("{}", v.is_code_2_2.to_table());
            println!();
            match &v.weather {
                Some(w) => print!("{}", w.to_table()),
                None => println!("{}: {NO_WIND}", rules.title()),
            }
            println!("\n{}", v.overall_line(&ship.warnings));
        }
    }
    if args.fail_on_criteria {
        let failed: Vec<String> = ships
            .iter()
            .zip(&verdicts)
            .flat_map(|((name, _, _), v)| {
                v.failures().into_iter().map(move |f| {
                    if listed {
                        format!("condition \"{name}\": {f}")
                    } else {
                        f
                    }
                })
            })
            .collect();
        if !failed.is_empty() {
            return Err(Error::CriteriaFailed(format!(
                "criteria not met (--fail-on-criteria): {}",
                failed.join("; ")
            )));
        }
    }
    Ok(())
}

#[derive(Serialize)]
struct ConditionCriteria<'a> {
    name: &'a str,
    displacement_t: f64,
    kg_m: f64,
    free_surface_correction_m: f64,
    gm_m: f64,
    criteria: &'a CriteriaReport,
    /// 2.3 (or SGISC Level 1) of this condition, `null` without `[wind]`.
    weather: Option<&'a WeatherReport>,
    /// Why `weather` is null.
    #[serde(skip_serializing_if = "Option::is_none")]
    weather_note: Option<&'static str>,
    /// This condition's plausibility warnings.
    warnings: &'a [String],
}

/// The criteria of `ship` at its loading condition; input errors name the file.
fn intact_of(ship: &Ship, path: &Path, rules: Rules) -> Result<IntactStability> {
    IntactStability::evaluate(ship, rules).map_err(|e| match e {
        Error::Input(msg) => Error::Input(format!("{}: {msg}", origin(path))),
        other => other,
    })
}

/// `criteria` of a file with `[[condition]]`: one 2.2 row and one weather-criterion row per
/// condition.
fn criteria_of_conditions(
    args: &cli::CriteriaArgs,
    ships: &[(String, Ship, BTreeMap<String, String>)],
    models: &[IntactStability],
    rules: Rules,
) -> Result<()> {
    if args.json {
        let rows: Vec<ConditionCriteria> = ships
            .iter()
            .zip(models)
            .map(|((name, ship, _), m)| ConditionCriteria {
                name,
                displacement_t: ship.hull.displacement / 1000.0,
                kg_m: ship.hull.kg,
                free_surface_correction_m: ship.hull.free_surface_correction,
                gm_m: ship.hull.gm,
                criteria: &m.is_code_2_2,
                weather: m.weather.as_ref(),
                weather_note: m.weather.is_none().then_some(NO_WIND),
                warnings: &ship.warnings,
            })
            .collect();
        print!(
            "{}",
            to_json(&serde_json::json!({
                "program": "capsize",
                "version": crate::VERSION,
                "ship": ships.first().map(|(_, s, _)| s.name.as_str()),
                "ship_file": origin(&args.ship),
                "allow_implausible": ships.iter().any(|(_, s, _)| s.allow_implausible),
                "conditions": rows,
            }))?
        );
        return Ok(());
    }
    let name = ships.first().map_or("", |(_, s, _)| s.name.as_str());
    println!(
        "{name} ({}): IMO 2008 IS Code Part A 2.2 per loading condition (areas m rad, GZ and GM m, angle deg; displacement t, KG m (solid), FS = FSM / displacement m)",
        origin(&args.ship)
    );
    let ids: Vec<String> = crate::rulebook::Criterion::ALL
        .iter()
        .map(|c| c.id().to_string())
        .collect();
    let mut header = format!(
        "{:<24} {:>9} {:>7} {:>6} {:>7}",
        "condition", "displ.", "KG", "FS", "GM"
    );
    for id in &ids {
        let _ = std::fmt::Write::write_fmt(&mut header, format_args!(" {id:>12}"));
    }
    println!("{header} {:>8}", "verdict");
    for ((cname, ship, _), m) in ships.iter().zip(models) {
        let mut row = format!(
            "{:<24} {:>9.1} {:>7.3} {:>6.3} {:>7.3}",
            cname,
            ship.hull.displacement / 1000.0,
            ship.hull.kg,
            ship.hull.free_surface_correction,
            ship.hull.gm
        );
        for r in &m.is_code_2_2.results {
            let cell = match (r.actual, r.pass) {
                (Some(a), Some(true)) => format!("{a:.3}"),
                (Some(a), Some(false)) => format!("{a:.3}!"),
                _ => "N/A".to_string(),
            };
            let _ = std::fmt::Write::write_fmt(&mut row, format_args!(" {cell:>12}"));
        }
        println!(
            "{row} {:>8}",
            if m.is_code_2_2.all_pass {
                "PASS"
            } else {
                "FAIL"
            }
        );
    }
    println!("(`!` marks a failed criterion; required: {})", {
        crate::rulebook::Criterion::ALL
            .iter()
            .map(|c| format!("{} >= {}", c.id(), c.to_report(c.required())))
            .collect::<Vec<_>>()
            .join(", ")
    });
    println!();
    println!("{} per loading condition:", rules.title());
    let rows: Vec<[String; 6]> = ships
        .iter()
        .zip(models)
        .map(|((cname, _, _), m)| match &m.weather {
            Some(w) => [
                cname.clone(),
                format!("{:.4}", w.lw1_m),
                w.phi0_deg.map_or("-".into(), |p| format!("{p:.2}")),
                w.ratio_b_a.map_or("-".into(), |r| format!("{r:.3}")),
                if w.all_pass { "PASS" } else { "FAIL" }.to_string(),
                w.verdicts
                    .iter()
                    .filter(|v| v.pass != Some(true))
                    .map(|v| format!("{} {}", v.id, verdict_word(v.pass)))
                    .collect::<Vec<_>>()
                    .join(", "),
            ],
            None => [
                cname.clone(),
                "-".into(),
                "-".into(),
                "-".into(),
                "N/A".into(),
                NO_WIND.into(),
            ],
        })
        .collect();
    for line in aligned_lines(
        [
            "condition",
            "lw1 m",
            "phi0 deg",
            "b/a",
            "verdict",
            "not met",
        ],
        &rows,
        [false, true, true, true, false, false],
    ) {
        println!("{line}");
    }
    println!();
    for ((cname, ship, _), m) in ships.iter().zip(models) {
        println!("{cname}: {}", m.overall_line(&ship.warnings));
    }
    Ok(())
}
