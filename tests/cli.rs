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
    let dir = crate::common::tempdir().unwrap();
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

#[test]
fn main_job_plans_validates_and_reports_json() {
    let v = json(&[
        "specs/apollo-obstacles.yaml",
        "--target-kappa",
        "2",
        "--json",
    ]);
    assert_eq!(v["status"], "optimal");
    assert_eq!(v["target_kappa"], 2);
    assert!(v["kappa"].as_u64().unwrap() >= 2);
    assert!(v["lp_bound"].as_f64().unwrap() <= v["cost"].as_f64().unwrap() + 1e-6);
    let sum: f64 = v["selected_tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["cost"].as_f64().unwrap())
        .sum();
    assert!((sum - v["cost"].as_f64().unwrap()).abs() < 1e-6);
    assert_eq!(v["validation"]["passed"], true);
    for key in ["rounds", "cuts", "witness", "timing"] {
        assert!(v.get(key).is_some(), "{key}");
    }
}

#[test]
fn unreachable_target_exits_1_with_a_witness() {
    let out = bin()
        .args([
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "3",
            "--json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "unreachable");
    assert_eq!(v["max_kappa"], 2);
    assert_eq!(v["max_robust_kappa"], Value::Null);
    assert!(!v["witness"]["f1"].as_array().unwrap().is_empty());
    // K beyond floor((n-1)/2) of the window.
    bin()
        .args([
            "specs/apollo-obstacles.yaml",
            "--steps",
            "1",
            "--target-kappa",
            "2",
        ])
        .assert()
        .code(1)
        .stdout(predicate::str::contains("needs at least 5 executions"));
}

#[test]
fn require_and_exclude_are_honoured_and_conflicts_rejected() {
    let v = json(&[
        "specs/apollo-obstacles.yaml",
        "--target-kappa",
        "1",
        "--require",
        "radar-camera",
        "--exclude",
        "lidar-radar",
        "--no-validate",
        "--json",
    ]);
    let names: Vec<&str> = v["selected_tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"radar-camera"));
    assert!(!names.contains(&"lidar-radar"));
    bin()
        .args([
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "1",
            "--require",
            "lidar-radar",
            "--exclude",
            "lidar-radar",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("both required and excluded"));
    bin()
        .args([
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "1",
            "--exclude",
            "lidar-radr",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("did you mean `lidar-radar`"));
    bin().args(["specs/apollo-obstacles.yaml"]).assert().code(2);
}

#[test]
fn pareto_and_budget_agree() {
    let p = json(&["specs/av-stack.yaml", "--pareto", "--json"]);
    let rows = p["pareto"].as_array().unwrap();
    assert_eq!(rows.len() as u64, p["max_kappa"].as_u64().unwrap() + 1);
    let c2 = rows[2]["cost"].as_f64().unwrap();
    let b = json(&[
        "specs/av-stack.yaml",
        "--budget",
        &c2.to_string(),
        "--no-validate",
        "--json",
    ]);
    assert!(b["target_kappa"].as_u64().unwrap() >= 2);
    assert!(b["cost"].as_f64().unwrap() <= c2 + 1e-9);
    let t = json(&[
        "specs/av-stack.yaml",
        "--target-kappa",
        "2",
        "--no-validate",
        "--json",
    ]);
    assert_eq!(t["cost"], rows[2]["cost"]);
}

#[test]
fn identify_reads_syndromes_and_rejects_bad_ones() {
    let dir = crate::common::tempdir().unwrap();
    // K_5 with p1 faulty and lying "pass" everywhere.
    let g = dir.path().join("k5.txt");
    let mut edges = String::new();
    let mut syn = String::new();
    for u in 0..5 {
        for v in 0..5 {
            if u != v {
                edges += &format!("p{u} p{v}\n");
                let bit = u != 1 && v == 1;
                syn += &format!("p{u} p{v} {}\n", u8::from(bit));
            }
        }
    }
    std::fs::write(&g, edges).unwrap();
    let s = dir.path().join("s.txt");
    std::fs::write(&s, &syn).unwrap();
    let (gs, ss) = (g.to_str().unwrap(), s.to_str().unwrap());
    let v = json(&["identify", "--graph", gs, "--syndrome", ss, "--json"]);
    assert_eq!(v["status"], "identified");
    assert_eq!(v["faulty"], serde_json::json!(["p1"]));
    assert_eq!(v["detected"], true);
    assert_eq!(v["bound"], 2);
    let m = json(&[
        "identify",
        "--graph",
        gs,
        "--syndrome",
        ss,
        "--algorithm",
        "matching",
        "--json",
    ]);
    assert_eq!(m["faulty"], v["faulty"]);
    for (name, text, want) in [
        (
            "missing.txt",
            syn.lines().skip(1).collect::<Vec<_>>().join("\n"),
            "missing",
        ),
        ("extra.txt", format!("{syn}p0 p1 0\n"), "given twice"),
        (
            "unknown.txt",
            format!("{syn}p0 p9 0\n"),
            "unknown node `p9`",
        ),
        (
            "outcome.txt",
            syn.replacen(" 0\n", " 2\n", 1),
            "outcome must be 0",
        ),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        bin()
            .args(["identify", "--graph", gs, "--syndrome", p.to_str().unwrap()])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(want));
    }
}

#[test]
fn simulate_is_seeded_and_reproducible() {
    let run = |threads: &str| {
        let out = bin()
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "simulate",
                "specs/apollo-obstacles.yaml",
                "--faults",
                "0..3",
                "--trials",
                "200",
                "--seed",
                "9",
                "--adversary",
                "worst",
                "--json",
            ])
            .output()
            .unwrap();
        assert!(out.status.success());
        let mut v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v.as_object_mut().unwrap().remove("timing");
        v
    };
    let a = run("1");
    assert_eq!(a, run("2"));
    assert_eq!(a["seed"], 9);
    // The bound defaults to the largest fault count (3): the identifier is
    // sound there, so nothing is wrong and every trial is exact or
    // ambiguous, the ambiguous ones exactly those with a worst-case partner.
    assert_eq!(a["bound"], 3);
    let rows = a["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for r in rows {
        assert_eq!(r["wrong"], 0, "{r}");
        let sum = r["exact"].as_u64().unwrap() + r["ambiguous"].as_u64().unwrap();
        assert_eq!(Some(sum), r["trials"].as_u64(), "{r}");
        assert_eq!(r["ambiguous"], r["partner_found"], "{r}");
    }
    // With T = kappa = 2, at most two faults are always identified exactly.
    let out = bin()
        .args([
            "simulate",
            "specs/apollo-obstacles.yaml",
            "--faults",
            "0..2",
            "--max-faults",
            "2",
            "--trials",
            "200",
            "--adversary",
            "worst",
            "--json",
        ])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for r in v["rows"].as_array().unwrap() {
        assert_eq!(r["exact"], r["trials"], "at most kappa faults: {r}");
    }
}

#[test]
fn gen_produces_graphs_of_the_requested_kappa() {
    let out = bin()
        .args([
            "gen", "random", "--nodes", "15", "--kappa", "5", "--seed", "4",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let dir = crate::common::tempdir().unwrap();
    let p = dir.path().join("g.txt");
    std::fs::write(&p, &out.stdout).unwrap();
    let v = json(&["kappa", "--graph", p.to_str().unwrap(), "--json"]);
    assert_eq!(v["kappa"], 5);
    for (args, k) in [
        (vec!["gen", "hypercube", "--dim", "4"], 4),
        (vec!["gen", "d1t", "--nodes", "9", "--t", "3"], 3),
        (vec!["gen", "complete", "--nodes", "9"], 4),
    ] {
        let out = bin().args(&args).output().unwrap();
        std::fs::write(&p, &out.stdout).unwrap();
        let v = json(&["kappa", "--graph", p.to_str().unwrap(), "--json"]);
        assert_eq!(v["kappa"], k, "{args:?}");
    }
    bin()
        .args(["gen", "random", "--nodes", "5", "--kappa", "3"])
        .assert()
        .code(2);
}

#[test]
fn a_time_limit_exits_1_and_still_shows_the_design() {
    let out = bin()
        .args([
            "specs/av-stack.yaml",
            "--target-kappa",
            "2",
            "--no-validate",
            "--time-limit",
            "0.000000001",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("TIME LIMIT"));
    bin()
        .args([
            "specs/av-stack.yaml",
            "--target-kappa",
            "2",
            "--time-limit",
            "-1",
        ])
        .assert()
        .code(2);
}

/// `persys-plan unroll SPEC | head -1`: the reader closes the pipe early;
/// the program stops quietly with the command's own exit code (0).
#[test]
fn closed_stdout_ends_quietly() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let exe = assert_cmd::cargo::cargo_bin("persys-plan");
    for args in [
        vec!["unroll", "specs/av-stack.yaml"],
        vec!["unroll", "specs/av-stack.yaml", "--format", "json"],
        // Megabytes of text and DOT, laid out as they are written: the
        // pipe closes while the renderer is still writing.
        vec!["unroll", "specs/av-stack.yaml", "--steps", "2000"],
        vec![
            "unroll",
            "specs/av-stack.yaml",
            "--steps",
            "2000",
            "--format",
            "dot",
        ],
        vec!["gen", "complete", "--nodes", "300"],
    ] {
        let mut child = std::process::Command::new(&exe)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        assert!(!first.is_empty());
        // The reader is dropped here: the pipe is closed.
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        // Nothing but the spec's own warnings (av-stack has one).
        assert!(
            stderr.lines().all(|l| l.starts_with("warning: specs/")),
            "{args:?}: {stderr}"
        );
    }
}

/// `--verbose` sends every MILP's HiGHS log to stderr, beside `--json` on
/// stdout, and keeps what stderr held before when it is a file: HiGHS
/// truncates the file it logs to, so naming stderr itself would leave the
/// last MILP's log alone.
#[test]
fn verbose_logs_every_milp_to_a_redirected_stderr() {
    let exe = assert_cmd::cargo::cargo_bin("persys-plan");
    let err = crate::common::temp_path(".log");
    let out = std::process::Command::new(&exe)
        .args([
            "specs/av-stack.yaml",
            "--target-kappa",
            "2",
            "--verbose",
            "--json",
        ])
        .stderr(std::fs::File::create(&err).unwrap())
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let log = std::fs::read_to_string(&err).unwrap();
    // The spec's warning comes before any MILP.
    assert!(log.starts_with("warning: specs/av-stack.yaml"), "{log}");
    // One log per MILP: the plan's rounds, then its tie queries (the
    // count stopped at 3 designs, so at least 2 more and one that found
    // none earlier).
    let reports = log.matches("Solving report").count();
    let rounds = v["rounds"].as_u64().unwrap() as usize;
    assert_eq!(v["ties"]["designs"], 3, "{v}");
    assert!(
        reports >= rounds + 3,
        "{reports} logs for {rounds} rounds: {log}"
    );
    // Each log whole: its model's size, then its report.
    assert_eq!(log.matches("MIP has").count(), reports, "{log}");
}

/// A test forced with `--require` is recorded as required in JSON, in the
/// text table, in the Pareto table and in the report.
#[test]
fn required_tests_are_recorded_everywhere() {
    let spec = "specs/av-stack.yaml";
    let forced = "camera_front-lidar";
    let doc = json(&[
        spec,
        "--target-kappa",
        "2",
        "--require",
        forced,
        "--no-validate",
        "--json",
    ]);
    let tests = doc["selected_tests"].as_array().unwrap();
    let t = tests
        .iter()
        .find(|t| t["name"] == forced)
        .expect("the forced test is selected");
    assert_eq!(t["required"], true);
    assert!(tests
        .iter()
        .filter(|t| t["name"] != forced)
        .all(|t| t["required"] == false));
    let out = bin()
        .args([
            spec,
            "--target-kappa",
            "2",
            "--require",
            forced,
            "--no-validate",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.contains(forced)).expect("listed");
    assert!(line.contains("(required)"), "{line}");
    let pareto = bin()
        .args([spec, "--pareto", "--require", forced])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&pareto.stdout).contains(&format!("{forced} (required)")));
    let dir = crate::common::tempdir().unwrap();
    bin()
        .args([
            "report",
            spec,
            "--target-kappa",
            "2",
            "--require",
            forced,
            "--validate-trials",
            "20",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success();
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        md.lines().any(|l| l.contains(forced) && l.contains("yes")),
        "report marks it"
    );
    let r: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report.json")).unwrap())
            .unwrap();
    let t = r["design"]["selected_tests"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["name"] == forced)
        .cloned()
        .unwrap();
    assert_eq!(t["required"], true);
}

/// A Pareto row the time limit stopped says, under the table, how far its
/// design can be from the optimum (its proven lower bound); a row proven
/// optimal gets no such line. Read off one run's text (which rows the
/// limit stops depends on the machine; a 0.1 s limit stops some).
#[test]
fn pareto_rows_stopped_by_the_limit_give_their_bound() {
    let dir = crate::common::tempdir().unwrap();
    let spec = dir.path().join("g40.yaml");
    std::fs::write(&spec, persys_plan::gen::full_stack_yaml(40, 400, 10, 1)).unwrap();
    let out = bin()
        .arg(&spec)
        .args([
            "--pareto",
            "--robust",
            "--alignment",
            "start",
            "--time-limit",
            "0.1",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let mut stopped = 0;
    for line in text.lines() {
        let cols: Vec<&str> = line.split_whitespace().collect();
        let (Some(k), Some(status)) = (cols.first(), cols.get(1)) else {
            continue;
        };
        if k.parse::<usize>().is_err() {
            continue;
        }
        let said = format!("kappa {k} ({status}): proven lower bound ");
        match *status {
            // Stopped before it could decide: no design, so no gap to bound.
            "time_limit" if cols[2] == "-" => {
                assert!(!text.contains(&said), "kappa {k} has no design:\n{text}")
            }
            "time_limit" => {
                stopped += 1;
                let bound = text
                    .lines()
                    .find_map(|l| l.strip_prefix(&said))
                    .unwrap_or_else(|| panic!("no bound for kappa {k}:\n{text}"));
                let lower: f64 = bound.split(':').next().unwrap().parse().unwrap();
                let cost: f64 = cols[2].parse().unwrap();
                assert!(
                    lower <= cost + 1e-9,
                    "kappa {k}: bound {lower} over cost {cost}"
                );
            }
            _ => assert!(!text.contains(&said), "kappa {k} is {status}:\n{text}"),
        }
    }
    assert!(
        stopped > 0,
        "no row stopped at 0.1 s with a design:\n{text}"
    );
}

/// A plan the time limit stopped names where its proven lower bound comes
/// from, and the name fits the number: the LP bound itself, or a MILP
/// round's best bound above it. Read off each run's own text, at two
/// limits (which source a run ends with depends on the machine).
#[test]
fn a_stopped_plan_names_its_bound_s_source() {
    let dir = crate::common::tempdir().unwrap();
    let spec = dir.path().join("g40.yaml");
    std::fs::write(&spec, persys_plan::gen::full_stack_yaml(40, 400, 10, 1)).unwrap();
    let mut seen = 0;
    for limit in ["0.1", "0.6"] {
        let out = bin()
            .arg(&spec)
            .args(["--target-kappa", "4", "--robust", "--alignment", "start"])
            .args(["--no-validate", "--time-limit", limit])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        let number = |after: &str| -> Option<f64> {
            let rest = text.split(after).nth(1)?;
            rest.split_whitespace().next()?.parse().ok()
        };
        let (Some(lp), Some(lower)) = (number("LP lower bound "), number("proven lower bound "))
        else {
            continue;
        };
        seen += 1;
        if text.contains("(the LP bound: no MILP round ended with a higher one)") {
            assert_eq!(lower, lp, "{text}");
        } else {
            assert!(
                text.contains("(the best bound of the MILP rounds,"),
                "{text}"
            );
            assert!(lower > lp, "{text}");
        }
    }
    assert!(seen > 0, "no run stopped with a bound");
}
