//! The roll model in an irregular sea (docs/method.md, "Irregular seas and heading"): the
//! ship file's spectrum at a significant height, its wave trains turned into roll-moment
//! components through the same effective-slope excitation as regular waves (per component
//! M_j = W GM r k_j a_j sin(mu), at the encounter frequency |w_j - k_j U cos mu|), and the linear
//! spectral prediction of the roll.
//!
//! Every significant height uses the same wave trains scaled by Hs (common random numbers:
//! realisation j at 2 m is realisation j at 1 m twice as high), so curves against Hs are smooth
//! and a basin at one Hs can be compared with the next.

use serde::Serialize;

use super::equation::{Equation, MomentComponent};
use super::sea::linear::{self, LinearRoll, Prediction};
use super::sea::spectrum::{Shape, Spectrum};
use super::sea::synthesis;
use super::{RollModel, Which};
use crate::Result;
use crate::input_err;
use crate::ship::{SeaSpectrum, Ship};

/// An irregular sea for one ship: spectrum shape and peak period, the synthesis band and the
/// synthesis settings. Heights are given per call.
#[derive(Debug, Clone, Serialize)]
pub struct Sea {
    /// Spectrum at Hs = 1 m (scaled by Hs^2 for other heights).
    #[serde(rename = "unit_spectrum")]
    pub unit: Spectrum,
    /// Peak period T_p, s.
    #[serde(rename = "peak_period_s")]
    pub peak_period: f64,
    /// Where T_p came from.
    pub peak_period_source: String,
    /// Synthesised wave frequencies [w_lo, w_hi], rad/s: w_lo = 0.5 w_p, w_hi from the
    /// convergence of the real ship's linear roll response.
    #[serde(rename = "band_rad_s")]
    pub band: [f64; 2],
    /// Wave components per train.
    pub components: usize,
    /// Wave trains per significant height.
    pub realisations: usize,
    /// Seed.
    pub seed: u64,
    /// Ship speed, m/s.
    #[serde(rename = "speed_m_s")]
    pub speed: f64,
    /// Heading, rad (90 deg = beam seas, 180 deg head seas).
    #[serde(rename = "heading_rad")]
    pub heading: f64,
    /// Height at which the damping was linearised to choose the band, m.
    #[serde(rename = "band_height_m")]
    pub band_height: f64,
}

impl Sea {
    /// The sea of `ship`'s `[waves]` (which must be irregular); the band is chosen for the real
    /// ship at significant height `band_height` (the largest height of the study).
    pub fn new(ship: &Ship, model: &RollModel, band_height: f64) -> Result<Sea> {
        let shape = match ship.waves.spectrum {
            SeaSpectrum::Regular => {
                return Err(input_err!(
                    "an irregular sea needs `waves.spectrum = \"jonswap\"` or \"pierson-moskowitz\"; found \"regular\""
                ));
            }
            SeaSpectrum::Jonswap { gamma } => Shape::Jonswap { gamma },
            SeaSpectrum::PiersonMoskowitz => Shape::PiersonMoskowitz,
        };
        let (peak_period, peak_period_source) = match ship.waves.peak_period {
            Some(t) => (
                t,
                "given in the ship file (`waves.peak_period_s`)".to_string(),
            ),
            None => (
                model.real.period_n,
                "the real ship's natural roll period (default)".to_string(),
            ),
        };
        let unit = Spectrum::new(shape, 1.0, peak_period)?;
        let mut sea = Sea {
            unit,
            peak_period,
            peak_period_source,
            band: [0.0, 0.0],
            components: ship.waves.components,
            realisations: ship.waves.realisations,
            seed: ship.waves.seed,
            speed: ship.hull.speed,
            heading: model.excitation.heading,
            band_height: if band_height > 0.0 { band_height } else { 1.0 },
        };
        let spectrum = sea.spectrum(sea.band_height);
        let (roll, phi_v) = linear_roll(model, Which::Real);
        let drive = |w: f64| sea.drive(model, w);
        sea.band = linear::band(&roll, &spectrum, &drive, phi_v);
        Ok(sea)
    }

    /// The spectrum at significant height `hs`, m.
    pub fn spectrum(&self, hs: f64) -> Spectrum {
        Spectrum { hs, ..self.unit }
    }

    /// Roll moment per metre of wave amplitude and encounter frequency of a wave of frequency
    /// `w` (the linear prediction's drive).
    pub fn drive(&self, model: &RollModel, w: f64) -> (f64, f64) {
        let e = &model.excitation;
        (
            2.0 * e.moment_per_height_at(w),
            e.encounter_frequency_at(w, self.speed),
        )
    }

    /// The roll-moment components of realisation `realisation` (0-based) at significant height
    /// `hs`: the unit-height train's amplitudes times `hs`.
    pub fn moment(&self, model: &RollModel, hs: f64, realisation: usize) -> Vec<MomentComponent> {
        let waves = synthesis::components(
            &self.unit,
            self.band,
            self.components,
            self.seed,
            realisation as u64,
        );
        waves
            .iter()
            .map(|c| moment_of(model, self.speed, c.omega, hs * c.amplitude, c.phase))
            .collect()
    }

    /// The linear spectral prediction for `which` ship at significant height `hs`, over the
    /// synthesised band.
    pub fn prediction(&self, model: &RollModel, which: Which, hs: f64) -> Prediction {
        let (roll, phi_v) = linear_roll(model, which);
        let drive = |w: f64| self.drive(model, w);
        linear::predict(&roll, &self.spectrum(hs), &drive, self.band, phi_v)
    }

