//! The command line's shape: clap structs and the help texts, nothing else.
//!
//! Every example in an `after_help` text is run by a test from the
//! repository root (`tests/cli_help.rs`), so each must name files that exist
//! in the repository, use no shell pipes or redirections, and write only
//! outside the repository.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use persys_plan::analysis::Algorithm;
use persys_plan::choice::Choice;
use persys_plan::identify::IdentifySettings;
use persys_plan::kappa::Method;
use persys_plan::limits::Limits;
use persys_plan::plan::{PlanSettings, SolverChoice};
use persys_plan::simulate::Adversary;
use persys_plan::spec::FaultModel;
use persys_plan::unroll::windows::{Alignment, WindowSettings};

/// The main command's examples.
pub(crate) const MAIN_EXAMPLES: &str = "\
Examples:
  persys-plan specs/apollo-obstacles.yaml --target-kappa 2
  persys-plan specs/av-stack.yaml --pareto
  persys-plan specs/av-stack.yaml --budget 40 --json
  persys-plan specs/av-stack.yaml --target-kappa 2 --require camera_front-lidar
  persys-plan check specs/apollo-obstacles.yaml
  persys-plan kappa specs/apollo-obstacles.yaml --sweep-steps 1..4
  persys-plan kappa --graph examples/data/k5.txt --method hakimi
  persys-plan kappa specs/apollo-obstacles.yaml --certificate /tmp/pp-cert.json";

/// Design-time diagnosability planner for perception systems.
///
/// Describe modules, rates and candidate consistency tests in a YAML spec;
/// persys-plan unrolls it over a time window into a temporal diagnostic graph
/// (PMC model) and computes how many simultaneous faulty executions a runtime
/// monitor can detect and uniquely identify (kappa), with a certificate.
///
/// Exit codes: 0 success; 1 a negative answer (target unreachable, time
/// limit, ambiguous or over-budget); 2 invalid input or usage; 3 internal or
/// solver failure. When stdout is closed early (e.g. `| head`), output stops
/// quietly and the exit code is the one the command would have had.
#[derive(Parser, Debug)]
#[command(name = "persys-plan", version, after_help = MAIN_EXAMPLES)]
#[command(args_conflicts_with_subcommands = true)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub plan: PlanArgs,
}

/// The main job: `persys-plan SPEC --target-kappa K`.
#[derive(Args, Debug)]
pub(crate) struct PlanArgs {
    /// YAML system spec to plan for.
    #[arg(value_name = "SPEC")]
    pub spec: Option<PathBuf>,
    /// Find the cheapest test set whose design identifies any K faulty
    /// executions (K-diagnosable).
    #[arg(long, value_name = "K", conflicts_with_all = ["pareto", "budget"])]
    pub target_kappa: Option<usize>,
    /// Minimum cost for every kappa from 0 to the largest reachable.
    #[arg(long, conflicts_with = "budget")]
    pub pareto: bool,
    /// The largest kappa reachable within cost C, with its cheapest design.
    #[arg(long, value_name = "C")]
    pub budget: Option<f64>,
    /// Plan for the smallest kappa whose rate per hour of windows with more
    /// faults than kappa is at most R (needs the modules' fault
    /// probabilities; see `risk`).
    #[arg(long, value_name = "R", conflicts_with_all = ["target_kappa", "pareto", "budget"])]
    pub target_rate: Option<f64>,
    /// Plan for robustness: the cheapest design that stays K-diagnosable
    /// after losing any one of its tests (with --target-kappa or --pareto).
    #[arg(long, conflicts_with = "budget")]
    pub robust: bool,
    /// With --target-kappa: also report what losing one of the design's
    /// tests, or one outcome, does to the design's kappa.
    #[arg(long, conflicts_with_all = ["pareto", "budget"])]
    pub critical: bool,
    /// Also give the design's decision delays under the target kappa (as
    /// `delays` does; on whenever a module has `ftti_s`), and exit 1 when a
    /// module misses its FTTI.
    #[arg(long, conflicts_with = "pareto")]
    pub delays: bool,
    /// With --target-kappa: the cheapest design whose identification
    /// delays also meet every module's `ftti_s` (after
    /// `monitor.reaction_s`), under the policy that each execution is
    /// decided in the last evaluated window ending by its deadline.
    #[arg(long, conflicts_with_all = ["pareto", "budget", "target_rate"])]
    pub max_delay: bool,
    /// Skip the validation of the design on synthetic syndromes.
    #[arg(long)]
    pub no_validate: bool,
    /// Write the design's two-sided certificate to FILE (needs
    /// --target-kappa).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["pareto", "budget"])]
    pub certificate: Option<PathBuf>,
    /// Write the design as a spec with only its tests to FILE (YAML; every
    /// command accepts it like any spec).
    #[arg(long, value_name = "FILE.yaml", conflicts_with = "pareto")]
    pub export_design: Option<PathBuf>,
    /// Also write the evidence report into DIR (needs --target-kappa).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["pareto", "budget"])]
    pub report: Option<PathBuf>,
    #[command(flatten)]
    pub windows: AlignmentArgs,
    #[command(flatten)]
    pub options: PlanOptions,
}

