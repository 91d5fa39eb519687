//! The windows a running monitor evaluates, against an independent
//! construction: the window `[s, s + W)` of a spec is the start-up window
//! of the same spec with every phase shifted by `-s` modulo its period.

use std::collections::BTreeSet;

use persys_plan::kappa::kappa;
use persys_plan::limits::Limits;
use persys_plan::spec::Spec;
use persys_plan::unroll::windows::{windows, Alignment, WindowSettings};
use persys_plan::unroll::{unroll, UnrolledGraph};
use proptest::prelude::*;

const HZ: [f64; 5] = [5.0, 10.0, 20.0, 25.0, 50.0];

#[derive(Clone, Debug)]
struct Raw {
    modules: Vec<(usize, u8, bool)>,
    steps: u8,
    tests: Vec<(usize, usize, bool, u8, bool)>,
}

fn yaml(raw: &Raw, phases: &[f64]) -> String {
    let mut s = format!("name: w\nwindow: {{ steps: {} }}\nmodules:\n", raw.steps);
    for (i, &(r, _, persistent)) in raw.modules.iter().enumerate() {
        let fault = if persistent {
            ", fault: persistent"
        } else {
            ""
        };
        s += &format!(
            "  - {{ name: m{i}, rate_hz: {}, phase_s: {}{fault} }}\n",
            HZ[r], phases[i]
        );
    }
    s += "tests:\n";
    let n = raw.modules.len();
    for (k, &(a, b, sym, lag, at_tester)) in raw.tests.iter().enumerate() {
        let (a, b) = (a % n, b % n);
        let lag = if a == b { lag.max(1) } else { lag };
        let dir = if sym {
            format!("between: [m{a}, m{b}]")
        } else {
            format!("tester: m{a}, tested: m{b}")
        };
        let inst = if at_tester { ", instances: tester" } else { "" };
        s += &format!("  - {{ name: t{k}, {dir}, lag: {lag}{inst} }}\n");
    }
    s
}

fn raw() -> impl Strategy<Value = Raw> {
    (
        proptest::collection::vec((0usize..5, 0u8..8, proptest::bool::weighted(0.2)), 1..5),
        1u8..4,
        proptest::collection::vec(
            (
                0usize..5,
                0usize..5,
                any::<bool>(),
                0u8..3,
                proptest::bool::weighted(0.2),
            ),
            0..9,
        ),
    )
        .prop_map(|(modules, steps, tests)| Raw {
            modules,
            steps,
            tests,
        })
}

/// Phases: eighths of a period (so executions of different modules often
/// coincide, the case that makes windows differ).
fn phases(raw: &Raw) -> Vec<f64> {
    raw.modules
        .iter()
        .map(|&(r, ph, _)| f64::from(ph) / 8.0 / HZ[r])
        .collect()
}

