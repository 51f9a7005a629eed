//! One step of a tree: classic RK4 on (q, qdot) with the external loads (contacts, applied
//! loads, gravity) held over the step and the joint efforts evaluated at every stage; then
//! the bodies take their poses and velocities from the new coordinates.

use super::dynamics::{self, Solved};
use super::kinematics;
use super::motor::{self, Gains};
use super::tree::Tree;
use super::{Joint, JointRt};
use crate::bodies::Body;

/// The loads of one tree, held over a step, and the gains of its coordinates.
struct Loads<'a> {
    tree: &'a Tree,
    joints: &'a [Joint],
    bodies: &'a [Body],
    /// Per link: force x, y and torque about the centre of mass.
    loads: Vec<[f64; 3]>,
    /// Per link: gains of its coordinate.
    gains: Vec<Gains>,
}

/// Rate of change of (q, qd) at `s` seconds into the step, with per link the joint reaction,
/// the motor effort and the total effort on its coordinate (motor, damping, limits).
struct Rate {
    qd: Vec<f64>,
    solved: Solved,
    effort: Vec<f64>,
    total: Vec<f64>,
}

impl Loads<'_> {
    fn rate(&self, rt: &[JointRt], q: &[f64], qd: &[f64], s: f64) -> Result<Rate, String> {
        let tree = self.tree;
        let frames = kinematics::forward(tree, self.joints, rt, q, qd);
        let mut tau = vec![0.0; tree.n];
        let mut effort = vec![0.0; tree.links.len()];
        let mut total = vec![0.0; tree.links.len()];
        for (i, link) in tree.links.iter().enumerate() {
            if let (Some(k), Some(c)) = (link.joint, link.coord) {
                let [all, m] =
                    motor::joint_force(&self.joints[k], &rt[k], self.gains[i], q[c], qd[c], s);
                tau[c] = all;
                effort[i] = m;
                total[i] = all;
            }
        }
        let solved = dynamics::solve(tree, self.bodies, &frames, &self.loads, &tau)
            .ok_or_else(|| self.singular())?;
        Ok(Rate {
            qd: qd.to_vec(),
            solved,
            effort,
            total,
        })
    }

    fn singular(&self) -> String {
        let root = &self.bodies[self.tree.links[0].body].name;
        format!("the multibody tree of body `{root}` has a non-finite state")
    }
}

/// The external loads on every link of `tree`.
fn held_loads(tree: &Tree, bodies: &[Body], gravity: [f64; 2]) -> Vec<[f64; 3]> {
    tree.links
        .iter()
        .map(|l| {
            let b = &bodies[l.body];
            let g = if b.gravity { b.mass } else { 0.0 };
            [
                b.contact_force[0] + b.applied_force[0] + g * gravity[0],
                b.contact_force[1] + b.applied_force[1] + g * gravity[1],
                b.contact_torque + b.applied_torque,
            ]
        })
        .collect()
}

/// The coordinates and speeds of `tree` now.
pub(crate) fn gather(tree: &Tree, rt: &[JointRt], bodies: &[Body]) -> (Vec<f64>, Vec<f64>) {
    let mut q = vec![0.0; tree.n];
    let mut qd = vec![0.0; tree.n];
    if tree.floating {
        let b = &bodies[tree.links[0].body];
        q[..3].copy_from_slice(&[b.pos[0], b.pos[1], b.angle]);
        qd[..3].copy_from_slice(&[b.vel[0], b.vel[1], b.omega]);
    }
    for link in &tree.links {
        if let (Some(k), Some(c)) = (link.joint, link.coord) {
            q[c] = rt[k].q;
            qd[c] = rt[k].qd;
        }
    }
    (q, qd)
}

/// `a + h b`.
fn axpy(a: &[f64], h: f64, b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + h * y).collect()
}

/// RK4 weights of the four stages.
const WEIGHTS: [f64; 4] = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];

/// Advances `tree` by `dt`: coordinates, joint states and the bodies' poses.
pub(crate) fn step_tree(
    tree: &Tree,
    joints: &[Joint],
    rt: &mut [JointRt],
    bodies: &mut [Body],
    gravity: [f64; 2],
    dt: f64,
) -> Result<(), String> {
    let (q0, qd0) = gather(tree, rt, bodies);
    let frames = kinematics::forward(tree, joints, rt, &q0, &qd0);
    let mut ld = Loads {
        tree,
        joints,
        bodies,
        loads: held_loads(tree, bodies, gravity),
        gains: vec![Gains::default(); tree.links.len()],
    };
    let inv =
        dynamics::inverse_mass_diagonal(tree, bodies, &frames).ok_or_else(|| ld.singular())?;
    for (i, link) in tree.links.iter().enumerate() {
        if let Some(c) = link.coord {
            ld.gains[i] = Gains::stiff(1.0 / inv[c], dt);
        }
    }
    let h = [0.0, 0.5 * dt, 0.5 * dt, dt];
    let mut stages: Vec<Rate> = Vec::with_capacity(4);
    for &hs in &h {
        let r = match stages.last() {
            None => ld.rate(rt, &q0, &qd0, 0.0)?,
            Some(p) => {
                let q = axpy(&q0, hs, &p.qd);
                let qd = axpy(&qd0, hs, &p.solved.qdd);
                ld.rate(rt, &q, &qd, hs)?
            }
        };
        stages.push(r);
    }
    let mut q = q0;
    let mut qd = qd0;
    for (w, r) in WEIGHTS.iter().zip(&stages) {
        q = axpy(&q, dt * w, &r.qd);
        qd = axpy(&qd, dt * w, &r.solved.qdd);
    }
    let average = |f: &dyn Fn(&Rate) -> f64| -> f64 {
        WEIGHTS.iter().zip(&stages).map(|(w, r)| w * f(r)).sum()
    };
    for (i, link) in tree.links.iter().enumerate() {
        let Some(k) = link.joint else { continue };
        let (qk, qdk) = link.coord.map_or((0.0, 0.0), |c| (q[c], qd[c]));
        let effort = average(&|r| r.effort[i]);
        // The work over the step by the same quadrature as RK4's update: sum of w_s P_s dt.
        let work = link.coord.map_or([0.0; 2], |c| {
            let motor = dt * average(&|r| r.effort[i] * r.qd[c]);
            let all = dt * average(&|r| r.total[i] * r.qd[c]);
            [motor, all - motor]
        });
        let state = &mut rt[k];
        state.work = work;
        state.q = qk;
        state.qd = qdk;
        state.state = super::JointState {
            position: qk,
            velocity: qdk,
            effort,
            reaction: [
                average(&|r| r.solved.reaction[i][0]),
                average(&|r| r.solved.reaction[i][1]),
            ],
            power: effort * qdk,
        };
        motor::advance_servo(&joints[k], state, ld.gains[i], dt);
    }
    let frames = kinematics::forward(tree, joints, rt, &q, &qd);
    kinematics::place(tree, &frames, bodies);
    Ok(())
}
