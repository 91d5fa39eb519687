//! Runtime commands: identify, simulate, gen.

use persys_plan::analysis::{
    identify_syndrome, loaded_window_at, simulate_graph, window_of_execution, Loaded, SimulateJob,
};
use persys_plan::error::{InputError, Raise};
use persys_plan::gen;
use persys_plan::graph::DiagGraph;
use persys_plan::identify::{read_syndrome, IdentStatus, IdentifySettings};
use persys_plan::limits::Limits;
use persys_plan::report::{json, text};

use super::args::{DelaysArgs, GenFamily, IdentifyArgs, RiskArgs, SimulateArgs};
use super::common::{load, out, out_with, parse_range, print_json, Bar, CliError, EXIT_NEGATIVE};

/// The graph of the window `[offset, offset + W)` of a loaded spec, or the
/// loaded graph itself without an offset.
fn window_graph(
    loaded: &Loaded,
    offset: Option<f64>,
) -> Result<std::borrow::Cow<'_, DiagGraph>, CliError> {
    let Some(offset) = offset else {
        return Ok(std::borrow::Cow::Borrowed(loaded.graph()));
    };
    let (_, w) = loaded_window_at(loaded, offset, "--offset")?;
    Ok(std::borrow::Cow::Owned(w.unrolled.graph().clone()))
}

pub(crate) fn identify(a: &IdentifyArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?;
    let g = window_graph(&loaded, a.offset)?;
    let g = g.as_ref();
    let syndrome = read_syndrome(&a.syndrome, g).map_err(|e| {
        // An execution of another window: say which windows hold it.
        let name = e
            .message
            .strip_prefix("unknown node `")
            .and_then(|r| r.strip_suffix('`'));
        match (name, loaded.spec()) {
            (Some(n), Some(spec)) if g.node_by_name(n).is_none() => {
                match window_of_execution(spec, n) {
                    Some(hint) => e.with_hint(hint),
                    None => e,
                }
            }
            _ => e,
        }
    })?;
    let settings = IdentifySettings {
        max_search_nodes: a.max_search_nodes,
        ..IdentifySettings::default()
    };
    let algorithm = a.algorithm;
    let run = identify_syndrome(g, &syndrome, a.max_faults, algorithm, &settings)?;
    let mut doc = json::identify_json(g, &run, loaded.fault_model());
    doc.window_offset_s = a.offset;
    if a.json {
        print_json(&doc)?;
    } else {
        out(&text::identify_text(&doc, run.identification.status))?;
    }
    Ok(match run.identification.status {
        IdentStatus::Identified => 0,
        _ => EXIT_NEGATIVE,
    })
}

pub(crate) fn simulate(a: &SimulateArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?;
    let g = window_graph(&loaded, a.offset)?;
    let g = g.as_ref();
    let faults = match &a.faults {
        Some(r) => {
            let (lo, hi) = parse_range(r, "--faults", 0)?;
            let max = g.node_count() as u64;
            if hi > max {
                return Err(InputError::whole(
                    "--faults",
                    format!("{hi} faults is more than the graph's {max} nodes"),
                )
                .into());
            }
            Some((lo as usize, hi as usize))
        }
        None => None,
    };
    let request = SimulateJob {
        faults,
        trials: a.trials,
        seed: a.seed,
        adversary: a.adversary,
        bound: a.max_faults,
        identify: IdentifySettings {
            max_search_nodes: a.max_search_nodes,
            ..IdentifySettings::default()
        },
        missing: a.missing,
        exhaustive: a.all_fault_sets,
        max_fault_sets: a.max_fault_sets,
    };
    let bar = Bar::new(a.quiet || a.json);
    let run = simulate_graph(g, &request, &|p| bar.report(p));
    bar.finish();
    let run = run?;
    if a.json {
        let mut doc = json::simulate_json(g, &run, loaded.fault_model());
        doc.window_offset_s = a.offset;
        print_json(&doc)?;
    } else {
        out(&text::simulate_text(&run))?;
    }
    let wrong = run.wrong_within_bound();
    if wrong > 0 {
        return Err(CliError::Internal(format!(
            "BUG: {wrong} wrong identification(s) with at most T = {} faults (seed {}); please report this with the input",
            run.settings.bound,
            a.seed
        )));
    }
    Ok(0)
}

