//! Constrained model-predictive control with road preview (std) of any [`LqModel`]: the
//! quarter car (one force) and the multi-corner models (one force a corner). The QP is solved by
//! Clarabel (the reference, [`qp`], sparse or condensed) or by the Riccati interior-point method
//! of [`crate::linalg::lq_ipm`] ([`riccati`]), chosen by [`QpSolver`]: same problem, same
//! minimiser to the solvers' tolerances (`tests/mpc_solvers.rs`).
//!
//! At every sample the controller measures the model state x̃_0, reads `preview` samples of the
//! road ahead, solves the QP over `horizon` samples and applies the first forces. The
//! prediction model is the model's exact ZOH discretisation at the controller's own rate, the
//! terminal cost the DARE solution of the same discrete problem, so with no active constraint
//! and no preview the command is the discrete LQR command −K x̃_0.
//!
//! # Road preview
//!
//! A look-ahead sensor ([`Preview`]) reads each wheel's road at t + jT for j = 0 … `preview`
//! (the samples ahead with optional seeded noise). The predicted heights r_k are those samples,
//! then frozen at the last one: beyond the preview (or with `preview = 0`, from the measured
//! height) the road is an unknown disturbance standing at its last known height, w = 0.
//!
//! # Failures
//!
//! Any status other than `Solved` falls back to the LQR command of the same discrete problem,
//! clamped to the force and force-rate limits; each such sample is counted (`qp_failures`) and
//! warned in `/log`.

pub mod qp;
pub mod riccati;
mod scaling;

use std::time::Instant;

use clarabel::solver::SolverStatus;
use nalgebra::SVector;

use crate::SimError;
use crate::control::lq::car::LqWeights;
use crate::control::lq::model::LqModel;
use crate::control::lq::outer::{LqLaw, TRACKING_SIGNALS, concat};
use crate::control::lq::preview::Preview;
use crate::control::two_loop::DEMAND_SIGNALS;
use crate::control::{Context, Controller};
use crate::linalg::RiccatiError;
use crate::metrics::{MetricSet, MetricValue};
use crate::plant::corner::MultiCorner;
use crate::plant::{Actuated, CornerModel, QuarterCar, QuarterCarParams, RoadSample, Wheels};
use crate::signal::{InputVector, SignalInfo};
pub use qp::{Formulation, MpcQp, QpLimits};
pub use riccati::RiccatiQp;

/// Which solver solves the MPC's QP (`solver` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpSolver {
    /// Clarabel 0.11, the general conic interior-point solver: the reference.
    Clarabel,
    /// The primal-dual interior-point method with a Riccati recursion as its Newton step
    /// ([`crate::linalg::lq_ipm`]): no_std, allocation-free, linear in the horizon.
    Riccati,
}

/// `[controller] kind = "mpc"` settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcConfig {
    /// Stage-cost weights.
    pub weights: LqWeights,
    /// Prediction horizon H, samples.
    pub horizon: usize,
    /// Road samples known ahead, samples (0: no preview).
    pub preview: usize,
    /// Actuator force limit F_max, N.
    pub force_max: f64,
    /// Actuator force-rate limit Ḟ_max, N/s.
    pub force_rate_max: f64,
    /// Exact-penalty weight ρ of the normalised slacks.
    pub slack_penalty: f64,
    /// Standard deviation of the previewed heights' noise, m.
    pub preview_noise: f64,
    /// Seed of that noise.
    pub preview_seed: u64,
    /// How the QP is posed to Clarabel.
    pub formulation: Formulation,
    /// The QP solver.
    pub solver: QpSolver,
}

/// Most failure warnings written to `/log` (all are counted).
const MAX_WARNINGS: u64 = 20;

/// What every MPC records about its QPs: the solve times (presized, so the run loop does not
/// allocate), the failures with their first warnings, and the metrics made of them.
#[derive(Debug, Clone, Default)]
pub struct QpRecord {
    solve_time: f64,
    times: Vec<f64>,
    failures: u64,
    warning: Option<String>,
}

