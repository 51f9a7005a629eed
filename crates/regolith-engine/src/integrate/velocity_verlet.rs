//! `velocity_verlet`: velocity Verlet (seed Eq. 2.22-2.23, kick-drift-kick): second order,
//! symplectic.

use super::{kick_and_drift, kinematics, Stages};
use crate::grains::Grains;
use crate::team;

/// Velocity Verlet.
#[derive(Clone, Copy, Debug, Default)]
pub struct VelocityVerlet;

impl Stages for VelocityVerlet {
    const NAME: &'static str = "velocity_verlet";

    /// Half kick with the forces of the last evaluation, then drift.
    fn pre_force(&mut self, g: &mut Grains, gravity: [f64; 2], dt: f64) {
        kick_and_drift(g, gravity, 0.5 * dt, dt);
    }

    fn post_force(&mut self, g: &mut Grains, gravity: [f64; 2], dt: f64) {
        let h = 0.5 * dt;
        team::map_items(kinematics(g), |c| {
            for k in 0..c.x.len() {
                c.vx[k] += h * (c.fx[k] * c.im[k] + gravity[0]);
                c.vy[k] += h * (c.fy[k] * c.im[k] + gravity[1]);
                c.w[k] += h * c.t[k] * c.ii[k];
            }
        });
    }
}
