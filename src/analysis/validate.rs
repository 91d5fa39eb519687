//! One validation policy for every design: synthetic syndromes within and
//! beyond the design's kappa.

use super::error::{AnalysisError, Progress, ProgressFn};
use crate::graph::DiagGraph;
use crate::kappa::Kappa;
use crate::simulate::{simulate, Adversary, SimReport, SimSettings};

/// How a design is validated. The main job and the evidence report use the
/// same policy; only the trial count and the seed are the user's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ValidationSettings {
    /// Syndromes per fault count.
    pub trials: usize,
    /// Seed of every random choice.
    pub seed: u64,
    /// Fault counts beyond kappa to probe with the worst-case adversary
    /// (`kappa + 1 ..= kappa + beyond_kappa`).
    pub beyond_kappa: usize,
}

impl Default for ValidationSettings {
    fn default() -> Self {
        ValidationSettings {
            trials: 1000,
            seed: 1,
            beyond_kappa: 2,
        }
    }
}

/// The validation of one design, in three labelled views:
///
/// * `within`: random fault sets of `0..=kappa` executions, faulty testers
///   lying at random, identifier bound `T = kappa` (as a deployed monitor
///   would use it). Every syndrome must be identified exactly; anything
///   else is a bug ([`Validation::passed`]).
/// * `beyond`: `kappa + 1 ..` faults with `T = kappa` still: the bound
///   assumption is violated. With the exact worst-case adversary these rows
///   say how often the monitor then notices (exceeds bound, ambiguous) and
///   how often it is confidently wrong.
/// * `at_count`: the same fault counts with `T` raised to the fault count,
///   so the assumption holds: never wrong; the rows say how often the
///   monitor identifies the faults whatever the faulty modules report
///   (exact), and how often it must say ambiguous.
///
/// `beyond` and `at_count` are measurements, not pass/fail checks.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    /// The policy used.
    pub policy: ValidationSettings,
    /// kappa of the design (the identifier's bound in `within` and
    /// `beyond`).
    pub design_kappa: usize,
    /// Random adversary, `0..=kappa` faults, `T = kappa`.
    pub within: SimReport,
    /// Worst-case adversary beyond kappa, `T = kappa`.
    pub beyond: SimReport,
    /// Worst-case adversary beyond kappa, `T` = the fault count.
    pub at_count: SimReport,
    /// Over several windows: each window's own counts, in window order
    /// (empty for one window).
    pub per_window: Vec<WindowValidation>,
}

/// One window's share of a validation across windows.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowValidation {
    /// The window's offset.
    pub offset_s: f64,
    /// The seed its syndromes were drawn with.
    pub seed: u64,
    /// Syndromes with at most kappa faults.
    pub within: usize,
    /// Of those, identified exactly.
    pub within_exact: usize,
    /// Syndromes beyond kappa (worst-case adversary, `T = kappa`).
    pub beyond: usize,
    /// Of those, flagged (no consistent set within the bound).
    pub beyond_flagged: usize,
    /// Of those, ambiguous.
    pub beyond_ambiguous: usize,
    /// Of those, confidently wrong.
    pub beyond_wrong: usize,
}

impl WindowValidation {
    /// The counts of one window's validation.
    pub fn of(offset_s: f64, seed: u64, v: &Validation) -> WindowValidation {
        let sum = |r: &SimReport, f: fn(&crate::simulate::SimRow) -> usize| {
            r.rows.iter().map(f).sum::<usize>()
        };
        WindowValidation {
            offset_s,
            seed,
            within: sum(&v.within, |r| r.trials),
            within_exact: sum(&v.within, |r| r.exact),
            beyond: sum(&v.beyond, |r| r.trials),
            beyond_flagged: sum(&v.beyond, |r| r.exceeds_bound),
            beyond_ambiguous: sum(&v.beyond, |r| r.ambiguous),
            beyond_wrong: sum(&v.beyond, |r| r.wrong),
        }
    }
}

