//! Stochastic basins (docs/method.md, "Irregular seas and heading"): for every significant
//! height, one safe basin per realisation of the sea with the ordinary kernel, then over the
//! realisations the mean survivability and GIM with their 10/50/90 % quantiles, the
//! survival-probability map P_s(phi0, phi0') = share of realisations in which a start survives,
//! and the probability that the upright ship at rest capsizes within the exposure time, from a
//! Poisson rate fitted after the start-up transient (Belenky et al.: P = 1 - exp(-r T)).
//!
//! The basins themselves are computed case by case in [`super::spectral`]; here they are
//! combined by integer counts and in realisation order, so the result is the same for any thread
//! count and any split of the cases over processes.

use std::f64::consts::PI;

use serde::Serialize;

use crate::roll::RollModel;
use crate::roll::sea::linear::Prediction;
use crate::roll::seaway::Sea;
use crate::study::survival::SurvivabilityRow;

/// The q-quantile (0..1) of `values` with linear interpolation between order statistics
/// (Hyndman & Fan type 7, the default of R and numpy). NaN if `values` is empty.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let pos = q * (v.len() - 1) as f64;
    let (i, t) = (pos.floor() as usize, pos - pos.floor());
    if i + 1 < v.len() {
        v[i] + t * (v[i + 1] - v[i])
    } else {
        v[i]
    }
}

/// Capsize of the upright ship at rest over the realisations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CapsizeRate {
    /// Start-up transient discarded before the fit, s: 3 / (zeta omega_n), at most half the run.
    #[serde(rename = "transient_s")]
    pub transient: f64,
    /// Exposure time = the simulated duration, s.
    #[serde(rename = "exposure_time_s")]
    pub exposure: f64,
    /// Realisations in which the upright start capsized within the exposure time.
    pub capsized: usize,
    /// Of those, capsizes after the transient (the events of the fit).
    pub capsized_after_transient: usize,
    /// Time at risk after the transient summed over the realisations still upright then, s.
    #[serde(rename = "time_at_risk_s")]
    pub time_at_risk: f64,
    /// Maximum-likelihood Poisson rate (events / time at risk), 1/h; NaN (undefined) when there
    /// is no time at risk, every run having capsized within the transient.
    pub rate_per_h: f64,
    /// One-sided 95 % upper bound of the rate when no capsize was seen (-ln 0.05 / time at
    /// risk), 1/h; `None` when capsizes were counted.
    pub rate_upper95_per_h: Option<f64>,
    /// P_c(T) = 1 - exp(-r T) over the exposure time T (NaN with the rate).
    pub probability: f64,
}

impl CapsizeRate {
    /// Capsizes within the start-up transient, which the rate and P_c(T) leave out.
    pub fn in_transient(&self) -> usize {
        self.capsized - self.capsized_after_transient
    }

    /// The rate as the tables print it (1/h, 3 decimals): "undefined" without time at risk,
    /// and with no capsize after the transient the estimate 0 with its 95 % upper bound.
    pub fn rate_text(&self) -> String {
        match self.rate_upper95_per_h {
            _ if self.rate_per_h.is_nan() => "undefined".to_string(),
            Some(u) => format!("{:.3} (< {u:.3})", self.rate_per_h),
            None => format!("{:.3}", self.rate_per_h),
        }
    }

    /// P_c(T) as the tables print it (4 decimals, "undefined" with the rate).
    pub fn probability_text(&self) -> String {
        if self.probability.is_nan() {
            "undefined".to_string()
        } else {
            format!("{:.4}", self.probability)
        }
    }

