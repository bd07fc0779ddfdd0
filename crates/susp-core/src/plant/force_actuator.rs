//! Quarter car with the simplified (fast-valve) hydraulic actuator of Zhang et al. 2007.
//!
//! With the spool taken as fast (x_v = u), F = A P_L turns the load-pressure equation of
//! [`super::hydraulic`] into a force equation:
//!
//! ```text
//! F' = −b F − a A² (z_s' − z_u') + c A Q(F, u) u
//! Q(F, u) = sgn(P_s − sgn(u) F/A) √|P_s − sgn(u) F/A|
//! ```
//!
//! with a = α, b = β, c = γ of the Alleyne–Hedrick set (Zhang et al. give no numbers of their own
//! for them; the Alleyne–Hedrick set is the one the other papers use). States x = (z_s, z_s', z_u, z_u', F) in m, m/s, m, m/s,
//! N; input u is the valve opening in m. |F| < P_s A is a physical invariant (the load pressure
//! cannot exceed the supply): [`Plant::check`] stops the run when it is violated.

use nalgebra::SVector;

use super::quarter_car::{CAR_STATES, car_accels, car_outputs};
use super::{HydraulicParams, Outputs, Plant, QuarterCarParams, RoadSample, check_finite};
use crate::SimError;
use crate::num::{sgn, sqrt};
use crate::signal::SignalInfo;

/// The quarter car with the fast-valve force actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceActuatorQuarterCar {
    /// Vehicle parameters.
    pub car: QuarterCarParams,
    /// Actuator parameters (area, ps, alpha = a, beta = b, gamma = c; tau is not used).
    pub hyd: HydraulicParams,
}

const STATES: [SignalInfo; 5] = [
    CAR_STATES[0],
    CAR_STATES[1],
    CAR_STATES[2],
    CAR_STATES[3],
    SignalInfo::new("force", "N", "actuator force F = A P_L on the body"),
];

const VALVE_INPUT: [SignalInfo; 1] = [SignalInfo::new(
    "valve_command",
    "m",
    "valve opening u (the spool is taken as fast)",
)];

/// Q(F, u) = sgn(P_s − sgn(u) F/A) √|P_s − sgn(u) F/A|, √Pa.
#[inline(always)]
pub fn q_flow(ps: f64, area: f64, force: f64, u: f64) -> f64 {
    let dp = ps - sgn(u) * force / area;
    sgn(dp) * sqrt(dp.abs())
}

impl ForceActuatorQuarterCar {
    /// Force limit P_s A, N.
    pub fn force_bound(&self) -> f64 {
        self.hyd.ps * self.hyd.area
    }
}

impl Plant<5> for ForceActuatorQuarterCar {
    type Input = f64;
    type Road = RoadSample;

    fn states(&self) -> &'static [SignalInfo; 5] {
        &STATES
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        &VALVE_INPUT
    }

    #[inline]
    fn derivative(&self, x: &SVector<f64, 5>, u: &f64, road: &RoadSample) -> SVector<f64, 5> {
        let h = &self.hyd;
        let f = x[4];
        let (a_s, a_u) = car_accels(&self.car, x.as_slice(), f, road);
        let f_dot = -h.beta * f - h.alpha * h.area * h.area * (x[1] - x[3])
            + h.gamma * h.area * q_flow(h.ps, h.area, f, *u) * u;
        SVector::from([x[1], a_s, x[3], a_u, f_dot])
    }

    #[inline]
    fn outputs(&self, x: &SVector<f64, 5>, _u: &f64, road: &RoadSample) -> Outputs {
        car_outputs(&self.car, x.as_slice(), x[4], road)
    }

    fn input_feedthrough(&self) -> bool {
        false
    }

    fn equilibrium(&self, road: &RoadSample) -> SVector<f64, 5> {
        SVector::from([road.height, 0.0, road.height, 0.0, 0.0])
    }

    fn check(&self, time: f64, x: &SVector<f64, 5>) -> Result<(), SimError> {
        check_finite(time, x, &STATES)?;
        if x[4].abs() >= self.force_bound() {
            return Err(SimError::Invariant {
                time,
                state: "force",
                value: x[4],
                bound: self.force_bound(),
                unit: "N",
                what: "actuator force must stay below P_s A (load pressure below supply)",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::HydraulicQuarterCar;
    use crate::plant::params::ALLEYNE_HEDRICK;

    fn plant() -> ForceActuatorQuarterCar {
        ForceActuatorQuarterCar {
            car: ALLEYNE_HEDRICK.car,
            hyd: ALLEYNE_HEDRICK.hydraulic,
        }
    }

    #[test]
    fn force_rate_is_area_times_the_pressure_rate_of_the_full_model() {
        // With x_v = u the 6-state model's A P_L' must equal this model's F'.
        let p = plant();
        let full = HydraulicQuarterCar {
            car: p.car,
            hyd: p.hyd,
        };
        let road = RoadSample {
            height: 0.01,
            velocity: 0.2,
        };
        for (f, u, vrel) in [
            (800.0, 2e-5, 0.3),
            (-2500.0, -1e-5, -0.1),
            (3000.0, 4e-6, 0.0),
        ] {
            let x = SVector::from([0.02, 0.1, 0.0, vrel + 0.1, f]);
            let xf = SVector::from([0.02, 0.1, 0.0, vrel + 0.1, f / p.hyd.area, u]);
            let d = p.derivative(&x, &u, &road);
            let df = full.derivative(&xf, &0.0, &road);
            let rel = (d[4] - p.hyd.area * df[4]).abs() / d[4].abs().max(1.0);
            assert!(
                rel < 1e-12,
                "F' = {} vs A P_L' = {}",
                d[4],
                p.hyd.area * df[4]
            );
            assert!((d[1] - df[1]).abs() < 1e-12 && (d[3] - df[3]).abs() < 1e-9);
        }
    }

    #[test]
    fn q_changes_sign_past_the_supply_pressure() {
        // Hand values: P_s = 100, A = 1: F = 36, u > 0 → √64 = 8; F = 164, u > 0 → −8.
        assert_eq!(q_flow(100.0, 1.0, 36.0, 1.0), 8.0);
        assert_eq!(q_flow(100.0, 1.0, 164.0, 1.0), -8.0);
        assert_eq!(q_flow(100.0, 1.0, 36.0, -1.0), sqrt(136.0));
    }

    #[test]
    fn check_rejects_force_at_the_bound() {
        let p = plant();
        let mut x = SVector::<f64, 5>::zeros();
        x[4] = 0.999 * p.force_bound();
        assert!(p.check(0.0, &x).is_ok());
        x[4] = -p.force_bound();
        assert!(matches!(
            p.check(1.5, &x),
            Err(SimError::Invariant { state: "force", .. })
        ));
    }
}
