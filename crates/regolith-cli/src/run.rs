//! `regolith run`: builds the scenario's world, steps it, samples its probe and writes the run
//! directory (through a temporary sibling, renamed at the end).

use crate::progress::Progress;
use crate::CliError;
use regolith_engine::World;
use regolith_io::output::{atomic_write, write_json, CsvWriter, FrameWriter, RunDir};
use regolith_io::scenario::{Appendage, Built, Prepared, Scenario, WheelBuilt};
use regolith_testbeds::column::ProfileRow;
use regolith_testbeds::observe::wheel::{filter_rows, COLUMNS as WHEEL_COLUMNS};
use regolith_testbeds::params::RunError;
use std::path::{Path, PathBuf};
use std::time::Instant;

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

/// Runs `scenario` (named `name`) into `out`.
pub fn execute(
    scenario: &Scenario,
    name: &str,
    out: &Path,
    threads: usize,
    quiet: bool,
) -> Result<RunReport, CliError> {
    let prepared = scenario
        .prepare()
        .map_err(|e| CliError::Input(e.to_string()))?;
    match prepared {
        Prepared::Steps(built) => execute_steps(scenario, name, out, threads, quiet, *built),
        Prepared::Wheel(w) => execute_wheel(scenario, name, out, threads, quiet, *w),
        Prepared::Appendage(a) => execute_appendage(scenario, name, out, threads, quiet, &a),
    }
}

/// Writes frames every `every` world steps (in `output.frame_formats`) and remembers the first
/// error (the engine's per-step callbacks cannot return one).
struct Frames {
    writer: Option<FrameWriter>,
    every: Option<u64>,
    /// Step of the next frame written by [`Frames::after_sample`] (0: the first sample
    /// writes one).
    due: u64,
    error: Option<CliError>,
}

impl Frames {
    /// Frames in `formats` (`output.frame_formats`).
    fn with_formats(dir: &Path, every: Option<u64>, formats: &[String]) -> Result<Self, CliError> {
        let writer = match every {
            Some(_) => Some(
                FrameWriter::new(dir, formats)
                    .map_err(|e| io_err("directory", &dir.join("frames"), e))?,
            ),
            None => None,
        };
        Ok(Frames {
            writer,
            every,
            due: 0,
            error: None,
        })
    }

    /// The drive phase started at world step `step`: later frames carry their drive time.
    fn start_drive(&mut self, step: u64) {
        if let Some(w) = self.writer.as_mut() {
            w.start_drive(step);
        }
    }

    fn write(&mut self, world: &World) {
        if self.error.is_some() {
            return;
        }
        if let Some(w) = self.writer.as_mut() {
            if let Err((p, e)) = w.write(world) {
                self.error = Some(io_err("frame", &p, e));
            }
        }
    }

    /// After a step: a frame when the world's step count is a multiple of the interval.
    fn after_step(&mut self, world: &World) {
        if self.every.is_some_and(|f| world.steps.is_multiple_of(f)) {
            self.write(world);
        }
    }

    /// After a sample (appendage kinds call back once per sample, not per step): a frame once
    /// the world has reached the next frame's step.
    fn after_sample(&mut self, world: &World) {
        if let Some(f) = self.every {
            if world.steps >= self.due {
                self.write(world);
                self.due = (world.steps / f + 1) * f;
            }
        }
    }

    fn check(&mut self) -> Result<(), CliError> {
        self.error.take().map_or(Ok(()), Err)
    }

    /// Says on stderr how many frames were written and the wall time spent on them (timing
    /// stays out of summary.json, which reruns reproduce byte for byte).
    fn report(&self, quiet: bool) {
        if let (Some(w), false) = (&self.writer, quiet) {
            errln!("frames: {} written in {:.3} s", w.count(), w.seconds());
        }
    }

    /// Writes `frames.pvd`.
    fn finish(&mut self) -> Result<(), CliError> {
        self.check()?;
        match &self.writer {
            Some(w) => w.finish().map_err(|(p, e)| io_err("file", &p, e)),
            None => Ok(()),
        }
    }
}

