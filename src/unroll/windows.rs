//! The windows a running monitor evaluates (docs/theory.md §13).
//!
//! Every module runs forever at `phase + k / rate`; a monitor that runs for
//! hours evaluates sliding windows `[s, s + W)`, not only the start-up
//! window `[0, W)`. The schedule repeats every hyperperiod `H` (the least
//! common multiple of the periods, computed exactly from the rates read as
//! the decimals they were written as), and a window's graph changes only
//! when `s` passes an execution time `e` (it leaves) or `e - W` (it
//! enters). An execution `e` is in `[s, s + W)` for `s` in `(e - W, e]`, so
//! the graph is constant on each interval `(c_i, c_{i+1}]` between
//! consecutive change points, and taking `s` = every change point modulo
//! `H` visits every distinct window once.
//!
//! The windows are cut from one unrolling of `[0, H + W)`: a window's
//! executions are those with `s <= time < s + W`, its instances those of
//! the long unrolling with both ends inside (pairing is by the global
//! schedule, so an instance whose partner ran before `s` is dropped, never
//! re-paired), and persistent modules are merged per window.

use crate::error::{InputError, Raise, Setting};
use crate::limits::Limits;
use crate::spec::Spec;

use super::{cut_window, executions_over, window_seconds, UnrolledGraph, TIME_EPS};

/// Which windows an answer covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Alignment {
    /// The start-up window `[0, W)` alone, where every module starts at its
    /// phase: no running monitor sees it again.
    Start,
    /// Every distinct window over one hyperperiod: what a monitor that
    /// evaluates at arbitrary instants (or with jitter) sees.
    #[default]
    Every,
    /// The windows `[t - W, t)` of the spec's `monitor:` schedule
    /// `t = phase + j / rate`; every window when the schedule has no phase
    /// (any phase may occur), with the best phase reported beside.
    Monitor,
}

impl Alignment {
    /// The CLI and JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Alignment::Start => "start",
            Alignment::Every => "every",
            Alignment::Monitor => "monitor",
        }
    }
}

/// Settings of the window enumeration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowSettings {
    /// Which windows; `None` is the default for the spec: its monitor's
    /// windows when it has a `monitor:` block, every window otherwise.
    pub alignment: Option<Alignment>,
    /// Most windows enumerated (refused beyond, with the count).
    pub max_windows: usize,
}

impl WindowSettings {
    /// Default of [`WindowSettings::max_windows`].
    pub const DEFAULT_MAX_WINDOWS: usize = 2_000;

    /// These settings with `alignment`.
    pub fn with_alignment(alignment: Alignment) -> WindowSettings {
        WindowSettings {
            alignment: Some(alignment),
            ..WindowSettings::default()
        }
    }

    /// The alignment these settings mean for `spec` (`None` for an edge
    /// list, which has one window); an input error when `monitor` is asked
    /// of a spec without a `monitor:` block.
    pub fn resolve(&self, spec: Option<&Spec>) -> Result<Alignment, InputError> {
        let Some(spec) = spec else {
            return Ok(self.alignment.unwrap_or(Alignment::Start));
        };
        match (self.alignment, spec.monitor()) {
            (None, Some(_)) => Ok(Alignment::Monitor),
            (None, None) => Ok(Alignment::Every),
            (Some(Alignment::Monitor), None) => Err(InputError::whole(
                "`alignment` = monitor",
                "the spec has no `monitor:` block, so there is no monitor schedule",
            )
            .with_hint("add `monitor: { rate_hz: 10, phase_s: 0.05 }` to the spec (docs/spec.md), or use `alignment` = every")),
            (Some(a), _) => Ok(a),
        }
    }
}

impl Default for WindowSettings {
    fn default() -> Self {
        WindowSettings {
            alignment: None,
            max_windows: Self::DEFAULT_MAX_WINDOWS,
        }
    }
}

/// The monitor's schedule as the windows see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorSchedule {
    /// Evaluations per second.
    pub rate_hz: f64,
    /// The first evaluation's time, when the spec fixes it.
    pub phase_s: Option<f64>,
    /// Distinct evaluations before the schedule repeats modulo the
    /// hyperperiod (the least common multiple of the hyperperiod and the
    /// monitor's period, times its rate).
    pub evaluations_per_cycle: u128,
    /// That cycle in seconds.
    pub cycle_s: f64,
}

/// One window: its offset `s` modulo the hyperperiod and its graph.
#[derive(Clone, Debug)]
pub struct Window {
    /// The window is `[offset_s, offset_s + W)`.
    pub offset_s: f64,
    /// Its unrolled graph (names `module@k` with `k` the global execution
    /// index).
    pub unrolled: UnrolledGraph,
}

