//! Diagnosability kappa: exact engines, a reference, bounds, certificates.
//!
//! * [`kappa`] — the default exact engine (local augmenting flows,
//!   docs/theory.md §3), with a [`Witness`] certificate.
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
//! assert_eq!(r.kappa(), 1);
//! let w = r.witness();
//! assert!(w.verify(&g));          // the pair really shares a syndrome
//! assert_eq!(w.f1().len(), 2);    // and has kappa + 1 nodes
//! ```

pub mod bounds;
pub mod brute;
pub mod certificate;
pub mod flow;
pub mod hakimi;
pub mod local;
pub mod witness;

use serde::Serialize;

use crate::graph::{DiagGraph, NodeId};
pub use bounds::{bounds, KappaBounds};
pub use flow::{
    kappa_after_losses, violated_after_losses, violated_sets, violated_sets_after_losses,
    violated_sets_among,
};
pub use hakimi::{kappa_hakimi, HakimiError};
pub use witness::Witness;

/// Which engine computed a result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default, schemars::JsonSchema)]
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

/// The exact diagnosability of a graph with its evidence, from the flow
/// engine: the value, the certified interval around it, and the witness
/// pair that shows it cannot be higher.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Kappa {
    kappa: usize,
    bounds: KappaBounds,
    witness: Witness,
}

impl Kappa {
    /// The exact diagnosability.
    pub fn kappa(&self) -> usize {
        self.kappa
    }
    /// The cheap certified interval `[lower, upper]` (it contains kappa).
    pub fn bounds(&self) -> KappaBounds {
        self.bounds
    }
    /// Two fault sets of size at most kappa + 1 with a common syndrome.
    pub fn witness(&self) -> &Witness {
        &self.witness
    }
    /// The nodes whose local structure limits kappa: the witness set `S`.
    pub fn limiting_nodes(&self) -> &[NodeId] {
        self.witness.set()
    }
}

/// What one engine established about kappa. Each variant holds exactly the
/// evidence its engine produces.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum KappaAnswer {
    /// The flow engine: exact, with a witness pair.
    Flow(Kappa),
    /// The Hakimi–Amin reference: exact, no witness.
    Hakimi {
        /// The exact diagnosability.
        kappa: usize,
        /// The cheap certified interval.
        bounds: KappaBounds,
    },
    /// Only the cheap certified interval (exact when its ends meet).
    Bounds(KappaBounds),
}

impl KappaAnswer {
    /// The engine that produced the answer.
    pub fn method(&self) -> Method {
        match self {
            KappaAnswer::Flow(_) => Method::Flow,
            KappaAnswer::Hakimi { .. } => Method::Hakimi,
            KappaAnswer::Bounds(_) => Method::Bounds,
        }
    }
    /// The exact value, when the engine determined it.
    pub fn exact(&self) -> Option<usize> {
        match self {
            KappaAnswer::Flow(k) => Some(k.kappa),
            KappaAnswer::Hakimi { kappa, .. } => Some(*kappa),
            KappaAnswer::Bounds(b) => (b.lower == b.upper).then_some(b.lower),
        }
    }
    /// The certified interval.
    pub fn bounds(&self) -> KappaBounds {
        match self {
            KappaAnswer::Flow(k) => k.bounds,
            KappaAnswer::Hakimi { bounds, .. } | KappaAnswer::Bounds(bounds) => *bounds,
        }
    }
    /// The witness pair, when the engine produced one.
    pub fn witness(&self) -> Option<&Witness> {
        match self {
            KappaAnswer::Flow(k) => Some(&k.witness),
            _ => None,
        }
    }
}

/// Exact kappa with a certificate, by the flow engine. Parallel over nodes
/// (rayon); the result does not depend on the thread count.
///
/// Time: see [`flow`]; in practice linear in `n` times a small local factor.
/// Space: `O(n + |E|)` per thread.
pub fn kappa(g: &DiagGraph) -> Result<Kappa, KappaError> {
    if g.node_count() == 0 {
        return Err(KappaError::Empty);
    }
    let b = bounds(g);
    let sweep = flow::sweep(g, b.upper);
    Ok(with_witness(g, b, sweep.kappa, sweep.limiting))
}

/// kappa from its value and limiting node, with the witness pair.
fn with_witness(g: &DiagGraph, b: KappaBounds, kappa: usize, limiting: Option<u32>) -> Kappa {
    let set = match (limiting, bounds::upper_bound(g)) {
        (Some(v), _) => flow::min_set(g, v).0,
        // kappa is the upper bound: a node of least in-degree, S = {v},
        // or S = V when floor((n-1)/2) is the smaller.
        (None, (_, Some(v))) => vec![v],
        (None, (_, None)) => g.node_ids().collect(),
    };
    Kappa {
        kappa,
        bounds: b,
        witness: Witness::from_set(g, &set),
    }
}

/// kappa with every node's assignment (the lower half of its certificate),
/// from one sweep: see [`certificate::kappa_with_certificate`].
pub(crate) fn kappa_and_assignments(
    g: &DiagGraph,
) -> Result<(Kappa, Vec<flow::RawAssignment>), KappaError> {
    if g.node_count() == 0 {
        return Err(KappaError::Empty);
    }
    let b = bounds(g);
    let (k, all) = flow::sweep_with_assignments(g, b.upper);
    let limiting = if k < b.upper {
        flow::limiting_node(g, k)
    } else {
        None
    };
    Ok((with_witness(g, b, k, limiting), all))
}

/// kappa by the chosen method.
pub fn kappa_with(g: &DiagGraph, method: Method) -> Result<KappaAnswer, KappaError> {
    if g.node_count() == 0 {
        return Err(KappaError::Empty);
    }
    match method {
        Method::Flow => kappa(g).map(KappaAnswer::Flow),
        Method::Hakimi => Ok(KappaAnswer::Hakimi {
            kappa: kappa_hakimi(g)?,
            bounds: bounds(g),
        }),
        Method::Bounds => Ok(KappaAnswer::Bounds(bounds(g))),
    }
}

/// Whether `n` nodes are enough for `t`-diagnosability (`n >= 2t + 1`),
/// written so that no `t` overflows.
pub fn enough_nodes(n: usize, t: usize) -> bool {
    n > 0 && t <= (n - 1) / 2
}

/// Whether `g` is `t`-diagnosable, by the flow engine with the search
/// limited to `t` (cheaper than computing kappa when `t` is small).
pub fn is_diagnosable(g: &DiagGraph, t: usize) -> bool {
    enough_nodes(g.node_count(), t) && violated_sets(g, t, 1).is_empty()
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
