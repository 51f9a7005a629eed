//! Joints and multibody trees against analytic results and conservation laws: pendulum
//! periods, a double pendulum's energy, motors, a hanging chain's reactions, prismatic and
//! weld joints, checkpoints, momentum of a floating chassis, and the input checks.

mod common;

use common::world;
use regolith_engine::state::{StateReader, StateWriter};
use regolith_engine::World;
use regolith_engine::{Body, BodyCircle, BodyId, Joint, JointId, JointKind, Motor, MotorMode};
use std::f64::consts::PI;

const G: f64 = 9.81;

/// A body of one small circle at `pos`.
fn link(w: &mut World, name: &str, pos: [f64; 2], mass: f64, inertia: f64) -> BodyId {
    let circle = vec![BodyCircle {
        local: [0.0, 0.0],
        radius: 0.005,
    }];
    w.add_body(Body::new(name, pos, mass, inertia, circle))
}

fn revolute(
    name: &str,
    parent: Option<BodyId>,
    child: BodyId,
    ap: [f64; 2],
    ac: [f64; 2],
) -> Joint {
    Joint::new(name, parent, child, JointKind::Revolute, ap, ac)
}

/// World point of body-frame point `local` of body `b`.
fn point(w: &World, b: BodyId, local: [f64; 2]) -> [f64; 2] {
    let b = &w.bodies[b.0];
    let (s, c) = b.angle.sin_cos();
    [
        b.pos[0] + c * local[0] - s * local[1],
        b.pos[1] + s * local[0] + c * local[1],
    ]
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Kinetic plus gravitational energy of all bodies [J].
fn energy(w: &World) -> f64 {
    w.bodies
        .iter()
        .map(|b| {
            0.5 * b.mass * (b.vel[0].powi(2) + b.vel[1].powi(2)) + 0.5 * b.inertia * b.omega.powi(2)
                - b.mass * (w.gravity[0] * b.pos[0] + w.gravity[1] * b.pos[1])
        })
        .sum()
}

// A rigid pendulum: mass m, inertia i about its centre of mass, hung d below the pivot.
const M: f64 = 1.0;
const I: f64 = 0.01;
const D: f64 = 0.5;

/// The pendulum hanging at rest below the pivot (0, 0), given the swing speed of amplitude
/// `amplitude`; returns the world and its joint.
fn pendulum(dt: f64, amplitude: f64, motor: Option<Motor>) -> (World, JointId) {
    let mut w = world(dt, G);
    let b = link(&mut w, "bob", [0.0, -D], M, I);
    let i_pivot = I + M * D * D;
    w.bodies[b.0].omega = (2.0 * M * G * D * (1.0 - amplitude.cos()) / i_pivot).sqrt();
    let mut j = revolute("pivot", None, b, [0.0, 0.0], [0.0, D]);
    j.motor = motor;
    let id = w.add_joint(j).unwrap();
    (w, id)
}

/// Mean period from the upward zero crossings of the joint angle over `steps` steps.
fn period(w: &mut World, id: JointId, steps: u64) -> f64 {
    let mut crossings = Vec::new();
    let mut prev = w.joint_state(id).position;
    for _ in 0..steps {
        let t0 = w.time;
        w.step().unwrap();
        let q = w.joint_state(id).position;
        if prev < 0.0 && q >= 0.0 {
            crossings.push(t0 + w.dt * (-prev) / (q - prev));
        }
        prev = q;
    }
    assert!(crossings.len() >= 3, "{} crossings", crossings.len());
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

/// Complete elliptic integral of the first kind K(k) by the arithmetic-geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    while (a - b).abs() > 1e-15 * a {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    PI / (2.0 * a)
}

#[test]
fn pendulum_swings_with_the_small_angle_and_the_elliptic_period() {
    let i_pivot = I + M * D * D;
    let t0 = 2.0 * PI * (i_pivot / (M * G * D)).sqrt();
    let (mut w, id) = pendulum(1e-4, 0.02, None);
    let t = period(&mut w, id, 60_000);
    assert!((t / t0 - 1.0).abs() < 1e-3, "small angle: {t} s vs {t0} s");

    let amp = 60f64.to_radians();
    let t60 = 4.0 * (i_pivot / (M * G * D)).sqrt() * elliptic_k((0.5 * amp).sin());
    assert!(t60 / t0 > 1.07, "the large swing is measurably slower");
    let (mut w, id) = pendulum(1e-4, amp, None);
    let t = period(&mut w, id, 60_000);
    assert!((t / t60 - 1.0).abs() < 1e-3, "60 degrees: {t} s vs {t60} s");
}

/// A double pendulum of two rods of length 1 m, released horizontal.
fn double_pendulum(dt: f64) -> (World, [BodyId; 2]) {
    let mut w = world(dt, G);
    let a = link(&mut w, "upper", [0.5, 0.0], 1.0, 1.0 / 12.0);
    let b = link(&mut w, "lower", [1.5, 0.0], 0.5, 0.5 / 12.0);
    w.add_joint(revolute("shoulder", None, a, [0.0, 0.0], [-0.5, 0.0]))
        .unwrap();
    w.add_joint(revolute("elbow", Some(a), b, [0.5, 0.0], [-0.5, 0.0]))
        .unwrap();
    (w, [a, b])
}

#[test]
fn double_pendulum_keeps_its_energy_and_its_joints_together() {
    // dt = 1e-4 s: RK4's energy error over 10 s is far below 1e-6 (1e-5 s is ten times slower
    // for nothing).
    let (mut w, [a, b]) = double_pendulum(1e-4);
    let e0 = energy(&w);
    // Energy scale: the potential released from horizontal to hanging straight down.
    let scale = 1.0 * G * 0.5 + 0.5 * G * 1.5;
    let (mut worst_e, mut worst_gap) = (0.0f64, 0.0f64);
    let mut fastest = 0.0f64;
    for _ in 0..100_000 {
        w.step().unwrap();
        worst_e = worst_e.max((energy(&w) - e0).abs() / scale);
        let gap1 = dist(point(&w, a, [-0.5, 0.0]), [0.0, 0.0]);
        let gap2 = dist(point(&w, a, [0.5, 0.0]), point(&w, b, [-0.5, 0.0]));
        worst_gap = worst_gap.max(gap1).max(gap2);
        fastest = fastest.max(w.bodies[b.0].omega.abs());
    }
    assert!((w.time - 10.0).abs() < 1e-9);
    assert!(fastest > 5.0, "it swings ({fastest} rad/s)");
    // The requirement is 1e-6; RK4 gives about 1e-13 here, and RK2 would not pass 1e-9.
    assert!(worst_e < 1e-9, "energy error {worst_e:e} of {scale} J");
    assert!(worst_gap < 1e-12, "joint gap {worst_gap:e} m");
}

#[test]
fn velocity_motor_holds_its_speed_within_its_effort_and_saturates_above() {
    let target = 3.0;
    let weight = M * G * D;
    let motor = |max_effort| {
        Some(Motor {
            mode: MotorMode::Velocity,
            max_effort,
        })
    };
    // Strong enough: turns over the top at the set speed.
    let (mut w, id) = pendulum(1e-4, 0.0, motor(2.0 * weight));
    w.set_motor_target(id, target);
    let (mut worst, mut most) = (0.0f64, 0.0f64);
    for k in 0..40_000 {
        w.step().unwrap();
        let s = w.joint_state(id);
        assert!(s.effort.abs() <= 2.0 * weight * (1.0 + 1e-12));
        if k > 5_000 {
            worst = worst.max((s.velocity - target).abs());
            most = most.max(s.effort.abs());
        }
    }
    assert!(w.joint_state(id).position > 2.0 * PI, "turned over");
    assert!(worst < 1e-3 * target, "speed error {worst} rad/s");
    assert!(
        (most / weight - 1.0).abs() < 0.05,
        "carried the weight: {most} N m"
    );
    let s = w.joint_state(id);
    assert!((s.power - s.effort * s.velocity).abs() < 1e-12);

    // Too weak: the effort saturates and the speed falls.
    let (mut w, id) = pendulum(1e-4, 0.0, motor(0.5 * weight));
    w.set_motor_target(id, target);
    let (mut slowest, mut most) = (f64::INFINITY, 0.0f64);
    for _ in 0..20_000 {
        w.step().unwrap();
        let s = w.joint_state(id);
        slowest = slowest.min(s.velocity);
        most = most.max(s.effort.abs());
    }
    assert!(
        (most - 0.5 * weight).abs() < 1e-12 * weight,
        "saturated at {most}"
    );
    assert!(slowest < 0.0, "the weight wins: slowest {slowest} rad/s");
    assert!(w.joint_state(id).position < PI, "never went over the top");
}

#[test]
fn position_motor_settles_on_its_target() {
    let mut w = world(1e-4, 0.0);
    let b = link(&mut w, "arm", [0.0, -D], M, I);
    let mut j = revolute("hip", None, b, [0.0, 0.0], [0.0, D]);
    j.motor = Some(Motor {
        mode: MotorMode::Position { kp: 50.0, kd: 5.0 },
        max_effort: 100.0,
    });
    let id = w.add_joint(j).unwrap();
    assert_eq!(w.set_points(), vec!["hip"]);
    w.set_point("hip", 0.5).unwrap();
    assert_eq!(w.set_point_values(), vec![("hip", 0.5)]);
    w.run(30_000).unwrap();
    let s = w.joint_state(id);
    assert!((s.position - 0.5).abs() < 1e-6, "at {}", s.position);
    assert!(s.velocity.abs() < 1e-5);
    assert!(
        (w.bodies[b.0].angle - 0.5).abs() < 1e-6,
        "the body turned with it"
    );
    assert!(w.set_point("knee", 1.0).is_err());
}

#[test]
fn hanging_chain_reactions_carry_the_weight_below_each_joint() {
    let mut w = world(1e-4, G);
    let masses = [1.0, 2.0, 3.0];
    let mut ids = Vec::new();
    let mut parent = None;
    for (k, &m) in masses.iter().enumerate() {
        let b = link(
            &mut w,
            &format!("link{k}"),
            [0.0, -0.2 * k as f64 - 0.1],
            m,
            0.01 * m,
        );
        let ap = if parent.is_some() {
            [0.0, -0.1]
        } else {
            [0.0, 0.0]
        };
        ids.push(
            w.add_joint(revolute(&format!("j{k}"), parent, b, ap, [0.0, 0.1]))
                .unwrap(),
        );
        parent = Some(b);
    }
    w.run(1000).unwrap();
    for (k, id) in ids.iter().enumerate() {
        let below: f64 = masses[k..].iter().sum::<f64>() * G;
        let r = w.joint_state(*id).reaction;
        assert!(r[0].abs() < 1e-9 * below, "joint {k}: {r:?}");
        assert!(
            (r[1] / below - 1.0).abs() < 1e-9,
            "joint {k}: {} vs {below} N",
            r[1]
        );
    }
    assert!(w.bodies[2].vel[1].abs() < 1e-12, "still at rest");
}

#[test]
fn prismatic_joint_accelerates_at_the_gravity_along_its_axis() {
    let mut w = world(1e-4, G);
    let b = link(&mut w, "slider", [1.0, 2.0], 2.0, 0.1);
    let slide = JointKind::Prismatic { axis: [3.0, 4.0] };
    let id = w
        .add_joint(Joint::new("rail", None, b, slide, [1.0, 2.0], [0.0, 0.0]))
        .unwrap();
    // A force across the axis does nothing; one along it adds to gravity.
    w.bodies[b.0].applied_force = [8.0, -6.0];
    w.run(10_000).unwrap();
    let t = w.time;
    let a = -G * 0.8;
    let s = w.joint_state(id);
    assert!(
        (s.position / (0.5 * a * t * t) - 1.0).abs() < 1e-9,
        "{}",
        s.position
    );
    assert!((s.velocity / (a * t) - 1.0).abs() < 1e-9);
    let p = w.bodies[b.0].pos;
    let along = [0.6 * s.position, 0.8 * s.position];
    assert!(
        dist(p, [1.0 + along[0], 2.0 + along[1]]) < 1e-12,
        "on the rail"
    );
    assert_eq!(w.bodies[b.0].angle, 0.0, "it slides without turning");
    // The rail carries gravity and the applied force across it: m g e_perp + F.
    let r = s.reaction;
    let across = 2.0 * G * 0.6; // weight component across the rail, [0.8, -0.6] direction
    assert!((r[0] - (across * -0.8 - 8.0)).abs() < 1e-9, "{r:?}");
}

#[test]
fn weld_moves_two_bodies_as_one_rigid_body() {
    let mut w = world(1e-4, G);
    let (ma, ia, mb, ib) = (2.0, 0.1, 1.0, 0.05);
    let a = link(&mut w, "a", [0.0, 0.0], ma, ia);
    let b = link(&mut w, "b", [0.3, 0.1], mb, ib);
    let weld = Joint::new(
        "glue",
        Some(a),
        b,
        JointKind::Weld,
        [0.15, 0.05],
        [-0.15, -0.05],
    );
    w.add_joint(weld).unwrap();
    let torque = 0.5;
    w.bodies[a.0].applied_torque = torque;
    let total = ma + mb;
    let c = [mb * 0.3 / total, mb * 0.1 / total];
    let i_total = ia
        + ib
        + ma * (c[0].powi(2) + c[1].powi(2))
        + mb * ((0.3 - c[0]).powi(2) + (0.1 - c[1]).powi(2));
    w.run(10_000).unwrap();
    let t = w.time;
    let angle = torque * t * t / (2.0 * i_total);
    assert!(angle > 1.0, "turned {angle} rad");
    for k in [a, b] {
        assert!(
            (w.bodies[k.0].angle / angle - 1.0).abs() < 1e-9,
            "{}",
            w.bodies[k.0].angle
        );
    }
    let com = |w: &World| {
        let (pa, pb) = (w.bodies[a.0].pos, w.bodies[b.0].pos);
        [
            (ma * pa[0] + mb * pb[0]) / total,
            (ma * pa[1] + mb * pb[1]) / total,
        ]
    };
    assert!(
        dist(com(&w), [c[0], c[1] - 0.5 * G * t * t]) < 1e-9,
        "falls at g about its centre"
    );
    assert!(dist(point(&w, a, [0.15, 0.05]), point(&w, b, [-0.15, -0.05])) < 1e-12);
}

/// A double pendulum with a limit on the shoulder and a velocity motor on the elbow.
fn driven_double_pendulum() -> (World, JointId) {
    let mut w = world(1e-4, G);
    let a = link(&mut w, "upper", [0.5, 0.0], 1.0, 1.0 / 12.0);
    let b = link(&mut w, "lower", [1.5, 0.0], 0.5, 0.5 / 12.0);
    let mut shoulder = revolute("shoulder", None, a, [0.0, 0.0], [-0.5, 0.0]);
    shoulder.limits = Some([-1.0, 0.5]);
    shoulder.damping = 0.01;
    w.add_joint(shoulder).unwrap();
    let mut elbow = revolute("elbow", Some(a), b, [0.5, 0.0], [-0.5, 0.0]);
    elbow.motor = Some(Motor {
        mode: MotorMode::Velocity,
        max_effort: 2.0,
    });
    let id = w.add_joint(elbow).unwrap();
    (w, id)
}

#[test]
fn checkpoint_round_trip_continues_bit_for_bit() {
    let (mut straight, id) = driven_double_pendulum();
    straight.set_motor_target(id, 4.0);
    straight.run(6_000).unwrap();
    let (mut first, _) = driven_double_pendulum();
    first.set_motor_target(id, 4.0);
    first.run(3_000).unwrap();
    let mut w = StateWriter::new();
    first.save_state(&mut w);
    let bytes = w.into_bytes();
    let (mut resumed, _) = driven_double_pendulum();
    resumed.load_state(&mut StateReader::new(&bytes)).unwrap();
    assert_eq!(resumed.motor_target(id), 4.0, "the set point came back");
    resumed.run(3_000).unwrap();
    let limited = straight.joint_state(JointId(0)).position;
    assert!(limited > -1.1, "the limit holds the shoulder: {limited}");
    for (x, y) in straight.bodies.iter().zip(&resumed.bodies) {
        assert_eq!(
            (x.pos, x.angle, x.vel, x.omega),
            (y.pos, y.angle, y.vel, y.omega)
        );
    }
    for k in 0..2 {
        assert_eq!(
            straight.joint_state(JointId(k)),
            resumed.joint_state(JointId(k))
        );
    }
    // A world with other joints refuses the state.
    let (mut other, _) = pendulum(1e-4, 0.1, None);
    assert!(other.load_state(&mut StateReader::new(&bytes)).is_err());
}

#[test]
fn floating_chassis_keeps_its_momentum_while_the_motor_turns_the_leg() {
    let mut w = world(1e-4, 0.0);
    let chassis = link(&mut w, "chassis", [0.0, 0.0], 5.0, 0.2);
    let leg = link(&mut w, "leg", [0.3, -0.1], 0.5, 0.01);
    let mut hip = revolute("hip", Some(chassis), leg, [0.2, 0.0], [-0.1, 0.1]);
    hip.motor = Some(Motor {
        mode: MotorMode::Velocity,
        max_effort: 2.0,
    });
    let id = w.add_joint(hip).unwrap();
    w.set_motor_target(id, 6.0);
    let com0 = [0.5 * 0.3 / 5.5, 0.5 * -0.1 / 5.5];
    for _ in 0..20_000 {
        w.step().unwrap();
        let (mut p, mut l, mut scale_p, mut scale_l) = ([0.0; 2], 0.0, 0.0, 0.0);
        for b in &w.bodies {
            let r = [b.pos[0] - com0[0], b.pos[1] - com0[1]];
            p[0] += b.mass * b.vel[0];
            p[1] += b.mass * b.vel[1];
            let rxv = r[0] * b.vel[1] - r[1] * b.vel[0];
            l += b.inertia * b.omega + b.mass * rxv;
            scale_p += b.mass * b.vel[0].hypot(b.vel[1]);
            scale_l += b.inertia * b.omega.abs() + b.mass * rxv.abs();
        }
        assert!(p[0].hypot(p[1]) <= 1e-9 * scale_p, "P = {p:?} of {scale_p}");
        assert!(l.abs() <= 1e-9 * scale_l, "L = {l} of {scale_l}");
    }
    let s = w.joint_state(id);
    assert!(s.position > 2.0 * PI, "the leg turned over: {}", s.position);
    assert!(
        w.bodies[chassis.0].omega.abs() > 1e-3,
        "the chassis turned back"
    );
}

#[test]
fn bodies_in_no_joint_move_as_without_joints() {
    let run = |with_joint: bool| {
        let mut w = world(1e-4, G);
        let free = link(&mut w, "free", [2.0, 0.0], 1.0, 0.1);
        w.bodies[free.0].vel = [1.0, 2.0];
        w.bodies[free.0].omega = 3.0;
        let b = link(&mut w, "bob", [0.0, -D], M, I);
        if with_joint {
            w.add_joint(revolute("pivot", None, b, [0.0, 0.0], [0.0, D]))
                .unwrap();
        }
        w.run(2_000).unwrap();
        let f = &w.bodies[free.0];
        (f.pos, f.angle, f.vel, f.omega)
    };
    assert_eq!(run(true), run(false));
}

#[test]
fn bad_joints_are_refused_naming_the_key() {
    let mut w = world(1e-4, G);
    let a = link(&mut w, "a", [0.0, 0.0], 1.0, 0.1);
    let b = link(&mut w, "b", [1.0, 0.0], 1.0, 0.1);
    let c = link(&mut w, "c", [2.0, 0.0], 1.0, 0.1);
    let heavy = link(&mut w, "heavy", [3.0, 0.0], -1.0, 0.1);
    let ok = revolute("ab", Some(a), b, [0.5, 0.0], [-0.5, 0.0]);
    let key = |w: &mut World, j: Joint| w.add_joint(j).unwrap_err().key;
    let mut j = ok.clone();
    j.child = BodyId(9);
    assert_eq!(key(&mut w, j), "joints.ab.child");
    w.add_joint(ok.clone()).unwrap();
    let mut j = ok.clone();
    j.name = "ab2".into();
    assert_eq!(key(&mut w, j), "joints.ab2.child", "b has a parent already");
    assert_eq!(
        key(&mut w, ok.clone()),
        "joints.ab.name",
        "the name is taken"
    );
    w.add_joint(revolute("bc", Some(b), c, [0.5, 0.0], [-0.5, 0.0]))
        .unwrap();
    let lp = revolute("ca", Some(c), a, [-1.0, 0.0], [1.0, 0.0]);
    assert_eq!(key(&mut w, lp), "joints.ca.parent", "a loop");
    let hv = revolute("ch", Some(c), heavy, [0.5, 0.0], [-0.5, 0.0]);
    assert_eq!(key(&mut w, hv), "joints.ch.child", "negative mass");
    let mut j = revolute("lim", None, a, [0.0, 0.0], [0.0, 0.0]);
    j.limits = Some([1.0, -1.0]);
    assert_eq!(key(&mut w, j.clone()), "joints.lim.limits");
    j.limits = Some([0.1, 1.0]);
    assert_eq!(key(&mut w, j.clone()), "joints.lim.limits", "0 outside");
    j.limits = None;
    j.anchor_child = [f64::NAN, 0.0];
    assert_eq!(key(&mut w, j.clone()), "joints.lim.anchor_child");
    j.anchor_child = [0.2, 0.0];
    assert_eq!(
        key(&mut w, j.clone()),
        "joints.lim.anchor_child",
        "anchors apart"
    );
    j.anchor_child = [0.0, 0.0];
    j.kind = JointKind::Prismatic { axis: [0.0, 0.0] };
    assert_eq!(key(&mut w, j.clone()), "joints.lim.axis");
    j.kind = JointKind::Weld;
    j.motor = Some(Motor {
        mode: MotorMode::Torque,
        max_effort: 1.0,
    });
    assert_eq!(key(&mut w, j.clone()), "joints.lim.motor");
    j.kind = JointKind::Revolute;
    j.motor = Some(Motor {
        mode: MotorMode::Torque,
        max_effort: 0.0,
    });
    let e = w.add_joint(j.clone()).unwrap_err();
    assert_eq!(e.key, "joints.lim.motor.max_effort");
    assert!(e.to_string().contains("> 0"), "{e}");
    j.motor = None;
    w.add_joint(j).unwrap();
    assert_eq!(w.joints().len(), 3);
}

/// A platform on a vertical rail, held by a position motor, carrying a column of three
/// grains: the grains' contact force enters the multibody step as a load.
fn loaded_platform() -> (World, JointId, f64) {
    let mut w = world(1e-5, G);
    let (r, m) = (0.002, 4.02e-3);
    for k in 0..3 {
        let y = 0.01 + r + 2.0 * r * k as f64;
        w.add_grain(regolith_engine::Grain {
            pos: [0.0, y],
            vel: [0.0; 2],
            omega: 0.0,
            radius: r,
            mass: m,
        });
    }
    let circle = vec![BodyCircle {
        local: [0.0, 0.0],
        radius: 0.01,
    }];
    let plate = w.add_body(Body::new("platform", [0.0, 0.0], 0.1, 1e-5, circle));
    let rail = JointKind::Prismatic { axis: [0.0, 1.0] };
    let mut j = Joint::new("lift", None, plate, rail, [0.0, 0.0], [0.0, 0.0]);
    j.motor = Some(Motor {
        mode: MotorMode::Position {
            kp: 1000.0,
            kd: 20.0,
        },
        max_effort: 10.0,
    });
    let id = w.add_joint(j).unwrap();
    (w, id, (0.1 + 3.0 * m) * G)
}

#[test]
fn contact_loads_enter_the_tree_and_the_bits_do_not_depend_on_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (mut w, id, weight) = loaded_platform();
            w.run(50_000).unwrap();
            let s = w.joint_state(id);
            (w.grains.y[..3].to_vec(), w.bodies[0].pos, s, weight)
        })
    };
    let (ys, pos, s, weight) = run(1);
    assert_eq!(bits(&run(2)), bits(&(ys.clone(), pos, s, weight)));
    assert!(
        (s.effort / weight - 1.0).abs() < 1e-6,
        "{} N vs {weight} N",
        s.effort
    );
    assert!(
        (s.position + weight / 1000.0).abs() < 1e-9,
        "sank by the load over kp"
    );
    assert!(
        ys.iter().all(|&y| y > pos[1] + 0.0119),
        "the grains rest on the platform: {ys:?}"
    );
}

