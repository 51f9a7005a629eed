//! A run driven from outside, one call at a time (the Python API; ARCHITECTURE.md "Driving a
//! run from outside"). The test bed runs unchanged on a worker thread, through the same run
//! loop as `regolith run` when a run directory is asked for; a step hook in its world pauses
//! it where the caller asks and serves the caller's requests (read the state, change bodies
//! and set points) while paused. Pausing changes no result: the steps are the same steps.

mod batch;
mod pause;
mod record;
mod view;

pub use batch::{run_batch, BatchCase, CaseResult};
pub use record::History;
pub use view::{BodyView, View};

use crate::checkpoint::{contradicting_keys, SavedState};
use crate::output::{atomic_write, write_json, RunDir};
use crate::run::{FrameSpec, RunOptions};
use crate::scenario::Scenario;
use pause::{lock, Command, Control, Link, Override, Pause, Reply, SessionSink};
use record::Recorder;
use regolith_engine::World;
use regolith_testbeds::params::RunError;
use regolith_testbeds::testbed::{RunFacts, Sink, TestBed};
use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Why a session call failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SessionError {
    /// Bad input: a scenario value, a state of another scenario, an unknown body or set
    /// point (the Python API raises `ValueError`).
    Input(String),
    /// The run failed (the Python API raises `RuntimeError`).
    Run(String),
}

impl std::fmt::Display for SessionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SessionError::Input(m) | SessionError::Run(m) => f.write_str(m),
        }
    }
}

impl From<RunError> for SessionError {
    fn from(e: RunError) -> Self {
        match e {
            RunError::Param(e) => SessionError::Input(e.to_string()),
            RunError::Input(m) => SessionError::Input(m),
            RunError::Sim(e) => SessionError::Run(e.to_string()),
            RunError::Output(m) => SessionError::Run(m),
        }
    }
}

/// What a finished run gives.
#[derive(Clone, Debug, PartialEq)]
pub struct Finished {
    /// The `summary.json` figures.
    pub summary: serde_json::Map<String, serde_json::Value>,
    /// Remarks about the run for the user.
    pub notes: Vec<String>,
    /// The run directory, when one was written.
    pub dir: Option<PathBuf>,
}

/// How a session runs.
#[derive(Clone, Debug, Default)]
pub struct SessionOptions {
    /// Worker threads of the run (results do not depend on them); 0: all cores.
    pub threads: usize,
    /// The run directory to write as `regolith run --out` does; `None`: in memory only.
    pub out: Option<PathBuf>,
    /// `name` in the summary.
    pub name: String,
    /// A saved state (the file format of `regolith state save`) to continue from.
    pub state: Option<Vec<u8>>,
}

/// A run in progress, paused between the caller's calls.
pub struct Session {
    commands: Option<Sender<Command>>,
    replies: Receiver<Reply>,
    control: Arc<Mutex<Control>>,
    history: Arc<Mutex<History>>,
    worker: Option<JoinHandle<()>>,
    /// Steps, time and time step at the last pause.
    at: Pause,
    finished: Option<Result<Finished, SessionError>>,
    scenario: String,
    warnings: Vec<String>,
    /// Whether the bed can save its state ([`TestBed::resumable`]).
    resumable: bool,
    /// Joint targets set since the last message to the run's thread
    /// ([`Session::set_point`]): they go ahead of the next one, in one message.
    pending: Vec<(String, f64)>,
}

/// Poll interval of a caller waiting for a run (to notice Ctrl-C).
const POLL: Duration = Duration::from_millis(50);

