//! Linear-quadratic regulators and the steady-state Kalman–Bucy estimator, returning the
//! (gain, Riccati solution, closed-loop eigenvalues) triples of python-control's `lqr`, `dlqr`
//! and `lqe`.

use nalgebra::{Complex, SMatrix};

use super::riccati::{
    NAMES, Names, care_named, check_finite, check_psd, check_symmetric, dare_named,
};
use super::{Diagnostics, RiccatiError};

/// A state-feedback design u = −K x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lqr<const N: usize, const M: usize> {
    /// Gain K (M×N).
    pub k: SMatrix<f64, M, N>,
    /// Stabilising Riccati solution S (N×N, symmetric).
    pub s: SMatrix<f64, N, N>,
    /// Eigenvalues of A − BK, sorted by real part then imaginary part.
    pub e: [Complex<f64>; N],
    /// Accuracy and stability diagnostics of S.
    pub diagnostics: Diagnostics,
}

/// A steady-state estimator x̂' = A x̂ + B u + L (y − C x̂).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lqe<const N: usize, const P: usize> {
    /// Kalman gain L (N×P).
    pub l: SMatrix<f64, N, P>,
    /// Steady-state error covariance P (N×N, symmetric).
    pub p: SMatrix<f64, N, N>,
    /// Eigenvalues of A − LC, sorted by real part then imaginary part.
    pub e: [Complex<f64>; N],
    /// Accuracy and stability diagnostics of P (as a solution of the dual CARE).
    pub diagnostics: Diagnostics,
}

/// Continuous-time LQR: the u = −Kx minimising ∫ (xᵀQx + uᵀRu) dt for x' = Ax + Bu,
///
/// ```text
/// K = R⁻¹ Bᵀ S,   Aᵀ S + S A − S B R⁻¹ Bᵀ S + Q = 0,   E = eig(A − B K), Re E < 0,
/// ```
///
/// as python-control's `lqr(A, B, Q, R)` without the cross term. S comes from [`super::care`].
///
/// # Errors
///
/// See [`super::care`].
pub fn lqr<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
) -> Result<Lqr<N, M>, RiccatiError> {
    let (sol, k) = care_named(a, b, q, r, &NAMES)?;
    Ok(Lqr {
        k,
        s: sol.s,
        e: sol.closed_loop_eigenvalues,
        diagnostics: sol.diagnostics,
    })
}

/// Discrete-time LQR: the u(k) = −K x(k) minimising Σ (xᵀQx + uᵀRu) for
/// x(k+1) = A x(k) + B u(k),
///
/// ```text
/// K = (R + Bᵀ S B)⁻¹ Bᵀ S A,   S = Aᵀ S A − Aᵀ S B (R + Bᵀ S B)⁻¹ Bᵀ S A + Q,
/// E = eig(A − B K), |E| < 1,
/// ```
///
/// as python-control's `dlqr(A, B, Q, R)` without the cross term. S comes from [`super::dare`].
///
/// # Errors
///
/// See [`super::dare`].
pub fn dlqr<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
) -> Result<Lqr<N, M>, RiccatiError> {
    let (sol, k) = dare_named(a, b, q, r, &NAMES)?;
    Ok(Lqr {
        k,
        s: sol.s,
        e: sol.closed_loop_eigenvalues,
        diagnostics: sol.diagnostics,
    })
}

/// Continuous-time steady-state Kalman–Bucy gain for x' = Ax + Bu + Gw, y = Cx + v with white
/// noises of intensities E(w wᵀ) = QN δ (W×W) and E(v vᵀ) = RN δ (P×P), uncorrelated:
///
/// ```text
/// L = P Cᵀ RN⁻¹,   A P + P Aᵀ − P Cᵀ RN⁻¹ C P + G QN Gᵀ = 0,   E = eig(A − L C), Re E < 0,
/// ```
///
/// as python-control's `lqe(A, G, C, QN, RN)`. P is the stabilising solution of the dual CARE
/// with (Aᵀ, Cᵀ, G QN Gᵀ, RN), so L = Kᵀ of the dual regulator (Kalman 1960 duality).
///
/// # Errors
///
/// See [`super::care`]; errors name `qn`, `rn`, `g` and `c`, and
/// [`RiccatiError::NotStabilisable`] means (C, A) is not detectable.
pub fn lqe<const N: usize, const W: usize, const P: usize>(
    a: &SMatrix<f64, N, N>,
    g: &SMatrix<f64, N, W>,
    c: &SMatrix<f64, P, N>,
    qn: &SMatrix<f64, W, W>,
    rn: &SMatrix<f64, P, P>,
) -> Result<Lqe<N, P>, RiccatiError> {
    check_finite(g, "g")?;
    check_finite(qn, "qn")?;
    let qn = check_symmetric(qn, "qn")?;
    check_psd(&qn, "qn")?;
    let gqg = g * qn * g.transpose();
    let q = (gqg + gqg.transpose()) * 0.5;
    let names = Names {
        a: "a",
        b: "c",
        q: "qn",
        r: "rn",
    };
    let (sol, k) = care_named(&a.transpose(), &c.transpose(), &q, rn, &names)?;
    Ok(Lqe {
        l: k.transpose(),
        p: sol.s,
        e: sol.closed_loop_eigenvalues,
        diagnostics: sol.diagnostics,
    })
}
