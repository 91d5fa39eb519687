//! The `gen ... --json` document: a generated graph.

use schemars::JsonSchema;
use serde::Serialize;

use crate::graph::DiagGraph;

use super::ids;

/// The `gen --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct GraphJson {
    /// `persys-plan/graph/1`.
    pub schema: &'static str,
    /// What the graph is.
    pub comment: String,
    /// Node names.
    pub nodes: Vec<String>,
    /// `[tester, tested]` pairs.
    pub edges: Vec<[String; 2]>,
}

/// Builds the `gen --json` document.
pub fn graph_json(g: &DiagGraph, comment: &str) -> GraphJson {
    let n = g.names();
    GraphJson {
        schema: ids::GRAPH,
        comment: comment.to_string(),
        nodes: n.to_vec(),
        edges: g
            .edges()
            .iter()
            .map(|&(u, v)| [n[u as usize].to_string(), n[v as usize].to_string()])
            .collect(),
    }
}
