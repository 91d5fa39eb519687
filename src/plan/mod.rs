//! The planner: the cheapest set of candidate tests whose unrolled graph is
//! `K`-diagnosable, proven optimal (docs/theory.md §5).
//!
//! **Formulation.** A binary `x_k` per candidate test (selecting a test
//! switches on all of its unrolled edges), minimising `sum c_k x_k`, with
//!
//! * `x_k = 1` for required tests; excluded tests have no variable;
//! * one in-degree row per distinct node pattern: every node needs `K`
//!   distinct testers (`y_T <= sum_{k in T} x_k` for an edge produced by
//!   several tests `T`);
//! * distinguishability cuts, added lazily: for a set `S` with
//!   `ceil(|S|/2) + |∂S| <= K` in the current design, the pair of docs/theory.md
//!   section 2 has sizes `<= K` and must be told apart, so some selected
//!   test must have an edge from outside `S ∪ ∂S` into `S`.
//!
//! **Loop.** Solve; compute the violated sets of the selected design with the
//! flow engine (one per violated node, up to a cap per round); if there are
//! none the design is `K`-diagnosable and, since every row is valid for
//! every `K`-diagnosable design, optimal; otherwise add the cuts and
//! re-solve. Each cut excludes the current design, so the loop terminates.
//! A greedy design (drop the most expensive tests while the target holds)
//! is the fallback answer if the time limit strikes or the solver fails
//! before a proof; it is computed only then. It is not passed to HiGHS as a
//! warm start: with one, HiGHS 1.16 reported a non-optimal start as optimal
//! on a case the exhaustive property test found.
//!
//! **The LP bound** ([`LpBound`]) is the optimum of the LP relaxation of the
//! in-degree rows alone (every execution needs `K` distinct selected
//! testers), with required and excluded tests fixed. Every `K`-diagnosable
//! design satisfies those rows, so no such design costs less. It depends on
//! the spec, the window, the target and the fixings only, never on the cuts
//! a mode happened to generate, so `--target-kappa`, `--pareto` and
//! `--budget` report the same number. It is rounded *down* to 6 decimals
//! after a relative margin of 1e-7 for the interior-point solver's accuracy,
//! so rounding never lifts it above the true LP value.
//!
//! **The MILP's own report** ([`MilpStats`]): for the last MILP solved
//! (the round whose design was accepted, or the one the time limit
//! stopped), HiGHS's status, objective, best bound and relative gap, and
//! its branch-and-bound node count, read from the solver as it reports
//! them. Its rows are the in-degree rows and the cuts found so far, all
//! valid for every `K`-diagnosable design, so its best bound is a lower
//! bound on every such design's cost too (within HiGHS's tolerances; it is
//! not recomputed, unlike the LP bound). HiGHS is run with relative gap 0
//! and absolute gap 1e-9, so `optimal` means the gap is at most 1e-9.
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
//! assert_eq!(out.status(), PlanStatus::Optimal);
//! assert_eq!(out.cost(), Some(2.0)); // the comparisons ab and bc suffice
//! assert_eq!(out.kappa(), Some(1));
//! ```

mod backend;
mod error;
mod model;
pub mod reference;
pub mod settings;

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;

use crate::error::InputError;
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::{self, violated_sets, witness, Kappa};
use crate::spec::{Spec, TestId};
use crate::unroll::UnrolledGraph;
pub use error::{PlanError, SolverError, SolverStage};
use model::{MilpOutcome, Rows};
pub use model::{MilpStats, MilpStatus};
pub use settings::{PlanSettings, SolverChoice};

/// How a planning run ended: the kind of a [`PlanResult`], for tables and
/// exit codes. The evidence lives in the [`PlanResult`] variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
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
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PlanTiming {
    /// The whole run.
    pub total_s: f64,
    /// MILP solves.
    pub milp_s: f64,
    /// The LP relaxation for the bound.
    pub lp_s: f64,
    /// The kappa oracle (violated sets, final kappa, fallback design).
    pub kappa_s: f64,
}

/// The LP lower bound on the cost of any design reaching the target (see
/// the module documentation for exactly what it is).
#[derive(Clone, Debug, PartialEq)]
pub enum LpBound {
    /// The bound, rounded down.
    Bound(f64),
    /// The LP solver failed; the design's status does not depend on it.
    Failed(SolverError),
}

impl LpBound {
    /// The bound, if it was computed.
    pub fn value(&self) -> Option<f64> {
        match self {
            LpBound::Bound(v) => Some(*v),
            LpBound::Failed(_) => None,
        }
    }
}

/// A design: selected tests, their cost, and the design's kappa recomputed
/// by the kappa engine (with its witness).
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    selected: Vec<TestId>,
    required: Vec<TestId>,
    cost: f64,
    kappa: Kappa,
    window: usize,
}

impl Design {
    /// The selected tests, sorted by id.
    pub fn selected(&self) -> &[TestId] {
        &self.selected
    }
    /// Whether test `t` was forced into the design (`required: true` in
    /// the spec or `--require`).
    pub fn is_required(&self, t: TestId) -> bool {
        self.required.binary_search(&t).is_ok()
    }
    /// Total cost of the selected tests.
    pub fn cost(&self) -> f64 {
        self.cost
    }
    /// The design's kappa with its certificate (recomputed, never assumed):
    /// over several windows, the least, with the worst window's pair.
    pub fn kappa(&self) -> &Kappa {
        &self.kappa
    }
    /// The window (an index into the planner's windows) whose graph the
    /// design's witness pair belongs to: the first with the least kappa.
    pub fn window(&self) -> usize {
        self.window
    }
    /// The selection as one flag per candidate test.
    pub fn selection(&self, test_count: usize) -> Vec<bool> {
        let mut sel = vec![false; test_count];
        for t in &self.selected {
            if let Some(x) = sel.get_mut(t.index()) {
                *x = true;
            }
        }
        sel
    }
}