impl Session {
    /// Builds the scenario's test bed on a worker thread and pauses it before its first step
    /// (or at the saved state of `opts.state`).
    pub fn start(scenario: &Scenario, opts: SessionOptions) -> Result<Session, SessionError> {
        let text = scenario.to_toml();
        let state = match &opts.state {
            Some(bytes) => Some(decode_state(bytes, &text)?),
            None => None,
        };
        if let Some(out) = &opts.out {
            crate::output::rundir::check_run_target(out)
                .map_err(|why| SessionError::Input(format!("out = {}: {why}", out.display())))?;
        }
        let (commands, worker_commands) = channel();
        let (worker_replies, replies) = channel();
        let control = Arc::new(Mutex::new(Control::default()));
        let history = Arc::new(Mutex::new(History::default()));
        let link = Arc::new(Link {
            commands: Mutex::new(worker_commands),
            replies: worker_replies,
            control: control.clone(),
        });
        let (facts_tx, facts_rx) = channel();
        let job = Job {
            scenario: scenario.clone(),
            text: text.clone(),
            opts,
            state,
            link,
            history: history.clone(),
        };
        let worker = std::thread::Builder::new()
            .name("regolith-session".into())
            .spawn(move || job.work(facts_tx))
            .map_err(|e| SessionError::Run(format!("cannot start the run's thread: {e}")))?;
        let mut s = Session {
            commands: Some(commands),
            replies,
            control,
            history,
            worker: Some(worker),
            at: Pause {
                steps: 0,
                time: 0.0,
                dt: scenario.spec.dt,
                state: None,
                view: None,
            },
            finished: None,
            scenario: text,
            warnings: Vec::new(),
            resumable: false,
            pending: Vec::new(),
        };
        s.wait(&mut || false)?;
        for (resumable, w) in facts_rx.try_iter() {
            s.resumable |= resumable;
            s.warnings.extend(w);
        }
        if let Some(Err(e)) = &s.finished {
            return Err(e.clone());
        }
        Ok(s)
    }

    /// Steps done at the last pause.
    pub fn steps(&self) -> u64 {
        self.at.steps
    }

    /// Simulated time at the last pause \[s\].
    pub fn time(&self) -> f64 {
        self.at.time
    }

    /// The time step \[s\].
    pub fn dt(&self) -> f64 {
        self.at.dt
    }

    /// The finished run, once it has finished.
    pub fn finished(&self) -> Option<&Result<Finished, SessionError>> {
        self.finished.as_ref()
    }

    /// Remarks of the bed's builder (dt close to the stable bound).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The resolved scenario of the run.
    pub fn scenario(&self) -> &str {
        &self.scenario
    }

    /// The rows the bed has given so far (the wheel gives them in blocks of 256 steps, the
    /// pendulum, projectile and column at the end of their run).
    pub fn history(&self) -> History {
        lock(&self.history).clone()
    }

    /// The history's column names (without copying its rows).
    pub fn columns(&self) -> Vec<String> {
        lock(&self.history).columns.clone()
    }

    /// The world step at which the drive phase started, once it has (without copying the
    /// history's rows: a controller may ask at every call).
    pub fn drive_start(&self) -> Option<u64> {
        lock(&self.history).drive_start
    }

    /// Steps on until `steps` world steps are done or the run ends; `interrupted` is polled
    /// while waiting, and once it says yes the run pauses after its current step.
    pub fn run_to(
        &mut self,
        steps: u64,
        interrupted: &mut dyn FnMut() -> bool,
    ) -> Result<(), SessionError> {
        if self.finished.is_some() || steps <= self.at.steps {
            return self.run_result();
        }
        self.send(Command::Go(steps))?;
        self.wait(interrupted)?;
        self.run_result()
    }

    /// Runs to the end.
    pub fn run_to_end(
        &mut self,
        interrupted: &mut dyn FnMut() -> bool,
    ) -> Result<Finished, SessionError> {
        self.run_to(u64::MAX, interrupted)?;
        match &self.finished {
            Some(r) => r.clone(),
            None => Err(SessionError::Run("interrupted".into())),
        }
    }

