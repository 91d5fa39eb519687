//! Identification and simulation on a loaded graph, with the defaults the
//! front ends share (the bound defaults to kappa; fault ranges and trial
//! counts are checked against explicit limits).

use std::time::Instant;

use super::certify::certified_kappa;
use super::error::{AnalysisError, Progress, ProgressFn};
use crate::error::{InputError, Raise, Setting};
use crate::graph::DiagGraph;
use crate::identify::matching::identify_matching;
use crate::identify::{identify, IdentStatus, Identification, IdentifySettings, Syndrome};
use crate::kappa::Kappa;
use crate::simulate::{simulate, Adversary, SimReport, SimSettings};

/// Which identification engine to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// Branch and propagate: exact for any bound (default).
    #[default]
    Search,
    /// The polynomial implied-fault / vertex-cover identifier, exact for at
    /// most kappa faults (refused for a larger bound).
    Matching,
}

impl Algorithm {
    /// The CLI / JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Algorithm::Search => "search",
            Algorithm::Matching => "matching",
        }
    }
}

/// One identification with its context.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifyRun {
    /// kappa of the graph.
    pub kappa: usize,
    /// The bound `T` used.
    pub bound: usize,
    /// The engine used.
    pub algorithm: Algorithm,
    /// The answer.
    pub identification: Identification,
    /// Seconds spent identifying (not computing kappa).
    pub identify_s: f64,
}

/// Identifies the faulty nodes of `g` from `syndrome`, with bound
/// `bound` (default: kappa).
pub fn identify_syndrome(
    g: &DiagGraph,
    syndrome: &Syndrome,
    bound: Option<usize>,
    algorithm: Algorithm,
    settings: &IdentifySettings,
) -> Result<IdentifyRun, AnalysisError> {
    let kappa = certified_kappa(g)?.kappa();
    identify_with_kappa(g, kappa, syndrome, bound, algorithm, settings)
}

/// [`identify_syndrome`] for a caller that already holds `g`'s certified
/// kappa (a monitor identifying syndrome after syndrome on one graph).
/// `kappa` must be the kappa of `g` itself: a wrong value would overstate.
pub fn identify_with_kappa(
    g: &DiagGraph,
    kappa: usize,
    syndrome: &Syndrome,
    bound: Option<usize>,
    algorithm: Algorithm,
    settings: &IdentifySettings,
) -> Result<IdentifyRun, AnalysisError> {
    let t = bound.unwrap_or(kappa);
    let t0 = Instant::now();
    let identification = match algorithm {
        Algorithm::Search => identify(
            g,
            syndrome,
            t,
            &IdentifySettings {
                kappa: Some(kappa),
                ..*settings
            },
        )?,
        Algorithm::Matching => {
            if t > kappa {
                return Err(InputError::whole(
                    "`algorithm` = matching",
                    format!("the matching identifier is exact only for at most kappa = {kappa} faults, not T = {t}"),
                )
                .with_hint("use `algorithm` = search to go beyond kappa")
                .into());
            }
            if syndrome.missing_count() > 0 {
                return Err(InputError::whole(
                    "`algorithm` = matching",
                    format!(
                        "{} outcomes are missing; the matching identifier needs every outcome",
                        syndrome.missing_count()
                    ),
                )
                .with_hint(
                    "use `algorithm` = search, which treats a missing outcome as an absent test",
                )
                .into());
            }
            let detected = syndrome.any_failed();
            let (status, faulty) = match identify_matching(g, syndrome, t) {
                Some(f) => (IdentStatus::Identified, f),
                None => (IdentStatus::ExceedsBound, Vec::new()),
            };
            Identification {
                detected,
                status,
                candidates: if status == IdentStatus::ExceedsBound {
                    Vec::new()
                } else {
                    vec![faulty.clone()]
                },
                certainly_faulty: faulty,
                undetermined: Vec::new(),
                candidates_truncated: false,
                bound: t,
                missing: 0,
                search_nodes: 0,
            }
        }
    };
    Ok(IdentifyRun {
        kappa,
        bound: t,
        algorithm,
        identification,
        identify_s: t0.elapsed().as_secs_f64(),
    })
}

/// Most syndromes one simulation run generates.
pub const MAX_TRIALS: u128 = 100_000_000;

/// Most memory one fault count's results may take while a simulation
/// gathers them (about [`TRIAL_BYTES`] per syndrome).
pub const MAX_SIMULATION_BYTES: u128 = 2 << 30;

