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

pub mod backstepping;
pub mod corner_skyhook;
pub mod lq_car;
pub mod lq_outer;
pub mod lqr;
#[cfg(feature = "std")]
pub mod mpc;
pub mod open_loop;
pub mod passive;
pub mod skyhook;
// Seed 000 (Hashemipour et al. 2014): reference model, PID, Lyapunov and two-surface sliding.
pub mod hydraulic_inverse;
pub mod lyapunov;
pub mod pid_reference;
pub mod reference_model;
pub mod sliding_two_surface;
// Seed 001 (Alleyne & Hedrick): sliding force tracking of a sky-hook force, with adaptation.
pub mod adaptive_force_tracking;
pub mod adaptive_regional;
pub mod force_tracking;
pub mod skyhook_force_tracking;
// Seed 002 (Zhang et al. 2007): fast-valve force loop under sliding-mode, fuzzy and LQG outer loops.
pub mod force_linearising;
pub mod fuzzy;
pub mod lqg;
pub mod sliding;
pub mod two_loop;

pub use adaptive_force_tracking::AdaptiveForceTracking;
pub use adaptive_regional::AdaptiveRegional;
pub use backstepping::{Backstepping, BacksteppingGains};
pub use corner_skyhook::CornerSkyhook;
pub use lq_car::{LqCar, LqWeights};
pub use lqr::Lqr;
pub use lyapunov::{Lyapunov, LyapunovGains};
#[cfg(feature = "std")]
pub use mpc::{Mpc, MpcConfig, Preview};
pub use open_loop::{OpenLoop, Waveform};
pub use passive::Passive;
pub use pid_reference::{PidGains, PidReference};
pub use reference_model::{ReferenceDesign, SkyhookReference};
pub use skyhook::Skyhook;
pub use skyhook_force_tracking::SkyhookForceTracking;
pub use sliding_two_surface::{SlidingGains, SlidingTwoSurface};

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