impl QpRecord {
    /// Room for `expected` solve times.
    pub fn with_capacity(expected: usize) -> Self {
        Self {
            times: Vec::with_capacity(expected + 1),
            ..Self::default()
        }
    }

    /// Records a solve that started at `start`.
    pub fn timed(&mut self, start: Instant) {
        self.solve_time = start.elapsed().as_secs_f64();
        if self.times.len() < self.times.capacity() {
            self.times.push(self.solve_time);
        }
    }

    /// Counts a QP not solved at `t` (s), warning about the first `MAX_WARNINGS`; `fallback`
    /// says what was used instead.
    pub fn failed(&mut self, t: f64, status: SolverStatus, iterations: u32, fallback: &str) {
        self.failures += 1;
        if self.failures <= MAX_WARNINGS {
            let more = if self.failures == MAX_WARNINGS {
                " (further failures are counted, not warned)"
            } else {
                ""
            };
            self.warning = Some(format!(
                "mpc: QP status {status:?} after {iterations} iterations at t = {t} s; {fallback} used{more}"
            ));
        }
    }

    /// Wall time of the last solve, s.
    pub fn solve_time(&self) -> f64 {
        self.solve_time
    }

    /// Samples whose QP was not solved.
    pub fn failures(&self) -> u64 {
        self.failures
    }

    /// Hands the pending warning to `emit`.
    pub fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
        if let Some(w) = self.warning.take() {
            emit(&w);
        }
    }

    /// `qp_solve_time_median`, `_p99`, `_max` (s) and `qp_failures`.
    pub fn metrics(&self, out: &mut MetricSet) {
        let (median, p99, max) = solve_time_stats(&self.times);
        out.insert("qp_solve_time_median", MetricValue::Real(median));
        out.insert("qp_solve_time_p99", MetricValue::Real(p99));
        out.insert("qp_solve_time_max", MetricValue::Real(max));
        out.insert("qp_failures", MetricValue::Count(self.failures));
    }
}

/// One solve's outcome, as the MPC reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpResult {
    /// The solver's status (Clarabel's, or the Riccati solver's mapped to it).
    pub status: SolverStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Largest travel slack over the corners at the first predicted sample L σ_1, m (0 unless
    /// solved).
    pub travel_slack: f64,
    /// Largest tyre-force slack over the corners at the first predicted sample F_s τ_1, N (0
    /// unless solved).
    pub tyre_slack: f64,
}

/// What a solver hands back: status, iterations, the first scaled forces ũ_0 and the
/// normalised travel and tyre slacks at the first predicted sample.
pub(super) struct Outcome<const C: usize> {
    status: SolverStatus,
    iterations: u32,
    u0: SVector<f64, C>,
    travel: SVector<f64, C>,
    tyre: SVector<f64, C>,
}

/// The QP on its solver (both boxed: kilobytes each, built once).
enum Backend<const N: usize, const C: usize> {
    Clarabel(Box<MpcQp<N, C>>),
    Riccati(Box<RiccatiQp<N, C>>),
}

/// The MPC law of a sampled LQ model (module doc).
pub struct Mpc<const N: usize, const C: usize> {
    qp: Backend<N, C>,
    lq: LqModel<N, C>,
    force_max: f64,
    /// Force change per sample Ḟ_max T, N.
    force_step: f64,
    travel: Option<f64>,
    /// Road samples previewed ahead (at most what the constraints use).
    preview: usize,
    sensor: Option<Preview<C>>,
    /// Predicted road heights r_0 … r_{H+1}, m.
    r: Vec<SVector<f64, C>>,
    force: SVector<f64, C>,
    /// The last QP's first forces before the projection onto the hard box, N.
    first: SVector<f64, C>,
    last: Option<QpResult>,
    record: QpRecord,
}

