//! `kind = "hinf"`: H∞ control designed on the nominal vehicle at the controller rate while the
//! parser validates the weights; the engine runs the kept design.
//!
//! On the linear quarter car with the constant weights only, the design is that of
//! `control/lq/hinf.rs` (its generalised plant written out in relative coordinates). Any
//! weighting filter, `measurements`, the fast-valve quarter car (its force lag in the design
//! plant) and the half and full car (one design over every corner force) go through the
//! generalised plant of the linearised vehicle, `linear/hinf_plant.rs`, and run as
//! `control/lq/hinf_sampled.rs`.

use super::{Law, ParseCx};
use crate::control::lq::hinf::{Hinf, HinfLaw, HinfWeights};
use crate::control::lq::hinf_sampled::{HinfSampled, HinfSampledLaw};
use crate::engine::{CornerRun, Error, OnQuarterPlant, QuarterRun, RoadValues};
use crate::linear::hinf_plant::{
    HinfPlantError, HinfWeighting, Measurements, Weight, closed_loop, default_measurements, design,
};
use crate::linear::{CornerLinear, DynamicLaw, LinearError, LinearModel, QuarterLinear};
use crate::metrics::MetricSet;
use crate::plant::{
    Actuated, CornerActuator, ForceActuatorQuarterCar, FullCar, HalfCar, MultiCorner, Plant,
    QuarterCar, RoadSample, Wheels,
};
use crate::scenario::keys::{ControllerInfo, Default, Key, Kind, key, pos, real};
use crate::scenario::reader::Table;
use crate::scenario::{BodyParams, Model, ScenarioError, Vehicle};
use crate::signal::InputVector;

/// `kind = "hinf"` (weights and filters of the generalised plant, `linear/hinf_plant.rs`).
pub const CTRL_HINF: &[Key] = &[
    real(
        "w_accel",
        "s^2/m",
        0.0,
        1e6,
        Default::Real(1.0),
        "body acceleration weight w_a (comfort; in the band of accel_band when given)",
    ),
    real(
        "w_travel",
        "1/m",
        0.0,
        1e6,
        Default::Real(10.0),
        "suspension travel weight w_t",
    ),
    real(
        "w_tyre",
        "1/m",
        0.0,
        1e6,
        Default::Real(100.0),
        "tyre deflection weight w_d",
    ),
    real(
        "w_force",
        "1/N",
        0.0,
        1.0,
        Default::Real(1e-4),
        "actuator force weight w_f (below force_corner when given)",
    ),
    pos(
        "road",
        "m/s",
        1e3,
        Default::Real(1.0),
        "road velocity scale of the disturbance",
    ),
    pos(
        "noise_travel",
        "m",
        1.0,
        Default::Real(1e-3),
        "noise scale of a measured length (travel, deflection)",
    ),
    pos(
        "noise_accel",
        "m/s^2",
        1e3,
        Default::Real(0.1),
        "noise scale of a measured acceleration (m/s², or rad/s² for pitch and roll)",
    ),
    pos(
        "force_max",
        "N",
        1e7,
        Default::Real(1e4),
        "force limit (clamp; the fast-valve model's valve command is limited by the plant)",
    ),
    Key {
        name: "accel_band",
        unit: "Hz",
        kind: Kind::Pair,
        default: Default::Optional,
        doc: "[f_l, f_h]: comfort band of w_accel, W_a = w_a [ε + (1 − ε) (ω_l + ω_h) s / ((s + ω_l)(s + ω_h))] (default: constant w_a)",
    },
    real(
        "accel_floor",
        "",
        0.0,
        1.0,
        Default::Real(0.1),
        "ε: the comfort weight outside accel_band relative to w_accel",
    ),
    pos(
        "travel_bound",
        "m",
        10.0,
        Default::Optional,
        "travel bound: w_travel = 1/travel_bound (instead of w_travel)",
    ),
    pos(
        "tyre_bound",
        "m",
        10.0,
        Default::Optional,
        "tyre-deflection bound: w_tyre = 1/tyre_bound (instead of w_tyre)",
    ),
    pos(
        "force_corner",
        "Hz",
        1e4,
        Default::Optional,
        "actuator bandwidth: above it the force weight rises, W_f = w_f (1 + s/ω_c) / (1 + s/(ρ ω_c)) (default: constant w_f)",
    ),
    real(
        "force_hf_ratio",
        "",
        1.0,
        1e6,
        Default::Real(100.0),
        "ρ: the force weight far above force_corner relative to w_force",
    ),
    real(
        "w_command",
        "1/unit",
        0.0,
        1e12,
        Default::Real(0.0),
        "weight on the command itself, per its unit (N, or m of valve opening: needed on quarter-car-force-actuator)",
    ),
    pos(
        "road_corner",
        "Hz",
        1e4,
        Default::Optional,
        "road shaping: the road velocity low-passed at this corner, v' = ω_r (road w − v) (default: white, as ISO 8608)",
    ),
    pos(
        "noise_force",
        "N",
        1e6,
        Default::Real(10.0),
        "noise scale of a measured force",
    ),
    Key {
        name: "measurements",
        unit: "",
        kind: Kind::Text,
        default: Default::Optional,
        doc: "\"state\" (state feedback) or a list of the model's outputs, e.g. [\"susp_travel\", \"sprung_accel\"] (default: every travel and body acceleration)",
    },
];

