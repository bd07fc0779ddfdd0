//! `[road] kind = "sine"`: z_r = a sin 2πf(t − start) from `start`, flat before
//! ([`crate::road::Sine`]).

use super::{RoadKind, RoadSpec};
use crate::road::Sine;
use crate::scenario::keys::{Default, Key, key, pos, real};
use crate::scenario::reader::Table;
use crate::scenario::{ScenarioError, Vehicle};

/// The road kind.
pub(super) const KIND: RoadKind = RoadKind {
    name: "sine",
    doc: "z_r = a sin 2πf(t − start)",
    keys: KEYS,
    parse,
};

/// `[road] kind = "sine"`.
pub const KEYS: &[Key] = &[
    real(
        "amplitude",
        "m",
        0.0,
        1.0,
        Default::Required,
        "sine amplitude (z_r = a sin 2πf(t − start))",
    ),
    pos("frequency", "Hz", 1e3, Default::Required, "frequency"),
    real(
        "start",
        "s",
        0.0,
        1e6,
        Default::Real(0.0),
        "start time (flat before)",
    ),
];

fn parse(t: &mut Table<'_, '_>, _: &Vehicle) -> Result<RoadSpec, ScenarioError> {
    Ok(RoadSpec::Sine(Sine {
        amplitude: t.real_req(key!(KEYS, "amplitude"))?,
        frequency: t.real_req(key!(KEYS, "frequency"))?,
        start: t.real_req(key!(KEYS, "start"))?,
    }))
}
