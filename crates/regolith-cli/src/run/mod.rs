//! `regolith run`: prepares the scenario's test bed, runs it through regolith-io's run loop
//! into a temporary sibling of the run directory (renamed at the end) and reports progress.

mod check;
mod command;

pub use check::check;
pub use command::{cmd_run, load, report_run};

use crate::progress::Progress;
use crate::CliError;
use regolith_engine::World;
use regolith_io::bed_cache::{BedCache, Entry};
use regolith_io::output::{atomic_write, write_json, FrameFormat, RunDir};
use regolith_io::run::{FrameSpec, RunOptions};
use regolith_io::scenario::Scenario;
use regolith_testbeds::params::RunError;
use regolith_testbeds::testbed::{Sink, TestBed};
use std::path::{Path, PathBuf};

/// What a finished run reports.
pub struct RunReport {
    /// Final run directory.
    pub dir: PathBuf,
    /// Summary figures as written to `summary.json`.
    pub summary: serde_json::Map<String, serde_json::Value>,
}

fn io_err(what: &str, path: &Path, e: std::io::Error) -> CliError {
    CliError::Runtime(format!("cannot write {what} {}: {e}", path.display()))
}

/// Bad input exits with 2, everything else with 1.
fn run_error(e: RunError) -> CliError {
    match e {
        RunError::Param(e) => CliError::Input(e.to_string()),
        RunError::Input(m) => CliError::Input(m),
        RunError::Sim(e) => CliError::Runtime(e.to_string()),
        RunError::Output(m) => CliError::Runtime(m),
    }
}

/// Where [`continue_run`] starts.
pub enum Start<'a> {
    /// From the beginning (or from a cached settled bed); the bed cache's entry to store
    /// the settled bed in, if the run settles one.
    Fresh(Option<Entry>),
    /// From a checkpoint: the outputs' state it holds (the bed was resumed by the caller).
    Resume(&'a [u8]),
}

/// Runs `scenario` (named `name`) into `out`; with `cache`, from its settled bed when the
/// cache holds it (else the run stores it there).
pub fn execute(
    scenario: &Scenario,
    name: &str,
    out: &Path,
    threads: usize,
    quiet: bool,
    cache: Option<&BedCache>,
) -> Result<RunReport, CliError> {
    let prepare = || {
        scenario
            .prepare()
            .map_err(|e| CliError::Input(e.to_string()))
    };
    let mut bed = prepare()?;
    for w in bed.warnings() {
        errln!("warning: {w}");
    }
    let entry = cache.and_then(|c| c.entry(scenario, bed.as_ref()));
    let to_store = match entry {
        None => None,
        Some(e) => match e.load() {
            Ok(None) => Some(e),
            Err(why) => {
                errln!("warning: {why}");
                Some(e)
            }
            Ok(Some(state)) => match bed.start_from(&state, true) {
                Ok(()) => {
                    if !quiet {
                        errln!("bed: the settled bed from {}", e.path.display());
                    }
                    None
                }
                Err(why) => {
                    errln!("warning: {}", e.unusable(&why.0));
                    bed = prepare()?;
                    Some(e)
                }
            },
        },
    };
    let (rd, _) = start_run(scenario, out)?;
    continue_run(
        scenario,
        name,
        rd,
        bed,
        threads,
        quiet,
        Start::Fresh(to_store),
    )
}

/// Runs `bed` (of `scenario`) into the temporary run directory `rd` and moves it into place:
/// from the start or from the checkpoint the bed was resumed from (`start`).
pub fn continue_run(
    scenario: &Scenario,
    name: &str,
    rd: RunDir,
    mut bed: Box<dyn TestBed>,
    threads: usize,
    quiet: bool,
    start: Start,
) -> Result<RunReport, CliError> {
    let (resume, bed_cache) = match start {
        Start::Fresh(entry) => (None, entry),
        Start::Resume(outputs) => (Some(outputs), None),
    };
    let dir = rd.path().to_path_buf();
    let out = rd.target().to_path_buf();
    let frames = FrameSpec {
        every: scenario.frame_every(),
        formats: &scenario.spec.output.frame_formats,
    };
    let mut progress = ProgressSink {
        frames_every: frames.every,
        formats: frames.formats,
        quiet,
        bar: None,
    };
    let observers = scenario.observers();
    let text = scenario.to_toml();
    let opts = RunOptions {
        resume,
        bed_cache,
        ..RunOptions::of_scenario(scenario, &text)
    };
    let output = regolith_io::run::run_with(
        bed.as_mut(),
        &dir,
        frames,
        observers,
        name,
        threads,
        &mut progress,
        &opts,
    )
    .map_err(run_error)?;
    if let Some(bar) = progress.bar.as_mut() {
        bar.finish();
    }
    if !quiet {
        for n in &output.notes {
            errln!("{n}");
        }
        if let Some((count, seconds)) = output.frames {
            errln!("frames: {count} written in {seconds:.3} s");
        }
        let (count, seconds, bytes) = output.checkpoints;
        if count > 0 {
            errln!(
                "checkpoints: {count} written in {seconds:.3} s ({:.2} MB each)",
                bytes as f64 / 1e6
            );
        }
    }
    finish_run(rd, &out, output.summary, scenario, quiet)
}

