//! The planner: the cheapest set of candidate tests whose unrolled graph is
//! `K`-diagnosable, proven optimal (THEORY.md section 5).
//!
//! **Formulation.** A binary `x_k` per candidate test (selecting a test
//! switches on all of its unrolled edges), minimising `sum c_k x_k`, with
//!
//! * `x_k = 1` for required tests; excluded tests have no variable;
//! * one in-degree row per distinct node pattern: every node needs `K`
//!   distinct testers (`y_T <= sum_{k in T} x_k` for an edge produced by
//!   several tests `T`);
//! * distinguishability cuts, added lazily: for a set `S` with
//!   `ceil(|S|/2) + |∂S| <= K` in the current design, the pair of THEORY.md
//!   section 2 has sizes `<= K` and must be told apart, so some selected
//!   test must have an edge from outside `S ∪ ∂S` into `S`.
//!
//! **Loop.** Solve; compute the violated sets of the selected design with the
//! flow engine (one per violated node, up to a cap per round); if there are
//! none the design is `K`-diagnosable and, since every row is valid for
//! every `K`-diagnosable design, optimal; otherwise add the cuts and
//! re-solve. Each cut excludes the current design, so the loop terminates.
//! A greedy design (drop the most expensive tests while the target holds)
//! is the fallback answer if the time limit strikes before a proof. It is
//! not passed to HiGHS as a warm start: with one, HiGHS 1.16 reported a
//! non-optimal start as optimal on a case the exhaustive property test found.
//!
//! **Outcomes are values**: `optimal`, `unreachable` (with the best kappa the
//! candidates allow and its certificate), `time_limit` (with the best design
//! found and its recomputed kappa). Errors are for bad settings and solver
//! failures.
//!
//! ```
//! use persys_plan::{spec::Spec, unroll::unroll, limits::Limits};
//! use persys_plan::plan::{Planner, PlanSettings, PlanStatus};
//! let spec = Spec::from_yaml_str(r#"
//! name: triangle
//! window: { steps: 1 }
//! modules:
//!   - { name: a, rate_hz: 10 }
//!   - { name: b, rate_hz: 10 }
//!   - { name: c, rate_hz: 10 }
//! tests:
//!   - { name: ab, between: [a, b], cost: 1 }
//!   - { name: bc, between: [b, c], cost: 1 }
//!   - { name: ca, between: [c, a], cost: 5 }
//!   - { name: a-judges-c, tester: a, tested: c, cost: 2 }
//! "#, "triangle.yaml").unwrap();
//! let u = unroll(&spec, &Limits::default(), "triangle.yaml").unwrap();
//! let mut planner = Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
//! let out = planner.plan(1).unwrap();
//! assert_eq!(out.status, PlanStatus::Optimal);
//! assert_eq!(out.cost, Some(2.0)); // the comparisons ab and bc suffice
//! assert_eq!(out.kappa, Some(1));
//! ```

mod model;
pub mod reference;
pub mod settings;

use std::time::Instant;

use serde::Serialize;

use crate::error::InputError;
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::{self, violated_sets, witness, Witness};
use crate::spec::{Spec, TestId};
use crate::unroll::UnrolledGraph;
use model::{MilpOutcome, Rows};
pub use settings::{PlanSettings, SolverChoice};

/// How a planning run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// The design reaches the target and no cheaper design does.
    Optimal,
    /// No subset of the allowed candidates reaches the target.
    Unreachable,
    /// The time limit struck before optimality was proven.
    TimeLimit,
    /// The MILP solver failed; the best design found so far is reported.
    SolverError,
}

impl PlanStatus {
    /// The JSON / text spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            PlanStatus::Optimal => "optimal",
            PlanStatus::Unreachable => "unreachable",
            PlanStatus::TimeLimit => "time_limit",
            PlanStatus::SolverError => "solver_error",
        }
    }
}

/// Wall-clock times of a planning run, in seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PlanTiming {
    /// The whole run.
    pub total_s: f64,
    /// MILP solves.
    pub milp_s: f64,
    /// The LP relaxation for the bound.
    pub lp_s: f64,
    /// The kappa oracle (violated sets, final kappa).
    pub kappa_s: f64,
}

