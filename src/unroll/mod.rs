//! Unrolling a spec over its window into a temporal diagnostic graph.
//!
//! Every execution of a module in `[0, W)` becomes one node (`module@k`, or
//! just `module` for a static module), and every instance of a candidate test
//! becomes one PMC edge (two for a symmetric test). The rules:
//!
//! * A rated module with rate `r` and phase `φ` runs at `φ + k/r` for every
//!   `k >= 0` with `φ + k/r < W`. With `window: { steps: N }`, `W` is `N`
//!   periods of the slowest rated module.
//! * A test instance is placed at every execution `j` of the tested module
//!   (for `between: [A, B]`, of `B`). With lag 0 it is paired with the
//!   tester's latest execution at or before that time; with lag `k >= 1`,
//!   with the tester execution `k` steps before that one. Instances without
//!   such a tester execution (early in the window) are dropped.
//! * With `instances: tester` the roles swap: an instance at every
//!   execution `i` of the tester (for `between: [A, B]`, of `A`), checking
//!   the tested module's latest execution at or before it (minus the lag):
//!   a consumer checking the input it used.
//! * A static tester tests every execution of the tested module; a rated
//!   tester of a static module tests it at each of its own executions.
//! * Two tests that produce the same `(tester, tested)` pair give one edge
//!   that remembers both (docs/theory.md §5 switches an edge on when any of
//!   its tests is selected).
//!
//! Times are compared with a tolerance of 1e-9 s so that 0.1 s and 3/30 s
//! are the same instant. Sizes are checked against [`Limits`] before any
//! node or edge is allocated.

use serde::Serialize;

use crate::error::{InputError, Raise, Setting};
use crate::graph::DiagGraph;
use crate::limits::Limits;
use crate::spec::{Direction, FaultKind, Instances, ModuleId, Spec, TestId, Window};

pub mod windows;

/// Time tolerance for "at or before" comparisons, in seconds.
pub(crate) const TIME_EPS: f64 = 1e-9;

/// What one node of the unrolled graph stands for.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NodeInfo {
    /// The module this execution belongs to.
    pub module: ModuleId,
    /// Execution index `k`: the execution at `phase + k / rate`, counted
    /// from time 0, so an execution has the same index (and name) in every
    /// window that holds it.
    pub index: u64,
    /// Time of the execution in seconds; `None` for a static module.
    pub time_s: Option<f64>,
}

/// A spec unrolled over its window: the graph plus where each node and edge
/// comes from.
#[derive(Clone, Debug)]
pub struct UnrolledGraph {
    graph: DiagGraph,
    nodes: Vec<NodeInfo>,
    /// CSR over edges: the tests producing edge `e` are
    /// `edge_tests[edge_test_start[e]..edge_test_start[e + 1]]`, sorted.
    edge_test_start: Vec<u32>,
    edge_tests: Vec<TestId>,
    window_s: Option<f64>,
    test_count: usize,
}

