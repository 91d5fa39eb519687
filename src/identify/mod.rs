//! Runtime identification: from a syndrome to the faulty executions
//! (docs/theory.md §6 and §8).
//!
//! A syndrome is one outcome per edge (`true` = the test failed), or
//! missing (the test did not run: the edge is treated as absent). A fault
//! set `F` is consistent with it when every test run by a node outside `F`
//! tells the truth. Under the assumption "at most `T` executions are
//! faulty" (by default `T` = the graph's kappa), identification states only
//! what that assumption proves:
//!
//! * `identified`: exactly one consistent fault set of size at most `T`
//!   exists; if the assumption holds it is the true one;
//! * `ambiguous`: several exist. Nodes in all of them are *certainly
//!   faulty*, nodes in some but not all are *undetermined*, the rest are
//!   certainly fault-free; the minimum sets are listed as the most
//!   parsimonious explanations, not as the truth;
//! * `exceeds_bound`: none exists, so more than `T` executions are faulty;
//! * `search_limit`: the work cap was reached before the question was
//!   settled; nothing is concluded.
//!
//! Detection is reported separately: any failed test means something is
//! faulty.
//!
//! The answer is exact: [`search::Searcher`] finds the minimum sets (branch
//! and propagate, depth at most `T`, work local to the failed tests), then
//! asks, node by node, whether some consistent set of size at most `T` has
//! that node faulty (or fault-free) where no set found so far settles it.
//! A monitor's usual question (kappa known, `T <= kappa`, every outcome
//! present, at most 64 nodes) goes to the same search over bit sets, with
//! no allocation but the answer.
//! With `T <= kappa` and no missing outcome the answer is always
//! `identified` or `exceeds_bound` (a theorem; property tests check it);
//! beyond kappa, sets larger than the minimum matter, because a superset of
//! a consistent set can be consistent too. [`matching::identify_matching`]
//! is the polynomial implied-fault / vertex-cover identifier of Dahbura and
//! Masson for at most kappa faults. Property tests compare both with brute
//! force over all fault sets ([`brute`]).

pub mod brute;
pub mod matching;
pub mod search;
mod small;
mod syndrome;

use serde::Serialize;

use crate::graph::{DiagGraph, NodeId};
pub use syndrome::{parse_syndrome, read_syndrome, Syndrome, SyndromeLengthError};

/// How an identification ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum IdentStatus {
    /// Exactly one consistent fault set of size at most the bound.
    Identified,
    /// Several consistent fault sets of size at most the bound.
    Ambiguous,
    /// No consistent fault set of size at most the bound.
    ExceedsBound,
    /// The work cap was reached first: no conclusion.
    SearchLimit,
}

impl IdentStatus {
    /// The JSON / text spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            IdentStatus::Identified => "identified",
            IdentStatus::Ambiguous => "ambiguous",
            IdentStatus::ExceedsBound => "exceeds_bound",
            IdentStatus::SearchLimit => "search_limit",
        }
    }
}

/// The result of identifying one syndrome.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Identification {
    /// Some test failed.
    pub detected: bool,
    /// The outcome.
    pub status: IdentStatus,
    /// Nodes in every consistent set of size at most the bound: the unique
    /// set when identified, empty when no set is consistent or the search
    /// gave up ([`Identification::faulty`]).
    pub certainly_faulty: Vec<NodeId>,
    /// Nodes in some consistent set of size at most the bound but not in
    /// all (empty unless ambiguous).
    pub undetermined: Vec<NodeId>,
    /// The minimum consistent sets found (at most
    /// [`IdentifySettings::max_candidates`]): the most parsimonious
    /// explanations, not necessarily the truth.
    pub candidates: Vec<Vec<NodeId>>,
    /// True if more minimum sets exist than were listed.
    pub candidates_truncated: bool,
    /// The bound `T` used.
    pub bound: usize,
    /// Outcomes missing from the syndrome (tests that did not run).
    pub missing: usize,
    /// Search nodes visited (the work counted against the cap).
    pub search_nodes: u64,
}

impl Identification {
    /// The nodes the user may treat as faulty under the bound: the unique
    /// set when identified, the certainly faulty nodes when ambiguous,
    /// empty otherwise.
    pub fn faulty(&self) -> &[NodeId] {
        &self.certainly_faulty
    }
}

/// Caps for identification.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct IdentifySettings {
    /// How many minimum sets to list when ambiguous.
    pub max_candidates: usize,
    /// Search nodes before the search gives up with status `search_limit`
    /// (explicit so that a huge `--max-faults` cannot make the tool run
    /// for hours).
    pub max_search_nodes: u64,
    /// The graph's kappa, when the caller has computed it (for the graph
    /// being identified on, with every edge). With `T <= kappa` and no
    /// missing outcome at most one consistent set of size `<= T` exists
    /// (docs/theory.md §8), so the per-node queries are skipped. `None`
    /// (the default) always runs them; a wrong value would overstate.
    pub kappa: Option<usize>,
}

impl Default for IdentifySettings {
    fn default() -> Self {
        IdentifySettings {
            max_candidates: 16,
            max_search_nodes: 20_000_000,
            kappa: None,
        }
    }
}

