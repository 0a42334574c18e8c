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

/// The closeness tolerance of the MSC.1/Circ.1228 4.2.3 screens when neither `--screen-tolerance`
/// nor `polar.screen_tolerance` gives one: T_E counts as "close to" T_R (or T_R / 2) within this
/// fraction of it. The circular gives no number; 0.15 is capsize's choice (docs/method.md 11.2:
/// the band in which a linear roll response at a damping ratio of 0.087 exceeds half its resonant
/// amplitude, 1 +- sqrt(3) zeta, and the first-order width of the principal parametric region
/// 2 omega_n (1 +- h/4) at a restoring variation h = 0.6).
pub const DEFAULT_SCREEN_TOLERANCE: f64 = 0.15;

/// The numbers of MSC.1/Circ.1228 (Revised guidance to the master for avoiding dangerous
/// situations in adverse weather and sea conditions), paragraphs 4.2.1 to 4.2.3, as written there.
/// They flag a case, they do not change the computed limit.
pub mod circ1228 {
    /// 4.2.1: surf-riding and broaching-to may occur for 135 deg < alpha < 225 deg (strict),
    /// alpha the encounter angle (0 deg head seas).
    pub const SURF_ALPHA_DEG: [f64; 2] = [135.0, 225.0];
    /// 4.2.1: ... when V > 1.8 sqrt(L) / cos(180 deg - alpha), V in knots, L = L_pp in m.
    pub const SURF_KNOTS_PER_SQRT_M: f64 = 1.8;
    /// 4.2.2: average wave length larger than 0.8 L.
    pub const HIGH_WAVE_LENGTH_OVER_L: f64 = 0.8;
    /// 4.2.2: significant wave height larger than 0.04 L.
    pub const HIGH_WAVE_HEIGHT_OVER_L: f64 = 0.04;
    /// 4.2.2: T_E "nearly equal to double (i.e. about 1.8-3.0 times)" the wave period T_W.
    pub const HIGH_WAVE_PERIOD_RATIO: [f64; 2] = [1.8, 3.0];
}

