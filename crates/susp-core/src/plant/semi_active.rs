//! The semi-active damper seam: a controllable damper device in every strut of a model, in
//! place of the linear damper b_s.
//!
//! A semi-active damper can only dissipate: its force in the strut opposes the strut velocity
//! whatever the command (a controllable valve or a magnetorheological fluid changes how hard it
//! resists, never its direction). Its command (a coefficient in N s/m for a CDC damper
//! ([`super::cdc`]), a coil current in A for an MR damper) moves its internal states, and its
//! force follows from those states and the strut's motion:
//!
//! ```text
//! s_i' = g(s_i, r_i, r_i', u_i)          device states of corner i (lags, hysteresis)
//! D_i  = F(s_i, r_i, r_i')               strut force, extension positive: D_i r_i' ≥ 0
//! f_i  = −D_i                            the force on the body of the model's force input
//! ```
//!
//! with r_i = z_si − z_ui the strut travel and u_i the command. A device implements
//! [`DamperDevice`] (no_std, S states per corner, no allocation); [`SemiActive`] puts it at every
//! corner of any model with struts ([`Struts`]: the quarter car, the half and the full car),
//! whose own linear damper the engine removes first ([`Undamped`]), and integrates the device
//! states after the model's: M = N + S C. The force input of the model then carries the device
//! force, so every force metric (`actuator_force_*`, `actuator_work`) reads the damper's.
//!
//! An ideal force request maps to the device through its inverse model
//! ([`DamperDevice::command_for_force`]): the command whose force at the current strut motion is
//! nearest the request — the request itself when the device can give it, else the nearest end
//! of the device's range (a request against the strut velocity gets the softest setting).
//!
//! Adding a device (MR, Spencer et al. 1997): a file in `plant/` implementing [`DamperDevice`],
//! a [`super::strut_damper::SemiActiveDamper`] variant, its keys, and its state count in the engine's dispatch
//! (`engine/semi_active.rs`).

use nalgebra::SVector;

use super::corner::{CornerInput, CornerModel, CornerMotion, CornerParams};
use super::full_car::{self, FullCar, FullCarParams};
use super::half_car::{self, HalfCar, HalfCarParams};
use super::params::QuarterCarParams;
use super::quarter_car::{CAR_STATES, QuarterCar};
use super::{MAX_CORNERS, Outputs, Plant};
use crate::SimError;
use crate::signal::{InputVector, SignalInfo};

/// Most states a device keeps per corner.
pub const MAX_DEVICE_STATES: usize = 4;

/// Strut travel r = z_s − z_u (m) and velocity r' (m/s) of one corner, extension positive.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StrutMotion {
    /// Travel r, m.
    pub travel: f64,
    /// Velocity r', m/s.
    pub velocity: f64,
}

/// A semi-active damper device (module doc): its states per corner, their derivative, its
/// force, its command and the inverse model.
pub trait DamperDevice: Copy + core::fmt::Debug {
    /// States per corner, S ≤ [`MAX_DEVICE_STATES`].
    const STATES: usize;
    /// Names of the states of corners 1..4, corner-major (S × 4 entries).
    const STATE_NAMES: &'static [SignalInfo];
    /// Names of the commands of corners 1..4 (name, unit: "N s/m" for a coefficient, "A" for a
    /// current).
    const COMMANDS: &'static [SignalInfo; MAX_CORNERS];

    /// Command range (u_min, u_max) in the command's unit.
    fn command_range(&self) -> (f64, f64);

    /// The states at rest (written into `s`, S entries).
    fn rest(&self, s: &mut [f64]);

    /// State derivative s' at states `s`, strut motion `m` and command `u` (written into `ds`).
    fn derivative(&self, s: &[f64], m: StrutMotion, u: f64, ds: &mut [f64]);

    /// Strut force D, N, extension positive (it adds to the spring's k_s r); D r' ≥ 0.
    fn force(&self, s: &[f64], m: StrutMotion) -> f64;

