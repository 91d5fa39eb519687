//! The planner against exhaustive search over test subsets, on random small
//! specs, plus the classic n*t check and monotonicity in the candidate set.

use persys_plan::limits::Limits;
use persys_plan::plan::reference::cheapest_exhaustive;
use persys_plan::plan::{PlanResult, PlanSettings, PlanStatus, Planner};
use persys_plan::spec::Spec;
use persys_plan::unroll::unroll;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct RawTest {
    a: usize,
    b: usize,
    symmetric: bool,
    lag: u8,
    cost: u8,
    half: bool,
    required: bool,
}

fn spec_yaml(modules: usize, rates: &[u8], steps: u8, tests: &[RawTest]) -> String {
    let mut s = format!("name: random\nwindow: {{ steps: {steps} }}\nmodules:\n");
    for (i, r) in rates.iter().take(modules).enumerate() {
        s += &format!("  - {{ name: m{i}, rate_hz: {} }}\n", 10 * (*r as u32));
    }
    s += "tests:\n";
    for (i, t) in tests.iter().enumerate() {
        let (a, b) = (t.a % modules, t.b % modules);
        let lag = if a == b { t.lag.max(1) } else { t.lag };
        let cost = t.cost as f64 + if t.half { 0.5 } else { 0.0 };
        let dir = if t.symmetric {
            format!("between: [m{a}, m{b}]")
        } else {
            format!("tester: m{a}, tested: m{b}")
        };
        s += &format!(
            "  - {{ name: t{i}, {dir}, lag: {lag}, cost: {cost}, required: {} }}\n",
            t.required
        );
    }
    s
}

fn raw_test() -> impl Strategy<Value = RawTest> {
    (
        0usize..5,
        0usize..5,
        proptest::bool::weighted(0.6),
        0u8..2,
        0u8..6,
        any::<bool>(),
        proptest::bool::weighted(0.08),
    )
        .prop_map(|(a, b, symmetric, lag, cost, half, required)| RawTest {
            a,
            b,
            symmetric,
            lag,
            cost,
            half,
            required,
        })
}

fn random_spec() -> impl Strategy<Value = String> {
    ring_spec(3..=5, 6..=14, false)
}

/// Specs where robust designs of equal cost, and equal-cost swaps between
/// them, are common: 3 or 4 modules, 8 to 12 comparisons both ways (so
/// that a robust target is often reachable), every test costing 1 or 2.
fn tie_heavy_spec() -> impl Strategy<Value = String> {
    ring_spec(3..=4, 8..=12, true)
}

/// Random specs of `modules` modules and `tests` tests, the first of them
/// a ring of comparisons; with `ties`, every test a comparison both ways
/// of cost 1 or 2.
fn ring_spec(
    modules: std::ops::RangeInclusive<usize>,
    tests: std::ops::RangeInclusive<usize>,
    ties: bool,
) -> impl Strategy<Value = String> {
    (
        modules,
        proptest::collection::vec(1u8..=2, 5),
        1u8..=3,
        proptest::collection::vec(raw_test(), tests),
    )
        .prop_map(move |(m, rates, steps, mut tests)| {
            // A ring of comparisons first, so that every module is tested
            // and most targets are reachable; the random extras make the
            // trade-offs.
            for (i, t) in tests.iter_mut().take(m).enumerate() {
                t.a = i;
                t.b = (i + 1) % m;
                t.symmetric = true;
            }
            if ties {
                for t in &mut tests {
                    t.symmetric = true;
                    t.cost = if t.cost < 4 { 1 } else { 2 };
                    t.half = false;
                }
            }
            spec_yaml(m, &rates, steps, &tests)
        })
}

