//! The sparse MPC quadratic program and its Clarabel solver, built once and updated in place.
//!
//! Decision variables z (Clarabel minimises ½ zᵀPz + qᵀz subject to A z + s = b, s ∈ K):
//!
//! ```text
//! z = (ũ_0 … ũ_{H−1},  ξ_1 … ξ_H,  σ_1 … σ_H,  τ_1 … τ_H)
//! ```
//!
//! with the force scaled as F = f_max ũ (so every column is O(1)), the predicted relative states
//! ξ_k (see [`LqCar`]), travel slacks σ_k (fraction of the travel limit; only when `[limits]
//! travel` is set) and tyre slacks τ_k (fraction of the static load). The problem is
//!
//! ```text
//! min  Σ_{k<H} (ξ_kᵀQξ_k + 2ξ_kᵀN F_k + R F_k²) + ξ_Hᵀ S ξ_H + ρ Σ_k (σ_k + τ_k)
//! s.t. ξ_{k+1} = A_d ξ_k + B_d F_k + E_d w_k                       (zero cone)
//!      |F_k| ≤ F_max,  |F_k − F_{k−1}| ≤ Ḟ_max T  (F_{−1}: the held command)   (hard)
//!      |ξ_{k,1}| ≤ L (1 + σ_k)                                      (soft travel)
//!      k_t ξ_{k,3} + b_t (ξ_{k,4} − w_k) ≤ F_s (1 + τ_k)             (soft lift-off)
//!      σ_k, τ_k ≥ 0
//! ```
//!
//! ξ_0 is the measurement, so its cost term 2ξ_0ᵀN F_0 is linear in ũ_0 (in q) and its dynamics
//! enter b. The L1 slack penalty is exact (the hard solution is recovered whenever it exists) for
//! ρ above the constraints' Lagrange multipliers, and the problem is always feasible: the force
//! and rate boxes contain the held command, and the slacks absorb any state violation. Only q
//! (through ξ_0) and b (ξ_0, the road preview w_k, F_{−1}) change between samples, so the
//! sparsity pattern and the KKT symbolic factorisation are fixed.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};
use nalgebra::SVector;

use crate::control::lq_car::LqCar;

/// Sizes and limits of the QP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpLimits {
    /// Horizon H, samples.
    pub horizon: usize,
    /// Force limit F_max, N.
    pub force_max: f64,
    /// Force change per sample Ḟ_max T, N.
    pub force_step: f64,
    /// Travel limit L, m (None: no travel constraint).
    pub travel: Option<f64>,
    /// Exact-penalty weight ρ per unit of normalised slack.
    pub penalty: f64,
}

/// One solve's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpResult {
    /// Clarabel's status.
    pub status: SolverStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// First force F_0, N.
    pub force: f64,
    /// Travel slack at the first predicted sample L σ_1, m.
    pub travel_slack: f64,
    /// Tyre-force slack at the first predicted sample F_s τ_1, N.
    pub tyre_slack: f64,
}

/// Triplet lists for a sparse matrix.
#[derive(Default)]
struct Triplets {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
}

impl Triplets {
    fn add(&mut self, i: usize, j: usize, v: f64) {
        self.i.push(i);
        self.j.push(j);
        self.v.push(v);
    }
    fn into_csc(self, m: usize, n: usize) -> CscMatrix<f64> {
        CscMatrix::new_from_triplets(m, n, self.i, self.j, self.v)
    }
}

/// The MPC problem and its solver.
pub struct MpcQp {
    car: LqCar,
    lim: QpLimits,
    solver: DefaultSolver<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    /// b of the problem with ξ_0 = 0, w = 0, F_{−1} = 0 (the constant part).
    b0: Vec<f64>,
    rows: Rows,
}

/// Row offsets of the constraint blocks.
#[derive(Debug, Clone, Copy)]
struct Rows {
    rate: usize,
    tyre: usize,
}

