//! What a planning run returns: its status, design, bounds and timings.

use serde::Serialize;

use super::error::SolverError;
use super::model::MilpStats;
use crate::kappa::Kappa;
use crate::spec::TestId;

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
    /// MILP solves, and the LP relaxations solved for cuts before them.
    pub milp_s: f64,
    /// The LP relaxation for the bound.
    pub lp_s: f64,
    /// The kappa oracle (violated sets, final kappa, fallback design).
    pub kappa_s: f64,
    /// Settling ties between optimal designs (its MILP and kappa time is
    /// also in `milp_s` and `kappa_s`).
    pub ties_s: f64,
}

/// The designs that share an optimal design's cost (see
/// [`crate::plan`]'s documentation on ties): designs of that cost from
/// which no zero-cost test can be dropped, counted up to
/// [`crate::plan::TIE_LIMIT`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ties {
    pub(super) designs: usize,
    pub(super) all: bool,
    pub(super) first: bool,
}

impl Ties {
    /// A design no other design of its cost ties with.
    pub(super) fn unique() -> Ties {
        Ties {
            designs: 1,
            all: true,
            first: true,
        }
    }
    /// Designs of the cost found, the reported one included.
    pub fn designs(&self) -> usize {
        self.designs
    }
    /// Whether [`Ties::designs`] counts every design of the cost (else
    /// the count stopped at the limit or the time limit, and there may be
    /// more).
    pub fn all(&self) -> bool {
        self.all
    }
    /// Whether the reported design is proven the first of every design of
    /// its cost in test order (false only when the node budget, the time
    /// limit or a solver failure stopped the search; it is then the first
    /// of those found).
    pub fn first(&self) -> bool {
        self.first
    }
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
    pub(super) selected: Vec<TestId>,
    pub(super) required: Vec<TestId>,
    pub(super) cost: f64,
    pub(super) kappa: Kappa,
    pub(super) window: usize,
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
    /// The design's kappa (recomputed, never assumed): over several
    /// windows, the least.
    pub fn kappa(&self) -> usize {
        self.kappa.kappa()
    }
    /// The design's kappa with its certificate: over several windows, the
    /// least, with the worst window's pair.
    pub fn certified(&self) -> &Kappa {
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
        /// The other designs of the same cost.
        ties: Ties,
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

/// The result of planning for one target, with the run's statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOutcome {
    pub(super) target: usize,
    pub(super) result: PlanResult,
    /// The window whose graph names the result's witness pair.
    pub(super) witness_window: usize,
    pub(super) milp: Option<MilpStats>,
    pub(super) rounds: usize,
    pub(super) cuts: usize,
    pub(super) timing: PlanTiming,
    pub(super) robust: bool,
    /// The largest best bound of the MILP rounds, rounded down.
    pub(super) milp_bound: Option<f64>,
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
    /// The largest lower bound on the cost of any design reaching the
    /// target that the run proved: the LP bound and the best bound of each
    /// MILP round of the plan (its rows hold for every such design, so a
    /// bound of it is one of the optimum), rounded down and at most the
    /// design's cost. `None` without a design or any bound. For an optimal
    /// design it is the cost within the solver's tolerance; for one a time
    /// limit or a solver failure left, it says how far above the optimum
    /// the design can be.
    pub fn lower_bound(&self) -> Option<f64> {
        let cost = self.design()?.cost();
        let bound = match (self.lp_bound(), self.milp_bound) {
            (Some(a), Some(b)) => a.max(b),
            (a, b) => a.or(b)?,
        };
        Some(bound.min(cost))
    }
    /// Whether [`PlanOutcome::lower_bound`] comes from a MILP round's best
    /// bound (above the LP bound), not from the LP bound alone.
    pub fn lower_bound_from_milp(&self) -> bool {
        match (self.milp_bound, self.lp_bound()) {
            (Some(m), Some(lp)) => m > lp,
            (Some(_), None) => true,
            (None, _) => false,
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
    /// The ties of an optimal design.
    pub fn ties(&self) -> Option<&Ties> {
        match &self.result {
            PlanResult::Optimal { ties, .. } => Some(ties),
            _ => None,
        }
    }
    /// The design's cost, when there is a design.
    pub fn cost(&self) -> Option<f64> {
        self.design().map(Design::cost)
    }
    /// The design's kappa, when there is a design.
    pub fn kappa(&self) -> Option<usize> {
        self.design().map(|d| d.kappa())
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

impl std::fmt::Display for PlanStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
