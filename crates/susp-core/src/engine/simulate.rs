//! The run loop shared by every plant and controller: sampling on the uniform grid t_k = k dt,
//! zero-order-hold control, metric accumulation and logging, with RK4 or Dormand–Prince between
//! grid points.

use nalgebra::SVector;

use super::config::SimConfig;
use super::record::{Layout, ROAD_FIELDS, Recorder};
use super::{Error, Hooks};
use crate::SimError;
use crate::control::{Context, Controller};
use crate::integrate::{Dopri5, Method, rk4_combine, rk4_stage};
use crate::metrics::{Accumulator, ControlSample, MetricSet};
use crate::plant::{Kernel, KernelUser, Outputs, Plant, RoadSample, tyre};
use crate::signal::{InputVector, SignalInfo};

/// A plant's road input as log fields.
pub trait RoadValues: Copy + Default {
    /// Field descriptions.
    fn fields() -> Vec<SignalInfo>;
    /// Values in field order.
    fn write(&self, out: &mut Vec<f64>);
    /// The first NaN or infinite value, named as its `/road` field (`road.height`, …): a
    /// road past what its generator supports must stop the run, not feed NaN into the plant.
    fn non_finite(&self) -> Option<(&'static str, f64)>;
}

impl RoadValues for RoadSample {
    fn fields() -> Vec<SignalInfo> {
        ROAD_FIELDS.to_vec()
    }
    fn write(&self, out: &mut Vec<f64>) {
        out.push(self.height);
        out.push(self.velocity);
    }
    #[inline(always)]
    fn non_finite(&self) -> Option<(&'static str, f64)> {
        road_sample_non_finite(self, "road.height", "road.velocity")
    }
}

/// The first non-finite value of one wheel's road sample, named `height` or `velocity`.
#[inline(always)]
pub(super) fn road_sample_non_finite(
    r: &RoadSample,
    height: &'static str,
    velocity: &'static str,
) -> Option<(&'static str, f64)> {
    // One test for the common case: the sum of two finite numbers is finite unless it
    // overflows, and then the separate tests below still find nothing and it is passed on.
    if (r.height + r.velocity).is_finite() {
        None
    } else if !r.height.is_finite() {
        Some((height, r.height))
    } else if !r.velocity.is_finite() {
        Some((velocity, r.velocity))
    } else {
        None
    }
}

/// The road sample `r` at time `t`, or the error naming its first non-finite field.
#[inline(always)]
fn checked_road<Rd: RoadValues>(t: f64, r: Rd) -> Result<Rd, SimError> {
    match r.non_finite() {
        None => Ok(r),
        Some((state, value)) => Err(SimError::NonFinite {
            time: t,
            state,
            value,
        }),
    }
}

/// The command `u` at time `t`, or the error for its first non-finite component.
#[inline(always)]
fn checked_command<U: InputVector>(t: f64, u: U) -> Result<U, SimError> {
    match u.as_slice().iter().find(|v| !v.is_finite()) {
        None => Ok(u),
        Some(bad) => Err(SimError::NonFinite {
            time: t,
            state: "command",
            value: *bad,
        }),
    }
}

/// How often the hooks are called, in grid samples.
const HOOK_EVERY: u64 = 4096;

struct Run<'r, 'a, const N: usize, P: Plant<N>> {
    plant: &'r P,
    acc: Accumulator,
    recorders: &'r mut [&'a mut dyn Recorder],
    u: P::Input,
    continuous: bool,
    ctrl_every: u64,
    log_every: u64,
    // Countdowns to the next control update and log sample: cheaper than a division per step.
    to_ctrl: u64,
    to_log: u64,
    dt: f64,
    last_update: Option<f64>,
    plant_buf: Vec<f64>,
    road_buf: Vec<f64>,
    ctrl_buf: Vec<f64>,
    internals: Vec<f64>,
    /// Names of the `/plant` and `/control` fields, for the error when one is not finite.
    plant_names: Vec<&'static str>,
    ctrl_names: Vec<&'static str>,
}

