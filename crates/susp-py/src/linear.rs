//! `susp.linearize` and `susp.frequency_response`: the linear model of a scenario at rest and
//! its frequency response ([`susp_core::linear`]) on numpy arrays. No numerical code here.

use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, Complex64, IntoPyArray, PyArray1, PyArray2, PyArrayLike1};
use pyo3::exceptions::{PyImportError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use susp_core::linear::{self, DMatrix, LinearError};

use crate::guard;

/// The Python exception class `susp.LinearError`.
mod exc {
    pyo3::create_exception!(
        susp,
        LinearError,
        crate::exc::SuspError,
        "No linear model or frequency response: .reason (\"not_linear\", \"unknown_input\", \"unknown_output\", \"frequency\", \"pole\", \"law\", \"design\", \"sweep\", \"sweep_run\")."
    );
}

fn reason(e: &LinearError) -> &'static str {
    match e {
        LinearError::NotLinear { .. } | LinearError::ActuatedQuarter { .. } => "not_linear",
        LinearError::UnknownInput { .. } => "unknown_input",
        LinearError::UnknownOutput { .. } => "unknown_output",
        LinearError::Frequency(_) => "frequency",
        LinearError::Pole(_) => "pole",
        LinearError::Law(_) => "law",
        LinearError::Design(_) => "design",
        LinearError::Sweep(_) => "sweep",
        LinearError::SweepRun(_) => "sweep_run",
    }
}

fn linear_err(py: Python<'_>, e: &LinearError) -> PyErr {
    let err = PyErr::new::<exc::LinearError, _>(e.to_string());
    // Setting an attribute on a fresh exception instance cannot fail in practice; if it did,
    // the error itself is still the right one to raise.
    let _ = err.value(py).setattr("reason", reason(e));
    err
}

fn array<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A scenario's linear model at rest: x' = A x + B u, y = C x + D u.
#[pyclass(name = "LinearModel", module = "susp", frozen)]
pub(crate) struct LinearModel {
    inner: linear::LinearModel,
}

fn names(v: &[linear::Channel]) -> Vec<String> {
    v.iter().map(|c| c.name.clone()).collect()
}

fn units(v: &[linear::Channel]) -> Vec<String> {
    v.iter().map(|c| c.unit.clone()).collect()
}

#[pymethods]
impl LinearModel {
    /// State matrix A (n×n float64 array).
    #[getter]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        array(py, &self.inner.a)
    }
    /// Input matrix B (n×m).
    #[getter]
    fn b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        array(py, &self.inner.b)
    }
    /// Output matrix C (p×n).
    #[getter]
    fn c<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        array(py, &self.inner.c)
    }
    /// Feedthrough D (p×m).
    #[getter]
    fn d<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        array(py, &self.inner.d)
    }
    /// Rest state (float64 array, the states' units).
    #[getter]
    fn x0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.x0)
    }
    /// State names.
    #[getter]
    fn states(&self) -> Vec<String> {
        names(&self.inner.states)
    }
    /// Input names: road height and velocity per wheel, then the actuator command.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        names(&self.inner.inputs)
    }
    /// Output names.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        names(&self.inner.outputs)
    }
    /// Units of the states, inputs and outputs: {"states": [...], "inputs": [...], "outputs": [...]}.
    #[getter]
    fn units<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("states", units(&self.inner.states))?;
        d.set_item("inputs", units(&self.inner.inputs))?;
        d.set_item("outputs", units(&self.inner.outputs))?;
        Ok(d)
    }
    /// The vehicle model's scenario name.
    #[getter]
    fn model(&self) -> &'static str {
        self.inner.model
    }
    /// The law closing the loop, or None for the plant alone.
    #[getter]
    fn law(&self) -> Option<&'static str> {
        self.inner.law
    }
    /// The model as a python-control `StateSpace` with the state, input and output names.
    /// Raises ImportError when python-control is not installed.
    fn to_control<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let control = py.import("control").map_err(|e| {
            PyImportError::new_err(format!(
                "LinearModel.to_control needs python-control (pip install control): {e}"
            ))
        })?;
        let kw = PyDict::new(py);
        kw.set_item("states", self.states())?;
        kw.set_item("inputs", self.inputs())?;
        kw.set_item("outputs", self.outputs())?;
        control
            .getattr("ss")?
            .call((self.a(py), self.b(py), self.c(py), self.d(py)), Some(&kw))
    }
    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!(
            "susp.LinearModel(model={:?}, law={}, {} states, {} inputs, {} outputs)",
            m.model,
            m.law.map_or("None".into(), |l| format!("{l:?}")),
            m.states.len(),
            m.inputs.len(),
            m.outputs.len()
        )
    }
}

