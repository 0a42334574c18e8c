//! Studies built from basins: the assessment of one ship ([`assess`]) and its survivability
//! curves ([`survival`]), sweeps over ship-file keys ([`sweep`]), the splitting of a study
//! into shards merged back exactly ([`shard`]), and the limiting KG of a loading condition
//! ([`kg_limit`]).

pub mod assess;
pub mod kg_limit;
pub mod shard;
pub mod survival;
pub mod sweep;
