//! `capsize kg-limit`: the largest KG at which the ship still meets IMO 2008 IS Code Part A 2.2
//! (each criterion searched on its own, the lowest governing), and with `--height H` the
//! method's survivability at H; one search per loading condition, and for a file with
//! `[cross_curves]` the limiting-KG curve against displacement (CSV and PNG). The searches are
//! in [`crate::study::kg_limit`].
//!
//! The work is a flat list of independent cases (condition or displacement) x requirement.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::load::{
    apply_overrides, apply_sets, default_out, name_flags, origin, read_table, to_json,
};
use crate::cli::KgLimitArgs;
use crate::cli::progress::Progress;
use crate::monitor::Monitor;
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::ship::{self, file as shipfile};
use crate::study::kg_limit::{
    self, Condition, IsCodeCriterion, KG_TOLERANCE_M, KgLimits, Requirement, Survivability,
};
use crate::{Result, input_err};

/// One searched case: a loading condition, or one displacement of the cross curves.
#[derive(Serialize)]
struct CaseOut {
    name: String,
    #[serde(rename = "displacement_t")]
    displacement: f64,
    /// KG of the condition (the search's start), m.
    file_kg_m: f64,
    /// Free-surface correction FSM / displacement, m (added to KG as a virtual rise).
    free_surface_correction_m: f64,
    km_m: f64,
    #[serde(flatten)]
    result: KgLimits,
}

#[derive(Serialize)]
struct KgLimitOut<'a> {
    program: &'static str,
    version: &'static str,
    ship_file: String,
    ship_name: &'a str,
    /// The first (or only) condition as validated.
    ship: &'a crate::ship::Ship,
    overrides: &'a BTreeMap<String, String>,
    tolerance_m: f64,
    method: &'static str,
    /// The first (or only) condition's result at the top level.
    #[serde(flatten)]
    first: &'a CaseOut,
    /// Every loading condition of the file (`[[condition]]`), when it lists any.
    #[serde(skip_serializing_if = "<[CaseOut]>::is_empty")]
    conditions: &'a [CaseOut],
    /// The limiting KG at each displacement of `[cross_curves]`.
    #[serde(skip_serializing_if = "<[CaseOut]>::is_empty")]
    displacement_curve: &'a [CaseOut],
    warnings: &'a [String],
}

const METHOD: &str = "bisection on KG between a condition that meets the requirement and one that does not; GM = KM - KG and GZ(phi) - (KG - KG_ref) sin(phi) at every step (docs/method.md section 7)";

