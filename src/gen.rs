//! Generators: classic graph families, random graphs (of exact kappa or
//! of a given density) and generated specs.
//!
//! This is the one generator module: the `gen` command, the property tests
//! and the benches all draw their inputs from here, each seeded.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::graph::DiagGraph;
use crate::kappa::kappa;

/// Largest node count the random generator accepts (it shuffles all
/// `n (n - 1)` ordered pairs).
pub const GEN_MAX_NODES: usize = 3000;

/// Why a graph cannot be generated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GenError {
    /// kappa `k` needs at least `2k + 1` nodes.
    #[error("kappa {k} needs at least {} nodes, not {n}", 2 * (*k as u128) + 1)]
    TooFewNodes {
        /// Requested nodes.
        n: usize,
        /// Requested kappa.
        k: usize,
    },
    /// Too many nodes for the generator.
    #[error("{n} nodes exceed the generator's limit of {max}")]
    TooManyNodes {
        /// Requested nodes.
        n: usize,
        /// Limit.
        max: usize,
    },
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (0..n).map(|i| format!("{prefix}{i}")).collect()
}

fn built(names: Vec<String>, edges: Vec<(u32, u32)>) -> DiagGraph {
    // Generators only produce in-range, loop-free edges.
    let mut edges = edges;
    edges.sort_unstable();
    edges.dedup();
    DiagGraph::from_sorted_unique(std::sync::Arc::new(names.into()), edges)
}

/// A random digraph with exactly kappa `k`: all ordered pairs in a seeded
/// random order, and the shortest prefix whose graph reaches `k`. Adding an
/// edge raises kappa by at most one (it changes each `|∂S|` by at most
/// one) and never lowers it, so that prefix has kappa exactly `k`.
pub fn random_with_kappa(n: usize, k: usize, seed: u64) -> Result<DiagGraph, GenError> {
    random_with_kappa_progress(n, k, seed, &crate::progress::no_progress)
}

