//! End-to-end tests of `regolith sweep`: rows per case, independence of --jobs, resume after
//! a kill, shards with --collect, bad input, and the seed's study files.

mod common;
use common::*;

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant, SystemTime};

fn scratch(name: &str) -> PathBuf {
    scratch_in("sweep", name)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn ok(o: &Output) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        text(&o.stdout),
        text(&o.stderr)
    );
}

/// A 3 x 2 grid of tiny settling beds (~100 grains, 500 steps each).
const BED_SWEEP: &str = r#"base = "bed"
[vary]
"bed.length" = [0.08, 0.1, 0.12]
material.friction = [0.3, 0.6]
[set]
settle_time = 0.05
bed.depth = 0.02
"output.frames" = 0
"#;

/// A 3 x 2 grid of tiny wheel runs (~1000 grains, 0.6 s each), slow enough to kill midway.
const WHEEL_SWEEP: &str = r#"base = "wheel"
[vary]
"wheel.lug_length" = [0.008, 0.01, 0.012]
"control.traction_load" = [2.0, 4.0]
[set]
"bed.length" = 0.4
"bed.depth" = 0.04
settle_time = 0.3
duration = 0.3
"output.frames" = 0
"#;

fn case_names(out: &Path) -> BTreeSet<String> {
    fs::read_dir(out.join("cases"))
        .map(|r| {
            r.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

/// Names of the cases a run reports as finished on stderr (`[k/n] NAME finished in ...`).
fn ran(o: &Output) -> Vec<String> {
    text(&o.stderr)
        .lines()
        .filter_map(|l| {
            let rest = l.strip_prefix('[')?.split_once("] ")?.1;
            Some(rest.split_once(" finished")?.0.to_string())
        })
        .collect()
}

#[test]
fn six_cases_give_six_rows_whatever_the_jobs_and_new_values_run_alone() {
    let d = scratch("six");
    fs::write(d.join("s.toml"), BED_SWEEP).unwrap();
    let o1 = regolith(&["sweep", "s.toml", "--out", "one", "--jobs", "1"], &d);
    ok(&o1);
    let o2 = regolith(&["sweep", "s.toml", "--out", "two", "--jobs", "2"], &d);
    ok(&o2);
    let csv = fs::read_to_string(d.join("one/summary.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 7, "{csv}");
    assert!(lines[0].starts_with("bed.length,material.friction,grains,"));
    assert!(lines[0].ends_with(",case"));
    assert!(!lines[0].contains("wall_seconds") && !lines[0].contains("threads"));
    assert!(lines[1].starts_with("0.08,0.3,"), "{}", lines[1]);
    assert!(
        lines[6].ends_with(",length=0.12_friction=0.6"),
        "{}",
        lines[6]
    );
    // Same numbers with two jobs of one thread as with one job of all threads.
    assert_eq!(csv, fs::read_to_string(d.join("two/summary.csv")).unwrap());
    assert_eq!(case_names(&d.join("one")).len(), 6);
    assert_eq!(ran(&o2).len(), 6);
    for name in case_names(&d.join("one")) {
        let c = d.join("one/cases").join(&name);
        for f in ["scenario.toml", "summary.json", "timeseries.csv"] {
            assert!(c.join(f).is_file(), "{name}/{f}");
        }
    }
    assert!(d
        .join("one/plots/max_contact_force_vs_bed.length.svg")
        .is_file());
    assert!(d.join("one/plots/index.html").is_file());
    assert_eq!(
        fs::read_to_string(d.join("one/sweep.toml")).unwrap(),
        BED_SWEEP
    );

    // Nothing left to do: nothing runs.
    let o = regolith(&["sweep", "s.toml", "--out", "one"], &d);
    ok(&o);
    assert!(
        text(&o.stdout).contains("6 finished, 0 to run"),
        "{}",
        text(&o.stdout)
    );
    assert!(ran(&o).is_empty());

    // A new value runs only its two new cases; a changed [set] reruns everything.
    fs::write(
        d.join("s.toml"),
        BED_SWEEP.replace("[0.08, 0.1, 0.12]", "[0.08, 0.1, 0.12, 0.14]"),
    )
    .unwrap();
    let o = regolith(&["sweep", "s.toml", "--out", "one"], &d);
    ok(&o);
    let mut r = ran(&o);
    r.sort();
    assert_eq!(r, ["length=0.14_friction=0.3", "length=0.14_friction=0.6"]);
    assert_eq!(
        fs::read_to_string(d.join("one/summary.csv"))
            .unwrap()
            .lines()
            .count(),
        9
    );
    fs::write(
        d.join("s.toml"),
        BED_SWEEP.replace("settle_time = 0.05", "settle_time = 0.04"),
    )
    .unwrap();
    let o = regolith(&["sweep", "s.toml", "--out", "one", "--list"], &d);
    ok(&o);
    assert_eq!(text(&o.stdout).matches("to run").count(), 6);
    fs::remove_dir_all(&d).unwrap();
}

fn finished_cases(out: &Path) -> Vec<(String, SystemTime)> {
    case_names(out)
        .into_iter()
        .filter(|n| !n.starts_with('.'))
        .map(|n| {
            let s = out.join("cases").join(&n).join("summary.json");
            let t = fs::metadata(&s)
                .unwrap_or_else(|_| panic!("{n} has no summary.json: a half-written case"))
                .modified()
                .unwrap();
            (n, t)
        })
        .collect()
}

#[test]
fn a_killed_sweep_reruns_only_what_is_missing() {
    let d = scratch("kill");
    fs::write(d.join("s.toml"), WHEEL_SWEEP).unwrap();
    let reference = regolith(
        &["sweep", "s.toml", "--out", "ref", "--jobs", "2", "-q"],
        &d,
    );
    ok(&reference);

    let mut child = Command::new(env!("CARGO_BIN_EXE_regolith"))
        .env("REGOLITH_CACHE", common::test_cache())
        .args(["sweep", "s.toml", "--out", "run", "--jobs", "1", "-q"])
        .current_dir(&d)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        let n = case_names(&d.join("run"))
            .iter()
            .filter(|n| !n.starts_with('.'))
            .count();
        if n >= 2 || t0.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // Every case directory under its final name is complete.
    let before = finished_cases(&d.join("run"));
    assert!(
        (2..6).contains(&before.len()),
        "killed after {} cases",
        before.len()
    );
    if let Ok(csv) = fs::read_to_string(d.join("run/summary.csv")) {
        assert!(csv.lines().count() <= before.len() + 1, "{csv}");
    }

    let o = regolith(&["sweep", "s.toml", "--out", "run", "--jobs", "1"], &d);
    ok(&o);
    assert_eq!(ran(&o).len(), 6 - before.len(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains(&format!(
            "{} finished, {} to run",
            before.len(),
            6 - before.len()
        )),
        "{}",
        text(&o.stdout)
    );
    let after = finished_cases(&d.join("run"));
    assert_eq!(after.len(), 6);
    for (name, t) in &before {
        assert!(after.contains(&(name.clone(), *t)), "{name} ran again");
    }
    // No leftovers of the killed case.
    assert_eq!(
        case_names(&d.join("run")).len(),
        6,
        "{:?}",
        case_names(&d.join("run"))
    );
    assert_eq!(
        fs::read_to_string(d.join("run/summary.csv")).unwrap(),
        fs::read_to_string(d.join("ref/summary.csv")).unwrap()
    );
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn two_shards_run_each_case_once_and_collect_equals_one_process() {
    let d = scratch("shards");
    fs::write(d.join("s.toml"), BED_SWEEP).unwrap();
    ok(&regolith(&["sweep", "s.toml", "--out", "single", "-q"], &d));
    let s1 = regolith(
        &["sweep", "s.toml", "--out", "shared", "--shard", "1/2"],
        &d,
    );
    ok(&s1);
    let s2 = regolith(
        &[
            "sweep", "s.toml", "--out", "shared", "--shard", "2/2", "--jobs", "2",
        ],
        &d,
    );
    ok(&s2);
    let (r1, r2): (BTreeSet<String>, BTreeSet<String>) = (
        ran(&s1).into_iter().collect(),
        ran(&s2).into_iter().collect(),
    );
    assert_eq!(r1.len(), 3);
    assert_eq!(r2.len(), 3);
    assert!(r1.is_disjoint(&r2));
    let all: BTreeSet<String> = r1.union(&r2).cloned().collect();
    assert_eq!(all, case_names(&d.join("single")));
    assert!(text(&s2.stdout).contains("--collect"));
    // Shards write no summary (each sees only its slice); --collect does.
    assert!(!d.join("shared/summary.csv").exists());
    let again = regolith(
        &["sweep", "s.toml", "--out", "shared", "--shard", "1/2"],
        &d,
    );
    ok(&again);
    assert!(ran(&again).is_empty());
    ok(&regolith(
        &["sweep", "s.toml", "--out", "shared", "--collect"],
        &d,
    ));
    assert_eq!(
        fs::read_to_string(d.join("shared/summary.csv")).unwrap(),
        fs::read_to_string(d.join("single/summary.csv")).unwrap()
    );
    for f in fs::read_dir(d.join("single/plots")).unwrap().flatten() {
        assert_eq!(
            fs::read(f.path()).unwrap(),
            fs::read(d.join("shared/plots").join(f.file_name())).unwrap(),
            "{:?}",
            f.file_name()
        );
    }
    // Collecting a partial sweep writes what there is and names what is missing.
    let o = regolith(
        &["sweep", "s.toml", "--out", "partial", "--shard", "2/3"],
        &d,
    );
    ok(&o);
    let o = regolith(&["sweep", "s.toml", "--out", "partial", "--collect"], &d);
    ok(&o);
    assert!(
        text(&o.stderr).contains("4 cases are not finished"),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(
        fs::read_to_string(d.join("partial/summary.csv"))
            .unwrap()
            .lines()
            .count(),
        3
    );
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_sweeps_exit_2_before_any_case_runs() {
    let d = scratch("bad");
    let cases: [(String, &[&str], &[&str]); 9] = [
        (
            BED_SWEEP.replace("material.friction", "material.friciton"),
            &[],
            &["vary.material.friciton", "did you mean `material.friction`"],
        ),
        (
            BED_SWEEP.replace("[0.3, 0.6]", "[]"),
            &[],
            &["vary.material.friction", "empty value list"],
        ),
        (
            BED_SWEEP.replace("base = \"bed\"", "base = \"bed\"\nmode = \"zip\""),
            &[],
            &["zip", "bed.length: 3, material.friction: 2"],
        ),
        (
            BED_SWEEP.into(),
            &["--shard", "3/2"],
            &["--shard", "3/2", "1..=2"],
        ),
        (BED_SWEEP.into(), &["--shard", "0/2"], &["--shard", "0/2"]),
        (BED_SWEEP.into(), &["--jobs", "0"], &["--jobs"]),
        (
            BED_SWEEP.replace("[0.3, 0.6]", "[0.3, -0.6]"),
            &[],
            &["friction=-0.6", "material.friction", "-0.6"],
        ),
        (
            BED_SWEEP.replace("base = \"bed\"", "base = \"nope\""),
            &[],
            &["base", "nope", "wheel"],
        ),
        (
            WHEEL_SWEEP.replace("[2.0, 4.0]", "[2.0, 4.0]\n\"wheel.radius\" = [0.1, 0.5]"),
            &[],
            &["radius=0.5", "wheel.radius", "bed.length"],
        ),
    ];
    for (k, (file, extra, needles)) in cases.iter().enumerate() {
        fs::write(d.join("s.toml"), file).unwrap();
        let mut args = vec!["sweep", "s.toml", "--out", "out"];
        args.extend_from_slice(extra);
        let o = regolith(&args, &d);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "case {k}: {e}");
        assert!(!e.contains("panicked"), "{e}");
        for n in needles.iter() {
            assert!(e.contains(n), "case {k}: `{n}` not in: {e}");
        }
        assert!(!d.join("out").exists(), "case {k} ran something");
    }
    let o = regolith(&["sweep", "missing.toml"], &d);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("missing.toml"));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_seed_studies_parse_and_plan() {
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies");
    let d = scratch("studies");
    let list = regolith(&["scenario", "list"], &d);
    let has_pendulum = text(&list.stdout).contains("pendulum");
    let expected = [
        ("lug_length.toml", 6),
        ("lug_width.toml", 6),
        ("traction_load.toml", 5),
        ("slip_lug_length.toml", 18),
        ("pendulum_speed.toml", 8),
        ("impact_speed.toml", 21),
        ("impact_scaling.toml", 30),
        ("robot_gait.toml", 12),
        ("robot_gait_falloff.toml", 12),
        ("rft_robot_gait.toml", 12),
    ];
    for (file, n) in expected {
        if file.starts_with("pendulum") && !has_pendulum {
            continue; // the pendulum kind is wired into the CLI on another branch
        }
        let path = studies.join(file);
        let o = regolith(
            &["sweep", path.to_str().unwrap(), "--out", "out", "--list"],
            &d,
        );
        ok(&o);
        assert_eq!(
            text(&o.stdout).matches("to run").count(),
            n,
            "{file}: {}",
            text(&o.stdout)
        );
    }
    fs::remove_dir_all(&d).unwrap();
}

/// Sweep-file errors read like scenario-file errors: one line each, naming the file once.
#[test]
fn sweep_file_errors_are_one_line_each() {
    let d = scratch("one_line");
    let run = |file: &str| {
        fs::write(d.join("sw.toml"), file).unwrap();
        let o = regolith(&["sweep", "sw.toml", "--out", "out"], &d);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
        assert!(!d.join("out").exists(), "a failed sweep left a directory");
        text(&o.stderr)
    };
    assert_eq!(
        run("base = \"bed\"\n[vary]\n\"bed.length\" = [0.1, = 2]\n"),
        "error: sw.toml: TOML syntax error at line 3, column 22: invalid array; expected `]`\n"
    );
    assert_eq!(
        run("base = \"bed\"\nmod = \"zip\"\n[vary]\nbed.lenght = [0.1]\n"),
        "error: sw.toml: mod: unknown sweep key; did you mean `mode`?\n\
         error: sw.toml: vary.bed.lenght: `bed.lenght` is not a scenario key; did you mean \
         `bed.length`?\n"
    );
    assert_eq!(
        run("base = \"bed\"\n[vary]\n\"bed.length\" = [\"a\"]\n"),
        "error: sw.toml: case `length=a`: bed.length: expected a number, found a string \"a\"\n"
    );
    fs::remove_dir_all(&d).unwrap();
}
