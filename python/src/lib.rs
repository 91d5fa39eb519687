//! The native half of the `persys_plan` Python package.
//!
//! Every function here is a thin call into the library's analysis layer
//! (`persys_plan::analysis`) followed by the same JSON builder the command
//! line uses (`persys_plan::report::json`), so a Python result and the
//! CLI's `--json` document for the same inputs are the same document. The
//! Python half (`persys_plan/*.py`) turns those documents into dataclasses
//! and enums; it implements no step of the pipeline itself. The runtime
//! identifier (`identifier`) is the exception to documents: a monitor
//! calls it per syndrome, so its result is a native object read field by
//! field, with the document built only when asked for.
//!
//! The GIL is released around every engine call, so a monitor thread that
//! identifies syndromes does not block the rest of the interpreter.

// One function reads outcome lists through the C API
// (`identifier::shared_outcomes`, with its safety argument); every other
// line is safe code.
#![deny(unsafe_code)]

mod identifier;

use std::path::Path;

use persys_plan::analysis::{
    answer_windows, build_evidence, check_job, kappa_job, loaded_window_at, pareto_job, plan_job,
    risk_job, simulate_graph, verify_certificate, witness_graph, AnalysisError, EvidenceSettings,
    KappaJob, Loaded, LoadedSpec, ParetoJob, PlanGoal, PlanJob, RiskJob, SimulateJob,
    ValidationSettings, DEFAULT_MAX_FAULT_SETS,
};
use persys_plan::choice::Choice;
use persys_plan::error::{InputError, InputErrorKind};
use persys_plan::graph::DiagGraph;
use persys_plan::identify::IdentifySettings;
use persys_plan::kappa::Method;
use persys_plan::limits::Limits;
use persys_plan::plan::{PlanError, PlanSettings, SolverChoice};
use persys_plan::report::evidence::Provenance;
use persys_plan::report::write::{
    check_report_dir, python_checker, write_evidence_report, ReportError,
};
use persys_plan::report::{dot, json};
use persys_plan::simulate::Adversary;
use persys_plan::spec::{FaultKind, FaultModel, Window};
use persys_plan::unroll::windows::{Alignment, WindowSettings};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The Python exception for an error of the library, built from the
/// classes in `persys_plan.errors` so that they carry the input's origin,
/// line, column and hint as attributes.
fn py_error(py: Python<'_>, class: &str, message: String, input: Option<&InputError>) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let module = py.import("persys_plan.errors")?;
        let kwargs = PyDict::new(py);
        if let Some(e) = input {
            kwargs.set_item("origin", &e.origin)?;
            kwargs.set_item("line", e.line)?;
            kwargs.set_item("column", e.column)?;
            kwargs.set_item("hint", e.hint.as_deref())?;
            kwargs.set_item("detail", &e.message)?;
            kwargs.set_item(
                "kind",
                match e.kind {
                    InputErrorKind::Io => "io",
                    InputErrorKind::Syntax => "syntax",
                    InputErrorKind::Invalid => "invalid",
                    InputErrorKind::Limit { .. } => "limit",
                },
            )?;
        }
        let value = module.getattr(class)?.call((message,), Some(&kwargs))?;
        Ok(PyErr::from_value(value))
    };
    build().unwrap_or_else(|e| e)
}

fn input_error(py: Python<'_>, e: &InputError) -> PyErr {
    let class = match e.kind {
        InputErrorKind::Limit { .. } => "LimitError",
        _ => "InputError",
    };
    py_error(py, class, e.to_string(), Some(e))
}

fn analysis_error(py: Python<'_>, e: AnalysisError) -> PyErr {
    match e {
        AnalysisError::Input(i) | AnalysisError::Plan(PlanError::Input(i)) => input_error(py, &i),
        AnalysisError::Plan(PlanError::Solver(s)) => {
            py_error(py, "SolverError", s.to_string(), None)
        }
        AnalysisError::Identify(i) => {
            let e = InputError::whole("syndrome", i.to_string())
                .with_hint("give one outcome per test instance of this graph, in its edge order");
            input_error(py, &e)
        }
        AnalysisError::Internal(m) => py_error(py, "InternalError", m, None),
    }
}

