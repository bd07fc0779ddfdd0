//! `susp.lqr`, `susp.dlqr`, `susp.lqe`, `susp.care`, `susp.dare`: the Riccati solvers of
//! [`susp_core::linalg`] on numpy arrays.
//!
//! The solvers are const-generic (fixed-size, no allocation), so the runtime shapes are mapped
//! onto monomorphised instances by [`dispatch!`]: states n = 1..=[`MAX_N`] and inputs (or
//! measured outputs) m = 1..=[`MAX_M`]. For `lqe` the noise dimension w only enters through
//! G·QN·Gᵀ and the positive-semidefiniteness test of QN, so G and QN are padded with zero
//! columns/rows to w = [`MAX_W`] instead of adding a third dispatch dimension; the padding is
//! exact (it adds zero terms to every sum and zero eigenvalues to QN, and the Jacobi sweeps skip
//! zero off-diagonal entries). There is no numerical code here.

use nalgebra::{Complex, SMatrix};
use numpy::ndarray::{Array1, Array2, ArrayView2};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use susp_core::linalg::{self, Diagnostics, RiccatiError};

use crate::guard;

/// Largest supported state dimension n.
const MAX_N: usize = 14;
/// Largest supported input dimension m (lqr/care) or output dimension p (lqe).
const MAX_M: usize = 4;
/// Largest supported noise dimension w of `lqe` (G is n×w).
const MAX_W: usize = MAX_N;

/// The Python exception class `susp.RiccatiError`.
mod exc {
    pyo3::create_exception!(
        susp,
        RiccatiError,
        crate::exc::SuspError,
        "No computed stabilising Riccati solution: .reason (e.g. \"not_stabilisable\"), .matrix (the argument at fault, or None)."
    );
}

/// The Python `reason` of a Rust error and the argument it names, if any.
fn reason(e: &RiccatiError) -> (&'static str, Option<&'static str>) {
    match *e {
        RiccatiError::NonFinite { matrix } => ("non_finite", Some(matrix)),
        RiccatiError::NotSymmetric { matrix, .. } => ("not_symmetric", Some(matrix)),
        RiccatiError::RNotPositiveDefinite { matrix, .. } => {
            ("r_not_positive_definite", Some(matrix))
        }
        RiccatiError::QNotPositiveSemidefinite { matrix, .. } => {
            ("q_not_positive_semidefinite", Some(matrix))
        }
        RiccatiError::NotStabilisable { .. } => ("not_stabilisable", None),
        RiccatiError::ImaginaryAxisEigenvalues { .. } => ("imaginary_axis", None),
        RiccatiError::UnitCircleEigenvalues { .. } => ("unit_circle", None),
        RiccatiError::NoConvergence { .. } => ("no_convergence", None),
        RiccatiError::NotStabilising { .. } => ("not_stabilising", None),
    }
}

fn riccati_err(py: Python<'_>, func: &str, e: &RiccatiError) -> PyErr {
    let (why, matrix) = reason(e);
    let err = exc::RiccatiError::new_err(format!("{func}: {e}"));
    let v = err.value(py);
    let set = || -> PyResult<()> {
        v.setattr("reason", why)?;
        v.setattr("matrix", matrix)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

// ---------------------------------------------------------------------------------------------
// Arguments

/// A real matrix argument, converted to float64 (a scalar is a 1×1 matrix).
fn matrix<'py>(
    func: &str,
    name: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let dtype = arr.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "b" | "i" | "u" | "f") {
        return Err(PyTypeError::new_err(format!(
            "{func}: `{name}` must be a real numeric array, not dtype {}",
            dtype.str()?
        )));
    }
    let arr = match arr.getattr("ndim")?.extract::<usize>()? {
        0 => arr.call_method1("reshape", ((1, 1),))?,
        2 => arr,
        d => {
            return Err(PyValueError::new_err(format!(
                "{func}: `{name}` must be a 2-D array (or a scalar for a 1×1 matrix), got a {d}-D array of shape {}",
                arr.getattr("shape")?.str()?
            )));
        }
    };
    arr.call_method1("astype", ("float64",))?.extract()
}

