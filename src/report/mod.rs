//! Renderings of results: stable JSON documents, text tables, DOT.
//!
//! JSON field names are part of the tool's interface: they are defined once
//! here as serde structs (field order is the struct order), so the same
//! inputs give byte-identical documents. Everything that measures time sits
//! under a `timing` key.

pub mod document;
pub mod dot;
pub mod evidence;
pub mod plan;
pub mod plots;

use serde::Serialize;

use crate::graph::{DiagGraph, NodeId};
use crate::kappa::KappaResult;
use crate::spec::{Direction, Spec};
use crate::unroll::UnrolledGraph;

/// Names of a list of nodes.
pub fn names(g: &DiagGraph, ids: &[NodeId]) -> Vec<String> {
    ids.iter().map(|&v| g.name(v).to_string()).collect()
}

/// `{a, b, c}` for text output, shortened past `max` names.
pub fn set_text(g: &DiagGraph, ids: &[NodeId], max: usize) -> String {
    let mut parts: Vec<String> = ids
        .iter()
        .take(max)
        .map(|&v| g.name(v).to_string())
        .collect();
    if ids.len() > max {
        parts.push(format!("… {} more", ids.len() - max));
    }
    format!("{{{}}}", parts.join(", "))
}

/// One node in the `unroll` JSON.
#[derive(Serialize)]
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

/// One edge in the `unroll` JSON.
#[derive(Serialize)]
pub struct EdgeJson {
    /// Tester node name.
    pub tester: String,
    /// Tested node name.
    pub tested: String,
    /// Names of the candidate tests producing this edge.
    pub tests: Vec<String>,
}

/// The `unroll --format json` document.
#[derive(Serialize)]
pub struct UnrollJson {
    /// Every execution in the window.
    pub nodes: Vec<NodeJson>,
    /// Every edge, with the tests that produce it.
    pub edges: Vec<EdgeJson>,
}

