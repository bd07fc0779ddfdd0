//! What a controller kind gets to run itself (std only): the scenario, its plant and its road,
//! and the place its metrics and signals go. The registry (`scenario/registry/`) builds each
//! kind's law and hands it to [`QuarterRun::simulate`] or [`CornerRun::simulate`]; these build
//! the road and call [`simulate`] monomorphised for the plant and the law, so the hot loop is
//! the same whichever kind asked for it.

use super::multi_corner::Footprint;
use super::{Error, Hooks, Recorder, RoadValues, build_road, simulate};
use crate::SimError;
use crate::control::Controller;
use crate::metrics::MetricSet;
use crate::plant::{
    Actuated, CornerActuator, CornerModel, ForceActuatorQuarterCar, HydraulicQuarterCar,
    MultiCorner, Plant, QuarterCar, RoadSample,
};
use crate::scenario::{Model, Scenario};
use crate::signal::InputVector;

/// The kind cannot drive the model: only a scenario assembled by hand, not by the parser (whose
/// registry lists the models of every kind), gets here.
fn unsupported(kind: &'static str, model: Model) -> Error {
    Error::Unsupported {
        kind,
        model: model.name(),
    }
}

/// A run of a one-corner (quarter-car) model.
pub struct QuarterRun<'a, 'r, 'h> {
    /// The validated scenario.
    pub scn: &'a Scenario,
    recorders: &'a mut [&'r mut dyn Recorder],
    hooks: &'a mut Hooks<'h>,
}

impl<'a, 'r, 'h> QuarterRun<'a, 'r, 'h> {
    pub(super) fn new(
        scn: &'a Scenario,
        recorders: &'a mut [&'r mut dyn Recorder],
        hooks: &'a mut Hooks<'h>,
    ) -> Self {
        Self {
            scn,
            recorders,
            hooks,
        }
    }

    /// The simulated model.
    pub fn model(&self) -> Model {
        self.scn.vehicle.model
    }

    /// The simulated vehicle as the linear quarter car with an ideal force actuator (the
    /// scenario's corner actuator left out: [`QuarterRun::on_quarter_car`] adds it).
    pub fn quarter_car(&self) -> QuarterCar {
        QuarterCar {
            p: self.scn.vehicle.car,
        }
    }

    /// The simulated vehicle with its electro-hydraulic actuator.
    pub fn hydraulic(&self) -> HydraulicQuarterCar {
        hydraulic(self.scn)
    }

    /// The simulated vehicle with its fast-valve force actuator.
    pub fn force_actuator(&self) -> ForceActuatorQuarterCar {
        let v = &self.scn.vehicle;
        ForceActuatorQuarterCar {
            car: v.car,
            hyd: v.hyd,
        }
    }

    /// The error for a kind that cannot drive this model.
    pub fn unsupported(&self, kind: &'static str) -> Error {
        unsupported(kind, self.model())
    }

    /// Runs `law` on `plant` over the scenario's road.
    pub fn simulate<const N: usize, P, C>(self, plant: &P, law: &mut C) -> Result<MetricSet, Error>
    where
        P: Plant<N, Road = RoadSample>,
        C: Controller<N, P>,
    {
        let mut road = build_road(&self.scn.road);
        let road = |t: f64| road.sample(t);
        simulate(
            &self.scn.config,
            plant,
            law,
            road,
            self.recorders,
            self.hooks,
        )
    }
}

/// A law that runs on whichever plant a quarter-car model is (the linear car behind its corner
/// actuator, the hydraulic or the fast-valve actuator model), commanding the model's own input.
pub(crate) trait OnQuarterPlant {
    /// Runs on `plant`, the simulated model of `run` (plain data, as every plant).
    fn run_on<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
    ) -> Result<MetricSet, Error>
    where
        P: Plant<N, Road = RoadSample> + Copy;
}

