//! Specs that are valid but suspicious: warnings with the spec line they
//! point at, computed once when a spec is loaded and shown by every command.

use serde::Serialize;

use crate::graph::NodeId;
use crate::spec::{Direction, FaultKind, Instances, Spec};
use crate::unroll::UnrolledGraph;

/// A window longer than this many seconds is worth a second look: typical
/// perception windows are a fraction of a second to a few seconds.
pub const LONG_WINDOW_S: f64 = 60.0;

/// One warning about a valid spec.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
pub struct SpecWarning {
    /// The spec file.
    pub file: String,
    /// The line it concerns (1-based; 0 when it concerns the whole spec).
    pub line: usize,
    /// What looks wrong.
    pub message: String,
    /// What to do about it.
    pub hint: String,
}

impl std::fmt::Display for SpecWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(
                f,
                "{}:{}: {} ({})",
                self.file, self.line, self.message, self.hint
            )
        } else {
            write!(f, "{}: {} ({})", self.file, self.message, self.hint)
        }
    }
}

/// The warnings for `spec` unrolled as `u`, in spec order.
pub fn spec_warnings(spec: &Spec, u: &UnrolledGraph, file: &str) -> Vec<SpecWarning> {
    let warn = |line: usize, message: String, hint: &str| SpecWarning {
        file: file.to_string(),
        line,
        message,
        hint: hint.to_string(),
    };
    let mut out = Vec::new();
    out.extend(ftti_warnings(spec).map(|(l, m, h)| warn(l, m, h)));
    out.extend(long_window(spec, u).map(|(l, m, h)| warn(l, m, h)));
    out.extend(untested_modules(spec, u).map(|(l, m, h)| warn(l, m, h)));
    out.extend(test_warnings(spec, u).map(|(l, m, h)| warn(l, m, h)));
    out
}

/// One warning before the file is named: line, message, hint.
type Found = (usize, String, &'static str);

/// An FTTI shorter than the module's own period cannot be met: the next
/// execution, and with it the next test, comes later.
fn ftti_warnings(spec: &Spec) -> impl Iterator<Item = Found> + '_ {
    spec.modules().iter().filter_map(|m| {
        let (f, r) = (m.ftti_s()?, m.rate_hz()?);
        (f < 1.0 / r).then(|| {
            (
                m.line(),
                format!(
                    "module `{}`: `ftti_s` {f} s is shorter than its period {} s",
                    m.name(),
                    1.0 / r
                ),
                "no monitor can decide about an execution before the tests that follow it run; check the FTTI's unit, or run the module faster",
            )
        })
    })
}

/// A window of many seconds usually means a period typed as a rate.
fn long_window(spec: &Spec, u: &UnrolledGraph) -> Option<Found> {
    let w = u.window_s().filter(|&w| w > LONG_WINDOW_S)?;
    let m = spec
        .modules()
        .iter()
        .filter(|m| m.rate_hz().is_some())
        .min_by(|a, b| {
            a.rate_hz()
                .unwrap_or(0.0)
                .total_cmp(&b.rate_hz().unwrap_or(0.0))
        })?;
    Some((
        m.line(),
        format!(
            "the window is {w} s long ({} executions): module `{}` runs at {} Hz",
            u.graph().node_count(),
            m.name(),
            m.rate_hz().unwrap_or(0.0)
        ),
        "`rate_hz` is a rate in Hz; was a period typed as a rate? (a 200 ms period is `rate_hz: 5`)",
    ))
}

/// Modules that nothing tests.
fn untested_modules<'s>(spec: &'s Spec, u: &UnrolledGraph) -> impl Iterator<Item = Found> + 's {
    // By node, not by edge: a million-execution window has millions of
    // edges, and the tested end of each is a lookup elsewhere in memory.
    let mut tested = vec![false; spec.modules().len()];
    for (v, node) in u.nodes().iter().enumerate() {
        if !u.graph().testers(NodeId(v as u32)).is_empty() {
            tested[node.module.index()] = true;
        }
    }
    spec.modules()
        .iter()
        .zip(tested)
        .filter(|(_, seen)| !seen)
        .map(|(m, _)| {
            (
                m.line(),
                format!("module `{}` is tested by no candidate test", m.name()),
                "its faults can never be detected; add a test with it as `tested` or in `between`",
            )
        })
}

