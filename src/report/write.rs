//! Writes the evidence report's files (needs the `plots` feature for the
//! SVG and PNG charts).

use std::path::{Path, PathBuf};

use super::dot;
pub use super::evidence::IndependentVerdict;
use super::evidence::{
    evidence_json, EvidenceJson, Provenance, DESIGN_CERTIFICATE_FILE, FULL_CERTIFICATE_FILE,
};
use super::json::SimRowJson;
use super::plots::{self, Chart, Series};
use crate::analysis::{Evidence, LoadedSpec};
use crate::simulate::SimRow;

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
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
    /// The output folder holds files that no earlier report wrote, so a
    /// report written there would sit beside them.
    #[error("{path} is not empty and holds no earlier report of persys-plan (no {REPORT_MARKER}); a report there would mix with its files")]
    FolderInUse {
        /// The folder.
        path: String,
    },
}

impl ReportError {
    /// The error as the user's input error when it is one (a folder the
    /// report may not use, or cannot write; `force` names the setting that
    /// writes beside other files, `--force` or `force=True`), or the
    /// message of an internal failure.
    pub fn as_input(&self, dir: &Path, force: &str) -> Result<crate::error::InputError, String> {
        use crate::error::InputError;
        let shown = dir.display().to_string();
        match self {
            ReportError::Io { .. } => Ok(InputError::write(&shown, self.to_string())),
            ReportError::FolderInUse { .. } => Ok(InputError::whole(&shown, self.to_string())
                .with_hint(format!(
                    "give a new or empty folder, or one a report was written into; {force} writes beside the files there"
                ))),
            other => Err(other.to_string()),
        }
    }
}

/// The file that marks a folder as an evidence report's, listing the files
/// the report wrote there (one name a line), so that the next report into
/// the folder removes exactly those first.
pub const REPORT_MARKER: &str = ".persys-plan-report";

/// Makes `dir` ready for one report: creates it when it is missing; when it
/// holds an earlier report (its [`REPORT_MARKER`]), removes the files that
/// report listed; refuses any other non-empty folder unless `force`, so
/// that one folder never mixes two runs' files.
pub fn prepare_report_dir(dir: &Path, force: bool) -> Result<(), ReportError> {
    if !check_report_dir(dir, force)? {
        return std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e));
    }
    remove_earlier_report(dir)
}

/// Whether a report may be written into `dir` (the rule of
/// [`prepare_report_dir`]), checked without changing anything, so that a
/// front end can refuse before the work starts. `Ok(false)`: the folder
/// does not exist yet.
pub fn check_report_dir(dir: &Path, force: bool) -> Result<bool, ReportError> {
    match std::fs::metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(io_err(dir, e)),
        Ok(m) if !m.is_dir() => {
            return Err(ReportError::Io {
                path: dir.display().to_string(),
                message: "it is a file, not a folder".into(),
            })
        }
        Ok(_) => {}
    }
    if dir.join(REPORT_MARKER).is_file() || force {
        return Ok(true);
    }
    let mut entries = std::fs::read_dir(dir).map_err(|e| io_err(dir, e))?;
    if entries.next().is_none() {
        Ok(true)
    } else {
        Err(ReportError::FolderInUse {
            path: dir.display().to_string(),
        })
    }
}

/// Removes the files an earlier report listed in its marker, and the
/// marker; nothing when there is none.
fn remove_earlier_report(dir: &Path) -> Result<(), ReportError> {
    let marker = dir.join(REPORT_MARKER);
    match std::fs::read_to_string(&marker) {
        Ok(list) => {
            for name in list.lines().map(str::trim).filter(|l| !l.is_empty()) {
                // Only plain names in the folder itself: a marker edited
                // to point elsewhere removes nothing outside it.
                let plain = Path::new(name).file_name().is_some_and(|f| f == name);
                if !plain {
                    continue;
                }
                match std::fs::remove_file(dir.join(name)) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                        return Err(io_err(&dir.join(name), e))
                    }
                    _ => {}
                }
            }
            std::fs::remove_file(&marker).map_err(|e| io_err(&marker, e))
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io_err(&marker, e)),
    }
}

/// Writes the [`REPORT_MARKER`] listing `files` (all inside `dir`).
fn write_marker(dir: &Path, files: &[PathBuf]) -> Result<(), ReportError> {
    let mut list = String::new();
    for f in files {
        if let Some(name) = f.file_name() {
            list += &name.to_string_lossy();
            list.push('\n');
        }
    }
    let p = dir.join(REPORT_MARKER);
    std::fs::write(&p, list).map_err(|e| io_err(&p, e))
}