/// The windows an answer covers, in increasing offset.
#[derive(Clone, Debug)]
pub struct WindowSet {
    /// Which windows.
    pub alignment: Alignment,
    /// The hyperperiod in seconds (`None` when every module is static:
    /// one window).
    pub hyperperiod_s: Option<f64>,
    /// The window length `W` in seconds (`None` when every module is
    /// static).
    pub window_s: Option<f64>,
    /// The windows, in increasing offset.
    pub windows: Vec<Window>,
    /// The start-up window `[0, W)` when it is not one of `windows` (a
    /// monitor that never evaluates it), so that answers can name its
    /// figure beside theirs.
    pub startup: Option<Window>,
    /// The monitor's schedule, with `Alignment::Monitor`.
    pub monitor: Option<MonitorSchedule>,
    /// Windows left out of `windows` because they hold no execution (a
    /// window shorter than the gaps between executions): nothing in them
    /// can be faulty, so they constrain nothing.
    pub empty_windows: usize,
}

impl WindowSet {
    /// The start-up window `[0, W)`.
    pub fn start(&self) -> &Window {
        self.startup.as_ref().unwrap_or(&self.windows[0])
    }
}

/// A non-negative decimal `x` as the exact fraction `num / den` it was
/// written as (the shortest decimal that reads back as `x`); `None` when it
/// needs more than 12 decimals or 30 digits.
pub fn decimal_fraction(x: f64) -> Option<(u128, u128)> {
    if !(x.is_finite() && x >= 0.0) {
        return None;
    }
    let text = format!("{x}");
    let (int, frac) = text.split_once('.').unwrap_or((&text, ""));
    if frac.len() > 12 || int.len() + frac.len() > 30 {
        return None;
    }
    let num: u128 = format!("{int}{frac}").parse().ok()?;
    let den = 10u128.checked_pow(frac.len() as u32)?;
    let g = gcd(num, den).max(1);
    Some((num / g, den / g))
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

fn lcm(a: u128, b: u128) -> Option<u128> {
    if a == 0 || b == 0 {
        return Some(0);
    }
    (a / gcd(a, b)).checked_mul(b)
}

/// The hyperperiod as an exact fraction of seconds, and the number of
/// executions of each rated module in one hyperperiod; `None` when a rate
/// is not a short decimal or the numbers do not fit in 128 bits.
fn hyperperiod(rates: &[f64]) -> Option<((u128, u128), Vec<u128>)> {
    // A rate p/q Hz has period q/p s; the lcm of reduced fractions is
    // lcm(numerators) / gcd(denominators).
    let fracs: Vec<(u128, u128)> = rates
        .iter()
        .map(|&r| decimal_fraction(r))
        .collect::<Option<_>>()?;
    let mut l = 1u128;
    let mut g = 0u128;
    for &(p, q) in &fracs {
        if p == 0 {
            return None;
        }
        l = lcm(l, q)?;
        g = gcd(g, p);
    }
    // H = l / g; executions of a module in H: H * p / q = l p / (g q).
    let counts = fracs
        .iter()
        .map(|&(p, q)| Some(l.checked_mul(p)? / (g.checked_mul(q)?)))
        .collect::<Option<_>>()?;
    Some(((l, g), counts))
}

/// The hyperperiod of `spec`'s rated modules in seconds and the most
/// windows it can have (two change points per execution of one
/// hyperperiod); `None` when every module is static or the rates have no
/// hyperperiod within 128-bit arithmetic. Cheap: nothing is unrolled.
pub fn window_bound(spec: &Spec) -> Option<(f64, u128)> {
    let rates: Vec<f64> = spec.modules().iter().filter_map(|m| m.rate_hz()).collect();
    if rates.is_empty() {
        return None;
    }
    let ((hn, hd), counts) = hyperperiod(&rates)?;
    let bound = counts
        .iter()
        .fold(0u128, |a, &c| a.saturating_add(c))
        .saturating_mul(2);
    Some((hn as f64 / hd as f64, bound))
}

/// The windows of `spec` (with its window length) under `settings`.
///
/// Fails with an input error naming the hyperperiod, the window count and
/// the limit when there are more than `settings.max_windows` windows, or
/// when the rates have no hyperperiod within 128-bit arithmetic.
pub fn windows(
    spec: &Spec,
    limits: &Limits,
    origin: &str,
    settings: &WindowSettings,
) -> Result<WindowSet, InputError> {
    let alignment = settings.resolve(Some(spec))?;
    let w = window_seconds(spec);
    let rated: Vec<&crate::spec::Module> = spec
        .modules()
        .iter()
        .filter(|m| m.rate_hz().is_some())
        .collect();
    let (Some(w), false) = (w, rated.is_empty()) else {
        let unrolled = super::unroll(spec, limits, origin)?;
        return Ok(WindowSet {
            alignment,
            hyperperiod_s: None,
            window_s: None,
            windows: vec![Window {
                offset_s: 0.0,
                unrolled,
            }],
            startup: None,
            monitor: None,
            empty_windows: 0,
        });
    };
    let rates: Vec<f64> = rated.iter().filter_map(|m| m.rate_hz()).collect();
    let Some(((hn, hd), counts)) = hyperperiod(&rates) else {
        return Err(InputError::whole(
            origin,
            "the module rates have no hyperperiod that persys-plan can compute exactly (a rate with more than 12 decimals, or periods whose least common multiple does not fit in 128 bits)",
        )
        .with_hint("write rates as short decimals (29.97, not 29.970029970029973), or use `alignment` = start for the start-up window alone"));
    };
    let h = hn as f64 / hd as f64;
    if alignment == Alignment::Start {
        let unrolled = super::unroll(spec, limits, origin)?;
        return Ok(WindowSet {
            alignment: Alignment::Start,
            hyperperiod_s: Some(h),
            window_s: Some(w),
            windows: vec![Window {
                offset_s: 0.0,
                unrolled,
            }],
            startup: None,
            monitor: None,
            empty_windows: 0,
        });
    }
    let schedule = match (alignment, spec.monitor()) {
        (Alignment::Monitor, Some(m)) => Some(monitor_schedule(m, (hn, hd), origin, settings)?),
        _ => None,
    };
    if let Some(MonitorSchedule {
        phase_s: Some(phase),
        rate_hz,
        evaluations_per_cycle,
        ..
    }) = schedule
    {
        let offsets = monitor_offsets(phase, rate_hz, evaluations_per_cycle, h, w);
        let all = long_unrolling(spec, limits, origin, h, w)?;
        check_edges_over_windows(limits, origin, &all, h, w, offsets.len())?;
        let list: Vec<Window> = offsets.iter().map(|&s| cut_at(spec, w, &all, s)).collect();
        let startup = (offsets[0] != 0.0).then(|| cut_at(spec, w, &all, 0.0));
        let (list, empty_windows) = without_empty(list, origin)?;
        if startup
            .as_ref()
            .is_some_and(|s| s.unrolled.graph().node_count() == 0)
        {
            return Err(InputError::whole(
                origin,
                "the start-up window [0, W) holds no execution",
            )
            .with_hint("lengthen the window (window: { steps: 1 } holds one period of the slowest module)"));
        }
        return Ok(WindowSet {
            alignment,
            hyperperiod_s: Some(h),
            window_s: Some(w),
            windows: list,
            startup,
            monitor: schedule,
            empty_windows,
        });
    }
    // At most two change points per execution of one hyperperiod.
    let bound = counts
        .iter()
        .fold(0u128, |a, &c| a.saturating_add(c))
        .saturating_mul(2);
    if bound > settings.max_windows as u128 {
        let distinct = bound / 2;
        return Err(InputError::limit(
            origin,
            "windows",
            bound,
            settings.max_windows as u128,
            Raise::By(Setting::MaxWindows),
        )
        .with_hint(format!(
            "the hyperperiod is {h} s ({distinct} executions in it, up to {bound} distinct windows); rates with a short common period (30 and 10 Hz, not 29.97 and 30 Hz) keep it small; raise the limit with `max_windows` = {bound}, or use `alignment` = start for the start-up window alone"
        )));
    }
    let points = change_points(&rated, &counts, h, w);
    let all = long_unrolling(spec, limits, origin, h, w)?;
    check_edges_over_windows(limits, origin, &all, h, w, points.len())?;
    let list = points.iter().map(|&s| cut_at(spec, w, &all, s)).collect();
    let (list, empty_windows) = without_empty(list, origin)?;
    // The start-up window is the first change point, 0, unless it holds
    // no execution (then it constrains nothing, and is named beside).
    let startup = (list[0].offset_s != 0.0).then(|| cut_at(spec, w, &all, 0.0));
    Ok(WindowSet {
        alignment,
        hyperperiod_s: Some(h),
        window_s: Some(w),
        windows: list,
        startup,
        monitor: schedule,
        empty_windows,
    })
}

/// The windows that hold at least one execution, and how many did not; an
/// input error when none does.
fn without_empty(list: Vec<Window>, origin: &str) -> Result<(Vec<Window>, usize), InputError> {
    let all = list.len();
    let kept: Vec<Window> = list
        .into_iter()
        .filter(|w| w.unrolled.graph().node_count() > 0)
        .collect();
    if kept.is_empty() {
        return Err(InputError::whole(
            origin,
            "no window the monitor evaluates holds an execution",
        )
        .with_hint("lengthen the window, or change the monitor's schedule"));
    }
    let dropped = all - kept.len();
    Ok((kept, dropped))
}

/// Every window is kept in memory: their instances together (about the
/// long unrolling's share of one window each) must fit the edge limit.
fn check_edges_over_windows(
    limits: &Limits,
    origin: &str,
    all: &super::Executions,
    h: f64,
    w: f64,
    count: usize,
) -> Result<(), InputError> {
    let per_window = all.triples.len() as f64 * (w / (h + w));
    let total = (per_window * count as f64).ceil();
    if total > limits.edges() as f64 {
        let requested = total.min(u128::MAX as f64) as u128;
        return Err(InputError::limit(
            origin,
            "edges over every window",
            requested,
            limits.edges() as u128,
            Raise::By(Setting::MaxEdges),
        )
        .with_hint(format!(
            "{count} windows of about {} edges each: shorten the window or use `alignment` = start for the start-up window alone{}",
            per_window.round(),
            crate::limits::raise_clause("max_edges", requested)
        )));
    }
    Ok(())
}

/// The monitor's cycle: the least common multiple of the hyperperiod
/// `hn / hd` and the monitor's period, and the evaluations in it; refused
/// beyond `settings.max_windows` evaluations.
fn monitor_schedule(
    m: &crate::spec::Monitor,
    (hn, hd): (u128, u128),
    origin: &str,
    settings: &WindowSettings,
) -> Result<MonitorSchedule, InputError> {
    let too_long = || {
        InputError::whole(
            origin,
            "the monitor's period and the hyperperiod have no common multiple that persys-plan can compute exactly",
        )
        .with_hint("write monitor.rate_hz as a short decimal that divides into the module rates, or use `alignment` = every")
    };
    // Period q/p for a rate p/q; lcm(a/b, c/d) = lcm(a, c) / gcd(b, d) for
    // reduced fractions.
    let (p, q) = decimal_fraction(m.rate_hz()).ok_or_else(too_long)?;
    let (ln, ld) = (lcm(hn, q).ok_or_else(too_long)?, gcd(hd, p));
    // Evaluations in the cycle: (ln / ld) * (p / q), a whole number.
    let evaluations = ln
        .checked_mul(p)
        .and_then(|x| x.checked_div(ld.checked_mul(q)?))
        .ok_or_else(too_long)?;
    let cycle_s = ln as f64 / ld as f64;
    if evaluations > settings.max_windows as u128 {
        return Err(InputError::limit(
            origin,
            "monitor evaluations before the schedule repeats",
            evaluations,
            settings.max_windows as u128,
            Raise::By(Setting::MaxWindows),
        )
        .with_hint(format!(
            "the monitor at {} Hz and the {} s hyperperiod repeat together every {cycle_s} s; a monitor rate that divides the module rates keeps it short; raise the limit with `max_windows` = {evaluations}, or use `alignment` = every",
            m.rate_hz(),
            hn as f64 / hd as f64
        )));
    }
    Ok(MonitorSchedule {
        rate_hz: m.rate_hz(),
        phase_s: m.phase_s(),
        evaluations_per_cycle: evaluations,
        cycle_s,
    })
}

/// The offsets (modulo `h`) of the windows `[t - w, t)` a monitor with
/// `phase` and `rate` evaluates, sorted, equal ones merged, on the
/// nanosecond grid like the change points.
pub fn monitor_offsets(phase: f64, rate: f64, evaluations: u128, h: f64, w: f64) -> Vec<f64> {
    let mut out: Vec<f64> = (0..evaluations as u64)
        .map(|j| on_grid(phase + j as f64 / rate - w, h))
        .collect();
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() < TIME_EPS);
    out
}

