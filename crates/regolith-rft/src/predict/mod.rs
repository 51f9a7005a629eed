//! `regolith rft predict`: a scenario's body along its prescribed or integrated motion under
//! RFT, with the rows and summary figures of the DEM run of its kind (the same column names
//! and keys, so that plots, comparisons and sweeps read both alike). Columns RFT has no value
//! for (contacts, grains, the rut) are NaN.

pub mod pendulum;
pub mod robot;
pub mod step;
pub mod wheel;

use crate::map::Map;
use regolith_io::output::{write_json, CsvWriter};
use regolith_io::scenario::Scenario;
use regolith_testbeds::pendulum::PendulumParams;
use regolith_testbeds::phased::Table;
use regolith_testbeds::robot::RobotParams;
use std::path::Path;

/// The kinds `predict` knows.
pub const KINDS: [&str; 3] = ["pendulum", "wheel", "robot"];

/// A predicted run: `timeseries.csv` rows and `summary.json` figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// Column names (the DEM kind's).
    pub columns: Vec<&'static str>,
    /// Rows, in column order.
    pub rows: Vec<Vec<f64>>,
    /// Summary figures, in the DEM kind's order.
    pub summary: Vec<(&'static str, f64)>,
    /// Further tables of the run directory (the robot's `joints.csv`, `legs.csv`).
    pub tables: Vec<Table>,
}

impl Prediction {
    /// A summary figure by name (NaN when absent).
    pub fn figure(&self, name: &str) -> f64 {
        self.summary
            .iter()
            .find(|(k, _)| *k == name)
            .map_or(f64::NAN, |(_, v)| *v)
    }

    /// Writes `timeseries.csv`, the further tables and `summary.json` (`scenario`, `model = "rft"`, `zeta`, then
    /// the figures) into `dir`.
    pub fn write(&self, dir: &Path, name: &str, map: &Map) -> std::io::Result<()> {
        let timeseries = ("timeseries.csv", &self.columns, &self.rows);
        let tables = self.tables.iter().map(|(f, c, r)| (*f, c, r));
        for (file, columns, rows) in std::iter::once(timeseries).chain(tables) {
            let mut csv = CsvWriter::create(&dir.join(file), columns)?;
            for r in rows {
                csv.row(r)?;
            }
            csv.finish()?;
        }
        let mut m = serde_json::Map::new();
        m.insert("scenario".into(), name.into());
        m.insert("model".into(), "rft".into());
        m.insert("zeta".into(), map.zeta.into());
        for (k, v) in &self.summary {
            let v = if v.is_finite() {
                serde_json::Value::from(*v)
            } else {
                serde_json::Value::Null
            };
            m.insert((*k).into(), v);
        }
        write_json(&dir.join("summary.json"), &serde_json::Value::Object(m))
    }
}

/// Steps of `time` at `dt`, rounded to the nearest step (as the test beds count them).
pub(crate) fn steps_of(time: f64, dt: f64) -> u64 {
    (time / dt).round().max(0.0) as u64
}

/// Element length for a scenario: its grain radius (finer elements resolve nothing the
/// grains do) [m].
pub fn element_length(scenario: &Scenario) -> Option<f64> {
    match scenario.kind.name() {
        "pendulum" => pendulum_params(scenario).map(|p| p.grain_radius),
        "wheel" => Some(scenario.wheel_params().bed.radius_range().1),
        "robot" => robot_params(scenario).map(|p| p.bed.radius_range().1),
        _ => None,
    }
}

fn pendulum_params(s: &Scenario) -> Option<&PendulumParams> {
    s.appendage.as_ref()?.params::<PendulumParams>()
}

fn robot_params(s: &Scenario) -> Option<&RobotParams> {
    s.appendage.as_ref()?.params::<RobotParams>()
}

/// Predicts `scenario` with `map`, elements no longer than `h` [m], at RFT's own time step
/// ([`step`]); `Err` names the kinds RFT can predict when `scenario`'s is not one.
pub fn predict(scenario: &Scenario, map: &Map, h: f64) -> Result<Prediction, String> {
    predict_at(scenario, map, h, None)
}

/// [`predict`] at the time step `dt` [s] when given (`None`: RFT's own step).
pub fn predict_at(
    scenario: &Scenario,
    map: &Map,
    h: f64,
    dt: Option<f64>,
) -> Result<Prediction, String> {
    match scenario.kind.name() {
        "pendulum" => {
            let p = pendulum_params(scenario).ok_or("the pendulum's keys are missing")?;
            Ok(pendulum::predict_at(p, map, h, dt))
        }
        "wheel" => Ok(wheel::predict_at(&scenario.wheel_params(), map, h, dt)),
        "robot" => {
            let p = robot_params(scenario).ok_or("the robot's keys are missing")?;
            robot::predict_at(p, map, h, dt)
        }
        other => Err(format!(
            "scenario kind `{other}`: RFT predicts the kinds {}",
            KINDS.join(", ")
        )),
    }
}
