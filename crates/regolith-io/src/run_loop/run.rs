//! The one run loop: a [`TestBed`] runs into a run directory through the output sinks
//! (`timeseries.csv`, frames, whole tables), plus any sink of the caller (progress). The caller
//! owns the directory (created, committed, removed on interruption); this writes into it.

use crate::checkpoint::{Checkpoint, SavePoint, SavedState, CHECKPOINT_FILE};
use crate::output::{CsvWriter, FrameWriter};
use regolith_engine::state::{StateError, StateReader, StateWriter};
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
    /// Frames written and the wall time spent on them \[s\], when frames were asked for.
    pub frames: Option<(usize, f64)>,
    /// Remarks about the finished run for the user.
    pub notes: Vec<String>,
    /// Checkpoints written: count, wall time spent on them \[s\] and bytes of the last.
    pub checkpoints: (usize, f64, u64),
}

/// Checkpoints and resumption of a run (`output.checkpoint`, `regolith run --resume`).
#[derive(Clone, Debug, Default)]
pub struct RunOptions<'a> {
    /// Wall-clock seconds between checkpoints; `None`: none, unless `auto_checkpoint`.
    pub checkpoint_every: Option<f64>,
    /// Without `checkpoint_every`, checkpoint every [`AUTO_CHECKPOINT_SECONDS`] when the run
    /// is long ([`AUTO_CHECKPOINT_GRAIN_STEPS`]); for beds that can resume.
    pub auto_checkpoint: bool,
    /// The resolved scenario the checkpoints belong to.
    pub scenario: &'a str,
    /// The outputs' state of the checkpoint this run resumes from (the bed was resumed by
    /// the caller, [`TestBed::resume`]).
    pub resume: Option<&'a [u8]>,
    /// Moments whose state is written into the run directory (`output.save_state`).
    pub save_state: Vec<SavePoint>,
    /// Stop the run (with [`STOPPED`]) once every state of `save_state` is written
    /// (`regolith state save`).
    pub stop_after_states: bool,
    /// Where the bed's settled state goes for other runs of the same bed (a run that
    /// settles anew; [`crate::bed_cache`]).
    pub bed_cache: Option<crate::bed_cache::Entry>,
}

impl<'a> RunOptions<'a> {
    /// The options a scenario's own keys ask for (`output.checkpoint`, `output.save_state`);
    /// `text` is its resolved TOML.
    pub fn of_scenario(scenario: &crate::scenario::Scenario, text: &'a str) -> Self {
        let checkpoint = scenario.spec.output.checkpoint;
        RunOptions {
            checkpoint_every: checkpoint.filter(|&c| c > 0.0),
            auto_checkpoint: checkpoint.is_none(),
            scenario: text,
            resume: None,
            save_state: scenario
                .spec
                .output
                .save_state
                .iter()
                .filter_map(|s| SavePoint::parse(s))
                .collect(),
            stop_after_states: false,
            bed_cache: None,
        }
    }
}

/// The error of a run stopped after its states were saved ([`RunOptions::stop_after_states`]).
pub const STOPPED: &str = "stopped: the states asked for are saved";

/// Checkpoint interval of long runs that do not set `output.checkpoint` \[s\].
pub const AUTO_CHECKPOINT_SECONDS: f64 = 60.0;
/// Grain-steps above which a run counts as long (a few minutes at the measured rates).
pub const AUTO_CHECKPOINT_GRAIN_STEPS: f64 = 3e9;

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
    let opts = RunOptions::default();
    run_with(bed, dir, frames, observers, name, threads, extra, &opts)
}

fn state_error(what: &Path, e: StateError) -> RunError {
    RunError::Input(format!("{}: {e}", what.display()))
}

