//! The limiting wave height against heading and speed (docs/method.md 11.2): per (speed,
//! heading) the encounter frequency of the wave (per component in an irregular sea), the beam
//! component sin(mu) of the wave slope that drives the 1-DOF roll, the limiting (significant)
//! height, and a screening of the cases where a 1-DOF beam-sea roll model is not valid
//! (parametric roll, surf-riding).
//!
//! In regular waves at zero speed the encounter frequency and the damping do not depend on the
//! heading, and the heading enters only through the moment amplitude M0 proportional to
//! H sin(mu) sin(X)/X S(k, mu) (the ship-length factor, X = k Lwl cos(mu) / 2, and the short-wave
//! factor S, docs/method.md 3.3): with f(mu) = M0(mu) / M0(90 deg) the equation at (H, mu) is the
//! beam-sea equation at H |f|, so S(H, mu) = S_beam(H |f|) and limit(mu) = limit_beam / |f|
//! exactly, with no new basin. That holds for f > 0, and for f < 0 too when nothing else breaks
//! the port-starboard symmetry (no steady wind: the moment's sign only mirrors the basin). In an
//! irregular sea f differs from component to component, and everywhere else the limit is
//! computed directly.

use serde::Serialize;

use crate::Result;
use crate::basin::BasinCache;
use crate::monitor::Monitor;
use crate::roll::RollModel;
use crate::ship::{KNOT, Ship};
use crate::study::assess::{self, SearchSettings};

/// |sin mu| below which a heading has no beam excitation (head or following seas).
pub const NO_EXCITATION: f64 = 1e-9;

/// Screening thresholds of the 1-DOF model's validity (docs/method.md 11.2): they flag, they do
/// not decide.
pub mod thresholds {
    /// Head or following enough for a restoring variation along the hull: |cos mu| >= this.
    pub const PARAMETRIC_COS: f64 = 0.5;
    /// Wave length over ship length where the restoring varies most.
    pub const PARAMETRIC_WAVELENGTH: [f64; 2] = [0.8, 1.2];
    /// T_roll / T_e near 2 (the principal parametric resonance) within this relative band.
    pub const PARAMETRIC_RATIO_BAND: f64 = 0.15;
    /// Following and quartering seas: cos mu >= cos 45 deg.
    pub const SURF_COS: f64 = std::f64::consts::FRAC_1_SQRT_2;
    /// Surf-riding speed coefficient: U cos(mu) > 1.8 sqrt(L) knots (L in m), MSC.1/Circ.1228;
    /// 1.8 kn / sqrt(m) is a Froude number of 0.30.
    pub const SURF_KNOTS_PER_SQRT_M: f64 = 1.8;
}

/// How one row's limit was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// limit_beam / |M0(mu) / M0(90 deg)| at zero speed in regular waves (exact).
    BeamRescaling,
    /// A limit search (regular waves) or the configured heights (irregular sea) at this case.
    Direct,
    /// No beam excitation: the 1-DOF model has no roll moment in head or following seas.
    NoExcitation,
    /// The ship overtakes the waves (encounter frequency <= 0): not modelled.
    Overtaking,
}

/// The screening of one (speed, heading).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Screening {
    /// Encounter frequency |omega - k U cos mu| of the wave (regular) or of the spectral peak, rad/s.
    pub encounter_frequency_rad_s: f64,
    /// 2 pi / encounter frequency, s (infinite when the wave is overtaken at its speed).
    pub encounter_period_s: f64,
    /// The ship overtakes the wave (omega - k U cos mu <= 0): the 1-DOF model is not applied.
    pub overtaking: bool,
    /// sin(mu): the beam component of the wave slope.
    pub beam_slope_factor: f64,
    /// The ship-length factor sin(X)/X, X = k Lwl cos(mu) / 2 (docs/method.md 3.3): M0 is
    /// proportional to sin(mu) times it.
    pub length_factor: f64,
    /// The short-wave factor at this heading over its beam-sea value for the same wave,
    /// S(k, mu) / S(k, 90 deg) (docs/method.md 3.3); 1 until set by
    /// [`Screening::with_short_wave_ratio`].
    pub short_wave_ratio: f64,
    /// Froude number U / sqrt(g L_pp).
    pub froude_number: f64,
    /// Wave length of the wave (or the spectral peak) over L_pp.
    pub wave_length_over_lpp: f64,
    /// Natural roll period over the encounter period.
    pub roll_over_encounter_period: f64,
    /// Parametric roll possible (the 1-DOF moment model is not valid).
    pub parametric_roll: bool,
    /// Surf-riding possible (the 1-DOF moment model is not valid).
    pub surf_riding: bool,
}

