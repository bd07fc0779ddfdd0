//! A primal-dual interior-point solver for the constrained linear-quadratic control problems of
//! the MPC, whose Newton step is one Riccati recursion over the horizon (no_std, no allocation:
//! the caller owns the per-stage workspace, a slice of [`Stage`]).
//!
//! # Problem
//!
//! Inputs u_k ∈ ℝ^C (k = 0 … H−1), states x_k ∈ ℝ^N (x_0 given), soft slacks σ ≥ 0:
//!
//! ```text
//! min  Σ_{k<H} (½ x_kᵀQx_k + x_kᵀN u_k + ½ u_kᵀR u_k) + ½ x_Hᵀ Q_f x_H + ρ Σ σ
//! s.t. x_{k+1} = A x_k + B u_k + c_k
//!      |u_k,i| ≤ ū_i                          (hard box)
//!      |u_k,i − u_{k−1,i}| ≤ δ_i, u_{−1} given  (hard rate)
//!      lo_{k,j} − σ ≤ (G x_k)_j ≤ hi_{k,j} + σ  (soft, k = 1 … H; one slack a side)
//! ```
//!
//! with two blocks of S soft rows (G_1, G_2; each side of a block on or off). A two-sided row
//! with a slack a side has the same minimiser as one shared slack |·| ≤ 1 + σ, since at most one
//! side is violated; with exact penalties (ρ above the rows' multipliers) the hard solution is
//! recovered whenever it exists, and the problem is always feasible.
//!
//! # Algorithm
//!
//! Mehrotra's predictor–corrector primal-dual interior-point method (Nocedal & Wright 2006,
//! §16.6 / §14.2) in the structure of Rao, Wright & Rawlings (1998), "Application of
//! interior-point methods to model predictive control", JOTA 99(3): every inequality i has a
//! slack s_i > 0 and a multiplier λ_i > 0 (and a soft row its σ_i > 0 with multiplier μ_i > 0).
//! Eliminating s, σ, μ and λ from the Newton system leaves, per row, Δλ_i = W_i (g_iᵀΔz + e_i)
//! with
//!
//! ```text
//! W_i = λ_i/s_i (hard),  1/(s_i/λ_i + σ_i/μ_i) (soft)
//! e_i = r_p,i − r_c,i/λ_i [+ (r_c',i + σ_i r_σ,i)/μ_i]
//! ```
//!
//! (r_p = g z + s − b − σ primal, r_σ = ρ − λ − μ, r_c = λs − target, r_c' = σμ − target), so
//! the step Δz is the solution of an equality-constrained LQ problem with Hessian
//! H + Σ W_i g_i g_iᵀ and linear term ∇f + Σ g_i (λ_i + W_i e_i), subject to the linearised
//! dynamics. The rate rows couple u_k and u_{k−1}: the recursion carries the value function
//! V_k(x_k, p_k) = ½ [x; p]ᵀ P_k [x; p] + v_kᵀ[x; p] of the state and the previous input
//! p_k = u_{k−1} (blocks P_xx, P_xp, P_pp), which costs 2N³ + O(N²C) per stage; the Cholesky
//! factor of each stage's C×C input Hessian is shared by the predictor and corrector solves
//! (the factor pass runs once an iteration, the vector pass twice). Iterates keep the dynamics
//! exactly (x is simulated from u at the start, and every step satisfies the linearised,
//! i.e. exact, dynamics), so the only dual residual is the reduced gradient, computed with the
//! costate recursion ν_{k−1} = Aᵀν_k − ∇_{x_k}ℒ.
//!
//! # Tolerances
//!
//! Converged when the primal residual max |r_p| ≤ ε, the slack-dual residual
//! max |r_σ| ≤ ε (1 + ρ), the reduced gradient ≤ ε (1 + max |∇_u f|) and the mean
//! complementarity ≤ ε_gap, with ε = 1e-9, ε_gap = 1e-10 by default ([`IpmSettings`]); a solve
//! that does not meet them in `max_iterations` reports [`IpmStatus::MaxIterations`]. The
//! iterates stay strictly inside the hard box up to the fraction-to-boundary rule (0.995).

use nalgebra::{Cholesky, SMatrix, SVector};

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IpmSettings {
    /// Feasibility and stationarity tolerance ε (relative, see the module doc).
    pub tol: f64,
    /// Mean complementarity tolerance ε_gap.
    pub tol_gap: f64,
    /// Iteration limit.
    pub max_iterations: u32,
}

impl Default for IpmSettings {
    fn default() -> Self {
        Self {
            tol: 1e-9,
            tol_gap: 1e-12,
            max_iterations: 50,
        }
    }
}

/// Outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IpmStatus {
    /// All tolerances met.
    Solved,
    /// A stage Hessian lost positive definiteness to rounding (the weights W of strongly
    /// active rows reach 1e15 near the end) after the iterate had met the tolerances relaxed
    /// 1000-fold (ε_r = 1000 ε, ε_gap,r = 1000 ε_gap): the iterate is returned.
    ReducedAccuracy,
    /// The iteration limit was reached first.
    MaxIterations,
    /// A stage Hessian was not positive definite or an iterate was not finite.
    NumericalError,
}

