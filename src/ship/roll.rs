//! The `[roll]` table, validated: given roll coefficients that override the estimates.

use super::*;

/// `[roll]` overrides (SI). `None` means "estimate it".
#[derive(Debug, Clone, Serialize)]
pub struct RollOverrides {
    /// Virtual radius of gyration k' (rigid + added), m.
    #[serde(rename = "radius_of_gyration_m")]
    pub radius_of_gyration: Option<f64>,
    /// Total roll inertia I44 + A44, kg m^2 (wins over `radius_of_gyration`).
    #[serde(rename = "inertia_kg_m2")]
    pub inertia: Option<f64>,
    /// B1, N m s/rad.
    #[serde(rename = "linear_damping_n_m_s_rad")]
    pub linear_damping: Option<f64>,
    /// B2, N m s^2/rad^2.
    #[serde(rename = "quadratic_damping_n_m_s2_rad2")]
    pub quadratic_damping: Option<f64>,
    /// B3, N m s^3/rad^3 (cubic damping B3 phi'^3).
    #[serde(
        rename = "cubic_damping_n_m_s3_rad3",
        skip_serializing_if = "Option::is_none"
    )]
    pub cubic_damping: Option<f64>,
    /// Reference roll amplitude for the Ikeda two-amplitude split, rad (default 10 deg).
    #[serde(rename = "damping_amplitude_rad")]
    pub damping_amplitude: f64,
    /// Whether `roll.damping_amplitude_deg` was given: then B1, B2 come from the two-amplitude
    /// split at it; otherwise from the least-squares fit up to 0.8 phi_v.
    pub damping_amplitude_given: bool,
    /// Measured natural roll period at the lever's reference KG, s: I = W GM (T / 2 pi)^2.
    #[serde(rename = "natural_period_s")]
    pub natural_period: Option<f64>,
    /// Measured damping ratio zeta: B1 = 2 zeta I omega_n.
    pub damping_ratio: Option<f64>,
    /// Roll-back angle phi1 of the weather criterion from a model test, rad.
    #[serde(rename = "roll_back_angle_rad")]
    pub roll_back_angle: Option<f64>,
}

pub(super) fn roll(c: &Check, r: Option<&RollFile>) -> Result<RollOverrides> {
    let Some(r) = r else {
        return Ok(RollOverrides {
            radius_of_gyration: None,
            inertia: None,
            linear_damping: None,
            quadratic_damping: None,
            cubic_damping: None,
            damping_amplitude: DEFAULT_DAMPING_AMPLITUDE_DEG.to_radians(),
            damping_amplitude_given: false,
            natural_period: None,
            damping_ratio: None,
            roll_back_angle: None,
        });
    };
    let natural_period = c.opt_positive("roll.natural_period_s", r.natural_period_s)?;
    if natural_period.is_some() {
        for (key, given) in [
            ("roll.inertia_kg_m2", r.inertia_kg_m2.is_some()),
            (
                "roll.radius_of_gyration_m",
                r.radius_of_gyration_m.is_some(),
            ),
        ] {
            if given {
                return Err(c.err(
                    "roll.natural_period_s",
                    format_args!("and `{key}` both fix the roll inertia; give one of them"),
                ));
            }
        }
    }
    let damping_ratio = match r.damping_ratio {
        None => None,
        Some(z) if (0.0..1.0).contains(&c.finite("roll.damping_ratio", z)?) => Some(z),
        Some(z) => {
            return Err(c.err(
                "roll.damping_ratio",
                format_args!("must be in [0, 1) (a fraction of critical damping); found {z}"),
            ));
        }
    };
    if damping_ratio.is_some() && r.linear_damping.is_some() {
        return Err(c.err(
            "roll.damping_ratio",
            "and `roll.linear_damping` both fix B1; give one of them",
        ));
    }
    let amplitude_deg = r
        .damping_amplitude_deg
        .map(|v| c.in_open_closed("roll.damping_amplitude_deg", v, 0.0, 90.0))
        .transpose()?
        .unwrap_or(DEFAULT_DAMPING_AMPLITUDE_DEG);
    Ok(RollOverrides {
        radius_of_gyration: c.opt_positive("roll.radius_of_gyration_m", r.radius_of_gyration_m)?,
        inertia: c.opt_positive("roll.inertia_kg_m2", r.inertia_kg_m2)?,
        linear_damping: c.opt_non_negative("roll.linear_damping", r.linear_damping)?,
        quadratic_damping: c.opt_non_negative("roll.quadratic_damping", r.quadratic_damping)?,
        cubic_damping: c.opt_non_negative("roll.cubic_damping", r.cubic_damping)?,
        damping_amplitude: amplitude_deg.to_radians(),
        damping_amplitude_given: r.damping_amplitude_deg.is_some(),
        natural_period,
        damping_ratio,
        roll_back_angle: r
            .roll_back_angle_deg
            .map(|v| c.in_open_closed("roll.roll_back_angle_deg", v, 0.0, 90.0))
            .transpose()?
            .map(f64::to_radians),
    })
}