impl<'r, 'a, const N: usize, P: Plant<N>> Run<'r, 'a, N, P>
where
    P::Road: RoadValues,
{
    fn new<C: Controller<N, P> + ?Sized>(
        cfg: &SimConfig,
        plant: &'r P,
        ctrl: &C,
        recorders: &'r mut [&'a mut dyn Recorder],
        lay: &Layout,
    ) -> Self {
        let ctrl_every = cfg.controller_every();
        Run {
            plant,
            acc: Accumulator::new(cfg.metrics()),
            recorders,
            u: P::Input::default(),
            continuous: cfg.controller_rate().is_none() && ctrl.command_at(0.0).is_some(),
            ctrl_every,
            log_every: cfg.log_every(),
            to_ctrl: ctrl_every,
            to_log: cfg.log_every(),
            dt: cfg.dt(),
            last_update: None,
            plant_buf: vec![0.0; lay.plant.len()],
            road_buf: Vec::with_capacity(lay.road.len()),
            ctrl_buf: Vec::with_capacity(lay.control.len()),
            internals: vec![0.0; ctrl.signals().len()],
            plant_names: lay.plant.iter().map(|s| s.name).collect(),
            ctrl_names: lay.control.iter().map(|s| s.name).collect(),
        }
    }

    /// Whether the sample at grid point k updates the controller (and so may change the held
    /// command), known before [`Run::sample`] counts it down.
    #[inline(always)]
    fn update_due(&self, k: u64) -> bool {
        !self.continuous && (k == 0 || self.to_ctrl == 1)
    }

    /// Everything that happens at grid point k: measure (or take the outputs `measured` at
    /// (x, held command, road)), maybe update the controller, accumulate metrics, maybe log.
    /// A plant with input feedthrough is measured again under a new command, by `remeasure`
    /// (its outputs at x and the road under that command). Returns whether the held command
    /// changed.
    #[inline(always)]
    fn sample<C: Controller<N, P> + ?Sized>(
        &mut self,
        ctrl: &mut C,
        (k, t): (u64, f64),
        (x, road): (&SVector<f64, N>, &P::Road),
        measured: Option<Outputs>,
        remeasure: impl FnOnce(&P::Input) -> Outputs,
    ) -> Result<bool, Error> {
        let mut y = measured.unwrap_or_else(|| self.plant.outputs(x, &self.u, road));
        let mut changed = false;
        let tick = k == 0 || countdown(&mut self.to_ctrl, self.ctrl_every);
        if !self.continuous && tick {
            let dt = self.last_update.map_or(0.0, |t0| t - t0);
            self.last_update = Some(t);
            self.u = ctrl.update(&Context {
                t,
                dt,
                x,
                y: &y,
                road,
            })?;
            checked_command(t, self.u)?;
            let mut logged = Ok(());
            let recorders = &mut *self.recorders;
            ctrl.drain_warnings(&mut |msg| {
                for r in recorders.iter_mut() {
                    if logged.is_ok() {
                        logged = r.warn(t, msg);
                    }
                }
            });
            logged?;
            // The controller measured with the held command; what follows sees the new one.
            if self.plant.input_feedthrough() {
                y = remeasure(&self.u);
            }
            changed = true;
        }
        let cs = ControlSample {
            reference_accel: ctrl.reference_accel(),
            desired_force: ctrl.desired_force(),
        };
        self.acc.push(t, &y, &cs);
        if (k == 0 || countdown(&mut self.to_log, self.log_every)) && !self.recorders.is_empty() {
            self.log(ctrl, t, x, &y, road)?;
        }
        Ok(changed)
    }

    fn log<C: Controller<N, P> + ?Sized>(
        &mut self,
        ctrl: &C,
        t: f64,
        x: &SVector<f64, N>,
        y: &Outputs,
        road: &P::Road,
    ) -> Result<(), Error> {
        self.plant_buf[..N].copy_from_slice(x.as_slice());
        let derived = N + self.plant.derived().len();
        self.plant
            .derived_values(y, &mut self.plant_buf[N..derived]);
        tyre::write_loads(y, &mut self.plant_buf[derived..]);
        self.road_buf.clear();
        road.write(&mut self.road_buf);
        self.ctrl_buf.clear();
        self.ctrl_buf.extend_from_slice(self.u.as_slice());
        ctrl.signal_values(&mut self.internals);
        self.ctrl_buf.extend_from_slice(&self.internals);
        // States, road and command are checked where they are computed; derived outputs and a
        // controller's internals are checked here, at the log rate, before any recorder sees
        // them (a log never holds NaN or inf).
        for (values, names) in [
            (&self.plant_buf, &self.plant_names),
            (&self.ctrl_buf, &self.ctrl_names),
        ] {
            if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(SimError::NonFinite {
                    time: t,
                    state: names.get(i).copied().unwrap_or("signal"),
                    value: *v,
                }
                .into());
            }
        }
        for r in self.recorders.iter_mut() {
            r.record(t, &self.plant_buf, &self.road_buf, &self.ctrl_buf)?;
        }
        Ok(())
    }

    /// The run's metrics (or its error), handed to the recorders too.
    fn finish<C: Controller<N, P> + ?Sized>(
        self,
        ctrl: &C,
        duration: f64,
        outcome: Result<(), Error>,
    ) -> Result<MetricSet, Error> {
        let mut metrics = self.acc.finish();
        ctrl.extra_metrics(&mut metrics);
        // A finished run whose metric is NaN or infinite (an overflowing sum) fails like a
        // diverging state: the metric is named, and no table or JSON shows `null`.
        let outcome = match (outcome, metrics.first_non_finite()) {
            (Ok(()), Some((state, value))) => Err(Error::Simulation(SimError::NonFinite {
                time: duration,
                state,
                value,
            })),
            (o, _) => o,
        };
        match outcome {
            Ok(()) => {
                for r in self.recorders.iter_mut() {
                    r.end(duration, Ok(&metrics))?;
                }
                Ok(metrics)
            }
            Err(Error::Simulation(e)) => {
                for r in self.recorders.iter_mut() {
                    if let SimError::Interrupted { time } = e {
                        r.interrupted(time, &metrics);
                    }
                    r.end(e.time(), Err(&e))?;
                }
                Err(Error::Simulation(e))
            }
            Err(e) => Err(e),
        }
    }
}

