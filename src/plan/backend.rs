//! The solvers behind the planner, behind one small trait: the planner
//! never names a solver, and the tests swap in one that fails to check
//! the failure paths (a verified fallback design, the failure reported).

use std::sync::Arc;

use super::error::{SolverError, SolverStage};
use super::model::{self, MilpOutcome, Rows};
use super::settings::SolverChoice;

/// What the planner asks of a solver.
pub(crate) trait Backend: Send + Sync {
    /// The MILP over `rows` for `target`, within `time_limit_s` seconds
    /// (the solver's log on stderr when `verbose`).
    fn milp(&self, rows: &Rows, target: usize, time_limit_s: f64, verbose: bool) -> MilpOutcome;
    /// The LP relaxation's optimum over the in-degree rows, as a sound
    /// lower bound (docs/theory.md §5).
    fn lp(&self, rows: &Rows, target: usize) -> Result<f64, SolverError>;
}

/// The MILP by the chosen good_lp solver, the LP (and its dual bound) by
/// HiGHS.
struct GoodLp(SolverChoice);

impl Backend for GoodLp {
    fn milp(&self, rows: &Rows, target: usize, time_limit_s: f64, verbose: bool) -> MilpOutcome {
        model::solve_milp(rows, target, self.0, time_limit_s, verbose)
    }
    fn lp(&self, rows: &Rows, target: usize) -> Result<f64, SolverError> {
        model::solve_lp(rows, target).map_err(|message| SolverError::Failed {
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

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::{backend_for, Backend};
    use crate::limits::Limits;
    use crate::plan::error::{SolverError, SolverStage};
    use crate::plan::model::{MilpOutcome, Rows};
    use crate::plan::{PlanSettings, PlanStatus, Planner, SolverChoice};
    use crate::spec::Spec;
    use crate::unroll::unroll;

    /// A solver that fails at the stages asked, and otherwise is HiGHS.
    struct Failing {
        milp: bool,
        lp: bool,
    }

    impl Failing {
        fn error(stage: SolverStage) -> SolverError {
            SolverError::Failed {
                solver: "failing",
                stage,
                message: "this backend fails on purpose".into(),
            }
        }
    }

    impl Backend for Failing {
        fn milp(&self, rows: &Rows, target: usize, limit: f64, verbose: bool) -> MilpOutcome {
            if self.milp {
                return MilpOutcome::Failed(Self::error(SolverStage::Milp));
            }
            backend_for(SolverChoice::Highs).milp(rows, target, limit, verbose)
        }
        fn lp(&self, rows: &Rows, target: usize) -> Result<f64, SolverError> {
            if self.lp {
                return Err(Self::error(SolverStage::Lp));
            }
            backend_for(SolverChoice::Highs).lp(rows, target)
        }
    }

    fn av_stack() -> (Spec, crate::unroll::UnrolledGraph) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/av-stack.yaml");
        let spec = Spec::from_path(std::path::Path::new(path)).unwrap();
        let u = unroll(&spec, &Limits::default(), "av-stack.yaml").unwrap();
        (spec, u)
    }

    #[test]
    fn a_failed_milp_keeps_a_verified_fallback_design_and_says_so() {
        let (spec, u) = av_stack();
        let failing = Arc::new(Failing {
            milp: true,
            lp: false,
        });
        let o = Planner::new(&spec, &u, &PlanSettings::new())
            .unwrap()
            .with_backend(failing)
            .plan(2)
            .unwrap();
        assert_eq!(o.status(), PlanStatus::SolverError);
        assert!(o.milp().is_none(), "no MILP report from a failed solver");
        assert!(o
            .solver_errors()
            .iter()
            .any(|e| e.to_string().contains("fails on purpose")));
        let design = o.design().expect("the fallback design");
        // Checked against the design's own graph, not taken from the plan.
        let g = u.design_graph(&design.selection(spec.tests().len()));
        assert!(crate::kappa::is_diagnosable(&g, 2));
        // The JSON document names the failure and still shows the design.
        let doc = crate::report::json::plan_json(&spec, &u, &o, SolverChoice::Highs, None);
        let v = serde_json::to_value(&doc).unwrap();
        assert!(v["solver_error"]
            .as_str()
            .unwrap()
            .contains("fails on purpose"));
        assert!(!v["selected_tests"].as_array().unwrap().is_empty());
    }

    #[test]
    fn a_failed_lp_leaves_the_design_optimal_without_a_bound() {
        let (spec, u) = av_stack();
        let failing = Arc::new(Failing {
            milp: false,
            lp: true,
        });
        let o = Planner::new(&spec, &u, &PlanSettings::new())
            .unwrap()
            .with_backend(failing)
            .plan(2)
            .unwrap();
        let ok = Planner::new(&spec, &u, &PlanSettings::new())
            .unwrap()
            .plan(2)
            .unwrap();
        assert_eq!(o.status(), PlanStatus::Optimal);
        assert_eq!(o.lp_bound(), None);
        assert!(ok.lp_bound().is_some());
        assert_eq!(o.cost(), ok.cost());
        assert!(o
            .solver_errors()
            .iter()
            .any(|e| e.to_string().contains("fails on purpose")));
    }
}
