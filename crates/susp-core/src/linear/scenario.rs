//! The linear model of a scenario: the plant the engine would build for it, alone or closed by
//! the scenario's law when that law is a static linear feedback (passive, sky-hook, LQR; an
//! open-loop command leaves the plant with its command as the input).
//!
//! As in the engine, `passive`, `skyhook` and `lqr` on a quarter car drive the linear quarter
//! car (the actuator is an ideal force), and every law of a multi-corner model sits behind the
//! scenario's corner actuators; the laws carry the controller's nominal model.

use super::{LinearError, LinearModel, law_gains};
use crate::control::lq::mpc::CornerMpc;
use crate::control::{Controller, CornerSkyhook, Lqr, Skyhook};
use crate::plant::{
    Actuated, ForceActuatorQuarterCar, FullCar, HalfCar, HydraulicQuarterCar, MultiCorner, Plant,
    QuarterCar, RoadSample,
};
use crate::scenario::{BodyParams, ControllerKind, LqDesign, LqSpec, Model, Scenario, SkyhookSpec};
use crate::signal::InputVector;

/// The scenario's closed loop (or, with `open_loop`, its `[vehicle]` plant alone) linearised at
/// rest on a flat road.
///
/// # Errors
///
/// [`LinearError::NotLinear`] for a law that is not a static linear feedback (unless
/// `open_loop`); the law's error at rest.
pub fn linearize(scn: &Scenario, open_loop: bool) -> Result<LinearModel, LinearError> {
    let v = &scn.vehicle;
    let name = v.model.name();
    if let Some(body) = v.body {
        let nominal = scn.controller.nominal.body.unwrap_or(body);
        return match (body, nominal) {
            (BodyParams::Full(p), BodyParams::Full(n)) => {
                actuated::<14, 4, 18, _>(scn, (FullCar::new(p), FullCar::new(n)), open_loop)
            }
            (BodyParams::Half(p), BodyParams::Half(n)) => {
                actuated::<8, 2, 10, _>(scn, (HalfCar::new(p), HalfCar::new(n)), open_loop)
            }
            _ => Err(LinearError::Design("nominal body")),
        };
    }
    let car = QuarterCar { p: v.car };
    let vehicle = || match v.model {
        Model::Hydraulic => LinearModel::plant(
            &HydraulicQuarterCar {
                car: v.car,
                hyd: v.hyd,
            },
            name,
        ),
        Model::ForceActuator => LinearModel::plant(
            &ForceActuatorQuarterCar {
                car: v.car,
                hyd: v.hyd,
            },
            name,
        ),
        _ => LinearModel::plant(&car, name),
    };
    if open_loop {
        return Ok(vehicle());
    }
    match &scn.controller.kind {
        ControllerKind::Passive(_) => Ok(LinearModel::plant(&car, name).with_law("passive")),
        ControllerKind::OpenLoop(_) => Ok(vehicle().with_law("open-loop")),
        &ControllerKind::Skyhook(SkyhookSpec { c_sky }) => {
            closed(&car, name, "skyhook", || Skyhook::new(c_sky))
        }
        &ControllerKind::Lq(LqSpec {
            law:
                LqDesign::Lqr {
                    force_max,
                    ref design,
                    ..
                },
            inner: None,
        }) => {
            let lq = *design.quarter().ok_or(LinearError::Design("lqr"))?;
            closed(&car, name, "lqr", || Lqr::designed(lq, force_max))
        }
        _ => Err(LinearError::NotLinear {
            law: scn.controller.name(),
        }),
    }
}

/// `plant` closed by the law `make` builds.
fn closed<const N: usize, P, L>(
    plant: &P,
    model: &'static str,
    law: &'static str,
    make: impl FnMut() -> L,
) -> Result<LinearModel, LinearError>
where
    P: Plant<N>,
    P::Road: super::Wheels,
    L: Controller<N, P>,
{
    let k = law_gains(plant, make)?;
    Ok(LinearModel::plant(plant, model).closed(law, &k))
}

/// A multi-corner model (simulated and nominal) behind the scenario's corner actuators: N
/// states, or L = N + C when they lag.
fn actuated<const N: usize, const C: usize, const L: usize, P>(
    scn: &Scenario,
    models: (P, P),
    open_loop: bool,
) -> Result<LinearModel, LinearError>
where
    P: MultiCorner<N, C> + Copy,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    let act = scn.vehicle.actuator;
    let (plant, nominal) = (Actuated::new(models.0, act), Actuated::new(models.1, act));
    if act.lagged() {
        corner_law::<L, C, _>(scn, &plant, nominal, open_loop)
    } else {
        corner_law::<N, C, _>(scn, &plant, nominal, open_loop)
    }
}

/// A multi-corner plant closed by the scenario's law (`nominal`: the law's model of it).
fn corner_law<const N: usize, const C: usize, P>(
    scn: &Scenario,
    plant: &P,
    nominal: P,
    open_loop: bool,
) -> Result<LinearModel, LinearError>
where
    P: MultiCorner<N, C> + Copy,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    let name = scn.vehicle.model.name();
    if open_loop {
        return Ok(LinearModel::plant(plant, name));
    }
    match &scn.controller.kind {
        ControllerKind::Passive(_) => Ok(LinearModel::plant(plant, name).with_law("passive")),
        ControllerKind::OpenLoop(_) => Ok(LinearModel::plant(plant, name).with_law("open-loop")),
        &ControllerKind::Skyhook(SkyhookSpec { c_sky }) => closed(plant, name, "skyhook", || {
            CornerSkyhook::new(c_sky, nominal)
        }),
        &ControllerKind::Lq(LqSpec {
            law:
                LqDesign::Lqr {
                    force_max,
                    ref design,
                    ..
                },
            inner: None,
        }) => {
            let lq = *design.corners::<N, C>().ok_or(LinearError::Design("lqr"))?;
            closed(plant, name, "lqr", || {
                CornerMpc::<P, N, C>::designed_lqr(lq, force_max)
            })
        }
        _ => Err(LinearError::NotLinear {
            law: scn.controller.name(),
        }),
    }
}
