//! Controllers written in Python: `susp.run(scenario, controller=f)` and the step-wise run
//! behind `susp.gym` (`_susp.Stepper`).
//!
//! The engine runs without the interpreter lock; at each controller sample the law reattaches,
//! calls `f(t, measured)` with `measured` a dict of floats (the `/plant` fields by name, the
//! names of `Result.signals`) and reads the command back: a float on a one-input model, a
//! sequence of one float per input on a multi-corner one, in the input's unit (on a model with
//! semi-active dampers each corner's device command: N s/m of a CDC damper, A of an MR damper). An exception inside `f` stops the run
//! and is raised from `susp.run` as it was (its own traceback).

use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use susp_core::SimError;
use susp_core::engine::external::ExternalLaw;
use susp_core::engine::stepper::{Step, Stepper as CoreStepper};
use susp_core::signal::SignalInfo;

use crate::{guard, load, run_err};

/// A Python callable (or an object with `__call__` and, optionally, `reset()`) as the law.
pub struct PyLaw {
    f: Py<PyAny>,
    names: Vec<Py<PyString>>,
    inputs: Vec<&'static str>,
    /// The exception the callable raised (or the wrong command it returned): raised after the
    /// run in place of the engine's error.
    pub error: Option<PyErr>,
}

impl PyLaw {
    /// The law `f`.
    pub fn new(f: Py<PyAny>) -> Self {
        Self {
            f,
            names: Vec::new(),
            inputs: Vec::new(),
            error: None,
        }
    }

    /// Stops the run at `t` for `err`, kept to be raised.
    fn stop(&mut self, t: f64, err: PyErr) -> SimError {
        self.error = Some(err);
        SimError::Controller {
            time: t,
            what: "the Python controller raised an exception",
        }
    }
}

/// The command `r` returned by a Python controller, written into `out`.
fn command(r: &Bound<'_, PyAny>, inputs: &[&str], out: &mut [f64]) -> PyResult<()> {
    if out.len() == 1 {
        out[0] = r.extract::<f64>().map_err(|_| {
            PyTypeError::new_err(format!(
                "the controller must return a float (the command {}), not {}",
                inputs[0],
                type_name(r)
            ))
        })?;
        return Ok(());
    }
    let values: Vec<f64> = r.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "the controller must return a sequence of {} floats ({}), not {}",
            out.len(),
            inputs.join(", "),
            type_name(r)
        ))
    })?;
    if values.len() != out.len() {
        return Err(PyValueError::new_err(format!(
            "the controller returned {} values; the model has {} inputs ({})",
            values.len(),
            out.len(),
            inputs.join(", ")
        )));
    }
    out.copy_from_slice(&values);
    Ok(())
}

fn type_name(r: &Bound<'_, PyAny>) -> String {
    r.get_type()
        .name()
        .map_or_else(|_| "?".into(), |n| n.to_string())
}

impl ExternalLaw for PyLaw {
    fn begin(&mut self, measured: &[SignalInfo], commands: &[SignalInfo]) -> Result<(), SimError> {
        self.inputs = commands.iter().map(|c| c.name).collect();
        Python::attach(|py| {
            self.names = measured
                .iter()
                .map(|s| PyString::intern(py, s.name).unbind())
                .collect();
            let f = self.f.bind(py);
            if f.hasattr("reset")? {
                f.call_method0("reset")?;
            }
            Ok(())
        })
        .map_err(|e| self.stop(0.0, e))
    }

    fn update(&mut self, t: f64, measured: &[f64], out: &mut [f64]) -> Result<(), SimError> {
        let outcome = Python::attach(|py| -> PyResult<()> {
            let d = PyDict::new(py);
            for (k, v) in self.names.iter().zip(measured) {
                d.set_item(k.bind(py), *v)?;
            }
            let r = self.f.bind(py).call1((t, d))?;
            command(&r, &self.inputs, out)
        });
        outcome.map_err(|e| self.stop(t, e))
    }
}

