//! Exact diagnosability by local augmenting flows (docs/theory.md §3).
//!
//! For each node `v`, `m_v = min { |N⁻[S]| - |S|/2 : v ∈ S }` is a minimum
//! cut in a bipartite network (source → left copies, left → right copies
//! along closed in-neighbourhoods, right copies → sink with capacity 2).
//! Starting from the trivial flow that sends each left copy one unit to its
//! own right copy, the extra flow that can be pushed out of `L_v` is exactly
//! `2 m_v`, and `kappa = ceil(min_v m_v) - 1`.
//!
//! The search for `v` stops once it has pushed `2·best + 2` units, where
//! `best` is the smallest kappa found so far (initially the upper bound), so
//! a node that cannot lower kappa costs a handful of short augmenting paths.
//! Each augmenting path is a breadth-first search that walks backwards over
//! testers; it usually ends within a few hops, so the work per node depends
//! on local degrees, not on `n`. Stepping back from a right copy `R_w` to
//! the left copies that send it flow visits only the edges of `w` that have
//! carried flow in this node's search (a list kept per right copy whose
//! tester has more than 8 edges), not every edge out of `w`: on a window where executions have twenty-odd
//! testers, a scan of the whole out-list makes most of the search.
//!
//! Complexity: `O(n · (2U + 2) · b)` where `b` is the size of the explored
//! neighbourhood per path (at worst `O(n + |E|)`), which is within the
//! `O(|E| n^1.5)` class of Sullivan's (1984) network-flow algorithm; space is
//! `O(n + |E|)` per worker thread. Flow values are reset through an undo log
//! and visit marks through a stamp, so no per-node clearing is done.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::graph::{DiagGraph, NodeId, NodeSet};

/// Per-thread scratch space for the augmenting-path search.
pub(crate) struct Scratch {
    /// Flow on left→right edges: entry `s < n` is `(L_s, R_s)`, entry
    /// `n + p` is `(L_s, R_w)` for the tester `w` at in-list position `p`.
    flow: Vec<u8>,
    undo_flow: Vec<u32>,
    /// Flow from each right copy into the sink (capacity 2): the first
    /// pass of a search reads it for every closed in-neighbour, and one
    /// byte per node keeps those reads in cache.
    sink: Vec<u8>,
    undo_sink: Vec<u32>,
    /// Bit `w`: `w`'s out-list is longer than [`SCAN_MAX`], so `R_w` keeps
    /// the list of its feeding edges (a bit set, read on every push).
    long: Vec<u64>,
    /// The search that last reached each left copy, and each right copy.
    seen_l: Vec<u32>,
    seen_r: Vec<u32>,
    /// Per left copy, the first entry of its closed in-neighbourhood whose
    /// right copy may still reach the sink.
    cursor: Vec<u32>,
    /// Per right copy, one more than its first feeding edge in `feeds` (0:
    /// none), so that the array starts zeroed: the allocator hands out
    /// fresh zeroed memory with no pass over it, where an array with a
    /// nonzero fill is written whole for every scratch (4 MB each on a
    /// million-execution window).
    feed_head: Vec<u32>,
    /// Set when the root's search finds the right copy with no feeder but
    /// `L_v` itself, cleared when flow enters it: while set, expanding it
    /// queues nothing, from any depth.
    dead: Vec<bool>,
    stamp: u32,
    parent: Vec<(u32, u32, u32)>,
    queue: Vec<u32>,
    /// The left copies whose cursor has moved in this node's search.
    /// Sink flows only grow during one node's search, so the saturated
    /// entries a cursor passed never need a second look.
    undo_cursor: Vec<u32>,
    /// A network edge the searches leave out (`u32::MAX`: none): the
    /// graph without one edge, searched without building it.
    blocked: u32,
    /// Network edges the masked searches leave out (empty until one runs):
    /// the graph without a set of edges, searched without building it.
    mask: Vec<bool>,
    /// Per node, the in-edges a loss takes from it (empty until a loss is
    /// checked; zero between losses).
    lost_in: Vec<u32>,
    /// `(next, edge index, tested node, in-list position)` of each
    /// left→right edge that has carried flow in this node's search,
    /// chained per right copy from its `feed_head`: a search expanding
    /// `R_w` visits these instead of every edge out of `w`, nearly all of
    /// which carry none.
    feeds: Vec<(u32, u32, u32, u32)>,
    undo_feed: Vec<u32>,
    /// The feeding edges of one expansion, in edge order.
    fed: Vec<(u32, u32, u32)>,
    /// The right copies marked `dead` in this node's search.
    undo_dead: Vec<u32>,
}

/// Bit `w` set when `w`'s out-list is longer than [`SCAN_MAX`].
fn long_out_lists(g: &DiagGraph) -> Vec<u64> {
    let out_start = g.csr().out_start;
    let n = g.node_count();
    let mut bits = vec![0u64; n.div_ceil(64)];
    for w in 0..n {
        if out_start[w + 1] - out_start[w] > SCAN_MAX {
            bits[w / 64] |= 1 << (w % 64);
        }
    }
    bits
}

impl Scratch {
    pub(crate) fn new(g: &DiagGraph) -> Self {
        let n = g.node_count();
        let m = g.edge_count();
        let mut flow = vec![0u8; n + m];
        flow[..n].fill(1);
        Scratch {
            flow,
            undo_flow: Vec::new(),
            sink: vec![1u8; n],
            undo_sink: Vec::new(),
            long: long_out_lists(g),
            seen_l: vec![0; n],
            seen_r: vec![0; n],
            cursor: vec![0; n],
            feed_head: vec![0; n],
            dead: vec![false; n],
            stamp: 0,
            parent: vec![(0, 0, 0); n],
            queue: Vec::new(),
            undo_cursor: Vec::new(),
            blocked: u32::MAX,
            mask: Vec::new(),
            lost_in: Vec::new(),
            feeds: Vec::new(),
            undo_feed: Vec::new(),
            fed: Vec::new(),
            undo_dead: Vec::new(),
        }
    }

    /// Whether `R_w` keeps the list of its feeding edges.
    fn is_long(&self, w: u32) -> bool {
        self.long[(w / 64) as usize] >> (w % 64) & 1 == 1
    }

    /// Notes that the edge at in-list position `p` (edge `j`, from tester
    /// `w` to `t`) carries flow now.
    fn feed(&mut self, w: u32, t: u32, j: u32, p: u32) {
        let head = self.feed_head[w as usize];
        if head == 0 {
            self.undo_feed.push(w);
        }
        self.feeds.push((head, j, t, p));
        self.feed_head[w as usize] = self.feeds.len() as u32;
    }

    fn next_stamp(&mut self) -> u32 {
        if self.stamp == u32::MAX {
            self.seen_l.fill(0);
            self.seen_r.fill(0);
            self.stamp = 0;
        }
        self.stamp += 1;
        self.stamp
    }

