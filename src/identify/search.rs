//! Branch and propagate: every minimum consistent fault set of size at most
//! `T`, exactly, and consistent sets with one node's status fixed (the
//! queries behind sound identification, docs/theory.md §8).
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
//! A missing outcome is an absent edge: it neither covers nor forces
//! anything.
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
    missing: &'a [bool],
    status: Vec<u8>,
    trail: Vec<u32>,
    count: usize,
    bound: usize,
    stack: Vec<u32>,
}

impl State<'_> {
    fn passed(&self, e: usize) -> bool {
        !self.bits[e] && !self.missing.get(e).copied().unwrap_or(false)
    }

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
                if self.passed(e as usize) {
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

/// What a search collects.
enum Goal<'o> {
    /// Every minimum set (branch and bound on the size), up to `keep`.
    Minimum {
        keep: usize,
        out: &'o mut MinimumSets,
    },
    /// The first consistent set found.
    First(&'o mut Option<Vec<NodeId>>),
}

/// A reusable search over one syndrome with bound `T`: the nodes faulty in
/// every set of size at most `T` are fixed once, then any number of
/// queries run from that state, all counting against one work cap.
pub struct Searcher<'a> {
    st: State<'a>,
    failed: Vec<(u32, u32)>,
    /// The forced nodes contradict each other or exceed `T`.
    infeasible: bool,
    base: usize,
    t: usize,
    visited: u64,
    limit: u64,
    /// Scratch marks for the matching bound (`mark[v] == stamp`: used).
    mark: Vec<u32>,
    stamp: u32,
    /// Scratch stack of [`Searcher::forced_exceeds`].
    scratch: Vec<u32>,
}

impl<'a> Searcher<'a> {
    /// Prepares the search on `syndrome` (one outcome per edge of `g`) with
    /// bound `t`; `settings.max_search_nodes` caps the total work.
    pub fn new(
        g: &'a DiagGraph,
        syndrome: &'a Syndrome,
        t: usize,
        settings: &IdentifySettings,
    ) -> Self {
        let n = g.node_count();
        let bits = syndrome.bits();
        let t = t.min(n);
        // Syndromes are sparse (only edges at faulty executions fail), and
        // this scan runs once per identification over every edge: blocks
        // without a failure are skipped with a branch-free OR.
        let edges = g.edges();
        // Room for a typical syndrome's failed tests at once: growing from
        // empty took several reallocations per call on small graphs.
        let mut failed: Vec<(u32, u32)> = Vec::with_capacity(64);
        for (i, block) in bits.chunks(64).enumerate() {
            if block.iter().fold(false, |a, &b| a | b) {
                for (j, &b) in block.iter().enumerate() {
                    if b {
                        failed.push(edges[i * 64 + j]);
                    }
                }
            }
        }
        let mut st = State {
            g,
            bits,
            missing: syndrome.missing(),
            status: vec![UNKNOWN; n],
            // A node enters the trail at most once per state: `n` bounds it
            // (reserved, not written).
            trail: Vec::with_capacity(n),
            count: 0,
            bound: t,
            stack: Vec::with_capacity(n.min(64)),
        };
        // Nodes that fail, or are failed by, more than T others are faulty
        // in every set of size at most T.
        let mut fails_out = vec![0usize; n];
        let mut failed_by = vec![0usize; n];
        for &(u, v) in &failed {
            fails_out[u as usize] += 1;
            failed_by[v as usize] += 1;
        }
        let mut infeasible = false;
        for x in 0..n {
            if (fails_out[x] > t || failed_by[x] > t) && !st.add_faulty(x as u32) {
                infeasible = true;
                break;
            }
        }
        let base = st.trail.len();
        Searcher {
            st,
            failed,
            infeasible,
            base,
            t,
            visited: 0,
            limit: settings.max_search_nodes,
            mark: vec![0; n],
            stamp: 0,
            scratch: Vec::new(),
        }
    }

    /// The bound `T` (capped at the node count).
    pub fn bound(&self) -> usize {
        self.t
    }

    /// Search nodes visited so far by every query.
    pub fn visited(&self) -> u64 {
        self.visited
    }

    /// Every minimum consistent set of size at most `T`, up to `keep`.
    pub fn minimum(&mut self, keep: usize) -> Result<MinimumSets, SearchLimit> {
        let mut out = MinimumSets {
            sets: Vec::new(),
            truncated: false,
        };
        if self.infeasible {
            return Ok(out);
        }
        let r = self.run(Goal::Minimum {
            keep: keep.max(1),
            out: &mut out,
        });
        self.st.undo(self.base);
        self.st.bound = self.t;
        r.map(|()| out)
    }