/// Edges of a graph by the executions' (module, time) rather than names.
fn edges_by_time(u: &UnrolledGraph, shift: f64) -> BTreeSet<((u32, i64), (u32, i64))> {
    let key = |i: u32| {
        let n = &u.nodes()[i as usize];
        let t = n.time_s.map_or(-1, |t| ((t + shift) * 1e6).round() as i64);
        (n.module.index() as u32, t)
    };
    u.graph()
        .edges()
        .iter()
        .map(|&(a, b)| (key(a), key(b)))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    /// Every window equals the start-up window of the phase-shifted spec
    /// (same executions by time, same edges), kappa over every window is
    /// the least of theirs, and the window at offset 0 is the start-up
    /// unrolling itself.
    #[test]
    fn every_window_is_a_shifted_start_up_window(raw in raw()) {
        let ph = phases(&raw);
        let text = yaml(&raw, &ph);
        let spec = Spec::from_yaml_str(&text, "w.yaml").unwrap();
        let limits = Limits::default();
        let set = windows(&spec, &limits, "w.yaml", &WindowSettings::default()).unwrap();
        let start = unroll(&spec, &limits, "w.yaml").unwrap();
        let first = &set.windows[0];
        prop_assert_eq!(first.offset_s, 0.0);
        prop_assert_eq!(first.unrolled.graph().names(), start.graph().names());
        prop_assert_eq!(first.unrolled.graph().edges(), start.graph().edges());
        let only = windows(&spec, &limits, "w.yaml", &WindowSettings { alignment: Some(Alignment::Start), ..WindowSettings::default() }).unwrap();
        prop_assert_eq!(only.windows.len(), 1);
        let h = set.hyperperiod_s.unwrap();
        for w in &set.windows {
            let s = w.offset_s;
            prop_assert!((0.0..h).contains(&s));
            let shifted: Vec<f64> = raw
                .modules
                .iter()
                .zip(&ph)
                .map(|(&(r, _, _), &p)| {
                    let period = 1.0 / HZ[r];
                    let x = (p - s).rem_euclid(period);
                    if period - x < 1e-9 { 0.0 } else { x }
                })
                .collect();
            let other = Spec::from_yaml_str(&yaml(&raw, &shifted), "s.yaml").unwrap();
            let reference = unroll(&other, &limits, "s.yaml").unwrap();
            prop_assert_eq!(w.unrolled.graph().node_count(), reference.graph().node_count(), "offset {}\n{}", s, text);
            prop_assert_eq!(edges_by_time(&w.unrolled, -s), edges_by_time(&reference, 0.0), "offset {}\n{}", s, text);
            let k = kappa(w.unrolled.graph()).unwrap().kappa();
            prop_assert_eq!(k, kappa(reference.graph()).unwrap().kappa());
        }
        // Between two consecutive change points the graph does not change:
        // the window at their midpoint (built independently) is the later
        // point's window, shifted (and past the last point, the window at
        // 0 one hyperperiod on).
        let n = set.windows.len();
        for i in 0..n {
            let (a, b, next) = if i + 1 < n {
                (set.windows[i].offset_s, set.windows[i + 1].offset_s, &set.windows[i + 1])
            } else {
                (set.windows[i].offset_s, h, &set.windows[0])
            };
            let mid = (a + b) / 2.0;
            let shifted: Vec<f64> = raw
                .modules
                .iter()
                .zip(&ph)
                .map(|(&(r, _, _), &p)| (p - mid).rem_euclid(1.0 / HZ[r]))
                .collect();
            let other = Spec::from_yaml_str(&yaml(&raw, &shifted), "m.yaml").unwrap();
            let reference = unroll(&other, &limits, "m.yaml").unwrap();
            let later = if i + 1 < n { -mid } else { h - mid };
            prop_assert_eq!(edges_by_time(&next.unrolled, later), edges_by_time(&reference, 0.0), "between {} and {}\n{}", a, b, text);
            prop_assert_eq!(next.unrolled.graph().node_count(), reference.graph().node_count());
        }
    }
}

/// The bundled av-stack: kappa 3 in the start-up window, 2 in steady state
/// (the figure the issue reports), over a few dozen windows of the 0.1 s
/// hyperperiod.
#[test]
fn av_stack_has_a_lower_steady_state_kappa() {
    let spec = Spec::from_path(std::path::Path::new("specs/av-stack.yaml")).unwrap();
    let set = windows(&spec, &Limits::default(), "av", &WindowSettings::default()).unwrap();
    assert!((set.hyperperiod_s.unwrap() - 0.1).abs() < 1e-12);
    let ks: Vec<usize> = set
        .windows
        .iter()
        .map(|w| kappa(w.unrolled.graph()).unwrap().kappa())
        .collect();
    assert_eq!(ks[0], 3);
    assert_eq!(ks.iter().min(), Some(&2));
    assert!(
        set.windows.len() >= 10 && set.windows.len() <= 200,
        "{}",
        set.windows.len()
    );
}

/// 29.97 Hz beside 30 Hz: a hyperperiod of 100/3 s and thousands of
/// windows, refused with the numbers and the setting (its field in the
/// library, its flag on the command line).
#[test]
fn an_awkward_hyperperiod_is_refused_with_the_numbers() {
    let text = "name: ntsc\nwindow: { steps: 2 }\nmodules:\n  - { name: a, rate_hz: 29.97 }\n  - { name: b, rate_hz: 30 }\ntests:\n  - { name: ab, between: [a, b] }\n";
    let spec = Spec::from_yaml_str(text, "ntsc.yaml").unwrap();
    let e = windows(
        &spec,
        &Limits::default(),
        "ntsc.yaml",
        &WindowSettings::default(),
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("windows") && msg.contains("`max_windows` = ") && msg.contains("33.3"),
        "{msg}"
    );
    let cli = e.render(persys_plan::error::Front::Cli);
    assert!(
        cli.contains("--max-windows ") && !cli.contains("max_windows"),
        "{cli}"
    );
}

