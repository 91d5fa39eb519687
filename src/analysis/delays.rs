//! When each fault is known (docs/theory.md §15): the detection and
//! identification delays of every module over the windows the monitor
//! evaluates, against its fault-tolerant time interval.

use rayon::prelude::*;

use super::error::AnalysisError;
use super::load::LoadedSpec;
use crate::error::InputError;
use crate::graph::{DiagGraph, NodeId};
use crate::unroll::windows::{Alignment, WindowSet, WindowSettings};

/// The delays question's settings.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DelaysJob {
    /// The bound `K` (default: kappa over the windows).
    pub bound: Option<usize>,
    /// Which windows the monitor evaluates.
    pub windows: WindowSettings,
    /// The design's tests (one flag per candidate); `None`: every
    /// candidate.
    pub selection: Option<Vec<bool>>,
}

/// Whether a module's identification fits its budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// The module's fault-tolerant time interval.
    pub ftti_s: f64,
    /// The reaction time after the decision (the spec's
    /// `monitor.reaction_s`, 0 when absent).
    pub reaction_s: f64,
    /// `ftti - (identification delay + reaction)`; negative when it
    /// misses (`None` when the module is never identified).
    pub margin_s: Option<f64>,
    /// The margin as a share of the FTTI, in percent.
    pub margin_percent: Option<f64>,
    /// Identification delay plus reaction fits the FTTI.
    pub passes: bool,
}

/// One module's delays.
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleDelay {
    /// The module.
    pub module: String,
    /// Its period (`None` for a static module).
    pub period_s: Option<f64>,
    /// Worst detection delay over its executions in one hyperperiod
    /// (`None`: never certainly detected in some case, or not timed).
    pub detection_s: Option<f64>,
    /// Worst identification delay (`None`: never, or not timed).
    pub identification_s: Option<f64>,
    /// The execution where the worst identification delay occurs (or one
    /// that is never identified).
    pub worst_execution: Option<String>,
    /// The window that settles that execution (its offset).
    pub worst_window_offset_s: Option<f64>,
    /// Why a delay is missing, in words.
    pub never_reason: Option<String>,
    /// The budget, when the module has an FTTI.
    pub budget: Option<Budget>,
}

/// The delays answer.
#[derive(Clone, Debug, PartialEq)]
pub struct DelaysRun {
    /// Which windows the monitor evaluates.
    pub alignment: Alignment,
    /// The bound `K`.
    pub bound: usize,
    /// kappa over the windows.
    pub kappa: usize,
    /// Windows evaluated.
    pub windows: usize,
    /// The window length `W`.
    pub window_s: Option<f64>,
    /// The reaction time (`monitor.reaction_s`), when the spec gives it.
    pub reaction_s: Option<f64>,
    /// The monitor's schedule used (rate, phase), with `Alignment::Monitor`.
    pub monitor: Option<(f64, Option<f64>)>,
    /// One row per module, in spec order.
    pub modules: Vec<ModuleDelay>,
}

impl DelaysRun {
    /// Every module with an FTTI meets it.
    pub fn passes(&self) -> bool {
        self.modules
            .iter()
            .all(|m| m.budget.is_none_or(|b| b.passes))
    }
}

/// Nodes of `g` with at least `need` ancestors (nodes with a path of test
/// edges to them), by a breadth-first search back along testers that stops
/// once `need` are found.
fn ancestors_at_least(g: &DiagGraph, need: usize) -> Vec<bool> {
    (0..g.node_count())
        .into_par_iter()
        .map(|i| {
            if need == 0 {
                return true;
            }
            let mut seen = std::collections::HashSet::new();
            seen.insert(i as u32);
            let mut queue = std::collections::VecDeque::from([i as u32]);
            while let Some(v) = queue.pop_front() {
                for &t in g.testers(NodeId(v)) {
                    if seen.insert(t) {
                        if seen.len() > need {
                            return true;
                        }
                        queue.push_back(t);
                    }
                }
            }
            false
        })
        .collect()
}

/// Per canonical execution (module, index modulo its executions per
/// hyperperiod): the least detection and identification delays over the
/// windows that hold it, and the window of the latter.
#[derive(Clone, Copy, Debug, Default)]
struct Best {
    detection: Option<f64>,
    identification: Option<(f64, f64)>,
    /// The least `kappa_v` over the windows that hold it.
    least_local: Option<usize>,
}

/// One execution in one window: its module, its index modulo the
/// module's executions per hyperperiod, the delay to the window's end,
/// whether it is certainly detected there, and its own kappa there.
type Sighting = (usize, u64, f64, bool, usize);

