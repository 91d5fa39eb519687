//! The evidence report's data: every number the report shows, computed
//! once from one loaded spec. Rendering lives in [`crate::report`].

use std::time::Instant;

use super::certify::{certified_kappa, check_certificate};
use super::error::{AnalysisError, Progress, ProgressFn};
use super::load::Loaded;
use super::planning::planner;
use super::sweep::{window_sweep, SweepOptions, SweepPoint};
use super::validate::{validate_design, Validation, ValidationPolicy};
use crate::error::InputError;
use crate::graph::DiagGraph;
use crate::identify::IdentifySettings;
use crate::kappa::{Kappa, Method, Witness};
use crate::plan::{PlanOutcome, PlanSettings};
use crate::simulate::{simulate, Adversary, SimSettings};
use crate::spec::{Spec, TestId, Window};
use crate::unroll::UnrolledGraph;

/// What the report is built for.
#[derive(Clone, Debug, PartialEq)]
pub struct EvidenceSettings {
    /// Target kappa.
    pub target: usize,
    /// Planner settings.
    pub plan: PlanSettings,
    /// Validation policy (also the seed of the timing runs).
    pub validation: ValidationPolicy,
}

/// The chosen design's graph and what separates its certificate pair.
#[derive(Clone, Debug)]
pub struct DesignEvidence {
    /// One flag per candidate test.
    pub selection: Vec<bool>,
    /// The design's unrolled graph.
    pub graph: DiagGraph,
    /// Candidate tests outside the design that would separate its pair.
    pub separating: Vec<TestId>,
}

/// Identification time at one window length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimePoint {
    /// Window length in steps.
    pub steps: u64,
    /// Nodes of the design graph.
    pub nodes: usize,
    /// Faults per syndrome.
    pub faults: usize,
    /// Median microseconds per identification.
    pub median_us: f64,
}

/// Everything the evidence report shows.
#[derive(Clone, Debug)]
pub struct Evidence {
    /// kappa of the full candidate set, with its certificate.
    pub full: Kappa,
    /// The planning outcome for the target.
    pub plan: PlanOutcome,
    /// The design's graph, when the target was reached.
    pub design: Option<DesignEvidence>,
    /// The cheapest design for every reachable kappa.
    pub pareto: Vec<PlanOutcome>,
    /// kappa against window length (full candidates and the design).
    pub sweep: Vec<SweepPoint>,
    /// The design's validation on synthetic syndromes.
    pub validation: Option<Validation>,
    /// Identification time against graph size.
    pub identification_time: Vec<TimePoint>,
    /// Seconds per step (reproducibility section only).
    pub timings: Vec<(String, f64)>,
}

/// Candidate tests (allowed, not excluded by `skip`) with an edge from
/// outside `F1 ∪ F2` into `F1 Δ F2`: any of them would tell the pair apart.
fn separating(u: &UnrolledGraph, w: &Witness, skip: &[bool]) -> Vec<TestId> {
    let g = u.graph();
    let n = g.node_count();
    let (mut in1, mut in2) = (vec![false; n], vec![false; n]);
    for v in w.f1() {
        in1[v.index()] = true;
    }
    for v in w.f2() {
        in2[v.index()] = true;
    }
    let mut tests: Vec<TestId> = Vec::new();
    for (e, &(a, b)) in g.edges().iter().enumerate() {
        let (a, b) = (a as usize, b as usize);
        if !in1[a] && !in2[a] && in1[b] != in2[b] {
            tests.extend(u.edge_tests(e).iter().copied().filter(|t| !skip[t.index()]));
        }
    }
    tests.sort_unstable();
    tests.dedup();
    tests
}

/// Window lengths the report sweeps: a few beyond the spec's own.
fn sweep_range(spec: &Spec) -> (u64, u64) {
    let base = match spec.window() {
        Window::Steps(n) => n,
        Window::Seconds(_) => 1,
    };
    (1, (base + 4).clamp(6, 12))
}

/// Largest window the report sweeps (and times identification on).
const SWEEP_MAX_NODES: usize = 50_000;

