//! The linear model of a scenario: the plant the engine would build for it, alone or closed by
//! the scenario's law when that law is linear — a static feedback (passive, sky-hook, LQR; an
//! open-loop command leaves the plant with its command as the input) or a dynamic one (H∞:
//! the controller's states join the plant's; its continuous design, its sampling neglected).
//!
//! Which laws are linear, and how, is each controller kind's own answer
//! (`Law::linear_quarter` / `Law::linear_corners` of its registry file, default: not linear);
//! this file only builds the plants the kinds close. As in the engine, `passive`, `skyhook` and
//! `lqr` on a quarter car drive the linear quarter car (the actuator is an ideal force; behind a
//! lagging or saturating one only the plant is linearised), and every law of a multi-corner
//! model sits behind the scenario's corner actuators; the laws carry the controller's nominal
//! model.

use super::{LinearError, LinearModel, law_gains};
use crate::control::Controller;
use crate::plant::{
    Actuated, CornerActuator, ForceActuatorQuarterCar, FullCar, HalfCar, HydraulicQuarterCar,
    MultiCorner, Plant, QuarterCar, RoadSample, Wheels,
};
use crate::scenario::{BodyParams, Model, Scenario};
use crate::signal::InputVector;

/// What a kind closes on a quarter-car model.
#[derive(Debug, Clone)]
pub struct QuarterLinear {
    /// The linear quarter car of the `[vehicle]` parameters (the plant of passive, sky-hook,
    /// LQR and H∞ on the linear model).
    pub car: QuarterCar,
    /// The `[vehicle]` plant itself (the actuator model where there is one), linearised.
    pub vehicle: LinearModel,
    /// The model's scenario name.
    pub name: &'static str,
}

impl QuarterLinear {
    /// The linear quarter car alone.
    pub fn car_model(&self) -> LinearModel {
        LinearModel::plant(&self.car, self.name)
    }

    /// The linear quarter car closed by the static law `make` builds.
    ///
    /// # Errors
    ///
    /// The law's error at rest.
    pub fn closed<L: Controller<4, QuarterCar>>(
        &self,
        law: &'static str,
        make: impl FnMut() -> L,
    ) -> Result<LinearModel, LinearError> {
        closed(&self.car, self.name, law, make)
    }
}

/// What a kind closes on a multi-corner model behind its corner actuators (N states).
#[derive(Debug, Clone, Copy)]
pub struct CornerLinear<'a, const N: usize, const C: usize, P> {
    /// The simulated plant.
    pub plant: &'a P,
    /// The law's model of it (nominal body, the same actuators).
    pub nominal: P,
    /// The model's scenario name.
    pub name: &'static str,
}

impl<const N: usize, const C: usize, P> CornerLinear<'_, N, C, P>
where
    P: MultiCorner<N, C> + Copy,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    /// The plant alone.
    pub fn plant_model(&self) -> LinearModel {
        LinearModel::plant(self.plant, self.name)
    }

    /// The plant closed by the static law `make` builds.
    ///
    /// # Errors
    ///
    /// The law's error at rest.
    pub fn closed<L: Controller<N, P>>(
        &self,
        law: &'static str,
        make: impl FnMut() -> L,
    ) -> Result<LinearModel, LinearError> {
        closed(self.plant, self.name, law, make)
    }
}

/// The scenario's closed loop (or, with `open_loop`, its `[vehicle]` plant alone) linearised at
/// rest on a flat road.
///
/// # Errors
///
/// [`LinearError::NotLinear`] for a law that is not linear (unless `open_loop`); the law's
/// error at rest.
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
    if v.model == Model::QuarterCar && v.actuator != CornerActuator::IDEAL {
        return actuated_quarter(scn, car, open_loop);
    }
    let vehicle = match v.model {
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
        return Ok(vehicle);
    }
    let lin = QuarterLinear { car, vehicle, name };
    scn.controller.kind.linear_quarter(&lin).unwrap_or_else(|| {
        Err(LinearError::NotLinear {
            law: scn.controller.name(),
        })
    })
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
    P::Road: Wheels,
    L: Controller<N, P>,
{
    let k = law_gains(plant, make)?;
    Ok(LinearModel::plant(plant, model).closed(law, &k))
}

/// The linear quarter car behind the scenario's non-ideal corner actuator (4 states, or 5 when
/// it lags): the plant alone. Its closed loops are not linearised: the kinds' linear loops
/// (`Law::linear_quarter`) are written for the plain car.
fn actuated_quarter(
    scn: &Scenario,
    car: QuarterCar,
    open_loop: bool,
) -> Result<LinearModel, LinearError> {
    if !open_loop {
        return Err(LinearError::ActuatedQuarter {
            law: scn.controller.name(),
        });
    }
    let (act, name) = (scn.vehicle.actuator, scn.vehicle.model.name());
    let plant = Actuated::new(car, act);
    Ok(if act.lagged() {
        LinearModel::plant::<5, _>(&plant, name)
    } else {
        LinearModel::plant::<4, _>(&plant, name)
    })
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
    let lin = CornerLinear {
        plant,
        nominal,
        name,
    };
    scn.controller.kind.linear_corners(&lin).unwrap_or_else(|| {
        Err(LinearError::NotLinear {
            law: scn.controller.name(),
        })
    })
}
