//! Constrained model-predictive control with road preview (std). The QP is solved by Clarabel
//! (the reference, [`qp`]) or by the Riccati interior-point method of
//! [`crate::linalg::lq_ipm`] ([`riccati`]), chosen by [`QpSolver`]: same problem, same minimiser
//! to the solvers' tolerances (`tests/mpc_solvers.rs`).
//!
//! At every sample the controller measures the relative state ξ_0 of the linear quarter car
//! (see [`LqCar`]), reads `preview` samples of the road ahead, solves the QP of [`qp`] over
//! `horizon` samples and applies the first force. The prediction model is the exact ZOH
//! discretisation of the controller's nominal car at its own rate, the terminal cost the DARE
//! solution of the same discrete problem, so with no active constraint and no preview the command
//! is the discrete LQR command −K ξ_0.
//!
//! # Road preview
//!
//! A look-ahead sensor is modelled by a [`Preview`]: its own instance of the scenario's road
//! (the same seeded profile as the simulated one) sampled at t + jT for j = 0 … `preview`, with
//! optional seeded Gaussian height noise (ChaCha8) on the samples ahead (j ≥ 1). The road
//! velocities w_j = (z_r(t + (j+1)T) − z_r(t + jT))/T enter the prediction for j < `preview`;
//! beyond the preview (or with `preview = 0`) w = 0: the road is an unknown disturbance frozen at
//! its current height.
//!
//! # Failures
//!
//! Any status other than `Solved` falls back to the LQR command of the same discrete problem,
//! clamped to the force and force-rate limits; each such sample is counted (`qp_failures`) and
//! warned in `/log`.

pub mod corners;
pub mod qp;
pub mod riccati;

use std::time::Instant;

use clarabel::solver::SolverStatus;
use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::SimError;
use crate::control::lq::car::{LqCar, LqWeights};
use crate::control::lq::outer::{LqLaw, TRACKING_SIGNALS, concat};
use crate::control::two_loop::DEMAND_SIGNALS;
use crate::control::{Context, Controller};
use crate::linalg::RiccatiError;
use crate::metrics::{MetricSet, MetricValue};
use crate::plant::{QuarterCar, QuarterCarParams};
use crate::road::Road;
use crate::signal::SignalInfo;
pub use corners::{CornerLq, CornerMpc, CornerPreview};
pub use qp::{Formulation, MpcQp, QpLimits, QpResult};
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

/// A look-ahead road sensor: the road profile sampled ahead of the wheel, with optional noise.
pub struct Preview {
    road: Box<dyn Road + Send>,
    noise: Option<(Normal<f64>, ChaCha8Rng)>,
}

impl Preview {
    /// A sensor reading `road` exactly (`noise` = 0) or with Gaussian height noise of standard
    /// deviation `noise` m drawn from a ChaCha8 stream seeded with `seed`.
    pub fn new(road: Box<dyn Road + Send>, noise: f64, seed: u64) -> Self {
        let noise = (noise > 0.0).then(|| {
            (
                Normal::new(0.0, noise).expect("noise is finite and positive"),
                ChaCha8Rng::seed_from_u64(seed),
            )
        });
        Self { road, noise }
    }

