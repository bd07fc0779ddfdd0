//! The MPC quadratic program of any [`LqModel`] on Clarabel, built once and updated in place,
//! in two formulations of the same problem ([`Formulation`]).
//!
//! Sparse: decision variables z (Clarabel minimises ½ zᵀPz + qᵀz subject to A z + s = b,
//! s ∈ K):
//!
//! ```text
//! z = (ũ_0 … ũ_{H−1},  x̂_1 … x̂_H,  σ_1 … σ_H,  τ_1 … τ_H)
//! ```
//!
//! with the forces scaled as f = f_max ũ and the states x̂ = D⁻¹ x̃ (`scaling.rs`) so that every column is O(1), travel slacks σ_k (per corner, fraction of
//! the travel limit; only when `[limits] travel` is set) and tyre slacks τ_k (fraction of the
//! static load). The problem is
//!
//! ```text
//! min  Σ_{k<H} (x̃_kᵀQx̃_k + 2x̃_kᵀN f_k + f_kᵀR f_k) + x̃_Hᵀ S x̃_H + ρ Σ_k (σ_k + τ_k)
//! s.t. x̃_{k+1} = A_d x̃_k + B_d f_k + E_d w_k                      (zero cone)
//!      |f_k,i| ≤ F_max,  |f_k,i − f_k−1,i| ≤ Ḟ_max T  (f_−1: the held command)   (hard)
//!      |travel_i·x̃_k + o_t| ≤ L (1 + σ_k,i)                          (soft travel)
//!      g_i tyre_i·x̃_k + o_f ≤ F_s,i (1 + τ_k,i)                       (soft lift-off)
//!      σ, τ ≥ 0
//! ```
//!
//! (the road's velocities w_k and row offsets o of [`LqModel::offsets`]). x̃_0 is the
//! measurement, so its cost term 2x̃_0ᵀN f_0 is linear in ũ_0 (in q) and its dynamics enter b.
//! The L1 slack penalty is exact (the hard solution is recovered whenever it exists) for ρ
//! above the constraints' Lagrange multipliers, and the problem is always feasible: the force
//! and rate boxes contain the held command, and the slacks absorb any state violation. Only q
//! (through x̃_0) and b (x̃_0, the road, f_−1) change between samples, so the sparsity pattern
//! and the KKT symbolic factorisation are fixed.
//!
//! Condensed: the states are eliminated with the prediction
//!
//! ```text
//! x̂_k = Â^k x̂_0 + Σ_{j<k} Â^(k−1−j) (B̂ f_j + c_j) = Φ_k x̂_0 + Γ_k ũ + Ψ_k c,   c_j = Ê w_j
//! ```
//!
//! leaving z = (ũ, σ, τ) with a dense Hessian
//! P_u = 2 (Σ_k Γ_kᵀ W_k Γ_k + f_max Σ_{k<H} (Γ_kᵀ N E_kᵀ + E_k Nᵀ Γ_k) + f_max² diag(R)),
//! W_k = Q (k < H) or S (k = H), E_k the columns of ũ_k, no equalities, and the soft rows dense
//! in ũ (block lower triangular). The per-sample data are q_u = G_x x̂_0 + G_c c and the soft
//! rows of b, b_0 + B_x x̂_0 + B_c c − o, with the matrices formed once. Same minimiser as the
//! sparse problem (tested).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SupportedConeT,
    VectorProblemDataUpdate, ZeroConeT,
};
use nalgebra::{DMatrix, DVector, DVectorViewMut, RowSVector, SVector};

use super::Outcome;
use super::scaling::Scaled;
use crate::control::lq::model::LqModel;

/// How the QP is posed to the solver (same minimiser).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Formulation {
    /// States as variables, dynamics as equalities: (N + 3C) H variables (the quarter car 7H),
    /// sparse KKT.
    Sparse,
    /// States eliminated: 3C H variables, dense Hessian and dense soft rows.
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

/// Column layout of the decision vector (both formulations) and the rows the per-sample data
/// go to.
#[derive(Debug, Clone, Default)]
struct Layout {
    /// Horizon H and corners C.
    h: usize,
    c: usize,
    /// State columns (N H sparse, 0 condensed).
    states: usize,
    travel: bool,
    /// First rate row (its right-hand side carries f_−1).
    rate: usize,
    /// The upper travel row of each (k, i), C (k − 1) + i (the lower one follows it).
    travel_rows: Vec<usize>,
    /// The tyre row of each (k, i).
    tyre_rows: Vec<usize>,
}

