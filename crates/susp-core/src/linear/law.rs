//! A static linear control law u = K_x x + K_r r read off its own [`Controller::update`] by
//! central differences, so the closed loop uses the very code the engine runs (the sky-hook
//! damper, the LQR gain with its nominal model) rather than a second, hand-written copy.
//!
//! The law sees what the engine hands it at a sample — the state, the outputs measured with
//! the held command (zero at rest) and the road — and is built afresh for every evaluation,
//! so no internal state (a held force, a rate limit) carries from one perturbation to the
//! next. A clamp (the LQR's ±F_max) is inactive at the tiny perturbations used. The sampling
//! of the law (its `rate`) is not modelled: the result is the continuous-time loop, which the
//! sampled one approaches as the rate grows.

use nalgebra::{DMatrix, SVector};

use super::jacobian::{Wheels, set_road, state_step, wheel_count};
use crate::SimError;
use crate::control::{Context, Controller};
use crate::plant::Plant;
use crate::signal::InputVector;

/// Perturbation of a road height or velocity seen by a law, m or m/s: small, so that a clamp
/// stays inactive (an LQR gain of 1e6 N/m moves the force by 1 N).
const LAW_ROAD_STEP: f64 = 1e-6;

/// Gains of a static law about rest: u ≈ K_x δx + K_r δr (road columns as in
/// [`super::PlantJacobians`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LawGains {
    /// ∂u/∂x (inputs × N).
    pub k_x: DMatrix<f64>,
    /// ∂u/∂r (inputs × 2 wheels).
    pub k_r: DMatrix<f64>,
}

/// The gains of the law built by `make` on `plant` (module doc).
///
/// # Errors
///
/// The law's own error at an update.
pub fn law_gains<const N: usize, P, L>(
    plant: &P,
    mut make: impl FnMut() -> L,
) -> Result<LawGains, SimError>
where
    P: Plant<N>,
    P::Road: Wheels,
    L: Controller<N, P>,
{
    let flat = P::Road::default();
    let x0 = plant.equilibrium(&flat);
    let u0 = P::Input::default();
    let m = u0.as_slice().len();
    let mut eval = |x: &SVector<f64, N>, r: &P::Road| -> Result<Vec<f64>, SimError> {
        let y = plant.outputs(x, &u0, r);
        let cx = Context {
            t: 0.0,
            dt: 0.0,
            x,
            y: &y,
            road: r,
        };
        Ok(make().update(&cx)?.as_slice().to_vec())
    };
    let states = plant.states();
    let mut k_x = DMatrix::zeros(m, N);
    for j in 0..N {
        let h = state_step(x0[j], states[j].unit);
        let (mut xp, mut xm) = (x0, x0);
        xp[j] += h;
        xm[j] -= h;
        let (p, q) = (eval(&xp, &flat)?, eval(&xm, &flat)?);
        for i in 0..m {
            k_x[(i, j)] = (p[i] - q[i]) / (2.0 * h);
        }
    }
    let roads = 2 * wheel_count::<P::Road>();
    let mut k_r = DMatrix::zeros(m, roads);
    for k in 0..roads {
        let at = |h: f64| {
            let mut r = flat;
            set_road(&mut r, k, h);
            r
        };
        let h = LAW_ROAD_STEP;
        let (p, q) = (eval(&x0, &at(h))?, eval(&x0, &at(-h))?);
        for i in 0..m {
            k_r[(i, k)] = (p[i] - q[i]) / (2.0 * h);
        }
    }
    Ok(LawGains { k_x, k_r })
}
