//! The unique consistent fault set on a graph of at most 64 nodes, with
//! the bound at most kappa and every outcome present: the question a
//! monitor asks per syndrome on a small graph, answered over bit sets on
//! the stack, with no allocation but the answer.
//!
//! The search is [`super::search`]'s branch and propagate with sets as
//! words: a state is the faulty set `F` and the fault-free set `G`; making
//! a set faulty closes it under passing testers (a fault-free tester would
//! have failed a faulty node, so every tester that passed one is faulty),
//! and making `u` fault-free makes faulty every node `u` failed and every
//! tester that failed `u`. A state with a tester that passed a faulty node
//! in `G`, or with more than `T` faulty nodes, is dead. The search branches
//! on a failed test that neither end covers yet (its tester faulty, or its
//! tester fault-free), and a leaf, where every failed test is covered, is
//! consistent with the rest fault-free. With `T <= kappa` at most one
//! consistent set of size at most `T` exists (docs/theory.md §8), so the
//! first leaf is the answer.

use super::{SearchLimit, Syndrome};
use crate::graph::{DiagGraph, NodeId};

/// The set found (or none), or the cap that stopped the search.
pub(super) type Found = Result<Option<Vec<NodeId>>, SearchLimit>;

/// The largest graph this engine takes.
pub(super) const MAX_NODES: usize = 64;

/// The syndrome as sets: for each node, the testers that passed it, the
/// nodes it failed and the testers that failed it.
struct Sets {
    passed_by: [u64; MAX_NODES],
    fails: [u64; MAX_NODES],
    failed_by: [u64; MAX_NODES],
    /// Every node.
    all: u64,
    t: u32,
    visited: u64,
    limit: u64,
}

fn bit(x: usize) -> u64 {
    1u64 << x
}

/// The nodes of a set, ascending.
fn members(mut s: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (s != 0).then(|| {
            let x = s.trailing_zeros() as usize;
            s &= s - 1;
            x
        })
    })
}

impl Sets {
    /// `f` with `add` made faulty and closed under passing testers, or
    /// `None` when that meets `g` or exceeds the bound.
    fn faulty(&self, mut f: u64, g: u64, add: u64) -> Option<u64> {
        let mut new = add & !f;
        while new != 0 {
            if new & g != 0 {
                return None;
            }
            f |= new;
            if f.count_ones() > self.t {
                return None;
            }
            let mut next = 0;
            for y in members(new) {
                next |= self.passed_by[y];
            }
            new = next & !f;
        }
        Some(f)
    }

    /// The state with `u` fault-free, or `None` when that contradicts it.
    fn fault_free(&self, f: u64, g: u64, u: usize) -> Option<(u64, u64)> {
        if f & bit(u) != 0 {
            return None;
        }
        let g = g | bit(u);
        Some((self.faulty(f, g, self.fails[u] | self.failed_by[u])?, g))
    }

    /// The first consistent leaf below `(f, g)`.
    fn first(&mut self, f: u64, g: u64) -> Result<Option<u64>, SearchLimit> {
        self.visited += 1;
        if self.visited > self.limit {
            return Err(SearchLimit {
                limit: self.limit,
                bound: self.t as usize,
            });
        }
        // Uncovered failed tests, and a lower bound on the faults they
        // still need: a greedy matching of them (disjoint ones need a
        // faulty node each).
        let mut branch = None;
        let (mut used, mut need) = (f, 0u32);
        for u in members(self.all & !f) {
            let open = self.fails[u] & !f;
            if open == 0 {
                continue;
            }
            branch.get_or_insert(u);
            if used & bit(u) == 0 {
                let free = open & !used;
                if free != 0 {
                    used |= bit(u) | (free & free.wrapping_neg());
                    need += 1;
                }
            }
        }
        let Some(u) = branch else {
            return Ok(Some(f));
        };
        if f.count_ones() + need > self.t {
            return Ok(None);
        }
        if let Some(f1) = self.faulty(f, g, bit(u)) {
            if let Some(found) = self.first(f1, g)? {
                return Ok(Some(found));
            }
        }
        match self.fault_free(f, g, u) {
            Some((f2, g2)) => self.first(f2, g2),
            None => Ok(None),
        }
    }
}

/// The consistent fault set of size at most `t` if there is one, and the
/// search nodes visited; `None` when this engine does not apply (more than
/// [`MAX_NODES`] nodes, or a missing outcome). The caller guarantees
/// `t <= kappa`, under which the set is unique.
pub(super) fn unique_set(
    g: &DiagGraph,
    syndrome: &Syndrome,
    t: usize,
    limit: u64,
) -> Option<(Found, u64)> {
    let n = g.node_count();
    if n > MAX_NODES || syndrome.missing_count() > 0 || !syndrome.fits(g) {
        return None;
    }
    let mut s = Sets {
        passed_by: [0; MAX_NODES],
        fails: [0; MAX_NODES],
        failed_by: [0; MAX_NODES],
        all: if n == MAX_NODES { u64::MAX } else { bit(n) - 1 },
        t: t.min(n) as u32,
        visited: 0,
        limit,
    };
    for (&(u, v), &failed) in g.edges().iter().zip(syndrome.bits()) {
        let (u, v) = (u as usize, v as usize);
        if failed {
            s.fails[u] |= bit(v);
            s.failed_by[v] |= bit(u);
        } else {
            s.passed_by[v] |= bit(u);
        }
    }
    // Nodes that fail, or are failed by, more than T others are faulty in
    // every set of size at most T.
    let forced = (0..n)
        .filter(|&x| s.fails[x].count_ones() > s.t || s.failed_by[x].count_ones() > s.t)
        .fold(0u64, |acc, x| acc | bit(x));
    let found = match s.faulty(0, 0, forced) {
        None => Ok(None),
        Some(f) => s.first(f, 0),
    };
    let set = found.map(|f| f.map(|f| members(f).map(|x| NodeId(x as u32)).collect()));
    Some((set, s.visited))
}