/// [`run`] with checkpoints, or resumed from one (`opts`). A run that finishes removes its
/// checkpoint, so that its directory holds what an uninterrupted run's does.
#[allow(clippy::too_many_arguments)]
pub fn run_with(
    bed: &mut dyn TestBed,
    dir: &Path,
    frames: FrameSpec,
    observers: Vec<(&'static str, Box<dyn Probe>)>,
    name: &str,
    threads: usize,
    extra: &mut dyn Sink,
    opts: &RunOptions,
) -> Result<RunOutput, RunError> {
    let series_path = dir.join("timeseries.csv");
    let ckpt_path = dir.join(CHECKPOINT_FILE);
    let (mut series, mut frame_sink, prior) = match opts.resume {
        None => (
            Timeseries::create(&series_path, &bed.columns(), observers)?,
            Frames::new(dir, frames)?,
            0.0,
        ),
        Some(state) => {
            let mut r = StateReader::new(state);
            let series = Timeseries::resume(&series_path, &bed.columns(), observers, &mut r)?;
            let mut frames = Frames::new(dir, frames)?;
            let prior = frames
                .load_state(&mut r)
                .and_then(|_| r.f64())
                .and_then(|p| r.finish().map(|_| p))
                .map_err(|e| state_error(&ckpt_path, e))?;
            (series, frames, prior)
        }
    };
    let mut tables = Tables { dir };
    let mut ckpt = Checkpointer {
        path: ckpt_path.clone(),
        every: opts.checkpoint_every,
        auto: opts.auto_checkpoint && bed.resumable(),
        last: Instant::now(),
        scenario: opts.scenario.to_string(),
        name: name.to_string(),
        count: 0,
        seconds: 0.0,
        bytes: 0,
        dir: dir.to_path_buf(),
        wanted: opts.save_state.clone(),
        stop: opts.stop_after_states,
        due: None,
        prior,
        started: Instant::now(),
    };
    let start = Instant::now();
    let mut notes = Vec::new();
    {
        let mut all = Outputs {
            extra,
            series: &mut series,
            frames: &mut frame_sink,
            tables: &mut tables,
            ckpt: &mut ckpt,
            extra_due: false,
            ckpt_due: false,
            extra_state: false,
            cache: opts.bed_cache.clone(),
            cache_due: false,
            cache_note: None,
        };
        bed.run(&mut all)?;
        all.check().map_err(RunError::Output)?;
        notes.extend(all.cache_note);
    }
    // A resumed run's wall time counts the time before its checkpoint too.
    let wall_seconds = prior + start.elapsed().as_secs_f64();
    let added = series.finish()?;
    frame_sink.finish()?;
    match std::fs::remove_file(&ckpt_path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(RunError::Output(format!(
                "cannot remove {}: {e}",
                ckpt_path.display()
            )))
        }
        _ => {}
    }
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
        notes: notes.into_iter().chain(bed.notes()).collect(),
        checkpoints: (ckpt.count, ckpt.seconds, ckpt.bytes),
    })
}

/// When and where checkpoints go.
struct Checkpointer {
    path: PathBuf,
    every: Option<f64>,
    auto: bool,
    last: Instant,
    scenario: String,
    name: String,
    count: usize,
    seconds: f64,
    bytes: u64,
    /// The run directory (saved states go there).
    dir: PathBuf,
    /// States still to save.
    wanted: Vec<SavePoint>,
    stop: bool,
    /// The wanted state [`Sink::state_wanted`] found, and the time it was asked at.
    due: Option<(usize, f64)>,
    /// Wall time of the run before this process resumed it [s], and when this one began.
    prior: f64,
    started: Instant,
}

impl Checkpointer {
    /// The wanted state at this moment, if one is.
    fn wanted_now(&self, label: &str, time: f64) -> Option<usize> {
        self.wanted.iter().position(|p| match p {
            SavePoint::Settled => label == "settled",
            SavePoint::End => label == "end",
            SavePoint::Time(t) => label == "time" && time >= *t - 1e-12,
        })
    }

    /// The run's size is known: a long run without `output.checkpoint` gets the default.
    fn sized(&mut self, world: &World, total_steps: u64) {
        if self.every.is_none()
            && self.auto
            && world.grain_count() as f64 * total_steps as f64 > AUTO_CHECKPOINT_GRAIN_STEPS
        {
            self.every = Some(AUTO_CHECKPOINT_SECONDS);
        }
    }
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

/// The run loop's sinks: every call goes to each in turn (the caller's first), the first
/// error wins; checkpoints gather the outputs' state and write the file.
struct Outputs<'a> {
    extra: &'a mut dyn Sink,
    series: &'a mut Timeseries,
    frames: &'a mut Frames,
    tables: &'a mut Tables<'a>,
    ckpt: &'a mut Checkpointer,
    /// Which of the caller's sink and the checkpoint file asked for the checkpoint due now.
    extra_due: bool,
    ckpt_due: bool,
    /// The caller's sink asked for the state due now ([`Sink::state_wanted`]).
    extra_state: bool,
    /// The bed cache's entry for the settled state, until it is written.
    cache: Option<crate::bed_cache::Entry>,
    /// The state due now is the settled one the cache wants.
    cache_due: bool,
    /// Why the cache could not take the settled state (a warning for the user).
    cache_note: Option<String>,
}

impl Outputs<'_> {
    fn each(&mut self) -> [&mut dyn Sink; 4] {
        [
            &mut *self.extra,
            &mut *self.series,
            &mut *self.frames,
            &mut *self.tables,
        ]
    }
}

