//! Checking a certificate file while it is read, on two threads.
//!
//! On a large window the file holds millions of names; reading it into a
//! tree first and checking afterwards keeps two copies of every list and
//! runs the two halves of the work one after the other. Here the calling
//! thread parses (borrowing names from the text) and a second thread, the
//! checker, resolves names and checks each part as it arrives:
//!
//! - the format, the graph (in batches of edges), kappa, the pair and the
//!   local section go to the checker over a channel, in file order;
//! - the per-node assignments, most of the work, are cut into *jobs* put in
//!   a pool both threads take from. Once the checker has built the graph and
//!   checked the pair (the graph is what every assignment is checked
//!   against), whichever thread is free checks the next job: the parser
//!   checks its own newest job when the checker already has a few waiting,
//!   and both empty the pool once the file is read. Parsing and checking
//!   then take about the same time on each thread, whatever the machine.
//!
//! The checks are the ones [`View::verify`](super::view::View) makes, from
//! the same functions, and the violation reported is the one it reports:
//! the first of the format, the graph, the pair and the node count, then
//! the first node whose assignment fails (an unknown name or a broken
//! rule; each thread records the lowest job it found failing), then the
//! local section. The key order of the file does not change this; parts
//! that need the graph wait for it.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Condvar, Mutex, MutexGuard, OnceLock, PoisonError};

use serde::de::{self, DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};

use super::check::{
    check_node_count, check_node_in, CertificateViolation, NodeAssignment, NodeScratch,
};
use super::view::{
    check_format, check_local_section, check_pair, graph_of, id_after, malformed, name_index,
    resolve_into, NameIndex, Verified, ViewLocal, ViewPair,
};
use crate::graph::{DiagGraph, NodeId};

/// Edges per batch: large enough that the channel costs nothing next to
/// the work, small enough that little is held at once.
const EDGE_BATCH: usize = 16 * 1024;
/// Parts in flight on the channel: enough that the parser does not wait
/// while the checker resolves edges.
const IN_FLIGHT: usize = 64;
/// Assignments per job at most, and the number of jobs aimed at on smaller
/// graphs (so that even a small file is shared between the threads).
const JOB_NODES: usize = 1024;
const JOBS: usize = 64;
/// Jobs waiting in the pool before the parser checks its newest one
/// itself: the checker always has the next one at hand.
const SLACK: usize = 2;
/// Jobs held while the checker builds the graph: the parser goes on parsing
/// meanwhile, up to about a third of the assignments on a large window.
const BACKLOG: usize = 32;

/// Reads and checks a certificate from its text. The outer error is text
/// that is not a certificate this reader can borrow from, or no second
/// thread to be had (the caller then reads it owned, on this thread, which
/// gives the definitive parse error); the inner one a certificate that does
/// not hold.
pub(super) fn verify_str(
    text: &str,
) -> Result<Result<Verified, CertificateViolation>, serde_json::Error> {
    let shared = Shared::default();
    let (parsed, checked, own) = std::thread::scope(|scope| {
        let (tx, rx) = sync_channel::<Part<'_>>(IN_FLIGHT);
        let shared = &shared;
        let worker = std::thread::Builder::new()
            .name("certificate-check".into())
            .spawn_scoped(scope, move || Checker::new(shared).run(rx))
            .map_err(|e| {
                <serde_json::Error as de::Error>::custom(format!("no checking thread: {e}"))
            })?;
        // Whatever happens below, the checker must learn that no more jobs
        // will come, or it would wait for them.
        let _over = ParsedOnDrop(shared);
        let mut feeder = Feeder::new(shared);
        let parsed = {
            let mut de = serde_json::Deserializer::from_str(text);
            de.deserialize_map(Top {
                tx: &tx,
                feeder: &mut feeder,
            })
            .and_then(|()| de.end())
        };
        shared.update(|p| {
            p.parsed = true;
            p.unreadable = parsed.is_err();
        });
        drop(tx);
        if parsed.is_ok() {
            feeder.help();
        }
        let checked = match worker.join() {
            Ok(c) => c,
            Err(panic) => std::panic::resume_unwind(panic),
        };
        Ok::<_, serde_json::Error>((parsed, checked, feeder.own.error))
    })?;
    parsed?;
    Ok(checked.verdict(own, shared.ready.into_inner()))
}

