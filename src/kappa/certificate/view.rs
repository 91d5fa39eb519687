//! Certificates with borrowed names, and their checking from JSON.

use super::check::{
    check_local, check_node, check_node_count, check_upper, first_failing_node,
    CertificateViolation, LocalCertificate, NodeAssignment, CERTIFICATE_FORMAT,
};
use crate::graph::{DiagGraph, NodeId};

/// What a certificate file that holds proves.
#[derive(Clone, Debug)]
pub struct Verified {
    /// The certificate's graph.
    pub graph: DiagGraph,
    /// Its kappa, exactly.
    pub kappa: usize,
    /// Nodes whose local diagnosability the file also certifies.
    pub local_nodes: Option<usize>,
}

/// A certificate with borrowed names: what [`CertificateFile::verify`]
/// checks, read straight from the input or viewed from an owned file.
#[derive(serde::Deserialize)]
pub(super) struct View<'a> {
    pub(super) format: &'a str,
    #[serde(borrow)]
    pub(super) graph: ViewGraph<'a>,
    pub(super) kappa: usize,
    #[serde(borrow)]
    pub(super) upper: ViewPair<'a>,
    #[serde(borrow)]
    pub(super) lower: Vec<ViewNode<'a>>,
    #[serde(borrow, default)]
    pub(super) local: Option<Vec<ViewLocal<'a>>>,
}

#[derive(serde::Deserialize)]
pub(super) struct ViewLocal<'a> {
    pub(super) node: &'a str,
    pub(super) kappa: usize,
    #[serde(borrow)]
    pub(super) witness: Vec<&'a str>,
    #[serde(borrow)]
    pub(super) units: Vec<&'a str>,
    #[serde(borrow)]
    pub(super) moves: Vec<[&'a str; 2]>,
}

#[derive(serde::Deserialize)]
pub(super) struct ViewGraph<'a> {
    #[serde(borrow)]
    pub(super) nodes: Vec<&'a str>,
    #[serde(borrow)]
    pub(super) edges: Vec<[&'a str; 2]>,
}

#[derive(serde::Deserialize)]
pub(super) struct ViewPair<'a> {
    #[serde(borrow)]
    pub(super) f1: Vec<&'a str>,
    #[serde(borrow)]
    pub(super) f2: Vec<&'a str>,
}

#[derive(serde::Deserialize)]
pub(super) struct ViewNode<'a> {
    pub(super) node: &'a str,
    #[serde(borrow)]
    pub(super) units: Vec<&'a str>,
    #[serde(borrow)]
    pub(super) moves: Vec<[&'a str; 2]>,
}

/// Node names to ids.
pub(super) type NameIndex<'a> = rustc_hash::FxHashMap<&'a str, u32>;

pub(super) fn malformed(what: String) -> CertificateViolation {
    CertificateViolation::Malformed(what)
}

/// The `format` field's check.
pub(super) fn check_format(format: &str) -> Result<(), CertificateViolation> {
    if format == CERTIFICATE_FORMAT {
        Ok(())
    } else {
        Err(malformed(format!(
            "`format` is `{format}`, not `{CERTIFICATE_FORMAT}`"
        )))
    }
}

/// The index of the graph's node list; a name listed twice is a violation.
pub(super) fn name_index<'a>(nodes: &[&'a str]) -> Result<NameIndex<'a>, CertificateViolation> {
    let mut index = NameIndex::default();
    index.reserve(nodes.len());
    for (i, &name) in nodes.iter().enumerate() {
        if index.insert(name, i as u32).is_some() {
            return Err(malformed(format!("node `{name}` is listed twice")));
        }
    }
    Ok(index)
}

/// One name's node; `what` says where the name was found.
pub(super) fn id(
    index: &NameIndex<'_>,
    name: &str,
    what: &str,
) -> Result<NodeId, CertificateViolation> {
    index.get(name).map(|&i| NodeId(i)).ok_or_else(|| {
        malformed(format!(
            "{what} names `{name}`, which is not a node of the graph"
        ))
    })
}

/// The last name looked up at one position of a list, and its node.
pub(super) type Last<'n> = Option<(&'n str, NodeId)>;

/// [`id`] remembering the last name: in the files the tool writes,
/// consecutive edges share their tester and units come in pairs, so about
/// half the lookups repeat the one before (a short compare instead of a
/// hash probe, on a large window the main cost of checking).
pub(super) fn id_after<'n>(
    index: &NameIndex<'_>,
    last: &mut Last<'n>,
    name: &'n str,
    what: &str,
) -> Result<NodeId, CertificateViolation> {
    if let Some((prev, v)) = *last {
        if prev == name {
            return Ok(v);
        }
    }
    let v = id(index, name, what)?;
    *last = Some((name, v));
    Ok(v)
}

pub(super) fn ids(
    index: &NameIndex<'_>,
    names: &[&str],
    what: &str,
) -> Result<Vec<NodeId>, CertificateViolation> {
    names.iter().map(|s| id(index, s, what)).collect()
}

