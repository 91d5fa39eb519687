//! From kappa to a rate per hour (docs/theory.md §14): with independent
//! failure probabilities per node, the probability that a window holds
//! more than K faulty nodes, the rate per hour of evaluated windows that
//! do (a union bound), the kappa a target rate needs, and how often a
//! monitor with bound K is confidently wrong when more than K are faulty.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::error::AnalysisError;
use super::load::LoadedSpec;
use crate::error::{InputError, Raise};
use crate::graph::{DiagGraph, NodeId};
use crate::identify::{identify, IdentStatus, IdentifySettings};
use crate::unroll::windows::{Alignment, WindowSet, WindowSettings};
use crate::unroll::UnrolledGraph;

/// `P(N > k)` for `k = 0..=kmax`, where `N` is the number of successes of
/// independent trials with probabilities `ps` (a Poisson-binomial
/// variable).
///
/// The recursion over the trials keeps the exact probabilities of
/// `0..=kmax` successes and, separately, the probability of more than
/// `kmax`; every update adds non-negative terms, so a tail of `1e-40` is
/// as accurate as one of `0.5` (the tail is never formed as `1 - P(N <= k)`).
pub fn tail_probabilities(ps: &[f64], kmax: usize) -> Vec<f64> {
    let mut exact = vec![0.0f64; kmax + 1];
    exact[0] = 1.0;
    let mut beyond = 0.0f64;
    let mut top = 0usize;
    for &p in ps {
        let q = 1.0 - p;
        beyond += exact[kmax] * p;
        let hi = (top + 1).min(kmax);
        for j in (1..=hi).rev() {
            exact[j] = exact[j] * q + exact[j - 1] * p;
        }
        exact[0] *= q;
        top = hi;
    }
    // P(N > k) = sum of P(N = j) for k < j <= kmax, plus P(N > kmax):
    // summed from the largest j (the smallest terms) up.
    let mut out = vec![0.0f64; kmax + 1];
    let mut acc = beyond;
    for k in (0..=kmax).rev() {
        out[k] = acc;
        acc += exact[k];
    }
    out
}

/// `Q[i][r]` = P(at least `r` successes among trials `i..`), for
/// `r = 0..=need`; the table the conditional sampler walks.
fn at_least_table(ps: &[f64], need: usize) -> Vec<Vec<f64>> {
    let n = ps.len();
    let mut q = vec![vec![0.0f64; need + 1]; n + 1];
    q[n][0] = 1.0;
    for i in (0..n).rev() {
        let p = ps[i];
        q[i][0] = 1.0;
        for r in 1..=need {
            q[i][r] = p * q[i + 1][r - 1] + (1.0 - p) * q[i + 1][r];
        }
    }
    q
}

/// One draw of the trials that succeed, conditioned on at least `need`
/// successes, exactly (each trial in turn, with the probability that it
/// succeeds given what is still needed among the rest); `None` when the
/// condition has probability 0.
fn sample_at_least(
    ps: &[f64],
    table: &[Vec<f64>],
    need: usize,
    rng: &mut ChaCha8Rng,
) -> Option<Vec<usize>> {
    if table[0][need] <= 0.0 {
        return None;
    }
    let mut out = Vec::new();
    let mut r = need;
    for (i, &p) in ps.iter().enumerate() {
        let yes = if r == 0 {
            p
        } else {
            p * table[i + 1][r - 1] / table[i][r]
        };
        if rng.random::<f64>() < yes {
            out.push(i);
            r = r.saturating_sub(1);
        }
    }
    Some(out)
}

/// The risk question's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct RiskJob {
    /// The monitor's bound `T` for the beyond-kappa figure (default: the
    /// graph's kappa over the windows).
    pub bound: Option<usize>,
    /// Which windows the monitor evaluates.
    pub windows: WindowSettings,
    /// A target rate per hour: the answer adds the smallest kappa meeting
    /// it.
    pub target_rate: Option<f64>,
    /// Fault sets drawn beyond the bound.
    pub trials: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// Identification settings for the beyond-bound draws.
    pub identify: IdentifySettings,
    /// The design's tests (one flag per candidate), for kappa and the
    /// beyond-bound figure; `None`: every candidate.
    pub selection: Option<Vec<bool>>,
}

