//! The lugged-wheel test bed (issue 3): control modes on a rigid floor of wall circles, a
//! wheel at rest on a small bed, lug geometry, the summary of a short run.

use regolith_engine::bodies::{Body, BodyCircle};
use regolith_engine::{Integrator, World, WorldConfig};
use regolith_testbeds::control::{AngularVelocity, Control, Shared};
use regolith_testbeds::observe::wheel::{slip, WheelProbe, WheelRow};
use regolith_testbeds::params::table_3_2_material;
use regolith_testbeds::shapes::{circle_wall_body, lugged_wheel, rect_coverage, LUG_TOLERANCE};
use regolith_testbeds::wheel::{run_wheel, WheelError, WheelParams, WheelSim};

const W: f64 = 19.6;
const R: f64 = 0.1;

/// A smooth wheel resting on a floor of fixed circles from x = -1.5 to 0.5 m, driven by
/// angular-velocity control at 2 rad/s against `traction_load`; returns the rows sampled
/// every 0.01 s for `seconds`.
fn smooth_wheel_on_floor(traction_load: f64, seconds: f64) -> Vec<WheelRow> {
    let r = 0.002;
    let mut mat = table_3_2_material();
    mat.friction.wall = 0.5;
    mat.friction.body = 0.5;
    let mut w = World::new(WorldConfig {
        dt: 1e-4,
        gravity: [0.0, -9.81],
        material: mat,
        integrator: Integrator::SymplecticEuler,
        skin: Some(0.001),
    });
    w.add_body(circle_wall_body("floor", [-1.5, 0.0], [0.5, 0.0], r, 1.0));
    let circles = lugged_wheel(R, 0, 0.01, 0.005, r);
    // Resting with about W / K_n of overlap on the floor circles.
    let mut wheel = Body::new("wheel", [0.0, r + R - 1.0e-3], 0.5, 2.5e-3, circles);
    wheel.gravity = false;
    let id = w.add_body(wheel);
    let control = Shared::new(Control::AngularVelocity(AngularVelocity::new(
        id,
        2.0,
        regolith_testbeds::control::DEFAULT_GAIN,
        traction_load,
        W,
    )));
    w.add_drive(Box::new(control.clone()));
    let probe = WheelProbe {
        radius: R,
        surface: r,
        high_force: 0.1,
        start: [0.0, r + R],
        reach: R,
        rim_circle: r,
    };
    let mut rows = Vec::new();
    let steps = (seconds / 1e-4).round() as u64;
    for k in 1..=steps {
        w.step().unwrap();
        if k % 100 == 0 {
            let tau = control.lock().torque_input();
            rows.push(probe.sample(&w, &w.bodies[id.0], k as f64 * 1e-4, tau));
        }
    }
    rows
}

