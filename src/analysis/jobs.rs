//! The jobs every front end runs: one settings struct in, one typed result
//! out. The command line and the Python package only map their arguments
//! onto these settings, call one job and render its result, so the
//! workflow (which windows, validation, certificates, the self-checks) is
//! written once, here.

use super::error::{AnalysisError, ProgressFn};
use super::evidence::EvidenceCertificate;
use super::load::{Loaded, LoadedSpec};
use super::review::Criticality;
use super::validate::{Validation, ValidationSettings};
use super::windows::SteadyState;
use crate::error::InputError;
use crate::plan::{BudgetOutcome, PlanOutcome, PlanSettings};
use crate::unroll::windows::{Alignment, WindowSet, WindowSettings};
use crate::unroll::UnrolledGraph;

/// What the main job is asked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlanGoal {
    /// The cheapest design reaching this kappa.
    Target(usize),
    /// The largest kappa reachable within this cost, with its cheapest
    /// design.
    Budget(f64),
    /// The cheapest design for the smallest kappa whose rate per hour of
    /// evaluated windows with more faults than kappa is at most this
    /// (docs/theory.md §14).
    Rate(f64),
}

/// The kappa a target rate chose (docs/theory.md §14).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateChoice {
    /// The target rate per hour.
    pub target: f64,
    /// The smallest kappa meeting it.
    pub kappa: usize,
    /// R(kappa), at most the target.
    pub rate: f64,
    /// R(kappa - 1), above the target (`None` for kappa 0).
    pub rate_below: Option<f64>,
}

/// The main job's settings; [`PlanJob::new`] gives the defaults every
/// front end shares.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanJob {
    /// The question.
    pub goal: PlanGoal,
    /// Ask for a design that stays at the target after losing any one of
    /// its tests.
    pub robust: bool,
    /// Planner settings (solver, time limit, tests excluded or required).
    pub plan: PlanSettings,
    /// Which windows the design must hold in.
    pub windows: WindowSettings,
    /// Validation on synthetic syndromes (`None`: skipped).
    pub validation: Option<ValidationSettings>,
    /// Compute the design's certificate (every window of the answer).
    pub certificate: bool,
    /// Write the design as a spec.
    pub export_design: bool,
    /// What losing one of the design's tests or outcomes does to its kappa.
    pub critical: bool,
    /// The design's decision delays under its target (docs/theory.md §15).
    pub delays: bool,
    /// Plan for identification delays within every module's FTTI, under
    /// [`super::delays::DEADLINE_POLICY`].
    pub max_delay: bool,
}

impl PlanJob {
    /// The defaults: every window (the monitor's with a `monitor:` block),
    /// validation with [`ValidationSettings::default`], nothing else extra.
    pub fn new(goal: PlanGoal, plan: PlanSettings) -> PlanJob {
        PlanJob {
            goal,
            robust: false,
            plan,
            windows: WindowSettings::default(),
            validation: Some(ValidationSettings::default()),
            certificate: false,
            export_design: false,
            critical: false,
            delays: false,
            max_delay: false,
        }
    }
}

/// The main job's result.
#[derive(Clone, Debug)]
pub struct PlanRun {
    /// Which windows the answer covers.
    pub alignment: Alignment,
    /// Those windows (`None` for the start-up window alone).
    pub windows: Option<WindowSet>,
    /// The plan (`None`: over budget, the required tests alone cost more).
    pub outcome: Option<PlanOutcome>,
    /// With [`PlanGoal::Budget`]: the budget's answer and the budget.
    pub budget: Option<(BudgetOutcome, f64)>,
    /// The cost of the required tests alone.
    pub required_cost: f64,
    /// The design's validation, when asked and the plan has a design.
    pub validation: Option<Validation>,
    /// The design's kappa in every window (the candidates' without a
    /// design): the answer over the windows, beside it for the start-up
    /// window when cheap.
    pub steady: Option<SteadyState>,
    /// The design's certificate, when asked and the plan has a design.
    pub certificate: Option<EvidenceCertificate>,
    /// The design as a spec, when asked and the plan has a design.
    pub design_yaml: Option<String>,
    /// The design's critical tests and outcomes, when asked.
    pub critical: Option<Criticality>,
    /// With [`PlanGoal::Rate`]: the kappa the rate chose, and why.
    pub rate: Option<RateChoice>,
    /// The design's decision delays, when asked (or when a module has an
    /// FTTI).
    pub delays: Option<super::delays::DelaysRun>,
}

