//! No input panics: arbitrary bytes into every reader, and arbitrary YAML
//! documents built from the spec vocabulary (so they reach validation and
//! unrolling, not just the parser).

use persys_plan::graph::edgelist::parse_edge_list;
use persys_plan::identify::parse_syndrome;
use persys_plan::limits::Limits;
use persys_plan::spec::Spec;
use proptest::prelude::*;

fn small() -> Limits {
    Limits {
        max_nodes: 3_000,
        max_edges: 30_000,
    }
}

/// Scalars a spec could contain, including hostile ones.
fn scalar() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("1e400".to_string()),
        Just(".nan".to_string()),
        Just(".inf".to_string()),
        Just("-.inf".to_string()),
        Just("true".to_string()),
        Just("null".to_string()),
        Just("~".to_string()),
        Just("\"\"".to_string()),
        Just("a@1".to_string()),
        (0u32..200).prop_map(|n| n.to_string()),
        (0.0f64..100.0).prop_map(|x| format!("{x}")),
        "[a-z]{1,3}".prop_map(|s| s),
    ]
}

fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("name"),
        Just("rate_hz"),
        Just("phase_s"),
        Just("tester"),
        Just("tested"),
        Just("between"),
        Just("lag"),
        Just("cost"),
        Just("required"),
        Just("kind"),
        Just("steps"),
        Just("seconds"),
        Just("bogus"),
    ]
    .prop_map(str::to_string)
}

fn entry() -> impl Strategy<Value = String> {
    proptest::collection::vec(
        (
            key(),
            prop_oneof![scalar(), "\\[[a-c], [a-c]\\]".prop_map(|s| s)],
        ),
        0..5,
    )
    .prop_map(|kv| {
        let body: Vec<String> = kv.into_iter().map(|(k, v)| format!("{k}: {v}")).collect();
        format!("{{ {} }}", body.join(", "))
    })
}

fn document() -> impl Strategy<Value = String> {
    (
        proptest::option::of(scalar()),
        proptest::option::of(entry()),
        proptest::collection::vec(entry(), 0..5),
        proptest::collection::vec(entry(), 0..6),
        proptest::collection::vec("[a-c]", 0..4),
    )
        .prop_map(|(name, window, modules, tests, module_names)| {
            let mut s = String::new();
            if let Some(n) = name {
                s += &format!("name: {n}\n");
            }
            if let Some(w) = window {
                s += &format!("window: {w}\n");
            }
            s += "modules:\n";
            for n in &module_names {
                s += &format!("  - {{ name: {n}, rate_hz: 10 }}\n");
            }
            for m in modules {
                s += &format!("  - {m}\n");
            }
            s += "tests:\n";
            for t in tests {
                s += &format!("  - {t}\n");
            }
            s
        })
}

/// A valid spec (modules `a`, `b`, `c` at small rates, a few tests between
/// them), with a random entry appended as a module or a test half the
/// time: mostly valid documents, some refused.
fn near_valid() -> impl Strategy<Value = String> {
    (
        1u8..4,
        proptest::collection::vec(prop_oneof![Just(5), Just(10), Just(20)], 3),
        proptest::collection::vec((0usize..3, 0usize..3, 0u8..2), 1..6),
        proptest::option::weighted(0.5, (any::<bool>(), entry())),
    )
        .prop_map(|(steps, rates, tests, extra)| {
            let names = ["a", "b", "c"];
            let mut s = format!("name: nv\nwindow: {{ steps: {steps} }}\nmodules:\n");
            for (n, r) in names.iter().zip(&rates) {
                s += &format!("  - {{ name: {n}, rate_hz: {r} }}\n");
            }
            if let Some((true, e)) = &extra {
                s += &format!("  - {e}\n");
            }
            s += "tests:\n";
            for (i, &(x, y, lag)) in tests.iter().enumerate() {
                let lag = if x == y { lag.max(1) } else { lag };
                s += &format!(
                    "  - {{ name: t{i}, between: [{}, {}], lag: {lag} }}\n",
                    names[x], names[y]
                );
            }
            if let Some((false, e)) = &extra {
                s += &format!("  - {e}\n");
            }
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = Spec::from_yaml_bytes(&bytes, "x.yaml");
        let _ = parse_edge_list(&bytes, "x.txt", &small());
        let g = crate::common::complete(4);
        let _ = parse_syndrome(&bytes, "x.syn", &g);
    }

    #[test]
    fn arbitrary_text_lines_never_panic(lines in proptest::collection::vec("[a-c0-2 #\\t@]{0,12}", 0..20)) {
        let text = lines.join("\n");
        let _ = Spec::from_yaml_str(&text, "x.yaml");
        match parse_edge_list(text.as_bytes(), "x.txt", &small()) {
            Ok(g) => {
                let r = persys_plan::kappa::kappa(&g).unwrap();
                prop_assert!(r.witness().verify(&g));
            }
            Err(e) => prop_assert!(e.to_string().starts_with("x.txt"), "{}", e),
        }
        let g = crate::common::complete(3);
        let _ = parse_syndrome(text.as_bytes(), "x.syn", &g);
    }

    #[test]
    fn arbitrary_spec_documents_never_panic(doc in prop_oneof![document(), near_valid()]) {
        match Spec::from_yaml_str(&doc, "x.yaml")
            .and_then(|spec| persys_plan::unroll::unroll(&spec, &small(), "x.yaml"))
        {
            Ok(u) => {
                let r = persys_plan::kappa::kappa(u.graph()).unwrap();
                prop_assert!(r.witness().verify(u.graph()));
            }
            // Refused input names its origin and says why.
            Err(e) => prop_assert!(e.to_string().starts_with("x.yaml") && e.message.len() > 3, "{}", e),
        }
    }
}

/// The generators above reach the kappa assertions often, not only the
/// error path: most generated edge lists and spec documents are valid.
#[test]
fn the_generators_reach_the_kappa_checks() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let mut valid = 0;
    for _ in 0..200 {
        let doc = prop_oneof![document(), near_valid()]
            .new_tree(&mut runner)
            .unwrap()
            .current();
        let ok = Spec::from_yaml_str(&doc, "x.yaml")
            .and_then(|spec| persys_plan::unroll::unroll(&spec, &small(), "x.yaml"))
            .is_ok();
        valid += usize::from(ok);
    }
    assert!(valid >= 50, "only {valid} of 200 generated specs are valid");
}
