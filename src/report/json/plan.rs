//! The main job's document (`--target-kappa`, `--budget`, `report --json`) and the over-budget one.

use schemars::JsonSchema;
use serde::Serialize;

use crate::analysis::Validation;
use crate::plan::PlanStatus;
use crate::plan::{BudgetOutcome, Design, PlanOutcome, PlanResult, PlanTiming, SolverChoice};
use crate::report::format::{fmt_num, round6, round9};
use crate::spec::Spec;
use crate::unroll::UnrolledGraph;

use super::ids;
use super::kappa::*;
use super::simulate::*;
use super::windows::*;

/// A selected test.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct SelectedTestJson {
    /// Name.
    pub name: String,
    /// Cost.
    pub cost: f64,
    /// Kind label, if any.
    pub kind: Option<String>,
    /// Forced into the design (`required: true` or `--require`).
    pub required: bool,
}

/// The selected tests of a design.
pub fn selected_json(spec: &Spec, d: &Design) -> Vec<SelectedTestJson> {
    d.selected()
        .iter()
        .map(|&t| {
            let x = spec.test(t);
            SelectedTestJson {
                name: x.name().to_string(),
                cost: x.cost(),
                kind: x.kind().map(|k| k.as_str().to_string()),
                required: d.is_required(t),
            }
        })
        .collect()
}

/// The budget question, when `--budget` asked it.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct BudgetJson {
    /// The budget.
    pub budget: f64,
    /// `largest` (target kappa is the largest within budget, proven) or
    /// `at_least` (a larger kappa within budget is not ruled out).
    pub answer: BudgetAnswer,
    /// For `at_least`: the first target whose cost within budget is unknown.
    pub unknown_from: Option<usize>,
}

/// What HiGHS reported about the last MILP of a plan (see
/// [`MilpStats`](crate::plan::MilpStats)).
#[derive(Serialize, Debug, JsonSchema, Clone, PartialEq)]
pub struct MilpJson {
    /// HiGHS's model status: `optimal`, or the limit that stopped it
    /// (`time_limit`, ...).
    pub status: crate::plan::MilpStatus,
    /// The objective of HiGHS's incumbent, rounded to 6 decimals (`null`
    /// without one).
    pub objective: Option<f64>,
    /// HiGHS's best (dual) bound, rounded down to 6 decimals: no design
    /// reaching the target costs less, within the solver's tolerances
    /// (not recomputed; `lp_bound` is).
    pub best_bound: Option<f64>,
    /// HiGHS's relative gap `|objective - best_bound| / |objective|`
    /// (`null` when undefined, e.g. no incumbent).
    pub gap: Option<f64>,
    /// Branch-and-bound nodes of that solve.
    pub nodes: u64,
}

impl MilpJson {
    /// The figures in words, as every front end prints them.
    pub fn words(&self) -> String {
        let num = |v: Option<f64>| v.map_or("none".into(), fmt_num);
        format!(
            "status {}, objective {}, best bound {}, relative gap {}, {} branch-and-bound node{}",
            self.status,
            num(self.objective),
            num(self.best_bound),
            num(self.gap),
            self.nodes,
            if self.nodes == 1 { "" } else { "s" }
        )
    }
}

/// The designs that share an optimal design's cost (see
/// [`Ties`](crate::plan::Ties)).
#[derive(Serialize, Debug, JsonSchema, Clone, PartialEq)]
pub struct TiesJson {
    /// Designs of this cost found, this one included (designs from which
    /// no zero-cost test can be dropped).
    pub designs: usize,
    /// The count stopped (at `persys_plan::plan::TIE_LIMIT`, its node
    /// budget or the time limit): there may be more.
    pub at_least: bool,
    /// The design is proven the first of every design of its cost in test
    /// order: of two designs of equal cost, the one that leaves out the
    /// last-listed test where they differ. False when the search stopped
    /// (its node budget, the time limit or a solver failure); the design
    /// is then the first of those found, and another mode may report
    /// another.
    pub first_in_test_order: bool,
}

impl TiesJson {
    /// The ties in words, as every front end prints them.
    pub fn words(&self) -> String {
        let order = "ties go to the tests listed first";
        if self.designs == 1 {
            return if self.at_least {
                "no other design of this cost was found, but the search stopped before it could rule one out \
                 (its node budget or the time limit), so another mode may report another design of this cost"
                    .into()
            } else {
                "no other design has this cost".into()
            };
        }
        let count = if self.at_least {
            format!("at least {} designs have this cost", self.designs)
        } else {
            format!("{} designs have this cost", self.designs)
        };
        if self.first_in_test_order {
            format!("{count}; this one is the first in test order ({order})")
        } else {
            format!(
                "{count}; this one is the first in test order of those found, not proven the first of all \
                 (the search for an earlier one stopped at its node budget, the time limit or a solver failure, \
                 so another mode may report another of them)"
            )
        }
    }
}

