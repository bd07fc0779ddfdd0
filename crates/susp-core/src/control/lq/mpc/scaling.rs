//! The model in the QP's scaled states x̂ = D⁻¹ x̃: d_j is the largest |x̃_j| that full force
//! reaches within the horizon from rest, max_k |(A_d^k B_d)_j·| F_max, so that every variable is
//! O(1) (metres, m/s and — with lagging actuators — newtons side by side would leave the
//! interior-point KKT systems ill conditioned).

use nalgebra::{SMatrix, SVector};

use crate::control::lq::model::LqModel;

/// The model's matrices in the scaled states (module doc).
pub(super) struct Scaled<const N: usize, const C: usize> {
    pub(super) d_inv: SVector<f64, N>,
    pub(super) ad: SMatrix<f64, N, N>,
    pub(super) bd: SMatrix<f64, N, C>,
    pub(super) ed: SMatrix<f64, N, C>,
    pub(super) q: SMatrix<f64, N, N>,
    pub(super) n: SMatrix<f64, N, C>,
    pub(super) s: SMatrix<f64, N, N>,
    pub(super) travel: SMatrix<f64, C, N>,
    pub(super) wheel: SMatrix<f64, C, N>,
    pub(super) wheel_velocity: SMatrix<f64, C, N>,
}

impl<const N: usize, const C: usize> Scaled<N, C> {
    /// The scaling of `lq` for force limit `force_max` (N) and `horizon` samples.
    pub(super) fn new(lq: &LqModel<N, C>, force_max: f64, horizon: usize) -> Self {
        let mut d = SVector::<f64, N>::zeros();
        let mut reach = lq.bd;
        for _ in 0..horizon.max(1) {
            for j in 0..N {
                d[j] = d[j].max(reach.row(j).amax() * force_max);
            }
            reach = lq.ad * reach;
        }
        let d = d.map(|v| if v > 0.0 && v.is_finite() { v } else { 1.0 });
        let dm = SMatrix::<f64, N, N>::from_diagonal(&d);
        let d_inv = d.map(|v| 1.0 / v);
        let dm_inv = SMatrix::<f64, N, N>::from_diagonal(&d_inv);
        Self {
            d_inv,
            ad: dm_inv * lq.ad * dm,
            bd: dm_inv * lq.bd,
            ed: dm_inv * lq.ed,
            q: dm * lq.q * dm,
            n: dm * lq.n,
            s: dm * lq.s * dm,
            travel: lq.travel * dm,
            wheel: lq.wheel * dm,
            wheel_velocity: lq.wheel_velocity * dm,
        }
    }

    /// The measured state x̃ in the scaled states.
    pub(super) fn state(&self, xt: &SVector<f64, N>) -> SVector<f64, N> {
        xt.component_mul(&self.d_inv)
    }
}
