//! Checking a certificate file while it is read.
//!
//! On a large window the file holds millions of names; reading it into a
//! tree first and checking afterwards keeps two copies of every list and
//! runs the two halves of the work one after the other. Here one thread
//! parses (borrowing names from the text) and hands the lists over in
//! batches; a second thread resolves the names and checks each part as it
//! arrives, so parsing and checking overlap and each node's assignment is
//! dropped once checked.
//!
//! The checks are the ones [`View::verify`](super::view::View) makes, from
//! the same functions; the order differs only for files whose keys are not
//! in the canonical order (parts that need the graph wait for it), and the
//! violation reported is then the first one met in that order.

use std::sync::mpsc::{sync_channel, Receiver, SyncSender};

use serde::de::{self, DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};

use super::check::{check_node, CertificateViolation, NodeAssignment};
use super::view::{
    check_format, check_local_section, check_pair, graph_of, id_after, name_index, resolve_node,
    NameIndex, Verified, ViewLocal, ViewNode, ViewPair,
};
use crate::graph::DiagGraph;

/// Elements per batch: large enough that the channel costs nothing next to
/// the work, small enough that little is held at once.
const EDGE_BATCH: usize = 16 * 1024;
const NODE_BATCH: usize = 1024;
/// Batches in flight between the two threads: enough that the parser does
/// not wait while the checker builds the graph (about a tenth of the work
/// on a large window), at most about a third of the lists held at once.
const IN_FLIGHT: usize = 64;

