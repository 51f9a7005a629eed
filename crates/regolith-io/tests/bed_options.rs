//! `integrator` and `material.model` of the pendulum, projectile and column kinds: the
//! defaults are today's (symplectic Euler, the linear law), other values reach the world and
//! change the run, and the physics stays sound. Keywords are parsed into enums at the
//! scenario boundary: every keyword has its value, and an unknown one is refused, never
//! mapped to a default.

use regolith_engine::Model;
use regolith_io::scenario::MODEL_NAMES;
use regolith_io::scenario::{Appendage, Scenario};
use regolith_io::scenario::{WallKind, BODY_CLASS_NAMES, DOF_NAMES, WALL_KIND_NAMES};
use regolith_testbeds::column::{column_world, ColumnParams};
use regolith_testbeds::control::{ControlMode, CONTROL_MODES};
use regolith_testbeds::params::{ContactModel, IntegratorKind, Keyword};
use regolith_testbeds::pendulum::{pendulum_world, run_pendulum, PendulumParams, PendulumSummary};
use regolith_testbeds::projectile::{
    projectile_world, run_projectile, ProjectileParams, ProjectileSummary,
};
use regolith_testbeds::shapes::{Packing, PACKING_NAMES};

/// The world a key-table kind's parameters build.
fn world_of(a: &Appendage) -> regolith_engine::World {
    if let Some(p) = a.params::<PendulumParams>() {
        return pendulum_world(p).unwrap().world;
    }
    if let Some(p) = a.params::<ProjectileParams>() {
        return projectile_world(p).unwrap().world;
    }
    column_world(a.params::<ColumnParams>().expect("a known kind"))
        .unwrap()
        .world
}

fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::builtin(name, &sets).unwrap_or_else(|e| panic!("{name} {sets:?}: {e}"))
}

#[test]
fn the_defaults_are_symplectic_euler_and_the_linear_law() {
    for name in ["pendulum", "projectile", "column"] {
        let s = scenario(name, &[]);
        let text = s.to_toml();
        assert!(
            text.contains("integrator = \"symplectic_euler\""),
            "{name}: {text}"
        );
        assert!(text.contains("model = \"linear\""), "{name}: {text}");
        let world = world_of(s.appendage.as_ref().unwrap());
        assert_eq!(world.integrator.name(), "symplectic_euler", "{name}");
        assert!(matches!(world.material.model, Model::Linear(_)), "{name}");
    }
}

#[test]
fn every_keyword_reaches_the_world() {
    for name in ["pendulum", "projectile", "column"] {
        for i in IntegratorKind::all() {
            for m in ContactModel::all() {
                let s = scenario(
                    name,
                    &[
                        &format!("integrator=\"{}\"", i.name()),
                        &format!("material.model=\"{}\"", m.name()),
                    ],
                );
                let world = world_of(s.appendage.as_ref().unwrap());
                assert_eq!(world.integrator.name(), i.name(), "{name}");
                assert_eq!(world.material.model.name(), m.name(), "{name}");
            }
        }
    }
}

#[test]
fn bad_keywords_name_the_key_the_value_and_the_allowed_list() {
    for name in ["pendulum", "projectile", "column"] {
        let sets = |s: &str| vec![s.to_string()];
        let e = Scenario::builtin(name, &sets("integrator=\"leapfrog\""))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "integrator = \"leapfrog\" is not known; valid: symplectic_euler, \
             velocity_verlet, forward_euler, gear",
            "{name}"
        );
        let e = Scenario::builtin(name, &sets("material.model=\"hertz\""))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e, "material.model = \"hertz\" is not known; valid: linear, hertz_mindlin",
            "{name}"
        );
        let e = Scenario::builtin(name, &sets("material.poisson=0.7"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("material.poisson = 0.7: "), "{name}: {e}");
        let e = Scenario::builtin(name, &sets("material.young=0"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("material.young = 0: "), "{name}: {e}");
    }
}

/// A short pendulum: the experiment's 520 disks of 7 mm, the bar starting just above the
/// surface at 20 rad/s, so that it is in the bed after a few milliseconds.
fn pendulum(sets: &[&str]) -> PendulumSummary {
    let mut all = vec![
        "bed.radius=0.007",
        "settle_time=0.01",
        "duration=0.02",
        "pendulum.omega=20.0",
        "pendulum.start_angle=-0.7",
    ];
    all.extend(sets);
    let s = scenario("pendulum", &all);
    let p: &PendulumParams = s.appendage.as_ref().and_then(|a| a.params()).expect("kind");
    run_pendulum(pendulum_world(p).unwrap(), |_| {})
        .unwrap()
        .summary
}