impl Layout {
    fn u(&self, k: usize, i: usize) -> usize {
        self.c * k + i
    }
    fn x<const N: usize>(&self, k: usize, j: usize) -> usize {
        self.c * self.h + N * (k - 1) + j
    }
    fn sigma(&self, k: usize, i: usize) -> usize {
        self.c * self.h + self.states + self.c * (k - 1) + i
    }
    fn tau(&self, k: usize, i: usize) -> usize {
        let travel = if self.travel { self.c * self.h } else { 0 };
        self.c * self.h + self.states + travel + self.c * (k - 1) + i
    }
    fn vars(&self) -> usize {
        self.tau(self.h, self.c - 1) + 1
    }
}

/// The entries of `e` that are not zero (structural zeros of the kinematic rows are skipped).
fn nonzero(mut e: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    e.retain(|&(_, v)| v != 0.0);
    e
}

/// The hard input rows of both formulations (force box, then rate box, in units of ũ): sets
/// the layout's first rate row. An unlimited rate keeps its rows with a bound no step reaches.
fn input_rows(r: &mut Rows, l: &mut Layout, du: f64) {
    for k in 0..l.h {
        for i in 0..l.c {
            r.push([(l.u(k, i), 1.0)], 1.0);
            r.push([(l.u(k, i), -1.0)], 1.0);
        }
    }
    l.rate = r.b.len();
    for k in 0..l.h {
        for i in 0..l.c {
            for sign in [1.0, -1.0] {
                let prev = k.checked_sub(1).map(|p| (l.u(p, i), -sign));
                r.push([(l.u(k, i), sign)].into_iter().chain(prev), du.min(1e9));
            }
        }
    }
}

/// `state(row, g, k)`: the entries of g x̂_k in soft row `row` (see [`soft_rows`]).
type StateEntries<'a, const N: usize> =
    dyn FnMut(usize, &RowSVector<f64, N>, usize) -> Vec<(usize, f64)> + 'a;

/// The soft rows of both formulations, each slack's bound after its own soft rows:
/// `state(row, g, k)` gives the entries of g x̂_k in the row about to be pushed (and records
/// its data).
fn soft_rows<const N: usize, const C: usize>(
    r: &mut Rows,
    l: &mut Layout,
    lq: &LqModel<N, C>,
    sc: &Scaled<N, C>,
    travel: Option<f64>,
    state: &mut StateEntries<'_, N>,
) {
    let h = l.h;
    if let Some(lim) = travel {
        for k in 1..=h {
            for i in 0..C {
                l.travel_rows.push(r.b.len());
                for sign in [1.0, -1.0] {
                    let g = sc.travel.row(i) * sign;
                    let mut e = state(r.b.len(), &g, k);
                    e.push((l.sigma(k, i), -lim));
                    r.push(e, lim);
                }
                r.push([(l.sigma(k, i), -1.0)], 0.0);
            }
        }
    }
    for k in 1..=h {
        for i in 0..C {
            l.tyre_rows.push(r.b.len());
            let g = lq.tyre_row(&sc.wheel, &sc.wheel_velocity, i);
            let mut e = state(r.b.len(), &g, k);
            e.push((l.tau(k, i), -lq.static_load[i]));
            r.push(e, lq.static_load[i]);
            r.push([(l.tau(k, i), -1.0)], 0.0);
        }
    }
}

/// The condensed formulation's per-sample maps (module doc).
struct Condensed {
    gx: DMatrix<f64>,
    gc: DMatrix<f64>,
    bx: DMatrix<f64>,
    bc: DMatrix<f64>,
    /// The first soft row (row r of B_x, B_c is row `first + r` of b).
    first: usize,
    /// The stacked stage inputs c, scaled states.
    c: DVector<f64>,
}

