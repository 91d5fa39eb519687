//! Specs that are valid but suspicious: warnings with the spec line they
//! point at, computed once when a spec is loaded and shown by every command.

use serde::Serialize;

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
    let mut tested = vec![false; spec.modules().len()];
    for &(_, v) in u.graph().edges() {
        tested[u.nodes()[v as usize].module.index()] = true;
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
    let (instances, early) = instances_and_early(u);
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
        let persistent = |m| spec.module(m).fault() == FaultKind::Persistent;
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
        if matches!(t.direction(), Direction::OneWay { .. })
            && t.instances() == Instances::Tested
            && t.lag() == 0
            && early[k]
        {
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

/// Per test, its edges in the window, and whether the tester runs before
/// the execution it checks in every one of them. Some early instances are
/// what a slower tester checking a faster module means; all of them early
/// is a phase that pairs every check with an output produced after the
/// tester ran. One pass over the edges, without a list per test (a
/// million-execution window has millions).
fn instances_and_early(u: &UnrolledGraph) -> (Vec<usize>, Vec<bool>) {
    let nodes = u.nodes();
    let mut count = vec![0usize; u.test_count()];
    let mut early = vec![true; u.test_count()];
    for (e, &(a, b)) in u.graph().edges().iter().enumerate() {
        let before = match (nodes[a as usize].time_s, nodes[b as usize].time_s) {
            (Some(ta), Some(tb)) => ta + 1e-9 < tb,
            _ => false,
        };
        for t in u.edge_tests(e) {
            count[t.index()] += 1;
            early[t.index()] &= before;
        }
    }
    (count, early)
}
