//! The YAML system spec: modules, rates, candidate consistency tests.
//!
//! Parsing happens in two stages, as ripgrep does with flags: serde reads the
//! text into raw, span-carrying types (unknown fields rejected), then
//! [`validate`](self) turns them into a [`Spec`] whose fields can only hold
//! valid values. Every rule that fails names the file, the line and column of
//! the offending value, what was expected, and a hint.
//!
//! ```
//! use persys_plan::spec::Spec;
//! let spec = Spec::from_yaml_str(r#"
//! name: pair
//! window: { steps: 2 }
//! modules:
//!   - { name: lidar, rate_hz: 10 }
//!   - { name: radar, rate_hz: 10 }
//! tests:
//!   - { name: lidar-radar, between: [lidar, radar] }
//! "#, "pair.yaml").unwrap();
//! assert_eq!(spec.modules().len(), 2);
//! assert_eq!(spec.tests()[0].cost(), 1.0);
//! ```

pub mod export;
mod raw;

use std::fmt;
use std::path::Path;

use serde::Serialize;

use crate::error::{did_you_mean, InputError};
use crate::limits::read_input;

/// Index of a module in [`Spec::modules`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct ModuleId(pub(crate) u32);

/// Index of a candidate test in [`Spec::tests`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct TestId(pub(crate) u32);

impl TestId {
    /// The index as `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl ModuleId {
    /// The index as `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The time window over which the spec is unrolled.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Window {
    /// `N` periods of the slowest rated module (the canonical form).
    Steps(u64),
    /// A window of `W` seconds.
    Seconds(f64),
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Window::Steps(n) => write!(f, "{n} step{}", if *n == 1 { "" } else { "s" }),
            Window::Seconds(w) => write!(f, "{w} s"),
        }
    }
}

/// How a module's executions fail (docs/theory.md §10).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// Each execution fails on its own (the default).
    #[default]
    Intermittent,
    /// All of the module's executions in the window fail together.
    Persistent,
}

impl FaultKind {
    /// The spec / JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            FaultKind::Intermittent => "intermittent",
            FaultKind::Persistent => "persistent",
        }
    }
}

/// Where a test's instances sit (docs/theory.md §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Instances {
    /// One per execution of the tested module (for `between: [A, B]`, of
    /// `B`), checked by the tester's latest execution at or before it.
    #[default]
    Tested,
    /// One per execution of the tester (for `between: [A, B]`, of `A`),
    /// checking the tested module's latest execution at or before it: a
    /// consumer checking the input it used.
    Tester,
}

impl Instances {
    /// The spec / JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Instances::Tested => "tested",
            Instances::Tester => "tester",
        }
    }
}

/// A perception module: runs periodically at `rate_hz`, or once (static).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Module {
    name: String,
    rate_hz: Option<f64>,
    phase_s: f64,
    fault: FaultKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    fault_probability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ftti_s: Option<f64>,
    /// Line of the module's `name` in the spec file (0 if not from text).
    #[serde(skip)]
    line: usize,
}

impl Module {
    /// The module's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Execution rate in Hz; `None` for a static module (one node).
    pub fn rate_hz(&self) -> Option<f64> {
        self.rate_hz
    }
    /// Time of the first execution, in seconds (0 for static modules).
    pub fn phase_s(&self) -> f64 {
        self.phase_s
    }
    /// How the module's executions fail.
    pub fn fault(&self) -> FaultKind {
        self.fault
    }
    /// The probability that one execution is faulty (intermittent), or
    /// that the module is faulty during a window (persistent); the spec's
    /// default when the module gives none; `None` when neither does.
    pub fn fault_probability(&self) -> Option<f64> {
        self.fault_probability
    }
    /// The fault-tolerant time interval its faults must be handled in.
    pub fn ftti_s(&self) -> Option<f64> {
        self.ftti_s
    }
    /// The line of the spec file that names this module (1-based; 0 for a
    /// spec not read from text).
    pub fn line(&self) -> usize {
        self.line
    }
}

/// When the runtime monitor evaluates: at `phase_s + j / rate_hz` for every
/// integer `j`, each time on the window `[t - W, t)` (docs/theory.md §13).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Monitor {
    rate_hz: f64,
    phase_s: Option<f64>,
}

impl Monitor {
    /// A monitor evaluating at `rate_hz` with `phase_s` (`None`: the phase
    /// is not fixed yet). Validated like the spec's own block.
    pub fn new(rate_hz: f64, phase_s: Option<f64>) -> Result<Monitor, InputError> {
        raw::check_monitor(rate_hz, phase_s, "monitor")?;
        Ok(Monitor { rate_hz, phase_s })
    }
    /// Evaluations per second.
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }
    /// The first evaluation's time in seconds, when the spec fixes it.
    pub fn phase_s(&self) -> Option<f64> {
        self.phase_s
    }
}

