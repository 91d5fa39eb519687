//! The evidence report as Markdown and as one self-contained HTML page.
//! Both render the same [`EvidenceJson`], section by section.

use std::fmt::Write as _;

use super::evidence::{CertificateJson, EvidenceJson};
use super::format::fmt_num;
use super::json::SimRowJson;
use crate::plan::PlanStatus;
use crate::unroll::windows::Alignment;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A count with its share, never rounded to 0% or 100% unless exact.
fn pct(x: usize, n: usize) -> String {
    format!("{x} ({})", super::format::share(x, n))
}

/// A table as rows of cells; the first row is the header.
struct Table(Vec<Vec<String>>);

impl Table {
    fn md(&self) -> String {
        let mut s = String::new();
        for (i, row) in self.0.iter().enumerate() {
            let cells: Vec<String> = row.iter().map(|c| c.replace('|', "\\|")).collect();
            let _ = writeln!(s, "| {} |", cells.join(" | "));
            if i == 0 {
                let _ = writeln!(s, "|{}", " --- |".repeat(row.len()));
            }
        }
        s
    }
    fn html(&self) -> String {
        let mut s = String::from("<table>\n");
        for (i, row) in self.0.iter().enumerate() {
            let tag = if i == 0 { "th" } else { "td" };
            s.push_str("<tr>");
            for c in row {
                let _ = write!(s, "<{tag}>{}</{tag}>", esc(c));
            }
            s.push_str("</tr>\n");
        }
        s.push_str("</table>\n");
        s
    }
}

/// A section: heading, paragraphs, tables and plots in order.
enum Block {
    P(String),
    T(Table),
    Plot(String),
    /// Preformatted text (the embedded spec).
    Code(String),
    /// A bulleted list.
    List(Vec<String>),
}

struct Section {
    title: String,
    blocks: Vec<Block>,
}

fn summary(j: &EvidenceJson) -> String {
    let d = &j.design;
    match (d.status, d.kappa, d.cost) {
        (PlanStatus::Unreachable, _, _) => format!(
            "Target kappa {} is unreachable: with every candidate test the design reaches kappa {} at most.",
            d.target_kappa, j.full.kappa
        ),
        (status, Some(k), Some(c)) => format!(
            "The chosen design (target kappa {}) identifies any {k} simultaneously faulty execution{} of {}{} \
             with {} of {} candidate tests at cost {}{}; no design reaching the target costs less than the LP bound {} \
             (the LP relaxation of the in-degree rows). \
             With every candidate test, kappa would be {}.",
            d.target_kappa,
            if k == 1 { "" } else { "s" },
            j.system.name,
            match (j.windows.alignment, &j.windows.design) {
                (Alignment::Every, _) => " in every window a running monitor evaluates,".to_string(),
                (Alignment::Monitor, _) => {
                    " in every window the monitor's schedule evaluates,".to_string()
                }
                (Alignment::Start, Some(w)) if w.worst.kappa < k => format!(
                    " in the start-up window [0, W) alone (kappa {} in the worst window a running monitor evaluates),",
                    w.worst.kappa
                ),
                (Alignment::Start, _) => " in the start-up window [0, W) alone,".to_string(),
            },
            d.selected_tests.len(),
            j.system.tests.len(),
            fmt_num(c),
            match status {
                PlanStatus::Optimal => " (proven optimal)",
                PlanStatus::SolverError => " (solver failure: optimality not proven)",
                _ => " (time limit: optimality not proven)",
            },
            d.lp_bound.map_or("-".into(), fmt_num),
            j.full.kappa
        ) + &d
            .ties
            .as_ref()
            .map_or(String::new(), |t| format!(" Ties: {}.", t.words()))
            // The headline carries the caveat the Windows section
            // details: a kappa that phase jitter lowers is not one a
            // running schedule can count on.
            + &j
                .windows
                .design
                .as_ref()
                .and_then(|w| w.jitter.as_ref())
                .map_or(String::new(), |jt| {
                    format!(
                        " Caveat: that kappa rests on executions of different modules running at exactly the same instant; shifting the module phases by at most {} s gives kappa {} (see Windows).",
                        fmt_num(jt.shift_s),
                        jt.kappa
                    )
                }),
        _ => String::new(),
    }
}

fn cert_blocks(c: &CertificateJson) -> Vec<Block> {
    vec![
        Block::P(c.explanation.clone()),
        Block::T(Table(vec![
            vec!["fault set".into(), "executions".into()],
            vec!["F1".into(), c.f1.join(", ")],
            vec!["F2".into(), c.f2.join(", ")],
            vec![
                "tests that would separate them".into(),
                if c.separating_tests.is_empty() {
                    "none among the candidates".into()
                } else {
                    c.separating_tests.join(", ")
                },
            ],
        ])),
    ]
}

fn sim_table(rows: &[SimRowJson]) -> Table {
    let mut t = vec![vec![
        "faults".to_string(),
        "syndromes".into(),
        "detected".into(),
        "exact".into(),
        "ambiguous".into(),
        "wrong".into(),
        "exceeds bound".into(),
        "partner found".into(),
    ]];
    for r in rows.iter().map(|r| &r.row) {
        t.push(vec![
            r.faults.to_string(),
            r.trials.to_string(),
            pct(r.detected, r.trials),
            pct(r.exact, r.trials),
            pct(r.ambiguous, r.trials),
            pct(r.wrong, r.trials),
            pct(r.exceeds_bound, r.trials),
            r.partner_found.to_string(),
        ]);
    }
    Table(t)
}

