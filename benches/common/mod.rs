//! Bench helpers over the library's shared generators.

#![allow(dead_code)]

use persys_plan::limits::Limits;
use persys_plan::spec::Spec;
use persys_plan::unroll::{unroll, UnrolledGraph};

#[allow(unused_imports)]
pub use persys_plan::gen::{hypercube, random_digraph as random_graph, stack_yaml};

/// A file of the repository by its path from the repository root (a
/// bench runs in this crate's folder, one below).
pub fn repo_file(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(path)
}

/// Parses and unrolls a generated spec.
pub fn unrolled(yaml: &str) -> (Spec, UnrolledGraph) {
    let spec = Spec::from_yaml_str(yaml, "generated.yaml").unwrap();
    let u = unroll(&spec, &Limits::default(), "generated.yaml").unwrap();
    (spec, u)
}

/// 20 modules at 10 Hz over 100 steps (2,000 nodes) with 60 candidate
/// tests: a temporal self-test per module and symmetric comparisons with
/// the neighbours at distance 1 and 3, with seeded random costs.
pub fn planner_yaml_60() -> String {
    persys_plan::gen::ring_stack_yaml(20, &[1, 3], 100, 3)
}
