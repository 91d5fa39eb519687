//! The evidence report: one artefact a reviewer who never ran the tool can
//! read and trust (`report.html`, `report.md`, `report.json`, plots, DOT).
//!
//! [`build_report`] computes everything (planning, certificates, Pareto
//! curve, window sweep, validation on synthetic syndromes) into an
//! [`Evidence`] value; [`write_report`] renders it. `report.json` holds every
//! number of the report; everything that varies between identical runs
//! (timings, the command line, the spec's path) sits in its
//! `reproducibility` section only.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;
use sha2::{Digest, Sha256};

use super::names;
use super::plots::{self, Chart, Legend, Series};
use crate::graph::{DiagGraph, NodeId};
use crate::identify::IdentifySettings;
use crate::kappa::{self, Witness};
use crate::limits::Limits;
use crate::plan::{PlanError, PlanOutcome, PlanSettings, PlanStatus, Planner};
use crate::simulate::{simulate, Adversary, SimRow, SimSettings};
use crate::spec::{Spec, TestId, Window};
use crate::unroll::{unroll, UnrolledGraph};

/// The solvers and their versions, as locked in Cargo.lock (a test checks
/// this string against the lock file).
pub const SOLVER_VERSIONS: &str =
    "HiGHS 1.16 via highs-sys 1.16.0 and good_lp 1.15.3; Clarabel 0.11.1";

/// What to build a report for.
pub struct ReportInput<'a> {
    /// The validated spec (window overrides applied).
    pub spec: &'a Spec,
    /// The spec file's bytes, for the SHA-256.
    pub spec_bytes: &'a [u8],
    /// The spec's path as given (reproducibility section only).
    pub spec_path: &'a str,
    /// Target kappa.
    pub target: usize,
    /// Planner settings.
    pub settings: &'a PlanSettings,
    /// Size limits.
    pub limits: Limits,
    /// The command line (reproducibility section only).
    pub command_line: Vec<String>,
    /// Seed of the synthetic syndromes.
    pub seed: u64,
    /// Syndromes per fault count.
    pub trials: usize,
}