/// The delays of every module under bound `K` (docs/theory.md §15).
pub fn delays_job(loaded: &LoadedSpec, job: &DelaysJob) -> Result<DelaysRun, AnalysisError> {
    let spec = loaded.spec();
    let alignment = job.windows.resolve(Some(spec))?;
    if let (Alignment::Monitor, Some(m)) = (alignment, spec.monitor()) {
        if m.phase_s().is_none() {
            return Err(InputError::whole(
                "monitor",
                "the monitor's phase is not fixed, and decision delays depend on it",
            )
            .with_hint("set `monitor.phase_s` (kappa with `monitor: { rate_hz }` reports the best phase), or use `alignment` = every for a monitor that evaluates every window")
            .into());
        }
    }
    let set: WindowSet = crate::unroll::windows::windows(
        spec,
        &loaded.limits(),
        loaded.source().origin(),
        &job.windows,
    )?;
    let st = super::windows::steady_state(&set, job.selection.as_deref())?;
    let kappa = st.kappa();
    let bound = job.bound.unwrap_or(kappa);
    super::risk::check_bound(bound, &set)?;
    let w = set.window_s.unwrap_or(0.0);
    let h = set.hyperperiod_s;
    // Executions per hyperperiod of each rated module.
    let per_h: Vec<Option<u64>> = spec
        .modules()
        .iter()
        .map(|m| match (m.rate_hz(), h) {
            (Some(r), Some(h)) => Some((r * h).round().max(1.0) as u64),
            _ => None,
        })
        .collect();
    let per_window: Vec<Vec<Sighting>> = set
        .windows
        .par_iter()
        .map(|win| {
            let g = match &job.selection {
                Some(sel) => win.unrolled.design_graph(sel),
                None => win.unrolled.graph().clone(),
            };
            let local = crate::kappa::local::local_kappas(&g);
            let detected = ancestors_at_least(&g, bound);
            win.unrolled
                .nodes()
                .iter()
                .enumerate()
                .filter_map(|(i, n)| {
                    let t = n.time_s?;
                    let m = n.module.index();
                    let count = per_h[m]?;
                    let delay = (win.offset_s + w - t).max(0.0);
                    Some((
                        m,
                        u64::from(n.index) % count,
                        delay,
                        detected[i],
                        local[i].kappa,
                    ))
                })
                .collect()
        })
        .collect();
    let mut best: std::collections::BTreeMap<(usize, u64), Best> = Default::default();
    for (wi, rows) in per_window.iter().enumerate() {
        let offset = set.windows[wi].offset_s;
        for &(m, k, delay, detected, local) in rows {
            let b = best.entry((m, k)).or_default();
            b.least_local = Some(b.least_local.map_or(local, |x| x.min(local)));
            if detected && b.detection.is_none_or(|d| delay < d) {
                b.detection = Some(delay);
            }
            if local >= bound && b.identification.is_none_or(|(d, _)| delay < d) {
                b.identification = Some((delay, offset));
            }
        }
    }
    let reaction = spec.reaction_s();
    let modules = spec
        .modules()
        .iter()
        .enumerate()
        .map(|(mi, m)| {
            let period = m.rate_hz().map(|r| 1.0 / r);
            let mut row = ModuleDelay {
                module: m.name().to_string(),
                period_s: period,
                detection_s: None,
                identification_s: None,
                worst_execution: None,
                worst_window_offset_s: None,
                never_reason: None,
                budget: None,
            };
            if per_h[mi].is_none() {
                row.never_reason = Some(
                    "a static module runs once, with no execution time to measure a delay from"
                        .into(),
                );
            } else if m.fault() == crate::spec::FaultKind::Persistent {
                row.never_reason = Some(
                    "a persistent module is one node per window, with no execution time to measure a delay from"
                        .into(),
                );
            } else {
                let count = per_h[mi].unwrap_or(0);
                fill_module(&mut row, mi, count, m.name(), &best, bound);
            }
            row.budget = m.ftti_s().map(|f| {
                let r = reaction.unwrap_or(0.0);
                let margin = row.identification_s.map(|d| f - (d + r));
                Budget {
                    ftti_s: f,
                    reaction_s: r,
                    margin_s: margin,
                    margin_percent: margin.map(|x| 100.0 * x / f),
                    passes: margin.is_some_and(|x| x >= -1e-9),
                }
            });
            row
        })
        .collect();
    Ok(DelaysRun {
        alignment,
        bound,
        kappa,
        windows: set.windows.len(),
        window_s: set.window_s,
        reaction_s: reaction,
        monitor: spec
            .monitor()
            .filter(|_| alignment == Alignment::Monitor)
            .map(|m| (m.rate_hz(), m.phase_s())),
        modules,
    })
}

