//! The module view drawn as SVG for the report, laid out by layout-rs (no
//! external program): modules as boxes with their rate and fault kind,
//! candidate tests as arrows, the design's tests bold, the weakest modules
//! marked.

use layout::backends::svg::SVGWriter;
use layout::core::base::Orientation;
use layout::core::color::Color;
use layout::core::geometry::Point;
use layout::core::style::{LineStyleKind, StyleAttr};
use layout::std_shapes::shapes::{Arrow, Element, LineEndKind, ShapeKind};
use layout::topo::layout::VisualGraph;

use crate::spec::{Direction, FaultKind, Spec};

/// Characters per line of a module's box before its self-checks wrap.
const BOX_CHARS: usize = 40;

/// The module view of `spec`: one box per module (name, rate, fault kind,
/// and the self-checks a box cannot draw as arrows), one arrow per
/// candidate test between two modules (both heads for a symmetric
/// comparison). With `selection`, the design's tests are bold and named,
/// the others grey, dashed and unnamed (the report's test table names
/// them; every name on the drawing widens it); `weakest` modules (named)
/// are filled red.
///
/// `None` when layout-rs cannot lay the graph out: it asserts on some
/// graphs, so the layout runs under `catch_unwind` with its panic message
/// silenced, and the report then points at `modules.dot` instead.
pub fn module_svg(spec: &Spec, selection: Option<&[bool]>, weakest: &[String]) -> Option<String> {
    // The panic hook is process-wide: one layout at a time swaps it.
    static HOOK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _one = HOOK
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let svg = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        layout_svg(spec, selection, weakest)
    }));
    std::panic::set_hook(previous);
    svg.ok()
}

fn layout_svg(spec: &Spec, selection: Option<&[bool]>, weakest: &[String]) -> String {
    let mut vg = VisualGraph::new(Orientation::TopToBottom);
    let chosen = |i: usize| selection.is_none_or(|s| s.get(i).copied().unwrap_or(false));
    let mut handles = Vec::with_capacity(spec.modules().len());
    for (mi, m) in spec.modules().iter().enumerate() {
        let rate = m
            .rate_hz()
            .map_or_else(|| "static".to_string(), |r| format!("{r} Hz"));
        let fault = match m.fault() {
            FaultKind::Persistent => "persistent",
            FaultKind::Intermittent => "intermittent",
        };
        let mut label = format!("{}\n{rate}, {fault}", m.name());
        // A test of a module against itself (a temporal check) is listed
        // in its box: a self-loop arrow would cross the box.
        for (i, t) in spec.tests().iter().enumerate() {
            let (a, b) = match t.direction() {
                Direction::OneWay { tester, tested } => (tester, tested),
                Direction::Symmetric { a, b } => (a, b),
            };
            if a.index() == mi && b.index() == mi {
                let mark = if selection.is_some() && chosen(i) {
                    "*"
                } else {
                    ""
                };
                let line = format!("self: {}{mark}", t.name());
                label.push('\n');
                label.push_str(&line.chars().take(BOX_CHARS).collect::<String>());
            }
        }
        let weak = weakest.iter().any(|w| w == m.name());
        let look = StyleAttr::new(
            Color::new(if weak { 0xc0392bff } else { 0x333333ff }),
            if weak { 3 } else { 1 },
            Some(Color::new(if weak { 0xfde2dfff } else { 0xffffffff })),
            6,
            14,
        );
        let lines = label.lines().count().max(1) as f64;
        let chars = label.lines().map(|l| l.chars().count()).max().unwrap_or(1) as f64;
        let size = Point::new(chars * 8.5 + 24.0, lines * 18.0 + 16.0);
        let node = Element::create(
            ShapeKind::new_box(&label),
            look,
            Orientation::TopToBottom,
            size,
        );
        handles.push(vg.add_node(node));
    }
    for (i, t) in spec.tests().iter().enumerate() {
        let (a, b, both) = match t.direction() {
            Direction::OneWay { tester, tested } => (tester, tested, false),
            Direction::Symmetric { a, b } => (a, b, true),
        };
        if a == b {
            continue;
        }
        let on = chosen(i);
        let look = StyleAttr::new(
            Color::new(if on { 0x1f4e79ff } else { 0xaaaaaaff }),
            if on && selection.is_some() { 3 } else { 1 },
            None,
            0,
            11,
        );
        let arrow = Arrow::new(
            if both {
                LineEndKind::Arrow
            } else {
                LineEndKind::None
            },
            LineEndKind::Arrow,
            if on {
                LineStyleKind::Normal
            } else {
                LineStyleKind::Dashed
            },
            if on { t.name() } else { "" },
            &look,
            &None,
            &None,
        );
        vg.add_edge(arrow, handles[a.index()], handles[b.index()]);
    }
    let mut svg = SVGWriter::new();
    // Without layout-rs's crossing optimisation, which asserts on some of
    // our graphs; the drawing is a little less tidy.
    vg.do_it(false, true, false, &mut svg);
    svg.finalize()
}
