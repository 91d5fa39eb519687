//! The `--pareto --json` document.

use schemars::JsonSchema;
use serde::Serialize;

use crate::plan::PlanStatus;
use crate::plan::{PlanOutcome, SolverChoice};
use crate::report::format::round6;
use crate::spec::Spec;

use super::ids;
use super::plan::*;

/// One row of the Pareto document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct ParetoRow {
    /// Target kappa.
    pub target_kappa: usize,
    /// Status of that target.
    pub status: PlanStatus,
    /// Minimum cost.
    pub cost: Option<f64>,
    /// LP bound (the same number `--target-kappa` reports).
    pub lp_bound: Option<f64>,
    /// The largest proven lower bound on this target's cost (the same
    /// number as `--target-kappa`'s `cost_lower_bound`): for `time_limit`
    /// and `solver_error`, how far above the optimum the design can be.
    pub cost_lower_bound: Option<f64>,
    /// kappa of the design (may exceed the target).
    pub kappa: Option<usize>,
    /// The selected tests.
    pub selected_tests: Vec<SelectedTestJson>,
    /// For `optimal`: the other designs of the same cost (the design is
    /// the one `--target-kappa` reports).
    pub ties: Option<TiesJson>,
    /// Rounds for this target.
    pub rounds: usize,
    /// Rows added for this target: cuts, and for robust plans lost-test
    /// in-degree rows.
    pub cuts: usize,
    /// What HiGHS reported about this target's last MILP (cuts carry over
    /// between targets, so it may differ from `--target-kappa`'s).
    pub milp: Option<MilpJson>,
    /// R(K) for this target: evaluations per hour whose window holds more
    /// than K faulty nodes (when the spec has fault probabilities).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_per_hour: Option<f64>,
}

/// Times of a Pareto sweep.
#[derive(Serialize, Debug, JsonSchema)]
pub struct ParetoTiming {
    /// The whole sweep.
    pub total_s: f64,
    /// Per target, in order.
    pub per_target_s: Vec<f64>,
}

/// The `--pareto --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct ParetoJson {
    /// `persys-plan/pareto/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// Every design must stay K-diagnosable after losing any one of its
    /// tests (`--robust`).
    pub robust: bool,
    /// Spec name.
    pub name: String,
    /// Largest kappa reachable with every allowed candidate.
    pub max_kappa: usize,
    /// One row per target from 0 to `max_kappa`.
    pub pareto: Vec<ParetoRow>,
    /// MILP solver.
    pub solver: SolverChoice,
    /// Solver failures, joined, if any row had one.
    pub solver_error: Option<String>,
    /// Times in seconds.
    pub timing: ParetoTiming,
}

/// Builds the Pareto document.
pub fn pareto_json(
    spec: &Spec,
    rows: &[PlanOutcome],
    rates: Option<&[f64]>,
    solver: SolverChoice,
    total_s: f64,
) -> ParetoJson {
    let errors: Vec<String> = rows.iter().filter_map(join_errors).collect();
    ParetoJson {
        schema: ids::PARETO,
        fault_model: spec.fault_model(),
        robust: rows.first().is_some_and(PlanOutcome::robust),
        name: spec.name().to_string(),
        max_kappa: rows.len().saturating_sub(1),
        pareto: rows
            .iter()
            .map(|o| ParetoRow {
                target_kappa: o.target(),
                status: o.status(),
                cost: o.cost().map(round6),
                lp_bound: o.lp_bound(),
                cost_lower_bound: o.lower_bound().map(floor6),
                kappa: o.kappa(),
                selected_tests: o.design().map_or_else(Vec::new, |d| selected_json(spec, d)),
                ties: o.ties().map(ties_json),
                rounds: o.rounds(),
                cuts: o.cuts(),
                milp: o.milp().map(milp_json),
                rate_per_hour: rates.and_then(|r| r.get(o.target()).copied()),
            })
            .collect(),
        solver,
        solver_error: (!errors.is_empty()).then(|| errors.join("; ")),
        timing: ParetoTiming {
            total_s,
            per_target_s: rows.iter().map(|o| o.timing().total_s).collect(),
        },
    }
}
