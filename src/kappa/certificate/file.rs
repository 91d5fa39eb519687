//! The certificate file: names, never indices, so that a checker needs no
//! other input.

use super::check::CertificateViolation;
use super::check::{LocalCertificate, LowerCertificate, CERTIFICATE_FORMAT};
use super::view::{Verified, View, ViewGraph, ViewLocal, ViewNode, ViewPair};
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::witness::Witness;

/// A node's name in a certificate file. Shared: a file names each node
/// dozens of times (its edges, every assignment that reaches it); with a
/// string per mention, writing the local certificate of a
/// 100,000-execution window took 1.5x the wall and the peak memory
/// (docs/performance.md).
pub type NodeName = std::sync::Arc<str>;

/// Every node's name of `g`, shared, by node index.
pub(super) fn shared_names(g: &DiagGraph) -> Vec<NodeName> {
    g.node_ids().map(|v| NodeName::from(g.name(v))).collect()
}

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
    pub node: NodeName,
    /// `kappa_v`.
    pub kappa: usize,
    /// The set `S` containing `v` that limits it.
    pub witness: Vec<NodeName>,
    /// Targets of `v`'s `2 kappa + 2` units.
    pub units: Vec<NodeName>,
    /// `[u, w]`: `u` sends its unit to its tester `w`.
    pub moves: Vec<[NodeName; 2]>,
}

/// The graph of a certificate file.
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificateGraph {
    /// Node names.
    pub nodes: Vec<NodeName>,
    /// `[tester, tested]` pairs.
    pub edges: Vec<[NodeName; 2]>,
}

/// The upper half: the pair `F1`, `F2`.
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificatePair {
    /// `F1`.
    pub f1: Vec<NodeName>,
    /// `F2`.
    pub f2: Vec<NodeName>,
}

/// One node's assignment.
#[derive(
    Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct CertificateNode {
    /// The node `v`.
    pub node: NodeName,
    /// Targets of `v`'s `2K + 2` units.
    pub units: Vec<NodeName>,
    /// `[u, w]`: `u` sends its unit to its tester `w`.
    pub moves: Vec<[NodeName; 2]>,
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
        let names = shared_names(g);
        let nm = |v: NodeId| names[v.index()].clone();
        let set = |s: &[NodeId]| s.iter().map(|&v| nm(v)).collect();
        CertificateFile {
            format: CERTIFICATE_FORMAT.to_string(),
            schema: "persys-plan/certificate/1".to_string(),
            graph: CertificateGraph {
                edges: g
                    .edges()
                    .iter()
                    .map(|&(u, w)| [nm(NodeId(u)), nm(NodeId(w))])
                    .collect(),
                nodes: names.clone(),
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
        // The graph's names as this file already holds them, when it is
        // `g`'s: no second copy.
        let names = if self.graph.nodes.len() == g.node_count()
            && g.node_ids()
                .all(|v| *self.graph.nodes[v.index()] == *g.name(v))
        {
            self.graph.nodes.clone()
        } else {
            shared_names(g)
        };
        let nm = |v: NodeId| names[v.index()].clone();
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
        view_of(self).verify()
    }

    /// Reads and checks a certificate from JSON bytes. Names are borrowed
    /// from the input where possible (a large window's file holds millions
    /// of them), and the file is checked while it is parsed, on a second
    /// thread (the same checks as [`CertificateFile::verify`]). The outer
    /// error is a file that is not a certificate at all; the inner one, a
    /// certificate that does not hold.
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
        // A JSON text is UTF-8 throughout (RFC 8259); the parser checks
        // only the strings it keeps, so a bad byte inside an ignored field
        // would otherwise pass.
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let before = &bytes[..e.valid_up_to()];
            let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
            let column = before.len()
                - before
                    .iter()
                    .rposition(|&b| b == b'\n')
                    .map_or(0, |p| p + 1)
                + 1;
            <serde_json::Error as serde::de::Error>::custom(format!(
                "the file is not UTF-8: an invalid byte at line {line}, column {column}"
            ))
        })?;
        if let Ok(checked) = super::stream::verify_str(text) {
            return Ok(checked);
        }
        let owned: CertificateFile = serde_json::from_str(text)?;
        Ok(verified(&view_of(&owned)))
    }
}

/// The owned file as a view, for the one checker of both.
fn view_of<'a>(f: &'a CertificateFile) -> View<'a> {
    let strs = |v: &'a [NodeName]| v.iter().map(|s| &**s).collect();
    let pairs = |v: &'a [[NodeName; 2]]| v.iter().map(|[a, b]| [&**a, &**b]).collect();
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
