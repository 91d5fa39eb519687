//! What the module view of the report draws: a rule on counts, shared
//! by the drawing (`architecture`, with the `plots` feature) and the
//! report's text, so that both say the same on every machine.

/// The arrows the module view draws at most. layout-rs's layering time
/// grows steeply with them (measured on generated specs: 200 arrows
/// among 30 modules 0.15-0.5 s, among 40 modules 1.5 s; 300 among 30
/// modules 2.2 s; 400 among 40 modules 83 s), so a larger view is drawn
/// with the design's tests only, or not at all (a rule on counts, so the
/// report is the same on every machine).
pub const MAX_ARROWS: usize = 200;

/// Which tests the module view draws as arrows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arrows {
    /// Every candidate test.
    All,
    /// Only the design's tests: the candidates are more than [`MAX_ARROWS`].
    DesignOnly,
    /// No drawing: the design's own tests (or, without a design, the
    /// candidates) are more than [`MAX_ARROWS`].
    None,
}

/// The arrows drawn for `candidates` tests of which `selected` are the
/// design's (`None`: no design). Tests count whether or not they are
/// self-checks (listed in a box, not drawn), so that a reader of the
/// report's counts gets the same answer.
pub fn arrows_for(candidates: usize, selected: Option<usize>) -> Arrows {
    if candidates <= MAX_ARROWS {
        Arrows::All
    } else if selected.is_some_and(|k| k <= MAX_ARROWS) {
        Arrows::DesignOnly
    } else {
        Arrows::None
    }
}

/// A sentence on what the module view leaves out (`None` when it draws
/// every candidate).
pub fn arrows_note(candidates: usize, selected: Option<usize>) -> Option<String> {
    match arrows_for(candidates, selected) {
        Arrows::All => None,
        Arrows::DesignOnly => Some(format!(
            "The drawing shows the design's {} tests only: the {candidates} candidate tests are more than the {MAX_ARROWS} arrows it lays out (its layout time grows steeply with them); `modules.dot` beside this report holds every candidate for Graphviz.",
            selected.unwrap_or(0)
        )),
        Arrows::None => Some(format!(
            "The module drawing is left out: {} are more than the {MAX_ARROWS} arrows it lays out (its layout time grows steeply with them); `modules.dot` beside this report holds the view for Graphviz.",
            match selected {
                Some(k) => format!("the design's {k} tests"),
                None => format!("the {candidates} candidate tests"),
            }
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every candidate up to the limit, then the design's tests while
    /// they fit, then nothing; the note says so exactly when something is
    /// left out.
    #[test]
    fn the_drawing_leaves_out_what_is_over_the_limit() {
        let m = MAX_ARROWS;
        for (candidates, selected, want) in [
            (m, None, Arrows::All),
            (m, Some(m), Arrows::All),
            (m + 1, Some(m), Arrows::DesignOnly),
            (m + 1, Some(0), Arrows::DesignOnly),
            (m + 1, Some(m + 1), Arrows::None),
            (m + 1, None, Arrows::None),
        ] {
            assert_eq!(
                arrows_for(candidates, selected),
                want,
                "{candidates} {selected:?}"
            );
            assert_eq!(
                arrows_note(candidates, selected).is_none(),
                want == Arrows::All
            );
        }
    }
}
