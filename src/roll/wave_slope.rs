//! How much of a wave's slope rolls the ship (docs/method.md 3.3): the ship-length factor of
//! oblique seas, and the attenuation of the effective wave slope in waves short against the
//! breadth and the draught. Both are 1 in long beam waves, where the roll moment is the IS Code's
//! W GM r k (H/2).

/// sin(x)/x, 1 at 0 (series below |x| = 1e-4, where it is exact to rounding).
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// The ship-length factor sin(X)/X, X = k L cos(mu) / 2, of a prismatic hull of waterline length
/// `length` (m) at heading `heading` (rad, pi/2 = beam seas) in a wave of number `k` (rad/m): the
/// wave slope cos(k x cos mu - omega t) integrated along -L/2 < x < L/2, over its value at
/// amidships. 1 in beam seas and for waves long against the ship; 0 where the wave length along
/// the ship, lambda / |cos mu|, equals L (the moments of the two halves cancel); negative beyond,
/// where the moment is in antiphase with the wave at amidships.
pub fn length_factor(k: f64, length: f64, heading: f64) -> f64 {
    sinc(0.5 * k * length * heading.cos())
}

/// The largest wave slope k H / 2 for which capsize treats its wave excitation as within the
/// range it is meant for, deg (docs/method.md 3.3): 10 deg, k H / 2 = 0.175 rad, a steepness
/// H / lambda = 1/18. The moment is linear in the wave amplitude (first-order Stokes waves,
/// linear Froude-Krylov pressure); the second-order Stokes harmonic has k a / 2 of the first
/// one's amplitude, 8.7 % at this slope, so above it the linear wave is off by more than about a
/// tenth, and the breaking limit H = lambda / 7 (25.7 deg) is not far.
pub const LINEAR_SLOPE_LIMIT_DEG: f64 = 10.0;

/// The wave slope k H / 2 of a wave of number `k` (rad/m) and height `height` (m; Hs with k_p
/// for an irregular sea), deg.
pub fn slope_deg(k: f64, height: f64) -> f64 {
    (0.5 * k * height).to_degrees()
}

/// Whether a wave slope (deg) lies in the range the linear excitation is meant for.
pub fn in_linear_range(slope_deg: f64) -> bool {
    slope_deg <= LINEAR_SLOPE_LIMIT_DEG
}

/// The height at which the wave slope of waves of number `k` reaches [`LINEAR_SLOPE_LIMIT_DEG`], m.
pub fn linear_limit_height(k: f64) -> f64 {
    2.0 * LINEAR_SLOPE_LIMIT_DEG.to_radians() / k
}

/// The wave number the slopes of a study are measured with, rad/m: the deep-water k = omega^2 / g
/// of the regular wave, or, in an irregular sea of peak period `peak_period` (s), that of the peak,
/// k_p = (2 pi / T_p)^2 / g (the slope is then k_p Hs / 2).
pub fn study_wave_number(regular_k: f64, peak_period: Option<f64>) -> f64 {
    match peak_period {
        Some(tp) => (2.0 * std::f64::consts::PI / tp).powi(2) / crate::G,
        None => regular_k,
    }
}

/// What a slope is measured from, in words.
pub fn slope_basis(irregular: bool) -> &'static str {
    if irregular {
        "k_p Hs / 2, k_p = (2 pi / T_p)^2 / g of the spectral peak (deep water), in deg"
    } else {
        "k H / 2, k = 2 pi / lambda of the regular wave (deep water), in deg"
    }
}

/// The slope of a limit in words beside it: "the wave slope is 7.1 deg" or, outside the linear
/// range, with the caveat.
pub fn slope_note(slope: f64) -> String {
    if in_linear_range(slope) {
        format!("the wave slope is {slope:.1} deg")
    } else {
        format!(
            "the wave slope is {slope:.1} deg, above the {LINEAR_SLOPE_LIMIT_DEG} deg the linear wave excitation is meant for: the limit describes the model there, not the ship"
        )
    }
}

/// (sin u - u cos u) / u^3, 1/3 at 0.
fn cubic_kernel(u: f64) -> f64 {
    if u.abs() < 1e-2 {
        let u2 = u * u;
        1.0 / 3.0 - u2 / 30.0 + u2 * u2 / 840.0
    } else {
        (u.sin() - u * u.cos()) / (u * u * u)
    }
}

/// (1 - e^-s (1 + s)) / s^2, 1/2 at 0: the depth weighting of the side pressure about the
/// waterline.
fn side_depth_kernel(s: f64) -> f64 {
    if s < 1e-3 {
        0.5 - s / 3.0 + s * s / 8.0
    } else {
        (-(-s).exp_m1() - s * (-s).exp()) / (s * s)
    }
}