/// The report's charts, by file stem.
pub fn charts(j: &EvidenceJson) -> Vec<(String, Chart)> {
    [
        windows_chart(j),
        delays_chart(j),
        risk_chart(j),
        window_chart(j),
        pareto_chart(j),
        weak_spots_chart(j),
    ]
    .into_iter()
    .flatten()
    .chain(identification_charts(j))
    .chain(time_chart(j))
    .collect()
}

/// How many modules of the design have each local diagnosability kappa_M
/// (the weak ones are named in the report's table).
fn weak_spots_chart(j: &EvidenceJson) -> Option<(String, Chart)> {
    let w = &j.design.weak_spots;
    let lo = w.iter().map(|x| x.kappa).min()?;
    let hi = w.iter().map(|x| x.kappa).max()?;
    let points = (lo..=hi)
        .enumerate()
        .map(|(i, k)| (i as f64, w.iter().filter(|x| x.kappa == k).count() as f64))
        .collect();
    let categories = Some((lo..=hi).map(|k| k.to_string()).collect());
    Some((
        "weak_spots".into(),
        Chart {
            title: format!(
                "{}: local diagnosability of the design's modules",
                j.system.name
            ),
            x_label:
                "kappa_M (faulty executions within which the module is always diagnosed right)"
                    .into(),
            y_label: "modules".into(),
            series: vec![Series {
                label: format!(
                    "modules with this kappa_M (the least, {lo}, is the design's kappa)"
                ),
                points,
                dashed: false,
                markers_only: false,
            }],
            integer_x: true,
            integer_y: true,
            y_range: None,
            categories,
        },
    ))
}

/// kappa against the window's start over one hyperperiod, as steps: the
/// window at offset `o_i` stands for every start in `(o_{i-1}, o_i]`
/// (docs/theory.md §13). Drawn only when the windows are every window (a
/// monitor with a fixed phase evaluates isolated instants, listed in the
/// table instead).
fn windows_chart(j: &EvidenceJson) -> Option<(String, Chart)> {
    let full = j.windows.full.as_ref()?;
    let h = full.hyperperiod_s?;
    let fixed_phase = full.monitor.as_ref().is_some_and(|m| m.phase_s.is_some());
    if full.per_window.len() < 2 || fixed_phase {
        return None;
    }
    let steps = |w: &super::json::WindowsJson| -> Vec<(f64, f64)> {
        let rows = &w.per_window;
        let k = |i: usize| rows[i].kappa as f64;
        let mut pts = vec![(0.0, k(0))];
        for i in 1..rows.len() {
            pts.push((rows[i - 1].offset_s, k(i)));
            pts.push((rows[i].offset_s, k(i)));
        }
        pts.push((rows[rows.len() - 1].offset_s, k(0)));
        pts.push((h, k(0)));
        pts
    };
    let mut series = vec![Series {
        label: "every candidate test".into(),
        points: steps(full),
        dashed: true,
        markers_only: false,
    }];
    if let Some(d) = &j.windows.design {
        series.push(Series {
            label: "chosen design".into(),
            points: steps(d),
            dashed: false,
            markers_only: false,
        });
    }
    let kmax = full.per_window.iter().map(|r| r.kappa).max().unwrap_or(1) as f64;
    Some((
        "kappa_per_window".into(),
        Chart {
            title: format!(
                "{}: kappa of each window over one hyperperiod",
                j.system.name
            ),
            x_label: "window start s modulo the hyperperiod (s); the window is [s, s + W)".into(),
            y_label: "kappa (faulty executions identifiable)".into(),
            series,
            integer_x: false,
            integer_y: true,
            y_range: Some((0.0, kmax + 1.0)),
            categories: None,
        },
    ))
}

/// Each module's identification delay (plus reaction) against its budget,
/// as markers per module (numbered in the Time to decide table's order).
fn delays_chart(j: &EvidenceJson) -> Option<(String, Chart)> {
    let d = j.delays.as_ref()?;
    let reaction = d.reaction_s.unwrap_or(0.0);
    let needed: Vec<(f64, f64)> = d
        .modules
        .iter()
        .enumerate()
        .filter_map(|(i, m)| m.identification_s.map(|x| ((i + 1) as f64, x + reaction)))
        .collect();
    if needed.is_empty() {
        return None;
    }
    let budgets: Vec<(f64, f64)> = d
        .modules
        .iter()
        .enumerate()
        .filter_map(|(i, m)| m.ftti_s.map(|f| ((i + 1) as f64, f)))
        .collect();
    let top = needed
        .iter()
        .chain(&budgets)
        .map(|p| p.1)
        .fold(0.0f64, f64::max);
    let mut series = vec![Series {
        label: "identification delay + reaction".into(),
        points: needed,
        dashed: false,
        markers_only: true,
    }];
    if !budgets.is_empty() {
        series.push(Series {
            label: "FTTI".into(),
            points: budgets,
            dashed: false,
            markers_only: true,
        });
    }
    Some((
        "decision_delays".into(),
        Chart {
            title: format!("{}: time to decide, per module", j.system.name),
            x_label: "module (row of the Time to decide table)".into(),
            y_label: "seconds".into(),
            series,
            integer_x: true,
            integer_y: false,
            y_range: Some((0.0, top * 1.45)),
            categories: None,
        },
    ))
}

