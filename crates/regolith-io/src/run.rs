//! The one run loop: a [`TestBed`] runs into a run directory through the output sinks
//! (`timeseries.csv`, frames, whole tables), plus any sink of the caller (progress). The caller
//! owns the directory (created, committed, removed on interruption); this writes into it.

use crate::output::{CsvWriter, FrameWriter};
use regolith_engine::World;
use regolith_testbeds::observe::probe::Probe;
use regolith_testbeds::params::RunError;
use regolith_testbeds::testbed::{Figure, RunFacts, Sink, TestBed};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a finished run gives its caller.
pub struct RunOutput {
    /// `summary.json` figures, in the test bed's order.
    pub summary: serde_json::Map<String, serde_json::Value>,
    /// Frames written and the wall time spent on them [s], when frames were asked for.
    pub frames: Option<(usize, f64)>,
    /// Remarks about the finished run for the user.
    pub notes: Vec<String>,
}

/// Frames of a run: world steps between frames and their formats (`output.frame_formats`).
pub struct FrameSpec<'a> {
    /// World steps between frames; `None`: no frames.
    pub every: Option<u64>,
    /// Formats of each frame.
    pub formats: &'a [String],
}

fn write_error(what: &str, path: &Path, e: std::io::Error) -> String {
    format!("cannot write {what} {}: {e}", path.display())
}

/// Runs `bed` into `dir`: `timeseries.csv` (the bed's columns, then those of `observers`),
/// the frames of `frames`, the bed's tables and the summary figures. `extra` sees every call
/// first (the CLI's progress).
pub fn run(
    bed: &mut dyn TestBed,
    dir: &Path,
    frames: FrameSpec,
    observers: Vec<(&'static str, Box<dyn Probe>)>,
    name: &str,
    threads: usize,
    extra: &mut dyn Sink,
) -> Result<RunOutput, RunError> {
    let mut series = Timeseries::create(&dir.join("timeseries.csv"), &bed.columns(), observers)?;
    let mut frame_sink = Frames::new(dir, frames)?;
    let mut tables = Tables { dir };
    let start = Instant::now();
    {
        let mut all = Tee(vec![extra, &mut series, &mut frame_sink, &mut tables]);
        bed.run(&mut all)?;
        all.check().map_err(RunError::Output)?;
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    let added = series.finish()?;
    frame_sink.finish()?;
    let facts = RunFacts {
        name: name.to_string(),
        threads,
        wall_seconds,
    };
    let mut figures = bed.summary(&facts);
    figures.extend(added);
    Ok(RunOutput {
        summary: summary_json(figures),
        frames: frame_sink.writer.as_ref().map(|w| (w.count(), w.seconds())),
        notes: bed.notes(),
    })
}

/// The figures as JSON: [`Figure::Value`]s that are whole numbers as integers.
pub fn summary_json(figures: Vec<(String, Figure)>) -> serde_json::Map<String, serde_json::Value> {
    figures
        .into_iter()
        .map(|(k, f)| {
            let v = match f {
                Figure::Value(v) if v.fract() == 0.0 && v.abs() < 1e15 => (v as i64).into(),
                Figure::Value(v) | Figure::Real(v) => v.into(),
                Figure::Flag(b) => b.into(),
                Figure::Text(t) => t.into(),
            };
            (k, v)
        })
        .collect()
}

/// Every call goes to each sink in turn; the first error wins.
struct Tee<'a>(Vec<&'a mut dyn Sink>);

impl Sink for Tee<'_> {
    fn prepare(&mut self, world: &mut World) {
        self.0.iter_mut().for_each(|s| s.prepare(world));
    }
    fn sampled(&mut self, world: &World) {
        self.0.iter_mut().for_each(|s| s.sampled(world));
    }
    fn start(&mut self, world: &World, total_steps: u64) {
        self.0.iter_mut().for_each(|s| s.start(world, total_steps));
    }
    fn row(&mut self, values: &[f64]) -> Result<(), String> {
        self.0.iter_mut().try_for_each(|s| s.row(values))
    }
    fn step(&mut self, world: &World) {
        self.0.iter_mut().for_each(|s| s.step(world));
    }
    fn sample(&mut self, world: &World) {
        self.0.iter_mut().for_each(|s| s.sample(world));
    }
    fn drive_started(&mut self, step: u64) {
        self.0.iter_mut().for_each(|s| s.drive_started(step));
    }
    fn progress(&mut self, done: u64, total: u64, time: f64) {
        self.0
            .iter_mut()
            .for_each(|s| s.progress(done, total, time));
    }
    fn table(&mut self, file: &str, columns: &[&str], rows: &[Vec<f64>]) -> Result<(), String> {
        self.0
            .iter_mut()
            .try_for_each(|s| s.table(file, columns, rows))
    }
    fn check(&mut self) -> Result<(), String> {
        self.0.iter_mut().try_for_each(|s| s.check())
    }
}

