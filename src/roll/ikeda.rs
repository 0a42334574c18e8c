//! Roll damping by the simplified Ikeda method (Kawahara, Maekawa & Ikeda 2012), following
//! its published regressions and original Fortran NLRD.f (docs/method.md 3.2): friction, wave, eddy and bilge keel components,
//! Ikeda's forward-speed corrections with hull lift, the validity ranges checked per parameter,
//! and the fit of the equivalent linear damping by B1 phi' + B2 phi'|phi'| (+ B3 phi'^3 where
//! needed) over the amplitudes the basin explores, or its two-amplitude split (docs/method.md 3.2).
//!
//! Conventions: SI throughout, g = [`crate::G`], exact pi, roll amplitude in radians at the
//! interface (converted to degrees only where the regression wants degrees). OG is positive
//! *downward* from the waterline to G (NLRD.f), so OG = d - KG.
//!
//! Outside the validity ranges the regressions extrapolate badly (Alexandersson, Mao & Ringsberg
//! 2021), so the geometric ratios fed to the *regressions* (wave, eddy C_R, bilge keel) are
//! clamped to their ranges and a [`RangeWarning`] says so. The physical parts (Kato's friction
//! formula, the nondimensionalisation, Ikeda's eddy prefactor rho Lpp d^4 omega phi_a, hull lift)
//! use the real hull. omega^ > 1 cannot be clamped meaningfully: it is evaluated as is and
//! reported as extrapolated.

use std::f64::consts::PI;
use std::fmt;

use serde::Serialize;

use crate::G;

/// Validity range of B/d (NLRD.f).
pub const RANGE_BD: [f64; 2] = [2.5, 4.5];
/// Validity range of CB (NLRD.f).
pub const RANGE_CB: [f64; 2] = [0.5, 0.85];
/// Validity range of CM (NLRD.f).
pub const RANGE_CM: [f64; 2] = [0.90, 0.99];
/// Validity range of OG/d, OG positive downward (NLRD.f).
pub const RANGE_OGD: [f64; 2] = [-1.5, 0.2];
/// Validity range of lBK/Lpp, checked only with bilge keels (NLRD.f).
pub const RANGE_LBKL: [f64; 2] = [0.05, 0.4];
/// Validity range of bBK/B, checked only with bilge keels (NLRD.f).
pub const RANGE_BBKB: [f64; 2] = [0.01, 0.06];
/// Validity range of omega^ = omega sqrt(B/2g); the method gives no lower limit.
pub const RANGE_OMEGA_HAT: [f64; 2] = [0.0, 1.0];

/// 8/(3 pi): the equivalent-linearisation factor of a quadratic damping term at harmonic roll
/// (energy balance over one cycle, docs/method.md 3.2).
const QUADRATIC_TO_LINEAR: f64 = 8.0 / (3.0 * PI);

/// Hull data the regression needs (SI).
#[derive(Debug, Clone, Serialize)]
pub struct IkedaHull {
    /// Lpp, m.
    pub lpp: f64,
    /// B, m.
    pub breadth: f64,
    /// d, m.
    pub draft: f64,
    /// CB.
    pub block_coefficient: f64,
    /// CM.
    pub midship_coefficient: f64,
    /// OG, m, from the waterline *down* to G: OG = d - KG.
    pub og: f64,
    /// Bilge keels as (lBK/Lpp, bBK/B), if any. A zero length or breadth means no bilge keels
    /// (so that a sweep `bilge_keel.breadth_ratio = 0` is the bare hull, not a clamped keel).
    pub bilge_keel: Option<(f64, f64)>,
    /// Forward speed, m/s.
    pub speed: f64,
    /// Water density, kg/m^3.
    pub water_density: f64,
    /// Kinematic viscosity, m^2/s (1.14e-6).
    pub kinematic_viscosity: f64,
}

/// One value per damping component.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Components {
    /// Skin friction B_F.
    pub friction: f64,
    /// Wave making B_W.
    pub wave: f64,
    /// Eddy making B_E.
    pub eddy: f64,
    /// Bilge keel B_BK.
    pub bilge_keel: f64,
    /// Hull lift B_L (0 at zero speed).
    pub lift: f64,
}

impl Components {
    /// Sum of all components.
    pub fn total(&self) -> f64 {
        self.friction + self.wave + self.eddy + self.bilge_keel + self.lift
    }
}

/// A validity-range finding.
#[derive(Debug, Clone, Serialize)]
pub struct RangeWarning {
    /// Parameter name, e.g. "B/d".
    pub parameter: String,
    /// Its value.
    pub value: f64,
    /// Valid range [lo, hi].
    pub range: [f64; 2],
    /// What was done: "clamped to 4.5" or "extrapolated".
    pub action: String,
}

impl fmt::Display for RangeWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "ikeda: `{}` = {} is outside the validity range [{}, {}]; {}",
            self.parameter, self.value, self.range[0], self.range[1], self.action
        )
    }
}

/// The damping at one roll amplitude and frequency.
#[derive(Debug, Clone, Serialize)]
pub struct IkedaDamping {
    /// Roll amplitude, rad.
    #[serde(rename = "roll_amplitude_rad")]
    pub roll_amplitude: f64,
    /// Roll frequency, rad/s.
    #[serde(rename = "frequency_rad_s")]
    pub frequency: f64,
    /// omega^ = omega sqrt(B / 2g).
    pub frequency_hat: f64,
    /// Nondimensional B44^ components.
    pub nondimensional: Components,
    /// Dimensional equivalent linear B44 components, N m s/rad.
    #[serde(rename = "dimensional_n_m_s_rad")]
    pub dimensional: Components,
    /// Findings outside the regression's validity ranges.
    pub warnings: Vec<RangeWarning>,
}

/// Linear, quadratic and cubic roll damping for the time-domain equation, from the equivalent
/// linear damping of simplified Ikeda (docs/method.md 3.2).
#[derive(Debug, Clone, Serialize)]
pub struct DampingSplit {
    /// Linear damping B1, N m s/rad.
    #[serde(rename = "b1_n_m_s_rad")]
    pub b1: f64,
    /// Quadratic damping B2, N m s^2/rad^2 (never negative).
    #[serde(rename = "b2_n_m_s2_rad2")]
    pub b2: f64,
    /// Cubic damping B3, N m s^3/rad^3 (never negative; 0 for the two-amplitude split and
    /// whenever B1 + B2 alone follow Ikeda to [`EXACT_TWO_TERM`]).
    #[serde(rename = "b3_n_m_s3_rad3")]
    pub b3: f64,
    /// The damping at half the reference amplitude.
    pub at_half: IkedaDamping,
    /// The damping at the reference amplitude.
    pub at_full: IkedaDamping,
    /// How B1, B2 and B3 were obtained.
    pub note: String,
    /// Problems of the split itself (range findings are in `at_half` and `at_full`).
    pub warnings: Vec<String>,
    /// B_eq(phi_a) of Ikeda and of the fitted model over the amplitudes the fit used (empty for
    /// the two-amplitude split).
    pub equivalent_curve: Vec<EquivalentPoint>,
}

/// One amplitude of a damping fit: Ikeda's equivalent linear damping and the fit's.
#[derive(Debug, Clone, Serialize)]
pub struct EquivalentPoint {
    /// Roll amplitude phi_a, deg.
    pub amplitude_deg: f64,
    /// Simplified Ikeda B_eq, N m s/rad.
    pub ikeda_n_m_s_rad: f64,
    /// B1 + (8/(3 pi)) omega phi_a B2 + (3/4) omega^2 phi_a^2 B3 of the fit, N m s/rad.
    pub fit_n_m_s_rad: f64,
}

/// Amplitudes of the least-squares fit: this many, evenly from [`FIT_FIRST_AMPLITUDE_DEG`] to
/// the largest amplitude of interest (0.8 phi_v).
pub const FIT_POINTS: usize = 12;
/// Smallest amplitude of the least-squares fit and of its error measure, deg: below 5 deg a
/// roll hardly matters to a safe basin, and the bilge keel regression is least certain there.
pub const FIT_FIRST_AMPLITUDE_DEG: f64 = 5.0;
/// Amplitudes at which the error of a damping model against Ikeda is measured: every quarter
/// of a fit interval, so the largest error between the fit points is seen too.
pub const ERROR_POINTS: usize = 4 * (FIT_POINTS - 1) + 1;
/// Largest relative error of B1 + B2 alone at which B3 stays 0: the two-term model is then
/// Ikeda's own form to rounding (a hull without bilge keels: friction, wave and lift do not
/// depend on the amplitude and the eddy term is proportional to it), and the roll equation
/// keeps no cubic term.
pub const EXACT_TWO_TERM: f64 = 1e-6;
/// Relative error (%) of a damping model against Ikeda above which capsize warns.
pub const FIT_WARNING_PCT: f64 = 15.0;

