//! `[controller]` keys of the `lqr` and `mpc` laws (the sampled LQ problem of
//! [`LqCar`](crate::control::LqCar)), directly on the linear quarter car or, on the actuator
//! models, over an inner force loop ([`crate::control::lq::outer`]).

use super::keys::{CTRL_LQR, CTRL_MPC, Key, key, lq_inner};
use super::reader::Table;
use core::any::Any;

use super::{BodyParams, ControllerKind, Model, ScenarioError, Vehicle};
use crate::control::hydraulic::force_tracking::ForceTrackingLaw;
use crate::control::lq::mpc::{CornerLq, Formulation};
use crate::control::two_loop::force_linearising::InnerGains;
use crate::control::{LqCar, LqWeights, MpcConfig};
use crate::linalg::RiccatiError;
use crate::plant::{Actuated, CornerActuator, FullCar, HalfCar};

/// The sampled LQ problem of the controller's model (its DARE solved), designed while the
/// parser validates the weights and kept so that the engine runs exactly this design instead
/// of solving the same DARE again. The multi-corner problems are of the nominal body behind the
/// simulated vehicle's corner actuators, as the engine wraps it (more states when they lag).
#[derive(Debug, Clone, PartialEq)]
pub enum LqProblem {
    /// The linear quarter car (also under an inner force loop).
    Quarter(Box<LqCar>),
    /// The half car with ideal actuators.
    Half(Box<CornerLq<8, 2>>),
    /// The half car with lagging actuators.
    HalfLagged(Box<CornerLq<10, 2>>),
    /// The full car with ideal actuators.
    Full(Box<CornerLq<14, 4>>),
    /// The full car with lagging actuators.
    FullLagged(Box<CornerLq<18, 4>>),
}

impl LqProblem {
    /// Designs the problem of `nominal` (behind the corner actuators `act` on a multi-corner
    /// body) with weights `w`, sampled at `rate` Hz.
    fn design(
        nominal: &Vehicle,
        act: CornerActuator,
        w: &LqWeights,
        rate: f64,
    ) -> Result<Self, RiccatiError> {
        let period = 1.0 / rate;
        Ok(match nominal.body {
            Some(BodyParams::Full(p)) => {
                let m = Actuated::new(FullCar::new(p), act);
                if act.lagged() {
                    Self::FullLagged(Box::new(CornerLq::<18, 4>::new(&m, w, period)?))
                } else {
                    Self::Full(Box::new(CornerLq::<14, 4>::new(&m, w, period)?))
                }
            }
            Some(BodyParams::Half(p)) => {
                let m = Actuated::new(HalfCar::new(p), act);
                if act.lagged() {
                    Self::HalfLagged(Box::new(CornerLq::<10, 2>::new(&m, w, period)?))
                } else {
                    Self::Half(Box::new(CornerLq::<8, 2>::new(&m, w, period)?))
                }
            }
            None => Self::Quarter(Box::new(LqCar::new(&nominal.car, w, period)?)),
        })
    }

    /// The quarter car's problem; None for a multi-corner one.
    pub fn quarter(&self) -> Option<&LqCar> {
        match self {
            Self::Quarter(car) => Some(car),
            _ => None,
        }
    }

    /// The multi-corner problem with `N` states and `C` corners; None when the design has
    /// another size.
    pub fn corners<const N: usize, const C: usize>(&self) -> Option<&CornerLq<N, C>> {
        let lq: &dyn Any = match self {
            Self::Quarter(_) => return None,
            Self::Half(lq) => lq.as_ref(),
            Self::HalfLagged(lq) => lq.as_ref(),
            Self::Full(lq) => lq.as_ref(),
            Self::FullLagged(lq) => lq.as_ref(),
        };
        lq.downcast_ref()
    }
}

/// An `lqr` or `mpc` design of the linear quarter car.
#[derive(Debug, Clone, PartialEq)]
pub enum LqDesign {
    /// Clamped discrete LQR.
    Lqr {
        /// Stage-cost weights.
        weights: LqWeights,
        /// Force limit, N.
        force_max: f64,
        /// The problem designed from the weights.
        design: LqProblem,
    },
    /// Constrained MPC with road preview.
    Mpc {
        /// The MPC's parameters.
        cfg: MpcConfig,
        /// The problem designed from its weights.
        design: LqProblem,
    },
}