/// A law that runs on whichever plant the linear quarter car is: the car itself (an ideal
/// actuator), or the car behind the scenario's corner actuator (`Actuated`, N = 4 when it only
/// saturates, 5 when it lags) — a one-corner [`CornerModel`] either way.
pub(crate) trait OnQuarterCar {
    /// Runs on `plant`, the simulated car of `run`; `nominal` is the controller's model of it
    /// (the nominal car behind the same actuator, as on the multi-corner models).
    fn run_on_car<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
        nominal: P,
    ) -> Result<MetricSet, Error>
    where
        P: CornerModel<N, 1> + Plant<N, Road = RoadSample>;
}

/// The linear quarter car behind a corner actuator, by its plant type.
pub(crate) enum CarPlant {
    /// An ideal actuator: the car itself (4 states).
    Ideal(QuarterCar),
    /// A saturating actuator without lag (4 states).
    Saturating(Actuated<QuarterCar, 4, 1>),
    /// A lagging actuator (5 states: the force is the fifth).
    Lagged(Actuated<QuarterCar, 4, 1>),
}

/// Any [`OnQuarterPlant`] law on the linear car's plant.
struct OnCar<'l, L>(&'l mut L);

impl<L: OnQuarterPlant> OnQuarterCar for OnCar<'_, L> {
    fn run_on_car<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
        _: P,
    ) -> Result<MetricSet, Error>
    where
        P: CornerModel<N, 1> + Plant<N, Road = RoadSample>,
    {
        self.0.run_on(run, plant)
    }
}

impl QuarterRun<'_, '_, '_> {
    /// Runs `law` on the simulated model's own plant, its actuator included.
    pub(crate) fn on_model_plant(self, law: &mut impl OnQuarterPlant) -> Result<MetricSet, Error> {
        match self.model() {
            Model::Hydraulic => {
                let plant = self.hydraulic();
                law.run_on(self, &plant)
            }
            Model::ForceActuator => {
                let plant = self.force_actuator();
                law.run_on(self, &plant)
            }
            _ => self.on_quarter_car(&mut OnCar(law)),
        }
    }

    /// Runs `law` on the linear quarter car behind the scenario's corner actuator: the plain
    /// car when the actuator is ideal (today's run, bit for bit, on its own kernel), else the
    /// [`Actuated`] car with 4 states (saturation only) or 5 (a lag, its force the fifth).
    pub(crate) fn on_quarter_car(self, law: &mut impl OnQuarterCar) -> Result<MetricSet, Error> {
        let plants = (
            self.car_plant(self.quarter_car()),
            self.car_plant(self.nominal_quarter_car()),
        );
        match plants {
            (CarPlant::Ideal(car), CarPlant::Ideal(nominal)) => {
                law.run_on_car::<4, _>(self, &car, nominal)
            }
            (CarPlant::Saturating(car), CarPlant::Saturating(nominal)) => {
                law.run_on_car::<4, _>(self, &car, nominal)
            }
            (CarPlant::Lagged(car), CarPlant::Lagged(nominal)) => {
                law.run_on_car::<5, _>(self, &car, nominal)
            }
            _ => unreachable!("one actuator, one kind of plant"),
        }
    }

    /// `car` behind the scenario's corner actuator: the plant [`QuarterRun::on_quarter_car`]
    /// runs, for a kind whose law exists for each plant type rather than for any corner model
    /// (the LQ laws).
    pub(crate) fn car_plant(&self, car: QuarterCar) -> CarPlant {
        let act = self.scn.vehicle.actuator;
        if act == CornerActuator::IDEAL {
            CarPlant::Ideal(car)
        } else if act.lagged() {
            CarPlant::Lagged(Actuated::new(car, act))
        } else {
            CarPlant::Saturating(Actuated::new(car, act))
        }
    }

    /// The controller's nominal linear quarter car (its model of the plant; a copy of the
    /// vehicle for a kind without one).
    fn nominal_quarter_car(&self) -> QuarterCar {
        QuarterCar {
            p: self.scn.controller.nominal.car,
        }
    }
}

