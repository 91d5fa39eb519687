//! The evidence report for every bundled spec, cross-checked against the
//! `kappa` and planning commands, and stable across runs outside its
//! reproducibility section.

use serde_json::Value;

use crate::cli::{bin, json};

fn report(spec: &str, k: &str, dir: &std::path::Path) -> Value {
    let out = bin()
        .args([
            "report",
            spec,
            "--target-kappa",
            k,
            "--out",
            dir.to_str().unwrap(),
            "--validate-trials",
            "100",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.code() == Some(0),
        "{spec}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap()
}

#[test]
fn reports_agree_with_kappa_and_plan_for_every_bundled_spec() {
    for (spec, k) in [
        ("specs/apollo-obstacles.yaml", "2"),
        ("specs/apollo-localization.yaml", "2"),
        ("specs/d13-seven-units.yaml", "3"),
        ("specs/av-stack.yaml", "2"),
    ] {
        let dir = crate::common::tempdir().unwrap();
        let r = report(spec, k, dir.path());
        let kap = json(&["kappa", spec, "--json"]);
        assert_eq!(r["full"]["kappa"], kap["kappa"], "{spec}");
        // The report's windows are kappa's, window by window; its system
        // is the spec's start-up unrolling, as `kappa --alignment start`.
        assert_eq!(r["windows"]["alignment"], "every", "{spec}");
        assert_eq!(r["windows"]["full"], kap["windows"], "{spec}");
        let start = json(&["kappa", spec, "--alignment", "start", "--json"]);
        assert_eq!(r["nodes"], start["nodes"]);
        assert_eq!(r["edges"], start["edges"]);
        let plan = json(&[spec, "--target-kappa", k, "--no-validate", "--json"]);
        assert_eq!(r["design"]["cost"], plan["cost"], "{spec}");
        assert_eq!(r["design"]["kappa"], plan["kappa"], "{spec}");
        assert_eq!(r["design"]["lp_bound"], plan["lp_bound"], "{spec}");
        // The report lists the selected tests exactly as the plan does
        // (name, cost, kind, required).
        assert_eq!(
            r["design"]["selected_tests"], plan["selected_tests"],
            "{spec}"
        );
        assert_eq!(r["validation"]["passed"], true);
        for f in [
            "report.html",
            "report.md",
            "graph.dot",
            "pareto.png",
            "pareto.svg",
            "identification_within.png",
            "identification_beyond_kappa.svg",
        ] {
            assert!(dir.path().join(f).exists(), "{spec}: {f}");
        }
        let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
        assert!(html.contains("<svg"), "plots are inline");
        // The module drawing: every module's box, laid out without an
        // external program, inline and beside the report.
        let arch = std::fs::read_to_string(dir.path().join("architecture.svg")).unwrap();
        for m in r["modules"].as_array().unwrap() {
            let name = m["name"].as_str().unwrap();
            assert!(
                arch.contains(&format!(">{name}</tspan>")),
                "{spec}: {name} not drawn"
            );
        }
        assert!(html.contains("aria-label=\"") && html.contains("modules and candidate tests"));
        assert!(html.contains("<th>phase (s)</th>") && html.contains("<th>fault kind</th>"));
        assert!(
            html.contains("<figcaption>"),
            "{spec}: charts have captions"
        );
        for fetch in [
            "src=\"http",
            "href=\"http",
            "@import",
            "<script src",
            "<link",
        ] {
            assert!(
                !html.contains(fetch),
                "{spec}: the page must not fetch anything ({fetch})"
            );
        }
        let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
        assert!(md.contains("## Diagnosability and its certificates"));
        assert!(md.contains("## Windows"), "{spec}");
        assert!(
            md.contains("in any window [s, s + W) the monitor evaluates"),
            "{spec}"
        );
        let png = std::fs::read(dir.path().join("pareto.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}

#[test]
fn two_runs_differ_only_in_reproducibility() {
    let (a, b) = (
        crate::common::tempdir().unwrap(),
        crate::common::tempdir().unwrap(),
    );
    let mut ra = report("specs/apollo-obstacles.yaml", "2", a.path());
    let mut rb = report("specs/apollo-obstacles.yaml", "2", b.path());
    assert_eq!(
        ra["reproducibility"]["spec_sha256"],
        rb["reproducibility"]["spec_sha256"]
    );
    ra.as_object_mut().unwrap().remove("reproducibility");
    rb.as_object_mut().unwrap().remove("reproducibility");
    assert_eq!(ra, rb);
    let text = serde_json::to_string(&ra).unwrap();
    assert!(!text.contains("/tmp"), "no paths outside reproducibility");
}

#[test]
fn solver_versions_match_the_lock_file() {
    let lock = std::fs::read_to_string("Cargo.lock").unwrap();
    let version = |name: &str| {
        let i = lock
            .find(&format!("name = \"{name}\"\nversion = \""))
            .unwrap_or_else(|| panic!("{name} not locked"));
        let rest = &lock[i + name.len() + 19..];
        rest[..rest.find('"').unwrap()].to_string()
    };
    let s = persys_plan::report::evidence::SOLVER_VERSIONS;
    for name in ["highs-sys", "good_lp", "clarabel"] {
        assert!(
            s.contains(&version(name)),
            "{name} {} not in `{s}`",
            version(name)
        );
    }
}

/// The report's kappa claims carry the independent checker's verdict on
/// the very certificate files beside it (when python3 is on the machine),
/// and that verdict agrees with the claim.
#[test]
fn report_claims_carry_the_independent_checkers_verdict() {
    // The report runs `python3`; with PERSYS_PLAN_REQUIRE_PYTHON=1 a
    // missing interpreter fails here instead of testing the other branch.
    let has_python = crate::certificate_props::python() == Some("python3")
        || std::process::Command::new("python3")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
    let dir = crate::common::tempdir().unwrap();
    let doc = report("specs/av-stack.yaml", "2", dir.path());
    let claims = doc["claims"].as_array().unwrap();
    for (i, file) in [(0, "certificate-full.json"), (1, "certificate.json")] {
        let checks: Vec<&str> = claims[i]["checks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        let line = checks
            .iter()
            .find(|c| c.contains("tools/check_certificate.py") && c.contains(file))
            .unwrap_or_else(|| panic!("no independent check of {file}: {checks:?}"));
        let k = if i == 0 {
            doc["full"]["kappa"].as_u64()
        } else {
            doc["design"]["kappa"].as_u64()
        };
        if has_python {
            assert!(
                line.contains(&format!("VALID: kappa = {} exactly", k.unwrap())),
                "{line}"
            );
        } else {
            assert!(line.contains("not run here"), "{line}");
        }
    }
}

/// The optimality claim quotes HiGHS's own report of the last MILP, and
/// those figures agree with the design: status optimal, incumbent at the
/// design's cost, best bound at most that cost and at least the LP bound's
/// neighbourhood, closed gap.
#[test]
fn optimality_claim_quotes_the_milps_own_figures() {
    let dir = crate::common::tempdir().unwrap();
    let doc = report("specs/av-stack.yaml", "2", dir.path());
    let d = &doc["design"];
    let cost = d["cost"].as_f64().unwrap();
    let m = &d["milp"];
    assert_eq!(m["status"], "optimal");
    assert!(
        (m["objective"].as_f64().unwrap() - cost).abs() < 1e-6,
        "{m}"
    );
    let bound = m["best_bound"].as_f64().unwrap();
    assert!(
        bound <= cost + 1e-9 && bound >= d["lp_bound"].as_f64().unwrap() - 1e-6,
        "{m}"
    );
    assert!(m["gap"].as_f64().unwrap() <= 1e-9, "{m}");
    let claim = doc["claims"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| {
            c["claim"]
                .as_str()
                .unwrap()
                .starts_with("No design reaching kappa 2")
        })
        .expect("an optimality claim");
    let quoted = format!("best bound {}", persys_plan_fmt(bound));
    assert!(
        claim["checks"].as_array().unwrap().iter().any(|c| c
            .as_str()
            .unwrap()
            .contains("status optimal")
            && c.as_str().unwrap().contains(&quoted)),
        "{claim}"
    );
}

/// Costs print without trailing zeros (26, 12.5).
fn persys_plan_fmt(v: f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Every series of a chart is drawn, even where series coincide: bars at
/// 0 % and 100 % in the same category, lines on top of each other. Read
/// from the SVG's own elements: each series' colour fills a bar (or
/// strokes a line) and has its legend entry, and each bar carries its
/// value as text.
#[test]
fn charts_draw_every_series_even_when_they_coincide() {
    use persys_plan::report::plots::{to_svg, Chart, Series};
    let series = |label: &str, ys: &[f64]| Series {
        label: label.into(),
        points: ys.iter().enumerate().map(|(i, &y)| (i as f64, y)).collect(),
        dashed: false,
        markers_only: false,
    };
    let bars = Chart {
        title: "coinciding bars".into(),
        x_label: "faults".into(),
        y_label: "%".into(),
        series: vec![
            series("exact", &[100.0, 0.0]),
            series("flagged", &[100.0, 0.0]),
            series("wrong", &[0.0, 0.0]),
        ],
        integer_x: true,
        integer_y: false,
        y_range: Some((0.0, 100.0)),
        categories: Some(vec!["3".into(), "4".into()]),
    };
    // Text elements as plotters writes them: the content on its own line.
    let text = |t: &str| format!(">\n{t}\n</text>");
    let svg = to_svg(&bars).unwrap();
    // plotters writes fills as `fill="#RRGGBB"`; the palette's first three.
    for (label, color) in [
        ("exact", "#1F77B4"),
        ("flagged", "#D62728"),
        ("wrong", "#2CA02C"),
    ] {
        let rects = svg
            .match_indices("<rect")
            .filter(|(i, _)| {
                let end = svg[*i..].find("/>").map_or(svg.len(), |e| i + e);
                svg[*i..end]
                    .to_uppercase()
                    .contains(&format!("FILL=\"{color}\""))
            })
            .count();
        // Two bars and the legend's swatch.
        assert!(rects >= 3, "{label}: {rects} rects of {color}\n{svg}");
        assert!(
            svg.contains(&text(label)),
            "{label}: no legend entry\n{svg}"
        );
    }
    assert!(
        svg.matches(&text("100")).count() >= 3,
        "both 100 % bars are labelled (and the axis tick)"
    );
    assert!(
        svg.matches(&text("0")).count() >= 5,
        "the four 0 % bars are labelled (and the axis tick)"
    );
    let lines = Chart {
        categories: None,
        title: "coinciding lines".into(),
        series: vec![series("a", &[1.0, 2.0]), series("b", &[1.0, 2.0])],
        ..bars
    };
    let svg = to_svg(&lines).unwrap();
    for color in ["#1F77B4", "#D62728"] {
        let strokes = svg
            .to_uppercase()
            .matches(&format!("STROKE=\"{color}\""))
            .count();
        assert!(strokes >= 2, "{color}: the line and its legend swatch");
    }
}

/// The module drawing never takes the report down: on generated specs of
/// many shapes (with and without a design, with weak modules) it returns
/// a drawing or, where layout-rs cannot lay the graph out, nothing; and
/// every module it draws is named in it.
#[test]
fn the_module_drawing_never_panics_on_generated_specs() {
    use persys_plan::report::architecture::module_svg;
    use persys_plan::spec::Spec;
    let mut drawn = 0;
    for seed in 0..24u64 {
        let modules = 3 + (seed as usize % 10);
        let yaml =
            persys_plan::gen::full_stack_yaml(modules, 2 * modules + seed as usize % 7, 2, seed);
        let spec = Spec::from_yaml_str(&yaml, "gen.yaml").unwrap();
        let n = spec.tests().len();
        let sel: Vec<bool> = (0..n)
            .map(|i| !(i as u64 + seed).is_multiple_of(3))
            .collect();
        let weak = [spec.modules()[0].name().to_string()];
        for (s, w) in [(None, &[][..]), (Some(sel.as_slice()), &weak[..])] {
            if let Some(svg) = module_svg(&spec, s, w) {
                drawn += 1;
                for m in spec.modules() {
                    assert!(
                        svg.contains(&format!(">{}</tspan>", m.name())),
                        "seed {seed}"
                    );
                }
            }
        }
    }
    assert!(drawn >= 40, "only {drawn} of 48 drawings were laid out");
}

/// The report in a real headless browser, where one is installed: printed
/// to PDF and drawn at 800 px wide. Skipped, with a message, on a machine
/// without Chromium; `PERSYS_PLAN_REQUIRE_BROWSER=1` makes that a failure.
#[test]
fn the_report_prints_and_renders_in_a_headless_browser() {
    let browser = ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|b| {
            std::process::Command::new(b)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        });
    let Some(browser) = browser else {
        assert!(
            std::env::var("PERSYS_PLAN_REQUIRE_BROWSER").as_deref() != Ok("1"),
            "PERSYS_PLAN_REQUIRE_BROWSER=1 and no chromium runs"
        );
        eprintln!("skipped: no headless Chromium on this machine (set PERSYS_PLAN_REQUIRE_BROWSER=1 to require one)");
        return;
    };
    let dir = crate::common::tempdir().unwrap();
    report("specs/av-stack.yaml", "2", dir.path());
    let html = dir.path().join("report.html");
    let url = format!("file://{}", html.display());
    let pdf = dir.path().join("report.pdf");
    let png = dir.path().join("narrow.png");
    for args in [
        vec![
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            &format!("--print-to-pdf={}", pdf.display()),
            &url,
        ],
        vec![
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--window-size=800,3000",
            &format!("--screenshot={}", png.display()),
            &url,
        ],
    ] {
        let out = std::process::Command::new(browser)
            .args(&args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{browser} {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let pdf = std::fs::read(pdf).unwrap();
    assert!(
        pdf.starts_with(b"%PDF") && pdf.len() > 10_000,
        "the printed report"
    );
    assert!(
        std::fs::metadata(png).unwrap().len() > 10_000,
        "the narrow rendering"
    );
}

/// A report for an unreachable target has no design: the module drawing's
/// caption says every candidate is drawn alike, and speaks of no design's
/// tests or kappa (the drawing of a reachable target does).
#[test]
fn an_unreachable_report_draws_no_design() {
    let dir = crate::common::tempdir().unwrap();
    let out = bin()
        .args([
            "report",
            "specs/apollo-obstacles.yaml",
            "--target-kappa",
            "9",
            "--out",
        ])
        .arg(dir.path())
        .args(["--quiet"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for file in ["report.md", "report.html"] {
        let text = std::fs::read_to_string(dir.path().join(file)).unwrap();
        assert!(
            text.contains("every one drawn alike: no design reaches the target"),
            "{file}"
        );
        assert!(!text.contains("bold arrows are the design"), "{file}");
    }
    let reached = crate::common::tempdir().unwrap();
    report("specs/apollo-obstacles.yaml", "1", reached.path());
    let text = std::fs::read_to_string(reached.path().join("report.md")).unwrap();
    assert!(text.contains("bold arrows are the design's tests"));
    assert!(!text.contains("no design reaches the target"));
}
