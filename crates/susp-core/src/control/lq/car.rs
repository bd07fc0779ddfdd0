//! The sampled linear-quadratic problem of the quarter car in its analytic form: the test
//! oracle of the model every LQ law runs on, [`LqModel::linearised`] of the quarter car
//! (`linearised.rs`; the tests there compare the two after the change of coordinates between ξ
//! and x̃ = x − M r), and the home of the stage-cost weights.
//!
//! # Prediction model
//!
//! In relative coordinates ξ = (z_s − z_u, z_s', z_u − z_r, z_u') (travel, body velocity, tyre
//! deflection, wheel velocity; m, m/s) with actuator force F (N) and road velocity w = z_r' (m/s),
//! Newton's laws for the two masses give
//!
//! ```text
//! ξ₁' = ξ₂ − ξ₄
//! ξ₂' = (−k_s ξ₁ − b_s (ξ₂ − ξ₄) + F) / m_s
//! ξ₃' = ξ₄ − w
//! ξ₄' = ( k_s ξ₁ + b_s (ξ₂ − ξ₄) − k_t ξ₃ − b_t (ξ₄ − w) − F) / m_u
//! ```
//!
//! i.e. ξ' = A ξ + B F + E w. The absolute height is not a state, so (A, B) has no uncontrollable
//! integrator and the DARE below is well posed. F and w are held over each sample period T
//! (w at the road's mean velocity (z_r(t+T) − z_r(t))/T, which keeps ξ₃ exact at the samples), and
//! the exact zero-order-hold discretisation is
//!
//! ```text
//! exp([[A, B, E], [0, 0, 0]] T) = [[A_d, B_d, E_d], [0, I, 0], …]
//! ```
//!
//! # Cost
//!
//! Per sample, ℓ = w_a a² + w_t ξ₁² + w_d ξ₃² + w_f F² with the body acceleration
//! a = C_a ξ + D_a F, C_a = (−k_s, −b_s, 0, b_s)/m_s, D_a = 1/m_s (its value at the sample, the
//! start of the hold interval). In quadratic form ℓ = ξᵀQξ + 2ξᵀN F + R F² with
//! Q = w_a C_aᵀC_a + diag(w_t, 0, w_d, 0), N = w_a C_aᵀ D_a, R = w_a D_a² + w_f.
//!
//! The infinite-horizon optimum F = −K ξ comes from the DARE after removing the cross term
//! (F = v − R⁻¹Nᵀξ): Ã = A_d − B_d R⁻¹Nᵀ, Q̃ = Q − N R⁻¹ Nᵀ (a Schur complement of the positive
//! semidefinite stage matrix, so Q̃ ⪰ 0), K = K̃ + R⁻¹Nᵀ, and the same S is the MPC's terminal
//! cost ξ_Hᵀ S ξ_H, so the unconstrained finite-horizon MPC equals this LQR exactly.

use nalgebra::{Const, SMatrix, SVector};

#[cfg(doc)]
use crate::control::LqModel;

use crate::linalg::{RiccatiError, dlqr, expm};
use crate::plant::{QuarterCarParams, RoadSample};

/// Stage-cost weights (keys `w_accel`, `w_travel`, `w_tyre`, `w_force`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqWeights {
    /// Body acceleration weight w_a, s⁴/m².
    pub accel: f64,
    /// Suspension travel weight w_t, 1/m².
    pub travel: f64,
    /// Tyre deflection weight w_d, 1/m².
    pub tyre: f64,
    /// Force weight w_f, 1/N².
    pub force: f64,
}

/// The discretised quarter car with its quadratic stage cost and LQR solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqCar {
    /// Nominal parameters.
    pub p: QuarterCarParams,
    /// Sample period T, s.
    pub period: f64,
    /// State transition A_d.
    pub ad: SMatrix<f64, 4, 4>,
    /// Force input B_d, per N.
    pub bd: SVector<f64, 4>,
    /// Road-velocity input E_d, per m/s.
    pub ed: SVector<f64, 4>,
    /// State weight Q.
    pub q: SMatrix<f64, 4, 4>,
    /// Cross weight N.
    pub n: SVector<f64, 4>,
    /// Force weight R, 1/N².
    pub r: f64,
    /// LQR gain K (F = −K ξ), N per state unit.
    pub k: SMatrix<f64, 1, 4>,
    /// DARE solution S (terminal cost).
    pub s: SMatrix<f64, 4, 4>,
}

impl LqCar {
    /// Discretises the nominal car at period `period` (s) and solves its DARE.
    ///
    /// # Errors
    ///
    /// The DARE's own error when its preconditions fail (R must be positive: w_a > 0 or
    /// w_f > 0).
    pub fn new(p: &QuarterCarParams, w: &LqWeights, period: f64) -> Result<Self, RiccatiError> {
        let e = expm(&(Self::continuous(p).resize_generic(Const::<6>, Const::<6>, 0.0) * period));
        let ad: SMatrix<f64, 4, 4> = e.fixed_view::<4, 4>(0, 0).into();
        let bd: SVector<f64, 4> = e.fixed_view::<4, 1>(0, 4).into();
        let ed: SVector<f64, 4> = e.fixed_view::<4, 1>(0, 5).into();

        let ms = p.ms;
        let ca = SVector::<f64, 4>::new(-p.ks / ms, -p.bs / ms, 0.0, p.bs / ms);
        let da = 1.0 / ms;
        let mut q = ca * ca.transpose() * w.accel;
        q[(0, 0)] += w.travel;
        q[(2, 2)] += w.tyre;
        let n = ca * (w.accel * da);
        let r = w.accel * da * da + w.force;
        // NaN fails this test too.
        if r.is_nan() || r <= 0.0 {
            return Err(RiccatiError::RNotPositiveDefinite {
                matrix: "r",
                min_eigenvalue: r,
            });
        }
        let nr = n / r;
        let a_t = ad - bd * nr.transpose();
        let qt = q - n * nr.transpose();
        let qt = (qt + qt.transpose()) * 0.5;
        let sol = dlqr(&a_t, &bd, &qt, &SMatrix::<f64, 1, 1>::new(r))?;
        Ok(Self {
            p: *p,
            period,
            ad,
            bd,
            ed,
            q,
            n,
            r,
            k: sol.k + nr.transpose(),
            s: sol.s,
        })
    }

