//! The commands, each from validated arguments to printed output.

use std::time::Instant;

use super::{
    CheckArgs, CliError, Format, InputArgs, KappaArgs, MethodArg, PlanArgs, SolverArg, UnrollArgs,
    EXIT_NEGATIVE,
};
use crate::error::InputError;
use crate::graph::{read_edge_list, DiagGraph};
use crate::kappa::{kappa_with, KappaError, Method};
use crate::plan::{PlanError, PlanSettings, PlanStatus, Planner, SolverChoice};
use crate::report;
use crate::spec::{Spec, Window};
use crate::unroll::{unroll as unroll_spec, UnrolledGraph};

/// A loaded input: a spec with its unrolled graph, or a plain graph.
pub(crate) enum Loaded {
    Spec {
        spec: Box<Spec>,
        unrolled: Box<UnrolledGraph>,
    },
    Graph {
        graph: DiagGraph,
    },
}

impl Loaded {
    pub(crate) fn graph(&self) -> &DiagGraph {
        match self {
            Loaded::Spec { unrolled, .. } => unrolled.graph(),
            Loaded::Graph { graph } => graph,
        }
    }
}

/// The spec with the command line's window override applied.
pub(crate) fn load_spec(input: &InputArgs) -> Result<(Spec, String), CliError> {
    load_spec_window(input.spec.as_deref(), &input.window)
}

fn load_spec_window(
    path: Option<&std::path::Path>,
    window: &super::WindowArgs,
) -> Result<(Spec, String), CliError> {
    let Some(path) = path else {
        return Err(InputError::whole("command line", "no spec given")
            .with_hint("pass a spec file, e.g. specs/apollo-obstacles.yaml")
            .into());
    };
    let origin = path.display().to_string();
    let mut spec = Spec::from_path(path)?;
    if let Some(n) = window.steps {
        spec = spec.with_window(Window::Steps(n))?;
    }
    if let Some(w) = window.window_s {
        spec = spec.with_window(Window::Seconds(w))?;
    }
    Ok((spec, origin))
}

pub(crate) fn load(input: &InputArgs) -> Result<Loaded, CliError> {
    let limits = input.limits.limits();
    if let Some(path) = &input.graph {
        if input.window.steps.is_some() || input.window.window_s.is_some() {
            return Err(InputError::whole(
                "command line",
                "--steps and --window-s apply to specs, not to --graph edge lists",
            )
            .into());
        }
        let graph = read_edge_list(path, &limits)?;
        return Ok(Loaded::Graph { graph });
    }
    let (spec, origin) = load_spec(input)?;
    let unrolled = unroll_spec(&spec, &limits, &origin)?;
    Ok(Loaded::Spec {
        spec: Box::new(spec),
        unrolled: Box::new(unrolled),
    })
}

pub(crate) fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::Internal(format!("cannot serialise JSON: {e}")))?;
    println!("{text}");
    Ok(())
}

#[derive(serde::Serialize)]
struct GraphCheckJson {
    source: &'static str,
    nodes: usize,
    edges: usize,
    isolated_nodes: usize,
    min_in_degree: usize,
}

pub(crate) fn check(a: &CheckArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?;
    match &loaded {
        Loaded::Spec { spec, unrolled } => {
            let doc = report::check_json(spec, unrolled);
            if a.json {
                print_json(&doc)?;
            } else {
                print!("{}", check_text(&doc, spec));
            }
        }
        Loaded::Graph { graph } => {
            let n = graph.node_count();
            let isolated = (0..n as u32)
                .filter(|&v| {
                    let v = crate::graph::NodeId(v);
                    graph.in_degree(v) == 0 && graph.out_degree(v) == 0
                })
                .count();
            let min_in = (0..n as u32)
                .map(|v| graph.in_degree(crate::graph::NodeId(v)))
                .min()
                .unwrap_or(0);
            let doc = GraphCheckJson {
                source: "edge-list",
                nodes: n,
                edges: graph.edge_count(),
                isolated_nodes: isolated,
                min_in_degree: min_in,
            };
            if a.json {
                print_json(&doc)?;
            } else {
                println!(
                    "ok: edge list with {} nodes, {} edges ({} isolated, least in-degree {})",
                    doc.nodes, doc.edges, doc.isolated_nodes, doc.min_in_degree
                );
            }
        }
    }
    Ok(0)
}

