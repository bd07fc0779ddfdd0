//! 7-DOF full vehicle (IFAC 2008, Fig. 1 and eqs. 1–7): a rigid body free to heave,
//! pitch and roll on four suspension corners, each with a wheel on a tyre spring and one force
//! actuator.
//!
//! Sign conventions. Heave z up from static equilibrium; pitch θ positive nose up; roll φ
//! positive left side up (x forward, y left, z up: roll is the rotation about x, pitch the
//! rotation about −y). Corners 1 front-left, 2 front-right, 3 rear-left, 4 rear-right with lever
//! arms x_i = (a, a, −b, −b) (CG to front / rear axle) and y_i = (d, −c, d, −c) (CG to the left /
//! right wheels). The paper's nonlinear corner kinematics:
//!
//! ```text
//! z_si  = z + x_i sin θ + y_i sin φ
//! z_si' = z' + x_i θ' cos θ + y_i φ' cos φ
//! ```
//!
//! Equations of motion, derived once by Lagrange with T = ½ m_s z'² + ½ I_θ θ'² + ½ I_φ φ'² +
//! Σ ½ m_ui z_ui'² and V = Σ ½ k_si (z_si − z_ui)² + ½ k_ti (z_ui − z_ri)²: the generalised force
//! of a corner force F_i (up on the body) is F_i ∂z_si/∂q, so
//!
//! ```text
//! m_s z''  = Σ F_i
//! I_θ θ''  = cos θ Σ x_i F_i
//! I_φ φ''  = cos φ Σ y_i F_i           F_i = −k_si (z_si − z_ui) − b_si (z_si' − z_ui') + f_i
//! m_ui z_ui'' = k_si (z_si − z_ui) + b_si (z_si' − z_ui') − f_i − k_ti (z_ui − z_ri)
//! ```
//!
//! Gravity and the static preloads drop out exactly: the preloads balance the weight and have
//! zero moment about the CG (Σ x_i F0_i = Σ y_i F0_i = 0), which stays zero at any angle because
//! the moment arm of every corner scales by the same cos θ (cos φ). The model conserves T + V
//! up to damper dissipation, actuator work and road input (tested).
//!
//! States (paper's order): x = (z, z', θ, θ', φ, φ', z_u1, z_u1', …, z_u4, z_u4'); inputs the
//! four actuator forces f_1..f_4 in N; road the four road heights under the wheels.

use nalgebra::{SMatrix, SVector};

use super::corner::{
    BODY_DERIVED, CornerForce, CornerModel, CornerMotion, CornerParams, LinearTyre, MultiCorner,
    corner_forces, corner_outputs, spring_tyres, write_derived,
};
use super::corner_actuator::with_force_states;
use super::params::PASSENGER_CAR;
use super::suspension::Suspension;
use super::{Outputs, Plant, RoadSample};
use crate::GRAVITY;
use crate::num::sincos;
use crate::signal::SignalInfo;

/// Full-vehicle parameters (IFAC 2008, Table 1). Front corners share the front values, rear
/// corners the rear values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullCarParams {
    /// Body mass m_s, kg.
    pub ms: f64,
    /// Pitch moment of inertia I_θ about the CG, kg m².
    pub i_pitch: f64,
    /// Roll moment of inertia I_φ about the CG, kg m².
    pub i_roll: f64,
    /// Front corners (1, 2).
    pub front: CornerParams,
    /// Rear corners (3, 4).
    pub rear: CornerParams,
    /// CG to front axle a, m.
    pub a: f64,
    /// CG to rear axle b, m.
    pub b: f64,
    /// CG to the right wheels c, m.
    pub c: f64,
    /// CG to the left wheels d, m.
    pub d: f64,
}