fn to_json<T: serde::Serialize>(py: Python<'_>, value: &T) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| {
        py_error(
            py,
            "InternalError",
            format!("cannot serialise JSON: {e}"),
            None,
        )
    })
}

fn bad_argument(py: Python<'_>, name: &str, message: String, hint: &str) -> PyErr {
    input_error(
        py,
        &InputError::whole(name, message).with_hint(hint.to_string()),
    )
}

/// A loaded input (spec or edge list) with its unrolled graph, built once.
#[pyclass(frozen, module = "persys_plan._native")]
struct Input {
    held: Held,
}

/// What an [`Input`] holds, resolved once at loading.
enum Held {
    Spec(LoadedSpec),
    Graph(Loaded),
}

impl Input {
    /// The input as either kind.
    fn loaded(&self) -> &Loaded {
        match &self.held {
            Held::Spec(s) => s,
            Held::Graph(l) => l,
        }
    }
    /// The spec a spec-only `job` needs; an edge list is the caller's error.
    fn spec(&self, py: Python<'_>, job: &str) -> PyResult<&LoadedSpec> {
        match &self.held {
            Held::Spec(s) => Ok(s),
            Held::Graph(l) => Err(bad_argument(
                py,
                l.source().origin(),
                format!("{job} needs a spec, not an edge list"),
                "an edge list has no modules or candidate tests",
            )),
        }
    }
}

/// The size limits given, the defaults for the others; a limit past
/// [`Limits::MAX_LIMIT`] is refused, naming the argument.
fn limits(py: Python<'_>, max_nodes: Option<usize>, max_edges: Option<usize>) -> PyResult<Limits> {
    let d = Limits::default();
    let checked = |name: &str, v: Option<usize>, default: usize| match v {
        Some(v) if v > Limits::MAX_LIMIT => Err(bad_argument(
            py,
            name,
            format!(
                "{name} = {v} is more than the largest graph the tool indexes ({})",
                Limits::MAX_LIMIT
            ),
            "give at most 2147483647",
        )),
        v => Ok(v.unwrap_or(default)),
    };
    Ok(Limits {
        max_nodes: checked("max_nodes", max_nodes, d.max_nodes)?,
        max_edges: checked("max_edges", max_edges, d.max_edges)?,
    })
}

/// A setting chosen by name, with the library's message for a name that
/// is not one of its choices.
fn chosen<T: Choice>(py: Python<'_>, name: &str) -> PyResult<T> {
    T::parse(name).map_err(|e| {
        let hint = T::ALL
            .iter()
            .map(|c| format!("\"{}\": {}", c.spelling(), c.help()))
            .collect::<Vec<_>>()
            .join("; ");
        bad_argument(py, e.setting, e.to_string(), &hint)
    })
}

fn fault_kind(py: Python<'_>, model: Option<&str>) -> PyResult<Option<FaultKind>> {
    let Some(name) = model else {
        return Ok(None);
    };
    Ok(Some(match chosen::<FaultModel>(py, name)? {
        FaultModel::Execution => FaultKind::Intermittent,
        // `mixed` is not a choice: an override sets every module.
        FaultModel::Module | FaultModel::Mixed => FaultKind::Persistent,
    }))
}

/// Reads, validates and unrolls a spec.
#[pyfunction]
#[pyo3(signature = (data, origin, steps=None, window_s=None, fault_model=None, max_nodes=None, max_edges=None))]
#[allow(clippy::too_many_arguments)]
fn load_spec(
    py: Python<'_>,
    data: Vec<u8>,
    origin: &str,
    steps: Option<u64>,
    window_s: Option<f64>,
    fault_model: Option<&str>,
    max_nodes: Option<usize>,
    max_edges: Option<usize>,
) -> PyResult<Input> {
    let window = match (steps, window_s) {
        (Some(_), Some(_)) => {
            return Err(bad_argument(
                py,
                "window",
                "give `steps` or `window_s`, not both".into(),
                "steps counts periods of the slowest module; window_s is in seconds",
            ))
        }
        (Some(n), None) => Some(Window::Steps(n)),
        (None, Some(s)) => Some(Window::Seconds(s)),
        (None, None) => None,
    };
    let fault = fault_kind(py, fault_model)?;
    let lim = limits(py, max_nodes, max_edges)?;
    let loaded = py
        .detach(|| {
            let l = Loaded::spec_bytes(data, origin, window, lim)?;
            match fault {
                Some(f) => l.with_fault(f),
                None => Ok(l),
            }
        })
        .map_err(|e| input_error(py, &e))?;
    Ok(Input {
        held: Held::Spec(loaded),
    })
}

