//! Damping resolution (docs/method.md 3.2): B1, B2 and B3 of the roll equation from the ship file
//! or from the simplified Ikeda estimate and its least-squares split, with the fit's error.

use std::f64::consts::PI;

use serde::Serialize;

use super::Sourced;
use super::ikeda::{self, DampingSplit, IkedaHull};
use crate::Result;
use crate::ship::Ship;

/// Kinematic viscosity of sea water used by the Ikeda friction term, m^2/s
/// (docs/method.md 0, KVC of the Ikeda programme NLRD.f).
pub const KINEMATIC_VISCOSITY: f64 = 1.14e-6;

/// Midship coefficient assumed when the ship file gives none (typical of a cargo ship; inside
/// the Ikeda range 0.90..0.99).
pub const DEFAULT_MIDSHIP_COEFFICIENT: f64 = 0.98;

/// Damping as used in the time domain, with the Ikeda estimate behind it.
#[derive(Debug, Clone, Serialize)]
pub struct DampingModel {
    /// B1, N m s/rad.
    pub b1: Sourced,
    /// B2, N m s^2/rad^2.
    pub b2: Sourced,
    /// B3, N m s^3/rad^3 (cubic damping B3 phi'^3; 0 unless the Ikeda fit needs it or the ship
    /// file gives `roll.cubic_damping`).
    pub b3: Sourced,
    /// Largest relative error (%) of B_eq = B1 + (8/(3 pi)) omega phi_a B2 + (3/4) omega^2
    /// phi_a^2 B3 against simplified Ikeda over 5 deg to 0.8 phi_v at the real ship's omega_n
    /// (`None` when no coefficient comes from Ikeda; `null` if Ikeda's B_eq is 0 there).
    pub fit_max_error_pct: Option<f64>,
    /// Where that error was measured and where it is largest.
    pub fit_error: Option<ikeda::FitError>,
    /// Reference roll amplitude of the two-amplitude split, rad.
    #[serde(rename = "reference_amplitude_rad")]
    pub reference_amplitude: f64,
    /// Frequency at which the Ikeda components were evaluated, rad/s (the real ship's omega_n).
    #[serde(rename = "frequency_rad_s")]
    pub frequency: f64,
    /// Equivalent linear damping at the reference amplitude and frequency, N m s/rad.
    #[serde(rename = "equivalent_linear_n_m_s_rad")]
    pub equivalent_linear: f64,
    /// Damping ratio B_eq / (2 I omega_n) of the real ship at the reference amplitude.
    pub damping_ratio: f64,
    /// The same for the IMO minimum ship at its own omega_n (same B1, B2, inertia): it differs
    /// because its natural frequency does.
    pub damping_ratio_imo: f64,
    /// Which Ikeda components are included.
    pub components_included: String,
    /// The Ikeda evaluation and split (absent when both B1 and B2 are given).
    pub ikeda: Option<DampingSplit>,
}

/// The Ikeda hull description of `ship` (OG = d - KG, positive downward).
pub fn ikeda_hull(ship: &Ship) -> IkedaHull {
    let h = &ship.hull;
    IkedaHull {
        lpp: h.lpp,
        breadth: h.breadth,
        draft: h.draft,
        block_coefficient: h.block_coefficient,
        midship_coefficient: h.midship_coefficient.unwrap_or(DEFAULT_MIDSHIP_COEFFICIENT),
        og: h.draft - h.kg,
        bilge_keel: ship.bilge_keel.map(|b| (b.length_ratio, b.breadth_ratio)),
        speed: h.speed,
        water_density: h.water_density,
        kinematic_viscosity: KINEMATIC_VISCOSITY,
    }
}

/// Largest roll amplitude of the least-squares damping fit, as a fraction of phi_v: the rolls
/// the basin explores before capsizing.
pub const DAMPING_FIT_REACH: f64 = 0.8;

