//! Consistent fault sets by enumeration, for property tests on graphs with
//! at most 16 nodes: the slow, obviously right reference for the search.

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

/// Every consistent fault set of size at most `t`, sorted, or `None` for
/// graphs with more than 16 nodes.
pub fn consistent_sets_brute(g: &DiagGraph, s: &Syndrome, t: usize) -> Option<Vec<Vec<NodeId>>> {
    let n = g.node_count();
    if n > 16 {
        return None;
    }
    let mut sets: Vec<Vec<NodeId>> = (0u32..(1u32 << n))
        .filter(|mask| mask.count_ones() as usize <= t)
        .map(|mask| {
            (0..n as u32)
                .filter(|i| mask & (1 << i) != 0)
                .map(NodeId)
                .collect::<Vec<_>>()
        })
        .filter(|f| is_consistent(g, s, f))
        .collect();
    sets.sort();
    Some(sets)
}

/// The sound verdict by enumeration: `(certainly_faulty, undetermined)`
/// over every consistent set of size at most `t`, and how many such sets
/// exist; `None` for graphs with more than 16 nodes.
pub fn verdict_brute(
    g: &DiagGraph,
    s: &Syndrome,
    t: usize,
) -> Option<(Vec<NodeId>, Vec<NodeId>, usize)> {
    let sets = consistent_sets_brute(g, s, t)?;
    let mut count = vec![0usize; g.node_count()];
    for f in &sets {
        for v in f {
            count[v.index()] += 1;
        }
    }
    let certain = g
        .node_ids()
        .filter(|v| !sets.is_empty() && count[v.index()] == sets.len())
        .collect();
    let undetermined = g
        .node_ids()
        .filter(|v| count[v.index()] > 0 && count[v.index()] < sets.len())
        .collect();
    Some((certain, undetermined, sets.len()))
}
