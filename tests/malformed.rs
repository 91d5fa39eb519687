//! Every file in tests/data/bad/ must give exit code 2 and a located message
//! naming the file, never a panic. Each case's first line is a comment
//! `# expect: FRAGMENT` (for non-YAML cases, a sibling `.expect` file).

use std::path::Path;

use crate::cli::bin;

/// Every fragment the message must contain: each `# expect:` line of the
/// case (or each line of its `.expect` file).
fn expectations(path: &Path) -> Vec<String> {
    let side = path.with_extension("expect");
    let found: Vec<String> = if side.exists() {
        std::fs::read_to_string(side)
            .unwrap()
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .map(str::to_string)
            .collect()
    } else {
        let text = std::fs::read(path).unwrap();
        String::from_utf8_lossy(&text)
            .lines()
            .filter_map(|l| l.strip_prefix("# expect:"))
            .map(|l| l.trim().to_string())
            .collect()
    };
    assert!(!found.is_empty(), "{} lacks an expect line", path.display());
    found
}

#[test]
fn bad_inputs_exit_2_with_a_located_message() {
    let dir = Path::new("tests/data/bad");
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    let mut checked = 0;
    for path in entries {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let args: Vec<String> = match ext {
            "yaml" => vec!["check".into(), path.display().to_string()],
            "txt" => vec!["check".into(), "--graph".into(), path.display().to_string()],
            "syn" => vec![
                "identify".into(),
                "--graph".into(),
                "tests/data/ok/k5.txt".into(),
                "--syndrome".into(),
                path.display().to_string(),
            ],
            _ => continue,
        };
        let wants = expectations(&path);
        let out = bin().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {stderr}", path.display());
        assert!(!stderr.contains("panicked"), "{}: {stderr}", path.display());
        assert!(
            stderr.contains(&path.display().to_string()),
            "{}: message must name the file: {stderr}",
            path.display()
        );
        for want in &wants {
            assert!(
                stderr.contains(want.as_str()),
                "{}: expected `{want}` in: {stderr}",
                path.display()
            );
        }
        checked += 1;
    }
    assert!(checked >= 40, "only {checked} bad inputs");
}

#[test]
fn the_good_syndrome_of_the_corpus_is_accepted() {
    bin()
        .args([
            "identify",
            "--graph",
            "tests/data/ok/k5.txt",
            "--syndrome",
            "tests/data/ok/k5-p1-faulty.syn",
        ])
        .assert()
        .success()
        .stdout(predicates::str::contains("faulty: p1"));
}