    /// Restores the trivial flow after a node's search.
    fn reset(&mut self, n: usize) {
        for &e in &self.undo_flow {
            let e = e as usize;
            self.flow[e] = u8::from(e < n);
        }
        for &w in &self.undo_sink {
            self.sink[w as usize] = 1;
        }
        for &s in &self.undo_cursor {
            self.cursor[s as usize] = 0;
        }
        for &w in &self.undo_feed {
            self.feed_head[w as usize] = 0;
        }
        self.undo_flow.clear();
        self.undo_sink.clear();
        self.undo_cursor.clear();
        self.undo_feed.clear();
        self.feeds.clear();
        for &w in &self.undo_dead {
            self.dead[w as usize] = false;
        }
        self.undo_dead.clear();
    }
}

/// Scratches for the parallel searches over one graph. Rayon's
/// `map_init` calls its init once per split of the work, not once per
/// thread, and a scratch costs `O(n + |E|)` to set up (33 MB on a
/// million-execution window), so each split leases one from here and
/// gives it back when done. Every search leaves its scratch as it found
/// it (the sequential paths reuse one for every node), so any lease serves
/// any search.
struct Pool<'g> {
    g: &'g DiagGraph,
    free: std::sync::Mutex<Vec<Scratch>>,
}

impl<'g> Pool<'g> {
    fn new(g: &'g DiagGraph) -> Self {
        Pool {
            g,
            free: std::sync::Mutex::new(Vec::new()),
        }
    }

    fn lease(&self) -> Lease<'_, 'g> {
        let reused = self.free.lock().ok().and_then(|mut free| free.pop());
        Lease {
            pool: self,
            sc: Some(reused.unwrap_or_else(|| Scratch::new(self.g))),
        }
    }
}

/// A scratch taken from a [`Pool`], returned to it on drop.
struct Lease<'p, 'g> {
    pool: &'p Pool<'g>,
    sc: Option<Scratch>,
}

impl Lease<'_, '_> {
    fn get(&mut self) -> &mut Scratch {
        // Present from `lease` until `drop`.
        self.sc.get_or_insert_with(|| Scratch::new(self.pool.g))
    }
}

impl Drop for Lease<'_, '_> {
    fn drop(&mut self) {
        if let (Some(sc), Ok(mut free)) = (self.sc.take(), self.pool.free.lock()) {
            free.push(sc);
        }
    }
}

/// Outcome of the search from one node.
pub(crate) struct NodeFlow {
    /// Units of extra flow pushed out of `L_v`.
    pub pushed: usize,
    /// True if the search ended because no augmenting path was left (so
    /// `pushed == 2 m_v`); false if it stopped at the limit.
    pub complete: bool,
}

/// Pushes augmenting paths out of `L_v`, at most `limit` units. When the
/// search completes, the left copies reachable in the last search are a
/// minimising set `S` and are left marked with the current stamp.
pub(crate) fn push_from(g: &DiagGraph, sc: &mut Scratch, v: u32, limit: usize) -> NodeFlow {
    push_from_in::<false>(g, sc, v, limit)
}

/// [`push_from`], leaving out the network edges of `sc.mask` when
/// `MASKED` (monomorphised, so the plain search never reads the mask).
fn push_from_in<const MASKED: bool>(
    g: &DiagGraph,
    sc: &mut Scratch,
    v: u32,
    limit: usize,
) -> NodeFlow {
    // From the trivial flow, `R_v` and each tester's `R_u` have room for
    // one unit, so the first paths are the direct hops of `v`'s closed
    // in-neighbourhood over the network edges still there: a search
    // stopping within them pushes its limit, whatever it finds.
    if reaches_directly::<MASKED>(g, sc, v, limit) {
        return NodeFlow {
            pushed: limit,
            complete: false,
        };
    }
    let mut pushed = 0;
    loop {
        if pushed >= limit {
            sc.reset(g.node_count());
            return NodeFlow {
                pushed,
                complete: false,
            };
        }
        if !augment_in::<MASKED>(g, sc, v) {
            sc.reset(g.node_count());
            return NodeFlow {
                pushed,
                complete: true,
            };
        }
        pushed += 1;
    }
}

/// Whether a flow of `limit` units out of `L_v` is found without a search
/// (docs/theory.md §3), over the network edges the searches may use (none
/// blocked or masked). From the trivial flow, `R_v` and each tester's
/// `R_u` have room for one unit: the direct hops. A tester `u` whose own
/// unit moves to the right copy of a tester `x` of its own outside
/// `N⁻[v]` (a different `x` for each `u`, picked first-fit) gives room for
/// a second unit from `L_v`.
fn reaches_directly<const MASKED: bool>(
    g: &DiagGraph,
    sc: &mut Scratch,
    v: u32,
    limit: usize,
) -> bool {
    let n = g.node_count() as u32;
    let in_start = g.csr().in_start;
    let (lo, hi) = (in_start[v as usize], in_start[v as usize + 1]);
    let plain = !MASKED && sc.blocked == u32::MAX;
    let testers = if plain {
        (hi - lo) as usize
    } else {
        let (blocked, mask) = (sc.blocked, &sc.mask);
        (lo..hi)
            .filter(|&p| n + p != blocked && !(MASKED && mask[(n + p) as usize]))
            .count()
    };
    let own = plain || (v != sc.blocked && !(MASKED && sc.mask[v as usize]));
    let mut units = usize::from(own) + testers;
    if units >= limit {
        return true;
    }
    // Each tester adds at most one more unit.
    if units + testers < limit {
        return false;
    }
    let stamp = sc.next_stamp();
    let Scratch {
        blocked,
        mask,
        seen_r,
        ..
    } = sc;
    let open = |e: u32| plain || (e != *blocked && !(MASKED && mask[e as usize]));
    let mut reached = false;
    first_fit_reroutes(g, seen_r, stamp, v, open, |_, _| {
        units += 1;
        reached = units >= limit;
        reached
    });
    reached
}

/// The first-fit reroutes of `v` (docs/theory.md §3), each given to
/// `found(p, q)` until it returns true: for each tester `u` at in-list
/// position `p` of `v` whose edge is `open`, the first position `q` of
/// `u`'s in-list whose tester `x` lies outside `N⁻[v]`, is not yet taken
/// by another tester of `v` and has its edge `open`; `u`'s own unit moves
/// to `R_x`. Marks `N⁻[v]` and the chosen `x` in `seen_r` with `stamp`,
/// a fresh one ([`Scratch::next_stamp`]).
fn first_fit_reroutes(
    g: &DiagGraph,
    seen_r: &mut [u32],
    stamp: u32,
    v: u32,
    open: impl Fn(u32) -> bool,
    mut found: impl FnMut(u32, u32) -> bool,
) {
    let n = g.node_count() as u32;
    let crate::graph::Csr {
        in_start, in_nbr, ..
    } = g.csr();
    let (lo, hi) = (in_start[v as usize], in_start[v as usize + 1]);
    seen_r[v as usize] = stamp;
    for p in lo..hi {
        seen_r[in_nbr[p as usize] as usize] = stamp;
    }
    for p in lo..hi {
        if !open(n + p) {
            continue;
        }
        let u = in_nbr[p as usize];
        let (a, b) = (in_start[u as usize], in_start[u as usize + 1]);
        if let Some(q) = (a..b).find(|&q| {
            let x = in_nbr[q as usize];
            seen_r[x as usize] != stamp && open(n + q)
        }) {
            seen_r[in_nbr[q as usize] as usize] = stamp;
            if found(p, q) {
                return;
            }
        }
    }
}

