//! The MPC's look-ahead road sensor, one per model: each wheel's road (its own instance of the
//! scenario's road — the rear wheels of a multi-corner model see the front profile delayed)
//! read at t + jT for j = 0 … n, with optional seeded Gaussian height noise (ChaCha8, drawn
//! sample by sample, wheel by wheel) on the samples ahead (j ≥ 1). The height under the wheel
//! (j = 0) is measured exactly.

use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::plant::RoadSample;
use crate::road::Road;

/// A look-ahead sensor on every wheel (module doc).
pub struct Preview<const C: usize> {
    road: Box<dyn FnMut(f64) -> [RoadSample; C] + Send>,
    noise: Option<(Normal<f64>, ChaCha8Rng)>,
}

impl<const C: usize> Preview<C> {
    /// A sensor reading the per-wheel `road` exactly (`noise` = 0) or with Gaussian height noise
    /// of standard deviation `noise` m drawn from a ChaCha8 stream seeded with `seed`.
    pub fn new(road: Box<dyn FnMut(f64) -> [RoadSample; C] + Send>, noise: f64, seed: u64) -> Self {
        let noise = (noise > 0.0).then(|| {
            (
                Normal::new(0.0, noise).expect("noise is finite and positive"),
                ChaCha8Rng::seed_from_u64(seed),
            )
        });
        Self { road, noise }
    }

    /// Heights r_j at t + jT (T = `period`, s) into `r[j]` for j = 0 … n, m.
    pub fn heights(&mut self, t: f64, period: f64, n: usize, r: &mut [SVector<f64, C>]) {
        let now = (self.road)(t);
        r[0] = SVector::from_fn(|i, _| now[i].height);
        for (j, rj) in r.iter_mut().enumerate().skip(1).take(n) {
            let s = (self.road)(t + j as f64 * period);
            for i in 0..C {
                rj[i] = s[i].height;
                if let Some((dist, rng)) = self.noise.as_mut() {
                    rj[i] += dist.sample(rng);
                }
            }
        }
    }
}

impl Preview<1> {
    /// The sensor of a one-wheel model on `road`; `noise` and `seed` as in [`Preview::new`].
    pub fn of_road(mut road: Box<dyn Road + Send>, noise: f64, seed: u64) -> Self {
        Self::new(Box::new(move |t| [road.sample(t)]), noise, seed)
    }
}
