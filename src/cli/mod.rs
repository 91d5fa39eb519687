//! The `persys-plan` command line: a thin layer over the library.
//!
//! Parsing happens in two stages: clap reads raw flags into the structs
//! below, then each command turns them into the validated objects the
//! library needs (a [`Spec`] with its window override, [`Limits`], ...).
//! Only this module prints or chooses exit codes:
//! 0 success, 1 a negative answer, 2 invalid input or usage, 3 internal or
//! solver failure.

mod commands;
mod runtime;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::error::InputError;
use crate::limits::Limits;

/// Exit code for a negative answer (target unreachable, time limit).
pub const EXIT_NEGATIVE: u8 = 1;
/// Exit code for invalid input or usage.
pub const EXIT_INPUT: u8 = 2;
/// Exit code for internal or solver failures.
pub const EXIT_INTERNAL: u8 = 3;

const MAIN_EXAMPLES: &str = "\
Examples:
  persys-plan specs/apollo-obstacles.yaml --target-kappa 2
  persys-plan specs/av-stack.yaml --pareto
  persys-plan specs/av-stack.yaml --budget 40 --json
  persys-plan check specs/apollo-obstacles.yaml
  persys-plan kappa specs/apollo-obstacles.yaml --sweep-steps 1..4
  persys-plan kappa --graph tests/data/d13.txt --method hakimi
  persys-plan unroll specs/apollo-localization.yaml --format dot | dot -Tsvg > g.svg";

/// Design-time diagnosability planner for perception systems.
///
/// Describe modules, rates and candidate consistency tests in a YAML spec;
/// persys-plan unrolls it over a time window into a temporal diagnostic graph
/// (PMC model) and computes how many simultaneous faulty executions a runtime
/// monitor can detect and uniquely identify (kappa), with a certificate.
#[derive(Parser, Debug)]
#[command(name = "persys-plan", version, after_help = MAIN_EXAMPLES)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    plan: PlanArgs,
}

/// The main job: `persys-plan SPEC --target-kappa K`.
#[derive(Args, Debug)]
struct PlanArgs {
    /// YAML system spec to plan for.
    #[arg(value_name = "SPEC")]
    spec: Option<PathBuf>,
    /// Find the cheapest test set whose design identifies any K faulty
    /// executions (K-diagnosable).
    #[arg(long, value_name = "K", conflicts_with_all = ["pareto", "budget"])]
    target_kappa: Option<usize>,
    /// Minimum cost for every kappa from 0 to the largest reachable.
    #[arg(long, conflicts_with = "budget")]
    pareto: bool,
    /// The largest kappa reachable within cost C, with its cheapest design.
    #[arg(long, value_name = "C")]
    budget: Option<f64>,
    #[command(flatten)]
    window: WindowArgs,
    #[command(flatten)]
    limits: LimitArgs,
    /// MILP solver.
    #[arg(long, value_enum, default_value_t = SolverArg::Highs)]
    solver: SolverArg,
    /// Wall-clock limit for the whole planning loop, in seconds.
    #[arg(long, value_name = "S", default_value_t = crate::plan::PlanSettings::DEFAULT_TIME_LIMIT_S)]
    time_limit: f64,
    /// Remove a candidate test (repeatable).
    #[arg(long, value_name = "TEST")]
    exclude: Vec<String>,
    /// Keep a candidate test in every plan (repeatable).
    #[arg(long, value_name = "TEST")]
    require: Vec<String>,
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
    /// Send the MILP solver's log to stderr.
    #[arg(long)]
    verbose: bool,
    /// Skip the validation of the design on synthetic syndromes.
    #[arg(long)]
    no_validate: bool,
    /// Syndromes per fault count in the validation.
    #[arg(long, value_name = "N", default_value_t = 1000)]
    validate_trials: usize,
    /// Seed of the validation.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Simulate a solver failure (for testing the failure paths).
    #[arg(long, value_enum, hide = true)]
    inject_fault: Option<FaultArg>,
    /// Also write the evidence report into DIR (with --target-kappa).
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum FaultArg {
    Milp,
    Lp,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum SolverArg {
    /// HiGHS (bundled).
    Highs,
    /// COIN-OR CBC (needs the `cbc` cargo feature).
    Cbc,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Validate a spec or an edge list and summarise it.
    #[command(
        after_help = "Examples:\n  persys-plan check specs/apollo-obstacles.yaml\n  persys-plan check --graph network.txt --json"
    )]
    Check(CheckArgs),
    /// Print the unrolled temporal diagnostic graph.
    #[command(
        after_help = "Examples:\n  persys-plan unroll specs/apollo-obstacles.yaml --format json\n  persys-plan unroll specs/apollo-obstacles.yaml --format dot | dot -Tpng > graph.png"
    )]
    Unroll(UnrollArgs),
    /// Compute the diagnosability kappa with a certificate.
    #[command(
        after_help = "Examples:\n  persys-plan kappa specs/apollo-obstacles.yaml\n  persys-plan kappa specs/apollo-obstacles.yaml --sweep-steps 1..5\n  persys-plan kappa --graph network.txt --method hakimi --json\n  persys-plan kappa specs/d13.yaml --show-syndrome"
    )]
    Kappa(KappaArgs),
    /// Identify the faulty executions from a syndrome (test outcomes).
    #[command(
        after_help = "Examples:\n  persys-plan identify specs/apollo-obstacles.yaml --syndrome outcomes.txt\n  persys-plan identify --graph net.txt --syndrome s.txt --max-faults 3 --json\n\nSyndrome file: one `TESTER TESTED OUTCOME` line per edge (0 = pass, 1 = fail)."
    )]
    Identify(IdentifyArgs),
    /// Check a design on synthetic syndromes: detection, exact
    /// identification and ambiguity rates per number of faults.
    #[command(
        after_help = "Examples:\n  persys-plan simulate specs/apollo-obstacles.yaml --faults 0..4 --trials 1000 --seed 7\n  persys-plan simulate --graph g15.txt --faults 0..10 --adversary worst --json"
    )]
    Simulate(SimulateArgs),
    /// Generate a graph as an edge list (random with exact kappa, or a
    /// classic family).
    #[command(
        after_help = "Examples:\n  persys-plan gen random --nodes 15 --kappa 5 --seed 1 > g15.txt\n  persys-plan gen hypercube --dim 4\n  persys-plan gen d1t --nodes 7 --t 3\n  persys-plan gen complete --nodes 9"
    )]
    Gen {
        #[command(subcommand)]
        family: GenFamily,
        /// Print the graph as one JSON document (`{"comment", "nodes", "edges"}`).
        #[arg(long, global = true)]
        json: bool,
    },
    /// Write the evidence report (HTML, Markdown, JSON, plots, DOT).
    #[command(
        after_help = "Examples:\n  persys-plan report specs/av-stack.yaml --target-kappa 2 --out report-av\n  persys-plan report specs/apollo-obstacles.yaml --target-kappa 2 --out r --seed 7 --validate-trials 2000"
    )]
    Report(ReportArgs),
    /// Print shell completions.
    #[command(
        after_help = "Example:\n  persys-plan completions bash > /etc/bash_completion.d/persys-plan"
    )]
    Completions {
        /// Shell to generate completions for.
        shell: clap_complete::Shell,
    },
}