impl UnrolledGraph {
    /// The diagnostic graph with every candidate test switched on.
    pub fn graph(&self) -> &DiagGraph {
        &self.graph
    }
    /// Per-node provenance, indexed like the graph's nodes.
    pub fn nodes(&self) -> &[NodeInfo] {
        &self.nodes
    }
    /// The tests that produce edge `e` (an index into `graph().edges()`).
    pub fn edge_tests(&self, e: usize) -> &[TestId] {
        let lo = self.edge_test_start[e] as usize;
        let hi = self.edge_test_start[e + 1] as usize;
        &self.edge_tests[lo..hi]
    }
    /// Window length in seconds (`None` when every module is static).
    pub fn window_s(&self) -> Option<f64> {
        self.window_s
    }
    /// Number of candidate tests of the spec.
    pub fn test_count(&self) -> usize {
        self.test_count
    }
    /// For each test, the edges it produces (indices into `graph().edges()`).
    pub fn test_edges(&self) -> Vec<Vec<u32>> {
        let mut out = vec![Vec::new(); self.test_count];
        for e in 0..self.graph.edge_count() {
            for t in self.edge_tests(e) {
                out[t.index()].push(e as u32);
            }
        }
        out
    }
    /// For each test, the executions it tests (the heads of its edges),
    /// ascending and distinct: the only executions whose own figure the
    /// test's loss can change (docs/theory.md §12).
    pub fn tested_by_test(&self) -> Vec<Vec<u32>> {
        let edges = self.graph.edges();
        self.test_edges()
            .into_iter()
            .map(|es| {
                let mut heads: Vec<u32> = es.iter().map(|&e| edges[e as usize].1).collect();
                heads.sort_unstable();
                heads.dedup();
                heads
            })
            .collect()
    }
    /// The graph of a design: the edges produced by at least one selected
    /// test (`selected[t]` for test `t`).
    pub fn design_graph(&self, selected: &[bool]) -> DiagGraph {
        self.graph
            .edge_subgraph(|e| self.edge_tests(e).iter().any(|t| selected[t.index()]))
    }
    /// Number of executions of each module (indexed by module).
    pub fn executions_per_module(&self, module_count: usize) -> Vec<u64> {
        let mut c = vec![0u64; module_count];
        for n in &self.nodes {
            c[n.module.0 as usize] += 1;
        }
        c
    }
}

/// The window length in seconds implied by a spec (`None` if all static).
pub fn window_seconds(spec: &Spec) -> Option<f64> {
    let slowest = spec
        .modules()
        .iter()
        .filter_map(|m| m.rate_hz())
        .fold(f64::INFINITY, f64::min);
    if !slowest.is_finite() {
        return None;
    }
    Some(match spec.window() {
        Window::Steps(n) => n as f64 / slowest,
        Window::Seconds(w) => w,
    })
}

/// Number of executions of a module with `rate` and `phase` in `[0, w)`,
/// as a float so absurd windows can be rejected before casting.
fn execution_count(rate: f64, phase: f64, w: f64) -> f64 {
    let x = (w - phase) * rate;
    if x <= 0.0 {
        0.0
    } else {
        (x - TIME_EPS * rate.max(1.0)).ceil().max(0.0)
    }
}

/// Unrolls `spec` over its window.
///
/// Runs in `O(nodes + edges log edges)` time and linear memory; fails with
/// an [`InputError`] naming the limit when the unrolled graph would exceed
/// `limits`, or when a module does not run within the window.
///
/// ```
/// use persys_plan::{spec::Spec, unroll::unroll, limits::Limits};
/// let spec = Spec::from_yaml_str(r#"
/// name: multirate
/// window: { steps: 1 }
/// modules:
///   - { name: camera, rate_hz: 30 }
///   - { name: fusion, rate_hz: 10 }
/// tests:
///   - { name: fusion-judges-camera, tester: fusion, tested: camera }
/// "#, "multirate.yaml").unwrap();
/// let u = unroll(&spec, &Limits::default(), "multirate.yaml").unwrap();
/// // 3 camera frames and 1 fusion cycle in 0.1 s; fusion@0 checks all three.
/// assert_eq!(u.graph().node_count(), 4);
/// assert_eq!(u.graph().edge_count(), 3);
/// ```
pub fn unroll(spec: &Spec, limits: &Limits, origin: &str) -> Result<UnrolledGraph, InputError> {
    let w = window_seconds(spec);
    let raw = executions_over(spec, w, limits, origin)?;
    let (names, nodes, triples) = blocks(spec, raw.names, raw.nodes, raw.triples);
    Ok(assemble(spec, w, names, nodes, triples))
}

/// Every execution of a spec over `[0, span)` and every test instance
/// between them, before persistent modules are merged: what windows are
/// cut from.
pub(crate) struct Executions {
    pub(crate) names: Vec<String>,
    pub(crate) nodes: Vec<NodeInfo>,
    pub(crate) triples: Vec<(u32, u32, TestId)>,
}