    /// The damping coefficient the device gives now, N s/m (CDC: its lagged coefficient; a
    /// device with hysteresis: its equivalent D / r'), for the `damper_coefficient_mean` metric.
    fn coefficient(&self, s: &[f64], m: StrutMotion) -> f64;

    /// Inverse model: the command in the range whose force at strut motion `m` is nearest the
    /// requested strut force `force` (N, extension positive), in steady state.
    fn command_for_force(&self, force: f64, s: &[f64], m: StrutMotion) -> f64;

    /// The command for a requested coefficient `c`, N s/m (default: the force c r' through the
    /// inverse model).
    fn command_for_coefficient(&self, c: f64, s: &[f64], m: StrutMotion) -> f64 {
        self.command_for_force(c * m.velocity, s, m)
    }

    /// Largest |λ| of the device's own dynamics, rad/s (for the RK4 step check).
    fn fastest_mode(&self) -> f64;

    /// Checks the invariants of one corner's device states `s` (named `names`, S entries) at
    /// `time` (default: none beyond finiteness, which the model's check covers).
    fn check(&self, time: f64, s: &[f64], names: &'static [SignalInfo]) -> Result<(), SimError> {
        let _ = (time, s, names);
        Ok(())
    }
}

/// A model whose struts a semi-active damper can sit in: a corner model ([`CornerModel`]: its
/// strut motion per corner and the input applying a force at each) whose state names are known
/// at compile time.
pub trait Struts<const N: usize, const C: usize>: CornerModel<N, C> {
    /// The model's state names (N entries).
    const STATE_NAMES: &'static [SignalInfo];
}

impl Struts<4, 1> for QuarterCar {
    const STATE_NAMES: &'static [SignalInfo] = &CAR_STATES;
}

impl Struts<14, 4> for FullCar {
    const STATE_NAMES: &'static [SignalInfo] = &full_car::STATES;
}

impl Struts<8, 2> for HalfCar {
    const STATE_NAMES: &'static [SignalInfo] = &half_car::STATES;
}

/// Parameters whose struts lose their own damper (b_s = 0, no damper table): what the device
/// replaces.
pub trait Undamped {
    /// The same parameters without the strut dampers.
    fn undamped(self) -> Self;
}

impl Undamped for QuarterCarParams {
    fn undamped(mut self) -> Self {
        self.bs = 0.0;
        self.suspension.damper = None;
        self
    }
}

/// A multi-corner body's corner without its strut damper.
fn undamp(c: &mut CornerParams) {
    c.bs = 0.0;
    c.suspension.damper = None;
}

/// The multi-corner bodies: front and rear corners.
macro_rules! undamped_body {
    ($($t:ty),*) => {$(
        impl Undamped for $t {
            fn undamped(mut self) -> Self {
                undamp(&mut self.front);
                undamp(&mut self.rear);
                self
            }
        }
    )*};
}
undamped_body!(FullCarParams, HalfCarParams);

/// What a semi-active law measures at one corner: a body accelerometer over the strut, a wheel
/// accelerometer (both integrated for velocities) and a strut travel sensor, the usual sensor set
/// of production CDC systems.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StrutSensors {
    /// Body velocity over the strut z_s', m/s.
    pub body_velocity: f64,
    /// Body acceleration over the strut z_s'', m/s².
    pub body_accel: f64,
    /// Wheel velocity z_u', m/s.
    pub wheel_velocity: f64,
    /// Strut travel and velocity.
    pub strut: StrutMotion,
    /// Road height under the wheel z_r, m (z_u minus the tyre deflection: for laws on the full
    /// state, which the papers assume measured).
    pub road_height: f64,
}

/// What a damper law asks of one corner's device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DamperRequest {
    /// The softest setting (u_min).
    Min,
    /// The hardest setting (u_max).
    Max,
    /// A damping coefficient, N s/m (clipped to what the device gives).
    Coefficient(f64),
    /// A strut force, N, extension positive (through the inverse model).
    Force(f64),
}

