//! Cheap certified bounds on kappa, in `O(n + |E| log d)`.
//!
//! **Upper bound.** `U = min(δ⁻, floor((n - 1) / 2))` where `δ⁻` is the
//! least in-degree: the closed form (docs/theory.md §2) evaluated at
//! `S = {v}` gives `kappa <= indeg(v)`, and at `S = V` gives
//! `kappa <= ceil(n/2) - 1 = floor((n-1)/2)`.
//!
//! **Lower bound (a generalised Hakimi–Amin condition).** Hakimi and Amin
//! showed that a graph in which no two nodes test each other reaches `U`.
//! The argument below extends it to graphs with mutual pairs. Let `μ` be the
//! largest number of mutual partners of any node (`u` and `w` are partners
//! when each tests the other) and `Δ⁺` the largest out-degree. Take any `S`
//! with `1 <= s = |S| <= n - 1`.
//!
//! * At least `δ⁻ s` edges enter nodes of `S`.
//! * At most `C(s,2) + M(s)` of them start inside `S`, where
//!   `M(s) = min(floor(s μ / 2), C(s,2))` bounds the mutual pairs inside `S`
//!   (each pair of nodes carries at most one edge, or two if mutual).
//! * The rest start in `∂S`, and each node of `∂S` tests at most
//!   `min(s, Δ⁺)` nodes of `S`, so
//!   `|∂S| >= ceil((δ⁻ s - C(s,2) - M(s)) / min(s, Δ⁺))` when the numerator
//!   is positive, and `|∂S| >= 0` always.
//!
//! So `ceil(s/2) + |∂S| >= f(s)` with `f(s) = ceil(s/2) + that bound`, and
//! `S = V` gives `ceil(n/2)`. Hence
//! `kappa >= min(ceil(n/2), min_{1<=s<n} f(s)) - 1`. With `μ = 0` this is
//! exactly `U` (the Hakimi–Amin theorem): for `s <= 2δ⁻` the bound is at
//! least `s/2 + δ⁻ - (s-1)/2 > δ⁻`, and for larger `s` already
//! `ceil(s/2) > δ⁻`. The bound never exceeds `U` (it is a lower bound on the
//! exact value, which is at most `U`), and the two are equal on every graph
//! without mutual tests.

use crate::graph::{DiagGraph, NodeId};

/// A certified interval `[lower, upper]` containing kappa.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KappaBounds {
    /// Proven lower bound.
    pub lower: usize,
    /// Proven upper bound `min(δ⁻, floor((n-1)/2))`.
    pub upper: usize,
}

/// `min(δ⁻, floor((n-1)/2))`, with a node of least in-degree. `n >= 1`.
pub fn upper_bound(g: &DiagGraph) -> (usize, Option<NodeId>) {
    let n = g.node_count();
    let half = n.saturating_sub(1) / 2;
    let (deg, v) = (0..n as u32)
        .map(|v| (g.in_degree(NodeId(v)), NodeId(v)))
        .min()
        .map_or((0, None), |(d, v)| (d, Some(v)));
    if deg <= half {
        (deg, v)
    } else {
        (half, None)
    }
}

/// The certified interval described in the module docs. `n >= 1`.
pub fn bounds(g: &DiagGraph) -> KappaBounds {
    let n = g.node_count();
    let (upper, _) = upper_bound(g);
    let delta_in = (0..n as u32)
        .map(|v| g.in_degree(NodeId(v)))
        .min()
        .unwrap_or(0) as u128;
    let delta_out = (0..n as u32)
        .map(|v| g.out_degree(NodeId(v)))
        .max()
        .unwrap_or(0) as u128;
    let mu = (0..n as u32)
        .map(|v| mutual(g, NodeId(v)))
        .max()
        .unwrap_or(0) as u128;
    let mut best = (n as u128).div_ceil(2);
    for s in 1..n as u128 {
        let pairs = s * (s - 1) / 2;
        let mutual = (s * mu / 2).min(pairs);
        let need = (delta_in * s).saturating_sub(pairs + mutual);
        let per = s.min(delta_out).max(1);
        let f = s.div_ceil(2) + need.div_ceil(per);
        best = best.min(f);
        // f(s) >= ceil(s/2), so larger s cannot go lower.
        if s.div_ceil(2) >= best {
            break;
        }
    }
    let lower = (best as usize).saturating_sub(1).min(upper);
    KappaBounds { lower, upper }
}

/// The nodes `v` tests that also test `v`: one merge of its two sorted
/// neighbour lists (out-neighbours by tested node, testers by tester), with
/// no edge lookup (this runs for every node of every window).
fn mutual(g: &DiagGraph, v: NodeId) -> usize {
    let (out, inn) = (&g.edges()[g.out_edges(v)], g.testers(v));
    let (mut i, mut j, mut both) = (0, 0, 0);
    while i < out.len() && j < inn.len() {
        match out[i].1.cmp(&inn[j]) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => {
                both += 1;
                i += 1;
                j += 1;
            }
        }
    }
    both
}

#[cfg(test)]
mod tests {
    use crate::graph::{DiagGraph, NodeId};
    use crate::kappa::bounds::mutual;

    /// The merge counts what an edge lookup per out-neighbour counts.
    #[test]
    fn mutual_counts_two_way_pairs() {
        let mut seen = 0;
        for seed in 0..20u64 {
            // Random digraphs from a small linear congruential generator.
            let n = 12 + seed as u32 % 7;
            let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            let mut edges = Vec::new();
            for u in 0..n {
                for v in 0..n {
                    x = x
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    if u != v && (x >> 33) % 3 == 0 {
                        edges.push((u, v));
                    }
                }
            }
            let names = (0..n).map(|i| format!("p{i}")).collect();
            let g = DiagGraph::from_edges(names, edges).unwrap();
            for v in g.node_ids() {
                let by_lookup = g.tested_by(v).filter(|&w| g.has_edge(NodeId(w), v)).count();
                assert_eq!(mutual(&g, v), by_lookup);
                seen += by_lookup;
            }
        }
        assert!(seen > 0, "no two-way pair in the sample");
    }
}