/// Options the main job and `report` share.
#[derive(Args, Debug, Clone)]
pub(crate) struct PlanOptions {
    #[command(flatten)]
    pub window: WindowArgs,
    #[command(flatten)]
    pub limits: LimitArgs,
    /// MILP solver.
    #[arg(long, value_parser = choice::<SolverChoice>(), default_value = "highs")]
    pub solver: SolverChoice,
    /// Wall-clock limit for the whole planning loop, in seconds.
    #[arg(long, value_name = "S", default_value_t = PlanSettings::DEFAULT_TIME_LIMIT_S)]
    pub time_limit: f64,
    /// Count the designs of the optimal cost up to N, the design included
    /// (each count is one more MILP).
    #[arg(long, value_name = "N", default_value_t = persys_plan::plan::TIE_LIMIT as u64, value_parser = clap::value_parser!(u64).range(1..))]
    pub tie_limit: u64,
    /// Branch-and-bound nodes each tie query may explore (a limit in work,
    /// so the answer does not depend on the machine's load); 0: no tie
    /// query goes to the MILP, so the design is the first of those found.
    #[arg(long, value_name = "N", default_value_t = persys_plan::plan::TIE_NODES)]
    pub tie_nodes: u64,
    /// Remove a candidate test (repeatable).
    #[arg(long, value_name = "TEST")]
    pub exclude: Vec<String>,
    /// Keep a candidate test in every plan (repeatable).
    #[arg(long, value_name = "TEST")]
    pub require: Vec<String>,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
    /// Send the MILP solver's log to stderr.
    #[arg(long)]
    pub verbose: bool,
    /// Syndromes per fault count in the validation.
    #[arg(long, value_name = "N", default_value_t = persys_plan::analysis::ValidationSettings::default().trials)]
    pub validate_trials: usize,
    /// Seed of the validation.
    #[arg(long, default_value_t = persys_plan::analysis::ValidationSettings::default().seed)]
    pub seed: u64,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// With a report: write into a non-empty folder that holds no earlier
    /// report of persys-plan (its files stay beside the report's).
    #[arg(long)]
    pub force: bool,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    /// Validate a spec or an edge list and summarise it.
    #[command(
        after_help = "Examples:\n  persys-plan check specs/apollo-obstacles.yaml\n  persys-plan check --graph examples/data/k5.txt --json"
    )]
    Check(CheckArgs),
    /// Print the unrolled temporal diagnostic graph.
    #[command(
        after_help = "Examples:\n  persys-plan unroll specs/apollo-obstacles.yaml --format json\n  persys-plan unroll specs/apollo-localization.yaml --format dot"
    )]
    Unroll(UnrollArgs),
    /// Compute the diagnosability kappa with a certificate.
    #[command(
        after_help = "Examples:\n  persys-plan kappa specs/apollo-obstacles.yaml\n  persys-plan kappa specs/apollo-obstacles.yaml --sweep-steps 1..5\n  persys-plan kappa --graph examples/data/k5.txt --method hakimi --json\n  persys-plan kappa specs/d13-seven-units.yaml --show-syndrome"
    )]
    Kappa(KappaArgs),
    /// Check a certificate file: both halves, and optionally that it is the
    /// certificate of a given spec or edge list.
    #[command(
        after_help = "Examples:\n  persys-plan verify examples/data/k5.cert.json\n  persys-plan verify examples/data/k5.cert.json --graph examples/data/k5.txt\n\nExit 0 when valid, 1 with the first violation in words when not."
    )]
    Verify(VerifyArgs),
    /// Identify the faulty executions from a syndrome (test outcomes).
    #[command(
        after_help = "Examples:\n  persys-plan identify --graph examples/data/k5.txt --syndrome examples/data/k5.syn\n  persys-plan identify --graph examples/data/k5.txt --syndrome examples/data/k5.syn --json\n\nSyndrome file: one `TESTER TESTED OUTCOME` line per edge (0 = pass, 1 = fail)."
    )]
    Identify(IdentifyArgs),
    /// Check a design on synthetic syndromes: detection, exact
    /// identification and ambiguity rates per number of faults.
    #[command(
        after_help = "Examples:\n  persys-plan simulate specs/apollo-obstacles.yaml --faults 0..4 --trials 1000 --seed 7\n  persys-plan simulate --graph examples/data/k5.txt --faults 0..3 --adversary worst --json"
    )]
    Simulate(SimulateArgs),
    /// How often more than kappa faults occur per hour, from the modules'
    /// fault probabilities, and how often the monitor is then wrong.
    #[command(
        after_help = "Examples:\n  persys-plan risk examples/data/av-stack-rates.yaml\n  persys-plan risk examples/data/av-stack-rates.yaml --target-rate 1e-8 --json\n\nEvery module needs `fault_probability` (or a top-level default); see docs/spec.md."
    )]
    Risk(RiskArgs),
    /// When each fault is decided: every module's detection and
    /// identification delays over the windows the monitor evaluates,
    /// against its `ftti_s`.
    #[command(
        after_help = "Examples:\n  persys-plan delays specs/av-stack.yaml\n  persys-plan delays specs/av-stack.yaml --bound 1 --json\n\nExit 1 when a module with `ftti_s` misses it."
    )]
    Delays(DelaysArgs),
    /// Generate a graph as an edge list (random with exact kappa, or a
    /// classic family).
    #[command(
        after_help = "Examples:\n  persys-plan gen random --nodes 15 --kappa 5 --seed 1\n  persys-plan gen hypercube --dim 4\n  persys-plan gen d1t --nodes 7 --t 3\n  persys-plan gen complete --nodes 9 --json"
    )]
    Gen {
        #[command(subcommand)]
        family: GenFamily,
        /// Print the graph as one JSON document (`persys-plan/graph/1`).
        #[arg(long, global = true)]
        json: bool,
    },
    /// Write the evidence report (HTML, Markdown, JSON, plots, DOT).
    #[command(
        after_help = "Examples:\n  persys-plan report specs/av-stack.yaml --target-kappa 2 --out /tmp/pp-av\n  persys-plan report specs/apollo-obstacles.yaml --target-kappa 2 --out /tmp/pp-obs --seed 7"
    )]
    Report(ReportArgs),
    /// Print shell completions.
    #[command(after_help = "Example:\n  persys-plan completions bash")]
    Completions {
        /// Shell to generate completions for.
        shell: clap_complete::Shell,
    },
}

