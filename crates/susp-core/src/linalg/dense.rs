//! Dense kernels for small fixed-size matrices: Gauss–Jordan solves, Householder least squares,
//! cyclic Jacobi for symmetric spectra and the real Hessenberg QR algorithm for eigenvalues.
//!
//! The Riccati solvers need 2N×2N (Hamiltonian) and 2N×N (its invariant subspace) matrices, which
//! stable Rust cannot name as `SMatrix<f64, {2 * N}, _>`. The kernels are therefore written once
//! against [`Grid`] (element access by index), implemented both for `SMatrix` and for the block
//! types [`Block2`] and [`Stack2`] built from N×N pieces, so nothing is allocated.

use nalgebra::{Complex, SMatrix};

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

    /// Inverse and ln|det| (None if singular to working precision).
    pub fn inverse(&self) -> Option<(Self, f64)> {
        let mut work = *self;
        let mut inv = Self::identity();
        gauss_jordan(&mut work, &mut inv).map(|log_det| (inv, log_det))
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

fn swap_rows<T: Grid>(m: &mut T, r1: usize, r2: usize, from_col: usize) {
    for j in from_col..m.cols() {
        let t = m.at(r1, j);
        *m.at_mut(r1, j) = m.at(r2, j);
        *m.at_mut(r2, j) = t;
    }
}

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

/// Most cyclic Jacobi sweeps; convergence is quadratic, so 6–10 sweeps are typical.
const MAX_JACOBI_SWEEPS: usize = 60;

/// (λ_min, λ_max) of a symmetric matrix by cyclic Jacobi rotations (Golub & Van Loan, Matrix
/// Computations, §8.5). `a` is destroyed (its diagonal ends up holding the eigenvalues). None
/// if the sweeps are exhausted, which only happens for non-finite input.
/// X Xᵀ (`rows`) or Xᵀ X, by explicit sums.
///
/// Written out because nalgebra's `x * x.transpose()` returned a wrong off-diagonal entry in
/// release builds (rustc 1.95, nalgebra 0.35) inside the PBH test below — correct in debug builds
/// and whenever the surrounding code changed, which points at a miscompilation; the regression
/// case is in `tests/riccati.rs` and the test script also runs that file in release.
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

/// Most balancing sweeps (each sweep changes scalings by powers of 2 only).
const MAX_BALANCE_SWEEPS: usize = 100;
/// Most QR iterations per eigenvalue (EISPACK's limit); the total is capped at 30·N.
const MAX_QR_ITS_PER_EIGENVALUE: usize = 30;

/// Parlett–Reinsch balancing by powers of two (EISPACK `balanc`): a diagonal similarity that
/// makes row and column norms comparable, so badly scaled plants (stiffness 1e5 next to unit
/// kinematics) keep their small eigenvalues accurate.
fn balance<const N: usize>(a: &mut SMatrix<f64, N, N>) {
    const RADIX: f64 = 2.0;
    for _ in 0..MAX_BALANCE_SWEEPS {
        let mut done = true;
        for i in 0..N {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..N {
                if j != i {
                    c += abs(a[(j, i)]);
                    r += abs(a[(i, j)]);
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            g = r * RADIX;
            while c > g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                let gi = 1.0 / f;
                for j in 0..N {
                    a[(i, j)] *= gi;
                }
                for j in 0..N {
                    a[(j, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
}

/// Reduction to upper Hessenberg form by stabilised elementary similarity transformations
/// (EISPACK `elmhes`); entries below the subdiagonal are zeroed afterwards.
fn hessenberg<const N: usize>(a: &mut SMatrix<f64, N, N>) {
    for m in 1..N.saturating_sub(1) {
        let mut x = 0.0;
        let mut i = m;
        for j in m..N {
            if abs(a[(j, m - 1)]) > abs(x) {
                x = a[(j, m - 1)];
                i = j;
            }
        }
        if i != m {
            for j in m - 1..N {
                a.swap((i, j), (m, j));
            }
            for j in 0..N {
                a.swap((j, i), (j, m));
            }
        }
        if x != 0.0 {
            for i in m + 1..N {
                let mut y = a[(i, m - 1)];
                if y != 0.0 {
                    y /= x;
                    a[(i, m - 1)] = y;
                    for j in m..N {
                        a[(i, j)] -= y * a[(m, j)];
                    }
                    for j in 0..N {
                        a[(j, m)] += y * a[(j, i)];
                    }
                }
            }
        }
    }
    for i in 2..N {
        for j in 0..i - 1 {
            a[(i, j)] = 0.0;
        }
    }
}

#[inline(always)]
fn sign_of(a: f64, b: f64) -> f64 {
    if b >= 0.0 { abs(a) } else { -abs(a) }
}

/// Eigenvalues of an upper Hessenberg matrix by the Francis double-shift QR algorithm
/// (Martin, Peters & Wilkinson, Numer. Math. 14, 1970; EISPACK `hqr`), written with the
/// 1-based indices of the original to keep the translation checkable. `false` if an
/// eigenvalue needs more than 30 iterations.
#[allow(clippy::many_single_char_names)]
fn hqr<const N: usize>(h: &mut SMatrix<f64, N, N>, wr: &mut [f64; N], wi: &mut [f64; N]) -> bool {
    macro_rules! a {
        ($i:expr, $j:expr) => {
            h[($i - 1, $j - 1)]
        };
    }
    let n = N;
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += abs(a!(i, j));
        }
    }
    let (mut p, mut q, mut r, mut s, mut t, mut w, mut x, mut y, mut z);
    let mut nn = n;
    t = 0.0;
    let mut its = 0;
    while nn >= 1 {
        // Look for a single small subdiagonal element; l = 1 if there is none.
        let mut l = nn;
        while l >= 2 {
            s = abs(a!(l - 1, l - 1)) + abs(a!(l, l));
            if s == 0.0 {
                s = anorm;
            }
            if abs(a!(l, l - 1)) + s == s {
                a!(l, l - 1) = 0.0;
                break;
            }
            l -= 1;
        }
        x = a!(nn, nn);
        if l == nn {
            // One root found.
            wr[nn - 1] = x + t;
            wi[nn - 1] = 0.0;
            nn -= 1;
            its = 0;
            continue;
        }
        y = a!(nn - 1, nn - 1);
        w = a!(nn, nn - 1) * a!(nn - 1, nn);
        if l == nn - 1 {
            // Two roots found.
            p = 0.5 * (y - x);
            q = p * p + w;
            z = num::sqrt(abs(q));
            x += t;
            if q >= 0.0 {
                z = p + sign_of(z, p);
                wr[nn - 2] = x + z;
                wr[nn - 1] = if z != 0.0 { x - w / z } else { x + z };
                wi[nn - 2] = 0.0;
                wi[nn - 1] = 0.0;
            } else {
                wr[nn - 2] = x + p;
                wr[nn - 1] = x + p;
                wi[nn - 2] = -z;
                wi[nn - 1] = z;
            }
            nn -= 2;
            its = 0;
            continue;
        }
        if its == MAX_QR_ITS_PER_EIGENVALUE {
            return false;
        }
        if its == 10 || its == 20 {
            // Exceptional shift.
            t += x;
            for i in 1..=nn {
                a!(i, i) -= x;
            }
            s = abs(a!(nn, nn - 1)) + abs(a!(nn - 1, nn - 2));
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        its += 1;
        // Form the shift and look for two consecutive small subdiagonal elements.
        let mut m = nn - 2;
        loop {
            z = a!(m, m);
            r = x - z;
            s = y - z;
            p = (r * s - w) / a!(m + 1, m) + a!(m, m + 1);
            q = a!(m + 1, m + 1) - z - r - s;
            r = a!(m + 2, m + 1);
            s = abs(p) + abs(q) + abs(r);
            p /= s;
            q /= s;
            r /= s;
            if m == l {
                break;
            }
            let u = abs(a!(m, m - 1)) * (abs(q) + abs(r));
            let v = abs(p) * (abs(a!(m - 1, m - 1)) + abs(z) + abs(a!(m + 1, m + 1)));
            if u + v == v {
                break;
            }
            m -= 1;
        }
        for i in m + 2..=nn {
            a!(i, i - 2) = 0.0;
            if i != m + 2 {
                a!(i, i - 3) = 0.0;
            }
        }
        // Double QR step on rows l..nn and columns m..nn.
        for k in m..nn {
            if k != m {
                p = a!(k, k - 1);
                q = a!(k + 1, k - 1);
                r = 0.0;
                if k != nn - 1 {
                    r = a!(k + 2, k - 1);
                }
                x = abs(p) + abs(q) + abs(r);
                if x != 0.0 {
                    p /= x;
                    q /= x;
                    r /= x;
                }
            }
            s = sign_of(num::sqrt(p * p + q * q + r * r), p);
            if s != 0.0 {
                if k == m {
                    if l != m {
                        a!(k, k - 1) = -a!(k, k - 1);
                    }
                } else {
                    a!(k, k - 1) = -s * x;
                }
                p += s;
                x = p / s;
                y = q / s;
                z = r / s;
                q /= p;
                r /= p;
                for j in k..=nn {
                    p = a!(k, j) + q * a!(k + 1, j);
                    if k != nn - 1 {
                        p += r * a!(k + 2, j);
                        a!(k + 2, j) -= p * z;
                    }
                    a!(k + 1, j) -= p * y;
                    a!(k, j) -= p * x;
                }
                let mmin = if nn < k + 3 { nn } else { k + 3 };
                for i in l..=mmin {
                    p = x * a!(i, k) + y * a!(i, k + 1);
                    if k != nn - 1 {
                        p += z * a!(i, k + 2);
                        a!(i, k + 2) -= p * r;
                    }
                    a!(i, k + 1) -= p * q;
                    a!(i, k) -= p;
                }
            }
        }
    }
    true
}

/// Eigenvalues of a real square matrix, sorted by real part, then imaginary part.
///
/// Balancing (Parlett & Reinsch 1969), reduction to Hessenberg form and the Francis
/// double-shift QR algorithm (EISPACK `balanc`/`elmhes`/`hqr`), at most 30 QR iterations per
/// eigenvalue, so the work is bounded without `std` or allocation. Complex pairs come out
/// exactly conjugate. `None` if `a` has a non-finite entry or the iteration cap is reached.
///
/// This exists because `nalgebra::Schur` needs `Const<N>: DimSub<U1>`, a bound that generic
/// `const N: usize` code cannot state without leaking typenum bounds into every signature.
pub fn eigenvalues<const N: usize>(a: &SMatrix<f64, N, N>) -> Option<[Complex<f64>; N]> {
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut h = *a;
    balance(&mut h);
    hessenberg(&mut h);
    let mut wr = [0.0; N];
    let mut wi = [0.0; N];
    if !hqr(&mut h, &mut wr, &mut wi) {
        return None;
    }
    let mut out = [Complex::new(0.0, 0.0); N];
    for i in 0..N {
        out[i] = Complex::new(wr[i], wi[i]);
    }
    out.sort_unstable_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Some(out)
}
