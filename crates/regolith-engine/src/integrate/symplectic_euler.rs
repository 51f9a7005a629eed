//! `symplectic_euler`: semi-implicit Euler, v += a dt, then x += v dt. First order,
//! symplectic, one force evaluation; the default, as in most DEM codes. Its whole step runs
//! fused into the force kernel (`kernel.rs`); the stage here serves the unfused path.

use super::{kick_and_drift, Stages};
use crate::grains::Grains;

/// Semi-implicit (symplectic) Euler.
#[derive(Clone, Copy, Debug, Default)]
pub struct SymplecticEuler;

impl Stages for SymplecticEuler {
    const NAME: &'static str = "symplectic_euler";
    const FUSED: bool = true;

    fn pre_force(&mut self, _g: &mut Grains, _gravity: [f64; 2], _dt: f64) {}

    fn post_force(&mut self, g: &mut Grains, gravity: [f64; 2], dt: f64) {
        kick_and_drift(g, gravity, dt, dt);
    }
}