/// (3/4) omega^2 phi_a^2: the equivalent linearisation factor of a cubic damping term
/// B3 phi'^3 at harmonic roll phi_a cos(omega t) (energy balance over one cycle:
/// <phi'^4> / <phi'^2> = (3/4) omega^2 phi_a^2).
pub fn cubic_to_linear(omega: f64, amplitude: f64) -> f64 {
    0.75 * omega * omega * amplitude * amplitude
}

/// The amplitude range (rad) of the damping fit and its error measure: [`FIT_FIRST_AMPLITUDE_DEG`]
/// (or half of `largest` if that is smaller) to `largest`.
pub fn fit_range(largest: f64) -> [f64; 2] {
    [
        FIT_FIRST_AMPLITUDE_DEG.to_radians().min(largest / 2.0),
        largest,
    ]
}

/// `n` amplitudes evenly over `range` (rad), both ends included.
fn spread(range: [f64; 2], n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| range[0] + (range[1] - range[0]) * k as f64 / (n - 1) as f64)
        .collect()
}

/// B1, B2, B3 (all >= 0) minimising the sum of squared *relative* errors
/// sum_i ((B1 + x_i B2 + z_i B3 - y_i) / y_i)^2, x = (8/(3 pi)) omega phi_a,
/// z = (3/4) omega^2 phi_a^2, over the amplitudes `amplitudes` (rad) with Ikeda values `beq`
/// (N m s/rad), at `omega` (rad/s). `cubic` false keeps B3 = 0.
///
/// Non-negative least squares by enumeration: the solution is the unconstrained least-squares
/// solution on the set of its positive coefficients (Lawson & Hanson 1974, ch. 23), so of the
/// subsets of columns whose unconstrained solution is non-negative the one with the smallest
/// residual is the optimum. Each subset is solved by SVD of the weighted, column-scaled design
/// matrix. Subsets are tried in a fixed order and a tie keeps the first: deterministic.
pub fn fit_curve(amplitudes: &[f64], beq: &[f64], omega: f64, cubic: bool) -> [f64; 3] {
    use nalgebra::{DMatrix, DVector};
    let columns = |a: f64| {
        [
            1.0,
            QUADRATIC_TO_LINEAR * omega * a,
            cubic_to_linear(omega, a),
        ]
    };
    let n_cols = if cubic { 3 } else { 2 };
    let weight = |y: f64| if y != 0.0 { 1.0 / y.abs() } else { 1.0 };
    let residual = |c: &[f64; 3]| -> f64 {
        amplitudes
            .iter()
            .zip(beq)
            .map(|(&a, &y)| {
                let col = columns(a);
                let model = c[0] * col[0] + c[1] * col[1] + c[2] * col[2];
                ((model - y) * weight(y)).powi(2)
            })
            .sum()
    };
    let mut best = ([0.0; 3], residual(&[0.0; 3]));
    for mask in 1u32..(1 << n_cols) {
        let used: Vec<usize> = (0..n_cols).filter(|j| mask & (1 << j) != 0).collect();
        let mut a = DMatrix::<f64>::zeros(amplitudes.len(), used.len());
        let mut b = DVector::<f64>::zeros(amplitudes.len());
        for (i, (&amp, &y)) in amplitudes.iter().zip(beq).enumerate() {
            let col = columns(amp);
            for (k, &j) in used.iter().enumerate() {
                a[(i, k)] = col[j] * weight(y);
            }
            b[i] = y * weight(y);
        }
        // Column scaling: each column to unit norm, so the SVD sees a well-scaled matrix.
        let norms: Vec<f64> = (0..used.len()).map(|k| a.column(k).norm()).collect();
        if norms.iter().any(|&s| !(s > 0.0 && s.is_finite())) {
            continue;
        }
        for (k, &s) in norms.iter().enumerate() {
            a.column_mut(k).scale_mut(1.0 / s);
        }
        let Ok(x) = a.svd(true, true).solve(&b, 0.0) else {
            continue;
        };
        let mut c = [0.0; 3];
        for (k, &j) in used.iter().enumerate() {
            c[j] = x[k] / norms[k];
        }
        if c.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            continue;
        }
        let r = residual(&c);
        if r < best.1 {
            best = (c, r);
        }
    }
    best.0
}

/// Equivalent linear damping B1 + (8/(3 pi)) omega phi_a B2 + (3/4) omega^2 phi_a^2 B3
/// (N m s/rad) of the roll equation's damping at frequency `omega` (rad/s) and amplitude
/// `amplitude` (rad); B3 = 0 contributes nothing (not even rounding).
pub fn equivalent_cubic(b: [f64; 3], omega: f64, amplitude: f64) -> f64 {
    let two = equivalent_linear(b[0], b[1], omega, amplitude);
    if b[2] == 0.0 {
        two
    } else {
        two + cubic_to_linear(omega, amplitude) * b[2]
    }
}

/// How far a damping model B1, B2, B3 is from simplified Ikeda over `range` (rad).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct FitError {
    /// Largest |model - Ikeda| / |Ikeda| over the range, % (`None` in JSON if not finite: Ikeda
    /// is zero somewhere in the range).
    #[serde(rename = "max_error_pct")]
    pub max_pct: f64,
    /// The amplitude of that largest error, deg.
    #[serde(rename = "at_deg")]
    pub at_deg: f64,
    /// The range the error was measured over, deg.
    #[serde(rename = "range_deg")]
    pub range_deg: [f64; 2],
    /// Whether Ikeda's B_eq is zero or negative somewhere in the range (an extrapolated
    /// regression; relative errors then mean little).
    pub ikeda_not_positive: bool,
}

/// The largest relative error of the damping `b` = [B1, B2, B3] against simplified Ikeda at
/// [`ERROR_POINTS`] amplitudes evenly over `range` (rad), at `omega`.
pub fn fit_error(hull: &IkedaHull, b: [f64; 3], omega: f64, range: [f64; 2]) -> FitError {
    let mut out = FitError {
        max_pct: 0.0,
        at_deg: range[0].to_degrees(),
        range_deg: [range[0].to_degrees(), range[1].to_degrees()],
        ikeda_not_positive: false,
    };
    for a in spread(range, ERROR_POINTS) {
        let y = damping(hull, a, omega).dimensional.total();
        out.ikeda_not_positive |= y <= 0.0 || y.is_nan();
        let e = 100.0 * ((equivalent_cubic(b, omega, a) - y) / y).abs();
        // NaN (y = 0 with a zero model) counts as infinite.
        let e = if e.is_nan() { f64::INFINITY } else { e };
        if e > out.max_pct {
            out.max_pct = e;
            out.at_deg = a.to_degrees();
        }
    }
    out
}

/// B1, B2 and, where needed, B3 by the relative least squares of [`fit_curve`] against Ikeda's
/// equivalent linear damping at [`FIT_POINTS`] amplitudes over [`fit_range`]`(largest)`, i.e.
/// 5 deg to `largest` (rad; the basin explores rolls up to about 0.8 phi_v), all at `omega`.
/// First B1 + B2 alone; if they leave a relative error above [`EXACT_TWO_TERM`], B3 is
/// fitted with them. All three are non-negative (non-negative least squares, not clamping).
/// `reference` (rad) is the amplitude whose components are reported beside half of it.
pub fn split_fit(hull: &IkedaHull, largest: f64, reference: f64, omega: f64) -> DampingSplit {
    split_fit_with(hull, largest, reference, omega, true)
}

