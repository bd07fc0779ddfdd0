//! `kind = "open-loop"`: a command waveform applied to every plant input, on every model.

use super::{Law, ParseCx};
use crate::control::{OpenLoop, Waveform};
use crate::engine::lanes::{self, LANES, LaneResults};
use crate::engine::{CornerRun, Error, Hooks, OnQuarterPlant, QuarterRun, RoadValues};
use crate::linear::{CornerLinear, LinearError, LinearModel, QuarterLinear};
use crate::metrics::MetricSet;
use crate::plant::{MultiCorner, Plant, RoadSample};
use crate::scenario::MODEL_NAMES;
use crate::scenario::keys::{ControllerInfo, Default, Key, choice, key, pos, real};
use crate::scenario::reader::Table;
use crate::scenario::{Model, Scenario, ScenarioError};
use crate::signal::InputVector;

/// Open-loop waveforms.
pub const WAVEFORMS: &[&str] = &["constant", "sine", "step"];
/// `kind = "open-loop"`.
pub const CTRL_OPEN_LOOP: &[Key] = &[
    choice("waveform", WAVEFORMS, Default::Required, "command shape"),
    real(
        "amplitude",
        "input unit",
        -1e9,
        1e9,
        Default::Real(0.0),
        "amplitude (N for a force, m for a valve command)",
    ),
    real(
        "offset",
        "input unit",
        -1e9,
        1e9,
        Default::Real(0.0),
        "offset added to the waveform",
    ),
    pos("frequency", "Hz", 1e4, Default::Real(1.0), "sine frequency"),
    real(
        "start",
        "s",
        0.0,
        1e6,
        Default::Real(0.0),
        "start of the step or sine",
    ),
];

/// `kind = "open-loop"`: the waveform and whether it is sampled (`[controller] rate`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpenLoopSpec {
    /// Shape.
    pub waveform: Waveform,
    /// Amplitude, input unit.
    pub amplitude: f64,
    /// Offset, input unit.
    pub offset: f64,
    /// Hz.
    pub frequency: f64,
    /// s.
    pub start: f64,
    /// Held between controller samples (a `rate` is given) rather than evaluated every step.
    pub sampled: bool,
}

impl OpenLoopSpec {
    /// The generator for a plant whose input is `I`.
    fn law<I: InputVector>(&self) -> OpenLoop<I> {
        OpenLoop::new(
            self.waveform,
            self.amplitude,
            self.offset,
            self.frequency,
            self.start,
            self.sampled,
        )
    }
}

/// The waveform on the model's own plant (the linear car behind its corner actuator, or an
/// actuator model's valve).
impl OnQuarterPlant for &OpenLoopSpec {
    fn run_on<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
    ) -> Result<MetricSet, Error>
    where
        P: Plant<N, Road = RoadSample> + Copy,
    {
        run.simulate(plant, &mut self.law())
    }
}

impl Law for OpenLoopSpec {
    const KINDS: &'static [ControllerInfo] = &[ControllerInfo {
        name: "open-loop",
        doc: "open-loop command waveform applied to every plant input",
        models: MODEL_NAMES,
        keys: CTRL_OPEN_LOOP,
        nominal: false,
    }];

    fn parse(_: &str, t: &mut Table<'_, '_>, cx: &ParseCx<'_>) -> Result<Self, ScenarioError> {
        let waveform = match t
            .choice(key!(CTRL_OPEN_LOOP, "waveform"))?
            .unwrap_or("constant")
        {
            "sine" => Waveform::Sine,
            "step" => Waveform::Step,
            _ => Waveform::Constant,
        };
        Ok(Self {
            waveform,
            amplitude: t.real_req(key!(CTRL_OPEN_LOOP, "amplitude"))?,
            offset: t.real_req(key!(CTRL_OPEN_LOOP, "offset"))?,
            frequency: t.real_req(key!(CTRL_OPEN_LOOP, "frequency"))?,
            start: t.real_req(key!(CTRL_OPEN_LOOP, "start"))?,
            sampled: cx.rate.is_some(),
        })
    }

    fn quarter(&self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        run.on_model_plant(&mut &*self)
    }

    fn corners<const N: usize, const C: usize, P>(
        &self,
        run: CornerRun<'_, '_, '_, N, C, P>,
    ) -> Result<MetricSet, Error>
    where
        P: MultiCorner<N, C>,
        [f64; C]: InputVector,
        [RoadSample; C]: core::default::Default + RoadValues,
    {
        run.simulate(&mut self.law())
    }

    /// Side by side on the hydraulic car (the open-loop valve studies); one command serves all.
    fn lanes(&self, scns: &[Scenario; LANES], hooks: &mut Hooks<'_>) -> Option<LaneResults> {
        if scns[0].vehicle.model != Model::Hydraulic {
            return None;
        }
        lanes::group(scns, crate::engine::hydraulic, |_| Some(self.law()), hooks)
    }

    /// The `[vehicle]` plant with its command as the input.
    fn linear_quarter(&self, lin: &QuarterLinear) -> Option<Result<LinearModel, LinearError>> {
        Some(Ok(lin.vehicle.clone().with_law("open-loop")))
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
        Some(Ok(lin.plant_model().with_law("open-loop")))
    }
}