#[derive(Subcommand, Debug)]
enum GenFamily {
    /// A random digraph with exactly the given kappa.
    #[command(
        after_help = "Example:\n  persys-plan gen random --nodes 15 --kappa 5 --seed 1 > g15.txt"
    )]
    Random {
        /// Number of nodes.
        #[arg(long)]
        nodes: usize,
        /// The kappa the graph must have exactly.
        #[arg(long)]
        kappa: usize,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// The hypercube Q_d, every link tested both ways.
    #[command(
        after_help = "Example:\n  persys-plan gen hypercube --dim 4 | persys-plan kappa --graph /dev/stdin"
    )]
    Hypercube {
        /// Dimension (2^d nodes, at most 16).
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16))]
        dim: u32,
    },
    /// Preparata's D_{1,t}: unit i tests units i+1..i+t (mod n).
    #[command(after_help = "Example:\n  persys-plan gen d1t --nodes 7 --t 3")]
    D1t {
        /// Number of units.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        nodes: u64,
        /// Tests per unit.
        #[arg(long)]
        t: usize,
    },
    /// The complete digraph K_n.
    #[command(after_help = "Example:\n  persys-plan gen complete --nodes 9")]
    Complete {
        /// Number of nodes.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=3000))]
        nodes: u64,
    },
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum AlgorithmArg {
    /// Branch and propagate: exact for any bound (default).
    Search,
    /// The polynomial implied-fault / vertex-cover identifier (exact for at
    /// most kappa faults).
    Matching,
}

