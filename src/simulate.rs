//! Synthetic-syndrome validation: random fault sets, adversarial faulty
//! testers, identification, and the rates a reviewer needs.
//!
//! For each fault count `f` in the range, fault sets of size `f` are drawn
//! at random (or, with [`SimSettings::exhaustive`], every one of them is
//! taken in turn), a syndrome is produced (fault-free testers truthful,
//! faulty testers by the adversary model, each outcome dropped with
//! probability [`SimSettings::missing`]), and the sound identifier is run
//! with bound `T`. Every trial has its own random stream derived from the
//! seed, the fault count and the trial index, so results do not depend on
//! the number of threads.
//!
//! Adversaries: `random` (faulty testers report random bits), `pass`
//! (always pass), `fail` (always fail), and `worst`, the exact worst case
//! (docs/theory.md §9): for each fault set `F` it decides exactly whether
//! some `F' != F` with `|F'| <= T` is told apart from `F` by no test that
//! ran; if so the faulty testers report what would be true under `F'`,
//! otherwise no lie can confuse a sound identifier and they lie at random.
//!
//! Because the identifier is sound, a trial whose true fault count is at
//! most `T` is never identified wrongly, whatever the adversary.

use std::time::Instant;

use rand::seq::index::sample;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::graph::{DiagGraph, NodeId};
use crate::identify::search::Searcher;
use crate::identify::{
    identify, syndrome_of, IdentStatus, IdentifySettings, SearchLimit, Syndrome,
};

/// How faulty testers report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Adversary {
    /// Random bits.
    Random,
    /// Always "pass".
    Pass,
    /// Always "fail".
    Fail,
    /// The exact worst case: mimic an indistinguishable fault set within
    /// the bound whenever one exists.
    Worst,
}

impl Adversary {
    /// The CLI spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Adversary::Random => "random",
            Adversary::Pass => "pass",
            Adversary::Fail => "fail",
            Adversary::Worst => "worst",
        }
    }
}

/// What to simulate.
#[derive(Clone, Debug, PartialEq)]
pub struct SimSettings {
    /// Smallest fault count.
    pub min_faults: usize,
    /// Largest fault count.
    pub max_faults: usize,
    /// Trials per fault count (ignored when `exhaustive`).
    pub trials: usize,
    /// Seed of every random choice.
    pub seed: u64,
    /// Faulty-tester model.
    pub adversary: Adversary,
    /// Identification bound `T`.
    pub bound: usize,
    /// Identification caps (also the cap of the worst-case partner search).
    pub identify: IdentifySettings,
    /// Probability that an outcome is missing (the test did not run).
    pub missing: f64,
    /// Every fault set of each size instead of `trials` random ones.
    pub exhaustive: bool,
}

impl SimSettings {
    /// Settings with no missing outcomes and sampled fault sets.
    pub fn sampled(
        faults: (usize, usize),
        trials: usize,
        seed: u64,
        adversary: Adversary,
        bound: usize,
    ) -> Self {
        SimSettings {
            min_faults: faults.0,
            max_faults: faults.1,
            trials,
            seed,
            adversary,
            bound,
            identify: IdentifySettings::default(),
            missing: 0.0,
            exhaustive: false,
        }
    }
}

/// Results for one fault count.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SimRow {
    /// Number of faulty executions.
    pub faults: usize,
    /// Trials run (every fault set of this size when exhaustive).
    pub trials: usize,
    /// Trials where some test failed.
    pub detected: usize,
    /// Trials identified as exactly the true fault set.
    pub exact: usize,
    /// Trials reported ambiguous.
    pub ambiguous: usize,
    /// Trials identified as a wrong set (impossible while `faults <= bound`).
    pub wrong: usize,
    /// Trials with no consistent set within the bound.
    pub exceeds_bound: usize,
    /// Trials where a search cap was reached (identification or partner
    /// search): no conclusion.
    pub search_limit: usize,
    /// Trials where the `worst` adversary found an indistinguishable
    /// partner `F'` within the bound (0 for the other adversaries).
    pub partner_found: usize,
    /// Outcomes dropped as missing, over all trials.
    pub missing_outcomes: u64,
}

/// Identification time statistics for one fault count, in microseconds.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SimTiming {
    /// Number of faulty executions.
    pub faults: usize,
    /// Median time per identification.
    pub median_us: f64,
    /// 99th percentile.
    pub p99_us: f64,
}

/// A whole simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct SimReport {
    /// Per fault count.
    pub rows: Vec<SimRow>,
    /// Per fault count.
    pub timing: Vec<SimTiming>,
}