fn sections(j: &EvidenceJson, plot_names: &[String]) -> Vec<Section> {
    let has = |n: &str| plot_names.iter().any(|p| p == n);
    let mut out = vec![
        system_section(j, &has),
        graph_section(j, &has),
        certificates_section(j),
        design_section(j),
        windows_section(j, &has),
    ];
    out.extend(delays_section(j, &has));
    out.extend(rates_section(j, &has));
    out.extend(weak_spots_section(j, &has));
    out.extend(lost_tests_section(j));
    out.extend(pareto_section(j, &has));
    out.extend(validation_section(j, &has));
    out.push(claims_section(j));
    out.push(assumptions_section(j));
    out.push(reproducibility_section(j));
    out
}

fn longest_backtick_run(text: &str) -> usize {
    let (mut best, mut run) = (0, 0);
    for c in text.chars() {
        run = if c == '`' { run + 1 } else { 0 };
        best = best.max(run);
    }
    best
}

/// Each headline number with how it is established.
fn claims_section(j: &EvidenceJson) -> Section {
    let mut t = vec![vec![
        "claim".to_string(),
        "established by".into(),
        "checks".into(),
        "evidence file".into(),
    ]];
    for c in &j.claims {
        t.push(vec![
            c.claim.clone(),
            c.established_by.clone(),
            c.checks.join("; "),
            c.evidence_file.clone().unwrap_or_default(),
        ]);
    }
    Section {
        title: "Claims and their checks".into(),
        blocks: vec![
            Block::P("Every number in the summary, with the argument that establishes it and the checks run on it. The certificate files beside this report can be checked without persys-plan: `python3 tools/check_certificate.py FILE` (a standard-library script in the persys-plan repository, sharing no code with the tool).".into()),
            Block::T(Table(t)),
        ],
    }
}

/// Assumptions, limitations and the spec itself.
fn assumptions_section(j: &EvidenceJson) -> Section {
    Section {
        title: "Assumptions, limitations and the spec".into(),
        blocks: vec![
            Block::P("Every claim above holds under these assumptions:".into()),
            Block::List(j.assumptions.clone()),
            Block::P("What the tool does not claim, and known failure modes:".into()),
            Block::List(j.limitations.clone()),
            Block::P(format!(
                "The spec analysed (SHA-256 {}):",
                j.reproducibility.spec_sha256
            )),
            Block::Code(j.spec_text.clone()),
        ],
    }
}

/// The system: modules and candidate tests.
fn system_section(j: &EvidenceJson, has: &dyn Fn(&str) -> bool) -> Section {
    let mut b = Vec::new();
    if let Some(d) = &j.description {
        b.push(Block::P(d.clone()));
    }
    // The drawing's own rule for what it leaves out, from the same counts.
    let selected = j.design.kappa.map(|_| j.design.selected_tests.len());
    let note = super::module_view::arrows_note(j.system.tests.len(), selected);
    if has("architecture") {
        b.extend(note.map(Block::P));
        b.push(Block::Plot("architecture".into()));
    } else {
        b.push(Block::P(note.unwrap_or_else(|| {
            "The module drawing could not be laid out for this spec; `modules.dot` beside this report holds the same view for Graphviz.".into()
        })));
    }
    b.push(Block::P(format!(
        "{} modules, {} candidate consistency tests, window {}.",
        j.system.modules.len(),
        j.system.tests.len(),
        match (j.system.window, j.system.window_s) {
            (crate::spec::Window::Steps(n), Some(w)) => format!(
                "{n} step{} of the slowest module ({w} s)",
                if n == 1 { "" } else { "s" }
            ),
            (crate::spec::Window::Seconds(w), _) => format!("{w} s"),
            _ => "none (every module is static)".into(),
        }
    )));
    let mut t = vec![vec![
        "module".to_string(),
        "rate (Hz)".into(),
        "phase (s)".into(),
        "fault kind".into(),
        "executions in the window".into(),
    ]];
    for m in &j.system.modules {
        t.push(vec![
            m.name.clone(),
            m.rate_hz.map_or("static".into(), |r| r.to_string()),
            fmt_num(m.phase_s),
            match m.fault {
                crate::spec::FaultKind::Intermittent => {
                    "intermittent (each execution fails on its own)".into()
                }
                crate::spec::FaultKind::Persistent => {
                    "persistent (its executions fail together)".into()
                }
            },
            m.executions.to_string(),
        ]);
    }
    b.push(Block::T(Table(t)));
    let mut t = vec![vec![
        "test".to_string(),
        "kind".into(),
        "modules".into(),
        "lag".into(),
        "cost".into(),
        "instances".into(),
        "instances sit on".into(),
        "in design".into(),
        "spec line".into(),
    ]];
    for x in &j.system.tests {
        t.push(vec![
            x.name.clone(),
            x.kind.clone().unwrap_or_else(|| "-".into()),
            x.modules_text(),
            x.lag.to_string(),
            fmt_num(x.cost),
            x.instances.to_string(),
            j.system.instances_sit_on(x),
            match j.design.selected_tests.iter().find(|s| s.name == x.name) {
                Some(s) if s.required => "yes (required)".into(),
                Some(_) => "yes".into(),
                None => String::new(),
            },
            x.line.to_string(),
        ]);
    }
    b.push(Block::T(Table(t)));
    Section {
        title: "The system".into(),
        blocks: b,
    }
}

