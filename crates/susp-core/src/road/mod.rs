//! Road profiles seen by one wheel: height z_r(t) in m and velocity z_r'(t) in m/s.
//!
//! Velocities are analytic wherever the profile is (sine, bump, harmonic ISO 8608), so the tyre
//! damper sees no differentiation noise.

pub use crate::plant::RoadSample;

pub mod bump;
pub mod iso8608;
pub mod parallel_track;
pub mod sine;

pub use bump::Bump;
pub use iso8608::{FilteredNoiseRoad, HarmonicRoad, Iso8608, RoadClass};
pub use sine::Sine;

/// A road under one wheel, as a function of time.
///
/// `sample` takes `&mut self` so that a generated profile can advance a cursor; calls may come
/// in any order (an adaptive integrator steps back after a rejected step), and the same time
/// always gives the same sample.
pub trait Road {
    /// Height and velocity at time `t` (s).
    fn sample(&mut self, t: f64) -> RoadSample;
}

/// A flat road.
#[derive(Debug, Clone, Copy, Default)]
pub struct Flat;

impl Road for Flat {
    fn sample(&mut self, _t: f64) -> RoadSample {
        RoadSample::default()
    }
}