/// [`split_fit`], with `allow_cubic` false: B1 and B2 alone, B3 = 0 whatever the error.
pub fn split_fit_with(
    hull: &IkedaHull,
    largest: f64,
    reference: f64,
    omega: f64,
    allow_cubic: bool,
) -> DampingSplit {
    let range = fit_range(largest);
    let amplitudes = spread(range, FIT_POINTS);
    let beq: Vec<f64> = amplitudes
        .iter()
        .map(|&a| damping(hull, a, omega).dimensional.total())
        .collect();
    let two = fit_curve(&amplitudes, &beq, omega, false);
    let two_error = amplitudes
        .iter()
        .zip(&beq)
        .map(|(&a, &y)| ((equivalent_cubic(two, omega, a) - y) / y).abs())
        .fold(
            0.0,
            |m: f64, e| if e.is_nan() { f64::INFINITY } else { m.max(e) },
        );
    let cubic = allow_cubic && two_error > EXACT_TWO_TERM;
    let [b1, b2, b3] = if cubic {
        fit_curve(&amplitudes, &beq, omega, true)
    } else {
        two
    };
    let mut warnings = Vec::new();
    let range_text = format!(
        "{:.1} to {:.1} deg",
        range[0].to_degrees(),
        range[1].to_degrees()
    );
    if let Some(y) = beq.iter().find(|y| **y <= 0.0 || y.is_nan()) {
        warnings.push(format!(
            "ikeda fit: the simplified Ikeda B_eq is not positive ({y:.6e} N m s/rad) within {range_text}: the regressions are extrapolated beyond their use; the fit keeps every coefficient >= 0"
        ));
    }
    let equivalent_curve = amplitudes
        .iter()
        .zip(&beq)
        .map(|(&a, &y)| EquivalentPoint {
            amplitude_deg: a.to_degrees(),
            ikeda_n_m_s_rad: y,
            fit_n_m_s_rad: equivalent_cubic([b1, b2, b3], omega, a),
        })
        .collect();
    let terms = if cubic {
        "B_eq = B1 + (8/(3 pi)) omega phi_a B2 + (3/4) omega^2 phi_a^2 B3 (B1 + B2 alone left a relative error above 1e-6)"
    } else if two_error > EXACT_TWO_TERM {
        "B_eq = B1 + (8/(3 pi)) omega phi_a B2 (B3 = 0: a cubic term would make the basin's RK4 step unstable)"
    } else {
        "B_eq = B1 + (8/(3 pi)) omega phi_a B2 (exact to 1e-6, so B3 = 0)"
    };
    DampingSplit {
        b1,
        b2,
        b3,
        at_half: damping(hull, reference / 2.0, omega),
        at_full: damping(hull, reference, omega),
        note: format!(
            "non-negative least squares of relative error, {terms}, against simplified Ikeda at {FIT_POINTS} amplitudes from {range_text} (up to 0.8 phi_v, the rolls the basin explores), omega = {omega:.6} rad/s"
        ),
        warnings,
        equivalent_curve,
    }
}

/// omega^ = omega sqrt(B / 2g), the nondimensional roll frequency of the regression.
pub fn omega_hat(breadth: f64, omega: f64) -> f64 {
    omega * (breadth / (2.0 * G)).sqrt()
}

/// rho V B^2 / sqrt(B / 2g) with V = Lpp B d CB, N m s: B44 = B44^ times this.
pub fn scale(hull: &IkedaHull) -> f64 {
    let volume = hull.lpp * hull.breadth * hull.draft * hull.block_coefficient;
    hull.water_density * volume * hull.breadth.powf(2.0) / (hull.breadth / (2.0 * G)).sqrt()
}

/// Checks that the hull data and the evaluation point can be evaluated at all (positive sizes,
/// coefficients in (0, 1], finite OG, non-negative speed and bilge keel ratios, positive roll
/// amplitude and frequency). Validity *ranges* are not errors; [`damping`] warns about them.
pub fn validate(hull: &IkedaHull, roll_amplitude: f64, omega: f64) -> crate::Result<()> {
    let positive = [
        ("hull.lpp_m", hull.lpp),
        ("hull.breadth_m", hull.breadth),
        ("hull.draft_m", hull.draft),
        ("hull.water_density_t_m3", hull.water_density),
        ("kinematic viscosity", hull.kinematic_viscosity),
        ("roll amplitude (rad)", roll_amplitude),
        ("roll frequency (rad/s)", omega),
    ];
    for (name, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return Err(crate::input_err!(
                "ikeda damping: `{name}` must be a positive finite number; found {value}"
            ));
        }
    }
    let coefficients = [
        ("hull.block_coefficient", hull.block_coefficient),
        ("hull.midship_coefficient", hull.midship_coefficient),
    ];
    for (name, value) in coefficients {
        if !(value.is_finite() && value > 0.0 && value <= 1.0) {
            return Err(crate::input_err!(
                "ikeda damping: `{name}` must lie in (0, 1]; found {value}"
            ));
        }
    }
    if !hull.og.is_finite() {
        return Err(crate::input_err!(
            "ikeda damping: OG = draft - `hull.kg_m` must be finite; found {}",
            hull.og
        ));
    }
    if !(hull.speed.is_finite() && hull.speed >= 0.0) {
        return Err(crate::input_err!(
            "ikeda damping: `hull.speed_kn` must be zero or positive; found {} m/s",
            hull.speed
        ));
    }
    if let Some((length_ratio, breadth_ratio)) = hull.bilge_keel {
        for (name, value) in [
            ("bilge_keel.length_ratio", length_ratio),
            ("bilge_keel.breadth_ratio", breadth_ratio),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(crate::input_err!(
                    "ikeda damping: `{name}` must be zero or positive; found {value}"
                ));
            }
        }
    }
    Ok(())
}

/// Equivalent linear roll damping at amplitude `roll_amplitude` (rad) and frequency `omega` (rad/s).
///
/// Inputs are assumed to pass [`validate`] (non-positive sizes, amplitude or frequency give
/// non-finite results). Range findings are returned in `warnings`, never as errors.
pub fn damping(hull: &IkedaHull, roll_amplitude: f64, omega: f64) -> IkedaDamping {
    let phi = roll_amplitude;
    let phi_deg = phi.to_degrees();
    let bd = hull.breadth / hull.draft;
    let ogd = hull.og / hull.draft;
    let w_hat = omega_hat(hull.breadth, omega);
    let scale = scale(hull);

    let mut warnings = Vec::new();
    // The regressions see clamped ratios; the physical parts use the real ones.
    let bd_r = clamp_to_range("B/d", bd, RANGE_BD, &mut warnings);
    let cb_r = clamp_to_range("CB", hull.block_coefficient, RANGE_CB, &mut warnings);
    let cm_r = clamp_to_range("CM", hull.midship_coefficient, RANGE_CM, &mut warnings);
    let ogd_r = clamp_to_range("OG/d", ogd, RANGE_OGD, &mut warnings);
    let keels = bilge_keel_ratios(hull.bilge_keel).map(|(lbkl, bbkb)| {
        (
            clamp_to_range("lBK/Lpp", lbkl, RANGE_LBKL, &mut warnings),
            clamp_to_range("bBK/B", bbkb, RANGE_BBKB, &mut warnings),
        )
    });
    if w_hat > RANGE_OMEGA_HAT[1] {
        warnings.push(RangeWarning {
            parameter: "omega^".to_string(),
            value: w_hat,
            range: RANGE_OMEGA_HAT,
            action: "extrapolated".to_string(),
        });
    }

    let mut friction = friction_zero_speed(hull, phi, omega);
    let wave_hat = wave_hat(bd_r, cb_r, cm_r, ogd_r, w_hat);
    // Ikeda's eddy form BE = (4/(3 pi)) rho Lpp d^4 omega phi_a C_R (reference, "Eddy"), with
    // the regression C_R at clamped ratios.
    let mut eddy = 4.0 / (3.0 * PI)
        * hull.water_density
        * hull.lpp
        * hull.draft.powf(4.0)
        * omega
        * phi
        * eddy_cr(bd_r, cb_r, cm_r, ogd_r);
    let bilge_keel_hat = keels.map_or(0.0, |(lbkl, bbkb)| {
        bilge_keel_hat(bd_r, cb_r, cm_r, ogd_r, lbkl, bbkb, phi_deg, w_hat)
    });
    let mut lift = 0.0;
    if hull.speed > 0.0 {
        let (friction_factor, eddy_factor) = speed_factors(hull, omega);
        friction *= friction_factor;
        eddy *= eddy_factor;
        lift = hull_lift(hull);
    }

    let dimensional = Components {
        friction,
        wave: wave_hat * scale,
        eddy,
        bilge_keel: bilge_keel_hat * scale,
        lift,
    };
    let nondimensional = Components {
        friction: friction / scale,
        wave: wave_hat,
        eddy: eddy / scale,
        bilge_keel: bilge_keel_hat,
        lift: lift / scale,
    };
    IkedaDamping {
        roll_amplitude,
        frequency: omega,
        frequency_hat: w_hat,
        nondimensional,
        dimensional,
        warnings,
    }
}

