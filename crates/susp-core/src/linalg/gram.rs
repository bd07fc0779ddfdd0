//! Gram matrices X Xᵀ and Xᵀ X by explicit sums.

use nalgebra::SMatrix;

/// X Xᵀ (`rows`) or Xᵀ X, by explicit sums.
///
/// Written out because nalgebra's `x * x.transpose()` returned a wrong off-diagonal entry in
/// release builds (rustc 1.95, nalgebra 0.35) inside the PBH test below — correct in debug builds
/// and whenever the surrounding code changed, which points at a miscompilation; the regression
/// case is in `tests/riccati.rs`, whose test build compiles this crate optimised (the dev profile
/// in the workspace's Cargo.toml): with `x * x.transpose()` back, four of its tests fail there.
pub(crate) fn gram<const N: usize>(x: &SMatrix<f64, N, N>, rows: bool) -> SMatrix<f64, N, N> {
    let mut g = SMatrix::<f64, N, N>::zeros();
    for i in 0..N {
        for j in 0..=i {
            let mut acc = 0.0;
            for k in 0..N {
                acc += if rows {
                    x[(i, k)] * x[(j, k)]
                } else {
                    x[(k, i)] * x[(k, j)]
                };
            }
            g[(i, j)] = acc;
            g[(j, i)] = acc;
        }
    }
    g
}