/// Memory a syndrome's result takes until its fault count's row is
/// summed (the result and its time), an upper estimate.
pub const TRIAL_BYTES: u128 = 48;

/// Checks a run of `syndromes` in all, at most `per_row` of them for one
/// fault count, against [`MAX_TRIALS`] and [`MAX_SIMULATION_BYTES`] before
/// anything is allocated; `setting` is what asks for them.
pub(crate) fn check_syndrome_budget(
    syndromes: u128,
    per_row: u128,
    setting: Setting,
    hint: &'static str,
) -> Result<(), InputError> {
    let flag = setting.field();
    let hint = Raise::Advice(hint);
    if syndromes > MAX_TRIALS {
        return Err(InputError::limit(
            flag,
            "syndromes",
            syndromes,
            MAX_TRIALS,
            hint,
        ));
    }
    let bytes = per_row.saturating_mul(TRIAL_BYTES);
    if bytes > MAX_SIMULATION_BYTES {
        return Err(InputError::limit(
            flag,
            "bytes of results for one fault count",
            bytes,
            MAX_SIMULATION_BYTES,
            hint,
        ));
    }
    Ok(())
}

/// What to simulate; `None` fields take the defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulateJob {
    /// Fault counts `lo..=hi` (default `0..=kappa + 2`, capped at `n`).
    pub faults: Option<(usize, usize)>,
    /// Trials per fault count.
    pub trials: usize,
    /// Seed.
    pub seed: u64,
    /// How faulty testers report.
    pub adversary: Adversary,
    /// Identification bound (default: the largest fault count, at least
    /// kappa).
    pub bound: Option<usize>,
    /// Identification caps.
    pub identify: IdentifySettings,
    /// Probability that an outcome is missing (`0 <= p < 1`).
    pub missing: f64,
    /// Every fault set of each size instead of `trials` random ones, up to
    /// `max_fault_sets` sets in all.
    pub exhaustive: bool,
    /// Most fault sets an exhaustive run enumerates.
    pub max_fault_sets: u64,
}

/// Default of [`SimulateJob::max_fault_sets`].
pub const DEFAULT_MAX_FAULT_SETS: u64 = 1_000_000;

/// A simulation with its context.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationRun {
    /// kappa of the graph, with its certificate.
    pub kappa: Kappa,
    /// The settings actually used.
    pub settings: SimSettings,
    /// The rows.
    pub report: SimReport,
    /// Seconds for the whole run.
    pub total_s: f64,
}

impl SimulationRun {
    /// Wrong identifications with at most `T` faults: always 0 unless
    /// persys-plan has a bug (the identifier is sound under its bound).
    pub fn wrong_within_bound(&self) -> usize {
        self.report
            .rows
            .iter()
            .filter(|r| r.faults <= self.settings.bound)
            .map(|r| r.wrong)
            .sum()
    }
}

/// Runs a simulation on `g`.
pub fn simulate_graph(
    g: &DiagGraph,
    request: &SimulateJob,
    progress: ProgressFn<'_>,
) -> Result<SimulationRun, AnalysisError> {
    let k = certified_kappa(g)?;
    let kappa = k.kappa();
    let (lo, hi) = request
        .faults
        .unwrap_or((0, (kappa + 2).min(g.node_count())));
    let n = g.node_count();
    if lo > hi || hi > n {
        return Err(InputError::whole(
            "faults",
            if lo > hi {
                format!("the range {lo}..{hi} is empty")
            } else {
                format!("{hi} faults is more than the graph's {n} nodes")
            },
        )
        .with_hint(format!("give a range A..B with A <= B <= {n}"))
        .into());
    }
    if !(0.0..1.0).contains(&request.missing) {
        return Err(InputError::whole(
            "missing",
            format!("{} is not a probability below 1", request.missing),
        )
        .with_hint("give the chance that an outcome is missing, e.g. `missing` = 0.05")
        .into());
    }
    let counts = (hi.min(n) + 1).saturating_sub(lo) as u128;
    let syndromes: u128 = if request.exhaustive {
        let sets = (lo..=hi.min(n))
            .map(|f| crate::simulate::binomial(n, f).unwrap_or(u128::MAX))
            .fold(0u128, u128::saturating_add);
        if sets > request.max_fault_sets as u128 {
            let sizes = (lo..=hi.min(n))
                .take(6)
                .map(|f| match crate::simulate::binomial(n, f) {
                    Some(c) => format!("C({n},{f}) = {c}"),
                    None => format!("C({n},{f}) > 2^128"),
                })
                .collect::<Vec<_>>()
                .join(", ");
            return Err(InputError::limit(
                "all_fault_sets",
                "fault sets",
                sets,
                request.max_fault_sets as u128,
                Raise::By(Setting::MaxFaultSets),
            )
            .with_hint(format!(
                "{sizes}{}; raise the limit with `max_fault_sets`, narrow `faults`, or sample with `trials` instead",
                if hi.min(n) - lo >= 6 { ", ..." } else { "" }
            ))
            .into());
        }
        sets
    } else {
        counts * request.trials as u128
    };
    let per_row = if request.exhaustive {
        syndromes
    } else {
        request.trials as u128
    };
    check_syndrome_budget(
        syndromes,
        per_row,
        Setting::Trials,
        "lower `trials` or narrow `faults`",
    )?;
    let settings = SimSettings {
        min_faults: lo,
        max_faults: hi,
        trials: request.trials,
        seed: request.seed,
        adversary: request.adversary,
        bound: request.bound.unwrap_or(hi.max(kappa)),
        identify: IdentifySettings {
            kappa: Some(kappa),
            ..request.identify
        },
        missing: request.missing,
        exhaustive: request.exhaustive,
    };
    let total = syndromes as u64;
    let start = Instant::now();
    let report = simulate(g, &settings, &|d: Progress<'_>| {
        progress(Progress {
            step: "simulating",
            done: d.done,
            total,
        })
    });
    Ok(SimulationRun {
        kappa: k,
        settings,
        report,
        total_s: start.elapsed().as_secs_f64(),
    })
}

