//! The binary on the bundled specs: counts, JSON shape, exit codes.

use assert_cmd::Command;
use predicates::prelude::*;
use serde_json::Value;

pub fn bin() -> Command {
    Command::cargo_bin("persys-plan").unwrap()
}

pub fn json(args: &[&str]) -> Value {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn check_counts_match_the_paper_systems() {
    // 4 modules at 10 Hz over 2 steps: 8 executions; 4 symmetric same-time
    // comparisons (8 edges a step), 4 symmetric temporal self-tests (2 edges
    // each) and 3 one-way temporal tests: 16 + 8 + 3 = 27.
    let v = json(&["check", "specs/apollo-obstacles.yaml", "--json"]);
    assert_eq!(v["nodes"], 8);
    assert_eq!(v["edges"], 27);
    assert_eq!(v["modules"][0]["executions"], 2);
    // GPS, IMU, pose over 3 steps: 9 nodes; 3 comparisons x 2 x 3 steps
    // + 3 temporal x 2 pairs x 2 = 30.
    let v = json(&["check", "specs/apollo-localization.yaml", "--json"]);
    assert_eq!(v["nodes"], 9);
    assert_eq!(v["edges"], 30);
    let v = json(&["check", "specs/d13-seven-units.yaml", "--json"]);
    assert_eq!(
        (v["nodes"].as_u64(), v["edges"].as_u64()),
        (Some(7), Some(21))
    );
}

#[test]
fn steps_override_changes_the_window() {
    let v = json(&[
        "check",
        "specs/apollo-obstacles.yaml",
        "--steps",
        "1",
        "--json",
    ]);
    assert_eq!(v["nodes"], 4);
    assert_eq!(v["edges"], 8);
    let v = json(&[
        "check",
        "specs/apollo-obstacles.yaml",
        "--window-s",
        "0.45",
        "--json",
    ]);
    assert_eq!(v["nodes"], 20);
}

#[test]
fn unroll_json_has_the_documented_shape() {
    let v = json(&["unroll", "specs/apollo-obstacles.yaml", "--format", "json"]);
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 8);
    assert_eq!(nodes[0]["name"], "radar@0");
    assert_eq!(nodes[0]["module"], "radar");
    assert_eq!(nodes[0]["index"], 0);
    assert_eq!(nodes[1]["name"], "radar@1");
    assert_eq!(nodes[1]["time_s"], 0.1);
    let edges = v["edges"].as_array().unwrap();
    assert_eq!(edges.len(), 27);
    assert!(edges
        .iter()
        .all(|e| e["tests"].as_array().is_some_and(|t| !t.is_empty())));
}

#[test]
fn unroll_dot_clusters_modules() {
    bin()
        .args(["unroll", "specs/apollo-obstacles.yaml", "--format", "dot"])
        .assert()
        .success()
        .stdout(predicate::str::contains("subgraph \"cluster_0\""))
        .stdout(predicate::str::contains("label=\"radar-fusion\""));
}

#[test]
fn kappa_json_has_the_documented_fields() {
    let v = json(&["kappa", "specs/apollo-obstacles.yaml", "--json"]);
    for key in [
        "kappa",
        "nodes",
        "edges",
        "method",
        "upper_bound",
        "lower_bound",
        "witness",
        "limiting_nodes",
        "timing",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["kappa"], 2);
    assert_eq!(v["method"], "flow");
    let k = v["kappa"].as_u64().unwrap() as usize;
    assert_eq!(v["witness"]["f1"].as_array().unwrap().len(), k + 1);
}

#[test]
fn temporal_tests_raise_kappa_over_the_window() {
    // The paper: kappa 1 for a single time step, 2 over the temporal graph.
    let v = json(&[
        "kappa",
        "specs/apollo-obstacles.yaml",
        "--sweep-steps",
        "1..3",
        "--json",
    ]);
    let ks: Vec<u64> = v["sweep"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["kappa"].as_u64().unwrap())
        .collect();
    assert_eq!(ks, vec![1, 2, 2]);
}

#[test]
fn methods_agree_on_bundled_specs() {
    for spec in [
        "specs/apollo-obstacles.yaml",
        "specs/apollo-localization.yaml",
        "specs/d13-seven-units.yaml",
    ] {
        let f = json(&["kappa", spec, "--json"]);
        let h = json(&["kappa", spec, "--method", "hakimi", "--json"]);
        let b = json(&["kappa", spec, "--method", "bounds", "--json"]);
        assert_eq!(f["kappa"], h["kappa"], "{spec}");
        let k = f["kappa"].as_u64().unwrap();
        assert!(b["lower_bound"].as_u64().unwrap() <= k && k <= b["upper_bound"].as_u64().unwrap());
    }
}

#[test]
fn show_syndrome_lists_every_edge() {
    let v = json(&[
        "kappa",
        "specs/d13-seven-units.yaml",
        "--show-syndrome",
        "--json",
    ]);
    assert_eq!(v["syndrome"].as_array().unwrap().len(), 21);
}

#[test]
fn graph_input_works_for_check_and_kappa() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ring.txt");
    std::fs::write(&p, "# ring\na b\nb c\nc a\na b\n").unwrap();
    let ps = p.to_str().unwrap();
    let v = json(&["check", "--graph", ps, "--json"]);
    assert_eq!(
        (v["nodes"].as_u64(), v["edges"].as_u64()),
        (Some(3), Some(3))
    );
    let v = json(&["kappa", "--graph", ps, "--json"]);
    assert_eq!(v["kappa"], 1);
}

#[test]
fn help_has_examples_and_no_args_is_usage() {
    for cmd in [
        vec!["--help"],
        vec!["check", "--help"],
        vec!["kappa", "--help"],
        vec!["unroll", "--help"],
    ] {
        bin()
            .args(&cmd)
            .assert()
            .success()
            .stdout(predicate::str::contains("Example"));
    }
    bin().assert().code(2);
    bin().args(["kappa"]).assert().code(2);
}

#[test]
fn json_is_byte_identical_across_runs_and_threads() {
    let run = |threads: &str| {
        let out = bin()
            .env("RAYON_NUM_THREADS", threads)
            .args(["kappa", "specs/apollo-obstacles.yaml", "--json"])
            .output()
            .unwrap();
        let mut v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v.as_object_mut().unwrap().remove("timing");
        serde_json::to_string(&v).unwrap()
    };
    assert_eq!(run("1"), run("2"));
    assert_eq!(run("2"), run("2"));
}