/// `timeseries.csv`: the bed's rows, each followed by the added observers' values of the
/// same sample (taken at [`Sink::sampled`], joined when the row arrives).
struct Timeseries {
    path: PathBuf,
    writer: Option<CsvWriter>,
    observers: Vec<(&'static str, Box<dyn Probe>)>,
    /// Observer values of samples whose bed row has not arrived yet.
    pending: VecDeque<Vec<f64>>,
    /// The observers' summary figures at the last sample.
    figures: Vec<(String, Figure)>,
}

impl Timeseries {
    fn create(
        path: &Path,
        columns: &[&str],
        observers: Vec<(&'static str, Box<dyn Probe>)>,
    ) -> Result<Self, RunError> {
        let mut all: Vec<String> = columns.iter().map(|c| c.to_string()).collect();
        for (name, o) in &observers {
            // Every probe's first column is `t`, which the bed's row already has.
            all.extend(o.columns().iter().skip(1).map(|c| added_name(name, c)));
        }
        let all: Vec<&str> = all.iter().map(String::as_str).collect();
        let writer = CsvWriter::create(path, &all)
            .map_err(|e| RunError::Output(write_error("file", path, e)))?;
        Ok(Timeseries {
            path: path.to_path_buf(),
            writer: Some(writer),
            observers,
            pending: VecDeque::new(),
            figures: Vec::new(),
        })
    }

    /// Closes the file; gives the observers' summary figures.
    fn finish(&mut self) -> Result<Vec<(String, Figure)>, RunError> {
        if !self.pending.is_empty() {
            return Err(RunError::Output(format!(
                "{}: {} observer samples have no row of the test bed",
                self.path.display(),
                self.pending.len()
            )));
        }
        if let Some(w) = self.writer.take() {
            w.finish()
                .map_err(|e| RunError::Output(write_error("file", &self.path, e)))?;
        }
        Ok(std::mem::take(&mut self.figures))
    }
}

impl Sink for Timeseries {
    fn prepare(&mut self, world: &mut World) {
        for (_, o) in self.observers.iter_mut() {
            o.attach(world);
        }
    }

    fn sampled(&mut self, world: &World) {
        if self.observers.is_empty() {
            return;
        }
        let mut values = Vec::new();
        self.figures.clear();
        for (name, o) in self.observers.iter_mut() {
            values.extend(o.sample(world).into_iter().skip(1));
            self.figures.extend(
                o.summary(world)
                    .into_iter()
                    .map(|(k, v)| (added_name(name, k), Figure::Value(v))),
            );
        }
        self.pending.push_back(values);
    }

    fn row(&mut self, values: &[f64]) -> Result<(), String> {
        let Some(w) = self.writer.as_mut() else {
            return Ok(());
        };
        let result = if self.observers.is_empty() {
            w.row(values)
        } else {
            let Some(added) = self.pending.pop_front() else {
                return Err(format!(
                    "{}: a row of the test bed came without its observer sample",
                    self.path.display()
                ));
            };
            w.row(&[values, &added].concat())
        };
        result.map_err(|e| write_error("file", &self.path, e))
    }
}

/// The name of an added observer's column or figure: `OBSERVER.NAME`, unless the observer
/// already starts its names with its own (`energy_kinetic`).
fn added_name(observer: &str, name: &str) -> String {
    match name.strip_prefix(observer) {
        Some(rest) if rest.starts_with('_') => name.to_string(),
        _ => format!("{observer}.{name}"),
    }
}

/// Whole tables (`profile.csv`, `timeseries_filtered.csv`) beside `timeseries.csv`.
struct Tables<'a> {
    dir: &'a Path,
}

impl Sink for Tables<'_> {
    fn table(&mut self, file: &str, columns: &[&str], rows: &[Vec<f64>]) -> Result<(), String> {
        let path = self.dir.join(file);
        let err = |e| write_error("file", &path, e);
        let mut w = CsvWriter::create(&path, columns).map_err(err)?;
        for r in rows {
            w.row(r).map_err(err)?;
        }
        w.finish().map_err(err)
    }
}

/// Frames every `every` world steps, in the run's formats. Test beds that step one step at a
/// time call [`Sink::step`]: a frame when the step count is a multiple of the interval. Those
/// that call back once per sample call [`Sink::sample`]: a frame once the world has reached
/// the next frame's step.
struct Frames {
    writer: Option<FrameWriter>,
    every: Option<u64>,
    /// Step of the next frame written by [`Sink::sample`].
    due: u64,
    error: Option<String>,
}

impl Frames {
    fn new(dir: &Path, spec: FrameSpec) -> Result<Self, RunError> {
        let writer =
            match spec.every {
                Some(_) => Some(FrameWriter::new(dir, spec.formats).map_err(|e| {
                    RunError::Output(write_error("directory", &dir.join("frames"), e))
                })?),
                None => None,
            };
        Ok(Frames {
            writer,
            every: spec.every,
            due: 0,
            error: None,
        })
    }

    fn write(&mut self, world: &World) {
        if self.error.is_some() {
            return;
        }
        if let Some(w) = self.writer.as_mut() {
            if let Err((p, e)) = w.write(world) {
                self.error = Some(write_error("frame", &p, e));
            }
        }
    }

    fn finish(&mut self) -> Result<(), RunError> {
        match &self.writer {
            Some(w) => w
                .finish()
                .map_err(|(p, e)| RunError::Output(write_error("file", &p, e))),
            None => Ok(()),
        }
    }
}

impl Sink for Frames {
    /// The first frame shows the world at the start.
    fn start(&mut self, world: &World, _total_steps: u64) {
        self.sample(world);
    }

    fn step(&mut self, world: &World) {
        if self.every.is_some_and(|f| world.steps.is_multiple_of(f)) {
            self.write(world);
        }
    }

    fn sample(&mut self, world: &World) {
        if let Some(f) = self.every {
            if world.steps >= self.due {
                self.write(world);
                self.due = (world.steps / f + 1) * f;
            }
        }
    }

    fn drive_started(&mut self, step: u64) {
        if let Some(w) = self.writer.as_mut() {
            w.start_drive(step);
        }
    }

    fn check(&mut self) -> Result<(), String> {
        self.error.take().map_or(Ok(()), Err)
    }
}
