//! `kind = "backstepping"` (IFAC 2008) on the multi-corner models: backstepping on the CG heave
//! with the nonlinear (or, with κ = 0, linear) filter, the corner forces cancelling the wheel
//! coupling.

use super::{Law, ParseCx};
use crate::control::{Backstepping, BacksteppingGains};
use crate::engine::{CornerRun, Error, RoadValues};
use crate::metrics::MetricSet;
use crate::plant::{MultiCorner, RoadSample};
use crate::scenario::MULTI_CORNER_MODELS;
use crate::scenario::ScenarioError;
use crate::scenario::keys::{ControllerInfo, Default, Key, choice, key, pos, real};
use crate::scenario::reader::Table;
use crate::signal::InputVector;

/// Filters of `kind = "backstepping"`.
pub const BACKSTEPPING_FILTERS: &[&str] = &["nonlinear", "linear"];
const fn weight(name: &'static str) -> Key {
    pos(
        name,
        "",
        1e3,
        Default::Real(0.25),
        "wheel weight κ_i of ξ = Σ κ_i z_ui (normalised to Σ κ_i = 1; the half car uses κ_1, κ_2)",
    )
}
/// `kind = "backstepping"` (IFAC 2008, Table 2).
pub const CTRL_BACKSTEPPING: &[Key] = &[
    choice(
        "filter",
        BACKSTEPPING_FILTERS,
        Default::Str("nonlinear"),
        "\"nonlinear\": bandwidth ε0 + κ φ(ζ); \"linear\": κ = 0",
    ),
    pos(
        "eps0",
        "1/s",
        1e4,
        Default::Real(1.5),
        "base filter bandwidth ε0",
    ),
    real(
        "kappa",
        "1/s",
        0.0,
        1e4,
        Default::Real(0.0165),
        "gain κ of the nonlinearity φ(ζ) (ignored by the linear filter)",
    ),
    pos(
        "m1",
        "m",
        1.0,
        Default::Real(0.015),
        "dead-zone half width m1 of φ(ζ)",
    ),
    pos(
        "m2",
        "m",
        1.0,
        Default::Real(0.005),
        "scale m2: φ = ((|ζ| − m1)/m2)² outside",
    ),
    pos(
        "c1",
        "1/s",
        1e4,
        Default::Real(1.0),
        "first backstepping gain c1",
    ),
    pos(
        "c2",
        "1/s",
        1e4,
        Default::Real(1.0),
        "second backstepping gain c2",
    ),
    weight("kappa_1"),
    weight("kappa_2"),
    weight("kappa_3"),
    weight("kappa_4"),
];

/// `kind = "backstepping"`: the gains for up to four corners (a half car uses κ_1, κ_2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BacksteppingSpec(pub BacksteppingGains<4>);

impl Law for BacksteppingSpec {
    const KINDS: &'static [ControllerInfo] = &[ControllerInfo {
        name: "backstepping",
        doc: "backstepping on the CG heave with a travel-dependent nonlinear filter (IFAC 2008); the corner forces cancel the wheel coupling and share the heave demand",
        models: MULTI_CORNER_MODELS,
        keys: CTRL_BACKSTEPPING,
        nominal: true,
    }];

    /// The gains, κ set to 0 by `filter = "linear"`.
    fn parse(_: &str, t: &mut Table<'_, '_>, _: &ParseCx<'_>) -> Result<Self, ScenarioError> {
        let linear = t.choice(key!(CTRL_BACKSTEPPING, "filter"))? == Some("linear");
        let mut g = BacksteppingGains {
            eps0: t.real_req(key!(CTRL_BACKSTEPPING, "eps0"))?,
            kappa: t.real_req(key!(CTRL_BACKSTEPPING, "kappa"))?,
            m1: t.real_req(key!(CTRL_BACKSTEPPING, "m1"))?,
            m2: t.real_req(key!(CTRL_BACKSTEPPING, "m2"))?,
            c1: t.real_req(key!(CTRL_BACKSTEPPING, "c1"))?,
            c2: t.real_req(key!(CTRL_BACKSTEPPING, "c2"))?,
            weights: [0.0; 4],
        };
        let weights = [
            key!(CTRL_BACKSTEPPING, "kappa_1"),
            key!(CTRL_BACKSTEPPING, "kappa_2"),
            key!(CTRL_BACKSTEPPING, "kappa_3"),
            key!(CTRL_BACKSTEPPING, "kappa_4"),
        ];
        for (w, key) in g.weights.iter_mut().zip(weights) {
            *w = t.real_req(key)?;
        }
        if linear {
            g.kappa = 0.0;
        }
        Ok(Self(g))
    }

    fn corners<const N: usize, const C: usize, P>(
        &self,
        run: CornerRun<'_, '_, '_, N, C, P>,
    ) -> Result<MetricSet, Error>
    where
        P: MultiCorner<N, C>,
        [f64; C]: InputVector,
        [RoadSample; C]: core::default::Default + RoadValues,
    {
        let g = &self.0;
        let mut weights = [0.0; C];
        weights.copy_from_slice(&g.weights[..C]);
        let gains = BacksteppingGains {
            eps0: g.eps0,
            kappa: g.kappa,
            m1: g.m1,
            m2: g.m2,
            c1: g.c1,
            c2: g.c2,
            weights,
        };
        run.simulate_with(|nominal| Backstepping::new(nominal, gains))
    }
}
