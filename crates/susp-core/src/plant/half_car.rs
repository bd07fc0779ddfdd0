//! 4-DOF half car in the pitch plane: body heave z and pitch θ on a front and a rear corner
//! (wheel, suspension spring and damper, tyre spring, force actuator).
//!
//! The full car of `full_car.rs` restricted to φ = 0 with one corner per axle, same sign
//! conventions (θ positive nose up; corner 1 front at x = a, corner 2 rear at x = −b) and the
//! same Lagrange derivation:
//!
//! ```text
//! z_s1 = z + a sin θ,   z_s2 = z − b sin θ
//! m_s z''  = F_1 + F_2
//! I_θ θ''  = cos θ (a F_1 − b F_2)      F_i = −k_si (z_si − z_ui) − b_si (z_si' − z_ui') + f_i
//! m_ui z_ui'' = k_si (z_si − z_ui) + b_si (z_si' − z_ui') − f_i − k_ti (z_ui − z_ri)
//! ```
//!
//! States x = (z, z', θ, θ', z_u1, z_u1', z_u2, z_u2'); inputs f_1 (front), f_2 (rear) in N.

use nalgebra::{SMatrix, SVector};

use super::corner::{
    BODY_DERIVED, CornerForce, CornerModel, CornerMotion, CornerParams, LinearTyre, MultiCorner,
    corner_forces, corner_outputs, spring_tyres, write_derived,
};
use super::corner_actuator::with_force_states;
use super::full_car::{IFAC_2008, PASSENGER_CAR_FULL, corner_fields};
use super::{Outputs, Plant, RoadSample};
use crate::GRAVITY;
use crate::num::sincos;
use crate::signal::SignalInfo;

/// Half-car parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfCarParams {
    /// Body mass m_s (half the vehicle's), kg.
    pub ms: f64,
    /// Pitch inertia I_θ (half the vehicle's), kg m².
    pub i_pitch: f64,
    /// Front corner.
    pub front: CornerParams,
    /// Rear corner.
    pub rear: CornerParams,
    /// CG to front axle a, m.
    pub a: f64,
    /// CG to rear axle b, m.
    pub b: f64,
}

/// The left half of the IFAC 2008 car (Table 1): half its body mass and pitch inertia
/// on one front and one rear corner of Table 1. Not from a paper: chosen so that half-car and
/// full-car runs of the same vehicle can be compared (same axle loads per wheel on a
/// centred-CG car, same pitch and bounce frequencies).
pub const IFAC_2008_HALF: HalfCarParams = HalfCarParams {
    ms: IFAC_2008.ms / 2.0,
    i_pitch: IFAC_2008.i_pitch / 2.0,
    front: IFAC_2008.front,
    rear: IFAC_2008.rear,
    a: IFAC_2008.a,
    b: IFAC_2008.b,
};

/// The pitch-plane half of [`PASSENGER_CAR_FULL`]: half its body mass and pitch inertia (so
/// still a dynamic index of 1) on one front and one rear passenger-car corner.
pub const PASSENGER_CAR_HALF: HalfCarParams = HalfCarParams {
    ms: PASSENGER_CAR_FULL.ms / 2.0,
    i_pitch: PASSENGER_CAR_FULL.i_pitch / 2.0,
    front: PASSENGER_CAR_FULL.front,
    rear: PASSENGER_CAR_FULL.rear,
    a: PASSENGER_CAR_FULL.a,
    b: PASSENGER_CAR_FULL.b,
};

/// The 4-DOF half car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfCar {
    /// Parameters.
    pub p: HalfCarParams,
    corners: [CornerParams; 2],
    x_arm: [f64; 2],
    static_load: [f64; 2],
}

impl HalfCar {
    /// The half car with parameters `p`.
    pub fn new(p: HalfCarParams) -> Self {
        let w = p.ms * GRAVITY;
        let l = p.a + p.b;
        Self {
            p,
            corners: [p.front, p.rear],
            x_arm: [p.a, -p.b],
            static_load: [
                w * p.b / l + p.front.mu * GRAVITY,
                w * p.a / l + p.rear.mu * GRAVITY,
            ],
        }
    }

    #[inline(always)]
    fn kinematics(&self, x: &SVector<f64, 8>) -> (CornerMotion<2>, f64) {
        let (st, ct) = sincos(x[2]);
        let mut m = CornerMotion {
            zs: [0.0; 2],
            vs: [0.0; 2],
            zu: [x[4], x[6]],
            vu: [x[5], x[7]],
        };
        for i in 0..2 {
            m.zs[i] = x[0] + self.x_arm[i] * st;
            m.vs[i] = x[1] + self.x_arm[i] * x[3] * ct;
        }
        (m, ct)
    }