/// Parses an edge list (`TESTER TESTED` per line).
#[pyfunction]
#[pyo3(signature = (data, origin, max_nodes=None, max_edges=None))]
fn load_edge_list(
    py: Python<'_>,
    data: Vec<u8>,
    origin: &str,
    max_nodes: Option<usize>,
    max_edges: Option<usize>,
) -> PyResult<Input> {
    let lim = limits(py, max_nodes, max_edges)?;
    let loaded = py
        .detach(|| Loaded::edge_list_bytes(data, origin, lim))
        .map_err(|e| input_error(py, &e))?;
    Ok(Input {
        held: Held::Graph(loaded),
    })
}

#[pymethods]
impl Input {
    /// `True` for a spec, `False` for an edge list.
    fn is_spec(&self) -> bool {
        matches!(self.held, Held::Spec(_))
    }
    /// Where the input came from.
    fn origin(&self) -> &str {
        self.loaded().source().origin()
    }
    /// SHA-256 of the input's bytes.
    fn sha256(&self) -> &str {
        self.loaded().source().sha256()
    }
    /// `execution`, `module` or `mixed`.
    fn fault_model(&self) -> &'static str {
        self.loaded().fault_model().as_str()
    }
    /// Node names, in the engines' order.
    fn node_names(&self) -> Vec<String> {
        self.loaded().graph().names().to_vec()
    }
    /// Edges as `(tester, tested)` node indices, in the engines' order
    /// (the order syndromes are aligned with).
    fn edges(&self) -> Vec<(u32, u32)> {
        self.loaded().graph().edges().to_vec()
    }
    /// For each edge, the names of the candidate tests it instantiates
    /// (empty lists for an edge list).
    fn edge_tests(&self) -> Vec<Vec<String>> {
        match self.loaded().spec_and_graph() {
            Some((spec, u)) => (0..u.graph().edge_count())
                .map(|e| {
                    u.edge_tests(e)
                        .iter()
                        .map(|&t| spec.test(t).name().to_string())
                        .collect()
                })
                .collect(),
            None => vec![Vec::new(); self.loaded().graph().edge_count()],
        }
    }
    /// The spec's candidate tests, by name, in spec order.
    fn test_names(&self) -> Vec<String> {
        self.loaded().spec().map_or_else(Vec::new, |s| {
            s.tests().iter().map(|t| t.name().to_string()).collect()
        })
    }
    /// The spec's name (the origin for an edge list).
    fn name(&self) -> String {
        self.loaded()
            .spec()
            .map_or_else(|| self.origin().to_string(), |s| s.name().to_string())
    }
    /// The `check --json` document.
    fn check_json(&self, py: Python<'_>) -> PyResult<String> {
        match &self.held {
            Held::Spec(loaded) => {
                let run = py
                    .detach(|| check_job(loaded))
                    .map_err(|e| analysis_error(py, e))?;
                let (spec, u) = loaded.spec_and_graph();
                to_json(py, &json::check_run_json(spec, u, loaded.warnings(), &run))
            }
            Held::Graph(l) => to_json(py, &json::graph_check_json(l.graph())),
        }
    }
    /// The `unroll --json` document (specs only).
    fn unroll_json(&self, py: Python<'_>) -> PyResult<String> {
        match self.loaded().spec_and_graph() {
            Some((spec, u)) => to_json(py, &json::unroll_json(spec, u)),
            None => Err(bad_argument(
                py,
                self.origin(),
                "an edge list is already a graph; there is nothing to unroll".into(),
                "use Graph.nodes and Graph.edges",
            )),
        }
    }
    /// The graph in Graphviz DOT (modules as clusters for a spec); with
    /// `modules`, the module view (one node per module, one arc per test).
    #[pyo3(signature = (modules=false))]
    fn dot(&self, py: Python<'_>, modules: bool) -> PyResult<String> {
        match (self.loaded().spec_and_graph(), modules) {
            (Some((spec, _)), true) => Ok(dot::module_dot(spec, None)),
            (Some((spec, u)), false) => Ok(dot::unrolled_dot(spec, u)),
            (None, true) => Err(bad_argument(
                py,
                "modules",
                "an edge list has no modules to draw".into(),
                "the module view needs a spec",
            )),
            (None, false) => Ok(dot::graph_dot(self.loaded().graph())),
        }
    }
    /// The spec's warnings (valid but suspicious), as rendered text.
    fn warnings(&self) -> Vec<String> {
        self.loaded()
            .warnings()
            .iter()
            .map(|w| w.to_string())
            .collect()
    }
}

