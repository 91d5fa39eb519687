//! The evidence report's data: every number the report shows, computed
//! once from one loaded spec. Rendering lives in [`crate::report`].

use std::time::Instant;

use super::certify::{certificate_source, check_certificate, lower_for, two_sided};
use super::error::{AnalysisError, Progress, ProgressFn};
use super::load::LoadedSpec;
use super::planning::planner;
use super::sweep::{window_sweep, SweepPoint, SweepSettings};
use super::validate::{validate_design, Validation, ValidationSettings};
use crate::graph::DiagGraph;
use crate::kappa::certificate::{CertificateFile, LowerCertificate, WindowsCertificateFile};
use crate::kappa::{Kappa, Method, Witness};
use crate::plan::reference::cheapest_exhaustive_windows;
use crate::plan::{PlanOutcome, PlanSettings};
use crate::simulate::{simulate, Adversary, SimSettings};
use crate::spec::{Spec, TestId, Window};
use crate::unroll::windows::{Alignment, WindowSet};
use crate::unroll::UnrolledGraph;

/// What the report is built for.
#[derive(Clone, Debug, PartialEq)]
pub struct EvidenceSettings {
    /// Target kappa.
    pub target: usize,
    /// Planner settings.
    pub plan: PlanSettings,
    /// Validation policy (also the seed of the timing runs).
    pub validation: ValidationSettings,
}

/// What the report shows about the chosen design (its plan is
/// [`Evidence::plan`]).
#[derive(Clone, Debug)]
pub struct DesignEvidence {
    /// One flag per candidate test.
    pub selection: Vec<bool>,
    /// The design's graph in the window of its pair (its worst window;
    /// the start-up window for `Alignment::Start`).
    pub graph: DiagGraph,
    /// That window, over the windows: its offset and its unrolling (for
    /// the drawing).
    pub window: Option<(f64, UnrolledGraph)>,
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
    /// `kappa_M` in the design (the least over the windows).
    pub kappa: usize,
    /// The execution that limits it.
    pub node: String,
    /// The set `S` that limits that execution.
    pub witness: Vec<String>,
    /// The window where it is least (`None` for the start-up window
    /// alone).
    pub offset_s: Option<f64>,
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
                node: dg.name(m.node).to_string(),
                witness: witness.iter().map(|&v| dg.name(v).to_string()).collect(),
                offset_s: None,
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
    /// Which windows the report answers for.
    pub alignment: Alignment,
    /// kappa of the full candidate set (the least over the windows), with
    /// its certificate.
    pub full: Kappa,
    /// The graph `full`'s pair is named in: the full candidate set in its
    /// worst window (the start-up window for `Alignment::Start`).
    pub full_graph: DiagGraph,
    /// The offset of that window, over the windows.
    pub full_offset_s: Option<f64>,
    /// The lower half of the full candidate set's certificate in that
    /// window (checked).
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
    /// kappa against window length (full candidates and the design), over
    /// the same windows as every other figure where they are few enough.
    pub sweep: Vec<SweepPoint>,
    /// Seconds per step (reproducibility section only).
    pub timings: Vec<(String, f64)>,
    /// Every window's kappa of the candidates: the answer over the
    /// windows, or beside the start-up answer when cheap enough to compute
    /// (docs/theory.md §13).
    pub windows_full: Option<super::windows::SteadyState>,
    /// The design's kappa in every window (see `windows_full`).
    pub windows_design: Option<super::windows::SteadyState>,
    /// Over the windows: the certificate files covering every window
    /// (`persys-plan-certificate/2`), of the candidates and of the design.
    pub windows_certificates: Option<(WindowsCertificateFile, Option<WindowsCertificateFile>)>,
    /// Rates per hour, when the spec gives fault probabilities
    /// (docs/theory.md §14): of the candidates' windows, with the beyond
    /// figure for the design's kappa.
    pub risk: Option<super::risk::RiskRun>,
    /// The design's decision delays under the target (docs/theory.md §15),
    /// when it has a design and the monitor's phase is fixed (or there is
    /// no schedule).
    pub delays: Option<super::delays::DelaysRun>,
}

