//! Studies built from basins: the assessment of one ship ([`assess`]), its survivability
//! curves ([`survival`]) and the limiting KG of a loading condition ([`kg_limit`]).

pub mod assess;
pub mod kg_limit;
pub mod survival;
