//! Studies built from basins: the assessment of one ship ([`assess`]), its survivability
//! curves ([`survival`]) and stochastic basins in irregular seas ([`stochastic`]).

pub mod assess;
pub mod stochastic;
pub mod survival;
