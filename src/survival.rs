//! Survivability curves (method.md section 5): per wave height, the real ship's safe area against
//! the IMO minimum ship's, total/covered/mean percentages, GIM, and the limiting wave heights.

use serde::Serialize;

/// One row of `survivability.csv`.
#[derive(Debug, Clone, Serialize)]
pub struct SurvivabilityRow {
    /// Wave height H, m.
    pub wave_height_m: f64,
    /// A(S_ship(H)), rad^2/s.
    pub safe_area_ship: f64,
    /// A(S_imo), rad^2/s (calm or the same H, per the reference).
    pub safe_area_imo: f64,
    /// A(S_ship(H) and S_imo), rad^2/s.
    pub covered_area: f64,
    /// 100 A(S_ship(H)) / A(S_imo).
    pub total_pct: f64,
    /// 100 A(S_ship(H) and S_imo) / A(S_imo).
    pub covered_pct: f64,
    /// (total_pct + covered_pct) / 2.
    pub mean_pct: f64,
    /// A(S_ship(H)) / A(S_ship(0)).
    pub gim: f64,
}