/// Whether design `sel` is `target`-diagnosable after losing any one of
/// its tests, by the definition: one check of the design and one of each
/// design less a selected test.
fn robust_by_definition(
    u: &persys_plan::unroll::UnrolledGraph,
    sel: &[bool],
    target: usize,
) -> bool {
    let diag = |sel: &[bool]| persys_plan::kappa::is_diagnosable(&u.design_graph(sel), target);
    diag(sel)
        && (0..sel.len()).filter(|&k| sel[k]).all(|k| {
            let mut w = sel.to_vec();
            w[k] = false;
            diag(&w)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn planner_cost_equals_exhaustive_minimum(yaml in random_spec(), target in prop_oneof![1 => Just(0usize), 4 => Just(1usize), 4 => Just(2usize), 1 => Just(3usize)]) {
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let t = spec.tests().len();
        let required: Vec<bool> = spec.tests().iter().map(|x| x.required()).collect();
        let reference = cheapest_exhaustive(&spec, &u, target, &required, &vec![false; t]);
        let mut planner = Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
        let out = planner.plan(target).unwrap();
        if std::env::var("PLAN_STATS").is_ok() {
            eprintln!("STAT {:?} rounds={} cuts={}", out.status(), out.rounds(), out.cuts());
        }
        match reference {
            None => {
                prop_assert_eq!(out.status(), PlanStatus::Unreachable, "{}", yaml);
                let PlanResult::Unreachable { max_kappa, .. } = out.result() else {
                    return Err(TestCaseError::fail("unreachable without its evidence"));
                };
                prop_assert!(max_kappa.kappa() < target);
                prop_assert!(max_kappa.witness().verify(&u.design_graph(&vec![true; t])));
            }
            Some((cost, _)) => {
                prop_assert_eq!(out.status(), PlanStatus::Optimal, "{}", yaml);
                prop_assert!((out.cost().unwrap() - cost).abs() < 1e-6, "planner {:?} vs exhaustive {} for\n{}", out.cost(), cost, yaml);
                prop_assert!(out.kappa().unwrap() >= target);
                prop_assert!(out.lp_bound().unwrap() <= cost + 1e-5);
                // HiGHS's own report of the last MILP: a bound no design
                // beats (against the exhaustive minimum), an incumbent at
                // the design's cost (free tests aside, which cost nothing),
                // and a closed gap. Target 0 runs no MILP.
                match out.milp() {
                    None => prop_assert_eq!(target, 0),
                    Some(m) => {
                        prop_assert!(target > 0);
                        prop_assert!(m.proven());
                        prop_assert_eq!(m.status(), persys_plan::plan::MilpStatus::Optimal);
                        prop_assert!(m.best_bound() <= cost + 1e-6, "best bound {} above the exhaustive minimum {}", m.best_bound(), cost);
                        prop_assert!((m.objective() - cost).abs() < 1e-6, "incumbent {} vs minimum {}", m.objective(), cost);
                        prop_assert!(m.best_bound() >= cost - 1e-6 * cost.max(1.0), "gap left open: bound {} cost {}", m.best_bound(), cost);
                    }
                }
                for (k, &r) in required.iter().enumerate() {
                    if r {
                        prop_assert!(out.selected().iter().any(|s| s.index() == k));
                    }
                }
                // The reported kappa is the design's, recomputed here too.
                let mut sel = vec![false; t];
                for s in out.selected() { sel[s.index()] = true; }
                let k = persys_plan::kappa::kappa(&u.design_graph(&sel)).unwrap().kappa();
                prop_assert_eq!(Some(k), out.kappa());
            }
        }
    }

    #[test]
    fn removing_a_candidate_never_lowers_the_optimal_cost(yaml in random_spec(), target in 1usize..=2, drop in 0usize..13) {
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let drop = spec.test_id(drop % spec.tests().len()).unwrap();
        prop_assume!(!spec.test(drop).required());
        let full = Planner::new(&spec, &u, &PlanSettings::new()).unwrap().plan(target).unwrap();
        let fewer = Planner::new(&spec, &u, &PlanSettings::new().with_exclude([drop])).unwrap().plan(target).unwrap();
        if fewer.status() == PlanStatus::Optimal {
            prop_assert_eq!(full.status(), PlanStatus::Optimal);
            prop_assert!(fewer.cost().unwrap() >= full.cost().unwrap() - 1e-9);
        }
    }
}

fn complete_static(n: usize) -> Spec {
    let mut s = String::from("name: complete\nmodules:\n");
    for i in 0..n {
        s += &format!("  - {{ name: u{i} }}\n");
    }
    s += "tests:\n";
    for i in 0..n {
        for j in 0..n {
            if i != j {
                s += &format!("  - {{ name: u{i}-u{j}, tester: u{i}, tested: u{j} }}\n");
            }
        }
    }
    Spec::from_yaml_str(&s, "complete.yaml").unwrap()
}

#[test]
fn complete_candidates_with_unit_costs_cost_n_times_t() {
    for (n, t) in [(3, 1), (5, 1), (5, 2), (7, 2), (7, 3), (8, 3), (9, 4)] {
        let spec = complete_static(n);
        let u = unroll(&spec, &Limits::default(), "complete.yaml").unwrap();
        let out = Planner::new(&spec, &u, &PlanSettings::new())
            .unwrap()
            .plan(t)
            .unwrap();
        assert_eq!(out.status(), PlanStatus::Optimal, "n={n} t={t}");
        assert_eq!(out.cost(), Some((n * t) as f64), "n={n} t={t}");
        assert!(out.kappa().unwrap() >= t);
    }
}

#[test]
fn target_beyond_half_is_unreachable_with_a_witness() {
    let spec = complete_static(6);
    let u = unroll(&spec, &Limits::default(), "complete.yaml").unwrap();
    let out = Planner::new(&spec, &u, &PlanSettings::new())
        .unwrap()
        .plan(3)
        .unwrap();
    assert_eq!(out.status(), PlanStatus::Unreachable);
    let PlanResult::Unreachable { max_kappa, .. } = out.result() else {
        panic!("unreachable without its evidence")
    };
    assert_eq!(max_kappa.kappa(), 2);
}

#[test]
fn pareto_costs_are_non_decreasing_and_reuse_cuts() {
    let spec = Spec::from_path(std::path::Path::new("specs/apollo-obstacles.yaml")).unwrap();
    let u = unroll(&spec, &Limits::default(), "x").unwrap();
    let mut p = Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
    let rows = p.pareto(&persys_plan::progress::no_progress).unwrap();
    assert_eq!(rows.len(), 3);
    for w in rows.windows(2) {
        assert!(w[0].cost().unwrap() <= w[1].cost().unwrap());
    }
    assert_eq!(rows[0].cost(), Some(0.0));
    // Cuts from a higher target must not leak into lower ones.
    let mut q = Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
    q.plan(2).unwrap();
    let again = q.pareto(&persys_plan::progress::no_progress).unwrap();
    let costs =
        |r: &[persys_plan::plan::PlanOutcome]| r.iter().map(|o| o.cost()).collect::<Vec<_>>();
    assert_eq!(costs(&again), costs(&rows));
    let av = Spec::from_path(std::path::Path::new("specs/av-stack.yaml")).unwrap();
    let ua = unroll(&av, &Limits::default(), "x").unwrap();
    let fresh = Planner::new(&av, &ua, &PlanSettings::new())
        .unwrap()
        .pareto(&persys_plan::progress::no_progress)
        .unwrap();
    let mut warm = Planner::new(&av, &ua, &PlanSettings::new()).unwrap();
    warm.plan(3).unwrap();
    warm.plan(1).unwrap();
    assert_eq!(
        costs(&warm.pareto(&persys_plan::progress::no_progress).unwrap()),
        costs(&fresh)
    );
}

/// A time limit too short for any MILP point keeps a design that reaches
/// the target, marked unproven. (A failing solver is tested where the
/// planner's backend can be swapped: `plan::backend`.)
#[test]
fn a_time_limit_keeps_a_verified_partial_result() {
    let spec = Spec::from_path(std::path::Path::new("specs/av-stack.yaml")).unwrap();
    let u = unroll(&spec, &Limits::default(), "x").unwrap();
    let ok = Planner::new(&spec, &u, &PlanSettings::new())
        .unwrap()
        .plan(2)
        .unwrap();
    let timed = Planner::new(&spec, &u, &PlanSettings::new().with_time_limit(1e-9))
        .unwrap()
        .plan(2)
        .unwrap();
    assert_eq!(timed.status(), PlanStatus::TimeLimit);
    if let Some(m) = timed.milp() {
        assert!(!m.proven() && m.status() != persys_plan::plan::MilpStatus::Optimal);
        assert!(m.best_bound() <= ok.cost().unwrap() + 1e-6);
    }
    assert!(timed.kappa().unwrap() >= 2);
    assert!(timed.cost().unwrap() >= ok.cost().unwrap());
}

/// CBC (cargo feature `cbc`) gives the same optimal costs as HiGHS.
#[cfg(feature = "cbc")]
#[test]
fn cbc_agrees_with_highs() {
    use persys_plan::plan::SolverChoice;
    for path in [
        "specs/apollo-obstacles.yaml",
        "specs/av-stack.yaml",
        "specs/d13-seven-units.yaml",
    ] {
        let spec = Spec::from_path(std::path::Path::new(path)).unwrap();
        let u = unroll(&spec, &Limits::default(), path).unwrap();
        let h = Planner::new(&spec, &u, &PlanSettings::new())
            .unwrap()
            .pareto(&persys_plan::progress::no_progress)
            .unwrap();
        let c = Planner::new(
            &spec,
            &u,
            &PlanSettings::new().with_solver(SolverChoice::Cbc),
        )
        .unwrap()
        .pareto(&persys_plan::progress::no_progress)
        .unwrap();
        let costs =
            |r: &[persys_plan::plan::PlanOutcome]| r.iter().map(|o| o.cost()).collect::<Vec<_>>();
        assert_eq!(costs(&h), costs(&c), "{path}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    /// The LP bound is one quantity: the same number from a fresh planner,
    /// a warm one (holding cuts of a higher target), the Pareto sweep and
    /// the budget answer; and never above the optimum.
    #[test]
    fn lp_bound_is_the_same_in_every_mode(yaml in random_spec(), target in 0usize..=2, budget in 0.0f64..25.0) {
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let fresh = || Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
        let single = fresh().plan(target).unwrap();
        let mut warm = fresh();
        warm.plan(target + 1).unwrap();
        prop_assert_eq!(warm.plan(target).unwrap().lp_bound(), single.lp_bound());
        let rows = fresh().pareto(&persys_plan::progress::no_progress).unwrap();
        if let Some(row) = rows.get(target) {
            prop_assert_eq!(row.lp_bound(), single.lp_bound());
        }
        for row in &rows {
            if let (Some(lp), Some(cost)) = (row.lp_bound(), row.cost()) {
                prop_assert!(lp <= cost + 1e-9, "LP bound {} above the optimum {}", lp, cost);
            }
        }
        let answer = fresh().best_within_budget(budget, &persys_plan::progress::no_progress).unwrap();
        if let Some(p) = answer.plan() {
            prop_assert_eq!(p.lp_bound(), rows[p.target()].lp_bound());
        }
        // The bound (HiGHS duals, recomputed by weak duality) agrees with
        // an independent interior-point solve of the same LP, from below.
        if let (Some(lp), Some(cost)) = (single.lp_bound(), single.cost()) {
            let reference = fresh().lp_relaxation_reference(target).unwrap();
            let tol = 1e-5 * reference.abs().max(1.0);
            prop_assert!(lp <= reference.min(cost) + tol, "bound {} above the LP {}", lp, reference);
            prop_assert!(lp >= reference.min(cost) - tol, "bound {} far below the LP {}", lp, reference);
        }
    }

    /// A budget answer never costs more than the budget, also when planning
    /// stops on its time limit; "largest" is proven by the next target; and
    /// "over budget" only when the required tests alone cost more.
    #[test]
    fn budget_answers_never_exceed_the_budget(yaml in random_spec(), budget in 0.0f64..25.0, hurried in any::<bool>()) {
        use persys_plan::plan::BudgetOutcome;
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let settings = if hurried { PlanSettings::new().with_time_limit(1e-9) } else { PlanSettings::new() };
        let mut planner = Planner::new(&spec, &u, &settings).unwrap();
        let required: f64 = spec.tests().iter().filter(|t| t.required()).map(|t| t.cost()).sum();
        match planner.best_within_budget(budget, &persys_plan::progress::no_progress).unwrap() {
            BudgetOutcome::Largest(p) => {
                prop_assert!(p.cost().unwrap() <= budget + 1e-9);
                prop_assert_eq!(p.status(), PlanStatus::Optimal);
                let next = Planner::new(&spec, &u, &PlanSettings::new()).unwrap().plan(p.target() + 1).unwrap();
                prop_assert!(
                    next.status() == PlanStatus::Unreachable || next.cost().unwrap() > budget,
                    "target {} fits the budget too", p.target() + 1
                );
            }
            BudgetOutcome::AtLeast { plan, unknown_from } => {
                prop_assert!(plan.cost().unwrap() <= budget + 1e-9);
                prop_assert!(unknown_from >= plan.target());
                prop_assert!(hurried, "no time limit, yet no proof");
            }
            BudgetOutcome::OverBudget { required_cost } => {
                prop_assert!((required_cost - required).abs() < 1e-9);
                prop_assert!(required_cost > budget);
            }
        }
    }
}

#[test]
fn target_zero_is_the_required_tests_alone() {
    let spec = Spec::from_path(std::path::Path::new("specs/av-stack.yaml")).unwrap();
    let u = unroll(&spec, &Limits::default(), "x").unwrap();
    let req = spec.test_by_name("camera_front-lidar").unwrap();
    let out = Planner::new(&spec, &u, &PlanSettings::new().with_require([req]))
        .unwrap()
        .plan(0)
        .unwrap();
    assert_eq!(out.status(), PlanStatus::Optimal);
    assert_eq!(out.selected(), [req]);
    assert!(out.design().unwrap().is_required(req));
    assert_eq!(out.cost(), Some(spec.test(req).cost()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// An exported design reads back as the same spec restricted to the
    /// design's tests, and unrolls to the design's graph.
    #[test]
    fn exported_designs_read_back_as_the_design(yaml in random_spec(), target in 0usize..=2) {
        use persys_plan::spec::export::to_yaml;
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let t = spec.tests().len();
        // Everything: the same spec, test for test.
        let all = to_yaml(&spec, &vec![true; t], &vec![false; t], "all tests\nsecond line");
        let back = Spec::from_yaml_str(&all, "export.yaml").unwrap();
        prop_assert_eq!(serde_json::to_value(&back).unwrap(), serde_json::to_value(&spec).unwrap(), "{}", all);
        let mut planner = Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
        let out = planner.plan(target).unwrap();
        if let Some(d) = out.design() {
            let keep = d.selection(t);
            let text = to_yaml(&spec, &keep, &vec![false; t], "design");
            let ds = Spec::from_yaml_str(&text, "design.yaml").unwrap();
            prop_assert_eq!(ds.tests().len(), d.selected().len());
            let du = unroll(&ds, &Limits::default(), "design.yaml").unwrap();
            let mut want: Vec<(String, String)> = u.design_graph(&keep).edges().iter()
                .map(|&(a, b)| (u.graph().names()[a as usize].to_string(), u.graph().names()[b as usize].to_string())).collect();
            let mut got: Vec<(String, String)> = du.graph().edges().iter()
                .map(|&(a, b)| (du.graph().names()[a as usize].to_string(), du.graph().names()[b as usize].to_string())).collect();
            want.sort();
            got.sort();
            prop_assert_eq!(got, want);
            prop_assert_eq!(persys_plan::kappa::kappa(du.graph()).unwrap().kappa(), d.kappa());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(80))]

    /// Robust plans (K-diagnosable after losing any one selected test) cost
    /// exactly the exhaustive minimum over robust subsets, and are robust.
    #[test]
    fn robust_plans_equal_the_exhaustive_robust_minimum(yaml in random_spec(), target in 1usize..=2) {
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let t = spec.tests().len();
        prop_assume!(t <= 12);
        let required: Vec<bool> = spec.tests().iter().map(|x| x.required()).collect();
        let diag = |sel: &[bool]| persys_plan::kappa::is_diagnosable(&u.design_graph(sel), target);
        let robust = |sel: &[bool]| robust_by_definition(&u, sel, target);
        let mut best: Option<f64> = None;
        for mask in 0u32..(1 << t) {
            let sel: Vec<bool> = (0..t).map(|k| required[k] || mask & (1 << k) != 0).collect();
            let cost: f64 = (0..t).filter(|&k| sel[k]).map(|k| spec.tests()[k].cost()).sum();
            if best.is_some_and(|b| cost >= b - 1e-12) {
                continue;
            }
            if robust(&sel) {
                best = Some(cost);
            }
        }
        let mut planner = Planner::new(&spec, &u, &PlanSettings::new()).unwrap().robust();
        let out = planner.plan(target).unwrap();
        prop_assert!(out.robust());
        match best {
            None => {
                prop_assert_eq!(out.status(), PlanStatus::Unreachable, "{}", yaml);
                // The evidence, recomputed: the plain maximum, and when the
                // allowed tests together reach the target, the test whose
                // loss breaks it, with a pair no other allowed test
                // separates, and the largest robust kappa.
                let PlanResult::Unreachable { max_kappa, lost, max_robust_kappa, .. } = out.result() else {
                    return Err(TestCaseError::fail("unreachable without its evidence"));
                };
                let all = vec![true; t];
                let kappa_of = |sel: &[bool]| persys_plan::kappa::kappa(&u.design_graph(sel)).unwrap().kappa();
                prop_assert_eq!(max_kappa.kappa(), kappa_of(&all));
                if diag(&all) {
                    let l = lost.as_ref().expect("a robustly unreachable target names the lost test");
                    let mut without = all.clone();
                    without[l.test.index()] = false;
                    prop_assert!(!diag(&without));
                    prop_assert_eq!(l.kappa.kappa(), kappa_of(&without));
                    prop_assert!(l.kappa.witness().verify(&u.design_graph(&without)));
                    let least = (0..t)
                        .map(|k| {
                            let mut w = all.clone();
                            w[k] = false;
                            kappa_of(&w)
                        })
                        .min()
                        .unwrap();
                    prop_assert_eq!(*max_robust_kappa, Some(least));
                    prop_assert_eq!(l.kappa.kappa(), least);
                } else {
                    prop_assert!(lost.is_none());
                }
            }
            Some(cost) => {
                prop_assert_eq!(out.status(), PlanStatus::Optimal, "{}", yaml);
                prop_assert!((out.cost().unwrap() - cost).abs() < 1e-6, "{} vs {}: {}", out.cost().unwrap(), cost, yaml);
                let sel = out.design().unwrap().selection(t);
                prop_assert!(robust(&sel));
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Robust ties against every robust subset: the count (exact below the
    /// limit), and the reported design is the first robust design of the
    /// optimal cost in test order, whether a tie was found by a swap of
    /// equal-cost tests or by the MILP.
    #[test]
    fn robust_ties_are_counted_against_every_robust_subset(yaml in prop_oneof![1 => random_spec(), 3 => tie_heavy_spec()], target in 1usize..=2, limit in prop_oneof![Just(1usize), Just(2), Just(3), Just(persys_plan::plan::TIE_LIMIT)]) {
        use persys_plan::plan::reference::optimal_designs_by;
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let t = spec.tests().len();
        prop_assume!(t <= 12);
        let required: Vec<bool> = spec.tests().iter().map(|x| x.required()).collect();
        let robust = |sel: &[bool]| robust_by_definition(&u, sel, target);
        let out = Planner::new(&spec, &u, &PlanSettings::new().with_tie_limit(limit)).unwrap().robust().plan(target).unwrap();
        let Some((cost, designs)) = optimal_designs_by(&spec, &required, &vec![false; t], robust) else {
            prop_assert_eq!(out.status(), PlanStatus::Unreachable, "{}", yaml);
            return Ok(());
        };
        prop_assert_eq!(out.status(), PlanStatus::Optimal, "{}", yaml);
        prop_assert!((out.cost().unwrap() - cost).abs() < 1e-6, "{}", yaml);
        let ties = out.ties().expect("an optimal plan counts its ties");
        let sel = out.design().unwrap().selection(t);
        if designs.len() < limit || sel == required {
            prop_assert!(ties.all(), "{} designs, count stopped early\n{}", designs.len(), yaml);
            prop_assert_eq!(ties.designs(), designs.len(), "{}", yaml);
        } else {
            prop_assert!(!ties.all());
            prop_assert!(ties.designs() >= limit && ties.designs() <= designs.len(), "{}", yaml);
        }
        prop_assert!(ties.first());
        let mut first = designs[0].clone();
        for d in &designs[1..] {
            if first_in_order(d, &first) { first = d.clone(); }
        }
        prop_assert_eq!(sel, first, "not the first robust tie in test order\n{}", yaml);
    }
}

/// Whether design `a` comes before design `b` in test order (written apart
/// from the planner's: the larger of the two binary numbers
/// `sum_k 2^k x_k` has the last differing flag set).
fn first_in_order(a: &[bool], b: &[bool]) -> bool {
    for k in (0..a.len()).rev() {
        if a[k] != b[k] {
            return b[k];
        }
    }
    false
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    /// Ties against every subset: the count of optimal designs (exact
    /// below the limit), and the reported design is the first of them in
    /// test order, the same from `--target-kappa`, a warm planner, the
    /// Pareto sweep and the budget answer, plain and robust.
    #[test]
    fn ties_are_counted_and_broken_the_same_way_in_every_mode(yaml in random_spec(), target in 0usize..=2, robust in proptest::bool::weighted(0.25), limit in prop_oneof![Just(1usize), Just(2), Just(3), Just(persys_plan::plan::TIE_LIMIT)]) {
        use persys_plan::plan::reference::optimal_designs_exhaustive;
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let t = spec.tests().len();
        let required: Vec<bool> = spec.tests().iter().map(|x| x.required()).collect();
        let fresh = || {
            let p = Planner::new(&spec, &u, &PlanSettings::new().with_tie_limit(limit)).unwrap();
            if robust { p.robust() } else { p }
        };
        let single = fresh().plan(target).unwrap();
        let Some(ties) = single.ties() else {
            prop_assert_ne!(single.status(), PlanStatus::Optimal);
            return Ok(());
        };
        let flags = |o: &persys_plan::plan::PlanOutcome| {
            let mut sel = vec![false; t];
            for s in o.selected() { sel[s.index()] = true; }
            sel
        };
        if !robust {
            let (cost, designs) = optimal_designs_exhaustive(&spec, &[&u], target, &required, &vec![false; t]).unwrap();
            prop_assert!((single.cost().unwrap() - cost).abs() < 1e-6);
            // Required tests alone have no ties to count.
            let only_required = flags(&single) == required;
            if designs.len() < limit || only_required {
                prop_assert!(ties.all(), "{} designs, count stopped early\n{}", designs.len(), yaml);
                prop_assert_eq!(ties.designs(), designs.len(), "{}", yaml);
            } else {
                prop_assert!(!ties.all());
                prop_assert!(ties.designs() >= limit && ties.designs() <= designs.len());
            }
            prop_assert!(ties.first());
            let mut first = designs[0].clone();
            for d in &designs[1..] {
                if first_in_order(d, &first) { first = d.clone(); }
            }
            prop_assert_eq!(flags(&single), first, "not the first tie in test order\n{}", yaml);
        }
        // The count's limit changes the search's path, not the design.
        let other = if limit == 1 { persys_plan::plan::TIE_LIMIT } else { 1 };
        let p = Planner::new(&spec, &u, &PlanSettings::new().with_tie_limit(other)).unwrap();
        let mut p = if robust { p.robust() } else { p };
        prop_assert_eq!(flags(&p.plan(target).unwrap()), flags(&single), "another limit, another design\n{}", yaml);
        let mut warm = fresh();
        warm.plan(target + 1).unwrap();
        prop_assert_eq!(flags(&warm.plan(target).unwrap()), flags(&single));
        let rows = fresh().pareto(&persys_plan::progress::no_progress).unwrap();
        if let Some(row) = rows.get(target) {
            prop_assert_eq!(flags(row), flags(&single), "Pareto picked another tie\n{}", yaml);
            // Past the limit the count depends on the search's path.
            if ties.all() {
                prop_assert_eq!(row.ties(), Some(ties));
            }
        }
        let budget = single.cost().unwrap();
        let answer = fresh().best_within_budget(budget, &persys_plan::progress::no_progress).unwrap();
        if let Some(p) = answer.plan().filter(|p| p.target() == target) {
            prop_assert_eq!(flags(p), flags(&single));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// With no node for tie queries the MILP is asked none, and what the
    /// ties then say is still true against every design: the design is
    /// optimal and one of the optimal designs, the count never exceeds
    /// them, it claims every design only when the required tests alone
    /// are the design, and "first in test order" only when it is.
    #[test]
    fn ties_without_tie_queries_claim_no_more_than_they_found(yaml in prop_oneof![1 => random_spec(), 2 => tie_heavy_spec()], target in 1usize..=2, robust in proptest::bool::ANY) {
        use persys_plan::plan::reference::optimal_designs_by;
        let spec = Spec::from_yaml_str(&yaml, "random.yaml").unwrap();
        let u = unroll(&spec, &Limits::default(), "random.yaml").unwrap();
        let t = spec.tests().len();
        prop_assume!(t <= 12);
        let required: Vec<bool> = spec.tests().iter().map(|x| x.required()).collect();
        let reaches = |sel: &[bool]| {
            if robust {
                robust_by_definition(&u, sel, target)
            } else {
                persys_plan::kappa::is_diagnosable(&u.design_graph(sel), target)
            }
        };
        let p = Planner::new(&spec, &u, &PlanSettings::new().with_tie_nodes(0)).unwrap();
        let out = if robust { p.robust() } else { p }.plan(target).unwrap();
        let Some((cost, designs)) = optimal_designs_by(&spec, &required, &vec![false; t], reaches) else {
            prop_assert_eq!(out.status(), PlanStatus::Unreachable, "{}", yaml);
            return Ok(());
        };
        prop_assert_eq!(out.status(), PlanStatus::Optimal, "{}", yaml);
        prop_assert!((out.cost().unwrap() - cost).abs() < 1e-6, "{}", yaml);
        let sel = out.design().unwrap().selection(t);
        prop_assert!(designs.contains(&sel), "not an optimal design\n{}", yaml);
        let ties = out.ties().expect("an optimal plan counts its ties");
        prop_assert!(ties.designs() >= 1 && ties.designs() <= designs.len(), "{}", yaml);
        if sel == required {
            prop_assert!(ties.all() && ties.first(), "{}", yaml);
        } else {
            prop_assert!(!ties.all(), "every design claimed without a query\n{}", yaml);
        }
        if ties.first() {
            let mut first = designs[0].clone();
            for d in &designs[1..] {
                if first_in_order(d, &first) { first = d.clone(); }
            }
            prop_assert_eq!(sel, first, "claimed the first in test order\n{}", yaml);
        }
    }
}

/// A plan's own MILP rounds report one progress step and its tie queries
/// another, after them: on av-stack's kappa-2 plan (at least 3 designs of
/// its cost, so tie queries run) both are seen, in that order.
#[test]
fn tie_queries_report_their_own_progress_step_after_the_plan() {
    use persys_plan::plan::{ROUND_STEP, TIES_STEP};
    let yaml = std::fs::read_to_string("specs/av-stack.yaml").unwrap();
    let spec = Spec::from_yaml_str(&yaml, "av-stack.yaml").unwrap();
    let u = unroll(&spec, &Limits::default(), "av-stack.yaml").unwrap();
    let steps = std::sync::Mutex::new(Vec::new());
    let out = Planner::new(&spec, &u, &PlanSettings::new())
        .unwrap()
        .plan_observed(2, &|p| {
            if p.step == ROUND_STEP || p.step == TIES_STEP {
                steps.lock().unwrap().push(p.step.to_string());
            }
        })
        .unwrap();
    assert_eq!(out.status(), PlanStatus::Optimal);
    assert!(
        out.ties().is_some_and(|t| t.designs() > 1),
        "{:?}",
        out.ties()
    );
    let steps = steps.into_inner().unwrap();
    let first_tie = steps.iter().position(|s| s == TIES_STEP);
    let last_round = steps.iter().rposition(|s| s == ROUND_STEP);
    assert!(
        matches!((last_round, first_tie), (Some(r), Some(t)) if r < t),
        "{steps:?}"
    );
}
