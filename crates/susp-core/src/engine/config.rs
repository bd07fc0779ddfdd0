//! What one run needs besides its plant, law and road: the time grid, the integrator, the
//! controller and log rates, and what the metrics measure. A scenario builds one while it is
//! validated ([`crate::scenario::Scenario::config`]); a Rust user builds one directly, without
//! TOML.

use crate::integrate::Method;
use crate::metrics::MetricConfig;

/// Most grid steps a run may take (≈ 10 min of RK4 on the hydraulic car).
pub const MAX_STEPS: f64 = 1e10;

/// Why a [`SimConfig`] was refused: the setting and the reason, with the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{setting}: {message}")]
pub struct ConfigError {
    /// The setting (`dt`, `duration`, `controller_rate`, …).
    pub setting: &'static str,
    /// What is wrong and what is allowed.
    pub message: String,
}

fn refuse(setting: &'static str, message: String) -> ConfigError {
    ConfigError { setting, message }
}

/// The time grid t_k = k dt (k = 0 … steps), the integrator between grid points, the controller
/// and log rates, and the metrics' window and travel limit of one run. Every value is checked
/// when it is set, so [`crate::engine::simulate`] can trust it.
///
/// ```
/// use susp_core::engine::SimConfig;
/// use susp_core::integrate::Method;
///
/// let cfg = SimConfig::new(10.0, 1e-3)?          // 10 s at dt = 1 ms
///     .with_method(Method::Rk4)?
///     .with_controller_rate(200.0)?              // Hz, zero-order hold in between
///     .with_log_rate(100.0)?                     // Hz
///     .with_window(5.0, 10.0)?                   // s: metrics of the steady state
///     .with_travel_limit(0.08)?;                 // m
/// assert_eq!(cfg.steps(), 10_000);
/// assert_eq!(cfg.controller_every(), 5);
/// # Ok::<(), susp_core::engine::ConfigError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    duration: f64,
    dt: f64,
    steps: u64,
    method: Method,
    controller_rate: Option<f64>,
    log_rate: f64,
    window: (f64, f64),
    travel_limit: Option<f64>,
    warnings: Vec<String>,
}