/// The progress bar on stderr and the frame-size warning, once the run knows its size.
struct ProgressSink<'a> {
    frames_every: Option<u64>,
    formats: &'a [String],
    quiet: bool,
    bar: Option<Progress>,
}

impl Sink for ProgressSink<'_> {
    fn start(&mut self, world: &World, total_steps: u64) {
        let grains = world.grain_count();
        warn_frame_disk(
            total_steps,
            self.frames_every,
            grains,
            self.formats,
            self.quiet,
        );
        self.bar = Some(Progress::new(total_steps, self.quiet));
    }

    fn resumed(&mut self, world: &mut World, total_steps: u64, done: u64) {
        let mut bar = Progress::new(total_steps, self.quiet);
        bar.update(done, world.time);
        self.bar = Some(bar);
    }

    fn progress(&mut self, done: u64, _total: u64, time: f64) {
        if let Some(bar) = self.bar.as_mut() {
            bar.update(done, time);
        }
    }
}

/// Frame output above which a run warns before it starts [bytes].
const FRAME_BYTES_WARNING: f64 = 300e6;

/// Warns when the frames of a run of `steps` steps (one every `every` steps and one at the
/// start, of `grains` grains in `formats`) would take more than [`FRAME_BYTES_WARNING`] of
/// disk (each format's measured size per grain, [`FrameFormat::bytes_per_grain`]).
fn warn_frame_disk(steps: u64, every: Option<u64>, grains: usize, formats: &[String], quiet: bool) {
    let count = every.map_or(0, |f| steps / f.max(1) + 1);
    let per_grain: f64 = formats
        .iter()
        .map(|f| FrameFormat::from_name(f).map_or(0.0, |f| f.bytes_per_grain))
        .sum();
    let bytes = count as f64 * grains as f64 * per_grain;
    if bytes > FRAME_BYTES_WARNING && !quiet {
        errln!(
            "warning: the frames will take about {:.0} MB of disk ({count} frames of {grains} \
             grains as {}); a larger output.frames interval or fewer output.frame_formats \
             take less",
            bytes / 1e6,
            formats.join(" + ")
        );
    }
}

/// Creates the temporary run directory and writes the resolved `scenario.toml` into it: the
/// first steps of every kind's run.
fn start_run(scenario: &Scenario, out: &Path) -> Result<(RunDir, PathBuf), CliError> {
    // Nothing has been simulated yet: an unusable --out (e.g. no permission) is bad input.
    let rd = RunDir::create(out).map_err(|e| {
        CliError::Input(format!(
            "--out = {}: cannot create the run directory: {e}",
            out.display()
        ))
    })?;
    let dir = rd.path().to_path_buf();
    let resolved = dir.join("scenario.toml");
    atomic_write(&resolved, scenario.to_toml().as_bytes())
        .map_err(|e| io_err("file", &resolved, e))?;
    Ok((rd, dir))
}

/// Writes `summary.json`, renames the run directory into place and, with `output.render`,
/// draws its pictures: the last steps of every kind's run.
fn finish_run(
    rd: RunDir,
    out: &Path,
    summary: serde_json::Map<String, serde_json::Value>,
    scenario: &Scenario,
    quiet: bool,
) -> Result<RunReport, CliError> {
    let sp = rd.path().join("summary.json");
    write_json(&sp, &serde_json::Value::Object(summary.clone()))
        .map_err(|e| io_err("file", &sp, e))?;
    // `out` was checked before the run; something may have taken its place since.
    crate::outdir::check_run_out(out).map_err(|e| match e {
        CliError::Input(m) | CliError::Runtime(m) => {
            CliError::Runtime(format!("the run's results were not kept: {m}"))
        }
    })?;
    let dir = rd.commit().map_err(|e| io_err("run directory", out, e))?;
    render_at_end(scenario, &dir, quiet)?;
    Ok(RunReport { dir, summary })
}

/// `output.render = true`: pictures of the finished run (as `regolith render`);
/// `output.photoelastic = true`: its photoelastic pictures (as `regolith photoelastic render`);
/// `output.report = true`: its browser page (as `regolith report`).
fn render_at_end(scenario: &Scenario, dir: &Path, quiet: bool) -> Result<(), CliError> {
    if scenario.spec.output.render {
        crate::render::cmd_render_dir(dir, quiet)?;
    }
    if scenario.spec.output.photoelastic {
        crate::photoelastic::render_dir(
            dir,
            "all",
            &scenario.photoelastic(),
            &dir.join("photoelastic"),
            quiet,
        )?;
    }
    // Last, so that the page shows the pictures drawn above.
    if scenario.spec.output.report {
        crate::report::write_dir(dir, quiet)?;
    }
    Ok(())
}
