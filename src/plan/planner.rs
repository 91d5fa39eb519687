//! The planner: in-degree rows, the row-generation loop with the flow
//! engine's cuts, the robust and local variants, the greedy fallback.

use std::collections::BTreeMap;
use std::time::Instant;

use super::backend;
use super::error::{PlanError, SolverError};
use super::model::{self, Found, MilpOutcome, MilpStats, Rows};
use super::outcome::*;
use super::settings::PlanSettings;
use crate::error::InputError;
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::{self, violated_sets, witness, Kappa};
use crate::progress::{Progress, ProgressFn};
use crate::spec::{Spec, TestId};
use crate::unroll::UnrolledGraph;

/// The progress step of a MILP round (`done`: the round).
pub const ROUND_STEP: &str = "planning, MILP round";
/// The progress step of a tie query's MILP rounds (`done`: the round of
/// this query): the design is optimal, and which of the designs of its
/// cost is reported is being settled (docs/theory.md §5).
pub const TIES_STEP: &str = "settling ties, MILP round";
/// The progress step of a robust planner's lost-test checks (`done`: the
/// checks left in this pass).
pub const LOST_TESTS_STEP: &str = "planning: lost-test checks left";

/// The deadline and progress display of one planning run.
pub(super) struct Run<'c> {
    /// `None`: a limit beyond what the clock can represent, so no limit.
    deadline: Option<Instant>,
    progress: ProgressFn<'c>,
    /// The largest best bound of the plan's own MILP rounds (tie queries
    /// excluded), rounded down: each round's rows hold for every design
    /// reaching the target, so each bound is one on the optimum.
    bound: std::cell::Cell<f64>,
}

impl Run<'_> {
    fn out_of_time(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
    /// Seconds left before the deadline (infinite without one).
    fn remaining_s(&self) -> f64 {
        self.deadline.map_or(f64::INFINITY, |d| {
            d.saturating_duration_since(Instant::now()).as_secs_f64()
        })
    }
}

/// The time limit struck in the middle of a check; `checked` of its
/// lost-test checks were done.
pub(super) struct OutOfTime {
    checked: usize,
}

/// Mending rounds of one MILP point at most ([`Planner::mend`]).
const MEND_ROUNDS: usize = 12;

/// LP relaxations solved for cuts before the first MILP at most.
const LP_ROUNDS: usize = 30;

/// The thresholds at which an LP point is read as a design.
const LP_THRESHOLDS: [f64; 6] = [1.0, 0.75, 0.5, 0.35, 0.2, 0.1];

/// Lost tests checked between two looks at the deadline.
const LOSS_CHUNK: usize = 64;

/// A design and what the loss of each of its tests removes
/// ([`Planner::losses`]).
struct Losses {
    sel: Vec<bool>,
    /// The selected tests, ascending.
    tests: Vec<usize>,
    /// Per window: the design's graph, and per selected test (in `tests`
    /// order) the edges of that graph only the test produces.
    windows: Vec<(DiagGraph, Vec<Vec<u32>>)>,
}

/// Whether a selection reaches a target.
enum Reach {
    Yes,
    /// Not even without a loss.
    No,
    /// Only until the loss of this selected test (robust planners).
    NotAfterLosing(usize),
}

/// A planner over one unrolled spec; keeps its cuts between targets so a
/// Pareto sweep reuses them. A cut derived for target `K` is valid for every
/// target `>= K` and is only used for those.
#[derive(Clone)]
pub struct Planner<'a> {
    spec: &'a Spec,
    /// The windows every design must hold in (docs/theory.md §13); one for
    /// the start-up window alone.
    windows: Vec<&'a UnrolledGraph>,
    settings: PlanSettings,
    allowed: Vec<bool>,
    pub(super) fixed: Vec<bool>,
    pub(super) rows: Rows,
    /// Each window's graph with every allowed test.
    full: Vec<DiagGraph>,
    full_kappa: Option<(usize, Kappa)>,
    /// Plan for designs that stay K-diagnosable after losing any one
    /// selected test (docs/theory.md §12).
    robust: bool,
    /// Executions that must be settled (own kappa at least the target) in
    /// a given window: `(window index, node)` (docs/theory.md §15).
    local: Vec<(usize, NodeId)>,
    /// Only the local requirements count: no window need be
    /// K-diagnosable as a whole.
    local_only: bool,
    /// The solver.
    backend: std::sync::Arc<dyn backend::Backend>,
    /// Per window and test, the executions the test tests, ascending
    /// (robust planners: the only executions a lost test can leave
    /// violated).
    heads: std::sync::Arc<Vec<Vec<Vec<u32>>>>,
}

/// Rounds an LP optimum down so that solver accuracy and decimal rounding
/// never lift it above the true value.
fn sound_lp_bound(v: f64) -> f64 {
    let margin = 1e-7 * v.abs().max(1.0);
    (((v - margin) * 1e6).floor() / 1e6).max(0.0)
}

/// The costs counted equal to `cost`: at most a relative `1e-9` above
/// it, for the solver's tolerance (docs/theory.md §5).
pub(super) fn cost_cap(cost: f64) -> f64 {
    cost + 1e-9 * cost.abs().max(1.0)
}

impl<'a> Planner<'a> {
    /// Validates the settings and builds the in-degree rows.
    pub fn new(
        spec: &'a Spec,
        unrolled: &'a UnrolledGraph,
        settings: &PlanSettings,
    ) -> Result<Self, PlanError> {
        Self::over_windows(spec, vec![unrolled], settings)
    }

    /// A planner whose designs must hold in every one of `windows` (the
    /// windows a running monitor evaluates, docs/theory.md §13): one set of
    /// test variables, the in-degree rows and cuts of every window (rows
    /// with the same tests merged), each design checked in every window.
    pub fn over_windows(
        spec: &'a Spec,
        windows: Vec<&'a UnrolledGraph>,
        settings: &PlanSettings,
    ) -> Result<Self, PlanError> {
        settings.validate(spec)?;
        let bad = windows.is_empty()
            || windows
                .iter()
                .any(|u| u.graph().node_count() == 0 || u.test_count() != spec.tests().len());
        if bad {
            return Err(InputError::whole(
                "planner",
                "the unrolled graph has no executions, or was not unrolled from this spec",
            )
            .with_hint("check the window: every module must run at least once in it")
            .into());
        }
        let t = spec.tests().len();
        let mut allowed = vec![true; t];
        for &e in &settings.exclude {
            allowed[e.index()] = false;
        }
        let mut fixed: Vec<bool> = spec.tests().iter().map(|x| x.required()).collect();
        for &r in &settings.require {
            fixed[r.index()] = true;
        }
        let costs = spec.tests().iter().map(|x| x.cost()).collect();
        let mut rows = Rows::new(costs, allowed.clone(), fixed.clone());
        for u in &windows {
            rows = Self::indegree_rows(u, rows);
        }
        let full = windows.iter().map(|u| u.design_graph(&allowed)).collect();
        Ok(Planner {
            spec,
            windows,
            settings: settings.clone(),
            allowed,
            fixed,
            rows,
            full,
            full_kappa: None,
            robust: false,
            local: Vec::new(),
            local_only: false,
            backend: backend::backend_for(settings.solver),
            heads: std::sync::Arc::default(),
        })
    }

