//! Reading the physical-limit keys of `[vehicle]` ([`keys::physics`]) into the simulated
//! plant's parameters.

use super::keys::{self, key};
use super::multi_corner::BodyParams;
use super::reader::Table;
use super::{ScenarioError, Vehicle};
use crate::plant::{HydraulicParams, Stops, Suspension, TyreContact, Valve};

/// The valve limits of a hydraulic model; absent limits are none (infinite).
pub(crate) fn read_valve(
    t: &mut Table<'_, '_>,
    h: &mut HydraulicParams,
) -> Result<(), ScenarioError> {
    let none = f64::INFINITY;
    h.valve = Valve {
        spool_max: t
            .real(key!(keys::physics::VALVE, "spool_max"), None)?
            .unwrap_or(none),
        command_max: t
            .real(key!(keys::physics::VALVE, "command_max"), None)?
            .unwrap_or(none),
        transition: t.real_req(key!(keys::physics::VALVE, "orifice_transition"))?,
    };
    Ok(())
}

/// The corner's nonlinear elements, the same at every corner of the simulated vehicle.
pub(crate) fn read_suspension(t: &mut Table<'_, '_>, v: &mut Vehicle) -> Result<(), ScenarioError> {
    let contact = match t.choice(key!(keys::physics::SUSPENSION, "tyre_contact"))? {
        Some("bilateral") => TyreContact::Bilateral,
        _ => TyreContact::Unilateral,
    };
    const K: &[keys::Key] = keys::physics::SUSPENSION;
    let none = f64::INFINITY;
    let stops = Stops {
        bump_clearance: t
            .real(key!(K, "bump_stop_clearance"), None)?
            .unwrap_or(none),
        rebound_clearance: t
            .real(key!(K, "rebound_stop_clearance"), None)?
            .unwrap_or(none),
        stiffness: t.real_req(key!(K, "bump_stop_stiffness"))?,
        cubic: t.real_req(key!(K, "bump_stop_cubic"))?,
    };
    let s = Suspension { contact, stops };
    v.car.suspension = s;
    match &mut v.body {
        Some(BodyParams::Full(p)) => (p.front.suspension, p.rear.suspension) = (s, s),
        Some(BodyParams::Half(p)) => (p.front.suspension, p.rear.suspension) = (s, s),
        None => {}
    }
    Ok(())
}