/// The windows an answer covers, from the Python spelling.
fn window_settings(
    py: Python<'_>,
    alignment: Option<&str>,
    max_windows: Option<usize>,
) -> PyResult<WindowSettings> {
    let alignment = alignment.map(|a| chosen::<Alignment>(py, a)).transpose()?;
    Ok(WindowSettings {
        alignment,
        max_windows: max_windows.unwrap_or(WindowSettings::DEFAULT_MAX_WINDOWS),
    })
}

#[pyfunction]
#[pyo3(signature = (input, show_syndrome=false, local=false, critical=false, method="flow", alignment=None, max_windows=None, certificate=false))]
#[allow(clippy::too_many_arguments)]
fn kappa_json(
    py: Python<'_>,
    input: &Input,
    show_syndrome: bool,
    local: bool,
    critical: bool,
    method: &str,
    alignment: Option<&str>,
    max_windows: Option<usize>,
    certificate: bool,
) -> PyResult<(String, Option<String>)> {
    let method = chosen::<Method>(py, method)?;
    let job = KappaJob {
        method,
        windows: window_settings(py, alignment, max_windows)?,
        local,
        critical,
        certificate,
    };
    let loaded = input.loaded();
    let run = py
        .detach(|| kappa_job(loaded, &job))
        .map_err(|e| analysis_error(py, e))?;
    let mut doc = json::kappa_json(
        &run.graph,
        &run.answer,
        show_syndrome,
        loaded.fault_model(),
        json::KappaTiming {
            load_s: 0.0,
            kappa_s: run.kappa_s,
        },
    );
    doc.local = run.local.as_ref().map(|(lg, l)| json::local_json(lg, l));
    if let Some(c) = &run.critical {
        json::add_criticality(&mut doc, c);
    }
    doc.windows = run
        .steady
        .as_ref()
        .map(|st| json::windows_json(st, run.alignment));
    let cert = run
        .certificate
        .as_ref()
        .map(|c| to_json(py, c))
        .transpose()?;
    Ok((to_json(py, &doc)?, cert))
}

/// The `verify --json` document for certificate bytes, optionally against
/// an input.
#[pyfunction]
#[pyo3(signature = (data, origin, against=None))]
fn verify_json(
    py: Python<'_>,
    data: Vec<u8>,
    origin: &str,
    against: Option<&Input>,
) -> PyResult<String> {
    let loaded = against.map(Input::loaded);
    let verdict = py
        .detach(|| verify_certificate(&data, origin, loaded))
        .map_err(|e| input_error(py, &e))?;
    to_json(
        py,
        &json::verify_json(origin, loaded.map(|l| l.source().origin()), &verdict),
    )
}

/// Planner options, as the Python keyword arguments give them.
#[derive(Clone, Debug)]
struct PlanOptions {
    exclude: Vec<String>,
    require: Vec<String>,
    solver: String,
    time_limit: Option<f64>,
    robust: bool,
    validate: bool,
    trials: usize,
    seed: u64,
    /// With a report: write into a non-empty folder without an earlier
    /// report.
    force: bool,
    /// Which windows the plan must hold in: `every`, `monitor`, `start`,
    /// or `None` (the spec's default).
    alignment: Option<String>,
    /// Most windows with `every`.
    max_windows: Option<usize>,
    /// Plan for the smallest kappa meeting this rate per hour.
    target_rate: Option<f64>,
    /// Plan for delays within every FTTI.
    max_delay: bool,
    /// Count ties up to this many designs (`None`: the library's default).
    tie_limit: Option<u64>,
    /// Branch-and-bound nodes per tie query (`None`: the default).
    tie_nodes: Option<u64>,
}

