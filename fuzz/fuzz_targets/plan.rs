//! Calibration and optimisation plans (`Plan::from_toml` for both commands), then the first
//! generation a fresh state plans from a valid one (CMA-ES or the Saltelli screening).
#![no_main]

use libfuzzer_sys::fuzz_target;
use regolith_io::calibrate::plan::{Command, Plan};
use regolith_io::calibrate::State;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let dir = std::env::temp_dir();
    for command in [Command::Calibrate, Command::Optimize] {
        if let Ok(plan) = Plan::from_toml(text, "fuzz-plan.toml", &dir, command) {
            let state = State::new(&plan, text);
            let _ = state.next(&plan);
            let _ = plan.check_figures(&["runout_normalized".into()], &["energy".into()]);
        }
    }
});
