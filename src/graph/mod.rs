//! The diagnostic graph: who tests whom, stored compactly for the engines.
//!
//! A [`DiagGraph`] is a simple directed graph on `n` nodes where an edge
//! `(u, v)` means "u tests v" (docs/theory.md §1). Edges are kept sorted and
//! de-duplicated, so an edge has a stable index (its position in
//! [`DiagGraph::edges`]) that other layers use to attach data, such as the
//! candidate tests that produce it ([`crate::unroll::UnrolledGraph`]).
//!
//! Both adjacency directions are stored in compressed sparse row form because
//! the kappa engine walks backwards over testers and forwards over tested
//! nodes in the same inner loop; memory is linear in `n + |E|`.

pub mod edgelist;
pub mod names;

pub use names::Names;

use std::collections::HashMap;
use std::fmt;
use std::sync::Arc;

/// Index of a node in a [`DiagGraph`] (0-based, dense).
///
/// The field is private: a `NodeId` comes from a graph ([`DiagGraph::node`],
/// [`DiagGraph::node_ids`], [`DiagGraph::node_by_name`]), so a caller cannot
/// make one that points outside the graph it came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
pub struct NodeId(pub(crate) u32);

impl NodeId {
    /// The index as `usize`, for slicing.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A set of nodes, ascending, read as a slice, with a set of one node held
/// without an allocation: most executions of an unrolled window are the
/// set that limits their own local diagnosability, and a per-node pass
/// would otherwise allocate one vector per execution.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NodeSet(smallvec::SmallVec<[NodeId; 1]>);

impl NodeSet {
    /// The set `{v}`.
    pub fn one(v: NodeId) -> Self {
        Self(smallvec::SmallVec::from_buf([v]))
    }

    /// The nodes of `nodes`, sorted and without repeats.
    pub fn new(mut nodes: Vec<NodeId>) -> Self {
        nodes.sort_unstable();
        nodes.dedup();
        Self(smallvec::SmallVec::from_vec(nodes))
    }

    /// The nodes as a vector.
    pub fn into_vec(self) -> Vec<NodeId> {
        self.0.into_vec()
    }
}

impl std::ops::Deref for NodeSet {
    type Target = [NodeId];
    fn deref(&self) -> &[NodeId] {
        &self.0
    }
}

impl<'a> IntoIterator for &'a NodeSet {
    type Item = &'a NodeId;
    type IntoIter = std::slice::Iter<'a, NodeId>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl FromIterator<NodeId> for NodeSet {
    fn from_iter<I: IntoIterator<Item = NodeId>>(iter: I) -> Self {
        Self::new(iter.into_iter().collect())
    }
}

/// Errors from building a graph out of raw parts.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GraphError {
    /// An edge names a node index `>= n`.
    #[error("edge ({tester}, {tested}) names a node outside 0..{n}")]
    NodeOutOfRange {
        /// Tester index.
        tester: u32,
        /// Tested index.
        tested: u32,
        /// Number of nodes.
        n: u32,
    },
    /// A node would test itself; PMC tests compare two different executions.
    #[error("node `{name}` tests itself; a test needs two different executions")]
    SelfLoop {
        /// Name of the node.
        name: String,
    },
    /// The name list does not match the node count.
    #[error("{names} names given for {n} nodes")]
    NameCount {
        /// Number of names.
        names: usize,
        /// Number of nodes.
        n: usize,
    },
    /// Two nodes share a name, which would make reports ambiguous.
    #[error("two nodes are both named `{name}`")]
    DuplicateName {
        /// The repeated name.
        name: String,
    },
    /// More nodes than a `u32` index can hold.
    #[error("{n} nodes exceed the supported maximum of {max}")]
    TooLarge {
        /// Requested number of nodes.
        n: usize,
        /// Largest supported number.
        max: usize,
    },
    /// More edges than the graph's `u32` edge indices hold.
    #[error("{m} edges exceed the supported maximum of {max}")]
    TooManyEdges {
        /// Requested number of edges.
        m: usize,
        /// Largest supported number.
        max: usize,
    },
}