    /// The same planner on another solver (the tests' failing one).
    #[cfg(test)]
    pub(crate) fn with_backend(mut self, backend: std::sync::Arc<dyn backend::Backend>) -> Self {
        self.backend = backend;
        self
    }

    /// The same planner, with executions that must also be settled (their
    /// own kappa at least the target) in given windows: `(window index,
    /// node)` pairs over this planner's windows (docs/theory.md §15).
    /// Every design it returns meets them; it is the cheapest that does.
    pub fn with_local_requirements(mut self, local: Vec<(usize, NodeId)>) -> Planner<'a> {
        self.local = local;
        self
    }

    /// A planner for the local requirements `local` alone: the cheapest
    /// design that settles each listed execution in its window (own kappa
    /// at least the target), with no window required to be K-diagnosable
    /// as a whole. Its rows are the in-degree rows of those executions and
    /// the cuts of their violated local sets.
    pub fn only_local_requirements(mut self, local: Vec<(usize, NodeId)>) -> Planner<'a> {
        let costs = self.spec.tests().iter().map(|x| x.cost()).collect();
        let mut rows = Rows::new(costs, self.allowed.clone(), self.fixed.clone());
        // A robust planner's cuts stay doubled: each is of a set holding a
        // required execution (docs/theory.md §12).
        rows.cover = self.rows.cover;
        for &(w, v) in &local {
            let sets = Self::testers_of(self.windows[w], v, &rows);
            rows.add_indeg(sets);
        }
        self.rows = rows;
        self.local = local;
        self.local_only = true;
        self
    }

    /// The local requirements no design can meet (with every allowed
    /// test, the execution's own kappa is below `target` in its window).
    pub fn unmet_local_requirements(&self, target: usize) -> Vec<(usize, NodeId)> {
        self.local
            .iter()
            .copied()
            .filter(|&(w, v)| local_kappa_of(&self.full[w], v) < target)
            .collect()
    }

    /// `v`'s testers in `unrolled`, each as the set of allowed tests
    /// producing that edge: the terms of its in-degree row.
    fn testers_of(unrolled: &UnrolledGraph, v: NodeId, rows: &Rows) -> Vec<Vec<u32>> {
        unrolled
            .graph()
            .in_edges(v)
            .iter()
            .filter_map(|&e| {
                let set: Vec<u32> = unrolled
                    .edge_tests(e as usize)
                    .iter()
                    .filter(|k| rows.allowed[k.index()])
                    .map(|k| k.0)
                    .collect();
                (!set.is_empty()).then_some(set)
            })
            .collect()
    }

    /// One in-degree row per node: its testers, each as the set of allowed
    /// tests producing that edge.
    fn indegree_rows(unrolled: &UnrolledGraph, mut rows: Rows) -> Rows {
        for v in unrolled.graph().node_ids() {
            let sets = Self::testers_of(unrolled, v, &rows);
            rows.add_indeg(sets);
        }
        rows
    }

    /// A planner for *robust* designs: K-diagnosable, and still
    /// K-diagnosable after losing any one selected test (docs/theory.md
    /// §12). Its lost-test cuts are its own (they are not valid for plain
    /// plans).
    pub fn robust(&self) -> Planner<'a> {
        // The plain cuts hold for robust designs twice over (§12); the
        // doubled cuts and the lost-test cuts stay in this copy's rows, so
        // they never reach plain plans.
        let mut p = self.clone();
        p.robust = true;
        p.rows.cover = 2;
        if p.heads.is_empty() {
            p.heads =
                std::sync::Arc::new(self.windows.iter().map(|u| u.tested_by_test()).collect());
        }
        for u in &self.windows {
            for row in robust_rows(u, &self.allowed) {
                p.rows.add_robust(row);
            }
        }
        p
    }

    /// Whether selection `sel` reaches `target` (and, for a robust planner,
    /// keeps it after losing any one selected test). Only a robust planner
    /// can run out of time here: it checks one loss at a time, against the
    /// run's deadline.
    fn reach(&self, sel: &[bool], target: usize, run: &Run<'_>) -> Result<Reach, OutOfTime> {
        if !self.diagnosable(sel, target) {
            return Ok(Reach::No);
        }
        if !self.robust {
            return Ok(Reach::Yes);
        }
        let losses = self.losses(sel);
        let mut checked = 0;
        for chunk in losses.tests.chunks(LOSS_CHUNK) {
            if run.out_of_time() {
                return Err(OutOfTime { checked });
            }
            (run.progress)(Progress {
                step: LOST_TESTS_STEP,
                done: (losses.tests.len() - checked) as u64,
                total: 0,
            });
            let range = checked..checked + chunk.len();
            let broken = self.breaking_losses(&losses, range, target);
            if let Some(j) = broken.iter().position(|&b| b) {
                return Ok(Reach::NotAfterLosing(chunk[j]));
            }
            checked += chunk.len();
        }
        Ok(Reach::Yes)
    }

    /// The selected tests of `sel` and, in every window, the design's
    /// graph with the edges each test's loss removes (those no other
    /// selected test produces). Without local requirements only; with
    /// them, the graphs are left empty.
    fn losses(&self, sel: &[bool]) -> Losses {
        let tests: Vec<usize> = (0..sel.len()).filter(|&k| sel[k]).collect();
        if !self.local.is_empty() {
            return Losses {
                sel: sel.to_vec(),
                tests,
                windows: Vec::new(),
            };
        }
        let windows = self
            .windows
            .iter()
            .map(|u| {
                let (design, mut removed) = u.design_losses(sel);
                let removed = tests
                    .iter()
                    .map(|&k| std::mem::take(&mut removed[k]))
                    .collect();
                (design.into_owned(), removed)
            })
            .collect();
        Losses {
            sel: sel.to_vec(),
            tests,
            windows,
        }
    }

    /// For the selected tests `losses.tests[range]`: whether losing the
    /// test leaves the design below `target` in some window (or, with
    /// local requirements, fails one). The design must reach `target`.
    fn breaking_losses(
        &self,
        losses: &Losses,
        range: std::ops::Range<usize>,
        target: usize,
    ) -> Vec<bool> {
        if !self.local.is_empty() {
            let mut without = losses.sel.clone();
            return losses.tests[range]
                .iter()
                .map(|&k| {
                    without[k] = false;
                    let keeps = self.diagnosable(&without, target);
                    without[k] = true;
                    !keeps
                })
                .collect();
        }
        let mut broken = vec![false; range.len()];
        for (design, removed) in &losses.windows {
            let found = kappa::violated_after_losses(design, target, &removed[range.clone()]);
            for (b, f) in broken.iter_mut().zip(found) {
                *b |= f;
            }
        }
        broken
    }

    /// The sets in window `w` of `without`, a selection less test `lost`,
    /// that its requirements rule out, with the design's graph: its
    /// violated sets among the executions `lost` tests (unless only local
    /// requirements hold), and a minimising set of each local requirement
    /// of the window left below `target`. Only these give rows every
    /// design meeting the requirements meets: a set violated elsewhere
    /// binds no design when the window need not be `target`-diagnosable.
    fn violated_required(
        &self,
        without: &[bool],
        lost: usize,
        w: usize,
        target: usize,
        max: usize,
    ) -> (DiagGraph, Vec<Vec<NodeId>>) {
        let design = self.windows[w].design_graph(without);
        let mut sets = if self.local_only {
            Vec::new()
        } else {
            // Only the executions `lost` tests can be in a violated set of
            // the smaller design (docs/theory.md §12).
            let heads = match self.heads.get(w).and_then(|h| h.get(lost)) {
                Some(h) => h.clone(),
                None => (0..design.node_count() as u32).collect(),
            };
            kappa::violated_sets_among(&design, target, max, heads)
        };
        for &(lw, v) in &self.local {
            if lw != w {
                continue;
            }
            if let Some((twice, set)) = crate::kappa::flow::local_minimum(&design, v) {
                if twice.div_ceil(2).saturating_sub(1) < target {
                    sets.push(set);
                }
            }
        }
        sets.sort();
        sets.dedup();
        (design, sets)
    }

    /// Whether selection `sel` is `target`-diagnosable in every window and
    /// meets the local requirements.
    fn diagnosable(&self, sel: &[bool], target: usize) -> bool {
        if self.local.is_empty() {
            return self
                .windows
                .iter()
                .all(|u| kappa::is_diagnosable(&u.design_graph(sel), target));
        }
        let graphs: Vec<DiagGraph> = self.windows.iter().map(|u| u.design_graph(sel)).collect();
        (self.local_only || graphs.iter().all(|g| kappa::is_diagnosable(g, target)))
            && self
                .local
                .iter()
                .all(|&(w, v)| local_kappa_of(&graphs[w], v) >= target)
    }

    /// The least kappa over the windows of selection `sel`, with the first
    /// window attaining it.
    fn least_kappa(&self, sel: &[bool]) -> Result<(usize, Kappa), PlanError> {
        self.least_of(self.windows.iter().map(|u| u.design_graph(sel)))
    }

    fn least_of(
        &self,
        graphs: impl Iterator<Item = DiagGraph>,
    ) -> Result<(usize, Kappa), PlanError> {
        let mut best: Option<(usize, Kappa)> = None;
        for (i, g) in graphs.enumerate() {
            let k = graph_kappa(&g)?;
            if best.as_ref().is_none_or(|(_, b)| k.kappa() < b.kappa()) {
                best = Some((i, k));
            }
        }
        best.ok_or_else(|| PlanError::Input(InputError::whole("planner", "no window to plan for")))
    }

    /// Whether the planner plans robust designs.
    pub(super) fn is_robust(&self) -> bool {
        self.robust
    }

    /// The windows the planner's designs must hold in.
    pub fn windows(&self) -> &[&'a UnrolledGraph] {
        &self.windows
    }

    /// [`Planner::reach`] as a yes or no.
    pub(super) fn reaches(
        &self,
        sel: &[bool],
        target: usize,
        run: &Run<'_>,
    ) -> Result<bool, OutOfTime> {
        Ok(matches!(self.reach(sel, target, run)?, Reach::Yes))
    }

    /// kappa of the design with every allowed test, with its certificate.
    pub fn max_kappa(&mut self) -> Result<Kappa, PlanError> {
        Ok(self.max_kappa_in()?.1)
    }

    /// [`Planner::max_kappa`] with the window it is attained in.
    fn max_kappa_in(&mut self) -> Result<(usize, Kappa), PlanError> {
        if let Some(x) = &self.full_kappa {
            return Ok(x.clone());
        }
        let x = self.least_of(self.full.iter().cloned())?;
        self.full_kappa = Some(x.clone());
        Ok(x)
    }

    pub(super) fn selection_cost(&self, sel: &[bool]) -> f64 {
        // An empty float sum is -0.0; adding 0.0 makes it print as 0.
        sel.iter()
            .enumerate()
            .filter(|(_, &on)| on)
            .map(|(k, _)| self.spec.tests()[k].cost())
            .sum::<f64>()
            + 0.0
    }

    fn ids(sel: &[bool]) -> Vec<TestId> {
        sel.iter()
            .enumerate()
            .filter(|(_, &on)| on)
            .map(|(k, _)| TestId(k as u32))
            .collect()
    }

    /// Cost of the tests every plan must keep.
    pub fn required_cost(&self) -> f64 {
        self.selection_cost(&self.fixed)
    }

    /// Greedy: from every allowed test, drop tests from the most expensive
    /// down while the design stays `target`-diagnosable. Every step keeps a
    /// design that reaches the target, so when the deadline strikes the
    /// design so far is returned.
    fn greedy(&self, target: usize, run: &Run<'_>) -> Vec<bool> {
        let mut sel = self.allowed.clone();
        let mut order: Vec<usize> = (0..sel.len())
            .filter(|&k| sel[k] && !self.fixed[k])
            .collect();
        order.sort_by(|&a, &b| {
            let (ca, cb) = (self.spec.tests()[a].cost(), self.spec.tests()[b].cost());
            cb.total_cmp(&ca).then(a.cmp(&b))
        });
        for k in order {
            sel[k] = false;
            if !matches!(self.reaches(&sel, target, run), Ok(true)) {
                sel[k] = true;
            }
            if run.out_of_time() {
                break;
            }
        }
        sel
    }

    fn design(&self, sel: &[bool]) -> Result<Design, PlanError> {
        let (window, kappa) = self.least_kappa(sel)?;
        let selected = Self::ids(sel);
        let required = selected
            .iter()
            .copied()
            .filter(|t| self.fixed[t.index()])
            .collect();
        Ok(Design {
            cost: self.selection_cost(sel),
            selected,
            required,
            kappa,
            window,
        })
    }

    /// The cheapest design reaching `target`.
    pub fn plan(&mut self, target: usize) -> Result<PlanOutcome, PlanError> {
        self.plan_observed(target, &crate::progress::no_progress)
    }

    /// [`Planner::plan`], reporting its progress (MILP rounds, and a robust
    /// planner's lost-test checks left) to `on_progress`.
    pub fn plan_observed(
        &mut self,
        target: usize,
        on_progress: ProgressFn<'_>,
    ) -> Result<PlanOutcome, PlanError> {
        let start = Instant::now();
        let run = Run {
            // The limit was validated finite and positive.
            deadline: std::time::Duration::try_from_secs_f64(self.settings.time_limit_s)
                .ok()
                .and_then(|d| start.checked_add(d)),
            progress: on_progress,
            bound: std::cell::Cell::new(f64::NEG_INFINITY),
        };
        let mut timing = PlanTiming::default();
        let tk = Instant::now();
        let too_few_nodes = !self.local_only
            && self
                .windows
                .iter()
                .any(|u| !kappa::enough_nodes(u.graph().node_count(), target));
        let reach = if too_few_nodes {
            Reach::No
        } else {
            match self.reach(&self.allowed.clone(), target, &run) {
                Ok(r) => r,
                Err(OutOfTime { checked }) => {
                    let (window, max_kappa) = self.max_kappa_in()?;
                    timing.kappa_s = tk.elapsed().as_secs_f64();
                    timing.total_s = start.elapsed().as_secs_f64();
                    return Ok(PlanOutcome {
                        target,
                        witness_window: window,
                        result: PlanResult::Undecided {
                            max_kappa,
                            checked,
                            total: self.allowed.iter().filter(|&&a| a).count(),
                        },
                        milp: None,
                        rounds: 0,
                        cuts: 0,
                        timing,
                        robust: self.robust,
                        milp_bound: None,
                    });
                }
            }
        };
        if !matches!(reach, Reach::Yes) {
            let (full_window, max_kappa) = self.max_kappa_in()?;
            let (lost, max_robust_kappa, lost_window) = match reach {
                Reach::NotAfterLosing(t) => self.explain_lost_test(t, &run)?,
                _ => (None, None, full_window),
            };
            timing.kappa_s = tk.elapsed().as_secs_f64();
            timing.total_s = start.elapsed().as_secs_f64();
            return Ok(PlanOutcome {
                target,
                witness_window: lost_window,
                result: PlanResult::Unreachable {
                    max_kappa,
                    lost,
                    max_robust_kappa,
                    too_few_nodes,
                },
                milp: None,
                rounds: 0,
                cuts: 0,
                timing,
                robust: self.robust,
                milp_bound: None,
            });
        }
        timing.kappa_s += tk.elapsed().as_secs_f64();
        let cuts_before = self.rows.cuts_for(target);
        let (ended, rounds, milp) = if target == 0 {
            // Every design is 0-diagnosable, so the required tests alone
            // are optimal: no solver is needed (and none can fail).
            (Ended::Proven(self.fixed.clone()), 0, None)
        } else {
            self.row_generation(target, None, &mut timing, &run)?
        };
        let tk = Instant::now();
        let ties_before = timing.ties_s;
        let mut ties = None;
        let chosen = match &ended {
            Ended::Proven(sel) => {
                let sel = self.prune_free_tests(sel.clone(), target, &run);
                let (sel, t) = self.settle_ties(sel, target, &mut timing, &run)?;
                ties = Some(t);
                sel
            }
            Ended::Unproven(sel) => {
                let sel = self.better_of(sel.clone(), target, &run);
                self.prune_free_tests(sel, target, &run)
            }
            // The main query is never infeasible (row_generation reports
            // that as an error); a fallback keeps this total.
            Ended::NoPoint | Ended::Failed(_) | Ended::Infeasible => self.greedy(target, &run),
        };
        let design = self.design(&chosen)?;
        // The tie queries counted their own MILP and kappa time.
        timing.kappa_s += tk.elapsed().as_secs_f64() - (timing.ties_s - ties_before);
        let tl = Instant::now();
        let lp_bound = self.lp_bound(target, design.cost());
        timing.lp_s = tl.elapsed().as_secs_f64();
        let witness_window = design.window;
        let result = match ended {
            Ended::Proven(_) => PlanResult::Optimal {
                design,
                lp_bound,
                ties: ties.unwrap_or_else(Ties::unique),
            },
            Ended::Unproven(_) | Ended::NoPoint => PlanResult::TimeLimit { design, lp_bound },
            Ended::Failed(error) => PlanResult::SolverFailed {
                design,
                error,
                lp_bound,
            },
            Ended::Infeasible => PlanResult::SolverFailed {
                design,
                error: SolverError::InfeasibleModel {
                    solver: self.settings.solver.as_str(),
                },
                lp_bound,
            },
        };
        timing.total_s = start.elapsed().as_secs_f64();
        Ok(PlanOutcome {
            target,
            witness_window,
            result,
            milp,
            rounds,
            cuts: self.rows.cuts_for(target) - cuts_before,
            timing,
            robust: self.robust,
            milp_bound: Some(run.bound.get()).filter(|b| b.is_finite()),
        })
    }

    /// The row-generation loop: solve, check the design with the flow
    /// engine, add the cuts of its violated sets, repeat. With a tie query,
    /// the MILP carries its rows, and having no answer is an answer.
    pub(super) fn row_generation(
        &mut self,
        target: usize,
        query: Option<&model::TieQuery>,
        timing: &mut PlanTiming,
        run: &Run<'_>,
    ) -> Result<(Ended, usize, Option<MilpStats>), PlanError> {
        let solver = self.settings.solver.as_str();
        let mut rounds = 0;
        let mut last: Option<MilpStats> = None;
        // Measured: the 40-module robust plan takes 0.47x the wall with
        // the LP rounds and the mending, the 100-module plain plan 1.17x
        // (its MILP rounds are few and cheap), so plain plans go without.
        let primed = query.is_none() && self.robust;
        // The cheapest verified design (an LP round's reading that met
        // every requirement, or a MILP point mended): the answer a time
        // limit falls back on.
        let mut verified: Option<Vec<bool>> = None;
        if primed {
            verified = self.lp_cuts(target, timing, run);
        }
        let fallback =
            |verified: Option<Vec<bool>>| verified.map_or(Ended::NoPoint, Ended::Unproven);
        loop {
            rounds += 1;
            (run.progress)(Progress {
                step: if query.is_some() {
                    TIES_STEP
                } else {
                    ROUND_STEP
                },
                done: rounds as u64,
                total: 0,
            });
            let remaining = run.remaining_s();
            if remaining <= 0.0 {
                return Ok((fallback(verified), rounds, last));
            }
            let tm = Instant::now();
            let out =
                self.backend
                    .milp(&self.rows, target, query, remaining, self.settings.verbose);
            timing.milp_s += tm.elapsed().as_secs_f64();
            if query.is_none() {
                let stats = match &out {
                    MilpOutcome::Optimal(_, stats) | MilpOutcome::TimeLimit(_, stats) => *stats,
                    _ => None,
                };
                if let Some(b) = stats.map(|s| s.best_bound).filter(|b| b.is_finite()) {
                    run.bound.set(run.bound.get().max(sound_lp_bound(b)));
                }
            }
            let (sel, proven) = match out {
                MilpOutcome::Optimal(sel, stats) => {
                    last = stats;
                    (sel, true)
                }
                MilpOutcome::TimeLimit(Some(sel), stats) => {
                    last = stats;
                    (sel, false)
                }
                MilpOutcome::TimeLimit(None, stats) => {
                    return Ok((fallback(verified), rounds, stats.or(last)))
                }
                MilpOutcome::Infeasible if query.is_some() => {
                    return Ok((Ended::Infeasible, rounds, last))
                }
                MilpOutcome::Infeasible => {
                    return Err(SolverError::InfeasibleModel { solver }.into())
                }
                // Keep going with a fallback design (it reaches the target)
                // so the user still gets an answer, marked as a failure.
                MilpOutcome::Failed(e) => return Ok((Ended::Failed(e), rounds, None)),
            };
            let tk = Instant::now();
            // The cuts of every window's violated sets; `None` when no
            // window has one.
            let mut violated = if self.local_only {
                None
            } else {
                self.plain_cut_list(&sel, target)
            };
            // Executions that must be settled in a given window: a
            // violated local set gives the same kind of cut.
            if violated.is_none() {
                let mut local: BTreeMap<usize, (DiagGraph, Vec<Vec<NodeId>>)> = BTreeMap::new();
                for &(w, v) in &self.local {
                    let entry = local
                        .entry(w)
                        .or_insert_with(|| (self.windows[w].design_graph(&sel), Vec::new()));
                    if let Some((twice, set)) = crate::kappa::flow::local_minimum(&entry.0, v) {
                        if twice.div_ceil(2).saturating_sub(1) < target {
                            entry.1.push(set);
                        }
                    }
                }
                let mut cuts = Vec::new();
                let mut any = false;
                for (w, (g, sets)) in &local {
                    for s in sets {
                        any = true;
                        cuts.extend(self.cut_for(*w, g, s));
                    }
                }
                violated = any.then_some(cuts);
            }
            let sets_empty = violated.is_none();
            let robust_added = if sets_empty && self.robust {
                match self.robust_cuts(&sel, target, run) {
                    Ok(added) => added,
                    Err(_) => {
                        timing.kappa_s += tk.elapsed().as_secs_f64();
                        return Ok((fallback(verified), rounds, last));
                    }
                }
            } else {
                0
            };
            if robust_added > 0 {
                if primed {
                    verified = self.mend(sel.clone(), verified, target, run);
                }
                timing.kappa_s += tk.elapsed().as_secs_f64();
                continue;
            }
            // Verified by recomputation: the design and every design one
            // test smaller reach the target.
            if sets_empty && self.robust {
                match self.reaches(&sel, target, run) {
                    Ok(true) => {}
                    Ok(false) => return Err(SolverError::NoNewCut.into()),
                    Err(_) => {
                        timing.kappa_s += tk.elapsed().as_secs_f64();
                        return Ok((fallback(verified), rounds, last));
                    }
                }
            }
            timing.kappa_s += tk.elapsed().as_secs_f64();
            if sets_empty {
                let ended = if proven {
                    Ended::Proven(sel)
                } else {
                    match verified {
                        Some(v) if self.selection_cost(&v) < self.selection_cost(&sel) => {
                            Ended::Unproven(v)
                        }
                        _ => Ended::Unproven(sel),
                    }
                };
                return Ok((ended, rounds, last));
            }
            let mut added = 0;
            for cut in violated.unwrap_or_default() {
                if self.rows.add_cut(cut, target) {
                    added += 1;
                }
            }
            if added == 0 {
                return Err(SolverError::NoNewCut.into());
            }
            if primed {
                let tk = Instant::now();
                verified = self.mend(sel.clone(), verified, target, run);
                timing.kappa_s += tk.elapsed().as_secs_f64();
            }
        }
    }

    /// A MILP point that missed the target, mended until it reaches it:
    /// each round adds tests until every row is met ([`Rows::mended`]),
    /// then checks the result and adds the rows of what it still misses.
    /// The rows found hold for every design reaching the target, but they
    /// go to a copy of the MILP's rows: measured, adding them to the MILP
    /// made the 100-module kappa-5 robust plans 1.05x-1.5x slower (its
    /// rounds find their own rows; these change HiGHS's root). The mended
    /// design, once it reaches the target, is verified like any design and
    /// is the answer a time limit falls back on. Returns the cheaper of it
    /// and `verified` (`verified` when mending stops first, or costs more).
    /// Without local requirements only.
    fn mend(
        &self,
        mut sel: Vec<bool>,
        verified: Option<Vec<bool>>,
        target: usize,
        run: &Run<'_>,
    ) -> Option<Vec<bool>> {
        if !self.local.is_empty() {
            return verified;
        }
        let mut rows = self.rows.clone();
        for _ in 0..MEND_ROUNDS {
            if run.out_of_time() {
                return verified;
            }
            let Some(mended) = rows.mended(sel, target) else {
                return verified;
            };
            sel = mended;
            if verified
                .as_ref()
                .is_some_and(|v| self.selection_cost(v) <= self.selection_cost(&sel))
            {
                return verified;
            }
            let found = match self.plain_cut_list(&sel, target) {
                Some(cuts) => cuts.into_iter().map(Found::Cut).collect(),
                None if self.robust => match self.robust_cut_list(&sel, target, run) {
                    Ok(c) => c,
                    Err(_) => return verified,
                },
                None => Vec::new(),
            };
            if found.is_empty() {
                return match self.reaches(&sel, target, run) {
                    Ok(true) => Some(sel),
                    _ => verified,
                };
            }
            let mut added = 0;
            for row in found {
                if rows.add_found(row, target) {
                    added += 1;
                }
            }
            if added == 0 {
                return verified;
            }
        }
        verified
    }

    /// Cuts found from LP relaxations before the first MILP: the tests at
    /// or above a threshold of the LP's optimum form a design, and each
    /// cut of that design's violated sets (or, once it reaches the target,
    /// of its lost tests) that the LP point violates is added; until a
    /// round adds none. Every cut holds for every design that reaches the
    /// target (docs/theory.md §12), so the optimum is unchanged; the
    /// rounds that reach it are fewer.
    /// A failing LP or the deadline ends the phase early (the MILP rounds
    /// then find the cuts themselves). Returns the cheapest reading that
    /// is a robust design, verified by recomputation, if any.
    fn lp_cuts(
        &mut self,
        target: usize,
        timing: &mut PlanTiming,
        run: &Run<'_>,
    ) -> Option<Vec<bool>> {
        if target == 0 || !self.local.is_empty() {
            return None;
        }
        // A reading with no violated set and no loss that breaks it is a
        // robust design already: verified, the cheapest is what a time
        // limit striking before the first MILP ends falls back on (the
        // greedy design otherwise keeps every allowed test).
        let mut verified: Option<Vec<bool>> = None;
        for _ in 0..LP_ROUNDS {
            if run.out_of_time() {
                return verified;
            }
            let tl = Instant::now();
            let x = self.backend.lp_point(&self.rows, target);
            timing.milp_s += tl.elapsed().as_secs_f64();
            let Ok(x) = x else { return verified };
            let tk = Instant::now();
            let mut added = 0;
            for theta in LP_THRESHOLDS {
                let sel: Vec<bool> = (0..x.len())
                    .map(|k| self.allowed[k] && (self.fixed[k] || x[k] >= theta - 1e-9))
                    .collect();
                let found = match self.plain_cut_list(&sel, target) {
                    Some(cuts) => cuts.into_iter().map(Found::Cut).collect(),
                    None if self.robust => match self.robust_cut_list(&sel, target, run) {
                        Ok(c) => c,
                        Err(_) => break,
                    },
                    None => Vec::new(),
                };
                let cheaper = || {
                    verified
                        .as_ref()
                        .is_none_or(|v| self.selection_cost(&sel) < self.selection_cost(v))
                };
                if found.is_empty() && self.robust && cheaper() {
                    if let Ok(true) = self.reaches(&sel, target, run) {
                        verified = Some(sel);
                    }
                    // Lower thresholds read supersets: none is cheaper.
                    break;
                }
                for row in found {
                    if self.rows.shortfall(&row, &x, target) > 1e-6
                        && self.rows.add_found(row, target)
                    {
                        added += 1;
                    }
                }
            }
            timing.kappa_s += tk.elapsed().as_secs_f64();
            if added == 0 {
                return verified;
            }
        }
        verified
    }

    /// The cuts of the violated sets of `sel` in every window (at most the
    /// settings' number per window), not yet added; `None` when no window
    /// has a violated set (`sel` reaches `target` in every window).
    fn plain_cut_list(&self, sel: &[bool], target: usize) -> Option<Vec<Vec<u32>>> {
        let mut cuts = Vec::new();
        let mut any = false;
        for (w, u) in self.windows.iter().enumerate() {
            let design = u.design_graph(sel);
            for s in violated_sets(&design, target, self.settings.max_cuts_per_round) {
                any = true;
                cuts.extend(self.cut_for(w, &design, &s));
            }
        }
        any.then_some(cuts)
    }

    /// The cuts of docs/theory.md §12 for a K-diagnosable selection: for
    /// each selected test `t` whose loss leaves a violated set `S`, every
    /// robust design selects two of the allowed tests with an edge into `S`
    /// from outside `S ∪ ∂S` (the boundary without `t`), `t` among them.
    /// Returns how many new cuts were added.
    fn robust_cuts(
        &mut self,
        sel: &[bool],
        target: usize,
        run: &Run<'_>,
    ) -> Result<usize, OutOfTime> {
        let mut added = 0;
        for row in self.robust_cut_list(sel, target, run)? {
            if self.rows.add_found(row, target) {
                added += 1;
            }
        }
        Ok(added)
    }

    /// The cuts of [`Planner::robust_cuts`] for `sel`, not yet added.
    fn robust_cut_list(
        &self,
        sel: &[bool],
        target: usize,
        run: &Run<'_>,
    ) -> Result<Vec<Found>, OutOfTime> {
        let mut cuts = Vec::new();
        let losses = self.losses(sel);
        let max = self.settings.max_cuts_per_round;
        let mut checked = 0;
        for chunk in losses.tests.chunks(LOSS_CHUNK) {
            if run.out_of_time() {
                return Err(OutOfTime { checked });
            }
            (run.progress)(Progress {
                step: LOST_TESTS_STEP,
                done: (losses.tests.len() - checked) as u64,
                total: 0,
            });
            let range = checked..checked + chunk.len();
            checked += chunk.len();
            if !self.local.is_empty() {
                let broken = self.breaking_losses(&losses, range, target);
                for (&t, _) in chunk.iter().zip(broken).filter(|(_, b)| *b) {
                    let mut without = sel.to_vec();
                    without[t] = false;
                    for w in 0..self.windows.len() {
                        let (design, sets) = self.violated_required(&without, t, w, target, max);
                        self.lost_test_rows(w, t, &sets, move || design, &mut cuts);
                    }
                }
                continue;
            }
            // The violated sets of each loss, searched on the design with
            // the loss's edges left out (docs/theory.md §12).
            for (w, (design, removed)) in losses.windows.iter().enumerate() {
                let found =
                    kappa::violated_sets_after_losses(design, target, &removed[range.clone()], max);
                for (&t, sets) in chunk.iter().zip(&found) {
                    let smaller = || {
                        let mut without = sel.to_vec();
                        without[t] = false;
                        self.windows[w].design_graph(&without)
                    };
                    self.lost_test_rows(w, t, sets, smaller, &mut cuts);
                }
            }
        }
        Ok(cuts)
    }

    /// The rows of the violated sets `sets` that losing test `t` leaves in
    /// window `w`, onto `rows`: a single execution's lost-test in-degree
    /// row, and for a larger set its cut, with `t` kept in it (a robust
    /// design selects two of its tests, docs/theory.md §12). `smaller`
    /// gives the design's graph without `t`, built only for a larger set.
    fn lost_test_rows(
        &self,
        w: usize,
        t: usize,
        sets: &[Vec<NodeId>],
        smaller: impl FnOnce() -> DiagGraph,
        rows: &mut Vec<Found>,
    ) {
        let mut smaller = Some(smaller);
        let mut design: Option<DiagGraph> = None;
        for s in sets {
            if let [v] = s[..] {
                // The execution's testers without `t` (§12) in place of
                // the set's cut: it too excludes this design, and holds
                // whatever boundary the loss leaves. Measured on the
                // 100-module kappa-5 robust plan: 0.77x the wall of
                // adding both.
                rows.push(Found::Lost(self.lost_testers(w, v, t)));
                continue;
            }
            if design.is_none() {
                design = smaller.take().map(|f| f());
            }
            if let Some(d) = &design {
                rows.extend(self.cut_for(w, d, s).map(Found::Cut));
            }
        }
    }

    /// The evidence that a robust target is unreachable although every
    /// allowed test together reaches it: losing allowed test `first`
    /// breaks it. Returns the most damaging loss (least kappa left, the
    /// first such test in id order) with its kappa, and the largest robust
    /// kappa (the least kappa left after any one loss), unless the deadline
    /// strikes first (then the loss found first, and `None`). The witness
    /// pair is checked against the graph without the test before it is
    /// returned.
    fn explain_lost_test(
        &self,
        first: usize,
        run: &Run<'_>,
    ) -> Result<(Option<LostTest>, Option<usize>, usize), PlanError> {
        let without = |k: usize| {
            let mut sel = self.allowed.clone();
            sel[k] = false;
            sel
        };
        let (w0, k0) = self.least_kappa(&without(first))?;
        let first_kappa = k0.kappa();
        let mut worst = (first, w0, k0);
        let mut complete = true;
        // Which losses leave less than the first one's kappa, searched in
        // place (docs/theory.md §12): the others cannot lower the worst,
        // which only falls from there, so only these are computed.
        let losses = self.losses(&self.allowed);
        let mut checked = 0;
        'chunks: for chunk in losses.tests.chunks(LOSS_CHUNK) {
            if run.out_of_time() {
                complete = false;
                break;
            }
            let range = checked..checked + chunk.len();
            checked += chunk.len();
            let below = self.breaking_losses(&losses, range, first_kappa);
            for (&k, _) in chunk.iter().zip(below).filter(|&(&k, b)| b && k != first) {
                if run.out_of_time() {
                    complete = false;
                    break 'chunks;
                }
                let sel = without(k);
                // Only a loss that leaves less than the worst so far matters.
                if self.diagnosable(&sel, worst.2.kappa()) {
                    continue;
                }
                let (wk, kk) = self.least_kappa(&sel)?;
                if kk.kappa() < worst.2.kappa() || (kk.kappa() == worst.2.kappa() && k < worst.0) {
                    worst = (k, wk, kk);
                }
            }
        }
        let (test, window, kk) = worst;
        let w = kk.witness();
        let graph = self.windows[window].design_graph(&without(test));
        crate::kappa::certificate::check_upper(&graph, kk.kappa(), w.f1(), w.f2()).map_err(
            |e| {
                PlanError::Input(InputError::whole(
                    "planner",
                    format!("BUG: the pair shown for losing a test does not hold: {e}"),
                ))
            },
        )?;
        let robust = complete.then_some(kk.kappa());
        Ok((
            Some(LostTest {
                test: TestId(test as u32),
                kappa: kk,
            }),
            robust,
            window,
        ))
    }

    /// A time-limited MILP point that reaches the target, or the greedy
    /// design when that is cheaper.
    fn better_of(&self, sel: Vec<bool>, target: usize, run: &Run<'_>) -> Vec<bool> {
        let greedy = self.greedy(target, run);
        if self.selection_cost(&greedy) < self.selection_cost(&sel) {
            greedy
        } else {
            sel
        }
    }

    /// The LP bound for `target`: the in-degree rows only (see the module
    /// documentation), never above the design's cost.
    fn lp_bound(&self, target: usize, cost: f64) -> LpBound {
        match self.backend.lp(&self.rows, target) {
            Ok(v) => LpBound::Bound(sound_lp_bound(v).min(cost)),
            Err(e) => LpBound::Failed(e),
        }
    }

    /// Drops selected zero-cost tests that the target does not need (the
    /// solver may switch them on for free), in id order. The cost, and so
    /// optimality, is unchanged; the design gets smaller.
    pub(super) fn prune_free_tests(
        &self,
        mut sel: Vec<bool>,
        target: usize,
        run: &Run<'_>,
    ) -> Vec<bool> {
        for k in 0..sel.len() {
            if sel[k] && !self.fixed[k] && self.spec.tests()[k].cost() == 0.0 {
                sel[k] = false;
                if !matches!(self.reaches(&sel, target, run), Ok(true)) {
                    sel[k] = true;
                }
            }
        }
        sel
    }

    /// The terms of the lost-test in-degree row of execution `v` in window
    /// `w` for test `t`: `v`'s testers, each as its allowed tests but `t`.
    fn lost_testers(&self, w: usize, v: NodeId, t: usize) -> Vec<Vec<u32>> {
        let mut sets = Self::testers_of(self.windows[w], v, &self.rows);
        for set in &mut sets {
            set.retain(|&k| k as usize != t);
        }
        sets.retain(|set| !set.is_empty());
        sets
    }

    /// The cut of a violated set `S` of `design`: the allowed tests with an
    /// edge from outside `S ∪ ∂S` into `S`.
    fn cut_for(&self, window: usize, design: &DiagGraph, s: &[NodeId]) -> Option<Vec<u32>> {
        let unrolled = self.windows[window];
        let g = unrolled.graph();
        let mut inside = vec![false; g.node_count()];
        for v in s {
            inside[v.index()] = true;
        }
        for v in witness::boundary(design, s) {
            inside[v.index()] = true;
        }
        let mut cut = Vec::new();
        for &w in s {
            for (&u, &e) in g.testers(w).iter().zip(g.in_edges(w)) {
                if inside[u as usize] {
                    continue;
                }
                cut.extend(
                    unrolled
                        .edge_tests(e as usize)
                        .iter()
                        .filter(|k| self.allowed[k.index()])
                        .map(|k| k.0),
                );
            }
        }
        (!cut.is_empty()).then_some(cut)
    }
    /// The LP relaxation behind the LP bound for `target`, solved by
    /// Clarabel instead of HiGHS and not rounded: an independent value to
    /// cross-check the bound against (the bound is at most this, up to
    /// Clarabel's accuracy).
    pub fn lp_relaxation_reference(&self, target: usize) -> Result<f64, String> {
        model::solve_lp_clarabel(&self.rows, target)
    }

    /// The settings in force.
    pub fn settings(&self) -> &PlanSettings {
        &self.settings
    }
}

