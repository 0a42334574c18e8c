//! The `[basin]` table, validated: the grid, windows and integration of the safe basins.

use super::*;

/// Half-width of an "auto" basin window in units of the larger ship's phi_v (roll) and
/// omega_n phi_v (rate): the calm safe set lies within |phi| < phi_v and, for a cubic GZ,
/// |rate| < omega_n phi_v / sqrt 2, so the window holds it with a margin of capsized cells.
pub const AUTO_WINDOW: f64 = 1.25;

/// `[basin]` (SI).
#[derive(Debug, Clone, Serialize)]
pub struct BasinSettings {
    /// Cells along roll and along roll rate.
    pub grid: [usize; 2],
    /// Initial roll range, rad.
    #[serde(rename = "roll_range_rad")]
    pub roll_range: Range,
    /// Initial roll-rate range, rad/s.
    #[serde(rename = "rate_range_rad_s")]
    pub rate_range: Range,
    /// Simulated time, s.
    #[serde(rename = "duration_s")]
    pub duration: f64,
    /// RK4 time step, s.
    #[serde(rename = "time_step_s")]
    pub time_step: f64,
    /// Where a basin cell is lost (`basin.capsize_angle`).
    pub capsize_angle: CapsizeAngle,
}

/// `basin.capsize_angle`: the roll angle past which a basin cell counts as lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CapsizeAngle {
    /// The angle of vanishing stability phi_v of each ship's GZ curve (Hasanudin & Chen 2015):
    /// past it the righting lever is negative and the ship capsizes.
    #[default]
    Vanishing,
    /// The flooding angle `hull.flooding_angle_deg` where it is below phi_v: past it water
    /// enters the hull, which the roll model does not follow, so the cell counts as lost.
    Flooding,
}

/// A basin window along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Range {
    /// [low, high] as given.
    Fixed([f64; 2]),
    /// Sized from the ships' capsize angles and natural frequencies when the roll model is
    /// known (docs/method.md, "Safe basin"): serialised as "auto".
    #[serde(serialize_with = "auto_word")]
    Auto,
}

pub(super) fn auto_word<S: serde::Serializer>(s: S) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_str("auto")
}

/// Largest |roll| a basin window may reach, rad: a half turn (no ship rolls further).
pub const MAX_ROLL_RAD: f64 = std::f64::consts::PI;
/// Largest |roll rate| a basin window may reach, rad/s (about 5700 deg/s, far beyond any
/// ship's roll).
pub const MAX_RATE_RAD_S: f64 = 100.0;
/// Smallest cell width of a basin window (rad or rad/s): narrower cells than this have no
/// distinct centres in floating point near the window's ends.
pub(super) const MIN_CELL_WIDTH: f64 = 1e-9;

/// A fixed window inside [-max, max] whose cells are wide enough to be distinct: so its width and
/// every quantity derived from it (cell size, cell area, the plot's axis ticks) are finite and
/// positive. `[-9e307, 9e307]` overflowed the width and hung the plotting (issue 23).
pub(super) fn bounded_window(
    c: &Check,
    key: &str,
    r: &Range,
    max: f64,
    unit: &str,
    cells: usize,
) -> Result<()> {
    let Range::Fixed([lo, hi]) = *r else {
        return Ok(());
    };
    if lo < -max || hi > max {
        return Err(c.err(
            key,
            format_args!(
                "must lie within [-{max:.4}, {max:.4}] {unit}; found [{}, {}]",
                short(lo),
                short(hi)
            ),
        ));
    }
    let width = (hi - lo) / cells as f64;
    if !(width.is_finite() && width >= MIN_CELL_WIDTH) {
        return Err(c.err(
            key,
            format_args!(
                "[{}, {}] is too narrow for {cells} cells (each must be at least {MIN_CELL_WIDTH} {unit} wide)",
                short(lo),
                short(hi)
            ),
        ));
    }
    Ok(())
}