/// A run of a scenario stepped from Python, one controller sample at a time (the engine of
/// `susp.gym.SuspensionEnv`).
#[pyclass(name = "Stepper", module = "susp._susp", unsendable)]
pub struct Stepper {
    inner: CoreStepper,
    measured: Vec<String>,
    inputs: Vec<String>,
}

#[pymethods]
impl Stepper {
    /// Starts `scenario` (a path, TOML text or a dict, as for `susp.run`), with its random
    /// road reseeded by `seed` when given, and runs to its first controller sample.
    #[new]
    #[pyo3(signature = (scenario, *, seed = None))]
    fn new(py: Python<'_>, scenario: &Bound<'_, PyAny>, seed: Option<u64>) -> PyResult<Self> {
        let mut scn = load(py, scenario)?;
        if let Some(s) = seed {
            scn.road.set_seed(s);
        }
        let inner = py
            .detach(|| guard(|| CoreStepper::start(scn)))?
            .map_err(|e| run_err(py, e, None, false))?;
        let names = |s: &[SignalInfo]| s.iter().map(|m| m.name.to_owned()).collect();
        Ok(Self {
            measured: names(inner.measured()),
            inputs: names(inner.inputs()),
            inner,
        })
    }

    /// Names of the measured signals, in the order of `values`.
    #[getter]
    fn measured(&self) -> Vec<String> {
        self.measured.clone()
    }

    /// Names of the commands `step` takes, in order.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.inputs.clone()
    }

    /// `(u_min, u_max)` of every command on a model with semi-active dampers (the device's
    /// range, in the commands' unit); None for a force or valve command.
    #[getter]
    fn command_range(&self) -> Option<(f64, f64)> {
        self.inner.command_range()
    }

    /// Units of the commands, in order.
    #[getter]
    fn input_units(&self) -> Vec<String> {
        self.inner
            .inputs()
            .iter()
            .map(|m| m.unit.to_owned())
            .collect()
    }

    /// Units of the measured signals, in order.
    #[getter]
    fn measured_units(&self) -> Vec<String> {
        self.inner
            .measured()
            .iter()
            .map(|m| m.unit.to_owned())
            .collect()
    }

    /// Time of the current sample, s (None once the run has ended).
    #[getter]
    fn time(&self) -> Option<f64> {
        match self.inner.state() {
            Step::Sample(t, _) => Some(t),
            Step::Done(_) => None,
        }
    }

    /// The measured values at the current sample (None once the run has ended).
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        match self.inner.state() {
            Step::Sample(_, m) => Some(PyArray1::from_slice(py, m)),
            Step::Done(_) => None,
        }
    }

    /// Holds `command` (one float per input) until the next controller sample and runs to it.
    /// Returns True at a sample, False when the run has ended (then `metrics` holds its
    /// metrics, or raises the SimulationError that stopped it).
    fn step(&mut self, py: Python<'_>, command: Vec<f64>) -> PyResult<bool> {
        if command.len() != self.inputs.len() {
            return Err(PyValueError::new_err(format!(
                "{} commands given; the model has {} inputs ({})",
                command.len(),
                self.inputs.len(),
                self.inputs.join(", ")
            )));
        }
        if let Some(bad) = command.iter().find(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "the command must be finite, got {bad}"
            )));
        }
        let inner = &mut self.inner;
        let at_sample = py.detach(|| matches!(inner.step(&command), Step::Sample(..)));
        Ok(at_sample)
    }

    /// The run's metrics once it has ended (None before); raises the SimulationError that
    /// stopped it.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Step::Done(outcome) = self.inner.state() else {
            return Ok(None);
        };
        match outcome {
            Ok(m) => {
                let d = PyDict::new(py);
                for x in m.as_slice() {
                    d.set_item(x.name, x.value.as_f64())?;
                }
                Ok(Some(d))
            }
            Err(susp_core::engine::Error::Simulation(s)) => Err(run_err(
                py,
                susp_core::engine::Error::Simulation(s.clone()),
                None,
                false,
            )),
            Err(e) => Err(PyValueError::new_err(e.to_string())),
        }
    }
}

/// Adds the stepper to the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Stepper>()
}
