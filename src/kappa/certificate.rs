//! Two-sided certificates of kappa (docs/theory.md §7).
//!
//! *Upper half* (`kappa <= K`): two different fault sets of at most `K + 1`
//! nodes that no fault-free tester tells apart (the [`Witness`] pair).
//!
//! *Lower half* (`kappa >= K`): for every node `v` an *assignment*: every
//! node `u != v` sends one unit to a node of its closed in-neighbourhood
//! `N⁻[u] = {u} ∪ testers(u)` (by default to itself), `v` sends `2K + 2`
//! units into `N⁻[v]`, and no node receives more than two. Summing over any
//! set `S ∋ v` gives `2 |N⁻[S]| >= |S| + 2K + 1`, which is the closed form's
//! condition for `kappa >= K`. The assignment is the flow the engine builds
//! anyway; it is stored in compact form: the targets of `v`'s units, and
//! only the other nodes that moved their unit to a tester.
//!
//! [`check_lower`] and [`check_upper`] are the library's checkers; the
//! repository also ships an independent checker that shares no code with
//! this crate (`tools/check_certificate.py`).

use std::collections::HashSet;

use super::flow::assignments;
use super::witness::Witness;
use crate::graph::{DiagGraph, NodeId};

/// The assignment of one node, in compact form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NodeAssignment {
    node: NodeId,
    units: Vec<NodeId>,
    moves: Vec<(NodeId, NodeId)>,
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
    k: usize,
    nodes: Vec<NodeAssignment>,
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
    let all = assignments(g, k)?;
    let nodes = all
        .into_iter()
        .enumerate()
        .map(|(v, (units, moves))| NodeAssignment {
            node: NodeId(v as u32),
            units,
            moves,
        })
        .collect();
    Some(LowerCertificate { k, nodes })
}