/// The unrolled graph and kappa against the window.
fn graph_section(j: &EvidenceJson, has: &dyn Fn(&str) -> bool) -> Section {
    let mut b = vec![Block::P(format!(
        "Unrolled over the window, the system has {} module executions (nodes) and {} test instances (PMC edges) \
         when every candidate test runs. A symmetric comparison contributes an edge each way.",
        j.system.nodes, j.system.edges
    ))];
    b.push(Block::P(
        "Two drawings are beside this report, in Graphviz DOT (render with `dot -Tsvg FILE -o FILE.svg`): \
         `modules.dot`, the module view (one node per module, one arc per candidate test, labelled with its name and cost; \
         the design's tests bold, the others dashed), and `graph.dot`, every execution and test instance of the window."
            .into(),
    ));
    if has("kappa_vs_window") {
        // A step is a period of the slowest module.
        let step_s = j
            .system
            .modules
            .iter()
            .filter_map(|m| m.rate_hz)
            .fold(f64::INFINITY, f64::min)
            .recip();
        let mut t = vec![vec![
            "window (steps)".to_string(),
            "window (s)".into(),
            "nodes".into(),
            "kappa, every candidate".into(),
            "kappa, chosen design".into(),
        ]];
        for p in &j.window_sweep {
            t.push(vec![
                p.steps.to_string(),
                fmt_num(p.steps as f64 * step_s),
                p.nodes.to_string(),
                p.kappa_full.to_string(),
                p.kappa_design.map_or("-".into(), |k| k.to_string()),
            ]);
        }
        b.push(Block::Plot("kappa_vs_window".into()));
        b.push(Block::T(Table(t)));
    }
    Section {
        title: "The unrolled graph".into(),
        blocks: b,
    }
}

/// Diagnosability with the certificates.
fn certificates_section(j: &EvidenceJson) -> Section {
    let mut b = vec![Block::P("Every candidate test switched on:".into())];
    b.extend(cert_blocks(&j.full));
    if let Some(c) = &j.design.certificate {
        b.push(Block::P("The chosen design:".into()));
        b.extend(cert_blocks(c));
    }
    Section {
        title: "Diagnosability and its certificates".into(),
        blocks: b,
    }
}

/// The chosen design.
/// When each fault is decided, against the FTTIs.
fn delays_section(j: &EvidenceJson, has: &dyn Fn(&str) -> bool) -> Option<Section> {
    let d = j.delays.as_ref()?;
    let mut b = vec![Block::P(format!(
        "Assumption: {}. Detection: the first evaluated window in which any {} faulty executions including this one fail a test; identification: the first in which the execution's own kappa is at least {} (docs/theory.md §15). Each figure is the worst over the module's executions of one hyperperiod.",
        d.assumption, d.bound, d.bound
    ))];
    let secs = |x: Option<f64>| x.map_or("never".to_string(), |v| format!("{} s", fmt_num(v)));
    let mut t = vec![vec![
        "#".to_string(),
        "module".to_string(),
        "period".into(),
        "FTTI".into(),
        "detection".into(),
        "identification".into(),
        "reaction".into(),
        "margin".into(),
        "verdict".into(),
    ]];
    for (i, m) in d.modules.iter().enumerate() {
        let timed = m.period_s.is_some()
            && !m
                .never_reason
                .as_deref()
                .is_some_and(|r| r.contains("no execution time"));
        t.push(vec![
            (i + 1).to_string(),
            m.name.clone(),
            m.period_s
                .map_or("-".into(), |p| format!("{} s", fmt_num(p))),
            m.ftti_s.map_or("-".into(), |f| format!("{} s", fmt_num(f))),
            if timed {
                secs(m.detection_s)
            } else {
                "-".into()
            },
            if timed {
                secs(m.identification_s)
            } else {
                "-".into()
            },
            d.reaction_s
                .map_or("-".into(), |r| format!("{} s", fmt_num(r))),
            match (m.margin_s, m.margin_percent) {
                (Some(x), Some(p)) => format!("{} s ({}%)", fmt_num(x), fmt_num(p)),
                _ => "-".into(),
            },
            match m.passes {
                Some(true) => "meets the FTTI".into(),
                Some(false) => "MISSES the FTTI".into(),
                None => "no FTTI given".into(),
            },
        ]);
    }
    b.push(Block::T(Table(t)));
    if has("decision_delays") {
        b.push(Block::Plot("decision_delays".into()));
    }
    let never: Vec<String> = d
        .modules
        .iter()
        .filter(|m| m.period_s.is_some())
        .filter_map(|m| m.never_reason.as_ref().map(|r| format!("{}: {r}", m.name)))
        .collect();
    if !never.is_empty() {
        b.push(Block::List(never));
    }
    Some(Section {
        title: "Time to decide".into(),
        blocks: b,
    })
}