/// Minimising set for `v` after a complete [`push_from`]: the left copies
/// marked in the last (failed) search.
pub(crate) fn reachable_set(sc: &Scratch) -> Vec<NodeId> {
    let mut s: Vec<NodeId> = sc.queue.iter().map(|&x| NodeId(x)).collect();
    s.sort_unstable();
    s
}

/// One breadth-first augmenting-path search from `L_v`; true if a unit
/// was pushed.
fn augment(g: &DiagGraph, sc: &mut Scratch, v: u32) -> bool {
    augment_in::<false>(g, sc, v)
}

/// [`augment`], leaving out the network edges of `sc.mask` when `MASKED`.
fn augment_in<const MASKED: bool>(g: &DiagGraph, sc: &mut Scratch, v: u32) -> bool {
    let n = g.node_count() as u32;
    let crate::graph::Csr {
        in_start,
        in_nbr,
        out_start,
        edges,
        out_pos,
        ..
    } = g.csr();
    let stamp = sc.next_stamp();
    sc.queue.clear();
    sc.queue.push(v);
    sc.seen_l[v as usize] = stamp;
    let mut head = 0;
    while head < sc.queue.len() {
        let s = sc.queue[head];
        head += 1;
        let lo = in_start[s as usize];
        let hi = in_start[s as usize + 1];
        let closed = |k: u32| -> (u32, u32) {
            if k == u32::MAX {
                (s, s)
            } else {
                (n + k, in_nbr[k as usize])
            }
        };
        if let Some((e, w)) = first_hit::<MASKED>(g, sc, s) {
            apply(g, sc, v, s, e, w);
            return true;
        }
        // The root is the only left copy at depth one, and it has had its
        // first pass: each left copy it reaches can take its own at once.
        // Breadth first, they would take it in the order they are queued,
        // before any deeper copy, and the first with a hit would end the
        // search; so the path found is the same, and no other copy of the
        // root's is queued in vain.
        let root = head == 1;
        // Second pass: every right copy here is saturated; continue
        // backwards to the left copies that send it flow (w itself, and the
        // nodes w tests).
        for k in std::iter::once(u32::MAX).chain(lo..hi) {
            let (e, w) = closed(k);
            if (root && sc.dead[w as usize])
                || sc.seen_r[w as usize] == stamp
                || e == sc.blocked
                || (MASKED && sc.mask[e as usize])
            {
                continue;
            }
            sc.seen_r[w as usize] = stamp;
            if sc.flow[w as usize] > 0 && sc.seen_l[w as usize] != stamp {
                sc.seen_l[w as usize] = stamp;
                sc.parent[w as usize] = (s, e, w);
                sc.queue.push(w);
                if root {
                    if let Some((e2, w2)) = first_hit::<MASKED>(g, sc, w) {
                        apply(g, sc, v, w, e2, w2);
                        return true;
                    }
                }
            }
            // The left copies sending `R_w` flow over an edge of `w`, in
            // edge order (the order of `w`'s out-list, so the paths found,
            // and every flow, are those of a scan of the whole list).
            sc.fed.clear();
            if !sc.is_long(w) {
                let (a, b) = (out_start[w as usize], out_start[w as usize + 1]);
                for j in a..b {
                    let eb = n + out_pos[j as usize];
                    if sc.flow[eb as usize] > 0 {
                        sc.fed.push((j, edges[j as usize].1, eb));
                    }
                }
            } else {
                let mut f = sc.feed_head[w as usize];
                while f != 0 {
                    let (next, j, t, p) = sc.feeds[f as usize - 1];
                    if sc.flow[(n + p) as usize] > 0 {
                        sc.fed.push((j, t, n + p));
                    }
                    f = next;
                }
                if sc.fed.len() > 1 {
                    sc.fed.sort_unstable();
                    sc.fed.dedup();
                }
            }
            if root && sc.flow[w as usize] == 0 && sc.fed.iter().all(|&(_, t, _)| t == v) {
                sc.dead[w as usize] = true;
                sc.undo_dead.push(w);
            }
            for i in 0..sc.fed.len() {
                let (_, t, eb) = sc.fed[i];
                if sc.seen_l[t as usize] != stamp {
                    sc.seen_l[t as usize] = stamp;
                    sc.parent[t as usize] = (s, e, eb);
                    sc.queue.push(t);
                    if root {
                        if let Some((e2, w2)) = first_hit::<MASKED>(g, sc, t) {
                            apply(g, sc, v, t, e2, w2);
                            return true;
                        }
                    }
                }
            }
        }
    }
    false
}

/// The first pass of a search at left copy `s`: the first right copy of
/// its closed in-neighbourhood with sink capacity left (which ends the
/// path there), with its network edge. Checking all of them before
/// expanding any keeps the common case (a direct hop) from touching the
/// saturated copies' sources; the cursor skips the copies already found
/// saturated.
#[inline(always)]
fn first_hit<const MASKED: bool>(g: &DiagGraph, sc: &mut Scratch, s: u32) -> Option<(u32, u32)> {
    let n = g.node_count() as u32;
    let crate::graph::Csr {
        in_start, in_nbr, ..
    } = g.csr();
    let lo = in_start[s as usize];
    let hi = in_start[s as usize + 1];
    let len = hi - lo + 1;
    let start = sc.cursor[s as usize];
    let mut c = start;
    let mut hit = None;
    while c < len {
        let (e, w) = if c == 0 {
            (s, s)
        } else {
            (n + lo + c - 1, in_nbr[(lo + c - 1) as usize])
        };
        if sc.sink[w as usize] < 2 && e != sc.blocked && !(MASKED && sc.mask[e as usize]) {
            hit = Some((e, w));
            break;
        }
        c += 1;
    }
    if c != start {
        if start == 0 {
            sc.undo_cursor.push(s);
        }
        sc.cursor[s as usize] = c;
    }
    hit
}

