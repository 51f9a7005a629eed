//! Joints between bodies (ARCHITECTURE.md "Joints and multibody trees"): revolute, prismatic
//! and weld joints with optional limits and motors. Bodies joined into a tree are advanced
//! together in reduced (joint) coordinates by the multibody step, so joints cannot drift apart;
//! bodies in no joint are advanced as before. A jointed body must be free (no pivot, no
//! prescribed motion; its `motion` is not read): to fix or slide a base, joint it to the world.
//!
//! A pendulum: a bar hung 0.5 m below a pivot on the world, released with a swing speed.
//!
//! ```
//! use regolith_engine::{Body, BodyCircle, Damping, Friction, Integrator, Joint, JointKind};
//! use regolith_engine::{Linear, Material, Model, Rolling, World, WorldConfig};
//!
//! let material = Material {
//!     pairs: None,
//!     model: Model::Linear(Linear { kn: 1e4, kt: 500.0, damping: Damping::absolute(8.97, 2.01) }),
//!     friction: Friction { grain: 0.5, wall: 0.5, body: 0.5 },
//!     rolling: Rolling::NONE,
//! };
//! let mut world = World::new(WorldConfig {
//!     dt: 1e-4,
//!     gravity: [0.0, -9.81],
//!     material,
//!     integrator: Integrator::SymplecticEuler,
//!     skin: None,
//! });
//! let circle = vec![BodyCircle { local: [0.0, 0.0], radius: 0.01 }];
//! let bar = world.add_body(Body::new("bar", [0.0, -0.5], 1.0, 0.01, circle));
//! world.bodies[bar.0].omega = 1.0;
//! // The joint point: the world's origin, 0.5 m above the bar's centre in its own frame.
//! let pivot = Joint::new("pivot", None, bar, JointKind::Revolute, [0.0, 0.0], [0.0, 0.5]);
//! let id = world.add_joint(pivot).unwrap();
//! world.run(1000).unwrap();
//! let s = world.joint_state(id);
//! let b = &world.bodies[bar.0];
//! // The bar stays on the pivot: its centre is 0.5 m from it, at the joint angle.
//! assert!((b.pos[0].hypot(b.pos[1]) - 0.5).abs() < 1e-12);
//! assert!((b.angle - s.position).abs() < 1e-15);
//! ```

mod dynamics;
mod kinematics;
mod linalg;
mod motor;
mod state;
mod step;
mod tree;
mod validate;

use crate::bodies::{Body, BodyId};
use kinematics::rotate;

/// A joint between a parent (another body, or the world when `None`) and a child body. The
/// joint coordinate is 0 at the pose the bodies have when the joint is added.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Unique name; used in set points, columns and errors (`joints.<name>.<field>`).
    pub name: String,
    /// The parent body; `None`: the world (a fixed anchor).
    pub parent: Option<BodyId>,
    /// The child body.
    pub child: BodyId,
    /// Revolute, prismatic or weld.
    pub kind: JointKind,
    /// Joint point in the parent's body frame (about its centre of mass), or in world
    /// coordinates when `parent` is `None` [m].
    pub anchor_parent: [f64; 2],
    /// Joint point in the child's body frame (about its centre of mass) [m]. At the pose as
    /// built it must meet `anchor_parent` (within 1e-6 m); the child is placed exactly on it.
    pub anchor_child: [f64; 2],
    /// `[lower, upper]` of the joint coordinate [rad or m]; 0 (the pose as built) must lie
    /// within.
    pub limits: Option<[f64; 2]>,
    /// A motor driving the joint coordinate (revolute and prismatic joints only).
    pub motor: Option<Motor>,
    /// Viscous joint damping [N m s/rad or N s/m], 0 by default.
    pub damping: f64,
}

impl Joint {
    /// A joint of `kind` with no limits, motor or damping.
    pub fn new(
        name: &str,
        parent: Option<BodyId>,
        child: BodyId,
        kind: JointKind,
        anchor_parent: [f64; 2],
        anchor_child: [f64; 2],
    ) -> Self {
        Joint {
            name: name.to_string(),
            parent,
            child,
            kind,
            anchor_parent,
            anchor_child,
            limits: None,
            motor: None,
            damping: 0.0,
        }
    }
}

/// What a joint lets the child do relative to the parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Turning about the joint point; coordinate: child angle minus parent angle, from the
    /// pose as built [rad].
    Revolute,
    /// Sliding along `axis` (in the parent frame; normalised when added) without turning;
    /// coordinate: displacement of the child's joint point along the axis [m].
    Prismatic {
        /// Direction of sliding in the parent's body frame (world frame for the world).
        axis: [f64; 2],
    },
    /// Rigidly fixed: the two bodies move as one (no coordinate).
    Weld,
}

/// A motor on a revolute or prismatic joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motor {
    /// How the set point is used.
    pub mode: MotorMode,
    /// |torque| (revolute) or |force| (prismatic) the motor can give [N m or N].
    pub max_effort: f64,
}

