//! The main job (`persys-plan SPEC --target-kappa K`, `--pareto`,
//! `--budget C`) and the evidence report.

use std::path::Path;
use std::time::Instant;

use persys_plan::analysis::{
    answer_windows, build_evidence, pareto_job, plan_job, witness_graph, EvidenceSettings,
    LoadedSpec, ParetoJob, PlanGoal, PlanJob, PlanRun, Validation, ValidationSettings,
};
use persys_plan::error::InputError;
use persys_plan::plan::{PlanOutcome, PlanSettings, PlanStatus};
use persys_plan::report::evidence::Provenance;
use persys_plan::report::write::{
    check_report_dir, python_checker, write_evidence_report, ReportError,
};
use persys_plan::report::{json, text};
use persys_plan::spec::{Spec, TestId};
use persys_plan::unroll::windows::{Alignment, WindowSettings};

use super::args::{PlanArgs, PlanOptions, ReportArgs};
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
    let s = PlanSettings::new()
        .with_solver(o.solver)
        .with_time_limit(o.time_limit)
        .with_exclude(resolve(&o.exclude, "--exclude")?)
        .with_require(resolve(&o.require, "--require")?)
        .with_verbose(o.verbose)
        // A count beyond the address space is more than any spec has tests
        // to combine: the largest count stands for it.
        .with_tie_limit(usize::try_from(o.tie_limit).unwrap_or(usize::MAX))
        .with_tie_nodes(o.tie_nodes);
    Ok(s)
}

