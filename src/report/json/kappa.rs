//! The `kappa --json` document: its witness, timing, local figures and criticality.

use super::ids;
use super::windows::*;
use crate::analysis::{Criticality, LocalReport};
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::{KappaAnswer, Witness};
use crate::report::format::names;
use schemars::JsonSchema;
use serde::Serialize;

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
    /// Those outcomes, as `[tester, tested]` executions (with
    /// `--critical`, when computed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub critical_outcome_pairs: Option<Vec<[String; 2]>>,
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
        critical_outcome_pairs: None,
        windows: None,
        timing,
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
    doc.critical_outcome_pairs = pairs_json(c);
}

/// The critical outcomes as `[tester, tested]` pairs.
fn pairs_json(c: &Criticality) -> Option<Vec<[String; 2]>> {
    c.critical_outcome_pairs
        .as_ref()
        .map(|p| p.iter().map(|(a, b)| [a.clone(), b.clone()]).collect())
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
    /// Those outcomes as `[tester, tested]` executions (when computed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub critical_outcome_pairs: Option<Vec<[String; 2]>>,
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
        critical_outcome_pairs: pairs_json(c),
    }
}