/// B1 and B2 from the equivalent linear damping at `amplitude / 2` and `amplitude` (rad), both
/// at `omega` (rad/s): solves `B_eq = B1 + (8/(3 pi)) omega phi_a B2` (docs/method.md 3.2) through
/// the two points. A negative B2 (the bilge keel regression can fall with amplitude) is set to
/// 0 with B1 = B_eq at the full amplitude; a negative B1 (B_eq growing faster than linearly, as
/// the bilge keel term does at large amplitude) is set to 0 with B2 alone giving B_eq at the
/// full amplitude. A warning says which.
pub fn split(hull: &IkedaHull, amplitude: f64, omega: f64) -> DampingSplit {
    let half = amplitude / 2.0;
    let at_half = damping(hull, half, omega);
    let at_full = damping(hull, amplitude, omega);
    let b_half = at_half.dimensional.total();
    let b_full = at_full.dimensional.total();
    let mut b2 = (b_full - b_half) / (QUADRATIC_TO_LINEAR * omega * (amplitude - half));
    let mut b1 = b_full - QUADRATIC_TO_LINEAR * omega * amplitude * b2;
    let mut warnings = Vec::new();
    if b2 < 0.0 {
        warnings.push(format!(
            "ikeda split: the equivalent linear damping falls with amplitude ({b_half:.6e} at \
             {:.3} deg, {b_full:.6e} N m s/rad at {:.3} deg), giving B2 = {b2:.6e}; B2 set to 0 \
             and B1 = B_eq at {:.3} deg",
            half.to_degrees(),
            amplitude.to_degrees(),
            amplitude.to_degrees()
        ));
        b2 = 0.0;
        b1 = b_full;
    } else if b1 < 0.0 {
        // A negative linear term would make the upright state self-excited (energy fed in at
        // small amplitude); keep B1 = 0 and let B2 alone carry B_eq at the full amplitude.
        let b2_only = b_full / (QUADRATIC_TO_LINEAR * omega * amplitude);
        warnings.push(format!(
            "ikeda split: B_eq grows faster than linearly with amplitude ({b_half:.6e} at {:.3} \
             deg, {b_full:.6e} N m s/rad at {:.3} deg), giving B1 = {b1:.6e} < 0; B1 set to 0 \
             and B2 = {b2_only:.6e} so that B_eq at {:.3} deg is kept",
            half.to_degrees(),
            amplitude.to_degrees(),
            amplitude.to_degrees()
        ));
        b1 = 0.0;
        b2 = b2_only;
    }
    let note = format!(
        "B1, B2 through B_eq at phi_a/2 = {:.3} deg and phi_a = {:.3} deg, omega = {omega:.6} \
         rad/s: B_eq = B1 + (8/(3 pi)) omega phi_a B2 (docs/method.md 3.2)",
        half.to_degrees(),
        amplitude.to_degrees()
    );
    DampingSplit {
        b1,
        b2,
        b3: 0.0,
        at_half,
        at_full,
        note,
        warnings,
        equivalent_curve: Vec::new(),
    }
}

/// Equivalent linear damping `B1 + (8/(3 pi)) omega phi_a B2` (N m s/rad) of the linear plus
/// quadratic model at frequency `omega` (rad/s) and amplitude `amplitude` (rad).
pub fn equivalent_linear(b1: f64, b2: f64, omega: f64, amplitude: f64) -> f64 {
    b1 + QUADRATIC_TO_LINEAR * omega * amplitude * b2
}

/// `value` clamped to `range`, recording a warning when it was outside.
fn clamp_to_range(
    parameter: &str,
    value: f64,
    range: [f64; 2],
    warnings: &mut Vec<RangeWarning>,
) -> f64 {
    let clamped = value.clamp(range[0], range[1]);
    if clamped != value {
        warnings.push(RangeWarning {
            parameter: parameter.to_string(),
            value,
            range,
            action: format!("clamped to {clamped} for the regression"),
        });
    }
    clamped
}

/// The bilge keel ratios if the ship has bilge keels at all: a zero length or breadth is no
/// bilge keel, not one to be clamped up to the validity range.
fn bilge_keel_ratios(bilge_keel: Option<(f64, f64)>) -> Option<(f64, f64)> {
    bilge_keel.filter(|&(lbkl, bbkb)| lbkl > 0.0 && bbkb > 0.0)
}

/// Skin friction B_F at zero speed, N m s/rad (reference "Friction"; Kato's laminar formula in
/// Ikeda's notation). The 1.7 in RF against 1.75 in SF is NLRD.f's, kept on purpose; the
/// exponent of CF is -1/2 (Blasius), so phi_a cancels.
fn friction_zero_speed(hull: &IkedaHull, phi: f64, omega: f64) -> f64 {
    let d = hull.draft;
    let cb = hull.block_coefficient;
    let bd = hull.breadth / hull.draft;
    let ogd = hull.og / hull.draft;
    let rf = d * ((0.887 + 0.145 * cb) * (1.7 + cb * bd) - 2.0 * ogd) / PI;
    let sf = hull.lpp * (1.75 * d + cb * hull.breadth);
    let period = 2.0 * PI / omega;
    let cf = 1.328
        * (3.22 * rf.powf(2.0) * phi.powf(2.0) / (period * hull.kinematic_viscosity)).powf(-0.5);
    4.0 / (3.0 * PI) * hull.water_density * sf * rf.powf(3.0) * phi * omega * cf
}

/// Wave regression coefficients (A1, A2, A3) of Kawahara et al. at x1 = B/d, x2 = CB,
/// x3 = CM, x4 = 1 - OG/d (reference "Wave").
///
/// A31..A37 (coefficients up to 5e6) cancel to A3 ~ 0.3, so A3 carries a rounding error of
/// ~2e-10 in f64 whatever the evaluation order (the exact rational value at the check point is
/// 0.27995817669384, the reference's 0.279958176534). Powers are `powf` and sums run left to
/// right as written, the order of the implementations behind the published check value, so it
/// is reproduced to the last digit instead of to 1.6e-9.
fn wave_coefficients(bd: f64, cb: f64, cm: f64, ogd: f64) -> (f64, f64, f64) {
    let x1 = bd;
    let x2 = cb;
    let x3 = cm;
    let x4 = 1.0 - ogd;

    let a111 = -0.002222 * x1.powf(3.0) + 0.040871 * x1.powf(2.0) - 0.286866 * x1 + 0.599424;
    let a112 = 0.010185 * x1.powf(3.0) - 0.161176 * x1.powf(2.0) + 0.904989 * x1 - 1.641389;
    let a113 = -0.015422 * x1.powf(3.0) + 0.220371 * x1.powf(2.0) - 1.084987 * x1 + 1.834167;
    let a121 = -0.0628667 * x1.powf(4.0) + 0.4989259 * x1.powf(3.0) + 0.52735 * x1.powf(2.0)
        - 10.7918672 * x1
        + 16.616327;
    let a122 = 0.1140667 * x1.powf(4.0) - 0.8108963 * x1.powf(3.0) - 2.2186833 * x1.powf(2.0)
        + 25.1269741 * x1
        - 37.7729778;
    let a123 = -0.0589333 * x1.powf(4.0) + 0.2639704 * x1.powf(3.0) + 3.1949667 * x1.powf(2.0)
        - 21.8126569 * x1
        + 31.4113508;
    let a124 = 0.0107667 * x1.powf(4.0) + 0.0018704 * x1.powf(3.0) - 1.2494083 * x1.powf(2.0)
        + 6.9427931 * x1
        - 10.2018992;
    let a131 = 0.192207 * x1.powf(3.0) - 2.787462 * x1.powf(2.0) + 12.507855 * x1 - 14.764856;
    let a132 = -0.350563 * x1.powf(3.0) + 5.222348 * x1.powf(2.0) - 23.974852 * x1 + 29.007851;
    let a133 = 0.237096 * x1.powf(3.0) - 3.535062 * x1.powf(2.0) + 16.368376 * x1 - 20.539908;
    let a134 = -0.067119 * x1.powf(3.0) + 0.966362 * x1.powf(2.0) - 4.407535 * x1 + 5.894703;
    let a11 = a111 * x2.powf(2.0) + a112 * x2 + a113;
    let a12 = a121 * x2.powf(3.0) + a122 * x2.powf(2.0) + a123 * x2 + a124;
    let a13 = a131 * x2.powf(3.0) + a132 * x2.powf(2.0) + a133 * x2 + a134;

    let aa111 = 17.945 * x1.powf(3.0) - 166.294 * x1.powf(2.0) + 489.799 * x1 - 493.142;
    let aa112 = -25.507 * x1.powf(3.0) + 236.275 * x1.powf(2.0) - 698.683 * x1 + 701.494;
    let aa113 = 9.077 * x1.powf(3.0) - 84.332 * x1.powf(2.0) + 249.983 * x1 - 250.787;
    let aa121 = -16.872 * x1.powf(3.0) + 156.399 * x1.powf(2.0) - 460.689 * x1 + 463.848;
    let aa122 = 24.015 * x1.powf(3.0) - 222.507 * x1.powf(2.0) + 658.027 * x1 - 660.665;
    let aa123 = -8.56 * x1.powf(3.0) + 79.549 * x1.powf(2.0) - 235.827 * x1 + 236.579;
    let aa11 = aa111 * x2.powf(2.0) + aa112 * x2 + aa113;
    let aa12 = aa121 * x2.powf(2.0) + aa122 * x2 + aa123;
    let aa1 = (aa11 * x3 + aa12) * (1.0 - x4) + 1.0;

    let a1 = (a11 * x4.powf(2.0) + a12 * x4 + a13) * aa1;
    let a2 = -1.402 * x4.powf(3.0) + 7.189 * x4.powf(2.0) - 10.993 * x4 + 9.45;

    let a31 = -7686.0287 * x2.powf(6.0) + 30131.5678 * x2.powf(5.0) - 49048.9664 * x2.powf(4.0)
        + 42480.7709 * x2.powf(3.0)
        - 20665.147 * x2.powf(2.0)
        + 5355.2035 * x2
        - 577.8827;
    let a32 = 61639.9103 * x2.powf(6.0) - 241201.0598 * x2.powf(5.0) + 392579.5937 * x2.powf(4.0)
        - 340629.4699 * x2.powf(3.0)
        + 166348.6917 * x2.powf(2.0)
        - 43358.7938 * x2
        + 4714.7918;
    let a33 = -130677.4903 * x2.powf(6.0) + 507996.2604 * x2.powf(5.0) - 826728.7127 * x2.powf(4.0)
        + 722677.104 * x2.powf(3.0)
        - 358360.7392 * x2.powf(2.0)
        + 95501.4948 * x2
        - 10682.8619;
    // A34 is negative (reference trap: some transcriptions drop the sign).
    let a34 = -110034.6584 * x2.powf(6.0) + 446051.22 * x2.powf(5.0) - 724186.4643 * x2.powf(4.0)
        + 599411.9264 * x2.powf(3.0)
        - 264294.7189 * x2.powf(2.0)
        + 58039.7328 * x2
        - 4774.6414;
    let a35 = 709672.0656 * x2.powf(6.0) - 2803850.2395 * x2.powf(5.0)
        + 4553780.5017 * x2.powf(4.0)
        - 3888378.9905 * x2.powf(3.0)
        + 1839829.259 * x2.powf(2.0)
        - 457313.6939 * x2
        + 46600.823;
    let a36 = -822735.9289 * x2.powf(6.0) + 3238899.7308 * x2.powf(5.0)
        - 5256636.5472 * x2.powf(4.0)
        + 4500543.147 * x2.powf(3.0)
        - 2143487.3508 * x2.powf(2.0)
        + 538548.1194 * x2
        - 55751.1528;
    let a37 = 299122.8727 * x2.powf(6.0) - 1175773.1606 * x2.powf(5.0)
        + 1907356.1357 * x2.powf(4.0)
        - 1634256.8172 * x2.powf(3.0)
        + 780020.9393 * x2.powf(2.0)
        - 196679.7143 * x2
        + 20467.0904;

    let aa311 = (-17.102 * x2.powf(3.0) + 41.495 * x2.powf(2.0) - 33.234 * x2 + 8.8007) * x4
        + 36.566 * x2.powf(3.0)
        - 89.203 * x2.powf(2.0)
        + 71.8 * x2
        - 18.108;
    let aa31 = (-0.3767 * x1.powf(3.0) + 3.39 * x1.powf(2.0) - 10.356 * x1 + 11.588) * aa311;
    let aa32 = -0.0727 * x1.powf(2.0) + 0.7 * x1 - 1.2818;
    let xx4 = x4 - aa32;
    let aa3 = aa31
        * (-1.05584 * xx4.powf(9.0) + 12.688 * xx4.powf(8.0) - 63.70534 * xx4.powf(7.0)
            + 172.84571 * xx4.powf(6.0)
            - 274.05701 * xx4.powf(5.0)
            + 257.68705 * xx4.powf(4.0)
            - 141.40915 * xx4.powf(3.0)
            + 44.13177 * xx4.powf(2.0)
            - 7.1654 * xx4
            - 0.0495 * x1.powf(2.0)
            + 0.4518 * x1
            - 0.61655);
    let a3 = a31 * x4.powf(6.0)
        + a32 * x4.powf(5.0)
        + a33 * x4.powf(4.0)
        + a34 * x4.powf(3.0)
        + a35 * x4.powf(2.0)
        + a36 * x4
        + a37
        + aa3;
    (a1, a2, a3)
}

