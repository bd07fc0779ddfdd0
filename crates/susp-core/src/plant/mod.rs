//! Plant models: the vehicle and its actuator as a first-order ODE x' = f(x, u, road).
//!
//! Sign conventions (those of the papers reproduced here): heights up positive from static equilibrium;
//! suspension travel = z_s − z_u (positive in extension); tyre deflection = z_u − z_r
//! (negative when the tyre is compressed); actuator force F acts up on the body and down on
//! the wheel.

use nalgebra::SVector;

use crate::SimError;
use crate::signal::{InputVector, SignalInfo};

pub mod cdc;
pub mod corner;
pub mod corner_actuator;
pub mod damper;
pub mod force_actuator;
pub mod full_car;
pub mod half_car;
pub mod hydraulic;
pub mod kernel;
pub mod measurement;
pub mod mr_damper;
pub mod params;
pub mod quarter_car;
pub mod semi_active;
pub mod stops;
pub mod strut_damper;
pub mod suspension;
pub mod tyre;
pub mod valve;
pub mod wheels;

pub use cdc::Cdc;
pub use corner::{CornerInput, CornerModel, CornerParams, LinearTyre, MultiCorner};
pub use corner_actuator::{Actuated, CornerActuator};
pub use damper::DamperTable;
pub use force_actuator::ForceActuatorQuarterCar;
pub use full_car::{FullCar, FullCarParams};
pub use half_car::{HalfCar, HalfCarParams};
pub use hydraulic::HydraulicQuarterCar;
pub use kernel::{AsIs, Kernel, KernelUser};
pub use measurement::{HydraulicMeasurement, HydraulicSensors};
pub use mr_damper::{MrDamper, MrState};
pub use params::{HydraulicParams, QuarterCarParams};
pub use quarter_car::QuarterCar;
pub use semi_active::{DamperDevice, SemiActive};
pub use stops::Stops;
pub use strut_damper::SemiActiveDamper;
pub use suspension::Suspension;
pub use tyre::TyreContact;
pub use valve::Valve;
pub use wheels::Wheels;

/// Road height and vertical velocity under one wheel.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RoadSample {
    /// Height z_r, m.
    pub height: f64,
    /// Vertical velocity z_r', m/s.
    pub velocity: f64,
}

/// Most corners a plant can have (full car).
pub const MAX_CORNERS: usize = 4;

/// What the metrics and controllers read at one suspension corner.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CornerOutputs {
    /// Suspension travel z_s − z_u, m.
    pub susp_travel: f64,
    /// Suspension velocity z_s' − z_u', m/s.
    pub susp_velocity: f64,
    /// Tyre deflection z_u − z_r, m.
    pub tyre_deflection: f64,
    /// Dynamic tyre force k_t (z_u − z_r) + b_t (z_u' − z_r'), N (static load excluded).
    pub tyre_force: f64,
    /// Static tyre load at this corner, N.
    pub static_load: f64,
    /// Actuator force on the body at this corner, N.
    pub actuator_force: f64,
    /// Bump/rebound stop force in the strut, N (0: no stop engaged).
    pub stop_force: f64,
    /// Wheel (unsprung) acceleration z_u'', m/s²: what a wheel accelerometer measures.
    pub wheel_accel: f64,
}

impl CornerOutputs {
    /// Total tyre load on the road N = W − F_t, N: the static load plus the dynamic compression
    /// force (`plant/tyre.rs`); 0 while a unilateral tyre is in flight, negative only for a
    /// bilateral tyre that pulls the wheel down.
    #[inline(always)]
    pub fn tyre_load(&self) -> f64 {
        self.static_load - self.tyre_force
    }
}

/// Body and corner outputs of a plant at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs {
    /// Sprung-mass (body heave) acceleration z_s'', m/s².
    pub sprung_accel: f64,
    /// Sprung-mass velocity z_s', m/s.
    pub sprung_velocity: f64,
    /// Body pitch acceleration, rad/s² (0 for a quarter car).
    pub pitch_accel: f64,
    /// Body roll acceleration, rad/s² (0 for a quarter and a half car).
    pub roll_accel: f64,
    /// Corners in use: 1 (quarter car) to [`MAX_CORNERS`].
    pub n_corners: usize,
    /// Per-corner outputs; entries past `n_corners` are zero.
    pub corners: [CornerOutputs; MAX_CORNERS],
    /// Limits of a hydraulic actuator's valve at this instant (None: no valve).
    pub valve: Option<valve::ValveOutputs>,
    /// Coefficient and command level of a semi-active damper at each corner (None: none).
    pub semi_active: Option<semi_active::SemiActiveOutputs>,
}

