//! The `[polar]` table, validated: the closeness tolerance of the MSC.1/Circ.1228 screens.

use super::*;

/// `[polar]` (validated).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PolarSettings {
    /// `polar.screen_tolerance`: closeness tolerance of the MSC.1/Circ.1228 4.2.3 screens,
    /// 0 < tol < 1; `None`: capsize's default.
    pub screen_tolerance: Option<f64>,
}

impl PolarSettings {
    pub(super) fn is_unset(&self) -> bool {
        self.screen_tolerance.is_none()
    }
}

/// A closeness tolerance of the Circ.1228 4.2.3 screens: a fraction strictly between 0 and 1.
/// `key` names where it came from (`polar.screen_tolerance` or `--screen-tolerance`).
pub fn check_screen_tolerance(key: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 && v < 1.0 {
        Ok(v)
    } else {
        Err(input_err!(
            "`{key}` must be a fraction between 0 and 1 (exclusive), e.g. 0.15 for T_E within 15 % of T_R; found {v}"
        ))
    }
}

pub(super) fn polar(c: &Check, p: Option<&PolarFile>) -> Result<PolarSettings> {
    let screen_tolerance = p
        .and_then(|p| p.screen_tolerance)
        .map(|v| {
            check_screen_tolerance("polar.screen_tolerance", v)
                .map_err(|e| input_err!("{}: {e}", c.origin))
        })
        .transpose()?;
    Ok(PolarSettings { screen_tolerance })
}