/// Pushes one unit from `L_v` along the search's parents to `L_s`, then
/// over network edge `e` to right copy `R_w` and its sink.
#[inline(always)]
fn apply(g: &DiagGraph, sc: &mut Scratch, v: u32, s: u32, e: u32, w: u32) {
    let n = g.node_count() as u32;
    let crate::graph::Csr {
        in_nbr, in_edge, ..
    } = g.csr();
    sc.sink[w as usize] += 1;
    sc.undo_sink.push(w);
    sc.flow[e as usize] += 1;
    sc.undo_flow.push(e);
    // `R_w` had sink capacity left, so it is no dead copy (those are
    // saturated, and a sink's flow only grows in one node's search).
    if e >= n && sc.is_long(w) {
        sc.feed(w, s, in_edge[(e - n) as usize], e - n);
    }
    let mut cur = s;
    while cur != v {
        let (prev, ef, eb) = sc.parent[cur as usize];
        sc.flow[eb as usize] -= 1;
        sc.flow[ef as usize] += 1;
        sc.undo_flow.push(eb);
        sc.undo_flow.push(ef);
        let x = if ef >= n {
            in_nbr[(ef - n) as usize]
        } else {
            ef
        };
        sc.dead[x as usize] = false;
        if ef >= n && sc.is_long(x) {
            let p = ef - n;
            sc.feed(x, prev, in_edge[p as usize], p);
        }
        cur = prev;
    }
}

/// The longest out-list a search stepping back from a right copy scans
/// whole; a longer one keeps the list of its edges that carry flow. On
/// the million-execution av-stack window (seven-odd testers per
/// execution) the lists cost more than the scans they save; on generated
/// specs with twenty-odd testers they save most of the search.
const SCAN_MAX: u32 = 8;

/// Candidate kappa from `pushed = 2 m_v` units: `ceil(m_v) - 1`.
pub(crate) fn candidate(pushed: usize) -> usize {
    pushed.div_ceil(2).saturating_sub(1)
}

/// Below this many nodes the sweep runs on the calling thread: waking the
/// pool costs more than the work.
const PARALLEL_MIN_NODES: usize = 256;

fn nodes(n: usize) -> Vec<u32> {
    (0..n as u32).collect()
}

/// `visit` over `nodes` with one scratch per worker, keeping the `Some`
/// results in node order; on the calling thread for small graphs.
fn filter_nodes<T: Send>(
    g: &DiagGraph,
    nodes: Vec<u32>,
    visit: impl Fn(&mut Scratch, u32) -> Option<T> + Sync + Send,
) -> Vec<T> {
    if g.node_count() < PARALLEL_MIN_NODES {
        let mut sc = Scratch::new(g);
        nodes
            .into_iter()
            .filter_map(|v| visit(&mut sc, v))
            .collect()
    } else {
        let pool = Pool::new(g);
        nodes
            .into_par_iter()
            .with_min_len(64)
            .map_init(|| pool.lease(), |l, v| visit(l.get(), v))
            // Not `flatten`, which drives each `Option` as a parallel
            // iterator of its own: a vector and a list node per result.
            .flatten_iter()
            .collect()
    }
}

/// `visit` of every node, in node order, with one scratch per worker; on
/// the calling thread for small graphs. The results are written in place
/// (an indexed collect), with no per-task vectors to join.
fn map_nodes<T: Send>(
    g: &DiagGraph,
    visit: impl Fn(&mut Scratch, u32) -> T + Sync + Send,
) -> Vec<T> {
    let n = g.node_count() as u32;
    if g.node_count() < PARALLEL_MIN_NODES {
        let mut sc = Scratch::new(g);
        (0..n).map(|v| visit(&mut sc, v)).collect()
    } else {
        let pool = Pool::new(g);
        (0..n)
            .into_par_iter()
            .with_min_len(64)
            .map_init(|| pool.lease(), |l, v| visit(l.get(), v))
            .collect()
    }
}

/// Result of the parallel sweep: kappa and the smallest node attaining it.
pub(crate) struct Sweep {
    pub kappa: usize,
    /// Smallest node whose own minimum attains kappa when kappa is below
    /// the upper bound; `None` when kappa equals the upper bound, whose
    /// certificate is immediate (a node of least in-degree, or `S = V`).
    pub limiting: Option<u32>,
}

/// Runs the per-node search over all nodes in parallel, pruning with the
/// best value so far, in two phases:
///
/// 1. each node pushes at most `2·best + 1` units, so only a node that
///    lowers `best` completes its search (a tie stops one unit early and
///    never runs the expensive failing search);
/// 2. if kappa is below the upper bound, the smallest node attaining it is
///    found in node order with the limit `2·kappa + 3`.
///
/// Both results are independent of scheduling, so the output does not
/// depend on the thread count.
pub(crate) fn sweep(g: &DiagGraph, upper: usize) -> Sweep {
    let n = g.node_count();
    if upper == 0 {
        return Sweep {
            kappa: 0,
            limiting: None,
        };
    }
    let best = AtomicUsize::new(upper);
    let visit = |sc: &mut Scratch, v: u32| {
        let b = best.load(Ordering::Relaxed);
        if b == 0 {
            return None;
        }
        // p <= 2b  <=>  ceil(p/2) - 1 < b.
        let r = push_from(g, sc, v, 2 * b + 1);
        r.complete.then(|| {
            let c = candidate(r.pushed);
            best.fetch_min(c, Ordering::Relaxed);
            c
        })
    };
    let kappa = filter_nodes(g, nodes(n), visit)
        .into_iter()
        .min()
        .unwrap_or(upper)
        .min(upper);
    if kappa == upper {
        return Sweep {
            kappa,
            limiting: None,
        };
    }
    let limiting = limiting_node(g, kappa);
    Sweep { kappa, limiting }
}

/// The smallest node whose own minimum is at most `kappa` (in node order,
/// so independent of scheduling).
pub(crate) fn limiting_node(g: &DiagGraph, kappa: usize) -> Option<u32> {
    let n = g.node_count();
    // p <= 2·kappa + 2  <=>  the node's own minimum is at most kappa.
    let limit = 2 * kappa + 3;
    let attains = |sc: &mut Scratch, v: u32| push_from(g, sc, v, limit).complete;
    if n < PARALLEL_MIN_NODES {
        let mut sc = Scratch::new(g);
        (0..n as u32).find(|&v| attains(&mut sc, v))
    } else {
        let pool = Pool::new(g);
        (0..n as u32)
            .into_par_iter()
            .with_min_len(64)
            .map_init(|| pool.lease(), |l, v| attains(l.get(), v).then_some(v))
            .find_first(Option::is_some)
            .flatten()
    }
}

/// The exact minimising set `S ∋ v` of `|N⁻[S]| - |S|/2` (smallest one),
/// with `2 m_v`.
pub(crate) fn min_set(g: &DiagGraph, v: u32) -> (Vec<NodeId>, usize) {
    let mut sc = Scratch::new(g);
    let r = push_from(g, &mut sc, v, usize::MAX);
    (reachable_set(&sc), r.pushed)
}