/// Specs the planner can often satisfy: a ring of comparisons between
/// consecutive modules and of consumers checking their inputs, then random
/// extras.
fn rich() -> impl Strategy<Value = Raw> {
    (
        proptest::collection::vec((0usize..5, 0u8..8, proptest::bool::weighted(0.1)), 2..4),
        1u8..3,
        proptest::collection::vec(
            (
                0usize..5,
                0usize..5,
                any::<bool>(),
                0u8..2,
                proptest::bool::weighted(0.2),
            ),
            0..3,
        ),
    )
        .prop_map(|(modules, steps, extra)| {
            let n = modules.len();
            let mut tests: Vec<(usize, usize, bool, u8, bool)> =
                (0..n).map(|i| (i, (i + 1) % n, true, 0, false)).collect();
            // A later execution checking the input it used covers the
            // executions that start a window.
            tests.extend((0..n).map(|i| ((i + 1) % n, i, false, 0, true)));
            tests.extend(extra);
            Raw {
                modules,
                steps,
                tests,
            }
        })
}

/// A spec with costs for the planner tests: the generator's modules and
/// tests, every test costing 1 + its index modulo 3.
fn costed(raw: &Raw) -> String {
    let text = yaml(raw, &phases(raw));
    let mut out = String::new();
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("  - { name: t") {
            let k: usize = rest.split(',').next().unwrap().parse().unwrap();
            out += &line.replace(" }", &format!(", cost: {} }}", 1 + k % 3));
        } else {
            out += line;
        }
        out.push('\n');
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(250))]

    /// The planner over every window finds exactly the cheapest selection
    /// that is K-diagnosable in each window (exhaustive over the subsets),
    /// and its design holds in every window.
    #[test]
    fn plans_over_every_window_equal_the_exhaustive_minimum(raw in rich(), target in 1usize..=2) {
        use persys_plan::kappa::is_diagnosable;
        use persys_plan::plan::{PlanSettings, PlanStatus, Planner};
        let text = costed(&raw);
        let spec = Spec::from_yaml_str(&text, "c.yaml").unwrap();
        let t = spec.tests().len();
        prop_assume!(t <= 9);
        let set = windows(&spec, &Limits::default(), "c.yaml", &WindowSettings::default()).unwrap();
        let graphs: Vec<&UnrolledGraph> = set.windows.iter().map(|w| &w.unrolled).collect();
        let holds = |sel: &[bool]| graphs.iter().all(|u| is_diagnosable(&u.design_graph(sel), target));
        let mut best: Option<f64> = None;
        for mask in 0u32..(1 << t) {
            let sel: Vec<bool> = (0..t).map(|k| mask & (1 << k) != 0).collect();
            let cost: f64 = (0..t).filter(|&k| sel[k]).map(|k| spec.tests()[k].cost()).sum();
            if best.is_some_and(|b| cost >= b - 1e-12) {
                continue;
            }
            if holds(&sel) {
                best = Some(cost);
            }
        }
        let mut planner = Planner::over_windows(&spec, graphs.clone(), &PlanSettings::new()).unwrap();
        let out = planner.plan(target).unwrap();
        if std::env::var("WINDOW_STATS").is_ok() {
            eprintln!("STAT {:?} windows={}", out.status(), graphs.len());
        }
        match best {
            None => prop_assert_eq!(out.status(), PlanStatus::Unreachable, "{}", text),
            Some(cost) => {
                prop_assert_eq!(out.status(), PlanStatus::Optimal, "{}", text);
                prop_assert!((out.cost().unwrap() - cost).abs() < 1e-9, "{:?} vs {}\n{}", out.cost(), cost, text);
                let d = out.design().unwrap();
                prop_assert!(holds(&d.selection(t)));
                // Its kappa is the least over the windows, and the witness
                // belongs to the window it names.
                let least = graphs.iter().map(|u| kappa(&u.design_graph(&d.selection(t))).unwrap().kappa()).min().unwrap();
                prop_assert_eq!(d.kappa(), least);
                prop_assert!(d.certified().witness().verify(&graphs[d.window()].design_graph(&d.selection(t))));
            }
        }
    }
}

