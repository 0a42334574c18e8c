//! Stability rules on the righting-lever curve: the GZ fits of the real ship and the IMO minimum
//! ship ([`gz`]) and the IS Code 2008 Part A 2.2 criteria check ([`criteria`]).

pub mod criteria;
pub mod gz;