impl Default for RiskJob {
    fn default() -> Self {
        RiskJob {
            bound: None,
            windows: WindowSettings::default(),
            target_rate: None,
            trials: RiskJob::DEFAULT_TRIALS,
            seed: 1,
            identify: IdentifySettings::default(),
            selection: None,
        }
    }
}

impl RiskJob {
    /// Default of [`RiskJob::trials`].
    pub const DEFAULT_TRIALS: usize = 10_000;
    /// Most fault sets drawn beyond the bound.
    pub const MAX_TRIALS: usize = 10_000_000;
}

/// One bound's risk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundRisk {
    /// The bound `K`.
    pub bound: usize,
    /// The largest `P(N_s > K)` over the windows.
    pub worst_window_p: f64,
    /// That window's offset.
    pub worst_window_offset_s: f64,
    /// The union bound on evaluations per hour whose window holds more
    /// than `K` faulty nodes.
    pub rate_per_hour: f64,
}

/// The beyond-bound figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beyond {
    /// The monitor's bound `T`.
    pub bound: usize,
    /// Fault sets drawn (each with more than `T` faulty nodes).
    pub trials: usize,
    /// Of those, identified as a wrong set under the exact worst-case
    /// adversary.
    pub confidently_wrong: usize,
    /// Of those, flagged (no consistent set within `T`).
    pub flagged: usize,
    /// Of those, ambiguous.
    pub ambiguous: usize,
    /// Of those, where the search cap was reached (counted as wrong in the
    /// interval, so it stays an upper bound).
    pub search_limit: usize,
    /// `confidently_wrong / trials`.
    pub p_wrong: f64,
    /// The Wilson interval at 95 % for the conditional probability of a
    /// confidently wrong answer (search-limit draws counted as wrong).
    pub wilson95: (f64, f64),
    /// `R(T)` times the interval's upper end: a bound on confidently wrong
    /// diagnoses per hour.
    pub wrong_rate_per_hour: f64,
}

/// The risk answer.
#[derive(Clone, Debug, PartialEq)]
pub struct RiskRun {
    /// Which windows the monitor evaluates.
    pub alignment: Alignment,
    /// kappa over those windows.
    pub kappa: usize,
    /// The windows counted.
    pub windows: usize,
    /// Evaluations per hour (of the monitor's schedule, or every distinct
    /// window once per hyperperiod).
    pub evaluations_per_hour: f64,
    /// One row per bound from 0 to kappa + 2.
    pub bounds: Vec<BoundRisk>,
    /// The target rate and the smallest kappa meeting it (`None`: not
    /// within the windows' sizes).
    pub target: Option<(f64, Option<usize>)>,
    /// The beyond-bound figure (`None` when more than the bound faulty is
    /// impossible).
    pub beyond: Option<Beyond>,
}

/// The reference rate the evidence report draws: 1e-8 per hour, of the
/// order of the ISO 26262 ASIL D target for random hardware failures.
pub const REFERENCE_RATE: f64 = 1e-8;

/// Most bounds the target-rate search tries.
const MAX_BOUND_SEARCHED: usize = 4096;

/// The failure probability of every node of `u` (by its module).
fn node_probabilities(spec: &crate::spec::Spec, u: &UnrolledGraph) -> Vec<f64> {
    u.nodes()
        .iter()
        .map(|n| spec.module(n.module).fault_probability().unwrap_or(0.0))
        .collect()
}

