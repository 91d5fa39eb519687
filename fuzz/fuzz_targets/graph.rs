//! Edge-list reader on arbitrary bytes; kappa and bounds on what parses.
#![no_main]

use libfuzzer_sys::fuzz_target;
use persys_plan::graph::parse_edge_list;
use persys_plan::limits::Limits;

fuzz_target!(|data: &[u8]| {
    let limits = Limits { max_nodes: 500, max_edges: 5_000 };
    if let Ok(g) = parse_edge_list(data, "fuzz.txt", &limits) {
        if let Ok(r) = persys_plan::kappa::kappa(&g) {
            let k = r.kappa.unwrap_or(0);
            assert!(r.lower_bound <= k && k <= r.upper_bound);
            assert!(r.witness.map_or(true, |w| w.verify(&g)));
        }
    }
});