fn check_text(doc: &report::CheckJson, spec: &Spec) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "ok: spec `{}`", doc.name);
    if let Some(d) = spec.description() {
        let _ = writeln!(s, "  {}", d.trim());
    }
    match doc.window_s {
        Some(w) => {
            let _ = writeln!(s, "window: {} = {} s", spec.window(), w);
        }
        None => {
            let _ = writeln!(s, "window: none (every module is static)");
        }
    }
    let _ = writeln!(s, "\nmodules ({}):", doc.modules.len());
    let w = doc
        .modules
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(4)
        .max(6);
    let _ = writeln!(
        s,
        "  {:<w$}  {:>9}  {:>8}  {:>10}",
        "module", "rate_hz", "phase_s", "executions"
    );
    for m in &doc.modules {
        let rate = m.rate_hz.map_or("static".to_string(), |r| format!("{r}"));
        let _ = writeln!(
            s,
            "  {:<w$}  {:>9}  {:>8}  {:>10}",
            m.name, rate, m.phase_s, m.executions
        );
    }
    let _ = writeln!(s, "\ncandidate tests ({}):", doc.tests.len());
    let w = doc
        .tests
        .iter()
        .map(|t| t.name.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let _ = writeln!(
        s,
        "  {:<w$}  {:<19}  {:<28}  {:>3}  {:>8}  {:>9}",
        "test", "kind", "modules", "lag", "cost", "instances"
    );
    for t in &doc.tests {
        let mods = t.modules_text();
        let req = if t.required { " (required)" } else { "" };
        let _ = writeln!(
            s,
            "  {:<w$}  {:<19}  {:<28}  {:>3}  {:>8}  {:>9}{req}",
            t.name,
            t.kind.as_deref().unwrap_or("-"),
            mods,
            t.lag,
            t.cost,
            t.instances
        );
    }
    let _ = writeln!(
        s,
        "\nunrolled graph: {} nodes, {} edges",
        doc.nodes, doc.edges
    );
    s
}

pub(crate) fn unroll(a: &UnrollArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?;
    let format = if a.json { Format::Json } else { a.format };
    match (&loaded, format) {
        (Loaded::Spec { spec, unrolled }, Format::Json) => {
            print_json(&report::unroll_json(spec, unrolled))?
        }
        (Loaded::Spec { spec, unrolled }, Format::Dot) => {
            print!("{}", report::dot::unrolled_dot(spec, unrolled))
        }
        (Loaded::Spec { spec, unrolled }, Format::Text) => {
            let g = unrolled.graph();
            println!(
                "{}: {} nodes, {} edges",
                spec.name(),
                g.node_count(),
                g.edge_count()
            );
            for (e, &(u, v)) in g.edges().iter().enumerate() {
                let tests: Vec<&str> = unrolled
                    .edge_tests(e)
                    .iter()
                    .map(|&t| spec.test(t).name())
                    .collect();
                println!(
                    "{} {}  # {}",
                    g.name(crate::graph::NodeId(u)),
                    g.name(crate::graph::NodeId(v)),
                    tests.join(", ")
                );
            }
        }
        (Loaded::Graph { graph }, Format::Dot) => print!("{}", report::dot::graph_dot(graph)),
        (Loaded::Graph { graph }, _) => {
            return Err(CliError::from(
                InputError::whole(
                    "command line",
                    format!(
                        "unroll needs a spec; the edge list is already a graph ({} nodes)",
                        graph.node_count()
                    ),
                )
                .with_hint("use `--format dot` to draw an edge list"),
            ))
        }
    }
    Ok(0)
}

fn kappa_error(e: KappaError) -> CliError {
    match e {
        KappaError::Empty => CliError::from(InputError::whole("input", e.to_string())),
        KappaError::Hakimi(h) => CliError::from(
            InputError::whole("--method hakimi", h.to_string())
                .with_hint("the reference is exponential; --method flow is exact and polynomial"),
        ),
    }
}

fn method(m: MethodArg) -> Method {
    match m {
        MethodArg::Flow => Method::Flow,
        MethodArg::Hakimi => Method::Hakimi,
        MethodArg::Bounds => Method::Bounds,
    }
}

