//! Writers of a run directory (sampling stage and end of run): CSV tables, JSON summaries,
//! ParaView frames (`vtp`) and
//! the atomic-write helpers that make sure an interrupted or failed run leaves no half file.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so equal values give equal
//! bytes (runs with different thread counts compare byte for byte).

pub mod contacts;
pub mod csv;
pub mod frames;
pub mod vtp;

pub use csv::{write_frame_csv, CsvWriter, FRAME_COLUMNS};
pub use frames::{FrameFormat, FrameWriter, FRAME_FORMATS};
// The run directory and its atomic writes live in regolith-formats (viz, photoelastic and
// report use them without the rest of this crate); re-exported under their old paths.
pub use regolith_formats::json::{self, write_json};
pub use regolith_formats::rundir::{self, atomic_write, replace_file, RunDir};
pub use vtp::write_frame_vtp;
