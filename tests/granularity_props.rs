//! Fault granularity (docs/theory.md §10): kappa of the quotient graph
//! equals the diagnosability over hypotheses that are unions of blocks,
//! computed by brute force on the execution graph.

use persys_plan::limits::Limits;
use persys_plan::spec::{FaultKind, Spec};
use persys_plan::unroll::unroll;
use proptest::prelude::*;

fn random_spec() -> impl Strategy<Value = String> {
    (
        2usize..=4,
        proptest::collection::vec((1u8..=2, any::<bool>()), 4),
        proptest::collection::vec((0usize..4, 0usize..4, 0u8..3, any::<bool>()), 2..=7),
    )
        .prop_map(|(m, mods, tests)| {
            let mut s = String::from("name: g\nwindow: { steps: 2 }\nmodules:\n");
            for (i, (rate, persistent)) in mods.iter().take(m).enumerate() {
                s += &format!(
                    "  - {{ name: m{i}, rate_hz: {}{} }}\n",
                    u32::from(*rate) * 10,
                    if *persistent {
                        ", fault: persistent"
                    } else {
                        ""
                    }
                );
            }
            s += "tests:\n";
            for (k, (a, b, lag, sym)) in tests.iter().enumerate() {
                let (a, b) = (a % m, b % m);
                let lag = if a == b { (*lag).max(1) } else { *lag };
                if *sym {
                    s += &format!("  - {{ name: t{k}, between: [m{a}, m{b}], lag: {lag} }}\n");
                } else {
                    s += &format!("  - {{ name: t{k}, tester: m{a}, tested: m{b}, lag: {lag} }}\n");
                }
            }
            s
        })
}

/// Whether a test that ran separates the two hypotheses (sets of nodes of
/// the execution graph): its tester outside both, its tested node in one.
fn separated(edges: &[(u32, u32)], a: &[bool], b: &[bool]) -> bool {
    edges
        .iter()
        .any(|&(u, w)| !a[u as usize] && !b[u as usize] && a[w as usize] != b[w as usize])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    #[test]
    fn quotient_kappa_is_block_diagnosability(yaml in random_spec()) {
        let spec = Spec::from_yaml_str(&yaml, "g.yaml").unwrap();
        let exec = unroll(&spec.with_fault(FaultKind::Intermittent), &Limits::default(), "g").unwrap();
        let quot = unroll(&spec, &Limits::default(), "g").unwrap();
        // Blocks on the execution graph: a persistent module's executions
        // together, every other execution alone.
        let g = exec.graph();
        let mut blocks: Vec<Vec<usize>> = Vec::new();
        let mut module_block = std::collections::HashMap::new();
        for (i, n) in exec.nodes().iter().enumerate() {
            if spec.module(n.module).fault() == FaultKind::Persistent {
                let b = *module_block.entry(n.module.index()).or_insert_with(|| {
                    blocks.push(Vec::new());
                    blocks.len() - 1
                });
                blocks[b].push(i);
            } else {
                blocks.push(vec![i]);
            }
        }
        let nb = blocks.len();
        prop_assume!(nb <= 8);
        prop_assert_eq!(quot.graph().node_count(), nb);
        let hyp = |mask: u32| {
            let mut f = vec![false; g.node_count()];
            for (b, nodes) in blocks.iter().enumerate() {
                if mask & (1 << b) != 0 {
                    for &v in nodes {
                        f[v] = true;
                    }
                }
            }
            f
        };
        let sets: Vec<Vec<bool>> = (0u32..1 << nb).map(hyp).collect();
        let mut best = usize::MAX;
        for m1 in 0u32..1 << nb {
            for m2 in (m1 + 1)..1 << nb {
                let size = m1.count_ones().max(m2.count_ones()) as usize;
                if size < best && !separated(g.edges(), &sets[m1 as usize], &sets[m2 as usize]) {
                    best = size;
                }
            }
        }
        let k = persys_plan::kappa::kappa(quot.graph()).unwrap().kappa();
        prop_assert_eq!(k, best - 1, "{}", yaml);
    }
}