/// The executions and instances of `spec` over `[0, span)` (`None`: every
/// module is static), within `limits`.
pub(crate) fn executions_over(
    spec: &Spec,
    span: Option<f64>,
    limits: &Limits,
    origin: &str,
) -> Result<Executions, InputError> {
    let counts = execution_counts(spec, span, limits, origin)?;
    let edge_bound = check_edge_bound(spec, &counts, limits, origin)?;
    let (names, nodes, first) = executions(spec, &counts);
    let triples = instances(spec, &counts, &first, edge_bound);
    Ok(Executions {
        names,
        nodes,
        triples,
    })
}

/// The window of `all` that keeps the executions with `keep[i]`: their
/// induced instances, then persistent modules merged, as an unrolled graph
/// of window length `w`. Instances whose other end is not kept are
/// dropped, never re-paired.
pub(crate) fn cut_window(
    spec: &Spec,
    w: Option<f64>,
    all: &Executions,
    keep: &[bool],
) -> UnrolledGraph {
    let mut local = vec![u32::MAX; all.nodes.len()];
    let mut names = Vec::new();
    let mut nodes = Vec::new();
    for (i, k) in keep.iter().enumerate() {
        if *k {
            local[i] = nodes.len() as u32;
            names.push(all.names[i].clone());
            nodes.push(all.nodes[i].clone());
        }
    }
    let triples = all
        .triples
        .iter()
        .filter(|(u, v, _)| keep[*u as usize] && keep[*v as usize])
        .map(|&(u, v, t)| (local[u as usize], local[v as usize], t))
        .collect();
    let (names, nodes, triples) = blocks(spec, names, nodes, triples);
    assemble(spec, w, names, nodes, triples)
}

/// Fault granularity (docs/theory.md §10): the executions of a persistent
/// module fail together, so they become one node named after the module,
/// and a test instance becomes an arc between the blocks of its ends
/// (instances inside one block vanish: they cannot tell hypotheses apart).
/// kappa of this quotient is the diagnosability at that granularity.
#[allow(clippy::type_complexity)]
fn blocks(
    spec: &Spec,
    names: Vec<String>,
    nodes: Vec<NodeInfo>,
    triples: Vec<(u32, u32, TestId)>,
) -> (Vec<String>, Vec<NodeInfo>, Vec<(u32, u32, TestId)>) {
    let persistent = |m: ModuleId| spec.module(m).fault() == FaultKind::Persistent;
    if !nodes.iter().any(|n| persistent(n.module)) {
        return (names, nodes, triples);
    }
    let mut block = vec![0u32; nodes.len()];
    let mut new_names = Vec::new();
    let mut new_nodes = Vec::new();
    let mut module_block: Vec<Option<u32>> = vec![None; spec.modules().len()];
    for (i, n) in nodes.iter().enumerate() {
        if persistent(n.module) {
            let slot = &mut module_block[n.module.index()];
            block[i] = *slot.get_or_insert_with(|| {
                new_names.push(spec.module(n.module).name().to_string());
                new_nodes.push(NodeInfo {
                    module: n.module,
                    index: 0,
                    time_s: n.time_s,
                });
                (new_nodes.len() - 1) as u32
            });
        } else {
            block[i] = new_nodes.len() as u32;
            new_names.push(names[i].clone());
            new_nodes.push(n.clone());
        }
    }
    let triples = triples
        .into_iter()
        .map(|(u, v, t)| (block[u as usize], block[v as usize], t))
        .filter(|(u, v, _)| u != v)
        .collect();
    (new_names, new_nodes, triples)
}

