//! # persys-plan
//!
//! Design-time diagnosability planning for perception systems, after
//! "Monitoring and Diagnosability of Perception Systems" (Antonante, Spivak,
//! Carlone, IROS 2021). The pipeline, one module per stage:
//!
//! 1. [`spec`] — read and validate a YAML system spec (modules, rates,
//!    candidate consistency tests, costs), with located errors.
//! 2. [`unroll`] — unroll it over a time window into a temporal diagnostic
//!    graph (one node per module execution, one PMC edge per test instance).
//! 3. [`graph`] — the compact graph the engines work on (also readable from
//!    a plain edge list).
//! 4. [`kappa`] — exact diagnosability with a certificate, the Hakimi–Amin
//!    reference, brute force, and cheap bounds.
//! 5. [`plan`] — the cheapest test set reaching a target kappa: a
//!    row-generation MILP (HiGHS), its LP bound (HiGHS duals, checked by
//!    weak duality; Clarabel as a cross-check), an exhaustive
//!    reference.
//! 6. [`identify`] and [`simulate`] — the runtime identifier (syndrome to
//!    faulty executions) and synthetic-syndrome validation.
//! 7. [`analysis`] — the workflow every front end shares: load once,
//!    unroll once, certified kappa, planning, one validation policy, window
//!    sweeps, the evidence report's data.
//! 8. [`report`] — rendering only: text, JSON documents (with schemas), DOT,
//!    the evidence report (Markdown, HTML, plots with the `plots` feature).
//!
//! Beside them: [`gen`] (graph families and random graphs of exact kappa),
//! [`limits`] (explicit size limits) and [`error`] (located input errors).
//! The command line is a thin binary over this library (feature `cli`,
//! default); the library builds on the engines alone with
//! `--no-default-features`. The mathematics is in `docs/theory.md`.
//!
//! ```
//! use persys_plan::{spec::Spec, unroll::unroll, kappa::kappa, limits::Limits};
//! let spec = Spec::from_yaml_str(r#"
//! name: three-sensors
//! window: { steps: 1 }
//! modules:
//!   - { name: lidar, rate_hz: 10 }
//!   - { name: radar, rate_hz: 10 }
//!   - { name: camera, rate_hz: 10 }
//! tests:
//!   - { name: lidar-radar, between: [lidar, radar] }
//!   - { name: radar-camera, between: [radar, camera] }
//!   - { name: camera-lidar, between: [camera, lidar] }
//! "#, "three.yaml").unwrap();
//! let unrolled = unroll(&spec, &Limits::default(), "three.yaml").unwrap();
//! let result = kappa(unrolled.graph()).unwrap();
//! assert_eq!(result.kappa(), 1); // one faulty sensor can be identified
//! assert!(result.witness().verify(unrolled.graph())); // and not two
//! ```

// One audited call into HiGHS's C API (the branch-and-bound node count,
// which the `highs` crate reads with the wrong integer type) is the only
// unsafe code: `plan::model::mip_node_count`.
#![deny(unsafe_code)]
#![deny(missing_docs)]
// Nothing a user passes may panic the library: no unwrap/expect outside tests.
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

pub mod analysis;
pub mod choice;
pub mod error;
pub mod gen;
pub mod graph;
pub mod identify;
pub mod kappa;
pub mod limits;
pub mod naming;
pub mod plan;
pub mod progress;
pub mod report;
pub mod simulate;
pub mod spec;
pub mod unroll;

pub use error::InputError;