/// The caller's progress hook, polled every [`HOOK_EVERY`] grid points.
struct Progress<'h, 'b> {
    hooks: &'h mut Hooks<'b>,
    to_hook: u64,
    steps: u64,
}

impl<'h, 'b> Progress<'h, 'b> {
    fn new(hooks: &'h mut Hooks<'b>, steps: u64) -> Self {
        Self {
            hooks,
            to_hook: HOOK_EVERY,
            steps,
        }
    }

    /// After grid point k at time t: an interruption if the hook asks for one.
    #[inline(always)]
    fn poll(&mut self, k: u64, t: f64) -> Result<(), SimError> {
        if (k == 0 || countdown(&mut self.to_hook, HOOK_EVERY))
            && let Some(progress) = self.hooks.progress.as_mut()
            && !progress(k as f64 / self.steps.max(1) as f64)
        {
            return Err(SimError::Interrupted { time: t });
        }
        Ok(())
    }
}

/// Counts down from `period`; true (and restarts) when it reaches zero.
#[inline(always)]
fn countdown(c: &mut u64, period: u64) -> bool {
    *c -= 1;
    if *c == 0 {
        *c = period;
        true
    } else {
        false
    }
}

fn layout<const N: usize, P: Plant<N>, C: Controller<N, P> + ?Sized>(plant: &P, ctrl: &C) -> Layout
where
    P::Road: RoadValues,
{
    let mut fields: Vec<SignalInfo> = plant.states().to_vec();
    fields.extend_from_slice(plant.derived());
    // Every model's tyres, written once: the total load the `tyre_load_min` metrics take the
    // minimum of, so a log shows when and where a wheel leaves the road.
    let road = P::Road::default();
    let corners = plant
        .outputs(&plant.equilibrium(&road), &P::Input::default(), &road)
        .n_corners;
    fields.extend_from_slice(tyre::load_fields(corners));
    let mut control: Vec<SignalInfo> = plant.inputs().to_vec();
    control.extend_from_slice(ctrl.signals());
    Layout {
        plant: fields,
        road: P::Road::fields(),
        control,
    }
}

