//! `regolith report DIR`: one self-contained HTML page (`DIR/report.html`) for a run, a
//! sweep, a calibration/optimisation or a comparison with experiments. The page holds its
//! data (JSON and base64 frame bytes) and its scripts (the vendored uPlot and `report.js`), so
//! it opens from the file system without a server or the network; pictures already in the
//! directory (`forces/`, `plots/`, `photoelastic/`) are linked by relative path.
//!
//! Reading never stops at a damaged or missing file: each one becomes a [`Problem`] that the
//! page shows where its part would be, and the caller may print.

mod calibration;
mod compare;
pub mod frames;
mod page;
mod run;
mod sweep;
mod table;

use std::path::{Path, PathBuf};

/// A file of the directory that could not be read, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The file, relative to the directory.
    pub file: String,
    /// What is wrong with it.
    pub message: String,
}

impl Problem {
    fn new(file: &str, message: impl Into<String>) -> Problem {
        Problem {
            file: file.to_string(),
            message: message.into(),
        }
    }
}

/// What kind of directory a report is made of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A run directory (`regolith run`).
    Run,
    /// A sweep directory (`regolith sweep`).
    Sweep,
    /// A calibration or optimisation directory (`regolith calibrate`, `regolith optimize`).
    Calibration,
    /// A comparison directory (`regolith compare`).
    Comparison,
}

impl Kind {
    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Run => "run",
            Kind::Sweep => "sweep",
            Kind::Calibration => "calibration",
            Kind::Comparison => "comparison",
        }
    }
}

/// A written report.
#[derive(Debug)]
pub struct Written {
    /// `DIR/report.html`.
    pub path: PathBuf,
    /// What the directory is.
    pub kind: Kind,
    /// Files that could not be read (the page says so where they would be).
    pub problems: Vec<Problem>,
    /// Bytes of the page.
    pub bytes: usize,
}

/// Why no report was written.
#[derive(Debug)]
pub enum Error {
    /// The directory is none of the kinds (bad input).
    NotReportable(String),
    /// The page could not be written.
    Write(String),
}

/// The kind of `dir`, from the files that each kind always writes.
pub fn detect(dir: &Path) -> Result<Kind, Error> {
    let has = |f: &str| dir.join(f).exists();
    if !dir.is_dir() {
        return Err(Error::NotReportable(format!(
            "{}: not a directory (expected a run, sweep, calibration or comparison directory)",
            dir.display()
        )));
    }
    if has("compare.json") {
        Ok(Kind::Comparison)
    } else if has("history.csv") || has("state.json") && has("plan.toml") {
        Ok(Kind::Calibration)
    } else if has("sweep.toml") || has("cases") && has("summary.csv") {
        Ok(Kind::Sweep)
    } else if has("summary.json") || has("timeseries.csv") || has("scenario.toml") {
        Ok(Kind::Run)
    } else {
        Err(Error::NotReportable(format!(
            "{}: not a run, sweep, calibration or comparison directory (it has none of \
             summary.json, timeseries.csv, scenario.toml, sweep.toml, history.csv, compare.json)",
            dir.display()
        )))
    }
}

/// Writes `dir/report.html` (for a sweep also each case's page) and returns what was written.
pub fn write(dir: &Path) -> Result<Written, Error> {
    let kind = detect(dir)?;
    let title = dir
        .canonicalize()
        .unwrap_or_else(|_| dir.to_path_buf())
        .file_name()
        .map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into());
    let mut problems = Vec::new();
    let content = match kind {
        Kind::Run => run::page(dir, &mut problems),
        Kind::Sweep => sweep::page(dir, &mut problems),
        Kind::Calibration => calibration::page(dir, &mut problems),
        Kind::Comparison => compare::page(dir, &mut problems),
    };
    let html = page::assemble(kind, &title, content, &problems);
    let path = dir.join("report.html");
    regolith_formats::rundir::atomic_write(&path, html.as_bytes())
        .map_err(|e| Error::Write(format!("cannot write {}: {e}", path.display())))?;
    Ok(Written {
        path,
        kind,
        problems,
        bytes: html.len(),
    })
}

/// The text of `dir/name`, or a problem saying why not (`None` also when absent and
/// `required` is false).
fn read_text(
    dir: &Path,
    name: &str,
    required: bool,
    problems: &mut Vec<Problem>,
) -> Option<String> {
    let path = dir.join(name);
    match std::fs::read(&path) {
        Ok(b) => match String::from_utf8(b) {
            Ok(s) => Some(s),
            Err(_) => {
                problems.push(Problem::new(name, "is not UTF-8 text (damaged?)"));
                None
            }
        },
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if required {
                problems.push(Problem::new(name, "is missing"));
            }
            None
        }
        Err(e) => {
            problems.push(Problem::new(name, format!("cannot be read: {e}")));
            None
        }
    }
}

/// `dir/name` parsed as a JSON object, or a problem.
fn read_json(
    dir: &Path,
    name: &str,
    required: bool,
    problems: &mut Vec<Problem>,
) -> Option<serde_json::Map<String, serde_json::Value>> {
    let text = read_text(dir, name, required, problems)?;
    match serde_json::from_str(&text) {
        Ok(serde_json::Value::Object(m)) => Some(m),
        Ok(_) => {
            problems.push(Problem::new(name, "is not a JSON object"));
            None
        }
        Err(e) => {
            problems.push(Problem::new(name, format!("is not valid JSON: {e}")));
            None
        }
    }
}

/// `dir/name` parsed as TOML, or a problem.
fn read_toml(
    dir: &Path,
    name: &str,
    required: bool,
    problems: &mut Vec<Problem>,
) -> Option<toml::Table> {
    let text = read_text(dir, name, required, problems)?;
    match text.parse::<toml::Table>() {
        Ok(t) => Some(t),
        Err(e) => {
            problems.push(Problem::new(
                name,
                format!("is not valid TOML: {}", e.message()),
            ));
            None
        }
    }
}
