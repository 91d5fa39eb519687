//! Plan the cheapest test set for a bundled spec and read the result,
//! through the analysis layer the command line uses.
//!
//! Run with `cargo run --example plan_from_spec -- specs/av-stack.yaml 2`.

use persys_plan::analysis::{planner, Loaded};
use persys_plan::limits::Limits;
use persys_plan::plan::{PlanResult, PlanSettings};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "specs/apollo-obstacles.yaml".into());
    let target: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(2);
    let loaded = match Loaded::spec_file(std::path::Path::new(&path), None, Limits::default()) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let spec = loaded.spec();
    let mut planner = planner(&loaded, &PlanSettings::new()).expect("valid settings");
    let out = planner.plan(target).expect("solver available");
    match out.result() {
        PlanResult::Optimal {
            design,
            lp_bound,
            ties,
        } => {
            println!(
                "{}: kappa {} reached with {} tests at cost {} (LP bound {:?}; {} design{} of this cost{})",
                spec.name(),
                design.kappa(),
                design.selected().len(),
                design.cost(),
                lp_bound.value(),
                ties.designs(),
                if ties.designs() == 1 { "" } else { "s" },
                if ties.all() { "" } else { " at least" }
            );
            for &t in design.selected() {
                let test = spec.test(t);
                let req = if design.is_required(t) {
                    " (required)"
                } else {
                    ""
                };
                println!("  {:<32} cost {}{req}", test.name(), test.cost());
            }
        }
        PlanResult::Unreachable { max_kappa, .. } => println!(
            "{}: kappa {target} is unreachable; the candidates reach {}",
            spec.name(),
            max_kappa.kappa()
        ),
        PlanResult::Undecided { .. } => println!(
            "{}: time limit before deciding whether kappa {target} is reachable robustly",
            spec.name()
        ),
        PlanResult::TimeLimit { design, .. } => println!(
            "{}: best design found costs {} (time limit: optimality not proven)",
            spec.name(),
            design.cost()
        ),
        PlanResult::SolverFailed { design, error, .. } => println!(
            "{}: fallback design costs {} (solver failed: {error}; optimality not proven)",
            spec.name(),
            design.cost()
        ),
    }
}