/// Linearises a scenario (the same inputs as `run`) at rest on a flat road.
///
/// The closed loop when the law is linear (passive, skyhook, lqr, hinf, open-loop); with
/// `open_loop=True` the `[vehicle]` plant alone for any law. Raises LinearError (reason
/// "not_linear" for another law), ScenarioError, OSError, TypeError as `run` does.
#[pyfunction]
#[pyo3(signature = (scenario, *, open_loop = false))]
fn linearize(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    open_loop: bool,
) -> PyResult<LinearModel> {
    let scn = crate::load(py, scenario)?;
    let inner = guard(|| linear::linearize(&scn, open_loop))?.map_err(|e| linear_err(py, &e))?;
    Ok(LinearModel { inner })
}

/// A frequency response: complex gain per output and frequency.
#[pyclass(name = "FrequencyResponse", module = "susp", frozen)]
struct FrequencyResponse {
    /// Frequencies, Hz (float64 array).
    #[pyo3(get)]
    freqs: Py<PyArray1<f64>>,
    /// The input's name.
    #[pyo3(get)]
    input: String,
    /// The input's unit.
    #[pyo3(get)]
    input_unit: String,
    /// Output names (rows of `response`).
    #[pyo3(get)]
    outputs: Py<PyList>,
    /// Output units.
    #[pyo3(get)]
    units: Py<PyList>,
    /// Complex gain, outputs × freqs (complex128 array), output unit per input unit.
    #[pyo3(get)]
    response: Py<PyArray2<Complex64>>,
    /// |response| (float64, outputs × freqs).
    #[pyo3(get)]
    gain: Py<PyArray2<f64>>,
    /// arg response in degrees, in (−180, 180] (float64, outputs × freqs).
    #[pyo3(get)]
    phase_deg: Py<PyArray2<f64>>,
    /// Output name -> |W_k| |G| (ISO 2631-1 comfort weighting), for the accelerations only.
    #[pyo3(get)]
    wk_weighted_gain: Py<PyDict>,
}

#[pymethods]
impl FrequencyResponse {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "susp.FrequencyResponse(input={:?}, {} outputs x {} frequencies)",
            self.input,
            self.outputs.bind(py).len(),
            self.freqs.bind(py).len()?
        ))
    }
}