/// `[omega_n, omega_n_imo, omega_reference]`: the real ship's, the IMO minimum ship's, and the
/// real ship's at the condition measured roll data belong to.
pub(super) fn resolve_damping(
    ship: &Ship,
    inertia: &Sourced,
    [omega_n, omega_n_imo, omega_reference]: [f64; 3],
    phi_v: f64,
    rate_reach: f64,
    warnings: &mut Vec<String>,
) -> Result<DampingModel> {
    let amplitude = ship.roll.damping_amplitude;
    let measured_b1 = ship
        .roll
        .damping_ratio
        .map(|z| 2.0 * z * inertia.value * omega_reference);
    let needs_ikeda = (ship.roll.linear_damping.is_none() && measured_b1.is_none())
        || (ship.roll.quadratic_damping.is_none() && measured_b1.is_none());
    let split = if needs_ikeda {
        let hull = ikeda_hull(ship);
        ikeda::validate(&hull, amplitude, omega_n)?;
        Some(if ship.roll.damping_amplitude_given {
            ikeda::split(&hull, amplitude, omega_n)
        } else {
            let largest = DAMPING_FIT_REACH * phi_v;
            let fit = ikeda::split_fit(&hull, largest, amplitude, omega_n);
            // The cubic term is fitted over rates up to about omega_n 0.8 phi_v; the basin
            // grid starts cells at up to `rate_reach`, where B3 phi'^3 can make the damping so
            // stiff that RK4 at `basin.time_step_s` is unstable (a ship near GM = 0 in a KG
            // search: B3 grows like 1/omega_n^2). Then B1 and B2 are fitted alone and a
            // warning says so; the fit error reported is that of the two-term model.
            let stable = |b: [f64; 3]| {
                [omega_n, omega_n_imo].iter().all(|&w| {
                    crate::basin::damping_is_rk4_stable(
                        inertia.value,
                        w,
                        b,
                        ship.basin.time_step,
                        rate_reach,
                    )
                })
            };
            if fit.b3 > 0.0 && !stable([fit.b1, fit.b2, fit.b3]) && stable([fit.b1, fit.b2, 0.0]) {
                warnings.push(format!(
                    "damping fit: the cubic term B3 = {:.4e} N m s^3/rad^3 fitted to Ikeda over rates up to omega_n 0.8 phi_v = {:.3} rad/s would make RK4 at `basin.time_step_s` = {} s unstable at the basin's roll rates up to {rate_reach:.3} rad/s; B3 set to 0 and B1, B2 fitted alone (a smaller `basin.time_step_s` keeps B3)",
                    fit.b3,
                    omega_n * largest,
                    ship.basin.time_step
                ));
                ikeda::split_fit_with(&hull, largest, amplitude, omega_n, false)
            } else {
                fit
            }
        })
    } else {
        None
    };
    let mut components = String::from("simplified Ikeda: friction, wave, eddy");
    if ship.bilge_keel.is_some() {
        components.push_str(", bilge keel");
    }
    if ship.hull.speed > 0.0 {
        components.push_str(
            ", hull lift (forward speed; friction and eddy speed-corrected, wave and bilge keel terms without speed correction)",
        );
    }
    if let Some(split) = &split {
        if ship.hull.midship_coefficient.is_none() {
            warnings.push(format!(
                "`hull.midship_coefficient` not given; the Ikeda damping assumes CM = {DEFAULT_MIDSHIP_COEFFICIENT}"
            ));
        }
        for w in split.at_half.warnings.iter().chain(&split.at_full.warnings) {
            let text = format!(
                "ikeda: {} = {:.4} outside the validity range [{}, {}]: {}",
                w.parameter, w.value, w.range[0], w.range[1], w.action
            );
            if !warnings.contains(&text) {
                warnings.push(text);
            }
        }
        for w in &split.warnings {
            warnings.push(format!("ikeda: {w}"));
        }
    }
    let amp_deg = amplitude * 180.0 / PI;
    // Each coefficient is either given in the file or taken from the split (which exists
    // whenever one of them is missing).
    let resolve = |given: Option<f64>,
                   key: &str,
                   unit: &'static str,
                   split_value: fn(&DampingSplit) -> f64| {
        match (given, &split) {
            (Some(v), _) => Sourced::new(v, unit, format!("given in the ship file (`roll.{key}`)")),
            (None, Some(s)) if s.equivalent_curve.is_empty() => Sourced::new(
                split_value(s),
                unit,
                format!(
                    "simplified Ikeda, two-amplitude split at {:.2} and {:.2} deg (`roll.damping_amplitude_deg`)",
                    amp_deg / 2.0,
                    amp_deg
                ),
            ),
            (None, Some(s)) => Sourced::new(
                split_value(s),
                unit,
                format!("simplified Ikeda, {}", s.note),
            ),
            (None, None) => {
                unreachable!("the split is computed whenever a damping value is missing")
            }
        }
    };
    let (b1, b2) = match (measured_b1, ship.roll.damping_ratio) {
        (Some(b1), Some(z)) => (
            Sourced::new(
                b1,
                "N m s/rad",
                format!(
                    "measured damping ratio `roll.damping_ratio` = {z}: B1 = 2 zeta I omega_n with omega_n = {omega_reference:.5} rad/s at the KG it was measured for"
                ),
            ),
            match ship.roll.quadratic_damping {
                Some(v) => Sourced::new(
                    v,
                    "N m s^2/rad^2",
                    "given in the ship file (`roll.quadratic_damping`)",
                ),
                None => Sourced::new(
                    0.0,
                    "N m s^2/rad^2",
                    "0: a measured damping ratio is linear unless `roll.quadratic_damping` is given",
                ),
            },
        ),
        _ => (
            resolve(
                ship.roll.linear_damping,
                "linear_damping",
                "N m s/rad",
                |s| s.b1,
            ),
            resolve(
                ship.roll.quadratic_damping,
                "quadratic_damping",
                "N m s^2/rad^2",
                |s| s.b2,
            ),
        ),
    };
    if split.is_none() {
        components = if measured_b1.is_some() {
            "measured (`roll.damping_ratio`)".to_string()
        } else {
            "given in the ship file (B1 and B2)".to_string()
        };
    }
    // B3: given, or the fit's where Ikeda supplies the damping, else 0 (a file that gives B1
    // and B2, or a measured damping ratio, describes a linear-plus-quadratic damping).
    let b3 = match (ship.roll.cubic_damping, &split) {
        (Some(v), _) => Sourced::new(
            v,
            "N m s^3/rad^3",
            "given in the ship file (`roll.cubic_damping`)",
        ),
        (None, Some(s)) if !s.equivalent_curve.is_empty() => Sourced::new(
            s.b3,
            "N m s^3/rad^3",
            format!("simplified Ikeda, {}", s.note),
        ),
        (None, Some(_)) => Sourced::new(
            0.0,
            "N m s^3/rad^3",
            "0: the two-amplitude split (`roll.damping_amplitude_deg`) fits B1 and B2 only",
        ),
        (None, None) => Sourced::new(0.0, "N m s^3/rad^3", "0: `roll.cubic_damping` not given"),
    };
    let coefficients = [b1.value, b2.value, b3.value];
    // The error of the damping the roll equation uses against Ikeda, wherever Ikeda supplies
    // any of it, over the amplitudes the basin explores.
    let fit_error = split.as_ref().map(|_| {
        ikeda::fit_error(
            &ikeda_hull(ship),
            coefficients,
            omega_n,
            ikeda::fit_range(DAMPING_FIT_REACH * phi_v),
        )
    });
    if let Some(e) = &fit_error
        // Never NaN: `fit_error` counts an undefined relative error as infinite.
        && e.max_pct > ikeda::FIT_WARNING_PCT
    {
        warnings.push(format!(
            "damping fit: the roll equation's damping B1 + B2 + B3 differs from simplified Ikeda by up to {} % (at {:.1} deg) over {:.1} to {:.1} deg (5 deg to 0.8 phi_v), above {} %; the basins follow the fit, not Ikeda{}",
            crate::numbers::percent(e.max_pct, 1),
            e.at_deg,
            e.range_deg[0],
            e.range_deg[1],
            ikeda::FIT_WARNING_PCT,
            if ship.roll.damping_amplitude_given {
                "; drop `roll.damping_amplitude_deg` for the least-squares fit over the whole range"
            } else if ship.roll.linear_damping.is_some()
                || ship.roll.quadratic_damping.is_some()
                || ship.roll.cubic_damping.is_some()
                || ship.roll.damping_ratio.is_some()
            {
                "; some coefficients are given in the ship file and the rest come from Ikeda"
            } else {
                ""
            }
        ));
    }
    let equivalent_linear = ikeda::equivalent_cubic(coefficients, omega_n, amplitude);
    Ok(DampingModel {
        damping_ratio: equivalent_linear / (2.0 * inertia.value * omega_n),
        damping_ratio_imo: ikeda::equivalent_cubic(coefficients, omega_n_imo, amplitude)
            / (2.0 * inertia.value * omega_n_imo),
        fit_max_error_pct: fit_error.map(|e| e.max_pct),
        fit_error,
        b1,
        b2,
        b3,
        reference_amplitude: amplitude,
        frequency: omega_n,
        equivalent_linear,
        components_included: components,
        ikeda: split,
    })
}

/// Damping ratio above which the damping is implausible for a ship (docs/method.md): beyond 0.3
/// roll decays in about one cycle.
pub const MAX_PLAUSIBLE_DAMPING_RATIO: f64 = 0.3;