impl<const N: usize, const C: usize> Mpc<N, C> {
    /// The MPC of an already designed model `lq` (sampled at its period; the scenario parser
    /// solves the DARE while validating the weights and keeps it), with travel limit `travel`
    /// (m), an optional preview sensor, and room for `expected_updates` solve times (so that
    /// the run loop does not allocate).
    pub fn designed(
        lq: &LqModel<N, C>,
        cfg: &MpcConfig,
        travel: Option<f64>,
        sensor: Option<Preview<C>>,
        expected_updates: usize,
    ) -> Self {
        let lim = QpLimits {
            horizon: cfg.horizon,
            force_max: cfg.force_max,
            force_step: cfg.force_rate_max * lq.period,
            travel,
            penalty: cfg.slack_penalty,
            formulation: cfg.formulation,
        };
        let qp = match cfg.solver {
            QpSolver::Clarabel => Backend::Clarabel(Box::new(MpcQp::new(lq, &lim))),
            QpSolver::Riccati => Backend::Riccati(Box::new(RiccatiQp::new(lq, &lim))),
        };
        Self {
            qp,
            lq: *lq,
            force_max: cfg.force_max,
            force_step: lim.force_step,
            travel,
            preview: cfg.preview.min(lq.heights_needed(cfg.horizon)),
            sensor,
            r: vec![SVector::zeros(); cfg.horizon + 2],
            force: SVector::zeros(),
            first: SVector::zeros(),
            last: None,
            record: QpRecord::with_capacity(expected_updates),
        }
    }

    /// The MPC of the corner model `plant` (the controller's model, [`LqModel::linearised`])
    /// at `rate` Hz; the other arguments as in [`Mpc::designed`].
    ///
    /// # Errors
    ///
    /// The DARE's error when the weights make the problem ill posed.
    pub fn linearised<P>(
        plant: &P,
        cfg: &MpcConfig,
        rate: f64,
        travel: Option<f64>,
        sensor: Option<Preview<C>>,
        expected_updates: usize,
    ) -> Result<Self, RiccatiError>
    where
        P: CornerModel<N, C>,
        P::Road: Wheels,
    {
        let lq = LqModel::linearised(plant, &cfg.weights, 1.0 / rate)?;
        Ok(Self::designed(&lq, cfg, travel, sensor, expected_updates))
    }

    /// The model the QP and the fallback share.
    pub fn model(&self) -> &LqModel<N, C> {
        &self.lq
    }

    /// Samples whose QP was not solved (LQR fallback).
    pub fn failures(&self) -> u64 {
        self.record.failures()
    }

    /// The last QP's outcome.
    pub fn last(&self) -> Option<&QpResult> {
        self.last.as_ref()
    }

    /// The last QP's status and first forces (N) as the solver returned them, before the
    /// projection onto the hard box.
    pub fn qp_forces(&self) -> (SolverStatus, [f64; C]) {
        let status = self.last.map_or(SolverStatus::Unsolved, |r| r.status);
        (status, self.first.into())
    }

    /// Sets the QP solver's tolerance (Clarabel's gap and feasibility tolerances, default 1e-8;
    /// the Riccati solver's ε, default 1e-9): the solver comparison solves to 1e-12.
    pub fn set_tolerance(&mut self, tol: f64) {
        match &mut self.qp {
            Backend::Clarabel(qp) => qp.set_tolerance(tol),
            Backend::Riccati(qp) => qp.set_tolerance(tol),
        }
    }

    /// Takes over from a law that held `forces` (N): the next QP's rate limits start from them
    /// (bumpless transfer; `tests/mpc_solvers.rs` keeps two MPCs on the same held forces).
    pub fn hold(&mut self, forces: [f64; C]) {
        self.force = SVector::from(forces);
    }

    /// The forces allowed for corner `i` this sample: within the force limit and within one
    /// sample's rate limit of the held command (never empty: the held command is inside the
    /// force box).
    fn hard_box(&self, i: usize) -> (f64, f64) {
        let held = self.force[i];
        (
            (-self.force_max).max(held - self.force_step),
            self.force_max.min(held + self.force_step),
        )
    }

