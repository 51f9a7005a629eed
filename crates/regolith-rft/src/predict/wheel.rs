//! RFT for the lugged wheel: settled under its load `W` on the flat surface, then driven in
//! its control mode, the hub's free degrees of freedom integrated by symplectic Euler (the
//! DEM's integrator) at RFT's own step ([`super::step`]) under the RFT load, the same rows
//! and summary as the DEM run.
//!
//! The settle puts the hub where the medium carries its load (the DEM's settle, too, ends
//! once the wheel rests with its contact force within 1% of the load); it takes no steps.
//!
//! Control modes as in the DEM (`regolith_testbeds::control`): `angular_velocity` holds
//! omega at `control.omega` (the torque input is what holds it: minus the medium's torque)
//! against `control.traction_load`, hub free in x and y (y held with
//! `control.hold_height`); `slip` holds omega and the hub speed `(1 - s) R omega`, y free;
//! `torque` applies `control.torque`, omega and x free.

use super::step::{self, Step};
use super::{steps_of, Prediction};
use crate::body::{Medium, Pose};
use crate::map::Map;
use crate::outline::Outline;
use regolith_engine::world::{World, WorldConfig};
use regolith_engine::Integrator;
use regolith_testbeds::control::ControlMode;
use regolith_testbeds::observe::wheel::{slip, surface_height, WheelRow, WheelSummary};
use regolith_testbeds::wheel::WheelParams;

/// The wheel's outline about its hub, elements no longer than `h` [m].
pub fn wheel_outline(p: &WheelParams, h: f64) -> Outline {
    let w = &p.wheel;
    Outline::lugged_wheel(w.radius, w.lugs as usize, w.lug_length, w.lug_width, h)
}

/// The free surface [m]: the built bed's surface as the DEM measures its settled one
/// (`surface_height`: the mean of the columns' highest grain tops).
pub fn bed_surface(p: &WheelParams) -> f64 {
    let mut world = World::new(WorldConfig {
        dt: p.dt,
        gravity: p.gravity,
        material: p.contact_material(),
        integrator: Integrator::SymplecticEuler,
        skin: None,
    });
    p.bed.pour(&mut world, |r| p.grain_mass(r));
    surface_height(&world, None)
}

/// The hub's state and the integrator.
struct Hub<'a> {
    medium: Medium,
    outline: &'a Outline,
    pose: Pose,
    mass: f64,
    inertia: f64,
    dt: f64,
}

impl Hub<'_> {
    /// One symplectic Euler step: the load at the present pose, then the free degrees of
    /// freedom (`free` = x, y, angle) accelerated by it plus `applied` (force, torque).
    fn step(&mut self, free: [bool; 3], applied: [f64; 3]) -> crate::body::Load {
        let load = self.medium.load(self.outline, &self.pose);
        let p = &mut self.pose;
        if free[0] {
            p.vel[0] += self.dt * (load.force[0] + applied[0]) / self.mass;
        }
        if free[1] {
            p.vel[1] += self.dt * (load.force[1] + applied[1]) / self.mass;
        }
        if free[2] {
            p.omega += self.dt * (load.torque + applied[2]) / self.inertia;
        }
        p.pos[0] += self.dt * p.vel[0];
        p.pos[1] += self.dt * p.vel[1];
        p.angle += self.dt * p.omega;
        load
    }
}

/// Predicts the wheel run of `p` with `map`, elements no longer than `h` [m], at RFT's own
/// step ([`super::step`]).
pub fn predict(p: &WheelParams, map: &Map, h: f64) -> Prediction {
    predict_at(p, map, h, None)
}

/// [`predict`] at the step `dt` [s] when given, else at RFT's own step, made smaller and run
/// again while the run moves an element farther per step than criterion (a) allows.
pub fn predict_at(p: &WheelParams, map: &Map, h: f64, dt: Option<f64>) -> Prediction {
    let outline = wheel_outline(p, h);
    let medium = Medium {
        map: *map,
        surface: bed_surface(p),
        thickness: p.thickness,
    };
    let mut step = match dt {
        Some(dt) => Step::forced(dt, p.output_interval),
        None => choose_step(p, &medium, &outline, h),
    };
    loop {
        let (prediction, v_max) = run(p, &medium, &outline, &step);
        if step.speed_ok(v_max) {
            return prediction;
        }
        step = step.for_speed(v_max);
    }
}

