//! `forward_euler`: forward Euler (seed Eq. 2.20-2.21), x += v dt with the old velocity. First
//! order and not symplectic: energy grows without damping. Kept for comparison with the seed.

use super::{kinematics, Stages};
use crate::grains::Grains;
use crate::team;

/// Forward Euler.
#[derive(Clone, Copy, Debug, Default)]
pub struct ForwardEuler;

impl Stages for ForwardEuler {
    const NAME: &'static str = "forward_euler";

    fn pre_force(&mut self, _g: &mut Grains, _gravity: [f64; 2], _dt: f64) {}

    fn post_force(&mut self, g: &mut Grains, gravity: [f64; 2], dt: f64) {
        team::map_items(kinematics(g), |c| {
            for k in 0..c.x.len() {
                c.x[k] += dt * c.vx[k];
                c.y[k] += dt * c.vy[k];
                c.vx[k] += dt * (c.fx[k] * c.im[k] + gravity[0]);
                c.vy[k] += dt * (c.fy[k] * c.im[k] + gravity[1]);
                c.w[k] += dt * c.t[k] * c.ii[k];
            }
        });
    }
}
