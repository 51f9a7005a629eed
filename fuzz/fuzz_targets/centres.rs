//! The disk-centres reader of `photoelastic solve`/`g2 --centers` (PEGS's `x y r edge` text,
//! CSV with x, y, r columns, or a ground-truth JSON), then the check against a picture.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regolith_photoelastic::centres::{check_inside, parse_centres};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(centres) = parse_centres(text) {
        let _ = check_inside(&centres, 900, 800);
    }
});