/// One node's assignment with its names resolved.
pub(super) fn resolve_node(
    index: &NameIndex<'_>,
    a: &ViewNode<'_>,
) -> Result<NodeAssignment, CertificateViolation> {
    let mut out = NodeAssignment {
        node: NodeId(0),
        units: Vec::with_capacity(a.units.len()),
        moves: Vec::with_capacity(a.moves.len()),
    };
    resolve_into(index, a.node, &a.units, &a.moves, &mut out)?;
    Ok(out)
}

/// [`resolve_node`] from the assignment's parts, into `out`'s lists (kept
/// between nodes by the streamed reader). Moves are resolved first, then
/// the node, then its units: the order of the messages on a file with
/// several unknown names.
pub(super) fn resolve_into(
    index: &NameIndex<'_>,
    node: &str,
    units: &[&str],
    moves: &[[&str; 2]],
    out: &mut NodeAssignment,
) -> Result<(), CertificateViolation> {
    out.moves.clear();
    for [u, w] in moves {
        out.moves
            .push((id(index, u, "a move")?, id(index, w, "a move")?));
    }
    out.node = id(index, node, "the lower certificate")?;
    out.units.clear();
    let mut last = None;
    for u in units {
        out.units.push(id_after(index, &mut last, u, "a unit")?);
    }
    Ok(())
}

/// The graph from its resolved edges.
pub(super) fn graph_of(
    nodes: &[&str],
    edges: Vec<(u32, u32)>,
) -> Result<DiagGraph, CertificateViolation> {
    let names = nodes.iter().map(|s| s.to_string()).collect();
    // The names were indexed, so they are distinct.
    DiagGraph::from_distinct_names(names, edges).map_err(|e| malformed(e.to_string()))
}

/// The upper pair, resolved and checked.
pub(super) fn check_pair(
    g: &DiagGraph,
    index: &NameIndex<'_>,
    kappa: usize,
    pair: &ViewPair<'_>,
) -> Result<(), CertificateViolation> {
    let f1 = ids(index, &pair.f1, "the upper pair")?;
    let f2 = ids(index, &pair.f2, "the upper pair")?;
    check_upper(g, kappa, &f1, &f2)
}

/// The local section, resolved and checked; its least `kappa_v` must be
/// kappa.
pub(super) fn check_local_section(
    g: &DiagGraph,
    index: &NameIndex<'_>,
    kappa: usize,
    local: &[ViewLocal<'_>],
) -> Result<(), CertificateViolation> {
    let mut certs = Vec::with_capacity(local.len());
    for c in local {
        let mut moves = Vec::with_capacity(c.moves.len());
        for [u, w] in &c.moves {
            moves.push((id(index, u, "a move")?, id(index, w, "a move")?));
        }
        certs.push(LocalCertificate {
            kappa: c.kappa,
            witness: ids(index, &c.witness, "a local witness")?,
            assignment: NodeAssignment {
                node: id(index, c.node, "the local certificate")?,
                units: ids(index, &c.units, "a unit")?,
                moves,
            },
        });
    }
    check_local(g, &certs)?;
    let least = certs.iter().map(|c| c.kappa).min();
    if let Some(least) = least.filter(|&l| l != kappa) {
        return Err(CertificateViolation::LocalMinimum { least, kappa });
    }
    Ok(())
}

impl<'a> View<'a> {
    /// Checks the whole view, in the file's canonical order.
    pub(super) fn verify(&self) -> Result<DiagGraph, CertificateViolation> {
        check_format(self.format)?;
        let index = name_index(&self.graph.nodes)?;
        // Two name lookups per edge, over a million edges on a large
        // window: in parallel, the first bad name in file order reported.
        let edges: Vec<(u32, u32)> = {
            use rayon::prelude::*;
            let resolved: Vec<Result<(u32, u32), CertificateViolation>> = self
                .graph
                .edges
                .par_iter()
                .with_min_len(8192)
                .map(|[u, w]| Ok((id(&index, u, "an edge")?.0, id(&index, w, "an edge")?.0)))
                .collect();
            first_ok(resolved)?
        };
        let g = graph_of(&self.graph.nodes, edges)?;
        check_pair(&g, &index, self.kappa, &self.upper)?;
        let n = g.node_count();
        check_node_count(n, self.lower.len())?;
        // Each node's names resolved, then its assignment checked.
        first_failing_node(n, |i| {
            let a = resolve_node(&index, &self.lower[i])?;
            check_node(&g, self.kappa, i, &a)
        })?;
        if let Some(local) = &self.local {
            check_local_section(&g, &index, self.kappa, local)?;
        }
        Ok(g)
    }
}

/// The values, or the first error in order. Collecting `Result`s straight
/// into a `Vec` cannot know the length and regrows the buffer (on a large
/// window, a fifth of `verify`'s time); this allocates once.
fn first_ok<T>(
    items: Vec<Result<T, CertificateViolation>>,
) -> Result<Vec<T>, CertificateViolation> {
    let mut out = Vec::with_capacity(items.len());
    for item in items {
        out.push(item?);
    }
    Ok(out)
}
