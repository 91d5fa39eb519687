//! The polynomial identifier for at most kappa faults (after Dahbura and
//! Masson, 1984; docs/theory.md §6).
//!
//! 1. For every node `u`, assume `u` fault-free and propagate what follows
//!    (a fault-free node's verdicts are true; a node that fails a fault-free
//!    node is faulty; a node that passes a faulty node is faulty). A
//!    contradiction, or more than `t` forced faults, makes `u` faulty for
//!    certain; otherwise `IF(u)` is the set it forced faulty.
//! 2. The implied-fault graph `L` has an edge `{u, x}` for every
//!    `x ∈ IF(u)` (both not certain). The true fault set covers every edge.
//! 3. With at most `t` faults in a `t`-diagnosable graph the fault set is the
//!    unique minimum vertex cover of `L` (plus the certain nodes). It is found
//!    with a maximum matching of `L`'s bipartite double cover (Hopcroft–Karp)
//!    and König's theorem: the nodes whose left and right copies are both in
//!    the minimum cover.
//!
//! The answer is checked for consistency before it is returned, so `None`
//! means the assumption "at most `t` faults" does not hold (or the graph is
//! not `t`-diagnosable). Time `O(n · |E|)` for the propagations plus
//! `O(|E_L| sqrt(n))` for the matching; space `O(n + |E| + |E_L|)`.

use std::collections::VecDeque;

use super::{is_consistent, Syndrome};
use crate::graph::{DiagGraph, NodeId};

const GOOD: u8 = 1;
const FAULTY: u8 = 2;

/// The fault set, if at most `t` nodes are faulty and `g` is
/// `t`-diagnosable; `None` when the result is not consistent.
pub fn identify_matching(g: &DiagGraph, syndrome: &Syndrome, t: usize) -> Option<Vec<NodeId>> {
    if !syndrome.fits(g) {
        return None;
    }
    let n = g.node_count();
    let (certain, implied) = implications(g, syndrome.bits(), t);
    // Implied-fault graph on the uncertain nodes, as adjacency of the
    // bipartite double cover (left u -> right x and left x -> right u).
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
    for u in 0..n {
        if certain[u] {
            continue;
        }
        for &x in &implied[u] {
            if !certain[x as usize] && x as usize != u {
                adj[u].push(x);
                adj[x as usize].push(u as u32);
            }
        }
    }
    for a in &mut adj {
        a.sort_unstable();
        a.dedup();
    }
    let (z_left, z_right) = konig_sides(&adj, n);
    let mut faulty: Vec<NodeId> = (0..n)
        .filter(|&v| {
            certain[v] || {
                let in_left_cover = !adj[v].is_empty() && !z_left[v];
                let in_right_cover = z_right[v];
                in_left_cover && in_right_cover
            }
        })
        .map(|v| NodeId(v as u32))
        .collect();
    faulty.sort_unstable();
    (faulty.len() <= t && is_consistent(g, syndrome, &faulty)).then_some(faulty)
}

/// For every node `u`, what assuming `u` fault-free implies: `certain[u]`
/// when that leads to a contradiction or more than `t` faults (so `u` is
/// faulty in every consistent set of at most `t`), else the faults it
/// implies.
fn implications(g: &DiagGraph, bits: &[bool], t: usize) -> (Vec<bool>, Vec<Vec<u32>>) {
    let n = g.node_count();
    let mut certain = vec![false; n];
    let mut implied: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut status = vec![0u8; n];
    let mut stamp = vec![0u32; n];
    let mut queue: VecDeque<u32> = VecDeque::new();
    for u in 0..n as u32 {
        let cur = u + 1;
        let mut faulty: Vec<u32> = Vec::new();
        let mut ok = true;
        queue.clear();
        let set = |x: u32,
                   val: u8,
                   stamp: &mut [u32],
                   status: &mut [u8],
                   queue: &mut VecDeque<u32>,
                   faulty: &mut Vec<u32>|
         -> bool {
            if stamp[x as usize] == cur {
                return status[x as usize] == val;
            }
            stamp[x as usize] = cur;
            status[x as usize] = val;
            if val == FAULTY {
                faulty.push(x);
            }
            queue.push_back(x);
            true
        };
        set(u, GOOD, &mut stamp, &mut status, &mut queue, &mut faulty);
        while let Some(x) = queue.pop_front() {
            if faulty.len() > t {
                ok = false;
                break;
            }
            let xid = NodeId(x);
            if status[x as usize] == GOOD {
                for e in g.out_edges(xid) {
                    let w = g.edges()[e].1;
                    let val = if bits[e] { FAULTY } else { GOOD };
                    if !set(w, val, &mut stamp, &mut status, &mut queue, &mut faulty) {
                        ok = false;
                        break;
                    }
                }
                if ok {
                    for (&y, &e) in g.testers(xid).iter().zip(g.in_edges(xid)) {
                        if bits[e as usize]
                            && !set(y, FAULTY, &mut stamp, &mut status, &mut queue, &mut faulty)
                        {
                            ok = false;
                            break;
                        }
                    }
                }
            } else {
                for (&z, &e) in g.testers(xid).iter().zip(g.in_edges(xid)) {
                    if !bits[e as usize]
                        && !set(z, FAULTY, &mut stamp, &mut status, &mut queue, &mut faulty)
                    {
                        ok = false;
                        break;
                    }
                }
            }
            if !ok {
                break;
            }
        }
        if !ok || faulty.len() > t {
            certain[u as usize] = true;
        } else {
            implied[u as usize] = faulty;
        }
    }
    (certain, implied)
}