/// A part of the file other than the assignments, as the parser hands it
/// over.
enum Part<'a> {
    Format(&'a str),
    Nodes(Vec<&'a str>),
    Edges(Vec<[&'a str; 2]>),
    GraphDone,
    Kappa(usize),
    Upper(ViewPair<'a>),
    Local(Vec<ViewLocal<'a>>),
}

/// The assignments of one job, flattened: one list of each kind for all
/// its nodes (a list per node would cost more to allocate and free than to
/// check).
#[derive(Default)]
struct Assignments<'a> {
    nodes: Vec<&'a str>,
    units: Vec<&'a str>,
    unit_ends: Vec<usize>,
    moves: Vec<[&'a str; 2]>,
    move_ends: Vec<usize>,
}

impl<'a> Assignments<'a> {
    fn with_capacity(nodes: usize) -> Self {
        Assignments {
            nodes: Vec::with_capacity(nodes),
            unit_ends: Vec::with_capacity(nodes),
            move_ends: Vec::with_capacity(nodes),
            ..Assignments::default()
        }
    }

    fn len(&self) -> usize {
        self.nodes.len()
    }

    /// The `i`-th node's name, units and moves.
    fn get(&self, i: usize) -> (&'a str, &[&'a str], &[[&'a str; 2]]) {
        let start = |ends: &[usize]| if i == 0 { 0 } else { ends[i - 1] };
        (
            self.nodes[i],
            &self.units[start(&self.unit_ends)..self.unit_ends[i]],
            &self.moves[start(&self.move_ends)..self.move_ends[i]],
        )
    }
}

/// Consecutive assignments: the `seq`-th job, starting at node `start`.
struct Job<'a> {
    seq: usize,
    start: usize,
    list: Assignments<'a>,
}

/// What checking an assignment needs; published by the checker once the
/// graph is built and the pair checked.
struct Ready<'a> {
    graph: DiagGraph,
    index: NameIndex<'a>,
    kappa: usize,
}

/// The jobs not yet taken, and what each thread tells the other.
#[derive(Default)]
struct Pool<'a> {
    jobs: VecDeque<Job<'a>>,
    /// Assignments parsed so far.
    total: usize,
    /// The parser hands over no more jobs.
    parsed: bool,
    /// The text is not a certificate this reader can read: nothing found
    /// here will be reported (the owned reader decides).
    unreadable: bool,
    /// [`Shared::ready`] is set: jobs can be checked.
    ready: bool,
    /// Jobs need no more checking: the checker met a violation that comes
    /// before them, or it has stopped.
    stopped: bool,
}

struct Shared<'a> {
    pool: Mutex<Pool<'a>>,
    changed: Condvar,
    ready: OnceLock<Ready<'a>>,
    /// The lowest job known to hold a violation: later jobs need no check.
    first_bad: AtomicUsize,
}

impl Default for Shared<'_> {
    fn default() -> Self {
        Shared {
            pool: Mutex::default(),
            changed: Condvar::new(),
            ready: OnceLock::new(),
            first_bad: AtomicUsize::new(usize::MAX),
        }
    }
}

impl<'a> Shared<'a> {
    // A thread that panicked holding the lock is reported by the join;
    // the other thread goes on with the pool as it was.
    fn lock(&self) -> MutexGuard<'_, Pool<'a>> {
        self.pool.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn wait<'g>(&self, pool: MutexGuard<'g, Pool<'a>>) -> MutexGuard<'g, Pool<'a>> {
        self.changed
            .wait(pool)
            .unwrap_or_else(PoisonError::into_inner)
    }

    fn update(&self, f: impl FnOnce(&mut Pool<'a>)) {
        f(&mut self.lock());
        self.changed.notify_all();
    }

    /// The next job; when the pool is empty, waits for one until the file
    /// is read.
    fn next_job(&self) -> Option<Job<'a>> {
        let mut pool = self.lock();
        loop {
            if let Some(job) = pool.jobs.pop_front() {
                return Some(job);
            }
            if pool.parsed {
                return None;
            }
            pool = self.wait(pool);
        }
    }
}

/// Marks the parse over when dropped, also on a panic.
struct ParsedOnDrop<'s, 'a>(&'s Shared<'a>);

impl Drop for ParsedOnDrop<'_, '_> {
    fn drop(&mut self) {
        self.0.update(|p| p.parsed = true);
    }
}

/// Marks the checker stopped when dropped, also on a panic.
struct StoppedOnDrop<'s, 'a>(&'s Shared<'a>);

impl Drop for StoppedOnDrop<'_, '_> {
    fn drop(&mut self) {
        self.0.update(|p| p.stopped = true);
    }
}

/// One thread's means to check jobs, and the first violation it met.
struct JobChecker {
    assignment: NodeAssignment,
    scratch: NodeScratch,
    /// The job and the violation.
    error: Option<(usize, CertificateViolation)>,
}

impl JobChecker {
    fn new() -> Self {
        JobChecker {
            assignment: NodeAssignment::new(NodeId(0), Vec::new(), Vec::new()),
            scratch: NodeScratch::default(),
            error: None,
        }
    }

    fn check(&mut self, shared: &Shared<'_>, job: &Job<'_>) {
        if job.seq > shared.first_bad.load(Ordering::Relaxed) {
            return;
        }
        let result = match shared.ready.get() {
            Some(ready) => self.check_nodes(ready, job),
            // Jobs are taken only once the pool says ready, which is said
            // only after this is set; never passed unchecked.
            None => Err(malformed("assignments taken before the graph".into())),
        };
        if let Err(e) = result {
            shared.first_bad.fetch_min(job.seq, Ordering::Relaxed);
            if self.error.as_ref().is_none_or(|(s, _)| job.seq < *s) {
                self.error = Some((job.seq, e));
            }
        }
    }

    fn check_nodes(
        &mut self,
        ready: &Ready<'_>,
        job: &Job<'_>,
    ) -> Result<(), CertificateViolation> {
        let n = ready.graph.node_count();
        for i in 0..job.list.len() {
            let position = job.start + i;
            // Assignments beyond the node count are only counted: the
            // count is the violation, reported once the file is read.
            if position >= n {
                break;
            }
            let (node, units, moves) = job.list.get(i);
            resolve_into(&ready.index, node, units, moves, &mut self.assignment)?;
            check_node_in(
                &ready.graph,
                ready.kappa,
                position,
                &self.assignment,
                &mut self.scratch,
            )?;
        }
        Ok(())
    }
}

/// The first of two job violations.
fn first_job_error(
    a: Option<(usize, CertificateViolation)>,
    b: Option<(usize, CertificateViolation)>,
) -> Option<CertificateViolation> {
    match (a, b) {
        (Some(a), Some(b)) => Some(if a.0 <= b.0 { a.1 } else { b.1 }),
        (a, b) => a.or(b).map(|(_, e)| e),
    }
}

/// The parser's side of the pool.
struct Feeder<'s, 'a> {
    shared: &'s Shared<'a>,
    /// Whether the graph, kappa and the pair have been handed over: the
    /// checker can then get ready without more input, so waiting for it
    /// is safe.
    graph: bool,
    kappa: bool,
    upper: bool,
    /// Assignments per job.
    job_nodes: usize,
    jobs: usize,
    total: usize,
    own: JobChecker,
}

impl<'s, 'a> Feeder<'s, 'a> {
    fn new(shared: &'s Shared<'a>) -> Self {
        Feeder {
            shared,
            graph: false,
            kappa: false,
            upper: false,
            job_nodes: JOB_NODES,
            jobs: 0,
            total: 0,
            own: JobChecker::new(),
        }
    }

    /// Jobs of about `n / JOBS` assignments for a graph of `n` nodes.
    fn size_jobs(&mut self, n: usize) {
        self.job_nodes = (n / JOBS).clamp(1, JOB_NODES);
    }

    /// Hands a job over, or checks it here when the checker has enough.
    fn submit(&mut self, list: Assignments<'a>) {
        let job = Job {
            seq: self.jobs,
            start: self.total,
            list,
        };
        self.jobs += 1;
        self.total += job.list.len();
        let may_wait = self.graph && self.kappa && self.upper;
        let mut pool = self.shared.lock();
        pool.total = self.total;
        loop {
            if pool.stopped {
                // A violation came before: the job need not be checked.
                return;
            }
            if pool.ready && pool.jobs.len() >= SLACK {
                drop(pool);
                self.own.check(self.shared, &job);
                return;
            }
            if pool.ready || pool.jobs.len() < BACKLOG || !may_wait {
                pool.jobs.push_back(job);
                drop(pool);
                self.shared.changed.notify_all();
                return;
            }
            pool = self.shared.wait(pool);
        }
    }

    /// Once the file is read: checks jobs beside the checker until none is
    /// left (or until it is clear they will not be checkable).
    fn help(&mut self) {
        loop {
            let mut pool = self.shared.lock();
            while !pool.ready && !pool.stopped {
                pool = self.shared.wait(pool);
            }
            if pool.stopped {
                return;
            }
            let Some(job) = pool.jobs.pop_front() else {
                return;
            };
            drop(pool);
            self.own.check(self.shared, &job);
        }
    }
}

/// What the checker found.
struct Checked {
    /// The first violation in what comes before the assignments.
    error: Option<CertificateViolation>,
    /// The first violation in the jobs it checked.
    jobs: Option<(usize, CertificateViolation)>,
    /// The local section's violation.
    local: Option<CertificateViolation>,
    local_nodes: Option<usize>,
}

impl Checked {
    /// The verdict, with the violation the parser's own jobs met.
    fn verdict(
        self,
        own: Option<(usize, CertificateViolation)>,
        ready: Option<Ready<'_>>,
    ) -> Result<Verified, CertificateViolation> {
        if let Some(e) = self
            .error
            .or_else(|| first_job_error(self.jobs, own))
            .or(self.local)
        {
            return Err(e);
        }
        let ready = ready.ok_or_else(|| malformed("the certificate has no graph".into()))?;
        Ok(Verified {
            graph: ready.graph,
            kappa: ready.kappa,
            local_nodes: self.local_nodes,
        })
    }
}

/// The checking thread: state of what has arrived so far.
struct Checker<'s, 'a> {
    shared: &'s Shared<'a>,
    error: Option<CertificateViolation>,
    local_error: Option<CertificateViolation>,
    nodes: Option<Vec<&'a str>>,
    index: NameIndex<'a>,
    edges: Vec<(u32, u32)>,
    /// Edges that arrived before the node list.
    early_edges: Vec<[&'a str; 2]>,
    graph_done: bool,
    kappa: Option<usize>,
    upper: Option<ViewPair<'a>>,
    ready: bool,
    local: Option<Vec<ViewLocal<'a>>>,
    jobs: JobChecker,
}

impl<'s, 'a> Checker<'s, 'a> {
    fn new(shared: &'s Shared<'a>) -> Self {
        Checker {
            shared,
            error: None,
            local_error: None,
            nodes: None,
            index: NameIndex::default(),
            edges: Vec::new(),
            early_edges: Vec::new(),
            graph_done: false,
            kappa: None,
            upper: None,
            ready: false,
            local: None,
            jobs: JobChecker::new(),
        }
    }

    fn run(mut self, rx: Receiver<Part<'a>>) -> Checked {
        let _stopped = StoppedOnDrop(self.shared);
        for part in rx {
            // After a violation the channel is only drained.
            if self.error.is_none() {
                if let Err(e) = self.take(part) {
                    self.fail(e);
                }
            }
        }
        self.finish()
    }

    /// A violation before the assignments: they need no more checking.
    fn fail(&mut self, e: CertificateViolation) {
        self.error = Some(e);
        self.shared.update(|p| p.stopped = true);
    }

    fn take(&mut self, part: Part<'a>) -> Result<(), CertificateViolation> {
        match part {
            Part::Format(f) => check_format(f)?,
            Part::Nodes(nodes) => {
                self.index = name_index(&nodes)?;
                self.nodes = Some(nodes);
                let early = std::mem::take(&mut self.early_edges);
                self.add_edges(&early)?;
            }
            Part::Edges(batch) if self.nodes.is_some() => self.add_edges(&batch)?,
            Part::Edges(batch) => self.early_edges.extend(batch),
            Part::GraphDone => self.graph_done = true,
            Part::Kappa(k) => self.kappa = Some(k),
            Part::Upper(p) => self.upper = Some(p),
            Part::Local(l) => self.local = Some(l),
        }
        if !self.ready && self.graph_done && self.kappa.is_some() && self.upper.is_some() {
            self.get_ready()?;
            self.check_jobs();
        }
        Ok(())
    }

    fn add_edges(&mut self, batch: &[[&str; 2]]) -> Result<(), CertificateViolation> {
        self.edges.reserve(batch.len());
        let (mut last_u, mut last_w) = (None, None);
        for [u, w] in batch {
            let u = id_after(&self.index, &mut last_u, u, "an edge")?;
            let w = id_after(&self.index, &mut last_w, w, "an edge")?;
            self.edges.push((u.0, w.0));
        }
        Ok(())
    }

    /// Builds the graph, checks the pair (when it has come), and makes the
    /// jobs checkable.
    fn get_ready(&mut self) -> Result<(), CertificateViolation> {
        let (Some(nodes), Some(kappa)) = (&self.nodes, self.kappa) else {
            return Err(malformed("the certificate has no graph or no kappa".into()));
        };
        let graph = graph_of(nodes, std::mem::take(&mut self.edges))?;
        if let Some(p) = &self.upper {
            check_pair(&graph, &self.index, kappa, p)?;
        }
        let index = std::mem::take(&mut self.index);
        if self
            .shared
            .ready
            .set(Ready {
                graph,
                index,
                kappa,
            })
            .is_err()
        {
            return Err(malformed("the graph was built twice".into()));
        }
        self.ready = true;
        self.shared.update(|p| p.ready = true);
        Ok(())
    }

    /// Checks jobs until the file is read and none is left.
    fn check_jobs(&mut self) {
        while let Some(job) = self.shared.next_job() {
            self.jobs.check(self.shared, &job);
        }
    }

    /// Everything still waiting, once the whole file is read. The parser
    /// has checked that every required part was present.
    fn finish(mut self) -> Checked {
        if self.error.is_none() && !self.shared.lock().unreadable {
            if let Err(e) = self.finish_checks() {
                self.fail(e);
            }
        }
        Checked {
            error: self.error,
            jobs: self.jobs.error,
            local: self.local_error,
            local_nodes: self.local.as_ref().map(Vec::len),
        }
    }

    fn finish_checks(&mut self) -> Result<(), CertificateViolation> {
        if !self.ready {
            // The graph is complete now whatever the key order.
            self.get_ready()?;
        }
        self.check_jobs();
        let Some(ready) = self.shared.ready.get() else {
            return Err(malformed("the certificate has no graph".into()));
        };
        if self.upper.is_none() {
            return Err(malformed("the certificate has no upper pair".into()));
        }
        let (n, found) = (ready.graph.node_count(), self.shared.lock().total);
        // Reported before any assignment's violation (`fail`).
        check_node_count(n, found)?;
        if let Some(local) = &self.local {
            self.local_error =
                check_local_section(&ready.graph, &ready.index, ready.kappa, local).err();
        }
        Ok(())
    }
}

/// Hands a part over. The checker listens to the end (after a violation it
/// only drains); it can stop early only by panicking, which joining it
/// reports.
fn send<'a>(tx: &SyncSender<Part<'a>>, part: Part<'a>) {
    let _ = tx.send(part);
}

/// Rejects a key seen twice, as the derived reader of the same document
/// does.
fn once<E: de::Error>(seen: &mut bool, key: &'static str) -> Result<(), E> {
    if std::mem::replace(seen, true) {
        Err(E::duplicate_field(key))
    } else {
        Ok(())
    }
}

/// The top-level object.
struct Top<'s, 'f, 'a> {
    tx: &'s SyncSender<Part<'a>>,
    feeder: &'s mut Feeder<'f, 'a>,
}