    /// Fills `w[j]` with the previewed mean road velocity over [t + jT, t + (j+1)T] for the first
    /// `n` entries and zero after; the height at t itself (j = 0) is measured exactly.
    fn velocities(&mut self, t: f64, period: f64, n: usize, w: &mut [f64]) {
        let mut z_prev = self.road.sample(t).height;
        for (j, wj) in w.iter_mut().enumerate() {
            if j >= n {
                *wj = 0.0;
                continue;
            }
            let mut z = self.road.sample(t + (j + 1) as f64 * period).height;
            if let Some((dist, rng)) = self.noise.as_mut() {
                z += dist.sample(rng);
            }
            *wj = (z - z_prev) / period;
            z_prev = z;
        }
    }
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

/// The quarter-car QP on its solver (both boxed: kilobytes each, built once).
enum Backend {
    Clarabel(Box<MpcQp>),
    Riccati(Box<RiccatiQp>),
}

impl Backend {
    fn car(&self) -> &LqCar {
        match self {
            Self::Clarabel(qp) => qp.car(),
            Self::Riccati(qp) => qp.car(),
        }
    }
    fn limits(&self) -> &QpLimits {
        match self {
            Self::Clarabel(qp) => qp.limits(),
            Self::Riccati(qp) => qp.limits(),
        }
    }
    fn set_tolerance(&mut self, tol: f64) {
        match self {
            Self::Clarabel(qp) => qp.set_tolerance(tol),
            Self::Riccati(qp) => qp.set_tolerance(tol),
        }
    }
    fn solve(&mut self, xi: &SVector<f64, 4>, f_prev: f64, w: &[f64]) -> QpResult {
        match self {
            Self::Clarabel(qp) => qp.solve(xi, f_prev, w),
            Self::Riccati(qp) => qp.solve(xi, f_prev, w),
        }
    }
}

/// The MPC controller on the linear quarter car.
pub struct Mpc {
    qp: Backend,
    cfg: MpcConfig,
    preview: Option<Preview>,
    w: Vec<f64>,
    force: f64,
    last: Option<QpResult>,
    fallback: bool,
    record: QpRecord,
}

impl Mpc {
    /// MPC of the nominal car `p` sampled at `rate` Hz, with travel limit `travel` (m) and an
    /// optional preview sensor; `expected_updates` presizes the solve-time record so that the run
    /// loop does not allocate.
    ///
    /// # Errors
    ///
    /// The DARE's error when the weights make the problem ill posed.
    pub fn new(
        p: &QuarterCarParams,
        cfg: &MpcConfig,
        rate: f64,
        travel: Option<f64>,
        preview: Option<Preview>,
        expected_updates: usize,
    ) -> Result<Self, RiccatiError> {
        let car = LqCar::new(p, &cfg.weights, 1.0 / rate)?;
        Ok(Self::designed(&car, cfg, travel, preview, expected_updates))
    }

    /// MPC of an already designed problem `car` (sampled at its period; the scenario parser
    /// solves the DARE while validating the weights and keeps it); the other arguments as in
    /// [`Mpc::new`].
    pub fn designed(
        car: &LqCar,
        cfg: &MpcConfig,
        travel: Option<f64>,
        preview: Option<Preview>,
        expected_updates: usize,
    ) -> Self {
        let period = car.period;
        let lim = QpLimits {
            horizon: cfg.horizon,
            force_max: cfg.force_max,
            force_step: cfg.force_rate_max * period,
            travel,
            penalty: cfg.slack_penalty,
            formulation: cfg.formulation,
        };
        let qp = match cfg.solver {
            QpSolver::Clarabel => Backend::Clarabel(Box::new(MpcQp::new(car, &lim))),
            QpSolver::Riccati => Backend::Riccati(Box::new(RiccatiQp::new(car, &lim))),
        };
        Self {
            qp,
            cfg: *cfg,
            preview,
            w: vec![0.0; cfg.horizon + 1],
            force: 0.0,
            last: None,
            fallback: false,
            record: QpRecord::with_capacity(expected_updates),
        }
    }

    /// The discrete problem the QP and the fallback share.
    pub fn model(&self) -> &LqCar {
        self.qp.car()
    }

    /// Samples whose QP was not solved (LQR fallback).
    pub fn failures(&self) -> u64 {
        self.record.failures()
    }

    /// The last QP's outcome.
    pub fn last(&self) -> Option<&QpResult> {
        self.last.as_ref()
    }

    /// Sets the QP solver's tolerance (Clarabel's gap and feasibility tolerances, default 1e-8;
    /// the Riccati solver's ε, default 1e-9): the solver comparison solves to 1e-12.
    pub fn set_tolerance(&mut self, tol: f64) {
        self.qp.set_tolerance(tol);
    }

    /// Takes over from a law that held `force` (N): the next QP's rate limit starts from it
    /// (bumpless transfer; the solver comparison of `tests/mpc_solvers.rs` keeps two MPCs on
    /// the same held command this way).
    pub fn hold(&mut self, force: f64) {
        self.force = force;
    }

