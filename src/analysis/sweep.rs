//! kappa against the window length, for the full candidates and a design.

use super::error::{AnalysisError, Progress, ProgressFn};
use crate::error::{InputError, Raise, Setting};
use crate::kappa::{kappa_with, KappaAnswer, KappaError, Method};
use crate::limits::Limits;
use crate::spec::{Spec, Window};
use crate::unroll::{unroll, UnrolledGraph};

/// Most window lengths one sweep evaluates.
pub const MAX_SWEEP: u64 = 10_000;

/// What a sweep computes at each window length.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSettings<'a> {
    /// The engine for the full candidate set.
    pub method: Method,
    /// A design (one flag per candidate test) whose kappa is also computed.
    pub design: Option<&'a [bool]>,
    /// Stop (without error) before a window with more nodes than this.
    pub stop_above_nodes: Option<usize>,
    /// Which windows each length answers for: every figure is the least
    /// over them (`None` or `Alignment::Start`: the start-up window).
    pub windows: Option<crate::unroll::windows::WindowSettings>,
}

/// kappa at one window length.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// Window length in steps of the slowest module.
    pub steps: u64,
    /// Window length in seconds (`None` when every module is static).
    pub window_s: Option<f64>,
    /// Nodes of the unrolled graph.
    pub nodes: usize,
    /// Edges with every candidate test.
    pub edges: usize,
    /// kappa with every candidate test.
    pub answer: KappaAnswer,
    /// kappa of the design's tests, when a design was given.
    pub design_kappa: Option<usize>,
}

fn kappa_input_error(e: KappaError) -> AnalysisError {
    match e {
        KappaError::Hakimi(h) => AnalysisError::Input(
            InputError::whole("`method` = hakimi", h.to_string())
                .with_hint("the reference is exponential; `method` = flow is exact and polynomial"),
        ),
        KappaError::Empty => AnalysisError::Input(InputError::whole("input", e.to_string())),
    }
}

/// kappa by `method`, with engine refusals as input errors.
pub(crate) fn answer(
    g: &crate::graph::DiagGraph,
    method: Method,
) -> Result<KappaAnswer, AnalysisError> {
    kappa_with(g, method).map_err(kappa_input_error)
}

/// Checks a sweep's size before any work: at most [`MAX_SWEEP`] lengths,
/// the largest window within the limits, and at most ten times the node
/// limit visited over the whole sweep, so a long range fails fast.
fn check_sweep(
    spec: &Spec,
    origin: &str,
    limits: &Limits,
    lo: u64,
    hi: u64,
) -> Result<(), AnalysisError> {
    if lo == 0 || lo > hi {
        return Err(InputError::whole(
            "sweep_steps",
            format!("{lo}..{hi} is not a range of window lengths"),
        )
        .with_hint("write A..B with whole numbers 1 <= A <= B, e.g. 1..5")
        .into());
    }
    let count = hi - lo + 1;
    if count > MAX_SWEEP {
        return Err(InputError::limit(
            "sweep_steps",
            "window lengths",
            count as u128,
            MAX_SWEEP as u128,
            Raise::Advice("sweep in several smaller ranges"),
        )
        .into());
    }
    let largest = unroll(&spec.with_window(Window::Steps(hi))?, limits, origin)?;
    let budget = 10 * limits.nodes() as u128;
    let estimate = largest.graph().node_count() as u128 * count as u128 / 2;
    if estimate > budget {
        return Err(InputError::limit(
            "sweep_steps",
            "nodes over the whole sweep",
            estimate,
            budget,
            Raise::By(Setting::MaxNodes),
        )
        .with_hint(
            "sweep a shorter range, or raise `max_nodes` (the sweep may visit ten times that)",
        )
        .into());
    }
    Ok(())
}

/// kappa for each window length `lo..=hi` (in steps).
pub fn window_sweep(
    spec: &Spec,
    origin: &str,
    limits: &Limits,
    (lo, hi): (u64, u64),
    options: &SweepSettings<'_>,
    progress: ProgressFn<'_>,
) -> Result<Vec<SweepPoint>, AnalysisError> {
    check_sweep(spec, origin, limits, lo, hi)?;
    let mut points = Vec::new();
    let over_windows = match &options.windows {
        Some(ws) => ws.resolve(Some(spec))? != crate::unroll::windows::Alignment::Start,
        None => false,
    };
    if over_windows && options.method != Method::Flow {
        return Err(InputError::whole(
            "method",
            format!(
                "`method` = {} answers for one window, and this sweep covers every window",
                options.method.as_str()
            ),
        )
        .with_hint("use `method` = flow, or `alignment` = start for the start-up window alone")
        .into());
    }
    for steps in lo..=hi {
        let s = spec.with_window(Window::Steps(steps))?;
        let u: UnrolledGraph = unroll(&s, limits, origin)?;
        let g = u.graph();
        if options.stop_above_nodes.is_some_and(|m| g.node_count() > m) {
            break;
        }
        if let (true, Some(ws)) = (over_windows, &options.windows) {
            let set = match crate::unroll::windows::windows(&s, limits, origin, ws) {
                Ok(set) => set,
                // The report's sweep stops where the windows get too many.
                Err(_) if options.stop_above_nodes.is_some() => break,
                Err(e) => return Err(e.into()),
            };
            let st = super::windows::steady_state(&set, None)?;
            let design_kappa = match options.design {
                Some(sel) => Some(super::windows::steady_state(&set, Some(sel))?.kappa()),
                None => None,
            };
            let worst = st.worst_window();
            points.push(SweepPoint {
                steps,
                window_s: u.window_s(),
                nodes: worst.nodes,
                edges: worst.edges,
                answer: KappaAnswer::Flow(worst.kappa.clone()),
                design_kappa,
            });
            progress(Progress {
                step: "window sweep",
                done: steps - lo + 1,
                total: hi - lo + 1,
            });
            continue;
        }
        let answer = answer(g, options.method)?;
        let design_kappa = match options.design {
            Some(sel) => Some(answer_exact(&u.design_graph(sel))?),
            None => None,
        };
        points.push(SweepPoint {
            steps,
            window_s: u.window_s(),
            nodes: g.node_count(),
            edges: g.edge_count(),
            answer,
            design_kappa,
        });
        progress(Progress {
            step: "window sweep",
            done: steps - lo + 1,
            total: hi - lo + 1,
        });
    }
    Ok(points)
}

fn answer_exact(g: &crate::graph::DiagGraph) -> Result<usize, AnalysisError> {
    Ok(super::certify::certified_kappa(g)?.kappa())
}