impl PlanRun {
    /// Every module with an FTTI meets it (true without delays).
    pub fn meets_ftti(&self) -> bool {
        self.delays.as_ref().is_none_or(|d| d.passes())
    }
}

impl PlanRun {
    /// The unrolled graph the plan's witness pair is named in (its window's
    /// over windows, the start-up window's otherwise).
    pub fn witness_graph<'a>(&'a self, loaded: &'a LoadedSpec) -> &'a UnrolledGraph {
        let window = self.outcome.as_ref().map_or(0, |o| o.witness_window());
        match &self.windows {
            Some(set) => set
                .windows
                .get(window)
                .map_or(loaded.unrolled(), |w| &w.unrolled),
            None => loaded.unrolled(),
        }
    }

    /// The job's self-check, for the front end to report after the
    /// results: a validation that misidentified a syndrome with at most
    /// kappa faults is a bug in persys-plan.
    pub fn self_check(&self) -> Result<(), AnalysisError> {
        match &self.validation {
            Some(v) if !v.passed() => Err(AnalysisError::Internal(format!(
                "BUG: the design misidentified {} syndrome(s) with at most kappa = {} faults (seed {}); please report this with the spec",
                v.misidentified(),
                v.design_kappa,
                v.policy.seed
            ))),
            _ => Ok(()),
        }
    }
}

/// The main job: plans for `job.goal` over the windows of `job.windows`,
/// then validates, certifies, exports and reviews the design as asked.
pub fn plan_job(
    loaded: &LoadedSpec,
    job: &PlanJob,
    progress: ProgressFn<'_>,
) -> Result<PlanRun, AnalysisError> {
    let spec = loaded.spec();
    if let PlanGoal::Budget(b) = job.goal {
        if !(b.is_finite() && b >= 0.0) {
            return Err(InputError::whole(
                "budget",
                format!("the budget must be a non-negative number, not {b}"),
            )
            .with_hint("give the largest total test cost you accept")
            .into());
        }
    }
    let alignment = job.windows.resolve(Some(spec))?;
    let mut rate = None;
    let mut job = job.clone();
    if let PlanGoal::Rate(r) = job.goal {
        let Some((kappa, at, below)) = super::risk::kappa_for_rate(loaded, &job.windows, r)? else {
            return Err(InputError::whole(
                "target rate",
                format!("no kappa up to the windows' sizes has a rate of at most {r:e} per hour"),
            )
            .with_hint("`persys-plan risk SPEC` gives the rate of every bound")
            .into());
        };
        rate = Some(RateChoice {
            target: r,
            kappa,
            rate: at,
            rate_below: below,
        });
        job.goal = PlanGoal::Target(kappa);
    }
    let job = &job;
    let set = super::windows::answer_windows(loaded, &job.windows)?;
    let (outcome, budget, required_cost) = plan_goal(loaded, job, set.as_ref(), progress)?;
    let mut run = PlanRun {
        alignment,
        windows: None,
        outcome: None,
        budget,
        required_cost,
        validation: None,
        steady: None,
        certificate: None,
        design_yaml: None,
        critical: None,
        rate,
        delays: None,
    };
    let Some(outcome) = outcome else {
        run.windows = set;
        return Ok(run);
    };
    if job.certificate {
        run.certificate = match &set {
            Some(set) => super::windows::design_windows_certificate(loaded, set, &outcome)?
                .map(EvidenceCertificate::Windows),
            None => {
                super::certify::design_certificate(loaded, &outcome)?.map(EvidenceCertificate::One)
            }
        };
    }
    if let (true, Some(d)) = (job.export_design, outcome.design()) {
        run.design_yaml = Some(super::planning::export_design(loaded, d, &job.plan));
    }
    if let Some(policy) = job.validation {
        run.validation =
            super::windows::validate_in_windows(loaded, set.as_ref(), &outcome, policy, progress)?;
    }
    run.steady =
        super::windows::design_windows(loaded, set.as_ref(), &outcome, job.windows.max_windows)?;
    if let (true, Some(d)) = (job.critical, outcome.design()) {
        run.critical = Some(super::review::design_criticality_in(
            loaded,
            d,
            &job.plan,
            set.is_some().then_some(&job.windows),
        )?);
    }
    let wants_delays = job.delays || spec.modules().iter().any(|m| m.ftti_s().is_some());
    if let (true, Some(d)) = (wants_delays, outcome.design()) {
        let monitor_free = spec.monitor().is_some_and(|m| m.phase_s().is_none())
            && alignment == Alignment::Monitor;
        if !monitor_free {
            run.delays = Some(super::delays::delays_job(
                loaded,
                &super::delays::DelaysJob {
                    bound: Some(outcome.target()),
                    windows: job.windows,
                    selection: Some(d.selection(spec.tests().len())),
                },
            )?);
        }
    }
    run.outcome = Some(outcome);
    run.windows = set;
    Ok(run)
}