/// Keys that the constant-weight quarter-car design of `control/lq/hinf.rs` does not read.
const FILTER_KEYS: usize = 8;

/// Models `kind = "hinf"` drives.
const HINF_MODELS: &[&str] = &[
    "quarter-car",
    "quarter-car-force-actuator",
    "full-car",
    "half-car",
];

/// `kind = "hinf"`: the sampled H∞ law designed from the weights (boxed: its matrices are the
/// largest design of the registry).
#[derive(Debug, Clone, PartialEq)]
pub enum HinfSpec {
    /// The linear quarter car, constant weights, travel and acceleration measured.
    Quarter(Box<HinfLaw>),
    /// Any model, filters and measurements.
    General(Box<HinfSampledLaw>),
}

impl Law for HinfSpec {
    const KINDS: &'static [ControllerInfo] = &[ControllerInfo {
        name: "hinf",
        doc: "H∞ control, γ-optimal (DGKF) for the weighted body acceleration, travel, tyre deflection and force over road velocity and sensor noise, with comfort, bandwidth and road-shaping filters; output feedback (travel and body acceleration, configurable) or state feedback; sampled at the rate",
        models: HINF_MODELS,
        keys: CTRL_HINF,
        nominal: true,
    }];

    /// Designed on the nominal vehicle at the controller rate.
    fn parse(_: &str, t: &mut Table<'_, '_>, cx: &ParseCx<'_>) -> Result<Self, ScenarioError> {
        let filtered = CTRL_HINF[FILTER_KEYS..].iter().any(|k| t.has(k.name));
        let w = HinfWeights {
            accel: t.real_req(key!(CTRL_HINF, "w_accel"))?,
            travel: bound(
                t,
                key!(CTRL_HINF, "w_travel"),
                key!(CTRL_HINF, "travel_bound"),
            )?,
            tyre: bound(t, key!(CTRL_HINF, "w_tyre"), key!(CTRL_HINF, "tyre_bound"))?,
            force: t.real_req(key!(CTRL_HINF, "w_force"))?,
            road: t.real_req(key!(CTRL_HINF, "road"))?,
            noise_travel: t.real_req(key!(CTRL_HINF, "noise_travel"))?,
            noise_accel: t.real_req(key!(CTRL_HINF, "noise_accel"))?,
        };
        let force_max = t.real_req(key!(CTRL_HINF, "force_max"))?;
        // The constant-weight law is the linear car's; behind a non-ideal corner actuator the
        // general design linearises the actuated car.
        let ideal = cx.vehicle.actuator == CornerActuator::IDEAL;
        if !filtered && ideal && cx.nominal.model == Model::QuarterCar {
            let law = HinfLaw::new(&cx.nominal.car, &w, 1.0 / cx.rate_hz(), force_max).map_err(|e| {
                t.error(
                    "w_force",
                    format!("the H∞ design failed: {e}"),
                    Some("w_accel > 0 or w_force > 0 keeps D12 of full rank; the weights must make the car's modes visible".into()),
                )
            })?;
            return Ok(Self::Quarter(Box::new(law)));
        }
        let weighting = weighting(t, &w)?;
        let model = nominal_model(cx.nominal, cx.vehicle.actuator);
        let meas =
            measurements(t)?.unwrap_or_else(|| Measurements::Outputs(default_measurements(&model)));
        // The fast-valve model's valve command is clamped by the plant itself.
        let limit = if cx.nominal.model == Model::ForceActuator {
            f64::INFINITY
        } else {
            force_max
        };
        let (law, _) = design(&model, &weighting, &meas, cx.period(), limit)
            .map_err(|e| design_error(t, &e))?;
        Ok(Self::General(Box::new(law)))
    }

    fn quarter(&self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        match self {
            Self::Quarter(law) => {
                let car = run.quarter_car();
                run.simulate(&car, &mut Hinf::new(**law))
            }
            Self::General(law) => run.on_model_plant(&mut General(law)),
        }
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
        let Self::General(law) = self else {
            return Err(Error::Design("hinf"));
        };
        if !law.fits::<N, P>(run.plant) {
            return Err(Error::Design("hinf"));
        }
        run.simulate_with(|nominal| HinfSampled::new(law.as_ref().clone(), nominal))
    }

    fn linear_quarter(&self, lin: &QuarterLinear) -> Option<Result<LinearModel, LinearError>> {
        Some(match self {
            Self::Quarter(law) => quarter_loop(lin.car_model(), law),
            Self::General(law) => closed_loop(lin.vehicle.clone(), law),
        })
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
        Some(match self {
            Self::Quarter(_) => Err(LinearError::Design("hinf")),
            Self::General(law) => closed_loop(lin.plant_model(), law),
        })
    }
}

