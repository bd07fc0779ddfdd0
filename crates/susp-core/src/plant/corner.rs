//! What every multi-corner model (half car, full car) shares: the suspension corner between a
//! rigid body and one wheel, and the [`MultiCorner`] view of a model that corner-wise control
//! laws (per-corner sky-hook, the IFAC 2008 backstepping law) are written against.
//!
//! One corner i (IFAC 2008, eqs. 4–7, in the sign convention of `plant/mod.rs`):
//!
//! ```text
//! P_i  = k_si (z_si − z_ui) + b_si (z_si' − z_ui')      suspension force, compression < 0
//! F_i  = −P_i + f_i                                     force on the body at the corner, up
//! m_ui z_ui'' = P_i − f_i − k_ti (z_ui − z_ri)          wheel
//! ```
//!
//! with f_i the actuator force (up on the body, down on the wheel). Tyres are springs without
//! damping, as in the paper; their contact law (bilateral in the paper, unilateral by default in
//! a scenario) and the other nonlinear elements are those of every model
//! ([`super::suspension::Suspension`], called here as in the quarter car).
//! The tyre term k_ti (z_ui − z_ri) above is then F_ti of [`super::tyre`].

use nalgebra::SVector;

use super::suspension::Suspension;
use super::{CornerOutputs, MAX_CORNERS, Outputs, Plant, RoadSample};
use crate::signal::{InputVector, SignalInfo};

/// Parameters of one suspension corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerParams {
    /// Unsprung (wheel) mass m_u, kg.
    pub mu: f64,
    /// Suspension stiffness k_s, N/m.
    pub ks: f64,
    /// Suspension damping b_s, N s/m.
    pub bs: f64,
    /// Tyre stiffness k_t, N/m.
    pub kt: f64,
    /// Nonlinear corner elements (the paper's model: [`Suspension::LINEAR`]).
    pub suspension: Suspension,
}

impl CornerParams {
    /// Suspension force P = k_s (z_s − z_u) + D(z_s' − z_u') + P_stop, N (extension positive;
    /// [`Suspension::strut_force`]: D is b_s v or the damper table).
    #[inline(always)]
    pub fn susp_force(&self, zs: f64, vs: f64, zu: f64, vu: f64) -> f64 {
        self.suspension
            .strut_force(self.ks, self.bs, zs - zu, vs - vu)
    }
}

/// Corner kinematics of a body state: heights and velocities of the body at each corner.
#[derive(Debug, Clone, Copy)]
pub struct CornerMotion<const C: usize> {
    /// Body corner heights z_si, m.
    pub zs: [f64; C],
    /// Body corner velocities z_si', m/s.
    pub vs: [f64; C],
    /// Wheel heights z_ui, m.
    pub zu: [f64; C],
    /// Wheel velocities z_ui', m/s.
    pub vu: [f64; C],
}

/// Forces of the corner springs, dampers, tyres and actuators.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CornerForces<const C: usize> {
    /// Net vertical force on the body at each corner, F_i = −P_i + f_i, N.
    pub body: [f64; C],
    /// Wheel accelerations z_ui'', m/s².
    pub wheel_accel: [f64; C],
}

/// Body forces and wheel accelerations of the corners (module doc).
#[inline(always)]
pub(crate) fn corner_forces<const C: usize>(
    corners: &[CornerParams; C],
    m: &CornerMotion<C>,
    f: &[f64; C],
    road: &[RoadSample; C],
    static_load: &[f64; C],
) -> CornerForces<C> {
    let mut out = CornerForces {
        body: [0.0; C],
        wheel_accel: [0.0; C],
    };
    for i in 0..C {
        let p = &corners[i];
        let susp = p.susp_force(m.zs[i], m.vs[i], m.zu[i], m.vu[i]);
        out.body[i] = f[i] - susp;
        out.wheel_accel[i] = (susp - f[i] - tyre_force(p, m, road, static_load, i)) / p.mu;
    }
    out
}

/// Dynamic tyre force of corner `i`, N: k_t (z_u − z_r) under the corner's contact law.
#[inline(always)]
fn tyre_force<const C: usize>(
    p: &CornerParams,
    m: &CornerMotion<C>,
    road: &[RoadSample; C],
    static_load: &[f64; C],
    i: usize,
) -> f64 {
    let defl = m.zu[i] - road[i].height;
    p.suspension.tyre_force(p.kt * defl, static_load[i])
}

/// Per-corner outputs (travel, tyre deflection and force, static load, actuator force).
#[inline(always)]
pub(crate) fn corner_outputs<const C: usize>(
    corners: &[CornerParams; C],
    m: &CornerMotion<C>,
    f: &[f64; C],
    road: &[RoadSample; C],
    static_load: &[f64; C],
    wheel_accel: &[f64; C],
) -> [CornerOutputs; MAX_CORNERS] {
    let mut out = [CornerOutputs::default(); MAX_CORNERS];
    for i in 0..C {
        let defl = m.zu[i] - road[i].height;
        out[i] = CornerOutputs {
            susp_travel: m.zs[i] - m.zu[i],
            susp_velocity: m.vs[i] - m.vu[i],
            tyre_deflection: defl,
            tyre_force: tyre_force(&corners[i], m, road, static_load, i),
            static_load: static_load[i],
            actuator_force: f[i],
            stop_force: corners[i].suspension.stops.force(m.zs[i] - m.zu[i]),
            wheel_accel: wheel_accel[i],
        };
    }
    out
}

/// Body log fields of every multi-corner model, before the per-corner fields.
pub const BODY_DERIVED: [SignalInfo; 3] = [
    SignalInfo::new("heave_accel", "m/s^2", "body (CG) heave acceleration z''"),
    SignalInfo::new(
        "pitch_accel",
        "rad/s^2",
        "body pitch acceleration θ'' (nose up +)",
    ),
    SignalInfo::new(
        "roll_accel",
        "rad/s^2",
        "body roll acceleration φ'' (left up +)",
    ),
];

/// Writes the body fields ([`BODY_DERIVED`], without roll when `roll` is false) and then, per
/// corner, travel, tyre deflection and actuator force.
pub(crate) fn write_derived(y: &Outputs, roll: bool, out: &mut [f64]) {
    let body = [y.sprung_accel, y.pitch_accel, y.roll_accel];
    let nb = if roll { 3 } else { 2 };
    out[..nb].copy_from_slice(&body[..nb]);
    for (i, c) in y.corners().iter().enumerate() {
        let o = nb + 3 * i;
        out[o..o + 3].copy_from_slice(&[c.susp_travel, c.tyre_deflection, c.actuator_force]);
    }
}

/// A plant whose body rests on `C` suspension corners, each with its own force actuator: what
/// corner-wise laws need to know of it.
pub trait MultiCorner<const N: usize, const C: usize>:
    Plant<N, Input = [f64; C], Road = [RoadSample; C]>
where
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    /// Body (sprung) mass m_s, kg.
    fn body_mass(&self) -> f64;
    /// The corners' parameters.
    fn corners(&self) -> &[CornerParams; C];
    /// Body heave z and heave velocity z' at the centre of gravity, m and m/s.
    fn heave(&self, x: &SVector<f64, N>) -> (f64, f64);
    /// Heights and velocities of the body corners and the wheels.
    fn motion(&self, x: &SVector<f64, N>) -> CornerMotion<C>;
    /// The model's state names followed by those of the C actuator force states (what
    /// [`super::corner_actuator::Actuated`] integrates when the actuators lag).
    fn states_with_forces(&self) -> &'static [SignalInfo];
}
