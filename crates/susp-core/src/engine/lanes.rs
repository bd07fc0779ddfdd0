//! Several samples of a parameter study in one run loop ([`simulate_lanes`]): the plants differ
//! only in their parameters, so one road (and one open-loop command) serves them all, and their
//! integrations overlap in the CPU. Each sample's result is the one [`run`](super::run) gives
//! it alone, bit for bit.
//!
//! Covered: the quarter-car families that parameter studies use (passive, open loop on the
//! hydraulic car, the Hashemipour laws). Anything else — and any group whose scenarios differ in
//! more than the vehicle's parameters — is left to the caller to run sample by sample.

use super::simulate::{RoadValues, simulate_lanes};
use super::{Error, Hooks, build_road, nominal_hydraulic};
use crate::control::{Controller, Lyapunov, OpenLoop, Passive, PidReference, SlidingTwoSurface};
use crate::metrics::MetricSet;
use crate::plant::{HydraulicQuarterCar, Plant, QuarterCar, RoadSample};
use crate::scenario::{ControllerKind, Model, Scenario};

/// Samples per group: four independent chains of square roots and divisions keep the core's
/// floating-point units busy where one leaves them waiting (`bench/sweep_throughput.py`: about
/// half the time per step of one sample per loop; other widths were not measured).
pub const LANES: usize = 4;

/// The outcome of each sample of a group.
pub type LaneResults = [Result<MetricSet, Error>; LANES];

/// Whether `b` can share a run loop with `a`: everything but the quarter car's parameters equal.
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
    let hydraulic = |s: &Scenario| HydraulicQuarterCar {
        car: s.vehicle.car,
        hyd: s.vehicle.hyd,
    };
    let sampled = first.controller.rate.is_some();
    match (&first.controller.kind, first.vehicle.model) {
        (ControllerKind::Passive, _) => group(
            scns,
            |s| QuarterCar { p: s.vehicle.car },
            |_| Some(Passive),
            hooks,
        ),
        (
            &ControllerKind::OpenLoop {
                waveform,
                amplitude,
                offset,
                frequency,
                start,
            },
            Model::Hydraulic,
        ) => group(
            scns,
            hydraulic,
            |_| {
                Some(OpenLoop::new(
                    waveform, amplitude, offset, frequency, start, sampled,
                ))
            },
            hooks,
        ),
        (ControllerKind::PidReference(g), _) => group(
            scns,
            hydraulic,
            |s| PidReference::new(nominal_hydraulic(s), *g).ok(),
            hooks,
        ),
        (ControllerKind::Lyapunov(g), _) => group(
            scns,
            hydraulic,
            |s| Some(Lyapunov::new(nominal_hydraulic(s), *g)),
            hooks,
        ),
        (ControllerKind::SlidingTwoSurface(g), _) => group(
            scns,
            hydraulic,
            |s| SlidingTwoSurface::new(nominal_hydraulic(s), *g).ok(),
            hooks,
        ),
        _ => None,
    }
}

/// Builds each sample's plant and controller and runs them as lanes on the group's one road.
fn group<const N: usize, P, C>(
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
