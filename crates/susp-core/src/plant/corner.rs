//! The suspension corner between a rigid body and one wheel, written once for every model, and
//! the corner view of a model that corner-wise laws and elements are written against: the
//! quarter car is a one-corner model ([`CornerModel`] with C = 1), the half and full car add
//! [`MultiCorner`] (per-corner sky-hook, the IFAC 2008 backstepping law, the LQ designs).
//!
//! One corner i (IFAC 2008, eqs. 4–7, in the sign convention of `plant/mod.rs`):
//!
//! ```text
//! P_i  = k_si (z_si − z_ui) + b_si (z_si' − z_ui')      suspension force, compression < 0
//! F_i  = −P_i + f_i                                     force on the body at the corner, up
//! m_ui z_ui'' = P_i − f_i − F_ti                        wheel
//! F_ti = k_ti (z_ui − z_ri) [+ b_ti (z_ui' − z_ri')]    tyre
//! ```
//!
//! with f_i the actuator force (up on the body, down on the wheel). The multi-corner models'
//! tyres are springs without damping, as in the paper ([`SpringTyre`]); the quarter cars' are
//! damped by b_t (Hashemipour et al. 2014, Alleyne & Hedrick: [`DampedTyre`]). The tyre's contact
//! law (bilateral in the papers, unilateral by default in a scenario) and the other nonlinear
//! elements are those of [`super::suspension::Suspension`]; F_ti is then the contact force of
//! [`super::tyre`]. [`corner_force`] evaluates one corner: the quarter cars' derivative
//! (`quarter_car::car_accels_of`) and the half and full car's ([`corner_forces`]) call it.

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

/// The linear law of a corner's tyre, k_t δ + b_t δ' or k_t δ alone: a type, not a value, so
/// the corner models' undamped tyre has no damping term at all (0 · δ' would turn a −0.0
/// deflection force into +0.0 and an infinite rate into NaN).
pub(crate) trait TyreLaw: Copy {
    /// The linear tyre force at deflection `defl` = z_u − z_r and its rate `rate`, N.
    fn linear(self, kt: f64, defl: f64, rate: f64) -> f64;
    /// The force on the wheel, P − f − F_t, N, summed in the order its models always have (the
    /// orders differ in the last bit, and the shipped scenarios' metrics pin both).
    fn wheel_force(susp: f64, f: f64, tyre: f64) -> f64;
}

/// The tyre of the multi-corner models (IFAC 2008): a spring, k_t δ.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SpringTyre;

impl TyreLaw for SpringTyre {
    #[inline(always)]
    fn linear(self, kt: f64, defl: f64, _rate: f64) -> f64 {
        kt * defl
    }
    #[inline(always)]
    fn wheel_force(susp: f64, f: f64, tyre: f64) -> f64 {
        susp - f - tyre
    }
}

/// The quarter cars' tyre: a spring and a damper b_t (N s/m), k_t δ + b_t δ'.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DampedTyre(pub f64);

impl TyreLaw for DampedTyre {
    #[inline(always)]
    fn linear(self, kt: f64, defl: f64, rate: f64) -> f64 {
        kt * defl + self.0 * rate
    }
    #[inline(always)]
    fn wheel_force(susp: f64, f: f64, tyre: f64) -> f64 {
        susp - tyre - f
    }
}

/// Heights and velocities of one corner's body point and wheel, m and m/s.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CornerPoint {
    /// Body corner height z_s.
    pub zs: f64,
    /// Body corner velocity z_s'.
    pub vs: f64,
    /// Wheel height z_u.
    pub zu: f64,
    /// Wheel velocity z_u'.
    pub vu: f64,
}

impl<const C: usize> CornerMotion<C> {
    /// Corner `i`'s body point and wheel.
    #[inline(always)]
    pub(crate) fn point(&self, i: usize) -> CornerPoint {
        CornerPoint {
            zs: self.zs[i],
            vs: self.vs[i],
            zu: self.zu[i],
            vu: self.vu[i],
        }
    }
}

/// One corner's forces (module doc), the same for every model: strut, tyre and actuator.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CornerForce {
    /// Net vertical force on the body at the corner, F = −P + f, N.
    pub body: f64,
    /// Wheel acceleration z_u'', m/s².
    pub wheel_accel: f64,
    /// Dynamic tyre force F_t under the contact law, N.
    pub tyre: f64,
}

/// The corner's forces at `m` under actuator force `f` (up on the body) on `road`, with the
/// tyre's static load `static_load` (N); with `LINEAR` for a strut of spring and damper alone
/// ([`Suspension::linear_strut`], `plant/kernel.rs`) without the absent elements' tests.
#[inline(always)]
pub(crate) fn corner_force<const LINEAR: bool, T: TyreLaw>(
    p: &CornerParams,
    tyre: T,
    m: &CornerPoint,
    f: f64,
    road: &RoadSample,
    static_load: f64,
) -> CornerForce {
    let susp = p
        .suspension
        .strut_force_of::<LINEAR>(p.ks, p.bs, m.zs - m.zu, m.vs - m.vu);
    let linear = tyre.linear(p.kt, m.zu - road.height, m.vu - road.velocity);
    let tyre = p.suspension.tyre_force(linear, static_load);
    CornerForce {
        body: f - susp,
        wheel_accel: T::wheel_force(susp, f, tyre) / p.mu,
        tyre,
    }
}