/// Screen one case: wave frequency `omega` (rad/s), heading `mu` (rad, 0 following, 90 deg beam,
/// 180 deg head seas), speed `u` (m/s), ship length `lpp` (m), waterline length `lwl` (m) and
/// natural roll period `t_roll` (s).
pub fn screen(omega: f64, mu: f64, u: f64, lpp: f64, lwl: f64, t_roll: f64) -> Screening {
    use thresholds::*;
    let k = omega * omega / crate::G;
    let signed = omega - k * u * mu.cos();
    let we = signed.abs();
    let te = 2.0 * std::f64::consts::PI / we;
    let lambda = 2.0 * std::f64::consts::PI / k;
    let ratio = t_roll / te;
    let near = |target: f64| (ratio / target - 1.0).abs() <= PARAMETRIC_RATIO_BAND;
    let wl = lambda / lpp;
    let parametric = mu.cos().abs() >= PARAMETRIC_COS
        && (PARAMETRIC_WAVELENGTH[0]..=PARAMETRIC_WAVELENGTH[1]).contains(&wl)
        && near(2.0);
    let surf =
        mu.cos() >= SURF_COS - 1e-12 && u * mu.cos() / KNOT > SURF_KNOTS_PER_SQRT_M * lpp.sqrt();
    Screening {
        encounter_frequency_rad_s: we,
        encounter_period_s: te,
        overtaking: signed <= 0.0,
        beam_slope_factor: mu.sin(),
        length_factor: crate::roll::wave_slope::length_factor(k, lwl, mu),
        short_wave_ratio: 1.0,
        froude_number: u / (crate::G * lpp).sqrt(),
        wave_length_over_lpp: wl,
        roll_over_encounter_period: ratio,
        parametric_roll: parametric,
        surf_riding: surf,
    }
}

/// One row of `polar.csv`.
#[derive(Debug, Clone, Serialize)]
pub struct PolarRow {
    /// Ship speed, kn.
    pub speed_kn: f64,
    /// Heading mu, deg (0 following, 90 beam from starboard, 180 head seas).
    pub heading_deg: f64,
    /// The screening.
    pub screening: Screening,
    /// Limiting height (regular H or significant Hs), m; `None`: not reached (below the breaking
    /// height, or at the configured heights of an irregular sea), or not modelled.
    pub limiting_height_m: Option<f64>,
    /// How it was found.
    pub method: Method,
    /// False where the 1-DOF model is flagged not valid or has nothing to say.
    pub model_valid: bool,
    /// In words.
    pub note: String,
}

impl Screening {
    /// M0 at this heading over M0 in beam seas, at the same wave:
    /// sin(mu) sin(X)/X S(k, mu) / S(k, 90 deg).
    pub fn moment_factor(&self) -> f64 {
        self.beam_slope_factor * self.length_factor * self.short_wave_ratio
    }

    /// The same screening with the short-wave ratio S(k, mu) / S(k, 90 deg) of the ship's
    /// excitation model.
    pub fn with_short_wave_ratio(mut self, ratio: f64) -> Self {
        self.short_wave_ratio = ratio;
        self
    }
}

impl PolarRow {
    /// The CSV line (same order as [`CSV_HEADER`]).
    pub fn csv_line(&self) -> String {
        let s = &self.screening;
        let (num, opt) = (crate::numbers::csv, crate::numbers::csv_opt);
        let method = match self.method {
            Method::BeamRescaling => "beam-rescaling",
            Method::Direct => "direct",
            Method::NoExcitation => "no-excitation",
            Method::Overtaking => "overtaking",
        };
        format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\"",
            num(self.speed_kn),
            num(self.heading_deg),
            num(s.encounter_frequency_rad_s),
            num(s.encounter_period_s),
            num(s.beam_slope_factor),
            num(s.length_factor),
            num(s.froude_number),
            num(s.wave_length_over_lpp),
            num(s.roll_over_encounter_period),
            opt(self.limiting_height_m),
            method,
            s.parametric_roll,
            s.surf_riding,
            self.model_valid,
            self.note.replace('"', "'")
        )
    }
}

/// The header of `polar.csv`.
pub const CSV_HEADER: &str = "speed_kn,heading_deg,encounter_frequency_rad_s,encounter_period_s,beam_slope_factor,length_factor,froude_number,wave_length_over_lpp,roll_over_encounter_period,limiting_height_m,method,parametric_roll,surf_riding,model_valid,note";

/// `polar.csv`.
pub fn to_csv(rows: &[PolarRow]) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for r in rows {
        out.push_str(&r.csv_line());
        out.push('\n');
    }
    out
}

/// The limiting height of one built case: the limit search in regular waves (to the breaking
/// height), the interpolated first crossing of the configured heights in an irregular sea.
pub fn limit_of(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    tolerance: f64,
) -> Result<Option<f64>> {
    let a = assess::assess(
        ship,
        model,
        cache,
        monitor,
        Some(SearchSettings { tolerance }),
    )?;
    Ok(a.survivability.limiting_height)
}

