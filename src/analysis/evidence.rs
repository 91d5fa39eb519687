//! The evidence report's data: every number the report shows, computed
//! once from one loaded spec. Rendering lives in [`crate::report`].

use std::time::Instant;

use super::certify::{certificate_source, check_certificate, lower_for, two_sided};
use super::error::{AnalysisError, Progress, ProgressFn};
use super::load::Loaded;
use super::planning::planner;
use super::sweep::{window_sweep, SweepOptions, SweepPoint};
use super::validate::{validate_design, Validation, ValidationPolicy};
use crate::error::InputError;
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::certificate::{CertificateFile, LowerCertificate};
use crate::kappa::{Kappa, Method, Witness};
use crate::plan::reference::cheapest_exhaustive;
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

/// What the report shows about the chosen design (its plan is
/// [`Evidence::plan`]).
#[derive(Clone, Debug)]
pub struct DesignEvidence {
    /// One flag per candidate test.
    pub selection: Vec<bool>,
    /// The design's unrolled graph.
    pub graph: DiagGraph,
    /// Candidate tests outside the design that would separate its pair.
    pub separating: Vec<TestId>,
    /// The design's validation on synthetic syndromes.
    pub validation: Validation,
    /// Identification time against graph size.
    pub identification_time: Vec<TimePoint>,
    /// The lower half of the design's certificate (checked).
    pub lower: LowerCertificate,
    /// The exhaustive cross-check: the minimum cost over every subset of
    /// the free candidate tests, when there are at most
    /// [`EXHAUSTIVE_CROSS_CHECK_MAX_FREE`] of them.
    pub exhaustive_cost: Option<f64>,
    /// Local diagnosability of every module in the design, weakest first.
    pub weak_spots: Vec<WeakSpot>,
    /// kappa of the design without each of its tests, in selection order.
    pub lost_tests: Vec<(TestId, usize)>,
}

/// A module's local diagnosability in a design (docs/theory.md §11), with
/// the candidate tests that would raise it.
#[derive(Clone, Debug, PartialEq)]
pub struct WeakSpot {
    /// Module name.
    pub module: String,
    /// `kappa_M` in the design.
    pub kappa: usize,
    /// The execution that limits it.
    pub node: NodeId,
    /// The set `S` that limits that execution.
    pub witness: Vec<NodeId>,
    /// Candidate tests outside the design with an edge into `S` from a node
    /// outside `S` and its testers: each would add a tester to `S`.
    pub lifting: Vec<TestId>,
}

/// The weak spots of design graph `dg` (selection `sel` of `u`).
fn weak_spots(spec: &Spec, u: &UnrolledGraph, dg: &DiagGraph, sel: &[bool]) -> Vec<WeakSpot> {
    let local = crate::kappa::local::local_kappas(dg);
    let g = u.graph();
    super::review::module_minima(spec, u, &local)
        .into_iter()
        .map(|m| {
            let witness = m.witness;
            let mut inside = vec![false; g.node_count()];
            for v in &witness {
                inside[v.index()] = true;
            }
            for v in crate::kappa::witness::boundary(dg, &witness) {
                inside[v.index()] = true;
            }
            let mut lifting: Vec<TestId> = Vec::new();
            for &w in &witness {
                for (&x, &e) in g.testers(w).iter().zip(g.in_edges(w)) {
                    if inside[x as usize] {
                        continue;
                    }
                    lifting.extend(u.edge_tests(e as usize).iter().filter(|t| !sel[t.index()]));
                }
            }
            lifting.sort_unstable();
            lifting.dedup();
            WeakSpot {
                module: m.module,
                kappa: m.kappa,
                node: m.node,
                witness,
                lifting,
            }
        })
        .collect()
}

/// Most allowed candidate tests for which the report computes the robust
/// Pareto curve (each round checks the design without each of its tests).
pub const ROBUST_PARETO_MAX_TESTS: usize = 100;

/// Most free candidate tests for which the report cross-checks the
/// planner's optimum by trying every subset (2^12 kappa computations).
pub const EXHAUSTIVE_CROSS_CHECK_MAX_FREE: usize = 12;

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
    /// The lower half of the full candidate set's certificate (checked).
    pub full_lower: LowerCertificate,
    /// The planning outcome for the target.
    pub plan: PlanOutcome,
    /// The design's evidence: present exactly when the plan has a design
    /// (every status but `unreachable`).
    pub design: Option<DesignEvidence>,
    /// The cheapest design for every reachable kappa.
    pub pareto: Vec<PlanOutcome>,
    /// The cheapest robust design (K-diagnosable after losing any one of
    /// its tests) for every kappa, when the spec has at most
    /// [`ROBUST_PARETO_MAX_TESTS`] allowed candidate tests.
    pub robust_pareto: Option<Vec<PlanOutcome>>,
    /// kappa against window length (full candidates and the design).
    pub sweep: Vec<SweepPoint>,
    /// Seconds per step (reproducibility section only).
    pub timings: Vec<(String, f64)>,
    /// The report answers for the start-up window: every window's kappa of
    /// the candidates and of the design beside it (docs/theory.md §13),
    /// when cheap enough to compute.
    pub windows_full: Option<super::windows::SteadyState>,
    /// The design's kappa in every window (see `windows_full`).
    pub windows_design: Option<super::windows::SteadyState>,
}

