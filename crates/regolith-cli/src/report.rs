//! `regolith report DIR` and `output.report = true`: the browser page of a run, sweep,
//! calibration or comparison directory (crate regolith-report).

use crate::CliError;
use std::path::{Path, PathBuf};

/// `regolith report` arguments.
#[derive(clap::Args, Debug)]
pub struct ReportArgs {
    /// A run, sweep, calibration/optimisation or comparison directory; the page is
    /// DIR/report.html (for a sweep also each case's).
    pub dir: PathBuf,
    /// No summary line.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `regolith report DIR`.
pub fn cmd_report(args: &ReportArgs) -> Result<(), CliError> {
    write_dir(&args.dir, args.quiet)
}

/// Writes the page of `dir`; each file that could not be read is a warning (the page shows
/// it too), not a failure.
pub fn write_dir(dir: &Path, quiet: bool) -> Result<(), CliError> {
    let w = regolith_report::write(dir).map_err(|e| match e {
        regolith_report::Error::NotReportable(m) => CliError::Input(m),
        regolith_report::Error::Write(m) => CliError::Runtime(m),
    })?;
    for p in &w.problems {
        errln!("warning: report: {}: {}", p.file, p.message);
    }
    if !quiet {
        outln!(
            "wrote {} (the {} page, {:.1} MB{})",
            w.path.display(),
            w.kind.name(),
            w.bytes as f64 / 1e6,
            if w.problems.is_empty() {
                String::new()
            } else {
                format!(", {} warnings: see the page", w.problems.len())
            }
        );
    }
    Ok(())
}
