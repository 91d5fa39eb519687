//! The main job (`persys-plan SPEC --target-kappa K`, `--pareto`,
//! `--budget C`) and the evidence report.

use std::path::Path;
use std::time::Instant;

use persys_plan::analysis::{
    answer_windows, build_evidence, design_certificate, design_criticality_in, design_windows,
    design_windows_certificate, export_design, planner, validate_in_windows, window_planner,
    witness_graph, EvidenceSettings, Loaded, Validation, ValidationPolicy,
};
use persys_plan::error::InputError;
use persys_plan::plan::{
    settings::InjectedFault, PlanOutcome, PlanProgress, PlanSettings, PlanStatus, SolverChoice,
};
use persys_plan::report::evidence::Provenance;
use persys_plan::report::write::{
    check_report_dir, python_checker, write_evidence_report, ReportError,
};
use persys_plan::report::{json, text};
use persys_plan::spec::{Spec, TestId};
use persys_plan::unroll::windows::{Alignment, WindowSet, WindowSettings};

use super::args::{FaultArg, PlanArgs, PlanOptions, ReportArgs, SolverArg};
use super::common::{
    load_spec, out, print_json, write_json_file, Bar, CliError, EXIT_INTERNAL, EXIT_NEGATIVE,
};

/// Planner settings from the flags, test names resolved against the spec.
fn plan_settings(o: &PlanOptions, spec: &Spec) -> Result<PlanSettings, CliError> {
    let resolve = |names: &[String], flag: &str| -> Result<Vec<TestId>, CliError> {
        names
            .iter()
            .map(|n| spec.resolve_test(n, flag).map_err(CliError::from))
            .collect()
    };
    let mut s = PlanSettings::new()
        .with_solver(match o.solver {
            SolverArg::Highs => SolverChoice::Highs,
            SolverArg::Cbc => SolverChoice::Cbc,
        })
        .with_time_limit(o.time_limit)
        .with_exclude(resolve(&o.exclude, "--exclude")?)
        .with_require(resolve(&o.require, "--require")?)
        .with_verbose(o.verbose && !o.json);
    if let Some(f) = o.inject_fault {
        s = s.with_injected_fault(match f {
            FaultArg::Milp => InjectedFault::Milp,
            FaultArg::Lp => InjectedFault::Lp,
        });
    }
    Ok(s)
}

fn policy(o: &PlanOptions) -> ValidationPolicy {
    ValidationPolicy {
        trials: o.validate_trials,
        seed: o.seed,
        ..ValidationPolicy::default()
    }
}

/// 0 optimal, 1 unreachable or time limit, 3 when a solver failed (the
/// result, if any, has been printed).
fn exit_code(o: &PlanOutcome) -> u8 {
    if !o.solver_errors().is_empty() {
        return EXIT_INTERNAL;
    }
    match o.status() {
        PlanStatus::Optimal => 0,
        _ => EXIT_NEGATIVE,
    }
}

/// A validation that misidentified a syndrome within kappa is a bug in
/// persys-plan, reported after the results have been printed.
fn validation_bug(v: Option<&Validation>, seed: u64) -> Result<(), CliError> {
    match v {
        Some(v) if !v.passed() => Err(CliError::Internal(format!(
            "BUG: the design misidentified {} syndrome(s) with at most kappa = {} faults (seed {seed}); please report this with the spec",
            v.misidentified(),
            v.design_kappa
        ))),
        _ => Ok(()),
    }
}