/// `x` modulo `h` on the nanosecond grid, with values within the time
/// tolerance of 0 or `h` read as 0.
fn on_grid(x: f64, h: f64) -> f64 {
    let y = (x.rem_euclid(h) * 1e9).round() / 1e9;
    if y < TIME_EPS || h - y < TIME_EPS {
        0.0
    } else {
        y
    }
}

/// The change points modulo `h`, sorted, with 0 first: every execution
/// time and every execution time minus `w`, equal within the time
/// tolerance merged.
fn change_points(rated: &[&crate::spec::Module], counts: &[u128], h: f64, w: f64) -> Vec<f64> {
    let eps = TIME_EPS;
    let total: u128 = counts.iter().sum();
    let mut points: Vec<f64> = Vec::with_capacity(2 * total as usize);
    for (m, &c) in rated.iter().zip(counts) {
        let (r, phase) = (m.rate_hz().unwrap_or(1.0), m.phase_s());
        for k in 0..c as u64 {
            let t = phase + k as f64 / r;
            for x in [t, t - w] {
                // On the nanosecond grid (within the time tolerance), so
                // that offsets print as written: 0.02, not 0.01999999999999999.
                points.push(on_grid(x, h));
            }
        }
    }
    points.sort_by(f64::total_cmp);
    points.dedup_by(|a, b| (*a - *b).abs() < eps);
    if points.first().is_none_or(|&p| p > eps) {
        points.insert(0, 0.0);
    }
    points
}

