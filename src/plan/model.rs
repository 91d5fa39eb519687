//! The MILP of docs/theory.md §5 and its LP relaxation, through good_lp.
//!
//! Rows are kept solver-independent ([`Rows`]) because good_lp's `solve`
//! consumes the model: each round rebuilds it from the row set, which costs
//! nothing measurable next to branch and bound.

use std::collections::HashMap;

use good_lp::{
    variable, Expression, ProblemVariables, ResolutionError, SolutionStatus, SolverModel, Variable,
};

use super::settings::SolverChoice;

/// A term of an in-degree row: one test's variable, or a group variable
/// `y_T <= sum_{k in T} x_k` standing for "some test of `T` is selected".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Term {
    Test(u32),
    Group(u32),
}

/// A row the planner found for its MILP.
#[derive(Clone, Debug)]
pub(crate) enum Found {
    /// A cut: tests of which every design selects [`Rows::cover`].
    Cut(Vec<u32>),
    /// A lost-test in-degree row: a node's testers, each as its allowed
    /// tests but the lost one; every robust design keeps the target's
    /// number of them.
    Lost(Vec<Vec<u32>>),
}

/// The row set of the planning MILP, independent of the solver.
#[derive(Clone, Debug, Default)]
pub(crate) struct Rows {
    pub costs: Vec<f64>,
    pub allowed: Vec<bool>,
    pub fixed: Vec<bool>,
    pub groups: Vec<Vec<u32>>,
    group_index: HashMap<Vec<u32>, u32>,
    /// Distinct in-degree rows (`sum terms >= K`).
    pub indeg: Vec<Vec<Term>>,
    indeg_index: HashMap<Vec<Term>, ()>,
    /// Distinguishability cuts (`sum_{k in cut} x_k >= cover`), each with
    /// the smallest target it was derived for: a cut from a violated set of
    /// target `K` is valid for every target `>= K`, not below.
    pub cuts: Vec<(Vec<u32>, usize)>,
    /// How many tests of every cut a design selects: 1 for K-diagnosable
    /// designs, 2 for K-robust ones (docs/theory.md §12). Each cut is the
    /// tests entering a set `S` from outside `S ∪ B` for some `B` too small
    /// for `S`, and both counts hold for every such cut.
    pub cover: u32,
    cut_index: HashMap<Vec<u32>, usize>,
    /// Lost-test in-degree rows (`sum terms >= K`, robust planners only):
    /// per node and test `t`, the node's testers with `t` left out of
    /// each tester's tests (docs/theory.md §12).
    pub lost_indeg: Vec<Vec<Term>>,
    lost_indeg_index: HashMap<Vec<Term>, ()>,
    /// Robust in-degree rows (`sum m_k x_k >= K + 1`): per node, each test
    /// with the number of its edges into the node (docs/theory.md §12).
    pub robust: Vec<Vec<(u32, u32)>>,
    robust_index: HashMap<Vec<(u32, u32)>, ()>,
}

impl Rows {
    pub fn new(costs: Vec<f64>, allowed: Vec<bool>, fixed: Vec<bool>) -> Self {
        Rows {
            costs,
            allowed,
            fixed,
            cover: 1,
            ..Default::default()
        }
    }

    /// Adds the in-degree row of one node, given the allowed test sets of
    /// its incoming edges. Identical rows (common in unrolled graphs) are
    /// stored once.
    pub fn add_indeg(&mut self, edge_sets: Vec<Vec<u32>>) {
        let row = self.terms(edge_sets);
        if self.indeg_index.insert(row.clone(), ()).is_none() {
            self.indeg.push(row);
        }
    }

    /// Adds a lost-test in-degree row, given the allowed test sets of a
    /// node's incoming edges with the lost test left out. Identical rows
    /// are stored once.
    pub fn add_lost_indeg(&mut self, edge_sets: Vec<Vec<u32>>) -> bool {
        let row = self.terms(edge_sets);
        let new = self.lost_indeg_index.insert(row.clone(), ()).is_none();
        if new {
            self.lost_indeg.push(row);
        }
        new
    }

    /// The sorted terms of an in-degree row, each group given its variable.
    fn terms(&mut self, edge_sets: Vec<Vec<u32>>) -> Vec<Term> {
        let mut row: Vec<Term> = Vec::with_capacity(edge_sets.len());
        for set in edge_sets {
            match set.len() {
                0 => {}
                1 => row.push(Term::Test(set[0])),
                _ => {
                    let next = self.groups.len() as u32;
                    let id = *self.group_index.entry(set.clone()).or_insert(next);
                    if id == next {
                        self.groups.push(set);
                    }
                    row.push(Term::Group(id));
                }
            }
        }
        row.sort_unstable();
        row
    }

    /// Adds a cut valid for targets `>= target`; false if it was already
    /// present for a target at most `target`.
    pub fn add_cut(&mut self, mut cut: Vec<u32>, target: usize) -> bool {
        cut.sort_unstable();
        cut.dedup();
        match self.cut_index.get(&cut) {
            Some(&i) if self.cuts[i].1 <= target => false,
            Some(&i) => {
                self.cuts[i].1 = target;
                true
            }
            None => {
                self.cut_index.insert(cut.clone(), self.cuts.len());
                self.cuts.push((cut, target));
                true
            }
        }
    }

    /// Adds a found row (a cut valid for targets `>= target`, or a
    /// lost-test row, valid for every target); false if it was present.
    pub fn add_found(&mut self, row: Found, target: usize) -> bool {
        match row {
            Found::Cut(cut) => self.add_cut(cut, target),
            Found::Lost(sets) => self.add_lost_indeg(sets),
        }
    }

    /// By how much the LP point `x` falls short of a found row for
    /// `target` (positive when it violates it). A group's term is valued
    /// at its best, the sum of its tests capped at 1.
    pub fn shortfall(&self, row: &Found, x: &[f64], target: usize) -> f64 {
        let value = |k: &u32| x.get(*k as usize).copied().unwrap_or(0.0);
        match row {
            Found::Cut(cut) => {
                let mut cut = cut.clone();
                cut.sort_unstable();
                cut.dedup();
                f64::from(self.cover) - cut.iter().map(value).sum::<f64>()
            }
            Found::Lost(sets) => {
                let have: f64 = sets
                    .iter()
                    .map(|set| set.iter().map(value).sum::<f64>().min(1.0))
                    .sum();
                target as f64 - have
            }
        }
    }

    /// Adds a robust in-degree row: `(test, edges into the node)` pairs.
    /// Identical rows are stored once.
    pub fn add_robust(&mut self, mut row: Vec<(u32, u32)>) {
        row.sort_unstable();
        if !row.is_empty() && self.robust_index.insert(row.clone(), ()).is_none() {
            self.robust.push(row);
        }
    }