/// Executions per module, checked against the node limit in floating point
/// first, so a million-step window is refused before anything is allocated.
fn execution_counts(
    spec: &Spec,
    w: Option<f64>,
    limits: &Limits,
    origin: &str,
) -> Result<Vec<u64>, InputError> {
    let mut counts: Vec<u64> = Vec::with_capacity(spec.modules().len());
    let mut total = 0f64;
    for m in spec.modules() {
        let c = match (m.rate_hz(), w) {
            (Some(r), Some(w)) => execution_count(r, m.phase_s(), w),
            _ => 1.0,
        };
        if c < 1.0 {
            return Err(InputError::whole(
                origin,
                format!(
                    "module `{}` does not run within the {} s window (first execution at {} s)",
                    m.name(),
                    w.unwrap_or(0.0),
                    m.phase_s()
                ),
            )
            .with_hint("lengthen the window or reduce the module's phase"));
        }
        total += c;
        if total > limits.max_nodes as f64 {
            let requested = total.min(u128::MAX as f64) as u128;
            return Err(InputError::limit(
                origin,
                "nodes",
                requested,
                limits.max_nodes as u128,
                Raise::By(Setting::MaxNodes),
            )
            .with_hint(format!(
                "shorten the window (--steps) or lower the rates, or raise the limit with `max_nodes` = {requested}"
            )));
        }
        counts.push(c as u64);
    }
    Ok(counts)
}

/// An upper bound on edges (one, or two if symmetric, per tested
/// execution), checked against the edge limit before any edge is built.
fn check_edge_bound(
    spec: &Spec,
    counts: &[u64],
    limits: &Limits,
    origin: &str,
) -> Result<u128, InputError> {
    let mut edge_bound = 0u128;
    for t in spec.tests() {
        let (per, p, q) = match t.direction() {
            Direction::OneWay { tester, tested } => (1u128, tester, tested),
            Direction::Symmetric { a, b } => (2u128, a, b),
        };
        // Instances sit on the tested side's executions, or on the
        // tester's (`instances: tester`, or a static tested module).
        let on_tester = spec.module(q).rate_hz().is_none() || t.instances() == Instances::Tester;
        let target = if on_tester {
            counts[p.0 as usize]
        } else {
            counts[q.0 as usize]
        };
        edge_bound += per * target as u128;
    }
    if edge_bound > limits.max_edges as u128 {
        return Err(InputError::limit(
            origin,
            "edges",
            edge_bound,
            limits.max_edges as u128,
            Raise::By(Setting::MaxEdges),
        )
        .with_hint(format!(
            "shorten the window (--steps), or raise the limit with `max_edges` = {edge_bound}"
        )));
    }

    Ok(edge_bound)
}

/// One node per execution: names, node info, and each module's first node.
fn executions(spec: &Spec, counts: &[u64]) -> (Vec<String>, Vec<NodeInfo>, Vec<u32>) {
    let total: u64 = counts.iter().sum();
    let mut names = Vec::with_capacity(total as usize);
    let mut nodes = Vec::with_capacity(total as usize);
    let mut first = Vec::with_capacity(counts.len());
    for (mi, m) in spec.modules().iter().enumerate() {
        first.push(nodes.len() as u32);
        match m.rate_hz() {
            None => {
                names.push(m.name().to_string());
                nodes.push(NodeInfo {
                    module: ModuleId(mi as u32),
                    index: 0,
                    time_s: None,
                });
            }
            Some(r) => {
                // A million names: written directly, without the
                // formatting machinery (which was an eighth of a
                // million-execution unrolling).
                let mut digits = itoa::Buffer::new();
                for k in 0..counts[mi] {
                    let index = digits.format(k);
                    let mut name = String::with_capacity(m.name().len() + 1 + index.len());
                    name.push_str(m.name());
                    name.push('@');
                    name.push_str(index);
                    names.push(name);
                    nodes.push(NodeInfo {
                        module: ModuleId(mi as u32),
                        index: k,
                        time_s: Some(m.phase_s() + k as f64 / r),
                    });
                }
            }
        }
    }

    (names, nodes, first)
}

/// Latest execution of module `m` at or before time `t` (within the
/// time tolerance), of the `counts` in the window.
fn latest_at(spec: &Spec, counts: &[u64], m: ModuleId, t: f64) -> Option<u64> {
    let module = spec.module(m);
    let r = module.rate_hz()?;
    let x = (t - module.phase_s()) * r;
    if x < -TIME_EPS * r.max(1.0) {
        return None;
    }
    let k = (x + TIME_EPS * r.max(1.0)).floor().max(0.0) as u64;
    Some(k.min(counts[m.0 as usize].checked_sub(1)?))
}

