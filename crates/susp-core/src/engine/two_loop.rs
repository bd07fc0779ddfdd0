//! Building the two-loop controllers of Zhang et al. 2007 on the fast-valve force-actuator plant: each
//! outer law gets the controller's nominal model and drives the same inner force loop.

use super::record::Recorder;
use super::{Error, Hooks, simulate};
use crate::control::two_loop::TwoLoop;
use crate::control::two_loop::force_linearising::{ForceLinearising, InnerGains};
use crate::control::two_loop::smc::{DynamicSmc, StaticSmc};
use crate::metrics::MetricSet;
use crate::plant::{ForceActuatorQuarterCar, RoadSample};
use crate::scenario::{OuterDesign, Scenario};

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
        OuterDesign::Lqg(lqg) => {
            let mut c = TwoLoop::new(lqg.as_ref().clone(), fl);
            simulate(&scn.config, &plant, &mut c, road, recorders, hooks)
        }
    }
}
