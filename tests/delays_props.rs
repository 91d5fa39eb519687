//! Decision delays (docs/theory.md §15) against brute force: detection by
//! enumerating the fault sets that leave every test passing, identification
//! by enumerating the pairs of consistent sets, window by window.

use std::collections::BTreeMap;

use persys_plan::analysis::{delays_job, DelaysJob, Loaded};
use persys_plan::graph::{DiagGraph, NodeId};
use persys_plan::limits::Limits;
use persys_plan::spec::Spec;
use persys_plan::unroll::windows::{windows, WindowSettings};
use proptest::prelude::*;

/// Subsets of `0..n` of size at most `k`, as sorted vectors.
fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = vec![vec![]];
    for size in 1..=k.min(n) {
        let mut idx: Vec<usize> = (0..size).collect();
        loop {
            out.push(idx.clone());
            let mut i = size;
            while i > 0 && idx[i - 1] == n - size + i - 1 {
                i -= 1;
            }
            if i == 0 {
                break;
            }
            idx[i - 1] += 1;
            for j in i..size {
                idx[j] = idx[j - 1] + 1;
            }
        }
    }
    out
}

/// Some fault set of at most `k` containing `v` fails no test.
fn undetectable(g: &DiagGraph, v: usize, k: usize) -> bool {
    subsets(g.node_count(), k).into_iter().any(|f| {
        f.contains(&v)
            && f.iter().all(|&u| {
                g.testers(g.node_ids().nth(u).unwrap())
                    .iter()
                    .all(|&t| f.contains(&(t as usize)))
            })
    })
}

/// Some two fault sets of at most `k` share a syndrome and differ on `v`.
fn unsettled(g: &DiagGraph, v: usize, k: usize) -> bool {
    let sets = subsets(g.node_count(), k);
    let ids: Vec<NodeId> = g.node_ids().collect();
    for a in &sets {
        for b in &sets {
            if a.contains(&v) == b.contains(&v) {
                continue;
            }
            let share = g.edges().iter().all(|&(u, w)| {
                let (u, w) = (u as usize, w as usize);
                if a.contains(&u) || b.contains(&u) {
                    return true;
                }
                a.contains(&w) == b.contains(&w)
            });
            if share {
                let _ = &ids;
                return true;
            }
        }
    }
    false
}

fn spec_text(rates: &[u8], tests: &[(usize, usize, bool)], steps: u8) -> String {
    let mut s = format!("name: d\nwindow: {{ steps: {steps} }}\nmodules:\n");
    for (i, &r) in rates.iter().enumerate() {
        let hz = [10, 20][r as usize % 2];
        s += &format!(
            "  - {{ name: m{i}, rate_hz: {hz}, phase_s: {} }}\n",
            0.01 * i as f64
        );
    }
    s += "tests:\n";
    for (k, &(a, b, sym)) in tests.iter().enumerate() {
        let (a, b) = (a % rates.len(), b % rates.len());
        let body = if a == b {
            format!("between: [m{a}, m{a}], lag: 1")
        } else if sym {
            format!("between: [m{a}, m{b}]")
        } else {
            format!("tester: m{a}, tested: m{b}, instances: tester")
        };
        s += &format!("  - {{ name: t{k}, {body} }}\n");
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn delays_match_brute_force(
        rates in proptest::collection::vec(0u8..2, 2..4),
        tests in proptest::collection::vec((0usize..4, 0usize..4, any::<bool>()), 2..8),
        steps in 1u8..3,
        bound in 0usize..3,
    ) {
        let text = spec_text(&rates, &tests, steps);
        let spec = Spec::from_yaml_str(&text, "d.yaml").unwrap();
        let loaded = Loaded::spec_bytes(text.clone().into_bytes(), "d.yaml", None, Limits::default()).unwrap();
        let set = windows(&spec, &Limits::default(), "d.yaml", &WindowSettings::default()).unwrap();
        prop_assume!(set.windows.iter().all(|w| w.unrolled.graph().node_count() <= 12));
        let run = delays_job(&loaded, &DelaysJob { bound: Some(bound), ..DelaysJob::default() }).unwrap();
        let h = set.hyperperiod_s.unwrap();
        let w = set.window_s.unwrap();
        // (module, k mod count) -> least detection and identification delay.
        let mut det: BTreeMap<(usize, u64), Option<f64>> = BTreeMap::new();
        let mut ide: BTreeMap<(usize, u64), Option<f64>> = BTreeMap::new();
        for win in &set.windows {
            let g = win.unrolled.graph();
            for (i, n) in win.unrolled.nodes().iter().enumerate() {
                let m = n.module.index();
                let count = (spec.modules()[m].rate_hz().unwrap() * h).round() as u64;
                let key = (m, u64::from(n.index) % count);
                let delay = win.offset_s + w - n.time_s.unwrap();
                let d = det.entry(key).or_insert(None);
                if !undetectable(g, i, bound) && d.is_none_or(|x| delay < x) {
                    *d = Some(delay);
                }
                let e = ide.entry(key).or_insert(None);
                if !unsettled(g, i, bound) && e.is_none_or(|x| delay < x) {
                    *e = Some(delay);
                }
            }
        }
        for (mi, row) in run.modules.iter().enumerate() {
            let worst = |map: &BTreeMap<(usize, u64), Option<f64>>| -> Option<f64> {
                let mine: Vec<Option<f64>> = map.iter().filter(|((m, _), _)| *m == mi).map(|(_, v)| *v).collect();
                if mine.iter().any(Option::is_none) {
                    None
                } else {
                    mine.into_iter().flatten().max_by(f64::total_cmp)
                }
            };
            let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
                (Some(x), Some(y)) => (x - y).abs() < 1e-6,
                (None, None) => true,
                _ => false,
            };
            prop_assert!(close(row.identification_s, worst(&ide)), "{}: identification {:?} vs {:?}\n{}", row.module, row.identification_s, worst(&ide), text);
            prop_assert!(close(row.detection_s, worst(&det)), "{}: detection {:?} vs {:?}\n{}", row.module, row.detection_s, worst(&det), text);
            if row.identification_s.is_none() {
                prop_assert!(row.never_reason.is_some());
            }
        }
    }
}