    /// Some consistent set of size at most `T`, if one exists: the first
    /// leaf of the search, without the branch and bound that proves it
    /// minimum. Where at most one such set can exist (`T <= kappa`, no
    /// missing outcome) it is the answer, found without exploring the
    /// rest of the tree.
    pub fn any(&mut self) -> Result<Option<Vec<NodeId>>, SearchLimit> {
        if self.infeasible {
            return Ok(None);
        }
        self.first_leaf()
    }

    /// The first consistent leaf below the current state, then back to
    /// the base state.
    fn first_leaf(&mut self) -> Result<Option<Vec<NodeId>>, SearchLimit> {
        let mut found = None;
        let r = self.run(Goal::First(&mut found));
        self.st.undo(self.base);
        r.map(|()| found)
    }

    /// Some consistent set of size at most `T` in which `v` is faulty
    /// (`faulty = true`) or fault-free, if one exists.
    pub fn with_status(
        &mut self,
        v: NodeId,
        faulty: bool,
    ) -> Result<Option<Vec<NodeId>>, SearchLimit> {
        if self.infeasible {
            return Ok(None);
        }
        if faulty && self.st.status[v.index()] == UNKNOWN {
            let (exceeds, scanned) = self.forced_exceeds(v, &[]);
            self.tick(1 + scanned / 64)?;
            if exceeds {
                return Ok(None);
            }
        }
        let ok = if faulty {
            self.st.add_faulty(v.0)
        } else {
            self.st.exclude(v.0)
        };
        if ok {
            return self.first_leaf();
        }
        self.st.undo(self.base);
        self.tick(1).map(|()| None)
    }

    /// For every node, whether making it faulty forces more faults than the
    /// bound leaves room for (so it is fault-free in every consistent set
    /// of size at most `T`), relative to the search's base state (the
    /// nodes forced by the syndrome alone). A tester `u` that passed `v` is
    /// in the set that making `v` faulty forces, and so is everything `u`
    /// forces; so a walk up from `v` (`forced_exceeds`) stops
    /// as soon as it meets a node already known to force too many. Nodes in
    /// `known` (faulty in some consistent set found by the caller) are not
    /// walked: they cannot force too many.
    pub fn forced_beyond_bound(&mut self, known: &[bool]) -> Result<Vec<bool>, SearchLimit> {
        let n = self.st.g.node_count();
        let mut beyond = vec![false; n];
        if self.infeasible {
            return Ok(beyond);
        }
        for v in 0..n {
            if known[v] || self.st.status[v] != UNKNOWN {
                continue;
            }
            let (exceeds, scanned) = self.forced_exceeds(NodeId(v as u32), &beyond);
            self.tick(1 + scanned / 64)?;
            beyond[v] = exceeds;
        }
        Ok(beyond)
    }

