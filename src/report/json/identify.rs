//! The `identify --json` document.

use schemars::JsonSchema;
use serde::Serialize;

use crate::analysis::IdentifyRun;
use crate::graph::DiagGraph;
use crate::identify::IdentStatus;
use crate::report::format::names;

use super::ids;

/// Timing of an identification.
#[derive(Serialize, Debug, JsonSchema)]
pub struct IdentifyTiming {
    /// Seconds spent identifying.
    pub identify_s: f64,
}

/// The `identify --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct IdentifyJson {
    /// `persys-plan/identify/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// Some test failed.
    pub detected: bool,
    /// `identified`, `ambiguous`, `exceeds_bound` or `search_limit`.
    pub status: crate::identify::IdentStatus,
    /// What the user may conclude, in words.
    pub conclusion: String,
    /// The executions the user may treat as faulty under the bound: the
    /// unique explanation (identified) or the certainly faulty ones
    /// (ambiguous).
    pub faulty: Vec<String>,
    /// In every consistent fault set of at most T executions.
    pub certainly_faulty: Vec<String>,
    /// In some consistent fault set of at most T executions, not in all.
    pub undetermined: Vec<String>,
    /// The minimum consistent fault sets found: the most parsimonious
    /// explanations, not necessarily the truth.
    pub candidates: Vec<Vec<String>>,
    /// More candidates exist than are listed.
    pub candidates_truncated: bool,
    /// The bound T.
    pub bound: usize,
    /// kappa of the graph.
    pub kappa: usize,
    /// `search` or `matching`.
    pub algorithm: crate::analysis::Algorithm,
    /// Outcomes marked `-` (the test did not run).
    pub missing_outcomes: usize,
    /// Search nodes visited (the work counted against the cap).
    pub search_nodes: u64,
    /// With `--offset S`: the window `[S, S + W)` of the running schedule
    /// the syndrome belongs to (absent: the start-up window, or an edge
    /// list).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window_offset_s: Option<f64>,
    /// Times.
    pub timing: IdentifyTiming,
}

/// What an identification lets the user conclude, in one sentence.
pub fn conclusion(status: IdentStatus, t: usize) -> String {
    match status {
        IdentStatus::Identified => format!(
            "if at most {t} executions are faulty, the faulty ones are exactly those listed"
        ),
        IdentStatus::Ambiguous => format!(
            "if at most {t} executions are faulty, the certainly faulty ones are faulty, the undetermined ones may or may not be, and all others are fault-free"
        ),
        IdentStatus::ExceedsBound => format!("more than {t} executions are faulty"),
        IdentStatus::SearchLimit => {
            "nothing: the search cap was reached before the question was settled".to_string()
        }
    }
}

/// Builds the `identify` document.
pub fn identify_json(
    g: &DiagGraph,
    run: &IdentifyRun,
    fault_model: crate::spec::FaultModel,
) -> IdentifyJson {
    let id = &run.identification;
    IdentifyJson {
        schema: ids::IDENTIFY,
        fault_model,
        detected: id.detected,
        status: id.status,
        conclusion: conclusion(id.status, run.bound),
        faulty: names(g, id.faulty()),
        certainly_faulty: names(g, &id.certainly_faulty),
        undetermined: names(g, &id.undetermined),
        candidates: id.candidates.iter().map(|c| names(g, c)).collect(),
        candidates_truncated: id.candidates_truncated,
        bound: run.bound,
        kappa: run.kappa,
        algorithm: run.algorithm,
        missing_outcomes: id.missing,
        search_nodes: id.search_nodes,
        window_offset_s: None,
        timing: IdentifyTiming {
            identify_s: run.identify_s,
        },
    }
}
