//! `kind = "lqr"` and `"mpc"`: the sampled LQ model of the controller's corner model
//! ([`LqModel::linearised`]: the quarter car, the half and full car), its DARE solved
//! while the parser validates the weights, run directly on the linear quarter car and the multi-corner models or, on the
//! actuator models, over an inner force loop ([`crate::control::lq::outer`]). The MPC gets its
//! preview sensor: its own instance of the scenario's road.

pub mod lq_inner;

use core::any::Any;

use super::alleyne_hedrick::tracking_law;
use super::{Law, ParseCx};
use crate::control::hydraulic::force_tracking::{ForceTrackingLaw, ForceTrackingParams};
use crate::control::lq::mpc::{Formulation, QpSolver};
use crate::control::lq::outer::{ForceTracked, LqLaw, LqOuter};
use crate::control::two_loop::TwoLoop;
use crate::control::two_loop::force_linearising::{ForceLinearising, InnerGains};
use crate::control::{Controller, LqModel, LqWeights, Lqr, Mpc, MpcConfig, Preview};
use crate::engine::{CarPlant, CornerRun, Error, QuarterRun, RoadValues, build_road};
use crate::linalg::RiccatiError;
use crate::linear::{CornerLinear, LinearError, LinearModel, QuarterLinear};
use crate::metrics::MetricSet;
use crate::plant::{
    Actuated, CornerActuator, FullCar, HalfCar, MultiCorner, Plant, QuarterCar, RoadSample,
};
use crate::scenario::keys::{ControllerInfo, Default, Key, choice, int, join, key, pos, real};
use crate::scenario::reader::Table;
use crate::scenario::{BodyParams, Model, Scenario, ScenarioError, Vehicle};
use crate::signal::InputVector;

/// `w_accel`: the LQ weights shared by `lqr` and `mpc` (stage cost
/// w_a z_s''² + w_t (z_s − z_u)² + w_d (z_u − z_r)² + w_f F² per controller sample).
const W_ACCEL: Key = real(
    "w_accel",
    "s^4/m^2",
    0.0,
    1e12,
    Default::Real(1.0),
    "LQ weight on body acceleration",
);
const W_TRAVEL: Key = real(
    "w_travel",
    "1/m^2",
    0.0,
    1e12,
    Default::Real(1e3),
    "LQ weight on suspension travel z_s − z_u",
);
const W_TYRE: Key = real(
    "w_tyre",
    "1/m^2",
    0.0,
    1e12,
    Default::Real(1e4),
    "LQ weight on tyre deflection z_u − z_r",
);
const W_FORCE: Key = real(
    "w_force",
    "1/N^2",
    0.0,
    1e6,
    Default::Real(1e-8),
    "LQ weight on actuator force",
);
const FORCE_MAX: Key = pos(
    "force_max",
    "N",
    1e7,
    Default::Real(3000.0),
    "actuator force limit ±force_max (hard)",
);
/// Models the `lqr` and `mpc` laws drive (the actuator models through an inner force loop).
const LQ_MODELS: &[&str] = &[
    "quarter-car",
    "quarter-car-force-actuator",
    "quarter-car-hydraulic",
    "full-car",
    "half-car",
];
/// The LQ weights (`clipped-lqr` reads them too).
pub(super) const LQ_WEIGHTS: [Key; 4] = [W_ACCEL, W_TRAVEL, W_TYRE, W_FORCE];
/// The keys of the LQ problem, shared by `lqr` and `mpc`.
const LQ: [Key; 5] = [W_ACCEL, W_TRAVEL, W_TYRE, W_FORCE, FORCE_MAX];
/// `kind = "lqr"`: the LQ keys, then the inner-loop keys of [`lq_inner::ALL`].
pub const CTRL_LQR: &[Key] = &join::<14>(&LQ, &lq_inner::ALL);
/// `kind = "mpc"`: the LQ keys, the MPC's own, then the inner-loop keys.
pub const CTRL_MPC: &[Key] = &join::<22>(&join::<13>(&LQ, &MPC_OWN), &lq_inner::ALL);
/// QP formulations of `kind = "mpc"`.
pub const MPC_FORMULATIONS: &[&str] = &["sparse", "condensed"];
/// QP solvers of `kind = "mpc"`.
pub const MPC_SOLVERS: &[&str] = &["clarabel", "riccati"];
/// The MPC's own keys.
const MPC_OWN: [Key; 8] = [
    pos(
        "force_rate_max",
        "N/s",
        1e9,
        Default::Real(1e5),
        "actuator force-rate limit (hard)",
    ),
    int(
        "horizon",
        "samples",
        1,
        200,
        Default::Int(20),
        "prediction horizon H in controller samples",
    ),
    int(
        "preview",
        "samples",
        0,
        1000,
        Default::Int(0),
        "road samples known ahead (look-ahead sensor; 0: road is an unknown disturbance)",
    ),
    pos(
        "slack_penalty",
        "",
        1e12,
        Default::Real(1e4),
        "exact L1 penalty per unit of normalised travel or lift-off violation",
    ),
    real(
        "preview_noise",
        "m",
        0.0,
        1.0,
        Default::Real(0.0),
        "standard deviation of the previewed road heights' noise",
    ),
    int(
        "preview_seed",
        "",
        0,
        i64::MAX,
        Default::Int(0),
        "seed of the preview noise (ChaCha8)",
    ),
    choice(
        "formulation",
        MPC_FORMULATIONS,
        Default::Str("sparse"),
        "QP posed with the states as variables (\"sparse\") or eliminated (\"condensed\"); same minimiser",
    ),
    choice(
        "solver",
        MPC_SOLVERS,
        Default::Str("clarabel"),
        "QP solver: Clarabel (reference) or the Riccati interior-point method (structure-exploiting, no_std); same minimiser to 1e-6 of force_max",
    ),
];