impl Evidence {
    /// The certificate files that go beside the report: the full candidate
    /// set's and, when the plan has one, the design's, both from the
    /// checked certificates this evidence holds.
    pub fn certificates(&self, loaded: &LoadedSpec) -> EvidenceCertificates {
        if let Some((full, design)) = &self.windows_certificates {
            return EvidenceCertificates {
                full: EvidenceCertificate::Windows(full.clone()),
                design: design.clone().map(EvidenceCertificate::Windows),
            };
        }
        let mut full = CertificateFile::new(loaded.graph(), self.full.witness(), &self.full_lower);
        full.source = Some(certificate_source(loaded, None));
        let spec = loaded.spec();
        let design = match (self.plan.design(), &self.design) {
            (Some(d), Some(de)) => {
                let mut file = CertificateFile::new(&de.graph, d.certified().witness(), &de.lower);
                file.source = Some(certificate_source(
                    loaded,
                    Some(super::certify::design_test_names(spec, d)),
                ));
                Some(EvidenceCertificate::One(file))
            }
            _ => None,
        };
        EvidenceCertificates {
            full: EvidenceCertificate::One(full),
            design,
        }
    }
}

/// One certificate file beside the report.
#[derive(Clone, Debug, serde::Serialize)]
#[serde(untagged)]
pub enum EvidenceCertificate {
    /// One window (`persys-plan-certificate/1`).
    One(CertificateFile),
    /// Every window of the answer (`persys-plan-certificate/2`).
    Windows(WindowsCertificateFile),
}

