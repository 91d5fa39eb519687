//! Identification time: the paper's setting (random 5-diagnosable graphs,
//! 5 faults) for 11..25 nodes, both engines, and a 10,000-node unrolled
//! graph against one pass over every edge outcome. The sound identifier
//! runs at T = kappa and at T = kappa + 1 and kappa + 2 in the same run
//! (beyond kappa it must also rule out larger explanations).

use persys_plan_benches as common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use persys_plan::graph::{DiagGraph, NodeId};
use persys_plan::identify::matching::identify_matching;
use persys_plan::identify::{identify, syndrome_of, IdentifySettings, Syndrome};
use rand::seq::index::sample;
use rand::{Rng, SeedableRng};
use std::hint::black_box;

fn syndromes(
    g: &DiagGraph,
    faults: usize,
    count: usize,
    seed: u64,
) -> Vec<(Vec<NodeId>, Syndrome)> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let mut f: Vec<NodeId> = sample(&mut rng, g.node_count(), faults)
                .into_iter()
                .filter_map(|i| g.node(i))
                .collect();
            f.sort();
            let s = syndrome_of(g, &f, |_, _, _| rng.random_bool(0.5));
            (f, s)
        })
        .collect()
}

fn paper_curve(c: &mut Criterion) {
    let mut group = c.benchmark_group("identify_kappa5_5faults");
    let settings = IdentifySettings::default();
    for n in [11usize, 15, 20, 25] {
        let g = persys_plan::gen::random_with_kappa(n, 5, 11).unwrap();
        let cases = syndromes(&g, 5, 64, 5);
        for (f, s) in &cases {
            assert_eq!(&identify(&g, s, 5, &settings).unwrap().faulty(), f);
        }
        let told = IdentifySettings {
            kappa: Some(5),
            ..settings
        };
        for (label, t, st) in [
            ("search_T=kappa_known", 5, &told),
            ("search_T=kappa", 5, &settings),
            ("search_T=kappa+1", 6, &settings),
            ("search_T=kappa+2", 7, &settings),
        ] {
            let mut i = 0;
            group.bench_with_input(BenchmarkId::new(label, n), &g, |b, g| {
                b.iter(|| {
                    i = (i + 1) % cases.len();
                    identify(black_box(g), &cases[i].1, t, st).unwrap()
                })
            });
        }
        let mut j = 0;
        group.bench_with_input(BenchmarkId::new("matching", n), &g, |b, g| {
            b.iter(|| {
                j = (j + 1) % cases.len();
                identify_matching(black_box(g), &cases[j].1, 5).unwrap()
            })
        });
    }
    group.finish();
}

fn large(c: &mut Criterion) {
    let mut group = c.benchmark_group("identify_10k_nodes");
    // 20 modules, 4 symmetric neighbours, two temporal self-tests, 500
    // steps: 10,000 nodes.
    let (_, u) = common::unrolled(&common::stack_yaml(20, 4, 500));
    let g = u.graph();
    assert_eq!(g.node_count(), 10_000);
    let k = persys_plan::kappa::kappa(g).unwrap().kappa();
    let cases = syndromes(g, k, 32, 9);
    let settings = IdentifySettings::default();
    for (f, s) in &cases {
        assert_eq!(&identify(g, s, k, &settings).unwrap().faulty(), f);
    }
    let told = IdentifySettings {
        kappa: Some(k),
        ..settings
    };
    for (label, t, st) in [
        ("search_T=kappa_known", k, &told),
        ("search_T=kappa", k, &settings),
        ("search_T=kappa+1", k + 1, &settings),
        ("search_T=kappa+2", k + 2, &settings),
    ] {
        let mut i = 0;
        group.bench_function(format!("{label}_{k}_faults"), |b| {
            b.iter(|| {
                i = (i + 1) % cases.len();
                identify(black_box(g), &cases[i].1, t, st).unwrap()
            })
        });
    }
    // The floor: one pass reading every edge outcome (collecting the failed
    // tests, which any identifier must look at).
    let mut j = 0;
    group.bench_function("one_pass_over_outcomes", |b| {
        b.iter(|| {
            j = (j + 1) % cases.len();
            let s = &cases[j].1;
            let failed: Vec<(u32, u32)> = g
                .edges()
                .iter()
                .zip(s.bits())
                .filter(|(_, &x)| x)
                .map(|(&e, _)| e)
                .collect();
            black_box(failed)
        })
    });
    group.finish();
}

criterion_group!(benches, paper_curve, large);
criterion_main!(benches);
