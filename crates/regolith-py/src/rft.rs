//! The resistive-force-theory surrogate from Python: `predict_rft` for one scenario, and the
//! maps `run_batch(model="rft")` runs its cases with. The same maps, elements and outputs as
//! `regolith rft predict`.

use crate::scenario::PyScenario;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use regolith_io::scenario::Scenario;
use regolith_rft::calibrate::read_map_file;
use regolith_rft::map::Map;
use regolith_rft::predict::{self, Prediction};

/// The medium's maps: `maps` (an `rft.toml` of `regolith rft calibrate`; its `[all]` fit when
/// `all`), else the generic form scaled by `zeta` [N/m^3].
pub fn map_of(maps: Option<&str>, zeta: Option<f64>, all: bool) -> PyResult<Map> {
    match (maps, zeta) {
        (Some(path), _) => read_map_file(std::path::Path::new(path), all)
            .map_err(|e| PyValueError::new_err(format!("maps = {path:?}: {e}"))),
        (None, Some(z)) if z.is_finite() && z > 0.0 => Ok(Map::generic(z)),
        (None, Some(z)) => Err(PyValueError::new_err(format!(
            "zeta = {z}: allowed a finite scale factor > 0 [N/m^3]"
        ))),
        (None, None) => Err(PyValueError::new_err(
            "RFT needs the medium's maps: maps=\"rft.toml\" (regolith rft calibrate) or \
             zeta=N_PER_M3 (the generic form)",
        )),
    }
}

/// The element length `element`, else the scenario's grain radius.
pub fn element_of(scenario: &Scenario, element: Option<f64>) -> PyResult<f64> {
    match element {
        Some(h) if !(h.is_finite() && h > 0.0) => Err(PyValueError::new_err(format!(
            "element = {h}: allowed a finite length > 0 [m]"
        ))),
        Some(h) => Ok(h),
        None => Ok(predict::element_length(scenario).unwrap_or(1e-3)),
    }
}

/// Each case predicted with `map` on `workers` threads, in case order: its columns and rows,
/// or why RFT cannot predict it.
pub fn predict_cases(
    cases: &[(Scenario, f64)],
    map: &Map,
    workers: usize,
) -> Vec<Result<Prediction, String>> {
    let chunk = cases.len().div_ceil(workers.max(1)).max(1);
    std::thread::scope(|s| {
        let handles: Vec<_> = cases
            .chunks(chunk)
            .map(|part| {
                s.spawn(move || {
                    part.iter()
                        .map(|(c, h)| predict::predict(c, map, *h))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("an RFT prediction does not panic"))
            .collect()
    })
}

/// What `predict_rft` returns: the column names, the rows and the summary figures.
type Predicted<'py> = (
    Vec<&'static str>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyDict>,
);

/// Predicts `scenario` with RFT; returns (columns, rows, summary).
#[pyfunction]
#[pyo3(signature = (scenario, maps = None, zeta = None, all = false, element = None))]
pub fn predict_rft<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    maps: Option<&str>,
    zeta: Option<f64>,
    all: bool,
    element: Option<f64>,
) -> PyResult<Predicted<'py>> {
    let map = map_of(maps, zeta, all)?;
    let s = &scenario.resolved;
    let h = element_of(s, element)?;
    let p = py
        .detach(|| predict::predict(s, &map, h))
        .map_err(PyValueError::new_err)?;
    let mut rows = Array2::from_elem((p.rows.len(), p.columns.len()), f64::NAN);
    for (i, r) in p.rows.iter().enumerate() {
        for (j, v) in r.iter().enumerate() {
            rows[[i, j]] = *v;
        }
    }
    let summary = PyDict::new(py);
    summary.set_item("scenario", scenario.run_name())?;
    summary.set_item("model", "rft")?;
    summary.set_item("zeta", map.zeta)?;
    for (k, v) in &p.summary {
        if v.is_finite() {
            summary.set_item(*k, *v)?;
        } else {
            summary.set_item(*k, py.None())?;
        }
    }
    Ok((p.columns.clone(), rows.into_pyarray(py), summary))
}