/// [`random_with_kappa`], telling `progress` after each kappa run.
///
/// The shortest prefix is found without looking at long prefixes: kappa
/// `k` needs every in-degree to be at least `k`, so the search starts at
/// the shortest prefix where that holds, gallops forward (doubling the
/// step) until kappa reaches `k`, and bisects the last step. Every graph
/// it builds is a few times the size of the answer, so 3000 nodes with
/// kappa 20 take seconds, not minutes. The result is the same as a
/// bisection over all prefixes would give.
pub fn random_with_kappa_progress(
    n: usize,
    k: usize,
    seed: u64,
    progress: crate::progress::ProgressFn<'_>,
) -> Result<DiagGraph, GenError> {
    if !crate::kappa::enough_nodes(n, k) {
        return Err(GenError::TooFewNodes { n, k });
    }
    if n > GEN_MAX_NODES {
        return Err(GenError::TooManyNodes {
            n,
            max: GEN_MAX_NODES,
        });
    }
    let mut pairs: Vec<(u32, u32)> = (0..n as u32)
        .flat_map(|u| (0..n as u32).filter(move |&v| v != u).map(move |v| (u, v)))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    pairs.shuffle(&mut rng);
    let names = names("p", n);
    let runs = std::cell::Cell::new(0usize);
    let kappa_of = |len: usize| -> usize {
        let g = built(names.clone(), pairs[..len].to_vec());
        runs.set(runs.get() + 1);
        progress(crate::progress::Progress {
            step: "generating, kappa runs",
            done: runs.get() as u64,
            total: 0,
        });
        kappa(&g).map_or(0, |r| r.kappa())
    };
    // Shortest prefix where every node has in-degree >= k.
    let mut indeg = vec![0usize; n];
    let mut short = n;
    let mut start = 0usize;
    if k > 0 {
        for (i, &(_, v)) in pairs.iter().enumerate() {
            indeg[v as usize] += 1;
            if indeg[v as usize] == k {
                short -= 1;
                if short == 0 {
                    start = i + 1;
                    break;
                }
            }
        }
    }
    // Gallop: `lo` is known to be too short (or is `start`, the first
    // candidate), `hi` reaches k. The complete digraph has kappa
    // floor((n-1)/2) >= k, so the gallop ends.
    let total = pairs.len();
    let (mut lo, mut hi) = (start, start);
    let mut step = (start / 4).max(n);
    while hi < total && kappa_of(hi) < k {
        lo = hi + 1;
        hi = (hi + step).min(total);
        step *= 2;
    }
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if kappa_of(mid) >= k {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    Ok(built(names, pairs[..lo].to_vec()))
}

/// The hypercube `Q_d`, every link tested both ways (kappa `d` for `d >= 3`).
pub fn hypercube(d: u32) -> DiagGraph {
    let n = 1u32 << d;
    built(
        names("q", n as usize),
        (0..n)
            .flat_map(|u| (0..d).map(move |b| (u, u ^ (1 << b))))
            .collect(),
    )
}

/// Preparata's `D_{1,t}`: unit `i` tests `i+1, ..., i+t` (mod n).
pub fn d1t(n: usize, t: usize) -> DiagGraph {
    let nn = n as u32;
    built(
        names("u", n),
        (0..nn)
            .flat_map(|u| (1..=t.min(n.saturating_sub(1)) as u32).map(move |d| (u, (u + d) % nn)))
            .collect(),
    )
}

/// The complete digraph `K_n`.
pub fn complete(n: usize) -> DiagGraph {
    let nn = n as u32;
    built(
        names("p", n),
        (0..nn)
            .flat_map(|u| (0..nn).filter(move |&v| v != u).map(move |v| (u, v)))
            .collect(),
    )
}

/// An edge list in the `--graph` format, written to `w` as it is laid out
/// (a complete digraph has `n (n - 1)` lines).
pub fn edge_list(w: &mut impl std::fmt::Write, g: &DiagGraph, comment: &str) -> std::fmt::Result {
    for line in comment.lines() {
        writeln!(w, "# {line}")?;
    }
    for v in g.names() {
        w.write_str(v)?;
        w.write_char('\n')?;
    }
    for &(u, v) in g.edges() {
        w.write_str(&g.names()[u as usize])?;
        w.write_char(' ')?;
        w.write_str(&g.names()[v as usize])?;
        w.write_char('\n')?;
    }
    Ok(())
}

/// A seeded random digraph on `p0..p{n-1}`: each ordered pair is an edge
/// with probability `p` (clamped to `[0, 1]`).
pub fn random_digraph(n: usize, p: f64, seed: u64) -> DiagGraph {
    let p = if p.is_nan() { 0.0 } else { p.clamp(0.0, 1.0) };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut edges = Vec::new();
    for u in 0..n as u32 {
        for v in 0..n as u32 {
            if u != v && rng.random_bool(p) {
                edges.push((u, v));
            }
        }
    }
    built(names("p", n), edges)
}

/// A directed ring on `p0..p{n-1}`: `p{i}` tests `p{i+1}`.
pub fn ring(n: usize) -> DiagGraph {
    let nn = n as u32;
    built(
        names("p", n),
        (0..nn)
            .map(|u| (u, (u + 1) % nn))
            .filter(|&(u, v)| u != v)
            .collect(),
    )
}

/// Two complete digraphs on `m` nodes sharing node `p0`.
pub fn two_cliques(m: usize) -> DiagGraph {
    let n = (2 * m).saturating_sub(1);
    let a: Vec<u32> = (0..m as u32).collect();
    let b: Vec<u32> = std::iter::once(0).chain(m as u32..n as u32).collect();
    let mut edges = Vec::new();
    for side in [&a, &b] {
        for &u in side.iter() {
            for &v in side.iter() {
                if u != v {
                    edges.push((u, v));
                }
            }
        }
    }
    built(names("p", n), edges)
}

/// A spec of `modules` modules at 10 Hz over `steps` steps: each compared
/// (symmetric) with the next `offsets` modules, and with its own previous
/// two outputs (temporal tests with lag 1 and 2). Costs 1 to 5 by a fixed
/// rule, so the spec is the same every time.
pub fn stack_yaml(modules: usize, offsets: usize, steps: u64) -> String {
    use std::fmt::Write;
    let mut s = format!("name: stack\nwindow: {{ steps: {steps} }}\nmodules:\n");
    for i in 0..modules {
        let _ = writeln!(s, "  - {{ name: m{i}, rate_hz: 10 }}");
    }
    s += "tests:\n";
    for i in 0..modules {
        for d in 1..=offsets {
            let j = (i + d) % modules;
            let _ = writeln!(
                s,
                "  - {{ name: c{i}-{j}, between: [m{i}, m{j}], cost: {} }}",
                1 + (i * 7 + d * 3) % 5
            );
        }
        let _ = writeln!(
            s,
            "  - {{ name: t{i}, between: [m{i}, m{i}], lag: 1, kind: temporal }}"
        );
        let _ = writeln!(
            s,
            "  - {{ name: s{i}, between: [m{i}, m{i}], lag: 2, kind: temporal }}"
        );
    }
    s
}

/// A seeded planning spec: `modules` modules at 10 Hz over `steps` steps,
/// a temporal self-test per module and symmetric comparisons with the
/// neighbours at each distance in `distances`, with random costs.
pub fn ring_stack_yaml(modules: usize, distances: &[usize], steps: u64, seed: u64) -> String {
    use std::fmt::Write;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = format!("name: ring-stack\nwindow: {{ steps: {steps} }}\nmodules:\n");
    for i in 0..modules {
        let _ = writeln!(s, "  - {{ name: m{i}, rate_hz: 10 }}");
    }
    s += "tests:\n";
    let mut k = 0;
    for i in 0..modules {
        let _ = writeln!(
            s,
            "  - {{ name: t{k}, between: [m{i}, m{i}], lag: 1, kind: temporal, cost: {} }}",
            rng.random_range(1..=4)
        );
        k += 1;
    }
    for &d in distances {
        for i in 0..modules {
            let j = (i + d) % modules.max(1);
            let _ = writeln!(
                s,
                "  - {{ name: t{k}, between: [m{i}, m{j}], kind: output-consistency, cost: {} }}",
                rng.random_range(1..=6)
            );
            k += 1;
        }
    }
    s
}

/// The rates a generated full-stack spec draws its modules' rates from.
pub const STACK_RATES_HZ: [u32; 6] = [5, 10, 20, 30, 50, 100];

/// A seeded full-stack planning spec: `modules` modules with rates drawn
/// from [`STACK_RATES_HZ`], `tests` candidate tests (about half symmetric
/// output comparisons, three tenths one-way input-admissibility checks, one
/// fifth temporal tests with lag 1 or 2, half of those a module against its
/// own earlier output), costs drawn from 0.5 to 5 in steps of 0.1, over
/// `steps` steps of the slowest module. The mix is the one architecture
/// reviews bring: many cheap comparisons, fewer checks of inputs, some
/// history.
pub fn full_stack_yaml(modules: usize, tests: usize, steps: u64, seed: u64) -> String {
    use std::fmt::Write;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let modules = modules.max(2);
    let mut s = format!(
        "# generated: persys-plan gen spec --modules {modules} --tests {tests} --steps {steps} --seed {seed}\n\
         name: full-stack-{modules}-{tests}-{seed}\nwindow: {{ steps: {steps} }}\nmodules:\n"
    );
    for i in 0..modules {
        let rate = STACK_RATES_HZ[rng.random_range(0..STACK_RATES_HZ.len())];
        let _ = writeln!(s, "  - {{ name: m{i}, rate_hz: {rate} }}");
    }
    s += "tests:\n";
    for k in 0..tests {
        let a = rng.random_range(0..modules);
        let mut b = rng.random_range(0..modules - 1);
        if b >= a {
            b += 1;
        }
        let cost = f64::from(rng.random_range(5u32..=50)) / 10.0;
        let roll = rng.random_range(0..10);
        let body = if roll < 5 {
            format!("between: [m{a}, m{b}], kind: output-consistency")
        } else if roll < 8 {
            format!("tester: m{a}, tested: m{b}, kind: input-admissibility")
        } else {
            let lag = rng.random_range(1..=2);
            if rng.random_bool(0.5) {
                format!("between: [m{a}, m{a}], lag: {lag}, kind: temporal")
            } else {
                format!("tester: m{a}, tested: m{b}, lag: {lag}, kind: temporal")
            }
        };
        let _ = writeln!(s, "  - {{ name: t{k}, {body}, cost: {cost} }}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The galloping search returns the same graph as a bisection over
    /// every prefix of the same shuffled pairs.
    #[test]
    fn galloping_equals_full_bisection() {
        for (n, k) in [(5, 2), (9, 3), (13, 4), (21, 6), (30, 3)] {
            for seed in 0..4 {
                let got = random_with_kappa(n, k, seed).unwrap();
                let mut pairs: Vec<(u32, u32)> = (0..n as u32)
                    .flat_map(|u| (0..n as u32).filter(move |&v| v != u).map(move |v| (u, v)))
                    .collect();
                pairs.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
                let kappa_of = |len: usize| {
                    kappa(&built(names("p", n), pairs[..len].to_vec())).map_or(0, |r| r.kappa())
                };
                let (mut lo, mut hi) = (0, pairs.len());
                while lo < hi {
                    let mid = (lo + hi) / 2;
                    if kappa_of(mid) >= k {
                        hi = mid;
                    } else {
                        lo = mid + 1;
                    }
                }
                let want = built(names("p", n), pairs[..lo].to_vec());
                assert_eq!(got.edges(), want.edges(), "n={n} k={k} seed={seed}");
            }
        }
    }
}
