//! `regolith run`: builds the scenario's world, steps it, samples its probe and writes the run
//! directory (through a temporary sibling, renamed at the end).

use crate::progress::Progress;
use crate::CliError;
use regolith::output::{atomic_write, write_frame_csv, write_json, CsvWriter, RunDir};
use regolith::scenario::Scenario;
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
    let mut built = scenario
        .build()
        .map_err(|e| CliError::Input(e.to_string()))?;
    for w in &built.warnings {
        eprintln!("warning: {w}");
    }
    let rd = RunDir::create(out).map_err(|e| io_err("run directory", out, e))?;
    let dir = rd.path().to_path_buf();
    let resolved = dir.join("scenario.toml");
    atomic_write(&resolved, scenario.to_toml().as_bytes())
        .map_err(|e| io_err("file", &resolved, e))?;
    let ts_path = dir.join("timeseries.csv");
    let columns = built.probe.columns();
    let mut ts = CsvWriter::create(&ts_path, &columns).map_err(|e| io_err("file", &ts_path, e))?;
    let frames_dir = dir.join("frames");
    if built.frame_every.is_some() {
        std::fs::create_dir(&frames_dir).map_err(|e| io_err("directory", &frames_dir, e))?;
    }
    let world = &mut built.world;
    let probe = &mut built.probe;
    let total = built.total_steps;
    let mut frame_no = 0usize;
    let mut write_frame = |world: &regolith::World| -> Result<(), CliError> {
        let p = frames_dir.join(format!("{frame_no:06}.csv"));
        frame_no += 1;
        write_frame_csv(&p, world).map_err(|e| io_err("frame", &p, e))
    };
    let ts_err = |e| io_err("file", &ts_path, e);
    ts.row(&probe.sample(world)).map_err(ts_err)?;
    if built.frame_every.is_some() {
        write_frame(world)?;
    }
    let mut progress = Progress::new(total, quiet);
    let start = Instant::now();
    for step in 1..=total {
        world.step().map_err(|e| CliError::Runtime(e.to_string()))?;
        if step.is_multiple_of(built.sample_every) || step == total {
            ts.row(&probe.sample(world)).map_err(ts_err)?;
        }
        if built.frame_every.is_some_and(|f| step.is_multiple_of(f)) {
            write_frame(world)?;
        }
        progress.update(step, world.time);
    }
    let wall = start.elapsed().as_secs_f64();
    progress.finish();
    ts.finish().map_err(ts_err)?;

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
    for (k, v) in probe.summary(world) {
        // Counts print as integers.
        let value = if v.fract() == 0.0 && v.abs() < 1e15 {
            (v as i64).into()
        } else {
            v.into()
        };
        summary.insert(k.into(), value);
    }
    let sp = dir.join("summary.json");
    write_json(&sp, &serde_json::Value::Object(summary.clone()))
        .map_err(|e| io_err("file", &sp, e))?;
    let dir = rd.commit().map_err(|e| io_err("run directory", out, e))?;
    Ok(RunReport { dir, summary })
}
