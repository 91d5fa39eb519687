//! Graphviz DOT output: modules as clusters, edges labelled with tests.

use std::fmt::Write;

use crate::graph::{DiagGraph, NodeId};
use crate::spec::Spec;
use crate::unroll::UnrolledGraph;

/// Quotes a string for DOT.
pub(crate) fn q(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

/// DOT for an unrolled spec: one cluster per module, edges labelled with
/// the names of the tests that produce them.
pub fn unrolled_dot(spec: &Spec, u: &UnrolledGraph) -> String {
    let g = u.graph();
    let mut s = String::new();
    let _ = writeln!(s, "digraph {} {{", q(spec.name()));
    let _ = writeln!(s, "  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=9];");
    for (mi, m) in spec.modules().iter().enumerate() {
        let _ = writeln!(s, "  subgraph {} {{", q(&format!("cluster_{mi}")));
        let _ = writeln!(s, "    label={};", q(m.name()));
        for (i, n) in u.nodes().iter().enumerate() {
            if n.module.0 as usize == mi {
                let _ = writeln!(s, "    {};", q(g.name(NodeId(i as u32))));
            }
        }
        let _ = writeln!(s, "  }}");
    }
    for (e, &(a, b)) in g.edges().iter().enumerate() {
        let label: Vec<&str> = u
            .edge_tests(e)
            .iter()
            .map(|&t| spec.test(t).name())
            .collect();
        let _ = writeln!(
            s,
            "  {} -> {} [label={}];",
            q(g.name(NodeId(a))),
            q(g.name(NodeId(b))),
            q(&label.join(", "))
        );
    }
    s.push_str("}\n");
    s
}

/// DOT for a plain graph.
pub fn graph_dot(g: &DiagGraph) -> String {
    let mut s = String::from("digraph diagnostic {\n  node [shape=circle];\n");
    for v in g.names() {
        let _ = writeln!(s, "  {};", q(v));
    }
    for &(a, b) in g.edges() {
        let _ = writeln!(s, "  {} -> {};", q(g.name(NodeId(a))), q(g.name(NodeId(b))));
    }
    s.push_str("}\n");
    s
}
