//! The sampled linear-quadratic problem of the car: its model ([`car`]), the clamped LQR
//! ([`lqr`]), the constrained MPC with road preview ([`mpc`], std: Clarabel or the Riccati
//! interior-point solver of [`crate::linalg::lq_ipm`]) and both as outer
//! loops over the actuators' force loops ([`outer`]); H∞ output feedback ([`hinf`], std) and
//! the H∞ law of any plant, output or state feedback ([`hinf_sampled`], std).

pub mod car;
#[cfg(feature = "std")]
pub mod hinf;
#[cfg(feature = "std")]
pub mod hinf_sampled;
pub mod lqr;
#[cfg(feature = "std")]
pub mod mpc;
pub mod outer;
