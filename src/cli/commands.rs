//! The inspection commands: check, unroll, kappa.

use std::fmt::Write as _;
use std::time::Instant;

use persys_plan::analysis::{
    check_job, kappa_job, loaded_window_at, loaded_windows, steady_state, verify_certificate,
    window_sweep, KappaJob, Loaded, Model, SweepSettings, Verdict,
};
use persys_plan::error::InputError;
use persys_plan::report::{dot, json, text};
use persys_plan::spec::Spec;
use persys_plan::unroll::windows::{Alignment, WindowSettings};

use super::args::{CheckArgs, Format, KappaArgs, UnrollArgs, VerifyArgs};
use super::common::{
    load, load_silent, load_spec, out, out_with, parse_range, print_json, write_json_file, Bar,
    CliError, EXIT_NEGATIVE,
};

pub(crate) fn check(a: &CheckArgs) -> Result<u8, CliError> {
    let loaded = load_silent(&a.input)?;
    if let Model::Graph(graph) = loaded.model() {
        let doc = json::graph_check_json(graph);
        if a.json {
            print_json(&doc)?;
        } else {
            out(&format!(
                "ok: edge list with {} nodes, {} edges ({} isolated, least in-degree {})\n",
                doc.nodes, doc.edges, doc.isolated_nodes, doc.min_in_degree
            ))?;
        }
        return Ok(0);
    }
    let loaded = loaded.into_spec("check")?;
    let run = check_job(&loaded)?;
    let (spec, unrolled) = loaded.spec_and_graph();
    let doc = json::check_run_json(spec, unrolled, loaded.warnings(), &run);
    if a.json {
        print_json(&doc)?;
    } else {
        let mut s = text::check_text(&doc, spec);
        if let Some(st) = &run.steady {
            s += &text::windows_text(st, "the candidates'", st.alignment);
        }
        out(&s)?;
    }
    Ok(0)
}

pub(crate) fn unroll(a: &UnrollArgs) -> Result<u8, CliError> {
    let loaded = load(&a.input)?;
    let format = if a.json { Format::Json } else { a.format };
    if a.windows {
        let settings = WindowSettings {
            alignment: Some(Alignment::Every),
            max_windows: a.max_windows,
        };
        let Some(set) = loaded_windows(&loaded, &settings)? else {
            return Err(InputError::whole(
                "--windows",
                "an edge list has no schedule, so no windows",
            )
            .into());
        };
        let st = steady_state(&set, None)?;
        let doc = json::windows_json(&st, Alignment::Every);
        if format == Format::Json {
            print_json(&doc)?;
        } else {
            out(&text::windows_table(&doc, &st))?;
        }
        return Ok(0);
    }
    if let Some(offset) = a.offset {
        let (spec, w) = loaded_window_at(&loaded, offset, "--offset")?;
        let u = &w.unrolled;
        match format {
            Format::Json => print_json(&json::unroll_json(spec, u))?,
            Format::Dot => out_with(|w| dot::write_unrolled_dot(w, spec, u))?,
            Format::Text => out_with(|w| {
                writeln!(
                    w,
                    "window [{offset}, {offset} + W) of the running schedule (executions named by their global index)"
                )?;
                text::write_unroll_text(w, spec, u)
            })?,
        }
        return Ok(0);
    }
    if a.modules {
        return match (loaded.model(), format) {
            (Model::Spec { spec, .. }, Format::Dot) => {
                out(&dot::module_dot(spec, None))?;
                Ok(0)
            }
            (Model::Spec { .. }, _) => Err(InputError::whole(
                "--modules",
                "the module view is a drawing: it applies to --format dot",
            )
            .with_hint("write `unroll SPEC --format dot --modules`")
            .into()),
            (Model::Graph(_), _) => {
                Err(InputError::whole("--modules", "an edge list has no modules to draw").into())
            }
        };
    }
    match (loaded.model(), format) {
        (Model::Spec { spec, unrolled }, Format::Json) => {
            print_json(&json::unroll_json(spec, unrolled))?
        }
        (Model::Spec { spec, unrolled }, Format::Dot) => {
            out_with(|w| dot::write_unrolled_dot(w, spec, unrolled))?
        }
        (Model::Spec { spec, unrolled }, Format::Text) => {
            out_with(|w| text::write_unroll_text(w, spec, unrolled))?
        }
        (Model::Graph(graph), Format::Dot) => out_with(|w| dot::write_graph_dot(w, graph))?,
        (Model::Graph(graph), _) => {
            return Err(InputError::whole(
                "command line",
                format!(
                    "unroll needs a spec; the edge list is already a graph ({} nodes)",
                    graph.node_count()
                ),
            )
            .with_hint("use `--format dot` to draw an edge list")
            .into())
        }
    }
    Ok(0)
}

