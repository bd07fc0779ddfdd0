//! Electro-hydraulic quarter car: the 2-DOF mechanics driven by a double-acting cylinder whose
//! servo valve has a first-order spool lag (seeds 000 and 001; seed notes,
//! "Electro-hydraulic actuator").
//!
//! ```text
//! F    = A P_L
//! P_L' = −β P_L − α A (z_s' − z_u') + γ x_v √(P_s − sgn(x_v) P_L)
//! x_v' = (u − x_v) / τ
//! ```
//!
//! States x = (z_s, z_s', z_u, z_u', P_L, x_v) in m, m/s, m, m/s, Pa, m; input u is the valve
//! command in m (the steady-state spool position). |P_L| < P_s is a physical invariant (the
//! orifice cannot push the load pressure past supply): [`Plant::check`] stops the run when it
//! is violated.

use nalgebra::SVector;

use super::quarter_car::{CAR_STATES, car_accels, car_outputs};
use super::{HydraulicParams, Outputs, Plant, QuarterCarParams, RoadSample, check_finite};
use crate::SimError;
use crate::num::{sgn, sqrt};
use crate::signal::SignalInfo;

/// The electro-hydraulic quarter car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydraulicQuarterCar {
    /// Vehicle parameters.
    pub car: QuarterCarParams,
    /// Actuator parameters.
    pub hyd: HydraulicParams,
}

const STATES: [SignalInfo; 6] = [
    CAR_STATES[0],
    CAR_STATES[1],
    CAR_STATES[2],
    CAR_STATES[3],
    SignalInfo::new("p_l", "Pa", "load pressure across the piston"),
    SignalInfo::new("x_v", "m", "spool-valve displacement"),
];

const VALVE_INPUT: [SignalInfo; 1] = [SignalInfo::new(
    "valve_command",
    "m",
    "servo-valve command (steady-state spool position)",
)];

impl HydraulicQuarterCar {
    /// Orifice flow term γ x_v √(P_s − sgn(x_v) P_L), Pa/s.
    ///
    /// The square-root argument is floored at zero so that an intermediate integrator stage past
    /// the invariant yields a finite number; the end-of-step [`Plant::check`] reports the
    /// violation itself.
    #[inline(always)]
    pub fn orifice(&self, x_v: f64, p_l: f64) -> f64 {
        self.hyd.gamma * x_v * sqrt((self.hyd.ps - sgn(x_v) * p_l).max(0.0))
    }
}

impl Plant<6> for HydraulicQuarterCar {
    type Input = f64;
    type Road = RoadSample;

    fn states(&self) -> &'static [SignalInfo; 6] {
        &STATES
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        &VALVE_INPUT
    }

    #[inline]
    fn derivative(&self, x: &SVector<f64, 6>, u: &f64, road: &RoadSample) -> SVector<f64, 6> {
        let h = &self.hyd;
        let (p_l, x_v) = (x[4], x[5]);
        let (a_s, a_u) = car_accels(&self.car, x.as_slice(), h.area * p_l, road);
        let p_dot = -h.beta * p_l - h.alpha * h.area * (x[1] - x[3]) + self.orifice(x_v, p_l);
        SVector::from([x[1], a_s, x[3], a_u, p_dot, (u - x_v) / h.tau])
    }

    #[inline]
    fn outputs(&self, x: &SVector<f64, 6>, _u: &f64, road: &RoadSample) -> Outputs {
        car_outputs(&self.car, x.as_slice(), self.hyd.area * x[4], road)
    }

    fn input_feedthrough(&self) -> bool {
        false
    }

    fn equilibrium(&self, road: &RoadSample) -> SVector<f64, 6> {
        SVector::from([road.height, 0.0, road.height, 0.0, 0.0, 0.0])
    }

    fn check(&self, time: f64, x: &SVector<f64, 6>) -> Result<(), SimError> {
        check_finite(time, x, &STATES)?;
        if x[4].abs() >= self.hyd.ps {
            return Err(SimError::Invariant {
                time,
                state: "p_l",
                value: x[4],
                bound: self.hyd.ps,
                unit: "Pa",
                what: "load pressure must stay below the supply pressure P_s",
            });
        }
        Ok(())
    }
}
