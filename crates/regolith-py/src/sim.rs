//! `regolith._regolith.Sim`: a run paused between calls ([`Session`]). Every call that steps
//! releases the GIL; state goes out as copies in stable-id order (grains are reordered by the
//! neighbour sort, so views would go stale), or into an `out=` buffer.

use crate::convert::session_err;
use crate::scenario::PyScenario;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use regolith_engine::{ContactElement, Dof, Schedule, World};
use regolith_io::session::{BodyView, Session, SessionOptions};
use std::path::PathBuf;
use std::sync::Mutex;

/// A simulation of a scenario.
#[pyclass(name = "Sim", module = "regolith._regolith")]
pub struct PySim {
    session: Mutex<Session>,
    threads: usize,
}

/// Per-grain values of the free grains in stable-id order.
fn by_id(w: &World, f: impl Fn(usize) -> [f64; 2]) -> Vec<[f64; 2]> {
    w.grains.index_by_id().into_iter().map(f).collect()
}

/// One value per free grain in stable-id order.
fn by_id1(w: &World, f: impl Fn(usize) -> f64) -> Vec<f64> {
    w.grains.index_by_id().into_iter().map(f).collect()
}

/// `n x 2` values as an array, or copied into `out` (checked type and shape).
fn pairs<'py>(
    py: Python<'py>,
    v: Vec<[f64; 2]>,
    out: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = v.len();
    match out {
        Some(o) => {
            let wanted = || format!("out must be a float64 array of shape ({n}, 2)");
            let o = o.cast_into::<PyArray2<f64>>().map_err(|e| {
                PyTypeError::new_err(format!(
                    "{}; got {}",
                    wanted(),
                    described(e.into_inner().as_any())
                ))
            })?;
            let shape = o.shape().to_vec();
            if shape != [n, 2] {
                return Err(PyValueError::new_err(format!(
                    "{}; got shape {shape:?} (one row per grain)",
                    wanted()
                )));
            }
            let mut rw = o
                .try_readwrite()
                .map_err(|_| PyValueError::new_err(format!("{}, writeable", wanted())))?;
            let mut a = rw.as_array_mut();
            for (k, p) in v.iter().enumerate() {
                a[[k, 0]] = p[0];
                a[[k, 1]] = p[1];
            }
            drop(rw);
            Ok(o)
        }
        None => {
            let flat: Vec<f64> = v.into_iter().flatten().collect();
            let a = Array2::from_shape_vec((n, 2), flat).expect("n x 2");
            Ok(a.into_pyarray(py))
        }
    }
}

/// What a wrong `out=` is: an array's dtype and shape, else its type.
fn described(o: &Bound<'_, PyAny>) -> String {
    match o.cast::<numpy::PyUntypedArray>() {
        Ok(a) => format!("a {} array of shape {:?}", a.dtype(), a.shape()),
        Err(_) => o
            .get_type()
            .name()
            .map_or("an object".to_string(), |n| n.to_string()),
    }
}

/// `n` values as an array, or copied into `out` (checked type and shape).
fn singles<'py>(
    py: Python<'py>,
    v: Vec<f64>,
    out: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    match out {
        Some(o) => {
            let n = v.len();
            let wanted = || format!("out must be a float64 array of shape ({n},)");
            let o = o.cast_into::<PyArray1<f64>>().map_err(|e| {
                PyTypeError::new_err(format!(
                    "{}; got {}",
                    wanted(),
                    described(e.into_inner().as_any())
                ))
            })?;
            if o.shape() != [n] {
                return Err(PyValueError::new_err(format!(
                    "{}; got shape {:?} (one value per grain)",
                    wanted(),
                    o.shape()
                )));
            }
            let mut rw = o
                .try_readwrite()
                .map_err(|_| PyValueError::new_err(format!("{}, writeable", wanted())))?;
            let mut a = rw.as_array_mut();
            for (k, x) in v.into_iter().enumerate() {
                a[k] = x;
            }
            drop(rw);
            Ok(o)
        }
        None => Ok(Array1::from_vec(v).into_pyarray(py)),
    }
}