impl PlanOptions {
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let get = |k: &str| d.get_item(k);
        Ok(PlanOptions {
            exclude: get("exclude")?.map_or(Ok(Vec::new()), |v| v.extract())?,
            require: get("require")?.map_or(Ok(Vec::new()), |v| v.extract())?,
            solver: get("solver")?.map_or(Ok("highs".to_string()), |v| v.extract())?,
            time_limit: get("time_limit")?.map_or(Ok(None), |v| v.extract())?,
            robust: get("robust")?.map_or(Ok(false), |v| v.extract())?,
            validate: get("validate")?.map_or(Ok(true), |v| v.extract())?,
            trials: get("trials")?
                .map_or(Ok(ValidationSettings::default().trials), |v| v.extract())?,
            seed: get("seed")?.map_or(Ok(ValidationSettings::default().seed), |v| v.extract())?,
            force: get("force")?.map_or(Ok(false), |v| v.extract())?,
            alignment: get("alignment")?.map_or(Ok(None), |v| v.extract())?,
            max_windows: get("max_windows")?.map_or(Ok(None), |v| v.extract())?,
            target_rate: get("target_rate")?.map_or(Ok(None), |v| v.extract())?,
            max_delay: get("max_delay")?.map_or(Ok(false), |v| v.extract())?,
            tie_limit: get("tie_limit")?.map_or(Ok(None), |v| v.extract())?,
            tie_nodes: get("tie_nodes")?.map_or(Ok(None), |v| v.extract())?,
        })
    }
}

fn plan_settings(py: Python<'_>, loaded: &LoadedSpec, o: &PlanOptions) -> PyResult<PlanSettings> {
    let spec = loaded.spec();
    let resolve = |names: &[String], flag: &str| -> PyResult<Vec<_>> {
        names
            .iter()
            .map(|n| spec.resolve_test(n, flag).map_err(|e| input_error(py, &e)))
            .collect()
    };
    let solver = chosen::<SolverChoice>(py, &o.solver)?;
    let time_limit = o.time_limit.unwrap_or(PlanSettings::DEFAULT_TIME_LIMIT_S);
    if !(time_limit.is_finite() && time_limit > 0.0) {
        return Err(bad_argument(
            py,
            "time_limit",
            format!("{time_limit} is not a positive number of seconds"),
            "give the MILP's time limit in seconds, e.g. time_limit=60",
        ));
    }
    let mut settings = PlanSettings::new()
        .with_solver(solver)
        .with_time_limit(time_limit)
        .with_exclude(resolve(&o.exclude, "exclude")?)
        .with_require(resolve(&o.require, "require")?);
    let at_least_one = |value: Option<u64>, name: &str, hint: &str| match value {
        Some(0) => Err(bad_argument(
            py,
            name,
            "0 is not at least 1".to_string(),
            hint,
        )),
        v => Ok(v),
    };
    if let Some(n) = at_least_one(
        o.tie_limit,
        "tie_limit",
        "the count includes the design itself: give at least 1",
    )? {
        // A count beyond the address space is more than any spec has
        // tests to combine: the largest count stands for it.
        settings = settings.with_tie_limit(usize::try_from(n).unwrap_or(usize::MAX));
    }
    if let Some(n) = o.tie_nodes {
        settings = settings.with_tie_nodes(n);
    }
    Ok(settings)
}

fn policy(o: &PlanOptions) -> ValidationSettings {
    ValidationSettings {
        trials: o.trials,
        seed: o.seed,
        ..ValidationSettings::default()
    }
}

