//! JSON files (`summary.json`).

use std::io;
use std::path::Path;

/// Writes `value` as pretty JSON with a final newline, atomically.
pub fn write_json(path: &Path, value: &serde_json::Value) -> io::Result<()> {
    let mut text = serde_json::to_string_pretty(value).map_err(io::Error::other)?;
    text.push('\n');
    crate::rundir::atomic_write(path, text.as_bytes())
}
