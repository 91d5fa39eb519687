//! Certificates of kappa over every window a running monitor evaluates
//! (docs/theory.md §13): `persys-plan-certificate/2`.
//!
//! One file holds every window's graph with its lower certificate for the
//! same `K` (so the least kappa over the windows is at least `K`), and the
//! pair of one window that no test of that window tells apart (so it is at
//! most `K`). Against a spec, `verify` also checks that the windows listed
//! are exactly the spec's: a window left out would otherwise go unchecked.

use super::check::{
    check_kappa_possible, check_node, check_node_count, first_failing_node, CertificateViolation,
    LowerCertificate,
};
use super::file::{shared_names, CertificateGraph, CertificateNode, CertificateSource, NodeName};
use super::view::{check_pair, graph_of, id, malformed, name_index, resolve_node, ViewNode};
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::witness::Witness;

/// The `format` of a certificate over every window.
pub const WINDOWS_CERTIFICATE_FORMAT: &str = "persys-plan-certificate/2";

/// A certificate that the least kappa over a set of windows is exactly
/// `kappa`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub struct WindowsCertificateFile {
    /// Always `persys-plan-certificate/2`.
    pub format: String,
    /// `persys-plan/certificate/2`.
    #[serde(default)]
    pub schema: String,
    /// The least kappa over the windows.
    pub kappa: usize,
    /// The hyperperiod the windows repeat with (informative).
    #[serde(default)]
    pub hyperperiod_s: Option<f64>,
    /// Which windows the file covers: `every` (every distinct window of
    /// the hyperperiod) or `monitor` (the spec's monitor schedule); absent
    /// means `every`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alignment: Option<String>,
    /// kappa is not higher: a pair no fault-free tester of the window at
    /// `offset_s` tells apart.
    pub upper: WindowPair,
    /// Every window, in increasing offset, each with one assignment per
    /// node for `kappa`.
    pub windows: Vec<CertificateWindow>,
    /// Where the graphs came from (not needed to check the certificate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<CertificateSource>,
}

/// The upper half, in its window.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub struct WindowPair {
    /// The window the pair belongs to (one of `windows`).
    pub offset_s: f64,
    /// `F1`.
    pub f1: Vec<NodeName>,
    /// `F2`.
    pub f2: Vec<NodeName>,
}

/// One window with its lower certificate.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub struct CertificateWindow {
    /// The window is `[offset_s, offset_s + W)`.
    pub offset_s: f64,
    /// Its graph.
    pub graph: CertificateGraph,
    /// One assignment per node, in node order, for `kappa`.
    pub lower: Vec<CertificateNode>,
}

/// What a windows certificate that holds proves: the least kappa over
/// the windows listed is exactly `kappa`.
#[derive(Clone, Debug)]
pub struct VerifiedWindows {
    /// The least kappa over the windows.
    pub kappa: usize,
    /// Every window's offset and graph.
    pub windows: Vec<(f64, DiagGraph)>,
    /// The window of the upper pair (an index into `windows`).
    pub upper_window: usize,
}

/// One window of a certificate being built: its offset, its graph and its
/// lower certificate.
pub struct WindowPart<'a> {
    /// The window's offset.
    pub offset_s: f64,
    /// Its graph.
    pub graph: &'a DiagGraph,
    /// Its lower certificate (all for the same `K`).
    pub lower: &'a LowerCertificate,
}

fn graph_json(g: &DiagGraph, names: &[NodeName]) -> CertificateGraph {
    let nm = |v: u32| names[v as usize].clone();
    CertificateGraph {
        nodes: names.to_vec(),
        edges: g.edges().iter().map(|&(u, w)| [nm(u), nm(w)]).collect(),
    }
}