impl<'de> Visitor<'de> for Top<'_, '_, 'de> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a persys-plan certificate object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let (mut format, mut graph, mut kappa, mut upper, mut lower, mut local) =
            (false, false, false, false, false, false);
        while let Some(key) = map.next_key::<&'de str>()? {
            match key {
                "format" => {
                    once(&mut format, "format")?;
                    send(self.tx, Part::Format(map.next_value()?));
                }
                "graph" => {
                    once(&mut graph, "graph")?;
                    let n = map.next_value_seed(GraphSeed { tx: self.tx })?;
                    self.feeder.size_jobs(n);
                    self.feeder.graph = true;
                }
                "kappa" => {
                    once(&mut kappa, "kappa")?;
                    send(self.tx, Part::Kappa(map.next_value()?));
                    self.feeder.kappa = true;
                }
                "upper" => {
                    once(&mut upper, "upper")?;
                    send(self.tx, Part::Upper(map.next_value()?));
                    self.feeder.upper = true;
                }
                "lower" => {
                    once(&mut lower, "lower")?;
                    map.next_value_seed(LowerSeed {
                        feeder: &mut *self.feeder,
                    })?;
                }
                "local" => {
                    once(&mut local, "local")?;
                    if let Some(l) = map.next_value::<Option<Vec<ViewLocal<'de>>>>()? {
                        send(self.tx, Part::Local(l));
                    }
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        for (present, key) in [
            (format, "format"),
            (graph, "graph"),
            (kappa, "kappa"),
            (upper, "upper"),
            (lower, "lower"),
        ] {
            if !present {
                return Err(de::Error::missing_field(key));
            }
        }
        Ok(())
    }
}

