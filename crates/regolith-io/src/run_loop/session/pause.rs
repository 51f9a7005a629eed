//! The worker's side of a session: the sink that records the run and the step hook that
//! pauses it. While paused, the worker thread waits inside the hook (or inside the sink's
//! first call, before any step) and runs the caller's requests on the world; a `Go` lets it
//! step on.

use super::record::{History, Recorder};
use super::view::View;
use regolith_engine::bodies::Body;
use regolith_engine::{StepHook, World};
use regolith_testbeds::testbed::Sink;
use std::sync::mpsc::{Receiver, Sender};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

/// A request run on the worker's world (`None`: the finished bed keeps none).
pub(crate) type WorldCall = Box<dyn FnOnce(Option<&mut World>) + Send>;

/// What the caller of a session asks while the run is paused.
pub(crate) enum Command {
    /// Step on until this many world steps are done.
    Go(u64),
    /// Pause at the bed's next safe point, with its state.
    WantState,
    /// Run this on the world; `None` once the run has finished and its bed keeps no world.
    Call(WorldCall),
}

/// Where a paused run is.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Pause {
    pub steps: u64,
    pub time: f64,
    pub dt: f64,
    /// The bed's state at this moment, when [`Command::WantState`] asked for it.
    pub state: Option<Vec<u8>>,
    /// What the world shows at this moment (`None`: no world to show).
    pub view: Option<View>,
}

/// What the worker tells the caller.
pub(crate) enum Reply {
    Paused(Pause),
    Finished(Result<super::Finished, super::SessionError>),
}

/// A body input set from outside, applied every step after the drives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Override {
    pub body: usize,
    pub torque: Option<f64>,
    pub force: Option<[f64; 2]>,
}

/// What the caller and the worker share besides the channels.
#[derive(Debug, Default)]
pub(crate) struct Control {
    /// Steps done at which the hook pauses next.
    pub target: u64,
    /// The caller wants the bed's state at its next safe point.
    pub want_state: bool,
    /// Pause before the next step (the state just taken belongs to this moment).
    pub pause_before: bool,
    /// Pause after the next step (the caller was interrupted, Ctrl-C).
    pub pause_now: bool,
    /// The bed's state taken at the last safe point, for the next pause.
    pub saved: Option<Vec<u8>>,
    /// The bed's state after its last step and the time of it, when the caller wanted a
    /// state and the run ended before another safe point.
    pub saved_end: Option<(Vec<u8>, f64)>,
    /// Time of the end state the bed is about to give ([`Sink::state_wanted`]).
    pub end_time: f64,
    /// The caller went away: the run stops.
    pub stopped: bool,
    /// Body inputs that win over the drives'.
    pub overrides: Vec<Override>,
}

/// How long an end of a session that has just been asked something (or has just asked) polls
/// its channel before it sleeps on it. A caller asks its questions tens of microseconds apart;
/// a thread that slept between them would be woken for each (a wake-up costs about as much as
/// the question). The spin is bounded, so a caller that goes away for long costs at most this.
pub(crate) const SPIN: Duration = Duration::from_micros(200);

/// How long a worker that has just paused polls for its caller's first message: long enough
/// for a caller on an idle core to wake up and run a short controller (about 10-20 us), short
/// enough that on a busy machine the polling worker does not hold for long the core its
/// caller waits for.
pub(crate) const FIRST_SPIN: Duration = Duration::from_micros(50);

/// The next message on `rx`: polled for up to `spin`, then waited for.
pub(crate) fn recv_soon<T>(
    rx: &Receiver<T>,
    spin: Duration,
) -> Result<T, std::sync::mpsc::RecvError> {
    let start = std::time::Instant::now();
    loop {
        match rx.try_recv() {
            Ok(m) => return Ok(m),
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                return Err(std::sync::mpsc::RecvError)
            }
            Err(std::sync::mpsc::TryRecvError::Empty) if start.elapsed() < spin => {
                std::thread::yield_now()
            }
            Err(std::sync::mpsc::TryRecvError::Empty) => return rx.recv(),
        }
    }
}

/// The message a run stopped by its caller ends with.
pub(crate) const STOPPED: &str = "stopped by its caller";

/// The worker's ends of the channels and the shared control.
pub(crate) struct Link {
    pub commands: Mutex<Receiver<Command>>,
    pub replies: Sender<Reply>,
    pub control: Arc<Mutex<Control>>,
}