/// Checks that `x` is `rows`×`cols`; `what` says which dimensions the shape is made of.
fn expect_shape(
    func: &str,
    name: &str,
    x: &ArrayView2<'_, f64>,
    (rows, cols): (usize, usize),
    what: &str,
) -> PyResult<()> {
    let (r, c) = x.dim();
    if (r, c) == (rows, cols) {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{func}: `{name}` must have shape {what} = ({rows}, {cols}), got ({r}, {c})"
        )))
    }
}

/// Checks that a dimension read from an argument's shape is in the dispatched range.
fn expect_range(func: &str, dim: &str, value: usize, max: usize, from: &str) -> PyResult<()> {
    if (1..=max).contains(&value) {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{func}: unsupported size {dim} = {value} (from the shape of {from}); supported: {dim} = 1..={max}"
        )))
    }
}

/// The state dimension n of a square `a`.
fn states(func: &str, a: &ArrayView2<'_, f64>) -> PyResult<usize> {
    let (r, c) = a.dim();
    if r != c {
        return Err(PyValueError::new_err(format!(
            "{func}: `a` must be square (n, n), got ({r}, {c})"
        )));
    }
    expect_range(func, "n", r, MAX_N, "`a`")?;
    Ok(r)
}

// ---------------------------------------------------------------------------------------------
// Monomorphised calls

/// What a solver returns, with the sizes erased.
struct Solved {
    /// K (m×n) of lqr/dlqr, L (n×p) of lqe, None for care/dare.
    gain: Option<Array2<f64>>,
    s: Array2<f64>,
    e: Vec<Complex64>,
    diagnostics: Diagnostics,
}

fn to_smatrix<const R: usize, const C: usize>(x: &ArrayView2<'_, f64>) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| x[[i, j]])
}

fn to_array<const R: usize, const C: usize>(x: &SMatrix<f64, R, C>) -> Array2<f64> {
    Array2::from_shape_fn((R, C), |(i, j)| x[(i, j)])
}

fn to_complex(e: &[Complex<f64>]) -> Vec<Complex64> {
    e.iter().map(|z| Complex64::new(z.re, z.im)).collect()
}

#[derive(Clone, Copy)]
enum Op {
    Lqr,
    Dlqr,
    Care,
    Dare,
}

impl Op {
    fn name(self) -> &'static str {
        match self {
            Op::Lqr => "lqr",
            Op::Dlqr => "dlqr",
            Op::Care => "care",
            Op::Dare => "dare",
        }
    }
}

