//! capsize: how much wave does this ship survive?
//!
//! The library behind the `capsize` command. Data flows one way:
//! ship file ([`shipfile`]) -> validated ship in SI units ([`ship`]) -> GZ curves ([`gz`]) and
//! criteria ([`criteria`]) -> roll model ([`model`], with damping from [`ikeda`]) -> safe basins
//! ([`basin`]) -> survivability ([`survival`]) -> files ([`output`], [`plot`]).
//! [`assessment`] runs the whole method for one ship. The commands of the CLI live in [`commands`]; `src/main.rs` only parses and reports.
//!
//! The method is Hasanudin & Chen (2015), "Modification of the Intact Stability Criteria to
//! Assess the Ship Survivability from Capsizing"; see `../shared/method.md` for every formula.

pub mod assessment;
pub mod basin;
pub mod cli;
pub mod commands;
pub mod criteria;
pub mod error;
pub mod gz;
pub mod ikeda;
pub mod model;
pub mod output;
pub mod plot;
pub mod sea;
pub mod seaway;
pub mod ship;
pub mod shipfile;
pub mod stochastic;
pub mod survival;

pub use error::{Error, Result};

/// Gravitational acceleration used everywhere (m/s^2): the value of the IMO code and the Ikeda
/// regressions (method.md, preamble).
pub const G: f64 = 9.81;

/// Program version recorded in every summary.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