/// Parses `A..B`, `A..=B` or `N` (meaning 1..N), inclusive.
pub(crate) fn parse_range(s: &str, flag: &str) -> Result<(u64, u64), CliError> {
    let bad = || {
        CliError::from(
            InputError::whole(flag, format!("`{s}` is not a range"))
                .with_hint("write A..B with whole numbers 1 <= A <= B, e.g. 1..5"),
        )
    };
    let (a, b) = match s.split_once("..") {
        Some((a, b)) => {
            let b = b.strip_prefix('=').unwrap_or(b);
            (
                a.trim().parse::<u64>().map_err(|_| bad())?,
                b.trim().parse::<u64>().map_err(|_| bad())?,
            )
        }
        None => (1, s.trim().parse::<u64>().map_err(|_| bad())?),
    };
    if a == 0 || a > b {
        return Err(bad());
    }
    Ok((a, b))
}

#[derive(serde::Serialize)]
struct SweepRow {
    steps: u64,
    window_s: Option<f64>,
    nodes: usize,
    edges: usize,
    kappa: Option<usize>,
    lower_bound: usize,
    upper_bound: usize,
}

#[derive(serde::Serialize)]
struct SweepJson {
    name: String,
    method: &'static str,
    sweep: Vec<SweepRow>,
    timing: SweepTiming,
}

#[derive(serde::Serialize)]
struct SweepTiming {
    total_s: f64,
}

/// Most window lengths a sweep evaluates.
const MAX_SWEEP: u64 = 10_000;

pub(crate) fn kappa(a: &KappaArgs) -> Result<u8, CliError> {
    let method = method(a.method);
    if let Some(range) = &a.sweep_steps {
        let (lo, hi) = parse_range(range, "--sweep-steps")?;
        if hi - lo + 1 > MAX_SWEEP {
            return Err(InputError::limit(
                "--sweep-steps",
                "window lengths",
                (hi - lo + 1) as u128,
                MAX_SWEEP as u128,
                "sweep in several smaller ranges",
            )
            .into());
        }
        let (spec, origin) = load_spec(&a.input)?;
        let limits = a.input.limits.limits();
        // The largest window must fit the limits, and the whole sweep may
        // visit at most ten times the node limit, so a long range fails
        // fast instead of running for hours.
        let largest = unroll_spec(&spec.with_window(Window::Steps(hi))?, &limits, &origin)?;
        let budget = 10 * limits.max_nodes as u128;
        let estimate = largest.graph().node_count() as u128 * (hi - lo + 1) as u128 / 2;
        if estimate > budget {
            return Err(InputError::limit(
                "--sweep-steps",
                "nodes over the whole sweep",
                estimate,
                budget,
                "--max-nodes",
            )
            .with_hint(
                "sweep a shorter range, or raise --max-nodes (the sweep may visit ten times that)",
            )
            .into());
        }
        drop(largest);
        let start = Instant::now();
        let mut rows = Vec::new();
        for steps in lo..=hi {
            let s = spec.with_window(Window::Steps(steps))?;
            let u = unroll_spec(&s, &limits, &origin)?;
            let r = kappa_with(u.graph(), method).map_err(kappa_error)?;
            rows.push(SweepRow {
                steps,
                window_s: u.window_s().map(report::round9),
                nodes: u.graph().node_count(),
                edges: u.graph().edge_count(),
                kappa: r.kappa,
                lower_bound: r.lower_bound,
                upper_bound: r.upper_bound,
            });
        }
        let doc = SweepJson {
            name: spec.name().to_string(),
            method: method.as_str(),
            sweep: rows,
            timing: SweepTiming {
                total_s: start.elapsed().as_secs_f64(),
            },
        };
        if a.json {
            print_json(&doc)?;
        } else {
            println!(
                "kappa of `{}` against window length (method {})",
                doc.name, doc.method
            );
            println!(
                "{:>6}  {:>10}  {:>8}  {:>9}  {:>6}  {:>9}",
                "steps", "window_s", "nodes", "edges", "kappa", "bounds"
            );
            for r in &doc.sweep {
                println!(
                    "{:>6}  {:>10}  {:>8}  {:>9}  {:>6}  {:>9}",
                    r.steps,
                    r.window_s.map_or("-".into(), |w| w.to_string()),
                    r.nodes,
                    r.edges,
                    r.kappa.map_or("?".into(), |k| k.to_string()),
                    format!("[{}, {}]", r.lower_bound, r.upper_bound)
                );
            }
        }
        return Ok(0);
    }
    let t0 = Instant::now();
    let loaded = load(&a.input)?;
    let load_s = t0.elapsed().as_secs_f64();
    let g = loaded.graph();
    let t1 = Instant::now();
    let r = kappa_with(g, method).map_err(kappa_error)?;
    let kappa_s = t1.elapsed().as_secs_f64();
    if a.json {
        print_json(&report::kappa_json(
            g,
            &r,
            a.show_syndrome,
            report::KappaTiming { load_s, kappa_s },
        ))?;
    } else {
        print!("{}", report::kappa_text(g, &r, a.show_syndrome));
    }
    Ok(0)
}