/// Rates per hour from the spec's fault probabilities, when it gives them.
fn rates_section(j: &EvidenceJson, has: &dyn Fn(&str) -> bool) -> Option<Section> {
    let r = j.rates.as_ref()?;
    let mut b = vec![Block::P(format!(
        "With the spec's fault probabilities, the monitor's {} windows ({} evaluations per hour) hold more than K faulty nodes at the rates below: R(K) is the expected number of evaluations per hour whose window holds more than K, an upper bound whatever the windows' overlap. The planned kappa is {}.",
        r.windows,
        fmt_num(r.evaluations_per_hour),
        j.design.kappa.map_or("-".to_string(), |k| k.to_string())
    ))];
    let mut t = vec![vec![
        "bound K".to_string(),
        "worst window P(more than K)".into(),
        "rate per hour R(K)".into(),
        "meets 1e-8 per hour".into(),
    ]];
    for x in &r.bounds {
        t.push(vec![
            x.bound.to_string(),
            format!("{:.3e}", x.worst_window_p),
            format!("{:.3e}", x.rate_per_hour),
            if x.rate_per_hour <= 1e-8 { "yes" } else { "no" }.into(),
        ]);
    }
    b.push(Block::T(Table(t)));
    if let Some(Some(k)) = r.kappa_needed {
        b.push(Block::P(format!(
            "The smallest kappa with R(K) at most 1e-8 per hour (of the order of the ISO 26262 ASIL D target for random hardware failures) is {k}."
        )));
    }
    if has("rates_per_hour") {
        b.push(Block::Plot("rates_per_hour".into()));
    }
    if let Some(x) = &r.beyond {
        b.push(Block::P(format!(
            "Beyond the bound T = {}: of {} fault sets drawn from the probabilities conditioned on more than {} faulty (seed {}), the exact worst-case adversary made the monitor confidently wrong {} times (Wilson 95 % interval [{:.3e}, {:.3e}]), so confidently wrong diagnoses occur at most {:.3e} times per hour, at that confidence; {} were flagged, {} ambiguous.",
            x.bound, x.trials, x.bound, x.seed, x.confidently_wrong, x.wilson95[0], x.wilson95[1], x.wrong_rate_per_hour, x.flagged, x.ambiguous
        )));
    }
    b.push(Block::List(r.assumptions.clone()));
    Some(Section {
        title: "Rates".into(),
        blocks: b,
    })
}

/// Most windows listed one per row in the Windows section.
const WINDOW_ROWS: usize = 60;

/// The windows every figure covers: the assumption, the worst window, the
/// start-up figure beside it, the monitor's schedule, kappa per window.
fn windows_section(j: &EvidenceJson, has: &dyn Fn(&str) -> bool) -> Section {
    use crate::unroll::windows::Alignment;
    let w = &j.windows;
    let mut b = vec![Block::P(format!("Assumption: {}", w.assumption))];
    let words = |what: &str, x: &super::json::WindowsJson| {
        let mut s = format!(
            "{what}: kappa {} in the worst of {} window{} (offset {} s)",
            x.worst.kappa,
            x.count,
            if x.count == 1 { "" } else { "s" },
            fmt_num(x.worst.offset_s)
        );
        if x.start_kappa != x.worst.kappa {
            s += &format!(
                "; the start-up window [0, W) alone would give {}",
                x.start_kappa
            );
        }
        s + "."
    };
    let mut lines = Vec::new();
    if let Some(h) = w.full.as_ref().and_then(|f| f.hyperperiod_s) {
        lines.push(format!(
            "The schedule repeats every {} s (the hyperperiod); a window's graph changes only where an execution enters or leaves it, so the windows listed are every distinct one.",
            fmt_num(h)
        ));
    }
    if let Some(f) = &w.full {
        lines.push(words("Every candidate test", f));
    }
    if let Some(d) = &w.design {
        lines.push(words("The chosen design", d));
    }
    match w.full.as_ref().and_then(|f| f.monitor.as_ref()) {
        Some(m) => {
            let mut s = match m.phase_s {
                Some(p) => format!(
                    "The monitor evaluates at {} Hz with phase {} s, each time on [t - W, t): {} evaluation{} before its schedule repeats every {} s.",
                    fmt_num(m.rate_hz),
                    fmt_num(p),
                    m.evaluations_per_cycle,
                    if m.evaluations_per_cycle == 1 { "" } else { "s" },
                    fmt_num(m.cycle_s)
                ),
                None => format!(
                    "The monitor evaluates at {} Hz with no fixed phase, so every window counts.",
                    fmt_num(m.rate_hz)
                ),
            };
            if let Some(bp) = &m.best_phase {
                s += &format!(
                    " The phase {} s (jitter up to {} s either way keeps it; phases repeat every {} s) gives kappa {} for the candidates.",
                    fmt_num(bp.phase_s),
                    fmt_num(bp.tolerance_s),
                    fmt_num(bp.modulo_s),
                    bp.kappa
                );
            }
            lines.push(s);
        }
        None if w.alignment == Alignment::Start => lines.push(
            "These figures are for the start-up window alone (--alignment start): the kappa per window below is what a running monitor gets.".into(),
        ),
        None => lines.push(
            "The spec gives no monitor schedule, so every window counts: the figures hold for a monitor evaluating at any instant.".into(),
        ),
    }
    for (what, x) in [
        ("every candidate test", &w.full),
        ("the chosen design", &w.design),
    ] {
        if let Some(j) = x.as_ref().and_then(|x| x.jitter.as_ref()) {
            let list: Vec<String> = j
                .coinciding
                .iter()
                .take(8)
                .map(|c| format!("{} tests {} at {} s", c.tester, c.tested, fmt_num(c.time_s)))
                .collect();
            lines.push(format!(
                "Warning: with {what}, kappa rests on executions of different modules that run at exactly the same instant: shifting the module phases by at most {} s gives kappa {}. Real schedules jitter; keep executions apart or use tests that do not pair coinciding executions. Coinciding in the worst window: {}{}.",
                fmt_num(j.shift_s),
                j.kappa,
                list.join(", "),
                if j.coinciding.len() > 8 {
                    format!(", ... ({} in all)", j.coinciding.len())
                } else {
                    String::new()
                }
            ));
        }
    }
    b.extend(lines.into_iter().map(Block::P));
    if has("kappa_per_window") {
        b.push(Block::Plot("kappa_per_window".into()));
    }
    if let Some(f) = &w.full {
        let mut t = vec![vec![
            "window start s (s)".to_string(),
            "executions".into(),
            "test instances".into(),
            "kappa, every candidate".into(),
            "kappa, design".into(),
        ]];
        for (i, r) in f.per_window.iter().enumerate().take(WINDOW_ROWS) {
            let design = w
                .design
                .as_ref()
                .and_then(|d| d.per_window.get(i))
                .map_or("-".into(), |x| x.kappa.to_string());
            t.push(vec![
                fmt_num(r.offset_s),
                r.nodes.to_string(),
                r.edges.to_string(),
                r.kappa.to_string(),
                design,
            ]);
        }
        b.push(Block::T(Table(t)));
        if f.per_window.len() > WINDOW_ROWS {
            b.push(Block::P(format!(
                "The first {WINDOW_ROWS} of {} windows; report.json lists every one.",
                f.per_window.len()
            )));
        }
    }
    Section {
        title: "Windows".into(),
        blocks: b,
    }
}