/// The main job.
pub(crate) fn plan(a: &PlanArgs) -> Result<u8, CliError> {
    let Some(path) = &a.spec else {
        return Err(InputError::whole("command line", "no spec given").into());
    };
    if a.target_kappa.is_none() && !a.pareto && a.budget.is_none() {
        return Err(InputError::whole("command line", "a spec was given without a question")
            .with_hint("add --target-kappa K, --pareto or --budget C; or use a subcommand (check, unroll, kappa)")
            .into());
    }
    if let Some(b) = a.budget {
        if !(b.is_finite() && b >= 0.0) {
            return Err(InputError::whole(
                "--budget",
                format!("the budget must be a non-negative number, not {b}"),
            )
            .into());
        }
    }
    if let (Some(dir), Some(target)) = (&a.report, a.target_kappa) {
        return report(path, target, dir, &a.options, &a.windows.settings());
    }
    if a.report.is_some() {
        return Err(
            InputError::whole("--report", "the report is written for one target")
                .with_hint("use --report with --target-kappa K (it includes the Pareto curve)")
                .into(),
        );
    }
    let o = &a.options;
    let loaded = load_spec(path, &o.window, o.limits.limits())?;
    let spec = loaded
        .spec()
        .ok_or_else(|| CliError::Internal("spec expected".into()))?;
    let settings = plan_settings(o, spec)?;
    let window_settings = a.windows.settings();
    let answer = window_settings.resolve(Some(spec))?;
    let every = answer != Alignment::Start;
    let set = answer_windows(&loaded, &window_settings)?;
    if a.pareto {
        return pareto(&loaded, set.as_ref(), &settings, o, a.robust);
    }
    let mut planner = match &set {
        Some(set) => window_planner(&loaded, set, &settings)?,
        None => planner(&loaded, &settings)?,
    };
    if a.robust {
        planner = planner.robust();
    }
    let bar = Bar::new(o.quiet || o.json);
    let (outcome, budget) = match a.budget {
        Some(b) => {
            let answer =
                planner.best_within_budget(b, &|d, t| bar.targets("planning within budget", d, t));
            bar.finish();
            let answer = answer?;
            let Some(plan) = answer.plan().cloned() else {
                if o.json {
                    print_json(&json::over_budget_json(b, planner.required_cost()))?;
                } else {
                    out(&text::budget_text(&answer, b))?;
                }
                return Ok(EXIT_NEGATIVE);
            };
            (plan, Some((answer, b)))
        }
        None => {
            let plan = planner.plan_observed(a.target_kappa.unwrap_or(0), &|p| match p {
                PlanProgress::Round(r) => bar.spin("planning, MILP round", r as u64),
                PlanProgress::LostTests { round, remaining } => bar.spin(
                    &format!("planning, round {round}: lost-test checks left"),
                    remaining as u64,
                ),
            });
            bar.finish();
            (plan?, None)
        }
    };
    if let Some(path) = &a.certificate {
        match &set {
            Some(set) => match design_windows_certificate(&loaded, set, &outcome)? {
                Some(file) => write_json_file(path, &file)?,
                None => write_design_certificate(&loaded, &outcome, path)?,
            },
            None => write_design_certificate(&loaded, &outcome, path)?,
        }
    }
    if let Some(path) = &a.export_design {
        match outcome.design() {
            Some(d) => {
                let yaml = export_design(&loaded, d, &settings)?;
                std::fs::write(path, yaml).map_err(|e| {
                    CliError::from(InputError::whole(
                        &path.display().to_string(),
                        format!("cannot write the design: {e}"),
                    ))
                })?;
            }
            None => eprintln!(
                "note: no design written to {}: target kappa {} is unreachable, so there is no design",
                path.display(),
                outcome.target()
            ),
        }
    }
    let validation = if a.no_validate {
        None
    } else {
        let bar = Bar::new(o.quiet || o.json);
        let v = validate_in_windows(&loaded, set.as_ref(), &outcome, policy(o), &|p| {
            bar.report(p)
        });
        bar.finish();
        v?
    };
    // The design's kappa in every window: the answer itself with
    // `--alignment every`, beside the start-up answer otherwise.
    let steady = design_windows(&loaded, set.as_ref(), &outcome, window_settings.max_windows)?;
    let critical = match (a.critical, outcome.design()) {
        (true, Some(d)) => Some(design_criticality_in(
            &loaded,
            d,
            &settings,
            every.then_some(&window_settings),
        )?),
        _ => None,
    };
    let (Some(spec), Some(u)) = (
        loaded.spec(),
        witness_graph(&loaded, set.as_ref(), &outcome),
    ) else {
        return Err(CliError::Internal("spec expected".into()));
    };
    let windows_doc = steady.as_ref().map(|st| json::windows_json(st, answer));
    if o.json {
        let doc = match &budget {
            Some((b, c)) => {
                json::budget_plan_json(spec, u, b, *c, settings.solver(), validation.as_ref())
            }
            None => {
                let mut doc =
                    json::plan_json(spec, u, &outcome, settings.solver(), validation.as_ref());
                doc.design_critical = critical.as_ref().map(json::design_critical_json);
                Some(doc)
            }
        };
        if let Some(mut doc) = doc {
            doc.windows = windows_doc;
            print_json(&doc)?;
        }
    } else {
        let mut s = String::new();
        if let Some((b, c)) = &budget {
            s += &text::budget_text(b, *c);
        }
        s += &text::plan_text(spec, u, &outcome, settings.solver());
        let whose = if outcome.design().is_some() {
            "the design's"
        } else {
            "the candidates'"
        };
        match &steady {
            Some(st) => s += &text::windows_text(st, whose, answer),
            None if outcome.design().is_some() && !every && spec.has_rated_modules() => {
                s += "windows: this is the start-up window [0, W) alone; the design's kappa over every window a running monitor evaluates was not computed here (too many windows or too large): plan without --alignment start\n";
            }
            None => {}
        }
        if let (Some(v), Some(set)) = (&validation, &set) {
            s += &format!(
                "validation across every one of the {} windows ({} syndromes per fault count in each, seeds {}..{}):\n",
                set.windows.len(),
                v.policy.trials,
                v.policy.seed,
                v.policy.seed.wrapping_add(set.windows.len() as u64 - 1)
            );
            s += &text::validation_text(v);
            s += &text::validation_windows_text(v);
        } else if let Some(v) = &validation {
            s += &text::validation_text(v);
        }
        if let Some(c) = &critical {
            s += "\nthe design, losing a test or an outcome:\n";
            s += &text::critical_text(c);
        }
        out(&s)?;
    }
    validation_bug(validation.as_ref(), o.seed)?;
    Ok(exit_code(&outcome))
}

