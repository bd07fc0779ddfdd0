//! The servo valve of the hydraulic actuators, written once for the electro-hydraulic quarter car
//! (`hydraulic.rs`, spool with a first-order lag) and the fast-valve quarter car
//! (`force_actuator.rs`, spool = command): the command limit, the spool stroke and the metering
//! orifice's flow at every pressure.
//!
//! ```text
//! Q / γ   = x_o g(Δp)                       orifice flow per unit γ, Pa/s per γ
//! Δp      = P_s − sgn(x_o) P_L              pressure drop across the open metering edge
//! x_o     = clamp(x_v, −x_max, x_max)       opening: the spool stops at its stroke x_max
//! g(Δp)   = sgn(Δp) √|Δp|                   |Δp| ≥ Δp_t   (turbulent orifice)
//! g(Δp)   = (Δp / (4 √Δp_t)) (5 − (Δp/Δp_t)²) |Δp| < Δp_t  (laminar transition)
//! ```
//!
//! The turbulent law is the sharp-edged orifice of Merritt, *Hydraulic Control Systems* (1967),
//! eq. 5-4, with the flow reversing when the load pressure exceeds the supply (Δp < 0: the oil
//! flows back into the supply port). Near Δp = 0, √|Δp| has an infinite slope, so the right-hand
//! side is not Lipschitz and a fixed-step integrator overshoots; a real orifice is laminar there
//! (flow ∝ Δp, Merritt §5.1). The transition polynomial is the odd cubic that meets the turbulent
//! law with equal value and slope at |Δp| = Δp_t (`orifice_transition`): g is C¹, strictly
//! increasing, its slope bounded by 5 / (4 √Δp_t), and equal bit for bit to the square root
//! outside the band — so a run whose pressure drop never enters (−Δp_t, Δp_t) is unchanged.
//!
//! The spool stroke is a hard end stop: at |x_v| ≥ x_max the spool cannot move further out
//! (x_v' = 0 outward), and the opening is clamped to x_max, so the flow never exceeds the limit
//! flow γ x_max g(Δp) even when a step ends slightly past the stop. The command limit clamps what
//! the controller asks of the valve driver, |u| ≤ u_max. Both default to none (infinite).

use crate::num::{clamp, sgn, sqrt};

/// The limits and orifice transition of one servo valve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Valve {
    /// Spool stroke x_max, m (infinite: none).
    pub spool_max: f64,
    /// Command limit u_max, m (infinite: none).
    pub command_max: f64,
    /// Half-width Δp_t of the laminar band around Δp = 0, Pa (> 0).
    pub transition: f64,
}

impl Valve {
    /// Default laminar band half-width Δp_t, Pa: 10 kPa, 0.1 % of the papers' 10.3 MPa supply.
    /// No shipped run that finished with |P_L| < P_s comes this close to P_s, so all of them
    /// keep their metrics bit for bit; the slope bound 5 / (4 √Δp_t) keeps the pressure
    /// equation's stiffness γ x_v · 0.0125 1/s near Δp = 0 within RK4's reach at dt = 1e-4 s
    /// for spool openings up to ~1 mm.
    pub const DEFAULT_TRANSITION: f64 = 1e5;

    /// No stroke or command limit, the default transition.
    pub const UNLIMITED: Valve = Valve {
        spool_max: f64::INFINITY,
        command_max: f64::INFINITY,
        transition: Self::DEFAULT_TRANSITION,
    };

    /// The command the valve driver passes on, clamp(u, −u_max, u_max), m.
    #[inline(always)]
    pub fn command(&self, u: f64) -> f64 {
        clamp(u, -self.command_max, self.command_max)
    }

    /// The metering opening x_o = clamp(x_v, −x_max, x_max), m.
    #[inline(always)]
    pub fn opening(&self, x_v: f64) -> f64 {
        clamp(x_v, -self.spool_max, self.spool_max)
    }

    /// Whether neither the command nor the stroke is limited (both infinite): the clamps are
    /// then the identity, and the end stop cannot hold the spool (at |x_v| = ∞ the rate
    /// (u − x_v)/τ points inward).
    pub fn unlimited(&self) -> bool {
        self.spool_max == f64::INFINITY && self.command_max == f64::INFINITY
    }

