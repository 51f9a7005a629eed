//! `run_batch`: many cases of one scenario on native threads, results as one array.

use crate::convert::{session_err, set_arg};
use crate::scenario::PyScenario;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use regolith_io::session::{run_batch as run_cases, BatchCase};

/// Runs one case per row of `params` (`names[k] = params[case][k]`) on `workers` workers of
/// `threads` threads each; returns (cases, observables, samples), NaN-padded.
#[pyfunction]
#[pyo3(signature = (scenario, params, names, observe, workers = None, threads = 1))]
pub fn run_batch<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    params: &Bound<'py, PyAny>,
    names: Vec<String>,
    observe: Vec<String>,
    workers: Option<usize>,
    threads: usize,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let rows: Vec<Bound<'py, PyAny>> = params.try_iter()?.collect::<PyResult<_>>()?;
    let mut cases = Vec::with_capacity(rows.len());
    for (c, row) in rows.iter().enumerate() {
        let values: Vec<Bound<'py, PyAny>> = row.try_iter()?.collect::<PyResult<_>>()?;
        if values.len() != names.len() {
            return Err(PyValueError::new_err(format!(
                "params[{c}]: {} values for {} names",
                values.len(),
                names.len()
            )));
        }
        let sets = names
            .iter()
            .zip(&values)
            .map(|(k, v)| set_arg(k, v))
            .collect::<PyResult<Vec<String>>>()?;
        let resolved = scenario
            .with_sets(&sets)
            .map_err(|e| PyValueError::new_err(format!("params[{c}]: {e}")))?;
        cases.push(BatchCase {
            scenario: resolved,
            name: format!("case{c}"),
        });
    }
    let workers = workers.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, |n| n.get()) / threads.max(1)
    });
    let results = py.detach(|| run_cases(&cases, workers.max(1), threads));
    let mut series = Vec::with_capacity(results.len());
    for (c, r) in results.into_iter().enumerate() {
        let (h, _) = r.map_err(|e| {
            let e = session_err(e);
            PyErr::from_type(e.get_type(py), format!("case {c}: {}", e.value(py)))
        })?;
        let idx = observe
            .iter()
            .map(|o| {
                h.columns.iter().position(|c| c == o).ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "observe: no column {o}; columns: {}",
                        h.columns.join(", ")
                    ))
                })
            })
            .collect::<PyResult<Vec<usize>>>()?;
        series.push((idx, h.rows));
    }
    let samples = series.iter().map(|(_, r)| r.len()).max().unwrap_or(0);
    let mut out = Array3::from_elem((series.len(), observe.len(), samples), f64::NAN);
    for (c, (idx, rows)) in series.iter().enumerate() {
        for (s, row) in rows.iter().enumerate() {
            for (o, &k) in idx.iter().enumerate() {
                out[[c, o, s]] = row[k];
            }
        }
    }
    Ok(out.into_pyarray(py))
}
