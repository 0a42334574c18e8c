//! `capsize hydrostatics`: the upright hydrostatics of a `[geometry]` hull per draught (text
//! table, JSON rows, `hydrostatics.csv` and the picture of the curves, `hydrostatics.png`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use super::load::{Conditions, default_out, origin, overrides, to_json};
use crate::cli::{RunFlags, SetFlags};
use crate::hull;
use crate::report::files::{self, OutputSet};
use crate::report::plot;
use crate::ship::Ship;
use crate::{Result, input_err};

/// `capsize hydrostatics`.
#[derive(Debug, Args)]
pub struct HydrostaticsArgs {
    /// Ship file with a `[geometry]` table.
    pub ship: PathBuf,
    /// Draughts, m: `start:stop:step` (stop included) or a list `a,b,c`; default 20 draughts
    /// evenly from 5 % to 100 % of the offsets table's depth.
    #[arg(long, value_name = "A:B:C", allow_hyphen_values = true)]
    pub drafts: Option<String>,
    /// JSON rows on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Output directory of hydrostatics.csv and hydrostatics.png
    /// (default: capsize-out/<file stem>-hydrostatics).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub set: SetFlags,
}

/// One draught of the table (SI except the tonnes and centimetres the names say).
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Draught above the base line, m.
    pub draft_m: f64,
    /// Displacement, t.
    pub displacement_t: f64,
    /// Displaced volume, m^3.
    pub volume_m3: f64,
    /// Centre of buoyancy above the base line, m.
    pub kb_m: f64,
    /// Transverse metacentric radius I_T / V, m.
    pub bm_m: f64,
    /// Transverse metacentre above the base line, m.
    pub km_m: f64,
    /// Longitudinal centre of buoyancy from the aft perpendicular, m.
    pub lcb_m: f64,
    /// Longitudinal centre of flotation from the aft perpendicular, m.
    pub lcf_m: f64,
    /// Waterplane area, m^2.
    pub waterplane_area_m2: f64,
    /// Tonnes per centimetre immersion, t/cm.
    pub tpc_t_cm: f64,
    /// Moment to change trim one centimetre (Delta BM_L / L), t m/cm.
    pub mct_t_m_cm: f64,
    /// Block coefficient V / (L B T) of the waterline's length and breadth.
    pub block_coefficient: f64,
}

impl Row {
    /// The values in the order of [`CSV_HEADER`] and of the text table's columns.
    fn values(&self) -> [f64; 12] {
        [
            self.draft_m,
            self.displacement_t,
            self.volume_m3,
            self.kb_m,
            self.bm_m,
            self.km_m,
            self.lcb_m,
            self.lcf_m,
            self.waterplane_area_m2,
            self.tpc_t_cm,
            self.mct_t_m_cm,
            self.block_coefficient,
        ]
    }
}

/// The CSV header (units in the names).
pub const CSV_HEADER: &str = "draft_m,displacement_t,volume_m3,kb_m,bm_m,km_m,lcb_m,lcf_m,waterplane_area_m2,tpc_t_cm,mct_t_m_cm,block_coefficient";

/// The rows of `hull` at `drafts` (m) in water of density `rho` (kg/m^3).
pub fn rows(hull: &hull::Hull, drafts: &[f64], rho: f64, origin: &str) -> Result<Vec<Row>> {
    let w = hull.offsets().waterlines();
    drafts
        .iter()
        .map(|&d| {
            let h = hull.upright(d, rho).map_err(|e| {
                input_err!(
                    "{origin}: `--drafts`: {d} m: {e} (`geometry.waterlines_m` spans {} to {} m)",
                    w[0],
                    w[w.len() - 1]
                )
            })?;
            Ok(Row {
                draft_m: d,
                displacement_t: h.displacement_kg / 1000.0,
                volume_m3: h.volume_m3,
                kb_m: h.kb_m,
                bm_m: h.bm_m,
                km_m: h.km_m,
                lcb_m: h.lcb_m,
                lcf_m: h.lcf_m,
                waterplane_area_m2: h.waterplane_area_m2,
                tpc_t_cm: h.tpc_t_cm(),
                mct_t_m_cm: h.mct_t_m_cm(),
                block_coefficient: h.block_coefficient,
            })
        })
        .collect()
}

/// The hull of a ship with `[geometry]`, or an input error naming the file.
pub fn geometry_hull<'a>(ship: &'a Ship, origin: &str, command: &str) -> Result<&'a hull::Hull> {
    ship.geometry.as_ref().map(|g| &g.hull).ok_or_else(|| {
        input_err!(
            "{origin}: `capsize {command}` needs the hull as `[geometry]` (an offsets table); this file gives the righting lever as {}",
            if ship.cross_curves.is_some() {
                "`[cross_curves]`"
            } else {
                "`[gz]`"
            }
        )
    })
}

