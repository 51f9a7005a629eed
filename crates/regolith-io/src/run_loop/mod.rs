//! The run loop layer: running a prepared test bed into a run directory ([`run`]), the files
//! it writes ([`output`]), its checkpoints ([`checkpoint`]), the settled beds it shares
//! ([`bed_cache`]) and the Python package's stepping session ([`session`]).
//!
//! May use: the scenario layer (`crate::scenario`), regolith-formats, regolith-testbeds and
//! regolith-engine; never the studies (`crate::studies`) or experiment analysis
//! (`crate::experiment`). The test `tests/layers.rs` enforces it.

pub mod bed_cache;
pub mod checkpoint;
pub mod output;
pub mod run;
pub mod session;
