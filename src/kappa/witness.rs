//! Certificates: a pair of fault sets that no test tells apart.
//!
//! From a set `S` with `ceil(|S|/2) + |∂S| = kappa + 1` (docs/theory.md section
//! 2), split `S` into `A` (the first `ceil(|S|/2)` nodes) and `B`, put
//! `C = ∂S`, `F1 = A ∪ C`, `F2 = B ∪ C`. Every tester of `S` outside `S` is
//! in `C ⊆ F1 ∩ F2`, so the pair produces a common syndrome and the graph is
//! not `(kappa + 1)`-diagnosable.
//!
//! `F1` always has `kappa + 1` nodes. `F2` has `kappa + 1` too when `|S|` is
//! even; when `|S| >= 3` is odd one node of `A` is added to `F2` (the pair
//! still differs on `S` minus that node, and nothing outside tests it); when
//! `S = {v}`, a node `y` whose testers all lie in `F1` is added if one
//! exists. Otherwise `|F2| = kappa`, which certifies the same thing: two
//! different sets of size at most `kappa + 1` share a syndrome.

use serde::Serialize;

use crate::graph::{DiagGraph, NodeId};

/// Two different fault sets of size at most `kappa + 1` with a common
/// syndrome, and the set `S = F1 Δ F2`-core they were built from.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Witness {
    f1: Vec<NodeId>,
    f2: Vec<NodeId>,
    set: Vec<NodeId>,
    boundary: Vec<NodeId>,
}

/// `∂S = N⁻(S) \ S`, sorted.
pub fn boundary(g: &DiagGraph, set: &[NodeId]) -> Vec<NodeId> {
    let mut in_s = vec![false; g.node_count()];
    for v in set {
        in_s[v.index()] = true;
    }
    let mut b: Vec<NodeId> = Vec::new();
    let mut seen = vec![false; g.node_count()];
    for &v in set {
        for &u in g.testers(v) {
            if !in_s[u as usize] && !seen[u as usize] {
                seen[u as usize] = true;
                b.push(NodeId(u));
            }
        }
    }
    b.sort_unstable();
    b
}

/// `ceil(|S|/2) + |∂S|`, the value the closed form minimises.
pub fn set_value(g: &DiagGraph, set: &[NodeId]) -> usize {
    set.len().div_ceil(2) + boundary(g, set).len()
}

impl Witness {
    /// First fault set (sorted).
    pub fn f1(&self) -> &[NodeId] {
        &self.f1
    }
    /// Second fault set (sorted).
    pub fn f2(&self) -> &[NodeId] {
        &self.f2
    }
    /// The minimising set `S` (sorted): these executions are observed by
    /// too few testers outside themselves.
    pub fn set(&self) -> &[NodeId] {
        &self.set
    }
    /// `∂S`: the testers of `S` outside `S` (sorted), faulty in both sets.
    pub fn boundary(&self) -> &[NodeId] {
        &self.boundary
    }
    /// `ceil(|S|/2) + |∂S|`: the value that bounds kappa (kappa + 1 for a
    /// minimising set).
    pub fn value(&self) -> usize {
        self.set.len().div_ceil(2) + self.boundary.len()
    }

    /// Builds the certificate pair from a non-empty set `S`.
    pub fn from_set(g: &DiagGraph, set: &[NodeId]) -> Witness {
        let mut set = set.to_vec();
        set.sort_unstable();
        set.dedup();
        let c = boundary(g, &set);
        let half = set.len().div_ceil(2);
        let (a, b) = set.split_at(half);
        let mut f1: Vec<NodeId> = a.iter().chain(c.iter()).copied().collect();
        let mut f2: Vec<NodeId> = b.iter().chain(c.iter()).copied().collect();
        if set.len() % 2 == 1 {
            if set.len() >= 3 {
                f2.push(a[a.len() - 1]);
            } else if let Some(y) = pad_single(g, &f1) {
                f2.push(y);
            }
        }
        f1.sort_unstable();
        f2.sort_unstable();
        Witness {
            f1,
            f2,
            set,
            boundary: c,
        }
    }

    /// Whether the pair really is indistinguishable and different: the check
    /// a reviewer can run independently of how it was found.
    pub fn verify(&self, g: &DiagGraph) -> bool {
        self.f1 != self.f2 && g.indistinguishable(&self.f1, &self.f2)
    }

    /// A syndrome both fault sets can produce, one bit per edge of `g` (in
    /// `g.edges()` order; true = test failed). A tester outside both sets
    /// reports the truth (the same under both); a tester faulty only under
    /// `F1` reports what is true under `F2`, and vice versa; a tester faulty
    /// under both reports the truth under `F1`.
    pub fn common_syndrome(&self, g: &DiagGraph) -> Vec<bool> {
        let n = g.node_count();
        let mut in1 = vec![false; n];
        let mut in2 = vec![false; n];
        for v in &self.f1 {
            in1[v.index()] = true;
        }
        for v in &self.f2 {
            in2[v.index()] = true;
        }
        g.edges()
            .iter()
            .map(|&(u, w)| {
                let (u, w) = (u as usize, w as usize);
                if in1[u] && !in2[u] {
                    in2[w]
                } else {
                    in1[w]
                }
            })
            .collect()
    }
}

/// For `S = {v}` (so `F1 = {v} ∪ testers(v)`), a node `y ∉ F1` all of whose
/// testers are in `F1`, if any: then `F2 = testers(v) ∪ {y}` also works.
fn pad_single(g: &DiagGraph, f1: &[NodeId]) -> Option<NodeId> {
    let mut in1 = vec![false; g.node_count()];
    for v in f1 {
        in1[v.index()] = true;
    }
    (0..g.node_count() as u32)
        .map(NodeId)
        .find(|&y| !in1[y.index()] && g.testers(y).iter().all(|&u| in1[u as usize]))
}
