//! The studies layer: many runs of one scenario, a parametric sweep ([`sweep`]) and a
//! calibration or design search ([`calibrate`]: Sobol screening, CMA-ES, profiles).
//!
//! May use: the run loop (`crate::run_loop`), the scenario layer (`crate::scenario`) and
//! experiment analysis (`crate::experiment`, for measured targets). Nothing below uses it;
//! the test `tests/layers.rs` enforces it.

pub mod calibrate;
pub mod sweep;
