//! Regular-wave roll excitation (docs/method.md 3.3): the wave period (given or at resonance),
//! the encounter frequency, the effective wave slope and the moment M0 per metre of wave height.

use std::f64::consts::{FRAC_PI_2, PI};

use serde::Serialize;

use super::{Sourced, wave_slope};
use crate::ship::Ship;
use crate::stability::weather;
use crate::{G, Result};

/// Regular-wave roll excitation (docs/method.md 3.3).
#[derive(Debug, Clone, Serialize)]
pub struct Excitation {
    /// Wave period, s.
    pub wave_period: Sourced,
    /// Wave frequency omega = 2 pi / T, rad/s.
    #[serde(rename = "wave_frequency_rad_s")]
    pub wave_frequency: f64,
    /// Deep-water wave number k = omega^2 / g, rad/m.
    #[serde(rename = "wave_number_rad_m")]
    pub wave_number: f64,
    /// Wave length 2 pi / k, m.
    #[serde(rename = "wave_length_m")]
    pub wave_length: f64,
    /// Heading, rad (pi/2 = beam seas).
    #[serde(rename = "heading_rad")]
    pub heading: f64,
    /// Encounter frequency omega - k U cos(mu), rad/s: the forcing frequency of the roll equation.
    #[serde(rename = "encounter_frequency_rad_s")]
    pub encounter_frequency: f64,
    /// Effective wave slope coefficient r = 0.73 + 0.6 (KG - d)/d.
    pub effective_slope_coefficient: f64,
    /// Waterline length L of the ship-length factor, m.
    #[serde(rename = "waterline_length_m")]
    pub waterline_length: f64,
    /// The ship-length factor sin(X)/X, X = k L cos(mu) / 2, of this wave (1 in beam seas;
    /// docs/method.md 3.3), with its sign: M0 is negative (the moment in antiphase with the
    /// wave amidships) where sin(mu) sin(X)/X is.
    pub length_factor: f64,
    /// The Froude-Krylov factor F of a box section of the ship's B, d and GM at this wave
    /// ([`wave_slope::section_factor`]): its moment over the long-wave moment W GM k a sin(mu).
    pub section_factor: f64,
    /// Wave number k_R of the beam wave at the real ship's natural roll period, rad/m: the wave
    /// the IS Code's r belongs to.
    #[serde(rename = "reference_wave_number_rad_m")]
    pub reference_wave_number: f64,
    /// F at that reference wave in beam seas.
    pub reference_section_factor: f64,
    /// The short-wave factor S = min(1, F / F_R) applied to r in M0 (docs/method.md 3.3): 1 at
    /// the reference wave and longer ones, below 1 for shorter waves; 1 when
    /// `waves.excitation_per_height` is given.
    pub short_wave_factor: f64,
    /// B, d and GM of the box section of the short-wave factor, m.
    #[serde(skip)]
    pub(super) section: (f64, f64, f64),
    /// M0 per metre of wave height, N m/m.
    pub moment_per_height: Sourced,
    /// W GM r (the part of M0 / (k H/2 sin mu) that does not depend on the wave), or `None`
    /// when `waves.excitation_per_height` is given.
    #[serde(skip)]
    pub(super) slope_moment: Option<f64>,
}

impl Excitation {
    /// M0 per metre of wave height for a deep-water wave of frequency `omega` (rad/s) at this
    /// heading: W GM r k / 2 sin(mu) sin(X)/X, k = omega^2 / g, X = k L cos(mu) / 2
    /// (docs/method.md 3.3), signed: negative where sin(mu) sin(X)/X is (the moment in antiphase
    /// with the wave amidships). With `waves.excitation_per_height` given, that value scaled by
    /// the wave slope k / k0 (the length factor is then the user's). At the regular wave's own
    /// frequency it is [`Excitation::moment_per_height`] to the last bit.
    pub fn moment_per_height_at(&self, omega: f64) -> f64 {
        let k = omega * omega / G;
        match self.slope_moment {
            Some(wgr) => {
                wgr * k
                    * 0.5
                    * self.heading.sin()
                    * wave_slope::length_factor(k, self.waterline_length, self.heading)
                    * self.short_wave_at(k, self.heading)
            }
            None => self.moment_per_height.value * (k / self.wave_number),
        }
    }