/// How the row-generation loop ended.
pub(super) enum Ended {
    /// A proven-optimal, `K`-diagnosable selection.
    Proven(Vec<bool>),
    /// A `K`-diagnosable selection without an optimality proof.
    Unproven(Vec<bool>),
    /// The time limit struck before any usable selection.
    NoPoint,
    /// The MILP solver failed.
    Failed(SolverError),
    /// A tie query has no answer: no other design of the cost (or none
    /// before the given one in test order).
    Infeasible,
}

/// The robust in-degree rows of `u` (docs/theory.md §12): per execution,
/// each allowed test with the number of its edges into it. A robust
/// `K`-diagnosable design (`K >= 1`) gives every execution a tester, and
/// losing that tester's test leaves `K` testers at most the sum less one,
/// so the sum is at least `K + 1`.
fn robust_rows(u: &UnrolledGraph, allowed: &[bool]) -> Vec<Vec<(u32, u32)>> {
    let g = u.graph();
    let mut rows: Vec<Vec<(u32, u32)>> = vec![Vec::new(); g.node_count()];
    for (e, &(_, v)) in g.edges().iter().enumerate() {
        for t in u.edge_tests(e) {
            if !allowed[t.index()] {
                continue;
            }
            let row = &mut rows[v as usize];
            match row.iter_mut().find(|(k, _)| *k == t.0) {
                Some((_, m)) => *m += 1,
                None => row.push((t.0, 1)),
            }
        }
    }
    rows
}

