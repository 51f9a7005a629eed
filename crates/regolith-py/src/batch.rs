//! `run_batch`: many cases of one scenario on native threads, results as one array.

use crate::convert::{session_err, set_arg};
use crate::scenario::PyScenario;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use regolith_io::session::{run_batch as run_cases, BatchCase};

/// A case's result: its column names and rows.
type Table = (Vec<String>, Vec<Vec<f64>>);

/// Runs one case per row of `params` (`names[k] = params[case][k]`) on `workers` workers of
/// `threads` threads each; returns (cases, observables, samples), NaN-padded.
#[pyfunction]
#[pyo3(signature = (scenario, params, names, observe, workers = None, threads = 1, errors = "raise", model = "dem", maps = None, zeta = None))]
#[allow(clippy::too_many_arguments)]
pub fn run_batch<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    params: &Bound<'py, PyAny>,
    names: Vec<String>,
    observe: Vec<String>,
    workers: Option<usize>,
    threads: usize,
    errors: &str,
    model: &str,
    maps: Option<&str>,
    zeta: Option<f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let map = match model {
        "dem" => None,
        "rft" => Some(crate::rft::map_of(maps, zeta, false)?),
        m => {
            return Err(PyValueError::new_err(format!(
                "model = {m:?}: one of \"dem\" (the DEM) or \"rft\" (the resistive-force \
                 surrogate, with maps= or zeta=)"
            )))
        }
    };
    let keep_going = match errors {
        "raise" => false,
        "nan" => true,
        e => {
            return Err(PyValueError::new_err(format!(
                "errors = {e:?}: one of \"raise\" (the first failed case raises) or \"nan\" \
                 (a failed case's series stay NaN, with a warning)"
            )))
        }
    };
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
    let results: Vec<PyResult<Table>> = match &map {
        None => py
            .detach(|| run_cases(&cases, workers.max(1), threads))
            .into_iter()
            .map(|r| r.map(|(h, _)| (h.columns, h.rows)).map_err(session_err))
            .collect(),
        Some(map) => {
            let jobs = cases
                .iter()
                .map(|c| {
                    Ok((
                        c.scenario.clone(),
                        crate::rft::element_of(&c.scenario, None)?,
                    ))
                })
                .collect::<PyResult<Vec<_>>>()?;
            py.detach(|| crate::rft::predict_cases(&jobs, map, workers))
                .into_iter()
                .map(|r| {
                    r.map(|p| (p.columns.iter().map(|c| c.to_string()).collect(), p.rows))
                        .map_err(PyValueError::new_err)
                })
                .collect()
        }
    };
    let mut series = Vec::with_capacity(results.len());
    for (c, r) in results.into_iter().enumerate() {
        let (columns, rows) = match r {
            Ok(h) => h,
            Err(e) if keep_going => {
                let msg = format!(
                    "run_batch: case {c} failed, its series are NaN: {}",
                    e.value(py)
                );
                PyErr::warn(
                    py,
                    &py.get_type::<pyo3::exceptions::PyRuntimeWarning>(),
                    &std::ffi::CString::new(msg).unwrap_or_default(),
                    1,
                )?;
                series.push((Vec::new(), Vec::new()));
                continue;
            }
            Err(e) => {
                return Err(PyErr::from_type(
                    e.get_type(py),
                    format!("case {c}: {}", e.value(py)),
                ));
            }
        };
        let idx = observe
            .iter()
            .map(|o| {
                columns.iter().position(|c| c == o).ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "observe: no column {o}; columns: {}",
                        columns.join(", ")
                    ))
                })
            })
            .collect::<PyResult<Vec<usize>>>()?;
        series.push((idx, rows));
    }
    let samples = series.iter().map(|(_, r)| r.len()).max().unwrap_or(0);
    let mut out = Array3::from_elem((series.len(), observe.len(), samples), f64::NAN);
    for (c, (idx, rows)) in series.iter().enumerate() {
        if idx.is_empty() {
            continue;
        }
        for (s, row) in rows.iter().enumerate() {
            for (o, &k) in idx.iter().enumerate() {
                out[[c, o, s]] = row[k];
            }
        }
    }
    Ok(out.into_pyarray(py))
}
