//! End-to-end tests of the output-path and `--threads` checks: a bad `--out` or `--threads`
//! exits with code 2 before anything runs, names the flag and the value, and leaves the user's
//! files as they were; a previous run or sweep directory is still replaced or resumed.

mod common;
use common::*;

use std::fs;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let d = scratch_in("out", name);
    fs::write(d.join("bed.toml"), BED).unwrap();
    d
}

/// A tiny bed (~100 grains, 100 steps).
const BED: &str = "scenario = \"bed\"\nsettle_time = 0.01\n[bed]\nlength = 0.08\ndepth = 0.02\n\
                   [output]\nframes = 0\n";

/// A two-case sweep of the tiny bed.
const SWEEP: &str = "base = \"bed.toml\"\n[vary]\n\"material.friction\" = [0.3, 0.6]\n";

/// Runs `args` in `dir`; checks exit code 2, one error line, no panic, and every needle.
fn refused(dir: &Path, args: &[&str], needles: &[&str]) {
    let o = regolith(args, dir);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert!(
        !e.contains("panicked") && !e.contains("internal error"),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1, "{args:?}: one message expected: {e}");
    for n in needles {
        assert!(e.contains(n), "{args:?}: `{n}` not in: {e}");
    }
    assert!(stdout(&o).is_empty(), "{args:?}: nothing should run");
}

/// The names in `dir`, hidden ones included, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn run_ok(dir: &Path, out: &str) {
    let o = regolith(&["run", "bed.toml", "--out", out, "-q"], dir);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn out_onto_a_regular_file_is_refused_and_the_file_kept() {
    let d = scratch("file");
    fs::write(d.join("f"), "precious\n").unwrap();
    let before = listing(&d);
    for _ in 0..2 {
        refused(
            &d,
            &["run", "bed.toml", "--out", "f", "-q"],
            &["--out = f", "not a directory"],
        );
    }
    assert_eq!(fs::read_to_string(d.join("f")).unwrap(), "precious\n");
    assert_eq!(listing(&d), before, "nothing added or hidden beside it");
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn out_onto_a_foreign_directory_is_refused_and_its_files_kept() {
    let d = scratch("foreign");
    fs::create_dir(d.join("notes")).unwrap();
    fs::write(d.join("notes/mynotes.txt"), "keep\n").unwrap();
    // A scenario.toml alone does not make a run directory.
    fs::write(d.join("notes/scenario.toml"), BED).unwrap();
    let before = listing(&d);
    refused(
        &d,
        &["run", "bed.toml", "--out", "notes", "-q"],
        &["--out = notes", "not a regolith run directory", "remove it"],
    );
    assert_eq!(
        fs::read_to_string(d.join("notes/mynotes.txt")).unwrap(),
        "keep\n"
    );
    assert_eq!(listing(&d.join("notes")), ["mynotes.txt", "scenario.toml"]);
    assert_eq!(listing(&d), before);
    fs::remove_dir_all(&d).unwrap();
}

#[cfg(unix)]
#[test]
fn out_onto_a_symbolic_link_is_refused_and_the_link_kept() {
    let d = scratch("link");
    run_ok(&d, "target");
    std::os::unix::fs::symlink("target", d.join("lnk")).unwrap();
    std::os::unix::fs::symlink("missing", d.join("dangling")).unwrap();
    for link in ["lnk", "dangling"] {
        refused(
            &d,
            &["run", "bed.toml", "--out", link, "-q"],
            &[&format!("--out = {link}"), "symbolic link"],
        );
        assert!(fs::symlink_metadata(d.join(link))
            .unwrap()
            .file_type()
            .is_symlink());
    }
    assert!(d.join("target/summary.json").is_file());
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn out_below_a_regular_file_is_refused_naming_the_file() {
    let d = scratch("below");
    fs::write(d.join("afile2"), "x\n").unwrap();
    for out in ["afile2/sub", "afile2/sub/deeper"] {
        refused(
            &d,
            &["run", "bed.toml", "--out", out, "-q"],
            &[&format!("--out = {out}"), "`afile2`", "not a directory"],
        );
    }
    refused(&d, &["run", "bed.toml", "--out", ".", "-q"], &["--out = ."]);
    assert_eq!(fs::read_to_string(d.join("afile2")).unwrap(), "x\n");
    assert_eq!(listing(&d), ["afile2", "bed.toml"]);
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_previous_run_directory_or_an_empty_one_is_replaced() {
    let d = scratch("rerun");
    run_ok(&d, "r");
    fs::write(d.join("r/stale.txt"), "from an older run\n").unwrap();
    run_ok(&d, "r");
    assert!(d.join("r/summary.json").is_file());
    assert!(!d.join("r/stale.txt").exists(), "the old run was replaced");
    fs::create_dir(d.join("empty")).unwrap();
    run_ok(&d, "empty");
    assert!(d.join("empty/summary.json").is_file());
    assert_eq!(
        listing(&d),
        ["bed.toml", "empty", "r"],
        "no hidden leftovers"
    );
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn threads_outside_1_to_1024_exit_2_on_every_subcommand() {
    let d = scratch("threads");
    fs::write(d.join("s.toml"), SWEEP).unwrap();
    for t in ["0", "1025", "100000"] {
        let value = format!("--threads = {t}");
        let needles = [value.as_str(), "[1, 1024]"];
        refused(&d, &["run", "bed.toml", "-q", "--threads", t], &needles);
        refused(&d, &["bench", "--grains", "4", "--threads", t], &needles);
        refused(&d, &["validate", "--threads", t], &needles);
        refused(&d, &["render", "bed.toml", "--threads", t], &needles);
        refused(&d, &["sweep", "s.toml", "-q", "--threads", t], &needles);
    }
    assert_eq!(listing(&d), ["bed.toml", "s.toml"], "nothing was written");
    let o = regolith(&["run", "--help"], &d);
    assert!(stdout(&o).contains("1 to 1024"), "{}", stdout(&o));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn sweep_out_must_be_new_empty_or_a_previous_sweep() {
    let d = scratch("sweep");
    fs::write(d.join("s.toml"), SWEEP).unwrap();
    fs::write(d.join("f"), "precious\n").unwrap();
    fs::create_dir(d.join("notes")).unwrap();
    fs::write(d.join("notes/mynotes.txt"), "keep\n").unwrap();
    refused(
        &d,
        &["sweep", "s.toml", "-q", "--out", "f"],
        &["--out = f", "not a directory"],
    );
    refused(
        &d,
        &["sweep", "s.toml", "-q", "--out", "notes"],
        &["--out = notes", "not a regolith sweep directory"],
    );
    refused(
        &d,
        &["sweep", "s.toml", "-q", "--out", "f/sub"],
        &["`f`", "not a directory"],
    );
    assert_eq!(fs::read_to_string(d.join("f")).unwrap(), "precious\n");
    assert_eq!(listing(&d.join("notes")), ["mynotes.txt"]);
    for _ in 0..2 {
        let o = regolith(&["sweep", "s.toml", "-q", "--out", "sw"], &d);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    assert!(d.join("sw/summary.csv").is_file());
    fs::remove_dir_all(&d).unwrap();
}
