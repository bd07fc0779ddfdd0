//! MPC and LQR of a multi-corner model (full car, half car): one QP over the C corner forces.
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
//! no active constraint and no preview the MPC's first move is the LQR command.
//!
//! Hard constraints per corner: |f_i| ≤ F_max, |f_i(k) − f_i(k−1)| ≤ Ḟ_max T; soft ones with
//! exact-penalty slacks: |z_si − z_ui| ≤ L (1 + σ) on the absolute travel, and the dynamic tyre
//! force k_t,i (z_ui − r_i) ≤ F_s,i (1 + τ) (no lift-off). For Clarabel the QP is sparse
//! (states kept as variables) and built once; each sample updates q and b in place (presolve
//! off). For the Riccati interior-point solver ([`crate::linalg::lq_ipm`], `solver =
//! "riccati"`) the same problem is posed stage-wise in the same scaled states, each soft row
//! normalised by its limit (travel/L, tyre force/F_s), so a unit slack is the same normalised
//! violation and the minimiser is the same.
//!
//! # Preview
//!
//! A look-ahead sensor reads each wheel's road (its own instance of the scenario's per-wheel
//! road: the rear wheels see the front profile delayed) at t + jT, j ≤ `preview`, with optional
//! seeded Gaussian height noise; beyond it the road is frozen at its last previewed height.

use std::marker::PhantomData;
use std::time::Instant;

use clarabel::solver::{DefaultSolver, NonnegativeConeT, SolverStatus, SupportedConeT, ZeroConeT};
use nalgebra::{DMatrix, SMatrix, SVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::qp::{Rows, Triplets, settings, settings_with_tolerance, solve};
use super::riccati::{status, tolerance};
use super::{MpcConfig, QpRecord, QpSolver};
use crate::SimError;
use crate::control::lq::car::LqWeights;
use crate::control::{Context, Controller};
use crate::linalg::lq_ipm::{IpmSettings, LqProblem, SoftRows, Stage};
use crate::linalg::{RiccatiError, dlqr};
use crate::linear::jacobian::{jacobian, linearise, state_step};
use crate::metrics::MetricSet;
use crate::plant::RoadSample;
use crate::plant::corner::MultiCorner;
use crate::signal::{InputVector, SignalInfo};

/// The sampled linear-quadratic problem of a multi-corner model (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerLq<const N: usize, const C: usize> {
    /// Sample period T, s.
    pub period: f64,
    /// State transition A_d.
    pub ad: SMatrix<f64, N, N>,
    /// Force input B_d, per N.
    pub bd: SMatrix<f64, N, C>,
    /// Road-velocity input E_d, per m/s.
    pub ed: SMatrix<f64, N, C>,
    /// Rest state per road height, M = −A⁻¹ G (x̃ = x − M r).
    pub rest: SMatrix<f64, N, C>,
    /// Corner travels z_si − z_ui as rows of x.
    pub travel: SMatrix<f64, C, N>,
    /// Wheel heights z_ui as rows of x.
    pub wheel: SMatrix<f64, C, N>,
    /// Tyre stiffness k_t per corner, N/m.
    pub kt: [f64; C],
    /// Static tyre load F_s per corner, N.
    pub static_load: [f64; C],
    /// State weight Q.
    pub q: SMatrix<f64, N, N>,
    /// Cross weight N.
    pub n: SMatrix<f64, N, C>,
    /// Force weight R, 1/N².
    pub r: SMatrix<f64, C, C>,
    /// LQR gain K (f = −K x̃).
    pub k: SMatrix<f64, C, N>,
    /// DARE solution S (terminal cost).
    pub s: SMatrix<f64, N, N>,
}

