//! `capsize criteria`: the IS Code criteria table of the real ship, one row per loading
//! condition when the file lists `[[condition]]`.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::load::*;
use crate::cli::{self, RunFlags};
use crate::ship::Ship;
use crate::stability::criteria::CriteriaReport;
use crate::{Error, Result};

#[derive(Serialize)]
struct ConditionCriteria<'a> {
    name: &'a str,
    displacement_t: f64,
    kg_m: f64,
    free_surface_correction_m: f64,
    gm_m: f64,
    criteria: &'a CriteriaReport,
}

pub fn run(args: cli::CriteriaArgs) -> Result<()> {
    let (listed, ships) = load_conditions(
        &args.ship,
        &RunFlags::default(),
        None,
        &args.set.set,
        args.condition.as_deref(),
    )?;
    if listed {
        return criteria_of_conditions(&args, &ships);
    }
    let (_, ship, _) = ships.into_iter().next().expect("one condition");
    // The criteria read the table (or the polynomial) itself; no roll model is needed.
    let report = &criteria_of(&ship, &args.ship)?;
    for w in &ship.warnings {
        eprintln!("warning: {w}");
    }
    if args.json {
        print!("{}", to_json(&report)?);
    } else {
        println!("{} ({})", ship.name, origin(&args.ship));
        print!("{}", report.to_table());
    }
    Ok(())
}

/// IS Code 2.2 on `ship` at its loading condition; input errors name the file.
fn criteria_of(ship: &Ship, path: &Path) -> Result<CriteriaReport> {
    crate::stability::criteria::check_ship(ship).map_err(|e| match e {
        Error::Input(msg) => Error::Input(format!("{}: {msg}", origin(path))),
        other => other,
    })
}

/// One condition's criteria (named like the model's field, so rows read `m.criteria`).
struct Criteria {
    criteria: CriteriaReport,
}

/// `criteria` of a file with `[[condition]]`: one row per condition.
fn criteria_of_conditions(
    args: &cli::CriteriaArgs,
    ships: &[(String, Ship, BTreeMap<String, String>)],
) -> Result<()> {
    let mut models = Vec::new();
    for (name, ship, _) in ships {
        let criteria = criteria_of(ship, &args.ship).map_err(|e| match e {
            Error::Input(m) => Error::Input(format!("condition \"{name}\": {m}")),
            e => e,
        })?;
        for w in &ship.warnings {
            eprintln!("warning: condition \"{name}\": {w}");
        }
        models.push(Criteria { criteria });
    }
    if args.json {
        let rows: Vec<ConditionCriteria> = ships
            .iter()
            .zip(&models)
            .map(|((name, ship, _), m)| ConditionCriteria {
                name,
                displacement_t: ship.hull.displacement / 1000.0,
                kg_m: ship.hull.kg,
                free_surface_correction_m: ship.hull.free_surface_correction,
                gm_m: ship.hull.gm,
                criteria: &m.criteria,
            })
            .collect();
        print!(
            "{}",
            to_json(&serde_json::json!({
                "program": "capsize",
                "version": crate::VERSION,
                "ship_file": origin(&args.ship),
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
    for ((cname, ship, _), m) in ships.iter().zip(&models) {
        let mut row = format!(
            "{:<24} {:>9.1} {:>7.3} {:>6.3} {:>7.3}",
            cname,
            ship.hull.displacement / 1000.0,
            ship.hull.kg,
            ship.hull.free_surface_correction,
            ship.hull.gm
        );
        for r in &m.criteria.results {
            let cell = match (r.actual, r.pass) {
                (Some(a), Some(true)) => format!("{a:.3}"),
                (Some(a), Some(false)) => format!("{a:.3}!"),
                _ => "N/A".to_string(),
            };
            let _ = std::fmt::Write::write_fmt(&mut row, format_args!(" {cell:>12}"));
        }
        println!(
            "{row} {:>8}",
            if m.criteria.all_pass { "PASS" } else { "FAIL" }
        );
    }
    println!("(`!` marks a failed criterion; required: {})", {
        crate::rulebook::Criterion::ALL
            .iter()
            .map(|c| format!("{} >= {}", c.id(), c.to_report(c.required())))
            .collect::<Vec<_>>()
            .join(", ")
    });
    Ok(())
}
