//! Scenario side of the multi-corner models (IFAC 2008): their presets and parameter keys, the
//! `axle-bumps` road and the `backstepping` controller keys.

use super::keys::{self, key};
use super::reader::Table;
use super::{Model, RoadSpec, ScenarioError, Tracks};
use crate::plant::full_car::{IFAC_2008, PASSENGER_CAR_FULL};
use crate::plant::half_car::{IFAC_2008_HALF, PASSENGER_CAR_HALF};
use crate::plant::{CornerActuator, CornerParams, FullCarParams, HalfCarParams};

/// Parameters of a multi-corner model (preset with the `[vehicle]` overrides).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BodyParams {
    /// `model = "full-car"`.
    Full(FullCarParams),
    /// `model = "half-car"`.
    Half(HalfCarParams),
}

/// A preset of a multi-corner model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPreset {
    /// Name used in scenarios.
    pub name: &'static str,
    /// Where the numbers come from.
    pub source: &'static str,
    /// The values.
    pub params: BodyParams,
}

/// Presets of the multi-corner models.
pub const BODY_PRESETS: &[BodyPreset] = &[
    BodyPreset {
        name: "ifac-2008",
        source: "IFAC 2008 full vehicle, Table 1 as printed (c = 1 m, d = 2 m)",
        params: BodyParams::Full(IFAC_2008),
    },
    BodyPreset {
        name: "ifac-2008-half",
        source: "pitch-plane half of ifac-2008: half its body mass and pitch inertia, one Table 1 corner per axle (our choice)",
        params: BodyParams::Half(IFAC_2008_HALF),
    },
    BodyPreset {
        name: "passenger-car-full",
        source: "four MathWorks passenger-car corners (preset passenger-car), wheelbase 2.7 m, track 1.5 m, pitch dynamic index 1, roll radius of gyration of CJME 34 (2021) Table 4 (our construction)",
        params: BodyParams::Full(PASSENGER_CAR_FULL),
    },
    BodyPreset {
        name: "passenger-car-half",
        source: "pitch-plane half of passenger-car-full: half its body mass and pitch inertia, one passenger-car corner per axle",
        params: BodyParams::Half(PASSENGER_CAR_HALF),
    },
];

impl BodyParams {
    /// Values in the order of the model's key list ([`keys::FULL_CAR_PARAMS`] or
    /// [`keys::HALF_CAR_PARAMS`]).
    pub fn values(&self) -> Vec<f64> {
        match self {
            BodyParams::Full(p) => vec![
                p.ms, p.i_pitch, p.i_roll, p.front.mu, p.rear.mu, p.front.ks, p.rear.ks,
                p.front.bs, p.rear.bs, p.front.kt, p.rear.kt, p.a, p.b, p.c, p.d,
            ],
            BodyParams::Half(p) => vec![
                p.ms, p.i_pitch, p.front.mu, p.rear.mu, p.front.ks, p.rear.ks, p.front.bs,
                p.rear.bs, p.front.kt, p.rear.kt, p.a, p.b,
            ],
        }
    }

    /// The key list of this model's parameters.
    pub fn keys(&self) -> &'static [keys::Key] {
        match self {
            BodyParams::Full(_) => keys::FULL_CAR_PARAMS,
            BodyParams::Half(_) => keys::HALF_CAR_PARAMS,
        }
    }

    fn with_values(&self, v: &[f64]) -> Self {
        let corner = |mu, ks, bs, kt| CornerParams {
            mu,
            ks,
            bs,
            kt,
            suspension: crate::plant::Suspension::LINEAR,
        };
        match self {
            BodyParams::Full(_) => BodyParams::Full(FullCarParams {
                ms: v[0],
                i_pitch: v[1],
                i_roll: v[2],
                front: corner(v[3], v[5], v[7], v[9]),
                rear: corner(v[4], v[6], v[8], v[10]),
                a: v[11],
                b: v[12],
                c: v[13],
                d: v[14],
            }),
            BodyParams::Half(_) => BodyParams::Half(HalfCarParams {
                ms: v[0],
                i_pitch: v[1],
                front: corner(v[2], v[4], v[6], v[8]),
                rear: corner(v[3], v[5], v[7], v[9]),
                a: v[10],
                b: v[11],
            }),
        }
    }

    /// Wheelbase a + b, m.
    pub fn wheelbase(&self) -> f64 {
        match self {
            BodyParams::Full(p) => p.a + p.b,
            BodyParams::Half(p) => p.a + p.b,
        }
    }
}

/// The model's default preset.
pub(super) fn default_preset(model: Model) -> &'static str {
    match model {
        Model::FullCar => "ifac-2008",
        Model::HalfCar => "ifac-2008-half",
        _ => "alleyne-hedrick",
    }
}

fn preset_fits(model: Model, preset: &str) -> bool {
    match (model, BODY_PRESETS.iter().find(|p| p.name == preset)) {
        (Model::FullCar, Some(p)) => matches!(p.params, BodyParams::Full(_)),
        (Model::HalfCar, Some(p)) => matches!(p.params, BodyParams::Half(_)),
        (Model::FullCar | Model::HalfCar, None) => false,
        (_, b) => b.is_none(),
    }
}

/// Whether `preset` belongs to `model`; otherwise the error names the presets that do.
pub(super) fn check_preset(
    t: &Table<'_, '_>,
    model: Model,
    preset: &str,
) -> Result<(), ScenarioError> {
    if preset_fits(model, preset) {
        return Ok(());
    }
    let valid: Vec<&str> = keys::PRESET_NAMES
        .iter()
        .copied()
        .filter(|n| preset_fits(model, n))
        .collect();
    Err(t.error(
        "preset",
        format!(
            "preset \"{preset}\" is not a parameter set of model \"{}\" (its presets: {})",
            model.name(),
            super::reader::quoted(&valid)
        ),
        None,
    ))
}

