//! regolith-engine: the 2D Discrete Element Method engine of regolith, following "Numerical and
//! Experimental Studies on Dynamic Interactions of Robot Appendages with Granular Media"
//! (chapters 2-3). It knows grains, walls, bodies, contact laws, neighbour search, integrators
//! and the force kernel; it has no file formats, no scenario keys and never prints. Callers
//! observe it through its state and return values. See ARCHITECTURE.md for the layers above.
#![warn(missing_docs)]

pub mod bodies;
pub mod contact;
mod diagnose;
pub mod energy;
pub mod error;
pub mod grains;
pub mod integrate;
mod kernel;
pub mod neighbor;
mod team;
pub mod walls;
pub mod world;

pub use bodies::{Body, BodyCircle, BodyId, Dof, Schedule};
pub use contact::{Damping, Friction, HertzMindlin, Linear, Model, Rolling};
pub use energy::EnergyBudget;
pub use error::ParamError;
pub use grains::{ElementClass, Grain, Grains};
pub use integrate::Integrator;
pub use walls::Wall;
pub use world::{Drive, Material, SimError, World, WorldConfig};
