//! Set-ups shared by the engine's integration tests.

use regolith_engine::{Damping, Friction, Integrator, Linear, Material, Model, Rolling};
use regolith_engine::{World, WorldConfig};

/// An empty world of step `dt` [s] and gravity `g` [m/s^2] downwards, with the linear
/// contact law at its default stiffnesses (kn 1e4, kt 500 N/m), fixed damping and friction 0.5.
pub fn world(dt: f64, g: f64) -> World {
    World::new(WorldConfig {
        dt,
        gravity: [0.0, -g],
        material: Material {
            pairs: None,
            model: Model::Linear(Linear {
                kn: 1e4,
                kt: 500.0,
                damping: Damping::absolute(8.97, 2.01),
            }),
            friction: Friction {
                grain: 0.5,
                wall: 0.5,
                body: 0.5,
            },
            rolling: Rolling::NONE,
        },
        integrator: Integrator::SymplecticEuler,
        skin: None,
    })
}