/// One block of S soft rows G x_k with a slack per side; `lower`/`upper` switch the sides on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoftRows<const N: usize, const S: usize> {
    /// Row matrix G (rows normalised so that a unit slack is a unit violation).
    pub g: SMatrix<f64, S, N>,
    /// The lower side lo − σ ≤ G x is a constraint.
    pub lower: bool,
    /// The upper side G x ≤ hi + σ is a constraint.
    pub upper: bool,
}

/// The problem data that do not change between solves (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqProblem<const N: usize, const C: usize, const S: usize> {
    /// State transition A.
    pub a: SMatrix<f64, N, N>,
    /// Input matrix B.
    pub b: SMatrix<f64, N, C>,
    /// State weight Q (stages 1 … H−1; x_0's cost is constant).
    pub q: SMatrix<f64, N, N>,
    /// Cross weight N.
    pub n: SMatrix<f64, N, C>,
    /// Input weight R (positive definite).
    pub r: SMatrix<f64, C, C>,
    /// Terminal weight Q_f.
    pub qf: SMatrix<f64, N, N>,
    /// Input bound ū (> 0).
    pub u_max: SVector<f64, C>,
    /// Input change bound δ per stage (> 0).
    pub du_max: SVector<f64, C>,
    /// The two blocks of soft state rows.
    pub soft: [SoftRows<N, S>; 2],
    /// Exact penalty ρ per unit slack.
    pub penalty: f64,
}

/// One side of a group of M inequality rows g z ≤ b (+ σ): slack, multiplier and the Newton
/// quantities of the module doc.
#[derive(Debug, Clone, Copy)]
struct Side<const M: usize> {
    s: SVector<f64, M>,
    lam: SVector<f64, M>,
    sig: SVector<f64, M>,
    mu: SVector<f64, M>,
    ds: SVector<f64, M>,
    dlam: SVector<f64, M>,
    dsig: SVector<f64, M>,
    dmu: SVector<f64, M>,
    w: SVector<f64, M>,
    e: SVector<f64, M>,
    rp: SVector<f64, M>,
    rs: SVector<f64, M>,
    rc: SVector<f64, M>,
    rc2: SVector<f64, M>,
}

impl<const M: usize> Side<M> {
    fn new() -> Self {
        let z = SVector::zeros();
        Self {
            s: z,
            lam: z,
            sig: z,
            mu: z,
            ds: z,
            dlam: z,
            dsig: z,
            dmu: z,
            w: z,
            e: z,
            rp: z,
            rs: z,
            rc: z,
            rc2: z,
        }
    }

    /// Starting point for row values `v` and bounds `b`: strictly feasible slacks (the soft
    /// slack σ absorbs any violation), unit multipliers (μ = ρ − λ, so r_σ = 0).
    fn init(&mut self, v: &SVector<f64, M>, b: &SVector<f64, M>, soft: Option<f64>) {
        for i in 0..M {
            let gap = b[i] - v[i];
            match soft {
                None => {
                    self.s[i] = gap.max(1e-2);
                    self.lam[i] = 1.0;
                }
                Some(rho) => {
                    self.sig[i] = (-gap).max(0.0) + 1.0;
                    self.s[i] = gap.max(0.0) + 1.0;
                    self.lam[i] = (0.5 * rho).min(1.0);
                    self.mu[i] = rho - self.lam[i];
                }
            }
        }
    }

    /// Residuals r_p, r_σ at row values `v`.
    fn residuals(&mut self, v: &SVector<f64, M>, b: &SVector<f64, M>, soft: Option<f64>) {
        self.rp = v + self.s - b - self.sig;
        if let Some(rho) = soft {
            self.rs = SVector::repeat(rho) - self.lam - self.mu;
        }
    }

    /// W and e for the complementarity target `target` (predictor: 0, `corr` false; corrector:
    /// σμ with the affine step's second-order term, `corr` true).
    fn weights(&mut self, target: f64, corr: bool, soft: bool) {
        for i in 0..M {
            let mut rc = self.lam[i] * self.s[i] - target;
            if corr {
                rc += self.dlam[i] * self.ds[i];
            }
            self.rc[i] = rc;
            let (s, l) = (self.s[i], self.lam[i]);
            if soft {
                let mut rc2 = self.mu[i] * self.sig[i] - target;
                if corr {
                    rc2 += self.dmu[i] * self.dsig[i];
                }
                self.rc2[i] = rc2;
                let (sg, mu) = (self.sig[i], self.mu[i]);
                self.w[i] = 1.0 / (s / l + sg / mu);
                self.e[i] = self.rp[i] - rc / l + (rc2 + sg * self.rs[i]) / mu;
            } else {
                self.w[i] = l / s;
                self.e[i] = self.rp[i] - rc / l;
            }
        }
    }

    /// The linear term λ + W e of the LQ subproblem.
    fn lin(&self) -> SVector<f64, M> {
        self.lam + self.w.component_mul(&self.e)
    }

