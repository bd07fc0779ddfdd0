//! Every corner model's [`LqModel`] from the one shared linearisation: the quarter car, the half
//! and full car, and any of them behind corner actuators
//! ([`Actuated`](crate::plant::Actuated)), each a [`CornerModel`] with one force and one road
//! under each corner. Linearised at rest by the central differences of [`crate::linear`],
//! taken from the rest state on the current road, with the quarter car's stage cost averaged
//! over the corners. The quarter car's analytic form ([`LqCar`](crate::control::LqCar)) is this
//! model's test oracle.
//!
//! # Prediction model
//!
//! The controller's model `P` is linearised at rest by the shared central differences (exact
//! up to rounding: it is linear in the forces and road, and the multi-corner models' sin θ /
//! sin φ kinematics are flat to second order): x' = A x + B f + G r + G_v r' with the C
//! corner forces f (N), road heights r (m) and road velocities r' (m/s; G_v ≠ 0 only under a
//! damped tyre). Its state is taken relative to the static equilibrium on the current road,
//! x̃ = x − M r with M = −A⁻¹ G (the rest state for road heights r), so that a road that
//! stands still costs nothing and the road enters through its velocity w = r' (A M = −G):
//!
//! ```text
//! x̃' = A x̃ + B f + E w,   E = G_v − M,   exp([[A, B, E], [0, 0, 0]] T) = [[A_d, B_d, E_d], …]
//! ```
//!
//! (exact zero-order hold of f and of the mean road velocity over each sample T; the
//! multi-corner models' tyres are undamped springs, E = −M with no G_v term at all.)
//!
//! # Cost and constraints
//!
//! Per sample, the mean over the corners of the quarter car's stage cost,
//! ℓ = (1/C) Σ_i (w_a a_i² + w_t t_i² + w_d d_i² + w_f f_i²), with a_i the vertical acceleration
//! of body corner i, t_i the travel and d_i the tyre deflection, each measured from the static
//! equilibrium on the current road (linear in x̃ and f). As for the quarter car, the DARE of
//! the same discrete problem gives the LQR gain f = −K x̃ and the MPC's terminal cost, so with
//! no active constraint and no preview the MPC's first move is the LQR command. The soft rows
//! are the absolute travel z_si − z_ui and the dynamic tyre force
//! k_t,i (z_ui − r_i) [+ b_t,i (z_ui' − r_i')] (module doc of [`super::model`]); their states are
//! scaled in the QPs (`mpc/scaling.rs`).

use nalgebra::{DMatrix, SMatrix, SVector};

use crate::control::lq::car::LqWeights;
use crate::control::lq::model::LqModel;
use crate::linalg::{RiccatiError, dlqr};
use crate::linear::jacobian::{jacobian, linearise, state_step};
use crate::plant::{CornerModel, Wheels};

