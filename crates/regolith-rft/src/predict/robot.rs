//! RFT for the robot kind: the robot's links, joints, motors and gait exactly as its DEM run
//! builds them (`regolith_testbeds::robot`), in a world with no grains, each link loaded by
//! RFT on its outline below a flat free surface. The engine's joint dynamics integrate the
//! tree (the chassis free in x, y and rotation) with the RFT loads as the links' applied
//! force and torque, set by a step hook ([`RftLoads`]) where an outside controller's would
//! be. The DEM run's phases (settle, then the gait) and its rows, summary, `joints.csv` and
//! `legs.csv` come from the robot bed itself ([`RobotDrive`]); the columns RFT has no value
//! for (grain contacts, contact forces) are NaN.
//!
//! The free surface is the bed's surface as the DEM measures it at the drive's start
//! ([`bed_surface`]). The step is RFT's own ([`choose_step`]): criterion (a) on the fastest
//! element speed, (b) on every link's vertical and rotational stiffness under RFT and on
//! every PD motor, (c) and (d) as for the other kinds.
//!
//! RFT is a plastic yield law, and a link no joint holds (a free body) gets its load within
//! the yield value ([`Medium::load_within_yield`]): at rest, only the load that balances
//! it, so it rests at its depth at any step. A jointed link gets the explicit load at its
//! velocity (how much of the tree's momentum it carries is the joint solver's): at rest it
//! can get more than stops it on a step that moves it in, and be thrown up a little. On a
//! walking robot whose position motors set the step (the hexapod) the own step agrees with
//! the DEM's to 1%.

use super::step::{self, Step};
use super::Prediction;
use crate::body::{Inertia, Medium, Pose};
use crate::map::Map;
use crate::outline::Outline;
use regolith_engine::bodies::Body;
use regolith_engine::bodies::Dof;
use regolith_engine::hook::StepHook;
use regolith_engine::world::World;
use regolith_engine::MotorMode;
use regolith_testbeds::observe::wheel::surface_height;
use regolith_testbeds::outline::Shape;
use regolith_testbeds::phased::PhasedRun;
use regolith_testbeds::polygon;
use regolith_testbeds::robot::build::{self, LinkBody};
use regolith_testbeds::robot::metrics::RobotRow;
use regolith_testbeds::robot::run::{RobotDrive, RobotRun};
use regolith_testbeds::robot::RobotParams;
use regolith_testbeds::shapes::Packing;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// One link as RFT sees it: its outline about its centre of mass (the body frame at the
/// start), its mass and inertia.
#[derive(Clone, Debug)]
pub struct RftLink {
    /// Outline in the body frame [m].
    pub outline: Outline,
    /// Mass [kg].
    pub mass: f64,
    /// Inertia about the centre of mass [kg m^2].
    pub inertia: f64,
    /// Centre of mass in the robot frame [m].
    pub com: [f64; 2],
}

/// The links of `p` as RFT sees them, elements no longer than `h` [m]: each outline as the
/// DEM lines it with circles (the same polygon, or the lugged wheel's shapes).
pub fn links(p: &RobotParams, h: f64) -> Result<Vec<RftLink>, String> {
    let mut out = Vec::new();
    for (k, l) in p.robot.links.iter().enumerate() {
        let body: LinkBody = build::link_body(p, k, l).map_err(|e| e.to_string())?;
        let key = format!("links[{k}].shape");
        let tol = polygon::DEFAULT_TOLERANCE.min(0.25 * p.circle_radius_of(l));
        let outline = match (
            &l.shape,
            l.shape.outline(&key, tol).map_err(|e| e.to_string())?,
        ) {
            (_, Some(points)) => {
                let (s, c) = l.angle.sin_cos();
                let local: Vec<[f64; 2]> = points
                    .iter()
                    .map(|q| {
                        [
                            c * q[0] - s * q[1] + l.position[0] - body.com[0],
                            s * q[0] + c * q[1] + l.position[1] - body.com[1],
                        ]
                    })
                    .collect();
                Outline::polygon(&local, h)
            }
            (
                Shape::Wheel {
                    radius,
                    lugs,
                    lug_length,
                    lug_width,
                },
                None,
            ) => Outline::lugged_wheel(*radius, *lugs, *lug_length, *lug_width, h).turned(l.angle),
            (other, None) => {
                return Err(format!("{key}: RFT has no outline for `{}`", other.name()))
            }
        };
        out.push(RftLink {
            outline,
            mass: body.mass,
            inertia: body.inertia,
            com: body.com,
        });
    }
    Ok(out)
}