/// The windows of a risk answer, with their evaluations per hour in all.
fn risk_windows(
    loaded: &LoadedSpec,
    settings: &WindowSettings,
) -> Result<(WindowSet, Alignment, f64), AnalysisError> {
    let spec = loaded.spec();
    if !spec.has_fault_probabilities() {
        let missing: Vec<&str> = spec
            .modules()
            .iter()
            .filter(|m| m.fault_probability().is_none())
            .map(|m| m.name())
            .take(5)
            .collect();
        return Err(InputError::whole(
            loaded.source().origin(),
            format!(
                "rates need a failure probability for every module, and {} (and maybe more) have none",
                missing.join(", ")
            ),
        )
        .with_hint("add `fault_probability: 1e-6` to each module, or once at the top level as the default (docs/spec.md)")
        .into());
    }
    let alignment = settings.resolve(Some(spec))?;
    let set = crate::unroll::windows::windows(
        spec,
        &loaded.limits(),
        loaded.source().origin(),
        settings,
    )?;
    // Every window of the set is evaluated once per cycle: the monitor's
    // cycle, or the hyperperiod for every window.
    let cycle = match (&set.monitor, set.hyperperiod_s) {
        (Some(m), _) if m.phase_s.is_some() => m.cycle_s,
        (_, Some(h)) => h,
        // Static modules only: one window, evaluated at the monitor's
        // rate if it has one, else once per second.
        (m, None) => m.map_or(1.0, |m| 1.0 / m.rate_hz),
    };
    let per_hour = set.windows.len() as f64 * 3600.0 / cycle;
    Ok((set, alignment, per_hour))
}

/// `P(N_s > k)` for every window and `k = 0..=kmax`.
fn window_tails(spec: &crate::spec::Spec, set: &WindowSet, kmax: usize) -> Vec<Vec<f64>> {
    set.windows
        .par_iter()
        .map(|w| tail_probabilities(&node_probabilities(spec, &w.unrolled), kmax))
        .collect()
}

/// Rows for `k = 0..=kmax` from the windows' tails.
fn bound_rows(set: &WindowSet, tails: &[Vec<f64>], kmax: usize, per_hour: f64) -> Vec<BoundRisk> {
    let per_window = per_hour / set.windows.len().max(1) as f64;
    (0..=kmax)
        .map(|k| {
            let (mut worst, mut at) = (0.0f64, 0usize);
            let mut sum = 0.0f64;
            for (i, t) in tails.iter().enumerate() {
                if t[k] > worst {
                    (worst, at) = (t[k], i);
                }
                sum += t[k];
            }
            BoundRisk {
                bound: k,
                worst_window_p: worst,
                worst_window_offset_s: set.windows.get(at).map_or(0.0, |w| w.offset_s),
                rate_per_hour: sum * per_window,
            }
        })
        .collect()
}

/// The smallest kappa whose rate per hour `R(K)` is at most `target`, with
/// `R(K)` and `R(K - 1)`; `None` when no bound up to the windows' sizes
/// (or 4096) meets it. Every execution a window holds is in every design's
/// graph of that window, so the answer depends on the spec and its windows
/// only, not on the tests.
pub fn kappa_for_rate(
    loaded: &LoadedSpec,
    settings: &WindowSettings,
    target: f64,
) -> Result<Option<(usize, f64, Option<f64>)>, AnalysisError> {
    check_rate(target)?;
    let (set, _, per_hour) = risk_windows(loaded, settings)?;
    let spec = loaded.spec();
    let largest = set
        .windows
        .iter()
        .map(|w| w.unrolled.graph().node_count())
        .max()
        .unwrap_or(0)
        .min(MAX_BOUND_SEARCHED);
    let mut kmax = 8usize.min(largest);
    loop {
        let tails = window_tails(spec, &set, kmax);
        let rows = bound_rows(&set, &tails, kmax, per_hour);
        if let Some(r) = rows.iter().find(|r| r.rate_per_hour <= target) {
            let before = r.bound.checked_sub(1).map(|b| rows[b].rate_per_hour);
            return Ok(Some((r.bound, r.rate_per_hour, before)));
        }
        if kmax >= largest {
            return Ok(None);
        }
        kmax = (kmax * 2).min(largest);
    }
}

