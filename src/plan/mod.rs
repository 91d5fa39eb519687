//! The planner: the cheapest set of candidate tests whose unrolled graph is
//! `K`-diagnosable, proven optimal (docs/theory.md §5).
//!
//! **Formulation.** A binary `x_k` per candidate test (selecting a test
//! switches on all of its unrolled edges), minimising `sum c_k x_k`, with
//!
//! * `x_k = 1` for required tests; excluded tests have no variable;
//! * one in-degree row per distinct node pattern: every node needs `K`
//!   distinct testers (`y_T <= sum_{k in T} x_k` for an edge produced by
//!   several tests `T`);
//! * distinguishability cuts, added lazily: for a set `S` with
//!   `ceil(|S|/2) + |∂S| <= K` in the current design, the pair of docs/theory.md
//!   section 2 has sizes `<= K` and must be told apart, so some selected
//!   test must have an edge from outside `S ∪ ∂S` into `S`.
//!
//! **Loop.** Solve; compute the violated sets of the selected design with the
//! flow engine (one per violated node, up to a cap per round); if there are
//! none the design is `K`-diagnosable and, since every row is valid for
//! every `K`-diagnosable design, optimal; otherwise add the cuts and
//! re-solve. Each cut excludes the current design, so the loop terminates.
//! A greedy design (drop the most expensive tests while the target holds)
//! is the fallback answer if the time limit strikes or the solver fails
//! before a proof; it is computed only then. It is not passed to HiGHS as a
//! warm start: with one, HiGHS 1.16 reported a non-optimal start as optimal
//! on a case the exhaustive property test found.
//!
//! **The LP bound** ([`LpBound`]) is the optimum of the LP relaxation of the
//! in-degree rows alone (every execution needs `K` distinct selected
//! testers), with required and excluded tests fixed. Every `K`-diagnosable
//! design satisfies those rows, so no such design costs less. It depends on
//! the spec, the window, the target and the fixings only, never on the cuts
//! a mode happened to generate, so `--target-kappa`, `--pareto` and
//! `--budget` report the same number. It is rounded *down* to 6 decimals
//! after a relative margin of 1e-7 for the interior-point solver's accuracy,
//! so rounding never lifts it above the true LP value.
//!
//! **The MILP's own report** ([`MilpStats`]): for the last MILP solved
//! (the round whose design was accepted, or the one the time limit
//! stopped), HiGHS's status, objective, best bound and relative gap, and
//! its branch-and-bound node count, read from the solver as it reports
//! them. Its rows are the in-degree rows and the cuts found so far, all
//! valid for every `K`-diagnosable design, so its best bound is a lower
//! bound on every such design's cost too (within HiGHS's tolerances; it is
//! not recomputed, unlike the LP bound). HiGHS is run with relative gap 0
//! and absolute gap 1e-9, so `optimal` means the gap is at most 1e-9.
//!
//! **Ties.** Several designs may share the optimal cost. The one reported
//! is the first in test order: of two designs of equal cost, the one that
//! leaves out the last-listed test on which they differ. It depends on the
//! spec alone, so every mode reports the same design. Two more MILPs of the
//! same loop, capped at the optimal cost, settle it: "a design not a
//! superset of those found" (repeated, counting up to [`TIE_LIMIT`]
//! designs) and, when the count stops at the limit, "a design before this
//! one in test order" until none exists ([`Ties`]).
//!
//! **Outcomes are values**: `optimal`, `unreachable` (with the best kappa the
//! candidates allow and its certificate), `time_limit` (with the best design
//! found and its recomputed kappa). Errors are for bad settings and solver
//! failures.
//!
//! ```
//! use persys_plan::{spec::Spec, unroll::unroll, limits::Limits};
//! use persys_plan::plan::{Planner, PlanSettings, PlanStatus};
//! let spec = Spec::from_yaml_str(r#"
//! name: triangle
//! window: { steps: 1 }
//! modules:
//!   - { name: a, rate_hz: 10 }
//!   - { name: b, rate_hz: 10 }
//!   - { name: c, rate_hz: 10 }
//! tests:
//!   - { name: ab, between: [a, b], cost: 1 }
//!   - { name: bc, between: [b, c], cost: 1 }
//!   - { name: ca, between: [c, a], cost: 5 }
//!   - { name: a-judges-c, tester: a, tested: c, cost: 2 }
//! "#, "triangle.yaml").unwrap();
//! let u = unroll(&spec, &Limits::default(), "triangle.yaml").unwrap();
//! let mut planner = Planner::new(&spec, &u, &PlanSettings::new()).unwrap();
//! let out = planner.plan(1).unwrap();
//! assert_eq!(out.status(), PlanStatus::Optimal);
//! assert_eq!(out.cost(), Some(2.0)); // the comparisons ab and bc suffice
//! assert_eq!(out.kappa(), Some(1));
//! ```

pub(crate) mod backend;
mod error;
mod model;
mod outcome;
mod planner;
pub mod reference;
pub mod settings;
mod sweeps;
mod ties;

pub use error::{PlanError, SolverError, SolverStage};
pub use model::{MilpStats, MilpStatus};
pub use outcome::*;
pub use planner::{Planner, LOST_TESTS_STEP, ROUND_STEP, TIES_STEP};
pub use settings::{PlanSettings, SolverChoice, TIE_LIMIT, TIE_NODES};
