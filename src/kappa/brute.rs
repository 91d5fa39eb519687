//! kappa straight from the definition, for property tests on tiny graphs.
//!
//! Enumerates every ordered pair of fault sets as bit masks and finds the
//! smallest `max(|F1|, |F2|)` over different pairs that no edge tells apart
//! (no edge from outside `F1 ∪ F2` into `F1 Δ F2`). `O(4^n)`: only for
//! `n <= 12`.

use crate::graph::{DiagGraph, NodeId};

/// Largest node count accepted.
pub const BRUTE_MAX_NODES: usize = 12;

/// kappa and one indistinguishable pair attaining it, by exhaustive search.
/// Returns `None` for graphs larger than [`BRUTE_MAX_NODES`] or empty ones.
pub fn kappa_brute(g: &DiagGraph) -> Option<(usize, Vec<NodeId>, Vec<NodeId>)> {
    let n = g.node_count();
    if n == 0 || n > BRUTE_MAX_NODES {
        return None;
    }
    let full: u32 = (1u32 << n) - 1;
    let out: Vec<u32> = (0..n as u32)
        .map(|u| g.tested_by(NodeId(u)).fold(0u32, |m, w| m | (1u32 << w)))
        .collect();
    // exposed[U] = nodes tested by someone outside U.
    let exposed: Vec<u32> = (0..=full)
        .map(|union| {
            let mut e = 0;
            for (u, &o) in out.iter().enumerate() {
                if union & (1 << u) == 0 {
                    e |= o;
                }
            }
            e
        })
        .collect();
    let mut best: Option<(usize, u32, u32)> = None;
    for f1 in 0..=full {
        for f2 in (f1 + 1)..=full {
            let size = f1.count_ones().max(f2.count_ones()) as usize;
            if best.is_some_and(|(b, _, _)| size >= b) {
                continue;
            }
            if exposed[(f1 | f2) as usize] & (f1 ^ f2) == 0 {
                best = Some((size, f1, f2));
            }
        }
    }
    let (size, f1, f2) = best?;
    let ids = |m: u32| {
        (0..n as u32)
            .filter(|i| m & (1 << i) != 0)
            .map(NodeId)
            .collect()
    };
    Some((size - 1, ids(f1), ids(f2)))
}
