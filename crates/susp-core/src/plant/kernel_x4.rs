//! The plain kernels of the quarter cars in f64×4 lanes ([`KernelX4`]): four samples of a
//! parameter study, one per lane, evaluated by one instruction stream (`engine/lanes.rs`).
//!
//! Each is the scalar kernel's expression in its order, written over `f64x4` (lane j plant j's
//! parameters), so lane j is [`Kernel::derivative`](super::Kernel::derivative) of plant j bit
//! for bit (`tests/kernels.rs` checks every lane against the scalar kernel):
//!
//! ```text
//! linear car (QuarterCarKernel<true>)   x' = (z_s', (u − P)/m_s, z_u', (P − F_t − u)/m_u)
//! hydraulic car (HydraulicKernel<true>) F = A P_L, then as the linear car with u = F, and
//!     P_L' = (−β) P_L − (α A)(z_s' − z_u') + (γ x_v) g(P_s − sgn(x_v) P_L),  x_v' = (u − x_v)/τ
//! P   = k_s (z_s − z_u) + b_s (z_s' − z_u')                           (linear strut)
//! F_t = min(k_t (z_u − z_r) + b_t (z_u' − z_r'), W)  unilateral tyre; without the min, bilateral
//! ```
//!
//! with g the orifice function of [`super::valve`] and W = (m_s + m_u) g the static load. The
//! scalar branches (the tyre's contact, sgn, the orifice's laminar band) become selects of
//! the value the branch takes; the laminar polynomial is only evaluated when a lane is inside
//! its band.

use wide::f64x4;

use super::kernel::KernelX4;
use super::quarter_car::{quarter_outputs, static_load};
use super::valve::{Valve, ValveOutputs};
use super::{HydraulicQuarterCar, Outputs, QuarterCar, QuarterCarParams, RoadSample, TyreContact};

/// Lane j of each: plant j's value.
fn lanes<T>(plants: &[T; 4], f: impl Fn(&T) -> f64) -> f64x4 {
    f64x4::new([f(&plants[0]), f(&plants[1]), f(&plants[2]), f(&plants[3])])
}

/// sgn x of [`crate::num::sgn`]: +1 where x ≥ 0, −1 elsewhere (NaN included).
#[inline(always)]
fn sgn(x: f64x4) -> f64x4 {
    x.simd_ge(f64x4::ZERO)
        .bitselect(f64x4::ONE, f64x4::splat(-1.0))
}

/// The mechanics of four quarter cars with a linear strut
/// ([`super::Suspension::linear_strut`]).
#[derive(Debug, Clone, Copy)]
struct CarX4 {
    ms: f64x4,
    mu: f64x4,
    ks: f64x4,
    bs: f64x4,
    kt: f64x4,
    bt: f64x4,
    /// Static load W, N.
    w: f64x4,
    /// All bits set in the lanes of a unilateral tyre.
    unilateral: f64x4,
}

impl CarX4 {
    fn new(cars: [&QuarterCarParams; 4]) -> Option<Self> {
        if !cars.iter().all(|c| c.suspension.linear_strut()) {
            return None;
        }
        let unilateral = |c: &&QuarterCarParams| {
            let bits = u64::from(c.suspension.contact == TyreContact::Unilateral).wrapping_neg();
            f64::from_bits(bits)
        };
        Some(Self {
            ms: lanes(&cars, |c| c.ms),
            mu: lanes(&cars, |c| c.mu),
            ks: lanes(&cars, |c| c.ks),
            bs: lanes(&cars, |c| c.bs),
            kt: lanes(&cars, |c| c.kt),
            bt: lanes(&cars, |c| c.bt),
            w: lanes(&cars, |c| static_load(c)),
            unilateral: lanes(&cars, unilateral),
        })
    }

    /// (z_s'', z_u'') under the force `f` on the body (and its reaction on the wheel), as
    /// `quarter_car::car_accels_of::<true>`, and the tyre force F_t.
    #[inline(always)]
    fn accels(&self, x: &[f64x4], f: f64x4, road: &RoadSample) -> [f64x4; 3] {
        let (zs, vs, zu, vu) = (x[0], x[1], x[2], x[3]);
        let susp = self.ks * (zs - zu) + self.bs * (vs - vu);
        let linear = self.kt * (zu - f64x4::splat(road.height))
            + self.bt * (vu - f64x4::splat(road.velocity));
        // TyreContact::force: `if linear < W { linear } else { W }` where unilateral.
        let capped = linear.simd_lt(self.w).bitselect(linear, self.w);
        let tyre = self.unilateral.bitselect(capped, linear);
        [(f - susp) / self.ms, (susp - tyre - f) / self.mu, tyre]
    }

    /// Lane j's outputs, as `quarter_car::car_outputs_of::<true>` gives them, from the
    /// derivative's values: the force `f`, and `accels`' accelerations and tyre force.
    #[inline(always)]
    fn outputs(
        &self,
        j: usize,
        x: &[f64x4],
        road: &RoadSample,
        f: f64x4,
        at: [f64x4; 3],
    ) -> Outputs {
        let lane = |v: f64x4| v.to_array()[j];
        let [a_s, a_u, tyre] = at.map(lane);
        // A linear strut has no stops.
        let loads = [tyre, lane(self.w), 0.0];
        quarter_outputs(
            [x[0], x[1], x[2], x[3]].map(lane),
            road,
            lane(f),
            loads,
            (a_s, a_u),
        )
    }
}