/// The granularity of a graph's fault hypotheses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FaultModel {
    /// Every module intermittent: each execution fails on its own.
    Execution,
    /// Every module persistent: a module's executions fail together.
    Module,
    /// Some of each.
    Mixed,
}

impl FaultModel {
    /// The JSON and text spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            FaultModel::Execution => "execution",
            FaultModel::Module => "module",
            FaultModel::Mixed => "mixed",
        }
    }
}

impl std::fmt::Display for FaultModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A test's shape: one-directional or a symmetric comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// One PMC edge per instance.
    OneWay,
    /// Two PMC edges per instance.
    Symmetric,
}

/// Which modules a test involves and in which direction it judges.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// The tester judges the tested module's output: one PMC edge per instance.
    OneWay {
        /// Module that runs the check.
        tester: ModuleId,
        /// Module whose output is checked.
        tested: ModuleId,
    },
    /// Two modules compare outputs; reliable when either side is fault-free,
    /// so each instance is two PMC edges (docs/theory.md §4). Instances are
    /// placed at every execution of `b`, paired with `a`'s latest execution
    /// at or before it (minus the lag).
    Symmetric {
        /// First module (paired by time with `b`'s executions).
        a: ModuleId,
        /// Second module (one instance per execution).
        b: ModuleId,
    },
}

/// The label of a test, carried into reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TestKind {
    /// A module checks that its input is admissible.
    InputAdmissibility,
    /// Outputs of two modules are compared.
    OutputConsistency,
    /// A module's output is checked against its input.
    IoConsistency,
    /// A module's output is checked against its own or another module's
    /// earlier output.
    Temporal,
}

impl TestKind {
    /// All kinds, in the order they are listed in docs and reports.
    pub const ALL: [TestKind; 4] = [
        TestKind::InputAdmissibility,
        TestKind::OutputConsistency,
        TestKind::IoConsistency,
        TestKind::Temporal,
    ];

    /// The spelling used in specs.
    pub fn as_str(self) -> &'static str {
        match self {
            TestKind::InputAdmissibility => "input-admissibility",
            TestKind::OutputConsistency => "output-consistency",
            TestKind::IoConsistency => "io-consistency",
            TestKind::Temporal => "temporal",
        }
    }
}

impl fmt::Display for TestKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A candidate consistency test (a test *type*: selecting it switches on
/// every one of its unrolled instances).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TestSpec {
    name: String,
    direction: Direction,
    lag: u64,
    cost: f64,
    required: bool,
    kind: Option<TestKind>,
    instances: Instances,
    /// Line of the test's `name` in the spec file (1-based), for tracing
    /// a report row back to the spec.
    #[serde(skip)]
    line: usize,
}

impl TestSpec {
    /// The line of the spec file that names this test (1-based; 0 for a
    /// spec not read from text).
    pub fn line(&self) -> usize {
        self.line
    }
    /// The test's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Modules involved and direction.
    pub fn direction(&self) -> Direction {
        self.direction
    }
    /// Lag in tester executions (0 = same time).
    pub fn lag(&self) -> u64 {
        self.lag
    }
    /// Price of including the test in a design (non-negative).
    pub fn cost(&self) -> f64 {
        self.cost
    }
    /// Whether every plan must keep this test.
    pub fn required(&self) -> bool {
        self.required
    }
    /// Where the test's instances sit.
    pub fn instances(&self) -> Instances {
        self.instances
    }
    /// The report label, if given.
    pub fn kind(&self) -> Option<TestKind> {
        self.kind
    }
}

/// A validated system spec.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spec {
    name: String,
    description: Option<String>,
    window: Window,
    #[serde(skip_serializing_if = "Option::is_none")]
    monitor: Option<Monitor>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reaction_s: Option<f64>,
    modules: Vec<Module>,
    tests: Vec<TestSpec>,
}

impl Spec {
    /// Reads and validates a spec file.
    pub fn from_path(path: &Path) -> Result<Spec, InputError> {
        let (bytes, shown) = read_input(path)?;
        Self::from_yaml_bytes(&bytes, &shown)
    }

    /// Parses and validates spec bytes; `origin` names them in errors.
    pub fn from_yaml_bytes(bytes: &[u8], origin: &str) -> Result<Spec, InputError> {
        let text = crate::error::decode_utf8(bytes, origin)?;
        Self::from_yaml_str(text, origin)
    }

