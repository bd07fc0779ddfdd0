//! Force-actuator dynamics at every corner of a corner model (the quarter car's one corner, the
//! half and full car's each): saturation, a first-order lag and a rate limit, the same at each
//! corner.
//!
//! The controller commands f_cᵢ (N); the force acting on the body and the wheel is fᵢ:
//!
//! ```text
//! ideal        fᵢ = sat(f_cᵢ)                                  (τ = 0: no state)
//! lagged       fᵢ' = clamp((sat(f_cᵢ) − fᵢ) / τ, −Ḟ_max, Ḟ_max)   (τ > 0: one state per corner)
//! sat(f) = clamp(f, −F_max, F_max)
//! ```
//!
//! τ (s) is the actuator's time constant (a force loop of bandwidth 1/(2πτ) Hz), F_max (N) its
//! force limit and Ḟ_max (N/s) its slew-rate limit. The rate limit acts on the lag's state, so
//! it needs τ > 0; with a step command it gives the textbook response: a ramp at Ḟ_max until
//! the remaining error is τ Ḟ_max, then the exponential approach. |fᵢ| ≤ F_max holds at all
//! times when it holds at the start, since fᵢ only moves towards sat(f_cᵢ).
//!
//! [`Actuated`] wraps any [`CornerModel`] with these dynamics; its state is the model's
//! followed by the C force states when lagged (`M = N + C`), or the model's alone (`M = N`).
//! IFAC 2008 and the quarter-car papers assume ideal actuators; the lag and limits are the
//! issue's extension.

use nalgebra::SVector;

use super::corner::{
    CornerInput, CornerModel, CornerMotion, CornerParams, LinearTyre, MultiCorner,
};
use super::{Outputs, Plant, RoadSample};
use crate::SimError;
use crate::num::clamp;
use crate::signal::{InputVector, SignalInfo};

/// Actuator dynamics shared by the corners of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerActuator {
    /// Time constant τ of the first-order lag, s (0: no lag).
    pub tau: f64,
    /// Force limit F_max, N (infinite: no saturation).
    pub force_max: f64,
    /// Slew-rate limit Ḟ_max, N/s (infinite: none; finite only with τ > 0).
    pub rate_max: f64,
}

impl CornerActuator {
    /// Ideal actuators: fᵢ = f_cᵢ.
    pub const IDEAL: CornerActuator = CornerActuator {
        tau: 0.0,
        force_max: f64::INFINITY,
        rate_max: f64::INFINITY,
    };

    /// Whether the force is a state (τ > 0).
    pub fn lagged(&self) -> bool {
        self.tau > 0.0
    }

    /// sat(f) = clamp(f, −F_max, F_max), N.
    #[inline(always)]
    pub fn saturate(&self, f: f64) -> f64 {
        clamp(f, -self.force_max, self.force_max)
    }

    /// Force rate f' of a lagged actuator at force `f` under command `command`, N/s.
    #[inline(always)]
    pub fn rate(&self, command: f64, f: f64) -> f64 {
        clamp(
            (self.saturate(command) - f) / self.tau,
            -self.rate_max,
            self.rate_max,
        )
    }
}

/// Names of the force states, corners 1..4 (a model with C corners uses the first C).
pub const FORCE_STATES: [SignalInfo; 4] = [
    SignalInfo::new("f_1", "N", "actuator force of corner 1 (lag state)"),
    SignalInfo::new("f_2", "N", "actuator force of corner 2 (lag state)"),
    SignalInfo::new("f_3", "N", "actuator force of corner 3 (lag state)"),
    SignalInfo::new("f_4", "N", "actuator force of corner 4 (lag state)"),
];

/// `states` followed by the first M − N [`FORCE_STATES`]: the state names of a lagged model.
pub(crate) const fn with_force_states<const N: usize, const M: usize>(
    states: &[SignalInfo; N],
) -> [SignalInfo; M] {
    let mut out = [FORCE_STATES[0]; M];
    let mut i = 0;
    while i < M {
        out[i] = if i < N {
            states[i]
        } else {
            FORCE_STATES[i - N]
        };
        i += 1;
    }
    out
}