/// The free surface [m]: the bed's surface as the DEM measures it at the drive's start
/// (`surface_height`, the mean of the columns' highest grain tops). A lattice is taken as
/// built: it settles only by its contacts' overlaps (0.6 mm on the hexapod's 8 cm hcp bed),
/// where settling it would cost the DEM's seconds; a poured (random) bed, which settles by
/// centimetres, is settled on its own with the DEM for `settle_time` first.
pub fn bed_surface(p: &RobotParams) -> Result<f64, String> {
    let (mut world, _) = build::bed_world(p).map_err(|e| e.to_string())?;
    if p.bed.packing == Packing::Random {
        let steps = super::steps_of(p.settle_time, p.integrator.dt);
        world.run(steps).map_err(|e| e.to_string())?;
    }
    Ok(surface_height(&world, None))
}

/// RFT's loads on the robot's links, applied within each step as the links' applied force
/// and torque; it keeps the fastest element speed it saw. A link no joint holds (a free
/// rigid body) gets the load within its yield value ([`Medium::load_within_yield`]): at
/// rest, only what balances its weight. A jointed link gets the load at its velocity: how
/// much of the tree's momentum it carries is the joint solver's, not known here.
struct RftLoads {
    medium: Medium,
    /// Body index, outline, its reach from the centre of mass and whether no joint holds
    /// it, per link.
    links: Vec<(usize, Outline, f64, bool)>,
    /// The world's gravity [m/s^2] and step [s].
    gravity: [f64; 2],
    dt: f64,
    /// Fastest element speed so far [m/s] (f64 bits).
    fastest: Arc<AtomicU64>,
}

impl StepHook for RftLoads {
    fn after_drives(&mut self, bodies: &mut [Body]) {
        let mut fastest = f64::from_bits(self.fastest.load(Ordering::Relaxed));
        for (k, outline, reach, unjointed) in &self.links {
            let b = &mut bodies[*k];
            let pose = Pose {
                pos: b.pos,
                angle: b.angle,
                vel: b.vel,
                omega: b.omega,
            };
            let free = *unjointed && b.motion.iter().all(|d| matches!(d, Dof::Free));
            let load = if free {
                let g = if b.gravity { self.gravity } else { [0.0; 2] };
                let body = Inertia {
                    mass: b.mass,
                    inertia: b.inertia,
                    accel: g,
                };
                self.medium
                    .load_within_yield(outline, &pose, &body, self.dt)
            } else {
                self.medium.load(outline, &pose)
            };
            b.applied_force = load.force;
            b.applied_torque = load.torque;
            fastest = fastest.max(step::element_speed(*reach, b.vel, b.omega));
        }
        self.fastest.store(fastest.to_bits(), Ordering::Relaxed);
    }

    fn after_step(&mut self, _world: &mut World) -> Result<(), String> {
        Ok(())
    }
}

/// Predicts the robot run of `p` with `map`, elements no longer than `h` [m], at the step
/// `dt` [s] when given, else at RFT's own step, made smaller and run again while the run
/// moves an element farther per step than criterion (a) allows.
pub fn predict_at(
    p: &RobotParams,
    map: &Map,
    h: f64,
    dt: Option<f64>,
) -> Result<Prediction, String> {
    let links = links(p, h)?;
    let medium = Medium {
        map: *map,
        surface: bed_surface(p)?,
        thickness: p.thickness,
    };
    let mut step = match dt {
        Some(dt) => Step::forced(dt, p.output_interval),
        None => choose_step(p, &medium, &links, h),
    };
    loop {
        let (prediction, v_max) = run(p, &medium, &links, &step)?;
        if step.speed_ok(v_max) {
            return Ok(prediction);
        }
        step = step.for_speed(v_max);
    }
}