/// (1 - e^-s) / s, 1 at 0: the mean of the depth decay e^-kz over the draught.
fn mean_decay(s: f64) -> f64 {
    if s < 1e-8 { 1.0 } else { -(-s).exp_m1() / s }
}

/// The short-wave factor of the effective wave slope: the Froude-Krylov roll moment of the
/// incident wave on a box section of the ship's breadth `breadth` and draught `draft` (m), whose
/// centre of gravity is placed so that its GM equals the ship's `gm` (m), over the same moment
/// in the long-wave limit, W GM k a sin(mu). The pressure rho g a e^(k z) cos(k y sin mu + ...)
/// (deep water, z up from the waterline) integrated over the bottom and the sides gives
/// (docs/method.md 3.3, u = k b |sin mu|, s = k d, b = B/2):
///
///   F = [2 b^3 e^-s (sin u - u cos u)/u^3 - 2 b sinc(u) (d^2 D(s) + z_G d (1 - e^-s)/s)] / (B d GM)
///
/// with D(s) = (1 - e^-s (1 + s)) / s^2 and z_G = B^2 / (12 d) - d/2 - GM, the height of the
/// equivalent box's G above the waterline. F = 1 as k -> 0, so the long-wave moment stays the IS
/// Code's; it falls as the pressure decays over the draught and averages out over the breadth,
/// and changes sign past the first zero (the moment in antiphase).
pub fn section_factor(k: f64, heading: f64, breadth: f64, draft: f64, gm: f64) -> f64 {
    let b = 0.5 * breadth;
    let u = k * b * heading.sin().abs();
    let s = k * draft;
    let z_g = breadth * breadth / (12.0 * draft) - 0.5 * draft - gm;
    let bottom = 2.0 * b * b * b * (-s).exp() * cubic_kernel(u);
    let sides =
        -2.0 * b * sinc(u) * (draft * draft * side_depth_kernel(s) + z_g * draft * mean_decay(s));
    (bottom + sides) / (breadth * draft * gm)
}

/// Below this value of the box factor at the reference wave, the short-wave factor is not
/// normalised (the ship's own resonant beam wave is already so short against its section that the
/// ratio would be meaningless): [`short_wave_factor`] is then 1.
pub const MIN_REFERENCE_SECTION_FACTOR: f64 = 0.2;

