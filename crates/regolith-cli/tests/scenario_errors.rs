//! The binary's answer to malformed scenarios: exit code 2 and exactly one `error:` line per
//! cause, in user terms.

mod common;
use common::*;

use std::fs;

/// Runs `regolith run` with bad input; returns the error lines after checking exit code 2.
fn error_lines(name: &str, file: &str, sets: &[&str]) -> Vec<String> {
    let d = scratch_in("scenario_errors", name);
    fs::write(d.join("s.toml"), file).unwrap();
    let mut args = vec!["run", "s.toml", "--quiet", "--out", "out"];
    for s in sets {
        args.extend(["--set", s]);
    }
    let o = regolith(&args, &d);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert!(!d.join("out").exists(), "a failed run left a directory");
    e.lines()
        .filter(|l| l.starts_with("error:"))
        .map(String::from)
        .collect()
}

#[test]
fn arrays_for_tables_and_conflicting_sets_exit_2_with_one_line() {
    let bed = "scenario = \"bed\"\nsettle_time = 0.01\n";
    assert_eq!(
        error_lines("array", bed, &["bed=[1,2]"]),
        ["error: bed: expected a table of keys (length, depth, ...), found an array"]
    );
    assert_eq!(
        error_lines(
            "grain",
            "scenario = \"custom\"\n[[grains]]\nx = \"a\"\ny = 0.0\n",
            &[]
        ),
        ["error: grains[0].x: expected a number, found a string \"a\""]
    );
    assert_eq!(
        error_lines("length", bed, &["bed.length=0"]),
        ["error: bed.length = 0: must be > 0 m (allowed: (0, inf))"]
    );
    let e = error_lines(
        "conflict",
        bed,
        &["bed.radius=0.003", "bed.radius_min=0.001"],
    );
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].contains("conflicts with --set bed.radius=0.003"),
        "{e:?}"
    );
    let e = error_lines(
        "gravity",
        "scenario = \"bed\"\n[walls]\nkind = \"segments\"\ngravity = [0.0, -9.81]\n",
        &[],
    );
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains("gravity is a top-level key"), "{e:?}");
}

#[test]
fn appendage_kinds_get_the_same_shape_and_type_errors() {
    let p = "scenario = \"pendulum\"\n";
    assert_eq!(
        error_lines("p_array", p, &["pendulum=[1,2]"]),
        ["error: pendulum: expected a table of keys (length, width, ...), found an array"]
    );
    assert_eq!(
        error_lines("p_type", p, &["pendulum.omega=\"a\""]),
        ["error: pendulum.omega: expected a number, found a string \"a\""]
    );
    assert_eq!(
        error_lines("p_table", p, &["pendulum.omega={a=1}"]),
        ["error: pendulum.omega: expected a number, found a table"]
    );
    assert_eq!(
        error_lines("c_shape", "scenario = \"column\"\ncolumn = 1\n", &[]),
        ["error: column: expected a table of keys (aspect, width, ...), found the number 1"]
    );
    assert_eq!(
        error_lines(
            "j_count",
            "scenario = \"projectile\"\n[bed]\nrows = -3\n",
            &[]
        ),
        ["error: bed.rows: expected a whole number >= 0, found the number -3"]
    );
    let e = error_lines("p_syntax", "scenario = \"pendulum\"\ndt = = 3\n", &[]);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].starts_with("error: s.toml: TOML syntax error at line 2, column 6:"),
        "{e:?}"
    );
}

#[test]
fn appendage_intervals_shorter_than_dt_are_warned_about() {
    let d = scratch_in("scenario_errors", "p_interval");
    let o = regolith(
        &[
            "run",
            "pendulum",
            "--quiet",
            "--out",
            "out",
            "--set",
            "settle_time=0.0002",
            "--set",
            "duration=0.0002",
            "--set",
            "output.interval=1e-9",
        ],
        &d,
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(
        e.contains("warning: output.interval = 0.000000001 s is shorter than dt = 0.00002 s"),
        "{e}"
    );
}