fn body_index(w: &World, name: &str) -> Result<usize, String> {
    w.bodies.iter().position(|b| b.name == name).ok_or_else(|| {
        let names: Vec<&str> = w.bodies.iter().map(|b| b.name.as_str()).collect();
        if names.is_empty() {
            format!("body `{name}`: this run has no bodies")
        } else {
            format!("body `{name}`: not one of {}", names.join(", "))
        }
    })
}

fn element(e: &ContactElement) -> (i64, &'static str) {
    match e {
        ContactElement::Grain(id) => (*id as i64, "grain"),
        ContactElement::Wall(k) => (*k as i64, "wall"),
        ContactElement::Body(k) => (*k as i64, "body"),
    }
}

impl PySim {
    fn session(&self) -> std::sync::MutexGuard<'_, Session> {
        self.session.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Runs `f` on the paused world; its `Err` is a `ValueError`.
    fn world<R: Send + 'static>(
        &self,
        f: impl FnOnce(&mut World) -> Result<R, String> + Send + 'static,
    ) -> PyResult<R> {
        self.session()
            .with_world(f)
            .map_err(session_err)?
            .map_err(PyValueError::new_err)
    }

    /// Steps to world step `target` with the GIL released, noticing Ctrl-C.
    fn go(&self, py: Python<'_>, target: u64) -> PyResult<f64> {
        let mut guard = self.session();
        let s: &mut Session = &mut guard;
        let mut interrupted = false;
        let r = py.detach(|| {
            s.run_to(target, &mut || {
                interrupted = Python::attach(|py| py.check_signals().is_err());
                interrupted
            })
        });
        r.map_err(session_err)?;
        if interrupted {
            return Err(PyKeyboardInterrupt::new_err(format!(
                "interrupted at t = {} s (step {}); the simulation is paused and can go on",
                s.time(),
                s.steps()
            )));
        }
        Ok(s.time())
    }
}

#[pymethods]
impl PySim {
    /// Builds the scenario's test bed on its own thread, paused before its first step.
    /// `out`: also write the run directory `regolith run --out` writes. `state`: continue from
    /// a saved state (`get_state`, `regolith state save`) of the same scenario.
    #[new]
    #[pyo3(signature = (scenario, threads = 1, out = None, name = None, state = None))]
    fn new(
        py: Python<'_>,
        scenario: &PyScenario,
        threads: i64,
        out: Option<PathBuf>,
        name: Option<String>,
        state: Option<Vec<u8>>,
    ) -> PyResult<Self> {
        if !(0..=1024).contains(&threads) {
            return Err(PyValueError::new_err(format!(
                "threads = {threads}: allowed range [0, 1024] (0: all cores)"
            )));
        }
        let threads = threads as usize;
        let opts = SessionOptions {
            threads,
            out,
            name: name.unwrap_or_else(|| scenario.run_name()),
            state,
        };
        let resolved = scenario.resolved.clone();
        let session = py
            .detach(|| Session::start(&resolved, opts))
            .map_err(session_err)?;
        Ok(PySim {
            session: Mutex::new(session),
            threads,
        })
    }

    /// Takes `n` steps (fewer if the run ends); returns the simulated time [s].
    #[pyo3(signature = (n = 1))]
    fn step(&self, py: Python<'_>, n: i64) -> PyResult<f64> {
        if n < 0 {
            return Err(PyValueError::new_err(format!("n = {n}: must be >= 0")));
        }
        let target = self.session().steps().saturating_add(n as u64);
        self.go(py, target)
    }

    /// Steps until world step `steps` is done (or the run ends); returns the time [s].
    fn step_to(&self, py: Python<'_>, steps: i64) -> PyResult<f64> {
        if steps < 0 {
            return Err(PyValueError::new_err(format!(
                "steps = {steps}: must be >= 0"
            )));
        }
        self.go(py, steps as u64)
    }