#[test]
fn pendulum_integrators_and_laws_change_the_run_but_not_its_physics() {
    let base = pendulum(&[]);
    let verlet = pendulum(&["integrator=\"velocity_verlet\""]);
    // Gear's predictor-corrector needs a step well below the critical one with damped
    // contacts (the engine warns above 0.02 of it); the others keep theirs.
    let gear = pendulum(&["integrator=\"gear\"", "dt=2e-6"]);
    let hertz = pendulum(&["material.model=\"hertz_mindlin\""]);
    // The bar reaches the bed at the same time whatever the integrator: its rotation is
    // prescribed and the bed is at rest.
    for (what, s) in [("verlet", &verlet), ("gear", &gear), ("hertz", &hertz)] {
        assert!(s.impact_time.is_finite(), "{what}: {s:?}");
        assert!(
            (s.impact_time - base.impact_time).abs() < 1.5e-3,
            "{what}: impact at {} s, symplectic Euler at {} s",
            s.impact_time,
            base.impact_time
        );
        assert!(s.peak_torque > 0.0 && s.mean_torque > 0.0, "{what}: {s:?}");
    }
    // Another integrator of the same contacts: not the same bits, the same resistance.
    for (what, s) in [("verlet", &verlet), ("gear", &gear)] {
        assert_ne!(s.peak_torque, base.peak_torque, "{what}");
        let r = s.mean_torque / base.mean_torque;
        assert!(
            (0.7..1.4).contains(&r),
            "{what}: mean torque {} vs {}",
            s.mean_torque,
            base.mean_torque
        );
    }
    // Another law: another resistance (softer rubber contacts), of the same order.
    assert_ne!(hertz.mean_torque, base.mean_torque);
    let r = hertz.mean_torque / base.mean_torque;
    assert!(
        (0.2..5.0).contains(&r),
        "hertz: mean torque {} vs {}",
        hertz.mean_torque,
        base.mean_torque
    );
}

fn projectile(sets: &[&str]) -> ProjectileSummary {
    let mut all = vec!["settle_time=0.001", "duration=0.002"];
    all.extend(sets);
    let s = scenario("projectile", &all);
    let p: &ProjectileParams = s.appendage.as_ref().and_then(|a| a.params()).expect("kind");
    run_projectile(projectile_world(p).unwrap(), |_| {})
        .unwrap()
        .summary
}