/// `R(K)` for `K = 0..=kmax` over the windows of `settings`, or `None`
/// when the spec has no fault probabilities (or is an edge list).
pub fn rates_per_bound(
    loaded: &LoadedSpec,
    settings: &WindowSettings,
    kmax: usize,
) -> Result<Option<Vec<f64>>, AnalysisError> {
    let spec = loaded.spec();
    if !spec.has_fault_probabilities() {
        return Ok(None);
    }
    let (set, _, per_hour) = risk_windows(loaded, settings)?;
    let tails = window_tails(spec, &set, kmax);
    Ok(Some(
        bound_rows(&set, &tails, kmax, per_hour)
            .iter()
            .map(|r| r.rate_per_hour)
            .collect(),
    ))
}

/// A bound above the executions of the largest window asks nothing (no
/// window can hold more faults than it has nodes): refused, before any
/// table is sized by it.
pub(crate) fn check_bound(bound: usize, set: &WindowSet) -> Result<(), AnalysisError> {
    let largest = set
        .windows
        .iter()
        .map(|w| w.unrolled.graph().node_count())
        .max()
        .unwrap_or(0);
    if bound > largest {
        return Err(InputError::whole(
            "bound",
            format!("the bound K = {bound} exceeds the {largest} executions of the largest window"),
        )
        .with_hint(format!(
            "no window holds more than {largest} faulty executions; give a bound of at most {largest}"
        ))
        .into());
    }
    Ok(())
}

/// A target rate must be a positive, finite number.
fn check_rate(target: f64) -> Result<(), AnalysisError> {
    if target.is_finite() && target > 0.0 {
        Ok(())
    } else {
        Err(InputError::whole(
            "target rate",
            format!("the target rate must be a positive number per hour, not {target}"),
        )
        .with_hint(
            "e.g. 1e-8 (of the order of the ISO 26262 ASIL D target for random hardware failures)",
        )
        .into())
    }
}

/// The risk job: per bound, the worst window's probability and the rate
/// per hour; the kappa a target rate needs; the beyond-bound figure under
/// the exact worst-case adversary.
pub fn risk_job(loaded: &LoadedSpec, job: &RiskJob) -> Result<RiskRun, AnalysisError> {
    if let Some(t) = job.target_rate {
        check_rate(t)?;
    }
    if job.trials > RiskJob::MAX_TRIALS {
        return Err(InputError::limit(
            "trials",
            "fault sets drawn beyond the bound",
            job.trials as u128,
            RiskJob::MAX_TRIALS as u128,
            Raise::Advice("lower `trials`: the estimate's interval narrows with its square root"),
        )
        .into());
    }
    let (set, alignment, per_hour) = risk_windows(loaded, &job.windows)?;
    let spec = loaded.spec();
    let st = super::windows::steady_state(&set, job.selection.as_deref())?;
    let kappa = st.kappa();
    let bound = job.bound.unwrap_or(kappa);
    check_bound(bound, &set)?;
    let kmax = (kappa + 2).max(bound);
    let tails = window_tails(spec, &set, kmax);
    let rows = bound_rows(&set, &tails, kmax, per_hour);
    let target = match job.target_rate {
        Some(t) => Some((t, kappa_for_rate(loaded, &job.windows, t)?.map(|x| x.0))),
        None => None,
    };
    // Beyond a bound above kappa, one partner's mimicry is not the worst
    // case (several sets within the bound can share a syndrome), so the
    // figure is given for bounds up to kappa only.
    let beyond = if bound <= kappa {
        beyond_bound(spec, &set, &tails, bound, job, rows[bound].rate_per_hour)?
    } else {
        None
    };
    Ok(RiskRun {
        alignment,
        kappa,
        windows: set.windows.len(),
        evaluations_per_hour: per_hour,
        bounds: rows,
        target,
        beyond,
    })
}

/// The Wilson score interval at 95 % for `x` successes in `n` trials.
pub fn wilson95(x: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054f64;
    let (nf, p) = (n as f64, x as f64 / n as f64);
    let z2 = z * z;
    let den = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / den;
    let half = z * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt() / den;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// How one draw beyond the bound ended.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Draw {
    Wrong,
    Flagged,
    Ambiguous,
    Limit,
}

/// A window ready for draws: its nodes' probabilities, the sampler's
/// table and its graph.
type Prepared = (Vec<f64>, Vec<Vec<f64>>, DiagGraph);