    /// Why the rate or P_c(T) at `hs` must not be read as the capsize risk, when they must not:
    /// upright starts that capsized within the transient are real capsizes within T that the
    /// fit leaves out.
    pub fn warning(&self, hs: f64, realisations: usize) -> Option<String> {
        let k = self.in_transient();
        if k == 0 {
            return None;
        }
        Some(if self.rate_per_h.is_nan() {
            format!(
                "Hs = {hs:.2} m: every one of the {realisations} upright starts capsized within the {:.1} s start-up transient, so no time at risk is left after it: the Poisson capsize rate and P_c(T) are undefined (not 0); {k} of {realisations} capsized within T = {:.0} s",
                self.transient, self.exposure
            )
        } else {
            format!(
                "Hs = {hs:.2} m: {k} of {realisations} upright starts capsized within the {:.1} s start-up transient, which the Poisson capsize rate and P_c(T) = {:.4} leave out: P_c(T) understates the risk ({} of {realisations} capsized within T = {:.0} s)",
                self.transient, self.probability, self.capsized, self.exposure
            )
        })
    }
}

/// Fit the Poisson rate to capsize times `times` (s, `INFINITY` = survived) of runs of length
/// `exposure`, discarding the first `transient` seconds (censored exponential likelihood).
pub fn capsize_rate(times: &[f64], exposure: f64, transient: f64) -> CapsizeRate {
    let capsized = times.iter().filter(|t| t.is_finite()).count();
    let at_risk: Vec<f64> = times.iter().copied().filter(|&t| t > transient).collect();
    let events = at_risk.iter().filter(|t| t.is_finite()).count();
    let time_at_risk = at_risk
        .iter()
        .map(|&t| t.min(exposure) - transient)
        .fold(0.0, |a, b| a + b);
    // No time at risk (every run capsized within the transient): 0 events over 0 s is no
    // rate at all, and neither is P_c(T); NaN (null in JSON, "undefined" in the tables), never 0.
    let rate = if time_at_risk > 0.0 {
        events as f64 / time_at_risk
    } else {
        f64::NAN
    };
    CapsizeRate {
        transient,
        exposure,
        capsized,
        capsized_after_transient: events,
        time_at_risk,
        rate_per_h: 3600.0 * rate,
        rate_upper95_per_h: (events == 0 && time_at_risk > 0.0)
            .then(|| 3600.0 * -(0.05f64.ln()) / time_at_risk),
        probability: 1.0 - (-rate * exposure).exp(),
    }
}

/// Everything computed at one significant height.
#[derive(Debug, Clone)]
pub struct SeaHeight {
    /// Significant height Hs, m.
    pub hs: f64,
    /// One survivability row per realisation (same definitions as regular waves).
    pub rows: Vec<SurvivabilityRow>,
    /// Survival probability per cell (basin cell order), 0..1.
    pub probability: Vec<f64>,
    /// Capsize time of the upright start per realisation, s (`INFINITY` = survived).
    pub upright: Vec<f64>,
    /// The fitted capsize rate of the upright start.
    pub rate: CapsizeRate,
    /// Linear spectral prediction for the real ship.
    pub prediction: Prediction,
    /// Safe cells of the real ship's basin in the first realisation (for a picture of one wave
    /// train), basin cell order.
    pub first_safe: Vec<bool>,
    /// The RK4 step that basin used, s.
    pub first_dt: f64,
    /// With the `same-waves` reference at Hs > 0: the IMO minimum ship's safe cells in the first
    /// realisation and the RK4 step of its basin, s.
    pub first_imo: Option<(Vec<bool>, f64)>,
}