/// Semi-active status of every corner, for the metrics.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SemiActiveOutputs {
    /// Damping coefficient of each corner's device, N s/m ([`DamperDevice::coefficient`]).
    pub coefficient: [f64; MAX_CORNERS],
    /// Each corner's command as a fraction of its range, (u − u_min) / (u_max − u_min) ∈ [0, 1].
    pub level: [f64; MAX_CORNERS],
}

/// A model with struts `P` (N states, C corners) with the device `D` in every strut; as a
/// [`Plant<M>`] it has M = N + S C states (S = `D::STATES`), the inputs are the C device
/// commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SemiActive<P, D, const N: usize, const C: usize, const M: usize> {
    /// The model, without its own strut dampers ([`Undamped`]).
    pub plant: P,
    /// The device of every strut.
    pub device: D,
}

impl<P, D, const N: usize, const C: usize, const M: usize> SemiActive<P, D, N, C, M>
where
    P: Struts<N, C>,
    D: DamperDevice,
    [f64; C]: InputVector,
{
    /// The model's and the devices' state names.
    const NAMES: [SignalInfo; M] = {
        assert!(M == N + D::STATES * C, "M is N + S C");
        assert!(C <= MAX_CORNERS && D::STATES <= MAX_DEVICE_STATES);
        let mut out = [SignalInfo::new("", "", ""); M];
        let mut i = 0;
        while i < M {
            out[i] = if i < N {
                P::STATE_NAMES[i]
            } else {
                D::STATE_NAMES[i - N]
            };
            i += 1;
        }
        out
    };

    /// `plant` (already [`Undamped`]) with `device` in every strut.
    pub fn new(plant: P, device: D) -> Self {
        Self { plant, device }
    }

    /// The model's own states of `x`.
    #[inline(always)]
    pub fn model_state(x: &SVector<f64, M>) -> SVector<f64, N> {
        SVector::<f64, N>::from_fn(|i, _| x[i])
    }

    /// The device states of corner `i` in `x`.
    #[inline(always)]
    fn device_states(x: &SVector<f64, M>, i: usize) -> &[f64] {
        let o = N + i * D::STATES;
        &x.as_slice()[o..o + D::STATES]
    }

    /// Strut motion of every corner.
    #[inline(always)]
    fn motions(&self, inner: &SVector<f64, N>) -> (CornerMotion<C>, [StrutMotion; C]) {
        let m = self.plant.motion(inner);
        let s = core::array::from_fn(|i| StrutMotion {
            travel: m.zs[i] - m.zu[i],
            velocity: m.vs[i] - m.vu[i],
        });
        (m, s)
    }

    /// The force on the body at each corner, −D_i, N.
    #[inline(always)]
    fn body_forces(&self, x: &SVector<f64, M>, s: &[StrutMotion; C]) -> [f64; C] {
        core::array::from_fn(|i| -self.device.force(Self::device_states(x, i), s[i]))
    }

    /// The command of corner `i` for `request` at state `x`.
    pub fn command(&self, x: &SVector<f64, M>, i: usize, request: DamperRequest) -> f64 {
        let (_, s) = self.motions(&Self::model_state(x));
        let ds = Self::device_states(x, i);
        let (lo, hi) = self.device.command_range();
        match request {
            DamperRequest::Min => lo,
            DamperRequest::Max => hi,
            DamperRequest::Coefficient(c) => self.device.command_for_coefficient(c, ds, s[i]),
            DamperRequest::Force(f) => self.device.command_for_force(f, ds, s[i]),
        }
    }

    /// What the laws measure at every corner (the body acceleration over each strut is the
    /// time derivative of its velocity along the motion, a central difference of the model's
    /// corner kinematics over ±h of the state derivative: exact for the quarter car's linear
    /// kinematics, O(h²) for the angles of the multi-corner bodies).
    pub fn sense(&self, x: &SVector<f64, M>, road: &P::Road) -> [StrutSensors; C] {
        const H: f64 = 1e-4;
        let inner = Self::model_state(x);
        let (m, s) = self.motions(&inner);
        let f = P::Input::from_corners(self.body_forces(x, &s));
        let dx = self.plant.derivative(&inner, &f, road);
        let y = self.plant.outputs(&inner, &f, road);
        let ahead = self.plant.motion(&(inner + dx * H));
        let behind = self.plant.motion(&(inner - dx * H));
        core::array::from_fn(|i| StrutSensors {
            body_velocity: m.vs[i],
            body_accel: (ahead.vs[i] - behind.vs[i]) / (2.0 * H),
            wheel_velocity: m.vu[i],
            strut: s[i],
            road_height: m.zu[i] - y.corners[i].tyre_deflection,
        })
    }
}