/// limit_beam / |f|, f = M0(mu) / M0(beam) (exact at zero speed, docs/method.md 11.2), `None` where the beam limit
/// is not reached or the rescaled one lies above `ceiling` (the breaking height of regular waves).
pub fn rescaled(beam: Option<f64>, sin_mu: f64, ceiling: Option<f64>) -> Option<f64> {
    let l = beam? / sin_mu.abs();
    match ceiling {
        Some(c) if l > c => None,
        _ => Some(l),
    }
}

/// Whether the zero-speed rescaling applies at `sin_mu` for a ship with (`wind` true) or
/// without a steady heeling moment.
pub fn rescaling_applies(sin_mu: f64, wind: bool) -> bool {
    sin_mu.abs() > NO_EXCITATION && (sin_mu > 0.0 || !wind)
}

/// The note of a row.
pub fn note_of(s: &Screening, method: Method, limit: Option<f64>, irregular: bool) -> String {
    let mut parts: Vec<String> = Vec::new();
    match method {
        Method::NoExcitation => parts.push(
            "no roll moment in the 1-DOF model: head or following seas (no beam component of the wave slope), or a wave whose length along the ship equals its waterline length (ship-length factor 0)".into(),
        ),
        Method::Overtaking => {
            parts.push("the ship overtakes the waves (encounter frequency <= 0): not modelled".into())
        }
        Method::BeamRescaling => parts.push("beam-sea limit / |M0(mu)/M0(90 deg)| = |sin(mu) sin(X)/X S(k,mu)/S(k,90 deg)| (zero speed, regular waves, exact)".into()),
        Method::Direct => {}
    }
    if limit.is_none() && matches!(method, Method::BeamRescaling | Method::Direct) {
        parts.push(if irregular {
            "limit not reached at the configured significant heights".into()
        } else {
            "limit not reached below the breaking height".into()
        });
    }
    if s.parametric_roll {
        parts.push(format!(
            "parametric roll possible (T_roll/T_e = {:.2}, lambda/L = {:.2}): 1-DOF moment model not valid",
            s.roll_over_encounter_period, s.wave_length_over_lpp
        ));
    }
    if s.surf_riding {
        parts.push(format!(
            "surf-riding possible (following seas, Fn = {:.3}): 1-DOF moment model not valid",
            s.froude_number
        ));
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn encounter_frequency_follows_the_deep_water_formula() {
        // omega = 0.8 rad/s, U = 5 m/s, head seas: omega_e = 0.8 + 0.8^2/9.81 * 5 (Lloyd 1989).
        let s = screen(0.8, PI, 5.0, 45.0, 45.0, 8.0);
        let we = 0.8 + 0.64 / crate::G * 5.0;
        assert!((s.encounter_frequency_rad_s - we).abs() < 1e-15);
        assert!((s.encounter_period_s - 2.0 * PI / we).abs() < 1e-12);
        assert!(s.beam_slope_factor.abs() < 1e-15);
        // Beam seas: no Doppler shift, full slope.
        let s = screen(0.8, PI / 2.0, 5.0, 45.0, 45.0, 8.0);
        assert!((s.encounter_frequency_rad_s - 0.8).abs() < 1e-15);
        assert_eq!(s.beam_slope_factor, 1.0);
    }

    #[test]
    fn screening_flags_parametric_roll_and_surf_riding() {
        // A 45 m ship, T_roll = 8.2 s, in head seas of lambda = L (omega = sqrt(2 pi g / L)) at
        // U such that T_e = T_roll / 2: omega_e = 4 pi / 8.2 = omega + k U.
        let lpp = 45.0;
        let omega = (2.0 * PI * crate::G / lpp).sqrt();
        let k = omega * omega / crate::G;
        let u = (4.0 * PI / 8.2 - omega) / k;
        let s = screen(omega, PI, u, lpp, lpp, 8.2);
        assert!((s.wave_length_over_lpp - 1.0).abs() < 1e-12);
        assert!((s.roll_over_encounter_period - 2.0).abs() < 1e-12);
        assert!(s.parametric_roll && !s.surf_riding);
        // The same wave on the beam: no parametric flag.
        assert!(!screen(omega, PI / 2.0, u, lpp, lpp, 8.2).parametric_roll);
        // Following seas at 1.8 sqrt(45) = 12.07 kn: flagged just above, not just below.
        let limit = 1.8 * lpp.sqrt() * KNOT;
        assert!(screen(0.5, 0.0, 1.01 * limit, lpp, lpp, 8.2).surf_riding);
        assert!(!screen(0.5, 0.0, 0.99 * limit, lpp, lpp, 8.2).surf_riding);
        // 45 deg off following at U: the along-wave speed U cos 45 counts.
        assert!(!screen(0.5, PI / 4.0, 1.2 * limit, lpp, lpp, 8.2).surf_riding);
        assert!(screen(0.5, PI / 4.0, 1.5 * limit, lpp, lpp, 8.2).surf_riding);
        assert!(!screen(0.5, PI / 2.0, 3.0 * limit, lpp, lpp, 8.2).surf_riding);
    }

    #[test]
    fn rescaling_divides_by_the_beam_component() {
        // limit(30 deg) = 2 limit_beam, capped at the breaking height.
        let half = (PI / 6.0).sin();
        assert!((rescaled(Some(1.5), half, Some(10.0)).unwrap() - 3.0).abs() < 1e-12);
        assert_eq!(rescaled(Some(1.5), half, Some(2.9)), None);
        assert_eq!(rescaled(None, half, Some(10.0)), None);
        assert!(rescaling_applies(-0.5, false));
        assert!(!rescaling_applies(-0.5, true));
        assert!(!rescaling_applies(0.0, false));
    }

    fn coaster(extra_waves: &str, speed_kn: f64) -> (Ship, RollModel) {
        let text = include_str!("../../ships/coaster45.toml")
            .replace("speed_kn = 0.0", &format!("speed_kn = {speed_kn}"))
            .replacen("[waves]", &format!("[waves]\n{extra_waves}"), 1)
            .replace("heading_deg = 90.0", "");
        let ship = crate::ship::parse_str(&text, "coaster45.toml").expect("valid ship");
        let model = RollModel::build(&ship).expect("valid model");
        (ship, model)
    }

    #[test]
    fn at_zero_speed_a_heading_is_the_beam_sea_at_a_lower_height() {
        // The equation at (H, 30 deg) is the beam-sea equation at H f,
        // f = sin(30 deg) sin(X)/X S(k, 30 deg) / S(k, 90 deg) (X = k Lwl cos(30 deg) / 2, the
        // ship-length factor; S the short-wave factor): the same omega_e, damping and restoring,
        // and M0 equal to the last bits (1e-15). The 8 s wave is shorter than the 45 m coaster's
        // resonant one (8.22 s), so S < 1 and the ratio (0.997) is not 1.
        let (_, beam) = coaster("heading_deg = 90.0\nperiod_s = 8.0", 0.0);
        let (_, oblique) = coaster("heading_deg = 30.0\nperiod_s = 8.0", 0.0);
        let mu = PI / 6.0;
        let k = (2.0 * PI / 8.0f64).powi(2) / crate::G;
        let e = &beam.excitation;
        let ratio = e.short_wave_at(k, mu) / e.short_wave_at(k, PI / 2.0);
        assert!((ratio - 1.0).abs() > 1e-3, "{ratio}");
        let f = mu.sin() * crate::roll::wave_slope::length_factor(k, 45.0, mu) * ratio;
        assert!((f - e.heading_factor(2.0 * PI / 8.0, mu)).abs() < 1e-15);
        let (b, o) = (
            beam.equation(crate::roll::Which::Real, f),
            oblique.equation(crate::roll::Which::Real, 1.0),
        );
        assert_eq!(b.omega.to_bits(), o.omega.to_bits());
        assert_eq!((b.b1, b.b2), (o.b1, o.b2));
        assert_eq!(b.gz, o.gz);
        assert!((o.m0 / b.m0 - 1.0).abs() < 1e-15, "{} {}", o.m0, b.m0);
        // At speed the heading also moves the encounter frequency: no rescaling.
        let (_, fast) = coaster("heading_deg = 30.0\nperiod_s = 8.0", 8.0);
        assert!(fast.equation(crate::roll::Which::Real, 1.0).omega < 0.99 * b.omega);
    }

    #[test]
    fn every_sea_component_meets_the_ship_at_its_own_encounter_frequency() {
        // Head seas at 10 kn: omega_e,j = omega_j + omega_j^2 / g U for each component.
        let (ship, model) = coaster(
            "heading_deg = 150.0\nspectrum = \"jonswap\"\ncomponents = 30",
            10.0,
        );
        let sea = crate::roll::seaway::Sea::new(&ship, &model, 2.0).unwrap();
        let u = 10.0 * KNOT;
        let waves = crate::roll::sea::synthesis::components(
            &sea.unit,
            sea.band,
            sea.components,
            sea.seed,
            0,
        );
        let moments = sea.moment(&model, 2.0, 0);
        for (w, m) in waves.iter().zip(&moments) {
            let expected =
                (w.omega - w.omega * w.omega / crate::G * u * (150f64).to_radians().cos()).abs();
            assert!((m.omega - expected).abs() < 1e-12 * expected);
            assert!(m.omega > w.omega);
        }
    }
}
