//! Syndrome reader on arbitrary bytes against a fixed graph (K_5), and
//! identification of whatever parses.
#![no_main]

use libfuzzer_sys::fuzz_target;
use persys_plan::graph::DiagGraph;
use persys_plan::identify::{identify, parse_syndrome, IdentifySettings};

fuzz_target!(|data: &[u8]| {
    let names = (0..5).map(|i| format!("p{i}")).collect();
    let g = DiagGraph::from_edges(
        names,
        (0..5u32).flat_map(|u| (0..5u32).filter(move |&v| v != u).map(move |v| (u, v))),
    )
    .unwrap();
    if let Ok(s) = parse_syndrome(data, "fuzz.syn", &g) {
        let _ = identify(&g, &s, 4, &IdentifySettings::default());
    }
});