/// A corner model `P` (N states, C corners: the quarter car's one, the half and full car's)
/// driven through [`CornerActuator`]s; as a [`Plant<M>`] it has M = N states (no lag) or
/// M = N + C (lagged), chosen by the caller. Its input and road are the model's (the quarter
/// car's one force `f64`, a multi-corner model's `[f64; C]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuated<P, const N: usize, const C: usize> {
    /// The vehicle model.
    pub plant: P,
    /// The corners' actuator.
    pub actuator: CornerActuator,
}

impl<P, const N: usize, const C: usize> Actuated<P, N, C>
where
    P: CornerModel<N, C>,
{
    /// `plant` with `actuator` at every corner.
    pub fn new(plant: P, actuator: CornerActuator) -> Self {
        Self { plant, actuator }
    }

    /// The model's own states of `x`.
    #[inline(always)]
    fn inner<const M: usize>(x: &SVector<f64, M>) -> SVector<f64, N> {
        const { assert!(M == N || M == N + C, "M is N or N + C") };
        SVector::<f64, N>::from_fn(|i, _| x[i])
    }

    /// The forces acting at the corners: the lag states, or the saturated commands.
    #[inline(always)]
    fn forces<const M: usize>(&self, x: &SVector<f64, M>, u: &[f64; C]) -> [f64; C] {
        core::array::from_fn(|i| {
            if M > N {
                x[N + i]
            } else {
                self.actuator.saturate(u[i])
            }
        })
    }
}

impl<P, const N: usize, const C: usize, const M: usize> Plant<M> for Actuated<P, N, C>
where
    P: CornerModel<N, C>,
{
    type Input = P::Input;
    type Road = P::Road;

    fn states(&self) -> &'static [SignalInfo; M] {
        self.plant
            .states_with_forces()
            .get(..M)
            .and_then(|s| s.try_into().ok())
            .expect("states_with_forces lists the N model states and C force states")
    }

    fn inputs(&self) -> &'static [SignalInfo] {
        self.plant.inputs()
    }

    #[inline]
    fn derivative(&self, x: &SVector<f64, M>, u: &P::Input, road: &P::Road) -> SVector<f64, M> {
        let u = u.corners();
        let f = self.forces(x, &u);
        let inner = self
            .plant
            .derivative(&Self::inner(x), &P::Input::from_corners(f), road);
        SVector::<f64, M>::from_fn(|i, _| {
            if i < N {
                inner[i]
            } else {
                self.actuator.rate(u[i - N], f[i - N])
            }
        })
    }

    fn outputs(&self, x: &SVector<f64, M>, u: &P::Input, road: &P::Road) -> Outputs {
        let f = self.forces(x, &u.corners());
        self.plant
            .outputs(&Self::inner(x), &P::Input::from_corners(f), road)
    }

    fn input_feedthrough(&self) -> bool {
        M == N && self.plant.input_feedthrough()
    }

    /// The model's equilibrium with the actuators at rest (zero force).
    fn equilibrium(&self, road: &P::Road) -> SVector<f64, M> {
        let inner = self.plant.equilibrium(road);
        SVector::<f64, M>::from_fn(|i, _| if i < N { inner[i] } else { 0.0 })
    }

    super::forward_derived!();

    fn check(&self, time: f64, x: &SVector<f64, M>) -> Result<(), SimError> {
        super::check_finite(time, x, self.states())?;
        self.plant.check(time, &Self::inner(x))
    }
}

impl<P, const N: usize, const C: usize, const M: usize> CornerModel<M, C> for Actuated<P, N, C>
where
    P: CornerModel<N, C>,
{
    fn body_mass(&self) -> f64 {
        self.plant.body_mass()
    }
    fn heave(&self, x: &SVector<f64, M>) -> (f64, f64) {
        self.plant.heave(&Self::inner(x))
    }
    fn motion(&self, x: &SVector<f64, M>) -> CornerMotion<C> {
        self.plant.motion(&Self::inner(x))
    }
    fn states_with_forces(&self) -> &'static [SignalInfo] {
        self.plant.states_with_forces()
    }
    fn tyres(&self) -> [LinearTyre; C] {
        self.plant.tyres()
    }
}

impl<P, const N: usize, const C: usize, const M: usize> MultiCorner<M, C> for Actuated<P, N, C>
where
    P: MultiCorner<N, C>,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    fn corners(&self) -> &[CornerParams; C] {
        self.plant.corners()
    }
}
