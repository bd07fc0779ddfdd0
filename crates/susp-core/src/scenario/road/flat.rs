//! `[road] kind = "flat"`: no road input (z_r = 0), no keys.

use super::{RoadKind, RoadSpec};
use crate::scenario::reader::Table;
use crate::scenario::{ScenarioError, Vehicle};

/// The road kind.
pub(super) const KIND: RoadKind = RoadKind {
    name: "flat",
    doc: "no road input",
    keys: &[],
    parse,
};

fn parse(_: &mut Table<'_, '_>, _: &Vehicle) -> Result<RoadSpec, ScenarioError> {
    Ok(RoadSpec::Flat)
}