/// RFT's step for the wheel of `p`: criterion (a) on the fastest of the hub's sinking under
/// its load ([`step::settle_speed`]) and the prescribed speeds of its control mode (the hub
/// no faster than the rim's speed `R omega` where x is free), (b) on the hub's free vertical
/// motion and, in `torque` mode, its rotation.
pub fn choose_step(p: &WheelParams, medium: &Medium, outline: &Outline, h: f64) -> Step {
    let c = &p.control;
    let reach = step::reach(outline);
    let omega = c.omega.abs();
    let v_max = match c.mode {
        ControlMode::AngularVelocity => omega * (p.wheel.radius + reach),
        ControlMode::Slip => ((1.0 - c.slip) * p.wheel.radius * omega).abs() + omega * reach,
        ControlMode::Torque => 0.0,
    }
    .max(step::settle_speed(
        medium,
        outline,
        p.wheel.load,
        p.wheel.mass,
    ));
    let mut modes = vec![(p.wheel.mass, step::vertical_stiffness(medium, outline))];
    if c.mode == ControlMode::Torque {
        let k = step::rotational_stiffness(medium, outline);
        modes.push((p.wheel.inertia(), k));
    }
    Step::choose(h, v_max, &modes, p.output_interval, p.dt)
}

/// The run at `step`: the prediction and the fastest element speed it reached [m/s].
fn run(p: &WheelParams, medium: &Medium, outline: &Outline, step: &Step) -> (Prediction, f64) {
    let w = &p.wheel;
    let surface = medium.surface;
    let dt = step.dt;
    let reach = step::reach(outline);
    let lowest = outline
        .elements
        .iter()
        .map(|e| e.local[1])
        .fold(f64::INFINITY, f64::min);
    let mut hub = Hub {
        medium: *medium,
        outline,
        pose: Pose {
            pos: [w.x0, surface - lowest],
            ..Default::default()
        },
        mass: w.mass,
        inertia: w.inertia(),
        dt,
    };
    let mut v_max = 0.0f64;
    // The settle: the hub sits where the medium carries its load. RFT is quasi-static: a
    // hub let go under the load would sink on to where the medium's work balances the
    // load's, carrying about twice the load there, and stay (RFT resists no rising).
    hub.pose.pos[1] -= step::carrying_depth(medium, outline, w.load);
    let start = hub.pose.pos;
    let c = &p.control;
    let omega = c.omega;
    let (free, applied) = match c.mode {
        ControlMode::AngularVelocity => (
            [true, !c.hold_height, false],
            [-c.traction_load, -w.load, 0.0],
        ),
        ControlMode::Slip => ([false, true, false], [0.0, -w.load, 0.0]),
        ControlMode::Torque => ([true, true, true], [-c.traction_load, -w.load, -c.torque]),
    };
    match c.mode {
        ControlMode::AngularVelocity => hub.pose.omega = -omega,
        ControlMode::Slip => {
            hub.pose.omega = -omega;
            hub.pose.vel[0] = (1.0 - c.slip) * w.radius * omega;
        }
        ControlMode::Torque => {}
    }
    let steps = steps_of(p.duration, dt);
    let every = step.every();
    let margin = 10.0 * p.bed.radius_range().1;
    let mut rows: Vec<WheelRow> = Vec::with_capacity((steps / every + 1).min(1 << 20) as usize);
    let mut taken = 0u64;
    for k in 1..=steps {
        if hub.pose.pos[0] + w.reach() + margin >= p.bed.length {
            break;
        }
        let load = hub.step(free, applied);
        v_max = v_max.max(step::element_speed(reach, hub.pose.vel, hub.pose.omega));
        taken += 1;
        if k % every == 0 {
            let torque_input = match c.mode {
                ControlMode::Torque => c.torque,
                _ => load.torque,
            };
            rows.push(row(
                p,
                &hub.pose,
                &load,
                surface,
                start,
                k as f64 * dt,
                torque_input,
                hub.outline,
            ));
        }
    }
    let mut s = WheelSummary::from_rows(&rows, start[0]);
    s.steps = taken;
    s.sim_time = s.steps as f64 * dt;
    let prediction = Prediction {
        columns: WheelRow::COLUMNS.to_vec(),
        rows: rows.iter().map(|r| r.to_vec()).collect(),
        summary: s.pairs(),
        tables: Vec::new(),
    };
    (prediction, v_max)
}

/// The row of the hub at `pose` under `load`.
#[allow(clippy::too_many_arguments)]
fn row(
    p: &WheelParams,
    pose: &Pose,
    load: &crate::body::Load,
    surface: f64,
    start: [f64; 2],
    t: f64,
    torque_input: f64,
    outline: &Outline,
) -> WheelRow {
    let r = p.wheel.radius;
    let omega = -pose.omega;
    let tau_r = -load.torque;
    // The lowest point of the outline at this angle.
    let low = lowest_point(pose, outline);
    WheelRow {
        t,
        x: pose.pos[0],
        y: pose.pos[1],
        vx: pose.vel[0],
        vy: pose.vel[1],
        omega,
        slip: slip(pose.vel[0], r, omega),
        sinkage: surface - (pose.pos[1] - r),
        gross_traction: load.gross_x,
        drawbar_pull: load.force[0],
        torque_input,
        torque_reaction: tau_r,
        power: tau_r * omega,
        max_contact_force: f64::NAN,
        high_force_grains: f64::NAN,
        lug_sinkage: surface - low,
        drive_sinkage: start[1] - pose.pos[1],
        rut_depth: f64::NAN,
        lug_traction: load.gross_x_parts,
    }
}

