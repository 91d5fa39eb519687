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

use super::module_view::{arrows_for, Arrows};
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
/// silenced, and the report then points at `modules.dot` instead. `None`
/// too when [`arrows_for`] leaves the drawing out; with more candidates
/// than [`MAX_ARROWS`](super::module_view::MAX_ARROWS) only the design's tests are drawn.
pub fn module_svg(spec: &Spec, selection: Option<&[bool]>, weakest: &[String]) -> Option<String> {
    let selected = selection.map(|s| s.iter().filter(|&&on| on).count());
    let arrows = arrows_for(spec.tests().len(), selected);
    if arrows == Arrows::None {
        return None;
    }
    // The panic hook is process-wide: one layout at a time swaps it.
    static HOOK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _one = HOOK
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let svg = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        layout_svg(spec, selection, weakest, arrows)
    }));
    std::panic::set_hook(previous);
    svg.ok()
}

fn layout_svg(
    spec: &Spec,
    selection: Option<&[bool]>,
    weakest: &[String],
    arrows: Arrows,
) -> String {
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
        if !on && arrows == Arrows::DesignOnly {
            continue;
        }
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
    cropped(&svg.finalize())
}

/// The drawing with its canvas cut to what is drawn (layout-rs leaves a
/// wide empty margin below the graph), plus a small border.
fn cropped(svg: &str) -> String {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    let mut take = |x: f64, y: f64| {
        x0 = x0.min(x);
        y0 = y0.min(y);
        x1 = x1.max(x);
        y1 = y1.max(y);
    };
    let attr = |tag: &str, name: &str| -> Option<f64> {
        let key = format!(" {name}=\"");
        let at = tag.find(&key)? + key.len();
        tag[at..].split('"').next()?.trim().parse().ok()
    };
    for tag in svg.split('<').skip(1) {
        let tag = tag.split('>').next().unwrap_or("");
        if tag.starts_with("rect") {
            if let (Some(x), Some(y), Some(w), Some(h)) = (
                attr(tag, "x"),
                attr(tag, "y"),
                attr(tag, "width"),
                attr(tag, "height"),
            ) {
                take(x, y);
                take(x + w, y + h);
            }
        } else if tag.starts_with("path") {
            if let Some(at) = tag.find(" d=\"") {
                let d = tag[at + 4..].split('"').next().unwrap_or("");
                let nums: Vec<f64> = d
                    .split(|c: char| c == ' ' || c == ',' || c.is_ascii_alphabetic())
                    .filter_map(|t| t.parse().ok())
                    .collect();
                for p in nums.chunks_exact(2) {
                    take(p[0], p[1]);
                }
            }
        } else if tag.starts_with("text") {
            if let (Some(x), Some(y)) = (attr(tag, "x"), attr(tag, "y")) {
                take(x, y);
            }
        }
    }
    let Some(head_end) = svg.find("xmlns=") else {
        return svg.to_string();
    };
    let Some(head_start) = svg.find("<svg ") else {
        return svg.to_string();
    };
    if x0 > x1 || y0 > y1 || head_start > head_end {
        return svg.to_string();
    }
    // Text below its anchor (tspans flow down) and a border.
    let (left, top) = (x0 - 20.0, y0 - 20.0);
    let (w, h) = (x1 - x0 + 40.0, y1 - y0 + 90.0);
    format!(
        "{}<svg width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"{left:.1} {top:.1} {w:.1} {h:.1}\" {}",
        &svg[..head_start],
        &svg[head_end..]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Over the limit the design's tests alone are drawn, named; a design
    /// over the limit too leaves no drawing.
    #[test]
    fn a_large_view_draws_the_design_alone() {
        let yaml = crate::gen::full_stack_yaml(30, 300, 10, 1);
        let spec = Spec::from_yaml_str(&yaml, "g.yaml").unwrap();
        let n = spec.tests().len();
        assert!(n > crate::report::module_view::MAX_ARROWS);
        let drawn: Vec<usize> = (0..n)
            .filter(|&i| {
                let (a, b) = match spec.tests()[i].direction() {
                    Direction::OneWay { tester, tested } => (tester, tested),
                    Direction::Symmetric { a, b } => (a, b),
                };
                a != b
            })
            .step_by(7)
            .collect();
        let sel: Vec<bool> = (0..n).map(|i| drawn.contains(&i)).collect();
        let svg = module_svg(&spec, Some(&sel), &[]).expect("the design's tests drawn");
        // One path per arrow: the design's, and no other candidate.
        assert_eq!(svg.matches("<path").count(), drawn.len());
        for &i in &drawn {
            assert!(
                svg.contains(&format!(">{}<", spec.tests()[i].name())),
                "{} not drawn",
                spec.tests()[i].name()
            );
        }
        let all = vec![true; n];
        assert_eq!(module_svg(&spec, Some(&all), &[]), None);
    }
}