/// The MPC problem of a model and its Clarabel solver.
pub struct MpcQp<const N: usize, const C: usize> {
    lq: LqModel<N, C>,
    lim: QpLimits,
    sc: Scaled<N, C>,
    solver: DefaultSolver<f64>,
    q: Vec<f64>,
    /// q with x̃_0 = 0 (the slack penalties).
    q0: Vec<f64>,
    b: Vec<f64>,
    /// b with x̃_0 = 0, a standing road, f_−1 = 0 (the constant part).
    b0: Vec<f64>,
    l: Layout,
    condensed: Option<Condensed>,
}

impl<const N: usize, const C: usize> MpcQp<N, C> {
    /// Builds the QP of `lq` (its period is the MPC sample time) and sets up the solver.
    pub fn new(lq: &LqModel<N, C>, lim: &QpLimits) -> Self {
        let h = lim.horizon;
        let fs = lim.force_max;
        let sc = Scaled::new(lq, fs, h);
        let mut l = Layout {
            h,
            c: C,
            states: match lim.formulation {
                Formulation::Sparse => N * h,
                Formulation::Condensed => 0,
            },
            travel: lim.travel.is_some(),
            ..Layout::default()
        };
        let nz = l.vars();
        let mut q = vec![0.0; nz];
        for k in 1..=h {
            for i in 0..C {
                if l.travel {
                    q[l.sigma(k, i)] = lim.penalty;
                }
                q[l.tau(k, i)] = lim.penalty;
            }
        }
        let (p, rows, n_eq, condensed) = match lim.formulation {
            Formulation::Sparse => {
                let (p, rows, n_eq) = sparse(lq, &sc, lim, &mut l);
                (p, rows, n_eq, None)
            }
            Formulation::Condensed => {
                let (p, rows, c) = condensed(lq, &sc, lim, &mut l);
                (p, rows, 0, Some(c))
            }
        };
        let m = rows.b.len();
        let cones: [SupportedConeT<f64>; 2] = [ZeroConeT(n_eq), NonnegativeConeT(m - n_eq)];
        let solver = DefaultSolver::new(
            &p.into_csc(nz, nz),
            &q,
            &rows.a.into_csc(m, nz),
            &rows.b,
            &cones,
            settings(),
        )
        .expect("the MPC QP is well formed by construction");
        Self {
            lq: *lq,
            lim: *lim,
            sc,
            solver,
            q0: q.clone(),
            q,
            b0: rows.b.clone(),
            b: rows.b,
            l,
            condensed,
        }
    }

    /// The model behind the QP.
    pub fn model(&self) -> &LqModel<N, C> {
        &self.lq
    }

    /// Sets Clarabel's gap and feasibility tolerances to `tol` (default 1e-8).
    pub fn set_tolerance(&mut self, tol: f64) {
        self.solver
            .update_settings(settings_with_tolerance(tol))
            .expect("only tolerances change");
    }

    /// Writes this sample's data into q and b and solves: the measured x̃_0 (dynamics and
    /// cross term), the held forces `held` (N, the rate rows) and the predicted road heights
    /// `r` (r_0 … r_{H+1}, m: their velocities drive the dynamics, their offsets shift the soft
    /// rows). No allocation besides Clarabel's own.
    pub(super) fn solve(
        &mut self,
        xt: &SVector<f64, N>,
        held: &SVector<f64, C>,
        r: &[SVector<f64, C>],
    ) -> Outcome<C> {
        let (lq, sc, l) = (&self.lq, &self.sc, &self.l);
        let (h, fs) = (l.h, self.lim.force_max);
        let x0 = sc.state(xt);
        self.q.copy_from_slice(&self.q0);
        self.b.copy_from_slice(&self.b0);
        match self.condensed.as_mut() {
            None => {
                for i in 0..C {
                    let cross = (sc.n.column(i).transpose() * x0)[0];
                    self.q[l.u(0, i)] = 2.0 * fs * cross;
                }
                let x1 = sc.ad * x0;
                for k in 0..h {
                    let d = sc.ed * lq.velocity(r, k);
                    for j in 0..N {
                        self.b[N * k + j] += d[j] + if k == 0 { x1[j] } else { 0.0 };
                    }
                }
            }
            Some(cd) => {
                for k in 0..h {
                    let d = sc.ed * lq.velocity(r, k);
                    cd.c.rows_mut(N * k, N).copy_from(&d);
                }
                let mut qu = DVectorViewMut::from_slice(&mut self.q[..C * h], C * h);
                qu.gemv(1.0, &cd.gx, &x0, 0.0);
                qu.gemv(1.0, &cd.gc, &cd.c, 1.0);
                let rows = cd.bx.nrows();
                let mut bs = DVectorViewMut::from_slice(&mut self.b[cd.first..], rows);
                bs.gemv(1.0, &cd.bx, &x0, 1.0);
                bs.gemv(1.0, &cd.bc, &cd.c, 1.0);
            }
        }
        for i in 0..C {
            self.b[l.rate + 2 * i] += held[i] / fs;
            self.b[l.rate + 2 * i + 1] -= held[i] / fs;
        }
        for k in 1..=h {
            let (travel, tyre) = lq.offsets(r, k);
            for i in 0..C {
                let at = C * (k - 1) + i;
                if l.travel {
                    self.b[l.travel_rows[at]] -= travel[i];
                    self.b[l.travel_rows[at] + 1] += travel[i];
                }
                self.b[l.tyre_rows[at]] -= tyre[i];
            }
        }
        solve(&mut self.solver, &self.q, &self.b);
        let sol = &self.solver.solution;
        Outcome {
            status: sol.status,
            iterations: sol.iterations,
            u0: SVector::from_fn(|i, _| sol.x[l.u(0, i)]),
            travel: SVector::from_fn(|i, _| if l.travel { sol.x[l.sigma(1, i)] } else { 0.0 }),
            tyre: SVector::from_fn(|i, _| sol.x[l.tau(1, i)]),
        }
    }
}