/// Run the search.
pub fn run(args: KgLimitArgs) -> Result<()> {
    if let Some(h) = args.height
        && !(h.is_finite() && h >= 0.0)
    {
        return Err(input_err!(
            "`--height` must be a wave height >= 0 m; found {h}"
        ));
    }
    let name = origin(&args.ship);
    let mut root = read_table(&args.ship)?;
    let mut applied = apply_overrides(&mut root, &args.run, None)?;
    let listed = root.contains_key("condition");
    let mut cases = Vec::new();
    for (cname, mut t) in shipfile::condition_tables(&root, &name, args.condition.as_deref())? {
        apply_sets(&mut t, &args.set.set, &mut applied)?;
        let ship = ship::from_table(t.clone(), &name)
            .map_err(|e| name_flags(e, &applied))
            .map_err(|e| in_condition(e, listed.then_some(cname.as_str())))?;
        cases.push((cname, t, ship));
    }
    let first_ship = cases[0].2.clone();
    let mut warnings: Vec<String> = Vec::new();
    for (_, _, s) in &cases {
        for w in &s.warnings {
            if !warnings.contains(w) {
                warnings.push(w.clone());
            }
        }
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    // The cross curves' displacements, each at the first condition's KG (or below KM).
    let mut curve_cases = Vec::new();
    if let Some(cross) = &first_ship.cross_curves {
        for (k, &d) in cross.displacement.iter().enumerate() {
            let mut t = cases[0].1.clone();
            if let Some(h) = t.get_mut("hull").and_then(|h| h.as_table_mut()) {
                h.remove("draft_m");
                h.remove("free_surface_moment_t_m");
            }
            shipfile::set_key(&mut t, "hull.displacement_t", d / 1000.0)?;
            let km = cross.km[k];
            let kg = if first_ship.hull.kg < km {
                first_ship.hull.kg
            } else {
                0.5 * km
            };
            shipfile::set_key(&mut t, "hull.kg_m", kg)?;
            curve_cases.push((format!("{:.1} t", d / 1000.0), t));
        }
    }

    let criteria = IsCodeCriterion::all();
    let survival = args.height.map(|height| Survivability { height });
    let mut requirements: Vec<&dyn Requirement> =
        criteria.iter().map(|c| c as &dyn Requirement).collect();
    // IS Code 2.3 joins the set when the file gives the windage.
    let weather = kg_limit::WeatherCriterion;
    if first_ship.wind.is_some() {
        requirements.push(&weather);
    }
    if let Some(s) = &survival {
        requirements.push(s);
    }
    let progress = Progress::new(0, args.run.quiet || survival.is_none());
    let solve = |label: &str, table: &toml::Table, monitor: &dyn Monitor| -> Result<CaseOut> {
        monitor.message(label);
        let cond = Condition::new(table.clone(), &name)?;
        let ship = cond.at(cond.kg)?;
        let result = kg_limit::limiting_kgs(&cond, &requirements, monitor)?;
        Ok(CaseOut {
            name: label.to_string(),
            displacement: ship.hull.displacement / 1000.0,
            file_kg_m: cond.kg,
            free_surface_correction_m: ship.hull.free_surface_correction,
            km_m: cond.km + ship.hull.free_surface_correction,
            result,
        })
    };
    let outcome = (|| -> Result<(Vec<CaseOut>, Vec<CaseOut>)> {
        let conds = cases
            .iter()
            .map(|(n, t, _)| {
                solve(n, t, &progress).map_err(|e| in_condition(e, listed.then_some(n.as_str())))
            })
            .collect::<Result<Vec<_>>>()?;
        let curve = curve_cases
            .iter()
            .map(|(n, t)| solve(n, t, &progress))
            .collect::<Result<Vec<_>>>()?;
        Ok((conds, curve))
    })();
    progress.finish();
    let (conds, curve) = outcome?;

    if !curve.is_empty() {
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| default_out(&args.ship, "-kg-limit"));
        write_curve(&out, &first_ship.name, &requirements, &curve, &conds)?;
        if !args.json {
            println!(
                "limiting-KG curve at {} displacements written to {} (kg_limit.csv, kg_limit.png)",
                curve.len(),
                out.display()
            );
        }
    }
    if args.json {
        print!(
            "{}",
            to_json(&KgLimitOut {
                program: "capsize",
                version: crate::VERSION,
                ship_file: name,
                ship_name: &first_ship.name,
                ship: &first_ship,
                overrides: &applied,
                tolerance_m: KG_TOLERANCE_M,
                method: METHOD,
                first: &conds[0],
                conditions: if listed { &conds } else { &[] },
                displacement_curve: &curve,
                warnings: &warnings,
            })?
        );
    } else {
        for c in &conds {
            print!("{}", text(&first_ship.name, listed, c));
        }
    }
    Ok(())
}

/// Name the condition in an input error about it.
fn in_condition(e: crate::Error, condition: Option<&str>) -> crate::Error {
    match (e, condition) {
        (crate::Error::Input(msg), Some(c)) => {
            crate::Error::Input(format!("condition \"{c}\": {msg}"))
        }
        (e, _) => e,
    }
}

