//! Terminal renderings. Each takes a finished value (or the JSON document
//! built from it, so text and JSON cannot disagree) and lays it out.

use std::fmt::Write;

use super::format::{fmt_num, set_text, share};
use super::json::{syndrome_bits, CheckJson, IdentifyJson, ParetoJson, SweepJson, VerifyJson};
use crate::analysis::{Criticality, LocalReport, SimulationRun, SteadyState, Validation};
use crate::graph::{DiagGraph, NodeId};
use crate::identify::IdentStatus;
use crate::kappa::{KappaAnswer, Witness};
use crate::plan::{BudgetOutcome, PlanOutcome, PlanResult, PlanStatus, SolverChoice};
use crate::simulate::SimReport;
use crate::spec::Spec;
use crate::unroll::windows::Alignment;
use crate::unroll::UnrolledGraph;

/// Human-readable kappa report.
/// `kappa`'s answer; `windows` (what the windows say, from
/// [`windows_text`]) follows the graph's size.
pub fn kappa_text(
    g: &DiagGraph,
    r: &KappaAnswer,
    show_syndrome: bool,
    windows: &str,
    model: crate::spec::FaultModel,
) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let b = r.bounds();
    let (one, many) = super::format::fault_unit(model);
    match r.exact() {
        Some(k) => {
            let _ = writeln!(
                s,
                "kappa = {k}, exact (method {}); the quick bounds from degrees alone give {} to {}",
                r.method().as_str(),
                b.lower,
                b.upper
            );
            let _ = writeln!(
                s,
                "any {k} simultaneous faulty {} can be detected and uniquely identified",
                if k == 1 { one } else { many }
            );
        }
        None => {
            let _ = writeln!(
                s,
                "kappa in [{}, {}]  (method bounds; use --method flow for the exact value)",
                b.lower, b.upper
            );
        }
    }
    let _ = writeln!(
        s,
        "graph: {} nodes, {} edges",
        g.node_count(),
        g.edge_count()
    );
    s += windows;
    if let (Some(w), Some(k)) = (r.witness(), r.exact()) {
        let _ = writeln!(
            s,
            "certificate: these two fault sets produce a common syndrome, so kappa < {}:",
            k + 1
        );
        let _ = writeln!(s, "  F1 = {}", set_text(g, w.f1(), 24));
        let _ = writeln!(s, "  F2 = {}", set_text(g, w.f2(), 24));
        let value = w.value();
        if w.boundary().is_empty() {
            let _ = writeln!(
                s,
                "limited by S = {}: nothing outside S tests it (ceil({}/2) = {})",
                set_text(g, w.set(), 12),
                w.set().len(),
                value
            );
        } else {
            let _ = writeln!(
                s,
                "limited by S = {}: its only testers outside S are {} (ceil({}/2) + {} = {})",
                set_text(g, w.set(), 12),
                set_text(g, w.boundary(), 12),
                w.set().len(),
                w.boundary().len(),
                value
            );
        }
        if show_syndrome {
            let _ = writeln!(s, "common syndrome (TESTER TESTED OUTCOME):");
            for b in syndrome_bits(g, &w.common_syndrome(g)) {
                let _ = writeln!(s, "{} {} {}", b.tester, b.tested, b.outcome);
            }
        }
    }
    s
}

