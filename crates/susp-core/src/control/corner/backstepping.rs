//! Backstepping with a travel-dependent nonlinear filter (IFAC 2008, eqs. 9–21), for
//! any multi-corner plant (written for the full car; the half car uses the same law).
//!
//! ```text
//! ξ    = Σ κ_i z_ui                      weighted wheel height (κ_i normalised to Σ κ_i = 1)
//! ζ    = z − ξ                           "suspension travel" of the CG
//! φ(ζ) = 0 for |ζ| ≤ m1, ((|ζ| − m1)/m2)² outside         (eq. 12)
//! ε(ζ) = ε0 + κ φ(ζ)                     filter bandwidth, rad/s
//! ξ̄'   = ε(ζ) (ξ − ξ̄)                    nonlinear filter (eq. 10)
//! z1   = z − ξ̄,   α1 = −c1 z1 − ε(ζ) ζ,   z2 = z' − α1        (eqs. 9, 14)
//! z''  = α1' − z1 − c2 z2                 heave demand, so that
//! z1'  = −(c1 + ε) z1 + z2,   z2' = −z1 − c2 z2               (eqs. 15, 18)
//! ```
//!
//! with α1' = −c1 z1' − (ε + κ φ'(ζ) ζ) ζ', ζ' = z' − Σ κ_i z_ui'. V = ½ z1² + ½ z2² then
//! decreases as V' = −(c1 + ε) z1² − c2 z2² (eq. 20). The four forces (eq. 17) cancel each
//! corner's wheel coupling W_i = k_si z_ui + b_si z_ui', share the body-side spring and damper
//! forces B_i = k_si z_si + b_si z_si' and the heave demand equally, and split the ζ' term by
//! κ_i, as the paper's Q(x) does:
//!
//! ```text
//! f_i = −W_i + (1/C) Σ_j B_j + m_s [ (1/C)(−c1 z1' − z1 − c2 z2) − (ε + κ φ' ζ) κ_i (z' − z_ui') ]
//! ```
//!
//! Summed, Σ f_i = Σ P_i + m_s z''_demand (P_i the corner suspension forces), which is the heave
//! equation solved for the inputs. Pitch and roll are left to the zero dynamics, as in the
//! paper. With κ = 0 (filter "linear") the bandwidth is the constant ε0.
//!
//! Sign of the forces: up on the body, down on the wheel (`plant/mod.rs`). The filter state is
//! advanced between samples with the held ξ and ε (exact exponential step).

use crate::SimError;
use crate::control::{Context, Controller};
use crate::num::exp;
use crate::plant::RoadSample;
use crate::plant::corner::MultiCorner;
use crate::signal::{InputVector, SignalInfo};

/// Design constants of the law (IFAC 2008, Table 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BacksteppingGains<const C: usize> {
    /// Base filter bandwidth ε0, rad/s.
    pub eps0: f64,
    /// Gain κ of the nonlinearity, rad/s (0: linear filter).
    pub kappa: f64,
    /// Dead-zone half width m1, m.
    pub m1: f64,
    /// Scale m2 of the quadratic growth outside the dead zone, m.
    pub m2: f64,
    /// First-step gain c1, 1/s.
    pub c1: f64,
    /// Second-step gain c2, 1/s.
    pub c2: f64,
    /// Wheel weights κ_i of ξ (normalised to sum to 1 by [`Backstepping::new`]).
    pub weights: [f64; C],
}

impl BacksteppingGains<4> {
    /// Table 2 of IFAC 2008: ε0 = 1.5, κ = 0.0165, m1 = 0.015, m2 = 0.005, c1 = c2 = 1,
    /// κ_i = 0.25.
    pub const IFAC_2008: Self = Self {
        eps0: 1.5,
        kappa: 0.0165,
        m1: 0.015,
        m2: 0.005,
        c1: 1.0,
        c2: 1.0,
        weights: [0.25; 4],
    };
}

impl<const C: usize> BacksteppingGains<C> {
    /// φ(ζ) and its derivative φ'(ζ) (eq. 12).
    pub fn phi(&self, zeta: f64) -> (f64, f64) {
        let excess = zeta.abs() - self.m1;
        if excess <= 0.0 {
            (0.0, 0.0)
        } else {
            let s = excess / self.m2;
            (s * s, 2.0 * s / self.m2 * zeta.signum())
        }
    }
}

