//! `[controller]` keys of `kind = "hinf"`: the weights, designed into the sampled law while
//! validating (the engine runs the kept design).

use super::keys::{CTRL_HINF, key};
use super::reader::Table;
use super::{ControllerKind, ScenarioError, Vehicle};
use crate::control::lq::hinf::{HinfLaw, HinfWeights};

/// `kind = "hinf"` designed on the nominal car at `rate` Hz; None for other kinds.
pub(super) fn parse(
    kind: &str,
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
    rate: f64,
) -> Result<Option<ControllerKind>, ScenarioError> {
    if kind != "hinf" {
        return Ok(None);
    }
    let w = HinfWeights {
        accel: t.real_req(key!(CTRL_HINF, "w_accel"))?,
        travel: t.real_req(key!(CTRL_HINF, "w_travel"))?,
        tyre: t.real_req(key!(CTRL_HINF, "w_tyre"))?,
        force: t.real_req(key!(CTRL_HINF, "w_force"))?,
        road: t.real_req(key!(CTRL_HINF, "road"))?,
        noise_travel: t.real_req(key!(CTRL_HINF, "noise_travel"))?,
        noise_accel: t.real_req(key!(CTRL_HINF, "noise_accel"))?,
    };
    let force_max = t.real_req(key!(CTRL_HINF, "force_max"))?;
    let law = HinfLaw::new(&nominal.car, &w, 1.0 / rate, force_max).map_err(|e| {
        t.error(
            "w_force",
            format!("the H∞ design failed: {e}"),
            Some("w_accel > 0 or w_force > 0 keeps D12 of full rank; the weights must make the car's modes visible".into()),
        )
    })?;
    Ok(Some(ControllerKind::Hinf(Box::new(law))))
}
