//! `capsize gz`: the GZ curve of the loading condition as every other command uses it (from
//! `[geometry]`, `[cross_curves]` or `[gz]`), in calm water or quasi-statically on a regular
//! wave (`[geometry]` only), with GM in waves over the crest position and the linear
//! parametric-roll (Mathieu) quantities. No regulatory parametric-roll check is made.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::hydrostatics::geometry_hull;
use super::load::{Conditions, build_model, default_out, origin, overrides, to_json};
use crate::cli::{OneConditionFlag, RunFlags, SetFlags};
use crate::hull::{self, Loading, Wave};
use crate::report::files::{self, OutputSet};
use crate::roll::wave_gz::{CREST_SAMPLES, Mathieu, NO_RULES_NOTE};
use crate::ship::{GzInput, Ship};
use crate::stability::gz::real_ship_curve;
use crate::stability::pchip::Pchip;
use crate::{Result, input_err};

/// `capsize gz`.
#[derive(Debug, Args)]
pub struct GzArgs {
    /// Ship file.
    pub ship: PathBuf,
    /// Heel angles, deg: `start:stop:step` (stop included) or a list `a,b,c`; default the
    /// angles of the file's table (of `[geometry]`'s computed one).
    #[arg(long, value_name = "A:B:C", allow_hyphen_values = true)]
    pub heels: Option<String>,
    /// Length of a regular wave along the ship, m (with `--wave-height`; `[geometry]` only).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub wave_length: Option<f64>,
    /// Height (crest to trough) of the regular wave, m.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub wave_height: Option<f64>,
    /// Position of a wave crest, m from the aft perpendicular (default: mid-way along the
    /// stations).
    #[arg(long, value_name = "X_M", allow_negative_numbers = true)]
    pub crest_at: Option<f64>,
    /// JSON on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Output directory of gz.csv (default: capsize-out/<file stem>-gz).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub set: SetFlags,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub condition: OneConditionFlag,
}

/// One heel of the curve.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Heel, deg.
    pub heel_deg: f64,
    /// GZ, m: from the hull at this heel (`[geometry]`, also on the wave), or the table's
    /// interpolant as the criteria read it, or the given polynomial.
    pub gz_m: f64,
    /// GZ of the odd polynomial the roll equation uses (calm water), m; NaN (`null` in JSON, `-`
    /// in the table, empty in gz.csv) beyond its vanishing angle phi_v, where the equation no
    /// longer uses it.
    pub gz_fit_m: f64,
}

/// GM in waves over the crest position and the linear Mathieu quantities.
#[derive(Debug, Clone, Serialize)]
pub struct WaveOut {
    /// Wave length, m.
    pub wave_length_m: f64,
    /// Wave height, m.
    pub wave_height_m: f64,
    /// Crest position of the curve, m from the aft perpendicular.
    pub crest_at_m: f64,
    /// GM with the crest there, m.
    pub gm_at_crest_m: f64,
    /// Crest positions of the GM scan, m.
    pub crest_positions_m: Vec<f64>,
    /// GM at each crest position, m.
    pub gm_positions_m: Vec<f64>,
    /// Smallest GM over the crest positions, m.
    pub gm_min_m: f64,
    /// Largest GM over the crest positions, m.
    pub gm_max_m: f64,
    /// Amplitude of the GM variation relative to calm-water GM, h = (max - min) / (2 GM).
    pub gm_variation_ratio: f64,
    /// The linear parametric-roll quantities, when the roll model could be built.
    pub mathieu: Option<Mathieu>,
    /// What is not checked.
    pub note: &'static str,
}

#[derive(Serialize)]
struct Out<'a> {
    ship: &'a str,
    source: String,
    gm_m: f64,
    rows: &'a [Row],
    #[serde(skip_serializing_if = "Option::is_none")]
    wave: Option<&'a WaveOut>,
}

