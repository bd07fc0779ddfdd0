//! H∞ output feedback on the linear quarter car (`kind = "hinf"`), designed by
//! [`crate::linalg::hinfsyn`] on the nominal car and run sampled.
//!
//! # Generalised plant
//!
//! In the relative coordinates ξ = (z_s − z_u, z_s', z_u − z_r, z_u') (which remove the road
//! height's integrator; A and B from the shared linearisation, [`generalised_plant`]), with
//! the road velocity w = z_r' (m/s) as the disturbance, scaled by `road` (m/s), measurement
//! noise n (unit size, scaled by `noise_travel` m and `noise_accel` m/s²) and the force F (N):
//!
//! ```text
//! ξ' = A ξ + E road w + B F
//! z  = (w_a a_s, w_t ξ₁, w_d ξ₃, w_f F),   a_s = C_a ξ + F / m_s
//! y  = (ξ₁ + noise_travel n₁, a_s + noise_accel n₂)        (travel and body acceleration)
//! ```
//!
//! The γ-optimal central controller makes ‖T_zw‖∞ < γ. The body acceleration's measurement
//! depends on F (D22 = (0, 1/m_s)ᵀ); the design is made for D22 = 0 and the controller
//! subtracts the known feedthrough of its own held command from the measurement (exact loop
//! shift: the controller sees y − D22 F, which is what it was designed for). The controller
//! (A_K, B_K, C_K) is discretised at the sample period T by the exact zero-order hold of its
//! input — ξ_K(k+1) = A_d ξ_K(k) + B_d y(k), F(k) = C_K ξ_K(k), clamped to ±`force_max`.

use nalgebra::{DMatrix, SMatrix, SVector};

use crate::SimError;
use crate::control::{Context, Controller};
use crate::linalg::{HinfError, expm, hinfsyn};
use crate::linear::jacobian::linearise;
use crate::plant::{QuarterCar, QuarterCarParams};
use crate::signal::SignalInfo;

/// The weights of the H∞ problem (keys of `kind = "hinf"`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HinfWeights {
    /// Body acceleration weight w_a, s²/m.
    pub accel: f64,
    /// Travel weight w_t, 1/m.
    pub travel: f64,
    /// Tyre deflection weight w_d, 1/m.
    pub tyre: f64,
    /// Force weight w_f, 1/N.
    pub force: f64,
    /// Road velocity scale, m/s.
    pub road: f64,
    /// Travel measurement noise, m.
    pub noise_travel: f64,
    /// Acceleration measurement noise, m/s².
    pub noise_accel: f64,
}

/// The designed, discretised H∞ controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HinfLaw {
    /// The achieved bound ‖T_zw‖∞ < γ.
    pub gamma: f64,
    /// The continuous controller's A_K (for the linearised closed loop).
    pub ak: SMatrix<f64, 4, 4>,
    /// The continuous controller's B_K (per travel m, per m/s²).
    pub bk: SMatrix<f64, 4, 2>,
    /// Sampled controller state transition A_d.
    pub ad: SMatrix<f64, 4, 4>,
    /// Sampled controller input matrix B_d (per travel m, per m/s²).
    pub bd: SMatrix<f64, 4, 2>,
    /// Output row C_K, N per controller state.
    pub ck: SMatrix<f64, 1, 4>,
    /// Feedthrough of the force into the measured acceleration, 1/m_s (per N).
    pub accel_per_force: f64,
    /// Force limit, N.
    pub force_max: f64,
}

