//! The key-table kinds (pendulum, projectile, column, ...) as [`TestBed`]s: each runs its own
//! phases (settle, then the measured phase) and calls back once per sample; its rows, summary
//! and further tables (a column's profile) go to the sink at the end.

use super::appendage::{Appendage, AppendageRun};
use regolith_engine::state::{StateError, StateReader, StateWriter};
use regolith_testbeds::params::{Phase, Progress, RunError};
use regolith_testbeds::phased;
use regolith_testbeds::testbed::{rate, Figure, RunFacts, Sink, TestBed};

/// Iterations of a pendulum or projectile run between two checks for a due checkpoint.
const CHUNK: u64 = 256;

/// What the sink calls of an appendage run remember: whether [`Sink::start`] was called, and
/// the grains and steps at the last sample (for the summary).
#[derive(Clone, Copy, Debug, Default)]
struct Calls {
    started: bool,
    grains: usize,
    steps: u64,
}

impl Calls {
    /// The sink calls of one sample of an appendage run.
    fn sample(&mut self, sink: &mut dyn Sink, p: &Progress) {
        if p.phase == Phase::Drive {
            sink.drive_started(p.world.steps);
        }
        if !self.started {
            sink.start(p.world, p.total_steps);
            self.started = true;
        }
        sink.sample(p.world);
        if p.row.is_some() {
            sink.sampled(p.world);
        }
        sink.progress(p.step, p.total_steps, p.world.time);
        self.grains = p.world.grain_count();
        self.steps = p.step;
    }
}

/// A run in pieces (the kinds that checkpoint).
type Runner = Box<dyn phased::Runner>;

/// An appendage kind ready to run.
pub struct AppendageBed {
    appendage: Appendage,
    warnings: Vec<String>,
    /// Grains and steps of the finished run, and what it gave.
    done: Option<(usize, u64, AppendageRun)>,
    /// A run loaded from a checkpoint, with its sink calls so far.
    resumed: Option<(Runner, Calls)>,
}

impl AppendageBed {
    /// A bed of `appendage`, with the scenario's remarks.
    pub fn new(appendage: Appendage, warnings: Vec<String>) -> Self {
        AppendageBed {
            appendage,
            warnings,
            done: None,
            resumed: None,
        }
    }

    /// A run in pieces, with a checkpoint between two when one is due; `None` for a kind that
    /// runs whole.
    fn run_in_pieces(
        &mut self,
        sink: &mut dyn Sink,
    ) -> Result<Option<(usize, u64, AppendageRun)>, RunError> {
        let (mut runner, mut calls) = match self.resumed.take() {
            Some((mut runner, calls)) => {
                if calls.started {
                    let (total, done) = runner.progress();
                    sink.resumed(runner.world_mut(), total, done);
                }
                (runner, calls)
            }
            None => match self.appendage.pieces(|w| sink.prepare(w))? {
                Some(r) => (r, Calls::default()),
                None => return Ok(None),
            },
        };
        while !runner.advance(CHUNK, &mut |p| calls.sample(sink, p))? {
            sink.check().map_err(RunError::Output)?;
            let (runner, calls) = (&runner, calls);
            regolith_testbeds::testbed::checkpoint_if_due(sink, |w| {
                save(runner.as_ref(), calls, w)
            })?;
        }
        Ok(Some((calls.grains, calls.steps, runner.finish().into())))
    }
}

fn save(runner: &dyn phased::Runner, calls: Calls, w: &mut StateWriter) {
    w.tag("appendage bed");
    w.bool(calls.started);
    w.usize(calls.grains);
    w.u64(calls.steps);
    runner.save_state(w);
}

impl TestBed for AppendageBed {
    fn columns(&self) -> Vec<&'static str> {
        self.appendage.kind().timeseries_columns()
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn resumable(&self) -> bool {
        self.appendage.kind().spec().resumable
    }

    fn resume(&mut self, state: &[u8]) -> Result<(), StateError> {
        let mut runner = match self.appendage.pieces(|_| {}) {
            Ok(Some(r)) => r,
            Ok(None) => {
                return Err(StateError(format!(
                    "the {} kind cannot checkpoint or resume ({} can)",
                    self.appendage.kind().name(),
                    super::kinds::resumable_names()
                )))
            }
            Err(e) => return Err(StateError(e.to_string())),
        };
        let mut r = StateReader::new(state);
        r.tag("appendage bed")?;
        let calls = Calls {
            started: r.bool()?,
            grains: r.usize()?,
            steps: r.u64()?,
        };
        runner.load_state(&mut r)?;
        r.finish()?;
        self.resumed = Some((runner, calls));
        Ok(())
    }

    fn run(&mut self, sink: &mut dyn Sink) -> Result<(), RunError> {
        let (grains, steps, run) = if let Some(done) = self.run_in_pieces(sink)? {
            done
        } else {
            let mut calls = Calls::default();
            // Both closures need the sink: the first runs once, before the second ever does.
            let sink = std::cell::RefCell::new(&mut *sink);
            let run = self.appendage.run(
                |world| sink.borrow_mut().prepare(world),
                |p| calls.sample(*sink.borrow_mut(), p),
            )?;
            (calls.grains, calls.steps, run)
        };
        sink.check().map_err(RunError::Output)?;
        for r in &run.rows {
            sink.row(r).map_err(RunError::Output)?;
        }
        for (name, columns, rows) in &run.tables {
            sink.table(name, columns, rows).map_err(RunError::Output)?;
        }
        self.done = Some((grains, steps, run));
        Ok(())
    }

    fn summary(&self, facts: &RunFacts) -> Vec<(String, Figure)> {
        let Some((grains, steps, run)) = &self.done else {
            return Vec::new();
        };
        self.figures(*grains, *steps, &run.summary, facts)
    }

    fn summary_keys(&self) -> Vec<String> {
        self.figures(
            0,
            0,
            &self.appendage.default_summary(),
            &RunFacts::default(),
        )
        .into_iter()
        .map(|(k, _)| k)
        .collect()
    }
}

impl AppendageBed {
    /// The summary figures of a run of `grains` and `steps` whose kind's figures are `kind`.
    fn figures(
        &self,
        grains: usize,
        steps: u64,
        kind: &[(&'static str, f64)],
        facts: &RunFacts,
    ) -> Vec<(String, Figure)> {
        let (grains, steps) = (&grains, &steps);
        let dt = self.appendage.dt();
        let mut s: Vec<(String, Figure)> = vec![
            (
                "scenario".into(),
                Figure::Text(self.appendage.kind().name().into()),
            ),
            ("grains".into(), Figure::Value(*grains as f64)),
            ("steps".into(), Figure::Value(*steps as f64)),
            ("sim_time".into(), Figure::Real(*steps as f64 * dt)),
        ];
        s.extend(kind.iter().map(|(k, v)| (k.to_string(), Figure::Value(*v))));
        s.extend([
            ("wall_seconds".into(), Figure::Real(facts.wall_seconds)),
            ("name".into(), Figure::Text(facts.name.clone())),
            ("threads".into(), Figure::Value(facts.threads as f64)),
            ("dt".into(), Figure::Real(dt)),
            (
                "grain_steps_per_second".into(),
                Figure::Real(rate(*grains, *steps, facts.wall_seconds)),
            ),
        ]);
        s
    }
}
