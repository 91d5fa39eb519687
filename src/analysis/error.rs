//! Errors and progress reporting of the analysis stage.

use crate::error::InputError;
use crate::identify::IdentifyError;
use crate::plan::PlanError;

/// Why an analysis step gave no answer (outcomes such as `unreachable` or
/// `ambiguous` are values, not errors).
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// Bad input: a file, a name, a limit.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The planner failed (bad settings or a solver failure without answer).
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// Identification was given outcomes that do not fit the graph (one
    /// per edge, in edge order).
    #[error(transparent)]
    Identify(#[from] IdentifyError),
    /// A result failed its own check: a bug in persys-plan.
    #[error("internal check failed: {0}")]
    Internal(String),
}

pub use crate::progress::{no_progress, Progress, ProgressFn};
