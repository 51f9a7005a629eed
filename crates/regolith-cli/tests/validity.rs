//! What the validity-gaps work settled (README "Granular impact" and "Sinkage measures"), kept
//! from drifting:
//! - on a small poured bed of the `impact` built-in, the drag force on the intruder one to
//!   three disk diameters deep grows with its speed as v^alpha with alpha near Poncelet's 2
//!   (measured on the full built-in: 1.66 free, R^2 = 0.988 for f0 + h v^2);
//! - on a small wheel bed, each sinkage measure moves the way the studies found: all three
//!   depths grow with the traction load, and the lug-tip depth grows with the lug length.

mod common;

use common::{regolith, scratch_in, stderr};
use serde_json::Value;
use std::fs;

/// Runs built-in `name` with `sets` and returns its summary.
fn summary(name: &str, tag: &str, sets: &[String]) -> Value {
    let d = scratch_in("validity", tag);
    let mut args = vec!["run", name, "-q", "--threads", "2", "--out", "run"];
    for s in sets {
        args.extend(["--set", s.as_str()]);
    }
    let o = regolith(&args, &d);
    assert!(o.status.success(), "{tag}: {}", stderr(&o));
    let v = serde_json::from_str(&fs::read_to_string(d.join("run/summary.json")).unwrap());
    let _ = fs::remove_dir_all(&d);
    v.unwrap()
}

fn num(v: &Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or(f64::NAN)
}

/// F = f0 + c v^alpha by a grid search over alpha with (f0 >= 0, c) by least squares.
fn drag_exponent(points: &[(f64, f64)]) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..=350 {
        let a = 0.5 + 0.01 * k as f64;
        let n = points.len() as f64;
        let (sx, sy) = points
            .iter()
            .fold((0.0, 0.0), |(sx, sy), &(v, f)| (sx + v.powf(a), sy + f));
        let (sxx, sxy) = points.iter().fold((0.0, 0.0), |(sxx, sxy), &(v, f)| {
            (sxx + v.powf(2.0 * a), sxy + v.powf(a) * f)
        });
        let mut c = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        let mut f0 = (sy - c * sx) / n;
        if f0 < 0.0 {
            f0 = 0.0;
            c = sxy / sxx;
        }
        let res: f64 = points
            .iter()
            .map(|&(v, f)| (f0 + c * v.powf(a) - f).powi(2))
            .sum();
        if res < best.0 {
            best = (res, a);
        }
    }
    best.1
}

#[test]
fn impact_drag_grows_about_as_the_speed_squared() {
    let mut points = Vec::new();
    for speed in [1.5, 3.0, 5.0, 8.0] {
        let sets: Vec<String> = [
            "bed.columns=40",
            "bed.rows=40",
            "settle_time=0.6",
            "duration=0.03",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([format!("projectile.speed={speed}")])
        .collect();
        let s = summary("impact", &format!("impact-{speed}"), &sets);
        let (v, f) = (num(&s, "drag_speed"), num(&s, "drag_force"));
        assert!(
            v.is_finite() && f > 0.0,
            "{speed} m/s: drag window not reached: {s}"
        );
        points.push((v, f));
    }
    let alpha = drag_exponent(&points);
    println!("drag exponent {alpha:.2} from {points:?}");
    assert!((1.3..=2.5).contains(&alpha), "alpha = {alpha}: {points:?}");
}

/// The small wheel bed: 0.5 m x 0.06 m (~1,900 grains), 0.3 s of settling, 1 s of drive.
fn wheel(tag: &str, extra: &[String]) -> Value {
    let mut sets: Vec<String> = [
        "bed.length=0.5",
        "bed.depth=0.06",
        "settle_time=0.3",
        "duration=1.0",
        "output.frames=0",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    sets.extend_from_slice(extra);
    summary("wheel", tag, &sets)
}

#[test]
fn sinkage_measures_follow_the_studies_trends() {
    let light = wheel("load-2.5", &["control.traction_load=2.5".into()]);
    let heavy = wheel("load-12.25", &["control.traction_load=12.25".into()]);
    for k in ["mean_sinkage", "mean_lug_sinkage", "mean_drive_sinkage"] {
        let (a, b) = (num(&light, k), num(&heavy, k));
        println!("traction load 2.5 -> 12.25 N: {k} {a:.5} -> {b:.5}");
        assert!(b > a, "{k}: {a} at 2.5 N, {b} at 12.25 N");
    }
    let short = wheel("lug-5", &["wheel.lug_length=0.005".into()]);
    let long = wheel("lug-17", &["wheel.lug_length=0.017".into()]);
    let (a, b) = (
        num(&short, "mean_lug_sinkage"),
        num(&long, "mean_lug_sinkage"),
    );
    println!("lug length 5 -> 17 mm: mean_lug_sinkage {a:.5} -> {b:.5}");
    assert!(b > a, "mean_lug_sinkage: {a} at 5 mm, {b} at 17 mm");
}