#[derive(Subcommand, Debug)]
pub(crate) enum GenFamily {
    /// A random digraph with exactly the given kappa.
    #[command(after_help = "Example:\n  persys-plan gen random --nodes 15 --kappa 5 --seed 1")]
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
    #[command(after_help = "Example:\n  persys-plan gen hypercube --dim 4")]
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
    /// A seeded full-stack spec (YAML) for planning at scale: rates from
    /// 5 to 100 Hz, half symmetric comparisons, three tenths input checks,
    /// one fifth temporal tests, costs 0.5 to 5.
    #[command(
        after_help = "Example:\n  persys-plan gen spec --modules 100 --tests 1500 --steps 10 --seed 1"
    )]
    Spec {
        /// Number of modules.
        #[arg(long, value_parser = clap::value_parser!(u64).range(2..=10_000))]
        modules: u64,
        /// Number of candidate tests.
        #[arg(long, value_parser = clap::value_parser!(u64).range(0..=200_000))]
        tests: u64,
        /// Window length in steps of the slowest module.
        #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=1000))]
        steps: u64,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

#[derive(Args, Debug)]
pub(crate) struct IdentifyArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// The syndrome file.
    #[arg(long, value_name = "FILE")]
    pub syndrome: PathBuf,
    /// The syndrome belongs to the window [S, S + W) of the running
    /// schedule (seconds, in [0, hyperperiod)), not the start-up window.
    #[arg(long, value_name = "S")]
    pub offset: Option<f64>,
    /// Bound T on the number of faulty executions (default: the graph's kappa).
    #[arg(long, value_name = "T")]
    pub max_faults: Option<usize>,
    /// Identification engine.
    #[arg(long, value_parser = choice::<Algorithm>(), default_value = "search")]
    pub algorithm: Algorithm,
    /// Search nodes before identification gives up.
    #[arg(long, value_name = "N", default_value_t = IdentifySettings::default().max_search_nodes)]
    pub max_search_nodes: u64,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub(crate) struct SimulateArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Fault counts A..B (inclusive; default 0..kappa+2).
    #[arg(long, value_name = "A..B")]
    pub faults: Option<String>,
    /// Simulate the window [S, S + W) of the running schedule (seconds, in
    /// [0, hyperperiod)), not the start-up window.
    #[arg(long, value_name = "S")]
    pub offset: Option<f64>,
    /// Trials per fault count.
    #[arg(long, default_value_t = 1000)]
    pub trials: usize,
    /// Random seed (printed with the results).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// How faulty testers report.
    #[arg(long, value_parser = choice::<Adversary>(), default_value = "random")]
    pub adversary: Adversary,
    /// Identification bound T (default: the largest fault count, at least kappa).
    #[arg(long, value_name = "T")]
    pub max_faults: Option<usize>,
    /// Search nodes before one identification (or worst-case partner
    /// search) gives up; such trials are counted as `limit`, never guessed.
    #[arg(long, value_name = "N", default_value_t = IdentifySettings::default().max_search_nodes)]
    pub max_search_nodes: u64,
    /// Drop each test outcome with probability P (seeded), as tests that
    /// did not run.
    #[arg(long, value_name = "P", default_value_t = 0.0)]
    pub missing: f64,
    /// Enumerate every fault set of each size instead of sampling
    /// (exact figures for small designs; --trials is then ignored).
    #[arg(long)]
    pub all_fault_sets: bool,
    /// Most fault sets --all-fault-sets may enumerate.
    #[arg(long, value_name = "N", default_value_t = persys_plan::analysis::DEFAULT_MAX_FAULT_SETS)]
    pub max_fault_sets: u64,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `persys-plan report SPEC --target-kappa K --out DIR`.
#[derive(Args, Debug)]
pub(crate) struct ReportArgs {
    /// YAML system spec.
    #[arg(value_name = "SPEC")]
    pub spec: PathBuf,
    /// The target kappa the report plans for.
    #[arg(long, value_name = "K")]
    pub target_kappa: usize,
    /// Directory to write the report into (created if needed).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub options: PlanOptions,
    #[command(flatten)]
    pub windows: AlignmentArgs,
}

/// Where the graph comes from: a spec (unrolled) or a plain edge list.
#[derive(Args, Debug, Clone)]
pub(crate) struct InputArgs {
    /// YAML system spec.
    #[arg(value_name = "SPEC", required_unless_present = "graph")]
    pub spec: Option<PathBuf>,
    /// Read a plain edge list (`TESTER TESTED` per line) instead of a spec.
    #[arg(long, value_name = "FILE", conflicts_with = "spec")]
    pub graph: Option<PathBuf>,
    #[command(flatten)]
    pub window: WindowArgs,
    #[command(flatten)]
    pub limits: LimitArgs,
}

#[derive(Args, Debug, Clone)]
pub(crate) struct WindowArgs {
    /// Override the window: N periods of the slowest module.
    #[arg(long, value_name = "N", conflicts_with = "window_s")]
    pub steps: Option<u64>,
    /// Override the window: W seconds.
    #[arg(long = "window-s", value_name = "W")]
    pub window_s: Option<f64>,
    /// Override every module's fault kind: `execution` (each execution
    /// fails on its own) or `module` (all of a module's executions fail
    /// together; kappa then counts faulty modules).
    #[arg(long, value_parser = choice::<FaultModel>(), value_name = "MODEL")]
    pub fault_model: Option<FaultModel>,
}

#[derive(Args, Debug, Clone)]
pub(crate) struct LimitArgs {
    /// Largest unrolled or read graph, in nodes (at most 2147483647).
    #[arg(long, value_name = "N", default_value_t = Limits::DEFAULT_MAX_NODES as u64,
          value_parser = clap::value_parser!(u64).range(0..=Limits::MAX_LIMIT as u64))]
    pub max_nodes: u64,
    /// Largest unrolled or read graph, in edges (at most 2147483647).
    #[arg(long, value_name = "N", default_value_t = Limits::DEFAULT_MAX_EDGES as u64,
          value_parser = clap::value_parser!(u64).range(0..=Limits::MAX_LIMIT as u64))]
    pub max_edges: u64,
}