/// A module's row from its executions' best delays: the worst over them.
fn fill_module(
    row: &mut ModuleDelay,
    mi: usize,
    count: u64,
    name: &str,
    best: &std::collections::BTreeMap<(usize, u64), Best>,
    bound: usize,
) {
    // Every execution of one hyperperiod; one that no evaluated window
    // holds is never decided.
    let unseen = Best::default();
    let held: Vec<(u64, &Best)> = (0..count)
        .map(|k| (k, best.get(&(mi, k)).unwrap_or(&unseen)))
        .collect();
    if let Some((k, _)) = held.iter().find(|(_, b)| b.least_local.is_none()) {
        row.worst_execution = Some(format!("{name}@{k}"));
        row.never_reason = Some(format!(
            "{name}@{k} lies in no window the monitor evaluates, so it is never tested"
        ));
        return;
    }
    let mine: Vec<(&u64, &Best)> = held.iter().map(|(k, b)| (k, *b)).collect();
    let never_id = mine.iter().find(|(_, b)| b.identification.is_none());
    let never_det = mine.iter().find(|(_, b)| b.detection.is_none());
    if let Some((k, b)) = never_id {
        row.worst_execution = Some(format!("{name}@{k}"));
        row.never_reason = Some(format!(
            "{name}@{k} is settled in no window that holds it: its own kappa is at most {} there, below the bound {bound}",
            b.least_local.unwrap_or(0)
        ));
    } else if let Some((k, (d, off))) = mine
        .iter()
        .filter_map(|(k, b)| b.identification.map(|x| (*k, x)))
        .max_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
    {
        row.identification_s = Some(round9(d));
        row.worst_execution = Some(format!("{name}@{k}"));
        row.worst_window_offset_s = Some(off);
    }
    match never_det {
        Some((k, _)) => {
            let why = format!(
                "{name}@{k} and its ancestors number at most {bound} in every window that holds it, so {bound} faults including it can leave every test passing"
            );
            row.never_reason = Some(match row.never_reason.take() {
                Some(r) => format!("{r}; {why}"),
                None => why,
            });
        }
        None => {
            row.detection_s = mine
                .iter()
                .filter_map(|(_, b)| b.detection)
                .max_by(f64::total_cmp)
                .map(round9);
        }
    }
}

fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// The policy `--max-delay` plans under, in words.
pub const DEADLINE_POLICY: &str = "each execution of a module with `ftti_s` is decided in the last evaluated window that ends by its deadline (its time plus the FTTI minus the reaction time): one local-diagnosability requirement per execution. The design is the cheapest meeting that policy; a design deciding some executions in earlier windows instead could be cheaper";

/// The requirements of [`DEADLINE_POLICY`] over `windows` (each with its
/// offset): for every execution of a module with an FTTI, the last window
/// that holds it and ends by its deadline, as `(window index, node)`. An
/// input error names an execution no window decides in time.
pub fn deadline_requirements(
    spec: &crate::spec::Spec,
    windows: &[(f64, &crate::unroll::UnrolledGraph)],
    window_s: f64,
    hyperperiod_s: Option<f64>,
) -> Result<Vec<(usize, NodeId)>, AnalysisError> {
    let reaction = spec.reaction_s().unwrap_or(0.0);
    // (module, canonical index) -> (delay, window, node)
    let mut last: std::collections::BTreeMap<(usize, u64), (f64, usize, NodeId)> =
        Default::default();
    let mut seen: std::collections::BTreeSet<(usize, u64)> = Default::default();
    for (wi, (offset, u)) in windows.iter().enumerate() {
        for (i, n) in u.nodes().iter().enumerate() {
            let m = spec.module(n.module);
            let (Some(t), Some(f), Some(r)) = (n.time_s, m.ftti_s(), m.rate_hz()) else {
                continue;
            };
            if m.fault() == crate::spec::FaultKind::Persistent {
                continue;
            }
            let key = match hyperperiod_s {
                Some(h) => (
                    n.module.index(),
                    u64::from(n.index) % ((r * h).round().max(1.0) as u64),
                ),
                None => (n.module.index(), u64::from(n.index)),
            };
            seen.insert(key);
            let delay = offset + window_s - t;
            if delay <= f - reaction + 1e-9 && last.get(&key).is_none_or(|x| delay > x.0) {
                last.insert(key, (delay, wi, NodeId(i as u32)));
            }
        }
    }
    if let Some(&(m, k)) = seen.iter().find(|key| !last.contains_key(key)) {
        let module = &spec.modules()[m];
        return Err(InputError::whole(
            "max_delay",
            format!(
                "{}@{k} is in no evaluated window that ends by its deadline ({} s FTTI, {} s reaction)",
                module.name(),
                module.ftti_s().unwrap_or(0.0),
                reaction
            ),
        )
        .with_hint("a longer FTTI, a shorter reaction, or a monitor that evaluates more often")
        .into());
    }
    Ok(last.into_values().map(|(_, w, v)| (w, v)).collect())
}
