//! Every JSON document the tool writes, defined in one place.
//!
//! Each document is a serde struct whose field order is the output order,
//! so the same inputs give byte-identical JSON. Each carries a `schema`
//! field, `persys-plan/<document>/<version>`, and has a JSON Schema
//! generated from the same struct ([`super::schema::schemas`]) and committed under
//! `schemas/` (a test fails when a committed schema is stale). Everything
//! that measures time sits under a `timing` key (or, in the evidence
//! report, under `reproducibility`).
//!
//! The builders take finished values from [`crate::analysis`] and the
//! engines; they compute nothing but names and rates.

use schemars::JsonSchema;
use serde::Serialize;

use super::format::{fmt_num, names, round6, round9};
use crate::analysis::{
    Criticality, IdentifyRun, LocalReport, SimulationRun, SpecWarning, SteadyState, SweepPoint,
    Validation, Verdict,
};
use crate::graph::{DiagGraph, NodeId};
use crate::identify::IdentStatus;
use crate::kappa::{KappaAnswer, Witness};
use crate::plan::PlanStatus;
use crate::plan::{BudgetOutcome, Design, PlanOutcome, PlanResult, PlanTiming, SolverChoice};
use crate::simulate::{SimRow, SimTiming};
use crate::spec::{Direction, Spec, Window};
use crate::unroll::windows::Alignment;
use crate::unroll::UnrolledGraph;

/// Schema identifiers, one per document.
pub mod ids {
    /// `check` on a spec.
    pub const CHECK: &str = "persys-plan/check/1";
    /// `check` on an edge list.
    pub const CHECK_GRAPH: &str = "persys-plan/check-graph/1";
    /// `unroll --format json`.
    pub const UNROLL: &str = "persys-plan/unroll/1";
    /// `kappa --json`.
    pub const KAPPA: &str = "persys-plan/kappa/1";
    /// `kappa --sweep-steps --json`.
    pub const KAPPA_SWEEP: &str = "persys-plan/kappa-sweep/1";
    /// The main job (`--target-kappa`, `--budget`, `report --json`).
    pub const PLAN: &str = "persys-plan/plan/1";
    /// `--budget` when the required tests alone exceed the budget.
    pub const OVER_BUDGET: &str = "persys-plan/over-budget/1";
    /// `--pareto --json`.
    pub const PARETO: &str = "persys-plan/pareto/1";
    /// `identify --json`.
    pub const IDENTIFY: &str = "persys-plan/identify/1";
    /// `simulate --json`.
    pub const SIMULATE: &str = "persys-plan/simulate/1";
    /// `gen ... --json`.
    pub const GRAPH: &str = "persys-plan/graph/1";
    /// `report.json` of the evidence report.
    pub const REPORT: &str = "persys-plan/report/2";
    /// `verify`.
    pub const VERIFY: &str = "persys-plan/verify/1";
    /// `risk --json`.
    pub const RISK: &str = "persys-plan/risk/1";
    /// `delays --json`.
    pub const DELAYS: &str = super::super::delays::ID;
    /// A certificate file (`kappa --certificate`).
    pub const CERTIFICATE: &str = "persys-plan/certificate/1";
    /// Certificate files over every window (`--alignment every`).
    pub const CERTIFICATE_WINDOWS: &str = "persys-plan/certificate/2";
}

// ---------------------------------------------------------------- check

/// A module line in the `check` document.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct ModuleJson {
    /// Name.
    pub name: String,
    /// Rate in Hz (`null` = static).
    pub rate_hz: Option<f64>,
    /// Phase in seconds.
    pub phase_s: f64,
    /// `intermittent` (each execution fails on its own) or `persistent`
    /// (all of them together).
    pub fault: crate::spec::FaultKind,
    /// Executions in the window.
    pub executions: u64,
}

/// A test line in the `check` document.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct TestJson {
    /// Name.
    pub name: String,
    /// Kind label, if given.
    pub kind: Option<String>,
    /// `one-way` or `symmetric`.
    pub direction: crate::spec::Shape,
    /// The modules (tester then tested, or the two compared).
    pub modules: [String; 2],
    /// Lag in tester executions.
    pub lag: u64,
    /// Cost.
    pub cost: f64,
    /// Whether the spec marks it `required: true`.
    pub required: bool,
    /// PMC edges this test produces in the window.
    pub instances: usize,
    /// Where instances sit: `tested` (each tested execution) or `tester`
    /// (each tester execution).
    pub instances_at: crate::spec::Instances,
    /// The spec line that names the test.
    pub line: usize,
}

impl TestJson {
    /// `A -> B` for a one-way test, `A <-> B` for a symmetric one.
    pub fn modules_text(&self) -> String {
        let arrow = if self.direction == crate::spec::Shape::Symmetric {
            "<->"
        } else {
            "->"
        };
        format!("{} {arrow} {}", self.modules[0], self.modules[1])
    }
}

/// The system as `check` describes it (also embedded in `report.json`).
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct SystemJson {
    /// Spec name.
    pub name: String,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// Window as written (`{"steps": N}` or `{"seconds": W}`).
    pub window: Window,
    /// Window length in seconds (`null` if every module is static).
    pub window_s: Option<f64>,
    /// Modules with their execution counts.
    pub modules: Vec<ModuleJson>,
    /// Candidate tests with their instance counts.
    pub tests: Vec<TestJson>,
    /// Nodes after unrolling.
    pub nodes: usize,
    /// Edges after unrolling (merged).
    pub edges: usize,
}

/// The `check` document for a spec.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct CheckJson {
    /// `persys-plan/check/1`.
    pub schema: &'static str,
    /// The system.
    #[serde(flatten)]
    pub system: SystemJson,
    /// Valid but suspicious things, each with the spec line.
    pub warnings: Vec<SpecWarning>,
    /// The candidates' kappa in every window a running monitor evaluates,
    /// beside the start-up window's (specs with rates, when cheap to
    /// compute).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub windows: Option<WindowsJson>,
}

/// Builds the system description of an unrolled spec.
pub fn system_json(spec: &Spec, u: &UnrolledGraph) -> SystemJson {
    let execs = u.executions_per_module(spec.modules().len());
    let per_test = u.test_edges();
    SystemJson {
        name: spec.name().to_string(),
        fault_model: spec.fault_model(),
        window: spec.window(),
        window_s: u.window_s().map(round9),
        modules: spec
            .modules()
            .iter()
            .zip(&execs)
            .map(|(m, &c)| ModuleJson {
                name: m.name().to_string(),
                rate_hz: m.rate_hz(),
                phase_s: m.phase_s(),
                fault: m.fault(),
                executions: c,
            })
            .collect(),
        tests: spec
            .tests()
            .iter()
            .zip(&per_test)
            .map(|(t, edges)| {
                let (dir, a, b) = match t.direction() {
                    Direction::OneWay { tester, tested } => {
                        (crate::spec::Shape::OneWay, tester, tested)
                    }
                    Direction::Symmetric { a, b } => (crate::spec::Shape::Symmetric, a, b),
                };
                TestJson {
                    name: t.name().to_string(),
                    kind: t.kind().map(|k| k.as_str().to_string()),
                    direction: dir,
                    modules: [
                        spec.module(a).name().to_string(),
                        spec.module(b).name().to_string(),
                    ],
                    lag: t.lag(),
                    cost: t.cost(),
                    required: t.required(),
                    instances: edges.len(),
                    instances_at: t.instances(),
                    line: t.line(),
                }
            })
            .collect(),
        nodes: u.graph().node_count(),
        edges: u.graph().edge_count(),
    }
}