/// The `check` summary of a spec.
pub fn check_text(doc: &CheckJson, spec: &Spec) -> String {
    let sys = &doc.system;
    let mut s = String::new();
    let _ = writeln!(s, "ok: spec `{}`", sys.name);
    if let Some(d) = spec.description() {
        let _ = writeln!(s, "  {}", d.trim());
    }
    match sys.window_s {
        Some(w) => {
            let _ = writeln!(s, "window: {} = {} s", spec.window(), w);
        }
        None => {
            let _ = writeln!(s, "window: none (every module is static)");
        }
    }
    let _ = writeln!(s, "\nmodules ({}):", sys.modules.len());
    let w = sys
        .modules
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(4)
        .max(6);
    let _ = writeln!(
        s,
        "  {:<w$}  {:>9}  {:>8}  {:>10}  fault",
        "module", "rate_hz", "phase_s", "executions"
    );
    for m in &sys.modules {
        let rate = m.rate_hz.map_or("static".to_string(), |r| format!("{r}"));
        let _ = writeln!(
            s,
            "  {:<w$}  {:>9}  {:>8}  {:>10}  {}",
            m.name,
            rate,
            m.phase_s,
            m.executions,
            m.fault.as_str()
        );
    }
    let _ = writeln!(s, "\ncandidate tests ({}):", sys.tests.len());
    let w = sys
        .tests
        .iter()
        .map(|t| t.name.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let mw = sys
        .tests
        .iter()
        .map(|t| t.modules_text().chars().count())
        .max()
        .unwrap_or(7)
        .max(7);
    let _ = writeln!(
        s,
        "  {:<w$}  {:<19}  {:<mw$}  {:>3}  {:>8}  {:>5}",
        "test", "kind", "modules", "lag", "cost", "edges"
    );
    for t in &sys.tests {
        let req = match (t.required, t.instances_at) {
            (true, crate::spec::Instances::Tester) => " (required; instances at the tester)",
            (true, _) => " (required)",
            (false, crate::spec::Instances::Tester) => " (instances at the tester)",
            _ => "",
        };
        let _ = writeln!(
            s,
            "  {:<w$}  {:<19}  {:<mw$}  {:>3}  {:>8}  {:>5}{req}",
            t.name,
            t.kind.as_deref().unwrap_or("-"),
            t.modules_text(),
            t.lag,
            fmt_num(t.cost),
            t.instances
        );
    }
    let _ = writeln!(
        s,
        "\nunrolled graph: {} nodes, {} edges",
        sys.nodes, sys.edges
    );
    if let Some(orders) = &doc.between_orders {
        let _ = writeln!(
            s,
            "\nsymmetric comparisons between modules of different rates: instances sit on the second module's executions, so the order inside `between` can change them (start-up window):"
        );
        let w = orders
            .iter()
            .map(|o| o.test.len())
            .max()
            .unwrap_or(4)
            .max(4);
        let _ = writeln!(
            s,
            "  {:<w$}  {:<34}  {:>10}  {:>7}",
            "test", "between", "as written", "swapped"
        );
        for o in orders {
            let _ = writeln!(
                s,
                "  {:<w$}  {:<34}  {:>10}  {:>7}{}",
                o.test,
                format!("[{}, {}]", o.between[0], o.between[1]),
                o.instances_as_written,
                o.instances_swapped,
                if o.instances_as_written == o.instances_swapped {
                    ""
                } else {
                    "  <- the order changes the instances"
                }
            );
        }
    }
    if !doc.warnings.is_empty() {
        let _ = writeln!(s, "\nwarnings ({}):", doc.warnings.len());
        for w in &doc.warnings {
            let _ = writeln!(s, "  {w}");
        }
    }
    s
}

/// Local diagnosability: modules weakest first, then the executions that
/// limit them; without modules, every node's `kappa_v`. Written to `out`
/// as it is laid out (without modules, a line per node).
pub fn write_local_text(out: &mut impl Write, g: &DiagGraph, r: &LocalReport) -> std::fmt::Result {
    if !r.modules.is_empty() {
        writeln!(
            out,
            "local diagnosability per module (kappa_M: with at most kappa_M faults, every execution of the module is always diagnosed right):"
        )?;
        let w = r
            .modules
            .iter()
            .map(|m| m.module.len())
            .max()
            .unwrap_or(6)
            .max(6);
        for m in &r.modules {
            writeln!(
                out,
                "  {:<w$}  kappa_M = {:>3}   limited at {} by S = {{{}}}",
                m.module,
                m.kappa,
                g.name(m.node),
                super::format::names(g, &m.witness).join(", ")
            )?;
        }
    } else {
        writeln!(out, "local diagnosability per node (kappa_v):")?;
        for (v, l) in g.node_ids().zip(&r.nodes) {
            writeln!(out, "  {:<12}  kappa_v = {:>3}", g.name(v), l.kappa)?;
        }
    }
    Ok(())
}

/// What losing a test or an outcome costs.
pub fn critical_text(c: &Criticality) -> String {
    let mut s = String::new();
    match c.kappa_one_test_lost {
        Some(k) => {
            let _ = writeln!(s, "kappa with any one test lost: {k} (kappa {})", c.kappa);
        }
        None => {
            let _ = writeln!(s, "kappa with any one test lost: no tests (an edge list)");
        }
    }
    if c.critical_tests.is_empty() {
        let _ = writeln!(
            s,
            "critical tests: none (losing any single test keeps kappa {})",
            c.kappa
        );
    } else {
        let _ = writeln!(
            s,
            "critical tests ({}): losing one of them lowers kappa:",
            c.critical_tests.len()
        );
        for (name, k) in &c.critical_tests {
            let _ = writeln!(s, "  {name}  (kappa without it: {k})");
        }
    }
    match (c.kappa_one_outcome_missing, &c.critical_outcome_pairs) {
        (Some(k), Some(pairs)) => {
            let n = pairs.len();
            let _ = writeln!(
                s,
                "kappa with any one outcome missing: {k} ({n} outcome{} whose loss lowers kappa{})",
                if n == 1 { "" } else { "s" },
                if n > 0 { ", tester -> tested" } else { "" }
            );
            const SHOWN: usize = 20;
            for (a, b) in pairs.iter().take(SHOWN) {
                let _ = writeln!(s, "  {a} -> {b}");
            }
            if n > SHOWN {
                let _ = writeln!(s, "  ... and {} more (all of them in --json)", n - SHOWN);
            }
        }
        _ => {
            let _ = writeln!(
                s,
                "kappa with any one outcome missing: not computed (more than {} edges; each outcome costs a search)",
                crate::analysis::CRITICAL_MAX_EDGES
            );
        }
    }
    s
}

/// What kappa counts at a granularity other than executions.
pub fn fault_model_note(model: crate::spec::FaultModel) -> String {
    format!(
        "fault model: {model}: a persistent module's executions fail together and count as one fault (its node is the module's name); kappa counts such faults\n"
    )
}

/// The `unroll` edge list of a spec, each edge with its tests, written to
/// `w` as it is laid out: a million-execution window's list is hundreds of
/// megabytes, never held whole.
pub fn write_unroll_text(w: &mut impl Write, spec: &Spec, u: &UnrolledGraph) -> std::fmt::Result {
    let g = u.graph();
    writeln!(
        w,
        "{}: {} nodes, {} edges",
        spec.name(),
        g.node_count(),
        g.edge_count()
    )?;
    // In pieces: `write!` would run the formatting machinery for each of
    // millions of edges.
    for (e, &(a, b)) in g.edges().iter().enumerate() {
        w.write_str(g.name(NodeId(a)))?;
        w.write_char(' ')?;
        w.write_str(g.name(NodeId(b)))?;
        w.write_str("  # ")?;
        for (i, &t) in u.edge_tests(e).iter().enumerate() {
            if i > 0 {
                w.write_str(", ")?;
            }
            w.write_str(spec.test(t).name())?;
        }
        w.write_char('\n')?;
    }
    Ok(())
}

/// The window sweep table.
pub fn sweep_text(doc: &SweepJson) -> String {
    let mut s = format!(
        "kappa of `{}` against window length (method {})\n",
        doc.name, doc.method
    );
    let _ = writeln!(
        s,
        "{:>6}  {:>10}  {:>8}  {:>9}  {:>6}  {:>9}",
        "steps", "window_s", "nodes", "edges", "kappa", "bounds"
    );
    for r in &doc.sweep {
        let _ = writeln!(
            s,
            "{:>6}  {:>10}  {:>8}  {:>9}  {:>6}  {:>9}",
            r.steps,
            r.window_s.map_or("-".into(), |w| w.to_string()),
            r.nodes,
            r.edges,
            r.kappa.map_or("?".into(), |k| k.to_string()),
            format!("[{}, {}]", r.lower_bound, r.upper_bound)
        );
    }
    s
}

fn witness_lines(s: &mut String, g: &DiagGraph, w: &Witness, indent: &str, max: usize) {
    let _ = writeln!(s, "{indent}F1 = {}", set_text(g, w.f1(), max));
    let _ = writeln!(s, "{indent}F2 = {}", set_text(g, w.f2(), max));
}

/// What the windows say, in words: over how many windows the figure holds,
/// its worst window and the start-up window beside it, or, for an answer
/// about the start-up window alone, what every window gives.
pub fn windows_text(s: &SteadyState, what: &str, answer: Alignment) -> String {
    let k = s.kappa();
    let n = s.per_window.len();
    let worst = s.worst_window();
    let plural = if n == 1 { "" } else { "s" };
    let period = s.hyperperiod_s.map_or_else(
        || "a schedule of static modules".to_string(),
        |h| format!("the {h} s hyperperiod"),
    );
    let at = fmt_num(worst.offset_s);
    let mut line = match (answer, s.monitor) {
        (Alignment::Start, _) => format!(
            "windows: this is the start-up window [0, W) alone, where every module starts at its phase; a running monitor evaluates {n} distinct window{plural} of {period}, where {what} kappa is {k} (worst at offset {at} s)"
        ),
        (Alignment::Monitor, Some(m)) if m.phase_s.is_some() => format!(
            "windows: {what} kappa {k} in every one of the {n} window{plural} [t - W, t) a {} Hz monitor with phase {} s evaluates ({} evaluation{} per {} s before its schedule repeats; worst at offset {at} s)",
            fmt_num(m.rate_hz),
            fmt_num(m.phase_s.unwrap_or(0.0)),
            m.evaluations_per_cycle,
            if m.evaluations_per_cycle == 1 { "" } else { "s" },
            fmt_num(m.cycle_s)
        ),
        (Alignment::Monitor, Some(_)) => format!(
            "windows: the monitor's phase is not fixed, so any window may be evaluated: {what} kappa {k} in every one of {n} window{plural} of {period} (worst at offset {at} s)"
        ),
        _ if n == 1 => format!(
            "windows: {what} kappa {k} in the one distinct window of {period} (every start gives the same graph)"
        ),
        _ => format!(
            "windows: {what} kappa {k} in every one of {n} window{plural} of {period} (worst at offset {at} s)"
        ),
    };
    if answer != Alignment::Start && s.start_kappa() != k {
        line += &format!("; the start-up window alone: {}", s.start_kappa());
    }
    if s.empty_windows > 0 {
        line += &format!(
            "; {} more window{} hold no execution and constrain nothing",
            s.empty_windows,
            if s.empty_windows == 1 { "" } else { "s" }
        );
    }
    if let Some(j) = &s.jitter {
        let list: Vec<String> = j
            .coinciding
            .iter()
            .take(6)
            .map(|(a, b, t)| format!("{a} tests {b} at {} s", fmt_num(*t)))
            .collect();
        line += &format!(
            "\nwarning: {what} kappa {k} rests on executions of different modules that run at exactly the same instant: shifting the module phases by at most {} s gives {}{}; real schedules jitter, so plan with phases that keep executions apart or with tests that do not pair coinciding executions",
            fmt_num(j.shift_s),
            j.kappa,
            if list.is_empty() {
                String::new()
            } else {
                format!(
                    " (coinciding in the worst window: {}{})",
                    list.join(", "),
                    if j.coinciding.len() > 6 {
                        format!(", ... {} in all", j.coinciding.len())
                    } else {
                        String::new()
                    }
                )
            }
        );
    }
    if let (Alignment::Monitor, Some(m)) = (answer, s.monitor) {
        if m.phase_s.is_none() {
            line += &match s.best_phase {
                Some(b) => {
                    let mut l = format!(
                        "\nbest monitor phase: a {} Hz monitor with `phase_s: {}` evaluates windows where {what} kappa is {} (timing jitter up to {} s either way keeps it; phases repeat every {} s)",
                        fmt_num(m.rate_hz),
                        fmt_num(b.phase_s),
                        b.kappa,
                        fmt_num((b.tolerance_s * 1e9).floor() / 1e9),
                        fmt_num(b.modulo_s)
                    );
                    if b.kappa > k {
                        l += "; set it in the spec's `monitor:` block to plan for those windows alone";
                    }
                    l
                }
                None => "\nbest monitor phase: not computed (too many phases to try)".to_string(),
            };
        }
    }
    if k < s.start_kappa() {
        let advice = match answer {
            Alignment::Start => {
                "; use --alignment every for the figure a running monitor can rely on"
            }
            _ => "",
        };
        line += &format!(
            "\nwarning: {what} kappa {} holds in the start-up window but not in every window (the window at offset {at} s has {k}: {}){advice}",
            s.start_kappa(),
            limiting_words(worst)
        );
    }
    line + "\n"
}

/// Which executions limit a window's kappa, and what would help.
fn limiting_words(w: &crate::analysis::WindowKappa) -> String {
    let list = |v: &[String]| {
        if v.is_empty() {
            "nothing".to_string()
        } else if v.len() > 6 {
            format!("{}, ... ({} in all)", v[..6].join(", "), v.len())
        } else {
            v.join(", ")
        }
    };
    let who = if w.boundary.is_empty() {
        format!("{} has no tester inside that window", list(&w.limiting))
    } else {
        format!(
            "{} is tested from outside only by {} inside that window",
            list(&w.limiting),
            list(&w.boundary)
        )
    };
    format!(
        "{who} (instances that pair it with an execution before the window are dropped); tests whose tester runs later (`instances: tester`, a symmetric comparison) would add testers there"
    )
}

/// `unroll --windows`: one line per window.
pub fn windows_table(doc: &super::json::WindowsJson, s: &SteadyState) -> String {
    let mut out = match doc.hyperperiod_s {
        Some(h) => format!(
            "{} distinct windows over the {h} s hyperperiod (offset s: [s, s + W))\n",
            doc.count
        ),
        None => "one window: every module is static\n".to_string(),
    };
    let _ = writeln!(
        out,
        "  {:>12}  {:>7}  {:>7}  kappa",
        "offset s", "nodes", "edges"
    );
    for (i, r) in doc.per_window.iter().enumerate() {
        let mark = if i == s.worst { "  <- worst" } else { "" };
        let _ = writeln!(
            out,
            "  {:>12}  {:>7}  {:>7}  {:>5}{mark}",
            fmt_num(r.offset_s),
            r.nodes,
            r.edges,
            r.kappa
        );
    }
    let _ = writeln!(
        out,
        "kappa {} in every window (worst at offset {} s); the start-up window alone: {}",
        doc.worst.kappa,
        fmt_num(doc.worst.offset_s),
        doc.start_kappa
    );
    out
}

/// The main job's answer for one target.
pub fn plan_text(spec: &Spec, u: &UnrolledGraph, o: &PlanOutcome, solver: SolverChoice) -> String {
    let g = u.graph();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "plan for `{}` over {} ({} executions, {} candidate edges), target kappa {}",
        spec.name(),
        spec.window(),
        g.node_count(),
        g.edge_count(),
        o.target()
    );
    if spec.fault_model() != crate::spec::FaultModel::Execution {
        s += &fault_model_note(spec.fault_model());
    }
    if o.robust() {
        let _ = writeln!(
            s,
            "robust: the design must stay kappa >= {} after losing any one of its tests (checked for every test of the design; the LP bound is that of the plain problem, still a valid lower bound)",
            o.target()
        );
    }
    match o.result() {
        PlanResult::Unreachable {
            max_kappa,
            lost,
            max_robust_kappa,
            too_few_nodes,
        } => unreachable_text(
            &mut s,
            spec,
            g,
            o,
            max_kappa,
            lost.as_ref(),
            *max_robust_kappa,
            *too_few_nodes,
        ),
        PlanResult::Undecided {
            max_kappa,
            checked,
            total,
        } => {
            let _ = writeln!(
                s,
                "status: TIME LIMIT: not decided whether any design keeps kappa {} after losing one test",
                o.target()
            );
            let _ = writeln!(
                s,
                "  the allowed candidate tests together reach kappa {}; the loss of {checked} of the {total} was checked before the limit, and none of those broke it",
                max_kappa.kappa()
            );
            let _ = writeln!(s, "  no design is reported; raise --time-limit to decide");
        }
        PlanResult::Optimal { design, .. }
        | PlanResult::TimeLimit { design, .. }
        | PlanResult::SolverFailed { design, .. } => design_text(&mut s, spec, g, o, design),
    }
    for e in o.solver_errors() {
        let _ = writeln!(s, "\nsolver failure: {e}");
    }
    let t = o.timing();
    // Settling ties runs MILPs and checks of its own, counted in those
    // figures too; said apart because it can be most of a robust plan's
    // time, and `--tie-nodes 0` leaves it out.
    let ties = if t.ties_s > 0.0 {
        format!("; settling ties took {:.3} s of the whole", t.ties_s)
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "\nsolver {}: {} round{}, {} cut{}, {:.3} s (MILP {:.3} s, LP {:.3} s, kappa {:.3} s{ties})",
        solver.as_str(),
        o.rounds(),
        if o.rounds() == 1 { "" } else { "s" },
        o.cuts(),
        if o.cuts() == 1 { "" } else { "s" },
        t.total_s,
        t.milp_s,
        t.lp_s,
        t.kappa_s
    );
    if let Some(m) = o.milp().map(super::json::milp_json) {
        let _ = writeln!(s, "  last MILP (as HiGHS reports it): {}", m.words());
    }
    s
}

