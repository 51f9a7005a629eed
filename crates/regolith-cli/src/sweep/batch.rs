//! The cases of a sweep run `jobs` at a time on their own thread pools, with a progress line
//! on stderr as each starts and ends (with the time left) and `summary.csv` rewritten as
//! each finishes.

use super::{write_summary, Planned};
use crate::progress::clock;
use crate::CliError;
use regolith_io::bed_cache::BedCache;
use regolith_io::output::rundir::remove_stale;
use regolith_io::sweep::SweepSpec;
use regolith_rft::map::Map;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// What a worker reports.
enum Event {
    Started(usize),
    Finished(usize, Duration, Result<(), String>),
}

/// The cases to run and how.
pub struct Batch<'a> {
    /// The cases, in plan order.
    pub todo: &'a [&'a Planned],
    /// Cases at a time.
    pub jobs: usize,
    /// Threads of each job.
    pub per_job: usize,
    /// The RFT map of an `model = "rft"` sweep (`None`: DEM runs).
    pub rft_map: Option<&'a Map>,
    /// The bed cache the DEM runs share.
    pub cache: Option<&'a BedCache>,
    /// No progress lines.
    pub quiet: bool,
    /// Where `summary.csv` is rewritten as each case finishes (`None`: a shard writes none).
    pub summary: Option<(&'a SweepSpec, &'a [Planned], &'a Path)>,
}

impl Batch<'_> {
    /// Runs every case; returns a line per failed case. `Err` only where `summary.csv`
    /// could not be written.
    pub fn run(&self) -> Result<Vec<String>, CliError> {
        let pools: Vec<rayon::ThreadPool> = (0..self.jobs)
            .map(|_| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(self.per_job)
                    .build()
                    .map_err(|e| CliError::Runtime(format!("cannot start a thread pool: {e}")))
            })
            .collect::<Result<_, _>>()?;
        let next = AtomicUsize::new(0);
        let mut progress = Progress::new(self);
        std::thread::scope(|s| {
            let (tx, rx) = mpsc::channel::<Event>();
            for pool in pools {
                let (tx, next) = (tx.clone(), &next);
                s.spawn(move || loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(p) = self.todo.get(k) else {
                        break;
                    };
                    if let Some(parent) = p.dir.parent() {
                        remove_stale(parent, &p.case.name);
                    }
                    let _ = tx.send(Event::Started(k));
                    let t0 = Instant::now();
                    let result = self.run_case(p, &pool);
                    let _ = tx.send(Event::Finished(k, t0.elapsed(), result));
                });
            }
            drop(tx);
            for ev in rx {
                progress.on(ev);
            }
        });
        match progress.summary_error {
            Some(e) => Err(e),
            None => Ok(progress.failures),
        }
    }

    /// One case on `pool`: an RFT prediction or a DEM run (a panic is its failure).
    fn run_case(&self, p: &Planned, pool: &rayon::ThreadPool) -> Result<(), String> {
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            pool.install(|| match self.rft_map {
                Some(map) => crate::rft::predict_into(&p.scenario, &p.case.name, &p.dir, map, None)
                    .map(|_| ()),
                None => crate::run::execute(
                    &p.scenario,
                    &p.case.name,
                    &p.dir,
                    self.per_job,
                    true,
                    self.cache,
                )
                .map(|_| ()),
            })
        }));
        match result {
            Ok(Ok(_)) => Ok(()),
            Ok(Err(CliError::Input(m) | CliError::Runtime(m))) => Err(m),
            Err(_) => Err("internal error (see above)".into()),
        }
    }
}

/// The progress of a batch as its workers report.
struct Progress<'a> {
    batch: &'a Batch<'a>,
    start: Instant,
    running: Vec<(usize, Instant)>,
    /// Wall times of the finished cases [s].
    walls: Vec<f64>,
    done: usize,
    failures: Vec<String>,
    summary_error: Option<CliError>,
}

impl<'a> Progress<'a> {
    fn new(batch: &'a Batch<'a>) -> Self {
        Progress {
            batch,
            start: Instant::now(),
            running: Vec::new(),
            walls: Vec::new(),
            done: 0,
            failures: Vec::new(),
            summary_error: None,
        }
    }

    fn on(&mut self, ev: Event) {
        let b = self.batch;
        let todo = b.todo;
        match ev {
            Event::Started(k) => {
                self.running.push((k, Instant::now()));
                if !b.quiet {
                    errln!(
                        "[{}/{}] started {}; {} running, {} left",
                        self.done,
                        todo.len(),
                        todo[k].case.name,
                        self.running.len(),
                        todo.len() - self.done - self.running.len()
                    );
                }
            }
            Event::Finished(k, wall, result) => {
                self.running.retain(|(r, _)| *r != k);
                self.done += 1;
                let name = &todo[k].case.name;
                let what = match result {
                    Ok(()) => {
                        self.walls.push(wall.as_secs_f64());
                        if let (Some((spec, planned, out)), None) = (b.summary, &self.summary_error)
                        {
                            self.summary_error = write_summary(spec, planned, out).err();
                        }
                        format!("{name} finished in {}", clock(wall.as_secs_f64()))
                    }
                    Err(m) => {
                        self.failures.push(format!("{name}: {m}"));
                        format!("{name} FAILED: {m}")
                    }
                };
                if !b.quiet {
                    let left = todo.len() - self.done - self.running.len();
                    let eta = eta(&self.walls, &self.running, left, b.jobs);
                    errln!(
                        "[{}/{}] {what}; {} running, {left} left, elapsed {}, ETA {eta}",
                        self.done,
                        todo.len(),
                        self.running.len(),
                        clock(self.start.elapsed().as_secs_f64()),
                    );
                }
            }
        }
    }
}

/// Time left: the cases left and the rest of the running ones at the mean case time so far,
/// spread over the jobs.
fn eta(walls: &[f64], running: &[(usize, Instant)], left: usize, jobs: usize) -> String {
    if walls.is_empty() {
        return "?".into();
    }
    let mean = walls.iter().sum::<f64>() / walls.len() as f64;
    let rest: f64 = running
        .iter()
        .map(|(_, t)| (mean - t.elapsed().as_secs_f64()).max(0.0))
        .sum();
    clock((rest + left as f64 * mean) / jobs as f64)
}
