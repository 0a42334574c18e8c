//! Reports: every output file is built in memory and written atomically ([`files`]); pictures
//! are drawn with an embedded font ([`plot`]), their curves anti-aliased ([`raster`]).

pub mod files;
pub mod html;
pub mod plot;
pub mod raster;
