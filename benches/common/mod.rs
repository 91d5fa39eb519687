//! Builders shared by the benches.

#![allow(dead_code)]

use persys_plan::graph::DiagGraph;
use persys_plan::limits::Limits;
use persys_plan::spec::Spec;
use persys_plan::unroll::{unroll, UnrolledGraph};
use rand::{Rng, SeedableRng};

/// A random digraph where each ordered pair is an edge with probability p.
pub fn random_graph(n: usize, p: f64, seed: u64) -> DiagGraph {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut edges = Vec::new();
    for u in 0..n as u32 {
        for v in 0..n as u32 {
            if u != v && rng.random_bool(p) {
                edges.push((u, v));
            }
        }
    }
    DiagGraph::from_edges((0..n).map(|i| format!("p{i}")).collect(), edges).unwrap()
}

/// The hypercube Q_d, every link tested both ways.
pub fn hypercube(d: u32) -> DiagGraph {
    let n = 1u32 << d;
    DiagGraph::from_edges(
        (0..n).map(|i| format!("q{i}")).collect(),
        (0..n).flat_map(|u| (0..d).map(move |b| (u, u ^ (1 << b)))),
    )
    .unwrap()
}

/// A stack of `modules` modules at 10 Hz: each compared with the next
/// `offsets` modules (symmetric), and with its own previous two outputs.
pub fn stack_yaml(modules: usize, offsets: usize, steps: u64) -> String {
    let mut s = format!("name: stack\nwindow: {{ steps: {steps} }}\nmodules:\n");
    for i in 0..modules {
        s += &format!("  - {{ name: m{i}, rate_hz: 10 }}\n");
    }
    s += "tests:\n";
    for i in 0..modules {
        for d in 1..=offsets {
            let j = (i + d) % modules;
            s += &format!("  - {{ name: c{i}-{j}, between: [m{i}, m{j}], cost: {} }}\n", 1 + (i * 7 + d * 3) % 5);
        }
        s += &format!("  - {{ name: t{i}, between: [m{i}, m{i}], lag: 1, kind: temporal }}\n");
        s += &format!("  - {{ name: s{i}, between: [m{i}, m{i}], lag: 2, kind: temporal }}\n");
    }
    s
}

/// Parses and unrolls a generated spec.
pub fn unrolled(yaml: &str) -> (Spec, UnrolledGraph) {
    let spec = Spec::from_yaml_str(yaml, "generated.yaml").unwrap();
    let u = unroll(&spec, &Limits::default(), "generated.yaml").unwrap();
    (spec, u)
}
