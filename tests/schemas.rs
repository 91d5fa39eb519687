//! The committed JSON Schemas (`schemas/`) are exactly what the document
//! structs generate, and every document the CLI prints names its schema.
//! After a deliberate change, refresh them with
//! `PERSYS_PLAN_WRITE_SCHEMAS=1 cargo test --locked schemas`.

use std::path::PathBuf;

use persys_plan::report::schema::schemas;

use crate::cli::bin;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("schemas")
}

#[test]
fn schemas_committed_are_current() {
    let write = std::env::var_os("PERSYS_PLAN_WRITE_SCHEMAS").is_some();
    let all = schemas();
    assert!(all.len() >= 12, "every document has a schema");
    let mut stale = Vec::new();
    for (stem, schema) in &all {
        let path = dir().join(format!("{stem}.schema.json"));
        let text = serde_json::to_string_pretty(schema).unwrap() + "\n";
        if write {
            std::fs::create_dir_all(dir()).unwrap();
            std::fs::write(&path, &text).unwrap();
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            stale.push(path.display().to_string());
        }
    }
    // No committed schema without a document.
    let stems: Vec<String> = all
        .iter()
        .map(|(s, _)| format!("{s}.schema.json"))
        .collect();
    for entry in std::fs::read_dir(dir()).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().to_string();
        assert!(
            stems.contains(&name),
            "schemas/{name} belongs to no document"
        );
    }
    assert!(
        stale.is_empty(),
        "stale schemas (run PERSYS_PLAN_WRITE_SCHEMAS=1 cargo test --locked schemas): {stale:?}"
    );
}

/// Each `--json` document carries the id of a committed schema, and its
/// top-level fields are the ones that schema declares.
#[test]
fn schemas_match_what_the_cli_prints() {
    let all = schemas();
    let cases: Vec<Vec<&str>> = vec![
        vec!["check", "specs/apollo-obstacles.yaml", "--json"],
        vec!["check", "--graph", "examples/data/k5.txt", "--json"],
        vec!["unroll", "specs/apollo-obstacles.yaml", "--json"],
        vec![
            "kappa",
            "specs/apollo-obstacles.yaml",
            "--json",
            "--show-syndrome",
        ],
        vec![
            "kappa",
            "specs/apollo-obstacles.yaml",
            "--sweep-steps",
            "1..2",
            "--json",
        ],
        vec![
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "2",
            "--json",
            "--validate-trials",
            "50",
        ],
        vec![
            "specs/av-stack.yaml",
            "--budget",
            "0.5",
            "--require",
            "camera_front-lidar",
            "--json",
        ],
        vec![
            "specs/apollo-obstacles.yaml",
            "--budget",
            "20",
            "--json",
            "--no-validate",
        ],
        vec!["specs/apollo-obstacles.yaml", "--pareto", "--json"],
        vec![
            "identify",
            "--graph",
            "examples/data/k5.txt",
            "--syndrome",
            "examples/data/k5.syn",
            "--json",
        ],
        vec![
            "simulate",
            "--graph",
            "examples/data/k5.txt",
            "--trials",
            "20",
            "--json",
        ],
        vec!["gen", "complete", "--nodes", "4", "--json"],
        vec!["verify", "examples/data/k5.cert.json", "--json"],
    ];
    let mut seen = std::collections::BTreeSet::new();
    let dir = crate::common::tempdir().unwrap();
    let out_dir = dir.path().display().to_string();
    let mut docs: Vec<(String, serde_json::Value)> = Vec::new();
    for args in &cases {
        let out = bin().args(args).output().unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{args:?}: not JSON ({e})"));
        docs.push((format!("{args:?}"), v));
    }
    let report = bin()
        .args([
            "report",
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "2",
            "--out",
            &out_dir,
            "--validate-trials",
            "50",
        ])
        .output()
        .unwrap();
    assert!(report.status.success());
    let text = std::fs::read_to_string(dir.path().join("report.json")).unwrap();
    docs.push(("report.json".into(), serde_json::from_str(&text).unwrap()));
    let text = std::fs::read_to_string(dir.path().join("certificate.json")).unwrap();
    docs.push((
        "certificate.json".into(),
        serde_json::from_str(&text).unwrap(),
    ));
    let risk = bin()
        .args([
            "risk",
            "examples/data/av-stack-rates.yaml",
            "--trials",
            "100",
            "--json",
        ])
        .output()
        .unwrap();
    docs.push(("risk".into(), serde_json::from_slice(&risk.stdout).unwrap()));
    let delays = bin()
        .args(["delays", "specs/av-stack.yaml", "--json"])
        .output()
        .unwrap();
    docs.push((
        "delays".into(),
        serde_json::from_slice(&delays.stdout).unwrap(),
    ));
    // Errors with --json: a spec error, a usage error, a limit.
    for args in [
        vec!["kappa", "tests/data/bad/both-directions.yaml", "--json"],
        vec![
            "kappa",
            "specs/av-stack.yaml",
            "--method",
            "fastest",
            "--json",
        ],
        vec![
            "kappa",
            "specs/av-stack.yaml",
            "--max-nodes",
            "10",
            "--json",
        ],
    ] {
        let out = bin().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        docs.push((
            format!("{args:?}"),
            serde_json::from_slice(&out.stdout).unwrap(),
        ));
    }
    // A start-up window's certificate is format 1.
    let one = dir.path().join("one.json");
    bin()
        .args([
            "kappa",
            "specs/av-stack.yaml",
            "--alignment",
            "start",
            "--certificate",
        ])
        .arg(&one)
        .assert()
        .success();
    let text = std::fs::read_to_string(&one).unwrap();
    docs.push(("one.json".into(), serde_json::from_str(&text).unwrap()));
    let text = std::fs::read_to_string("examples/data/two-rates.windows.cert.json").unwrap();
    docs.push((
        "two-rates.windows.cert.json".into(),
        serde_json::from_str(&text).unwrap(),
    ));
    for (args, v) in &docs {
        let id = v["schema"]
            .as_str()
            .unwrap_or_else(|| panic!("{args}: no schema field"));
        let (_, schema) = all
            .iter()
            .find(|(_, s)| s["$id"] == id)
            .unwrap_or_else(|| panic!("{args}: no committed schema for {id}"));
        let props = schema["properties"].as_object().unwrap();
        for key in v.as_object().unwrap().keys() {
            assert!(
                props.contains_key(key),
                "{args}: `{key}` is not in the schema of {id}"
            );
        }
        if let Some(req) = schema["required"].as_array() {
            for key in req {
                let key = key.as_str().unwrap();
                assert!(
                    v.get(key).is_some(),
                    "{args}: required `{key}` missing from {id}"
                );
            }
        }
        seen.insert(id.to_string());
    }
    assert_eq!(seen.len(), all.len(), "documents covered: {seen:?}");
}
