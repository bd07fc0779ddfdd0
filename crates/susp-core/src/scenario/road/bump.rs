//! `[road] kind = "bump"`: one 1 − cos bump ([`crate::road::Bump`]); on a multi-corner model
//! the same bump under the front and then the rear axle, as [`AxleBumps`].

use super::{AxleBumps, RoadKind, RoadSpec};
use crate::road::Bump;
use crate::scenario::keys::{Default, Key, key, pos, real};
use crate::scenario::reader::Table;
use crate::scenario::{BodyParams, ScenarioError, Vehicle};

/// The road kind.
pub(super) const KIND: RoadKind = RoadKind {
    name: "bump",
    doc: "1 − cos bump",
    keys: KEYS,
    parse,
};

/// `[road] kind = "bump"`.
pub const KEYS: &[Key] = &[
    real(
        "height",
        "m",
        -1.0,
        1.0,
        Default::Required,
        "peak height of the 1 − cos bump",
    ),
    pos(
        "duration",
        "s",
        1e3,
        Default::Optional,
        "time over the bump (or give length and speed)",
    ),
    pos(
        "length",
        "m",
        1e3,
        Default::Optional,
        "bump length along the road (with speed)",
    ),
    pos(
        "speed",
        "m/s",
        200.0,
        Default::Optional,
        "vehicle speed (with length); on a full or half car it also delays the rear axle by wheelbase / speed",
    ),
    real(
        "start",
        "s",
        0.0,
        1e6,
        Default::Real(0.0),
        "time the wheel reaches the bump",
    ),
];

fn parse(t: &mut Table<'_, '_>, vehicle: &Vehicle) -> Result<RoadSpec, ScenarioError> {
    let height = t.real_req(key!(KEYS, "height"))?;
    let duration = t.real(key!(KEYS, "duration"), None)?;
    let length = t.real(key!(KEYS, "length"), None)?;
    let speed = t.real(key!(KEYS, "speed"), None)?;
    let start = t.real_req(key!(KEYS, "start"))?;
    let duration = match (duration, length, speed) {
        (Some(d), None, None) => d,
        (None, Some(l), Some(v)) => l / v,
        (Some(_), _, _) => {
            return Err(t.error(
                "duration",
                "give either `duration` or `length` with `speed`, not both".into(),
                None,
            ));
        }
        (None, Some(_), None) => {
            return Err(t.error(
                "length",
                "`length` needs `speed` (m/s) to give the bump's duration".into(),
                None,
            ));
        }
        (None, None, _) => {
            return Err(t.error(
                "duration",
                "a bump needs `duration` (s), or `length` (m) and `speed` (m/s)".into(),
                None,
            ));
        }
    };
    let bump = Bump {
        height,
        duration,
        start,
    };
    Ok(match &vehicle.body {
        Some(body) => RoadSpec::AxleBumps(axle_bumps(t, bump, speed, body)?),
        None => RoadSpec::Bump(bump),
    })
}

/// `[road] kind = "bump"` on a multi-corner model: the same 1 − cos bump under the front
/// wheels at `start` and under the rear wheels one wheelbase later, at start + (a + b) / speed,
/// as the axle bumps of amplitude μ = height / 2 (exact: halving is a change of exponent) that
/// [`AxleBumps::bump`] turns back into the height.
fn axle_bumps(
    t: &Table<'_, '_>,
    bump: Bump,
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
