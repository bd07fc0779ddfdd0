//! The frequency response of any quarter-car scenario by simulation (a sine sweep): for every
//! frequency f, the scenario runs through the engine on the sine road z_r = A sin ωt, ω = 2πf,
//! and the first harmonic of each output is fitted after the transient.
//!
//! The fit is least squares of y(t) ≈ a cos ωt + b sin ωt + c over the last `cycles` whole
//! periods of the run, on every grid point (an exact projection for any number of samples per
//! period, unlike a DFT whose bins need a whole number of them). Since the road is
//! Im(A e^{jωt}), y = Im(G A e^{jωt}) = A (Im G cos ωt + Re G sin ωt), so G = (b + j a) / A per
//! metre of road height, and G / (jω) per m/s of road velocity — for a linear loop the analytic
//! response of [`super::frequency_response`], for a nonlinear one its describing function at
//! amplitude A.
//!
//! A law that is sampled and held (every grid step at least) lags the continuous law that
//! [`super::linearize`] closes the loop with by about half a sample: the sky-hook car's body
//! acceleration differs from the analytic response by 0.55 % at dt = 1 ms, and by ten times less
//! at dt = 0.1 ms. The plant alone (passive) agrees to the integrator's error.
//!
//! The transient is left to decay for max(5 s, 5 periods) by default (the slowest mode of the
//! shipped cars decays by e^{-8} in 5 s), then max(4 periods, 2 s) are fitted. The frequencies
//! run in parallel on a rayon pool, each its own run: the result does not depend on the number
//! of threads.

use nalgebra::{Complex, Matrix3, Vector3};
use rayon::prelude::*;

use super::{Channel, Frf, LinearError};
use crate::SimError;
use crate::engine::{self, Hooks, Layout, Recorder, SimConfig};
use crate::metrics::MetricSet;
use crate::plant::CORNER_DERIVED;
use crate::road::Sine;
use crate::scenario::{RoadSpec, Scenario};

/// Fewest RK4 steps per period of the road (the accuracy rule of the scenario checks).
const STEPS_PER_PERIOD: f64 = 10.0;

/// How a sine sweep runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepOptions {
    /// Road height amplitude A, m.
    pub amplitude: f64,
    /// Time left for the transient before the fit, s (None: max(5 s, 5 periods)).
    pub settle: Option<f64>,
    /// Worker threads (0: one per core).
    pub jobs: usize,
}

/// Least-squares fit of y ≈ a cos ωt + b sin ωt + c per output, accumulated sample by sample.
struct Harmonic {
    w: f64,
    from: f64,
    names: Vec<String>,
    fields: Vec<usize>,
    normal: Matrix3<f64>,
    rhs: Vec<Vector3<f64>>,
    /// An output the run does not log, with the fields it does.
    missing: Option<(String, Vec<String>)>,
    channels: Vec<Channel>,
}

impl Recorder for Harmonic {
    fn begin(&mut self, layout: &Layout) -> std::io::Result<()> {
        for name in &self.names {
            match layout.plant.iter().position(|s| s.name == name) {
                Some(i) => {
                    self.fields.push(i);
                    self.channels.push(Channel::from(&layout.plant[i]));
                }
                None => {
                    let allowed = layout.plant.iter().map(|s| s.name.to_string()).collect();
                    self.missing = Some((name.clone(), allowed));
                    return Err(std::io::Error::other("unknown output"));
                }
            }
        }
        Ok(())
    }
    fn record(&mut self, t: f64, plant: &[f64], _: &[f64], _: &[f64]) -> std::io::Result<()> {
        if t < self.from {
            return Ok(());
        }
        let (s, c) = (self.w * t).sin_cos();
        let basis = Vector3::new(c, s, 1.0);
        self.normal += basis * basis.transpose();
        for (r, &i) in self.rhs.iter_mut().zip(&self.fields) {
            *r += basis * plant[i];
        }
        Ok(())
    }
    fn end(&mut self, _: f64, _: Result<&MetricSet, &SimError>) -> std::io::Result<()> {
        Ok(())
    }
}

