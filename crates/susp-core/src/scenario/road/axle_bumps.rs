//! `[road] kind = "axle-bumps"` (multi-corner models, IFAC 2008): a 1 − cos bump under both
//! front wheels, then one under both rear wheels, at start times given by hand.

use super::{RoadKind, RoadSpec};
use crate::scenario::keys::{Default, Key, key, pos, real};
use crate::scenario::reader::Table;
use crate::scenario::{ScenarioError, Vehicle};

/// The road kind.
pub(super) const KIND: RoadKind = RoadKind {
    name: "axle-bumps",
    doc: "1 − cos bumps under the front and then the rear axle (multi-corner models)",
    keys: KEYS,
    parse,
};

/// `[road] kind = "axle-bumps"` (multi-corner models): z_r = μ (1 − cos 2π(t − t₀)/D) under
/// both front wheels from `front_start` and both rear wheels from `rear_start` (IFAC 2008).
pub const KEYS: &[Key] = &[
    real(
        "amplitude",
        "m",
        -1.0,
        1.0,
        Default::Required,
        "μ: half the bump height (peak 2μ)",
    ),
    pos(
        "duration",
        "s",
        1e3,
        Default::Real(0.25),
        "time over each bump D",
    ),
    real(
        "front_start",
        "s",
        0.0,
        1e6,
        Default::Real(0.5),
        "time the front wheels reach their bump",
    ),
    real(
        "rear_start",
        "s",
        0.0,
        1e6,
        Default::Real(3.0),
        "time the rear wheels reach their bump",
    ),
];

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

fn parse(t: &mut Table<'_, '_>, _: &Vehicle) -> Result<RoadSpec, ScenarioError> {
    Ok(RoadSpec::AxleBumps(AxleBumps {
        amplitude: t.real_req(key!(KEYS, "amplitude"))?,
        duration: t.real_req(key!(KEYS, "duration"))?,
        front_start: t.real_req(key!(KEYS, "front_start"))?,
        rear_start: t.real_req(key!(KEYS, "rear_start"))?,
    }))
}