/// The sparse formulation (module doc): Hessian, rows (dynamics first) and their number.
fn sparse<const N: usize, const C: usize>(
    lq: &LqModel<N, C>,
    sc: &Scaled<N, C>,
    lim: &QpLimits,
    l: &mut Layout,
) -> (Triplets, Rows, usize) {
    let (h, fs) = (l.h, lim.force_max);
    // Cost: upper triangle of P (Clarabel's ½ zᵀPz, hence the factors 2).
    let mut p = Triplets::default();
    for k in 0..h {
        for i in 0..C {
            for j in i..C {
                p.add(l.u(k, i), l.u(k, j), 2.0 * lq.r[(i, j)] * fs * fs);
            }
            if k >= 1 {
                for a in 0..N {
                    p.add(l.u(k, i), l.x::<N>(k, a), 2.0 * sc.n[(a, i)] * fs);
                }
            }
        }
    }
    for k in 1..=h {
        let w = if k == h { &sc.s } else { &sc.q };
        for col in 0..N {
            for a in 0..=col {
                p.add(l.x::<N>(k, a), l.x::<N>(k, col), 2.0 * w[(a, col)]);
            }
        }
    }
    // Dynamics (zero cone; x̂_0 is not a variable: its term Â x̂_0 is in b), then the
    // inequalities (nonnegative cone), one row list in that order.
    let mut rows = Rows::default();
    for k in 0..h {
        for row in 0..N {
            let mut e = vec![(l.x::<N>(k + 1, row), 1.0)];
            if k >= 1 {
                e.extend((0..N).map(|j| (l.x::<N>(k, j), -sc.ad[(row, j)])));
            }
            e.extend((0..C).map(|i| (l.u(k, i), -sc.bd[(row, i)] * fs)));
            rows.push(nonzero(e), 0.0);
        }
    }
    let n_eq = rows.b.len();
    input_rows(&mut rows, l, lim.force_step / fs);
    let cols = l.clone();
    soft_rows(&mut rows, l, lq, sc, lim.travel, &mut |_, g, k| {
        nonzero((0..N).map(|j| (cols.x::<N>(k, j), g[j])).collect())
    });
    (p, rows, n_eq)
}

