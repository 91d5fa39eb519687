//! The library's checkers of both halves, and the certificates they check.

use crate::graph::{DiagGraph, NodeId};
use crate::kappa::flow::assignments;
use crate::kappa::witness::Witness;

/// The assignment of one node, in compact form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NodeAssignment {
    pub(super) node: NodeId,
    pub(super) units: Vec<NodeId>,
    pub(super) moves: Vec<(NodeId, NodeId)>,
}

impl NodeAssignment {
    /// Builds an assignment (for checking hand-made or read certificates).
    pub fn new(node: NodeId, units: Vec<NodeId>, moves: Vec<(NodeId, NodeId)>) -> Self {
        NodeAssignment { node, units, moves }
    }
    /// The node `v` this assignment is for.
    pub fn node(&self) -> NodeId {
        self.node
    }
    /// Where `v`'s `2K + 2` units go (`v` or its testers).
    pub fn units(&self) -> &[NodeId] {
        &self.units
    }
    /// `(u, w)`: node `u` sends its unit to its tester `w`.
    pub fn moves(&self) -> &[(NodeId, NodeId)] {
        &self.moves
    }
}

/// A certificate that `kappa >= k`: one assignment per node, in node order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LowerCertificate {
    pub(super) k: usize,
    pub(super) nodes: Vec<NodeAssignment>,
}

impl LowerCertificate {
    /// Builds a certificate from parts (for checking read certificates).
    pub fn new(k: usize, nodes: Vec<NodeAssignment>) -> Self {
        LowerCertificate { k, nodes }
    }
    /// The claimed lower bound.
    pub fn k(&self) -> usize {
        self.k
    }
    /// One assignment per node.
    pub fn nodes(&self) -> &[NodeAssignment] {
        &self.nodes
    }
    /// Moves in all (the certificate's size beyond the units).
    pub fn move_count(&self) -> usize {
        self.nodes.iter().map(|a| a.moves.len()).sum()
    }
}

/// Builds the certificate that `kappa(g) >= k` from the flow engine, or
/// `None` when `kappa(g) < k` (no certificate exists).
pub fn lower_certificate(g: &DiagGraph, k: usize) -> Option<LowerCertificate> {
    Some(from_raw(k, assignments(g, k)?))
}

/// A certificate from the flow engine's assignments, in node order.
fn from_raw(k: usize, all: Vec<crate::kappa::flow::RawAssignment>) -> LowerCertificate {
    let nodes = all
        .into_iter()
        .enumerate()
        .map(|(v, (units, moves))| NodeAssignment {
            node: NodeId(v as u32),
            units,
            moves,
        })
        .collect();
    LowerCertificate { k, nodes }
}

/// kappa with both halves of its certificate, from one sweep of the flow
/// engine (the flows it builds to compute kappa are the assignments, read
/// before they are reset), so certifying costs far less than a second
/// kappa. Errors only on the empty graph.
pub fn kappa_with_certificate(
    g: &DiagGraph,
) -> Result<(crate::kappa::Kappa, LowerCertificate), crate::kappa::KappaError> {
    let (k, all) = crate::kappa::kappa_and_assignments(g)?;
    let lower = from_raw(k.kappa(), all);
    Ok((k, lower))
}