    /// The bed's state as a saved-state file (`regolith state save`'s format), taken at its
    /// next safe point: now for `bed` and `custom` (every step is one), otherwise within the
    /// next 256 steps; the session moves on to that point.
    pub fn state(&mut self) -> Result<Vec<u8>, SessionError> {
        if !self.resumable {
            let kind = self.scenario_kind();
            return Err(SessionError::Input(format!(
                "the {kind} kind cannot save its state ({} can)",
                crate::scenario::kinds::resumable_names()
            )));
        }
        if self.finished.is_none() {
            self.send(Command::WantState)?;
            self.send(Command::Go(u64::MAX))?;
            self.wait(&mut || false)?;
        }
        let end = lock(&self.control).saved_end.take();
        let (bed, time) = match (self.at.state.take(), end) {
            (Some(bed), _) if self.finished.is_none() => (bed, self.at.time),
            (_, Some((bed, time))) => (bed, time),
            _ => {
                self.run_result()?;
                return Err(SessionError::Input(
                    "the run has finished: take its state before its last step, or save it \
                     with output.save_state = [\"end\"]"
                        .into(),
                ));
            }
        };
        Ok(SavedState {
            scenario: self.scenario.clone(),
            label: "time".into(),
            time,
            bed,
        }
        .encode())
    }

    /// Runs `f` on the paused world (or the finished run's, for the kinds that keep it).
    pub fn with_world<R: Send + 'static>(
        &mut self,
        f: impl FnOnce(&mut World) -> R + Send + 'static,
    ) -> Result<R, SessionError> {
        let (tx, rx) = channel();
        self.send(Command::Call(Box::new(move |w| {
            // `f` may have changed what the view shows: a fresh one goes with the answer.
            let _ = tx.send(w.map(|w| (f(w), View::of(w))));
        })))?;
        match pause::recv_soon(&rx, pause::SPIN) {
            Ok(Some((r, view))) => {
                self.at.view = Some(view);
                Ok(r)
            }
            Ok(None) => Err(SessionError::Input(format!(
                "the run has finished and this kind keeps no world after its run ({}): read \
                 the state while it runs",
                crate::scenario::kinds::worldless_names()
            ))),
            Err(_) => Err(self.gone()),
        }
    }

    /// The world as it is now, without a call into the run's thread: taken at the last pause
    /// and after every [`Session::with_world`]; `None` once the run has finished (unless a
    /// call has read its world since).
    pub fn view(&self) -> Option<&View> {
        self.at.view.as_ref()
    }

    /// Changes set point `name` from the next step on ([`World::set_point`]). A finite
    /// target of a motorised joint ([`View::joint_points`]) cannot be refused, so it waits
    /// for no answer: it goes ahead of the next message to the run's thread (a step or a
    /// question sees it); any other set point waits for its drive's answer, and its refusal
    /// is the error.
    pub fn set_point(&mut self, name: &str, value: f64) -> Result<(), SessionError> {
        let sure = value.is_finite() && self.view().is_some_and(|v| v.joint_points.contains(&name));
        if sure {
            self.pending.push((name.to_string(), value));
            return Ok(());
        }
        let name = name.to_string();
        self.with_world(move |w| w.set_point(&name, value))?
            .map_err(SessionError::Input)
    }

    /// Applies `torque` [N m] to body `body` every step from now on, in place of what its
    /// drive applies; `None` gives the torque back to the drive.
    pub fn set_torque(&mut self, body: usize, torque: Option<f64>) {
        self.set_input(body, |o| o.torque = torque);
    }

    /// Applies `force` \[N\] to body `body` every step from now on, in place of what its drive
    /// applies; `None` gives the force back to the drive.
    pub fn set_force(&mut self, body: usize, force: Option<[f64; 2]>) {
        self.set_input(body, |o| o.force = force);
    }

    fn set_input(&mut self, body: usize, change: impl FnOnce(&mut Override)) {
        let mut c = lock(&self.control);
        let k = match c.overrides.iter().position(|o| o.body == body) {
            Some(k) => k,
            None => {
                c.overrides.push(Override {
                    body,
                    torque: None,
                    force: None,
                });
                c.overrides.len() - 1
            }
        };
        change(&mut c.overrides[k]);
        c.overrides
            .retain(|o| o.torque.is_some() || o.force.is_some());
    }

    fn scenario_kind(&self) -> String {
        self.scenario
            .lines()
            .find_map(|l| l.strip_prefix("scenario = "))
            .map(|k| k.split('#').next().unwrap_or(k).trim())
            .map_or("this".into(), |k| k.trim_matches('"').to_string())
    }

    fn run_result(&self) -> Result<(), SessionError> {
        match &self.finished {
            Some(Err(e)) => Err(e.clone()),
            _ => Ok(()),
        }
    }

    fn gone(&self) -> SessionError {
        match &self.finished {
            Some(Err(e)) => e.clone(),
            _ => SessionError::Run("the run's thread has ended".into()),
        }
    }

    /// Sends `c` to the run's thread, the joint targets set since the last message first.
    fn send(&mut self, c: Command) -> Result<(), SessionError> {
        if !self.pending.is_empty() {
            let targets = std::mem::take(&mut self.pending);
            self.post(Command::Call(Box::new(move |w| {
                let Some(w) = w else { return };
                for (name, value) in &targets {
                    let done = w.set_point(name, *value);
                    debug_assert!(done.is_ok(), "{name} = {value}: {done:?}");
                }
            })))?;
        }
        self.post(c)
    }

    fn post(&self, c: Command) -> Result<(), SessionError> {
        self.commands
            .as_ref()
            .and_then(|tx| tx.send(c).ok())
            .ok_or_else(|| self.gone())
    }

    /// Waits for the next pause or the end of the run.
    fn wait(&mut self, interrupted: &mut dyn FnMut() -> bool) -> Result<(), SessionError> {
        let mut asked = false;
        loop {
            match self.replies.recv_timeout(POLL) {
                Ok(Reply::Paused(p)) => {
                    self.at = p;
                    return Ok(());
                }
                Ok(Reply::Finished(r)) => {
                    if let Ok(f) = &r {
                        self.at.time = f
                            .summary
                            .get("sim_time")
                            .and_then(|v| v.as_f64())
                            .unwrap_or(self.at.time);
                        self.at.steps = f
                            .summary
                            .get("steps")
                            .and_then(|v| v.as_u64())
                            .unwrap_or(self.at.steps);
                    }
                    self.at.view = None;
                    self.finished = Some(r);
                    return Ok(());
                }
                Err(RecvTimeoutError::Timeout) => {
                    if !asked && interrupted() {
                        lock(&self.control).pause_now = true;
                        asked = true;
                    }
                }
                Err(RecvTimeoutError::Disconnected) => {
                    self.at.view = None;
                    let e = self.gone();
                    self.finished.get_or_insert(Err(e.clone()));
                    return Err(e);
                }
            }
        }
    }
}

