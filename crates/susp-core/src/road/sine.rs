//! Sinusoidal road: z_r = a sin(2π f (t − t₀)) for t ≥ t₀, flat before.

use super::{Road, RoadSample};
use crate::num::{TAU, sincos};

/// A sine road (Alleyne & Hedrick's 1 Hz / 2.54 cm and 2 Hz / 1.27 cm tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sine {
    /// Amplitude a, m.
    pub amplitude: f64,
    /// Frequency f, Hz.
    pub frequency: f64,
    /// Start time t₀, s.
    pub start: f64,
}

impl Road for Sine {
    #[inline]
    fn sample(&mut self, t: f64) -> RoadSample {
        if t < self.start {
            return RoadSample::default();
        }
        let w = TAU * self.frequency;
        let (s, c) = sincos(w * (t - self.start));
        RoadSample {
            height: self.amplitude * s,
            velocity: self.amplitude * w * c,
        }
    }
}