/// RFT's step for the robot of `p`: criterion (a) on the fastest element speed the gait's
/// set points ask for (the joint rate times the child link's reach from the joint, the
/// chassis at rest), (b) on each link's vertical and rotational motion under RFT (its own
/// mass and inertia: the least the coordinate moves with) and on each PD motor (the child's
/// inertia about the joint against `kp`, and against `kd` as a rate `kd / I`). A robot with
/// a velocity motor or a joint limit steps at the scenario's `dt`: the engine tunes their
/// springs to the step (`SERVO_STEPS` steps a period), so another step would drive them
/// otherwise than the DEM run does.
pub fn choose_step(p: &RobotParams, medium: &Medium, links: &[RftLink], h: f64) -> Step {
    let tuned_to_dt = p
        .robot
        .joints
        .iter()
        .any(|j| j.limits.is_some() || j.motor.is_some_and(|m| m.mode == MotorMode::Velocity));
    if tuned_to_dt {
        return Step::choose(h, 0.0, &[], p.output_interval, p.integrator.dt)
            .with_dt(p.integrator.dt);
    }
    let mut modes = Vec::new();
    for l in links {
        modes.push((l.mass, step::vertical_stiffness(medium, &l.outline)));
        modes.push((l.inertia, step::rotational_stiffness(medium, &l.outline)));
    }
    let mut v_max = 0.0f64;
    for j in &p.robot.joints {
        let Some(m) = j.motor else { continue };
        let child = p.robot.link(&j.child).expect("validated");
        let l = &links[child];
        let arm = [l.com[0] - j.at[0], l.com[1] - j.at[1]];
        let reach = step::reach(&l.outline) + arm[0].hypot(arm[1]);
        v_max = v_max.max(set_point_rate(p, m.mode, m.group, m.phase) * reach);
        if let MotorMode::Position { kp, kd } = m.mode {
            let inertia = l.inertia + l.mass * (arm[0] * arm[0] + arm[1] * arm[1]);
            modes.push((inertia, kp));
            if kd > 0.0 {
                // sqrt(I / (kd^2 / I)) = I / kd: the damping's time constant.
                modes.push((inertia, kd * kd / inertia));
            }
        }
    }
    Step::choose(h, v_max, &modes, p.output_interval, p.integrator.dt)
}

/// Fastest rate of a joint the gait asks for [rad/s or m/s]: the largest change of a
/// position set point over a thousandth of a cycle, or the largest velocity set point.
fn set_point_rate(p: &RobotParams, mode: MotorMode, group: usize, phase: f64) -> f64 {
    const SAMPLES: usize = 1000;
    let c = &p.controller;
    let period = c.period();
    let at = |k: usize| {
        let t = period * k as f64 / SAMPLES as f64;
        c.set_point(t, mode, group, phase).unwrap_or(0.0)
    };
    (0..SAMPLES)
        .map(|k| match mode {
            MotorMode::Velocity => at(k).abs(),
            MotorMode::Position { .. } => (at(k + 1) - at(k)).abs() * SAMPLES as f64 / period,
            MotorMode::Torque => 0.0,
        })
        .fold(0.0, f64::max)
}

/// The run at `step`: the prediction and the fastest element speed it reached [m/s].
fn run(
    p: &RobotParams,
    medium: &Medium,
    links: &[RftLink],
    step: &Step,
) -> Result<(Prediction, f64), String> {
    let mut at_step = p.clone();
    at_step.integrator.dt = step.dt;
    let mut setup =
        build::robot_world_without_bed(&at_step, medium.surface).map_err(|e| e.to_string())?;
    let fastest = Arc::new(AtomicU64::new(0f64.to_bits()));
    let unjointed = |name: &str| {
        !p.robot
            .joints
            .iter()
            .any(|j| j.child == name || j.parent.as_deref() == Some(name))
    };
    let loads = RftLoads {
        medium: *medium,
        links: setup
            .links
            .iter()
            .zip(links)
            .zip(&p.robot.links)
            .map(|((id, l), spec)| {
                let reach = step::reach(&l.outline);
                (id.0, l.outline.clone(), reach, unjointed(&spec.name))
            })
            .collect(),
        gravity: setup.world.gravity,
        dt: step.dt,
        fastest: Arc::clone(&fastest),
    };
    setup.world.set_step_hook(Some(Box::new(loads)));
    let drive = RobotDrive::on_surface(setup, medium.surface);
    let done: RobotRun = PhasedRun::<RobotDrive>::run_whole(drive, |_| {})
        .map_err(|e| format!("RFT robot run: {e}"))?;
    let v_max = f64::from_bits(fastest.load(Ordering::Relaxed));
    let steps = super::steps_of(p.settle_time, step.dt) + super::steps_of(p.duration, step.dt);
    Ok((prediction_of(&done, steps, step.dt), v_max))
}

