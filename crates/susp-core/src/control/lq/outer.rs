//! The sampled LQ laws of the linear quarter car (`lqr`, `mpc`) as outer loops over an
//! actuator's force loop.
//!
//! The law is designed on the linear quarter car with an ideal force actuator (its
//! [`LqModel`](crate::control::LqModel) from the shared linearisation): its prediction model
//! holds the force F_k over each of its periods T. The actuator models measure the relative
//! state ξ, which the law maps to its state from rest on the road
//! ([`QuarterCar::rest_deviation`](crate::plant::QuarterCar::rest_deviation)). On the fast-valve plant ([`ForceActuatorQuarterCar`](crate::plant::ForceActuatorQuarterCar))
//! the demand is tracked by the feedback-linearising loop through the two-loop seam
//! ([`LqOuter`] is an [`OuterLoop`] of [`TwoLoop`](crate::control::two_loop::TwoLoop)); on the 6-state
//! hydraulic plant by the Alleyne–Hedrick sliding force-tracking law ([`ForceTracked`]).
//!
//! # Timing and the demand's rate
//!
//! The inner loop runs at the controller `rate`; the law runs every `every`-th inner sample
//! (period T = `every` / rate) and its force is held in between, exactly the zero-order hold its
//! model assumes. The demand's rate handed to the inner loop is therefore F_d' = 0: between law
//! samples the demand is constant, and at a sample it steps by at most Ḟ_max T (the MPC's hard
//! rate limit). With the fast-valve loop's error dynamics e' = −λ_t e the tracking error is then
//! bounded by the geometric series of those steps,
//!
//! ```text
//! |F − F_d| ≤ Ḟ_max T / (1 − e^(−λ_t T))
//! ```
//!
//! (inside the force saturation, with nominal parameters; `tests/mpc_inner.rs` checks it). A
//! ramp between samples (first-order hold) would lower the error but would no longer be the force
//! the law optimised.

use nalgebra::SVector;

use crate::SimError;
use crate::control::hydraulic::force_tracking::{self, ForceTracking, ForceTrackingParams};
use crate::control::two_loop::{Measured, OuterLoop};
use crate::control::{Context, Controller};
use crate::metrics::MetricSet;
use crate::plant::HydraulicSensors;
use crate::signal::SignalInfo;

/// A force law of the sampled linear quarter car, usable directly and as an outer loop.
pub trait LqLaw {
    /// The law's own log fields.
    const SIGNALS: &'static [SignalInfo];
    /// Log fields over the fast-valve loop: [`DEMAND_SIGNALS`](crate::control::two_loop::DEMAND_SIGNALS),
    /// then [`LqLaw::SIGNALS`] (a constant so that the concatenation happens at compile time).
    const TWO_LOOP_SIGNALS: &'static [SignalInfo];
    /// Log fields over the sliding force-tracking loop: [`TRACKING_SIGNALS`], then
    /// [`LqLaw::SIGNALS`].
    const TRACKING_SIGNALS: &'static [SignalInfo];

    /// The force to hold for one period, N, at time `t` (s) from the relative state
    /// ξ = (z_s − z_u, z_s', z_u − z_r, z_u') (m, m/s, m, m/s).
    fn force(&mut self, t: f64, xi: &SVector<f64, 4>) -> f64;

    /// Values of [`LqLaw::SIGNALS`].
    fn signal_values(&self, out: &mut [f64]);

    /// Warnings raised since the last call.
    fn drain_warnings(&mut self, _emit: &mut dyn FnMut(&str)) {}

    /// The law's own metrics.
    fn extra_metrics(&self, _out: &mut MetricSet) {}
}

/// `a` followed by `b` (N = a.len() + b.len(), checked at compile time where used in a const).
pub const fn concat<const N: usize>(a: &[SignalInfo], b: &[SignalInfo]) -> [SignalInfo; N] {
    assert!(a.len() + b.len() == N, "concat: N must be the total length");
    let mut out = [SignalInfo::new("", "", ""); N];
    let mut i = 0;
    while i < N {
        out[i] = if i < a.len() { a[i] } else { b[i - a.len()] };
        i += 1;
    }
    out
}