/// Borrowed CSR arrays for the flow engine's inner loop.
pub(crate) struct Csr<'a> {
    pub in_start: &'a [u32],
    pub in_nbr: &'a [u32],
    pub out_start: &'a [u32],
    /// Each edge `(tester, tested)`; an out-list is a run of it.
    pub edges: &'a [(u32, u32)],
    pub out_pos: &'a [u32],
    /// Edge index of each in-list position (the inverse of `out_pos`).
    pub in_edge: &'a [u32],
}

/// A directed diagnostic graph with named nodes and sorted, unique edges.
///
/// The arrays are shared, never changed after construction: a clone (a
/// job that hands the graph of its worst window to its caller) costs a few
/// reference counts, not a copy of a million-execution graph.
#[derive(Clone)]
pub struct DiagGraph {
    names: Arc<Names>,
    edges: Arc<Vec<(u32, u32)>>,
    in_start: Arc<Vec<u32>>,
    in_nbr: Arc<Vec<u32>>,
    out_start: Arc<Vec<u32>>,
    out_pos: Arc<Vec<u32>>,
    /// Edge index of each in-list position (so syndromes can be read from
    /// the tested side).
    in_edge: Arc<Vec<u32>>,
}

impl fmt::Debug for DiagGraph {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("DiagGraph")
            .field("nodes", &self.node_count())
            .field("edges", &self.edges.len())
            .finish()
    }
}

impl DiagGraph {
    /// Builds a graph from node names and `(tester, tested)` index pairs.
    ///
    /// Duplicate edges are merged; self-loops and out-of-range indices are
    /// errors. Runs in `O(n + |E| log |E|)`.
    ///
    /// ```
    /// use persys_plan::graph::DiagGraph;
    /// let g = DiagGraph::from_edges(
    ///     vec!["a".into(), "b".into(), "c".into()],
    ///     [(0, 1), (1, 2), (2, 0), (0, 1)],
    /// ).unwrap();
    /// assert_eq!(g.node_count(), 3);
    /// assert_eq!(g.edge_count(), 3);
    /// ```
    pub fn from_edges(
        names: Vec<String>,
        edges: impl IntoIterator<Item = (u32, u32)>,
    ) -> Result<Self, GraphError> {
        let n = names.len();
        check_size(n, 0)?;
        {
            let mut seen: HashMap<&str, ()> = HashMap::with_capacity(n);
            for name in &names {
                if seen.insert(name.as_str(), ()).is_some() {
                    return Err(GraphError::DuplicateName { name: name.clone() });
                }
            }
        }
        Self::from_distinct_names(Names::from(names), edges.into_iter().collect())
    }

    /// [`DiagGraph::from_edges`] for names already known to be distinct
    /// (the certificate reader has indexed them): the edges are checked,
    /// and sorted only when they are not sorted already, as they are in
    /// every file the tool writes.
    pub(crate) fn from_distinct_names(
        names: Names,
        mut list: Vec<(u32, u32)>,
    ) -> Result<Self, GraphError> {
        let n = names.len();
        check_size(n, list.len())?;
        let mut sorted_unique = true;
        for (i, &(u, v)) in list.iter().enumerate() {
            if u as usize >= n || v as usize >= n {
                return Err(GraphError::NodeOutOfRange {
                    tester: u,
                    tested: v,
                    n: n as u32,
                });
            }
            if u == v {
                return Err(GraphError::SelfLoop {
                    name: names[u as usize].to_string(),
                });
            }
            sorted_unique &= i == 0 || list[i - 1] < (u, v);
        }
        if !sorted_unique {
            list.sort_unstable();
            list.dedup();
        }
        Ok(Self::from_sorted_unique(Arc::new(names), list))
    }

