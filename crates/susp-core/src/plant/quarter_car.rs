//! Linear 2-DOF quarter car with an ideal actuator force (a lagging or saturating actuator is
//! the [`super::Actuated`] wrapper around it, as on the half and full car).
//!
//! ```text
//! m_s z_s'' = −k_s (z_s − z_u) − b_s (z_s' − z_u') + F
//! m_u z_u'' =  k_s (z_s − z_u) + b_s (z_s' − z_u') − k_t (z_u − z_r) − b_t (z_u' − z_r') − F
//! ```
//!
//! States x = (z_s, z_s', z_u, z_u') in m and m/s; input F in N (up on the body, down on the
//! wheel). Source: the common model of Hashemipour et al. 2014 and Alleyne & Hedrick.
//!
//! It is the one-corner model ([`CornerModel`]`<4, 1>`): its mechanics are the corner of
//! `plant/corner.rs` ([`corner_force`] with the tyre damped by b_t), the body the sprung mass,
//! so every corner law (sky-hook) runs on it as on the half and full car.

use nalgebra::SVector;

use super::corner::{
    CornerForce, CornerModel, CornerMotion, CornerParams, CornerPoint, DampedTyre, LinearTyre,
    corner_force, corner_output,
};
use super::corner_actuator::with_force_states;
use super::kernel::{Kernel, KernelUser};
use super::{CornerOutputs, MAX_CORNERS, Outputs, Plant, QuarterCarParams, RoadSample};
use crate::GRAVITY;
use crate::signal::SignalInfo;

/// The linear quarter car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCar {
    /// Parameters.
    pub p: QuarterCarParams,
}

/// State names of the quarter car (shared by the hydraulic plant's first four states).
pub const CAR_STATES: [SignalInfo; 4] = [
    SignalInfo::new("z_s", "m", "sprung-mass height from equilibrium"),
    SignalInfo::new("z_s_dot", "m/s", "sprung-mass velocity"),
    SignalInfo::new("z_u", "m", "unsprung-mass height from equilibrium"),
    SignalInfo::new("z_u_dot", "m/s", "unsprung-mass velocity"),
];

/// [`CAR_STATES`] and the lag state of a lagging corner actuator (`plant/corner_actuator.rs`).
static STATES_WITH_FORCES: [SignalInfo; 5] = with_force_states(&CAR_STATES);

pub(crate) const FORCE_INPUT: [SignalInfo; 1] = [SignalInfo::new(
    "force",
    "N",
    "actuator force, up on the body and down on the wheel",
)];

impl QuarterCarParams {
    /// The car's one suspension corner (its tyre damping b_t stays with the quarter car's
    /// [`DampedTyre`]).
    #[inline(always)]
    pub fn corner(&self) -> CornerParams {
        CornerParams {
            mu: self.mu,
            ks: self.ks,
            bs: self.bs,
            kt: self.kt,
            suspension: self.suspension,
        }
    }
}

/// The corner point of the state x = (z_s, z_s', z_u, z_u').
#[inline(always)]
fn point(x: &[f64]) -> CornerPoint {
    CornerPoint {
        zs: x[0],
        vs: x[1],
        zu: x[2],
        vu: x[3],
    }
}

/// Static tyre load of the quarter car, (m_s + m_u) g, N.
#[inline(always)]
fn static_load(p: &QuarterCarParams) -> f64 {
    (p.ms + p.mu) * GRAVITY
}

/// The forces of the car's corner ([`corner_force`], the multi-corner models' corner with the
/// tyre damped by b_t).
#[inline(always)]
fn force_of<const LINEAR: bool>(
    p: &QuarterCarParams,
    x: &[f64],
    f: f64,
    road: &RoadSample,
) -> CornerForce {
    corner_force::<LINEAR, _>(
        &p.corner(),
        DampedTyre(p.bt),
        &point(x),
        f,
        road,
        static_load(p),
    )
}

/// Sprung and unsprung accelerations of the 2-DOF mechanics under actuator force `f`, m/s².
#[inline(always)]
pub(crate) fn car_accels(p: &QuarterCarParams, x: &[f64], f: f64, road: &RoadSample) -> (f64, f64) {
    car_accels_of::<false>(p, x, f, road)
}

/// [`car_accels`]; with `LINEAR` for a strut that is only its spring and damper
/// ([`super::Suspension::linear_strut`]), the same values without the absent elements' tests.
#[inline(always)]
pub(crate) fn car_accels_of<const LINEAR: bool>(
    p: &QuarterCarParams,
    x: &[f64],
    f: f64,
    road: &RoadSample,
) -> (f64, f64) {
    let c = force_of::<LINEAR>(p, x, f, road);
    (c.body / p.ms, c.wheel_accel)
}

/// Outputs of one quarter-car corner.
#[inline(always)]
pub(crate) fn car_outputs(p: &QuarterCarParams, x: &[f64], f: f64, road: &RoadSample) -> Outputs {
    car_outputs_of::<false>(p, x, f, road)
}

