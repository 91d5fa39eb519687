//! The workflow stage: everything a front end does, done once.
//!
//! The engines below this stage each answer one question (unroll a spec,
//! compute kappa, plan, identify, simulate). Every front end needs the same
//! sequence of them: load the input once (its origin, bytes, hash and the
//! size limits), unroll it once, compute kappa with a certificate that is
//! checked before anyone sees it, plan, validate the design on synthetic
//! syndromes under one policy, sweep the window, and gather the evidence
//! report's data. This module owns that sequence, so the command line, the
//! evidence report, the examples and the Python bindings call it instead of
//! re-implementing a step. It never prints; long steps take a progress
//! callback.
//!
//! ```
//! use persys_plan::analysis::{certified_kappa, Loaded};
//! use persys_plan::limits::Limits;
//! let yaml = br#"
//! name: three
//! window: { steps: 1 }
//! modules:
//!   - { name: a, rate_hz: 10 }
//!   - { name: b, rate_hz: 10 }
//!   - { name: c, rate_hz: 10 }
//! tests:
//!   - { name: ab, between: [a, b] }
//!   - { name: bc, between: [b, c] }
//!   - { name: ca, between: [c, a] }
//! "#;
//! let loaded = Loaded::spec_bytes(yaml.to_vec(), "three.yaml", None, Limits::default()).unwrap();
//! let k = certified_kappa(loaded.graph()).unwrap();
//! assert_eq!(k.kappa(), 1);
//! assert_eq!(loaded.source().sha256().len(), 64);
//! ```

mod certify;
mod delays;
mod error;
mod evidence;
mod jobs;
mod load;
mod planning;
mod review;
mod risk;
mod runtime;
mod sweep;
mod validate;
mod verify;
mod warnings;
mod windows;

pub use certify::{
    certificate_file, certificate_source, certified_kappa, check_certificate, design_certificate,
    input_certificate, lower_for, two_sided,
};
pub use delays::{
    deadline_requirements, delays_job, Budget, DelaysJob, DelaysRun, ModuleDelay, DEADLINE_POLICY,
};
pub use error::{no_progress, AnalysisError, Progress, ProgressFn};
pub use evidence::{
    build_evidence, DesignEvidence, Evidence, EvidenceCertificates, EvidenceSettings, TimePoint,
    WeakSpot, EXHAUSTIVE_CROSS_CHECK_MAX_FREE, ROBUST_PARETO_MAX_TESTS,
};
pub use jobs::{
    kappa_job, pareto_job, plan_job, KappaJob, KappaRun, ParetoJob, ParetoRun, PlanGoal, PlanJob,
    PlanRun, RateChoice,
};
pub use load::{Loaded, LoadedSpec, Model, Source};
pub use planning::{export_design, planner, window_planner};
pub use review::{
    criticality, criticality_in, criticality_windows, design_criticality, design_criticality_in,
    local_diagnosability, local_diagnosability_windows, Criticality, LocalReport, ModuleLocal,
    CRITICAL_MAX_EDGES,
};
pub use risk::{
    kappa_for_rate, rates_per_bound, risk_job, tail_probabilities, wilson95, Beyond, BoundRisk,
    RiskJob, RiskRun,
};
pub use runtime::{
    identify_syndrome, identify_with_kappa, simulate_graph, Algorithm, Identifier, IdentifyRun,
    SimulateJob, SimulationRun, DEFAULT_MAX_FAULT_SETS, MAX_TRIALS,
};
pub use sweep::{window_sweep, SweepPoint, SweepSettings, MAX_SWEEP};
pub use validate::{
    validate_design, validate_outcome, Validation, ValidationSettings, WindowValidation,
};
pub use verify::{verify_certificate, Verdict};
pub use warnings::{spec_warnings, SpecWarning, LONG_WINDOW_S};
pub use windows::{
    answer_windows, best_phase, check_job, design_windows, design_windows_certificate,
    every_window_beside, jitter_check, kappa_windows, loaded_window_at, loaded_windows,
    steady_state, validate_in_windows, window_of_execution, windows_certificate, witness_graph,
    BestPhase, CheckRun, JitterCheck, SteadyState, WindowKappa, BESIDE_MAX_WORK,
    BEST_PHASE_MAX_WORK, JITTER_SHIFT_S,
};
