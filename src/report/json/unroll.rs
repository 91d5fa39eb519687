//! The `unroll --format json` document: the temporal diagnostic graph.

use schemars::JsonSchema;
use serde::Serialize;

use crate::graph::NodeId;
use crate::report::format::round9;
use crate::spec::Spec;
use crate::unroll::UnrolledGraph;

use super::ids;

/// One node in the `unroll` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct NodeJson {
    /// Node name (`module@k`).
    pub name: String,
    /// Module name.
    pub module: String,
    /// Execution index.
    pub index: u64,
    /// Execution time in seconds (`null` for static modules).
    pub time_s: Option<f64>,
}

/// One edge in the `unroll` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct EdgeJson {
    /// Tester node name.
    pub tester: String,
    /// Tested node name.
    pub tested: String,
    /// Names of the candidate tests producing this edge.
    pub tests: Vec<String>,
}

/// The `unroll --format json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct UnrollJson {
    /// `persys-plan/unroll/1`.
    pub schema: &'static str,
    /// Every execution in the window.
    pub nodes: Vec<NodeJson>,
    /// Every edge, with the tests that produce it.
    pub edges: Vec<EdgeJson>,
}

/// Builds the `unroll` document.
pub fn unroll_json(spec: &Spec, u: &UnrolledGraph) -> UnrollJson {
    let g = u.graph();
    UnrollJson {
        schema: ids::UNROLL,
        nodes: u
            .nodes()
            .iter()
            .zip(g.node_ids())
            .map(|(n, v)| NodeJson {
                name: g.name(v).to_string(),
                module: spec.module(n.module).name().to_string(),
                index: u64::from(n.index),
                time_s: n.time_s.map(round9),
            })
            .collect(),
        edges: g
            .edges()
            .iter()
            .enumerate()
            .map(|(e, &(a, b))| EdgeJson {
                tester: g.name(NodeId(a)).to_string(),
                tested: g.name(NodeId(b)).to_string(),
                tests: u
                    .edge_tests(e)
                    .iter()
                    .map(|&t| spec.test(t).name().to_string())
                    .collect(),
            })
            .collect(),
    }
}
