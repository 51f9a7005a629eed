//! The `.vtp` frame reader of `regolith render`, and what render computes from a frame
//! before drawing it (the bed window, the force chains).
#![no_main]

use libfuzzer_sys::fuzz_target;
use regolith_viz::frame::parse_frame;
use regolith_viz::{frame_chains, pictures};

fuzz_target!(|data: &[u8]| {
    let Ok(f) = parse_frame(data) else {
        return;
    };
    let _ = f.grain_count();
    for k in 0..f.len() {
        let _ = (f.contact_magnitude(k), f.total_magnitude(k));
    }
    let _ = pictures::bed_bounds(&f);
    let c = frame_chains(&f);
    let _ = (
        c.count(),
        c.mean_length(),
        c.max_length(),
        c.fraction_in_chains(),
    );
});
