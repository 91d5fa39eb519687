//! The exhaustive reference for the planner: every subset of the free
//! candidate tests, each checked with the kappa engine. `O(2^free)` kappa
//! computations, so only for small specs (property tests).

use crate::kappa::is_diagnosable;
use crate::spec::{Spec, TestId};
use crate::unroll::UnrolledGraph;

/// Largest number of free (neither required nor excluded) tests accepted.
pub const EXHAUSTIVE_MAX_FREE: usize = 20;

/// Minimum cost of a `target`-diagnosable design and one such design, or
/// `None` if no subset reaches the target (or there are too many free
/// tests). `required` and `excluded` are indexed by test.
pub fn cheapest_exhaustive(
    spec: &Spec,
    unrolled: &UnrolledGraph,
    target: usize,
    required: &[bool],
    excluded: &[bool],
) -> Option<(f64, Vec<TestId>)> {
    cheapest_exhaustive_windows(spec, &[unrolled], target, required, excluded)
}

/// [`cheapest_exhaustive`] over several windows of one spec: the cheapest
/// subset that is `target`-diagnosable in every one of `windows`.
pub fn cheapest_exhaustive_windows(
    spec: &Spec,
    windows: &[&UnrolledGraph],
    target: usize,
    required: &[bool],
    excluded: &[bool],
) -> Option<(f64, Vec<TestId>)> {
    let t = spec.tests().len();
    let free: Vec<usize> = (0..t).filter(|&k| !required[k] && !excluded[k]).collect();
    if free.len() > EXHAUSTIVE_MAX_FREE {
        return None;
    }
    let mut best: Option<(f64, Vec<TestId>)> = None;
    for mask in 0u64..(1u64 << free.len()) {
        let mut sel: Vec<bool> = (0..t).map(|k| required[k] && !excluded[k]).collect();
        for (i, &k) in free.iter().enumerate() {
            if mask & (1 << i) != 0 {
                sel[k] = true;
            }
        }
        let cost: f64 = (0..t)
            .filter(|&k| sel[k])
            .map(|k| spec.tests()[k].cost())
            .sum();
        if best.as_ref().is_some_and(|(c, _)| cost >= *c - 1e-12) {
            continue;
        }
        if windows
            .iter()
            .all(|u| is_diagnosable(&u.design_graph(&sel), target))
        {
            let ids = (0..t)
                .filter(|&k| sel[k])
                .map(|k| TestId(k as u32))
                .collect();
            best = Some((cost, ids));
        }
    }
    best
}

/// Every design of the minimum cost that is `target`-diagnosable in every
/// one of `windows` and from which no zero-cost test can be dropped (the
/// designs [`crate::plan::Ties`] counts), as flags per test in subset
/// order, with the minimum cost; `None` if no subset reaches the target
/// (or there are too many free tests). Costs within `1e-9` relative count
/// as equal.
pub fn optimal_designs_exhaustive(
    spec: &Spec,
    windows: &[&UnrolledGraph],
    target: usize,
    required: &[bool],
    excluded: &[bool],
) -> Option<(f64, Vec<Vec<bool>>)> {
    let reaches = |sel: &[bool]| {
        windows
            .iter()
            .all(|u| is_diagnosable(&u.design_graph(sel), target))
    };
    optimal_designs_by(spec, required, excluded, reaches)
}

/// [`optimal_designs_exhaustive`] for any requirement on designs:
/// `reaches` says whether a design (flags per test) meets it, for example
/// robustness (docs/theory.md §12).
pub fn optimal_designs_by(
    spec: &Spec,
    required: &[bool],
    excluded: &[bool],
    reaches: impl Fn(&[bool]) -> bool,
) -> Option<(f64, Vec<Vec<bool>>)> {
    let t = spec.tests().len();
    let free: Vec<usize> = (0..t).filter(|&k| !required[k] && !excluded[k]).collect();
    if free.len() > EXHAUSTIVE_MAX_FREE {
        return None;
    }
    let mut all: Vec<(f64, Vec<bool>)> = Vec::new();
    for mask in 0u64..(1u64 << free.len()) {
        let mut sel: Vec<bool> = (0..t).map(|k| required[k] && !excluded[k]).collect();
        for (i, &k) in free.iter().enumerate() {
            if mask & (1 << i) != 0 {
                sel[k] = true;
            }
        }
        if reaches(&sel) {
            let cost: f64 = (0..t)
                .filter(|&k| sel[k])
                .map(|k| spec.tests()[k].cost())
                .sum();
            all.push((cost, sel));
        }
    }
    let least = all.iter().map(|(c, _)| *c).reduce(f64::min)?;
    let tol = 1e-9 * least.abs().max(1.0);
    let designs = all
        .into_iter()
        .filter(|(c, _)| *c <= least + tol)
        .map(|(_, sel)| sel)
        .filter(|sel| {
            free.iter().all(|&k| {
                if !sel[k] || spec.tests()[k].cost() != 0.0 {
                    return true;
                }
                let mut less = sel.clone();
                less[k] = false;
                !reaches(&less)
            })
        })
        .collect();
    Some((least, designs))
}
