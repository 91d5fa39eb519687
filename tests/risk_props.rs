//! Rates from failure probabilities (docs/theory.md §15) against
//! independent references: exact rational arithmetic, the closed form for
//! equal probabilities, and enumeration of every fault set.

use persys_plan::analysis::{risk_job, tail_probabilities, Loaded, RiskJob};
use persys_plan::graph::NodeId;
use persys_plan::identify::IdentifySettings;
use persys_plan::limits::Limits;
use persys_plan::spec::Spec;
use persys_plan::unroll::windows::{windows, WindowSettings};
use proptest::prelude::*;

/// `P(N > k)` exactly, for probabilities `a_i / 1024`: the distribution of
/// `N` as integers over `1024^n` (n <= 12 keeps them within 128 bits).
fn exact_tails(a: &[u32], kmax: usize) -> Vec<f64> {
    let n = a.len();
    let mut dist: Vec<u128> = vec![1];
    for &ai in a {
        let (p, q) = (ai as u128, 1024 - ai as u128);
        let mut next = vec![0u128; dist.len() + 1];
        for (j, &d) in dist.iter().enumerate() {
            next[j] += d * q;
            next[j + 1] += d * p;
        }
        dist = next;
    }
    let denom = 1024f64.powi(n as i32);
    (0..=kmax)
        .map(|k| {
            let num: u128 = dist.iter().skip(k + 1).sum();
            num as f64 / denom
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The recursion's tails equal the exact rational tails to
    /// floating-point relative error, however small they are.
    #[test]
    fn tails_are_exact(a in proptest::collection::vec(0u32..1024, 0..=12), kmax in 0usize..8) {
        let ps: Vec<f64> = a.iter().map(|&x| x as f64 / 1024.0).collect();
        let got = tail_probabilities(&ps, kmax);
        let want = exact_tails(&a, kmax);
        for k in 0..=kmax {
            let (g, w) = (got[k], want[k]);
            prop_assert!((g - w).abs() <= 1e-12 * w.max(1e-300) || (g == 0.0 && w == 0.0), "k {}: {} vs {} for {:?}", k, g, w, a);
        }
    }
}

#[test]
fn tails_of_a_fair_coin() {
    let t = tail_probabilities(&[0.5, 0.5, 0.5], 3);
    assert_eq!(t, vec![0.875, 0.5, 0.125, 0.0]);
}

#[test]
fn wilson_matches_a_known_interval() {
    // 10 of 100: the textbook Wilson interval [0.0552, 0.1744].
    let (lo, hi) = persys_plan::analysis::wilson95(10, 100);
    assert!(
        (lo - 0.05523).abs() < 1e-4 && (hi - 0.17437).abs() < 1e-4,
        "{lo} {hi}"
    );
    assert_eq!(persys_plan::analysis::wilson95(0, 0), (0.0, 1.0));
}

/// Equal probabilities: the binomial closed form, down to tails near
/// 1e-40, with 64 bounds.
#[test]
fn tails_match_the_binomial_closed_form() {
    for &(n, p, k) in &[
        (20usize, 1e-8f64, 4usize),
        (50, 1e-7, 5),
        (100, 1e-6, 6),
        (200, 1e-4, 10),
        (500, 0.01, 30),
        (300, 0.2, 64),
    ] {
        let got = tail_probabilities(&vec![p; n], 64);
        // Sum the terms j > k from the largest j down (all positive).
        let term = |j: usize| -> f64 {
            let mut c = 1.0f64;
            for i in 0..j {
                c = c * (n - i) as f64 / (i + 1) as f64;
            }
            c * p.powi(j as i32) * (1.0 - p).powi((n - j) as i32)
        };
        let want: f64 = (k + 1..=n).rev().map(term).sum();
        let rel = (got[k] - want).abs() / want;
        assert!(
            rel < 1e-10,
            "n {n} p {p} k {k}: {} vs {want} (rel {rel})",
            got[k]
        );
    }
    let t = tail_probabilities(&[1e-8; 20], 4)[4];
    assert!(t > 1e-37 && t < 1e-35, "{t}");
}

/// A small spec with probabilities.
fn small(rates: &[u8], tests: &[(usize, usize)], ps: &[u8]) -> String {
    let mut s = "name: r\nwindow: { steps: 1 }\nmodules:\n".to_string();
    for (i, (&r, &p)) in rates.iter().zip(ps).enumerate() {
        let hz = [10, 20][r as usize % 2];
        s += &format!(
            "  - {{ name: m{i}, rate_hz: {hz}, fault_probability: {} }}\n",
            f64::from(p) / 20.0
        );
    }
    s += "tests:\n";
    for (k, &(a, b)) in tests.iter().enumerate() {
        let (a, b) = (a % rates.len(), b % rates.len());
        if a == b {
            s += &format!("  - {{ name: t{k}, between: [m{a}, m{a}], lag: 1 }}\n");
        } else {
            s += &format!("  - {{ name: t{k}, between: [m{a}, m{b}] }}\n");
        }
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(25))]

    /// The sampled P(confidently wrong | more than T faulty) agrees with
    /// the exact figure from every fault set of every window (weighted by
    /// its probability, answered by the exact worst-case adversary),
    /// within 4.5 standard errors; and the rates are the windows' exact
    /// tails times the evaluations per window.
    #[test]
    fn beyond_the_bound_matches_enumeration(
        rates in proptest::collection::vec(0u8..2, 2..4),
        tests in proptest::collection::vec((0usize..4, 0usize..4), 2..6),
        ps in proptest::collection::vec(1u8..8, 4),
    ) {
        let text = small(&rates, &tests, &ps);
        let spec = Spec::from_yaml_str(&text, "r.yaml").unwrap();
        let loaded = Loaded::spec_bytes(text.clone().into_bytes(), "r.yaml", None, Limits::default()).unwrap();
        let job = RiskJob { trials: 3000, seed: 7, ..RiskJob::default() };
        let run = risk_job(&loaded, &job).unwrap();
        let set = windows(&spec, &Limits::default(), "r.yaml", &WindowSettings::default()).unwrap();
        let t = run.kappa;
        let mut mass = 0.0f64;
        let mut wrong = 0.0f64;
        for w in &set.windows {
            let g = w.unrolled.graph();
            let n = g.node_count();
            prop_assume!(n <= 12);
            let p: Vec<f64> = w.unrolled.nodes().iter().map(|x| spec.module(x.module).fault_probability().unwrap()).collect();
            for mask in 0u32..(1 << n) {
                if (mask.count_ones() as usize) <= t {
                    continue;
                }
                let weight: f64 = (0..n).map(|i| if mask & (1 << i) != 0 { p[i] } else { 1.0 - p[i] }).product();
                mass += weight;
                let f: Vec<NodeId> = g.node_ids().filter(|v| mask & (1 << v.index()) != 0).collect();
                let partner = persys_plan::simulate::exact_partner(g, &f, None, t, &IdentifySettings::default()).unwrap();
                if partner.is_some() {
                    wrong += weight;
                }
            }
        }
        // The rates: R(t) is the windows' tails times the evaluations per window.
        let per_window = run.evaluations_per_hour / set.windows.len() as f64;
        let rate = mass * per_window;
        prop_assert!((run.bounds[t].rate_per_hour - rate).abs() <= 1e-9 * rate.max(1e-300), "{} vs {}", run.bounds[t].rate_per_hour, rate);
        let Some(b) = run.beyond else {
            prop_assert!(mass == 0.0);
            return Ok(());
        };
        let exact = wrong / mass;
        let se = (exact * (1.0 - exact) / b.trials as f64).sqrt();
        prop_assert!((b.p_wrong - exact).abs() <= 4.5 * se + 1e-9, "sampled {} vs exact {} (se {})\n{}", b.p_wrong, exact, se, text);
        prop_assert!(b.wilson95.0 <= b.p_wrong && b.p_wrong <= b.wilson95.1);
    }
}

/// The command: figures per bound, the kappa a target needs (targets just
/// above and just below a reported rate), byte-identical JSON on one and
/// two threads, and refusals that say what is missing.
#[test]
fn risk_command_answers_and_refuses() {
    let spec = "examples/data/av-stack-rates.yaml";
    let run = |args: &[&str], threads: &str| {
        let out = crate::cli::bin()
            .env("RAYON_NUM_THREADS", threads)
            .args(["risk", spec, "--trials", "2000", "--json"])
            .args(args)
            .output()
            .unwrap();
        (out.status.code(), out.stdout)
    };
    let (code, one) = run(&[], "1");
    assert_eq!(code, Some(0));
    assert_eq!(run(&[], "2").1, one, "byte-identical across thread counts");
    let doc: serde_json::Value = serde_json::from_slice(&one).unwrap();
    let kappa = doc["kappa"].as_u64().unwrap() as usize;
    let rates: Vec<f64> = doc["bounds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["rate_per_hour"].as_f64().unwrap())
        .collect();
    assert_eq!(rates.len(), kappa + 3);
    assert!(rates.windows(2).all(|w| w[1] <= w[0]));
    let r = rates[kappa];
    for (target, want) in [(r * 1.01, kappa), (r * 0.99, kappa + 1)] {
        let t = format!("{target:e}");
        let (_, out) = run(&["--target-rate", &t], "2");
        let d: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert_eq!(d["kappa_needed"].as_u64(), Some(want as u64), "target {t}");
    }
    assert!(doc["beyond"]["wilson95"][1].as_f64().unwrap() > 0.0);
    assert!(doc["assumptions"][0]
        .as_str()
        .unwrap()
        .contains("independently"));
    // Without probabilities: refused with a hint; a bad probability is
    // located.
    let out = crate::cli::bin()
        .args(["risk", "specs/av-stack.yaml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("fault_probability"), "{err}");
    let dir = crate::common::tempdir().unwrap();
    let bad = dir.path().join("bad.yaml");
    std::fs::write(
        &bad,
        "name: b\nwindow: { steps: 1 }\nmodules:\n  - { name: a, rate_hz: 10, fault_probability: 1.5 }\n",
    )
    .unwrap();
    let out = crate::cli::bin().args(["risk"]).arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(":4:") && err.contains("`fault_probability`"),
        "{err}"
    );
    // The planner takes the rate and says which kappa it chose.
    let out = crate::cli::bin()
        .args([
            spec,
            "--target-rate",
            &format!("{:e}", r * 1.01),
            "--no-validate",
            "--json",
        ])
        .output()
        .unwrap();
    let d: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(d["target_kappa"].as_u64(), Some(kappa as u64));
    assert_eq!(d["target_rate"]["kappa"].as_u64(), Some(kappa as u64));
}