/// Why identification gave no answer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum IdentifyError {
    /// The syndrome belongs to another graph.
    #[error(transparent)]
    Syndrome(#[from] SyndromeLengthError),
}

/// The search exceeded [`IdentifySettings::max_search_nodes`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the identification search visited more than {limit} search nodes (bound T = {bound})")]
pub struct SearchLimit {
    /// The limit.
    pub limit: u64,
    /// The bound in force.
    pub bound: usize,
}

/// Identifies the faulty nodes of `g` from `syndrome` under the bound "at
/// most `t` faulty nodes".
///
/// ```
/// use persys_plan::graph::DiagGraph;
/// use persys_plan::identify::{identify, IdentStatus, IdentifySettings, Syndrome};
/// // K_5 has kappa 2; make p1 faulty.
/// let names = (0..5).map(|i| format!("p{i}")).collect();
/// let g = DiagGraph::from_edges(names, (0..5u32).flat_map(|u| (0..5u32).filter(move |&v| v != u).map(move |v| (u, v)))).unwrap();
/// let faulty = [1u32];
/// // Fault-free testers tell the truth; the faulty one fails everyone.
/// let bits = g.edges().iter().map(|&(u, v)| faulty.contains(&u) || faulty.contains(&v)).collect();
/// let s = Syndrome::new(&g, bits).unwrap();
/// let id = identify(&g, &s, 2, &IdentifySettings::default()).unwrap();
/// assert_eq!(id.status, IdentStatus::Identified);
/// assert_eq!(id.faulty().iter().map(|v| v.index()).collect::<Vec<_>>(), vec![1]);
/// // Under "at most 4 faults", {p0, p2, p3, p4} explains the same outcomes
/// // (p1 fault-free and right, its testers all lying): p1 is undetermined.
/// let id = identify(&g, &s, 4, &IdentifySettings::default()).unwrap();
/// assert_eq!(id.status, IdentStatus::Ambiguous);
/// assert!(id.undetermined.iter().any(|v| v.index() == 1));
/// ```
pub fn identify(
    g: &DiagGraph,
    syndrome: &Syndrome,
    t: usize,
    settings: &IdentifySettings,
) -> Result<Identification, IdentifyError> {
    if !syndrome.fits(g) {
        return Err(SyndromeLengthError {
            expected: g.edge_count(),
            found: syndrome.bits().len(),
        }
        .into());
    }
    let unique = settings.kappa.is_some_and(|k| t.min(g.node_count()) <= k);
    if let Some((found, visited)) = unique
        .then(|| small::unique_set(g, syndrome, t, settings.max_search_nodes))
        .flatten()
    {
        return Ok(unique_answer(syndrome, t, found, visited));
    }
    let mut searcher = search::Searcher::new(g, syndrome, t, settings);
    let mut id = Identification::unsettled(syndrome, t);
    let outcome = settle(g, &mut searcher, settings, &mut id);
    id.search_nodes = searcher.visited();
    if outcome.is_err() {
        id.status = IdentStatus::SearchLimit;
        id.certainly_faulty.clear();
        id.undetermined.clear();
    }
    Ok(id)
}

/// The answer when at most one consistent set of size at most `t` can
/// exist (`t <= kappa`, no missing outcome): `found`, the set or none, or
/// the cap that stopped the search, after `visited` search nodes.
fn unique_answer(
    syndrome: &Syndrome,
    t: usize,
    found: small::Found,
    visited: u64,
) -> Identification {
    let mut id = Identification::unsettled(syndrome, t);
    id.search_nodes = visited;
    if let Ok(set) = found {
        id.settle_unique(set);
    }
    id
}

impl Identification {
    /// Nothing settled yet about `syndrome` under the bound `t` (the
    /// status a stopped search leaves).
    fn unsettled(syndrome: &Syndrome, t: usize) -> Identification {
        Identification {
            detected: syndrome.any_failed(),
            status: IdentStatus::SearchLimit,
            certainly_faulty: Vec::new(),
            undetermined: Vec::new(),
            candidates: Vec::new(),
            candidates_truncated: false,
            bound: t,
            missing: syndrome.missing_count(),
            search_nodes: 0,
        }
    }

    /// The answer where at most one consistent set of size at most the
    /// bound can exist: identified as `set`, or none (exceeds the bound).
    fn settle_unique(&mut self, set: Option<Vec<NodeId>>) {
        match set {
            Some(set) => {
                self.status = IdentStatus::Identified;
                self.certainly_faulty = set.clone();
                self.candidates = vec![set];
            }
            None => self.status = IdentStatus::ExceedsBound,
        }
    }
}