/// One node's assignment: the targets of its units, and the moves
/// `(u, w)`.
pub(crate) type RawAssignment = (Vec<NodeId>, Vec<(NodeId, NodeId)>);

/// The flow assignment that certifies `kappa >= k` at node `v`
/// (docs/theory.md §7), in compact form: the targets of `v`'s `2k + 2`
/// units (`v` itself or its testers, each at most twice) and the moves
/// `(u, w)` of the other nodes whose one unit goes to a tester `w` instead
/// of to themselves. `None` when no such assignment exists, i.e. when
/// `m_v <= k`. It is the flow after `2k + 1` augmenting paths from `L_v`,
/// read before the scratch is reset.
pub(crate) fn node_assignment(
    g: &DiagGraph,
    sc: &mut Scratch,
    owner: &[u32],
    v: u32,
    k: usize,
) -> Option<RawAssignment> {
    let n = g.node_count();
    // Saturating: no node can take that many units, so a `k` too large
    // for the arithmetic simply has no assignment.
    let need = k.saturating_mul(2).saturating_add(1);
    let mut pushed = 0;
    while pushed < need && augment(g, sc, v) {
        pushed += 1;
    }
    if pushed < need {
        sc.reset(n);
        return None;
    }
    let a = extract(g, sc, owner, v);
    sc.reset(n);
    Some(a)
}

/// Reads the current flow of `v`'s search as an assignment (all the units
/// pushed so far, plus `v`'s own). Zeroes the tester entries it reads; the
/// caller resets the scratch afterwards.
fn extract(g: &DiagGraph, sc: &mut Scratch, owner: &[u32], v: u32) -> RawAssignment {
    let n = g.node_count();
    let in_nbr = g.csr().in_nbr;
    let mut units: Vec<NodeId> = vec![NodeId(v); usize::from(sc.flow[v as usize])];
    let mut moves = Vec::new();
    // The undo log lists every changed tester entry, some several times;
    // an entry is read once, when its flow is first seen positive.
    for i in 0..sc.undo_flow.len() {
        let e = sc.undo_flow[i] as usize;
        if e < n || sc.flow[e] == 0 {
            continue;
        }
        let f = std::mem::replace(&mut sc.flow[e], 0);
        let p = e - n;
        let (s, w) = (owner[p], NodeId(in_nbr[p]));
        if s == v {
            units.extend(std::iter::repeat_n(w, usize::from(f)));
        } else {
            moves.push((NodeId(s), w));
        }
    }
    units.sort_unstable();
    moves.sort_unstable();
    (units, moves)
}

/// owner[p]: the node whose in-list holds position `p`.
fn in_list_owners(g: &DiagGraph) -> Vec<u32> {
    let in_start = g.csr().in_start;
    let mut owner = vec![0u32; g.edge_count()];
    for s in 0..g.node_count() {
        owner[in_start[s] as usize..in_start[s + 1] as usize].fill(s as u32);
    }
    owner
}

/// kappa together with every node's assignment for it, in one sweep: the
/// flow each node's search builds anyway is read before it is reset, so
/// certifying costs the reading, not a second search. As in [`sweep`], a
/// node pushes at most `2b + 1` units with `b` the best value so far, and
/// `b` never falls below the final kappa `K`; nodes that pushed exactly
/// `2K + 1` keep the flow read, the others (visited early) are searched
/// again with that limit.
pub(crate) fn sweep_with_assignments(g: &DiagGraph, upper: usize) -> (usize, Vec<RawAssignment>) {
    let n = g.node_count();
    let owner = in_list_owners(g);
    let best = AtomicUsize::new(upper);
    let visit = |sc: &mut Scratch, v: u32| {
        let b = best.load(Ordering::Relaxed);
        let limit = 2 * b + 1;
        let mut pushed = 0;
        while pushed < limit && augment(g, sc, v) {
            pushed += 1;
        }
        if pushed < limit {
            best.fetch_min(candidate(pushed), Ordering::Relaxed);
        }
        let a = extract(g, sc, &owner, v);
        sc.reset(n);
        Some((pushed, a))
    };
    let recorded = filter_nodes(g, nodes(n), visit);
    let k = best.load(Ordering::Relaxed).min(upper);
    // The canonical assignment of a node is its flow after exactly 2k + 1
    // augmenting paths (each path search is deterministic). A node whose
    // search ran further, because it was visited while the best value was
    // still above k (which depends on scheduling), is searched again, so
    // the certificate is the same on any number of threads.
    let redo: Vec<u32> = recorded
        .iter()
        .enumerate()
        .filter(|(_, (p, _))| *p != 2 * k + 1)
        .map(|(v, _)| v as u32)
        .collect();
    let again = filter_nodes(g, redo.clone(), |sc, v| {
        Some(node_assignment(g, sc, &owner, v, k))
    });
    let mut all: Vec<RawAssignment> = recorded.into_iter().map(|(_, a)| a).collect();
    for (v, a) in redo.into_iter().zip(again) {
        match a {
            Some(a) => all[v as usize] = a,
            // Cannot happen (every node has m_v > k); the flow read in the
            // sweep, cut to 2k + 2 units, is still a valid assignment.
            None => all[v as usize].0.truncate(2 * k + 2),
        }
    }
    (k, all)
}

/// [`node_assignment`] for every node, in node order (in parallel above
/// the threshold); `None` if some node has none.
pub(crate) fn assignments(g: &DiagGraph, k: usize) -> Option<Vec<RawAssignment>> {
    let owner = in_list_owners(g);
    let found = map_nodes(g, |sc, v| node_assignment(g, sc, &owner, v, k));
    found.into_iter().collect()
}

/// Each node `v`'s assignment for its own bound `ks[v]` (local
/// diagnosability certificates), in node order; `None` where `v` has none.
pub(crate) fn assignments_each(g: &DiagGraph, ks: &[usize]) -> Vec<Option<RawAssignment>> {
    let owner = in_list_owners(g);
    map_nodes(g, |sc, v| node_assignment(g, sc, &owner, v, ks[v as usize]))
}

/// The local quantity behind kappa at one node: `2 m_v`, twice the least
/// `|S|/2 + |∂S|` over the sets `S` that contain `v`, with the smallest
/// minimising set. kappa is `ceil(min_v m_v) - 1` (docs/theory.md §3).
/// `None` when `v` is not a node of `g`.
pub fn local_minimum(g: &DiagGraph, v: NodeId) -> Option<(usize, Vec<NodeId>)> {
    if v.index() >= g.node_count() {
        return None;
    }
    let (set, twice) = min_set(g, v.0);
    Some((twice, set))
}