    /// One step from plant state `x` on the wheels' road `road` at time `t` (s)
    /// ([`LqModel::deviation`]): the forces to hold, N.
    pub fn step(&mut self, t: f64, x: &SVector<f64, N>, road: &[RoadSample]) -> [f64; C] {
        let xt = self.lq.deviation(x, road);
        self.command(t, &xt, &LqModel::<N, C>::heights(road)).into()
    }

    /// One step from model state `xt` at time `t` (s) with the measured road heights `r0` (m;
    /// the preview sensor, when there is one, measures them itself): the forces to hold, N.
    pub fn command(
        &mut self,
        t: f64,
        xt: &SVector<f64, N>,
        r0: &SVector<f64, C>,
    ) -> SVector<f64, C> {
        // Predicted road heights: measured now, previewed ahead, then frozen.
        self.r[0] = *r0;
        let n = self.preview;
        match self.sensor.as_mut() {
            Some(s) if n > 0 => s.heights(t, self.lq.period, n, &mut self.r),
            _ => {}
        }
        for k in n + 1..self.r.len() {
            self.r[k] = self.r[k - 1];
        }
        let start = Instant::now();
        let held = self.force;
        let sol = match &mut self.qp {
            Backend::Clarabel(qp) => qp.solve(xt, &held, &self.r),
            Backend::Riccati(qp) => qp.solve(xt, &held, &self.r),
        };
        self.record.timed(start);
        let solved = sol.status == SolverStatus::Solved;
        self.first = sol.u0 * self.force_max;
        let lqr = self.lq.lqr_forces(xt);
        let mut next = SVector::<f64, C>::zeros();
        let (mut travel_slack, mut tyre_slack) = (0.0f64, 0.0f64);
        for i in 0..C {
            let f = if solved {
                self.force_max * sol.u0[i]
            } else {
                lqr[i]
            };
            // Interior-point iterates meet the inequalities to the solver's tolerance (~1e-8
            // relative); projecting onto the hard box makes the force and rate limits exact.
            let (lo, hi) = self.hard_box(i);
            next[i] = f.clamp(lo, hi);
            if solved {
                if let Some(lim) = self.travel {
                    travel_slack = travel_slack.max(lim * sol.travel[i].max(0.0));
                }
                tyre_slack = tyre_slack.max(self.lq.static_load[i] * sol.tyre[i].max(0.0));
            }
        }
        if !solved {
            let fallback = if C == 1 {
                "clamped LQR command"
            } else {
                "clamped LQR forces"
            };
            self.record.failed(t, sol.status, sol.iterations, fallback);
        }
        self.last = Some(QpResult {
            status: sol.status,
            iterations: sol.iterations,
            travel_slack,
            tyre_slack,
        });
        self.force = next;
        next
    }

    /// Values of the MPC's own fields (after `f_des` on the quarter car).
    fn qp_signal_values(&self, out: &mut [f64]) {
        let r = self.last.unwrap_or(QpResult {
            status: SolverStatus::Unsolved,
            iterations: 0,
            travel_slack: 0.0,
            tyre_slack: 0.0,
        });
        out[0] = r.status as u32 as f64;
        out[1] = f64::from(r.iterations);
        out[2] = self.record.solve_time();
        out[3] = r.travel_slack;
        out[4] = r.tyre_slack;
    }
}

impl Mpc<4, 1> {
    /// MPC of the nominal quarter car `p` sampled at `rate` Hz ([`Mpc::linearised`] of
    /// [`QuarterCar`]); the other arguments as in [`Mpc::designed`].
    ///
    /// # Errors
    ///
    /// The DARE's error when the weights make the problem ill posed.
    pub fn new(
        p: &QuarterCarParams,
        cfg: &MpcConfig,
        rate: f64,
        travel: Option<f64>,
        preview: Option<Preview<1>>,
        expected_updates: usize,
    ) -> Result<Self, RiccatiError> {
        let car = QuarterCar { p: *p };
        Self::linearised(&car, cfg, rate, travel, preview, expected_updates)
    }
}

