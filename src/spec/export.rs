//! Writing a spec back as YAML: used to export a plan's design (only the
//! selected tests) as a spec that every command accepts.
//!
//! Strings are written as double-quoted scalars with JSON escaping, which
//! YAML reads back unchanged; numbers use Rust's shortest round-trip form,
//! so reading the output gives back the same spec (a property test checks
//! this on the bundled specs).

use std::fmt::Write as _;

use super::{Direction, Spec, Window};

fn quoted(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| format!("\"{}\"", s.escape_default()))
}

/// The spec as YAML, keeping the tests with `keep[i]` (by test index) and
/// marking those with `required[i]` as `required: true`. `comment` lines
/// go first, each prefixed with `# `.
pub fn to_yaml(spec: &Spec, keep: &[bool], required: &[bool], comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let _ = writeln!(s, "name: {}", quoted(spec.name()));
    if let Some(d) = spec.description() {
        let _ = writeln!(s, "description: {}", quoted(d));
    }
    match spec.window() {
        Window::Steps(n) => {
            let _ = writeln!(s, "window: {{ steps: {n} }}");
        }
        Window::Seconds(w) => {
            let _ = writeln!(s, "window: {{ seconds: {w} }}");
        }
    }
    let mut monitor: Vec<String> = Vec::new();
    if let Some(m) = spec.monitor() {
        monitor.push(format!("rate_hz: {}", m.rate_hz()));
        if let Some(p) = m.phase_s() {
            monitor.push(format!("phase_s: {p}"));
        }
    }
    if let Some(r) = spec.reaction_s() {
        monitor.push(format!("reaction_s: {r}"));
    }
    if !monitor.is_empty() {
        let _ = writeln!(s, "monitor: {{ {} }}", monitor.join(", "));
    }
    let _ = writeln!(s, "modules:");
    for m in spec.modules() {
        let _ = write!(s, "  - {{ name: {}", quoted(m.name()));
        if let Some(r) = m.rate_hz() {
            let _ = write!(s, ", rate_hz: {r}");
            if m.phase_s() != 0.0 {
                let _ = write!(s, ", phase_s: {}", m.phase_s());
            }
        }
        if m.fault() != super::FaultKind::Intermittent {
            let _ = write!(s, ", fault: {}", m.fault().as_str());
        }
        if let Some(p) = m.fault_probability() {
            let _ = write!(s, ", fault_probability: {p:e}");
        }
        if let Some(f) = m.ftti_s() {
            let _ = write!(s, ", ftti_s: {f}");
        }
        let _ = writeln!(s, " }}");
    }
    let kept: Vec<usize> = (0..spec.tests().len())
        .filter(|&i| keep.get(i).copied().unwrap_or(false))
        .collect();
    if kept.is_empty() {
        let _ = writeln!(s, "tests: []");
        return s;
    }
    let _ = writeln!(s, "tests:");
    for i in kept {
        let t = &spec.tests()[i];
        let name = |id| quoted(spec.module(id).name());
        let _ = write!(s, "  - {{ name: {}, ", quoted(t.name()));
        match t.direction() {
            Direction::OneWay { tester, tested } => {
                let _ = write!(s, "tester: {}, tested: {}", name(tester), name(tested));
            }
            Direction::Symmetric { a, b } => {
                let _ = write!(s, "between: [{}, {}]", name(a), name(b));
            }
        }
        if t.lag() != 0 {
            let _ = write!(s, ", lag: {}", t.lag());
        }
        if t.instances() != super::Instances::Tested {
            let _ = write!(s, ", instances: {}", t.instances().as_str());
        }
        if let Some(k) = t.kind() {
            let _ = write!(s, ", kind: {}", k.as_str());
        }
        let _ = write!(s, ", cost: {}", t.cost());
        if t.required() || required.get(i).copied().unwrap_or(false) {
            let _ = write!(s, ", required: true");
        }
        let _ = writeln!(s, " }}");
    }
    s
}
