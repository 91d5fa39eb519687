//! Planner settings, built and validated in one place.

use crate::error::InputError;
use crate::spec::{Spec, TestId};

/// Branch-and-bound nodes each tie query may explore by default
/// ([`PlanSettings::with_tie_nodes`]): a limit in work, not time, so
/// the answer does not depend on the machine or its load.
pub const TIE_NODES: u64 = 1000;

/// Ties are counted up to this many designs by default (the design itself
/// included); [`PlanSettings::with_tie_limit`] changes it.
pub const TIE_LIMIT: usize = 3;

/// Which MILP solver to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SolverChoice {
    /// HiGHS (bundled, compiled from source; default).
    #[default]
    Highs,
    /// COIN-OR CBC (cargo feature `cbc`).
    Cbc,
}

impl SolverChoice {
    /// The CLI spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            SolverChoice::Highs => "highs",
            SolverChoice::Cbc => "cbc",
        }
    }
}

/// Settings of one planning run. Build with [`PlanSettings::new`] and the
/// `with_*` methods; [`PlanSettings::validate`] checks them against a spec.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSettings {
    pub(crate) solver: SolverChoice,
    pub(crate) time_limit_s: f64,
    pub(crate) exclude: Vec<TestId>,
    pub(crate) require: Vec<TestId>,
    pub(crate) max_cuts_per_round: usize,
    pub(crate) verbose: bool,
    pub(crate) tie_limit: usize,
    pub(crate) tie_nodes: u64,
}

impl Default for PlanSettings {
    fn default() -> Self {
        PlanSettings {
            solver: SolverChoice::Highs,
            time_limit_s: Self::DEFAULT_TIME_LIMIT_S,
            exclude: Vec::new(),
            require: Vec::new(),
            max_cuts_per_round: 4096,
            verbose: false,
            tie_limit: TIE_LIMIT,
            tie_nodes: TIE_NODES,
        }
    }
}

impl PlanSettings {
    /// Default wall-clock limit for the whole row-generation loop.
    pub const DEFAULT_TIME_LIMIT_S: f64 = 300.0;

    /// Defaults: HiGHS, 300 s, no exclusions.
    pub fn new() -> Self {
        Self::default()
    }
    /// Chooses the MILP solver.
    pub fn with_solver(mut self, s: SolverChoice) -> Self {
        self.solver = s;
        self
    }
    /// Counts tied optimal designs up to `designs` (at least 1; default
    /// [`TIE_LIMIT`]). Past the count the design is still the first
    /// in test order, found by another query (docs/theory.md §5).
    pub fn with_tie_limit(mut self, designs: usize) -> Self {
        self.tie_limit = designs.max(1);
        self
    }
    /// Branch-and-bound nodes each tie query may explore (default
    /// [`TIE_NODES`]). When a query stops at it, the design stays optimal
    /// and its ties say what was not settled. With 0 no tie query reaches
    /// the MILP: a robust planner's exchanges still answer the ones they
    /// can, and the design is the first in test order of those found (on
    /// a 100-module spec a robust plan's tie queries can take more time
    /// than the plan itself, docs/performance.md).
    pub fn with_tie_nodes(mut self, nodes: u64) -> Self {
        self.tie_nodes = nodes;
        self
    }
    /// Wall-clock limit in seconds for the whole loop.
    pub fn with_time_limit(mut self, seconds: f64) -> Self {
        self.time_limit_s = seconds;
        self
    }
    /// Removes candidates.
    pub fn with_exclude(mut self, tests: impl IntoIterator<Item = TestId>) -> Self {
        self.exclude.extend(tests);
        self
    }
    /// Forces candidates into every plan (in addition to `required: true`).
    pub fn with_require(mut self, tests: impl IntoIterator<Item = TestId>) -> Self {
        self.require.extend(tests);
        self
    }
    /// Sends the MILP solver's log to stderr.
    pub fn with_verbose(mut self, v: bool) -> Self {
        self.verbose = v;
        self
    }

    /// Tests forced into every plan with [`PlanSettings::with_require`].
    pub fn required_tests(&self) -> &[TestId] {
        &self.require
    }
    /// Tests removed with [`PlanSettings::with_exclude`].
    pub fn excluded_tests(&self) -> &[TestId] {
        &self.exclude
    }
    /// The MILP solver chosen.
    pub fn solver(&self) -> SolverChoice {
        self.solver
    }

    /// The solver's CLI name.
    pub fn solver_name(&self) -> &'static str {
        self.solver.as_str()
    }

    /// Checks the settings against the spec: a finite positive time limit,
    /// no test both required and excluded.
    pub fn validate(&self, spec: &Spec) -> Result<(), InputError> {
        if !(self.time_limit_s.is_finite() && self.time_limit_s > 0.0) {
            return Err(InputError::whole(
                "time_limit",
                format!(
                    "the time limit must be a positive number of seconds, not {}",
                    self.time_limit_s
                ),
            ));
        }
        let count = spec.tests().len();
        if let Some(t) = self
            .exclude
            .iter()
            .chain(&self.require)
            .find(|t| t.index() >= count)
        {
            return Err(InputError::whole(
                "plan settings",
                format!(
                    "test id {} is not a test of spec `{}` ({count} tests)",
                    t.index(),
                    spec.name()
                ),
            )
            .with_hint("take test ids from the spec the planner runs on (Spec::test_by_name)"));
        }
        for &t in &self.exclude {
            if self.require.contains(&t) || spec.test(t).required() {
                return Err(InputError::whole(
                    "exclude",
                    format!(
                        "test `{}` is both required and excluded",
                        spec.test(t).name()
                    ),
                )
                .with_hint("drop it from `exclude`, or remove `required: true` / `require`"));
            }
        }
        if self.solver == SolverChoice::Cbc && !cfg!(feature = "cbc") {
            return Err(InputError::whole(
                "solver",
                "this build of persys-plan has no CBC support",
            )
            .with_hint("rebuild with `cargo build --features cbc` (needs coinor-libcbc-dev), or use `solver` = highs"));
        }
        Ok(())
    }
}
