//! The nonlinear elements of one suspension corner, written once and called by every model's
//! corner (`corner::corner_force`, which the quarter cars and the half and full car evaluate):
//! the tyre's contact ([`super::tyre`]), the strut's end stops ([`super::stops`]) and a
//! nonlinear damper ([`super::damper`]).
//!
//! ```text
//! P = k_s r + D(r') + P_stop(r)        strut force, extension positive (r = z_s − z_u)
//! D(v) = b_s v                         linear damper (default), or F(v) of the damper table
//! ```
//!
//! The linear coefficients (k_s, b_s, k_t, b_t) stay in the models' parameters: the linear
//! designs (LQR, MPC, Kalman, backstepping) keep using the smooth linearised model, and these
//! elements act only in the simulated plant.

use super::damper::DamperTable;
use super::stops::Stops;
use super::tyre::TyreContact;

/// The nonlinear elements of a corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    /// Tyre contact.
    pub contact: TyreContact,
    /// Bump and rebound stops.
    pub stops: Stops,
    /// Damper table replacing b_s v (None: the linear damper).
    pub damper: Option<DamperTable>,
}

impl Suspension {
    /// The papers' linear corner: a bilateral tyre.
    pub const LINEAR: Suspension = Suspension {
        contact: TyreContact::Bilateral,
        stops: Stops::NONE,
        damper: None,
    };

    /// Strut force P, N, at travel r and strut velocity v for spring rate `ks` and linear
    /// damping `bs` (module doc). With the linear damper and no engaged stop this is
    /// k_s r + b_s v, the papers' expression, bit for bit.
    #[inline(always)]
    pub fn strut_force(&self, ks: f64, bs: f64, travel: f64, velocity: f64) -> f64 {
        self.strut_force_of::<false>(ks, bs, travel, velocity)
    }

    /// Whether the strut is the linear spring and damper alone: no damper table and no end
    /// stop (both clearances infinite, so the stop force is exactly 0 at every travel).
    pub fn linear_strut(&self) -> bool {
        self.damper.is_none()
            && self.stops.bump_clearance == f64::INFINITY
            && self.stops.rebound_clearance == f64::INFINITY
    }

    /// [`Suspension::strut_force`]; with `LINEAR` (only for a [`Suspension::linear_strut`])
    /// without the tests of the elements that are absent — the same value.
    #[inline(always)]
    pub(crate) fn strut_force_of<const LINEAR: bool>(
        &self,
        ks: f64,
        bs: f64,
        travel: f64,
        velocity: f64,
    ) -> f64 {
        if LINEAR {
            return ks * travel + bs * velocity;
        }
        let p = match &self.damper {
            None => ks * travel + bs * velocity,
            Some(t) => ks * travel + t.force(velocity),
        };
        let stop = self.stops.force(travel);
        if stop != 0.0 { p + stop } else { p }
    }

    /// The end stops' force P_stop at `travel`, N: 0 with `LINEAR` (a
    /// [`Suspension::linear_strut`]).
    #[inline(always)]
    pub(crate) fn stop_force_of<const LINEAR: bool>(&self, travel: f64) -> f64 {
        if LINEAR {
            0.0
        } else {
            self.stops.force(travel)
        }
    }

    /// Dynamic tyre force F_t, N, of a tyre whose linear law gives `linear` = k_t δ + b_t δ'
    /// (the model's own tyre: the quarter cars damp it, the multi-corner models do not), under
    /// the contact law at static load `static_load` W.
    #[inline(always)]
    pub fn tyre_force(&self, linear: f64, static_load: f64) -> f64 {
        self.contact.force(linear, static_load)
    }
}
