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

use std::borrow::Cow;

use serde::Serialize;

use crate::error::{InputError, Raise, Setting};
use crate::graph::{DiagGraph, Names};
use crate::limits::{index32, raise_clause, Limits};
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
    /// window that holds it. Every window the tool cuts lies within the
    /// first hyperperiod and one window, an unrolling held to the node
    /// limit, so `k` is below [`Limits::MAX_LIMIT`] (as a `u32` it keeps
    /// the record at 24 bytes: a million records take 8 MB less).
    pub index: u32,
    /// Time of the execution in seconds; `None` for a static module.
    pub time_s: Option<f64>,
}

/// A spec unrolled over its window: the graph plus where each node and edge
/// comes from.
#[derive(Clone, Debug)]
pub struct UnrolledGraph {
    graph: DiagGraph,
    nodes: Vec<NodeInfo>,
    /// The tests producing each edge, sorted.
    tests: EdgeTestTable,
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
        self.tests.of(e)
    }
    /// Window length in seconds (`None` when every module is static).
    pub fn window_s(&self) -> Option<f64> {
        self.window_s
    }
    /// Number of candidate tests of the spec.
    pub fn test_count(&self) -> usize {
        self.test_count
    }
    /// For each test, how many edges it produces: one pass over the edges'
    /// test lists, in memory order.
    pub fn edges_per_test(&self) -> Vec<usize> {
        let mut count = vec![0usize; self.test_count];
        for e in 0..self.graph.edge_count() {
            for t in self.edge_tests(e) {
                count[t.index()] += 1;
            }
        }
        count
    }
    /// For each test, the edges it produces (indices into `graph().edges()`).
    pub fn test_edges(&self) -> Vec<Vec<u32>> {
        let mut out = vec![Vec::new(); self.test_count];
        for e in 0..self.graph.edge_count() {
            for t in self.edge_tests(e) {
                out[t.index()].push(index32(e as u64));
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
    /// The graph of design `selected` and, for each test, the edges of
    /// that graph (its edge indices) that losing the test removes: those
    /// no other selected test produces (none for a test not selected). The
    /// graph is this one, borrowed, when the design keeps every edge.
    pub fn design_losses(&self, selected: &[bool]) -> (Cow<'_, DiagGraph>, Vec<Vec<u32>>) {
        let mut removed = vec![Vec::new(); self.test_count];
        // The design keeps the edges with a selected test, in order, so
        // `d` counts its edge indices.
        let mut d = 0u32;
        for e in 0..self.graph.edge_count() {
            let mut on = self.edge_tests(e).iter().filter(|k| selected[k.index()]);
            let Some(first) = on.next() else { continue };
            if on.next().is_none() {
                removed[first.index()].push(d);
            }
            d += 1;
        }
        let design = if d as usize == self.graph.edge_count() {
            Cow::Borrowed(&self.graph)
        } else {
            Cow::Owned(self.design_graph(selected))
        };
        debug_assert_eq!(d as usize, design.edge_count());
        (design, removed)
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
    let persistent = spec
        .modules()
        .iter()
        .any(|m| m.fault() == FaultKind::Persistent);
    if !persistent {
        // The edges straight from the pairing rules, in edge order, beside
        // the execution names (the two halves of a large unrolling).
        let counts = execution_counts(spec, w, limits, origin)?;
        let edge_bound = check_edge_bound(spec, &counts, limits, origin)?;
        let first = first_nodes(spec, &counts);
        let (names, nodes) = executions(spec, &counts);
        let merged = merged_edges(spec, &counts, &first, &nodes, edge_bound);
        if let Some(edges) = merged {
            return Ok(unrolled(spec, w, names, nodes, edges));
        }
    }
    let raw = executions_over(spec, w, limits, origin)?;
    let (names, nodes, triples) = blocks(spec, raw.names, raw.nodes, raw.triples);
    Ok(assemble(spec, w, names, nodes, triples))
}

/// Every execution of a spec over `[0, span)` and every test instance
/// between them, before persistent modules are merged: what windows are
/// cut from.
pub(crate) struct Executions {
    pub(crate) names: Names,
    pub(crate) nodes: Vec<NodeInfo>,
    /// `(tester, tested, test)`, sorted and distinct.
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
    let (names, nodes) = executions(spec, &counts);
    let first = first_nodes(spec, &counts);
    let mut triples = Vec::with_capacity(edge_bound as usize);
    if !merge_instances(spec, &counts, &first, &nodes, |u, v, t| {
        triples.push((u, v, t))
    }) {
        triples = sort_by_tester(
            names.len(),
            instances(spec, &counts, &first, &nodes, edge_bound),
        );
        triples.dedup();
    }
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
    // Sized ahead: every window of a hyperperiod keeps its names, so
    // room left by doubling would stay for the run.
    let (count, bytes) = keep
        .iter()
        .enumerate()
        .filter(|(_, k)| **k)
        .fold((0, 0), |(n, b), (i, _)| (n + 1, b + all.names[i].len()));
    let mut names = Names::with_capacity(count, bytes);
    let mut nodes = Vec::with_capacity(count);
    for (i, k) in keep.iter().enumerate() {
        if *k {
            local[i] = index32(nodes.len() as u64);
            names.push(&all.names[i]);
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
    names: Names,
    nodes: Vec<NodeInfo>,
    triples: Vec<(u32, u32, TestId)>,
) -> (Names, Vec<NodeInfo>, Vec<(u32, u32, TestId)>) {
    let persistent = |m: ModuleId| spec.module(m).fault() == FaultKind::Persistent;
    if !nodes.iter().any(|n| persistent(n.module)) {
        return (names, nodes, triples);
    }
    let mut block = vec![0u32; nodes.len()];
    let mut new_names = Names::with_capacity(nodes.len(), names.text_len());
    let mut new_nodes = Vec::new();
    let mut module_block: Vec<Option<u32>> = vec![None; spec.modules().len()];
    for (i, n) in nodes.iter().enumerate() {
        if persistent(n.module) {
            let slot = &mut module_block[n.module.index()];
            block[i] = *slot.get_or_insert_with(|| {
                new_names.push(spec.module(n.module).name());
                new_nodes.push(NodeInfo {
                    module: n.module,
                    index: 0,
                    time_s: n.time_s,
                });
                index32(new_nodes.len() as u64 - 1)
            });
        } else {
            block[i] = index32(new_nodes.len() as u64);
            new_names.push(&names[i]);
            new_nodes.push(n.clone());
        }
    }
    let triples = triples
        .into_iter()
        .map(|(u, v, t)| (block[u as usize], block[v as usize], t))
        .filter(|(u, v, _)| u != v)
        .collect();
    new_names.shrink_to_fit();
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
        if total > limits.nodes() as f64 {
            let requested = total.min(u128::MAX as f64) as u128;
            return Err(InputError::limit(
                origin,
                "nodes",
                requested,
                limits.nodes() as u128,
                Raise::By(Setting::MaxNodes),
            )
            .with_hint(format!(
                "shorten the window (--steps) or lower the rates{}",
                raise_clause("max_nodes", requested)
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
    if edge_bound > limits.edges() as u128 {
        return Err(InputError::limit(
            origin,
            "edges",
            edge_bound,
            limits.edges() as u128,
            Raise::By(Setting::MaxEdges),
        )
        .with_hint(format!(
            "shorten the window (--steps){}",
            raise_clause("max_edges", edge_bound)
        )));
    }

    Ok(edge_bound)
}

/// Each module's first node: modules' executions are numbered in module
/// order, a static module's single node included.
fn first_nodes(spec: &Spec, counts: &[u64]) -> Vec<u32> {
    let mut next = 0u32;
    spec.modules()
        .iter()
        .zip(counts)
        .map(|(m, &c)| {
            let f = next;
            next += if m.rate_hz().is_some() { index32(c) } else { 1 };
            f
        })
        .collect()
}

/// One node per execution, in the numbering of [`first_nodes`]: names and
/// node info.
fn executions(spec: &Spec, counts: &[u64]) -> (Names, Vec<NodeInfo>) {
    let total: u64 = counts.iter().sum();
    // Each name is the module's, `@` and up to 20 digits: about 8 bytes
    // past the module's name at most sizes.
    let bytes: u64 = spec
        .modules()
        .iter()
        .zip(counts)
        .map(|(m, &c)| c * (m.name().len() as u64 + 8))
        .sum();
    let mut names = Names::with_capacity(total as usize, bytes as usize);
    let mut nodes = Vec::with_capacity(total as usize);
    for (mi, m) in spec.modules().iter().enumerate() {
        match m.rate_hz() {
            None => {
                names.push(m.name());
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
                    names.push_parts(&[m.name(), "@", digits.format(k)]);
                    nodes.push(NodeInfo {
                        module: ModuleId(mi as u32),
                        index: index32(k),
                        time_s: Some(m.phase_s() + k as f64 / r),
                    });
                }
            }
        }
    }

    names.shrink_to_fit();
    (names, nodes)
}

/// Latest execution of module `m` at or before time `t` (within the
/// time tolerance), of the `counts` in the window.
fn latest_at(spec: &Spec, counts: &[u64], m: ModuleId, t: f64) -> Option<u64> {
    let module = spec.module(m);
    Clock::new(module.rate_hz()?, module.phase_s(), counts[m.0 as usize])?.latest(t)
}

/// A rated module's executions in the window, for [`Clock::latest`].
#[derive(Clone, Copy)]
struct Clock {
    rate: f64,
    phase: f64,
    /// The tolerance in periods: [`TIME_EPS`] times the rate, at least
    /// [`TIME_EPS`].
    eps: f64,
    last: u64,
}

impl Clock {
    /// `None` when the module has no execution in the window.
    fn new(rate: f64, phase: f64, count: u64) -> Option<Clock> {
        Some(Clock {
            rate,
            phase,
            eps: TIME_EPS * rate.max(1.0),
            last: count.checked_sub(1)?,
        })
    }

    /// The latest execution at or before `t`, within the tolerance.
    fn latest(&self, t: f64) -> Option<u64> {
        let x = (t - self.phase) * self.rate;
        if x < -self.eps {
            return None;
        }
        // `x + eps >= 0` here, where truncation is the floor (and a NaN
        // reads 0 either way): no call into libm per instance.
        let k = (x + self.eps) as u64;
        Some(k.min(self.last))
    }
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

/// How one test pairs executions (docs/theory.md §4): its instances sit on
/// the executions of an anchor module, and anchor execution `a` gives the
/// edge [`Pairing::at`] (and its reverse, for a symmetric test), or none.
struct Pairing<'a> {
    test: TestId,
    symmetric: bool,
    /// The module whose executions test (the forward edges' tails).
    tester: ModuleId,
    /// The module whose executions are tested.
    tested: ModuleId,
    anchors: u64,
    rule: Rule,
    /// Every execution: the anchor's times are read from here.
    nodes: &'a [NodeInfo],
}

/// Where anchor execution `a` of a [`Pairing`] leads.
enum Rule {
    /// A static tested module (lag 0, validated): every execution of the
    /// tester checks it.
    StaticTested { u0: u32, v: u32 },
    /// A static tester: it checks every execution of the tested module.
    StaticTester { u: u32, v0: u32 },
    /// Two rated modules: the anchor's execution `a` pairs with the other
    /// module's latest execution at or before it, minus the lag (the
    /// anchor is the tested module by default, the tester with
    /// `instances: tester`).
    Rated {
        at_tester: bool,
        /// The anchor's first node.
        anchor0: u32,
        phase: f64,
        rate: f64,
        /// The other module's executions; `None` when it has none.
        other: Option<Clock>,
        lag: u64,
        u0: u32,
        v0: u32,
    },
}

impl<'a> Pairing<'a> {
    fn new(
        spec: &Spec,
        counts: &[u64],
        first: &[u32],
        nodes: &'a [NodeInfo],
        ti: usize,
    ) -> Pairing<'a> {
        let t = &spec.tests()[ti];
        let (p, q, symmetric) = match t.direction() {
            Direction::OneWay { tester, tested } => (tester, tested, false),
            Direction::Symmetric { a, b } => (a, b, true),
        };
        let (u0, v0) = (first[p.0 as usize], first[q.0 as usize]);
        let (anchors, rule) = match (spec.module(p).rate_hz(), spec.module(q).rate_hz()) {
            (_, None) => (counts[p.0 as usize], Rule::StaticTested { u0, v: v0 }),
            (None, Some(_)) => (counts[q.0 as usize], Rule::StaticTester { u: u0, v0 }),
            (Some(rp), Some(rq)) => {
                let at_tester = t.instances() == Instances::Tester;
                let (anchor, other, rate) = if at_tester { (p, q, rp) } else { (q, p, rq) };
                (
                    counts[anchor.0 as usize],
                    Rule::Rated {
                        at_tester,
                        anchor0: first[anchor.0 as usize],
                        phase: spec.module(anchor).phase_s(),
                        rate,
                        other: spec.module(other).rate_hz().and_then(|r| {
                            Clock::new(r, spec.module(other).phase_s(), counts[other.0 as usize])
                        }),
                        lag: t.lag(),
                        u0,
                        v0,
                    },
                )
            }
        };
        Pairing {
            test: TestId(ti as u32),
            symmetric,
            tester: p,
            tested: q,
            anchors,
            rule,
            nodes,
        }
    }

    /// The forward edge `(tester, tested)` of anchor execution `a`, if it
    /// has one. Along `a` both ends are nondecreasing, so a pairing's
    /// forward edges, and its reverse edges, each come sorted.
    fn at(&self, a: u64) -> Option<(u32, u32)> {
        let (u, v) = match self.rule {
            Rule::StaticTested { u0, v } => (u0 + a as u32, v),
            Rule::StaticTester { u, v0 } => (u, v0 + a as u32),
            Rule::Rated {
                at_tester,
                anchor0,
                phase,
                rate,
                other,
                lag,
                u0,
                v0,
            } => {
                // The anchor execution's time as its node records it (the
                // same expression, so the same bits).
                let ta = self
                    .nodes
                    .get(anchor0 as usize + a as usize)
                    .and_then(|n| n.time_s)
                    .unwrap_or_else(|| phase + a as f64 / rate);
                let o = other?.latest(ta)?;
                let o = o.checked_sub(lag)?;
                let (i, j) = if at_tester { (a, o) } else { (o, a) };
                (u0 + i as u32, v0 + j as u32)
            }
        };
        // Same module with lag 0 is rejected by validation; a lagged
        // self-test never pairs an execution with itself.
        (u != v).then_some((u, v))
    }
}

/// Every test instance as `(tester, tested, test)`, by the pairing rules
/// (docs/theory.md §4), test by test.
fn instances(
    spec: &Spec,
    counts: &[u64],
    first: &[u32],
    nodes: &[NodeInfo],
    edge_bound: u128,
) -> Vec<(u32, u32, TestId)> {
    let mut triples: Vec<(u32, u32, TestId)> = Vec::with_capacity(edge_bound as usize);
    for ti in 0..spec.tests().len() {
        let pairing = Pairing::new(spec, counts, first, nodes, ti);
        for a in 0..pairing.anchors {
            if let Some((u, v)) = pairing.at(a) {
                triples.push((u, v, pairing.test));
                if pairing.symmetric {
                    triples.push((v, u, pairing.test));
                }
            }
        }
    }
    triples
}

/// One sorted run of a pairing's edges, forward or reversed, read in order.
struct Run<'a> {
    pairing: &'a Pairing<'a>,
    reverse: bool,
    next: u64,
    /// The run's current edge, `None` when done.
    head: Option<(u32, u32)>,
}

impl<'a> Run<'a> {
    fn new(pairing: &'a Pairing<'a>, reverse: bool) -> Run<'a> {
        let mut r = Run {
            pairing,
            reverse,
            next: 0,
            head: None,
        };
        r.advance();
        r
    }

    fn advance(&mut self) {
        self.head = None;
        while self.next < self.pairing.anchors {
            let a = self.next;
            self.next += 1;
            if let Some((u, v)) = self.pairing.at(a) {
                self.head = Some(if self.reverse { (v, u) } else { (u, v) });
                return;
            }
        }
    }
}

/// Every test instance straight from the pairing rules, in `(tester,
/// tested, test)` order and distinct, to `emit`. Each pairing's forward
/// and reverse edges are sorted runs ([`Pairing::at`]); for each execution
/// in turn, the runs whose tails are its module's executions give up their
/// edges from it, which are sorted (a handful) and emitted. Nothing is
/// buffered. `false` if a run comes out of order (which the pairing rules
/// rule out): the caller then sorts.
fn merge_instances(
    spec: &Spec,
    counts: &[u64],
    first: &[u32],
    nodes: &[NodeInfo],
    mut emit: impl FnMut(u32, u32, TestId),
) -> bool {
    let pairings: Vec<Pairing<'_>> = (0..spec.tests().len())
        .map(|ti| Pairing::new(spec, counts, first, nodes, ti))
        .collect();
    let mut from_u: Vec<(u32, TestId)> = Vec::new();
    for (mi, m) in spec.modules().iter().enumerate() {
        let module = ModuleId(mi as u32);
        let mut runs: Vec<Run<'_>> = Vec::new();
        for p in &pairings {
            if p.tester == module {
                runs.push(Run::new(p, false));
            }
            if p.symmetric && p.tested == module {
                runs.push(Run::new(p, true));
            }
        }
        let executions = if m.rate_hz().is_some() {
            index32(counts[mi])
        } else {
            1
        };
        for u in first[mi]..first[mi] + executions {
            from_u.clear();
            for r in &mut runs {
                while let Some((x, v)) = r.head {
                    if x != u {
                        if x < u {
                            return false;
                        }
                        break;
                    }
                    from_u.push((v, r.pairing.test));
                    r.advance();
                }
            }
            from_u.sort_unstable();
            from_u.dedup();
            for &(v, t) in &from_u {
                emit(u, v, t);
            }
        }
        if runs.iter().any(|r| r.head.is_some()) {
            return false;
        }
    }
    true
}

/// Sorted distinct edges, and the tests of each.
type EdgeTests = (Vec<(u32, u32)>, EdgeTestTable);

/// The tests of each edge, sorted. Most edges come from one test, so an
/// edge holds its test's id inline, and only an edge of several tests (or
/// a test id with [`EdgeTestTable::SHARED`] set) holds `SHARED | i` for
/// the `i`-th list of `shared`: 4 bytes per edge where a CSR over every
/// edge takes 8 and the instances' ids.
#[derive(Clone, Debug, Default)]
struct EdgeTestTable {
    head: Vec<TestId>,
    /// List `i` is `shared[shared_start[i]..shared_start[i + 1]]`.
    shared_start: Vec<u32>,
    shared: Vec<TestId>,
}

impl EdgeTestTable {
    /// The bit that marks a shared list's index in `head`.
    const SHARED: u32 = 1 << 31;

    /// Edge `e`'s tests.
    fn of(&self, e: usize) -> &[TestId] {
        let h = &self.head[e];
        if h.0 & Self::SHARED == 0 {
            return std::slice::from_ref(h);
        }
        let i = (h.0 & !Self::SHARED) as usize;
        &self.shared[self.shared_start[i] as usize..self.shared_start[i + 1] as usize]
    }

    /// A new edge, produced by `t`.
    fn push_edge(&mut self, t: TestId) {
        if t.0 & Self::SHARED == 0 {
            self.head.push(t);
        } else {
            self.head.push(TestId(
                Self::SHARED | index32(self.shared_start.len() as u64),
            ));
            self.shared_start.push(index32(self.shared.len() as u64));
            self.shared.push(t);
        }
    }

    /// Test `t` producing the last edge too (tests arrive sorted, so the
    /// last edge's list is the last of `shared` once it has two).
    fn push_test(&mut self, t: TestId) {
        let Some(h) = self.head.last_mut() else {
            return;
        };
        if h.0 & Self::SHARED == 0 {
            let first = *h;
            *h = TestId(Self::SHARED | index32(self.shared_start.len() as u64));
            self.shared_start.push(index32(self.shared.len() as u64));
            self.shared.push(first);
        }
        self.shared.push(t);
    }

    fn finish(mut self) -> EdgeTestTable {
        self.shared_start.push(index32(self.shared.len() as u64));
        self.head.shrink_to_fit();
        self
    }
}

/// The edges of a spec with no persistent module, built as
/// [`merge_instances`] emits them: only the edges are stored. `None` if a
/// run came out of order.
fn merged_edges(
    spec: &Spec,
    counts: &[u64],
    first: &[u32],
    nodes: &[NodeInfo],
    edge_bound: u128,
) -> Option<EdgeTests> {
    let mut edges = EdgeBuilder::with_capacity(edge_bound as usize);
    let sorted = merge_instances(spec, counts, first, nodes, |u, v, t| edges.push(u, v, t));
    sorted.then(|| edges.finish())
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
    names: Names,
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
    let mut edges = EdgeBuilder::with_capacity(triples.len());
    for &(u, v, t) in &triples {
        edges.push(u, v, t);
    }
    unrolled(spec, w, names, nodes, edges.finish())
}

/// [`EdgeTests`] from instances in `(tester, tested, test)` order,
/// distinct: an instance on the last edge adds its test to it.
struct EdgeBuilder {
    edges: Vec<(u32, u32)>,
    tests: EdgeTestTable,
}

impl EdgeBuilder {
    /// Room for `n` instances (reserved, not written).
    fn with_capacity(n: usize) -> EdgeBuilder {
        EdgeBuilder {
            edges: Vec::with_capacity(n),
            tests: EdgeTestTable {
                head: Vec::with_capacity(n),
                ..EdgeTestTable::default()
            },
        }
    }

    fn push(&mut self, u: u32, v: u32, t: TestId) {
        if self.edges.last() == Some(&(u, v)) {
            self.tests.push_test(t);
        } else {
            self.edges.push((u, v));
            self.tests.push_edge(t);
        }
    }

    fn finish(mut self) -> EdgeTests {
        // Reserved for every instance; several tests share some edges.
        self.edges.shrink_to_fit();
        (self.edges, self.tests.finish())
    }
}

/// The unrolled graph of sorted, distinct edges with their tests (in the
/// layout of [`UnrolledGraph::edge_tests`]).
fn unrolled(
    spec: &Spec,
    w: Option<f64>,
    names: Names,
    nodes: Vec<NodeInfo>,
    (edges, tests): EdgeTests,
) -> UnrolledGraph {
    UnrolledGraph {
        graph: DiagGraph::from_sorted_unique(std::sync::Arc::new(names), edges),
        nodes,
        tests,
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

    /// A random valid spec: modules with rates of 5 to 30 Hz or static,
    /// phases, and tests of every form (one-way or symmetric, lags,
    /// instances at the tester). A test on a static module has lag 0, a
    /// test of a rated module on itself a lag of at least 1, and a static
    /// module never tests itself.
    fn random_spec(
        modules: &[(u8, u8)],
        steps: u8,
        tests: &[(usize, usize, bool, u8, bool)],
    ) -> Spec {
        let mut y = format!("name: r\nwindow: {{ steps: {steps} }}\nmodules:\n");
        let hz = [5.0, 10.0, 20.0, 30.0];
        for (i, &(r, ph)) in modules.iter().enumerate() {
            y += &match r {
                4 => format!("  - {{ name: m{i} }}\n"),
                _ => {
                    let rate = hz[r as usize];
                    let phase = f64::from(ph) / 4.0 / rate;
                    format!("  - {{ name: m{i}, rate_hz: {rate}, phase_s: {phase} }}\n")
                }
            };
        }
        y += "tests:\n";
        for (k, &(a, b, sym, lag, at_tester)) in tests.iter().enumerate() {
            let (a, b) = (a % modules.len(), b % modules.len());
            let is_static = |m: usize| modules[m].0 == 4;
            if a == b && is_static(a) {
                continue;
            }
            let lag = match (is_static(a) || is_static(b), a == b) {
                (true, _) => 0,
                (false, true) => lag.max(1),
                (false, false) => lag,
            };
            let dir = if sym {
                format!("between: [m{a}, m{b}]")
            } else {
                format!("tester: m{a}, tested: m{b}")
            };
            let at = if at_tester { ", instances: tester" } else { "" };
            y += &format!("  - {{ name: t{k}, {dir}, lag: {lag}{at} }}\n");
        }
        Spec::from_yaml_str(&y, "r.yaml").unwrap()
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]

        /// The table gives every edge the tests pushed for it, in order,
        /// ids with the shared bit set included (against a list per edge).
        #[test]
        fn the_edge_test_table_keeps_every_edge_s_tests(
            edges in proptest::collection::vec(proptest::collection::vec(proptest::prop_oneof![0u32..6, (EdgeTestTable::SHARED - 2)..u32::MAX], 1..4), 0..30),
        ) {
            let mut table = EdgeTestTable::default();
            for tests in &edges {
                table.push_edge(TestId(tests[0]));
                for &t in &tests[1..] {
                    table.push_test(TestId(t));
                }
            }
            let table = table.finish();
            proptest::prop_assert_eq!(table.head.len(), edges.len());
            for (e, tests) in edges.iter().enumerate() {
                let got: Vec<u32> = table.of(e).iter().map(|t| t.0).collect();
                proptest::prop_assert_eq!(&got, tests);
            }
        }

        /// The instances merged straight from the pairing rules are the
        /// instances generated test by test, sorted by tester: as a list
        /// (what windows are cut from) and as edges (the same edges, the
        /// same tests on each, the same nodes).
        #[test]
        fn merged_edges_are_the_sorted_instances(
            modules in proptest::collection::vec((0u8..5, 0u8..4), 1..5),
            steps in 1u8..5,
            tests in proptest::collection::vec(
                (0usize..5, 0usize..5, proptest::bool::ANY, 0u8..3, proptest::bool::ANY),
                0..9,
            ),
        ) {
            let s = random_spec(&modules, steps, &tests);
            let limits = Limits::default();
            let fast = unroll(&s, &limits, "r.yaml").unwrap();
            let w = window_seconds(&s);
            let counts = execution_counts(&s, w, &limits, "r.yaml").unwrap();
            let bound = check_edge_bound(&s, &counts, &limits, "r.yaml").unwrap();
            let first = first_nodes(&s, &counts);
            let raw = executions_over(&s, w, &limits, "r.yaml").unwrap();
            // The instances test by test, unsorted: `assemble` sorts them.
            let unsorted = instances(&s, &counts, &first, &raw.nodes, bound);
            let mut sorted = sort_by_tester(raw.nodes.len(), unsorted.clone());
            sorted.dedup();
            proptest::prop_assert_eq!(&raw.triples, &sorted);
            let slow = assemble(&s, w, raw.names, raw.nodes, unsorted);
            proptest::prop_assert_eq!(edges(&fast), edges(&slow));
            proptest::prop_assert_eq!(fast.graph().names(), slow.graph().names());
            proptest::prop_assert_eq!(fast.nodes(), slow.nodes());
            for e in 0..fast.graph().edge_count() {
                proptest::prop_assert_eq!(fast.edge_tests(e), slow.edge_tests(e));
            }
            // The fast path took its own route: no run came out of order.
            let nodes = fast.nodes();
            proptest::prop_assert!(merged_edges(&s, &counts, &first, nodes, bound).is_some());
        }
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

    /// A node record stays 24 bytes: a million-execution window holds a
    /// million of them for the whole run.
    #[test]
    fn a_node_record_is_24_bytes() {
        assert_eq!(std::mem::size_of::<NodeInfo>(), 24);
    }

    /// A window past what any graph holds names no limit value the
    /// setting would refuse, and a count saturated from its estimate is
    /// not printed as a count.
    #[test]
    fn a_count_no_limit_reaches_is_said_so() {
        for (window, needs) in [
            ("{ steps: 10000000000 }", "10000000000"),
            ("{ seconds: 1e300 }", "more than 10^38"),
        ] {
            let s = spec(&format!(
                "name: huge\nwindow: {window}\nmodules:\n  - {{ name: a, rate_hz: 1 }}\n"
            ));
            let e = unroll(&s, &Limits::default(), "huge.yaml").unwrap_err();
            let text = e.to_string();
            assert!(text.contains(&format!("needs {needs} nodes")), "{text}");
            assert!(text.contains("no `max_nodes` reaches that"), "{text}");
            assert!(!text.contains("`max_nodes` = "), "{text}");
            assert!(!text.contains(&u128::MAX.to_string()), "{text}");
        }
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