/// A number as a message shows it: exponent form when very large or small (`9e307`, not 308
/// digits).
pub(super) fn short(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

pub(super) fn basin(
    c: &Check,
    b: Option<&BasinFile>,
    flooding_angle: Option<f64>,
) -> Result<BasinSettings> {
    let grid = match b.and_then(|b| b.grid.as_deref()) {
        None => DEFAULT_GRID,
        Some(g) => {
            let &[n_roll, n_rate] = g else {
                return Err(c.err(
                    "basin.grid",
                    format_args!("must be [n_roll, n_rate]; found {} values", g.len()),
                ));
            };
            if n_roll < 2 || n_rate < 2 {
                return Err(c.err(
                    "basin.grid",
                    format_args!("needs at least 2 cells each way; found [{n_roll}, {n_rate}]"),
                ));
            }
            let cells = n_roll as u128 * n_rate as u128;
            if cells > MAX_GRID_CELLS {
                return Err(c.err(
                    "basin.grid",
                    format_args!(
                        "[{n_roll}, {n_rate}] is {cells} cells, about {:.1} GB of memory; at \
                         most {MAX_GRID_CELLS} cells are allowed",
                        cells as f64 * BYTES_PER_CELL / 1e9
                    ),
                ));
            }
            [n_roll as usize, n_rate as usize]
        }
    };
    let window = |key: &str, r: Option<&file::RangeFile>, default| match r {
        None => Ok(Range::Fixed(default)),
        Some(file::RangeFile::Values(r)) => c.range(key, r).map(Range::Fixed),
        Some(file::RangeFile::Word(w)) if w == "auto" => Ok(Range::Auto),
        Some(file::RangeFile::Word(w)) => Err(c.err(
            key,
            format_args!("must be [low, high] or \"auto\"; found \"{w}\""),
        )),
    };
    let roll_range = window(
        "basin.roll_range_rad",
        b.and_then(|b| b.roll_range_rad.as_ref()),
        DEFAULT_ROLL_RANGE,
    )?;
    let rate_range = window(
        "basin.rate_range_rad_s",
        b.and_then(|b| b.rate_range_rad_s.as_ref()),
        DEFAULT_RATE_RANGE,
    )?;
    bounded_window(
        c,
        "basin.roll_range_rad",
        &roll_range,
        MAX_ROLL_RAD,
        "rad",
        grid[0],
    )?;
    bounded_window(
        c,
        "basin.rate_range_rad_s",
        &rate_range,
        MAX_RATE_RAD_S,
        "rad/s",
        grid[1],
    )?;
    let duration = c
        .opt_positive("basin.duration_s", b.and_then(|b| b.duration_s))?
        .unwrap_or(DEFAULT_DURATION);
    let time_step = c
        .opt_positive("basin.time_step_s", b.and_then(|b| b.time_step_s))?
        .unwrap_or(DEFAULT_TIME_STEP);
    if time_step > duration {
        return Err(c.err(
            "basin.time_step_s",
            format_args!("must not exceed `basin.duration_s` ({duration}); found {time_step}"),
        ));
    }
    let capsize_angle = match b.and_then(|b| b.capsize_angle.as_deref()) {
        None | Some("vanishing") => CapsizeAngle::Vanishing,
        Some("flooding") if flooding_angle.is_some() => CapsizeAngle::Flooding,
        Some("flooding") => {
            return Err(c.err(
                "basin.capsize_angle",
                "is \"flooding\" but the file gives no `hull.flooding_angle_deg`",
            ));
        }
        Some(other) => {
            return Err(c.err(
                "basin.capsize_angle",
                format_args!("must be \"vanishing\" or \"flooding\"; found \"{other}\""),
            ));
        }
    };
    Ok(BasinSettings {
        grid,
        roll_range,
        rate_range,
        duration,
        time_step,
        capsize_angle,
    })
}
