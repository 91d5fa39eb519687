//! The planner on the bundled specs and on a generated 60-test spec.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use persys_plan::limits::Limits;
use persys_plan::plan::{PlanSettings, PlanStatus, Planner};
use persys_plan::spec::Spec;
use persys_plan::unroll::unroll;

fn load(path: &str) -> (Spec, persys_plan::unroll::UnrolledGraph) {
    let spec = Spec::from_path(std::path::Path::new(path)).unwrap();
    let u = unroll(&spec, &Limits::default(), path).unwrap();
    (spec, u)
}

fn bundled(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan_bundled");
    group.sample_size(10);
    for (path, k) in [
        ("specs/apollo-obstacles.yaml", 2),
        ("specs/apollo-localization.yaml", 3),
    ] {
        let (spec, u) = load(path);
        group.bench_function(format!("{}_k{k}", spec.name()), |b| {
            b.iter(|| {
                let out = Planner::new(&spec, &u, &PlanSettings::new())
                    .unwrap()
                    .plan(k)
                    .unwrap();
                assert_eq!(out.status(), PlanStatus::Optimal);
            })
        });
    }
    let (spec, u) = load("specs/av-stack.yaml");
    group.bench_function("av_stack_pareto", |b| {
        b.iter(|| {
            Planner::new(&spec, &u, &PlanSettings::new())
                .unwrap()
                .pareto(&|_, _| {})
                .unwrap()
        })
    });
    group.finish();
}

fn generated(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan_generated");
    group.sample_size(10);
    let (spec, u) = common::unrolled(&common::planner_yaml_60());
    assert!(u.graph().node_count() >= 2000 && spec.tests().len() == 60);
    let out = Planner::new(&spec, &u, &PlanSettings::new())
        .unwrap()
        .plan(3)
        .unwrap();
    eprintln!(
        "gen60 K=3: {:?}, cost {:?}, {} rounds, {} cuts",
        out.status(),
        out.cost(),
        out.rounds(),
        out.cuts()
    );
    let pareto = Planner::new(&spec, &u, &PlanSettings::new())
        .unwrap()
        .pareto(&|_, _| {})
        .unwrap();
    for o in &pareto {
        eprintln!(
            "gen60 K={}: {} rounds, {} cuts",
            o.target(),
            o.rounds(),
            o.cuts()
        );
    }
    group.bench_function("gen60_2000_nodes_k3", |b| {
        b.iter(|| {
            Planner::new(&spec, &u, &PlanSettings::new())
                .unwrap()
                .plan(3)
                .unwrap()
        })
    });
    group.bench_function("gen60_2000_nodes_k1", |b| {
        b.iter(|| {
            Planner::new(&spec, &u, &PlanSettings::new())
                .unwrap()
                .plan(1)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bundled, generated);
criterion_main!(benches);