/// The preset `preset` of a multi-corner `model` with the parameter overrides of table `t`;
/// the parameter keys of the other multi-corner model are rejected by the table's key check.
pub(super) fn read_body(t: &mut Table<'_, '_>, preset: &str) -> Result<BodyParams, ScenarioError> {
    let p = BODY_PRESETS
        .iter()
        .find(|p| p.name == preset)
        .expect("check_preset accepted it")
        .params;
    let mut v = p.values();
    for (slot, key) in v.iter_mut().zip(p.keys()) {
        *slot = t.real(key, Some(*slot))?.unwrap_or(*slot);
    }
    Ok(p.with_values(&v))
}

/// The corner actuator dynamics ([`keys::CORNER_ACTUATOR`]); a rate limit needs a lag, since it
/// acts on the lag's force state.
pub(super) fn read_actuator(t: &mut Table<'_, '_>) -> Result<CornerActuator, ScenarioError> {
    let tau = t.real_req(key!(keys::CORNER_ACTUATOR, "actuator_tau"))?;
    let force_max = t.real(key!(keys::CORNER_ACTUATOR, "actuator_force_max"), None)?;
    let rate_max = t.real(key!(keys::CORNER_ACTUATOR, "actuator_rate_max"), None)?;
    if rate_max.is_some() && tau == 0.0 {
        return Err(t.error(
            "actuator_rate_max",
            "a rate limit acts on the lagged actuator force: it needs actuator_tau > 0".into(),
            Some("set actuator_tau (s), e.g. the actuator's time constant".into()),
        ));
    }
    Ok(CornerActuator {
        tau,
        force_max: force_max.unwrap_or(f64::INFINITY),
        rate_max: rate_max.unwrap_or(f64::INFINITY),
    })
}

/// Explicit per-axle bumps (IFAC 2008): z_r = μ (1 − cos 2π(t − t₀)/D) for t₀ ≤ t ≤ t₀ + D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleBumps {
    /// μ, m (peak 2μ).
    pub amplitude: f64,
    /// D, s.
    pub duration: f64,
    /// t₀ of the front wheels, s.
    pub front_start: f64,
    /// t₀ of the rear wheels, s.
    pub rear_start: f64,
}

/// `[road] kind = "axle-bumps"`.
pub(super) fn parse_axle_bumps(t: &mut Table<'_, '_>) -> Result<AxleBumps, ScenarioError> {
    Ok(AxleBumps {
        amplitude: t.real_req(key!(keys::ROAD_AXLE_BUMPS, "amplitude"))?,
        duration: t.real_req(key!(keys::ROAD_AXLE_BUMPS, "duration"))?,
        front_start: t.real_req(key!(keys::ROAD_AXLE_BUMPS, "front_start"))?,
        rear_start: t.real_req(key!(keys::ROAD_AXLE_BUMPS, "rear_start"))?,
    })
}

/// `[road] kind = "bump"` on a multi-corner model: the same 1 − cos bump under the front
/// wheels at `start` and under the rear wheels one wheelbase later, at start + (a + b) / speed,
/// as the axle bumps of amplitude μ = height / 2 (exact: halving is a change of exponent) that
/// [`AxleBumps::bump`](crate::scenario::AxleBumps) turns back into the height.
pub(super) fn axle_bumps(
    t: &Table<'_, '_>,
    bump: crate::road::Bump,
    speed: Option<f64>,
    body: &BodyParams,
) -> Result<AxleBumps, ScenarioError> {
    let Some(speed) = speed else {
        return Err(t.error(
            "duration",
            "on a multi-corner model a bump needs `length` (m) and `speed` (m/s): the rear axle reaches it one wheelbase later, wheelbase / speed".into(),
            Some("give `length` and `speed` instead of `duration`, or use kind = \"axle-bumps\" with the start times by hand".into()),
        ));
    };
    Ok(AxleBumps {
        amplitude: 0.5 * bump.height,
        duration: bump.duration,
        front_start: bump.start,
        rear_start: bump.start + body.wheelbase() / speed,
    })
}

/// Which roads a model can drive on: `axle-bumps` needs several axles; a multi-corner model
/// needs a road that says what each wheel sees (`axle-bumps`, or `iso8608` whose speed delays
/// the rear axle).
pub(super) fn check_road(
    t: &Table<'_, '_>,
    road: &RoadSpec,
    model: Model,
) -> Result<(), ScenarioError> {
    if let RoadSpec::Iso8608 { tracks, .. } = road
        && *tracks != Tracks::Identical
        && model != Model::FullCar
    {
        return Err(t.error(
            "tracks",
            format!(
                "model \"{}\" runs on one track: `tracks` needs model \"full-car\"",
                model.name()
            ),
            Some("remove `tracks`".into()),
        ));
    }
    let multi = matches!(model, Model::FullCar | Model::HalfCar);
    let ok = match road {
        RoadSpec::AxleBumps(_) => multi,
        RoadSpec::Flat | RoadSpec::Iso8608 { .. } | RoadSpec::Profile(_) => true,
        RoadSpec::Sine(_) | RoadSpec::Bump(_) => !multi,
    };
    if ok {
        return Ok(());
    }
    let message = if multi {
        format!(
            "model \"{}\" needs a road for every wheel: kind \"bump\", \"iso8608\" or \"profile\" (rear axle delayed by wheelbase / speed), \"axle-bumps\" or \"flat\"",
            model.name()
        )
    } else {
        format!(
            "road kind \"axle-bumps\" needs a multi-corner model ({}), not \"{}\"",
            super::reader::quoted(keys::MULTI_CORNER_MODELS),
            model.name()
        )
    };
    Err(t.error("kind", message, None))
}