impl Outputs {
    /// The corners in use.
    pub fn corners(&self) -> &[CornerOutputs] {
        &self.corners[..self.n_corners]
    }
}

/// A vehicle model with `N` states.
///
/// Implementations are plain data (parameters) and pure functions, so one plant can be shared by
/// many runs and compiled without `std`. A body of mass m (kg) on a spring k (N/m) and damper b
/// (N s/m) standing on the road, with a force F (N) on the body — x = (z_s, z_s'):
///
/// ```
/// use nalgebra::SVector;
/// use susp_core::control::Passive;
/// use susp_core::engine::{Hooks, SimConfig, simulate};
/// use susp_core::plant::{CornerOutputs, Outputs, Plant, RoadSample};
/// use susp_core::road::{Bump, Road};
/// use susp_core::signal::SignalInfo;
///
/// struct Body { m: f64, k: f64, b: f64 }
///
/// const STATES: [SignalInfo; 2] = [
///     SignalInfo::new("z_s", "m", "body height"),
///     SignalInfo::new("z_s_dot", "m/s", "body velocity"),
/// ];
/// const INPUTS: [SignalInfo; 1] = [SignalInfo::new("force", "N", "force on the body")];
///
/// impl Plant<2> for Body {
///     type Input = f64;
///     type Road = RoadSample;
///     fn states(&self) -> &'static [SignalInfo; 2] { &STATES }
///     fn inputs(&self) -> &'static [SignalInfo] { &INPUTS }
///     fn derivative(&self, x: &SVector<f64, 2>, f: &f64, r: &RoadSample) -> SVector<f64, 2> {
///         let spring = self.k * (r.height - x[0]) + self.b * (r.velocity - x[1]);
///         SVector::<f64, 2>::new(x[1], (spring + f) / self.m)
///     }
///     fn outputs(&self, x: &SVector<f64, 2>, f: &f64, r: &RoadSample) -> Outputs {
///         let mut corners = [CornerOutputs::default(); 4];
///         corners[0].susp_travel = x[0] - r.height;
///         corners[0].susp_velocity = x[1] - r.velocity;
///         corners[0].actuator_force = *f;
///         let accel = self.derivative(x, f, r)[1];
///         Outputs { sprung_accel: accel, sprung_velocity: x[1], n_corners: 1, corners, ..Outputs::default() }
///     }
///     fn input_feedthrough(&self) -> bool { true }
///     fn equilibrium(&self, r: &RoadSample) -> SVector<f64, 2> {
///         SVector::<f64, 2>::new(r.height, 0.0)
///     }
/// }
///
/// // A 1 Hz, lightly damped body over a 2 cm bump: its travel stays within twice the bump.
/// let body = Body { m: 250.0, k: 250.0 * (2.0 * std::f64::consts::PI).powi(2), b: 100.0 };
/// let mut road = Bump { height: 0.02, duration: 0.2, start: 0.1 };
/// let cfg = SimConfig::new(2.0, 1e-3)?;
/// let m = simulate(&cfg, &body, &mut Passive, |t| road.sample(t), &mut [], &mut Hooks::default())?;
/// let peak = m.get("susp_travel_peak").map_or(0.0, |v| v.as_f64());
/// assert!(peak > 0.0 && peak < 0.04, "{peak}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Plant<const N: usize> {
    /// What the controller commands (a force in N, a valve command in m, one per corner, …).
    type Input: InputVector;
    /// Road input: one [`RoadSample`] for a quarter car, one per wheel for multi-corner models.
    type Road: Copy + Default;

    /// Names, units and meaning of the states, in state-vector order.
    fn states(&self) -> &'static [SignalInfo; N];
    /// Names and units of the input components.
    fn inputs(&self) -> &'static [SignalInfo];

    /// State derivative x' = f(x, u, road).
    fn derivative(
        &self,
        x: &SVector<f64, N>,
        u: &Self::Input,
        road: &Self::Road,
    ) -> SVector<f64, N>;

    /// Outputs at state `x` under input `u` (cheap: no square roots or trig).
    fn outputs(&self, x: &SVector<f64, N>, u: &Self::Input, road: &Self::Road) -> Outputs;

    /// [`Plant::derivative`] and [`Plant::outputs`] at the same point, each bit for bit what
    /// its own method gives. The RK4 loop needs both at every grid point (the first stage and
    /// the metrics' sample), and a model whose outputs are by-products of its derivative (the
    /// accelerations, the strut and tyre forces) overrides this to compute them once.
    #[inline(always)]
    fn derivative_outputs(
        &self,
        x: &SVector<f64, N>,
        u: &Self::Input,
        road: &Self::Road,
    ) -> (SVector<f64, N>, Outputs) {
        (self.derivative(x, u, road), self.outputs(x, u, road))
    }

    /// Runs `user` with a [`Kernel`] for each of `plants` (plants of one model that differ
    /// only in their parameters): by default the plants' own methods ([`AsIs`]); a model with
    /// optional nonlinear elements overrides this to hand over an evaluation without the
    /// elements that every plant has switched off (`plant/kernel.rs`).
    fn with_kernels<U: KernelUser<N, Self, L>, const L: usize>(
        plants: [&Self; L],
        user: U,
    ) -> U::Output
    where
        Self: Sized,
    {
        user.run(plants.map(AsIs))
    }

    /// Whether `outputs` depends on the input directly (an ideal force does, a valve command
    /// reaches the body only through the pressure state).
    fn input_feedthrough(&self) -> bool;

    /// Static equilibrium for the road under the wheels at the start.
    fn equilibrium(&self, road: &Self::Road) -> SVector<f64, N>;

    /// Logged outputs after the states (default: one corner's body acceleration, travel, tyre
    /// deflection and actuator force; multi-corner models list theirs per corner).
    fn derived(&self) -> &'static [SignalInfo] {
        &CORNER_DERIVED
    }

    /// Values of [`Plant::derived`] written into `out` (same length).
    fn derived_values(&self, y: &Outputs, out: &mut [f64]) {
        let c = &y.corners[0];
        out.copy_from_slice(&[
            y.sprung_accel,
            c.susp_travel,
            c.tyre_deflection,
            c.actuator_force,
        ]);
    }

    /// Checks that `x` is finite and inside the model's physical invariants.
    fn check(&self, time: f64, x: &SVector<f64, N>) -> Result<(), SimError> {
        check_finite(time, x, self.states())
    }
}