/// IFAC 2008, Table 1, as printed. The printed track (c = 1 m to the right wheels, d = 2 m to
/// the left ones, a 3 m track with the CG 1 m off the centre line) is not a real car's, but it is
/// what the published figures were computed with; it is also why the symmetric bumps roll the
/// body. The printed damper unit "N/m" is read as N s/m.
pub const IFAC_2008: FullCarParams = FullCarParams {
    ms: 1500.0,
    i_pitch: 2160.0,
    i_roll: 460.0,
    front: CornerParams {
        mu: 59.0,
        ks: 35_000.0,
        bs: 1000.0,
        kt: 190_000.0,
        suspension: Suspension::LINEAR,
    },
    rear: CornerParams {
        mu: 59.0,
        ks: 38_000.0,
        bs: 1100.0,
        kt: 190_000.0,
        suspension: Suspension::LINEAR,
    },
    a: 1.4,
    b: 1.7,
    c: 1.0,
    d: 2.0,
};

/// A passenger car's corner: the quarter car of [`PASSENGER_CAR`] (MathWorks).
const PASSENGER_CORNER: CornerParams = CornerParams {
    mu: PASSENGER_CAR.car.mu,
    ks: PASSENGER_CAR.car.ks,
    bs: PASSENGER_CAR.car.bs,
    kt: PASSENGER_CAR.car.kt,
    suspension: Suspension::LINEAR,
};

/// A generic passenger car: four corners of the MathWorks quarter car ([`PASSENGER_CAR`]) under
/// a 1 200 kg body (four times its 300 kg quarter body), wheelbase 2.7 m with the CG midway,
/// track 1.5 m centred. Pitch inertia I_θ = m_s a b = 2 187 kg m² (dynamic index 1, the usual
/// design target: the front and rear suspensions then move independently, and on a road that is
/// the same under the left and right wheels every corner moves as the quarter car, to the
/// small-angle error of the kinematics — tested). Roll inertia from the sprung mass's radius of
/// gyration of a published mid-size car (k_φ² = I_x/m_s = 700.7/1430 = 0.49 m², Table 4 of
/// "Adaptive Coordinated Path Tracking Control Strategy for Autonomous Vehicles with Direct Yaw
/// Moment Control", Chinese Journal of Mechanical Engineering 34 (2021), open access):
/// I_φ = 1 200 × 0.49 = 588 kg m². The construction is ours; the corner is MathWorks'.
pub const PASSENGER_CAR_FULL: FullCarParams = FullCarParams {
    ms: 4.0 * PASSENGER_CAR.car.ms,
    i_pitch: 4.0 * PASSENGER_CAR.car.ms * 1.35 * 1.35,
    i_roll: 4.0 * PASSENGER_CAR.car.ms * 0.49,
    front: PASSENGER_CORNER,
    rear: PASSENGER_CORNER,
    a: 1.35,
    b: 1.35,
    c: 0.75,
    d: 0.75,
};

/// The 7-DOF full car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullCar {
    /// Parameters.
    pub p: FullCarParams,
    corners: [CornerParams; 4],
    x_arm: [f64; 4],
    y_arm: [f64; 4],
    static_load: [f64; 4],
}

impl FullCar {
    /// The full car with parameters `p`.
    pub fn new(p: FullCarParams) -> Self {
        let (f, r) = (p.front, p.rear);
        let x_arm = [p.a, p.a, -p.b, -p.b];
        let y_arm = [p.d, -p.c, p.d, -p.c];
        // Static body load per corner: axle share b/(a+b), a/(a+b); side share c/(c+d) on the
        // left, d/(c+d) on the right (zero moment about the CG), plus the wheel's own weight.
        let (front, rear) = (p.b / (p.a + p.b), p.a / (p.a + p.b));
        let (left, right) = (p.c / (p.c + p.d), p.d / (p.c + p.d));
        let w = p.ms * GRAVITY;
        let static_load = [
            w * front * left + f.mu * GRAVITY,
            w * front * right + f.mu * GRAVITY,
            w * rear * left + r.mu * GRAVITY,
            w * rear * right + r.mu * GRAVITY,
        ];
        Self {
            p,
            corners: [f, f, r, r],
            x_arm,
            y_arm,
            static_load,
        }
    }

    /// Lever arms (x_i, y_i) of the corners from the CG, m (module doc).
    pub fn arms(&self) -> ([f64; 4], [f64; 4]) {
        (self.x_arm, self.y_arm)
    }