    /// Whether the spool is at (or, within one step, past) its stroke limit.
    #[inline(always)]
    pub fn saturated(&self, x_v: f64) -> bool {
        x_v.abs() >= self.spool_max
    }

    /// Spool rate x_v' = (u_c − x_v)/τ of a first-order spool under command `u`, zero outward at
    /// the end stop (|x_v| ≥ x_max and moving out), m/s.
    #[inline(always)]
    pub fn spool_rate(&self, u: f64, x_v: f64, tau: f64) -> f64 {
        self.spool_rate_of::<false>(u, x_v, tau)
    }

    /// [`Valve::spool_rate`]; with `UNLIMITED` (only for an [`Valve::unlimited`] valve) without
    /// the limits' tests — the same value.
    #[inline(always)]
    pub(crate) fn spool_rate_of<const UNLIMITED: bool>(&self, u: f64, x_v: f64, tau: f64) -> f64 {
        if UNLIMITED {
            return (u - x_v) / tau;
        }
        let rate = (self.command(u) - x_v) / tau;
        if self.saturated(x_v) && rate * x_v > 0.0 {
            0.0
        } else {
            rate
        }
    }

    /// g(Δp), √Pa: the signed square root with the laminar transition (module doc).
    #[inline(always)]
    pub fn root(&self, dp: f64) -> f64 {
        let t = self.transition;
        if dp.abs() >= t {
            sgn(dp) * sqrt(dp.abs())
        } else {
            let r = dp / t;
            dp / (4.0 * sqrt(t)) * (5.0 - r * r)
        }
    }

    /// γ x_o g(P_s − sgn(x_o) P_L): the orifice term of the load-pressure rate, Pa/s, for the
    /// orifice coefficient `gamma`, spool position `x_v` and load pressure `p_l` under supply
    /// `ps` (multiplied in this order so that an unlimited valve outside the laminar band gives
    /// the papers' γ x_v √(P_s − sgn(x_v) P_L) bit for bit).
    #[inline(always)]
    pub fn flow(&self, gamma: f64, ps: f64, x_v: f64, p_l: f64) -> f64 {
        self.flow_of::<false>(gamma, ps, x_v, p_l)
    }

    /// [`Valve::flow`]; `UNLIMITED` as in [`Valve::spool_rate_of`] (the opening is x_v).
    #[inline(always)]
    pub(crate) fn flow_of<const UNLIMITED: bool>(
        &self,
        gamma: f64,
        ps: f64,
        x_v: f64,
        p_l: f64,
    ) -> f64 {
        let x_o = if UNLIMITED { x_v } else { self.opening(x_v) };
        gamma * x_o * self.root(ps - sgn(x_o) * p_l)
    }
}

