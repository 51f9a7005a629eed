//! The energy budget of jointed bodies: the work of joint motors is an input, so that
//! kinetic + potential + elastic + dissipated - work in closes for a robot. Each case also
//! checks that without the motor term the books do not close (the term carries the budget).

mod common;

use common::world;
use regolith_engine::energy::EnergyBudget;
use regolith_engine::{Body, BodyCircle, BodyId, Grain, Joint, JointKind, Motor, MotorMode};
use regolith_engine::{Wall, World};

const G: f64 = 9.81;

fn body(
    w: &mut World,
    name: &str,
    pos: [f64; 2],
    mass: f64,
    inertia: f64,
    c: &[([f64; 2], f64)],
) -> BodyId {
    let circles = c
        .iter()
        .map(|&(local, radius)| BodyCircle { local, radius })
        .collect();
    w.add_body(Body::new(name, pos, mass, inertia, circles))
}

fn pd(kp: f64, kd: f64, max_effort: f64) -> Option<Motor> {
    Some(Motor {
        mode: MotorMode::Position { kp, kd },
        max_effort,
    })
}

/// The budget between two states: (residual with the motor work, residual without it, the
/// motor work), the residuals relative to the largest term.
fn closure(a: &EnergyBudget, b: &EnergyBudget) -> (f64, f64, f64) {
    let stored = (b.mechanical() - a.mechanical()) + (b.dissipated() - a.dissipated());
    let input = b.input() - a.input();
    let motors = b.work_motors - a.work_motors;
    let scale = [input, stored, b.dissipated() - a.dissipated()]
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let with = (input - stored).abs() / scale;
    let without = (input - motors - stored).abs() / scale;
    (with, without, motors)
}

/// Runs `steps` steps with the budget on; returns the budget at the start and the end.
fn books(w: &mut World, steps: u64) -> (EnergyBudget, EnergyBudget) {
    w.track_energy(true);
    let a = w.energy();
    w.run(steps).unwrap();
    assert_eq!(w.energy_mismatches(), 0);
    (a, w.energy())
}

#[test]
fn a_pendulum_raised_by_a_position_motor_is_paid_for_by_the_motor() {
    // A 1 kg bob 0.5 m below a world pivot, lifted to 1 rad by a PD motor with joint damping.
    // No contacts: the budget is the bodies' energy, the motor's work and the joint damping
    // (booked as dissipated), all integrated by the same RK4 step, so it closes to round-off
    // and the RK4 error of the quadrature (O(dt^4) over the run): 1e-9 is ample at dt = 1e-4.
    let mut w = world(1e-4, G);
    let bob = body(&mut w, "bob", [0.0, -0.5], 1.0, 0.01, &[([0.0, 0.0], 0.01)]);
    let mut j = Joint::new(
        "pivot",
        None,
        bob,
        JointKind::Revolute,
        [0.0; 2],
        [0.0, 0.5],
    );
    j.motor = pd(40.0, 1.0, 20.0);
    j.damping = 0.2;
    let id = w.add_joint(j).unwrap();
    w.set_motor_target(id, 1.0);
    let (a, b) = books(&mut w, 30_000);
    let (with, without, motors) = closure(&a, &b);
    eprintln!("residual {with:e} with, {without:e} without the motor work of {motors:e} J");
    // The PD holds the bob where kp (1 - q) balances m g d sin q (q = 0.903 rad).
    let q = w.joint_state(id).position;
    assert!(
        (40.0 * (1.0 - q) - G * 0.5 * q.sin()).abs() < 0.1,
        "the bob settled where the PD carries its weight: {q}"
    );
    let raised = 1.0 * G * 0.5 * (1.0 - q.cos());
    assert!(
        motors > raised,
        "the motor paid for the rise {raised} J: {motors}"
    );
    assert!(b.dissipated_damping > 0.0, "the joint damping dissipates");
    assert!(with < 1e-9, "the books close: {with:e}");
    assert!(
        without > 0.5,
        "without the motor work they do not: {without}"
    );
}