    #[inline(always)]
    fn kinematics(&self, x: &SVector<f64, 14>) -> (CornerMotion<4>, f64, f64) {
        let (st, ct) = sincos(x[2]);
        let (sp, cp) = sincos(x[4]);
        let mut m = CornerMotion {
            zs: [0.0; 4],
            vs: [0.0; 4],
            zu: [0.0; 4],
            vu: [0.0; 4],
        };
        for i in 0..4 {
            m.zs[i] = x[0] + self.x_arm[i] * st + self.y_arm[i] * sp;
            m.vs[i] = x[1] + self.x_arm[i] * x[3] * ct + self.y_arm[i] * x[5] * cp;
            m.zu[i] = x[6 + 2 * i];
            m.vu[i] = x[7 + 2 * i];
        }
        (m, ct, cp)
    }

    /// Body accelerations (z'', θ'', φ'') and wheel accelerations.
    #[inline(always)]
    fn accels(
        &self,
        x: &SVector<f64, 14>,
        u: &[f64; 4],
        road: &[RoadSample; 4],
    ) -> (CornerMotion<4>, [f64; 3], [CornerForce; 4]) {
        let (m, ct, cp) = self.kinematics(x);
        let fc = corner_forces(&self.corners, &m, u, road, &self.static_load);
        let (mut heave, mut pitch, mut roll) = (0.0, 0.0, 0.0);
        for (i, c) in fc.iter().enumerate() {
            heave += c.body;
            pitch += self.x_arm[i] * c.body;
            roll += self.y_arm[i] * c.body;
        }
        let body = [
            heave / self.p.ms,
            ct * pitch / self.p.i_pitch,
            cp * roll / self.p.i_roll,
        ];
        (m, body, fc)
    }

    /// Linear stiffness matrix K (7×7, coordinates z, θ, φ, z_u1..4) at θ = φ = 0.
    fn stiffness(&self) -> SMatrix<f64, 7, 7> {
        let mut k = SMatrix::<f64, 7, 7>::zeros();
        for i in 0..4 {
            // ∂z_si/∂q at rest: (1, x_i, y_i) on the body, −1 on wheel i.
            let mut g = SVector::<f64, 7>::zeros();
            g[0] = 1.0;
            g[1] = self.x_arm[i];
            g[2] = self.y_arm[i];
            g[3 + i] = -1.0;
            k += self.corners[i].ks * g * g.transpose();
            k[(3 + i, 3 + i)] += self.corners[i].kt;
        }
        k
    }
}

pub(crate) const STATES: [SignalInfo; 14] = [
    SignalInfo::new("z", "m", "body heave at the CG, from equilibrium"),
    SignalInfo::new("z_dot", "m/s", "heave velocity"),
    SignalInfo::new("theta", "rad", "pitch angle (nose up +)"),
    SignalInfo::new("theta_dot", "rad/s", "pitch rate"),
    SignalInfo::new("phi", "rad", "roll angle (left side up +)"),
    SignalInfo::new("phi_dot", "rad/s", "roll rate"),
    SignalInfo::new("z_u1", "m", "front-left wheel height"),
    SignalInfo::new("z_u1_dot", "m/s", "front-left wheel velocity"),
    SignalInfo::new("z_u2", "m", "front-right wheel height"),
    SignalInfo::new("z_u2_dot", "m/s", "front-right wheel velocity"),
    SignalInfo::new("z_u3", "m", "rear-left wheel height"),
    SignalInfo::new("z_u3_dot", "m/s", "rear-left wheel velocity"),
    SignalInfo::new("z_u4", "m", "rear-right wheel height"),
    SignalInfo::new("z_u4_dot", "m/s", "rear-right wheel velocity"),
];

static STATES_WITH_FORCES: [SignalInfo; 18] = with_force_states(&STATES);

/// Actuator inputs of the four corners.
pub const FORCE_INPUTS_4: [SignalInfo; 4] = [
    SignalInfo::new("force_1", "N", "front-left actuator force, up on the body"),
    SignalInfo::new("force_2", "N", "front-right actuator force, up on the body"),
    SignalInfo::new("force_3", "N", "rear-left actuator force, up on the body"),
    SignalInfo::new("force_4", "N", "rear-right actuator force, up on the body"),
];

