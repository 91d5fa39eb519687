//! Planning on a loaded input.

use super::error::AnalysisError;
use super::load::Loaded;
use crate::error::InputError;
use crate::plan::{Design, PlanSettings, Planner};

/// A planner over a loaded spec (an edge list has no candidate tests to
/// choose from, so it is an input error).
pub fn planner<'a>(
    loaded: &'a Loaded,
    settings: &PlanSettings,
) -> Result<Planner<'a>, AnalysisError> {
    let (spec, unrolled) = loaded.spec_and_graph().ok_or_else(|| {
        InputError::whole(
            loaded.source().origin(),
            "planning needs a spec, not an edge list",
        )
        .with_hint("an edge list has no candidate tests to choose from")
    })?;
    Ok(Planner::new(spec, unrolled, settings)?)
}

/// A planner whose designs must hold in every window of `set` (the windows
/// of the loaded spec, docs/theory.md §13).
pub fn window_planner<'a>(
    loaded: &'a Loaded,
    set: &'a crate::unroll::windows::WindowSet,
    settings: &PlanSettings,
) -> Result<Planner<'a>, AnalysisError> {
    let spec = loaded.spec().ok_or_else(|| {
        InputError::whole(
            loaded.source().origin(),
            "planning needs a spec, not an edge list",
        )
        .with_hint("an edge list has no candidate tests to choose from")
    })?;
    let windows = set.windows.iter().map(|w| &w.unrolled).collect();
    Ok(Planner::over_windows(spec, windows, settings)?)
}

/// A plan's design as a spec: the loaded spec with only the design's
/// tests (`required` flags kept, tests forced by the plan's settings marked
/// required too), headed by a comment naming the source spec, its SHA-256
/// and the design. Every command accepts the result like any spec.
pub fn export_design(
    loaded: &Loaded,
    design: &Design,
    settings: &PlanSettings,
) -> Result<String, AnalysisError> {
    let spec = loaded.spec().ok_or_else(|| {
        InputError::whole(
            loaded.source().origin(),
            "only a spec's design can be exported",
        )
    })?;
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
        design.kappa().kappa(),
        loaded.source().origin(),
        loaded.source().sha256(),
    );
    Ok(crate::spec::export::to_yaml(
        spec, &keep, &required, &comment,
    ))
}
