//! State and checkpoint files (`regolith run --resume`, `start_from`, Python `set_state`):
//! the checkpoint and saved-state envelopes, and a calibration's `state.json`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regolith_io::calibrate::State;
use regolith_io::checkpoint::{Checkpoint, SavedState};

fuzz_target!(|data: &[u8]| {
    let _ = Checkpoint::decode(data);
    let _ = SavedState::decode(data);
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = serde_json::from_str::<State>(text);
    }
});