/// Simulates `plant` under `ctrl` on `road` (a function of time, s) over the grid of `cfg`,
/// handing every logged sample to the `recorders`; returns the run's metrics.
///
/// The plant starts at its static equilibrium on the road at t = 0. At each grid point the
/// plant's outputs are measured, the controller is updated when its sample is due (its command
/// held in between), the metrics accumulate and, at the log rate, the recorders get the states,
/// outputs, road and command. RK4 (or Dormand–Prince with dense output) integrates between grid
/// points; after each step [`Plant::check`] enforces finiteness and the model's invariants.
///
/// ```
/// use susp_core::control::Skyhook;
/// use susp_core::engine::{Hooks, SimConfig, simulate};
/// use susp_core::plant::{QuarterCar, params};
/// use susp_core::road::{Road, Sine};
///
/// let car = QuarterCar { p: params::ALLEYNE_HEDRICK.car };
/// let mut road = Sine { amplitude: 0.0254, frequency: 1.0, start: 0.0 }; // m, Hz, s
/// let cfg = SimConfig::new(10.0, 1e-3)?.with_window(5.0, 10.0)?;    // s
/// let metrics = simulate(
///     &cfg,
///     &car,
///     &mut Skyhook::new(3000.0, car),                               // N s/m
///     |t| road.sample(t),
///     &mut [],                                                      // no recorder
///     &mut Hooks::default(),
/// )?;
/// let rms = metrics.get("sprung_accel_rms").map(|m| m.as_f64());     // m/s²
/// assert!(rms.is_some_and(|a| a > 0.0 && a < 1.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate<const N: usize, P, C, R>(
    cfg: &SimConfig,
    plant: &P,
    ctrl: &mut C,
    mut road: R,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error>
where
    P: Plant<N>,
    P::Road: RoadValues,
    C: Controller<N, P> + ?Sized,
    R: FnMut(f64) -> P::Road,
{
    let n = cfg.steps();
    let lay = layout(plant, ctrl);
    for r in recorders.iter_mut() {
        r.begin(&lay)?;
        // The run's own warnings (a step too coarse for accuracy) open the `/log`.
        for w in cfg.warnings() {
            r.warn(0.0, w)?;
        }
    }
    let mut progress = Progress::new(hooks, n);
    let run = Run::new(cfg, plant, ctrl, recorders, &lay);
    let x = plant.equilibrium(&road(0.0));
    match cfg.method() {
        Method::Rk4 => {
            let mut lanes = [Lane {
                run,
                ctrl,
                x,
                stopped: None,
            }];
            rk4(&mut lanes, &mut road, &mut progress, n);
            let [lane] = lanes;
            lane.finish(cfg.duration())
        }
        Method::Dopri5 { rtol, atol } => {
            let mut run = run;
            let mut x = x;
            let outcome = dopri5_loop(
                &mut run,
                ctrl,
                &mut road,
                &mut progress,
                &mut x,
                n,
                rtol,
                atol,
            );
            run.finish(ctrl, cfg.duration(), outcome)
        }
    }
}

/// Simulates `L` plants that differ only in their parameters, each under its own controller,
/// on one road, without recorders, all on the grid of `cfg`. With RK4 the lanes are integrated side by side, stage by stage, so their independent
/// dependency chains (square roots, divisions) overlap in the CPU and the road and open-loop
/// command are evaluated once per time for all of them. Each lane's arithmetic is exactly that
/// of [`simulate`] on its own, so every result is the same bit for bit; a lane that fails stops
/// alone. The controllers must be built from the same specification (an open-loop command is
/// read from the first).
pub fn simulate_lanes<const N: usize, P, C, R, const L: usize>(
    cfg: &SimConfig,
    plants: &[P; L],
    ctrls: [&mut C; L],
    mut road: R,
    hooks: &mut Hooks<'_>,
) -> [Result<MetricSet, Error>; L]
where
    P: Plant<N>,
    P::Road: RoadValues,
    C: Controller<N, P> + ?Sized,
    R: FnMut(f64) -> P::Road,
{
    let n = cfg.steps();
    let mut progress = Progress::new(hooks, n);
    let road0 = road(0.0);
    let mut ctrls = ctrls.into_iter();
    let mut lanes: [Lane<'_, '_, N, P, C>; L] = core::array::from_fn(|i| {
        let ctrl = ctrls.next().expect("one controller per plant");
        let lay = layout(&plants[i], &*ctrl);
        Lane {
            run: Run::new(cfg, &plants[i], &*ctrl, &mut [], &lay),
            ctrl,
            x: plants[i].equilibrium(&road0),
            stopped: None,
        }
    });
    match cfg.method() {
        Method::Rk4 => rk4(&mut lanes, &mut road, &mut progress, n),
        // Adaptive steps differ per plant: one after another, on the same road (a function
        // of time).
        Method::Dopri5 { rtol, atol } => {
            for lane in &mut lanes {
                if let Err(e) = dopri5_loop(
                    &mut lane.run,
                    &mut *lane.ctrl,
                    &mut road,
                    &mut progress,
                    &mut lane.x,
                    n,
                    rtol,
                    atol,
                ) {
                    lane.stopped = Some(e);
                }
            }
        }
    }
    lanes.map(|lane| lane.finish(cfg.duration()))
}