/// `identify` and `simulate` on one window of the running schedule: the
/// window's kappa (as `unroll --windows` lists it), a syndrome of that
/// window identified, and the same syndrome refused for the start-up
/// window (its executions are other ones).
#[test]
fn identify_and_simulate_take_a_window_offset() {
    use crate::cli::bin;
    let spec = "specs/av-stack.yaml";
    let run = |args: &[&str]| {
        let out = bin().args(args).output().unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (_, listed, _) = run(&["unroll", spec, "--windows", "--json"]);
    let listed: serde_json::Value = serde_json::from_str(&listed).unwrap();
    let worst = &listed["worst"];
    let offset = worst["offset_s"].as_f64().unwrap().to_string();
    let (code, sim, err) = run(&[
        "simulate", spec, "--offset", &offset, "--trials", "30", "--quiet", "--json",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let sim: serde_json::Value = serde_json::from_str(&sim).unwrap();
    assert_eq!(sim["kappa"], worst["kappa"]);
    assert_eq!(sim["window_offset_s"].as_f64(), worst["offset_s"].as_f64());
    let (_, window, _) = run(&["unroll", spec, "--offset", &offset, "--json"]);
    let window: serde_json::Value = serde_json::from_str(&window).unwrap();
    let syndrome: String = window["edges"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            format!(
                "{} {} 0\n",
                e["tester"].as_str().unwrap(),
                e["tested"].as_str().unwrap()
            )
        })
        .collect();
    let dir = crate::common::tempdir().unwrap();
    let file = dir.path().join("w.syn");
    std::fs::write(&file, syndrome).unwrap();
    let file = file.to_str().unwrap();
    let (code, id, err) = run(&[
        "identify",
        spec,
        "--syndrome",
        file,
        "--offset",
        &offset,
        "--json",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let id: serde_json::Value = serde_json::from_str(&id).unwrap();
    assert_eq!(id["status"], "identified");
    assert_eq!(id["faulty"], serde_json::json!([]));
    let (code, _, _) = run(&["identify", spec, "--syndrome", file, "--json"]);
    assert_eq!(
        code,
        Some(2),
        "a window's syndrome is not the start-up window's"
    );
}

/// The main job's validation over every window spreads its syndromes
/// across the windows (30 per fault count over 15 windows: 2 each) and
/// identifies every one within the design's kappa.
#[test]
fn validation_over_every_window_covers_each_window() {
    use crate::cli::bin;
    let out = bin()
        .args([
            "specs/av-stack.yaml",
            "--target-kappa",
            "2",
            "--alignment",
            "every",
            "--quiet",
            "--json",
            "--validate-trials",
            "30",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let v = &doc["validation"];
    assert_eq!(v["passed"], true);
    assert_eq!(v["trials"], 2, "trials per window");
    let n = doc["windows"]["count"].as_u64().unwrap();
    assert_eq!(n, 15);
    for row in v["within"].as_array().unwrap() {
        assert_eq!(row["trials"].as_u64(), Some(2 * n));
        assert_eq!(row["exact"], row["trials"]);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    /// Criticality over every window against recomputation: kappa over
    /// the windows of the spec without each test (the test removed from
    /// the spec text), and for each instance, named by its executions,
    /// kappa of every window holding it with it removed.
    #[test]
    fn criticality_over_every_window_matches_recomputation(raw in rich()) {
        use persys_plan::analysis::criticality_windows;
        let text = costed(&raw);
        let spec = Spec::from_yaml_str(&text, "c.yaml").unwrap();
        let limits = Limits::default();
        let set = windows(&spec, &limits, "c.yaml", &WindowSettings::default()).unwrap();
        let c = criticality_windows(&spec, &set).unwrap();
        let least = |s: &persys_plan::unroll::windows::WindowSet| {
            s.windows.iter().map(|w| kappa(w.unrolled.graph()).unwrap().kappa()).min().unwrap()
        };
        let k = least(&set);
        prop_assert_eq!(c.kappa, k);
        let mut worst = usize::MAX;
        for (i, t) in spec.tests().iter().enumerate() {
            let lines: Vec<&str> = text.lines().filter(|l| !l.contains(&format!("name: {}, ", t.name()))).collect();
            let reduced = Spec::from_yaml_str(&lines.join("\n"), "r.yaml").unwrap();
            prop_assert_eq!(reduced.tests().len() + 1, spec.tests().len());
            let kk = least(&windows(&reduced, &limits, "r.yaml", &WindowSettings::default()).unwrap());
            worst = worst.min(kk);
            let listed = c.critical_tests.iter().find(|(n, _)| n == t.name()).map(|(_, v)| *v);
            prop_assert_eq!(listed, (kk < k).then_some(kk), "test {} ({})\n{}", t.name(), i, text);
        }
        prop_assert_eq!(c.kappa_one_test_lost, (worst != usize::MAX).then_some(worst));
        let mut names = BTreeSet::new();
        for w in &set.windows {
            let g = w.unrolled.graph();
            for &(a, b) in g.edges() {
                names.insert((g.names()[a as usize].to_string(), g.names()[b as usize].to_string()));
            }
        }
        let critical = names
            .iter()
            .filter(|(a, b)| {
                set.windows.iter().any(|w| {
                    let g = w.unrolled.graph();
                    let without = g.edge_subgraph(|e| {
                        let (u, v) = g.edges()[e];
                        !(g.names()[u as usize] == *a && g.names()[v as usize] == *b)
                    });
                    kappa(&without).unwrap().kappa() < k
                })
            })
            .count();
        prop_assert_eq!(c.critical_outcomes, Some(critical));
        prop_assert_eq!(c.kappa_one_outcome_missing, Some(k - usize::from(critical > 0)));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(80))]

    /// Local diagnosability over every window: each execution's figure is
    /// the least over the windows that hold it (recomputed window by
    /// window), each module's the least over its executions, and the least
    /// of all is kappa over every window (kappa is the least local kappa).
    #[test]
    fn local_figures_over_every_window(raw in raw()) {
        use persys_plan::analysis::local_diagnosability_windows;
        use persys_plan::kappa::local::local_kappas;
        let text = yaml(&raw, &phases(&raw));
        let spec = Spec::from_yaml_str(&text, "l.yaml").unwrap();
        let set = windows(&spec, &Limits::default(), "l.yaml", &WindowSettings::default()).unwrap();
        let (g, report) = local_diagnosability_windows(&spec, &set).unwrap();
        let mut want: std::collections::BTreeMap<String, usize> = Default::default();
        let mut least = usize::MAX;
        for w in &set.windows {
            let wg = w.unrolled.graph();
            least = least.min(kappa(wg).unwrap().kappa());
            for (i, l) in local_kappas(wg).iter().enumerate() {
                let e = want.entry(wg.names()[i].to_string()).or_insert(usize::MAX);
                *e = (*e).min(l.kappa);
            }
        }
        prop_assert_eq!(g.node_count(), want.len());
        for (i, l) in report.nodes.iter().enumerate() {
            prop_assert_eq!(Some(&l.kappa), want.get(&g.names()[i]), "{}", &g.names()[i]);
        }
        prop_assert_eq!(report.nodes.iter().map(|l| l.kappa).min(), Some(least));
        prop_assert_eq!(report.modules.first().map(|m| m.kappa), Some(least));
    }
}

const MONITOR_HZ: [f64; 5] = [5.0, 10.0, 20.0, 25.0, 40.0];

/// `raw`'s spec with a monitor block.
fn with_monitor(raw: &Raw, rate: f64, phase: Option<f64>) -> String {
    let block = match phase {
        Some(p) => format!("monitor: {{ rate_hz: {rate}, phase_s: {p} }}\n"),
        None => format!("monitor: {{ rate_hz: {rate} }}\n"),
    };
    block + &yaml(raw, &phases(raw))
}

/// kappa of the window `[s, s + W)` built independently: the start-up
/// window of the spec with every phase shifted by `-s`.
fn shifted_kappa(raw: &Raw, s: f64) -> usize {
    let shifted: Vec<f64> = raw
        .modules
        .iter()
        .zip(phases(raw))
        .map(|(&(r, _, _), p)| {
            let period = 1.0 / HZ[r];
            let x = (p - s).rem_euclid(period);
            if period - x < 1e-9 {
                0.0
            } else {
                x
            }
        })
        .collect();
    let other = Spec::from_yaml_str(&yaml(raw, &shifted), "s.yaml").unwrap();
    let u = unroll(&other, &Limits::default(), "s.yaml").unwrap();
    kappa(u.graph()).unwrap().kappa()
}

/// The window starts `(phase + j / rate - W) mod h` of a monitor, listed by
/// walking `j` far enough (independent of the library's cycle).
fn monitor_starts(rate: f64, phase: f64, w: f64, h: f64) -> Vec<f64> {
    let mut out: Vec<f64> = (0..4000)
        .map(|j| {
            let s = (phase + j as f64 / rate - w).rem_euclid(h);
            let s = (s * 1e9).round() / 1e9;
            if (h - s).abs() < 1e-9 {
                0.0
            } else {
                s
            }
        })
        .collect();
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// A monitor with a phase: its windows are exactly the starts
    /// `phase + j / rate - W` modulo the hyperperiod, each the shifted
    /// start-up window, and kappa is the least of theirs. Without a phase:
    /// every window counts, and the best phase reported is at least as good
    /// as every phase of a fine grid and gives its kappa when written into
    /// the spec.
    #[test]
    fn monitor_windows_and_the_best_phase(raw in raw(), mr in 0usize..5, eighth in 0u8..8) {
        let rate = MONITOR_HZ[mr];
        let phase = f64::from(eighth) / 8.0 / rate;
        let limits = Limits::default();
        let text = with_monitor(&raw, rate, Some(phase));
        let spec = Spec::from_yaml_str(&text, "m.yaml").unwrap();
        let every = windows(&spec, &limits, "m.yaml", &WindowSettings::with_alignment(Alignment::Every)).unwrap();
        let h = every.hyperperiod_s.unwrap();
        let w = every.window_s.unwrap();
        let set = windows(&spec, &limits, "m.yaml", &WindowSettings::default()).unwrap();
        prop_assert_eq!(set.alignment, Alignment::Monitor);
        let starts = monitor_starts(rate, phase, w, h);
        let offsets: Vec<f64> = set.windows.iter().map(|x| x.offset_s).collect();
        prop_assert_eq!(&offsets, &starts, "{}", text);
        let mut least = usize::MAX;
        for x in &set.windows {
            let k = kappa(x.unrolled.graph()).unwrap().kappa();
            prop_assert_eq!(k, shifted_kappa(&raw, x.offset_s), "offset {}\n{}", x.offset_s, text);
            least = least.min(k);
        }
        let st = persys_plan::analysis::steady_state(&set, None).unwrap();
        prop_assert_eq!(st.kappa(), least);
        prop_assert_eq!(st.start_kappa(), shifted_kappa(&raw, 0.0));

        // No phase: every window, and the best phase.
        let free = with_monitor(&raw, rate, None);
        let spec = Spec::from_yaml_str(&free, "f.yaml").unwrap();
        let set = windows(&spec, &limits, "f.yaml", &WindowSettings::default()).unwrap();
        prop_assert_eq!(set.windows.len(), every.windows.len());
        let st = persys_plan::analysis::steady_state(&set, None).unwrap();
        let best = st.best_phase.expect("a best phase");
        prop_assert!(best.phase_s >= 0.0 && best.phase_s < 1.0 / rate + 1e-12);
        let at = |p: f64| -> usize {
            monitor_starts(rate, p, w, h)
                .into_iter()
                .map(|s| shifted_kappa(&raw, s))
                .min()
                .unwrap()
        };
        prop_assert_eq!(at(best.phase_s), best.kappa, "best phase {}\n{}", best.phase_s, free);
        for i in 0..24 {
            let p = (i as f64 + 0.37) / 24.0 / rate;
            prop_assert!(at(p) <= best.kappa, "phase {} beats the best {}\n{}", p, best.phase_s, free);
        }
        // Written into the spec, the best phase is a monitor schedule with
        // that kappa.
        let fixed = with_monitor(&raw, rate, Some(best.phase_s));
        let spec = Spec::from_yaml_str(&fixed, "b.yaml").unwrap();
        let set = windows(&spec, &limits, "b.yaml", &WindowSettings::default()).unwrap();
        prop_assert_eq!(persys_plan::analysis::steady_state(&set, None).unwrap().kappa(), best.kappa);
    }
}

/// The monitor block is validated where it is written.
#[test]
fn a_bad_monitor_block_is_refused_with_its_position() {
    let base = "name: m\nwindow: { steps: 1 }\nmodules:\n  - { name: a, rate_hz: 10 }\n";
    for (block, needle) in [
        ("monitor: { rate_hz: 0 }\n", "`monitor.rate_hz` must be"),
        (
            "monitor: { rate_hz: 10, phase_s: 0.1 }\n",
            "`monitor.phase_s` must be in [0, 0.1)",
        ),
        (
            "monitor: { rate_hz: 10, phase_s: -1 }\n",
            "`monitor.phase_s`",
        ),
        (
            "monitor: { rate_hz: 0.1234567890123 }\n",
            "more than 12 decimals",
        ),
        ("monitor: { phase_s: 0 }\n", "rate_hz"),
        ("monitor: { rate_hz: 10, jitter: 1 }\n", "jitter"),
    ] {
        let text = format!("{block}{base}");
        let e = Spec::from_yaml_str(&text, "m.yaml").unwrap_err();
        let shown = e.to_string();
        assert!(shown.contains(needle), "{block}: {shown}");
        assert_eq!(e.line, Some(1), "{block}: {shown}");
    }
    // --alignment monitor needs the block.
    let spec = Spec::from_yaml_str(base, "m.yaml").unwrap();
    let e = windows(
        &spec,
        &Limits::default(),
        "m.yaml",
        &WindowSettings::with_alignment(Alignment::Monitor),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no `monitor:` block"), "{e}");
}

/// Three modules firing at the same instants, each testing the others:
/// kappa 1 holds only while they coincide exactly; the answer says so,
/// names the coinciding executions, and gives what a microsecond of jitter
/// leaves, which a schedule with the phases visibly apart confirms.
#[test]
fn an_answer_resting_on_coinciding_executions_is_flagged() {
    let tests = "tests:\n  - { name: ab, tester: a, tested: b }\n  - { name: bc, tester: b, tested: c }\n  - { name: ca, tester: c, tested: a }\n  - { name: ba, tester: b, tested: a }\n  - { name: cb, tester: c, tested: b }\n  - { name: ac, tester: a, tested: c }\n";
    let spec = |pb: f64, pc: f64| {
        format!("name: co\nwindow: {{ steps: 3 }}\nmodules:\n  - {{ name: a, rate_hz: 10 }}\n  - {{ name: b, rate_hz: 10, phase_s: {pb} }}\n  - {{ name: c, rate_hz: 10, phase_s: {pc} }}\n{tests}")
    };
    let dir = crate::common::tempdir().unwrap();
    let exact = dir.path().join("exact.yaml");
    std::fs::write(&exact, spec(0.0, 0.0)).unwrap();
    let apart = dir.path().join("apart.yaml");
    std::fs::write(&apart, spec(0.002, 0.001)).unwrap();
    let run = |p: &std::path::Path| -> serde_json::Value {
        let out = crate::cli::bin()
            .args(["kappa", p.to_str().unwrap(), "--json"])
            .output()
            .unwrap();
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let e = run(&exact);
    assert_eq!(e["kappa"], 1);
    let j = &e["windows"]["jitter"];
    let shifted = run(&apart)["kappa"].as_u64().unwrap();
    assert_eq!(j["kappa"].as_u64(), Some(shifted), "{e}");
    assert!(shifted < 1);
    assert!(j["coinciding"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["tester"] == "a@0" && c["tested"] == "b@0"));
    assert!(run(&apart)["windows"].get("jitter").is_none());
    let text = crate::cli::bin()
        .args(["check", exact.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("run at exactly the same instant"), "{text}");
}

/// Without timings and the `windows` block (which says what every window
/// gives beside), the start-up answers under `--alignment start` are the
/// documents persys-plan printed when the start-up window was its only
/// answer (`tests/data/start-up/*.json`, written by that version); keys
/// added since are skipped by name (`critical_outcome_pairs`, the
/// `cost_lower_bound` of a plan and of a Pareto row). The plans'
/// designs follow the tie rule (the first in test order, docs/theory.md
/// §5). Two counts follow the path the tie queries take, not the answer: a
/// plan's `cuts` and its `ties.designs` (a lower bound under `at_least`);
/// the goldens hold those of the tie queries' objective in
/// `src/plan/model.rs`, the cost with the test order as a tie-break.
#[test]
fn start_up_answers_are_unchanged_under_alignment_start() {
    let seen = documents_match_their_goldens(
        "start-up",
        &["--json", "--alignment", "start"],
        &[
            "timing",
            "windows",
            "critical_outcome_pairs",
            "cost_lower_bound",
        ],
    );
    assert!(seen >= 5);
}

/// Every document the bundled specs give (check, kappa with its local and
/// critical figures, unroll, windows, the main job with its robust, Pareto
/// and budget variants, rates, delays, simulate, identify) matches the
/// golden written by the version before the job API and document files
/// were split, timings aside: the refactor changed no output byte. Keys
/// added since are skipped by name (`between_orders` of `check`,
/// `critical_outcome_pairs` of `kappa --critical`, the `cost_lower_bound`
/// of a plan and of a Pareto row). The plans' designs
/// follow the tie rule (the first in test order, docs/theory.md §5). The
/// plans' `cuts` and `ties.designs` follow the tie queries' path, as in
/// the test above.
#[test]
fn every_document_is_unchanged_by_the_job_api() {
    let seen = documents_match_their_goldens(
        "documents",
        &["--json"],
        &[
            "timing",
            "between_orders",
            "critical_outcome_pairs",
            "cost_lower_bound",
        ],
    );
    assert!(seen >= 25);
}

/// Runs each golden's command with `extra` and compares its document,
/// without the keys `skip`, and its exit code; returns how many ran.
fn documents_match_their_goldens(dir: &str, extra: &[&str], skip: &[&str]) -> usize {
    fn strip(v: &serde_json::Value, skip: &[&str]) -> serde_json::Value {
        match v {
            serde_json::Value::Object(m) => serde_json::Value::Object(
                m.iter()
                    .filter(|(k, _)| !skip.contains(&k.as_str()))
                    .map(|(k, x)| (k.clone(), strip(x, skip)))
                    .collect(),
            ),
            serde_json::Value::Array(a) => {
                serde_json::Value::Array(a.iter().map(|x| strip(x, skip)).collect())
            }
            x => x.clone(),
        }
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(dir);
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let golden: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let args: Vec<String> = golden["args"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap().to_string())
            .collect();
        let out = crate::cli::bin().args(&args).args(extra).output().unwrap();
        assert_eq!(
            out.status.code().map(i64::from),
            golden["exit"].as_i64(),
            "{args:?}"
        );
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(strip(&doc, skip), golden["document"], "{args:?}");
        seen += 1;
    }
    seen
}

/// A spec of rated modules and one symmetric comparison between two of
/// them, written in both orders.
fn between_pair() -> impl Strategy<Value = (String, String)> {
    let rates = prop::sample::select(vec![5.0, 10.0, 20.0, 25.0, 30.0, 50.0]);
    (
        rates.clone(),
        rates,
        0u32..4,
        0u32..4,
        0u64..3,
        any::<bool>(),
        1u64..4,
    )
        .prop_map(|(ra, rb, pa, pb, lag, at_tester, steps)| {
            let phase = |p: u32, r: f64| p as f64 / (4.0 * r);
            let spec = |first: &str, second: &str| {
                format!(
                    "name: pair\nwindow: {{ steps: {steps} }}\nmodules:\n  - {{ name: a, rate_hz: {ra}, phase_s: {} }}\n  - {{ name: b, rate_hz: {rb}, phase_s: {} }}\ntests:\n  - {{ name: ab, between: [{first}, {second}], lag: {lag}{} }}\n",
                    phase(pa, ra),
                    phase(pb, rb),
                    if at_tester { ", instances: tester" } else { "" }
                )
            };
            (spec("a", "b"), spec("b", "a"))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// `check`'s count of a comparison's instances for each order of
    /// `between` is what unrolling each order gives: its edges, two per
    /// instance.
    #[test]
    fn between_order_counts_match_the_unrolled_graphs((written, swapped) in between_pair()) {
        let edges = |text: &str| {
            let spec = Spec::from_yaml_str(text, "pair.yaml").unwrap();
            let u = unroll(&spec, &Limits::default(), "pair.yaml").unwrap();
            (0..u.graph().edge_count()).filter(|&e| !u.edge_tests(e).is_empty()).count()
        };
        let spec = Spec::from_yaml_str(&written, "pair.yaml").unwrap();
        let orders = persys_plan::unroll::between_orders(&spec, &Limits::default(), "pair.yaml").unwrap();
        let rates_differ = spec.modules()[0].rate_hz() != spec.modules()[1].rate_hz();
        prop_assert_eq!(orders.len(), usize::from(rates_differ));
        if let Some(o) = orders.first() {
            prop_assert_eq!(2 * o.as_written, edges(&written), "{}", written);
            prop_assert_eq!(2 * o.swapped, edges(&swapped), "{}", swapped);
        }
    }
}
