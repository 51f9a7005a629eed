//! The built-ins of the seed's two photoelastic rigs (issue 17, section 1): each builds the
//! documented 520 disks and runs at the four motor speeds of the experiments; the wheel rig's
//! rail holds the hub's height through the drive; a hold with another control mode is refused.

mod common;

use common::{regolith, scratch_in, stderr};
use std::fs;

const SPEEDS: [&str; 4] = ["0.409", "0.818", "1.636", "2.454"];

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn both_rigs_build_520_disks_and_run_at_the_four_speeds() {
    let d = scratch_in("rigs", "speeds");
    for (name, omega_key, short) in [
        (
            "pendulum_experiment",
            "pendulum.omega",
            ["settle_time=0.02", "duration=0.05"],
        ),
        (
            "wheel_experiment",
            "control.omega",
            ["settle_time=0.02", "duration=0.05"],
        ),
    ] {
        for w in SPEEDS {
            let out = format!("{name}-{w}");
            let set = format!("{omega_key}={w}");
            let o = regolith(
                &[
                    "run", name, "-q", "--out", &out, "--set", &set, "--set", short[0], "--set",
                    short[1],
                ],
                &d,
            );
            assert!(o.status.success(), "{name} at {w}: {}", stderr(&o));
            let s = summary(&d.join(&out));
            assert_eq!(s["grains"], 520, "{name} at {w}");
            assert!(s["steps"].as_u64().unwrap() > 500, "{name} at {w}");
        }
    }
    let _ = fs::remove_dir_all(&d);
}

#[test]
fn the_wheel_rig_holds_the_hub_height_while_it_drives() {
    let d = scratch_in("rigs", "hold");
    let o = regolith(
        &[
            "run",
            "wheel_experiment",
            "-q",
            "--out",
            "run",
            "--set",
            "settle_time=0.1",
            "--set",
            "duration=0.2",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = fs::read_to_string(d.join("run/timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let cols: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (y, vx) = (
        cols.iter().position(|c| *c == "y").unwrap(),
        cols.iter().position(|c| *c == "vx").unwrap(),
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 100);
    let y0 = rows[0][y];
    assert!(
        rows.iter().all(|r| r[y] == y0),
        "the hub height does not move"
    );
    assert!(rows.iter().any(|r| r[vx] != 0.0), "the hub travels");
    // Free of the rail, the same wheel moves vertically.
    let o = regolith(
        &[
            "run",
            "wheel_experiment",
            "-q",
            "--out",
            "free",
            "--set",
            "settle_time=0.1",
            "--set",
            "duration=0.2",
            "--set",
            "control.hold_height=false",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let free = fs::read_to_string(d.join("free/timeseries.csv")).unwrap();
    let ys: Vec<f64> = free
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(y).unwrap().parse().unwrap())
        .collect();
    assert!(ys.iter().any(|&v| v != ys[0]));
    let _ = fs::remove_dir_all(&d);
}

#[test]
fn holding_the_height_needs_the_angular_velocity_mode() {
    let d = scratch_in("rigs", "bad");
    let o = regolith(
        &[
            "run",
            "wheel_experiment",
            "--out",
            "run",
            "--set",
            "control.mode=slip",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("control.hold_height") && e.contains("angular_velocity"),
        "{e}"
    );
    assert!(!d.join("run").exists());
    let _ = fs::remove_dir_all(&d);
}