    /// Selection `sel` with tests added until it meets every row valid
    /// for `target` (cuts, in-degree rows, a robust planner's lost-test
    /// rows), greedily: each time the allowed test that helps the most
    /// unmet rows per unit of cost (a free one first; the first in id
    /// order among equals). Every row is monotone in the tests, so this is
    /// a point of the MILP for `target`; `None` when an unmet row has no
    /// allowed test left that helps it (then no selection meets it).
    pub fn mended(&self, mut sel: Vec<bool>, target: usize) -> Option<Vec<bool>> {
        if sel.len() != self.costs.len() {
            return None;
        }
        for (k, on) in sel.iter_mut().enumerate() {
            *on = self.allowed[k] && (*on || self.fixed[k]);
        }
        let cover = self.cover as usize;
        let mut helps = vec![0u32; sel.len()];
        let mut group_on = vec![false; self.groups.len()];
        loop {
            helps.fill(0);
            let mut unmet = false;
            let open = |k: u32, sel: &[bool]| self.allowed[k as usize] && !sel[k as usize];
            for (cut, _) in self.cuts.iter().filter(|(_, from)| *from <= target) {
                if cut.iter().filter(|&&k| sel[k as usize]).count() < cover {
                    unmet = true;
                    for &k in cut.iter().filter(|&&k| open(k, &sel)) {
                        helps[k as usize] += 1;
                    }
                }
            }
            if target > 0 {
                for (on, g) in group_on.iter_mut().zip(&self.groups) {
                    *on = g.iter().any(|&k| sel[k as usize]);
                }
                for row in self.indeg.iter().chain(&self.lost_indeg) {
                    let have = row
                        .iter()
                        .filter(|t| match **t {
                            Term::Test(k) => sel[k as usize],
                            Term::Group(g) => group_on[g as usize],
                        })
                        .count();
                    if have >= target {
                        continue;
                    }
                    unmet = true;
                    for t in row {
                        match *t {
                            Term::Test(k) if open(k, &sel) => helps[k as usize] += 1,
                            Term::Group(g) if !group_on[g as usize] => {
                                for &k in self.groups[g as usize].iter().filter(|&&k| open(k, &sel))
                                {
                                    helps[k as usize] += 1;
                                }
                            }
                            _ => {}
                        }
                    }
                }
                for row in &self.robust {
                    let have: u64 = row
                        .iter()
                        .filter(|&&(k, _)| sel[k as usize])
                        .map(|&(_, m)| u64::from(m))
                        .sum();
                    if have > target as u64 {
                        continue;
                    }
                    unmet = true;
                    for &(k, m) in row {
                        if m > 0 && open(k, &sel) {
                            helps[k as usize] += 1;
                        }
                    }
                }
            }
            if !unmet {
                return Some(sel);
            }
            // The best ratio helps / cost, compared as products so that a
            // free test wins without a division by zero.
            let mut best: Option<usize> = None;
            for k in (0..sel.len()).filter(|&k| helps[k] > 0) {
                let better = match best {
                    None => true,
                    Some(b) => {
                        f64::from(helps[k]) * self.costs[b] > f64::from(helps[b]) * self.costs[k]
                    }
                };
                if better {
                    best = Some(k);
                }
            }
            sel[best?] = true;
        }
    }

    /// The exchanges of design `base` (which meets every row) that still
    /// meet every row valid for `target`: a selected test `a` that is not
    /// required and has a nonzero cost, left out for a set `S` of at most
    /// [`EXCHANGE_SIZE`] unselected allowed tests costing at most `a`'s
    /// cost plus `slack`, with `base` less `a` plus `S` meeting every row
    /// and no smaller part of `S` doing so. With `earlier`, every test of
    /// `S` comes before `a` (so the exchange comes before `base` in test
    /// order). In order of `a` from the last test, then of `S` by size,
    /// then by its tests from the first; the first `limit` that `keep`
    /// accepts.
    ///
    /// Only the rows holding `a` can fail when `a` is left out, and only
    /// those that do fail need `S`: each step adds a test of the first
    /// failing row, so every minimal `S` is reached (one of its tests lies
    /// in that row, or the row would still fail).
    pub fn exchanges(
        &self,
        base: &[bool],
        target: usize,
        slack: f64,
        earlier: bool,
        mut keep: impl FnMut(usize, &[usize]) -> bool,
        limit: usize,
    ) -> Vec<(usize, Vec<usize>)> {
        let n = self.costs.len();
        let mut out = Vec::new();
        if base.len() != n || limit == 0 {
            return out;
        }
        let flat = self.flat(target);
        let mut rows_with: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (r, row) in flat.iter().enumerate() {
            for (tests, _) in &row.terms {
                for &k in tests {
                    let list = &mut rows_with[k as usize];
                    if list.last() != Some(&r) {
                        list.push(r);
                    }
                }
            }
        }
        let mut sel = base.to_vec();
        for a in (0..n).rev() {
            if !sel[a] || self.fixed[a] || !self.allowed[a] || self.costs[a] == 0.0 {
                continue;
            }
            sel[a] = false;
            let broken: Vec<&FlatRow> = rows_with[a]
                .iter()
                .map(|&r| &flat[r])
                .filter(|row| row.have(&sel) < row.need)
                .collect();
            let search = Exchange {
                allowed: &self.allowed,
                costs: &self.costs,
                broken: &broken,
                below: if earlier { a } else { n },
                skip: a,
            };
            let mut found = Vec::new();
            search.extend(&mut sel, &mut Vec::new(), self.costs[a] + slack, &mut found);
            found.sort_by(|x: &Vec<usize>, y| x.len().cmp(&y.len()).then_with(|| x.cmp(y)));
            found.dedup();
            for set in found {
                if keep(a, &set) {
                    out.push((a, set));
                    if out.len() == limit {
                        return out;
                    }
                }
            }
            sel[a] = true;
        }
        out
    }

    /// Every row valid for `target` in one form (see [`FlatRow`]).
    fn flat(&self, target: usize) -> Vec<FlatRow> {
        let mut out = Vec::new();
        let cover = u64::from(self.cover);
        for (cut, valid_from) in &self.cuts {
            if *valid_from <= target {
                out.push(FlatRow {
                    terms: cut.iter().map(|&k| (vec![k], 1)).collect(),
                    need: cover,
                });
            }
        }
        if target == 0 {
            return out;
        }
        for row in self.indeg.iter().chain(&self.lost_indeg) {
            let terms = row
                .iter()
                .map(|t| match *t {
                    Term::Test(k) => (vec![k], 1),
                    Term::Group(g) => (self.groups[g as usize].clone(), 1),
                })
                .collect();
            out.push(FlatRow {
                terms,
                need: target as u64,
            });
        }
        for row in &self.robust {
            out.push(FlatRow {
                terms: row.iter().map(|&(k, m)| (vec![k], u64::from(m))).collect(),
                need: target as u64 + 1,
            });
        }
        out
    }

    /// Number of found rows valid for `target`: the cuts and the
    /// lost-test in-degree rows.
    pub fn cuts_for(&self, target: usize) -> usize {
        self.cuts.iter().filter(|(_, t)| *t <= target).count() + self.lost_indeg.len()
    }
}