impl MpcQp {
    /// Builds the QP for `car` (its period is the MPC sample time) and sets up the solver.
    pub fn new(car: &LqCar, lim: &QpLimits) -> Self {
        let h = lim.horizon;
        let fs = lim.force_max;
        let hs = if lim.travel.is_some() { h } else { 0 };
        let iu = |k: usize| k;
        let ix = |k: usize, i: usize| h + 4 * (k - 1) + i;
        let is = |k: usize| 5 * h + (k - 1);
        let it = |k: usize| 5 * h + hs + (k - 1);
        let n = 5 * h + hs + h;

        // Cost (upper triangle of P; Clarabel's ½ zᵀPz, hence the factors 2).
        let mut p = Triplets::default();
        for k in 0..h {
            p.add(iu(k), iu(k), 2.0 * car.r * fs * fs);
            if k >= 1 {
                for i in 0..4 {
                    p.add(iu(k), ix(k, i), 2.0 * car.n[i] * fs);
                }
            }
        }
        for k in 1..=h {
            let w = if k == h { &car.s } else { &car.q };
            for j in 0..4 {
                for i in 0..=j {
                    p.add(ix(k, i), ix(k, j), 2.0 * w[(i, j)]);
                }
            }
        }
        let mut q = vec![0.0; n];
        for k in 1..=h {
            if hs > 0 {
                q[is(k)] = lim.penalty;
            }
            q[it(k)] = lim.penalty;
        }

        // Constraints: dynamics (zero cone), then the inequalities (nonnegative cone).
        let mut a = Triplets::default();
        let mut b = Vec::new();
        for k in 0..h {
            for i in 0..4 {
                let row = 4 * k + i;
                a.add(row, ix(k + 1, i), 1.0);
                if k >= 1 {
                    for j in 0..4 {
                        a.add(row, ix(k, j), -car.ad[(i, j)]);
                    }
                }
                a.add(row, iu(k), -car.bd[i] * fs);
                b.push(0.0);
            }
        }
        let n_eq = b.len();
        let mut row = n_eq;
        let mut ineq = |a: &mut Triplets, b: &mut Vec<f64>, entries: &[(usize, f64)], rhs: f64| {
            for &(j, v) in entries {
                a.add(row, j, v);
            }
            b.push(rhs);
            row += 1;
        };
        for k in 0..h {
            ineq(&mut a, &mut b, &[(iu(k), 1.0)], 1.0);
            ineq(&mut a, &mut b, &[(iu(k), -1.0)], 1.0);
        }
        let rate = b.len();
        let du = lim.force_step / fs;
        for k in 0..h {
            if k == 0 {
                ineq(&mut a, &mut b, &[(iu(0), 1.0)], du);
                ineq(&mut a, &mut b, &[(iu(0), -1.0)], du);
            } else {
                ineq(&mut a, &mut b, &[(iu(k), 1.0), (iu(k - 1), -1.0)], du);
                ineq(&mut a, &mut b, &[(iu(k), -1.0), (iu(k - 1), 1.0)], du);
            }
        }
        if let Some(l) = lim.travel {
            for k in 1..=h {
                ineq(&mut a, &mut b, &[(ix(k, 0), 1.0), (is(k), -l)], l);
                ineq(&mut a, &mut b, &[(ix(k, 0), -1.0), (is(k), -l)], l);
                ineq(&mut a, &mut b, &[(is(k), -1.0)], 0.0);
            }
        }
        let tyre = b.len();
        let fst = car.static_load();
        for k in 1..=h {
            ineq(
                &mut a,
                &mut b,
                &[(ix(k, 2), car.p.kt), (ix(k, 3), car.p.bt), (it(k), -fst)],
                fst,
            );
        }
        for k in 1..=h {
            ineq(&mut a, &mut b, &[(it(k), -1.0)], 0.0);
        }
        let m = b.len();
        let cones: [SupportedConeT<f64>; 2] = [ZeroConeT(n_eq), NonnegativeConeT(m - n_eq)];
        let settings = DefaultSettings {
            verbose: false,
            presolve_enable: false,
            ..DefaultSettings::default()
        };
        let pm = p.into_csc(n, n);
        let am = a.into_csc(m, n);
        let solver = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings)
            .expect("the MPC QP is well formed by construction");
        Self {
            car: *car,
            lim: *lim,
            solver,
            q,
            b0: b.clone(),
            b,
            rows: Rows { rate, tyre },
        }
    }

    /// The discrete problem behind the QP.
    pub fn car(&self) -> &LqCar {
        &self.car
    }

    /// The QP's limits.
    pub fn limits(&self) -> &QpLimits {
        &self.lim
    }

    /// Solves for measured state `xi`, held command `f_prev` (N) and road velocities `w`
    /// (w_0 … w_H, m/s; zeros for no preview). No allocation besides Clarabel's own.
    pub fn solve(&mut self, xi: &SVector<f64, 4>, f_prev: f64, w: &[f64]) -> QpResult {
        let car = &self.car;
        let h = self.lim.horizon;
        let fs = self.lim.force_max;
        debug_assert_eq!(w.len(), h + 1);
        // q: the ξ_0 cross term on ũ_0.
        self.q[0] = 2.0 * fs * car.n.dot(xi);
        // b: dynamics, previous command, tyre force with the road velocity.
        self.b.copy_from_slice(&self.b0);
        let x1 = car.ad * xi;
        for i in 0..4 {
            self.b[i] = x1[i];
        }
        for (k, wk) in w.iter().take(h).enumerate() {
            for i in 0..4 {
                self.b[4 * k + i] += car.ed[i] * wk;
            }
        }
        self.b[self.rows.rate] += f_prev / fs;
        self.b[self.rows.rate + 1] -= f_prev / fs;
        for (k, wk) in w.iter().skip(1).take(h).enumerate() {
            self.b[self.rows.tyre + k] += car.p.bt * wk;
        }
        self.solver
            .update_q(&self.q)
            .expect("presolve is off, so data updates are allowed");
        self.solver
            .update_b(&self.b)
            .expect("presolve is off, so data updates are allowed");
        self.solver.solve();
        let sol = &self.solver.solution;
        let hs = if self.lim.travel.is_some() { h } else { 0 };
        QpResult {
            status: sol.status,
            iterations: sol.iterations,
            force: fs * sol.x[0],
            travel_slack: self.lim.travel.map_or(0.0, |l| l * sol.x[5 * h].max(0.0)),
            tyre_slack: car.static_load() * sol.x[5 * h + hs].max(0.0),
        }
    }
}