/// Builds the `check` document.
pub fn check_json(spec: &Spec, u: &UnrolledGraph, warnings: &[SpecWarning]) -> CheckJson {
    CheckJson {
        schema: ids::CHECK,
        system: system_json(spec, u),
        warnings: warnings.to_vec(),
        windows: None,
    }
}

/// Where a graph comes from.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum GraphSource {
    /// A plain edge list.
    EdgeList,
}

/// The `check` document for an edge list.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct GraphCheckJson {
    /// `persys-plan/check-graph/1`.
    pub schema: &'static str,
    /// Always `edge-list`.
    pub source: GraphSource,
    /// Nodes.
    pub nodes: usize,
    /// Edges (merged).
    pub edges: usize,
    /// Nodes with no edge at all.
    pub isolated_nodes: usize,
    /// Least in-degree (an upper bound on kappa).
    pub min_in_degree: usize,
}

/// Builds the edge-list `check` document.
pub fn graph_check_json(g: &DiagGraph) -> GraphCheckJson {
    GraphCheckJson {
        schema: ids::CHECK_GRAPH,
        source: GraphSource::EdgeList,
        nodes: g.node_count(),
        edges: g.edge_count(),
        isolated_nodes: g
            .node_ids()
            .filter(|&v| g.in_degree(v) == 0 && g.out_degree(v) == 0)
            .count(),
        min_in_degree: g.node_ids().map(|v| g.in_degree(v)).min().unwrap_or(0),
    }
}

// --------------------------------------------------------------- unroll

/// One node in the `unroll` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct NodeJson {
    /// Node name (`module@k`).
    pub name: String,
    /// Module name.
    pub module: String,
    /// Execution index.
    pub index: u64,
    /// Execution time in seconds (`null` for static modules).
    pub time_s: Option<f64>,
}

/// One edge in the `unroll` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct EdgeJson {
    /// Tester node name.
    pub tester: String,
    /// Tested node name.
    pub tested: String,
    /// Names of the candidate tests producing this edge.
    pub tests: Vec<String>,
}

/// The `unroll --format json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct UnrollJson {
    /// `persys-plan/unroll/1`.
    pub schema: &'static str,
    /// Every execution in the window.
    pub nodes: Vec<NodeJson>,
    /// Every edge, with the tests that produce it.
    pub edges: Vec<EdgeJson>,
}

/// Builds the `unroll` document.
pub fn unroll_json(spec: &Spec, u: &UnrolledGraph) -> UnrollJson {
    let g = u.graph();
    UnrollJson {
        schema: ids::UNROLL,
        nodes: u
            .nodes()
            .iter()
            .zip(g.node_ids())
            .map(|(n, v)| NodeJson {
                name: g.name(v).to_string(),
                module: spec.module(n.module).name().to_string(),
                index: n.index,
                time_s: n.time_s.map(round9),
            })
            .collect(),
        edges: g
            .edges()
            .iter()
            .enumerate()
            .map(|(e, &(a, b))| EdgeJson {
                tester: g.name(NodeId(a)).to_string(),
                tested: g.name(NodeId(b)).to_string(),
                tests: u
                    .edge_tests(e)
                    .iter()
                    .map(|&t| spec.test(t).name().to_string())
                    .collect(),
            })
            .collect(),
    }
}

// ---------------------------------------------------------------- kappa

/// A witness pair in names.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct WitnessJson {
    /// First fault set.
    pub f1: Vec<String>,
    /// Second fault set.
    pub f2: Vec<String>,
}

/// A witness pair in names.
pub fn witness_json(g: &DiagGraph, w: &Witness) -> WitnessJson {
    WitnessJson {
        f1: names(g, w.f1()),
        f2: names(g, w.f2()),
    }
}

/// One syndrome bit.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SyndromeBit {
    /// Tester node.
    pub tester: String,
    /// Tested node.
    pub tested: String,
    /// 0 = pass, 1 = fail.
    pub outcome: u8,
}

/// A syndrome as named bits.
pub fn syndrome_bits(g: &DiagGraph, s: &[bool]) -> Vec<SyndromeBit> {
    g.edges()
        .iter()
        .zip(s)
        .map(|(&(a, b), &bit)| SyndromeBit {
            tester: g.name(NodeId(a)).to_string(),
            tested: g.name(NodeId(b)).to_string(),
            outcome: u8::from(bit),
        })
        .collect()
}

/// Timing of a kappa run.
#[derive(Serialize, Debug, Clone, Copy, JsonSchema)]
pub struct KappaTiming {
    /// Seconds spent reading and unrolling the input.
    pub load_s: f64,
    /// Seconds spent computing kappa.
    pub kappa_s: f64,
}

/// The `kappa --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct KappaJson {
    /// `persys-plan/kappa/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// Exact kappa (`null` with `--method bounds` when the bounds differ).
    pub kappa: Option<usize>,
    /// Nodes of the graph.
    pub nodes: usize,
    /// Edges of the graph.
    pub edges: usize,
    /// `flow`, `hakimi` or `bounds`.
    pub method: crate::kappa::Method,
    /// Certified upper bound.
    pub upper_bound: usize,
    /// Certified lower bound.
    pub lower_bound: usize,
    /// Two fault sets that no test tells apart (flow only).
    pub witness: Option<WitnessJson>,
    /// The nodes whose local structure limits kappa (flow only).
    pub limiting_nodes: Vec<String>,
    /// The common syndrome of the witness pair (with `--show-syndrome`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub syndrome: Option<Vec<SyndromeBit>>,
    /// Local diagnosability (with `--local`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub local: Option<LocalJson>,
    /// Tests whose loss lowers kappa (with `--critical`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub critical_tests: Option<Vec<CriticalTestJson>>,
    /// kappa when any one test is lost (with `--critical`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa_one_test_lost: Option<usize>,
    /// kappa when any one outcome is missing (with `--critical`; absent
    /// above the edge limit for this check).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa_one_outcome_missing: Option<usize>,
    /// Outcomes whose loss lowers kappa (with `--critical`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub critical_outcomes: Option<usize>,
    /// The windows the figure covers (specs only): with `--alignment
    /// every` the top-level `kappa`, `nodes`, `edges` and `witness` are the
    /// worst window's; with `--alignment start` they are the start-up
    /// window's, and `windows` gives every window's kappa beside it when it
    /// was computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub windows: Option<WindowsJson>,
    /// Wall-clock times.
    pub timing: KappaTiming,
}