/// The hydraulic quarter car of `scn`'s simulated vehicle.
pub(crate) fn hydraulic(scn: &Scenario) -> HydraulicQuarterCar {
    let v = &scn.vehicle;
    HydraulicQuarterCar {
        car: v.car,
        hyd: v.hyd,
    }
}

/// The controller's nominal hydraulic quarter car of `scn` (its model of the plant).
pub(crate) fn nominal_hydraulic(scn: &Scenario) -> HydraulicQuarterCar {
    let n = &scn.controller.nominal;
    HydraulicQuarterCar {
        car: n.car,
        hyd: n.hyd,
    }
}

/// A run of a multi-corner model `P` (N states, C corners) behind the scenario's corner
/// actuators.
pub struct CornerRun<'a, 'r, 'h, const N: usize, const C: usize, P> {
    /// The validated scenario.
    pub scn: &'a Scenario,
    /// The simulated plant.
    pub plant: &'a P,
    /// The controller's model of the plant (nominal body, the same actuators).
    nominal: P,
    /// Where the wheels run (a preview sensor builds its own road from it).
    pub(crate) feet: &'a Footprint<C>,
    recorders: &'a mut [&'r mut dyn Recorder],
    hooks: &'a mut Hooks<'h>,
}

impl<'a, 'r, 'h, const N: usize, const C: usize, P> CornerRun<'a, 'r, 'h, N, C, P>
where
    P: MultiCorner<N, C>,
    [f64; C]: InputVector,
    [RoadSample; C]: Default + RoadValues,
{
    pub(super) fn new(
        scn: &'a Scenario,
        (plant, nominal): (&'a P, P),
        feet: &'a Footprint<C>,
        recorders: &'a mut [&'r mut dyn Recorder],
        hooks: &'a mut Hooks<'h>,
    ) -> Self {
        Self {
            scn,
            plant,
            nominal,
            feet,
            recorders,
            hooks,
        }
    }

    /// The error for a kind that cannot drive this model.
    pub fn unsupported(&self, kind: &'static str) -> Error {
        unsupported(kind, self.scn.vehicle.model)
    }

    /// Runs `law` on the plant over the scenario's road.
    pub fn simulate<L: Controller<N, P>>(self, law: &mut L) -> Result<MetricSet, Error> {
        let road = self.feet.road(&self.scn.road);
        let cfg = &self.scn.config;
        simulate(cfg, self.plant, law, road, self.recorders, self.hooks)
    }

    /// Runs the law that `build` makes from the controller's model of the plant.
    pub fn simulate_with<L: Controller<N, P>>(
        self,
        build: impl FnOnce(P) -> L,
    ) -> Result<MetricSet, Error> {
        self.try_simulate_with(|nominal| Ok(build(nominal)))
    }

    /// Runs the corner law `build` makes from the controller's model of the plant; the kind
    /// `kind` cannot drive the model when it makes none.
    pub(crate) fn simulate_corner_law<L: Controller<N, P>>(
        self,
        kind: &'static str,
        build: impl FnOnce(P) -> Option<L>,
    ) -> Result<MetricSet, Error> {
        let model = self.scn.vehicle.model;
        self.try_simulate_with(|nominal| build(nominal).ok_or_else(|| unsupported(kind, model)))
    }

    /// Runs the law `build` makes from the controller's model of the plant, or its error.
    fn try_simulate_with<L: Controller<N, P>>(
        self,
        build: impl FnOnce(P) -> Result<L, Error>,
    ) -> Result<MetricSet, Error> {
        let Self {
            scn,
            plant,
            nominal,
            feet,
            recorders,
            hooks,
        } = self;
        let mut law = build(nominal)?;
        let road = feet.road(&scn.road);
        simulate(&scn.config, plant, &mut law, road, recorders, hooks)
    }
}

/// A design that failed although the parser designed it first (so this is not reached from a
/// validated scenario).
pub(crate) fn design_failed(what: &'static str) -> Error {
    Error::Simulation(SimError::Controller { time: 0.0, what })
}
