//! Building the `lqr` and `mpc` controllers of a scenario (the MPC gets its preview sensor: its
//! own instance of the scenario's road).

use super::record::Recorder;
use super::{Error, Hooks, build_road, simulate};
use crate::control::{LqWeights, Lqr, Mpc, MpcConfig, Preview};
use crate::metrics::MetricSet;
use crate::plant::{QuarterCar, RoadSample};
use crate::scenario::Scenario;

/// The controller's sample rate, Hz (every grid step when `rate` is not given).
fn rate(scn: &Scenario) -> f64 {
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
    simulate(scn, car, &mut c, road, recorders, hooks)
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
    let rate = rate(scn);
    let preview = (cfg.preview > 0)
        .then(|| Preview::new(build_road(&scn.road), cfg.preview_noise, cfg.preview_seed));
    let updates = (scn.sim.duration * rate).ceil() as usize + 1;
    let mut c = Mpc::new(
        &scn.controller.nominal.car,
        cfg,
        rate,
        scn.travel_limit,
        preview,
        updates,
    )
    .expect("the parser solved this DARE");
    simulate(scn, car, &mut c, road, recorders, hooks)
}