#[derive(Args, Debug)]
struct IdentifyArgs {
    #[command(flatten)]
    input: InputArgs,
    /// The syndrome file.
    #[arg(long, value_name = "FILE")]
    syndrome: PathBuf,
    /// Bound T on the number of faulty executions (default: the graph's kappa).
    #[arg(long, value_name = "T")]
    max_faults: Option<usize>,
    /// Identification engine.
    #[arg(long, value_enum, default_value_t = AlgorithmArg::Search)]
    algorithm: AlgorithmArg,
    /// Search nodes before identification gives up.
    #[arg(long, value_name = "N", default_value_t = crate::identify::IdentifySettings::default().max_search_nodes)]
    max_search_nodes: u64,
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum AdversaryArg {
    Random,
    Pass,
    Fail,
    Worst,
}

#[derive(Args, Debug)]
struct SimulateArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Fault counts A..B (inclusive; default 0..kappa+2).
    #[arg(long, value_name = "A..B")]
    faults: Option<String>,
    /// Trials per fault count.
    #[arg(long, default_value_t = 1000)]
    trials: usize,
    /// Random seed (printed with the results).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// How faulty testers report.
    #[arg(long, value_enum, default_value_t = AdversaryArg::Random)]
    adversary: AdversaryArg,
    /// Identification bound T (default: the largest fault count, at least kappa).
    #[arg(long, value_name = "T")]
    max_faults: Option<usize>,
    /// Search nodes before one identification gives up.
    #[arg(long, value_name = "N", default_value_t = crate::identify::IdentifySettings::default().max_search_nodes)]
    max_search_nodes: u64,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
struct ReportArgs {
    #[command(flatten)]
    plan: PlanArgs,
    /// Directory to write the report into (created if needed).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

/// Where the graph comes from: a spec (unrolled) or a plain edge list.
#[derive(Args, Debug, Clone)]
struct InputArgs {
    /// YAML system spec.
    #[arg(value_name = "SPEC", required_unless_present = "graph")]
    spec: Option<PathBuf>,
    /// Read a plain edge list (`TESTER TESTED` per line) instead of a spec.
    #[arg(long, value_name = "FILE", conflicts_with = "spec")]
    graph: Option<PathBuf>,
    #[command(flatten)]
    window: WindowArgs,
    #[command(flatten)]
    limits: LimitArgs,
}

#[derive(Args, Debug, Clone)]
struct WindowArgs {
    /// Override the window: N periods of the slowest module.
    #[arg(long, value_name = "N", conflicts_with = "window_s")]
    steps: Option<u64>,
    /// Override the window: W seconds.
    #[arg(long = "window-s", value_name = "W")]
    window_s: Option<f64>,
}

#[derive(Args, Debug, Clone)]
struct LimitArgs {
    /// Largest unrolled or read graph, in nodes.
    #[arg(long, value_name = "N", default_value_t = Limits::DEFAULT_MAX_NODES)]
    max_nodes: usize,
    /// Largest unrolled or read graph, in edges.
    #[arg(long, value_name = "N", default_value_t = Limits::DEFAULT_MAX_EDGES)]
    max_edges: usize,
}

impl LimitArgs {
    fn limits(&self) -> Limits {
        Limits {
            max_nodes: self.max_nodes,
            max_edges: self.max_edges,
        }
    }
}

#[derive(Args, Debug)]
struct CheckArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Text,
    Json,
    Dot,
}

#[derive(Args, Debug)]
struct UnrollArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Same as `--format json`.
    #[arg(long, conflicts_with = "format")]
    json: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum MethodArg {
    /// Exact, polynomial (local augmenting flows).
    Flow,
    /// Exact, exponential reference (Hakimi-Amin conditions).
    Hakimi,
    /// Certified interval only.
    Bounds,
}

#[derive(Args, Debug)]
struct KappaArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Engine.
    #[arg(long, value_enum, default_value_t = MethodArg::Flow)]
    method: MethodArg,
    /// Print the common syndrome of the certificate pair.
    #[arg(long)]
    show_syndrome: bool,
    /// kappa for each window length A..B (steps, inclusive; `N` = 1..N).
    #[arg(long, value_name = "A..B", conflicts_with_all = ["steps", "window_s", "graph"])]
    sweep_steps: Option<String>,
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
}

/// A failure of a command, mapped to an exit code.
#[derive(Debug)]
pub(crate) enum CliError {
    /// Bad input (exit 2).
    Input(InputError),
    /// Internal or solver failure (exit 3).
    Internal(String),
}

impl From<InputError> for CliError {
    fn from(e: InputError) -> Self {
        CliError::Input(e)
    }
}

/// Parses the process arguments, runs the command, returns the exit code.
pub fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_INPUT } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        None if cli.plan.spec.is_some() => commands::plan(&cli.plan),
        None => {
            use clap::CommandFactory;
            let _ = Cli::command().print_help();
            return ExitCode::from(EXIT_INPUT);
        }
        Some(Command::Check(a)) => commands::check(&a),
        Some(Command::Unroll(a)) => commands::unroll(&a),
        Some(Command::Kappa(a)) => commands::kappa(&a),
        Some(Command::Identify(a)) => runtime::identify(&a),
        Some(Command::Simulate(a)) => runtime::simulate(&a),
        Some(Command::Gen { family, json }) => runtime::gen(&family, json),
        Some(Command::Report(a)) => commands::report(&a.plan, &a.out),
        Some(Command::Completions { shell }) => {
            use clap::CommandFactory;
            let mut cmd = Cli::command();
            clap_complete::generate(shell, &mut cmd, "persys-plan", &mut std::io::stdout());
            Ok(0)
        }
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(CliError::Input(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_INPUT)
        }
        Err(CliError::Internal(msg)) => {
            eprintln!("internal error: {msg}");
            ExitCode::from(EXIT_INTERNAL)
        }
    }
}