#[test]
fn a_motor_lifting_grains_on_a_platform_closes_the_books() {
    // A platform on a vertical rail, PD-lifted 2 cm with three grains stacked on it: the motor
    // pays for the lift, the contacts store and dissipate. The grains' contacts are booked
    // with mid-step velocities and the platform is advanced by RK4, so the residual is the
    // integrators' own first-order error (measured 1.3e-4 at dt = 1e-5, 6.4e-5 at half that
    // dt); 1e-3 is a tenth of the 1 % the observer tests allow a bed, and the books without
    // the motor term miss by the whole lift.
    let mut w = world(1e-5, G);
    let (r, m) = (0.002, 4.02e-3);
    for k in 0..3 {
        let y = 0.01 + r + 2.0 * r * k as f64;
        w.add_grain(Grain {
            pos: [0.0, y],
            vel: [0.0; 2],
            omega: 0.0,
            radius: r,
            mass: m,
        });
    }
    let plate = body(
        &mut w,
        "platform",
        [0.0, 0.0],
        0.1,
        1e-5,
        &[([0.0, 0.0], 0.01)],
    );
    let rail = JointKind::Prismatic { axis: [0.0, 1.0] };
    let mut j = Joint::new("lift", None, plate, rail, [0.0; 2], [0.0; 2]);
    j.motor = pd(1000.0, 20.0, 10.0);
    let id = w.add_joint(j).unwrap();
    // The stack settles on the platform held at 0, then is lifted.
    w.run(20_000).unwrap();
    w.set_motor_target(id, 0.02);
    let (a, b) = books(&mut w, 50_000);
    let (with, without, motors) = closure(&a, &b);
    eprintln!("residual {with:e} with, {without:e} without the motor work of {motors:e} J");
    // The PD holds the platform where kp (0.02 - y) carries the platform and the stack.
    let weight = (0.1 + 3.0 * m) * G;
    let y = w.joint_state(id).position;
    assert!(
        (y - (0.02 - weight / 1000.0)).abs() < 1e-4,
        "lifted to where the PD carries the load: {y}"
    );
    let lifted = weight * y;
    assert!(
        motors > lifted,
        "the motor paid for the lift {lifted} J: {motors}"
    );
    assert!(with < 1e-3, "the books close: {with:e}");
    assert!(
        without > 0.5,
        "without the motor work they do not: {without}"
    );
}

#[test]
fn a_wheel_spun_against_floor_friction_on_a_free_chassis_closes_the_books() {
    // A two-body rover under its own weight: a free chassis with a skid, a disc wheel on a
    // velocity motor, both on a floor wall. The wheel slips (Coulomb sliding dissipates), the
    // skid drags; the motor's work goes into motion, the springs and friction. The contacts'
    // power is taken with mid-step velocities while the tree steps by RK4 with the contact
    // loads held: a first-order residual (measured 1.3e-4 at dt = 1e-4, 6.1e-5 at half that
    // dt), held to 1e-3, a tenth of the 1 % the observer tests allow a bed.
    let mut w = world(1e-4, G);
    w.add_wall(Wall::new([-1.0, 0.0], [1.0, 0.0]));
    let wheel = body(
        &mut w,
        "wheel",
        [0.0, 0.0495],
        0.5,
        6.25e-4,
        &[([0.0; 2], 0.05)],
    );
    let skid = [([-0.1, -0.04], 0.01)];
    let chassis = body(&mut w, "chassis", [-0.1, 0.0495], 1.0, 0.004, &skid);
    let axle = [0.1, 0.0];
    let mut j = Joint::new(
        "axle",
        Some(chassis),
        wheel,
        JointKind::Revolute,
        axle,
        [0.0; 2],
    );
    j.motor = Some(Motor {
        mode: MotorMode::Velocity,
        max_effort: 2.0,
    });
    let id = w.add_joint(j).unwrap();
    w.run(2_000).unwrap();
    w.set_motor_target(id, -20.0);
    let (a, b) = books(&mut w, 20_000);
    let (with, without, motors) = closure(&a, &b);
    eprintln!("residual {with:e} with, {without:e} without the motor work of {motors:e} J");
    assert!(w.bodies[wheel.0].pos[0] > 0.05, "the rover moved forward");
    assert!(
        b.dissipated_friction - a.dissipated_friction > 0.1 * motors,
        "friction took a share of the motor's {motors} J"
    );
    assert!(with < 1e-3, "the books close: {with:e}");
    assert!(
        without > 0.5,
        "without the motor work they do not: {without}"
    );
}