/// Locks a mutex, taking over a poisoned one (it holds plain data).
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Link {
    /// Tells the caller where the run is and serves its requests until it says go.
    fn serve(&self, world: &mut World) -> Result<(), String> {
        let state = lock(&self.control).saved.take();
        let pause = Pause {
            steps: world.steps,
            time: world.time,
            dt: world.dt,
            state,
            view: Some(View::of(world)),
        };
        if self.replies.send(Reply::Paused(pause)).is_err() {
            return self.stop();
        }
        let commands = lock(&self.commands);
        // The caller has yet to wake up and decide; once it asks, it may soon ask again.
        let mut spin = FIRST_SPIN;
        loop {
            let next = recv_soon(&commands, spin);
            spin = SPIN;
            match next {
                Ok(Command::Go(target)) => {
                    lock(&self.control).target = target;
                    return Ok(());
                }
                Ok(Command::WantState) => lock(&self.control).want_state = true,
                Ok(Command::Call(f)) => f(Some(world)),
                Err(_) => return self.stop(),
            }
        }
    }

    fn stop(&self) -> Result<(), String> {
        lock(&self.control).stopped = true;
        Err(STOPPED.into())
    }
}

/// The hook in the world of a session's run.
struct PauseHook(Arc<Link>);

impl StepHook for PauseHook {
    fn before_step(&mut self, world: &mut World) -> Result<(), String> {
        let pause = {
            let mut c = lock(&self.0.control);
            if c.stopped {
                return Err(STOPPED.into());
            }
            std::mem::take(&mut c.pause_before)
        };
        if pause {
            self.0.serve(world)
        } else {
            Ok(())
        }
    }

    fn after_drives(&mut self, bodies: &mut [Body]) {
        let c = lock(&self.0.control);
        for o in &c.overrides {
            let Some(b) = bodies.get_mut(o.body) else {
                continue;
            };
            if let Some(t) = o.torque {
                b.applied_torque = t;
            }
            if let Some(f) = o.force {
                b.applied_force = f;
            }
        }
    }

    fn after_step(&mut self, world: &mut World) -> Result<(), String> {
        let pause = {
            let mut c = lock(&self.0.control);
            if c.stopped {
                return Err(STOPPED.into());
            }
            world.steps >= c.target || std::mem::take(&mut c.pause_now)
        };
        if pause {
            self.0.serve(world)
        } else {
            Ok(())
        }
    }
}

/// The sink of a session's run: records the rows, installs the hook in the world when it
/// first sees it and pauses there, and hands the bed's state over at a safe point.
pub(crate) struct SessionSink {
    pub link: Arc<Link>,
    pub recorder: Recorder,
    pub history: Arc<Mutex<History>>,
    /// A per-step error kept for [`Sink::check`].
    pub error: Option<String>,
}

impl SessionSink {
    /// The world of the run is here, before its next step: hook it and pause.
    fn attach(&mut self, world: &mut World) {
        world.set_step_hook(Some(Box::new(PauseHook(self.link.clone()))));
        if let Err(e) = self.link.serve(world) {
            self.error.get_or_insert(e);
        }
    }
}

impl Sink for SessionSink {
    fn prepare(&mut self, world: &mut World) {
        self.recorder.prepare(world);
        self.attach(world);
    }

    fn resumed(&mut self, world: &mut World, _total_steps: u64, _done: u64) {
        self.attach(world);
    }

    fn sampled(&mut self, world: &World) {
        self.recorder.sampled(world);
    }

    fn row(&mut self, values: &[f64]) -> Result<(), String> {
        self.recorder.row(values, &mut lock(&self.history))
    }

    fn drive_started(&mut self, step: u64) {
        lock(&self.history).drive_start.get_or_insert(step);
    }

    fn check(&mut self) -> Result<(), String> {
        match self.error.take() {
            Some(e) => Err(e),
            None if lock(&self.link.control).stopped => Err(STOPPED.into()),
            None => Ok(()),
        }
    }

    fn checkpoint_due(&mut self) -> bool {
        lock(&self.link.control).want_state
    }

    fn state_wanted(&mut self, label: &str, time: f64) -> bool {
        let mut c = lock(&self.link.control);
        c.end_time = time;
        label == "end" && c.want_state
    }

    fn state(&mut self, _label: &str, bed_state: &[u8]) -> Result<(), String> {
        let mut c = lock(&self.link.control);
        c.want_state = false;
        c.saved_end = Some((bed_state.to_vec(), c.end_time));
        Ok(())
    }

    fn checkpoint(&mut self, bed_state: &[u8]) -> Result<(), String> {
        let mut c = lock(&self.link.control);
        if c.want_state {
            c.want_state = false;
            c.saved = Some(bed_state.to_vec());
            c.pause_before = true;
        }
        Ok(())
    }
}
