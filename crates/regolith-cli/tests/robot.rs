//! The `robot` kind end to end (issue 32): the hexapod walks forward on its bed, and bad
//! robot files exit with 2 and one line that names the key.

mod common;

use common::{regolith, scratch_in, stderr};
use std::fs;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The hexapod built-in's text with `from` replaced by `to` (once, and it must be there).
fn hexapod_with(from: &str, to: &str) -> String {
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let d = scratch_in(
        "robot",
        &format!("print-{}", CALLS.fetch_add(1, Ordering::Relaxed)),
    );
    let o = regolith(&["scenario", "print", "hexapod"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains(from), "the hexapod's text has `{from}`");
    let _ = fs::remove_dir_all(&d);
    text.replacen(from, to, 1)
}

/// Runs `--check` on `text`; its exit code and the stderr's lines.
fn check(name: &str, text: &str) -> (Option<i32>, Vec<String>) {
    let d = scratch_in("robot", name);
    fs::write(d.join("robot.toml"), text).unwrap();
    let o = regolith(&["run", "robot.toml", "--check"], &d);
    let _ = fs::remove_dir_all(&d);
    (
        o.status.code(),
        stderr(&o).lines().map(String::from).collect(),
    )
}

fn assert_refused(name: &str, text: &str, key: &str, says: &str) {
    let (code, lines) = check(name, text);
    assert_eq!(code, Some(2), "{name}: {lines:?}\n{text}");
    assert_eq!(lines.len(), 1, "{name}: one line: {lines:?}");
    let line = &lines[0];
    assert!(line.contains(key) && line.contains(says), "{name}: {line}");
    assert!(!line.contains("panicked"), "{line}");
}

#[test]
fn the_hexapod_file_checks_clean() {
    let (code, lines) = check(
        "clean",
        &hexapod_with("scenario = \"robot\"", "scenario = \"robot\""),
    );
    assert_eq!(code, Some(0), "{lines:?}");
}

#[test]
fn a_joint_naming_an_unknown_link_gets_the_closest_name() {
    let text = hexapod_with("child = \"front_leg\"", "child = \"front_lge\"");
    assert_refused(
        "unknown",
        &text,
        "joints[0].child",
        "did you mean \"front_leg\"",
    );
}

#[test]
fn a_loop_is_refused() {
    // The chassis made a child of its own leg: chassis <- front_leg <- chassis.
    let text = format!(
        "{}\n[[joints]]\nname = \"back\"\nparent = \"front_leg\"\nchild = \"chassis\"\nat = [0.08, 0.0]\n",
        hexapod_with("scenario = \"robot\"", "scenario = \"robot\"")
    );
    assert_refused("loop", &text, "joints[2].parent", "loop");
}

#[test]
fn overlapping_links_at_the_start_are_refused() {
    // The rear leg (up) moved onto the front one's hip (down) and jointed there.
    let text = hexapod_with("position = [-0.17, 0.0]", "position = [0.18, 0.0]").replacen(
        "at = [-0.17, 0.0]",
        "at = [0.18, 0.0]",
        1,
    );
    assert_refused(
        "overlap",
        &text,
        "links[2].position",
        "overlaps link \"front_leg\"",
    );
}

#[test]
fn a_negative_mass_is_refused() {
    let text = hexapod_with("mass = 1.0", "mass = -1.0");
    assert_refused("mass", &text, "links[0].mass", "> 0");
}

#[test]
fn an_unreachable_limit_is_refused() {
    let text = hexapod_with("at = [0.17, 0.0]", "at = [0.17, 0.0]\nlimits = [0.5, 1.0]");
    assert_refused("limit", &text, "joints[0].limits", "unreachable");
}

#[test]
fn the_hexapod_walks_forward_on_its_bed() {
    let d = scratch_in("robot", "walk");
    let o = regolith(
        &[
            "run",
            "hexapod",
            "-q",
            "--out",
            "run",
            "--set",
            "duration=0.6",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("run/summary.json")).unwrap()).unwrap();
    let distance = s["distance"].as_f64().unwrap();
    // Half a turn of the front leg in stance and the rear leg's swing: centimetres forward.
    assert!(distance > 0.01, "distance {distance} m");
    assert!(s["energy"].as_f64().unwrap() > 0.0);
    for f in ["joints.csv", "legs.csv", "timeseries.csv"] {
        assert!(d.join("run").join(f).is_file(), "{f}");
    }
    let joints = fs::read_to_string(d.join("run/joints.csv")).unwrap();
    assert!(joints.starts_with("t,joint,position,velocity,effort,power\n"));
    let _ = fs::remove_dir_all(&d);
}
