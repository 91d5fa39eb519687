//! The `persys-plan` command line: a thin, binary-private layer over the
//! library's [`persys_plan::analysis`] stage.
//!
//! Parsing happens in two stages: clap reads raw flags into the structs in
//! `args`, then each command turns them into the validated objects the
//! library needs. Only this layer prints or chooses exit codes:
//! 0 success, 1 a negative answer, 2 invalid input or usage, 3 internal or
//! solver failure. A closed stdout (`| head`) stops the output quietly and
//! keeps the command's exit code.
//!
//! Module structure (no import loops): `args` and `common` are leaves;
//! `commands`, `plan` and `runtime` use only those two; this file dispatches.

mod args;
mod commands;
mod common;
mod plan;
mod runtime;

use std::process::ExitCode;

use clap::{CommandFactory, Parser};

use args::{Cli, Command};
use common::{out, CliError, EXIT_INPUT, EXIT_INTERNAL};

/// Parses the process arguments, runs the command, returns the exit code.
pub fn run() -> ExitCode {
    // With `--json` an error is a document on stdout too
    // (`persys-plan/error/1`), so scripts need not parse stderr.
    let json = std::env::args_os().any(|a| a == "--json");
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_INPUT } else { 0 };
            if json && e.use_stderr() {
                let text = e.render().to_string();
                let first = text
                    .lines()
                    .next()
                    .unwrap_or("")
                    .trim_start_matches("error: ");
                let doc = persys_plan::report::json::plain_error_json(
                    first,
                    Some("see `persys-plan --help`"),
                    code,
                );
                let _ = common::print_json(&doc);
            }
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        None if cli.plan.spec.is_some() => plan::plan(&cli.plan),
        None => {
            let _ = Cli::command().print_help();
            return ExitCode::from(EXIT_INPUT);
        }
        Some(Command::Check(a)) => commands::check(&a),
        Some(Command::Unroll(a)) => commands::unroll(&a),
        Some(Command::Kappa(a)) => commands::kappa(&a),
        Some(Command::Verify(a)) => commands::verify(&a),
        Some(Command::Identify(a)) => runtime::identify(&a),
        Some(Command::Simulate(a)) => runtime::simulate(&a),
        Some(Command::Risk(a)) => runtime::risk(&a),
        Some(Command::Delays(a)) => runtime::delays(&a),
        Some(Command::Gen { family, json }) => runtime::gen(&family, json),
        Some(Command::Report(a)) => plan::report_command(&a),
        Some(Command::Completions { shell }) => {
            let mut buf = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "persys-plan", &mut buf);
            out(&String::from_utf8_lossy(&buf)).map(|()| 0)
        }
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(CliError::Input(e)) => {
            if json && !common::wrote_stdout() {
                let doc = persys_plan::report::json::input_error_json(
                    &e,
                    persys_plan::error::Front::Cli,
                    EXIT_INPUT,
                );
                let _ = common::print_json(&doc);
            }
            eprintln!("error: {}", e.render(persys_plan::error::Front::Cli));
            ExitCode::from(EXIT_INPUT)
        }
        Err(CliError::Internal(msg)) => {
            if json && !common::wrote_stdout() {
                let doc = persys_plan::report::json::plain_error_json(&msg, None, EXIT_INTERNAL);
                let _ = common::print_json(&doc);
            }
            eprintln!("internal error: {msg}");
            ExitCode::from(EXIT_INTERNAL)
        }
    }
}