impl LqDesign {
    /// The scenario `kind`.
    pub fn name(&self) -> &'static str {
        match self {
            LqDesign::Lqr { .. } => "lqr",
            LqDesign::Mpc { .. } => "mpc",
        }
    }
}

/// The inner loop tracking an LQ law's force on an actuator model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceLoop {
    /// Feedback linearisation of the fast-valve actuator (Zhang et al. 2007).
    Linearising(InnerGains),
    /// Sliding force tracking on the hydraulic actuator (Alleyne & Hedrick; `c_sky` = 0, unused).
    Sliding(ForceTrackingLaw),
}

/// The LQ weights and their design, checked by solving the DARE of the nominal model (behind
/// the corner actuators `act`) at the law's `rate` (Hz).
fn weights(
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
    act: CornerActuator,
    rate: f64,
) -> Result<(LqWeights, LqProblem), ScenarioError> {
    let w = LqWeights {
        accel: t.real_req(key!(CTRL_LQR, "w_accel"))?,
        travel: t.real_req(key!(CTRL_LQR, "w_travel"))?,
        tyre: t.real_req(key!(CTRL_LQR, "w_tyre"))?,
        force: t.real_req(key!(CTRL_LQR, "w_force"))?,
    };
    let design = LqProblem::design(nominal, act, &w, rate).map_err(|e| {
        t.error(
            "w_force",
            format!("the discrete LQR design failed: {e}"),
            Some("give w_accel > 0 or w_force > 0, and w_travel, w_tyre > 0".into()),
        )
    })?;
    Ok((w, design))
}

/// Rejects any of `keys` present in `t`: they belong to another model's inner loop.
fn reject(
    t: &Table<'_, '_>,
    keys: &[super::keys::Key],
    model: &str,
    wanted: &str,
) -> Result<(), ScenarioError> {
    match keys.iter().find(|k| t.has(k.name)) {
        Some(k) => Err(t.error(
            k.name,
            format!(
                "`{}` is a key of {wanted}, which model \"{model}\" does not have",
                k.name
            ),
            None,
        )),
        None => Ok(()),
    }
}

/// The inner loop of the actuator models and the law's rate (Hz); None on the linear car.
/// `rate` is the controller rate (the inner loop's).
fn force_loop(
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
    rate: f64,
) -> Result<(Option<(ForceLoop, u32)>, f64), ScenarioError> {
    const LIN: &str = "the feedback-linearising loop (model \"quarter-car-force-actuator\")";
    const SLI: &str = "the sliding force loop (model \"quarter-car-hydraulic\")";
    let model = nominal.model.name();
    let inner = match nominal.model {
        Model::ForceActuator => {
            reject(t, &lq_inner::SLIDING, model, SLI)?;
            let h = &nominal.hyd;
            ForceLoop::Linearising(InnerGains {
                lambda_t: t.real_req(key!(&lq_inner::LINEARISING, "lambda_t"))?,
                lambda_c: t.real_req(key!(&lq_inner::LINEARISING, "lambda_c"))?,
                k_c: t.real_req(key!(&lq_inner::LINEARISING, "k_c"))?,
                f_max: t.real_req(key!(&lq_inner::LINEARISING, "f_max_ratio"))? * h.ps * h.area,
            })
        }
        Model::Hydraulic => {
            reject(t, &lq_inner::LINEARISING, model, LIN)?;
            ForceLoop::Sliding(super::alleyne_hedrick::tracking_law(t, 0.0)?)
        }
        _ => {
            let why = "an inner force loop (models \"quarter-car-force-actuator\", \"quarter-car-hydraulic\")";
            reject(t, &lq_inner::ALL, model, why)?;
            return Ok((None, rate));
        }
    };
    let outer = t.real(&lq_inner::OUTER_RATE, None)?.unwrap_or(rate);
    let every = rate / outer;
    // The law's samples must fall on the inner loop's, which hold it in between.
    if every < 1.0 - 1e-9 || (every - every.round()).abs() > 1e-6 * every {
        let lo = every.floor().max(1.0);
        return Err(t.error(
            "outer_rate",
            format!(
                "outer_rate = {outer} Hz must be the inner loop's rate {rate} Hz (`rate`, or 1/dt) divided by a whole number"
            ),
            Some(format!(
                "outer_rate = {} or {} Hz would fit",
                rate / lo,
                rate / (lo + 1.0)
            )),
        ));
    }
    // The law runs at exactly the rate the engine derives from the two (`outer` may differ from
    // it in the last bits), so that its stored design is the one the engine runs.
    let every = every.round() as u32;
    Ok((Some((inner, every)), rate / f64::from(every)))
}

