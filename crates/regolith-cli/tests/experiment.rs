//! `regolith experiment import` and `regolith compare` end to end: motor, track and
//! photoelastic imports, the bad inputs (exit 2, one line, nothing left behind), and compare
//! against a short real pendulum run, as a run and as a sweep of two cases.

mod common;

use common::{regolith, scratch_in, stderr};
use serde_json::Value;
use std::fs;
use std::path::Path;

fn scratch(name: &str) -> std::path::PathBuf {
    scratch_in("experiment", name)
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&fs::read_to_string(p).unwrap()).unwrap()
}

/// A seeded uniform generator (SplitMix64), so the noisy logs are the same every run.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A motor log at 1 kHz: 0.85 mN m (+- noise) before the impact, a 5 ms rise to `peak`, a
/// 0.1 s decay; the encoder in degrees from the impact point at 0.818 rad/s; the motor speed
/// in rpm. `encoder`: with the angle column.
fn motor_log(impact: f64, peak: f64, noise: f64, seed: u64, encoder: bool) -> String {
    let mut rng = Rng(seed);
    let mut s = String::from(if encoder {
        "time_s,torque_mNm,speed_rpm,angle [deg]\n"
    } else {
        "time_s,torque_mNm,speed_rpm\n"
    });
    for k in 0..1200 {
        let t = k as f64 * 1e-3;
        let x = t - impact;
        let tau = if x < 0.0 {
            0.85
        } else {
            0.85 + (peak - 0.85) * (x / 0.005).min(1.0) * (-(x - 0.005).max(0.0) / 0.1).exp()
        } + noise * (rng.next() - 0.5);
        let rpm = 0.818 * 128.0 * 60.0 / (2.0 * std::f64::consts::PI);
        s += &format!("{t},{tau},{rpm}");
        if encoder {
            s += &format!(",{}", (x * 0.818).to_degrees());
        }
        s.push('\n');
    }
    s
}

