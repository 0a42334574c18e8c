//! Studies built from basins: the assessment of one ship ([`assess`]) and its survivability
//! curves ([`survival`]), stochastic basins in irregular seas ([`stochastic`]) computed
//! as independent cases ([`spectral`]), sweeps over
//! ship-file keys ([`sweep`]), the splitting of a study into shards merged back exactly
//! ([`shard`]), the search for the limiting heights ([`limit`]), the capsize diagram over wave
//! periods ([`diagram`]), the limiting KG of a loading condition ([`kg_limit`]), roll time
//! histories from one start ([`simulate`]) and the limiting height against heading and speed
//! ([`polar`]).

pub mod assess;
pub mod assessment;
pub mod diagram;
pub mod kg_limit;
pub mod limit;
pub mod memory;
pub mod polar;
pub mod shard;
pub mod simulate;
pub mod spectral;
pub mod stochastic;
pub mod survival;
pub mod sweep;