impl<const N: usize, const C: usize> CornerLq<N, C>
where
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    /// Linearises and discretises `plant` at period `period` (s) and solves its DARE.
    ///
    /// # Errors
    ///
    /// The DARE's error (R must be positive definite: w_a > 0 or w_f > 0).
    pub fn new<P: MultiCorner<N, C>>(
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
        // F = v − R⁻¹Nᵀx̃ removes the cross term (see `lq_car.rs`).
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
            rest,
            travel,
            wheel,
            kt: core::array::from_fn(|i| corners[i].kt),
            static_load: core::array::from_fn(|i| y.corners[i].static_load),
            q,
            n,
            r,
            k: sol.k + nr,
            s: sol.s,
        })
    }

    /// Road heights of a sample, m.
    pub fn heights(road: &[RoadSample; C]) -> SVector<f64, C> {
        SVector::from_fn(|i, _| road[i].height)
    }

    /// x̃ = x − M r: the state from the rest state on the road `road`.
    pub fn deviation(&self, x: &SVector<f64, N>, road: &[RoadSample; C]) -> SVector<f64, N> {
        x - self.rest * Self::heights(road)
    }

    /// The unconstrained LQR forces −K x̃, N.
    pub fn lqr_forces(&self, xt: &SVector<f64, N>) -> SVector<f64, C> {
        -(self.k * xt)
    }
}

/// A look-ahead sensor on every wheel (module doc).
pub struct CornerPreview<const C: usize> {
    road: Box<dyn FnMut(f64) -> [RoadSample; C] + Send>,
    noise: Option<(Normal<f64>, ChaCha8Rng)>,
}

impl<const C: usize> CornerPreview<C> {
    /// A sensor reading the per-wheel `road` exactly (`noise` = 0) or with Gaussian height noise
    /// of standard deviation `noise` m (ChaCha8 stream of `seed`, drawn wheel by wheel).
    pub fn new(road: Box<dyn FnMut(f64) -> [RoadSample; C] + Send>, noise: f64, seed: u64) -> Self {
        let noise = (noise > 0.0).then(|| {
            (
                Normal::new(0.0, noise).expect("noise is finite and positive"),
                ChaCha8Rng::seed_from_u64(seed),
            )
        });
        Self { road, noise }
    }

    /// Heights r_j at t + jT for j = 1 … n into `r[j]` (r[0] is the measured road).
    fn heights(&mut self, t: f64, period: f64, n: usize, r: &mut [SVector<f64, C>]) {
        for (j, rj) in r.iter_mut().enumerate().skip(1).take(n) {
            let s = (self.road)(t + j as f64 * period);
            for i in 0..C {
                rj[i] = s[i].height;
                if let Some((dist, rng)) = self.noise.as_mut() {
                    rj[i] += dist.sample(rng);
                }
            }
        }
    }
}

/// Column offsets of the decision variables and row offsets of the constraint blocks.
#[derive(Debug, Clone, Copy)]
struct Layout {
    horizon: usize,
    travel: bool,
    rate_row: usize,
    travel_row: usize,
    tyre_row: usize,
}

impl Layout {
    fn u<const C: usize>(&self, k: usize, i: usize) -> usize {
        C * k + i
    }
    fn x<const N: usize, const C: usize>(&self, k: usize, j: usize) -> usize {
        C * self.horizon + N * (k - 1) + j
    }
    fn sigma<const N: usize, const C: usize>(&self, k: usize, i: usize) -> usize {
        (C + N) * self.horizon + C * (k - 1) + i
    }
    fn tau<const N: usize, const C: usize>(&self, k: usize, i: usize) -> usize {
        let travel = if self.travel { C * self.horizon } else { 0 };
        (C + N) * self.horizon + travel + C * (k - 1) + i
    }
}

/// The MPC (`qp` set) or clamped-LQR (`qp` None) controller of a multi-corner model `P`.
pub struct CornerMpc<P, const N: usize, const C: usize> {
    /// The law is designed for this model type (its values live on in `lq`).
    model: PhantomData<fn() -> P>,
    lq: CornerLq<N, C>,
    force_max: f64,
    force_step: f64,
    travel_limit: Option<f64>,
    preview: usize,
    sensor: Option<CornerPreview<C>>,
    qp: Option<Qp<N, C>>,
    layout: Layout,
    r: Vec<SVector<f64, C>>,
    force: SVector<f64, C>,
    /// The last QP's first forces before the projection onto the hard box, N.
    first: SVector<f64, C>,
    status: SolverStatus,
    iterations: u32,
    slack: (f64, f64),
    record: QpRecord,
}