impl<const N: usize, const C: usize> LqModel<N, C> {
    /// Linearises and discretises the corner model `plant` at period `period` (s) and solves
    /// its DARE.
    ///
    /// # Errors
    ///
    /// The DARE's error (R must be positive definite: w_a > 0 or w_f > 0).
    pub fn linearised<P>(plant: &P, w: &LqWeights, period: f64) -> Result<Self, RiccatiError>
    where
        P: CornerModel<N, C>,
        P::Road: Wheels,
    {
        let flat = P::Road::default();
        let tyres = plant.tyres();
        let damped = tyres.iter().any(|t| t.damping.is_some());
        // The shared linearisation; the road enters through the heights (even columns) and,
        // under a damped tyre, the velocities (odd columns).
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
        // E = G_v − M; a spring tyre has no G_v, and no +0.0 is added to −M.
        let e_road = |i: usize, j: usize| {
            if damped {
                lin.b_r[(i, 2 * j + 1)] - rest[(i, j)]
            } else {
                -rest[(i, j)]
            }
        };

        // Exact ZOH of (f, w) through the augmented exponential (dynamic size: N + 2C).
        let m = N + 2 * C;
        let mut aug = DMatrix::<f64>::zeros(m, m);
        for i in 0..N {
            for j in 0..N {
                aug[(i, j)] = a[(i, j)] * period;
            }
            for j in 0..C {
                aug[(i, N + j)] = b[(i, j)] * period;
                aug[(i, N + C + j)] = e_road(i, j) * period;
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
        let wheel_velocity = rows(&|x| SVector::from_fn(|i, _| motion(x).vu[i]));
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
        let y = plant.outputs(&x0, &P::Input::default(), &flat);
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
            wheel,
            wheel_velocity,
            tyres,
            static_load: core::array::from_fn(|i| y.corners[i].static_load),
            rest,
        })
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{SMatrix, SVector};

    use super::*;
    use crate::control::LqCar;
    use crate::linalg::expm;
    use crate::plant::{QuarterCar, QuarterCarParams, RoadSample, params};

    const W: LqWeights = LqWeights {
        accel: 1.0,
        travel: 1e4,
        tyre: 1e5,
        force: 1e-8,
    };

    /// ξ = T x̃ (the raised car at rest, M = (1, 0, 1, 0), has ξ = 0): ξ₁ = x̃₁ − x̃₃.
    const T: SMatrix<f64, 4, 4> = SMatrix::<f64, 4, 4>::new(
        1.0, 0.0, -1.0, 0.0, //
        0.0, 1.0, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    );

    fn close<const R: usize, const K: usize>(
        what: &str,
        got: &SMatrix<f64, R, K>,
        want: &SMatrix<f64, R, K>,
    ) {
        let err = (got - want).norm();
        assert!(err <= 1e-9 * want.norm(), "{what}: {got} vs {want} ({err})");
    }

    /// The quarter car's model from the shared linearisation is the analytic one of
    /// [`LqCar`] (the test oracle, written out in ξ) after the change of coordinates ξ = T x̃:
    /// continuous and sampled A, B, E, the stage cost, S, K as a map of the absolute state,
    /// the constraint rows and offsets — undamped and damped tyre.
    #[test]
    fn quarter_car_is_its_analytic_model() {
        for bt in [0.0, 500.0, 3000.0] {
            let p = QuarterCarParams {
                bt,
                ..params::HASHEMIPOUR_2014.car
            };
            let period = 5e-3;
            let car = QuarterCar { p };
            let lq = LqModel::linearised(&car, &W, period).unwrap();
            let want = LqCar::new(&p, &W, period).unwrap();
            let t_inv = T.try_inverse().unwrap();
            close(
                "M",
                &lq.rest,
                &SMatrix::<f64, 4, 1>::new(1.0, 0.0, 1.0, 0.0),
            );
            // Continuous: ξ' = T A T⁻¹ ξ + T B F + T (G_v − M) w.
            let lin = linearise(&car);
            let b = SVector::<f64, 4>::from_fn(|i, _| lin.b_u[(i, 0)]);
            let e = SVector::<f64, 4>::from_fn(|i, _| lin.b_r[(i, 1)]) - lq.rest;
            let mut got = SMatrix::<f64, 4, 6>::zeros();
            got.fixed_view_mut::<4, 4>(0, 0)
                .copy_from(&(T * lin.a * t_inv));
            got.set_column(4, &(T * b));
            got.set_column(5, &(T * e));
            let cont = LqCar::continuous(&p);
            close("continuous [A B E]", &got, &cont);
            // The model's own sampling equals the exponential of the continuous model.
            let mut aug = SMatrix::<f64, 6, 6>::zeros();
            aug.fixed_view_mut::<4, 4>(0, 0)
                .copy_from(&(lin.a * period));
            aug.fixed_view_mut::<4, 1>(0, 4).copy_from(&(b * period));
            aug.fixed_view_mut::<4, 1>(0, 5).copy_from(&(e * period));
            let ex = expm(&aug);
            close("A_d vs exp", &lq.ad, &ex.fixed_view::<4, 4>(0, 0).into());
            close("A_d", &(T * lq.ad * t_inv), &want.ad);
            close("B_d", &(T * lq.bd), &want.bd);
            close("E_d", &(T * lq.ed), &want.ed);
            // x̃ᵀ Q x̃ = ξᵀ T⁻ᵀ Q T⁻¹ ξ, x̃ᵀ N f = ξᵀ T⁻ᵀ N f.
            close("Q", &(t_inv.transpose() * lq.q * t_inv), &want.q);
            close("N", &(t_inv.transpose() * lq.n), &want.n);
            close("R", &lq.r, &SMatrix::from_element(want.r));
            close("S", &lq.s, &(T.transpose() * want.s * T));
            // f = −K_ξ ξ = −K_ξ T x̃.
            close("K", &lq.k, &(want.k * T));
            close(
                "travel",
                &lq.travel,
                &SMatrix::<f64, 1, 4>::new(1.0, 0.0, -1.0, 0.0),
            );
            let tyre = lq.tyre_row(&lq.wheel, &lq.wheel_velocity, 0);
            close(
                "tyre row",
                &tyre,
                &SMatrix::<f64, 1, 4>::new(0.0, 0.0, p.kt, p.bt),
            );
            assert_eq!(lq.heights_needed(10), 11);
            // Offsets: no travel offset, the tyre damper's −b_t w (the oracle's tyre force).
            let r = [0.03, 0.05].map(SVector::<f64, 1>::new);
            let (o_t, o_f) = lq.offsets(&r, 0);
            let w = (0.05 - 0.03) / period;
            assert!(o_t[0].abs() < 1e-12, "{o_t}");
            let f_t = want.tyre_force(&SVector::zeros(), w);
            assert!((o_f[0] - f_t).abs() <= 1e-9 * p.kt * 0.05, "{o_f} vs {f_t}");
            assert_eq!(lq.static_load, [want.static_load()]);
            // x̃ of a state on a raised road is the oracle's ξ mapped back.
            let x = SVector::<f64, 4>::new(0.013, -0.2, 0.004, 0.7);
            let road = RoadSample {
                height: 0.0021,
                velocity: 0.3,
            };
            let xi = LqCar::state(x.as_slice(), &road);
            let got = T * lq.deviation(&x, &[road]);
            assert!((got - xi).amax() < 1e-12, "{got} vs {xi}");
        }
    }
}