/// log10 of R(K) against K, with the 1e-8 per hour reference line.
fn risk_chart(j: &EvidenceJson) -> Option<(String, Chart)> {
    let r = j.rates.as_ref()?;
    let points: Vec<(f64, f64)> = r
        .bounds
        .iter()
        .filter(|b| b.rate_per_hour > 0.0)
        .map(|b| (b.bound as f64, b.rate_per_hour.log10()))
        .collect();
    if points.len() < 2 {
        return None;
    }
    let (lo, hi) = (points[0].0, points[points.len() - 1].0);
    Some((
        "rates_per_hour".into(),
        Chart {
            title: format!(
                "{}: windows with more than K faulty, per hour",
                j.system.name
            ),
            x_label: "bound K".into(),
            y_label: "log10 of the rate per hour R(K)".into(),
            series: vec![
                Series {
                    label: "R(K), union bound over the evaluated windows".into(),
                    points,
                    dashed: false,
                    markers_only: false,
                },
                Series {
                    label: "1e-8 per hour (order of ASIL D)".into(),
                    points: vec![(lo, -8.0), (hi, -8.0)],
                    dashed: true,
                    markers_only: false,
                },
            ],
            integer_x: true,
            integer_y: false,
            y_range: None,
            categories: None,
        },
    ))
}

/// The chart of kappa against window length, if there is data for it.
fn window_chart(j: &EvidenceJson) -> Option<(String, Chart)> {
    if j.window_sweep.is_empty() {
        return None;
    }
    let mut series = vec![Series {
        label: "every candidate test".into(),
        points: j
            .window_sweep
            .iter()
            .map(|p| (p.steps as f64, p.kappa_full as f64))
            .collect(),
        dashed: true,
        markers_only: false,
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
            markers_only: false,
        });
    }
    let kmax = j
        .window_sweep
        .iter()
        .map(|p| p.kappa_full)
        .max()
        .unwrap_or(1) as f64;
    Some((
        "kappa_vs_window".into(),
        Chart {
            title: format!("{}: diagnosability against window length", j.system.name),
            x_label: "window length (steps of the slowest module)".into(),
            y_label: "kappa (faulty executions identifiable)".into(),
            series,
            integer_x: true,
            integer_y: true,
            y_range: Some((0.0, kmax + 1.0)),
            categories: None,
        },
    ))
}

/// The chart of cost against kappa, if there is data for it.
fn pareto_chart(j: &EvidenceJson) -> Option<(String, Chart)> {
    if j.pareto.is_empty() {
        return None;
    }
    Some((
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
                    markers_only: false,
                },
                Series {
                    label: "LP lower bound".into(),
                    points: j
                        .pareto
                        .iter()
                        .map(|p| (p.kappa as f64, p.lp_bound))
                        .collect(),
                    dashed: true,
                    markers_only: false,
                },
            ]
            .into_iter()
            .chain(j.robust_pareto.as_ref().map(|r| Series {
                label: "robust to losing any one test (MILP)".into(),
                points: r.iter().map(|p| (p.kappa as f64, p.cost)).collect(),
                dashed: false,
                markers_only: false,
            }))
            .collect(),
            integer_x: true,
            integer_y: false,
            y_range: None,
            categories: None,
        },
    ))
}