/// Inputs too large to commit, generated here: a 50 MB line in each format,
/// and graphs beyond the limits given on the command line.
#[test]
fn huge_generated_inputs_are_refused_cleanly() {
    let dir = crate::common::tempdir().unwrap();
    let long = "x".repeat(50 * 1024 * 1024);
    let nul = "\0\0\0";
    let cases: Vec<(&str, String, Vec<&str>, &str)> = vec![
        (
            "line.yaml",
            format!("name: {long}\nmodules:\n  - {{ name: a }}\n"),
            vec!["check"],
            "at most 128 are allowed",
        ),
        (
            "line.txt",
            format!("a {long} c\n"),
            vec!["check", "--graph"],
            "third token",
        ),
        (
            "line2.txt",
            format!("{long} b\n{long}x c d\n"),
            vec!["check", "--graph"],
            "at most 128 are allowed",
        ),
        (
            "nul.txt",
            format!("a b\n{nul} a\n"),
            vec!["check", "--graph"],
            "U+0000",
        ),
    ];
    for (name, text, args, want) in &cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let mut a: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        a.push(p.display().to_string());
        let out = bin().args(&a).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        assert!(
            stderr.contains(want),
            "{name}: expected `{want}` in: {stderr}"
        );
        assert!(
            stderr.contains(&p.display().to_string()),
            "{name}: the message must name the file: {stderr}"
        );
        assert!(
            stderr.len() < 4000,
            "{name}: the message must fit a screen, got {} bytes",
            stderr.len()
        );
    }
    // Limits from the command line.
    let p = dir.path().join("ring.txt");
    let ring: String = (0..1000)
        .map(|i| format!("n{i} n{}\n", (i + 1) % 1000))
        .collect();
    std::fs::write(&p, ring).unwrap();
    bin()
        .args([
            "check",
            "--graph",
            p.to_str().unwrap(),
            "--max-nodes",
            "100",
        ])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--max-nodes"));
    bin()
        .args(["check", "--graph", p.to_str().unwrap(), "--max-edges", "10"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--max-edges"));
    bin()
        .args(["check", "specs/av-stack.yaml", "--steps", "1000000"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--max-nodes"));
    bin()
        .args([
            "kappa",
            "--graph",
            p.to_str().unwrap(),
            "--method",
            "hakimi",
        ])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("at most 64 nodes"));
}

/// Valid but hostile: cycles of lagged tests, a module testing itself at
/// every lag, a window of one execution. They must simply work.
#[test]
fn hostile_but_valid_specs_work() {
    let dir = crate::common::tempdir().unwrap();
    let specs = [
        "name: cycle\nwindow: { steps: 4 }\nmodules:\n  - { name: a, rate_hz: 10 }\n  - { name: b, rate_hz: 10 }\n  - { name: c, rate_hz: 10 }\ntests:\n  - { name: ab, tester: a, tested: b, lag: 1 }\n  - { name: bc, tester: b, tested: c, lag: 1 }\n  - { name: ca, tester: c, tested: a, lag: 1 }\n",
        "name: lags\nwindow: { steps: 6 }\nmodules:\n  - { name: a, rate_hz: 10 }\ntests:\n  - { name: l1, between: [a, a], lag: 1 }\n  - { name: l2, between: [a, a], lag: 2 }\n  - { name: l9, between: [a, a], lag: 9 }\n",
        "name: tiny\nwindow: { seconds: 0.001 }\nmodules:\n  - { name: a, rate_hz: 10 }\n",
    ];
    for (i, s) in specs.iter().enumerate() {
        let p = dir.path().join(format!("s{i}.yaml"));
        std::fs::write(&p, s).unwrap();
        let ps = p.to_str().unwrap();
        bin().args(["check", ps]).assert().success();
        bin().args(["kappa", ps]).assert().success();
        let out = bin()
            .args([ps, "--target-kappa", "1", "--no-validate"])
            .output()
            .unwrap();
        assert!(matches!(out.status.code(), Some(0) | Some(1)), "{s}");
    }
}

/// A value of the wrong type names its field and what it takes; a write
/// failure says it could not write.
#[test]
fn wrong_types_name_the_field_and_writes_say_write() {
    let dir = crate::common::tempdir().unwrap();
    for (body, needle) in [
        ("modules:\n  - { name: a, rate_hz: \"four\" }\n", "`rate_hz` must be a number"),
        (
            "modules:\n  - { name: a, rate_hz: 10 }\ntests:\n  - { name: t, between: [a, a], lag: 1, cost: [4] }\n",
            "`cost` must be a number",
        ),
        (
            "modules:\n  - { name: a, rate_hz: 10 }\ntests:\n  - { name: t, between: a, lag: 1 }\n",
            "`between` must be a list of two module names",
        ),
    ] {
        let p = dir.path().join("s.yaml");
        std::fs::write(&p, format!("name: x\nwindow: {{ steps: 1 }}\n{body}")).unwrap();
        let out = crate::cli::bin().args(["check"]).arg(&p).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{body}: {err}");
    }
    let out = crate::cli::bin()
        .args([
            "kappa",
            "specs/apollo-obstacles.yaml",
            "--certificate",
            "/proc/no/x.json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot write") && !err.contains("cannot read"),
        "{err}"
    );
}

/// With `--json`, an error is a document on stdout naming the file, the
/// line and column, the field and the exit code; the text stays on stderr.
#[test]
fn errors_with_json_are_documents() {
    let out = bin()
        .args(["kappa", "tests/data/bad/both-directions.yaml", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["schema"], "persys-plan/error/1");
    assert_eq!(v["origin"], "tests/data/bad/both-directions.yaml");
    assert_eq!(v["exit_code"], 2);
    assert!(v["line"].as_u64().unwrap() > 0 && v["column"].as_u64().unwrap() > 0);
    assert_eq!(v["field"], "between");
    assert!(v["message"]
        .as_str()
        .unwrap()
        .contains("`between` and `tester`"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("error:"));
    // A limit names its flag as the field, and the hint raises it.
    let out = bin()
        .args([
            "kappa",
            "specs/av-stack.yaml",
            "--max-nodes",
            "10",
            "--json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["field"], "--max-nodes");
    assert!(v["hint"].as_str().unwrap().contains("--max-nodes "), "{v}");
    // Without --json, stdout stays empty.
    let out = bin()
        .args(["kappa", "tests/data/bad/both-directions.yaml"])
        .output()
        .unwrap();
    assert!(out.stdout.is_empty());
}