/// `op` on (A, B, Q, R) with A n×n, B n×m.
fn regulator<const N: usize, const M: usize>(
    op: Op,
    [a, b, q, r]: &[ArrayView2<'_, f64>; 4],
) -> Result<Solved, RiccatiError> {
    let (a, b) = (to_smatrix::<N, N>(a), to_smatrix::<N, M>(b));
    let (q, r) = (to_smatrix::<N, N>(q), to_smatrix::<M, M>(r));
    let design = |d: linalg::Lqr<N, M>| Solved {
        gain: Some(to_array(&d.k)),
        s: to_array(&d.s),
        e: to_complex(&d.e),
        diagnostics: d.diagnostics,
    };
    let solution = |s: linalg::RiccatiSolution<N>| Solved {
        gain: None,
        s: to_array(&s.s),
        e: to_complex(&s.closed_loop_eigenvalues),
        diagnostics: s.diagnostics,
    };
    Ok(match op {
        Op::Lqr => design(linalg::lqr(&a, &b, &q, &r)?),
        Op::Dlqr => design(linalg::dlqr(&a, &b, &q, &r)?),
        Op::Care => solution(linalg::care(&a, &b, &q, &r)?),
        Op::Dare => solution(linalg::dare(&a, &b, &q, &r)?),
    })
}

/// `lqe` on (A, G, C, QN, RN) with A n×n, C p×n; G and QN zero-padded to w = MAX_W.
fn estimator<const N: usize, const P: usize>(
    [a, g, c, qn, rn]: &[ArrayView2<'_, f64>; 5],
) -> Result<Solved, RiccatiError> {
    let w = qn.nrows();
    let g = SMatrix::<f64, N, MAX_W>::from_fn(|i, j| if j < w { g[[i, j]] } else { 0.0 });
    let qn =
        SMatrix::<f64, MAX_W, MAX_W>::from_fn(|i, j| if i < w && j < w { qn[[i, j]] } else { 0.0 });
    let d = linalg::lqe(
        &to_smatrix::<N, N>(a),
        &g,
        &to_smatrix::<P, N>(c),
        &qn,
        &to_smatrix::<P, P>(rn),
    )?;
    Ok(Solved {
        gain: Some(to_array(&d.l)),
        s: to_array(&d.p),
        e: to_complex(&d.e),
        diagnostics: d.diagnostics,
    })
}

/// `$f::<N, M>$args` for the runtime sizes `$n` ∈ 1..=14, `$m` ∈ 1..=4 (checked by the caller
/// against MAX_N and MAX_M; other sizes give None).
macro_rules! dispatch {
    ($n:expr, $m:expr, $f:ident $args:tt) => {
        dispatch!(@n $n, $m, $f $args, [1 2 3 4 5 6 7 8 9 10 11 12 13 14], [1 2 3 4])
    };
    (@n $n:expr, $m:expr, $f:ident $args:tt, [$($nn:literal)*], $ms:tt) => {
        match $n {
            $($nn => dispatch!(@m $m, $f $args, $nn, $ms),)*
            _ => None,
        }
    };
    (@m $m:expr, $f:ident $args:tt, $nn:literal, [$($mm:literal)*]) => {
        match $m {
            $($mm => Some($f::<$nn, $mm> $args),)*
            _ => None,
        }
    };
}

/// Runs a dispatched solver with the interpreter lock released and maps its errors.
fn solve(
    py: Python<'_>,
    func: &str,
    (n, m): (usize, usize),
    f: impl FnOnce() -> Option<Result<Solved, RiccatiError>> + Send,
) -> PyResult<Solved> {
    match py.detach(|| guard(f))? {
        Some(Ok(s)) => Ok(s),
        Some(Err(e)) => Err(riccati_err(py, func, &e)),
        None => Err(PyValueError::new_err(format!(
            "{func}: unsupported sizes n = {n}, m = {m}; supported: n = 1..={MAX_N}, m = 1..={MAX_M}"
        ))),
    }
}

/// Validates (A, B, Q, R) and solves `op`.
fn regulator_call(
    py: Python<'_>,
    op: Op,
    [a, b, q, r]: [&Bound<'_, PyAny>; 4],
) -> PyResult<Solved> {
    let func = op.name();
    let (a, b) = (matrix(func, "a", a)?, matrix(func, "b", b)?);
    let (q, r) = (matrix(func, "q", q)?, matrix(func, "r", r)?);
    let views = [a.as_array(), b.as_array(), q.as_array(), r.as_array()];
    let n = states(func, &views[0])?;
    let m = views[1].ncols();
    expect_shape(func, "b", &views[1], (n, m), "(n, m)")?;
    expect_range(func, "m", m, MAX_M, "`b`")?;
    expect_shape(func, "q", &views[2], (n, n), "(n, n)")?;
    expect_shape(func, "r", &views[3], (m, m), "(m, m)")?;
    solve(py, func, (n, m), || dispatch!(n, m, regulator(op, &views)))
}

type Array2Py<'py> = Bound<'py, PyArray2<f64>>;
type Design<'py> = (
    Array2Py<'py>,
    Array2Py<'py>,
    Bound<'py, PyArray1<Complex64>>,
);

fn design(py: Python<'_>, s: Solved) -> Design<'_> {
    let gain = s.gain.unwrap_or_else(|| Array2::zeros((0, 0)));
    (
        gain.into_pyarray(py),
        s.s.into_pyarray(py),
        Array1::from(s.e).into_pyarray(py),
    )
}

// ---------------------------------------------------------------------------------------------
// API

/// The stabilising solution of a CARE or DARE with its closed loop and diagnostics.
#[pyclass(name = "RiccatiSolution", module = "susp", frozen)]
struct RiccatiSolution {
    /// The symmetric stabilising solution S (n×n float64 array).
    #[pyo3(get)]
    s: Py<PyArray2<f64>>,
    /// Eigenvalues of the closed loop A − BK (complex128 array, sorted by real then imaginary
    /// part).
    #[pyo3(get)]
    e: Py<PyArray1<Complex64>>,
    /// Relative residual of S in the equation (scale-free; near 1e-16 means exact to rounding).
    #[pyo3(get)]
    residual: f64,
    /// ‖Ŝ − Ŝᵀ‖_F / ‖Ŝ‖_F of the raw solution before it was symmetrised.
    #[pyo3(get)]
    symmetry_error: f64,
    /// max Re λ(A − BK), 1/s for the CARE (negative).
    #[pyo3(get)]
    spectral_abscissa: f64,
    /// max |λ(A − BK)| (below 1 for the DARE).
    #[pyo3(get)]
    spectral_radius: f64,
    /// Sign-function (CARE) or doubling (DARE) iterations.
    #[pyo3(get)]
    iterations: usize,
    /// Newton polishing steps kept (0–3).
    #[pyo3(get)]
    newton_steps: usize,
}

#[pymethods]
impl RiccatiSolution {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let n = self.s.bind(py).len()?;
        Ok(format!(
            "susp.RiccatiSolution(n={n}, residual={:.3e}, spectral_abscissa={:.6e}, spectral_radius={:.6e}, iterations={}, newton_steps={})",
            self.residual,
            self.spectral_abscissa,
            self.spectral_radius,
            self.iterations,
            self.newton_steps
        ))
    }
}

fn solution(py: Python<'_>, s: Solved) -> RiccatiSolution {
    let d = s.diagnostics;
    RiccatiSolution {
        s: s.s.into_pyarray(py).unbind(),
        e: Array1::from(s.e).into_pyarray(py).unbind(),
        residual: d.residual,
        symmetry_error: d.symmetry_error,
        spectral_abscissa: d.spectral_abscissa,
        spectral_radius: d.spectral_radius,
        iterations: d.iterations,
        newton_steps: d.newton_steps,
    }
}

/// Continuous-time LQR: (K, S, E) with u = −Kx minimising ∫ xᵀQx + uᵀRu dt for x' = Ax + Bu,
/// K = R⁻¹BᵀS, AᵀS + SA − SBR⁻¹BᵀS + Q = 0, E = eig(A − BK) (as python-control's `lqr`).
/// a: n×n, b: n×m, q: n×n, r: m×m (n = 1..=14, m = 1..=4; scalars are 1×1). Raises
/// RiccatiError (no stabilising solution, see .reason), ValueError (shapes), TypeError (dtype).
#[pyfunction]
#[pyo3(signature = (a, b, q, r, /))]
fn lqr<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
) -> PyResult<Design<'py>> {
    regulator_call(py, Op::Lqr, [a, b, q, r]).map(|s| design(py, s))
}

