//! The binary's answer to malformed scenarios: exit code 2 and exactly one `error:` line per
//! cause, in user terms.

mod common;
use common::*;

use std::fs;

/// Runs scenario text `file` with `--set` overrides `sets` into `out` of a fresh scratch
/// directory; returns the process output, the directory and the arguments.
fn run_file<'a>(
    name: &str,
    file: &str,
    sets: &[&'a str],
) -> (std::process::Output, std::path::PathBuf, Vec<&'a str>) {
    let d = scratch_in("scenario_errors", name);
    fs::write(d.join("s.toml"), file).unwrap();
    let mut args = vec!["run", "s.toml", "--quiet", "--out", "out"];
    for s in sets {
        args.extend(["--set", s]);
    }
    (regolith(&args, &d), d, args)
}

/// Runs `regolith run` with bad input; returns the error lines after checking exit code 2.
fn error_lines(name: &str, file: &str, sets: &[&str]) -> Vec<String> {
    let (o, d, args) = run_file(name, file, sets);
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

/// Runs `regolith run` on `target` (a scenario file or a built-in name) into `out`; returns
/// stderr after checking exit code 0.
fn run_ok(d: &std::path::Path, target: &str, sets: &[&str], out: &str) -> String {
    let mut args = vec!["run", target, "--quiet", "--out", out];
    for s in sets {
        args.extend(["--set", s]);
    }
    let o = regolith(&args, d);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {e}");
    e
}

#[test]
fn custom_scenarios_without_grains_run_to_the_end() {
    let head = "scenario = \"custom\"\nduration = 0.01\n";
    let wall = "[[walls]]\nfrom = [0.0, 0.0]\nto = [0.1, 0.0]\n";
    let body = "[[bodies]]\ncircles = [[0.05, 0.01, 0.005]]\nmotion = \"free\"\n";
    for (name, parts) in [
        ("empty", String::new()),
        ("walls", wall.to_string()),
        ("bodies", body.to_string()),
        ("both", format!("{wall}{body}")),
    ] {
        let d = scratch_in("scenario_errors", &format!("nograins_{name}"));
        fs::write(d.join("s.toml"), format!("{head}{parts}")).unwrap();
        let e = run_ok(&d, "s.toml", &[], "out");
        assert!(!e.contains("panicked"), "{name}: {e}");
        let summary = fs::read_to_string(d.join("out/summary.json")).unwrap();
        assert!(summary.contains("\"steps\": 100"), "{name}: {summary}");
    }
}

#[test]
fn beds_too_large_to_hold_are_refused_naming_the_key() {
    let bed = "scenario = \"bed\"\n";
    for (file, set, key) in [
        (bed, "bed.length=1e305", "bed.length"),
        (bed, "bed.depth=1e305", "bed.depth"),
        (bed, "bed.length=1e308", "bed.length"),
        ("scenario = \"wheel\"\n", "bed.length=1e306", "bed.length"),
        ("scenario = \"wheel\"\n", "bed.depth=1e306", "bed.depth"),
        (
            "scenario = \"pendulum\"\n",
            "bed.length=1e305",
            "bed.length",
        ),
        ("scenario = \"pendulum\"\n", "bed.depth=1e4", "bed.depth"),
        (
            "scenario = \"projectile\"\n",
            "bed.rows=100000000",
            "bed.rows",
        ),
        (
            "scenario = \"column\"\n",
            "column.width=100",
            "column.width",
        ),
        (
            "scenario = \"column\"\n",
            "column.width=1e305",
            "column.width",
        ),
    ] {
        let e = error_lines(&format!("huge_{key}"), file, &[set]);
        assert_eq!(e.len(), 1, "{set}: {e:?}");
        assert!(e[0].starts_with(&format!("error: {key}")), "{set}: {e:?}");
        assert!(e[0].contains("1e7"), "{set}: {e:?}");
        // Huge sizes print in scientific form, not with hundreds of zeros.
        assert!(e[0].len() < 300, "{set}: {e:?}");
    }
}

#[test]
fn a_bed_deeper_than_its_walls_is_refused() {
    let e = error_lines(
        "overfilled",
        "scenario = \"bed\"\n[bed]\ndepth = 0.2\n[walls]\nheight = 0.1\n",
        &[],
    );
    assert_eq!(
        e,
        [
            "error: bed.depth = 0.2: the bed is deeper than its box, walls.height = 0.1 m; \
          allowed bed.depth <= walls.height (raise walls.height or lower bed.depth)"
        ]
    );
}

#[test]
fn non_finite_loads_and_speeds_are_refused_as_not_finite() {
    let wheel = "scenario = \"wheel\"\n";
    for (file, set, key) in [
        (wheel, "wheel.load=inf", "wheel.load"),
        (wheel, "control.traction_load=inf", "control.traction_load"),
        (wheel, "control.traction_load=nan", "control.traction_load"),
        (wheel, "control.omega=inf", "control.omega"),
        (wheel, "control.slip=nan", "control.slip"),
        (wheel, "control.gain=inf", "control.gain"),
        (wheel, "wheel.mass=nan", "wheel.mass"),
        (
            "scenario = \"projectile\"\n",
            "projectile.speed=inf",
            "projectile.speed",
        ),
        ("scenario = \"bed\"\n", "gravity=[0.0, -inf]", "gravity[1]"),
    ] {
        let e = error_lines(&format!("finite_{key}"), file, &[set]);
        assert_eq!(e.len(), 1, "{set}: {e:?}");
        assert!(
            e[0].starts_with(&format!("error: {key} = ")),
            "{set}: {e:?}"
        );
        assert!(e[0].contains("finite"), "{set}: {e:?}");
    }
}

/// Short runs of each kind (a few steps of each phase, no frames).
const SHORT: &[(&str, &[&str])] = &[
    ("wheel", &["settle_time=0.002", "duration=0.05"]),
    ("bed", &["settle_time=0.01"]),
    ("pendulum", &["settle_time=0.001", "duration=0.002"]),
    ("projectile", &["settle_time=0.0002", "duration=0.0005"]),
    ("column", &["settle_time=0.005", "duration=0.005"]),
];

#[test]
fn a_minimal_file_of_each_kind_runs_exactly_like_its_builtin() {
    for (kind, sets) in SHORT {
        let d = scratch_in("scenario_errors", &format!("minimal_{kind}"));
        fs::write(d.join("min.toml"), format!("scenario = \"{kind}\"\n")).unwrap();
        let sets: Vec<&str> = sets.iter().copied().chain(["output.frames=0"]).collect();
        run_ok(&d, kind, &sets, "builtin");
        run_ok(&d, "min.toml", &sets, "minimal");
        for f in ["scenario.toml", "timeseries.csv"] {
            let a = fs::read_to_string(d.join("builtin").join(f)).unwrap();
            let b = fs::read_to_string(d.join("minimal").join(f)).unwrap();
            assert!(a.lines().count() > 2, "{kind}: {f} has no rows:\n{a}");
            assert_eq!(a, b, "{kind}: {f} differs");
        }
        fs::remove_dir_all(&d).unwrap();
    }
}

/// Runs a scenario that blows up: checks exit code 1 and returns its `error:` line, which
/// must not send the user to dt.
fn blow_up(name: &str, file: &str, sets: &[&str]) -> String {
    let (o, _, args) = run_file(name, file, sets);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
    let line = e.lines().find(|l| l.starts_with("error:")).unwrap_or("");
    assert!(line.contains("simulation failed at step"), "{e}");
    assert!(line.contains("likely cause: "), "{e}");
    assert!(!line.contains("try dt"), "{name} blamed dt: {e}");
    line.to_string()
}

/// A small bed (about 60 grains) that settles for up to 2 s.
const SMALL_BED: &str = "scenario = \"bed\"\nsettle_time = 2.0\n[output]\nframes = 0\n\
                         [bed]\nlength = 0.05\ndepth = 0.02\n";

#[test]
fn a_soft_stiffness_under_gravity_is_named_as_the_cause() {
    let e = blow_up("soft_kn", SMALL_BED, &["material.kn=1", "material.kt=1"]);
    assert!(e.contains("K_n = 1.0000e0 N/m is too soft"), "{e}");
    assert!(e.contains("below the walls"), "{e}");
}

#[test]
fn a_huge_gravity_is_named_as_the_cause() {
    let e = blow_up("huge_g", SMALL_BED, &["gravity=[0.0, -1e5]"]);
    assert!(e.contains("likely cause: a huge gravity"), "{e}");
    assert!(e.contains("10194 times Earth's"), "{e}");
    assert!(e.contains("below the walls"), "{e}");
}

#[test]
fn a_huge_initial_velocity_is_named_as_the_cause() {
    let file = "scenario = \"custom\"\nduration = 0.1\n[[grains]]\nx = 0.0\ny = 0.01\nvx = 1e5\n\
                [[walls]]\nfrom = [-0.1, 0.0]\nto = [0.1, 0.0]\n";
    let e = blow_up("huge_v", file, &[]);
    assert!(
        e.contains("likely cause: a huge initial velocity: grain 0 starts at 1.0000e5 m/s"),
        "{e}"
    );
    assert!(e.contains("right of the walls"), "{e}");
}

#[test]
fn a_huge_traction_load_is_named_as_the_cause() {
    let sets = [
        "control.traction_load=1e4",
        "settle_time=0.05",
        "duration=0.1",
        "output.frames=0",
    ];
    let e = blow_up("huge_traction", "scenario = \"wheel\"\n", &sets);
    assert!(e.contains("likely cause: a huge load: body `wheel`"), "{e}");
    assert!(e.contains("[-1.0000e4, -1.9600e1] N"), "{e}");
    assert!(e.contains("left of the walls"), "{e}");
}

#[test]
fn impact_keys_are_refused_naming_the_key_and_the_allowed_values() {
    let file = "scenario = \"projectile\"\n";
    for (set, needle) in [
        (
            "bed.bidisperse=true",
            "allowed only with bed.packing = \"random\"",
        ),
        ("bed.bidisperse=3", "bed.bidisperse: expected true or false"),
        (
            "projectile.drag_to=0.001",
            "projectile.drag_to = 0.001: allowed: > projectile.drag_from",
        ),
        ("projectile.thickness=-1", "projectile.thickness = -1"),
        ("bed.packing=\"foo\"", "allowed one of hcp, square, random"),
    ] {
        let lines = error_lines("impact_keys", file, &[set]);
        assert_eq!(lines.len(), 1, "{set}: {lines:?}");
        assert!(lines[0].contains(needle), "{set}: {}", lines[0]);
    }
}

/// A bad key of a per-pair material table, in a schema kind and a key-table kind, and a
/// pair table where the kind takes none: exit 2, one line naming the key, value and range.
#[test]
fn bad_pair_material_keys_exit_2_with_one_line() {
    let bed = "scenario = \"bed\"\nsettle_time = 0.01\n";
    assert_eq!(
        error_lines("pair_e", bed, &["material.pair.grain_wall.restitution=1.5"]),
        ["error: material.pair.grain_wall.restitution = 1.5: must be in (0, 1]"]
    );
    let pendulum = "scenario = \"pendulum\"\n";
    assert_eq!(
        error_lines(
            "pair_mu",
            pendulum,
            &["material.pair.grain_body.friction=-0.5"]
        ),
        ["error: material.pair.grain_body.friction = -0.5: must be >= 0 (allowed: [0, inf))"]
    );
    let e = error_lines("pair_name", bed, &["material.pair.grain_wal.friction=0.5"]);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains("unknown pair `grain_wal`"), "{e:?}");
    // The robot kind checks its pair tables as the others do.
    let e = error_lines(
        "pair_robot",
        "scenario = \"robot\"\n",
        &["material.pair.grain_body.rolling_friction=-1"],
    );
    assert_eq!(
        e,
        ["error: material.pair.grain_body.rolling_friction = -1: must be >= 0 (allowed: [0, inf))"]
    );
}