/// The windows an answer covers, with kappa in each.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct WindowsJson {
    /// The answer's windows: `start` (the start-up window alone answers;
    /// `per_window` lists every window beside it), `every` (every
    /// distinct window over one hyperperiod answers; the top-level figure
    /// is the least) or `monitor` (the windows of the spec's monitor
    /// schedule; every window when it has no phase).
    pub alignment: Alignment,
    /// The monitor's schedule, with `monitor`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monitor: Option<MonitorJson>,
    /// The hyperperiod in seconds (`null` when every module is static).
    pub hyperperiod_s: Option<f64>,
    /// Distinct windows over one hyperperiod (those listed).
    pub count: usize,
    /// Windows not listed because they hold no execution (nothing in them
    /// can be faulty).
    #[serde(skip_serializing_if = "is_zero")]
    pub empty_windows: usize,
    /// The window with the least kappa (the first, by offset).
    pub worst: WorstWindowJson,
    /// kappa of the start-up window `[0, W)`.
    pub start_kappa: usize,
    /// Every window's offset, size and kappa.
    pub per_window: Vec<WindowRowJson>,
    /// Present when the figure rests on executions of different modules
    /// that run at exactly the same instant: kappa with the phases shifted
    /// by a microsecond or so.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jitter: Option<JitterJson>,
}

/// What a microsecond of jitter gives.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct JitterJson {
    /// The largest phase shift tried, in seconds (module `i` moves by
    /// `(i + 1)` microseconds, later and earlier).
    pub shift_s: f64,
    /// The least kappa over the shifted schedules.
    pub kappa: usize,
    /// Test instances whose executions coincide in the worst window.
    pub coinciding: Vec<CoincidenceJson>,
}

/// Two executions of a test instance that run at the same instant.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct CoincidenceJson {
    /// The tester execution.
    pub tester: String,
    /// The tested execution.
    pub tested: String,
    /// Their time in seconds.
    pub time_s: f64,
}

/// When the monitor evaluates.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct MonitorJson {
    /// Evaluations per second.
    pub rate_hz: f64,
    /// The first evaluation's time (`null`: not fixed, so every window
    /// counts).
    pub phase_s: Option<f64>,
    /// Evaluations before the schedule repeats modulo the hyperperiod.
    pub evaluations_per_cycle: u128,
    /// That cycle in seconds.
    pub cycle_s: f64,
    /// Without a phase: the phase with the highest kappa (`null` when not
    /// computed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub best_phase: Option<BestPhaseJson>,
}

/// The monitor phase with the highest kappa.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct BestPhaseJson {
    /// The phase in seconds (the middle of its interval).
    pub phase_s: f64,
    /// kappa of the monitor's windows at that phase.
    pub kappa: usize,
    /// Timing jitter up to this either way keeps that kappa.
    pub tolerance_s: f64,
    /// Phases repeat modulo this.
    pub modulo_s: f64,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// The worst window.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct WorstWindowJson {
    /// The window is `[offset_s, offset_s + W)`.
    pub offset_s: f64,
    /// Its kappa: the least over the windows.
    pub kappa: usize,
}

/// One window.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct WindowRowJson {
    /// The window is `[offset_s, offset_s + W)` (modulo the hyperperiod).
    pub offset_s: f64,
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
    /// kappa.
    pub kappa: usize,
}

/// The `windows` block of an answer whose own windows are `answer`
/// (`start`: `s` lists every window beside the start-up answer).
pub fn windows_json(s: &SteadyState, answer: Alignment) -> WindowsJson {
    let w = s.worst_window();
    WindowsJson {
        alignment: answer,
        monitor: s
            .monitor
            .filter(|_| answer == Alignment::Monitor)
            .map(|m| MonitorJson {
                rate_hz: m.rate_hz,
                phase_s: m.phase_s,
                evaluations_per_cycle: m.evaluations_per_cycle,
                cycle_s: round9(m.cycle_s),
                best_phase: s.best_phase.map(|b| BestPhaseJson {
                    phase_s: round9(b.phase_s),
                    kappa: b.kappa,
                    tolerance_s: (b.tolerance_s * 1e9).floor() / 1e9,
                    modulo_s: round9(b.modulo_s),
                }),
            }),
        hyperperiod_s: s.hyperperiod_s.map(round9),
        count: s.per_window.len(),
        empty_windows: s.empty_windows,
        worst: WorstWindowJson {
            offset_s: round9(w.offset_s),
            kappa: w.kappa.kappa(),
        },
        start_kappa: s.start_kappa(),
        per_window: s
            .per_window
            .iter()
            .map(|r| WindowRowJson {
                offset_s: round9(r.offset_s),
                nodes: r.nodes,
                edges: r.edges,
                kappa: r.kappa.kappa(),
            })
            .collect(),
        jitter: s.jitter.as_ref().map(|j| JitterJson {
            shift_s: j.shift_s,
            kappa: j.kappa,
            coinciding: j
                .coinciding
                .iter()
                .map(|(a, b, t)| CoincidenceJson {
                    tester: a.clone(),
                    tested: b.clone(),
                    time_s: *t,
                })
                .collect(),
        }),
    }
}

/// One node's or module's local diagnosability.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct LocalEntryJson {
    /// Node or module name.
    pub name: String,
    /// `kappa_v` or `kappa_M`.
    pub kappa: usize,
    /// The set that limits it.
    pub witness: Vec<String>,
}

/// Local diagnosability: per node, and per module (weakest first).
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct LocalJson {
    /// Per node.
    pub nodes: Vec<LocalEntryJson>,
    /// Per module (the least over its executions).
    pub modules: Vec<LocalEntryJson>,
}

/// Builds the local-diagnosability part.
pub fn local_json(g: &DiagGraph, r: &LocalReport) -> LocalJson {
    LocalJson {
        nodes: g
            .node_ids()
            .zip(&r.nodes)
            .map(|(v, l)| LocalEntryJson {
                name: g.name(v).to_string(),
                kappa: l.kappa,
                witness: names(g, &l.witness),
            })
            .collect(),
        modules: r
            .modules
            .iter()
            .map(|m| LocalEntryJson {
                name: m.module.clone(),
                kappa: m.kappa,
                witness: names(g, &m.witness),
            })
            .collect(),
    }
}

/// A test whose loss lowers kappa.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct CriticalTestJson {
    /// Test name.
    pub name: String,
    /// kappa without it.
    pub kappa_without: usize,
}

