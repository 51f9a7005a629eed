//! `regolith.Scenario`: a scenario file or built-in plus overrides, resolved by the scenario
//! layer after every change, so a bad key fails where it is set, with the CLI's message.

use crate::convert::set_arg;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use regolith_io::scenario::Scenario;

/// A scenario: its source, its overrides and the resolved result.
#[pyclass(name = "Scenario", module = "regolith._regolith", from_py_object)]
#[derive(Clone)]
pub struct PyScenario {
    /// The TOML text it was read from.
    text: String,
    /// The file or built-in name (syntax errors name it).
    origin: String,
    /// `KEY=VALUE` overrides in the order given.
    sets: Vec<String>,
    /// The scenario with every default explicit.
    pub resolved: Scenario,
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

impl PyScenario {
    fn resolve(text: &str, origin: &str, sets: &[String]) -> PyResult<Scenario> {
        Scenario::from_toml(text, origin, sets).map_err(value_error)
    }

    /// The name a run of it takes (`name` in its summary): the built-in's or file's stem.
    pub fn run_name(&self) -> String {
        std::path::Path::new(&self.origin)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into())
    }

    /// A copy with `sets` added (for batches).
    pub fn with_sets(&self, sets: &[String]) -> PyResult<Scenario> {
        let all: Vec<String> = self.sets.iter().chain(sets).cloned().collect();
        Self::resolve(&self.text, &self.origin, &all)
    }
}

#[pymethods]
impl PyScenario {
    /// A built-in scenario (`regolith scenario list`), with optional overrides.
    #[staticmethod]
    #[pyo3(signature = (name, overrides = None))]
    fn builtin(name: &str, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let text = regolith_io::scenario::builtin::text(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "no built-in scenario `{name}`; built-ins: {}",
                regolith_io::scenario::builtin::names().join(", ")
            ))
        })?;
        let mut s = PyScenario {
            text: text.to_string(),
            origin: name.to_string(),
            sets: Vec::new(),
            resolved: Self::resolve(text, name, &[])?,
        };
        if let Some(o) = overrides {
            s.update(o)?;
        }
        Ok(s)
    }

    /// A scenario from a TOML file (a path) or from TOML text.
    #[staticmethod]
    #[pyo3(signature = (path_or_text, overrides = None))]
    fn from_toml(
        path_or_text: std::path::PathBuf,
        overrides: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let as_text = path_or_text.to_string_lossy().into_owned();
        let is_file = !as_text.contains('\n') && path_or_text.is_file();
        let (text, origin) = if is_file {
            let text = std::fs::read_to_string(&path_or_text)
                .map_err(|e| value_error(format!("{as_text}: cannot read it: {e}")))?;
            (text, as_text)
        } else if as_text.contains('=') || as_text.contains('[') {
            (as_text, "scenario".to_string())
        } else {
            return Err(value_error(format!(
                "{as_text}: no such file (and not TOML text)"
            )));
        };
        let mut s = PyScenario {
            resolved: Self::resolve(&text, &origin, &[])?,
            text,
            origin,
            sets: Vec::new(),
        };
        if let Some(o) = overrides {
            s.update(o)?;
        }
        Ok(s)
    }

    /// Sets `key` (dotted, as `--set`) to `value`; returns the scenario.
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        key: &str,
        value: &Bound<'py, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let arg = set_arg(key, value)?;
        let mut sets = slf.sets.clone();
        sets.push(arg);
        slf.resolved = Self::resolve(&slf.text, &slf.origin, &sets)?;
        slf.sets = sets;
        Ok(slf)
    }

    /// Sets every `key: value` of `overrides` at once.
    fn update(&mut self, overrides: &Bound<'_, PyDict>) -> PyResult<()> {
        let mut sets = self.sets.clone();
        for (k, v) in overrides.iter() {
            let k: String = k.extract()?;
            sets.push(set_arg(&k, &v)?);
        }
        self.resolved = Self::resolve(&self.text, &self.origin, &sets)?;
        self.sets = sets;
        Ok(())
    }

    /// The resolved scenario as TOML: every key explicit; `regolith run` on it reproduces
    /// the run.
    fn to_toml(&self) -> String {
        self.resolved.to_toml()
    }

    /// The overrides given so far, as `KEY=VALUE` (the CLI's `--set` arguments).
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.sets.clone()
    }

    /// Its kind (`wheel`, `pendulum`, ...).
    #[getter]
    fn kind(&self) -> &'static str {
        self.resolved.kind.name()
    }

    /// Its name: the built-in's or the file's stem.
    #[getter]
    fn name(&self) -> String {
        self.run_name()
    }

    /// Time step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.resolved.spec.dt
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, kind={:?}, overrides={:?})",
            self.origin,
            self.kind(),
            self.sets
        )
    }
}

/// The names of the built-in scenarios.
#[pyfunction]
pub fn builtins() -> Vec<&'static str> {
    regolith_io::scenario::builtin::names()
}
