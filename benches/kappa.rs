//! kappa engines: flow against the Hakimi-Amin reference in the same run,
//! flow on large graphs, and unrolling a million-execution window beside
//! kappa on it.

use persys_plan_benches as common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use persys_plan::kappa::{bounds, kappa, kappa_hakimi};
use std::hint::black_box;

fn flow_vs_hakimi(c: &mut Criterion) {
    let mut group = c.benchmark_group("flow_vs_hakimi");
    group.sample_size(10);
    for n in [16usize, 20, 24] {
        // Density 0.35 gives kappa around 3-5: the reference has real work.
        let g = common::random_graph(n, 0.35, 7 + n as u64);
        let k = kappa(&g).unwrap().kappa();
        assert_eq!(kappa_hakimi(&g).unwrap(), k);
        group.bench_with_input(BenchmarkId::new("flow", n), &g, |b, g| {
            b.iter(|| kappa(black_box(g)).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("hakimi", n), &g, |b, g| {
            b.iter(|| kappa_hakimi(black_box(g)).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("bounds", n), &g, |b, g| {
            b.iter(|| bounds(black_box(g)))
        });
    }
    group.finish();
}

fn flow_large(c: &mut Criterion) {
    let mut group = c.benchmark_group("flow_large");
    group.sample_size(10);
    let q = common::hypercube(12);
    assert_eq!((q.node_count(), q.edge_count()), (4096, 49152));
    group.bench_function("hypercube_q12", |b| {
        b.iter(|| kappa(black_box(&q)).unwrap())
    });
    // 20 modules, 4 symmetric neighbours each, two temporal self-tests,
    // 5000 steps: 100,000 nodes and about 1.2 million edges.
    let (_, u) = common::unrolled(&common::stack_yaml(20, 4, 5000));
    let g = u.graph();
    assert!(g.node_count() >= 100_000 && g.edge_count() >= 1_000_000);
    group.bench_function("stack_100k_nodes", |b| {
        b.iter(|| kappa(black_box(g)).unwrap())
    });
    group.finish();
}

/// The two-sided certificate beside kappa itself, in the same run: kappa,
/// producing the lower certificate, checking it (the library's checker),
/// and the certificate file's size per node.
fn certificate(c: &mut Criterion) {
    use persys_plan::kappa::certificate::{
        check_both, kappa_with_certificate, lower_certificate, CertificateFile,
    };
    let mut group = c.benchmark_group("certificate");
    group.sample_size(10);
    let mut cases = vec![(
        "stack_100k_nodes".to_string(),
        common::unrolled(&common::stack_yaml(20, 4, 5000))
            .1
            .graph()
            .clone(),
    )];
    for spec in ["specs/av-stack.yaml", "specs/apollo-obstacles.yaml"] {
        let s = persys_plan::spec::Spec::from_path(&common::repo_file(spec)).unwrap();
        let u = persys_plan::unroll::unroll(&s, &Default::default(), spec).unwrap();
        cases.push((s.name().to_string(), u.graph().clone()));
    }
    for (name, g) in &cases {
        let k = kappa(g).unwrap();
        let lower = lower_certificate(g, k.kappa()).unwrap();
        let file = CertificateFile::new(g, k.witness(), &lower);
        let json = serde_json::to_vec(&file).unwrap();
        let bytes = json.len();
        eprintln!(
            "{name}: {} nodes, {} edges, kappa {}, certificate {} bytes ({:.0} bytes per node, {} moves)",
            g.node_count(),
            g.edge_count(),
            k.kappa(),
            bytes,
            bytes as f64 / g.node_count() as f64,
            lower.move_count()
        );
        group.bench_function(BenchmarkId::new("kappa", name), |b| {
            b.iter(|| kappa(black_box(g)).unwrap())
        });
        group.bench_function(BenchmarkId::new("kappa_with_certificate", name), |b| {
            b.iter(|| kappa_with_certificate(black_box(g)).unwrap())
        });
        group.bench_function(BenchmarkId::new("lower_certificate", name), |b| {
            b.iter(|| lower_certificate(black_box(g), k.kappa()).unwrap())
        });
        group.bench_function(BenchmarkId::new("check_both", name), |b| {
            b.iter(|| check_both(black_box(g), k.witness(), &lower).unwrap())
        });
        group.bench_function(BenchmarkId::new("verify_file", name), |b| {
            b.iter(|| black_box(&file).verify().unwrap())
        });
        // What `persys-plan verify` does after reading the file: parse and
        // check, overlapped on two threads.
        group.bench_function(BenchmarkId::new("verify_json", name), |b| {
            b.iter(|| {
                CertificateFile::verify_json(black_box(&json))
                    .unwrap()
                    .unwrap()
            })
        });
    }
    group.finish();
}

/// The review questions beside plain kappa, in the same run: `--local`
/// (every execution's and module's own kappa, one flow per node) and
/// `--critical` (kappa without each test; kappa with any one outcome
/// missing, computed up to `CRITICAL_MAX_EDGES` edges), on av-stack, on
/// the 100,000-node window and on the start-up window of a generated
/// 100-module spec (`gen spec --modules 100 --tests 1500 --steps 150
/// --seed 2`: 104,100 executions with about 22 testers each).
fn review(c: &mut Criterion) {
    use persys_plan::analysis::{criticality, local_diagnosability, Loaded};
    use persys_plan::limits::Limits;
    let mut group = c.benchmark_group("review");
    group.sample_size(10);
    let cases = [
        (
            "av_stack",
            std::fs::read(common::repo_file("specs/av-stack.yaml")).unwrap(),
        ),
        (
            "stack_100k_nodes",
            common::stack_yaml(20, 4, 5000).into_bytes(),
        ),
        (
            "generated_100_modules",
            persys_plan::gen::full_stack_yaml(100, 1500, 150, 2).into_bytes(),
        ),
    ];
    for (name, bytes) in cases {
        let loaded = Loaded::spec_bytes(bytes, name, None, Limits::default()).unwrap();
        let g = loaded.graph();
        eprintln!(
            "review/{name}: {} nodes, {} edges, kappa {}",
            g.node_count(),
            g.edge_count(),
            kappa(g).unwrap().kappa()
        );
        group.bench_function(BenchmarkId::new("kappa", name), |b| {
            b.iter(|| kappa(black_box(g)).unwrap())
        });
        group.bench_function(BenchmarkId::new("local", name), |b| {
            b.iter(|| local_diagnosability(black_box(&loaded)))
        });
        group.bench_function(BenchmarkId::new("critical", name), |b| {
            b.iter(|| criticality(black_box(&loaded)).unwrap())
        });
    }
    group.finish();
}

/// Unrolling a million-execution window beside kappa on the graph it
/// gives, in the same run: the bundled av-stack over 28,000 steps
/// (1,008,000 executions, 7.3M edges), as `kappa specs/av-stack.yaml
/// --steps 28000 --alignment start` runs it.
fn unroll_beside_kappa(c: &mut Criterion) {
    use persys_plan::limits::Limits;
    use persys_plan::spec::{Spec, Window};
    use persys_plan::unroll::unroll;
    let mut group = c.benchmark_group("unroll_beside_kappa");
    group.sample_size(10);
    let text = std::fs::read_to_string(common::repo_file("specs/av-stack.yaml")).unwrap();
    let spec = Spec::from_yaml_str(&text, "av-stack.yaml")
        .unwrap()
        .with_window(Window::Steps(28_000))
        .unwrap();
    let limits = Limits::default();
    let u = unroll(&spec, &limits, "av-stack.yaml").unwrap();
    assert_eq!(u.graph().node_count(), 1_008_000);
    group.bench_function("unroll_av_stack_28000_steps", |b| {
        b.iter(|| unroll(black_box(&spec), &limits, "av-stack.yaml").unwrap())
    });
    group.bench_function("kappa_av_stack_28000_steps", |b| {
        b.iter(|| kappa(black_box(u.graph())).unwrap())
    });
    group.finish();
}

criterion_group!(
    benches,
    flow_vs_hakimi,
    flow_large,
    certificate,
    review,
    unroll_beside_kappa
);
criterion_main!(benches);