    /// The step of every row quantity from the rows' change `dv` = g Δz.
    fn recover(&mut self, dv: &SVector<f64, M>, soft: bool) {
        for i in 0..M {
            let dl = self.w[i] * (dv[i] + self.e[i]);
            self.dlam[i] = dl;
            self.ds[i] = (-self.rc[i] - self.s[i] * dl) / self.lam[i];
            if soft {
                self.dsig[i] =
                    (-self.rc2[i] - self.sig[i] * self.rs[i] + self.sig[i] * dl) / self.mu[i];
                self.dmu[i] = self.rs[i] - dl;
            }
        }
    }

    /// Largest α ≤ `alpha` keeping every slack and multiplier nonnegative.
    fn max_step(&self, mut alpha: f64, soft: bool) -> f64 {
        let mut cap = |x: &SVector<f64, M>, dx: &SVector<f64, M>| {
            for i in 0..M {
                if dx[i] < 0.0 {
                    alpha = alpha.min(-x[i] / dx[i]);
                }
            }
        };
        cap(&self.s, &self.ds);
        cap(&self.lam, &self.dlam);
        if soft {
            cap(&self.sig, &self.dsig);
            cap(&self.mu, &self.dmu);
        }
        alpha
    }

    /// Σ complementarity after a step α.
    fn gap(&self, alpha: f64, soft: bool) -> f64 {
        let mut g = 0.0;
        for i in 0..M {
            g += (self.s[i] + alpha * self.ds[i]) * (self.lam[i] + alpha * self.dlam[i]);
            if soft {
                g += (self.sig[i] + alpha * self.dsig[i]) * (self.mu[i] + alpha * self.dmu[i]);
            }
        }
        g
    }

    fn step(&mut self, alpha: f64, soft: bool) {
        self.s += self.ds * alpha;
        self.lam += self.dlam * alpha;
        if soft {
            self.sig += self.dsig * alpha;
            self.mu += self.dmu * alpha;
        }
    }

    fn residual_norms(&self, soft: bool) -> (f64, f64) {
        (self.rp.amax(), if soft { self.rs.amax() } else { 0.0 })
    }
}

/// Both sides lo ≤ v ≤ hi of M rows (the lower side as −v ≤ −lo), either side optional.
#[derive(Debug, Clone, Copy)]
struct Pair<const M: usize> {
    hi: Side<M>,
    lo: Side<M>,
}

/// Which sides of a pair are constraints, and whether they carry slacks.
#[derive(Debug, Clone, Copy)]
struct Kind {
    lower: bool,
    upper: bool,
    soft: Option<f64>,
}

impl Kind {
    fn count(&self) -> usize {
        usize::from(self.lower) + usize::from(self.upper)
    }
}

impl<const M: usize> Pair<M> {
    fn new() -> Self {
        Self {
            hi: Side::new(),
            lo: Side::new(),
        }
    }

    /// Calls `f` on each side that is on, with the sign of its row (+1 upper, −1 lower).
    fn each(&mut self, k: Kind, mut f: impl FnMut(&mut Side<M>, f64)) {
        if k.upper {
            f(&mut self.hi, 1.0);
        }
        if k.lower {
            f(&mut self.lo, -1.0);
        }
    }

    fn fold(&self, k: Kind, mut f: impl FnMut(&Side<M>, f64)) {
        if k.upper {
            f(&self.hi, 1.0);
        }
        if k.lower {
            f(&self.lo, -1.0);
        }
    }

    fn init(&mut self, k: Kind, v: &SVector<f64, M>, lo: &SVector<f64, M>, hi: &SVector<f64, M>) {
        self.each(k, |s, sign| {
            let b = if sign > 0.0 { *hi } else { -lo };
            s.init(&(v * sign), &b, k.soft);
        });
    }

    fn residuals(
        &mut self,
        k: Kind,
        v: &SVector<f64, M>,
        lo: &SVector<f64, M>,
        hi: &SVector<f64, M>,
    ) {
        self.each(k, |s, sign| {
            let b = if sign > 0.0 { *hi } else { -lo };
            s.residuals(&(v * sign), &b, k.soft);
        });
    }

    fn weights(&mut self, k: Kind, target: f64, corr: bool) {
        self.each(k, |s, _| s.weights(target, corr, k.soft.is_some()));
    }

    /// Diagonal weight and linear term of the pair in the LQ subproblem (in terms of v).
    fn quad_lin(&self, k: Kind) -> (SVector<f64, M>, SVector<f64, M>) {
        let (mut w, mut l) = (SVector::zeros(), SVector::zeros());
        self.fold(k, |s, sign| {
            w += s.w;
            l += s.lin() * sign;
        });
        (w, l)
    }

    /// The multipliers' contribution to ∇_v ℒ.
    fn multiplier(&self, k: Kind) -> SVector<f64, M> {
        let mut l = SVector::zeros();
        self.fold(k, |s, sign| l += s.lam * sign);
        l
    }

    fn recover(&mut self, k: Kind, dv: &SVector<f64, M>) {
        self.each(k, |s, sign| s.recover(&(dv * sign), k.soft.is_some()));
    }

    fn max_step(&self, k: Kind, mut alpha: f64) -> f64 {
        self.fold(k, |s, _| alpha = s.max_step(alpha, k.soft.is_some()));
        alpha
    }

