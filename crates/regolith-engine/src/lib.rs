//! regolith-engine: the 2D Discrete Element Method engine of regolith, following "Numerical and
//! Experimental Studies on Dynamic Interactions of Robot Appendages with Granular Media"
//! (chapters 2-3). It knows grains, walls, bodies, contact laws, neighbour search, integrators
//! and the force kernel; it has no file formats, no scenario keys and never prints. Callers
//! observe it through its state and return values. See ARCHITECTURE.md for the layers above.
//!
//! # Building a world by hand
//!
//! A [`World`] is made from a [`WorldConfig`] (time step, gravity, [`Material`], integrator),
//! then grains, walls and bodies are added (grains first) and it is stepped. State is read from
//! the public struct-of-arrays [`World::grains`] (stored in a cache-friendly order: use
//! [`Grains::id`] or [`Grains::index_by_id`] to find a grain by the order it was added) and the
//! contacts of the last force evaluation from [`World::contacts`].
//!
//! A grain in free fall drops `g t^2 / 2` (symplectic Euler, the default, is off by
//! `g dt t / 2`):
//!
//! ```
//! use regolith_engine::{Damping, Friction, Grain, Integrator, Linear, Material, Model};
//! use regolith_engine::{Rolling, Wall, World, WorldConfig};
//!
//! // The soil of the thesis' Table 3.2: linear spring-dashpot law.
//! let material = Material {
//!     pairs: None,
//!     model: Model::Linear(Linear { kn: 1e4, kt: 500.0, damping: Damping::absolute(8.97, 2.01) }),
//!     friction: Friction { grain: 0.75, wall: 0.75, body: 0.5 },
//!     rolling: Rolling::NONE,
//! };
//! let (dt, g) = (1e-4, 9.81);
//! let mut world = World::new(WorldConfig {
//!     dt,
//!     gravity: [0.0, -g],
//!     material,
//!     integrator: Integrator::SymplecticEuler,
//!     skin: None,
//! });
//! let (r, m) = (0.002, 4.02e-3);
//! world.add_grain(Grain { pos: [0.0, 0.1], vel: [0.0; 2], omega: 0.0, radius: r, mass: m });
//! world.add_wall(Wall::new([-0.05, 0.0], [0.05, 0.0]));
//!
//! world.run(1000).unwrap();
//! let t = world.time;
//! assert!((t - 0.1).abs() < 1e-12);
//! let fall = 0.1 - world.grains.y[0];
//! assert!((fall - 0.5 * g * t * t).abs() <= g * dt * t, "fell {fall} m");
//! assert!((world.grains.vy[0] + g * t).abs() < 1e-9, "v = -g t");
//! assert_eq!(world.contact_count(), 0, "still in the air");
//! ```
//!
//! A grain resting on a fixed body, which rests on a floor: each contact's normal force
//! carries the weight above it, and [`World::contacts`] names both sides:
//!
//! ```
//! use regolith_engine::{Body, BodyCircle, ContactElement, ContactKind, Damping, Friction};
//! use regolith_engine::{Grain, Integrator, Linear, Material, Model, Rolling, Wall, World};
//! use regolith_engine::WorldConfig;
//!
//! let material = Material {
//!     pairs: None,
//!     model: Model::Linear(Linear { kn: 1e4, kt: 500.0, damping: Damping::absolute(8.97, 2.01) }),
//!     friction: Friction { grain: 0.75, wall: 0.75, body: 0.5 },
//!     rolling: Rolling::NONE,
//! };
//! let g = 9.81;
//! let mut world = World::new(WorldConfig {
//!     dt: 1e-5,
//!     gravity: [0.0, -g],
//!     material,
//!     integrator: Integrator::SymplecticEuler,
//!     skin: None,
//! });
//! let (r, m) = (0.002, 4.02e-3);
//! // Dropped from just above the post.
//! world.add_grain(Grain { pos: [0.0, 3.2 * r], vel: [0.0; 2], omega: 0.0, radius: r, mass: m });
//! world.add_wall(Wall::new([-0.05, 0.0], [0.05, 0.0]));
//! // A body of one circle, fixed in place: it stands on the floor but feels nothing.
//! let post = vec![BodyCircle { local: [0.0, 0.0], radius: r }];
//! world.add_body(Body::new("post", [0.0, r], 1.0, 1.0, post).fixed());
//!
//! world.run(40_000).unwrap(); // 0.4 s: bounced and settled
//! let grain = world.grains.grain(0);
//! assert!(grain.vel[1].abs() < 1e-6, "at rest");
//! assert!((grain.pos[1] - 3.0 * r).abs() < 1e-5, "on top of the post");
//!
//! let contacts = world.contacts();
//! assert_eq!(contacts.len(), 1, "body circles and walls do not touch each other");
//! let c = &contacts[0];
//! assert_eq!(c.kind, ContactKind::GrainBody);
//! assert_eq!((c.i, c.j), (ContactElement::Grain(0), ContactElement::Body(0)));
//! assert_eq!(world.bodies[0].name, "post");
//! assert!((c.normal_force - m * g).abs() < 1e-6 * m * g, "fn = m g");
//! assert!((c.normal[1] - 1.0).abs() < 1e-9, "the normal points from the post up to the grain");
//! assert!(c.tangential_force.abs() < 1e-9);
//! // The force is the one that held the grain up: the same as its summed contact force.
//! assert_eq!(c.force, [world.grains.fx[0], world.grains.fy[0]]);
//! ```
#![deny(missing_docs)]

pub mod bodies;
pub mod contact;
pub mod contacts;
mod diagnose;
pub mod energy;
pub mod error;
mod gather;
pub mod grains;
pub mod hook;
pub mod integrate;
pub mod joints;
mod kernel;
pub mod neighbor;
pub mod state;
mod team;
pub mod walls;
pub mod world;

pub use bodies::{Body, BodyCircle, BodyId, Dof, Schedule};
pub use contact::{Damping, Friction, HertzMindlin, Linear, Model, Rolling};
pub use contacts::{ContactElement, ContactKind, ContactRecord};
pub use energy::EnergyBudget;
pub use error::ParamError;
pub use grains::{ElementClass, Grain, Grains};
pub use hook::StepHook;
pub use integrate::Integrator;
pub use joints::{Joint, JointId, JointKind, JointState, Motor, MotorMode};
pub use walls::Wall;
pub use world::{Drive, Material, SimError, World, WorldConfig};
