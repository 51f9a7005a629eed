//! Issue 36's defects of the newer commands, each as the user met it: bad arguments and plan
//! entries refused (exit 2, one line) before any work, one writer per output directory, and
//! the solve's summary as a table.

mod common;
use common::*;

use std::fs;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../regolith-photoelastic/tests/data")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    scratch_in("hardening", name)
}

/// Exit 2, one line holding `needle`, no panic.
fn fails_with(args: &[&str], d: &Path, needle: &str) -> String {
    let o = regolith(args, d);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: one line: {e}");
    assert!(e.contains(needle), "{args:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

/// Two touching disks of the real image (from its centres file), quick to solve.
fn two_disks(d: &Path) -> PathBuf {
    let all = fs::read_to_string(data("step09_centres.txt")).unwrap();
    let rows: Vec<&str> = all
        .lines()
        .filter(|l| !l.starts_with('%') && l.split_whitespace().count() >= 3)
        .collect();
    let p = d.join("two.txt");
    fs::write(&p, format!("{}\n{}\n", rows[0], rows[1])).unwrap();
    p
}

/// This host's name as the locks record it.
fn host() -> String {
    fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| fs::read_to_string("/etc/hostname"))
        .map(|h| h.trim().to_string())
        .unwrap_or_default()
}

// Defect 8: `--out` naming an existing file is refused before the solve, as `run` does.
#[test]
fn solve_refuses_a_file_as_out_before_any_work() {
    let d = scratch("solve-out");
    let img = data("Step09-0001.jpg");
    let c = two_disks(&d);
    fs::write(d.join("taken"), "mine").unwrap();
    let start = std::time::Instant::now();
    fails_with(
        &[
            "photoelastic",
            "solve",
            img.to_str().unwrap(),
            "--centers",
            c.to_str().unwrap(),
            "--px-per-m",
            "8000",
            "--out",
            "taken",
        ],
        &d,
        "--out = taken",
    );
    assert!(
        start.elapsed().as_secs_f64() < 5.0,
        "refused before solving"
    );
    assert_eq!(fs::read_to_string(d.join("taken")).unwrap(), "mine");
    // Other flags, checked before any image is read.
    let img = img.to_str().unwrap();
    let c = c.to_str().unwrap();
    for (extra, needle) in [
        (["--channel", "purple"], "--channel = purple"),
        (["--px-per-m=-3", "--threads=1"], "--px-per-m = -3"),
        (["--contact-gap", "nan"], "--contact-gap = NaN"),
        (["--gravity", "sideways"], "--gravity = sideways"),
    ] {
        let mut args = vec!["photoelastic", "solve", img, "--centers", c, "--out", "s"];
        args.extend_from_slice(&extra);
        fails_with(&args, &d, needle);
    }
    fails_with(
        &["photoelastic", "solve", "missing.png", "--centers", c],
        &d,
        "missing.png: no such image file",
    );
    assert!(!d.join("s").exists());
    fs::remove_dir_all(&d).unwrap();
}

// Defect 9: a `--show-disk` beyond the disks names the range.
#[test]
fn solve_refuses_a_show_disk_beyond_the_disks() {
    let d = scratch("show-disk");
    let img = data("Step09-0001.jpg");
    let c = two_disks(&d);
    let e = fails_with(
        &[
            "photoelastic",
            "solve",
            img.to_str().unwrap(),
            "--centers",
            c.to_str().unwrap(),
            "--px-per-m",
            "8000",
            "--show-disk",
            "9999",
            "--out",
            "s",
        ],
        &d,
        "--show-disk = 9999",
    );
    assert!(e.contains("1 .. 2"), "{e}");
    assert!(!d.join("s").exists());
    fs::remove_dir_all(&d).unwrap();
}

// Defect 10: a radius range beyond the image is clamped to it, and said so.
#[test]
fn solve_clamps_a_radius_range_to_the_image_and_says_so() {
    let d = scratch("clamp");
    let img = data("Step09-0001.jpg");
    let img = img.to_str().unwrap();
    let o = regolith(
        &[
            "photoelastic",
            "solve",
            img,
            "--radius-range",
            "300,100000",
            "--px-per-m",
            "8000",
            "--out",
            "s",
        ],
        &d,
    );
    let e = stderr(&o);
    assert!(
        e.contains("--radius-range 300,100000 clamped to 300,400"),
        "{e}"
    );
    assert_eq!(o.status.code(), Some(2), "no disk that large: {e}");
    assert!(e.contains("no disks found"), "{e}");
    fails_with(
        &[
            "photoelastic",
            "solve",
            img,
            "--radius-range",
            "500,600",
            "--px-per-m",
            "8000",
        ],
        &d,
        "MIN is above 400 px",
    );
    assert!(!d.join("s").exists());
    fs::remove_dir_all(&d).unwrap();
}

// Also seen: `solve` prints a table and "wrote DIR", not raw JSON; its output is staged per
// process and replaces the last solve whole.
#[test]
fn solve_prints_a_summary_table_and_the_directory_it_wrote() {
    let d = scratch("table");
    let img = data("Step09-0001.jpg");
    let c = two_disks(&d);
    let args = [
        "photoelastic",
        "solve",
        img.to_str().unwrap(),
        "--centers",
        c.to_str().unwrap(),
        "--px-per-m",
        "8000",
        "--show-disk",
        "2",
        "--out",
        "sol",
    ];
    for _ in 0..2 {
        let o = regolith(&args, &d);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let out = stdout(&o);
        assert!(!out.contains('{'), "no JSON: {out}");
        let lines: Vec<&str> = out.lines().collect();
        assert!(
            lines[0].starts_with("image") && lines[0].contains("solved"),
            "{out}"
        );
        assert!(lines[1].contains("Step09-0001.jpg"), "{out}");
        let cells: Vec<&str> = lines[1].split_whitespace().collect();
        assert_eq!(cells[1], "2", "two disks: {out}");
        assert!(out.contains("of 2 disks"), "{out}");
        assert_eq!(lines.last().unwrap(), &"wrote sol", "{out}");
        assert!(d.join("sol/summary.json").is_file() && d.join("sol/disk_fit_000.png").is_file());
    }
    let left: Vec<String> = fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("tmp") || n.contains(".old"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    fs::remove_dir_all(&d).unwrap();
}

/// A short pendulum run whose frames carry contacts.
fn pendulum_run(d: &Path) -> PathBuf {
    let o = regolith(
        &[
            "run",
            "pendulum",
            "-q",
            "--out",
            "pend",
            "--set",
            "settle_time=0.02",
            "--set",
            "duration=0.03",
            "--set",
            "output.frames=0.025",
            "--set",
            r#"output.frame_formats=["vtp", "contacts"]"#,
            "--set",
            "photoelastic.px_per_radius=4",
        ],
        d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    d.join("pend")
}

// Defect 7: one render of an output at a time (a lock), and `--out` for a few frames apart.
#[test]
fn renders_take_a_lock_and_a_few_frames_go_to_their_own_out() {
    let d = scratch("render");
    let run = pendulum_run(&d);
    // Another live process holds the render of run/photoelastic: refused, nothing written.
    let lock = run.join(".photoelastic.lock");
    fs::write(&lock, format!("{} {}\n", std::process::id(), host())).unwrap();
    fails_with(
        &["photoelastic", "render", "pend", "-q"],
        &d,
        "is rendering into this directory",
    );
    assert!(!run.join("photoelastic").exists());
    fs::remove_file(&lock).unwrap();
    // A stale lock (its process gone) is taken over.
    fs::write(&lock, format!("{} {}\n", u32::MAX - 7, host())).unwrap();
    let o = regolith(&["photoelastic", "render", "pend", "-q"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!lock.exists());
    let all: Vec<_> = fs::read_dir(run.join("photoelastic")).unwrap().collect();
    // A re-render of one frame into its own directory leaves the full set as it was.
    let o = regolith(
        &[
            "photoelastic",
            "render",
            "pend",
            "--frames",
            "last",
            "--out",
            "one",
            "-q",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        fs::read_dir(run.join("photoelastic")).unwrap().count(),
        all.len()
    );
    let one = fs::read_dir(d.join("one")).unwrap().count();
    assert_eq!(one, 3, "one picture, its ground truth and the animation");
    // `--out` naming a foreign directory or a file is refused before rendering.
    fs::write(d.join("note.txt"), "x").unwrap();
    fails_with(
        &["photoelastic", "render", "pend", "--out", "note.txt"],
        &d,
        "--out = note.txt",
    );
    // `regolith render` of a run directory another process renders is refused too.
    let lock = run.join(".render.lock");
    fs::write(&lock, format!("{} {}\n", std::process::id(), host())).unwrap();
    fails_with(
        &["render", "pend", "-q"],
        &d,
        "is rendering this run directory",
    );
    fs::remove_file(&lock).unwrap();
    let left: Vec<String> = fs::read_dir(&run)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("tmp") || n.contains("partial"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    fs::remove_dir_all(&d).unwrap();
}

fn bad_plan(d: &Path, command: &str, plan: &str, want: &[&str]) {
    fs::write(d.join("bad.toml"), plan).unwrap();
    let start = std::time::Instant::now();
    let o = regolith(&[command, "bad.toml", "--out", "bad_out"], d);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e}");
    for w in want {
        assert!(e.contains(w), "{e}\nwanted: {w}");
    }
    assert!(!d.join("bad_out").exists(), "nothing written: {e}");
    assert!(
        start.elapsed().as_secs_f64() < 20.0,
        "no run before the refusal"
    );
}

// Defect 4: a screening that cannot fit the budget (or would plan millions of runs) is
// refused before anything is written.
#[test]
fn a_screening_beyond_the_budget_is_refused_before_any_run() {
    let d = scratch("screening");
    bad_plan(
        &d,
        "calibrate",
        &TINY_CALIBRATION
            .replace("screening = 2", "screening = 100000000")
            .replace("budget = 22", "budget = 1000000000000"),
        &[
            "method.screening",
            "100000000",
            "the most runs of a generation",
        ],
    );
    bad_plan(
        &d,
        "calibrate",
        &TINY_CALIBRATION.replace("screening = 2", "screening = 1000"),
        &["method.screening", "stop.budget = 22"],
    );
    // Without a screening, a budget below the first generation runs nothing: refused.
    bad_plan(
        &d,
        "calibrate",
        &TINY_CALIBRATION
            .replace("screening = 2\n", "")
            .replace("budget = 22", "budget = 5"),
        &["stop.budget = 5", "population x seeds = 4 x 2 = 8"],
    );
    bad_plan(
        &d,
        "calibrate",
        &TINY_CALIBRATION.replace("population = 4", "population = 90000"),
        &["method.population"],
    );
    fs::remove_dir_all(&d).unwrap();
}

// Defect 5: every summary name of targets, objectives and constraints is checked before any
// run, with the closest name.
#[test]
fn unknown_summary_names_are_refused_before_any_run_with_the_closest_name() {
    let d = scratch("names");
    bad_plan(
        &d,
        "calibrate",
        &TINY_CALIBRATION.replace("runout_normalized", "runout_normalised"),
        &[
            "target[1].summary",
            "runout_normalised",
            "did you mean `runout_normalized`",
        ],
    );
    let design = |objective: &str, constraint: &str| {
        format!(
            "base = \"column\"\n[set]\n\"column.width\" = 0.05\nduration = 0.3\nsettle_time = \
             0.3\n[[parameter]]\nkey = \"material.friction\"\nmin = 0.2\nmax = 0.8\n\
             [objective]\nsummary = \"{objective}\"\nsense = \"min\"\n[[constraint]]\n\
             summary = \"{constraint}\"\nmax = 10.0\n[stop]\nbudget = 20\n"
        )
    };
    bad_plan(
        &d,
        "optimize",
        &design("stop_tme", "runout_normalized"),
        &["objective.summary", "did you mean `stop_time`"],
    );
    bad_plan(
        &d,
        "optimize",
        &design("runout_normalized", "runout_normalizedd"),
        &["constraint[1].summary", "did you mean `runout_normalized`"],
    );
    fs::remove_dir_all(&d).unwrap();
}

/// A motor log with an encoder angle column.
fn motor_log() -> String {
    let mut s = String::from("time_s,torque_mNm,speed_rpm,angle [deg]\n");
    for k in 0..400 {
        let t = k as f64 * 1e-3;
        let tau = if t < 0.2 { 0.85 } else { 5.0 };
        s += &format!(
            "{t},{tau},{},{}\n",
            1000.0,
            ((t - 0.2) * 0.818).to_degrees()
        );
    }
    s
}

// Defect 12: every flag is checked whether or not this log uses it; one it does not use is
// named in a warning.
#[test]
fn experiment_flags_are_checked_whether_or_not_the_log_uses_them() {
    let d = scratch("flags");
    fs::write(d.join("m.csv"), motor_log()).unwrap();
    fails_with(
        &[
            "experiment",
            "import",
            "motor",
            "m.csv",
            "--baseline=-1",
            "--out",
            "e",
        ],
        &d,
        "--baseline = -1",
    );
    fails_with(
        &[
            "experiment",
            "import",
            "motor",
            "m.csv",
            "--sg-window",
            "4",
            "--out",
            "e",
        ],
        &d,
        "--sg-window = 4",
    );
    fails_with(
        &[
            "experiment",
            "import",
            "motor",
            "m.csv",
            "--frame-interval",
            "0",
            "--out",
            "e",
        ],
        &d,
        "--frame-interval = 0",
    );
    assert!(!d.join("e").exists());
    // A valid baseline on a log whose impact comes from its encoder: imported, with a warning.
    let o = regolith(
        &[
            "experiment",
            "import",
            "motor",
            "m.csv",
            "--baseline",
            "0.05",
            "--px-per-m",
            "9",
            "--out",
            "e",
        ],
        &d,
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(
        e.contains(
            "warning: --baseline is not used: the impact comes from the log's encoder angle"
        ),
        "{e}"
    );
    assert!(e.contains("warning: --px-per-m is not used"), "{e}");
    fs::remove_dir_all(&d).unwrap();
}

/// Names left in `dir` by an unfinished write (temporary files, locks).
fn leftovers(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-") || n.ends_with(".lock"))
        .collect()
}

// Item 2's rule for `g2 --out`: one writer per output directory, taken before any work; a file
// as `--out` refused first.
#[test]
fn g2_out_takes_a_lock_and_refuses_a_file() {
    let d = scratch("g2-lock");
    let img = data("Step09-0001.jpg");
    let c = two_disks(&d);
    let (img, c) = (img.to_str().unwrap(), c.to_str().unwrap());
    let lock = d.join(".g2.lock");
    fs::write(&lock, format!("{} {}\n", std::process::id(), host())).unwrap();
    let args = ["photoelastic", "g2", img, "--centers", c, "--out", "g2"];
    fails_with(&args, &d, "is writing G^2 tables into this directory");
    assert!(
        !d.join("g2").exists(),
        "nothing written while another holds it"
    );
    // A stale lock (its process gone) is taken over, and given back.
    fs::write(&lock, format!("{} {}\n", u32::MAX - 7, host())).unwrap();
    let o = regolith(&args, &d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(d.join("g2/g2.csv").is_file() && d.join("g2/g2_contacts.csv").is_file());
    assert!(leftovers(&d).is_empty() && leftovers(&d.join("g2")).is_empty());
    fs::write(d.join("taken"), "mine").unwrap();
    let args = ["photoelastic", "g2", img, "--centers", c, "--out", "taken"];
    fails_with(&args, &d, "--out = taken: is a file");
    assert_eq!(fs::read_to_string(d.join("taken")).unwrap(), "mine");
    fs::remove_dir_all(&d).unwrap();
}

// The same for `calibrate --out` (the diametric series) and `calibrate --run` (whose default
// output, the run's photoelastic/, is the render's: a render in progress keeps it).
#[test]
fn calibrate_out_takes_a_lock_and_refuses_a_file() {
    let d = scratch("calibrate-lock");
    let lock = d.join(".cal.lock");
    fs::write(&lock, format!("{} {}\n", std::process::id(), host())).unwrap();
    let quick = ["--steps", "3", "--radius-px", "8"];
    let args = |out: &'static str| {
        let mut v = vec!["photoelastic", "calibrate", "--out", out];
        v.extend(quick);
        v
    };
    fails_with(
        &args("cal"),
        &d,
        "is writing a photoelastic calibration into this directory",
    );
    assert!(!d.join("cal").exists());
    fs::remove_file(&lock).unwrap();
    let o = regolith(&args("cal"), &d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(d.join("cal/calibration.json").is_file());
    assert!(leftovers(&d).is_empty() && leftovers(&d.join("cal")).is_empty());
    fs::write(d.join("taken"), "mine").unwrap();
    fails_with(&args("taken"), &d, "--out = taken: is a file");
    let run = pendulum_run(&d);
    fs::write(
        run.join(".photoelastic.lock"),
        format!("{} {}\n", std::process::id(), host()),
    )
    .unwrap();
    fails_with(
        &["photoelastic", "calibrate", "--run", "pend"],
        &d,
        "is writing a photoelastic calibration into this directory",
    );
    fs::remove_dir_all(&d).unwrap();
}

// Found by fuzz/ (target `state`): a `state.json` whose CMA-ES state does not fit the plan
// (`cma.n` 4 for 2 parameters) made the resumed calibration panic; refused now, before any run.
#[test]
fn a_resumed_calibration_refuses_a_state_that_does_not_fit_its_plan() {
    let d = scratch("calibrate-state");
    let inputs =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../regolith-io/tests/fuzz_inputs/state");
    let plan = fs::read_to_string(inputs.join("plan.toml")).unwrap();
    fs::write(d.join("plan.toml"), &plan).unwrap();
    let mut state: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(inputs.join("good.json")).unwrap()).unwrap();
    state["plan_text"] = plan.into();
    state["cma"]["n"] = 4.into();
    fs::create_dir_all(d.join("cal")).unwrap();
    fs::write(d.join("cal/state.json"), state.to_string()).unwrap();
    fails_with(
        &["calibrate", "plan.toml", "--out", "cal"],
        &d,
        "cal/state.json: not a calibration state of this plan: cma.n = 4: the plan has 2 parameters",
    );
    assert_eq!(
        fs::read_dir(d.join("cal")).unwrap().count(),
        1,
        "no run started"
    );
    fs::remove_dir_all(&d).unwrap();
}

// Found while writing fuzz/'s `robot` seeds: a robot or pendulum run with no settling
// (`settle_time = 0`, an allowed value) sampled its contacts before the first step and panicked
// on the neighbour list's empty index; such a run now starts with no contacts.
#[test]
fn runs_with_no_settling_sample_their_start_without_a_panic() {
    let d = scratch("no-settle");
    for (kind, duration) in [("hexapod", "0.001"), ("pendulum", "0.001")] {
        let out = format!("{kind}-run");
        let o = regolith(
            &[
                "run",
                kind,
                "-q",
                "--out",
                &out,
                "--set",
                "settle_time=0",
                "--set",
                &format!("duration={duration}"),
            ],
            &d,
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{kind}: {e}");
        assert!(!e.contains("panicked"), "{kind}: {e}");
        let rows = fs::read_to_string(d.join(&out).join("timeseries.csv")).unwrap();
        assert!(
            rows.lines().count() >= 2,
            "{kind}: a header and a row: {rows}"
        );
    }
    fs::remove_dir_all(&d).unwrap();
}
