//! regolith-io: scenario files (parse, resolve, print), the run loop and the files a run
//! writes, studies of many runs, and experiment analysis. Built on regolith-testbeds,
//! regolith-engine and regolith-formats. See ARCHITECTURE.md.
//!
//! Four layers, each a top-level module whose doc comment names what it may use; the
//! dependencies go one way only (`tests/layers.rs` fails on a reference against them):
//!
//! - [`scenario`]: scenario files, the kind registry, key tables, saved states;
//! - [`run_loop`]: the run loop, its outputs, checkpoints, bed cache and session (uses
//!   `scenario`);
//! - [`studies`]: sweeps and calibration (uses `run_loop`, `scenario`, `experiment`);
//! - [`experiment`]: measured data and its comparison with runs (uses only `scenario` and
//!   regolith-formats).
#![warn(missing_docs)]

pub mod experiment;
pub mod run_loop;
pub mod scenario;
pub mod studies;

// The modules under their paths from before the layers, which the CLI, the Python package
// and the tests use.
pub use run_loop::{bed_cache, checkpoint, output, run, session};
pub use studies::{calibrate, sweep};
