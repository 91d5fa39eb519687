//! Planning on a loaded input.

use super::error::AnalysisError;
use super::load::Loaded;
use crate::error::InputError;
use crate::plan::{PlanSettings, Planner};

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
