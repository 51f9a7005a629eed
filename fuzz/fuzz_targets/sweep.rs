//! The sweep-file parser, the case plan, and each case's scenario as `regolith sweep` builds
//! it (the base's text with the case's `KEY=VALUE` overrides).
#![no_main]

use libfuzzer_sys::fuzz_target;
use regolith_io::scenario::{builtin, Scenario};
use regolith_io::sweep::{Shard, SweepSpec};

/// A base that is neither a built-in nor readable here stands for this file.
const FILE_BASE: &str = "scenario = \"bed\"\n[bed]\nlength = 0.02\ndepth = 0.01\n";

/// Cases resolved per input (the plan itself is made in full).
const MAX_CASES: usize = 4;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(spec) = SweepSpec::from_toml(text, "fuzz-sweep.toml") else {
        return;
    };
    let _ = spec.describe();
    let Ok(cases) = spec.cases() else {
        return;
    };
    let base = builtin::text(&spec.base).unwrap_or(FILE_BASE);
    let shard = Shard::parse("1/2").expect("valid shard");
    for case in cases.iter().take(MAX_CASES) {
        let _ = shard.contains(case.index);
        let overrides = case.overrides(&spec);
        if let Ok(s) = Scenario::from_toml(base, &spec.base, &overrides) {
            let _ = s.to_toml();
        }
    }
});
