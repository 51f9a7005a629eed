//! `regolith._regolith`: the native half of the Python package `regolith` (the other half,
//! `python/regolith/__init__.py`, adds controllers, records and pickling on top). Each call
//! maps onto regolith-io's scenario layer and its [`regolith_io::session::Session`], so the
//! keys, defaults, error messages and results are the CLI's.

mod batch;
mod compare;
mod convert;
mod rft;
mod scenario;
mod sim;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _regolith(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<sim::PySim>()?;
    m.add_function(wrap_pyfunction!(batch::run_batch, m)?)?;
    m.add_function(wrap_pyfunction!(rft::predict_rft, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::builtins, m)?)?;
    m.add_function(wrap_pyfunction!(compare::compare, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
