//! Eigenvalues of a real square matrix: balancing, Hessenberg reduction and the Francis
//! double-shift QR algorithm (EISPACK `balanc`/`elmhes`/`hqr`).

use nalgebra::{Complex, SMatrix};

use super::grid::abs;
use crate::num;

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