fn policy(o: &PlanOptions) -> ValidationSettings {
    ValidationSettings {
        trials: o.validate_trials,
        seed: o.seed,
        ..ValidationSettings::default()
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
    if a.target_kappa.is_none() && !a.pareto && a.budget.is_none() && a.target_rate.is_none() {
        return Err(InputError::whole("command line", "a spec was given without a question")
            .with_hint("add --target-kappa K, --target-rate R, --pareto or --budget C; or use a subcommand (check, unroll, kappa, risk)")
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
    let spec = loaded.spec();
    let settings = plan_settings(o, spec)?;
    if a.pareto {
        let job = ParetoJob {
            robust: a.robust,
            plan: settings,
            windows: a.windows.settings(),
        };
        return pareto(&loaded, &job, o);
    }
    let goal = match (a.budget, a.target_rate) {
        (Some(b), _) => PlanGoal::Budget(b),
        (None, Some(r)) => PlanGoal::Rate(r),
        (None, None) => PlanGoal::Target(a.target_kappa.unwrap_or(0)),
    };
    let job = PlanJob {
        robust: a.robust,
        windows: a.windows.settings(),
        validation: (!a.no_validate).then(|| policy(o)),
        certificate: a.certificate.is_some(),
        export_design: a.export_design.is_some(),
        critical: a.critical,
        delays: a.delays,
        max_delay: a.max_delay,
        ..PlanJob::new(goal, settings)
    };
    let bar = Bar::new(o.quiet || o.json);
    let run = plan_job(&loaded, &job, &|p| bar.report(p));
    bar.finish();
    let run = run?;
    let Some(outcome) = &run.outcome else {
        let b = match job.goal {
            PlanGoal::Budget(b) => b,
            PlanGoal::Target(_) | PlanGoal::Rate(_) => 0.0,
        };
        match (&run.budget, o.json) {
            (_, true) => print_json(&json::over_budget_json(b, run.required_cost))?,
            (Some((answer, _)), false) => out(&text::budget_text(answer, b))?,
            (None, false) => {}
        }
        return Ok(EXIT_NEGATIVE);
    };
    let no_design = |what: &str, path: &Path| {
        eprintln!(
            "note: no {what} written to {}: target kappa {} is unreachable, so there is no design",
            path.display(),
            outcome.target()
        )
    };
    if let Some(path) = &a.certificate {
        match &run.certificate {
            Some(file) => write_json_file(path, file)?,
            None => no_design("certificate", path),
        }
    }
    if let Some(path) = &a.export_design {
        match &run.design_yaml {
            Some(yaml) => std::fs::write(path, yaml).map_err(|e| {
                CliError::from(InputError::write(
                    &path.display().to_string(),
                    format!("cannot write the design: {e}"),
                ))
            })?,
            None => no_design("design", path),
        }
    }
    let u = run.witness_graph(&loaded);
    let windows_doc = run
        .steady
        .as_ref()
        .map(|st| json::windows_json(st, run.alignment));
    if o.json {
        let doc = match &run.budget {
            Some((b, c)) => {
                json::budget_plan_json(spec, u, b, *c, job.plan.solver(), run.validation.as_ref())
            }
            None => Some(json::plan_run_json(spec, u, outcome, &run, &job)),
        };
        if let Some(mut doc) = doc {
            doc.windows = windows_doc;
            print_json(&doc)?;
        }
    } else {
        out(&plan_words(spec, u, &run, &job))?;
    }
    run.self_check().map_err(CliError::from)?;
    Ok(match exit_code(outcome) {
        0 if !run.meets_ftti() => EXIT_NEGATIVE,
        code => code,
    })
}

/// The main job's answer in words.
fn plan_words(
    spec: &Spec,
    u: &persys_plan::unroll::UnrolledGraph,
    run: &PlanRun,
    job: &PlanJob,
) -> String {
    let mut s = String::new();
    let Some(outcome) = &run.outcome else {
        return s;
    };
    if let Some((b, c)) = &run.budget {
        s += &text::budget_text(b, *c);
    }
    if let Some(r) = &run.rate {
        s += &text::rate_choice_text(r);
    }
    if job.max_delay {
        s += &format!(
            "planned for delays within every FTTI, under the policy: {}\n",
            persys_plan::analysis::DEADLINE_POLICY
        );
    }
    s += &text::plan_text(spec, u, outcome, job.plan.solver());
    let whose = if outcome.design().is_some() {
        "the design's"
    } else {
        "the candidates'"
    };
    match &run.steady {
        Some(st) => s += &text::windows_text(st, whose, run.alignment),
        None if outcome.design().is_some()
            && run.alignment == Alignment::Start
            && spec.has_rated_modules() =>
        {
            s += "windows: this is the start-up window [0, W) alone; the design's kappa over every window a running monitor evaluates was not computed here (too many windows or too large): plan without --alignment start\n";
        }
        None => {}
    }
    if let (Some(v), Some(set)) = (&run.validation, &run.windows) {
        s += &format!(
            "validation across every one of the {} windows ({} syndromes per fault count in each, seeds {}..{}):\n",
            set.windows.len(),
            v.policy.trials,
            v.policy.seed,
            v.policy.seed.wrapping_add(set.windows.len() as u64 - 1)
        );
        s += &text::validation_text(v);
        s += &text::validation_windows_text(v);
    } else if let Some(v) = &run.validation {
        s += &text::validation_text(v);
    }
    if let Some(c) = &run.critical {
        s += "\nthe design, losing a test or an outcome:\n";
        s += &text::critical_text(c);
    }
    if let Some(d) = &run.delays {
        s += "\n";
        s += &persys_plan::report::delays::delays_text(&persys_plan::report::delays::delays_json(
            spec.name(),
            d,
        ));
    }
    s
}

fn pareto(loaded: &LoadedSpec, job: &ParetoJob, o: &PlanOptions) -> Result<u8, CliError> {
    let start = Instant::now();
    let bar = Bar::new(o.quiet || o.json);
    let rows = pareto_job(loaded, job, &|p| bar.report(p));
    bar.finish();
    let run = rows?;
    let rows = &run.rows;
    let spec = loaded.spec();
    let doc = json::pareto_json(
        spec,
        rows,
        run.rates.as_deref(),
        job.plan.solver(),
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
    let spec = loaded.spec();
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
    let u = witness_graph(&loaded, set.as_ref(), &ev.plan);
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
