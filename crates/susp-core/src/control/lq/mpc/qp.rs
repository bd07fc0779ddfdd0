//! The MPC quadratic program and its Clarabel solver, built once and updated in place, in two
//! formulations of the same problem ([`Formulation`]).
//!
//! Sparse: decision variables z (Clarabel minimises ½ zᵀPz + qᵀz subject to A z + s = b,
//! s ∈ K):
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
//!
//! Condensed: the states are eliminated with the prediction
//!
//! ```text
//! ξ_k = A_d^k ξ_0 + Σ_{j<k} A_d^(k−1−j) (B_d F_j + E_d w_j) = Φ_k ξ_0 + Γ_k ũ + Ψ_k w
//! ```
//!
//! leaving z = (ũ, σ, τ) (3H variables instead of 7H) with a dense Hessian
//! P_u = 2 (Σ_k Γ_kᵀ W_k Γ_k + f_max Σ_{k<H} (Γ_kᵀ N e_kᵀ + e_k Nᵀ Γ_k) + R f_max² I), W_k = Q
//! (k < H) or S (k = H), no equalities, and travel and tyre rows dense in ũ (lower triangular).
//! The per-sample data are q_u = G_x ξ_0 + G_w w and the state rows of b, b_0 + B_x ξ_0 + B_w w,
//! with matrices formed once. Same minimiser as the sparse problem (tested).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    VectorProblemDataUpdate, ZeroConeT,
};
use nalgebra::{DMatrix, DVectorView, DVectorViewMut, SMatrix, SVector};

use crate::control::lq::car::LqCar;

/// How the QP is posed to the solver (same minimiser).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Formulation {
    /// States as variables, dynamics as equalities: 7H variables, sparse KKT.
    Sparse,
    /// States eliminated: 3H variables, dense Hessian and dense state rows.
    Condensed,
}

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
    /// Formulation.
    pub formulation: Formulation,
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
pub(super) struct Triplets {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
}

impl Triplets {
    pub(super) fn add(&mut self, i: usize, j: usize, v: f64) {
        self.i.push(i);
        self.j.push(j);
        self.v.push(v);
    }
    pub(super) fn into_csc(self, m: usize, n: usize) -> CscMatrix<f64> {
        CscMatrix::new_from_triplets(m, n, self.i, self.j, self.v)
    }
}

/// Clarabel settings of every MPC QP. Presolve off: data updates need it. Iterative refinement
/// off: with the forces scaled to ũ = F/F_max the KKT systems are well conditioned, every
/// interior-point iteration recomputes its residuals exactly, and refinement cost ~40 % of the
/// solve time (docs/mpc.md, "Solve time") without changing any test or table value.
pub(super) fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        iterative_refinement_enable: false,
        ..DefaultSettings::default()
    }
}

/// [`settings`] with the gap and feasibility tolerances set to `tol` (the defaults are 1e-8).
pub(super) fn settings_with_tolerance(tol: f64) -> DefaultSettings<f64> {
    DefaultSettings {
        tol_gap_abs: tol,
        tol_gap_rel: tol,
        tol_feas: tol,
        tol_ktratio: tol.max(1e-12).sqrt() * 1e-2,
        max_iter: 400,
        ..settings()
    }
}

/// Hands this sample's q and b to `solver` in place and solves.
pub(super) fn solve<D: VectorProblemDataUpdate<f64>>(
    solver: &mut DefaultSolver<f64>,
    q: &D,
    b: &D,
) {
    solver
        .update_q(q)
        .expect("presolve is off, so data updates are allowed");
    solver
        .update_b(b)
        .expect("presolve is off, so data updates are allowed");
    solver.solve();
}

/// The inequality rows A z ≤ b under construction.
#[derive(Default)]
pub(super) struct Rows {
    pub(super) a: Triplets,
    pub(super) b: Vec<f64>,
}

