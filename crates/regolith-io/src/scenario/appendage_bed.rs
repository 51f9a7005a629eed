//! The pendulum, projectile and column as [`TestBed`]s: each runs its own phases (settle, then
//! the measured phase) and calls back once per sample; its rows, summary and (column) profile
//! go to the sink at the end.

use super::appendage::{Appendage, AppendageRun};
use regolith_testbeds::column::ProfileRow;
use regolith_testbeds::params::{Phase, RunError};
use regolith_testbeds::testbed::{rate, Figure, RunFacts, Sink, TestBed};

/// An appendage kind ready to run.
pub struct AppendageBed {
    appendage: Appendage,
    warnings: Vec<String>,
    /// Grains and steps of the finished run, and what it gave.
    done: Option<(usize, u64, AppendageRun)>,
}

impl AppendageBed {
    /// A bed of `appendage`, with the scenario's remarks.
    pub fn new(appendage: Appendage, warnings: Vec<String>) -> Self {
        AppendageBed {
            appendage,
            warnings,
            done: None,
        }
    }
}

impl TestBed for AppendageBed {
    fn columns(&self) -> Vec<&'static str> {
        self.appendage.kind().timeseries_columns()
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn run(&mut self, sink: &mut dyn Sink) -> Result<(), RunError> {
        let (mut grains, mut steps, mut started) = (0, 0, false);
        // Both closures need the sink: the first runs once, before the second ever does.
        let sink = std::cell::RefCell::new(sink);
        let run = self.appendage.run(
            |world| sink.borrow_mut().prepare(world),
            |p| {
                let mut sink = sink.borrow_mut();
                if p.phase == Phase::Drive {
                    sink.drive_started(p.world.steps);
                }
                if !started {
                    sink.start(p.world, p.total_steps);
                    started = true;
                }
                sink.sample(p.world);
                if p.row.is_some() {
                    sink.sampled(p.world);
                }
                sink.progress(p.step, p.total_steps, p.world.time);
                grains = p.world.grain_count();
                steps = p.step;
            },
        )?;
        let sink = sink.into_inner();
        sink.check().map_err(RunError::Output)?;
        for r in &run.rows {
            sink.row(r).map_err(RunError::Output)?;
        }
        if let Some(profile) = &run.profile {
            let rows: Vec<Vec<f64>> = profile.iter().map(|r| vec![r.t, r.x, r.h]).collect();
            sink.table("profile.csv", &ProfileRow::COLUMNS, &rows)
                .map_err(RunError::Output)?;
        }
        self.done = Some((grains, steps, run));
        Ok(())
    }

    fn summary(&self, facts: &RunFacts) -> Vec<(String, Figure)> {
        let Some((grains, steps, run)) = &self.done else {
            return Vec::new();
        };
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
        s.extend(
            run.summary
                .iter()
                .map(|(k, v)| (k.to_string(), Figure::Value(*v))),
        );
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
