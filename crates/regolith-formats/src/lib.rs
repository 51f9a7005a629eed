//! The file formats that several regolith crates read, with no regolith dependency of their
//! own, so that viz and photoelastic need not pull in the rest of regolith-io for them.
//!
//! - [`table`]: the one reader of every input table (experiment logs, disk centres, contact
//!   tables, time series): quoted fields, a byte-order mark, CRLF line ends, a `,`, `;`, tab
//!   or whitespace delimiter sniffed from the first line; errors name the file, line and
//!   column; non-finite values are refused with their line.

//! - [`layout`]: the frame files of a run directory (folder, names, columns), which
//!   regolith-io writes and regolith-viz and regolith-photoelastic read.

pub mod layout;
pub mod table;

pub use table::{Delimiter, Header, Options, Row, Table, Values};
