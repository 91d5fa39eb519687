//! kappa over the windows a running monitor evaluates (docs/theory.md
//! §13): every window's kappa, the least of them, and where it occurs.

use rayon::prelude::*;

use super::error::AnalysisError;
use super::load::Loaded;
use crate::kappa::Kappa;
use crate::unroll::windows::{windows, Alignment, MonitorSchedule, WindowSet, WindowSettings};

/// One window's kappa.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowKappa {
    /// The window is `[offset_s, offset_s + W)`, modulo the hyperperiod.
    pub offset_s: f64,
    /// Nodes of the window's graph.
    pub nodes: usize,
    /// Edges of the window's graph.
    pub edges: usize,
    /// Its kappa, with its witness pair (named by global execution).
    pub kappa: Kappa,
    /// The executions whose few testers limit kappa in this window (the
    /// witness's set `S`), by name.
    pub limiting: Vec<String>,
    /// Their testers from outside `S` in this window, by name.
    pub boundary: Vec<String>,
}

/// kappa of a graph (the candidates, or a design) in every window of a
/// [`WindowSet`].
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyState {
    /// Which windows.
    pub alignment: Alignment,
    /// The hyperperiod in seconds (`None` when every module is static).
    pub hyperperiod_s: Option<f64>,
    /// Every window's kappa, in increasing offset (the first is the
    /// start-up window).
    pub per_window: Vec<WindowKappa>,
    /// The index of the first window with the least kappa.
    pub worst: usize,
    /// kappa of the start-up window `[0, W)` (one of the windows, or
    /// computed beside them when the monitor never evaluates it).
    pub start: usize,
    /// The monitor's schedule, with `Alignment::Monitor`.
    pub monitor: Option<MonitorSchedule>,
    /// With a monitor schedule that has no phase: the phase that gives the
    /// highest kappa.
    pub best_phase: Option<BestPhase>,
    /// Windows left out because they hold no execution.
    pub empty_windows: usize,
    /// When the figure rests on executions that coincide exactly: what a
    /// microsecond of jitter gives ([`jitter_check`]; filled in by the
    /// answers that run it).
    pub jitter: Option<JitterCheck>,
}

/// The monitor phase that maximises kappa (docs/theory.md §13).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BestPhase {
    /// The phase: the middle of the interval of phases that give
    /// [`BestPhase::kappa`], so that timing jitter up to
    /// [`BestPhase::tolerance_s`] either way keeps it.
    pub phase_s: f64,
    /// kappa of the monitor's windows at that phase.
    pub kappa: usize,
    /// Half the width of the interval of phases around `phase_s` with the
    /// same windows.
    pub tolerance_s: f64,
    /// Phases repeat modulo this (the greatest common divisor of the
    /// monitor's period and the hyperperiod).
    pub modulo_s: f64,
}

impl SteadyState {
    /// The least kappa over the windows: what a monitor that evaluates
    /// any of them can rely on.
    pub fn kappa(&self) -> usize {
        self.per_window[self.worst].kappa.kappa()
    }
    /// The worst window.
    pub fn worst_window(&self) -> &WindowKappa {
        &self.per_window[self.worst]
    }
    /// kappa of the start-up window `[0, W)`.
    pub fn start_kappa(&self) -> usize {
        self.start
    }
}

/// kappa in every window of `set`, of the graph each window's candidates
/// give (`selection`: the tests switched on; `None` = every candidate).
/// Windows are independent, so they run in parallel; the result does not
/// depend on the thread count. Every witness is checked before it is
/// returned.
pub fn steady_state(
    set: &WindowSet,
    selection: Option<&[bool]>,
) -> Result<SteadyState, AnalysisError> {
    let per_window: Vec<WindowKappa> = set
        .windows
        .par_iter()
        .map(|w| {
            let g = match selection {
                Some(sel) => w.unrolled.design_graph(sel),
                None => w.unrolled.graph().clone(),
            };
            let k = super::certify::certified_kappa(&g)?;
            let names = |s: &[crate::graph::NodeId]| {
                s.iter().map(|&v| g.name(v).to_string()).collect::<Vec<_>>()
            };
            Ok(WindowKappa {
                offset_s: w.offset_s,
                nodes: g.node_count(),
                edges: g.edge_count(),
                limiting: names(k.witness().set()),
                boundary: names(k.witness().boundary()),
                kappa: k,
            })
        })
        .collect::<Result<_, AnalysisError>>()?;
    let worst = (0..per_window.len())
        .min_by_key(|&i| (per_window[i].kappa.kappa(), i))
        .unwrap_or(0);
    let start = match &set.startup {
        // An empty start-up window constrains nothing; it is never the
        // higher figure.
        Some(w) if w.unrolled.graph().node_count() == 0 => per_window[worst].kappa.kappa(),
        Some(w) => {
            let g = match selection {
                Some(sel) => w.unrolled.design_graph(sel),
                None => w.unrolled.graph().clone(),
            };
            super::certify::certified_kappa(&g)?.kappa()
        }
        None => per_window[0].kappa.kappa(),
    };
    let best_phase = match (set.monitor, set.hyperperiod_s) {
        (Some(m), Some(h)) if m.phase_s.is_none() => {
            best_phase(&per_window, m, h, set.window_s.unwrap_or(0.0))
        }
        _ => None,
    };
    Ok(SteadyState {
        alignment: set.alignment,
        hyperperiod_s: set.hyperperiod_s,
        per_window,
        worst,
        start,
        monitor: set.monitor,
        best_phase,
        empty_windows: set.empty_windows,
        jitter: None,
    })
}

