//! End-to-end tests of frames and `regolith render`: `.vtp` frames that a real VTK reader
//! opens, the pictures, chains.csv and animations of a small run, `output.render`, and bad
//! input (exit 2 with the path named).

mod common;
use common::*;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    scratch_in("render", name)
}

/// A small bed (about 150 grains) settling for 0.2 s with a frame every 0.1 s.
const SMALL_BED: [&str; 10] = [
    "--set",
    "bed.length=0.06",
    "--set",
    "bed.depth=0.02",
    "--set",
    "settle_time=0.2",
    "--set",
    "output.frames=0.1",
    "--set",
    "walls.kind=\"circles\"",
];

fn small_run(d: &Path, scenario: &str, extra: &[&str]) {
    let mut args = vec!["run", scenario, "--out", "run", "--quiet", "--threads", "2"];
    if scenario == "bed" {
        args.extend_from_slice(&SMALL_BED);
    } else {
        args.extend_from_slice(&["--set", "output.frames=0.05"]);
    }
    args.extend_from_slice(extra);
    let o = regolith(&args, d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// Width and height from a PNG header.
fn png_size(p: &Path) -> (u32, u32) {
    let b = fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert_eq!(
        &b[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        p.display()
    );
    let be = |k: usize| u32::from_be_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]);
    (be(16), be(20))
}

#[test]
fn render_writes_pictures_chains_and_animation_of_a_run() {
    let d = scratch("pictures");
    small_run(&d, "bed", &[]);
    let run = d.join("run");
    let pvd = fs::read_to_string(run.join("frames.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 3, "{pvd}");
    assert!(pvd.contains("file=\"frames/000002.vtp\""), "{pvd}");
    let o = regolith(&["render", "run", "--threads", "2"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for k in 0..3 {
        for what in [
            "bed",
            "total_directions",
            "contact_directions",
            "network",
            "chains",
        ] {
            let p = run.join(format!("forces/{what}_{k:06}.png"));
            let (w, h) = png_size(&p);
            assert!(w >= 1200 && h > 100, "{}: {w} x {h}", p.display());
        }
    }
    // No appendage in a bed: no zoomed picture.
    assert!(!run.join("forces/zoom_000000.png").exists());
    let gif = fs::read(run.join("forces/forces.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    let chains = fs::read_to_string(run.join("chains.csv")).unwrap();
    let mut lines = chains.lines();
    assert_eq!(
        lines.next(),
        Some("frame,t,grains,chains,mean_length,max_length,fraction_in_chains,t_drive")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    // A bed has no drive phase: its drive time is the simulated time.
    assert!(rows.iter().all(|r| r[7] == r[1]), "{chains}");
    // A settled bed under gravity: its lower part is above the mean stress and carries
    // chains of at least three grains.
    let last = &rows[2];
    assert!(last[3] >= 1.0, "{chains}");
    assert!(last[4] >= 3.0 && last[5] >= last[4] && last[6] > 0.0 && last[6] <= 1.0);
    for p in ["plots/kinetic_energy.png", "plots/chains.png"] {
        let (w, _) = png_size(&run.join(p));
        assert!(w >= 1000, "{p}");
    }
    // No temporary files left behind.
    for dir in [run.join("frames"), run.join("forces"), run.clone()] {
        for e in fs::read_dir(&dir).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.contains(".tmp-"), "{name} left in {}", dir.display());
        }
    }
    let _ = fs::remove_dir_all(&d);
}

#[test]
fn custom_run_with_output_render_draws_its_body_zoomed() {
    let d = scratch("custom");
    small_run(&d, "custom", &["--set", "output.render=true"]);
    let run = d.join("run");
    assert!(run.join("forces/zoom_000000.png").exists());
    assert!(run.join("forces/forces.gif").exists());
    assert!(run.join("chains.csv").exists());
    let _ = fs::remove_dir_all(&d);
}

#[test]
fn render_refuses_what_is_not_a_run_with_frames() {
    let d = scratch("bad");
    fs::create_dir_all(d.join("empty")).unwrap();
    for (args, needles) in [
        (
            vec!["render", "nowhere"],
            vec!["nowhere", "not a directory"],
        ),
        (
            vec!["render", "empty"],
            vec!["empty", "not a run directory"],
        ),
        (vec!["render", "empty", "--stride", "0"], vec!["--stride"]),
        (
            vec!["render", "empty", "--scale", "0"],
            vec!["--scale = 0", "run, frame or a finite force > 0 [N]"],
        ),
    ] {
        let o = regolith(&args, &d);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{e}");
        for n in needles {
            assert!(e.contains(n), "{args:?}: `{n}` not in {e}");
        }
    }
    // A run without frames.
    let o = regolith(
        &[
            "run",
            "custom",
            "--out",
            "noframes",
            "--quiet",
            "--set",
            "output.frames=0",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = regolith(&["render", "noframes"], &d);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("noframes") && e.contains("no frames"), "{e}");
    // A truncated frame names its file.
    small_run(&d, "custom", &[]);
    let f = d.join("run/frames/000001.vtp");
    let bytes = fs::read(&f).unwrap();
    fs::write(&f, &bytes[..bytes.len() / 2]).unwrap();
    let o = regolith(&["render", "run"], &d);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("000001.vtp"), "{e}");
    assert_eq!(new_entries(&d.join("run")), Vec::<String>::new());
    let _ = fs::remove_dir_all(&d);
}

/// Entries of a run directory that `regolith run` does not write (render output, staging).
fn new_entries(run: &Path) -> Vec<String> {
    let written = [
        "frames",
        "frames.pvd",
        "frame_times.csv",
        "scenario.toml",
        "summary.json",
        "timeseries.csv",
    ];
    let mut v: Vec<String> = fs::read_dir(run)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !written.contains(&n.as_str()))
        .collect();
    v.sort();
    v
}

#[test]
fn render_refuses_a_corrupt_time_series_and_leaves_nothing() {
    let d = scratch("corrupt_series");
    small_run(&d, "bed", &[]);
    let run = d.join("run");
    let good = fs::read_to_string(run.join("timeseries.csv")).unwrap();
    let header = good.lines().next().unwrap().to_string();
    let row = good.lines().nth(1).unwrap().to_string();
    let short_row = row.rsplit_once(',').unwrap().0.to_string();
    let word_row = format!("abc{}", &row[row.find(',').unwrap()..]);
    for (text, expected) in [
        (
            "garbage,,,\n".to_string(),
            "timeseries.csv line 1: column 2 has an empty name".to_string(),
        ),
        (
            "t,kinetic_energy\n0,1\n".into(),
            "timeseries.csv line 1: the header lacks rotational_energy, contacts, \
             max_contact_force (expected the columns of scenario = \"bed\": t, \
             kinetic_energy, rotational_energy, contacts, max_contact_force)"
                .into(),
        ),
        (
            format!("{header}\n{row}\n{short_row}\n"),
            "timeseries.csv line 3: 4 fields, expected 5 as in the header".into(),
        ),
        (
            format!("{header}\n{word_row}\n"),
            "timeseries.csv line 2, column 1: t = `abc`: expected a number".into(),
        ),
    ] {
        fs::write(run.join("timeseries.csv"), &text).unwrap();
        let o = regolith(&["render", "run"], &d);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{text}: {e}");
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains(&expected), "{text}: {e}");
        assert_eq!(new_entries(&run), Vec::<String>::new(), "{text}");
    }
    let _ = fs::remove_dir_all(&d);
}

/// A Python that has VTK: `REGOLITH_VTK_PYTHON`, else `~/.cache/regolith/venv` with vtk and
/// numpy (made once, [`common::cached_python`]).
fn vtk_python() -> PathBuf {
    common::cached_python(
        "REGOLITH_VTK_PYTHON",
        "venv",
        "vtkmodules.vtkIOXML, numpy",
        &["vtk", "numpy"],
    )
}

const VTK_CHECK: &str = r#"
import json, sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLGenericDataObjectReader
from vtkmodules.util.numpy_support import vtk_to_numpy
r = vtkXMLPolyDataReader()
r.SetFileName(sys.argv[1])
r.Update()
if r.GetErrorCode() != 0:
    sys.exit("VTK error code %d" % r.GetErrorCode())
pd = r.GetOutput()
pts = vtk_to_numpy(pd.GetPoints().GetData())
mag = vtk_to_numpy(pd.GetPointData().GetArray("contact_force_magnitude"))
cls = vtk_to_numpy(pd.GetPointData().GetArray("element_class"))
normal = pd.GetCellData().GetArray("normal_force")
print(json.dumps({
    "points": pd.GetNumberOfPoints(),
    "lines": pd.GetNumberOfLines(),
    "grains": int((cls == 0).sum()),
    "x0": float(pts[0][0]), "y0": float(pts[0][1]),
    "mag": [float(v) for v in mag[:5]],
    "normal_max": float(normal.GetRange()[1]) if normal is not None else -1.0,
    "time": float(pd.GetFieldData().GetArray("TIME").GetValue(0)),
    "arrays": [pd.GetPointData().GetArrayName(k) for k in range(pd.GetPointData().GetNumberOfArrays())],
}))
"#;

#[test]
fn a_real_vtk_reader_opens_the_frames() {
    let python = vtk_python();
    let d = scratch("vtk");
    small_run(&d, "bed", &[]);
    let run = d.join("run");
    let o = Command::new(&python)
        .arg("-c")
        .arg(VTK_CHECK)
        .arg(run.join("frames/000002.vtp"))
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "{} could not read the frame with VTK: {}",
        python.display(),
        stderr(&o)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The CSV frame of the same step: id 0's position and contact-force magnitudes.
    let csv = fs::read_to_string(run.join("frames/000002.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(v["grains"].as_u64().unwrap() as usize, rows.len());
    assert!(
        v["points"].as_u64().unwrap() as usize > rows.len(),
        "wall circles are points"
    );
    assert!(v["lines"].as_u64().unwrap() > rows.len() as u64, "{v}");
    assert_eq!(v["x0"].as_f64().unwrap(), rows[0][1]);
    assert_eq!(v["y0"].as_f64().unwrap(), rows[0][2]);
    for (k, m) in v["mag"].as_array().unwrap().iter().enumerate() {
        let want = rows[k][9];
        assert!(
            (m.as_f64().unwrap() - want).abs() <= 1e-6 * want.max(1e-3),
            "{k}"
        );
    }
    assert!(v["normal_max"].as_f64().unwrap() > 0.0);
    assert!((v["time"].as_f64().unwrap() - 0.2).abs() < 1e-9, "{v}");
    let arrays: Vec<&str> = v["arrays"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|a| a.as_str())
        .collect();
    for a in [
        "radius",
        "velocity",
        "spin",
        "total_force",
        "contact_force",
        "stress",
    ] {
        assert!(arrays.contains(&a), "{a} missing: {arrays:?}");
    }
    let _ = fs::remove_dir_all(&d);
}

#[test]
fn pendulum_time_series_get_their_figure() {
    // The documented pendulum columns in a run directory (the frames of a custom run,
    // relabelled a pendulum run).
    let d = scratch("pendulum");
    small_run(&d, "custom", &[]);
    let run = d.join("run");
    let mut ts = String::from(
        "t,angle,omega,torque,reaction_fx,reaction_fy,power,contacts,max_contact_force,\
         high_force_grains\n",
    );
    for k in 0..200 {
        let t = k as f64 * 0.005;
        let hit = (-(t - 0.3).powi(2) / 0.002).exp();
        ts.push_str(&format!(
            "{t},{},{},{},{},{},{},{},{},{}\n",
            10.0 * t,
            10.0,
            0.2 + 3.0 * hit,
            5.0 * hit,
            -2.0 * hit,
            2.0 + 30.0 * hit,
            (40.0 * hit).round(),
            1.5 * hit,
            (25.0 * hit).round()
        ));
    }
    fs::write(run.join("timeseries.csv"), ts).unwrap();
    let _ = fs::remove_file(run.join("timeseries_filtered.csv"));
    // render checks the columns against the kind in scenario.toml.
    let sp = run.join("scenario.toml");
    let st = fs::read_to_string(&sp).unwrap();
    fs::write(
        &sp,
        st.replace("scenario = \"custom\"", "scenario = \"pendulum\""),
    )
    .unwrap();
    let o = regolith(&["render", "run", "--stride", "5"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (w, h) = png_size(&run.join("plots/pendulum_timeseries.png"));
    assert!(w >= 1200 && h >= 900, "{w} x {h}");
    for col in ["torque", "high_force_grains", "max_contact_force", "power"] {
        assert!(run.join(format!("plots/{col}.png")).exists(), "{col}");
    }
    assert!(!run.join("plots/wheel_timeseries.png").exists());
    // Every frame is in chains.csv, only every fifth drawn.
    let chains = fs::read_to_string(run.join("chains.csv")).unwrap();
    let frames = fs::read_dir(run.join("frames"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "vtp"))
        })
        .count();
    assert_eq!(chains.lines().count(), 1 + frames);
    assert!(run.join("forces/bed_000005.png").exists());
    assert!(!run.join("forces/bed_000001.png").exists());
    let _ = fs::remove_dir_all(&d);
}

/// The rows of a CSV file of numbers, after checking its header.
fn csv_rows(p: &Path, header: &str) -> Vec<Vec<f64>> {
    let text = fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header), "{}", p.display());
    lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn projectile_frames_and_chains_carry_the_drive_time() {
    // Settle 5 ms, then 2 ms of flight, a frame every 1 ms: frames on both sides of the
    // release, which starts the drive (and the time series) at t = 0.005 s.
    let d = scratch("projectile");
    let sets = [
        "--set",
        "duration=0.002",
        "--set",
        "output.frames=0.001",
        "--set",
        "output.render=true",
    ];
    let mut args = vec![
        "run",
        "projectile",
        "--out",
        "run",
        "--quiet",
        "--threads",
        "2",
    ];
    args.extend_from_slice(&sets);
    let o = regolith(&args, &d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run = d.join("run");
    let start = 0.005;
    let chains = csv_rows(
        &run.join("chains.csv"),
        "frame,t,grains,chains,mean_length,max_length,fraction_in_chains,t_drive",
    );
    let times = csv_rows(&run.join("frame_times.csv"), "frame,t,t_drive");
    assert!(chains.len() >= 7, "{chains:?}");
    assert_eq!(times.len(), chains.len());
    for (c, t) in chains.iter().zip(&times) {
        assert!((c[7] - (c[1] - start)).abs() < 1e-12, "chains.csv: {c:?}");
        assert!(
            (t[2] - (t[1] - start)).abs() < 1e-12,
            "frame_times.csv: {t:?}"
        );
        assert_eq!((c[0], c[1]), (t[0], t[1]));
    }
    assert!(chains[0][7] < 0.0 && chains[chains.len() - 1][7] > 0.0);
    // The frames' DRIVE_TIME is the time series' t of the same step, bit for bit; NaN before
    // the release.
    let ts = csv_rows(
        &run.join("timeseries.csv"),
        "t,x,y,vx,vy,speed,penetration,contact_force,grain_kinetic_energy",
    );
    let mut matched = 0;
    for (k, t) in times.iter().enumerate() {
        let f = regolith_viz::frame::read_frame(&run.join(format!("frames/{k:06}.vtp"))).unwrap();
        assert_eq!(f.time, t[1]);
        let dt = f.drive_time.expect("DRIVE_TIME");
        if f.time < start - 1e-9 {
            assert!(dt.is_nan(), "frame {k}: {dt}");
        } else if dt.is_finite() {
            assert!(
                ts.iter().any(|r| r[0] == dt),
                "frame {k}: {dt} not a t of the series"
            );
            matched += 1;
        }
    }
    assert!(matched >= 2, "{times:?}");
    // The zoom on the ball is drawn (with the grains under it: see the regolith-viz tests).
    assert!(run.join("forces/zoom_000006.png").exists());
    let _ = fs::remove_dir_all(&d);
}
