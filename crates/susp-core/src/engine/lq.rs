//! Building the `lqr` and `mpc` controllers of a scenario (the MPC gets its preview sensor: its
//! own instance of the scenario's road), on the linear car or over an actuator's force loop.

use super::record::Recorder;
use super::{Error, Hooks, build_road, simulate};
use crate::control::hydraulic::force_tracking::ForceTrackingParams;
use crate::control::lq::outer::{ForceTracked, LqLaw, LqOuter};
use crate::control::two_loop::TwoLoop;
use crate::control::two_loop::force_linearising::ForceLinearising;
use crate::control::{LqCar, Lqr, Mpc, MpcConfig, Preview};
use crate::metrics::MetricSet;
use crate::plant::{ForceActuatorQuarterCar, HydraulicQuarterCar, QuarterCar, RoadSample};
use crate::scenario::{ForceLoop, LqDesign, LqProblem, Scenario};

/// The controller's sample rate, Hz (every grid step when `rate` is not given).
pub(super) fn rate(scn: &Scenario) -> f64 {
    scn.controller.rate.unwrap_or(1.0 / scn.sim.dt)
}

/// The quarter car's problem of the parser's `design`.
fn quarter<'a>(design: &'a LqProblem, law: &'static str) -> Result<&'a LqCar, Error> {
    design.quarter().ok_or(Error::Design(law))
}

/// Runs the clamped discrete LQR of the parser's `design`.
pub(super) fn run_lqr(
    scn: &Scenario,
    car: &QuarterCar,
    design: &LqProblem,
    force_max: f64,
    road: impl FnMut(f64) -> RoadSample,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let mut c = Lqr::designed(*quarter(design, "lqr")?, force_max);
    simulate(&scn.config, car, &mut c, road, recorders, hooks)
}

/// Runs the MPC of the parser's `design`, with a preview sensor when `preview > 0`.
pub(super) fn run_mpc(
    scn: &Scenario,
    car: &QuarterCar,
    cfg: &MpcConfig,
    design: &LqProblem,
    road: impl FnMut(f64) -> RoadSample,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let mut c = mpc(scn, cfg, quarter(design, "mpc")?, rate(scn));
    simulate(&scn.config, car, &mut c, road, recorders, hooks)
}

/// The MPC of the scenario on the problem `car`, sampled at `rate` Hz.
fn mpc(scn: &Scenario, cfg: &MpcConfig, car: &LqCar, rate: f64) -> Mpc {
    let preview = (cfg.preview > 0)
        .then(|| Preview::new(build_road(&scn.road), cfg.preview_noise, cfg.preview_seed));
    let updates = (scn.sim.duration * rate).ceil() as usize + 1;
    Mpc::designed(car, cfg, scn.travel_limit, preview, updates)
}

/// Runs `law` on the scenario's actuator model, every `every` samples of the inner loop `inner`.
pub(super) fn run_inner(
    scn: &Scenario,
    law: &LqDesign,
    inner: &ForceLoop,
    every: u32,
    road: impl FnMut(f64) -> RoadSample,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let law_rate = rate(scn) / f64::from(every);
    match law {
        LqDesign::Lqr {
            force_max, design, ..
        } => {
            let lqr = Lqr::designed(*quarter(design, "lqr")?, *force_max);
            run_over(scn, LqOuter::new(lqr, every), inner, road, recorders, hooks)
        }
        LqDesign::Mpc { cfg, design } => {
            let outer = LqOuter::new(mpc(scn, cfg, quarter(design, "mpc")?, law_rate), every);
            run_over(scn, outer, inner, road, recorders, hooks)
        }
    }
}

/// Runs `outer` over the inner loop on its plant, both with the controller's nominal model.
fn run_over<L: LqLaw>(
    scn: &Scenario,
    outer: LqOuter<L>,
    inner: &ForceLoop,
    road: impl FnMut(f64) -> RoadSample,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let (v, n) = (&scn.vehicle, &scn.controller.nominal);
    match inner {
        ForceLoop::Linearising(gains) => {
            let plant = ForceActuatorQuarterCar {
                car: v.car,
                hyd: v.hyd,
            };
            let mut c = TwoLoop::new(outer, ForceLinearising::new(n.hyd, *gains));
            simulate(&scn.config, &plant, &mut c, road, recorders, hooks)
        }
        ForceLoop::Sliding(law) => {
            let plant = HydraulicQuarterCar {
                car: v.car,
                hyd: v.hyd,
            };
            let p = ForceTrackingParams {
                law: *law,
                car: n.car,
                hyd: n.hyd,
            };
            let mut c = ForceTracked::new(outer, p);
            simulate(&scn.config, &plant, &mut c, road, recorders, hooks)
        }
    }
}