    /// Builds from edges already sorted, unique, in range and loop-free.
    /// Used for subgraphs, whose edges come from a valid graph.
    pub(crate) fn from_sorted_unique(names: Arc<Names>, edges: Vec<(u32, u32)>) -> Self {
        let n = names.len();
        let m = edges.len();
        let mut in_start = vec![0u32; n + 1];
        let mut out_start = vec![0u32; n + 1];
        for &(u, v) in &edges {
            in_start[v as usize + 1] += 1;
            out_start[u as usize + 1] += 1;
        }
        for i in 0..n {
            in_start[i + 1] += in_start[i];
            out_start[i + 1] += out_start[i];
        }
        let mut in_nbr = vec![0u32; m];
        let mut in_fill = in_start.clone();
        // Edges are sorted by tester, so each tested node's list comes out
        // sorted by tester too; out lists are contiguous runs of `edges`.
        let mut out_pos = vec![0u32; m];
        let mut in_edge = vec![0u32; m];
        for (e, &(u, v)) in edges.iter().enumerate() {
            let p = in_fill[v as usize];
            in_nbr[p as usize] = u;
            in_edge[p as usize] = e as u32;
            in_fill[v as usize] += 1;
            out_pos[e] = p;
        }
        DiagGraph {
            names,
            edges: Arc::new(edges),
            in_start: Arc::new(in_start),
            in_nbr: Arc::new(in_nbr),
            out_start: Arc::new(out_start),
            out_pos: Arc::new(out_pos),
            in_edge: Arc::new(in_edge),
        }
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.names.len()
    }

    /// Number of (distinct) edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// All edges as `(tester, tested)` index pairs, sorted.
    pub fn edges(&self) -> &[(u32, u32)] {
        &self.edges
    }

    /// Index of edge `(u, v)` in [`Self::edges`], if present.
    pub fn edge_index(&self, u: NodeId, v: NodeId) -> Option<usize> {
        let lo = self.out_start[u.index()] as usize;
        let hi = self.out_start[u.index() + 1] as usize;
        self.edges[lo..hi]
            .binary_search_by_key(&v.0, |&(_, w)| w)
            .ok()
            .map(|i| lo + i)
    }

    /// Name of a node.
    pub fn name(&self, v: NodeId) -> &str {
        &self.names[v.index()]
    }

    /// All node names, indexed by node.
    pub fn names(&self) -> &Names {
        &self.names
    }

    pub(crate) fn shared_names(&self) -> Arc<Names> {
        Arc::clone(&self.names)
    }

    /// A map from names to nodes, for readers that resolve names.
    pub fn name_index(&self) -> HashMap<&str, NodeId> {
        self.names
            .iter()
            .enumerate()
            .map(|(i, s)| (s, NodeId(i as u32)))
            .collect()
    }

    /// Nodes that test `v` (its in-neighbours), sorted.
    pub fn testers(&self, v: NodeId) -> &[u32] {
        let lo = self.in_start[v.index()] as usize;
        let hi = self.in_start[v.index() + 1] as usize;
        &self.in_nbr[lo..hi]
    }

