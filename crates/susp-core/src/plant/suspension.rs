//! The nonlinear elements of one suspension corner, written once and called by every model (the
//! quarter cars through `quarter_car::car_accels`, the half and full car through
//! `corner::corner_forces`): the tyre's contact ([`super::tyre`]) and the strut's end stops
//! ([`super::stops`]).
//!
//! ```text
//! P = k_s r + b_s r' + P_stop(r)        strut force, extension positive (r = z_s − z_u)
//! ```
//!
//! The linear coefficients (k_s, b_s, k_t, b_t) stay in the models' parameters: the linear
//! designs (LQR, MPC, Kalman, backstepping) keep using the smooth linearised model, and these
//! elements act only in the simulated plant.

use super::stops::Stops;
use super::tyre::TyreContact;

/// The nonlinear elements of a corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    /// Tyre contact.
    pub contact: TyreContact,
    /// Bump and rebound stops.
    pub stops: Stops,
}

impl Suspension {
    /// The papers' linear corner: a bilateral tyre.
    pub const LINEAR: Suspension = Suspension {
        contact: TyreContact::Bilateral,
        stops: Stops::NONE,
    };

    /// Strut force P, N: the linear spring and damper `linear` = k_s r + b_s r' (the model's
    /// own, as it always computed them) plus the stops at travel `travel` r (module doc). Without
    /// engaged stops `linear` is returned unchanged.
    #[inline(always)]
    pub fn strut_force(&self, linear: f64, travel: f64) -> f64 {
        let stop = self.stops.force(travel);
        if stop != 0.0 { linear + stop } else { linear }
    }

    /// Dynamic tyre force F_t, N, of a tyre whose linear law gives `linear` = k_t δ + b_t δ'
    /// (the model's own tyre: the quarter cars damp it, the multi-corner models do not), under
    /// the contact law at static load `static_load` W.
    #[inline(always)]
    pub fn tyre_force(&self, linear: f64, static_load: f64) -> f64 {
        self.contact.force(linear, static_load)
    }
}
