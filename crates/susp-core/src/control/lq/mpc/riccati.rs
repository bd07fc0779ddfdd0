//! The MPC QP of any [`LqModel`] (the sparse problem of [`super::qp`]) posed to the
//! structure-exploiting interior-point solver [`crate::linalg::lq_ipm`] (`solver = "riccati"`):
//! the same cost, dynamics, hard force and rate boxes and exact-penalty soft rows in the same
//! scaled states, so the same minimiser.
//!
//! With ũ = f/F_max and the cost ½ zᵀPz of the Clarabel form (P = 2 × the quadratic form), the
//! solver's data are A = Â, B = B̂ F_max, Q = 2Q̂, N = 2N̂ F_max, R = 2R F_max², Q_f = 2Ŝ,
//! ū = 1, δ = Ḟ_max T / F_max, c_k = Ê w_k, and the two soft blocks, each row normalised by its
//! limit so that a unit slack is the same normalised violation as Clarabel's σ and τ:
//! travel −1 − σ ≤ (travel·x̃ + o_t)/L ≤ 1 + σ, and lift-off (g tyre·x̃ + o_f)/F_s ≤ 1 + τ.

use clarabel::solver::SolverStatus;
use nalgebra::{SMatrix, SVector};

use super::Outcome;
use super::qp::QpLimits;
use super::scaling::Scaled;
use crate::control::lq::model::LqModel;
use crate::linalg::lq_ipm::{IpmSettings, IpmStatus, LqProblem, SoftRows, Stage};

/// The status Clarabel would report for the same outcome (the MPC's fallback and `qp_status`).
/// A [`IpmStatus::ReducedAccuracy`] iterate counts as solved: it met complementarity 1e-9 and
/// feasibility 1e-6, the accuracy class of Clarabel's own `Solved` (gap 1e-8), and the MPC's
/// first move is then within the comparison's 1e-6 F_max (`tests/mpc_solvers.rs`).
pub fn status(s: IpmStatus) -> SolverStatus {
    match s {
        IpmStatus::Solved | IpmStatus::ReducedAccuracy => SolverStatus::Solved,
        IpmStatus::MaxIterations => SolverStatus::MaxIterations,
        IpmStatus::NumericalError => SolverStatus::NumericalError,
    }
}

/// Settings with tolerance ε = `tol` and ε_gap = `tol`/1000 (the defaults' ratio).
pub fn tolerance(tol: f64) -> IpmSettings {
    IpmSettings {
        tol,
        tol_gap: tol * 1e-3,
        max_iterations: 200,
    }
}

/// The MPC problem of a model on the Riccati interior-point solver, its workspace allocated
/// once.
pub struct RiccatiQp<const N: usize, const C: usize> {
    lq: LqModel<N, C>,
    sc: Scaled<N, C>,
    /// The travel limit L the travel rows are normalised by, m (1 without a limit).
    travel: f64,
    problem: LqProblem<N, C, C>,
    stages: Vec<Stage<N, C, C>>,
    settings: IpmSettings,
    force_max: f64,
}

impl<const N: usize, const C: usize> RiccatiQp<N, C> {
    /// The problem of `lq` (its period is the sample time) with limits `lim` (`formulation`
    /// is not used: the solver works on the stage-wise form).
    pub fn new(lq: &LqModel<N, C>, lim: &QpLimits) -> Self {
        let fs = lim.force_max;
        let sc = Scaled::new(lq, fs, lim.horizon);
        let travel = lim.travel.unwrap_or(1.0);
        let tyre = SMatrix::<f64, C, N>::from_fn(|i, j| {
            lq.tyre_row(&sc.wheel, &sc.wheel_velocity, i)[j] / lq.static_load[i]
        });
        let problem = LqProblem {
            a: sc.ad,
            b: sc.bd * fs,
            q: sc.q * 2.0,
            n: sc.n * (2.0 * fs),
            r: lq.r * (2.0 * fs * fs),
            qf: sc.s * 2.0,
            u_max: SVector::repeat(1.0),
            du_max: SVector::repeat((lim.force_step / fs).min(1e9)),
            soft: [
                SoftRows {
                    g: sc.travel / travel,
                    lower: lim.travel.is_some(),
                    upper: lim.travel.is_some(),
                },
                SoftRows {
                    g: tyre,
                    lower: false,
                    upper: true,
                },
            ],
            penalty: lim.penalty,
        };
        let mut stages = vec![Stage::default(); lim.horizon];
        for st in stages.iter_mut() {
            st.lo = [SVector::repeat(-1.0); 2];
            st.hi = [SVector::repeat(1.0); 2];
        }
        Self {
            lq: *lq,
            sc,
            travel,
            problem,
            stages,
            settings: IpmSettings::default(),
            force_max: fs,
        }
    }

    /// The model behind the QP.
    pub fn model(&self) -> &LqModel<N, C> {
        &self.lq
    }

    /// Sets the solver's tolerance ε to `tol` (default 1e-9) and ε_gap to `tol`/1000.
    pub fn set_tolerance(&mut self, tol: f64) {
        self.settings = tolerance(tol);
    }

    /// Solves for measured state `xt`, held forces `held` (N) and road heights `r`, as
    /// [`super::MpcQp`]'s solve. Allocation-free.
    pub(super) fn solve(
        &mut self,
        xt: &SVector<f64, N>,
        held: &SVector<f64, C>,
        r: &[SVector<f64, C>],
    ) -> Outcome<C> {
        let (lq, lim) = (&self.lq, self.travel);
        for (k, st) in self.stages.iter_mut().enumerate() {
            st.c = self.sc.ed * lq.velocity(r, k);
            let (travel, tyre) = lq.offsets(r, k + 1);
            for i in 0..C {
                st.hi[0][i] = 1.0 - travel[i] / lim;
                st.lo[0][i] = -1.0 - travel[i] / lim;
                st.hi[1][i] = 1.0 - tyre[i] / lq.static_load[i];
            }
        }
        let x0 = self.sc.state(xt);
        let res = self.problem.solve(
            &mut self.stages,
            &x0,
            &(held / self.force_max),
            &self.settings,
        );
        let first = &self.stages[0];
        let soft = &self.problem.soft;
        Outcome {
            status: status(res.status),
            iterations: res.iterations,
            u0: *first.u(),
            travel: SVector::from_fn(|i, _| first.slack(0, i, soft)),
            tyre: SVector::from_fn(|i, _| first.slack(1, i, soft)),
        }
    }
}