type Run = (Vec<f64>, [f64; 2], regolith_engine::JointState, f64);

fn bits(r: &Run) -> (Vec<u64>, [u64; 2], [u64; 3]) {
    (
        r.0.iter().map(|v| v.to_bits()).collect(),
        r.1.map(f64::to_bits),
        [r.2.position, r.2.velocity, r.2.effort].map(f64::to_bits),
    )
}

#[test]
fn torque_motor_applies_its_clamped_set_point() {
    let mut w = world(1e-4, 0.0);
    let b = link(&mut w, "arm", [0.0, -D], M, I);
    let mut j = revolute("hip", None, b, [0.0, 0.0], [0.0, D]);
    j.motor = Some(Motor {
        mode: MotorMode::Torque,
        max_effort: 2.0,
    });
    let id = w.add_joint(j).unwrap();
    w.set_motor_target(id, 5.0);
    w.run(10_000).unwrap();
    let t = w.time;
    let s = w.joint_state(id);
    assert!((s.effort - 2.0).abs() < 1e-12, "clamped: {}", s.effort);
    let expect = 2.0 * t * t / (2.0 * (I + M * D * D));
    assert!(
        (s.position / expect - 1.0).abs() < 1e-9,
        "{} vs {expect}",
        s.position
    );
}

#[test]
fn limit_stops_a_falling_arm_near_its_bound() {
    // The arm starts horizontal (coordinate 0); gravity swings it down onto the limit -0.5.
    let mut w = world(1e-4, G);
    let b = link(&mut w, "arm", [D, 0.0], M, I);
    let mut j = revolute("shoulder", None, b, [0.0, 0.0], [-D, 0.0]);
    j.limits = Some([-0.5, 0.5]);
    let id = w.add_joint(j).unwrap();
    let mut lowest = 0.0f64;
    for _ in 0..20_000 {
        w.step().unwrap();
        lowest = lowest.min(w.joint_state(id).position);
    }
    let s = w.joint_state(id);
    assert!(lowest > -0.52, "overshot to {lowest}");
    assert!(
        s.position < -0.5 && s.position > -0.501,
        "rests at {}",
        s.position
    );
    assert!(s.velocity.abs() < 1e-6, "at rest: {}", s.velocity);
}

#[test]
fn a_body_welded_to_the_world_stays_and_carries_its_weight() {
    let mut w = world(1e-4, G);
    let b = link(&mut w, "base", [0.2, 0.3], 2.0, 0.1);
    w.bodies[b.0].applied_torque = 1.0;
    let id = w
        .add_joint(Joint::new(
            "ground",
            None,
            b,
            JointKind::Weld,
            [0.2, 0.3],
            [0.0, 0.0],
        ))
        .unwrap();
    w.run(1000).unwrap();
    let body = &w.bodies[b.0];
    assert_eq!(
        (body.pos, body.angle, body.vel, body.omega),
        ([0.2, 0.3], 0.0, [0.0; 2], 0.0)
    );
    let r = w.joint_state(id).reaction;
    assert!(
        r[0].abs() < 1e-12 && (r[1] - 2.0 * G).abs() < 1e-12,
        "{r:?}"
    );
}
