//! Studies built from basins: the assessment of one ship ([`assess`]) and its survivability
//! curves ([`survival`]).

pub mod assess;
pub mod diagram;
pub mod limit;
pub mod survival;