/// The edges of `g` (indices into `g.edges()`) whose loss leaves it not
/// `kappa`-diagnosable, ascending; `g` must be `kappa`-diagnosable.
///
/// Removing edge `(u, w)` lowers `|∂S|` by at most one and only for sets
/// holding `w`, so the smaller graph is violated iff `w` is (the heads
/// argument of docs/theory.md §12), and only if `w`'s own minimum in `g`
/// is within one of the bound: `2 m_w <= 2 kappa + 2`. Each such `w` is
/// searched once in `g`; each of its in-edges is then searched without the
/// edge (the network entry blocked, the graph never rebuilt), unless
/// `w`'s flow of `2 kappa + 1` units does not use that edge, in which case
/// the same flow exists without it.
pub(crate) fn critical_edges(g: &DiagGraph, kappa: usize) -> Vec<usize> {
    if kappa == 0 {
        return Vec::new();
    }
    let n = g.node_count();
    let in_start = g.csr().in_start;
    let need = 2 * kappa + 1;
    let per_node = filter_nodes(g, nodes(n), |sc, w| {
        // One search: the flow of `need` units is read on the way, and
        // the search goes on to tell whether `w` is within one of the
        // bound (`2 m_w <= need + 1`).
        let (lo, hi) = (in_start[w as usize], in_start[w as usize + 1]);
        // A flow of `need + 2` units found without a search settles it.
        if reaches_directly::<false>(g, sc, w, need + 2) {
            return None;
        }
        let mut pushed = 0;
        while pushed < need && augment(g, sc, w) {
            pushed += 1;
        }
        if pushed < need {
            // Already violated: cannot happen for a kappa-diagnosable g.
            sc.reset(n);
            return None;
        }
        let used: Vec<u32> = (lo..hi).filter(|&p| sc.flow[n + p as usize] > 0).collect();
        while pushed < need + 2 && augment(g, sc, w) {
            pushed += 1;
        }
        sc.reset(n);
        if pushed == need + 2 {
            return None;
        }
        let edge_of = g.in_edges(NodeId(w));
        let mut found = Vec::new();
        for p in used {
            sc.blocked = n as u32 + p;
            let r = push_from(g, sc, w, need);
            sc.blocked = u32::MAX;
            if r.complete {
                found.push(edge_of[(p - lo) as usize] as usize);
            }
        }
        (!found.is_empty()).then_some(found)
    });
    let mut out: Vec<usize> = per_node.into_iter().flatten().collect();
    out.sort_unstable();
    out
}

/// For each edge set of `losses` (edge indices of `g`), kappa of `g` less
/// those edges, for a `kappa`-diagnosable `g`. Every set of value at most
/// `kappa` in the smaller graph holds the head of a lost edge, whose own
/// minimum is then at most that value (docs/theory.md §12), so kappa is the
/// least of `kappa` and the heads' own figures, each from a search bounded
/// at `2 kappa + 1` units, on `g` itself with the lost edges left out: no
/// smaller graph is built (one loss per test of a 2-million-edge window
/// would otherwise copy the window once per test).
pub fn kappa_after_losses(g: &DiagGraph, kappa: usize, losses: &[Vec<u32>]) -> Vec<usize> {
    let limit = kappa.saturating_mul(2).saturating_add(1);
    over_losses(g, losses, limit, |sc, heads, table| {
        heads
            .iter()
            .filter_map(|&v| {
                let r = push_masked(g, sc, v, limit, table);
                r.complete.then(|| candidate(r.pushed))
            })
            .min()
            .map_or(kappa, |k| k.min(kappa))
    })
}

/// For each edge set of `losses` (edge indices of `g`), whether `g` less
/// those edges has a set violating `target`-diagnosability, for a `g`
/// that has none. Every such set holds the head of a lost edge, whose own
/// minimum is then violated too (docs/theory.md §12), so only the lost
/// edges' heads are searched, on `g` itself with those edges left out:
/// no smaller graph is built. One scratch per worker thread serves every
/// loss it takes; the answer does not depend on the thread count.
pub fn violated_after_losses(g: &DiagGraph, target: usize, losses: &[Vec<u32>]) -> Vec<bool> {
    let limit = target.saturating_mul(2).saturating_add(1);
    over_losses(g, losses, limit, |sc, heads, table| {
        heads
            .iter()
            .any(|&v| push_masked(g, sc, v, limit, table).complete)
    })
}

/// For each edge set of `losses`, as [`violated_after_losses`], the sets
/// violating `target`-diagnosability in `g` less those edges: a minimising
/// set of each violated head (at most `max` per loss), sorted, without
/// repeats. Empty for a loss that leaves `g` `target`-diagnosable.
pub fn violated_sets_after_losses(
    g: &DiagGraph,
    target: usize,
    losses: &[Vec<u32>],
    max: usize,
) -> Vec<Vec<Vec<NodeId>>> {
    let limit = target.saturating_mul(2).saturating_add(1);
    over_losses(g, losses, limit, |sc, heads, table| {
        let mut sets = Vec::new();
        for &v in heads {
            if sets.len() >= max {
                break;
            }
            if push_masked(g, sc, v, limit, table).complete {
                sets.push(reachable_set(sc));
            }
        }
        sets.sort();
        sets.dedup();
        sets
    })
}

