//! Synthetic-syndrome validation: random fault sets, adversarial faulty
//! testers, identification, and the rates a reviewer needs.
//!
//! For each fault count `f` in the range and each trial, a fault set of
//! size `f` is drawn, a syndrome is produced (fault-free testers truthful,
//! faulty testers by the adversary model), and the identifier is run with
//! bound `T`. Every trial has its own random stream derived from the seed,
//! the fault count and the trial index, so results do not depend on the
//! number of threads.
//!
//! Adversaries: `random` (faulty testers report random bits), `pass`
//! (always pass), `fail` (always fail), and `worst`: the faulty testers
//! report what would be true if another fault set `F'` (no larger) were the
//! faulty one, whenever such an indistinguishable partner exists (docs/theory.md
//! section 2). Partners are searched among small exchanges (see
//! [`find_partner`]); for `f = kappa + 1` the first trial uses the kappa
//! certificate pair itself. When no partner is found the adversary lies at
//! random. With at
//! most kappa faults no partner exists, so a wrong identification there is
//! a bug.

use std::time::Instant;

use rand::seq::index::sample;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::graph::{DiagGraph, NodeId};
use crate::identify::{
    identify, syndrome_of, IdentStatus, IdentifyError, IdentifySettings, Syndrome,
};
use crate::kappa::Witness;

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
    /// Mimic an indistinguishable fault set when one exists.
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
    /// Trials per fault count.
    pub trials: usize,
    /// Seed of every random choice.
    pub seed: u64,
    /// Faulty-tester model.
    pub adversary: Adversary,
    /// Identification bound `T`.
    pub bound: usize,
    /// Identification caps.
    pub identify: IdentifySettings,
}

/// Results for one fault count.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SimRow {
    /// Number of faulty executions.
    pub faults: usize,
    /// Trials run.
    pub trials: usize,
    /// Trials where some test failed.
    pub detected: usize,
    /// Trials identified as exactly the true fault set.
    pub exact: usize,
    /// Trials reported ambiguous.
    pub ambiguous: usize,
    /// Trials identified as a wrong set.
    pub wrong: usize,
    /// Trials with no consistent set within the bound.
    pub exceeds_bound: usize,
    /// Trials where the `worst` adversary found an indistinguishable partner.
    pub adversarial: usize,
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

/// An indistinguishable partner `F'` of `F` with `|F'| <= |F|`, if a small
/// one exists: for every `X ⊆ F` of up to 3 nodes (at most 400 subsets),
/// the fault-free nodes `Y` that must be blamed with it (the testers of `X`
/// outside `F`, closed under their own testers outside `F`) are collected;
/// if `|Y| <= |X|`, then `F' = (F \ X) ∪ Y` is told apart from `F` by no
/// test, because every tester of `X ∪ Y` is in `F ∪ Y`.
pub fn find_partner(g: &DiagGraph, f: &[NodeId]) -> Option<Vec<NodeId>> {
    let n = g.node_count();
    let mut in_f = vec![false; n];
    for v in f {
        in_f[v.index()] = true;
    }
    let mut tried = 0;
    let mut in_y = vec![false; n];
    for size in 1..=f.len().min(3) {
        let mut idx: Vec<usize> = (0..size).collect();
        loop {
            tried += 1;
            if tried > 400 {
                return None;
            }
            let x: Vec<NodeId> = idx.iter().map(|&i| f[i]).collect();
            // Closure of blamed fault-free nodes, abandoned past |X|.
            let mut y: Vec<u32> = Vec::new();
            let mut stack: Vec<u32> = Vec::new();
            for v in &x {
                stack.extend(g.testers(*v).iter().copied());
            }
            let mut ok = true;
            while let Some(u) = stack.pop() {
                if in_f[u as usize] || in_y[u as usize] {
                    continue;
                }
                in_y[u as usize] = true;
                y.push(u);
                if y.len() > size {
                    ok = false;
                    break;
                }
                stack.extend(g.testers(NodeId(u)).iter().copied());
            }
            for &u in &y {
                in_y[u as usize] = false;
            }
            if ok {
                let mut p: Vec<NodeId> = f.iter().copied().filter(|v| !x.contains(v)).collect();
                p.extend(y.iter().map(|&u| NodeId(u)));
                p.sort_unstable();
                return Some(p);
            }
            if !next_combination(&mut idx, f.len()) {
                break;
            }
        }
    }
    None
}