/// Most window look-ups the best-phase search makes (phases tried times
/// evaluations per cycle); beyond it the phase is not reported.
pub const BEST_PHASE_MAX_WORK: u128 = 50_000_000;

/// The monitor phase with the highest kappa, from the kappa of every
/// window (`per_window`, one per change point, sorted, offset 0 first).
///
/// A monitor with phase `p` evaluates the windows starting at
/// `p - W + j g` modulo `H`, where `g` is the greatest common divisor of
/// its period and `H`; so kappa depends on `p` modulo `g`, and changes only
/// where one of those starts crosses a change point `c`, that is at
/// `p = (c + W) mod g`. Between two consecutive crossings every start
/// stays inside one interval `(c_i, c_{i+1}]` of constant window graph.
pub fn best_phase(
    per_window: &[WindowKappa],
    m: MonitorSchedule,
    h: f64,
    w: f64,
) -> Option<BestPhase> {
    let eps = crate::unroll::TIME_EPS;
    let evaluations = m.evaluations_per_cycle.max(1);
    let g = h / evaluations as f64;
    if (per_window.len() as u128).saturating_mul(evaluations) > BEST_PHASE_MAX_WORK
        || per_window.is_empty()
    {
        return None;
    }
    let offsets: Vec<f64> = per_window.iter().map(|x| x.offset_s).collect();
    // The window graph at start `s`: that of the first change point at or
    // after `s` (modulo `h`).
    let window_of = |s: f64| -> usize {
        let s = s.rem_euclid(h);
        let i = offsets.partition_point(|&c| c < s - eps);
        if i == offsets.len() {
            0
        } else {
            i
        }
    };
    let mut crossings: Vec<f64> = offsets
        .iter()
        .map(|&c| {
            let p = (c + w).rem_euclid(g);
            if g - p < eps {
                0.0
            } else {
                p
            }
        })
        .collect();
    crossings.sort_by(f64::total_cmp);
    crossings.dedup_by(|a, b| (*a - *b).abs() < eps);
    let kappa_at = |p: f64| -> usize {
        (0..evaluations as u64)
            .map(|j| per_window[window_of(p - w + j as f64 * g)].kappa.kappa())
            .min()
            .unwrap_or(0)
    };
    // Each crossing `p_i` stands for the phases `(p_{i-1}, p_i]`.
    let mut best: Option<BestPhase> = None;
    for (i, &p) in crossings.iter().enumerate() {
        let prev = if i == 0 {
            crossings[crossings.len() - 1] - g
        } else {
            crossings[i - 1]
        };
        let k = kappa_at(p);
        let width = if crossings.len() == 1 { g } else { p - prev };
        let mid = (prev + width / 2.0).rem_euclid(g);
        // On the nanosecond grid, and still below `g` (rounding up to `g`
        // would be the phase 0 of the next cycle, refused as a phase).
        let mut phase = (mid * 1e9).round() / 1e9;
        if phase >= g {
            phase = ((phase - g).max(0.0) * 1e9).round() / 1e9;
        }
        let candidate = BestPhase {
            phase_s: phase,
            kappa: k,
            tolerance_s: width / 2.0,
            modulo_s: g,
        };
        best = match best {
            Some(b) if (b.kappa, b.tolerance_s) >= (k, width / 2.0) => Some(b),
            _ => Some(candidate),
        };
    }
    best
}

