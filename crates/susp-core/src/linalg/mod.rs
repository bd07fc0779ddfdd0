//! Algebraic Riccati equations and LQR/LQE design on fixed-size matrices (no_std, no allocation).
//!
//! Continuous-time (CARE), with G = B R⁻¹ Bᵀ:
//!
//! ```text
//! Aᵀ S + S A − S B R⁻¹ Bᵀ S + Q = 0,        K = R⁻¹ Bᵀ S,                 A − B K Hurwitz
//! ```
//!
//! Discrete-time (DARE):
//!
//! ```text
//! S = Aᵀ S A − Aᵀ S B (R + Bᵀ S B)⁻¹ Bᵀ S A + Q,   K = (R + Bᵀ S B)⁻¹ Bᵀ S A,   ρ(A − B K) < 1
//! ```
//!
//! Both are solved for the unique symmetric *stabilising* solution, which exists when R ≻ 0,
//! Q ⪰ 0, (A, B) is stabilisable and no eigenvalue of A on the stability boundary (imaginary
//! axis, unit circle) is unobservable from Q — equivalently, the Hamiltonian matrix (symplectic
//! pencil) has no eigenvalue on that boundary. These conditions are checked before solving and
//! each failure has its own [`RiccatiError`] variant; the closed loop is checked again after
//! solving, so a non-stabilising matrix is never returned.
//!
//! # Algorithms
//!
//! nalgebra's real Schur form cannot be reordered, so the invariant-subspace methods (Laub 1979)
//! are out of reach; the solvers use methods that need no reordering, all on N×N (or 2N×2N
//! block) matrices with capped iteration counts:
//!
//! * **CARE** — Newton iteration for the sign of the Hamiltonian
//!   H = [[A, −G], [−Q, −Aᵀ]], Z ← (Z/c + c Z⁻¹)/2 with determinant scaling c = |det Z|^(1/2N)
//!   (Roberts 1971, Denman & Beavers 1976, Byers 1987), then S from the overdetermined system
//!   [W₁₂; W₂₂ + I] S = −[W₁₁ + I; W₂₁] for W = sign(H) (Householder least squares). Q and G are
//!   balanced first by S = σ S̃, σ = √(‖Q‖_F / ‖G‖_F).
//! * **DARE** — structure-preserving doubling (SDA, Chu, Fan, Lin & Wang 2004; convergence:
//!   Lin & Xu 2006), A₀ = A, G₀ = G, H₀ = Q,
//!   A′ = A (I + G H)⁻¹ A, G′ = G + A (I + G H)⁻¹ G Aᵀ, H′ = H + Aᵀ H (I + G H)⁻¹ A, H → S.
//! * **Polish** — at most three Newton steps (Kleinman 1968 for CARE, Hewer 1971 for DARE) in
//!   correction form: the closed loop A_c at the current S gives ΔS from the Lyapunov equation
//!   A_cᵀ ΔS + ΔS A_c + Res(S) = 0 (sign-function iteration of Roberts 1971 on
//!   [[A_c, 0], [Res, −A_cᵀ]], N×N blocks only) or the Stein equation
//!   A_cᵀ ΔS A_c − ΔS + Res(S) = 0 (squared Smith iteration, Smith 1968). A step is kept only if
//!   it lowers the residual.
//! * **Eigenvalues** — [`eigenvalues`]: balancing plus Francis double-shift QR (EISPACK),
//!   capped at 30 iterations per eigenvalue.
//!
//! # References
//!
//! * P. Benner, A. J. Laub, V. Mehrmann, *A collection of benchmark examples for the numerical
//!   solution of algebraic Riccati equations I: continuous-time case* (CAREX) and *II:
//!   discrete-time case* (DAREX), TU Chemnitz-Zwickau, SPC 95_22 and 95_23, 1995.
//! * J. D. Roberts, *Linear model reduction and solution of the algebraic Riccati equation by use
//!   of the sign function*, Cambridge CUED/B-Control/TR-13, 1971; Int. J. Control 32, 1980.
//! * E. D. Denman, A. N. Beavers, *The matrix sign function and computations in systems*, Appl.
//!   Math. Comput. 2, 1976. R. Byers, *Solving the algebraic Riccati equation with the matrix
//!   sign function*, Linear Algebra Appl. 85, 1987.
//! * D. L. Kleinman, *On an iterative technique for Riccati equation computations*, IEEE TAC 13,
//!   1968. G. A. Hewer, *An iterative technique for the computation of the steady state gains for
//!   the discrete optimal regulator*, IEEE TAC 16, 1971.
//! * E. K.-W. Chu, H.-Y. Fan, W.-W. Lin, C.-S. Wang, *Structure-preserving algorithms for
//!   periodic discrete-time algebraic Riccati equations*, Int. J. Control 77, 2004. W.-W. Lin,
//!   S.-F. Xu, *Convergence analysis of structure-preserving doubling algorithms for
//!   Riccati-type matrix equations*, SIAM J. Matrix Anal. Appl. 28, 2006.
//! * M. L. J. Hautus, *Controllability and observability conditions of linear autonomous
//!   systems*, 1969 (the PBH rank tests used for the preconditions).

use nalgebra::{Complex, SMatrix};

mod dense;
mod expm;
mod lqr;
mod riccati;

pub use dense::eigenvalues;
pub use expm::expm;
pub use lqr::{Lqe, Lqr, dlqr, lqe, lqr};
pub use riccati::{care, dare};

