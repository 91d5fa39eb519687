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

use super::format::{names, round6};
use super::json::{
    ids, selected_json, system_json, validation_json, SelectedTestJson, SystemJson, ValidationJson,
};
use crate::analysis::{Evidence, Loaded};
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::Witness;
use crate::plan::{PlanSettings, PlanStatus};
use crate::spec::{Spec, TestId};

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
    /// kappa against window length.
    pub window_sweep: Vec<WindowPoint>,
    /// Synthetic-syndrome validation (the main job's policy).
    pub validation: Option<ValidationJson>,
    /// Reproducibility.
    pub reproducibility: Reproducibility,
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

/// Builds `report.json`'s document from finished evidence.
pub fn evidence_json(
    loaded: &Loaded,
    ev: &Evidence,
    prov: &Provenance<'_>,
) -> Option<EvidenceJson> {
    let (spec, u) = loaded.spec_and_graph()?;
    let g = u.graph();
    let full = certificate(
        g,
        ev.full.kappa(),
        ev.full.witness(),
        Vec::new(),
        "The full candidate set",
    );
    let o = &ev.plan;
    let design = DesignJson {
        status: o.status(),
        target_kappa: o.target(),
        cost: o.cost().map(round6),
        lp_bound: o.lp_bound(),
        kappa: o.kappa(),
        selected_tests: o.design().map_or_else(Vec::new, |d| selected_json(spec, d)),
        rounds: o.rounds(),
        cuts: o.cuts(),
        certificate: match (o.design(), &ev.design) {
            (Some(d), Some(de)) => Some(certificate(
                &de.graph,
                d.kappa().kappa(),
                d.kappa().witness(),
                test_names(spec, &de.separating),
                "The chosen design",
            )),
            _ => None,
        },
    };
    let pareto = ev
        .pareto
        .iter()
        .filter(|p| p.status() == PlanStatus::Optimal)
        .filter_map(|p| {
            Some(ParetoPoint {
                kappa: p.target(),
                cost: round6(p.cost()?),
                lp_bound: p.lp_bound()?,
                tests: p.selected().len(),
            })
        })
        .collect();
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
    Some(EvidenceJson {
        schema: ids::REPORT,
        description: spec.description().map(|d| d.trim().to_string()),
        system: system_json(spec, u),
        full,
        design,
        pareto,
        window_sweep,
        validation: ev.validation.as_ref().map(validation_json),
        reproducibility: Reproducibility {
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
            spec_sha256: loaded.source().sha256().to_string(),
            spec_path: loaded.source().origin().to_string(),
            command_line: prov.command_line.clone(),
            seed: prov.seed,
            solver: prov.settings.solver_name().to_string(),
            solver_versions: SOLVER_VERSIONS.to_string(),
            timings: ev
                .timings
                .iter()
                .map(|(step, seconds)| StepTime {
                    step: step.clone(),
                    seconds: *seconds,
                })
                .collect(),
            identification_time: ev
                .identification_time
                .iter()
                .map(|t| TimePoint {
                    steps: t.steps,
                    nodes: t.nodes,
                    faults: t.faults,
                    median_us: t.median_us,
                })
                .collect(),
        },
    })
}