/// The MPC's own log fields (the quarter car's follow its `f_des`).
const QP_SIGNALS: [SignalInfo; 5] = [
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

/// The quarter car's fields: its force, then [`QP_SIGNALS`].
const SIGNALS: [SignalInfo; 6] = concat::<6>(
    &[SignalInfo::new(
        "f_des",
        "N",
        "MPC force (first move of the QP, or the fallback)",
    )],
    &QP_SIGNALS,
);

impl LqLaw for Mpc<4, 1> {
    const SIGNALS: &'static [SignalInfo] = &SIGNALS;
    const TWO_LOOP_SIGNALS: &'static [SignalInfo] = &concat::<9>(&DEMAND_SIGNALS, &SIGNALS);
    const TRACKING_SIGNALS: &'static [SignalInfo] = &concat::<10>(&TRACKING_SIGNALS, &SIGNALS);

    fn force(&mut self, t: f64, xi: &SVector<f64, 4>) -> f64 {
        self.command(t, &QuarterCar::rest_deviation(xi), &SVector::zeros())[0]
    }
    fn signal_values(&self, out: &mut [f64]) {
        out[0] = self.force[0];
        self.qp_signal_values(&mut out[1..]);
    }
    fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
        self.record.drain_warnings(emit);
    }
    fn extra_metrics(&self, out: &mut MetricSet) {
        self.record.metrics(out);
    }
}

/// The MPC of the linear quarter car's plants (`$n` states): the car itself, and the car behind
/// its corner actuator (`Actuated`: 4 states when it only saturates, 5 with the lag state,
/// which its [`LqModel::linearised`] then includes).
macro_rules! quarter_mpc {
    ([$($generics:tt)*] $n:tt, $plant:ty) => {
        impl<$($generics)*> Controller<$n, $plant> for Mpc<$n, 1> {
            fn update(&mut self, cx: &Context<'_, $n, $plant>) -> Result<f64, SimError> {
                Ok(self.step(cx.t, cx.x, core::slice::from_ref(cx.road))[0])
            }
            fn signals(&self) -> &'static [SignalInfo] {
                &SIGNALS
            }
            fn signal_values(&self, out: &mut [f64]) {
                out[0] = self.force[0];
                self.qp_signal_values(&mut out[1..]);
            }
            fn desired_force(&self) -> Option<f64> {
                Some(self.force[0])
            }
            fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
                self.record.drain_warnings(emit);
            }
            fn extra_metrics(&self, out: &mut MetricSet) {
                self.record.metrics(out);
            }
        }
    };
}

quarter_mpc!([] 4, QuarterCar);
quarter_mpc!([const M: usize] M, Actuated<QuarterCar, 4, 1>);

impl<P, const N: usize, const C: usize> Controller<N, P> for Mpc<N, C>
where
    P: MultiCorner<N, C>,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<[f64; C], SimError> {
        Ok(self.step(cx.t, cx.x, cx.road))
    }
    fn signals(&self) -> &'static [SignalInfo] {
        &QP_SIGNALS
    }
    fn signal_values(&self, out: &mut [f64]) {
        self.qp_signal_values(out);
    }
    fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
        self.record.drain_warnings(emit);
    }
    fn extra_metrics(&self, out: &mut MetricSet) {
        self.record.metrics(out);
    }
}

/// Median, 99th percentile (nearest rank) and maximum of `times`, s (zeros when empty).
pub fn solve_time_stats(times: &[f64]) -> (f64, f64, f64) {
    if times.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let mut s = times.to_vec();
    s.sort_by(f64::total_cmp);
    let rank = |p: f64| s[((p * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1];
    (rank(0.5), rank(0.99), s[s.len() - 1])
}
