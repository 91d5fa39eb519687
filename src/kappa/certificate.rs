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
    Some(from_raw(k, assignments(g, k)?))
}

/// A certificate from the flow engine's assignments, in node order.
fn from_raw(k: usize, all: Vec<super::flow::RawAssignment>) -> LowerCertificate {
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
) -> Result<(super::Kappa, LowerCertificate), super::KappaError> {
    let (k, all) = super::kappa_and_assignments(g)?;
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
    if cert.nodes.len() != n {
        return Err(CertificateViolation::NodeMismatch {
            expected: format!("{n} nodes"),
            found: format!("{} nodes", cert.nodes.len()),
        });
    }
    let check = |i: usize| check_node(g, cert.k, i, &cert.nodes[i]);
    // Nodes are independent; the first violation in node order is the one
    // reported, whatever the thread count.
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

/// One node's assignment; works on the few nodes it touches (sorted small
/// lists, no per-graph arrays), so nodes can be checked in parallel.
fn check_node(
    g: &DiagGraph,
    k: usize,
    i: usize,
    a: &NodeAssignment,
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
    let need = 2 * k + 2;
    if a.units.len() != need {
        return Err(CertificateViolation::UnitCount {
            node: name(v),
            k,
            expected: need,
            found: a.units.len(),
        });
    }
    for &t in &a.units {
        if t.index() >= n || (t != v && !g.has_edge(t, v)) {
            return Err(CertificateViolation::UnitNotInNeighbourhood {
                node: name(v),
                target: name(t),
            });
        }
    }
    let mut moved: Vec<NodeId> = Vec::with_capacity(a.moves.len());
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
    let mut received: Vec<NodeId> = a.units.clone();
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
    let (mut in1, mut in2) = (vec![false; n], vec![false; n]);
    for (mark, set) in [(&mut in1, f1), (&mut in2, f2)] {
        for v in set {
            if let Some(m) = mark.get_mut(v.index()) {
                *m = true;
            }
        }
    }
    let distinct = |s: &[NodeId]| s.iter().collect::<HashSet<_>>().len();
    if in1 == in2 {
        return Err(CertificateViolation::PairEqual);
    }
    for (which, s) in [("f1", f1), ("f2", f2)] {
        let size = distinct(s);
        if size > k + 1 {
            return Err(CertificateViolation::PairTooLarge {
                which,
                size,
                max: k + 1,
            });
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
    /// Local diagnosability (`kappa --local --certificate`): for every
    /// node, in node order, its `kappa_v` with both halves.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub local: Option<Vec<CertificateLocal>>,
    /// Where the graph came from (not needed to check the certificate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<CertificateSource>,
}

/// One node's local certificate in a file: `kappa_v = kappa`, proved not
/// higher by `witness` (a set containing the node with
/// `ceil(|S|/2) + |∂S| - 1 = kappa`) and not lower by the assignment of
/// `2 kappa + 2` units, in the same compact form as `lower`.
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificateLocal {
    /// The node `v`.
    pub node: String,
    /// `kappa_v`.
    pub kappa: usize,
    /// The set `S` containing `v` that limits it.
    pub witness: Vec<String>,
    /// Targets of `v`'s `2 kappa + 2` units.
    pub units: Vec<String>,
    /// `[u, w]`: `u` sends its unit to its tester `w`.
    pub moves: Vec<[String; 2]>,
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
            local: None,
            source: None,
        }
    }

    /// The same file with the local certificates of `g` (one per node, in
    /// node order) added.
    pub fn with_local(mut self, g: &DiagGraph, local: &[LocalCertificate]) -> Self {
        let nm = |v: NodeId| g.name(v).to_string();
        self.local = Some(
            local
                .iter()
                .map(|c| CertificateLocal {
                    node: nm(c.assignment.node),
                    kappa: c.kappa,
                    witness: c.witness.iter().map(|&v| nm(v)).collect(),
                    units: c.assignment.units.iter().map(|&v| nm(v)).collect(),
                    moves: c
                        .assignment
                        .moves
                        .iter()
                        .map(|&(u, w)| [nm(u), nm(w)])
                        .collect(),
                })
                .collect(),
        );
        self
    }

    /// Checks the file on its own: a well-formed graph, then both halves.
    /// Returns the certificate's graph.
    pub fn verify(&self) -> Result<DiagGraph, CertificateViolation> {
        View::of(self).verify()
    }

    /// Reads and checks a certificate from JSON bytes. Names are borrowed
    /// from the input where possible (a large window's file holds millions
    /// of them). The outer error is a file that is not a certificate at
    /// all; the inner one, a certificate that does not hold.
    pub fn verify_json(
        bytes: &[u8],
    ) -> Result<Result<Verified, CertificateViolation>, serde_json::Error> {
        // One UTF-8 check for the whole file instead of one per name; names
        // with JSON escapes cannot be borrowed, so those files are read
        // owned.
        let verified = |view: &View<'_>| {
            view.verify().map(|graph| Verified {
                graph,
                kappa: view.kappa,
                local_nodes: view.local.as_ref().map(Vec::len),
            })
        };
        if let Ok(text) = std::str::from_utf8(bytes) {
            if let Ok(view) = serde_json::from_str::<View<'_>>(text) {
                return Ok(verified(&view));
            }
        }
        let owned: CertificateFile = serde_json::from_slice(bytes)?;
        Ok(verified(&View::of(&owned)))
    }
}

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
struct View<'a> {
    format: &'a str,
    #[serde(borrow)]
    graph: ViewGraph<'a>,
    kappa: usize,
    #[serde(borrow)]
    upper: ViewPair<'a>,
    #[serde(borrow)]
    lower: Vec<ViewNode<'a>>,
    #[serde(borrow, default)]
    local: Option<Vec<ViewLocal<'a>>>,
}

