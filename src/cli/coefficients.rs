//! `capsize coefficients`: the resolved roll model, with the sources of every coefficient.

use std::f64::consts::PI;

use serde::Serialize;

use super::load::*;
use crate::cli::{self, RunFlags};
use crate::roll::RollModel;
use crate::ship::Ship;
use crate::{Result, input_err};

#[derive(Serialize)]
struct CoefficientsOut<'a> {
    program: &'static str,
    version: &'static str,
    conventions: Conventions,
    ship: &'a Ship,
    model: &'a RollModel,
    /// Melnikov onset of the real ship at the model's encounter frequency (docs/method.md 13).
    melnikov: Option<crate::roll::melnikov::Onset>,
    /// Why the onset is only indicative for this ship (`waves.wind = "steady"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    melnikov_note: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ikeda_at_request: Option<crate::roll::ikeda::IkedaDamping>,
    /// GM in waves and the linear parametric-roll threshold, where the restoring varies in waves.
    #[serde(skip_serializing_if = "Option::is_none")]
    restoring_in_waves: Option<crate::roll::wave_gz::WaveChecks>,
}

/// Said with the Melnikov onset of a ship rolling about a wind-heeled equilibrium.
pub const MELNIKOV_WIND_NOTE: &str = "the onset is derived for the symmetric, unheeled equation: the steady wind heel of `waves.wind = \"steady\"` is not in it (docs/method.md 10), so read it as indicative only";

pub fn run(args: cli::CoefficientsArgs) -> Result<()> {
    let run = RunFlags::default();
    let one = Conditions::One(args.condition.name());
    let ship = crate::ship::load(&args.ship, &mut overrides(&run, None, &args.set, one))?
        .into_first()
        .ship;
    let model = build_model(&ship, &args.ship)?;
    // On stderr as every command gives them (with `--json` on stdout they are in `model`).
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    let at = match (args.roll_amplitude_deg, args.frequency_rad_s) {
        (None, None) => None,
        (a, w) => {
            let amplitude = a.map_or(ship.roll.damping_amplitude, f64::to_radians);
            let omega = w.unwrap_or(model.real.omega_n);
            if !(amplitude.is_finite() && amplitude > 0.0 && amplitude < PI / 2.0) {
                return Err(input_err!(
                    "`--roll-amplitude-deg` must be in (0, 90); found {}",
                    a.unwrap_or_default()
                ));
            }
            if !(omega.is_finite() && omega > 0.0) {
                return Err(input_err!(
                    "`--frequency-rad-s` must be positive; found {omega}"
                ));
            }
            Some(RollModel::ikeda_at(&ship, amplitude, omega))
        }
    };
    let checks = wave_checks(&ship, &model)?;
    if args.json {
        let out = CoefficientsOut {
            program: "capsize",
            version: crate::VERSION,
            conventions: conventions(ship.imo.reference),
            ship: &ship,
            model: &model,
            melnikov: crate::roll::melnikov::real_ship_onset(&model),
            melnikov_note: model.wind.is_some().then_some(MELNIKOV_WIND_NOTE),
            ikeda_at_request: at,
            restoring_in_waves: checks,
        };
        print!("{}", to_json(&out)?);
        return Ok(());
    }
    print!("{}", model.to_text(&ship));
    if let Some(c) = &checks {
        print!("{}", c.text());
    }
    println!(
        "\nMelnikov onset of basin erosion, real ship (docs/method.md 13; first order in damping and forcing)"
    );
    match crate::roll::melnikov::real_ship_onset(&model) {
        Some(o) => {
            let sep = &o.separatrix;
            println!(
                "  separatrix integrals     I1 = {:.6e} rad^2/s, I3 = {:.6e} rad^3/s^2, saddle eigenvalue {:.5} 1/s",
                sep.i1, sep.i3, sep.lambda
            );
            println!(
                "  at omega_e = {:.5} rad/s: J = {:.6e} rad, onset moment M0c = {}, onset wave height {}",
                o.omega,
                o.j,
                o.moment
                    .map_or("undefined (J <= 0)".to_string(), |m| format!("{m:.5e} N m")),
                match (o.height, o.not_applicable) {
                    (_, Some(why)) => why.to_string(),
                    (Some(h), None) => format!("{h:.3} m"),
                    (None, None) => "undefined".to_string(),
                },
            );
        }
        None => println!(
            "  none: the GZ curve's first root is not a hyperbolic saddle (GZ'(phi_v) >= 0)"
        ),
    }
    if model.wind.is_some() {
        println!("  note: {MELNIKOV_WIND_NOTE}");
    }
    if let Some(d) = at {
        let n = &d.nondimensional;
        let m = &d.dimensional;
        println!(
            "\nSimplified Ikeda at phi_a = {:.3} deg, omega = {:.5} rad/s (omega^ = {:.4}):",
            d.roll_amplitude.to_degrees(),
            d.frequency,
            d.frequency_hat
        );
        println!(
            "  {:<12} {:>14} {:>16}",
            "component", "B44^ [-]", "B44 [N m s/rad]"
        );
        for (name, a, b) in [
            ("friction", n.friction, m.friction),
            ("wave", n.wave, m.wave),
            ("eddy", n.eddy, m.eddy),
            ("bilge keel", n.bilge_keel, m.bilge_keel),
            ("lift", n.lift, m.lift),
            ("total", n.total(), m.total()),
        ] {
            println!("  {name:<12} {a:>14.6e} {b:>16.6e}");
        }
        for w in &d.warnings {
            println!(
                "  warning: {} = {:.4} outside [{}, {}]: {}",
                w.parameter, w.value, w.range[0], w.range[1], w.action
            );
        }
    }
    Ok(())
}

/// The restoring-in-waves checks at the largest of `waves.heights_m`, capped at the breaking
/// height lambda/7 of the case's wave (`None` without restoring in waves or with no height
/// above 0).
fn wave_checks(ship: &Ship, model: &RollModel) -> Result<Option<crate::roll::wave_gz::WaveChecks>> {
    let highest = ship.waves.heights.iter().copied().fold(0.0, f64::max);
    let breaking = crate::roll::breaking_height(model.excitation.wave_frequency);
    let (h, why) = if highest > breaking {
        (
            breaking,
            format!(
                "the breaking height lambda/7, below the largest of `waves.heights_m` ({highest} m)"
            ),
        )
    } else {
        (highest, "the largest of `waves.heights_m`".to_string())
    };
    if h <= 0.0 {
        return Ok(None);
    }
    model.wave_checks(h, why)
}