struct Qp<const N: usize, const C: usize> {
    model: Scaled<N, C>,
    solver: Solver<N, C>,
}

/// The QP on its solver, with the solver's per-sample data.
enum Solver<const N: usize, const C: usize> {
    Clarabel {
        solver: Box<DefaultSolver<f64>>,
        q: Vec<f64>,
        b: Vec<f64>,
        b0: Vec<f64>,
    },
    Riccati {
        problem: Box<LqProblem<N, C, C>>,
        stages: Vec<Stage<N, C, C>>,
        settings: IpmSettings,
        /// The travel limit L the travel rows are normalised by, m.
        travel: f64,
    },
}

/// What one solve gives the controller: status, iterations, the first scaled forces ũ_0 and
/// the normalised travel and tyre slacks at the first predicted sample.
struct Outcome<const C: usize> {
    status: SolverStatus,
    iterations: u32,
    u0: SVector<f64, C>,
    travel: SVector<f64, C>,
    tyre: SVector<f64, C>,
}

impl<P, const N: usize, const C: usize> CornerMpc<P, N, C>
where
    P: MultiCorner<N, C>,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    /// The clamped discrete LQR of `plant` (the controller's model) at `rate` Hz: f = −K x̃,
    /// each force clamped to ±`force_max` N.
    ///
    /// # Errors
    ///
    /// The DARE's error.
    pub fn lqr(plant: P, w: &LqWeights, rate: f64, force_max: f64) -> Result<Self, RiccatiError> {
        Ok(Self::designed_lqr(
            CornerLq::new(&plant, w, 1.0 / rate)?,
            force_max,
        ))
    }

    /// The clamped discrete LQR of an already designed problem `lq` of the model `P` (the
    /// scenario parser solves the DARE while validating the weights and keeps it).
    pub fn designed_lqr(lq: CornerLq<N, C>, force_max: f64) -> Self {
        Self::with(lq, force_max, f64::INFINITY, None, 0, None, None, 0)
    }

    /// The MPC of `plant` at `rate` Hz with travel limit `travel` (m), an optional preview
    /// sensor, and room for `expected_updates` solve times (no allocation in the loop).
    ///
    /// # Errors
    ///
    /// The DARE's error.
    pub fn mpc(
        plant: P,
        cfg: &MpcConfig,
        rate: f64,
        travel: Option<f64>,
        sensor: Option<CornerPreview<C>>,
        expected_updates: usize,
    ) -> Result<Self, RiccatiError> {
        let lq = CornerLq::new(&plant, &cfg.weights, 1.0 / rate)?;
        Ok(Self::designed_mpc(
            lq,
            cfg,
            rate,
            travel,
            sensor,
            expected_updates,
        ))
    }

    /// The MPC of an already designed problem `lq` of the model `P`, sampled at `rate` Hz (the
    /// rate `lq` was discretised at; the scenario parser solves the DARE while validating the
    /// weights and keeps it); the other arguments as in [`CornerMpc::mpc`].
    pub fn designed_mpc(
        lq: CornerLq<N, C>,
        cfg: &MpcConfig,
        rate: f64,
        travel: Option<f64>,
        sensor: Option<CornerPreview<C>>,
        expected_updates: usize,
    ) -> Self {
        let step = cfg.force_rate_max / rate;
        let qp = match cfg.solver {
            QpSolver::Clarabel => build_qp(&lq, cfg, step, travel),
            QpSolver::Riccati => build_riccati(&lq, cfg, step, travel),
        };
        Self::with(
            lq,
            cfg.force_max,
            step,
            travel,
            cfg.preview.min(cfg.horizon),
            sensor,
            Some(qp),
            expected_updates,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn with(
        lq: CornerLq<N, C>,
        force_max: f64,
        force_step: f64,
        travel_limit: Option<f64>,
        preview: usize,
        sensor: Option<CornerPreview<C>>,
        qp: Option<(Qp<N, C>, Layout)>,
        expected_updates: usize,
    ) -> Self {
        let (qp, layout) = match qp {
            Some((q, l)) => (Some(q), l),
            None => (
                None,
                Layout {
                    horizon: 0,
                    travel: false,
                    rate_row: 0,
                    travel_row: 0,
                    tyre_row: 0,
                },
            ),
        };
        Self {
            model: PhantomData,
            lq,
            force_max,
            force_step,
            travel_limit,
            preview,
            sensor,
            qp,
            r: vec![SVector::zeros(); layout.horizon + 1],
            layout,
            force: SVector::zeros(),
            first: SVector::zeros(),
            status: SolverStatus::Unsolved,
            iterations: 0,
            slack: (0.0, 0.0),
            record: QpRecord::with_capacity(expected_updates),
        }
    }

    /// The discrete problem behind the controller.
    pub fn model(&self) -> &CornerLq<N, C> {
        &self.lq
    }

    /// Samples whose QP was not solved (LQR fallback).
    pub fn failures(&self) -> u64 {
        self.record.failures()
    }

    /// The last QP's status and first forces (N) as the solver returned them, before the
    /// projection onto the hard box.
    pub fn qp_forces(&self) -> (SolverStatus, [f64; C]) {
        (self.status, self.first.into())
    }

    /// Sets the QP solver's tolerance, as [`super::Mpc::set_tolerance`] (no effect on the LQR).
    pub fn set_tolerance(&mut self, tol: f64) {
        match self.qp.as_mut().map(|qp| &mut qp.solver) {
            Some(Solver::Clarabel { solver, .. }) => solver
                .update_settings(settings_with_tolerance(tol))
                .expect("only tolerances change"),
            Some(Solver::Riccati { settings, .. }) => *settings = tolerance(tol),
            None => {}
        }
    }

    /// Takes over from a law that held `forces` (N): the next QP's rate limits start from them
    /// (bumpless transfer; `tests/mpc_solvers.rs` keeps two MPCs on the same held forces).
    pub fn hold(&mut self, forces: [f64; C]) {
        self.force = SVector::from(forces);
    }

    /// The forces allowed for corner `i` this sample (force limit, and one sample's rate limit
    /// from the held command: never empty).
    fn hard_box(&self, i: usize) -> (f64, f64) {
        let held = self.force[i];
        (
            (-self.force_max).max(held - self.force_step),
            self.force_max.min(held + self.force_step),
        )
    }

    /// One step from plant state `x` on road `road` at time `t`: the forces to hold, N.
    pub fn step(&mut self, t: f64, x: &SVector<f64, N>, road: &[RoadSample; C]) -> [f64; C] {
        let xt = self.lq.deviation(x, road);
        let lqr = self.lq.lqr_forces(&xt);
        let boxes: [(f64, f64); C] = core::array::from_fn(|i| self.hard_box(i));
        let Some(qp) = self.qp.as_mut() else {
            self.force = lqr.map(|f| f.clamp(-self.force_max, self.force_max));
            return self.force.into();
        };
        // Predicted road heights: measured now, previewed ahead, then frozen.
        let h = self.layout.horizon;
        self.r[0] = CornerLq::<N, C>::heights(road);
        match self.sensor.as_mut() {
            Some(s) if self.preview > 0 => s.heights(t, self.lq.period, self.preview, &mut self.r),
            _ => {}
        }
        for k in self.preview + 1..=h {
            self.r[k] = self.r[k - 1];
        }
        let start = Instant::now();
        let sol = update_and_solve(
            qp,
            &self.layout,
            &self.lq,
            &xt,
            &self.force,
            &self.r,
            self.force_max,
        );
        self.record.timed(start);
        self.status = sol.status;
        self.iterations = sol.iterations;
        let solved = sol.status == SolverStatus::Solved;
        self.first = sol.u0 * self.force_max;
        let mut next = SVector::<f64, C>::zeros();
        let (mut travel_slack, mut tyre_slack) = (0.0f64, 0.0f64);
        for i in 0..C {
            let f = if solved {
                self.force_max * sol.u0[i]
            } else {
                lqr[i]
            };
            // Interior-point iterates meet the inequalities to the solver's tolerance; the
            // projection makes the force and rate limits exact.
            let (lo, hi) = boxes[i];
            next[i] = f.clamp(lo, hi);
            if solved {
                if let Some(lim) = self.travel_limit {
                    travel_slack = travel_slack.max(lim * sol.travel[i].max(0.0));
                }
                tyre_slack = tyre_slack.max(self.lq.static_load[i] * sol.tyre[i].max(0.0));
            }
        }
        if !solved {
            self.record
                .failed(t, self.status, self.iterations, "clamped LQR forces");
        }
        self.slack = (travel_slack, tyre_slack);
        self.force = next;
        next.into()
    }
}

/// The model in the QP's scaled states x̂ = D⁻¹ x̃: d_j is the largest |x̃_j| that full force
/// reaches within the horizon from rest, max_k |(A_d^k B_d)_j·| F_max, so that every variable is
/// O(1) (metres, m/s and — with lagging actuators — newtons side by side would leave the
/// interior-point KKT systems ill conditioned).
struct Scaled<const N: usize, const C: usize> {
    d_inv: SVector<f64, N>,
    ad: SMatrix<f64, N, N>,
    bd: SMatrix<f64, N, C>,
    ed: SMatrix<f64, N, C>,
    q: SMatrix<f64, N, N>,
    n: SMatrix<f64, N, C>,
    s: SMatrix<f64, N, N>,
    travel: SMatrix<f64, C, N>,
    wheel: SMatrix<f64, C, N>,
}

impl<const N: usize, const C: usize> Scaled<N, C> {
    fn new(lq: &CornerLq<N, C>, force_max: f64, horizon: usize) -> Self {
        let mut d = SVector::<f64, N>::zeros();
        let mut reach = lq.bd;
        for _ in 0..horizon.max(1) {
            for j in 0..N {
                d[j] = d[j].max(reach.row(j).amax() * force_max);
            }
            reach = lq.ad * reach;
        }
        let d = d.map(|v| if v > 0.0 && v.is_finite() { v } else { 1.0 });
        let dm = SMatrix::<f64, N, N>::from_diagonal(&d);
        let d_inv = d.map(|v| 1.0 / v);
        let dm_inv = SMatrix::<f64, N, N>::from_diagonal(&d_inv);
        Self {
            d_inv,
            ad: dm_inv * lq.ad * dm,
            bd: dm_inv * lq.bd,
            ed: dm_inv * lq.ed,
            q: dm * lq.q * dm,
            n: dm * lq.n,
            s: dm * lq.s * dm,
            travel: lq.travel * dm,
            wheel: lq.wheel * dm,
        }
    }
}

/// The entries of `e` that are not zero (the kinematic rows have structural zeros).
fn nonzero(mut e: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    e.retain(|&(_, v)| v != 0.0);
    e
}

/// The sparse QP (`qp.rs` has the quarter-car form; this is its multi-input generalisation):
/// z = (ũ_0 … ũ_{H−1}, x̃_1 … x̃_H, σ, τ), forces scaled by F_max.
fn build_qp<const N: usize, const C: usize>(
    lq: &CornerLq<N, C>,
    cfg: &MpcConfig,
    force_step: f64,
    travel: Option<f64>,
) -> (Qp<N, C>, Layout) {
    let h = cfg.horizon;
    let fs = cfg.force_max;
    let sc = Scaled::new(lq, fs, h);
    let mut l = Layout {
        horizon: h,
        travel: travel.is_some(),
        rate_row: 0,
        travel_row: 0,
        tyre_row: 0,
    };
    let nz = (C + N) * h + if l.travel { C * h } else { 0 } + C * h;

    // Cost: upper triangle of P (Clarabel's ½ zᵀPz, hence the factors 2).
    let mut p = Triplets::default();
    for k in 0..h {
        for i in 0..C {
            for j in i..C {
                p.add(l.u::<C>(k, i), l.u::<C>(k, j), 2.0 * lq.r[(i, j)] * fs * fs);
            }
            if k >= 1 {
                for a in 0..N {
                    p.add(l.u::<C>(k, i), l.x::<N, C>(k, a), 2.0 * sc.n[(a, i)] * fs);
                }
            }
        }
    }
    for k in 1..=h {
        let w = if k == h { &sc.s } else { &sc.q };
        for bcol in 0..N {
            for a in 0..=bcol {
                p.add(l.x::<N, C>(k, a), l.x::<N, C>(k, bcol), 2.0 * w[(a, bcol)]);
            }
        }
    }
    let mut q = vec![0.0; nz];
    for k in 1..=h {
        for i in 0..C {
            if l.travel {
                q[l.sigma::<N, C>(k, i)] = cfg.slack_penalty;
            }
            q[l.tau::<N, C>(k, i)] = cfg.slack_penalty;
        }
    }

    // Constraints: dynamics (zero cone), then the inequalities (nonnegative cone), one row
    // list in that order.
    let mut rows = Rows::default();
    for k in 0..h {
        for r in 0..N {
            let mut e = vec![(l.x::<N, C>(k + 1, r), 1.0)];
            if k >= 1 {
                e.extend((0..N).map(|j| (l.x::<N, C>(k, j), -sc.ad[(r, j)])));
            }
            e.extend((0..C).map(|i| (l.u::<C>(k, i), -sc.bd[(r, i)] * fs)));
            rows.push(nonzero(e), 0.0);
        }
    }
    let n_eq = rows.b.len();
    for k in 0..h {
        for i in 0..C {
            rows.push([(l.u::<C>(k, i), 1.0)], 1.0);
            rows.push([(l.u::<C>(k, i), -1.0)], 1.0);
        }
    }
    l.rate_row = rows.b.len();
    // An unlimited rate (lqr-like use) keeps the rows, with a bound no force step reaches.
    let du = (force_step / fs).min(1e9);
    for k in 0..h {
        for i in 0..C {
            for sign in [1.0, -1.0] {
                let mut e = vec![(l.u::<C>(k, i), sign)];
                if k > 0 {
                    e.push((l.u::<C>(k - 1, i), -sign));
                }
                rows.push(e, du);
            }
        }
    }
    l.travel_row = rows.b.len();
    let cols = l;
    let state_row = |m: &SMatrix<f64, C, N>, k: usize, i: usize, scale: f64| {
        nonzero(
            (0..N)
                .map(|j| (cols.x::<N, C>(k, j), scale * m[(i, j)]))
                .collect(),
        )
    };
    if let Some(lim) = travel {
        for k in 1..=h {
            for i in 0..C {
                for sign in [1.0, -1.0] {
                    let mut e = state_row(&sc.travel, k, i, sign);
                    e.push((l.sigma::<N, C>(k, i), -lim));
                    rows.push(e, lim);
                }
                rows.push([(l.sigma::<N, C>(k, i), -1.0)], 0.0);
            }
        }
    }
    l.tyre_row = rows.b.len();
    for k in 1..=h {
        for i in 0..C {
            let mut e = state_row(&sc.wheel, k, i, lq.kt[i]);
            e.push((l.tau::<N, C>(k, i), -lq.static_load[i]));
            rows.push(e, lq.static_load[i]);
            rows.push([(l.tau::<N, C>(k, i), -1.0)], 0.0);
        }
    }
    let m = rows.b.len();
    let cones: [SupportedConeT<f64>; 2] = [ZeroConeT(n_eq), NonnegativeConeT(m - n_eq)];
    let b = rows.b;
    let solver = DefaultSolver::new(
        &p.into_csc(nz, nz),
        &q,
        &rows.a.into_csc(m, nz),
        &b,
        &cones,
        settings(),
    )
    .expect("the MPC QP is well formed by construction");
    (
        Qp {
            model: sc,
            solver: Solver::Clarabel {
                solver: Box::new(solver),
                q,
                b0: b.clone(),
                b,
            },
        },
        l,
    )
}

/// The same problem posed stage-wise to the Riccati interior-point solver (module doc):
/// Clarabel's P is twice the quadratic form, so Q = 2Q̂, N = 2N̂ F_max, R = 2R F_max², Q_f = 2Ŝ.
fn build_riccati<const N: usize, const C: usize>(
    lq: &CornerLq<N, C>,
    cfg: &MpcConfig,
    force_step: f64,
    travel: Option<f64>,
) -> (Qp<N, C>, Layout) {
    let h = cfg.horizon;
    let fs = cfg.force_max;
    let sc = Scaled::new(lq, fs, h);
    let lim = travel.unwrap_or(1.0);
    let tyre =
        SMatrix::<f64, C, N>::from_fn(|i, j| lq.kt[i] * sc.wheel[(i, j)] / lq.static_load[i]);
    let problem = LqProblem {
        a: sc.ad,
        b: sc.bd * fs,
        q: sc.q * 2.0,
        n: sc.n * (2.0 * fs),
        r: lq.r * (2.0 * fs * fs),
        qf: sc.s * 2.0,
        u_max: SVector::repeat(1.0),
        du_max: SVector::repeat((force_step / fs).min(1e9)),
        soft: [
            SoftRows {
                g: sc.travel / lim,
                lower: travel.is_some(),
                upper: travel.is_some(),
            },
            SoftRows {
                g: tyre,
                lower: false,
                upper: true,
            },
        ],
        penalty: cfg.slack_penalty,
    };
    let layout = Layout {
        horizon: h,
        travel: travel.is_some(),
        rate_row: 0,
        travel_row: 0,
        tyre_row: 0,
    };
    let qp = Qp {
        model: sc,
        solver: Solver::Riccati {
            problem: Box::new(problem),
            stages: vec![Stage::default(); h],
            settings: IpmSettings::default(),
            travel: lim,
        },
    };
    (qp, layout)
}

/// Writes this sample's data into q and b and solves: the measured x̃_0 (dynamics and cross term), the
/// held forces (rate rows), and the predicted road (its velocities drive the dynamics, its
/// heights shift the absolute travel and tyre constraints).
fn update_and_solve<const N: usize, const C: usize>(
    qp: &mut Qp<N, C>,
    l: &Layout,
    lq: &CornerLq<N, C>,
    xt: &SVector<f64, N>,
    held: &SVector<f64, C>,
    r: &[SVector<f64, C>],
    fs: f64,
) -> Outcome<C> {
    let sc = &qp.model;
    let x0 = xt.component_mul(&sc.d_inv);
    match &mut qp.solver {
        Solver::Clarabel { solver, q, b, b0 } => {
            clarabel_data(sc, l, lq, &x0, held, r, fs, q, b, b0);
            solve(solver, q, b);
            let sol = &solver.solution;
            Outcome {
                status: sol.status,
                iterations: sol.iterations,
                u0: SVector::from_fn(|i, _| sol.x[l.u::<C>(0, i)]),
                travel: SVector::from_fn(|i, _| {
                    if l.travel {
                        sol.x[l.sigma::<N, C>(1, i)]
                    } else {
                        0.0
                    }
                }),
                tyre: SVector::from_fn(|i, _| sol.x[l.tau::<N, C>(1, i)]),
            }
        }
        Solver::Riccati {
            problem,
            stages,
            settings,
            travel: lim,
        } => {
            let lim = *lim;
            for (k, st) in stages.iter_mut().enumerate() {
                let rk = r[k + 1];
                st.c = sc.ed * ((rk - r[k]) / lq.period);
                let rest = lq.rest * rk;
                let travel = lq.travel * rest;
                let wheel = lq.wheel * rest - rk;
                for i in 0..C {
                    st.hi[0][i] = 1.0 - travel[i] / lim;
                    st.lo[0][i] = -1.0 - travel[i] / lim;
                    st.hi[1][i] = 1.0 - lq.kt[i] * wheel[i] / lq.static_load[i];
                }
            }
            let res = problem.solve(stages, &x0, &(held / fs), settings);
            let first = &stages[0];
            let soft = &problem.soft;
            Outcome {
                status: status(res.status),
                iterations: res.iterations,
                u0: *first.u(),
                travel: SVector::from_fn(|i, _| first.slack(0, i, soft)),
                tyre: SVector::from_fn(|i, _| first.slack(1, i, soft)),
            }
        }
    }
}

/// Clarabel's q and b for this sample (see [`update_and_solve`]).
#[allow(clippy::too_many_arguments)]
fn clarabel_data<const N: usize, const C: usize>(
    sc: &Scaled<N, C>,
    l: &Layout,
    lq: &CornerLq<N, C>,
    x0: &SVector<f64, N>,
    held: &SVector<f64, C>,
    r: &[SVector<f64, C>],
    fs: f64,
    q: &mut [f64],
    b: &mut [f64],
    b0: &[f64],
) {
    let h = l.horizon;
    let cross = sc.n.transpose() * x0;
    for i in 0..C {
        q[l.u::<C>(0, i)] = 2.0 * fs * cross[i];
    }
    b.copy_from_slice(b0);
    let x1 = sc.ad * x0;
    for k in 0..h {
        let w = (r[k + 1] - r[k]) / lq.period;
        let d = sc.ed * w;
        for j in 0..N {
            b[N * k + j] += d[j] + if k == 0 { x1[j] } else { 0.0 };
        }
    }
    for i in 0..C {
        b[l.rate_row + 2 * i] += held[i] / fs;
        b[l.rate_row + 2 * i + 1] -= held[i] / fs;
    }
    for (k, rk) in r.iter().enumerate().take(h + 1).skip(1) {
        let rest = lq.rest * rk;
        let travel = lq.travel * rest;
        let wheel = lq.wheel * rest - rk;
        for i in 0..C {
            if l.travel {
                let row = l.travel_row + 3 * (C * (k - 1) + i);
                b[row] -= travel[i];
                b[row + 1] += travel[i];
            }
            b[l.tyre_row + 2 * (C * (k - 1) + i)] -= lq.kt[i] * wheel[i];
        }
    }
}

const SIGNALS: [SignalInfo; 5] = [
    SignalInfo::new(
        "qp_status",
        "",
        "Clarabel SolverStatus code (1 solved; otherwise the clamped LQR forces are used)",
    ),
    SignalInfo::new("qp_iterations", "", "interior-point iterations"),
    SignalInfo::new("qp_solve_time", "s", "wall time of the QP update and solve"),
    SignalInfo::new(
        "travel_slack",
        "m",
        "largest predicted travel-limit violation at the next sample (over the corners)",
    ),
    SignalInfo::new(
        "tyre_slack",
        "N",
        "largest predicted dynamic tyre force above the static load at the next sample",
    ),
];

impl<P, const N: usize, const C: usize> Controller<N, P> for CornerMpc<P, N, C>
where
    P: MultiCorner<N, C>,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<[f64; C], SimError> {
        Ok(self.step(cx.t, cx.x, cx.road))
    }
    fn signals(&self) -> &'static [SignalInfo] {
        if self.qp.is_some() { &SIGNALS } else { &[] }
    }
    fn signal_values(&self, out: &mut [f64]) {
        if self.qp.is_some() {
            out.copy_from_slice(&[
                self.status as u32 as f64,
                f64::from(self.iterations),
                self.record.solve_time(),
                self.slack.0,
                self.slack.1,
            ]);
        }
    }
    fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
        self.record.drain_warnings(emit);
    }
    fn extra_metrics(&self, out: &mut MetricSet) {
        if self.qp.is_some() {
            self.record.metrics(out);
        }
    }
}