impl<P, D, const N: usize, const C: usize, const M: usize> Plant<M> for SemiActive<P, D, N, C, M>
where
    P: Struts<N, C>,
    D: DamperDevice,
    [f64; C]: InputVector,
{
    type Input = [f64; C];
    type Road = P::Road;

    fn states(&self) -> &'static [SignalInfo; M] {
        &Self::NAMES
    }

    fn inputs(&self) -> &'static [SignalInfo] {
        &D::COMMANDS[..C]
    }

    #[inline]
    fn derivative(&self, x: &SVector<f64, M>, u: &[f64; C], road: &P::Road) -> SVector<f64, M> {
        let inner = Self::model_state(x);
        let (_, s) = self.motions(&inner);
        let f = self.body_forces(x, &s);
        let dm = self
            .plant
            .derivative(&inner, &P::Input::from_corners(f), road);
        let mut out = SVector::<f64, M>::zeros();
        out.as_mut_slice()[..N].copy_from_slice(dm.as_slice());
        for i in 0..C {
            let o = N + i * D::STATES;
            let ds = &mut out.as_mut_slice()[o..o + D::STATES];
            self.device
                .derivative(Self::device_states(x, i), s[i], u[i], ds);
        }
        out
    }

    fn outputs(&self, x: &SVector<f64, M>, u: &[f64; C], road: &P::Road) -> Outputs {
        let inner = Self::model_state(x);
        let (_, s) = self.motions(&inner);
        let mut y = self.plant.outputs(
            &inner,
            &P::Input::from_corners(self.body_forces(x, &s)),
            road,
        );
        let (lo, hi) = self.device.command_range();
        let mut sa = SemiActiveOutputs::default();
        for i in 0..C {
            sa.coefficient[i] = self.device.coefficient(Self::device_states(x, i), s[i]);
            sa.level[i] = ((u[i] - lo) / (hi - lo)).clamp(0.0, 1.0);
        }
        y.semi_active = Some(sa);
        y
    }

    /// The device force is a function of the states, not of the command.
    fn input_feedthrough(&self) -> bool {
        false
    }

    /// The model's equilibrium (the damper carries no static load) with the devices at rest.
    fn equilibrium(&self, road: &P::Road) -> SVector<f64, M> {
        let inner = self.plant.equilibrium(road);
        let mut x = SVector::<f64, M>::zeros();
        x.as_mut_slice()[..N].copy_from_slice(inner.as_slice());
        for i in 0..C {
            let o = N + i * D::STATES;
            self.device.rest(&mut x.as_mut_slice()[o..o + D::STATES]);
        }
        x
    }

    super::forward_derived!();

    fn check(&self, time: f64, x: &SVector<f64, M>) -> Result<(), SimError> {
        super::check_finite(time, x, self.states())?;
        for i in 0..C {
            let names = &D::STATE_NAMES[i * D::STATES..(i + 1) * D::STATES];
            self.device.check(time, Self::device_states(x, i), names)?;
        }
        self.plant.check(time, &Self::model_state(x))
    }
}