/// Why a certificate does not certify what it claims, in words.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CertificateViolation {
    /// The number of assignments differs from the number of nodes, or they
    /// are not one per node in order.
    #[error("the lower certificate has an assignment for {found} where {expected} was expected")]
    NodeMismatch {
        /// What was expected (a node name, or a count).
        expected: String,
        /// What was found.
        found: String,
    },
    /// A node sends the wrong number of units.
    #[error("node `{node}` sends {found} units; a certificate for kappa >= {k} needs {expected}")]
    UnitCount {
        /// The node.
        node: String,
        /// The claimed bound.
        k: usize,
        /// `2k + 2`.
        expected: usize,
        /// Units listed.
        found: usize,
    },
    /// A unit of `v` lands outside `N⁻[v]`.
    #[error("node `{node}` sends a unit to `{target}`, which neither is `{node}` nor tests it")]
    UnitNotInNeighbourhood {
        /// The node `v`.
        node: String,
        /// The unit's target.
        target: String,
    },
    /// A move `u -> w` where `w` does not test `u`.
    #[error("in the assignment of `{node}`, `{from}` moves its unit to `{to}`, which does not test `{from}`")]
    MoveNotToTester {
        /// The assignment's node.
        node: String,
        /// The moving node.
        from: String,
        /// Its claimed tester.
        to: String,
    },
    /// A node moves twice, or `v` itself appears as a moving node.
    #[error("in the assignment of `{node}`, `{from}` moves more than one unit")]
    MovedTwice {
        /// The assignment's node.
        node: String,
        /// The node listed twice (or `v` itself).
        from: String,
    },
    /// A node receives more than two units.
    #[error(
        "in the assignment of `{node}`, `{target}` receives {load} units; at most 2 are allowed"
    )]
    Overloaded {
        /// The assignment's node.
        node: String,
        /// The overloaded node.
        target: String,
        /// Units it receives.
        load: usize,
    },
    /// A local certificate's witness set does not prove its claim.
    #[error("the local certificate of `{node}` has a bad witness set: {why}")]
    LocalWitness {
        /// The node.
        node: String,
        /// What is wrong.
        why: String,
    },
    /// The local figures disagree with the global kappa (kappa is the least
    /// local kappa).
    #[error("the least local kappa is {least}, but the certificate claims kappa = {kappa}")]
    LocalMinimum {
        /// The least `kappa_v` listed.
        least: usize,
        /// The claimed kappa.
        kappa: usize,
    },
    /// The file is not a well-formed certificate (unknown names, a node
    /// listed twice, a wrong format).
    #[error("malformed certificate: {0}")]
    Malformed(String),
    /// The claimed kappa cannot hold for the certificate's graph, whatever
    /// the rest of the file says: a K-diagnosable graph has at least
    /// `2K + 1` nodes and every node at least `K` testers (each node's
    /// `2K + 2` units fit in its closed in-neighbourhood at two per node).
    #[error("kappa = {kappa} cannot hold for this graph: {why}")]
    KappaImpossible {
        /// The claimed kappa.
        kappa: usize,
        /// Which necessary condition fails, with the numbers.
        why: String,
    },
    /// The two sets of the upper half are equal.
    #[error("the upper pair's two fault sets are equal")]
    PairEqual,
    /// A set of the upper half lists a node more than once (a set is
    /// written with each node once).
    #[error("the upper pair's set {which} lists `{node}` more than once")]
    PairRepeated {
        /// `f1` or `f2`.
        which: &'static str,
        /// The repeated node.
        node: String,
    },
    /// A set of the upper half is larger than `K + 1`.
    #[error(
        "the upper pair's set {which} has {size} nodes; at most kappa + 1 = {max} are allowed"
    )]
    PairTooLarge {
        /// `f1` or `f2`.
        which: &'static str,
        /// Its size.
        size: usize,
        /// `K + 1`.
        max: usize,
    },
    /// A fault-free tester separates the upper pair.
    #[error("the upper pair is told apart: `{tester}` (in neither set) tests `{tested}` (in exactly one)")]
    PairSeparated {
        /// The tester.
        tester: String,
        /// The tested node.
        tested: String,
    },
}

/// Checks a lower certificate against `g`: one assignment per node, each
/// unit of `v` in `N⁻[v]`, exactly `2k + 2` units, each move to a tester,
/// no node moving twice, no load above 2. Linear in the certificate.
pub fn check_lower(g: &DiagGraph, cert: &LowerCertificate) -> Result<(), CertificateViolation> {
    let n = g.node_count();
    check_kappa_possible(g, cert.k)?;
    check_node_count(n, cert.nodes.len())?;
    first_failing_node(n, |i| check_node(g, cert.k, i, &cert.nodes[i]))
}

/// `2k + 2`, the units a node sends in a certificate for `kappa >= k`;
/// `None` when that does not fit in a `usize` (no file can list them).
pub(super) fn units_needed(k: usize) -> Option<usize> {
    k.checked_mul(2)?.checked_add(2)
}