impl LimitArgs {
    pub fn limits(&self) -> Limits {
        // The parser holds both to `Limits::MAX_LIMIT`, which a `usize`
        // holds on every target the graphs' arrays fit.
        Limits {
            max_nodes: usize::try_from(self.max_nodes).unwrap_or(Limits::MAX_LIMIT),
            max_edges: usize::try_from(self.max_edges).unwrap_or(Limits::MAX_LIMIT),
        }
    }
}

#[derive(Args, Debug)]
pub(crate) struct VerifyArgs {
    /// The certificate file.
    #[arg(value_name = "CERT")]
    pub certificate: PathBuf,
    /// The spec the certificate claims to certify (its unrolled graph).
    #[arg(value_name = "SPEC", conflicts_with = "graph")]
    pub spec: Option<PathBuf>,
    /// The edge list the certificate claims to certify.
    #[arg(long, value_name = "FILE")]
    pub graph: Option<PathBuf>,
    #[command(flatten)]
    pub window: WindowArgs,
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub(crate) struct CheckArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Format {
    Text,
    Json,
    Dot,
}

#[derive(Args, Debug)]
pub(crate) struct UnrollArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Same as `--format json`.
    #[arg(long, conflicts_with = "format")]
    pub json: bool,
    /// With `--format dot`: the module view (modules as nodes, candidate
    /// tests as labelled arcs) instead of one node per execution.
    #[arg(long)]
    pub modules: bool,
    /// The window [S, S + W) a running monitor evaluates at offset S
    /// (seconds, in [0, hyperperiod)), instead of the start-up window.
    #[arg(long, value_name = "S", conflicts_with = "windows")]
    pub offset: Option<f64>,
    /// List every distinct window over one hyperperiod: offset, nodes,
    /// edges and kappa.
    #[arg(long)]
    pub windows: bool,
    /// Most windows enumerated by `--windows`.
    #[arg(long, value_name = "N", default_value_t = WindowSettings::DEFAULT_MAX_WINDOWS)]
    pub max_windows: usize,
}

