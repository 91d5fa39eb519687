//! Planning on a loaded input.

use super::error::AnalysisError;
use super::load::LoadedSpec;
use crate::plan::{Design, PlanSettings, Planner};

/// A planner over a loaded spec's start-up window.
pub fn planner<'a>(
    loaded: &'a LoadedSpec,
    settings: &PlanSettings,
) -> Result<Planner<'a>, AnalysisError> {
    let (spec, unrolled) = loaded.spec_and_graph();
    Ok(Planner::new(spec, unrolled, settings)?)
}

/// A planner whose designs must hold in every window of `set` (the windows
/// of the loaded spec, docs/theory.md §13).
pub fn window_planner<'a>(
    loaded: &'a LoadedSpec,
    set: &'a crate::unroll::windows::WindowSet,
    settings: &PlanSettings,
) -> Result<Planner<'a>, AnalysisError> {
    let spec = loaded.spec();
    let windows = set.windows.iter().map(|w| &w.unrolled).collect();
    Ok(Planner::over_windows(spec, windows, settings)?)
}

/// A plan's design as a spec: the loaded spec with only the design's
/// tests (`required` flags kept, tests forced by the plan's settings marked
/// required too), headed by a comment naming the source spec, its SHA-256
/// and the design. Every command accepts the result like any spec.
pub fn export_design(loaded: &LoadedSpec, design: &Design, settings: &PlanSettings) -> String {
    let spec = loaded.spec();
    let n = spec.tests().len();
    let keep = design.selection(n);
    let mut required = vec![false; n];
    for t in settings.required_tests() {
        required[t.index()] = true;
    }
    let comment = format!(
        "The design persys-plan {} chose for `{}`: {} of {} candidate tests, cost {}, kappa {}.\n\
         Source spec: {} (sha256 {}).\n\
         Exported with `plan --export-design`; it is a spec like any other.",
        env!("CARGO_PKG_VERSION"),
        spec.name(),
        design.selected().len(),
        n,
        (design.cost() * 1e6).round() / 1e6,
        design.kappa(),
        loaded.source().origin(),
        loaded.source().sha256(),
    );
    crate::spec::export::to_yaml(spec, &keep, &required, &comment)
}
