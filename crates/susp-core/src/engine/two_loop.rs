//! Building the two-loop controllers of seed 002 on the fast-valve force-actuator plant: each
//! outer law gets the controller's nominal model and drives the same inner force loop.

use super::record::Recorder;
use super::{Error, Hooks, simulate};
use crate::SimError;
use crate::control::two_loop::force_linearising::{ForceLinearising, InnerGains};
use crate::control::two_loop::lqg::Lqg;
use crate::control::two_loop::smc::{DynamicSmc, StaticSmc};
use crate::control::two_loop::{OuterDesign, TwoLoop};
use crate::metrics::MetricSet;
use crate::plant::{ForceActuatorQuarterCar, RoadSample};
use crate::scenario::Scenario;

/// The controller's sample period, s (the grid step when `rate` is not given).
pub(crate) fn period(scn: &Scenario) -> f64 {
    scn.controller.rate.map_or(scn.sim.dt, |r| 1.0 / r)
}

/// Runs `outer` over the inner loop `inner` on the scenario's force-actuator plant.
pub(super) fn run(
    scn: &Scenario,
    outer: &OuterDesign,
    inner: &InnerGains,
    road: impl FnMut(f64) -> RoadSample,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let v = &scn.vehicle;
    let plant = ForceActuatorQuarterCar {
        car: v.car,
        hyd: v.hyd,
    };
    let nominal = &scn.controller.nominal;
    let fl = ForceLinearising::new(nominal.hyd, *inner);
    match outer {
        OuterDesign::Smc(g) => {
            let mut c = TwoLoop::new(StaticSmc::new(nominal.car, *g, inner.f_max), fl);
            simulate(&scn.config, &plant, &mut c, road, recorders, hooks)
        }
        OuterDesign::DynamicSmc(g) => {
            let mut c = TwoLoop::new(DynamicSmc::new(nominal.car, *g, inner.f_max), fl);
            simulate(&scn.config, &plant, &mut c, road, recorders, hooks)
        }
        OuterDesign::Lqg(d) => {
            let lqg = Lqg::new(&nominal.car, *d, period(scn), inner.f_max).map_err(|_| {
                SimError::Controller {
                    time: 0.0,
                    what: "LQG design (LQR or Kalman Riccati equation) failed",
                }
            })?;
            simulate(
                &scn.config,
                &plant,
                &mut TwoLoop::new(lqg, fl),
                road,
                recorders,
                hooks,
            )
        }
    }
}