impl Drop for Session {
    /// Stops the run (its thread sees the channel close) and waits for its thread.
    fn drop(&mut self) {
        self.commands = None;
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

/// Reads a saved state for `scenario` (resolved TOML): it must come from a run of the same
/// scenario, up to its outputs and duration.
fn decode_state(bytes: &[u8], scenario: &str) -> Result<SavedState, SessionError> {
    let s =
        SavedState::decode(bytes).map_err(|e| SessionError::Input(format!("state: {}", e.0)))?;
    let differ = contradicting_keys(scenario, &s.scenario, true);
    if !differ.is_empty() {
        return Err(SessionError::Input(format!(
            "state: it comes from another scenario: {}",
            differ.join("; ")
        )));
    }
    Ok(s)
}

/// The worker's part of a session.
struct Job {
    scenario: Scenario,
    text: String,
    opts: SessionOptions,
    state: Option<SavedState>,
    link: Arc<Link>,
    history: Arc<Mutex<History>>,
}

impl Job {
    /// Runs the bed; `facts` gets whether it can save its state and its builder's remarks.
    fn work(self, facts: Sender<(bool, Vec<String>)>) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.opts.threads)
            .build();
        let pool = match pool {
            Ok(p) => p,
            Err(e) => {
                let e = SessionError::Run(format!("cannot start the thread pool: {e}"));
                let _ = self.link.replies.send(Reply::Finished(Err(e)));
                return;
            }
        };
        pool.install(|| {
            let mut bed = match self.build() {
                Ok(b) => b,
                Err(e) => {
                    let _ = self.link.replies.send(Reply::Finished(Err(e)));
                    return;
                }
            };
            let _ = facts.send((bed.resumable(), bed.warnings()));
            let result = self.run(bed.as_mut());
            let _ = self.link.replies.send(Reply::Finished(result.clone()));
            // Finished: serve reads of the world the bed keeps, until the caller goes.
            let commands = lock(&self.link.commands);
            while let Ok(c) = commands.recv() {
                match c {
                    Command::Call(f) => f(bed.world_mut()),
                    Command::Go(_) | Command::WantState => {
                        let _ = self.link.replies.send(Reply::Finished(result.clone()));
                    }
                }
            }
        });
    }