    fn gap(&self, k: Kind, alpha: f64) -> f64 {
        let mut g = 0.0;
        self.fold(k, |s, _| g += s.gap(alpha, k.soft.is_some()));
        g
    }

    fn step(&mut self, k: Kind, alpha: f64) {
        self.each(k, |s, _| s.step(alpha, k.soft.is_some()));
    }

    fn residual_norms(&self, k: Kind) -> (f64, f64) {
        let (mut p, mut d) = (0.0f64, 0.0f64);
        self.fold(k, |s, _| {
            let (a, b) = s.residual_norms(k.soft.is_some());
            p = p.max(a);
            d = d.max(b);
        });
        (p, d)
    }
}

/// Per-stage data, iterate and Riccati factors of stage k (input u_k, state x_{k+1}).
#[derive(Debug, Clone, Copy)]
pub struct Stage<const N: usize, const C: usize, const S: usize> {
    /// Affine dynamics term c_k of x_{k+1} = A x_k + B u_k + c_k (set by the caller).
    pub c: SVector<f64, N>,
    /// Lower bounds of the soft rows at x_{k+1}, per block (set by the caller).
    pub lo: [SVector<f64, S>; 2],
    /// Upper bounds of the soft rows at x_{k+1}, per block (set by the caller).
    pub hi: [SVector<f64, S>; 2],
    u: SVector<f64, C>,
    x: SVector<f64, N>,
    du: SVector<f64, C>,
    dx: SVector<f64, N>,
    boxed: Pair<C>,
    rate: Pair<C>,
    soft: [Pair<S>; 2],
    /// LQ subproblem: input Hessian diagonal, rate weight, linear terms.
    r_diag: SVector<f64, C>,
    r_lin: SVector<f64, C>,
    w_rate: SVector<f64, C>,
    rho_rate: SVector<f64, C>,
    q_state: SMatrix<f64, N, N>,
    q_lin: SVector<f64, N>,
    /// Riccati factors: Cholesky of M_uu, gains u = K_x x + K_p p + k.
    l: SMatrix<f64, C, C>,
    kx: SMatrix<f64, C, N>,
    kp: SMatrix<f64, C, C>,
    kff: SVector<f64, C>,
    m_u: SVector<f64, C>,
}

impl<const N: usize, const C: usize, const S: usize> Default for Stage<N, C, S> {
    fn default() -> Self {
        Self {
            c: SVector::zeros(),
            lo: [SVector::zeros(); 2],
            hi: [SVector::zeros(); 2],
            u: SVector::zeros(),
            x: SVector::zeros(),
            du: SVector::zeros(),
            dx: SVector::zeros(),
            boxed: Pair::new(),
            rate: Pair::new(),
            soft: [Pair::new(); 2],
            r_diag: SVector::zeros(),
            r_lin: SVector::zeros(),
            w_rate: SVector::zeros(),
            rho_rate: SVector::zeros(),
            q_state: SMatrix::zeros(),
            q_lin: SVector::zeros(),
            l: SMatrix::zeros(),
            kx: SMatrix::zeros(),
            kp: SMatrix::zeros(),
            kff: SVector::zeros(),
            m_u: SVector::zeros(),
        }
    }
}

impl<const N: usize, const C: usize, const S: usize> Stage<N, C, S> {
    /// The input u_k of the last solve.
    pub fn u(&self) -> &SVector<f64, C> {
        &self.u
    }

    /// The predicted state x_{k+1} of the last solve.
    pub fn x(&self) -> &SVector<f64, N> {
        &self.x
    }

    /// Slack of soft row `j` of block `block` at x_{k+1} (the violated side's; 0 when met).
    pub fn slack(&self, block: usize, j: usize, kinds: &[SoftRows<N, S>; 2]) -> f64 {
        let p = &self.soft[block];
        let k = kinds[block];
        let mut s = 0.0f64;
        if k.upper {
            s = s.max(p.hi.sig[j]);
        }
        if k.lower {
            s = s.max(p.lo.sig[j]);
        }
        s
    }
}

/// What a solve reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IpmResult {
    /// Status.
    pub status: IpmStatus,
    /// Interior-point iterations.
    pub iterations: u32,
}

const HARD: Kind = Kind {
    lower: true,
    upper: true,
    soft: None,
};

impl<const N: usize, const C: usize, const S: usize> LqProblem<N, C, S> {
    fn soft_kind(&self, b: usize) -> Kind {
        Kind {
            lower: self.soft[b].lower,
            upper: self.soft[b].upper,
            soft: Some(self.penalty),
        }
    }