/// The general law on the quarter-car model's own plant (the fast-valve model, or the linear
/// car behind its corner actuator).
struct General<'a>(&'a HinfSampledLaw);

impl OnQuarterPlant for General<'_> {
    fn run_on<const N: usize, P>(
        &mut self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
    ) -> Result<MetricSet, Error>
    where
        P: Plant<N, Road = RoadSample> + Copy,
    {
        run.simulate(plant, &mut sampled(self.0, *plant)?)
    }
}

/// The constant-weight quarter-car law closing the linear car: it measures travel and body
/// acceleration, its own force removed.
fn quarter_loop(plant: LinearModel, law: &HinfLaw) -> Result<LinearModel, LinearError> {
    use nalgebra::DMatrix;
    let (measure_c, measure_d) = plant
        .measurement(&["susp_travel", "sprung_accel"])
        .ok_or(LinearError::Design("hinf"))?;
    let k = DynamicLaw {
        a: DMatrix::from_fn(4, 4, |i, j| law.ak[(i, j)]),
        b: DMatrix::from_fn(4, 2, |i, j| law.bk[(i, j)]),
        c: DMatrix::from_fn(1, 4, |_, j| law.ck[(0, j)]),
        d: DMatrix::zeros(1, 2),
        measure_c,
        measure_d,
    };
    Ok(plant.closed_dynamic("hinf", &k))
}

/// The general law's controller on `plant`.
fn sampled<const N: usize, P: Plant<N>>(
    law: &HinfSampledLaw,
    plant: P,
) -> Result<HinfSampled<P>, Error>
where
    P::Road: Wheels,
{
    if !law.fits::<N, P>(&plant) {
        return Err(Error::Design("hinf"));
    }
    Ok(HinfSampled::new(law.clone(), plant))
}

/// `weight` (1/m), or 1/`bound` when the bound is given instead (both: an error).
fn bound(t: &mut Table<'_, '_>, weight: &Key, bound: &Key) -> Result<f64, ScenarioError> {
    match t.real(bound, None)? {
        Some(_) if t.has(weight.name) => Err(t.error(
            bound.name,
            format!(
                "{} and {} both set the same weight",
                bound.name, weight.name
            ),
            Some(format!("give one: {} = 1/{}", weight.name, bound.name)),
        )),
        Some(b) => Ok(1.0 / b),
        None => t.real_req(weight),
    }
}