/// A row of the planning MILP as weighted terms: a term counts its weight
/// when a design selects any of its tests, and the row holds when the
/// counted weights reach `need` (a cut's tests weigh 1 each against the
/// cover; an in-degree row's testers 1 each against the target; a robust
/// row's tests their edges into the node against the target plus one).
struct FlatRow {
    terms: Vec<(Vec<u32>, u64)>,
    need: u64,
}

/// Tests an exchange adds at most ([`Rows::exchanges`]): the answers the
/// 100-module kappa-5 robust plans' tie MILPs found were one test for one,
/// two or three of the same total cost, and larger ones (three for four,
/// five for four), which a search this size would not reach.
pub const EXCHANGE_SIZE: usize = 3;

/// The search of [`Rows::exchanges`] for one left-out test.
struct Exchange<'r> {
    allowed: &'r [bool],
    costs: &'r [f64],
    /// The rows the left-out test held that fail without it.
    broken: &'r [&'r FlatRow],
    /// Tests at or after this index are not added.
    below: usize,
    /// The left-out test.
    skip: usize,
}

impl Exchange<'_> {
    /// Adds tests of the first failing row to `sel` (recorded in `set`)
    /// within `budget`; each set after which no row fails, and that no
    /// test of it can leave, goes to `found`, sorted.
    fn extend(
        &self,
        sel: &mut [bool],
        set: &mut Vec<usize>,
        budget: f64,
        found: &mut Vec<Vec<usize>>,
    ) {
        let Some(row) = self.broken.iter().find(|row| row.have(sel) < row.need) else {
            if !set.is_empty() && self.minimal(sel, set) {
                let mut s = set.clone();
                s.sort_unstable();
                found.push(s);
            }
            return;
        };
        if set.len() == EXCHANGE_SIZE {
            return;
        }
        for (tests, _) in &row.terms {
            for &k in tests {
                let k = k as usize;
                if sel[k]
                    || k == self.skip
                    || k >= self.below
                    || !self.allowed[k]
                    || self.costs[k] > budget
                {
                    continue;
                }
                sel[k] = true;
                set.push(k);
                self.extend(sel, set, budget - self.costs[k], found);
                set.pop();
                sel[k] = false;
            }
        }
    }

    /// Whether every test of `set` is needed: without any one of them, a
    /// row fails.
    fn minimal(&self, sel: &mut [bool], set: &[usize]) -> bool {
        set.iter().all(|&k| {
            sel[k] = false;
            let fails = self.broken.iter().any(|row| row.have(sel) < row.need);
            sel[k] = true;
            fails
        })
    }
}

impl FlatRow {
    fn have(&self, sel: &[bool]) -> u64 {
        self.terms
            .iter()
            .filter(|(tests, _)| tests.iter().any(|&k| sel[k as usize]))
            .map(|&(_, w)| w)
            .sum()
    }
}

/// What the MILP solver reported about the last MILP it solved (see the
/// [planner's documentation](super)); HiGHS only (CBC through good_lp does not report
/// them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MilpStats {
    pub(crate) status: MilpStatus,
    pub(crate) objective: f64,
    pub(crate) best_bound: f64,
    pub(crate) gap: f64,
    pub(crate) nodes: u64,
}

/// HiGHS's model status at the end of a MILP: optimal, or the limit that
/// stopped it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MilpStatus {
    /// Solved to optimality.
    Optimal,
    /// The time limit.
    TimeLimit,
    /// A solution-count limit.
    SolutionLimit,
    /// Interrupted.
    Interrupt,
    /// The iteration limit.
    IterationLimit,
    /// The memory limit.
    MemoryLimit,
}

impl MilpStatus {
    /// The JSON and text spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            MilpStatus::Optimal => "optimal",
            MilpStatus::TimeLimit => "time_limit",
            MilpStatus::SolutionLimit => "solution_limit",
            MilpStatus::Interrupt => "interrupt",
            MilpStatus::IterationLimit => "iteration_limit",
            MilpStatus::MemoryLimit => "memory_limit",
        }
    }
}

impl MilpStats {
    /// HiGHS's model status: optimal, or the limit that stopped it.
    pub fn status(&self) -> MilpStatus {
        self.status
    }
    /// Whether HiGHS ended with status optimal (else a limit stopped it).
    pub fn proven(&self) -> bool {
        self.status == MilpStatus::Optimal
    }
    /// The objective of HiGHS's incumbent (the cost of the MILP's point,
    /// before the planner drops free tests or prefers a cheaper fallback).
    pub fn objective(&self) -> f64 {
        self.objective
    }
    /// HiGHS's best (dual) bound: no design reaching the target costs less,
    /// within the solver's tolerances.
    pub fn best_bound(&self) -> f64 {
        self.best_bound
    }
    /// HiGHS's relative gap, `|objective - best_bound| / |objective|`
    /// (infinite with no incumbent).
    pub fn gap(&self) -> f64 {
        self.gap
    }
    /// Branch-and-bound nodes HiGHS explored in that solve.
    pub fn nodes(&self) -> u64 {
        self.nodes
    }
}

/// What the MILP solver returned.
pub(crate) enum MilpOutcome {
    /// Proven optimal for the current rows.
    Optimal(Vec<bool>, Option<MilpStats>),
    /// Stopped by the time limit, with the best feasible point if any.
    TimeLimit(Option<Vec<bool>>, Option<MilpStats>),
    /// The rows admit no design (cannot happen once the full design is
    /// known to reach the target; reported as a solver fault).
    Infeasible,
    /// The solver failed.
    Failed(super::error::SolverError),
}

/// What a tie query adds to the MILP (docs/theory.md §5, ties): designs
/// of cost at most `cap` that are not supersets of the designs in `avoid`,
/// and, with `below`, come before that design in test order.
#[derive(Clone, Debug, Default)]
pub(crate) struct TieQuery {
    /// The cost no answer may exceed (the optimum, with the solver's
    /// tolerance).
    pub cap: f64,
    /// Designs found so far: an answer leaves out a test of each (of its
    /// tests that are not required).
    pub avoid: Vec<Vec<bool>>,
    /// A design the answer must precede in test order: at the last test
    /// where the two differ, the answer leaves it out.
    pub below: Option<Vec<bool>>,
    /// Branch-and-bound nodes the solver may explore.
    pub max_nodes: u64,
    /// The objective of a query with `below`: the test order (answers
    /// early in test order, so few steps follow) when true, else the cost.
    pub by_order: bool,
}

struct Built {
    vars: ProblemVariables,
    x: Vec<Option<Variable>>,
    /// The solver column of each test's variable: variables become columns
    /// in the order they are added, and the tests' come first.
    xcol: Vec<Option<usize>>,
    constraints: Vec<good_lp::Constraint>,
    objective: Expression,
}

