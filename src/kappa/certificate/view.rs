//! Certificates with borrowed names, and their checking from JSON.

use super::check::{
    check_local, check_lower, check_upper, CertificateViolation, LocalCertificate,
    LowerCertificate, NodeAssignment, CERTIFICATE_FORMAT,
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

impl<'a> View<'a> {
    pub(super) fn verify(&self) -> Result<DiagGraph, CertificateViolation> {
        let bad = |what: String| CertificateViolation::Malformed(what);
        if self.format != CERTIFICATE_FORMAT {
            return Err(bad(format!(
                "`format` is `{}`, not `{CERTIFICATE_FORMAT}`",
                self.format
            )));
        }
        let mut index: rustc_hash::FxHashMap<&str, u32> = rustc_hash::FxHashMap::default();
        index.reserve(self.graph.nodes.len());
        for (i, &name) in self.graph.nodes.iter().enumerate() {
            if index.insert(name, i as u32).is_some() {
                return Err(bad(format!("node `{name}` is listed twice")));
            }
        }
        let id = |name: &str, what: &str| {
            index.get(name).map(|&i| NodeId(i)).ok_or_else(|| {
                bad(format!(
                    "{what} names `{name}`, which is not a node of the graph"
                ))
            })
        };
        // Two name lookups per edge, over a million edges on a large
        // window: in parallel, the first bad name in file order reported.
        let edges: Vec<(u32, u32)> = {
            use rayon::prelude::*;
            let resolved: Vec<Result<(u32, u32), CertificateViolation>> = self
                .graph
                .edges
                .par_iter()
                .with_min_len(8192)
                .map(|[u, w]| Ok((id(u, "an edge")?.0, id(w, "an edge")?.0)))
                .collect();
            first_ok(resolved)?
        };
        let names = self.graph.nodes.iter().map(|s| s.to_string()).collect();
        let g = DiagGraph::from_edges(names, edges).map_err(|e| bad(e.to_string()))?;
        let ids = |names: &[&str], what: &str| -> Result<Vec<NodeId>, CertificateViolation> {
            names.iter().map(|s| id(s, what)).collect()
        };
        let f1 = ids(&self.upper.f1, "the upper pair")?;
        let f2 = ids(&self.upper.f2, "the upper pair")?;
        check_upper(&g, self.kappa, &f1, &f2)?;
        // Names resolved in parallel; the first error in file order is the
        // one reported.
        let resolve = |a: &ViewNode<'_>| -> Result<NodeAssignment, CertificateViolation> {
            let mut moves = Vec::with_capacity(a.moves.len());
            for [u, w] in &a.moves {
                moves.push((id(u, "a move")?, id(w, "a move")?));
            }
            Ok(NodeAssignment {
                node: id(a.node, "the lower certificate")?,
                units: ids(&a.units, "a unit")?,
                moves,
            })
        };
        let resolved: Vec<Result<NodeAssignment, CertificateViolation>> = {
            use rayon::prelude::*;
            self.lower
                .par_iter()
                .with_min_len(1024)
                .map(resolve)
                .collect()
        };
        let nodes = first_ok(resolved)?;
        check_lower(
            &g,
            &LowerCertificate {
                k: self.kappa,
                nodes,
            },
        )?;
        if let Some(local) = &self.local {
            let mut certs = Vec::with_capacity(local.len());
            for c in local {
                let mut moves = Vec::with_capacity(c.moves.len());
                for [u, w] in &c.moves {
                    moves.push((id(u, "a move")?, id(w, "a move")?));
                }
                certs.push(LocalCertificate {
                    kappa: c.kappa,
                    witness: ids(&c.witness, "a local witness")?,
                    assignment: NodeAssignment {
                        node: id(c.node, "the local certificate")?,
                        units: ids(&c.units, "a unit")?,
                        moves,
                    },
                });
            }
            check_local(&g, &certs)?;
            let least = certs.iter().map(|c| c.kappa).min();
            if let Some(least) = least.filter(|&l| l != self.kappa) {
                return Err(CertificateViolation::LocalMinimum {
                    least,
                    kappa: self.kappa,
                });
            }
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
