//! Runtime identification: from a syndrome to the faulty executions
//! (docs/theory.md §6).
//!
//! A syndrome is one outcome per edge (`true` = the test failed). A fault
//! set `F` is consistent with it when every test run by a node outside `F`
//! tells the truth. Identification looks for the minimum consistent fault
//! sets of size at most a bound `T` (by default the graph's kappa):
//!
//! * `identified` — exactly one minimum set; with at most kappa faults it
//!   is the true one;
//! * `ambiguous` — several minimum sets; they are listed (up to a cap) with
//!   the nodes they agree on, and nothing is guessed;
//! * `exceeds_bound` — no consistent set of size at most `T`: more than `T`
//!   executions are faulty.
//!
//! Detection is reported separately: any failed test means something is
//! faulty.
//!
//! Two exact engines: [`search::minimum_sets`] (branch and propagate,
//! depth at most `T`, work local to the failed tests; the default) and
//! [`matching::identify_matching`] (the polynomial implied-fault /
//! vertex-cover identifier of Dahbura and Masson for at most kappa faults).
//! Property tests compare both with brute force over all fault sets.

pub mod brute;
pub mod matching;
pub mod search;
mod syndrome;

use serde::Serialize;

use crate::graph::{DiagGraph, NodeId};
pub use syndrome::{parse_syndrome, read_syndrome, Syndrome, SyndromeLengthError};

/// How an identification ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IdentStatus {
    /// A unique minimum consistent fault set of size at most the bound.
    Identified,
    /// Several minimum consistent fault sets.
    Ambiguous,
    /// No consistent fault set of size at most the bound.
    ExceedsBound,
}

impl IdentStatus {
    /// The JSON / text spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            IdentStatus::Identified => "identified",
            IdentStatus::Ambiguous => "ambiguous",
            IdentStatus::ExceedsBound => "exceeds_bound",
        }
    }
}

/// The result of identifying one syndrome.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Identification {
    /// Some test failed.
    pub detected: bool,
    /// The outcome.
    pub status: IdentStatus,
    /// The faulty nodes: the unique minimum set when identified, the nodes
    /// every minimum set contains when ambiguous, empty otherwise.
    pub faulty: Vec<NodeId>,
    /// The minimum consistent sets found (at most [`IdentifySettings::max_candidates`]).
    pub candidates: Vec<Vec<NodeId>>,
    /// True if more minimum sets exist than were listed.
    pub candidates_truncated: bool,
    /// The bound `T` used.
    pub bound: usize,
}

/// Caps for identification.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct IdentifySettings {
    /// How many minimum sets to list when ambiguous.
    pub max_candidates: usize,
    /// Search nodes before the search gives up (explicit so that a huge
    /// `--max-faults` cannot make the tool run for hours).
    pub max_search_nodes: u64,
}

impl Default for IdentifySettings {
    fn default() -> Self {
        IdentifySettings {
            max_candidates: 16,
            max_search_nodes: 20_000_000,
        }
    }
}

/// Why identification gave no answer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum IdentifyError {
    /// The search hit its cap.
    #[error(transparent)]
    SearchLimit(#[from] SearchLimit),
    /// The syndrome belongs to another graph.
    #[error(transparent)]
    Syndrome(#[from] SyndromeLengthError),
}

/// The search exceeded [`IdentifySettings::max_search_nodes`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the identification search visited more than {limit} search nodes (bound T = {bound})")]
pub struct SearchLimit {
    /// The limit.
    pub limit: u64,
    /// The bound in force.
    pub bound: usize,
}

/// Identifies the faulty nodes of `g` from `syndrome` with bound `t`.
///
/// ```
/// use persys_plan::graph::DiagGraph;
/// use persys_plan::identify::{identify, IdentStatus, IdentifySettings, Syndrome};
/// // A 5-node ring tested both ways is 2-diagnosable... but has kappa 1
/// // as a one-way ring; use K_5 (kappa 2) and make p1 faulty.
/// let names = (0..5).map(|i| format!("p{i}")).collect();
/// let g = DiagGraph::from_edges(names, (0..5u32).flat_map(|u| (0..5u32).filter(move |&v| v != u).map(move |v| (u, v)))).unwrap();
/// let faulty = [1u32];
/// // Fault-free testers tell the truth; the faulty one says "pass".
/// let bits = g.edges().iter().map(|&(u, v)| !faulty.contains(&u) && faulty.contains(&v)).collect();
/// let id = identify(&g, &Syndrome::new(&g, bits).unwrap(), 2, &IdentifySettings::default()).unwrap();
/// assert_eq!(id.status, IdentStatus::Identified);
/// assert_eq!(id.faulty.iter().map(|v| v.index()).collect::<Vec<_>>(), vec![1]);
/// ```
pub fn identify(
    g: &DiagGraph,
    syndrome: &Syndrome,
    t: usize,
    settings: &IdentifySettings,
) -> Result<Identification, IdentifyError> {
    if !syndrome.fits(g) {
        return Err(SyndromeLengthError {
            expected: g.edge_count(),
            found: syndrome.bits().len(),
        }
        .into());
    }
    let detected = syndrome.bits().iter().any(|&b| b);
    let found = search::minimum_sets(g, syndrome, t, settings)?;
    Ok(from_sets(detected, found, t, settings))
}

pub(crate) fn from_sets(
    detected: bool,
    found: search::MinimumSets,
    t: usize,
    settings: &IdentifySettings,
) -> Identification {
    let search::MinimumSets { sets, truncated } = found;
    let status = match sets.len() {
        0 => IdentStatus::ExceedsBound,
        1 if !truncated => IdentStatus::Identified,
        _ => IdentStatus::Ambiguous,
    };
    let faulty = match status {
        IdentStatus::Identified => sets[0].clone(),
        IdentStatus::Ambiguous => sets[0]
            .iter()
            .copied()
            .filter(|v| sets.iter().all(|s| s.binary_search(v).is_ok()))
            .collect(),
        IdentStatus::ExceedsBound => Vec::new(),
    };
    let mut candidates = sets;
    let truncated = truncated || candidates.len() > settings.max_candidates;
    candidates.truncate(settings.max_candidates);
    Identification {
        detected,
        status,
        faulty,
        candidates,
        candidates_truncated: truncated,
        bound: t,
    }
}

/// Whether `faulty` (sorted or not) is consistent with the syndrome: every
/// test by a node outside it reports the truth. `O(|E|)`.
pub fn is_consistent(g: &DiagGraph, syndrome: &Syndrome, faulty: &[NodeId]) -> bool {
    let mut f = vec![false; g.node_count()];
    for v in faulty {
        f[v.index()] = true;
    }
    g.edges()
        .iter()
        .zip(syndrome.bits())
        .all(|(&(u, w), &bit)| f[u as usize] || bit == f[w as usize])
}

/// The syndrome a fault set produces when faulty testers report according
/// to `faulty_says(tester, tested, truth)`.
pub fn syndrome_of(
    g: &DiagGraph,
    faulty: &[NodeId],
    mut faulty_says: impl FnMut(u32, u32, bool) -> bool,
) -> Syndrome {
    let mut f = vec![false; g.node_count()];
    for v in faulty {
        f[v.index()] = true;
    }
    Syndrome::from_bits(
        g.edges()
            .iter()
            .map(|&(u, w)| {
                let truth = f[w as usize];
                if f[u as usize] {
                    faulty_says(u, w, truth)
                } else {
                    truth
                }
            })
            .collect(),
    )
}
