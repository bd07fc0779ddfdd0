//! Ideal sky-hook damper (Karnopp) at every corner of any corner model: each actuator applies
//!
//! ```text
//! f_i = −c_sky z_si'
//! ```
//!
//! a damper from its body corner to the inertial frame realised by the actuator between body
//! and wheel (Alleyne & Hedrick, C = 3000 N s/m). On the quarter car (one corner) z_s1' is the
//! sprung-mass velocity z_s'; on the half and full car the body corner velocities follow from
//! the state and the corner geometry ([`CornerModel::motion`]), the full-vehicle baseline.
//!
//! `/control` logs the commanded forces: `f_des` on the quarter car, `f_des_1` … `f_des_C` on
//! the multi-corner models (corner order of the model's inputs).

use super::{Context, Controller};
use crate::SimError;
use crate::plant::{CornerInput, CornerModel, MAX_CORNERS};
use crate::signal::SignalInfo;

/// Sky-hook damping at each corner of a corner model `P` (C corners).
#[derive(Debug, Clone, Copy)]
pub struct Skyhook<P, const C: usize> {
    /// Sky-hook damping c_sky per corner, N s/m.
    pub c_sky: f64,
    /// The controller's model of the vehicle, for the corner geometry.
    plant: P,
    force: [f64; C],
}

impl<P, const C: usize> Skyhook<P, C> {
    /// A sky-hook damper of `c_sky` N s/m at every corner of `plant` (its nominal model).
    pub fn new(c_sky: f64, plant: P) -> Self {
        Self {
            c_sky,
            plant,
            force: [0.0; C],
        }
    }
}

/// The one corner's force (the quarter car's historic name).
const SIGNAL: [SignalInfo; 1] = [SignalInfo::new("f_des", "N", "sky-hook force −c_sky z_s'")];

/// The forces of corners 1..4 (a model with C corners logs the first C).
const SIGNALS: [SignalInfo; MAX_CORNERS] = [
    SignalInfo::new("f_des_1", "N", "sky-hook force of corner 1, −c_sky z_s1'"),
    SignalInfo::new("f_des_2", "N", "sky-hook force of corner 2, −c_sky z_s2'"),
    SignalInfo::new("f_des_3", "N", "sky-hook force of corner 3, −c_sky z_s3'"),
    SignalInfo::new("f_des_4", "N", "sky-hook force of corner 4, −c_sky z_s4'"),
];

impl<const N: usize, const C: usize, P: CornerModel<N, C>> Controller<N, P> for Skyhook<P, C> {
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<P::Input, SimError> {
        let m = self.plant.motion(cx.x);
        self.force = m.vs.map(|v| -self.c_sky * v);
        Ok(P::Input::from_corners(self.force))
    }
    fn signals(&self) -> &'static [SignalInfo] {
        if C == 1 { &SIGNAL } else { &SIGNALS[..C] }
    }
    fn signal_values(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.force);
    }
}