/// König's theorem on the bipartite double cover `adj`: the vertices
/// reachable from unmatched left vertices by alternating paths, on the
/// left and on the right (the cover is the left ones outside and the right
/// ones inside).
fn konig_sides(adj: &[Vec<u32>], n: usize) -> (Vec<bool>, Vec<bool>) {
    let (match_l, match_r) = hopcroft_karp(adj, n);
    let mut z_left = vec![false; n];
    let mut z_right = vec![false; n];
    let mut q: VecDeque<u32> = VecDeque::new();
    for u in 0..n {
        if match_l[u] == u32::MAX && !adj[u].is_empty() {
            z_left[u] = true;
            q.push_back(u as u32);
        }
    }
    while let Some(u) = q.pop_front() {
        for &x in &adj[u as usize] {
            if z_right[x as usize] || match_l[u as usize] == x {
                continue;
            }
            z_right[x as usize] = true;
            let m = match_r[x as usize];
            if m != u32::MAX && !z_left[m as usize] {
                z_left[m as usize] = true;
                q.push_back(m);
            }
        }
    }
    (z_left, z_right)
}

/// Maximum bipartite matching (left and right both `0..n`), Hopcroft–Karp.
fn hopcroft_karp(adj: &[Vec<u32>], n: usize) -> (Vec<u32>, Vec<u32>) {
    const NONE: u32 = u32::MAX;
    let mut match_l = vec![NONE; n];
    let mut match_r = vec![NONE; n];
    let mut dist = vec![u32::MAX; n];
    loop {
        // BFS layering from free left vertices.
        let mut q: VecDeque<u32> = VecDeque::new();
        for u in 0..n {
            if match_l[u] == NONE && !adj[u].is_empty() {
                dist[u] = 0;
                q.push_back(u as u32);
            } else {
                dist[u] = u32::MAX;
            }
        }
        let mut found = false;
        while let Some(u) = q.pop_front() {
            for &x in &adj[u as usize] {
                let m = match_r[x as usize];
                if m == NONE {
                    found = true;
                } else if dist[m as usize] == u32::MAX {
                    dist[m as usize] = dist[u as usize] + 1;
                    q.push_back(m);
                }
            }
        }
        if !found {
            break;
        }
        // DFS along the layers, iteratively to bound the stack.
        let mut it = vec![0usize; n];
        for s in 0..n {
            if match_l[s] != NONE || adj[s].is_empty() {
                continue;
            }
            let mut path: Vec<u32> = vec![s as u32];
            while let Some(&u) = path.last() {
                let ui = u as usize;
                if it[ui] >= adj[ui].len() {
                    dist[ui] = u32::MAX;
                    path.pop();
                    continue;
                }
                let x = adj[ui][it[ui]];
                it[ui] += 1;
                let m = match_r[x as usize];
                if m == NONE {
                    // Augment along the path: each left vertex on it takes
                    // the right vertex it last tried.
                    let mut right = x;
                    while let Some(l) = path.pop() {
                        let prev = match_l[l as usize];
                        match_l[l as usize] = right;
                        match_r[right as usize] = l;
                        right = prev;
                    }
                    break;
                } else if dist[m as usize] == dist[ui].wrapping_add(1) {
                    path.push(m);
                }
            }
        }
    }
    (match_l, match_r)
}
