//! Observers added to any test bed (`output.observers`): their columns follow the kind's in
//! `timeseries.csv`, one value per row of the kind, and they change nothing else.

mod common;
use common::{regolith, scratch_in, stderr};
use std::fs;

/// The shortened built-ins of the reference test.
const SHORT: [(&str, &[&str]); 4] = [
    ("wheel", &["settle_time=0.05", "duration=0.1"]),
    ("pendulum", &["duration=0.05"]),
    ("bed", &["settle_time=0.1"]),
    ("column", &["duration=0.05"]),
];

fn run(d: &std::path::Path, name: &str, sets: &[&str], out: &str) -> std::process::Output {
    let mut args = vec!["run", name, "-q", "--out", out, "--set", "output.frames=0"];
    for s in sets {
        args.extend(["--set", s]);
    }
    regolith(&args, d)
}

#[test]
fn soil_observer_adds_columns_to_every_kind_and_changes_nothing_else() {
    for (name, short) in SHORT {
        let d = scratch_in("observers", name);
        let plain = run(&d, name, short, "plain");
        assert!(plain.status.success(), "{name}: {}", stderr(&plain));
        let sets = [short, &["output.observers=[\"soil\"]"]].concat();
        let with = run(&d, name, &sets, "with");
        assert!(with.status.success(), "{name}: {}", stderr(&with));
        let a = fs::read_to_string(d.join("plain/timeseries.csv")).unwrap();
        let b = fs::read_to_string(d.join("with/timeseries.csv")).unwrap();
        let (a, b): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
        assert_eq!(a.len(), b.len(), "{name}: same rows");
        assert!(a.len() > 1, "{name}: rows written");
        assert_eq!(
            &b[0][a[0].len()..],
            ",soil.kinetic_energy,soil.rotational_energy,soil.contacts,soil.max_contact_force",
            "{name}: header"
        );
        for (ra, rb) in a.iter().zip(&b) {
            assert!(
                rb.starts_with(ra),
                "{name}: the kind's values are unchanged"
            );
            let added: Vec<f64> = rb[ra.len() + 1..]
                .split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect();
            if ra.starts_with('t') {
                continue;
            }
            assert_eq!(added.len(), 4, "{name}: {rb}");
            assert!(
                added.iter().all(|v| v.is_finite() && *v >= 0.0),
                "{name}: energies, counts and forces are finite and >= 0: {rb}"
            );
        }
        let summary = fs::read_to_string(d.join("with/summary.json")).unwrap();
        assert!(
            summary.contains("\"soil.max_contact_force\""),
            "{name}: {summary}"
        );
        let _ = fs::remove_dir_all(&d);
    }
}

#[test]
fn unknown_or_repeated_observers_are_refused() {
    let d = scratch_in("observers", "bad");
    for name in ["bed", "pendulum"] {
        let o = run(&d, name, &["output.observers=[\"sol\"]"], "x");
        assert_eq!(o.status.code(), Some(2), "{name}");
        let e = stderr(&o);
        assert!(
            e.contains("output.observers[0]") && e.contains("\"sol\"") && e.contains("soil"),
            "{name}: {e}"
        );
        let o = run(&d, name, &["output.observers=[\"soil\", \"soil\"]"], "x");
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(
            stderr(&o).contains("output.observers[1]") && stderr(&o).contains("twice"),
            "{name}: {}",
            stderr(&o)
        );
        assert!(!d.join("x").exists(), "{name}: nothing written");
    }
    let _ = fs::remove_dir_all(&d);
}

/// The energy observer on the built-ins whose budget closes: the work of drives and loads
/// equals the change of kinetic, potential and elastic energy plus what damping and friction
/// dissipated, within 1% (measured: bed 0.13%, pendulum 0.044%, wheel 0.10%, projectile
/// 0.017% at these lengths; the projectile's launch is booked as work).
#[test]
fn energy_budget_closes_within_one_percent_on_bed_pendulum_wheel_and_projectile() {
    let cases: [(&str, &[&str]); 4] = [
        ("bed", &["settle_time=0.1"]),
        ("pendulum", &["duration=0.1"]),
        ("wheel", &["settle_time=0.05", "duration=0.1"]),
        ("projectile", &["duration=0.02"]),
    ];
    for (name, short) in cases {
        let d = scratch_in("observers", &format!("energy-{name}"));
        let sets = [short, &["output.observers=[\"energy\"]"]].concat();
        let o = run(&d, name, &sets, "run");
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let s: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(d.join("run/summary.json")).unwrap()).unwrap();
        let residual = s["energy_residual_relative"].as_f64().unwrap();
        assert!(residual < 0.01, "{name}: residual {residual} of the budget");
        let dissipated = s["energy_dissipated_damping"].as_f64().unwrap();
        assert!(dissipated > 0.0, "{name}: the dashpots dissipate");
        let input =
            s["energy_work_drives"].as_f64().unwrap() + s["energy_work_loads"].as_f64().unwrap();
        if name != "bed" {
            assert!(
                input > 0.0,
                "{name}: the drive or the load does work: {input}"
            );
        }
        let header = fs::read_to_string(d.join("run/timeseries.csv")).unwrap();
        let header = header.lines().next().unwrap();
        assert!(
            header.ends_with(",energy_work_loads,energy_residual,energy_work_motors"),
            "{name}: {header}"
        );
        let _ = fs::remove_dir_all(&d);
    }
}