    /// Solves the problem from state `x0` and previous input `u_prev` (inside the box) over the
    /// horizon `stages.len()`, with the caller's per-stage data `c`, `lo`, `hi` set; the
    /// solution is left in `stages` ([`Stage::u`], [`Stage::x`]). Allocation-free.
    pub fn solve(
        &self,
        stages: &mut [Stage<N, C, S>],
        x0: &SVector<f64, N>,
        u_prev: &SVector<f64, C>,
        settings: &IpmSettings,
    ) -> IpmResult {
        let h = stages.len();
        if h == 0 {
            return IpmResult {
                status: IpmStatus::Solved,
                iterations: 0,
            };
        }
        let kinds = [self.soft_kind(0), self.soft_kind(1)];
        // Start: hold the previous input (clamped into the box), simulate, strictly interior
        // slacks and multipliers.
        let u_start = u_prev.zip_map(&self.u_max, |u, m| u.clamp(-m, m));
        let mut x = *x0;
        let mut p = *u_prev;
        for st in stages.iter_mut() {
            st.u = u_start;
            x = self.a * x + self.b * st.u + st.c;
            st.x = x;
            let dr = st.u - p;
            st.boxed.init(HARD, &st.u, &-self.u_max, &self.u_max);
            st.rate.init(HARD, &dr, &-self.du_max, &self.du_max);
            for (b, kind) in kinds.iter().enumerate() {
                let v = self.soft[b].g * st.x;
                st.soft[b].init(*kind, &v, &st.lo[b], &st.hi[b]);
            }
            p = st.u;
        }
        // Complementarity pairs: λs on the 4C hard rows, λs and σμ on every soft side.
        let count = (h * (4 * C + 2 * S * (kinds[0].count() + kinds[1].count()))) as f64;
        let mut iterations = 0;
        let fail = |relaxed: bool, iterations| IpmResult {
            status: if relaxed {
                IpmStatus::ReducedAccuracy
            } else {
                IpmStatus::NumericalError
            },
            iterations,
        };
        loop {
            // Residuals and the reduced gradient (costate recursion).
            let (rp, rs) = self.residuals(stages, u_prev, &kinds);
            let rd = self.reduced_gradient(stages, x0, &kinds);
            let mu = self.gap(stages, &kinds, 0.0) / count;
            if !(rp.is_finite() && rd.0.is_finite() && mu.is_finite()) {
                return fail(false, iterations);
            }
            let met = |scale: f64| {
                rp <= scale * settings.tol
                    && rs <= scale * settings.tol * (1.0 + self.penalty)
                    && rd.0 <= scale * settings.tol * (1.0 + rd.1)
                    && mu <= scale * settings.tol_gap
            };
            // Whether this iterate meets the relaxed tolerances (see `ReducedAccuracy`).
            let relaxed = met(1e3);
            if met(1.0) {
                return IpmResult {
                    status: IpmStatus::Solved,
                    iterations,
                };
            }
            if iterations >= settings.max_iterations {
                return IpmResult {
                    status: IpmStatus::MaxIterations,
                    iterations,
                };
            }
            iterations += 1;
            // Predictor (affine scaling).
            self.set_weights(stages, &kinds, 0.0, false);
            if !self.factor(stages) {
                return fail(relaxed, iterations);
            }
            self.newton(stages, x0, &kinds);
            let a_aff = self.max_step(stages, &kinds, 1.0);
            let mu_aff = self.gap(stages, &kinds, a_aff) / count;
            let ratio = mu_aff / mu;
            let centre = (ratio * ratio * ratio).min(1.0);
            // Corrector with centring: same factorisation, new right-hand side.
            self.set_weights(stages, &kinds, centre * mu, a_aff > 0.1);
            self.newton(stages, x0, &kinds);
            let alpha = (0.995 * self.max_step(stages, &kinds, 1.0 / 0.995)).min(1.0);
            for st in stages.iter_mut() {
                st.u += st.du * alpha;
                st.x += st.dx * alpha;
                st.boxed.step(HARD, alpha);
                st.rate.step(HARD, alpha);
                for (b, kind) in kinds.iter().enumerate() {
                    st.soft[b].step(*kind, alpha);
                }
            }
        }
    }

    /// Max |r_p| and max |r_σ| over every row, after updating them.
    fn residuals(
        &self,
        stages: &mut [Stage<N, C, S>],
        u_prev: &SVector<f64, C>,
        kinds: &[Kind; 2],
    ) -> (f64, f64) {
        let (mut rp, mut rs) = (0.0f64, 0.0f64);
        let mut p = *u_prev;
        for st in stages.iter_mut() {
            let u = st.u;
            st.boxed.residuals(HARD, &u, &-self.u_max, &self.u_max);
            st.rate
                .residuals(HARD, &(u - p), &-self.du_max, &self.du_max);
            let mut norms = [st.boxed.residual_norms(HARD), st.rate.residual_norms(HARD)];
            for (b, kind) in kinds.iter().enumerate() {
                let v = self.soft[b].g * st.x;
                st.soft[b].residuals(*kind, &v, &st.lo[b], &st.hi[b]);
                let n = st.soft[b].residual_norms(*kind);
                norms[0].0 = norms[0].0.max(n.0);
                norms[0].1 = norms[0].1.max(n.1);
            }
            for (a, b) in norms {
                rp = rp.max(a);
                rs = rs.max(b);
            }
            p = u;
        }
        (rp, rs)
    }

