//! Identification: both engines against brute force over all fault sets,
//! and exact identification up to kappa faults for every adversary.

use persys_plan::graph::{DiagGraph, NodeId};
use persys_plan::identify::brute::minimum_sets_brute;
use persys_plan::identify::matching::identify_matching;
use persys_plan::identify::search::minimum_sets;
use persys_plan::identify::{identify, syndrome_of, IdentStatus, IdentifySettings, Syndrome};
use persys_plan::kappa::kappa;
use proptest::prelude::*;

use crate::common::graph;

fn digraph(max_n: usize) -> impl Strategy<Value = DiagGraph> {
    (2..=max_n, 0.2f64..0.95).prop_flat_map(|(n, p)| {
        proptest::collection::vec(proptest::bool::weighted(p), n * n).prop_map(move |bits| {
            graph(
                n,
                (0..n * n)
                    .filter(|&i| bits[i] && i / n != i % n)
                    .map(|i| ((i / n) as u32, (i % n) as u32)),
            )
        })
    })
}

fn many() -> IdentifySettings {
    IdentifySettings {
        max_candidates: 100_000,
        ..IdentifySettings::default()
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, max_global_rejects: 20_000, ..ProptestConfig::default() })]

    #[test]
    fn search_finds_exactly_the_minimum_sets(g in digraph(10), seed in any::<u64>(), t in 0usize..6) {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        // Half the cases: a random syndrome; half: one produced by a random
        // fault set with random lies, so consistent sets exist.
        let s = if seed % 2 == 0 {
            Syndrome::new(&g, (0..g.edge_count()).map(|_| rng.random_bool(0.3)).collect()).unwrap()
        } else {
            let f: Vec<NodeId> = g.node_ids().filter(|_| rng.random_bool(0.25)).collect();
            syndrome_of(&g, &f, |_, _, _| rng.random_bool(0.5))
        };
        let want = minimum_sets_brute(&g, &s, t).unwrap();
        let got = minimum_sets(&g, &s, t, &many()).unwrap();
        let mut sets = got.sets.clone();
        sets.sort();
        prop_assert_eq!(&sets, &want);
        // Sound statuses are checked against brute force below; here only
        // that no status is claimed without a consistent set behind it.
        let id = identify(&g, &s, t, &IdentifySettings::default()).unwrap();
        prop_assert_eq!(id.status == IdentStatus::ExceedsBound, want.is_empty());
        for v in id.faulty() {
            prop_assert!(want.iter().all(|s| s.contains(v)));
        }
        // The matching identifier, when it answers, gives a consistent set
        // of size <= t, which with a unique minimum of size <= kappa is it.
        if let Some(f) = identify_matching(&g, &s, t) {
            prop_assert!(persys_plan::identify::is_consistent(&g, &s, &f));
            prop_assert!(f.len() <= t);
        }
    }

    #[test]
    fn up_to_kappa_faults_are_identified_exactly(g in digraph(11), seed in any::<u64>(), adversary in 0u8..3) {
        use rand::{Rng, SeedableRng, seq::SliceRandom};
        let k = kappa(&g).unwrap().kappa();
        prop_assume!(k >= 1);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let f_count = rng.random_range(0..=k);
        let mut nodes: Vec<u32> = (0..g.node_count() as u32).collect();
        nodes.shuffle(&mut rng);
        let mut f: Vec<NodeId> = nodes[..f_count].iter().filter_map(|&v| g.node(v as usize)).collect();
        f.sort();
        let s = syndrome_of(&g, &f, |_, _, _| match adversary {
            0 => rng.random_bool(0.5),
            1 => false,
            _ => true,
        });
        let id = identify(&g, &s, k, &IdentifySettings::default()).unwrap();
        prop_assert_eq!(id.status, IdentStatus::Identified);
        prop_assert_eq!(&id.faulty(), &f);
        prop_assert_eq!(id.detected, s.bits().iter().any(|&b| b));
        let m = identify_matching(&g, &s, k);
        prop_assert_eq!(m.as_ref(), Some(&f), "matching identifier");
        let brute = minimum_sets_brute(&g, &s, k).unwrap();
        prop_assert_eq!(brute, vec![f]);
    }
}