/// Why a target is unreachable: the executions it needs, the candidates'
/// kappa and its witness, or (robust) the test whose loss breaks it.
#[allow(clippy::too_many_arguments)]
fn unreachable_text(
    s: &mut String,
    spec: &Spec,
    g: &DiagGraph,
    o: &PlanOutcome,
    max_kappa: &crate::kappa::Kappa,
    lost: Option<&crate::plan::LostTest>,
    max_robust_kappa: Option<usize>,
    too_few_nodes: bool,
) {
    let k = max_kappa.kappa();
    let _ = writeln!(s, "status: UNREACHABLE");
    if too_few_nodes {
        // In u128 so that no target overflows the figure.
        let _ = writeln!(
            s,
            "  kappa {} needs at least {} executions; the window has {} (lengthen it with --steps)",
            o.target(),
            2 * o.target() as u128 + 1,
            g.node_count()
        );
    }
    let _ = writeln!(
        s,
        "  with every allowed candidate test the design reaches kappa {k}"
    );
    match lost {
        Some(l) => {
            let j = l.kappa.kappa();
            let w = l.kappa.witness();
            let name = spec.test(l.test).name();
            let _ = writeln!(
                s,
                "  but losing test `{name}` leaves kappa {j}: no design keeps kappa {} after losing any one of its tests",
                o.target()
            );
            match max_robust_kappa {
                Some(r) => {
                    let _ = writeln!(s, "  the largest robust target is kappa {r}");
                }
                None => {
                    let _ = writeln!(
                        s,
                        "  the largest robust target is at most kappa {j} (the other losses were not all checked within the time limit)"
                    );
                }
            }
            let _ = writeln!(
                s,
                "  without `{name}`, these fault sets share a syndrome under every other allowed candidate test, so kappa {} is impossible then:",
                j + 1
            );
            witness_lines(s, g, w, "    ", 24);
            let _ = writeln!(
                s,
                "  add candidate tests into {} other than `{name}`, or require fewer faults",
                set_text(g, w.set(), 12)
            );
        }
        None => {
            let w = max_kappa.witness();
            let _ = writeln!(
                s,
                "  these fault sets share a syndrome under every allowed candidate test, so kappa {} is impossible:",
                k + 1
            );
            witness_lines(s, g, w, "    ", 24);
            let _ = writeln!(
                s,
                "  executions {} are tested from outside only by {}; add candidate tests into them",
                set_text(g, w.set(), 12),
                set_text(g, w.boundary(), 12)
            );
        }
    }
}