impl WindowsCertificateFile {
    /// The file for `parts`, with the pair `upper` of window `upper_window`
    /// (an index into `parts`).
    pub fn new(
        parts: &[WindowPart<'_>],
        hyperperiod_s: Option<f64>,
        upper_window: usize,
        upper: &Witness,
    ) -> Self {
        let kappa = parts.first().map_or(0, |p| p.lower.k());
        let ug = parts[upper_window].graph;
        let upper_names = shared_names(ug);
        let set = |names: &[NodeName], s: &[NodeId]| {
            s.iter().map(|&v| names[v.index()].clone()).collect()
        };
        WindowsCertificateFile {
            format: WINDOWS_CERTIFICATE_FORMAT.to_string(),
            schema: "persys-plan/certificate/2".to_string(),
            kappa,
            hyperperiod_s,
            alignment: None,
            upper: WindowPair {
                offset_s: parts[upper_window].offset_s,
                f1: set(&upper_names, upper.f1()),
                f2: set(&upper_names, upper.f2()),
            },
            windows: parts
                .iter()
                .map(|p| {
                    let names = shared_names(p.graph);
                    let nm = |v: NodeId| names[v.index()].clone();
                    CertificateWindow {
                        offset_s: p.offset_s,
                        graph: graph_json(p.graph, &names),
                        lower: p
                            .lower
                            .nodes()
                            .iter()
                            .map(|a| CertificateNode {
                                node: nm(a.node()),
                                units: set(&names, a.units()),
                                moves: a.moves().iter().map(|&(u, w)| [nm(u), nm(w)]).collect(),
                            })
                            .collect(),
                    }
                })
                .collect(),
            source: None,
        }
    }

    /// Checks the file on its own: the format; windows listed once each,
    /// in increasing offset; for every window a well-formed graph on which
    /// `kappa` can hold and one valid assignment per node for `kappa`; and
    /// the pair in the window it names.
    pub fn verify(&self) -> Result<VerifiedWindows, CertificateViolation> {
        if self.format != WINDOWS_CERTIFICATE_FORMAT {
            return Err(malformed(format!(
                "`format` is `{}`, not `{WINDOWS_CERTIFICATE_FORMAT}`",
                self.format
            )));
        }
        if self.windows.is_empty() {
            return Err(malformed("the certificate lists no window".into()));
        }
        if let Some(w) = self
            .windows
            .windows(2)
            .find(|w| w[0].offset_s.partial_cmp(&w[1].offset_s) != Some(std::cmp::Ordering::Less))
        {
            return Err(malformed(format!(
                "windows must be listed once each in increasing offset; {} s follows {} s",
                w[1].offset_s, w[0].offset_s
            )));
        }
        let k = self.kappa;
        let mut graphs = Vec::with_capacity(self.windows.len());
        let mut upper_window = None;
        for (i, w) in self.windows.iter().enumerate() {
            let in_window = |e: CertificateViolation| {
                malformed(format!("in the window at offset {} s: {e}", w.offset_s))
            };
            let nodes: Vec<&str> = w.graph.nodes.iter().map(|s| &**s).collect();
            let index = name_index(&nodes).map_err(in_window)?;
            let mut edges = Vec::with_capacity(w.graph.edges.len());
            for [u, t] in &w.graph.edges {
                edges.push((
                    id(&index, u, "an edge").map_err(in_window)?.0,
                    id(&index, t, "an edge").map_err(in_window)?.0,
                ));
            }
            let g = graph_of(&nodes, edges).map_err(in_window)?;
            check_kappa_possible(&g, k).map_err(in_window)?;
            if w.offset_s == self.upper.offset_s {
                let pair = super::view::ViewPair {
                    f1: self.upper.f1.iter().map(|s| &**s).collect(),
                    f2: self.upper.f2.iter().map(|s| &**s).collect(),
                };
                check_pair(&g, &index, k, &pair).map_err(in_window)?;
                upper_window = Some(i);
            }
            check_node_count(g.node_count(), w.lower.len()).map_err(in_window)?;
            first_failing_node(g.node_count(), |j| {
                let a = &w.lower[j];
                let view = ViewNode {
                    node: &a.node,
                    units: a.units.iter().map(|s| &**s).collect(),
                    moves: a.moves.iter().map(|[x, y]| [&**x, &**y]).collect(),
                };
                let resolved = resolve_node(&index, &view)?;
                check_node(&g, k, j, &resolved)
            })
            .map_err(in_window)?;
            graphs.push((w.offset_s, g));
        }
        let Some(upper_window) = upper_window else {
            return Err(malformed(format!(
                "the upper pair names the window at offset {} s, which the certificate does not list",
                self.upper.offset_s
            )));
        };
        Ok(VerifiedWindows {
            kappa: k,
            windows: graphs,
            upper_window,
        })
    }
}
