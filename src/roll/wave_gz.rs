//! Restoring in waves (docs/method.md, "Restoring in waves"): the sources of the roll equation's
//! [`WaveRestoring`] in head, following and oblique regular seas, and the linear
//! parametric-roll (Mathieu) quantities printed beside it.
//!
//! Two sources. A `[gz_in_waves]` table (GZ with the crest and with the trough amidships on one
//! wave) gives GZ(phi, t) = GZ(phi) + (H / H_w) [(mean(phi) - GZ(phi)) + half(phi) cos(theta)];
//! a `[geometry]` hull is balanced quasi-statically on the wave at evenly spaced crest positions
//! over one wave length along the ship. Either way the change of GZ is fitted per phase with the
//! calm fit's odd degree, and the same change applies to the real and the IMO minimum ship.

use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use rayon::prelude::*;
use serde::Serialize;

use super::equation::WaveRestoring;
use super::excitation::Excitation;
use crate::hull::{self, Loading, Wave};
use crate::ship::gz_in_waves::{GzInWaves, fit_degree};
use crate::ship::{GzInput, Ship};
use crate::stability::gz::{GzCurve, least_squares_odd};
use crate::{Result, input_err};

/// Crest positions over one wave length of a `[geometry]` hull, evenly spaced in phase: enough
/// for the trigonometric interpolant to follow the sharp GM change of a crest passing a
/// flared bow (harmonics up to the 7th), at 16 balances per heel.
pub const CREST_SAMPLES: usize = 16;

/// Phases of a `[gz_in_waves]` table: its lever is a + b cos(theta), which the interpolant of
/// M >= 3 evenly spaced samples reproduces exactly; four keep the crest and trough as samples.
pub const TABLE_SAMPLES: usize = 4;

/// How closely the wave of a `[gz_in_waves]` table must match the case's wave along the ship
/// (relative difference of the lengths).
pub const WAVE_LENGTH_TOLERANCE: f64 = 0.01;

/// |cos(mu)| below which the sea is beam: no wave runs along the ship.
const BEAM_COS: f64 = 1e-9;

/// Whether a regular wave at heading `heading` (rad) runs along the ship, so that a restoring
/// in waves applies: every heading but beam seas.
pub fn along_ship(heading: f64) -> bool {
    heading.cos().abs() >= BEAM_COS
}

/// |cos(mu)| above which the sea is head or following (within 1e-6 rad of 0 or 180 deg).
const ALONG_COS: f64 = 1.0 - 5e-13;

/// Said wherever the parametric-roll quantities are printed.
pub const NO_RULES_NOTE: &str = "the regulatory check (MSC.1/Circ.1627 Level 1 for pure loss of stability and parametric roll) is not included: these are the physical quantities only";

/// The restoring in waves of one ship and wave case: where it comes from, and the change of
/// GZ per wave height, computed on demand and kept (the same height asked again costs nothing).
#[derive(Debug, Clone, Serialize)]
pub struct WaveGzModel {
    /// `"gz_in_waves"` (the table) or `"geometry"` (the hull).
    pub source: &'static str,
    /// How the change of GZ is obtained, in words.
    pub description: String,
    /// Length of the wave along the ship lambda / |cos mu|, m.
    #[serde(rename = "wave_length_along_ship_m")]
    pub length_along: f64,
    /// `"aft"` or `"forward"`: where the crests move along the ship.
    pub crests_move: &'static str,
    /// Phase samples M of one encounter period.
    pub phase_samples: usize,
    /// The encounter phase omega_e t (rad) at which a crest is amidships: -pi/2 (a quarter
    /// encounter period before t = 0) where the equation has a wave moment, whose peak
    /// M0 cos(omega_e t) at t = 0 is that of the wave slope amidships, a quarter period after
    /// the elevation's ([`crest_phase`]); 0 in head and following seas without one, where only
    /// the lever varies and t = 0 is put at the crest.
    #[serde(rename = "crest_amidships_phase_rad")]
    pub crest_phase: f64,
    /// Heels of the fit of the change of GZ, rad (up to the calm phi_v).
    #[serde(rename = "fit_heels_rad")]
    pub heels: Vec<f64>,
    /// Odd degree of that fit.
    pub fit_degree: usize,
    #[serde(skip)]
    kind: Kind,
    #[serde(skip)]
    cache: Cache,
}

/// One phase sample: dGZ coefficients, GM on the wave (m), and the change of GZ they were
/// fitted to on the model's heels (m).
type Sample = (Vec<f64>, f64, Vec<f64>);

/// The cases computed so far, by the bits of their wave height (shared by the model's clones).
type Cache = Arc<Mutex<Vec<(u64, Arc<WaveCase>)>>>;

#[derive(Debug, Clone)]
enum Kind {
    /// dGZ coefficients at the table's height: the mean change a and the half difference b.
    Table {
        height: f64,
        mean: Vec<f64>,
        half: Vec<f64>,
        raw: (Vec<f64>, Vec<f64>),
    },
    /// The hull on the wave; `calm` is its GZ on `heels` and `gm_calm` its GM in calm water
    /// with the same loading and trim rule.
    Hull {
        hull: Arc<hull::Hull>,
        loading: Loading,
        calm: Vec<f64>,
        gm_calm: f64,
        x_mid: f64,
        sign: f64,
    },
}

/// The change of GZ at one wave height.
#[derive(Debug, Clone, Serialize)]
pub struct WaveCase {
    /// Wave height, m.
    pub wave_height_m: f64,
    /// The roll equation's change of GZ.
    pub restoring: WaveRestoring,
    /// GM in the wave at each phase sample, m (the hull's own, as `capsize gz` prints it, or the
    /// calm GM plus the fitted slope of the table's change).
    pub gm_m: Vec<f64>,
    /// Largest difference between the fitted change of GZ and the change it was fitted to, over
    /// the phase samples and heels, m.
    pub fit_max_residual_m: f64,
}