/// The conditions every `k`-diagnosable graph meets, checked before the
/// rest of a certificate so that no arithmetic on `k` can wrap: at least
/// `2k + 1` nodes, and at least `k` testers of every node (a node's
/// `2k + 2` units land in its closed in-neighbourhood, at most two per
/// node). Both follow from the lower half, so they reject only files the
/// full check rejects too; they also keep its messages about the numbers.
pub fn check_kappa_possible(g: &DiagGraph, k: usize) -> Result<(), CertificateViolation> {
    let n = g.node_count();
    let impossible = |why: String| CertificateViolation::KappaImpossible { kappa: k, why };
    // 2k + 1 <= n, written so that it cannot overflow.
    if n == 0 || k > (n - 1) / 2 {
        return Err(impossible(format!(
            "a graph that identifies any {k} faults needs at least 2 kappa + 1 nodes, and this one has {n}"
        )));
    }
    if let Some(v) = g.node_ids().find(|&v| g.testers(v).len() < k) {
        return Err(impossible(format!(
            "node `{}` has {} testers; a graph that identifies any {k} faults gives every node at least kappa testers",
            g.name(v),
            g.testers(v).len()
        )));
    }
    Ok(())
}

/// Runs `check` on nodes `0..n`. Nodes are independent, so large graphs
/// are checked in parallel; the first violation in node order is the one
/// reported, whatever the thread count.
pub(super) fn first_failing_node(
    n: usize,
    check: impl Fn(usize) -> Result<(), CertificateViolation> + Sync + Send,
) -> Result<(), CertificateViolation> {
    if n < 4096 {
        (0..n).try_for_each(check)
    } else {
        use rayon::prelude::*;
        (0..n)
            .into_par_iter()
            .with_min_len(512)
            .map(check)
            .find_first(Result::is_err)
            .unwrap_or(Ok(()))
    }
}

/// One assignment per node of a graph of `n`: checked before any
/// assignment, as it explains any assignment out of place.
pub(super) fn check_node_count(n: usize, found: usize) -> Result<(), CertificateViolation> {
    if found == n {
        Ok(())
    } else {
        Err(CertificateViolation::NodeMismatch {
            expected: format!("{n} nodes"),
            found: format!("{found} nodes"),
        })
    }
}

/// One node's assignment; works on the few nodes it touches (sorted small
/// lists, no per-graph arrays), so nodes can be checked in parallel.
pub(super) fn check_node(
    g: &DiagGraph,
    k: usize,
    i: usize,
    a: &NodeAssignment,
) -> Result<(), CertificateViolation> {
    check_node_in(g, k, i, a, &mut NodeScratch::default())
}

/// The lists [`check_node`] sorts, kept between nodes: on a large window
/// the allocations would otherwise cost as much as the check.
#[derive(Default)]
pub(super) struct NodeScratch {
    moved: Vec<NodeId>,
    received: Vec<NodeId>,
}

/// [`check_node`] with its lists in `scratch`.
pub(super) fn check_node_in(
    g: &DiagGraph,
    k: usize,
    i: usize,
    a: &NodeAssignment,
    scratch: &mut NodeScratch,
) -> Result<(), CertificateViolation> {
    let n = g.node_count();
    let name = |v: NodeId| {
        if v.index() < n {
            g.name(v).to_string()
        } else {
            "?".into()
        }
    };
    let v = a.node;
    if v.index() != i {
        return Err(CertificateViolation::NodeMismatch {
            expected: format!("node `{}`", name(NodeId(i as u32))),
            found: format!("node `{}`", name(v)),
        });
    }
    let Some(need) = units_needed(k) else {
        return Err(CertificateViolation::KappaImpossible {
            kappa: k,
            why: format!(
                "node `{}` would need 2 kappa + 2 units, more than any list holds",
                name(v)
            ),
        });
    };
    if a.units.len() != need {
        return Err(CertificateViolation::UnitCount {
            node: name(v),
            k,
            expected: need,
            found: a.units.len(),
        });
    }
    for (j, &t) in a.units.iter().enumerate() {
        // Units come in pairs: a repeat was checked a step ago.
        if j > 0 && a.units[j - 1] == t {
            continue;
        }
        if t.index() >= n || (t != v && !g.has_edge(t, v)) {
            return Err(CertificateViolation::UnitNotInNeighbourhood {
                node: name(v),
                target: name(t),
            });
        }
    }
    let moved = &mut scratch.moved;
    moved.clear();
    for &(u, w) in &a.moves {
        if u.index() >= n || w.index() >= n || !g.has_edge(w, u) {
            return Err(CertificateViolation::MoveNotToTester {
                node: name(v),
                from: name(u),
                to: name(w),
            });
        }
        if u == v {
            return Err(CertificateViolation::MovedTwice {
                node: name(v),
                from: name(u),
            });
        }
        moved.push(u);
    }
    moved.sort_unstable();
    if let Some(w) = moved.windows(2).find(|w| w[0] == w[1]) {
        return Err(CertificateViolation::MovedTwice {
            node: name(v),
            from: name(w[0]),
        });
    }
    // Loads on every node that receives something: its units and moves in,
    // plus its own unit unless it is v or moved it away. Nodes receiving
    // nothing keep at most their own unit.
    let received = &mut scratch.received;
    received.clear();
    received.extend_from_slice(&a.units);
    received.extend(a.moves.iter().map(|&(_, w)| w));
    received.sort_unstable();
    let mut j = 0;
    while j < received.len() {
        let x = received[j];
        let mut count = 0;
        while j < received.len() && received[j] == x {
            count += 1;
            j += 1;
        }
        let own = usize::from(x != v && moved.binary_search(&x).is_err());
        if count + own > 2 {
            return Err(CertificateViolation::Overloaded {
                node: name(v),
                target: name(x),
                load: count + own,
            });
        }
    }
    Ok(())
}

