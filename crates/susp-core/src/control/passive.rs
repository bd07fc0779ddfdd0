//! Passive suspension: no actuator force.

use super::{Context, Controller};
use crate::SimError;
use crate::plant::Plant;

/// Commands zero. On plants whose actuator is a dynamic system (the hydraulic car) the engine
/// removes the actuator altogether, so that "passive" means spring and damper only.
#[derive(Debug, Clone, Copy, Default)]
pub struct Passive;

impl<const N: usize, P: Plant<N>> Controller<N, P> for Passive {
    fn update(&mut self, _cx: &Context<'_, N, P>) -> Result<P::Input, SimError> {
        Ok(P::Input::default())
    }
    fn command_at(&self, _t: f64) -> Option<P::Input> {
        Some(P::Input::default())
    }
}