pub(crate) fn gen(family: &GenFamily, as_json: bool) -> Result<u8, CliError> {
    let (g, comment) = match *family {
        GenFamily::Random { nodes, kappa, seed } => (
            {
                let bar = Bar::new(false);
                let g = gen::random_with_kappa_progress(nodes, kappa, seed, &|p| bar.report(p));
                bar.finish();
                g.map_err(|e| CliError::from(InputError::whole("gen random", e.to_string())))?
            },
            format!("random digraph, {nodes} nodes, kappa exactly {kappa}, seed {seed} (persys-plan gen)"),
        ),
        GenFamily::Hypercube { dim } => (
            gen::hypercube(dim),
            format!("hypercube Q_{dim}, links tested both ways (persys-plan gen)"),
        ),
        GenFamily::D1t { nodes, t } => {
            if t as u64 >= nodes {
                return Err(InputError::whole(
                    "gen d1t",
                    format!("t = {t} must be below the number of units ({nodes})"),
                )
                .into());
            }
            let edges = nodes as u128 * t as u128;
            let max = Limits::DEFAULT_MAX_EDGES as u128;
            if edges > max {
                return Err(
                    InputError::limit("gen d1t", "edges", edges, max, Raise::Advice("lower --nodes or --t")).into(),
                );
            }
            (
                gen::d1t(nodes as usize, t),
                format!("Preparata D_1,{t} on {nodes} units (persys-plan gen)"),
            )
        }
        GenFamily::Spec {
            modules,
            tests,
            steps,
            seed,
        } => {
            if as_json {
                return Err(InputError::whole("gen spec", "a spec is YAML; --json does not apply")
                    .with_hint("drop --json")
                    .into());
            }
            out(&gen::full_stack_yaml(
                modules as usize,
                tests as usize,
                steps,
                seed,
            ))?;
            return Ok(0);
        }
        GenFamily::Complete { nodes } => (
            gen::complete(nodes as usize),
            format!("complete digraph K_{nodes} (persys-plan gen)"),
        ),
    };
    if as_json {
        print_json(&json::graph_json(&g, &comment))?;
    } else {
        out_with(|w| gen::edge_list(w, &g, &comment))?;
    }
    Ok(0)
}

/// `persys-plan risk`.
pub(crate) fn risk(a: &RiskArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?.into_spec("the rate per hour")?;
    let job = persys_plan::analysis::RiskJob {
        bound: a.bound,
        windows: a.windows.settings(),
        target_rate: a.target_rate,
        trials: a.trials,
        seed: a.seed,
        ..persys_plan::analysis::RiskJob::default()
    };
    let run = persys_plan::analysis::risk_job(&loaded, &job)?;
    let name = loaded.spec().name();
    let doc = persys_plan::report::risk::risk_json(name, &run, a.seed);
    if a.json {
        print_json(&doc)?;
    } else {
        out(&persys_plan::report::risk::risk_text(&doc))?;
    }
    Ok(match run.target {
        Some((_, Some(k))) if k > run.kappa => EXIT_NEGATIVE,
        Some((_, None)) => EXIT_NEGATIVE,
        _ => 0,
    })
}

/// `persys-plan delays`: exit 1 when a module misses its FTTI.
pub(crate) fn delays(a: &DelaysArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?.into_spec("a decision delay")?;
    let job = persys_plan::analysis::DelaysJob {
        bound: a.bound,
        windows: a.windows.settings(),
        selection: None,
    };
    let run = persys_plan::analysis::delays_job(&loaded, &job)?;
    let name = loaded.spec().name();
    let doc = persys_plan::report::delays::delays_json(name, &run);
    if a.json {
        print_json(&doc)?;
    } else {
        out(&persys_plan::report::delays::delays_text(&doc))?;
    }
    Ok(if run.passes() { 0 } else { EXIT_NEGATIVE })
}