/// The largest force the inner loop can deliver, N, and what limits it.
fn force_ceiling(inner: &ForceLoop, nominal: &Vehicle) -> (f64, &'static str) {
    match inner {
        ForceLoop::Linearising(g) => (g.f_max, "the inner loop's saturation f_max_ratio P_s A"),
        ForceLoop::Sliding(_) => (
            nominal.hyd.ps * nominal.hyd.area,
            "the actuator's stall force P_s A",
        ),
    }
}

/// `kind = "lqr"` or `"mpc"` with the controller sampled at `rate` Hz, its model `nominal`
/// behind the simulated vehicle's corner actuators `act`; None for other kinds.
pub(super) fn parse(
    kind: &str,
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
    act: CornerActuator,
    rate: f64,
) -> Result<Option<ControllerKind>, ScenarioError> {
    if kind != "lqr" && kind != "mpc" {
        return Ok(None);
    }
    let (inner, rate) = force_loop(t, nominal, rate)?;
    let design = match kind {
        "lqr" => {
            let (weights, design) = weights(t, nominal, act, rate)?;
            LqDesign::Lqr {
                weights,
                force_max: t.real_req(key!(CTRL_LQR, "force_max"))?,
                design,
            }
        }
        _ => {
            let (weights, design) = weights(t, nominal, act, rate)?;
            let int = |t: &mut Table<'_, '_>, key: &Key| -> Result<i64, ScenarioError> {
                Ok(t.int(key)?.expect("has a default"))
            };
            let cfg = MpcConfig {
                weights,
                force_max: t.real_req(key!(CTRL_MPC, "force_max"))?,
                force_rate_max: t.real_req(key!(CTRL_MPC, "force_rate_max"))?,
                horizon: int(t, key!(CTRL_MPC, "horizon"))? as usize,
                preview: int(t, key!(CTRL_MPC, "preview"))? as usize,
                slack_penalty: t.real_req(key!(CTRL_MPC, "slack_penalty"))?,
                preview_noise: t.real_req(key!(CTRL_MPC, "preview_noise"))?,
                preview_seed: int(t, key!(CTRL_MPC, "preview_seed"))? as u64,
                formulation: match t.choice(key!(CTRL_MPC, "formulation"))? {
                    Some("condensed") if nominal.body.is_some() => {
                        return Err(t.error(
                            "formulation",
                            format!(
                                "model \"{}\" has only the sparse formulation (one QP over the corner forces)",
                                nominal.model.name()
                            ),
                            Some("remove `formulation`".into()),
                        ));
                    }
                    Some("condensed") => Formulation::Condensed,
                    _ => Formulation::Sparse,
                },
            };
            LqDesign::Mpc { cfg, design }
        }
    };
    Ok(Some(match inner {
        None => match design {
            LqDesign::Lqr {
                weights,
                force_max,
                design,
            } => ControllerKind::Lqr {
                weights,
                force_max,
                design,
            },
            LqDesign::Mpc { cfg, design } => ControllerKind::Mpc { cfg, design },
        },
        Some((inner, every)) => {
            let force_max = match &design {
                LqDesign::Lqr { force_max, .. } => *force_max,
                LqDesign::Mpc { cfg, .. } => cfg.force_max,
            };
            let (ceiling, what) = force_ceiling(&inner, nominal);
            if force_max >= ceiling {
                return Err(t.error(
                    "force_max",
                    format!(
                        "force_max = {force_max} N must be below {what} = {ceiling:.1} N of the nominal actuator"
                    ),
                    Some("lower force_max (the law's demands must be trackable)".into()),
                ));
            }
            ControllerKind::LqInner {
                law: design,
                inner,
                every,
            }
        }
    }))
}