    /// The roll equation of `which` ship for the time-step check and the records: M0 = the
    /// significant moment amplitude 2 sqrt(m0 of the moment) (so it is 0 exactly when Hs = 0)
    /// and omega = the encounter frequency of the spectral peak.
    pub fn equation(&self, model: &RollModel, which: Which, hs: f64) -> Equation {
        let mut eq = model
            .equation(which, 0.0)
            .expect("at H = 0 no wave is balanced on the hull, so the equation cannot fail");
        let (m, we) = self.drive(model, self.unit.omega_p);
        eq.m0 = m * hs / 2.0;
        eq.omega = we;
        eq
    }
}

/// The roll-moment component of one wave (frequency `omega`, amplitude `amplitude`, phase
/// `phase`) on a ship at speed `speed`: the regular-wave excitation of a wave of height
/// 2 `amplitude`, so one wave of height H at the model's wave frequency and phase 0 is exactly
/// the model's regular forcing.
pub fn moment_of(
    model: &RollModel,
    speed: f64,
    omega: f64,
    amplitude: f64,
    phase: f64,
) -> MomentComponent {
    let e = &model.excitation;
    MomentComponent {
        amplitude: 2.0 * e.moment_per_height_at(omega) * amplitude,
        omega: e.encounter_frequency_at(omega, speed),
        phase,
    }
}

/// The linearised roll of `which` ship and its capsize angle.
pub fn linear_roll(model: &RollModel, which: Which) -> (LinearRoll, f64) {
    let r = model.restoring(which);
    (
        LinearRoll {
            inertia: model.inertia.value,
            b1: model.damping.b1.value,
            b2: model.damping.b2.value,
            b3: model.damping.b3.value,
            stiffness: model.weight * r.gz.polynomial.coefficients[0],
        },
        r.gz.phi_v,
    )
}

/// The limiting average steepness S_p = 2 pi Hs / (g T_p^2) = Hs / lambda_p of a sea state of
/// peak period `tp` (s), after DNV-RP-C205 (Environmental conditions and environmental loads,
/// section 3.5.5 in the 2010 and later editions): 1/15 for T_p <= 8 s, 1/25 for T_p >= 15 s,
/// and linear in T_p between (docs/method.md 11). Seas steeper than this do not develop: the
/// waves break first.
pub fn limiting_steepness(tp: f64) -> f64 {
    const SHORT: (f64, f64) = (8.0, 1.0 / 15.0);
    const LONG: (f64, f64) = (15.0, 1.0 / 25.0);
    if tp <= SHORT.0 {
        SHORT.1
    } else if tp >= LONG.0 {
        LONG.1
    } else {
        SHORT.1 + (LONG.1 - SHORT.1) * (tp - SHORT.0) / (LONG.0 - SHORT.0)
    }
}

/// The largest significant wave height of a sea of peak period `tp` (s) in deep water that
/// stays within [`limiting_steepness`], m.
pub fn limiting_significant_height(tp: f64) -> f64 {
    limiting_steepness(tp) * crate::G * tp * tp / (2.0 * std::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coaster(waves: &str) -> (Ship, RollModel) {
        crate::roll::fixtures::coaster45("", waves)
    }

    #[test]
    fn sea_follows_the_ship_file() {
        let (ship, model) = coaster("spectrum = \"pierson-moskowitz\"\npeak_period_s = 9.0");
        let sea = Sea::new(&ship, &model, 2.0).unwrap();
        assert!((sea.unit.peak_period() - 9.0).abs() < 1e-12);
        assert_eq!(sea.components, 200);
        assert_eq!(sea.realisations, 20);
        assert_eq!(sea.band[0], 0.5 * sea.unit.omega_p);
        // Default peak period: the natural roll period.
        let (ship, model) = coaster("spectrum = \"jonswap\"");
        let sea = Sea::new(&ship, &model, 2.0).unwrap();
        assert!((sea.peak_period - model.real.period_n).abs() < 1e-12);
        // Prediction scales linearly with Hs where the damping is linear: sigma grows with Hs.
        let p1 = sea.prediction(&model, Which::Real, 1.0);
        let p2 = sea.prediction(&model, Which::Real, 2.0);
        assert!(p2.sigma_phi > p1.sigma_phi && p2.sigma_phi < 2.0 * p1.sigma_phi);
    }

    #[test]
    fn the_limiting_steepness_follows_dnv_rp_c205() {
        // The recommended practice's two plateaus and the straight line between them in T_p.
        assert_eq!(limiting_steepness(5.0), 1.0 / 15.0);
        assert_eq!(limiting_steepness(8.0), 1.0 / 15.0);
        assert_eq!(limiting_steepness(15.0), 1.0 / 25.0);
        assert_eq!(limiting_steepness(20.0), 1.0 / 25.0);
        let mid = limiting_steepness(11.5);
        assert!(
            (mid - 0.5 * (1.0 / 15.0 + 1.0 / 25.0)).abs() < 1e-15,
            "{mid}"
        );
        // By hand: T_p = 5.54 s (the 52 m coaster's roll period), lambda_p = g T^2 / (2 pi)
        // = 47.92 m, Hs = lambda_p / 15 = 3.195 m.
        let h = limiting_significant_height(5.54);
        assert!((h - 3.195).abs() < 1e-3, "{h}");
    }
}
