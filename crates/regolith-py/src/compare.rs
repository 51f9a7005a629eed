//! `regolith.compare`: a run or sweep beside experiment directories, the figures of
//! `regolith compare` (regolith-io `experiment::compare`), with no file written.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use regolith_io::experiment::compare::{compare_dirs, Align};
use std::path::PathBuf;

/// The figures of `regolith compare RUN_DIR EXPERIMENT...` as the dict its `compare.json`
/// holds (`run`, `cases`, `experiments`, `align`, `window`, `definitions` and one `metrics`
/// entry per case, experiment and shared quantity: peak ratio, peak offset, RMS difference,
/// Pearson's r), computed without drawing or writing anything. `run_dir`: a run directory or
/// a sweep directory (every finished case); `experiments`: directories written by `regolith
/// experiment import`; `align`: "impact", "start" or None (impact where the run and every
/// experiment have one); `window`: (t0, t1) in seconds on the aligned axis, or None (the span
/// both cover). Bad input raises ValueError with the CLI's message.
#[pyfunction]
#[pyo3(signature = (run_dir, experiments, align = None, window = None))]
pub fn compare<'py>(
    py: Python<'py>,
    run_dir: PathBuf,
    experiments: Vec<PathBuf>,
    align: Option<&str>,
    window: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyAny>> {
    let align = match align {
        None => None,
        Some("impact") => Some(Align::Impact),
        Some("start") => Some(Align::Start),
        Some(a) => {
            return Err(PyValueError::new_err(format!(
                "align = {a:?}: allowed \"impact\", \"start\" or None"
            )))
        }
    };
    if let Some((a, b)) = window {
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(PyValueError::new_err(format!(
                "window = ({a}, {b}): expected (t0, t1) in seconds on the aligned axis, t0 < t1"
            )));
        }
    }
    if experiments.is_empty() {
        return Err(PyValueError::new_err(
            "experiments = []: give at least one experiment directory",
        ));
    }
    let cmp = py
        .detach(|| compare_dirs(&run_dir, &experiments, align, window))
        .map_err(PyValueError::new_err)?;
    let text = cmp.summary().to_string();
    py.import("json")?.call_method1("loads", (text,))
}