/// Fills the `--critical` fields of a `kappa` document.
pub fn add_criticality(doc: &mut KappaJson, c: &Criticality) {
    doc.critical_tests = Some(
        c.critical_tests
            .iter()
            .map(|(name, k)| CriticalTestJson {
                name: name.clone(),
                kappa_without: *k,
            })
            .collect(),
    );
    doc.kappa_one_test_lost = c.kappa_one_test_lost;
    doc.kappa_one_outcome_missing = c.kappa_one_outcome_missing;
    doc.critical_outcomes = c.critical_outcomes;
}

/// The design's criticality in the plan document (`--critical`).
#[derive(Serialize, Debug, JsonSchema)]
pub struct DesignCriticalJson {
    /// The design's tests whose loss lowers its kappa.
    pub critical_tests: Vec<CriticalTestJson>,
    /// The design's kappa with any one of its tests lost.
    pub kappa_one_test_lost: Option<usize>,
    /// The design's kappa with any one outcome missing (`None` above the
    /// edge limit of that computation).
    pub kappa_one_outcome_missing: Option<usize>,
    /// Outcomes whose loss lowers the design's kappa (when computed).
    pub critical_outcomes: Option<usize>,
}

/// The plan document's `design_critical` block.
pub fn design_critical_json(c: &Criticality) -> DesignCriticalJson {
    DesignCriticalJson {
        critical_tests: c
            .critical_tests
            .iter()
            .map(|(name, k)| CriticalTestJson {
                name: name.clone(),
                kappa_without: *k,
            })
            .collect(),
        kappa_one_test_lost: c.kappa_one_test_lost,
        kappa_one_outcome_missing: c.kappa_one_outcome_missing,
        critical_outcomes: c.critical_outcomes,
    }
}

/// Builds the `kappa` document.
pub fn kappa_json(
    g: &DiagGraph,
    r: &KappaAnswer,
    show_syndrome: bool,
    fault_model: crate::spec::FaultModel,
    timing: KappaTiming,
) -> KappaJson {
    let b = r.bounds();
    KappaJson {
        schema: ids::KAPPA,
        fault_model,
        kappa: r.exact(),
        nodes: g.node_count(),
        edges: g.edge_count(),
        method: r.method(),
        upper_bound: b.upper,
        lower_bound: b.lower,
        witness: r.witness().map(|w| witness_json(g, w)),
        limiting_nodes: r.witness().map_or_else(Vec::new, |w| names(g, w.set())),
        syndrome: match (show_syndrome, r.witness()) {
            (true, Some(w)) => Some(syndrome_bits(g, &w.common_syndrome(g))),
            _ => None,
        },
        local: None,
        critical_tests: None,
        kappa_one_test_lost: None,
        kappa_one_outcome_missing: None,
        critical_outcomes: None,
        windows: None,
        timing,
    }
}

/// One row of the window sweep.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SweepRowJson {
    /// Window length in steps.
    pub steps: u64,
    /// Window length in seconds.
    pub window_s: Option<f64>,
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
    /// Exact kappa (`null` when only differing bounds are known).
    pub kappa: Option<usize>,
    /// Certified lower bound.
    pub lower_bound: usize,
    /// Certified upper bound.
    pub upper_bound: usize,
}

/// Timing of a sweep.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SweepTiming {
    /// Seconds for the whole sweep.
    pub total_s: f64,
}

/// The `kappa --sweep-steps --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SweepJson {
    /// `persys-plan/kappa-sweep/1`.
    pub schema: &'static str,
    /// Spec name.
    pub name: String,
    /// Engine.
    pub method: crate::kappa::Method,
    /// One row per window length.
    pub sweep: Vec<SweepRowJson>,
    /// Times.
    pub timing: SweepTiming,
}

/// Builds the sweep document.
pub fn sweep_json(
    spec: &Spec,
    method: crate::kappa::Method,
    points: &[SweepPoint],
    total_s: f64,
) -> SweepJson {
    SweepJson {
        schema: ids::KAPPA_SWEEP,
        name: spec.name().to_string(),
        method,
        sweep: points
            .iter()
            .map(|p| {
                let b = p.answer.bounds();
                SweepRowJson {
                    steps: p.steps,
                    window_s: p.window_s.map(round9),
                    nodes: p.nodes,
                    edges: p.edges,
                    kappa: p.answer.exact(),
                    lower_bound: b.lower,
                    upper_bound: b.upper,
                }
            })
            .collect(),
        timing: SweepTiming { total_s },
    }
}

// ----------------------------------------------------------- simulation

/// One simulation row with its rates (exact quotients, never rounded up).
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct SimRowJson {
    /// The counts.
    #[serde(flatten)]
    pub row: SimRow,
    /// `detected / trials`.
    pub detection_rate: f64,
    /// `exact / trials`.
    pub exact_rate: f64,
    /// `ambiguous / trials`.
    pub ambiguous_rate: f64,
    /// `wrong / trials`.
    pub wrong_rate: f64,
    /// `exceeds_bound / trials`.
    pub exceeds_bound_rate: f64,
}

fn rate(x: usize, n: usize) -> f64 {
    if n == 0 {
        0.0
    } else {
        x as f64 / n as f64
    }
}

/// Rows with their rates.
pub fn rows_json(rows: &[SimRow]) -> Vec<SimRowJson> {
    rows.iter()
        .map(|r| SimRowJson {
            row: r.clone(),
            detection_rate: rate(r.detected, r.trials),
            exact_rate: rate(r.exact, r.trials),
            ambiguous_rate: rate(r.ambiguous, r.trials),
            wrong_rate: rate(r.wrong, r.trials),
            exceeds_bound_rate: rate(r.exceeds_bound, r.trials),
        })
        .collect()
}

/// The validation of a design (the same in the main job and the report).
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct ValidationJson {
    /// Seed of every random choice.
    pub seed: u64,
    /// Syndromes per fault count.
    pub trials: usize,
    /// kappa of the design.
    pub design_kappa: usize,
    /// The identifier's bound T (the design's kappa).
    pub bound: usize,
    /// Every syndrome with at most kappa faults identified exactly.
    pub passed: bool,
    /// Random adversary, 0..=kappa faults, T = kappa.
    pub within: Vec<SimRowJson>,
    /// Exact worst-case adversary beyond kappa with T = kappa: the bound
    /// assumption is violated; `wrong` counts confidently wrong answers.
    pub beyond: Vec<SimRowJson>,
    /// Exact worst-case adversary beyond kappa with T = the fault count:
    /// the assumption holds, `wrong` is always 0, `exact` is the share
    /// identifiable whatever the faulty modules report.
    pub beyond_at_fault_count: Vec<SimRowJson>,
    /// Across several windows: each window's own counts (`trials` is then
    /// per fault count in each window, each window drawn with its own
    /// seed); absent for one window.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub per_window: Vec<WindowValidationJson>,
}