fn build(
    rows: &Rows,
    target: usize,
    integer: bool,
    with_cuts: bool,
    query: Option<&TieQuery>,
) -> Built {
    let mut vars = ProblemVariables::new();
    let n = rows.costs.len();
    let x: Vec<Option<Variable>> = (0..n)
        .map(|k| {
            rows.allowed[k].then(|| {
                let lo = if rows.fixed[k] { 1.0 } else { 0.0 };
                let def = variable().min(lo).max(1.0);
                vars.add(if integer { def.integer() } else { def })
            })
        })
        .collect();
    let mut next_col = 0;
    let xcol = x
        .iter()
        .map(|v| {
            v.map(|_| {
                next_col += 1;
                next_col - 1
            })
        })
        .collect();
    let mut constraints = Vec::new();
    let sum_of = |set: &[u32]| -> Expression {
        let mut e = Expression::with_capacity(set.len());
        for &k in set {
            if let Some(v) = x[k as usize] {
                e.add_mul(1.0, v);
            }
        }
        e
    };
    let mut y: Vec<Variable> = Vec::with_capacity(rows.groups.len());
    for g in &rows.groups {
        let yv = vars.add(variable().min(0.0).max(1.0));
        let mut lhs = sum_of(g);
        lhs.add_mul(-1.0, yv);
        constraints.push(lhs.geq(0.0));
        y.push(yv);
    }
    // An in-degree row's testers: a test's variable or a group's.
    let testers = |row: &[Term]| -> Expression {
        let mut e = Expression::with_capacity(row.len());
        for t in row {
            match *t {
                Term::Test(k) => {
                    if let Some(v) = x[k as usize] {
                        e.add_mul(1.0, v);
                    }
                }
                Term::Group(g) => e.add_mul(1.0, y[g as usize]),
            }
        }
        e
    };
    if target > 0 {
        for row in &rows.indeg {
            constraints.push(testers(row).geq(target as f64));
        }
    }
    for (cut, valid_from) in &rows.cuts {
        if with_cuts && *valid_from <= target {
            constraints.push(sum_of(cut).geq(f64::from(rows.cover)));
        }
    }
    if with_cuts && target > 0 {
        for row in &rows.lost_indeg {
            constraints.push(testers(row).geq(target as f64));
        }
        for row in &rows.robust {
            let mut e = Expression::with_capacity(row.len());
            for &(k, m) in row {
                if let Some(v) = x[k as usize] {
                    // A test alone meeting the row needs no larger
                    // coefficient: the same integer points, a tighter LP.
                    e.add_mul(f64::from(m).min(target as f64 + 1.0), v);
                }
            }
            constraints.push(e.geq(target as f64 + 1.0));
        }
    }
    let mut objective = Expression::with_capacity(n);
    for (v, &c) in x.iter().zip(&rows.costs) {
        if let Some(v) = v {
            objective.add_mul(c, *v);
        }
    }
    if let Some(q) = query {
        objective = tie_rows(rows, &x, q, &mut vars, &mut constraints, objective);
    }
    Built {
        vars,
        x,
        xcol,
        constraints,
        objective,
    }
}

/// The weight of the last test in a tie query's order tie-break (test `k`
/// of `n` weighs `TIE_BREAK * (k + 1) / n`). A tie query's answer only
/// has to meet the query, so the objective steers the search and decides
/// nothing.
const TIE_BREAK: f64 = 1e-3;

/// The rows of a tie query; returns the query's objective.
///
/// "Before `D` in test order" is a disjunction over the tests `p` of `D`
/// that may be left out: `x_p = 0` and `x_j = D_j` for every `j > p`. A
/// binary `z_p` picks the disjunct (`sum z_p = 1`); `a_j`, the sum of
/// `z_p` over `p < j`, is 1 when test `j` lies after the chosen `p` and so
/// must agree with `D`. The prefix sums are chained (each position's sum is
/// its `z` plus the previous position's sum), so the rows stay linear in
/// size.
fn tie_rows(
    rows: &Rows,
    x: &[Option<Variable>],
    q: &TieQuery,
    vars: &mut ProblemVariables,
    constraints: &mut Vec<good_lp::Constraint>,
    cost: Expression,
) -> Expression {
    // Any answer meeting a query is acceptable. A query for a design
    // before another takes the test order's objective, so that its answers
    // come early in test order and few steps are needed.
    let free = |k: usize| x[k].filter(|_| !rows.fixed[k]);
    // The cost leads the objective (its bound meets the cap, see below),
    // with the test order as a tie-break weighing at most 1e-3 per test:
    // among the points the search reaches first, early ones are preferred,
    // so the designs found are early in test order and fewer steps towards
    // the first are needed. Measured on the 100-module kappa-5 robust plan
    // (seed 3): see docs/performance.md.
    let n = x.len().max(1) as f64;
    let cost_obj = cost.clone() + order_objective(x, |k| TIE_BREAK * (k + 1) as f64 / n);
    constraints.push(cost.leq(q.cap));
    for design in &q.avoid {
        let mut e = Expression::default();
        let mut count = 0.0;
        for k in (0..x.len()).filter(|&k| design[k]) {
            if let Some(v) = free(k) {
                e.add_mul(1.0, v);
                count += 1.0;
            }
        }
        constraints.push(e.leq(count - 1.0));
    }
    let Some(d) = &q.below else {
        // Measured: with the cost as objective, HiGHS's bound meets the
        // cap and settles "no other design" at the root (the 40-module
        // robust plan's query: 0.2 s, against 1 to 3 s with the order's
        // objective, whose bound says nothing about the cap).
        return cost_obj;
    };
    let n = x.len();
    // before[j]: the expression a_j, the sum of z_p over the positions
    // p < j (None while no position lies before j).
    let mut before: Vec<Option<Expression>> = vec![None; n];
    let mut z_of: Vec<Option<Variable>> = vec![None; n];
    let mut pick = Expression::default();
    let mut prefix: Option<Variable> = None;
    for j in 0..n {
        before[j] = prefix.map(Expression::from);
        if d[j] && free(j).is_some() {
            let z = vars.add(variable().binary());
            pick.add_mul(1.0, z);
            z_of[j] = Some(z);
            let s = vars.add(variable().min(0.0).max(1.0));
            let mut chain = Expression::from(s);
            chain.add_mul(-1.0, z);
            if let Some(prev) = prefix {
                chain.add_mul(-1.0, prev);
            }
            constraints.push(chain.eq(0.0));
            prefix = Some(s);
        }
    }
    constraints.push(pick.eq(1.0));
    for j in 0..n {
        let Some(v) = free(j) else { continue };
        if let Some(z) = z_of[j] {
            // Left out when picked; kept when an earlier test is picked.
            constraints.push((Expression::from(v) + z).leq(1.0));
            if let Some(a) = before[j].clone() {
                constraints.push((Expression::from(v) - a).geq(0.0));
            }
        } else if let Some(a) = before[j].clone() {
            constraints.push((Expression::from(v) + a).leq(1.0));
        }
    }
    if q.by_order {
        order_objective(x, |k| (k + 1) as f64)
    } else {
        cost_obj
    }
}

/// `sum weight(k) x_k` with a weight growing with `k`: earlier tests cost
/// less, so that each answer tends to be far ahead in test order and few
/// queries are needed (as the objective, or as the cost's tie-break).
fn order_objective(x: &[Option<Variable>], weight: impl Fn(usize) -> f64) -> Expression {
    let mut order = Expression::with_capacity(x.len());
    for (k, v) in x.iter().enumerate() {
        if let Some(v) = v {
            order.add_mul(weight(k), *v);
        }
    }
    order
}

