//! `regolith sweep`: parametric studies. A sweep file (README.md) names a
//! base scenario, the keys to vary and fixed overrides; every case is a normal run directory
//! under `cases/`, and `summary.csv` with the charts under `plots/` is rebuilt from those
//! directories.
//!
//! - Parallel: `--jobs` cases at a time share the `--threads` (default: all cores), so jobs x
//!   threads never exceeds them; a case's numbers do not depend on either.
//! - Resume: a case is finished when its `summary.json` exists and its `scenario.toml` equals
//!   the case's resolved scenario; finished cases are never run again. A case is written
//!   through a hidden temporary directory renamed at the end and `summary.csv` through a
//!   temporary file, so a killed sweep leaves no half case or row.
//! - Clusters: `--shard I/N` runs every N-th case (plan positions I-1, I-1+N, ...) and writes
//!   no summary; `--collect` rebuilds `summary.csv` and the plots from what the shards wrote.

mod batch;
pub(crate) mod lock;
mod summary;

use crate::CliError;
use clap::Args;
use regolith_io::output::rundir::remove_stale;
use regolith_io::output::{atomic_write, RunDir};
use regolith_io::scenario::{builtin, Scenario, ScenarioErrors};
use regolith_io::sweep::{Case, Shard, SweepSpec};
// The charts (and which metrics get one, with what axis label) are regolith-viz's.
use regolith_viz::sweep_plot as plot;
use std::path::{Path, PathBuf};
use summary::Table;

/// Arguments of `regolith sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Sweep file: `base`, `mode`, `[vary]` and `[set]` (see the README).
    pub file: PathBuf,
    /// Output directory (default: sweeps/<sweep file name>). An existing one must be empty or
    /// a previous sweep's; a file, a symbolic link or another directory is refused.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cases run at a time; they share the threads.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Threads of all jobs together, 1 to 1024 (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only the I-th of N slices of the cases (cluster job arrays), e.g. --shard 2/8.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Run nothing: rebuild summary.csv and the plots from the finished cases (after shards).
    #[arg(long, conflicts_with_all = ["shard", "list"])]
    pub collect: bool,
    /// Run nothing: list the cases and whether each is finished.
    #[arg(long)]
    pub list: bool,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
    /// Settle every case's bed anew instead of sharing settled beds through the bed cache
    /// (~/.cache/regolith/beds or $REGOLITH_CACHE/beds).
    #[arg(long)]
    pub no_bed_cache: bool,
}

/// A case with its resolved scenario and directory.
struct Planned {
    case: Case,
    scenario: Scenario,
    /// `scenario.to_toml()`: what a finished case's `scenario.toml` holds.
    resolved: String,
    dir: PathBuf,
}

impl Planned {
    /// Whether the case directory holds a finished run of this very scenario.
    fn finished(&self) -> bool {
        self.dir.join("summary.json").is_file()
            && std::fs::read_to_string(self.dir.join("scenario.toml"))
                .is_ok_and(|t| t == self.resolved)
    }

    /// The case's `summary.json`, when it is finished.
    fn summary(&self) -> Option<serde_json::Map<String, serde_json::Value>> {
        if !self.finished() {
            return None;
        }
        let text = std::fs::read_to_string(self.dir.join("summary.json")).ok()?;
        match serde_json::from_str(&text).ok()? {
            serde_json::Value::Object(m) => Some(m),
            _ => None,
        }
    }
}

fn input(e: impl std::fmt::Display) -> CliError {
    CliError::Input(e.to_string())
}

/// The base scenario's text and its name in messages: a file (relative to the sweep file's
/// folder) or a built-in.
pub(crate) fn base_text(base: &str, sweep_dir: &Path) -> Result<(String, String), CliError> {
    let path = sweep_dir.join(base);
    if path.is_file() || base.ends_with(".toml") || base.contains('/') {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            CliError::Input(format!(
                "base = \"{base}\": cannot read scenario file {}: {e}",
                path.display()
            ))
        })?;
        Ok((text, path.display().to_string()))
    } else if let Some(t) = builtin::text(base) {
        Ok((t.to_string(), base.to_string()))
    } else {
        Err(CliError::Input(format!(
            "base = \"{base}\" is neither a scenario file (paths are relative to the sweep \
             file) nor a built-in scenario (built-ins: {})",
            builtin::names().join(", ")
        )))
    }
}

/// Parses the sweep file and resolves every case; any bad input fails here, before a case runs.
/// One line per error, each naming the sweep file (a syntax error names it already).
fn in_file(origin: &str, e: &ScenarioErrors) -> CliError {
    let lines: Vec<String> =
        e.0.iter()
            .map(|x| {
                if x.key.is_empty() {
                    x.to_string()
                } else {
                    format!("{origin}: {x}")
                }
            })
            .collect();
    CliError::Input(lines.join("\n"))
}