/// The planning's result: the outcome (`None` over budget), the budget's
/// answer and budget, the required tests' cost.
type Planned = (Option<PlanOutcome>, Option<(BudgetOutcome, f64)>, f64);

/// The planning itself: the outcome for the goal (`None` over budget), the
/// budget's answer, and the required tests' cost.
fn plan_goal(
    loaded: &LoadedSpec,
    job: &PlanJob,
    set: Option<&WindowSet>,
    progress: ProgressFn<'_>,
) -> Result<Planned, AnalysisError> {
    let mut planner = match set {
        Some(set) => super::planning::window_planner(loaded, set, &job.plan)?,
        None => super::planning::planner(loaded, &job.plan)?,
    };
    if job.robust {
        planner = planner.robust();
    }
    if job.max_delay {
        planner = with_deadlines(loaded, planner, set, job)?;
    }
    let required_cost = planner.required_cost();
    let (outcome, budget) = match job.goal {
        PlanGoal::Budget(b) => {
            let answer = planner.best_within_budget(b, progress)?;
            (answer.plan().cloned(), Some((answer, b)))
        }
        PlanGoal::Rate(_) => {
            return Err(AnalysisError::Internal(
                "a target rate is turned into a target kappa before planning".into(),
            ))
        }
        PlanGoal::Target(k) => {
            let plan = planner.plan_observed(k, progress)?;
            (Some(plan), None)
        }
    };
    Ok((outcome, budget, required_cost))
}

/// `planner` with the local requirements of the deadline policy, refused
/// when no design can meet them.
fn with_deadlines<'a>(
    loaded: &'a LoadedSpec,
    planner: crate::plan::Planner<'a>,
    set: Option<&'a WindowSet>,
    job: &PlanJob,
) -> Result<crate::plan::Planner<'a>, AnalysisError> {
    let (spec, start) = loaded.spec_and_graph();
    if spec.modules().iter().all(|m| m.ftti_s().is_none()) {
        return Err(
            InputError::whole("max_delay", "no module has `ftti_s`, so no delay to meet")
                .with_hint(
                    "give the modules' fault-tolerant time intervals as `ftti_s` (docs/spec.md)",
                )
                .into(),
        );
    }
    let windows: Vec<(f64, &UnrolledGraph)> = match set {
        Some(set) => set
            .windows
            .iter()
            .map(|w| (w.offset_s, &w.unrolled))
            .collect(),
        None => vec![(0.0, start)],
    };
    let w = crate::unroll::window_seconds(spec).unwrap_or(0.0);
    let h = set.and_then(|s| s.hyperperiod_s);
    let reqs = super::delays::deadline_requirements(spec, &windows, w, h)?;
    let target = match job.goal {
        PlanGoal::Target(k) => k,
        _ => {
            return Err(
                InputError::whole("max_delay", "a delay budget needs a target kappa")
                    .with_hint("use `max_delay` with `target_kappa` K")
                    .into(),
            )
        }
    };
    let planner = planner.only_local_requirements(reqs);
    if let Some(&(wi, v)) = planner.unmet_local_requirements(target).first() {
        let name = windows[wi].1.graph().name(v).to_string();
        return Err(InputError::whole(
            "max_delay",
            format!(
                "{name} cannot be decided by its deadline: even with every allowed test its own kappa in the last window ending by then (offset {} s) is below {target}",
                windows[wi].0
            ),
        )
        .with_hint("a longer FTTI, a lower target kappa, or more candidate tests that check it after it runs")
        .into());
    }
    Ok(planner)
}

/// The Pareto curve's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct ParetoJob {
    /// Robust designs (K-diagnosable after losing any one test).
    pub robust: bool,
    /// Planner settings.
    pub plan: PlanSettings,
    /// Which windows every design must hold in.
    pub windows: WindowSettings,
}

