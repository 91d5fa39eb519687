//! Schema identifiers, one per document.
/// `check` on a spec.
pub const CHECK: &str = "persys-plan/check/1";
/// `check` on an edge list.
pub const CHECK_GRAPH: &str = "persys-plan/check-graph/1";
/// `unroll --format json`.
pub const UNROLL: &str = "persys-plan/unroll/1";
/// `kappa --json`.
pub const KAPPA: &str = "persys-plan/kappa/1";
/// `kappa --sweep-steps --json`.
pub const KAPPA_SWEEP: &str = "persys-plan/kappa-sweep/1";
/// The main job (`--target-kappa`, `--budget`, `report --json`).
pub const PLAN: &str = "persys-plan/plan/1";
/// `--budget` when the required tests alone exceed the budget.
pub const OVER_BUDGET: &str = "persys-plan/over-budget/1";
/// `--pareto --json`.
pub const PARETO: &str = "persys-plan/pareto/1";
/// `identify --json`.
pub const IDENTIFY: &str = "persys-plan/identify/1";
/// `simulate --json`.
pub const SIMULATE: &str = "persys-plan/simulate/1";
/// `gen ... --json`.
pub const GRAPH: &str = "persys-plan/graph/1";
/// `report.json` of the evidence report.
pub const REPORT: &str = "persys-plan/report/2";
/// An error, with `--json`.
pub const ERROR: &str = "persys-plan/error/1";
/// `verify`.
pub const VERIFY: &str = "persys-plan/verify/1";
/// `risk --json`.
pub const RISK: &str = "persys-plan/risk/1";
/// `delays --json`.
pub const DELAYS: &str = crate::report::delays::ID;
/// A certificate file (`kappa --certificate`).
pub const CERTIFICATE: &str = "persys-plan/certificate/1";
/// Certificate files over every window (`--alignment every`).
pub const CERTIFICATE_WINDOWS: &str = "persys-plan/certificate/2";