fn design_section(j: &EvidenceJson) -> Section {
    let d = &j.design;
    let mut b = vec![Block::P(format!(
        "Status: {}. Target kappa {}, design kappa {} (recomputed by the kappa engine). Total cost {}, LP lower bound {}. \
         The row-generation MILP needed {} round{} and {} distinguishability cut{}.",
        d.status.as_str(),
        d.target_kappa,
        d.kappa.map_or("-".into(), |k| k.to_string()),
        d.cost.map_or("-".into(), fmt_num),
        d.lp_bound.map_or("-".into(), fmt_num),
        d.rounds,
        if d.rounds == 1 { "" } else { "s" },
        d.cuts,
        if d.cuts == 1 { "" } else { "s" }
    ))];
    if let Some(m) = &d.milp {
        b.push(Block::P(format!(
            "HiGHS on the last round: {} \
             (as HiGHS reports them; run with relative gap tolerance 0 and absolute 1e-9). The best bound is a lower bound on \
             every design reaching the target, within HiGHS's tolerances: the last round's rows are valid for all of them.",
            m.words()
        )));
    }
    let mut t = vec![vec![
        "selected test".to_string(),
        "kind".into(),
        "cost".into(),
        "required".into(),
    ]];
    for x in &d.selected_tests {
        t.push(vec![
            x.name.clone(),
            x.kind.clone().unwrap_or_else(|| "-".into()),
            fmt_num(x.cost),
            if x.required {
                "yes".into()
            } else {
                String::new()
            },
        ]);
    }
    b.push(Block::T(Table(t)));
    Section {
        title: "The chosen design".into(),
        blocks: b,
    }
}

/// Local diagnosability per module: where the design is weak, and what
/// would lift it.
fn weak_spots_section(j: &EvidenceJson, has: &dyn Fn(&str) -> bool) -> Option<Section> {
    let w = &j.design.weak_spots;
    let first = w.first()?;
    let k = j.design.kappa.unwrap_or(0);
    let limiting: Vec<&str> = w
        .iter()
        .filter(|x| x.kappa == first.kappa)
        .map(|x| x.module.as_str())
        .collect();
    let mut b = vec![Block::P(format!(
        "kappa_M is the local diagnosability of a module: with at most kappa_M faulty executions, every execution of \
         the module is diagnosed right, whatever the rest of the design allows. The design's kappa ({k}) is the least \
         of them; {} limit{} it at {}. For each module the table names the execution and the set of executions that \
         limit it, and the candidate tests outside the design that would add a tester to that set: raising kappa_M \
         needs at least one of them (otherwise that set keeps limiting it), though one may not be enough when other \
         sets limit the module as tightly; the planner decides which are worth their cost.",
        limiting.join(", "),
        if limiting.len() == 1 { "s" } else { "" },
        first.kappa
    ))];
    if has("weak_spots") {
        b.push(Block::Plot("weak_spots".into()));
    }
    let mut t = vec![vec![
        "module".to_string(),
        "kappa_M".into(),
        "limited at".into(),
        "limiting set".into(),
        "candidate tests that would lift it".into(),
    ]];
    for x in w {
        t.push(vec![
            x.module.clone(),
            x.kappa.to_string(),
            x.limited_at.clone(),
            x.witness.join(", "),
            if x.lifting_tests.is_empty() {
                "none among the candidates".into()
            } else {
                x.lifting_tests.join(", ")
            },
        ]);
    }
    b.push(Block::T(Table(t)));
    Some(Section {
        title: "Weak spots: local diagnosability per module".into(),
        blocks: b,
    })
}