/// Frame output above which a run warns before it starts [bytes].
const FRAME_BYTES_WARNING: f64 = 300e6;

/// Warns when the frames of a run of `steps` steps (one every `every` steps and one at the
/// start, of `grains` grains in `formats`) would take more than [`FRAME_BYTES_WARNING`] of
/// disk. Sizes per grain measured on a settled bed of 1,036 grains: 177 B in CSV, 137 B in VTP
/// (contacts included), 401 B in the contact table (two contacts per grain); rounded up.
fn warn_frame_disk(steps: u64, every: Option<u64>, grains: usize, formats: &[String], quiet: bool) {
    let count = every.map_or(0, |f| steps / f.max(1) + 1);
    let per_grain: f64 = formats
        .iter()
        .map(|f| match f.as_str() {
            "csv" => 180.0,
            "vtp" => 140.0,
            "contacts" => 420.0,
            _ => 0.0,
        })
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

/// `output.render = true`: pictures of the finished run (as `regolith render`).
fn render_at_end(scenario: &Scenario, dir: &Path, quiet: bool) -> Result<(), CliError> {
    if !scenario.spec.output.render {
        return Ok(());
    }
    crate::cmd_render_dir(dir, quiet)
}

/// Inserts figures into a summary, counts as integers.
fn insert_figures(summary: &mut serde_json::Map<String, serde_json::Value>, figs: &[(&str, f64)]) {
    for (k, v) in figs {
        let value = if v.fract() == 0.0 && v.abs() < 1e15 {
            (*v as i64).into()
        } else {
            (*v).into()
        };
        summary.insert((*k).into(), value);
    }
}

/// The wheel test bed: settle phase, then drive phase; raw and filtered time series.
fn execute_wheel(
    scenario: &Scenario,
    name: &str,
    out: &Path,
    threads: usize,
    quiet: bool,
    built: WheelBuilt,
) -> Result<RunReport, CliError> {
    for w in &built.warnings {
        errln!("warning: {w}");
    }
    let WheelBuilt {
        mut sim,
        filter,
        settle_steps,
        drive_steps,
        frame_every,
        critical_dt,
        ..
    } = built;
    let (rd, dir) = start_run(scenario, out)?;
    let ts_path = dir.join("timeseries.csv");
    let ts_err = |e| io_err("file", &ts_path, e);
    let mut ts = CsvWriter::create(&ts_path, &WHEEL_COLUMNS).map_err(ts_err)?;
    let formats = &scenario.spec.output.frame_formats;
    let steps = settle_steps + drive_steps;
    warn_frame_disk(steps, frame_every, sim.world.grain_count(), formats, quiet);
    let mut frames = Frames::with_formats(&dir, frame_every, formats)?;
    if frame_every.is_some() {
        frames.write(&sim.world);
    }
    let sim_err = |e: regolith_engine::SimError| CliError::Runtime(e.to_string());
    // Progress over the longest settle phase plus the drive phase.
    let mut progress = Progress::new(settle_steps + drive_steps, quiet);
    let start = Instant::now();
    let settle = sim
        .settle(|world| {
            frames.after_step(world);
            progress.update(world.steps, world.time);
        })
        .map_err(sim_err)?;
    frames.check()?;
    let drive_start = sim.world.steps;
    frames.start_drive(drive_start);
    let chunk = 256;
    while !sim.finished() {
        let rows = sim
            .drive_steps(chunk, |world| {
                frames.after_step(world);
                progress.update(settle_steps + (world.steps - drive_start), world.time);
            })
            .map_err(sim_err)?;
        frames.check()?;
        for r in &rows {
            ts.row(&r.values()).map_err(ts_err)?;
        }
    }
    let wall = start.elapsed().as_secs_f64();
    progress.finish();
    ts.finish().map_err(ts_err)?;
    let reached_end = sim.reached_bed_end();
    if reached_end && !quiet {
        errln!(
            "note: the wheel reached the end of the bed (lug tips within ten grain radii of \
             the wall) after {:.3} s of drive; the drive phase stopped there",
            sim.world.time - settle.time
        );
    }
    frames.finish()?;

    let mut run = sim.finish();
    run.summary.wall_seconds = wall;
    let fp = dir.join("timeseries_filtered.csv");
    let fp_err = |e| io_err("file", &fp, e);
    let filtered = filter_rows(&run.rows, filter.window(), filter.order())
        .map_err(|e| CliError::Input(format!("filter.window: {e}")))?;
    let mut fw = CsvWriter::create(&fp, &WHEEL_COLUMNS).map_err(fp_err)?;
    for r in &filtered {
        fw.row(&r.values()).map_err(fp_err)?;
    }
    fw.finish().map_err(fp_err)?;

    let world = &sim.world;
    let mut summary = serde_json::Map::new();
    summary.insert("scenario".into(), scenario.kind.name().into());
    insert_figures(&mut summary, &run.summary.pairs());
    summary.insert("name".into(), name.into());
    summary.insert("threads".into(), threads.into());
    summary.insert("dt".into(), scenario.spec.dt.into());
    summary.insert("critical_dt".into(), critical_dt.into());
    let rate = world.grain_count() as f64 * world.steps as f64 / wall.max(1e-12);
    summary.insert("grain_steps_per_second".into(), rate.into());
    summary.insert("settle_time".into(), settle.time.into());
    summary.insert("settle_rested".into(), settle.rested.into());
    summary.insert("surface_height".into(), settle.surface.into());
    summary.insert("settle_wheel_force_y".into(), settle.wheel_force_y.into());
    summary.insert("drive_time".into(), (world.time - settle.time).into());
    summary.insert("reached_bed_end".into(), reached_end.into());
    summary.insert("samples".into(), run.rows.len().into());
    summary.insert("filter_window".into(), filter.window().into());
    summary.insert("filter_order".into(), filter.order().into());
    frames.report(quiet);
    finish_run(rd, out, summary, scenario, quiet)
}

/// `pendulum`, `projectile`, `column`: the engine runs the phases; rows, summary (and a
/// column's `profile.csv`) are written at the end.
fn execute_appendage(
    scenario: &Scenario,
    name: &str,
    out: &Path,
    threads: usize,
    quiet: bool,
    appendage: &Appendage,
) -> Result<RunReport, CliError> {
    for w in scenario.interval_warnings() {
        errln!("warning: {w}");
    }
    let (rd, dir) = start_run(scenario, out)?;
    let formats = &scenario.spec.output.frame_formats;
    let mut frames = Frames::with_formats(&dir, scenario.frame_every(), formats)?;
    let mut progress: Option<Progress> = None;
    let mut grains = 0;
    let mut steps = 0;
    let start = Instant::now();
    let run = appendage
        .run(|p| {
            if p.phase == regolith_testbeds::params::Phase::Drive {
                frames.start_drive(p.world.steps);
            }
            frames.after_sample(p.world);
            progress
                .get_or_insert_with(|| {
                    let every = scenario.frame_every();
                    let n = p.world.grain_count();
                    warn_frame_disk(p.total_steps, every, n, formats, quiet);
                    Progress::new(p.total_steps, quiet)
                })
                .update(p.step, p.world.time);
            grains = p.world.grain_count();
            steps = p.step;
        })
        .map_err(|e| match e {
            RunError::Param(e) => CliError::Input(e.to_string()),
            RunError::Sim(e) => CliError::Runtime(e.to_string()),
        })?;
    frames.check()?;
    let wall = start.elapsed().as_secs_f64();
    if let Some(p) = progress.as_mut() {
        p.finish();
    }
    let ts_path = dir.join("timeseries.csv");
    let ts_err = |e| io_err("file", &ts_path, e);
    let mut ts = CsvWriter::create(&ts_path, &run.columns).map_err(ts_err)?;
    for r in &run.rows {
        ts.row(r).map_err(ts_err)?;
    }
    ts.finish().map_err(ts_err)?;
    if let Some(profile) = &run.profile {
        let pp = dir.join("profile.csv");
        let pp_err = |e| io_err("file", &pp, e);
        let mut pw = CsvWriter::create(&pp, &ProfileRow::COLUMNS).map_err(pp_err)?;
        for r in profile {
            pw.row(&[r.t, r.x, r.h]).map_err(pp_err)?;
        }
        pw.finish().map_err(pp_err)?;
    }
    let mut summary = serde_json::Map::new();
    summary.insert("scenario".into(), scenario.kind.name().into());
    summary.insert("grains".into(), grains.into());
    summary.insert("steps".into(), steps.into());
    summary.insert("sim_time".into(), (steps as f64 * appendage.dt()).into());
    insert_figures(&mut summary, &run.summary);
    summary.insert("wall_seconds".into(), wall.into());
    summary.insert("name".into(), name.into());
    summary.insert("threads".into(), threads.into());
    summary.insert("dt".into(), appendage.dt().into());
    let rate = grains as f64 * steps as f64 / wall.max(1e-12);
    summary.insert("grain_steps_per_second".into(), rate.into());
    frames.finish()?;
    frames.report(quiet);
    finish_run(rd, out, summary, scenario, quiet)
}

/// Kinds stepped by the generic loop (`bed`, `custom`).
fn execute_steps(
    scenario: &Scenario,
    name: &str,
    out: &Path,
    threads: usize,
    quiet: bool,
    mut built: Built,
) -> Result<RunReport, CliError> {
    for w in &built.warnings {
        errln!("warning: {w}");
    }
    let (rd, dir) = start_run(scenario, out)?;
    let ts_path = dir.join("timeseries.csv");
    let columns = built.probe.columns();
    let mut ts = CsvWriter::create(&ts_path, &columns).map_err(|e| io_err("file", &ts_path, e))?;
    let formats = &scenario.spec.output.frame_formats;
    let grains = built.world.grain_count();
    warn_frame_disk(built.total_steps, built.frame_every, grains, formats, quiet);
    let mut frames = Frames::with_formats(&dir, built.frame_every, formats)?;
    // No drive phase: the whole run counts as the drive (drive time = simulated time).
    frames.start_drive(0);
    let world = &mut built.world;
    let probe = &mut built.probe;
    let total = built.total_steps;
    let ts_err = |e| io_err("file", &ts_path, e);
    ts.row(&probe.sample(world)).map_err(ts_err)?;
    if built.frame_every.is_some() {
        frames.write(world);
        frames.check()?;
    }
    let mut progress = Progress::new(total, quiet);
    let start = Instant::now();
    for step in 1..=total {
        world.step().map_err(|e| CliError::Runtime(e.to_string()))?;
        if step.is_multiple_of(built.sample_every) || step == total {
            ts.row(&probe.sample(world)).map_err(ts_err)?;
        }
        if built.frame_every.is_some_and(|f| step.is_multiple_of(f)) {
            frames.write(world);
            frames.check()?;
        }
        progress.update(step, world.time);
    }
    let wall = start.elapsed().as_secs_f64();
    progress.finish();
    ts.finish().map_err(ts_err)?;
    frames.finish()?;

    let mut summary = serde_json::Map::new();
    let s = &scenario.spec;
    summary.insert("scenario".into(), scenario.kind.name().into());
    summary.insert("name".into(), name.into());
    summary.insert("grains".into(), world.grain_count().into());
    summary.insert("steps".into(), world.steps.into());
    summary.insert("sim_time".into(), world.time.into());
    summary.insert("wall_seconds".into(), wall.into());
    summary.insert("threads".into(), threads.into());
    summary.insert("dt".into(), s.dt.into());
    summary.insert("critical_dt".into(), built.critical_dt.into());
    let rate = world.grain_count() as f64 * world.steps as f64 / wall.max(1e-12);
    summary.insert("grain_steps_per_second".into(), rate.into());
    insert_figures(&mut summary, &probe.summary(world));
    frames.report(quiet);
    finish_run(rd, out, summary, scenario, quiet)
}
