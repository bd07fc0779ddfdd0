//! # susp-core
//!
//! Plant models, controllers, road models, integrators and comfort metrics for vehicle active
//! suspensions, plus (with the `std` feature) the scenario parser, the run loop and the MCAP
//! logger that the `susp` CLI and the Python bindings share.
//!
//! Without the `std` feature the crate is `#![no_std]` and allocation-free: every model, law,
//! road, integrator and metric accumulator works on fixed-size `nalgebra` vectors, so a
//! controller can be compiled for a microcontroller (`thumbv7em-none-eabihf`).
//!
//! Units are SI everywhere: m, s, kg, N, Pa, rad. Heights are measured up from static
//! equilibrium. See `docs/architecture.md` for the path of one run.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod control;
pub mod error;
pub mod integrate;
pub mod linalg;
pub mod metrics;
pub mod num;
pub mod plant;
pub mod road;
pub mod signal;

#[cfg(feature = "std")]
pub mod engine;
#[cfg(feature = "std")]
pub mod linear;
#[cfg(feature = "std")]
pub mod scenario;

pub use error::SimError;

/// Standard gravity, m/s² (used for static tyre loads).
pub const GRAVITY: f64 = 9.80665;

/// The susp version written into every log.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
