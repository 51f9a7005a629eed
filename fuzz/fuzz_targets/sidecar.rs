//! The photoelastic sidecar JSON (`NNNNNN.json` beside a rendered picture, read by `solve`
//! and `g2` for centres, scale and fringe value) through the centres reader and the keys the
//! solver reads.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regolith_photoelastic::centres::parse_centres;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(text) else {
        return;
    };
    let _ = (v["px_per_m"].as_f64(), v["fsigma"][1].as_f64());
    let _ = parse_centres(text);
});
