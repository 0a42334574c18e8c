//! The `[waves]` table, validated: wave heights, period, heading and the sea spectrum.

use super::*;

/// `[waves]` (SI).
#[derive(Debug, Clone, Serialize)]
pub struct Waves {
    /// Wave heights H, m, non-negative and strictly increasing.
    #[serde(rename = "heights_m")]
    pub heights: Vec<f64>,
    /// Wave period, s; `None` = the real ship's natural roll period.
    #[serde(rename = "period_s")]
    pub period: Option<f64>,
    /// Heading, rad (pi/2 = beam seas).
    #[serde(rename = "heading_rad")]
    pub heading: f64,
    /// Override: M0 = this * H, N m per m of wave height.
    #[serde(rename = "excitation_per_height_n_m_per_m")]
    pub excitation_per_height: Option<f64>,
    /// Regular waves or an irregular sea (then the heights are significant heights Hs).
    pub spectrum: SeaSpectrum,
    /// Spectral peak period T_p, s; `None` = the real ship's natural roll period.
    #[serde(rename = "peak_period_s")]
    pub peak_period: Option<f64>,
    /// Wave trains per significant height.
    pub realisations: usize,
    /// Seed of the wave trains.
    pub seed: u64,
    /// Wave components per train.
    pub components: usize,
    /// Steady wind heeling moment in the roll equation.
    pub wind: WindMode,
}

/// `waves.spectrum`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SeaSpectrum {
    /// Regular waves of height H and period `waves.period_s` (the paper's case).
    Regular,
    /// JONSWAP with peak enhancement `gamma`.
    Jonswap {
        /// `waves.gamma`.
        gamma: f64,
    },
    /// ITTC two-parameter (Pierson-Moskowitz family).
    PiersonMoskowitz,
}

impl SeaSpectrum {
    /// Whether the sea is irregular.
    pub fn is_irregular(&self) -> bool {
        !matches!(self, SeaSpectrum::Regular)
    }
}

/// Default JONSWAP peak enhancement (Hasselmann et al. 1973, mean North Sea value).
pub const DEFAULT_GAMMA: f64 = 3.3;
/// Default wave trains per significant height.
pub const DEFAULT_REALISATIONS: usize = 20;
/// Default seed of the wave trains.
pub const DEFAULT_SEED: u64 = 1;
/// Default wave components per train (random frequencies inside equal bins never repeat, so a
/// few hundred suffice).
pub const DEFAULT_COMPONENTS: usize = 200;
/// Most realisations or components accepted.
pub const MAX_SEA_COUNT: i64 = 100_000;

/// Heights `start + i step` up to `stop` included within 1e-9 step (so 0..2.5 step 0.25 gives
/// 11 heights despite rounding).
pub(super) fn height_range(c: &Check, start: f64, stop: f64, step: f64) -> Result<Vec<f64>> {
    let key = "waves.heights_m";
    c.non_negative(&format!("{key}.start"), start)?;
    c.finite(&format!("{key}.stop"), stop)?;
    c.positive(&format!("{key}.step"), step)?;
    if stop < start {
        return Err(c.err(
            &format!("{key}.stop"),
            format_args!("must be at least `{key}.start` ({start}); found {stop}"),
        ));
    }
    let intervals = ((stop - start) / step + 1e-9).floor();
    if intervals >= MAX_HEIGHTS as f64 {
        return Err(c.err(
            key,
            format_args!(
                "expands to {} heights; at most {MAX_HEIGHTS} are allowed (raise `step`)",
                intervals + 1.0
            ),
        ));
    }
    Ok(expand_range(start, stop, step))
}

/// `start + i step` for i = 0, 1, ... up to `stop` included within 1e-9 step, each rounded to
/// 10 decimals so that a range such as 0:1:0.1 gives 0.3, not 0.30000000000000004. The caller
/// checks step > 0, stop >= start and the count.
pub fn expand_range(start: f64, stop: f64, step: f64) -> Vec<f64> {
    let intervals = ((stop - start) / step + 1e-9).floor().max(0.0) as usize;
    (0..=intervals)
        .map(|i| ((start + i as f64 * step) * 1e10).round() / 1e10)
        .collect()
}

/// Output pictures are named `basin_H{h:.2}m.png` (docs/ship-file.md): two heights that print the
/// same at two decimals would overwrite each other's picture.
pub(super) fn distinct_picture_names(c: &Check, key: &str, heights: &[f64]) -> Result<()> {
    for w in heights.windows(2) {
        if format!("{:.2}", w[0]) == format!("{:.2}", w[1]) {
            return Err(c.err(
                key,
                format_args!(
                    "has {} and {}, which share the picture name `basin_H{:.2}m.png`; wave heights must differ at the second decimal (0.01 m)",
                    w[0], w[1], w[0]
                ),
            ));
        }
    }
    Ok(())
}

/// Shortest and longest wave period accepted, s: ocean wind seas and swell lie between about
/// 2 and 25 s (the longest swell recorded is near 30 s); a period far outside any sea (1000 s
/// made a "limiting height" of 117 km, issue 23) is an input error, not a result.
pub const WAVE_PERIOD_RANGE_S: [f64; 2] = [1.0, 40.0];

