//! Scenario side of the multi-corner models (IFAC 2008): their presets, parameters and corner
//! actuators.

use super::keys::{self, key};
use super::reader::Table;
use super::{Model, ScenarioError};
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

    /// The model these are parameters of.
    pub fn model(&self) -> Model {
        match self {
            BodyParams::Full(_) => Model::FullCar,
            BodyParams::Half(_) => Model::HalfCar,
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