/// The source paper's experiment at small scale: 20 random 5-diagnosable
/// graphs with 15 nodes. With `T = kappa = 5`, every fault set of at most 5
/// nodes is identified exactly, whatever the faulty testers say; with
/// `T = 10`, nothing up to 10 faults is ever identified wrongly.
#[test]
fn paper_experiment_small_scale() {
    use persys_plan::simulate::{simulate, Adversary, SimSettings};
    for seed in 0..20u64 {
        let g = persys_plan::gen::random_with_kappa(15, 5, seed).unwrap();
        assert_eq!(kappa(&g).unwrap().kappa(), 5);
        for adversary in [
            Adversary::Random,
            Adversary::Pass,
            Adversary::Fail,
            Adversary::Worst,
        ] {
            let at_kappa = SimSettings::sampled((0, 5), 25, seed, adversary, 5);
            for row in &simulate(&g, &at_kappa, &|_| {}).rows {
                assert_eq!(row.exact, row.trials, "seed {seed} {adversary:?} {row:?}");
                assert_eq!(row.partner_found, 0, "no partner within kappa");
            }
            let wide = SimSettings::sampled((0, 10), 25, seed, adversary, 10);
            for row in &simulate(&g, &wide, &|_| {}).rows {
                assert_eq!(row.wrong, 0, "seed {seed} {adversary:?} {row:?}");
                assert_eq!(row.exceeds_bound, 0, "the truth is within the bound");
                assert_eq!(row.exact + row.ambiguous + row.search_limit, row.trials);
                if row.faults > 0 {
                    // Pass-only liars can hide faults only behind each other.
                    assert!(row.detected > 0 || adversary == Adversary::Pass);
                }
                if adversary == Adversary::Worst {
                    // A partner exists exactly when the monitor cannot decide.
                    assert_eq!(row.partner_found, row.ambiguous, "{row:?}");
                }
            }
        }
    }
}

#[test]
fn worst_adversary_defeats_identification_beyond_kappa() {
    use persys_plan::simulate::{exact_partner, mimic_syndrome};
    // In a directed ring (kappa 1) two consecutive faulty units can hide
    // the second one behind the first.
    let g = crate::common::ring(6);
    let f = vec![g.node(1).unwrap(), g.node(2).unwrap()];
    let p = exact_partner(&g, &f, None, 2, &IdentifySettings::default())
        .unwrap()
        .expect("partner");
    assert!(g.indistinguishable(&f, &p) && p.len() <= 2 && p != f);
    let s = mimic_syndrome(&g, &f, &p);
    assert!(persys_plan::identify::is_consistent(&g, &s, &f));
    assert!(persys_plan::identify::is_consistent(&g, &s, &p));
    // With T = kappa = 1 the bound is violated and the monitor may be wrong
    // or flag it; with T = 2 it must decline to decide.
    let id = identify(&g, &s, 2, &IdentifySettings::default()).unwrap();
    assert_eq!(id.status, IdentStatus::Ambiguous);
    assert!(id.faulty().iter().all(|v| f.contains(v) && p.contains(v)));
}

#[test]
fn generated_graphs_have_the_requested_kappa() {
    for (n, k) in [(7, 3), (11, 2), (15, 5), (40, 6)] {
        for seed in 0..3 {
            let g = persys_plan::gen::random_with_kappa(n, k, seed).unwrap();
            assert_eq!(kappa(&g).unwrap().kappa(), k, "n={n} k={k} seed={seed}");
        }
    }
    assert!(persys_plan::gen::random_with_kappa(6, 3, 0).is_err());
}

/// A random syndrome for `g`: half the time one produced by a random fault
/// set with random lies (so consistent sets exist), half the time random
/// bits; each outcome missing with probability `missing`.
fn random_syndrome(g: &DiagGraph, seed: u64, missing: f64) -> Syndrome {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut s = if seed.is_multiple_of(2) {
        Syndrome::new(
            g,
            (0..g.edge_count()).map(|_| rng.random_bool(0.3)).collect(),
        )
        .unwrap()
    } else {
        let f: Vec<NodeId> = g.node_ids().filter(|_| rng.random_bool(0.3)).collect();
        syndrome_of(g, &f, |_, _, _| rng.random_bool(0.5))
    };
    if missing > 0.0 {
        let drop: Vec<bool> = (0..g.edge_count())
            .map(|_| rng.random_bool(missing))
            .collect();
        s.drop_where(|e| drop[e]);
    }
    s
}

