//! The file formats that several regolith crates read or write, with no regolith dependency
//! of their own, so that viz, photoelastic and report need not pull in regolith-io for them.
//!
//! - [`table`]: the one reader of every input table (experiment logs, disk centres, contact
//!   tables, time series): quoted fields, a byte-order mark, CRLF line ends, a `,`, `;`, tab
//!   or whitespace delimiter sniffed from the first line; errors name the file, line and
//!   column; non-finite values are refused with their line.
//!
//! - [`layout`]: the frame files of a run directory (folder, names, columns), which
//!   regolith-io writes and regolith-viz and regolith-photoelastic read.
//! - [`rundir`]: output directories written under a temporary sibling name and renamed into
//!   place at the end, atomic file writes, and the checks of an output target; [`json`]:
//!   pretty JSON written atomically.
//! - [`photoelastic`]: the `[photoelastic]` table of a scenario (data, defaults and checks),
//!   which regolith-io parses and regolith-photoelastic reads.

pub mod json;
pub mod layout;
pub mod photoelastic;
pub mod rundir;
pub mod table;

pub use table::{Delimiter, Header, Options, Row, Table, Values};