/// One run of the RK4 lane loop: its bookkeeping, controller, state and, once it has stopped,
/// why.
struct Lane<'r, 'a, const N: usize, P: Plant<N>, C: ?Sized> {
    run: Run<'r, 'a, N, P>,
    ctrl: &'r mut C,
    x: SVector<f64, N>,
    stopped: Option<Error>,
}

impl<const N: usize, P: Plant<N>, C: Controller<N, P> + ?Sized> Lane<'_, '_, N, P, C>
where
    P::Road: RoadValues,
{
    fn finish(self, duration: f64) -> Result<MetricSet, Error> {
        let outcome = self.stopped.map_or(Ok(()), Err);
        self.run.finish(&*self.ctrl, duration, outcome)
    }
}

/// The RK4 grid loop over `L` lanes, on the kernels their plants choose for their
/// configuration ([`Plant::with_kernels`]).
fn rk4<const N: usize, P, C, R, const L: usize>(
    lanes: &mut [Lane<'_, '_, N, P, C>; L],
    road: &mut R,
    progress: &mut Progress<'_, '_>,
    n: u64,
) where
    P: Plant<N>,
    P::Road: RoadValues,
    C: Controller<N, P> + ?Sized,
    R: FnMut(f64) -> P::Road,
{
    let plants: [&P; L] = core::array::from_fn(|i| lanes[i].run.plant);
    P::with_kernels(
        plants,
        Rk4 {
            lanes,
            road,
            progress,
            n,
        },
    );
}

/// The RK4 grid loop's arguments, waiting for the kernels.
struct Rk4<'l, 'r, 'a, 'h, 'b, const N: usize, P: Plant<N>, C: ?Sized, R, const L: usize> {
    lanes: &'l mut [Lane<'r, 'a, N, P, C>; L],
    road: &'l mut R,
    progress: &'l mut Progress<'h, 'b>,
    n: u64,
}

/// The RK4 grid loop over `L` lanes (one for a plain run), lane i's derivative evaluated by
/// `kernels[i]`. Each lane's operations are those of a single run in the same order; only
/// their interleaving differs.
impl<const N: usize, P, C, R, const L: usize> KernelUser<N, P, L>
    for Rk4<'_, '_, '_, '_, '_, N, P, C, R, L>