/// The JSON form of an optimal design's ties.
pub fn ties_json(t: &crate::plan::Ties) -> TiesJson {
    TiesJson {
        designs: t.designs(),
        at_least: !t.all(),
        first_in_test_order: t.first(),
    }
}

/// The JSON form of the MILP's report.
pub fn milp_json(m: &crate::plan::MilpStats) -> MilpJson {
    let finite = |v: f64| v.is_finite().then_some(v);
    let has_point = m.gap().is_finite();
    MilpJson {
        status: m.status(),
        objective: finite(m.objective()).filter(|_| has_point).map(round6),
        best_bound: finite(m.best_bound()).map(floor6),
        gap: finite(m.gap()).map(round9),
        nodes: m.nodes(),
    }
}

/// Rounds down to 6 decimals, so printing a lower bound never lifts it.
pub(crate) fn floor6(v: f64) -> f64 {
    let f = (v * 1e6).floor() / 1e6;
    if f == 0.0 {
        0.0
    } else {
        f
    }
}

/// The main job's document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct PlanJson {
    /// `persys-plan/plan/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// The design must stay K-diagnosable after losing any one of its
    /// tests (`--robust`).
    pub robust: bool,
    /// With `--target-rate`: the kappa the rate chose, and why.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_rate: Option<RateChoiceJson>,
    /// The design's decision delays under the target (`--delays`, or when
    /// a module has `ftti_s`): the `delays` document.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delays: Option<crate::report::delays::DelaysJson>,
    /// With `--max-delay`: the policy the design is optimal for, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_delay_policy: Option<String>,
    /// `optimal`, `unreachable`, `time_limit` or `solver_error`.
    pub status: PlanStatus,
    /// The target kappa.
    pub target_kappa: usize,
    /// Total cost of the selected tests (`null` if unreachable).
    pub cost: Option<f64>,
    /// LP lower bound on the cost of any design reaching the target: the LP
    /// relaxation of the in-degree rows, rounded down (`null` if
    /// unreachable or the LP failed).
    pub lp_bound: Option<f64>,
    /// The largest lower bound on the cost of any design reaching the
    /// target that the run proved: `lp_bound` and the best bound of each
    /// of the plan's MILP rounds (their rows hold for every such design),
    /// rounded down and at most `cost`. For `time_limit` and
    /// `solver_error`, how far above the optimum the design can be
    /// (`null` if unreachable, or no bound was found).
    pub cost_lower_bound: Option<f64>,
    /// kappa of the selected design, recomputed (`null` if unreachable).
    pub kappa: Option<usize>,
    /// The selected tests.
    pub selected_tests: Vec<SelectedTestJson>,
    /// For `optimal`: the other designs of the same cost, and which one
    /// this is (`null` otherwise).
    pub ties: Option<TiesJson>,
    /// Solve rounds.
    pub rounds: usize,
    /// Rows added while planning: cuts, and for robust plans lost-test
    /// in-degree rows.
    pub cuts: usize,
    /// With a design: why its kappa is not higher; unreachable: why the
    /// target cannot be reached.
    pub witness: WitnessJson,
    /// For `unreachable`, and `time_limit` without a design: the largest
    /// kappa the allowed candidates reach, all of them together.
    pub max_kappa: Option<usize>,
    /// For a robust `unreachable` whose target every allowed test together
    /// reaches: the largest kappa they keep after losing any one of them,
    /// the largest robust target (`null` when not computed: a plain plan,
    /// a target missed even without a loss, or the time limit).
    pub max_robust_kappa: Option<usize>,
    /// For a robust `unreachable` whose target every allowed test together
    /// reaches: the allowed test whose loss leaves the target unreachable;
    /// `witness` is then the pair that no remaining allowed test separates.
    pub lost_test: Option<LostTestJson>,
    /// For a robust `time_limit` without a design: how many of the allowed
    /// tests were checked for their loss before the limit struck.
    pub undecided: Option<UndecidedJson>,
    /// Nodes of the unrolled graph.
    pub nodes: usize,
    /// Edges of the unrolled graph with every candidate.
    pub candidate_edges: usize,
    /// MILP solver.
    pub solver: SolverChoice,
    /// Solver failures, joined (the exit code is then 3).
    pub solver_error: Option<String>,
    /// What HiGHS reported about the last MILP of the run (`null` when no
    /// MILP ran: target 0, unreachable, solver failure; or with CBC).
    pub milp: Option<MilpJson>,
    /// The budget question, with `--budget`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub budget: Option<BudgetJson>,
    /// Validation of the design on synthetic syndromes (unless skipped).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationJson>,
    /// With `--critical`: what losing one of the design's tests, or one
    /// outcome, does to the design's kappa.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design_critical: Option<DesignCriticalJson>,
    /// The design's kappa in every window (the candidates' for a plan
    /// without a design; specs with rates): with
    /// `--alignment every` the answer itself (the top-level `kappa` is the
    /// least, `witness`, `nodes` and `candidate_edges` are the worst
    /// window's); with `--alignment start` beside the start-up answer, when
    /// it was computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub windows: Option<WindowsJson>,
    /// Times in seconds.
    pub timing: PlanTiming,
}