/// The beyond-bound figure: fault sets drawn from the product distribution
/// conditioned on more than `bound` faulty (the window chosen with
/// probability proportional to its `P(N_s > bound)`, the set by the exact
/// conditional sampler), answered by the exact worst-case adversary.
fn beyond_bound(
    spec: &crate::spec::Spec,
    set: &WindowSet,
    tails: &[Vec<f64>],
    bound: usize,
    job: &RiskJob,
    rate: f64,
) -> Result<Option<Beyond>, AnalysisError> {
    let weights: Vec<f64> = tails.iter().map(|t| t[bound]).collect();
    let total: f64 = weights.iter().sum();
    if total <= 0.0 || job.trials == 0 {
        return Ok(None);
    }
    let prepared: Vec<Prepared> = set
        .windows
        .iter()
        .map(|w| {
            let ps = node_probabilities(spec, &w.unrolled);
            let table = at_least_table(&ps, bound + 1);
            let g = match &job.selection {
                Some(sel) => w.unrolled.design_graph(sel),
                None => w.unrolled.graph().clone(),
            };
            (ps, table, g)
        })
        .collect();
    let settings = IdentifySettings {
        kappa: None,
        ..job.identify
    };
    let draws: Vec<Draw> = (0..job.trials)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(draw_seed(job.seed, i));
            let mut pick = rng.random::<f64>() * total;
            let mut w = weights.len() - 1;
            for (j, &x) in weights.iter().enumerate() {
                if pick < x {
                    w = j;
                    break;
                }
                pick -= x;
            }
            let (ps, table, g) = &prepared[w];
            let Some(faulty) = sample_at_least(ps, table, bound + 1, &mut rng) else {
                return Draw::Flagged;
            };
            let f: Vec<NodeId> = faulty.into_iter().map(|v| NodeId(v as u32)).collect();
            answer_worst(g, &f, bound, &settings)
        })
        .collect();
    let count = |d: Draw| draws.iter().filter(|&&x| x == d).count();
    let (wrong, flagged, ambiguous, limit) = (
        count(Draw::Wrong),
        count(Draw::Flagged),
        count(Draw::Ambiguous),
        count(Draw::Limit),
    );
    let interval = wilson95(wrong + limit, job.trials);
    Ok(Some(Beyond {
        bound,
        trials: job.trials,
        confidently_wrong: wrong,
        flagged,
        ambiguous,
        search_limit: limit,
        p_wrong: wrong as f64 / job.trials as f64,
        wilson95: interval,
        wrong_rate_per_hour: rate * interval.1,
    }))
}

/// The exact worst-case adversary's answer for fault set `f` with bound
/// `t`: the faulty testers mimic a partner within `t` when one exists
/// (docs/theory.md §9), and the identifier with bound `t` answers.
fn answer_worst(g: &DiagGraph, f: &[NodeId], t: usize, settings: &IdentifySettings) -> Draw {
    let partner = match crate::simulate::exact_partner(g, f, None, t, settings) {
        Ok(p) => p,
        Err(_) => return Draw::Limit,
    };
    let Some(p) = partner else {
        // No set within the bound shares a syndrome with `f`, whatever the
        // faulty testers report: the identifier finds no explanation.
        return Draw::Flagged;
    };
    let syndrome = crate::simulate::mimic_syndrome(g, f, &p);
    match identify(g, &syndrome, t, settings) {
        Ok(id) => match id.status {
            IdentStatus::Identified if id.faulty() != f => Draw::Wrong,
            IdentStatus::Identified => Draw::Ambiguous,
            IdentStatus::Ambiguous => Draw::Ambiguous,
            IdentStatus::ExceedsBound => Draw::Flagged,
            IdentStatus::SearchLimit => Draw::Limit,
        },
        Err(_) => Draw::Limit,
    }
}

/// Independent streams per draw (SplitMix64).
fn draw_seed(seed: u64, i: usize) -> u64 {
    let mut z = seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x5151_7ABC_0FF1_CE00;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