/// Why a Riccati equation (or an LQR/LQE design) has no computed stabilising solution.
///
/// `matrix` fields name the argument as the caller passed it (`"q"`, `"r"`, or `"qn"`, `"rn"`
/// for [`lqe`]). For [`lqe`] the controllability conditions apply to the dual pair (Aᵀ, Cᵀ):
/// [`RiccatiError::NotStabilisable`] then means (C, A) is not detectable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    /// An input matrix has a NaN or infinite entry.
    #[error("matrix `{matrix}` has a NaN or infinite entry")]
    NonFinite {
        /// Argument name.
        matrix: &'static str,
    },
    /// A weight matrix is not symmetric: ‖X − Xᵀ‖_F > 100 ε ‖X‖_F.
    #[error("matrix `{matrix}` is not symmetric (‖X − Xᵀ‖_F / ‖X‖_F = {asymmetry:.3e})")]
    NotSymmetric {
        /// Argument name.
        matrix: &'static str,
        /// ‖X − Xᵀ‖_F / ‖X‖_F.
        asymmetry: f64,
    },
    /// The control (or measurement-noise) weight is not positive definite: its smallest
    /// eigenvalue is not above 10 m ε times its largest magnitude eigenvalue (m = its size).
    #[error(
        "matrix `{matrix}` is not positive definite (smallest eigenvalue {min_eigenvalue:.6e})"
    )]
    RNotPositiveDefinite {
        /// Argument name.
        matrix: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The state (or process-noise) weight has an eigenvalue below −`tolerance`, where the
    /// tolerance is 1e-10 times its largest magnitude eigenvalue (rounding in Q = CᵀC passes).
    #[error(
        "matrix `{matrix}` is not positive semidefinite (smallest eigenvalue {min_eigenvalue:.6e} < −{tolerance:.3e})"
    )]
    QNotPositiveSemidefinite {
        /// Argument name.
        matrix: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
        /// Allowed negative excursion.
        tolerance: f64,
    },
    /// (A, B) is not stabilisable: a mode of A that is not asymptotically stable fails the PBH
    /// test rank [A − λI, B] = N.
    #[error("(A, B) is not stabilisable: the mode λ = {eigenvalue} of A is not controllable")]
    NotStabilisable {
        /// The uncontrollable eigenvalue of A.
        eigenvalue: Complex<f64>,
    },
    /// The Hamiltonian matrix has eigenvalues on the imaginary axis: a mode of A on the axis is
    /// unobservable from Q (rank [A − λI; Q] < N), so no stabilising CARE solution exists.
    #[error(
        "the Hamiltonian matrix has eigenvalues on the imaginary axis: the mode λ = {eigenvalue} of A is unobservable from Q"
    )]
    ImaginaryAxisEigenvalues {
        /// The unobservable eigenvalue of A on the imaginary axis.
        eigenvalue: Complex<f64>,
    },
    /// The symplectic pencil has eigenvalues on the unit circle: a mode of A on the circle is
    /// unobservable from Q, so no stabilising DARE solution exists.
    #[error(
        "the symplectic pencil has eigenvalues on the unit circle: the mode λ = {eigenvalue} of A is unobservable from Q"
    )]
    UnitCircleEigenvalues {
        /// The unobservable eigenvalue of A on the unit circle.
        eigenvalue: Complex<f64>,
    },
    /// An iteration reached its cap (or met a singular iterate) before converging.
    #[error("{stage} did not converge in {iterations} iterations")]
    NoConvergence {
        /// Which iteration failed.
        stage: &'static str,
        /// Iterations performed.
        iterations: usize,
    },
    /// The computed matrix does not stabilise the closed loop (numerical failure on a problem
    /// that is too ill-conditioned); it is not returned.
    #[error(
        "the computed solution does not stabilise the closed loop (spectral abscissa {abscissa:.6e}, spectral radius {radius:.6e})"
    )]
    NotStabilising {
        /// max Re λ(A − BK).
        abscissa: f64,
        /// max |λ(A − BK)|.
        radius: f64,
    },
}

/// Accuracy and stability diagnostics of a Riccati solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    /// Relative residual ‖Res(S)‖_F / (sum of the Frobenius norms of the terms of Res), with
    /// Res = AᵀS + SA − SGS + Q and terms ‖Q‖, 2‖AᵀS‖, ‖SGS‖ for the CARE;
    /// Res = AᵀSA − AᵀSB(R + BᵀSB)⁻¹BᵀSA + Q − S and terms ‖Q‖, ‖AᵀSA‖, ‖AᵀSB(…)⁻¹BᵀSA‖, ‖S‖ for
    /// the DARE (0 when every term is 0). Scale-free: a value near ε means S is exact to
    /// rounding of the equation's data.
    pub residual: f64,
    /// ‖Ŝ − Ŝᵀ‖_F / ‖Ŝ‖_F of the raw solution Ŝ of the main method (sign-function subspace
    /// extraction for the CARE, last doubling step for the DARE) before it was symmetrised; the
    /// exact solution is symmetric, so this measures the method's numerical error. (Newton
    /// corrections are symmetric by construction and do not change it.)
    pub symmetry_error: f64,
    /// Spectral abscissa max Re λ(A − BK), 1/s for the CARE (< 0 is asserted there).
    pub spectral_abscissa: f64,
    /// Spectral radius max |λ(A − BK)| (< 1 is asserted for the DARE).
    pub spectral_radius: f64,
    /// Sign-function (CARE) or doubling (DARE) iterations.
    pub iterations: usize,
    /// Newton polishing steps kept (0–3).
    pub newton_steps: usize,
}

/// The stabilising solution of a CARE or DARE with its closed loop and diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiccatiSolution<const N: usize> {
    /// The symmetric stabilising solution S (exactly symmetric).
    pub s: SMatrix<f64, N, N>,
    /// Eigenvalues of the closed loop A − BK, sorted by real part then imaginary part.
    pub closed_loop_eigenvalues: [Complex<f64>; N],
    /// Accuracy and stability diagnostics.
    pub diagnostics: Diagnostics,
}