/// The frequency response of a scenario's linear model (or of a `LinearModel`) at `freqs` Hz.
///
/// `input`: "road_height" (per m of a road profile, every wheel in phase), "road_velocity"
/// (per m/s of it), "road_height_i" / "road_velocity_i" (wheel i of a multi-corner model), or
/// an actuator command input. `outputs`: names (default all). `method="sine-sweep"` simulates
/// a quarter-car scenario on sine roads of `amplitude` m instead (any law; `settle` s before
/// the fit, `jobs` threads). Raises LinearError (reasons "unknown_input", "unknown_output",
/// "frequency", "pole", "not_linear", "sweep", "sweep_run"), ValueError (method), TypeError (a
/// LinearModel for a sine sweep), and the errors of `linearize` for a scenario.
#[pyfunction]
#[pyo3(signature = (
    scenario, freqs, *, input = "road_height", outputs = None, open_loop = false,
    method = "analytic", amplitude = 0.01, settle = None, jobs = 0
))]
#[allow(clippy::too_many_arguments)]
fn frequency_response(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    freqs: PyArrayLike1<'_, f64, AllowTypeChange>,
    input: &str,
    outputs: Option<Vec<String>>,
    open_loop: bool,
    method: &str,
    amplitude: f64,
    settle: Option<f64>,
    jobs: usize,
) -> PyResult<FrequencyResponse> {
    let freqs = freqs.as_array().to_vec();
    let outputs = outputs.unwrap_or_default();
    let picked: Vec<&str> = outputs.iter().map(String::as_str).collect();
    let r = match method {
        "analytic" => {
            let model = match scenario.cast::<LinearModel>() {
                Ok(m) => m.get().inner.clone(),
                Err(_) => linearize(py, scenario, open_loop)?.inner,
            };
            guard(|| linear::frequency_response(&model, input, &picked, &freqs))?
        }
        "sine-sweep" => {
            if scenario.cast::<LinearModel>().is_ok() || open_loop {
                return Err(PyTypeError::new_err(
                    "a sine sweep runs a scenario (not a LinearModel, no open_loop)",
                ));
            }
            let scn = crate::load(py, scenario)?;
            let opts = linear::SweepOptions {
                amplitude,
                settle,
                jobs,
            };
            py.detach(|| guard(|| linear::sine_sweep(&scn, input, &picked, &freqs, &opts)))?
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "method must be \"analytic\" or \"sine-sweep\", not {other:?}"
            )));
        }
    }
    .map_err(|e| linear_err(py, &e))?;
    let (p, n) = (r.outputs.len(), r.freqs.len());
    let cell = |o: usize, k: usize| r.response[o][k];
    let response = Array2::from_shape_fn((p, n), |(o, k)| {
        Complex64::new(cell(o, k).re, cell(o, k).im)
    });
    let gain = Array2::from_shape_fn((p, n), |(o, k)| cell(o, k).norm());
    let phase = Array2::from_shape_fn((p, n), |(o, k)| cell(o, k).arg().to_degrees());
    let wk = PyDict::new(py);
    for o in 0..p {
        if let Some(w) = r.weighted_gain(o) {
            wk.set_item(&r.outputs[o].name, PyArray1::from_vec(py, w))?;
        }
    }
    Ok(FrequencyResponse {
        freqs: PyArray1::from_vec(py, r.freqs.clone()).unbind(),
        input: r.input.name.clone(),
        input_unit: r.input.unit.clone(),
        outputs: PyList::new(py, names(&r.outputs))?.unbind(),
        units: PyList::new(py, units(&r.outputs))?.unbind(),
        response: response.into_pyarray(py).unbind(),
        gain: gain.into_pyarray(py).unbind(),
        phase_deg: phase.into_pyarray(py).unbind(),
        wk_weighted_gain: wk.unbind(),
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("LinearError", py.get_type::<exc::LinearError>())?;
    py.get_type::<exc::LinearError>().setattr("reason", "")?;
    m.add_class::<LinearModel>()?;
    m.add_class::<FrequencyResponse>()?;
    m.add_function(wrap_pyfunction!(linearize, m)?)?;
    m.add_function(wrap_pyfunction!(frequency_response, m)?)?;
    m.add("HinfError", py.get_type::<hinf_exc::HinfError>())?;
    py.get_type::<hinf_exc::HinfError>().setattr("reason", "")?;
    py.get_type::<hinf_exc::HinfError>()
        .setattr("assumption", py.None())?;
    m.add_function(wrap_pyfunction!(hinfsyn, m)?)?;
    Ok(())
}

/// The Python exception class `susp.HinfError`.
mod hinf_exc {
    pyo3::create_exception!(
        susp,
        HinfError,
        crate::exc::SuspError,
        "No H-infinity controller: .reason (\"shape\", \"assumption\", \"infeasible\"), .assumption (the DGKF assumption broken, or None)."
    );
}

fn hinf_err(py: Python<'_>, e: &susp_core::linalg::HinfError) -> PyErr {
    use susp_core::linalg::HinfError as E;
    let err = PyErr::new::<hinf_exc::HinfError, _>(e.to_string());
    let (reason, assumption) = match e {
        E::Shape(_) => ("shape", None),
        E::Assumption { assumption, .. } => ("assumption", Some(*assumption)),
        E::Infeasible(_) => ("infeasible", None),
    };
    // Attributes of a fresh exception instance; the error itself is right either way.
    let _ = err.value(py).setattr("reason", reason);
    let _ = err.value(py).setattr("assumption", assumption);
    err
}

/// A float64 matrix from any array-like (a scalar is 1×1, a vector a row).
fn matrix(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<DMatrix<f64>> {
    let np = py.import("numpy")?;
    let kw = PyDict::new(py);
    kw.set_item("dtype", np.getattr("float64")?)?;
    let arr = np.getattr("asarray")?.call((obj,), Some(&kw))?;
    let arr = np.getattr("atleast_2d")?.call1((arr,))?;
    let arr: numpy::PyReadonlyArray2<'_, f64> = arr.extract()?;
    let v = arr.as_array();
    Ok(DMatrix::from_fn(v.nrows(), v.ncols(), |i, j| v[[i, j]]))
}

/// (A, B, C, D) of a python-control `StateSpace` (attributes A, B, C, D), a `LinearModel` or
/// a sequence of four array-likes.
fn plant_matrices(py: Python<'_>, p: &Bound<'_, PyAny>) -> PyResult<[DMatrix<f64>; 4]> {
    if let Ok(m) = p.cast::<LinearModel>() {
        let m = &m.get().inner;
        return Ok([m.a.clone(), m.b.clone(), m.c.clone(), m.d.clone()]);
    }
    let parts: Vec<Bound<'_, PyAny>> = if p.hasattr("A")? && p.hasattr("D")? {
        ["A", "B", "C", "D"]
            .iter()
            .map(|k| p.getattr(*k))
            .collect::<PyResult<_>>()?
    } else {
        let v: Vec<Bound<'_, PyAny>> = p.extract().map_err(|_| {
            PyTypeError::new_err(
                "P must be a StateSpace (A, B, C, D attributes), a LinearModel or (A, B, C, D)",
            )
        })?;
        if v.len() != 4 {
            return Err(PyTypeError::new_err(format!(
                "P as a sequence needs 4 matrices (A, B, C, D), got {}",
                v.len()
            )));
        }
        v
    };
    Ok([
        matrix(py, &parts[0])?,
        matrix(py, &parts[1])?,
        matrix(py, &parts[2])?,
        matrix(py, &parts[3])?,
    ])
}