/// Median identification time at `faults` faults on each swept window.
fn identification_times(
    spec: &Spec,
    loaded: &Loaded,
    sel: &[bool],
    sweep: &[SweepPoint],
    faults: usize,
    seed: u64,
) -> Result<Vec<TimePoint>, AnalysisError> {
    let mut out = Vec::new();
    for p in sweep {
        let s = spec.with_window(Window::Steps(p.steps))?;
        let u = crate::unroll::unroll(&s, &loaded.limits(), loaded.source().origin())?;
        let dg = u.design_graph(sel);
        if dg.node_count() <= faults {
            continue;
        }
        let settings = SimSettings {
            min_faults: faults,
            max_faults: faults,
            trials: 200,
            seed,
            adversary: Adversary::Random,
            bound: faults,
            identify: IdentifySettings::default(),
        };
        let r = simulate(&dg, &settings, None, &|_| {})?;
        if let Some(tm) = r.timing.first() {
            out.push(TimePoint {
                steps: p.steps,
                nodes: dg.node_count(),
                faults,
                median_us: tm.median_us,
            });
        }
    }
    Ok(out)
}

/// Builds the report's data for a loaded spec.
pub fn build_evidence(
    loaded: &Loaded,
    settings: &EvidenceSettings,
    progress: ProgressFn<'_>,
) -> Result<Evidence, AnalysisError> {
    let (spec, u) = loaded.spec_and_graph().ok_or_else(|| {
        InputError::whole(loaded.source().origin(), "the evidence report needs a spec")
    })?;
    let step = |s: &str| {
        progress(Progress {
            step: s,
            done: 0,
            total: 0,
        })
    };
    let mut timings: Vec<(String, f64)> = Vec::new();
    let mut timed =
        |name: &str, t: Instant| timings.push((name.to_string(), t.elapsed().as_secs_f64()));

    step("kappa of the full candidate set");
    let t = Instant::now();
    let full = certified_kappa(u.graph())?;
    timed("kappa_full_s", t);

    step("planning");
    let t = Instant::now();
    let mut planner = planner(loaded, &settings.plan)?;
    let plan = planner.plan(settings.target)?;
    timed("plan_s", t);
    let design = match plan.design() {
        Some(d) => {
            let selection = d.selection(spec.tests().len());
            let graph = u.design_graph(&selection);
            check_certificate(&graph, d.kappa())?;
            let separating = separating(u, d.kappa().witness(), &selection);
            Some(DesignEvidence {
                selection,
                graph,
                separating,
            })
        }
        None => None,
    };

    step("Pareto curve");
    let t = Instant::now();
    let pareto = planner.pareto(&|_, _| {})?;
    timed("pareto_s", t);

    step("window sweep");
    let t = Instant::now();
    let mut sweep = Vec::new();
    let mut identification_time = Vec::new();
    if spec.has_rated_modules() {
        let options = SweepOptions {
            method: Method::Flow,
            design: design.as_ref().map(|d| d.selection.as_slice()),
            stop_above_nodes: Some(SWEEP_MAX_NODES),
        };
        sweep = window_sweep(
            spec,
            loaded.source().origin(),
            &loaded.limits(),
            sweep_range(spec),
            &options,
            progress,
        )?;
        if let (Some(d), Some(pd)) = (plan.design(), &design) {
            identification_time = identification_times(
                spec,
                loaded,
                &pd.selection,
                &sweep,
                d.kappa().kappa().max(1),
                settings.validation.seed,
            )?;
        }
    }
    timed("window_sweep_s", t);

    step("validation on synthetic syndromes");
    let t = Instant::now();
    let validation = match (plan.design(), &design) {
        (Some(d), Some(pd)) => Some(validate_design(
            &pd.graph,
            d.kappa(),
            settings.validation,
            progress,
        )?),
        _ => None,
    };
    timed("validation_s", t);

    Ok(Evidence {
        full,
        plan,
        design,
        pareto,
        sweep,
        validation,
        identification_time,
        timings,
    })
}