/// How a motor uses its set point ([`crate::World::set_motor_target`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MotorMode {
    /// Holds the joint speed at the set point [rad/s or m/s] (a stiff servo on the integral of
    /// the speed, effort clamped to `max_effort`).
    Velocity,
    /// PD on the joint coordinate towards the set point: effort = kp (target - q) - kd qdot,
    /// clamped to `max_effort`.
    Position {
        /// Stiffness [N m/rad or N/m].
        kp: f64,
        /// Damping [N m s/rad or N s/m].
        kd: f64,
    },
    /// Applies the set point as the effort [N m or N] (clamped to `max_effort`).
    Torque,
}

/// Identity of a joint in the world (the order it was added).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct JointId(pub usize);

/// Live state of one joint (after the last step).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointState {
    /// Joint coordinate [rad or m].
    pub position: f64,
    /// Joint speed [rad/s or m/s].
    pub velocity: f64,
    /// Motor torque/force applied over the last step [N m or N].
    pub effort: f64,
    /// Force from the parent on the child through the joint over the last step, world frame
    /// [N] (constraint force, plus the motor, damping and limit force along a prismatic axis).
    pub reaction: [f64; 2],
    /// Motor power, effort * velocity [W].
    pub power: f64,
}

/// Per joint: its coordinate, constants fixed when it was added and its motor state.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct JointRt {
    /// Joint coordinate [rad or m].
    pub q: f64,
    /// Joint speed [rad/s or m/s].
    pub qd: f64,
    /// Child angle minus parent angle at the pose as built [rad].
    pub theta0: f64,
    /// Unit prismatic axis in the parent frame (zero for other joints).
    pub axis: [f64; 2],
    /// Motor set point.
    pub target: f64,
    /// The velocity servo's reference coordinate (the integral of its target speed).
    pub servo_ref: f64,
    /// What the last step reported.
    pub state: JointState,
    /// Work done over the last step on the joint coordinate by the motor and by the joint's
    /// damping and limits [J] (read by the energy budget in the same step; not in states).
    pub work: [f64; 2],
}

/// The joints of a world, the trees they make and their live state.
#[derive(Clone, Debug, Default)]
pub(crate) struct Multibody {
    /// Joints in the order they were added.
    pub(crate) list: Vec<Joint>,
    /// Live state per joint.
    pub(crate) rt: Vec<JointRt>,
    /// The trees, rebuilt when a joint is added.
    trees: Vec<tree::Tree>,
    /// Per body, the tree it is in (empty: no joints).
    in_tree: Vec<Option<usize>>,
}

impl Multibody {
    /// Whether body `k` is advanced by the multibody step (not by `Body::advance`).
    pub(crate) fn moves(&self, k: usize) -> bool {
        self.in_tree.get(k).is_some_and(|t| t.is_some())
    }

    /// Advances every tree by `dt` (serially, in tree order).
    pub(crate) fn step(
        &mut self,
        bodies: &mut [Body],
        gravity: [f64; 2],
        dt: f64,
    ) -> Result<(), String> {
        for t in &self.trees {
            step::step_tree(t, &self.list, &mut self.rt, bodies, gravity, dt)?;
        }
        Ok(())
    }

    /// Places the bodies of tree `t` from its coordinates.
    fn snap(&self, t: usize, bodies: &mut [Body]) {
        let tree = &self.trees[t];
        let (q, qd) = step::gather(tree, &self.rt, bodies);
        let frames = kinematics::forward(tree, &self.list, &self.rt, &q, &qd);
        kinematics::place(tree, &frames, bodies);
    }

    /// The joint named `name` that has a motor.
    fn motor_named(&self, name: &str) -> Option<usize> {
        self.list
            .iter()
            .position(|j| j.motor.is_some() && j.name == name)
    }
}

/// The runtime constants and initial speed of a new joint from the bodies' pose as built.
fn initial_rt(j: &Joint, bodies: &[Body]) -> Result<JointRt, crate::ParamError> {
    let child = &bodies[j.child.0];
    let (p_pos, p_angle, p_vel, p_omega) = match j.parent {
        None => ([0.0; 2], 0.0, [0.0; 2], 0.0),
        Some(p) => {
            let b = &bodies[p.0];
            (b.pos, b.angle, b.vel, b.omega)
        }
    };
    // The world is a parent at rest at the origin, so its anchor is in world coordinates.
    let ro = rotate(p_angle, j.anchor_parent);
    let o = [p_pos[0] + ro[0], p_pos[1] + ro[1]];
    let rc = rotate(child.angle, j.anchor_child);
    let oc = [child.pos[0] + rc[0], child.pos[1] + rc[1]];
    let gap = (oc[0] - o[0]).hypot(oc[1] - o[1]);
    if gap.is_nan() || gap > validate::ANCHOR_TOLERANCE {
        return Err(crate::ParamError::new(
            &format!("joints.{}.anchor_child", j.name),
            format!(
                "{:?} (its point is {gap:.3e} m from the parent's anchor)",
                j.anchor_child
            ),
            format!(
                "a point that meets the parent's anchor within {:e} m at the pose as built",
                validate::ANCHOR_TOLERANCE
            ),
        ));
    }
    let mut rt = JointRt {
        theta0: child.angle - p_angle,
        ..JointRt::default()
    };
    match j.kind {
        JointKind::Revolute => rt.qd = child.omega - p_omega,
        JointKind::Prismatic { axis } => {
            let len = axis[0].hypot(axis[1]);
            rt.axis = [axis[0] / len, axis[1] / len];
            let e = rotate(p_angle, rt.axis);
            let v_child = [
                child.vel[0] - child.omega * rc[1],
                child.vel[1] + child.omega * rc[0],
            ];
            let v_parent = [p_vel[0] - p_omega * ro[1], p_vel[1] + p_omega * ro[0]];
            rt.qd = (v_child[0] - v_parent[0]) * e[0] + (v_child[1] - v_parent[1]) * e[1];
        }
        JointKind::Weld => {}
    }
    rt.state.velocity = rt.qd;
    Ok(rt)
}