type Quad<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

fn quad<'py>(py: Python<'py>, m: &[DMatrix<f64>; 4]) -> Quad<'py> {
    (
        array(py, &m[0]),
        array(py, &m[1]),
        array(py, &m[2]),
        array(py, &m[3]),
    )
}

/// H∞ output-feedback synthesis, as python-control's `hinfsyn(P, nmeas, ncon)`: the last
/// `ncon` inputs of P are the controls, the last `nmeas` outputs the measurements. Returns
/// (K, gamma, CL): the controller u = K y and the closed loop w -> z as (A, B, C, D) tuples of
/// arrays, with ‖CL‖∞ < gamma, gamma optimal to 1e-4. Raises HinfError.
#[pyfunction]
#[pyo3(signature = (p, nmeas, ncon, /))]
fn hinfsyn<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    nmeas: usize,
    ncon: usize,
) -> PyResult<(Quad<'py>, f64, Quad<'py>)> {
    let [a, b, c, d] = plant_matrices(py, p)?;
    let r = py
        .detach(|| guard(|| susp_core::linalg::hinfsyn(&a, &b, &c, &d, nmeas, ncon)))?
        .map_err(|e| hinf_err(py, &e))?;
    Ok((quad(py, &r.k), r.gamma, quad(py, &r.closed_loop)))
}