/// Per test: `instances: tester` beside a static module (where it changes
/// nothing), tests without instances, and one-way same-time tests whose
/// tester always runs before the execution it checks.
fn test_warnings(spec: &Spec, u: &UnrolledGraph) -> impl Iterator<Item = Found> {
    let mut out = Vec::new();
    let persistent = |m| spec.module(m).fault() == FaultKind::Persistent;
    // The tests the "tester runs first" warning applies to.
    let watched: Vec<bool> = spec
        .tests()
        .iter()
        .map(|t| match t.direction() {
            Direction::OneWay { tester, tested } => {
                t.instances() == Instances::Tested
                    && t.lag() == 0
                    && !persistent(tester)
                    && !persistent(tested)
            }
            Direction::Symmetric { .. } => false,
        })
        .collect();
    let instances = u.edges_per_test();
    let early = all_early(u, &watched);
    for (k, t) in spec.tests().iter().enumerate() {
        let (p, q) = match t.direction() {
            Direction::OneWay { tester, tested } => (tester, tested),
            Direction::Symmetric { a, b } => (a, b),
        };
        let fixed = [p, q]
            .into_iter()
            .find(|&m| spec.module(m).rate_hz().is_none());
        if let (Instances::Tester, Some(m)) = (t.instances(), fixed) {
            out.push((
                t.line(),
                format!(
                    "test `{}`: `instances: tester` changes nothing, because module `{}` is static: a static module is one node, so the test has one instance per execution of the other module whichever side its instances sit on",
                    t.name(),
                    spec.module(m).name()
                ),
                "remove `instances: tester`, or give the static module a rate (docs/spec.md, Where instances sit)",
            ));
        }
        if persistent(p) || persistent(q) {
            // At module granularity a self-test vanishes by design (it
            // catches intermittent faults only) and times are per module.
            continue;
        }
        if instances[k] == 0 {
            out.push((
                t.line(),
                format!(
                    "test `{}` has no instance in the window{}",
                    t.name(),
                    if t.lag() > 0 {
                        format!(" (lag {} is more steps than the window allows)", t.lag())
                    } else {
                        String::new()
                    }
                ),
                "lengthen the window (--steps), lower the lag, or remove the test",
            ));
            continue;
        }
        if watched[k] && early[k] {
            out.push((
                t.line(),
                format!(
                    "test `{}`: in all {} instances the tester runs before the execution it checks",
                    t.name(),
                    instances[k]
                ),
                "if the tester checks the input it used, write `instances: tester`",
            ));
        }
    }
    out.into_iter()
}

/// For each watched test, whether the tester runs before the execution it
/// checks in every one of its edges (`false` for a test not watched). Some
/// early instances are what a slower tester checking a faster module
/// means; all of them early is a phase that pairs every check with an
/// output produced after the tester ran. An edge's times are read only
/// while one of its tests is still early in every edge seen: a
/// million-execution window has millions of edges, and a lookup of the
/// tested execution's time each is a cache miss.
fn all_early(u: &UnrolledGraph, watched: &[bool]) -> Vec<bool> {
    let nodes = u.nodes();
    let mut early = watched.to_vec();
    let mut open = early.iter().filter(|&&e| e).count();
    for (e, &(a, b)) in u.graph().edges().iter().enumerate() {
        if open == 0 {
            break;
        }
        let tests = u.edge_tests(e);
        if !tests.iter().any(|t| early[t.index()]) {
            continue;
        }
        let before = match (nodes[a as usize].time_s, nodes[b as usize].time_s) {
            (Some(ta), Some(tb)) => ta + 1e-9 < tb,
            _ => false,
        };
        if !before {
            for t in tests {
                if std::mem::replace(&mut early[t.index()], false) {
                    open -= 1;
                }
            }
        }
    }
    early
}

#[cfg(test)]
mod tests {
    use crate::analysis::warnings::all_early;
    use crate::limits::Limits;
    use crate::spec::Spec;
    use crate::unroll::unroll;

    /// A spec of rated modules (5 to 30 Hz, phases) and one-way or
    /// symmetric tests with lags, as YAML.
    fn spec(modules: &[(u8, u8)], steps: u8, tests: &[(usize, usize, bool, u8)]) -> Spec {
        let hz = [5.0, 10.0, 20.0, 30.0];
        let mut y = format!("name: w\nwindow: {{ steps: {steps} }}\nmodules:\n");
        for (i, &(r, ph)) in modules.iter().enumerate() {
            let rate = hz[r as usize];
            let phase = f64::from(ph) / 4.0 / rate;
            y += &format!("  - {{ name: m{i}, rate_hz: {rate}, phase_s: {phase} }}\n");
        }
        y += "tests:\n";
        for (k, &(a, b, sym, lag)) in tests.iter().enumerate() {
            let (a, b) = (a % modules.len(), b % modules.len());
            let lag = if a == b { lag.max(1) } else { lag };
            let dir = if sym {
                format!("between: [m{a}, m{b}]")
            } else {
                format!("tester: m{a}, tested: m{b}")
            };
            y += &format!("  - {{ name: t{k}, {dir}, lag: {lag} }}\n");
        }
        Spec::from_yaml_str(&y, "w.yaml").unwrap()
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        /// The early check that skips settled tests' edges answers as the
        /// definition does, edge by edge over each test's edges.
        #[test]
        fn early_tests_are_those_whose_every_edge_is_early(
            modules in proptest::collection::vec((0u8..4, 0u8..4), 1..5),
            steps in 1u8..5,
            tests in proptest::collection::vec(
                (0usize..5, 0usize..5, proptest::bool::ANY, 0u8..3),
                0..9,
            ),
            watch in proptest::collection::vec(proptest::bool::ANY, 9),
        ) {
            let s = spec(&modules, steps, &tests);
            let u = unroll(&s, &Limits::default(), "w.yaml").unwrap();
            let watched = &watch[..u.test_count()];
            let fast = all_early(&u, watched);
            let nodes = u.nodes();
            let edges = u.graph().edges();
            for (k, es) in u.test_edges().iter().enumerate() {
                let every = es.iter().all(|&e| {
                    let (a, b) = edges[e as usize];
                    let (ta, tb) = (nodes[a as usize].time_s, nodes[b as usize].time_s);
                    ta.zip(tb).is_some_and(|(ta, tb)| ta + 1e-9 < tb)
                });
                proptest::prop_assert_eq!(fast[k], watched[k] && every, "test {}", k);
                proptest::prop_assert_eq!(u.edges_per_test()[k], es.len());
            }
        }
    }
}