#[test]
fn motor_import_reproduces_eq_4_1_and_averages_repeats() {
    let d = scratch("motor");
    // The seed's figures without noise: 7.18 mN m peak over 0.85 before the impact.
    fs::write(d.join("seed.csv"), motor_log(0.4, 7.18, 0.0, 1, true)).unwrap();
    let o = regolith(
        &[
            "experiment",
            "import",
            "motor",
            "seed.csv",
            "--out",
            "seed",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let src = json(&d.join("seed/source.json"));
    let peak = src["peak"]["value"].as_f64().unwrap();
    assert!(
        (peak / 0.48 - 1.0).abs() < 0.005,
        "peak {peak} N m, the seed's 0.48"
    );
    assert!((src["files"][0]["tau_0"].as_f64().unwrap() - 0.85e-3).abs() < 1e-9);
    assert!((src["impact_time"].as_f64().unwrap() - 0.4).abs() < 1e-9);
    assert_eq!(src["bed"], "pendulum");
    assert_eq!(src["constants"]["gear_ratio"], 128.0);
    assert_eq!(src["constants"]["efficiency"], 0.59);
    let ts = fs::read_to_string(d.join("seed/timeseries.csv")).unwrap();
    assert_eq!(
        ts.lines().next().unwrap(),
        "t,torque,torque_std,omega,omega_std"
    );
    // omega after the reduction.
    let row: Vec<f64> = ts
        .lines()
        .nth(5)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!((row[3] - 0.818).abs() < 1e-9, "{row:?}");

    // Two noisy repeats without an encoder (torque criterion), impacts 0.3 s and 0.45 s.
    fs::write(d.join("r1.csv"), motor_log(0.3, 7.0, 0.05, 2, false)).unwrap();
    fs::write(d.join("r2.csv"), motor_log(0.45, 8.0, 0.05, 3, false)).unwrap();
    let o = regolith(
        &[
            "experiment",
            "import",
            "motor",
            "r1.csv",
            "r2.csv",
            "--out",
            "rep",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let src = json(&d.join("rep/source.json"));
    for (k, at) in [(0, 0.3), (1, 0.45)] {
        let t = src["files"][k]["impact_time"].as_f64().unwrap();
        // Within one sample (1 ms) of the true impact.
        assert!(
            (t - at).abs() <= 1e-3 + 1e-9,
            "run {k}: impact {t}, true {at}"
        );
    }
    // The mean peak is that of the mean of 7.0 and 8.0 through Eq. 4.1, at the first run's.
    let peak = src["peak"]["value"].as_f64().unwrap();
    let want = 0.59 * (7.5 - 0.85) * 1e-3 * 128.0;
    assert!((peak / want - 1.0).abs() < 0.02, "{peak} vs {want}");
    assert!((src["peak"]["time"].as_f64().unwrap() - 0.305).abs() < 2.5e-3);
    assert_eq!(src["runs"], 2);

    // A wheel's current log (Fig. 4.12): torque constant, no impact, `torque_input`.
    fs::write(
        d.join("cur.csv"),
        "t [ms],current [mA]\n0,100\n10,150\n20,120\n",
    )
    .unwrap();
    let args = [
        "experiment",
        "import",
        "motor",
        "cur.csv",
        "--bed",
        "wheel",
        "--no-impact",
        "--torque-constant",
        "0.0123",
        "--out",
        "wheel",
        "-q",
    ];
    let o = regolith(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let ts = fs::read_to_string(d.join("wheel/timeseries.csv")).unwrap();
    assert!(ts.starts_with("t,torque_input,torque_input_std\n"), "{ts}");
    let v: f64 = ts
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!((v - 0.150 * 0.0123 * 0.59 * 128.0).abs() < 1e-12, "{v}");
    fs::remove_dir_all(&d).unwrap();
}

/// Issue 31's done-when: a motor log as a spreadsheet in a decimal-comma locale exports it (a
/// byte-order mark, quoted names, `;` between fields, decimal commas, CRLF) imports to the
/// same `timeseries.csv` as the plain file.
#[test]
fn a_spreadsheet_export_of_a_motor_log_imports_as_the_plain_log() {
    let d = scratch("spreadsheet");
    let plain = motor_log(0.4, 7.18, 0.05, 4, true);
    let mut sheet = String::from("\u{feff}");
    for (k, line) in plain.lines().enumerate() {
        let fields: Vec<String> = line
            .split(',')
            .map(|f| match k {
                0 => format!("\"{f}\""),
                _ => f.replace('.', ","),
            })
            .collect();
        sheet += &fields.join(";");
        sheet += "\r\n";
    }
    assert!(
        sheet.starts_with("\u{feff}\"time_s\";\"torque_mNm\";"),
        "{sheet}"
    );
    fs::write(d.join("plain.csv"), &plain).unwrap();
    fs::write(d.join("sheet.csv"), &sheet).unwrap();
    for name in ["plain", "sheet"] {
        let file = format!("{name}.csv");
        let o = regolith(
            &["experiment", "import", "motor", &file, "--out", name, "-q"],
            &d,
        );
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
    let ts = |n: &str| fs::read_to_string(d.join(n).join("timeseries.csv")).unwrap();
    assert_eq!(ts("sheet"), ts("plain"));
    let src = json(&d.join("sheet/source.json"));
    assert_eq!(src["files"][0]["rows"], 1200);
    assert_eq!(src["files"][0]["time"]["column"], "time_s");
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn track_and_photoelastic_imports() {
    let d = scratch("track");
    let mut s = String::from("t [ms],x [px],y [px]\n");
    for k in 0..200 {
        let t = k as f64 * 10.0;
        s += &format!(
            "{t},{},{}\n",
            100.0 + 0.02 * 1000.0 * t / 1000.0 * 1.0,
            50.0
        );
    }
    fs::write(d.join("track.csv"), s).unwrap();
    // 1000 px per m: 20 px/s is 0.02 m/s; omega r = 0.409 * 0.114.
    let args = [
        "experiment",
        "import",
        "track",
        "track.csv",
        "--px-per-m",
        "1000",
        "--omega",
        "0.409",
        "--radius",
        "0.114",
        "--out",
        "tr",
        "-q",
    ];
    let o = regolith(&args, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let ts = fs::read_to_string(d.join("tr/timeseries.csv")).unwrap();
    let head: Vec<&str> = ts.lines().next().unwrap().split(',').collect();
    let row: Vec<f64> = ts
        .lines()
        .nth(100)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let col = |n: &str| row[head.iter().position(|h| *h == n).unwrap()];
    assert!((col("vx") - 0.02).abs() < 1e-9, "{row:?}");
    assert!((col("slip") - (1.0 - 0.02 / (0.409 * 0.114))).abs() < 1e-9);
    assert_eq!(json(&d.join("tr/source.json"))["bed"], "wheel");

    // A solve output of two frames.
    fs::create_dir_all(d.join("solve")).unwrap();
    fs::write(
        d.join("solve/particles.csv"),
        "image,disk,id,x_px,y_px,r_px,edge,g2,residual,flags\n\
         f/000010.png,1,3,0,0,10,0,1,0,solved\nf/000010.png,2,4,20,0,10,0,1,0,solved\n\
         f/000011.png,1,3,0,0,10,0,1,0,solved\n",
    )
    .unwrap();
    fs::write(
        d.join("solve/contacts.csv"),
        "image,i,j,beta,normal_force,tangential_force,mismatch,residual_i,residual_j\n\
         f/000010.png,3,4,0,0.8,0.1,0,0,0\n",
    )
    .unwrap();
    let o = regolith(
        &[
            "experiment",
            "import",
            "photoelastic",
            "solve",
            "--out",
            "ph",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let ts = fs::read_to_string(d.join("ph/timeseries.csv")).unwrap();
    let lines: Vec<&str> = ts.lines().collect();
    assert!(lines[0].starts_with("t,max_contact_force,"));
    let r: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    assert!((r[0] - 0.010).abs() < 1e-12 && (r[1] - 0.8f64.hypot(0.1)).abs() < 1e-12);
    assert_eq!(r[3], 2.0, "{r:?}");
    assert!(json(&d.join("ph/source.json"))["bed"].is_null());
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_inputs_exit_2_with_one_line_and_leave_nothing() {
    let d = scratch("bad");
    fs::write(d.join("ok.csv"), motor_log(0.4, 7.18, 0.0, 1, true)).unwrap();
    fs::write(d.join("notime.csv"), "x [m],torque_mNm\n0,1\n1,2\n").unwrap();
    fs::write(d.join("back.csv"), "t [s],torque_mNm\n0,1\n2,2\n1,3\n").unwrap();
    fs::write(d.join("unit.csv"), "t [s],torque [kgf cm]\n0,1\n1,2\n").unwrap();
    fs::write(d.join("tunit.csv"), "t [fortnight],torque_mNm\n0,1\n1,2\n").unwrap();
    // Finite as written, not once through the gearbox (0.59 x 128).
    fs::write(
        d.join("huge.csv"),
        "t [s],torque [N m]\n0,1\n1,1e308\n2,1\n",
    )
    .unwrap();
    fs::write(d.join("inf.csv"), "t [s],torque [N m]\n0,1\n1,inf\n").unwrap();
    let cases: [(&[&str], &[&str]); 10] = [
        (
            &["motor", "huge.csv", "--no-impact"],
            &["huge.csv line 3: `torque`", "expected a finite number"],
        ),
        (
            &["motor", "inf.csv"],
            &[
                "inf.csv line 3, column 2",
                "`inf`: expected a finite number",
            ],
        ),
        (&["motor", "notime.csv"], &["notime.csv", "no time column"]),
        (&["motor", "back.csv"], &["back.csv", "t [s]", "backwards"]),
        (
            &["motor", "unit.csv"],
            &["unit.csv", "torque [kgf cm]", "allowed: N m, mN m"],
        ),
        (
            &["motor", "tunit.csv"],
            &["tunit.csv", "fortnight", "allowed: s, ms"],
        ),
        (
            &["motor", "ok.csv", "--gear-ratio", "0"],
            &["--gear-ratio = 0", "allowed > 0"],
        ),
        (
            &["motor", "ok.csv", "--gear-ratio", "-2"],
            &["--gear-ratio = -2", "allowed > 0"],
        ),
        (
            &["motor", "ok.csv", "--efficiency", "1.2"],
            &["--efficiency = 1.2", "(0, 1]"],
        ),
        (
            &["motor", "ok.csv", "--efficiency", "0"],
            &["--efficiency = 0", "(0, 1]"],
        ),
    ];
    for (args, want) in cases {
        let mut a = vec!["experiment", "import"];
        a.extend_from_slice(args);
        a.extend_from_slice(&["--out", "out"]);
        let o = regolith(&a, &d);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert_eq!(
            e.trim_end().lines().count(),
            1,
            "{args:?}: not one line: {e}"
        );
        assert!(!e.contains("panicked"), "{e}");
        for w in want {
            assert!(e.contains(w), "{args:?}: `{w}` missing from {e}");
        }
        let left: Vec<_> = fs::read_dir(&d)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains("out"))
            .collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
    fs::remove_dir_all(&d).unwrap();
}

/// A short pendulum run in `d/run` (0.1 s of drive: the impact and the first peak).
fn pendulum_run(d: &Path) -> Value {
    let o = regolith(
        &[
            "run",
            "pendulum",
            "-q",
            "--out",
            "run",
            "--set",
            "duration=0.1",
            "--set",
            "settle_time=0.002",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    json(&d.join("run/summary.json"))
}

fn metric(v: &Value, quantity: &str, case: &str) -> Value {
    v["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["quantity"] == quantity && m["case"] == case)
        .unwrap_or_else(|| panic!("no {quantity} of case `{case}` in {v}"))
        .clone()
}

#[test]
fn compare_against_a_pendulum_run_and_a_sweep() {
    let d = scratch("compare");
    let summary = pendulum_run(&d);
    let impact = summary["impact_time"].as_f64().unwrap();
    // An "experiment" that is the run's own torque: compare must find it identical.
    fs::create_dir_all(d.join("same")).unwrap();
    let ts = fs::read_to_string(d.join("run/timeseries.csv")).unwrap();
    let mut own = String::from("t,torque\n");
    for l in ts.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        own += &format!("{},{}\n", f[0], f[3]);
    }
    fs::write(d.join("same/timeseries.csv"), own).unwrap();
    let src = serde_json::json!({"kind": "motor", "bed": "pendulum", "impact_time": impact});
    fs::write(d.join("same/source.json"), src.to_string()).unwrap();
    let o = regolith(&["compare", "run", "same", "--out", "c1", "-q"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let c = json(&d.join("c1/compare.json"));
    assert_eq!(c["align"], "impact");
    let m = metric(&c, "torque", "");
    assert_eq!(m["peak_ratio"], 1.0, "{m}");
    assert_eq!(m["peak_offset"], 0.0, "{m}");
    assert_eq!(m["rms"], 0.0, "{m}");
    assert!(
        (m["pearson_r"].as_f64().unwrap() - 1.0).abs() < 1e-12,
        "{m}"
    );
    assert!(d.join("c1/compare.png").is_file() && d.join("c1/compare.csv").is_file());

    // The same torque twice as high and 10 ms later: ratio 0.5, offset -0.01 s.
    let shifted: String = fs::read_to_string(d.join("same/timeseries.csv"))
        .unwrap()
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 0 {
                return format!("{l}\n");
            }
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            format!("{},{}\n", f[0] + 0.01, 2.0 * f[1])
        })
        .collect();
    fs::create_dir_all(d.join("shift")).unwrap();
    fs::write(d.join("shift/timeseries.csv"), shifted).unwrap();
    fs::write(d.join("shift/source.json"), src.to_string()).unwrap();
    let o = regolith(
        &[
            "compare", "run", "shift", "--align", "start", "--out", "c2", "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let m = metric(&json(&d.join("c2/compare.json")), "torque", "");
    assert!(
        (m["peak_ratio"].as_f64().unwrap() - 0.5).abs() < 1e-12,
        "{m}"
    );
    // Aligned at their starts, the shifted copy is the same curve 0 s later; at impact
    // (both at `impact`), 10 ms later.
    assert!(m["peak_offset"].as_f64().unwrap().abs() < 1e-9, "{m}");
    let o = regolith(&["compare", "run", "shift", "--out", "c3", "-q"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = metric(&json(&d.join("c3/compare.json")), "torque", "");
    assert!(
        (m["peak_offset"].as_f64().unwrap() + 0.01).abs() < 1e-9,
        "{m}"
    );

    // An imported motor log beside it, with a window.
    fs::write(d.join("log.csv"), motor_log(0.4, 7.18, 0.05, 5, true)).unwrap();
    let o = regolith(
        &[
            "experiment",
            "import",
            "motor",
            "log.csv",
            "--out",
            "motor",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = regolith(
        &[
            "compare", "run", "motor", "same", "--window", "0,0.05", "--out", "c4",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let c = json(&d.join("c4/compare.json"));
    let m = c["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["experiment"] == "motor" && m["quantity"] == "torque")
        .unwrap()
        .clone();
    assert_eq!(m["window"], serde_json::json!([0.0, 0.05]));
    assert!(m["peak_ratio"].as_f64().unwrap() > 0.0 && m["rms"].as_f64().unwrap() > 0.0);

    // A wheel experiment against the pendulum run: exit 2, naming both.
    let mut s = String::from("t [s],x [m],y [m]\n");
    for k in 0..50 {
        s += &format!("{},{},0\n", k as f64 * 0.01, k as f64 * 1e-4);
    }
    fs::write(d.join("track.csv"), s).unwrap();
    let o = regolith(
        &[
            "experiment",
            "import",
            "track",
            "track.csv",
            "--out",
            "wheel",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = regolith(&["compare", "run", "wheel", "--out", "c5"], &d);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(
        e.contains("wheel experiment") && e.contains("pendulum run"),
        "{e}"
    );
    assert!(!d.join("c5").exists());

    // A sweep directory of two cases (copies of the run): one row of metrics per case.
    for case in ["omega=10", "omega=20"] {
        let to = d.join("sweep/cases").join(case);
        fs::create_dir_all(&to).unwrap();
        for f in ["scenario.toml", "summary.json", "timeseries.csv"] {
            fs::copy(d.join("run").join(f), to.join(f)).unwrap();
        }
    }
    let o = regolith(&["compare", "sweep", "same", "--out", "c6", "-q"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let c = json(&d.join("c6/compare.json"));
    for case in ["omega=10", "omega=20"] {
        assert_eq!(metric(&c, "torque", case)["rms"], 0.0);
    }
    fs::remove_dir_all(&d).unwrap();
}