#[derive(serde::Deserialize)]
struct ViewLocal<'a> {
    node: &'a str,
    kappa: usize,
    #[serde(borrow)]
    witness: Vec<&'a str>,
    #[serde(borrow)]
    units: Vec<&'a str>,
    #[serde(borrow)]
    moves: Vec<[&'a str; 2]>,
}

#[derive(serde::Deserialize)]
struct ViewGraph<'a> {
    #[serde(borrow)]
    nodes: Vec<&'a str>,
    #[serde(borrow)]
    edges: Vec<[&'a str; 2]>,
}

#[derive(serde::Deserialize)]
struct ViewPair<'a> {
    #[serde(borrow)]
    f1: Vec<&'a str>,
    #[serde(borrow)]
    f2: Vec<&'a str>,
}

#[derive(serde::Deserialize)]
struct ViewNode<'a> {
    node: &'a str,
    #[serde(borrow)]
    units: Vec<&'a str>,
    #[serde(borrow)]
    moves: Vec<[&'a str; 2]>,
}

impl<'a> View<'a> {
    fn of(f: &'a CertificateFile) -> Self {
        let strs = |v: &'a [String]| v.iter().map(String::as_str).collect();
        let pairs =
            |v: &'a [[String; 2]]| v.iter().map(|[a, b]| [a.as_str(), b.as_str()]).collect();
        View {
            format: &f.format,
            graph: ViewGraph {
                nodes: strs(&f.graph.nodes),
                edges: pairs(&f.graph.edges),
            },
            kappa: f.kappa,
            upper: ViewPair {
                f1: strs(&f.upper.f1),
                f2: strs(&f.upper.f2),
            },
            lower: f
                .lower
                .iter()
                .map(|a| ViewNode {
                    node: &a.node,
                    units: strs(&a.units),
                    moves: pairs(&a.moves),
                })
                .collect(),
            local: f.local.as_ref().map(|l| {
                l.iter()
                    .map(|c| ViewLocal {
                        node: &c.node,
                        kappa: c.kappa,
                        witness: strs(&c.witness),
                        units: strs(&c.units),
                        moves: pairs(&c.moves),
                    })
                    .collect()
            }),
        }
    }

    fn verify(&self) -> Result<DiagGraph, CertificateViolation> {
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
    let locals = super::local::local_kappas(g);
    let ks: Vec<usize> = locals.iter().map(|l| l.kappa).collect();
    let found = super::flow::assignments_each(g, &ks);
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