/// The sine-sweep response of `scn` from `input` (`road_height` or `road_velocity`) to
/// `outputs` (logged `/plant` fields; default: the quarter car's derived signals) at `freqs`
/// Hz (module doc).
///
/// # Errors
///
/// A multi-corner model (its roads are per axle), an unknown input or output, a frequency that
/// is not finite and positive or has fewer than 10 steps per period, a run that fails (named
/// by its frequency).
pub fn sine_sweep(
    scn: &Scenario,
    input: &str,
    outputs: &[&str],
    freqs: &[f64],
    opts: &SweepOptions,
) -> Result<Frf, LinearError> {
    if scn.vehicle.body.is_some() {
        return Err(LinearError::Sweep(format!(
            "the sine sweep drives quarter-car models; `{}` takes its road per axle",
            scn.vehicle.model.name()
        )));
    }
    let per_velocity = match input {
        "road_height" => false,
        "road_velocity" => true,
        _ => {
            return Err(LinearError::UnknownInput {
                name: input.into(),
                allowed: vec!["road_height".into(), "road_velocity".into()],
            });
        }
    };
    if !(opts.amplitude.is_finite() && opts.amplitude > 0.0) {
        return Err(LinearError::Sweep(format!(
            "amplitude {} m is not finite and positive",
            opts.amplitude
        )));
    }
    let dt = scn.sim.dt;
    for &f in freqs {
        if !(f.is_finite() && f > 0.0) {
            return Err(LinearError::Frequency(f));
        }
        if f * dt * STEPS_PER_PERIOD > 1.0 {
            return Err(LinearError::Sweep(format!(
                "{f} Hz has fewer than {STEPS_PER_PERIOD} steps of dt = {dt} s per period: \
                 lower the frequency or dt"
            )));
        }
    }
    let names: Vec<String> = if outputs.is_empty() {
        CORNER_DERIVED.iter().map(|s| s.name.to_string()).collect()
    } else {
        outputs.iter().map(|s| s.to_string()).collect()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()
        .map_err(|e| LinearError::Sweep(format!("cannot start {} threads: {e}", opts.jobs)))?;
    let runs: Vec<_> = pool.install(|| {
        freqs
            .par_iter()
            .map(|&f| one(scn, f, &names, opts))
            .collect()
    });
    let mut response = vec![Vec::with_capacity(freqs.len()); names.len()];
    let mut channels = Vec::new();
    for (run, &f) in runs.into_iter().zip(freqs) {
        let (g, ch) = run?;
        let scale = if per_velocity {
            Complex::new(0.0, core::f64::consts::TAU * f).inv()
        } else {
            Complex::new(1.0, 0.0)
        };
        for (r, g) in response.iter_mut().zip(g) {
            r.push(g * scale);
        }
        channels = ch;
    }
    Ok(Frf {
        freqs: freqs.to_vec(),
        input: Channel {
            name: input.into(),
            unit: if per_velocity { "m/s" } else { "m" }.into(),
            doc: "road profile (sine sweep)".into(),
        },
        outputs: channels,
        response,
    })
}

/// One frequency: the scenario on the sine road, the fitted harmonics per metre of road height.
fn one(
    scn: &Scenario,
    f: f64,
    names: &[String],
    opts: &SweepOptions,
) -> Result<(Vec<Complex<f64>>, Vec<Channel>), LinearError> {
    let fail = |what: String| LinearError::SweepRun(format!("at {f} Hz: {what}"));
    let period = 1.0 / f;
    let settle = opts.settle.unwrap_or((5.0 * period).max(5.0));
    let cycles = (2.0 * f).ceil().max(4.0);
    let dt = scn.sim.dt;
    let steps = ((settle + cycles * period) / dt).ceil();
    let duration = steps * dt;
    let mut s = scn.clone();
    s.road = RoadSpec::Sine(Sine {
        amplitude: opts.amplitude,
        frequency: f,
        start: 0.0,
    });
    s.sim.duration = duration;
    let mut cfg = SimConfig::new(duration, dt)
        .and_then(|c| c.with_method(scn.config.method()))
        .map_err(|e| fail(e.to_string()))?;
    if let Some(rate) = scn.config.controller_rate() {
        cfg = cfg
            .with_controller_rate(rate)
            .map_err(|e| fail(e.to_string()))?;
    }
    s.config = cfg;
    let mut fit = Harmonic {
        w: core::f64::consts::TAU * f,
        from: duration - cycles * period - 0.5 * dt,
        names: names.to_vec(),
        fields: Vec::new(),
        normal: Matrix3::zeros(),
        rhs: vec![Vector3::zeros(); names.len()],
        missing: None,
        channels: Vec::new(),
    };
    let outcome = engine::run(&s, &mut [&mut fit], &mut Hooks::default());
    if let Some((name, allowed)) = fit.missing.take() {
        return Err(LinearError::UnknownOutput { name, allowed });
    }
    outcome.map_err(|e| fail(e.to_string()))?;
    let inv = fit
        .normal
        .try_inverse()
        .ok_or_else(|| fail("too few samples to fit the harmonic".into()))?;
    let g = fit
        .rhs
        .iter()
        .map(|r| {
            let abc = inv * r;
            Complex::new(abc[1], abc[0]) / opts.amplitude
        })
        .collect();
    Ok((g, fit.channels))
}