/// Nondimensional wave damping B_W^ at omega^ = `w_hat` (reference "Wave"). Linear in roll and
/// independent of amplitude.
fn wave_hat(bd: f64, cb: f64, cm: f64, ogd: f64, w_hat: f64) -> f64 {
    let (a1, a2, a3) = wave_coefficients(bd, cb, cm, ogd);
    a1 / w_hat * (-a2 * (w_hat.ln() - a3).powf(2.0) / 1.44).exp()
}

/// Mean eddy coefficient C_R of Kawahara et al. (reference "Eddy").
fn eddy_cr(bd: f64, cb: f64, cm: f64, ogd: f64) -> f64 {
    let fe1 = (-0.0182 * cb + 0.0155) * (bd - 1.8).powf(3.0);
    let fe2 = -79.414 * cb.powf(4.0) + 215.695 * cb.powf(3.0) - 215.883 * cb.powf(2.0)
        + 93.894 * cb
        - 14.848;
    let ae = fe1 + fe2;
    let be1 = (3.98 * cb - 5.1525)
        * (-0.2 * bd + 1.6)
        * ogd
        * ((0.9717 * cb.powf(2.0) - 1.55 * cb + 0.723) * ogd + 0.04567 * cb + 0.9408);
    let be2 =
        (0.25 * ogd + 0.95) * ogd - 219.2 * cb.powf(3.0) + 443.7 * cb.powf(2.0) - 283.3 * cb + 59.6;
    let be3 = -15.0 * cb * bd + 46.5 * cb + 11.2 * bd - 28.6;
    ae * (be1 + be2 * cm.powf(be3)).exp()
}

/// Nondimensional bilge keel damping B_BK^ (reference "Bilge keel"). The roll amplitude enters
/// FBK2 and BBK1 in DEGREES, as in NLRD.f.
fn bilge_keel_hat(
    bd: f64,
    cb: f64,
    cm: f64,
    ogd: f64,
    lbkl: f64,
    bbkb: f64,
    phi_deg: f64,
    w_hat: f64,
) -> f64 {
    let fbk1 = (-0.3651 * cb + 0.3907) * (bd - 2.83).powf(2.0) - 2.21 * cb + 2.632;
    let fbk2 = 0.00255 * phi_deg.powf(2.0) + 0.122 * phi_deg + 0.4794;
    let fbk3 = (-0.8913 * bbkb.powf(2.0) - 0.0733 * bbkb) * lbkl.powf(2.0)
        + (5.2857 * bbkb.powf(2.0) - 0.01185 * bbkb + 0.00189) * lbkl;
    let abk = fbk1 * fbk2 * fbk3;
    let bbk1 = (5.0 * bbkb + 0.3 * bd - 0.2 * lbkl + 0.00125 * phi_deg.powf(2.0)
        - 0.0425 * phi_deg
        - 1.86)
        * ogd;
    let bbk2 = -15.0 * bbkb + 1.2 * cb - 0.1 * bd - 0.0657 * ogd.powf(2.0) + 0.0586 * ogd + 1.6164;
    let bbk3 = 2.5 * ogd + 15.75;
    abk * (bbk1 + bbk2 * cm.powf(bbk3)).exp() * w_hat
}

/// Forward-speed factors (friction, eddy) of Ikeda, Himeno & Tanaka (1978), "A prediction
/// method for ship roll damping", Report 00405, Univ. Osaka Prefecture; also Himeno (1981),
/// "Prediction of ship roll damping - state of the art", eqs. for B_F and B_E:
/// B_F = B_F0 (1 + 4.1 U/(omega L)) and B_E = B_E0 K^2/(1 + K^2), K = 0.04 omega L / U.
/// Wave and bilge keel damping get no speed correction in the simplified method.
fn speed_factors(hull: &IkedaHull, omega: f64) -> (f64, f64) {
    let u = hull.speed;
    let friction = 1.0 + 4.1 * u / (omega * hull.lpp);
    let k = 0.04 * omega * hull.lpp / u;
    let eddy = k * k / (1.0 + k * k);
    (friction, eddy)
}