    /// One MPC step from relative state `xi` at time `t`, s: the force to hold, N.
    pub fn step(&mut self, t: f64, xi: &SVector<f64, 4>) -> f64 {
        let period = self.qp.car().period;
        let n = self.cfg.preview.min(self.cfg.horizon + 1);
        match self.preview.as_mut() {
            Some(pv) if n > 0 => pv.velocities(t, period, n, &mut self.w),
            _ => self.w.fill(0.0),
        }
        let start = Instant::now();
        let res = self.qp.solve(xi, self.force, &self.w);
        self.record.timed(start);
        let (lo, hi) = self.hard_box();
        self.fallback = res.status != SolverStatus::Solved;
        self.force = if self.fallback {
            self.record
                .failed(t, res.status, res.iterations, "clamped LQR command");
            self.qp.car().lqr_force(xi).clamp(lo, hi)
        } else {
            // Interior-point iterates meet the inequalities to the solver's tolerance (~1e-8
            // relative); projecting onto the hard box makes the force and rate limits exact.
            res.force.clamp(lo, hi)
        };
        self.last = Some(res);
        self.force
    }

    /// The forces allowed this sample: within the force limits and within one sample's rate
    /// limit of the held command (never empty: the held command is inside the force box).
    fn hard_box(&self) -> (f64, f64) {
        let lim = self.qp.limits();
        let lo = (-lim.force_max).max(self.force - lim.force_step);
        let hi = lim.force_max.min(self.force + lim.force_step);
        (lo, hi)
    }
}

const SIGNALS: [SignalInfo; 6] = [
    SignalInfo::new(
        "f_des",
        "N",
        "MPC force (first move of the QP, or the fallback)",
    ),
    SignalInfo::new(
        "qp_status",
        "",
        "Clarabel SolverStatus code (1 solved; otherwise the clamped LQR command is used)",
    ),
    SignalInfo::new("qp_iterations", "", "interior-point iterations"),
    SignalInfo::new("qp_solve_time", "s", "wall time of the QP update and solve"),
    SignalInfo::new(
        "travel_slack",
        "m",
        "predicted travel-limit violation at the next sample",
    ),
    SignalInfo::new(
        "tyre_slack",
        "N",
        "predicted dynamic tyre force above the static load at the next sample",
    ),
];

impl LqLaw for Mpc {
    const SIGNALS: &'static [SignalInfo] = &SIGNALS;
    const TWO_LOOP_SIGNALS: &'static [SignalInfo] = &concat::<9>(&DEMAND_SIGNALS, &SIGNALS);
    const TRACKING_SIGNALS: &'static [SignalInfo] = &concat::<10>(&TRACKING_SIGNALS, &SIGNALS);

    fn force(&mut self, t: f64, xi: &SVector<f64, 4>) -> f64 {
        self.step(t, xi)
    }
    fn signal_values(&self, out: &mut [f64]) {
        let r = self.last.unwrap_or(QpResult {
            status: SolverStatus::Unsolved,
            iterations: 0,
            force: 0.0,
            travel_slack: 0.0,
            tyre_slack: 0.0,
        });
        out[0] = self.force;
        out[1] = r.status as u32 as f64;
        out[2] = f64::from(r.iterations);
        out[3] = self.record.solve_time();
        out[4] = r.travel_slack;
        out[5] = r.tyre_slack;
    }
    fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
        self.record.drain_warnings(emit);
    }
    fn extra_metrics(&self, out: &mut MetricSet) {
        self.record.metrics(out);
    }
}

impl Controller<4, QuarterCar> for Mpc {
    fn update(&mut self, cx: &Context<'_, 4, QuarterCar>) -> Result<f64, SimError> {
        let xi = LqCar::state(cx.x.as_slice(), cx.road);
        Ok(self.step(cx.t, &xi))
    }
    fn signals(&self) -> &'static [SignalInfo] {
        &SIGNALS
    }
    fn signal_values(&self, out: &mut [f64]) {
        LqLaw::signal_values(self, out);
    }
    fn desired_force(&self) -> Option<f64> {
        Some(self.force)
    }
    fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
        LqLaw::drain_warnings(self, emit);
    }
    fn extra_metrics(&self, out: &mut MetricSet) {
        LqLaw::extra_metrics(self, out);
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
