//! The planner on the bundled specs, on generated specs up to full-stack
//! scale, and robust plans beside plain ones.

use persys_plan_benches as common;

use criterion::{criterion_group, criterion_main, Criterion};
use persys_plan::limits::Limits;
use persys_plan::plan::{PlanSettings, PlanStatus, Planner};
use persys_plan::spec::Spec;
use persys_plan::unroll::unroll;

fn load(path: &str) -> (Spec, persys_plan::unroll::UnrolledGraph) {
    let spec = Spec::from_path(&common::repo_file(path)).unwrap();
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
                .pareto(&persys_plan::progress::no_progress)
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
        .pareto(&persys_plan::progress::no_progress)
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

/// Prints a plan's time split: the planner's time outside the MILP and
/// the LP beside the MILP's own time in the same run.
fn split(label: &str, out: &persys_plan::plan::PlanOutcome) {
    let t = out.timing();
    let other = t.total_s - t.milp_s - t.lp_s - t.kappa_s;
    eprintln!(
        "{label}: total {:.3} s = MILP {:.3} + LP {:.3} + kappa checks {:.3} + other {:.3}; total / MILP = {:.2}x ({} rounds, {} cuts)",
        t.total_s,
        t.milp_s,
        t.lp_s,
        t.kappa_s,
        other.max(0.0),
        t.total_s / t.milp_s.max(1e-9),
        out.rounds(),
        out.cuts()
    );
}

/// Full-stack scale: generated specs (persys-plan's own seeded generator,
/// rates 5 to 100 Hz, half comparisons, three tenths input checks, one
/// fifth temporal tests, costs 0.5 to 5) with 100 modules / 1500 tests and
/// 300 modules / 5000 tests over 10 steps.
fn full_stack(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan_full_stack");
    group.sample_size(10);
    for (modules, tests, targets) in [
        (100usize, 1500usize, &[3usize, 5][..]),
        (300, 5000, &[5][..]),
    ] {
        let yaml = persys_plan::gen::full_stack_yaml(modules, tests, 10, 1);
        let (spec, u) = common::unrolled(&yaml);
        eprintln!(
            "full stack {modules} modules, {tests} tests: {} executions, {} candidate edges",
            u.graph().node_count(),
            u.graph().edge_count()
        );
        for &k in targets {
            let out = Planner::new(&spec, &u, &PlanSettings::new())
                .unwrap()
                .plan(k)
                .unwrap();
            assert_eq!(out.status(), PlanStatus::Optimal);
            split(&format!("{modules}m/{tests}t K={k}"), &out);
            group.bench_function(format!("{modules}m_{tests}t_k{k}"), |b| {
                b.iter(|| {
                    Planner::new(&spec, &u, &PlanSettings::new())
                        .unwrap()
                        .plan(k)
                        .unwrap()
                })
            });
        }
        if modules == 100 {
            let rows = Planner::new(&spec, &u, &PlanSettings::new())
                .unwrap()
                .pareto(&persys_plan::progress::no_progress)
                .unwrap();
            let milp: f64 = rows.iter().map(|r| r.timing().milp_s).sum();
            let total: f64 = rows.iter().map(|r| r.timing().total_s).sum();
            eprintln!(
                "{modules}m/{tests}t Pareto: {} targets, planner time {total:.3} s of which MILP {milp:.3} s (two chains on two threads)",
                rows.len()
            );
            group.bench_function(format!("{modules}m_{tests}t_pareto"), |b| {
                b.iter(|| {
                    Planner::new(&spec, &u, &PlanSettings::new())
                        .unwrap()
                        .pareto(&persys_plan::progress::no_progress)
                        .unwrap()
                })
            });
        }
    }
    group.finish();
}

/// Robust plans beside the plain plan on the same spec (the ratio the
/// review questions are judged by): the generated 40-module, 400-test spec
/// at kappa 2 and the 100-module, 1500-test one at kappa 5, start-up
/// window (`gen spec ... --seed 1`, then `--target-kappa K --robust
/// --alignment start`).
fn robust(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan_robust");
    group.sample_size(10);
    for (modules, tests, k) in [(40usize, 400usize, 2usize), (100, 1500, 5)] {
        let yaml = persys_plan::gen::full_stack_yaml(modules, tests, 10, 1);
        let (spec, u) = common::unrolled(&yaml);
        let plain = Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
        let out = plain.robust().plan(k).unwrap();
        assert_eq!(out.status(), PlanStatus::Optimal);
        split(&format!("{modules}m/{tests}t K={k} robust"), &out);
        eprintln!(
            "{modules}m/{tests}t K={k} robust: ties {:.3} s of the planner's {:.3} s",
            out.timing().ties_s,
            out.timing().total_s
        );
        for (label, robust) in [("plain", false), ("robust", true)] {
            group.bench_function(format!("{modules}m_{tests}t_k{k}_{label}"), |b| {
                b.iter(|| {
                    let p = Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
                    if robust { p.robust() } else { p }.plan(k).unwrap()
                })
            });
        }
    }
    group.finish();
}

/// The generator at its node limit (3000 nodes, kappa 20) beside one
/// kappa run on the graph it returns.
fn generator(c: &mut Criterion) {
    let mut group = c.benchmark_group("gen_random");
    group.sample_size(10);
    let g = persys_plan::gen::random_with_kappa(3000, 20, 1).unwrap();
    group.bench_function("kappa_of_result_3000_nodes", |b| {
        b.iter(|| persys_plan::kappa::kappa(&g).unwrap())
    });
    group.bench_function("random_with_kappa_3000_nodes_k20", |b| {
        b.iter(|| persys_plan::gen::random_with_kappa(3000, 20, 1).unwrap())
    });
    group.finish();
}

/// av-stack planned for every window a running monitor evaluates, beside
/// the start-up window alone (the same target, one group, for the ratio),
/// and kappa over every window beside the start-up window's.
fn windows(c: &mut Criterion) {
    use persys_plan::unroll::windows::{windows, WindowSettings};
    let mut group = c.benchmark_group("windows");
    group.sample_size(10);
    let (spec, u) = load("specs/av-stack.yaml");
    let set = windows(&spec, &Limits::default(), "av", &WindowSettings::default()).unwrap();
    group.bench_function("av_stack_k2_start", |b| {
        b.iter(|| {
            Planner::new(&spec, &u, &PlanSettings::new())
                .unwrap()
                .plan(2)
                .unwrap()
        })
    });
    group.bench_function("av_stack_k2_every", |b| {
        b.iter(|| {
            let graphs = set.windows.iter().map(|w| &w.unrolled).collect();
            let out = Planner::over_windows(&spec, graphs, &PlanSettings::new())
                .unwrap()
                .plan(2)
                .unwrap();
            assert_eq!(out.status(), PlanStatus::Optimal);
        })
    });
    group.bench_function("av_stack_kappa_start", |b| {
        b.iter(|| persys_plan::kappa::kappa(u.graph()).unwrap().kappa())
    });
    group.bench_function("av_stack_kappa_every", |b| {
        b.iter(|| {
            persys_plan::analysis::steady_state(&set, None)
                .unwrap()
                .kappa()
        })
    });
    group.bench_function("av_stack_enumerate_windows", |b| {
        b.iter(|| {
            windows(&spec, &Limits::default(), "av", &WindowSettings::default())
                .unwrap()
                .windows
                .len()
        })
    });
    group.finish();
}

criterion_group!(benches, bundled, generated, full_stack, robust, generator, windows);
criterion_main!(benches);