/// The sampled LQ problem of the controller's model (its DARE solved), designed while the
/// parser validates the weights and kept so that the engine runs exactly this design instead
/// of solving the same DARE again. The multi-corner problems are of the nominal body behind the
/// simulated vehicle's corner actuators, as the engine wraps it (more states when they lag).
#[derive(Debug, Clone, PartialEq)]
pub enum LqProblem {
    /// The linear quarter car (also under an inner force loop; behind a corner actuator that
    /// only saturates, its linearisation is the car's).
    Quarter(Box<LqModel<4, 1>>),
    /// The linear quarter car behind a lagging corner actuator (its force the fifth state).
    QuarterLagged(Box<LqModel<5, 1>>),
    /// The half car with ideal actuators.
    Half(Box<LqModel<8, 2>>),
    /// The half car with lagging actuators.
    HalfLagged(Box<LqModel<10, 2>>),
    /// The full car with ideal actuators.
    Full(Box<LqModel<14, 4>>),
    /// The full car with lagging actuators.
    FullLagged(Box<LqModel<18, 4>>),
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
                    Self::FullLagged(Box::new(LqModel::<18, 4>::linearised(&m, w, period)?))
                } else {
                    Self::Full(Box::new(LqModel::<14, 4>::linearised(&m, w, period)?))
                }
            }
            Some(BodyParams::Half(p)) => {
                let m = Actuated::new(HalfCar::new(p), act);
                if act.lagged() {
                    Self::HalfLagged(Box::new(LqModel::<10, 2>::linearised(&m, w, period)?))
                } else {
                    Self::Half(Box::new(LqModel::<8, 2>::linearised(&m, w, period)?))
                }
            }
            None if act.lagged() => {
                let m = Actuated::new(QuarterCar { p: nominal.car }, act);
                Self::QuarterLagged(Box::new(LqModel::<5, 1>::linearised(&m, w, period)?))
            }
            None => {
                let car = QuarterCar { p: nominal.car };
                Self::Quarter(Box::new(LqModel::linearised(&car, w, period)?))
            }
        })
    }

    /// The quarter car's problem with `N` states (4, or 5 behind a lagging actuator); None for
    /// a multi-corner one or another size.
    fn quarter_of<const N: usize>(&self) -> Option<&LqModel<N, 1>> {
        let lq: &dyn Any = match self {
            Self::Quarter(lq) => lq.as_ref(),
            Self::QuarterLagged(lq) => lq.as_ref(),
            _ => return None,
        };
        lq.downcast_ref()
    }

    /// The quarter car's problem; None for a multi-corner one.
    pub fn quarter(&self) -> Option<&LqModel<4, 1>> {
        match self {
            Self::Quarter(car) => Some(car),
            _ => None,
        }
    }

    /// The multi-corner problem with `N` states and `C` corners; None when the design has
    /// another size.
    pub fn corners<const N: usize, const C: usize>(&self) -> Option<&LqModel<N, C>> {
        let lq: &dyn Any = match self {
            Self::Quarter(_) | Self::QuarterLagged(_) => return None,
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
pub(super) fn weights(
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
fn reject(t: &Table<'_, '_>, keys: &[Key], model: &str, wanted: &str) -> Result<(), ScenarioError> {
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
            ForceLoop::Sliding(tracking_law(t, 0.0)?)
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

/// `kind = "lqr"` or `"mpc"`: the law of the linear car and, on the actuator models, the force
/// loop that tracks its force.
#[derive(Debug, Clone, PartialEq)]
pub struct LqSpec {
    /// The law and its stored design.
    pub law: LqDesign,
    /// On the actuator models: the inner force loop (at the controller rate) and the inner
    /// samples per law sample (`rate` / `outer_rate`).
    pub inner: Option<(ForceLoop, u32)>,
}

impl LqSpec {
    /// The law on the linear quarter car's plant `plant` (N states: the car, or the car behind
    /// its corner actuator), its stored design of that size.
    fn on_car<const N: usize, P>(
        &self,
        run: QuarterRun<'_, '_, '_>,
        plant: &P,
    ) -> Result<MetricSet, Error>
    where
        P: Plant<N, Road = RoadSample>,
        Lqr<N, 1>: Controller<N, P>,
        Mpc<N, 1>: Controller<N, P>,
    {
        let scn = run.scn;
        match &self.law {
            LqDesign::Lqr {
                force_max, design, ..
            } => {
                let lq = design.quarter_of::<N>().ok_or(Error::Design("lqr"))?;
                run.simulate(plant, &mut Lqr::designed(*lq, *force_max))
            }
            LqDesign::Mpc { cfg, design } => {
                let lq = design.quarter_of::<N>().ok_or(Error::Design("mpc"))?;
                let mut c = mpc(scn, cfg, lq, rate(scn));
                run.simulate(plant, &mut c)
            }
        }
    }

    /// The force limit (N) and design of an `lqr` without an inner force loop: a static state
    /// feedback, hence a linear loop; None for `mpc` and for the actuator models.
    fn static_feedback(&self) -> Option<(&f64, &LqProblem)> {
        match (&self.inner, &self.law) {
            (
                None,
                LqDesign::Lqr {
                    force_max, design, ..
                },
            ) => Some((force_max, design)),
            _ => None,
        }
    }
}

impl Law for LqSpec {
    const KINDS: &'static [ControllerInfo] = &[
        ControllerInfo {
            name: "lqr",
            doc: "discrete LQR state feedback on the sampled car (same problem as mpc), clamped to ±force_max; on actuator models its force is tracked by the inner force loop",
            models: LQ_MODELS,
            keys: CTRL_LQR,
            nominal: true,
        },
        ControllerInfo {
            name: "mpc",
            doc: "constrained MPC (QP on Clarabel, or the Riccati interior-point solver): force and rate limits, soft travel and lift-off limits, road preview; on actuator models its force is tracked by the inner force loop",
            models: LQ_MODELS,
            keys: CTRL_MPC,
            nominal: true,
        },
    ];

    /// The law sampled at the controller rate (or `outer_rate` over an inner loop), its model
    /// the nominal one behind the simulated vehicle's corner actuators.
    fn parse(kind: &str, t: &mut Table<'_, '_>, cx: &ParseCx<'_>) -> Result<Self, ScenarioError> {
        let (nominal, act) = (cx.nominal, cx.vehicle.actuator);
        let (inner, rate) = force_loop(t, nominal, cx.rate_hz())?;
        let (weights, design) = weights(t, nominal, act, rate)?;
        let law = if kind == "lqr" {
            LqDesign::Lqr {
                weights,
                force_max: t.real_req(key!(CTRL_LQR, "force_max"))?,
                design,
            }
        } else {
            LqDesign::Mpc {
                cfg: mpc_config(t, weights)?,
                design,
            }
        };
        if let Some((force, _)) = &inner {
            let force_max = match &law {
                LqDesign::Lqr { force_max, .. } => *force_max,
                LqDesign::Mpc { cfg, .. } => cfg.force_max,
            };
            let (ceiling, what) = force_ceiling(force, nominal);
            if force_max >= ceiling {
                return Err(t.error(
                    "force_max",
                    format!(
                        "force_max = {force_max} N must be below {what} = {ceiling:.1} N of the nominal actuator"
                    ),
                    Some("lower force_max (the law's demands must be trackable)".into()),
                ));
            }
        }
        Ok(Self { law, inner })
    }

    fn name(&self) -> &'static str {
        self.law.name()
    }

    fn quarter(&self, run: QuarterRun<'_, '_, '_>) -> Result<MetricSet, Error> {
        let scn = run.scn;
        let Some((inner, every)) = &self.inner else {
            // On the linear car behind its corner actuator.
            return match run.car_plant(run.quarter_car()) {
                CarPlant::Ideal(car) => self.on_car::<4, _>(run, &car),
                CarPlant::Saturating(car) => self.on_car::<4, _>(run, &car),
                CarPlant::Lagged(car) => self.on_car::<5, _>(run, &car),
            };
        };
        let law_rate = rate(scn) / f64::from(*every);
        match &self.law {
            LqDesign::Lqr {
                force_max, design, ..
            } => {
                let lqr = Lqr::designed(*quarter(design, "lqr")?, *force_max);
                run_over(run, LqOuter::new(lqr, *every), inner)
            }
            LqDesign::Mpc { cfg, design } => {
                let law = mpc(scn, cfg, quarter(design, "mpc")?, law_rate);
                run_over(run, LqOuter::new(law, *every), inner)
            }
        }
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
        let scn = run.scn;
        match &self.law {
            LqDesign::Lqr {
                force_max, design, ..
            } => {
                let lq = *design.corners::<N, C>().ok_or(Error::Design("lqr"))?;
                run.simulate(&mut Lqr::designed(lq, *force_max))
            }
            LqDesign::Mpc { cfg, design } => {
                let lq = *design.corners::<N, C>().ok_or(Error::Design("mpc"))?;
                let sensor = (cfg.preview > 0).then(|| {
                    Preview::new(
                        Box::new(run.feet.road(&scn.road)),
                        cfg.preview_noise,
                        cfg.preview_seed,
                    )
                });
                let updates = (scn.sim.duration * rate(scn)).ceil() as usize + 1;
                let mut c = Mpc::designed(&lq, cfg, scn.travel_limit, sensor, updates);
                run.simulate(&mut c)
            }
        }
    }

    /// `lqr` on the linear car or a multi-corner model (not under an inner force loop) is a
    /// static state feedback; `mpc` is not linear.
    fn linear_quarter(&self, lin: &QuarterLinear) -> Option<Result<LinearModel, LinearError>> {
        let (force_max, design) = self.static_feedback()?;
        Some(match design.quarter() {
            Some(lq) => lin.closed("lqr", || Lqr::designed(*lq, *force_max)),
            None => Err(LinearError::Design("lqr")),
        })
    }

    fn linear_corners<const N: usize, const C: usize, P>(
        &self,
        lin: &CornerLinear<'_, N, C, P>,
    ) -> Option<Result<LinearModel, LinearError>>
    where
        P: MultiCorner<N, C> + Copy,
        [f64; C]: InputVector,
        [RoadSample; C]: core::default::Default,
    {
        let (force_max, design) = self.static_feedback()?;
        Some(match design.corners::<N, C>() {
            Some(lq) => lin.closed("lqr", || Lqr::designed(*lq, *force_max)),
            None => Err(LinearError::Design("lqr")),
        })
    }
}

/// The MPC's keys besides the LQ weights.
fn mpc_config(t: &mut Table<'_, '_>, weights: LqWeights) -> Result<MpcConfig, ScenarioError> {
    let int = |t: &mut Table<'_, '_>, key: &Key| -> Result<i64, ScenarioError> {
        Ok(t.int(key)?.expect("has a default"))
    };
    Ok(MpcConfig {
        weights,
        force_max: t.real_req(key!(CTRL_MPC, "force_max"))?,
        force_rate_max: t.real_req(key!(CTRL_MPC, "force_rate_max"))?,
        horizon: int(t, key!(CTRL_MPC, "horizon"))? as usize,
        preview: int(t, key!(CTRL_MPC, "preview"))? as usize,
        slack_penalty: t.real_req(key!(CTRL_MPC, "slack_penalty"))?,
        preview_noise: t.real_req(key!(CTRL_MPC, "preview_noise"))?,
        preview_seed: int(t, key!(CTRL_MPC, "preview_seed"))? as u64,
        formulation: match t.choice(key!(CTRL_MPC, "formulation"))? {
            Some("condensed") => Formulation::Condensed,
            _ => Formulation::Sparse,
        },
        solver: match t.choice(key!(CTRL_MPC, "solver"))? {
            Some("riccati") if t.choice(key!(CTRL_MPC, "formulation"))? == Some("condensed") => {
                return Err(t.error(
                    "formulation",
                    "formulation = \"condensed\" poses the QP to Clarabel; solver \"riccati\" always solves the stage-wise form".to_string(),
                    Some("remove `formulation`, or use solver = \"clarabel\"".into()),
                ));
            }
            Some("riccati") => QpSolver::Riccati,
            _ => QpSolver::Clarabel,
        },
    })
}

/// The controller's sample rate, Hz (every grid step when `rate` is not given).
fn rate(scn: &Scenario) -> f64 {
    scn.controller.rate.unwrap_or(1.0 / scn.sim.dt)
}

/// The quarter car's problem of the parser's `design`.
fn quarter<'a>(design: &'a LqProblem, law: &'static str) -> Result<&'a LqModel<4, 1>, Error> {
    design.quarter().ok_or(Error::Design(law))
}

/// The MPC of the scenario on the quarter car's problem `lq` (N states), sampled at `rate` Hz.
fn mpc<const N: usize>(
    scn: &Scenario,
    cfg: &MpcConfig,
    lq: &LqModel<N, 1>,
    rate: f64,
) -> Mpc<N, 1> {
    let preview = (cfg.preview > 0)
        .then(|| Preview::of_road(build_road(&scn.road), cfg.preview_noise, cfg.preview_seed));
    let updates = (scn.sim.duration * rate).ceil() as usize + 1;
    Mpc::designed(lq, cfg, scn.travel_limit, preview, updates)
}

/// Runs `outer` over the inner loop on its plant, both with the controller's nominal model.
fn run_over<L: LqLaw>(
    run: QuarterRun<'_, '_, '_>,
    outer: LqOuter<L>,
    inner: &ForceLoop,
) -> Result<MetricSet, Error> {
    let n = &run.scn.controller.nominal;
    match inner {
        ForceLoop::Linearising(gains) => {
            let plant = run.force_actuator();
            let mut c = TwoLoop::new(outer, ForceLinearising::new(n.hyd, *gains));
            run.simulate(&plant, &mut c)
        }
        ForceLoop::Sliding(law) => {
            let plant = run.hydraulic();
            let p = ForceTrackingParams {
                law: *law,
                car: n.car,
                hyd: n.hyd,
            };
            run.simulate(&plant, &mut ForceTracked::new(outer, p))
        }
    }
}