    /// The continuous model [A, B, E] of the module doc (rows ξ₁'..ξ₄'; columns ξ₁..ξ₄, F, w).
    pub fn continuous(p: &QuarterCarParams) -> SMatrix<f64, 4, 6> {
        let (ms, mu) = (p.ms, p.mu);
        #[rustfmt::skip]
        let m = SMatrix::<f64, 4, 6>::from_row_slice(&[
            0.0,        1.0,        0.0,        -1.0,                0.0,       0.0,
            -p.ks / ms, -p.bs / ms, 0.0,        p.bs / ms,           1.0 / ms,  0.0,
            0.0,        0.0,        0.0,        1.0,                 0.0,       -1.0,
            p.ks / mu,  p.bs / mu,  -p.kt / mu, -(p.bs + p.bt) / mu, -1.0 / mu, p.bt / mu,
        ]);
        m
    }

    /// Relative state ξ of absolute plant state x = (z_s, z_s', z_u, z_u') on `road`.
    pub fn state(x: &[f64], road: &RoadSample) -> SVector<f64, 4> {
        SVector::from([x[0] - x[2], x[1], x[2] - road.height, x[3]])
    }

    /// The unconstrained LQR force −K ξ, N.
    pub fn lqr_force(&self, xi: &SVector<f64, 4>) -> f64 {
        -(self.k * xi)[0]
    }

    /// Dynamic tyre force k_t ξ₃ + b_t (ξ₄ − w) (positive unloads the tyre), N.
    pub fn tyre_force(&self, xi: &SVector<f64, 4>, w: f64) -> f64 {
        self.p.kt * xi[2] + self.p.bt * (xi[3] - w)
    }

    /// Static tyre load (m_s + m_u) g, N.
    pub fn static_load(&self) -> f64 {
        (self.p.ms + self.p.mu) * crate::GRAVITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{Plant, QuarterCar};

    fn params() -> QuarterCarParams {
        QuarterCarParams {
            ms: 290.0,
            mu: 59.0,
            ks: 16_812.0,
            bs: 1_000.0,
            kt: 190_000.0,
            bt: 500.0,
            suspension: crate::plant::Suspension::LINEAR,
        }
    }

    const W: LqWeights = LqWeights {
        accel: 1.0,
        travel: 1e4,
        tyre: 1e5,
        force: 1e-8,
    };

    /// The discrete model agrees with a fine RK4 integration of the plant itself (an
    /// independent truth: the plant's own derivative, absolute coordinates), over one period
    /// with held force and a ramp road (constant velocity w).
    #[test]
    fn zoh_matches_fine_integration() {
        let p = params();
        let period = 0.01;
        let car = LqCar::new(&p, &W, period).unwrap();
        let plant = QuarterCar { p };
        let (f, w) = (800.0, 0.3);
        let mut x = SVector::<f64, 4>::new(0.01, -0.2, 0.003, 0.5);
        let road0 = RoadSample {
            height: 0.002,
            velocity: w,
        };
        let xi0 = LqCar::state(x.as_slice(), &road0);
        let n = 10_000;
        let h = period / n as f64;
        let road = |t: f64| RoadSample {
            height: 0.002 + w * t,
            velocity: w,
        };
        for i in 0..n {
            let t = i as f64 * h;
            let d = |t: f64, x: &SVector<f64, 4>| plant.derivative(x, &f, &road(t));
            let k1 = d(t, &x);
            let k2 = d(t + h / 2.0, &(x + k1 * (h / 2.0)));
            let k3 = d(t + h / 2.0, &(x + k2 * (h / 2.0)));
            let k4 = d(t + h, &(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        let want = LqCar::state(x.as_slice(), &road(period));
        let got = car.ad * xi0 + car.bd * f + car.ed * w;
        assert!((got - want).norm() < 1e-10, "{got} vs {want}");
    }

    /// K and S satisfy the Riccati equation of the problem *with* the cross term:
    /// K = (R + BᵀSB)⁻¹(BᵀSA + Nᵀ), S = Q + AᵀSA − (AᵀSB + N) K.
    #[test]
    fn gain_solves_cross_term_riccati() {
        let car = LqCar::new(&params(), &W, 0.005).unwrap();
        let (a, b, s) = (car.ad, car.bd, car.s);
        let denom = car.r + (b.transpose() * s * b)[0];
        let k = (b.transpose() * s * a + car.n.transpose()) / denom;
        assert!(
            (k - car.k).norm() <= 1e-8 * car.k.norm(),
            "{k} vs {}",
            car.k
        );
        let res = car.q + a.transpose() * s * a - (a.transpose() * s * b + car.n) * car.k - s;
        assert!(res.norm() <= 1e-8 * s.norm(), "residual {}", res.norm());
    }

    #[test]
    fn zero_force_cost_needs_accel_weight() {
        let w = LqWeights {
            accel: 0.0,
            force: 0.0,
            ..W
        };
        assert!(LqCar::new(&params(), &w, 0.01).is_err());
    }
}