/// One row of `stochastic.csv`.
#[derive(Debug, Clone, Serialize)]
pub struct StochasticRow {
    /// Significant wave height Hs, m.
    pub significant_height_m: f64,
    /// Realisations.
    pub realisations: usize,
    /// Mean over realisations of mean_pct (docs/method.md, survivability), %.
    pub mean_pct: f64,
    /// 10 % quantile of mean_pct over realisations, %.
    pub mean_pct_p10: f64,
    /// Median of mean_pct, %.
    pub mean_pct_p50: f64,
    /// 90 % quantile of mean_pct, %.
    pub mean_pct_p90: f64,
    /// Mean GIM = A(S(Hs)) / A(S(0)) of the real ship.
    pub gim: f64,
    /// 10 % quantile of GIM.
    pub gim_p10: f64,
    /// Median GIM.
    pub gim_p50: f64,
    /// 90 % quantile of GIM.
    pub gim_p90: f64,
    /// Realisations in which the upright ship at rest capsized within the exposure time.
    pub upright_capsized: usize,
    /// Poisson capsize rate after the transient, 1/h.
    pub capsize_rate_per_h: f64,
    /// P_c = 1 - exp(-r T) over the exposure time T = the simulated duration.
    pub capsize_probability: f64,
    /// Linear spectral sigma of roll, rad.
    pub sigma_phi_spectral_rad: f64,
    /// Linear spectral sigma of roll rate, rad/s.
    pub sigma_phi_rate_spectral_rad_s: f64,
    /// Linear spectral zero-crossing period of roll, s.
    pub zero_crossing_period_spectral_s: f64,
    /// Rice up-crossing rate of phi_v by the linear roll, 1/h.
    pub upcrossing_rate_phi_v_per_h: f64,
}

impl SeaHeight {
    /// The CSV row of this height.
    pub fn row(&self) -> StochasticRow {
        let mean_pct: Vec<f64> = self.rows.iter().map(|r| r.mean_pct).collect();
        let gim: Vec<f64> = self.rows.iter().map(|r| r.gim).collect();
        let mean = |v: &[f64]| v.iter().fold(0.0, |a, b| a + b) / v.len() as f64;
        StochasticRow {
            significant_height_m: self.hs,
            realisations: self.rows.len(),
            mean_pct: mean(&mean_pct),
            mean_pct_p10: quantile(&mean_pct, 0.1),
            mean_pct_p50: quantile(&mean_pct, 0.5),
            mean_pct_p90: quantile(&mean_pct, 0.9),
            gim: mean(&gim),
            gim_p10: quantile(&gim, 0.1),
            gim_p50: quantile(&gim, 0.5),
            gim_p90: quantile(&gim, 0.9),
            upright_capsized: self.rate.capsized,
            capsize_rate_per_h: self.rate.rate_per_h,
            capsize_probability: self.rate.probability,
            sigma_phi_spectral_rad: self.prediction.sigma_phi,
            sigma_phi_rate_spectral_rad_s: self.prediction.sigma_rate,
            zero_crossing_period_spectral_s: self.prediction.zero_crossing_period,
            upcrossing_rate_phi_v_per_h: 3600.0 * self.prediction.upcrossing_rate,
        }
    }

    /// The realisation-mean survivability row (each column averaged in realisation order).
    pub fn mean_row(&self) -> SurvivabilityRow {
        let n = self.rows.len() as f64;
        let avg =
            |f: fn(&SurvivabilityRow) -> f64| self.rows.iter().map(f).fold(0.0, |a, b| a + b) / n;
        SurvivabilityRow {
            wave_height_m: self.hs,
            safe_area_ship: avg(|r| r.safe_area_ship),
            safe_area_imo: avg(|r| r.safe_area_imo),
            covered_area: avg(|r| r.covered_area),
            total_pct: avg(|r| r.total_pct),
            covered_pct: avg(|r| r.covered_pct),
            mean_pct: avg(|r| r.mean_pct),
            gim: avg(|r| r.gim),
            lim: avg(|r| r.lim),
        }
    }
}