pub fn run(args: GzArgs) -> Result<()> {
    let name = origin(&args.ship);
    let run = RunFlags::default();
    let ship = crate::ship::load(
        &args.ship,
        &mut overrides(
            &run,
            None,
            &args.set,
            Conditions::One(args.condition.name()),
        ),
    )?
    .into_first()
    .ship;
    for w in &ship.warnings {
        eprintln!("warning: {w}");
    }
    let wave = match (args.wave_length, args.wave_height) {
        (None, None) => {
            if args.crest_at.is_some() {
                return Err(input_err!(
                    "`--crest-at` needs a wave: give `--wave-length` and `--wave-height`"
                ));
            }
            None
        }
        (Some(l), Some(h)) => {
            // A regular deep-water wave exists only up to H = lambda/7 (it breaks first).
            let breaking = l * crate::roll::BREAKING_STEEPNESS;
            if l.is_finite() && h.is_finite() && h > breaking {
                return Err(input_err!(
                    "`--wave-height` = {h} m is above the breaking height lambda/7 = {} m of `--wave-length` = {l} m: such a regular wave does not exist",
                    crate::numbers::short(breaking, 3)
                ));
            }
            Some((l, h))
        }
        (Some(_), None) => return Err(input_err!("`--wave-length` needs `--wave-height`")),
        (None, Some(_)) => return Err(input_err!("`--wave-height` needs `--wave-length`")),
    };
    let heels = match &args.heels {
        Some(s) => {
            let h = crate::cli::parse_values("--heels", s)?;
            crate::cli::no_repeats("--heels", &h)?;
            if let Some(x) = h.iter().find(|x| !(0.0..=180.0).contains(*x)) {
                return Err(input_err!(
                    "`--heels` must lie in [0, 180] deg (GZ is odd in the heel: negative heels mirror positive ones); found {x}"
                ));
            }
            h.iter().map(|d| d.to_radians()).collect()
        }
        None => default_heels(&ship),
    };
    let fit = real_ship_curve(&ship.gz, ship.hull.gm, ship.kg_shift())
        .map_err(|e| input_err!("{name}: {e}"))?;
    let (source, gz, wave_out) = match wave {
        None => {
            let (source, gz) = calm(&ship, &heels, &name)?;
            (source, gz, None)
        }
        Some((l, h)) => {
            let hull = geometry_hull(&ship, &name, "gz --wave-length")?;
            let (gz, mut w) = on_wave(&ship, hull, &heels, l, h, args.crest_at, &name)?;
            w.mathieu = build_model(&ship, &args.ship).ok().map(|m| {
                Mathieu::new(
                    &w.gm_positions_m,
                    m.gm,
                    m.real.omega_n,
                    m.damping.b1.value,
                    m.inertia.value,
                )
            });
            (
                format!(
                    "the hull (`[geometry]`) balanced in heave and trim on the regular wave (Froude-Krylov, no Smith effect), crest at x = {:.3} m",
                    w.crest_at_m
                ),
                gz,
                Some(w),
            )
        }
    };
    let rows: Vec<Row> = heels
        .iter()
        .zip(&gz)
        .map(|(&phi, &g)| Row {
            heel_deg: phi.to_degrees(),
            gz_m: g,
            // The roll equation uses the polynomial up to phi_v only (a cell capsizes there):
            // beyond it the polynomial is no GZ curve and is not written.
            gz_fit_m: if phi <= fit.phi_v {
                fit.polynomial.eval(phi)
            } else {
                f64::NAN
            },
        })
        .collect();
    let mut csv = String::from("heel_deg,gz_m,gz_fit_m\n");
    for r in &rows {
        let _ = writeln!(
            csv,
            "{},{},{}",
            crate::numbers::csv(r.heel_deg),
            crate::numbers::csv(r.gz_m),
            crate::numbers::csv_opt(Some(r.gz_fit_m).filter(|g| g.is_finite()))
        );
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.ship, "-gz"));
    {
        let _lock = files::lock_dir(&out)?;
        let mut set = OutputSet::new();
        set.add(out.join("gz.csv"), csv.into_bytes());
        set.write()?;
    }
    if args.json {
        println!(
            "{}",
            to_json(&Out {
                ship: &ship.name,
                source,
                gm_m: ship.hull.gm,
                rows: &rows,
                wave: wave_out.as_ref(),
            })?
        );
        return Ok(());
    }
    print!("{}", text(&ship, &name, &source, &rows, wave_out.as_ref()));
    println!("wrote {}", out.join("gz.csv").display());
    Ok(())
}