/// A part of the file, as the parser hands it over.
enum Part<'a> {
    Format(&'a str),
    Nodes(Vec<&'a str>),
    Edges(Vec<[&'a str; 2]>),
    GraphDone,
    Kappa(usize),
    Upper(ViewPair<'a>),
    Lower(Vec<ViewNode<'a>>),
    Local(Vec<ViewLocal<'a>>),
}

/// Reads and checks a certificate from its text. The outer error is text
/// that is not a certificate this reader can borrow from, or no second
/// thread to be had (the caller then reads it owned, on this thread, which
/// gives the definitive parse error); the inner one a certificate that does
/// not hold.
pub(super) fn verify_str(
    text: &str,
) -> Result<Result<Verified, CertificateViolation>, serde_json::Error> {
    std::thread::scope(|scope| {
        let (tx, rx) = sync_channel::<Part<'_>>(IN_FLIGHT);
        let worker = std::thread::Builder::new()
            .name("certificate-check".into())
            .spawn_scoped(scope, move || Checker::default().run(rx))
            .map_err(|e| {
                <serde_json::Error as de::Error>::custom(format!("no checking thread: {e}"))
            })?;
        let parsed = {
            let mut de = serde_json::Deserializer::from_str(text);
            let r = de.deserialize_map(Top { tx: &tx }).and_then(|()| de.end());
            drop(tx);
            r
        };
        let checked = match worker.join() {
            Ok(c) => c,
            Err(panic) => std::panic::resume_unwind(panic),
        };
        parsed.map(|()| checked)
    })
}

/// The checking side: state of what has arrived so far.
#[derive(Default)]
struct Checker<'a> {
    error: Option<CertificateViolation>,
    nodes: Option<Vec<&'a str>>,
    index: NameIndex<'a>,
    edges: Vec<(u32, u32)>,
    /// Edges that arrived before the node list.
    early_edges: Vec<[&'a str; 2]>,
    graph_done: bool,
    graph: Option<DiagGraph>,
    kappa: Option<usize>,
    upper: Option<ViewPair<'a>>,
    upper_checked: bool,
    /// Assignments that arrived before the graph or kappa.
    early_lower: Vec<ViewNode<'a>>,
    lower_checked: usize,
    local: Option<Vec<ViewLocal<'a>>>,
}

impl<'a> Checker<'a> {
    fn run(mut self, rx: Receiver<Part<'a>>) -> Result<Verified, CertificateViolation> {
        for part in rx {
            if self.error.is_none() {
                if let Err(e) = self.take(part) {
                    self.error = Some(e);
                }
            }
        }
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.finish()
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
            Part::Lower(batch) => {
                if self.ready()? {
                    self.check_lower(&batch)?;
                } else {
                    self.early_lower.extend(batch);
                }
            }
            Part::Local(l) => self.local = Some(l),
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

    /// Whether assignments can be checked now: the graph is complete (and
    /// then built) and kappa is known. The upper pair, when it has
    /// arrived, is checked first, as in the canonical order.
    fn ready(&mut self) -> Result<bool, CertificateViolation> {
        if self.graph.is_none() {
            match &self.nodes {
                Some(nodes) if self.graph_done => {
                    self.graph = Some(graph_of(nodes, std::mem::take(&mut self.edges))?);
                }
                _ => return Ok(false),
            }
        }
        let (Some(g), Some(k)) = (&self.graph, self.kappa) else {
            return Ok(false);
        };
        if !self.upper_checked {
            if let Some(p) = &self.upper {
                check_pair(g, &self.index, k, p)?;
                self.upper_checked = true;
            }
        }
        Ok(true)
    }

    fn check_lower(&mut self, batch: &[ViewNode<'_>]) -> Result<(), CertificateViolation> {
        let (Some(g), Some(k)) = (&self.graph, self.kappa) else {
            return Err(super::view::malformed(
                "assignments before the graph and kappa".into(),
            ));
        };
        let n = g.node_count();
        for a in batch {
            // Assignments beyond the node count are only counted: the
            // count is the violation, reported once the file is read.
            if self.lower_checked < n {
                let a: NodeAssignment = resolve_node(&self.index, a)?;
                check_node(g, k, self.lower_checked, &a)?;
            }
            self.lower_checked += 1;
        }
        Ok(())
    }

    /// Everything still waiting, once the whole file is read. The parser
    /// has checked that every required part was present.
    fn finish(mut self) -> Result<Verified, CertificateViolation> {
        // The graph is complete now whatever the key order.
        self.graph_done = true;
        if !self.ready()? {
            return Err(super::view::malformed(
                "the certificate has no graph or no kappa".into(),
            ));
        }
        let early = std::mem::take(&mut self.early_lower);
        self.check_lower(&early)?;
        let (Some(g), Some(kappa)) = (self.graph.take(), self.kappa) else {
            return Err(super::view::malformed(
                "the certificate has no graph or no kappa".into(),
            ));
        };
        // `ready` checked the pair, which the parser made sure is there.
        if !self.upper_checked {
            return Err(super::view::malformed(
                "the certificate has no upper pair".into(),
            ));
        }
        if self.lower_checked != g.node_count() {
            return Err(too_many_or_few(g.node_count(), self.lower_checked));
        }
        if let Some(local) = &self.local {
            check_local_section(&g, &self.index, kappa, local)?;
        }
        Ok(Verified {
            graph: g,
            kappa,
            local_nodes: self.local.as_ref().map(Vec::len),
        })
    }
}

/// The lower half must hold one assignment per node, the check
/// `check_lower` makes on a whole certificate.
fn too_many_or_few(n: usize, found: usize) -> CertificateViolation {
    CertificateViolation::NodeMismatch {
        expected: format!("{n} nodes"),
        found: format!("{found} nodes"),
    }
}

/// Hands a part over. The checker listens to the end (after a violation it
/// only drains); it can stop early only by panicking, which joining it
/// reports.
fn send<'a>(tx: &SyncSender<Part<'a>>, part: Part<'a>) {
    let _ = tx.send(part);
}

/// The top-level object.
struct Top<'s, 'a> {
    tx: &'s SyncSender<Part<'a>>,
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

impl<'de> Visitor<'de> for Top<'_, 'de> {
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
                    map.next_value_seed(GraphSeed { tx: self.tx })?;
                }
                "kappa" => {
                    once(&mut kappa, "kappa")?;
                    send(self.tx, Part::Kappa(map.next_value()?));
                }
                "upper" => {
                    once(&mut upper, "upper")?;
                    send(self.tx, Part::Upper(map.next_value()?));
                }
                "lower" => {
                    once(&mut lower, "lower")?;
                    map.next_value_seed(Batches {
                        tx: self.tx,
                        size: NODE_BATCH,
                        wrap: Part::Lower,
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

/// The `graph` object.
struct GraphSeed<'s, 'a> {
    tx: &'s SyncSender<Part<'a>>,
}

impl<'de> DeserializeSeed<'de> for GraphSeed<'_, 'de> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for GraphSeed<'_, 'de> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a graph object with `nodes` and `edges`")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let (mut nodes, mut edges) = (false, false);
        while let Some(key) = map.next_key::<&'de str>()? {
            match key {
                "nodes" => {
                    once(&mut nodes, "nodes")?;
                    send(self.tx, Part::Nodes(map.next_value()?));
                }
                "edges" => {
                    once(&mut edges, "edges")?;
                    map.next_value_seed(Batches {
                        tx: self.tx,
                        size: EDGE_BATCH,
                        wrap: Part::Edges,
                    })?;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        if !nodes {
            return Err(de::Error::missing_field("nodes"));
        }
        if !edges {
            return Err(de::Error::missing_field("edges"));
        }
        send(self.tx, Part::GraphDone);
        Ok(())
    }
}

/// A long array, handed over in batches of `size` elements.
struct Batches<'s, 'a, T> {
    tx: &'s SyncSender<Part<'a>>,
    size: usize,
    wrap: fn(Vec<T>) -> Part<'a>,
}

impl<'de, T: serde::Deserialize<'de>> DeserializeSeed<'de> for Batches<'_, 'de, T> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de, T: serde::Deserialize<'de>> Visitor<'de> for Batches<'_, 'de, T> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("an array")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut batch = Vec::with_capacity(self.size);
        while let Some(x) = seq.next_element::<T>()? {
            batch.push(x);
            if batch.len() == self.size {
                let full = std::mem::replace(&mut batch, Vec::with_capacity(self.size));
                send(self.tx, (self.wrap)(full));
            }
        }
        if !batch.is_empty() {
            send(self.tx, (self.wrap)(batch));
        }
        Ok(())
    }
}
