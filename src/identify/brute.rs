//! All minimum consistent fault sets by enumeration, for property tests on
//! graphs with at most 16 nodes.

use super::{is_consistent, Syndrome};
use crate::graph::{DiagGraph, NodeId};

/// Every minimum consistent fault set of size at most `t`, sorted, or
/// `None` for graphs with more than 16 nodes.
pub fn minimum_sets_brute(g: &DiagGraph, s: &Syndrome, t: usize) -> Option<Vec<Vec<NodeId>>> {
    let n = g.node_count();
    if n > 16 {
        return None;
    }
    let mut best: Option<usize> = None;
    let mut sets = Vec::new();
    for mask in 0u32..(1u32 << n) {
        let size = mask.count_ones() as usize;
        if size > t || best.is_some_and(|b| size > b) {
            continue;
        }
        let f: Vec<NodeId> = (0..n as u32)
            .filter(|i| mask & (1 << i) != 0)
            .map(NodeId)
            .collect();
        if is_consistent(g, s, &f) {
            if best.is_none_or(|b| size < b) {
                best = Some(size);
                sets.clear();
            }
            sets.push(f);
        }
    }
    sets.sort();
    Some(sets)
}
