//! Runtime commands: identify, simulate, gen, and the main job's validation.

use std::io::IsTerminal;
use std::time::Instant;

use serde::Serialize;

use super::commands::{load, parse_range, print_json};
use super::{AdversaryArg, AlgorithmArg, CliError, GenFamily, IdentifyArgs, SimulateArgs};
use crate::error::InputError;
use crate::gen;
use crate::graph::DiagGraph;
use crate::identify::matching::identify_matching;
use crate::identify::{
    identify as run_identify, read_syndrome, IdentStatus, Identification, IdentifySettings,
};
use crate::kappa::{kappa, Witness};
use crate::report::names;
use crate::simulate::{
    simulate as run_simulate, Adversary, SimReport, SimRow, SimSettings, SimTiming,
};

#[derive(Serialize)]
struct IdentifyJson {
    detected: bool,
    status: &'static str,
    faulty: Vec<String>,
    candidates: Vec<Vec<String>>,
    candidates_truncated: bool,
    bound: usize,
    kappa: usize,
    algorithm: &'static str,
    timing: IdentifyTiming,
}

#[derive(Serialize)]
struct IdentifyTiming {
    identify_s: f64,
}

fn graph_kappa(g: &DiagGraph) -> Result<(usize, Witness), CliError> {
    let r = kappa(g).map_err(|e| CliError::from(InputError::whole("input", e.to_string())))?;
    let k = r.kappa.unwrap_or(0);
    let w = r
        .witness
        .ok_or_else(|| CliError::Internal("the flow engine returned no certificate".into()))?;
    Ok((k, w))
}

pub(crate) fn identify(a: &IdentifyArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?;
    let g = loaded.graph();
    let syndrome = read_syndrome(&a.syndrome, g)?;
    let (k, _) = graph_kappa(g)?;
    let t = a.max_faults.unwrap_or(k);
    let settings = IdentifySettings {
        max_search_nodes: a.max_search_nodes,
        ..IdentifySettings::default()
    };
    let t0 = Instant::now();
    let id: Identification = match a.algorithm {
        AlgorithmArg::Search => run_identify(g, &syndrome, t, &settings).map_err(|e| {
            CliError::from(
                InputError::limit("--max-faults", "search nodes", u128::from(e.limit) + 1, u128::from(e.limit), "--max-search-nodes")
                    .with_hint(format!("the bound T = {} makes the search exponential; lower --max-faults or raise --max-search-nodes", e.bound)),
            )
        })?,
        AlgorithmArg::Matching => {
            if t > k {
                return Err(InputError::whole(
                    "--algorithm matching",
                    format!("the matching identifier is exact only for at most kappa = {k} faults, not T = {t}"),
                )
                .with_hint("use --algorithm search to go beyond kappa")
                .into());
            }
            let detected = syndrome.bits().iter().any(|&b| b);
            match identify_matching(g, &syndrome, t) {
                Some(f) => Identification {
                    detected,
                    status: IdentStatus::Identified,
                    faulty: f.clone(),
                    candidates: vec![f],
                    candidates_truncated: false,
                    bound: t,
                },
                None => Identification {
                    detected,
                    status: IdentStatus::ExceedsBound,
                    faulty: vec![],
                    candidates: vec![],
                    candidates_truncated: false,
                    bound: t,
                },
            }
        }
    };
    let identify_s = t0.elapsed().as_secs_f64();
    let doc = IdentifyJson {
        detected: id.detected,
        status: id.status.as_str(),
        faulty: names(g, &id.faulty),
        candidates: id.candidates.iter().map(|c| names(g, c)).collect(),
        candidates_truncated: id.candidates_truncated,
        bound: t,
        kappa: k,
        algorithm: match a.algorithm {
            AlgorithmArg::Search => "search",
            AlgorithmArg::Matching => "matching",
        },
        timing: IdentifyTiming { identify_s },
    };
    if a.json {
        print_json(&doc)?;
    } else {
        println!(
            "detected: {}",
            if doc.detected {
                "yes (some test failed)"
            } else {
                "no (every test passed)"
            }
        );
        match id.status {
            IdentStatus::Identified => {
                println!("status: identified (the unique minimum consistent fault set, bound T = {t}, kappa = {k})");
                println!(
                    "faulty: {}",
                    if doc.faulty.is_empty() {
                        "none".to_string()
                    } else {
                        doc.faulty.join(", ")
                    }
                );
            }
            IdentStatus::Ambiguous => {
                println!(
                    "status: AMBIGUOUS: {}{} minimum consistent fault sets of size {}; not guessing",
                    doc.candidates.len(),
                    if doc.candidates_truncated { "+" } else { "" },
                    id.candidates.first().map_or(0, Vec::len)
                );
                println!(
                    "faulty in every candidate: {}",
                    if doc.faulty.is_empty() {
                        "none".to_string()
                    } else {
                        doc.faulty.join(", ")
                    }
                );
                for (i, c) in doc.candidates.iter().enumerate() {
                    println!("  candidate {}: {}", i + 1, c.join(", "));
                }
            }
            IdentStatus::ExceedsBound => {
                println!("status: EXCEEDS BOUND: no fault set of at most {t} executions explains these outcomes");
                println!(
                    "  more than {t} executions are faulty; raise --max-faults to search further"
                );
            }
        }
    }
    Ok(match id.status {
        IdentStatus::Identified => 0,
        _ => super::EXIT_NEGATIVE,
    })
}

