//! The questions an architecture review asks of a loaded spec: where the
//! design is weak (local diagnosability per execution and per module,
//! docs/theory.md §11) and what the loss of one test or one outcome costs
//! (docs/theory.md §12).

use rayon::prelude::*;

use super::certify::certified_kappa;
use super::error::AnalysisError;
use super::load::{Loaded, LoadedSpec};
use crate::graph::{NodeId, NodeSet};
use crate::kappa::kappa_after_losses;
use crate::kappa::local::{local_kappas, LocalKappa};
use crate::spec::Spec;
use crate::unroll::UnrolledGraph;

/// Most edges for which `kappa_one_outcome_missing` is computed (a bounded
/// search per edge into an execution within one of the bound, docs/theory.md
/// §12); above it the figure is left out and the output says so.
pub const CRITICAL_MAX_EDGES: usize = 20_000_000;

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
    pub witness: NodeSet,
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
    let modules = loaded
        .spec_and_graph()
        .map_or_else(Vec::new, |(spec, u)| module_minima(spec, u, &nodes));
    LocalReport { nodes, modules }
}

/// `kappa_M` of every module from the nodes' local figures (indexed like
/// `u`'s nodes), weakest first, ties in spec order.
pub(crate) fn module_minima(
    spec: &Spec,
    u: &UnrolledGraph,
    local: &[LocalKappa],
) -> Vec<ModuleLocal> {
    let mut best: Vec<Option<usize>> = vec![None; spec.modules().len()];
    for (i, info) in u.nodes().iter().enumerate() {
        let m = info.module.index();
        if best[m].is_none_or(|b| local[i].kappa < local[b].kappa) {
            best[m] = Some(i);
        }
    }
    let mut modules: Vec<ModuleLocal> = best
        .iter()
        .enumerate()
        .filter_map(|(m, b)| b.map(|i| (m, i)))
        .map(|(m, i)| ModuleLocal {
            module: spec.modules()[m].name().to_string(),
            kappa: local[i].kappa,
            node: NodeId(i as u32),
            witness: local[i].witness.clone(),
        })
        .collect();
    modules.sort_by_key(|m| m.kappa);
    modules
}

/// kappa of the design `sel` of `u` without each test of `tests` in turn
/// (in the order of `tests`). One kappa of the design, then per lost test
/// a search from the heads of the edges it alone produces, on the design's
/// graph with those edges left out ([`kappa_after_losses`]).
pub(crate) fn kappa_without_each(u: &UnrolledGraph, sel: &[bool], tests: &[usize]) -> Vec<usize> {
    let (design, removed) = u.design_losses(sel);
    let full = crate::kappa::kappa(&design).map_or(0, |r| r.kappa());
    without_each(&design, removed, tests, full)
}

/// kappa of `kappa`-diagnosable `design` without each test of `tests`,
/// `removed[k]` the edges losing test `k` removes.
fn without_each(
    design: &crate::graph::DiagGraph,
    removed: Vec<Vec<u32>>,
    tests: &[usize],
    kappa: usize,
) -> Vec<usize> {
    // Every test in order (as `--critical` asks): the lists as they are,
    // not a copy of each edge of the window.
    let losses: Vec<Vec<u32>> = if tests.iter().copied().eq(0..removed.len()) {
        removed
    } else {
        tests.iter().map(|&k| removed[k].clone()).collect()
    };
    kappa_after_losses(design, kappa, &losses)
}

/// The edges of `g` whose loss leaves it not `kappa`-diagnosable, in edge
/// order.
fn critical_edges(g: &crate::graph::DiagGraph, kappa: usize) -> Vec<usize> {
    crate::kappa::flow::critical_edges(g, kappa)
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
    /// Those outcomes as `(tester, tested)` executions, sorted (when
    /// computed).
    pub critical_outcome_pairs: Option<Vec<(String, String)>>,
}