/// The windows of a loaded spec under `settings` (`None` for an edge
/// list, which has no schedule).
pub fn loaded_windows(
    loaded: &Loaded,
    settings: &WindowSettings,
) -> Result<Option<WindowSet>, AnalysisError> {
    let Some(spec) = loaded.spec() else {
        return Ok(None);
    };
    Ok(Some(windows(
        spec,
        &loaded.limits(),
        loaded.source().origin(),
        settings,
    )?))
}

/// Work above which an answer about the start-up window does not also
/// compute every window's kappa beside it: windows times the start-up
/// window's nodes.
pub const BESIDE_MAX_WORK: u128 = 500_000;

/// For an answer about the start-up window alone: every window's kappa
/// (the monitor's windows, for a spec with a `monitor:` block) beside it
/// (of the candidates, or of `selection`), so that the answer can
/// say what a running monitor gets. `None` for an edge list, or when it
/// would cost more than [`BESIDE_MAX_WORK`] or fails (too many windows):
/// the answer then says it was not computed.
pub fn every_window_beside(
    loaded: &Loaded,
    max_windows: usize,
    selection: Option<&[bool]>,
) -> Option<SteadyState> {
    let (spec, start) = loaded.spec_and_graph()?;
    let count = crate::unroll::windows::window_count(spec, max_windows)?;
    if (count as u128).saturating_mul(start.graph().node_count() as u128) > BESIDE_MAX_WORK {
        return None;
    }
    // The monitor's windows when the spec has a schedule, every window
    // otherwise: what a running monitor gets.
    let settings = WindowSettings {
        alignment: None,
        max_windows,
    };
    let set = loaded_windows(loaded, &settings).ok()??;
    let mut st = steady_state(&set, selection).ok()?;
    st.jitter = jitter_check(loaded, &settings, &set, &st, selection);
    Some(st)
}

/// The windows an answer covers: every window, or the monitor's (for a
/// spec with a schedule), `None` for the start-up window alone (and for an
/// edge list).
pub fn answer_windows(
    loaded: &Loaded,
    settings: &WindowSettings,
) -> Result<Option<WindowSet>, AnalysisError> {
    match settings.resolve(loaded.spec())? {
        Alignment::Every | Alignment::Monitor => loaded_windows(loaded, settings),
        Alignment::Start => Ok(None),
    }
}

/// The graph `kappa` answers for, and every window's kappa: over every
/// window (`set`), the worst window's graph and the windows themselves;
/// for the start-up window, its graph and every window's kappa beside it
/// when that is cheap ([`every_window_beside`]).
pub fn kappa_windows(
    loaded: &Loaded,
    set: Option<&WindowSet>,
    max_windows: usize,
) -> Result<(crate::graph::DiagGraph, Option<SteadyState>), AnalysisError> {
    Ok(match set {
        Some(set) => {
            let mut st = steady_state(set, None)?;
            st.jitter = jitter_check(loaded, &same_windows(set, max_windows), set, &st, None);
            let g = set.windows[st.worst].unrolled.graph().clone();
            (g, Some(st))
        }
        None => (
            loaded.graph().clone(),
            every_window_beside(loaded, max_windows, None),
        ),
    })
}

/// Validates a plan's design: over every window (`set`), with the trials
/// spread evenly across the windows (each window `i` with seed `seed + i`,
/// at least one trial each) and `T` = the design's kappa (the least over
/// the windows), the rows summed per fault count and the timings the
/// slowest window's; for the start-up window, on it.
pub fn validate_in_windows(
    loaded: &Loaded,
    set: Option<&WindowSet>,
    outcome: &crate::plan::PlanOutcome,
    policy: super::validate::ValidationSettings,
    progress: super::error::ProgressFn<'_>,
) -> Result<Option<super::validate::Validation>, AnalysisError> {
    match (set, outcome.design(), loaded.spec()) {
        (Some(set), Some(d), Some(spec)) => {
            let sel = d.selection(spec.tests().len());
            let n = set.windows.len().max(1);
            let each = super::validate::ValidationSettings {
                trials: policy.trials.div_ceil(n).max(1),
                ..policy
            };
            let mut merged: Option<super::validate::Validation> = None;
            for (i, w) in set.windows.iter().enumerate() {
                let g = w.unrolled.design_graph(&sel);
                let one = super::validate::ValidationSettings {
                    seed: each.seed.wrapping_add(i as u64),
                    ..each
                };
                let v = super::validate::validate_design(&g, d.certified(), one, progress)?;
                let share = super::validate::WindowValidation::of(w.offset_s, one.seed, &v);
                merged = Some(match merged {
                    None => v,
                    Some(m) => merge_validations(m, v),
                });
                if let Some(m) = merged.as_mut() {
                    m.per_window.push(share);
                }
            }
            Ok(merged.map(|mut m| {
                m.policy = each;
                m
            }))
        }
        (Some(_), _, _) => Ok(None),
        (None, _, _) => super::validate::validate_outcome(loaded, outcome, policy, progress),
    }
}

