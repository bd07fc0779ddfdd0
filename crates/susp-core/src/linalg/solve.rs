//! Square linear systems: Gauss–Jordan elimination with partial pivoting, inverses and ln|det|.

use nalgebra::SMatrix;

use super::grid::{Block2, Grid, abs, swap_rows};
use crate::num;

/// Solves `m · x = rhs` in place by Gauss–Jordan elimination with partial pivoting.
///
/// On success `rhs` holds x, `m` is destroyed and the return value is ln|det m| (used for the
/// determinant scaling of the sign iterations without overflowing). None if a pivot is zero or
/// not finite. Row swaps are applied to `rhs` directly, so no permutation array is needed.
pub(crate) fn gauss_jordan<T: Grid, U: Grid>(m: &mut T, rhs: &mut U) -> Option<f64> {
    let n = m.rows();
    debug_assert!(m.cols() == n && rhs.rows() == n);
    let k = rhs.cols();
    let mut log_det = 0.0;
    for col in 0..n {
        let mut p = col;
        let mut best = abs(m.at(col, col));
        for i in col + 1..n {
            let v = abs(m.at(i, col));
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return None;
        }
        if p != col {
            swap_rows(m, p, col, col);
            swap_rows(rhs, p, col, 0);
        }
        let piv = m.at(col, col);
        log_det += num::ln(abs(piv));
        let inv = 1.0 / piv;
        for j in col..n {
            *m.at_mut(col, j) *= inv;
        }
        for j in 0..k {
            *rhs.at_mut(col, j) *= inv;
        }
        for i in 0..n {
            if i == col {
                continue;
            }
            let f = m.at(i, col);
            if f != 0.0 {
                for j in col..n {
                    let v = m.at(col, j);
                    *m.at_mut(i, j) -= f * v;
                }
                for j in 0..k {
                    let v = rhs.at(col, j);
                    *rhs.at_mut(i, j) -= f * v;
                }
            }
        }
    }
    Some(log_det)
}

/// Inverse of a square `SMatrix` and ln|det| (None if singular to working precision).
pub(crate) fn inverse<const N: usize>(m: &SMatrix<f64, N, N>) -> Option<(SMatrix<f64, N, N>, f64)> {
    let mut work = *m;
    let mut inv = SMatrix::<f64, N, N>::identity();
    gauss_jordan(&mut work, &mut inv).map(|log_det| (inv, log_det))
}

/// x = m⁻¹ · rhs for a square `m` (None if singular to working precision).
pub(crate) fn solve<const N: usize, const K: usize>(
    m: &SMatrix<f64, N, N>,
    rhs: &SMatrix<f64, N, K>,
) -> Option<SMatrix<f64, N, K>> {
    let mut work = *m;
    let mut x = *rhs;
    gauss_jordan(&mut work, &mut x).map(|_| x)
}

impl<const N: usize> Block2<N> {
    /// Inverse and ln|det| (None if singular to working precision).
    pub fn inverse(&self) -> Option<(Self, f64)> {
        let mut work = *self;
        let mut inv = Self::identity();
        gauss_jordan(&mut work, &mut inv).map(|log_det| (inv, log_det))
    }
}
