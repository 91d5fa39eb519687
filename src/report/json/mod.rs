//! Every JSON document the tool writes, one file per document.
//!
//! Each document is a serde struct whose field order is the output order,
//! so the same inputs give byte-identical JSON. Each carries a `schema`
//! field, `persys-plan/<document>/<version>` ([`ids`]), and has a JSON
//! Schema generated from the same struct ([`super::schema::schemas`]) and
//! committed under `schemas/` (a test fails when a committed schema is
//! stale). Everything that measures time sits under a `timing` key (or,
//! in the evidence report, under `reproducibility`). The rate and delay
//! documents live beside their text renderers ([`super::risk`],
//! [`super::delays`]), the evidence report in [`super::evidence`].
//!
//! The builders take finished values from [`crate::analysis`] and the
//! engines; they compute nothing but names and rates.

pub mod ids;

mod check;
mod error;
mod graph;
mod identify;
mod kappa;
mod pareto;
mod plan;
mod simulate;
mod sweep;
mod unroll;
mod verify;
mod windows;

pub use check::*;
pub use error::*;
pub use graph::*;
pub use identify::*;
pub use kappa::*;
pub use pareto::*;
pub use plan::*;
pub use simulate::*;
pub use sweep::*;
pub use unroll::*;
pub use verify::*;
pub use windows::*;
