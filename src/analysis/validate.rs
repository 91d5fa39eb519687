//! One validation policy for every design: synthetic syndromes within and
//! beyond the design's kappa.

use super::error::{AnalysisError, Progress, ProgressFn};
use crate::graph::DiagGraph;
use crate::identify::IdentifySettings;
use crate::kappa::Kappa;
use crate::simulate::{simulate, Adversary, SimReport, SimSettings};

/// How a design is validated. The main job and the evidence report use the
/// same policy; only the trial count and the seed are the user's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ValidationPolicy {
    /// Syndromes per fault count.
    pub trials: usize,
    /// Seed of every random choice.
    pub seed: u64,
    /// Fault counts beyond kappa to probe with the worst-case adversary
    /// (`kappa + 1 ..= kappa + beyond_kappa`).
    pub beyond_kappa: usize,
}

impl Default for ValidationPolicy {
    fn default() -> Self {
        ValidationPolicy {
            trials: 1000,
            seed: 1,
            beyond_kappa: 2,
        }
    }
}

/// The validation of one design. The identifier's bound is the design's
/// kappa throughout, as a deployed monitor would use it:
///
/// * `within`: random fault sets of `0..=kappa` executions, faulty testers
///   lying at random. Every syndrome must be identified exactly; anything
///   else is a bug ([`Validation::passed`]).
/// * `beyond`: `kappa + 1 ..` faults, where the bound assumption is
///   violated, with the worst-case adversary (faulty testers mimic another
///   fault set whenever one is indistinguishable). These rows say how often
///   the monitor then notices (exceeds bound, ambiguous) and how often it is
///   confidently wrong; they are a measurement, not a pass/fail check.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    /// The policy used.
    pub policy: ValidationPolicy,
    /// kappa of the design (the identifier's bound).
    pub design_kappa: usize,
    /// Random adversary, `0..=kappa` faults.
    pub within: SimReport,
    /// Worst-case adversary beyond kappa.
    pub beyond: SimReport,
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

/// Validates a design graph `g` with kappa `k` (its certificate seeds the
/// worst-case adversary at `kappa + 1`).
pub fn validate_design(
    g: &DiagGraph,
    k: &Kappa,
    policy: ValidationPolicy,
    progress: ProgressFn<'_>,
) -> Result<Validation, AnalysisError> {
    let kappa = k.kappa();
    let n = g.node_count();
    let within_settings = SimSettings {
        min_faults: 0,
        max_faults: kappa.min(n),
        trials: policy.trials,
        seed: policy.seed,
        adversary: Adversary::Random,
        bound: kappa,
        identify: IdentifySettings::default(),
    };
    let total = (kappa.min(n) + 1) as u64 * policy.trials as u64;
    let within = simulate(g, &within_settings, Some(k.witness()), &|d| {
        progress(Progress {
            step: "validating",
            done: d,
            total,
        })
    })?;
    let beyond = if policy.beyond_kappa == 0 || kappa + 1 > n {
        SimReport {
            rows: Vec::new(),
            timing: Vec::new(),
        }
    } else {
        let hi = (kappa + policy.beyond_kappa).min(n);
        let settings = SimSettings {
            min_faults: kappa + 1,
            max_faults: hi,
            adversary: Adversary::Worst,
            ..within_settings
        };
        let total = (hi - kappa) as u64 * policy.trials as u64;
        simulate(g, &settings, Some(k.witness()), &|d| {
            progress(Progress {
                step: "validating beyond kappa",
                done: d,
                total,
            })
        })?
    };
    Ok(Validation {
        policy,
        design_kappa: kappa,
        within,
        beyond,
    })
}