/// The identification charts of the validation, one per view, as grouped
/// bars per fault count: within kappa (random adversary), beyond kappa with
/// the bound T = kappa, beyond kappa with T = the fault count (worst-case
/// adversary). Every outcome is a bar with its share written on it, so
/// none hides under another at 0 % or 100 %.
fn identification_charts(j: &EvidenceJson) -> Vec<(String, Chart)> {
    let Some(v) = &j.validation else {
        return Vec::new();
    };
    type Pick = fn(&SimRow) -> usize;
    let chart = |stem: &str, title: String, rows: &[SimRowJson], series: &[(&str, Pick)]| {
        let pct = |f: Pick| -> Vec<(f64, f64)> {
            rows.iter()
                .enumerate()
                .map(|(i, r)| {
                    (
                        i as f64,
                        100.0 * f(&r.row) as f64 / r.row.trials.max(1) as f64,
                    )
                })
                .collect()
        };
        (
            stem.to_string(),
            Chart {
                title,
                x_label: "faulty executions in the syndrome".into(),
                y_label: "share of syndromes (%)".into(),
                series: series
                    .iter()
                    .map(|&(label, f)| Series {
                        label: label.into(),
                        points: pct(f),
                        dashed: false,
                        markers_only: false,
                    })
                    .collect(),
                integer_x: true,
                integer_y: false,
                y_range: Some((0.0, 100.0)),
                categories: Some(rows.iter().map(|r| r.row.faults.to_string()).collect()),
            },
        )
    };
    let k = v.design_kappa;
    let mut out = vec![chart(
        "identification_within",
        format!("{}: within kappa = {k}, random adversary", j.system.name),
        &v.within,
        &[
            ("identified exactly", |r| r.exact),
            ("detected (some test failed)", |r| r.detected),
            ("ambiguous (declined)", |r| r.ambiguous),
            ("confidently wrong", |r| r.wrong),
        ],
    )];
    let beyond: [(&str, Pick); 3] = [
        ("identified exactly", |r| r.exact),
        ("flagged (ambiguous or exceeds the bound)", |r| {
            r.ambiguous + r.exceeds_bound
        }),
        ("confidently wrong", |r| r.wrong),
    ];
    if !v.beyond.is_empty() {
        out.push(chart(
            "identification_beyond_kappa",
            format!(
                "{}: beyond kappa, bound T = kappa = {k}, worst case",
                j.system.name
            ),
            &v.beyond,
            &beyond,
        ));
    }
    if !v.beyond_at_fault_count.is_empty() {
        out.push(chart(
            "identification_beyond_faults",
            format!(
                "{}: beyond kappa, bound T = the fault count, worst case",
                j.system.name
            ),
            &v.beyond_at_fault_count,
            &beyond,
        ));
    }
    out
}

