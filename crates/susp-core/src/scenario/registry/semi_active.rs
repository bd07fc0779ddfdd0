//! The semi-active damper laws (`control/semi_active/`): `skyhook-semi`, `groundhook-semi`,
//! `hybrid-semi`, `add`, `sh-add` and `clipped-lqr`, one family that shares the run — every law
//! runs through [`Law::semi_active`] on the quarter car and at every corner of the half and
//! full car, its requests mapped to the `[vehicle] damper` device by its inverse model.

use super::lq::{LQ_WEIGHTS, LqProblem, weights};
use super::{Law, ParseCx};
use crate::control::semi_active::Mode;
use crate::control::semi_active::add::Add;
use crate::control::semi_active::clipped_lqr::{ClippedLqr, MAX_STATES};
use crate::control::semi_active::groundhook::GroundhookSemi;
use crate::control::semi_active::hybrid::HybridSemi;
use crate::control::semi_active::sh_add::ShAdd;
use crate::control::semi_active::skyhook::SkyhookSemi;
use crate::engine::{Error, RoadFn, SemiPlant, SemiRun};
use crate::metrics::MetricSet;
use crate::plant::{CornerActuator, MAX_CORNERS};
use crate::scenario::keys::{ControllerInfo, Default, Key, choice, key, pos, real};
use crate::scenario::reader::Table;
use crate::scenario::{BodyParams, ScenarioError, Vehicle};

/// The models with struts a semi-active damper sits in.
const MODELS: &[&str] = &["quarter-car", "full-car", "half-car"];

/// `mode` of the laws with an on–off and a continuous version.
const MODE: Key = choice(
    "mode",
    &["on-off", "continuous"],
    Default::Str("on-off"),
    "law version: two-state on–off (c_max or c_min) or continuous (the ideal force clipped to the damper's range)",
);

/// A law's gain, N s/m (default 3000 N s/m, the sky-hook gain of Alleyne & Hedrick).
const fn gain(name: &'static str, doc: &'static str) -> Key {
    real(name, "N s/m", 0.0, 1e7, Default::Real(3000.0), doc)
}

/// `kind = "skyhook-semi"`.
pub const CTRL_SKYHOOK_SEMI: &[Key] = &[
    gain(
        "c_sky",
        "sky-hook gain of the ideal force D = c_sky z_s' (continuous mode; on–off uses only its sign)",
    ),
    MODE,
];

/// `kind = "groundhook-semi"`.
pub const CTRL_GROUNDHOOK_SEMI: &[Key] = &[
    gain(
        "c_gnd",
        "ground-hook gain of the ideal force D = −c_gnd z_u' (continuous mode; on–off uses only its sign)",
    ),
    MODE,
];

/// `kind = "hybrid-semi"`.
pub const CTRL_HYBRID_SEMI: &[Key] = &[
    gain(
        "c_hybrid",
        "gain c_hyb of the blend D = c_hyb (α σ_sh + (1 − α) σ_gh)",
    ),
    real(
        "alpha",
        "",
        0.0,
        1.0,
        Default::Real(0.5),
        "blend α of sky-hook (1) and ground-hook (0)",
    ),
];

/// `kind = "sh-add"`.
pub const CTRL_SH_ADD: &[Key] = &[pos(
    "crossover",
    "rad/s",
    1e4,
    Default::Optional,
    "cross-over frequency α between sky-hook (below) and ADD (above) (default: √2 √(k_s/m_s) of the nominal quarter car, the invariant point of the body's transmissibility; m_s is the body's mass share per corner on multi-corner models)",
)];

/// `kind = "clipped-lqr"`: the LQ weights of `lqr`.
pub const CTRL_CLIPPED_LQR: &[Key] = &LQ_WEIGHTS;

