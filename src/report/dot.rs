//! Graphviz DOT output: modules as clusters, edges labelled with tests.

use std::fmt::Write;

use crate::graph::{DiagGraph, NodeId};
use crate::kappa::Witness;
use crate::spec::{Spec, TestId};
use crate::unroll::UnrolledGraph;

/// Quotes a string for DOT.
pub(crate) fn q(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    let _ = write_q(&mut out, s);
    out
}

/// Writes `s` quoted for DOT, without building the quoted string.
fn write_q(w: &mut impl Write, s: &str) -> std::fmt::Result {
    w.write_char('"')?;
    let mut rest = s;
    while let Some(i) = rest.find(['\\', '"']) {
        w.write_str(&rest[..i])?;
        w.write_char('\\')?;
        w.write_str(&rest[i..=i])?;
        rest = &rest[i + 1..];
    }
    w.write_str(rest)?;
    w.write_char('"')
}

/// DOT for an unrolled spec: one cluster per module, edges labelled with
/// the names of the tests that produce them.
pub fn unrolled_dot(spec: &Spec, u: &UnrolledGraph) -> String {
    let mut s = String::new();
    let _ = write_unrolled_dot(&mut s, spec, u);
    s
}

/// [`unrolled_dot`] written to `w` as it is laid out: a million-execution
/// window's drawing is hundreds of megabytes, never held whole.
pub fn write_unrolled_dot(w: &mut impl Write, spec: &Spec, u: &UnrolledGraph) -> std::fmt::Result {
    let g = u.graph();
    writeln!(w, "digraph {} {{", q(spec.name()))?;
    writeln!(w, "  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=9];")?;
    // Each module's executions, in node order, gathered in one pass.
    let mut of_module: Vec<Vec<u32>> = vec![Vec::new(); spec.modules().len()];
    for (i, n) in u.nodes().iter().enumerate() {
        if let Some(list) = of_module.get_mut(n.module.index()) {
            list.push(i as u32);
        }
    }
    for (mi, m) in spec.modules().iter().enumerate() {
        writeln!(w, "  subgraph {} {{", q(&format!("cluster_{mi}")))?;
        writeln!(w, "    label={};", q(m.name()))?;
        for &i in &of_module[mi] {
            w.write_str("    ")?;
            write_q(w, g.name(NodeId(i)))?;
            w.write_str(";\n")?;
        }
        writeln!(w, "  }}")?;
    }
    let mut label = String::new();
    for (e, &(a, b)) in g.edges().iter().enumerate() {
        label.clear();
        for (i, &t) in u.edge_tests(e).iter().enumerate() {
            if i > 0 {
                label.push_str(", ");
            }
            label.push_str(spec.test(t).name());
        }
        w.write_str("  ")?;
        write_q(w, g.name(NodeId(a)))?;
        w.write_str(" -> ")?;
        write_q(w, g.name(NodeId(b)))?;
        w.write_str(" [label=")?;
        write_q(w, &label)?;
        w.write_str("];\n")?;
    }
    w.write_str("}\n")
}

/// DOT for a plain graph.
pub fn graph_dot(g: &DiagGraph) -> String {
    let mut s = String::new();
    let _ = write_graph_dot(&mut s, g);
    s
}

/// [`graph_dot`] written to `w` as it is laid out.
pub fn write_graph_dot(w: &mut impl Write, g: &DiagGraph) -> std::fmt::Result {
    w.write_str("digraph diagnostic {\n  node [shape=circle];\n")?;
    for v in g.names() {
        w.write_str("  ")?;
        write_q(w, v)?;
        w.write_str(";\n")?;
    }
    for &(a, b) in g.edges() {
        w.write_str("  ")?;
        write_q(w, g.name(NodeId(a)))?;
        w.write_str(" -> ")?;
        write_q(w, g.name(NodeId(b)))?;
        w.write_str(";\n")?;
    }
    w.write_str("}\n")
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

/// DOT of the module view: one node per module (name, rate, fault kind),
/// one arc per candidate test labelled with its name and cost and coloured
/// by kind. A one-way test points from tester to tested, a symmetric
/// comparison has arrows at both ends, a test of a module against its own
/// earlier output is a loop. With `sel` (a design's selection), the
/// selected tests are drawn bold and the others dashed grey. Readable
/// where the execution-level graph is not: it has one node per module
/// whatever the window.
pub fn module_dot(spec: &Spec, sel: Option<&[bool]>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "digraph {} {{", q(&format!("{} (modules)", spec.name())));
    let _ = writeln!(
        s,
        "  rankdir=LR;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=9];"
    );
    for m in spec.modules() {
        let rate = m
            .rate_hz()
            .map_or_else(|| "static".to_string(), |r| format!("{r} Hz"));
        let fault = match m.fault() {
            crate::spec::FaultKind::Persistent => ", persistent",
            crate::spec::FaultKind::Intermittent => "",
        };
        // `\n` is DOT's line break inside a label, so the name is
        // escaped by hand rather than through `q`.
        let name = m.name().replace('\\', "\\\\").replace('"', "\\\"");
        let _ = writeln!(s, "  {} [label=\"{name}\\n{rate}{fault}\"];", q(m.name()));
    }
    for (i, t) in spec.tests().iter().enumerate() {
        let (from, to, both) = match t.direction() {
            crate::spec::Direction::OneWay { tester, tested } => (tester, tested, false),
            crate::spec::Direction::Symmetric { a, b } => (a, b, true),
        };
        let color = t
            .kind()
            .and_then(|k| KIND_COLORS.iter().find(|(n, _)| *n == k.as_str()))
            .map_or("#555555", |(_, c)| c);
        let lag = if t.lag() > 0 {
            format!(", lag {}", t.lag())
        } else {
            String::new()
        };
        let label = format!("{} ({}{lag})", t.name(), t.cost());
        let style = match sel {
            Some(sel) if sel.get(i).copied().unwrap_or(false) => {
                format!("color={}, penwidth=2", q(color))
            }
            Some(_) => "color=\"#bbbbbb\", fontcolor=\"#999999\", style=dashed".to_string(),
            None => format!("color={}", q(color)),
        };
        let _ = writeln!(
            s,
            "  {} -> {} [label={}, {style}{}];",
            q(spec.module(from).name()),
            q(spec.module(to).name()),
            q(&label),
            if both { ", dir=both" } else { "" }
        );
    }
    s.push_str("}\n");
    s
}

#[cfg(test)]
mod tests {
    use crate::report::dot::q;

    proptest::proptest! {
        /// Quoting for DOT escapes every backslash and double quote, as
        /// the replacements one after the other do, and nothing else.
        #[test]
        fn quoting_escapes_backslashes_and_quotes(s in "[a-z\\\\\" é@]{0,12}") {
            let reference = format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""));
            proptest::prop_assert_eq!(q(&s), reference);
        }
    }
}
