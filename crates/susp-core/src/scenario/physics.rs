//! Reading the physical-limit keys of `[vehicle]` ([`keys::physics`]) into the simulated
//! plant's parameters.

use super::ScenarioError;
use super::keys::{self, key};
use super::reader::Table;
use crate::plant::{HydraulicParams, Valve};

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