/// The result of planning for one target; each variant carries exactly the
/// evidence of its outcome.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanResult {
    /// The design reaches the target and is proven the cheapest.
    Optimal {
        /// The design.
        design: Design,
        /// The LP lower bound.
        lp_bound: LpBound,
    },
    /// The time limit struck: the best design found (it reaches the target;
    /// optimality not proven).
    TimeLimit {
        /// The design.
        design: Design,
        /// The LP lower bound.
        lp_bound: LpBound,
    },
    /// The MILP solver failed: the greedy fallback design (it reaches the
    /// target; optimality not proven).
    SolverFailed {
        /// The fallback design.
        design: Design,
        /// What failed.
        error: SolverError,
        /// The LP lower bound.
        lp_bound: LpBound,
    },
    /// No subset of the allowed candidates reaches the target.
    Unreachable {
        /// kappa of the design with every allowed test, with the witness
        /// pair that no allowed test separates.
        max_kappa: Kappa,
        /// For a robust plan whose target every allowed test together
        /// reaches: the allowed test whose loss leaves the target
        /// unreachable, with kappa of the allowed tests without it (its
        /// witness pair is separated by no remaining allowed test, checked).
        lost: Option<LostTest>,
        /// For a robust plan: the largest kappa that every allowed test
        /// keeps after losing any one of them (the largest reachable robust
        /// target); `None` when not computed (a plain plan, a target the
        /// allowed tests miss even without a loss, or the time limit).
        max_robust_kappa: Option<usize>,
        /// Whether the window simply has too few executions
        /// (`n < 2K + 1`).
        too_few_nodes: bool,
    },
    /// The time limit struck before a robust planner could decide whether
    /// any design reaches the target (checking the allowed tests against
    /// the loss of each one): no design, nothing concluded.
    Undecided {
        /// kappa of the design with every allowed test.
        max_kappa: Kappa,
        /// Lost-test checks done, of `total`.
        checked: usize,
        /// Allowed tests to check.
        total: usize,
    },
}

/// An allowed test whose loss leaves a robust target unreachable.
#[derive(Clone, Debug, PartialEq)]
pub struct LostTest {
    /// The test.
    pub test: TestId,
    /// kappa of the allowed tests without it, with its witness pair.
    pub kappa: Kappa,
}

/// What a planning run reports while it works, for progress displays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanProgress {
    /// A MILP round starts.
    Round(usize),
    /// A robust planner checks a design against the loss of each of its
    /// tests: `remaining` checks left in this pass (`round` 0 before the
    /// first MILP).
    LostTests {
        /// The MILP round (0: before the first).
        round: usize,
        /// Checks left in this pass.
        remaining: usize,
    },
}

/// The deadline and progress display of one planning run.
struct Run<'c> {
    /// `None`: a limit beyond what the clock can represent, so no limit.
    deadline: Option<Instant>,
    progress: &'c dyn Fn(PlanProgress),
    round: std::cell::Cell<usize>,
}

impl Run<'_> {
    fn out_of_time(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// The time limit struck in the middle of a check; `checked` of its
/// lost-test checks were done.
struct OutOfTime {
    checked: usize,
}

/// Whether a selection reaches a target.
enum Reach {
    Yes,
    /// Not even without a loss.
    No,
    /// Only until the loss of this selected test (robust planners).
    NotAfterLosing(usize),
}

/// The result of planning for one target, with the run's statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOutcome {
    target: usize,
    result: PlanResult,
    /// The window whose graph names the result's witness pair.
    witness_window: usize,
    milp: Option<MilpStats>,
    rounds: usize,
    cuts: usize,
    timing: PlanTiming,
    robust: bool,
}

