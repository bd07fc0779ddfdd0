//! `[controller]` keys of the seed-000 laws (Hashemipour et al. 2014): `pid-reference`,
//! `lyapunov` and `sliding-two-surface`.

use super::keys::{CTRL_LYAPUNOV, CTRL_PID, CTRL_REFERENCE, CTRL_SLIDING};
use super::reader::Table;
use super::{ControllerKind, ScenarioError, Vehicle};
use crate::control::hydraulic::reference_model::{ReferenceDesign, SkyhookReference};
use crate::control::{LyapunovGains, PidGains, SlidingGains};

/// The reference-model keys, checked by designing the LQR gain on the nominal model.
fn reference(t: &mut Table<'_, '_>, nominal: &Vehicle) -> Result<ReferenceDesign, ScenarioError> {
    let k = CTRL_REFERENCE;
    let design = ReferenceDesign {
        c_sky: t.real_req(&k[0])?,
        q: [
            t.real_req(&k[1])?,
            t.real_req(&k[2])?,
            t.real_req(&k[3])?,
            t.real_req(&k[4])?,
        ],
        r: t.real_req(&k[5])?,
    };
    SkyhookReference::new(&nominal.car, &design).map_err(|e| {
        t.error(
            "r",
            format!("the LQR design of the sky-hook reference model failed: {e}"),
            Some("make Q weight the undamped modes (q_* > 0) or give c_sky, bs or bt > 0".into()),
        )
    })?;
    Ok(design)
}

/// `kind = "pid-reference"`, `"lyapunov"` or `"sliding-two-surface"`; None for other kinds.
pub(super) fn parse(
    kind: &str,
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
) -> Result<Option<ControllerKind>, ScenarioError> {
    Ok(Some(match kind {
        "pid-reference" => {
            let k = &CTRL_PID[CTRL_REFERENCE.len()..];
            ControllerKind::PidReference(PidGains {
                reference: reference(t, nominal)?,
                kp: t.real_req(&k[0])?,
                ki: t.real_req(&k[1])?,
                kd: t.real_req(&k[2])?,
                t_filter: t.real_req(&k[3])?,
                u_max: t.real_req(&k[4])?,
            })
        }
        "lyapunov" => ControllerKind::Lyapunov(LyapunovGains {
            lambda: t.real_req(&CTRL_LYAPUNOV[0])?,
            k_spool: t.real_req(&CTRL_LYAPUNOV[1])?,
        }),
        "sliding-two-surface" => {
            let k = &CTRL_SLIDING[CTRL_REFERENCE.len()..];
            ControllerKind::SlidingTwoSurface(SlidingGains {
                reference: reference(t, nominal)?,
                k1: t.real_req(&k[0])?,
                k2: t.real_req(&k[1])?,
            })
        }
        _ => return Ok(None),
    }))
}