/// [`car_outputs`]; `LINEAR` as in [`car_accels_of`].
#[inline(always)]
pub(crate) fn car_outputs_of<const LINEAR: bool>(
    p: &QuarterCarParams,
    x: &[f64],
    f: f64,
    road: &RoadSample,
) -> Outputs {
    let c = force_of::<LINEAR>(p, x, f, road);
    let mut corners = [CornerOutputs::default(); MAX_CORNERS];
    corners[0] = corner_output::<LINEAR>(&p.corner(), &point(x), &c, f, road, static_load(p));
    Outputs {
        sprung_accel: c.body / p.ms,
        sprung_velocity: x[1],
        pitch_accel: 0.0,
        roll_accel: 0.0,
        n_corners: 1,
        corners,
        valve: None,
        semi_active: None,
    }
}

/// The linear quarter car's kernel (`plant/kernel.rs`): with `LINEAR` (a strut of spring and
/// damper alone, [`super::Suspension::linear_strut`]) without the stop and damper-table tests;
/// either way the grid point's first stage and outputs in one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct QuarterCarKernel<'a, const LINEAR: bool>(&'a QuarterCar);

impl<const LINEAR: bool> Kernel<4, QuarterCar> for QuarterCarKernel<'_, LINEAR> {
    #[inline(always)]
    fn derivative(&self, x: &SVector<f64, 4>, u: &f64, road: &RoadSample) -> SVector<f64, 4> {
        let (a_s, a_u) = car_accels_of::<LINEAR>(&self.0.p, x.as_slice(), *u, road);
        SVector::from([x[1], a_s, x[3], a_u])
    }
    // The outputs' accelerations are `car_accels`' (the same expression on the same values).
    #[inline(always)]
    fn derivative_outputs(
        &self,
        x: &SVector<f64, 4>,
        u: &f64,
        road: &RoadSample,
    ) -> (SVector<f64, 4>, Outputs) {
        let y = car_outputs_of::<LINEAR>(&self.0.p, x.as_slice(), *u, road);
        let dx = SVector::from([x[1], y.sprung_accel, x[3], y.corners[0].wheel_accel]);
        (dx, y)
    }
}

impl Plant<4> for QuarterCar {
    type Input = f64;
    type Road = RoadSample;

    fn states(&self) -> &'static [SignalInfo; 4] {
        &CAR_STATES
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        &FORCE_INPUT
    }

    #[inline]
    fn derivative(&self, x: &SVector<f64, 4>, u: &f64, road: &RoadSample) -> SVector<f64, 4> {
        let (a_s, a_u) = car_accels(&self.p, x.as_slice(), *u, road);
        SVector::from([x[1], a_s, x[3], a_u])
    }

    #[inline]
    fn outputs(&self, x: &SVector<f64, 4>, u: &f64, road: &RoadSample) -> Outputs {
        car_outputs(&self.p, x.as_slice(), *u, road)
    }

    fn input_feedthrough(&self) -> bool {
        true
    }

    fn equilibrium(&self, road: &RoadSample) -> SVector<f64, 4> {
        SVector::from([road.height, 0.0, road.height, 0.0])
    }

    // Linear struts (every preset's) run on the linear kernel; stops or a damper table in
    // any lane on the full model.
    fn with_kernels<U: KernelUser<4, Self, L>, const L: usize>(
        plants: [&Self; L],
        user: U,
    ) -> U::Output {
        if plants.iter().all(|p| p.p.suspension.linear_strut()) {
            user.run(plants.map(QuarterCarKernel::<true>))
        } else {
            user.run(plants.map(QuarterCarKernel::<false>))
        }
    }
}

impl QuarterCar {
    /// The state from the static equilibrium on the road, x − (z_r, 0, z_r, 0) =
    /// (ξ₁ + ξ₃, ξ₂, ξ₃, ξ₄), of the relative state ξ = (z_s − z_u, z_s', z_u − z_r, z_u')
    /// (m, m/s): what the LQ laws (taken from the rest state, `control/lq/model.rs`) read from
    /// an actuator model's travel and tyre-deflection sensors, the road's height unknown.
    pub fn rest_deviation(xi: &SVector<f64, 4>) -> SVector<f64, 4> {
        SVector::from([xi[0] + xi[2], xi[1], xi[2], xi[3]])
    }
}

/// The quarter car is the one-corner model: its body point is the sprung mass, its input the
/// one actuator force.
impl CornerModel<4, 1> for QuarterCar {
    fn body_mass(&self) -> f64 {
        self.p.ms
    }
    fn heave(&self, x: &SVector<f64, 4>) -> (f64, f64) {
        (x[0], x[1])
    }
    #[inline(always)]
    fn motion(&self, x: &SVector<f64, 4>) -> CornerMotion<1> {
        CornerMotion {
            zs: [x[0]],
            vs: [x[1]],
            zu: [x[2]],
            vu: [x[3]],
        }
    }
    fn states_with_forces(&self) -> &'static [SignalInfo] {
        &STATES_WITH_FORCES
    }
    /// The damped tyre of [`DampedTyre`].
    fn tyres(&self) -> [LinearTyre; 1] {
        [LinearTyre {
            kt: self.p.kt,
            damping: Some(self.p.bt),
        }]
    }
}