/// The main job: the `--target-kappa K --json` document, and, on request,
/// the design's certificate file and the design exported as a spec.
/// Returns `(plan_json, certificate_json | None, design_yaml | None)`.
#[pyfunction]
fn plan_json(
    py: Python<'_>,
    input: &Input,
    target: usize,
    options: &Bound<'_, PyDict>,
    certificate: bool,
    export: bool,
    critical: bool,
) -> PyResult<(String, Option<String>, Option<String>)> {
    let options = PlanOptions::from_dict(options)?;
    let loaded = input.spec(py, "planning")?;
    let job = PlanJob {
        robust: options.robust,
        windows: window_settings(py, options.alignment.as_deref(), options.max_windows)?,
        validation: options.validate.then(|| policy(&options)),
        certificate,
        export_design: export,
        critical,
        max_delay: options.max_delay,
        ..PlanJob::new(
            match options.target_rate {
                Some(r) => PlanGoal::Rate(r),
                None => PlanGoal::Target(target),
            },
            plan_settings(py, loaded, &options)?,
        )
    };
    let run = py
        .detach(|| plan_job(loaded, &job, &|_| {}))
        .map_err(|e| analysis_error(py, e))?;
    run.self_check().map_err(|e| analysis_error(py, e))?;
    let doc = match &run.outcome {
        Some(outcome) => json::plan_run_json(
            loaded.spec(),
            run.witness_graph(loaded),
            outcome,
            &run,
            &job,
        ),
        // Only a budget goal leaves no outcome; this job plans for a target.
        None => {
            return Err(py_error(
                py,
                "InternalError",
                "a target plan has an outcome".into(),
                None,
            ))
        }
    };
    let cert = run
        .certificate
        .as_ref()
        .map(|c| to_json(py, c))
        .transpose()?;
    Ok((to_json(py, &doc)?, cert, run.design_yaml.clone()))
}

/// The `--pareto --json` document.
#[pyfunction]
fn pareto_json(py: Python<'_>, input: &Input, options: &Bound<'_, PyDict>) -> PyResult<String> {
    let options = PlanOptions::from_dict(options)?;
    let loaded = input.spec(py, "planning")?;
    let job = ParetoJob {
        robust: options.robust,
        plan: plan_settings(py, loaded, &options)?,
        windows: window_settings(py, options.alignment.as_deref(), options.max_windows)?,
    };
    let start = std::time::Instant::now();
    let run = py
        .detach(|| pareto_job(loaded, &job, &|_| {}))
        .map_err(|e| analysis_error(py, e))?;
    let spec = loaded.spec();
    to_json(
        py,
        &json::pareto_json(
            spec,
            &run.rows,
            run.rates.as_deref(),
            job.plan.solver(),
            start.elapsed().as_secs_f64(),
        ),
    )
}

/// The `delays --json` document.
#[pyfunction]
#[pyo3(signature = (input, bound=None, alignment=None, max_windows=None))]
fn delays_json(
    py: Python<'_>,
    input: &Input,
    bound: Option<usize>,
    alignment: Option<&str>,
    max_windows: Option<usize>,
) -> PyResult<String> {
    let job = persys_plan::analysis::DelaysJob {
        bound,
        windows: window_settings(py, alignment, max_windows)?,
        selection: None,
    };
    let loaded = input.spec(py, "a decision delay")?;
    let run = py
        .detach(|| persys_plan::analysis::delays_job(loaded, &job))
        .map_err(|e| analysis_error(py, e))?;
    let name = loaded.spec().name();
    to_json(py, &persys_plan::report::delays::delays_json(name, &run))
}

/// The `risk --json` document.
#[pyfunction]
#[pyo3(signature = (input, bound=None, target_rate=None, trials=None, seed=1, alignment=None, max_windows=None))]
#[allow(clippy::too_many_arguments)]
fn risk_json(
    py: Python<'_>,
    input: &Input,
    bound: Option<usize>,
    target_rate: Option<f64>,
    trials: Option<usize>,
    seed: u64,
    alignment: Option<&str>,
    max_windows: Option<usize>,
) -> PyResult<String> {
    let job = RiskJob {
        bound,
        windows: window_settings(py, alignment, max_windows)?,
        target_rate,
        trials: trials.unwrap_or(RiskJob::DEFAULT_TRIALS),
        seed,
        ..RiskJob::default()
    };
    let loaded = input.spec(py, "the rate per hour")?;
    let run = py
        .detach(|| risk_job(loaded, &job))
        .map_err(|e| analysis_error(py, e))?;
    let name = loaded.spec().name();
    to_json(py, &persys_plan::report::risk::risk_json(name, &run, seed))
}

