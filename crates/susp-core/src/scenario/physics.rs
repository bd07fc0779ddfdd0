//! Reading the physical-limit keys of `[vehicle]` ([`keys::physics`]) into the simulated
//! plant's parameters.

use super::keys::{self, key};
use super::multi_corner::BodyParams;
use super::reader::Table;
use super::{ScenarioError, Vehicle};
use crate::plant::damper::TableError;
use crate::plant::{DamperTable, HydraulicParams, Stops, Suspension, TyreContact, Valve};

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
    let s = Suspension {
        contact,
        stops,
        damper: read_damper(t)?,
    };
    v.car.suspension = s;
    match &mut v.body {
        Some(BodyParams::Full(p)) => (p.front.suspension, p.rear.suspension) = (s, s),
        Some(BodyParams::Half(p)) => (p.front.suspension, p.rear.suspension) = (s, s),
        None => {}
    }
    Ok(())
}

/// The damper table, when `damper_velocity` and `damper_force` are given (both or neither).
fn read_damper(t: &mut Table<'_, '_>) -> Result<Option<DamperTable>, ScenarioError> {
    const K: &[keys::Key] = keys::physics::SUSPENSION;
    let velocity = t.increasing(key!(K, "damper_velocity"))?;
    let force = t.increasing(key!(K, "damper_force"))?;
    let (v, f) = match (velocity, force) {
        (None, None) => return Ok(None),
        (Some(v), Some(f)) => (v, f),
        (given, _) => {
            let (have, missing) = if given.is_some() {
                ("damper_velocity", "damper_force")
            } else {
                ("damper_force", "damper_velocity")
            };
            return Err(t.error(
                have,
                format!("`{have}` needs `{missing}`: a damper table is the two lists together"),
                Some(format!(
                    "add `{missing}` with one entry per entry of `{have}`"
                )),
            ));
        }
    };
    DamperTable::new(&v, &f).map(Some).map_err(|e| match e {
        TableError::Length => t.error(
            "damper_force",
            format!(
                "{} forces for {} velocities: the table needs one force per velocity",
                f.len(),
                v.len()
            ),
            None,
        ),
        TableError::NotDissipative(i) => t.error(
            "damper_force",
            format!(
                "entry {i}: {} N at {} m/s would feed energy into the strut (F v < 0); a passive damper's force has the sign of its velocity",
                f[i], v[i]
            ),
            Some("make the force at negative velocities negative (compression) and at positive velocities positive (rebound)".into()),
        ),
        // Both lists were read as strictly increasing.
        TableError::NotIncreasing(i) => t.error(
            "damper_force",
            format!("entry {i} is not greater than the entry before it"),
            None,
        ),
    })
}
