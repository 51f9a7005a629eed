//! Scores of one run: the calibration loss (weighted sum of squared distances of the targets)
//! or a design's objective and constraint violation.

use super::plan::{Distance, Goal, Measure};
use crate::experiment::metrics::compare;
use crate::experiment::series::Series;
use serde_json::{Map, Value};

/// What one run scored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunScore {
    /// Loss (calibrate) or the objective turned into a loss (optimize: -value to maximise).
    pub loss: f64,
    /// Sum of relative constraint violations (0: feasible).
    pub violation: f64,
}

fn figure(summary: &Map<String, Value>, key: &str) -> Result<f64, String> {
    match summary.get(key) {
        Some(v) => v
            .as_f64()
            .ok_or_else(|| format!("summary figure `{key}` = {v} is not a number")),
        None => {
            let keys: Vec<&str> = summary
                .iter()
                .filter(|(_, v)| v.is_number())
                .map(|(k, _)| k.as_str())
                .collect();
            Err(format!(
                "`{key}` is not a figure of this bed's summary.json; its figures: {}",
                keys.join(", ")
            ))
        }
    }
}

/// Scores one run from its `summary.json` and, for series targets, its `timeseries.csv`.
pub fn score(
    goal: &Goal,
    summary: &Map<String, Value>,
    series: Option<&Series>,
) -> Result<RunScore, String> {
    match goal {
        Goal::Fit(targets) => {
            let mut loss = 0.0;
            for t in targets {
                let d = match &t.measure {
                    Measure::Summary { key, value, scale } => {
                        (figure(summary, key)? - value) / scale
                    }
                    Measure::Series {
                        dem_column,
                        t: et,
                        y: ey,
                        distance,
                        window,
                        ..
                    } => {
                        let s = series.ok_or("the run has no timeseries.csv")?;
                        let (Some(dt), Some(dy)) = (s.get("t"), s.get(dem_column)) else {
                            return Err(format!(
                                "`{dem_column}` is not a column of the run's timeseries.csv ({})",
                                s.columns.join(", ")
                            ));
                        };
                        let m = compare(dt, dy, et, ey, *window)?;
                        match distance {
                            Distance::Rms => {
                                let (w0, w1) = m.window;
                                let n = et.iter().filter(|&&x| x >= w0 && x <= w1).count();
                                let ms = et
                                    .iter()
                                    .zip(ey)
                                    .filter(|(x, _)| **x >= w0 && **x <= w1)
                                    .map(|(_, y)| y * y)
                                    .sum::<f64>()
                                    / n.max(1) as f64;
                                m.rms / ms.sqrt().max(f64::MIN_POSITIVE)
                            }
                            Distance::PeakRatio => m.peak_ratio - 1.0,
                            Distance::PeakTime => m.peak_offset / (m.window.1 - m.window.0),
                        }
                    }
                };
                loss += t.weight * d * d;
            }
            Ok(RunScore {
                loss,
                violation: 0.0,
            })
        }
        Goal::Design(obj, cons) => {
            let v = figure(summary, &obj.key)?;
            let mut violation = 0.0;
            for c in cons {
                let x = figure(summary, &c.key)?;
                let rel = |limit: f64| limit.abs().max(f64::MIN_POSITIVE);
                if let Some(hi) = c.max {
                    violation += ((x - hi) / rel(hi)).max(0.0);
                }
                if let Some(lo) = c.min {
                    violation += ((lo - x) / rel(lo)).max(0.0);
                }
            }
            Ok(RunScore {
                loss: if obj.maximise { -v } else { v },
                violation,
            })
        }
    }
}