/// MSC.1/Circ.1228's encounter angle alpha, deg in [0, 360): 0 head seas, 90 seas from
/// starboard, 180 following seas. capsize's heading mu (0 following, 90 beam seas from
/// starboard, 180 head seas) maps to alpha = 180 - mu (mod 360).
pub fn encounter_angle_deg(mu_deg: f64) -> f64 {
    (180.0 - mu_deg).rem_euclid(360.0)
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

/// What one (speed, heading) is screened with.
#[derive(Debug, Clone, Copy)]
pub struct ScreenInput {
    /// Frequency of the regular wave, or of the spectral peak of an irregular sea, rad/s: its
    /// encounter period is T_E of 4.2.3.
    pub omega: f64,
    /// Frequency of the wave of period T_W and of "average wave length" of 4.2.2, rad/s: the
    /// regular wave itself, or 2 pi / T_z (zero-crossing period) of an irregular sea.
    pub mean_omega: f64,
    /// Heading mu, deg (0 following, 90 beam from starboard, 180 head seas).
    pub heading_deg: f64,
    /// Ship speed, m/s.
    pub speed: f64,
    /// Length between perpendiculars, m (L of Circ.1228).
    pub lpp: f64,
    /// Waterline length, m (the ship-length factor).
    pub lwl: f64,
    /// Natural roll period T_R, s.
    pub t_roll: f64,
    /// Closeness tolerance of 4.2.3 (fraction, 0 < tol < 1).
    pub tolerance: f64,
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
    /// MSC.1/Circ.1228 encounter angle alpha = 180 - mu (mod 360), deg (0 head seas).
    pub encounter_angle_deg: f64,
    /// T_W of 4.2.2: the regular wave's period, or the zero-crossing period T_z of the sea, s.
    pub mean_wave_period_s: f64,
    /// The average wave length of 4.2.2 (g T_W^2 / (2 pi), deep water) over L_pp.
    pub mean_wave_length_over_lpp: f64,
    /// T_E / T_W of 4.2.2: the encounter period of the T_W wave over T_W.
    pub encounter_over_mean_wave_period: f64,
    /// 4.2.1 speed 1.8 sqrt(L) / cos(180 - alpha), kn, inside 135 < alpha < 225 (else `None`).
    pub surf_riding_speed_kn: Option<f64>,
    /// The height (H, or Hs of an irregular sea) at which 4.2.2 is screened, m: the row's
    /// limiting height, or the largest height studied where no limit was found.
    pub screened_height_m: Option<f64>,
    /// Closeness tolerance used for 4.2.3 (capsize's choice, not the circular's).
    pub screen_tolerance: f64,
    /// 4.2.3 synchronous rolling: T_E within the tolerance of T_R. The 1-DOF model computes
    /// this resonance; the flag marks the danger, not a model limit.
    pub synchronous_roll: bool,
    /// 4.2.3 parametric rolling: T_E within the tolerance of T_R / 2 (without a righting lever
    /// in waves the roll equation cannot say whether parametric roll develops; with one the
    /// basins include it).
    pub parametric_roll: bool,
    /// 4.2.1 surf-riding and broaching-to (outside a roll-only model).
    pub surf_riding: bool,
    /// 4.2.2 successive high-wave attack at the screened height (loss of stability on crests
    /// is outside this model).
    pub high_wave_attack: bool,
    /// The row's roll equation has the righting lever in waves (`[geometry]` or
    /// `[gz_in_waves]`): parametric roll is then inside the model (written only when set).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub wave_lever: bool,
}

/// Screen one case against MSC.1/Circ.1228 4.2.1 and 4.2.3; 4.2.2 needs the wave height and is
/// completed by [`Screening::at_height`] (until then it is `false`).
pub fn screen(c: &ScreenInput) -> Screening {
    use circ1228::*;
    let mu = c.heading_deg.to_radians();
    let k = c.omega * c.omega / crate::G;
    let signed = c.omega - k * c.speed * mu.cos();
    let we = signed.abs();
    let te = 2.0 * std::f64::consts::PI / we;
    let lambda = 2.0 * std::f64::consts::PI / k;
    let ratio = c.t_roll / te;
    // 4.2.3: T_E close to T_R, or to T_R / 2, as a fraction of the target period.
    let close = |target: f64| (te / target - 1.0).abs() <= c.tolerance;
    // 4.2.1 with the circular's alpha and its strict bounds.
    let alpha = encounter_angle_deg(c.heading_deg);
    let surf_speed = (SURF_ALPHA_DEG[0] < alpha && alpha < SURF_ALPHA_DEG[1])
        .then(|| SURF_KNOTS_PER_SQRT_M * c.lpp.sqrt() / (180.0 - alpha).to_radians().cos());
    let surf = surf_speed.is_some_and(|v| c.speed / KNOT > v);
    // 4.2.2's wave: T_W and the deep-water length of that period.
    let km = c.mean_omega * c.mean_omega / crate::G;
    let tw = 2.0 * std::f64::consts::PI / c.mean_omega;
    let wem = (c.mean_omega - km * c.speed * mu.cos()).abs();
    Screening {
        encounter_frequency_rad_s: we,
        encounter_period_s: te,
        overtaking: signed <= 0.0,
        beam_slope_factor: mu.sin(),
        length_factor: crate::roll::wave_slope::length_factor(k, c.lwl, mu),
        short_wave_ratio: 1.0,
        froude_number: c.speed / (crate::G * c.lpp).sqrt(),
        wave_length_over_lpp: lambda / c.lpp,
        roll_over_encounter_period: ratio,
        encounter_angle_deg: alpha,
        mean_wave_period_s: tw,
        mean_wave_length_over_lpp: 2.0 * std::f64::consts::PI / km / c.lpp,
        encounter_over_mean_wave_period: (2.0 * std::f64::consts::PI / wem) / tw,
        surf_riding_speed_kn: surf_speed,
        screened_height_m: None,
        screen_tolerance: c.tolerance,
        synchronous_roll: close(c.t_roll),
        parametric_roll: close(c.t_roll / 2.0),
        surf_riding: surf,
        high_wave_attack: false,
        wave_lever: false,
    }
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

    /// 4.2.2 at wave height `height` (H of a regular wave, Hs of an irregular sea), m, for a
    /// ship of length `lpp`: average wave length > 0.8 L, height > 0.04 L and T_E within
    /// 1.8-3.0 T_W (both ends included: "about").
    pub fn at_height(mut self, height: Option<f64>, lpp: f64) -> Screening {
        use circ1228::*;
        self.screened_height_m = height;
        let r = self.encounter_over_mean_wave_period;
        self.high_wave_attack = height.is_some_and(|h| h > HIGH_WAVE_HEIGHT_OVER_L * lpp)
            && self.mean_wave_length_over_lpp > HIGH_WAVE_LENGTH_OVER_L
            && (HIGH_WAVE_PERIOD_RATIO[0]..=HIGH_WAVE_PERIOD_RATIO[1]).contains(&r);
        self
    }

    /// A screen whose mechanism is outside the 1-DOF roll model fired (4.2.1, 4.2.2 or the
    /// parametric case of 4.2.3 without the lever in waves; synchronous rolling is the
    /// resonance the model computes, and with the lever in waves so is parametric roll).
    pub fn outside_model(&self) -> bool {
        (self.parametric_roll && !self.wave_lever) || self.surf_riding || self.high_wave_attack
    }

    /// The names of the screens that fire, in the order of the CSV columns.
    pub fn fired(&self) -> Vec<&'static str> {
        [
            (self.synchronous_roll, "synchronous roll"),
            (self.parametric_roll, "parametric roll"),
            (self.surf_riding, "surf-riding"),
            (self.high_wave_attack, "high-wave attack"),
        ]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect()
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
    /// How far the limit can move with the grid, m (docs/method.md, "Resolution of a limit";
    /// the beam case's divided by |M0/M0b| for a rescaled row); `None` without a limit or in an
    /// irregular sea.
    pub limit_uncertainty_m: Option<f64>,
    /// The limit (for a rescaled heading, the beam limit it comes from) is unresolved: its
    /// uncertainty exceeds half of it ([`crate::study::limit::unresolved`]), so no verdict is
    /// read from the row (the note says so).
    pub limit_unresolved: bool,
    /// The wave slope k H / 2 of the limit, deg (k_p Hs / 2 in an irregular sea; docs/method.md 3.3).
    pub wave_slope_deg: Option<f64>,
    /// How it was found.
    pub method: Method,
    /// False where the 1-DOF model is flagged not valid or has nothing to say.
    pub model_valid: bool,
    /// In words.
    pub note: String,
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
        let bit = |b: bool| if b { "1" } else { "0" };
        format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\",{}",
            num(self.speed_kn),
            num(self.heading_deg),
            num(s.encounter_frequency_rad_s),
            num(s.encounter_period_s),
            num(s.beam_slope_factor),
            num(s.length_factor),
            num(s.short_wave_ratio),
            num(s.froude_number),
            num(s.wave_length_over_lpp),
            num(s.roll_over_encounter_period),
            opt(self.limiting_height_m),
            opt(self.wave_slope_deg),
            self.wave_slope_deg.map_or(String::new(), |v| {
                u8::from(crate::roll::wave_slope::in_linear_range(v)).to_string()
            }),
            method,
            num(s.encounter_angle_deg),
            num(s.mean_wave_period_s),
            num(s.mean_wave_length_over_lpp),
            num(s.encounter_over_mean_wave_period),
            opt(s.surf_riding_speed_kn),
            opt(s.screened_height_m),
            num(s.screen_tolerance),
            bit(s.synchronous_roll),
            bit(s.parametric_roll),
            bit(s.surf_riding),
            bit(s.high_wave_attack),
            self.model_valid,
            self.note.replace('"', "'"),
            opt(self.limit_uncertainty_m)
        )
    }
}

