//! `[road] kind = "profile"`: a measured road, read from its file by `scenario/road_profile/`.

use super::{RoadKind, RoadSpec};
use crate::scenario::keys::{Default, Key, Kind, pos, real};
use crate::scenario::reader::Table;
use crate::scenario::{ScenarioError, Vehicle, road_profile};

/// The road kind.
pub(super) const KIND: RoadKind = RoadKind {
    name: "profile",
    doc: "measured road from a CSV or OpenCRG text file, linearly interpolated, driven at speed",
    keys: KEYS,
    parse,
};

/// `[road] kind = "profile"`: a measured road (`scenario/road_profile/`).
pub const KEYS: &[Key] = &[
    Key {
        name: "file",
        unit: "",
        kind: Kind::Text,
        default: Default::Required,
        doc: "measured profile: a CSV file (header distance,height or distance,left,right; m) or an OpenCRG text file (.crg), relative to the scenario file",
    },
    pos(
        "speed",
        "m/s",
        200.0,
        Default::Required,
        "vehicle speed along the profile (rear axle one wheelbase behind)",
    ),
    real(
        "start",
        "m",
        -1e9,
        1e9,
        Default::Optional,
        "distance under the front wheels at t = 0 (default: the profile's first distance)",
    ),
    real(
        "offset",
        "m",
        -100.0,
        100.0,
        Default::Real(0.0),
        "OpenCRG only: lateral position v of the wheel track (one-track models) or of the full car's CG (left wheels at offset + d, right at offset − c), positive left of the reference line",
    ),
];

fn parse(t: &mut Table<'_, '_>, vehicle: &Vehicle) -> Result<RoadSpec, ScenarioError> {
    Ok(RoadSpec::Profile(road_profile::parse(t, vehicle)?))
}