    #[inline(always)]
    fn accels(
        &self,
        x: &SVector<f64, 8>,
        u: &[f64; 2],
        road: &[RoadSample; 2],
    ) -> (CornerMotion<2>, [f64; 2], [CornerForce; 2]) {
        let (m, ct) = self.kinematics(x);
        let fc = corner_forces(&self.corners, &m, u, road, &self.static_load);
        let heave = (fc[0].body + fc[1].body) / self.p.ms;
        let pitch = ct * (self.x_arm[0] * fc[0].body + self.x_arm[1] * fc[1].body) / self.p.i_pitch;
        (m, [heave, pitch], fc)
    }
}

pub(crate) const STATES: [SignalInfo; 8] = [
    SignalInfo::new("z", "m", "body heave at the CG, from equilibrium"),
    SignalInfo::new("z_dot", "m/s", "heave velocity"),
    SignalInfo::new("theta", "rad", "pitch angle (nose up +)"),
    SignalInfo::new("theta_dot", "rad/s", "pitch rate"),
    SignalInfo::new("z_u1", "m", "front wheel height"),
    SignalInfo::new("z_u1_dot", "m/s", "front wheel velocity"),
    SignalInfo::new("z_u2", "m", "rear wheel height"),
    SignalInfo::new("z_u2_dot", "m/s", "rear wheel velocity"),
];

static STATES_WITH_FORCES: [SignalInfo; 10] = with_force_states(&STATES);

pub(crate) const INPUTS: [SignalInfo; 2] = [
    SignalInfo::new("force_1", "N", "front actuator force, up on the body"),
    SignalInfo::new("force_2", "N", "rear actuator force, up on the body"),
];

const DERIVED: [SignalInfo; 8] = {
    let c: [SignalInfo; 6] = corner_fields!(1, 2);
    [
        BODY_DERIVED[0],
        BODY_DERIVED[1],
        c[0],
        c[1],
        c[2],
        c[3],
        c[4],
        c[5],
    ]
};

impl Plant<8> for HalfCar {
    type Input = [f64; 2];
    type Road = [RoadSample; 2];

    fn states(&self) -> &'static [SignalInfo; 8] {
        &STATES
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        &INPUTS
    }

    #[inline]
    fn derivative(
        &self,
        x: &SVector<f64, 8>,
        u: &[f64; 2],
        road: &[RoadSample; 2],
    ) -> SVector<f64, 8> {
        let (_, body, fc) = self.accels(x, u, road);
        let wheel = [fc[0].wheel_accel, fc[1].wheel_accel];
        SVector::from([x[1], body[0], x[3], body[1], x[5], wheel[0], x[7], wheel[1]])
    }

    fn outputs(&self, x: &SVector<f64, 8>, u: &[f64; 2], road: &[RoadSample; 2]) -> Outputs {
        let (m, body, fc) = self.accels(x, u, road);
        Outputs {
            sprung_accel: body[0],
            sprung_velocity: x[1],
            pitch_accel: body[1],
            roll_accel: 0.0,
            n_corners: 2,
            corners: corner_outputs(&self.corners, &m, &fc, u, road, &self.static_load),
            valve: None,
            semi_active: None,
        }
    }

    fn input_feedthrough(&self) -> bool {
        true
    }

    /// Rest on the start road (small-angle equilibrium; exact for equal road heights).
    fn equilibrium(&self, road: &[RoadSample; 2]) -> SVector<f64, 8> {
        let mut k = SMatrix::<f64, 4, 4>::zeros();
        let mut rhs = SVector::<f64, 4>::zeros();
        for i in 0..2 {
            let mut g = SVector::<f64, 4>::zeros();
            g[0] = 1.0;
            g[1] = self.x_arm[i];
            g[2 + i] = -1.0;
            k += self.corners[i].ks * g * g.transpose();
            k[(2 + i, 2 + i)] += self.corners[i].kt;
            rhs[2 + i] = self.corners[i].kt * road[i].height;
        }
        let q = k.lu().solve(&rhs).unwrap_or_else(SVector::zeros);
        SVector::from([q[0], 0.0, q[1], 0.0, q[2], 0.0, q[3], 0.0])
    }

    fn derived(&self) -> &'static [SignalInfo] {
        &DERIVED
    }

    fn derived_values(&self, y: &Outputs, out: &mut [f64]) {
        write_derived(y, false, out);
    }
}

impl CornerModel<8, 2> for HalfCar {
    fn body_mass(&self) -> f64 {
        self.p.ms
    }
    fn heave(&self, x: &SVector<f64, 8>) -> (f64, f64) {
        (x[0], x[1])
    }
    fn motion(&self, x: &SVector<f64, 8>) -> CornerMotion<2> {
        self.kinematics(x).0
    }
    fn states_with_forces(&self) -> &'static [SignalInfo] {
        &STATES_WITH_FORCES
    }
    fn tyres(&self) -> [LinearTyre; 2] {
        spring_tyres(&self.corners)
    }
}

impl MultiCorner<8, 2> for HalfCar {
    fn corners(&self) -> &[CornerParams; 2] {
        &self.corners
    }
}
