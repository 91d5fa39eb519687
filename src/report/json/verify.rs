//! The `verify` document.

use schemars::JsonSchema;
use serde::Serialize;

use crate::analysis::Verdict;

use super::ids;

/// The `verify --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct VerifyJson {
    /// `persys-plan/verify/1`.
    pub schema: &'static str,
    /// The certificate file checked.
    pub certificate: String,
    /// The input it was compared with, if any.
    pub against: Option<String>,
    /// Both halves hold (and the graph is the input's).
    pub valid: bool,
    /// The certified kappa (when valid).
    pub kappa: Option<usize>,
    /// Nodes of the certified graph (when valid).
    pub nodes: Option<usize>,
    /// Edges of the certified graph (when valid).
    pub edges: Option<usize>,
    /// Nodes whose local diagnosability (`kappa_v`) the file also
    /// certifies (when valid and the file has a `local` section).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub local_nodes: Option<usize>,
    /// For a certificate over every window (`persys-plan-certificate/2`,
    /// when valid): the windows it covers; `kappa` is the least over them,
    /// `nodes` and `edges` the pair's window's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub windows: Option<usize>,
    /// For a design's certificate compared with its spec (when valid): the
    /// design's tests, whose graph the certificate's is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design_tests: Option<usize>,
    /// The first violation, in words (when invalid).
    pub violation: Option<String>,
}

/// Builds the `verify` document.
pub fn verify_json(certificate: &str, against: Option<&str>, v: &Verdict) -> VerifyJson {
    let (valid, kappa, nodes, edges, local, windows, design_tests, violation) = match v {
        Verdict::Valid {
            kappa,
            nodes,
            edges,
            local_nodes,
            windows,
            design_tests,
        } => (
            true,
            Some(*kappa),
            Some(*nodes),
            Some(*edges),
            *local_nodes,
            *windows,
            *design_tests,
            None,
        ),
        Verdict::Invalid(why) => (false, None, None, None, None, None, None, Some(why.clone())),
    };
    VerifyJson {
        schema: ids::VERIFY,
        certificate: certificate.to_string(),
        against: against.map(str::to_string),
        valid,
        kappa,
        nodes,
        edges,
        local_nodes: local,
        windows,
        design_tests,
        violation,
    }
}