/// Builds the `unroll` JSON document.
pub fn unroll_json(spec: &Spec, u: &UnrolledGraph) -> UnrollJson {
    let g = u.graph();
    UnrollJson {
        nodes: u
            .nodes()
            .iter()
            .enumerate()
            .map(|(i, n)| NodeJson {
                name: g.name(NodeId(i as u32)).to_string(),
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

/// Rounds to 1e-9 so times print as 0.1, not 0.10000000000000002.
pub fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// A module line in the `check` JSON.
#[derive(Serialize, Clone)]
pub struct ModuleJson {
    /// Name.
    pub name: String,
    /// Rate in Hz (`null` = static).
    pub rate_hz: Option<f64>,
    /// Phase in seconds.
    pub phase_s: f64,
    /// Executions in the window.
    pub executions: u64,
}

/// A test line in the `check` JSON.
#[derive(Serialize, Clone)]
pub struct TestJson {
    /// Name.
    pub name: String,
    /// Kind label, if given.
    pub kind: Option<String>,
    /// `one-way` or `symmetric`.
    pub direction: &'static str,
    /// The modules (tester then tested, or the two compared).
    pub modules: [String; 2],
    /// Lag in tester executions.
    pub lag: u64,
    /// Cost.
    pub cost: f64,
    /// Whether every plan must keep it.
    pub required: bool,
    /// PMC edges this test produces in the window.
    pub instances: usize,
}

impl TestJson {
    /// `A -> B` for a one-way test, `A <-> B` for a symmetric one.
    pub fn modules_text(&self) -> String {
        let arrow = if self.direction == "symmetric" {
            "<->"
        } else {
            "->"
        };
        format!("{} {arrow} {}", self.modules[0], self.modules[1])
    }
}

/// The `check` JSON document for a spec.
#[derive(Serialize, Clone)]
pub struct CheckJson {
    /// Spec name.
    pub name: String,
    /// Window as written (`{"steps": N}` or `{"seconds": W}`).
    pub window: crate::spec::Window,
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

/// Builds the `check` document.
pub fn check_json(spec: &Spec, u: &UnrolledGraph) -> CheckJson {
    let execs = u.executions_per_module(spec.modules().len());
    let per_test = u.test_edges();
    CheckJson {
        name: spec.name().to_string(),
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
                executions: c,
            })
            .collect(),
        tests: spec
            .tests()
            .iter()
            .zip(&per_test)
            .map(|(t, edges)| {
                let (dir, a, b) = match t.direction() {
                    Direction::OneWay { tester, tested } => ("one-way", tester, tested),
                    Direction::Symmetric { a, b } => ("symmetric", a, b),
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
                }
            })
            .collect(),
        nodes: u.graph().node_count(),
        edges: u.graph().edge_count(),
    }
}

/// The witness pair in JSON.
#[derive(Serialize)]
pub struct WitnessJson {
    /// First fault set.
    pub f1: Vec<String>,
    /// Second fault set.
    pub f2: Vec<String>,
}

/// One syndrome bit in JSON.
#[derive(Serialize)]
pub struct SyndromeBit {
    /// Tester node.
    pub tester: String,
    /// Tested node.
    pub tested: String,
    /// 0 = pass, 1 = fail.
    pub outcome: u8,
}

/// Timing of a kappa run.
#[derive(Serialize)]
pub struct KappaTiming {
    /// Seconds spent reading and unrolling the input.
    pub load_s: f64,
    /// Seconds spent computing kappa.
    pub kappa_s: f64,
}

/// The `kappa --json` document.
#[derive(Serialize)]
pub struct KappaJson {
    /// Exact kappa (`null` with `--method bounds` when the bounds differ).
    pub kappa: Option<usize>,
    /// Nodes of the graph.
    pub nodes: usize,
    /// Edges of the graph.
    pub edges: usize,
    /// `flow`, `hakimi` or `bounds`.
    pub method: &'static str,
    /// Certified upper bound.
    pub upper_bound: usize,
    /// Certified lower bound.
    pub lower_bound: usize,
    /// Two fault sets that no test tells apart (flow only).
    pub witness: Option<WitnessJson>,
    /// The nodes whose local structure limits kappa.
    pub limiting_nodes: Vec<String>,
    /// The common syndrome of the witness pair (with `--show-syndrome`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub syndrome: Option<Vec<SyndromeBit>>,
    /// Wall-clock times.
    pub timing: KappaTiming,
}

/// Builds the `kappa` document.
pub fn kappa_json(
    g: &DiagGraph,
    r: &KappaResult,
    show_syndrome: bool,
    timing: KappaTiming,
) -> KappaJson {
    KappaJson {
        kappa: r.kappa,
        nodes: g.node_count(),
        edges: g.edge_count(),
        method: r.method.as_str(),
        upper_bound: r.upper_bound,
        lower_bound: r.lower_bound,
        witness: r.witness.as_ref().map(|w| WitnessJson {
            f1: names(g, &w.f1),
            f2: names(g, &w.f2),
        }),
        limiting_nodes: names(g, r.limiting_nodes()),
        syndrome: if show_syndrome {
            r.witness
                .as_ref()
                .map(|w| syndrome_bits(g, &w.common_syndrome(g)))
        } else {
            None
        },
        timing,
    }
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

/// Human-readable kappa report.
pub fn kappa_text(g: &DiagGraph, r: &KappaResult, show_syndrome: bool) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    match r.kappa {
        Some(k) => {
            let _ = writeln!(
                s,
                "kappa = {k}  (method {}; certified bounds [{}, {}])",
                r.method.as_str(),
                r.lower_bound,
                r.upper_bound
            );
            let _ = writeln!(
                s,
                "any {k} simultaneous faulty execution{} can be detected and uniquely identified",
                if k == 1 { "" } else { "s" }
            );
        }
        None => {
            let _ = writeln!(
                s,
                "kappa in [{}, {}]  (method bounds; use --method flow for the exact value)",
                r.lower_bound, r.upper_bound
            );
        }
    }
    let _ = writeln!(
        s,
        "graph: {} nodes, {} edges",
        g.node_count(),
        g.edge_count()
    );
    if let (Some(w), Some(k)) = (&r.witness, r.kappa) {
        let _ = writeln!(
            s,
            "certificate: these two fault sets produce a common syndrome, so kappa < {}:",
            k + 1
        );
        let _ = writeln!(s, "  F1 = {}", set_text(g, &w.f1, 24));
        let _ = writeln!(s, "  F2 = {}", set_text(g, &w.f2, 24));
        let value = w.set.len().div_ceil(2) + w.boundary.len();
        if w.boundary.is_empty() {
            let _ = writeln!(
                s,
                "limited by S = {}: nothing outside S tests it (ceil({}/2) = {})",
                set_text(g, &w.set, 12),
                w.set.len(),
                value
            );
        } else {
            let _ = writeln!(
                s,
                "limited by S = {}: its only testers outside S are {} (ceil({}/2) + {} = {})",
                set_text(g, &w.set, 12),
                set_text(g, &w.boundary, 12),
                w.set.len(),
                w.boundary.len(),
                value
            );
        }
        if show_syndrome {
            let _ = writeln!(s, "common syndrome (TESTER TESTED OUTCOME):");
            for b in syndrome_bits(g, &w.common_syndrome(g)) {
                let _ = writeln!(s, "{} {} {}", b.tester, b.tested, b.outcome);
            }
        }
    }
    s
}