    /// The short-wave factor S(k, mu) = min(1, F(k, mu) / F_R) of a wave of number `k` (rad/m)
    /// at heading `heading` (rad) for this ship (docs/method.md 3.3).
    pub fn short_wave_at(&self, k: f64, heading: f64) -> f64 {
        let (b, d, gm) = self.section;
        wave_slope::short_wave_factor(k, heading, b, d, gm, self.reference_section_factor)
    }

    /// M0 at heading `heading` over M0 in beam seas, for the same wave of frequency `omega`
    /// (rad/s) at zero speed: sin(mu) sin(X)/X S(k, mu) / S(k, 90 deg).
    pub fn heading_factor(&self, omega: f64, heading: f64) -> f64 {
        let k = omega * omega / G;
        heading.sin()
            * wave_slope::length_factor(k, self.waterline_length, heading)
            * self.short_wave_at(k, heading)
            / self.short_wave_at(k, FRAC_PI_2)
    }

    /// Encounter frequency omega - k U cos(mu) of a wave of frequency `omega` for a ship at
    /// speed `speed` (m/s), as its absolute value (a wave overtaken by the ship meets it at
    /// |omega_e|).
    pub fn encounter_frequency_at(&self, omega: f64, speed: f64) -> f64 {
        (omega - omega * omega / G * speed * self.heading.cos()).abs()
    }
}

/// Effective wave slope coefficient r = 0.73 + 0.6 (KG - d)/d (docs/method.md 3.3).
pub fn effective_slope_coefficient(kg: f64, draft: f64) -> f64 {
    weather::effective_slope_coefficient(kg, draft)
}

/// The wave period whose encounter frequency is the real ship's natural roll frequency
/// (resonance, the severe case of docs/method.md 3.3). Deep water: omega_e = omega - (omega^2/g) U cos mu
/// (mu = 90 deg beam seas, 180 deg head seas, 0 deg following seas), so with c = U cos(mu)/g the
/// wave frequency solves c omega^2 - omega + omega_n = 0; the root taken is the one that tends
/// to omega_n as c -> 0. In following seas too fast for any wave to meet the ship at omega_n,
/// the wave with the highest encounter frequency, omega = 1/(2c), is used and a warning says so.
fn resonant_wave_period(
    natural_period: f64,
    speed: f64,
    heading: f64,
    warnings: &mut Vec<String>,
) -> Sourced {
    let omega_n = 2.0 * PI / natural_period;
    let c = speed * heading.cos() / G;
    if (c * omega_n).abs() < 1e-12 {
        return Sourced::new(
            natural_period,
            "s",
            "the real ship's natural roll period (resonance, docs/method.md 3.3)",
        );
    }
    let disc = 1.0 - 4.0 * c * omega_n;
    if disc < 0.0 {
        let omega = 1.0 / (2.0 * c);
        warnings.push(format!(
            "following seas: at {speed:.2} m/s no wave meets the ship at its natural frequency {omega_n:.4} rad/s; the wave period {:.3} s with the highest encounter frequency {:.4} rad/s is used",
            2.0 * PI / omega,
            omega - c * omega * omega
        ));
        return Sourced::new(
            2.0 * PI / omega,
            "s",
            "highest encounter frequency (following seas)",
        );
    }
    // 2 omega_n / (1 + sqrt(disc)) is the small root without cancellation.
    let omega = 2.0 * omega_n / (1.0 + disc.sqrt());
    Sourced::new(
        2.0 * PI / omega,
        "s",
        "the wave period whose encounter frequency is the real ship's natural roll frequency (resonance, docs/method.md 3.3)",
    )
}

/// The wave frequency (rad/s) that meets a ship at `speed` (m/s) and `heading` (rad) with the
/// encounter frequency `omega_e`: the small root of c omega^2 - omega + omega_e = 0,
/// c = U cos(mu) / g (deep water), which tends to omega_e as c -> 0. `None` in following seas
/// too fast for any wave to reach that encounter frequency.
pub fn wave_frequency_for_encounter(omega_e: f64, speed: f64, heading: f64) -> Option<f64> {
    let c = speed * heading.cos() / G;
    if (c * omega_e).abs() < 1e-12 {
        return Some(omega_e);
    }
    let disc = 1.0 - 4.0 * c * omega_e;
    (disc >= 0.0).then(|| 2.0 * omega_e / (1.0 + disc.sqrt()))
}

pub use crate::BREAKING_STEEPNESS;