/// Why a report could not be built or written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Input problem (limits, names).
    #[error(transparent)]
    Input(#[from] crate::error::InputError),
    /// Planning failed.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A plot failed.
    #[error(transparent)]
    Plot(#[from] plots::PlotError),
    /// The output directory could not be written.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The OS message.
        message: String,
    },
    /// Identification hit its search cap during validation.
    #[error(transparent)]
    Search(#[from] crate::identify::SearchLimit),
}

/// A certificate in names and words.
#[derive(Serialize, Clone)]
pub struct CertificateJson {
    /// kappa of the graph it certifies.
    pub kappa: usize,
    /// First fault set.
    pub f1: Vec<String>,
    /// Second fault set.
    pub f2: Vec<String>,
    /// Tests (not in the graph) that would separate the pair if added.
    pub separating_tests: Vec<String>,
    /// The explanation in words.
    pub explanation: String,
}

/// The chosen design.
#[derive(Serialize, Clone)]
pub struct DesignJson {
    /// `optimal`, `unreachable` or `time_limit`.
    pub status: String,
    /// Target kappa.
    pub target_kappa: usize,
    /// Total cost.
    pub cost: Option<f64>,
    /// LP lower bound.
    pub lp_bound: Option<f64>,
    /// kappa of the design.
    pub kappa: Option<usize>,
    /// Selected test names.
    pub selected_tests: Vec<String>,
    /// Solve rounds.
    pub rounds: usize,
    /// Cuts.
    pub cuts: usize,
    /// The design's certificate (why its kappa is not higher).
    pub certificate: Option<CertificateJson>,
}

/// A Pareto row.
#[derive(Serialize, Clone)]
pub struct ParetoPoint {
    /// Target kappa.
    pub kappa: usize,
    /// Minimum cost.
    pub cost: f64,
    /// LP bound.
    pub lp_bound: f64,
    /// Number of tests.
    pub tests: usize,
}

/// kappa at one window length.
#[derive(Serialize, Clone)]
pub struct WindowPoint {
    /// Window length in steps.
    pub steps: u64,
    /// Nodes.
    pub nodes: usize,
    /// kappa with every candidate.
    pub kappa_full: usize,
    /// kappa of the chosen design's tests.
    pub kappa_design: Option<usize>,
}

/// Validation rows.
#[derive(Serialize, Clone)]
pub struct ValidationJson {
    /// Seed.
    pub seed: u64,
    /// Syndromes per fault count.
    pub trials: usize,
    /// Random adversary, per fault count.
    pub random: Vec<SimRow>,
    /// Worst-case adversary, per fault count.
    pub worst: Vec<SimRow>,
    /// No wrong, ambiguous or unexplained answer at or below kappa.
    pub passed: bool,
}

/// Identification time at one graph size.
#[derive(Serialize, Clone)]
pub struct TimePoint {
    /// Window length in steps.
    pub steps: u64,
    /// Nodes of the design graph.
    pub nodes: usize,
    /// Faults per syndrome.
    pub faults: usize,
    /// Median microseconds per identification.
    pub median_us: f64,
}

/// Everything that differs between identical runs.
#[derive(Serialize, Clone)]
pub struct Reproducibility {
    /// persys-plan version.
    pub tool_version: String,
    /// SHA-256 of the spec file.
    pub spec_sha256: String,
    /// The spec's path as given.
    pub spec_path: String,
    /// The command line.
    pub command_line: Vec<String>,
    /// The seed of every random process.
    pub seed: u64,
    /// MILP solver used.
    pub solver: String,
    /// Solver versions.
    pub solver_versions: String,
    /// Seconds per step.
    pub timings: Vec<(String, f64)>,
    /// Identification time against graph size.
    pub identification_time: Vec<TimePoint>,
}

/// The report's data (`report.json`).
#[derive(Serialize, Clone)]
pub struct EvidenceJson {
    /// Format identifier.
    pub schema: &'static str,
    /// Description.
    pub description: Option<String>,
    /// The system as `persys-plan check --json` describes it (name, window,
    /// modules, candidate tests, nodes, edges).
    #[serde(flatten)]
    pub system: super::CheckJson,
    /// Certificate of the full candidate set.
    pub full: CertificateJson,
    /// The chosen design.
    pub design: DesignJson,
    /// Minimum cost against kappa.
    pub pareto: Vec<ParetoPoint>,
    /// kappa against window length.
    pub window_sweep: Vec<WindowPoint>,
    /// Synthetic-syndrome validation.
    pub validation: Option<ValidationJson>,
    /// Reproducibility.
    pub reproducibility: Reproducibility,
}

/// A built report: its data plus what is drawn from it.
pub struct Evidence {
    /// The data.
    pub json: EvidenceJson,
    /// Charts by file stem.
    pub charts: Vec<(String, Chart)>,
    /// DOT of the chosen design.
    pub dot: String,
    /// The planning outcome.
    pub outcome: PlanOutcome,
}

fn separating(u: &UnrolledGraph, spec: &Spec, w: &Witness, exclude: &[bool]) -> Vec<String> {
    let g = u.graph();
    let n = g.node_count();
    let (mut in1, mut in2) = (vec![false; n], vec![false; n]);
    for v in &w.f1 {
        in1[v.index()] = true;
    }
    for v in &w.f2 {
        in2[v.index()] = true;
    }
    let mut tests: Vec<TestId> = Vec::new();
    for (e, &(a, b)) in g.edges().iter().enumerate() {
        let (a, b) = (a as usize, b as usize);
        if !in1[a] && !in2[a] && in1[b] != in2[b] {
            tests.extend(
                u.edge_tests(e)
                    .iter()
                    .copied()
                    .filter(|t| !exclude[t.index()]),
            );
        }
    }
    tests.sort_unstable();
    tests.dedup();
    tests
        .iter()
        .map(|&t| spec.test(t).name().to_string())
        .collect()
}

fn set_words(g: &DiagGraph, s: &[NodeId]) -> String {
    let v = names(g, s);
    if v.is_empty() {
        "no execution".into()
    } else {
        v.join(", ")
    }
}

fn certificate(
    g: &DiagGraph,
    k: usize,
    w: &Witness,
    separating_tests: Vec<String>,
    what: &str,
) -> CertificateJson {
    let mut explanation = format!(
        "{what} has kappa {k}: any {k} simultaneously faulty execution{} can be identified, but not every {}. \
         If {{{}}} were faulty, or alternatively {{{}}}, every test would report exactly the same outcomes: \
         each test that could tell the two apart is run by an execution that is faulty in both cases ({}), \
         and a faulty tester may report anything.",
        if k == 1 { "" } else { "s" },
        k + 1,
        set_words(g, &w.f1),
        set_words(g, &w.f2),
        set_words(g, &w.boundary),
    );
    if separating_tests.is_empty() {
        explanation.push_str(" No candidate test outside this graph would separate them.");
    } else {
        let _ = write!(
            explanation,
            " Adding any of these candidate tests would separate this pair: {}.",
            separating_tests.join(", ")
        );
    }
    CertificateJson {
        kappa: k,
        f1: names(g, &w.f1),
        f2: names(g, &w.f2),
        separating_tests,
        explanation,
    }
}

fn kappa_of(g: &DiagGraph) -> (usize, Witness) {
    match kappa::kappa(g) {
        Ok(r) => {
            let k = r.kappa.unwrap_or(0);
            (
                k,
                r.witness
                    .unwrap_or_else(|| Witness::from_set(g, &[NodeId(0)])),
            )
        }
        Err(_) => (
            0,
            Witness {
                f1: vec![],
                f2: vec![],
                set: vec![],
                boundary: vec![],
            },
        ),
    }
}

fn selection(spec: &Spec, selected: &[TestId]) -> Vec<bool> {
    let mut sel = vec![false; spec.tests().len()];
    for t in selected {
        sel[t.index()] = true;
    }
    sel
}

/// Builds the report. `progress` is told which step is running.
pub fn build_report(
    input: &ReportInput<'_>,
    progress: &dyn Fn(&str),
) -> Result<Evidence, ReportError> {
    let spec = input.spec;
    let mut timings: Vec<(String, f64)> = Vec::new();
    let t = Instant::now();
    let u = unroll(spec, &input.limits, input.spec_path)?;
    let g = u.graph();
    timings.push(("unroll_s".into(), t.elapsed().as_secs_f64()));

    progress("kappa of the full candidate set");
    let t = Instant::now();
    let (k_full, w_full) = kappa_of(g);
    let full = certificate(
        g,
        k_full,
        &w_full,
        separating(&u, spec, &w_full, &vec![false; spec.tests().len()]),
        "The full candidate set",
    );
    timings.push(("kappa_full_s".into(), t.elapsed().as_secs_f64()));

    progress("planning");
    let t = Instant::now();
    let mut planner = Planner::new(spec, &u, input.settings)?;
    let outcome = planner.plan(input.target)?;
    timings.push(("plan_s".into(), t.elapsed().as_secs_f64()));
    let sel = selection(spec, &outcome.selected);
    let has_design = outcome.status != PlanStatus::Unreachable;
    let design_graph = u.design_graph(&sel);
    let (k_design, w_design) = kappa_of(&design_graph);
    let design = DesignJson {
        status: outcome.status.as_str().to_string(),
        target_kappa: input.target,
        cost: outcome.cost,
        lp_bound: outcome.lp_bound,
        kappa: outcome.kappa,
        selected_tests: outcome
            .selected
            .iter()
            .map(|&t| spec.test(t).name().to_string())
            .collect(),
        rounds: outcome.rounds,
        cuts: outcome.cuts,
        certificate: has_design.then(|| {
            certificate(
                &design_graph,
                k_design,
                &w_design,
                separating(&u, spec, &w_design, &sel),
                "The chosen design",
            )
        }),
    };

    progress("Pareto curve");
    let t = Instant::now();
    let pareto: Vec<ParetoPoint> = planner
        .pareto()?
        .iter()
        .filter(|o| o.status == PlanStatus::Optimal)
        .map(|o| ParetoPoint {
            kappa: o.target,
            cost: o.cost.unwrap_or(0.0),
            lp_bound: o.lp_bound.unwrap_or(0.0),
            tests: o.selected.len(),
        })
        .collect();
    timings.push(("pareto_s".into(), t.elapsed().as_secs_f64()));

    progress("window sweep");
    let t = Instant::now();
    let mut window_sweep = Vec::new();
    let mut identification_time = Vec::new();
    if spec.has_rated_modules() {
        let base = match spec.window() {
            Window::Steps(n) => n,
            Window::Seconds(_) => 1,
        };
        let last = (base + 4).clamp(6, 12);
        // One fault count for the whole time curve: the design's kappa.
        let faults = k_design.max(1);
        for steps in 1..=last {
            let Ok(s) = spec.with_window(Window::Steps(steps)) else {
                break;
            };
            let Ok(ui) = unroll(&s, &input.limits, input.spec_path) else {
                break;
            };
            if ui.graph().node_count() > 50_000 {
                break;
            }
            let kf = kappa_of(ui.graph()).0;
            let (kd, dg) = if has_design {
                let dg = ui.design_graph(&sel);
                (Some(kappa_of(&dg).0), Some(dg))
            } else {
                (None, None)
            };
            window_sweep.push(WindowPoint {
                steps,
                nodes: ui.graph().node_count(),
                kappa_full: kf,
                kappa_design: kd,
            });
            if let Some(dg) = dg.filter(|d| d.node_count() > faults) {
                let settings = SimSettings {
                    min_faults: faults,
                    max_faults: faults,
                    trials: 200,
                    seed: input.seed,
                    adversary: Adversary::Random,
                    bound: faults,
                    identify: IdentifySettings::default(),
                };
                let r = simulate(&dg, &settings, None, &|_| {})?;
                if let Some(tm) = r.timing.first() {
                    identification_time.push(TimePoint {
                        steps,
                        nodes: dg.node_count(),
                        faults,
                        median_us: tm.median_us,
                    });
                }
            }
        }
    }
    timings.push(("window_sweep_s".into(), t.elapsed().as_secs_f64()));

    progress("validation on synthetic syndromes");
    let t = Instant::now();
    let validation = if has_design {
        let hi = (k_design + 3).min(g.node_count());
        let mut settings = SimSettings {
            min_faults: 0,
            max_faults: hi,
            trials: input.trials,
            seed: input.seed,
            adversary: Adversary::Random,
            bound: hi,
            identify: IdentifySettings::default(),
        };
        let random = simulate(&design_graph, &settings, Some(&w_design), &|_| {})?;
        settings.adversary = Adversary::Worst;
        let worst = simulate(&design_graph, &settings, Some(&w_design), &|_| {})?;
        let passed = random
            .rows
            .iter()
            .chain(&worst.rows)
            .filter(|r| r.faults <= k_design)
            .all(|r| r.exact == r.trials);
        Some(ValidationJson {
            seed: input.seed,
            trials: input.trials,
            random: random.rows,
            worst: worst.rows,
            passed,
        })
    } else {
        None
    };
    timings.push(("validation_s".into(), t.elapsed().as_secs_f64()));

    let json = EvidenceJson {
        schema: "persys-plan-report/1",
        description: spec.description().map(|d| d.trim().to_string()),
        system: super::check_json(spec, &u),
        full,
        design,
        pareto,
        window_sweep,
        validation,
        reproducibility: Reproducibility {
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
            spec_sha256: hex(&Sha256::digest(input.spec_bytes)),
            spec_path: input.spec_path.to_string(),
            command_line: input.command_line.clone(),
            seed: input.seed,
            solver: input.settings.solver_name().to_string(),
            solver_versions: SOLVER_VERSIONS.to_string(),
            timings,
            identification_time,
        },
    };
    let charts = charts(&json);
    let dot = design_dot(spec, &u, &sel, has_design.then_some(&w_design));
    Ok(Evidence {
        json,
        charts,
        dot,
        outcome,
    })
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn charts(j: &EvidenceJson) -> Vec<(String, Chart)> {
    let mut out = Vec::new();
    if !j.window_sweep.is_empty() {
        let mut series = vec![Series {
            label: "every candidate test".into(),
            points: j
                .window_sweep
                .iter()
                .map(|p| (p.steps as f64, p.kappa_full as f64))
                .collect(),
            dashed: true,
        }];
        if j.window_sweep.iter().all(|p| p.kappa_design.is_some()) {
            series.push(Series {
                label: "chosen design".into(),
                points: j
                    .window_sweep
                    .iter()
                    .map(|p| (p.steps as f64, p.kappa_design.unwrap_or(0) as f64))
                    .collect(),
                dashed: false,
            });
        }
        let kmax = j
            .window_sweep
            .iter()
            .map(|p| p.kappa_full)
            .max()
            .unwrap_or(1) as f64;
        out.push((
            "kappa_vs_window".into(),
            Chart {
                title: format!("{}: diagnosability against window length", j.system.name),
                x_label: "window length (steps of the slowest module)".into(),
                y_label: "kappa (faulty executions identifiable)".into(),
                series,
                integer_x: true,
                integer_y: true,
                y_range: Some((0.0, kmax + 1.0)),
                legend: Legend::LowerRight,
            },
        ));
    }
    if !j.pareto.is_empty() {
        out.push((
            "pareto".into(),
            Chart {
                title: format!("{}: minimum test cost against target kappa", j.system.name),
                x_label: "target kappa (faulty executions identifiable)".into(),
                y_label: "cost of the test set (spec cost units)".into(),
                series: vec![
                    Series {
                        label: "optimal design (MILP)".into(),
                        points: j.pareto.iter().map(|p| (p.kappa as f64, p.cost)).collect(),
                        dashed: false,
                    },
                    Series {
                        label: "LP lower bound".into(),
                        points: j
                            .pareto
                            .iter()
                            .map(|p| (p.kappa as f64, p.lp_bound))
                            .collect(),
                        dashed: true,
                    },
                ],
                integer_x: true,
                integer_y: false,
                y_range: None,
                legend: Legend::UpperLeft,
            },
        ));
    }
    if let Some(v) = &j.validation {
        let pct = |rows: &[SimRow], f: fn(&SimRow) -> usize| -> Vec<(f64, f64)> {
            rows.iter()
                .map(|r| {
                    (
                        r.faults as f64,
                        100.0 * f(r) as f64 / r.trials.max(1) as f64,
                    )
                })
                .collect()
        };
        out.push((
            "identification_rates".into(),
            Chart {
                title: format!("{}: identification on synthetic syndromes", j.system.name),
                x_label: "number of faulty executions".into(),
                y_label: "share of syndromes (%)".into(),
                series: vec![
                    Series {
                        label: "exact, random adversary".into(),
                        points: pct(&v.random, |r| r.exact),
                        dashed: false,
                    },
                    Series {
                        label: "exact, worst-case adversary".into(),
                        points: pct(&v.worst, |r| r.exact),
                        dashed: false,
                    },
                    Series {
                        label: "ambiguous, worst-case".into(),
                        points: pct(&v.worst, |r| r.ambiguous),
                        dashed: true,
                    },
                    Series {
                        label: "wrong, worst-case".into(),
                        points: pct(&v.worst, |r| r.wrong),
                        dashed: true,
                    },
                    Series {
                        label: "detected, random adversary".into(),
                        points: pct(&v.random, |r| r.detected),
                        dashed: true,
                    },
                ],
                integer_x: true,
                integer_y: false,
                y_range: Some((0.0, 105.0)),
                legend: Legend::MiddleRight,
            },
        ));
    }
    let tp = &j.reproducibility.identification_time;
    if !tp.is_empty() {
        out.push((
            "identification_time".into(),
            Chart {
                title: format!("{}: identification time against graph size", j.system.name),
                x_label: "executions in the unrolled design graph (nodes)".into(),
                y_label: "median time per identification (µs)".into(),
                series: vec![Series {
                    label: format!(
                        "{} faulty execution{} per syndrome",
                        tp[0].faults,
                        if tp[0].faults == 1 { "" } else { "s" }
                    ),
                    points: tp.iter().map(|p| (p.nodes as f64, p.median_us)).collect(),
                    dashed: false,
                }],
                integer_x: false,
                integer_y: false,
                y_range: None,
                legend: Legend::LowerRight,
            },
        ));
    }
    out
}

const KIND_COLORS: [(&str, &str); 4] = [
    ("input-admissibility", "#1f77b4"),
    ("output-consistency", "#2ca02c"),
    ("io-consistency", "#9467bd"),
    ("temporal", "#ff7f0e"),
];

fn design_dot(spec: &Spec, u: &UnrolledGraph, sel: &[bool], w: Option<&Witness>) -> String {
    let g = u.graph();
    let q = super::dot::q;
    let mut cert = vec![0u8; g.node_count()];
    if let Some(w) = w {
        for v in &w.f1 {
            cert[v.index()] |= 1;
        }
        for v in &w.f2 {
            cert[v.index()] |= 2;
        }
    }
    let mut s = String::new();
    let _ = writeln!(s, "digraph {} {{", q(spec.name()));
    let _ = writeln!(s, "  rankdir=LR;\n  node [shape=box, style=filled, fillcolor=white, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=9];");
    let _ = writeln!(
        s,
        "  // Certificate: F1 only = salmon, F2 only = lightblue, both = plum."
    );
    for (mi, m) in spec.modules().iter().enumerate() {
        let _ = writeln!(
            s,
            "  subgraph {} {{\n    label={};",
            q(&format!("cluster_{mi}")),
            q(m.name())
        );
        for (i, n) in u.nodes().iter().enumerate() {
            if n.module.0 as usize == mi {
                let fill = match cert[i] {
                    1 => "salmon",
                    2 => "lightblue",
                    3 => "plum",
                    _ => "white",
                };
                let _ = writeln!(s, "    {} [fillcolor={fill}];", q(g.name(NodeId(i as u32))));
            }
        }
        let _ = writeln!(s, "  }}");
    }
    for (e, &(a, b)) in g.edges().iter().enumerate() {
        let tests: Vec<TestId> = u
            .edge_tests(e)
            .iter()
            .copied()
            .filter(|t| sel[t.index()])
            .collect();
        let Some(first) = tests.first() else { continue };
        let color = spec
            .test(*first)
            .kind()
            .and_then(|k| KIND_COLORS.iter().find(|(n, _)| *n == k.as_str()))
            .map_or("#555555", |(_, c)| c);
        let label: Vec<&str> = tests.iter().map(|&t| spec.test(t).name()).collect();
        let _ = writeln!(
            s,
            "  {} -> {} [color={}, fontcolor={}, label={}];",
            q(g.name(NodeId(a))),
            q(g.name(NodeId(b))),
            q(color),
            q(color),
            q(&label.join(", "))
        );
    }
    s.push_str("}\n");
    s
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> ReportError {
    ReportError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `report.html`, `report.md`, `report.json`, the plots (SVG and
/// PNG) and `graph.dot` into `dir` (created if needed). Returns the files.
pub fn write_report(ev: &Evidence, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let mut files = Vec::new();
    let mut svgs = Vec::new();
    for (stem, chart) in &ev.charts {
        let svg = plots::to_svg(chart)?;
        let p = dir.join(format!("{stem}.svg"));
        std::fs::write(&p, &svg).map_err(|e| io_err(&p, e))?;
        files.push(p);
        let p = dir.join(format!("{stem}.png"));
        plots::to_png(chart, &p)?;
        files.push(p);
        svgs.push((stem.clone(), chart.title.clone(), svg));
    }
    let json = serde_json::to_string_pretty(&ev.json).map_err(|e| io_err(dir, e))?;
    for (name, text) in [
        ("report.json", json + "\n"),
        ("report.md", super::document::markdown(&ev.json, &ev.charts)),
        ("report.html", super::document::html(&ev.json, &svgs)),
        ("graph.dot", ev.dot.clone()),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| io_err(&p, e))?;
        files.push(p);
    }
    Ok(files)
}