/// Writes the certificate of a plan's design (its kappa, both halves).
/// An unreachable target has no design: nothing is written and the
/// output says why.
fn write_design_certificate(loaded: &Loaded, o: &PlanOutcome, path: &Path) -> Result<(), CliError> {
    match design_certificate(loaded, o)? {
        Some(file) => write_json_file(path, &file),
        None => {
            eprintln!(
                "note: no certificate written to {}: target kappa {} is unreachable, so there is no design",
                path.display(),
                o.target()
            );
            Ok(())
        }
    }
}

fn pareto(
    loaded: &Loaded,
    set: Option<&WindowSet>,
    settings: &PlanSettings,
    o: &PlanOptions,
    robust: bool,
) -> Result<u8, CliError> {
    let start = Instant::now();
    let mut planner = match set {
        Some(set) => window_planner(loaded, set, settings)?,
        None => planner(loaded, settings)?,
    };
    if robust {
        planner = planner.robust();
    }
    let bar = Bar::new(o.quiet || o.json);
    let rows = planner.pareto(&|d, t| bar.targets("Pareto sweep", d, t));
    bar.finish();
    let rows = rows?;
    let spec = loaded
        .spec()
        .ok_or_else(|| CliError::Internal("spec expected".into()))?;
    let doc = json::pareto_json(
        spec,
        &rows,
        settings.solver(),
        start.elapsed().as_secs_f64(),
    );
    if o.json {
        print_json(&doc)?;
    } else {
        out(&text::pareto_text(&doc))?;
    }
    if rows.iter().any(|r| !r.solver_errors().is_empty()) {
        return Ok(EXIT_INTERNAL);
    }
    let all_optimal = rows.iter().all(|r| r.status() == PlanStatus::Optimal);
    Ok(if all_optimal { 0 } else { EXIT_NEGATIVE })
}

/// `persys-plan report SPEC --target-kappa K --out DIR`.
pub(crate) fn report_command(a: &ReportArgs) -> Result<u8, CliError> {
    report(
        &a.spec,
        a.target_kappa,
        &a.out,
        &a.options,
        &a.windows.settings(),
    )
}

/// A report error as the command line reports it: a folder it may not
/// write into, or cannot write, is the user's to fix (exit 2).
fn report_error(dir: &Path, e: ReportError) -> CliError {
    match e.as_input(dir, "--force") {
        Ok(input) => CliError::Input(input),
        Err(internal) => CliError::Internal(internal),
    }
}

fn report(
    path: &Path,
    target: usize,
    dir: &Path,
    o: &PlanOptions,
    windows: &WindowSettings,
) -> Result<u8, CliError> {
    check_report_dir(dir, o.force).map_err(|e| report_error(dir, e))?;
    let loaded = load_spec(path, &o.window, o.limits.limits())?;
    let Some((spec, _)) = loaded.spec_and_graph() else {
        return Err(CliError::Internal("spec expected".into()));
    };
    let set = answer_windows(&loaded, windows)?;
    let settings = EvidenceSettings {
        target,
        plan: plan_settings(o, spec)?,
        validation: policy(o),
    };
    let bar = Bar::new(o.quiet || o.json);
    let ev = build_evidence(&loaded, &settings, set.as_ref(), &|p| bar.report(p));
    bar.finish();
    let ev = ev?;
    let prov = Provenance {
        command_line: std::env::args().collect(),
        settings: &settings.plan,
        seed: o.seed,
    };
    let checker = python_checker("python3");
    let files = write_evidence_report(&loaded, &ev, &prov, dir, Some(&checker), o.force)
        .map_err(|e| report_error(dir, e))?;
    let solver = settings.plan.solver();
    let u = witness_graph(&loaded, set.as_ref(), &ev.plan)
        .ok_or_else(|| CliError::Internal("spec expected".into()))?;
    let steady = if ev.design.is_some() {
        ev.windows_design.as_ref()
    } else {
        ev.windows_full.as_ref()
    };
    if o.json {
        let mut doc = json::plan_json(
            spec,
            u,
            &ev.plan,
            solver,
            ev.design.as_ref().map(|d| &d.validation),
        );
        doc.windows = steady.map(|st| json::windows_json(st, ev.alignment));
        print_json(&doc)?;
    } else {
        let mut s = text::plan_text(spec, u, &ev.plan, solver);
        if let Some(st) = steady {
            let whose = if ev.design.is_some() {
                "the design's"
            } else {
                "the candidates'"
            };
            s += &text::windows_text(st, whose, ev.alignment);
        }
        if let Some(v) = ev.design.as_ref().map(|d| &d.validation) {
            s += &text::validation_text(v);
        }
        s += &format!("\nevidence report written to {}:\n", dir.display());
        for f in &files {
            s += &format!("  {}\n", f.display());
        }
        out(&s)?;
    }
    validation_bug(ev.design.as_ref().map(|d| &d.validation), o.seed)?;
    Ok(exit_code(&ev.plan))
}