fn trial_seed(seed: u64, faults: usize, trial: usize) -> u64 {
    // SplitMix64 over the three values: independent streams per trial.
    let mut z = seed
        ^ (faults as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (trial as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Exactly decides whether some `F' != F` with `|F'| <= t` shares a
/// syndrome with `F` (docs/theory.md §9) and returns one: the faulty
/// testers' outcomes are free, every other test that ran (not marked in
/// `dropped`) tells the truth about `F`, and `F'` must be consistent with
/// that. `Err` when the search cap is reached.
pub fn exact_partner(
    g: &DiagGraph,
    f: &[NodeId],
    dropped: Option<&[bool]>,
    t: usize,
    settings: &IdentifySettings,
) -> Result<Option<Vec<NodeId>>, SearchLimit> {
    let none_dropped = dropped.is_none_or(|d| !d.contains(&true));
    if none_dropped && f.len() <= t && settings.kappa.is_some_and(|k| t <= k) {
        // Two sets of size <= T <= kappa never share a syndrome.
        return Ok(None);
    }
    let mut in_f = vec![false; g.node_count()];
    for v in f {
        in_f[v.index()] = true;
    }
    let mut partial = syndrome_of(g, f, |_, _, _| false);
    // The liars' outcomes are free: every edge out of F, found through
    // F's own edge ranges rather than a pass over all edges.
    partial.drop_edges(f.iter().flat_map(|&u| g.out_edges(u)));
    if let Some(d) = dropped {
        partial.drop_where(|e| d[e]);
    }
    let mut searcher = Searcher::new(g, &partial, t, settings);
    let mut sorted = f.to_vec();
    sorted.sort_unstable();
    // The minimum sets first: beyond the bound any of them will do.
    let min = searcher.minimum(2)?;
    let none_within = min.sets.is_empty() && !min.truncated;
    let only_f = min.sets.len() == 1 && !min.truncated;
    if let Some(p) = min.sets.into_iter().find(|p| *p != sorted) {
        return Ok(Some(p));
    }
    // Every consistent set of size <= t is at least as large as the
    // minimum ones. None within t: no partner. F the only minimum set and
    // |F| = t: any other set within t would be a minimum set too, so none.
    if none_within || (only_f && sorted.len() >= t) {
        return Ok(None);
    }
    // F' differs from F on some node: fault-free in F' for one of F ...
    for &v in &sorted {
        if let Some(p) = searcher.with_status(v, false)? {
            return Ok(Some(p));
        }
    }
    // ... or faulty in F' for one outside F.
    for v in g.node_ids() {
        if !in_f[v.index()] {
            if let Some(p) = searcher.with_status(v, true)? {
                return Ok(Some(p));
            }
        }
    }
    Ok(None)
}

/// The number of `k`-subsets of `n` items, or `None` past `u128`.
pub fn binomial(n: usize, k: usize) -> Option<u128> {
    if k > n {
        return Some(0);
    }
    let k = k.min(n - k);
    let mut c: u128 = 1;
    for i in 0..k {
        c = c.checked_mul((n - i) as u128)? / (i as u128 + 1);
    }
    Some(c)
}

/// The `rank`-th `k`-subset of `0..n` in lexicographic order
/// (`rank < binomial(n, k)`).
fn unrank(n: usize, k: usize, mut rank: u128) -> Vec<NodeId> {
    let mut out = Vec::with_capacity(k);
    let mut next = 0usize;
    for left in (1..=k).rev() {
        // Sets starting with `c` number binomial(n - c - 1, left - 1).
        let mut c = next;
        loop {
            let with_c = binomial(n - c - 1, left - 1).unwrap_or(u128::MAX);
            if rank < with_c {
                break;
            }
            rank -= with_c;
            c += 1;
        }
        out.push(NodeId(c as u32));
        next = c + 1;
    }
    out
}

/// The common syndrome of `F` (the truth) and a partner `F'`: fault-free
/// testers report the truth, faulty ones what is true under `F'`.
pub fn mimic_syndrome(g: &DiagGraph, f: &[NodeId], partner: &[NodeId]) -> Syndrome {
    let mut in_p = vec![false; g.node_count()];
    for v in partner {
        in_p[v.index()] = true;
    }
    syndrome_of(g, f, |_, w, _| in_p[w as usize])
}

/// How one trial ended.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Outcome {
    Exact,
    Wrong,
    Ambiguous,
    Exceeds,
    Limit,
}

struct Trial {
    outcome: Outcome,
    detected: bool,
    partner: bool,
    missing: usize,
    us: f64,
}

fn run_trial(g: &DiagGraph, settings: &SimSettings, f: usize, trial: usize) -> Trial {
    let n = g.node_count();
    let mut rng = ChaCha8Rng::seed_from_u64(trial_seed(settings.seed, f, trial));
    let faulty: Vec<NodeId> = if settings.exhaustive {
        unrank(n, f, trial as u128)
    } else {
        let mut v: Vec<NodeId> = sample(&mut rng, n, f)
            .into_iter()
            .map(|i| NodeId(i as u32))
            .collect();
        v.sort_unstable();
        v
    };
    // Out-of-range probabilities are refused by the analysis layer; here
    // they only must not panic.
    let p = if settings.missing.is_finite() {
        settings.missing.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let dropped: Option<Vec<bool>> =
        (p > 0.0).then(|| (0..g.edge_count()).map(|_| rng.random_bool(p)).collect());
    let mut partner = false;
    let mut syndrome = match settings.adversary {
        Adversary::Pass => syndrome_of(g, &faulty, |_, _, _| false),
        Adversary::Fail => syndrome_of(g, &faulty, |_, _, _| true),
        Adversary::Random => syndrome_of(g, &faulty, |_, _, _| rng.random_bool(0.5)),
        Adversary::Worst => {
            match exact_partner(
                g,
                &faulty,
                dropped.as_deref(),
                settings.bound,
                &settings.identify,
            ) {
                Ok(Some(p)) => {
                    partner = true;
                    mimic_syndrome(g, &faulty, &p)
                }
                Ok(None) => syndrome_of(g, &faulty, |_, _, _| rng.random_bool(0.5)),
                Err(_) => {
                    return Trial {
                        outcome: Outcome::Limit,
                        detected: false,
                        partner: false,
                        missing: 0,
                        us: 0.0,
                    }
                }
            }
        }
    };
    if let Some(d) = &dropped {
        syndrome.drop_where(|e| d[e]);
    }
    let t0 = Instant::now();
    let id = identify(g, &syndrome, settings.bound, &settings.identify);
    let us = t0.elapsed().as_secs_f64() * 1e6;
    let (outcome, detected) = match id {
        Ok(id) => (
            match id.status {
                IdentStatus::Identified if id.faulty() == faulty => Outcome::Exact,
                IdentStatus::Identified => Outcome::Wrong,
                IdentStatus::Ambiguous => Outcome::Ambiguous,
                IdentStatus::ExceedsBound => Outcome::Exceeds,
                IdentStatus::SearchLimit => Outcome::Limit,
            },
            id.detected,
        ),
        // The syndrome is built for `g`, so its length always fits.
        Err(_) => (Outcome::Limit, false),
    };
    Trial {
        outcome,
        detected,
        partner,
        missing: syndrome.missing_count(),
        us,
    }
}

/// Trials per fault count `f`: `settings.trials`, or every fault set when
/// exhaustive (`None` past `usize`).
pub fn trials_for(n: usize, f: usize, settings: &SimSettings) -> Option<usize> {
    if settings.exhaustive {
        binomial(n, f).and_then(|c| usize::try_from(c).ok())
    } else {
        Some(settings.trials)
    }
}

/// Runs the simulation. `progress` is told the number of trials finished
/// so far (from worker threads; `total` 0, the caller knows it).
pub fn simulate(
    g: &DiagGraph,
    settings: &SimSettings,
    progress: crate::progress::ProgressFn<'_>,
) -> SimReport {
    let n = g.node_count();
    let mut rows = Vec::new();
    let mut timing = Vec::new();
    let done = std::sync::atomic::AtomicU64::new(0);
    for f in settings.min_faults..=settings.max_faults.min(n) {
        let trials = trials_for(n, f, settings).unwrap_or(0);
        let results: Vec<Trial> = (0..trials)
            .into_par_iter()
            .map(|trial| {
                let r = run_trial(g, settings, f, trial);
                let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if d.is_multiple_of(64) {
                    progress(crate::progress::Progress {
                        step: "simulating",
                        done: d,
                        total: 0,
                    });
                }
                r
            })
            .collect();
        let mut row = SimRow {
            faults: f,
            trials,
            detected: 0,
            exact: 0,
            ambiguous: 0,
            wrong: 0,
            exceeds_bound: 0,
            search_limit: 0,
            partner_found: 0,
            missing_outcomes: 0,
        };
        let mut times = Vec::with_capacity(results.len());
        for r in results {
            row.detected += usize::from(r.detected);
            row.partner_found += usize::from(r.partner);
            row.missing_outcomes += r.missing as u64;
            match r.outcome {
                Outcome::Exact => row.exact += 1,
                Outcome::Wrong => row.wrong += 1,
                Outcome::Ambiguous => row.ambiguous += 1,
                Outcome::Exceeds => row.exceeds_bound += 1,
                Outcome::Limit => row.search_limit += 1,
            }
            times.push(r.us);
        }
        times.sort_by(f64::total_cmp);
        let pick = |q: f64| -> f64 {
            if times.is_empty() {
                0.0
            } else {
                let i = ((times.len() - 1) as f64 * q).round() as usize;
                (times[i] * 1000.0).round() / 1000.0
            }
        };
        timing.push(SimTiming {
            faults: f,
            median_us: pick(0.5),
            p99_us: pick(0.99),
        });
        rows.push(row);
    }
    progress(crate::progress::Progress {
        step: "simulating",
        done: done.load(std::sync::atomic::Ordering::Relaxed),
        total: 0,
    });
    SimReport { rows, timing }
}

impl std::fmt::Display for Adversary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