fn plan(args: &SweepArgs) -> Result<(SweepSpec, Vec<Planned>, PathBuf), CliError> {
    let origin = args.file.display().to_string();
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| CliError::Input(format!("cannot read sweep file {origin}: {e}")))?;
    let spec = SweepSpec::from_toml(&text, &origin).map_err(|e| in_file(&origin, &e))?;
    let cases = spec.cases().map_err(|e| in_file(&origin, &e))?;
    let sweep_dir = args
        .file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let (base, base_origin) = base_text(&spec.base, sweep_dir)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into());
        Path::new("sweeps").join(stem)
    });
    let mut planned = Vec::with_capacity(cases.len());
    for case in cases {
        let scenario =
            Scenario::from_toml(&base, &base_origin, &case.overrides(&spec)).map_err(|e| {
                CliError::Input(format!(
                    "{origin}: case `{}`: {}",
                    case.name,
                    e.to_string().replace('\n', "\n  ")
                ))
            })?;
        let resolved = scenario.to_toml();
        let dir = out.join("cases").join(&case.name);
        planned.push(Planned {
            case,
            scenario,
            resolved,
            dir,
        });
    }
    Ok((spec, planned, out))
}

fn io_err(what: &str, path: &Path, e: std::io::Error) -> CliError {
    CliError::Runtime(format!("cannot write {what} {}: {e}", path.display()))
}

/// Rebuilds `summary.csv` from the finished cases; returns the table.
fn write_summary(spec: &SweepSpec, planned: &[Planned], out: &Path) -> Result<Table, CliError> {
    let finished: Vec<(&Case, _)> = planned
        .iter()
        .filter_map(|p| p.summary().map(|s| (&p.case, s)))
        .collect();
    let table = Table::build(spec, &finished);
    std::fs::create_dir_all(out).map_err(|e| io_err("directory", out, e))?;
    remove_stale(out, "summary.csv");
    let path = out.join("summary.csv");
    atomic_write(&path, table.to_csv().as_bytes()).map_err(|e| io_err("file", &path, e))?;
    Ok(table)
}

/// Writes `plots/` (an SVG per metric and varied key, and an index page) through a temporary
/// directory that replaces the old one; returns the number of charts.
fn write_plots(spec: &SweepSpec, table: &Table, out: &Path) -> Result<usize, CliError> {
    let target = out.join("plots");
    remove_stale(out, "plots");
    let rd = RunDir::create(&target).map_err(|e| io_err("directory", &target, e))?;
    let charts = table.charts(spec);
    let mut index = String::from(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sweep plots</title></head>\
         <body style=\"font-family: sans-serif\">\n",
    );
    for (stem, chart) in &charts {
        let name = format!("{stem}.svg");
        let p = rd.path().join(&name);
        atomic_write(&p, plot::to_svg(chart).as_bytes()).map_err(|e| io_err("file", &p, e))?;
        index.push_str(&format!("<img src=\"{name}\" alt=\"{stem}\">\n"));
    }
    index.push_str("</body></html>\n");
    let p = rd.path().join("index.html");
    atomic_write(&p, index.as_bytes()).map_err(|e| io_err("file", &p, e))?;
    rd.commit().map_err(|e| io_err("directory", &target, e))?;
    Ok(charts.len())
}

/// Rebuilds the summary and the plots and says what was written.
fn finish_outputs(spec: &SweepSpec, planned: &[Planned], out: &Path) -> Result<(), CliError> {
    let table = write_summary(spec, planned, out)?;
    let charts = write_plots(spec, &table, out)?;
    let missing: Vec<&str> = planned
        .iter()
        .filter(|p| !table.case_index.contains(&p.case.index))
        .map(|p| p.case.name.as_str())
        .collect();
    outln!(
        "wrote {} ({} of {} cases) and {charts} plots in {}",
        out.join("summary.csv").display(),
        table.rows.len(),
        planned.len(),
        out.join("plots").display()
    );
    if !missing.is_empty() {
        errln!(
            "warning: {} cases are not finished yet: {}",
            missing.len(),
            missing.join(", ")
        );
    }
    Ok(())
}

/// Keeps a copy of the sweep file as `sweep.toml` beside the cases. Not written by shards:
/// their temporary names carry a process id, which may repeat across the nodes of a cluster.
fn copy_sweep_file(file: &Path, out: &Path) -> Result<(), CliError> {
    let copy = out.join("sweep.toml");
    std::fs::create_dir_all(out).map_err(|e| io_err("directory", out, e))?;
    let text = std::fs::read(file).map_err(|e| io_err("file", &copy, e))?;
    remove_stale(out, "sweep.toml");
    atomic_write(&copy, &text).map_err(|e| io_err("file", &copy, e))
}