/// One simulation row with rates, for JSON.
#[derive(Serialize)]
pub(crate) struct SimRowJson {
    #[serde(flatten)]
    row: SimRow,
    detection_rate: f64,
    exact_rate: f64,
    ambiguous_rate: f64,
    wrong_rate: f64,
}

fn rate(x: usize, n: usize) -> f64 {
    if n == 0 {
        0.0
    } else {
        ((x as f64 / n as f64) * 1e6).round() / 1e6
    }
}

pub(crate) fn rows_json(rows: &[SimRow]) -> Vec<SimRowJson> {
    rows.iter()
        .map(|r| SimRowJson {
            row: r.clone(),
            detection_rate: rate(r.detected, r.trials),
            exact_rate: rate(r.exact, r.trials),
            ambiguous_rate: rate(r.ambiguous, r.trials),
            wrong_rate: rate(r.wrong, r.trials),
        })
        .collect()
}

#[derive(Serialize)]
struct SimulateJson {
    nodes: usize,
    edges: usize,
    kappa: usize,
    bound: usize,
    seed: u64,
    adversary: &'static str,
    trials: usize,
    rows: Vec<SimRowJson>,
    timing: SimTimingJson,
}

#[derive(Serialize)]
pub(crate) struct SimTimingJson {
    pub total_s: f64,
    pub per_faults: Vec<SimTiming>,
}

fn adversary(a: AdversaryArg) -> Adversary {
    match a {
        AdversaryArg::Random => Adversary::Random,
        AdversaryArg::Pass => Adversary::Pass,
        AdversaryArg::Fail => Adversary::Fail,
        AdversaryArg::Worst => Adversary::Worst,
    }
}

/// Most trials in one simulation (per fault count times counts).
const MAX_TRIALS: u128 = 100_000_000;

/// Runs a simulation with a progress bar on stderr (hidden when stderr is
/// not a terminal or `quiet`).
pub(crate) fn run_with_progress(
    g: &DiagGraph,
    settings: &SimSettings,
    certificate: Option<&Witness>,
    quiet: bool,
    label: &str,
) -> Result<SimReport, CliError> {
    let total = (settings.max_faults.min(g.node_count()) + 1).saturating_sub(settings.min_faults)
        * settings.trials;
    let bar = if quiet || !std::io::stderr().is_terminal() {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(total as u64);
        b.set_message(label.to_string());
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} syndromes ({eta})",
        ) {
            b.set_style(style);
        }
        b
    };
    let report = run_simulate(g, settings, certificate, &|d| bar.set_position(d)).map_err(|e| {
        CliError::from(
            InputError::limit(
                "identification",
                "search nodes",
                u128::from(e.limit) + 1,
                u128::from(e.limit),
                "--max-search-nodes",
            )
            .with_hint(format!(
                "the bound T = {} makes the search exponential; lower it with --max-faults",
                e.bound
            )),
        )
    });
    bar.finish_and_clear();
    report
}