impl std::fmt::Display for Algorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A runtime identifier bound to one graph: kappa is certified once, and
/// each [`Identifier::identify`] only reads the outcomes and runs the
/// engine (a monitor identifying syndrome after syndrome on one window).
#[derive(Clone, Debug)]
pub struct Identifier {
    graph: DiagGraph,
    kappa: usize,
    bound: Option<usize>,
    algorithm: Algorithm,
    settings: IdentifySettings,
}

impl Identifier {
    /// The identifier of `graph` (kappa certified here), with bound `bound`
    /// (default kappa).
    pub fn new(
        graph: DiagGraph,
        bound: Option<usize>,
        algorithm: Algorithm,
        settings: IdentifySettings,
    ) -> Result<Identifier, AnalysisError> {
        let kappa = certified_kappa(&graph)?.kappa();
        Ok(Identifier {
            graph,
            kappa,
            bound,
            algorithm,
            settings,
        })
    }
    /// The graph.
    pub fn graph(&self) -> &DiagGraph {
        &self.graph
    }
    /// kappa of the graph (certified).
    pub fn kappa(&self) -> usize {
        self.kappa
    }
    /// The bound `T` (kappa unless given).
    pub fn bound(&self) -> usize {
        self.bound.unwrap_or(self.kappa)
    }
    /// Identifies from outcomes aligned with the graph's edges (`None`: the
    /// test did not run).
    pub fn identify(&self, outcomes: &[Option<bool>]) -> Result<IdentifyRun, AnalysisError> {
        let syndrome = Syndrome::from_outcomes(&self.graph, outcomes).map_err(outcomes_error)?;
        self.identify_syndrome(&syndrome)
    }
    /// The syndrome of this graph with failed tests `failed` (aligned with
    /// the edges) and the outcomes of the edges `missing` absent: for a
    /// caller that reads outcomes straight into these two arrays.
    pub fn syndrome(
        &self,
        failed: Vec<bool>,
        missing: &[usize],
    ) -> Result<Syndrome, AnalysisError> {
        let mut syndrome = Syndrome::new(&self.graph, failed).map_err(outcomes_error)?;
        syndrome.drop_edges(missing.iter().copied());
        Ok(syndrome)
    }
    /// Identifies from a syndrome of this graph (see [`Self::syndrome`]).
    pub fn identify_syndrome(&self, syndrome: &Syndrome) -> Result<IdentifyRun, AnalysisError> {
        identify_with_kappa(
            &self.graph,
            self.kappa,
            syndrome,
            self.bound,
            self.algorithm,
            &self.settings,
        )
    }
}

/// Outcomes of the wrong length, as the user's input.
fn outcomes_error(e: crate::identify::SyndromeLengthError) -> AnalysisError {
    AnalysisError::Input(
        InputError::whole("outcomes", e.to_string())
            .with_hint("give one outcome per edge, in the graph's edge order"),
    )
}