impl PlanOutcome {
    /// Whether the plan asked for robustness to the loss of any one test.
    pub fn robust(&self) -> bool {
        self.robust
    }
    /// The target kappa.
    pub fn target(&self) -> usize {
        self.target
    }
    /// The window (an index into the planner's windows) whose graph the
    /// result's witness pair is named in: the design's worst window, or for
    /// an unreachable target the window of the pair shown.
    pub fn witness_window(&self) -> usize {
        self.witness_window
    }
    /// The outcome with its evidence.
    pub fn result(&self) -> &PlanResult {
        &self.result
    }
    /// The kind of outcome.
    pub fn status(&self) -> PlanStatus {
        match self.result {
            PlanResult::Optimal { .. } => PlanStatus::Optimal,
            PlanResult::TimeLimit { .. } => PlanStatus::TimeLimit,
            PlanResult::SolverFailed { .. } => PlanStatus::SolverError,
            PlanResult::Unreachable { .. } => PlanStatus::Unreachable,
            PlanResult::Undecided { .. } => PlanStatus::TimeLimit,
        }
    }
    /// The design, for every outcome but `unreachable`.
    pub fn design(&self) -> Option<&Design> {
        match &self.result {
            PlanResult::Optimal { design, .. }
            | PlanResult::TimeLimit { design, .. }
            | PlanResult::SolverFailed { design, .. } => Some(design),
            PlanResult::Unreachable { .. } | PlanResult::Undecided { .. } => None,
        }
    }
    /// The LP bound, when there is a design and the LP solved.
    pub fn lp_bound(&self) -> Option<f64> {
        match &self.result {
            PlanResult::Optimal { lp_bound, .. }
            | PlanResult::TimeLimit { lp_bound, .. }
            | PlanResult::SolverFailed { lp_bound, .. } => lp_bound.value(),
            PlanResult::Unreachable { .. } | PlanResult::Undecided { .. } => None,
        }
    }
    /// Every solver failure of the run (MILP and LP).
    pub fn solver_errors(&self) -> Vec<&SolverError> {
        let mut out = Vec::new();
        match &self.result {
            PlanResult::SolverFailed {
                error, lp_bound, ..
            } => {
                out.push(error);
                if let LpBound::Failed(e) = lp_bound {
                    out.push(e);
                }
            }
            PlanResult::Optimal { lp_bound, .. } | PlanResult::TimeLimit { lp_bound, .. } => {
                if let LpBound::Failed(e) = lp_bound {
                    out.push(e);
                }
            }
            PlanResult::Unreachable { .. } | PlanResult::Undecided { .. } => {}
        }
        out
    }
    /// The design's cost, when there is a design.
    pub fn cost(&self) -> Option<f64> {
        self.design().map(Design::cost)
    }
    /// The design's kappa, when there is a design.
    pub fn kappa(&self) -> Option<usize> {
        self.design().map(|d| d.kappa().kappa())
    }
    /// The selected tests (empty when unreachable).
    pub fn selected(&self) -> &[TestId] {
        self.design().map_or(&[], Design::selected)
    }
    /// What HiGHS reported about the last MILP of the run; `None` when no
    /// MILP ran (target 0, unreachable, an injected failure) or the solver
    /// does not report it (CBC), or the solver failed.
    pub fn milp(&self) -> Option<&MilpStats> {
        self.milp.as_ref()
    }
    /// Solve rounds of the row-generation loop.
    pub fn rounds(&self) -> usize {
        self.rounds
    }
    /// Distinguishability cuts added in this run.
    pub fn cuts(&self) -> usize {
        self.cuts
    }
    /// Times.
    pub fn timing(&self) -> PlanTiming {
        self.timing
    }
}

/// The answer to "the largest kappa within a budget".
#[derive(Clone, Debug, PartialEq)]
pub enum BudgetOutcome {
    /// The design is optimal for its target, costs at most the budget, and
    /// the next target is proven to cost more (or is unreachable).
    Largest(PlanOutcome),
    /// The design reaches its target within the budget, but planning for
    /// `unknown_from` stopped without a proof (time limit or solver
    /// failure), so a larger kappa within budget is not ruled out.
    AtLeast {
        /// The best design known to fit the budget.
        plan: PlanOutcome,
        /// The first target whose cost within budget is unknown.
        unknown_from: usize,
    },
    /// The required tests alone cost more than the budget.
    OverBudget {
        /// Cost of the required tests.
        required_cost: f64,
    },
}

impl BudgetOutcome {
    /// The design's plan, unless the required tests alone are over budget.
    pub fn plan(&self) -> Option<&PlanOutcome> {
        match self {
            BudgetOutcome::Largest(p) | BudgetOutcome::AtLeast { plan: p, .. } => Some(p),
            BudgetOutcome::OverBudget { .. } => None,
        }
    }
}

/// A planner over one unrolled spec; keeps its cuts between targets so a
/// Pareto sweep reuses them. A cut derived for target `K` is valid for every
/// target `>= K` and is only used for those.
#[derive(Clone)]
pub struct Planner<'a> {
    spec: &'a Spec,
    /// The windows every design must hold in (docs/theory.md §13); one for
    /// the start-up window alone.
    windows: Vec<&'a UnrolledGraph>,
    settings: PlanSettings,
    allowed: Vec<bool>,
    fixed: Vec<bool>,
    rows: Rows,
    /// Each window's graph with every allowed test.
    full: Vec<DiagGraph>,
    full_kappa: Option<(usize, Kappa)>,
    /// Plan for designs that stay K-diagnosable after losing any one
    /// selected test (docs/theory.md §12).
    robust: bool,
    /// Executions that must be settled (own kappa at least the target) in
    /// a given window: `(window index, node)` (docs/theory.md §15).
    local: Vec<(usize, NodeId)>,
    /// Only the local requirements count: no window need be
    /// K-diagnosable as a whole.
    local_only: bool,
    /// The solver.
    backend: std::sync::Arc<dyn backend::Backend>,
}

/// Rounds an LP optimum down so that solver accuracy and decimal rounding
/// never lift it above the true value.
fn sound_lp_bound(v: f64) -> f64 {
    let margin = 1e-7 * v.abs().max(1.0);
    (((v - margin) * 1e6).floor() / 1e6).max(0.0)
}

impl<'a> Planner<'a> {
    /// Validates the settings and builds the in-degree rows.
    pub fn new(
        spec: &'a Spec,
        unrolled: &'a UnrolledGraph,
        settings: &PlanSettings,
    ) -> Result<Self, PlanError> {
        Self::over_windows(spec, vec![unrolled], settings)
    }

    /// A planner whose designs must hold in every one of `windows` (the
    /// windows a running monitor evaluates, docs/theory.md §13): one set of
    /// test variables, the in-degree rows and cuts of every window (rows
    /// with the same tests merged), each design checked in every window.
    pub fn over_windows(
        spec: &'a Spec,
        windows: Vec<&'a UnrolledGraph>,
        settings: &PlanSettings,
    ) -> Result<Self, PlanError> {
        settings.validate(spec)?;
        let bad = windows.is_empty()
            || windows
                .iter()
                .any(|u| u.graph().node_count() == 0 || u.test_count() != spec.tests().len());
        if bad {
            return Err(InputError::whole(
                "planner",
                "the unrolled graph has no executions, or was not unrolled from this spec",
            )
            .with_hint("check the window: every module must run at least once in it")
            .into());
        }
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
        for u in &windows {
            rows = Self::indegree_rows(u, rows);
        }
        let full = windows.iter().map(|u| u.design_graph(&allowed)).collect();
        Ok(Planner {
            spec,
            windows,
            settings: settings.clone(),
            allowed,
            fixed,
            rows,
            full,
            full_kappa: None,
            robust: false,
            local: Vec::new(),
            local_only: false,
            backend: backend::backend_for(settings.solver),
        })
    }

