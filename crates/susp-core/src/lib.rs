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
//!
//! A scenario file's text in, metrics out (`std`: [`scenario::Scenario::parse`], then
//! [`engine::run`], the path of the `susp` CLI and the Python bindings):
//!
//! ```
//! use susp_core::engine::{self, Hooks};
//! use susp_core::scenario::Scenario;
//!
//! let scn = Scenario::parse(
//!     r#"
//!     name = "doc-skyhook"
//!     [sim]
//!     duration = 4.0      # s
//!     [vehicle]
//!     model = "quarter-car"
//!     [road]
//!     kind = "sine"
//!     amplitude = 0.01    # m
//!     frequency = 1.5     # Hz
//!     [controller]
//!     kind = "skyhook"
//!     c_sky = 3000.0      # N s/m
//!     "#,
//!     None,
//! )?;
//! let metrics = engine::run(&scn, &mut [], &mut Hooks::default())?;
//! let rms = metrics.get("sprung_accel_rms").map(|m| m.as_f64()); // m/s²
//! assert!(rms.is_some_and(|a| a > 0.0 && a < 1.0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Without `std` (a microcontroller, `examples/firmware`), a plant, a law and the RK4 step
//! close the loop by hand; this one is the sky-hook law on the linear quarter car with the
//! body pushed 1 cm up and left to settle on a flat road:
//!
//! ```
//! use susp_core::control::{Context, Controller, Skyhook};
//! use susp_core::integrate::rk4_step;
//! use susp_core::plant::{Plant, QuarterCar, params};
//! use susp_core::road::RoadSample;
//!
//! let car = QuarterCar { p: params::ALLEYNE_HEDRICK.car };
//! let mut law = Skyhook::new(3000.0, car); // N s/m, on its model of the car
//! let road = RoadSample::default(); // flat
//! let mut x = car.equilibrium(&road);
//! x[0] = 0.01; // z_s, m
//! let dt = 1e-3; // s
//! for k in 0..3000 {
//!     let t = k as f64 * dt;
//!     let y = car.outputs(&x, &0.0, &road);
//!     let u = law.update(&Context { t, dt, x: &x, y: &y, road: &road })?; // N
//!     let k1 = car.derivative(&x, &u, &road);
//!     x = rk4_step(&mut |_, xs| car.derivative(xs, &u, &road), t, &x, dt, &k1);
//! }
//! assert!(x[0].abs() < 1e-4); // settled within 0.1 mm after 3 s
//! # Ok::<(), susp_core::SimError>(())
//! ```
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