/// One window's share of a validation across windows.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct WindowValidationJson {
    /// The window is `[offset_s, offset_s + W)`.
    pub offset_s: f64,
    /// The seed of its syndromes.
    pub seed: u64,
    /// Syndromes with at most kappa faults.
    pub within: usize,
    /// Of those, identified exactly.
    pub within_exact: usize,
    /// Syndromes beyond kappa (exact worst-case adversary, T = kappa).
    pub beyond: usize,
    /// Of those, flagged: no consistent set within the bound.
    pub beyond_flagged: usize,
    /// Of those, ambiguous.
    pub beyond_ambiguous: usize,
    /// Of those, confidently wrong.
    pub beyond_wrong: usize,
}

/// Builds the validation document.
pub fn validation_json(v: &Validation) -> ValidationJson {
    ValidationJson {
        seed: v.policy.seed,
        trials: v.policy.trials,
        design_kappa: v.design_kappa,
        bound: v.design_kappa,
        passed: v.passed(),
        within: rows_json(&v.within.rows),
        beyond: rows_json(&v.beyond.rows),
        beyond_at_fault_count: rows_json(&v.at_count.rows),
        per_window: v
            .per_window
            .iter()
            .map(|w| WindowValidationJson {
                offset_s: round9(w.offset_s),
                seed: w.seed,
                within: w.within,
                within_exact: w.within_exact,
                beyond: w.beyond,
                beyond_flagged: w.beyond_flagged,
                beyond_ambiguous: w.beyond_ambiguous,
                beyond_wrong: w.beyond_wrong,
            })
            .collect(),
    }
}

/// Timing of a simulation.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SimTimingJson {
    /// Seconds for the whole run.
    pub total_s: f64,
    /// Syndromes generated and identified per second, over the whole run.
    pub syndromes_per_s: f64,
    /// Identification time per fault count.
    pub per_faults: Vec<SimTiming>,
}

/// The `simulate --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SimulateJson {
    /// `persys-plan/simulate/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
    /// kappa of the graph.
    pub kappa: usize,
    /// Identification bound T.
    pub bound: usize,
    /// Seed.
    pub seed: u64,
    /// Faulty-tester model.
    pub adversary: crate::simulate::Adversary,
    /// Trials per fault count (sampled runs).
    pub trials: usize,
    /// Every fault set of each size was enumerated (`--all-fault-sets`).
    pub exhaustive: bool,
    /// Probability that an outcome was dropped as missing.
    pub missing: f64,
    /// One row per fault count.
    pub rows: Vec<SimRowJson>,
    /// With `--offset S`: the window `[S, S + W)` of the running schedule
    /// simulated (absent: the start-up window, or an edge list).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window_offset_s: Option<f64>,
    /// Times.
    pub timing: SimTimingJson,
}

/// Builds the `simulate` document.
pub fn simulate_json(
    g: &DiagGraph,
    run: &SimulationRun,
    fault_model: crate::spec::FaultModel,
) -> SimulateJson {
    SimulateJson {
        schema: ids::SIMULATE,
        fault_model,
        nodes: g.node_count(),
        edges: g.edge_count(),
        kappa: run.kappa.kappa(),
        bound: run.settings.bound,
        seed: run.settings.seed,
        adversary: run.settings.adversary,
        trials: run.settings.trials,
        exhaustive: run.settings.exhaustive,
        missing: run.settings.missing,
        rows: rows_json(&run.report.rows),
        window_offset_s: None,
        timing: SimTimingJson {
            total_s: run.total_s,
            syndromes_per_s: {
                let n: usize = run.report.rows.iter().map(|r| r.trials).sum();
                if run.total_s > 0.0 {
                    (n as f64 / run.total_s).round()
                } else {
                    0.0
                }
            },
            per_faults: run.report.timing.clone(),
        },
    }
}

/// Timing of an identification.
#[derive(Serialize, Debug, JsonSchema)]
pub struct IdentifyTiming {
    /// Seconds spent identifying.
    pub identify_s: f64,
}

/// The `identify --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct IdentifyJson {
    /// `persys-plan/identify/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// Some test failed.
    pub detected: bool,
    /// `identified`, `ambiguous`, `exceeds_bound` or `search_limit`.
    pub status: crate::identify::IdentStatus,
    /// What the user may conclude, in words.
    pub conclusion: String,
    /// The executions the user may treat as faulty under the bound: the
    /// unique explanation (identified) or the certainly faulty ones
    /// (ambiguous).
    pub faulty: Vec<String>,
    /// In every consistent fault set of at most T executions.
    pub certainly_faulty: Vec<String>,
    /// In some consistent fault set of at most T executions, not in all.
    pub undetermined: Vec<String>,
    /// The minimum consistent fault sets found: the most parsimonious
    /// explanations, not necessarily the truth.
    pub candidates: Vec<Vec<String>>,
    /// More candidates exist than are listed.
    pub candidates_truncated: bool,
    /// The bound T.
    pub bound: usize,
    /// kappa of the graph.
    pub kappa: usize,
    /// `search` or `matching`.
    pub algorithm: crate::analysis::Algorithm,
    /// Outcomes marked `-` (the test did not run).
    pub missing_outcomes: usize,
    /// Search nodes visited (the work counted against the cap).
    pub search_nodes: u64,
    /// With `--offset S`: the window `[S, S + W)` of the running schedule
    /// the syndrome belongs to (absent: the start-up window, or an edge
    /// list).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window_offset_s: Option<f64>,
    /// Times.
    pub timing: IdentifyTiming,
}

/// What an identification lets the user conclude, in one sentence.
pub fn conclusion(status: IdentStatus, t: usize) -> String {
    match status {
        IdentStatus::Identified => format!(
            "if at most {t} executions are faulty, the faulty ones are exactly those listed"
        ),
        IdentStatus::Ambiguous => format!(
            "if at most {t} executions are faulty, the certainly faulty ones are faulty, the undetermined ones may or may not be, and all others are fault-free"
        ),
        IdentStatus::ExceedsBound => format!("more than {t} executions are faulty"),
        IdentStatus::SearchLimit => {
            "nothing: the search cap was reached before the question was settled".to_string()
        }
    }
}

/// Builds the `identify` document.
pub fn identify_json(
    g: &DiagGraph,
    run: &IdentifyRun,
    fault_model: crate::spec::FaultModel,
) -> IdentifyJson {
    let id = &run.identification;
    IdentifyJson {
        schema: ids::IDENTIFY,
        fault_model,
        detected: id.detected,
        status: id.status,
        conclusion: conclusion(id.status, run.bound),
        faulty: names(g, &id.faulty),
        certainly_faulty: names(g, &id.certainly_faulty),
        undetermined: names(g, &id.undetermined),
        candidates: id.candidates.iter().map(|c| names(g, c)).collect(),
        candidates_truncated: id.candidates_truncated,
        bound: run.bound,
        kappa: run.kappa,
        algorithm: run.algorithm,
        missing_outcomes: id.missing,
        search_nodes: id.search_nodes,
        window_offset_s: None,
        timing: IdentifyTiming {
            identify_s: run.identify_s,
        },
    }
}

