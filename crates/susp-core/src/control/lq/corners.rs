//! The multi-corner models' (full car, half car) way of providing their [`LqModel`]: the
//! plant linearised at rest by the shared central differences, taken from the rest state on
//! the current road, with the quarter car's stage cost averaged over the corners.
//!
//! # Prediction model
//!
//! The controller's model `P` ([`MultiCorner`]) is linearised at rest by the shared central
//! differences of [`crate::linear`] (exact up to rounding: it is linear in the forces and road
//! heights, and the sin θ / sin φ kinematics are flat to second order): x' = A x + B f + G r
//! with the C corner forces f (N)
//! and road heights r (m). Its state is taken relative to the static equilibrium on the
//! current road, x̃ = x − M r with M = −A⁻¹ G (the rest state for road heights r), so that a
//! road that stands still costs nothing and the road enters through its velocity w = r':
//!
//! ```text
//! x̃' = A x̃ + B f + E w,   E = −M,     exp([[A, B, E], [0, 0, 0]] T) = [[A_d, B_d, E_d], …]
//! ```
//!
//! (exact zero-order hold of f and of the mean road velocity over each sample T; the corner
//! models' tyres are undamped springs, so r' enters only through x̃.)
//!
//! # Cost and constraints
//!
//! Per sample, the mean over the corners of the quarter car's stage cost,
//! ℓ = (1/C) Σ_i (w_a a_i² + w_t t_i² + w_d d_i² + w_f f_i²), with a_i the vertical acceleration
//! of body corner i, t_i the travel and d_i the tyre deflection, each measured from the static
//! equilibrium on the current road (linear in x̃ and f). As for the quarter car, the DARE of
//! the same discrete problem gives the LQR gain f = −K x̃ and the MPC's terminal cost, so with
//! no active constraint and no preview the MPC's first move is the LQR command. The soft rows
//! are the absolute travel z_si − z_ui and the tyre force k_t,i (z_ui − r_i); their states are
//! scaled in the QPs (`mpc/scaling.rs`).

use nalgebra::{DMatrix, SMatrix, SVector};

use crate::control::lq::car::LqWeights;
use crate::control::lq::model::{LqModel, QpOrder, RoadEntry};
use crate::linalg::{RiccatiError, dlqr};
use crate::linear::jacobian::{jacobian, linearise, state_step};
use crate::plant::RoadSample;
use crate::plant::corner::MultiCorner;
use crate::signal::InputVector;

impl<const N: usize, const C: usize> LqModel<N, C>
where
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    /// Linearises and discretises `plant` at period `period` (s) and solves its DARE.
    ///
    /// # Errors
    ///
    /// The DARE's error (R must be positive definite: w_a > 0 or w_f > 0).
    pub fn corners<P: MultiCorner<N, C>>(
        plant: &P,
        w: &LqWeights,
        period: f64,
    ) -> Result<Self, RiccatiError> {
        let flat = <[RoadSample; C]>::default();
        let zero = [0.0; C];
        // The shared linearisation; the road enters through the heights (even columns).
        let lin = linearise(plant);
        let x0 = lin.x0;
        let a = lin.a;
        let b = SMatrix::<f64, N, C>::from_fn(|i, j| lin.b_u[(i, j)]);
        let g = SMatrix::<f64, N, C>::from_fn(|i, j| lin.b_r[(i, 2 * j)]);
        // Dynamic storage: a const-generic LU would need DimMin bounds on every caller.
        let dyn_a = DMatrix::from_fn(N, N, |i, j| a[(i, j)]);
        let dyn_g = DMatrix::from_fn(N, C, |i, j| g[(i, j)]);
        let m_rest = dyn_a
            .lu()
            .solve(&dyn_g)
            .ok_or(RiccatiError::NonFinite { matrix: "a" })?;
        let rest = SMatrix::<f64, N, C>::from_fn(|i, j| -m_rest[(i, j)]);

        // Exact ZOH of (f, w) through the augmented exponential (dynamic size: N + 2C).
        let m = N + 2 * C;
        let mut aug = DMatrix::<f64>::zeros(m, m);
        for i in 0..N {
            for j in 0..N {
                aug[(i, j)] = a[(i, j)] * period;
            }
            for j in 0..C {
                aug[(i, N + j)] = b[(i, j)] * period;
                aug[(i, N + C + j)] = -rest[(i, j)] * period;
            }
        }
        let e = aug.exp();
        let ad = SMatrix::<f64, N, N>::from_fn(|i, j| e[(i, j)]);
        let bd = SMatrix::<f64, N, C>::from_fn(|i, j| e[(i, N + j)]);
        let ed = SMatrix::<f64, N, C>::from_fn(|i, j| e[(i, N + C + j)]);

        // Corner kinematics as linear maps of x (exact at rest to second order).
        let motion = |x: &SVector<f64, N>| plant.motion(x);
        let rows = |pick: &dyn Fn(&SVector<f64, N>) -> SVector<f64, C>| {
            jacobian::<C, N>(
                |j| state_step(x0[j], ""),
                |j, h| {
                    let mut x = x0;
                    x[j] += h;
                    pick(&x)
                },
            )
        };
        let travel = rows(&|x| {
            let m = motion(x);
            SVector::from_fn(|i, _| m.zs[i] - m.zu[i])
        });
        let wheel = rows(&|x| SVector::from_fn(|i, _| motion(x).zu[i]));
        let corner_velocity = rows(&|x| SVector::from_fn(|i, _| motion(x).vs[i]));
        // Corner accelerations a = J_v x' = J_v (A x̃ + B f) at a standing road.
        let (ca, da) = (corner_velocity * a, corner_velocity * b);

        let c = C as f64;
        let q = (ca.transpose() * ca * w.accel
            + travel.transpose() * travel * w.travel
            + wheel.transpose() * wheel * w.tyre)
            / c;
        let q = (q + q.transpose()) * 0.5;
        let n = ca.transpose() * da * (w.accel / c);
        let r = (da.transpose() * da * w.accel + SMatrix::<f64, C, C>::identity() * w.force) / c;
        let r = (r + r.transpose()) * 0.5;
        // F = v − R⁻¹Nᵀx̃ removes the cross term (see `car.rs`).
        let r_inv = r.try_inverse().ok_or(RiccatiError::RNotPositiveDefinite {
            matrix: "r",
            min_eigenvalue: 0.0,
        })?;
        let nr = r_inv * n.transpose();
        let a_t = ad - bd * nr;
        let qt = q - n * nr;
        let qt = (qt + qt.transpose()) * 0.5;
        let sol = dlqr(&a_t, &bd, &qt, &r)?;
        let y = plant.outputs(&x0, &zero, &flat);
        let corners = plant.corners();
        Ok(Self {
            period,
            ad,
            bd,
            ed,
            q,
            n,
            r,
            k: sol.k + nr,
            s: sol.s,
            travel,
            tyre: wheel,
            tyre_gain: core::array::from_fn(|i| corners[i].kt),
            static_load: core::array::from_fn(|i| y.corners[i].static_load),
            road: RoadEntry::Rest { rest },
            scaled: true,
            order: QpOrder::Corners,
        })
    }
}
