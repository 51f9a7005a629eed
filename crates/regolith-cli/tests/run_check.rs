//! `regolith run --check`: the scenario loaded, checked and its plan printed, nothing run or
//! written.

mod common;
use common::{regolith, scratch_in, stderr, stdout};
use std::fs;

#[test]
fn check_prints_the_plan_and_writes_nothing() {
    let dir = scratch_in("run-check", "plan");
    let o = regolith(
        &["run", "pendulum", "--check", "--set", "output.frames=0.05"],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("pendulum: pendulum scenario, checked; nothing was run"),
        "{out}"
    );
    assert!(out.contains("run directory   runs/pendulum"), "{out}");
    assert!(
        out.contains("timeseries.csv  t,angle,omega,torque"),
        "{out}"
    );
    assert!(out.contains("frames          every"), "{out}");
    // The resolved scenario follows, every key explicit, the override applied.
    let toml = out.split("resolved scenario").nth(1).unwrap();
    assert!(toml.contains("frames = 0.05"), "{toml}");
    assert!(!dir.join("runs").exists(), "a checked run wrote files");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn check_refuses_what_the_run_would_refuse() {
    let dir = scratch_in("run-check", "refuse");
    let bad_key = regolith(
        &["run", "bed", "--check", "--set", "bed.radius=-0.002"],
        &dir,
    );
    assert_eq!(bad_key.status.code(), Some(2));
    assert!(
        stderr(&bad_key).contains("bed.radius"),
        "{}",
        stderr(&bad_key)
    );

    fs::write(dir.join("file"), "x").unwrap();
    let bad_out = regolith(&["run", "bed", "--check", "--out", "file"], &dir);
    assert_eq!(bad_out.status.code(), Some(2), "{}", stderr(&bad_out));

    let bad_threads = regolith(&["run", "bed", "--check", "--threads", "0"], &dir);
    assert_eq!(
        bad_threads.status.code(),
        Some(2),
        "{}",
        stderr(&bad_threads)
    );

    let with_resume = regolith(&["run", "--check", "--resume", "x"], &dir);
    assert_eq!(with_resume.status.code(), Some(2));
    let _ = fs::remove_dir_all(&dir);
}
