//! What a paused run shows its caller without a call into the run's thread: the bodies'
//! figures and which set points can be changed by a message that needs no answer. A
//! controller called at 1 kHz reads a body and sets a few set points at every pause; each
//! round trip to the worker costs a thread hand-over (tens of microseconds on a busy
//! machine), so the worker takes this view as it pauses and after every request it serves.

use regolith_engine::bodies::Body;
use regolith_engine::World;

/// A body's pose, twist and wrench at a pause (the figures of Python's `Sim.body`).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyView {
    /// The body's name.
    pub name: String,
    /// Centre of mass \[m\].
    pub pos: [f64; 2],
    /// Angle \[rad\].
    pub angle: f64,
    /// Velocity \[m/s\].
    pub vel: [f64; 2],
    /// Angular velocity \[rad/s\].
    pub omega: f64,
    /// Contact force of the last step \[N\].
    pub force: [f64; 2],
    /// Contact torque of the last step \[N m\].
    pub torque: f64,
    /// Force applied by a drive or from outside \[N\].
    pub applied_force: [f64; 2],
    /// Torque applied by a drive or from outside \[N m\].
    pub applied_torque: f64,
    /// Mass \[kg\].
    pub mass: f64,
    /// Moment of inertia \[kg m^2\].
    pub inertia: f64,
}

impl BodyView {
    /// The figures of `b` (not its circles: a copy of those would cost as much as the rest).
    pub fn of(b: &Body) -> BodyView {
        BodyView {
            name: b.name.clone(),
            pos: b.pos,
            angle: b.angle,
            vel: b.vel,
            omega: b.omega,
            force: b.contact_force,
            torque: b.contact_torque,
            applied_force: b.applied_force,
            applied_torque: b.applied_torque,
            mass: b.mass,
            inertia: b.inertia,
        }
    }
}

/// The world as its caller may see it while the run is paused.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct View {
    /// Every body, in the world's order.
    pub bodies: Vec<BodyView>,
    /// The set points that are the target of a motorised joint and of no drive: setting one
    /// to a finite value cannot fail, so it needs no answer ([`World::set_point`]).
    pub joint_points: Vec<&'static str>,
}

impl View {
    /// The view of `w` now.
    pub(crate) fn of(w: &World) -> View {
        let bodies = w.bodies.iter().map(BodyView::of).collect();
        // `set_points` lists the drives' set points, then every motorised joint's name; a
        // drive's wins over a joint of the same name.
        let all = w.set_points();
        let motors = w.joints().iter().filter(|j| j.motor.is_some()).count();
        let (drives, joints) = all.split_at(all.len().saturating_sub(motors));
        let joint_points = joints
            .iter()
            .filter(|n| !drives.contains(n))
            .copied()
            .collect();
        View {
            bodies,
            joint_points,
        }
    }

    /// Body `name`.
    pub fn body(&self, name: &str) -> Option<&BodyView> {
        self.bodies.iter().find(|b| b.name == name)
    }
}