/// Discrete-time LQR: (K, S, E) with u(k) = −K x(k) minimising Σ xᵀQx + uᵀRu for
/// x(k+1) = A x(k) + B u(k), K = (R + BᵀSB)⁻¹BᵀSA, S = AᵀSA − AᵀSB(R + BᵀSB)⁻¹BᵀSA + Q,
/// E = eig(A − BK) (as python-control's `dlqr`). Shapes and errors as `lqr`.
#[pyfunction]
#[pyo3(signature = (a, b, q, r, /))]
fn dlqr<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
) -> PyResult<Design<'py>> {
    regulator_call(py, Op::Dlqr, [a, b, q, r]).map(|s| design(py, s))
}

/// Stabilising solution of the CARE AᵀS + SA − SBR⁻¹BᵀS + Q = 0, as a RiccatiSolution (S,
/// closed-loop eigenvalues, diagnostics). Shapes and errors as `lqr`.
#[pyfunction]
#[pyo3(signature = (a, b, q, r, /))]
fn care(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    r: &Bound<'_, PyAny>,
) -> PyResult<RiccatiSolution> {
    regulator_call(py, Op::Care, [a, b, q, r]).map(|s| solution(py, s))
}

/// Stabilising solution of the DARE S = AᵀSA − AᵀSB(R + BᵀSB)⁻¹BᵀSA + Q, as a
/// RiccatiSolution. Shapes and errors as `lqr`.
#[pyfunction]
#[pyo3(signature = (a, b, q, r, /))]
fn dare(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    r: &Bound<'_, PyAny>,
) -> PyResult<RiccatiSolution> {
    regulator_call(py, Op::Dare, [a, b, q, r]).map(|s| solution(py, s))
}

