//! Electro-hydraulic quarter car: the 2-DOF mechanics driven by a double-acting cylinder whose
//! servo valve has a first-order spool lag (Hashemipour et al. 2014 and Alleyne & Hedrick, whose actuator
//! models agree).
//!
//! ```text
//! F    = A P_L − F_f(z_s' − z_u')
//! P_L' = −β P_L − α A (z_s' − z_u') + γ x_o g(P_s − sgn(x_o) P_L)
//! x_v' = (clamp(u, ±u_max) − x_v) / τ        (0 outward at the stroke |x_v| = x_max)
//! F_f(v) = F_c tanh(v / v_s) + b_f v
//! ```
//!
//! with the opening x_o = clamp(x_v, ±x_max) and the orifice function g of [`super::valve`]
//! (g(Δp) = √Δp for Δp ≥ Δp_t, the papers' model; reversing past the supply, laminar near 0).
//!
//! F_f is the piston seal friction of Alleyne & Hedrick (default zero), opposing the relative velocity:
//! in extension (v > 0) it pulls the body down and the wheel up. (α, β, γ) are those of the
//! spool direction: `alpha`, `beta`, `gamma` while x_v ≥ 0 and `alpha_neg`, `beta_neg`,
//! `gamma_neg` while x_v < 0 (an asymmetric valve; the presets are symmetric), which is what the
//! region-dependent adaptation of Alleyne & Hedrick identifies.
//!
//! States x = (z_s, z_s', z_u, z_u', P_L, x_v) in m, m/s, m, m/s, Pa, m; input u is the valve
//! command in m (the steady-state spool position). |P_L| ≥ P_s is physics, not an error: the
//! orifice flow reverses there and pulls the pressure back (a fixed-step integrator can step past
//! P_s when the valve is driven hard), and the outputs report it ([`ValveOutputs`]) for the
//! metrics `supply_pressure_time` and `spool_saturation_time`.

use nalgebra::SVector;

use super::kernel::{Kernel, KernelUser};
use super::params::SealFriction;
use super::quarter_car::{CAR_STATES, car_accels_of, car_outputs_of};
use super::valve::ValveOutputs;
use super::{HydraulicParams, Outputs, Plant, QuarterCarParams, RoadSample};
use crate::num::{exp, sgn, sqrt};
use crate::signal::SignalInfo;

/// The electro-hydraulic quarter car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydraulicQuarterCar {
    /// Vehicle parameters.
    pub car: QuarterCarParams,
    /// Actuator parameters.
    pub hyd: HydraulicParams,
}

pub(crate) const STATES: [SignalInfo; 6] = [
    CAR_STATES[0],
    CAR_STATES[1],
    CAR_STATES[2],
    CAR_STATES[3],
    SignalInfo::new("p_l", "Pa", "load pressure across the piston"),
    SignalInfo::new("x_v", "m", "spool-valve displacement"),
];

pub(crate) const VALVE_INPUT: [SignalInfo; 1] = [SignalInfo::new(
    "valve_command",
    "m",
    "servo-valve command (steady-state spool position)",
)];

/// √(P_s − sgn(x_v) P_L), √Pa: the root of the pressure drop across the metering orifice of
/// the spool direction of x_v in the papers' model, which the model-inverting laws divide by.
///
/// The argument is floored at 10⁻⁹ P_s: past the supply pressure (which the plant now reaches,
/// see the module doc) the papers' model has no real root, and a law dividing by zero would send
/// an infinite command; the floor gives the largest finite opening instead.
#[inline(always)]
pub fn orifice_root(ps: f64, x_v: f64, p_l: f64) -> f64 {
    sqrt((ps - sgn(x_v) * p_l).max(1e-9 * ps))
}

/// The hydraulic coefficients of one spool direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// α, N/m⁵.
    pub alpha: f64,
    /// β, 1/s.
    pub beta: f64,
    /// γ, N/(m^(5/2) kg^(1/2)).
    pub gamma: f64,
}

impl HydraulicParams {
    /// (α, β, γ) of the region x_v ≥ 0 (`negative` false) or x_v < 0 (`negative` true).
    #[inline(always)]
    pub fn coefficients(&self, negative: bool) -> Coefficients {
        if negative {
            Coefficients {
                alpha: self.alpha_neg,
                beta: self.beta_neg,
                gamma: self.gamma_neg,
            }
        } else {
            Coefficients {
                alpha: self.alpha,
                beta: self.beta,
                gamma: self.gamma,
            }
        }
    }
}