fn plan_error(e: PlanError) -> CliError {
    match e {
        PlanError::Input(i) => CliError::Input(i),
        PlanError::Solver { .. } => CliError::Internal(e.to_string()),
    }
}

/// The main job: `persys-plan SPEC --target-kappa K` (or `--pareto`,
/// `--budget C`).
pub(crate) fn plan(a: &PlanArgs) -> Result<u8, CliError> {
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
    if let Some(dir) = &a.report {
        if a.pareto || a.budget.is_some() {
            return Err(
                InputError::whole("--report", "the report is written for one target")
                    .with_hint("use --report with --target-kappa K (it includes the Pareto curve)")
                    .into(),
            );
        }
        return report(a, dir);
    }
    let (spec, origin) = load_spec_window(a.spec.as_deref(), &a.window)?;
    let unrolled = unroll_spec(&spec, &a.limits.limits(), &origin)?;
    let settings = plan_settings(a, &spec)?;
    let solver = settings.solver_name();
    let mut planner = Planner::new(&spec, &unrolled, &settings).map_err(plan_error)?;
    if a.pareto {
        use std::io::IsTerminal;
        let start = Instant::now();
        let (kmax, _) = planner.max_kappa();
        let bar = if a.quiet || !std::io::stderr().is_terminal() {
            indicatif::ProgressBar::hidden()
        } else {
            let b = indicatif::ProgressBar::new(kmax as u64 + 1);
            if let Ok(style) =
                indicatif::ProgressStyle::with_template("Pareto sweep [{bar:30}] kappa {pos}/{len}")
            {
                b.set_style(style);
            }
            b
        };
        let mut rows = Vec::with_capacity(kmax + 1);
        for k in 0..=kmax {
            rows.push(planner.plan(k).map_err(plan_error)?);
            bar.inc(1);
        }
        bar.finish_and_clear();
        let doc =
            report::plan::pareto_json(&spec, &rows, kmax, solver, start.elapsed().as_secs_f64());
        if a.json {
            print_json(&doc)?;
        } else {
            print!("{}", report::plan::pareto_text(&doc));
        }
        if rows.iter().any(|r| r.solver_error.is_some()) {
            return Ok(super::EXIT_INTERNAL);
        }
        let all_optimal = rows.iter().all(|r| r.status == PlanStatus::Optimal);
        return Ok(if all_optimal { 0 } else { EXIT_NEGATIVE });
    }
    let outcome = if let Some(b) = a.budget {
        match planner.best_within_budget(b).map_err(plan_error)? {
            Some(o) => o,
            None => {
                let msg = format!(
                    "even the required tests alone cost more than the budget {}",
                    report::plan::fmt_num(b)
                );
                if a.json {
                    print_json(
                        &serde_json::json!({"status": "over_budget", "budget": b, "message": msg}),
                    )?;
                } else {
                    println!("status: OVER BUDGET: {msg}");
                }
                return Ok(EXIT_NEGATIVE);
            }
        }
    } else {
        planner
            .plan(a.target_kappa.unwrap_or(0))
            .map_err(plan_error)?
    };
    let mut validation_text = None;
    let mut validation_json = None;
    if !a.no_validate && outcome.status != PlanStatus::Unreachable {
        let mut sel = vec![false; spec.tests().len()];
        for t in &outcome.selected {
            sel[t.index()] = true;
        }
        let design = unrolled.design_graph(&sel);
        let (doc, text) =
            super::runtime::validate_design(&design, a.validate_trials, a.seed, a.quiet || a.json)?;
        validation_json = serde_json::to_value(&doc).ok();
        validation_text = Some(text);
    }
    if a.json {
        let mut doc = report::plan::plan_json(&spec, &unrolled, &outcome, solver);
        doc.validation = validation_json;
        print_json(&doc)?;
    } else {
        if let Some(b) = a.budget {
            println!(
                "largest kappa within budget {}: {}",
                report::plan::fmt_num(b),
                outcome.target
            );
        }
        print!(
            "{}",
            report::plan::plan_text(&spec, &unrolled, &outcome, solver)
        );
        if let Some(t) = validation_text {
            print!("{t}");
        }
    }
    Ok(plan_exit_code(&outcome))
}

