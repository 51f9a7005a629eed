//! The robot test bed (issue 32): links joined by driven joints (regolith-engine `joints`)
//! standing on a bed of the seed's soil (Table 3.2 grains, hexagonal, square or poured), the
//! chassis (the first link) free in x, y and rotation, the motors driven by a gait
//! ([`controller`]) or by the caller's set points.
//!
//! Phases ([`crate::phased`]): the bed and the robot settle together (the robot built
//! `robot.clearance` above the bed's top, its motors holding their start pose), then the drive
//! phase: before every step each motor gets the gait's set point. Rows of `timeseries.csv`
//! ([`metrics::RobotRow`]), `joints.csv` ([`metrics::JointRow`]) and `legs.csv`
//! ([`metrics::LegRow`], one row per leg and gait cycle).

pub mod build;
pub mod controller;
pub mod description;
pub mod metrics;
pub mod run;

use crate::outline::Shape;
use crate::params::{self, IntegratorKind, ParamError};
use crate::shapes::Packing;
use crate::wheel::{BedParams, WheelMaterial};
use controller::{ControllerKind, ControllerParams};
use description::{JointSpec, LinkSpec, MotorSpec, RobotSpec};
use regolith_engine::{JointKind, MotorMode};

/// Everything a robot run needs; `Default` is the `hexapod` built-in.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotParams {
    /// `integrator` and `dt` [s] (1e-4, Table 3.2).
    pub integrator: crate::material::IntegratorParams,
    /// `settle_time`: the bed and the standing robot settle [s].
    pub settle_time: f64,
    /// `duration` of the drive phase [s].
    pub duration: f64,
    /// `thickness` out of plane of grains and links [m] (0.1).
    pub thickness: f64,
    /// `output.interval` between rows [s].
    pub output_interval: f64,
    /// `bed.*` (the wheel's keys: length, depth, radius, packing, seed).
    pub bed: BedParams,
    /// `material.*` (Table 3.2) and `walls.friction`.
    pub material: WheelMaterial,
    /// `robot.friction`: grain-link friction.
    pub friction: f64,
    /// `[material.pair.<pair>]` tables (`grain_body`: grains and the robot's links).
    pub pairs: crate::pair_materials::PairOverrides,
    /// `robot.x`: where the robot frame's origin is placed along the bed [m].
    pub x: f64,
    /// `robot.clearance` between the robot's lowest point and the bed's top at the start [m].
    pub clearance: f64,
    /// `robot.density` of links that give neither density nor mass [kg/m^3].
    pub density: f64,
    /// `robot.circle_radius`: largest lining circle of links that give none [m]; `None`: the
    /// bed's grain radius.
    pub circle_radius: Option<f64>,
    /// `controller.*`.
    pub controller: ControllerParams,
    /// `links` and `joints`.
    pub robot: RobotSpec,
}

impl Default for RobotParams {
    fn default() -> Self {
        hexapod()
    }
}

/// The defaults every built-in shares: Table 3.2 soil in a bed `bed` = [length, depth].
fn base(robot: RobotSpec, controller: ControllerParams, bed: [f64; 2], x: f64) -> RobotParams {
    RobotParams {
        integrator: crate::material::IntegratorParams {
            kind: IntegratorKind::SYMPLECTIC_EULER,
            dt: 1e-4,
        },
        settle_time: 0.2,
        duration: 2.0,
        thickness: 0.1,
        output_interval: 0.01,
        bed: BedParams {
            length: bed[0],
            depth: bed[1],
            ..BedParams::default()
        },
        material: WheelMaterial::default(),
        friction: 0.5,
        pairs: Default::default(),
        x,
        clearance: 1e-3,
        density: 1000.0,
        circle_radius: None,
        controller,
        robot,
    }
}

fn revolute(
    name: &str,
    parent: &str,
    child: &str,
    at: [f64; 2],
    motor: Option<MotorSpec>,
) -> JointSpec {
    JointSpec {
        name: name.into(),
        kind: JointKind::Revolute,
        parent: Some(parent.into()),
        child: child.into(),
        at,
        limits: None,
        damping: 0.0,
        motor,
    }
}

fn pd_motor(kp: f64, kd: f64, max_effort: f64, group: usize, phase: f64) -> Option<MotorSpec> {
    Some(MotorSpec {
        mode: MotorMode::Position { kp, kd },
        max_effort,
        group,
        phase,
    })
}