/// The `graph` object; its value is the node count.
struct GraphSeed<'s, 'a> {
    tx: &'s SyncSender<Part<'a>>,
}

impl<'de> DeserializeSeed<'de> for GraphSeed<'_, 'de> {
    type Value = usize;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<usize, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for GraphSeed<'_, 'de> {
    type Value = usize;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a graph object with `nodes` and `edges`")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<usize, A::Error> {
        let (mut nodes, mut edges) = (None, false);
        while let Some(key) = map.next_key::<&'de str>()? {
            match key {
                "nodes" => {
                    if nodes.is_some() {
                        return Err(de::Error::duplicate_field("nodes"));
                    }
                    let list: Vec<&'de str> = map.next_value()?;
                    nodes = Some(list.len());
                    send(self.tx, Part::Nodes(list));
                }
                "edges" => {
                    once(&mut edges, "edges")?;
                    map.next_value_seed(EdgeBatches { tx: self.tx })?;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        let Some(n) = nodes else {
            return Err(de::Error::missing_field("nodes"));
        };
        if !edges {
            return Err(de::Error::missing_field("edges"));
        }
        send(self.tx, Part::GraphDone);
        Ok(n)
    }
}

/// The edge list, handed over in batches.
struct EdgeBatches<'s, 'a> {
    tx: &'s SyncSender<Part<'a>>,
}

impl<'de> DeserializeSeed<'de> for EdgeBatches<'_, 'de> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for EdgeBatches<'_, 'de> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("an array of edges")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut batch = Vec::with_capacity(EDGE_BATCH);
        while let Some(edge) = seq.next_element::<[&'de str; 2]>()? {
            batch.push(edge);
            if batch.len() == EDGE_BATCH {
                let full = std::mem::replace(&mut batch, Vec::with_capacity(EDGE_BATCH));
                send(self.tx, Part::Edges(full));
            }
        }
        if !batch.is_empty() {
            send(self.tx, Part::Edges(batch));
        }
        Ok(())
    }
}