/// The run's rows, summary and tables, with NaN in the columns of grain contacts; the
/// summary starts as a DEM run's does, with the grains (0), the steps of both phases and
/// the time they cover.
fn prediction_of(done: &RobotRun, steps: u64, dt: f64) -> Prediction {
    use regolith_testbeds::phased::Finished;
    let columns = RobotRow::COLUMNS.to_vec();
    let grains_only: Vec<usize> = ["contacts", "max_contact_force"]
        .iter()
        .filter_map(|n| columns.iter().position(|c| c == n))
        .collect();
    let rows = done
        .rows()
        .into_iter()
        .map(|mut r| {
            for &k in &grains_only {
                r[k] = f64::NAN;
            }
            r
        })
        .collect();
    let mut summary = vec![
        ("grains", 0.0),
        ("steps", steps as f64),
        ("sim_time", steps as f64 * dt),
    ];
    summary.extend(done.summary());
    Prediction {
        columns,
        rows,
        summary,
        tables: done.tables(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use regolith_engine::JointKind;
    use regolith_testbeds::robot::controller::ControllerKind;
    use regolith_testbeds::robot::description::{JointSpec, LinkSpec, MotorSpec};

    const ZETA: f64 = 2.6e5;
    /// The plate: 4 cm long, 4 mm thick, 10 cm out of plane.
    const LENGTH: f64 = 0.04;
    const WIDTH: f64 = 0.004;

    /// A robot of one link, a horizontal plate of `mass`, on a vertical rail to the world
    /// driven at `speed` [m/s] (None: no rail, the plate free).
    fn plate(mass: f64, speed: Option<f64>) -> RobotParams {
        let shape = Shape::Rect {
            length: LENGTH,
            width: WIDTH,
        };
        on_rail(shape, mass, speed)
    }

    /// A robot of one link of `shape` and `mass` named "plate", on a vertical rail to the
    /// world driven at `speed` [m/s] (None: no rail, the link free).
    fn on_rail(shape: Shape, mass: f64, speed: Option<f64>) -> RobotParams {
        let mut p = regolith_testbeds::robot::two_link_leg();
        p.robot.links = vec![LinkSpec {
            mass: Some(mass),
            ..LinkSpec::new("plate", shape)
        }];
        p.robot.joints = match speed {
            None => Vec::new(),
            Some(_) => vec![JointSpec {
                name: "rail".into(),
                kind: JointKind::Prismatic { axis: [0.0, 1.0] },
                parent: None,
                child: "plate".into(),
                at: [0.0, 0.0],
                limits: None,
                damping: 0.0,
                motor: Some(MotorSpec {
                    mode: MotorMode::Velocity,
                    max_effort: 100.0,
                    group: 0,
                    phase: 0.0,
                }),
            }],
        };
        p.controller.kind = ControllerKind::Constant;
        p.controller.speed = speed.unwrap_or(0.0);
        p.controller.direction = 1.0;
        p.settle_time = 0.05;
        p.duration = 0.4;
        p
    }

    fn column(pred: &Prediction, name: &str) -> usize {
        pred.columns.iter().position(|c| *c == name).unwrap()
    }

    fn predict_plate(p: &RobotParams) -> Prediction {
        predict_at(p, &Map::generic(ZETA), 0.001, None).unwrap()
    }

    /// A plate pushed down at constant speed on a rail carries the RFT force of a horizontal
    /// plate moving down, `zeta |z| A` (Li et al.'s generic map: alpha_z = zeta there), at
    /// the depth `|z|` of its bottom face: the rail's motor holds its weight less that, and
    /// the load equals the weight where the motor's force crosses 0 (`m g / (zeta A)`).
    #[test]
    fn a_plate_pushed_down_on_a_rail_carries_zeta_depth_area() {
        let (mass, speed) = (0.2, -0.02);
        let p = plate(mass, Some(speed));
        let pred = predict_plate(&p);
        let joints = &pred.tables.iter().find(|t| t.0 == "joints.csv").unwrap();
        let effort = joints.1.iter().position(|c| *c == "effort").unwrap();
        let height = column(&pred, "height");
        let area = LENGTH * p.thickness;
        let mut checked = 0;
        for (row, joint) in pred.rows.iter().zip(&joints.2) {
            let depth = 0.5 * WIDTH - row[height];
            if depth < 0.004 {
                continue;
            }
            let expect = mass * 9.81 - ZETA * depth * area;
            let got = joint[effort];
            assert!(
                (got - expect).abs() < 0.01 * ZETA * depth * area,
                "depth {depth}: motor {got} N, expected {expect} N"
            );
            checked += 1;
        }
        assert!(checked > 10, "{checked} rows checked");
        // It went down at the rail's speed, 8 mm over the drive.
        let y = column(&pred, "y");
        let travel = pred.rows.last().unwrap()[y] - pred.rows[0][y];
        assert!((travel - speed * p.duration).abs() < 1e-4, "{travel}");
    }

    /// A custom outline: a wedge (a polygon, tip down) pushed down on a rail carries the sum
    /// over its two faces of `alpha_z(beta, 90 deg)` times their submerged area times the
    /// mean depth, once it is under: `2 alpha_z(theta) L (d_tip - b / 2) t`, faces of length
    /// `L` at `theta` from the horizontal, `b` the wedge's height.
    #[test]
    fn a_polygon_wedge_pushed_down_carries_its_faces_rft_force() {
        let (a, b, mass, speed) = (0.02, 0.01, 0.2, -0.02);
        let mut p = on_rail(
            Shape::Polygon(vec![[-a, 0.0], [a, 0.0], [0.0, -b]]),
            mass,
            Some(speed),
        );
        p.duration = 0.8;
        let map = Map::generic(ZETA);
        let pred = predict_at(&p, &map, 0.001, None).unwrap();
        let joints = &pred.tables.iter().find(|t| t.0 == "joints.csv").unwrap();
        let effort = joints.1.iter().position(|c| *c == "effort").unwrap();
        let height = column(&pred, "height");
        let (face, theta) = (a.hypot(b), b.atan2(a));
        let alpha_z = map.alpha(theta, std::f64::consts::FRAC_PI_2).1;
        let mut checked = 0;
        for (row, joint) in pred.rows.iter().zip(&joints.2) {
            // The centre of mass is b / 3 above the tip.
            let tip = 2.0 * b / 3.0 - row[height];
            if tip < 1.1 * b {
                continue;
            }
            let lift = 2.0 * alpha_z * face * (tip - 0.5 * b) * p.thickness;
            let got = mass * 9.81 - joint[effort];
            assert!(
                (got - lift).abs() < 0.01 * lift,
                "tip {tip}: {got} N, RFT {lift} N"
            );
            checked += 1;
        }
        assert!(checked > 10, "{checked} rows checked");
    }

    /// A free plate let go just above the surface sinks until the medium's work equals the
    /// weight's (RFT only takes energy and resists no rising): `zeta A d^2 / 2 = m g (d + c)`
    /// with `c` the clearance it falls first (about twice the depth where the medium would
    /// carry its weight: a load let go at once, not lowered), at RFT's own step, and
    /// rests there (at its own step too: see the next test).
    #[test]
    fn a_free_plate_let_go_sinks_to_where_the_medium_took_its_fall() {
        let mass = 0.1;
        let mut p = plate(mass, None);
        // The fall is part of the drive, whose deepest sinkage the summary keeps.
        p.settle_time = 0.0;
        // The robot starts `clearance` above the surface with its circles, which reach
        // below the outline's bottom face: the face falls that much farther, and the
        // sinkage (of the lowest circle) is that much deeper than the face's.
        let body = build::link_body(&p, 0, &p.robot.links[0]).unwrap();
        let low = body
            .circles
            .iter()
            .map(|c| c.local[1] - c.radius)
            .fold(f64::INFINITY, f64::min);
        let below = -0.5 * WIDTH - low;
        let c = p.clearance + below;
        let (w, k) = (mass * 9.81, ZETA * LENGTH * p.thickness);
        let expect = (w + (w * w + 2.0 * k * w * c).sqrt()) / k;
        let map = Map::generic(ZETA);
        let own = predict_at(&p, &map, 0.001, None).unwrap();
        let deepest = own.figure("max_sinkage") - below;
        // The lowest circle of a plate tilted by its pitch lies deeper by that much.
        let tilt = 0.5 * LENGTH * own.figure("max_pitch").sin();
        assert!(
            (deepest - expect).abs() < 0.02 * expect + tilt,
            "sinks {deepest} m deep, expected {expect} m"
        );
        let fine = predict_at(&p, &map, 0.001, Some(1e-5)).unwrap();
        let rests = 0.5 * WIDTH - fine.figure("final_height");
        assert!(
            (rests - expect).abs() < 0.02 * expect,
            "rests {rests} m deep, expected {expect} m"
        );
        // Hardly tilted or drifted (at rest its elements take turns to lead by rounding).
        for pred in [&own, &fine] {
            let pitch = pred.figure("max_pitch");
            assert!(pitch < 5e-3, "{pitch}");
            let distance = pred.figure("distance");
            assert!(distance.abs() < 1e-5, "{distance}");
        }
    }

    /// A free plate at rest holds its depth at its own step: the medium gives it only the
    /// load that balances its weight (a yield law), not its whole yield load, which would
    /// throw it up a little every step and make it climb at a rate set by the step.
    #[test]
    fn a_free_plate_at_rest_holds_its_depth_at_its_own_step() {
        let mut p = plate(0.1, None);
        p.settle_time = 0.0;
        let own = predict_plate(&p);
        let dt = own.figure("sim_time") / own.figure("steps");
        assert!(dt > 1e-3, "its own step, {dt} s, is the coarse one");
        let (t, height) = (column(&own, "t"), column(&own, "height"));
        let at = |time: f64| {
            let row = own.rows.iter().find(|r| r[t] >= time - 1e-9).unwrap();
            0.5 * WIDTH - row[height]
        };
        // It has stopped well before 0.1 s (its fall takes a few hundredths of a second).
        let (early, late) = (at(0.1), at(0.4));
        assert!(early > 1e-3, "rests {early} m deep");
        let drift = (late - early).abs();
        assert!(
            drift < 0.01 * early,
            "depth {early} m at 0.1 s, {late} m at 0.4 s"
        );
    }

    /// The hexapod walks forward under RFT, on its legs: the chassis stays above the surface.
    #[test]
    fn the_hexapod_moves_forward_under_rft() {
        let mut p = regolith_testbeds::robot::hexapod();
        p.duration = 1.0;
        let pred = predict_at(&p, &Map::generic(ZETA), p.bed.radius_range().1, None).unwrap();
        let speed = pred.figure("mean_speed");
        assert!(speed > 0.02, "mean speed {speed} m/s");
        let height = column(&pred, "height");
        assert!(pred.rows.iter().all(|r| r[height] > 0.0));
        assert_eq!(pred.figure("cycles"), 1.0);
        let contacts = column(&pred, "contacts");
        assert!(pred.rows.iter().all(|r| r[contacts].is_nan()));
    }

    /// The hexapod at RFT's own step agrees with the same prediction at the DEM's step to
    /// 1% in speed, height, penetration and energy.
    #[test]
    fn own_step_agrees_with_the_dem_step() {
        let mut p = regolith_testbeds::robot::hexapod();
        p.duration = 1.0;
        let (map, h) = (Map::generic(ZETA), p.bed.radius_range().1);
        let own = predict_at(&p, &map, h, None).unwrap();
        let dem = predict_at(&p, &map, h, Some(p.integrator.dt)).unwrap();
        let links = links(&p, h).unwrap();
        let medium = Medium {
            map,
            surface: bed_surface(&p).unwrap(),
            thickness: p.thickness,
        };
        assert!(choose_step(&p, &medium, &links, h).dt > p.integrator.dt);
        for name in ["mean_speed", "final_height", "mean_penetration", "energy"] {
            let e = (own.figure(name) - dem.figure(name)).abs() / dem.figure(name).abs();
            assert!(e < 0.01, "{name}: off by {e}");
        }
    }

    /// A velocity motor steps at the scenario's step (its servo is tuned to it).
    #[test]
    fn a_velocity_motor_keeps_the_scenario_step() {
        let p = plate(0.2, Some(-0.02));
        let h = 0.001;
        let medium = Medium {
            map: Map::generic(ZETA),
            surface: 0.0,
            thickness: p.thickness,
        };
        let step = choose_step(&p, &medium, &links(&p, h).unwrap(), h);
        assert_eq!(step.dt, p.integrator.dt);
        let free = plate(0.2, None);
        let step = choose_step(&free, &medium, &links(&free, h).unwrap(), h);
        assert!(step.dt > 10.0 * p.integrator.dt, "{}", step.dt);
    }
}