/// The condensed formulation (module doc): Hessian, rows and the per-sample maps.
fn condensed<const N: usize, const C: usize>(
    lq: &LqModel<N, C>,
    sc: &Scaled<N, C>,
    lim: &QpLimits,
    l: &mut Layout,
) -> (Triplets, Rows, Condensed) {
    let (h, fs) = (l.h, lim.force_max);
    let (nu, nc) = (C * h, N * h);
    let a = DMatrix::from_column_slice(N, N, sc.ad.as_slice());
    // Prediction x̂_k = Φ_k x̂_0 + Γ_k ũ + Ψ_k c, k = 0 … H:
    // Φ_{k+1} = Â Φ_k, Γ_{k+1} = Â Γ_k + B̂ f_max E_kᵀ, Ψ_{k+1} = Â Ψ_k + I at stage k.
    let mut phi = vec![DMatrix::<f64>::identity(N, N)];
    let mut gam = vec![DMatrix::<f64>::zeros(N, nu)];
    let mut psi = vec![DMatrix::<f64>::zeros(N, nc)];
    for k in 0..h {
        phi.push(&a * &phi[k]);
        let mut g = &a * &gam[k];
        let mut s = &a * &psi[k];
        for r in 0..N {
            for i in 0..C {
                g[(r, C * k + i)] += sc.bd[(r, i)] * fs;
            }
            s[(r, N * k + r)] += 1.0;
        }
        gam.push(g);
        psi.push(s);
    }
    let dense = |m: &[f64], rows: usize, cols: usize| DMatrix::from_column_slice(rows, cols, m);
    let nt = dense(sc.n.transpose().as_slice(), C, N);
    // ½ ũᵀ H_u ũ + ũᵀ(G_x x̂_0 + G_c c) up to a constant, H_u = 2 × the quadratic form.
    let mut hu = DMatrix::<f64>::zeros(nu, nu);
    let mut gx = DMatrix::<f64>::zeros(nu, N);
    let mut gc = DMatrix::<f64>::zeros(nu, nc);
    for k in 0..=h {
        let wk = dense(
            if k == h {
                sc.s.as_slice()
            } else {
                sc.q.as_slice()
            },
            N,
            N,
        );
        let gt_w = gam[k].transpose() * &wk;
        hu += &gt_w * &gam[k];
        gx += &gt_w * &phi[k];
        gc += &gt_w * &psi[k];
        if k < h {
            // The cross term 2 x̂_kᵀ N f_k, f_k = f_max ũ_k, and f_kᵀ R f_k.
            let cross = &nt * &gam[k] * fs; // C × CH: Nᵀ Γ_k f_max
            let (nx, ncv) = (&nt * &phi[k] * fs, &nt * &psi[k] * fs);
            for i in 0..C {
                let row = C * k + i;
                for j in 0..nu {
                    hu[(row, j)] += cross[(i, j)];
                    hu[(j, row)] += cross[(i, j)];
                }
                for j in 0..C {
                    hu[(row, C * k + j)] += lq.r[(i, j)] * fs * fs;
                }
                for j in 0..N {
                    gx[(row, j)] += nx[(i, j)];
                }
                for j in 0..nc {
                    gc[(row, j)] += ncv[(i, j)];
                }
            }
        }
    }
    let mut p = Triplets::default();
    for j in 0..nu {
        for i in 0..=j {
            p.add(i, j, hu[(i, j)] + hu[(j, i)]);
        }
    }
    // Inequalities: inputs, then the soft rows (whose b moves with x̂_0 and c).
    let mut rows = Rows::default();
    input_rows(&mut rows, l, lim.force_step / fs);
    let first = rows.b.len();
    let soft = (if lim.travel.is_some() { 3 } else { 0 }) * C * h + 2 * C * h;
    let mut bx = DMatrix::<f64>::zeros(soft, N);
    let mut bc = DMatrix::<f64>::zeros(soft, nc);
    // Row: g x̂_k + (slack) ≤ rhs  ⇒  g Γ_k ũ + (slack) ≤ rhs − g Φ_k x̂_0 − g Ψ_k c.
    soft_rows(&mut rows, l, lq, sc, lim.travel, &mut |row, g, k| {
        let gv = dense(g.as_slice(), 1, N);
        bx.set_row(row - first, &(-(&gv * &phi[k])).row(0));
        bc.set_row(row - first, &(-(&gv * &psi[k])).row(0));
        let cg = &gv * &gam[k];
        nonzero((0..nu).map(|j| (j, cg[j])).collect())
    });
    let cd = Condensed {
        gx: gx * 2.0,
        gc: gc * 2.0,
        bx,
        bc,
        first,
        c: DVector::zeros(nc),
    };
    (p, rows, cd)
}