/// The heels of the file's table (of `[geometry]`'s computed one), or 0 to 90 every 5 deg for
/// a polynomial.
fn default_heels(ship: &Ship) -> Vec<f64> {
    match &ship.gz {
        GzInput::Table { heel, .. } => heel.clone(),
        GzInput::Polynomial(_) => (0..=18).map(|k| (5.0 * k as f64).to_radians()).collect(),
    }
}

/// The loading condition of the `[geometry]` hull (trim free with LCG at the upright LCB when
/// `free`).
fn loading(ship: &Ship, free: bool) -> Result<Loading> {
    let g = ship
        .geometry
        .as_ref()
        .expect("the callers checked that the ship has `[geometry]`");
    g.loading(&ship.hull, free).map_err(|e| input_err!("{e}"))
}

/// Calm-water GZ at `heels` as the other commands use it.
fn calm(ship: &Ship, heels: &[f64], name: &str) -> Result<(String, Vec<f64>)> {
    if let Some(g) = &ship.geometry {
        let l = loading(ship, g.free_trim)?;
        let gz = g
            .hull
            .gz_curve(&l, heels, None)
            .map_err(|e| input_err!("{name}: {e}"))?;
        let trim = if g.free_trim {
            "trim free (LCG at the upright LCB)"
        } else {
            "even keel (the hull is symmetric fore and aft)"
        };
        return Ok((
            format!(
                "the hull (`[geometry]`) balanced at each heel at constant displacement, {trim}"
            ),
            gz,
        ));
    }
    match &ship.gz {
        GzInput::Table { heel, gz, .. } => {
            let p = Pchip::with_origin(heel, gz);
            let shift = ship.kg_shift();
            let end = p.end();
            if let Some(&phi) = heels.iter().find(|&&h| h < 0.0 || h > end + 1e-12) {
                return Err(input_err!(
                    "`--heels`: {} deg lies outside the table (0 to {:.1} deg); it is not extrapolated",
                    phi.to_degrees(),
                    end.to_degrees()
                ));
            }
            let what = if ship.cross_curves.is_some() {
                "`[cross_curves]` KN at the condition's displacement"
            } else {
                "the `[gz]` table"
            };
            Ok((
                format!(
                    "{what} through its PCHIP interpolant (as the criteria read it), moved to KG: - ({shift:+.4} m) sin(phi)"
                ),
                heels.iter().map(|&h| p.eval(h) - shift * h.sin()).collect(),
            ))
        }
        GzInput::Polynomial(_) => {
            let c = real_ship_curve(&ship.gz, ship.hull.gm, ship.kg_shift())
                .map_err(|e| input_err!("{name}: {e}"))?;
            Ok((
                "the `gz.polynomial` at the condition's KG".to_string(),
                heels.iter().map(|&h| c.polynomial.eval(h)).collect(),
            ))
        }
    }
}