/// The logged outputs of a wrapper's model `self.plant`, forwarded (the `Plant` methods
/// `derived` and `derived_values` of [`Actuated`] and [`SemiActive`]).
macro_rules! forward_derived {
    () => {
        fn derived(&self) -> &'static [SignalInfo] {
            self.plant.derived()
        }
        fn derived_values(&self, y: &Outputs, out: &mut [f64]) {
            self.plant.derived_values(y, out);
        }
    };
}
pub(crate) use forward_derived;

/// Derived log fields of a single-corner plant.
pub const CORNER_DERIVED: [SignalInfo; 4] = [
    SignalInfo::new("sprung_accel", "m/s^2", "body acceleration z_s''"),
    SignalInfo::new("susp_travel", "m", "suspension travel z_s − z_u"),
    SignalInfo::new("tyre_deflection", "m", "tyre deflection z_u − z_r"),
    SignalInfo::new("actuator_force", "N", "actuator force on the body"),
];

/// Error for the first non-finite state of `x`.
#[inline]
pub fn check_finite<const N: usize>(
    time: f64,
    x: &SVector<f64, N>,
    states: &[SignalInfo; N],
) -> Result<(), SimError> {
    // One test for the common case (this runs after every step): a sum of finite numbers is
    // finite unless it overflows, and then the search below finds nothing and passes it.
    if x.iter().sum::<f64>().is_finite() {
        return Ok(());
    }
    for (i, v) in x.iter().enumerate() {
        if !v.is_finite() {
            return Err(SimError::NonFinite {
                time,
                state: states[i].name,
                value: *v,
            });
        }
    }
    Ok(())
}
