//! Full-state feedback with a given gain matrix K (C inputs × N states), on any plant, with an
//! optional feed-forward K_r of the road under the wheels:
//!
//! ```text
//! u = sat_{u_max}(−K x̃ − K_r ρ),   x̃ = x − x_rest(r) = x − x₀ − M r,
//! K_r ρ = K_h (z_r1 … z_rC) + K_v (z_r1' … z_rC')
//! ```
//!
//! with x the plant's state in its own order (`Plant::states`, printed by `susp list --model`),
//! r the road heights under the C wheels (m) and x_rest(r) the plant's static equilibrium on
//! them (`Plant::equilibrium`; x₀ on a flat road, column j of M the rest state per metre of
//! wheel j's height — exact, the equilibria of every model are linear in the road heights).
//! This is the coordinate of the `lqr` law (its quarter-car ξ = (z_s − z_u, z_s', z_u − z_r,
//! z_u') is a fixed linear map of x̃, its multi-corner x̃ the same x − M r), and of
//! `susp.linearize`, whose A, B are those of x − x₀ at rest: a K designed on them (by
//! `susp.lqr`, `susp.dlqr` or any other method) runs unchanged. ρ holds the road height (m)
//! and velocity (m/s) under each of the C wheels, the road columns of `susp.linearize`'s B
//! (`road_height_i`, `road_velocity_i`), so K_h and K_v are in input units per m and per m/s:
//! a preview-free disturbance feed-forward (e.g. cancelling the road's force through the
//! tyre). The command u has the plant's input unit (force in N, valve
//! command in m) and is clamped to ±u_max when one is given.

use nalgebra::{SMatrix, SVector};

use super::{Context, Controller};
use crate::SimError;
use crate::plant::{Plant, Wheels};
use crate::signal::InputVector;

/// u = sat(−K (x − x_rest(r)) − K_r ρ) on a plant with N states, C inputs and C wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateFeedback<const N: usize, const C: usize> {
    k: SMatrix<f64, C, N>,
    x0: SVector<f64, N>,
    rest: SMatrix<f64, N, C>,
    /// The feed-forward (K_h of the heights, K_v of the velocities), when there is one.
    feedforward: Option<(SMatrix<f64, C, C>, SMatrix<f64, C, C>)>,
    limit: f64,
}

impl<const N: usize, const C: usize> StateFeedback<N, C> {
    /// The feedback `k` (command units per state unit) on `plant`'s state relative to its rest
    /// state on the current road, clamped to ±`limit` (`f64::INFINITY`: unclamped).
    ///
    /// The plant must have one wheel per input (every model of the scenarios does); a wheel
    /// past the inputs' count is not read.
    pub fn new<P: Plant<N>>(plant: &P, k: SMatrix<f64, C, N>, limit: f64) -> Self
    where
        P::Road: Wheels,
    {
        let flat = P::Road::default();
        let x0 = plant.equilibrium(&flat);
        let mut rest = SMatrix::<f64, N, C>::zeros();
        for j in 0..C.min(flat.wheels().len()) {
            let mut r = flat;
            r.wheels_mut()[j].height = 1.0;
            rest.set_column(j, &(plant.equilibrium(&r) - x0));
        }
        Self {
            k,
            x0,
            rest,
            feedforward: None,
            limit,
        }
    }

    /// The law with the road feed-forward K_r = [`heights` `velocities`]: −K_h (z_r1 … z_rC)
    /// − K_v (z_r1' … z_rC') added to the command (input units per m and per m/s).
    pub fn with_feedforward(
        mut self,
        heights: SMatrix<f64, C, C>,
        velocities: SMatrix<f64, C, C>,
    ) -> Self {
        self.feedforward = Some((heights, velocities));
        self
    }

    /// The gain K.
    pub fn gain(&self) -> &SMatrix<f64, C, N> {
        &self.k
    }

    /// x̃ = x − x₀ − M r: the state relative to the rest state on the road `road`.
    pub fn deviation<R: Wheels>(&self, x: &SVector<f64, N>, road: &R) -> SVector<f64, N> {
        let w = road.wheels();
        let r = SVector::<f64, C>::from_fn(|j, _| w.get(j).map_or(0.0, |s| s.height));
        x - self.x0 - self.rest * r
    }
}

impl<const N: usize, const C: usize, P: Plant<N>> Controller<N, P> for StateFeedback<N, C>
where
    P::Road: Wheels,
{
    fn update(&mut self, cx: &Context<'_, N, P>) -> Result<P::Input, SimError> {
        let mut u = -(self.k * self.deviation(cx.x, cx.road));
        if let Some((kh, kv)) = &self.feedforward {
            let w = cx.road.wheels();
            let at = |f: fn(&crate::plant::RoadSample) -> f64| {
                SVector::<f64, C>::from_fn(|j, _| w.get(j).map_or(0.0, f))
            };
            u -= kh * at(|s| s.height) + kv * at(|s| s.velocity);
        }
        let mut out = P::Input::default();
        for (o, v) in out.as_mut_slice().iter_mut().zip(u.iter()) {
            *o = v.clamp(-self.limit, self.limit);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{LqModel, LqWeights};
    use crate::plant::params::ALLEYNE_HEDRICK;
    use crate::plant::{QuarterCar, RoadSample};

    /// On the quarter car x̃ = (z_s − z_r, z_s', z_u − z_r, z_u'): the state-feedback law with
    /// the lqr design's gain K gives the lqr force −K x̃ of the design's own rest map (two
    /// independent ways to the same coordinates: the plant's equilibrium, M = −A⁻¹G).
    #[test]
    fn quarter_car_deviation_maps_to_the_lqr_coordinates() {
        let car = QuarterCar {
            p: ALLEYNE_HEDRICK.car,
        };
        let w = LqWeights {
            accel: 1.0,
            travel: 1e3,
            tyre: 1e4,
            force: 1e-8,
        };
        let lq = LqModel::linearised(&car, &w, 1e-3).unwrap();
        let sf = StateFeedback::new(&car, lq.k, f64::INFINITY);
        let x = SVector::<f64, 4>::new(0.013, -0.2, 0.004, 0.7);
        let road = RoadSample {
            height: 0.0021,
            velocity: 0.3,
        };
        let want = lq.lqr_forces(&lq.deviation(&x, &[road]))[0];
        let got = -(sf.gain() * sf.deviation(&x, &road))[0];
        assert!((got - want).abs() <= 1e-12 * want.abs(), "{got} vs {want}");
        assert_eq!(
            sf.deviation(&x, &road),
            SVector::<f64, 4>::new(0.013 - 0.0021, -0.2, 0.004 - 0.0021, 0.7)
        );
    }

    #[test]
    fn command_is_clamped_to_the_limit() {
        let car = QuarterCar {
            p: ALLEYNE_HEDRICK.car,
        };
        let mut sf = StateFeedback::new(&car, SMatrix::<f64, 1, 4>::new(1e6, 0.0, 0.0, 0.0), 50.0);
        let x = SVector::<f64, 4>::new(0.01, 0.0, 0.0, 0.0);
        let y = car.outputs(&x, &0.0, &RoadSample::default());
        let cx = Context {
            t: 0.0,
            dt: 0.0,
            x: &x,
            y: &y,
            road: &RoadSample::default(),
        };
        assert_eq!(
            Controller::<4, QuarterCar>::update(&mut sf, &cx).unwrap(),
            -50.0
        );
    }
}
