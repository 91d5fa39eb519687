//! The unroller against a naive reference written from the rules in the
//! README: scan every tester execution to find the latest one at or before
//! each tested execution, step back by the lag.

use std::collections::BTreeSet;

use persys_plan::limits::Limits;
use persys_plan::spec::{Direction, Spec};
use persys_plan::unroll::unroll;
use proptest::prelude::*;

fn yaml(rates: &[(u8, u8)], steps: u8, tests: &[(usize, usize, bool, u8)]) -> String {
    let mut s = format!("name: r\nwindow: {{ steps: {steps} }}\nmodules:\n");
    let hz = [5.0, 10.0, 20.0, 30.0];
    for (i, &(r, ph)) in rates.iter().enumerate() {
        let rate: f64 = hz[r as usize % 4];
        let phase = (ph as f64 / 4.0) / rate; // 0, 1/4, 1/2, 3/4 of a period
        s += &format!("  - {{ name: m{i}, rate_hz: {rate}, phase_s: {phase} }}\n");
    }
    s += "tests:\n";
    for (k, &(a, b, sym, lag)) in tests.iter().enumerate() {
        let (a, b) = (a % rates.len(), b % rates.len());
        let lag = if a == b { lag.max(1) } else { lag };
        let dir = if sym {
            format!("between: [m{a}, m{b}]")
        } else {
            format!("tester: m{a}, tested: m{b}")
        };
        s += &format!("  - {{ name: t{k}, {dir}, lag: {lag} }}\n");
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn unroll_matches_the_naive_rules(
        rates in proptest::collection::vec((0u8..4, 0u8..4), 1..5),
        steps in 1u8..4,
        tests in proptest::collection::vec((0usize..5, 0usize..5, any::<bool>(), 0u8..3), 0..8),
    ) {
        let text = yaml(&rates, steps, &tests);
        let spec = Spec::from_yaml_str(&text, "r.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "r.yaml").unwrap();
        let g = u.graph();
        // Executions per module, with times, straight from the node table.
        let mut execs: Vec<Vec<(u32, f64)>> = vec![Vec::new(); spec.modules().len()];
        for (i, n) in u.nodes().iter().enumerate() {
            execs[n.module.index()].push((i as u32, n.time_s.unwrap()));
        }
        // The window: steps periods of the slowest module; count check.
        let slowest = spec.modules().iter().filter_map(|m| m.rate_hz()).fold(f64::INFINITY, f64::min);
        let w = steps as f64 / slowest;
        for (m, e) in spec.modules().iter().zip(&execs) {
            let r = m.rate_hz().unwrap();
            let expected = (0..).take_while(|k| m.phase_s() + *k as f64 / r < w - 1e-9).count();
            prop_assert_eq!(e.len(), expected, "{}", text);
        }
        let mut want: BTreeSet<(u32, u32)> = BTreeSet::new();
        for t in spec.tests() {
            let (p, q, sym) = match t.direction() {
                Direction::OneWay { tester, tested } => (tester, tested, false),
                Direction::Symmetric { a, b } => (a, b, true),
            };
            for &(v, tv) in &execs[q.index()] {
                let latest = execs[p.index()].iter().rposition(|&(_, tu)| tu <= tv + 1e-9);
                let Some(i) = latest else { continue };
                let Some(i) = i.checked_sub(t.lag() as usize) else { continue };
                let u_node = execs[p.index()][i].0;
                if u_node != v {
                    want.insert((u_node, v));
                    if sym {
                        want.insert((v, u_node));
                    }
                }
            }
        }
        let got: BTreeSet<(u32, u32)> = g.edges().iter().copied().collect();
        prop_assert_eq!(got, want, "{}", text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// A design's loss edges against the definition: the design's graph is
    /// `design_graph`, and its graph less the edges a test's loss removes
    /// has exactly the edges of the design without that test (by name,
    /// since the smaller graph numbers its edges anew); a test not selected
    /// removes none.
    #[test]
    fn design_losses_match_the_smaller_designs(
        rates in proptest::collection::vec((0u8..4, 0u8..4), 1..5),
        steps in 1u8..4,
        tests in proptest::collection::vec((0usize..5, 0usize..5, any::<bool>(), 0u8..3), 0..8),
        bits in proptest::collection::vec(any::<bool>(), 8),
        dup in 0usize..8,
    ) {
        // A repeated test (the same pairs twice) gives edges of two tests.
        let mut tests = tests;
        if let Some(&t) = tests.get(dup) {
            tests.push(t);
        }
        let text = yaml(&rates, steps, &tests);
        let spec = Spec::from_yaml_str(&text, "r.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "r.yaml").unwrap();
        let t = spec.tests().len();
        let sel: Vec<bool> = (0..t).map(|k| bits[k % bits.len()]).collect();
        let (design, removed) = u.design_losses(&sel);
        let named = |g: &persys_plan::graph::DiagGraph, keep: &dyn Fn(usize) -> bool| -> BTreeSet<(String, String)> {
            g.edges()
                .iter()
                .enumerate()
                .filter(|&(e, _)| keep(e))
                .map(|(_, &(a, b))| (g.names()[a as usize].to_string(), g.names()[b as usize].to_string()))
                .collect()
        };
        let full = u.design_graph(&sel);
        prop_assert_eq!(named(&design, &|_| true), named(&full, &|_| true));
        prop_assert_eq!(design.edge_count(), full.edge_count());
        prop_assert_eq!(removed.len(), t);
        for k in 0..t {
            let mut without = sel.clone();
            without[k] = false;
            let want = named(&u.design_graph(&without), &|_| true);
            let got = named(&design, &|e| !removed[k].contains(&(e as u32)));
            prop_assert_eq!(got, want, "test {}\n{}", k, text);
            if !sel[k] {
                prop_assert!(removed[k].is_empty());
            }
        }
    }
}
