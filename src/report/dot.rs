//! Graphviz DOT output: modules as clusters, edges labelled with tests.

use std::fmt::Write;

use crate::graph::{DiagGraph, NodeId};
use crate::kappa::Witness;
use crate::spec::{Spec, TestId};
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
            if n.module.index() == mi {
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

const KIND_COLORS: [(&str, &str); 4] = [
    ("input-admissibility", "#1f77b4"),
    ("output-consistency", "#2ca02c"),
    ("io-consistency", "#9467bd"),
    ("temporal", "#ff7f0e"),
];

/// DOT of a design: modules as clusters, the certificate pair coloured,
/// the design's edges coloured by test kind.
pub fn design_dot(spec: &Spec, u: &UnrolledGraph, sel: &[bool], w: Option<&Witness>) -> String {
    let g = u.graph();
    let mut cert = vec![0u8; g.node_count()];
    if let Some(w) = w {
        for v in w.f1() {
            cert[v.index()] |= 1;
        }
        for v in w.f2() {
            cert[v.index()] |= 2;
        }
    }
    let mut s = String::new();
    let _ = writeln!(s, "digraph {} {{", q(spec.name()));
    let _ = writeln!(s, "  rankdir=LR;\n  node [shape=box, style=filled, fillcolor=white, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=9];");
    let _ = writeln!(
        s,
        "  // Certificate: F1 only = salmon, F2 only = lightblue, both = plum."
    );
    for (mi, m) in spec.modules().iter().enumerate() {
        let _ = writeln!(
            s,
            "  subgraph {} {{\n    label={};",
            q(&format!("cluster_{mi}")),
            q(m.name())
        );
        for (i, n) in u.nodes().iter().enumerate() {
            if n.module.index() == mi {
                let fill = match cert[i] {
                    1 => "salmon",
                    2 => "lightblue",
                    3 => "plum",
                    _ => "white",
                };
                let _ = writeln!(s, "    {} [fillcolor={fill}];", q(g.name(NodeId(i as u32))));
            }
        }
        let _ = writeln!(s, "  }}");
    }
    for (e, &(a, b)) in g.edges().iter().enumerate() {
        let tests: Vec<TestId> = u
            .edge_tests(e)
            .iter()
            .copied()
            .filter(|t| sel[t.index()])
            .collect();
        let Some(first) = tests.first() else { continue };
        let color = spec
            .test(*first)
            .kind()
            .and_then(|k| KIND_COLORS.iter().find(|(n, _)| *n == k.as_str()))
            .map_or("#555555", |(_, c)| c);
        let label: Vec<&str> = tests.iter().map(|&t| spec.test(t).name()).collect();
        let _ = writeln!(
            s,
            "  {} -> {} [color={}, fontcolor={}, label={}];",
            q(g.name(NodeId(a))),
            q(g.name(NodeId(b))),
            q(color),
            q(color),
            q(&label.join(", "))
        );
    }
    s.push_str("}\n");
    s
}