/// The allowed test whose loss leaves a robust target unreachable.
#[derive(Serialize, Debug, JsonSchema)]
pub struct LostTestJson {
    /// The test.
    pub name: String,
    /// kappa of the allowed tests without it.
    pub kappa: usize,
}

/// How far a robust planner got before the time limit, when it could not
/// decide whether any design reaches the target.
#[derive(Serialize, Debug, JsonSchema)]
pub struct UndecidedJson {
    /// Allowed tests whose loss was checked.
    pub checked: usize,
    /// Allowed tests to check.
    pub total: usize,
}

pub(crate) fn join_errors(o: &PlanOutcome) -> Option<String> {
    let errs = o.solver_errors();
    (!errs.is_empty()).then(|| {
        errs.iter()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join("; ")
    })
}

/// Builds the main job's document.
pub fn plan_json(
    spec: &Spec,
    u: &UnrolledGraph,
    o: &PlanOutcome,
    solver: SolverChoice,
    validation: Option<&Validation>,
) -> PlanJson {
    let g = u.graph();
    let (mut max_kappa, mut max_robust_kappa, mut lost_test, mut undecided) =
        (None, None, None, None);
    let witness = match o.result() {
        PlanResult::Unreachable {
            max_kappa: k,
            lost,
            max_robust_kappa: r,
            ..
        } => {
            max_kappa = Some(k.kappa());
            max_robust_kappa = *r;
            match lost {
                Some(l) => {
                    lost_test = Some(LostTestJson {
                        name: spec.test(l.test).name().to_string(),
                        kappa: l.kappa.kappa(),
                    });
                    witness_json(g, l.kappa.witness())
                }
                None => witness_json(g, k.witness()),
            }
        }
        PlanResult::Undecided {
            max_kappa: k,
            checked,
            total,
        } => {
            max_kappa = Some(k.kappa());
            undecided = Some(UndecidedJson {
                checked: *checked,
                total: *total,
            });
            witness_json(g, k.witness())
        }
        PlanResult::Optimal { design, .. }
        | PlanResult::TimeLimit { design, .. }
        | PlanResult::SolverFailed { design, .. } => witness_json(g, design.certified().witness()),
    };
    PlanJson {
        schema: ids::PLAN,
        fault_model: spec.fault_model(),
        robust: o.robust(),
        target_rate: None,
        delays: None,
        max_delay_policy: None,
        status: o.status(),
        target_kappa: o.target(),
        cost: o.cost().map(round6),
        lp_bound: o.lp_bound(),
        cost_lower_bound: o.lower_bound().map(floor6),
        kappa: o.kappa(),
        selected_tests: o.design().map_or_else(Vec::new, |d| selected_json(spec, d)),
        ties: o.ties().map(ties_json),
        rounds: o.rounds(),
        cuts: o.cuts(),
        witness,
        max_kappa,
        max_robust_kappa,
        lost_test,
        undecided,
        nodes: g.node_count(),
        candidate_edges: g.edge_count(),
        solver,
        solver_error: join_errors(o),
        milp: o.milp().map(milp_json),
        budget: None,
        validation: validation.map(validation_json),
        design_critical: None,
        windows: None,
        timing: o.timing(),
    }
}

/// The `--budget` document when a design fits: the plan document with the
/// budget answer.
pub fn budget_plan_json(
    spec: &Spec,
    u: &UnrolledGraph,
    b: &BudgetOutcome,
    budget: f64,
    solver: SolverChoice,
    validation: Option<&Validation>,
) -> Option<PlanJson> {
    let (o, answer, unknown_from) = match b {
        BudgetOutcome::Largest(o) => (o, BudgetAnswer::Largest, None),
        BudgetOutcome::AtLeast { plan, unknown_from } => {
            (plan, BudgetAnswer::AtLeast, Some(*unknown_from))
        }
        BudgetOutcome::OverBudget { .. } => return None,
    };
    let mut doc = plan_json(spec, u, o, solver, validation);
    doc.budget = Some(BudgetJson {
        budget,
        answer,
        unknown_from,
    });
    Some(doc)
}

