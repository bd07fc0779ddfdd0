//! Several samples of a parameter study in one run loop (`simulate::simulate_lanes`): the plants differ
//! only in their parameters, so one road (and one open-loop command) serves them all, and their
//! integrations overlap in the CPU. Each sample's result is the one [`run`](super::run) gives
//! it alone, bit for bit.
//!
//! Covered: the controller kinds whose registry entry implements `Law::lanes` with `group`
//! (passive, open loop on the hydraulic car, the Hashemipour laws: those parameter studies
//! use). Anything else — and any group whose scenarios differ in more than the vehicle's
//! parameters — is left to the caller to run sample by sample.

use super::simulate::{RoadValues, simulate_lanes};
use super::{Error, Hooks, build_road};
use crate::control::Controller;
use crate::metrics::MetricSet;
use crate::plant::{Plant, RoadSample};
use crate::scenario::Scenario;

/// Samples per group: four independent chains of square roots and divisions keep the core's
/// floating-point units busy where one leaves them waiting (`bench/sweep_throughput.py`: about
/// half the time per step of one sample per loop; other widths were not measured).
pub const LANES: usize = 4;

/// The outcome of each sample of a group.
pub type LaneResults = [Result<MetricSet, Error>; LANES];

/// Whether `b` can share a run loop with `a`: everything but the quarter car's parameters equal
/// (its corner actuator too: it decides the plant).
/// The controllers' nominal models may differ (a controller without one copies the vehicle):
/// each lane builds its controller from its own scenario.
fn compatible(a: &Scenario, b: &Scenario) -> bool {
    a.sim == b.sim
        && a.road == b.road
        && a.controller.kind == b.controller.kind
        && a.controller.rate == b.controller.rate
        && a.travel_limit == b.travel_limit
        && a.window == b.window
        && a.vehicle.model == b.vehicle.model
        && a.vehicle.actuator == b.vehicle.actuator
        && a.vehicle.body.is_none()
        && b.vehicle.body.is_none()
}

/// Runs the group side by side, or `None` when its scenarios or their family are not covered
/// (the caller then runs them one by one, which also reports any construction error).
pub fn run_lanes(scns: &[Scenario; LANES], hooks: &mut Hooks<'_>) -> Option<LaneResults> {
    let first = &scns[0];
    if !scns.iter().all(|s| compatible(first, s)) {
        return None;
    }
    first.controller.kind.lanes(scns, hooks)
}

/// Builds each sample's plant and controller and runs them as lanes on the group's one road
/// (None when a controller cannot be built: the samples then run alone and report why).
pub(crate) fn group<const N: usize, P, C>(
    scns: &[Scenario; LANES],
    plant: impl Fn(&Scenario) -> P,
    ctrl: impl Fn(&Scenario) -> Option<C>,
    hooks: &mut Hooks<'_>,
) -> Option<LaneResults>
where
    P: Plant<N, Road = RoadSample>,
    RoadSample: RoadValues,
    C: Controller<N, P>,
{
    let plants = scns.each_ref().map(plant);
    let built = scns.each_ref().map(ctrl);
    if built.iter().any(Option::is_none) {
        return None;
    }
    let mut ctrls = built.map(|c| c.expect("checked above"));
    let mut road = build_road(&scns[0].road);
    Some(simulate_lanes(
        &scns[0].config,
        &plants,
        ctrls.each_mut(),
        |t| road.sample(t),
        hooks,
    ))
}
