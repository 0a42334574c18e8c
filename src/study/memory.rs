//! Memory a run needs, estimated before any work from the grid, the heights, the conditions
//! and the realisations, so that a run too large for the machine is refused at once (exit 1,
//! with the estimate) instead of aborting hours later when an allocation fails.
//!
//! The per-cell figures are measured (docs/cli.md, "Memory"): a basin kept for the run holds a
//! safe mask and a capsize time per cell (1 + 8 bytes, with the cache's overhead about 10); the
//! basin being computed needs as much again in work arrays. `assess` keeps every basin of a
//! condition until its files are built.

use crate::ship::{Reference, Ship};

/// Bytes per grid cell of a basin kept for the run (mask, capsize time, overhead).
pub const BYTES_PER_CELL: u128 = 10;
/// Bytes of output per picture or report section kept in memory until the files are written
/// (PNG and HTML; an upper bound of the 1000 x 800 pictures).
pub const BYTES_PER_PICTURE: u128 = 1 << 20;
/// Upper bound of the basins the limit search adds per ship (docs/method.md 13: at most 32 scan
/// steps, then two bisections of at most 16 halvings each).
pub const SEARCH_BASINS: u128 = 64;

fn cells(ship: &Ship) -> u128 {
    ship.basin.grid[0] as u128 * ship.basin.grid[1] as u128
}

/// Basins `assess` keeps for one condition (without the one being computed).
fn assess_basins(ship: &Ship, search: bool) -> u128 {
    let requests = crate::study::assess::basin_requests(ship) as u128;
    if ship.waves.spectrum.is_irregular() {
        // The calm pair, per positive Hs the first realisation's basins and the probability map
        // (8 bytes per cell, close to one basin), and the regular-wave comparison.
        let positive = ship.waves.heights.iter().filter(|&&h| h > 0.0).count() as u128;
        return 2 + positive * 4;
    }
    let per = match ship.imo.reference {
        Reference::Calm => 1,
        Reference::SameWaves => 2,
    };
    requests + if search { per * SEARCH_BASINS } else { 0 }
}

/// Estimated peak memory of `assess` for one condition, bytes: its basins, the one being
/// computed, and its pictures.
pub fn assess_bytes(ship: &Ship, search: bool) -> u128 {
    let pictures = ship.waves.heights.len() as u128 * 2 + 8;
    (assess_basins(ship, search) + 1) * cells(ship) * BYTES_PER_CELL + pictures * BYTES_PER_PICTURE
}

/// Estimated memory of the basins one case of a study (`sweep`, `diagram`) keeps in the study's
/// basin cache, bytes (no pictures: those studies draw one picture for all cases). A study
/// keeps every case's basins, so its estimate is the sum over its cases plus one basin in work.
pub fn case_bytes(ship: &Ship, search: bool) -> u128 {
    assess_basins(ship, search) * cells(ship) * BYTES_PER_CELL
}

/// One basin being computed, bytes (the work arrays beside the kept basins).
pub fn working_bytes(ship: &Ship) -> u128 {
    cells(ship) * BYTES_PER_CELL
}

/// Estimated peak memory of a multi-condition `assess`, bytes: the largest condition's basins
/// (each condition's are freed once its files are built) and the files of every condition, all
/// held until the one transaction writes them.
pub fn conditions_bytes<'a>(ships: impl IntoIterator<Item = &'a Ship>, search: bool) -> u128 {
    let mut peak = 0;
    let mut files = 0;
    for ship in ships {
        let pictures = ship.waves.heights.len() as u128 * 2 + 8;
        files += pictures * BYTES_PER_PICTURE;
        peak = peak.max((assess_basins(ship, search) + 1) * cells(ship) * BYTES_PER_CELL);
    }
    peak + files
}

/// Estimated peak memory of one basin (`basin`, and each case of the studies that compute one
/// basin at a time), bytes, with its CSV text (2 bytes per cell).
pub fn basin_bytes(ship: &Ship) -> u128 {
    cells(ship) * (2 * BYTES_PER_CELL + 2)
}

/// Estimated peak memory of `simulate`, bytes: per realisation and RK4 step three numbers kept
/// (8 bytes each) and written as text in `roll.csv` (about 24 bytes each), plus the basin of
/// the picture.
pub fn simulate_bytes(ship: &Ship, realisations: usize) -> u128 {
    let steps = (ship.basin.duration / ship.basin.time_step).ceil().max(1.0) as u128 + 1;
    steps * realisations as u128 * 3 * (8 + 24) + 2 * cells(ship) * BYTES_PER_CELL
}

/// `bytes` in words (GB with two decimals, MB below 0.1 GB).
pub fn describe(bytes: u128) -> String {
    let gb = bytes as f64 / 1e9;
    if gb >= 0.1 {
        format!("{gb:.2} GB")
    } else {
        format!("{:.1} MB", bytes as f64 / 1e6)
    }
}