    /// Nodes that `u` tests (its out-neighbours), sorted: the tested
    /// side of `u`'s run of [`Self::edges`] (kept once, not as a list of
    /// its own).
    pub fn tested_by(&self, u: NodeId) -> impl ExactSizeIterator<Item = u32> + Clone + '_ {
        self.edges[self.out_edges(u)].iter().map(|&(_, w)| w)
    }

    /// In-degree of `v`.
    pub fn in_degree(&self, v: NodeId) -> usize {
        (self.in_start[v.index() + 1] - self.in_start[v.index()]) as usize
    }

    /// Edge indices of the edges into `v`, aligned with [`Self::testers`].
    pub fn in_edges(&self, v: NodeId) -> &[u32] {
        let lo = self.in_start[v.index()] as usize;
        let hi = self.in_start[v.index() + 1] as usize;
        &self.in_edge[lo..hi]
    }

    /// Edge indices of the edges out of `u` (a contiguous range, aligned
    /// with [`Self::tested_by`]).
    pub fn out_edges(&self, u: NodeId) -> std::ops::Range<usize> {
        self.out_start[u.index()] as usize..self.out_start[u.index() + 1] as usize
    }

    /// Out-degree of `u`.
    pub fn out_degree(&self, u: NodeId) -> usize {
        (self.out_start[u.index() + 1] - self.out_start[u.index()]) as usize
    }

    /// Raw CSR views for the flow engine: (in_start, in_nbr, out_start,
    /// edges, out_pos), where `out_pos[e]` is the position of edge `e`'s
    /// tester in the tested node's in-list.
    pub(crate) fn csr(&self) -> Csr<'_> {
        Csr {
            in_start: &self.in_start,
            in_nbr: &self.in_nbr,
            out_start: &self.out_start,
            edges: &self.edges,
            out_pos: &self.out_pos,
            in_edge: &self.in_edge,
        }
    }

    /// The subgraph on the same nodes keeping the edges for which `keep`
    /// returns true (called with the edge index).
    pub fn edge_subgraph(&self, mut keep: impl FnMut(usize) -> bool) -> DiagGraph {
        let edges: Vec<(u32, u32)> = self
            .edges
            .iter()
            .enumerate()
            .filter(|(e, _)| keep(*e))
            .map(|(_, &p)| p)
            .collect();
        DiagGraph::from_sorted_unique(self.shared_names(), edges)
    }

    /// Whether `u` tests `v`.
    pub fn has_edge(&self, u: NodeId, v: NodeId) -> bool {
        self.edge_index(u, v).is_some()
    }

    /// Whether the pair `(f1, f2)` of fault sets can produce a common
    /// syndrome: no edge goes from outside `f1 ∪ f2` into `f1 Δ f2`
    /// (docs/theory.md §1). `O(n + |E|)`.
    pub fn indistinguishable(&self, f1: &[NodeId], f2: &[NodeId]) -> bool {
        let n = self.node_count();
        let mut in1 = vec![false; n];
        let mut in2 = vec![false; n];
        for v in f1 {
            in1[v.index()] = true;
        }
        for v in f2 {
            in2[v.index()] = true;
        }
        self.edges.iter().all(|&(u, w)| {
            let (u, w) = (u as usize, w as usize);
            in1[u] || in2[u] || in1[w] == in2[w]
        })
    }

    /// The node with index `i`, if the graph has one.
    pub fn node(&self, i: usize) -> Option<NodeId> {
        (i < self.node_count()).then_some(NodeId(i as u32))
    }

    /// Every node, in index order.
    pub fn node_ids(&self) -> impl ExactSizeIterator<Item = NodeId> + '_ {
        (0..self.node_count() as u32).map(NodeId)
    }

    /// The node with this name, if any (`O(n)`; use [`Self::name_index`]
    /// for many look-ups).
    pub fn node_by_name(&self, name: &str) -> Option<NodeId> {
        self.names
            .iter()
            .position(|s| s == name)
            .map(|i| NodeId(i as u32))
    }
}

/// Node and edge counts within what the graph's `u32` indices hold
/// ([`Limits::MAX_LIMIT`](crate::limits::Limits::MAX_LIMIT) each).
fn check_size(n: usize, m: usize) -> Result<(), GraphError> {
    let max = crate::limits::Limits::MAX_LIMIT;
    if n > max {
        return Err(GraphError::TooLarge { n, max });
    }
    if m > max {
        return Err(GraphError::TooManyEdges { m, max });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_past_the_u32_indices_are_errors() {
        let max = crate::limits::Limits::MAX_LIMIT;
        assert!(check_size(max, max).is_ok());
        assert!(
            matches!(check_size(max + 1, 0), Err(GraphError::TooLarge { n, .. }) if n == max + 1)
        );
        assert!(
            matches!(check_size(0, max + 1), Err(GraphError::TooManyEdges { m, .. }) if m == max + 1)
        );
    }

    #[test]
    fn a_set_is_ascending_without_repeats_however_built() {
        let ids = |xs: &[u32]| xs.iter().map(|&x| NodeId(x)).collect::<Vec<_>>();
        assert_eq!(&NodeSet::one(NodeId(7))[..], &ids(&[7])[..]);
        let built = NodeSet::new(ids(&[5, 1, 5, 3]));
        assert_eq!(&built[..], &ids(&[1, 3, 5])[..]);
        let collected: NodeSet = ids(&[9, 2, 2]).into_iter().collect();
        assert_eq!(collected.into_vec(), ids(&[2, 9]));
        assert!(NodeSet::default().is_empty());
        assert_eq!(NodeSet::new(ids(&[4])), NodeSet::one(NodeId(4)));
    }
}