/// The header of `polar.csv`.
pub const CSV_HEADER: &str = "speed_kn,heading_deg,encounter_frequency_rad_s,encounter_period_s,beam_slope_factor,length_factor,short_wave_ratio,froude_number,wave_length_over_lpp,roll_over_encounter_period,limiting_height_m,wave_slope_deg,linear_range,method,encounter_angle_deg,mean_wave_period_s,mean_wave_length_over_lpp,encounter_over_mean_wave_period,surf_riding_speed_kn,screened_height_m,screen_tolerance,synchronous_roll,parametric_roll,surf_riding,high_wave_attack,model_valid,note,limit_uncertainty_m";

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

/// The limit of one case: the height and its uncertainty, m, and the warnings of its assessment
/// (a run shorter than an encounter period, the limit's resolution and wave slope, ...).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaseLimit {
    pub limit: Option<f64>,
    pub uncertainty: Option<f64>,
    pub warnings: Vec<String>,
}

/// The limiting height of one built case and its uncertainty, m: the limit search in regular
/// waves (to the breaking height) with the resolution estimate of `assess` (docs/method.md,
/// "Resolution of a limit"), the interpolated first crossing of the configured heights in an
/// irregular sea (no uncertainty: no search); with the assessment's warnings.
pub fn limit_of(
    ship: &Ship,
    model: &RollModel,
    cache: &mut BasinCache,
    monitor: &dyn Monitor,
    tolerance: f64,
) -> Result<CaseLimit> {
    let a = assess::assess(
        ship,
        model,
        cache,
        monitor,
        Some(SearchSettings { tolerance }),
    )?;
    let limit = a.survivability.limiting_height;
    let uncertainty = a
        .search
        .as_ref()
        .and_then(|s| s.limit_uncertainty_m)
        .filter(|_| limit.is_some());
    Ok(CaseLimit {
        limit,
        uncertainty,
        warnings: a.warnings,
    })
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

/// The note of a row; `wave_lever` when the row's roll equation has the righting lever in
/// waves (`[geometry]` or `[gz_in_waves]`), so parametric roll is in its basins.
pub fn note_of(
    s: &Screening,
    method: Method,
    limit: Option<f64>,
    slope: Option<f64>,
    irregular: bool,
    wave_lever: bool,
) -> String {
    let mut parts: Vec<String> = Vec::new();
    if let Some(v) = slope.filter(|v| !crate::roll::wave_slope::in_linear_range(*v)) {
        parts.push(format!(
            "at the limit {}",
            crate::roll::wave_slope::slope_note(v)
        ));
    }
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
    let tol = 100.0 * s.screen_tolerance;
    if s.synchronous_roll {
        parts.push(format!(
            "MSC.1/Circ.1228 4.2.3 synchronous rolling: T_E = {:.2} s within {tol:.0} % (capsize's tolerance) of T_R = {:.2} s; this is the roll resonance the 1-DOF model computes",
            s.encounter_period_s,
            s.encounter_period_s * s.roll_over_encounter_period
        ));
    }
    if s.parametric_roll {
        parts.push(format!(
            "MSC.1/Circ.1228 4.2.3 parametric rolling: T_E = {:.2} s within {tol:.0} % (capsize's tolerance) of T_R/2 = {:.2} s (lambda/L = {:.2}); {}",
            s.encounter_period_s,
            s.encounter_period_s * s.roll_over_encounter_period / 2.0,
            s.wave_length_over_lpp,
            if wave_lever {
                "the righting lever in waves is in this row's roll equation (docs/method.md, \"Restoring in waves\"), so its basins include parametric roll (tuned to the mean GM in the wave, which can lie away from the calm T_R/2)"
            } else {
                "no righting lever in waves applies to this row (the file gives none, `[geometry]` or `[gz_in_waves]`; the sea is irregular; or the table's wave is not this row's), so the roll equation cannot say whether parametric roll develops"
            }
        ));
    }
    if s.surf_riding {
        parts.push(format!(
            "MSC.1/Circ.1228 4.2.1 surf-riding and broaching-to: alpha = {:.1} deg in (135, 225) and V above 1.8 sqrt(L)/cos(180 - alpha) = {:.2} kn (Fn = {:.3}); surge and yaw are outside the roll-only model",
            s.encounter_angle_deg,
            s.surf_riding_speed_kn.unwrap_or(f64::NAN),
            s.froude_number
        ));
    }
    if s.high_wave_attack {
        parts.push(format!(
            "MSC.1/Circ.1228 4.2.2 successive high-wave attack: {} = {:.2} m > 0.04 L, mean wave length {:.2} L > 0.8 L, T_E/T_W = {:.2} in 1.8-3.0; the ship stays long on crests, where its GZ is reduced, which the 1-DOF model (GZ of calm water) does not contain",
            if irregular { "Hs" } else { "H" },
            s.screened_height_m.unwrap_or(f64::NAN),
            s.mean_wave_length_over_lpp,
            s.encounter_over_mean_wave_period
        ));
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A 45 m ship (L_pp = L_wl) with T_R = 8.2 s, screened at the default tolerance.
    fn case(omega: f64, heading_deg: f64, speed: f64) -> ScreenInput {
        ScreenInput {
            omega,
            mean_omega: omega,
            heading_deg,
            speed,
            lpp: 45.0,
            lwl: 45.0,
            t_roll: 8.2,
            tolerance: DEFAULT_SCREEN_TOLERANCE,
        }
    }

    #[test]
    fn encounter_frequency_follows_the_deep_water_formula() {
        // omega = 0.8 rad/s, U = 5 m/s, head seas: omega_e = 0.8 + 0.8^2/9.81 * 5 (Lloyd 1989).
        let s = screen(&case(0.8, 180.0, 5.0));
        let we = 0.8 + 0.64 / crate::G * 5.0;
        assert!((s.encounter_frequency_rad_s - we).abs() < 1e-15);
        assert!((s.encounter_period_s - 2.0 * PI / we).abs() < 1e-12);
        assert!(s.beam_slope_factor.abs() < 1e-15);
        // Beam seas: no Doppler shift, full slope.
        let s = screen(&case(0.8, 90.0, 5.0));
        assert!((s.encounter_frequency_rad_s - 0.8).abs() < 1e-15);
        assert_eq!(s.beam_slope_factor, 1.0);
    }

    #[test]
    fn circ1228_encounter_angle_counts_from_head_seas() {
        // Circ.1228: alpha = 0 head seas, 90 seas from starboard; capsize: mu = 0 following,
        // 90 starboard beam, 180 head, 270 port beam. Exact for whole degrees.
        for (mu, alpha) in [
            (180.0, 0.0),
            (90.0, 90.0),
            (0.0, 180.0),
            (270.0, 270.0),
            (45.0, 135.0),
            (315.0, 225.0),
            (30.0, 150.0),
        ] {
            assert_eq!(encounter_angle_deg(mu), alpha, "mu = {mu}");
        }
    }

    #[test]
    fn circ1228_4_2_1_surf_riding_strict_sector_and_speed_rule() {
        // 4.2.1: 135 < alpha < 225 deg (strict) and V > 1.8 sqrt(L) / cos(180 - alpha) kn,
        // L = L_pp = 45 m: 1.8 sqrt(45) = 12.075 kn in following seas (alpha = 180).
        let v0 = 1.8 * 45f64.sqrt();
        assert!((v0 - 12.0748).abs() < 1e-4);
        let at = |mu: f64, kn: f64| screen(&case(0.5, mu, kn * KNOT));
        // Following seas: just above and just below the rule (0.1 % either side).
        assert!(at(0.0, 1.001 * v0).surf_riding);
        assert!(!at(0.0, 0.999 * v0).surf_riding);
        assert!((at(0.0, 10.0).surf_riding_speed_kn.unwrap() - v0).abs() < 1e-12);
        // alpha = 150 deg (mu = 30): V > 1.8 sqrt(L) / cos 30 deg = 13.943 kn.
        let v30 = v0 / (30f64).to_radians().cos();
        assert!((v30 - 13.9428).abs() < 1e-4);
        assert!(at(30.0, 1.001 * v30).surf_riding);
        assert!(!at(30.0, 0.999 * v30).surf_riding);
        // The same on the port side, alpha = 210 deg (mu = 330).
        assert!(at(330.0, 1.001 * v30).surf_riding);
        assert!(!at(330.0, 0.999 * v30).surf_riding);
        // The bounds are strict: alpha = 135 (mu = 45) and 225 (mu = 315) never flag, however fast;
        // 0.01 deg inside they do at a speed above 1.8 sqrt(L) / cos(44.99 deg) = 17.07 kn.
        for mu in [45.0, 315.0] {
            let s = at(mu, 100.0);
            assert!(
                !s.surf_riding && s.surf_riding_speed_kn.is_none(),
                "mu = {mu}"
            );
        }
        assert!(at(44.99, 17.1).surf_riding);
        assert!(!at(44.99, 17.0).surf_riding);
        assert!(at(315.01, 17.1).surf_riding);
        // Beam and head seas never.
        assert!(!at(90.0, 100.0).surf_riding && !at(180.0, 100.0).surf_riding);
    }

    #[test]
    fn circ1228_4_2_2_high_wave_attack_needs_length_height_and_period_band() {
        // 4.2.2: average wave length > 0.8 L, significant height > 0.04 L, T_E about 1.8-3.0 T_W.
        // L = 45 m: lambda > 36 m, H > 1.8 m. Following seas, lambda = 45 m (T_W = 5.368 s),
        // speed chosen for T_E / T_W = r: omega_e = omega / r = omega - k U, U = omega (1 - 1/r) / k.
        let g = crate::G;
        let lpp = 45.0;
        let omega_of = |lambda: f64| (2.0 * PI * g / lambda).sqrt();
        let speed_for = |omega: f64, r: f64| omega * (1.0 - 1.0 / r) / (omega * omega / g);
        let at = |lambda: f64, r: f64, h: f64| {
            let w = omega_of(lambda);
            screen(&case(w, 0.0, speed_for(w, r))).at_height(Some(h), lpp)
        };
        let s = at(45.0, 2.4, 2.0);
        assert!((s.encounter_over_mean_wave_period - 2.4).abs() < 1e-12);
        assert!((s.mean_wave_length_over_lpp - 1.0).abs() < 1e-12);
        assert!(s.high_wave_attack);
        // The band 1.8-3.0 (ends included, "about"): 0.1 % inside is flagged, 1 % outside either end is not flagged.
        assert!(at(45.0, 1.8 * 1.001, 2.0).high_wave_attack);
        assert!(at(45.0, 3.0 * 0.999, 2.0).high_wave_attack);
        assert!(!at(45.0, 1.8 * 0.99, 2.0).high_wave_attack);
        assert!(!at(45.0, 3.0 * 1.01, 2.0).high_wave_attack);
        // Height: 0.04 L = 1.8 m is strict.
        assert!(at(45.0, 2.4, 1.8 * 1.001).high_wave_attack);
        assert!(!at(45.0, 2.4, 1.8).high_wave_attack);
        // Wave length: 0.8 L = 36 m is strict.
        assert!(at(36.0 * 1.001, 2.4, 2.0).high_wave_attack);
        assert!(!at(36.0 * 0.999, 2.4, 2.0).high_wave_attack);
        // No height known: not flagged. Beam seas: T_E = T_W, never.
        let w = omega_of(45.0);
        assert!(
            !screen(&case(w, 0.0, speed_for(w, 2.4)))
                .at_height(None, lpp)
                .high_wave_attack
        );
        assert!(
            !screen(&case(w, 90.0, 5.0))
                .at_height(Some(3.0), lpp)
                .high_wave_attack
        );
        // An irregular sea screens the T_z wave (mean_omega), not the peak: the same speed with a
        // peak 1.3 times longer in period still flags through its T_z wave.
        let mut c = case(w / 1.3, 0.0, speed_for(w, 2.4));
        c.mean_omega = w;
        let s = screen(&c).at_height(Some(2.0), lpp);
        assert!(s.high_wave_attack && (s.encounter_over_mean_wave_period - 2.4).abs() < 1e-12);
    }

    #[test]
    fn circ1228_4_2_3_synchronous_and_parametric_at_every_heading() {
        // 4.2.3: synchronous rolling when T_E is close to T_R, parametric rolling when close to
        // T_R / 2, in following, quartering, head, bow and beam seas; no lambda/L condition.
        // T_R = 8.2 s, tolerance 15 % (capsize's): T_E in [6.97, 9.43] s, or [3.485, 4.715] s.
        let g = crate::G;
        let tol = DEFAULT_SCREEN_TOLERANCE;
        // The wave frequency that meets the ship at encounter period te at heading mu, speed u
        // (the root of omega - omega^2 U cos(mu) / g = 2 pi / te closest to 2 pi / te).
        let omega_for = |te: f64, mu: f64, u: f64| {
            let we = 2.0 * PI / te;
            let c = u * mu.to_radians().cos() / g;
            if c.abs() < 1e-12 {
                we
            } else {
                (1.0 - (1.0 - 4.0 * c * we).sqrt()) / (2.0 * c)
            }
        };
        for mu in [0.0, 30.0, 90.0, 150.0, 180.0] {
            // 1.5 m/s: in following seas the fastest encounter is g / (4 U) = 1.64 rad/s, T_E = 3.84 s.
            for u in [0.0, 1.5] {
                let at = |te: f64| {
                    let s = screen(&case(omega_for(te, mu, u), mu, u));
                    assert!(
                        (s.encounter_period_s / te - 1.0).abs() < 1e-9,
                        "{mu} {u} {te}"
                    );
                    s
                };
                let s = at(8.2);
                assert!(s.synchronous_roll && !s.parametric_roll, "{mu} {u}");
                let s = at(4.1);
                assert!(s.parametric_roll && !s.synchronous_roll, "{mu} {u}");
                // The tolerance's edges, 0.1 % inside and outside.
                assert!(at(8.2 * (1.0 + 0.999 * tol)).synchronous_roll);
                assert!(!at(8.2 * (1.0 + 1.001 * tol)).synchronous_roll);
                assert!(at(8.2 * (1.0 - 0.999 * tol)).synchronous_roll);
                assert!(!at(8.2 * (1.0 - 1.001 * tol)).synchronous_roll);
                assert!(at(4.1 * (1.0 + 0.999 * tol)).parametric_roll);
                assert!(!at(4.1 * (1.0 + 1.001 * tol)).parametric_roll);
                // Between the two (6 s): neither.
                let s = at(6.0);
                assert!(!s.synchronous_roll && !s.parametric_roll);
            }
        }
        // Parametric at any lambda/L (here a wave of 4.1 s in beam seas: lambda = 26 m = 0.58 L).
        let s = screen(&case(2.0 * PI / 4.1, 90.0, 0.0));
        assert!(s.parametric_roll && (s.wave_length_over_lpp - 0.5833).abs() < 1e-3);
        // A tighter user tolerance: 5 % leaves T_E = 8.9 s (8.5 % off) unflagged.
        let mut c = case(2.0 * PI / 8.9, 90.0, 0.0);
        assert!(screen(&c).synchronous_roll);
        c.tolerance = 0.05;
        assert!(!screen(&c).synchronous_roll);
        // Synchronous rolling is the model's own resonance; the others are outside it.
        assert!(!screen(&c).outside_model());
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
            beam.equation(crate::roll::Which::Real, f).unwrap(),
            oblique.equation(crate::roll::Which::Real, 1.0).unwrap(),
        );
        assert_eq!(b.omega.to_bits(), o.omega.to_bits());
        assert_eq!((b.b1, b.b2), (o.b1, o.b2));
        assert_eq!(b.gz, o.gz);
        assert!((o.m0 / b.m0 - 1.0).abs() < 1e-15, "{} {}", o.m0, b.m0);
        // At speed the heading also moves the encounter frequency: no rescaling.
        let (_, fast) = coaster("heading_deg = 30.0\nperiod_s = 8.0", 8.0);
        assert!(fast.equation(crate::roll::Which::Real, 1.0).unwrap().omega < 0.99 * b.omega);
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