/// The filters of the keys (module doc of `linear/hinf_plant.rs`).
fn weighting(t: &mut Table<'_, '_>, w: &HinfWeights) -> Result<HinfWeighting, ScenarioError> {
    let floor = t.real_req(key!(CTRL_HINF, "accel_floor"))?;
    let accel = match t.pair(key!(CTRL_HINF, "accel_band"))? {
        Some((lo, _)) if lo <= 0.0 => {
            return Err(t.error(
                "accel_band",
                format!("the comfort band must start above 0 Hz, not at {lo}"),
                Some("e.g. accel_band = [1.0, 8.0]".into()),
            ));
        }
        Some((lo, hi)) => Weight::comfort(w.accel, lo, hi, floor),
        None => Weight::constant(w.accel),
    };
    let ratio = t.real_req(key!(CTRL_HINF, "force_hf_ratio"))?;
    let force = match t.real(key!(CTRL_HINF, "force_corner"), None)? {
        Some(fc) => Weight::rising(w.force, fc, ratio),
        None => Weight::constant(w.force),
    };
    Ok(HinfWeighting {
        accel,
        travel: w.travel,
        tyre: w.tyre,
        force,
        command: t.real_req(key!(CTRL_HINF, "w_command"))?,
        road: w.road,
        road_corner: t.real(key!(CTRL_HINF, "road_corner"), None)?,
        noise_travel: w.noise_travel,
        noise_accel: w.noise_accel,
        noise_force: t.real_req(key!(CTRL_HINF, "noise_force"))?,
    })
}

/// `measurements`: "state" or a list of output names (checked against the model by the
/// design).
fn measurements(t: &mut Table<'_, '_>) -> Result<Option<Measurements>, ScenarioError> {
    let Some(v) = t.raw("measurements") else {
        return Ok(None);
    };
    let wrong = |t: &Table<'_, '_>| {
        t.error(
            "measurements",
            "measurements must be \"state\" or a non-empty list of output names".into(),
            Some("e.g. measurements = [\"susp_travel\", \"sprung_accel\"]".into()),
        )
    };
    let meas = if let Some(s) = v.get_ref().as_str() {
        if s != "state" {
            return Err(wrong(t));
        }
        t.out
            .insert("measurements".into(), toml::Value::String(s.into()));
        Measurements::State
    } else {
        let items = v
            .get_ref()
            .as_array()
            .filter(|a| !a.is_empty())
            .ok_or_else(|| wrong(t))?;
        let names = items
            .iter()
            .map(|i| i.get_ref().as_str().map(str::to_owned))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| wrong(t))?;
        t.out.insert(
            "measurements".into(),
            toml::Value::Array(names.iter().cloned().map(toml::Value::String).collect()),
        );
        Measurements::Outputs(names)
    };
    Ok(Some(meas))
}

/// A design error at the key that caused it.
fn design_error(t: &Table<'_, '_>, e: &HinfPlantError) -> ScenarioError {
    let (at, help) = match e {
        HinfPlantError::UnknownMeasurement { .. }
        | HinfPlantError::NoNoise { .. }
        | HinfPlantError::Repeated(_) => ("measurements", None),
        HinfPlantError::TooLarge(_) => (
            "accel_band",
            Some("each comfort band adds 2 states a body acceleration, force_corner 1 a force, road_corner 1 a wheel".into()),
        ),
        _ => (
            "w_force",
            Some("D12 of full rank needs a weight on every command: w_force (a force input) or w_command (the fast-valve model's valve command); D21 of full row rank needs noise on every measurement".into()),
        ),
    };
    t.error(at, format!("the H∞ design failed: {e}"), help)
}

/// The controller's model of the vehicle, linearised at rest (behind the corner actuators of
/// the simulated vehicle on the linear quarter car and a multi-corner body).
fn nominal_model(n: &Vehicle, act: CornerActuator) -> LinearModel {
    let name = n.model.name();
    match n.body {
        Some(BodyParams::Full(p)) => {
            let m = Actuated::new(FullCar::new(p), act);
            if act.lagged() {
                LinearModel::plant::<18, _>(&m, name)
            } else {
                LinearModel::plant::<14, _>(&m, name)
            }
        }
        Some(BodyParams::Half(p)) => {
            let m = Actuated::new(HalfCar::new(p), act);
            if act.lagged() {
                LinearModel::plant::<10, _>(&m, name)
            } else {
                LinearModel::plant::<8, _>(&m, name)
            }
        }
        None if n.model == Model::ForceActuator => LinearModel::plant(
            &ForceActuatorQuarterCar {
                car: n.car,
                hyd: n.hyd,
            },
            name,
        ),
        None if act == CornerActuator::IDEAL => LinearModel::plant(&QuarterCar { p: n.car }, name),
        None => {
            let m = Actuated::new(QuarterCar { p: n.car }, act);
            if act.lagged() {
                LinearModel::plant::<5, _>(&m, name)
            } else {
                LinearModel::plant::<4, _>(&m, name)
            }
        }
    }
}
