//! Ties between optimal designs (docs/theory.md §5): how many designs share
//! the optimal cost, and which of them every mode reports.
//!
//! The reported design is the **first in test order**: of two designs of
//! equal cost, the one that leaves out the last-listed test on which they
//! differ (the least `sum_k 2^k x_k`). The order depends on the spec alone,
//! not on the cuts a mode happened to generate, so `--target-kappa`,
//! `--pareto`, `--budget` and the report pick the same design.
//!
//! Both questions are MILPs of the planner's row-generation loop with a
//! cost cap at the optimum ([`TieQuery`]): "another design, not a superset
//! of those found" counts the ties (up to [`super::settings::TIE_LIMIT`]),
//! and "a design before this one in test order" moves to an earlier design
//! until none exists. With every tie enumerated the first is known without
//! the second question. Each query explores at most
//! [`super::settings::TIE_NODES`] branch-and-bound nodes (a limit in work,
//! so the answer is reproducible); when a query stops at it, the design
//! stays optimal and [`Ties`] says what was not settled.

use std::time::Instant;

use super::error::PlanError;
use super::model::TieQuery;
use super::outcome::{PlanTiming, Ties};
use super::planner::{Ended, Planner, Run};

/// Steps towards an earlier design at most (each query's answer is
/// strictly earlier in test order; this bounds the search's length).
const MAX_STEPS: usize = 16;

/// Exchanges a robust planner checks for each tie query before it asks
/// the MILP (each check is one verification of a design).
const SWAP_CHECKS: usize = 4;

/// Whether design `a` comes before design `b` in test order: at the last
/// test where they differ, `a` leaves it out.
pub(super) fn before(a: &[bool], b: &[bool]) -> bool {
    a.iter()
        .zip(b)
        .rev()
        .find(|(x, y)| x != y)
        .is_some_and(|(&x, _)| !x)
}

/// Whether design `a` holds every test of design `b`.
fn superset(a: &[bool], b: &[bool]) -> bool {
    a.iter().zip(b).all(|(&x, &y)| x || !y)
}

/// One tie query's answer.
enum Answer {
    /// A verified design of the optimal cost meeting the query.
    Design(Vec<bool>),
    /// None exists.
    None,
    /// Its node budget, the time limit or a solver failure stopped the
    /// query (or its answer did not meet it within the solver's
    /// tolerances).
    Stopped,
}