/// A rectangular link of `mass` centred at `position`.
fn rect(name: &str, length: f64, width: f64, position: [f64; 2], mass: Option<f64>) -> LinkSpec {
    LinkSpec {
        position,
        mass,
        ..LinkSpec::new(name, Shape::Rect { length, width })
    }
}

/// Hip of the `hexapod`'s front leg, on an outrigger beyond the chassis end (x = 0.1) [m]:
/// a C-leg sweeps a circle of twice its radius (6 cm) about its hip, which must stay clear of
/// the chassis. In the one grain layer of a 2D model, a leg turning through its body traps
/// grains between the two and stalls at its torque limit (a 3D leg turns beside the body).
const HIP: f64 = 0.17;

/// `hexapod`: a sagittal-plane RHex (after the 2D models of SandBot): a 0.2 m chassis of
/// 1 kg and two C-legs of 3 cm radius, one per tripod, on outriggers at its front and rear
/// ([`HIP`]), on the alternating-tripod clock at 1 Hz (the front leg starts down, the rear one
/// up), on a bed 8 cm deep (deeper than the legs reach).
pub fn hexapod() -> RobotParams {
    let leg = |name: &str, x: f64, angle: f64| LinkSpec {
        position: [x, 0.0],
        angle,
        ..LinkSpec::new(
            name,
            Shape::CLeg {
                radius: 0.03,
                width: 0.008,
                sweep: std::f64::consts::PI,
            },
        )
    };
    let robot = RobotSpec {
        links: vec![
            rect("chassis", 0.2, 0.03, [0.0, 0.0], Some(1.0)),
            leg("front_leg", HIP, 0.0),
            // Tripod 1 starts half a turn from tripod 0, its leg up.
            leg("rear_leg", -HIP, -std::f64::consts::PI),
        ],
        joints: vec![
            revolute(
                "front_hip",
                "chassis",
                "front_leg",
                [HIP, 0.0],
                pd_motor(20.0, 0.2, 10.0, 0, 0.0),
            ),
            revolute(
                "rear_hip",
                "chassis",
                "rear_leg",
                [-HIP, 0.0],
                pd_motor(20.0, 0.2, 10.0, 1, 0.0),
            ),
        ],
    };
    let controller = ControllerParams {
        frequency: 1.0,
        stance_angle: 0.6,
        ..ControllerParams::default()
    };
    base(robot, controller, [0.7, 0.08], 0.23)
}

/// `wheel_leg`: the seed's lugged wheel (Table 3.3: R = 0.1 m, 18 lugs, 0.5 kg) driven at
/// 2 rad/s at the front of a 0.3 m, 1 kg chassis, a second, idle lugged wheel at its rear:
/// a two-wheeled rover of 2 kg under its own weight.
pub fn wheel_leg() -> RobotParams {
    let w = crate::wheel::WheelSpec::default();
    let wheel = |name: &str, x: f64| LinkSpec {
        position: [x, 0.0],
        mass: Some(w.mass),
        inertia: Some(w.inertia()),
        ..LinkSpec::new(
            name,
            Shape::Wheel {
                radius: w.radius,
                lugs: w.lugs as usize,
                lug_length: w.lug_length,
                lug_width: w.lug_width,
            },
        )
    };
    let motor = Some(MotorSpec {
        mode: MotorMode::Velocity,
        max_effort: 5.0,
        group: 0,
        phase: 0.0,
    });
    let robot = RobotSpec {
        links: vec![
            rect("chassis", 0.3, 0.03, [0.0, 0.0], Some(1.0)),
            wheel("front_wheel", 0.15),
            wheel("rear_wheel", -0.15),
        ],
        joints: vec![
            revolute("front_axle", "chassis", "front_wheel", [0.15, 0.0], motor),
            revolute("rear_axle", "chassis", "rear_wheel", [-0.15, 0.0], None),
        ],
    };
    let controller = ControllerParams {
        kind: ControllerKind::Constant,
        frequency: 2.0,
        speed: 2.0,
        ..ControllerParams::default()
    };
    base(robot, controller, [0.8, 0.04], 0.3)
}

