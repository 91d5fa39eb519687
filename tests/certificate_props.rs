//! Two-sided certificates: they verify on random graphs and unrolled specs
//! with the library's checker and with the independent Python checker;
//! every tampering is rejected; a claim one above kappa has none.

use persys_plan::graph::DiagGraph;
use persys_plan::kappa::certificate::{
    check_both, check_lower, lower_certificate, CertificateFile, LowerCertificate, NodeAssignment,
};
use persys_plan::kappa::kappa;
use proptest::prelude::*;

use crate::cli::bin;
use crate::kappa_props::digraph;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn certificates_verify_and_claims_above_kappa_have_none(g in digraph(10)) {
        let k = kappa(&g).unwrap();
        let lower = lower_certificate(&g, k.kappa()).expect("a certificate for kappa itself");
        prop_assert!(check_both(&g, k.witness(), &lower).is_ok());
        prop_assert!(lower_certificate(&g, k.kappa() + 1).is_none(), "no certificate above kappa");
        // A certificate for every smaller claim too (kappa >= j for j < kappa).
        for j in 0..k.kappa() {
            let c = lower_certificate(&g, j).unwrap();
            prop_assert!(check_lower(&g, &c).is_ok());
        }
        // The one-sweep certificate agrees with kappa and verifies.
        let (k2, lower2) = persys_plan::kappa::certificate::kappa_with_certificate(&g).unwrap();
        prop_assert_eq!(&k2, &k);
        prop_assert!(check_both(&g, k2.witness(), &lower2).is_ok());
        // The file round-trips through JSON and verifies on its own.
        let file = CertificateFile::new(&g, k.witness(), &lower);
        let text = serde_json::to_string(&file).unwrap();
        let back: CertificateFile = serde_json::from_str(&text).unwrap();
        prop_assert!(back.verify().is_ok());
    }

    /// A hand-made claim one above kappa fails, however its units are
    /// placed: two more units on v (or on a tester) overload some node or
    /// leave the neighbourhood.
    #[test]
    fn a_hand_made_claim_one_higher_fails(g in digraph(9), pick in any::<u64>()) {
        let k = kappa(&g).unwrap();
        let lower = lower_certificate(&g, k.kappa()).unwrap();
        let nodes: Vec<NodeAssignment> = lower
            .nodes()
            .iter()
            .map(|a| {
                let mut units = a.units().to_vec();
                let testers = g.testers(a.node());
                let extra = if testers.is_empty() {
                    a.node()
                } else {
                    g.node(testers[(pick as usize) % testers.len()] as usize).unwrap()
                };
                units.push(extra);
                units.push(a.node());
                NodeAssignment::new(a.node(), units, a.moves().to_vec())
            })
            .collect();
        let forged = LowerCertificate::new(k.kappa() + 1, nodes);
        prop_assert!(check_lower(&g, &forged).is_err());
    }

    /// Every single-field change of one node's assignment that breaks the
    /// rules is rejected.
    #[test]
    fn tampered_assignments_are_rejected(g in digraph(9), which in any::<u64>()) {
        let k = kappa(&g).unwrap();
        prop_assume!(k.kappa() >= 1);
        let lower = lower_certificate(&g, k.kappa()).unwrap();
        let n = g.node_count();
        let i = (which as usize) % n;
        let a = &lower.nodes()[i];
        let v = a.node();
        let with = |units: Vec<_>, moves: Vec<_>| {
            let mut nodes = lower.nodes().to_vec();
            nodes[i] = NodeAssignment::new(v, units, moves);
            LowerCertificate::new(k.kappa(), nodes)
        };
        // One unit short.
        let mut short = a.units().to_vec();
        short.pop();
        prop_assert!(check_lower(&g, &with(short, a.moves().to_vec())).is_err());
        // A unit on a node that neither is v nor tests it.
        if let Some(x) = g.node_ids().find(|&x| x != v && !g.has_edge(x, v)) {
            let mut units = a.units().to_vec();
            units[0] = x;
            prop_assert!(check_lower(&g, &with(units, a.moves().to_vec())).is_err());
        }
        // Three units on v.
        let mut heavy = a.units().to_vec();
        heavy[..3].fill(v);
        prop_assert!(check_lower(&g, &with(heavy, a.moves().to_vec())).is_err());
        // A move to a non-tester.
        if let Some(&(u, _)) = a.moves().first() {
            if let Some(x) = g.node_ids().find(|&x| x != u && !g.has_edge(x, u)) {
                let mut moves = a.moves().to_vec();
                moves[0] = (u, x);
                prop_assert!(check_lower(&g, &with(a.units().to_vec(), moves)).is_err());
            }
        }
        // The assignments out of node order.
        if n >= 2 {
            let mut nodes = lower.nodes().to_vec();
            nodes.swap(0, 1);
            prop_assert!(check_lower(&g, &LowerCertificate::new(k.kappa(), nodes)).is_err());
        }
    }
}