    /// Whether making `v` faulty forces more faults than the bound leaves
    /// room for, and the edges looked at. Every tester that passed a
    /// faulty node is faulty, so `v` drags in its ancestors along passed
    /// tests among the nodes not yet faulty; the walk stops as soon as they
    /// exceed the room, so a node far from the failed tests (whose
    /// fault-free testers all passed it) is settled after about `T`
    /// testers, with no propagation, no search and no allocation. Meeting
    /// a node marked in `beyond` (known to force too many itself) settles
    /// it at once.
    fn forced_exceeds(&mut self, v: NodeId, beyond: &[bool]) -> (bool, u64) {
        let room = self.st.bound.saturating_sub(self.st.count);
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.iter_mut().for_each(|m| *m = 0);
            self.stamp = 1;
        }
        let (st, mark, stamp) = (&self.st, &mut self.mark, self.stamp);
        let stack = &mut self.scratch;
        stack.clear();
        stack.push(v.0);
        mark[v.index()] = stamp;
        let (mut size, mut scanned) = (1usize, 0u64);
        if size > room {
            return (true, scanned);
        }
        while let Some(x) = stack.pop() {
            let x = NodeId(x);
            for (&u, &e) in st.g.testers(x).iter().zip(st.g.in_edges(x)) {
                scanned += 1;
                let ui = u as usize;
                if st.passed(e as usize) && st.status[ui] != FAULTY && mark[ui] != stamp {
                    if beyond.get(ui).copied().unwrap_or(false) {
                        return (true, scanned);
                    }
                    mark[ui] = stamp;
                    size += 1;
                    if size > room {
                        return (true, scanned);
                    }
                    stack.push(u);
                }
            }
        }
        (false, scanned)
    }

    fn tick(&mut self, work: u64) -> Result<(), SearchLimit> {
        self.visited += work;
        if self.visited > self.limit {
            return Err(SearchLimit {
                limit: self.limit,
                bound: self.t,
            });
        }
        Ok(())
    }

    /// Depth-first branch and propagate from the current state; the caller
    /// restores the state afterwards.
    fn run(&mut self, mut goal: Goal<'_>) -> Result<(), SearchLimit> {
        let root = self.st.trail.len();
        // Each frame adds a faulty node, so the depth is at most `T + 1`.
        let mut frames: Vec<Frame> = Vec::with_capacity(self.t + 1);
        // `descend` is true when the current state is new and must be examined.
        let mut descend = true;
        loop {
            if descend {
                let from = frames.last().map_or(0, |f| f.edge + 1);
                let st = &self.st;
                let uncovered = self.failed[from.min(self.failed.len())..]
                    .iter()
                    .position(|&(u, v)| {
                        st.status[u as usize] != FAULTY && st.status[v as usize] != FAULTY
                    })
                    .map(|i| from + i);
                // A search node, plus one for every 64 tests scanned, counts
                // against the cap, so huge syndromes cannot run unbounded.
                let scanned =
                    uncovered.map_or(self.failed.len().saturating_sub(from), |i| i - from + 1);
                self.tick(1 + scanned as u64 / 64)?;
                let mut pruned = false;
                if let Some(i) = uncovered {
                    // Disjoint uncovered failed tests each need a faulty
                    // node of their own: a lower bound on what is still
                    // to add (a greedy matching), which prunes branches
                    // that cannot stay within the bound.
                    self.stamp = self.stamp.wrapping_add(1);
                    if self.stamp == 0 {
                        self.mark.iter_mut().for_each(|m| *m = 0);
                        self.stamp = 1;
                    }
                    let (st, mark, stamp) = (&self.st, &mut self.mark, self.stamp);
                    let mut need = 0usize;
                    for &(u, v) in &self.failed[i..] {
                        let (u, v) = (u as usize, v as usize);
                        if st.status[u] == FAULTY || st.status[v] == FAULTY {
                            continue;
                        }
                        if mark[u] != stamp && mark[v] != stamp {
                            mark[u] = stamp;
                            mark[v] = stamp;
                            need += 1;
                            if st.count + need > st.bound {
                                break;
                            }
                        }
                    }
                    let scanned = (self.failed.len() - i) as u64;
                    self.tick(scanned / 64)?;
                    pruned = self.st.count + need > self.st.bound;
                }
                match uncovered.map(|i| (i, self.failed[i])) {
                    _ if pruned => {}
                    None => match &mut goal {
                        Goal::First(found) => {
                            **found = Some(self.st.faulty_set());
                            return Ok(());
                        }
                        Goal::Minimum { keep, out } => {
                            let st = &mut self.st;
                            if st.count < st.bound || out.sets.is_empty() {
                                if st.count < st.bound {
                                    out.sets.clear();
                                    out.truncated = false;
                                }
                                st.bound = st.count;
                            }
                            if out.sets.len() < *keep {
                                out.sets.push(st.faulty_set());
                            } else {
                                out.truncated = true;
                            }
                        }
                    },
                    Some((edge, (u, _))) => frames.push(Frame {
                        trail_len: self.st.trail.len(),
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
            self.st.undo(len);
            match branch {
                0 => descend = self.st.add_faulty(u),
                1 => descend = self.st.exclude(u),
                _ => {
                    frames.pop();
                    descend = false;
                }
            }
        }
        self.st.undo(root);
        Ok(())
    }
}

/// Every minimum consistent fault set of size at most `t` (up to
/// `settings.max_candidates`, with `truncated` set if there are more).
pub fn minimum_sets(
    g: &DiagGraph,
    syndrome: &Syndrome,
    t: usize,
    settings: &IdentifySettings,
) -> Result<MinimumSets, SearchLimit> {
    Searcher::new(g, syndrome, t, settings).minimum(settings.max_candidates)
}
