//! The `delays` document and its text: when each fault is decided.

use std::fmt::Write as _;

use schemars::JsonSchema;
use serde::Serialize;

use super::format::fmt_num;
use crate::analysis::DelaysRun;
use crate::unroll::windows::Alignment;

/// The document's schema id (also `json::ids::DELAYS`).
pub const ID: &str = "persys-plan/delays/1";

/// One module's delays.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct ModuleDelayJson {
    /// The module.
    pub name: String,
    /// Its period in seconds (`null` for a static module).
    pub period_s: Option<f64>,
    /// Worst detection delay over its executions of one hyperperiod: from
    /// the execution's time to the end of the first evaluated window in
    /// which any fault set of at most K including it fails a test
    /// (`null`: never, see `never_reason`).
    pub detection_s: Option<f64>,
    /// The same in periods of the module.
    pub detection_periods: Option<f64>,
    /// Worst identification delay: to the end of the first evaluated window
    /// whose own kappa of the execution is at least K (`null`: never).
    pub identification_s: Option<f64>,
    /// The same in periods of the module.
    pub identification_periods: Option<f64>,
    /// The execution where the worst identification delay occurs (or one
    /// never identified), named as in the window's graph modulo the
    /// hyperperiod.
    pub worst_execution: Option<String>,
    /// The offset of the window that settles it.
    pub worst_window_offset_s: Option<f64>,
    /// Why a delay is `null`.
    pub never_reason: Option<String>,
    /// The module's fault-tolerant time interval, when the spec gives it.
    pub ftti_s: Option<f64>,
    /// Identification delay plus reaction, when there is an FTTI.
    pub needed_s: Option<f64>,
    /// FTTI minus that, in seconds (negative: it misses).
    pub margin_s: Option<f64>,
    /// The margin as a share of the FTTI, in percent.
    pub margin_percent: Option<f64>,
    /// Identification plus reaction fits the FTTI (`null` without one).
    pub passes: Option<bool>,
}

/// A monitor's schedule.
#[derive(Serialize, Clone, Copy, Debug, JsonSchema)]
pub struct ScheduleJson {
    /// Evaluations per second.
    pub rate_hz: f64,
    /// The first evaluation's time.
    pub phase_s: Option<f64>,
}

/// The `delays --json` document.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct DelaysJson {
    /// `persys-plan/delays/1`.
    pub schema: &'static str,
    /// Spec name.
    pub name: String,
    /// Which windows the monitor evaluates.
    pub alignment: Alignment,
    /// The bound K: at most K faulty executions in any evaluated window.
    pub bound: usize,
    /// kappa over the windows.
    pub kappa: usize,
    /// Windows evaluated.
    pub windows: usize,
    /// The window length W in seconds.
    pub window_s: Option<f64>,
    /// The reaction time after a decision (`monitor.reaction_s`).
    pub reaction_s: Option<f64>,
    /// The monitor's schedule used, with alignment `monitor`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monitor: Option<ScheduleJson>,
    /// One row per module, in spec order.
    pub modules: Vec<ModuleDelayJson>,
    /// Every module with an FTTI meets it.
    pub passes: bool,
    /// The assumption, in words.
    pub assumption: String,
}

/// Builds the `delays` document.
pub fn delays_json(name: &str, r: &DelaysRun) -> DelaysJson {
    let per = |x: Option<f64>, p: Option<f64>| match (x, p) {
        (Some(x), Some(p)) if p > 0.0 => Some(super::round6(x / p)),
        _ => None,
    };
    DelaysJson {
        schema: ID,
        name: name.to_string(),
        alignment: r.alignment,
        bound: r.bound,
        kappa: r.kappa,
        windows: r.windows,
        window_s: r.window_s.map(super::round9),
        reaction_s: r.reaction_s,
        monitor: r.monitor.map(|(rate_hz, phase_s)| ScheduleJson { rate_hz, phase_s }),
        modules: r
            .modules
            .iter()
            .map(|m| ModuleDelayJson {
                name: m.module.clone(),
                period_s: m.period_s.map(super::round9),
                detection_s: m.detection_s,
                detection_periods: per(m.detection_s, m.period_s),
                identification_s: m.identification_s,
                identification_periods: per(m.identification_s, m.period_s),
                worst_execution: m.worst_execution.clone(),
                worst_window_offset_s: m.worst_window_offset_s.map(super::round9),
                never_reason: m.never_reason.clone(),
                ftti_s: m.budget.map(|b| b.ftti_s),
                needed_s: m
                    .budget
                    .and_then(|b| m.identification_s.map(|d| super::round9(d + b.reaction_s))),
                margin_s: m.budget.and_then(|b| b.margin_s.map(super::round9)),
                margin_percent: m.budget.and_then(|b| b.margin_percent.map(super::round6)),
                passes: m.budget.map(|b| b.passes),
            })
            .collect(),
        passes: r.passes(),
        assumption: format!(
            "at most {} faulty executions in any window the monitor evaluates; a delay runs from the execution's time to the end of the first evaluated window that decides it; {}",
            r.bound,
            match r.alignment {
                Alignment::Every => "the monitor evaluates every window (continuously): a periodic monitor decides later, so give its schedule as `monitor: { rate_hz, phase_s }`",
                Alignment::Monitor => "the monitor evaluates the windows of its schedule",
                Alignment::Start => "the start-up window alone is evaluated",
            }
        ),
    }
}

