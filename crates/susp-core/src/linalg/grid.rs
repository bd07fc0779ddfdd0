//! Element access shared by the dense kernels: the [`Grid`] trait and the block matrices.
//!
//! The Riccati solvers need 2N×2N (Hamiltonian) and 2N×N (its invariant subspace) matrices, which
//! stable Rust cannot name as `SMatrix<f64, {2 * N}, _>`. The kernels are therefore written once
//! against [`Grid`] (element access by index), implemented both for `SMatrix` and for the block
//! types [`Block2`] and [`Stack2`] built from N×N pieces, so nothing is allocated.

use nalgebra::SMatrix;

use crate::num;

/// |x| without relying on `f64::abs` being available in `core`.
#[inline(always)]
pub(crate) fn abs(x: f64) -> f64 {
    libm::fabs(x)
}

/// Element access to a dense row-and-column indexed matrix.
pub(crate) trait Grid {
    fn rows(&self) -> usize;
    fn cols(&self) -> usize;
    fn at(&self, i: usize, j: usize) -> f64;
    fn at_mut(&mut self, i: usize, j: usize) -> &mut f64;
}

impl<const R: usize, const C: usize> Grid for SMatrix<f64, R, C> {
    #[inline(always)]
    fn rows(&self) -> usize {
        R
    }
    #[inline(always)]
    fn cols(&self) -> usize {
        C
    }
    #[inline(always)]
    fn at(&self, i: usize, j: usize) -> f64 {
        self[(i, j)]
    }
    #[inline(always)]
    fn at_mut(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self[(i, j)]
    }
}

/// A 2N×2N matrix stored as 2×2 blocks of N×N: `b[r][c]` is block row r, block column c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Block2<const N: usize> {
    pub b: [[SMatrix<f64, N, N>; 2]; 2],
}

impl<const N: usize> Grid for Block2<N> {
    #[inline(always)]
    fn rows(&self) -> usize {
        2 * N
    }
    #[inline(always)]
    fn cols(&self) -> usize {
        2 * N
    }
    #[inline(always)]
    fn at(&self, i: usize, j: usize) -> f64 {
        self.b[i / N][j / N][(i % N, j % N)]
    }
    #[inline(always)]
    fn at_mut(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.b[i / N][j / N][(i % N, j % N)]
    }
}

impl<const N: usize> Block2<N> {
    pub fn identity() -> Self {
        let i = SMatrix::identity();
        let z = SMatrix::zeros();
        Block2 {
            b: [[i, z], [z, i]],
        }
    }

    /// Frobenius norm.
    pub fn norm(&self) -> f64 {
        let mut s = 0.0;
        for row in &self.b {
            for blk in row {
                s += blk.norm_squared();
            }
        }
        num::sqrt(s)
    }

    /// α·self + β·other, blockwise.
    pub fn axpby(&self, alpha: f64, other: &Self, beta: f64) -> Self {
        let mut out = *self;
        for r in 0..2 {
            for c in 0..2 {
                out.b[r][c] = self.b[r][c] * alpha + other.b[r][c] * beta;
            }
        }
        out
    }
}

/// A 2N×N matrix stored as two stacked N×N blocks (`b[0]` on top).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Stack2<const N: usize> {
    pub b: [SMatrix<f64, N, N>; 2],
}

impl<const N: usize> Grid for Stack2<N> {
    #[inline(always)]
    fn rows(&self) -> usize {
        2 * N
    }
    #[inline(always)]
    fn cols(&self) -> usize {
        N
    }
    #[inline(always)]
    fn at(&self, i: usize, j: usize) -> f64 {
        self.b[i / N][(i % N, j)]
    }
    #[inline(always)]
    fn at_mut(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.b[i / N][(i % N, j)]
    }
}

/// Swaps rows r1 and r2 from column `from_col` on.
pub(crate) fn swap_rows<T: Grid>(m: &mut T, r1: usize, r2: usize, from_col: usize) {
    for j in from_col..m.cols() {
        let t = m.at(r1, j);
        *m.at_mut(r1, j) = m.at(r2, j);
        *m.at_mut(r2, j) = t;
    }
}