/// A plan's design in every window (the candidates', when the plan has no
/// design): the answer itself over every window (`set`), beside the
/// start-up answer otherwise (when cheap).
pub fn design_windows(
    loaded: &Loaded,
    set: Option<&WindowSet>,
    outcome: &crate::plan::PlanOutcome,
    max_windows: usize,
) -> Result<Option<SteadyState>, AnalysisError> {
    let Some(spec) = loaded.spec() else {
        return Ok(None);
    };
    let sel = outcome.design().map(|d| d.selection(spec.tests().len()));
    match set {
        Some(set) => {
            let mut st = steady_state(set, sel.as_deref())?;
            st.jitter = jitter_check(
                loaded,
                &same_windows(set, max_windows),
                set,
                &st,
                sel.as_deref(),
            );
            Ok(Some(st))
        }
        None => Ok(every_window_beside(loaded, max_windows, sel.as_deref())),
    }
}

/// The unrolled graph a plan's witness pair is named in: its window's over
/// every window, the start-up window's otherwise.
pub fn witness_graph<'a>(
    loaded: &'a super::load::LoadedSpec,
    set: Option<&'a WindowSet>,
    outcome: &crate::plan::PlanOutcome,
) -> &'a crate::unroll::UnrolledGraph {
    set.and_then(|set| set.windows.get(outcome.witness_window()))
        .map_or(loaded.unrolled(), |w| &w.unrolled)
}

