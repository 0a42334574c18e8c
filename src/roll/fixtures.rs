//! Test fixtures shared by the unit tests of the roll model and the studies: the 45 m coaster of
//! `ships/` with a `[waves]` table of the test's own.

use super::RollModel;
use crate::ship::Ship;

/// The 45 m coaster of `ships/coaster45.toml` with `extra` (whole lines, each ending in a
/// newline) after its tables and `waves` in its `[waves]` table (after heights 0 and 1 m), and
/// its roll model.
pub fn coaster45(extra: &str, waves: &str) -> (Ship, RollModel) {
    let text = format!(
        "{}\n{extra}[waves]\nheights_m = [0.0, 1.0]\n{waves}\n",
        include_str!("../../ships/coaster45.toml")
            .split("[waves]")
            .next()
            .expect("text before [waves]")
    );
    let ship = crate::ship::parse_str(&text, "coaster45.toml").expect("valid ship");
    let model = RollModel::build(&ship).expect("valid model");
    (ship, model)
}