/// The certificate files of an [`Evidence`].
#[derive(Clone, Debug)]
pub struct EvidenceCertificates {
    /// The full candidate set's two-sided certificate.
    pub full: EvidenceCertificate,
    /// The design's, when the target was reachable.
    pub design: Option<EvidenceCertificate>,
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
fn exhaustive(
    spec: &Spec,
    windows: &[&UnrolledGraph],
    plan: &PlanSettings,
    target: usize,
) -> Option<f64> {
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
    cheapest_exhaustive_windows(spec, windows, target, &required, &excluded).map(|(c, _)| c)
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
    loaded: &LoadedSpec,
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

/// Builds the report's data for a loaded spec, over the windows of `set`
/// (every figure the least over them; `None`: the start-up window alone,
/// with every window's kappa beside it when cheap).
pub fn build_evidence(
    loaded: &LoadedSpec,
    settings: &EvidenceSettings,
    set: Option<&WindowSet>,
    progress: ProgressFn<'_>,
) -> Result<Evidence, AnalysisError> {
    let (spec, u) = loaded.spec_and_graph();
    let step = |s: &str| announce(progress, s);
    let mut timings: Vec<(String, f64)> = Vec::new();
    let timed = |timings: &mut Vec<(String, f64)>, name: &str, t: Instant| {
        timings.push((name.to_string(), t.elapsed().as_secs_f64()))
    };
    let alignment = set.map_or(Alignment::Start, |s| s.alignment);

    step("kappa of the full candidate set");
    let t = Instant::now();
    let windows_full = match set {
        Some(set) => Some(super::windows::steady_state(set, None)?),
        None => None,
    };
    let (full_graph, full_offset_s) = match (set, &windows_full) {
        (Some(set), Some(st)) => (
            set.windows[st.worst].unrolled.graph().clone(),
            Some(st.worst_window().offset_s),
        ),
        _ => (u.graph().clone(), None),
    };
    let (full, full_lower) = two_sided(&full_graph)?;
    timed(&mut timings, "kappa_full_s", t);

    step("planning");
    let t = Instant::now();
    let mut planner = match set {
        Some(set) => super::planning::window_planner(loaded, set, &settings.plan)?,
        None => planner(loaded, &settings.plan)?,
    };
    let plan = planner.plan(settings.target)?;
    timed(&mut timings, "plan_s", t);
    let selection = plan.design().map(|d| d.selection(spec.tests().len()));

    step("Pareto curve");
    let t = Instant::now();
    let pareto = planner.pareto(&crate::progress::no_progress)?;
    timed(&mut timings, "pareto_s", t);
    let robust_pareto = if spec.tests().len() <= ROBUST_PARETO_MAX_TESTS {
        step("robust Pareto curve");
        let t = Instant::now();
        let rows = planner.robust().pareto(&crate::progress::no_progress)?;
        timed(&mut timings, "robust_pareto_s", t);
        Some(rows)
    } else {
        None
    };

    step("window sweep");
    let t = Instant::now();
    let sweep = evidence_sweep(loaded, set, selection.as_deref(), progress)?;
    timed(&mut timings, "window_sweep_s", t);

    // The windows each design figure is computed in: every window of the
    // answer, or the start-up window.
    let windows: Vec<(Option<f64>, &UnrolledGraph)> = match set {
        Some(set) => set
            .windows
            .iter()
            .map(|w| (Some(w.offset_s), &w.unrolled))
            .collect(),
        None => vec![(None, u)],
    };
    let design = match (plan.design(), selection) {
        (Some(d), Some(selection)) => {
            let (de, validation_s) = design_evidence(
                loaded, settings, set, &windows, &plan, d, selection, &sweep, progress,
            )?;
            timings.push(("validation_s".into(), validation_s));
            Some(de)
        }
        _ => None,
    };

    let (windows_full, windows_design, windows_certificates) = steady_evidence(
        loaded,
        set,
        windows_full,
        design.as_ref(),
        &plan,
        progress,
        &mut timings,
    )?;
    let (risk, delays) = rates_and_delays(
        loaded,
        settings,
        alignment,
        &plan,
        design.as_ref(),
        progress,
        &mut timings,
    )?;
    Ok(Evidence {
        delays,
        risk,
        alignment,
        full,
        full_graph,
        full_offset_s,
        full_lower,
        plan,
        design,
        pareto,
        robust_pareto,
        sweep,
        timings,
        windows_full,
        windows_design,
        windows_certificates,
    })
}

/// The window-length sweep of the report (rated specs only): kappa of the
/// candidates and of the design per length, over the same windows.
fn evidence_sweep(
    loaded: &LoadedSpec,
    set: Option<&WindowSet>,
    selection: Option<&[bool]>,
    progress: ProgressFn<'_>,
) -> Result<Vec<SweepPoint>, AnalysisError> {
    let spec = loaded.spec();
    let max_windows = crate::unroll::windows::WindowSettings::DEFAULT_MAX_WINDOWS;
    let mut sweep = Vec::new();
    if spec.has_rated_modules() {
        let options = SweepSettings {
            method: Method::Flow,
            design: selection,
            stop_above_nodes: Some(SWEEP_MAX_NODES),
            windows: set.map(|s| crate::unroll::windows::WindowSettings {
                alignment: Some(s.alignment),
                max_windows,
            }),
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
    Ok(sweep)
}

/// Type of the steady-state part of the evidence: the candidates' and the
/// design's figures over every window, and the certificates of both.
type SteadyEvidence = (
    Option<super::windows::SteadyState>,
    Option<super::windows::SteadyState>,
    Option<(WindowsCertificateFile, Option<WindowsCertificateFile>)>,
);

/// The figures over every window of `set` with the jitter check and the
/// certificates of both; without `set`, every window's kappa beside the
/// start-up figures when cheap.
fn steady_evidence(
    loaded: &LoadedSpec,
    set: Option<&WindowSet>,
    windows_full: Option<super::windows::SteadyState>,
    design: Option<&DesignEvidence>,
    plan: &PlanOutcome,
    progress: ProgressFn<'_>,
    timings: &mut Vec<(String, f64)>,
) -> Result<SteadyEvidence, AnalysisError> {
    let max_windows = crate::unroll::windows::WindowSettings::DEFAULT_MAX_WINDOWS;
    let step = |s: &str| announce(progress, s);
    Ok(match set {
        Some(set) => {
            step("certificates over every window");
            let t = Instant::now();
            let again = crate::unroll::windows::WindowSettings {
                alignment: Some(set.alignment),
                max_windows,
            };
            let jitter = |st: &super::windows::SteadyState, sel: Option<&[bool]>| {
                super::windows::jitter_check(loaded, &again, set, st, sel)
            };
            let design_st = match design {
                Some(de) => {
                    let mut st = super::windows::steady_state(set, Some(&de.selection))?;
                    st.jitter = jitter(&st, Some(&de.selection));
                    Some(st)
                }
                None => None,
            };
            let windows_full = windows_full.map(|mut st| {
                st.jitter = jitter(&st, None);
                st
            });
            let full_cert = super::windows::windows_certificate(loaded, set, None)?;
            let design_cert = super::windows::design_windows_certificate(loaded, set, plan)?;
            timings.push(("certificates_s".into(), t.elapsed().as_secs_f64()));
            (windows_full, design_st, Some((full_cert, design_cert)))
        }
        None => (
            super::windows::every_window_beside(loaded, max_windows, None),
            design.and_then(|d| {
                super::windows::every_window_beside(loaded, max_windows, Some(&d.selection))
            }),
            None,
        ),
    })
}

/// The rates per hour (when the spec has fault probabilities) and the
/// decision delays of the design (unless the monitor's phase is free).
fn rates_and_delays(
    loaded: &LoadedSpec,
    settings: &EvidenceSettings,
    alignment: Alignment,
    plan: &PlanOutcome,
    design: Option<&DesignEvidence>,
    progress: ProgressFn<'_>,
    timings: &mut Vec<(String, f64)>,
) -> Result<
    (
        Option<super::risk::RiskRun>,
        Option<super::delays::DelaysRun>,
    ),
    AnalysisError,
> {
    let spec = loaded.spec();
    let max_windows = crate::unroll::windows::WindowSettings::DEFAULT_MAX_WINDOWS;
    let step = |s: &str| announce(progress, s);
    let risk = if spec.has_fault_probabilities() {
        step("rates per hour");
        let t = Instant::now();
        let job = super::risk::RiskJob {
            bound: plan.design().map(|d| d.kappa()),
            windows: crate::unroll::windows::WindowSettings {
                alignment: Some(alignment),
                max_windows,
            },
            target_rate: Some(super::risk::REFERENCE_RATE),
            seed: settings.validation.seed,
            selection: design.map(|d| d.selection.clone()),
            ..super::risk::RiskJob::default()
        };
        let r = super::risk::risk_job(loaded, &job)?;
        timings.push(("risk_s".into(), t.elapsed().as_secs_f64()));
        Some(r)
    } else {
        None
    };
    let phase_free =
        spec.monitor().is_some_and(|m| m.phase_s().is_none()) && alignment == Alignment::Monitor;
    let delays = match (design, phase_free) {
        (Some(de), false) => {
            step("decision delays");
            let t = Instant::now();
            let d = super::delays::delays_job(
                loaded,
                &super::delays::DelaysJob {
                    bound: Some(settings.target),
                    windows: crate::unroll::windows::WindowSettings {
                        alignment: Some(alignment),
                        max_windows,
                    },
                    selection: Some(de.selection.clone()),
                },
            )?;
            timings.push(("delays_s".into(), t.elapsed().as_secs_f64()));
            Some(d)
        }
        _ => None,
    };
    Ok((risk, delays))
}

/// The design's evidence in the window its witness is named in: its
/// certificate checked, the separating tests, identification times, the
/// validation (with its time in seconds), the exhaustive cross-check, weak
/// spots and lost tests over `windows`.
#[allow(clippy::too_many_arguments)]
fn design_evidence(
    loaded: &LoadedSpec,
    settings: &EvidenceSettings,
    set: Option<&WindowSet>,
    windows: &[(Option<f64>, &UnrolledGraph)],
    plan: &PlanOutcome,
    d: &crate::plan::Design,
    selection: Vec<bool>,
    sweep: &[SweepPoint],
    progress: ProgressFn<'_>,
) -> Result<(DesignEvidence, f64), AnalysisError> {
    let spec = loaded.spec();
    let step = |s: &str| announce(progress, s);
    let at = set.map_or(0, |_| plan.witness_window());
    let (offset, du) = windows[at];
    let graph = du.design_graph(&selection);
    check_certificate(&graph, d.certified())?;
    let separating = separating(du, d.certified().witness(), &selection);
    let identification_time = identification_times(
        spec,
        loaded,
        &selection,
        sweep,
        d.kappa().max(1),
        settings.validation.seed,
    )?;
    step("validation on synthetic syndromes");
    let t = Instant::now();
    let validation = match set {
        Some(set) => super::windows::validate_in_windows(
            loaded,
            Some(set),
            plan,
            settings.validation,
            progress,
        )?
        .ok_or_else(|| AnalysisError::Internal("a design without a validation".into()))?,
        None => validate_design(&graph, d.certified(), settings.validation, progress)?,
    };
    let validation_s = t.elapsed().as_secs_f64();
    let lower = lower_for(&graph, d.certified())?;
    let graphs: Vec<&UnrolledGraph> = windows.iter().map(|w| w.1).collect();
    let exhaustive_cost = exhaustive(spec, &graphs, &settings.plan, settings.target);
    let weak_spots = weak_spots_over(spec, windows, &selection);
    let chosen: Vec<usize> = d.selected().iter().map(|t| t.index()).collect();
    let mut without = vec![usize::MAX; chosen.len()];
    for (_, wu) in windows {
        for (m, k) in without
            .iter_mut()
            .zip(super::review::kappa_without_each(wu, &selection, &chosen))
        {
            *m = (*m).min(k);
        }
    }
    let lost_tests = d.selected().iter().copied().zip(without).collect();
    Ok((
        DesignEvidence {
            selection,
            graph,
            window: set.and(offset).map(|o| (o, du.clone())),
            separating,
            validation,
            identification_time,
            lower,
            exhaustive_cost,
            weak_spots,
            lost_tests,
        },
        validation_s,
    ))
}

/// Tells `progress` that the report's step `s` starts (a step of unknown
/// length).
fn announce(progress: ProgressFn<'_>, s: &str) {
    progress(Progress {
        step: s,
        done: 0,
        total: 0,
    })
}

/// The weak spots of a design over `windows`: per module, the least local
/// kappa over the windows, in the first window where it occurs.
fn weak_spots_over(
    spec: &Spec,
    windows: &[(Option<f64>, &UnrolledGraph)],
    sel: &[bool],
) -> Vec<WeakSpot> {
    let mut best: Vec<WeakSpot> = Vec::new();
    for &(offset, wu) in windows {
        let dg = wu.design_graph(sel);
        for mut spot in weak_spots(spec, wu, &dg, sel) {
            spot.offset_s = offset;
            match best.iter_mut().find(|b| b.module == spot.module) {
                Some(b) if spot.kappa < b.kappa => *b = spot,
                Some(_) => {}
                None => best.push(spot),
            }
        }
    }
    let order = |name: &str| spec.modules().iter().position(|m| m.name() == name);
    best.sort_by_key(|b| (b.kappa, order(&b.module)));
    best
}
