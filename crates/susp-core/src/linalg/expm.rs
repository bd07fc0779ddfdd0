//! Matrix exponential e^M by scaling and squaring with a Taylor polynomial (no_std, fixed size).
//!
//! M is scaled by 2^−s so that ‖M/2^s‖₁ ≤ 1/2, the Taylor series is summed to degree 18
//! (truncation error ≤ (1/2)^19/19! ≈ 1.6·10⁻²³ relative), and the result is squared s times
//! (Moler & Van Loan 2003, "Nineteen dubious ways", method 3). Used for the exact zero-order-hold
//! discretisation of linear models, where ‖M‖ is moderate, so the squaring phase loses little.

use nalgebra::SMatrix;

/// Taylor degree after scaling.
const DEGREE: usize = 18;

/// e^M for a finite square matrix M.
pub fn expm<const N: usize>(m: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    let norm = (0..N)
        .map(|j| m.column(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut s = 0u32;
    let mut scale = 1.0;
    while norm * scale > 0.5 && s < 1000 {
        scale *= 0.5;
        s += 1;
    }
    let a = m * scale;
    // Horner form of Σ_{k=0}^{DEGREE} A^k / k!.
    let mut e = SMatrix::<f64, N, N>::identity();
    for k in (1..=DEGREE).rev() {
        e = SMatrix::identity() + a * e / k as f64;
    }
    for _ in 0..s {
        e = e * e;
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

    /// Rotation generator: e^{[[0, −w], [w, 0]] t} = [[cos wt, −sin wt], [sin wt, cos wt]].
    #[test]
    fn rotation_is_exact() {
        let w = 37.0;
        let m = Matrix2::new(0.0, -w, w, 0.0);
        let e = expm(&m);
        let want = Matrix2::new(w.cos(), -w.sin(), w.sin(), w.cos());
        assert!((e - want).norm() < 1e-12, "{e} vs {want}");
    }

    /// Jordan block: e^{[[a, 1], [0, a]]} = e^a [[1, 1], [0, 1]].
    #[test]
    fn jordan_block() {
        let a = -3.0_f64;
        let e = expm(&Matrix2::new(a, 1.0, 0.0, a));
        let want = Matrix2::new(1.0, 1.0, 0.0, 1.0) * a.exp();
        assert!((e - want).norm() < 1e-14);
    }
}
