//! Verifying a certificate file, optionally against the input it claims to
//! certify.

use std::collections::BTreeSet;

use super::load::Loaded;
use crate::error::InputError;
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::certificate::CertificateFile;

/// What `verify` concluded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Both halves hold: kappa of the certificate's graph is exactly
    /// `kappa` (and, if an input was given, that graph is the input's).
    Valid {
        /// The certified kappa.
        kappa: usize,
        /// Nodes of the certified graph.
        nodes: usize,
        /// Edges of the certified graph.
        edges: usize,
        /// Nodes whose local diagnosability the file also certifies.
        local_nodes: Option<usize>,
    },
    /// The first violation found, in words.
    Invalid(String),
}

/// Reads and checks a certificate file; with `against`, also checks that
/// the certificate's graph is exactly the input's graph (same node names,
/// same edges). A file that is not a certificate at all is an input error.
pub fn verify_certificate(
    bytes: &[u8],
    origin: &str,
    against: Option<&Loaded>,
) -> Result<Verdict, InputError> {
    let checked = CertificateFile::verify_json(bytes).map_err(|e| {
        let message = format!("not a certificate file: {e}");
        // Errors found before parsing (the file is not UTF-8) carry their
        // position in the message.
        let at = if e.line() == 0 {
            InputError::whole(origin, message)
        } else {
            InputError::at(origin, e.line(), e.column(), message)
        };
        at.with_hint("write one with `persys-plan kappa SPEC --certificate FILE`")
    })?;
    let (g, kappa, local_nodes) = match checked {
        Ok(x) => (x.graph, x.kappa, x.local_nodes),
        Err(v) => return Ok(Verdict::Invalid(v.to_string())),
    };
    if let Some(input) = against {
        if let Some(diff) = graph_difference(&g, input.graph(), input.source().origin()) {
            return Ok(Verdict::Invalid(diff));
        }
    }
    Ok(Verdict::Valid {
        kappa,
        nodes: g.node_count(),
        edges: g.edge_count(),
        local_nodes,
    })
}

fn edge_names(g: &DiagGraph) -> BTreeSet<(&str, &str)> {
    g.edges()
        .iter()
        .map(|&(u, w)| (g.name(NodeId(u)), g.name(NodeId(w))))
        .collect()
}

/// The first difference between the certified graph and the input's, in
/// words; `None` when they are the same graph.
fn graph_difference(cert: &DiagGraph, input: &DiagGraph, origin: &str) -> Option<String> {
    let a: BTreeSet<&str> = cert.names().iter().map(String::as_str).collect();
    let b: BTreeSet<&str> = input.names().iter().map(String::as_str).collect();
    if let Some(x) = b.difference(&a).next() {
        return Some(format!(
            "node `{x}` of {origin} is missing from the certificate's graph"
        ));
    }
    if let Some(x) = a.difference(&b).next() {
        return Some(format!(
            "the certificate's graph has node `{x}`, which {origin} does not"
        ));
    }
    let (ea, eb) = (edge_names(cert), edge_names(input));
    if let Some((u, w)) = eb.difference(&ea).next() {
        return Some(format!(
            "edge `{u} -> {w}` of {origin} is missing from the certificate's graph"
        ));
    }
    if let Some((u, w)) = ea.difference(&eb).next() {
        return Some(format!(
            "the certificate's graph has edge `{u} -> {w}`, which {origin} does not"
        ));
    }
    None
}
