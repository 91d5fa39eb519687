//! Plans over many targets from one planner: the Pareto curve (two
//! chains of targets sharing cuts) and the largest target within a budget.

use super::error::PlanError;
use super::outcome::{BudgetOutcome, PlanOutcome, PlanStatus};
use super::planner::Planner;
use crate::progress::{Progress, ProgressFn};

impl<'a> Planner<'a> {
    /// The minimum cost for every target from 0 to the largest reachable.
    /// The targets run as two fixed chains (even and odd targets), each
    /// with its own copy of the planner reusing its own cuts from target
    /// to target, on two threads when there are two: the chains do not
    /// depend on the thread count, so neither do the results. Their cuts
    /// are kept for later plans. `progress` is told after each target.
    pub fn pareto(&mut self, progress: ProgressFn<'_>) -> Result<Vec<PlanOutcome>, PlanError> {
        let kmax = self.max_kappa()?.kappa();
        let total = kmax + 1;
        let done = std::sync::atomic::AtomicUsize::new(0);
        let chain = |p: &mut Planner<'a>, first: usize| -> Result<Vec<PlanOutcome>, PlanError> {
            (first..=kmax)
                .step_by(2)
                .map(|k| {
                    let out = p.plan(k)?;
                    let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    progress(Progress {
                        step: "Pareto sweep",
                        done: d as u64,
                        total: total as u64,
                    });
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
        progress: ProgressFn<'_>,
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
            progress(Progress {
                step: "planning within budget",
                done: (k + 1) as u64,
                total: (kmax + 1) as u64,
            });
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
}