    /// Parses and validates spec text; `origin` names it in errors.
    pub fn from_yaml_str(text: &str, origin: &str) -> Result<Spec, InputError> {
        let blank = text
            .lines()
            .all(|l| l.trim().is_empty() || l.trim_start().starts_with('#'));
        if blank {
            return Err(InputError::whole(origin, "the spec is empty").with_hint(
                "a spec needs at least `name`, `modules` and `tests`; see specs/ for examples",
            ));
        }
        let raw = raw::parse(text, origin)?;
        raw::validate(raw, origin)
    }

    /// The system's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Free-text description, if any.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }
    /// The unrolling window.
    pub fn window(&self) -> Window {
        self.window
    }
    /// When the monitor evaluates, if the spec says (`monitor:` with a
    /// rate).
    pub fn monitor(&self) -> Option<&Monitor> {
        self.monitor.as_ref()
    }
    /// The time the system needs after the monitor decides
    /// (`monitor.reaction_s`), if the spec says.
    pub fn reaction_s(&self) -> Option<f64> {
        self.reaction_s
    }
    /// Modules, in spec order.
    pub fn modules(&self) -> &[Module] {
        &self.modules
    }
    /// Candidate tests, in spec order.
    pub fn tests(&self) -> &[TestSpec] {
        &self.tests
    }
    /// A module by id.
    pub fn module(&self, id: ModuleId) -> &Module {
        &self.modules[id.0 as usize]
    }
    /// A test by id.
    pub fn test(&self, id: TestId) -> &TestSpec {
        &self.tests[id.index()]
    }
    /// The test with index `i`, if the spec has one.
    pub fn test_id(&self, i: usize) -> Option<TestId> {
        (i < self.tests.len()).then_some(TestId(i as u32))
    }
    /// Looks a test up by name.
    pub fn test_by_name(&self, name: &str) -> Option<TestId> {
        self.tests
            .iter()
            .position(|t| t.name == name)
            .map(|i| TestId(i as u32))
    }
    /// The test named `name`, or an error with a did-you-mean hint (for
    /// CLI flags such as `--exclude`).
    pub fn resolve_test(&self, name: &str, flag: &str) -> Result<TestId, InputError> {
        self.test_by_name(name).ok_or_else(|| {
            let mut e = InputError::whole(flag, format!("no candidate test named `{name}`"));
            e = match did_you_mean(name, self.tests.iter().map(|t| t.name.as_str())) {
                Some(s) => e.with_hint(format!("did you mean `{s}`?")),
                None => e.with_hint("`persys-plan check SPEC` lists the candidate tests"),
            };
            e
        })
    }
    /// The same spec with another window (the `--steps` / `--window-s`
    /// overrides). The window is validated like the spec's own.
    pub fn with_window(&self, window: Window) -> Result<Spec, InputError> {
        raw::check_window(window, "command line")?;
        let mut s = self.clone();
        s.window = window;
        Ok(s)
    }
    /// The same spec with every rated module's phase moved by
    /// `shift(i)` seconds (`i` its index), modulo its period: the schedule
    /// a small timing jitter gives.
    pub fn with_phase_shifts(&self, shift: impl Fn(usize) -> f64) -> Spec {
        let mut s = self.clone();
        for (i, m) in s.modules.iter_mut().enumerate() {
            if let Some(r) = m.rate_hz {
                let p = (m.phase_s + shift(i)).rem_euclid(1.0 / r);
                m.phase_s = if p >= 1.0 / r { 0.0 } else { p };
            }
        }
        s
    }
    /// The same spec with every module's fault kind set to `fault` (the
    /// `--fault-model` override: `execution` = all intermittent, `module` =
    /// all persistent).
    pub fn with_fault(&self, fault: FaultKind) -> Spec {
        let mut s = self.clone();
        for m in &mut s.modules {
            m.fault = fault;
        }
        s
    }
    /// The granularity of fault hypotheses: `execution` (every module
    /// intermittent), `module` (every module persistent) or `mixed`.
    pub fn fault_model(&self) -> FaultModel {
        let persistent = self
            .modules
            .iter()
            .filter(|m| m.fault == FaultKind::Persistent)
            .count();
        match persistent {
            0 => FaultModel::Execution,
            p if p == self.modules.len() => FaultModel::Module,
            _ => FaultModel::Mixed,
        }
    }
    /// Whether every module has a fault probability (its own or the
    /// spec's default), so that rates can be computed.
    pub fn has_fault_probabilities(&self) -> bool {
        self.modules.iter().all(|m| m.fault_probability.is_some())
    }
    /// Whether any module has a rate (so the window matters).
    pub fn has_rated_modules(&self) -> bool {
        self.modules.iter().any(|m| m.rate_hz.is_some())
    }
}

impl std::fmt::Display for FaultKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
