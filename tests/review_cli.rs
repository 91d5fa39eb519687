//! The review questions from the command line: warnings for valid but
//! suspicious specs, and where test instances sit.

use serde_json::Value;

use crate::cli::bin;
use crate::sound_cli::{json, tmp};

fn spec_file(name: &str, yaml: &str) -> crate::common::TempPath {
    let p = tmp(name);
    std::fs::write(&p, yaml).unwrap();
    p
}

#[test]
fn suspicious_specs_get_located_warnings_everywhere() {
    let yaml = "name: odd\n\
                window: { steps: 2 }\n\
                modules:\n\
                \x20 - { name: camera, rate_hz: 30 }\n\
                \x20 - { name: detector, rate_hz: 30, phase_s: 0.015 }\n\
                \x20 - { name: gps, rate_hz: 0.005 }\n\
                \x20 - { name: lonely, rate_hz: 10 }\n\
                tests:\n\
                \x20 - { name: d-checks-c, tester: detector, tested: camera }\n\
                \x20 - { name: c-vs-d, between: [camera, detector] }\n\
                \x20 - { name: far-past, between: [gps, gps], lag: 5 }\n\
                \x20 - { name: gps-c, between: [gps, camera] }\n\
                \x20 - { name: lonely-checks, tester: lonely, tested: camera }\n";
    let path = spec_file("odd.yaml", yaml);
    let p = path.to_str().unwrap();
    let out = bin().args(["check", p, "--json"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let warnings = doc["warnings"].as_array().unwrap();
    let lines: Vec<(u64, String)> = warnings
        .iter()
        .map(|w| {
            (
                w["line"].as_u64().unwrap(),
                w["message"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let has = |line: u64, text: &str| lines.iter().any(|(l, m)| *l == line && m.contains(text));
    assert!(has(6, "window is"), "{lines:?}");
    assert!(
        has(7, "`lonely` is tested by no candidate test"),
        "{lines:?}"
    );
    assert!(has(9, "tester runs before"), "{lines:?}");
    assert!(has(11, "no instance"), "{lines:?}");
    assert!(warnings.iter().all(|w| w["file"] == p));
    // The text says it too, and other commands print it on stderr.
    let text = bin().args(["check", p]).output().unwrap();
    assert!(String::from_utf8_lossy(&text.stdout).contains(&format!("{p}:7:")));
    let k = bin().args(["kappa", p]).output().unwrap();
    let err = String::from_utf8_lossy(&k.stderr);
    assert!(err.contains(&format!("warning: {p}:9:")), "{err}");
    // The bundled apollo specs are clean.
    for spec in [
        "specs/apollo-obstacles.yaml",
        "specs/apollo-localization.yaml",
    ] {
        let d: Value = json(&["check", spec, "--json"]);
        assert_eq!(d["warnings"].as_array().unwrap().len(), 0, "{spec}");
    }
}

#[test]
fn instances_at_the_tester_fix_a_phase_that_broke_kappa() {
    // A detector 15 ms after its camera and VIO 10 ms after the IMU, each
    // checking the input it used, plus comparisons.
    let yaml = |rule: &str| {
        format!(
            "name: phases\nwindow: {{ steps: 3 }}\nmodules:\n\
             \x20 - {{ name: camera, rate_hz: 30 }}\n\
             \x20 - {{ name: detector, rate_hz: 30, phase_s: 0.015 }}\n\
             tests:\n\
             \x20 - {{ name: det-checks-cam, tester: detector, tested: camera{rule} }}\n"
        )
    };
    let tested = spec_file("tested.yaml", &yaml(""));
    let tester = spec_file("tester.yaml", &yaml(", instances: tester"));
    let k = |p: &std::path::Path| -> Value {
        json(&["unroll", p.to_str().unwrap(), "--format", "json"])
    };
    let a = k(&tested);
    let b = k(&tester);
    // Default: camera@0 is never checked; at the tester every frame is.
    assert_eq!(a["edges"].as_array().unwrap().len(), 2);
    assert_eq!(b["edges"].as_array().unwrap().len(), 3);
    let check: Value = json(&["check", tester.to_str().unwrap(), "--json"]);
    assert_eq!(check["tests"][0]["instances_at"], "tester");
    assert!(check["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .all(|w| !w["message"].as_str().unwrap().contains("runs before")));
}

#[test]
fn local_and_critical_figures_match_recomputation() {
    use persys_plan::analysis::Loaded;
    let spec = "specs/apollo-obstacles.yaml";
    let out = bin()
        .args(["kappa", spec, "--local", "--critical", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let loaded = Loaded::spec_file(std::path::Path::new(spec), None, Default::default()).unwrap();
    let (s, u) = loaded.spec_and_graph();
    let g = u.graph();
    let kappa = |g: &persys_plan::graph::DiagGraph| persys_plan::kappa::kappa(g).unwrap().kappa();
    let k = kappa(g);
    // Module figures: the least over the module's executions.
    let nodes = doc["local"]["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), g.node_count());
    let least = nodes.iter().map(|n| n["kappa"].as_u64().unwrap()).min();
    assert_eq!(least, Some(k as u64));
    for m in doc["local"]["modules"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        let want = nodes
            .iter()
            .filter(|n| n["name"].as_str().unwrap().split('@').next() == Some(name))
            .map(|n| n["kappa"].as_u64().unwrap())
            .min();
        assert_eq!(m["kappa"].as_u64(), want, "{name}");
    }
    // Lost tests and outcomes, recomputed from scratch.
    let t = s.tests().len();
    let mut worst = usize::MAX;
    let mut critical = Vec::new();
    for i in 0..t {
        let mut sel = vec![true; t];
        sel[i] = false;
        let kw = kappa(&u.design_graph(&sel));
        worst = worst.min(kw);
        if kw < k {
            critical.push(s.tests()[i].name().to_string());
        }
    }
    assert_eq!(doc["kappa_one_test_lost"].as_u64(), Some(worst as u64));
    let listed: Vec<String> = doc["critical_tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(listed, critical);
    let one_edge = (0..g.edge_count())
        .map(|e| kappa(&g.edge_subgraph(|i| i != e)))
        .min()
        .unwrap();
    assert_eq!(
        doc["kappa_one_outcome_missing"].as_u64(),
        Some(one_edge as u64)
    );
    // The critical outcomes are named: exactly the edges whose loss lowers
    // kappa, as tester -> tested.
    let names = g.names();
    let mut want: Vec<[String; 2]> = (0..g.edge_count())
        .filter(|&e| kappa(&g.edge_subgraph(|i| i != e)) < k)
        .map(|e| {
            let (a, b) = g.edges()[e];
            [names[a as usize].to_string(), names[b as usize].to_string()]
        })
        .collect();
    want.sort();
    let named: Vec<[String; 2]> =
        serde_json::from_value(doc["critical_outcome_pairs"].clone()).unwrap();
    assert_eq!(named, want);
    assert_eq!(doc["critical_outcomes"].as_u64(), Some(want.len() as u64));
}

#[test]
fn robust_plans_survive_the_loss_of_any_test() {
    let design = tmp("robust.yaml");
    let out = bin()
        .args([
            "specs/apollo-localization.yaml",
            "--target-kappa",
            "1",
            "--robust",
            "--no-validate",
            "--json",
            "--export-design",
            design.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plan: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(plan["robust"], true);
    assert_eq!(plan["status"], "optimal");
    let plain: Value = json(&[
        "specs/apollo-localization.yaml",
        "--target-kappa",
        "1",
        "--no-validate",
        "--json",
    ]);
    assert_eq!(plain["robust"], false);
    assert!(plan["cost"].as_f64() >= plain["cost"].as_f64());
    // Recomputed on the exported design: any one test lost keeps kappa 1.
    let k: Value = json(&["kappa", design.to_str().unwrap(), "--critical", "--json"]);
    assert!(k["kappa_one_test_lost"].as_u64().unwrap() >= 1, "{k}");
    for c in k["critical_tests"].as_array().unwrap() {
        assert!(c["kappa_without"].as_u64().unwrap() >= 1, "{c}");
    }
}

#[test]
fn the_report_names_weak_spots_that_match_kappa_local_on_the_design() {
    let dir = crate::common::tempdir().unwrap();
    let dir = dir.path();
    let design = dir.join("design.yaml");
    let spec = "specs/apollo-localization.yaml";
    let out = bin()
        .args([
            "report",
            spec,
            "--target-kappa",
            "1",
            "--out",
            dir.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    let weak = report["design"]["weak_spots"].as_array().unwrap();
    assert!(!weak.is_empty());
    let selected: Vec<&str> = report["design"]["selected_tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    bin()
        .args([
            spec,
            "--target-kappa",
            "1",
            "--no-validate",
            "--export-design",
            design.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let local: Value = json(&["kappa", design.to_str().unwrap(), "--local", "--json"]);
    for w in weak {
        let m = local["local"]["modules"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == w["module"])
            .unwrap();
        assert_eq!(m["kappa"], w["kappa"], "{w}");
        for t in w["lifting_tests"].as_array().unwrap() {
            assert!(
                !selected.contains(&t.as_str().unwrap()),
                "{t} is already selected"
            );
        }
    }
    assert!(std::fs::read_to_string(dir.join("report.md"))
        .unwrap()
        .contains("Weak spots"));
    // The robust curve never costs less than the plain one; losing a test
    // never raises kappa.
    let plain = report["pareto"].as_array().unwrap();
    for r in report["robust_pareto"]
        .as_array()
        .expect("robust curve for a small spec")
    {
        let p = plain.iter().find(|p| p["kappa"] == r["kappa"]).unwrap();
        assert!(r["cost"].as_f64() >= p["cost"].as_f64(), "{r} vs {p}");
    }
    let k = report["design"]["kappa"].as_u64().unwrap();
    let lost = report["design"]["lost_tests"].as_array().unwrap();
    assert_eq!(lost.len(), selected.len());
    assert!(lost
        .iter()
        .all(|l| l["kappa_without"].as_u64().unwrap() <= k));
}

/// The module view draws each module once and each candidate test once,
/// with the direction the spec gives it, whatever the window; a design's
/// tests are bold, the others dashed.
#[test]
fn module_view_has_one_node_per_module_and_one_arc_per_test() {
    let yaml = "name: view\n\
                window: { steps: 3 }\n\
                modules:\n\
                \x20 - { name: camera, rate_hz: 30 }\n\
                \x20 - { name: detector, rate_hz: 10, fault: persistent }\n\
                \x20 - { name: lidar, rate_hz: 10 }\n\
                tests:\n\
                \x20 - { name: d-checks-c, tester: detector, tested: camera }\n\
                \x20 - { name: c-vs-l, between: [camera, lidar], cost: 2.5 }\n\
                \x20 - { name: l-temporal, between: [lidar, lidar], lag: 1 }\n";
    let path = spec_file("view.yaml", yaml);
    let p = path.to_str().unwrap();
    let out = bin()
        .args(["unroll", p, "--format", "dot", "--modules"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let dot = String::from_utf8(out.stdout).unwrap();
    let nodes: Vec<&str> = dot
        .lines()
        .filter(|l| l.contains("[label=\"") && !l.contains("->"))
        .collect();
    let arcs: Vec<&str> = dot.lines().filter(|l| l.contains(" -> ")).collect();
    assert_eq!(nodes.len(), 3, "{dot}");
    assert_eq!(arcs.len(), 3, "{dot}");
    assert!(nodes
        .iter()
        .any(|l| l.contains("detector\\n10 Hz, persistent")));
    assert!(arcs
        .iter()
        .any(|l| l.starts_with("  \"detector\" -> \"camera\"") && !l.contains("dir=both")));
    assert!(arcs
        .iter()
        .any(|l| l.starts_with("  \"camera\" -> \"lidar\"")
            && l.contains("dir=both")
            && l.contains("(2.5)")));
    assert!(arcs
        .iter()
        .any(|l| l.starts_with("  \"lidar\" -> \"lidar\"") && l.contains("lag 1")));
    // Not a drawing format, or not a spec: refused with a hint.
    let bad = bin().args(["unroll", p, "--modules"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--format dot"));
}

#[test]
fn report_includes_the_module_view_of_the_design() {
    let dir = crate::common::tempdir().unwrap();
    let dir = dir.path();
    let out = bin()
        .args([
            "report",
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "1",
            "--validate-trials",
            "50",
            "--out",
        ])
        .arg(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dot = std::fs::read_to_string(dir.join("modules.dot")).unwrap();
    let plan = json(&[
        "specs/apollo-obstacles.yaml",
        "--target-kappa",
        "1",
        "--json",
        "--no-validate",
    ]);
    let selected: Vec<&str> = plan["selected_tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    for line in dot.lines().filter(|l| l.contains(" -> ")) {
        let chosen = selected
            .iter()
            .any(|t| line.contains(&format!("label=\"{t} (")));
        assert_eq!(line.contains("penwidth=2"), chosen, "{line}");
        assert_eq!(line.contains("dashed"), !chosen, "{line}");
    }
}

/// `--critical` on the main job reports the design's criticality: the same
/// figures as `kappa --critical` on the exported design.
#[test]
fn main_job_critical_matches_kappa_critical_on_the_exported_design() {
    let dir = crate::common::tempdir().unwrap();
    let design = dir.path().join("design.yaml");
    let plan = json(&[
        "specs/av-stack.yaml",
        "--target-kappa",
        "2",
        "--critical",
        "--no-validate",
        "--json",
        "--export-design",
        design.to_str().unwrap(),
    ]);
    let k = json(&["kappa", design.to_str().unwrap(), "--critical", "--json"]);
    let c = &plan["design_critical"];
    assert_eq!(c["critical_tests"], k["critical_tests"]);
    assert_eq!(c["kappa_one_test_lost"], k["kappa_one_test_lost"]);
    assert_eq!(
        c["kappa_one_outcome_missing"],
        k["kappa_one_outcome_missing"]
    );
    assert_eq!(c["critical_outcomes"], k["critical_outcomes"]);
    assert_eq!(plan["kappa"], k["kappa"]);
    // Without --critical the block is absent.
    let plain = json(&[
        "specs/av-stack.yaml",
        "--target-kappa",
        "2",
        "--no-validate",
        "--json",
    ]);
    assert!(plain.get("design_critical").is_none());
}

#[test]
fn the_tie_flags_count_further_and_keep_the_design() {
    let run = |extra: &[&str]| {
        let mut args = vec![
            "specs/av-stack.yaml",
            "--target-kappa",
            "2",
            "--no-validate",
            "--json",
        ];
        args.extend_from_slice(extra);
        json(&args)
    };
    let base = run(&[]);
    let designs = |v: &Value| v["ties"]["designs"].as_u64().unwrap();
    for (extra, at_least) in [
        (&["--tie-limit", "6"][..], 6),
        (&["--tie-limit", "1"][..], 1),
        (&["--tie-limit", "6", "--tie-nodes", "1"][..], 1),
    ] {
        let other = run(extra);
        assert_eq!(other["selected_tests"], base["selected_tests"], "{extra:?}");
        assert_eq!(other["cost"], base["cost"], "{extra:?}");
        assert!(designs(&other) >= at_least, "{extra:?}: {}", other["ties"]);
    }
    assert!(designs(&run(&["--tie-limit", "6"])) > designs(&base));
    // No tie query for the MILP: the same cost, the design the first of
    // those found and said to be no more.
    let unsettled = run(&["--tie-nodes", "0"]);
    assert_eq!(unsettled["cost"], base["cost"]);
    assert_eq!(base["ties"]["first_in_test_order"], true);
    assert_eq!(unsettled["ties"]["first_in_test_order"], false);
    assert_eq!(unsettled["ties"]["at_least"], true);
}
