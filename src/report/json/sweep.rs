//! The `kappa --sweep-steps --json` document.

use schemars::JsonSchema;
use serde::Serialize;

use crate::analysis::SweepPoint;
use crate::report::format::round9;
use crate::spec::Spec;

use super::ids;

/// One row of the window sweep.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SweepRowJson {
    /// Window length in steps.
    pub steps: u64,
    /// Window length in seconds.
    pub window_s: Option<f64>,
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
    /// Exact kappa (`null` when only differing bounds are known).
    pub kappa: Option<usize>,
    /// Certified lower bound.
    pub lower_bound: usize,
    /// Certified upper bound.
    pub upper_bound: usize,
}

/// Timing of a sweep.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SweepTiming {
    /// Seconds for the whole sweep.
    pub total_s: f64,
}

/// The `kappa --sweep-steps --json` document.
#[derive(Serialize, Debug, JsonSchema)]
pub struct SweepJson {
    /// `persys-plan/kappa-sweep/1`.
    pub schema: &'static str,
    /// Spec name.
    pub name: String,
    /// Engine.
    pub method: crate::kappa::Method,
    /// One row per window length.
    pub sweep: Vec<SweepRowJson>,
    /// Times.
    pub timing: SweepTiming,
}

/// Builds the sweep document.
pub fn sweep_json(
    spec: &Spec,
    method: crate::kappa::Method,
    points: &[SweepPoint],
    total_s: f64,
) -> SweepJson {
    SweepJson {
        schema: ids::KAPPA_SWEEP,
        name: spec.name().to_string(),
        method,
        sweep: points
            .iter()
            .map(|p| {
                let b = p.answer.bounds();
                SweepRowJson {
                    steps: p.steps,
                    window_s: p.window_s.map(round9),
                    nodes: p.nodes,
                    edges: p.edges,
                    kappa: p.answer.exact(),
                    lower_bound: b.lower,
                    upper_bound: b.upper,
                }
            })
            .collect(),
        timing: SweepTiming { total_s },
    }
}