/// Cost against kappa.
fn pareto_section(j: &EvidenceJson, has: &dyn Fn(&str) -> bool) -> Option<Section> {
    if j.pareto.is_empty() {
        return None;
    }
    let mut b = vec![Block::P("The minimum cost of a design for every reachable kappa, each proven optimal, with the LP lower bound.".into())];
    if has("pareto") {
        b.push(Block::Plot("pareto".into()));
    }
    let mut t = vec![vec![
        "kappa".to_string(),
        "minimum cost".into(),
        "LP bound".into(),
        "tests".into(),
    ]];
    if j.robust_pareto.is_some() {
        t[0].push("robust: minimum cost".into());
        t[0].push("robust: tests".into());
    }
    for p in &j.pareto {
        let mut row = vec![
            p.kappa.to_string(),
            fmt_num(p.cost),
            fmt_num(p.lp_bound),
            p.tests.to_string(),
        ];
        if let Some(r) = &j.robust_pareto {
            match r.iter().find(|q| q.kappa == p.kappa) {
                Some(q) => {
                    row.push(fmt_num(q.cost));
                    row.push(q.tests.to_string());
                }
                None => {
                    row.push("unreachable".into());
                    row.push("-".into());
                }
            }
        }
        t.push(row);
    }
    b.push(Block::T(Table(t)));
    match &j.robust_pareto {
        Some(_) => b.push(Block::P(
            "Robust designs stay K-diagnosable after losing any one of their tests (a sensor link down, a check \
             disabled); each is proven optimal by row generation with the lost-test cuts and checked by recomputing \
             kappa without each of its tests. \"unreachable\": no subset of the candidates is that robust."
                .into(),
        )),
        None => b.push(Block::P(format!(
            "The robust curve (designs that survive the loss of any one test) is left out: the spec has more than {} \
             candidate tests; plan one target with `--target-kappa K --robust` instead.",
            crate::analysis::ROBUST_PARETO_MAX_TESTS
        ))),
    }
    Some(Section {
        title: "Cost against kappa".into(),
        blocks: b,
    })
}

/// What the loss of one test of the design costs.
fn lost_tests_section(j: &EvidenceJson) -> Option<Section> {
    let lost = &j.design.lost_tests;
    let k = j.design.kappa?;
    if lost.is_empty() {
        return None;
    }
    let critical: Vec<&str> = lost
        .iter()
        .filter(|l| l.kappa_without < k)
        .map(|l| l.name.as_str())
        .collect();
    let worst = lost.iter().map(|l| l.kappa_without).min().unwrap_or(k);
    let words = if critical.is_empty() {
        format!("Losing any single test of the design keeps kappa at {k}.")
    } else if critical.len() == lost.len() {
        format!(
            "Losing any one of the design's tests lowers its kappa (to {worst} at worst): every test is needed. \
             A design that must survive such a loss is what `--robust` plans."
        )
    } else {
        format!(
            "Losing any one of {} lowers the design's kappa (to {worst} at worst); every other test can be lost \
             without changing it. A design that must survive such a loss is what `--robust` plans.",
            critical.join(", ")
        )
    };
    let mut t = vec![vec![
        "test of the design".to_string(),
        "kappa without it".into(),
    ]];
    for l in lost {
        t.push(vec![l.name.clone(), l.kappa_without.to_string()]);
    }
    Some(Section {
        title: "Losing a test".into(),
        blocks: vec![Block::P(words), Block::T(Table(t))],
    })
}

