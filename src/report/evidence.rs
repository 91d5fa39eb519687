//! The evidence report: one artefact a reviewer who never ran the tool can
//! read (`report.html`, `report.md`, `report.json`, plots, DOT).
//!
//! [`evidence_json`] turns the finished [`Evidence`] of
//! [`crate::analysis::build_evidence`] into `report.json`'s document; the
//! Markdown and HTML renderings ([`super::document`]), the charts and the
//! DOT drawing all render that document or the evidence, computing
//! nothing. Everything that varies between identical runs (timings, the
//! command line, the spec's path) sits in the `reproducibility` section
//! only.

use std::fmt::Write as _;

use schemars::JsonSchema;
use serde::Serialize;

use super::format::{fmt_num, names, round6};
use super::json::{
    ids, selected_json, system_json, validation_json, SelectedTestJson, SystemJson, ValidationJson,
};
use crate::analysis::{Evidence, LoadedSpec};
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::Witness;
use crate::plan::{PlanSettings, PlanStatus};
use crate::spec::{Spec, TestId};
use crate::unroll::windows::Alignment;

/// The solvers and their versions, as locked in Cargo.lock (a test checks
/// this string against the lock file).
pub const SOLVER_VERSIONS: &str =
    "HiGHS 1.16 via highs-sys 1.16.0 and good_lp 1.15.3; Clarabel 0.11.1";

/// Seconds spent in one step.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct StepTime {
    /// The step.
    pub step: String,
    /// Seconds.
    pub seconds: f64,
}

/// A certificate in names and words.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct CertificateJson {
    /// kappa of the graph it certifies.
    pub kappa: usize,
    /// First fault set.
    pub f1: Vec<String>,
    /// Second fault set.
    pub f2: Vec<String>,
    /// Tests (not in the graph) that would separate the pair if added.
    pub separating_tests: Vec<String>,
    /// The explanation in words.
    pub explanation: String,
}

/// The chosen design.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct DesignJson {
    /// `optimal`, `unreachable`, `time_limit` or `solver_error`.
    pub status: PlanStatus,
    /// Target kappa.
    pub target_kappa: usize,
    /// Total cost.
    pub cost: Option<f64>,
    /// LP lower bound.
    pub lp_bound: Option<f64>,
    /// The largest proven lower bound: `lp_bound` and the best bound of
    /// each of the plan's MILP rounds, rounded down, at most `cost`.
    pub cost_lower_bound: Option<f64>,
    /// What HiGHS reported about the last MILP: status, objective, best
    /// bound, gap, nodes (`null` when no MILP ran).
    pub milp: Option<super::json::MilpJson>,
    /// For an optimal design: the other designs of its cost, and whether
    /// this one is proven the first in test order (`null` otherwise).
    pub ties: Option<super::json::TiesJson>,
    /// kappa of the design.
    pub kappa: Option<usize>,
    /// The selected tests (with their `required` flags).
    pub selected_tests: Vec<SelectedTestJson>,
    /// Solve rounds.
    pub rounds: usize,
    /// Cuts.
    pub cuts: usize,
    /// The design's certificate (why its kappa is not higher).
    pub certificate: Option<CertificateJson>,
    /// Local diagnosability of each module in the design, weakest first,
    /// with the candidate tests that would raise it.
    pub weak_spots: Vec<WeakSpotJson>,
    /// kappa of the design without each of its tests.
    pub lost_tests: Vec<LostTestJson>,
}

/// A design test and the design's kappa without it.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct LostTestJson {
    /// Test name.
    pub name: String,
    /// kappa of the design without it.
    pub kappa_without: usize,
}

/// A module's local diagnosability in the design.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct WeakSpotJson {
    /// Module name.
    pub module: String,
    /// `kappa_M`: with at most this many faulty executions, every execution
    /// of the module is diagnosed right.
    pub kappa: usize,
    /// The execution that limits it.
    pub limited_at: String,
    /// The set of executions that limits it.
    pub witness: Vec<String>,
    /// The window where it is least, over the windows (`null`: the
    /// start-up window alone).
    pub window_offset_s: Option<f64>,
    /// Candidate tests outside the design that would add a tester to that
    /// set.
    pub lifting_tests: Vec<String>,
}

/// A Pareto row.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct ParetoPoint {
    /// Target kappa.
    pub kappa: usize,
    /// Minimum cost.
    pub cost: f64,
    /// LP bound.
    pub lp_bound: f64,
    /// Number of tests.
    pub tests: usize,
}

