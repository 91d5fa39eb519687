//! Planning errors: bad input, and solver failures typed at the solver
//! boundary.

use serde::Serialize;

use crate::error::InputError;

/// Which solver stage failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SolverStage {
    /// The MILP (design selection).
    Milp,
    /// The LP relaxation (the lower bound).
    Lp,
}

/// A solver failure, typed at the solver boundary.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SolverError {
    /// The solver returned an error.
    #[error("{solver} ({stage:?} stage) failed: {message}")]
    Failed {
        /// Which solver (`highs`, `cbc`, `clarabel`).
        solver: &'static str,
        /// Which stage.
        stage: SolverStage,
        /// The solver's own message.
        message: String,
    },
    /// The MILP was reported infeasible although every allowed candidate
    /// together reaches the target: a solver or model bug.
    #[error("{solver} reported the MILP infeasible although the full candidate set reaches the target; this is a bug")]
    InfeasibleModel {
        /// Which solver.
        solver: &'static str,
    },
    /// Row generation found a violated set but no new cut: a bug.
    #[error("row generation produced no new cut; this is a bug")]
    NoNewCut,
}

/// Why planning failed (as opposed to an outcome such as `unreachable`).
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// Bad settings or names.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A solver failed in a way that leaves no answer.
    #[error(transparent)]
    Solver(#[from] SolverError),
}