/// The Pareto curve.
#[derive(Clone, Debug)]
pub struct ParetoRun {
    /// The cheapest design for every kappa from 0 to the largest reachable.
    pub rows: Vec<PlanOutcome>,
    /// `R(K)` for each row's target, when the spec has fault probabilities
    /// (docs/theory.md §14).
    pub rates: Option<Vec<f64>>,
}

/// The cheapest design for every kappa from 0 to the largest reachable,
/// over the windows of `job.windows`, with each target's rate per hour
/// when the spec has fault probabilities.
pub fn pareto_job(
    loaded: &LoadedSpec,
    job: &ParetoJob,
    progress: ProgressFn<'_>,
) -> Result<ParetoRun, AnalysisError> {
    let set = super::windows::answer_windows(loaded, &job.windows)?;
    let mut planner = match &set {
        Some(set) => super::planning::window_planner(loaded, set, &job.plan)?,
        None => super::planning::planner(loaded, &job.plan)?,
    };
    if job.robust {
        planner = planner.robust();
    }
    let rows = planner.pareto(progress)?;
    drop(planner);
    let kmax = rows.len().saturating_sub(1);
    let rates = super::risk::rates_per_bound(loaded, &job.windows, kmax)?;
    Ok(ParetoRun { rows, rates })
}

/// The `kappa` job's settings; `Default` is what every front end does
/// without options.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct KappaJob {
    /// The engine.
    pub method: crate::kappa::Method,
    /// Which windows the answer covers.
    pub windows: WindowSettings,
    /// Every execution's and module's own kappa.
    pub local: bool,
    /// The tests and outcomes whose loss lowers kappa.
    pub critical: bool,
    /// The two-sided certificate file (with `local` and the start-up
    /// window, every node's local certificate as well).
    pub certificate: bool,
}

/// The `kappa` job's result.
#[derive(Clone, Debug)]
pub struct KappaRun {
    /// Which windows the answer covers.
    pub alignment: Alignment,
    /// The graph the answer's pair is named in: the worst window's over
    /// windows, the start-up window's (or the edge list) otherwise.
    pub graph: crate::graph::DiagGraph,
    /// The answer (its witness checked).
    pub answer: crate::kappa::KappaAnswer,
    /// Every window's kappa: the answer over windows, beside it for the
    /// start-up window when cheap.
    pub steady: Option<SteadyState>,
    /// Local figures and the graph their names come from (over windows, a
    /// graph of every window's executions).
    pub local: Option<(crate::graph::DiagGraph, super::review::LocalReport)>,
    /// Critical tests and outcomes.
    pub critical: Option<Criticality>,
    /// The certificate file, when asked.
    pub certificate: Option<EvidenceCertificate>,
    /// Seconds computing kappa (windows and witness included).
    pub kappa_s: f64,
}

/// kappa of a loaded input over the windows of `job.windows`, with what
/// `job` asks beside it.
pub fn kappa_job(loaded: &Loaded, job: &KappaJob) -> Result<KappaRun, AnalysisError> {
    let t = std::time::Instant::now();
    let alignment = job.windows.resolve(loaded.spec())?;
    let set = super::windows::answer_windows(loaded, &job.windows)?;
    let (graph, steady) =
        super::windows::kappa_windows(loaded, set.as_ref(), job.windows.max_windows)?;
    let answer = super::sweep::answer(&graph, job.method)?;
    if let Some(w) = answer.witness() {
        // A pair is reported only after it has been checked.
        if !w.verify(&graph) {
            return Err(AnalysisError::Internal(
                "the witness pair does not verify; please report this with the input".into(),
            ));
        }
    }
    let kappa_s = t.elapsed().as_secs_f64();
    let certificate = match (job.certificate, &set) {
        (false, _) => None,
        (true, Some(set)) => Some(EvidenceCertificate::Windows(
            super::windows::windows_certificate(loaded, set, None)?,
        )),
        (true, None) => Some(EvidenceCertificate::One(super::certify::input_certificate(
            loaded, job.local,
        )?)),
    };
    let local = match (job.local, &set, loaded.spec()) {
        (false, ..) => None,
        (true, Some(set), Some(spec)) => {
            Some(super::review::local_diagnosability_windows(spec, set)?)
        }
        (true, ..) => Some((graph.clone(), super::review::local_diagnosability(loaded))),
    };
    let critical = if job.critical {
        Some(super::review::criticality_in(loaded, set.as_ref())?)
    } else {
        None
    };
    Ok(KappaRun {
        alignment,
        graph,
        answer,
        steady,
        local,
        critical,
        certificate,
        kappa_s,
    })
}
