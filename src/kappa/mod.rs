//! Diagnosability kappa: exact engines, a reference, bounds, certificates.
//!
//! * [`kappa`] — the default exact engine (local augmenting flows,
//!   THEORY.md section 3), with a [`Witness`] certificate.
//! * [`hakimi::kappa_hakimi`] — the Hakimi–Amin conditions checked
//!   directly; exponential, the independent reference.
//! * [`brute::kappa_brute`] — the definition, for tiny graphs in tests.
//! * [`bounds::bounds`] — a cheap certified interval.
//!
//! ```
//! use persys_plan::graph::DiagGraph;
//! use persys_plan::kappa::kappa;
//! // A directed ring on 5 nodes: every node has one tester.
//! let names = (0..5).map(|i| format!("p{i}")).collect();
//! let g = DiagGraph::from_edges(names, (0..5u32).map(|i| (i, (i + 1) % 5))).unwrap();
//! let r = kappa(&g).unwrap();
//! assert_eq!(r.kappa, Some(1));
//! let w = r.witness.as_ref().unwrap();
//! assert!(w.verify(&g));          // the pair really shares a syndrome
//! assert_eq!(w.f1.len(), 2);      // and has kappa + 1 nodes
//! ```

pub mod bounds;
pub mod brute;
pub mod flow;
pub mod hakimi;
pub mod witness;

use serde::Serialize;

use crate::graph::{DiagGraph, NodeId};
pub use bounds::{bounds, KappaBounds};
pub use flow::violated_sets;
pub use hakimi::{kappa_hakimi, HakimiError};
pub use witness::Witness;

/// Which engine computed a result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Local augmenting flows (exact, polynomial; default).
    #[default]
    Flow,
    /// Hakimi–Amin conditions (exact, exponential reference).
    Hakimi,
    /// Certified interval only.
    Bounds,
}

impl Method {
    /// The CLI spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Flow => "flow",
            Method::Hakimi => "hakimi",
            Method::Bounds => "bounds",
        }
    }
}

/// Why kappa could not be computed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum KappaError {
    /// kappa is undefined without nodes.
    #[error("the graph has no nodes, so there is nothing to diagnose")]
    Empty,
    /// The reference refused the graph's size.
    #[error(transparent)]
    Hakimi(#[from] HakimiError),
}

/// The diagnosability of a graph with its evidence.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KappaResult {
    /// The exact diagnosability, or `None` when only bounds were computed
    /// and they differ.
    pub kappa: Option<usize>,
    /// The engine used.
    pub method: Method,
    /// Certified upper bound `min(δ⁻, floor((n-1)/2))`.
    pub upper_bound: usize,
    /// Certified lower bound ([`bounds`]).
    pub lower_bound: usize,
    /// Two fault sets of size at most kappa + 1 with a common syndrome
    /// (flow engine only).
    pub witness: Option<Witness>,
}

impl KappaResult {
    /// The nodes whose local structure limits kappa: the witness set `S`.
    pub fn limiting_nodes(&self) -> &[NodeId] {
        self.witness.as_ref().map_or(&[], |w| &w.set)
    }
}

/// Exact kappa with a certificate, by the flow engine. Parallel over nodes
/// (rayon); the result does not depend on the thread count.
///
/// Time: see [`flow`]; in practice linear in `n` times a small local factor.
/// Space: `O(n + |E|)` per thread.
pub fn kappa(g: &DiagGraph) -> Result<KappaResult, KappaError> {
    if g.node_count() == 0 {
        return Err(KappaError::Empty);
    }
    let b = bounds(g);
    let sweep = flow::sweep(g, b.upper);
    let set = match (sweep.limiting, bounds::upper_bound(g)) {
        (Some(v), _) => flow::min_set(g, v).0,
        // kappa is the upper bound: a node of least in-degree, S = {v},
        // or S = V when floor((n-1)/2) is the smaller.
        (None, (_, Some(v))) => vec![v],
        (None, (_, None)) => (0..g.node_count() as u32).map(NodeId).collect(),
    };
    let witness = Witness::from_set(g, &set);
    Ok(KappaResult {
        kappa: Some(sweep.kappa),
        method: Method::Flow,
        upper_bound: b.upper,
        lower_bound: b.lower,
        witness: Some(witness),
    })
}

/// kappa by the chosen method.
pub fn kappa_with(g: &DiagGraph, method: Method) -> Result<KappaResult, KappaError> {
    if g.node_count() == 0 {
        return Err(KappaError::Empty);
    }
    match method {
        Method::Flow => kappa(g),
        Method::Hakimi => {
            let b = bounds(g);
            let k = kappa_hakimi(g)?;
            Ok(KappaResult {
                kappa: Some(k),
                method,
                upper_bound: b.upper,
                lower_bound: b.lower,
                witness: None,
            })
        }
        Method::Bounds => {
            let b = bounds(g);
            Ok(KappaResult {
                kappa: (b.lower == b.upper).then_some(b.lower),
                method,
                upper_bound: b.upper,
                lower_bound: b.lower,
                witness: None,
            })
        }
    }
}

/// Whether `g` is `t`-diagnosable, by the flow engine with the search
/// limited to `t` (cheaper than computing kappa when `t` is small).
pub fn is_diagnosable(g: &DiagGraph, t: usize) -> bool {
    g.node_count() > 2 * t && violated_sets(g, t, 1).is_empty()
}
