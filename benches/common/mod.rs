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
            s += &format!(
                "  - {{ name: c{i}-{j}, between: [m{i}, m{j}], cost: {} }}\n",
                1 + (i * 7 + d * 3) % 5
            );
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

/// 20 modules at 10 Hz over 100 steps (2,000 nodes) with 60 candidate
/// tests: a temporal self-test per module and symmetric comparisons with
/// the neighbours at distance 1 and 3, with seeded random costs.
pub fn planner_yaml_60() -> String {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let m = 20;
    let mut s = String::from("name: gen60\nwindow: { steps: 100 }\nmodules:\n");
    for i in 0..m {
        s += &format!("  - {{ name: m{i}, rate_hz: 10 }}\n");
    }
    s += "tests:\n";
    let mut k = 0;
    for i in 0..m {
        s += &format!(
            "  - {{ name: t{k}, between: [m{i}, m{i}], lag: 1, kind: temporal, cost: {} }}\n",
            rng.random_range(1..=4)
        );
        k += 1;
    }
    for d in [1, 3] {
        for i in 0..m {
            let j = (i + d) % m;
            s += &format!(
                "  - {{ name: t{k}, between: [m{i}, m{j}], kind: output-consistency, cost: {} }}\n",
                rng.random_range(1..=6)
            );
            k += 1;
        }
    }
    s
}