#[cfg(feature = "cbc")]
fn selection<S: good_lp::Solution>(x: &[Option<Variable>], s: &S) -> Vec<bool> {
    x.iter()
        .map(|v| v.is_some_and(|v| s.value(v) > 0.5))
        .collect()
}

/// Solves the MILP for `target` within `time_limit_s` seconds.
pub(crate) fn solve_milp(
    rows: &Rows,
    target: usize,
    solver: SolverChoice,
    time_limit_s: f64,
    verbose: bool,
    query: Option<&TieQuery>,
) -> MilpOutcome {
    let b = build(rows, target, true, true, query);
    let robust = rows.cover > 1;
    let failed = |message: String| {
        MilpOutcome::Failed(super::error::SolverError::Failed {
            solver: solver.as_str(),
            stage: super::error::SolverStage::Milp,
            message,
        })
    };
    match solver {
        SolverChoice::Highs => {
            match solve_highs(b, time_limit_s, verbose, query.map(|q| q.max_nodes), robust) {
                Ok(out) => out,
                Err(message) => failed(message),
            }
        }
        SolverChoice::Cbc => {
            let problem = b.vars.minimise(b.objective);
            match solve_cbc(problem, b.constraints, &b.x, time_limit_s, verbose) {
                Ok((SolutionStatus::Optimal | SolutionStatus::GapLimit, sel)) => {
                    MilpOutcome::Optimal(sel, None)
                }
                Ok((SolutionStatus::TimeLimit, sel)) => MilpOutcome::TimeLimit(Some(sel), None),
                Err(ResolutionError::Infeasible) => MilpOutcome::Infeasible,
                Err(ResolutionError::Other("NoSolutionFound")) => {
                    MilpOutcome::TimeLimit(None, None)
                }
                Err(e) => failed(e.to_string()),
            }
        }
    }
}

/// The branch-and-bound nodes HiGHS explored (the root counts as one).
/// HiGHS keeps this info as a 64-bit integer; the `highs` crate's
/// `int_info_value` asks for a `HighsInt`, which HiGHS refuses, so the
/// count is read with the 64-bit getter.
#[allow(unsafe_code)]
fn mip_node_count(solved: &highs::SolvedModel) -> u64 {
    let mut nodes: i64 = 0;
    // SAFETY: `solved` owns a live HiGHS instance for the whole call, the
    // name is a NUL-terminated string, and `nodes` is a valid `i64` that
    // HiGHS writes at most once; nothing is retained after the call.
    let status = unsafe {
        highs_sys::Highs_getInt64InfoValue(solved.as_ptr(), c"mip_node_count".as_ptr(), &mut nodes)
    };
    if status == highs_sys::STATUS_OK {
        u64::try_from(nodes).unwrap_or(0)
    } else {
        0
    }
}

/// HiGHS on the model good_lp builds, solved here rather than through
/// good_lp's `solve` so that the MILP's best bound, gap and node count are
/// read back before the model is dropped. `robust`: the MILP is a robust
/// planner's.
fn solve_highs(
    b: Built,
    time_limit_s: f64,
    verbose: bool,
    tie_nodes: Option<u64>,
    robust: bool,
) -> Result<MilpOutcome, String> {
    use highs::{HighsModelStatus, HighsSolutionStatus};
    // Declared before the model, so dropped after it: HiGHS has closed
    // the file when the log is copied.
    // A log that cannot be kept costs the log, not the plan: said once
    // per MILP on stderr, where the log would have gone.
    let log = verbose
        .then(|| HighsLog::create().map_err(|e| eprintln!("{e}; this MILP runs without its log")))
        .and_then(Result::ok);
    let mut p = good_lp::solvers::highs::highs(b.vars.minimise(b.objective));
    for c in b.constraints {
        p.add_constraint(c);
    }
    let mut m = p.try_into_inner().map_err(|e| e.to_string())?;
    fn opt<V: highs::HighsOptionValue>(
        m: &mut highs::Model,
        name: &str,
        v: V,
    ) -> Result<(), String> {
        m.try_set_option(name, v)
            .map_err(|e| format!("HiGHS rejected option `{name}`: {e:?}"))
    }
    opt(&mut m, "output_flag", log.is_some())?;
    if let Some(log) = &log {
        // HiGHS logs to stdout; keep stdout for results.
        opt(&mut m, "log_to_console", false)?;
        opt(&mut m, "log_file", log.path.to_string_lossy().as_ref())?;
    }
    opt(&mut m, "threads", 1i32)?;
    opt(&mut m, "time_limit", time_limit_s.max(0.001))?;
    opt(&mut m, "mip_rel_gap", 0.0)?;
    opt(&mut m, "mip_abs_gap", 1e-9)?;
    // Measured: HiGHS's feasibility-jump heuristic, run at the start of
    // every MILP, costs these covering models more than the incumbent it
    // finds saves (the 40-module robust plan: 0.78x the wall without it,
    // the same design; the plain 100-module plan no slower).
    opt(&mut m, "mip_heuristic_run_feasibility_jump", false)?;
    // Measured: so is the RINS sub-MIP, on the robust planner's rounds
    // (the 40-module kappa-2 plan: 4 MILP rounds instead of 5, 0.70x the
    // wall in 6 paired runs, the same design; the 100-module plain plan
    // 0.99x).
    opt(&mut m, "mip_heuristic_run_rins", false)?;
    // Measured: so are the root reduced-cost sub-MIP and presolve on a
    // robust planner's MILPs (the 100-module kappa-5 robust plan: 0.82x
    // the wall without the sub-MIP, most of a round's root time, then
    // 0.87x without presolve). Plain plans keep both: no faster without.
    if robust {
        opt(&mut m, "mip_heuristic_run_root_reduced_cost", false)?;
        opt(&mut m, "presolve", "off")?;
    }
    if let Some(nodes) = tie_nodes {
        // A tie query takes any point that meets it: stop at the first,
        // and within its node budget.
        opt(&mut m, "mip_max_improving_sols", 1i32)?;
        opt(
            &mut m,
            "mip_max_nodes",
            i32::try_from(nodes).unwrap_or(i32::MAX),
        )?;
        // Measured: presolve costs a tie query more than it saves (its
        // rows differ from the plan's by a cap and a disjunction).
        opt(&mut m, "presolve", "off")?;
    }
    // No MIP start is passed: measured on av-stack's kappa-1 plan, HiGHS
    // returned a start as optimal with the objective it had in the
    // presolved space (12), below the point's own cost (12.5), which would
    // let a bound too low stand as a proof.
    let solved = m
        .try_solve()
        .map_err(|e| format!("HiGHS error while solving model: {e:?}"))?;
    let stats = |status: MilpStatus| MilpStats {
        status,
        objective: solved.objective_value(),
        best_bound: solved
            .double_info_value(c"mip_dual_bound")
            .unwrap_or(f64::NAN),
        gap: solved.mip_gap(),
        nodes: mip_node_count(&solved),
    };
    let status = match solved.status() {
        HighsModelStatus::Optimal => MilpStatus::Optimal,
        HighsModelStatus::ReachedTimeLimit => MilpStatus::TimeLimit,
        HighsModelStatus::ReachedSolutionLimit => MilpStatus::SolutionLimit,
        HighsModelStatus::ReachedInterrupt => MilpStatus::Interrupt,
        HighsModelStatus::ReachedIterationLimit => MilpStatus::IterationLimit,
        HighsModelStatus::ReachedMemoryLimit => MilpStatus::MemoryLimit,
        HighsModelStatus::Infeasible | HighsModelStatus::UnboundedOrInfeasible => {
            return Ok(MilpOutcome::Infeasible)
        }
        other => return Err(format!("HiGHS ended with status {other:?}")),
    };
    let has_point = solved.primal_solution_status() == HighsSolutionStatus::Feasible;
    let sel = has_point.then(|| {
        let cols = solved.get_solution();
        let cols = cols.columns();
        b.xcol
            .iter()
            .map(|c| c.is_some_and(|c| cols.get(c).is_some_and(|&v| v > 0.5)))
            .collect::<Vec<bool>>()
    });
    let proven = status == MilpStatus::Optimal;
    let st = Some(stats(status));
    Ok(match (proven, sel) {
        (true, Some(sel)) => MilpOutcome::Optimal(sel, st),
        (true, None) => return Err("HiGHS reports optimal but returned no solution".into()),
        (false, sel) => MilpOutcome::TimeLimit(sel, st),
    })
}