/// The number of distinct windows of `spec` over one hyperperiod, without
/// unrolling anything; `None` when every module is static, the rates have
/// no hyperperiod within 128-bit arithmetic, or there would be more than
/// `max` change points to list.
pub fn window_count(spec: &Spec, max: usize) -> Option<usize> {
    let w = window_seconds(spec)?;
    let rated: Vec<&crate::spec::Module> = spec
        .modules()
        .iter()
        .filter(|m| m.rate_hz().is_some())
        .collect();
    let rates: Vec<f64> = rated.iter().filter_map(|m| m.rate_hz()).collect();
    let ((hn, hd), counts) = hyperperiod(&rates)?;
    if counts.iter().sum::<u128>().saturating_mul(2) > max as u128 {
        return None;
    }
    Some(change_points(&rated, &counts, hn as f64 / hd as f64, w).len())
}

/// One unrolling of `[0, H + W)`: every window `[s, s + W)` with `s < H`
/// lies inside it.
fn long_unrolling(
    spec: &Spec,
    limits: &Limits,
    origin: &str,
    h: f64,
    w: f64,
) -> Result<super::Executions, InputError> {
    let span = spec
        .with_window(crate::spec::Window::Seconds(h + w))
        .map_err(|e| InputError::whole(origin, e.to_string()))?;
    // Its instances come sorted, so every window cut from it is already in
    // edge order (`cut_window` keeps the order of what it keeps).
    executions_over(&span, Some(h + w), limits, origin)
}

