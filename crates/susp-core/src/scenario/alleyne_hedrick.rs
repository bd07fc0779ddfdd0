//! `[controller]` keys of the Alleyne & Hedrick laws: `skyhook-force-tracking`,
//! `adaptive-force-tracking` and `adaptive-regional`.

use super::keys::{CTRL_ADAPTIVE, CTRL_FORCE_TRACKING, key};
use super::reader::Table;
use super::{ControllerKind, ScenarioError, Vehicle};
use crate::control::hydraulic::adaptive_force_tracking::AdaptationParams;
use crate::control::hydraulic::force_tracking::{ForceTrackingLaw, ValveLaw};

/// Which force-tracking controller, with its adaptation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceTrackingSpec {
    /// Fixed nominal α, β, γ (`skyhook-force-tracking`).
    Fixed(ForceTrackingLaw),
    /// One adapted set (`adaptive-force-tracking`).
    Adaptive(ForceTrackingLaw, AdaptationParams),
    /// Adapted sets for x_v ≥ 0 and x_v < 0 (`adaptive-regional`).
    Regional(ForceTrackingLaw, AdaptationParams),
}

fn law(t: &mut Table<'_, '_>) -> Result<ForceTrackingLaw, ScenarioError> {
    let c_sky = t.real_req(key!(CTRL_FORCE_TRACKING, "c_sky"))?;
    tracking_law(t, c_sky)
}

/// The law's sliding and valve keys (all but `c_sky`), with sky-hook gain `c_sky`.
pub(super) fn tracking_law(
    t: &mut Table<'_, '_>,
    c_sky: f64,
) -> Result<ForceTrackingLaw, ScenarioError> {
    let gain = t.real_req(key!(CTRL_FORCE_TRACKING, "sliding_gain"))?;
    let second = t.choice(key!(CTRL_FORCE_TRACKING, "valve"))? == Some("second-surface");
    let valve_gain = t.real_req(key!(CTRL_FORCE_TRACKING, "valve_gain"))?;
    let filter = t.real_req(key!(CTRL_FORCE_TRACKING, "valve_filter"))?;
    Ok(ForceTrackingLaw {
        c_sky,
        k: gain,
        valve: if second {
            ValveLaw::SecondSurface {
                gain: valve_gain,
                filter,
            }
        } else {
            ValveLaw::Fast
        },
    })
}

fn adaptation(t: &mut Table<'_, '_>, nominal: &Vehicle) -> Result<AdaptationParams, ScenarioError> {
    let gains = [
        t.real_req(key!(CTRL_ADAPTIVE, "gain_alpha"))?,
        t.real_req(key!(CTRL_ADAPTIVE, "gain_beta"))?,
        t.real_req(key!(CTRL_ADAPTIVE, "gain_gamma"))?,
    ];
    let bounds = t.pair(key!(CTRL_ADAPTIVE, "bounds"))?;
    if let Some((lo, _)) = bounds
        && lo <= 0.0
    {
        return Err(t.error(
            "bounds",
            format!("bounds = [{lo}, …]: the lower bound must be > 0 (it keeps γ̂ positive)"),
            None,
        ));
    }
    // The gains are relative to the nominal value squared: a zero β could never adapt.
    if nominal.hyd.beta <= 0.0 {
        return Err(t.error(
            "beta",
            "an adaptive law needs a nominal beta > 0 1/s: its gain is relative to beta²".into(),
            Some("give the controller's initial leakage estimate, e.g. beta = 1.0".into()),
        ));
    }
    Ok(AdaptationParams { gains, bounds })
}

/// The Alleyne–Hedrick kinds; None for other kinds.
pub(super) fn parse(
    kind: &str,
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
) -> Result<Option<ControllerKind>, ScenarioError> {
    let spec = match kind {
        "skyhook-force-tracking" => ForceTrackingSpec::Fixed(law(t)?),
        "adaptive-force-tracking" => ForceTrackingSpec::Adaptive(law(t)?, adaptation(t, nominal)?),
        "adaptive-regional" => ForceTrackingSpec::Regional(law(t)?, adaptation(t, nominal)?),
        _ => return Ok(None),
    };
    Ok(Some(ControllerKind::ForceTracking(spec)))
}
