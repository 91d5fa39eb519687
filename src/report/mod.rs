//! Rendering only: text tables, JSON documents, DOT, the evidence report
//! (Markdown, HTML, plots). Every function here takes finished values from
//! [`crate::analysis`] and the engines and computes nothing but layout.
//!
//! * [`json`] — the JSON documents and their schemas ([`risk`] has its
//!   own file, with its text);
//! * [`text`] — the terminal renderings;
//! * [`dot`] — Graphviz;
//! * [`evidence`] and [`document`] — `report.json`, Markdown and HTML;
//! * `plots` and `write` (feature `plots`) — charts and the report files.

#[cfg(feature = "plots")]
pub mod architecture;
pub mod delays;
pub mod document;
pub mod dot;
pub mod evidence;
mod format;
#[cfg(feature = "plots")]
pub mod glyphs;
pub mod json;
pub mod module_view;
#[cfg(feature = "plots")]
pub mod plots;
pub mod risk;
pub mod schema;
pub mod text;
#[cfg(feature = "plots")]
pub mod write;

pub use format::{fmt_num, names, round6, round9, set_text, share};