/// `delays`.
#[derive(Args, Debug)]
pub(crate) struct DelaysArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// The bound K (default: kappa over the windows).
    #[arg(long, value_name = "K")]
    pub bound: Option<usize>,
    #[command(flatten)]
    pub windows: AlignmentArgs,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `risk`.
#[derive(Args, Debug)]
pub(crate) struct RiskArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// The monitor's bound T for the beyond-bound figure (default: kappa).
    #[arg(long, value_name = "K")]
    pub bound: Option<usize>,
    /// A target rate per hour: also print the smallest kappa meeting it.
    #[arg(long, value_name = "R")]
    pub target_rate: Option<f64>,
    /// Fault sets drawn beyond the bound.
    #[arg(long, value_name = "N", default_value_t = persys_plan::analysis::RiskJob::DEFAULT_TRIALS)]
    pub trials: usize,
    /// Seed of the draws.
    #[arg(long, default_value_t = persys_plan::analysis::RiskJob::default().seed)]
    pub seed: u64,
    #[command(flatten)]
    pub windows: AlignmentArgs,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Which windows an answer covers (docs/theory.md §13).
#[derive(Args, Debug, Clone)]
pub(crate) struct AlignmentArgs {
    /// `every`: every distinct window [s, s + W) over one hyperperiod,
    /// what a monitor evaluating at any instant sees; `monitor`: the
    /// windows of the spec's `monitor:` schedule; `start`: the start-up
    /// window [0, W) alone, where every module starts at its phase (no
    /// running monitor sees it again). Default: `monitor` when the spec has
    /// a `monitor:` block, `every` otherwise.
    #[arg(long, value_parser = choice::<Alignment>())]
    pub alignment: Option<Alignment>,
    /// Most windows (or monitor evaluations per cycle) enumerated.
    #[arg(long, value_name = "N", default_value_t = WindowSettings::DEFAULT_MAX_WINDOWS)]
    pub max_windows: usize,
}