/// Names of motorised joints as `'static` set-point names (each distinct name is kept once
/// for the life of the program, as the set-point API hands out `&'static str`).
fn intern(name: &str) -> &'static str {
    static NAMES: std::sync::Mutex<Vec<&'static str>> = std::sync::Mutex::new(Vec::new());
    let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(n) = names.iter().find(|n| **n == name) {
        return n;
    }
    let n: &'static str = Box::leak(name.to_string().into_boxed_str());
    names.push(n);
    n
}

impl crate::World {
    /// Adds a joint; the bodies must already be in the world, at the pose where the joint
    /// coordinate is 0, with the two anchor points meeting. The child is placed exactly on the
    /// joint and takes its velocity from its tree (the root's velocity, and for a revolute or
    /// prismatic joint the relative speed the bodies had). Errors ([`crate::ParamError`]
    /// naming `joints.<name>.<field>`): unknown body, a child with two parents, a loop, a body
    /// in two trees, a jointed body without positive mass and inertia or not free, limits with
    /// lower > upper or the initial coordinate outside them, non-finite anchors or anchors
    /// that do not meet, a zero prismatic axis, a motor or limits on a weld.
    pub fn add_joint(&mut self, j: Joint) -> Result<JointId, crate::ParamError> {
        validate::check(&j, &self.bodies, &self.multibody.list)?;
        let rt = initial_rt(&j, &self.bodies)?;
        let mb = &mut self.multibody;
        let child = j.child.0;
        mb.list.push(j);
        mb.rt.push(rt);
        (mb.trees, mb.in_tree) = tree::build(&mb.list, self.bodies.len());
        if let Some(t) = mb.in_tree[child] {
            mb.snap(t, &mut self.bodies);
        }
        let id = JointId(mb.list.len() - 1);
        self.place_body_circles();
        Ok(id)
    }

    /// The joints, in the order they were added.
    pub fn joints(&self) -> &[Joint] {
        &self.multibody.list
    }

    /// Live state of joint `id` (panics if `id` is not a joint of this world).
    pub fn joint_state(&self, id: JointId) -> JointState {
        self.multibody.rt[id.0].state
    }

    /// Motor set point of a joint (velocity, position target or torque, by mode), from the
    /// next step on (panics if `id` is not a joint of this world).
    pub fn set_motor_target(&mut self, id: JointId, value: f64) {
        self.multibody.rt[id.0].target = value;
    }

    /// Work done over the last step by all motors and by the joints' damping and limits [J].
    pub(crate) fn joint_work(&self) -> [f64; 2] {
        self.multibody
            .rt
            .iter()
            .fold([0.0; 2], |a, rt| [a[0] + rt.work[0], a[1] + rt.work[1]])
    }

    /// The motor set point of joint `id`.
    pub fn motor_target(&self, id: JointId) -> f64 {
        self.multibody.rt[id.0].target
    }

    /// The names of the motorised joints, as set points.
    pub(crate) fn joint_set_points(&self) -> Vec<&'static str> {
        let mb = &self.multibody;
        mb.list
            .iter()
            .filter(|j| j.motor.is_some())
            .map(|j| intern(&j.name))
            .collect()
    }

    /// Sets the motor target of the motorised joint `name`; `None`: there is none.
    pub(crate) fn set_joint_point(&mut self, name: &str, value: f64) -> Option<Result<(), String>> {
        let k = self.multibody.motor_named(name)?;
        if !value.is_finite() {
            return Some(Err(format!(
                "set point `{name}` = {value}: allowed a finite number"
            )));
        }
        self.multibody.rt[k].target = value;
        Some(Ok(()))
    }

    /// The motor target of the motorised joint `name`.
    pub(crate) fn joint_point_value(&self, name: &str) -> Option<f64> {
        self.multibody
            .motor_named(name)
            .map(|k| self.multibody.rt[k].target)
    }
}
