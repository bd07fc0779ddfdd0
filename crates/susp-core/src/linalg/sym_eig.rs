//! Extreme eigenvalues of a symmetric matrix by cyclic Jacobi rotations.

use super::grid::{Grid, abs};
use crate::num;

/// Most cyclic Jacobi sweeps; convergence is quadratic, so 6–10 sweeps are typical.
const MAX_JACOBI_SWEEPS: usize = 60;

/// (λ_min, λ_max) of a symmetric matrix by cyclic Jacobi rotations (Golub & Van Loan, Matrix
/// Computations, §8.5). `a` is destroyed (its diagonal ends up holding the eigenvalues). None
/// if the sweeps are exhausted, which only happens for non-finite input.
pub(crate) fn sym_eig_range<T: Grid>(a: &mut T) -> Option<(f64, f64)> {
    let n = a.rows();
    let mut fro2 = 0.0;
    for i in 0..n {
        for j in 0..n {
            fro2 += a.at(i, j) * a.at(i, j);
        }
    }
    if !fro2.is_finite() {
        return None;
    }
    let target = (f64::EPSILON * f64::EPSILON) * fro2;
    let mut converged = false;
    for _ in 0..MAX_JACOBI_SWEEPS {
        let mut off = 0.0;
        for p in 0..n {
            for q in p + 1..n {
                off += a.at(p, q) * a.at(p, q);
            }
        }
        if off <= target {
            converged = true;
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a.at(p, q);
                if apq == 0.0 {
                    continue;
                }
                let theta = (a.at(q, q) - a.at(p, p)) / (2.0 * apq);
                // t = tan of the rotation angle, the smaller root of t² + 2θt − 1 = 0.
                let t = if abs(theta) > 1e150 {
                    0.5 / theta
                } else {
                    let t = 1.0 / (abs(theta) + num::sqrt(theta * theta + 1.0));
                    if theta < 0.0 { -t } else { t }
                };
                let c = 1.0 / num::sqrt(t * t + 1.0);
                let s = t * c;
                *a.at_mut(p, p) -= t * apq;
                *a.at_mut(q, q) += t * apq;
                *a.at_mut(p, q) = 0.0;
                *a.at_mut(q, p) = 0.0;
                for r in 0..n {
                    if r == p || r == q {
                        continue;
                    }
                    let arp = a.at(r, p);
                    let arq = a.at(r, q);
                    let np = c * arp - s * arq;
                    let nq = s * arp + c * arq;
                    *a.at_mut(r, p) = np;
                    *a.at_mut(p, r) = np;
                    *a.at_mut(r, q) = nq;
                    *a.at_mut(q, r) = nq;
                }
            }
        }
    }
    if !converged {
        return None;
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for i in 0..n {
        lo = lo.min(a.at(i, i));
        hi = hi.max(a.at(i, i));
    }
    Some((lo, hi))
}
