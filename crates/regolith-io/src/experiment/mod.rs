//! The experiment analysis layer: experiment data beside the DEM (seed chapter 4), reading
//! logs whose header names carry units, the motor's gearbox (Eq. 4.1), impact detection, averaging repeated runs, and the
//! figures that compare a DEM series with a measured one, and the whole comparison of a run
//! or sweep with experiment directories ([`compare`]). The CLI's `experiment.rs` and
//! `compare.rs` parse the flags, draw and write the files. Every error is one line that
//! names the file, the column or the key and what is allowed.
//!
//! May use: regolith-formats and the scenario layer (`crate::scenario`) only; never the run
//! loop or the studies. The test `tests/layers.rs` enforces it.

pub mod average;
pub mod compare;
pub mod gear;
pub mod impact;
pub mod interp;
pub mod metrics;
pub mod motor;
pub mod photo;
pub mod series;
pub mod table;
pub mod track;
pub mod units;

/// Results of this module: an error is one line of text.
pub type Result<T> = std::result::Result<T, String>;
