//! End-to-end tests of `regolith rft`: predictions write the DEM kind's files, a small
//! calibration runs, resumes and fits, and bad input exits 2 naming the key or flag.

mod common;
use common::{regolith, scratch_in, stderr, stdout};
use std::fs;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    scratch_in("rft", name)
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn predict_writes_the_dem_kinds_columns() {
    let d = scratch("predict");
    let o = regolith(
        &[
            "rft",
            "predict",
            "wheel",
            "--zeta",
            "3e5",
            "--out",
            "w",
            "--set",
            "duration=1",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let header = fs::read_to_string(d.join("w/timeseries.csv")).unwrap();
    let header = header.lines().next().unwrap().to_string();
    assert_eq!(header, regolith_testbeds::observe::wheel::COLUMNS.join(","));
    let s = summary(&d.join("w"));
    assert_eq!(s["model"], "rft");
    assert_eq!(s["scenario"], "wheel");
    // The hub carries the traction load in steady driving: drawbar pull near T_l = 4.9 N.
    let pull = s["mean_drawbar_pull"].as_f64().unwrap();
    assert!(pull > 2.0 && pull < 8.0, "{pull}");
    assert!(d.join("w/scenario.toml").is_file());

    let o = regolith(
        &["rft", "predict", "pendulum", "--zeta", "2e4", "--out", "p"],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&d.join("p"));
    assert!(s["peak_torque"].as_f64().unwrap() > 0.0);
}

/// A robot's prediction writes the DEM robot run's files: the same columns of
/// `timeseries.csv`, `joints.csv` and `legs.csv` and the same summary keys.
#[test]
fn predict_writes_the_robot_runs_files() {
    let d = scratch("predict_robot");
    let dem = regolith(
        &[
            "run",
            "hexapod",
            "--out",
            "dem",
            "--quiet",
            "--set",
            "duration=0.3",
        ],
        &d,
    );
    assert!(dem.status.success(), "{}", stderr(&dem));
    let rft = regolith(
        &[
            "rft",
            "predict",
            "hexapod",
            "--zeta",
            "2.6e5",
            "--out",
            "rft",
            "--quiet",
            "--set",
            "duration=0.3",
        ],
        &d,
    );
    assert!(rft.status.success(), "{}", stderr(&rft));
    for file in ["timeseries.csv", "joints.csv", "legs.csv"] {
        let header = |run: &str| {
            let text = fs::read_to_string(d.join(run).join(file)).unwrap();
            text.lines().next().unwrap().to_string()
        };
        assert_eq!(header("rft"), header("dem"), "{file}");
    }
    let (s_dem, s_rft) = (summary(&d.join("dem")), summary(&d.join("rft")));
    assert_eq!(s_rft["model"], "rft");
    for (key, _) in s_dem.as_object().unwrap() {
        // What the run harness adds (the wheel's prediction has none of them either).
        let harness = [
            "name",
            "wall_seconds",
            "threads",
            "dt",
            "grain_steps_per_second",
        ];
        if !harness.contains(&key.as_str()) {
            assert!(s_rft.get(key).is_some(), "RFT's summary lacks `{key}`");
        }
    }
    // A bad robot key stops before anything runs, naming it.
    let o = regolith(
        &[
            "rft",
            "predict",
            "hexapod",
            "--zeta",
            "2.6e5",
            "--out",
            "bad",
            "--set",
            "robot.x=5.0",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("robot.x"), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim().lines().count(), 1, "{}", stderr(&o));
}

#[test]
fn predict_refuses_bad_input_with_exit_2() {
    let d = scratch("predict_bad");
    let cases: [(&[&str], &str); 6] = [
        (&["rft", "predict", "wheel"], "--zeta or --model"),
        (&["rft", "predict", "wheel", "--zeta", "-1"], "--zeta = -1"),
        (
            &["rft", "predict", "wheel", "--zeta", "3e5", "--dt", "0"],
            "--dt = 0: allowed a finite time step > 0",
        ),
        (
            &["rft", "predict", "wheel", "--zeta", "3e5", "--dt", "-1e-3"],
            "--dt = -0.001",
        ),
        (
            &["rft", "predict", "bed", "--zeta", "1e5"],
            "RFT predicts the kinds pendulum, wheel, robot",
        ),
        (
            &["rft", "predict", "wheel", "--model", "missing.toml"],
            "--model = missing.toml",
        ),
    ];
    for (args, want) in cases {
        let o = regolith(args, &d);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn bad_plans_exit_2_naming_the_key() {
    let d = scratch("plans");
    let base = fs::read_to_string(root().join("docs/examples/rft_plate.toml")).unwrap();
    for (from, to, key) in [
        ("beta = [-90, 90, 7]", "beta = [-120, 90, 7]", "grid.beta"),
        ("gamma = [-90, 90, 7]", "gamma = [-90, 90, 1]", "grid.gamma"),
        ("width = 0.012", "width = 0.2", "plate.width"),
    ] {
        let text = base.replacen(from, to, 1);
        assert_ne!(text, base);
        fs::write(d.join("plan.toml"), text).unwrap();
        let o = regolith(&["rft", "calibrate", "plan.toml", "--out", "c"], &d);
        assert_eq!(o.status.code(), Some(2), "{key}: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(key), "{key}: {err}");
    }
}

#[test]
fn small_calibration_runs_fits_and_resumes() {
    let d = scratch("calibrate");
    let plan = root().join("docs/examples/rft_plate.toml");
    let plan = plan.to_str().unwrap();
    let o = regolith(&["rft", "calibrate", plan, "--out", "c", "--quiet"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["rft.toml", "maps.csv", "maps.png", "rft-plan.toml"] {
        assert!(d.join("c").join(f).is_file(), "{f}");
    }
    let maps = fs::read_to_string(d.join("c/maps.csv")).unwrap();
    assert_eq!(maps.lines().count(), 1 + 49);
    // The DEM's horizontal plate pushed down meets more resistance than pulled up.
    let row = |b: &str, g: &str| -> Vec<f64> {
        maps.lines()
            .find(|l| l.starts_with(&format!("{b},{g},")))
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect()
    };
    assert!(row("0", "90")[4] > row("0", "-90")[4].abs());
    // rft.toml is a model predict reads.
    let o = regolith(
        &[
            "rft",
            "predict",
            "pendulum",
            "--model",
            "c/rft.toml",
            "--out",
            "p",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Run again: every case is read back.
    let o = regolith(&["rft", "calibrate", plan, "--out", "c"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("(0 run now)"), "{}", stdout(&o));
}

#[test]
fn sweep_runs_on_the_surrogate() {
    let d = scratch("sweep");
    let file = root().join("docs/examples/rft_slips.toml");
    let o = regolith(
        &["sweep", file.to_str().unwrap(), "--out", "s", "--quiet"],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let table = fs::read_to_string(d.join("s/summary.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 5, "{table}");
    let case = fs::read_dir(d.join("s/cases"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    assert_eq!(summary(&case.path())["model"], "rft");
    // [rft] is required with model = "rft".
    let text = fs::read_to_string(&file).unwrap().replace("zeta = 3e5", "");
    fs::write(d.join("bad.toml"), text).unwrap();
    let o = regolith(&["sweep", "bad.toml", "--out", "b"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("rft"), "{}", stderr(&o));
}

#[test]
fn optimize_on_the_surrogate_confirms_the_best_on_the_dem() {
    let d = scratch("optimize");
    let plan = r#"base = "wheel"
model = "rft"
seeds = [1]
[rft]
zeta = 3e5
[set]
"control.mode" = "slip"
"control.slip" = 0.3
"bed.length" = 0.5
"bed.depth" = 0.04
duration = 0.3
settle_time = 0.1
[[parameter]]
key = "wheel.lug_length"
min = 0.005
max = 0.015
[objective]
summary = "tractive_efficiency"
sense = "max"
[method]
screening = 2
population = 4
[stop]
budget = 10
"#;
    fs::write(d.join("opt.toml"), plan).unwrap();
    let o = regolith(&["optimize", "opt.toml", "--out", "o", "--quiet"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    // Every generation ran on RFT; the best ran once more on the DEM.
    let gen = fs::read_dir(d.join("o"))
        .unwrap()
        .flatten()
        .find(|e| e.file_name().to_string_lossy().starts_with("gen-"))
        .unwrap();
    let case = fs::read_dir(gen.path().join("cases"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    assert_eq!(summary(&case.path())["model"], "rft");
    let dem = summary(&d.join("o/best_dem"));
    assert!(dem.get("model").is_none());
    assert!(dem["grains"].as_f64().unwrap() > 100.0);
    let report = fs::read_to_string(d.join("o/report.txt")).unwrap();
    assert!(report.contains("best candidate on the DEM"), "{report}");
    // model = "rft" without [rft] is refused before any run.
    fs::write(d.join("bad.toml"), plan.replace("[rft]\nzeta = 3e5\n", "")).unwrap();
    let o = regolith(&["optimize", "bad.toml", "--out", "b"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("rft"), "{}", stderr(&o));
}

/// The column `name` of a sweep's `summary.csv`, one value per case in its order.
fn summary_column(table: &str, name: &str) -> Vec<f64> {
    let mut lines = table.lines();
    let k = lines
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

/// A gait sweep of the hexapod on the surrogate: every case an RFT robot run, and the
/// faster gait walks faster (the surrogate's trend of the gait study).
#[test]
fn robot_sweep_runs_on_the_surrogate() {
    let d = scratch("robot_sweep");
    let plan = r#"base = "hexapod"
mode = "grid"
model = "rft"
[rft]
zeta = 2.6e5
[vary]
"controller.frequency" = [1.0, 2.0]
[set]
settle_time = 0.1
duration = 1.0
"output.frames" = 0
"#;
    fs::write(d.join("gait.toml"), plan).unwrap();
    let o = regolith(&["sweep", "gait.toml", "--out", "s", "--quiet"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = fs::read_to_string(d.join("s/summary.csv")).unwrap();
    assert_eq!(summary_column(&table, "controller.frequency"), [1.0, 2.0]);
    assert_eq!(summary_column(&table, "grains"), [0.0, 0.0]);
    let speed = summary_column(&table, "mean_speed");
    assert!(speed[0] > 0.0 && speed[1] > 1.5 * speed[0], "{speed:?}");
    for case in fs::read_dir(d.join("s/cases")).unwrap().flatten() {
        assert_eq!(summary(&case.path())["model"], "rft");
        assert!(case.path().join("joints.csv").is_file());
    }
}

/// The gait optimize on the surrogate: every candidate an RFT robot run, then the best
/// re-run on the DEM (a poured bed of grains), the report giving both scores.
#[test]
fn robot_optimize_on_the_surrogate_confirms_the_best_on_the_dem() {
    let d = scratch("robot_optimize");
    let plan = r#"base = "hexapod"
model = "rft"
seeds = [1]
[rft]
zeta = 2.6e5
[set]
settle_time = 0.05
duration = 0.3
"bed.length" = 0.5
"bed.depth" = 0.03
"output.frames" = 0
[[parameter]]
key = "controller.frequency"
min = 0.5
max = 3.0
[objective]
summary = "speed_per_power"
sense = "max"
[[constraint]]
summary = "mean_speed"
min = 0.0
[method]
screening = 2
population = 2
[stop]
budget = 4
"#;
    fs::write(d.join("opt.toml"), plan).unwrap();
    let o = regolith(&["optimize", "opt.toml", "--out", "o", "--quiet"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let gens: Vec<_> = fs::read_dir(d.join("o"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("gen-"))
        .collect();
    assert!(!gens.is_empty());
    for g in gens {
        for case in fs::read_dir(g.path().join("cases")).unwrap().flatten() {
            assert_eq!(summary(&case.path())["model"], "rft");
        }
    }
    let dem = summary(&d.join("o/best_dem"));
    assert!(dem.get("model").is_none());
    assert!(dem["grains"].as_f64().unwrap() > 100.0);
    assert!(dem["speed_per_power"].as_f64().unwrap().is_finite());
    let report = fs::read_to_string(d.join("o/report.txt")).unwrap();
    assert!(report.contains("best candidate on the DEM"), "{report}");
    // Both figures of the design, the DEM's beside the surrogate's.
    let on_dem = format!("speed_per_power = {} (RFT: ", dem["speed_per_power"]);
    assert!(report.contains(&on_dem), "{report}");
    assert!(report.contains("mean_speed = "), "{report}");
}