/// `stochastic.csv` for the heights computed, numbers as [`crate::numbers::csv`] writes them.
pub fn to_csv(heights: &[SeaHeight]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    for h in heights {
        w.serialize(h.row()).expect("plain numbers serialise");
    }
    let raw = w.into_inner().expect("in-memory writer");
    // The header and the fields as serde wrote them, every number rewritten by the one rule.
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(raw.as_slice());
    let mut out = csv::Writer::from_writer(Vec::new());
    for record in r.records() {
        let record = record.expect("the CSV just written reads back");
        let fields = record
            .iter()
            .map(|f| f.parse::<f64>().map_or(f.to_string(), crate::numbers::csv));
        out.write_record(fields).expect("in-memory writer");
    }
    String::from_utf8(out.into_inner().expect("in-memory writer")).expect("CSV is UTF-8")
}

/// The transient discarded before the Poisson fit: three decay times 1 / (zeta omega_n) of the
/// real ship's free roll, at most half the run.
pub fn transient(model: &RollModel, duration: f64) -> f64 {
    let decay = 1.0 / (model.damping.damping_ratio * model.real.omega_n);
    (3.0 * decay).min(0.5 * duration)
}

/// The significant-wave conventions every stochastic output states.
pub fn convention(sea: &Sea) -> String {
    format!(
        "irregular sea: {} spectrum, T_p = {:.3} s ({}), {} wave components with random frequencies inside equal bins over {:.3}..{:.3} rad/s and random phases (ChaCha8, seed {}), {} realisations per significant height; heights are significant heights Hs = 4 sqrt(m0); heading {:.0} deg (90 = beam seas)",
        match sea.unit.shape {
            crate::roll::sea::spectrum::Shape::PiersonMoskowitz =>
                "ITTC two-parameter (Pierson-Moskowitz)".to_string(),
            crate::roll::sea::spectrum::Shape::Jonswap { gamma } =>
                format!("JONSWAP (gamma = {gamma})"),
        },
        sea.peak_period,
        sea.peak_period_source,
        sea.components,
        sea.band[0],
        sea.band[1],
        sea.seed,
        sea.realisations,
        sea.heading * 180.0 / PI,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basin::BasinCache;
    use crate::monitor::Silent;
    use crate::ship::Ship;
    use crate::study::assess as assessment;

    use crate::basin::{self, Grid, Integration, Kernel, Options as KernelOptions};
    use crate::roll::Which;
    use crate::roll::seaway::moment_of;

    fn coaster_model(waves: &str) -> (Ship, RollModel) {
        crate::roll::fixtures::coaster45("", waves)
    }

    #[test]
    fn one_wave_component_is_exactly_the_regular_wave() {
        // A single wave of height H = 1.7 m at the model's wave frequency, phase 0, gives the
        // model's regular M0 and omega_e bit for bit, hence the same basin.
        let (ship, model) = coaster_model("heading_deg = 60.0");
        let e = &model.excitation;
        let c = moment_of(&model, ship.hull.speed, e.wave_frequency, 1.7 / 2.0, 0.0);
        let eq = model.equation(Which::Real, 1.7).unwrap();
        assert_eq!(c.amplitude.to_bits(), eq.m0.to_bits());
        assert_eq!(c.omega.to_bits(), eq.omega.to_bits());
        let grid = Grid {
            n_phi: 24,
            n_rate: 24,
            phi_range: [-1.0, 1.0],
            rate_range: [-0.6, 0.6],
        };
        let integ = Integration {
            duration: 120.0,
            dt: 0.05,
        };
        let regular = basin::compute(&eq, &grid, &integ).unwrap();
        let driven =
            basin::compute_driven(&eq, &[c], &grid, &integ, &KernelOptions::default(), &Silent)
                .unwrap();
        assert_eq!(regular.safe, driven.safe);
        let bits =
            |b: &basin::Basin| -> Vec<u64> { b.capsize_time.iter().map(|t| t.to_bits()).collect() };
        assert_eq!(bits(&regular), bits(&driven));
        assert!(regular.safe_cells > 0 && regular.safe_cells < 24 * 24);
    }

    #[test]
    fn sea_basins_do_not_depend_on_threads_or_kernel_and_follow_the_seed() {
        let (ship, model) = coaster_model("spectrum = \"jonswap\"\nseed = 5\ncomponents = 60");
        let sea = Sea::new(&ship, &model, 1.0).unwrap();
        let eq = sea.equation(&model, Which::Real, 1.5);
        let m = sea.moment(&model, 1.5, 2);
        assert_eq!(m, sea.moment(&model, 1.5, 2), "reproducible from the seed");
        assert_ne!(m, sea.moment(&model, 1.5, 3));
        let grid = Grid {
            n_phi: 20,
            n_rate: 20,
            phi_range: [-1.0, 1.0],
            rate_range: [-0.6, 0.6],
        };
        let integ = Integration {
            duration: 100.0,
            dt: 0.05,
        };
        let run = |threads: usize, kernel: Kernel| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let opts = KernelOptions {
                    kernel,
                    ..KernelOptions::default()
                };
                basin::compute_driven(&eq, &m, &grid, &integ, &opts, &Silent).unwrap()
            })
        };
        let one = run(1, Kernel::Auto);
        let two = run(2, Kernel::Auto);
        let scalar = run(2, Kernel::Scalar);
        assert_eq!(one.safe, two.safe);
        assert_eq!(one.safe, scalar.safe);
        let bits =
            |b: &basin::Basin| -> Vec<u64> { b.capsize_time.iter().map(|t| t.to_bits()).collect() };
        assert_eq!(bits(&one), bits(&two));
        assert_eq!(bits(&one), bits(&scalar));
    }

    fn sea_ship(seed: u64) -> Ship {
        let text = format!(
            "{}\n[waves]\nheights_m = [0.0, 3.0]\nspectrum = \"jonswap\"\nrealisations = 3\nseed = {seed}\ncomponents = 80\n[basin]\ngrid = [12, 12]\nroll_range_rad = [-1.2, 1.2]\nrate_range_rad_s = [-0.8, 0.8]\nduration_s = 150.0\n",
            include_str!("../../ships/coaster45.toml")
                .split("[waves]")
                .next()
                .expect("text before [waves]")
        );
        crate::ship::parse_str(&text, "sea.toml").expect("valid ship")
    }

    /// Every number of the stochastic study, as bits.
    fn study_bits(ship: &Ship, threads: usize) -> Vec<u64> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let model = RollModel::build(ship).unwrap();
            let a =
                assessment::assess(ship, &model, &mut BasinCache::new(), &Silent, None).unwrap();
            let study = a.sea.expect("an irregular sea");
            let mut bits = Vec::new();
            for h in &study.heights {
                let r = h.row();
                for v in [
                    r.mean_pct,
                    r.mean_pct_p10,
                    r.mean_pct_p90,
                    r.gim,
                    r.capsize_rate_per_h,
                ] {
                    bits.push(v.to_bits());
                }
                bits.extend(h.probability.iter().map(|p| p.to_bits()));
                bits.extend(h.upright.iter().map(|t| t.to_bits()));
            }
            bits
        })
    }

    #[test]
    fn stochastic_study_is_thread_invariant_and_seeded() {
        let ship = sea_ship(9);
        let one = study_bits(&ship, 1);
        assert_eq!(one, study_bits(&ship, 2), "1 and 2 threads");
        assert_ne!(
            one,
            study_bits(&sea_ship(10), 1),
            "another seed, another sea"
        );
        // Hs = 3 m erodes the basin in some realisation: the map is not all 0 or 1 there.
        let model = RollModel::build(&ship).unwrap();
        let a = assessment::assess(&ship, &model, &mut BasinCache::new(), &Silent, None).unwrap();
        let s = a.sea.unwrap();
        assert!(
            s.heights[0]
                .probability
                .iter()
                .all(|&p| p == 0.0 || p == 1.0)
        );
        assert_eq!(s.regular.rows.len(), 2);
        assert_eq!(
            a.survivability.rows[1].mean_pct,
            s.heights[1].row().mean_pct
        );
    }

    #[test]
    fn quantiles_interpolate_order_statistics() {
        // Type 7: q = 0.1 of 1..=5 is at position 0.4 -> 1.4; the median 3; q = 0.9 -> 4.6.
        let v = [5.0, 1.0, 3.0, 2.0, 4.0];
        assert!((quantile(&v, 0.1) - 1.4).abs() < 1e-12);
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert!((quantile(&v, 0.9) - 4.6).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.9), 7.0);
    }

    #[test]
    fn poisson_rate_is_the_censored_likelihood() {
        // Four runs of 1000 s, transient 100 s: capsizes at 50 s (in the transient, not an
        // event), 400 s and 700 s, one survivor. At risk after 100 s: 300 + 600 + 900 = 1800 s,
        // two events: r = 2 / 1800 per s = 4 per h; P(1000 s) = 1 - exp(-1000/900).
        let r = capsize_rate(&[50.0, 400.0, 700.0, f64::INFINITY], 1000.0, 100.0);
        assert_eq!((r.capsized, r.capsized_after_transient), (3, 2));
        assert!((r.time_at_risk - 1800.0).abs() < 1e-12);
        assert!((r.rate_per_h - 4.0).abs() < 1e-12);
        assert!((r.probability - (1.0 - (-1000.0f64 / 900.0).exp())).abs() < 1e-12);
        assert!(r.rate_upper95_per_h.is_none());
        // No capsize: rate 0, upper bound -ln(0.05) / (2 x 900 s) per s.
        let r = capsize_rate(&[f64::INFINITY; 2], 1000.0, 100.0);
        assert_eq!(r.rate_per_h, 0.0);
        assert_eq!(r.probability, 0.0);
        let ub = 3600.0 * 2.995732273553991 / 1800.0;
        assert!((r.rate_upper95_per_h.unwrap() - ub).abs() < 1e-9);
        assert_eq!(r.rate_text(), "0.000 (< 5.991)");
        assert!(r.warning(3.0, 2).is_none());
    }

    #[test]
    fn no_time_at_risk_leaves_the_rate_undefined_not_zero() {
        // Both runs capsize within the 121 s transient (at 40 s and 90 s): 0 events over 0 s at
        // risk is no estimate, so rate and P_c(T) are NaN, printed "undefined", with a warning
        // naming the cause; they were 0 / 0.0000 ("no capsize risk") before.
        let r = capsize_rate(&[40.0, 90.0], 2000.0, 121.0);
        assert_eq!((r.capsized, r.capsized_after_transient), (2, 0));
        assert_eq!(r.time_at_risk, 0.0);
        assert!(r.rate_per_h.is_nan() && r.probability.is_nan());
        assert_eq!(r.rate_upper95_per_h, None);
        assert_eq!(
            (r.rate_text(), r.probability_text()),
            ("undefined".into(), "undefined".into())
        );
        let w = r.warning(4.25, 2).expect("a warning");
        assert!(
            w.contains("undefined (not 0)") && w.contains("121.0 s"),
            "{w}"
        );
        assert_eq!(
            serde_json::to_value(r).unwrap()["rate_per_h"],
            serde_json::Value::Null
        );
        // Three of four in the transient, one survivor: the rate is 0 with an upper bound over
        // the survivor's 1879 s at risk, and the warning says P_c(T) = 0 understates the risk.
        let r = capsize_rate(&[40.0, 90.0, 100.0, f64::INFINITY], 2000.0, 121.0);
        assert_eq!(r.rate_per_h, 0.0);
        let ub = 3600.0 * 2.995732273553991 / 1879.0;
        assert!((r.rate_upper95_per_h.unwrap() - ub).abs() < 1e-9);
        let w = r.warning(5.0, 4).expect("a warning");
        assert!(w.contains("3 of 4") && w.contains("understates"), "{w}");
    }
}