/// The outputs of one corner whose forces `c` [`corner_force`] gave at `m`.
#[inline(always)]
pub(crate) fn corner_output<const LINEAR: bool>(
    p: &CornerParams,
    m: &CornerPoint,
    c: &CornerForce,
    f: f64,
    road: &RoadSample,
    static_load: f64,
) -> CornerOutputs {
    CornerOutputs {
        susp_travel: m.zs - m.zu,
        susp_velocity: m.vs - m.vu,
        tyre_deflection: m.zu - road.height,
        tyre_force: c.tyre,
        static_load,
        actuator_force: f,
        stop_force: p.suspension.stop_force_of::<LINEAR>(m.zs - m.zu),
        wheel_accel: c.wheel_accel,
    }
}

/// The forces of every corner of a multi-corner model ([`corner_force`] with its spring tyre).
#[inline(always)]
pub(crate) fn corner_forces<const C: usize>(
    corners: &[CornerParams; C],
    m: &CornerMotion<C>,
    f: &[f64; C],
    road: &[RoadSample; C],
    static_load: &[f64; C],
) -> [CornerForce; C] {
    core::array::from_fn(|i| {
        corner_force::<false, _>(
            &corners[i],
            SpringTyre,
            &m.point(i),
            f[i],
            &road[i],
            static_load[i],
        )
    })
}

/// Per-corner outputs of a multi-corner model ([`corner_output`] of each corner).
#[inline(always)]
pub(crate) fn corner_outputs<const C: usize>(
    corners: &[CornerParams; C],
    m: &CornerMotion<C>,
    fc: &[CornerForce; C],
    f: &[f64; C],
    road: &[RoadSample; C],
    static_load: &[f64; C],
) -> [CornerOutputs; MAX_CORNERS] {
    let mut out = [CornerOutputs::default(); MAX_CORNERS];
    for i in 0..C {
        out[i] = corner_output::<false>(
            &corners[i],
            &m.point(i),
            &fc[i],
            f[i],
            &road[i],
            static_load[i],
        );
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

/// A model's input when it is one actuator force per corner (N, up on the body and down on the
/// wheel): the quarter car's `f64`, a multi-corner model's `[f64; C]`.
pub trait CornerInput<const C: usize>: InputVector {
    /// The input applying force `f[i]` at corner i.
    fn from_corners(f: [f64; C]) -> Self;
    /// The force of each corner, the inverse of [`CornerInput::from_corners`].
    fn corners(&self) -> [f64; C];
}

impl CornerInput<1> for f64 {
    #[inline(always)]
    fn from_corners(f: [f64; 1]) -> f64 {
        f[0]
    }
    #[inline(always)]
    fn corners(&self) -> [f64; 1] {
        [*self]
    }
}

impl<const C: usize> CornerInput<C> for [f64; C]
where
    [f64; C]: InputVector,
{
    #[inline(always)]
    fn from_corners(f: [f64; C]) -> [f64; C] {
        f
    }
    #[inline(always)]
    fn corners(&self) -> [f64; C] {
        *self
    }
}

/// A corner tyre's linear law as a linear design reads it: the spring k_t δ of the multi-corner
/// models, or k_t δ + b_t δ' with the quarter cars' damper (δ = z_u − z_r).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearTyre {
    /// Tyre stiffness k_t, N/m.
    pub kt: f64,
    /// Tyre damping b_t, N s/m; None for a spring without a damper, so that a design adds no
    /// damper term at all (not even b_t = 0: a +0.0 would move the last bits).
    pub damping: Option<f64>,
}

/// The corner view of a model: a body on `C` suspension corners ([`CornerParams`], a force
/// input in each strut), what corner-wise laws (sky-hook, the semi-active laws) and elements
/// (a semi-active damper in every strut) are written against. The quarter car is its one-corner
/// case (C = 1, its input the one force); the half and full car add [`MultiCorner`]. Plain
/// data (`Copy`), as every plant: a law keeps a copy as its nominal model.
pub trait CornerModel<const N: usize, const C: usize>:
    Plant<N, Input: CornerInput<C>> + Copy
{
    /// Body (sprung) mass m_s, kg.
    fn body_mass(&self) -> f64;
    /// Body heave z and heave velocity z' at the centre of gravity, m and m/s.
    fn heave(&self, x: &SVector<f64, N>) -> (f64, f64);
    /// Heights and velocities of the body corners and the wheels.
    fn motion(&self, x: &SVector<f64, N>) -> CornerMotion<C>;
    /// The model's state names followed by those of the C actuator force states (what
    /// [`super::corner_actuator::Actuated`] integrates when the actuators lag).
    fn states_with_forces(&self) -> &'static [SignalInfo];
    /// The linear law of each corner's tyre (the LQ designs' tyre-force rows).
    fn tyres(&self) -> [LinearTyre; C];
}

/// The spring tyres of multi-corner corners ([`SpringTyre`]) as [`LinearTyre`]s.
pub(crate) fn spring_tyres<const C: usize>(corners: &[CornerParams; C]) -> [LinearTyre; C] {
    core::array::from_fn(|i| LinearTyre {
        kt: corners[i].kt,
        damping: None,
    })
}

/// A model whose body rests on `C > 1` suspension corners, each with its own force actuator,
/// driven by one force and one road sample per corner: what the multi-corner laws (the LQ
/// designs, backstepping) need.
pub trait MultiCorner<const N: usize, const C: usize>:
    CornerModel<N, C> + Plant<N, Input = [f64; C], Road = [RoadSample; C]>
where
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    /// The corners' parameters.
    fn corners(&self) -> &[CornerParams; C];
}