/// Whether `a` and `b` are told apart by a test that ran and whose tester
/// is in neither (brute force, straight from the definition).
fn separated(g: &DiagGraph, dropped: &[bool], a: &[NodeId], b: &[NodeId]) -> bool {
    g.edges().iter().enumerate().any(|(e, &(u, w))| {
        let has = |set: &[NodeId], x: u32| set.iter().any(|v| v.index() == x as usize);
        !dropped[e] && !has(a, u) && !has(b, u) && (has(a, w) != has(b, w))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// The sound statuses, `certainly_faulty` and `undetermined` equal the
    /// enumeration of every consistent set of size at most T, with and
    /// without missing outcomes.
    #[test]
    fn sound_identification_matches_brute_force(g in digraph(9), seed in any::<u64>(), t in 0usize..8, missing in prop_oneof![Just(0.0), 0.05f64..0.5]) {
        use persys_plan::identify::brute::{minimum_sets_brute, verdict_brute};
        let s = random_syndrome(&g, seed, missing);
        let (certain, undetermined, count) = verdict_brute(&g, &s, t).unwrap();
        let id = identify(&g, &s, t, &many()).unwrap();
        let want = match count {
            0 => IdentStatus::ExceedsBound,
            1 => IdentStatus::Identified,
            _ => IdentStatus::Ambiguous,
        };
        prop_assert_eq!(id.status, want);
        prop_assert_eq!(&id.undetermined, &undetermined);
        if count > 0 {
            prop_assert_eq!(&id.certainly_faulty, &certain);
            prop_assert_eq!(&id.faulty(), &certain);
        } else {
            prop_assert!(id.faulty().is_empty() && id.certainly_faulty.is_empty());
        }
        let mut cands = id.candidates.clone();
        cands.sort();
        prop_assert_eq!(cands, minimum_sets_brute(&g, &s, t).unwrap());
        prop_assert_eq!(id.missing, s.missing_count());
        // Telling the identifier the graph's kappa only skips work.
        let k = kappa(&g).unwrap().kappa();
        let told = identify(&g, &s, t, &IdentifySettings { kappa: Some(k), ..many() }).unwrap();
        prop_assert_eq!(told.status, id.status);
        prop_assert_eq!(&told.faulty(), &id.faulty());
        prop_assert_eq!(&told.undetermined, &id.undetermined);
        let mut told_cands = told.candidates.clone();
        told_cands.sort();
        prop_assert_eq!(told_cands, minimum_sets_brute(&g, &s, t).unwrap());
        prop_assert_eq!(told.candidates_truncated, id.candidates_truncated);
    }

    /// The exact worst-case partner exists iff brute force over every set
    /// of size at most T finds one, and what it returns is one.
    #[test]
    fn exact_partner_matches_brute_force(g in digraph(9), seed in any::<u64>(), t in 0usize..7, missing in prop_oneof![Just(0.0), 0.05f64..0.4]) {
        use persys_plan::simulate::exact_partner;
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let f: Vec<NodeId> = g.node_ids().filter(|_| rng.random_bool(0.35)).collect();
        let dropped: Vec<bool> = (0..g.edge_count()).map(|_| missing > 0.0 && rng.random_bool(missing)).collect();
        let n = g.node_count();
        let exists = (0u32..1 << n).any(|mask| {
            let p: Vec<NodeId> = (0..n as u32).filter(|&i| mask & (1 << i) != 0).filter_map(|i| g.node(i as usize)).collect();
            p.len() <= t && p != f && !separated(&g, &dropped, &f, &p)
        });
        let got = exact_partner(&g, &f, Some(&dropped), t, &many()).unwrap();
        prop_assert_eq!(got.is_some(), exists);
        let k = kappa(&g).unwrap().kappa();
        let told = exact_partner(&g, &f, Some(&dropped), t, &IdentifySettings { kappa: Some(k), ..many() }).unwrap();
        prop_assert_eq!(told.is_some(), exists);
        if let Some(p) = got {
            prop_assert!(p.len() <= t && p != f && !separated(&g, &dropped, &f, &p));
        }
    }

    /// Soundness: with the true fault count at most T, no adversary, with
    /// or without missing outcomes, ever gets a wrong identification; with
    /// the worst case, `exact + ambiguous = trials` and every ambiguous
    /// trial had a partner.
    #[test]
    fn never_wrong_within_the_bound(g in digraph(9), seed in any::<u64>(), t in 0usize..6, adversary in 0u8..4, missing in prop_oneof![Just(0.0), 0.05f64..0.3]) {
        use persys_plan::simulate::{simulate, Adversary, SimSettings};
        let adversary = [Adversary::Random, Adversary::Pass, Adversary::Fail, Adversary::Worst][adversary as usize];
        let mut st = SimSettings::sampled((0, t.min(g.node_count())), 8, seed, adversary, t);
        st.missing = missing;
        for row in simulate(&g, &st, &|_| {}).rows {
            prop_assert_eq!(row.wrong, 0, "{:?}", row);
            prop_assert_eq!(row.exceeds_bound, 0, "{:?}", row);
            prop_assert_eq!(row.exact + row.ambiguous + row.search_limit, row.trials);
            if adversary == Adversary::Worst {
                prop_assert_eq!(row.partner_found, row.ambiguous, "{:?}", row);
            }
        }
    }

    /// `--all-fault-sets` with the worst case: per size, the partner count
    /// equals brute force over every pair of sets, and every set is seen.
    #[test]
    fn exhaustive_worst_case_counts_match_brute_force(g in digraph(7), seed in any::<u64>(), t in 1usize..4) {
        use persys_plan::simulate::{simulate, Adversary, SimSettings};
        let n = g.node_count();
        let mut st = SimSettings::sampled((0, (t + 1).min(n)), 1, seed, Adversary::Worst, t);
        st.exhaustive = true;
        let none = vec![false; g.edge_count()];
        let sets: Vec<Vec<NodeId>> = (0u32..1 << n)
            .map(|mask| (0..n as u32).filter(|&i| mask & (1 << i) != 0).filter_map(|i| g.node(i as usize)).collect())
            .collect();
        for row in simulate(&g, &st, &|_| {}).rows {
            let of_size: Vec<&Vec<NodeId>> = sets.iter().filter(|f| f.len() == row.faults).collect();
            prop_assert_eq!(row.trials, of_size.len());
            let with_partner = of_size
                .iter()
                .filter(|f| sets.iter().any(|p| p.len() <= t && p != **f && !separated(&g, &none, f, p)))
                .count();
            prop_assert_eq!(row.partner_found, with_partner, "{:?}", row);
            if row.faults <= t {
                prop_assert_eq!(row.wrong, 0);
                prop_assert_eq!(row.ambiguous, with_partner);
                prop_assert_eq!(row.exact, row.trials - with_partner);
            } else {
                // Beyond the bound: a set with no partner is flagged.
                prop_assert_eq!(row.exceeds_bound, row.trials - with_partner);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// `syndrome_of` touches only the fault set's edges; it must give the
    /// PMC syndrome of a plain scan over every edge, and call the faulty
    /// testers' report in the scan's order (the simulator's random
    /// syndromes depend on that order).
    #[test]
    fn syndromes_match_a_scan_over_every_edge(g in digraph(12), mask in any::<u32>()) {
        let faulty: Vec<NodeId> = g.node_ids().filter(|v| mask & (1 << (v.index() % 32)) != 0).collect();
        let inside = |v: u32| faulty.iter().any(|x| x.index() == v as usize);
        let mut calls = Vec::new();
        let s = syndrome_of(&g, &faulty, |u, w, truth| {
            calls.push((u, w));
            (u + w) % 3 == 0 || truth
        });
        let mut want_calls = Vec::new();
        for (e, &(u, w)) in g.edges().iter().enumerate() {
            let truth = inside(w);
            let want = if inside(u) {
                want_calls.push((u, w));
                (u + w) % 3 == 0 || truth
            } else {
                truth
            };
            prop_assert_eq!(s.bits()[e], want, "edge {}", e);
        }
        prop_assert_eq!(calls, want_calls);
    }
}

/// `identify` with kappa known, `T <= kappa` and every outcome present, as
/// a monitor calls it: on graphs of at most 64 nodes it runs over bit sets.
/// Small graphs against brute force (at most one consistent set of size at
/// most `T`, and it is the answer); every size up to 64 against the general
/// search (kappa not given), on syndromes of up to kappa + 2 faults.
fn told(k: usize) -> IdentifySettings {
    IdentifySettings {
        kappa: Some(k),
        ..IdentifySettings::default()
    }
}

fn fault_syndrome(
    g: &DiagGraph,
    rng: &mut rand_chacha::ChaCha8Rng,
    faults: usize,
    lies: u8,
) -> Syndrome {
    use rand::{seq::SliceRandom, Rng};
    let mut nodes: Vec<u32> = (0..g.node_count() as u32).collect();
    nodes.shuffle(rng);
    let mut f: Vec<NodeId> = nodes[..faults.min(nodes.len())]
        .iter()
        .filter_map(|&v| g.node(v as usize))
        .collect();
    f.sort();
    syndrome_of(g, &f, |_, _, _| match lies {
        0 => rng.random_bool(0.5),
        1 => false,
        _ => true,
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn known_kappa_on_small_graphs_matches_brute_force(g in digraph(12), seed in any::<u64>(), lies in 0u8..4) {
        use rand::{Rng, SeedableRng};
        let k = kappa(&g).unwrap().kappa();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let s = if lies == 3 {
            Syndrome::new(&g, (0..g.edge_count()).map(|_| rng.random_bool(0.3)).collect()).unwrap()
        } else {
            let faults = rng.random_range(0..=k + 2);
            fault_syndrome(&g, &mut rng, faults, lies)
        };
        for t in 0..=k {
            let want = minimum_sets_brute(&g, &s, t).unwrap();
            prop_assert!(want.len() <= 1, "{} sets at T = {t} <= kappa = {k}", want.len());
            let id = identify(&g, &s, t, &told(k)).unwrap();
            match want.first() {
                Some(f) => {
                    prop_assert_eq!(id.status, IdentStatus::Identified);
                    prop_assert_eq!(&id.faulty(), f);
                    prop_assert_eq!(&id.candidates, &want);
                }
                None => prop_assert_eq!(id.status, IdentStatus::ExceedsBound),
            }
            prop_assert_eq!(id.detected, s.bits().iter().any(|&b| b));
            prop_assert_eq!(id.bound, t);
        }
    }

    #[test]
    fn known_kappa_matches_the_general_search_up_to_64_nodes(n in 13usize..=64, k in 1usize..=5, seed in any::<u64>(), lies in 0u8..3, extra in 0usize..3) {
        use rand::{Rng, SeedableRng};
        let n = n.max(2 * k + 1);
        let g = persys_plan::gen::random_with_kappa(n, k, seed).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
        let faults = rng.random_range(0..=k + extra);
        let s = fault_syndrome(&g, &mut rng, faults, lies);
        for t in [k.saturating_sub(1), k] {
            let fast = identify(&g, &s, t, &told(k)).unwrap();
            let general = identify(&g, &s, t, &IdentifySettings::default()).unwrap();
            prop_assert_eq!(fast.status, general.status);
            prop_assert_eq!(&fast.faulty(), &general.faulty());
            prop_assert_eq!(&fast.candidates, &general.candidates);
            prop_assert_eq!(fast.detected, general.detected);
        }
    }
}

#[test]
fn known_kappa_at_64_nodes_and_beyond_identifies_the_faults() {
    use rand::SeedableRng;
    // 64 nodes: every bit of the word is a node; 65: the general search.
    for n in [64, 65] {
        let g = persys_plan::gen::random_with_kappa(n, 4, 3).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for faults in 0..=4 {
            let s = fault_syndrome(&g, &mut rng, faults, (faults % 3) as u8);
            let id = identify(&g, &s, 4, &told(4)).unwrap();
            assert_eq!(
                id.status,
                IdentStatus::Identified,
                "{n} nodes, {faults} faults"
            );
            assert_eq!(id.faulty().len(), faults);
        }
    }
}