/// Log fields of the sliding force loop under an outer law: the demand, then the fields of
/// [`force_tracking::SIGNALS`] after its sky-hook force.
pub const TRACKING_SIGNALS: [SignalInfo; 4] = concat(
    &[SignalInfo::new(
        "f_d",
        "N",
        "desired force F_d of the outer law (held over its period)",
    )],
    force_tracking::SIGNALS.split_at(1).1,
);

/// A sampled LQ law evaluated every `every` inner-loop samples, its force held in between.
#[derive(Debug, Clone)]
pub struct LqOuter<L> {
    /// The law.
    pub law: L,
    every: u32,
    count: u32,
    force: f64,
}

impl<L: LqLaw> LqOuter<L> {
    /// `law` evaluated at every `every`-th call (≥ 1; the first call evaluates it).
    pub fn new(law: L, every: u32) -> Self {
        Self {
            law,
            every: every.max(1),
            count: 0,
            force: 0.0,
        }
    }

    /// The held force demand at inner sample time `t` (s) for the measurement `m`, N.
    pub fn force(&mut self, t: f64, m: &Measured) -> f64 {
        if self.count == 0 {
            let xi = SVector::from([
                m.travel,
                m.body_velocity,
                m.tyre_deflection,
                m.wheel_velocity,
            ]);
            self.force = self.law.force(t, &xi);
        }
        self.count = (self.count + 1) % self.every;
        self.force
    }
}

impl<L: LqLaw> OuterLoop for LqOuter<L> {
    const SIGNALS: &'static [SignalInfo] = L::TWO_LOOP_SIGNALS;

    fn demand(&mut self, t: f64, _dt: f64, m: &Measured) -> Result<(f64, f64), SimError> {
        // Held demand: zero rate (module docs).
        Ok((self.force(t, m), 0.0))
    }
    fn signal_values(&self, out: &mut [f64]) {
        self.law.signal_values(out);
    }
    fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
        self.law.drain_warnings(emit);
    }
    fn extra_metrics(&self, out: &mut MetricSet) {
        self.law.extra_metrics(out);
    }
}

/// A sampled LQ law whose held force demand the Alleyne–Hedrick sliding law tracks on the hydraulic
/// plant (fixed nominal α, β, γ; the valve law of its parameters).
#[derive(Debug, Clone)]
pub struct ForceTracked<L> {
    /// The outer law and its hold.
    pub outer: LqOuter<L>,
    tracking: ForceTracking,
}

impl<L: LqLaw> ForceTracked<L> {
    /// `outer` tracked by the sliding law with parameters `p` (its sky-hook gain is not used:
    /// the demand is the outer law's).
    pub fn new(outer: LqOuter<L>, p: ForceTrackingParams) -> Self {
        Self {
            outer,
            tracking: ForceTracking::new(p),
        }
    }
}

/// On any plant that measures the hydraulic actuator ([`HydraulicSensors`]).
impl<L: LqLaw, const N: usize, P: HydraulicSensors<N>> Controller<N, P> for ForceTracked<L> {
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<f64, SimError> {
        let hm = P::measure(cx.x, cx.y);
        let m = Measured::new(hm.state().as_slice(), cx.y, hm.actuator_force);
        let f_d = self.outer.force(cx.t, &m);
        self.tracking.measure_demand(&hm, f_d);
        let theta = self.tracking.p.hyd.coefficients(false);
        // Held demand: zero rate (module docs).
        Ok(self
            .tracking
            .command_demand(&hm, cx.dt, &theta, &theta, 0.0))
    }
    fn signals(&self) -> &'static [SignalInfo] {
        L::TRACKING_SIGNALS
    }
    fn signal_values(&self, out: &mut [f64]) {
        self.tracking.signal_values(out);
        self.outer
            .law
            .signal_values(&mut out[TRACKING_SIGNALS.len()..]);
    }
    fn desired_force(&self) -> Option<f64> {
        Some(self.tracking.last().f_des)
    }
    fn drain_warnings(&mut self, emit: &mut dyn FnMut(&str)) {
        self.outer.law.drain_warnings(emit);
    }
    fn extra_metrics(&self, out: &mut MetricSet) {
        self.outer.law.extra_metrics(out);
    }
}