/// What the metrics read of a valve at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ValveOutputs {
    /// |P_L| ≥ P_s: the load pressure is at or past the supply (the orifice flow reverses).
    pub supply_exceeded: bool,
    /// The spool is at its stroke limit.
    pub spool_saturated: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    const PS: f64 = 1.0e7;

    fn valve() -> Valve {
        Valve {
            spool_max: 1e-3,
            command_max: 2e-3,
            transition: 1e4,
        }
    }

    #[test]
    fn root_is_the_square_root_outside_the_band_and_continuous_with_its_slope_at_the_edge() {
        let v = valve();
        let t = v.transition;
        for dp in [t, 2.0 * t, PS, 3.5e8] {
            assert_eq!(v.root(dp), sqrt(dp));
            assert_eq!(v.root(-dp), -sqrt(dp));
        }
        // Value and one-sided slopes at the band edge (first-order differences: O(h) error,
        // 1.5 h/Δp_t relative inside, h/(4 Δp_t) outside).
        let h = 1e-4 * t;
        let exact = 1.0 / (2.0 * sqrt(t));
        assert!((v.root(t - h) - v.root(t + h)).abs() <= 2.0 * h * exact * 1.01);
        let slope_in = (v.root(t) - v.root(t - h)) / h;
        let slope_out = (v.root(t + h) - v.root(t)) / h;
        assert!(
            (slope_in - exact).abs() < 1e-3 * exact,
            "{slope_in} vs {exact}"
        );
        assert!(
            (slope_out - exact).abs() < 1e-3 * exact,
            "{slope_out} vs {exact}"
        );
    }

    #[test]
    fn root_reverses_through_zero_monotonically_with_bounded_slope() {
        let v = valve();
        let t = v.transition;
        assert_eq!(v.root(0.0), 0.0);
        let bound = 5.0 / (4.0 * sqrt(t));
        let mut prev = v.root(-3.0 * t);
        let n = 6000;
        for i in 1..=n {
            let dp = -3.0 * t + 6.0 * t * i as f64 / n as f64;
            let g = v.root(dp);
            let h = 6.0 * t / n as f64;
            assert!(g > prev, "increasing at Δp = {dp}");
            assert!((g - prev) / h <= bound * (1.0 + 1e-9), "slope at Δp = {dp}");
            assert!(g.signum() * dp.signum() >= 0.0, "sign of Δp at {dp}");
            prev = g;
        }
    }

    #[test]
    fn flow_is_continuous_and_reverses_across_the_supply_pressure() {
        // Δp = P_s − P_L crosses 0 at P_L = P_s: the flow into the load chamber goes from
        // positive to negative without a jump (the supply port takes oil back).
        let v = valve();
        let x_v = 5e-4;
        let below = v.flow(1.0, PS, x_v, PS - 1.0);
        let at = v.flow(1.0, PS, x_v, PS);
        let above = v.flow(1.0, PS, x_v, PS + 1.0);
        assert!(below > 0.0 && at == 0.0 && above < 0.0);
        assert!((below - above).abs() < 2.0 * x_v * 5.0 / (4.0 * sqrt(v.transition)) * 1.0001);
        // Far past the supply: the turbulent reverse flow −x_v √(P_L − P_s).
        assert_eq!(v.flow(1.0, PS, x_v, 1.5 * PS), -x_v * sqrt(0.5 * PS));
        // Negative spool: Δp = P_s + P_L, reversal at P_L = −P_s.
        assert!(v.flow(1.0, PS, -x_v, -PS + 1.0) < 0.0 && v.flow(1.0, PS, -x_v, -PS - 1.0) > 0.0);
        // Across x_v = 0 at a moderate load pressure: continuous through zero.
        let p_l = 0.3 * PS;
        assert_eq!(v.flow(1.0, PS, 0.0, p_l), 0.0);
        assert!(v.flow(1.0, PS, 1e-12, p_l) > 0.0 && v.flow(1.0, PS, -1e-12, p_l) < 0.0);
        assert!(v.flow(1.0, PS, 1e-12, p_l).abs() < 1e-12 * sqrt(1.3 * PS));
    }

    #[test]
    fn a_spool_at_its_stroke_delivers_the_limit_flow() {
        let v = valve();
        let p_l = 0.4 * PS;
        let limit = v.spool_max * sqrt(PS - p_l);
        for x_v in [v.spool_max, 1.5 * v.spool_max, 10.0] {
            assert_eq!(v.flow(1.0, PS, x_v, p_l), limit);
            assert_eq!(v.flow(1.0, PS, -x_v, -p_l), -limit);
        }
        assert!(v.flow(1.0, PS, 0.5 * v.spool_max, p_l) < limit);
    }

    #[test]
    fn the_spool_stops_at_its_stroke_and_the_command_is_clamped() {
        let v = valve();
        let tau = 0.03;
        // Inside the stroke the lag is untouched, with the command clamped to u_max.
        assert_eq!(v.spool_rate(1e-4, 0.0, tau), 1e-4 / tau);
        assert_eq!(v.spool_rate(1.0, 0.0, tau), v.command_max / tau);
        // At the stop, pushing outward: no motion; pulled back: the lag.
        assert_eq!(v.spool_rate(1.0, v.spool_max, tau), 0.0);
        assert_eq!(v.spool_rate(-1.0, -v.spool_max, tau), 0.0);
        assert_eq!(v.spool_rate(0.0, v.spool_max, tau), -v.spool_max / tau);
        assert!(v.saturated(v.spool_max) && !v.saturated(0.999 * v.spool_max));
        // Without limits nothing is clamped.
        let u = Valve::UNLIMITED;
        assert_eq!(u.command(1e3), 1e3);
        assert_eq!(u.opening(-1e3), -1e3);
        assert!(!u.saturated(1e300));
    }
}