/// A design's status, cost, tests and the witness that bounds its kappa.
fn design_text(
    s: &mut String,
    spec: &Spec,
    g: &DiagGraph,
    o: &PlanOutcome,
    design: &crate::plan::Design,
) {
    let status = match o.result() {
        PlanResult::Optimal { .. } => "optimal (proven)",
        PlanResult::TimeLimit { .. } => "TIME LIMIT: best design found, optimality not proven",
        _ => "SOLVER ERROR: fallback design, optimality not proven",
    };
    let _ = writeln!(s, "status: {status}");
    let _ = writeln!(
        s,
        "cost {}   LP lower bound {}   kappa of the design {}",
        fmt_num(design.cost()),
        o.lp_bound().map_or("-".into(), fmt_num),
        design.kappa()
    );
    if !matches!(o.result(), PlanResult::Optimal { .. }) {
        if let Some(lower) = o.lower_bound() {
            let cost = design.cost();
            let lower = super::json::floor6(lower);
            let above = (cost - lower).max(0.0);
            let share = if cost > 0.0 { above / cost } else { 0.0 };
            let source = if o.lower_bound_from_milp() {
                "the best bound of the MILP rounds, whose rows every design reaching the target meets"
            } else {
                "the LP bound: no MILP round ended with a higher one"
            };
            let _ = writeln!(
                s,
                "proven lower bound {} ({source}): the design costs at most {} more than the optimum ({:.2} % of its cost)",
                fmt_num(lower),
                fmt_num(above),
                100.0 * share
            );
        }
    }
    if let Some(t) = o.ties().map(super::json::ties_json) {
        let _ = writeln!(s, "ties: {}", t.words());
    }
    let _ = writeln!(
        s,
        "\nselected tests ({} of {}):",
        design.selected().len(),
        spec.tests().len()
    );
    let w = design
        .selected()
        .iter()
        .map(|&t| spec.test(t).name().len())
        .max()
        .unwrap_or(4)
        .max(4);
    let _ = writeln!(s, "  {:<w$}  {:<19}  {:>8}", "test", "kind", "cost");
    for &t in design.selected() {
        let x = spec.test(t);
        let req = if design.is_required(t) {
            "  (required)"
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "  {:<w$}  {:<19}  {:>8}{req}",
            x.name(),
            x.kind().map_or("-", |k| k.as_str()),
            fmt_num(x.cost())
        );
    }
    let k = design.kappa();
    let _ = writeln!(s, "\nwhy the design's kappa is {k}, not {}:", k + 1);
    witness_lines(s, g, design.certified().witness(), "  ", 16);
}