impl SealFriction {
    /// Whether both coefficients are ±0, so that [`SealFriction::force`] is exactly +0.
    pub fn is_zero(&self) -> bool {
        ((self.coulomb.to_bits() | self.viscous.to_bits()) << 1) == 0
    }

    /// F_f(v) = F_c tanh(v / v_s) + b_f v, N, for relative velocity v = z_s' − z_u' in m/s.
    #[inline(always)]
    pub fn force(&self, v: f64) -> f64 {
        // Both coefficients ±0 (what `== 0.0` accepts) exactly when their bits without the
        // sign are zero: one integer test instead of two float compares, on every derivative.
        if self.is_zero() {
            return 0.0;
        }
        // tanh x = 1 − 2/(e^(2x) + 1): exact at both tails (e^(2x) → ∞ gives 1, → 0 gives −1)
        // and available without std.
        let tanh = 1.0 - 2.0 / (exp(2.0 * v / self.velocity) + 1.0);
        self.coulomb * tanh + self.viscous * v
    }
}

impl HydraulicQuarterCar {
    /// Orifice flow term γ x_o g(P_s − sgn(x_o) P_L), Pa/s, with the γ of x_v's region
    /// ([`super::valve::Valve::flow`]).
    #[inline(always)]
    pub fn orifice(&self, x_v: f64, p_l: f64) -> f64 {
        self.orifice_of::<false>(x_v, p_l)
    }

    /// Force on the body A P_L − F_f(z_s' − z_u'), N.
    #[inline(always)]
    pub fn body_force(&self, x: &SVector<f64, 6>) -> f64 {
        self.body_force_of::<false>(x)
    }

    /// Load-pressure rate P_L', Pa/s.
    #[inline(always)]
    pub fn pressure_rate(&self, x: &SVector<f64, 6>) -> f64 {
        self.pressure_rate_of::<false>(x)
    }

    /// Whether the model is the papers' (its [`HydraulicKernel`] leaves the absent elements out): no seal
    /// friction, a strut of spring and damper alone, an unlimited valve with the same
    /// coefficients in both spool directions (bit for bit, so selecting either is the same).
    pub fn plain(&self) -> bool {
        let h = &self.hyd;
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        h.friction.is_zero()
            && self.car.suspension.linear_strut()
            && h.valve.unlimited()
            && same(h.alpha, h.alpha_neg)
            && same(h.beta, h.beta_neg)
            && same(h.gamma, h.gamma_neg)
    }

    // The model's terms, each with a `PLAIN` variant for a [`HydraulicQuarterCar::plain`]
    // model that leaves out the tests of its absent elements: their contribution is an exact
    // identity there (a friction force of +0 subtracted, clamps to ±∞, equal coefficients), so
    // both variants give the same bits.

    #[inline(always)]
    fn coefficients_of<const PLAIN: bool>(&self, negative: bool) -> Coefficients {
        self.hyd.coefficients(!PLAIN && negative)
    }

    #[inline(always)]
    fn orifice_of<const PLAIN: bool>(&self, x_v: f64, p_l: f64) -> f64 {
        let gamma = self.coefficients_of::<PLAIN>(x_v < 0.0).gamma;
        self.hyd
            .valve
            .flow_of::<PLAIN>(gamma, self.hyd.ps, x_v, p_l)
    }

    #[inline(always)]
    fn body_force_of<const PLAIN: bool>(&self, x: &SVector<f64, 6>) -> f64 {
        if PLAIN {
            // A P_L − (+0): the same value.
            return self.hyd.area * x[4];
        }
        self.hyd.area * x[4] - self.hyd.friction.force(x[1] - x[3])
    }

    #[inline(always)]
    fn pressure_rate_of<const PLAIN: bool>(&self, x: &SVector<f64, 6>) -> f64 {
        let c = self.coefficients_of::<PLAIN>(x[5] < 0.0);
        -c.beta * x[4] - c.alpha * self.hyd.area * (x[1] - x[3])
            + self.orifice_of::<PLAIN>(x[5], x[4])
    }

    #[inline(always)]
    fn derivative_of<const PLAIN: bool>(
        &self,
        x: &SVector<f64, 6>,
        u: f64,
        road: &RoadSample,
    ) -> SVector<f64, 6> {
        let f = self.body_force_of::<PLAIN>(x);
        let (a_s, a_u) = car_accels_of::<PLAIN>(&self.car, x.as_slice(), f, road);
        let p_dot = self.pressure_rate_of::<PLAIN>(x);
        let x_v_dot = self.hyd.valve.spool_rate_of::<PLAIN>(u, x[5], self.hyd.tau);
        SVector::from([x[1], a_s, x[3], a_u, p_dot, x_v_dot])
    }

