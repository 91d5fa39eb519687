//! Branch and propagate: every minimum consistent fault set of size at most
//! `T`, exactly.
//!
//! A set `F` is consistent iff it covers every failed test (`u` or `v` in
//! `F`) and is closed under passing testers (`v ∈ F` forces every `u` that
//! passed `v` into `F`, since a fault-free tester would have failed it).
//! The search branches on a failed test `(u, v)` that `F` does not cover
//! yet: either `u` is faulty, or `u` is fault-free, which makes `v` and
//! every node `u` fails faulty, and every tester that fails `u` faulty.
//! Each branch adds at least one faulty node, so the depth is at most `T`
//! and there are at most `2^T` leaves; the branches are disjoint (they
//! differ on `u`), so no set is found twice. At a leaf every failed test is
//! covered and the remaining nodes are fault-free, which is the smallest
//! consistent completion; branch and bound keeps only the smallest sizes.
//!
//! Fault-freeness is propagated lazily: a node assumed fault-free is only
//! checked when something would make it faulty, so the work is local to
//! the failed tests instead of the whole graph. Before branching, nodes that
//! fail more than `T` others, or are failed by more than `T` testers, are
//! faulty in every set of size at most `T`.

use super::{IdentifySettings, SearchLimit, Syndrome};
use crate::graph::{DiagGraph, NodeId};

const UNKNOWN: u8 = 0;
const FAULTY: u8 = 1;
const GOOD: u8 = 2;

/// The minimum consistent fault sets found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MinimumSets {
    /// Sorted sets, all of the same (minimum) size, in search order.
    pub sets: Vec<Vec<NodeId>>,
    /// True if more sets of that size exist than were kept.
    pub truncated: bool,
}

struct State<'a> {
    g: &'a DiagGraph,
    bits: &'a [bool],
    status: Vec<u8>,
    trail: Vec<u32>,
    count: usize,
    bound: usize,
    stack: Vec<u32>,
}

impl State<'_> {
    fn add_faulty(&mut self, x: u32) -> bool {
        self.stack.clear();
        self.stack.push(x);
        while let Some(y) = self.stack.pop() {
            match self.status[y as usize] {
                FAULTY => continue,
                GOOD => return false,
                _ => {}
            }
            self.status[y as usize] = FAULTY;
            self.trail.push(y);
            self.count += 1;
            if self.count > self.bound {
                return false;
            }
            let yid = NodeId(y);
            for (&u, &e) in self.g.testers(yid).iter().zip(self.g.in_edges(yid)) {
                if !self.bits[e as usize] {
                    match self.status[u as usize] {
                        GOOD => return false,
                        FAULTY => {}
                        _ => self.stack.push(u),
                    }
                }
            }
        }
        true
    }

    fn exclude(&mut self, x: u32) -> bool {
        match self.status[x as usize] {
            GOOD => return true,
            FAULTY => return false,
            _ => {}
        }
        self.status[x as usize] = GOOD;
        self.trail.push(x);
        let xid = NodeId(x);
        for e in self.g.out_edges(xid) {
            if self.bits[e] && !self.add_faulty(self.g.edges()[e].1) {
                return false;
            }
        }
        for i in 0..self.g.in_degree(xid) {
            let e = self.g.in_edges(xid)[i] as usize;
            if self.bits[e] && !self.add_faulty(self.g.testers(xid)[i]) {
                return false;
            }
        }
        true
    }

    fn undo(&mut self, len: usize) {
        while self.trail.len() > len {
            if let Some(y) = self.trail.pop() {
                if self.status[y as usize] == FAULTY {
                    self.count -= 1;
                }
                self.status[y as usize] = UNKNOWN;
            }
        }
    }

    fn faulty_set(&self) -> Vec<NodeId> {
        let mut f: Vec<NodeId> = self
            .trail
            .iter()
            .filter(|&&y| self.status[y as usize] == FAULTY)
            .map(|&y| NodeId(y))
            .collect();
        f.sort_unstable();
        f
    }
}

struct Frame {
    trail_len: usize,
    u: u32,
    /// Index of the branching test in the failed list: every earlier test
    /// is covered here, and both branches cover this one, so children scan
    /// from the next index (coverage only grows along a path).
    edge: usize,
    /// 0: branch "u faulty" not tried yet; 1: "u fault-free" not tried yet;
    /// 2: done.
    next: u8,
}

/// Every minimum consistent fault set of size at most `t` (up to
/// `settings.max_candidates`, with `truncated` set if there are more).
pub fn minimum_sets(
    g: &DiagGraph,
    syndrome: &Syndrome,
    t: usize,
    settings: &IdentifySettings,
) -> Result<MinimumSets, SearchLimit> {
    let n = g.node_count();
    let bits = syndrome.bits();
    let t = t.min(n);
    let failed: Vec<(u32, u32)> = g
        .edges()
        .iter()
        .zip(bits)
        .filter(|(_, &b)| b)
        .map(|(&e, _)| e)
        .collect();
    let mut st = State {
        g,
        bits,
        status: vec![UNKNOWN; n],
        trail: Vec::new(),
        count: 0,
        bound: t,
        stack: Vec::new(),
    };
    let mut out = MinimumSets {
        sets: Vec::new(),
        truncated: false,
    };
    // Forced faulty nodes.
    let mut fails_out = vec![0usize; n];
    let mut failed_by = vec![0usize; n];
    for &(u, v) in &failed {
        fails_out[u as usize] += 1;
        failed_by[v as usize] += 1;
    }
    for x in 0..n {
        if (fails_out[x] > t || failed_by[x] > t) && !st.add_faulty(x as u32) {
            return Ok(out);
        }
    }
    let keep = settings.max_candidates.max(1);
    let mut frames: Vec<Frame> = Vec::new();
    let mut visited: u64 = 0;
    // `descend` is true when the current state is new and must be examined.
    let mut descend = true;
    loop {
        if descend {
            let from = frames.last().map_or(0, |f| f.edge + 1);
            let uncovered = failed[from.min(failed.len())..]
                .iter()
                .position(|&(u, v)| {
                    st.status[u as usize] != FAULTY && st.status[v as usize] != FAULTY
                })
                .map(|i| from + i);
            // A search node, plus one for every 64 tests scanned, counts
            // against the cap, so huge syndromes cannot run unbounded.
            let scanned = uncovered.map_or(failed.len().saturating_sub(from), |i| i - from + 1);
            visited += 1 + scanned as u64 / 64;
            if visited > settings.max_search_nodes {
                return Err(SearchLimit {
                    limit: settings.max_search_nodes,
                    bound: t,
                });
            }
            match uncovered.map(|i| (i, failed[i])) {
                None => {
                    if st.count < st.bound || out.sets.is_empty() {
                        if st.count < st.bound {
                            out.sets.clear();
                            out.truncated = false;
                        }
                        st.bound = st.count;
                    }
                    if out.sets.len() < keep {
                        out.sets.push(st.faulty_set());
                    } else {
                        out.truncated = true;
                    }
                }
                Some((edge, (u, _))) => frames.push(Frame {
                    trail_len: st.trail.len(),
                    u,
                    edge,
                    next: 0,
                }),
            }
        }
        // Try the next branch of the deepest open frame.
        let Some(frame) = frames.last_mut() else {
            break;
        };
        let (len, u, branch) = (frame.trail_len, frame.u, frame.next);
        frame.next += 1;
        st.undo(len);
        match branch {
            0 => descend = st.add_faulty(u),
            1 => descend = st.exclude(u),
            _ => {
                frames.pop();
                descend = false;
            }
        }
    }
    Ok(out)
}
