//! Local diagnosability (docs/theory.md §11): for each node `v`,
//! `kappa_v = min over S containing v of (ceil(|S|/2) + |∂S|) - 1`, the
//! largest `t` such that any two fault sets of size at most `t` with a
//! common syndrome agree on `v`. kappa is the least `kappa_v`.

use rayon::prelude::*;

use super::certificate::{check_node, CertificateViolation, NodeAssignment};
use super::flow::{assignments_each, local_minimum};
use crate::graph::{DiagGraph, NodeId};

/// One node's local diagnosability with the set that limits it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocalKappa {
    /// `kappa_v`.
    pub kappa: usize,
    /// A smallest set `S` containing `v` that attains it.
    pub witness: Vec<NodeId>,
}

/// `kappa_v` for every node, in node order (one flow per node, in
/// parallel; the result does not depend on the thread count).
pub fn local_kappas(g: &DiagGraph) -> Vec<LocalKappa> {
    (0..g.node_count())
        .into_par_iter()
        .map(|i| {
            let v = NodeId(i as u32);
            let (twice, witness) = local_minimum(g, v).unwrap_or((0, vec![v]));
            // twice = min (|S| + 2|∂S|); ceil of half of it, minus one.
            LocalKappa {
                kappa: twice.div_ceil(2).saturating_sub(1),
                witness,
            }
        })
        .collect()
}

/// A node's local diagnosability with both halves of its certificate
/// (docs/theory.md §11): `witness`, a set `S` containing the node with
/// `ceil(|S|/2) + |∂S| - 1 = kappa` (so `kappa_v` is not higher), and
/// `assignment`, the flow assignment of `2 kappa + 2` units (so it is not
/// lower).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocalCertificate {
    /// `kappa_v`.
    pub kappa: usize,
    /// The set that limits it.
    pub witness: Vec<NodeId>,
    /// The assignment that proves `kappa_v >= kappa`.
    pub assignment: NodeAssignment,
}

/// Every node's local certificate, in node order: one flow per node for
/// `kappa_v`, one more for its assignment.
pub fn local_certificates(g: &DiagGraph) -> Vec<LocalCertificate> {
    let locals = local_kappas(g);
    let ks: Vec<usize> = locals.iter().map(|l| l.kappa).collect();
    let found = assignments_each(g, &ks);
    locals
        .into_iter()
        .zip(found)
        .enumerate()
        .map(|(v, (l, a))| {
            // kappa_v is attained by the witness, so an assignment for it
            // exists (max-flow/min-cut); `None` would be a flow bug, and
            // the checker then rejects the empty assignment.
            let (units, moves) = a.unwrap_or_default();
            LocalCertificate {
                kappa: l.kappa,
                witness: l.witness,
                assignment: NodeAssignment::new(NodeId(v as u32), units, moves),
            }
        })
        .collect()
}

/// `ceil(|S|/2) + |∂S| - 1` for a set `S` (sorted or not, no repeats),
/// where `∂S` are the testers of `S` outside it: the local bound `S`
/// proves for each of its nodes. `None` for an empty set.
pub fn set_bound(g: &DiagGraph, set: &[NodeId]) -> Option<usize> {
    if set.is_empty() {
        return None;
    }
    let n = g.node_count();
    let mut inside = vec![false; n];
    for v in set {
        inside[v.index()] = true;
    }
    let mut boundary = vec![false; n];
    let mut count = 0;
    for v in set {
        for &u in g.testers(*v) {
            if !inside[u as usize] && !boundary[u as usize] {
                boundary[u as usize] = true;
                count += 1;
            }
        }
    }
    Some(set.len().div_ceil(2) + count - 1)
}

/// Checks local certificates against `g`: one per node in node order, each
/// assignment valid for its own bound, each witness a set containing its
/// node whose bound is the claimed `kappa_v`.
pub fn check_local(g: &DiagGraph, certs: &[LocalCertificate]) -> Result<(), CertificateViolation> {
    let n = g.node_count();
    if certs.len() != n {
        return Err(CertificateViolation::NodeMismatch {
            expected: format!("{n} local certificates"),
            found: format!("{} local certificates", certs.len()),
        });
    }
    for (i, c) in certs.iter().enumerate() {
        check_node(g, c.kappa, i, &c.assignment)?;
        let v = NodeId(i as u32);
        let mut sorted = c.witness.clone();
        sorted.sort_unstable();
        sorted.dedup();
        let bad_witness = |why: String| CertificateViolation::LocalWitness {
            node: g.name(v).to_string(),
            why,
        };
        if sorted.len() != c.witness.len() || sorted.iter().any(|x| x.index() >= n) {
            return Err(bad_witness(
                "it lists a node twice or an unknown node".into(),
            ));
        }
        if sorted.binary_search(&v).is_err() {
            return Err(bad_witness("it does not contain the node".into()));
        }
        let bound = set_bound(g, &sorted).unwrap_or(0);
        if bound != c.kappa {
            return Err(bad_witness(format!(
                "its bound ceil(|S|/2) + |boundary| - 1 is {bound}, not the claimed kappa_v = {}",
                c.kappa
            )));
        }
    }
    Ok(())
}

/// `kappa_v` by enumerating every set containing `v` (graphs of at most 16
/// nodes): the reference for the property tests.
pub fn local_kappa_brute(g: &DiagGraph, v: NodeId) -> Option<usize> {
    let n = g.node_count();
    if n > 16 {
        return None;
    }
    let mut best = usize::MAX;
    for mask in 1u32..(1 << n) {
        if mask & (1 << v.index()) == 0 {
            continue;
        }
        let inside = |x: u32| mask & (1 << x) != 0;
        let mut boundary = 0u32;
        for &(a, b) in g.edges() {
            if inside(b) && !inside(a) {
                boundary |= 1 << a;
            }
        }
        let value = (mask.count_ones() as usize).div_ceil(2) + boundary.count_ones() as usize;
        best = best.min(value);
    }
    Some(best - 1)
}
