//! The `windows` block: kappa over every window a running monitor evaluates.

use schemars::JsonSchema;
use serde::Serialize;

use crate::analysis::SteadyState;
use crate::report::format::round9;
use crate::unroll::windows::Alignment;

/// The windows an answer covers, with kappa in each.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct WindowsJson {
    /// The answer's windows: `start` (the start-up window alone answers;
    /// `per_window` lists every window beside it), `every` (every
    /// distinct window over one hyperperiod answers; the top-level figure
    /// is the least) or `monitor` (the windows of the spec's monitor
    /// schedule; every window when it has no phase).
    pub alignment: Alignment,
    /// The monitor's schedule, with `monitor`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monitor: Option<MonitorJson>,
    /// The hyperperiod in seconds (`null` when every module is static).
    pub hyperperiod_s: Option<f64>,
    /// Distinct windows over one hyperperiod (those listed).
    pub count: usize,
    /// Windows not listed because they hold no execution (nothing in them
    /// can be faulty).
    #[serde(skip_serializing_if = "is_zero")]
    pub empty_windows: usize,
    /// The window with the least kappa (the first, by offset).
    pub worst: WorstWindowJson,
    /// kappa of the start-up window `[0, W)`.
    pub start_kappa: usize,
    /// Every window's offset, size and kappa.
    pub per_window: Vec<WindowRowJson>,
    /// Present when the figure rests on executions of different modules
    /// that run at exactly the same instant: kappa with the phases shifted
    /// by a microsecond or so.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jitter: Option<JitterJson>,
}

/// What a microsecond of jitter gives.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct JitterJson {
    /// The largest phase shift tried, in seconds (module `i` moves by
    /// `(i + 1)` microseconds, later and earlier).
    pub shift_s: f64,
    /// The least kappa over the shifted schedules.
    pub kappa: usize,
    /// Test instances whose executions coincide in the worst window.
    pub coinciding: Vec<CoincidenceJson>,
}

/// Two executions of a test instance that run at the same instant.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct CoincidenceJson {
    /// The tester execution.
    pub tester: String,
    /// The tested execution.
    pub tested: String,
    /// Their time in seconds.
    pub time_s: f64,
}

/// When the monitor evaluates.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct MonitorJson {
    /// Evaluations per second.
    pub rate_hz: f64,
    /// The first evaluation's time (`null`: not fixed, so every window
    /// counts).
    pub phase_s: Option<f64>,
    /// Evaluations before the schedule repeats modulo the hyperperiod.
    pub evaluations_per_cycle: u128,
    /// That cycle in seconds.
    pub cycle_s: f64,
    /// Without a phase: the phase with the highest kappa (`null` when not
    /// computed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub best_phase: Option<BestPhaseJson>,
}

/// The monitor phase with the highest kappa.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct BestPhaseJson {
    /// The phase in seconds (the middle of its interval).
    pub phase_s: f64,
    /// kappa of the monitor's windows at that phase.
    pub kappa: usize,
    /// Timing jitter up to this either way keeps that kappa.
    pub tolerance_s: f64,
    /// Phases repeat modulo this.
    pub modulo_s: f64,
}

pub(crate) fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// The worst window.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct WorstWindowJson {
    /// The window is `[offset_s, offset_s + W)`.
    pub offset_s: f64,
    /// Its kappa: the least over the windows.
    pub kappa: usize,
}

/// One window.
#[derive(Serialize, Debug, Clone, JsonSchema)]
pub struct WindowRowJson {
    /// The window is `[offset_s, offset_s + W)` (modulo the hyperperiod).
    pub offset_s: f64,
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
    /// kappa.
    pub kappa: usize,
}

/// The `windows` block of an answer whose own windows are `answer`
/// (`start`: `s` lists every window beside the start-up answer).
pub fn windows_json(s: &SteadyState, answer: Alignment) -> WindowsJson {
    let w = s.worst_window();
    WindowsJson {
        alignment: answer,
        monitor: s
            .monitor
            .filter(|_| answer == Alignment::Monitor)
            .map(|m| MonitorJson {
                rate_hz: m.rate_hz,
                phase_s: m.phase_s,
                evaluations_per_cycle: m.evaluations_per_cycle,
                cycle_s: round9(m.cycle_s),
                best_phase: s.best_phase.map(|b| BestPhaseJson {
                    phase_s: round9(b.phase_s),
                    kappa: b.kappa,
                    tolerance_s: (b.tolerance_s * 1e9).floor() / 1e9,
                    modulo_s: round9(b.modulo_s),
                }),
            }),
        hyperperiod_s: s.hyperperiod_s.map(round9),
        count: s.per_window.len(),
        empty_windows: s.empty_windows,
        worst: WorstWindowJson {
            offset_s: round9(w.offset_s),
            kappa: w.kappa.kappa(),
        },
        start_kappa: s.start_kappa(),
        per_window: s
            .per_window
            .iter()
            .map(|r| WindowRowJson {
                offset_s: round9(r.offset_s),
                nodes: r.nodes,
                edges: r.edges,
                kappa: r.kappa.kappa(),
            })
            .collect(),
        jitter: s.jitter.as_ref().map(|j| JitterJson {
            shift_s: j.shift_s,
            kappa: j.kappa,
            coinciding: j
                .coinciding
                .iter()
                .map(|(a, b, t)| CoincidenceJson {
                    tester: a.clone(),
                    tested: b.clone(),
                    time_s: *t,
                })
                .collect(),
        }),
    }
}