fn late_mean(rows: &[WheelRow], after: f64, f: fn(&WheelRow) -> f64) -> f64 {
    let v: Vec<f64> = rows.iter().filter(|r| r.t > after).map(f).collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn smooth_wheel_rolls_without_slip_on_a_rigid_floor() {
    let rows = smooth_wheel_on_floor(0.0, 0.4);
    let s = late_mean(&rows, 0.2, |r| r.slip);
    let vx = late_mean(&rows, 0.2, |r| r.vx);
    let omega = late_mean(&rows, 0.2, |r| r.omega);
    // The rolling radius is R less about half the contact overlap: slip ~ 0.01.
    assert!(s.abs() < 0.03, "slip {s}");
    assert!((omega - 2.0).abs() < 0.04, "omega {omega}");
    assert!(vx > 0.19, "vx {vx}");
    // No traction load: no net horizontal force in steady rolling.
    let fx = late_mean(&rows, 0.2, |r| r.drawbar_pull);
    assert!(fx.abs() < 0.5, "drawbar pull {fx}");
}

#[test]
fn smooth_wheel_spins_in_place_under_a_load_above_friction() {
    // mu_w W = 9.8 N < T_l: traction cannot balance the load, the wheel spins.
    let rows = smooth_wheel_on_floor(1.2 * 0.5 * W, 0.3);
    let s = late_mean(&rows, 0.1, |r| r.slip);
    assert!(s > 0.95, "slip {s}");
    let last = rows.last().unwrap();
    assert!((last.omega - 2.0).abs() < 0.04, "omega {}", last.omega);
    // It spins without advancing (pushed back by T_l, it slides backward while it turns).
    let vx = late_mean(&rows, 0.1, |r| r.vx);
    assert!(vx <= 0.0, "vx {vx}");
    // The horizontal resistance is at least mu W, somewhat more: the bumps of two circle
    // surfaces tilt the contact normals.
    let db = late_mean(&rows, 0.1, |r| r.drawbar_pull);
    assert!(
        db > 0.9 * 0.5 * W && db < 1.5 * 0.5 * W,
        "drawbar pull {db}"
    );
}

fn small_bed() -> WheelParams {
    let mut p = WheelParams::default();
    p.bed.length = 0.4;
    p.bed.depth = 0.03;
    p.settle_time = 1.5;
    p.duration = 0.3;
    p
}

#[test]
fn wheel_at_rest_on_the_bed_carries_its_load() {
    let mut sim = WheelSim::new(small_bed()).unwrap();
    let rep = sim.settle(|_| {}).unwrap();
    assert!(rep.rested, "{rep:?}");
    assert!(
        (rep.wheel_force_y - W).abs() < 0.01 * W,
        "vertical contact force {} vs W = {W}",
        rep.wheel_force_y
    );
    // The lugs have pressed into the surface, the rim not far below it.
    let sinkage = rep.surface - (sim.wheel().pos[1] - R);
    assert!(sinkage > -0.0125 && sinkage < 0.01, "sinkage {sinkage}");
}

#[test]
fn lugs_of_the_built_wheel_cover_their_rectangles() {
    for &(lh, lw) in &[
        (0.010, 0.005),
        (0.005, 0.0085),
        (0.015, 0.0132),
        (0.010, 0.001),
    ] {
        let rim = lugged_wheel(R, 0, lh, lw, 0.002).len();
        let all = lugged_wheel(R, 18, lh, lw, 0.002);
        let per = (all.len() - rim) / 18;
        for k in 0..18 {
            let a = 2.0 * std::f64::consts::PI * k as f64 / 18.0;
            let (u, v) = ([a.cos(), a.sin()], [-a.sin(), a.cos()]);
            // Back to the lug frame: radial from the rectangle's centre, tangential.
            let lug: Vec<BodyCircle> = all[rim + k * per..rim + (k + 1) * per]
                .iter()
                .map(|c| BodyCircle {
                    local: [
                        c.local[0] * u[0] + c.local[1] * u[1] - (R + 0.5 * lh),
                        c.local[0] * v[0] + c.local[1] * v[1],
                    ],
                    radius: c.radius,
                })
                .collect();
            let (gap, over) = rect_coverage(&lug, lh, lw);
            assert!(
                gap <= LUG_TOLERANCE + 1e-12,
                "{lh} x {lw} lug {k}: gap {gap}"
            );
            assert!(
                over <= LUG_TOLERANCE + 1e-12,
                "{lh} x {lw} lug {k}: over {over}"
            );
        }
    }
}

#[test]
fn summary_is_the_mean_of_the_series_and_slip_control_holds_its_slip() {
    let mut p = small_bed();
    p.control.mode = regolith_testbeds::control::ControlMode::Slip;
    p.control.slip = 0.3;
    p.duration = 0.2;
    let mut seen = 0usize;
    let run = run_wheel(&p, |_, _| seen += 1).unwrap();
    assert_eq!(seen, run.rows.len());
    assert_eq!(run.rows.len(), 20);
    for r in &run.rows {
        assert!((r.slip - 0.3).abs() < 1e-9, "slip {}", r.slip);
        assert!((r.slip - slip(r.vx, R, r.omega)).abs() < 1e-12);
        assert!((r.torque_input + r.torque_reaction).abs() < 1e-9);
        assert!((r.power - r.torque_reaction * r.omega).abs() < 1e-12);
    }
    let s = &run.summary;
    let n = run.rows.len() as f64;
    let mean = |f: fn(&WheelRow) -> f64| run.rows.iter().map(f).sum::<f64>() / n;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
    assert!(close(s.mean_slip, mean(|r| r.slip)));
    assert!(close(s.mean_sinkage, mean(|r| r.sinkage)));
    assert!(close(s.mean_gross_traction, mean(|r| r.gross_traction)));
    assert!(close(s.mean_drawbar_pull, mean(|r| r.drawbar_pull)));
    assert!(close(s.mean_torque, mean(|r| r.torque_input)));
    assert!(close(s.mean_power, mean(|r| r.power)));
    let work: f64 = run.rows.iter().map(|r| r.drawbar_pull * r.vx).sum();
    let power: f64 = run.rows.iter().map(|r| r.power).sum();
    assert!(close(s.tractive_efficiency, work.abs() / power.abs()));
    // V_x = R omega (1 - s) for 0.2 s.
    assert!(
        (s.distance - 0.1 * 2.0 * 0.7 * 0.2).abs() < 1e-9,
        "{}",
        s.distance
    );
    assert!(s.mean_gross_traction > 0.0 && s.mean_sinkage > 0.0);
}

#[test]
fn bad_input_is_refused_before_running() {
    let mut p = small_bed();
    p.wheel.lug_length = 0.0;
    match run_wheel(&p, |_, _| {}) {
        Err(WheelError::Param(e)) => assert_eq!(e.key, "wheel.lug_length"),
        other => panic!("{other:?}"),
    }
    let mut p = small_bed();
    p.bed.length = 0.2;
    match run_wheel(&p, |_, _| {}) {
        Err(WheelError::Param(e)) => assert_eq!(e.key, "wheel.radius", "{e}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_drive_stops_before_the_wheel_runs_into_the_far_wall() {
    let mut p = small_bed();
    p.control.traction_load = 0.0;
    p.duration = 3.0;
    let run = run_wheel(&p, |_, _| {}).unwrap();
    let planned = (p.duration / p.output_interval).round() as usize;
    assert!(
        run.rows.len() < planned,
        "{} rows: never stopped",
        run.rows.len()
    );
    let last = run.rows.last().unwrap();
    let margin = 10.0 * p.bed.radius;
    // The last row is at most one output interval (a few mm of travel) before the stop.
    let tip = last.x + p.wheel.reach();
    assert!(tip + margin >= p.bed.length - 0.005, "x = {}", last.x);
    assert!(tip < p.bed.length, "lugs in the wall: x = {}", last.x);
    // Stopped while still rolling, not stalled against the wall.
    assert!(
        run.summary.mean_slip < 0.5,
        "slip {}",
        run.summary.mean_slip
    );
}