pub fn run(args: HydrostaticsArgs) -> Result<()> {
    let name = origin(&args.ship);
    let run = RunFlags::default();
    let ship = crate::ship::load(
        &args.ship,
        &mut overrides(&run, None, &args.set, Conditions::One(None)),
    )?
    .into_first()
    .ship;
    for w in &ship.warnings {
        eprintln!("warning: {w}");
    }
    let hull = geometry_hull(&ship, &name, "hydrostatics")?;
    let drafts = match &args.drafts {
        Some(s) => {
            let d = crate::cli::parse_values("--drafts", s)?;
            crate::cli::no_repeats("--drafts", &d)?;
            d
        }
        None => {
            let w = hull.offsets().waterlines();
            let (lo, top) = (w[0], w[w.len() - 1]);
            (1..=20)
                .map(|k| lo + (top - lo) * k as f64 / 20.0)
                .collect()
        }
    };
    let rows = rows(hull, &drafts, ship.hull.water_density, &name)?;
    let csv = to_csv(&rows);
    let png = plot::hydrostatics_png(&plot::HydrostaticsPicture {
        ship_name: &ship.name,
        draft_m: &rows.iter().map(|r| r.draft_m).collect::<Vec<_>>(),
        columns: &columns(&rows),
        condition_draft_m: Some(ship.hull.draft),
    })?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.ship, "-hydrostatics"));
    write(&out, csv, png)?;
    if args.json {
        println!("{}", to_json(&rows)?);
    } else {
        print!("{}", to_table(&ship.name, &name, &rows));
        println!(
            "wrote {} and {}",
            out.join("hydrostatics.csv").display(),
            out.join("hydrostatics.png").display()
        );
    }
    Ok(())
}

fn write(out: &Path, csv: String, png: Vec<u8>) -> Result<()> {
    let _lock = files::lock_dir(out)?;
    let mut set = OutputSet::new();
    set.add(out.join("hydrostatics.csv"), csv.into_bytes());
    set.add(out.join("hydrostatics.png"), png);
    set.write()?;
    Ok(())
}

/// The curves of the picture: (name, unit, values per draught).
fn columns(rows: &[Row]) -> Vec<(&'static str, &'static str, Vec<f64>)> {
    let col = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    vec![
        ("displacement", "t", col(|r| r.displacement_t)),
        ("waterplane area", "m^2", col(|r| r.waterplane_area_m2)),
        ("KB", "m", col(|r| r.kb_m)),
        ("BM", "m", col(|r| r.bm_m)),
        ("KM", "m", col(|r| r.km_m)),
        ("LCB", "m", col(|r| r.lcb_m)),
        ("LCF", "m", col(|r| r.lcf_m)),
        ("TPC", "t/cm", col(|r| r.tpc_t_cm)),
        ("MCT 1 cm", "t m/cm", col(|r| r.mct_t_m_cm)),
    ]
}

fn to_csv(rows: &[Row]) -> String {
    let mut s = format!("{CSV_HEADER}\n");
    for r in rows {
        let line: Vec<String> = r.values().iter().map(|&v| crate::numbers::csv(v)).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

fn to_table(ship_name: &str, origin: &str, rows: &[Row]) -> String {
    let mut s = format!(
        "{ship_name} ({origin})\nupright hydrostatics from the offsets table (`[geometry]`, docs/hull.md 3); LCB and LCF from the aft perpendicular\n\n"
    );
    let _ = writeln!(
        s,
        "{:>8} {:>11} {:>11} {:>7} {:>7} {:>7} {:>8} {:>8} {:>9} {:>7} {:>9} {:>6}",
        "draft", "displ.", "volume", "KB", "BM", "KM", "LCB", "LCF", "Aw", "TPC", "MCT1cm", "CB"
    );
    let _ = writeln!(
        s,
        "{:>8} {:>11} {:>11} {:>7} {:>7} {:>7} {:>8} {:>8} {:>9} {:>7} {:>9} {:>6}",
        "m", "t", "m^3", "m", "m", "m", "m", "m", "m^2", "t/cm", "t m/cm", "-"
    );
    for r in rows {
        let v = r.values();
        let _ = writeln!(
            s,
            "{:>8.3} {:>11.1} {:>11.1} {:>7.3} {:>7.3} {:>7.3} {:>8.3} {:>8.3} {:>9.1} {:>7.3} {:>9.2} {:>6.4}",
            v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11]
        );
    }
    s
}