/// The first line of a `--budget` answer, in words.
pub fn budget_text(b: &BudgetOutcome, budget: f64) -> String {
    match b {
        BudgetOutcome::Largest(o) => format!(
            "largest kappa within budget {}: {} (proven: target {} costs more or is unreachable)\n",
            fmt_num(budget),
            o.target(),
            o.target() + 1
        ),
        BudgetOutcome::AtLeast { plan, unknown_from } => format!(
            "kappa at least {} within budget {}; whether kappa {} fits is UNKNOWN (planning stopped without proof)\n",
            plan.target(),
            fmt_num(budget),
            unknown_from
        ),
        BudgetOutcome::OverBudget { required_cost } => format!(
            "status: OVER BUDGET: the required tests alone cost {}, more than the budget {}\n",
            fmt_num(*required_cost),
            fmt_num(budget)
        ),
    }
}

/// The identification answer in words.
pub fn identify_text(doc: &IdentifyJson, status: IdentStatus) -> String {
    let mut s = String::new();
    let unit = super::format::fault_unit(doc.fault_model);
    let (one, _) = unit;
    let list = |v: &[String]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    let _ = writeln!(
        s,
        "detected: {}",
        if doc.detected {
            "yes (some test failed)"
        } else {
            "no (every test passed)"
        }
    );
    let (t, k) = (doc.bound, doc.kappa);
    if doc.missing_outcomes > 0 {
        let _ = writeln!(
            s,
            "missing outcomes: {} test{} did not run (treated as absent tests, neither pass nor fail)",
            doc.missing_outcomes,
            if doc.missing_outcomes == 1 { "" } else { "s" }
        );
    }
    match status {
        IdentStatus::Identified => {
            let _ = writeln!(s, "status: identified (exactly one fault set of at most T = {} explains these outcomes; kappa = {k})", super::format::counted(t, unit));
            let _ = writeln!(s, "faulty: {}", list(&doc.faulty));
            let _ = writeln!(
                s,
                "  if at most {} {} faulty, these are exactly the faulty ones and every other {one} is fault-free",
                super::format::counted(t, unit),
                if t == 1 { "is" } else { "are" }
            );
            if t > k {
                let _ = writeln!(s, "  (T is above kappa: this syndrome happens to be unambiguous; other syndromes with {} faulty may not be)", super::format::counted(t, unit));
            }
        }
        IdentStatus::Ambiguous => {
            let _ = writeln!(
                s,
                "status: AMBIGUOUS: several fault sets of at most T = {} explain these outcomes; not guessing (kappa = {k})",
                super::format::counted(t, unit)
            );
            let _ = writeln!(
                s,
                "certainly faulty (in every explanation of at most {t}): {}",
                list(&doc.certainly_faulty)
            );
            let _ = writeln!(
                s,
                "undetermined (faulty in some explanations, fault-free in others): {}",
                list(&doc.undetermined)
            );
            let _ = writeln!(
                s,
                "  if at most {} {} faulty, the certainly faulty ones are faulty and every {one} not listed above is fault-free",
                super::format::counted(t, unit),
                if t == 1 { "is" } else { "are" }
            );
            let _ = writeln!(
                s,
                "most parsimonious explanations ({}{} of size {}; not necessarily the truth):",
                doc.candidates.len(),
                if doc.candidates_truncated { "+" } else { "" },
                doc.candidates.first().map_or(0, Vec::len)
            );
            for (i, c) in doc.candidates.iter().enumerate() {
                let _ = writeln!(s, "  candidate {}: {}", i + 1, list(c));
            }
        }
        IdentStatus::ExceedsBound => {
            let _ = writeln!(
                s,
                "status: EXCEEDS BOUND: no fault set of at most {} explains these outcomes",
                super::format::counted(t, unit)
            );
            let _ = writeln!(
                s,
                "  more than {} are faulty; raise --max-faults to search further",
                super::format::counted(t, unit)
            );
        }
        IdentStatus::SearchLimit => {
            let _ = writeln!(
                s,
                "status: SEARCH LIMIT: the search stopped after {} search nodes before settling the question; nothing is concluded",
                doc.search_nodes
            );
            let _ = writeln!(s, "  raise --max-search-nodes or lower --max-faults");
        }
    }
    s
}