fn sweep(a: &KappaArgs, range: &str) -> Result<u8, CliError> {
    let (lo, hi) = parse_range(range, "--sweep-steps", 1)?;
    let Some(path) = &a.input.spec else {
        return Err(InputError::whole("--sweep-steps", "a window sweep needs a spec").into());
    };
    let origin = path.display().to_string();
    let spec = Spec::from_path(path)?;
    let options = SweepSettings {
        method: a.method,
        design: None,
        stop_above_nodes: None,
        windows: Some(a.windows.settings()),
    };
    let start = Instant::now();
    let bar = Bar::new(a.json);
    let points = window_sweep(
        &spec,
        &origin,
        &a.input.limits.limits(),
        (lo, hi),
        &options,
        &|p| bar.report(p),
    );
    bar.finish();
    let doc = json::sweep_json(
        &spec,
        options.method,
        &points?,
        start.elapsed().as_secs_f64(),
    );
    if a.json {
        print_json(&doc)?;
    } else {
        out(&text::sweep_text(&doc))?;
    }
    Ok(0)
}

pub(crate) fn kappa(a: &KappaArgs) -> Result<u8, CliError> {
    if let Some(range) = &a.sweep_steps {
        return sweep(a, range);
    }
    let t0 = Instant::now();
    let loaded = load(&a.input)?;
    let load_s = t0.elapsed().as_secs_f64();
    let job = KappaJob {
        method: a.method,
        windows: a.windows.settings(),
        local: a.local,
        critical: a.critical,
        certificate: a.certificate.is_some(),
    };
    let run = kappa_job(&loaded, &job)?;
    let answer = run.alignment;
    let every = answer != Alignment::Start && loaded.spec().is_some();
    if let (Some(path), Some(file)) = (&a.certificate, &run.certificate) {
        if every && a.local {
            eprintln!(
                "note: the certificate covers kappa in every window; local figures over every window are not certified in it (local certificates are written for the start-up window: --alignment start)"
            );
        }
        write_json_file(path, file)?;
    }
    let (g, r) = (&run.graph, &run.answer);
    if a.json {
        let mut doc = json::kappa_json(
            g,
            r,
            a.show_syndrome,
            loaded.fault_model(),
            json::KappaTiming {
                load_s,
                kappa_s: run.kappa_s,
            },
        );
        doc.local = run.local.as_ref().map(|(lg, l)| json::local_json(lg, l));
        doc.windows = run.steady.as_ref().map(|st| json::windows_json(st, answer));
        if let Some(c) = &run.critical {
            json::add_criticality(&mut doc, c);
        }
        print_json(&doc)?;
    } else {
        let windows = match &run.steady {
            Some(st) if answer != Alignment::Start && st.worst_window().offset_s != 0.0 => {
                text::windows_text(st, "the candidates'", answer)
                    + &format!(
                        "the pair below is named in the worst window (offset {0} s): `identify --offset {0}` reads its syndrome\n",
                        st.worst_window().offset_s
                    )
            }
            Some(st) => text::windows_text(st, "the candidates'", answer),
            None if loaded.spec().is_some_and(|sp| sp.has_rated_modules()) => {
                "windows: this is the start-up window [0, W) alone; kappa over every window a running monitor evaluates was not computed here (too many windows or too large): answer without --alignment start\n".to_string()
            }
            None => String::new(),
        };
        out_with(|w| {
            w.write_str(&text::kappa_text(
                g,
                r,
                a.show_syndrome,
                &windows,
                loaded.fault_model(),
            ))?;
            if loaded.fault_model() != persys_plan::spec::FaultModel::Execution {
                w.write_str(&text::fault_model_note(loaded.fault_model()))?;
            }
            if let Some((lg, l)) = &run.local {
                if every {
                    w.write_str("over every window: each execution's kappa_v is the least over the windows that hold it\n")?;
                }
                text::write_local_text(w, lg, l)?;
            }
            if let Some(c) = &run.critical {
                w.write_str(&text::critical_text(c))?;
            }
            Ok(())
        })?;
    }
    Ok(0)
}

/// `persys-plan verify CERT [SPEC | --graph FILE]`.
pub(crate) fn verify(a: &VerifyArgs) -> Result<u8, CliError> {
    let origin = a.certificate.display().to_string();
    let bytes =
        std::fs::read(&a.certificate).map_err(|e| InputError::io(&origin, e.to_string()))?;
    let against = match (&a.spec, &a.graph) {
        (Some(spec), _) => Some(load_spec(spec, &a.window, a.limits.limits())?.into()),
        (None, Some(graph)) => Some(Loaded::edge_list_file(graph, a.limits.limits())?),
        (None, None) => None,
    };
    let verdict = verify_certificate(&bytes, &origin, against.as_ref())?;
    let doc = json::verify_json(
        &origin,
        against.as_ref().map(|l| l.source().origin()),
        &verdict,
    );
    if a.json {
        print_json(&doc)?;
    } else {
        out(&text::verify_text(&doc))?;
    }
    Ok(match verdict {
        Verdict::Valid { .. } => 0,
        Verdict::Invalid(_) => EXIT_NEGATIVE,
    })
}