pub(crate) fn simulate(a: &SimulateArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?;
    let g = loaded.graph();
    let (k, w) = graph_kappa(g)?;
    let (lo, hi) = match &a.faults {
        Some(r) => parse_range_from_zero(r)?,
        None => (0, (k + 2).min(g.node_count())),
    };
    if (hi - lo + 1) as u128 * a.trials as u128 > MAX_TRIALS {
        return Err(InputError::limit(
            "--trials",
            "syndromes",
            (hi - lo + 1) as u128 * a.trials as u128,
            MAX_TRIALS,
            "lower --trials or narrow --faults",
        )
        .into());
    }
    let bound = a.max_faults.unwrap_or(hi.max(k));
    let settings = SimSettings {
        min_faults: lo,
        max_faults: hi,
        trials: a.trials,
        seed: a.seed,
        adversary: adversary(a.adversary),
        bound,
        identify: IdentifySettings {
            max_search_nodes: a.max_search_nodes,
            ..IdentifySettings::default()
        },
    };
    let start = Instant::now();
    let report = run_with_progress(g, &settings, Some(&w), a.quiet, "simulating")?;
    let doc = SimulateJson {
        nodes: g.node_count(),
        edges: g.edge_count(),
        kappa: k,
        bound,
        seed: a.seed,
        adversary: settings.adversary.as_str(),
        trials: a.trials,
        rows: rows_json(&report.rows),
        timing: SimTimingJson {
            total_s: start.elapsed().as_secs_f64(),
            per_faults: report.timing.clone(),
        },
    };
    let wrong_within = report
        .rows
        .iter()
        .filter(|r| r.faults <= k)
        .map(|r| r.wrong)
        .sum::<usize>();
    if a.json {
        print_json(&doc)?;
    } else {
        print!(
            "{}",
            sim_text(&report, k, bound, a.seed, settings.adversary)
        );
    }
    if wrong_within > 0 {
        return Err(CliError::Internal(format!(
            "BUG: {wrong_within} wrong identification(s) with at most kappa = {k} faults (seed {}); please report this with the input",
            a.seed
        )));
    }
    Ok(0)
}

/// Like `parse_range` but `A` may be 0.
fn parse_range_from_zero(s: &str) -> Result<(usize, usize), CliError> {
    if let Some(rest) = s.strip_prefix("0..") {
        let (_, b) = parse_range(&format!("1..{}", rest.trim_start_matches('=')), "--faults")?;
        return Ok((0, b as usize));
    }
    let (a, b) = parse_range(s, "--faults")?;
    Ok((a as usize, b as usize))
}

pub(crate) fn sim_text(
    report: &SimReport,
    k: usize,
    bound: usize,
    seed: u64,
    adv: Adversary,
) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "synthetic syndromes: adversary {}, seed {seed}, kappa {k}, bound T = {bound}",
        adv.as_str()
    );
    let _ = writeln!(
        s,
        "{:>6}  {:>7}  {:>9}  {:>8}  {:>9}  {:>7}  {:>8}  {:>10}  {:>8}",
        "faults",
        "trials",
        "detected",
        "exact",
        "ambiguous",
        "wrong",
        "exceeds",
        "median_us",
        "p99_us"
    );
    for (r, t) in report.rows.iter().zip(&report.timing) {
        let pct = |x: usize| format!("{:.1}%", 100.0 * x as f64 / r.trials.max(1) as f64);
        let _ = writeln!(
            s,
            "{:>6}  {:>7}  {:>9}  {:>8}  {:>9}  {:>7}  {:>8}  {:>10}  {:>8}",
            r.faults,
            r.trials,
            pct(r.detected),
            pct(r.exact),
            pct(r.ambiguous),
            pct(r.wrong),
            pct(r.exceeds_bound),
            t.median_us,
            t.p99_us
        );
    }
    s
}