/// `delays` in words.
pub fn delays_text(doc: &DelaysJson) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "decision delays for `{}` under the bound K = {} (kappa over the {} window{}: {}); window {} s{}",
        doc.name,
        doc.bound,
        doc.windows,
        if doc.windows == 1 { "" } else { "s" },
        doc.kappa,
        doc.window_s.map_or("-".into(), fmt_num),
        doc.reaction_s
            .map_or(String::new(), |r| format!(", reaction {} s", fmt_num(r)))
    );
    let width = doc
        .modules
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(6)
        .max(6);
    let _ = writeln!(
        s,
        "  {:<width$}  {:>9}  {:>18}  {:>18}  {:>9}  {:>14}",
        "module", "period s", "detection s (per)", "identification s", "FTTI s", "margin"
    );
    let cell = |x: Option<f64>, p: Option<f64>| match (x, p) {
        (Some(x), Some(p)) => format!("{} ({})", fmt_num(x), fmt_num(p)),
        (Some(x), None) => fmt_num(x),
        (None, _) => "never".into(),
    };
    for m in &doc.modules {
        let timed = m.period_s.is_some()
            && !m
                .never_reason
                .as_deref()
                .is_some_and(|r| r.contains("no execution time"));
        let (det, id) = if timed {
            (
                cell(m.detection_s, m.detection_periods),
                cell(m.identification_s, m.identification_periods),
            )
        } else {
            ("-".into(), "-".into())
        };
        let margin = match (m.margin_s, m.passes) {
            (Some(x), Some(ok)) => format!(
                "{} s {}{}",
                fmt_num(x),
                if ok { "ok" } else { "MISSES" },
                m.margin_percent
                    .map_or(String::new(), |p| format!(" ({}%)", fmt_num(p)))
            ),
            (None, Some(_)) => "MISSES".into(),
            _ => "-".into(),
        };
        let _ = writeln!(
            s,
            "  {:<width$}  {:>9}  {:>18}  {:>18}  {:>9}  {:>14}",
            m.name,
            m.period_s.map_or("-".into(), fmt_num),
            det,
            id,
            m.ftti_s.map_or("-".into(), fmt_num),
            margin
        );
    }
    for m in &doc.modules {
        if let (Some(r), true) = (&m.never_reason, m.period_s.is_some()) {
            let _ = writeln!(s, "  {}: {r}", m.name);
        }
        if let (Some(e), Some(o)) = (&m.worst_execution, m.worst_window_offset_s) {
            if m.identification_s.is_some() {
                let _ = writeln!(
                    s,
                    "  {}: worst identification at {e}, decided by the window at offset {} s",
                    m.name,
                    fmt_num(o)
                );
            }
        }
    }
    let budgets = doc.modules.iter().filter(|m| m.passes.is_some()).count();
    if budgets > 0 {
        let _ = writeln!(
            s,
            "{}: identification plus reaction {} the FTTI of {} module{}",
            if doc.passes { "pass" } else { "FAIL" },
            if doc.passes { "fits" } else { "misses" },
            if doc.passes {
                budgets.to_string()
            } else {
                format!(
                    "{} of the {budgets}",
                    doc.modules
                        .iter()
                        .filter(|m| m.passes == Some(false))
                        .count()
                )
            },
            if budgets == 1 { "" } else { "s" }
        );
    }
    let _ = writeln!(s, "assuming: {}", doc.assumption);
    s
}
