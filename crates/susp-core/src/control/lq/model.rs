//! The one sampled linear-quadratic model every LQ law runs on: N states, C actuator forces,
//! C wheels. Every corner model — the quarter car, the half and full car, any of them behind
//! corner actuators — gets it from the one shared linearisation ([`LqModel::linearised`], std,
//! `linearised.rs`) and with it the clamped LQR
//! ([`Lqr`](crate::control::Lqr)), the MPC with its QP on either solver and the road preview.
//!
//! # What it holds
//!
//! The exact zero-order-hold discretisation at period T of
//!
//! ```text
//! x̃' = A x̃ + B f + E w      (w: the road velocity under each wheel, held at its mean over T)
//! ```
//!
//! (A_d, B_d, E_d), the stage cost ℓ = x̃ᵀQx̃ + 2x̃ᵀN f + fᵀR f, the DARE solution S of that
//! problem (the MPC's terminal cost) and its gain K (f = −K x̃), and the rows of the MPC's
//! soft constraints as maps of x̃: the suspension travel of each corner (m) and its dynamic tyre
//! force g_i·x̃ (N, [`LqModel::tyre_row`]).
//!
//! # How the road enters
//!
//! The state is taken from the static equilibrium on the current road, x̃ = x − M r (M: the
//! rest state per road height), so that a road standing still costs nothing. The road's heights
//! r_k at the samples t + kT (measured, previewed or frozen) become, per stage, the velocity
//! w_k = (r_{k+1} − r_k)/T and, per constraint row, an offset of the row's value: travel and
//! tyre force are travel·x̃ + o_t and g·x̃ + o_f with
//!
//! ```text
//! o_t = travel·M r_k,   o_f = k_t (wheel·M r_k − r_k) [− b_t w_k]
//! ```
//!
//! (the bracket only for a damped tyre, [`LinearTyre`]: its force k_t δ + b_t δ' reads the
//! road's velocity, so its row at x_k needs r_{k+1}).

use nalgebra::{RowSVector, SMatrix, SVector};

use crate::plant::{LinearTyre, RoadSample};

/// The sampled LQ model (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqModel<const N: usize, const C: usize> {
    /// Sample period T, s.
    pub period: f64,
    /// State transition A_d.
    pub ad: SMatrix<f64, N, N>,
    /// Force input B_d, per N.
    pub bd: SMatrix<f64, N, C>,
    /// Road-velocity input E_d, per m/s.
    pub ed: SMatrix<f64, N, C>,
    /// State weight Q.
    pub q: SMatrix<f64, N, N>,
    /// Cross weight N.
    pub n: SMatrix<f64, N, C>,
    /// Force weight R, 1/N².
    pub r: SMatrix<f64, C, C>,
    /// LQR gain K (f = −K x̃), N per state unit.
    pub k: SMatrix<f64, C, N>,
    /// DARE solution S (terminal cost).
    pub s: SMatrix<f64, N, N>,
    /// Corner travels z_si − z_ui as rows of x̃, m.
    pub travel: SMatrix<f64, C, N>,
    /// Wheel heights z_ui as rows of x̃, m.
    pub wheel: SMatrix<f64, C, N>,
    /// Wheel velocities z_ui' as rows of x̃, m/s (read by a damped tyre's row only).
    pub wheel_velocity: SMatrix<f64, C, N>,
    /// Each wheel's linear tyre law: the dynamic tyre force is
    /// k_t (wheel·x̃) [+ b_t (wheel velocity·x̃)] + o_f (module doc), N.
    pub tyres: [LinearTyre; C],
    /// Static tyre load F_s per wheel, N.
    pub static_load: [f64; C],
    /// Rest state per road height M, per m.
    pub rest: SMatrix<f64, N, C>,
}

impl<const N: usize, const C: usize> LqModel<N, C> {
    /// Road heights of the wheels' samples, m.
    pub fn heights(road: &[RoadSample]) -> SVector<f64, C> {
        SVector::from_fn(|i, _| road[i].height)
    }

    /// x̃ = x − M r of the plant state `x` on the wheels' `road`.
    pub fn deviation(&self, x: &SVector<f64, N>, road: &[RoadSample]) -> SVector<f64, N> {
        x - self.rest * Self::heights(road)
    }

    /// The unconstrained LQR forces −K x̃, N.
    pub fn lqr_forces(&self, xt: &SVector<f64, N>) -> SVector<f64, C> {
        -(self.k * xt)
    }

    /// Whether a tyre is damped (its force row reads the road's velocity).
    fn damped(&self) -> bool {
        self.tyres.iter().any(|t| t.damping.is_some())
    }

    /// Road samples ahead the constraints need beyond the horizon H: a damped tyre's row at
    /// x_H needs the velocity w_H, hence r_{H+1}.
    pub fn heights_needed(&self, horizon: usize) -> usize {
        if self.damped() { horizon + 1 } else { horizon }
    }

    /// The mean road velocity over stage k, w_k = (r_{k+1} − r_k)/T, m/s.
    pub fn velocity(&self, r: &[SVector<f64, C>], k: usize) -> SVector<f64, C> {
        (r[k + 1] - r[k]) / self.period
    }

    /// The dynamic tyre force of wheel i as a row g_i of x̃ from the rows `wheel` and `rate`
    /// (the model's `wheel` and `wheel_velocity`, or the QPs' scaled ones), N per state unit.
    pub fn tyre_row(
        &self,
        wheel: &SMatrix<f64, C, N>,
        rate: &SMatrix<f64, C, N>,
        i: usize,
    ) -> RowSVector<f64, N> {
        let spring = wheel.row(i) * self.tyres[i].kt;
        match self.tyres[i].damping {
            Some(bt) => spring + rate.row(i) * bt,
            None => spring,
        }
    }

    /// The offsets (o_t, o_f) of the travel and tyre-force rows at x_k (k ≥ 1) on the heights
    /// `r` (module doc).
    pub fn offsets(&self, r: &[SVector<f64, C>], k: usize) -> (SVector<f64, C>, SVector<f64, C>) {
        let shift = self.rest * r[k];
        let travel = self.travel * shift;
        let wheel = self.wheel * shift - r[k];
        let w = if self.damped() {
            self.velocity(r, k)
        } else {
            SVector::zeros()
        };
        let tyre = SVector::from_fn(|i, _| {
            let spring = self.tyres[i].kt * wheel[i];
            match self.tyres[i].damping {
                Some(bt) => spring - bt * w[i],
                None => spring,
            }
        });
        (travel, tyre)
    }
}
