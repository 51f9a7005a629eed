//! Checks of the output paths (`--out`) and of `--threads`, done before anything runs, so that
//! a bad value exits with code 2 and names the flag, the value and what is allowed, and so that
//! a run never replaces a file or a directory that regolith did not write.
//!
//! Rule for an output directory that already exists: it is replaced (run) or added to (sweep)
//! only when it is empty or looks like regolith's own output; a regular file, a symbolic link
//! (not followed: replacing it would replace the link, not its target) or a foreign directory
//! is refused and left untouched. Every existing folder above it must be a directory.

use crate::CliError;
use std::path::Path;

/// Most worker threads `--threads` accepts. A cap keeps a typo (`--threads 100000`) from
/// spawning a thread per unit; 1024 is above the cores of any one machine we target.
pub const MAX_THREADS: usize = 1024;

/// Checks `--threads` (`None`: all cores).
pub fn check_threads(threads: Option<usize>) -> Result<(), CliError> {
    match threads {
        Some(t) if !(1..=MAX_THREADS).contains(&t) => Err(CliError::Input(format!(
            "--threads = {t}: allowed range [1, {MAX_THREADS}] (leave it out for all cores)"
        ))),
        _ => Ok(()),
    }
}

/// Checks the run directory `out` of `regolith run` (or a sweep case): it may be missing,
/// empty, or a previous run directory (which the run replaces at the end).
pub fn check_run_out(out: &Path) -> Result<(), CliError> {
    check_out(
        out,
        regolith_io::output::rundir::is_run_dir,
        "a regolith run directory (no scenario.toml and summary.json)",
        "replaced",
    )
}

/// Checks the output directory `out` of `regolith sweep`: it may be missing, empty, or a
/// previous sweep's directory (whose finished cases are kept and resumed).
pub fn check_sweep_out(out: &Path) -> Result<(), CliError> {
    check_out(
        out,
        is_sweep_dir,
        "a regolith sweep directory",
        "written into",
    )
}

/// Checks the directory `out` of `regolith experiment import`: missing, empty, or a previous
/// experiment directory (replaced at the end).
pub fn check_experiment_out(out: &Path) -> Result<(), CliError> {
    check_out(
        out,
        |d| d.join("source.json").is_file() && d.join("timeseries.csv").is_file(),
        "an experiment directory (no source.json and timeseries.csv)",
        "replaced",
    )
}

/// Checks the directory `out` of `regolith compare`: missing, empty, or a previous compare
/// directory (replaced at the end).
pub fn check_compare_out(out: &Path) -> Result<(), CliError> {
    check_out(
        out,
        |d| d.join("compare.json").is_file(),
        "a compare directory (no compare.json)",
        "replaced",
    )
}

/// A directory `regolith sweep` wrote: its `cases/` folder (shards write no `sweep.toml`).
fn is_sweep_dir(dir: &Path) -> bool {
    dir.join("cases").is_dir() || dir.join("sweep.toml").is_file()
}

fn refuse(out: &Path, why: impl std::fmt::Display) -> CliError {
    CliError::Input(format!("--out = {}: {why}", out.display()))
}

fn check_out(out: &Path, ours: fn(&Path) -> bool, kind: &str, verb: &str) -> Result<(), CliError> {
    regolith_io::output::rundir::check_target(out, ours, kind, verb).map_err(|why| refuse(out, why))
}

/// Checks the output directory `out` of `regolith calibrate` / `optimize`: missing, empty, or
/// a previous calibration's (its `state.json`), which is resumed.
pub fn check_calibrate_out(out: &Path) -> Result<(), CliError> {
    check_out(
        out,
        |d| {
            d.join("state.json").is_file()
                || d.join("plan.toml").is_file()
                || d.join("gen-001").is_dir()
        },
        "a regolith calibration directory (no state.json)",
        "written into",
    )
}