/// The `gen --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct GraphJson {
    /// `persys-plan/graph/1`.
    pub schema: &'static str,
    /// What the graph is.
    pub comment: String,
    /// Node names.
    pub nodes: Vec<String>,
    /// `[tester, tested]` pairs.
    pub edges: Vec<[String; 2]>,
}

/// Builds the `gen --json` document.
pub fn graph_json(g: &DiagGraph, comment: &str) -> GraphJson {
    let n = g.names();
    GraphJson {
        schema: ids::GRAPH,
        comment: comment.to_string(),
        nodes: n.to_vec(),
        edges: g
            .edges()
            .iter()
            .map(|&(u, v)| [n[u as usize].clone(), n[v as usize].clone()])
            .collect(),
    }
}

// ----------------------------------------------------------------- plan

/// A selected test.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct SelectedTestJson {
    /// Name.
    pub name: String,
    /// Cost.
    pub cost: f64,
    /// Kind label, if any.
    pub kind: Option<String>,
    /// Forced into the design (`required: true` or `--require`).
    pub required: bool,
}

/// The selected tests of a design.
pub fn selected_json(spec: &Spec, d: &Design) -> Vec<SelectedTestJson> {
    d.selected()
        .iter()
        .map(|&t| {
            let x = spec.test(t);
            SelectedTestJson {
                name: x.name().to_string(),
                cost: x.cost(),
                kind: x.kind().map(|k| k.as_str().to_string()),
                required: d.is_required(t),
            }
        })
        .collect()
}

/// The budget question, when `--budget` asked it.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct BudgetJson {
    /// The budget.
    pub budget: f64,
    /// `largest` (target kappa is the largest within budget, proven) or
    /// `at_least` (a larger kappa within budget is not ruled out).
    pub answer: BudgetAnswer,
    /// For `at_least`: the first target whose cost within budget is unknown.
    pub unknown_from: Option<usize>,
}

/// What HiGHS reported about the last MILP of a plan (see
/// [`MilpStats`](crate::plan::MilpStats)).
#[derive(Serialize, Debug, JsonSchema, Clone, PartialEq)]
pub struct MilpJson {
    /// HiGHS's model status: `optimal`, or the limit that stopped it
    /// (`time_limit`, ...).
    pub status: crate::plan::MilpStatus,
    /// The objective of HiGHS's incumbent, rounded to 6 decimals (`null`
    /// without one).
    pub objective: Option<f64>,
    /// HiGHS's best (dual) bound, rounded down to 6 decimals: no design
    /// reaching the target costs less, within the solver's tolerances
    /// (not recomputed; `lp_bound` is).
    pub best_bound: Option<f64>,
    /// HiGHS's relative gap `|objective - best_bound| / |objective|`
    /// (`null` when undefined, e.g. no incumbent).
    pub gap: Option<f64>,
    /// Branch-and-bound nodes of that solve.
    pub nodes: u64,
}

impl MilpJson {
    /// The figures in words, as every front end prints them.
    pub fn words(&self) -> String {
        let num = |v: Option<f64>| v.map_or("none".into(), fmt_num);
        format!(
            "status {}, objective {}, best bound {}, relative gap {}, {} branch-and-bound node{}",
            self.status,
            num(self.objective),
            num(self.best_bound),
            num(self.gap),
            self.nodes,
            if self.nodes == 1 { "" } else { "s" }
        )
    }
}

/// The JSON form of the MILP's report.
pub fn milp_json(m: &crate::plan::MilpStats) -> MilpJson {
    let finite = |v: f64| v.is_finite().then_some(v);
    let has_point = m.gap().is_finite();
    MilpJson {
        status: m.status(),
        objective: finite(m.objective()).filter(|_| has_point).map(round6),
        best_bound: finite(m.best_bound()).map(floor6),
        gap: finite(m.gap()).map(round9),
        nodes: m.nodes(),
    }
}

/// Rounds down to 6 decimals, so printing a lower bound never lifts it.
fn floor6(v: f64) -> f64 {
    let f = (v * 1e6).floor() / 1e6;
    if f == 0.0 {
        0.0
    } else {
        f
    }
}

/// The main job's document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct PlanJson {
    /// `persys-plan/plan/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// The design must stay K-diagnosable after losing any one of its
    /// tests (`--robust`).
    pub robust: bool,
    /// With `--target-rate`: the kappa the rate chose, and why.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_rate: Option<RateChoiceJson>,
    /// The design's decision delays under the target (`--delays`, or when
    /// a module has `ftti_s`): the `delays` document.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delays: Option<super::delays::DelaysJson>,
    /// With `--max-delay`: the policy the design is optimal for, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_delay_policy: Option<String>,
    /// `optimal`, `unreachable`, `time_limit` or `solver_error`.
    pub status: PlanStatus,
    /// The target kappa.
    pub target_kappa: usize,
    /// Total cost of the selected tests (`null` if unreachable).
    pub cost: Option<f64>,
    /// LP lower bound on the cost of any design reaching the target: the LP
    /// relaxation of the in-degree rows, rounded down (`null` if
    /// unreachable or the LP failed).
    pub lp_bound: Option<f64>,
    /// kappa of the selected design, recomputed (`null` if unreachable).
    pub kappa: Option<usize>,
    /// The selected tests.
    pub selected_tests: Vec<SelectedTestJson>,
    /// Solve rounds.
    pub rounds: usize,
    /// Cuts added.
    pub cuts: usize,
    /// With a design: why its kappa is not higher; unreachable: why the
    /// target cannot be reached.
    pub witness: WitnessJson,
    /// For `unreachable`, and `time_limit` without a design: the largest
    /// kappa the allowed candidates reach, all of them together.
    pub max_kappa: Option<usize>,
    /// For a robust `unreachable` whose target every allowed test together
    /// reaches: the largest kappa they keep after losing any one of them,
    /// the largest robust target (`null` when not computed: a plain plan,
    /// a target missed even without a loss, or the time limit).
    pub max_robust_kappa: Option<usize>,
    /// For a robust `unreachable` whose target every allowed test together
    /// reaches: the allowed test whose loss leaves the target unreachable;
    /// `witness` is then the pair that no remaining allowed test separates.
    pub lost_test: Option<LostTestJson>,
    /// For a robust `time_limit` without a design: how many of the allowed
    /// tests were checked for their loss before the limit struck.
    pub undecided: Option<UndecidedJson>,
    /// Nodes of the unrolled graph.
    pub nodes: usize,
    /// Edges of the unrolled graph with every candidate.
    pub candidate_edges: usize,
    /// MILP solver.
    pub solver: SolverChoice,
    /// Solver failures, joined (the exit code is then 3).
    pub solver_error: Option<String>,
    /// What HiGHS reported about the last MILP of the run (`null` when no
    /// MILP ran: target 0, unreachable, solver failure; or with CBC).
    pub milp: Option<MilpJson>,
    /// The budget question, with `--budget`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub budget: Option<BudgetJson>,
    /// Validation of the design on synthetic syndromes (unless skipped).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationJson>,
    /// With `--critical`: what losing one of the design's tests, or one
    /// outcome, does to the design's kappa.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design_critical: Option<DesignCriticalJson>,
    /// The design's kappa in every window (the candidates' for a plan
    /// without a design; specs with rates): with
    /// `--alignment every` the answer itself (the top-level `kappa` is the
    /// least, `witness`, `nodes` and `candidate_edges` are the worst
    /// window's); with `--alignment start` beside the start-up answer, when
    /// it was computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub windows: Option<WindowsJson>,
    /// Times in seconds.
    pub timing: PlanTiming,
}

