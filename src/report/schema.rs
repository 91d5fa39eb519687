//! JSON Schemas of every document, generated from the structs that write
//! them (schemars). The committed copies live in `schemas/`; a test
//! regenerates them and fails when one is stale.

use schemars::JsonSchema;

use super::evidence::EvidenceJson;
use super::json::*;

/// Every document's schema, by file stem, for the committed `schemas/`.
pub fn schemas() -> Vec<(&'static str, serde_json::Value)> {
    fn one<T: JsonSchema>(id: &str) -> serde_json::Value {
        let mut s = serde_json::to_value(schemars::schema_for!(T)).unwrap_or_default();
        if let Some(obj) = s.as_object_mut() {
            obj.insert("$id".into(), serde_json::Value::String(id.to_string()));
        }
        s
    }
    let stem = |id: &'static str| id.split('/').nth(1).unwrap_or(id);
    vec![
        (stem(ids::CHECK), one::<CheckJson>(ids::CHECK)),
        (
            stem(ids::CHECK_GRAPH),
            one::<GraphCheckJson>(ids::CHECK_GRAPH),
        ),
        (stem(ids::UNROLL), one::<UnrollJson>(ids::UNROLL)),
        (stem(ids::KAPPA), one::<KappaJson>(ids::KAPPA)),
        (stem(ids::KAPPA_SWEEP), one::<SweepJson>(ids::KAPPA_SWEEP)),
        (stem(ids::PLAN), one::<PlanJson>(ids::PLAN)),
        (
            stem(ids::OVER_BUDGET),
            one::<OverBudgetJson>(ids::OVER_BUDGET),
        ),
        (stem(ids::PARETO), one::<ParetoJson>(ids::PARETO)),
        (stem(ids::IDENTIFY), one::<IdentifyJson>(ids::IDENTIFY)),
        (stem(ids::SIMULATE), one::<SimulateJson>(ids::SIMULATE)),
        (stem(ids::GRAPH), one::<GraphJson>(ids::GRAPH)),
        (stem(ids::REPORT), one::<EvidenceJson>(ids::REPORT)),
        (stem(ids::VERIFY), one::<VerifyJson>(ids::VERIFY)),
        (stem(ids::ERROR), one::<ErrorJson>(ids::ERROR)),
        (stem(ids::RISK), one::<super::risk::RiskJson>(ids::RISK)),
        (
            stem(ids::DELAYS),
            one::<super::delays::DelaysJson>(ids::DELAYS),
        ),
        (
            stem(ids::CERTIFICATE),
            one::<crate::kappa::certificate::CertificateFile>(ids::CERTIFICATE),
        ),
        (
            "certificate-windows",
            one::<crate::kappa::certificate::WindowsCertificateFile>(ids::CERTIFICATE_WINDOWS),
        ),
    ]
}