/// Steady-state Kalman–Bucy estimator: (L, P, E) for x' = Ax + Bu + Gw, y = Cx + v with noise
/// intensities QN (w) and RN (v), L = PCᵀRN⁻¹, AP + PAᵀ − PCᵀRN⁻¹CP + G QN Gᵀ = 0,
/// E = eig(A − LC) (as python-control's `lqe`). a: n×n, g: n×w, c: p×n, qn: w×w, rn: p×p
/// (n = 1..=14, w = 1..=14, p = 1..=4). Errors as `lqr`; reason "not_stabilisable" means (C, A)
/// is not detectable.
#[pyfunction]
#[pyo3(signature = (a, g, c, qn, rn, /))]
fn lqe<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    g: &Bound<'py, PyAny>,
    c: &Bound<'py, PyAny>,
    qn: &Bound<'py, PyAny>,
    rn: &Bound<'py, PyAny>,
) -> PyResult<Design<'py>> {
    let func = "lqe";
    let (a, g, c) = (
        matrix(func, "a", a)?,
        matrix(func, "g", g)?,
        matrix(func, "c", c)?,
    );
    let (qn, rn) = (matrix(func, "qn", qn)?, matrix(func, "rn", rn)?);
    let views = [
        a.as_array(),
        g.as_array(),
        c.as_array(),
        qn.as_array(),
        rn.as_array(),
    ];
    let n = states(func, &views[0])?;
    let (w, p) = (views[1].ncols(), views[2].nrows());
    expect_shape(func, "g", &views[1], (n, w), "(n, w)")?;
    expect_range(func, "w", w, MAX_W, "`g`")?;
    expect_shape(func, "c", &views[2], (p, n), "(p, n)")?;
    expect_range(func, "p", p, MAX_M, "`c`")?;
    expect_shape(func, "qn", &views[3], (w, w), "(w, w)")?;
    expect_shape(func, "rn", &views[4], (p, p), "(p, p)")?;
    let s = solve(py, func, (n, p), || dispatch!(n, p, estimator(&views)))?;
    Ok(design(py, s))
}

/// Adds the functions, `RiccatiSolution` and `RiccatiError` to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let err = py.get_type::<exc::RiccatiError>();
    // Class-level defaults, so instances raised from Python code have every attribute too.
    err.setattr("reason", "")?;
    err.setattr("matrix", py.None())?;
    m.add("RiccatiError", err)?;
    m.add_class::<RiccatiSolution>()?;
    m.add_function(wrap_pyfunction!(lqr, m)?)?;
    m.add_function(wrap_pyfunction!(dlqr, m)?)?;
    m.add_function(wrap_pyfunction!(lqe, m)?)?;
    m.add_function(wrap_pyfunction!(care, m)?)?;
    m.add_function(wrap_pyfunction!(dare, m)?)?;
    Ok(())
}