/// Advances `idx` (strictly increasing indices below `n`) to the next
/// combination in lexicographic order; false after the last one.
fn next_combination(idx: &mut [usize], n: usize) -> bool {
    let k = idx.len();
    for i in (0..k).rev() {
        if idx[i] < n - k + i {
            idx[i] += 1;
            for j in i + 1..k {
                idx[j] = idx[j - 1] + 1;
            }
            return true;
        }
    }
    false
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

/// Runs the simulation. `progress` is called with the number of trials
/// finished so far (from worker threads).
pub fn simulate(
    g: &DiagGraph,
    settings: &SimSettings,
    certificate: Option<&Witness>,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SimReport, IdentifyError> {
    let n = g.node_count();
    let mut rows = Vec::new();
    let mut timing = Vec::new();
    let done = std::sync::atomic::AtomicU64::new(0);
    for f in settings.min_faults..=settings.max_faults.min(n) {
        let results: Vec<Result<(u8, bool, bool, f64), IdentifyError>> = (0..settings.trials)
            .into_par_iter()
            .map(|trial| {
                let mut rng = ChaCha8Rng::seed_from_u64(trial_seed(settings.seed, f, trial));
                let mut faulty: Vec<NodeId> = sample(&mut rng, n, f)
                    .into_iter()
                    .map(|i| NodeId(i as u32))
                    .collect();
                faulty.sort_unstable();
                let mut adversarial = false;
                let syndrome = match settings.adversary {
                    Adversary::Pass => syndrome_of(g, &faulty, |_, _, _| false),
                    Adversary::Fail => syndrome_of(g, &faulty, |_, _, _| true),
                    Adversary::Random => syndrome_of(g, &faulty, |_, _, _| rng.random_bool(0.5)),
                    Adversary::Worst => {
                        let cert = certificate
                            .filter(|w| trial == 0 && w.f1().len() == f && w.f2().len() <= f);
                        let pair = match cert {
                            Some(w) => {
                                faulty = w.f1().to_vec();
                                Some(w.f2().to_vec())
                            }
                            None => find_partner(g, &faulty),
                        };
                        match pair {
                            Some(p) => {
                                adversarial = true;
                                mimic_syndrome(g, &faulty, &p)
                            }
                            None => syndrome_of(g, &faulty, |_, _, _| rng.random_bool(0.5)),
                        }
                    }
                };
                let t0 = Instant::now();
                let id = identify(g, &syndrome, settings.bound, &settings.identify)?;
                let us = t0.elapsed().as_secs_f64() * 1e6;
                let outcome = match id.status {
                    IdentStatus::Identified if id.faulty == faulty => 0u8,
                    IdentStatus::Identified => 1,
                    IdentStatus::Ambiguous => 2,
                    IdentStatus::ExceedsBound => 3,
                };
                let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if d.is_multiple_of(64) {
                    progress(d);
                }
                Ok((outcome, id.detected, adversarial, us))
            })
            .collect();
        let mut row = SimRow {
            faults: f,
            trials: settings.trials,
            detected: 0,
            exact: 0,
            ambiguous: 0,
            wrong: 0,
            exceeds_bound: 0,
            adversarial: 0,
        };
        let mut times = Vec::with_capacity(results.len());
        for r in results {
            let (outcome, detected, adversarial, us) = r?;
            row.detected += usize::from(detected);
            row.adversarial += usize::from(adversarial);
            match outcome {
                0 => row.exact += 1,
                1 => row.wrong += 1,
                2 => row.ambiguous += 1,
                _ => row.exceeds_bound += 1,
            }
            times.push(us);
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
    progress(done.load(std::sync::atomic::Ordering::Relaxed));
    Ok(SimReport { rows, timing })
}
