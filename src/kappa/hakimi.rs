//! The Hakimi–Amin (1974) characterisation, checked directly: the
//! independent exponential reference for the flow engine.
//!
//! `D` is `t`-diagnosable iff (i) `n >= 2t + 1`, (ii) every in-degree is at
//! least `t`, and (iii) for every `0 <= p < t` and every `X ⊂ V` with
//! `|X| = n - 2t + p`, the set `Γ(X)` of nodes outside `X` tested from `X`
//! has more than `p` nodes. kappa is the largest `t` that passes, found by
//! increasing `t` until a condition fails (diagnosability is monotone in
//! `t`). This is the approach the source paper attributes to Bhat.
//!
//! Complexity: `sum_t sum_{p<t} C(n, n - 2t + p)` subsets, each `O(n)` with
//! bit masks, so only small graphs (`n <= 64`, and a work estimate below
//! [`HAKIMI_MAX_WORK`]) are accepted.

use crate::graph::{DiagGraph, NodeId};

/// Largest estimated number of subset-node operations the reference accepts.
/// Measured on the 2-core development machine (release build): a random
/// 30-node graph of kappa 7 (estimate 2.1e10) finishes in 7.2 s, about
/// 2.9e9 steps a second, so this limit is about 50 s.
pub const HAKIMI_MAX_WORK: u128 = 150_000_000_000;

/// Largest node count the bit-mask reference can represent.
pub const HAKIMI_MAX_NODES: usize = 64;

/// Why the reference refused a graph.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HakimiError {
    /// More nodes than a 64-bit mask holds.
    #[error("the Hakimi-Amin reference handles at most {max} nodes; this graph has {n}")]
    TooManyNodes {
        /// Node count.
        n: usize,
        /// Maximum.
        max: usize,
    },
    /// The estimated subset enumeration is too long.
    #[error("the Hakimi-Amin reference would enumerate about {work} subset-node steps (limit {limit}, roughly a minute); use `method` = flow")]
    TooMuchWork {
        /// Estimated work.
        work: u128,
        /// Limit.
        limit: u128,
    },
}

fn binom(n: u128, k: u128) -> u128 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    let mut r: u128 = 1;
    for i in 0..k {
        r = r.saturating_mul(n - i) / (i + 1);
    }
    r
}

/// Estimated work for checking every `t` up to `upper`.
pub fn hakimi_work(n: usize, upper: usize) -> u128 {
    let n = n as u128;
    let mut w: u128 = 0;
    for t in 1..=upper as u128 {
        for p in 0..t {
            if n + p >= 2 * t {
                w = w.saturating_add(binom(n, n + p - 2 * t).saturating_mul(n.max(1)));
            }
        }
    }
    w
}

/// kappa by the Hakimi–Amin conditions.
pub fn kappa_hakimi(g: &DiagGraph) -> Result<usize, HakimiError> {
    let n = g.node_count();
    if n > HAKIMI_MAX_NODES {
        return Err(HakimiError::TooManyNodes {
            n,
            max: HAKIMI_MAX_NODES,
        });
    }
    let min_in = (0..n as u32)
        .map(|v| g.in_degree(NodeId(v)))
        .min()
        .unwrap_or(0);
    // Conditions (i) and (ii) bound t before any enumeration.
    let upper = min_in.min(n.saturating_sub(1) / 2);
    let work = hakimi_work(n, upper);
    if work > HAKIMI_MAX_WORK {
        return Err(HakimiError::TooMuchWork {
            work,
            limit: HAKIMI_MAX_WORK,
        });
    }
    let out: Vec<u64> = (0..n as u32)
        .map(|u| g.tested_by(NodeId(u)).fold(0u64, |m, w| m | (1u64 << w)))
        .collect();
    let mut kappa = 0;
    for t in 1..=upper {
        if condition_iii(&out, n, t) {
            kappa = t;
        } else {
            break;
        }
    }
    Ok(kappa)
}

fn condition_iii(out: &[u64], n: usize, t: usize) -> bool {
    for p in 0..t {
        let size = n + p - 2 * t;
        if !all_subsets(n, size, |x| {
            let mut reach = 0u64;
            let mut bits = x;
            while bits != 0 {
                let i = bits.trailing_zeros();
                reach |= out[i as usize];
                bits &= bits - 1;
            }
            ((reach & !x).count_ones() as usize) > p
        }) {
            return false;
        }
    }
    true
}

/// Calls `f` on every `k`-subset of `0..n` as a mask (Gosper's hack); true
/// if `f` held for all.
fn all_subsets(n: usize, k: usize, mut f: impl FnMut(u64) -> bool) -> bool {
    if k == 0 {
        return f(0);
    }
    if k > n {
        return true;
    }
    let limit: u128 = 1u128 << n;
    let mut x: u64 = if k == 64 { u64::MAX } else { (1u64 << k) - 1 };
    loop {
        if !f(x) {
            return false;
        }
        let c = x & x.wrapping_neg();
        let r = x.wrapping_add(c);
        if r == 0 || (r as u128) >= limit {
            return true;
        }
        let next = (((r ^ x) >> 2) / c) | r;
        if (next as u128) >= limit {
            return true;
        }
        x = next;
    }
}