/// The breaking height lambda/7 of deep-water regular waves of wave (not encounter) frequency
/// `omega` (rad/s): lambda = 2 pi g / omega^2.
pub fn breaking_height(omega: f64) -> f64 {
    2.0 * PI * crate::G / (omega * omega) * BREAKING_STEEPNESS
}

pub(super) fn resolve_excitation(
    ship: &Ship,
    weight: f64,
    natural_period: f64,
    warnings: &mut Vec<String>,
) -> Result<Excitation> {
    let hull = &ship.hull;
    let waves = &ship.waves;
    let heading = waves.heading;
    let wave_period = match waves.period {
        Some(t) => Sourced::new(t, "s", "given in the ship file (`waves.period_s`)"),
        None => resonant_wave_period(natural_period, hull.speed, heading, warnings),
    };
    let wave_frequency = 2.0 * PI / wave_period.value;
    let wave_number = wave_frequency * wave_frequency / G;
    let encounter_frequency = wave_frequency - wave_number * hull.speed * heading.cos();
    if encounter_frequency <= 0.0 {
        return Err(crate::input_err!(
            "`waves.heading_deg` = {:.1} with `hull.speed_kn` = {:.2} gives an encounter frequency of {encounter_frequency:.4} rad/s; following seas faster than the waves are not supported (the encounter frequency must be > 0)",
            heading.to_degrees(),
            hull.speed * 3600.0 / 1852.0
        ));
    }
    let r = effective_slope_coefficient(hull.kg, hull.draft);
    if !(0.0..=1.5).contains(&r) {
        warnings.push(format!(
            "effective wave slope coefficient r = {r:.3} is outside its usual range 0..1.5 (KG = {:.3} m, d = {:.3} m)",
            hull.kg, hull.draft
        ));
    }
    let slope_moment = waves
        .excitation_per_height
        .is_none()
        .then_some(weight * hull.gm * r);
    let length_factor = wave_slope::length_factor(wave_number, hull.lwl, heading);
    let section = (hull.breadth, hull.draft, hull.gm);
    let reference_wave_number = (2.0 * PI / natural_period).powi(2) / G;
    let reference_section_factor = wave_slope::section_factor(
        reference_wave_number,
        FRAC_PI_2,
        hull.breadth,
        hull.draft,
        hull.gm,
    );
    if reference_section_factor < wave_slope::MIN_REFERENCE_SECTION_FACTOR
        && waves.excitation_per_height.is_none()
    {
        warnings.push(format!(
            "short-wave factor not applied: the Froude-Krylov factor of a box B {:.2} m x d {:.2} m with GM {:.3} m is {reference_section_factor:.3} in the beam wave of the natural roll period ({:.2} s), below {}, so the wave the IS Code's r belongs to is already too short for the box model; M0 uses r at every wave length",
            hull.breadth,
            hull.draft,
            hull.gm,
            natural_period,
            wave_slope::MIN_REFERENCE_SECTION_FACTOR
        ));
    }
    let section_factor =
        wave_slope::section_factor(wave_number, heading, hull.breadth, hull.draft, hull.gm);
    let short_wave_factor = if waves.excitation_per_height.is_some() {
        1.0
    } else {
        wave_slope::short_wave_factor(
            wave_number,
            heading,
            hull.breadth,
            hull.draft,
            hull.gm,
            reference_section_factor,
        )
    };
    let moment_per_height = match waves.excitation_per_height {
        Some(m) => Sourced::new(
            m,
            "N m/m",
            "given in the ship file (`waves.excitation_per_height`)",
        ),
        None => Sourced::new(
            weight
                * hull.gm
                * r
                * wave_number
                * 0.5
                * heading.sin()
                * length_factor
                * short_wave_factor,
            "N m/m",
            format!(
                "M0 = W GM r S k (H/2) sin(mu) sin(X)/X with r = {r:.4}, short-wave factor S = {short_wave_factor:.4}, k = {wave_number:.5} rad/m, ship-length factor sin(X)/X = {length_factor:.4} (X = k Lwl cos mu / 2, Lwl = {:.2} m; docs/method.md 3.3)",
                hull.lwl
            ),
        ),
    };
    Ok(Excitation {
        wave_period,
        wave_frequency,
        wave_number,
        wave_length: 2.0 * PI / wave_number,
        heading,
        encounter_frequency,
        effective_slope_coefficient: r,
        waterline_length: hull.lwl,
        length_factor,
        section_factor,
        reference_wave_number,
        reference_section_factor,
        short_wave_factor,
        section,
        moment_per_height,
        slope_moment,
    })
}
