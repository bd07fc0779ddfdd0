//! Controllers: sampled laws that read the plant's state and outputs and return its input.
//!
//! A controller keeps its own state and its own nominal model parameters, separate from the
//! simulated plant's, so a perturbed plant can be run against a nominal controller. The engine
//! calls [`Controller::update`] at the controller's rate and holds the command in between
//! (zero-order hold).

use nalgebra::SVector;

use crate::SimError;
use crate::metrics::MetricSet;
use crate::plant::{Outputs, Plant};
use crate::signal::SignalInfo;

// Laws are grouped by the interface they sit on: any plant (top level), the multi-corner
// models (`corner/`), the hydraulic actuator's internals (`hydraulic/`), the fast-valve force
// loop (`two_loop/`) and the sampled linear-quadratic problem (`lq/`, with the MPC).
pub mod corner;
pub mod hydraulic;
pub mod lq;
pub mod open_loop;
pub mod passive;
pub mod semi_active;
pub mod skyhook;
pub mod state_feedback;
pub mod two_loop;

pub use corner::backstepping::{Backstepping, BacksteppingGains};
pub use hydraulic::adaptive_force_tracking::AdaptiveForceTracking;
pub use hydraulic::adaptive_regional::AdaptiveRegional;
pub use hydraulic::lyapunov::{Lyapunov, LyapunovGains};
pub use hydraulic::pid_reference::{PidGains, PidReference};
pub use hydraulic::reference_model::{ReferenceDesign, SkyhookReference};
pub use hydraulic::skyhook_force_tracking::SkyhookForceTracking;
pub use hydraulic::sliding_two_surface::{SlidingGains, SlidingTwoSurface};
pub use lq::car::{LqCar, LqWeights};
pub use lq::lqr::Lqr;
pub use lq::model::LqModel;
#[cfg(feature = "std")]
pub use lq::mpc::{Mpc, MpcConfig};
#[cfg(feature = "std")]
pub use lq::preview::Preview;
pub use open_loop::{OpenLoop, Waveform};
pub use passive::Passive;
pub use skyhook::Skyhook;
pub use state_feedback::StateFeedback;

/// What a controller sees at one sample.
#[derive(Debug)]
pub struct Context<'a, const N: usize, P: Plant<N>> {
    /// Simulation time, s.
    pub t: f64,
    /// Time since the previous update, s (the sample period; 0 at the first update).
    pub dt: f64,
    /// Full plant state (the papers assume full-state measurement).
    pub x: &'a SVector<f64, N>,
    /// Plant outputs measured with the command held since the previous sample.
    pub y: &'a Outputs,
    /// Road under the wheels (for reference models driven by the same road).
    pub road: &'a P::Road,
}

/// A control law for plant `P`.
///
/// Only [`Controller::update`] is required: it sees the state, the outputs and the road at each
/// sample and returns the command the engine then holds. A law for the linear quarter car (its
/// input is the actuator force, N), here a damper between body and wheel, c (z_s' − z_u'):
///
/// ```
/// use susp_core::SimError;
/// use susp_core::control::{Context, Controller};
/// use susp_core::engine::{Hooks, SimConfig, simulate};
/// use susp_core::plant::{QuarterCar, params};
/// use susp_core::road::{Road, Sine};
///
/// struct Damper(f64); // N s/m
///
/// impl Controller<4, QuarterCar> for Damper {
///     fn update(&mut self, cx: &Context<'_, 4, QuarterCar>) -> Result<f64, SimError> {
///         Ok(-self.0 * cx.y.corners[0].susp_velocity) // N, up on the body
///     }
/// }
///
/// let car = QuarterCar { p: params::ALLEYNE_HEDRICK.car };
/// let mut road = Sine { amplitude: 0.01, frequency: 1.5, start: 0.0 };
/// let cfg = SimConfig::new(4.0, 1e-3)?;
/// let run = |c: f64| {
///     let mut road = road;
///     simulate(&cfg, &car, &mut Damper(c), |t| road.sample(t), &mut [], &mut Hooks::default())
///         .map(|m| m.get("actuator_force_peak").map_or(f64::NAN, |v| v.as_f64()))
/// };
/// assert_eq!(run(0.0)?, 0.0);
/// assert!(run(500.0)? > 0.0);
/// # let _ = road.sample(0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Controller<const N: usize, P: Plant<N>> {
    /// The command to hold until the next sample.
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<P::Input, SimError>;

    /// For a pure function of time (open-loop waveforms): the command at `t`, which the engine
    /// then evaluates inside the integrator instead of holding it.
    fn command_at(&self, _t: f64) -> Option<P::Input> {
        None
    }

    /// Internal signals logged in `/control` (after the command).
    fn signals(&self) -> &'static [SignalInfo] {
        &[]
    }

    /// Current values of [`Controller::signals`], written into `out` (same length).
    fn signal_values(&self, _out: &mut [f64]) {}

    /// Body acceleration of the controller's reference model, m/s², where it has one.
    fn reference_accel(&self) -> Option<f64> {
        None
    }

    /// Force the controller wants the actuator to produce, N, where it has one.
    fn desired_force(&self) -> Option<f64> {
        None
    }

    /// Hands warnings raised since the last call to `emit` (the engine writes them to `/log`);
    /// called after every update.
    fn drain_warnings(&mut self, _emit: &mut dyn FnMut(&str)) {}

    /// Adds the controller's own metrics (e.g. QP solve times) at the end of a run.
    fn extra_metrics(&self, _out: &mut MetricSet) {}
}
