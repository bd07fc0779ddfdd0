//! `[controller]` keys of the `lqr` and `mpc` laws (the sampled LQ problem of
//! [`LqCar`](crate::control::LqCar)).

use super::keys::{CTRL_LQR, CTRL_MPC};
use super::reader::Table;
use super::{ControllerKind, ScenarioError, Vehicle};
use crate::control::{LqCar, LqWeights, MpcConfig};

/// The LQ weights, checked by solving the DARE of the nominal car at the controller `rate` (Hz).
fn weights(
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
    rate: f64,
) -> Result<LqWeights, ScenarioError> {
    let k = CTRL_LQR;
    let w = LqWeights {
        accel: t.real_req(&k[0])?,
        travel: t.real_req(&k[1])?,
        tyre: t.real_req(&k[2])?,
        force: t.real_req(&k[3])?,
    };
    LqCar::new(&nominal.car, &w, 1.0 / rate).map_err(|e| {
        t.error(
            "w_force",
            format!("the discrete LQR design failed: {e}"),
            Some("give w_accel > 0 or w_force > 0, and w_travel, w_tyre > 0".into()),
        )
    })?;
    Ok(w)
}

/// `kind = "lqr"` or `"mpc"` sampled at `rate` Hz; None for other kinds.
pub(super) fn parse(
    kind: &str,
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
    rate: f64,
) -> Result<Option<ControllerKind>, ScenarioError> {
    Ok(Some(match kind {
        "lqr" => ControllerKind::Lqr {
            weights: weights(t, nominal, rate)?,
            force_max: t.real_req(&CTRL_LQR[4])?,
        },
        "mpc" => {
            let k = CTRL_MPC;
            let weights = weights(t, nominal, rate)?;
            let int = |t: &mut Table<'_, '_>, i: usize| -> Result<i64, ScenarioError> {
                Ok(t.int(&k[i])?.expect("has a default"))
            };
            ControllerKind::Mpc(MpcConfig {
                weights,
                force_max: t.real_req(&k[4])?,
                force_rate_max: t.real_req(&k[5])?,
                horizon: int(t, 6)? as usize,
                preview: int(t, 7)? as usize,
                slack_penalty: t.real_req(&k[8])?,
                preview_noise: t.real_req(&k[9])?,
                preview_seed: int(t, 10)? as u64,
            })
        }
        _ => return Ok(None),
    }))
}
