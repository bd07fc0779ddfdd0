//! `kind = "hinf"` on the linear quarter car: H∞ output feedback from travel and body
//! acceleration, designed on the nominal car at the controller rate while the parser validates
//! the weights (`control/lq/hinf.rs`); the engine runs the kept design.

use super::{Law, ParseCx};
use crate::control::lq::hinf::{Hinf, HinfLaw, HinfWeights};
use crate::engine::{Error, QuarterRun};
use crate::metrics::MetricSet;
use crate::scenario::ScenarioError;
use crate::scenario::keys::{ControllerInfo, Default, Key, key, pos, real};
use crate::scenario::reader::Table;

/// `kind = "hinf"` (weights of the generalised plant, `control/lq/hinf.rs`).
pub const CTRL_HINF: &[Key] = &[
    real(
        "w_accel",
        "s^2/m",
        0.0,
        1e6,
        Default::Real(1.0),
        "body acceleration weight w_a",
    ),
    real(
        "w_travel",
        "1/m",
        0.0,
        1e6,
        Default::Real(10.0),
        "suspension travel weight w_t",
    ),
    real(
        "w_tyre",
        "1/m",
        0.0,
        1e6,
        Default::Real(100.0),
        "tyre deflection weight w_d",
    ),
    real(
        "w_force",
        "1/N",
        0.0,
        1.0,
        Default::Real(1e-4),
        "actuator force weight w_f",
    ),
    pos(
        "road",
        "m/s",
        1e3,
        Default::Real(1.0),
        "road velocity scale of the disturbance",
    ),
    pos(
        "noise_travel",
        "m",
        1.0,
        Default::Real(1e-3),
        "travel sensor noise scale",
    ),
    pos(
        "noise_accel",
        "m/s^2",
        1e3,
        Default::Real(0.1),
        "body acceleration sensor noise scale",
    ),
    pos(
        "force_max",
        "N",
        1e7,
        Default::Real(1e4),
        "force limit (clamp)",
    ),
];

/// `kind = "hinf"`: the sampled H∞ law designed from the weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HinfSpec(pub HinfLaw);

impl Law for HinfSpec {
    const KINDS: &'static [ControllerInfo] = &[ControllerInfo {
        name: "hinf",
        doc: "H∞ output feedback from travel and body acceleration, γ-optimal for the weighted body acceleration, travel, tyre deflection and force over road velocity and sensor noise (DGKF), sampled at the rate",
        models: &["quarter-car"],
        keys: CTRL_HINF,
        nominal: true,
    }];

    /// Designed on the nominal car at the controller rate.
    fn parse(_: &str, t: &mut Table<'_, '_>, cx: &ParseCx<'_>) -> Result<Self, ScenarioError> {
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
        let law = HinfLaw::new(&cx.nominal.car, &w, 1.0 / cx.rate_hz(), force_max).map_err(|e| {
            t.error(
                "w_force",
                format!("the H∞ design failed: {e}"),
                Some("w_accel > 0 or w_force > 0 keeps D12 of full rank; the weights must make the car's modes visible".into()),
            )
        })?;
        Ok(Self(law))
    }

    fn quarter(&self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        let car = run.quarter_car();
        run.simulate(&car, &mut Hinf::new(self.0))
    }
}
