//! Per-corner ideal sky-hook for multi-corner models: every actuator applies
//! f_i = −c_sky z_si', a damper from its body corner to the inertial frame (Karnopp; the
//! quarter-car law of `skyhook.rs` applied corner by corner, as the full-vehicle baseline).

use core::marker::PhantomData;

use crate::SimError;
use crate::control::{Context, Controller};
use crate::plant::RoadSample;
use crate::plant::corner::MultiCorner;
use crate::signal::InputVector;

/// Sky-hook damping at each corner of a multi-corner plant `P`.
#[derive(Debug, Clone, Copy)]
pub struct CornerSkyhook<P, const C: usize> {
    /// Sky-hook damping c_sky per corner, N s/m.
    pub c_sky: f64,
    /// The controller's model of the vehicle, for the corner geometry.
    plant: P,
    corners: PhantomData<[f64; C]>,
}

impl<P, const C: usize> CornerSkyhook<P, C> {
    /// A sky-hook damper of `c_sky` N s/m at every corner of `plant` (its nominal model).
    pub fn new(c_sky: f64, plant: P) -> Self {
        Self {
            c_sky,
            plant,
            corners: PhantomData,
        }
    }
}

impl<const N: usize, const C: usize, P: MultiCorner<N, C>> Controller<N, P> for CornerSkyhook<P, C>
where
    [f64; C]: InputVector,
    [RoadSample; C]: Default,
{
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<[f64; C], SimError> {
        // Body corner velocities follow from the state and the corner geometry.
        let m = self.plant.motion(cx.x);
        Ok(m.vs.map(|v| -self.c_sky * v))
    }
}
