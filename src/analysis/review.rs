//! The questions an architecture review asks of a loaded spec: where the
//! design is weak (local diagnosability per execution and per module,
//! docs/theory.md §11) and what the loss of one test or one outcome costs
//! (docs/theory.md §12).

use rayon::prelude::*;

use super::certify::certified_kappa;
use super::error::AnalysisError;
use super::load::Loaded;
use crate::graph::NodeId;
use crate::kappa::is_diagnosable;
use crate::kappa::local::{local_kappas, LocalKappa};

/// Most edges for which `kappa_one_outcome_missing` is computed (one
/// diagnosability check per edge); above it the figure is left out and
/// the output says so.
pub const CRITICAL_MAX_EDGES: usize = 50_000;

/// A module's local diagnosability: the least over its executions.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModuleLocal {
    /// Module name.
    pub module: String,
    /// `kappa_M`.
    pub kappa: usize,
    /// The execution that limits it.
    pub node: NodeId,
    /// The set that limits that execution.
    pub witness: Vec<NodeId>,
}

/// Local diagnosability of every node and every module.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocalReport {
    /// Per node, in node order.
    pub nodes: Vec<LocalKappa>,
    /// Per module, weakest first (ties in spec order); empty for an edge
    /// list.
    pub modules: Vec<ModuleLocal>,
}

/// `kappa_v` for every node of the loaded graph and `kappa_M` for every
/// module of a spec.
pub fn local_diagnosability(loaded: &Loaded) -> LocalReport {
    let g = loaded.graph();
    let nodes = local_kappas(g);
    let mut modules = Vec::new();
    if let Some((spec, u)) = loaded.spec_and_graph() {
        let mut best: Vec<Option<usize>> = vec![None; spec.modules().len()];
        for (i, info) in u.nodes().iter().enumerate() {
            let m = info.module.index();
            if best[m].is_none_or(|b| nodes[i].kappa < nodes[b].kappa) {
                best[m] = Some(i);
            }
        }
        for (m, b) in best.iter().enumerate() {
            if let Some(i) = *b {
                modules.push(ModuleLocal {
                    module: spec.modules()[m].name().to_string(),
                    kappa: nodes[i].kappa,
                    node: NodeId(i as u32),
                    witness: nodes[i].witness.clone(),
                });
            }
        }
        modules.sort_by_key(|m| m.kappa);
    }
    LocalReport { nodes, modules }
}

/// What losing one test, or one outcome, costs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Criticality {
    /// kappa with every test.
    pub kappa: usize,
    /// The tests whose loss lowers kappa, with kappa without them, in spec
    /// order.
    pub critical_tests: Vec<(String, usize)>,
    /// kappa when any one test is lost (the worst case); `None` without
    /// tests.
    pub kappa_one_test_lost: Option<usize>,
    /// kappa when any one outcome (edge) is missing; `None` above
    /// [`CRITICAL_MAX_EDGES`].
    pub kappa_one_outcome_missing: Option<usize>,
    /// Edges whose loss lowers kappa (when computed).
    pub critical_outcomes: Option<usize>,
}

/// Test-level and instance-level criticality of the loaded graph.
pub fn criticality(loaded: &Loaded) -> Result<Criticality, AnalysisError> {
    let g = loaded.graph();
    let kappa = certified_kappa(g)?.kappa();
    let mut critical_tests = Vec::new();
    let mut one_test = None;
    if let Some((spec, u)) = loaded.spec_and_graph() {
        let t = spec.tests().len();
        let without: Vec<usize> = (0..t)
            .into_par_iter()
            .map(|k| {
                let mut sel = vec![true; t];
                sel[k] = false;
                let d = u.design_graph(&sel);
                // Losing a test never raises kappa, and lowers it by at
                // most the test's edges into one set; checking `kappa - 1`
                // and below is enough, but the exact value is cheap.
                crate::kappa::kappa(&d).map_or(0, |r| r.kappa())
            })
            .collect();
        for (k, &w) in without.iter().enumerate() {
            if w < kappa {
                critical_tests.push((spec.tests()[k].name().to_string(), w));
            }
        }
        one_test = without.iter().copied().min();
    }
    let (one_outcome, critical_outcomes) = if g.edge_count() <= CRITICAL_MAX_EDGES {
        let critical = (0..g.edge_count())
            .into_par_iter()
            .filter(|&e| kappa > 0 && !is_diagnosable(&g.edge_subgraph(|i| i != e), kappa))
            .count();
        // One edge changes every |∂S| by at most one, so kappa drops by at
        // most one (docs/theory.md §12).
        (Some(kappa - usize::from(critical > 0)), Some(critical))
    } else {
        (None, None)
    };
    Ok(Criticality {
        kappa,
        critical_tests,
        kappa_one_test_lost: one_test,
        kappa_one_outcome_missing: one_outcome,
        critical_outcomes,
    })
}
