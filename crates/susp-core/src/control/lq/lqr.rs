//! Discrete LQR state feedback of any sampled LQ model ([`LqModel`]: the quarter car, the
//! multi-corner models), each force clamped to the force limit: the unconstrained optimum of
//! the same sampled problem the `mpc` controller solves, f = sat_{F_max}(−K x̃).

use nalgebra::SVector;

use crate::SimError;
#[cfg(feature = "std")]
use crate::control::lq::car::LqWeights;
use crate::control::lq::model::LqModel;
use crate::control::lq::outer::{LqLaw, TRACKING_SIGNALS, concat};
use crate::control::two_loop::DEMAND_SIGNALS;
use crate::control::{Context, Controller};
#[cfg(feature = "std")]
use crate::linalg::RiccatiError;
use crate::plant::corner::MultiCorner;
use crate::plant::{Actuated, QuarterCar, RoadSample};
#[cfg(feature = "std")]
use crate::plant::{CornerModel, QuarterCarParams, Wheels};
use crate::signal::{InputVector, SignalInfo};

/// Clamped discrete LQR.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lqr<const N: usize, const C: usize> {
    lq: LqModel<N, C>,
    force_max: f64,
    /// The last unclamped forces −K x̃, N.
    forces: SVector<f64, C>,
}

impl<const N: usize, const C: usize> Lqr<N, C> {
    /// LQR of an already designed model `lq` (the scenario parser solves the DARE while
    /// validating the weights and keeps it), each force saturated at ±`force_max` N.
    pub fn designed(lq: LqModel<N, C>, force_max: f64) -> Self {
        Self {
            lq,
            force_max,
            forces: SVector::zeros(),
        }
    }

    /// The discrete problem.
    pub fn model(&self) -> &LqModel<N, C> {
        &self.lq
    }

    /// The clamped forces from model state `xt`, N.
    pub fn command(&mut self, xt: &SVector<f64, N>) -> SVector<f64, C> {
        self.forces = self.lq.lqr_forces(xt);
        self.forces
            .map(|f| f.clamp(-self.force_max, self.force_max))
    }
}

#[cfg(feature = "std")]
impl<const N: usize, const C: usize> Lqr<N, C> {
    /// LQR of the corner model `plant` (the controller's model, [`LqModel::linearised`]) with
    /// `weights`, sampled at `rate` Hz, saturated at ±`force_max` N.
    ///
    /// # Errors
    ///
    /// The DARE's error when the weights make the problem ill posed.
    pub fn linearised<P>(
        plant: &P,
        weights: &LqWeights,
        rate: f64,
        force_max: f64,
    ) -> Result<Self, RiccatiError>
    where
        P: CornerModel<N, C>,
        P::Road: Wheels,
    {
        Ok(Self::designed(
            LqModel::linearised(plant, weights, 1.0 / rate)?,
            force_max,
        ))
    }
}

#[cfg(feature = "std")]
impl Lqr<4, 1> {
    /// LQR of the nominal quarter car `p` ([`Lqr::linearised`] of [`QuarterCar`]) with
    /// `weights`, sampled at `rate` Hz, saturated at ±`force_max` N.
    ///
    /// # Errors
    ///
    /// The DARE's error when the weights make the problem ill posed.
    pub fn new(
        p: &QuarterCarParams,
        weights: &LqWeights,
        rate: f64,
        force_max: f64,
    ) -> Result<Self, RiccatiError> {
        Self::linearised(&QuarterCar { p: *p }, weights, rate, force_max)
    }
}

const SIGNALS: [SignalInfo; 1] = [SignalInfo::new("f_lqr", "N", "unclamped LQR force −K x̃")];

impl LqLaw for Lqr<4, 1> {
    const SIGNALS: &'static [SignalInfo] = &SIGNALS;
    const TWO_LOOP_SIGNALS: &'static [SignalInfo] = &concat::<4>(&DEMAND_SIGNALS, &SIGNALS);
    const TRACKING_SIGNALS: &'static [SignalInfo] = &concat::<5>(&TRACKING_SIGNALS, &SIGNALS);

    fn force(&mut self, _t: f64, xi: &SVector<f64, 4>) -> f64 {
        self.command(&QuarterCar::rest_deviation(xi))[0]
    }
    fn signal_values(&self, out: &mut [f64]) {
        out[0] = self.forces[0];
    }
}

/// The LQR of the linear quarter car's plants (`$n` states): the car itself, and the car behind
/// its corner actuator (`Actuated`: 4 states when it only saturates, 5 with the lag state,
/// which its [`LqModel::linearised`] then includes).
macro_rules! quarter_lqr {
    ([$($generics:tt)*] $n:tt, $plant:ty) => {
        impl<$($generics)*> Controller<$n, $plant> for Lqr<$n, 1> {
            fn update(&mut self, cx: &Context<'_, $n, $plant>) -> Result<f64, SimError> {
                let road = core::slice::from_ref(cx.road);
                Ok(self.command(&self.lq.deviation(cx.x, road))[0])
            }
            fn signals(&self) -> &'static [SignalInfo] {
                &SIGNALS
            }
            fn signal_values(&self, out: &mut [f64]) {
                out[0] = self.forces[0];
            }
            fn desired_force(&self) -> Option<f64> {
                Some(self.forces[0])
            }
        }
    };
}

quarter_lqr!([] 4, QuarterCar);
quarter_lqr!([const M: usize] M, Actuated<QuarterCar, 4, 1>);

impl<P, const N: usize, const C: usize> Controller<N, P> for Lqr<N, C>
where
    P: MultiCorner<N, C>,
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<[f64; C], SimError> {
        Ok(self.command(&self.lq.deviation(cx.x, cx.road)).into())
    }
    fn signals(&self) -> &'static [SignalInfo] {
        &[]
    }
    fn signal_values(&self, _out: &mut [f64]) {}
}
