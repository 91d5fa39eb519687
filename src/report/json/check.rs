//! The `check` documents: a spec's modules and tests, an edge list's counts.

use schemars::JsonSchema;
use serde::Serialize;

use crate::analysis::SpecWarning;
use crate::graph::DiagGraph;
use crate::report::format::round9;
use crate::spec::{Direction, Spec, Window};
use crate::unroll::UnrolledGraph;

use super::ids;
use super::windows::*;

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

impl SystemJson {
    /// The module on whose executions test `t`'s instances sit, in words:
    /// the tested module's by default (the second of `between`), the
    /// tester's with `instances: tester` (the first of `between`); beside
    /// a static module, the rated one's, whatever `instances` says.
    pub fn instances_sit_on(&self, t: &TestJson) -> String {
        let rated = |name: &str| {
            self.modules
                .iter()
                .find(|m| m.name == name)
                .is_some_and(|m| m.rate_hz.is_some())
        };
        let [first, second] = &t.modules;
        let on = match (rated(first), rated(second)) {
            (false, false) => return "one instance (both static)".into(),
            (true, false) => first,
            (false, true) => second,
            (true, true) if t.instances_at == crate::spec::Instances::Tester => first,
            (true, true) => second,
        };
        format!("{on}'s executions")
    }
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
    /// Each symmetric comparison between modules of different rates, with
    /// the instances each order of `between` gives (omitted when there is
    /// none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub between_orders: Option<Vec<BetweenOrderJson>>,
}

/// A symmetric comparison whose instances depend on the order of its two
/// modules: they sit on the second module's executions.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct BetweenOrderJson {
    /// The test.
    pub test: String,
    /// `between` as written.
    pub between: [String; 2],
    /// Instances in the start-up window as written.
    pub instances_as_written: usize,
    /// Instances with the two modules swapped.
    pub instances_swapped: usize,
}

/// The `between_orders` block of the `check` document (`None` without
/// such comparisons).
pub fn between_orders_json(
    spec: &Spec,
    orders: &[crate::unroll::BetweenOrder],
) -> Option<Vec<BetweenOrderJson>> {
    if orders.is_empty() {
        return None;
    }
    let rows = orders
        .iter()
        .map(|o| {
            let t = spec.test(o.test);
            let (a, b) = match t.direction() {
                crate::spec::Direction::Symmetric { a, b } => (a, b),
                crate::spec::Direction::OneWay { tester, tested } => (tester, tested),
            };
            BetweenOrderJson {
                test: t.name().to_string(),
                between: [
                    spec.module(a).name().to_string(),
                    spec.module(b).name().to_string(),
                ],
                instances_as_written: o.as_written,
                instances_swapped: o.swapped,
            }
        })
        .collect();
    Some(rows)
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
        between_orders: None,
    }
}

/// The `check` document of a spec with what the check job adds: every
/// window's kappa and the orders of `between`.
pub fn check_run_json(
    spec: &Spec,
    u: &UnrolledGraph,
    warnings: &[SpecWarning],
    run: &crate::analysis::CheckRun,
) -> CheckJson {
    let mut doc = check_json(spec, u, warnings);
    doc.windows = run
        .steady
        .as_ref()
        .map(|st| super::windows::windows_json(st, st.alignment));
    doc.between_orders = between_orders_json(spec, &run.between_orders);
    doc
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