impl Planner<'_> {
    /// The ties of optimal design `sel` for `target`: the first design of
    /// its cost in test order, with how many designs share the cost.
    pub(super) fn settle_ties(
        &mut self,
        sel: Vec<bool>,
        target: usize,
        timing: &mut PlanTiming,
        run: &Run<'_>,
    ) -> Result<(Vec<bool>, Ties), PlanError> {
        let t0 = Instant::now();
        if !sel.iter().zip(&self.fixed).any(|(&on, &f)| on && !f) {
            // Only required tests: every other design is a superset.
            return Ok((sel, Ties::unique()));
        }
        let cost = self.selection_cost(&sel);
        let cap = super::planner::cost_cap(cost);
        let mut found = vec![sel];
        let mut all = false;
        while found.len() < self.settings().tie_limit {
            let query = TieQuery {
                cap,
                avoid: found.clone(),
                below: None,
                max_nodes: self.settings().tie_nodes,
                by_order: false,
            };
            let answer = match self.swap_answer(&query, &found, target, timing, run) {
                Some(d) => Answer::Design(d),
                None => self.ask(&query, target, timing, run)?,
            };
            match answer {
                Answer::Design(d) if !found.iter().any(|f| superset(&d, f)) => found.push(d),
                Answer::Design(_) => break,
                Answer::None => {
                    all = true;
                    break;
                }
                Answer::Stopped => break,
            }
        }
        let mut best = found[0].clone();
        for d in &found[1..] {
            if before(d, &best) {
                best = d.clone();
            }
        }
        let mut first = all;
        let mut count = found.len();
        for _ in 0..MAX_STEPS {
            if first {
                break;
            }
            let query = TieQuery {
                cap,
                avoid: Vec::new(),
                below: Some(best.clone()),
                max_nodes: self.settings().tie_nodes,
                // Measured: a robust planner's query that has no answer
                // ends sooner with the cost as objective (the 100-module
                // kappa-5 robust plan: 2 s against 17 s); on plain plans
                // the order's objective needs fewer steps.
                by_order: !self.is_robust(),
            };
            let answer = match self.swap_answer(&query, &[best.clone()], target, timing, run) {
                Some(d) => Answer::Design(d),
                None => self.ask(&query, target, timing, run)?,
            };
            match answer {
                Answer::Design(d) if before(&d, &best) => {
                    if !found.contains(&d) {
                        count += 1;
                        found.push(d.clone());
                    }
                    best = d;
                }
                Answer::None => first = true,
                Answer::Design(_) | Answer::Stopped => break,
            }
        }
        timing.ties_s += t0.elapsed().as_secs_f64();
        let ties = Ties {
            designs: count,
            all,
            first,
        };
        Ok((best, ties))
    }

    /// An answer to a tie query from the designs in `bases` by one
    /// exchange, for a robust planner: its tie MILPs spend seconds at the
    /// root (the 100-module kappa-5 plan: 2 to 7 s each), where checking a
    /// design is one verification. The exchanges of one test for at most
    /// [`super::model::EXCHANGE_SIZE`] others within the cost cap that keep
    /// every row of the MILP and meet the query
    /// ([`super::model::Rows::exchanges`]) are verified in turn, at most
    /// [`SWAP_CHECKS`] of them; an answer is a verified design like the
    /// MILP's, its unneeded zero-cost tests dropped. `None` sends the query
    /// to the MILP.
    fn swap_answer(
        &self,
        query: &TieQuery,
        bases: &[Vec<bool>],
        target: usize,
        timing: &mut PlanTiming,
        run: &Run<'_>,
    ) -> Option<Vec<bool>> {
        if !self.is_robust() {
            return None;
        }
        let t0 = Instant::now();
        let meets = |d: &[bool]| {
            self.selection_cost(d) <= query.cap
                && !query.avoid.iter().any(|f| superset(d, f))
                && query.below.as_ref().is_none_or(|b| before(d, b))
        };
        let exchanged = |base: &[bool], a: usize, set: &[usize]| {
            let mut d = base.to_vec();
            d[a] = false;
            for &b in set {
                d[b] = true;
            }
            d
        };
        let mut checks = 0;
        let mut answer = None;
        'bases: for base in bases {
            let slack = (query.cap - self.selection_cost(base)).max(0.0);
            let keep = |a: usize, set: &[usize]| meets(&exchanged(base, a, set));
            let earlier = query.below.is_some();
            for (a, set) in
                self.rows
                    .exchanges(base, target, slack, earlier, keep, SWAP_CHECKS - checks)
            {
                checks += 1;
                let d = exchanged(base, a, &set);
                match self.reaches(&d, target, run) {
                    Ok(true) => {
                        let d = self.prune_free_tests(d, target, run);
                        answer = meets(&d).then_some(d);
                        break 'bases;
                    }
                    Ok(false) => {}
                    Err(_) => break 'bases,
                }
            }
            if checks >= SWAP_CHECKS {
                break;
            }
        }
        timing.kappa_s += t0.elapsed().as_secs_f64();
        answer
    }

    /// One tie query through the row-generation loop. Its answers are
    /// verified designs (the loop checks them as it checks any design), so
    /// an answer found before the time limit counts even unproven. An
    /// answer's unneeded zero-cost tests are dropped, so no design counted
    /// is another with free tests added; the caller checks that the answer
    /// meets the query (an answer that does not, within the solver's
    /// tolerances, ends the search rather than looping on it).
    fn ask(
        &mut self,
        query: &TieQuery,
        target: usize,
        timing: &mut PlanTiming,
        run: &Run<'_>,
    ) -> Result<Answer, PlanError> {
        if query.max_nodes == 0 {
            // No node to explore: the MILP is not asked.
            return Ok(Answer::Stopped);
        }
        let (ended, _, _) = self.row_generation(target, Some(query), timing, run)?;
        Ok(match ended {
            Ended::Proven(d) | Ended::Unproven(d) => {
                let d = self.prune_free_tests(d, target, run);
                if self.selection_cost(&d) <= query.cap {
                    Answer::Design(d)
                } else {
                    Answer::Stopped
                }
            }
            Ended::Infeasible => Answer::None,
            Ended::NoPoint | Ended::Failed(_) => Answer::Stopped,
        })
    }
}
