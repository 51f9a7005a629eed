//! Criterion benchmark of the multibody step alone: a floating chassis with four two-link
//! legs (9 bodies, 11 coordinates), hips on velocity motors, no grains and no gravity, so the
//! time is the joint step's (compare with a bed's step to see its share).
use criterion::{criterion_group, criterion_main, Criterion};
use regolith_engine::{Body, BodyCircle, Joint, JointKind, Motor, MotorMode, World};

#[path = "../tests/common/mod.rs"]
mod common;

fn legged() -> World {
    let mut w = common::world(1e-5, 0.0);
    let circle = || {
        vec![BodyCircle {
            local: [0.0, 0.0],
            radius: 0.005,
        }]
    };
    let chassis = w.add_body(Body::new("chassis", [0.0, 0.0], 5.0, 0.1, circle()));
    for k in 0..4 {
        let x = -0.15 + 0.1 * k as f64;
        let thigh = w.add_body(Body::new("thigh", [x, -0.05], 0.2, 2e-4, circle()));
        let shin = w.add_body(Body::new("shin", [x, -0.15], 0.1, 1e-4, circle()));
        let mut hip = Joint::new(
            &format!("hip{k}"),
            Some(chassis),
            thigh,
            JointKind::Revolute,
            [x, 0.0],
            [0.0, 0.05],
        );
        hip.motor = Some(Motor {
            mode: MotorMode::Velocity,
            max_effort: 5.0,
        });
        let hip = w.add_joint(hip).expect("valid hip");
        w.set_motor_target(hip, 2.0 + k as f64);
        let mut knee = Joint::new(
            &format!("knee{k}"),
            Some(thigh),
            shin,
            JointKind::Revolute,
            [0.0, -0.05],
            [0.0, 0.05],
        );
        knee.limits = Some([-1.0, 1.0]);
        w.add_joint(knee).expect("valid knee");
    }
    w
}

fn joint_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("joints_9_bodies");
    group.sample_size(10);
    let mut w = legged();
    w.run(100).expect("warm-up");
    group.bench_function("1000 steps", |b| b.iter(|| w.run(1000).expect("stable")));
    group.finish();
}

criterion_group!(benches, joint_step);
criterion_main!(benches);
