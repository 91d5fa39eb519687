//! Build a diagnostic graph in code, compute its kappa, and check the
//! certificate independently.
//!
//! Run with `cargo run --example kappa_certificate`.

use persys_plan::analysis::certified_kappa;
use persys_plan::graph::DiagGraph;
use persys_plan::kappa::kappa_hakimi;

fn main() {
    // Three sensors compare outputs pairwise; a fusion node judges each of
    // them; a watchdog judges the fusion node.
    let names: Vec<String> = ["lidar", "radar", "camera", "fusion", "watchdog"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let edges = [
        (0, 1),
        (1, 0),
        (1, 2),
        (2, 1),
        (2, 0),
        (0, 2), // pairwise comparisons
        (3, 0),
        (3, 1),
        (3, 2), // fusion judges its inputs
        (4, 3),
        (0, 3),
        (1, 3), // who checks the fusion
        (3, 4),
        (2, 4), // who checks the watchdog
    ];
    let g = DiagGraph::from_edges(names, edges).expect("valid graph");
    // The analysis layer checks the certificate before returning it.
    let r = certified_kappa(&g).expect("non-empty graph");
    let k = r.kappa();
    let b = r.bounds();
    println!("kappa = {k} (bounds [{}, {}])", b.lower, b.upper);
    println!(
        "Hakimi-Amin reference agrees: {}",
        kappa_hakimi(&g).ok() == Some(k)
    );
    let w = r.witness();
    let show = |s: &[persys_plan::graph::NodeId]| {
        s.iter().map(|&v| g.name(v)).collect::<Vec<_>>().join(", ")
    };
    println!("these fault sets share a syndrome, so kappa < {}:", k + 1);
    println!("  F1 = {{{}}}", show(w.f1()));
    println!("  F2 = {{{}}}", show(w.f2()));
    println!("independent check: {}", w.verify(&g));
}