/// The short-wave factor applied to the effective wave slope coefficient r (docs/method.md 3.3):
///
///   S(k, mu) = min(1, F(k, mu) / F(k_R, 90 deg))
///
/// with F the Froude-Krylov box factor [`section_factor`] and k_R the wave number of the beam
/// wave at the ship's natural roll period, the wave for which the IS Code's r was fitted. S = 1 at
/// that wave and for every longer wave (so the long-wave limit of the moment is today's
/// W GM r k a), and it falls with F for shorter waves, where the pressure decays over the draught
/// and averages out over the breadth. A `reference_factor` = F(k_R, 90 deg) below
/// [`MIN_REFERENCE_SECTION_FACTOR`] gives 1.
pub fn short_wave_factor(
    k: f64,
    heading: f64,
    breadth: f64,
    draft: f64,
    gm: f64,
    reference_factor: f64,
) -> f64 {
    if reference_factor < MIN_REFERENCE_SECTION_FACTOR {
        return 1.0;
    }
    (section_factor(k, heading, breadth, draft, gm) / reference_factor).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Simpson's rule with `n` (even) intervals.
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let mut s = f(a) + f(b);
        for i in 1..n {
            s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    #[test]
    fn the_length_factor_is_the_mean_wave_slope_along_the_waterline() {
        // Independent: the amplitude of (1/L) int cos(k x cos mu - omega t) dx over the hull,
        // found as the norm of its cos(omega t) and sin(omega t) parts by Simpson's rule. The
        // 52 m coaster's waterline (49.8 m) in its resonant wave (T = 5.54 s, lambda = 47.9 m).
        let (length, k) = (49.8, (2.0 * std::f64::consts::PI / 5.54).powi(2) / crate::G);
        for mu_deg in [90.0f64, 75.0, 60.0, 45.0, 30.0, 10.0, 0.0] {
            let mu = mu_deg.to_radians();
            let kx = k * mu.cos();
            let c = simpson(|x| (kx * x).cos(), -length / 2.0, length / 2.0, 2000) / length;
            let s = simpson(|x| (kx * x).sin(), -length / 2.0, length / 2.0, 2000) / length;
            let direct = c.hypot(s) * c.signum();
            let f = length_factor(k, length, mu);
            assert!((f - direct).abs() < 1e-10, "{mu_deg} deg: {f} vs {direct}");
        }
        // Beam seas: 1; a wave whose length along the ship is L: 0.
        assert_eq!(length_factor(k, length, std::f64::consts::FRAC_PI_2), 1.0);
        let mu = (2.0 * std::f64::consts::PI / (k * length)).acos();
        assert!(length_factor(k, length, mu).abs() < 1e-12);
    }

    /// The roll moment about G of the incident-wave pressure on a box B x d by direct numerical
    /// integration over its bottom and sides (Simpson), as the amplitude of its cos and sin
    /// parts, over the long-wave moment rho g B d GM k a |sin mu| (rho g a = 1).
    fn box_moment_numerically(k: f64, mu: f64, breadth: f64, draft: f64, gm: f64) -> f64 {
        let b = breadth / 2.0;
        let ky = k * mu.sin().abs();
        let z_g = breadth * breadth / (12.0 * draft) - draft / 2.0 - gm;
        // p(y, z, t) = e^(k z) cos(ky y - omega t) = e^(kz) [cos(ky y) cos wt + sin(ky y) sin wt].
        // Moment M = int_bottom y p dy + int_sides (z - z_G) [p(b) - p(-b)] dz, evaluated for
        // the sin(wt) part (the cos part vanishes by symmetry) and the cos part (checked to be 0).
        let part = |phase: fn(f64) -> f64| {
            let bottom = simpson(|y| y * (-k * draft).exp() * phase(ky * y), -b, b, 4000);
            let sides = simpson(
                |z| (z - z_g) * (k * z).exp() * (phase(ky * b) - phase(-ky * b)),
                -draft,
                0.0,
                4000,
            );
            bottom + sides
        };
        let sin_part = part(f64::sin);
        let cos_part = part(f64::cos);
        assert!(cos_part.abs() < 1e-9 * (1.0 + sin_part.abs()), "{cos_part}");
        sin_part / (breadth * draft * gm * ky)
    }

    #[test]
    fn the_section_factor_is_the_froude_krylov_moment_of_a_box() {
        // Boxes of the coasters' and the barge's proportions, beam and oblique waves from long
        // (k B = 0.01) to shorter than the breadth (k B = 8).
        for (breadth, draft, gm) in [(9.0, 2.6, 0.9), (9.5, 3.3, 0.6), (12.0, 4.0, 1.0)] {
            for kb in [0.01, 0.3, 1.0, 2.0, 4.0, 8.0] {
                for mu_deg in [90.0f64, 60.0, 30.0] {
                    let k = kb / breadth;
                    let mu = mu_deg.to_radians();
                    let f = section_factor(k, mu, breadth, draft, gm);
                    let direct = box_moment_numerically(k, mu, breadth, draft, gm);
                    assert!(
                        (f - direct).abs() < 1e-8 * (1.0 + direct.abs()),
                        "B {breadth} d {draft} GM {gm}, kB {kb}, mu {mu_deg}: {f} vs {direct}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_section_factor_is_one_in_long_waves_and_falls_in_short_ones() {
        // Long waves: 1 (the IS Code moment); head seas (no transverse wave number): the
        // depth decay alone, still finite.
        let f0 = section_factor(1e-9, std::f64::consts::FRAC_PI_2, 9.0, 2.6, 0.9);
        assert!((f0 - 1.0).abs() < 1e-6, "{f0}");
        let head = section_factor(0.1, 0.0, 9.0, 2.6, 0.9);
        assert!(head.is_finite());
        // Monotone fall over the range of real seas for the 45 m coaster (T 4 to 12 s).
        let mut last = 1.0;
        for t in [12.0, 10.0, 8.0, 6.0, 5.0, 4.0] {
            let k = (2.0 * std::f64::consts::PI / t).powi(2) / crate::G;
            let f = section_factor(k, std::f64::consts::FRAC_PI_2, 9.0, 2.6, 0.9);
            assert!(f < last && f > 0.0, "T {t}: {f} after {last}");
            last = f;
        }
    }

    #[test]
    fn wave_slope_is_k_h_over_2_in_degrees() {
        // lambda = 48 m, H = 2.53 m: k = 2 pi / 48 = 0.1309 rad/m, k H / 2 = 0.16559 rad = 9.4875 deg.
        let k = 2.0 * std::f64::consts::PI / 48.0;
        assert!((super::slope_deg(k, 2.53) - 9.4875).abs() < 1e-9);
        assert!(super::in_linear_range(9.49) && !super::in_linear_range(10.01));
        // The breaking wave H = lambda / 7 has slope pi / 7 rad = 25.71 deg whatever lambda.
        assert!((super::slope_deg(k, 48.0 / 7.0) - 180.0 / 7.0).abs() < 1e-12);
        // 10 deg is H / lambda = 10 pi / 180 / pi = 1/18.
        let h = super::linear_limit_height(k);
        assert!((h / 48.0 - 1.0 / 18.0).abs() < 1e-12);
        // Irregular: k_p of T_p = 5.54 s is 0.13112 rad/m (lambda_p = 47.9 m).
        assert!((super::study_wave_number(0.0, Some(5.54)) - 0.131_120).abs() < 1e-6);
    }
}