impl Rows {
    /// Appends the row Σ v_j z_j ≤ rhs; returns its index among these rows.
    pub(super) fn push(
        &mut self,
        entries: impl IntoIterator<Item = (usize, f64)>,
        rhs: f64,
    ) -> usize {
        let row = self.b.len();
        for (j, v) in entries {
            self.a.add(row, j, v);
        }
        self.b.push(rhs);
        row
    }
}

/// Column layout of the decision vector shared by both formulations: ũ_0 … ũ_{H−1} first,
/// then (sparse only) the states, then the slacks.
#[derive(Debug, Clone, Copy)]
struct Columns {
    h: usize,
    /// First travel-slack column (σ_1), when there is a travel limit.
    sigma: Option<usize>,
    /// First tyre-slack column (τ_1).
    tau: usize,
    /// Number of variables.
    n: usize,
}

/// The hard input rows of both formulations (force box, then rate box, in units of ũ): returns
/// the row of the first rate constraint, whose right-hand side carries F_{−1}.
fn input_rows(r: &mut Rows, h: usize, du: f64) -> usize {
    for k in 0..h {
        r.push([(k, 1.0)], 1.0);
        r.push([(k, -1.0)], 1.0);
    }
    let rate = r.b.len();
    for k in 0..h {
        let prev = k.checked_sub(1);
        r.push([(k, 1.0)].into_iter().chain(prev.map(|p| (p, -1.0))), du);
        r.push([(k, -1.0)].into_iter().chain(prev.map(|p| (p, 1.0))), du);
    }
    rate
}

/// Where the per-sample data go, by formulation.
enum Data {
    /// b rows 0..4H are the dynamics; the tyre rows start at `tyre`.
    Sparse { tyre: usize },
    /// q_u = G_x ξ_0 + G_w w; the state rows `first..first + B_x.nrows()` of b get
    /// B_x ξ_0 + B_w w.
    Condensed {
        gx: DMatrix<f64>,
        gw: DMatrix<f64>,
        bx: DMatrix<f64>,
        bw: DMatrix<f64>,
        first: usize,
    },
}

/// The MPC problem and its solver.
pub struct MpcQp {
    car: LqCar,
    lim: QpLimits,
    solver: DefaultSolver<f64>,
    q: Vec<f64>,
    /// q with ξ_0 = 0, w = 0 (the slack penalties).
    q0: Vec<f64>,
    b: Vec<f64>,
    /// b of the problem with ξ_0 = 0, w = 0, F_{−1} = 0 (the constant part).
    b0: Vec<f64>,
    /// Row of the first rate constraint.
    rate: usize,
    cols: Columns,
    data: Data,
}