/// Creates `out` and takes its lock for the whole sweep or a shard (see [`lock`]).
fn lock_out(out: &Path, shard: Option<Shard>) -> Result<lock::SweepLock, CliError> {
    std::fs::create_dir_all(out).map_err(|e| io_err("directory", out, e))?;
    lock::SweepLock::take(out, shard)
}

/// `regolith sweep`.
pub fn cmd_sweep(args: &SweepArgs) -> Result<(), CliError> {
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(input)?;
    if args.jobs == 0 {
        return Err(input("--jobs = 0: allowed 1 or more cases at a time"));
    }
    crate::outdir::check_threads(args.threads)?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = args.threads.unwrap_or(cores);
    let (spec, planned, out) = plan(args)?;
    let in_shard = |p: &Planned| shard.is_none_or(|s| s.contains(p.case.index));
    if args.list {
        print_list(args, &spec, &planned, &in_shard);
        return Ok(());
    }
    // Everything but --list writes into `out`: check it before any case runs.
    crate::outdir::check_sweep_out(&out)?;
    if args.collect {
        let _lock = lock_out(&out, None)?;
        copy_sweep_file(&args.file, &out)?;
        return finish_outputs(&spec, &planned, &out);
    }
    let todo: Vec<&Planned> = planned
        .iter()
        .filter(|p| in_shard(p) && !p.finished())
        .collect();
    check_cases(args, &todo)?;
    let sweep_dir = args.file.parent().unwrap_or(std::path::Path::new(""));
    let rft_map = crate::rft::sweep_map(&spec.model, sweep_dir).map_err(|e| match e {
        CliError::Input(m) | CliError::Runtime(m) => {
            CliError::Input(format!("{}: {m}", args.file.display()))
        }
    })?;
    let _lock = lock_out(&out, shard)?;
    let mine = planned.iter().filter(|p| in_shard(p)).count();
    let jobs = args.jobs.min(threads).min(todo.len()).max(1);
    let per_job = (threads / jobs).max(1);
    if args.jobs > threads {
        errln!(
            "note: --jobs {} is more than the {threads} threads; running {jobs} cases at a time",
            args.jobs
        );
    }
    outln!(
        "sweep {}: {}{}; {} finished, {} to run ({jobs} at a time x {per_job} threads); \
         output {}",
        args.file.display(),
        spec.describe(),
        shard.map_or(String::new(), |s| format!(", shard {s} has {mine}")),
        mine - todo.len(),
        todo.len(),
        out.display()
    );
    std::fs::create_dir_all(out.join("cases"))
        .map_err(|e| io_err("directory", &out.join("cases"), e))?;
    if shard.is_none() {
        copy_sweep_file(&args.file, &out)?;
    }
    let cache = (!args.no_bed_cache)
        .then(regolith_io::bed_cache::BedCache::user)
        .flatten();
    let failures = batch::Batch {
        todo: &todo,
        jobs,
        per_job,
        rft_map: rft_map.as_ref(),
        cache: cache.as_ref(),
        quiet: args.quiet,
        // A sharded sweep writes no summary; the whole one rewrites it as each case ends.
        summary: shard
            .is_none()
            .then_some((&spec, &planned[..], out.as_path())),
    }
    .run()?;
    match shard {
        None => finish_outputs(&spec, &planned, &out)?,
        Some(s) => outln!(
            "shard {s} done; once every shard has finished, rebuild the summary with \
             `regolith sweep {} --out {} --collect`",
            args.file.display(),
            out.display()
        ),
    }
    if !failures.is_empty() {
        return Err(CliError::Runtime(format!(
            "{} of {} cases failed (rerun the sweep to retry them):\n  {}",
            failures.len(),
            todo.len(),
            failures.join("\n  ")
        )));
    }
    Ok(())
}

/// `--list`: every case of the plan and whether it is finished, to run or another shard's.
fn print_list(
    args: &SweepArgs,
    spec: &SweepSpec,
    planned: &[Planned],
    in_shard: &dyn Fn(&Planned) -> bool,
) {
    outln!("{}: {}", args.file.display(), spec.describe());
    for p in planned {
        let state = if p.finished() {
            "finished"
        } else if in_shard(p) {
            "to run"
        } else {
            "other shard"
        };
        outln!("{:>4}  {:<12} {}", p.case.index + 1, state, p.case.name);
    }
}

/// Every case to run is checked (its world built) before the first one starts.
fn check_cases(args: &SweepArgs, todo: &[&Planned]) -> Result<(), CliError> {
    for p in todo {
        p.scenario.prepare().map_err(|e| {
            CliError::Input(format!(
                "{}: case `{}`: {}",
                args.file.display(),
                p.case.name,
                e.to_string().replace('\n', "\n  ")
            ))
        })?;
    }
    Ok(())
}
