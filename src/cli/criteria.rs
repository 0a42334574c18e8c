//! `capsize criteria`: the IS Code 2.2 criteria table of the real ship, then the 2.3 weather
//! criterion (or its SGISC dead-ship Level 1 variant); `--fail-on-criteria` makes a failing
//! criterion exit 4.

use serde::Serialize;

use super::load::*;
use crate::cli::{self};
use crate::ship::{self};
use crate::stability::criteria::CriteriaReport;
use crate::stability::weather::{self, Rules, WeatherReport};
use crate::{Error, Result};

/// `capsize criteria --json`: the 2.2 report's fields at the top level, as before 2.3 existed,
/// then the weather criterion.
#[derive(Serialize)]
struct CriteriaOut<'a> {
    #[serde(flatten)]
    is_code_2_2: &'a CriteriaReport,
    /// 2.3 (or SGISC Level 1), `null` without `[wind]`.
    weather: Option<&'a WeatherReport>,
    /// Why `weather` is null.
    #[serde(skip_serializing_if = "Option::is_none")]
    weather_note: Option<&'static str>,
}

pub fn run(args: cli::CriteriaArgs) -> Result<()> {
    let ship = ship::load(&args.ship)?;
    let model = build_model(&ship, &args.ship)?;
    let report = &model.criteria;
    let rules = match args.rules {
        cli::WeatherRules::IsCode2008 => Rules::IsCode2008,
        cli::WeatherRules::SgiscDeadShipL1 => Rules::SgiscDeadShipL1,
    };
    let weather = match rules {
        Rules::IsCode2008 => model.weather.clone(),
        Rules::SgiscDeadShipL1 => weather::check(&ship, rules)?,
    };
    if args.json {
        let out = CriteriaOut {
            is_code_2_2: report,
            weather: weather.as_ref(),
            weather_note: weather.is_none().then_some(NO_WIND),
        };
        print!("{}", to_json(&out)?);
    } else {
        println!("{} ({})", ship.name, origin(&args.ship));
        print!("{}", report.to_table());
        println!();
        match &weather {
            Some(w) => print!("{}", w.to_table()),
            None => println!("{}: {NO_WIND}", rules.title()),
        }
    }
    if args.fail_on_criteria {
        let mut failed = Vec::new();
        if !report.all_pass {
            failed.push(report.verdict());
        }
        if let Some(w) = weather.as_ref().filter(|w| !w.all_pass) {
            failed.push(w.verdict());
        }
        if !failed.is_empty() {
            return Err(Error::CriteriaFailed(format!(
                "criteria not met (--fail-on-criteria): {}",
                failed.join("; ")
            )));
        }
    }
    Ok(())
}
