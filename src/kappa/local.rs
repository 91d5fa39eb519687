//! Local diagnosability (docs/theory.md §11): for each node `v`,
//! `kappa_v = min over S containing v of (ceil(|S|/2) + |∂S|) - 1`, the
//! largest `t` such that any two fault sets of size at most `t` with a
//! common syndrome agree on `v`. kappa is the least `kappa_v`.

use super::flow::local_minima;
use crate::graph::{DiagGraph, NodeId, NodeSet};

/// One node's local diagnosability with the set that limits it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocalKappa {
    /// `kappa_v`.
    pub kappa: usize,
    /// A smallest set `S` containing `v` that attains it.
    pub witness: NodeSet,
}

/// `kappa_v` for every node, in node order (one maximum flow per node, in
/// parallel, written down without a search where the node alone is a
/// minimising set; the result does not depend on the thread count).
pub fn local_kappas(g: &DiagGraph) -> Vec<LocalKappa> {
    local_minima(g)
        .into_iter()
        .map(|(twice, witness)| {
            // twice = min (|S| + 2|∂S|); ceil of half of it, minus one.
            LocalKappa {
                kappa: twice.div_ceil(2).saturating_sub(1),
                witness,
            }
        })
        .collect()
}

/// `kappa_v` by enumerating every set containing `v` (graphs of at most 16
/// nodes): the reference for the property tests.
pub fn local_kappa_brute(g: &DiagGraph, v: NodeId) -> Option<usize> {
    let n = g.node_count();
    if n > 16 {
        return None;
    }
    let mut best = usize::MAX;
    for mask in 1u32..(1 << n) {
        if mask & (1 << v.index()) == 0 {
            continue;
        }
        let inside = |x: u32| mask & (1 << x) != 0;
        let mut boundary = 0u32;
        for &(a, b) in g.edges() {
            if inside(b) && !inside(a) {
                boundary |= 1 << a;
            }
        }
        let value = (mask.count_ones() as usize).div_ceil(2) + boundary.count_ones() as usize;
        best = best.min(value);
    }
    Some(best - 1)
}