/// The chart of identification time against graph size, if there is data for it.
fn time_chart(j: &EvidenceJson) -> Option<(String, Chart)> {
    let tp = &j.reproducibility.identification_time;
    if tp.is_empty() {
        return None;
    }
    Some((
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
                markers_only: false,
            }],
            integer_x: false,
            integer_y: false,
            y_range: None,
            categories: None,
        },
    ))
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> ReportError {
    ReportError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes the whole evidence report of `ev` into `dir` (created if
/// needed): `report.html`, `report.md`, `report.json`, the plots, the
/// design's (or the candidates') DOT graph, and the certificate files of
/// the candidates and of the design. Returns the files written, in order.
/// Every front end (the command line, the Python package) writes the
/// report through this one function. The folder follows
/// [`prepare_report_dir`] (`force`: write into a non-empty folder that
/// holds no earlier report), and the report's files are listed in its
/// [`REPORT_MARKER`].
pub fn write_evidence_report(
    loaded: &LoadedSpec,
    ev: &Evidence,
    prov: &Provenance<'_>,
    dir: &Path,
    independent: Option<&IndependentChecker<'_>>,
    force: bool,
) -> Result<Vec<PathBuf>, ReportError> {
    let (spec, u) = loaded.spec_and_graph();
    prepare_report_dir(dir, force)?;
    // The certificates first, so that the independent checker's verdicts
    // on the very files a reviewer gets go into the report.
    let certs = ev.certificates(loaded);
    let named = std::iter::once((FULL_CERTIFICATE_FILE, &certs.full))
        .chain(certs.design.as_ref().map(|c| (DESIGN_CERTIFICATE_FILE, c)));
    let mut cert_files = Vec::new();
    let mut verdicts = Vec::new();
    for (name, file) in named {
        let p = dir.join(name);
        // Compact (certificates of large windows stay small), and written
        // as it is serialised, never held whole.
        let written = std::fs::File::create(&p).and_then(|f| {
            use std::io::Write;
            let mut w = std::io::BufWriter::with_capacity(1 << 16, f);
            serde_json::to_writer(&mut w, file)?;
            w.write_all(b"\n")?;
            w.flush()
        });
        written.map_err(|e| io_err(&p, e))?;
        if let Some(check) = independent {
            if let Some(verdict) = check(&p) {
                verdicts.push((name, verdict));
            }
        }
        cert_files.push(p);
    }
    let doc = evidence_json(loaded, ev, prov, &verdicts);
    let graph_dot = match &ev.design {
        Some(d) => dot::design_dot(
            spec,
            d.window.as_ref().map_or(u, |w| &w.1),
            &d.selection,
            ev.plan.design().map(|x| x.certified().witness()),
        ),
        None => dot::unrolled_dot(spec, u),
    };
    // The weakest modules are marked only when some module is stronger:
    // marking every module would mark none.
    let kappas = doc.design.weak_spots.iter().map(|w| w.kappa);
    let (least, most) = (kappas.clone().min(), kappas.max());
    let weakest: Vec<String> = doc
        .design
        .weak_spots
        .iter()
        .filter(|w| least < most && Some(w.kappa) == least)
        .map(|w| w.module.clone())
        .collect();
    let architecture = super::architecture::module_svg(
        spec,
        ev.design.as_ref().map(|d| d.selection.as_slice()),
        &weakest,
    );
    let mut files = write_report(&doc, &graph_dot, architecture.as_deref(), dir)?;
    let modules = dot::module_dot(spec, ev.design.as_ref().map(|d| d.selection.as_slice()));
    let p = dir.join("modules.dot");
    std::fs::write(&p, modules).map_err(|e| io_err(&p, e))?;
    files.push(p);
    files.extend(cert_files);
    write_marker(dir, &files)?;
    Ok(files)
}

/// Runs an independent certificate checker on a certificate file written
/// beside the report: its one-line verdict, or `None` when it could not
/// run (the report then says how to run it).
pub type IndependentChecker<'a> = dyn Fn(&Path) -> Option<String> + 'a;

/// The independent checker shipped with persys-plan
/// (`tools/check_certificate.py`, a standard-library Python script that
/// shares no code with the library), run with `python` (for example
/// `python3`): its first output line (`VALID: ...` or `INVALID: ...`), or
/// `None` when the interpreter cannot be started.
pub fn python_checker(python: &str) -> impl Fn(&Path) -> Option<String> + '_ {
    move |path: &Path| {
        use std::io::Write;
        let mut child = std::process::Command::new(python)
            .arg("-")
            .arg(path)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::null())
            .spawn()
            .ok()?;
        child
            .stdin
            .take()?
            .write_all(INDEPENDENT_CHECKER.as_bytes())
            .ok()?;
        let out = child.wait_with_output().ok()?;
        let text = String::from_utf8_lossy(&out.stdout);
        let line = text.lines().next()?.trim().to_string();
        (line.starts_with("VALID") || line.starts_with("INVALID")).then_some(line)
    }
}

/// The text of `tools/check_certificate.py`, embedded so that the report
/// can run it wherever the tool is installed.
pub const INDEPENDENT_CHECKER: &str = include_str!("../../tools/check_certificate.py");

/// Writes `report.html`, `report.md`, `report.json`, the plots (SVG and
/// PNG), the module drawing (`architecture.svg`, when given) and
/// `graph.dot` into `dir` (created if needed). Returns the files.
pub fn write_report(
    doc: &EvidenceJson,
    dot: &str,
    architecture: Option<&str>,
    dir: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    let charts = charts(doc);
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let mut files = Vec::new();
    let mut svgs = Vec::new();
    let mut titles: Vec<(String, String)> = Vec::new();
    if let Some(svg) = architecture {
        let p = dir.join("architecture.svg");
        std::fs::write(&p, svg).map_err(|e| io_err(&p, e))?;
        files.push(p);
        let title = format!("{}: modules and candidate tests", doc.system.name);
        svgs.push(("architecture".to_string(), title.clone(), svg.to_string()));
        titles.push(("architecture".to_string(), title));
    }
    for (stem, chart) in &charts {
        let svg = plots::to_svg(chart)?;
        let p = dir.join(format!("{stem}.svg"));
        std::fs::write(&p, &svg).map_err(|e| io_err(&p, e))?;
        files.push(p);
        let p = dir.join(format!("{stem}.png"));
        plots::to_png(chart, &p)?;
        files.push(p);
        svgs.push((stem.clone(), chart.title.clone(), svg));
    }
    let json = serde_json::to_string_pretty(doc).map_err(|e| io_err(dir, e))?;
    titles.extend(charts.iter().map(|(n, c)| (n.clone(), c.title.clone())));
    for (name, text) in [
        ("report.json", json + "\n"),
        ("report.md", super::document::markdown(doc, &titles)),
        ("report.html", super::document::html(doc, &svgs)),
        ("graph.dot", dot.to_string()),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| io_err(&p, e))?;
        files.push(p);
    }
    Ok(files)
}