/// Instances of a test between two distinct rated modules `p` (tester)
/// and `q` (tested) in the start-up window: one per execution of the
/// anchor (`q`, or `p` with `instances: tester`) whose partner exists.
fn rated_instance_count(
    spec: &Spec,
    counts: &[u64],
    p: ModuleId,
    q: ModuleId,
    lag: u64,
    at_tester: bool,
) -> usize {
    let (anchor, other) = if at_tester { (p, q) } else { (q, p) };
    let module = spec.module(anchor);
    let Some(r) = module.rate_hz() else { return 0 };
    (0..counts[anchor.0 as usize])
        .filter(|&a| {
            let ta = module.phase_s() + a as f64 / r;
            latest_at(spec, counts, other, ta).is_some_and(|o| o >= lag)
        })
        .count()
}

/// A symmetric comparison between modules of different rates, and its
/// instance count as written (`between: [a, b]`: instances on `b`'s
/// executions) and with the two modules swapped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BetweenOrder {
    /// The test.
    pub test: TestId,
    /// Instances in the start-up window as written.
    pub as_written: usize,
    /// Instances with the two modules swapped.
    pub swapped: usize,
}

/// For every symmetric comparison between two rated modules of different
/// rates, the instances each order of `between` gives in the start-up
/// window (the pairing rule anchors instances on one module's
/// executions, so the order can change them; docs/spec.md).
pub fn between_orders(
    spec: &Spec,
    limits: &Limits,
    origin: &str,
) -> Result<Vec<BetweenOrder>, InputError> {
    let counts = execution_counts(spec, window_seconds(spec), limits, origin)?;
    let mut out = Vec::new();
    for (ti, t) in spec.tests().iter().enumerate() {
        let Direction::Symmetric { a, b } = t.direction() else {
            continue;
        };
        let (ra, rb) = (spec.module(a).rate_hz(), spec.module(b).rate_hz());
        let (Some(ra), Some(rb)) = (ra, rb) else {
            continue;
        };
        if a == b || ra == rb {
            continue;
        }
        let at_tester = t.instances() == Instances::Tester;
        out.push(BetweenOrder {
            test: TestId(ti as u32),
            as_written: rated_instance_count(spec, &counts, a, b, t.lag(), at_tester),
            swapped: rated_instance_count(spec, &counts, b, a, t.lag(), at_tester),
        });
    }
    Ok(out)
}

/// Every test instance as `(tester, tested, test)`, by the pairing rules
/// (docs/theory.md §4).
fn instances(
    spec: &Spec,
    counts: &[u64],
    first: &[u32],
    edge_bound: u128,
) -> Vec<(u32, u32, TestId)> {
    let latest = |m: ModuleId, t: f64| latest_at(spec, counts, m, t);

    let mut triples: Vec<(u32, u32, TestId)> = Vec::with_capacity(edge_bound as usize);
    for (ti, t) in spec.tests().iter().enumerate() {
        let tid = TestId(ti as u32);
        let (p, q, sym) = match t.direction() {
            Direction::OneWay { tester, tested } => (tester, tested, false),
            Direction::Symmetric { a, b } => (a, b, true),
        };
        let mut push = |u: u32, v: u32| {
            triples.push((u, v, tid));
            if sym {
                triples.push((v, u, tid));
            }
        };
        let (mp, mq) = (spec.module(p), spec.module(q));
        match (mp.rate_hz(), mq.rate_hz()) {
            (_, None) => {
                // Static tested module (lag is 0, validated): every
                // execution of the tester checks it.
                for i in 0..counts[p.0 as usize] {
                    let u = first[p.0 as usize] + i as u32;
                    let v = first[q.0 as usize];
                    if u != v {
                        push(u, v);
                    }
                }
            }
            (None, Some(_)) => {
                for j in 0..counts[q.0 as usize] {
                    push(first[p.0 as usize], first[q.0 as usize] + j as u32);
                }
            }
            (Some(rp), Some(rq)) => {
                // Instances sit on the anchor's executions and pair with
                // the other module's latest execution at or before them,
                // minus the lag: the tested module by default, the tester
                // with `instances: tester`.
                let at_tester = t.instances() == Instances::Tester;
                let (anchor, other, r) = if at_tester { (p, q, rp) } else { (q, p, rq) };
                let phase = spec.module(anchor).phase_s();
                for a in 0..counts[anchor.0 as usize] {
                    let ta = phase + a as f64 / r;
                    let Some(o) = latest(other, ta) else { continue };
                    let Some(o) = o.checked_sub(t.lag()) else {
                        continue;
                    };
                    let (i, j) = if at_tester { (a, o) } else { (o, a) };
                    let u = first[p.0 as usize] + i as u32;
                    let v = first[q.0 as usize] + j as u32;
                    // Same module with lag 0 is rejected by validation; a
                    // lagged self-test never pairs an execution with itself.
                    if u != v {
                        push(u, v);
                    }
                }
            }
        }
    }
    triples
}