    fn build(&self) -> Result<Box<dyn TestBed>, SessionError> {
        let mut bed = self
            .scenario
            .prepare()
            .map_err(|e| SessionError::Input(e.to_string()))?;
        if let Some(s) = &self.state {
            bed.resume(&s.bed)
                .map_err(|e| SessionError::Input(format!("state: {}", e.0)))?;
        }
        Ok(bed)
    }

    fn run(&self, bed: &mut dyn TestBed) -> Result<Finished, SessionError> {
        let mut history = lock(&self.history);
        let recorder = Recorder::new(&bed.columns(), self.scenario.observers(), &mut history);
        drop(history);
        let mut sink = SessionSink {
            link: self.link.clone(),
            recorder,
            history: self.history.clone(),
            error: None,
        };
        let threads = rayon::current_num_threads();
        match &self.opts.out {
            Some(out) => self.run_into(out, bed, &mut sink, threads),
            None => {
                let start = Instant::now();
                bed.run(&mut sink)?;
                sink.check().map_err(RunError::Output)?;
                let facts = RunFacts {
                    name: self.opts.name.clone(),
                    threads,
                    wall_seconds: start.elapsed().as_secs_f64(),
                };
                let mut figures = bed.summary(&facts);
                figures.extend(sink.recorder.figures());
                Ok(Finished {
                    summary: crate::run::summary_json(figures),
                    notes: bed.notes(),
                    dir: None,
                })
            }
        }
    }

    /// As `regolith run --out`: `scenario.toml`, the run loop's files, `summary.json`, in a
    /// temporary directory renamed into place at the end.
    fn run_into(
        &self,
        out: &std::path::Path,
        bed: &mut dyn TestBed,
        sink: &mut SessionSink,
        threads: usize,
    ) -> Result<Finished, SessionError> {
        let io = |what: &str, e: std::io::Error| SessionError::Run(format!("{what}: {e}"));
        let rd = RunDir::create(out).map_err(|e| io(&out.display().to_string(), e))?;
        let dir = rd.path().to_path_buf();
        atomic_write(&dir.join("scenario.toml"), self.text.as_bytes())
            .map_err(|e| io("scenario.toml", e))?;
        let s = &self.scenario;
        let frames = FrameSpec {
            every: s.frame_every(),
            formats: &s.spec.output.frame_formats,
        };
        let opts = RunOptions::of_scenario(s, &self.text);
        let output = crate::run::run_with(
            bed,
            &dir,
            frames,
            s.observers(),
            &self.opts.name,
            threads,
            sink,
            &opts,
        )?;
        write_json(
            &dir.join("summary.json"),
            &serde_json::Value::Object(output.summary.clone()),
        )
        .map_err(|e| io("summary.json", e))?;
        let dir = rd.commit().map_err(|e| io(&out.display().to_string(), e))?;
        Ok(Finished {
            summary: output.summary,
            notes: output.notes,
            dir: Some(dir),
        })
    }
}

#[cfg(test)]
mod tests;
