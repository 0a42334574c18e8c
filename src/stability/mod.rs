//! Stability rules on the righting-lever curve: the GZ fits of the real ship and the IMO minimum
//! ship ([`gz`]), the IS Code 2008 Part A 2.2 criteria check ([`criteria`]) and the 2.3 weather
//! criterion with its SGISC dead-ship Level 1 variant ([`weather`]), and both together as one loading
//! condition's verdict ([`intact`]).

pub mod criteria;
pub mod gz;
pub mod intact;
pub mod pchip;
pub mod weather;