/// Validation on synthetic syndromes.
fn validation_section(j: &EvidenceJson, has: &dyn Fn(&str) -> bool) -> Option<Section> {
    let v = j.validation.as_ref()?;
    let mut b = vec![Block::P(format!(
            "The chosen design was checked on synthetic syndromes (seed {}, {} per fault count), with the identifier's \
             bound T set to the design's kappa ({}), as a deployed monitor would use it. Within the bound, fault sets of \
             0 to {} executions were drawn at random, fault-free testers truthful and faulty testers lying at random. \
             Result: {}.",
            v.seed,
            v.trials,
            v.bound,
            v.design_kappa,
            if v.passed { "every syndrome with at most kappa faults was identified exactly" } else { "FAILED: some syndrome within kappa was not identified exactly" }
        ))];
    b.push(Block::P("Within the bound (random adversary):".into()));
    if has("identification_within") {
        b.push(Block::Plot("identification_within".into()));
    }
    b.push(Block::T(sim_table(&v.within)));
    if !v.beyond.is_empty() {
        b.push(Block::P(format!(
                "Beyond kappa, view 1: T stays at kappa = {k} while more than {k} executions are faulty, so the \
                 monitor's assumption is violated. The adversary is the exact worst case: for each sampled fault set \
                 it decides whether another set of at most {k} executions is told apart by no test (`partner found`), \
                 and if so the faulty testers report what that set would produce. `exceeds bound` and `ambiguous` mean \
                 the monitor noticed it could not answer; `wrong` counts syndromes it identified confidently as the \
                 wrong set. These rows measure, they do not pass or fail.",
                k = v.design_kappa
            )));
        if has("identification_beyond_kappa") {
            b.push(Block::Plot("identification_beyond_kappa".into()));
        }
        b.push(Block::T(sim_table(&v.beyond)));
    }
    if !v.beyond_at_fault_count.is_empty() {
        b.push(Block::P(
            "Beyond kappa, view 2: T raised to the fault count, so the assumption holds and the identifier, being \
             sound, is never wrong. `exact` is the share of fault sets identified whatever the faulty testers \
             report (no indistinguishable partner of at most T executions exists); `ambiguous` is the share where \
             the monitor must decline to decide, which equals `partner found`."
                .into(),
        ));
        if has("identification_beyond_faults") {
            b.push(Block::Plot("identification_beyond_faults".into()));
        }
        b.push(Block::T(sim_table(&v.beyond_at_fault_count)));
    }
    if has("identification_time") {
        b.push(Block::Plot("identification_time".into()));
    }
    Some(Section {
        title: "Validation on synthetic syndromes".into(),
        blocks: b,
    })
}

/// How to reproduce the report.
fn reproducibility_section(j: &EvidenceJson) -> Section {
    let r = &j.reproducibility;
    let mut t = vec![vec!["item".to_string(), "value".into()]];
    t.push(vec![
        "tool".into(),
        format!("persys-plan {}", r.tool_version),
    ]);
    t.push(vec!["spec".into(), r.spec_path.clone()]);
    t.push(vec!["spec SHA-256".into(), r.spec_sha256.clone()]);
    t.push(vec!["command line".into(), r.command_line.join(" ")]);
    t.push(vec!["seed".into(), r.seed.to_string()]);
    t.push(vec!["MILP solver".into(), r.solver.clone()]);
    t.push(vec!["solver versions".into(), r.solver_versions.clone()]);
    t.push(vec!["git commit".into(), r.git_commit.clone()]);
    t.push(vec!["compiler".into(), r.rustc.clone()]);
    t.push(vec!["platform".into(), r.platform.clone()]);
    for st in &r.timings {
        t.push(vec![st.step.clone(), format!("{:.3}", st.seconds)]);
    }
    Section {
        title: "Reproducibility".into(),
        blocks: vec![
            Block::P("Rerunning the command line on a spec with this SHA-256 reproduces every number above except the timings.".into()),
            Block::T(Table(t)),
        ],
    }
}

/// The report as Markdown; plots (`(file stem, title)`) are referenced as
/// the PNG files next to it.
pub fn markdown(j: &EvidenceJson, charts: &[(String, String)]) -> String {
    let names: Vec<String> = charts.iter().map(|(n, _)| n.clone()).collect();
    let mut s = format!(
        "# Diagnosability evidence: {}\n\n{}\n\n",
        j.system.name,
        summary(j)
    );
    for sec in sections(j, &names) {
        let _ = writeln!(s, "## {}\n", sec.title);
        for b in sec.blocks {
            match b {
                Block::P(p) => {
                    let _ = writeln!(s, "{p}\n");
                }
                Block::T(t) => {
                    let _ = writeln!(s, "{}", t.md());
                }
                Block::Code(c) => {
                    // A fence longer than any backtick run in the text.
                    let fence = "`".repeat(longest_backtick_run(&c).max(2) + 1);
                    let _ = writeln!(s, "{fence}yaml\n{}\n{fence}\n", c.trim_end());
                }
                Block::List(items) => {
                    for i in items {
                        let _ = writeln!(s, "- {i}");
                    }
                    s.push('\n');
                }
                Block::Plot(n) => {
                    let title = charts
                        .iter()
                        .find(|(c, _)| *c == n)
                        .map_or(n.clone(), |(_, t)| t.clone());
                    // The module drawing has no PNG; every chart has one.
                    let ext = if n == "architecture" { "svg" } else { "png" };
                    let _ = writeln!(s, "![{title}]({n}.{ext})\n");
                    let c = caption(&n, j.design.kappa.is_some());
                    if !c.is_empty() {
                        let _ = writeln!(s, "*{c}*\n");
                    }
                }
            }
        }
    }
    s
}