    /// The same planner on another solver (the tests' failing one).
    #[cfg(test)]
    pub(crate) fn with_backend(mut self, backend: std::sync::Arc<dyn backend::Backend>) -> Self {
        self.backend = backend;
        self
    }

    /// The same planner, with executions that must also be settled (their
    /// own kappa at least the target) in given windows: `(window index,
    /// node)` pairs over this planner's windows (docs/theory.md §15).
    /// Every design it returns meets them; it is the cheapest that does.
    pub fn with_local_requirements(mut self, local: Vec<(usize, NodeId)>) -> Planner<'a> {
        self.local = local;
        self
    }

    /// A planner for the local requirements `local` alone: the cheapest
    /// design that settles each listed execution in its window (own kappa
    /// at least the target), with no window required to be K-diagnosable
    /// as a whole. Its rows are the in-degree rows of those executions and
    /// the cuts of their violated local sets.
    pub fn only_local_requirements(mut self, local: Vec<(usize, NodeId)>) -> Planner<'a> {
        let costs = self.spec.tests().iter().map(|x| x.cost()).collect();
        let mut rows = Rows::new(costs, self.allowed.clone(), self.fixed.clone());
        for &(w, v) in &local {
            let sets = Self::testers_of(self.windows[w], v, &rows);
            rows.add_indeg(sets);
        }
        self.rows = rows;
        self.local = local;
        self.local_only = true;
        self
    }

    /// The local requirements no design can meet (with every allowed
    /// test, the execution's own kappa is below `target` in its window).
    pub fn unmet_local_requirements(&self, target: usize) -> Vec<(usize, NodeId)> {
        self.local
            .iter()
            .copied()
            .filter(|&(w, v)| local_kappa_of(&self.full[w], v) < target)
            .collect()
    }

    /// `v`'s testers in `unrolled`, each as the set of allowed tests
    /// producing that edge: the terms of its in-degree row.
    fn testers_of(unrolled: &UnrolledGraph, v: NodeId, rows: &Rows) -> Vec<Vec<u32>> {
        unrolled
            .graph()
            .in_edges(v)
            .iter()
            .filter_map(|&e| {
                let set: Vec<u32> = unrolled
                    .edge_tests(e as usize)
                    .iter()
                    .filter(|k| rows.allowed[k.index()])
                    .map(|k| k.0)
                    .collect();
                (!set.is_empty()).then_some(set)
            })
            .collect()
    }

    /// One in-degree row per node: its testers, each as the set of allowed
    /// tests producing that edge.
    fn indegree_rows(unrolled: &UnrolledGraph, mut rows: Rows) -> Rows {
        for v in unrolled.graph().node_ids() {
            let sets = Self::testers_of(unrolled, v, &rows);
            rows.add_indeg(sets);
        }
        rows
    }

    /// A planner for *robust* designs: K-diagnosable, and still
    /// K-diagnosable after losing any one selected test (docs/theory.md
    /// §12). Its lost-test cuts are its own (they are not valid for plain
    /// plans).
    pub fn robust(&self) -> Planner<'a> {
        // The plain cuts hold for robust designs too (they are
        // K-diagnosable); the robust cuts stay in this copy's rows, so they
        // never reach plain plans.
        let mut p = self.clone();
        p.robust = true;
        p
    }

    /// Whether selection `sel` reaches `target` (and, for a robust planner,
    /// keeps it after losing any one selected test). Only a robust planner
    /// can run out of time here: it checks one loss at a time, against the
    /// run's deadline.
    fn reach(&self, sel: &[bool], target: usize, run: &Run<'_>) -> Result<Reach, OutOfTime> {
        if !self.diagnosable(sel, target) {
            return Ok(Reach::No);
        }
        if !self.robust {
            return Ok(Reach::Yes);
        }
        let tests: Vec<usize> = (0..sel.len()).filter(|&k| sel[k]).collect();
        let mut without = sel.to_vec();
        for (i, &k) in tests.iter().enumerate() {
            if run.out_of_time() {
                return Err(OutOfTime { checked: i });
            }
            (run.progress)(PlanProgress::LostTests {
                round: run.round.get(),
                remaining: tests.len() - i,
            });
            without[k] = false;
            let keeps = self.diagnosable(&without, target);
            without[k] = true;
            if !keeps {
                return Ok(Reach::NotAfterLosing(k));
            }
        }
        Ok(Reach::Yes)
    }

    /// Whether selection `sel` is `target`-diagnosable in every window and
    /// meets the local requirements.
    fn diagnosable(&self, sel: &[bool], target: usize) -> bool {
        if self.local.is_empty() {
            return self
                .windows
                .iter()
                .all(|u| kappa::is_diagnosable(&u.design_graph(sel), target));
        }
        let graphs: Vec<DiagGraph> = self.windows.iter().map(|u| u.design_graph(sel)).collect();
        (self.local_only || graphs.iter().all(|g| kappa::is_diagnosable(g, target)))
            && self
                .local
                .iter()
                .all(|&(w, v)| local_kappa_of(&graphs[w], v) >= target)
    }

    /// The least kappa over the windows of selection `sel`, with the first
    /// window attaining it.
    fn least_kappa(&self, sel: &[bool]) -> Result<(usize, Kappa), PlanError> {
        self.least_of(self.windows.iter().map(|u| u.design_graph(sel)))
    }

    fn least_of(
        &self,
        graphs: impl Iterator<Item = DiagGraph>,
    ) -> Result<(usize, Kappa), PlanError> {
        let mut best: Option<(usize, Kappa)> = None;
        for (i, g) in graphs.enumerate() {
            let k = graph_kappa(&g)?;
            if best.as_ref().is_none_or(|(_, b)| k.kappa() < b.kappa()) {
                best = Some((i, k));
            }
        }
        best.ok_or_else(|| PlanError::Input(InputError::whole("planner", "no window to plan for")))
    }

    /// The windows the planner's designs must hold in.
    pub fn windows(&self) -> &[&'a UnrolledGraph] {
        &self.windows
    }

    /// [`Planner::reach`] as a yes or no.
    fn reaches(&self, sel: &[bool], target: usize, run: &Run<'_>) -> Result<bool, OutOfTime> {
        Ok(matches!(self.reach(sel, target, run)?, Reach::Yes))
    }

    /// kappa of the design with every allowed test, with its certificate.
    pub fn max_kappa(&mut self) -> Result<Kappa, PlanError> {
        Ok(self.max_kappa_in()?.1)
    }

    /// [`Planner::max_kappa`] with the window it is attained in.
    fn max_kappa_in(&mut self) -> Result<(usize, Kappa), PlanError> {
        if let Some(x) = &self.full_kappa {
            return Ok(x.clone());
        }
        let x = self.least_of(self.full.iter().cloned())?;
        self.full_kappa = Some(x.clone());
        Ok(x)
    }

    fn selection_cost(&self, sel: &[bool]) -> f64 {
        // An empty float sum is -0.0; adding 0.0 makes it print as 0.
        sel.iter()
            .enumerate()
            .filter(|(_, &on)| on)
            .map(|(k, _)| self.spec.tests()[k].cost())
            .sum::<f64>()
            + 0.0
    }

    fn ids(sel: &[bool]) -> Vec<TestId> {
        sel.iter()
            .enumerate()
            .filter(|(_, &on)| on)
            .map(|(k, _)| TestId(k as u32))
            .collect()
    }

    /// Cost of the tests every plan must keep.
    pub fn required_cost(&self) -> f64 {
        self.selection_cost(&self.fixed)
    }

    /// Greedy: from every allowed test, drop tests from the most expensive
    /// down while the design stays `target`-diagnosable. Every step keeps a
    /// design that reaches the target, so when the deadline strikes the
    /// design so far is returned.
    fn greedy(&self, target: usize, run: &Run<'_>) -> Vec<bool> {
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
            if !matches!(self.reaches(&sel, target, run), Ok(true)) {
                sel[k] = true;
            }
            if run.out_of_time() {
                break;
            }
        }
        sel
    }

    fn design(&self, sel: &[bool]) -> Result<Design, PlanError> {
        let (window, kappa) = self.least_kappa(sel)?;
        let selected = Self::ids(sel);
        let required = selected
            .iter()
            .copied()
            .filter(|t| self.fixed[t.index()])
            .collect();
        Ok(Design {
            cost: self.selection_cost(sel),
            selected,
            required,
            kappa,
            window,
        })
    }

    /// The cheapest design reaching `target`.
    pub fn plan(&mut self, target: usize) -> Result<PlanOutcome, PlanError> {
        self.plan_observed(target, &|_| {})
    }

    /// [`Planner::plan`], reporting its progress (MILP rounds, and a robust
    /// planner's lost-test checks) to `on_progress`.
    pub fn plan_observed(
        &mut self,
        target: usize,
        on_progress: &dyn Fn(PlanProgress),
    ) -> Result<PlanOutcome, PlanError> {
        let start = Instant::now();
        let run = Run {
            // The limit was validated finite and positive.
            deadline: std::time::Duration::try_from_secs_f64(self.settings.time_limit_s)
                .ok()
                .and_then(|d| start.checked_add(d)),
            progress: on_progress,
            round: std::cell::Cell::new(0),
        };
        let mut timing = PlanTiming::default();
        let tk = Instant::now();
        let too_few_nodes = !self.local_only
            && self
                .windows
                .iter()
                .any(|u| !kappa::enough_nodes(u.graph().node_count(), target));
        let reach = if too_few_nodes {
            Reach::No
        } else {
            match self.reach(&self.allowed.clone(), target, &run) {
                Ok(r) => r,
                Err(OutOfTime { checked }) => {
                    let (window, max_kappa) = self.max_kappa_in()?;
                    timing.kappa_s = tk.elapsed().as_secs_f64();
                    timing.total_s = start.elapsed().as_secs_f64();
                    return Ok(PlanOutcome {
                        target,
                        witness_window: window,
                        result: PlanResult::Undecided {
                            max_kappa,
                            checked,
                            total: self.allowed.iter().filter(|&&a| a).count(),
                        },
                        milp: None,
                        rounds: 0,
                        cuts: 0,
                        timing,
                        robust: self.robust,
                    });
                }
            }
        };
        if !matches!(reach, Reach::Yes) {
            let (full_window, max_kappa) = self.max_kappa_in()?;
            let (lost, max_robust_kappa, lost_window) = match reach {
                Reach::NotAfterLosing(t) => self.explain_lost_test(t, &run)?,
                _ => (None, None, full_window),
            };
            timing.kappa_s = tk.elapsed().as_secs_f64();
            timing.total_s = start.elapsed().as_secs_f64();
            return Ok(PlanOutcome {
                target,
                witness_window: lost_window,
                result: PlanResult::Unreachable {
                    max_kappa,
                    lost,
                    max_robust_kappa,
                    too_few_nodes,
                },
                milp: None,
                rounds: 0,
                cuts: 0,
                timing,
                robust: self.robust,
            });
        }
        timing.kappa_s += tk.elapsed().as_secs_f64();
        let cuts_before = self.rows.cuts_for(target);
        let (ended, rounds, milp) = if target == 0 {
            // Every design is 0-diagnosable, so the required tests alone
            // are optimal: no solver is needed (and none can fail).
            (Ended::Proven(self.fixed.clone()), 0, None)
        } else {
            self.row_generation(target, start, &mut timing, &run)?
        };
        let tk = Instant::now();
        let chosen = match &ended {
            Ended::Proven(sel) | Ended::Unproven(sel) => {
                let sel = match &ended {
                    Ended::Unproven(_) => self.better_of(sel.clone(), target, &run),
                    _ => sel.clone(),
                };
                self.prune_free_tests(sel, target, &run)
            }
            Ended::NoPoint | Ended::Failed(_) => self.greedy(target, &run),
        };
        let design = self.design(&chosen)?;
        timing.kappa_s += tk.elapsed().as_secs_f64();
        let tl = Instant::now();
        let lp_bound = self.lp_bound(target, design.cost());
        timing.lp_s = tl.elapsed().as_secs_f64();
        let witness_window = design.window;
        let result = match ended {
            Ended::Proven(_) => PlanResult::Optimal { design, lp_bound },
            Ended::Unproven(_) | Ended::NoPoint => PlanResult::TimeLimit { design, lp_bound },
            Ended::Failed(error) => PlanResult::SolverFailed {
                design,
                error,
                lp_bound,
            },
        };
        timing.total_s = start.elapsed().as_secs_f64();
        Ok(PlanOutcome {
            target,
            witness_window,
            result,
            milp,
            rounds,
            cuts: self.rows.cuts_for(target) - cuts_before,
            timing,
            robust: self.robust,
        })
    }

    /// The row-generation loop: solve, check the design with the flow
    /// engine, add the cuts of its violated sets, repeat.
    fn row_generation(
        &mut self,
        target: usize,
        start: Instant,
        timing: &mut PlanTiming,
        run: &Run<'_>,
    ) -> Result<(Ended, usize, Option<MilpStats>), PlanError> {
        let solver = self.settings.solver.as_str();
        let mut rounds = 0;
        let mut last: Option<MilpStats> = None;
        loop {
            rounds += 1;
            run.round.set(rounds);
            (run.progress)(PlanProgress::Round(rounds));
            let remaining = self.settings.time_limit_s - start.elapsed().as_secs_f64();
            if remaining <= 0.0 {
                return Ok((Ended::NoPoint, rounds, last));
            }
            let tm = Instant::now();
            let out = self
                .backend
                .milp(&self.rows, target, remaining, self.settings.verbose);
            timing.milp_s += tm.elapsed().as_secs_f64();
            let (sel, proven) = match out {
                MilpOutcome::Optimal(sel, stats) => {
                    last = stats;
                    (sel, true)
                }
                MilpOutcome::TimeLimit(Some(sel), stats) => {
                    last = stats;
                    (sel, false)
                }
                MilpOutcome::TimeLimit(None, stats) => {
                    return Ok((Ended::NoPoint, rounds, stats.or(last)))
                }
                MilpOutcome::Infeasible => {
                    return Err(SolverError::InfeasibleModel { solver }.into())
                }
                // Keep going with a fallback design (it reaches the target)
                // so the user still gets an answer, marked as a failure.
                MilpOutcome::Failed(e) => return Ok((Ended::Failed(e), rounds, None)),
            };
            let tk = Instant::now();
            // Violated sets of every window, each with its window.
            let mut violated: Vec<(usize, DiagGraph, Vec<Vec<NodeId>>)> = Vec::new();
            for (w, u) in self.windows.iter().enumerate() {
                if self.local_only {
                    break;
                }
                let design = u.design_graph(&sel);
                let found = violated_sets(&design, target, self.settings.max_cuts_per_round);
                if !found.is_empty() {
                    violated.push((w, design, found));
                }
            }
            // Executions that must be settled in a given window: a
            // violated local set gives the same kind of cut.
            if violated.is_empty() {
                let mut local: BTreeMap<usize, (DiagGraph, Vec<Vec<NodeId>>)> = BTreeMap::new();
                for &(w, v) in &self.local {
                    let entry = local
                        .entry(w)
                        .or_insert_with(|| (self.windows[w].design_graph(&sel), Vec::new()));
                    if let Some((twice, set)) = crate::kappa::flow::local_minimum(&entry.0, v) {
                        if twice.div_ceil(2).saturating_sub(1) < target {
                            entry.1.push(set);
                        }
                    }
                }
                violated.extend(
                    local
                        .into_iter()
                        .filter(|(_, (_, sets))| !sets.is_empty())
                        .map(|(w, (g, sets))| (w, g, sets)),
                );
            }
            let sets_empty = violated.is_empty();
            let robust_added = if sets_empty && self.robust {
                match self.robust_cuts(&sel, target, run) {
                    Ok(added) => added,
                    Err(_) => {
                        timing.kappa_s += tk.elapsed().as_secs_f64();
                        return Ok((Ended::NoPoint, rounds, last));
                    }
                }
            } else {
                0
            };
            if robust_added > 0 {
                timing.kappa_s += tk.elapsed().as_secs_f64();
                continue;
            }
            // Verified by recomputation: the design and every design one
            // test smaller reach the target.
            if sets_empty && self.robust {
                match self.reaches(&sel, target, run) {
                    Ok(true) => {}
                    Ok(false) => return Err(SolverError::NoNewCut.into()),
                    Err(_) => {
                        timing.kappa_s += tk.elapsed().as_secs_f64();
                        return Ok((Ended::NoPoint, rounds, last));
                    }
                }
            }
            timing.kappa_s += tk.elapsed().as_secs_f64();
            if sets_empty {
                let ended = if proven {
                    Ended::Proven(sel)
                } else {
                    Ended::Unproven(sel)
                };
                return Ok((ended, rounds, last));
            }
            let mut added = 0;
            for (w, design, sets) in &violated {
                for s in sets {
                    if let Some(cut) = self.cut_for(*w, design, s) {
                        if self.rows.add_cut(cut, target) {
                            added += 1;
                        }
                    }
                }
            }
            if added == 0 {
                return Err(SolverError::NoNewCut.into());
            }
        }
    }

    /// The cuts of docs/theory.md §12 for a K-diagnosable selection: for
    /// each selected test `t` whose loss leaves a violated set `S`, every
    /// robust design selects some allowed test other than `t` with an edge
    /// into `S` from outside `S ∪ ∂S` (the boundary without `t`). Returns
    /// how many new cuts were added.
    fn robust_cuts(
        &mut self,
        sel: &[bool],
        target: usize,
        run: &Run<'_>,
    ) -> Result<usize, OutOfTime> {
        let mut added = 0;
        let tests: Vec<usize> = (0..sel.len()).filter(|&k| sel[k]).collect();
        for (i, &t) in tests.iter().enumerate() {
            if run.out_of_time() {
                return Err(OutOfTime { checked: i });
            }
            (run.progress)(PlanProgress::LostTests {
                round: run.round.get(),
                remaining: tests.len() - i,
            });
            let mut without = sel.to_vec();
            without[t] = false;
            for (w, u) in self.windows.iter().enumerate() {
                let design = u.design_graph(&without);
                for s in violated_sets(&design, target, self.settings.max_cuts_per_round) {
                    if let Some(mut cut) = self.cut_for(w, &design, &s) {
                        cut.retain(|&k| k as usize != t);
                        if !cut.is_empty() && self.rows.add_cut(cut, target) {
                            added += 1;
                        }
                    }
                }
            }
        }
        Ok(added)
    }

    /// The evidence that a robust target is unreachable although every
    /// allowed test together reaches it: losing allowed test `first`
    /// breaks it. Returns the most damaging loss (least kappa left, the
    /// first such test in id order) with its kappa, and the largest robust
    /// kappa (the least kappa left after any one loss), unless the deadline
    /// strikes first (then the loss found first, and `None`). The witness
    /// pair is checked against the graph without the test before it is
    /// returned.
    fn explain_lost_test(
        &self,
        first: usize,
        run: &Run<'_>,
    ) -> Result<(Option<LostTest>, Option<usize>, usize), PlanError> {
        let without = |k: usize| {
            let mut sel = self.allowed.clone();
            sel[k] = false;
            sel
        };
        let (w0, k0) = self.least_kappa(&without(first))?;
        let mut worst = (first, w0, k0);
        let mut complete = true;
        for k in (0..self.allowed.len()).filter(|&k| self.allowed[k] && k != first) {
            if run.out_of_time() {
                complete = false;
                break;
            }
            let sel = without(k);
            // Only a loss that leaves less than the worst so far matters.
            if self.diagnosable(&sel, worst.2.kappa()) {
                continue;
            }
            let (wk, kk) = self.least_kappa(&sel)?;
            if kk.kappa() < worst.2.kappa() || (kk.kappa() == worst.2.kappa() && k < worst.0) {
                worst = (k, wk, kk);
            }
        }
        let (test, window, kk) = worst;
        let w = kk.witness();
        let graph = self.windows[window].design_graph(&without(test));
        crate::kappa::certificate::check_upper(&graph, kk.kappa(), w.f1(), w.f2()).map_err(
            |e| {
                PlanError::Input(InputError::whole(
                    "planner",
                    format!("BUG: the pair shown for losing a test does not hold: {e}"),
                ))
            },
        )?;
        let robust = complete.then_some(kk.kappa());
        Ok((
            Some(LostTest {
                test: TestId(test as u32),
                kappa: kk,
            }),
            robust,
            window,
        ))
    }

    /// A time-limited MILP point that reaches the target, or the greedy
    /// design when that is cheaper.
    fn better_of(&self, sel: Vec<bool>, target: usize, run: &Run<'_>) -> Vec<bool> {
        let greedy = self.greedy(target, run);
        if self.selection_cost(&greedy) < self.selection_cost(&sel) {
            greedy
        } else {
            sel
        }
    }

    /// The LP bound for `target`: the in-degree rows only (see the module
    /// documentation), never above the design's cost.
    fn lp_bound(&self, target: usize, cost: f64) -> LpBound {
        match self.backend.lp(&self.rows, target) {
            Ok(v) => LpBound::Bound(sound_lp_bound(v).min(cost)),
            Err(e) => LpBound::Failed(e),
        }
    }

    /// Drops selected zero-cost tests that the target does not need (the
    /// solver may switch them on for free), in id order. The cost, and so
    /// optimality, is unchanged; the design gets smaller.
    fn prune_free_tests(&self, mut sel: Vec<bool>, target: usize, run: &Run<'_>) -> Vec<bool> {
        for k in 0..sel.len() {
            if sel[k] && !self.fixed[k] && self.spec.tests()[k].cost() == 0.0 {
                sel[k] = false;
                if !matches!(self.reaches(&sel, target, run), Ok(true)) {
                    sel[k] = true;
                }
            }
        }
        sel
    }

    /// The cut of a violated set `S` of `design`: the allowed tests with an
    /// edge from outside `S ∪ ∂S` into `S`.
    fn cut_for(&self, window: usize, design: &DiagGraph, s: &[NodeId]) -> Option<Vec<u32>> {
        let unrolled = self.windows[window];
        let g = unrolled.graph();
        let mut inside = vec![false; g.node_count()];
        for v in s {
            inside[v.index()] = true;
        }
        for v in witness::boundary(design, s) {
            inside[v.index()] = true;
        }
        let mut cut = Vec::new();
        for &w in s {
            for (&u, &e) in g.testers(w).iter().zip(g.in_edges(w)) {
                if inside[u as usize] {
                    continue;
                }
                cut.extend(
                    unrolled
                        .edge_tests(e as usize)
                        .iter()
                        .filter(|k| self.allowed[k.index()])
                        .map(|k| k.0),
                );
            }
        }
        (!cut.is_empty()).then_some(cut)
    }

    /// The minimum cost for every target from 0 to the largest reachable.
    /// The targets run as two fixed chains (even and odd targets), each
    /// with its own copy of the planner reusing its own cuts from target
    /// to target, on two threads when there are two: the chains do not
    /// depend on the thread count, so neither do the results. Their cuts
    /// are kept for later plans. `progress(done, total)` is called after
    /// each target.
    pub fn pareto(
        &mut self,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Vec<PlanOutcome>, PlanError> {
        let kmax = self.max_kappa()?.kappa();
        let total = kmax + 1;
        let done = std::sync::atomic::AtomicUsize::new(0);
        let chain = |p: &mut Planner<'a>, first: usize| -> Result<Vec<PlanOutcome>, PlanError> {
            (first..=kmax)
                .step_by(2)
                .map(|k| {
                    let out = p.plan(k)?;
                    let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    progress(d, total);
                    Ok(out)
                })
                .collect()
        };
        let mut odd = self.clone();
        let (even_rows, odd_rows) = rayon::join(|| chain(self, 0), || chain(&mut odd, 1));
        let (even_rows, odd_rows) = (even_rows?, odd_rows?);
        for (cut, from) in &odd.rows.cuts {
            self.rows.add_cut(cut.clone(), *from);
        }
        let mut rows: Vec<PlanOutcome> = even_rows.into_iter().chain(odd_rows).collect();
        rows.sort_by_key(|o| o.target);
        Ok(rows)
    }

    /// The largest target reachable within `budget`, with its cheapest
    /// design. Never returns a design that costs more than the budget.
    pub fn best_within_budget(
        &mut self,
        budget: f64,
        progress: &dyn Fn(usize, usize),
    ) -> Result<BudgetOutcome, PlanError> {
        const EPS: f64 = 1e-9;
        let required_cost = self.required_cost();
        if required_cost > budget + EPS {
            return Ok(BudgetOutcome::OverBudget { required_cost });
        }
        let kmax = self.max_kappa()?.kappa();
        let mut best: Option<PlanOutcome> = None;
        for k in 0..=kmax {
            let out = self.plan(k)?;
            progress(k + 1, kmax + 1);
            let fits = out.cost().is_some_and(|c| c <= budget + EPS);
            match (out.status(), fits) {
                (PlanStatus::Optimal, true) => best = Some(out),
                (PlanStatus::Optimal, false) | (PlanStatus::Unreachable, _) => break,
                // No proof: a design that fits still shows its target is
                // reachable within budget; what lies above is unknown.
                (_, true) => {
                    return Ok(BudgetOutcome::AtLeast {
                        plan: out,
                        unknown_from: k + 1,
                    })
                }
                (_, false) => {
                    return Ok(match best {
                        Some(plan) => BudgetOutcome::AtLeast {
                            plan,
                            unknown_from: k,
                        },
                        None => BudgetOutcome::OverBudget { required_cost },
                    })
                }
            }
        }
        Ok(match best {
            Some(plan) => BudgetOutcome::Largest(plan),
            None => BudgetOutcome::OverBudget { required_cost },
        })
    }

    /// The LP relaxation behind the LP bound for `target`, solved by
    /// Clarabel instead of HiGHS and not rounded: an independent value to
    /// cross-check the bound against (the bound is at most this, up to
    /// Clarabel's accuracy).
    pub fn lp_relaxation_reference(&self, target: usize) -> Result<f64, String> {
        model::solve_lp_clarabel(&self.rows, target)
    }

    /// The settings in force.
    pub fn settings(&self) -> &PlanSettings {
        &self.settings
    }
}

/// How the row-generation loop ended.
enum Ended {
    /// A proven-optimal, `K`-diagnosable selection.
    Proven(Vec<bool>),
    /// A `K`-diagnosable selection without an optimality proof.
    Unproven(Vec<bool>),
    /// The time limit struck before any usable selection.
    NoPoint,
    /// The MILP solver failed.
    Failed(SolverError),
}

/// kappa of a graph the planner built (same nodes as the unrolled graph,
/// which [`Planner::new`] checked is not empty).
fn graph_kappa(g: &DiagGraph) -> Result<Kappa, PlanError> {
    kappa::kappa(g).map_err(|e| PlanError::Input(InputError::whole("planner", e.to_string())))
}

impl std::fmt::Display for PlanStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `kappa_v` of `v` in `g` (0 when `v` is not a node of `g`).
fn local_kappa_of(g: &DiagGraph, v: NodeId) -> usize {
    crate::kappa::flow::local_minimum(g, v)
        .map_or(0, |(twice, _)| twice.div_ceil(2).saturating_sub(1))
}
