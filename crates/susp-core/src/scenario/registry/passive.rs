//! `kind = "passive"`: no actuator force, on every model.

use super::{Law, ParseCx};
use crate::control::Passive;
use crate::engine::lanes::{self, LANES, LaneResults};
use crate::engine::{CornerRun, Error, Hooks, OnQuarterCar, QuarterRun, RoadValues};
use crate::linear::{CornerLinear, LinearError, LinearModel, QuarterLinear};
use crate::metrics::MetricSet;
use crate::plant::{CornerActuator, CornerModel, MultiCorner, Plant, QuarterCar, RoadSample};
use crate::scenario::MODEL_NAMES;
use crate::scenario::keys::ControllerInfo;
use crate::scenario::reader::Table;
use crate::scenario::{Scenario, ScenarioError};
use crate::signal::InputVector;

/// `kind = "passive"` (no keys).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassiveSpec;

impl OnQuarterCar for PassiveSpec {
    fn run_on_car<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
        _: P,
    ) -> Result<MetricSet, Error>
    where
        P: CornerModel<N, 1> + Plant<N, Road = RoadSample>,
    {
        run.simulate(plant, &mut Passive)
    }
}

impl Law for PassiveSpec {
    const KINDS: &'static [ControllerInfo] = &[ControllerInfo {
        name: "passive",
        doc: "no actuator force (on the hydraulic model the actuator is removed)",
        models: MODEL_NAMES,
        keys: &[],
        nominal: false,
    }];

    fn parse(_: &str, _: &mut Table<'_, '_>, _: &ParseCx<'_>) -> Result<Self, ScenarioError> {
        Ok(Self)
    }

    /// Spring and damper only: a hydraulic cylinder with a closed valve would still be a stiff
    /// spring, so every quarter-car model runs as the linear car without its actuator (behind
    /// the scenario's corner actuator, commanded to zero, as on the multi-corner models).
    fn quarter(&self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        run.on_quarter_car(&mut PassiveSpec)
    }

    fn corners<const N: usize, const C: usize, P>(
        &self,
        run: CornerRun<'_, '_, '_, N, C, P>,
    ) -> Result<MetricSet, Error>
    where
        P: MultiCorner<N, C>,
        [f64; C]: InputVector,
        [RoadSample; C]: Default + RoadValues,
    {
        run.simulate(&mut Passive)
    }

    /// Side by side on the linear car (a group of equal corner actuators, `lanes.rs`): the
    /// ideal one only, the others run alone on their actuated car.
    fn lanes(&self, scns: &[Scenario; LANES], hooks: &mut Hooks<'_>) -> Option<LaneResults> {
        if scns[0].vehicle.actuator != CornerActuator::IDEAL {
            return None;
        }
        lanes::group(
            scns,
            |s| QuarterCar { p: s.vehicle.car },
            |_| Some(Passive),
            hooks,
        )
    }

    /// The linear car without actuator, as it runs.
    fn linear_quarter(&self, lin: &QuarterLinear) -> Option<Result<LinearModel, LinearError>> {
        Some(Ok(lin.car_model().with_law("passive")))
    }

    fn linear_corners<const N: usize, const C: usize, P>(
        &self,
        lin: &CornerLinear<'_, N, C, P>,
    ) -> Option<Result<LinearModel, LinearError>>
    where
        P: MultiCorner<N, C> + Copy,
        [f64; C]: InputVector,
        [RoadSample; C]: core::default::Default,
    {
        Some(Ok(lin.plant_model().with_law("passive")))
    }
}