/// The result of planning for one target.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOutcome {
    /// How the run ended.
    pub status: PlanStatus,
    /// The target kappa.
    pub target: usize,
    /// The chosen tests (for `optimal`, and the best design found for
    /// `time_limit`), sorted by id.
    pub selected: Vec<TestId>,
    /// Total cost of `selected`.
    pub cost: Option<f64>,
    /// Optimum of the LP relaxation of the final row set: no design that
    /// reaches the target costs less.
    pub lp_bound: Option<f64>,
    /// kappa of the chosen design, recomputed by the kappa engine.
    pub kappa: Option<usize>,
    /// Certificate of the chosen design's kappa (why it is not higher).
    pub design_witness: Option<Witness>,
    /// For `unreachable`: kappa of the design with every allowed test.
    pub max_reachable: Option<usize>,
    /// For `unreachable`: the certificate of that maximum (two fault sets
    /// of size at most `max_reachable + 1` that no allowed test separates).
    pub unreachable_witness: Option<Witness>,
    /// Solve rounds of the row-generation loop.
    pub rounds: usize,
    /// Distinguishability cuts added in this run.
    pub cuts: usize,
    /// A solver failure that did not prevent an answer (a MILP error with a
    /// fallback design, or an LP bound that could not be computed).
    pub solver_error: Option<String>,
    /// Times.
    pub timing: PlanTiming,
}

/// Why planning failed (as opposed to an outcome such as `unreachable`).
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// Bad settings or names.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The MILP or LP solver failed.
    #[error("the {solver} solver failed: {message}")]
    Solver {
        /// Which solver.
        solver: &'static str,
        /// Its message.
        message: String,
    },
}

/// A planner over one unrolled spec; keeps its cuts between targets so a
/// Pareto sweep reuses them. A cut derived for target `K` is valid for every
/// target `>= K` and is only used for those.
pub struct Planner<'a> {
    spec: &'a Spec,
    unrolled: &'a UnrolledGraph,
    settings: PlanSettings,
    allowed: Vec<bool>,
    fixed: Vec<bool>,
    rows: Rows,
    full: DiagGraph,
    full_kappa: Option<(usize, Witness)>,
}

impl<'a> Planner<'a> {
    /// Validates the settings and builds the in-degree rows.
    pub fn new(
        spec: &'a Spec,
        unrolled: &'a UnrolledGraph,
        settings: &PlanSettings,
    ) -> Result<Self, PlanError> {
        settings.validate(spec)?;
        let t = spec.tests().len();
        let mut allowed = vec![true; t];
        for &e in &settings.exclude {
            allowed[e.index()] = false;
        }
        let mut fixed: Vec<bool> = spec.tests().iter().map(|x| x.required()).collect();
        for &r in &settings.require {
            fixed[r.index()] = true;
        }
        let costs = spec.tests().iter().map(|x| x.cost()).collect();
        let mut rows = Rows::new(costs, allowed.clone(), fixed.clone());
        let g = unrolled.graph();
        for v in 0..g.node_count() as u32 {
            let lo_sets: Vec<Vec<u32>> = g
                .testers(NodeId(v))
                .iter()
                .filter_map(|&u| {
                    let e = g.edge_index(NodeId(u), NodeId(v))?;
                    let set: Vec<u32> = unrolled
                        .edge_tests(e)
                        .iter()
                        .filter(|k| allowed[k.index()])
                        .map(|k| k.0)
                        .collect();
                    (!set.is_empty()).then_some(set)
                })
                .collect();
            rows.add_indeg(lo_sets);
        }
        let full = unrolled.design_graph(&allowed);
        Ok(Planner {
            spec,
            unrolled,
            settings: settings.clone(),
            allowed,
            fixed,
            rows,
            full,
            full_kappa: None,
        })
    }

    /// kappa of the design with every allowed test, with its certificate.
    pub fn max_kappa(&mut self) -> (usize, Witness) {
        if let Some(x) = &self.full_kappa {
            return x.clone();
        }
        let x = design_kappa(&self.full);
        self.full_kappa = Some(x.clone());
        x
    }

    fn selection_cost(&self, sel: &[bool]) -> f64 {
        sel.iter()
            .enumerate()
            .filter(|(_, &on)| on)
            .map(|(k, _)| self.spec.tests()[k].cost())
            .sum()
    }

    fn ids(sel: &[bool]) -> Vec<TestId> {
        sel.iter()
            .enumerate()
            .filter(|(_, &on)| on)
            .map(|(k, _)| TestId(k as u32))
            .collect()
    }

    /// Greedy: from every allowed test, drop tests from the most expensive
    /// down while the design stays `target`-diagnosable.
    fn greedy(&self, target: usize) -> Vec<bool> {
        let mut sel = self.allowed.clone();
        let mut order: Vec<usize> = (0..sel.len())
            .filter(|&k| sel[k] && !self.fixed[k])
            .collect();
        order.sort_by(|&a, &b| {
            let (ca, cb) = (self.spec.tests()[a].cost(), self.spec.tests()[b].cost());
            cb.total_cmp(&ca).then(a.cmp(&b))
        });
        for k in order {
            sel[k] = false;
            if !kappa::is_diagnosable(&self.unrolled.design_graph(&sel), target) {
                sel[k] = true;
            }
        }
        sel
    }