/// The `--budget C --json` document (a plan document with a `budget`
/// block, or the over-budget document).
#[pyfunction]
fn budget_json(
    py: Python<'_>,
    input: &Input,
    cost: f64,
    options: &Bound<'_, PyDict>,
) -> PyResult<String> {
    let options = PlanOptions::from_dict(options)?;
    let loaded = input.spec(py, "planning")?;
    let job = PlanJob {
        robust: options.robust,
        windows: window_settings(py, options.alignment.as_deref(), options.max_windows)?,
        validation: options.validate.then(|| policy(&options)),
        ..PlanJob::new(PlanGoal::Budget(cost), plan_settings(py, loaded, &options)?)
    };
    let run = py
        .detach(|| plan_job(loaded, &job, &|_| {}))
        .map_err(|e| analysis_error(py, e))?;
    run.self_check().map_err(|e| analysis_error(py, e))?;
    let over = || to_json(py, &json::over_budget_json(cost, run.required_cost));
    let (spec, u) = (loaded.spec(), run.witness_graph(loaded));
    let Some((answer, _)) = run.budget.as_ref() else {
        return over();
    };
    match json::budget_plan_json(
        spec,
        u,
        answer,
        cost,
        job.plan.solver(),
        run.validation.as_ref(),
    ) {
        Some(mut doc) => {
            doc.windows = run
                .steady
                .as_ref()
                .map(|st| json::windows_json(st, run.alignment));
            to_json(py, &doc)
        }
        None => over(),
    }
}

/// Simulation options, as the Python keyword arguments give them.
#[derive(Clone, Debug)]
struct SimOptions {
    faults: Option<(usize, usize)>,
    trials: usize,
    seed: u64,
    adversary: String,
    bound: Option<usize>,
    missing: f64,
    all_fault_sets: bool,
    max_fault_sets: u64,
    max_search_nodes: u64,
    /// The window `[offset, offset + W)` to simulate on (`None`: the
    /// start-up window).
    offset: Option<f64>,
}

impl SimOptions {
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let get = |k: &str| d.get_item(k);
        Ok(SimOptions {
            faults: get("faults")?.map_or(Ok(None), |v| v.extract())?,
            trials: get("trials")?.map_or(Ok(1000), |v| v.extract())?,
            seed: get("seed")?.map_or(Ok(1), |v| v.extract())?,
            adversary: get("adversary")?.map_or(Ok("random".to_string()), |v| v.extract())?,
            bound: get("bound")?.map_or(Ok(None), |v| v.extract())?,
            missing: get("missing")?.map_or(Ok(0.0), |v| v.extract())?,
            all_fault_sets: get("all_fault_sets")?.map_or(Ok(false), |v| v.extract())?,
            max_fault_sets: get("max_fault_sets")?
                .map_or(Ok(DEFAULT_MAX_FAULT_SETS), |v| v.extract())?,
            offset: get("offset")?.map_or(Ok(None), |v| v.extract())?,
            max_search_nodes: get("max_search_nodes")?
                .map_or(Ok(IdentifySettings::default().max_search_nodes), |v| {
                    v.extract()
                })?,
        })
    }
}

/// The `simulate --json` document.
#[pyfunction]
fn simulate_json(py: Python<'_>, input: &Input, options: &Bound<'_, PyDict>) -> PyResult<String> {
    let options = SimOptions::from_dict(options)?;
    let adversary = chosen::<Adversary>(py, &options.adversary)?;
    let request = SimulateJob {
        faults: options.faults,
        trials: options.trials,
        seed: options.seed,
        adversary,
        bound: options.bound,
        identify: IdentifySettings {
            max_search_nodes: options.max_search_nodes,
            ..IdentifySettings::default()
        },
        missing: options.missing,
        exhaustive: options.all_fault_sets,
        max_fault_sets: options.max_fault_sets,
    };
    let loaded = input.loaded();
    let graph = window_graph(py, loaded, options.offset)?;
    let run = py
        .detach(|| simulate_graph(&graph, &request, &|_| {}))
        .map_err(|e| analysis_error(py, e))?;
    if run.wrong_within_bound() > 0 {
        return Err(py_error(
            py,
            "InternalError",
            format!(
                "BUG: {} wrong identification(s) with at most T = {} faults (seed {}); please report this with the input",
                run.wrong_within_bound(),
                run.settings.bound,
                options.seed
            ),
            None,
        ));
    }
    to_json(py, &{
        let mut doc = json::simulate_json(&graph, &run, loaded.fault_model());
        doc.window_offset_s = options.offset;
        doc
    })
}