where
    P: Plant<N>,
    P::Road: RoadValues,
    C: Controller<N, P> + ?Sized,
    R: FnMut(f64) -> P::Road,
{
    type Output = ();
    fn run<K: Kernel<N, P>>(self, kernels: [K; L]) {
        let Rk4 {
            lanes,
            road,
            progress,
            n,
        } = self;
        let kernels = &kernels;
        let Some(first) = lanes.first() else {
            return;
        };
        let dt = first.run.dt;
        let continuous = first.run.continuous;
        // An open-loop command is a function of time shared by every lane (same specification).
        let command = |lanes: &[Lane<'_, '_, N, P, C>; L], s: f64| -> P::Input {
            lanes[0].ctrl.command_at(s).unwrap_or_default()
        };
        // A non-finite road sample or open-loop command stops every lane still running: they
        // share it.
        let stop_all = |lanes: &mut [Lane<'_, '_, N, P, C>; L], e: SimError| {
            for lane in lanes.iter_mut().filter(|l| l.stopped.is_none()) {
                lane.stopped = Some(e.clone().into());
            }
        };
        // Road and command at the grid point: the previous step's end values.
        let first = checked_road(0.0, road(0.0)).and_then(|r| {
            let c = if continuous {
                checked_command(0.0, command(lanes, 0.0))?
            } else {
                P::Input::default()
            };
            Ok((r, c))
        });
        let (mut r, mut c) = match first {
            Ok(rc) => rc,
            Err(e) => return stop_all(lanes, e),
        };
        let zero = SVector::<f64, N>::zeros();
        // t_k, carried from the previous step's t_next (the same expression, computed once).
        let mut t = grid_time(0, dt);
        let mut k1 = [zero; L];
        for k in 0..=n {
            let mut live = 0;
            for ((lane, k1), kernel) in lanes.iter_mut().zip(&mut k1).zip(kernels) {
                if lane.stopped.is_some() {
                    continue;
                }
                if continuous {
                    lane.run.u = c;
                }
                let run = &mut lane.run;
                // The first stage and the outputs at the grid point in one evaluation, unless
                // the controller is about to change the command the stage integrates.
                let due = run.update_due(k);
                let x = &lane.x;
                let measured = (!due).then(|| {
                    let (dx, y) = kernel.derivative_outputs(x, &run.u, &r);
                    *k1 = dx;
                    y
                });
                // A plant with feedthrough is measured again under the new command: k1 with it.
                let mut k1_new = None;
                let remeasure = |u: &P::Input| {
                    let (dx, y) = kernel.derivative_outputs(x, u, &r);
                    k1_new = Some(dx);
                    y
                };
                let sampled = run.sample(&mut *lane.ctrl, (k, t), (x, &r), measured, remeasure);
                match sampled {
                    Ok(_) => {
                        live += 1;
                        if due {
                            *k1 = k1_new.unwrap_or_else(|| kernel.derivative(x, &run.u, &r));
                        }
                    }
                    Err(e) => lane.stopped = Some(e),
                }
            }
            if live == 0 {
                return;
            }
            if let Err(e) = progress.poll(k, t) {
                return stop_all(lanes, e);
            }
            if k == n {
                break;
            }
            // t + h then equals the next grid time exactly (Sterbenz), so the end values serve as
            // the next grid point's.
            let t_next = grid_time(k + 1, dt);
            let h = t_next - t;
            let half = 0.5 * h;
            let inputs = checked_road(t + half, road(t + half)).and_then(|r_mid| {
                let r_end = checked_road(t + h, road(t + h))?;
                let (c_mid, c_end) = if continuous {
                    (
                        checked_command(t + half, command(lanes, t + half))?,
                        checked_command(t + h, command(lanes, t + h))?,
                    )
                } else {
                    (c, c)
                };
                Ok((r_mid, r_end, c_mid, c_end))
            });
            let (r_mid, r_end, c_mid, c_end) = match inputs {
                Ok(v) => v,
                Err(e) => return stop_all(lanes, e),
            };
            // Stage by stage across the lanes, so that the lanes' chains overlap.
            let held = |lane: &Lane<'_, '_, N, P, C>, cont: P::Input| {
                if continuous { cont } else { lane.run.u }
            };
            let mut k2 = [zero; L];
            let mut k3 = [zero; L];
            let mut k4 = [zero; L];
            for (((l, k), k_prev), f) in lanes.iter().zip(&mut k2).zip(&k1).zip(kernels) {
                if l.stopped.is_none() {
                    let xs = rk4_stage(&l.x, k_prev, half);
                    *k = f.derivative(&xs, &held(l, c_mid), &r_mid);
                }
            }
            for (((l, k), k_prev), f) in lanes.iter().zip(&mut k3).zip(&k2).zip(kernels) {
                if l.stopped.is_none() {
                    let xs = rk4_stage(&l.x, k_prev, half);
                    *k = f.derivative(&xs, &held(l, c_mid), &r_mid);
                }
            }
            for (((l, k), k_prev), f) in lanes.iter().zip(&mut k4).zip(&k3).zip(kernels) {
                if l.stopped.is_none() {
                    let xs = rk4_stage(&l.x, k_prev, h);
                    *k = f.derivative(&xs, &held(l, c_end), &r_end);
                }
            }
            for (i, lane) in lanes.iter_mut().enumerate() {
                if lane.stopped.is_none() {
                    let next = rk4_combine(&lane.x, [&k1[i], &k2[i], &k3[i], &k4[i]], h);
                    match lane.run.plant.check(t_next, &next) {
                        Ok(()) => lane.x = next,
                        Err(e) => lane.stopped = Some(e.into()),
                    }
                }
            }
            r = r_end;
            c = c_end;
            t = t_next;
        }
    }
}

/// The grid time t_k = k dt (s). A grid index fits an i64, whose conversion to f64 is one
/// instruction on x86-64 (a u64's is a branchy sequence) and gives the same value.
#[inline(always)]
fn grid_time(k: u64, dt: f64) -> f64 {
    i64::try_from(k).map_or(k as f64, |i| i as f64) * dt
}

/// The last two values of a function of time. Dormand–Prince asks for the road at the end of
/// a step again at the start of the next, and at grid times inside accepted steps, so this
/// saves repeated road evaluations (trig dominates them).
struct TimeCache<T> {
    slots: [(f64, T); 2],
    next: usize,
}