    /// The cheapest design reaching `target`.
    pub fn plan(&mut self, target: usize) -> Result<PlanOutcome, PlanError> {
        let start = Instant::now();
        let mut timing = PlanTiming::default();
        let n = self.unrolled.graph().node_count();
        let tk = Instant::now();
        let reachable = if n > 2 * target {
            kappa::is_diagnosable(&self.full, target)
        } else {
            false
        };
        if !reachable {
            let (k, w) = self.max_kappa();
            timing.kappa_s = tk.elapsed().as_secs_f64();
            timing.total_s = start.elapsed().as_secs_f64();
            return Ok(PlanOutcome {
                status: PlanStatus::Unreachable,
                target,
                selected: Vec::new(),
                cost: None,
                lp_bound: None,
                kappa: None,
                design_witness: None,
                max_reachable: Some(k),
                unreachable_witness: Some(w),
                rounds: 0,
                cuts: 0,
                solver_error: None,
                timing,
            });
        }
        let incumbent = self.greedy(target);
        timing.kappa_s += tk.elapsed().as_secs_f64();
        let incumbent_cost = self.selection_cost(&incumbent);
        let cuts_before = self.rows.cuts_for(target);
        let mut rounds = 0;
        let status;
        let chosen: Vec<bool>;
        let mut solver_error = None;
        loop {
            rounds += 1;
            let remaining = self.settings.time_limit_s - start.elapsed().as_secs_f64();
            if remaining <= 0.0 {
                status = PlanStatus::TimeLimit;
                chosen = incumbent.clone();
                break;
            }
            let tm = Instant::now();
            let out = match self.settings.fault {
                Some(settings::InjectedFault::Milp) => {
                    MilpOutcome::Error("injected MILP failure".into())
                }
                _ => model::solve_milp(
                    &self.rows,
                    target,
                    self.settings.solver,
                    remaining,
                    self.settings.verbose,
                ),
            };
            timing.milp_s += tm.elapsed().as_secs_f64();
            let (sel, proven) = match out {
                MilpOutcome::Optimal(sel) => (sel, true),
                MilpOutcome::TimeLimit(Some(sel)) => (sel, false),
                MilpOutcome::TimeLimit(None) => {
                    status = PlanStatus::TimeLimit;
                    chosen = incumbent.clone();
                    break;
                }
                MilpOutcome::Infeasible => {
                    return Err(PlanError::Solver {
                        solver: self.settings.solver.as_str(),
                        message: "the MILP is infeasible although the full candidate set reaches the target; this is a bug".into(),
                    })
                }
                MilpOutcome::Error(message) => {
                    // Keep the greedy design (it reaches the target) so the
                    // user still gets an answer, marked as a solver failure.
                    status = PlanStatus::SolverError;
                    solver_error = Some(format!("{}: {message}", self.settings.solver.as_str()));
                    chosen = incumbent.clone();
                    break;
                }
            };
            let tk = Instant::now();
            let design = self.unrolled.design_graph(&sel);
            let sets = violated_sets(&design, target, self.settings.max_cuts_per_round);
            timing.kappa_s += tk.elapsed().as_secs_f64();
            if sets.is_empty() {
                status = if proven {
                    PlanStatus::Optimal
                } else {
                    PlanStatus::TimeLimit
                };
                let better = self.selection_cost(&sel) <= incumbent_cost;
                chosen = if proven || better { sel } else { incumbent };
                break;
            }
            let mut added = 0;
            for s in &sets {
                if let Some(cut) = self.cut_for(&design, s) {
                    if self.rows.add_cut(cut, target) {
                        added += 1;
                    }
                }
            }
            if added == 0 {
                return Err(PlanError::Solver {
                    solver: self.settings.solver.as_str(),
                    message: "row generation produced no new cut; this is a bug".into(),
                });
            }
            if !proven {
                // A time-limited point that is not K-diagnosable: keep going
                // with the cuts while time remains.
                continue;
            }
        }
        let tk = Instant::now();
        let chosen = self.prune_free_tests(chosen, target);
        timing.kappa_s += tk.elapsed().as_secs_f64();
        let tl = Instant::now();
        let lp = match self.settings.fault {
            Some(settings::InjectedFault::Lp) => Err("injected LP failure".to_string()),
            _ => model::solve_lp(&self.rows, target),
        };
        let lp_bound = match lp {
            Ok(v) => Some((v * 1e6).round() / 1e6),
            Err(message) => {
                let msg = format!("clarabel (LP bound): {message}");
                solver_error = Some(match solver_error {
                    Some(prev) => format!("{prev}; {msg}"),
                    None => msg,
                });
                // The design keeps its status (the MILP proof does not need
                // the bound); only the bound is missing.
                None
            }
        };
        timing.lp_s = tl.elapsed().as_secs_f64();
        let tk = Instant::now();
        let design = self.unrolled.design_graph(&chosen);
        let (k, w) = design_kappa(&design);
        timing.kappa_s += tk.elapsed().as_secs_f64();
        timing.total_s = start.elapsed().as_secs_f64();
        Ok(PlanOutcome {
            status,
            target,
            cost: Some(self.selection_cost(&chosen)),
            selected: Self::ids(&chosen),
            lp_bound,
            kappa: Some(k),
            design_witness: Some(w),
            max_reachable: None,
            unreachable_witness: None,
            rounds,
            cuts: self.rows.cuts_for(target) - cuts_before,
            solver_error,
            timing,
        })
    }