/// A simulation table: shares that never round to 0% or 100%, and the
/// worst-case partners and search-cap hits as counts.
pub fn sim_table(report: &SimReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>6}  {:>8}  {:>9}  {:>8}  {:>9}  {:>7}  {:>8}  {:>7}  {:>7}  {:>10}  {:>8}",
        "faults",
        "trials",
        "detected",
        "exact",
        "ambiguous",
        "wrong",
        "exceeds",
        "limit",
        "partner",
        "median_us",
        "p99_us"
    );
    for (r, t) in report.rows.iter().zip(&report.timing) {
        let pct = |x: usize| share(x, r.trials);
        let _ = writeln!(
            s,
            "{:>6}  {:>8}  {:>9}  {:>8}  {:>9}  {:>7}  {:>8}  {:>7}  {:>7}  {:>10}  {:>8}",
            r.faults,
            r.trials,
            pct(r.detected),
            pct(r.exact),
            pct(r.ambiguous),
            pct(r.wrong),
            pct(r.exceeds_bound),
            r.search_limit,
            r.partner_found,
            t.median_us,
            t.p99_us
        );
    }
    s
}

/// `simulate`'s output.
pub fn simulate_text(run: &SimulationRun) -> String {
    let st = &run.settings;
    let k = run.kappa.kappa();
    let mut s = format!(
        "synthetic syndromes: adversary {}, seed {}, kappa {k}, bound T = {}, {}{}\n",
        st.adversary.as_str(),
        st.seed,
        st.bound,
        if st.exhaustive {
            "every fault set of each size".to_string()
        } else {
            format!("{} random fault sets per size", st.trials)
        },
        if st.missing > 0.0 {
            format!(", each outcome missing with probability {}", st.missing)
        } else {
            String::new()
        }
    );
    s.push_str(&sim_table(&run.report));
    let _ = writeln!(
        s,
        "rows with at most T = {} faults: the bound holds, so `wrong` is 0 by soundness; `exact` is the share identified, `ambiguous` the share the monitor declines to decide",
        st.bound
    );
    if st.max_faults > st.bound {
        let _ = writeln!(
            s,
            "rows with more than T = {} faults: the bound assumption is violated; `wrong` counts confidently wrong answers, `exceeds` and `ambiguous` the ones the monitor flags",
            st.bound
        );
    }
    if st.adversary == crate::simulate::Adversary::Worst {
        let _ = writeln!(
            s,
            "worst case: `partner` counts fault sets for which some other set of at most T executions is told apart by no test; there the faulty testers mimic it"
        );
    }
    s
}