impl<T: Copy + Default> TimeCache<T> {
    fn new() -> Self {
        Self {
            slots: [(f64::NAN, T::default()); 2],
            next: 0,
        }
    }

    #[inline(always)]
    fn get(&mut self, t: f64, f: impl FnOnce(f64) -> T) -> T {
        for (ts, v) in &self.slots {
            if *ts == t {
                return *v;
            }
        }
        let v = f(t);
        self.slots[self.next] = (t, v);
        self.next ^= 1;
        v
    }
}

#[allow(clippy::too_many_arguments)]
fn dopri5_loop<const N: usize, P, C, R>(
    run: &mut Run<'_, '_, N, P>,
    ctrl: &mut C,
    raw_road: &mut R,
    progress: &mut Progress<'_, '_>,
    x: &mut SVector<f64, N>,
    n: u64,
    rtol: f64,
    atol: f64,
) -> Result<(), Error>
where
    P: Plant<N>,
    P::Road: RoadValues,
    C: Controller<N, P> + ?Sized,
    R: FnMut(f64) -> P::Road,
{
    let dt = run.dt;
    let plant = run.plant;
    let eps = 1e-9 * dt;
    let mut road_cache = TimeCache::new();
    // The first non-finite road sample (time, field, value): the derivative closures cannot
    // return an error, so it is noted here and reported after the step.
    let bad_road = core::cell::Cell::new(None::<(f64, &'static str, f64)>);
    let mut road = |t: f64| {
        let r: P::Road = road_cache.get(t, &mut *raw_road);
        if let Some((state, value)) = r.non_finite()
            && bad_road.get().is_none()
        {
            bad_road.set(Some((t, state, value)));
        }
        r
    };
    let road_error = || {
        bad_road
            .get()
            .map(|(time, state, value)| SimError::NonFinite { time, state, value })
    };
    let mut dp = Dopri5::<N>::new(rtol, atol);
    let mut k = 0u64;
    let mut t = 0.0;
    let r0 = road(0.0);
    if let Some(e) = road_error() {
        return Err(e.into());
    }
    if run.continuous {
        run.u = checked_command(0.0, ctrl.command_at(0.0).unwrap_or_default())?;
    }
    run.sample(ctrl, (0, 0.0), (x, &r0), None, |u| plant.outputs(x, u, &r0))?;
    progress.poll(0, 0.0)?;
    while k < n {
        let seg_end = if run.continuous {
            n
        } else {
            ((k / run.ctrl_every + 1) * run.ctrl_every).min(n)
        };
        let t_seg = seg_end as f64 * dt;
        let mut changed = false;
        while k < seg_end {
            let stepped = if run.continuous {
                let c: &C = ctrl;
                dp.step(
                    &mut |s, xs| {
                        plant.derivative(xs, &c.command_at(s).unwrap_or_default(), &road(s))
                    },
                    t,
                    x,
                    t_seg - t,
                )
            } else {
                let u = run.u;
                dp.step(
                    &mut |s, xs| plant.derivative(xs, &u, &road(s)),
                    t,
                    x,
                    t_seg - t,
                )
            };
            // A NaN road makes the step fail or diverge: name the road, not what followed.
            if let Some(e) = road_error() {
                return Err(e.into());
            }
            let (mut t_new, x_new) = stepped?;
            if (t_seg - t_new).abs() <= eps {
                t_new = t_seg;
            }
            plant.check(t_new, &x_new)?;
            while k < seg_end && (k + 1) as f64 * dt <= t_new + eps {
                k += 1;
                let tk = k as f64 * dt;
                let xk = if (tk - t_new).abs() <= eps {
                    x_new
                } else {
                    dp.dense(tk)
                };
                let rk = road(tk);
                if let Some(e) = road_error() {
                    return Err(e.into());
                }
                if run.continuous {
                    run.u = checked_command(tk, ctrl.command_at(tk).unwrap_or_default())?;
                }
                changed |= run.sample(ctrl, (k, tk), (&xk, &rk), None, |u| {
                    plant.outputs(&xk, u, &rk)
                })?;
                progress.poll(k, tk)?;
            }
            t = t_new;
            *x = x_new;
        }
        if changed {
            dp.invalidate();
        }
    }
    Ok(())
}