/// Budgets: an FTTI just above the identification delay plus the reaction
/// passes, just below misses (exit 1); `check` warns about an FTTI shorter
/// than the module's period.
#[test]
fn budgets_pass_just_above_and_miss_just_below() {
    let dir = crate::common::tempdir().unwrap();
    let base = std::fs::read_to_string("specs/av-stack.yaml").unwrap();
    let run = |ftti: f64| {
        let text = format!(
            "monitor: {{ rate_hz: 10, phase_s: 0.05, reaction_s: 0.02 }}\n{}",
            base.replace(
                "  - { name: imu, rate_hz: 100 }",
                &format!("  - {{ name: imu, rate_hz: 100, ftti_s: {ftti} }}"),
            )
        );
        let p = dir.path().join(format!("s{ftti}.yaml"));
        std::fs::write(&p, text).unwrap();
        let out = crate::cli::bin()
            .args(["delays", p.to_str().unwrap(), "--json"])
            .output()
            .unwrap();
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (out.status.code(), doc, p)
    };
    let (_, doc, _) = run(1.0);
    let imu = doc["modules"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "imu")
        .unwrap()
        .clone();
    let need = imu["identification_s"].as_f64().unwrap() + 0.02;
    let (code, doc, _) = run(need + 1e-4);
    assert_eq!(code, Some(0), "{doc}");
    let (code, doc, p) = run(need - 1e-4);
    assert_eq!(code, Some(1), "{doc}");
    assert_eq!(doc["passes"], false);
    let (code, _, _) = run(0.005);
    assert_eq!(code, Some(1));
    let out = crate::cli::bin().args(["check"]).arg(&p).output().unwrap();
    let _ = out;
    let short = dir.path().join("s0.005.yaml");
    let out = crate::cli::bin()
        .args(["check"])
        .arg(&short)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("shorter than its period"), "{text}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(30))]

    /// `--max-delay`: the planner's design is the cheapest meeting the
    /// deadline policy's requirements (every subset tried, each execution's
    /// own kappa recomputed by enumeration), and it meets every FTTI.
    #[test]
    fn max_delay_designs_are_optimal_and_meet_their_fttis(
        rates in proptest::collection::vec(0u8..2, 2..4),
        tests in proptest::collection::vec((0usize..4, 0usize..4, any::<bool>()), 2..7),
        ftti_tenths in 1u8..6,
        bound in 1usize..3,
    ) {
        let base = spec_text(&rates, &tests, 2);
        let text = base.replacen("  - { name: m0, rate_hz: ", &format!("  - {{ name: m0, ftti_s: {}, rate_hz: ", f64::from(ftti_tenths) / 10.0), 1);
        let spec = Spec::from_yaml_str(&text, "d.yaml").unwrap();
        let limits = Limits::default();
        let set = windows(&spec, &limits, "d.yaml", &WindowSettings::default()).unwrap();
        prop_assume!(set.windows.iter().all(|w| w.unrolled.graph().node_count() <= 12));
        let list: Vec<(f64, &persys_plan::unroll::UnrolledGraph)> = set.windows.iter().map(|w| (w.offset_s, &w.unrolled)).collect();
        let Ok(reqs) = persys_plan::analysis::deadline_requirements(&spec, &list, set.window_s.unwrap(), set.hyperperiod_s) else {
            return Ok(());
        };
        let graphs: Vec<&persys_plan::unroll::UnrolledGraph> = set.windows.iter().map(|w| &w.unrolled).collect();
        let planner = persys_plan::plan::Planner::over_windows(&spec, graphs, &persys_plan::plan::PlanSettings::new()).unwrap();
        let mut planner = planner.only_local_requirements(reqs.clone());
        let feasible = planner.unmet_local_requirements(bound).is_empty();
        // Exhaustive: the cheapest subset settling every requirement.
        let t = spec.tests().len();
        let mut best: Option<f64> = None;
        for mask in 0u32..(1 << t) {
            let sel: Vec<bool> = (0..t).map(|k| mask & (1 << k) != 0).collect();
            let ok = reqs.iter().all(|&(w, v)| {
                let g = set.windows[w].unrolled.design_graph(&sel);
                persys_plan::kappa::local::local_kappa_brute(&g, v).unwrap() >= bound
            });
            if ok {
                let cost: f64 = (0..t).filter(|&k| sel[k]).map(|k| spec.tests()[k].cost()).sum();
                if best.is_none_or(|b| cost < b - 1e-9) {
                    best = Some(cost);
                }
            }
        }
        prop_assert_eq!(feasible, best.is_some());
        if !feasible {
            return Ok(());
        }
        let out = planner.plan(bound).unwrap();
        let cost = out.cost().unwrap();
        prop_assert!((cost - best.unwrap()).abs() < 1e-6, "planner {} vs exhaustive {:?}\n{}", cost, best, text);
        // The design meets m0's FTTI.
        let sel = out.design().unwrap().selection(t);
        let loaded = Loaded::spec_bytes(text.clone().into_bytes(), "d.yaml", None, limits).unwrap();
        let run = delays_job(&loaded, &DelaysJob { bound: Some(bound), selection: Some(sel), ..DelaysJob::default() }).unwrap();
        prop_assert!(run.modules[0].budget.unwrap().passes, "{:?}\n{}", run.modules[0], text);
        // Robust, as the main job builds it (`--robust --max-delay`): the
        // cheapest design that still settles every requirement after
        // losing any one of its tests.
        let meets = |sel: &[bool]| reqs.iter().all(|&(w, v)| {
            let g = set.windows[w].unrolled.design_graph(sel);
            persys_plan::kappa::local::local_kappa_brute(&g, v).unwrap() >= bound
        });
        let mut robust_best: Option<f64> = None;
        for mask in 0u32..(1 << t) {
            let sel: Vec<bool> = (0..t).map(|k| mask & (1 << k) != 0).collect();
            let cost: f64 = (0..t).filter(|&k| sel[k]).map(|k| spec.tests()[k].cost()).sum();
            if robust_best.is_some_and(|b| cost >= b - 1e-9) || !meets(&sel) {
                continue;
            }
            let keeps = (0..t).filter(|&k| sel[k]).all(|k| {
                let mut w = sel.clone();
                w[k] = false;
                meets(&w)
            });
            if keeps {
                robust_best = Some(cost);
            }
        }
        let graphs: Vec<&persys_plan::unroll::UnrolledGraph> = set.windows.iter().map(|w| &w.unrolled).collect();
        let mut robust = persys_plan::plan::Planner::over_windows(&spec, graphs, &persys_plan::plan::PlanSettings::new())
            .unwrap()
            .robust()
            .only_local_requirements(reqs.clone());
        let out = robust.plan(bound).unwrap();
        match robust_best {
            Some(b) => {
                let cost = out.cost().unwrap_or(f64::NAN);
                prop_assert!((cost - b).abs() < 1e-6, "robust planner {:?} vs exhaustive {}\n{}", out.status(), b, text);
            }
            None => prop_assert_eq!(out.status(), persys_plan::plan::PlanStatus::Unreachable, "{}", text),
        }
    }
}