impl WaveCase {
    /// Smallest GM over the phases, m.
    pub fn gm_min_m(&self) -> f64 {
        self.gm_m.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Largest GM over the phases, m.
    pub fn gm_max_m(&self) -> f64 {
        self.gm_m.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The encounter phase omega_e t (rad) at which a wave crest is amidships, at heading `heading`
/// (rad), `user_moment` when the file gives the moment (`waves.excitation_per_height`);
/// docs/method.md 14.1, *Phase*. With mu = 90 deg a sea from starboard (the wave runs towards
/// (cos mu, -sin mu); x forward, y to starboard) and the roll positive starboard down, the
/// moment W GM r alpha follows the beam slope alpha = -d(zeta)/dy, so the M0 cos(omega_e t) of
/// 3.3 (M0 = W GM r k a sin(mu) sin(X)/X) is that of the wave zeta = a sin(k (x cos mu -
/// y sin mu) - omega_e t): amidships zeta = -a sin(omega_e t), the crest at omega_e t = -pi/2,
/// on either side and for either sign of sin(X)/X (M0 carries those). Head and following seas
/// without a moment: 0, the crest at t = 0 (nothing else fixes the time origin there).
pub fn crest_phase(heading: f64, user_moment: bool) -> f64 {
    if heading.cos().abs() >= ALONG_COS && !user_moment {
        0.0
    } else {
        -0.5 * PI
    }
}

/// By how many of `m` phase samples the lever's samples, taken at omega_e t = 2 pi j / m, lie
/// ahead of the crest positions counted from a crest amidships (`crest_phase` 0 or -pi/2:
/// sample j is crest position j + m/4, exact for m a multiple of 4).
fn sample_shift(crest_phase: f64, m: usize) -> usize {
    if crest_phase == 0.0 { 0 } else { m / 4 }
}

const _: () = assert!(CREST_SAMPLES.is_multiple_of(4) && TABLE_SAMPLES.is_multiple_of(4));

/// The restoring in waves of `ship` in the regular wave of `e`, with `real` the real ship's calm
/// curve and `reach` the larger phi_v of the two ships (the heels of the fit). `None` in beam
/// seas and irregular seas (then
/// calm restoring, with a warning where a source was given) and for a ship with neither source.
pub(super) fn resolve(
    ship: &Ship,
    real: &GzCurve,
    reach: f64,
    e: &Excitation,
    warnings: &mut Vec<String>,
) -> Result<Option<WaveGzModel>> {
    let table = ship.gz_in_waves.as_ref();
    let cos = e.heading.cos();
    if table.is_none() && (ship.geometry.is_none() || !along_ship(e.heading)) {
        return Ok(None);
    }
    let what = if table.is_some() {
        "`[gz_in_waves]`"
    } else {
        "the hull's GZ in waves"
    };
    if ship.waves.spectrum.is_irregular() {
        warnings.push(format!(
            "restoring in waves: {what} is not used in an irregular sea, whose waves have no one length; the calm-water lever is used (docs/method.md, \"Restoring in waves\")"
        ));
        return Ok(None);
    }
    if !along_ship(e.heading) {
        warnings.push(format!(
            "restoring in waves: {what} is not used in beam seas (`waves.heading_deg` = {:.1}): no wave runs along the ship, so the calm-water lever is used",
            e.heading.to_degrees()
        ));
        return Ok(None);
    }
    let length_along = e.wave_length / cos.abs();
    // Crest phase k cos(mu) x - omega_e t (ship frame, x forward): crests move forward where
    // omega_e cos(mu) > 0 (following seas slower than the wave), aft in head seas.
    let sign = (e.encounter_frequency * cos).signum();
    let crests_move = if sign > 0.0 { "forward" } else { "aft" };
    let crest = crest_phase(e.heading, ship.waves.excitation_per_height.is_some());
    // The fit covers both ships' safe ranges: the IMO minimum ship gets the same change of GZ
    // and may vanish later than the real ship (`reach`, the larger phi_v).
    let phi_v = reach.max(real.phi_v);
    if cos.abs() >= ALONG_COS && ship.waves.excitation_per_height.is_none() {
        warnings.push(format!(
            "heading: `waves.heading_deg` = {:.0} deg is head or following seas: the wave gives no roll moment (M0 ~ sin mu = 0), only the righting lever varies with it (parametric excitation, docs/method.md \"Restoring in waves\"), so the upright ship at rest stays upright and only cells started off upright can be lost",
            e.heading.to_degrees()
        ));
    }
    if let Some(t) = table {
        if (length_along / t.wave_length - 1.0).abs() > WAVE_LENGTH_TOLERANCE {
            let period_of = |l: f64| (2.0 * PI * l / crate::G).sqrt();
            let along = cos.abs() >= ALONG_COS;
            let case = format!(
                "the case's wave along the ship, {length_along:.3} m (lambda = 2 pi g / omega^2 = {:.3} m at the wave period {:.3} s, heading {:.1} deg{})",
                e.wave_length,
                e.wave_period.value,
                e.heading.to_degrees(),
                if along { "" } else { ", lambda / |cos mu|" }
            );
            if along {
                return Err(input_err!(
                    "`gz_in_waves.wave_length_m` = {} m does not match {case} within {} %: the table describes another wave; its wave has the period {:.3} s in deep water (set `waves.period_s` to it), or give a table for this wave or the hull as `[geometry]`",
                    t.wave_length,
                    100.0 * WAVE_LENGTH_TOLERANCE,
                    period_of(t.wave_length)
                ));
            }
            warnings.push(format!(
                "restoring in waves: `[gz_in_waves]` does not apply at this heading: its `gz_in_waves.wave_length_m` = {} m differs from {case} by more than {} %; the calm-water lever is used",
                t.wave_length,
                100.0 * WAVE_LENGTH_TOLERANCE
            ));
            return Ok(None);
        }
        let along = (length_along, crests_move, crest);
        return from_table(ship, t, real, phi_v, along, warnings).map(Some);
    }
    let g = ship
        .geometry
        .as_ref()
        .expect("checked above: a table or a hull");
    let degree = fit_degree(&ship.gz);
    let heels: Vec<f64> = match &ship.gz {
        GzInput::Table { heel, .. } => heel.iter().copied().filter(|&h| h <= phi_v).collect(),
        GzInput::Polynomial(_) => unreachable!("`[geometry]` gives its lever as a table"),
    };
    if let GzInput::Table { heel, .. } = &ship.gz {
        short_of_reach("geometry.heel_deg", heel, phi_v, warnings);
    }
    let needed = (degree - 1) / 2;
    if heels.iter().filter(|&&h| h > 0.0).count() < needed {
        return Err(input_err!(
            "`geometry.heel_deg` has fewer than {needed} angles in (0, phi_v = {:.2} deg]: the change of GZ in waves (odd degree {degree}, `geometry.fit_degree`) cannot be fitted; add angles below phi_v",
            phi_v.to_degrees()
        ));
    }
    let hull_err = |e: hull::HullError| input_err!("`[geometry]` in calm water: {e}");
    // Trim free on the wave (a crest off amidships trims even a symmetric hull) and, so that
    // the difference is the wave's alone, in calm water too.
    let loading = g.loading(&ship.hull, true).map_err(hull_err)?;
    let calm = g.hull.gz_curve(&loading, &heels, None).map_err(hull_err)?;
    let gm_calm = g.hull.gm(&loading, None).map_err(hull_err)?;
    Ok(Some(WaveGzModel {
        source: "geometry",
        description: format!(
            "the hull (`[geometry]`) balanced in heave and trim on the wave (Froude-Krylov, no Smith effect) at {CREST_SAMPLES} crest positions over one wave length along the ship ({length_along:.3} m), crests moving {crests_move}{}; dGZ = GZ on the wave - GZ in calm water (same heels and trim rule), fitted per position with odd degree {degree}, c1 = GM on the wave - GM in calm water",
            phase_words(crest)
        ),
        length_along,
        crests_move,
        phase_samples: CREST_SAMPLES,
        crest_phase: crest,
        heels,
        fit_degree: degree,
        kind: Kind::Hull {
            hull: Arc::new(g.hull.clone()),
            loading,
            calm,
            gm_calm,
            x_mid: g.hull.x_ref_m(),
            sign,
        },
        cache: Arc::default(),
    }))
}

/// The phase in words for a description: nothing where the crest is amidships at t = 0.
fn phase_words(crest: f64) -> &'static str {
    if crest == 0.0 {
        ""
    } else {
        ", the crest amidships a quarter encounter period before t = 0 (the wave moment's peak at t = 0 is the wave slope's)"
    }
}

/// Warn when the heels of a table stop short of `reach` (the larger vanishing angle of the two
/// ships): between them the fitted change of GZ would be extrapolated.
fn short_of_reach(key: &str, heels: &[f64], reach: f64, warnings: &mut Vec<String>) {
    let last = heels.iter().copied().fold(0.0, f64::max);
    if last < reach - 1e-9 {
        warnings.push(format!(
            "restoring in waves: `{key}` ends at {:.1} deg, below phi_v = {:.1} deg (the larger of the real and the IMO minimum ship's): between the two the fitted change of GZ is extrapolated; extend `{key}`",
            last.to_degrees(),
            reach.to_degrees()
        ));
    }
}

/// The table source: a = mean - GZ_calm and b = half difference on the table's heels up to the
/// calm phi_v, fitted by odd least squares with c1 free (a table gives no GM in waves).
fn from_table(
    ship: &Ship,
    t: &GzInWaves,
    real: &GzCurve,
    reach: f64,
    (length_along, crests_move, crest): (f64, &'static str, f64),
    warnings: &mut Vec<String>,
) -> Result<WaveGzModel> {
    let degree = fit_degree(&ship.gz);
    let shift = ship.kg_shift();
    let (mut heels, mut a, mut b) = (Vec::new(), Vec::new(), Vec::new());
    for (i, &phi) in t.heel.iter().enumerate() {
        if phi > reach {
            continue;
        }
        // The table's levers belong to the KG of `[gz]`: moved to the condition's KG as the
        // calm curve is, so the difference is the wave's alone.
        let moved = |g: f64| g - shift * phi.sin();
        heels.push(phi);
        a.push(0.5 * (moved(t.crest[i]) + moved(t.trough[i])) - real.polynomial.eval(phi));
        b.push(0.5 * (t.crest[i] - t.trough[i]));
    }
    short_of_reach("gz_in_waves.heel_deg", &t.heel, reach, warnings);
    if t.wave_height > 0.0 {
        warnings.push(format!(
            "restoring in waves: `[gz_in_waves]` was computed for H = {} m; at other heights its change of GZ is scaled linearly with H, which misses the nonlinear loss of GM on steep crests (a hull balanced on a wave three times higher can lose all its GM on the crest): well above {} m the scaled lever is an extrapolation; `[geometry]` computes every height",
            t.wave_height, t.wave_height
        ));
    }
    let unknowns = degree.div_ceil(2);
    if heels.iter().filter(|&&h| h > 0.0).count() < unknowns {
        return Err(input_err!(
            "`gz_in_waves.heel_deg` has fewer than {unknowns} angles in (0, phi_v = {:.2} deg] of the calm lever: the change of GZ in waves (odd degree {degree}, slope free) cannot be fitted there",
            real.phi_v.to_degrees()
        ));
    }
    let fit = |y: &[f64]| {
        least_squares_odd(&heels, y, degree, None)
            .map_err(|e| input_err!("`[gz_in_waves]`: the fit of the change of GZ: {e}"))
    };
    let (mean, half) = (fit(&a)?, fit(&b)?);
    let raw = (a, b);
    Ok(WaveGzModel {
        source: "gz_in_waves",
        description: format!(
            "`[gz_in_waves]` (wave {} m long, {} m high): GZ = GZ_calm + (H / {} m) [(mean - GZ_calm) + half difference cos({})], {}, crests moving {crests_move}; mean - GZ_calm and the half difference fitted with odd degree {degree}, c1 free, over {} heels up to the larger phi_v of the two ships",
            t.wave_length,
            t.wave_height,
            t.wave_height,
            if crest == 0.0 {
                "omega_e t"
            } else {
                "omega_e t + pi/2"
            },
            if crest == 0.0 {
                "crest amidships at t = 0"
            } else {
                "crest amidships at omega_e t = -pi/2"
            },
            heels.len()
        ),
        length_along,
        crests_move,
        phase_samples: TABLE_SAMPLES,
        crest_phase: crest,
        heels,
        fit_degree: degree,
        kind: Kind::Table {
            height: t.wave_height,
            mean,
            half,
            raw,
        },
        cache: Arc::default(),
    })
}

impl WaveGzModel {
    /// The change of GZ at wave height `height` (m), with GM over the phases; `gm` is the calm
    /// GM of the real ship (the table's GM in waves is relative to it). Computed once per height.
    pub fn case(&self, height: f64, gm: f64) -> Result<Arc<WaveCase>> {
        let key = height.to_bits();
        let lock = || self.cache.lock().expect("no panic while the cache is held");
        if let Some((_, c)) = lock().iter().find(|(k, _)| *k == key) {
            return Ok(Arc::clone(c));
        }
        let case = Arc::new(self.compute(height, gm)?);
        lock().push((key, Arc::clone(&case)));
        Ok(case)
    }

    fn compute(&self, height: f64, gm: f64) -> Result<WaveCase> {
        let m = self.phase_samples;
        // Sample j (omega_e t = 2 pi j / m) holds crest position j + shift, counted in crest
        // phase from a crest amidships.
        let shift = sample_shift(self.crest_phase, m);
        let theta = |j: usize| 2.0 * PI * ((j + shift) % m) as f64 / m as f64;
        // Per sample: the coefficients, GM and the change fitted (on `self.heels`).
        let per: Vec<Sample> = match &self.kind {
            Kind::Table {
                height: hw,
                mean,
                half,
                raw,
            } => {
                let r = height / hw;
                (0..m)
                    .map(|j| {
                        let c = theta(j).cos();
                        let d: Vec<f64> = mean
                            .iter()
                            .zip(half)
                            .map(|(a, b)| r * (a + b * c))
                            .collect();
                        let y = raw.0.iter().zip(&raw.1).map(|(a, b)| r * (a + b * c));
                        (d.clone(), gm + d[0], y.collect())
                    })
                    .collect()
            }
            Kind::Hull {
                hull,
                loading,
                calm,
                gm_calm,
                x_mid,
                sign,
            } => {
                // One wave per crest position, each independent: in parallel, collected in
                // phase order, so the result does not depend on the thread count.
                let per: Vec<Result<Sample>> = (0..m)
                    .into_par_iter()
                    .map(|j| {
                        let pos = (j + shift) % m;
                        let x = x_mid + sign * self.length_along * pos as f64 / m as f64;
                        let flag = |e: hull::HullError| {
                            input_err!(
                                "`[geometry]` on the wave of height {height} m and length {:.3} m along the ship, crest at x = {x:.3} m: {e}",
                                self.length_along
                            )
                        };
                        let wave = Wave::new(self.length_along, height, x).map_err(flag)?;
                        let gz = hull
                            .gz_curve(loading, &self.heels, Some(&wave))
                            .map_err(flag)?;
                        let gm_wave = hull.gm(loading, Some(&wave)).map_err(flag)?;
                        let d: Vec<f64> = gz.iter().zip(calm).map(|(w, c)| w - c).collect();
                        let coef = least_squares_odd(
                            &self.heels,
                            &d,
                            self.fit_degree,
                            Some(gm_wave - gm_calm),
                        )
                        .map_err(|e| {
                            input_err!("`[geometry]`: the fit of the change of GZ in waves: {e}")
                        })?;
                        Ok((coef, gm_wave, d))
                    })
                    .collect();
                per.into_iter().collect::<Result<Vec<_>>>()?
            }
        };
        let mut fit_max_residual_m: f64 = 0.0;
        for (coef, _, y) in &per {
            let p = crate::stability::gz::OddPolynomial::new(coef.clone());
            for (&phi, &v) in self.heels.iter().zip(y) {
                fit_max_residual_m = fit_max_residual_m.max((p.eval(phi) - v).abs());
            }
        }
        let (samples, gm_m): (Vec<Vec<f64>>, Vec<f64>) =
            per.into_iter().map(|(c, g, _)| (c, g)).unzip();
        Ok(WaveCase {
            wave_height_m: height,
            restoring: WaveRestoring { samples },
            gm_m,
            fit_max_residual_m,
        })
    }
}

/// The linear parametric-roll quantities. Over one encounter period GM(t) = GM_w (1 + h_w
/// cos(omega_e t)) to first order, GM_w the mean GM in the wave (the average over the evenly
/// spaced phase samples) and h_w = (GM_max - GM_min) / (2 GM_w), so phi'' + 2 zeta_w omega_w
/// phi' + omega_w^2 (1 + h_w cos(omega_e t)) phi = 0 with omega_w = omega_n sqrt(GM_w / GM):
/// the principal (2:1) instability region lies at omega_e = 2 omega_w, entered for h_w >
/// 4 zeta_w to first order (Ince-Strutt diagram; docs/method.md, "Restoring in waves"). The
/// mean GM in a wave can differ much from the calm one (a hull with wall sides amidships and
/// fine ends gains GM in most crest positions), and then so does the tuning: the calm omega_n
/// alone would put the resonance at the wrong encounter frequency.
#[derive(Debug, Clone, Serialize)]
pub struct Mathieu {
    /// Calm-water natural roll frequency, rad/s.
    pub omega_n_rad_s: f64,
    /// Mean GM over the encounter period in the wave, m.
    pub gm_mean_m: f64,
    /// The natural frequency at the mean GM in the wave, omega_n sqrt(GM_w / GM), rad/s
    /// (`None` when the mean GM is not positive: the ship is unstable on average).
    pub omega_wave_rad_s: Option<f64>,
    /// Encounter frequency of the principal resonance, 2 omega_w, rad/s.
    pub omega_e_rad_s: Option<f64>,
    /// Linear damping ratio at the mean GM, zeta_w = B1 / (2 (I44 + A44) omega_w).
    pub zeta: Option<f64>,
    /// The threshold 4 zeta_w.
    pub threshold_h: Option<f64>,
    /// h_w = (GM_max - GM_min) / (2 GM_w).
    pub h: Option<f64>,
    /// Whether h_w exceeds 4 zeta_w (linear theory, at exact tuning).
    pub above_threshold: bool,
}

impl Mathieu {
    /// The quantities for GM samples `gm` (m) evenly spaced over one encounter period, the
    /// calm GM `gm_calm` (m) and natural frequency `omega_n` (rad/s), linear damping `b1`
    /// (N m s/rad) and inertia `inertia` (kg m^2).
    pub fn new(gm: &[f64], gm_calm: f64, omega_n: f64, b1: f64, inertia: f64) -> Mathieu {
        let n = gm.len().max(1) as f64;
        let mean = gm.iter().sum::<f64>() / n;
        let lo = gm.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = gm.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let stable = mean > 0.0 && gm_calm > 0.0;
        let omega = stable.then(|| omega_n * (mean / gm_calm).sqrt());
        let zeta = omega.map(|w| b1 / (2.0 * inertia * w));
        let h = stable.then(|| (hi - lo) / (2.0 * mean));
        Mathieu {
            omega_n_rad_s: omega_n,
            gm_mean_m: mean,
            omega_wave_rad_s: omega,
            omega_e_rad_s: omega.map(|w| 2.0 * w),
            zeta,
            threshold_h: zeta.map(|z| 4.0 * z),
            h,
            above_threshold: matches!((h, zeta), (Some(h), Some(z)) if h > 4.0 * z),
        }
    }

    /// The lines every command prints, indented by two spaces; `omega_e` (rad/s) the case's
    /// encounter frequency when there is one.
    pub fn text(&self, omega_e: Option<f64>) -> String {
        let (Some(w), Some(z), Some(h)) = (self.omega_wave_rad_s, self.zeta, self.h) else {
            return format!(
                "  linear Mathieu threshold: undefined, the mean GM over the encounter period is {:.4} m (not positive: the ship is unstable on average in this wave)\n",
                self.gm_mean_m
            );
        };
        let mut s = format!(
            "  linear Mathieu threshold (principal 2:1 region): h_w > 4 zeta_w at omega_e = 2 omega_w, with the mean GM in the wave\n    mean GM {:.4} m: omega_w = {:.4} rad/s (T {:.3} s; calm omega_n {:.4} rad/s), omega_e = 2 omega_w = {:.4} rad/s (T_e {:.3} s)\n    h_w = (max - min) / (2 mean GM) = {:.4}; zeta_w = B1 / (2 (I44 + A44) omega_w) = {:.4}, 4 zeta_w = {:.4}: h_w {} the threshold\n",
            self.gm_mean_m,
            w,
            2.0 * PI / w,
            self.omega_n_rad_s,
            2.0 * w,
            PI / w,
            h,
            z,
            4.0 * z,
            if self.above_threshold {
                "exceeds"
            } else {
                "is below"
            }
        );
        if let Some(e) = omega_e {
            s.push_str(&format!(
                "    this case: omega_e / omega_w = {:.4} (omega_e / omega_n = {:.4}); the principal resonance is at 2, and the first-order region spans about 2 (1 +- h_w / 4)\n",
                e / w,
                e / self.omega_n_rad_s
            ));
        }
        s
    }
}

/// What `capsize coefficients` prints about the restoring in waves at one wave height.
#[derive(Debug, Clone, Serialize)]
pub struct WaveChecks {
    /// Where the change of GZ comes from, in words.
    pub source: String,
    /// The wave height of the checks, m.
    pub wave_height_m: f64,
    /// Why that height.
    pub height_source: String,
    /// Calm-water GM, m.
    pub gm_calm_m: f64,
    /// Smallest GM over the phases, m.
    pub gm_min_m: f64,
    /// Largest GM over the phases, m.
    pub gm_max_m: f64,
    /// The phase samples of one encounter period that GM min and max are taken over: those the
    /// roll equation's lever in waves is interpolated between ([`CREST_SAMPLES`] crest
    /// positions of a `[geometry]` hull, [`TABLE_SAMPLES`] of a table).
    pub phase_samples: usize,
    /// What the samples are, in words.
    pub samples: String,
    /// h = (GM_max - GM_min) / (2 GM).
    pub gm_variation_ratio: f64,
    /// Largest residual of the fit of the change of GZ, m.
    pub fit_max_residual_m: f64,
    /// The linear threshold.
    pub mathieu: Mathieu,
    /// omega_e / omega_n of the case, calm omega_n (2 is the principal parametric resonance
    /// of the calm GM; `mathieu` gives it at the mean GM in the wave).
    pub frequency_ratio: f64,
    /// What is not checked.
    pub note: &'static str,
}

impl WaveChecks {
    /// The checks as text lines.
    pub fn text(&self) -> String {
        let mut s = format!(
            "\nRestoring in waves at H = {:.3} m ({})\n  source: {}\n  GM min {:.4} m, max {:.4} m, calm {:.4} m at {}\n  GM variation amplitude h = (max - min) / (2 GM) = {:.4}\n  fit of the change of GZ: largest residual {:.4} m\n",
            self.wave_height_m,
            self.height_source,
            self.source,
            self.gm_min_m,
            self.gm_max_m,
            self.gm_calm_m,
            self.samples,
            self.gm_variation_ratio,
            self.fit_max_residual_m
        );
        let omega_e = self.frequency_ratio * self.mathieu.omega_n_rad_s;
        s.push_str(&self.mathieu.text(Some(omega_e)));
        s.push_str(&format!("  note: {}\n", self.note));
        s
    }
}

#[cfg(test)]
mod tests {
    use super::super::{RollModel, Which};
    use super::*;
    use crate::ship::parse_str;

    /// The deep-water period of a wave of length `l` (m): T = sqrt(2 pi l / g).
    fn period_of(l: f64) -> f64 {
        (2.0 * PI * l / crate::G).sqrt()
    }

    /// The test coaster of `roll::tests` (GZ = 0.9 phi - 0.5 phi^3, phi_v = sqrt(1.8) rad) with
    /// a `[gz_in_waves]` table on a 45 m wave 2 m high whose levers are cubic: crest = calm +
    /// a(phi) + b(phi), trough = calm + a(phi) - b(phi) with a = -0.05 phi + 0.02 phi^3 and
    /// b = -0.1 phi + 0.03 phi^3, so the degree-3 fit of the change is exact.
    fn table_ship(waves: &str, table: &str) -> Ship {
        let heels = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0];
        let f = |c: [f64; 2], p: f64| c[0] * p + c[1] * p.powi(3);
        let calm = [0.9, -0.5];
        let (a, b) = ([-0.05, 0.02], [-0.1, 0.03]);
        let list = |g: &dyn Fn(f64) -> f64| {
            heels
                .iter()
                .map(|&h: &f64| format!("{:?}", g(h.to_radians())))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let crest = list(&|p| f(calm, p) + f(a, p) + f(b, p));
        let trough = list(&|p| f(calm, p) + f(a, p) - f(b, p));
        let text = format!(
            "name = \"t\"\n[hull]\nlpp_m = 45.0\nbreadth_m = 9.0\ndepth_m = 4.0\ndraft_m = 2.6\nblock_coefficient = 0.64\nmidship_coefficient = 0.98\ndisplacement_t = 687.0\nkg_m = 2.9\ngm_m = 0.9\n[gz]\npolynomial = [0.9, -0.5]\n[roll]\nlinear_damping = 3.0e5\nquadratic_damping = 7.0e5\n[waves]\nheights_m = [0.0, 1.0, 2.0]\n{waves}\n[gz_in_waves]\nwave_length_m = 45.0\nwave_height_m = 2.0\nheel_deg = [0, 10, 20, 30, 40, 50, 60]\ncrest_gz_m = [{crest}]\ntrough_gz_m = [{trough}]\n{table}"
        );
        parse_str(&text, "t.toml").expect("valid test ship")
    }

    fn head_seas(l: f64) -> String {
        format!("heading_deg = 180.0\nperiod_s = {:?}", period_of(l))
    }

    #[test]
    fn the_mathieu_tuning_uses_the_mean_gm_in_the_wave() {
        // GM over the period 1.0, 1.5, 2.0, 1.5 m against a calm 1.0 m: mean 1.5 m, so omega_w
        // = omega_n sqrt(1.5), h_w = (2.0 - 1.0) / (2 x 1.5) = 1/3 and zeta_w = B1 / (2 I
        // omega_w) (analytic). With omega_n = 0.5 rad/s, I = 1e7 kg m^2, B1 = 5e5 N m s/rad:
        // zeta_w = 5e5 / (2e7 x 0.61237) = 0.040825, 4 zeta_w = 0.1633 < 1/3.
        let m = Mathieu::new(&[1.0, 1.5, 2.0, 1.5], 1.0, 0.5, 5e5, 1e7);
        let w = 0.5 * 1.5f64.sqrt();
        assert!((m.gm_mean_m - 1.5).abs() < 1e-15);
        assert!((m.omega_wave_rad_s.unwrap() - w).abs() < 1e-15);
        assert!((m.h.unwrap() - 1.0 / 3.0).abs() < 1e-15);
        assert!((m.zeta.unwrap() - 5e5 / (2e7 * w)).abs() < 1e-15);
        assert!(m.above_threshold);
        let t = m.text(Some(2.0 * w));
        assert!(t.contains("omega_e / omega_w = 2.0000"), "{t}");
        // Unstable on average: no threshold, said so.
        let u = Mathieu::new(&[-0.2, 0.1], 1.0, 0.5, 5e5, 1e7);
        assert!(!u.above_threshold && u.h.is_none());
        assert!(u.text(None).contains("undefined"));
    }

    #[test]
    fn the_table_gives_a_plus_b_cos_theta_exactly() {
        // Expected (analytic, the model of docs/method.md "Restoring in waves"): at H = H_w the
        // change of GZ is a + b at theta = 0 (crest), a at pi/2, a - b at pi (trough); at
        // H = H_w / 2 half of it. Tolerance 1e-12 m (the fit of an exact cubic and rounding).
        let m = RollModel::build(&table_ship(&head_seas(45.0), "")).unwrap();
        let w = m
            .wave_restoring
            .as_ref()
            .expect("head seas: the table applies");
        assert_eq!(
            (w.source, w.phase_samples, w.fit_degree),
            ("gz_in_waves", 4, 3)
        );
        assert_eq!(w.crests_move, "aft");
        let (a, b) = ([-0.05, 0.02], [-0.1, 0.03]);
        for (h, r) in [(2.0, 1.0), (1.0, 0.5)] {
            let eq = m.equation(Which::Real, h).unwrap();
            let dgz = eq.wave_gz.as_ref().unwrap();
            for (theta, c) in [(0.0, 1.0), (PI / 2.0, 0.0), (PI, -1.0), (1.5 * PI, 0.0)] {
                let got = dgz.at(theta);
                for k in 0..2 {
                    let want = r * (a[k] + b[k] * c);
                    assert!(
                        (got[k] - want).abs() < 1e-12,
                        "H {h} theta {theta}: {got:?}"
                    );
                }
            }
            // Between the samples too: the interpolant of a + b cos is exact for M = 4.
            let got = dgz.at(0.3);
            assert!((got[0] - r * (a[0] + b[0] * 0.3f64.cos())).abs() < 1e-12);
        }
        // Crest at t = 0 gives the crest column itself at H = H_w (20 deg: 0.9 p - 0.5 p^3 +
        // a + b).
        let eq = m.equation(Which::Real, 2.0).unwrap();
        let p = 20f64.to_radians();
        let total = eq.gz.eval(p) + eq.wave_gz.as_ref().unwrap().delta_gz(p, 0.0);
        let crest = 0.9 * p - 0.5 * p.powi(3) + (a[0] + b[0]) * p + (a[1] + b[1]) * p.powi(3);
        assert!((total - crest).abs() < 1e-12, "{total} {crest}");
        // The same change for the IMO minimum ship; calm water has none.
        assert_eq!(eq.wave_gz, m.equation(Which::Imo, 2.0).unwrap().wave_gz);
        assert!(m.equation(Which::Real, 0.0).unwrap().wave_gz.is_none());
        // GM over the phases: GM + a1 +- b1 = 0.9 - 0.05 -+ 0.1; h = 0.1 / 0.9.
        let c = m.wave_checks(2.0, String::new()).unwrap().unwrap();
        assert!((c.gm_min_m - 0.75).abs() < 1e-12 && (c.gm_max_m - 0.95).abs() < 1e-12);
        assert!((c.gm_variation_ratio - 0.1 / 0.9).abs() < 1e-12);
    }

    #[test]
    fn a_table_of_another_wave_is_an_error_naming_both_lengths() {
        // T = 6 s: lambda = g T^2 / (2 pi) = 56.206 m, not the table's 45 m (25 % off).
        let e = RollModel::build(&table_ship("heading_deg = 180.0\nperiod_s = 6.0", ""))
            .unwrap_err()
            .to_string();
        for f in [
            "`gz_in_waves.wave_length_m` = 45 m",
            "56.207 m",
            "within 1 %",
            "5.369 s",
        ] {
            assert!(e.contains(f), "`{f}` not in {e}");
        }
        // Within 1 %: 45.4 m applies.
        assert!(RollModel::build(&table_ship(&head_seas(45.4), "")).is_ok());
        // Following seas at zero speed: the same check; the crests then move forward.
        let f = RollModel::build(&table_ship(
            &format!("heading_deg = 0.0\nperiod_s = {:?}", period_of(45.0)),
            "",
        ))
        .unwrap();
        assert_eq!(f.wave_restoring.as_ref().unwrap().crests_move, "forward");
    }

    #[test]
    fn oblique_and_beam_seas() {
        // mu = 120 deg: the wave along the ship is lambda / |cos mu| = 2 lambda. A 22.5 m wave
        // matches the 45 m table; a 45 m one does not (calm restoring and a warning).
        let ok = RollModel::build(&table_ship(
            &format!("heading_deg = 120.0\nperiod_s = {:?}", period_of(22.5)),
            "",
        ))
        .unwrap();
        let w = ok.wave_restoring.as_ref().unwrap();
        assert!((w.length_along - 45.0).abs() < 1e-9, "{}", w.length_along);
        let off = RollModel::build(&table_ship(
            &format!("heading_deg = 120.0\nperiod_s = {:?}", period_of(45.0)),
            "",
        ))
        .unwrap();
        assert!(off.wave_restoring.is_none());
        assert!(
            off.warnings
                .iter()
                .any(|w| w.contains("does not apply at this heading") && w.contains("90.000 m")),
            "{:?}",
            off.warnings
        );
        // Beam seas: no wave along the ship, no restoring in waves.
        let beam = RollModel::build(&table_ship("heading_deg = 90.0", "")).unwrap();
        assert!(beam.wave_restoring.is_none());
        assert!(beam.equation(Which::Real, 1.0).unwrap().wave_gz.is_none());
        let hull = RollModel::build(&box_ship("heading_deg = 90.0", 11)).unwrap();
        assert!(hull.wave_restoring.is_none());
        assert!(
            !hull
                .warnings
                .iter()
                .any(|w| w.contains("restoring in waves")),
            "{:?}",
            hull.warnings
        );
    }

    /// A box 60 x 12 x 7 m at draught 4 m, KG 4 m (GM 1 m) as offsets with `stations` evenly
    /// spaced stations, so the wave profile is resolved along it.
    fn box_ship(waves: &str, stations: usize) -> Ship {
        parse_str(&box_text(waves, stations), "box.toml").expect("valid box")
    }

    fn box_text(waves: &str, stations: usize) -> String {
        let n = stations - 1;
        let xs: Vec<String> = (0..=n)
            .map(|i| format!("{:?}", 60.0 * i as f64 / n as f64))
            .collect();
        let rows = vec!["[6.0, 6.0]"; stations].join(", ");
        format!(
            "name = \"box\"\n[hull]\nlpp_m = 60.0\nbreadth_m = 12.0\ndepth_m = 7.0\ndraft_m = 4.0\nkg_m = 4.0\n[roll]\nradius_of_gyration_m = 4.8\nlinear_damping = 4.0e6\nquadratic_damping = 2.0e7\n[waves]\nheights_m = [0.0, 3.0]\n{waves}\n[geometry]\nstations_m = [{}]\nwaterlines_m = [0.0, 7.0]\nhalf_breadths_m = [{rows}]\nfit_degree = 9\n",
            xs.join(", ")
        )
    }

    #[test]
    fn a_box_in_head_seas_against_the_hull_and_the_closed_form() {
        // Wave 60 m (the box's length) and 3 m high, crest amidships at theta = 0 and trough
        // at pi. Wall-sided (heel below 14 deg here) on a wave of its own length, a box keeps
        // its waterplane and its volume, and only KB rises: by a^2 / (4 T cos^2 phi) in the
        // vertical, so GM rises by a^2 / (4 T) = 2.25 / 16 = 0.140625 m at crest and trough
        // alike and dGZ = a^2 sin(phi) / (4 T cos^2 phi) (closed form, derived as in the
        // BoxOnWave of hull/tests.rs with S1 = 0, S2 = L/2).
        let ship = box_ship(&head_seas(60.0), 121);
        let m = RollModel::build(&ship).unwrap();
        let w = m.wave_restoring.as_ref().expect("head seas, [geometry]");
        assert_eq!((w.source, w.phase_samples), ("geometry", CREST_SAMPLES));
        let eq = m.equation(Which::Real, 3.0).unwrap();
        let d = eq.wave_gz.as_ref().unwrap();
        let g = ship.geometry.as_ref().unwrap();
        let loading = g.loading(&ship.hull, true).unwrap();
        // Independent: `Hull::gz_in_waves` straight, crests at x_ref + j lambda / 2.
        let scan = g
            .hull
            .gz_in_waves(&loading, 60.0, 3.0, &w.heels, 2)
            .unwrap();
        let calm = g.hull.gz_curve(&loading, &w.heels, None).unwrap();
        let gm0 = g.hull.gm(&loading, None).unwrap();
        let dgm = 2.25 / 16.0;
        let mut worst: f64 = 0.0;
        for (row, theta) in [(0, 0.0), (1, PI)] {
            let c = d.at(theta);
            // c1 is pinned to GM on the wave - GM in calm water: the hull's to 1e-9 m, the
            // closed form to 2e-4 m (trapezoidal rule on the cosine, 0.5 m stations).
            assert!((c[0] - (scan.gm_m[row] - gm0)).abs() < 1e-9, "{c:?}");
            assert!((c[0] - dgm).abs() < 2e-4, "{} vs {dgm}", c[0]);
            for (i, &phi) in w.heels.iter().enumerate() {
                let exact = scan.gz_m[row][i] - calm[i];
                worst = worst.max((d.delta_gz(phi, theta) - exact).abs());
                if phi > 0.0 && phi < 12f64.to_radians() {
                    let cf = 2.25 * phi.sin() / (16.0 * phi.cos().powi(2));
                    assert!((exact - cf).abs() < 1e-4, "{phi}: {exact} vs {cf}");
                }
            }
        }
        // The degree-9 fit (c1 pinned) follows the hull's dGZ over 0 .. phi_v within 5 cm
        // (measured 4.2 cm near 15-20 deg, where the deck edge immerses under the crest: a box's
        // dGZ has a kink there that no odd polynomial follows); the case reports it.
        assert!(worst < 0.05, "fit error {worst} m");
        let case = w.case(3.0, m.gm).unwrap();
        assert!(
            (case.fit_max_residual_m - worst).abs() < 1e-12,
            "{}",
            case.fit_max_residual_m
        );
        // H = 0: the hull on a flat wave is the hull in calm water, dGZ = 0 to rounding.
        let flat = w.compute(0.0, m.gm).unwrap();
        assert!(
            flat.restoring
                .samples
                .iter()
                .flatten()
                .all(|c| c.abs() < 1e-12)
        );
        assert!(m.equation(Which::Real, 0.0).unwrap().wave_gz.is_none());
        // Real and IMO minimum ship share the change.
        assert_eq!(eq.wave_gz, m.equation(Which::Imo, 3.0).unwrap().wave_gz);
        // Each loading condition its own: at draught 3 m the KB rise is a^2 / (4 T) = 2.25 / 12
        // = 0.1875 m (closed form as above, tolerance 2e-4 m).
        let light = parse_str(
            &box_text(&head_seas(60.0), 121)
                .replace("draft_m = 4.0\nkg_m = 4.0", "draft_m = 3.0\nkg_m = 3.5"),
            "l",
        )
        .unwrap();
        let ml = RollModel::build(&light).unwrap();
        let c = ml
            .equation(Which::Real, 3.0)
            .unwrap()
            .wave_gz
            .unwrap()
            .at(0.0);
        assert!((c[0] - 2.25 / 12.0).abs() < 2e-4, "{c:?}");
        let high = parse_str(
            &box_text(&head_seas(60.0), 121).replace("kg_m = 4.0", "kg_m = 4.3"),
            "h",
        )
        .unwrap();
        let mh = RollModel::build(&high).unwrap();
        // A higher KG changes phi_v and with it the heels of the fit, not the change itself:
        // dGM (c1) is the same to rounding at every phase.
        let dh = mh.equation(Which::Real, 3.0).unwrap().wave_gz.unwrap();
        for (a, b) in dh.samples.iter().zip(&eq.wave_gz.as_ref().unwrap().samples) {
            assert!((a[0] - b[0]).abs() < 1e-9, "{} {}", a[0], b[0]);
        }
    }

    #[test]
    fn crests_move_aft_in_head_seas_and_forward_in_following_seas() {
        // A hull narrower aft than forward (not symmetric fore and aft), 30 m wave: sample j of
        // head seas has the crest at x_mid - j lambda / M, of following seas at x_mid +
        // j lambda / M, i.e. `Hull::gz_in_waves` positions M - j and j (to 1e-9 m).
        let text = |waves: &str| {
            format!(
                "name = \"a\"\n[hull]\nlpp_m = 60.0\nbreadth_m = 12.0\ndepth_m = 7.0\ndraft_m = 4.0\nkg_m = 4.0\n[roll]\nradius_of_gyration_m = 4.8\nlinear_damping = 4.0e6\nquadratic_damping = 2.0e7\n[waves]\nheights_m = [0.0, 2.0]\n{waves}\n[geometry]\nstations_m = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0]\nwaterlines_m = [0.0, 7.0]\nhalf_breadths_m = [[4.0, 4.0], [4.5, 4.5], [5.0, 5.0], [5.5, 5.5], [6.0, 6.0], [6.0, 6.0], [6.0, 6.0]]\n"
            )
        };
        let head = parse_str(&text(&head_seas(30.0)), "a").unwrap();
        let follow = parse_str(
            &text(&format!(
                "heading_deg = 0.0\nperiod_s = {:?}",
                period_of(30.0)
            )),
            "a",
        )
        .unwrap();
        let g = head.geometry.as_ref().unwrap();
        let loading = g.loading(&head.hull, true).unwrap();
        let mh = RollModel::build(&head).unwrap();
        let w = mh.wave_restoring.as_ref().unwrap();
        let scan = g
            .hull
            .gz_in_waves(&loading, 30.0, 2.0, &[], CREST_SAMPLES)
            .unwrap();
        let head_case = mh
            .wave_restoring
            .as_ref()
            .unwrap()
            .case(2.0, mh.gm)
            .unwrap();
        let mf = RollModel::build(&follow).unwrap();
        let follow_case = mf
            .wave_restoring
            .as_ref()
            .unwrap()
            .case(2.0, mf.gm)
            .unwrap();
        assert_eq!(w.crests_move, "aft");
        assert_eq!(mf.wave_restoring.as_ref().unwrap().crests_move, "forward");
        for j in 1..CREST_SAMPLES {
            let back = (CREST_SAMPLES - j) % CREST_SAMPLES;
            assert!((head_case.gm_m[j] - scan.gm_m[back]).abs() < 1e-9, "{j}");
            assert!((follow_case.gm_m[j] - scan.gm_m[j]).abs() < 1e-9, "{j}");
        }
        // The hull is not symmetric, so the two directions differ.
        assert!((head_case.gm_m[1] - follow_case.gm_m[1]).abs() > 1e-6);
    }

    #[test]
    fn in_oblique_seas_the_crest_passes_amidships_a_quarter_period_before_the_moment_peak() {
        // docs/method.md 14.1, *Phase*: mu = 90 deg a sea from starboard, roll positive starboard
        // down, M = W GM r alpha with alpha = -d(zeta)/dy the beam slope; M0 cos(omega_e t) (3.3)
        // is then the wave zeta = a sin(k (x cos mu - y sin mu) - omega_e t), amidships
        // -a sin(omega_e t): the crest is amidships at omega_e t = -pi/2 (3 pi/2), the trough at
        // pi/2, and at t = 0 the elevation amidships is zero (the crest a quarter wave length
        // from amidships), so the table's lever a + b cos(theta) (theta the crest phase, 0 with
        // the crest amidships) is a + b cos(omega_e t + pi/2) = a - b sin(omega_e t).
        // mu = 120 deg with a 22.5 m wave: 45 m along the ship, the table's wave. Expected at
        // H = H_w: a at t = 0, a + b (the crest column) at omega_e t = 3 pi/2, a - b at pi/2;
        // tolerance 1e-12 m (the fit of an exact cubic, rounding of cos(pi/2) = 6e-17).
        let m = RollModel::build(&table_ship(
            &format!("heading_deg = 120.0\nperiod_s = {:?}", period_of(22.5)),
            "",
        ))
        .unwrap();
        let w = m.wave_restoring.as_ref().unwrap();
        assert_eq!(w.crest_phase, -0.5 * PI);
        assert!(
            w.description
                .contains("crest amidships at omega_e t = -pi/2")
        );
        assert!(
            !m.warnings.iter().any(|w| w.contains("phase")),
            "{:?}",
            m.warnings
        );
        let eq = m.equation(Which::Real, 2.0).unwrap();
        assert!(eq.m0 != 0.0);
        let dgz = eq.wave_gz.as_ref().unwrap();
        let (a, b) = ([-0.05, 0.02], [-0.1, 0.03]);
        for (theta, c) in [(0.0, 0.0), (0.5 * PI, -1.0), (PI, 0.0), (1.5 * PI, 1.0)] {
            let got = dgz.at(theta);
            for k in 0..2 {
                let want = a[k] + b[k] * c;
                assert!((got[k] - want).abs() < 1e-12, "omega_e t {theta}: {got:?}");
            }
        }
        // The moment when the crest is amidships: M0 cos(3 pi/2), zero to rounding.
        assert!((eq.m0 * (1.5 * PI).cos()).abs() < 1e-15 * eq.m0.abs());
        // Head seas keep the crest amidships at t = 0 (M0 = 0: only the lever varies, the
        // existing convention); a moment given by the file (`waves.excitation_per_height`)
        // there follows the same slope convention as the computed one.
        let head = RollModel::build(&table_ship(&head_seas(45.0), "")).unwrap();
        assert_eq!(head.wave_restoring.as_ref().unwrap().crest_phase, 0.0);
        let given = RollModel::build(&table_ship(
            &format!("{}\nexcitation_per_height = 1.0e4", head_seas(45.0)),
            "",
        ))
        .unwrap();
        assert_eq!(
            given.wave_restoring.as_ref().unwrap().crest_phase,
            -0.5 * PI
        );
    }

    #[test]
    fn an_oblique_hull_sample_at_t_zero_has_the_crest_a_quarter_wave_from_amidships() {
        // The hull of `crests_move_aft...` (not symmetric fore and aft) on a wave 30 m along the
        // ship (lambda = 30 cos 45 deg = 21.21 m) at mu = 135 deg (bow seas, crests moving aft)
        // and 45 deg (quartering, forward). With the crest amidships at omega_e t = -pi/2
        // (docs/method.md 14.1) the crest at omega_e t = theta_j = 2 pi j / M is at x_mid +
        // sgn(cos mu) lambda_x (j + M/4) / M: at t = 0 a quarter wave length (7.5 m) aft of
        // amidships in bow seas and forward in quartering seas, i.e. `Hull::gz_in_waves`
        // position M - (j + 4) and j + 4 (mod M); GM to 1e-9 m (rounding of the balance).
        let text = |mu: f64| {
            format!(
                "name = \"a\"\n[hull]\nlpp_m = 60.0\nbreadth_m = 12.0\ndepth_m = 7.0\ndraft_m = 4.0\nkg_m = 4.0\n[roll]\nradius_of_gyration_m = 4.8\nlinear_damping = 4.0e6\nquadratic_damping = 2.0e7\n[waves]\nheights_m = [0.0, 2.0]\nheading_deg = {mu:?}\nperiod_s = {:?}\n[geometry]\nstations_m = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0]\nwaterlines_m = [0.0, 7.0]\nhalf_breadths_m = [[4.0, 4.0], [4.5, 4.5], [5.0, 5.0], [5.5, 5.5], [6.0, 6.0], [6.0, 6.0], [6.0, 6.0]]\n",
                period_of(30.0 * mu.to_radians().cos().abs())
            )
        };
        let bow = parse_str(&text(135.0), "a").unwrap();
        let g = bow.geometry.as_ref().unwrap();
        let loading = g.loading(&bow.hull, true).unwrap();
        let scan = g
            .hull
            .gz_in_waves(&loading, 30.0, 2.0, &[], CREST_SAMPLES)
            .unwrap();
        let m = CREST_SAMPLES;
        for (mu, moves) in [(135.0, "aft"), (45.0, "forward")] {
            let model = RollModel::build(&parse_str(&text(mu), "a").unwrap()).unwrap();
            let w = model.wave_restoring.as_ref().unwrap();
            assert_eq!((w.crests_move, w.crest_phase), (moves, -0.5 * PI));
            assert!((w.length_along - 30.0).abs() < 1e-9);
            let case = w.case(2.0, model.gm).unwrap();
            for j in 0..m {
                let pos = if moves == "aft" {
                    (m - (j + m / 4) % m) % m
                } else {
                    (j + m / 4) % m
                };
                assert!(
                    (case.gm_m[j] - scan.gm_m[pos]).abs() < 1e-9,
                    "mu {mu}, sample {j}: {} vs {}",
                    case.gm_m[j],
                    scan.gm_m[pos]
                );
            }
        }
    }

    #[test]
    fn the_hull_samples_do_not_depend_on_the_thread_count() {
        let ship = box_ship(&head_seas(60.0), 31);
        let run = |threads: usize| {
            let m = RollModel::build(&ship).unwrap();
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| m.equation(Which::Real, 3.0).unwrap().wave_gz.unwrap())
        };
        let (one, two) = (run(1), run(2));
        let bits = |w: &WaveRestoring| -> Vec<u64> {
            w.samples.iter().flatten().map(|c| c.to_bits()).collect()
        };
        assert_eq!(bits(&one), bits(&two));
    }
}
