//! Many cases of one study at once, each on its own worker with its own thread pool, kept in
//! memory (the Python API's `run_batch`, for optimisers and calibration loops). The cases are
//! taken in order by whichever worker is free; each case's results do not depend on which.

use super::record::{History, Recorder};
use super::{Finished, SessionError};
use crate::scenario::Scenario;
use regolith_engine::World;
use regolith_testbeds::params::RunError;
use regolith_testbeds::testbed::{RunFacts, Sink};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// What one case gives: its rows and its end.
pub type CaseResult = Result<(History, Finished), SessionError>;

/// One case of a batch.
#[derive(Clone, Debug)]
pub struct BatchCase {
    /// Its resolved scenario.
    pub scenario: Scenario,
    /// `name` in its summary.
    pub name: String,
}

/// A sink that only records.
struct RecordSink {
    recorder: Recorder,
    history: History,
}

impl Sink for RecordSink {
    fn prepare(&mut self, world: &mut World) {
        self.recorder.prepare(world);
    }
    fn sampled(&mut self, world: &World) {
        self.recorder.sampled(world);
    }
    fn row(&mut self, values: &[f64]) -> Result<(), String> {
        self.recorder.row(values, &mut self.history)
    }
    fn drive_started(&mut self, step: u64) {
        self.history.drive_start.get_or_insert(step);
    }
}

/// Runs one case to its end at the current pool's threads.
fn run_case(case: &BatchCase) -> CaseResult {
    let mut bed = case
        .scenario
        .prepare()
        .map_err(|e| SessionError::Input(e.to_string()))?;
    let mut history = History::default();
    let recorder = Recorder::new(&bed.columns(), case.scenario.observers(), &mut history);
    let mut sink = RecordSink { recorder, history };
    let start = Instant::now();
    bed.run(&mut sink)?;
    sink.check().map_err(RunError::Output)?;
    let facts = RunFacts {
        name: case.name.clone(),
        threads: rayon::current_num_threads(),
        wall_seconds: start.elapsed().as_secs_f64(),
    };
    let mut figures = bed.summary(&facts);
    figures.extend(sink.recorder.figures());
    let finished = Finished {
        summary: crate::run::summary_json(figures),
        notes: bed.notes(),
        dir: None,
    };
    Ok((sink.history, finished))
}

/// Runs every case on `workers` workers of `threads` threads each (0: all cores); the
/// results come back in the cases' order.
pub fn run_batch(cases: &[BatchCase], workers: usize, threads: usize) -> Vec<CaseResult> {
    let workers = workers.clamp(1, cases.len().max(1));
    let results: Vec<Mutex<Option<CaseResult>>> = cases.iter().map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(case) = cases.get(k) else {
                        break;
                    };
                    let r = match &pool {
                        Ok(p) => p.install(|| run_case(case)),
                        Err(e) => Err(SessionError::Run(format!(
                            "cannot start a thread pool: {e}"
                        ))),
                    };
                    *super::pause::lock(&results[k]) = Some(r);
                }
            });
        }
    });
    results
        .into_iter()
        .map(|m| {
            m.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .unwrap_or_else(|| Err(SessionError::Run("the case did not run".into())))
        })
        .collect()
}