/// The allowed test whose loss leaves a robust target unreachable.
#[derive(Serialize, Debug, JsonSchema)]
pub struct LostTestJson {
    /// The test.
    pub name: String,
    /// kappa of the allowed tests without it.
    pub kappa: usize,
}

/// How far a robust planner got before the time limit, when it could not
/// decide whether any design reaches the target.
#[derive(Serialize, Debug, JsonSchema)]
pub struct UndecidedJson {
    /// Allowed tests whose loss was checked.
    pub checked: usize,
    /// Allowed tests to check.
    pub total: usize,
}

fn join_errors(o: &PlanOutcome) -> Option<String> {
    let errs = o.solver_errors();
    (!errs.is_empty()).then(|| {
        errs.iter()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join("; ")
    })
}

/// Builds the main job's document.
pub fn plan_json(
    spec: &Spec,
    u: &UnrolledGraph,
    o: &PlanOutcome,
    solver: SolverChoice,
    validation: Option<&Validation>,
) -> PlanJson {
    let g = u.graph();
    let (mut max_kappa, mut max_robust_kappa, mut lost_test, mut undecided) =
        (None, None, None, None);
    let witness = match o.result() {
        PlanResult::Unreachable {
            max_kappa: k,
            lost,
            max_robust_kappa: r,
            ..
        } => {
            max_kappa = Some(k.kappa());
            max_robust_kappa = *r;
            match lost {
                Some(l) => {
                    lost_test = Some(LostTestJson {
                        name: spec.test(l.test).name().to_string(),
                        kappa: l.kappa.kappa(),
                    });
                    witness_json(g, l.kappa.witness())
                }
                None => witness_json(g, k.witness()),
            }
        }
        PlanResult::Undecided {
            max_kappa: k,
            checked,
            total,
        } => {
            max_kappa = Some(k.kappa());
            undecided = Some(UndecidedJson {
                checked: *checked,
                total: *total,
            });
            witness_json(g, k.witness())
        }
        PlanResult::Optimal { design, .. }
        | PlanResult::TimeLimit { design, .. }
        | PlanResult::SolverFailed { design, .. } => witness_json(g, design.kappa().witness()),
    };
    PlanJson {
        schema: ids::PLAN,
        fault_model: spec.fault_model(),
        robust: o.robust(),
        target_rate: None,
        delays: None,
        max_delay_policy: None,
        status: o.status(),
        target_kappa: o.target(),
        cost: o.cost().map(round6),
        lp_bound: o.lp_bound(),
        kappa: o.kappa(),
        selected_tests: o.design().map_or_else(Vec::new, |d| selected_json(spec, d)),
        rounds: o.rounds(),
        cuts: o.cuts(),
        witness,
        max_kappa,
        max_robust_kappa,
        lost_test,
        undecided,
        nodes: g.node_count(),
        candidate_edges: g.edge_count(),
        solver,
        solver_error: join_errors(o),
        milp: o.milp().map(milp_json),
        budget: None,
        validation: validation.map(validation_json),
        design_critical: None,
        windows: None,
        timing: o.timing(),
    }
}

/// The `--budget` document when a design fits: the plan document with the
/// budget answer.
pub fn budget_plan_json(
    spec: &Spec,
    u: &UnrolledGraph,
    b: &BudgetOutcome,
    budget: f64,
    solver: SolverChoice,
    validation: Option<&Validation>,
) -> Option<PlanJson> {
    let (o, answer, unknown_from) = match b {
        BudgetOutcome::Largest(o) => (o, BudgetAnswer::Largest, None),
        BudgetOutcome::AtLeast { plan, unknown_from } => {
            (plan, BudgetAnswer::AtLeast, Some(*unknown_from))
        }
        BudgetOutcome::OverBudget { .. } => return None,
    };
    let mut doc = plan_json(spec, u, o, solver, validation);
    doc.budget = Some(BudgetJson {
        budget,
        answer,
        unknown_from,
    });
    Some(doc)
}

/// The over-budget document's one status.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum OverBudget {
    /// The required tests alone cost more than the budget.
    OverBudget,
}

/// The kappa a target rate chose.
#[derive(Serialize, Clone, Copy, Debug, JsonSchema)]
pub struct RateChoiceJson {
    /// The target rate per hour.
    pub rate: f64,
    /// The smallest kappa whose rate R(kappa) is at most the target: the
    /// plan's target kappa.
    pub kappa: usize,
    /// R(kappa).
    pub rate_at_kappa: f64,
    /// R(kappa - 1), above the target (`null` for kappa 0).
    pub rate_below: Option<f64>,
}

/// The `target_rate` block of a plan.
pub fn rate_choice_json(r: crate::analysis::RateChoice) -> RateChoiceJson {
    RateChoiceJson {
        rate: r.target,
        kappa: r.kappa,
        rate_at_kappa: r.rate,
        rate_below: r.rate_below,
    }
}

/// What a budget answer establishes.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BudgetAnswer {
    /// The target kappa is the largest within the budget, proven.
    Largest,
    /// A larger kappa within the budget is not ruled out.
    AtLeast,
}

/// `--budget` when even the required tests cost more.
#[derive(Serialize, Debug, JsonSchema)]
pub struct OverBudgetJson {
    /// `persys-plan/over-budget/1`.
    pub schema: &'static str,
    /// Always `over_budget`.
    pub status: OverBudget,
    /// The budget.
    pub budget: f64,
    /// Cost of the required tests.
    pub required_cost: f64,
    /// In words.
    pub message: String,
}