/// kappa at one window length.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct WindowPoint {
    /// Window length in steps.
    pub steps: u64,
    /// Nodes.
    pub nodes: usize,
    /// kappa with every candidate.
    pub kappa_full: usize,
    /// kappa of the chosen design's tests.
    pub kappa_design: Option<usize>,
}

/// Identification time at one graph size.
#[derive(Serialize, Clone, Debug, JsonSchema)]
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

/// Everything that differs between identical runs.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct Reproducibility {
    /// persys-plan version.
    pub tool_version: String,
    /// SHA-256 of the spec file.
    pub spec_sha256: String,
    /// The spec's path as given.
    pub spec_path: String,
    /// The command line.
    pub command_line: Vec<String>,
    /// The seed of every random process.
    pub seed: u64,
    /// MILP solver used.
    pub solver: String,
    /// Solver versions.
    pub solver_versions: String,
    /// The git commit the tool was built from.
    pub git_commit: String,
    /// The compiler that built the tool.
    pub rustc: String,
    /// The platform (architecture and operating system).
    pub platform: String,
    /// Seconds per step.
    pub timings: Vec<StepTime>,
    /// Identification time against graph size.
    pub identification_time: Vec<TimePoint>,
}

/// The report's data (`report.json`).
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct EvidenceJson {
    /// Format identifier.
    pub schema: &'static str,
    /// Description.
    pub description: Option<String>,
    /// The system as `persys-plan check --json` describes it (name, window,
    /// modules, candidate tests, nodes, edges).
    #[serde(flatten)]
    pub system: SystemJson,
    /// Certificate of the full candidate set.
    pub full: CertificateJson,
    /// The chosen design.
    pub design: DesignJson,
    /// Minimum cost against kappa.
    pub pareto: Vec<ParetoPoint>,
    /// The same for robust designs (K-diagnosable after losing any one of
    /// their tests); `null` above the report's test limit for it.
    pub robust_pareto: Option<Vec<ParetoPoint>>,
    /// kappa against window length (each the least over the windows of
    /// `windows.alignment`).
    pub window_sweep: Vec<WindowPoint>,
    /// The windows every figure covers, with kappa in each: of the
    /// candidates and of the design.
    pub windows: ReportWindowsJson,
    /// Rates per hour of windows with more faulty nodes than each bound,
    /// when the spec gives fault probabilities (the `risk` document, with
    /// the 1e-8 per hour reference as its target and the design's kappa
    /// as the bound beyond which it counts wrong diagnoses).
    pub rates: Option<super::risk::RiskJson>,
    /// The design's decision delays under the target kappa (the `delays`
    /// document), when computed.
    pub delays: Option<super::delays::DelaysJson>,
    /// Synthetic-syndrome validation (the main job's policy).
    pub validation: Option<ValidationJson>,
    /// Each headline number with how it is established.
    pub claims: Vec<ClaimJson>,
    /// What every claim assumes.
    pub assumptions: Vec<String>,
    /// What the tool does not claim, and known failure modes.
    pub limitations: Vec<String>,
    /// The spec as analysed (its bytes as text), for traceability.
    pub spec_text: String,
    /// Reproducibility.
    pub reproducibility: Reproducibility,
}

/// The windows of the report.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct ReportWindowsJson {
    /// Which windows the report's figures hold for.
    pub alignment: crate::unroll::windows::Alignment,
    /// The assumption in words.
    pub assumption: String,
    /// Every window's kappa of the full candidate set (`null` when not
    /// computed).
    pub full: Option<super::json::WindowsJson>,
    /// Every window's kappa of the design.
    pub design: Option<super::json::WindowsJson>,
}

/// One claim of the report and its evidence.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct ClaimJson {
    /// What is claimed.
    pub claim: String,
    /// How it is established.
    pub established_by: String,
    /// The checks run on it, each with its verdict.
    pub checks: Vec<String>,
    /// A file beside the report a reviewer can check independently.
    pub evidence_file: Option<String>,
}