    /// Drops selected zero-cost tests that the target does not need (the
    /// solver may switch them on for free), in id order. The cost, and so
    /// optimality, is unchanged; the design gets smaller.
    fn prune_free_tests(&self, mut sel: Vec<bool>, target: usize) -> Vec<bool> {
        for k in 0..sel.len() {
            if sel[k] && !self.fixed[k] && self.spec.tests()[k].cost() == 0.0 {
                sel[k] = false;
                if !kappa::is_diagnosable(&self.unrolled.design_graph(&sel), target) {
                    sel[k] = true;
                }
            }
        }
        sel
    }

    /// The cut of a violated set `S` of `design`: the allowed tests with an
    /// edge from outside `S ∪ ∂S` into `S`.
    fn cut_for(&self, design: &DiagGraph, s: &[NodeId]) -> Option<Vec<u32>> {
        let g = self.unrolled.graph();
        let mut inside = vec![false; g.node_count()];
        for v in s {
            inside[v.index()] = true;
        }
        for v in witness::boundary(design, s) {
            inside[v.index()] = true;
        }
        let mut cut = Vec::new();
        for &w in s {
            for &u in g.testers(w) {
                if inside[u as usize] {
                    continue;
                }
                if let Some(e) = g.edge_index(NodeId(u), w) {
                    cut.extend(
                        self.unrolled
                            .edge_tests(e)
                            .iter()
                            .filter(|k| self.allowed[k.index()])
                            .map(|k| k.0),
                    );
                }
            }
        }
        (!cut.is_empty()).then_some(cut)
    }

    /// The minimum cost for every target from 0 to the largest reachable,
    /// reusing cuts between targets.
    pub fn pareto(&mut self) -> Result<Vec<PlanOutcome>, PlanError> {
        let (kmax, _) = self.max_kappa();
        (0..=kmax).map(|k| self.plan(k)).collect()
    }

    /// The largest target reachable within `budget`, with its cheapest
    /// design; `None` when even target 0 (the required tests) costs more.
    pub fn best_within_budget(&mut self, budget: f64) -> Result<Option<PlanOutcome>, PlanError> {
        let (kmax, _) = self.max_kappa();
        let mut best = None;
        for k in 0..=kmax {
            let out = self.plan(k)?;
            match (out.status, out.cost) {
                (PlanStatus::Optimal, Some(c)) if c <= budget + 1e-9 => best = Some(out),
                (PlanStatus::Optimal, _) => break,
                // Without a proof we cannot say the next target is out of
                // budget; report what we have.
                _ => {
                    best = best.or(Some(out));
                    break;
                }
            }
        }
        Ok(best)
    }

    /// The settings in force.
    pub fn settings(&self) -> &PlanSettings {
        &self.settings
    }
}

/// kappa and certificate of a design graph (`n >= 1`).
fn design_kappa(g: &DiagGraph) -> (usize, Witness) {
    match kappa::kappa(g) {
        Ok(r) => (
            r.kappa.unwrap_or(0),
            r.witness
                .unwrap_or_else(|| Witness::from_set(g, &[NodeId(0)])),
        ),
        Err(_) => (
            0,
            Witness {
                f1: vec![],
                f2: vec![],
                set: vec![],
                boundary: vec![],
            },
        ),
    }
}