/// Builds the over-budget document.
pub fn over_budget_json(budget: f64, required_cost: f64) -> OverBudgetJson {
    OverBudgetJson {
        schema: ids::OVER_BUDGET,
        status: OverBudget::OverBudget,
        budget,
        required_cost,
        message: format!(
            "the required tests alone cost {}, more than the budget {}",
            fmt_num(required_cost),
            fmt_num(budget)
        ),
    }
}

/// One row of the Pareto document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct ParetoRow {
    /// Target kappa.
    pub target_kappa: usize,
    /// Status of that target.
    pub status: PlanStatus,
    /// Minimum cost.
    pub cost: Option<f64>,
    /// LP bound (the same number `--target-kappa` reports).
    pub lp_bound: Option<f64>,
    /// kappa of the design (may exceed the target).
    pub kappa: Option<usize>,
    /// The selected tests.
    pub selected_tests: Vec<SelectedTestJson>,
    /// Rounds for this target.
    pub rounds: usize,
    /// Cuts added for this target.
    pub cuts: usize,
    /// What HiGHS reported about this target's last MILP (cuts carry over
    /// between targets, so it may differ from `--target-kappa`'s).
    pub milp: Option<MilpJson>,
    /// R(K) for this target: evaluations per hour whose window holds more
    /// than K faulty nodes (when the spec has fault probabilities).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_per_hour: Option<f64>,
}

/// Times of a Pareto sweep.
#[derive(Serialize, Debug, JsonSchema)]
pub struct ParetoTiming {
    /// The whole sweep.
    pub total_s: f64,
    /// Per target, in order.
    pub per_target_s: Vec<f64>,
}

/// The `--pareto --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct ParetoJson {
    /// `persys-plan/pareto/1`.
    pub schema: &'static str,
    /// Fault granularity: `execution` (each execution fails on its own),
    /// `module` (all of a module's executions together) or `mixed`.
    pub fault_model: crate::spec::FaultModel,
    /// Every design must stay K-diagnosable after losing any one of its
    /// tests (`--robust`).
    pub robust: bool,
    /// Spec name.
    pub name: String,
    /// Largest kappa reachable with every allowed candidate.
    pub max_kappa: usize,
    /// One row per target from 0 to `max_kappa`.
    pub pareto: Vec<ParetoRow>,
    /// MILP solver.
    pub solver: SolverChoice,
    /// Solver failures, joined, if any row had one.
    pub solver_error: Option<String>,
    /// Times in seconds.
    pub timing: ParetoTiming,
}

/// Builds the Pareto document.
pub fn pareto_json(
    spec: &Spec,
    rows: &[PlanOutcome],
    rates: Option<&[f64]>,
    solver: SolverChoice,
    total_s: f64,
) -> ParetoJson {
    let errors: Vec<String> = rows.iter().filter_map(join_errors).collect();
    ParetoJson {
        schema: ids::PARETO,
        fault_model: spec.fault_model(),
        robust: rows.first().is_some_and(PlanOutcome::robust),
        name: spec.name().to_string(),
        max_kappa: rows.len().saturating_sub(1),
        pareto: rows
            .iter()
            .map(|o| ParetoRow {
                target_kappa: o.target(),
                status: o.status(),
                cost: o.cost().map(round6),
                lp_bound: o.lp_bound(),
                kappa: o.kappa(),
                selected_tests: o.design().map_or_else(Vec::new, |d| selected_json(spec, d)),
                rounds: o.rounds(),
                cuts: o.cuts(),
                milp: o.milp().map(milp_json),
                rate_per_hour: rates.and_then(|r| r.get(o.target()).copied()),
            })
            .collect(),
        solver,
        solver_error: (!errors.is_empty()).then(|| errors.join("; ")),
        timing: ParetoTiming {
            total_s,
            per_target_s: rows.iter().map(|o| o.timing().total_s).collect(),
        },
    }
}

/// The `verify --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct VerifyJson {
    /// `persys-plan/verify/1`.
    pub schema: &'static str,
    /// The certificate file checked.
    pub certificate: String,
    /// The input it was compared with, if any.
    pub against: Option<String>,
    /// Both halves hold (and the graph is the input's).
    pub valid: bool,
    /// The certified kappa (when valid).
    pub kappa: Option<usize>,
    /// Nodes of the certified graph (when valid).
    pub nodes: Option<usize>,
    /// Edges of the certified graph (when valid).
    pub edges: Option<usize>,
    /// Nodes whose local diagnosability (`kappa_v`) the file also
    /// certifies (when valid and the file has a `local` section).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub local_nodes: Option<usize>,
    /// For a certificate over every window (`persys-plan-certificate/2`,
    /// when valid): the windows it covers; `kappa` is the least over them,
    /// `nodes` and `edges` the pair's window's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub windows: Option<usize>,
    /// For a design's certificate compared with its spec (when valid): the
    /// design's tests, whose graph the certificate's is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design_tests: Option<usize>,
    /// The first violation, in words (when invalid).
    pub violation: Option<String>,
}

/// Builds the `verify` document.
pub fn verify_json(certificate: &str, against: Option<&str>, v: &Verdict) -> VerifyJson {
    let (valid, kappa, nodes, edges, local, windows, design_tests, violation) = match v {
        Verdict::Valid {
            kappa,
            nodes,
            edges,
            local_nodes,
            windows,
            design_tests,
        } => (
            true,
            Some(*kappa),
            Some(*nodes),
            Some(*edges),
            *local_nodes,
            *windows,
            *design_tests,
            None,
        ),
        Verdict::Invalid(why) => (false, None, None, None, None, None, None, Some(why.clone())),
    };
    VerifyJson {
        schema: ids::VERIFY,
        certificate: certificate.to_string(),
        against: against.map(str::to_string),
        valid,
        kappa,
        nodes,
        edges,
        local_nodes: local,
        windows,
        design_tests,
        violation,
    }
}

/// The plan document of a main job's run for a target (not a budget):
/// the plan with what the job added (critical tests, the rate's choice,
/// the delays and their policy, the windows). Every front end renders a
/// run through this one function.
pub fn plan_run_json(
    spec: &Spec,
    u: &UnrolledGraph,
    outcome: &PlanOutcome,
    run: &crate::analysis::PlanRun,
    job: &crate::analysis::PlanJob,
) -> PlanJson {
    let mut doc = plan_json(spec, u, outcome, job.plan.solver(), run.validation.as_ref());
    doc.design_critical = run.critical.as_ref().map(design_critical_json);
    doc.target_rate = run.rate.map(rate_choice_json);
    doc.delays = run
        .delays
        .as_ref()
        .map(|d| super::delays::delays_json(spec.name(), d));
    doc.max_delay_policy = job
        .max_delay
        .then(|| crate::analysis::DEADLINE_POLICY.to_string());
    doc.windows = run
        .steady
        .as_ref()
        .map(|st| windows_json(st, run.alignment));
    doc
}