/// Checks the upper half: `f1 != f2`, each of at most `k + 1` nodes, and
/// no edge from outside `f1 ∪ f2` into their symmetric difference.
pub fn check_upper(
    g: &DiagGraph,
    k: usize,
    f1: &[NodeId],
    f2: &[NodeId],
) -> Result<(), CertificateViolation> {
    let n = g.node_count();
    check_kappa_possible(g, k)?;
    let (mut in1, mut in2) = (vec![false; n], vec![false; n]);
    for ((mark, set), which) in [(&mut in1, f1), (&mut in2, f2)]
        .into_iter()
        .zip(["f1", "f2"])
    {
        for v in set {
            match mark.get_mut(v.index()) {
                Some(m) if *m => {
                    return Err(CertificateViolation::PairRepeated {
                        which,
                        node: g.name(*v).to_string(),
                    })
                }
                Some(m) => *m = true,
                None => {
                    return Err(CertificateViolation::Malformed(format!(
                        "the upper pair names node id {}, and the graph has {n} nodes",
                        v.index()
                    )))
                }
            }
        }
    }
    if in1 == in2 {
        return Err(CertificateViolation::PairEqual);
    }
    // k < n here (checked above), so k + 1 does not overflow.
    let max = k + 1;
    for (which, s) in [("f1", f1), ("f2", f2)] {
        let size = s.len();
        if size > max {
            return Err(CertificateViolation::PairTooLarge { which, size, max });
        }
    }
    for &(u, w) in g.edges() {
        let (u, w) = (u as usize, w as usize);
        let outside = !in1[u] && !in2[u];
        if outside && in1[w] != in2[w] {
            return Err(CertificateViolation::PairSeparated {
                tester: g.name(NodeId(u as u32)).to_string(),
                tested: g.name(NodeId(w as u32)).to_string(),
            });
        }
    }
    Ok(())
}

/// Checks both halves of a certificate that `kappa(g) = k`.
pub fn check_both(
    g: &DiagGraph,
    upper: &Witness,
    lower: &LowerCertificate,
) -> Result<(), CertificateViolation> {
    check_upper(g, lower.k, upper.f1(), upper.f2())?;
    check_lower(g, lower)
}

/// The certificate file's `format` value.
pub const CERTIFICATE_FORMAT: &str = "persys-plan-certificate/1";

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
    let locals = crate::kappa::local::local_kappas(g);
    let ks: Vec<usize> = locals.iter().map(|l| l.kappa).collect();
    let found = crate::kappa::flow::assignments_each(g, &ks);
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
                witness: l.witness.into_vec(),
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
    // Sorted lists of the nodes the set touches, no per-graph arrays: a
    // local certificate holds one set per node, so arrays the size of the
    // graph would make checking every node quadratic.
    let mut inside: Vec<NodeId> = set.to_vec();
    inside.sort_unstable();
    let mut boundary: Vec<u32> = set
        .iter()
        .flat_map(|&v| g.testers(v).iter().copied())
        .filter(|&u| inside.binary_search(&NodeId(u)).is_err())
        .collect();
    boundary.sort_unstable();
    boundary.dedup();
    Some(set.len().div_ceil(2) + boundary.len() - 1)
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
    let mut scratch = NodeScratch::default();
    for (i, c) in certs.iter().enumerate() {
        check_node_in(g, c.kappa, i, &c.assignment, &mut scratch)?;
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
