//! `[controller]` of the two-loop kinds of Zhang et al. 2007: `smc`, `dynamic-smc`, `dynamic-smc-fuzzy`
//! and `lqg`, each an outer law over the feedback-linearising force loop.

use super::keys::two_loop as k;
use super::reader::Table;
use super::{ControllerKind, ScenarioError, Vehicle};
use crate::control::two_loop::force_linearising::InnerGains;
use crate::control::two_loop::lqg::{Lqg, LqgDesign};
use crate::control::two_loop::smc::{DsmcGains, SmcGains};

/// Which outer law over the fast-valve force loop, with its parameters (what a scenario's
/// `[controller]` selects).
#[derive(Debug, Clone, PartialEq)]
pub enum OuterDesign {
    /// Conventional sliding mode ([`crate::control::two_loop::smc::StaticSmc`]).
    Smc(SmcGains),
    /// Dynamic sliding mode, fuzzy-tuned or not ([`crate::control::two_loop::smc::DynamicSmc`]).
    DynamicSmc(DsmcGains),
    /// LQR on a Kalman estimate, designed (its Riccati equations solved) while the parser
    /// validates it: the engine runs a copy of this law instead of solving them again.
    Lqg(Box<Lqg>),
}

impl OuterDesign {
    /// The scenario `kind` of this design.
    pub fn name(&self) -> &'static str {
        match self {
            OuterDesign::Smc(_) => "smc",
            OuterDesign::DynamicSmc(g) if g.fuzzy => "dynamic-smc-fuzzy",
            OuterDesign::DynamicSmc(_) => "dynamic-smc",
            OuterDesign::Lqg(_) => "lqg",
        }
    }
}

/// The two-loop kinds.
const KINDS: &[&str] = &["smc", "dynamic-smc", "dynamic-smc-fuzzy", "lqg"];

/// The controller of two-loop `kind` on the nominal model `nominal`, sampled every `period` s;
/// None for a kind of another family.
pub(super) fn parse(
    kind: &str,
    t: &mut Table<'_, '_>,
    nominal: &Vehicle,
    period: f64,
) -> Result<Option<ControllerKind>, ScenarioError> {
    if !KINDS.contains(&kind) {
        return Ok(None);
    }
    let h = &nominal.hyd;
    let inner = InnerGains {
        lambda_t: t.real_req(&k::LAMBDA_T)?,
        lambda_c: t.real_req(&k::LAMBDA_C)?,
        k_c: t.real_req(&k::K_C)?,
        f_max: t.real_req(&k::F_MAX_RATIO)? * h.ps * h.area,
    };
    let outer = match kind {
        "smc" => OuterDesign::Smc(SmcGains {
            lambda: t.real_req(&k::SURFACE_LAMBDA)?,
            k: t.real_req(&k::SMC_GAIN)?,
            phi: t.real_req(&k::SMC_LAYER)?,
        }),
        "lqg" => {
            let design = LqgDesign {
                q_travel: t.real_req(&k::Q_TRAVEL)?,
                q_tyre: t.real_req(&k::Q_TYRE)?,
                r_force: t.real_req(&k::R_FORCE)?,
                accel_noise: t.real_req(&k::ACCEL_NOISE)?,
                travel_noise: t.real_req(&k::TRAVEL_NOISE)?,
                road_noise: t.real_req(&k::ROAD_NOISE)?,
                seed: t.int(&k::NOISE_SEED)?.unwrap_or(0) as u64,
            };
            // Solve the Riccati equations now, so that a bad design is a scenario error.
            let lqg = Lqg::new(&nominal.car, design, period, inner.f_max).map_err(|e| {
                t.error(
                    k::Q_TRAVEL.name,
                    format!("the LQG design has no stabilising solution: {e}"),
                    Some(
                        "check the weights q_travel, q_tyre, r_force and the noise intensities"
                            .into(),
                    ),
                )
            })?;
            OuterDesign::Lqg(Box::new(lqg))
        }
        _ => OuterDesign::DynamicSmc(DsmcGains {
            lambda: t.real_req(&k::SURFACE_LAMBDA)?,
            mu: t.real_req(&k::SURFACE_MU)?,
            k: t.real_req(&k::DSMC_GAIN)?,
            phi: t.real_req(&k::DSMC_LAYER)?,
            fuzzy: kind == "dynamic-smc-fuzzy",
        }),
    };
    Ok(Some(ControllerKind::TwoLoop { outer, inner }))
}
