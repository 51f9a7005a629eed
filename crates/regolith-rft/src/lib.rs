//! Granular resistive force theory (RFT, Li, Zhang & Goldman, Science 2013): the force on a
//! body moving slowly through a granular bed as the sum of element forces
//! `dF = alpha(beta, gamma) |z| dA` over its outline below a flat free surface.
//!
//! - [`map`]: the maps in the generic Fourier form and their sign conventions;
//! - [`outline`]: a body's outline as elements (circles, polygons, the lugged wheel);
//! - [`body`]: the load (force, torque) on an outline at a pose;
//! - [`fit`]: the scale factor and all coefficients fitted to measured maps;
//! - [`predict`]: a scenario's run under RFT (pendulum, wheel, robot);
//! - [`calibrate`]: maps measured with the DEM (a plate pushed through a bed).
//!
//! The crate sits beside the CLI on regolith-io (ARCHITECTURE.md "Layers"): it reads
//! scenarios and writes run files but never prints.

pub mod body;
pub mod calibrate;
pub mod fit;
pub mod map;
pub mod outline;
pub mod predict;