    /// The reduced gradient's max norm, and max |∇_u f| (its scale): ∇_u ℒ − Bᵀν with the
    /// costate ν_{k−1} = Aᵀν_k − ∇_{x_k}ℒ, ν_{H−1} = −∇_{x_H}ℒ.
    fn reduced_gradient(
        &self,
        stages: &[Stage<N, C, S>],
        x0: &SVector<f64, N>,
        kinds: &[Kind; 2],
    ) -> (f64, f64) {
        let h = stages.len();
        let mut nu = SVector::<f64, N>::zeros();
        let (mut rd, mut scale) = (0.0f64, 0.0f64);
        for k in (0..h).rev() {
            let st = &stages[k];
            // ∇_{x_{k+1}} ℒ: its cost, its cross term with u_{k+1}, its soft rows.
            let mut gx = if k + 1 == h {
                self.qf * st.x
            } else {
                self.q * st.x + self.n * stages[k + 1].u
            };
            for (b, kind) in kinds.iter().enumerate() {
                gx += self.soft[b].g.transpose() * st.soft[b].multiplier(*kind);
            }
            nu = self.a.transpose() * nu - gx;
            let xk = if k == 0 { *x0 } else { stages[k - 1].x };
            let fu = self.r * st.u + self.n.transpose() * xk;
            let mut gu = fu + st.boxed.multiplier(HARD) + st.rate.multiplier(HARD);
            if k + 1 < h {
                gu -= stages[k + 1].rate.multiplier(HARD);
            }
            rd = rd.max((gu - self.b.transpose() * nu).amax());
            scale = scale.max(fu.amax());
        }
        (rd, scale)
    }

    /// Σ complementarity after a step α along the current direction.
    fn gap(&self, stages: &[Stage<N, C, S>], kinds: &[Kind; 2], alpha: f64) -> f64 {
        let mut g = 0.0;
        for st in stages {
            g += st.boxed.gap(HARD, alpha) + st.rate.gap(HARD, alpha);
            for (b, kind) in kinds.iter().enumerate() {
                g += st.soft[b].gap(*kind, alpha);
            }
        }
        g
    }

    fn max_step(&self, stages: &[Stage<N, C, S>], kinds: &[Kind; 2], alpha: f64) -> f64 {
        let mut a = alpha;
        for st in stages {
            a = st.boxed.max_step(HARD, a);
            a = st.rate.max_step(HARD, a);
            for (b, kind) in kinds.iter().enumerate() {
                a = st.soft[b].max_step(*kind, a);
            }
        }
        a
    }

    /// W, e of every row for the target complementarity, and the LQ subproblem's data.
    fn set_weights(
        &self,
        stages: &mut [Stage<N, C, S>],
        kinds: &[Kind; 2],
        target: f64,
        corr: bool,
    ) {
        for st in stages.iter_mut() {
            st.boxed.weights(HARD, target, corr);
            st.rate.weights(HARD, target, corr);
            for (b, kind) in kinds.iter().enumerate() {
                st.soft[b].weights(*kind, target, corr);
            }
            st.r_diag = st.boxed.quad_lin(HARD).0;
            st.w_rate = st.rate.quad_lin(HARD).0;
            let mut q = SMatrix::<f64, N, N>::zeros();
            for (b, kind) in kinds.iter().enumerate() {
                let (w, _) = st.soft[b].quad_lin(*kind);
                let g = &self.soft[b].g;
                // Gᵀ diag(w) G.
                for j in 0..S {
                    if w[j] != 0.0 {
                        let row = g.row(j);
                        q += row.transpose() * row * w[j];
                    }
                }
            }
            st.q_state = q;
        }
        self.linear_terms_only(stages, kinds);
    }

    /// The LQ subproblem's linear terms from the current W, e (without the cost gradient).
    fn linear_terms_only(&self, stages: &mut [Stage<N, C, S>], kinds: &[Kind; 2]) {
        for st in stages.iter_mut() {
            st.r_lin = st.boxed.quad_lin(HARD).1;
            st.rho_rate = st.rate.quad_lin(HARD).1;
            let mut ql = SVector::<f64, N>::zeros();
            for (b, kind) in kinds.iter().enumerate() {
                ql += self.soft[b].g.transpose() * st.soft[b].quad_lin(*kind).1;
            }
            st.q_lin = ql;
        }
    }

