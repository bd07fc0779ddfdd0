//! Dense linear algebra on fixed-size matrices (no_std, no allocation), one algorithm a file:
//! `solve` (Gauss–Jordan), least squares (Householder QR), symmetric (Jacobi) and
//! general (Francis QR, [`eigenvalues`]) eigenvalues, [`expm`], the Riccati equations
//! ([`care`], [`dare`], in `riccati/`) and the LQR/LQE designs built on them ([`lqr`], [`dlqr`],
//! [`lqe`]); the MPC's constrained LQ solver, an interior-point method with a Riccati Newton
//! step ([`lq_ipm`]); with `std`, H∞ synthesis by γ-iteration on two Riccati equations (`hinf`).

mod eig;
mod expm;
mod gram;
mod grid;
#[cfg(feature = "std")]
pub mod hinf;
pub mod lq_ipm;
mod lqr;
mod lstsq;
mod riccati;
mod solve;
mod sym_eig;

pub use eig::eigenvalues;
pub use expm::expm;
#[cfg(feature = "std")]
pub use hinf::{HinfDesign, HinfError, hinfsyn, hinfsyn_state};
pub use lqr::{Lqe, Lqr, dlqr, lqe, lqr};
pub use riccati::{Diagnostics, RiccatiError, RiccatiSolution, care, dare};
