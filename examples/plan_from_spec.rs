//! Plan the cheapest test set for a bundled spec and read the result.
//!
//! Run with `cargo run --example plan_from_spec -- specs/av-stack.yaml 2`.

use persys_plan::limits::Limits;
use persys_plan::plan::{PlanSettings, PlanStatus, Planner};
use persys_plan::spec::Spec;
use persys_plan::unroll::unroll;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "specs/apollo-obstacles.yaml".into());
    let target: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(2);
    let spec = match Spec::from_path(std::path::Path::new(&path)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let unrolled = match unroll(&spec, &Limits::default(), &path) {
        Ok(u) => u,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let mut planner = Planner::new(&spec, &unrolled, &PlanSettings::new()).expect("valid settings");
    let out = planner.plan(target).expect("solver available");
    match out.status {
        PlanStatus::Optimal => {
            println!(
                "{}: kappa {} reached with {} tests at cost {} (LP bound {})",
                spec.name(),
                out.kappa.unwrap_or(0),
                out.selected.len(),
                out.cost.unwrap_or(0.0),
                out.lp_bound.unwrap_or(0.0)
            );
            for t in &out.selected {
                let test = spec.test(*t);
                println!("  {:<32} cost {}", test.name(), test.cost());
            }
        }
        PlanStatus::Unreachable => println!(
            "{}: kappa {target} is unreachable; the candidates reach {}",
            spec.name(),
            out.max_reachable.unwrap_or(0)
        ),
        PlanStatus::TimeLimit | PlanStatus::SolverError => println!(
            "{}: best design found costs {:?} (optimality not proven: {})",
            spec.name(),
            out.cost,
            out.solver_error.as_deref().unwrap_or("time limit")
        ),
    }
}
