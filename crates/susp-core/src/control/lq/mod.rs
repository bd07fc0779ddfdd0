//! The sampled linear-quadratic problem of the car: its model ([`car`]), the clamped LQR
//! ([`lqr`]), the constrained MPC with road preview ([`mpc`], std: Clarabel) and both as outer
//! loops over the actuators' force loops ([`outer`]).

pub mod car;
pub mod lqr;
#[cfg(feature = "std")]
pub mod mpc;
pub mod outer;