/// A Python 3 interpreter, if one runs; with `PERSYS_PLAN_REQUIRE_PYTHON=1`
/// (as CI sets) a missing interpreter fails the test instead of skipping
/// the independent checker.
pub(crate) fn python() -> Option<&'static str> {
    let found = ["python3", "python"].into_iter().find(|p| {
        std::process::Command::new(p)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if found.is_none() && std::env::var("PERSYS_PLAN_REQUIRE_PYTHON").as_deref() == Ok("1") {
        panic!("PERSYS_PLAN_REQUIRE_PYTHON=1 and no python3 or python runs");
    }
    found
}

/// Every bundled spec's certificate (full candidates and a design) passes
/// `verify` and the independent checker; a tampered one fails both.
#[test]
fn bundled_certificates_pass_both_checkers() {
    let dir = crate::common::tempdir().unwrap();
    let checker = concat!(env!("CARGO_MANIFEST_DIR"), "/tools/check_certificate.py");
    let specs = [
        "specs/apollo-obstacles.yaml",
        "specs/apollo-localization.yaml",
        "specs/d13-seven-units.yaml",
        "specs/av-stack.yaml",
    ];
    for (spec, alignment) in specs
        .iter()
        .flat_map(|s| ["start", "every"].map(|a| (*s, a)))
    {
        let full = dir.path().join("full.json");
        let design = dir.path().join("design.json");
        let _ = std::fs::remove_file(&design);
        bin()
            .args(["kappa", spec, "--alignment", alignment, "--certificate"])
            .arg(&full)
            .assert()
            .success();
        let code = bin()
            .args([
                spec,
                "--alignment",
                alignment,
                "--target-kappa",
                "1",
                "--no-validate",
                "--certificate",
            ])
            .arg(&design)
            .output()
            .unwrap()
            .status
            .code();
        assert!(matches!(code, Some(0) | Some(1)), "{spec}");
        for cert in [&full, &design] {
            if !cert.exists() {
                continue;
            }
            bin().arg("verify").arg(cert).assert().success();
            if let Some(py) = python() {
                let out = std::process::Command::new(py)
                    .arg(checker)
                    .arg(cert)
                    .output()
                    .unwrap();
                assert!(
                    out.status.success(),
                    "{spec}: {}",
                    String::from_utf8_lossy(&out.stdout)
                );
                assert!(String::from_utf8_lossy(&out.stdout).starts_with("VALID"));
            }
        }
        // The full certificate is the spec's; the design's is its design's
        // (the tests it names), and naming a test the spec lacks breaks it.
        bin().arg("verify").arg(&full).arg(spec).assert().success();
        if design.exists() {
            bin()
                .arg("verify")
                .arg(&design)
                .arg(spec)
                .assert()
                .success()
                .stdout(predicates::str::contains("of the design ("));
            let mut d: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&design).unwrap()).unwrap();
            d["source"]["design_tests"][0] = serde_json::json!("no-such-test");
            let renamed = dir.path().join("renamed.json");
            std::fs::write(&renamed, serde_json::to_vec(&d).unwrap()).unwrap();
            bin()
                .arg("verify")
                .arg(&renamed)
                .arg(spec)
                .assert()
                .code(1)
                .stdout(predicates::str::contains("`no-such-test`"));
        }
        // Tamper: drop the last unit of the first node.
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&full).unwrap()).unwrap();
        let lower = if alignment == "start" {
            &mut v["lower"]
        } else {
            &mut v["windows"][0]["lower"]
        };
        lower[0]["units"].as_array_mut().unwrap().pop();
        let bad = dir.path().join("bad.json");
        std::fs::write(&bad, serde_json::to_string(&v).unwrap()).unwrap();
        bin()
            .arg("verify")
            .arg(&bad)
            .assert()
            .code(1)
            .stdout(predicates::str::contains("INVALID"));
        if let Some(py) = python() {
            let out = std::process::Command::new(py)
                .arg(checker)
                .arg(&bad)
                .output()
                .unwrap();
            assert_eq!(out.status.code(), Some(1), "{spec}");
        }
    }
}

