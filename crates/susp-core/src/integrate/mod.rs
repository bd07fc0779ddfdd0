//! ODE integrators on fixed-size state vectors: classical RK4 (fixed step) and Dormand–Prince
//! 5(4) (adaptive, with dense output). Both are allocation-free.

pub mod dopri5;
pub mod rk4;

pub use dopri5::Dopri5;
pub use rk4::{rk4_combine, rk4_stage, rk4_step};

/// Integration method of a scenario's `[sim] method`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classical fourth-order Runge–Kutta at the fixed step `dt`.
    Rk4,
    /// Dormand–Prince 5(4) with relative and absolute tolerances (state units).
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance, in each state's unit.
        atol: f64,
    },
}
