//! A single 1 − cos bump: z_r = h/2 (1 − cos(2π (t − t₀)/D)) for t₀ ≤ t ≤ t₀ + D.
//!
//! Given as a length L at a speed v, the duration is D = L / v.

use super::{Road, RoadSample};
use crate::num::{TAU, sincos};

/// A 1 − cos bump of height `height` (m) lasting `duration` (s) from `start` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bump {
    /// Peak height h, m.
    pub height: f64,
    /// Duration D, s.
    pub duration: f64,
    /// Start time t₀, s.
    pub start: f64,
}

impl Road for Bump {
    #[inline]
    fn sample(&mut self, t: f64) -> RoadSample {
        let tau = t - self.start;
        if !(0.0..=self.duration).contains(&tau) {
            return RoadSample::default();
        }
        let w = TAU / self.duration;
        let (s, c) = sincos(w * tau);
        RoadSample {
            height: 0.5 * self.height * (1.0 - c),
            velocity: 0.5 * self.height * w * s,
        }
    }
}
