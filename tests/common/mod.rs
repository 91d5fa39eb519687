//! Test helpers: a graph from index pairs. Every generator lives in the
//! library's `persys_plan::gen`, shared with the benches.

#![allow(dead_code)]

use persys_plan::graph::DiagGraph;

#[allow(unused_imports)]
pub use persys_plan::gen::{complete, d1t, hypercube, random_digraph as random, ring, two_cliques};

/// Names p0..p{n-1}.
pub fn names(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("p{i}")).collect()
}

/// A graph from index pairs.
pub fn graph(n: usize, edges: impl IntoIterator<Item = (u32, u32)>) -> DiagGraph {
    DiagGraph::from_edges(names(n), edges).unwrap()
}