/// The assumptions every claim rests on.
pub const ASSUMPTIONS: &[&str] = &[
    "PMC semantics: a fault-free tester reports the truth about the execution it tests; a faulty tester may report anything, including the truth.",
    "Tests are complete: a test run by a fault-free tester detects every fault of the tested execution (a test that can miss a fault is not modelled).",
    "A symmetric comparison fails whenever exactly one side is faulty and is reliable whenever either side is fault-free, so it counts as two one-way tests.",
    "Fault granularity: each module execution is faulty or not on its own (intermittent faults); kappa counts faulty executions in the window.",
    "Unrolling: a rated module runs at phase + k / rate for every k in the window [0, W); a test instance sits on each execution of the tested module and pairs with the tester's latest execution at or before it (or `lag` executions earlier), times compared with a tolerance of 1e-9 s.",
    "Window edges: instances whose tester execution would fall before the window are dropped, so the first executions are tested less; kappa is computed for the window as unrolled.",
    "Costs are the spec's numbers, added up; their unit is whatever the spec's authors chose (the tool only compares sums).",
];

/// What the tool does not claim, and known failure modes.
pub const LIMITATIONS: &[&str] = &[
    "kappa is a worst-case guarantee for at most kappa faulty executions in the window; beyond it a monitor that keeps T = kappa may be ambiguous or, with adversarial faults, wrong, while one whose bound T covers the true fault count is never wrong, only ambiguous (the validation's beyond-kappa rows measure both views on synthetic syndromes; they do not bound them).",
    "The model is only as good as the spec: a missing dependency between modules, a test that is not complete, or a rate that differs at run time invalidates the numbers. Mitigation: review the spec's test list against the architecture; the report embeds the spec text and its SHA-256.",
    "Optimality is proven with respect to the MILP solver's answer: row generation stops only when the chosen design is checked K-diagnosable by the kappa engine, and the MILP optimum is a lower bound because every row is necessary; a solver bug could still make the claimed optimum too high (never an infeasible design). Mitigation: the exhaustive cross-check for small candidate sets, and the LP bound (recomputed from the dual values by weak duality, so it holds whatever the solver's accuracy); HiGHS's own status, best bound and gap are quoted as it reports them, not recomputed.",
    "kappa rests on the flow engine, but is certified on both sides: the certificate files can be checked without persys-plan (tools/check_certificate.py), so kappa does not depend on trusting the engine.",
    "Timings in the reproducibility block depend on the machine; every other number is reproducible from the spec, the command line and the seed.",
];

/// The assumption about windows every figure rests on, in words.
pub fn window_assumption(ev: &Evidence) -> String {
    let k = ev.plan.target();
    let count = |st: Option<&crate::analysis::SteadyState>| st.map_or(0, |s| s.per_window.len());
    let n = count(ev.windows_full.as_ref());
    match ev.alignment {
        Alignment::Start => format!(
            "At most {k} faulty executions in the start-up window [0, W), where every module starts at its phase; no running monitor evaluates that window again."
        ),
        Alignment::Every => format!(
            "At most {k} faulty executions in any window [s, s + W) the monitor evaluates, whenever it evaluates: every figure is the least over the {n} distinct windows of one hyperperiod, so it holds for a monitor evaluating at any instant, however its evaluation instants jitter; the modules themselves run at the spec's phases and rates (see the Windows section for what shifting the phases gives)."
        ),
        Alignment::Monitor => {
            let m = ev.windows_full.as_ref().and_then(|s| s.monitor);
            match m {
                Some(m) if m.phase_s.is_some() => format!(
                    "At most {k} faulty executions in any window [t - W, t) the monitor evaluates, at t = {} + j / {} s: every figure is the least over those {n} windows, and holds only while the monitor keeps that schedule exactly (see the Windows section for what jitter would give).",
                    fmt_num(m.phase_s.unwrap_or(0.0)),
                    fmt_num(m.rate_hz)
                ),
                _ => format!(
                    "At most {k} faulty executions in any window the monitor evaluates: the monitor's phase is not fixed, so every figure is the least over the {n} distinct windows of one hyperperiod."
                ),
            }
        }
    }
}

/// What every claim assumes, for this report's windows.
fn assumptions(ev: &Evidence) -> Vec<String> {
    ASSUMPTIONS
        .iter()
        .map(|s| s.to_string())
        .chain(std::iter::once(format!(
            "Windows: {}",
            window_assumption(ev)
        )))
        .collect()
}