/// The independent checker's own tests (tampered certificates) pass.
#[test]
fn independent_checker_tests_pass() {
    let Some(py) = python() else {
        eprintln!("python3 not found: the independent checker's tests are run by CI");
        return;
    };
    let out = std::process::Command::new(py)
        .args([
            "-m",
            "unittest",
            "discover",
            "-s",
            "tools",
            "-p",
            "test_*.py",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A graph whose certificate is large enough to be interesting: sizes per
/// node stay small (the augmenting paths are local).
#[test]
fn certificates_stay_compact_on_an_unrolled_window() {
    let yaml = persys_plan::gen::stack_yaml(20, 3, 50);
    let spec = persys_plan::spec::Spec::from_yaml_str(&yaml, "s.yaml").unwrap();
    let u = persys_plan::unroll::unroll(&spec, &Default::default(), "s.yaml").unwrap();
    let g: &DiagGraph = u.graph();
    let k = kappa(g).unwrap();
    let lower = lower_certificate(g, k.kappa()).unwrap();
    assert!(check_both(g, k.witness(), &lower).is_ok());
    let per_node = lower.move_count() as f64 / g.node_count() as f64;
    assert!(
        per_node < 4.0 * (k.kappa() as f64 + 1.0),
        "{per_node} moves per node"
    );
}

/// Names that JSON must escape cannot be borrowed from the file; the
/// owned reading takes over and the verdict is the same.
#[test]
fn escaped_names_verify_too() {
    let names: Vec<String> = ["a\"q", "b\\s", "c/d", "é"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let edges = (0..4u32).flat_map(|u| (0..4u32).filter(move |&v| v != u).map(move |v| (u, v)));
    let g = DiagGraph::from_edges(names, edges).unwrap();
    let k = kappa(&g).unwrap();
    let lower = lower_certificate(&g, k.kappa()).unwrap();
    let text = serde_json::to_vec(&CertificateFile::new(&g, k.witness(), &lower)).unwrap();
    let checked = CertificateFile::verify_json(&text).unwrap().unwrap();
    let (back, kk) = (checked.graph, checked.kappa);
    assert_eq!((back.node_count(), kk), (4, k.kappa()));
    // And a tampered one is still caught on that path.
    let mut v: serde_json::Value = serde_json::from_slice(&text).unwrap();
    v["lower"][1]["units"].as_array_mut().unwrap().pop();
    let bad = serde_json::to_vec(&v).unwrap();
    assert!(CertificateFile::verify_json(&bad).unwrap().is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// A set's bound `ceil(|S|/2) + |∂S| - 1` on any nonempty set, in any
    /// order, against the definition: the nodes outside `S` with an edge
    /// into it, counted once each.
    #[test]
    fn a_sets_bound_is_its_definition(g in digraph(9), mask in 1u32..512, rotate in 0usize..9) {
        use persys_plan::kappa::certificate::set_bound;
        let nodes: Vec<_> = g.node_ids().collect();
        let mut set: Vec<_> = nodes.iter().copied().filter(|v| mask >> v.index() & 1 == 1).collect();
        if set.is_empty() {
            set.push(nodes[0]);
        }
        let r = rotate % set.len();
        set.rotate_left(r);
        let boundary = nodes
            .iter()
            .filter(|u| !set.contains(u) && set.iter().any(|&v| g.has_edge(**u, v)))
            .count();
        prop_assert_eq!(set_bound(&g, &set), Some(set.len().div_ceil(2) + boundary - 1));
        prop_assert_eq!(set_bound(&g, &[]), None);
    }

    /// Local certificates: kappa_v matches the brute-force definition,
    /// both halves verify (on their own and through the file), and the
    /// least kappa_v is kappa; every single tampering is rejected.
    #[test]
    fn local_certificates_verify_and_tampering_is_rejected(g in digraph(9), which in any::<u64>()) {
        use persys_plan::kappa::certificate::{check_local, local_certificates, set_bound};
        use persys_plan::kappa::local::local_kappa_brute;
        let k = kappa(&g).unwrap();
        let certs = local_certificates(&g);
        prop_assert!(check_local(&g, &certs).is_ok());
        for (i, c) in certs.iter().enumerate() {
            let v = g.node(i).unwrap();
            prop_assert_eq!(Some(c.kappa), local_kappa_brute(&g, v));
            prop_assert_eq!(set_bound(&g, &c.witness), Some(c.kappa));
        }
        prop_assert_eq!(certs.iter().map(|c| c.kappa).min(), Some(k.kappa()));
        let lower = lower_certificate(&g, k.kappa()).unwrap();
        let file = CertificateFile::new(&g, k.witness(), &lower).with_local(&g, &certs);
        let text = serde_json::to_vec(&file).unwrap();
        let checked = CertificateFile::verify_json(&text).unwrap().unwrap();
        prop_assert_eq!(checked.local_nodes, Some(g.node_count()));

        let i = (which as usize) % g.node_count();
        let v = g.node(i).unwrap();
        let tampered = |f: &dyn Fn(&mut persys_plan::kappa::certificate::LocalCertificate)| {
            let mut t = certs.clone();
            f(&mut t[i]);
            check_local(&g, &t).is_err()
        };
        // A claim one higher with the same assignment: too few units.
        prop_assert!(tampered(&|c| c.kappa += 1));
        // A claim one higher with two more units: overload or wrong witness.
        let two_more = |c: &mut persys_plan::kappa::certificate::LocalCertificate| {
            c.kappa += 1;
            let mut units = c.assignment.units().to_vec();
            units.extend([v, v]);
            c.assignment = NodeAssignment::new(v, units, c.assignment.moves().to_vec());
        };
        prop_assert!(tampered(&two_more), "a claim one higher with two more units");
        // A witness without the node.
        prop_assert!(tampered(&|c| c.witness.retain(|&x| x != v)));
        // A witness set whose bound differs from the claim.
        if let Some(x) = g.node_ids().find(|x| !certs[i].witness.contains(x)) {
            let mut w = certs[i].witness.clone();
            w.push(x);
            if set_bound(&g, &w) != Some(certs[i].kappa) {
                prop_assert!(tampered(&|c| c.witness.push(x)));
            }
        }
        // In the file: the least kappa_v must be kappa.
        let mut doc: serde_json::Value = serde_json::to_value(&file).unwrap();
        doc["kappa"] = serde_json::json!(k.kappa() + 1);
        let forged = serde_json::to_vec(&doc).unwrap();
        prop_assert!(CertificateFile::verify_json(&forged).unwrap().is_err());
    }
}

/// `kappa --local --certificate` writes local certificates that `verify`
/// and the independent checker both accept and report.
#[test]
fn local_certificate_files_pass_both_checkers() {
    let dir = crate::common::tempdir().unwrap();
    let cert = dir.path().join("local.json");
    bin()
        .args([
            "kappa",
            "specs/av-stack.yaml",
            "--alignment",
            "start",
            "--local",
            "--certificate",
        ])
        .arg(&cert)
        .assert()
        .success();
    let out = bin().arg("verify").arg(&cert).output().unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("local kappa of each of the 72 nodes"));
    if let Some(py) = python() {
        let checker = concat!(env!("CARGO_MANIFEST_DIR"), "/tools/check_certificate.py");
        let out = std::process::Command::new(py)
            .arg(checker)
            .arg(&cert)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("local kappa of all 72 nodes"));
    }
}

/// The three ways a certificate file can come out: not a certificate at
/// all, a certificate that does not hold, one that holds.
#[derive(Debug, PartialEq)]
enum Outcome {
    NotACertificate,
    /// The violation, in words.
    Invalid(String),
    Valid(usize, usize),
}

/// What `verify_json` (which checks while it parses, on two threads) says.
fn streamed(bytes: &[u8]) -> Outcome {
    match CertificateFile::verify_json(bytes) {
        Err(_) => Outcome::NotACertificate,
        Ok(Err(e)) => Outcome::Invalid(e.to_string()),
        Ok(Ok(v)) => Outcome::Valid(v.kappa, v.graph.edge_count()),
    }
}

/// The slow reference: the whole file read into owned values first, then
/// [`CertificateFile::verify`].
fn read_then_checked(bytes: &[u8]) -> Outcome {
    match serde_json::from_slice::<CertificateFile>(bytes) {
        Err(_) => Outcome::NotACertificate,
        Ok(f) => match f.verify() {
            Err(e) => Outcome::Invalid(e.to_string()),
            Ok(g) => Outcome::Valid(f.kappa, g.edge_count()),
        },
    }
}

/// One random change to a certificate document: the kinds of damage a
/// file can take (a list element dropped, repeated or renamed, entries
/// swapped, a field removed, kappa or the format changed) and harmless
/// changes (keys reordered, an unknown field added, `local: null`).
fn mutate(doc: &mut serde_json::Value, pick: u64, names: &persys_plan::graph::Names) {
    use serde_json::{json, Value};
    let r = |k: u64, m: usize| ((pick >> k) as usize) % m.max(1);
    let lists: [&[&str]; 8] = [
        &["graph", "nodes"],
        &["graph", "edges"],
        &["upper", "f1"],
        &["upper", "f2"],
        &["lower"],
        &["local"],
        &["lower", "#", "units"],
        &["lower", "#", "moves"],
    ];
    fn list_at<'v>(doc: &'v mut Value, path: &[&str], i: usize) -> Option<&'v mut Vec<Value>> {
        let mut cur = doc;
        for step in path {
            cur = if *step == "#" {
                let a = cur.as_array_mut()?;
                let n = a.len().max(1);
                a.get_mut(i % n)?
            } else {
                cur.get_mut(*step)?
            };
        }
        cur.as_array_mut()
    }
    match pick % 12 {
        0..=3 => {
            let path = lists[r(8, lists.len())];
            if let Some(a) = list_at(doc, path, r(16, 1000)) {
                if a.is_empty() {
                    return;
                }
                let i = r(24, a.len());
                match pick % 4 {
                    0 => {
                        a.remove(i);
                    }
                    1 => {
                        let x = a[i].clone();
                        a.insert(i, x);
                    }
                    2 => {
                        let j = r(32, a.len());
                        a.swap(i, j);
                    }
                    _ => {
                        // Rename: another node's name, or one that is none.
                        let name = if r(40, 3) == 0 {
                            "no-such-node".to_string()
                        } else {
                            names[r(44, names.len())].to_string()
                        };
                        match &mut a[i] {
                            Value::String(s) => *s = name,
                            Value::Array(p) if !p.is_empty() => {
                                let j = r(48, p.len());
                                p[j] = json!(name);
                            }
                            Value::Object(o) => {
                                o.insert("node".into(), json!(name));
                            }
                            _ => {}
                        }
                    }
                }
            }
        }
        4 => {
            let k = doc["kappa"].as_u64().unwrap_or(0);
            doc["kappa"] = json!(if r(8, 2) == 0 {
                k + 1
            } else {
                k.saturating_sub(1)
            });
        }
        5 => doc["format"] = json!("persys-plan-certificate/2"),
        6 => {
            let key = ["format", "graph", "kappa", "upper", "lower"][r(8, 5)];
            doc.as_object_mut().unwrap().remove(key);
        }
        7 => {
            if let Some(graph) = doc.get_mut("graph").and_then(Value::as_object_mut) {
                graph.remove(["nodes", "edges"][r(8, 2)]);
            }
        }
        8 => doc["note"] = json!({"lower": [1, 2], "graph": "x"}),
        9 => doc["local"] = Value::Null,
        // A unit of one node moved onto a node outside its neighbourhood.
        10 => {
            let units = doc
                .get_mut("lower")
                .and_then(|l| l.get_mut(r(8, names.len())))
                .and_then(|a| a.get_mut("units"))
                .and_then(Value::as_array_mut);
            if let Some(units) = units {
                if let Some(u) = units.first_mut() {
                    *u = json!(names[r(16, names.len())]);
                }
            }
        }
        // Unchanged content, keys in a non-canonical (sorted) order.
        _ => {}
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Checking while parsing gives exactly the verdict of reading the
    /// whole file first and checking it afterwards, down to the violation
    /// reported, on valid certificates, damaged ones (one or two kinds of
    /// damage, so the first in order must win whichever thread meets it)
    /// and reordered ones. Small graphs are cut into one job per node, so
    /// both threads check assignments here.
    #[test]
    fn checking_while_parsing_agrees_with_reading_first(g in digraph(9), pick in any::<u64>(), second in proptest::option::of(any::<u64>()), local in any::<bool>()) {
        use persys_plan::kappa::certificate::local_certificates;
        let k = kappa(&g).unwrap();
        let lower = lower_certificate(&g, k.kappa()).unwrap();
        let mut file = CertificateFile::new(&g, k.witness(), &lower);
        if local {
            file = file.with_local(&g, &local_certificates(&g));
        }
        let canonical = serde_json::to_vec(&file).unwrap();
        prop_assert_eq!(streamed(&canonical), Outcome::Valid(k.kappa(), g.edge_count()));
        let mut doc = serde_json::to_value(&file).unwrap();
        mutate(&mut doc, pick, g.names());
        if let Some(second) = second {
            mutate(&mut doc, second, g.names());
        }
        // serde_json's map keeps keys sorted: `lower` before `upper`, the
        // graph's fields after `format`.
        let bytes = serde_json::to_vec(&doc).unwrap();
        prop_assert_eq!(streamed(&bytes), read_then_checked(&bytes), "mutation {} of\n{}", pick % 12, String::from_utf8_lossy(&bytes));
        // The same damage with the keys in the order the tool writes them.
        if let Ok(damaged) = serde_json::from_value::<CertificateFile>(doc) {
            let bytes = serde_json::to_vec(&damaged).unwrap();
            prop_assert_eq!(streamed(&bytes), read_then_checked(&bytes), "canonical order:\n{}", String::from_utf8_lossy(&bytes));
        }
    }
}

/// A large window's certificate, read in many jobs, verifies in the order
/// the tool writes it and with its keys sorted; with units dropped from two
/// nodes deep in the file it does not, and the first of them is reported.
#[test]
fn a_large_certificate_streams_in_batches() {
    let yaml = std::fs::read_to_string("specs/av-stack.yaml")
        .unwrap()
        .replace("window: { steps: 2 }", "window: { steps: 300 }");
    let spec = persys_plan::spec::Spec::from_yaml_str(&yaml, "av-stack.yaml").unwrap();
    let limits = persys_plan::limits::Limits::default();
    let g = persys_plan::unroll::unroll(&spec, &limits, "av-stack.yaml")
        .unwrap()
        .graph()
        .clone();
    let k = kappa(&g).unwrap();
    let lower = lower_certificate(&g, k.kappa()).unwrap();
    let file = CertificateFile::new(&g, k.witness(), &lower);
    let bytes = serde_json::to_vec(&file).unwrap();
    assert!(g.edge_count() > 40_000 && g.node_count() > 5_000);
    assert_eq!(streamed(&bytes), Outcome::Valid(k.kappa(), g.edge_count()));
    let mut doc = serde_json::to_value(&file).unwrap();
    // Keys sorted: `lower` comes before `upper`, so every job waits in the
    // pool until the pair has been read.
    let sorted = serde_json::to_vec(&doc).unwrap();
    assert_eq!(streamed(&sorted), Outcome::Valid(k.kappa(), g.edge_count()));
    let last = g.node_count() - 3;
    doc["lower"][last]["units"].as_array_mut().unwrap().pop();
    // And a second violation later in the file: the first must be reported.
    doc["lower"][last + 1]["units"]
        .as_array_mut()
        .unwrap()
        .pop();
    let bad = serde_json::to_vec(&doc).unwrap();
    assert!(matches!(streamed(&bad), Outcome::Invalid(_)));
    assert_eq!(streamed(&bad), read_then_checked(&bad));
    let bad_canonical =
        serde_json::to_vec(&serde_json::from_value::<CertificateFile>(doc).unwrap()).unwrap();
    assert_eq!(streamed(&bad_canonical), read_then_checked(&bad));
}
