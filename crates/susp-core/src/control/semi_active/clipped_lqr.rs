//! Clipped LQR (the clipped-optimal semi-active law of Tseng & Hedrick, "Semi-active control
//! laws — optimal and sub-optimal", Vehicle System Dynamics 23(1), 1994, 545–569): the force of
//! the active LQR design, requested of the semi-active damper and clipped to what it can give at
//! the current strut velocity.
//!
//! The LQR of `kind = "lqr"` (`control/lq/linearised.rs`) is designed on
//! the nominal model with its passive damper b_s and an ideal actuator force f beside it,
//! f = −K x̃ with x̃ = x − R h the state from rest on the road heights h. The strut force that
//! the designed system has is then b_s r' − f (extension positive: the damper's b_s r' and the
//! actuator's −f), so the law requests
//!
//! ```text
//! D* = b_s r' + K x̃           (per corner; through the device's inverse model:
//!                               clip(D* / r', c_min, c_max) for a CDC damper)
//! ```
//!
//! The gain is stored at the largest size (the full car's 14 states and 4 corners), so the law is
//! one type for every model.

use super::{DamperRequest, SemiActiveLaw, SemiContext};
use crate::plant::MAX_CORNERS;

/// Most model states the law reads (the full car's).
pub const MAX_STATES: usize = 14;

/// The clipped LQR of one model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClippedLqr {
    /// Model states n and corners c in use.
    pub n: usize,
    /// Corners in use.
    pub c: usize,
    /// LQR gain K (f = −K x̃), rows per corner, N per state unit.
    pub k: [[f64; MAX_STATES]; MAX_CORNERS],
    /// Rest state per road height R (x̃ = x − R h): row per state, column per corner.
    pub rest: [[f64; MAX_CORNERS]; MAX_STATES],
    /// The design's passive damping b_s per corner, N s/m.
    pub bs: [f64; MAX_CORNERS],
}

impl ClippedLqr {
    /// The actuator forces f = −K x̃ of the design at model state `x` on road heights `h`, N.
    pub fn forces(&self, x: &[f64], h: &[f64]) -> [f64; MAX_CORNERS] {
        let mut f = [0.0; MAX_CORNERS];
        for (j, &xj) in x.iter().enumerate().take(self.n) {
            let xt = xj - (0..self.c).map(|i| self.rest[j][i] * h[i]).sum::<f64>();
            for (i, fi) in f.iter_mut().enumerate().take(self.c) {
                *fi -= self.k[i][j] * xt;
            }
        }
        f
    }
}

impl SemiActiveLaw for ClippedLqr {
    fn update(&mut self, cx: &SemiContext<'_>, out: &mut [DamperRequest]) {
        let mut h = [0.0; MAX_CORNERS];
        for (hi, s) in h.iter_mut().zip(cx.corners) {
            *hi = s.road_height;
        }
        let f = self.forces(cx.model_state, &h);
        for (i, (o, s)) in out.iter_mut().zip(cx.corners).enumerate() {
            *o = DamperRequest::Force(self.bs[i] * s.strut.velocity - f[i]);
        }
    }
}