impl Evidence {
    /// The certificate files that go beside the report: the full candidate
    /// set's and, when the plan has one, the design's, both from the
    /// checked certificates this evidence holds.
    pub fn certificates(&self, loaded: &Loaded) -> EvidenceCertificates {
        let mut full = CertificateFile::new(loaded.graph(), self.full.witness(), &self.full_lower);
        full.source = Some(certificate_source(loaded, None));
        let design = match (self.plan.design(), &self.design, loaded.spec()) {
            (Some(d), Some(de), Some(spec)) => {
                let mut file = CertificateFile::new(&de.graph, d.kappa().witness(), &de.lower);
                file.source = Some(certificate_source(
                    loaded,
                    Some(super::certify::design_test_names(spec, d)),
                ));
                Some(file)
            }
            _ => None,
        };
        EvidenceCertificates { full, design }
    }
}

/// The certificate files of an [`Evidence`].
#[derive(Clone, Debug)]
pub struct EvidenceCertificates {
    /// The full candidate set's two-sided certificate.
    pub full: CertificateFile,
    /// The design's, when the target was reachable.
    pub design: Option<CertificateFile>,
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

/// The cheapest design by trying every subset of the free tests, when
/// there are few enough.
fn exhaustive(spec: &Spec, u: &UnrolledGraph, plan: &PlanSettings, target: usize) -> Option<f64> {
    let t = spec.tests().len();
    let mut required: Vec<bool> = spec.tests().iter().map(|x| x.required()).collect();
    let mut excluded = vec![false; t];
    for &r in plan.required_tests() {
        required[r.index()] = true;
    }
    for &e in plan.excluded_tests() {
        excluded[e.index()] = true;
    }
    let free = (0..t).filter(|&k| !required[k] && !excluded[k]).count();
    if free > EXHAUSTIVE_CROSS_CHECK_MAX_FREE {
        return None;
    }
    cheapest_exhaustive(spec, u, target, &required, &excluded).map(|(c, _)| c)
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
        let settings = SimSettings::sampled((faults, faults), 200, seed, Adversary::Random, faults);
        let r = simulate(&dg, &settings, &|_| {});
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
    let (full, full_lower) = two_sided(u.graph())?;
    timed("kappa_full_s", t);

    step("planning");
    let t = Instant::now();
    let mut planner = planner(loaded, &settings.plan)?;
    let plan = planner.plan(settings.target)?;
    timed("plan_s", t);
    let selection = plan.design().map(|d| d.selection(spec.tests().len()));

    step("Pareto curve");
    let t = Instant::now();
    let pareto = planner.pareto(&|_, _| {})?;
    timed("pareto_s", t);
    let robust_pareto = if spec.tests().len() <= ROBUST_PARETO_MAX_TESTS {
        step("robust Pareto curve");
        let t = Instant::now();
        let rows = planner.robust().pareto(&|_, _| {})?;
        timed("robust_pareto_s", t);
        Some(rows)
    } else {
        None
    };

    step("window sweep");
    let t = Instant::now();
    let mut sweep = Vec::new();
    if spec.has_rated_modules() {
        let options = SweepOptions {
            method: Method::Flow,
            design: selection.as_deref(),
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
    }
    timed("window_sweep_s", t);

    let design = match (plan.design(), selection) {
        (Some(d), Some(selection)) => {
            let graph = u.design_graph(&selection);
            check_certificate(&graph, d.kappa())?;
            let separating = separating(u, d.kappa().witness(), &selection);
            let identification_time = identification_times(
                spec,
                loaded,
                &selection,
                &sweep,
                d.kappa().kappa().max(1),
                settings.validation.seed,
            )?;
            step("validation on synthetic syndromes");
            let t = Instant::now();
            let validation = validate_design(&graph, d.kappa(), settings.validation, progress)?;
            timed("validation_s", t);
            let lower = lower_for(&graph, d.kappa())?;
            let exhaustive_cost = exhaustive(spec, u, &settings.plan, settings.target);
            let weak_spots = weak_spots(spec, u, &graph, &selection);
            let chosen: Vec<usize> = d.selected().iter().map(|t| t.index()).collect();
            let lost_tests = d
                .selected()
                .iter()
                .copied()
                .zip(super::review::kappa_without_each(u, &selection, &chosen))
                .collect();
            Some(DesignEvidence {
                selection,
                graph,
                separating,
                validation,
                identification_time,
                lower,
                exhaustive_cost,
                weak_spots,
                lost_tests,
            })
        }
        _ => None,
    };

    let max_windows = crate::unroll::windows::WindowSettings::DEFAULT_MAX_WINDOWS;
    let windows_full = super::windows::every_window_beside(loaded, max_windows, None);
    let windows_design = design
        .as_ref()
        .and_then(|d| super::windows::every_window_beside(loaded, max_windows, Some(&d.selection)));
    Ok(Evidence {
        full,
        full_lower,
        plan,
        design,
        pareto,
        robust_pareto,
        sweep,
        timings,
        windows_full,
        windows_design,
    })
}
