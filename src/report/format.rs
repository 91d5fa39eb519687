//! Small formatting helpers shared by the renderers.

use crate::graph::{DiagGraph, NodeId};

/// Names of a list of nodes.
pub fn names(g: &DiagGraph, ids: &[NodeId]) -> Vec<String> {
    ids.iter().map(|&v| g.name(v).to_string()).collect()
}

/// `{a, b, c}` for text output, shortened past `max` names.
pub fn set_text(g: &DiagGraph, ids: &[NodeId], max: usize) -> String {
    let mut parts: Vec<String> = ids
        .iter()
        .take(max)
        .map(|&v| g.name(v).to_string())
        .collect();
    if ids.len() > max {
        parts.push(format!("… {} more", ids.len() - max));
    }
    format!("{{{}}}", parts.join(", "))
}

/// Rounds to 1e-9 so times print as 0.1, not 0.10000000000000002.
pub fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// Rounds a cost to 1e-6 (costs are sums of decimal inputs).
pub fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// A cost without float noise (`12.5`, not `12.499999999`).
pub fn fmt_num(x: f64) -> String {
    let r = round6(x);
    if r.fract() == 0.0 && r.abs() < 1e15 {
        format!("{}", r as i64)
    } else {
        format!("{r}")
    }
}

/// `x / n` as a percentage with one decimal that reads `0%` or `100%` only
/// when exact: a share strictly between is shown between 0.1% and 99.9%.
pub fn share(x: usize, n: usize) -> String {
    if n == 0 || x == 0 {
        return "0%".into();
    }
    if x >= n {
        return "100%".into();
    }
    let p = (1000.0 * x as f64 / n as f64).round().clamp(1.0, 999.0) / 10.0;
    format!("{p:.1}%")
}

/// What one fault is at a fault granularity, singular and plural: an
/// execution, a module (persistent modules fail as one), or either.
pub fn fault_unit(model: crate::spec::FaultModel) -> (&'static str, &'static str) {
    match model {
        crate::spec::FaultModel::Execution => ("execution", "executions"),
        crate::spec::FaultModel::Module => ("module", "modules"),
        crate::spec::FaultModel::Mixed => ("fault unit", "fault units"),
    }
}

/// `n` and the word for it, singular or plural.
pub fn counted(n: usize, (one, many): (&str, &str)) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}