/// The main job's validation line(s): counts, each view labelled.
pub fn validation_text(v: &Validation) -> String {
    let k = v.design_kappa;
    let total: usize = v.within.rows.iter().map(|r| r.trials).sum();
    let exact: usize = v.within.rows.iter().map(|r| r.exact).sum();
    let mut s = format!(
        "validation (seed {}, bound T = kappa = {k}): {exact} of {total} random-adversary syndromes with 0..{k} faults identified exactly\n",
        v.policy.seed
    );
    for r in &v.beyond.rows {
        let _ = writeln!(
            s,
            "  {}, exact worst-case adversary:",
            super::format::counted(r.faults, ("fault", "faults"))
        );
        let _ = writeln!(
            s,
            "    with T = kappa = {k} (bound assumption violated): {} of {} flagged (exceeds bound {}, ambiguous {}), {} confidently wrong, {} exact; {} with an indistinguishable partner of at most {k}",
            r.exceeds_bound + r.ambiguous,
            r.trials,
            r.exceeds_bound,
            r.ambiguous,
            r.wrong,
            r.exact,
            r.partner_found,
        );
        if let Some(a) = v.at_count.rows.iter().find(|a| a.faults == r.faults) {
            let _ = writeln!(
                s,
                "    with T = {f} (assumption holds): {} of {} identified whatever the faulty testers report, {} ambiguous (those with an indistinguishable partner of at most {f}), {} wrong",
                a.exact,
                a.trials,
                a.ambiguous,
                a.wrong,
                f = a.faults
            );
        }
        if r.search_limit > 0 {
            let _ = writeln!(
                s,
                "    {} trial(s) hit the search cap and are counted as undecided",
                r.search_limit
            );
        }
    }
    s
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
        "{:>6}  {:>12}  {:>10}  {:>10}  {:>6}  {:>6}  selected tests",
        "kappa", "status", "cost", "LP bound", "count", "rounds"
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
            r.selected_tests
                .iter()
                .map(|t| if t.required {
                    format!("{} (required)", t.name)
                } else {
                    t.name.clone()
                })
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if doc.pareto.iter().any(|r| r.rate_per_hour.is_some()) {
        let _ = writeln!(
            s,
            "rate per hour R(K) of evaluated windows with more than K faulty executions (docs/theory.md §14):"
        );
        for r in &doc.pareto {
            if let Some(x) = r.rate_per_hour {
                let _ = writeln!(s, "{:>6}  {x:.3e}", r.target_kappa);
            }
        }
    }
    let tied: Vec<String> = doc
        .pareto
        .iter()
        .filter_map(|r| {
            let t = r.ties.as_ref()?;
            (t.designs > 1 || t.at_least).then(|| {
                format!(
                    "{}{} at kappa {}",
                    if t.at_least { "at least " } else { "" },
                    t.designs,
                    r.target_kappa
                )
            })
        })
        .collect();
    if !tied.is_empty() {
        let _ = writeln!(
            s,
            "tied designs of the minimum cost: {}; each row is the first in test order (ties go to the tests listed first), as --target-kappa reports it",
            tied.join(", ")
        );
    }
    // A row the limit or the solver stopped: how far from its optimum the
    // design can be, from the bound the run proved.
    for r in &doc.pareto {
        let stopped = matches!(r.status, PlanStatus::TimeLimit | PlanStatus::SolverError);
        if let (true, Some(cost), Some(lower)) = (stopped, r.cost, r.cost_lower_bound) {
            let _ = writeln!(
                s,
                "kappa {} ({}): proven lower bound {}: the design costs at most {} more than the optimum",
                r.target_kappa,
                r.status,
                fmt_num(lower),
                fmt_num((cost - lower).max(0.0))
            );
        }
    }
    if let Some(e) = &doc.solver_error {
        let _ = writeln!(s, "solver failure: {e}");
    }
    let _ = writeln!(
        s,
        "LP bound: the LP relaxation of the in-degree rows, rounded down (the same number --target-kappa reports)"
    );
    let _ = writeln!(s, "total {:.3} s", doc.timing.total_s);
    s
}