    #[inline(always)]
    fn outputs_of<const PLAIN: bool>(&self, x: &SVector<f64, 6>, road: &RoadSample) -> Outputs {
        let f = self.body_force_of::<PLAIN>(x);
        let mut y = car_outputs_of::<PLAIN>(&self.car, x.as_slice(), f, road);
        y.valve = Some(ValveOutputs {
            supply_exceeded: x[4].abs() >= self.hyd.ps,
            spool_saturated: self.hyd.valve.saturated(x[5]),
        });
        y
    }

    // The grid point's first RK4 stage and its outputs: the accelerations of `car_outputs` are
    // those of `car_accels` (the same expression on the same values), so the derivative is
    // assembled from them instead of evaluating the body's forces twice.
    #[inline(always)]
    fn derivative_outputs_of<const PLAIN: bool>(
        &self,
        x: &SVector<f64, 6>,
        u: f64,
        road: &RoadSample,
    ) -> (SVector<f64, 6>, Outputs) {
        let y = self.outputs_of::<PLAIN>(x, road);
        let p_dot = self.pressure_rate_of::<PLAIN>(x);
        let x_v_dot = self.hyd.valve.spool_rate_of::<PLAIN>(u, x[5], self.hyd.tau);
        let dx = SVector::from([
            x[1],
            y.sprung_accel,
            x[3],
            y.corners[0].wheel_accel,
            p_dot,
            x_v_dot,
        ]);
        (dx, y)
    }
}

/// The hydraulic car's kernel (`plant/kernel.rs`): with `PLAIN` (a
/// [`HydraulicQuarterCar::plain`] model) without the tests of the elements it does not have;
/// either way the grid point's first stage and outputs in one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct HydraulicKernel<'a, const PLAIN: bool>(&'a HydraulicQuarterCar);

impl<const PLAIN: bool> Kernel<6, HydraulicQuarterCar> for HydraulicKernel<'_, PLAIN> {
    #[inline(always)]
    fn derivative(&self, x: &SVector<f64, 6>, u: &f64, road: &RoadSample) -> SVector<f64, 6> {
        self.0.derivative_of::<PLAIN>(x, *u, road)
    }
    #[inline(always)]
    fn derivative_outputs(
        &self,
        x: &SVector<f64, 6>,
        u: &f64,
        road: &RoadSample,
    ) -> (SVector<f64, 6>, Outputs) {
        self.0.derivative_outputs_of::<PLAIN>(x, *u, road)
    }
}

impl Plant<6> for HydraulicQuarterCar {
    type Input = f64;
    type Road = RoadSample;

    fn states(&self) -> &'static [SignalInfo; 6] {
        &STATES
    }
    fn inputs(&self) -> &'static [SignalInfo] {
        &VALVE_INPUT
    }

    // Inlined into the engine's RK4 loop (4 calls a step): as a call, the state travels through
    // memory both ways.
    #[inline(always)]
    fn derivative(&self, x: &SVector<f64, 6>, u: &f64, road: &RoadSample) -> SVector<f64, 6> {
        self.derivative_of::<false>(x, *u, road)
    }

    // Inlined into the engine's grid-point work (once a step), as `derivative` is.
    #[inline(always)]
    fn outputs(&self, x: &SVector<f64, 6>, _u: &f64, road: &RoadSample) -> Outputs {
        self.outputs_of::<false>(x, road)
    }

    // Plain plants (every preset's) run on the plain kernel; one with friction, stops, a damper
    // table, valve limits or an asymmetric valve among them on the full model.
    fn with_kernels<U: KernelUser<6, Self, L>, const L: usize>(
        plants: [&Self; L],
        user: U,
    ) -> U::Output {
        if plants.iter().all(|p| p.plain()) {
            user.run(plants.map(HydraulicKernel::<true>))
        } else {
            user.run(plants.map(HydraulicKernel::<false>))
        }
    }

    fn input_feedthrough(&self) -> bool {
        false
    }

    fn equilibrium(&self, road: &RoadSample) -> SVector<f64, 6> {
        SVector::from([road.height, 0.0, road.height, 0.0, 0.0, 0.0])
    }
}