/// Four plain linear quarter cars: `QuarterCarKernel::<true>` lane by lane.
#[derive(Debug, Clone, Copy)]
pub struct QuarterCarX4(CarX4);

impl KernelX4<4, QuarterCar> for QuarterCarX4 {
    fn new(plants: [&QuarterCar; 4]) -> Option<Self> {
        CarX4::new(plants.map(|p| &p.p)).map(Self)
    }

    #[inline(always)]
    fn derivative(&self, x: &[f64x4; 4], u: &[f64; 4], road: &RoadSample) -> [f64x4; 4] {
        self.derivative_outputs(x, u, road, |_, _| {})
    }

    #[inline(always)]
    fn derivative_outputs(
        &self,
        x: &[f64x4; 4],
        u: &[f64; 4],
        road: &RoadSample,
        mut each: impl FnMut(usize, &Outputs),
    ) -> [f64x4; 4] {
        let f = f64x4::new(*u);
        let at = self.0.accels(x, f, road);
        for j in 0..4 {
            each(j, &self.0.outputs(j, x, road, f, at));
        }
        [x[1], at[0], x[3], at[1]]
    }
}

/// Four plain hydraulic quarter cars ([`HydraulicQuarterCar::plain`]):
/// `HydraulicKernel::<true>` lane by lane.
#[derive(Debug, Clone, Copy)]
pub struct HydraulicX4 {
    car: CarX4,
    area: f64x4,
    /// −β (the scalar kernel negates β, then multiplies).
    neg_beta: f64x4,
    /// α A (the scalar kernel multiplies α by A first).
    alpha_area: f64x4,
    gamma: f64x4,
    ps: f64x4,
    tau: f64x4,
    /// The laminar band's half-width Δp_t, Pa, and 4 √Δp_t.
    transition: f64x4,
    band_root: f64x4,
    /// Each lane's valve (for its outputs).
    valves: [Valve; 4],
}

impl KernelX4<6, HydraulicQuarterCar> for HydraulicX4 {
    fn new(plants: [&HydraulicQuarterCar; 4]) -> Option<Self> {
        if !plants.iter().all(|p| p.plain()) {
            return None;
        }
        let hyd = plants.map(|p| p.hyd);
        Some(Self {
            car: CarX4::new(plants.map(|p| &p.car))?,
            area: lanes(&hyd, |h| h.area),
            neg_beta: lanes(&hyd, |h| -h.beta),
            alpha_area: lanes(&hyd, |h| h.alpha * h.area),
            gamma: lanes(&hyd, |h| h.gamma),
            ps: lanes(&hyd, |h| h.ps),
            tau: lanes(&hyd, |h| h.tau),
            transition: lanes(&hyd, |h| h.valve.transition),
            band_root: lanes(&hyd, |h| 4.0 * crate::num::sqrt(h.valve.transition)),
            valves: hyd.map(|h| h.valve),
        })
    }

    #[inline(always)]
    fn derivative(&self, x: &[f64x4; 6], u: &[f64; 4], road: &RoadSample) -> [f64x4; 6] {
        self.derivative_outputs(x, u, road, |_, _| {})
    }

    /// The outputs as `HydraulicQuarterCar::outputs_of::<true>`: the car's, and the valve's.
    #[inline(always)]
    fn derivative_outputs(
        &self,
        x: &[f64x4; 6],
        u: &[f64; 4],
        road: &RoadSample,
        mut each: impl FnMut(usize, &Outputs),
    ) -> [f64x4; 6] {
        let (p_l, x_v) = (x[4], x[5]);
        let f = self.area * p_l;
        let at = self.car.accels(x, f, road);
        let [a_s, a_u, _] = at;
        // Valve::root of Δp = P_s − sgn(x_v) P_L: the signed square root outside the band.
        let dp = self.ps - sgn(x_v) * p_l;
        let abs = dp.abs();
        let turbulent = abs.simd_ge(self.transition);
        let mut root = sgn(dp) * abs.sqrt();
        if !turbulent.all() {
            let r = dp / self.transition;
            let laminar = dp / self.band_root * (f64x4::splat(5.0) - r * r);
            root = turbulent.bitselect(root, laminar);
        }
        let p_dot = self.neg_beta * p_l - self.alpha_area * (x[1] - x[3]) + self.gamma * x_v * root;
        let x_v_dot = (f64x4::new(*u) - x_v) / self.tau;
        for j in 0..4 {
            let mut y = self.car.outputs(j, x, road, f, at);
            let (p_l, x_v) = (p_l.to_array()[j], x_v.to_array()[j]);
            y.valve = Some(ValveOutputs {
                supply_exceeded: p_l.abs() >= self.ps.to_array()[j],
                spool_saturated: self.valves[j].saturated(x_v),
            });
            each(j, &y);
        }
        [x[1], a_s, x[3], a_u, p_dot, x_v_dot]
    }
}