/// Test-level and instance-level criticality of the loaded graph.
pub fn criticality(loaded: &Loaded) -> Result<Criticality, AnalysisError> {
    let g = loaded.graph();
    let kappa = certified_kappa(g)?.kappa();
    let mut critical_tests = Vec::new();
    let mut one_test = None;
    if let Some((spec, u)) = loaded.spec_and_graph() {
        let t = spec.tests().len();
        let all: Vec<usize> = (0..t).collect();
        let (design, removed) = u.design_losses(&vec![true; t]);
        // The design of every test is the graph itself unless an edge
        // has no test (a spec's unrolled edges all have one), so its
        // kappa is the one just certified.
        let full = match &design {
            std::borrow::Cow::Borrowed(_) => kappa,
            std::borrow::Cow::Owned(d) => crate::kappa::kappa(d).map_or(0, |r| r.kappa()),
        };
        let without = without_each(&design, removed, &all, full);
        for (k, &w) in without.iter().enumerate() {
            if w < kappa {
                critical_tests.push((spec.tests()[k].name().to_string(), w));
            }
        }
        one_test = without.iter().copied().min();
    }
    let (one_outcome, pairs) = if g.edge_count() <= CRITICAL_MAX_EDGES {
        let mut pairs: Vec<(String, String)> = critical_edges(g, kappa)
            .into_iter()
            .map(|e| {
                let (a, b) = g.edges()[e];
                (g.name(NodeId(a)).to_string(), g.name(NodeId(b)).to_string())
            })
            .collect();
        pairs.sort();
        // One edge changes every |∂S| by at most one, so kappa drops by at
        // most one (docs/theory.md §12).
        (Some(kappa - usize::from(!pairs.is_empty())), Some(pairs))
    } else {
        (None, None)
    };
    Ok(Criticality {
        kappa,
        critical_tests,
        kappa_one_test_lost: one_test,
        kappa_one_outcome_missing: one_outcome,
        critical_outcomes: pairs.as_ref().map(Vec::len),
        critical_outcome_pairs: pairs,
    })
}

/// [`criticality`] of a plan's design: the design exported as a spec (the
/// loaded spec's window and fault kinds, only the design's tests) and
/// loaded again, so "a test" means one of the design's tests and kappa is
/// the design's.
pub fn design_criticality(
    loaded: &LoadedSpec,
    design: &crate::plan::Design,
    settings: &crate::plan::PlanSettings,
) -> Result<Criticality, AnalysisError> {
    let yaml = super::planning::export_design(loaded, design, settings);
    let origin = format!("{} (design)", loaded.source().origin());
    let design_loaded = Loaded::spec_bytes(yaml.into_bytes(), &origin, None, loaded.limits())?;
    criticality(&design_loaded)
}

/// [`criticality`] over every window of `set` (docs/theory.md §13): kappa
/// is the least over the windows; a test is critical when kappa over every
/// window without it is lower; an outcome (a test instance, named by its
/// two executions, shared by every window that holds both) is critical
/// when some window without it falls below kappa. Outcomes are checked
/// while the windows hold at most [`CRITICAL_MAX_EDGES`] edges in all.
pub fn criticality_windows(
    spec: &Spec,
    set: &crate::unroll::windows::WindowSet,
) -> Result<Criticality, AnalysisError> {
    let graphs: Vec<&UnrolledGraph> = set.windows.iter().map(|w| &w.unrolled).collect();
    let per_window: Vec<usize> = graphs
        .par_iter()
        .map(|u| certified_kappa(u.graph()).map(|k| k.kappa()))
        .collect::<Result<_, _>>()?;
    let kappa = per_window.iter().copied().min().unwrap_or(0);
    let t = spec.tests().len();
    // Each window's graph holds every test, so a loss is searched on it
    // in place, from the heads of the edges the test alone produces.
    let all: Vec<usize> = (0..t).collect();
    let mut without = vec![kappa; t];
    for (u, &kw) in graphs.iter().zip(&per_window) {
        let (design, removed) = u.design_losses(&vec![true; t]);
        for (m, k) in without
            .iter_mut()
            .zip(without_each(&design, removed, &all, kw))
        {
            *m = (*m).min(k);
        }
    }
    let critical_tests = (0..t)
        .filter(|&k| without[k] < kappa)
        .map(|k| (spec.tests()[k].name().to_string(), without[k]))
        .collect();
    let one_test = without.iter().copied().min();
    let total: usize = graphs.iter().map(|u| u.graph().edge_count()).sum();
    let (one_outcome, pairs) = if total <= CRITICAL_MAX_EDGES {
        let mut critical: std::collections::BTreeSet<(String, String)> = Default::default();
        for u in &graphs {
            let g = u.graph();
            for e in critical_edges(g, kappa) {
                let (a, b) = g.edges()[e];
                critical.insert((g.name(NodeId(a)).to_string(), g.name(NodeId(b)).to_string()));
            }
        }
        // One missing outcome lowers each window's kappa by at most one.
        (
            Some(kappa - usize::from(!critical.is_empty())),
            Some(critical.into_iter().collect::<Vec<_>>()),
        )
    } else {
        (None, None)
    };
    Ok(Criticality {
        kappa,
        critical_tests,
        kappa_one_test_lost: one_test,
        kappa_one_outcome_missing: one_outcome,
        critical_outcomes: pairs.as_ref().map(Vec::len),
        critical_outcome_pairs: pairs,
    })
}

