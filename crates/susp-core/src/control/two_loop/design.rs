//! The outer designs a scenario can select over the fast-valve force loop.

use super::lqg::LqgDesign;
use super::smc::{DsmcGains, SmcGains};

/// Which outer law, with its parameters (what a scenario's `[controller]` selects).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OuterDesign {
    /// Conventional sliding mode ([`crate::control::two_loop::smc::StaticSmc`]).
    Smc(SmcGains),
    /// Dynamic sliding mode, fuzzy-tuned or not ([`crate::control::two_loop::smc::DynamicSmc`]).
    DynamicSmc(DsmcGains),
    /// LQR on a Kalman estimate ([`crate::control::two_loop::lqg::Lqg`]).
    Lqg(LqgDesign),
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