/// The `lower` array, cut into jobs.
struct LowerSeed<'s, 'f, 'a> {
    feeder: &'s mut Feeder<'f, 'a>,
}

impl<'de> DeserializeSeed<'de> for LowerSeed<'_, '_, 'de> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for LowerSeed<'_, '_, 'de> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("an array of node assignments")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let size = self.feeder.job_nodes;
        let mut list = Assignments::with_capacity(size);
        while seq
            .next_element_seed(AssignmentSeed { list: &mut list })?
            .is_some()
        {
            if list.len() == size {
                let full = std::mem::replace(&mut list, Assignments::with_capacity(size));
                self.feeder.submit(full);
            }
        }
        if list.len() > 0 {
            self.feeder.submit(list);
        }
        Ok(())
    }
}

/// One node's assignment `{"node", "units", "moves"}` (any key order,
/// unknown keys ignored, as the derived reader does), appended to a job.
/// Other forms are left to the owned reader.
struct AssignmentSeed<'s, 'a> {
    list: &'s mut Assignments<'a>,
}

impl<'de> DeserializeSeed<'de> for AssignmentSeed<'_, 'de> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for AssignmentSeed<'_, 'de> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a node assignment object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let list = self.list;
        let (mut node, mut units, mut moves) = (None, false, false);
        while let Some(key) = map.next_key::<&'de str>()? {
            match key {
                "node" => {
                    if node.is_some() {
                        return Err(de::Error::duplicate_field("node"));
                    }
                    node = Some(map.next_value::<&'de str>()?);
                }
                "units" => {
                    once(&mut units, "units")?;
                    map.next_value_seed(Append(&mut list.units))?;
                }
                "moves" => {
                    once(&mut moves, "moves")?;
                    map.next_value_seed(Append(&mut list.moves))?;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        let Some(node) = node else {
            return Err(de::Error::missing_field("node"));
        };
        if !units {
            return Err(de::Error::missing_field("units"));
        }
        if !moves {
            return Err(de::Error::missing_field("moves"));
        }
        list.nodes.push(node);
        list.unit_ends.push(list.units.len());
        list.move_ends.push(list.moves.len());
        Ok(())
    }
}

/// An array whose elements are appended to a list.
struct Append<'s, T>(&'s mut Vec<T>);

impl<'de, T: serde::Deserialize<'de>> DeserializeSeed<'de> for Append<'_, T> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de, T: serde::Deserialize<'de>> Visitor<'de> for Append<'_, T> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("an array")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        while let Some(x) = seq.next_element::<T>()? {
            self.0.push(x);
        }
        Ok(())
    }
}