impl MpcQp {
    /// Builds the QP for `car` (its period is the MPC sample time) and sets up the solver.
    pub fn new(car: &LqCar, lim: &QpLimits) -> Self {
        let h = lim.horizon;
        let states = match lim.formulation {
            Formulation::Sparse => 4 * h,
            Formulation::Condensed => 0,
        };
        let sigma = lim.travel.map(|_| h + states);
        let tau = h + states + if sigma.is_some() { h } else { 0 };
        let cols = Columns {
            h,
            sigma,
            tau,
            n: tau + h,
        };
        let mut q = vec![0.0; cols.n];
        for k in 0..h {
            if let Some(s) = sigma {
                q[s + k] = lim.penalty;
            }
            q[tau + k] = lim.penalty;
        }
        let (p, eq, ineq, rate, data) = match lim.formulation {
            Formulation::Sparse => sparse(car, lim, &cols),
            Formulation::Condensed => condensed(car, lim, &cols),
        };
        // Equalities (zero cone) first, then the inequalities (nonnegative cone).
        let n_eq = eq.b.len();
        let mut a = eq.a;
        for ((i, j), v) in ineq.a.i.iter().zip(&ineq.a.j).zip(&ineq.a.v) {
            a.add(n_eq + i, *j, *v);
        }
        let b: Vec<f64> = eq.b.iter().chain(&ineq.b).copied().collect();
        let m = b.len();
        let cones: [SupportedConeT<f64>; 2] = [ZeroConeT(n_eq), NonnegativeConeT(m - n_eq)];
        let settings = settings();
        let pm = p.into_csc(cols.n, cols.n);
        let am = a.into_csc(m, cols.n);
        let solver = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings)
            .expect("the MPC QP is well formed by construction");
        let shift = |d: Data| match d {
            Data::Sparse { tyre } => Data::Sparse { tyre: n_eq + tyre },
            Data::Condensed {
                gx,
                gw,
                bx,
                bw,
                first,
            } => Data::Condensed {
                gx,
                gw,
                bx,
                bw,
                first: n_eq + first,
            },
        };
        Self {
            car: *car,
            lim: *lim,
            solver,
            q0: q.clone(),
            q,
            b0: b.clone(),
            b,
            rate: n_eq + rate,
            cols,
            data: shift(data),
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

    /// Sets Clarabel's gap and feasibility tolerances to `tol` (default 1e-8).
    pub fn set_tolerance(&mut self, tol: f64) {
        self.solver
            .update_settings(settings_with_tolerance(tol))
            .expect("only tolerances change");
    }

    /// Solves for measured state `xi`, held command `f_prev` (N) and road velocities `w`
    /// (w_0 … w_H, m/s; zeros for no preview). No allocation besides Clarabel's own.
    pub fn solve(&mut self, xi: &SVector<f64, 4>, f_prev: f64, w: &[f64]) -> QpResult {
        let car = &self.car;
        let h = self.lim.horizon;
        let fs = self.lim.force_max;
        debug_assert_eq!(w.len(), h + 1);
        self.q.copy_from_slice(&self.q0);
        self.b.copy_from_slice(&self.b0);
        self.b[self.rate] += f_prev / fs;
        self.b[self.rate + 1] -= f_prev / fs;
        match &self.data {
            Data::Sparse { tyre } => {
                // q: the ξ_0 cross term on ũ_0; b: dynamics and the tyre force's road velocity.
                self.q[0] = 2.0 * fs * car.n.dot(xi);
                let x1 = car.ad * xi;
                self.b[..4].copy_from_slice(x1.as_slice());
                for (k, wk) in w.iter().take(h).enumerate() {
                    for i in 0..4 {
                        self.b[4 * k + i] += car.ed[i] * wk;
                    }
                }
                for (k, wk) in w.iter().skip(1).take(h).enumerate() {
                    self.b[tyre + k] += car.p.bt * wk;
                }
            }
            Data::Condensed {
                gx,
                gw,
                bx,
                bw,
                first,
            } => {
                let w = DVectorView::from_slice(w, h + 1);
                let mut qu = DVectorViewMut::from_slice(&mut self.q[..h], h);
                qu.gemv(1.0, gx, xi, 0.0);
                qu.gemv(1.0, gw, &w, 1.0);
                let rows = bx.nrows();
                let mut bs = DVectorViewMut::from_slice(&mut self.b[*first..], rows);
                bs.gemv(1.0, bx, xi, 1.0);
                bs.gemv(1.0, bw, &w, 1.0);
            }
        }
        solve(&mut self.solver, &self.q, &self.b);
        let sol = &self.solver.solution;
        QpResult {
            status: sol.status,
            iterations: sol.iterations,
            force: fs * sol.x[0],
            travel_slack: match (self.lim.travel, self.cols.sigma) {
                (Some(l), Some(s)) => l * sol.x[s].max(0.0),
                _ => 0.0,
            },
            tyre_slack: car.static_load() * sol.x[self.cols.tau].max(0.0),
        }
    }
}

/// Hessian, equality rows, inequality rows, first rate row and data map of one formulation.
type Built = (Triplets, Rows, Rows, usize, Data);

/// The slack rows σ_k, τ_k ≥ 0 (after the state rows that use them).
fn slack_rows(r: &mut Rows, cols: &Columns, sigma: bool) {
    let first = if sigma { cols.sigma } else { Some(cols.tau) };
    if let Some(c) = first {
        for k in 0..cols.h {
            r.push([(c + k, -1.0)], 0.0);
        }
    }
}

/// The sparse formulation (module docs).
fn sparse(car: &LqCar, lim: &QpLimits, cols: &Columns) -> Built {
    let h = lim.horizon;
    let fs = lim.force_max;
    let ix = |k: usize, i: usize| h + 4 * (k - 1) + i;

    // Cost (upper triangle of P; Clarabel's ½ zᵀPz, hence the factors 2).
    let mut p = Triplets::default();
    for k in 0..h {
        p.add(k, k, 2.0 * car.r * fs * fs);
        if k >= 1 {
            for i in 0..4 {
                p.add(k, ix(k, i), 2.0 * car.n[i] * fs);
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

    let mut eq = Rows::default();
    for k in 0..h {
        for i in 0..4 {
            // ξ_0 is not a variable: its term A_d ξ_0 is in b.
            let prev = (0..if k >= 1 { 4 } else { 0 }).map(|j| (ix(k, j), -car.ad[(i, j)]));
            eq.push(
                [(ix(k + 1, i), 1.0), (k, -car.bd[i] * fs)]
                    .into_iter()
                    .chain(prev),
                0.0,
            );
        }
    }
    let mut ineq = Rows::default();
    let rate = input_rows(&mut ineq, h, lim.force_step / fs);
    if let (Some(l), Some(s)) = (lim.travel, cols.sigma) {
        for k in 1..=h {
            ineq.push([(ix(k, 0), 1.0), (s + k - 1, -l)], l);
            ineq.push([(ix(k, 0), -1.0), (s + k - 1, -l)], l);
        }
        slack_rows(&mut ineq, cols, true);
    }
    let fst = car.static_load();
    let tyre = ineq.b.len();
    for k in 1..=h {
        ineq.push(
            [
                (ix(k, 2), car.p.kt),
                (ix(k, 3), car.p.bt),
                (cols.tau + k - 1, -fst),
            ],
            fst,
        );
    }
    slack_rows(&mut ineq, cols, false);
    (p, eq, ineq, rate, Data::Sparse { tyre })
}

/// The condensed formulation (module docs).
fn condensed(car: &LqCar, lim: &QpLimits, cols: &Columns) -> Built {
    let h = lim.horizon;
    let fs = lim.force_max;
    // Prediction ξ_k = Φ_k ξ_0 + Γ_k ũ + Ψ_k w for k = 0..H, by the recursion
    // Φ_{k+1} = A Φ_k, Γ_{k+1} = A Γ_k + B f_max e_kᵀ, Ψ_{k+1} = A Ψ_k + E e_kᵀ.
    let mut phi = vec![SMatrix::<f64, 4, 4>::identity()];
    let mut gam = vec![DMatrix::<f64>::zeros(4, h)];
    let mut psi = vec![DMatrix::<f64>::zeros(4, h + 1)];
    for k in 0..h {
        phi.push(car.ad * phi[k]);
        let mut g = DMatrix::from_iterator(4, 4, car.ad.iter().copied()) * &gam[k];
        let mut s = DMatrix::from_iterator(4, 4, car.ad.iter().copied()) * &psi[k];
        for i in 0..4 {
            g[(i, k)] += car.bd[i] * fs;
            s[(i, k)] += car.ed[i];
        }
        gam.push(g);
        psi.push(s);
    }
    let dyn4 = |m: &SMatrix<f64, 4, 4>| DMatrix::from_iterator(4, 4, m.iter().copied());
    let n_row = DMatrix::from_iterator(1, 4, car.n.iter().copied());
    // Hessian and linear-term maps (Clarabel's ½ zᵀPz: P = 2 × the quadratic form).
    let mut hu = DMatrix::<f64>::identity(h, h) * (car.r * fs * fs);
    let mut gx = DMatrix::<f64>::zeros(h, 4);
    let mut gw = DMatrix::<f64>::zeros(h, h + 1);
    for k in 0..=h {
        let wk = dyn4(if k == h { &car.s } else { &car.q });
        let gt_w = gam[k].transpose() * &wk;
        hu += &gt_w * &gam[k];
        gx += &gt_w * dyn4(&phi[k]);
        gw += &gt_w * &psi[k];
        if k < h {
            // The cross term 2 ξ_kᵀ N F_k, F_k = f_max ũ_k.
            let cross = (&n_row * &gam[k]) * fs; // 1 × H: Nᵀ Γ_k f_max
            for j in 0..h {
                hu[(k, j)] += cross[j];
                hu[(j, k)] += cross[j];
            }
            let nx = &n_row * dyn4(&phi[k]) * fs;
            let nw = &n_row * &psi[k] * fs;
            for j in 0..4 {
                gx[(k, j)] += nx[j];
            }
            for j in 0..=h {
                gw[(k, j)] += nw[j];
            }
        }
    }
    let mut p = Triplets::default();
    for j in 0..h {
        for i in 0..=j {
            p.add(i, j, hu[(i, j)] + hu[(j, i)]);
        }
    }
    let (gx, gw) = (gx * 2.0, gw * 2.0);

    // Inequalities: inputs, then the state rows (whose b moves with ξ_0 and w), then slacks.
    let mut ineq = Rows::default();
    let rate = input_rows(&mut ineq, h, lim.force_step / fs);
    let first = ineq.b.len();
    let travel_rows = if lim.travel.is_some() { 2 * h } else { 0 };
    let mut bx = DMatrix::<f64>::zeros(travel_rows + h, 4);
    let mut bw = DMatrix::<f64>::zeros(travel_rows + h, h + 1);
    // Row r: c ξ_k + (slack) ≤ rhs  ⇒  c Γ_k ũ + (slack) ≤ rhs − c Φ_k ξ_0 − c Ψ_k w.
    let mut state_row = |ineq: &mut Rows, c: [f64; 4], k: usize, slack: (usize, f64), rhs: f64| {
        let cv = DMatrix::from_row_slice(1, 4, &c);
        let cg = &cv * &gam[k];
        let r = ineq.push(
            (0..k).map(|j| (j, cg[j])).chain(std::iter::once(slack)),
            rhs,
        ) - first;
        bx.set_row(r, &(-(&cv * dyn4(&phi[k]))).row(0));
        bw.set_row(r, &(-(&cv * &psi[k])).row(0));
        r
    };
    if let (Some(l), Some(s)) = (lim.travel, cols.sigma) {
        for k in 1..=h {
            state_row(&mut ineq, [1.0, 0.0, 0.0, 0.0], k, (s + k - 1, -l), l);
            state_row(&mut ineq, [-1.0, 0.0, 0.0, 0.0], k, (s + k - 1, -l), l);
        }
    }
    let fst = car.static_load();
    let mut tyre_rows = Vec::with_capacity(h);
    for k in 1..=h {
        let c = [0.0, 0.0, car.p.kt, car.p.bt];
        tyre_rows.push(state_row(&mut ineq, c, k, (cols.tau + k - 1, -fst), fst));
    }
    // The tyre force's own road-velocity term −b_t w_k moves to the right-hand side.
    for (k, r) in tyre_rows.into_iter().enumerate() {
        bw[(r, k + 1)] += car.p.bt;
    }
    if lim.travel.is_some() {
        slack_rows(&mut ineq, cols, true);
    }
    slack_rows(&mut ineq, cols, false);
    let data = Data::Condensed {
        gx,
        gw,
        bx,
        bw,
        first,
    };
    (p, Rows::default(), ineq, rate, data)
}