/// kappa of a graph the planner built (same nodes as the unrolled graph,
/// which [`Planner::new`] checked is not empty).
fn graph_kappa(g: &DiagGraph) -> Result<Kappa, PlanError> {
    kappa::kappa(g).map_err(|e| PlanError::Input(InputError::whole("planner", e.to_string())))
}

/// `kappa_v` of `v` in `g` (0 when `v` is not a node of `g`).
fn local_kappa_of(g: &DiagGraph, v: NodeId) -> usize {
    crate::kappa::flow::local_minimum(g, v)
        .map_or(0, |(twice, _)| twice.div_ceil(2).saturating_sub(1))
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use crate::limits::Limits;
    use crate::plan::backend::Failing;
    use crate::plan::outcome::PlanStatus;
    use crate::plan::settings::PlanSettings;
    use crate::spec::Spec;
    use crate::unroll::unroll;

    fn av_stack() -> (Spec, crate::unroll::UnrolledGraph) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/av-stack.yaml");
        let spec = Spec::from_path(std::path::Path::new(path)).unwrap();
        let u = unroll(&spec, &Limits::default(), "av-stack.yaml").unwrap();
        (spec, u)
    }

    /// The av-stack plan for kappa 2 on a backend failing as asked.
    fn plan_failing(
        spec: &Spec,
        u: &crate::unroll::UnrolledGraph,
        milp: bool,
        lp: bool,
    ) -> crate::plan::outcome::PlanOutcome {
        crate::plan::planner::Planner::new(spec, u, &PlanSettings::new())
            .unwrap()
            .with_backend(Arc::new(Failing { milp, lp }))
            .plan(2)
            .unwrap()
    }

    #[test]
    fn a_failed_milp_keeps_a_verified_fallback_design_and_says_so() {
        let (spec, u) = av_stack();
        let o = plan_failing(&spec, &u, true, false);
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
    }

    /// A run with no deadline.
    fn unlimited_run() -> crate::plan::planner::Run<'static> {
        crate::plan::planner::Run {
            deadline: None,
            progress: &crate::progress::no_progress,
            bound: std::cell::Cell::new(f64::NEG_INFINITY),
        }
    }

    /// Asserts, one kappa per lost test, that `design` is `target`-
    /// diagnosable and stays so after losing any one of its tests.
    fn assert_robust_by_recomputation(
        u: &crate::unroll::UnrolledGraph,
        design: &[bool],
        target: usize,
    ) {
        let diag = |s: &[bool]| crate::kappa::is_diagnosable(&u.design_graph(s), target);
        assert!(diag(design));
        for k in (0..design.len()).filter(|&k| design[k]) {
            let mut lost = design.to_vec();
            lost[k] = false;
            assert!(diag(&lost), "losing test {k} breaks the design");
        }
    }

    /// Mending a robust point that meets no lost-test row yet gives a
    /// design that stays 2-diagnosable after losing any one of its tests
    /// (checked by recomputation, one kappa per lost test).
    #[test]
    fn a_mended_robust_point_is_a_verified_design() {
        let (spec, u) = av_stack();
        let settings = PlanSettings::new();
        let planner = crate::plan::planner::Planner::new(&spec, &u, &settings)
            .unwrap()
            .robust();
        let run = unlimited_run();
        let mended = planner
            .mend(planner.fixed.clone(), None, 2, &run)
            .expect("a verified design from the required tests");
        assert_robust_by_recomputation(&u, &mended, 2);
    }

    /// The LP rounds of a robust plan hand back a reading that is a robust
    /// design (the answer a time limit striking before the first MILP
    /// ends falls back on): robust by recomputation, and cheaper than
    /// every allowed test together, which the greedy fallback keeps when
    /// it has no time.
    #[test]
    fn the_lp_rounds_give_a_verified_robust_design() {
        let (spec, u) = av_stack();
        let settings = PlanSettings::new();
        let mut planner = crate::plan::planner::Planner::new(&spec, &u, &settings)
            .unwrap()
            .robust();
        let run = unlimited_run();
        let mut timing = crate::plan::outcome::PlanTiming::default();
        let design = planner
            .lp_cuts(2, &mut timing, &run)
            .expect("a robust reading of an LP point");
        assert_robust_by_recomputation(&u, &design, 2);
        let everything = planner.selection_cost(&planner.allowed.clone());
        assert!(planner.selection_cost(&design) < everything);
    }

    #[test]
    fn a_failed_lp_leaves_the_design_optimal_without_a_bound() {
        let (spec, u) = av_stack();
        let o = plan_failing(&spec, &u, false, true);
        let ok = crate::plan::planner::Planner::new(&spec, &u, &PlanSettings::new())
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
