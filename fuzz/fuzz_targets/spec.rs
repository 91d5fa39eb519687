//! Spec parser, validator and unroller on arbitrary bytes; kappa on what
//! unrolls. Small limits keep each input fast.
#![no_main]

use libfuzzer_sys::fuzz_target;
use persys_plan::limits::Limits;
use persys_plan::spec::Spec;

fuzz_target!(|data: &[u8]| {
    if let Ok(spec) = Spec::from_yaml_bytes(data, "fuzz.yaml") {
        let limits = Limits { max_nodes: 2_000, max_edges: 20_000 };
        if let Ok(u) = persys_plan::unroll::unroll(&spec, &limits, "fuzz.yaml") {
            let _ = persys_plan::kappa::kappa(u.graph());
        }
    }
});