/// 0 optimal, 1 unreachable or time limit, 3 when a solver failed (the
/// result, if any, has been printed).
fn plan_exit_code(o: &crate::plan::PlanOutcome) -> u8 {
    if o.solver_error.is_some() {
        return super::EXIT_INTERNAL;
    }
    match o.status {
        PlanStatus::Optimal => 0,
        _ => EXIT_NEGATIVE,
    }
}

fn plan_settings(a: &PlanArgs, spec: &Spec) -> Result<PlanSettings, CliError> {
    let resolve = |names: &[String], flag: &str| -> Result<Vec<crate::spec::TestId>, CliError> {
        names
            .iter()
            .map(|n| spec.resolve_test(n, flag).map_err(CliError::from))
            .collect()
    };
    let mut s = PlanSettings::new()
        .with_solver(match a.solver {
            SolverArg::Highs => SolverChoice::Highs,
            SolverArg::Cbc => SolverChoice::Cbc,
        })
        .with_time_limit(a.time_limit)
        .with_exclude(resolve(&a.exclude, "--exclude")?)
        .with_require(resolve(&a.require, "--require")?)
        .with_verbose(a.verbose && !a.json);
    if let Some(f) = a.inject_fault {
        s = s.with_injected_fault(match f {
            super::FaultArg::Milp => crate::plan::settings::InjectedFault::Milp,
            super::FaultArg::Lp => crate::plan::settings::InjectedFault::Lp,
        });
    }
    Ok(s)
}

/// `persys-plan report SPEC --target-kappa K --out DIR` (and `--report DIR`).
pub(crate) fn report(a: &PlanArgs, dir: &std::path::Path) -> Result<u8, CliError> {
    use crate::report::evidence::{build_report, write_report, ReportError, ReportInput};
    use std::io::IsTerminal;
    let Some(target) = a.target_kappa else {
        return Err(
            InputError::whole("command line", "the report needs --target-kappa K")
                .with_hint(
                    "e.g. persys-plan report specs/av-stack.yaml --target-kappa 2 --out report",
                )
                .into(),
        );
    };
    let (spec, origin) = load_spec_window(a.spec.as_deref(), &a.window)?;
    let spec_bytes = a
        .spec
        .as_deref()
        .map(std::fs::read)
        .transpose()
        .map_err(|e| CliError::from(InputError::io(&origin, e.to_string())))?
        .unwrap_or_default();
    let settings = plan_settings(a, &spec)?;
    let input = ReportInput {
        spec: &spec,
        spec_bytes: &spec_bytes,
        spec_path: &origin,
        target,
        settings: &settings,
        limits: a.limits.limits(),
        command_line: std::env::args().collect(),
        seed: a.seed,
        trials: a.validate_trials,
    };
    let bar = if a.quiet || a.json || !std::io::stderr().is_terminal() {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new_spinner();
        b.enable_steady_tick(std::time::Duration::from_millis(120));
        b
    };
    let built = build_report(&input, &|step| bar.set_message(format!("report: {step}")));
    let result = built.and_then(|ev| write_report(&ev, dir).map(|files| (ev, files)));
    bar.finish_and_clear();
    let (ev, files) = result.map_err(|e| match e {
        ReportError::Input(i) => CliError::Input(i),
        ReportError::Plan(p) => plan_error(p),
        other => CliError::Internal(other.to_string()),
    })?;
    let unrolled = unroll_spec(&spec, &a.limits.limits(), &origin)?;
    if a.json {
        let mut doc =
            report::plan::plan_json(&spec, &unrolled, &ev.outcome, settings.solver_name());
        doc.validation = ev
            .json
            .validation
            .as_ref()
            .and_then(|v| serde_json::to_value(v).ok());
        print_json(&doc)?;
    } else {
        print!(
            "{}",
            report::plan::plan_text(&spec, &unrolled, &ev.outcome, settings.solver_name())
        );
        println!("\nevidence report written to {}:", dir.display());
        for f in &files {
            println!("  {}", f.display());
        }
    }
    if let Some(v) = &ev.json.validation {
        if !v.passed {
            return Err(CliError::Internal(format!(
                "BUG: the design misidentified syndromes with at most kappa faults (seed {}); see {}",
                a.seed,
                dir.join("report.md").display()
            )));
        }
    }
    Ok(plan_exit_code(&ev.outcome))
}
