//! The review questions from the command line: warnings for valid but
//! suspicious specs, and where test instances sit.

use serde_json::Value;

use crate::cli::bin;

fn spec_file(name: &str, yaml: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("pp-review-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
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
        let d: Value = serde_json::from_slice(
            &bin()
                .args(["check", spec, "--json"])
                .output()
                .unwrap()
                .stdout,
        )
        .unwrap();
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
        serde_json::from_slice(
            &bin()
                .args(["unroll", p.to_str().unwrap(), "--format", "json"])
                .output()
                .unwrap()
                .stdout,
        )
        .unwrap()
    };
    let a = k(&tested);
    let b = k(&tester);
    // Default: camera@0 is never checked; at the tester every frame is.
    assert_eq!(a["edges"].as_array().unwrap().len(), 2);
    assert_eq!(b["edges"].as_array().unwrap().len(), 3);
    let check: Value = serde_json::from_slice(
        &bin()
            .args(["check", tester.to_str().unwrap(), "--json"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    assert_eq!(check["tests"][0]["instances_at"], "tester");
    assert!(check["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .all(|w| !w["message"].as_str().unwrap().contains("runs before")));
}
