//! The `[road]` table: one file a road kind — its keys, its doc and its parser, a
//! [`RoadKind`] — and the one list [`ROADS`] from which the `kind` key's choices
//! ([`ROAD_KINDS`]), the known-key set, the parser's dispatch and the `susp list` catalogue
//! derive. Adding a road: the road itself in `road/`, its file here with a [`RoadSpec`]
//! variant and one line in [`ROADS`], the `RoadSpec` arms the compiler then asks for
//! (`build_road` in `engine/mod.rs`, `check` below, the accuracy rule in `numerics.rs`) and
//! its `corner_road` arm in `engine/multi_corner.rs` if the multi-corner models drive it, its
//! tests.

mod axle_bumps;
mod bump;
mod flat;
mod iso8608;
pub(super) mod profile;
mod sine;

pub use axle_bumps::AxleBumps;
pub use iso8608::{IsoMethod, Tracks};

use super::keys::{self, Key, choice, key};
use super::reader::{Table, quoted};
use super::{Model, ProfileSpec, ScenarioError, Vehicle};
use crate::road::iso8608::Iso8608;
use crate::road::{Bump, Sine};

/// One `[road] kind`: what `susp list` shows of it and how the scenario reads it.
#[derive(Debug, Clone, Copy)]
pub struct RoadKind {
    /// `kind = "…"`.
    pub name: &'static str,
    /// What the road is (`susp list`).
    pub doc: &'static str,
    /// Its keys besides `kind`.
    pub keys: &'static [Key],
    /// Reads the kind's keys of `[road]` for the vehicle (a multi-corner model reads some
    /// kinds per axle).
    pub(crate) parse: fn(&mut Table<'_, '_>, &Vehicle) -> Result<RoadSpec, ScenarioError>,
}

/// Every road kind, in the order of the `kind` key's choices and of `susp list`.
pub const ROADS: &[RoadKind] = &[
    flat::KIND,
    sine::KIND,
    bump::KIND,
    iso8608::KIND,
    axle_bumps::KIND,
    profile::KIND,
];

/// Road kinds: the names of [`ROADS`], as the `kind` key's choices.
pub const ROAD_KINDS: &[&str] = &keys::names!(ROADS);

/// `[road]` kind key.
pub const ROAD: &[Key] = &[choice(
    "kind",
    ROAD_KINDS,
    keys::Default::Required,
    "road profile",
)];

/// `[road]`.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadSpec {
    /// Flat road.
    Flat,
    /// Sine.
    Sine(Sine),
    /// 1 − cos bump.
    Bump(Bump),
    /// Front and rear axle bumps (multi-corner models).
    AxleBumps(AxleBumps),
    /// ISO 8608 random road.
    Iso8608 {
        /// PSD and speed.
        spec: Iso8608,
        /// Generator.
        method: IsoMethod,
        /// Seed.
        seed: u64,
        /// Filtered-noise grid, m.
        dx: f64,
        /// How the right track of a full car relates to the left one.
        tracks: Tracks,
    },
    /// A measured road profile (CSV or OpenCRG file).
    Profile(ProfileSpec),
}

impl RoadSpec {
    /// Sets the seed of a random road (`[road] seed`); false, and nothing changes, for a road
    /// that draws nothing.
    pub fn set_seed(&mut self, new: u64) -> bool {
        match self {
            RoadSpec::Iso8608 { seed, .. } => {
                *seed = new;
                true
            }
            _ => false,
        }
    }
}

/// Reads `[road]`: its `kind`, then that kind's keys; returns the road with its kind (whose
/// keys are the table's valid keys), checked against the vehicle's model ([`check`]).
pub(super) fn parse(
    t: &mut Table<'_, '_>,
    vehicle: &Vehicle,
) -> Result<(RoadSpec, &'static RoadKind), ScenarioError> {
    if !t.present() {
        return Err(t.src.error(
            &t.span(),
            "road",
            format!(
                "missing table [road] (needs `kind`, one of {})",
                quoted(ROAD_KINDS)
            ),
            None,
        ));
    }
    let name = t.choice(key!(ROAD, "kind"))?.unwrap_or("flat");
    let kind = ROADS
        .iter()
        .find(|r| r.name == name)
        .expect("the `kind` key's choices are the names of ROADS");
    let road = (kind.parse)(t, vehicle)?;
    check(t, &road, vehicle.model)?;
    Ok((road, kind))
}

/// Which roads a model can drive on: `axle-bumps` needs several axles; a multi-corner model
/// needs a road that says what each wheel sees (`axle-bumps`, or `iso8608` whose speed delays
/// the rear axle).
pub(super) fn check(t: &Table<'_, '_>, road: &RoadSpec, model: Model) -> Result<(), ScenarioError> {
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
    let multi = model.multi_corner();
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
            quoted(super::model::MULTI_CORNER_MODELS),
            model.name()
        )
    };
    Err(t.error("kind", message, None))
}