/// The certificate over every window of `set` (`persys-plan-certificate/2`)
/// of the candidates, or of the design `selection` with its selected test
/// names: every window's lower certificate for the least kappa, and the
/// worst window's pair; checked by the library's checker before it is
/// returned.
pub fn windows_certificate(
    loaded: &Loaded,
    set: &WindowSet,
    selection: Option<(&[bool], Vec<String>)>,
) -> Result<crate::kappa::certificate::WindowsCertificateFile, AnalysisError> {
    use crate::kappa::certificate::{lower_certificate, WindowPart, WindowsCertificateFile};
    let sel = selection.as_ref().map(|(s, _)| *s);
    let st = steady_state(set, sel)?;
    let k = st.kappa();
    let graphs: Vec<crate::graph::DiagGraph> = set
        .windows
        .iter()
        .map(|w| match sel {
            Some(s) => w.unrolled.design_graph(s),
            None => w.unrolled.graph().clone(),
        })
        .collect();
    let lowers = graphs
        .par_iter()
        .map(|g| {
            lower_certificate(g, k).ok_or_else(|| {
                AnalysisError::Internal(format!(
                    "a window has no lower certificate for its least kappa {k}; please report this with the input"
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let parts: Vec<WindowPart<'_>> = set
        .windows
        .iter()
        .zip(graphs.iter().zip(&lowers))
        .map(|(w, (graph, lower))| WindowPart {
            offset_s: w.offset_s,
            graph,
            lower,
        })
        .collect();
    let mut file = WindowsCertificateFile::new(
        &parts,
        set.hyperperiod_s,
        st.worst,
        st.worst_window().kappa.witness(),
    );
    file.alignment = Some(set.alignment.as_str().to_string());
    file.source = Some(super::certify::certificate_source(
        loaded,
        selection.map(|(_, names)| names),
    ));
    let checked = file.verify().map_err(|e| {
        AnalysisError::Internal(format!(
            "the certificate over every window does not verify: {e}"
        ))
    })?;
    if checked.kappa != k {
        return Err(AnalysisError::Internal(
            "the certificate over every window certifies another kappa".into(),
        ));
    }
    Ok(file)
}

/// Two validations of one design on different windows, as one: rows added
/// per fault count, timings the slower of the two.
fn merge_validations(
    a: super::validate::Validation,
    b: super::validate::Validation,
) -> super::validate::Validation {
    fn rows(
        mut x: crate::simulate::SimReport,
        y: crate::simulate::SimReport,
    ) -> crate::simulate::SimReport {
        for r in y.rows {
            match x.rows.iter_mut().find(|q| q.faults == r.faults) {
                Some(q) => {
                    q.trials += r.trials;
                    q.detected += r.detected;
                    q.exact += r.exact;
                    q.ambiguous += r.ambiguous;
                    q.wrong += r.wrong;
                    q.exceeds_bound += r.exceeds_bound;
                    q.search_limit += r.search_limit;
                    q.partner_found += r.partner_found;
                    q.missing_outcomes += r.missing_outcomes;
                }
                None => x.rows.push(r),
            }
        }
        x.rows.sort_by_key(|r| r.faults);
        for t in y.timing {
            match x.timing.iter_mut().find(|q| q.faults == t.faults) {
                Some(q) => {
                    q.median_us = q.median_us.max(t.median_us);
                    q.p99_us = q.p99_us.max(t.p99_us);
                }
                None => x.timing.push(t),
            }
        }
        x.timing.sort_by_key(|t| t.faults);
        x
    }
    super::validate::Validation {
        policy: a.policy,
        design_kappa: a.design_kappa,
        within: rows(a.within, b.within),
        beyond: rows(a.beyond, b.beyond),
        at_count: rows(a.at_count, b.at_count),
        per_window: a.per_window,
    }
}

/// The certificate over every window of `set` of a plan's design (its
/// selected tests named in the source), or `None` when the plan has no
/// design: [`windows_certificate`] for the design.
pub fn design_windows_certificate(
    loaded: &Loaded,
    set: &WindowSet,
    outcome: &crate::plan::PlanOutcome,
) -> Result<Option<crate::kappa::certificate::WindowsCertificateFile>, AnalysisError> {
    let (Some(d), Some(spec)) = (outcome.design(), loaded.spec()) else {
        return Ok(None);
    };
    let sel = d.selection(spec.tests().len());
    let names = super::certify::design_test_names(spec, d);
    windows_certificate(loaded, set, Some((&sel, names))).map(Some)
}

/// The window `[offset, offset + W)` of a loaded spec (`flag` names the
/// setting in errors); an edge list has no schedule, so no windows.
pub fn loaded_window_at<'a>(
    loaded: &'a Loaded,
    offset: f64,
    flag: &str,
) -> Result<(&'a crate::spec::Spec, crate::unroll::windows::Window), AnalysisError> {
    let Some(spec) = loaded.spec() else {
        return Err(crate::error::InputError::whole(
            flag,
            "an edge list has no schedule, so no windows",
        )
        .into());
    };
    let window = crate::unroll::windows::window_at(
        spec,
        &loaded.limits(),
        loaded.source().origin(),
        offset,
        flag,
    )?;
    Ok((spec, window))
}

/// For a syndrome that names an execution the window does not hold: the
/// windows that do hold it, in words (`module@k` runs at
/// `phase + k / rate`, so it lies in the windows starting in `(t - W, t]`
/// modulo the hyperperiod). `None` when `name` is not an execution of a
/// rated module of `spec`.
pub fn window_of_execution(spec: &crate::spec::Spec, name: &str) -> Option<String> {
    let (module, k) = name.rsplit_once('@')?;
    let k: u64 = k.parse().ok()?;
    let m = spec.modules().iter().find(|m| m.name() == module)?;
    let rate = m.rate_hz()?;
    let w = crate::unroll::window_seconds(spec)?;
    let (h, _) = crate::unroll::windows::window_bound(spec)?;
    let t = m.phase_s() + k as f64 / rate;
    let round = |x: f64| (x * 1e9).round() / 1e9;
    let at = format!("`{}` runs at {} s", crate::naming::clip(name), round(t));
    // Windows start in [0, h) and name executions by their index in the
    // unrolling of [0, h + W): `name` is in [s, s + W) for s in
    // (t - W, t], within [0, h).
    let (lo, hi) = (t - w, t);
    if hi < 0.0 || lo >= h {
        return Some(format!(
            "{at}, in no window starting in [0, {h}) s (windows repeat every hyperperiod: name the execution as it is numbered in the window, `module@k` with time phase + k / rate in [s, s + W))"
        ));
    }
    let left = if lo < 0.0 {
        "[0".to_string()
    } else {
        format!("({}", round(lo))
    };
    let right = if hi >= h {
        format!("{})", round(h))
    } else {
        format!("{}]", round(hi))
    };
    Some(format!(
        "{at}, so it lies in the windows [s, s + W) with s in {left}, {right}: identify with `offset` S for one such S (a syndrome belongs to one window)"
    ))
}

/// Settings that enumerate the windows of `set` again (for a changed
/// schedule).
fn same_windows(set: &WindowSet, max_windows: usize) -> WindowSettings {
    WindowSettings {
        alignment: Some(set.alignment),
        max_windows,
    }
}

/// The phase shift of the jitter check: module `i` (in spec order) moves
/// by `(i + 1)` times this, once later and once earlier.
pub const JITTER_SHIFT_S: f64 = 1e-6;

/// An answer that holds only while executions of different modules
/// coincide exactly (docs/theory.md §13).
#[derive(Clone, Debug, PartialEq)]
pub struct JitterCheck {
    /// The largest phase shift tried, in seconds.
    pub shift_s: f64,
    /// The least kappa over the shifted schedules.
    pub kappa: usize,
    /// Test instances whose two executions, of different modules, run at
    /// the same instant in the answer's worst window: (tester, tested,
    /// time).
    pub coinciding: Vec<(String, String, f64)>,
}

/// Whether kappa (of the candidates, or of `selection`) changes when every
/// module's phase moves by a microsecond or so (module `i` by
/// `(i + 1) * JITTER_SHIFT_S`, later and earlier): real schedules jitter,
/// so an answer that changes rests on exact coincidences. `None` when it
/// does not change, for an edge list, the start-up window, or when the
/// check would cost more than [`BESIDE_MAX_WORK`].
pub fn jitter_check(
    loaded: &Loaded,
    settings: &WindowSettings,
    set: &WindowSet,
    steady: &SteadyState,
    selection: Option<&[bool]>,
) -> Option<JitterCheck> {
    let spec = loaded.spec()?;
    // kappa 0 is the least there is: no shift can lower it.
    if set.alignment == Alignment::Start || !spec.has_rated_modules() || steady.kappa() == 0 {
        return None;
    }
    let nodes: usize = set
        .windows
        .iter()
        .map(|w| w.unrolled.graph().node_count())
        .sum();
    if nodes as u128 > BESIDE_MAX_WORK {
        return None;
    }
    let mut least = steady.kappa();
    for sign in [1.0, -1.0] {
        let shifted = spec.with_phase_shifts(|i| sign * (i + 1) as f64 * JITTER_SHIFT_S);
        let s = windows(
            &shifted,
            &loaded.limits(),
            loaded.source().origin(),
            settings,
        )
        .ok()?;
        least = least.min(steady_state(&s, selection).ok()?.kappa());
    }
    if least == steady.kappa() {
        return None;
    }
    let w = &set.windows[steady.worst].unrolled;
    let g = w.graph();
    let info = w.nodes();
    let mut coinciding = Vec::new();
    for &(a, b) in g.edges() {
        let (x, y) = (&info[a as usize], &info[b as usize]);
        if let (Some(tx), Some(ty)) = (x.time_s, y.time_s) {
            if x.module != y.module && (tx - ty).abs() < crate::unroll::TIME_EPS {
                coinciding.push((
                    g.name(crate::graph::NodeId(a)).to_string(),
                    g.name(crate::graph::NodeId(b)).to_string(),
                    (tx * 1e9).round() / 1e9,
                ));
            }
        }
    }
    Some(JitterCheck {
        shift_s: spec.modules().len() as f64 * JITTER_SHIFT_S,
        kappa: least,
        coinciding,
    })
}

/// What `check` reports about a spec beyond its own fields: every window's
/// kappa beside the start-up figure (when cheap), and the instances each
/// order of every symmetric comparison between rates gives.
#[derive(Clone, Debug)]
pub struct CheckRun {
    /// The candidates over every window, when computed.
    pub steady: Option<SteadyState>,
    /// Symmetric comparisons between modules of different rates.
    pub between_orders: Vec<crate::unroll::BetweenOrder>,
}

/// The `check` job on a spec.
pub fn check_job(loaded: &super::load::LoadedSpec) -> Result<CheckRun, AnalysisError> {
    let steady = every_window_beside(
        loaded,
        crate::unroll::windows::WindowSettings::DEFAULT_MAX_WINDOWS,
        None,
    );
    let between_orders =
        crate::unroll::between_orders(loaded.spec(), &loaded.limits(), loaded.source().origin())?;
    Ok(CheckRun {
        steady,
        between_orders,
    })
}