/// `two_link_leg`: a 1 kg body sliding on a vertical rail (a prismatic joint to the world),
/// a thigh and a shin of 8 cm below it, hip and knee on PD motors swinging sinusoidally at
/// 2 Hz, the knee a quarter cycle behind.
pub fn two_link_leg() -> RobotParams {
    let robot = RobotSpec {
        links: vec![
            rect("body", 0.1, 0.03, [0.0, 0.0], Some(1.0)),
            rect("thigh", 0.01, 0.08, [0.0, -0.04], None),
            rect("shin", 0.01, 0.08, [0.0, -0.12], None),
        ],
        joints: vec![
            JointSpec {
                name: "rail".into(),
                kind: JointKind::Prismatic { axis: [0.0, 1.0] },
                parent: None,
                child: "body".into(),
                at: [0.0, 0.0],
                limits: None,
                damping: 0.0,
                motor: None,
            },
            revolute(
                "hip",
                "body",
                "thigh",
                [0.0, 0.0],
                pd_motor(20.0, 0.2, 5.0, 0, 0.0),
            ),
            revolute(
                "knee",
                "thigh",
                "shin",
                [0.0, -0.08],
                pd_motor(20.0, 0.2, 5.0, 0, 0.25),
            ),
        ],
    };
    let controller = ControllerParams {
        kind: ControllerKind::Sinusoid,
        frequency: 2.0,
        amplitude: 0.5,
        direction: 1.0,
        ..ControllerParams::default()
    };
    base(robot, controller, [0.3, 0.06], 0.15)
}

impl RobotParams {
    /// Mass of a grain of radius `r` [kg].
    pub fn grain_mass(&self, r: f64) -> f64 {
        self.material.density * std::f64::consts::PI * r * r * self.thickness
    }

    /// Largest lining circle of link `l` [m].
    pub fn circle_radius_of(&self, l: &LinkSpec) -> f64 {
        l.circle_radius
            .or(self.circle_radius)
            .unwrap_or_else(|| self.bed.radius_range().1)
    }

    /// The driven joints' motor modes with the key of each (controller checks).
    fn motor_modes(&self) -> Vec<(String, MotorMode)> {
        let j = &self.robot.joints;
        (0..j.len())
            .filter_map(|k| {
                j[k].motor
                    .map(|m| (format!("joints[{k}].motor.mode"), m.mode))
            })
            .collect()
    }

    /// Checks every key that needs no world (the build checks overlaps and the bed's fit).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.integrator.validate()?;
        params::non_negative("settle_time", self.settle_time)?;
        params::positive("duration", self.duration)?;
        params::positive("thickness", self.thickness)?;
        params::positive("output.interval", self.output_interval)?;
        params::positive("bed.length", self.bed.length)?;
        params::positive("bed.depth", self.bed.depth)?;
        params::positive("bed.radius", self.bed.radius)?;
        let (rmin, rmax) = self.bed.radius_range();
        if !(rmin > 0.0 && rmin <= rmax) {
            return Err(ParamError::new(
                "bed.radius_min",
                rmin,
                format!("allowed: 0 < radius_min <= radius_max = {rmax}"),
            ));
        }
        if 2.0 * rmax > self.bed.depth.min(self.bed.length) {
            return Err(ParamError::new(
                "bed.radius",
                rmax,
                "a grain must fit the bed: allowed <= half of bed.depth and bed.length",
            ));
        }
        let count = self.bed.length * self.bed.depth / (3f64.sqrt() * 2.0 * rmin * rmin);
        params::grain_budget("bed.length", self.bed.length, count, "the bed")?;
        let m = &self.material;
        params::positive("material.density", m.density)?;
        params::positive("material.kn", m.kn)?;
        params::non_negative("material.kt", m.kt)?;
        params::non_negative("material.cn", m.cn)?;
        params::non_negative("material.ct", m.ct)?;
        params::non_negative("material.friction", m.friction)?;
        params::non_negative("walls.friction", m.wall_friction)?;
        params::non_negative("robot.friction", self.friction)?;
        params::finite("robot.x", self.x)?;
        params::non_negative("robot.clearance", self.clearance)?;
        params::positive("robot.density", self.density)?;
        if let Some(r) = self.circle_radius {
            params::positive("robot.circle_radius", r)?;
        }
        self.robot.validate()?;
        self.controller.validate(&self.motor_modes())
    }

    /// Whether the packing pours (random placement, then settling).
    pub fn poured(&self) -> bool {
        self.bed.packing == Packing::Random
    }
}