/// The first limitation: which windows the figures hold for, and what the
/// others give.
fn windows_limitation(ev: &Evidence) -> String {
    let fmt = |st: &crate::analysis::SteadyState| {
        format!(
            "kappa {} in the worst of its {} windows (offset {} s; {} in the start-up window)",
            st.kappa(),
            st.per_window.len(),
            fmt_num(st.worst_window().offset_s),
            st.start_kappa()
        )
    };
    if ev.alignment != Alignment::Start {
        let mut s = "Every figure in this report is the least over the windows the monitor evaluates (see the Windows section); the start-up window [0, W), where every module starts at its phase at the same instant, can give a higher kappa, which no running monitor can rely on.".to_string();
        if let (Some(f), Some(d)) = (&ev.windows_full, &ev.windows_design) {
            s += &format!(
                " The candidates have {} and the design has {}.",
                fmt(f),
                fmt(d)
            );
        }
        let shaky = ev
            .windows_design
            .as_ref()
            .or(ev.windows_full.as_ref())
            .and_then(|st| st.jitter.as_ref());
        if let Some(j) = shaky {
            s += &format!(
                " That kappa rests on executions of different modules running at exactly the same instant: a phase shift of at most {} s gives {} (see the Windows section).",
                fmt_num(j.shift_s),
                j.kappa
            );
        }
        return s;
    }
    let start = "Every figure in this report is for the start-up window [0, W), where every module starts at its phase at the same instant; a monitor that has been running evaluates later windows [s, s + W), whose first executions have lost the testers that ran just before s.";
    match (&ev.windows_full, &ev.windows_design) {
        (Some(f), Some(d)) => format!(
            "{start} Over every window of the hyperperiod the candidates have {} and the design has {}. Plan without `--alignment start` for a design that holds in every window.",
            fmt(f),
            fmt(d)
        ),
        (Some(f), None) => format!(
            "{start} Over every window of the hyperperiod the candidates have {}. Plan without `--alignment start` for every window.",
            fmt(f)
        ),
        _ => format!(
            "{start} kappa over every window was not computed for this report (too many windows or too large); `kappa` and the main job without `--alignment start` give it."
        ),
    }
}

fn set_words(g: &DiagGraph, s: &[NodeId]) -> String {
    let v = names(g, s);
    if v.is_empty() {
        "no execution".into()
    } else {
        v.join(", ")
    }
}

fn certificate(
    g: &DiagGraph,
    k: usize,
    w: &Witness,
    separating_tests: Vec<String>,
    what: &str,
) -> CertificateJson {
    let mut explanation = format!(
        "{what} has kappa {k}: any {k} simultaneously faulty execution{} can be identified, but not every {}. \
         If {{{}}} were faulty, or alternatively {{{}}}, every test would report exactly the same outcomes: \
         each test that could tell the two apart is run by an execution that is faulty in both cases ({}), \
         and a faulty tester may report anything.",
        if k == 1 { "" } else { "s" },
        k + 1,
        set_words(g, w.f1()),
        set_words(g, w.f2()),
        set_words(g, w.boundary()),
    );
    if separating_tests.is_empty() {
        explanation.push_str(" No candidate test outside this graph would separate them.");
    } else {
        let _ = write!(
            explanation,
            " Adding any of these candidate tests would separate this pair: {}.",
            separating_tests.join(", ")
        );
    }
    CertificateJson {
        kappa: k,
        f1: names(g, w.f1()),
        f2: names(g, w.f2()),
        separating_tests,
        explanation,
    }
}

fn test_names(spec: &Spec, tests: &[TestId]) -> Vec<String> {
    tests
        .iter()
        .map(|&t| spec.test(t).name().to_string())
        .collect()
}

/// What the report records about how it was made.
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance<'a> {
    /// The command line (reproducibility section only).
    pub command_line: Vec<String>,
    /// The planner settings used.
    pub settings: &'a PlanSettings,
    /// The seed of every random process.
    pub seed: u64,
}

