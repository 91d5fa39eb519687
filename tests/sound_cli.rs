//! Sound identification from the command line: certificate syndromes
//! beyond kappa, missing outcomes, exported designs fed back to every
//! command, exhaustive simulation and its limit.

use serde_json::Value;

use crate::cli::bin;

/// Runs the binary and parses its JSON output (exit 0 or 1).
pub fn json(args: &[&str]) -> Value {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.code().is_some_and(|c| c <= 1),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A fresh file path ending in `name`, removed when the value drops.
pub(crate) fn tmp(name: &str) -> crate::common::TempPath {
    crate::common::temp_path(name)
}

/// The window a kappa answer's pair lies in, as `identify` arguments.
fn worst_window(k: &Value) -> Vec<String> {
    match k["windows"]["hyperperiod_s"].as_f64() {
        Some(_) => vec![
            "--offset".into(),
            k["windows"]["worst"]["offset_s"].to_string(),
        ],
        None => Vec::new(),
    }
}

/// `identify` on `spec` in the worst window of `k`, with `args`.
fn identify(spec: &str, k: &Value, args: &[&str]) -> Value {
    let mut all: Vec<String> = vec!["identify".into(), spec.into()];
    all.extend(worst_window(k));
    all.extend(args.iter().map(|a| a.to_string()));
    let refs: Vec<&str> = all.iter().map(String::as_str).collect();
    json(&refs)
}

/// The certificate's common syndrome, as a syndrome file.
fn certificate_syndrome(spec: &str) -> (Value, crate::common::TempPath) {
    let k = json(&["kappa", spec, "--json"]);
    let out = bin()
        .args(["kappa", spec, "--show-syndrome"])
        .output()
        .unwrap();
    let shown = String::from_utf8(out.stdout).unwrap();
    let text: String = shown
        .lines()
        .skip_while(|l| !l.starts_with("common syndrome"))
        .skip(1)
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(!text.is_empty(), "{shown}");
    let path = tmp(&format!("{}.syn", spec.replace('/', "_")));
    std::fs::write(&path, text).unwrap();
    (k, path)
}

fn names(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn certificate_syndromes_are_ambiguous_beyond_kappa() {
    for spec in ["specs/apollo-obstacles.yaml", "specs/av-stack.yaml"] {
        let (k, syn) = certificate_syndrome(spec);
        let kappa = k["kappa"].as_u64().unwrap();
        let f1 = names(&k["witness"]["f1"]);
        let f2 = names(&k["witness"]["f2"]);
        let syn = syn.to_str().unwrap();
        // At T = kappa the smaller set is the unique explanation within the
        // bound (or nothing is, when both exceed it).
        let at = identify(spec, &k, &["--syndrome", syn, "--json"]);
        assert_ne!(at["status"], "ambiguous", "{spec}: {at}");
        for t in [kappa + 1, kappa + 2] {
            let t = t.to_string();
            let id = identify(spec, &k, &["--syndrome", syn, "--max-faults", &t, "--json"]);
            assert_eq!(id["status"], "ambiguous", "{spec} T={t}: {id}");
            let certain = names(&id["certainly_faulty"]);
            let undetermined = names(&id["undetermined"]);
            // Both certificate sets are explanations within the bound: what
            // they share may be certain, what they differ on is not.
            for v in &certain {
                assert!(f1.contains(v) && f2.contains(v), "{spec}: {v} certain");
            }
            for v in f1.iter().filter(|v| !f2.contains(v)) {
                assert!(
                    undetermined.contains(v),
                    "{spec}: {v} should be undetermined"
                );
            }
            assert_eq!(names(&id["faulty"]), certain);
        }
    }
}

#[test]
fn missing_outcomes_are_absent_tests_and_truncation_is_still_an_error() {
    let spec = "specs/apollo-obstacles.yaml";
    let (_, syn) = certificate_syndrome(spec);
    let text = std::fs::read_to_string(&syn).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Mark two outcomes as not run.
    let mut marked: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    for l in marked.iter_mut().take(2) {
        let mut parts: Vec<&str> = l.split(' ').collect();
        parts[2] = "-";
        *l = parts.join(" ");
    }
    let path = tmp("missing.syn");
    std::fs::write(&path, marked.join("\n")).unwrap();
    let id = json(&[
        "identify",
        spec,
        "--syndrome",
        path.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(id["missing_outcomes"], 2);
    let txt = bin()
        .args(["identify", spec, "--syndrome", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&txt.stdout).contains("2 tests did not run"));
    // A file that stops early is refused, `-` or not.
    let cut = tmp("cut.syn");
    std::fs::write(&cut, marked[..marked.len() - 1].join("\n")).unwrap();
    let out = bin()
        .args(["identify", spec, "--syndrome", cut.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("missing") && err.contains('-'), "{err}");
    // The matching identifier needs every outcome and says so.
    let out = bin()
        .args([
            "identify",
            spec,
            "--syndrome",
            path.to_str().unwrap(),
            "--algorithm",
            "matching",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn an_exported_design_is_a_spec_for_every_command() {
    let design = tmp("design.yaml");
    let d = design.to_str().unwrap();
    let plan = json(&[
        "specs/av-stack.yaml",
        "--target-kappa",
        "2",
        "--no-validate",
        "--require",
        "gnss-pose",
        "--export-design",
        d,
        "--json",
    ]);
    let text = std::fs::read_to_string(&design).unwrap();
    assert!(text.starts_with("# The design persys-plan"), "{text}");
    assert!(text.contains("sha256 "));
    let selected: Vec<String> = plan["selected_tests"]
        .as_array()
        .expect("selected tests")
        .iter()
        .map(|t| t["name"].as_str().unwrap().to_string())
        .collect();
    let check = json(&["check", d, "--json"]);
    let exported: Vec<String> = check["tests"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap().to_string())
        .collect();
    let mut a = selected.clone();
    a.sort();
    let mut b = exported;
    b.sort();
    assert_eq!(a, b);
    let gnss = check["tests"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["name"] == "gnss-pose")
        .unwrap();
    assert_eq!(gnss["required"], true, "--require is kept");
    // Its kappa is the design's, and identify/simulate accept it.
    let k = json(&["kappa", d, "--json"]);
    assert_eq!(k["kappa"], plan["kappa"]);
    let (_, syn) = certificate_syndrome(d);
    let id = identify(d, &k, &["--syndrome", syn.to_str().unwrap(), "--json"]);
    assert_eq!(id["kappa"], k["kappa"]);
    let sim = json(&[
        "simulate",
        d,
        "--trials",
        "20",
        "--adversary",
        "worst",
        "--json",
    ]);
    for r in sim["rows"].as_array().unwrap() {
        assert_eq!(r["wrong"], 0, "{r}");
    }
    // Planning on the design again selects all of it at the same cost.
    let again = json(&[d, "--target-kappa", "2", "--no-validate", "--json"]);
    assert_eq!(again["cost"], plan["cost"]);
}

#[test]
fn exhaustive_simulation_counts_every_set_and_refuses_too_many() {
    let sim = json(&[
        "simulate",
        "specs/apollo-obstacles.yaml",
        "--all-fault-sets",
        "--faults",
        "0..3",
        "--adversary",
        "worst",
        "--json",
    ]);
    assert_eq!(sim["exhaustive"], true);
    let sizes: Vec<u64> = sim["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["trials"].as_u64().unwrap())
        .collect();
    assert_eq!(sizes, vec![1, 8, 28, 56], "C(8, f)");
    for r in sim["rows"].as_array().unwrap() {
        assert_eq!(r["wrong"], 0);
        assert_eq!(r["ambiguous"], r["partner_found"]);
    }
    let out = bin()
        .args([
            "simulate",
            "specs/av-stack.yaml",
            "--all-fault-sets",
            "--faults",
            "0..5",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--max-fault-sets") && err.contains("C(72,5)"),
        "{err}"
    );
}

#[test]
fn dropped_outcomes_never_make_a_wrong_answer_within_the_bound() {
    let sim = json(&[
        "simulate",
        "specs/apollo-localization.yaml",
        "--missing",
        "0.2",
        "--trials",
        "100",
        "--adversary",
        "worst",
        "--json",
    ]);
    assert_eq!(sim["missing"], 0.2);
    let bound = sim["bound"].as_u64().unwrap();
    for r in sim["rows"].as_array().unwrap() {
        if r["faults"].as_u64().unwrap() <= bound {
            assert_eq!(r["wrong"], 0, "{r}");
        }
        assert!(r["missing_outcomes"].as_u64().unwrap() > 0);
    }
    let out = bin()
        .args([
            "simulate",
            "specs/apollo-localization.yaml",
            "--missing",
            "1.5",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn bundled_specs_export_and_read_back_unchanged() {
    use persys_plan::spec::{export::to_yaml, Spec};
    for entry in std::fs::read_dir("specs").unwrap() {
        let path = entry.unwrap().path();
        let spec = Spec::from_path(&path).unwrap();
        let t = spec.tests().len();
        let text = to_yaml(&spec, &vec![true; t], &vec![false; t], "round trip");
        let back = Spec::from_yaml_str(&text, "export.yaml").unwrap();
        assert_eq!(
            serde_json::to_value(&back).unwrap(),
            serde_json::to_value(&spec).unwrap(),
            "{}",
            path.display()
        );
    }
}

/// The library's reusable identifier answers as `identify` does, and
/// refuses outcomes that do not match its graph.
#[test]
fn the_library_identifier_matches_identify() {
    let spec = "specs/apollo-obstacles.yaml";
    let loaded = persys_plan::analysis::Loaded::spec_bytes(
        std::fs::read(spec).unwrap(),
        spec,
        None,
        persys_plan::limits::Limits::default(),
    )
    .unwrap();
    let ident = persys_plan::analysis::Identifier::new(
        loaded.graph().clone(),
        None,
        persys_plan::analysis::Algorithm::Search,
        persys_plan::identify::IdentifySettings::default(),
    )
    .unwrap();
    let k = json(&["kappa", spec, "--alignment", "start", "--json"]);
    assert_eq!(Some(ident.kappa() as u64), k["kappa"].as_u64());
    let clean = vec![Some(false); ident.graph().edge_count()];
    let run = ident.identify(&clean).unwrap();
    assert_eq!(
        run.identification.status,
        persys_plan::identify::IdentStatus::Identified
    );
    assert!(run.identification.faulty().is_empty());
    assert!(ident.identify(&clean[1..]).is_err());
    // A syndrome built from the two arrays answers as the outcomes do, a
    // missing outcome included; a wrong length is refused the same way.
    let n = ident.graph().edge_count();
    let mut outcomes = clean.clone();
    let mut failed = vec![false; n];
    for e in (0..n).step_by(3) {
        outcomes[e] = Some(true);
        failed[e] = true;
    }
    let missing = [1, n - 1];
    for &e in &missing {
        outcomes[e] = None;
        failed[e] = false;
    }
    let by_outcomes = ident.identify(&outcomes).unwrap();
    let syndrome = ident.syndrome(failed.clone(), &missing).unwrap();
    let by_syndrome = ident.identify_syndrome(&syndrome).unwrap();
    assert_eq!(syndrome.missing_count(), 2);
    assert_eq!(by_outcomes.identification, by_syndrome.identification);
    assert_eq!(by_outcomes.identification.missing, 2);
    assert!(ident.syndrome(failed[1..].to_vec(), &[]).is_err());
}