/// The over-budget document's one status.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum OverBudget {
    /// The required tests alone cost more than the budget.
    OverBudget,
}

/// The kappa a target rate chose.
#[derive(Serialize, Clone, Copy, Debug, JsonSchema)]
pub struct RateChoiceJson {
    /// The target rate per hour.
    pub rate: f64,
    /// The smallest kappa whose rate R(kappa) is at most the target: the
    /// plan's target kappa.
    pub kappa: usize,
    /// R(kappa).
    pub rate_at_kappa: f64,
    /// R(kappa - 1), above the target (`null` for kappa 0).
    pub rate_below: Option<f64>,
}

/// The `target_rate` block of a plan.
pub fn rate_choice_json(r: crate::analysis::RateChoice) -> RateChoiceJson {
    RateChoiceJson {
        rate: r.target,
        kappa: r.kappa,
        rate_at_kappa: r.rate,
        rate_below: r.rate_below,
    }
}

/// What a budget answer establishes.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BudgetAnswer {
    /// The target kappa is the largest within the budget, proven.
    Largest,
    /// A larger kappa within the budget is not ruled out.
    AtLeast,
}

/// `--budget` when even the required tests cost more.
#[derive(Serialize, Debug, JsonSchema)]
pub struct OverBudgetJson {
    /// `persys-plan/over-budget/1`.
    pub schema: &'static str,
    /// Always `over_budget`.
    pub status: OverBudget,
    /// The budget.
    pub budget: f64,
    /// Cost of the required tests.
    pub required_cost: f64,
    /// In words.
    pub message: String,
}

/// Builds the over-budget document.
pub fn over_budget_json(budget: f64, required_cost: f64) -> OverBudgetJson {
    OverBudgetJson {
        schema: ids::OVER_BUDGET,
        status: OverBudget::OverBudget,
        budget,
        required_cost,
        message: format!(
            "the required tests alone cost {}, more than the budget {}",
            fmt_num(required_cost),
            fmt_num(budget)
        ),
    }
}

/// The plan document of a main job's run for a target (not a budget):
/// the plan with what the job added (critical tests, the rate's choice,
/// the delays and their policy, the windows). Every front end renders a
/// run through this one function.
pub fn plan_run_json(
    spec: &Spec,
    u: &UnrolledGraph,
    outcome: &PlanOutcome,
    run: &crate::analysis::PlanRun,
    job: &crate::analysis::PlanJob,
) -> PlanJson {
    let mut doc = plan_json(spec, u, outcome, job.plan.solver(), run.validation.as_ref());
    doc.design_critical = run.critical.as_ref().map(design_critical_json);
    doc.target_rate = run.rate.map(rate_choice_json);
    doc.delays = run
        .delays
        .as_ref()
        .map(|d| crate::report::delays::delays_json(spec.name(), d));
    doc.max_delay_policy = job
        .max_delay
        .then(|| crate::analysis::DEADLINE_POLICY.to_string());
    doc.windows = run
        .steady
        .as_ref()
        .map(|st| windows_json(st, run.alignment));
    doc
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use crate::limits::Limits;
    use crate::plan::backend::Failing;
    use crate::plan::{PlanSettings, Planner, SolverChoice};
    use crate::spec::Spec;
    use crate::unroll::unroll;

    /// A failed MILP's document names the failure and still shows the
    /// fallback design (what the command line prints before exit 3).
    #[test]
    fn a_solver_failure_is_named_beside_the_fallback_design() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/av-stack.yaml");
        let spec = Spec::from_path(std::path::Path::new(path)).unwrap();
        let u = unroll(&spec, &Limits::default(), "av-stack.yaml").unwrap();
        for (milp, lp) in [(true, false), (false, true)] {
            let o = Planner::new(&spec, &u, &PlanSettings::new())
                .unwrap()
                .with_backend(Arc::new(Failing { milp, lp }))
                .plan(2)
                .unwrap();
            let doc =
                crate::report::json::plan::plan_json(&spec, &u, &o, SolverChoice::Highs, None);
            let v = serde_json::to_value(&doc).unwrap();
            let error = v["solver_error"].as_str().unwrap();
            assert!(error.contains("fails on purpose"), "{error}");
            assert!(v["kappa"].as_u64().unwrap() >= 2);
            assert!(!v["selected_tests"].as_array().unwrap().is_empty());
        }
    }
}
