//! The solvers behind the planner, behind one small trait: the planner
//! never names a solver, and the tests swap in one that fails to check
//! the failure paths (a verified fallback design, the failure reported).

use std::sync::Arc;

use super::error::{SolverError, SolverStage};
use super::model::{self, MilpOutcome, Rows, TieQuery};
use super::settings::SolverChoice;

/// What the planner asks of a solver.
pub(crate) trait Backend: Send + Sync {
    /// The MILP over `rows` for `target`, with a tie query's rows and
    /// objective when given, within `time_limit_s` seconds (the solver's
    /// log on stderr when `verbose`).
    fn milp(
        &self,
        rows: &Rows,
        target: usize,
        query: Option<&TieQuery>,
        time_limit_s: f64,
        verbose: bool,
    ) -> MilpOutcome;
    /// The LP relaxation's optimum over the in-degree rows, as a sound
    /// lower bound (docs/theory.md §5).
    fn lp(&self, rows: &Rows, target: usize) -> Result<f64, SolverError>;
    /// The LP relaxation over every row, cuts included: each test's value
    /// at an optimum.
    fn lp_point(&self, rows: &Rows, target: usize) -> Result<Vec<f64>, SolverError>;
}

/// The MILP by the chosen good_lp solver, the LP (and its dual bound) by
/// HiGHS.
struct GoodLp(SolverChoice);

impl Backend for GoodLp {
    fn milp(
        &self,
        rows: &Rows,
        target: usize,
        query: Option<&TieQuery>,
        time_limit_s: f64,
        verbose: bool,
    ) -> MilpOutcome {
        model::solve_milp(rows, target, self.0, time_limit_s, verbose, query)
    }
    fn lp(&self, rows: &Rows, target: usize) -> Result<f64, SolverError> {
        model::solve_lp(rows, target).map_err(|message| SolverError::Failed {
            solver: SolverChoice::Highs.as_str(),
            stage: SolverStage::Lp,
            message,
        })
    }
    fn lp_point(&self, rows: &Rows, target: usize) -> Result<Vec<f64>, SolverError> {
        model::solve_lp_point(rows, target).map_err(|message| SolverError::Failed {
            solver: SolverChoice::Highs.as_str(),
            stage: SolverStage::Lp,
            message,
        })
    }
}

/// The backend for a user's solver choice.
pub(crate) fn backend_for(choice: SolverChoice) -> Arc<dyn Backend> {
    Arc::new(GoodLp(choice))
}

/// A solver that fails at the stages asked, and otherwise is HiGHS (for
/// the tests of the failure paths).
#[cfg(test)]
pub(crate) struct Failing {
    /// The MILP fails.
    pub milp: bool,
    /// The LP fails.
    pub lp: bool,
}

#[cfg(test)]
impl Failing {
    fn error(stage: SolverStage) -> SolverError {
        SolverError::Failed {
            solver: "failing",
            stage,
            message: "this backend fails on purpose".into(),
        }
    }
}

#[cfg(test)]
impl Backend for Failing {
    fn milp(
        &self,
        rows: &Rows,
        target: usize,
        query: Option<&TieQuery>,
        limit: f64,
        verbose: bool,
    ) -> MilpOutcome {
        if self.milp {
            return MilpOutcome::Failed(Self::error(SolverStage::Milp));
        }
        backend_for(SolverChoice::Highs).milp(rows, target, query, limit, verbose)
    }
    fn lp(&self, rows: &Rows, target: usize) -> Result<f64, SolverError> {
        if self.lp {
            return Err(Self::error(SolverStage::Lp));
        }
        backend_for(SolverChoice::Highs).lp(rows, target)
    }
    fn lp_point(&self, rows: &Rows, target: usize) -> Result<Vec<f64>, SolverError> {
        if self.lp {
            return Err(Self::error(SolverStage::Lp));
        }
        backend_for(SolverChoice::Highs).lp_point(rows, target)
    }
}
