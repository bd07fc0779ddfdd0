//! The quarter-car MPC QP of [`super::qp`] (sparse form) posed to the structure-exploiting
//! interior-point solver [`crate::linalg::lq_ipm`] (`solver = "riccati"`): the same cost,
//! dynamics, hard force and rate boxes and exact-penalty soft rows, so the same minimiser.
//!
//! With ũ = F/F_max and the cost ½ zᵀPz of the Clarabel form (P = 2 × the quadratic form), the
//! solver's data are A = A_d, B = B_d F_max, Q = 2Q, N = 2N F_max, R = 2R F_max², Q_f = 2S,
//! ū = 1, δ = Ḟ_max T / F_max, c_k = E_d w_k, and the two soft blocks, normalised so that a unit
//! slack is the same normalised violation as Clarabel's σ and τ:
//! travel −1 − σ ≤ ξ_1/L ≤ 1 + σ, and lift-off (k_t ξ_3 + b_t ξ_4)/F_s ≤ 1 + b_t w_k/F_s + τ.

use clarabel::solver::SolverStatus;
use nalgebra::{SMatrix, SVector};

use super::qp::{QpLimits, QpResult};
use crate::control::lq::car::LqCar;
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

/// The quarter-car MPC problem on the Riccati interior-point solver, its workspace allocated
/// once.
pub struct RiccatiQp {
    car: LqCar,
    lim: QpLimits,
    problem: LqProblem<4, 1, 1>,
    stages: Vec<Stage<4, 1, 1>>,
    settings: IpmSettings,
}

impl RiccatiQp {
    /// The problem of `car` (its period is the sample time) with limits `lim` (`formulation`
    /// is not used: the solver works on the stage-wise form).
    pub fn new(car: &LqCar, lim: &QpLimits) -> Self {
        let fs = lim.force_max;
        let fst = car.static_load();
        let travel = lim.travel.unwrap_or(1.0);
        let problem = LqProblem {
            a: car.ad,
            b: car.bd * fs,
            q: car.q * 2.0,
            n: car.n * (2.0 * fs),
            r: SMatrix::from_element(2.0 * car.r * fs * fs),
            qf: car.s * 2.0,
            u_max: SVector::from_element(1.0),
            du_max: SVector::from_element(lim.force_step / fs),
            soft: [
                SoftRows {
                    g: SMatrix::<f64, 1, 4>::new(1.0 / travel, 0.0, 0.0, 0.0),
                    lower: lim.travel.is_some(),
                    upper: lim.travel.is_some(),
                },
                SoftRows {
                    g: SMatrix::<f64, 1, 4>::new(0.0, 0.0, car.p.kt / fst, car.p.bt / fst),
                    lower: false,
                    upper: true,
                },
            ],
            penalty: lim.penalty,
        };
        let mut stages = vec![Stage::default(); lim.horizon];
        for st in stages.iter_mut() {
            st.lo = [SVector::from_element(-1.0); 2];
            st.hi = [SVector::from_element(1.0); 2];
        }
        Self {
            car: *car,
            lim: *lim,
            problem,
            stages,
            settings: IpmSettings::default(),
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

    /// Sets the solver's tolerance ε to `tol` (default 1e-9) and ε_gap to `tol`/1000.
    pub fn set_tolerance(&mut self, tol: f64) {
        self.settings = tolerance(tol);
    }

    /// Solves for measured state `xi`, held command `f_prev` (N) and road velocities `w`
    /// (w_0 … w_H, m/s), as [`super::MpcQp::solve`]. Allocation-free.
    pub fn solve(&mut self, xi: &SVector<f64, 4>, f_prev: f64, w: &[f64]) -> QpResult {
        let fs = self.lim.force_max;
        let (ed, bt, fst) = (self.car.ed, self.car.p.bt, self.car.static_load());
        for (k, st) in self.stages.iter_mut().enumerate() {
            st.c = ed * w[k];
            st.hi[1][0] = 1.0 + bt * w[k + 1] / fst;
        }
        let res = self.problem.solve(
            &mut self.stages,
            xi,
            &SVector::from_element(f_prev / fs),
            &self.settings,
        );
        let first = &self.stages[0];
        let soft = &self.problem.soft;
        QpResult {
            status: status(res.status),
            iterations: res.iterations,
            force: fs * first.u()[0],
            travel_slack: self.lim.travel.map_or(0.0, |l| l * first.slack(0, 0, soft)),
            tyre_slack: fst * first.slack(1, 0, soft),
        }
    }
}
