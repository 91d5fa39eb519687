//! Renderings of planning outcomes.

use std::fmt::Write;

use serde::Serialize;

use super::{names, set_text, WitnessJson};
use crate::plan::{PlanOutcome, PlanStatus, PlanTiming};
use crate::spec::Spec;
use crate::unroll::UnrolledGraph;

/// A selected test in JSON.
#[derive(Serialize)]
pub struct SelectedTestJson {
    /// Name.
    pub name: String,
    /// Cost.
    pub cost: f64,
    /// Kind label, if any.
    pub kind: Option<String>,
    /// Whether it was forced (`required: true` or `--require`).
    pub required: bool,
}

/// The main job's JSON document.
#[derive(Serialize)]
pub struct PlanJson {
    /// `optimal`, `unreachable` or `time_limit`.
    pub status: &'static str,
    /// The target kappa.
    pub target_kappa: usize,
    /// Total cost of the selected tests (`null` if unreachable).
    pub cost: Option<f64>,
    /// LP-relaxation lower bound on the cost of any design reaching the
    /// target (`null` if unreachable).
    pub lp_bound: Option<f64>,
    /// kappa of the selected design, recomputed (`null` if unreachable).
    pub kappa: Option<usize>,
    /// The selected tests.
    pub selected_tests: Vec<SelectedTestJson>,
    /// Solve rounds.
    pub rounds: usize,
    /// Cuts added.
    pub cuts: usize,
    /// For `optimal`/`time_limit`: why the design's kappa is not higher;
    /// for `unreachable`: why the target cannot be reached.
    pub witness: Option<WitnessJson>,
    /// For `unreachable`: the largest kappa the allowed candidates reach.
    pub max_reachable: Option<usize>,
    /// Nodes of the unrolled graph.
    pub nodes: usize,
    /// Edges of the unrolled graph with every candidate.
    pub candidate_edges: usize,
    /// MILP solver.
    pub solver: &'static str,
    /// A solver failure, when one happened (the exit code is then 3).
    pub solver_error: Option<String>,
    /// Synthetic-syndrome validation of the design (unless skipped).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation: Option<serde_json::Value>,
    /// Times in seconds.
    pub timing: PlanTiming,
}

/// Builds the JSON document of one outcome.
pub fn plan_json(
    spec: &Spec,
    u: &UnrolledGraph,
    o: &PlanOutcome,
    solver: &'static str,
) -> PlanJson {
    let g = u.graph();
    let w = match o.status {
        PlanStatus::Unreachable => o.unreachable_witness.as_ref(),
        _ => o.design_witness.as_ref(),
    };
    PlanJson {
        status: o.status.as_str(),
        target_kappa: o.target,
        cost: o.cost.map(round6),
        lp_bound: o.lp_bound,
        kappa: o.kappa,
        selected_tests: o
            .selected
            .iter()
            .map(|&t| {
                let x = spec.test(t);
                SelectedTestJson {
                    name: x.name().to_string(),
                    cost: x.cost(),
                    kind: x.kind().map(|k| k.as_str().to_string()),
                    required: x.required(),
                }
            })
            .collect(),
        rounds: o.rounds,
        cuts: o.cuts,
        witness: w.map(|w| WitnessJson {
            f1: names(g, &w.f1),
            f2: names(g, &w.f2),
        }),
        max_reachable: o.max_reachable,
        nodes: g.node_count(),
        candidate_edges: g.edge_count(),
        solver,
        solver_error: o.solver_error.clone(),
        validation: None,
        timing: o.timing,
    }
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// Human-readable report of one outcome.
pub fn plan_text(spec: &Spec, u: &UnrolledGraph, o: &PlanOutcome, solver: &str) -> String {
    let g = u.graph();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "plan for `{}` over {} ({} executions, {} candidate edges), target kappa {}",
        spec.name(),
        spec.window(),
        g.node_count(),
        g.edge_count(),
        o.target
    );
    match o.status {
        PlanStatus::Unreachable => {
            let k = o.max_reachable.unwrap_or(0);
            let _ = writeln!(s, "status: UNREACHABLE");
            if g.node_count() <= 2 * o.target {
                let _ = writeln!(
                    s,
                    "  kappa {} needs at least {} executions; the window has {} (lengthen it with --steps)",
                    o.target,
                    2 * o.target + 1,
                    g.node_count()
                );
            }
            let _ = writeln!(
                s,
                "  with every allowed candidate test the design reaches kappa {k}"
            );
            if let Some(w) = &o.unreachable_witness {
                let _ = writeln!(
                    s,
                    "  these fault sets share a syndrome under every candidate test, so kappa {} is impossible:",
                    k + 1
                );
                let _ = writeln!(s, "    F1 = {}", set_text(g, &w.f1, 24));
                let _ = writeln!(s, "    F2 = {}", set_text(g, &w.f2, 24));
                let _ = writeln!(
                    s,
                    "  executions {} are tested from outside only by {}; add candidate tests into them",
                    set_text(g, &w.set, 12),
                    set_text(g, &w.boundary, 12)
                );
            }
        }
        PlanStatus::Optimal | PlanStatus::TimeLimit | PlanStatus::SolverError => {
            let status = match o.status {
                PlanStatus::Optimal => "optimal (proven)",
                PlanStatus::TimeLimit => "TIME LIMIT: best design found, optimality not proven",
                _ => "SOLVER ERROR: best design found, optimality not proven",
            };
            let _ = writeln!(s, "status: {status}");
            let _ = writeln!(
                s,
                "cost {}   LP lower bound {}   kappa of the design {}",
                fmt_num(o.cost.unwrap_or(0.0)),
                o.lp_bound.map_or("-".into(), fmt_num),
                o.kappa.map_or("-".into(), |k| k.to_string())
            );
            let _ = writeln!(
                s,
                "\nselected tests ({} of {}):",
                o.selected.len(),
                spec.tests().len()
            );
            let w = o
                .selected
                .iter()
                .map(|&t| spec.test(t).name().len())
                .max()
                .unwrap_or(4)
                .max(4);
            let _ = writeln!(s, "  {:<w$}  {:<19}  {:>8}", "test", "kind", "cost");
            for &t in &o.selected {
                let x = spec.test(t);
                let req = if x.required() { "  (required)" } else { "" };
                let _ = writeln!(
                    s,
                    "  {:<w$}  {:<19}  {:>8}{req}",
                    x.name(),
                    x.kind().map_or("-", |k| k.as_str()),
                    fmt_num(x.cost())
                );
            }
            if let (Some(wit), Some(k)) = (&o.design_witness, o.kappa) {
                let _ = writeln!(s, "\nwhy the design's kappa is {k}, not {}:", k + 1);
                let _ = writeln!(s, "  F1 = {}", set_text(g, &wit.f1, 16));
                let _ = writeln!(s, "  F2 = {}", set_text(g, &wit.f2, 16));
            }
        }
    }
    if let Some(e) = &o.solver_error {
        let _ = writeln!(s, "\nsolver failure: {e}");
    }
    let t = &o.timing;
    let _ = writeln!(
        s,
        "\nsolver {solver}: {} round{}, {} cut{}, {:.3} s (MILP {:.3} s, LP {:.3} s, kappa {:.3} s)",
        o.rounds,
        if o.rounds == 1 { "" } else { "s" },
        o.cuts,
        if o.cuts == 1 { "" } else { "s" },
        t.total_s,
        t.milp_s,
        t.lp_s,
        t.kappa_s
    );
    s
}

