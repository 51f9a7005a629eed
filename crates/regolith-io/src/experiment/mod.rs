//! Experiment data beside the DEM (seed chapter 4): reading logs whose header names carry
//! units, the motor's gearbox (Eq. 4.1), impact detection, averaging repeated runs, and the
//! figures that compare a DEM series with a measured one. Pure arithmetic and text: the CLI's
//! `experiment.rs` and `compare.rs` read and write the files. Every error is one line that
//! names the file, the column or the key and what is allowed.

pub mod average;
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