/// The backstepping law on plant `P` (its nominal model).
#[derive(Debug, Clone, Copy)]
pub struct Backstepping<P, const C: usize> {
    plant: P,
    g: BacksteppingGains<C>,
    xi_bar: f64,
    /// ξ and ε at the previous sample, for advancing ξ̄ to the current one.
    held: Option<(f64, f64)>,
    log: [f64; 6],
}

impl<P, const C: usize> Backstepping<P, C> {
    /// The law with gains `g` on the nominal model `plant`. The filter starts at ξ̄ = ξ.
    pub fn new(plant: P, mut g: BacksteppingGains<C>) -> Self {
        let sum: f64 = g.weights.iter().sum();
        for w in &mut g.weights {
            *w /= sum;
        }
        Self {
            plant,
            g,
            xi_bar: 0.0,
            held: None,
            log: [0.0; 6],
        }
    }

    /// The filter state ξ̄, m.
    pub fn xi_bar(&self) -> f64 {
        self.xi_bar
    }

    /// The backstepping errors (z1, z2) at the last update, m and m/s.
    pub fn errors(&self) -> (f64, f64) {
        (self.log[4], self.log[5])
    }
}

const SIGNALS: [SignalInfo; 6] = [
    SignalInfo::new("xi", "m", "weighted wheel height ξ = Σ κ_i z_ui"),
    SignalInfo::new("xi_bar", "m", "filtered ξ̄, ξ̄' = (ε0 + κ φ(ζ)) (ξ − ξ̄)"),
    SignalInfo::new("zeta", "m", "CG suspension travel ζ = z − ξ"),
    SignalInfo::new("phi_zeta", "", "filter nonlinearity φ(ζ)"),
    SignalInfo::new("z1", "m", "backstepping error z1 = z − ξ̄"),
    SignalInfo::new("z2", "m/s", "backstepping error z2 = z' − α1"),
];

impl<const N: usize, const C: usize, P: MultiCorner<N, C>> Controller<N, P> for Backstepping<P, C>
where
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<[f64; C], SimError> {
        let g = &self.g;
        let m = self.plant.motion(cx.x);
        let (z, zd) = self.plant.heave(cx.x);
        let xi: f64 = (0..C).map(|i| g.weights[i] * m.zu[i]).sum();
        self.xi_bar = match self.held {
            None => xi,
            Some((xi0, eps0)) => xi0 + (self.xi_bar - xi0) * exp(-eps0 * cx.dt),
        };
        let zeta = z - xi;
        let (phi, dphi) = g.phi(zeta);
        let eps = g.eps0 + g.kappa * phi;
        self.held = Some((xi, eps));

        let z1 = z - self.xi_bar;
        let alpha1 = -g.c1 * z1 - eps * zeta;
        let z2 = zd - alpha1;
        let z1_dot = zd - eps * (xi - self.xi_bar);
        // ∂(ε ζ)/∂ζ, the gain on ζ' in α1'.
        let eps_total = eps + g.kappa * dphi * zeta;
        let ms = self.plant.body_mass();
        let share = 1.0 / C as f64;
        let corners = self.plant.corners();
        let body_mean = share
            * (0..C)
                .map(|j| corners[j].ks * m.zs[j] + corners[j].bs * m.vs[j])
                .sum::<f64>();
        let common = share * (-g.c1 * z1_dot - z1 - g.c2 * z2);
        let mut f = [0.0; C];
        for i in 0..C {
            let wheel = corners[i].ks * m.zu[i] + corners[i].bs * m.vu[i];
            let zeta_part = -eps_total * g.weights[i] * (zd - m.vu[i]);
            f[i] = -wheel + body_mean + ms * (common + zeta_part);
        }
        self.log = [xi, self.xi_bar, zeta, phi, z1, z2];
        Ok(f)
    }

    fn signals(&self) -> &'static [SignalInfo] {
        &SIGNALS
    }

    fn signal_values(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.log);
    }
}