/// What to read from each chart, one sentence under it; `has_design`
/// says whether a design reached the target (the module drawing then
/// tells its tests from the others).
fn caption(chart: &str, has_design: bool) -> &'static str {
    match chart {
        "architecture" if !has_design => "Boxes are modules with their rate and fault kind, arrows the candidate tests (both heads: a symmetric comparison), every one drawn alike: no design reaches the target. The drawing opens at full size from architecture.svg beside this report.",
        "architecture" => "Boxes are modules with their rate and fault kind, arrows the candidate tests (both heads: a symmetric comparison); bold arrows are the design's tests, grey dashed ones are left out, and red boxes (when some module is stronger than others) are the weakest modules, which set the design's kappa. The drawing opens at full size from architecture.svg beside this report.",
        "kappa_per_window" => "Read the lowest step: it is the kappa a running monitor can rely on; a step below the design's start-up figure is a window the start-up analysis misses.",
        "decision_delays" => "Each module's worst detection and identification delay beside its FTTI: a marker above its budget is a module that misses its deadline.",
        "rates_per_hour" => "Pick the bound K where the curve falls below the target rate: planning for that kappa meets the rate under the stated independence assumption.",
        "kappa_vs_window" => "kappa grows with the window until every module has enough executions tested; the flat end is what lengthening the window can no longer buy.",
        "weak_spots" => "The leftmost bar holds the weakest modules: they set the design's kappa, and the table names the tests that would lift them.",
        "pareto" => "Each step up in kappa costs the gap between neighbouring points; the LP bound below shows how far from it an optimal design can be.",
        "identification_within" => "Within kappa every syndrome must be identified exactly and none wrongly: a bar below 100 % exact or above 0 % wrong is a bug in the tool.",
        "identification_beyond_kappa" => "Beyond kappa with T = kappa the monitor's assumption is violated: the red bar is how often it then answers confidently and wrongly.",
        "identification_beyond_faults" => "With T raised to the fault count the identifier is sound: the flagged bar is how often the monitor must decline to decide.",
        "identification_time" => "The median time per identification against the graph's size: the cost a monitor pays per evaluated window.",
        _ => "",
    }
}

const CSS: &str = "body{font-family:-apple-system,'Segoe UI',Helvetica,Arial,sans-serif;max-width:1040px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{border-bottom:3px solid #1f77b4;padding-bottom:.3em}h2{margin-top:2em;border-bottom:1px solid #ddd;padding-bottom:.2em}\
.summary{background:#eef5fb;border-left:5px solid #1f77b4;padding:.8em 1em;font-size:1.05em}\
table{border-collapse:collapse;margin:1em 0;font-size:.92em;display:block;max-width:100%;overflow-x:auto}th,td{border:1px solid #ccc;padding:.3em .6em;text-align:left;vertical-align:top}\
th{background:#f3f3f3}tr:nth-child(even) td{background:#fafafa}.plot{margin:1em 0}.plot svg{max-width:100%;height:auto;border:1px solid #eee}\
figcaption{font-size:.9em;color:#444;margin-top:.3em}.wide{overflow-x:auto}.wide svg{max-width:none}\
pre{white-space:pre-wrap;overflow-wrap:anywhere;overflow-x:auto;background:#f7f7f7;border:1px solid #e3e3e3;padding:.6em;font-size:.88em}\
@media print{body{max-width:none;margin:0;font-size:10pt}table{display:table;font-size:8.5pt}table,figure,pre,tr{break-inside:avoid;page-break-inside:avoid}h2{break-after:avoid;page-break-after:avoid}.plot svg,.wide svg{max-width:100%;height:auto}}";

/// The report as one self-contained HTML page with inline CSS and SVG.
pub fn html(j: &EvidenceJson, svgs: &[(String, String, String)]) -> String {
    let names: Vec<String> = svgs.iter().map(|(n, _, _)| n.clone()).collect();
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Diagnosability evidence: {}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>Diagnosability evidence: {}</h1>\n<p class=\"summary\">{}</p>\n",
        esc(&j.system.name),
        esc(&j.system.name),
        esc(&summary(j))
    );
    for sec in sections(j, &names) {
        let _ = writeln!(s, "<h2>{}</h2>", esc(&sec.title));
        for b in sec.blocks {
            match b {
                Block::P(p) => {
                    let _ = writeln!(s, "<p>{}</p>", esc(&p));
                }
                Block::T(t) => s.push_str(&t.html()),
                Block::Code(c) => {
                    let _ = writeln!(s, "<pre><code>{}</code></pre>", esc(&c));
                }
                Block::List(items) => {
                    s.push_str("<ul>");
                    for i in items {
                        let _ = write!(s, "<li>{}</li>", esc(&i));
                    }
                    s.push_str("</ul>\n");
                }
                Block::Plot(n) => {
                    if let Some((_, title, svg)) = svgs.iter().find(|(c, _, _)| *c == n) {
                        let body = svg.find("<svg").map_or(svg.as_str(), |p| &svg[p..]);
                        let _ = writeln!(
                            s,
                            "<figure class=\"{}\" aria-label=\"{}\">{body}<figcaption>{}</figcaption></figure>",
                            // The module drawing keeps its size (and
                            // scrolls): shrunk to the page its labels
                            // would be unreadable.
                            if n == "architecture" { "plot wide" } else { "plot" },
                            esc(title),
                            esc(caption(&n, j.design.kappa.is_some()))
                        );
                    }
                }
            }
        }
    }
    s.push_str("</body>\n</html>\n");
    s
}
