//! The run loop shared by every plant and controller: sampling on the uniform grid t_k = k dt,
//! zero-order-hold control, metric accumulation and logging, with RK4 or Dormand–Prince between
//! grid points.

use nalgebra::SVector;

use super::record::{Layout, ROAD_FIELDS, Recorder};
use super::{Error, Hooks};
use crate::SimError;
use crate::control::{Context, Controller};
use crate::integrate::{Dopri5, Method, rk4_step};
use crate::metrics::{Accumulator, ControlSample, MetricConfig, MetricSet};
use crate::plant::{Outputs, Plant, RoadSample};
use crate::scenario::Scenario;
use crate::signal::{InputVector, SignalInfo};

/// A plant's road input as log fields.
pub trait RoadValues: Copy + Default {
    /// Field descriptions.
    fn fields() -> Vec<SignalInfo>;
    /// Values in field order.
    fn write(&self, out: &mut Vec<f64>);
}

impl RoadValues for RoadSample {
    fn fields() -> Vec<SignalInfo> {
        ROAD_FIELDS.to_vec()
    }
    fn write(&self, out: &mut Vec<f64>) {
        out.push(self.height);
        out.push(self.velocity);
    }
}

/// How often the hooks are called, in grid samples.
const HOOK_EVERY: u64 = 4096;

struct Run<'r, 'a, 'b, const N: usize, P: Plant<N>> {
    plant: &'r P,
    acc: Accumulator,
    recorders: &'r mut [&'a mut dyn Recorder],
    hooks: &'r mut Hooks<'b>,
    u: P::Input,
    continuous: bool,
    ctrl_every: u64,
    log_every: u64,
    // Countdowns to the next control update, log sample and hook call: cheaper than a
    // division per step.
    to_ctrl: u64,
    to_log: u64,
    to_hook: u64,
    steps: u64,
    dt: f64,
    last_update: Option<f64>,
    plant_buf: Vec<f64>,
    road_buf: Vec<f64>,
    ctrl_buf: Vec<f64>,
    internals: Vec<f64>,
}

impl<const N: usize, P: Plant<N>> Run<'_, '_, '_, N, P>
where
    P::Road: RoadValues,
{
    /// Everything that happens at grid point k: measure, maybe update the controller, accumulate
    /// metrics, maybe log. Returns whether the held command changed.
    fn sample<C: Controller<N, P> + ?Sized>(
        &mut self,
        ctrl: &mut C,
        k: u64,
        t: f64,
        x: &SVector<f64, N>,
        road: &P::Road,
    ) -> Result<bool, Error> {
        let mut changed = false;
        let tick = k == 0 || countdown(&mut self.to_ctrl, self.ctrl_every);
        let mut y = self.plant.outputs(x, &self.u, road);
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
            if let Some(bad) = self.u.as_slice().iter().find(|v| !v.is_finite()) {
                return Err(SimError::NonFinite {
                    time: t,
                    state: "command",
                    value: *bad,
                }
                .into());
            }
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
                y = self.plant.outputs(x, &self.u, road);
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
        if (k == 0 || countdown(&mut self.to_hook, HOOK_EVERY))
            && let Some(progress) = self.hooks.progress.as_mut()
            && !progress(k as f64 / self.steps.max(1) as f64)
        {
            return Err(SimError::Interrupted { time: t }.into());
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
        self.plant.derived_values(y, &mut self.plant_buf[N..]);
        self.road_buf.clear();
        road.write(&mut self.road_buf);
        self.ctrl_buf.clear();
        self.ctrl_buf.extend_from_slice(self.u.as_slice());
        ctrl.signal_values(&mut self.internals);
        self.ctrl_buf.extend_from_slice(&self.internals);
        for r in self.recorders.iter_mut() {
            r.record(t, &self.plant_buf, &self.road_buf, &self.ctrl_buf)?;
        }
        Ok(())
    }
}

/// The last two values of a function of time. RK4 asks for the midpoint twice and for the end
/// of a step again at the start of the next, so this halves the road and waveform evaluations
/// (trig dominates them).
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
    let mut control: Vec<SignalInfo> = plant.inputs().to_vec();
    control.extend_from_slice(ctrl.signals());
    Layout {
        plant: fields,
        road: P::Road::fields(),
        control,
    }
}

