//! Property tests: the flow engine against the Hakimi-Amin reference and the
//! definition (brute force over fault-set pairs) on random small digraphs.

use persys_plan::graph::DiagGraph;
use persys_plan::kappa::brute::kappa_brute;
use persys_plan::kappa::witness::set_value;
use persys_plan::kappa::{bounds, is_diagnosable, kappa, kappa_hakimi, violated_sets};
use proptest::prelude::*;

use crate::common::graph;

/// Random digraphs with 1..=max_n nodes and a random density, so that both
/// sparse (kappa 0-1) and dense (kappa up to 5) graphs appear.
pub fn digraph(max_n: usize) -> impl Strategy<Value = DiagGraph> {
    (1..=max_n, 0.0f64..1.0).prop_flat_map(|(n, p)| {
        proptest::collection::vec(proptest::bool::weighted(p.clamp(0.01, 0.99)), n * n).prop_map(
            move |bits| {
                let edges = (0..n * n)
                    .filter(|&i| bits[i] && i / n != i % n)
                    .map(|i| ((i / n) as u32, (i % n) as u32));
                graph(n, edges)
            },
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn flow_matches_definition_and_hakimi(g in digraph(9)) {
        let r = kappa(&g).unwrap();
        let k = r.kappa();
        let (kb, f1, f2) = kappa_brute(&g).unwrap();
        prop_assert_eq!(k, kb, "flow vs definition");
        prop_assert!(g.indistinguishable(&f1, &f2));
        prop_assert_eq!(kappa_hakimi(&g).unwrap(), k, "flow vs hakimi");
        let b = bounds(&g);
        prop_assert!(b.lower <= k && k <= b.upper, "bounds {:?} vs {}", b, k);
        prop_assert_eq!(r.bounds().lower, b.lower);
        let w = r.witness();
        prop_assert!(w.verify(&g), "witness pair must share a syndrome");
        prop_assert_eq!(w.f1().len(), k + 1);
        prop_assert!(w.f2().len() == k + 1 || w.f2().len() == k);
        prop_assert_eq!(set_value(&g, w.set()), k + 1);
        // The common syndrome is consistent with both sets.
        let s = w.common_syndrome(&g);
        for set in [w.f1(), w.f2()] {
            let faulty: std::collections::HashSet<u32> = set.iter().map(|v| v.index() as u32).collect();
            for (&(u, v), &bit) in g.edges().iter().zip(&s) {
                if !faulty.contains(&u) {
                    prop_assert_eq!(bit, faulty.contains(&v));
                }
            }
        }
    }

    #[test]
    fn flow_matches_hakimi_on_larger_graphs(g in digraph(12)) {
        let k = kappa(&g).unwrap().kappa();
        prop_assert_eq!(kappa_hakimi(&g).unwrap(), k);
    }

    #[test]
    fn adding_an_edge_never_lowers_kappa(g in digraph(10), a in 0u32..10, b in 0u32..10) {
        let n = g.node_count() as u32;
        prop_assume!(n >= 2);
        // b differs from a by construction.
        let (a, b) = (a % n, (a + 1 + b % (n - 1)) % n);
        let k = kappa(&g).unwrap().kappa();
        let mut edges = g.edges().to_vec();
        edges.push((a, b));
        let h = graph(n as usize, edges);
        prop_assert!(kappa(&h).unwrap().kappa() >= k);
    }

    #[test]
    fn violated_sets_agree_with_kappa(g in digraph(10), t in 0usize..5) {
        let k = kappa(&g).unwrap().kappa();
        let sets = violated_sets(&g, t, 1000);
        // n >= 2t+1 failures are visible through S = V or S = {v} too.
        prop_assert_eq!(sets.is_empty(), t <= k, "t={} k={}", t, k);
        for s in &sets {
            prop_assert!(set_value(&g, s) <= t);
        }
        prop_assert_eq!(is_diagnosable(&g, t), t <= k);
    }
}

/// The per-node flow against an independent max-flow (petgraph's Dinic) on
/// the network of docs/theory.md §3: source -> L_s (1, or unbounded for
/// the forced node v), L_s -> R_w for w in N⁻[s] (unbounded), R_w -> sink
/// (2). Its maximum flow is n + 2 m_v.
fn dinic_twice_m(g: &DiagGraph, v: usize) -> usize {
    use petgraph::graph::Graph;
    let n = g.node_count();
    let big = 4 * n + 4;
    let mut net = Graph::<(), usize>::new();
    let source = net.add_node(());
    let sink = net.add_node(());
    let left: Vec<_> = (0..n).map(|_| net.add_node(())).collect();
    let right: Vec<_> = (0..n).map(|_| net.add_node(())).collect();
    for s in 0..n {
        net.add_edge(source, left[s], if s == v { big } else { 1 });
        net.add_edge(left[s], right[s], big);
        net.add_edge(right[s], sink, 2);
    }
    for &(u, w) in g.edges() {
        // u tests w: u is in N⁻[w], so L_w -> R_u.
        net.add_edge(left[w as usize], right[u as usize], big);
    }
    let (flow, _) = petgraph::algo::dinics(&net, source, sink);
    flow - n
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn per_node_flow_matches_dinic(g in digraph(10)) {
        use persys_plan::kappa::flow::{local_minima, local_minimum};
        let mut least = usize::MAX;
        // Every node at once, some settled without a search (a flow built
        // directly when the node alone is a minimising set): the same
        // values and smallest sets as one search per node.
        let all = local_minima(&g);
        for v in g.node_ids() {
            let (twice, set) = local_minimum(&g, v).unwrap();
            let (all_twice, all_set) = &all[v.index()];
            prop_assert_eq!((*all_twice, &all_set[..]), (twice, &set[..]), "node {}", v.index());
            prop_assert_eq!(twice, dinic_twice_m(&g, v.index()), "node {}", v.index());
            prop_assert!(set.contains(&v));
            // The set attains the value: |S| + 2 |∂S| = 2 m_v.
            let boundary = persys_plan::kappa::witness::boundary(&g, &set);
            prop_assert_eq!(set.len() + 2 * boundary.len(), twice);
            least = least.min(twice);
        }
        prop_assert_eq!(least.div_ceil(2) - 1, kappa(&g).unwrap().kappa());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Local diagnosability against enumeration of every set containing
    /// the node; the least one is kappa; each witness attains its value.
    #[test]
    fn local_kappa_matches_enumeration(g in digraph(10)) {
        use persys_plan::kappa::local::{local_kappa_brute, local_kappas};
        let local = local_kappas(&g);
        for (v, l) in g.node_ids().zip(&local) {
            prop_assert_eq!(Some(l.kappa), local_kappa_brute(&g, v), "node {}", v.index());
            prop_assert!(l.witness.contains(&v));
            let inside = |x: u32| l.witness.iter().any(|w| w.index() == x as usize);
            let mut boundary = std::collections::BTreeSet::new();
            for &(a, b) in g.edges() {
                if inside(b) && !inside(a) {
                    boundary.insert(a);
                }
            }
            prop_assert_eq!(l.witness.len().div_ceil(2) + boundary.len() - 1, l.kappa);
        }
        if g.node_count() > 0 {
            let k = persys_plan::kappa::kappa(&g).unwrap().kappa();
            prop_assert_eq!(local.iter().map(|l| l.kappa).min(), Some(k));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// One lost edge lowers kappa by at most one (the shortcut behind
    /// `kappa --critical`'s instance-level figure).
    #[test]
    fn one_lost_edge_lowers_kappa_by_at_most_one(g in digraph(9)) {
        prop_assume!(g.edge_count() > 0);
        let k = persys_plan::kappa::kappa(&g).unwrap().kappa();
        for e in 0..g.edge_count() {
            let h = g.edge_subgraph(|i| i != e);
            let kh = persys_plan::kappa::kappa(&h).unwrap().kappa();
            prop_assert!(kh <= k && kh + 1 >= k, "edge {}: {} -> {}", e, k, kh);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The losses searched on the whole graph with their edges left out
    /// (the robust planner's check of every lost test, and kappa after
    /// each loss for `--critical`) agree with the definition on each
    /// smaller graph built explicitly; several losses
    /// share one scratch, so a mask left behind by one would show in the
    /// next.
    #[test]
    fn losses_searched_in_place_match_the_smaller_graphs(
        g in digraph(9),
        picks in proptest::collection::vec(proptest::collection::vec(any::<bool>(), 81), 1..5),
    ) {
        let t = kappa_brute(&g).unwrap().0;
        prop_assume!(t > 0);
        let losses: Vec<Vec<u32>> = picks
            .iter()
            .map(|bits| (0..g.edge_count() as u32).filter(|&e| bits[e as usize % bits.len()]).collect())
            .collect();
        let found = persys_plan::kappa::violated_after_losses(&g, t, &losses);
        let max = 3;
        let sets = persys_plan::kappa::violated_sets_after_losses(&g, t, &losses, max);
        let after = persys_plan::kappa::kappa_after_losses(&g, t, &losses);
        for (((lost, got), sets), after) in losses.iter().zip(found).zip(sets).zip(after) {
            let h = g.edge_subgraph(|e| !lost.contains(&(e as u32)));
            let brute = kappa_brute(&h).unwrap().0;
            let violated = brute < t;
            prop_assert_eq!(got, violated, "lost edges {:?}", lost);
            prop_assert_eq!(after, brute, "kappa after losing {:?}", lost);
            // The sets: one at least exactly when the loss breaks the
            // graph, each violated in the smaller graph by the definition
            // and holding the head of a lost edge.
            prop_assert_eq!(!sets.is_empty(), violated, "lost edges {:?}", lost);
            prop_assert!(sets.len() <= max);
            let heads: Vec<u32> = lost.iter().map(|&e| g.edges()[e as usize].1).collect();
            for s in &sets {
                let inside = |v: u32| s.iter().any(|x| x.index() == v as usize);
                let mut boundary: Vec<u32> = h
                    .edges()
                    .iter()
                    .filter(|&&(u, w)| inside(w) && !inside(u))
                    .map(|&(u, _)| u)
                    .collect();
                boundary.sort_unstable();
                boundary.dedup();
                prop_assert!(!s.is_empty());
                prop_assert!(s.len().div_ceil(2) + boundary.len() <= t, "set {:?} after {:?}", s, lost);
                prop_assert!(heads.iter().any(|&v| inside(v)), "set {:?} holds no head", s);
            }
        }
    }
}