/// Per-corner log fields: travel, tyre deflection and actuator force of corners 1..4.
macro_rules! corner_fields {
    ($($i:literal),*) => {
        [$(
            SignalInfo::new(concat!("susp_travel_", $i), "m", "suspension travel z_s − z_u"),
            SignalInfo::new(concat!("tyre_deflection_", $i), "m", "tyre deflection z_u − z_r"),
            SignalInfo::new(concat!("actuator_force_", $i), "N", "actuator force on the body"),
        )*]
    };
}
pub(crate) use corner_fields;

const DERIVED: [SignalInfo; 15] = {
    let c: [SignalInfo; 12] = corner_fields!(1, 2, 3, 4);
    let mut out = [BODY_DERIVED[0]; 15];
    let mut i = 0;
    while i < 3 {
        out[i] = BODY_DERIVED[i];
        i += 1;
    }
    while i < 15 {
        out[i] = c[i - 3];
        i += 1;
    }
    out
};

impl Plant<14> for FullCar {
    type Input = [f64; 4];
    type Road = [RoadSample; 4];

    fn states(&self) -> &'static [SignalInfo; 14] {
        &STATES
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        &FORCE_INPUTS_4
    }

    #[inline]
    fn derivative(
        &self,
        x: &SVector<f64, 14>,
        u: &[f64; 4],
        road: &[RoadSample; 4],
    ) -> SVector<f64, 14> {
        let (_, body, fc) = self.accels(x, u, road);
        let mut d = SVector::<f64, 14>::zeros();
        for j in 0..3 {
            d[2 * j] = x[2 * j + 1];
            d[2 * j + 1] = body[j];
        }
        for i in 0..4 {
            d[6 + 2 * i] = x[7 + 2 * i];
            d[7 + 2 * i] = fc[i].wheel_accel;
        }
        d
    }

    fn outputs(&self, x: &SVector<f64, 14>, u: &[f64; 4], road: &[RoadSample; 4]) -> Outputs {
        let (m, body, fc) = self.accels(x, u, road);
        Outputs {
            sprung_accel: body[0],
            sprung_velocity: x[1],
            pitch_accel: body[1],
            roll_accel: body[2],
            n_corners: 4,
            corners: corner_outputs(&self.corners, &m, &fc, u, road, &self.static_load),
            valve: None,
            semi_active: None,
        }
    }

    fn input_feedthrough(&self) -> bool {
        true
    }

    /// Rest on the start road: exact when the four road heights are coplanar (a flat start),
    /// otherwise the small-angle (linear) equilibrium K q = K_t z_r.
    fn equilibrium(&self, road: &[RoadSample; 4]) -> SVector<f64, 14> {
        let mut rhs = SVector::<f64, 7>::zeros();
        for i in 0..4 {
            rhs[3 + i] = self.corners[i].kt * road[i].height;
        }
        let q = self
            .stiffness()
            .lu()
            .solve(&rhs)
            .unwrap_or_else(SVector::zeros);
        let mut x = SVector::<f64, 14>::zeros();
        x[0] = q[0];
        x[2] = q[1];
        x[4] = q[2];
        for i in 0..4 {
            x[6 + 2 * i] = q[3 + i];
        }
        x
    }

    fn derived(&self) -> &'static [SignalInfo] {
        &DERIVED
    }

    fn derived_values(&self, y: &Outputs, out: &mut [f64]) {
        write_derived(y, true, out);
    }
}

impl CornerModel<14, 4> for FullCar {
    fn body_mass(&self) -> f64 {
        self.p.ms
    }
    fn heave(&self, x: &SVector<f64, 14>) -> (f64, f64) {
        (x[0], x[1])
    }
    fn motion(&self, x: &SVector<f64, 14>) -> CornerMotion<4> {
        self.kinematics(x).0
    }
    fn states_with_forces(&self) -> &'static [SignalInfo] {
        &STATES_WITH_FORCES
    }
    fn tyres(&self) -> [LinearTyre; 4] {
        spring_tyres(&self.corners)
    }
}

impl MultiCorner<14, 4> for FullCar {
    fn corners(&self) -> &[CornerParams; 4] {
        &self.corners
    }
}