impl Sink for Outputs<'_> {
    fn prepare(&mut self, world: &mut World) {
        self.each().into_iter().for_each(|s| s.prepare(world));
    }
    fn sampled(&mut self, world: &World) {
        self.each().into_iter().for_each(|s| s.sampled(world));
    }
    fn start(&mut self, world: &World, total_steps: u64) {
        self.ckpt.sized(world, total_steps);
        self.each()
            .into_iter()
            .for_each(|s| s.start(world, total_steps));
    }
    fn resumed(&mut self, world: &mut World, total_steps: u64, done: u64) {
        self.ckpt.sized(world, total_steps);
        self.each()
            .into_iter()
            .for_each(|s| s.resumed(world, total_steps, done));
    }
    fn row(&mut self, values: &[f64]) -> Result<(), String> {
        self.each().into_iter().try_for_each(|s| s.row(values))
    }
    fn step(&mut self, world: &World) {
        self.each().into_iter().for_each(|s| s.step(world));
    }
    fn sample(&mut self, world: &World) {
        self.each().into_iter().for_each(|s| s.sample(world));
    }
    fn drive_started(&mut self, step: u64) {
        self.each().into_iter().for_each(|s| s.drive_started(step));
    }
    fn progress(&mut self, done: u64, total: u64, time: f64) {
        self.each()
            .into_iter()
            .for_each(|s| s.progress(done, total, time));
    }
    fn table(&mut self, file: &str, columns: &[&str], rows: &[Vec<f64>]) -> Result<(), String> {
        self.each()
            .into_iter()
            .try_for_each(|s| s.table(file, columns, rows))
    }
    fn check(&mut self) -> Result<(), String> {
        self.each().into_iter().try_for_each(|s| s.check())
    }
    fn state_wanted(&mut self, label: &str, time: f64) -> bool {
        self.extra_state = self.extra.state_wanted(label, time);
        self.ckpt.due = self.ckpt.wanted_now(label, time).map(|k| (k, time));
        self.cache_due = label == "settled" && self.cache.is_some();
        self.extra_state || self.ckpt.due.is_some() || self.cache_due
    }
    fn state(&mut self, label: &str, bed_state: &[u8]) -> Result<(), String> {
        if std::mem::take(&mut self.extra_state) {
            self.extra.state(label, bed_state)?;
        }
        if std::mem::take(&mut self.cache_due) {
            let entry = self.cache.take().expect("cache_due has an entry");
            if let Err(e) = entry.store(bed_state) {
                self.cache_note = Some(format!(
                    "warning: cannot store the settled bed in {}: {e}",
                    entry.path.display()
                ));
            }
        }
        let Some((k, time)) = self.ckpt.due.take() else {
            return Ok(());
        };
        let point = self.ckpt.wanted.remove(k);
        let path = self.ckpt.dir.join(point.file_name());
        let s = SavedState {
            scenario: self.ckpt.scenario.clone(),
            label: label.to_string(),
            time,
            bed: bed_state.to_vec(),
        };
        crate::output::atomic_write(&path, &s.encode())
            .map_err(|e| write_error("state", &path, e))?;
        if self.ckpt.stop && self.ckpt.wanted.is_empty() {
            return Err(STOPPED.into());
        }
        Ok(())
    }
    fn checkpoint_due(&mut self) -> bool {
        self.extra_due = self.extra.checkpoint_due();
        self.ckpt_due = self
            .ckpt
            .every
            .is_some_and(|e| self.ckpt.last.elapsed().as_secs_f64() >= e);
        self.extra_due || self.ckpt_due
    }
    /// Writes `checkpoint.state` atomically (temporary name, disk sync, rename) after the
    /// time series it counts is on disk.
    fn checkpoint(&mut self, bed_state: &[u8]) -> Result<(), String> {
        if std::mem::take(&mut self.extra_due) {
            self.extra.checkpoint(bed_state)?;
        }
        if !std::mem::take(&mut self.ckpt_due) {
            return Ok(());
        }
        let t0 = Instant::now();
        let mut w = StateWriter::new();
        self.series.save_state(&mut w)?;
        self.frames.save_state(&mut w);
        w.f64(self.ckpt.prior + self.ckpt.started.elapsed().as_secs_f64());
        let c = Checkpoint {
            scenario: self.ckpt.scenario.clone(),
            name: self.ckpt.name.clone(),
            bed: bed_state.to_vec(),
            outputs: w.into_bytes(),
        };
        let bytes = c.encode();
        crate::output::atomic_write(&self.ckpt.path, &bytes)
            .map_err(|e| write_error("checkpoint", &self.ckpt.path, e))?;
        let ck = &mut *self.ckpt;
        ck.count += 1;
        ck.bytes = bytes.len() as u64;
        ck.seconds += t0.elapsed().as_secs_f64();
        ck.last = Instant::now();
        Ok(())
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

    /// Continues `timeseries.csv` of a run resumed from a checkpoint (`r` reads the state
    /// [`Timeseries::save_state`] wrote).
    fn resume(
        path: &Path,
        columns: &[&str],
        mut observers: Vec<(&'static str, Box<dyn Probe>)>,
        r: &mut StateReader,
    ) -> Result<Self, RunError> {
        let bad = |e: StateError| {
            RunError::Input(format!(
                "{}: {e}",
                path.with_file_name(CHECKPOINT_FILE).display()
            ))
        };
        r.tag("timeseries").map_err(bad)?;
        let length = r.u64().map_err(bad)?;
        let n = r.usize().map_err(bad)?;
        if n != observers.len() {
            return Err(bad(StateError(format!(
                "the checkpoint has {n} observers, the scenario {}",
                observers.len()
            ))));
        }
        for (_, o) in observers.iter_mut() {
            o.load_state(r).map_err(bad)?;
        }
        let n = r.usize().map_err(bad)?;
        let pending = (0..n)
            .map(|_| r.f64s())
            .collect::<Result<VecDeque<_>, _>>()
            .map_err(bad)?;
        let n = r.usize().map_err(bad)?;
        let figures = (0..n)
            .map(|_| Ok((r.str()?.to_string(), Figure::Value(r.f64()?))))
            .collect::<Result<Vec<_>, StateError>>()
            .map_err(bad)?;
        let mut all = columns.len();
        for (_, o) in &observers {
            all += o.columns().len() - 1;
        }
        let writer = CsvWriter::resume(path, all, length)
            .map_err(|e| RunError::Input(format!("{}: {e}", path.display())))?;
        Ok(Timeseries {
            path: path.to_path_buf(),
            writer: Some(writer),
            observers,
            pending,
            figures,
        })
    }

    /// Writes the file's length on disk and what the observers remember.
    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        w.tag("timeseries");
        let length = match self.writer.as_mut() {
            Some(c) => c
                .flush_to_disk()
                .map_err(|e| write_error("file", &self.path, e))?,
            None => 0,
        };
        w.u64(length);
        w.usize(self.observers.len());
        for (_, o) in &self.observers {
            o.save_state(w);
        }
        w.usize(self.pending.len());
        for p in &self.pending {
            w.f64s(p);
        }
        w.usize(self.figures.len());
        for (k, f) in &self.figures {
            w.str(k);
            w.f64(match f {
                Figure::Value(v) | Figure::Real(v) => *v,
                _ => f64::NAN,
            });
        }
        Ok(())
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
        let (values, figures) = sample_added(&mut self.observers, world);
        self.figures = figures;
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

/// One sample of the observers added to a run: their values after `t`, in order, and their
/// summary figures now (`OBSERVER.KEY`).
pub(crate) fn sample_added(
    observers: &mut [(&'static str, Box<dyn Probe>)],
    world: &World,
) -> (Vec<f64>, Vec<(String, Figure)>) {
    let mut values = Vec::new();
    let mut figures = Vec::new();
    for (name, o) in observers.iter_mut() {
        values.extend(o.sample(world).into_iter().skip(1));
        figures.extend(
            o.summary(world)
                .into_iter()
                .map(|(k, v)| (added_name(name, k), Figure::Value(v))),
        );
    }
    (values, figures)
}

/// The name of an added observer's column or figure: `OBSERVER.NAME`, unless the observer
/// already starts its names with its own (`energy_kinetic`).
pub(crate) fn added_name(observer: &str, name: &str) -> String {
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

    fn save_state(&self, w: &mut StateWriter) {
        w.tag("frames");
        w.u64(self.due);
        w.bool(self.writer.is_some());
        if let Some(f) = &self.writer {
            f.save_state(w);
        }
    }

    fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.tag("frames")?;
        self.due = r.u64()?;
        let has = r.bool()?;
        match (has, self.writer.as_mut()) {
            (true, Some(f)) => f.load_state(r),
            (false, None) => Ok(()),
            _ => Err(StateError(
                "the checkpoint's frames do not match the scenario's output.frames".into(),
            )),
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

/// Checks, before a run is resumed, that its directory `dir` still holds what the
/// checkpoint's outputs' state `outputs` counts on (`timeseries.csv` at least as long as it
/// was at the checkpoint), so that a resumption that cannot work fails before anything
/// changes.
pub fn check_resume(dir: &Path, outputs: &[u8]) -> Result<(), String> {
    let ckpt = dir.join(CHECKPOINT_FILE);
    let mut r = StateReader::new(outputs);
    let length = r
        .tag("timeseries")
        .and_then(|_| r.u64())
        .map_err(|e| format!("{}: {e}", ckpt.display()))?;
    let series = dir.join("timeseries.csv");
    let have = std::fs::metadata(&series)
        .map_err(|e| format!("{}: cannot read it: {e}", series.display()))?
        .len();
    if have < length {
        return Err(format!(
            "{}: has {have} bytes, fewer than the {length} its checkpoint counts on",
            series.display()
        ));
    }
    Ok(())
}
