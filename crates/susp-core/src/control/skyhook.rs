//! Ideal sky-hook damper (Karnopp): F = −c_sky z_s', a damper from the body to the inertial
//! frame realised by the actuator between body and wheel (Alleyne & Hedrick, C = 3000 N s/m).

use super::{Context, Controller};
use crate::SimError;
use crate::plant::QuarterCar;
use crate::signal::SignalInfo;

/// Sky-hook force law on the linear quarter car.
#[derive(Debug, Clone, Copy)]
pub struct Skyhook {
    /// Sky-hook damping c_sky, N s/m.
    pub c_sky: f64,
    force: f64,
}

impl Skyhook {
    /// A sky-hook damper of `c_sky` N s/m.
    pub fn new(c_sky: f64) -> Self {
        Self { c_sky, force: 0.0 }
    }
}

const SIGNALS: [SignalInfo; 1] = [SignalInfo::new("f_des", "N", "sky-hook force −c_sky z_s'")];

impl Controller<4, QuarterCar> for Skyhook {
    fn update(&mut self, cx: &Context<'_, 4, QuarterCar>) -> Result<f64, SimError> {
        self.force = -self.c_sky * cx.y.sprung_velocity;
        Ok(self.force)
    }
    fn signals(&self) -> &'static [SignalInfo] {
        &SIGNALS
    }
    fn signal_values(&self, out: &mut [f64]) {
        out[0] = self.force;
    }
}
