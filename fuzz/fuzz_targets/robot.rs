//! A robot description as `regolith run` reads it for the `robot` kind, then its world.
//!
//! Input: UTF-8 text. Up to the first NUL byte it is the scenario file (its `[[links]]`,
//! `[[joints]]` and key tables); after it, each line is one `--set KEY=VALUE` argument (at most
//! 8). A file with no `scenario = ...` line is read as naming the `robot` kind, so that the
//! fuzzer spends its mutations on the description rather than on the kind's name.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regolith_io::scenario::Scenario;
use regolith_testbeds::robot::{build, RobotParams};

/// Beds up to this many cells (length x depth / rmin^2) are built.
const MAX_CELLS: f64 = 5e4;

/// Robots lined with up to this many circles are built.
const MAX_CIRCLES: usize = 12_000;

/// Whether the world of `p` is cheap enough to build on every input.
fn small_enough(p: &RobotParams) -> bool {
    let (rmin, _) = p.bed.radius_range();
    let cells = p.bed.length * p.bed.depth / (rmin * rmin);
    if !(cells.is_finite() && cells <= MAX_CELLS) {
        return false;
    }
    match build::geometry(p) {
        Ok((bodies, _, _)) => bodies.iter().map(|b| b.circles.len()).sum::<usize>() <= MAX_CIRCLES,
        Err(_) => false,
    }
}

/// `p` with its defaults written out, as the resolved file writes them (`robot.circle_radius`
/// is the bed's grain radius when not given).
fn explicit(p: &RobotParams) -> RobotParams {
    let mut q = p.clone();
    q.circle_radius = Some(p.circle_radius.unwrap_or_else(|| p.bed.radius_range().1));
    q
}

/// The scenario file: the text as given, naming the robot kind when it names none.
fn scenario_text(file: &str) -> String {
    let names_kind = file.lines().any(|l| l.trim_start().starts_with("scenario"));
    if names_kind {
        file.to_string()
    } else {
        format!("scenario = \"robot\"\n{file}")
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (file, rest) = text.split_once('\0').unwrap_or((text, ""));
    let sets: Vec<String> = rest.lines().take(8).map(str::to_string).collect();
    let Ok(s) = Scenario::from_toml(&scenario_text(file), "robot.toml", &sets) else {
        return;
    };
    let Some(p) = s.appendage.as_ref().and_then(|a| a.params::<RobotParams>()) else {
        return;
    };
    // What `regolith run` writes next to the results (the description written back by the
    // reader's own writer): it must parse again to the same robot.
    let resolved = s.to_toml();
    let again = match Scenario::from_toml(&resolved, "resolved.toml", &[]) {
        Ok(a) => a,
        Err(e) => panic!("the resolved robot does not parse again: {e}\n{resolved}"),
    };
    let q = again
        .appendage
        .as_ref()
        .and_then(|a| a.params::<RobotParams>());
    assert_eq!(
        Some(explicit(p)),
        q.map(explicit),
        "the resolved robot differs\n{resolved}"
    );
    let _ = s.frame_output();
    let _ = s.interval_warnings();
    if small_enough(p) {
        let _ = build::robot_world(p);
    }
});
