//! Studies built from basins: the assessment of one ship ([`assess`]) and its survivability
//! curves ([`survival`]), sweeps over ship-file keys ([`sweep`]), and the splitting of a study
//! into shards merged back exactly ([`shard`]).

pub mod assess;
pub mod shard;
pub mod survival;
pub mod sweep;
