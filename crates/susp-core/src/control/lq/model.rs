//! The one sampled linear-quadratic model every LQ law runs on: N states, C actuator forces,
//! C wheels. A model provides it once — the quarter car from its analytic form
//! ([`LqCar::model`](crate::control::LqCar::model)), the multi-corner models from the shared
//! linearisation ([`LqModel::corners`], std) — and gets the clamped LQR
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
//! force g_i (tyre row i)·x̃ (N, with g_i the tyre row's gain).
//!
//! # How the road enters ([`RoadEntry`])
//!
//! The road's heights r_k at the samples t + kT (measured, previewed or frozen) become, per
//! stage, the velocity w_k = (r_{k+1} − r_k)/T and, per constraint row, an offset of the row's
//! value: travel and tyre force are travel·x̃ + o_t and tyre·x̃ + o_f. In relative coordinates
//! (the quarter car's ξ, [`RoadEntry::Relative`]) the travel has no offset and the tyre force's
//! damper term −b_t w_k is its offset; from the rest state on the current road
//! (x̃ = x − M r, [`RoadEntry::Rest`]) the offsets are travel·M r_k and k_t (wheel·M r_k − r_k).

use nalgebra::{SMatrix, SVector};

use crate::plant::RoadSample;

/// How the road's heights enter the model's state and its constraint rows (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RoadEntry<const N: usize, const C: usize> {
    /// The state is relative to the road (the quarter car's ξ: travel, body velocity, tyre
    /// deflection, wheel velocity): only the road's velocity enters, through E_d and the tyre
    /// damper's term −b_t w (`damping`: b_t per wheel, N s/m).
    Relative {
        /// Tyre damping b_t per wheel, N s/m.
        damping: [f64; C],
    },
    /// The state is taken from the static equilibrium on the current road, x̃ = x − M r
    /// (`rest`: M = −A⁻¹ G, the rest state per road height).
    Rest {
        /// Rest state per road height M, per m.
        rest: SMatrix<f64, N, C>,
    },
}

/// The order of the floating-point operations of a model's Clarabel QP: the same problem,
/// kept per model as each one's QP had it before the LQ stacks were one, so that the shipped
/// scenarios' metrics stay bit for bit (Clarabel's ordering of the KKT system, and so the last
/// bits of its solution, follow the row order; a sum's rounding its association).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpOrder {
    /// The quarter car's: the slack bounds σ ≥ 0 after all the rows of their block, the cross
    /// term Nᵀx̂_0 as nalgebra's `dot` (which pairs the terms of a 4-vector).
    Quarter,
    /// The multi-corner models': each slack bound after its own soft rows, Nᵀx̂_0 as the
    /// matrix product (sequential sums).
    Corners,
}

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
    /// Tyre rows: the dynamic tyre force of wheel i is `tyre_gain[i]` × (row i)·x̃ (+ its
    /// road offset), N.
    pub tyre: SMatrix<f64, C, N>,
    /// Gain of each tyre row (the multi-corner models' k_t on the wheel height; 1 when the row
    /// is already a force).
    pub tyre_gain: [f64; C],
    /// Static tyre load F_s per wheel, N.
    pub static_load: [f64; C],
    /// How the road enters.
    pub road: RoadEntry<N, C>,
    /// Whether the QPs scale the states to O(1) (see `mpc/scaling.rs`); the quarter car's ξ is
    /// posed unscaled.
    pub scaled: bool,
    /// The order of its Clarabel QP's operations.
    pub order: QpOrder,
}

impl<const N: usize, const C: usize> LqModel<N, C> {
    /// Road heights of a sample, m.
    pub fn heights(road: &[RoadSample; C]) -> SVector<f64, C> {
        SVector::from_fn(|i, _| road[i].height)
    }

    /// x̃ = x − M r on a model of [`RoadEntry::Rest`] (x unchanged on a relative one, whose
    /// plant maps its own state: `LqCar::state`).
    pub fn deviation(&self, x: &SVector<f64, N>, road: &[RoadSample; C]) -> SVector<f64, N> {
        match &self.road {
            RoadEntry::Rest { rest } => x - rest * Self::heights(road),
            RoadEntry::Relative { .. } => *x,
        }
    }

    /// The rest state per road height M of a model from the rest state (None in relative
    /// coordinates).
    pub fn rest(&self) -> Option<&SMatrix<f64, N, C>> {
        match &self.road {
            RoadEntry::Rest { rest } => Some(rest),
            RoadEntry::Relative { .. } => None,
        }
    }

    /// The unconstrained LQR forces −K x̃, N.
    pub fn lqr_forces(&self, xt: &SVector<f64, N>) -> SVector<f64, C> {
        -(self.k * xt)
    }

    /// Road samples ahead the constraints need beyond the horizon H: a relative model's tyre
    /// row at x_H needs the velocity w_H, hence r_{H+1}.
    pub fn heights_needed(&self, horizon: usize) -> usize {
        match self.road {
            RoadEntry::Relative { .. } => horizon + 1,
            RoadEntry::Rest { .. } => horizon,
        }
    }

    /// The mean road velocity over stage k, w_k = (r_{k+1} − r_k)/T, m/s.
    pub fn velocity(&self, r: &[SVector<f64, C>], k: usize) -> SVector<f64, C> {
        (r[k + 1] - r[k]) / self.period
    }

    /// The offsets (o_t, o_f) of the travel and tyre-force rows at x_k (k ≥ 1) on the heights
    /// `r` (module doc); o_t is None where it is structurally zero, so that no +0.0 is added.
    pub fn offsets(
        &self,
        r: &[SVector<f64, C>],
        k: usize,
    ) -> (Option<SVector<f64, C>>, SVector<f64, C>) {
        match &self.road {
            RoadEntry::Relative { damping } => {
                let w = self.velocity(r, k);
                (None, SVector::from_fn(|i, _| -(damping[i] * w[i])))
            }
            RoadEntry::Rest { rest } => {
                let shift = rest * r[k];
                let travel = self.travel * shift;
                let wheel = self.tyre * shift - r[k];
                (
                    Some(travel),
                    SVector::from_fn(|i, _| self.tyre_gain[i] * wheel[i]),
                )
            }
        }
    }
}