/// GZ on the wave with the crest at `crest_at`, and GM over the [`CREST_SAMPLES`] crest positions
/// the roll equation's lever in waves samples (the same positions, from amidships, so the
/// extremes printed are those of the lever the basins use; docs/method.md 14.1).
fn on_wave(
    ship: &Ship,
    hull: &hull::Hull,
    heels: &[f64],
    length: f64,
    height: f64,
    crest_at: Option<f64>,
    name: &str,
) -> Result<(Vec<f64>, WaveOut)> {
    let flag = |e: hull::HullError| {
        input_err!("{name}: `--wave-length {length} --wave-height {height}`: {e}")
    };
    // Trim is always free on a wave: a crest off amidships trims even a symmetric hull.
    let l = loading(ship, true)?;
    let x = crest_at.unwrap_or(hull.x_ref_m());
    let wave = Wave::new(length, height, x).map_err(flag)?;
    let gz = hull.gz_curve(&l, heels, Some(&wave)).map_err(flag)?;
    let gm_at = hull.gm(&l, Some(&wave)).map_err(flag)?;
    let scan = hull
        .gz_in_waves(&l, length, height, &[], CREST_SAMPLES)
        .map_err(flag)?;
    let gm_calm = ship.hull.gm;
    let (gm_min, gm_max) = (scan.gm_min_m(), scan.gm_max_m());
    Ok((
        gz,
        WaveOut {
            wave_length_m: length,
            wave_height_m: height,
            crest_at_m: x,
            gm_at_crest_m: gm_at,
            crest_positions_m: scan.crest_x_m.clone(),
            gm_positions_m: scan.gm_m.clone(),
            gm_min_m: gm_min,
            gm_max_m: gm_max,
            gm_variation_ratio: (gm_max - gm_min) / (2.0 * gm_calm),
            mathieu: None,
            note: NO_RULES_NOTE,
        },
    ))
}

fn text(ship: &Ship, origin: &str, source: &str, rows: &[Row], wave: Option<&WaveOut>) -> String {
    let mut s = format!("{} ({origin})\nGZ: {source}\n", ship.name);
    let _ = writeln!(s, "GM (calm water) {:.4} m\n", ship.hull.gm);
    let _ = writeln!(s, "{:>9} {:>9} {:>11}", "heel", "GZ", "GZ fit");
    let _ = writeln!(s, "{:>9} {:>9} {:>11}", "deg", "m", "m (calm)");
    for r in rows {
        let fit = if r.gz_fit_m.is_finite() {
            crate::numbers::fixed(r.gz_fit_m, 4)
        } else {
            "-".to_string()
        };
        let _ = writeln!(
            s,
            "{:>9} {:>9} {fit:>11}",
            crate::numbers::fixed(r.heel_deg, 2),
            crate::numbers::fixed(r.gz_m, 4)
        );
    }
    let _ = writeln!(
        s,
        "\nGZ fit: the odd polynomial of the roll equation (calm water; docs/method.md 2.1){}",
        if rows.iter().any(|r| !r.gz_fit_m.is_finite()) {
            "; -: beyond its vanishing angle phi_v, where the roll equation no longer uses it (a cell capsizes there)"
        } else {
            ""
        }
    );
    if let Some(w) = wave {
        let _ = writeln!(
            s,
            "\nGM in waves (wave length {} m, height {} m; {} crest positions over one wave length, those the roll equation's lever in waves is sampled at, docs/method.md 14.1)",
            w.wave_length_m, w.wave_height_m, CREST_SAMPLES
        );
        let _ = writeln!(
            s,
            "  crest at x = {:.3} m: GM {:.4} m",
            w.crest_at_m, w.gm_at_crest_m
        );
        let _ = writeln!(
            s,
            "  minimum {:.4} m, maximum {:.4} m over those positions, calm {:.4} m",
            w.gm_min_m, w.gm_max_m, ship.hull.gm
        );
        let _ = writeln!(
            s,
            "  GM variation amplitude h = (max - min) / (2 GM) = {:.4}",
            w.gm_variation_ratio
        );
        match &w.mathieu {
            Some(m) => s.push_str(&m.text(None)),
            None => {
                let _ = writeln!(
                    s,
                    "  (no roll model for this file: omega_n and zeta not available)"
                );
            }
        }
        let _ = writeln!(s, "  note: {}", w.note);
    }
    s
}