/// Simulates `plant` under `ctrl` on `road` for the scenario's time span.
pub fn simulate<const N: usize, P, C, R>(
    scn: &Scenario,
    plant: &P,
    ctrl: &mut C,
    mut raw_road: R,
    recorders: &mut [&mut dyn Recorder],
    hooks: &mut Hooks<'_>,
) -> Result<MetricSet, Error>
where
    P: Plant<N>,
    P::Road: RoadValues,
    C: Controller<N, P> + ?Sized,
    R: FnMut(f64) -> P::Road,
{
    let sim = &scn.sim;
    let dt = sim.dt;
    let n = sim.steps();
    let continuous = scn.controller.rate.is_none() && ctrl.command_at(0.0).is_some();
    let ctrl_every = scn
        .controller
        .rate
        .map_or(1, |r| (1.0 / (r * dt)).round().max(1.0) as u64);
    let cfg = MetricConfig {
        dt,
        window: scn.window.unwrap_or((0.0, f64::INFINITY)),
        travel_limit: scn.travel_limit,
    };

    let mut road_cache = TimeCache::new();
    let mut road = |t: f64| road_cache.get(t, &mut raw_road);
    let road0 = road(0.0);
    let mut x = plant.equilibrium(&road0);
    let lay = layout(plant, ctrl);
    for r in recorders.iter_mut() {
        r.begin(&lay)?;
    }
    let mut run = Run {
        plant,
        acc: Accumulator::new(cfg),
        recorders,
        hooks,
        u: P::Input::default(),
        continuous,
        ctrl_every,
        log_every: sim.log_every(),
        to_ctrl: ctrl_every,
        to_log: sim.log_every(),
        to_hook: HOOK_EVERY,
        steps: n,
        dt,
        last_update: None,
        plant_buf: vec![0.0; lay.plant.len()],
        road_buf: Vec::with_capacity(lay.road.len()),
        ctrl_buf: Vec::with_capacity(lay.control.len()),
        internals: vec![0.0; ctrl.signals().len()],
    };

    let outcome = match sim.method {
        Method::Rk4 => rk4_loop(&mut run, ctrl, &mut road, &mut x, n),
        Method::Dopri5 { rtol, atol } => {
            dopri5_loop(&mut run, ctrl, &mut road, &mut x, n, rtol, atol)
        }
    };
    let mut metrics = run.acc.finish();
    ctrl.extra_metrics(&mut metrics);
    match outcome {
        Ok(()) => {
            for r in run.recorders.iter_mut() {
                r.end(sim.duration, Ok(&metrics))?;
            }
            Ok(metrics)
        }
        Err(Error::Simulation(e)) => {
            for r in run.recorders.iter_mut() {
                r.end(e.time(), Err(&e))?;
            }
            Err(Error::Simulation(e))
        }
        Err(e) => Err(e),
    }
}

fn rk4_loop<const N: usize, P, C, R>(
    run: &mut Run<'_, '_, '_, N, P>,
    ctrl: &mut C,
    road: &mut R,
    x: &mut SVector<f64, N>,
    n: u64,
) -> Result<(), Error>
where
    P: Plant<N>,
    P::Road: RoadValues,
    C: Controller<N, P> + ?Sized,
    R: FnMut(f64) -> P::Road,
{
    let dt = run.dt;
    let plant = run.plant;
    let mut cmd = TimeCache::new();
    for k in 0..=n {
        let t = k as f64 * dt;
        let r = road(t);
        if run.continuous {
            run.u = cmd.get(t, |s| ctrl.command_at(s).unwrap_or_default());
        }
        run.sample(ctrl, k, t, x, &r)?;
        if k == n {
            break;
        }
        let k1 = plant.derivative(x, &run.u, &r);
        // t + h then equals the next grid time exactly (Sterbenz), so the caches hit.
        let t_next = (k + 1) as f64 * dt;
        let h = t_next - t;
        let next = if run.continuous {
            let c: &C = ctrl;
            rk4_step(
                &mut |s, xs| {
                    plant.derivative(
                        xs,
                        &cmd.get(s, |s| c.command_at(s).unwrap_or_default()),
                        &road(s),
                    )
                },
                t,
                x,
                h,
                &k1,
            )
        } else {
            let u = run.u;
            rk4_step(
                &mut |s, xs| plant.derivative(xs, &u, &road(s)),
                t,
                x,
                h,
                &k1,
            )
        };
        plant.check(t_next, &next)?;
        *x = next;
    }
    Ok(())
}

fn dopri5_loop<const N: usize, P, C, R>(
    run: &mut Run<'_, '_, '_, N, P>,
    ctrl: &mut C,
    road: &mut R,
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
    let mut dp = Dopri5::<N>::new(rtol, atol);
    let mut k = 0u64;
    let mut t = 0.0;
    let r0 = road(0.0);
    if run.continuous {
        run.u = ctrl.command_at(0.0).unwrap_or_default();
    }
    run.sample(ctrl, 0, 0.0, x, &r0)?;
    while k < n {
        let seg_end = if run.continuous {
            n
        } else {
            ((k / run.ctrl_every + 1) * run.ctrl_every).min(n)
        };
        let t_seg = seg_end as f64 * dt;
        let mut changed = false;
        while k < seg_end {
            let (mut t_new, x_new) = if run.continuous {
                let c: &C = ctrl;
                dp.step(
                    &mut |s, xs| {
                        plant.derivative(xs, &c.command_at(s).unwrap_or_default(), &road(s))
                    },
                    t,
                    x,
                    t_seg - t,
                )?
            } else {
                let u = run.u;
                dp.step(
                    &mut |s, xs| plant.derivative(xs, &u, &road(s)),
                    t,
                    x,
                    t_seg - t,
                )?
            };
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
                if run.continuous {
                    run.u = ctrl.command_at(tk).unwrap_or_default();
                }
                changed |= run.sample(ctrl, k, tk, &xk, &rk)?;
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
