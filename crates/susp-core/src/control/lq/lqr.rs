//! Discrete LQR state feedback on the linear quarter car, clamped to the force limit: the
//! unconstrained optimum of the same sampled problem the `mpc` controller solves (see
//! [`LqCar`]), F = sat_{F_max}(−K ξ).

use nalgebra::SVector;

use crate::SimError;
use crate::control::lq::car::{LqCar, LqWeights};
use crate::control::lq::outer::{LqLaw, TRACKING_SIGNALS, concat};
use crate::control::two_loop::DEMAND_SIGNALS;
use crate::control::{Context, Controller};
use crate::linalg::RiccatiError;
use crate::plant::{QuarterCar, QuarterCarParams};
use crate::signal::SignalInfo;

/// Clamped discrete LQR.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lqr {
    car: LqCar,
    force_max: f64,
    force: f64,
}

impl Lqr {
    /// LQR of the nominal car `p` with `weights`, sampled at `rate` Hz, saturated at
    /// ±`force_max` N.
    ///
    /// # Errors
    ///
    /// The DARE's error when the weights make the problem ill posed.
    pub fn new(
        p: &QuarterCarParams,
        weights: &LqWeights,
        rate: f64,
        force_max: f64,
    ) -> Result<Self, RiccatiError> {
        Ok(Self::designed(
            LqCar::new(p, weights, 1.0 / rate)?,
            force_max,
        ))
    }

    /// LQR of an already designed problem `car` (the scenario parser solves the DARE while
    /// validating the weights and keeps it), saturated at ±`force_max` N.
    pub fn designed(car: LqCar, force_max: f64) -> Self {
        Self {
            car,
            force_max,
            force: 0.0,
        }
    }

    /// The discrete problem.
    pub fn model(&self) -> &LqCar {
        &self.car
    }
}

const SIGNALS: [SignalInfo; 1] = [SignalInfo::new("f_lqr", "N", "unclamped LQR force −K ξ")];

impl LqLaw for Lqr {
    const SIGNALS: &'static [SignalInfo] = &SIGNALS;
    const TWO_LOOP_SIGNALS: &'static [SignalInfo] = &concat::<4>(&DEMAND_SIGNALS, &SIGNALS);
    const TRACKING_SIGNALS: &'static [SignalInfo] = &concat::<5>(&TRACKING_SIGNALS, &SIGNALS);

    fn force(&mut self, _t: f64, xi: &SVector<f64, 4>) -> f64 {
        self.force = self.car.lqr_force(xi);
        self.force.clamp(-self.force_max, self.force_max)
    }
    fn signal_values(&self, out: &mut [f64]) {
        out[0] = self.force;
    }
}

impl Controller<4, QuarterCar> for Lqr {
    fn update(&mut self, cx: &Context<'_, 4, QuarterCar>) -> Result<f64, SimError> {
        Ok(LqLaw::force(
            self,
            cx.t,
            &LqCar::state(cx.x.as_slice(), cx.road),
        ))
    }
    fn signals(&self) -> &'static [SignalInfo] {
        &SIGNALS
    }
    fn signal_values(&self, out: &mut [f64]) {
        LqLaw::signal_values(self, out);
    }
    fn desired_force(&self) -> Option<f64> {
        Some(self.force)
    }
}