/// `each(scratch, heads, table)` for every edge set of `losses`, with
/// those edges left out of the network and `heads` their distinct heads
/// that a search bounded at `limit` units must look at, ascending. A head
/// keeping at least `limit` direct hops (its own unit and its testers'
/// edges not lost) pushes `limit` units without a search
/// ([`reaches_directly`]), so it is not passed: the lost in-edges are
/// counted per head in one pass over the loss, and a loss whose heads all
/// keep enough is answered with no head and never masked (on a generated
/// 100-module window, most of the 1,500 tests). When the heads left are
/// at least as many as the graph's nodes, `table` holds every node's
/// reroutes ([`Reroutes`]) for [`push_masked`]. One scratch per worker
/// thread; the results are in the order of `losses`, whatever the thread
/// count.
fn over_losses<R: Send>(
    g: &DiagGraph,
    losses: &[Vec<u32>],
    limit: usize,
    each: impl Fn(&mut Scratch, &[u32], Option<&Reroutes>) -> R + Sync,
) -> Vec<R> {
    let n = g.node_count();
    let edges = g.edges();
    let crate::graph::Csr {
        out_pos, in_start, ..
    } = g.csr();
    // Whether any head can keep `limit` direct hops: when none can, the
    // count per head is not taken.
    let may_settle = (0..n).any(|h| (1 + in_start[h + 1] - in_start[h]) as usize >= limit);
    let heads_of = |sc: &mut Scratch, lost: &Vec<u32>| -> Vec<u32> {
        let mut heads = Vec::new();
        if !may_settle {
            heads.extend(lost.iter().map(|&e| edges[e as usize].1));
            heads.sort_unstable();
            heads.dedup();
            return heads;
        }
        if sc.lost_in.is_empty() {
            sc.lost_in = vec![0; n];
        }
        // A repeated edge counts twice: a head then looks to have fewer
        // hops left than it has, and is searched, which is only slower.
        for &e in lost {
            let h = edges[e as usize].1;
            if sc.lost_in[h as usize] == 0 {
                heads.push(h);
            }
            sc.lost_in[h as usize] = sc.lost_in[h as usize].saturating_add(1);
        }
        let lost_in = &mut sc.lost_in;
        heads.retain(|&h| {
            let h = h as usize;
            let left = (1 + in_start[h + 1] - in_start[h]).saturating_sub(lost_in[h]);
            lost_in[h] = 0;
            (left as usize) < limit
        });
        heads.sort_unstable();
        heads
    };
    let one = |sc: &mut Scratch, lost: &Vec<u32>, heads: &[u32], table: Option<&Reroutes>| -> R {
        if heads.is_empty() {
            // Nothing to search: the network is left as it is.
            return each(sc, &[], table);
        }
        if sc.mask.is_empty() {
            sc.mask = vec![false; n + g.edge_count()];
        }
        // An edge is the network entry of its in-list position; edges
        // are sorted by tester, so an edge's index is its out-list one.
        for &e in lost {
            sc.mask[n + out_pos[e as usize] as usize] = true;
        }
        let r = each(sc, heads, table);
        for &e in lost {
            sc.mask[n + out_pos[e as usize] as usize] = false;
        }
        r
    };
    // The table costs one first-fit pass over every node: worth it when
    // the searches would make at least as many.
    let worth = |heads: &[Vec<u32>]| heads.iter().map(Vec::len).sum::<usize>() >= n.max(1);
    if losses.len() < 2 || g.node_count() < PARALLEL_MIN_NODES {
        let mut sc = Scratch::new(g);
        let heads: Vec<Vec<u32>> = losses.iter().map(|l| heads_of(&mut sc, l)).collect();
        let table = worth(&heads).then(|| Reroutes::new(g, &mut sc));
        losses
            .iter()
            .zip(&heads)
            .map(|(l, h)| one(&mut sc, l, h, table.as_ref()))
            .collect()
    } else {
        let pool = Pool::new(g);
        let heads: Vec<Vec<u32>> = losses
            .par_iter()
            .map_init(|| pool.lease(), |l, loss| heads_of(l.get(), loss))
            .collect();
        let table = worth(&heads).then(|| Reroutes::new(g, pool.lease().get()));
        losses
            .par_iter()
            .zip(&heads)
            .map_init(
                || pool.lease(),
                |l, (loss, h)| one(l.get(), loss, h, table.as_ref()),
            )
            .collect()
    }
}

/// Per in-list position `p` of a node `v` (its tester `u`), the in-list
/// position in `u`'s list of the tester `x` whose right copy takes `u`'s
/// own unit in [`reaches_directly`]'s written-down flow, over every
/// network edge: `x` outside `N⁻[v]`, a different one for each `u`, picked
/// first-fit (`u32::MAX`: none). With some edges left out, the reroutes
/// whose two edges are both still there are a flow of their own: what
/// [`push_masked`] counts before any search.
pub(crate) struct Reroutes(Vec<u32>);

impl Reroutes {
    fn new(g: &DiagGraph, sc: &mut Scratch) -> Self {
        let mut to = vec![u32::MAX; g.csr().in_nbr.len()];
        for v in 0..g.node_count() as u32 {
            let stamp = sc.next_stamp();
            first_fit_reroutes(
                g,
                &mut sc.seen_r,
                stamp,
                v,
                |_| true,
                |p, q| {
                    to[p as usize] = q;
                    false
                },
            );
        }
        Reroutes(to)
    }
}

/// [`push_from_in`] with the network edges of `sc.mask` left out, first
/// counting the flow `table` writes down: the direct hops still there
/// and the reroutes whose edges are. When that reaches `limit`, so would
/// the search, which then stops: the same answer without it.
fn push_masked(
    g: &DiagGraph,
    sc: &mut Scratch,
    v: u32,
    limit: usize,
    table: Option<&Reroutes>,
) -> NodeFlow {
    if let Some(Reroutes(to)) = table {
        let n = g.node_count();
        let in_start = g.csr().in_start;
        let (lo, hi) = (in_start[v as usize], in_start[v as usize + 1]);
        let mask = &sc.mask;
        let open = |e: usize| e != sc.blocked as usize && !mask[e];
        let mut units = usize::from(open(v as usize));
        let mut moved = 0;
        for p in lo..hi {
            if open(n + p as usize) {
                units += 1;
                let q = to[p as usize];
                moved += usize::from(q != u32::MAX && open(n + q as usize));
            }
        }
        if units + moved >= limit {
            return NodeFlow {
                pushed: limit,
                complete: false,
            };
        }
    }
    push_from_in::<true>(g, sc, v, limit)
}

/// [`local_minimum`] of every node, in node order: one scratch per worker
/// thread for all its nodes (a scratch costs `O(n + |E|)` to set up, so one
/// per node would make the whole pass quadratic).
pub fn local_minima(g: &DiagGraph) -> Vec<(usize, NodeSet)> {
    map_nodes(g, |sc, v| {
        if let Some(twice) = singleton_minimum(g, sc, v) {
            return (twice, NodeSet::one(NodeId(v)));
        }
        let r = push_from(g, sc, v, usize::MAX);
        (r.pushed, NodeSet::new(reachable_set(sc)))
    })
}

/// `2 m_v = 1 + 2 d` when `{v}` (with `d` testers) is a minimising set and
/// a flow of that value is found without a search; `None` otherwise, for
/// the augmenting paths to decide.
///
/// The cut of `S = {v}` costs `1 + 2 d` extra units, so a flow pushing as
/// many out of `L_v` is a maximum one. Such a flow: one unit from `L_v` to
/// `R_v`, and two to each tester's `R_u`, whose own unit moves to the
/// right copy of a tester `x` of `u` outside `N⁻[v]` (where it has room
/// for one more: it holds only its own unit), a different `x` for each
/// `u`. The `x` are picked first-fit; when that fails, a matching may
/// still exist, and the flow search settles it. The result is the one the
/// search gives: the maximum flow's value, and the smallest minimising set,
/// which lies inside `{v}` and holds `v`. Measured: on a generated
/// 100-module window, where every execution is its own minimising set with
/// twenty-odd testers, this replaces about 45 augmenting paths per node.
fn singleton_minimum(g: &DiagGraph, sc: &mut Scratch, v: u32) -> Option<usize> {
    // The flow [`reaches_directly`] writes down: `1 + d` direct hops and
    // one more unit per tester that moves its own unit aside, so all `d`
    // of them when it reaches `1 + 2d`.
    let in_start = g.csr().in_start;
    let d = (in_start[v as usize + 1] - in_start[v as usize]) as usize;
    let twice = 1 + 2 * d;
    reaches_directly::<false>(g, sc, v, twice).then_some(twice)
}