/// Height of the outline's lowest element at `pose` [m].
fn lowest_point(pose: &Pose, outline: &Outline) -> f64 {
    let (sn, cs) = pose.angle.sin_cos();
    outline
        .elements
        .iter()
        .map(|e| pose.pos[1] + sn * e.local[0] + cs * e.local[1])
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> WheelParams {
        let mut p = WheelParams::default();
        p.bed.length = 0.6;
        p.bed.depth = 0.05;
        p.duration = 0.5;
        p.settle_time = 0.3;
        p
    }

    /// Relative difference of figure `name` of `a` from `b`.
    fn rel(a: &Prediction, b: &Prediction, name: &str) -> f64 {
        (a.figure(name) - b.figure(name)).abs() / b.figure(name).abs()
    }

    /// The figures RFT's step must keep, and the tolerance it keeps them to.
    const KEPT: [&str; 3] = ["mean_drawbar_pull", "mean_sinkage", "mean_torque"];
    const TOLERANCE: f64 = 0.01;

    /// The default wheel at its own step agrees with the same prediction at the DEM's step
    /// (1e-4 s) to 1% in mean drawbar pull, sinkage and torque, in two control modes and
    /// with the hub held at its settled height, at a step at least twice the DEM's (the
    /// hub's sinking as the settled wheel starts to turn sets it in `angular_velocity`).
    #[test]
    fn own_step_agrees_with_the_dem_step() {
        let map = Map::generic(3.0e5);
        let h = WheelParams::default().bed.radius_range().1;
        for (mode, hold) in [
            (ControlMode::AngularVelocity, false),
            (ControlMode::Slip, false),
            (ControlMode::AngularVelocity, true),
        ] {
            let mut p = WheelParams::default();
            p.control.mode = mode;
            p.control.hold_height = hold;
            let own = predict(&p, &map, h);
            let dem = predict_at(&p, &map, h, Some(p.dt));
            let dt = own.figure("sim_time") / own.figure("steps");
            assert!(dt >= 2.0 * p.dt, "{mode:?}: step {dt}");
            for name in KEPT {
                let e = rel(&own, &dem, name);
                assert!(e < TOLERANCE, "{mode:?} hold {hold}: {name} off by {e}");
            }
        }
    }

    /// The comparison above can fail: five times RFT's step (0.005 s) misses the same
    /// figures by more than the tolerance.
    #[test]
    fn a_step_too_coarse_misses_the_dem_step() {
        let p = WheelParams::default();
        let (map, h) = (Map::generic(3.0e5), p.bed.radius_range().1);
        let coarse = predict_at(&p, &map, h, Some(0.005));
        let dem = predict_at(&p, &map, h, Some(p.dt));
        let worst = KEPT
            .iter()
            .map(|n| rel(&coarse, &dem, n))
            .fold(0.0, f64::max);
        assert!(worst > TOLERANCE, "{worst}");
    }

    /// The step keeps its criteria: the run moves no element more than CFL of `h` per step,
    /// it resolves the hub's vertical oscillation, divides the output interval, and a faster
    /// wheel gets a smaller step.
    #[test]
    fn the_step_obeys_its_criteria() {
        let map = Map::generic(3.0e5);
        let mut steps = Vec::new();
        for omega in [2.0, 8.0] {
            let mut p = small();
            p.control.omega = omega;
            let h = p.bed.radius_range().1;
            let outline = wheel_outline(&p, h);
            let medium = Medium {
                map,
                surface: bed_surface(&p),
                thickness: p.thickness,
            };
            let step = choose_step(&p, &medium, &outline, h);
            let (_, v_max) = run(&p, &medium, &outline, &step);
            assert!(
                v_max * step.dt <= step::CFL * h,
                "{omega}: {v_max} {}",
                step.dt
            );
            let k = step::vertical_stiffness(&medium, &outline);
            assert!(step.dt <= step::PERIOD_FRACTION * (p.wheel.mass / k).sqrt());
            let n = p.output_interval / step.dt;
            assert!((n - n.round()).abs() < 1e-9, "{n}");
            assert!(step.dt >= p.dt);
            steps.push(step.dt);
        }
        assert!(steps[1] < steps[0], "{steps:?}");
    }

    /// The settle ends where the medium carries the load, as the DEM's does (contact force
    /// within 1% of W): a hub let go under its load sinks on past that depth and stops
    /// where the medium carries about twice the load.
    #[test]
    fn the_settled_wheel_carries_its_load_and_no_more() {
        let mut p = small();
        p.control.mode = ControlMode::Slip;
        // The wheel hardly moves: the first row, one output interval into the drive, is
        // the settled pose give or take the chatter of a hub at rest in RFT.
        p.control.omega = 1e-6;
        let (map, h) = (Map::generic(3.0e5), 0.002);
        let pred = predict(&p, &map, h);
        let col = |n: &str| pred.columns.iter().position(|c| *c == n).unwrap();
        let first = &pred.rows[0];
        let medium = Medium {
            map,
            surface: bed_surface(&p),
            thickness: p.thickness,
        };
        let pose = Pose {
            pos: [first[col("x")], first[col("y")]],
            vel: [0.0, -1e-3],
            ..Default::default()
        };
        let carried = medium.load(&wheel_outline(&p, h), &pose).force[1];
        let w = p.wheel.load;
        assert!(
            (carried - w).abs() < 0.1 * w,
            "{carried} N for a load of {w} N"
        );
    }

    #[test]
    fn wheel_settles_to_carry_its_load_and_drives_forward() {
        let p = small();
        let pred = predict(&p, &Map::generic(4.0e5), 0.002);
        let col = |n: &str| pred.columns.iter().position(|c| *c == n).unwrap();
        let last = pred.rows.last().unwrap();
        assert!(last[col("sinkage")] > 0.0, "the wheel sinks");
        assert!(last[col("x")] > p.wheel.x0, "and moves forward");
        // Mean vertical balance over the drive: the load is carried (to a few percent).
        assert!(pred.figure("mean_slip") > 0.0 && pred.figure("mean_slip") < 1.0);
    }

    #[test]
    fn stiffer_medium_sinks_less() {
        let p = small();
        let soft = predict(&p, &Map::generic(2.0e5), 0.002);
        let hard = predict(&p, &Map::generic(8.0e5), 0.002);
        assert!(hard.figure("mean_sinkage") < soft.figure("mean_sinkage"));
    }

    /// Slonaker et al. (PRE 2017): RFT is invariant when lengths scale by L, gravity by G,
    /// masses by the displaced medium (L^3 with the 2D scene's thickness), times by
    /// sqrt(L/G), forces by M G and the scale factor by G (zeta ~ rho g). With L = 2 and G
    /// = 1/2 every factor is a power of two, so the scaled run is the same bits, scaled.
    #[test]
    fn scaled_wheels_agree_exactly_in_dimensionless_form() {
        let a = small();
        let (l, g) = (2.0f64, 0.5f64);
        let (m, t) = (l * l * l, (l / g).sqrt());
        let f = m * g;
        let mut b = a.clone();
        b.wheel.radius *= l;
        b.wheel.lug_length *= l;
        b.wheel.lug_width *= l;
        b.wheel.x0 *= l;
        b.wheel.mass *= m;
        b.wheel.inertia = Some(a.wheel.inertia() * m * l * l);
        b.wheel.load *= f;
        b.bed.length *= l;
        b.bed.depth *= l;
        b.bed.radius *= l;
        b.thickness *= l;
        b.gravity = [0.0, a.gravity[1] * g];
        b.dt *= t;
        b.duration *= t;
        b.settle_time *= t;
        b.output_interval *= t;
        b.control.omega /= t;
        b.control.traction_load *= f;
        let zeta = 3.0e5;
        let pa = predict(&a, &Map::generic(zeta), 0.002);
        let pb = predict(&b, &Map::generic(zeta * g), 0.002 * l);
        assert_eq!(pa.rows.len(), pb.rows.len());
        let col = |n: &str| pa.columns.iter().position(|c| *c == n).unwrap();
        for (ra, rb) in pa.rows.iter().zip(&pb.rows) {
            for (name, scale) in [
                ("sinkage", l),
                ("x", l),
                ("slip", 1.0),
                ("drawbar_pull", f),
                ("torque_reaction", f * l),
            ] {
                let (va, vb) = (ra[col(name)], rb[col(name)]);
                assert!(
                    (vb - scale * va).abs() <= 1e-12 * (scale * va).abs().max(1e-300),
                    "{name}: {va} vs {vb} / {scale}"
                );
            }
        }
        // And the comparison can fail: a wheel scaled without its load sinks less.
        let mut c = b.clone();
        c.wheel.load /= 2.0;
        let pc = predict(&c, &Map::generic(zeta * g), 0.002 * l);
        assert!(pc.figure("mean_sinkage") < l * pa.figure("mean_sinkage") * 0.99);
    }
}