/// [`criticality`] of the loaded input over the windows of `set` (every
/// window), or of its start-up window (`None`).
pub fn criticality_in(
    loaded: &Loaded,
    set: Option<&crate::unroll::windows::WindowSet>,
) -> Result<Criticality, AnalysisError> {
    match (set, loaded.spec()) {
        (Some(set), Some(spec)) => criticality_windows(spec, set),
        _ => criticality(loaded),
    }
}

/// [`design_criticality`] over every window (`windows`: the settings the
/// plan's windows were enumerated with), or of the start-up window
/// (`None`).
pub fn design_criticality_in(
    loaded: &LoadedSpec,
    design: &crate::plan::Design,
    settings: &crate::plan::PlanSettings,
    windows: Option<&crate::unroll::windows::WindowSettings>,
) -> Result<Criticality, AnalysisError> {
    let Some(w) = windows else {
        return design_criticality(loaded, design, settings);
    };
    let yaml = super::planning::export_design(loaded, design, settings);
    let origin = format!("{} (design)", loaded.source().origin());
    let design_loaded = Loaded::spec_bytes(yaml.into_bytes(), &origin, None, loaded.limits())?;
    let set = super::windows::loaded_windows(&design_loaded, w)?;
    criticality_in(&design_loaded, set.as_ref())
}

/// [`local_diagnosability`] over every window of `set` (docs/theory.md
/// §13): each execution's `kappa_v` is the least over the windows that
/// hold it (with the set that limits it there), each module's the least
/// over its executions. The returned graph names every execution of the
/// windows once (by module, then execution index), without edges: the
/// report's node ids refer to it.
pub fn local_diagnosability_windows(
    spec: &Spec,
    set: &crate::unroll::windows::WindowSet,
) -> Result<(crate::graph::DiagGraph, LocalReport), AnalysisError> {
    use std::collections::BTreeMap;
    let per_window: Vec<Vec<LocalKappa>> = set
        .windows
        .par_iter()
        .map(|w| local_kappas(w.unrolled.graph()))
        .collect();
    // Every execution once, by (module, index): its best (least) figure
    // and the window's witness, by name.
    let mut best: BTreeMap<(usize, u32), (String, usize, Vec<String>)> = BTreeMap::new();
    for (w, locals) in set.windows.iter().zip(&per_window) {
        let g = w.unrolled.graph();
        for (i, (info, l)) in w.unrolled.nodes().iter().zip(locals).enumerate() {
            let key = (info.module.index(), info.index);
            let better = best.get(&key).is_none_or(|(_, k, _)| l.kappa < *k);
            if better {
                let witness = l.witness.iter().map(|&v| g.name(v).to_string()).collect();
                best.insert(
                    key,
                    (g.name(NodeId(i as u32)).to_string(), l.kappa, witness),
                );
            }
        }
    }
    let names: Vec<String> = best.values().map(|(n, _, _)| n.clone()).collect();
    let id: std::collections::HashMap<&str, u32> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i as u32))
        .collect();
    let nodes: Vec<LocalKappa> = best
        .values()
        .map(|(_, k, witness)| LocalKappa {
            kappa: *k,
            witness: witness
                .iter()
                .filter_map(|n| id.get(n.as_str()))
                .map(|&i| NodeId(i))
                .collect(),
        })
        .collect();
    let mut modules: Vec<ModuleLocal> = Vec::new();
    for (i, ((m, _), _)) in best.iter().enumerate() {
        match modules.last_mut() {
            Some(last) if last.module == spec.modules()[*m].name() => {
                if nodes[i].kappa < last.kappa {
                    *last = ModuleLocal {
                        module: last.module.clone(),
                        kappa: nodes[i].kappa,
                        node: NodeId(i as u32),
                        witness: nodes[i].witness.clone(),
                    };
                }
            }
            _ => modules.push(ModuleLocal {
                module: spec.modules()[*m].name().to_string(),
                kappa: nodes[i].kappa,
                node: NodeId(i as u32),
                witness: nodes[i].witness.clone(),
            }),
        }
    }
    modules.sort_by_key(|m| m.kappa);
    // The names are distinct (one per execution), so this cannot fail.
    let graph = crate::graph::DiagGraph::from_edges(names, std::iter::empty())
        .map_err(|e| AnalysisError::Internal(format!("the executions of the windows: {e}")))?;
    Ok((graph, LocalReport { nodes, modules }))
}
