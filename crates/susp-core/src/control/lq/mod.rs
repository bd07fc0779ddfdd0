//! The sampled linear-quadratic stack, one for every model: the model type ([`model`]), which
//! every corner model gets from the shared linearisation ([`linearised`], std; the quarter
//! car's analytic form [`car`] is its test oracle); the clamped LQR ([`lqr`]), the constrained MPC with
//! road preview ([`mpc`], std: Clarabel, sparse or condensed, or the Riccati interior-point
//! solver of [`crate::linalg::lq_ipm`]) and its look-ahead sensor ([`preview`], std), and the
//! quarter car's laws as outer loops over the actuators' force loops ([`outer`]); H∞ output
//! feedback ([`hinf`], std) and the H∞ law of any plant, output or state feedback
//! ([`hinf_sampled`], std).

pub mod car;
#[cfg(feature = "std")]
pub mod hinf;
#[cfg(feature = "std")]
pub mod hinf_sampled;
#[cfg(feature = "std")]
pub mod linearised;
pub mod lqr;
pub mod model;
#[cfg(feature = "std")]
pub mod mpc;
pub mod outer;
#[cfg(feature = "std")]
pub mod preview;