/// The verdict of the independent checker on one certificate file beside
/// the report: the file's name and the checker's first output line.
pub type IndependentVerdict = (&'static str, String);

/// Builds `report.json`'s document from finished evidence; `independent`
/// holds the independent checker's verdicts on the certificate files, when
/// it was run.
pub fn evidence_json(
    loaded: &LoadedSpec,
    ev: &Evidence,
    prov: &Provenance<'_>,
    independent: &[IndependentVerdict],
) -> EvidenceJson {
    let (spec, u) = loaded.spec_and_graph();
    let in_window = |offset: Option<f64>| match offset {
        Some(o) => format!(" in its worst window [{0}, {0} + W)", fmt_num(o)),
        None => String::new(),
    };
    let full = certificate(
        &ev.full_graph,
        ev.full.kappa(),
        ev.full.witness(),
        Vec::new(),
        &format!("The full candidate set{}", in_window(ev.full_offset_s)),
    );
    let design = design_json(spec, ev, &in_window);
    let points = |rows: &[crate::plan::PlanOutcome]| -> Vec<ParetoPoint> {
        rows.iter()
            .filter(|p| p.status() == PlanStatus::Optimal)
            .filter_map(|p| {
                Some(ParetoPoint {
                    kappa: p.target(),
                    cost: round6(p.cost()?),
                    lp_bound: p.lp_bound()?,
                    tests: p.selected().len(),
                })
            })
            .collect()
    };
    let pareto = points(&ev.pareto);
    let robust_pareto = ev.robust_pareto.as_deref().map(points);
    let window_sweep = ev
        .sweep
        .iter()
        .filter_map(|p| {
            Some(WindowPoint {
                steps: p.steps,
                nodes: p.nodes,
                kappa_full: p.answer.exact()?,
                kappa_design: p.design_kappa,
            })
        })
        .collect();
    let claims = claims(ev, &full, independent);
    EvidenceJson {
        schema: ids::REPORT,
        description: spec.description().map(|d| d.trim().to_string()),
        system: system_json(spec, u),
        full,
        design,
        pareto,
        robust_pareto,
        window_sweep,
        windows: ReportWindowsJson {
            alignment: ev.alignment,
            assumption: window_assumption(ev),
            full: ev
                .windows_full
                .as_ref()
                .map(|st| super::json::windows_json(st, ev.alignment)),
            design: ev
                .windows_design
                .as_ref()
                .map(|st| super::json::windows_json(st, ev.alignment)),
        },
        delays: ev
            .delays
            .as_ref()
            .map(|d| super::delays::delays_json(spec.name(), d)),
        rates: ev
            .risk
            .as_ref()
            .map(|r| super::risk::risk_json(spec.name(), r, prov.seed)),
        validation: ev.design.as_ref().map(|d| validation_json(&d.validation)),
        claims,
        assumptions: assumptions(ev),
        limitations: std::iter::once(windows_limitation(ev))
            .chain(LIMITATIONS.iter().map(|s| s.to_string()))
            .collect(),
        spec_text: String::from_utf8_lossy(loaded.source().bytes()).into_owned(),
        reproducibility: reproducibility(loaded, ev, prov),
    }
}

/// The design block: its status, cost, certificate, lost tests and weak
/// spots.
fn design_json(
    spec: &Spec,
    ev: &Evidence,
    in_window: &dyn Fn(Option<f64>) -> String,
) -> DesignJson {
    let o = &ev.plan;
    DesignJson {
        status: o.status(),
        target_kappa: o.target(),
        cost: o.cost().map(round6),
        lp_bound: o.lp_bound(),
        cost_lower_bound: o.lower_bound().map(super::json::floor6),
        milp: o.milp().map(super::json::milp_json),
        ties: o.ties().map(super::json::ties_json),
        kappa: o.kappa(),
        selected_tests: o.design().map_or_else(Vec::new, |d| selected_json(spec, d)),
        rounds: o.rounds(),
        cuts: o.cuts(),
        certificate: match (o.design(), &ev.design) {
            (Some(d), Some(de)) => Some(certificate(
                &de.graph,
                d.kappa(),
                d.certified().witness(),
                test_names(spec, &de.separating),
                &format!(
                    "The chosen design{}",
                    in_window(de.window.as_ref().map(|w| w.0))
                ),
            )),
            _ => None,
        },
        lost_tests: ev.design.as_ref().map_or_else(Vec::new, |de| {
            de.lost_tests
                .iter()
                .map(|&(t, k)| LostTestJson {
                    name: spec.test(t).name().to_string(),
                    kappa_without: k,
                })
                .collect()
        }),
        weak_spots: ev.design.as_ref().map_or_else(Vec::new, |de| {
            de.weak_spots
                .iter()
                .map(|w| WeakSpotJson {
                    module: w.module.clone(),
                    kappa: w.kappa,
                    limited_at: w.node.clone(),
                    witness: w.witness.clone(),
                    window_offset_s: w.offset_s.map(super::format::round9),
                    lifting_tests: test_names(spec, &w.lifting),
                })
                .collect()
        }),
    }
}

/// What a reviewer needs to rerun the report: versions, the spec's hash,
/// the command line, the seed and the steps' timings.
fn reproducibility(loaded: &LoadedSpec, ev: &Evidence, prov: &Provenance<'_>) -> Reproducibility {
    Reproducibility {
        tool_version: env!("CARGO_PKG_VERSION").to_string(),
        spec_sha256: loaded.source().sha256().to_string(),
        spec_path: loaded.source().origin().to_string(),
        command_line: prov.command_line.clone(),
        seed: prov.seed,
        solver: prov.settings.solver_name().to_string(),
        solver_versions: SOLVER_VERSIONS.to_string(),
        git_commit: env!("PERSYS_PLAN_GIT_COMMIT").to_string(),
        rustc: env!("PERSYS_PLAN_RUSTC").to_string(),
        platform: format!("{}-{}", std::env::consts::ARCH, std::env::consts::OS),
        timings: ev
            .timings
            .iter()
            .map(|(step, seconds)| StepTime {
                step: step.clone(),
                seconds: *seconds,
            })
            .collect(),
        identification_time: ev
            .design
            .iter()
            .flat_map(|d| &d.identification_time)
            .map(|t| TimePoint {
                steps: t.steps,
                nodes: t.nodes,
                faults: t.faults,
                median_us: t.median_us,
            })
            .collect(),
    }
}

/// File names of the certificates written beside the report.
pub const FULL_CERTIFICATE_FILE: &str = "certificate-full.json";
/// The design's certificate file beside the report.
pub const DESIGN_CERTIFICATE_FILE: &str = "certificate.json";

/// The independent check of `file`: its verdict when the checker ran, or
/// how to run it.
fn independent_check(independent: &[IndependentVerdict], file: &str) -> String {
    match independent.iter().find(|(f, _)| *f == file) {
        Some((_, verdict)) => {
            format!("independent checker (tools/check_certificate.py, run with a Python 3 interpreter on {file}): {verdict}")
        }
        None => {
            format!("independent check (not run here): python3 tools/check_certificate.py {file}")
        }
    }
}

fn claims(
    ev: &Evidence,
    full: &CertificateJson,
    independent: &[IndependentVerdict],
) -> Vec<ClaimJson> {
    let two_sided = |k: usize, moves: usize| {
        format!(
            "a two-sided certificate: two fault sets of at most {} executions that no fault-free tester tells apart (kappa is not higher), and for every execution a flow assignment ({moves} moved units in all) showing kappa is not lower",
            k + 1
        )
    };
    let over = match (&ev.alignment, &ev.windows_full) {
        (Alignment::Start, _) => " in the start-up window [0, W)".to_string(),
        (_, Some(st)) => format!(
            " in every one of the {} windows the monitor evaluates (the least over them)",
            st.per_window.len()
        ),
        _ => String::new(),
    };
    let mut out = vec![ClaimJson {
        claim: format!("With every candidate test, kappa = {}{over}.", full.kappa),
        established_by: two_sided(full.kappa, ev.full_lower.move_count()),
        checks: vec![
            "both halves checked by persys-plan's certificate checker: valid".into(),
            independent_check(independent, FULL_CERTIFICATE_FILE),
        ],
        evidence_file: Some(FULL_CERTIFICATE_FILE.into()),
    }];
    let o = &ev.plan;
    match (o.design(), &ev.design) {
        (Some(d), Some(de)) => {
            out.push(ClaimJson {
                claim: format!(
                    "The chosen design ({} tests) has kappa = {}{over} (target {}).",
                    d.selected().len(),
                    d.kappa(),
                    o.target()
                ),
                established_by: two_sided(d.kappa(), de.lower.move_count()),
                checks: vec![
                    "both halves checked by persys-plan's certificate checker: valid".into(),
                    independent_check(independent, DESIGN_CERTIFICATE_FILE),
                    match &de.validation.passed() {
                        true => "every synthetic syndrome with at most kappa faults identified exactly".into(),
                        false => "FAILED: a synthetic syndrome within kappa was misidentified".into(),
                    },
                ],
                evidence_file: Some(DESIGN_CERTIFICATE_FILE.into()),
            });
            let mut checks = vec![format!(
                "row generation: {} MILP round{}, {} cut{}; the design was recomputed K-diagnosable by the kappa engine",
                o.rounds(),
                if o.rounds() == 1 { "" } else { "s" },
                o.cuts(),
                if o.cuts() == 1 { "" } else { "s" }
            )];
            checks.push(milp_check(o));
            checks.push(match de.exhaustive_cost {
                Some(c) if (c - d.cost()).abs() <= 1e-6 => format!(
                    "exhaustive cross-check over every subset of the free candidate tests: minimum {} (agrees)",
                    super::format::fmt_num(c)
                ),
                Some(c) => format!(
                    "exhaustive cross-check over every subset of the free candidate tests: minimum {} (DISAGREES)",
                    super::format::fmt_num(c)
                ),
                None => format!(
                    "no exhaustive cross-check: more than {} free candidate tests",
                    crate::analysis::EXHAUSTIVE_CROSS_CHECK_MAX_FREE
                ),
            });
            let (claim, by) = match o.status() {
                PlanStatus::Optimal => (
                    format!(
                        "No design reaching kappa {}{over} costs less than {}.",
                        o.target(),
                        super::format::fmt_num(d.cost())
                    ),
                    "the MILP over the in-degree rows and the distinguishability cuts (HiGHS) is solved to optimality; every row is necessary for any K-diagnosable design, so its optimum is a lower bound, and the design attaining it is K-diagnosable".to_string(),
                ),
                status => (
                    format!(
                        "The design costs {}; whether a cheaper one exists is NOT established (status {}).",
                        super::format::fmt_num(d.cost()),
                        status.as_str()
                    ),
                    "planning stopped before an optimality proof".to_string(),
                ),
            };
            out.push(ClaimJson {
                claim,
                established_by: by,
                checks,
                evidence_file: None,
            });
            // A lower bound on every design's cost, from `source`.
            let bound_claim = |bound: f64, source: &str, by: &str, name: &str| ClaimJson {
                claim: format!(
                    "Every design reaching kappa {} costs at least {} ({source}; the design costs at most {} more).",
                    o.target(),
                    super::format::fmt_num(bound),
                    super::format::fmt_num(round6((d.cost() - bound).max(0.0)))
                ),
                established_by: by.into(),
                checks: vec![format!(
                    "{name} <= design cost: {}",
                    if bound <= d.cost() + 1e-9 { "holds" } else { "FAILS" }
                )],
                evidence_file: None,
            };
            if let Some(lp) = o.lp_bound() {
                out.push(bound_claim(
                    lp,
                    "LP bound",
                    "the LP relaxation of the in-degree rows, solved by HiGHS and recomputed from its dual values by weak duality (valid for any dual values), lowered by a relative 1e-7 and rounded down, so never above the true LP value",
                    "LP bound",
                ));
            }
            // Without an optimality proof, the MILP rounds' best bound is
            // the figure that says how far the design can be from optimal.
            let lower = o.lower_bound().map(super::json::floor6);
            let above_lp = lower.filter(|&l| o.lp_bound().is_none_or(|lp| l > lp));
            if let (false, Some(lower)) = (o.status() == PlanStatus::Optimal, above_lp) {
                out.push(bound_claim(
                    lower,
                    "the MILP rounds' best bound",
                    "the best (dual) bound HiGHS reported for a MILP round of the plan, whose rows every design reaching the target meets, so the bound holds for every such design; lowered by a relative 1e-7 and rounded down",
                    "lower bound",
                ));
            }
        }
        _ => out.push(ClaimJson {
            claim: format!("kappa {} cannot be reached with the candidate tests.", o.target()),
            established_by: "the full candidate set's certificate: its kappa is below the target, and adding tests can only be done from the candidates".into(),
            checks: vec![format!("see {FULL_CERTIFICATE_FILE}")],
            evidence_file: Some(FULL_CERTIFICATE_FILE.into()),
        }),
    }
    out
}

/// The MILP's own report as a check line: what HiGHS said about the last
/// solve, in its words (not recomputed).
fn milp_check(o: &crate::plan::PlanOutcome) -> String {
    let Some(m) = o.milp().map(super::json::milp_json) else {
        return "no MILP report: no MILP ran to the end (target 0, a solver failure) or the solver does not report one".into();
    };
    format!(
        "HiGHS on the last round: {} (as HiGHS reports them, with relative gap tolerance 0 and absolute 1e-9)",
        m.words()
    )
}