/// HiGHS's log of one MILP under `verbose`, copied to stderr when dropped.
/// HiGHS opens its log file for writing, truncating it, so naming
/// `/dev/stderr` would truncate a log redirected to a file at every MILP
/// (and whatever else was written there); each MILP logs to a file of its
/// own in the temporary directory instead, created here so that it is
/// this process's.
struct HighsLog {
    path: std::path::PathBuf,
}

impl HighsLog {
    fn create() -> Result<Self, String> {
        use std::sync::atomic::{AtomicU64, Ordering};
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let dir = std::env::temp_dir();
        let mut last = None;
        for _ in 0..16 {
            let n = NEXT.fetch_add(1, Ordering::Relaxed);
            let path = dir.join(format!("persys-plan-highs-{}-{n}.log", std::process::id()));
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(_) => return Ok(HighsLog { path }),
                Err(e) => last = Some(e),
            }
        }
        Err(format!(
            "no file for HiGHS's log (--verbose) in {}: {}",
            dir.display(),
            last.map_or_else(String::new, |e| e.to_string())
        ))
    }
}

impl Drop for HighsLog {
    fn drop(&mut self) {
        use std::io::Write;
        match std::fs::read(&self.path) {
            Ok(text) => {
                let _ = std::io::stderr().lock().write_all(&text);
            }
            Err(e) => eprintln!(
                "HiGHS's log at {} could not be read: {e}",
                self.path.display()
            ),
        }
        let _ = std::fs::remove_file(&self.path);
    }
}

#[cfg(feature = "cbc")]
fn solve_cbc(
    problem: good_lp::variable::UnsolvedProblem,
    constraints: Vec<good_lp::Constraint>,
    x: &[Option<Variable>],
    time_limit_s: f64,
    verbose: bool,
) -> Result<(SolutionStatus, Vec<bool>), ResolutionError> {
    let mut m = good_lp::solvers::coin_cbc::coin_cbc(problem);
    m.set_parameter("seconds", &format!("{}", time_limit_s.max(0.001)));
    m.set_parameter("threads", "1");
    m.set_parameter("ratioGap", "0");
    if !verbose {
        m.set_parameter("log", "0");
    }
    for c in constraints {
        m.add_constraint(c);
    }
    m.solve().map(|s| (s.status(), selection(x, &s)))
}

#[cfg(not(feature = "cbc"))]
fn solve_cbc(
    _problem: good_lp::variable::UnsolvedProblem,
    _constraints: Vec<good_lp::Constraint>,
    _x: &[Option<Variable>],
    _time_limit_s: f64,
    _verbose: bool,
) -> Result<(SolutionStatus, Vec<bool>), ResolutionError> {
    Err(ResolutionError::Str(
        "this build has no CBC support (cargo feature `cbc`)".into(),
    ))
}

/// A lower bound on the cost of every `target`-diagnosable design: the LP
/// relaxation of the in-degree rows for `target` (cuts left out, so the
/// value does not depend on which cuts a mode generated), solved with
/// HiGHS, and then *recomputed by weak duality from the solver's dual
/// values*: for any multipliers `λ >= 0` of the rows `A z >= b` and bounds
/// `l <= z <= u`, `λ·b + Σ_j min(l_j r_j, u_j r_j)` with `r = c - Aᵀλ`
/// is at most the LP optimum, hence at most every design's cost. The
/// bound is therefore sound whatever the solver's accuracy; the solver
/// only makes it tight.
pub(crate) fn solve_lp(rows: &Rows, target: usize) -> Result<f64, String> {
    use good_lp::solvers::{DualValues, SolutionWithDual};
    let b = build(rows, target, false, false, None);
    let mut m = good_lp::solvers::highs::highs(b.vars.minimise(b.objective)).set_threads(1);
    let refs: Vec<good_lp::constraint::ConstraintReference> = b
        .constraints
        .into_iter()
        .map(|c| m.add_constraint(c))
        .collect();
    let mut solution = m.solve().map_err(|e| e.to_string())?;
    let duals = solution.compute_dual();
    let dual: Vec<f64> = refs.into_iter().map(|r| duals.dual(r).max(0.0)).collect();
    // The rows in `build` order: one per group, then (target > 0) one per
    // in-degree row.
    let groups = rows.groups.len();
    let mut reduced: Vec<f64> = rows.costs.clone();
    let mut reduced_y = vec![0.0f64; groups];
    for (g, set) in rows.groups.iter().enumerate() {
        let mu = dual.get(g).copied().unwrap_or(0.0);
        for &k in set {
            reduced[k as usize] -= mu;
        }
        reduced_y[g] += mu;
    }
    let mut bound = 0.0f64;
    if target > 0 {
        for (i, row) in rows.indeg.iter().enumerate() {
            let lambda = dual.get(groups + i).copied().unwrap_or(0.0);
            bound += lambda * target as f64;
            for t in row {
                match *t {
                    Term::Test(k) => reduced[k as usize] -= lambda,
                    Term::Group(g) => reduced_y[g as usize] -= lambda,
                }
            }
        }
    }
    for (k, &r) in reduced.iter().enumerate() {
        if !rows.allowed[k] {
            continue;
        }
        let lo = if rows.fixed[k] { 1.0 } else { 0.0 };
        bound += if r >= 0.0 { lo * r } else { r };
    }
    for &r in &reduced_y {
        bound += r.min(0.0);
    }
    Ok(bound)
}

