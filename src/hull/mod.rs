//! Hull geometry from an offsets table: upright hydrostatics, the heeled hull balanced in heave
//! (and optionally trim), cross curves KN and the righting lever GZ in calm water and
//! quasi-statically on a regular wave (Froude-Krylov hydrostatics on the wave profile).
//!
//! Every formula, convention and the integration scheme are stated in docs/hull.md; the short
//! version: x forward from the aft perpendicular, y to starboard, z up from the base line; heel
//! phi positive to starboard (starboard side down, docs/method.md section 1); each station is a
//! closed polygon (the half-breadths mirrored to port, closed by the deck at the top waterline and
//! by the bottom at the lowest), clipped exactly by the waterline, and the section quantities are
//! integrated along x as linear between stations (the trapezoidal rule, with x-moments exact for
//! that linear variation). Everything is SI (m, m^3, kg, rad).
//!
//! | file | owns |
//! |---|---|
//! | `offsets` | the validated offsets table |
//! | `section` | one station as a polygon, its exact clip by a straight waterline |
//! | `hydrostatics` | the hull, upright hydrostatics, the draught for a displacement |
//! | `floating` | the balance at any heel (calm or on a wave), KN, GZ, GM in waves |
//! | `solve` | the bracketed one-dimensional root finders the balances use |

mod floating;
mod hydrostatics;
mod offsets;
mod section;
mod solve;

pub use floating::{Floating, Loading, Trim, Wave, WaveGz};
pub use hydrostatics::{Hull, Hydrostatics};
pub use offsets::Offsets;

/// What can be wrong with a hull, its table or a loading condition. Table errors name the key of
/// the ship file's `[geometry]` table (issue 24), the row, the column and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HullError {
    /// A list of stations or waterlines is too short to enclose a volume.
    #[error("`{key}` must list at least {min} values; found {found}")]
    TooFew {
        /// The key (`geometry.stations_m`, `geometry.waterlines_m`).
        key: &'static str,
        /// The minimum.
        min: usize,
        /// How many were given.
        found: usize,
    },
    /// A station or waterline is NaN or infinite.
    #[error("`{key}[{index}]` must be finite; found {value}")]
    NotFinite {
        /// The key.
        key: &'static str,
        /// Position in the list.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Stations or waterlines do not increase strictly.
    #[error("`{key}` must be strictly increasing; found {value} at index {index} after {previous}")]
    NotIncreasing {
        /// The key.
        key: &'static str,
        /// Position of the offending value.
        index: usize,
        /// The offending value.
        value: f64,
        /// The value before it.
        previous: f64,
    },
    /// The table has not one row per station.
    #[error(
        "`geometry.half_breadths_m` must have one row per station of `geometry.stations_m` ({expected}); found {found} rows"
    )]
    RowCount {
        /// Number of stations.
        expected: usize,
        /// Number of rows.
        found: usize,
    },
    /// A row has not one value per waterline.
    #[error(
        "`geometry.half_breadths_m[{row}]` (station x = {x_m} m) must have one value per waterline of `geometry.waterlines_m` ({expected}); found {found}"
    )]
    RaggedRow {
        /// Row (station) index.
        row: usize,
        /// The station's x, m.
        x_m: f64,
        /// Number of waterlines.
        expected: usize,
        /// Number of values in the row.
        found: usize,
    },
    /// A half-breadth is negative, NaN or infinite.
    #[error(
        "`geometry.half_breadths_m[{row}][{column}]` (x = {x_m} m, z = {z_m} m) must be finite and zero or positive; found {value}"
    )]
    BadBreadth {
        /// Row (station) index.
        row: usize,
        /// Column (waterline) index.
        column: usize,
        /// The station's x, m.
        x_m: f64,
        /// The waterline's z, m.
        z_m: f64,
        /// The value.
        value: f64,
    },
    /// All sections have zero area: the table encloses no volume.
    #[error(
        "`geometry.half_breadths_m` encloses no volume (no two adjacent stations with breadth)"
    )]
    NoVolume,
    /// The hull cannot displace the required volume with the deck (top waterline) dry.
    #[error(
        "the hull cannot float {volume_m3:.6} m^3 ({what}): it displaces at most {capacity_m3:.6} m^3 up to the deck (top waterline)"
    )]
    CannotFloat {
        /// Which condition (a displacement, a heel, a wave).
        what: String,
        /// Required volume, m^3.
        volume_m3: f64,
        /// Volume of the whole hull up to the top waterline, m^3.
        capacity_m3: f64,
    },
    /// A parameter (draught, density, heel, wave, KG, LCG) is outside its valid range.
    #[error("`{name}` {rule}; found {value}")]
    BadParameter {
        /// The parameter.
        name: &'static str,
        /// What would be valid.
        rule: &'static str,
        /// The value.
        value: f64,
    },
    /// No floating position balances the longitudinal moment (free trim).
    #[error(
        "no trim balances LCG = {lcg_m} m ({what}); the centre of buoyancy stays within {lcb_lo_m:.4} .. {lcb_hi_m:.4} m"
    )]
    NoTrimBalance {
        /// Which condition.
        what: String,
        /// The longitudinal centre of gravity, m from the aft perpendicular.
        lcg_m: f64,
        /// LCB at the most negative trim tried, m.
        lcb_lo_m: f64,
        /// LCB at the most positive trim tried, m.
        lcb_hi_m: f64,
    },
}

impl From<HullError> for crate::Error {
    fn from(e: HullError) -> Self {
        crate::Error::Input(e.to_string())
    }
}

#[cfg(test)]
mod tests;
