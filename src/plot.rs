//! PNG pictures (plotters, bitmap backend, embedded DejaVu Sans font: no system fonts needed).

use crate::Result;
use crate::basin::Grid;
use crate::gz::GzCurve;
use crate::survival::SurvivabilityRow;

/// stub
pub struct BasinPicture<'a> {
    /// n
    pub ship_name: &'a str,
    /// h
    pub wave_height: f64,
    /// g
    pub grid: Grid,
    /// r
    pub real_safe: &'a [bool],
    /// i
    pub imo_safe: &'a [bool],
    /// l
    pub imo_label: &'a str,
    /// f
    pub forcing: &'a str,
}
/// stub
pub fn basin_png(_p: &BasinPicture) -> Result<Vec<u8>> {
    unimplemented!("skeleton")
}
/// stub
pub fn survivability_png(
    _ship_name: &str,
    _rows: &[SurvivabilityRow],
    _limiting_height: Option<f64>,
    _zero_height: Option<f64>,
    _reference: &str,
) -> Result<Vec<u8>> {
    unimplemented!("skeleton")
}
/// stub
pub fn gz_png(
    _ship_name: &str,
    _table: Option<(&[f64], &[f64])>,
    _real: &GzCurve,
    _imo: &GzCurve,
) -> Result<Vec<u8>> {
    unimplemented!("skeleton")
}
/// stub
pub fn sweep_png(
    _title: &str,
    _reference_label: &str,
    _curves: &[(String, Vec<(f64, f64)>)],
) -> Result<Vec<u8>> {
    unimplemented!("skeleton")
}
