//! Studies built from basins: the assessment of one ship ([`assess`]), its survivability curves
//! ([`survival`]), the search for the limiting heights ([`limit`]) and the capsize diagram over
//! wave periods ([`diagram`]).

pub mod assess;
pub mod diagram;
pub mod limit;
pub mod survival;