/// The semi-active laws and their parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum SemiActiveSpec {
    /// `skyhook-semi`.
    Skyhook(SkyhookSemi),
    /// `groundhook-semi`.
    Groundhook(GroundhookSemi),
    /// `hybrid-semi`.
    Hybrid(HybridSemi),
    /// `add`.
    Add(Add),
    /// `sh-add`.
    ShAdd(ShAdd),
    /// `clipped-lqr` with its designed gain (boxed: the full car's gain is 14 × 4).
    ClippedLqr(Box<ClippedLqr>),
}

const fn info(
    name: &'static str,
    doc: &'static str,
    keys: &'static [Key],
    nominal: bool,
) -> ControllerInfo {
    ControllerInfo {
        name,
        doc,
        models: MODELS,
        keys,
        nominal,
    }
}

impl Law for SemiActiveSpec {
    const KINDS: &'static [ControllerInfo] = &[
        info(
            "skyhook-semi",
            "semi-active sky-hook (Karnopp et al. 1974): c_max when z_s' (z_s' − z_u') > 0, else c_min (on-off), or c_sky z_s' clipped to the damper (continuous); needs [vehicle] damper",
            CTRL_SKYHOOK_SEMI,
            false,
        ),
        info(
            "groundhook-semi",
            "semi-active ground-hook (Valášek et al. 1997): the wheel-to-ground damper −c_gnd z_u' requested of the strut damper, on-off or clipped; needs [vehicle] damper",
            CTRL_GROUNDHOOK_SEMI,
            false,
        ),
        info(
            "hybrid-semi",
            "hybrid sky-hook/ground-hook (Goncalves & Ahmadian 2003): c_hyb (α σ_sh + (1 − α) σ_gh) clipped to the damper; needs [vehicle] damper",
            CTRL_HYBRID_SEMI,
            false,
        ),
        info(
            "add",
            "acceleration-driven damper (Savaresi et al. 2005): c_max when z_s'' (z_s' − z_u') > 0, else c_min; needs [vehicle] damper",
            &[],
            false,
        ),
        info(
            "sh-add",
            "mixed sky-hook/ADD (Savaresi & Spelta 2007): sky-hook where z_s''² ≤ α² z_s'², ADD elsewhere, on-off; needs [vehicle] damper",
            CTRL_SH_ADD,
            false,
        ),
        info(
            "clipped-lqr",
            "clipped optimal (Tseng & Hedrick 1994): the force of the lqr design (nominal model with b_s and an ideal actuator) requested of the damper, clipped to what it gives at the strut velocity; needs [vehicle] damper",
            CTRL_CLIPPED_LQR,
            true,
        ),
    ];

    const SEMI_ACTIVE: bool = true;

    fn parse(kind: &str, t: &mut Table<'_, '_>, cx: &ParseCx<'_>) -> Result<Self, ScenarioError> {
        let mode = |t: &mut Table<'_, '_>| -> Result<Mode, ScenarioError> {
            Ok(match t.choice(&MODE)? {
                Some("continuous") => Mode::Continuous,
                _ => Mode::OnOff,
            })
        };
        Ok(match kind {
            "skyhook-semi" => Self::Skyhook(SkyhookSemi {
                c_sky: t.real_req(key!(CTRL_SKYHOOK_SEMI, "c_sky"))?,
                mode: mode(t)?,
            }),
            "groundhook-semi" => Self::Groundhook(GroundhookSemi {
                c_gnd: t.real_req(key!(CTRL_GROUNDHOOK_SEMI, "c_gnd"))?,
                mode: mode(t)?,
            }),
            "hybrid-semi" => Self::Hybrid(HybridSemi {
                c_hybrid: t.real_req(key!(CTRL_HYBRID_SEMI, "c_hybrid"))?,
                alpha: t.real_req(key!(CTRL_HYBRID_SEMI, "alpha"))?,
            }),
            "add" => Self::Add(Add),
            "sh-add" => {
                let key = key!(CTRL_SH_ADD, "crossover");
                let alpha = match t.real(key, None)? {
                    Some(a) => a,
                    None => {
                        let a = invariant_frequency(cx.nominal);
                        t.out.insert(key.name.into(), toml::Value::Float(a));
                        a
                    }
                };
                Self::ShAdd(ShAdd { alpha })
            }
            _ => {
                let (_, design) = weights(t, cx.nominal, CornerActuator::IDEAL, cx.rate_hz())?;
                Self::ClippedLqr(Box::new(clipped(&design, cx.nominal)))
            }
        })
    }

    fn name(&self) -> &'static str {
        let i = match self {
            Self::Skyhook(_) => 0,
            Self::Groundhook(_) => 1,
            Self::Hybrid(_) => 2,
            Self::Add(_) => 3,
            Self::ShAdd(_) => 4,
            Self::ClippedLqr(_) => 5,
        };
        Self::KINDS[i].name
    }

    fn semi_active<const M: usize, const C: usize, Q: SemiPlant<M, C>, R: RoadFn<Q::Road>>(
        &self,
        run: SemiRun<'_, '_, '_, M, C, Q, R>,
    ) -> Result<MetricSet, Error> {
        match self {
            Self::Skyhook(l) => run.simulate(*l),
            Self::Groundhook(l) => run.simulate(*l),
            Self::Hybrid(l) => run.simulate(*l),
            Self::Add(l) => run.simulate(*l),
            Self::ShAdd(l) => run.simulate(*l),
            Self::ClippedLqr(l) if l.c == C && l.n + C <= M => run.simulate(**l),
            Self::ClippedLqr(_) => Err(Error::Design("clipped-lqr")),
        }
    }
}