/// The generalised plant of the module doc: (A, B, C, D) with inputs (w, n₁, n₂, F) and
/// outputs (z₁..z₄, y₁, y₂), D22 left out (zero). A, B and the body acceleration's row are the
/// shared linearisation of the car ([`linearise`], absolute x = (z_s, z_s', z_u, z_u'), road
/// height r and velocity w) in ξ = T x − e₃ r:
///
/// ```text
/// A_ξ = T A T⁻¹,   B_ξ = T B,   E_ξ = T G_v − e₃,   (C_a, D_a) = row 2 of (A_ξ, B_ξ)
/// ```
///
/// (the road height drops out: the raised car at rest, x = (r, 0, r, 0), has ξ = 0 and x' = 0).
pub fn generalised_plant(p: &QuarterCarParams, w: &HinfWeights) -> [DMatrix<f64>; 4] {
    let lin = linearise(&QuarterCar { p: *p });
    // ξ = T x (+ the road term): T has ξ₁ = z_s − z_u; T⁻¹ has z_s = ξ₁ + ξ₃.
    let t = SMatrix::<f64, 4, 4>::new(
        1.0, 0.0, -1.0, 0.0, //
        0.0, 1.0, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    );
    let t_inv = SMatrix::<f64, 4, 4>::new(
        1.0, 0.0, 1.0, 0.0, //
        0.0, 1.0, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    );
    let a_xi = t * lin.a * t_inv;
    let b_xi = t * SVector::<f64, 4>::from_fn(|i, _| lin.b_u[(i, 0)]);
    let mut e_xi = t * SVector::<f64, 4>::from_fn(|i, _| lin.b_r[(i, 1)]);
    e_xi[2] -= 1.0;
    let a = DMatrix::from_fn(4, 4, |i, j| a_xi[(i, j)]);
    let mut b = DMatrix::zeros(4, 4);
    for i in 0..4 {
        b[(i, 0)] = e_xi[i] * w.road;
        b[(i, 3)] = b_xi[i];
    }
    let mut c = DMatrix::zeros(6, 4);
    let mut d = DMatrix::zeros(6, 4);
    for j in 0..4 {
        c[(0, j)] = w.accel * a_xi[(1, j)];
        c[(5, j)] = a_xi[(1, j)];
    }
    c[(1, 0)] = w.travel;
    c[(2, 2)] = w.tyre;
    c[(4, 0)] = 1.0;
    d[(0, 3)] = w.accel * b_xi[1];
    d[(3, 3)] = w.force;
    d[(4, 1)] = w.noise_travel;
    d[(5, 2)] = w.noise_accel;
    [a, b, c, d]
}

impl HinfLaw {
    /// Designs the law for the nominal car `p` and samples it at `period` s.
    ///
    /// # Errors
    ///
    /// The synthesis error (a broken assumption, e.g. w_a = w_f = 0 makes D12 rank deficient).
    pub fn new(
        p: &QuarterCarParams,
        w: &HinfWeights,
        period: f64,
        force_max: f64,
    ) -> Result<Self, HinfError> {
        let [a, b, c, d] = generalised_plant(p, w);
        let design = hinfsyn(&a, &b, &c, &d, 2, 1)?;
        let [ak, bk, ck, _] = &design.k;
        // Exact ZOH of the measurement: exp([[A_K, B_K], [0, 0]] T).
        let mut aug = SMatrix::<f64, 6, 6>::zeros();
        for i in 0..4 {
            for j in 0..4 {
                aug[(i, j)] = ak[(i, j)] * period;
            }
            for j in 0..2 {
                aug[(i, 4 + j)] = bk[(i, j)] * period;
            }
        }
        let e = expm(&aug);
        Ok(Self {
            gamma: design.gamma,
            ak: SMatrix::<f64, 4, 4>::from_fn(|i, j| ak[(i, j)]),
            bk: SMatrix::<f64, 4, 2>::from_fn(|i, j| bk[(i, j)]),
            ad: e.fixed_view::<4, 4>(0, 0).into(),
            bd: e.fixed_view::<4, 2>(0, 4).into(),
            ck: SMatrix::<f64, 1, 4>::from_fn(|_, j| ck[(0, j)]),
            accel_per_force: 1.0 / p.ms,
            force_max,
        })
    }
}

/// The sampled H∞ controller with its state.
#[derive(Debug, Clone, Copy)]
pub struct Hinf {
    law: HinfLaw,
    state: SVector<f64, 4>,
    force: f64,
    held: f64,
}

impl Hinf {
    /// The controller of a designed law, at rest.
    pub fn new(law: HinfLaw) -> Self {
        Self {
            law,
            state: SVector::zeros(),
            force: 0.0,
            held: 0.0,
        }
    }
}

const SIGNALS: [SignalInfo; 1] = [SignalInfo::new("f_hinf", "N", "unclamped H∞ force C_K ξ_K")];

impl Controller<4, QuarterCar> for Hinf {
    fn update(&mut self, cx: &Context<'_, 4, QuarterCar>) -> Result<f64, SimError> {
        let c = &cx.y.corners[0];
        // The measured acceleration holds the command since the last sample: remove it.
        let y = SVector::<f64, 2>::new(
            c.susp_travel,
            cx.y.sprung_accel - self.law.accel_per_force * self.held,
        );
        self.force = (self.law.ck * self.state)[0];
        self.state = self.law.ad * self.state + self.law.bd * y;
        self.held = self.force.clamp(-self.law.force_max, self.law.force_max);
        Ok(self.held)
    }
    fn signals(&self) -> &'static [SignalInfo] {
        &SIGNALS
    }
    fn signal_values(&self, out: &mut [f64]) {
        out[0] = self.force;
    }
    fn desired_force(&self) -> Option<f64> {
        Some(self.force)
    }
}
