//! Python values to scenario values and errors to Python exceptions.

use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use regolith_io::session::SessionError;

/// A session error as the Python exception the API documents.
pub fn session_err(e: SessionError) -> PyErr {
    match e {
        SessionError::Input(m) => PyValueError::new_err(m),
        SessionError::Run(m) => PyRuntimeError::new_err(m),
    }
}

/// `value` as a TOML value, for `KEY=VALUE` overrides (the CLI's `--set`).
pub fn toml_value(arg: &str, value: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    // bool before int: Python's bool is an int.
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        let v: i64 = value.extract()?;
        return Ok(toml::Value::Integer(v));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = value.try_iter()?.collect::<PyResult<_>>()?;
        let v = items
            .iter()
            .map(|x| toml_value(arg, x))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(v));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, v) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{arg}: table keys must be str")))?;
            t.insert(k.clone(), toml_value(&format!("{arg}.{k}"), &v)?);
        }
        return Ok(toml::Value::Table(t));
    }
    // numpy scalars and other numbers
    if let Ok(v) = value.extract::<f64>() {
        return Ok(toml::Value::Float(v));
    }
    Err(PyTypeError::new_err(format!(
        "{arg}: expected bool, int, float, str, a list or a dict, got {}",
        value.get_type().name()?
    )))
}

/// `KEY=VALUE` of an override, in the form `--set` reads back to the same value.
pub fn set_arg(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    let v = toml_value(key, value)?;
    let text = match &v {
        toml::Value::Table(t) => {
            let inner: Vec<String> = t.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            format!("{{ {} }}", inner.join(", "))
        }
        v => v.to_string(),
    };
    Ok(format!("{key}={text}"))
}
