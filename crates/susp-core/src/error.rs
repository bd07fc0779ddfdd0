//! Errors a simulation step can raise (no_std).

/// What a value that is not finite is, in words: a report names the failure without writing a
/// non-finite number (`inf`, `NaN`) into a table or a log line that tools parse as numbers.
fn non_finite(value: f64) -> &'static str {
    if value.is_nan() {
        "not a number"
    } else if value > 0.0 {
        "+infinity"
    } else {
        "-infinity"
    }
}

/// Why a simulation stopped before its end time.
///
/// Every variant names the simulation time, and where it applies the state and its value, so a
/// diverging run is reported instead of writing NaNs into a log.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A state, road sample, command, logged signal or metric became NaN or infinite: the
    /// run stops instead of writing it into a log, a table or JSON (where it would show as
    /// `null`).
    #[error(
        "simulation stopped at t = {time:.6} s: `{state}` is not finite ({})",
        non_finite(*.value)
    )]
    NonFinite {
        /// Simulation time, s (the end time for a metric).
        time: f64,
        /// Name of the offending state or signal (`road.height`, `command`, a metric's name).
        state: &'static str,
        /// Its value.
        value: f64,
    },
    /// A physical invariant of the model was violated.
    #[error(
        "invariant violated at t = {time:.6} s: {state} = {value:.6e} {unit}, |{state}| reaches the bound {bound:.6e} {unit} ({what})"
    )]
    Invariant {
        /// Simulation time, s.
        time: f64,
        /// Name of the offending state.
        state: &'static str,
        /// Its value.
        value: f64,
        /// The bound it must stay strictly inside.
        bound: f64,
        /// Unit of value and bound.
        unit: &'static str,
        /// What the bound means physically.
        what: &'static str,
    },
    /// The adaptive integrator's step fell below the smallest allowed size.
    #[error(
        "step size underflow at t = {time:.6} s: h = {h:.3e} s (the problem is too stiff or discontinuous for rtol/atol)"
    )]
    StepUnderflow {
        /// Simulation time, s.
        time: f64,
        /// Rejected step size, s.
        h: f64,
    },
    /// The adaptive integrator exceeded its step budget.
    #[error("too many steps at t = {time:.6} s ({steps} steps)")]
    TooManySteps {
        /// Simulation time, s.
        time: f64,
        /// Steps taken.
        steps: u64,
    },
    /// A controller could not compute a command.
    #[error("controller failed at t = {time:.6} s: {what}")]
    Controller {
        /// Simulation time, s.
        time: f64,
        /// Reason.
        what: &'static str,
    },
    /// The run was interrupted by the caller (Ctrl-C).
    #[error("interrupted at t = {time:.6} s")]
    Interrupted {
        /// Simulation time reached, s.
        time: f64,
    },
}

impl SimError {
    /// Simulation time at which the error occurred, s.
    pub fn time(&self) -> f64 {
        match *self {
            SimError::NonFinite { time, .. }
            | SimError::Invariant { time, .. }
            | SimError::StepUnderflow { time, .. }
            | SimError::TooManySteps { time, .. }
            | SimError::Controller { time, .. }
            | SimError::Interrupted { time } => time,
        }
    }
    /// Name of the offending state, where one is known.
    pub fn state(&self) -> Option<&'static str> {
        match *self {
            SimError::NonFinite { state, .. } | SimError::Invariant { state, .. } => Some(state),
            _ => None,
        }
    }
}