fn text(ship_name: &str, listed: bool, c: &CaseOut) -> String {
    let mut s = String::new();
    let r = &c.result;
    let what = if listed {
        format!("{ship_name}, condition \"{}\"", c.name)
    } else {
        ship_name.to_string()
    };
    let fs = if c.free_surface_correction_m > 0.0 {
        format!(
            " (KG is solid; FSM / displacement = {:.3} m is added as a virtual rise)",
            c.free_surface_correction_m
        )
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "Limiting KG of {what} at {:.1} t: the largest KG (m above keel) meeting each requirement; GM = KM - KG with KM = {:.3} m; the condition's KG = {:.3} m{fs}; bisection to {} mm",
        c.displacement,
        c.km_m,
        c.file_kg_m,
        KG_TOLERANCE_M * 1000.0
    );
    let _ = writeln!(
        s,
        "{:<22} {:>16} {:>12}  requirement",
        "id", "limit KG [m]", "GM [m]"
    );
    for l in &r.limits {
        let (kg, gm) = match (l.limiting_kg, l.gm_at_limit) {
            (Some(_), Some(_)) if l.met_up_to_km => ("none below KM".to_string(), "-".to_string()),
            (Some(kg), Some(gm)) => (format!("{kg:.3}"), format!("{gm:.3}")),
            _ => ("not met".to_string(), "-".to_string()),
        };
        let _ = writeln!(
            s,
            "{:<22} {kg:>16} {gm:>12}  {}",
            l.requirement, l.description
        );
        if let Some(n) = &l.note
            && l.limiting_kg.is_none()
        {
            let _ = writeln!(s, "{:<22} note: {n}", "");
        }
    }
    match (&r.governing, r.limiting_kg) {
        (Some(g), Some(kg)) => {
            let _ = writeln!(
                s,
                "Limiting KG {kg:.3} m (GM {:.3} m), governed by `{g}`; the condition's KG {:.3} m is {}",
                c.km_m - c.free_surface_correction_m - kg,
                c.file_kg_m,
                if c.file_kg_m <= kg {
                    "within it"
                } else {
                    "ABOVE it"
                }
            );
        }
        (Some(g), None) => {
            let _ = writeln!(
                s,
                "No KG meets every requirement: `{g}` is not met at any KG searched"
            );
        }
        _ => {
            let _ = writeln!(s, "No requirement limits KG below KM");
        }
    }
    s
}

/// kg_limit.csv and kg_limit.png of the displacement curve.
fn write_curve(
    out: &Path,
    ship_name: &str,
    requirements: &[&dyn Requirement],
    curve: &[CaseOut],
    conds: &[CaseOut],
) -> Result<()> {
    let _lock = files::lock_dir(out)?;
    let ids: Vec<String> = requirements.iter().map(|r| r.id()).collect();
    let mut csv = String::from("displacement_t,km_m");
    for id in &ids {
        let _ = write!(csv, ",limiting_kg_{id}_m");
    }
    csv.push_str(",limiting_kg_m,governing\n");
    let fmt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.4}"));
    for c in curve {
        let _ = write!(csv, "{},{:.4}", c.displacement, c.km_m);
        for l in &c.result.limits {
            let v = if l.met_up_to_km { None } else { l.limiting_kg };
            let _ = write!(csv, ",{}", fmt(v));
        }
        let _ = writeln!(
            csv,
            ",{},{}",
            fmt(c.result.limiting_kg),
            c.result.governing.as_deref().unwrap_or("")
        );
    }
    let displacement: Vec<f64> = curve.iter().map(|c| c.displacement).collect();
    let km: Vec<f64> = curve.iter().map(|c| c.km_m).collect();
    let limits: Vec<(String, Vec<f64>)> = ids
        .iter()
        .enumerate()
        .filter_map(|(k, id)| {
            let values: Vec<f64> = curve
                .iter()
                .map(|c| {
                    let l = &c.result.limits[k];
                    if l.met_up_to_km {
                        f64::NAN
                    } else {
                        l.limiting_kg.unwrap_or(f64::NAN)
                    }
                })
                .collect();
            values
                .iter()
                .any(|v| v.is_finite())
                .then(|| (id.clone(), values))
        })
        .collect();
    let envelope: Vec<f64> = curve
        .iter()
        .map(|c| c.result.limiting_kg.unwrap_or(f64::NAN))
        .collect();
    let points: Vec<(String, f64, f64)> = conds
        .iter()
        .filter(|c| conds.len() > 1 || c.name != ship_name)
        .map(|c| {
            (
                c.name.clone(),
                c.displacement,
                c.file_kg_m + c.free_surface_correction_m,
            )
        })
        .collect();
    let png = plot::kg_limit_png(&plot::KgLimitPicture {
        ship_name,
        displacement_t: &displacement,
        km_m: &km,
        limits: &limits,
        envelope: &envelope,
        conditions: &points,
    })?;
    let mut files = OutputSet::new();
    files.add(out.join("kg_limit.csv"), csv.into_bytes());
    files.add(out.join("kg_limit.png"), png);
    files.write()?;
    Ok(())
}
