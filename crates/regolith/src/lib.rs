//! regolith: a 2D Discrete Element Method engine for robot appendages in granular media,
//! following "Numerical and Experimental Studies on Dynamic Interactions of Robot Appendages
//! with Granular Media" (chapters 2-3). The engine never prints; callers observe it through
//! its state and return values.
#![warn(missing_docs)]

pub mod bench;
pub mod bodies;
pub mod column;
pub mod contact;
pub mod control;
mod diagnose;
pub mod filter;
pub mod grains;
pub mod integrate;
mod kernel;
pub mod neighbor;
pub mod observe;
pub mod output;
pub mod params;
pub mod pendulum;
pub mod polygon;
pub mod projectile;
pub mod scenario;
pub mod shapes;
pub mod sweep;
mod team;
pub mod validate;
pub mod walls;
pub mod wheel;
pub mod world;

pub use bodies::{Body, BodyCircle, BodyId, Dof, Schedule};
pub use contact::{Damping, Friction, HertzMindlin, Linear, Model, Rolling};
pub use grains::{ElementClass, Grain, Grains};
pub use integrate::Integrator;
pub use walls::Wall;
pub use world::{Drive, Material, SimError, World, WorldConfig};
