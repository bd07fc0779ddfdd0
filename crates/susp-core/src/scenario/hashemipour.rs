//! `[controller]` keys of the Hashemipour laws (Hashemipour et al. 2014): `pid-reference`,
//! `lyapunov` and `sliding-two-surface`.

use super::keys::{CTRL_LYAPUNOV, CTRL_PID, CTRL_REFERENCE, CTRL_SLIDING, key, model_inversion};
use super::reader::Table;
use super::{ControllerKind, ScenarioError, Vehicle};
use crate::control::hydraulic::inverse::AccelSource;
use crate::control::hydraulic::reference_model::{ReferenceDesign, SkyhookReference};
use crate::control::hydraulic::sliding_two_surface::Switching;
use crate::control::{LyapunovGains, PidGains, SlidingGains};

/// The reference-model keys, checked by designing the LQR gain on the nominal model.
fn reference(t: &mut Table<'_, '_>, nominal: &Vehicle) -> Result<ReferenceDesign, ScenarioError> {
    let design = ReferenceDesign {
        c_sky: t.real_req(key!(CTRL_REFERENCE, "c_sky"))?,
        q: [
            t.real_req(key!(CTRL_REFERENCE, "q_tyre"))?,
            t.real_req(key!(CTRL_REFERENCE, "q_wheel_velocity"))?,
            t.real_req(key!(CTRL_REFERENCE, "q_travel"))?,
            t.real_req(key!(CTRL_REFERENCE, "q_body_velocity"))?,
        ],
        r: t.real_req(key!(CTRL_REFERENCE, "r"))?,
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
        "pid-reference" => ControllerKind::PidReference(PidGains {
            reference: reference(t, nominal)?,
            kp: t.real_req(key!(CTRL_PID, "kp"))?,
            ki: t.real_req(key!(CTRL_PID, "ki"))?,
            kd: t.real_req(key!(CTRL_PID, "kd"))?,
            t_filter: t.real_req(key!(CTRL_PID, "t_filter"))?,
            u_max: t.real_req(key!(CTRL_PID, "u_max"))?,
        }),
        "lyapunov" => ControllerKind::Lyapunov(LyapunovGains {
            lambda: t.real_req(key!(CTRL_LYAPUNOV, "lambda"))?,
            k_spool: t.real_req(key!(CTRL_LYAPUNOV, "k_spool"))?,
            accel: accel_source(t)?,
        }),
        "sliding-two-surface" => ControllerKind::SlidingTwoSurface(SlidingGains {
            reference: reference(t, nominal)?,
            k1: t.real_req(key!(CTRL_SLIDING, "k1"))?,
            k2: t.real_req(key!(CTRL_SLIDING, "k2"))?,
            accel: accel_source(t)?,
            switching: switching(t)?,
        }),
        _ => return Ok(None),
    }))
}

/// `accel_source` (keys/model_inversion.rs).
fn accel_source(t: &mut Table<'_, '_>) -> Result<AccelSource, ScenarioError> {
    Ok(match t.choice(&model_inversion::ACCEL_SOURCE)? {
        Some("measured") => AccelSource::Measured,
        _ => AccelSource::Model,
    })
}

/// The optional switching term: `eta` and `boundary_layer` together or not at all.
fn switching(t: &mut Table<'_, '_>) -> Result<Option<Switching>, ScenarioError> {
    let phi = t.real(&model_inversion::BOUNDARY_LAYER, None)?;
    let eta = t.real(&model_inversion::ETA, None)?;
    match (phi, eta) {
        (Some(boundary_layer), Some(eta)) => Ok(Some(Switching {
            boundary_layer,
            eta,
        })),
        (None, None) => Ok(None),
        (Some(_), None) => Err(t.error(
            "boundary_layer",
            "`boundary_layer` needs `eta`: the switching term is η sat(s₁/φ)".into(),
            Some("add eta (Pa/s), or remove boundary_layer for the paper's law".into()),
        )),
        (None, Some(_)) => Err(t.error(
            "eta",
            "`eta` needs `boundary_layer`: the switching term is η sat(s₁/φ)".into(),
            Some("add boundary_layer (Pa), the width φ of the layer".into()),
        )),
    }
}
