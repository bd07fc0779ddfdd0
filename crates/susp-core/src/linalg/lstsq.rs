//! Least squares for tall full-rank systems by Householder QR.

use super::grid::{Grid, abs};
use crate::num;

/// Least-squares solution of the tall system `a · x ≈ b` (a is m×n with m ≥ n and full column
/// rank) by Householder QR. On success the first n rows of `b` hold x; `a` is destroyed.
pub(crate) fn householder_lstsq<T: Grid, U: Grid>(a: &mut T, b: &mut U) -> Option<()> {
    let (m, n, k) = (a.rows(), a.cols(), b.cols());
    debug_assert!(m >= n && b.rows() == m);
    for j in 0..n {
        // Scaled norm so that entries of 1e±200 neither overflow nor underflow.
        let mut scale = 0.0_f64;
        for i in j..m {
            scale = scale.max(abs(a.at(i, j)));
        }
        if !(scale > 0.0 && scale.is_finite()) {
            return None;
        }
        let mut ss = 0.0;
        for i in j..m {
            let v = a.at(i, j) / scale;
            ss += v * v;
        }
        let norm = scale * num::sqrt(ss);
        let x0 = a.at(j, j);
        // Reflect onto −sign(x0)·‖x‖ e₁ so that v₀ = x0 − α does not cancel.
        let alpha = if x0 >= 0.0 { -norm } else { norm };
        *a.at_mut(j, j) = x0 - alpha;
        let mut vtv = 0.0;
        for i in j..m {
            vtv += a.at(i, j) * a.at(i, j);
        }
        for c in j + 1..n {
            let mut dot = 0.0;
            for i in j..m {
                dot += a.at(i, j) * a.at(i, c);
            }
            let f = 2.0 * dot / vtv;
            for i in j..m {
                let v = a.at(i, j);
                *a.at_mut(i, c) -= f * v;
            }
        }
        for c in 0..k {
            let mut dot = 0.0;
            for i in j..m {
                dot += a.at(i, j) * b.at(i, c);
            }
            let f = 2.0 * dot / vtv;
            for i in j..m {
                let v = a.at(i, j);
                *b.at_mut(i, c) -= f * v;
            }
        }
        *a.at_mut(j, j) = alpha;
    }
    for j in (0..n).rev() {
        let d = a.at(j, j);
        if d == 0.0 {
            return None;
        }
        for c in 0..k {
            let mut x = b.at(j, c);
            for l in j + 1..n {
                x -= a.at(j, l) * b.at(l, c);
            }
            *b.at_mut(j, c) = x / d;
        }
    }
    Some(())
}