/// `verify`'s verdict in words.
pub fn verify_text(doc: &VerifyJson) -> String {
    let of = |a: &str| match doc.design_tests {
        Some(t) => format!("the design ({t} tests) of {a}"),
        None => a.to_string(),
    };
    let against = doc.against.as_ref().map_or(String::new(), |a| {
        format!(", and its graph is exactly that of {}", of(a))
    });
    match (&doc.violation, doc.kappa) {
        (None, Some(k)) if doc.windows.is_some() => format!(
            "VALID: {} certifies that the least kappa over its {} is exactly {k}: every window's assignments show kappa >= {k} in it, and the pair shows kappa < {} in its window ({} nodes, {} edges){}\n",
            doc.certificate,
            match doc.windows.unwrap_or(0) {
                1 => "1 window".to_string(),
                n => format!("{n} windows"),
            },
            k + 1,
            doc.nodes.unwrap_or(0),
            doc.edges.unwrap_or(0),
            doc.against.as_ref().map_or(String::new(), |a| format!(", and its windows are exactly those of {}", of(a)))
        ),
        (None, Some(k)) => format!(
            "VALID: {} certifies kappa = {k} exactly ({} nodes, {} edges): the pair shows kappa < {}, and every node's assignment shows kappa >= {k}{}{against}\n",
            doc.certificate,
            doc.nodes.unwrap_or(0),
            doc.edges.unwrap_or(0),
            k + 1,
            match doc.local_nodes {
                Some(n) => format!("; and the local kappa of each of the {n} nodes, both halves"),
                None => String::new(),
            }
        ),
        (Some(why), _) => format!("INVALID: {}: {why}\n", doc.certificate),
        (None, None) => format!("INVALID: {}\n", doc.certificate),
    }
}

/// A validation across windows, window by window, where the windows differ
/// (beyond kappa; within kappa every window is exact or the run fails):
/// nothing when every window gave the same shares.
pub fn validation_windows_text(v: &crate::analysis::Validation) -> String {
    let w = &v.per_window;
    let share = |x: &crate::analysis::WindowValidation| {
        (
            x.within_exact == x.within,
            x.beyond_flagged,
            x.beyond_ambiguous,
            x.beyond_wrong,
        )
    };
    if w.len() < 2 || w.iter().all(|x| share(x) == share(&w[0])) {
        return String::new();
    }
    let mut s = String::from(
        "  per window (beyond kappa, T = kappa): offset s, syndromes, flagged, ambiguous, confidently wrong\n",
    );
    for x in w {
        let _ = writeln!(
            s,
            "    {:>10}  {:>6}  {:>6}  {:>6}  {:>6}{}",
            fmt_num(x.offset_s),
            x.beyond,
            x.beyond_flagged,
            x.beyond_ambiguous,
            x.beyond_wrong,
            if x.within_exact == x.within {
                String::new()
            } else {
                format!("  ({} of {} within kappa exact)", x.within_exact, x.within)
            }
        );
    }
    s
}

/// Why a target rate chose its kappa.
pub fn rate_choice_text(r: &crate::analysis::RateChoice) -> String {
    let below = match r.rate_below {
        Some(b) => format!(", while R({}) = {b:.3e} is above it", r.kappa - 1),
        None => String::new(),
    };
    format!(
        "target rate {:.3e} per hour: kappa {} is the smallest bound meeting it (R({}) = {:.3e} evaluations per hour whose window holds more than {} faulty{below}; `risk` gives every bound)\n",
        r.target, r.kappa, r.kappa, r.rate, r.kappa
    )
}
