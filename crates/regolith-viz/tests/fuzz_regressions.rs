//! Inputs that made the frame reader of `regolith render` panic (found by `fuzz/`, target
//! `frame`, or written after its findings): each is refused with an error now.

use regolith_viz::frame::parse_frame;
use regolith_viz::{frame_chains, pictures};
use std::path::Path;

fn input(name: &str) -> Vec<u8> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_inputs/frame")
        .join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn refused(name: &str) -> String {
    parse_frame(&input(name)).expect_err(name)
}

/// Every kept input goes through what the fuzz target does, without a panic.
#[test]
fn every_kept_frame_input_returns() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_inputs/frame");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let bytes = std::fs::read(e.unwrap().path()).unwrap();
        if let Ok(f) = parse_frame(&bytes) {
            let _ = pictures::bed_bounds(&f);
            let _ = frame_chains(&f).count();
        }
        n += 1;
    }
    assert!(n >= 4);
}

/// A corrupt length in an array's header: `offset + 8 + length` overflowed.
#[test]
fn corrupt_array_length_is_past_the_end() {
    let e = refused("offset-overflow.vtp");
    assert!(e.contains("past the end of the file"), "{e}");
}

/// `offset = 2^64 - 1`: `offset + 8` overflowed.
#[test]
fn huge_offset_is_past_the_end() {
    assert_eq!(
        refused("huge-offset.vtp"),
        "array FieldData/TIME: offset past the end of the file"
    );
}

/// `NumberOfPoints = 2^64 - 1`: points x components overflowed.
#[test]
fn huge_point_count_is_refused() {
    let e = refused("huge-points.vtp");
    assert!(e.starts_with("array Points/Points holds 39 values"), "{e}");
}

/// `NumberOfLines = 2^63`: 2 x lines overflowed.
#[test]
fn huge_line_count_is_refused() {
    let e = refused("huge-lines.vtp");
    assert!(
        e.starts_with("array Lines/connectivity holds 24 values"),
        "{e}"
    );
}