    /// Riccati factor pass (module doc): gains and Cholesky factors of every stage. False when
    /// a stage's input Hessian is not positive definite.
    fn factor(&self, stages: &mut [Stage<N, C, S>]) -> bool {
        let h = stages.len();
        let mut pxx = self.qf + stages[h - 1].q_state;
        let mut pxp = SMatrix::<f64, N, C>::zeros();
        let mut ppp = SMatrix::<f64, C, C>::zeros();
        for k in (0..h).rev() {
            // T = Bᵀ P_xx + P_xpᵀ; M_uu = R̃ + W + T B + Bᵀ P_xp + P_pp; M_ux = Nᵀ + T A.
            let t = self.b.transpose() * pxx + pxp.transpose();
            let w = SMatrix::<f64, C, C>::from_diagonal(&stages[k].w_rate);
            // G: the input Hessian without the rate rows' weight W.
            let mut g = self.r
                + SMatrix::<f64, C, C>::from_diagonal(&stages[k].r_diag)
                + t * self.b
                + self.b.transpose() * pxp
                + ppp;
            g = (g + g.transpose()) * 0.5;
            let muu = g + w;
            let mux = self.n.transpose() + t * self.a;
            let Some(chol) = Cholesky::new(muu) else {
                return false;
            };
            let l = chol.l();
            // Y = L⁻¹ [M_ux, M_up], M_up = −W.
            let Some(yx) = l.solve_lower_triangular(&mux) else {
                return false;
            };
            let Some(yp) = l.solve_lower_triangular(&(-w)) else {
                return false;
            };
            let lt = l.transpose();
            let st = &mut stages[k];
            st.kx = -lt
                .solve_upper_triangular(&yx)
                .unwrap_or_else(SMatrix::zeros);
            st.kp = -lt
                .solve_upper_triangular(&yp)
                .unwrap_or_else(SMatrix::zeros);
            st.l = l;
            if k > 0 {
                let q_prev = self.q + stages[k - 1].q_state;
                let apa = self.a.transpose() * pxx * self.a;
                pxx = q_prev + apa - yx.transpose() * yx;
                pxx = (pxx + pxx.transpose()) * 0.5;
                pxp = -(yx.transpose() * yp);
                // W − W M_uu⁻¹ W = W M_uu⁻¹ G: the difference form cancels catastrophically
                // when a rate row is active (W ≫ G), leaving P_pp indefinite.
                let z = lt
                    .solve_upper_triangular(&l.solve_lower_triangular(&g).unwrap_or(g))
                    .unwrap_or(g);
                ppp = w * z;
                ppp = (ppp + ppp.transpose()) * 0.5;
            }
        }
        true
    }