/// Hull lift damping B_L, N m s/rad (Ikeda, Himeno & Tanaka 1978; Himeno 1981):
/// B_L = (rho/2) S_L U kN lo lR [1 - 1.4 OG/lR + 0.7 OG^2/(lo lR)], S_L = L d,
/// kN = 2 pi d/L + kappa (4.1 B/L - 0.045), lo = 0.3 d, lR = 0.5 d, kappa from CM.
///
/// Sign of the OG term: Himeno writes `+ 1.4 OG/lR` with OG measured *upward* from the
/// waterline to G (the same convention gives his friction radius `+ 2 OG`, which Kawahara's
/// NLRD.f writes `- 2 OG/d` with OG downward). With capsize's downward OG the term is
/// `- 1.4 OG/lR`, as in the Kawahara-based transcription of the lift term and in
/// rolldecay-estimators' `ikeda_speed.hull_lift` (both OG downward): a G far below the
/// waterline sits near the lift centre and shortens the lever arms.
fn hull_lift(hull: &IkedaHull) -> f64 {
    let l = hull.lpp;
    let d = hull.draft;
    let cm = hull.midship_coefficient;
    let kappa = if cm <= 0.92 {
        0.0
    } else if cm <= 0.97 {
        0.1
    } else {
        0.3
    };
    let k_n = 2.0 * PI * d / l + kappa * (4.1 * hull.breadth / l - 0.045);
    let lo = 0.3 * d;
    let lr = 0.5 * d;
    let og = hull.og;
    0.5 * hull.water_density
        * (l * d)
        * hull.speed
        * k_n
        * lo
        * lr
        * (1.0 - 1.4 * og / lr + 0.7 * og * og / (lo * lr))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check ship of docs/method.md 3.2 (Kawahara, Maekawa & Ikeda 2012): Lpp 300, B 50, d 12.5, CB 0.65,
    /// CM 0.98, OG/d = -0.2, lBK/Lpp 0.2, bBK/B 0.025, rho 1025, nu 1.14e-6.
    fn check_hull(bilge_keel: bool) -> IkedaHull {
        IkedaHull {
            lpp: 300.0,
            breadth: 50.0,
            draft: 12.5,
            block_coefficient: 0.65,
            midship_coefficient: 0.98,
            og: -0.2 * 12.5,
            bilge_keel: bilge_keel.then_some((0.2, 0.025)),
            speed: 0.0,
            water_density: 1025.0,
            kinematic_viscosity: 1.14e-6,
        }
    }

    /// omega giving omega^ = `w_hat` on a hull of breadth `breadth`.
    fn omega_for(breadth: f64, w_hat: f64) -> f64 {
        w_hat / (breadth / (2.0 * G)).sqrt()
    }

    fn assert_rel(actual: f64, expected: f64, tol: f64, what: &str) {
        let rel = ((actual - expected) / expected).abs();
        assert!(
            rel <= tol,
            "{what}: {actual:.16e} vs {expected:.16e}, relative error {rel:.3e} > {tol:.1e}"
        );
    }

    fn check_point(bilge_keel: bool) -> IkedaDamping {
        damping(
            &check_hull(bilge_keel),
            10f64.to_radians(),
            omega_for(50.0, 0.6),
        )
    }

    #[test]
    fn check_values_with_bilge_keels() {
        // docs/method.md 3.2, check values, row "with bilge keels".
        let r = check_point(true);
        let n = r.nondimensional;
        assert_rel(n.friction, 1.4879808626e-05, 1e-9, "B_F^");
        assert_rel(n.wave, 3.4935358309e-03, 1e-9, "B_W^");
        assert_rel(n.eddy, 9.9503018865e-04, 1e-9, "B_E^");
        assert_rel(n.bilge_keel, 5.6527029452e-03, 1e-9, "B_BK^");
        assert_eq!(n.lift, 0.0);
        assert_rel(n.total(), 1.0156148773301035e-02, 1e-9, "B44^");
        assert!(r.warnings.is_empty(), "{:?}", r.warnings);
        assert_rel(r.frequency, 0.3758510343, 1e-9, "omega");
    }

    #[test]
    fn check_values_without_bilge_keels() {
        // docs/method.md 3.2, check values, row "no bilge keels".
        let n = check_point(false).nondimensional;
        assert_rel(n.friction, 1.4879808626e-05, 1e-9, "B_F^");
        assert_rel(n.wave, 3.4935358309e-03, 1e-9, "B_W^");
        assert_rel(n.eddy, 9.9503018865e-04, 1e-9, "B_E^");
        assert_eq!(n.bilge_keel, 0.0);
        assert_rel(n.total(), 4.5034458281e-03, 1e-9, "B44^");
    }

    #[test]
    fn intermediates_match_reference() {
        // docs/method.md 3.2, intermediate values of the check case.
        let (a1, a2, a3) = wave_coefficients(4.0, 0.65, 0.98, -0.2);
        assert_rel(a1, 0.012919545961, 1e-9, "A1");
        assert_rel(a2, 4.187904, 1e-12, "A2");
        assert_rel(a3, 0.279958176534, 1e-9, "A3");
        assert_rel(eddy_cr(4.0, 0.65, 0.98, -0.2), 0.931348256575, 1e-9, "CR");
    }

    #[test]
    fn wave_a3_cancellation_is_bounded() {
        // A3 evaluated in exact rational arithmetic from the published coefficients at the check
        // point is 0.27995817669384215 (computed with Python `fractions`); f64 loses ~2e-10 to
        // the cancellation of A31..A37, well inside 1e-9 relative.
        let (_, _, a3) = wave_coefficients(4.0, 0.65, 0.98, -0.2);
        assert_rel(a3, 0.27995817669384215, 1e-9, "A3 exact");
    }

    #[test]
    fn dimensional_check_value() {
        // docs/method.md 3.2: rho V B^2 / sqrt(B/2g) = 1.956334e11 N m s and
        // B44 = 1.98688e9 N m s/rad (both given to 6 digits).
        let hull = check_hull(true);
        assert_rel(scale(&hull), 1.956334e11, 1e-6, "scale");
        let r = check_point(true);
        assert_rel(r.dimensional.total(), 1.98688e9, 1e-5, "B44");
        assert_rel(
            r.dimensional.total(),
            r.nondimensional.total() * scale(&hull),
            1e-14,
            "B44 = B44^ scale",
        );
    }

    #[test]
    fn friction_matches_kato_closed_form() {
        // docs/method.md 3.2 (Kato's laminar formula): BF = 0.78732 rho SF RF^2 sqrt(omega nu) (the constant
        // 4 1.328 sqrt(2 pi / 3.22) / (3 pi) given to 5 digits).
        let hull = check_hull(false);
        let omega = omega_for(50.0, 0.6);
        let d = hull.draft;
        let rf = d * ((0.887 + 0.145 * 0.65) * (1.7 + 0.65 * 4.0) - 2.0 * (-0.2)) / PI;
        let sf = hull.lpp * (1.75 * d + 0.65 * hull.breadth);
        let closed = 0.78732 * hull.water_density * sf * rf * rf * (omega * 1.14e-6).sqrt();
        for deg in [2.0, 10.0, 30.0] {
            let r = damping(&hull, f64::to_radians(deg), omega);
            assert_rel(r.dimensional.friction, closed, 1e-4, "B_F closed form");
        }
    }

    #[test]
    fn eddy_is_exactly_quadratic_type() {
        // docs/method.md 3.2 (Ikeda's eddy form): BE = (4/(3 pi)) rho Lpp d^4 omega phi_a CR, so
        // B_E / phi_a is independent of phi_a and B2_E = rho Lpp d^4 CR / 2.
        let hull = check_hull(false);
        let omega = omega_for(50.0, 0.6);
        let a = damping(&hull, 0.05, omega).dimensional.eddy / 0.05;
        let b = damping(&hull, 0.25, omega).dimensional.eddy / 0.25;
        assert_rel(a, b, 1e-14, "B_E / phi_a");
        let b2_e = 1025.0 * 300.0 * 12.5f64.powi(4) * 0.931348256575 / 2.0;
        assert_rel(a / (QUADRATIC_TO_LINEAR * omega), b2_e, 1e-9, "B2_E");
    }

    #[test]
    fn breadth_draft_ratio_outside_range_warns_and_clamps() {
        // docs/method.md 3.2: 2.5 <= B/d <= 4.5; the choice here clamps the regression input, so a
        // B/d = 5 hull gets the wave term B_W^ of the same ratios at B/d = 4.5 (B_W^ depends on
        // the ratios and omega^ only).
        let mut wide = check_hull(false);
        wide.draft = 10.0; // B/d = 5
        wide.og = -0.2 * wide.draft;
        let mut edge = check_hull(false);
        edge.draft = 50.0 / 4.5;
        edge.og = -0.2 * edge.draft;
        let phi = 10f64.to_radians();
        let w = omega_for(50.0, 0.6);
        let r_wide = damping(&wide, phi, w);
        let r_edge = damping(&edge, phi, w);
        assert_eq!(r_wide.warnings.len(), 1, "{:?}", r_wide.warnings);
        let warning = &r_wide.warnings[0];
        assert_eq!(warning.parameter, "B/d");
        assert_rel(warning.value, 5.0, 1e-15, "warned B/d");
        assert_eq!(warning.range, RANGE_BD);
        assert!(
            warning.action.contains("clamped to 4.5"),
            "{}",
            warning.action
        );
        assert!(r_edge.warnings.is_empty(), "{:?}", r_edge.warnings);
        assert_rel(
            r_wide.nondimensional.wave,
            r_edge.nondimensional.wave,
            1e-15,
            "B_W^ clamped",
        );
        // The eddy regression C_R is clamped too: B_E / (rho Lpp d^4 omega phi_a) agrees.
        let cr = |r: &IkedaDamping, d: f64| r.dimensional.eddy / (1025.0 * 300.0 * d.powi(4));
        assert_rel(
            cr(&r_wide, 10.0),
            cr(&r_edge, 50.0 / 4.5),
            1e-14,
            "C_R clamped",
        );
    }

    #[test]
    fn frequency_above_range_warns_extrapolated() {
        // docs/method.md 3.2: omega^ <= 1.0; evaluated as is, not clamped.
        let hull = check_hull(true);
        let r = damping(&hull, 10f64.to_radians(), omega_for(50.0, 1.2));
        assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
        let warning = &r.warnings[0];
        assert_eq!(warning.parameter, "omega^");
        assert_rel(warning.value, 1.2, 1e-14, "warned omega^");
        assert_eq!(warning.action, "extrapolated");
        // Not clamped: B_BK^ is proportional to omega^ (reference "Bilge keel"), so it is
        // exactly 2x its value at omega^ = 0.6.
        let base = check_point(true).nondimensional.bilge_keel;
        assert_rel(
            r.nondimensional.bilge_keel,
            2.0 * base,
            1e-14,
            "B_BK^ at 1.2",
        );
    }

    #[test]
    fn bilge_keel_ranges_clamp_only_with_bilge_keels() {
        // bBK/B = 0.6 (the paper's literal "bilge keel ratio", docs/method.md 3.2) is clamped to
        // 0.06 and gives the B_BK^ of 0.06; a zero breadth is no bilge keel at all.
        let phi = 10f64.to_radians();
        let w = omega_for(50.0, 0.6);
        let mut huge = check_hull(true);
        huge.bilge_keel = Some((0.2, 0.6));
        let mut edge = check_hull(true);
        edge.bilge_keel = Some((0.2, 0.06));
        let r_huge = damping(&huge, phi, w);
        assert_eq!(r_huge.warnings.len(), 1);
        assert_eq!(r_huge.warnings[0].parameter, "bBK/B");
        assert!(r_huge.warnings[0].action.contains("clamped to 0.06"));
        assert_rel(
            r_huge.nondimensional.bilge_keel,
            damping(&edge, phi, w).nondimensional.bilge_keel,
            1e-15,
            "B_BK^ clamped",
        );
        let mut none = check_hull(true);
        none.bilge_keel = Some((0.2, 0.0));
        let r_none = damping(&none, phi, w);
        assert!(r_none.warnings.is_empty(), "{:?}", r_none.warnings);
        assert_eq!(r_none.nondimensional.bilge_keel, 0.0);
        assert_rel(
            r_none.nondimensional.total(),
            4.5034458281e-03,
            1e-9,
            "bare hull",
        );
    }

    #[test]
    fn split_reproduces_both_amplitudes() {
        // docs/method.md 3.2: B1 and B2 solve B_eq = B1 + (8/(3 pi)) omega phi_a B2 through the two
        // amplitudes, so the model reproduces both to rounding.
        let hull = check_hull(true);
        let omega = omega_for(50.0, 0.6);
        let amplitude = 10f64.to_radians();
        let s = split(&hull, amplitude, omega);
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
        assert!(s.b2 > 0.0 && s.b1 > 0.0, "b1 {} b2 {}", s.b1, s.b2);
        assert_rel(
            equivalent_linear(s.b1, s.b2, omega, amplitude / 2.0),
            s.at_half.dimensional.total(),
            1e-12,
            "B_eq at phi_a/2",
        );
        assert_rel(
            equivalent_linear(s.b1, s.b2, omega, amplitude),
            s.at_full.dimensional.total(),
            1e-12,
            "B_eq at phi_a",
        );
        assert_rel(s.at_full.dimensional.total(), 1.98688e9, 1e-5, "at_full");
    }

    #[test]
    fn split_without_bilge_keels_is_friction_wave_plus_eddy() {
        // Without bilge keels friction and wave are amplitude-independent and the eddy term is
        // exactly quadratic (reference "Eddy"), so B1 = B_F + B_W and B2 = rho Lpp d^4 CR / 2.
        let hull = check_hull(false);
        let omega = omega_for(50.0, 0.6);
        let s = split(&hull, 10f64.to_radians(), omega);
        let d = s.at_full.dimensional;
        assert_rel(s.b1, d.friction + d.wave, 1e-9, "B1");
        let b2_e = 1025.0 * 300.0 * 12.5f64.powi(4) * 0.931348256575 / 2.0;
        assert_rel(s.b2, b2_e, 1e-9, "B2");
    }

    #[test]
    fn split_negative_quadratic_is_zeroed() {
        // At OG/d = -1.5 with the largest bilge keels of the range (lBK/Lpp 0.4, bBK/B 0.06),
        // BBK1 = (... + 0.00125 phi^2 - 0.0425 phi ...) OG/d makes B_BK^ fall between 20 and
        // 40 deg by more than the eddy term rises (measured: B_eq falls by 1.13e9 N m s/rad),
        // so the raw B2 is negative and must come back as 0 with B1 = B_eq(phi_a).
        let mut hull = check_hull(true);
        hull.og = -1.5 * hull.draft;
        hull.bilge_keel = Some((0.4, 0.06));
        let omega = omega_for(50.0, 0.6);
        let s = split(&hull, 40f64.to_radians(), omega);
        let fall = s.at_half.dimensional.total() - s.at_full.dimensional.total();
        assert_rel(fall, 1.131e9, 1e-3, "fall of B_eq");
        assert_eq!(s.b2, 0.0);
        assert_rel(s.b1, s.at_full.dimensional.total(), 1e-15, "B1 = B_eq");
        assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
        assert!(s.warnings[0].contains("B2 set to 0"), "{}", s.warnings[0]);
    }

    #[test]
    fn split_negative_linear_is_zeroed() {
        // The 45 m coaster (ships/coaster45.toml) with wide bilge keels (bBK/B = 0.05) split at
        // 15 and 30 deg: the bilge keel term grows faster than linearly with amplitude, so the
        // line through the two points crosses zero amplitude below 0 (review: B1 = -1.63e5).
        let hull = IkedaHull {
            lpp: 45.0,
            breadth: 9.0,
            draft: 2.6,
            block_coefficient: 0.64,
            midship_coefficient: 0.98,
            og: 2.6 - 2.9,
            bilge_keel: Some((0.25, 0.05)),
            speed: 0.0,
            water_density: 1025.0,
            kinematic_viscosity: 1.14e-6,
        };
        let (omega, phi_a) = (0.76432, 30f64.to_radians());
        let s = split(&hull, phi_a, omega);
        let (b_half, b_full) = (s.at_half.dimensional.total(), s.at_full.dimensional.total());
        let raw_b2 = (b_full - b_half) / (QUADRATIC_TO_LINEAR * omega * phi_a / 2.0);
        let raw_b1 = b_full - QUADRATIC_TO_LINEAR * omega * phi_a * raw_b2;
        assert!(
            raw_b1 < -1e5,
            "the case must produce a negative raw B1: {raw_b1}"
        );
        assert_eq!(s.b1, 0.0);
        // B_eq at the full amplitude is kept exactly (1e-12 relative).
        assert_rel(
            equivalent_linear(s.b1, s.b2, omega, phi_a),
            b_full,
            1e-12,
            "B_eq",
        );
        assert!(
            s.warnings.iter().any(|w| w.contains("B1 set to 0")),
            "{:?}",
            s.warnings
        );
    }

    #[test]
    fn fit_recovers_an_exactly_representable_curve() {
        // If B_eq(phi_a) = a + b phi_a exactly, i.e. B1 = a and B2 = b / ((8/(3 pi)) omega), the
        // relative least squares reproduces it: a and b to 1e-9 relative, B3 = 0 (the two-term
        // fit). With a cubic part c phi_a^2, B3 = c / ((3/4) omega^2), the three-term fit
        // recovers all three to 1e-9. Values of a 45 m coaster's size.
        let omega = 0.76432;
        let amplitudes = spread(fit_range(0.8 * 1.286), FIT_POINTS);
        let (a, b, c) = (1.2e5, 4.1e6, 3.3e6);
        let line: Vec<f64> = amplitudes.iter().map(|&p| a + b * p).collect();
        let [b1, b2, b3] = fit_curve(&amplitudes, &line, omega, false);
        assert_rel(b1, a, 1e-9, "a");
        assert_rel(b2 * QUADRATIC_TO_LINEAR * omega, b, 1e-9, "b");
        assert_eq!(b3, 0.0);
        let [b1, b2, b3] = fit_curve(&amplitudes, &line, omega, true);
        assert_rel(b1, a, 1e-9, "a (three-term)");
        assert_rel(b2 * QUADRATIC_TO_LINEAR * omega, b, 1e-9, "b (three-term)");
        assert!(b3.abs() <= 1e-9 * c, "B3 of a straight line: {b3}");
        let curve: Vec<f64> = amplitudes.iter().map(|&p| a + b * p + c * p * p).collect();
        let [b1, b2, b3] = fit_curve(&amplitudes, &curve, omega, true);
        assert_rel(b1, a, 1e-9, "a (cubic)");
        assert_rel(b2 * QUADRATIC_TO_LINEAR * omega, b, 1e-9, "b (cubic)");
        assert_rel(b3 * 0.75 * omega * omega, c, 1e-9, "c (cubic)");
    }

    #[test]
    fn fit_is_non_negative_least_squares_not_clamping() {
        // B_eq = 5e5 - 2e5 phi_a (falling: the unconstrained B2 would be negative). Non-negative
        // least squares of relative error over B1 alone gives the weighted mean
        // B1 = sum(1/y) / sum(1/y^2), not the mean of B_eq, and B2 = B3 = 0.
        let omega = 0.8;
        let amplitudes = spread([0.1, 0.9], FIT_POINTS);
        let y: Vec<f64> = amplitudes.iter().map(|&p| 5e5 - 2e5 * p).collect();
        let [b1, b2, b3] = fit_curve(&amplitudes, &y, omega, true);
        assert_eq!((b2, b3), (0.0, 0.0));
        let expected =
            y.iter().map(|v| 1.0 / v).sum::<f64>() / y.iter().map(|v| 1.0 / (v * v)).sum::<f64>();
        assert_rel(b1, expected, 1e-12, "B1");
        // A curve that would need a negative B1 (B_eq = 2e6 phi_a^2 + 1e6 phi_a - 1e4, rising
        // steeply from near zero): every coefficient stays >= 0.
        let amplitudes = spread([0.09, 1.0], FIT_POINTS);
        let y: Vec<f64> = amplitudes
            .iter()
            .map(|&p| 2e6 * p * p + 1e6 * p - 1e4)
            .collect();
        let c = fit_curve(&amplitudes, &y, omega, true);
        assert!(c.iter().all(|v| *v >= 0.0), "{c:?}");
    }

    #[test]
    fn fit_without_bilge_keels_is_exactly_two_terms() {
        // Without bilge keels friction and wave do not depend on the amplitude and the eddy
        // term is proportional to it (reference "Eddy"): B_eq is exactly B1 + B2, so the fit
        // gives B1 = B_F + B_W, B2 = rho Lpp d^4 CR / 2 (1e-9) and B3 = 0 exactly, with an error
        // of rounding size.
        let hull = check_hull(false);
        let omega = omega_for(50.0, 0.6);
        let s = split_fit(&hull, 40f64.to_radians(), 10f64.to_radians(), omega);
        let d = s.at_full.dimensional;
        assert_rel(s.b1, d.friction + d.wave, 1e-9, "B1");
        let b2_e = 1025.0 * 300.0 * 12.5f64.powi(4) * 0.931348256575 / 2.0;
        assert_rel(s.b2, b2_e, 1e-9, "B2");
        assert_eq!(s.b3, 0.0);
        let e = fit_error(
            &hull,
            [s.b1, s.b2, s.b3],
            omega,
            fit_range(40f64.to_radians()),
        );
        assert!(e.max_pct < 1e-7, "{e:?}");
        assert!(!e.ikeda_not_positive);
    }

    #[test]
    fn fit_with_bilge_keels_needs_and_gets_the_cubic_term() {
        // The check hull with its bilge keels (lBK/Lpp 0.2, bBK/B 0.025) fitted from 5 to 50
        // deg: B_BK grows faster than linearly (FBK2 = 0.00255 phi^2 + ...), B3 > 0, and the
        // fit is within 10 % of Ikeda everywhere on the range (measured 3.31 %, at 50 deg).
        let hull = check_hull(true);
        let omega = omega_for(50.0, 0.6);
        let s = split_fit(&hull, 50f64.to_radians(), 10f64.to_radians(), omega);
        assert!(
            s.b1 >= 0.0 && s.b2 >= 0.0 && s.b3 > 0.0,
            "{} {} {}",
            s.b1,
            s.b2,
            s.b3
        );
        let e = fit_error(
            &hull,
            [s.b1, s.b2, s.b3],
            omega,
            fit_range(50f64.to_radians()),
        );
        assert!(e.max_pct < 10.0, "{e:?}");
        // The curve reported is the model's: B1 + x B2 + z B3 at each amplitude.
        for p in &s.equivalent_curve {
            let a = p.amplitude_deg.to_radians();
            assert_rel(
                p.fit_n_m_s_rad,
                s.b1 + QUADRATIC_TO_LINEAR * omega * a * s.b2 + cubic_to_linear(omega, a) * s.b3,
                1e-15,
                "curve",
            );
        }
    }

    #[test]
    fn equivalent_cubic_leaves_b3_zero_out_of_the_arithmetic() {
        // B3 = 0 gives bit for bit the two-term value; B3 > 0 adds (3/4) omega^2 phi_a^2 B3.
        let (b1, b2, w, a) = (1.0e5 / 3.0, 7.7e5, 0.7, 0.31);
        assert_eq!(
            equivalent_cubic([b1, b2, 0.0], w, a).to_bits(),
            equivalent_linear(b1, b2, w, a).to_bits()
        );
        assert_rel(
            equivalent_cubic([b1, b2, 2.0e6], w, a) - equivalent_linear(b1, b2, w, a),
            0.75 * w * w * a * a * 2.0e6,
            1e-9,
            "cubic share",
        );
    }

    #[test]
    fn forward_speed_corrections() {
        // Ikeda, Himeno & Tanaka (1978): B_F = B_F0 (1 + 4.1 U/(omega L)),
        // B_E = B_E0 K^2/(1 + K^2), K = 0.04 omega L / U; wave and bilge keel unchanged.
        let still = check_hull(true);
        let mut moving = check_hull(true);
        moving.speed = 8.0;
        let phi = 10f64.to_radians();
        let omega = omega_for(50.0, 0.6);
        let r0 = damping(&still, phi, omega).dimensional;
        let r1 = damping(&moving, phi, omega).dimensional;
        let friction_factor = 1.0 + 4.1 * 8.0 / (omega * 300.0);
        assert_rel(
            r1.friction / r0.friction,
            friction_factor,
            1e-14,
            "friction",
        );
        let k = 0.04 * omega * 300.0 / 8.0;
        assert_rel(r1.eddy / r0.eddy, k * k / (1.0 + k * k), 1e-14, "eddy");
        assert_eq!(r1.wave, r0.wave);
        assert_eq!(r1.bilge_keel, r0.bilge_keel);
        assert_eq!(r0.lift, 0.0);
        // Hand value: kN = 2 pi 12.5/300 + 0.3 (4.1 50/300 - 0.045) = 0.4532993878,
        // lo = 3.75, lR = 6.25, OG = -2.5: bracket 1 + 0.56 + 0.1866667 = 1.7466667;
        // B_L = 0.5 1025 (300 12.5) 8 kN 3.75 6.25 1.7466667 = 2.853130e8 N m s/rad.
        assert!(r1.lift > 0.0);
        let k_n = 2.0 * PI * 12.5 / 300.0 + 0.3 * (4.1 * 50.0 / 300.0 - 0.045);
        assert_rel(k_n, 0.4532993878, 1e-9, "kN");
        let hand = 0.5 * 1025.0 * 3750.0 * 8.0 * k_n * 3.75 * 6.25 * (1.0 + 0.56 + 0.7 / 3.75);
        assert_rel(r1.lift, hand, 1e-14, "B_L");
        assert_rel(r1.lift, 2.853130e8, 1e-6, "B_L value");
    }

    #[test]
    fn validate_rejects_unusable_inputs() {
        // Zero draft, CB above 1, negative speed and a zero amplitude cannot be evaluated.
        let hull = check_hull(true);
        assert!(validate(&hull, 0.1, 0.4).is_ok());
        let mut bad = hull.clone();
        bad.draft = 0.0;
        let message = validate(&bad, 0.1, 0.4).unwrap_err().to_string();
        assert!(message.contains("`hull.draft_m`"), "{message}");
        let mut bad = hull.clone();
        bad.block_coefficient = 1.2;
        assert!(validate(&bad, 0.1, 0.4).is_err());
        let mut bad = hull.clone();
        bad.speed = -1.0;
        assert!(validate(&bad, 0.1, 0.4).is_err());
        assert!(validate(&hull, 0.0, 0.4).is_err());
        assert!(validate(&hull, 0.1, f64::NAN).is_err());
    }
}