    /// Runs to the end; returns the summary (the figures of `summary.json`).
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.go(py, u64::MAX)?;
        self.summary(py)
    }

    /// The summary of the finished run (`None` while it runs).
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = self.session();
        match s.finished() {
            None => Ok(py.None().into_bound(py)),
            Some(Err(e)) => Err(session_err(e.clone())),
            Some(Ok(f)) => {
                let text = serde_json::Value::Object(f.summary.clone()).to_string();
                py.import("json")?.call_method1("loads", (text,))
            }
        }
    }

    /// Remarks about the finished run (the wheel reached the end of its bed).
    #[getter]
    fn notes(&self) -> Vec<String> {
        match self.session().finished() {
            Some(Ok(f)) => f.notes.clone(),
            _ => Vec::new(),
        }
    }

    /// The run directory written (`out=`), once finished.
    #[getter]
    fn run_dir(&self) -> Option<PathBuf> {
        match self.session().finished() {
            Some(Ok(f)) => f.dir.clone(),
            _ => None,
        }
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.session().time()
    }

    /// Steps done.
    #[getter]
    fn steps(&self) -> u64 {
        self.session().steps()
    }

    /// Time step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.session().dt()
    }

    /// Worker threads of the run.
    #[getter]
    fn threads(&self) -> usize {
        self.threads
    }

    /// Whether the run has ended.
    #[getter]
    fn finished(&self) -> bool {
        self.session().finished().is_some()
    }

    /// World step at which the drive phase started (`None` before).
    #[getter]
    fn drive_start(&self) -> Option<u64> {
        self.session().drive_start()
    }

    /// Remarks from building the bed (dt close to the stable bound).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.session().warnings().to_vec()
    }

    /// The resolved scenario TOML of the run.
    fn scenario_toml(&self) -> String {
        self.session().scenario().to_string()
    }

    /// `timeseries.csv`'s columns.
    fn columns(&self) -> Vec<String> {
        self.session().columns()
    }

    /// `timeseries.csv`'s columns and its rows so far, as (names, n x columns array).
    fn history_table<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
        let h = self.session().history();
        let cols = h.columns.len();
        let flat: Vec<f64> = h.rows.into_iter().flatten().collect();
        let a = Array2::from_shape_vec((flat.len() / cols.max(1), cols), flat)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok((h.columns, a.into_pyarray(py)))
    }

    /// The bed's state in the saved-state format, taken at its next safe point (the sim
    /// moves on to it: at once for `bed` and `custom`, within 256 steps for the others).
    fn get_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let mut guard = self.session();
        let s: &mut Session = &mut guard;
        let bytes = py.detach(|| s.state()).map_err(session_err)?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Grain centres [m], `n x 2`, in stable-id order.
    #[pyo3(signature = (out = None))]
    fn positions<'py>(
        &self,
        py: Python<'py>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = self.world(|w| Ok(by_id(w, |i| [w.grains.x[i], w.grains.y[i]])))?;
        pairs(py, v, out)
    }

    /// Grain velocities [m/s], `n x 2`.
    #[pyo3(signature = (out = None))]
    fn velocities<'py>(
        &self,
        py: Python<'py>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = self.world(|w| Ok(by_id(w, |i| [w.grains.vx[i], w.grains.vy[i]])))?;
        pairs(py, v, out)
    }

    /// Contact and body forces on each grain in the last step [N], `n x 2`.
    #[pyo3(signature = (out = None))]
    fn forces<'py>(
        &self,
        py: Python<'py>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = self.world(|w| Ok(by_id(w, |i| [w.grains.fx[i], w.grains.fy[i]])))?;
        pairs(py, v, out)
    }

    /// Grain spins [rad/s] (counter-clockwise positive).
    #[pyo3(signature = (out = None))]
    fn spins<'py>(
        &self,
        py: Python<'py>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = self.world(|w| Ok(by_id1(w, |i| w.grains.omega[i])))?;
        singles(py, v, out)
    }

    /// Grain radii [m].
    fn radii<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = self.world(|w| Ok(by_id1(w, |i| w.grains.radius[i])))?;
        singles(py, v, None)
    }

    /// Grain masses [kg].
    fn masses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = self.world(|w| Ok(by_id1(w, |i| w.grains.mass[i])))?;
        singles(py, v, None)
    }

    /// Gravity [m/s^2].
    #[getter]
    fn gravity(&self) -> PyResult<(f64, f64)> {
        self.world(|w| Ok((w.gravity[0], w.gravity[1])))
    }

    /// Stable grain ids (0..n: the rows of every per-grain array).
    fn ids<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u32>>> {
        let n = self.world(|w| Ok(w.grains.n_free as u32))?;
        Ok(Array1::from_iter(0..n).into_pyarray(py))
    }

    /// The contacts carrying force, as a dict of arrays (the Python layer makes them one
    /// structured array).
    fn contact_table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let records = self.world(|w| Ok(w.contacts()))?;
        let d = PyDict::new(py);
        let n = records.len();
        let kind: Vec<&str> = records.iter().map(|c| c.kind.name()).collect();
        let (i, i_kind): (Vec<i64>, Vec<&str>) = records.iter().map(|c| element(&c.i)).unzip();
        let (j, j_kind): (Vec<i64>, Vec<&str>) = records.iter().map(|c| element(&c.j)).unzip();
        let flat = |f: &dyn Fn(&regolith_engine::ContactRecord) -> [f64; 2]| {
            let v: Vec<f64> = records.iter().flat_map(f).collect();
            Array2::from_shape_vec((n, 2), v).expect("n x 2")
        };
        d.set_item("kind", kind)?;
        d.set_item("i", Array1::from_vec(i).into_pyarray(py))?;
        d.set_item("i_kind", i_kind)?;
        d.set_item("j", Array1::from_vec(j).into_pyarray(py))?;
        d.set_item("j_kind", j_kind)?;
        d.set_item("point", flat(&|c| c.point).into_pyarray(py))?;
        d.set_item("normal", flat(&|c| c.normal).into_pyarray(py))?;
        d.set_item("force", flat(&|c| c.force).into_pyarray(py))?;
        let col = |f: &dyn Fn(&regolith_engine::ContactRecord) -> f64| {
            Array1::from_iter(records.iter().map(f)).into_pyarray(py)
        };
        d.set_item("normal_force", col(&|c| c.normal_force))?;
        d.set_item("tangential_force", col(&|c| c.tangential_force))?;
        d.set_item("overlap", col(&|c| c.overlap))?;
        Ok(d)
    }

    /// The joints (robots): one dict each, in the robot file's order: `name`, `kind`
    /// (`revolute`, `prismatic`, `weld`), `motor` (`position`, `velocity`, `torque` or
    /// None), `max_effort`, `limits` ((lower, upper) or None), and after the last step
    /// `position` [rad or m], `velocity`, `effort` [N m or N] and `power` [W].
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        use regolith_engine::{JointId, JointKind, MotorMode};
        let joints = self.world(|w| {
            Ok(w.joints()
                .iter()
                .enumerate()
                .map(|(k, j)| (j.clone(), w.joint_state(JointId(k))))
                .collect::<Vec<_>>())
        })?;
        joints
            .into_iter()
            .map(|(j, s)| {
                let d = PyDict::new(py);
                d.set_item("name", j.name)?;
                let kind = match j.kind {
                    JointKind::Revolute => "revolute",
                    JointKind::Prismatic { .. } => "prismatic",
                    JointKind::Weld => "weld",
                };
                d.set_item("kind", kind)?;
                let motor = j.motor.map(|m| match m.mode {
                    MotorMode::Position { .. } => "position",
                    MotorMode::Velocity => "velocity",
                    MotorMode::Torque => "torque",
                });
                d.set_item("motor", motor)?;
                d.set_item("max_effort", j.motor.map(|m| m.max_effort))?;
                d.set_item("limits", j.limits.map(|l| (l[0], l[1])))?;
                d.set_item("position", s.position)?;
                d.set_item("velocity", s.velocity)?;
                d.set_item("effort", s.effort)?;
                d.set_item("power", s.power)?;
                Ok(d)
            })
            .collect()
    }

    /// Names of the rigid bodies.
    fn bodies(&self) -> PyResult<Vec<String>> {
        self.world(|w| Ok(w.bodies.iter().map(|b| b.name.clone()).collect()))
    }

    /// A body's pose, twist and wrench: `pos` [m], `angle` [rad], `vel` [m/s], `omega`
    /// [rad/s], `force` and `torque` (contacts, last step) [N, N m], `applied_force` and
    /// `applied_torque` (drive or `set_*`), `mass` [kg], `inertia` [kg m^2].
    fn body<'py>(&self, py: Python<'py>, name: String) -> PyResult<Bound<'py, PyDict>> {
        // From the view of the pause when it has the body (no call into the run's thread);
        // else from the world, which names the bodies there are.
        let seen = self.session().view().and_then(|v| v.body(&name).cloned());
        let b = match seen {
            Some(b) => b,
            None => self.world(move |w| Ok(BodyView::of(&w.bodies[body_index(w, &name)?])))?,
        };
        let d = PyDict::new(py);
        d.set_item("pos", (b.pos[0], b.pos[1]))?;
        d.set_item("angle", b.angle)?;
        d.set_item("vel", (b.vel[0], b.vel[1]))?;
        d.set_item("omega", b.omega)?;
        d.set_item("force", (b.force[0], b.force[1]))?;
        d.set_item("torque", b.torque)?;
        d.set_item("applied_force", (b.applied_force[0], b.applied_force[1]))?;
        d.set_item("applied_torque", b.applied_torque)?;
        d.set_item("mass", b.mass)?;
        d.set_item("inertia", b.inertia)?;
        Ok(d)
    }

    /// Applies `torque` [N m] (counter-clockwise positive) to body `name` every step from now
    /// on, in place of its drive's; `None` gives it back to the drive.
    #[pyo3(signature = (name, torque))]
    fn set_torque(&self, name: String, torque: Option<f64>) -> PyResult<()> {
        let k = self.world(move |w| body_index(w, &name))?;
        self.session().set_torque(k, torque);
        Ok(())
    }

    /// Applies `force` (fx, fy) [N] to body `name` every step from now on, in place of its
    /// drive's; `None` gives it back to the drive.
    #[pyo3(signature = (name, force))]
    fn set_force(&self, name: String, force: Option<(f64, f64)>) -> PyResult<()> {
        let k = self.world(move |w| body_index(w, &name))?;
        self.session().set_force(k, force.map(|f| [f.0, f.1]));
        Ok(())
    }

    /// Sets body `name`'s velocity: a prescribed degree of freedom keeps the new value from
    /// now on; a free one starts from it.
    #[pyo3(signature = (name, vx = None, vy = None, omega = None))]
    fn set_velocity(
        &self,
        name: String,
        vx: Option<f64>,
        vy: Option<f64>,
        omega: Option<f64>,
    ) -> PyResult<()> {
        self.world(move |w| {
            let k = body_index(w, &name)?;
            let b = &mut w.bodies[k];
            for (axis, v) in [vx, vy, omega].into_iter().enumerate() {
                let Some(v) = v else { continue };
                if !v.is_finite() {
                    return Err(format!("set_velocity: {v} is not finite"));
                }
                match &mut b.motion[axis] {
                    Dof::Prescribed(s) => *s = Schedule::constant(v),
                    Dof::Free if axis == 2 => b.omega = v,
                    Dof::Free => b.vel[axis] = v,
                }
            }
            Ok(())
        })
    }

    /// Set points the drives take now (`omega`, `slip`, `torque`, ...).
    fn set_points(&self) -> PyResult<Vec<(&'static str, f64)>> {
        self.world(|w| Ok(w.set_point_values()))
    }

    /// Changes a drive's set point from the next step on.
    fn set_point(&self, name: String, value: f64) -> PyResult<()> {
        self.session().set_point(&name, value).map_err(session_err)
    }

    fn __repr__(&self) -> String {
        let s = self.session();
        format!(
            "Sim(t={} s, steps={}, finished={})",
            s.time(),
            s.steps(),
            if s.finished().is_some() {
                "True"
            } else {
                "False"
            }
        )
    }
}
