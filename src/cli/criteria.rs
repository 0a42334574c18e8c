//! `capsize criteria`: the IS Code criteria table of the real ship.

use super::load::*;
use crate::Result;
use crate::cli::{self};
use crate::ship::{self};

pub fn run(args: cli::CriteriaArgs) -> Result<()> {
    let ship = ship::load(&args.ship)?;
    let model = build_model(&ship, &args.ship)?;
    let report = &model.criteria;
    if args.json {
        print!("{}", to_json(&report)?);
    } else {
        println!("{} ({})", ship.name, origin(&args.ship));
        print!("{}", report.to_table());
    }
    Ok(())
}
