//! The trend of a wheel study, shortened (a safety net of the refactors): a small version of
//! `studies/slip_lug_length.toml` (seed section 3.4, Figs. 3.16-3.17: slip-based control, lug
//! length 10 mm, lug width 5 mm) run through `regolith sweep` on a tiny bed with a short drive.
//!
//! - Its `summary.csv` must give exactly the stored per-case figures of the study
//!   (`tests/references/study_trend.json`).
//! - The seed's trend must hold: more gross traction and more drawbar pull at higher slip.
//!
//! A change of results is allowed only where an issue asks for it; then rewrite the file with
//! `REGOLITH_BLESS_REFERENCES=1 cargo test --release -p regolith-cli --test study_trend` in the
//! same commit and give the reason there.

mod common;

use common::{regolith, scratch_in, stderr};
use serde_json::{json, Map, Value};
use std::fs;
use std::path::Path;

/// The shortened study: three slips of the seven, one lug length of the two, a 0.4 m x 0.04 m
/// bed (~1,100 grains) and 0.2 s of settling + 0.3 s of drive (a few seconds per case).
const SWEEP: &str = r#"# studies/slip_lug_length.toml, shortened (tests/study_trend.rs)
base = "wheel"
mode = "grid"

[vary]
"control.slip" = [0.1, 0.25, 0.4]

[set]
"control.mode" = "slip"
"control.omega" = 2.0
"wheel.lug_length" = 0.010
"wheel.lug_width" = 0.005
"bed.length" = 0.4
"bed.depth" = 0.04
settle_time = 0.2
duration = 0.3
"output.frames" = 0
"#;

/// The varied key and the figures of the study (seed Fig. 3.17) kept per case.
const KEY: &str = "control.slip";
const METRICS: [&str; 7] = [
    "mean_slip",
    "mean_sinkage",
    "mean_gross_traction",
    "mean_drawbar_pull",
    "mean_torque",
    "tractive_efficiency",
    "distance",
];

/// Runs the sweep; its cases (name, key value and figures), in the order of `summary.csv`.
fn run_study() -> Vec<(String, Map<String, Value>)> {
    let d = scratch_in("study-trend", "slip");
    fs::write(d.join("study.toml"), SWEEP).unwrap();
    let o = regolith(
        &[
            "sweep",
            "study.toml",
            "--out",
            "out",
            "--threads",
            "2",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = fs::read_to_string(d.join("out/summary.csv")).unwrap();
    let _ = fs::remove_dir_all(&d);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("summary.csv lacks {name}: {header:?}"))
    };
    let case = col("case");
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), header.len(), "{l}");
            let mut figures = Map::new();
            for name in std::iter::once(KEY).chain(METRICS) {
                let v: f64 = f[col(name)]
                    .parse()
                    .unwrap_or_else(|_| panic!("{name} = {}: not a number", f[col(name)]));
                figures.insert(name.to_string(), json!(v));
            }
            (f[case].to_string(), figures)
        })
        .collect()
}

fn figure(case: &Map<String, Value>, name: &str) -> f64 {
    case[name].as_f64().unwrap()
}

#[test]
fn the_shortened_slip_study_gives_its_stored_figures_and_the_seed_trend() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/references/study_trend.json");
    let cases = run_study();
    let names: Vec<&str> = cases.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["slip=0.1", "slip=0.25", "slip=0.4"]);
    let got = json!({
        "sweep": SWEEP,
        "cases": Value::Object(
            cases
                .iter()
                .map(|(n, f)| (n.clone(), Value::Object(f.clone())))
                .collect()
        ),
    });

    // The stored figures, exactly.
    if std::env::var_os("REGOLITH_BLESS_REFERENCES").is_some() {
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(&path, serde_json::to_string_pretty(&got).unwrap() + "\n").unwrap();
    } else {
        let stored: Value = serde_json::from_str(
            &fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
        )
        .unwrap();
        assert_eq!(
            got["sweep"],
            stored["sweep"],
            "the sweep differs from the one of {}: bless it again",
            path.display()
        );
        for name in &names {
            assert_eq!(
                got["cases"][name],
                stored["cases"][name],
                "{name}: figures differ from {} (see this file's header)",
                path.display()
            );
        }
        assert_eq!(got, stored, "{}", path.display());
    }

    // The trend, apart from the exact figures: the wheel runs at the slip it is given, and
    // gross traction and drawbar pull grow with it (seed Fig. 3.17), by clear margins.
    for (name, f) in &cases {
        let (set, mean) = (figure(f, KEY), figure(f, "mean_slip"));
        assert!(
            (mean - set).abs() < 1e-6,
            "{name}: mean slip {mean}, set {set}"
        );
    }
    for metric in ["mean_gross_traction", "mean_drawbar_pull"] {
        let v: Vec<f64> = cases.iter().map(|(_, f)| figure(f, metric)).collect();
        assert!(
            v.windows(2).all(|w| w[1] > 1.05 * w[0] && w[0] > 0.0),
            "{metric} does not grow with the slip by 5 % a step: {v:?}"
        );
    }
}
