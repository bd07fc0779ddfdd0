//! The sampled linear-quadratic problem of the car: its model ([`car`]), the clamped LQR
//! ([`lqr`]), the constrained MPC with road preview ([`mpc`], std: Clarabel) and both as outer
//! loops over the actuators' force loops ([`outer`]); H∞ output feedback ([`hinf`], std).

pub mod car;
#[cfg(feature = "std")]
pub mod hinf;
pub mod lqr;
#[cfg(feature = "std")]
pub mod mpc;
pub mod outer;
