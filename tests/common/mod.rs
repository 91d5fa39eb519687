//! Graph builders shared by the tests.

#![allow(dead_code)]

use persys_plan::graph::DiagGraph;

/// Names p0..p{n-1}.
pub fn names(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("p{i}")).collect()
}

/// A graph from index pairs.
pub fn graph(n: usize, edges: impl IntoIterator<Item = (u32, u32)>) -> DiagGraph {
    DiagGraph::from_edges(names(n), edges).unwrap()
}

/// The complete digraph K_n.
pub fn complete(n: usize) -> DiagGraph {
    let n32 = n as u32;
    graph(
        n,
        (0..n32).flat_map(|u| (0..n32).filter(move |&v| v != u).map(move |v| (u, v))),
    )
}

/// Preparata's D_{1,t}: unit i tests units i+1, ..., i+t (mod n).
pub fn d1t(n: usize, t: usize) -> DiagGraph {
    let n32 = n as u32;
    graph(
        n,
        (0..n32).flat_map(|u| (1..=t as u32).map(move |d| (u, (u + d) % n32))),
    )
}

/// The hypercube Q_d with every link tested both ways.
pub fn hypercube(d: u32) -> DiagGraph {
    let n = 1u32 << d;
    graph(
        n as usize,
        (0..n).flat_map(|u| (0..d).map(move |b| (u, u ^ (1 << b)))),
    )
}

/// A directed ring.
pub fn ring(n: usize) -> DiagGraph {
    let n32 = n as u32;
    graph(n, (0..n32).map(|u| (u, (u + 1) % n32)))
}

/// Two complete digraphs on m nodes sharing node 0.
pub fn two_cliques(m: usize) -> DiagGraph {
    let n = 2 * m - 1;
    let a: Vec<u32> = (0..m as u32).collect();
    let b: Vec<u32> = std::iter::once(0).chain(m as u32..n as u32).collect();
    let mut edges = Vec::new();
    for side in [&a, &b] {
        for &u in side.iter() {
            for &v in side.iter() {
                if u != v {
                    edges.push((u, v));
                }
            }
        }
    }
    graph(n, edges)
}

/// A random digraph from a seed: each ordered pair with probability `p`.
pub fn random(n: usize, p: f64, seed: u64) -> DiagGraph {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut edges = Vec::new();
    for u in 0..n as u32 {
        for v in 0..n as u32 {
            if u != v && rng.random_bool(p) {
                edges.push((u, v));
            }
        }
    }
    graph(n, edges)
}