/// √2 √(k_s / m_s): where the body transmissibility of a 1-DOF body on its spring is the same
/// for every damping (the invariant point), of the nominal quarter car or of one corner's share
/// of a multi-corner body (front corners).
fn invariant_frequency(nominal: &Vehicle) -> f64 {
    let (ks, ms) = match &nominal.body {
        Some(BodyParams::Full(p)) => (p.front.ks, p.ms / 4.0),
        Some(BodyParams::Half(p)) => (p.front.ks, p.ms / 2.0),
        None => (nominal.car.ks, nominal.car.ms),
    };
    core::f64::consts::SQRT_2 * (ks / ms).sqrt()
}

/// The clipped law of an LQR design (the nominal model's b_s per corner).
fn clipped(design: &LqProblem, nominal: &Vehicle) -> ClippedLqr {
    let mut law = ClippedLqr {
        n: 0,
        c: 0,
        k: [[0.0; MAX_STATES]; MAX_CORNERS],
        rest: [[0.0; MAX_CORNERS]; MAX_STATES],
        bs: [0.0; MAX_CORNERS],
    };
    let mut set = |k: &dyn Fn(usize, usize) -> f64, rest: &dyn Fn(usize, usize) -> f64, n, c| {
        law.n = n;
        law.c = c;
        for i in 0..c {
            for j in 0..n {
                law.k[i][j] = k(i, j);
                law.rest[j][i] = rest(j, i);
            }
        }
    };
    match design {
        LqProblem::Quarter(lq) => set(&|i, j| lq.k[(i, j)], &|j, i| lq.rest[(j, i)], 4, 1),
        LqProblem::Half(lq) => set(&|i, j| lq.k[(i, j)], &|j, i| lq.rest[(j, i)], 8, 2),
        LqProblem::Full(lq) => set(&|i, j| lq.k[(i, j)], &|j, i| lq.rest[(j, i)], 14, 4),
        // The corner actuators of a semi-active vehicle are ideal (the parser refuses a lag).
        LqProblem::QuarterLagged(_) | LqProblem::HalfLagged(_) | LqProblem::FullLagged(_) => {}
    }
    law.bs = match &nominal.body {
        Some(BodyParams::Full(p)) => [p.front.bs, p.front.bs, p.rear.bs, p.rear.bs],
        Some(BodyParams::Half(p)) => [p.front.bs, p.rear.bs, 0.0, 0.0],
        None => [nominal.car.bs, 0.0, 0.0, 0.0],
    };
    law
}
