//! Rigid bodies built from circles (a clump): wheels, bars, projectiles and walls made of
//! circles. A body's circles are elements of [`crate::grains::Grains`] that are never
//! integrated on their own: the force stage sums their forces and torques about the body's
//! centre of mass, the body is integrated, then its circles are placed from its pose.

/// Identity of a body in the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BodyId(pub usize);

/// A velocity prescribed against time by a table, interpolated linearly, held constant
/// outside its range.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// (time [s], value) points in increasing time.
    pub points: Vec<(f64, f64)>,
}

impl Schedule {
    /// A constant value.
    pub fn constant(v: f64) -> Self {
        Schedule {
            points: vec![(0.0, v)],
        }
    }

    /// Value at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        let p = &self.points;
        if p.is_empty() {
            return 0.0;
        }
        if t <= p[0].0 {
            return p[0].1;
        }
        for w in p.windows(2) {
            if t <= w[1].0 {
                let (t0, v0) = w[0];
                let (t1, v1) = w[1];
                let s = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
                return v0 + s * (v1 - v0);
            }
        }
        p[p.len() - 1].1
    }
}

/// How one degree of freedom (x, y or rotation) of a body moves.
#[derive(Clone, Debug, PartialEq)]
pub enum Dof {
    /// Moves under forces (Newton-Euler, seed Eq. 3.1-3.3).
    Free,
    /// Velocity follows the schedule; the force/torque needed is recorded as the reaction.
    Prescribed(Schedule),
}

impl Dof {
    /// A fixed degree of freedom (zero prescribed velocity).
    pub fn fixed() -> Self {
        Dof::Prescribed(Schedule::constant(0.0))
    }
}

/// One circle of a body, in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyCircle {
    /// Centre relative to the body's centre of mass, in the body frame [m].
    pub local: [f64; 2],
    /// Radius [m].
    pub radius: f64,
}

/// A rigid body.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Name used in outputs.
    pub name: String,
    /// Centre of mass [m].
    pub pos: [f64; 2],
    /// Orientation [rad].
    pub angle: f64,
    /// Velocity of the centre of mass [m/s].
    pub vel: [f64; 2],
    /// Angular velocity [rad/s].
    pub omega: f64,
    /// Mass [kg].
    pub mass: f64,
    /// Moment of inertia about the centre of mass [kg m^2].
    pub inertia: f64,
    /// Circles in the body frame.
    pub circles: Vec<BodyCircle>,
    /// Motion of x, y and rotation.
    pub motion: [Dof; 3],
    /// Whether gravity acts on the body (a wheel carries its load W instead, Eq. 3.2).
    pub gravity: bool,
    /// External force besides contacts and gravity (load W, traction load T_l) [N].
    pub applied_force: [f64; 2],
    /// External torque (drive input) [N m].
    pub applied_torque: f64,
    /// Sum of contact forces on the body in the last force evaluation [N].
    pub contact_force: [f64; 2],
    /// Sum of contact torques about the centre of mass in the last force evaluation [N m].
    pub contact_torque: f64,
    /// Sum of the positive x components of the contact forces on its circles [N]
    /// (gross traction, seed Eq. 3.6).
    pub contact_force_x_positive: f64,
    /// Class of its circles (wall circles use the wall friction).
    pub class: crate::grains::ElementClass,
    /// Index of its first circle in the element arrays.
    pub(crate) first_element: usize,
}

impl Body {
    /// A free body at `pos` made of `circles` (body frame, about the centre of mass).
    pub fn new(
        name: &str,
        pos: [f64; 2],
        mass: f64,
        inertia: f64,
        circles: Vec<BodyCircle>,
    ) -> Self {
        Body {
            name: name.to_string(),
            pos,
            angle: 0.0,
            vel: [0.0; 2],
            omega: 0.0,
            mass,
            inertia,
            circles,
            motion: [Dof::Free, Dof::Free, Dof::Free],
            gravity: true,
            applied_force: [0.0; 2],
            applied_torque: 0.0,
            contact_force: [0.0; 2],
            contact_torque: 0.0,
            contact_force_x_positive: 0.0,
            class: crate::grains::ElementClass::Body,
            first_element: 0,
        }
    }

    /// Makes every degree of freedom fixed.
    pub fn fixed(mut self) -> Self {
        self.motion = [Dof::fixed(), Dof::fixed(), Dof::fixed()];
        self
    }

    /// True when no degree of freedom is free (its circles act like an infinitely heavy wall).
    pub fn is_kinematic(&self) -> bool {
        self.motion.iter().all(|d| matches!(d, Dof::Prescribed(_)))
    }

    /// World position of circle `k`.
    pub fn circle_world(&self, k: usize) -> [f64; 2] {
        let (s, c) = self.angle.sin_cos();
        let l = self.circles[k].local;
        [
            self.pos[0] + c * l[0] - s * l[1],
            self.pos[1] + s * l[0] + c * l[1],
        ]
    }

    /// Range of this body's circles in the element arrays.
    pub fn elements(&self) -> std::ops::Range<usize> {
        self.first_element..self.first_element + self.circles.len()
    }

    /// Advances the body by `dt` with semi-implicit Euler, given gravity `g`. A prescribed
    /// degree of freedom takes its velocity at the end of the step.
    pub(crate) fn advance(&mut self, t_end: f64, dt: f64, g: [f64; 2]) {
        let gscale = if self.gravity { 1.0 } else { 0.0 };
        for (axis, dof) in self.motion[..2].iter().enumerate() {
            match dof {
                Dof::Free => {
                    let f = self.contact_force[axis]
                        + self.applied_force[axis]
                        + gscale * self.mass * g[axis];
                    self.vel[axis] += f / self.mass * dt;
                }
                Dof::Prescribed(s) => self.vel[axis] = s.at(t_end),
            }
            self.pos[axis] += self.vel[axis] * dt;
        }
        match &self.motion[2] {
            Dof::Free => {
                self.omega += (self.contact_torque + self.applied_torque) / self.inertia * dt;
            }
            Dof::Prescribed(s) => self.omega = s.at(t_end),
        }
        self.angle += self.omega * dt;
    }
}