/// Fills `id` with the minimum sets and every node's status under the
/// bound; an error means the cap was hit.
fn settle(
    g: &DiagGraph,
    searcher: &mut search::Searcher<'_>,
    settings: &IdentifySettings,
    id: &mut Identification,
) -> Result<(), SearchLimit> {
    if id.missing == 0 && settings.kappa.is_some_and(|k| searcher.bound() <= k) {
        // Two consistent sets of size <= T <= kappa would share the
        // syndrome, so at most one exists: the first one the search meets
        // is the unique (and minimum) set, and the rest of the tree need
        // not be explored.
        id.settle_unique(searcher.any()?);
        return Ok(());
    }
    let min = searcher.minimum(settings.max_candidates)?;
    id.candidates = min.sets;
    id.candidates_truncated = min.truncated;
    let Some(first) = id.candidates.first().cloned() else {
        id.status = IdentStatus::ExceedsBound;
        return Ok(());
    };
    if first.len() >= searcher.bound() && !id.candidates_truncated {
        // The minimum sets have size T, so every consistent set of size
        // <= T is one of them, and the list is complete: a node is
        // certainly faulty when it is in all of them, undetermined when in
        // some but not all.
        let mut count = vec![0usize; g.node_count()];
        for c in &id.candidates {
            for v in c {
                count[v.index()] += 1;
            }
        }
        let all = id.candidates.len();
        id.certainly_faulty = g.node_ids().filter(|v| count[v.index()] == all).collect();
        id.undetermined = g
            .node_ids()
            .filter(|v| (1..all).contains(&count[v.index()]))
            .collect();
        if all == 1 {
            id.status = IdentStatus::Identified;
        } else {
            id.status = IdentStatus::Ambiguous;
        }
        return Ok(());
    }
    let n = g.node_count();
    // in_some[v]: v is faulty in some consistent set of size <= T found so
    // far. Every node outside `first` is fault-free in `first`, so only the
    // members of `first` need a witness of being fault-free somewhere.
    let mut in_some = vec![false; n];
    let mut out_some: Vec<(NodeId, bool)> = first.iter().map(|&v| (v, false)).collect();
    let mark = |set: &[NodeId], in_some: &mut [bool], out_some: &mut [(NodeId, bool)]| {
        for v in set {
            in_some[v.index()] = true;
        }
        for (v, out) in out_some.iter_mut() {
            if set.binary_search(v).is_err() {
                *out = true;
            }
        }
    };
    for c in &id.candidates {
        mark(c, &mut in_some, &mut out_some);
    }
    let beyond = searcher.forced_beyond_bound(&in_some)?;
    for v in g.node_ids() {
        if !in_some[v.index()] && !beyond[v.index()] {
            if let Some(w) = searcher.with_status(v, true)? {
                mark(&w, &mut in_some, &mut out_some);
            }
        }
    }
    for i in 0..out_some.len() {
        let (v, out) = out_some[i];
        if !out {
            if let Some(w) = searcher.with_status(v, false)? {
                mark(&w, &mut in_some, &mut out_some);
            }
        }
    }
    id.certainly_faulty = out_some
        .iter()
        .filter(|(_, out)| !out)
        .map(|&(v, _)| v)
        .collect();
    id.undetermined = g
        .node_ids()
        .filter(|v| in_some[v.index()] && id.certainly_faulty.binary_search(v).is_err())
        .collect();
    if id.undetermined.is_empty() {
        id.status = IdentStatus::Identified;
    } else {
        id.status = IdentStatus::Ambiguous;
    }
    Ok(())
}

/// Whether `faulty` (sorted or not) is consistent with the syndrome: every
/// test by a node outside it that ran reports the truth. `O(|E|)`.
pub fn is_consistent(g: &DiagGraph, syndrome: &Syndrome, faulty: &[NodeId]) -> bool {
    let mut f = vec![false; g.node_count()];
    for v in faulty {
        f[v.index()] = true;
    }
    g.edges()
        .iter()
        .zip(syndrome.bits())
        .enumerate()
        .all(|(e, (&(u, w), &bit))| f[u as usize] || syndrome.is_missing(e) || bit == f[w as usize])
}

/// The syndrome a fault set produces when faulty testers report according
/// to `faulty_says(tester, tested, truth)`.
pub fn syndrome_of(
    g: &DiagGraph,
    faulty: &[NodeId],
    mut faulty_says: impl FnMut(u32, u32, bool) -> bool,
) -> Syndrome {
    let mut f = vec![false; g.node_count()];
    for v in faulty {
        f[v.index()] = true;
    }
    // Only edges that touch the fault set can fail, so the work is the
    // fault set's degree, not the edge count (the simulator builds one
    // syndrome per trial). A fault-free tester fails exactly the edges
    // into the fault set.
    let mut bits = vec![false; g.edge_count()];
    for v in faulty {
        for &e in g.in_edges(*v) {
            bits[e as usize] = true;
        }
    }
    // Faulty testers in edge order (edges are sorted by tester, each
    // tester's edges contiguous), so `faulty_says` is called in the same
    // order as a scan over all edges would call it.
    let mut testers: Vec<NodeId> = faulty.to_vec();
    testers.sort_unstable();
    testers.dedup();
    let edges = g.edges();
    for u in testers {
        for e in g.out_edges(u) {
            let w = edges[e].1;
            bits[e] = faulty_says(u.0, w, f[w as usize]);
        }
    }
    Syndrome::from_bits(bits)
}

impl std::fmt::Display for IdentStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
