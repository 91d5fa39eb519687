//! All integration and property tests share this one binary.

mod common;

mod certificate_props;
mod cli;
mod cli_help;
mod delays_props;
mod determinism;
mod families;
mod granularity_props;
mod hostile;
mod identify_props;
mod kappa_props;
mod malformed;
mod no_panic;
mod plan_props;
mod report;
mod review_cli;
mod risk_props;
mod schemas;
mod sound_cli;
mod structure;
mod unroll_props;
mod window_props;