/// Quasi-static estimate of the deepest penetration of the default projectile: the ball
/// lands on top of a grain of the square lattice (it is released above the middle column),
/// so its kinetic energy goes into the chain of contacts under it: ball-grain, six
/// grain-grain, grain-floor, all carrying one force F. `overlap(F, reff)` is a contact's
/// overlap at force F; the energy it stores is the integral of F over it. Ignores damping
/// and the grains' inertia.
fn chain_depth(overlap: impl Fn(f64, f64) -> f64) -> f64 {
    let d = ProjectileParamsView::default();
    let reffs: Vec<f64> = std::iter::once(d.rb * d.rg / (d.rb + d.rg))
        .chain(std::iter::repeat_n(0.5 * d.rg, 6))
        .chain(std::iter::once(d.rg))
        .collect();
    let stored = |f: f64| -> f64 {
        // Energy of a contact by the trapezoid rule on its force-overlap curve.
        let n = 400;
        reffs
            .iter()
            .map(|&r| {
                (1..=n)
                    .map(|k| {
                        let (f0, f1) = ((k - 1) as f64 * f / n as f64, k as f64 * f / n as f64);
                        0.5 * (f0 + f1) * (overlap(f1, r) - overlap(f0, r))
                    })
                    .sum::<f64>()
            })
            .sum()
    };
    let energy = 0.5 * d.mass * d.speed * d.speed;
    let (mut lo, mut hi) = (0.0, 1e6);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if stored(mid) < energy {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    reffs.iter().map(|&r| overlap(lo, r)).sum()
}

/// The default projectile's figures the estimate needs.
struct ProjectileParamsView {
    rb: f64,
    rg: f64,
    mass: f64,
    speed: f64,
    kn: f64,
    e_eff: f64,
}

impl Default for ProjectileParamsView {
    fn default() -> Self {
        let p = regolith_testbeds::projectile::ProjectileParams::default();
        let m = &p.material;
        let nu = m.law_value("poisson");
        ProjectileParamsView {
            rb: p.projectile_radius,
            rg: p.grain_radius,
            mass: p.projectile_mass(),
            speed: p.speed,
            kn: m.law_value("kn"),
            e_eff: m.law_value("young") / (2.0 * (1.0 - nu * nu)),
        }
    }
}

#[test]
fn a_hertz_mindlin_projectile_penetrates_a_plausible_depth() {
    let linear = projectile(&[]);
    let hertz = projectile(&["material.model=\"hertz_mindlin\""]);
    let v = ProjectileParamsView::default();
    // Linear: d = F / K_n; Hertz: F = 4/3 E* sqrt(reff) d^(3/2).
    let linear_estimate = chain_depth(|f, _| f / v.kn);
    let hertz_estimate = chain_depth(|f, r| (0.75 * f / (v.e_eff * r.sqrt())).powf(2.0 / 3.0));
    for (what, s, estimate) in [
        ("linear", &linear, linear_estimate),
        ("hertz", &hertz, hertz_estimate),
    ] {
        assert!(
            (0.7..1.3).contains(&(s.max_penetration / estimate)),
            "{what}: deepest penetration {} m, quasi-static estimate {estimate} m",
            s.max_penetration
        );
        assert!((s.impact_speed - v.speed).abs() < 0.05, "{what}: {s:?}");
        // The bed takes energy: the ball leaves slower than it came in.
        assert!(
            s.final_speed < s.impact_speed,
            "{what}: impact {} m/s, final {} m/s",
            s.impact_speed,
            s.final_speed
        );
    }
    // The nylon's Hertz contacts are softer than the linear K_n at these forces: deeper.
    assert!(
        hertz.max_penetration > 1.5 * linear.max_penetration,
        "hertz {} m, linear {} m",
        hertz.max_penetration,
        linear.max_penetration
    );
}

fn keywords_round_trip<K: Keyword + PartialEq + std::fmt::Debug>(names: &[&str]) {
    assert_eq!(K::NAMES, names);
    assert_eq!(K::all().len(), names.len());
    for (k, &n) in K::all().into_iter().zip(names) {
        assert_eq!(k.name(), n);
        assert_eq!(K::from_name(n), Some(k), "{n}");
    }
    for bad in ["", "cruise", "Linear", "gear "] {
        assert_eq!(K::from_name(bad), None, "{bad:?}");
    }
}

#[test]
fn every_keyword_has_one_value_and_unknown_text_has_none() {
    keywords_round_trip::<IntegratorKind>(regolith_engine::integrate::INTEGRATOR_NAMES);
    keywords_round_trip::<ContactModel>(MODEL_NAMES);
    keywords_round_trip::<ControlMode>(&CONTROL_MODES);
    keywords_round_trip::<WallKind>(&WALL_KIND_NAMES);
    for n in PACKING_NAMES {
        assert_eq!(Packing::from_name(n).map(|p| p.name()), Some(n));
    }
    assert_eq!(Packing::from_name("loose"), None);
    for n in DOF_NAMES {
        assert!(regolith_io::scenario::dof_of(n).is_some(), "{n}");
    }
    assert!(regolith_io::scenario::dof_of("prescribed").is_none());
    for n in BODY_CLASS_NAMES {
        assert!(regolith_io::scenario::body_class_of(n).is_some(), "{n}");
    }
    assert!(regolith_io::scenario::body_class_of("grain").is_none());
}

#[test]
fn the_wheel_takes_its_control_mode_as_a_value_and_refuses_unknown_ones() {
    for m in ControlMode::ALL {
        let s = scenario("wheel", &[&format!("control.mode=\"{}\"", m.name())]);
        assert_eq!(s.wheel_params().control.mode, m);
    }
    assert_eq!(
        scenario("wheel", &[]).wheel_params().control.mode,
        ControlMode::AngularVelocity
    );
    let e = Scenario::builtin("wheel", &["control.mode=\"cruise\"".to_string()])
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "control.mode = \"cruise\": allowed one of angular_velocity, slip, torque"
    );
    let e = Scenario::builtin("wheel", &["bed.packing=\"loose\"".to_string()])
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "bed.packing = \"loose\" is not known; valid: hcp, square, random"
    );
}
