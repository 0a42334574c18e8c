//! The ship file as written: serde structs that mirror the TOML of interface.md exactly, with
//! `deny_unknown_fields` everywhere. Units live in the key names; conversion happens in `ship`.
//!
//! OWNER NOTE (skeleton): to be filled in.

use serde::{Deserialize, Serialize};

/// The whole ship file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ShipFile {
    /// `name`.
    pub name: String,
}

/// stub
pub fn parse_table(_text: &str, _origin: &str) -> crate::Result<toml::Table> {
    unimplemented!("skeleton")
}
/// stub
pub fn set_key(_root: &mut toml::Table, _dotted: &str, _value: f64) -> crate::Result<()> {
    unimplemented!("skeleton")
}
/// stub
pub fn set_value(_root: &mut toml::Table, _dotted: &str, _value: toml::Value) -> crate::Result<()> {
    unimplemented!("skeleton")
}
