//! The `simulate --json` document and the validation block of the main job.

use schemars::JsonSchema;
use serde::Serialize;

use crate::analysis::{SimulationRun, Validation};
use crate::graph::DiagGraph;
use crate::report::format::round9;
use crate::simulate::{SimRow, SimTiming};

use super::ids;

/// One simulation row with its rates (exact quotients, never rounded up).
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct SimRowJson {
    /// The counts.
    #[serde(flatten)]
    pub row: SimRow,
    /// `detected / trials`.
    pub detection_rate: f64,
    /// `exact / trials`.
    pub exact_rate: f64,
    /// `ambiguous / trials`.
    pub ambiguous_rate: f64,
    /// `wrong / trials`.
    pub wrong_rate: f64,
    /// `exceeds_bound / trials`.
    pub exceeds_bound_rate: f64,
}

pub(crate) fn rate(x: usize, n: usize) -> f64 {
    if n == 0 {
        0.0
    } else {
        x as f64 / n as f64
    }
}

/// Rows with their rates.
pub fn rows_json(rows: &[SimRow]) -> Vec<SimRowJson> {
    rows.iter()
        .map(|r| SimRowJson {
            row: r.clone(),
            detection_rate: rate(r.detected, r.trials),
            exact_rate: rate(r.exact, r.trials),
            ambiguous_rate: rate(r.ambiguous, r.trials),
            wrong_rate: rate(r.wrong, r.trials),
            exceeds_bound_rate: rate(r.exceeds_bound, r.trials),
        })
        .collect()
}

/// The validation of a design (the same in the main job and the report).
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct ValidationJson {
    /// Seed of every random choice.
    pub seed: u64,
    /// Syndromes per fault count.
    pub trials: usize,
    /// kappa of the design.
    pub design_kappa: usize,
    /// The identifier's bound T (the design's kappa).
    pub bound: usize,
    /// Every syndrome with at most kappa faults identified exactly.
    pub passed: bool,
    /// Random adversary, 0..=kappa faults, T = kappa.
    pub within: Vec<SimRowJson>,
    /// Exact worst-case adversary beyond kappa with T = kappa: the bound
    /// assumption is violated; `wrong` counts confidently wrong answers.
    pub beyond: Vec<SimRowJson>,
    /// Exact worst-case adversary beyond kappa with T = the fault count:
    /// the assumption holds, `wrong` is always 0, `exact` is the share
    /// identifiable whatever the faulty modules report.
    pub beyond_at_fault_count: Vec<SimRowJson>,
    /// Across several windows: each window's own counts (`trials` is then
    /// per fault count in each window, each window drawn with its own
    /// seed); absent for one window.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub per_window: Vec<WindowValidationJson>,
}

/// One window's share of a validation across windows.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct WindowValidationJson {
    /// The window is `[offset_s, offset_s + W)`.
    pub offset_s: f64,
    /// The seed of its syndromes.
    pub seed: u64,
    /// Syndromes with at most kappa faults.
    pub within: usize,
    /// Of those, identified exactly.
    pub within_exact: usize,
    /// Syndromes beyond kappa (exact worst-case adversary, T = kappa).
    pub beyond: usize,
    /// Of those, flagged: no consistent set within the bound.
    pub beyond_flagged: usize,
    /// Of those, ambiguous.
    pub beyond_ambiguous: usize,
    /// Of those, confidently wrong.
    pub beyond_wrong: usize,
}

/// Builds the validation document.
pub fn validation_json(v: &Validation) -> ValidationJson {
    ValidationJson {
        seed: v.policy.seed,
        trials: v.policy.trials,
        design_kappa: v.design_kappa,
        bound: v.design_kappa,
        passed: v.passed(),
        within: rows_json(&v.within.rows),
        beyond: rows_json(&v.beyond.rows),
        beyond_at_fault_count: rows_json(&v.at_count.rows),
        per_window: v
            .per_window
            .iter()
            .map(|w| WindowValidationJson {
                offset_s: round9(w.offset_s),
                seed: w.seed,
                within: w.within,
                within_exact: w.within_exact,
                beyond: w.beyond,
                beyond_flagged: w.beyond_flagged,
                beyond_ambiguous: w.beyond_ambiguous,
                beyond_wrong: w.beyond_wrong,
            })
            .collect(),
    }
}

/// Timing of a simulation.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SimTimingJson {
    /// Seconds for the whole run.
    pub total_s: f64,
    /// Syndromes generated and identified per second, over the whole run.
    pub syndromes_per_s: f64,
    /// Identification time per fault count.
    pub per_faults: Vec<SimTiming>,
}

/// The `simulate --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SimulateJson {
    /// `persys-plan/simulate/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
    /// kappa of the graph.
    pub kappa: usize,
    /// Identification bound T.
    pub bound: usize,
    /// Seed.
    pub seed: u64,
    /// Faulty-tester model.
    pub adversary: crate::simulate::Adversary,
    /// Trials per fault count (sampled runs).
    pub trials: usize,
    /// Every fault set of each size was enumerated (`--all-fault-sets`).
    pub exhaustive: bool,
    /// Probability that an outcome was dropped as missing.
    pub missing: f64,
    /// One row per fault count.
    pub rows: Vec<SimRowJson>,
    /// With `--offset S`: the window `[S, S + W)` of the running schedule
    /// simulated (absent: the start-up window, or an edge list).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window_offset_s: Option<f64>,
    /// Times.
    pub timing: SimTimingJson,
}

/// Builds the `simulate` document.
pub fn simulate_json(
    g: &DiagGraph,
    run: &SimulationRun,
    fault_model: crate::spec::FaultModel,
) -> SimulateJson {
    SimulateJson {
        schema: ids::SIMULATE,
        fault_model,
        nodes: g.node_count(),
        edges: g.edge_count(),
        kappa: run.kappa.kappa(),
        bound: run.settings.bound,
        seed: run.settings.seed,
        adversary: run.settings.adversary,
        trials: run.settings.trials,
        exhaustive: run.settings.exhaustive,
        missing: run.settings.missing,
        rows: rows_json(&run.report.rows),
        window_offset_s: None,
        timing: SimTimingJson {
            total_s: run.total_s,
            syndromes_per_s: {
                let n: usize = run.report.rows.iter().map(|r| r.trials).sum();
                if run.total_s > 0.0 {
                    (n as f64 / run.total_s).round()
                } else {
                    0.0
                }
            },
            per_faults: run.report.timing.clone(),
        },
    }
}