/// The LP relaxation over every row for `target`, cuts included: each
/// test's value at HiGHS's optimum (0 for a test not allowed).
pub(crate) fn solve_lp_point(rows: &Rows, target: usize) -> Result<Vec<f64>, String> {
    let b = build(rows, target, false, true, None);
    let mut m = good_lp::solvers::highs::highs(b.vars.minimise(b.objective)).set_threads(1);
    for c in b.constraints {
        m.add_constraint(c);
    }
    let s = m.solve().map_err(|e| e.to_string())?;
    Ok(b.x
        .iter()
        .map(|v| v.map_or(0.0, |v| good_lp::Solution::value(&s, v)))
        .collect())
}

/// The same LP solved by Clarabel (an interior-point method, independent of
/// HiGHS): the reference the property tests compare [`solve_lp`] with.
pub(crate) fn solve_lp_clarabel(rows: &Rows, target: usize) -> Result<f64, String> {
    let b = build(rows, target, false, false, None);
    let objective = b.objective.clone();
    let mut m = good_lp::solvers::clarabel::clarabel(b.vars.minimise(b.objective));
    for c in b.constraints {
        m.add_constraint(c);
    }
    match m.solve() {
        Ok(s) => Ok(objective.eval_with(&s)),
        Err(e) => Err(e.to_string()),
    }
}

