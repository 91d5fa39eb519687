//! Every command's JSON is byte-identical across runs and thread counts,
//! outside the fields grouped under `timing` (and the report's
//! `reproducibility` section).

use serde_json::Value;

use crate::cli::bin;

fn strip(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("timing");
        o.remove("reproducibility");
        for (_, child) in o.iter_mut() {
            *child = strip(child.take());
        }
    } else if let Some(a) = v.as_array_mut() {
        for child in a.iter_mut() {
            *child = strip(child.take());
        }
    }
    v
}

fn run(args: &[&str], threads: &str) -> String {
    let out = bin()
        .env("RAYON_NUM_THREADS", threads)
        .args(args)
        .output()
        .unwrap();
    assert!(
        matches!(out.status.code(), Some(0) | Some(1)),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{args:?}: {e}"));
    serde_json::to_string(&strip(v)).unwrap()
}

#[test]
fn every_command_is_deterministic() {
    let mut cases: Vec<Vec<&str>> = Vec::new();
    for spec in [
        "specs/apollo-obstacles.yaml",
        "specs/apollo-localization.yaml",
        "specs/d13-seven-units.yaml",
        "specs/av-stack.yaml",
    ] {
        cases.push(vec!["check", spec, "--json"]);
        cases.push(vec!["unroll", spec, "--format", "json"]);
        cases.push(vec!["kappa", spec, "--json", "--show-syndrome"]);
        cases.push(vec!["kappa", spec, "--json", "--method", "bounds"]);
        cases.push(vec![
            spec,
            "--target-kappa",
            "2",
            "--json",
            "--validate-trials",
            "200",
        ]);
        cases.push(vec![spec, "--pareto", "--json"]);
        cases.push(vec![spec, "--budget", "20", "--json", "--no-validate"]);
        cases.push(vec![
            "simulate",
            spec,
            "--trials",
            "100",
            "--seed",
            "3",
            "--adversary",
            "worst",
            "--json",
        ]);
    }
    cases.push(vec![
        "kappa",
        "specs/apollo-obstacles.yaml",
        "--sweep-steps",
        "1..4",
        "--json",
    ]);
    cases.push(vec![
        "kappa",
        "specs/d13-seven-units.yaml",
        "--method",
        "hakimi",
        "--json",
    ]);
    cases.push(vec![
        "identify",
        "--graph",
        "tests/data/ok/k5.txt",
        "--syndrome",
        "tests/data/ok/k5-p1-faulty.syn",
        "--json",
    ]);
    for args in &cases {
        let a = run(args, "1");
        let b = run(args, "2");
        assert_eq!(a, b, "{args:?} differs between 1 and 2 threads");
        assert_eq!(b, run(args, "2"), "{args:?} differs between runs");
    }
}

#[test]
fn gen_is_deterministic() {
    let out = |seed: &str| {
        bin()
            .args([
                "gen", "random", "--nodes", "20", "--kappa", "4", "--seed", seed,
            ])
            .output()
            .unwrap()
            .stdout
    };
    assert_eq!(out("5"), out("5"));
    assert_ne!(out("5"), out("6"));
}

#[test]
fn report_json_is_identical_across_thread_counts() {
    let read = |threads: &str| {
        let dir = crate::common::tempdir().unwrap();
        let out = bin()
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "report",
                "specs/av-stack.yaml",
                "--target-kappa",
                "2",
                "--validate-trials",
                "100",
                "--quiet",
                "--out",
            ])
            .arg(dir.path())
            .output()
            .unwrap();
        assert!(out.status.success());
        let v: Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("report.json")).unwrap())
                .unwrap();
        let dot = std::fs::read_to_string(dir.path().join("graph.dot")).unwrap();
        (serde_json::to_string(&strip(v)).unwrap(), dot)
    };
    assert_eq!(read("1"), read("2"));
}

/// Above the parallel threshold (256 nodes) the flow sweep runs on the
/// thread pool; the answer and its certificate must not depend on the
/// number of threads. Checked on graphs from 300 to 2,000 nodes, sparse
/// enough that many nodes tie for the minimum.
#[test]
fn kappa_is_identical_on_1_and_2_threads_above_the_parallel_threshold() {
    use persys_plan::kappa::kappa;
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let (one, two) = (pool(1), pool(2));
    let mut graphs = vec![
        persys_plan::gen::random_digraph(300, 0.02, 1),
        persys_plan::gen::random_digraph(800, 0.01, 2),
        persys_plan::gen::hypercube(9),
        persys_plan::gen::d1t(2000, 3),
    ];
    let (_, u) = {
        let yaml = persys_plan::gen::stack_yaml(12, 3, 40);
        let spec = persys_plan::spec::Spec::from_yaml_str(&yaml, "s.yaml").unwrap();
        let u = persys_plan::unroll::unroll(&spec, &Default::default(), "s.yaml").unwrap();
        (spec, u)
    };
    graphs.push(u.graph().clone());
    for g in &graphs {
        assert!(g.node_count() >= 256);
        let a = one.install(|| kappa(g).unwrap());
        let b = two.install(|| kappa(g).unwrap());
        assert_eq!(a, b, "{} nodes: 1 vs 2 threads", g.node_count());
        let sets = |n| pool(n).install(|| persys_plan::kappa::violated_sets(g, a.kappa() + 1, 50));
        assert_eq!(sets(1), sets(2), "violated sets, {} nodes", g.node_count());
        // The one-sweep certificate: the same on both pools, and valid.
        use persys_plan::kappa::certificate::{
            check_both, kappa_with_certificate, lower_certificate,
        };
        let (k1, l1) = one.install(|| kappa_with_certificate(g).unwrap());
        let (k2, l2) = two.install(|| kappa_with_certificate(g).unwrap());
        assert_eq!(
            (&k1, &l1),
            (&k2, &l2),
            "certificate, {} nodes",
            g.node_count()
        );
        assert_eq!(k1, a);
        assert!(check_both(g, k1.witness(), &l1).is_ok());
        assert_eq!(
            Some(l1),
            lower_certificate(g, a.kappa()),
            "one sweep = two-step"
        );
    }
}