/// The instances in `(tester, tested, test)` order: a counting pass by
/// tester (one bucket per execution), then each small bucket sorted. On a
/// million-execution window this is a pass over the instances where a
/// comparison sort was most of the unrolling; the order is the same.
fn sort_by_tester(n: usize, triples: Vec<(u32, u32, TestId)>) -> Vec<(u32, u32, TestId)> {
    let mut start = vec![0usize; n + 1];
    for &(u, _, _) in &triples {
        start[u as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut next = start.clone();
    let mut out = vec![(0u32, 0u32, TestId(0)); triples.len()];
    for t in triples {
        let slot = &mut next[t.0 as usize];
        out[*slot] = t;
        *slot += 1;
    }
    for u in 0..n {
        out[start[u]..start[u + 1]].sort_unstable();
    }
    out
}

/// Merges instances into edges that remember their tests.
fn assemble(
    spec: &Spec,
    w: Option<f64>,
    names: Vec<String>,
    nodes: Vec<NodeInfo>,
    triples: Vec<(u32, u32, TestId)>,
) -> UnrolledGraph {
    // A window cut from a sorted long unrolling arrives sorted (its nodes
    // keep their order when renumbered): one pass instead of a sort.
    let mut triples = if triples.is_sorted() {
        triples
    } else {
        sort_by_tester(names.len(), triples)
    };
    triples.dedup();
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(triples.len());
    let mut edge_test_start = Vec::with_capacity(triples.len() + 1);
    let mut edge_tests = Vec::with_capacity(triples.len());
    for &(u, v, t) in &triples {
        if edges.last() != Some(&(u, v)) {
            edges.push((u, v));
            edge_test_start.push(edge_tests.len() as u32);
        }
        edge_tests.push(t);
    }
    edge_test_start.push(edge_tests.len() as u32);
    let graph = DiagGraph::from_sorted_unique(std::sync::Arc::new(names), edges);
    UnrolledGraph {
        graph,
        nodes,
        edge_test_start,
        edge_tests,
        window_s: w,
        test_count: spec.tests().len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(yaml: &str) -> Spec {
        Spec::from_yaml_str(yaml, "test.yaml").unwrap()
    }

    fn edges(u: &UnrolledGraph) -> Vec<(String, String)> {
        let g = u.graph();
        g.edges()
            .iter()
            .map(|&(a, b)| {
                (
                    g.name(crate::graph::NodeId(a)).to_string(),
                    g.name(crate::graph::NodeId(b)).to_string(),
                )
            })
            .collect()
    }

    fn pair(a: &str, b: &str) -> (String, String) {
        (a.to_string(), b.to_string())
    }

    #[test]
    fn multirate_pairs_with_latest_tester_execution() {
        // Camera 30 Hz, fusion 10 Hz over 2 steps (0.2 s): 6 frames, 2 cycles.
        let s = spec(
            "name: m\nwindow: { steps: 2 }\nmodules:\n  - { name: camera, rate_hz: 30 }\n  - { name: fusion, rate_hz: 10 }\ntests:\n  - { name: c-judges-f, tester: camera, tested: fusion }\n  - { name: f-judges-c, tester: fusion, tested: camera }\n",
        );
        let u = unroll(&s, &Limits::default(), "t").unwrap();
        assert_eq!(u.graph().node_count(), 8);
        let e = edges(&u);
        // fusion@1 at 0.1 s is judged by camera@3 (0.1 s, same instant up
        // to rounding); fusion@0 by camera@0.
        assert!(e.contains(&pair("camera@0", "fusion@0")));
        assert!(e.contains(&pair("camera@3", "fusion@1")));
        // Each camera frame is judged by the latest fusion cycle.
        for k in 0..3 {
            assert!(e.contains(&pair("fusion@0", &format!("camera@{k}"))));
        }
        for k in 3..6 {
            assert!(e.contains(&pair("fusion@1", &format!("camera@{k}"))));
        }
        assert_eq!(e.len(), 2 + 6);
    }

    #[test]
    fn lag_pairs_with_earlier_executions_and_drops_early_ones() {
        let s = spec(
            "name: l\nwindow: { steps: 4 }\nmodules:\n  - { name: a, rate_hz: 10 }\ntests:\n  - { name: t2, tester: a, tested: a, lag: 2 }\n",
        );
        let u = unroll(&s, &Limits::default(), "t").unwrap();
        assert_eq!(edges(&u), vec![pair("a@0", "a@2"), pair("a@1", "a@3")]);
    }

    #[test]
    fn cross_module_lag_counts_tester_executions() {
        // Tester at 20 Hz, tested at 10 Hz: for b@1 (0.1 s) the latest a is
        // a@2; lag 1 gives a@1.
        let s = spec(
            "name: x\nwindow: { steps: 2 }\nmodules:\n  - { name: a, rate_hz: 20 }\n  - { name: b, rate_hz: 10 }\ntests:\n  - { name: t, tester: a, tested: b, lag: 1 }\n",
        );
        let u = unroll(&s, &Limits::default(), "t").unwrap();
        assert_eq!(edges(&u), vec![pair("a@1", "b@1")]);
    }

    #[test]
    fn phase_shifts_pairing() {
        // b runs at 0.05, 0.15; a at 0.0, 0.1: b@k is paired with a@k.
        let s = spec(
            "name: p\nwindow: { steps: 2 }\nmodules:\n  - { name: a, rate_hz: 10 }\n  - { name: b, rate_hz: 10, phase_s: 0.05 }\ntests:\n  - { name: t, tester: b, tested: a }\n  - { name: r, tester: a, tested: b }\n",
        );
        let u = unroll(&s, &Limits::default(), "t").unwrap();
        let e = edges(&u);
        // a@0 at 0.0 has no b at or before it; a@1 is judged by b@0.
        assert!(e.contains(&pair("b@0", "a@1")));
        assert!(!e.iter().any(|(_, t)| t == "a@0"));
        assert!(e.contains(&pair("a@0", "b@0")));
        assert!(e.contains(&pair("a@1", "b@1")));
        assert_eq!(e.len(), 3);
    }

    #[test]
    fn symmetric_tests_give_two_edges_and_shared_edges_merge() {
        let s = spec(
            "name: s\nwindow: { steps: 1 }\nmodules:\n  - { name: a, rate_hz: 10 }\n  - { name: b, rate_hz: 10 }\ntests:\n  - { name: ab, between: [a, b] }\n  - { name: a-judges-b, tester: a, tested: b }\n",
        );
        let u = unroll(&s, &Limits::default(), "t").unwrap();
        assert_eq!(edges(&u), vec![pair("a@0", "b@0"), pair("b@0", "a@0")]);
        let e = u
            .graph()
            .edge_index(crate::graph::NodeId(0), crate::graph::NodeId(1))
            .unwrap();
        assert_eq!(u.edge_tests(e), &[TestId(0), TestId(1)]);
        assert_eq!(u.test_edges()[0].len(), 2);
    }

    #[test]
    fn static_modules_are_single_nodes() {
        let s = spec(
            "name: st\nwindow: { steps: 3 }\nmodules:\n  - { name: map }\n  - { name: lidar, rate_hz: 10 }\ntests:\n  - { name: map-judges-lidar, tester: map, tested: lidar }\n  - { name: lidar-judges-map, tester: lidar, tested: map }\n",
        );
        let u = unroll(&s, &Limits::default(), "t").unwrap();
        assert_eq!(u.graph().node_count(), 4);
        assert_eq!(u.graph().name(crate::graph::NodeId(0)), "map");
        assert_eq!(u.nodes()[0].time_s, None);
        assert_eq!(u.graph().edge_count(), 6);
    }

    #[test]
    fn seconds_window_and_tolerance() {
        // 0.3 s at 10 Hz is exactly 3 executions despite 0.3*10 rounding.
        let s = spec("name: w\nwindow: { seconds: 0.3 }\nmodules:\n  - { name: a, rate_hz: 10 }\n");
        assert_eq!(
            unroll(&s, &Limits::default(), "t")
                .unwrap()
                .graph()
                .node_count(),
            3
        );
        let s = spec("name: w\nwindow: { steps: 7 }\nmodules:\n  - { name: a, rate_hz: 30 }\n  - { name: b, rate_hz: 3 }\n");
        assert_eq!(
            unroll(&s, &Limits::default(), "t")
                .unwrap()
                .graph()
                .node_count(),
            70 + 7
        );
    }

    #[test]
    fn limits_are_enforced_before_allocation() {
        let s = spec("name: big\nwindow: { steps: 1000000 }\nmodules:\n  - { name: a, rate_hz: 10 }\n  - { name: b, rate_hz: 1000 }\n");
        let e = unroll(&s, &Limits::default(), "big.yaml").unwrap_err();
        // The library names the field; the command line, the flag.
        assert!(e.to_string().contains("`max_nodes` = "), "{e}");
        let cli = e.render(crate::error::Front::Cli);
        assert!(cli.contains("raise the limit with --max-nodes "), "{cli}");
        assert!(!cli.contains("max_nodes"), "{cli}");
        let small = Limits {
            max_nodes: 100,
            max_edges: 3,
        };
        let s = spec("name: e\nwindow: { steps: 4 }\nmodules:\n  - { name: a, rate_hz: 10 }\ntests:\n  - { name: t, between: [a, a], lag: 1 }\n");
        let e = unroll(&s, &small, "e.yaml").unwrap_err();
        assert!(e.to_string().contains("`max_edges` = "), "{e}");
        let cli = e.render(crate::error::Front::Cli);
        assert!(cli.contains("--max-edges "), "{cli}");
    }

    #[test]
    fn instances_at_the_tester_check_the_input_it_used() {
        let yaml = |rule: &str| {
            format!(
                "name: t\nwindow: {{ steps: 3 }}\nmodules:\n  - {{ name: camera, rate_hz: 30 }}\n  - {{ name: detector, rate_hz: 30, phase_s: 0.015 }}\ntests:\n  - {{ name: d, tester: detector, tested: camera{rule} }}\n"
            )
        };
        // Default: each camera frame is checked by the latest detector run
        // at or before it, which ran before the frame existed.
        let u = unroll(&spec(&yaml("")), &Limits::default(), "t").unwrap();
        assert_eq!(
            edges(&u),
            vec![
                pair("detector@0", "camera@1"),
                pair("detector@1", "camera@2")
            ]
        );
        // At the tester: each detector run checks the frame it consumed.
        let u = unroll(&spec(&yaml(", instances: tester")), &Limits::default(), "t").unwrap();
        assert_eq!(
            edges(&u),
            vec![
                pair("detector@0", "camera@0"),
                pair("detector@1", "camera@1"),
                pair("detector@2", "camera@2")
            ]
        );
        // A lag counts back from that frame.
        let u = unroll(
            &spec(&yaml(", instances: tester, lag: 1")),
            &Limits::default(),
            "t",
        )
        .unwrap();
        assert_eq!(
            edges(&u),
            vec![
                pair("detector@1", "camera@0"),
                pair("detector@2", "camera@1")
            ]
        );
    }
}