pub(crate) fn gen(family: &GenFamily, json: bool) -> Result<u8, CliError> {
    let (g, comment) = match *family {
        GenFamily::Random { nodes, kappa, seed } => (
            gen::random_with_kappa(nodes, kappa, seed).map_err(|e| CliError::from(InputError::whole("gen random", e.to_string())))?,
            format!("random digraph, {nodes} nodes, kappa exactly {kappa}, seed {seed} (persys-plan gen)"),
        ),
        GenFamily::Hypercube { dim } => (gen::hypercube(dim), format!("hypercube Q_{dim}, links tested both ways (persys-plan gen)")),
        GenFamily::D1t { nodes, t } => {
            if t as u64 >= nodes {
                return Err(InputError::whole("gen d1t", format!("t = {t} must be below the number of units ({nodes})")).into());
            }
            let edges = nodes as u128 * t as u128;
            let max = crate::limits::Limits::DEFAULT_MAX_EDGES as u128;
            if edges > max {
                return Err(InputError::limit("gen d1t", "edges", edges, max, "lower --nodes or --t").into());
            }
            (gen::d1t(nodes as usize, t), format!("Preparata D_1,{t} on {nodes} units (persys-plan gen)"))
        }
        GenFamily::Complete { nodes } => (gen::complete(nodes as usize), format!("complete digraph K_{nodes} (persys-plan gen)")),
    };
    if json {
        #[derive(Serialize)]
        struct GraphJson<'a> {
            comment: &'a str,
            nodes: &'a [String],
            edges: Vec<[&'a str; 2]>,
        }
        let names = g.names();
        print_json(&GraphJson {
            comment: &comment,
            nodes: names,
            edges: g
                .edges()
                .iter()
                .map(|&(u, v)| [names[u as usize].as_str(), names[v as usize].as_str()])
                .collect(),
        })?;
    } else {
        print!("{}", gen::edge_list(&g, &comment));
    }
    Ok(0)
}

/// The validation the main job runs on its design.
#[derive(Serialize)]
pub(crate) struct ValidationJson {
    pub seed: u64,
    pub trials: usize,
    pub design_kappa: usize,
    pub rows: Vec<SimRowJson>,
    pub worst: Vec<SimRowJson>,
    pub passed: bool,
}

/// Validates a design: random adversary up to its kappa, worst adversary at
/// kappa + 1.
pub(crate) fn validate_design(
    g: &DiagGraph,
    trials: usize,
    seed: u64,
    quiet: bool,
) -> Result<(ValidationJson, String), CliError> {
    let (k, w) = graph_kappa(g)?;
    let hi = k.min(g.node_count());
    let base = SimSettings {
        min_faults: 0,
        max_faults: hi,
        trials,
        seed,
        adversary: Adversary::Random,
        bound: k + 1,
        identify: IdentifySettings::default(),
    };
    let up_to = run_with_progress(g, &base, Some(&w), quiet, "validating")?;
    let worst_settings = SimSettings {
        min_faults: k + 1,
        max_faults: (k + 1).min(g.node_count()),
        adversary: Adversary::Worst,
        ..base.clone()
    };
    let worst = run_with_progress(
        g,
        &worst_settings,
        Some(&w),
        quiet,
        "validating (worst case)",
    )?;
    let wrong: usize = up_to
        .rows
        .iter()
        .map(|r| r.wrong + r.ambiguous + r.exceeds_bound)
        .sum();
    let exact: usize = up_to.rows.iter().map(|r| r.exact).sum();
    let total: usize = up_to.rows.iter().map(|r| r.trials).sum();
    let mut text = format!(
        "validation (seed {seed}): {exact}/{total} random-adversary syndromes with 0..{k} faults identified exactly"
    );
    if let Some(r) = worst.rows.first() {
        text += &format!(
            "; worst-case adversary at {} faults: {} ambiguous, {} wrong, {} exact of {}",
            r.faults, r.ambiguous, r.wrong, r.exact, r.trials
        );
    }
    text.push('\n');
    if wrong > 0 {
        return Err(CliError::Internal(format!(
            "BUG: the design misidentified {wrong} syndrome(s) with at most kappa = {k} faults (seed {seed}); please report this with the spec"
        )));
    }
    Ok((
        ValidationJson {
            seed,
            trials,
            design_kappa: k,
            rows: rows_json(&up_to.rows),
            worst: rows_json(&worst.rows),
            passed: true,
        },
        text,
    ))
}
