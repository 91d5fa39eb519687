//! Verifying a certificate file, optionally against the input it claims to
//! certify.

use std::collections::BTreeSet;

use super::load::Loaded;
use crate::error::InputError;
use crate::graph::{DiagGraph, NodeId};
use crate::kappa::certificate::{
    CertificateFile, WindowsCertificateFile, WINDOWS_CERTIFICATE_FORMAT,
};
use crate::unroll::windows::{windows, Alignment, WindowSettings};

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
        /// Compared with a spec, for a design's certificate: the design's
        /// tests, whose graph the certificate's was found to be.
        design_tests: Option<usize>,
        /// For a certificate over every window (`persys-plan-certificate/2`):
        /// the windows it covers (`nodes` and `edges` are then the pair's
        /// window's).
        windows: Option<usize>,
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
    if let Some(v) = verify_windows(bytes, origin, against)? {
        return Ok(v);
    }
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
    let mut design_tests = None;
    if let Some(input) = against {
        let selection = match design_selection(bytes, input) {
            Ok(s) => s,
            Err(why) => return Ok(Verdict::Invalid(why)),
        };
        design_tests = selection.as_ref().map(|s| s.iter().filter(|&&x| x).count());
        let diff = match (&selection, input.spec_and_graph()) {
            (Some(sel), Some((_, u))) => graph_difference(
                &g,
                &u.design_graph(sel),
                &format!("the design of {}", input.source().origin()),
            ),
            _ => graph_difference(&g, input.graph(), input.source().origin()),
        };
        if let Some(diff) = diff {
            return Ok(Verdict::Invalid(diff));
        }
    }
    Ok(Verdict::Valid {
        kappa,
        nodes: g.node_count(),
        edges: g.edge_count(),
        local_nodes,
        windows: None,
        design_tests,
    })
}

/// The design a certificate names (its `source.design_tests`) as a
/// selection of `input`'s candidate tests: `None` for a certificate of
/// every candidate (or against an edge list); an error in words for a
/// test the spec does not have.
fn design_selection(bytes: &[u8], input: &Loaded) -> Result<Option<Vec<bool>>, String> {
    #[derive(serde::Deserialize)]
    struct Source {
        #[serde(default)]
        design_tests: Option<Vec<String>>,
    }
    #[derive(serde::Deserialize)]
    struct Head {
        #[serde(default)]
        source: Option<Source>,
    }
    let names = serde_json::from_slice::<Head>(bytes)
        .ok()
        .and_then(|h| h.source)
        .and_then(|s| s.design_tests);
    let (Some(names), Some(spec)) = (names, input.spec()) else {
        return Ok(None);
    };
    let mut sel = vec![false; spec.tests().len()];
    for n in &names {
        match spec.test_by_name(n) {
            Some(t) => sel[t.index()] = true,
            None => {
                return Err(format!(
                    "the certificate's design names test `{}`, which {} does not have",
                    crate::naming::clip(n),
                    input.source().origin()
                ))
            }
        }
    }
    Ok(Some(sel))
}

/// The verdict on a certificate over every window (`format`
/// `persys-plan-certificate/2`), or `None` for any other file. Against an
/// input, its windows must be exactly the input's windows, offset by
/// offset and graph by graph: a window left out would go unchecked.
fn verify_windows(
    bytes: &[u8],
    origin: &str,
    against: Option<&Loaded>,
) -> Result<Option<Verdict>, InputError> {
    #[derive(serde::Deserialize)]
    struct Format<'a> {
        #[serde(borrow)]
        format: Option<&'a str>,
    }
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Ok(None);
    };
    // Only a file that says it is a windows certificate is read as one; a
    // parse failure here is left to the reader of format 1, which reports
    // it with its position.
    let is_windows = serde_json::from_str::<Format<'_>>(text)
        .ok()
        .and_then(|f| f.format)
        .is_some_and(|f| f == WINDOWS_CERTIFICATE_FORMAT);
    if !is_windows {
        return Ok(None);
    }
    let file: WindowsCertificateFile = serde_json::from_str(text).map_err(|e| {
        InputError::at(
            origin,
            e.line(),
            e.column(),
            format!("not a certificate file: {e}"),
        )
        .with_hint("write one with `persys-plan kappa SPEC `alignment` = every --certificate FILE`")
    })?;
    let checked = match file.verify() {
        Ok(c) => c,
        Err(v) => return Ok(Some(Verdict::Invalid(v.to_string()))),
    };
    let mut design_tests = None;
    if let Some(input) = against {
        let Some(spec) = input.spec() else {
            return Ok(Some(Verdict::Invalid(format!(
                "a certificate over every window belongs to a spec, and {} is an edge list",
                input.source().origin()
            ))));
        };
        let alignment = match file.alignment.as_deref() {
            None | Some("every") => Alignment::Every,
            Some("monitor") => Alignment::Monitor,
            Some(other) => {
                return Ok(Some(Verdict::Invalid(format!(
                    "the certificate's alignment is `{}`, not `every` or `monitor`",
                    crate::naming::clip(other)
                ))))
            }
        };
        let settings = WindowSettings {
            alignment: Some(alignment),
            max_windows: checked
                .windows
                .len()
                .max(WindowSettings::DEFAULT_MAX_WINDOWS),
        };
        let set = windows(spec, &input.limits(), input.source().origin(), &settings)?;
        let selection = match design_selection(bytes, input) {
            Ok(s) => s,
            Err(why) => return Ok(Some(Verdict::Invalid(why))),
        };
        design_tests = selection.as_ref().map(|s| s.iter().filter(|&&x| x).count());
        if set.windows.len() != checked.windows.len() {
            return Ok(Some(Verdict::Invalid(format!(
                "{} has {} {} windows over its hyperperiod, and the certificate lists {}",
                input.source().origin(),
                alignment.as_str(),
                set.windows.len(),
                checked.windows.len()
            ))));
        }
        for (w, (offset, g)) in set.windows.iter().zip(&checked.windows) {
            if (w.offset_s - offset).abs() > 1e-9 {
                return Ok(Some(Verdict::Invalid(format!(
                    "{} has a window at offset {} s where the certificate lists {offset} s",
                    input.source().origin(),
                    w.offset_s
                ))));
            }
            let label = format!("{}'s window at offset {offset} s", input.source().origin());
            let diff = match &selection {
                Some(sel) => graph_difference(
                    g,
                    &w.unrolled.design_graph(sel),
                    &format!("the design in {label}"),
                ),
                None => graph_difference(g, w.unrolled.graph(), &label),
            };
            if let Some(diff) = diff {
                return Ok(Some(Verdict::Invalid(diff)));
            }
        }
    }
    let (_, g) = &checked.windows[checked.upper_window];
    Ok(Some(Verdict::Valid {
        kappa: checked.kappa,
        nodes: g.node_count(),
        edges: g.edge_count(),
        local_nodes: None,
        windows: Some(checked.windows.len()),
        design_tests,
    }))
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
    let a: BTreeSet<&str> = cert.names().iter().collect();
    let b: BTreeSet<&str> = input.names().iter().collect();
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
