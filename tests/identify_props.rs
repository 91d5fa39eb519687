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
        let id = identify(&g, &s, t, &IdentifySettings::default()).unwrap();
        let status = match want.len() { 0 => IdentStatus::ExceedsBound, 1 => IdentStatus::Identified, _ => IdentStatus::Ambiguous };
        prop_assert_eq!(id.status, status);
        if status == IdentStatus::Ambiguous {
            // The agreed nodes are in every minimum set.
            for v in &id.faulty {
                prop_assert!(want.iter().all(|s| s.contains(v)));
            }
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
        prop_assert_eq!(&id.faulty, &f);
        prop_assert_eq!(id.detected, s.bits().iter().any(|&b| b));
        let m = identify_matching(&g, &s, k);
        prop_assert_eq!(m.as_ref(), Some(&f), "matching identifier");
        let brute = minimum_sets_brute(&g, &s, k).unwrap();
        prop_assert_eq!(brute, vec![f]);
    }
}

/// The source paper's experiment at small scale: 20 random 5-diagnosable
/// graphs with 15 nodes, 0..10 faults: every fault set of at most 5 nodes is
/// identified exactly, whatever the faulty testers say.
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
            let settings = SimSettings {
                min_faults: 0,
                max_faults: 10,
                trials: 25,
                seed,
                adversary,
                bound: 10,
                identify: IdentifySettings::default(),
            };
            let r = simulate(&g, &settings, None, &|_| {}).unwrap();
            for row in &r.rows {
                if row.faults <= 5 {
                    assert_eq!(
                        row.exact, row.trials,
                        "seed {seed} {adversary:?} faults {}",
                        row.faults
                    );
                }
                assert_eq!(
                    row.exact + row.wrong + row.ambiguous + row.exceeds_bound,
                    row.trials
                );
                if row.faults > 0 {
                    // Pass-only liars can hide faults only behind each other.
                    assert!(row.detected > 0 || adversary == Adversary::Pass);
                }
            }
        }
    }
}

#[test]
fn worst_adversary_defeats_identification_beyond_kappa() {
    use persys_plan::simulate::{find_partner, mimic_syndrome};
    // In a directed ring (kappa 1) two consecutive faulty units can hide
    // the second one behind the first.
    let g = crate::common::ring(6);
    let f = vec![g.node(1).unwrap(), g.node(2).unwrap()];
    let p = find_partner(&g, &f).expect("partner");
    assert!(g.indistinguishable(&f, &p) && p.len() <= 2 && p != f);
    let s = mimic_syndrome(&g, &f, &p);
    assert!(persys_plan::identify::is_consistent(&g, &s, &f));
    assert!(persys_plan::identify::is_consistent(&g, &s, &p));
    let id = identify(&g, &s, 2, &IdentifySettings::default()).unwrap();
    assert_ne!(id.faulty, f);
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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn worst_adversary_partners_are_indistinguishable(g in digraph(10), seed in any::<u64>()) {
        use persys_plan::simulate::{find_partner, mimic_syndrome};
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let k = kappa(&g).unwrap().kappa();
        let f: Vec<NodeId> = g.node_ids().filter(|_| rng.random_bool(0.4)).collect();
        if let Some(p) = find_partner(&g, &f) {
            prop_assert!(p != f && p.len() <= f.len());
            prop_assert!(g.indistinguishable(&f, &p));
            let s = mimic_syndrome(&g, &f, &p);
            prop_assert!(persys_plan::identify::is_consistent(&g, &s, &f));
            prop_assert!(persys_plan::identify::is_consistent(&g, &s, &p));
            // Only possible beyond kappa.
            prop_assert!(f.len() > k);
        }
    }
}