impl Validation {
    /// Every syndrome with at most kappa faults was identified exactly.
    pub fn passed(&self) -> bool {
        self.within.rows.iter().all(|r| r.exact == r.trials)
    }
    /// Syndromes with at most kappa faults not identified exactly.
    pub fn misidentified(&self) -> usize {
        self.within.rows.iter().map(|r| r.trials - r.exact).sum()
    }
}

/// Validates a design graph `g` with kappa `k`.
pub fn validate_design(
    g: &DiagGraph,
    k: &Kappa,
    policy: ValidationSettings,
    progress: ProgressFn<'_>,
) -> Result<Validation, AnalysisError> {
    let kappa = k.kappa();
    let n = g.node_count();
    // Fault counts 0..=kappa once, and each count beyond kappa twice (T =
    // kappa and T = the count), in u128 so that no trial count wraps.
    let within_rows = kappa.min(n) as u128 + 1;
    let beyond_rows = (kappa as u128 + policy.beyond_kappa as u128)
        .min(n as u128)
        .saturating_sub(kappa as u128);
    let trials = policy.trials as u128;
    super::runtime::check_syndrome_budget(
        (within_rows + 2 * beyond_rows) * trials,
        trials,
        crate::error::Setting::ValidateTrials,
        "lower `validate_trials`",
    )?;
    let mut within_settings = SimSettings::sampled(
        (0, kappa.min(n)),
        policy.trials,
        policy.seed,
        Adversary::Random,
        kappa,
    );
    within_settings.identify.kappa = Some(kappa);
    let total = (kappa.min(n) + 1) as u64 * policy.trials as u64;
    let within = simulate(g, &within_settings, &|d: Progress<'_>| {
        progress(Progress {
            step: "validating",
            done: d.done,
            total,
        })
    });
    let empty = || SimReport {
        rows: Vec::new(),
        timing: Vec::new(),
    };
    if policy.beyond_kappa == 0 || kappa >= n {
        return Ok(Validation {
            per_window: Vec::new(),
            policy,
            design_kappa: kappa,
            within,
            beyond: empty(),
            at_count: empty(),
        });
    }
    let hi = kappa.saturating_add(policy.beyond_kappa).min(n);
    let settings = SimSettings {
        min_faults: kappa + 1,
        max_faults: hi,
        adversary: Adversary::Worst,
        ..within_settings
    };
    let total = (hi - kappa) as u64 * policy.trials as u64;
    let beyond = simulate(g, &settings, &|d: Progress<'_>| {
        progress(Progress {
            step: "validating beyond kappa (T = kappa)",
            done: d.done,
            total,
        })
    });
    let mut at_count = empty();
    for f in kappa + 1..=hi {
        let s = SimSettings {
            min_faults: f,
            max_faults: f,
            bound: f,
            ..settings.clone()
        };
        let done_before = (f - kappa - 1) as u64 * policy.trials as u64;
        let r = simulate(g, &s, &|d: Progress<'_>| {
            progress(Progress {
                step: "validating beyond kappa (T = faults)",
                done: done_before + d.done,
                total,
            })
        });
        at_count.rows.extend(r.rows);
        at_count.timing.extend(r.timing);
    }
    Ok(Validation {
        per_window: Vec::new(),
        policy,
        design_kappa: kappa,
        within,
        beyond,
        at_count,
    })
}

/// Validates a plan's design on synthetic syndromes under `policy`:
/// `None` when there is no design (the target was unreachable) or the
/// input is not a spec.
pub fn validate_outcome(
    loaded: &super::load::Loaded,
    outcome: &crate::plan::PlanOutcome,
    policy: ValidationSettings,
    progress: ProgressFn<'_>,
) -> Result<Option<Validation>, AnalysisError> {
    let (Some(d), Some((spec, u))) = (outcome.design(), loaded.spec_and_graph()) else {
        return Ok(None);
    };
    let design = u.design_graph(&d.selection(spec.tests().len()));
    validate_design(&design, d.certified(), policy, progress).map(Some)
}