/// The window `[s, s + W)` of the long unrolling.
fn cut_at(spec: &Spec, w: f64, all: &super::Executions, s: f64) -> Window {
    let eps = TIME_EPS;
    let keep: Vec<bool> = all
        .nodes
        .iter()
        .map(|n| match n.time_s {
            None => true,
            Some(t) => t >= s - eps && t < s + w - eps,
        })
        .collect();
    Window {
        offset_s: s,
        unrolled: cut_window(spec, Some(w), all, &keep),
    }
}

/// The window `[offset, offset + W)` of `spec`, for any offset in
/// `[0, H)` (not only a change point). An input error names the
/// hyperperiod when the offset is outside it; `flag` names the setting.
pub fn window_at(
    spec: &Spec,
    limits: &Limits,
    origin: &str,
    offset: f64,
    flag: &str,
) -> Result<Window, InputError> {
    let (Some(w), Some((h, _))) = (window_seconds(spec), window_bound(spec)) else {
        return Err(InputError::whole(
            flag,
            "every module is static, so there is one window and no offset",
        ));
    };
    if !(offset.is_finite() && (0.0..h).contains(&offset)) {
        return Err(InputError::whole(
            flag,
            format!("offset {offset} s is outside [0, {h}) s, the hyperperiod"),
        )
        .with_hint("windows repeat every hyperperiod: give the offset modulo it"));
    }
    let all = long_unrolling(spec, limits, origin, h, w)?;
    Ok(cut_at(spec, w, &all, offset))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_read_exactly() {
        assert_eq!(decimal_fraction(29.97), Some((2997, 100)));
        assert_eq!(decimal_fraction(30.0), Some((30, 1)));
        assert_eq!(decimal_fraction(0.01), Some((1, 100)));
        assert_eq!(decimal_fraction(1e-13), None);
        let ((l, g), counts) = hyperperiod(&[30.0, 10.0, 100.0]).unwrap();
        assert_eq!((l, g), (1, 10)); // 0.1 s
        assert_eq!(counts, vec![3, 1, 10]);
        let ((l, g), _) = hyperperiod(&[29.97, 30.0]).unwrap();
        assert_eq!(l as f64 / g as f64, 100.0 / 3.0);
    }
}