/// A cost without float noise (`12.5`, not `12.499999999`).
pub fn fmt_num(x: f64) -> String {
    let r = round6(x);
    if r.fract() == 0.0 && r.abs() < 1e15 {
        format!("{}", r as i64)
    } else {
        format!("{r}")
    }
}

/// One row of the Pareto JSON.
#[derive(Serialize)]
pub struct ParetoRow {
    /// Target kappa.
    pub target_kappa: usize,
    /// Status of that target.
    pub status: &'static str,
    /// Minimum cost.
    pub cost: Option<f64>,
    /// LP bound.
    pub lp_bound: Option<f64>,
    /// kappa of the design (may exceed the target).
    pub kappa: Option<usize>,
    /// Selected test names.
    pub selected_tests: Vec<String>,
    /// Rounds for this target.
    pub rounds: usize,
    /// Cuts added for this target.
    pub cuts: usize,
}

/// The `--pareto` JSON document.
#[derive(Serialize)]
pub struct ParetoJson {
    /// Spec name.
    pub name: String,
    /// Largest kappa reachable with every allowed candidate.
    pub max_kappa: usize,
    /// One row per target from 0 to `max_kappa`.
    pub pareto: Vec<ParetoRow>,
    /// MILP solver.
    pub solver: &'static str,
    /// Times in seconds.
    pub timing: ParetoTiming,
}

/// Times of a Pareto sweep.
#[derive(Serialize)]
pub struct ParetoTiming {
    /// The whole sweep.
    pub total_s: f64,
    /// Per target, in order.
    pub per_target_s: Vec<f64>,
}

/// Builds the Pareto document.
pub fn pareto_json(
    spec: &Spec,
    rows: &[PlanOutcome],
    max_kappa: usize,
    solver: &'static str,
    total_s: f64,
) -> ParetoJson {
    ParetoJson {
        name: spec.name().to_string(),
        max_kappa,
        pareto: rows
            .iter()
            .map(|o| ParetoRow {
                target_kappa: o.target,
                status: o.status.as_str(),
                cost: o.cost.map(round6),
                lp_bound: o.lp_bound,
                kappa: o.kappa,
                selected_tests: o
                    .selected
                    .iter()
                    .map(|&t| spec.test(t).name().to_string())
                    .collect(),
                rounds: o.rounds,
                cuts: o.cuts,
            })
            .collect(),
        solver,
        timing: ParetoTiming {
            total_s,
            per_target_s: rows.iter().map(|o| o.timing.total_s).collect(),
        },
    }
}

/// The Pareto table as text.
pub fn pareto_text(doc: &ParetoJson) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "minimum cost against target kappa for `{}` (max reachable {})",
        doc.name, doc.max_kappa
    );
    let _ = writeln!(
        s,
        "{:>6}  {:>12}  {:>10}  {:>10}  {:>6}  {:>6}  tests",
        "kappa", "status", "cost", "LP bound", "tests", "rounds"
    );
    for r in &doc.pareto {
        let _ = writeln!(
            s,
            "{:>6}  {:>12}  {:>10}  {:>10}  {:>6}  {:>6}  {}",
            r.target_kappa,
            r.status,
            r.cost.map_or("-".into(), fmt_num),
            r.lp_bound.map_or("-".into(), fmt_num),
            r.selected_tests.len(),
            r.rounds,
            r.selected_tests.join(", ")
        );
    }
    let _ = writeln!(s, "total {:.3} s", doc.timing.total_s);
    s
}