impl SimConfig {
    /// A run of `duration` seconds on the grid `dt` (s), with RK4, the controller updated at
    /// every grid point, every grid point logged, metrics over the whole run and no travel
    /// limit. `duration` must be a whole number of steps (to 1e-6 of a step), at most
    /// [`MAX_STEPS`] of them.
    pub fn new(duration: f64, dt: f64) -> Result<Self, ConfigError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(refuse("dt", format!("dt = {dt} s must be finite and > 0")));
        }
        if !(duration.is_finite() && duration >= dt) {
            return Err(refuse(
                "duration",
                format!("duration = {duration} s must be finite and at least dt = {dt} s"),
            ));
        }
        let steps = duration / dt;
        if steps > MAX_STEPS {
            return Err(refuse(
                "dt",
                format!(
                    "dt = {dt} s gives {steps:.3e} steps over duration = {duration} s; at most {MAX_STEPS:.0e} are allowed"
                ),
            ));
        }
        if (steps - steps.round()).abs() > 1e-6 * steps.max(1.0) {
            return Err(refuse(
                "duration",
                format!(
                    "duration = {duration} s is not a whole number of steps dt = {dt} s ({steps:.4} steps)"
                ),
            ));
        }
        Ok(Self {
            duration,
            dt,
            steps: steps.round() as u64,
            method: Method::Rk4,
            controller_rate: None,
            log_rate: 1.0 / dt,
            window: (0.0, f64::INFINITY),
            travel_limit: None,
            warnings: Vec::new(),
        })
    }

    /// The integrator; Dormand–Prince tolerances must be finite and > 0.
    pub fn with_method(mut self, method: Method) -> Result<Self, ConfigError> {
        if let Method::Dopri5 { rtol, atol } = method {
            for (name, v) in [("rtol", rtol), ("atol", atol)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(refuse(
                        "method",
                        format!("{name} = {v} must be finite and > 0"),
                    ));
                }
            }
        }
        self.method = method;
        Ok(self)
    }

    /// Controller sample rate, Hz: 1/(rate dt) must be a whole number ≥ 1 of grid steps. The
    /// command is held between samples. Without a rate the controller runs at every grid point
    /// (and an open-loop function of time is evaluated inside the integrator).
    pub fn with_controller_rate(mut self, rate: f64) -> Result<Self, ConfigError> {
        self.check_multiple("controller_rate", rate)?;
        self.controller_rate = Some(rate);
        Ok(self)
    }

    /// Log rate, Hz: 1/(rate dt) must be a whole number ≥ 1 of grid steps.
    pub fn with_log_rate(mut self, rate: f64) -> Result<Self, ConfigError> {
        self.check_multiple("log_rate", rate)?;
        self.log_rate = rate;
        Ok(self)
    }

    /// The metrics' window [t0, t1], s, inside [0, duration].
    pub fn with_window(mut self, t0: f64, t1: f64) -> Result<Self, ConfigError> {
        let duration = self.duration();
        if !(t0 >= 0.0 && t0 < t1 && t1 <= duration + 1e-12) {
            return Err(refuse(
                "window",
                format!("window [{t0}, {t1}] s must satisfy 0 ≤ t0 < t1 ≤ duration = {duration} s"),
            ));
        }
        self.window = (t0, t1);
        Ok(self)
    }

    /// Suspension travel limit, m (> 0): `travel_limit_exceeded` is reported.
    pub fn with_travel_limit(mut self, limit: f64) -> Result<Self, ConfigError> {
        if !(limit.is_finite() && limit > 0.0) {
            return Err(refuse(
                "travel_limit",
                format!("travel limit {limit} m must be finite and > 0"),
            ));
        }
        self.travel_limit = Some(limit);
        Ok(self)
    }

    /// A warning every recorder gets at t = 0, before the first sample (e.g. a step too coarse
    /// for accuracy): a log says what its run was warned about.
    pub fn with_warning(mut self, message: impl Into<String>) -> Self {
        self.warnings.push(message.into());
        self
    }

    fn check_multiple(&self, setting: &'static str, rate: f64) -> Result<(), ConfigError> {
        let ratio = 1.0 / (rate * self.dt);
        if !(rate.is_finite() && rate > 0.0)
            || ratio < 1.0 - 1e-9
            || (ratio - ratio.round()).abs() > 1e-6 * ratio
        {
            return Err(refuse(
                setting,
                format!(
                    "{rate} Hz is not the grid rate 1/dt = {} Hz divided by a whole number",
                    1.0 / self.dt
                ),
            ));
        }
        Ok(())
    }

    /// Grid step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Number of grid steps.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Simulated time, s (steps·dt to 1e-6 of a step).
    pub fn duration(&self) -> f64 {
        self.duration
    }
    /// The integrator.
    pub fn method(&self) -> Method {
        self.method
    }
    /// Controller sample rate, Hz (None: every grid point).
    pub fn controller_rate(&self) -> Option<f64> {
        self.controller_rate
    }
    /// Grid steps between two controller updates.
    pub fn controller_every(&self) -> u64 {
        self.controller_rate
            .map_or(1, |r| (1.0 / (r * self.dt)).round().max(1.0) as u64)
    }
    /// Log rate, Hz.
    pub fn log_rate(&self) -> f64 {
        self.log_rate
    }
    /// Grid steps between two logged samples.
    pub fn log_every(&self) -> u64 {
        (1.0 / (self.log_rate * self.dt)).round().max(1.0) as u64
    }
    /// The warnings written at t = 0.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// What the metric accumulator measures.
    pub fn metrics(&self) -> MetricConfig {
        MetricConfig {
            dt: self.dt,
            window: self.window,
            travel_limit: self.travel_limit,
        }
    }
}
