//! The `risk` document and its text: kappa as a rate per hour.

use std::fmt::Write as _;

use schemars::JsonSchema;
use serde::Serialize;

use super::json::ids;
use crate::analysis::RiskRun;
use crate::unroll::windows::Alignment;

/// The assumption every risk figure rests on, in words.
pub const INDEPENDENCE: &str = "every node (an execution of an intermittent module, or a persistent module in a window) is faulty with its spec probability, independently of every other: common causes (a shared power supply, the same weather for every camera) break this, and the rates are then not bounds";

/// The union bound, in words.
pub const UNION_BOUND: &str = "the rate per hour adds the probability of every evaluated window of one hour holding more than the bound: an upper bound on the expected number of such evaluations per hour, whatever the overlap between windows";

/// One bound's figures.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct RiskBoundJson {
    /// The bound K.
    pub bound: usize,
    /// The largest probability over the windows that a window holds more
    /// than K faulty nodes.
    pub worst_window_p: f64,
    /// That window's offset in seconds.
    pub worst_window_offset_s: f64,
    /// Evaluations per hour whose window holds more than K faulty nodes
    /// (union bound): R(K).
    pub rate_per_hour: f64,
}

/// Beyond the bound.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct BeyondJson {
    /// The monitor's bound T (kappa unless `--bound` says otherwise).
    pub bound: usize,
    /// Fault sets drawn, each with more than T faulty nodes.
    pub trials: usize,
    /// Of those, identified as a wrong set under the exact worst-case
    /// adversary.
    pub confidently_wrong: usize,
    /// Of those, flagged: no explanation within the bound.
    pub flagged: usize,
    /// Of those, ambiguous.
    pub ambiguous: usize,
    /// Of those, the search cap was reached (counted as wrong in the
    /// interval).
    pub search_limit: usize,
    /// `confidently_wrong / trials`.
    pub p_wrong: f64,
    /// Wilson interval at 95 % for P(confidently wrong | more than T
    /// faulty).
    pub wilson95: [f64; 2],
    /// R(T) times the interval's upper end: confidently wrong diagnoses
    /// per hour at most.
    pub wrong_rate_per_hour: f64,
    /// The seed of the draws.
    pub seed: u64,
}

/// The `risk --json` document.
#[derive(Serialize, Clone, Debug, JsonSchema)]
pub struct RiskJson {
    /// `persys-plan/risk/1`.
    pub schema: &'static str,
    /// Spec name.
    pub name: String,
    /// Which windows the monitor evaluates.
    pub alignment: Alignment,
    /// kappa over those windows.
    pub kappa: usize,
    /// Distinct windows counted.
    pub windows: usize,
    /// Evaluations per hour counted in every rate.
    pub evaluations_per_hour: f64,
    /// One row per bound from 0 to kappa + 2.
    pub bounds: Vec<RiskBoundJson>,
    /// The target rate per hour, when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_rate: Option<f64>,
    /// The smallest kappa meeting the target rate (`null` when none up to
    /// the windows' sizes does), when a target is given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa_needed: Option<Option<usize>>,
    /// Beyond the bound, under the exact worst-case adversary (`null` when
    /// more than the bound faulty has probability 0, or the bound exceeds
    /// kappa).
    pub beyond: Option<BeyondJson>,
    /// The assumptions, in words.
    pub assumptions: Vec<String>,
}

/// Builds the `risk` document.
pub fn risk_json(name: &str, r: &RiskRun, seed: u64) -> RiskJson {
    RiskJson {
        schema: ids::RISK,
        name: name.to_string(),
        alignment: r.alignment,
        kappa: r.kappa,
        windows: r.windows,
        evaluations_per_hour: r.evaluations_per_hour,
        bounds: r
            .bounds
            .iter()
            .filter(|b| b.bound <= r.kappa + 2)
            .map(|b| RiskBoundJson {
                bound: b.bound,
                worst_window_p: b.worst_window_p,
                worst_window_offset_s: super::round9(b.worst_window_offset_s),
                rate_per_hour: b.rate_per_hour,
            })
            .collect(),
        target_rate: r.target.map(|t| t.0),
        kappa_needed: r.target.map(|t| t.1),
        beyond: r.beyond.map(|b| BeyondJson {
            bound: b.bound,
            trials: b.trials,
            confidently_wrong: b.confidently_wrong,
            flagged: b.flagged,
            ambiguous: b.ambiguous,
            search_limit: b.search_limit,
            p_wrong: b.p_wrong,
            wilson95: [b.wilson95.0, b.wilson95.1],
            wrong_rate_per_hour: b.wrong_rate_per_hour,
            seed,
        }),
        assumptions: vec![
            format!("Independence: {INDEPENDENCE}."),
            format!("Union bound: {UNION_BOUND}."),
            "A persistent module's probability is that of being faulty during a window; an intermittent module's, that of one execution.".to_string(),
        ],
    }
}

/// A probability or rate for a table: three significant digits.
fn sci(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.3e}")
    }
}

/// `risk` in words.
pub fn risk_text(doc: &RiskJson) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "risk for `{}`: kappa {} over {} window{} ({} evaluations per hour counted)",
        doc.name,
        doc.kappa,
        doc.windows,
        if doc.windows == 1 { "" } else { "s" },
        sci(doc.evaluations_per_hour)
    );
    let _ = writeln!(
        s,
        "  {:>5}  {:>22}  {:>12}  {:>18}",
        "bound", "worst window P(> K)", "at offset s", "rate per hour R(K)"
    );
    for b in &doc.bounds {
        let _ = writeln!(
            s,
            "  {:>5}  {:>22}  {:>12}  {:>18}",
            b.bound,
            sci(b.worst_window_p),
            super::fmt_num(b.worst_window_offset_s),
            sci(b.rate_per_hour)
        );
    }
    if let (Some(t), Some(k)) = (doc.target_rate, doc.kappa_needed) {
        match k {
            Some(k) => {
                let _ = writeln!(
                    s,
                    "target {} per hour: needs kappa {k} (the smallest bound whose rate is at most the target){}",
                    sci(t),
                    if k <= doc.kappa {
                        format!("; these tests reach kappa {}", doc.kappa)
                    } else {
                        format!("; these tests reach only kappa {}", doc.kappa)
                    }
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "target {} per hour: no bound up to the windows' sizes meets it",
                    sci(t)
                );
            }
        }
    }
    match &doc.beyond {
        Some(b) => {
            let _ = writeln!(
                s,
                "beyond T = {}: {} fault sets drawn with more than {} faulty (seed {}), exact worst-case adversary: {} confidently wrong, {} flagged, {} ambiguous{}",
                b.bound,
                b.trials,
                b.bound,
                b.seed,
                b.confidently_wrong,
                b.flagged,
                b.ambiguous,
                if b.search_limit > 0 {
                    format!(", {} search limit (counted as wrong)", b.search_limit)
                } else {
                    String::new()
                }
            );
            let _ = writeln!(
                s,
                "  P(confidently wrong | more than {} faulty) = {} (Wilson 95 %: [{}, {}]); confidently wrong diagnoses per hour at most {}",
                b.bound,
                sci(b.p_wrong),
                sci(b.wilson95[0]),
                sci(b.wilson95[1]),
                sci(b.wrong_rate_per_hour)
            );
        }
        None => {
            let _ = writeln!(
                s,
                "beyond the bound: not computed (more than the bound faulty is impossible, the bound exceeds kappa, or no draws were asked)"
            );
        }
    }
    let _ = writeln!(s, "assuming: {INDEPENDENCE}; {UNION_BOUND}");
    s
}