/// A wave period given in the ship file: finite and inside [`WAVE_PERIOD_RANGE_S`].
pub(super) fn sea_period(c: &Check, key: &str, v: Option<f64>) -> Result<Option<f64>> {
    let [lo, hi] = WAVE_PERIOD_RANGE_S;
    match v {
        None => Ok(None),
        Some(t) if c.finite(key, t)? >= lo && t <= hi => Ok(Some(t)),
        Some(t) => Err(c.err(
            key,
            format_args!(
                "must be between {lo} and {hi} s (the periods of ocean waves, wind sea and swell); found {t}"
            ),
        )),
    }
}

pub(super) fn waves(c: &Check, w: Option<&WavesFile>) -> Result<Waves> {
    let (s0, s1, ds) = DEFAULT_HEIGHTS_M;
    let heights = match w.and_then(|w| w.heights_m.as_ref()) {
        None => height_range(c, s0, s1, ds)?,
        Some(Heights::Range(r)) => height_range(c, r.start, r.stop, r.step)?,
        Some(Heights::List(list)) => {
            let key = "waves.heights_m";
            if list.is_empty() {
                return Err(c.err(key, "must list at least one wave height; found []"));
            }
            if list.len() > MAX_HEIGHTS {
                return Err(c.err(
                    key,
                    format_args!(
                        "lists {} heights; at most {MAX_HEIGHTS} are allowed",
                        list.len()
                    ),
                ));
            }
            for (i, &h) in list.iter().enumerate() {
                c.non_negative(&format!("{key}[{i}]"), h)?;
            }
            c.increasing(key, list)?;
            list.clone()
        }
    };
    distinct_picture_names(c, "waves.heights_m", &heights)?;
    let Some(w) = w else {
        return Ok(Waves {
            heights,
            period: None,
            heading: std::f64::consts::FRAC_PI_2,
            excitation_per_height: None,
            spectrum: SeaSpectrum::Regular,
            peak_period: None,
            realisations: DEFAULT_REALISATIONS,
            seed: DEFAULT_SEED,
            components: DEFAULT_COMPONENTS,
            wind: WindMode::None,
        });
    };
    let spectrum = match w.spectrum.as_deref() {
        None | Some("regular") => SeaSpectrum::Regular,
        Some("jonswap") => {
            let gamma = w.gamma.unwrap_or(DEFAULT_GAMMA);
            if !(c.finite("waves.gamma", gamma)? >= 1.0 && gamma <= 20.0) {
                return Err(c.err(
                    "waves.gamma",
                    format_args!("must be between 1 and 20 (JONSWAP peak enhancement, 3.3 the mean North Sea value); found {gamma}"),
                ));
            }
            SeaSpectrum::Jonswap { gamma }
        }
        Some("pierson-moskowitz") => SeaSpectrum::PiersonMoskowitz,
        Some(other) => {
            return Err(c.err(
                "waves.spectrum",
                format_args!(
                    "must be \"regular\", \"jonswap\" or \"pierson-moskowitz\"; found \"{other}\""
                ),
            ));
        }
    };
    if let Some(g) = w.gamma
        && !matches!(spectrum, SeaSpectrum::Jonswap { .. })
    {
        return Err(c.err(
            "waves.gamma",
            format_args!("= {g} applies only to `waves.spectrum = \"jonswap\"`; remove it or choose that spectrum"),
        ));
    }
    if spectrum.is_irregular() && w.period_s.is_some() {
        return Err(c.err(
            "waves.period_s",
            "is the period of regular waves; an irregular sea takes `waves.peak_period_s`",
        ));
    }
    if !spectrum.is_irregular() && w.peak_period_s.is_some() {
        return Err(c.err(
            "waves.peak_period_s",
            "applies to an irregular sea (`waves.spectrum = \"jonswap\"` or \"pierson-moskowitz\"); regular waves take `waves.period_s`",
        ));
    }
    let count = |key: &str, v: Option<i64>, default: usize| -> Result<usize> {
        match v {
            None => Ok(default),
            Some(n) if (1..=MAX_SEA_COUNT).contains(&n) => Ok(n as usize),
            Some(n) => Err(c.err(
                key,
                format_args!("must be between 1 and {MAX_SEA_COUNT}; found {n}"),
            )),
        }
    };
    let seed = match w.seed {
        None => DEFAULT_SEED,
        Some(s) if s >= 0 => s as u64,
        Some(s) => {
            return Err(c.err(
                "waves.seed",
                format_args!("must be a whole number >= 0; found {s}"),
            ));
        }
    };
    let heading_deg = match w.heading_deg {
        None => 90.0,
        Some(v) if (0.0..360.0).contains(&c.finite("waves.heading_deg", v)?) => v,
        Some(v) => {
            return Err(c.err(
                "waves.heading_deg",
                format_args!("must be in [0, 360) deg (90 = beam seas); found {v}"),
            ));
        }
    };
    Ok(Waves {
        heights,
        period: sea_period(c, "waves.period_s", w.period_s)?,
        heading: heading_deg.to_radians(),
        excitation_per_height: c
            .opt_non_negative("waves.excitation_per_height", w.excitation_per_height)?,
        spectrum,
        peak_period: sea_period(c, "waves.peak_period_s", w.peak_period_s)?,
        realisations: count("waves.realisations", w.realisations, DEFAULT_REALISATIONS)?,
        seed,
        components: count("waves.components", w.components, DEFAULT_COMPONENTS)?,
        wind: match w.wind.as_deref() {
            None | Some("none") => WindMode::None,
            Some("steady") => WindMode::Steady,
            Some(other) => {
                return Err(c.err(
                    "waves.wind",
                    format_args!("must be \"none\" or \"steady\"; found \"{other}\""),
                ));
            }
        },
    })
}