    /// Vector pass and forward simulation of one Newton direction, then every row's step.
    fn newton(&self, stages: &mut [Stage<N, C, S>], x0: &SVector<f64, N>, kinds: &[Kind; 2]) {
        let h = stages.len();
        // Linear terms of the subproblem: ∇f at the iterate plus the rows' λ + W e.
        let mut vx = self.qf * stages[h - 1].x + stages[h - 1].q_lin;
        let mut vp = SVector::<f64, C>::zeros();
        for k in (0..h).rev() {
            let xk = if k == 0 { *x0 } else { stages[k - 1].x };
            let st = &stages[k];
            let ru = self.r * st.u + self.n.transpose() * xk + st.r_lin;
            let m_u = ru + st.rho_rate + self.b.transpose() * vx + vp;
            let l = st.l;
            let y = l
                .solve_lower_triangular(&m_u)
                .unwrap_or_else(SVector::zeros);
            let kff = -l
                .transpose()
                .solve_upper_triangular(&y)
                .unwrap_or_else(SVector::zeros);
            let (kx, kp, rho) = (st.kx, st.kp, st.rho_rate);
            stages[k].kff = kff;
            stages[k].m_u = m_u;
            if k > 0 {
                let prev = &stages[k - 1];
                let gx = self.q * prev.x + self.n * stages[k].u + prev.q_lin;
                vx = gx + self.a.transpose() * vx + kx.transpose() * m_u;
                vp = -rho + kp.transpose() * m_u;
            }
        }
        let mut dx = SVector::<f64, N>::zeros();
        let mut dp = SVector::<f64, C>::zeros();
        for st in stages.iter_mut() {
            st.du = st.kx * dx + st.kp * dp + st.kff;
            let ddr = st.du - dp;
            dx = self.a * dx + self.b * st.du;
            st.dx = dx;
            dp = st.du;
            let du = st.du;
            st.boxed.recover(HARD, &du);
            st.rate.recover(HARD, &ddr);
            for (b, kind) in kinds.iter().enumerate() {
                let dv = self.soft[b].g * st.dx;
                st.soft[b].recover(*kind, &dv);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    //! Small problems with a known KKT point: the unconstrained problem against the discrete
    //! LQR (Bellman: with the DARE as terminal weight the first move is −K x_0), and scalar
    //! one-step problems whose minimiser is found by hand with each constraint active or not.
    use super::*;
    use crate::linalg::dlqr;

    fn scalar(a: f64, b: f64, r: f64, qf: f64, u_max: f64, du: f64) -> LqProblem<1, 1, 1> {
        LqProblem {
            a: SMatrix::from_element(a),
            b: SMatrix::from_element(b),
            q: SMatrix::from_element(0.0),
            n: SMatrix::from_element(0.0),
            r: SMatrix::from_element(r),
            qf: SMatrix::from_element(qf),
            u_max: SVector::from_element(u_max),
            du_max: SVector::from_element(du),
            soft: [SoftRows {
                g: SMatrix::from_element(1.0),
                lower: false,
                upper: false,
            }; 2],
            penalty: 1e4,
        }
    }

    fn one_step(p: &LqProblem<1, 1, 1>, x0: f64, u_prev: f64, hi: f64) -> (f64, f64, IpmResult) {
        let mut st = [Stage::<1, 1, 1>::default()];
        st[0].hi = [SVector::from_element(hi); 2];
        st[0].lo = [SVector::from_element(-1e3); 2];
        let res = p.solve(
            &mut st,
            &SVector::from_element(x0),
            &SVector::from_element(u_prev),
            &IpmSettings::default(),
        );
        (st[0].u()[0], st[0].slack(0, 0, &p.soft), res)
    }

    #[test]
    fn unconstrained_first_move_is_the_discrete_lqr() {
        let a = SMatrix::<f64, 2, 2>::new(1.0, 0.1, -0.2, 0.95);
        let b = SMatrix::<f64, 2, 1>::new(0.005, 0.1);
        let q = SMatrix::<f64, 2, 2>::new(2.0, 0.3, 0.3, 1.0);
        let r = SMatrix::<f64, 1, 1>::new(0.5);
        let lqr = dlqr(&a, &b, &q, &r).unwrap();
        let p = LqProblem::<2, 1, 1> {
            a,
            b,
            q,
            n: SMatrix::zeros(),
            r,
            qf: lqr.s,
            u_max: SVector::from_element(1e3),
            du_max: SVector::from_element(1e3),
            soft: [SoftRows {
                g: SMatrix::<f64, 1, 2>::new(1.0, 0.0),
                lower: true,
                upper: true,
            }; 2],
            penalty: 1e4,
        };
        let mut st = [Stage::<2, 1, 1>::default(); 15];
        for s in st.iter_mut() {
            s.lo = [SVector::from_element(-1e2); 2];
            s.hi = [SVector::from_element(1e2); 2];
        }
        let x0 = SVector::<f64, 2>::new(0.7, -1.3);
        let res = p.solve(
            &mut st,
            &x0,
            &SVector::from_element(0.0),
            &IpmSettings::default(),
        );
        assert_eq!(res.status, IpmStatus::Solved);
        let truth = -(lqr.k * x0)[0];
        assert!(
            (st[0].u()[0] - truth).abs() < 1e-8,
            "{} vs {truth}",
            st[0].u()[0]
        );
        // The predicted trajectory is the closed loop of the same gain.
        let x1 = a * x0 + b * st[0].u();
        assert!((st[0].x() - x1).amax() < 1e-12);
    }

    /// min ½ q_f (a x_0 + b u)² + ½ r u² over one step: u* = −b q_f a x_0/(r + b² q_f), clamped
    /// to the box and the rate box (a scalar convex problem: projection is exact).
    #[test]
    fn box_and_rate_limits_clamp_the_scalar_minimiser() {
        let p = scalar(1.2, 0.5, 0.1, 2.0, 0.3, 0.2);
        let free = |x0: f64| -0.5 * 2.0 * 1.2 * x0 / (0.1 + 0.25 * 2.0);
        // The last case is degenerate: the free minimiser −0.2 lies on the rate bound, where an
        // interior-point iterate converges as the square root of the complementarity gap.
        let cases = [
            (0.05, 0.0, 1e-8),
            (1.0, 0.0, 1e-8),
            (-1.0, 0.25, 1e-8),
            (0.3, -0.3, 1e-8),
        ];
        for (x0, u_prev, tol) in cases.into_iter().chain([(0.1, 0.0, 5e-6)]) {
            let truth = free(x0).clamp(-0.3, 0.3).clamp(u_prev - 0.2, u_prev + 0.2);
            let (u, _, res) = one_step(&p, x0, u_prev, 1e3);
            assert_eq!(res.status, IpmStatus::Solved);
            assert!((u - truth).abs() < tol, "x0 {x0}: {u} vs {truth}");
        }
    }

    /// A soft upper row x_1 ≤ 1 + σ with penalty ρ: inactive, active at the kink (ρ above the
    /// multiplier: the hard solution), violated (ρ below it), and infeasible as a hard row
    /// (the box cannot reach it: the slack takes the violation, the input sits on its bound).
    #[test]
    fn soft_row_inactive_exact_violated_and_infeasible_as_hard() {
        let mut p = scalar(1.0, 1.0, 1.0, 1.0, 10.0, 100.0);
        p.soft[0].upper = true;
        // Free minimiser u = −x0/2, x1 = x0/2.
        let (u, s, _) = one_step(&p, 1.0, 0.0, 1.0);
        assert!((u + 0.5).abs() < 1e-8 && s.abs() < 1e-8, "inactive {u} {s}");
        // x0 = 4: free x1 = 2 > 1; hard solution u = 1 − 4 = −3, multiplier (x1 + λ) + u = 0
        // gives λ = 2 < ρ: exact.
        let (u, s, _) = one_step(&p, 4.0, 0.0, 1.0);
        assert!((u + 3.0).abs() < 1e-8 && s.abs() < 1e-7, "exact {u} {s}");
        // ρ = 0.5 < 2: x1 = 4 + u, stationarity (x1 + ρ) + u = 0 → u = −2.25, σ = 0.75.
        p.penalty = 0.5;
        let (u, s, _) = one_step(&p, 4.0, 0.0, 1.0);
        assert!(
            (u + 2.25).abs() < 1e-8 && (s - 0.75).abs() < 1e-8,
            "violated {u} {s}"
        );
        // Box |u| ≤ 1 with x0 = 4: the row needs u = −3; u = −1, σ = 2.
        p.penalty = 1e4;
        p.u_max = SVector::from_element(1.0);
        let (u, s, res) = one_step(&p, 4.0, 0.0, 1.0);
        assert_eq!(res.status, IpmStatus::Solved);
        assert!(
            (u + 1.0).abs() < 1e-8 && (s - 2.0).abs() < 1e-8,
            "infeasible {u} {s}"
        );
    }
}