impl AlignmentArgs {
    pub fn settings(&self) -> WindowSettings {
        WindowSettings {
            alignment: self.alignment,
            max_windows: self.max_windows,
        }
    }
}

#[derive(Args, Debug)]
pub(crate) struct KappaArgs {
    #[command(flatten)]
    pub input: InputArgs,
    #[command(flatten)]
    pub windows: AlignmentArgs,
    /// Engine.
    #[arg(long, value_parser = choice::<Method>(), default_value = "flow")]
    pub method: Method,
    /// Print the common syndrome of the certificate pair.
    #[arg(long)]
    pub show_syndrome: bool,
    /// kappa for each window length A..B (steps, inclusive; `N` = 1..N).
    #[arg(long, value_name = "A..B", conflicts_with_all = ["steps", "window_s", "graph", "certificate"])]
    pub sweep_steps: Option<String>,
    /// Write the two-sided certificate (kappa is not higher, and not
    /// lower) to FILE, for `persys-plan verify` or an independent checker.
    #[arg(long, value_name = "FILE")]
    pub certificate: Option<PathBuf>,
    /// Local diagnosability: kappa of every execution and every module,
    /// with the set that limits each (the weak spots).
    #[arg(long)]
    pub local: bool,
    /// The tests and outcomes whose loss lowers kappa, kappa with any one
    /// test lost and with any one outcome missing.
    #[arg(long)]
    pub critical: bool,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The value parser of a setting chosen by name ([`Choice`]): its
/// spellings and their help in `--help`, the library's own message for a
/// name that is not a choice.
#[derive(Clone)]
pub(crate) struct ChoiceParser<T>(std::marker::PhantomData<T>);

/// [`ChoiceParser`] for `T`.
pub(crate) fn choice<T>() -> ChoiceParser<T> {
    ChoiceParser(std::marker::PhantomData)
}

impl<T: Choice + Clone + Send + Sync> clap::builder::TypedValueParser for ChoiceParser<T> {
    type Value = T;
    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        let text = value.to_string_lossy();
        T::parse(&text).map_err(|e| {
            let flag = arg.map_or_else(String::new, |a| format!("{a}: "));
            clap::Error::raw(clap::error::ErrorKind::InvalidValue, format!("{flag}{e}\n"))
                .with_cmd(cmd)
        })
    }
    fn possible_values(
        &self,
    ) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(T::ALL.iter().map(|c| {
            clap::builder::PossibleValue::new(c.spelling()).help(c.help())
        })))
    }
}