/// The graph of the window `[offset, offset + W)` of a loaded spec, or the
/// loaded graph itself without an offset.
fn window_graph(py: Python<'_>, loaded: &Loaded, offset: Option<f64>) -> PyResult<DiagGraph> {
    match offset {
        None => Ok(loaded.graph().clone()),
        Some(o) => py
            .detach(|| loaded_window_at(loaded, o, "offset"))
            .map(|(_, w)| w.unrolled.graph().clone())
            .map_err(|e| analysis_error(py, e)),
    }
}

/// A report error as an analysis error: a folder the report may not use, or
/// cannot write, is the user's input.
fn report_error(dir: &Path, e: ReportError) -> AnalysisError {
    match e.as_input(dir, "force=True") {
        Ok(input) => AnalysisError::Input(input),
        Err(internal) => AnalysisError::Internal(internal),
    }
}

/// Writes the evidence report into `out_dir`; returns the `plan` document
/// of the report's plan and the files written.
#[pyfunction]
fn write_report(
    py: Python<'_>,
    input: &Input,
    target: usize,
    out_dir: &str,
    options: &Bound<'_, PyDict>,
    command_line: Vec<String>,
    python: String,
) -> PyResult<(String, Vec<String>)> {
    let options = PlanOptions::from_dict(options)?;
    let force = options.force;
    let loaded = input.spec(py, "the evidence report")?;
    let dir = Path::new(out_dir);
    check_report_dir(dir, force).map_err(|e| analysis_error(py, report_error(dir, e)))?;
    let settings = EvidenceSettings {
        target,
        plan: plan_settings(py, loaded, &options)?,
        validation: policy(&options),
    };
    let windows = window_settings(py, options.alignment.as_deref(), options.max_windows)?;
    let (ev, files, set) = py
        .detach(|| -> Result<_, AnalysisError> {
            let set = answer_windows(loaded, &windows)?;
            let ev = build_evidence(loaded, &settings, set.as_ref(), &|_| {})?;
            let prov = Provenance {
                command_line,
                settings: &settings.plan,
                seed: options.seed,
            };
            let checker = python_checker(&python);
            let files = write_evidence_report(loaded, &ev, &prov, dir, Some(&checker), force)
                .map_err(|e| report_error(dir, e))?;
            Ok((ev, files, set))
        })
        .map_err(|e| analysis_error(py, e))?;
    let (spec, u) = (loaded.spec(), witness_graph(loaded, set.as_ref(), &ev.plan));
    let mut doc = json::plan_json(
        spec,
        u,
        &ev.plan,
        settings.plan.solver(),
        ev.design.as_ref().map(|d| &d.validation),
    );
    let steady = if ev.design.is_some() {
        ev.windows_design.as_ref()
    } else {
        ev.windows_full.as_ref()
    };
    doc.windows = steady.map(|st| json::windows_json(st, ev.alignment));
    Ok((
        to_json(py, &doc)?,
        files.iter().map(|f| f.display().to_string()).collect(),
    ))
}

/// The library's version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Input>()?;
    m.add_class::<identifier::Identifier>()?;
    m.add_class::<identifier::Identification>()?;
    m.add_function(wrap_pyfunction!(load_spec, m)?)?;
    m.add_function(wrap_pyfunction!(load_edge_list, m)?)?;
    m.add_function(wrap_pyfunction!(kappa_json, m)?)?;
    m.add_function(wrap_pyfunction!(verify_json, m)?)?;
    m.add_function(wrap_pyfunction!(plan_json, m)?)?;
    m.add_function(wrap_pyfunction!(pareto_json, m)?)?;
    m.add_function(wrap_pyfunction!(risk_json, m)?)?;
    m.add_function(wrap_pyfunction!(delays_json, m)?)?;
    m.add_function(wrap_pyfunction!(budget_json, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_json, m)?)?;
    m.add_function(wrap_pyfunction!(write_report, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}
