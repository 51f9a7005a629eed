//! The rows a session keeps in memory: the bed's `timeseries.csv` columns, then those of the
//! scenario's added observers, exactly as the run loop's `timeseries.csv` writer joins them.

use crate::run::{added_name, sample_added};
use regolith_engine::World;
use regolith_testbeds::observe::probe::Probe;
use regolith_testbeds::testbed::Figure;
use std::collections::VecDeque;

/// The time series of a run so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct History {
    /// Column names: the bed's, then `OBSERVER.COLUMN` of each added observer.
    pub columns: Vec<String>,
    /// One row per sample, as many values as columns.
    pub rows: Vec<Vec<f64>>,
    /// World step at which the drive phase started, once it has.
    pub drive_start: Option<u64>,
}

/// Keeps rows as a sink receives them ([`regolith_testbeds::testbed::Sink::row`]).
pub struct Recorder {
    observers: Vec<(&'static str, Box<dyn Probe>)>,
    /// Observer samples waiting for the bed's row of the same moment.
    pending: VecDeque<Vec<f64>>,
    /// The observers' summary figures at their last sample.
    figures: Vec<(String, Figure)>,
}

impl Recorder {
    /// A recorder of a bed with `bed_columns` and the added `observers`; the columns go to
    /// `history`.
    pub fn new(
        bed_columns: &[&str],
        observers: Vec<(&'static str, Box<dyn Probe>)>,
        history: &mut History,
    ) -> Self {
        history.columns = bed_columns.iter().map(|c| c.to_string()).collect();
        for (name, o) in &observers {
            let cols = o.columns();
            history
                .columns
                .extend(cols.iter().skip(1).map(|c| added_name(name, c)));
        }
        Recorder {
            observers,
            pending: VecDeque::new(),
            figures: Vec::new(),
        }
    }

    /// The world exists: observers switch on what they need.
    pub fn prepare(&mut self, world: &mut World) {
        for (_, o) in self.observers.iter_mut() {
            o.attach(world);
        }
    }

    /// The bed takes a row of this world now (its row follows, now or later).
    pub fn sampled(&mut self, world: &World) {
        if self.observers.is_empty() {
            return;
        }
        let (values, figures) = sample_added(&mut self.observers, world);
        self.figures = figures;
        self.pending.push_back(values);
    }

    /// The bed's row: joined with its observer sample, appended to `history`.
    pub fn row(&mut self, values: &[f64], history: &mut History) -> Result<(), String> {
        let mut row = values.to_vec();
        if !self.observers.is_empty() {
            let added = self
                .pending
                .pop_front()
                .ok_or("a row of the test bed came without its observer sample")?;
            row.extend(added);
        }
        history.rows.push(row);
        Ok(())
    }

    /// The observers' summary figures (`NAME.KEY`).
    pub fn figures(&self) -> Vec<(String, Figure)> {
        self.figures.clone()
    }
}
