//! kappa with a certificate that is checked before it is returned.

use super::error::AnalysisError;
use super::load::Loaded;
use crate::error::InputError;
use crate::graph::DiagGraph;
use crate::kappa::certificate::{
    check_both, kappa_with_certificate, lower_certificate, CertificateFile, CertificateSource,
    LowerCertificate,
};
use crate::kappa::{self, Kappa, KappaError};
use crate::plan::{Design, PlanOutcome};

/// The flow engine refuses only the empty graph (bad input); anything
/// else would be a bug.
fn kappa_error(e: KappaError) -> AnalysisError {
    match e {
        KappaError::Empty => AnalysisError::Input(
            InputError::whole("input", e.to_string())
                .with_hint("a graph needs at least one node (one module execution)"),
        ),
        other => AnalysisError::Internal(other.to_string()),
    }
}

/// kappa by the flow engine, with its witness pair checked against the
/// graph (different sets, at most kappa + 1 nodes each, a common syndrome).
/// A witness that fails its check is reported as an internal error, never
/// printed as a certificate.
pub fn certified_kappa(g: &DiagGraph) -> Result<Kappa, AnalysisError> {
    let k = kappa::kappa(g).map_err(kappa_error)?;
    check_certificate(g, &k)?;
    Ok(k)
}

/// Checks that `k`'s witness certifies `kappa < k.kappa() + 1` on `g`.
pub fn check_certificate(g: &DiagGraph, k: &Kappa) -> Result<(), AnalysisError> {
    let w = k.witness();
    let max = k.kappa() + 1;
    if !w.verify(g) || w.f1().len() > max || w.f2().len() > max {
        return Err(AnalysisError::Internal(format!(
            "the witness pair for kappa = {} does not verify (sizes {} and {}); please report this with the input",
            k.kappa(),
            w.f1().len(),
            w.f2().len()
        )));
    }
    Ok(())
}

/// kappa with both halves of its certificate: the witness pair (kappa is
/// not higher) and one flow assignment per node (kappa is not lower), each
/// checked by the library's checkers before it is returned.
pub fn two_sided(g: &DiagGraph) -> Result<(Kappa, LowerCertificate), AnalysisError> {
    let (k, lower) = kappa_with_certificate(g).map_err(kappa_error)?;
    check_certificate(g, &k)?;
    check_both(g, k.witness(), &lower)
        .map_err(|e| AnalysisError::Internal(format!("the certificate does not verify: {e}")))?;
    Ok((k, lower))
}

/// The lower certificate of an already computed (and checked) kappa.
pub fn lower_for(g: &DiagGraph, k: &Kappa) -> Result<LowerCertificate, AnalysisError> {
    let lower = lower_certificate(g, k.kappa()).ok_or_else(|| {
        AnalysisError::Internal(format!(
            "no lower certificate for kappa >= {}; please report this with the input",
            k.kappa()
        ))
    })?;
    check_both(g, k.witness(), &lower)
        .map_err(|e| AnalysisError::Internal(format!("the certificate does not verify: {e}")))?;
    Ok(lower)
}

/// The certificate file of `g` (kappa `k`), with its provenance.
pub fn certificate_file(
    g: &DiagGraph,
    k: &Kappa,
    source: Option<CertificateSource>,
) -> Result<CertificateFile, AnalysisError> {
    let lower = lower_for(g, k)?;
    let mut file = CertificateFile::new(g, k.witness(), &lower);
    file.source = source;
    Ok(file)
}

/// The provenance block of a certificate of `loaded` (of its design when
/// `design_tests` names the design's tests).
pub fn certificate_source(loaded: &Loaded, design_tests: Option<Vec<String>>) -> CertificateSource {
    CertificateSource {
        origin: loaded.source().origin().to_string(),
        sha256: loaded.source().sha256().to_string(),
        design_tests,
        tool: format!("persys-plan {}", env!("CARGO_PKG_VERSION")),
    }
}

/// The two-sided certificate file of a loaded input's graph, computed in
/// one sweep and checked, with its provenance; with `local`, every node's
/// local diagnosability with both halves too (docs/theory.md §11), checked
/// as well.
pub fn input_certificate(loaded: &Loaded, local: bool) -> Result<CertificateFile, AnalysisError> {
    let g = loaded.graph();
    let (k, lower) = two_sided(g)?;
    let mut file = CertificateFile::new(g, k.witness(), &lower);
    if local {
        let certs = crate::kappa::certificate::local_certificates(g);
        crate::kappa::certificate::check_local(g, &certs).map_err(|e| {
            AnalysisError::Internal(format!("the local certificate does not verify: {e}"))
        })?;
        file = file.with_local(g, &certs);
    }
    file.source = Some(certificate_source(loaded, None));
    Ok(file)
}

/// The certificate file of a plan's design (its kappa, both halves), or
/// `None` when the target was unreachable and there is no design.
pub fn design_certificate(
    loaded: &Loaded,
    outcome: &PlanOutcome,
) -> Result<Option<CertificateFile>, AnalysisError> {
    let (Some(d), Some((spec, u))) = (outcome.design(), loaded.spec_and_graph()) else {
        return Ok(None);
    };
    let g = u.design_graph(&d.selection(spec.tests().len()));
    let tests = design_test_names(spec, d);
    certificate_file(
        &g,
        d.certified(),
        Some(certificate_source(loaded, Some(tests))),
    )
    .map(Some)
}

/// The names of a design's tests, in the design's order.
pub(crate) fn design_test_names(spec: &crate::spec::Spec, d: &Design) -> Vec<String> {
    d.selected()
        .iter()
        .map(|&t| spec.test(t).name().to_string())
        .collect()
}