/// Sets `S` that violate `target`-diagnosability (`ceil(|S|/2) + |∂S| <=
/// target`), at most one per node and at most `max` in all, from the
/// smallest nodes up. Used by the planner to generate cuts from every
/// violated node at once. Deterministic.
pub fn violated_sets(g: &DiagGraph, target: usize, max: usize) -> Vec<Vec<NodeId>> {
    violated_sets_among(g, target, max, nodes(g.node_count()))
}

/// [`violated_sets`] searching only from `candidates` (ascending node
/// indices): the violated sets of those nodes. When the graph is a
/// `target`-diagnosable graph with some edges removed, every violated set
/// holds the head of a removed edge, and that head is violated too
/// (docs/theory.md §12), so the heads are candidates enough to decide.
pub fn violated_sets_among(
    g: &DiagGraph,
    target: usize,
    max: usize,
    candidates: Vec<u32>,
) -> Vec<Vec<NodeId>> {
    // p <= 2·target  <=>  ceil(m_v) - 1 < target.
    // Saturating: a push never reaches it, so every node is then violated.
    let limit = target.saturating_mul(2).saturating_add(1);
    let visit = |sc: &mut Scratch, v: u32| push_from(g, sc, v, limit).complete.then_some(v);
    let violated: Vec<u32> = filter_nodes(g, candidates, visit);
    let mut sets: Vec<Vec<NodeId>> =
        filter_nodes(g, violated.into_iter().take(max).collect(), |sc, v| {
            push_from(g, sc, v, limit);
            Some(reachable_set(sc))
        });
    sets.sort();
    sets.dedup();
    sets
}

#[cfg(test)]
mod tests {
    use crate::graph::{DiagGraph, NodeId};
    use crate::kappa::flow::{
        augment_in, push_from, push_from_in, push_masked, reachable_set, singleton_minimum,
        Reroutes, Scratch,
    };

    /// Pseudo-random digraphs (a fixed linear congruential sequence) of 3
    /// to 12 nodes and varied density.
    fn graphs() -> impl Iterator<Item = DiagGraph> {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            (state >> 33) as u32
        };
        (0..400).map(move |_| {
            let n = 3 + next() % 10;
            let density = 1 + next() % 9;
            let edges: Vec<(u32, u32)> = (0..n * n)
                .filter(|&i| i / n != i % n && next() % 10 < density)
                .map(|i| (i / n, i % n))
                .collect();
            let names = (0..n).map(|i| format!("n{i}")).collect();
            DiagGraph::from_edges(names, edges).unwrap()
        })
    }

    /// A search stopped at any limit pushes what the paths one at a time
    /// push: the limits within the direct hops end without a search. With
    /// no edge left out, with one network edge blocked, and with a set of
    /// them masked.
    #[test]
    fn a_bounded_search_pushes_what_its_paths_push() {
        fn check<const MASKED: bool>(g: &DiagGraph, sc: &mut Scratch, v: u32, limit: usize) {
            let r = push_from_in::<MASKED>(g, sc, v, limit);
            let mut pushed = 0;
            while pushed < limit && augment_in::<MASKED>(g, sc, v) {
                pushed += 1;
            }
            let complete = pushed < limit;
            sc.reset(g.node_count());
            assert_eq!(
                (r.pushed, r.complete),
                (pushed, complete),
                "node {v}, limit {limit}"
            );
        }
        for (i, g) in graphs().take(150).enumerate() {
            let mut sc = Scratch::new(&g);
            let n = g.node_count();
            let entries = n + g.edge_count();
            for v in 0..n as u32 {
                let d = g.in_edges(NodeId(v)).len();
                for limit in 0..=2 * d + 3 {
                    check::<false>(&g, &mut sc, v, limit);
                    // Some network edge into the closed in-neighbourhood.
                    sc.blocked = ((i + limit) % entries) as u32;
                    check::<false>(&g, &mut sc, v, limit);
                    sc.blocked = u32::MAX;
                    sc.mask = (0..entries).map(|e| (e + i + limit) % 3 == 0).collect();
                    check::<true>(&g, &mut sc, v, limit);
                    sc.mask.clear();
                }
            }
        }
    }

    /// With a set of network edges masked, the reroutes written down for
    /// the whole graph settle only what the search would: at every limit
    /// the same answer as the paths one at a time, many of them limits
    /// past the direct hops, where the table's flow is looked at first.
    #[test]
    fn a_reroute_table_pushes_what_its_paths_push() {
        let mut by_table = 0;
        for (i, g) in graphs().take(200).enumerate() {
            let mut sc = Scratch::new(&g);
            let table = Reroutes::new(&g, &mut sc);
            let n = g.node_count();
            let entries = n + g.edge_count();
            for k in 0..3 {
                // Node entries stay: the losses mask edges only.
                sc.mask = (0..entries)
                    .map(|e| e >= n && (e + i + k) % (k + 3) == 0)
                    .collect();
                for v in 0..n as u32 {
                    let lo = g.csr().in_start[v as usize] as usize;
                    let d = g.in_edges(NodeId(v)).len();
                    let direct = 1 + (lo..lo + d).filter(|&p| !sc.mask[n + p]).count();
                    for limit in 0..=2 * d + 3 {
                        let r = push_masked(&g, &mut sc, v, limit, Some(&table));
                        let mut pushed = 0;
                        while pushed < limit && augment_in::<true>(&g, &mut sc, v) {
                            pushed += 1;
                        }
                        sc.reset(n);
                        assert_eq!(
                            (r.pushed, r.complete),
                            (pushed, pushed < limit),
                            "graph {i}, node {v}, limit {limit}"
                        );
                        by_table += usize::from(limit > direct && !r.complete);
                    }
                }
            }
        }
        assert!(
            by_table > 100,
            "{by_table} limits past the direct hops reached"
        );
    }

    /// The flow built directly for a node that is its own minimising set
    /// has the search's value, and the search's smallest set is that node;
    /// both outcomes of the first-fit choice occur.
    #[test]
    fn a_singleton_minimum_is_the_searchs() {
        let (mut found, mut left) = (0, 0);
        for g in graphs() {
            let mut sc = Scratch::new(&g);
            for v in 0..g.node_count() as u32 {
                let direct = singleton_minimum(&g, &mut sc, v);
                let r = push_from(&g, &mut sc, v, usize::MAX);
                let set = reachable_set(&sc);
                match direct {
                    Some(twice) => {
                        found += 1;
                        assert_eq!(twice, r.pushed, "node {v}");
                        assert_eq!(set, vec![NodeId(v)], "node {v}");
                    }
                    None => left += 1,
                }
            }
        }
        assert!(
            found > 100 && left > 100,
            "{found} settled directly, {left} searched"
        );
    }
}
