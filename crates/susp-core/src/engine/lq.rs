//! Building the `lqr` and `mpc` controllers of a scenario (the MPC gets its preview sensor: its
//! own instance of the scenario's road), on the linear car or over an actuator's force loop.

use super::record::Recorder;
use super::{Error, Hooks, build_road, simulate};
use crate::control::hydraulic::force_tracking::ForceTrackingParams;
use crate::control::lq::outer::{ForceTracked, LqLaw, LqOuter};
use crate::control::two_loop::TwoLoop;
use crate::control::two_loop::force_linearising::ForceLinearising;
use crate::control::{LqWeights, Lqr, Mpc, MpcConfig, Preview};
use crate::metrics::MetricSet;
use crate::plant::{ForceActuatorQuarterCar, HydraulicQuarterCar, QuarterCar, RoadSample};
use crate::scenario::{ForceLoop, LqDesign, Scenario};

/// The controller's sample rate, Hz (every grid step when `rate` is not given).
pub(super) fn rate(scn: &Scenario) -> f64 {
    scn.controller.rate.unwrap_or(1.0 / scn.sim.dt)
}

/// Runs the clamped discrete LQR.
pub(super) fn run_lqr(
    scn: &Scenario,
    car: &QuarterCar,
    weights: &LqWeights,
    force_max: f64,
    road: impl FnMut(f64) -> RoadSample,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let mut c = Lqr::new(&scn.controller.nominal.car, weights, rate(scn), force_max)
        .expect("the parser solved this DARE");
    simulate(&scn.config, car, &mut c, road, recorders, hooks)
}

/// Runs the MPC, with a preview sensor when `preview > 0`.
pub(super) fn run_mpc(
    scn: &Scenario,
    car: &QuarterCar,
    cfg: &MpcConfig,
    road: impl FnMut(f64) -> RoadSample,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error> {
    let mut c = mpc(scn, cfg, rate(scn));
    simulate(&scn.config, car, &mut c, road, recorders, hooks)
}

/// The MPC of the scenario sampled at `rate` Hz.
fn mpc(scn: &Scenario, cfg: &MpcConfig, rate: f64) -> Mpc {
    let preview = (cfg.preview > 0)
        .then(|| Preview::new(build_road(&scn.road), cfg.preview_noise, cfg.preview_seed));
    let updates = (scn.sim.duration * rate).ceil() as usize + 1;
    Mpc::new(
        &scn.controller.nominal.car,
        cfg,
        rate,
        scn.travel_limit,
        preview,
        updates,
    )
    .expect("the parser solved this DARE")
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
        LqDesign::Lqr { weights, force_max } => {
            let lqr = Lqr::new(&scn.controller.nominal.car, weights, law_rate, *force_max)
                .expect("the parser solved this DARE");
            run_over(scn, LqOuter::new(lqr, every), inner, road, recorders, hooks)
        }
        LqDesign::Mpc(cfg) => {
            let outer = LqOuter::new(mpc(scn, cfg, law_rate), every);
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