/// kappa with both halves of its certificate, from one sweep of the flow
/// engine (the flows it builds to compute kappa are the assignments, read
/// before they are reset), so certifying costs far less than a second
/// kappa. Errors only on the empty graph.
pub fn kappa_with_certificate(
    g: &DiagGraph,
) -> Result<(super::Kappa, LowerCertificate), super::KappaError> {
    let (k, all) = super::kappa_and_assignments(g)?;
    let nodes = all
        .into_iter()
        .enumerate()
        .map(|(v, (units, moves))| NodeAssignment {
            node: NodeId(v as u32),
            units,
            moves,
        })
        .collect();
    let lower = LowerCertificate {
        k: k.kappa(),
        nodes,
    };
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
    /// The file is not a well-formed certificate (unknown names, a node
    /// listed twice, a wrong format).
    #[error("malformed certificate: {0}")]
    Malformed(String),
    /// The two sets of the upper half are equal.
    #[error("the upper pair's two fault sets are equal")]
    PairEqual,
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
    let name = |v: NodeId| g.name(v).to_string();
    if cert.nodes.len() != n {
        return Err(CertificateViolation::NodeMismatch {
            expected: format!("{n} nodes"),
            found: format!("{} nodes", cert.nodes.len()),
        });
    }
    let need = 2 * cert.k + 2;
    // Loads are counted only on the nodes an assignment touches, then
    // cleared, so the check stays linear in the certificate.
    let mut load = vec![0usize; n];
    let mut moved = vec![false; n];
    for (i, a) in cert.nodes.iter().enumerate() {
        let v = a.node;
        if v.index() != i {
            return Err(CertificateViolation::NodeMismatch {
                expected: format!("node `{}`", name(NodeId(i as u32))),
                found: format!(
                    "node `{}`",
                    if v.index() < n { name(v) } else { "?".into() }
                ),
            });
        }
        if a.units.len() != need {
            return Err(CertificateViolation::UnitCount {
                node: name(v),
                k: cert.k,
                expected: need,
                found: a.units.len(),
            });
        }
        let mut touched: Vec<NodeId> = Vec::with_capacity(need + 2 * a.moves.len());
        for &t in &a.units {
            if t.index() >= n || (t != v && !g.has_edge(t, v)) {
                return Err(CertificateViolation::UnitNotInNeighbourhood {
                    node: name(v),
                    target: if t.index() < n { name(t) } else { "?".into() },
                });
            }
            load[t.index()] += 1;
            touched.push(t);
        }
        for &(u, w) in &a.moves {
            if u.index() >= n || w.index() >= n || !g.has_edge(w, u) {
                return Err(CertificateViolation::MoveNotToTester {
                    node: name(v),
                    from: if u.index() < n { name(u) } else { "?".into() },
                    to: if w.index() < n { name(w) } else { "?".into() },
                });
            }
            if u == v || moved[u.index()] {
                return Err(CertificateViolation::MovedTwice {
                    node: name(v),
                    from: name(u),
                });
            }
            moved[u.index()] = true;
            load[w.index()] += 1;
            touched.push(w);
            touched.push(u);
        }
        // Every other node keeps its unit on itself unless it moved.
        let trivial = |x: NodeId| usize::from(x != v && !moved[x.index()]);
        let mut result = Ok(());
        for &x in &touched {
            let total = load[x.index()] + trivial(x);
            if total > 2 && result.is_ok() {
                result = Err(CertificateViolation::Overloaded {
                    node: name(v),
                    target: name(x),
                    load: total,
                });
            }
        }
        for &x in &touched {
            load[x.index()] = 0;
            moved[x.index()] = false;
        }
        result?;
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
    let a: HashSet<NodeId> = f1.iter().copied().collect();
    let b: HashSet<NodeId> = f2.iter().copied().collect();
    if a == b {
        return Err(CertificateViolation::PairEqual);
    }
    for (which, s) in [("f1", &a), ("f2", &b)] {
        if s.len() > k + 1 {
            return Err(CertificateViolation::PairTooLarge {
                which,
                size: s.len(),
                max: k + 1,
            });
        }
    }
    for &(u, w) in g.edges() {
        let (u, w) = (NodeId(u), NodeId(w));
        let outside = !a.contains(&u) && !b.contains(&u);
        if outside && (a.contains(&w) != b.contains(&w)) {
            return Err(CertificateViolation::PairSeparated {
                tester: g.name(u).to_string(),
                tested: g.name(w).to_string(),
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

/// The certificate file: a self-contained JSON document (names, never
/// indices) that an independent checker can verify with no other input.
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificateFile {
    /// Always `persys-plan-certificate/1`.
    pub format: String,
    /// `persys-plan/certificate/1` (the schema id, as every document has).
    #[serde(default)]
    pub schema: String,
    /// The graph certified.
    pub graph: CertificateGraph,
    /// The certified diagnosability.
    pub kappa: usize,
    /// `kappa <= K`: two fault sets no fault-free tester tells apart.
    pub upper: CertificatePair,
    /// `kappa >= K`: one assignment per node.
    pub lower: Vec<CertificateNode>,
    /// Where the graph came from (not needed to check the certificate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<CertificateSource>,
}

/// The graph of a certificate file.
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificateGraph {
    /// Node names.
    pub nodes: Vec<String>,
    /// `[tester, tested]` pairs.
    pub edges: Vec<[String; 2]>,
}

/// The upper half: the pair `F1`, `F2`.
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificatePair {
    /// `F1`.
    pub f1: Vec<String>,
    /// `F2`.
    pub f2: Vec<String>,
}

/// One node's assignment.
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificateNode {
    /// The node `v`.
    pub node: String,
    /// Targets of `v`'s `2K + 2` units.
    pub units: Vec<String>,
    /// `[u, w]`: `u` sends its unit to its tester `w`.
    pub moves: Vec<[String; 2]>,
}

/// Provenance of a certificate (informative).
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificateSource {
    /// The input's name as given.
    pub origin: String,
    /// SHA-256 of the input file.
    pub sha256: String,
    /// For a plan: the design's selected tests.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_tests: Option<Vec<String>>,
    /// The tool that wrote the file.
    pub tool: String,
}

impl CertificateFile {
    /// The file for `g` from a witness pair and a lower certificate.
    pub fn new(g: &DiagGraph, upper: &Witness, lower: &LowerCertificate) -> Self {
        let nm = |v: NodeId| g.name(v).to_string();
        let set = |s: &[NodeId]| s.iter().map(|&v| nm(v)).collect();
        CertificateFile {
            format: CERTIFICATE_FORMAT.to_string(),
            schema: "persys-plan/certificate/1".to_string(),
            graph: CertificateGraph {
                nodes: g.names().to_vec(),
                edges: g
                    .edges()
                    .iter()
                    .map(|&(u, w)| [nm(NodeId(u)), nm(NodeId(w))])
                    .collect(),
            },
            kappa: lower.k,
            upper: CertificatePair {
                f1: set(upper.f1()),
                f2: set(upper.f2()),
            },
            lower: lower
                .nodes
                .iter()
                .map(|a| CertificateNode {
                    node: nm(a.node),
                    units: set(&a.units),
                    moves: a.moves.iter().map(|&(u, w)| [nm(u), nm(w)]).collect(),
                })
                .collect(),
            source: None,
        }
    }

    /// Checks the file on its own: a well-formed graph, then both halves.
    /// Returns the certificate's graph.
    pub fn verify(&self) -> Result<DiagGraph, CertificateViolation> {
        let bad = |what: String| CertificateViolation::Malformed(what);
        if self.format != CERTIFICATE_FORMAT {
            return Err(bad(format!(
                "`format` is `{}`, not `{CERTIFICATE_FORMAT}`",
                self.format
            )));
        }
        let mut index = std::collections::HashMap::with_capacity(self.graph.nodes.len());
        for (i, name) in self.graph.nodes.iter().enumerate() {
            if index.insert(name.as_str(), i as u32).is_some() {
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
        let mut edges = Vec::with_capacity(self.graph.edges.len());
        for [u, w] in &self.graph.edges {
            edges.push((id(u, "an edge")?.0, id(w, "an edge")?.0));
        }
        let g = DiagGraph::from_edges(self.graph.nodes.clone(), edges)
            .map_err(|e| bad(e.to_string()))?;
        let ids = |names: &[String], what: &str| -> Result<Vec<NodeId>, CertificateViolation> {
            names.iter().map(|s| id(s, what)).collect()
        };
        let f1 = ids(&self.upper.f1, "the upper pair")?;
        let f2 = ids(&self.upper.f2, "the upper pair")?;
        check_upper(&g, self.kappa, &f1, &f2)?;
        let mut nodes = Vec::with_capacity(self.lower.len());
        for a in &self.lower {
            let mut moves = Vec::with_capacity(a.moves.len());
            for [u, w] in &a.moves {
                moves.push((id(u, "a move")?, id(w, "a move")?));
            }
            nodes.push(NodeAssignment {
                node: id(&a.node, "the lower certificate")?,
                units: ids(&a.units, "a unit")?,
                moves,
            });
        }
        check_lower(
            &g,
            &LowerCertificate {
                k: self.kappa,
                nodes,
            },
        )?;
        Ok(g)
    }
}