impl std::fmt::Display for MilpStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use crate::plan::model::{Found, Rows};

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 4000, max_global_rejects: 100_000, ..Default::default() })]

        /// A mended selection keeps the given tests (and the required
        /// ones), adds only allowed tests and meets every row valid for
        /// the target, by a count over the rows' edge sets; there is none
        /// exactly when every allowed test together misses some row.
        #[test]
        fn a_mended_selection_meets_every_row(
            tests in proptest::collection::vec((0usize..4, proptest::bool::weighted(0.85), proptest::bool::weighted(0.1), proptest::bool::ANY), 2..9),
            cuts in proptest::collection::vec((proptest::collection::vec(0u32..8, 1..5), 1usize..4), 0..8),
            indeg in proptest::collection::vec(proptest::collection::vec(proptest::collection::vec(0u32..8, 1..3), 1..5), 0..4),
            lost in proptest::collection::vec(proptest::collection::vec(proptest::collection::vec(0u32..8, 1..3), 1..5), 0..3),
            robust in proptest::collection::vec(proptest::collection::vec((0u32..8, 0u32..4), 1..5), 0..3),
            cover in 1u32..3,
            target in 0usize..4,
        ) {
            let n = tests.len() as u32;
            let costs: Vec<f64> = tests.iter().map(|t| [0.5, 1.0, 2.5, 0.0][t.0]).collect();
            let allowed: Vec<bool> = tests.iter().map(|t| t.1 || t.2).collect();
            let fixed: Vec<bool> = tests.iter().map(|t| t.2).collect();
            let sel: Vec<bool> = tests.iter().map(|t| t.3).collect();
            let wrap = |sets: Vec<Vec<Vec<u32>>>| -> Vec<Vec<Vec<u32>>> {
                sets.into_iter().map(|r| r.into_iter().map(|s| s.into_iter().map(|k| k % n).collect()).collect()).collect()
            };
            let (indeg, lost) = (wrap(indeg), wrap(lost));
            let cuts: Vec<(Vec<u32>, usize)> = cuts.into_iter().map(|(c, f)| (c.into_iter().map(|k| k % n).collect(), f)).collect();
            let robust: Vec<Vec<(u32, u32)>> = robust.into_iter().map(|r| r.into_iter().map(|(k, m)| (k % n, m)).collect()).collect();
            let mut rows = Rows::new(costs, allowed.clone(), fixed.clone());
            rows.cover = cover;
            for (cut, from) in &cuts {
                rows.add_cut(cut.clone(), *from);
            }
            for sets in &indeg {
                rows.add_indeg(sets.clone());
            }
            for sets in &lost {
                rows.add_lost_indeg(sets.clone());
            }
            for row in &robust {
                rows.add_robust(row.clone());
            }
            // The rows read off the inputs, not off `Rows`: a cut needs
            // `cover` of its distinct tests, an in-degree row `target` edges
            // with a selected test, a robust row a weight above `target`
            // (each pair weighing in, as in the MILP's row).
            let cuts_met = |x: &[bool]| {
                cuts.iter().filter(|(_, f)| *f <= target).all(|(c, _)| {
                    let mut c = c.clone();
                    c.sort_unstable();
                    c.dedup();
                    c.iter().filter(|&&k| x[k as usize]).count() >= cover as usize
                })
            };
            let others_met = |x: &[bool]| {
                let on = |k: &u32| x[*k as usize];
                target == 0
                    || (indeg.iter().chain(&lost).all(|r| r.iter().filter(|s| s.iter().any(on)).count() >= target)
                        && robust.iter().all(|r| r.iter().filter(|(k, _)| on(k)).map(|&(_, m)| u64::from(m)).sum::<u64>() > target as u64))
            };
            let start: Vec<bool> = (0..sel.len()).map(|k| allowed[k] && (sel[k] || fixed[k])).collect();
            let meets_all = |x: &[bool]| cuts_met(x) && others_met(x);
            let got = rows.mended(sel.clone(), target);
            proptest::prop_assert_eq!(got.is_some(), meets_all(&allowed));
            if let Some(m) = got {
                proptest::prop_assert!(meets_all(&m));
                for k in 0..m.len() {
                    proptest::prop_assert!(!m[k] || allowed[k], "test {} is not allowed", k);
                    proptest::prop_assert!(m[k] || !start[k], "test {} dropped", k);
                }
                if meets_all(&start) {
                    proptest::prop_assert_eq!(&m, &start, "a selection meeting every row is kept as it is");
                }
            }
        }

        /// The exchanges are exactly the minimal ones: a selected free
        /// test of nonzero cost left out for at most `EXCHANGE_SIZE`
        /// unselected allowed tests within its cost plus the slack (before
        /// it, when asked), after which every row holds and no smaller part
        /// of the added tests would do (checked by mending: a selection
        /// that meets every row comes back unchanged), in their order.
        #[test]
        fn exchanges_are_the_minimal_ones_that_keep_every_row(
            tests in proptest::collection::vec((0usize..6, proptest::bool::weighted(0.9), proptest::bool::weighted(0.05), proptest::bool::ANY), 3..9),
            cuts in proptest::collection::vec((proptest::collection::vec(0u32..8, 1..6), 1usize..3), 0..10),
            indeg in proptest::collection::vec(proptest::collection::vec(proptest::collection::vec(0u32..8, 1..3), 1..4), 0..4),
            robust in proptest::collection::vec(proptest::collection::vec((0u32..8, 1u32..4), 1..4), 0..2),
            cover in 1u32..3,
            target in 1usize..3,
            slack in 0u8..3,
            earlier in proptest::bool::ANY,
        ) {
            let n = tests.len() as u32;
            // Halves, so that sums of costs are exact: mostly cheap tests,
            // so that a dear one can be exchanged for two or three of them.
            let costs: Vec<f64> = tests.iter().map(|t| [0.5, 0.5, 0.5, 1.5, 2.0, 0.0][t.0]).collect();
            let allowed: Vec<bool> = tests.iter().map(|t| t.1 || t.2).collect();
            let fixed: Vec<bool> = tests.iter().map(|t| t.2).collect();
            let picked: Vec<bool> = tests.iter().map(|t| t.2 || (t.1 && t.3)).collect();
            let slack = f64::from(slack) / 2.0;
            let mut rows = Rows::new(costs.clone(), allowed.clone(), fixed.clone());
            rows.cover = cover;
            for (cut, from) in cuts {
                rows.add_cut(cut.into_iter().map(|k| k % n).collect(), from);
            }
            for sets in indeg {
                rows.add_indeg(sets.into_iter().map(|s| s.into_iter().map(|k| k % n).collect()).collect());
            }
            for row in robust {
                rows.add_robust(row.into_iter().map(|(k, m)| (k % n, m)).collect());
            }
            let meets = |sel: &Vec<bool>| rows.mended(sel.clone(), target).as_ref() == Some(sel);
            // A selection that meets every row: the picked tests, mended,
            // or else every allowed test, mended (no such selection only
            // when some row cannot be met at all).
            let base = rows.mended(picked, target).or_else(|| rows.mended(allowed.clone(), target));
            proptest::prop_assume!(base.is_some());
            let mut base = base.unwrap_or_default();
            proptest::prop_assert!(meets(&base));
            // Every test of the base needed (the planner's designs have
            // their unneeded tests dropped), so that leaving one out breaks
            // rows that an exchange has to repair.
            for k in (0..base.len()).rev() {
                if base[k] && !fixed[k] {
                    base[k] = false;
                    if !meets(&base) {
                        base[k] = true;
                    }
                }
            }
            let len = base.len();
            let with = |a: usize, set: &[usize]| {
                let mut d = base.clone();
                d[a] = false;
                for &b in set {
                    d[b] = true;
                }
                d
            };
            let mut every = Vec::new();
            for a in (0..len).rev() {
                if !base[a] || fixed[a] || costs[a] == 0.0 {
                    continue;
                }
                // Every set of unselected allowed tests (other than `a`),
                // as a bit mask, by size and then in order.
                let mut sets: Vec<Vec<usize>> = (1u32..1 << len)
                    .map(|m| (0..len).filter(|&k| m & (1 << k) != 0).collect::<Vec<usize>>())
                    .filter(|set| set.len() <= crate::plan::model::EXCHANGE_SIZE)
                    .filter(|set| set.iter().all(|&b| !base[b] && b != a && allowed[b] && (!earlier || b < a)))
                    .filter(|set| set.iter().map(|&b| costs[b]).sum::<f64>() <= costs[a] + slack)
                    .collect();
                sets.sort_by(|x, y| x.len().cmp(&y.len()).then_with(|| x.cmp(y)));
                for set in sets {
                    let smaller = (0..set.len()).any(|i| {
                        let mut part = set.clone();
                        part.remove(i);
                        meets(&with(a, &part))
                    });
                    if meets(&with(a, &set)) && !smaller {
                        every.push((a, set));
                    }
                }
            }
            proptest::prop_assert_eq!(rows.exchanges(&base, target, slack, earlier, |_, _| true, usize::MAX), every.clone());
            // `keep` and `limit` take a prefix of what they accept.
            let odd: Vec<(usize, Vec<usize>)> = every.iter().filter(|(a, _)| a % 2 == 1).take(2).cloned().collect();
            proptest::prop_assert_eq!(rows.exchanges(&base, target, slack, earlier, |a, _| a % 2 == 1, 2), odd);
        }
    }

    /// Every cut met, the point's tests kept, only allowed tests added, a
    /// free test preferred, then the most cuts met per cost.
    #[test]
    fn a_mended_point_meets_every_cut() {
        let costs = vec![1.0, 3.0, 1.0, 0.0, 2.0];
        let allowed = vec![true, true, true, true, false];
        let mut rows = Rows::new(costs, allowed, vec![false; 5]);
        rows.add_cut(vec![1, 2], 1);
        rows.add_cut(vec![1, 4], 1);
        rows.add_cut(vec![3, 0], 1);
        rows.add_cut(vec![0], 1);
        // Valid from target 2 only: left alone at target 1.
        rows.add_cut(vec![4, 2], 2);
        let got = rows
            .mended(vec![true, false, false, false, false], 1)
            .unwrap();
        // Test 2 meets one missed cut per unit of cost, test 1 two for 3:
        // 2 first, then 1 for the cut only it can meet (greedy, not least).
        assert_eq!(got, vec![true, true, true, false, false]);
        for (cut, from) in &rows.cuts {
            if *from <= 1 {
                assert!(cut.iter().any(|&k| got[k as usize]), "cut {cut:?} missed");
            }
        }
        // A free test meets its cut first.
        let got = rows.mended(vec![false; 5], 1).unwrap();
        assert!(got[3] && got[0] && got[1] && !got[4]);
        // A cut whose only test is not allowed cannot be met.
        let mut rows = Rows::new(vec![1.0; 2], vec![true, false], vec![false; 2]);
        rows.add_cut(vec![1], 1);
        assert_eq!(rows.mended(vec![false; 2], 1), None);
    }

    /// With robust cover, every cut gets two of its tests, the point's
    /// test counting as one; a cut with one allowed test cannot be met.
    #[test]
    fn a_robust_mended_point_meets_every_cut_twice() {
        let costs = vec![1.0, 3.0, 1.0, 2.0];
        let mut rows = Rows::new(costs, vec![true; 4], vec![false; 4]);
        rows.cover = 2;
        rows.add_cut(vec![0, 1, 2], 1);
        rows.add_cut(vec![2, 3], 1);
        let got = rows.mended(vec![true, false, false, false], 1).unwrap();
        // Test 2 meets both cuts; then the second needs test 3 as well.
        assert_eq!(got, vec![true, false, true, true]);
        for (cut, _) in &rows.cuts {
            assert!(cut.iter().filter(|&&k| got[k as usize]).count() >= 2);
        }
        rows.add_cut(vec![1], 1);
        assert_eq!(rows.mended(got, 1), None);
    }

    /// The shortfall of a found row at an LP point: a cut's sum against
    /// the cover, a lost-test row's testers each capped at 1 against the
    /// target.
    #[test]
    fn shortfalls_value_groups_at_most_one() {
        let mut rows = Rows::new(vec![1.0; 3], vec![true; 3], vec![false; 3]);
        rows.cover = 2;
        let x = [0.5, 0.75, 1.0];
        let cut = Found::Cut(vec![0, 1, 1]);
        assert!((rows.shortfall(&cut, &x, 3) - 0.75).abs() < 1e-12);
        let lost = Found::Lost(vec![vec![0, 1], vec![2], vec![1]]);
        assert!((rows.shortfall(&lost, &x, 3) - 0.25).abs() < 1e-12);
        assert!(rows.add_found(lost.clone(), 3));
        assert!(!rows.add_found(lost, 1));
        assert_eq!(rows.cuts_for(1), 1);
    }
}
