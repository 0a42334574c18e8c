//! Random-phase synthesis of a wave train from a spectrum (docs/method.md, "Irregular seas and
//! heading"; Faltinsen 1993, ch. 2):
//!
//! ```text
//! zeta(t) = sum_j a_j cos(w_j t + eps_j),  a_j = sqrt(2 S(w_j) dw)
//! ```
//!
//! with N equal bins of width dw over [w_lo, w_hi], the frequency w_j drawn uniformly inside bin
//! j (so the record never repeats, unlike equal spacing, which repeats after 2 pi / dw) and the
//! phase eps_j uniform on [0, 2 pi).
//!
//! Random numbers: ChaCha8 (a counter-based stream cipher generator, portable and specified
//! independently of this crate) keyed by the 64-bit seed and the realisation number, so every
//! realisation can be drawn alone, on any thread, and always gives the same bits.

use std::f64::consts::PI;

use rand::SeedableRng;
use rand::rand_core::Rng;
use rand::rngs::ChaCha8Rng;
use serde::Serialize;

use super::spectrum::Spectrum;

/// One regular wave of a synthesised train: elevation a cos(w t + eps).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WaveComponent {
    /// Wave (not encounter) frequency w, rad/s.
    #[serde(rename = "omega_rad_s")]
    pub omega: f64,
    /// Amplitude a, m.
    #[serde(rename = "amplitude_m")]
    pub amplitude: f64,
    /// Phase eps, rad.
    #[serde(rename = "phase_rad")]
    pub phase: f64,
}

/// The random stream of realisation `realisation` of the sea with `seed`: the 32-byte ChaCha
/// key is seed (little-endian) followed by the realisation number and zeros.
pub fn stream(seed: u64, realisation: u64) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&realisation.to_le_bytes());
    ChaCha8Rng::from_seed(key)
}

/// A uniform number in [0, 1) from the top 53 bits of the next 64-bit output.
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The components of realisation `realisation` of `spectrum` on `n` bins over [lo, hi] rad/s.
/// Each bin draws two numbers, in order: the position inside the bin, then the phase.
pub fn components(
    spectrum: &Spectrum,
    band: [f64; 2],
    n: usize,
    seed: u64,
    realisation: u64,
) -> Vec<WaveComponent> {
    let [lo, hi] = band;
    let dw = (hi - lo) / n as f64;
    let mut rng = stream(seed, realisation);
    (0..n)
        .map(|j| {
            let omega = lo + (j as f64 + uniform(&mut rng)) * dw;
            let phase = 2.0 * PI * uniform(&mut rng);
            WaveComponent {
                omega,
                amplitude: (2.0 * spectrum.density(omega) * dw).sqrt(),
                phase,
            }
        })
        .collect()
}

/// The elevation of a train at time t, m.
pub fn elevation(components: &[WaveComponent], t: f64) -> f64 {
    components
        .iter()
        .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
        .fold(0.0, |a, b| a + b)
}

#[cfg(test)]
mod tests {
    use super::super::spectrum::Shape;
    use super::*;

    #[test]
    fn realisations_are_reproducible_and_distinct() {
        let s = Spectrum::new(Shape::Jonswap { gamma: 3.3 }, 2.0, 8.0).unwrap();
        let a = components(&s, [0.4, 2.5], 200, 7, 3);
        let b = components(&s, [0.4, 2.5], 200, 7, 3);
        assert_eq!(a, b, "same seed and realisation, same bits");
        let c = components(&s, [0.4, 2.5], 200, 7, 4);
        let d = components(&s, [0.4, 2.5], 200, 8, 3);
        assert!(a[0].phase != c[0].phase && a[0].phase != d[0].phase);
        // Every frequency inside its own bin.
        let dw = 2.1 / 200.0;
        for (j, c) in a.iter().enumerate() {
            assert!(c.omega >= 0.4 + j as f64 * dw && c.omega < 0.4 + (j + 1) as f64 * dw);
            assert!((0.0..2.0 * PI).contains(&c.phase));
        }
    }

    #[test]
    fn record_variance_matches_the_spectrum() {
        // The variance of a synthesised record is sum a_j^2 / 2 in expectation over the phases;
        // with fine bins it is m0 = Hs^2/16 up to the energy outside the band (PM below 0.5 w_p:
        // e^-20; above 5 w_p: 1 - exp(-5/4 / 625) = 0.2 %). Time average of zeta^2 over 2000 s at
        // 0.25 s, mean of 20 realisations: tolerance 3 % (the sampling spread of the mean is
        // about 1.5 % for 1000-s correlation-free blocks of a narrow spectrum).
        let s = Spectrum::new(Shape::PiersonMoskowitz, 4.0, 10.0).unwrap();
        let band = [0.5 * s.omega_p, 5.0 * s.omega_p];
        let mut mean = 0.0;
        for r in 0..20 {
            let c = components(&s, band, 300, 11, r);
            let n = 8000;
            let var: f64 = (0..n)
                .map(|i| elevation(&c, 0.25 * i as f64).powi(2))
                .sum::<f64>()
                / n as f64;
            mean += var / 20.0;
        }
        assert!(
            (mean / 1.0 - 1.0).abs() < 0.03,
            "variance {mean} m^2, m0 = 1"
        );
    }
}
