//! CARE by the Hamiltonian sign function, DARE by structure-preserving doubling, both polished
//! by Newton's method; the input checks (PBH tests) shared by both.

use nalgebra::{Complex, SMatrix};

use super::dense::{
    Block2, Stack2, abs, eigenvalues, gram, householder_lstsq, inverse, solve, sym_eig_range,
};
use super::{Diagnostics, RiccatiError, RiccatiSolution};
use crate::num;

/// Cap on the Hamiltonian sign iteration (with determinant scaling 10–20 iterations are typical;
/// Byers 1987).
const MAX_SIGN_ITER: usize = 100;
/// Cap on the doubling iteration (quadratic convergence: ~log₂ of the number of fixed-point
/// steps the plain Riccati recursion would need).
const MAX_SDA_ITER: usize = 100;
/// Cap on the Lyapunov sign iteration and on the squared Smith iteration.
const MAX_LYAP_ITER: usize = 100;
/// Most Newton polishing steps.
const MAX_NEWTON: usize = 3;

/// Sign/doubling iterations stop when the relative change drops below this.
const ITER_TOL: f64 = 1e-13;
/// Below this relative change an iteration that stops contracting has reached rounding level.
const STAGNATION_TOL: f64 = 1e-7;
/// Determinant scaling is switched off once the relative change is below this: near the limit
/// it no longer speeds things up and it perturbs the quadratic phase.
const SCALING_OFF_TOL: f64 = 1e-2;

/// ‖X − Xᵀ‖_F ≤ this · ‖X‖_F counts as symmetric (scipy's check uses 100 ε too).
const SYM_TOL: f64 = 100.0 * f64::EPSILON;
/// λ_min(Q) ≥ −this · max|λ(Q)| counts as positive semidefinite.
const PSD_TOL: f64 = 1e-10;
/// Modes of A within this (relative to ‖A‖_F, or to max(1, ‖A‖_F) for discrete time) of the
/// stability boundary are treated as on it; eigenvalues of a defective A carry errors of order
/// √ε ‖A‖, so the tolerance must sit above 1.5e-8.
const MODE_TOL: f64 = 1e-6;
/// PBH rank deficiency: σ_min([A − λI, B̂]) ≤ this · ‖A − λI‖_F, with B̂ scaled to the size of
/// A − λI (rank is invariant under that scaling; the threshold is not). σ_min is read from the
/// squared matrix W = M Mᴴ + B̂B̂ᵀ, whose rounding puts a floor of about √ε ≈ 1.5e-8 under it;
/// 1e-7 clears that floor while still accepting CAREX 2.4 at ε = 1e-6 (σ_min ≈ 1e-6). A pair
/// this close to uncontrollable has a Riccati solution conditioned like 1/σ_min², beyond what
/// double precision resolves anyway.
const PBH_TOL: f64 = 1e-7;

/// Argument names used in error messages.
pub(crate) struct Names {
    pub a: &'static str,
    pub b: &'static str,
    pub q: &'static str,
    pub r: &'static str,
}

pub(crate) const NAMES: Names = Names {
    a: "a",
    b: "b",
    q: "q",
    r: "r",
};

/// |λ| (`Complex::norm` needs num-complex's std or libm feature, which is not enabled).
#[inline]
fn modulus(l: Complex<f64>) -> f64 {
    libm::hypot(l.re, l.im)
}

#[inline]
fn sym<const N: usize>(x: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    (x + x.transpose()) * 0.5
}

#[inline]
fn rel_asymmetry<const N: usize>(x: &SMatrix<f64, N, N>) -> f64 {
    let n = x.norm();
    if n > 0.0 {
        (x - x.transpose()).norm() / n
    } else {
        0.0
    }
}

pub(crate) fn check_finite<const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    matrix: &'static str,
) -> Result<(), RiccatiError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(RiccatiError::NonFinite { matrix })
    }
}

/// The symmetric part of `m`, or an error if `m` is not symmetric to rounding.
pub(crate) fn check_symmetric<const K: usize>(
    m: &SMatrix<f64, K, K>,
    matrix: &'static str,
) -> Result<SMatrix<f64, K, K>, RiccatiError> {
    let asymmetry = rel_asymmetry(m);
    if asymmetry > SYM_TOL {
        return Err(RiccatiError::NotSymmetric { matrix, asymmetry });
    }
    Ok(sym(m))
}

fn eig_range<const K: usize>(m: &SMatrix<f64, K, K>) -> Result<(f64, f64), RiccatiError> {
    let mut w = *m;
    sym_eig_range(&mut w).ok_or(RiccatiError::NoConvergence {
        stage: "symmetric eigenvalue (Jacobi) iteration",
        iterations: 60,
    })
}

/// Symmetric `m` ≻ 0: λ_min > 10 K ε max|λ|.
pub(crate) fn check_pd<const K: usize>(
    m: &SMatrix<f64, K, K>,
    matrix: &'static str,
) -> Result<(), RiccatiError> {
    if K == 0 {
        return Ok(());
    }
    let (lo, hi) = eig_range(m)?;
    let scale = abs(lo).max(abs(hi));
    if lo > 10.0 * K as f64 * f64::EPSILON * scale && lo > 0.0 {
        Ok(())
    } else {
        Err(RiccatiError::RNotPositiveDefinite {
            matrix,
            min_eigenvalue: lo,
        })
    }
}

/// Symmetric `m` ⪰ 0 up to a relative tolerance.
pub(crate) fn check_psd<const K: usize>(
    m: &SMatrix<f64, K, K>,
    matrix: &'static str,
) -> Result<(), RiccatiError> {
    if K == 0 {
        return Ok(());
    }
    let (lo, hi) = eig_range(m)?;
    let tolerance = PSD_TOL * abs(lo).max(abs(hi));
    if lo >= -tolerance {
        Ok(())
    } else {
        Err(RiccatiError::QNotPositiveSemidefinite {
            matrix,
            min_eigenvalue: lo,
            tolerance,
        })
    }
}

/// PBH rank test for one eigenvalue λ of A against a positive semidefinite P (BBᵀ or Q).
///
/// `controllability = true` tests rank [A − λI, P^½] < N through W = M Mᴴ + P̂, otherwise
/// rank [A − λI; P^½] < N through W = Mᴴ M + P̂ (M = A − λI). The Hermitian W = X + iY is
/// handled through its real symmetric embedding [[X, −Y], [Y, X]], which has the same
/// eigenvalues (each twice), so the test is allocation-free and uses the Jacobi kernel.
fn pbh_deficient<const N: usize>(
    a: &SMatrix<f64, N, N>,
    lambda: Complex<f64>,
    p: &SMatrix<f64, N, N>,
    controllability: bool,
) -> Result<bool, RiccatiError> {
    let id = SMatrix::<f64, N, N>::identity();
    let x = a - id * lambda.re;
    let omega = lambda.im;
    let m_norm2 = x.norm_squared() + N as f64 * omega * omega;
    let p_norm = p.norm();
    if p_norm == 0.0 {
        // rank [M, 0] = rank M, and M is singular at an eigenvalue.
        return Ok(true);
    }
    let s2 = if m_norm2 > 0.0 { m_norm2 } else { 1.0 };
    let p_hat = p * (s2 / p_norm);
    let xx = gram(&x, controllability);
    let re = xx + id * (omega * omega) + p_hat;
    let im = (x - x.transpose()) * omega;
    let mut w = Block2 {
        b: [[re, -im], [im, re]],
    };
    let (lo, _) = sym_eig_range(&mut w).ok_or(RiccatiError::NoConvergence {
        stage: "PBH rank test (Jacobi)",
        iterations: 60,
    })?;
    Ok(lo <= PBH_TOL * PBH_TOL * s2)
}

/// Checks stabilisability of (A, B) and that no boundary mode of A is unobservable from Q.
fn check_modes<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    discrete: bool,
) -> Result<(), RiccatiError> {
    let eig = eigenvalues(a).ok_or(RiccatiError::NoConvergence {
        stage: "eigenvalues of A",
        iterations: 30 * N,
    })?;
    let a_norm = a.norm();
    let delta = if discrete {
        MODE_TOL * a_norm.max(1.0)
    } else {
        MODE_TOL * a_norm
    };
    let bbt = b * b.transpose();
    for &lambda in &eig {
        // Signed distance to the stability boundary, positive on the unstable side.
        let d = if discrete {
            modulus(lambda) - 1.0
        } else {
            lambda.re
        };
        if d >= -delta && pbh_deficient(a, lambda, &bbt, true)? {
            return Err(RiccatiError::NotStabilisable { eigenvalue: lambda });
        }
        if abs(d) <= delta && pbh_deficient(a, lambda, q, false)? {
            return Err(if discrete {
                RiccatiError::UnitCircleEigenvalues { eigenvalue: lambda }
            } else {
                RiccatiError::ImaginaryAxisEigenvalues { eigenvalue: lambda }
            });
        }
    }
    Ok(())
}

/// Validated inputs: symmetrised Q and R, R⁻¹Bᵀ and G = B R⁻¹ Bᵀ.
struct Prepared<const N: usize, const M: usize> {
    q: SMatrix<f64, N, N>,
    r: SMatrix<f64, M, M>,
    rinv_bt: SMatrix<f64, M, N>,
    g: SMatrix<f64, N, N>,
}

fn prepare<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    names: &Names,
    discrete: bool,
) -> Result<Prepared<N, M>, RiccatiError> {
    check_finite(a, names.a)?;
    check_finite(b, names.b)?;
    check_finite(q, names.q)?;
    check_finite(r, names.r)?;
    let q = check_symmetric(q, names.q)?;
    let r = check_symmetric(r, names.r)?;
    check_pd(&r, names.r)?;
    check_psd(&q, names.q)?;
    check_modes(a, b, &q, discrete)?;
    let rinv_bt = solve(&r, &b.transpose()).ok_or(RiccatiError::RNotPositiveDefinite {
        matrix: names.r,
        min_eigenvalue: 0.0,
    })?;
    let g = sym(&(b * rinv_bt));
    Ok(Prepared { q, r, rinv_bt, g })
}

/// σ with S = σ S̃ so that the scaled equation has ‖σG‖_F = ‖Q/σ‖_F (continuous) — balancing
/// the two off-diagonal blocks of the Hamiltonian, which can differ by 10 orders of magnitude
/// for a suspension (Q ~ 1e6, G ~ 1e-4).
fn balance_factor(q_norm: f64, g_norm: f64, a_norm: f64) -> f64 {
    if g_norm > 0.0 && q_norm > 0.0 {
        num::sqrt(q_norm / g_norm)
    } else if g_norm > 0.0 && a_norm > 0.0 {
        a_norm / g_norm
    } else {
        1.0
    }
}

/// sign(H) of the Hamiltonian H = [[A, −G], [−Q, −Aᵀ]] by the scaled Newton iteration, keeping
/// the iterates Hamiltonian ([[E, F], [G, −Eᵀ]] with F, G symmetric) so that rounding cannot
/// drift off the structure.
fn hamiltonian_sign<const N: usize>(
    a: &SMatrix<f64, N, N>,
    g: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
) -> Result<(Block2<N>, usize), RiccatiError> {
    let mut z = Block2 {
        b: [[*a, -g], [-q, -a.transpose()]],
    };
    let mut scaling = true;
    let mut prev = f64::INFINITY;
    for it in 1..=MAX_SIGN_ITER {
        let (zinv, log_det) = z.inverse().ok_or(RiccatiError::NoConvergence {
            stage: "Hamiltonian sign iteration (singular iterate)",
            iterations: it,
        })?;
        // c = |det Z|^(1/2N): the geometric mean of the eigenvalue moduli is moved to 1.
        let c = if scaling {
            num::exp(log_det / (2 * N) as f64)
        } else {
            1.0
        };
        let mut next = z.axpby(0.5 / c, &zinv, 0.5 * c);
        let e = (next.b[0][0] - next.b[1][1].transpose()) * 0.5;
        next.b[0][0] = e;
        next.b[1][1] = -e.transpose();
        next.b[0][1] = sym(&next.b[0][1]);
        next.b[1][0] = sym(&next.b[1][0]);
        let diff = next.axpby(1.0, &z, -1.0).norm();
        let nrm = next.norm();
        z = next;
        if !nrm.is_finite() {
            break;
        }
        if diff <= ITER_TOL * nrm || (diff <= STAGNATION_TOL * nrm && diff >= 0.5 * prev) {
            return Ok((z, it));
        }
        if diff <= SCALING_OFF_TOL * nrm {
            scaling = false;
        }
        prev = diff;
    }
    Err(RiccatiError::NoConvergence {
        stage: "Hamiltonian sign iteration",
        iterations: MAX_SIGN_ITER,
    })
}

/// X with Aᵀ X + X A + C = 0 for a Hurwitz A: the lower-left block of
/// sign([[A, 0], [C, −Aᵀ]]) = [[−I, 0], [2X, I]] (Roberts 1971). The Newton iterates keep the
/// block-triangular form, so only N×N matrices appear:
/// A ← (A/c + c A⁻¹)/2, C ← (C/c + c A⁻ᵀ C A⁻¹)/2, c = |det A|^(1/N).
/// None if A is singular or not Hurwitz (the iterates then do not tend to −I).
fn lyapunov<const N: usize>(
    a: &SMatrix<f64, N, N>,
    c: &SMatrix<f64, N, N>,
) -> Option<SMatrix<f64, N, N>> {
    let mut ak = *a;
    let mut ck = sym(c);
    let mut scaling = true;
    let mut prev = f64::INFINITY;
    for _ in 0..MAX_LYAP_ITER {
        let (inv, log_det) = inverse(&ak)?;
        let s = if scaling {
            num::exp(log_det / N as f64)
        } else {
            1.0
        };
        let next_c = sym(&((ck / s + inv.transpose() * ck * inv * s) * 0.5));
        let next_a = (ak / s + inv * s) * 0.5;
        let diff = (next_a - ak).norm();
        let nrm = next_a.norm();
        ak = next_a;
        ck = next_c;
        if !(nrm.is_finite() && ck.norm().is_finite()) {
            return None;
        }
        if diff <= ITER_TOL * nrm || (diff <= STAGNATION_TOL * nrm && diff >= 0.5 * prev) {
            let id = SMatrix::<f64, N, N>::identity();
            return if (ak + id).norm() <= 1e-6 * num::sqrt(N as f64) {
                Some(ck * 0.5)
            } else {
                None
            };
        }
        if diff <= SCALING_OFF_TOL * nrm {
            scaling = false;
        }
        prev = diff;
    }
    None
}

/// X with Aᵀ X A − X + C = 0 for ρ(A) < 1: X = Σ (Aᵀ)ʲ C Aʲ summed by the squared Smith
/// iteration X ← X + Âᵀ X Â, Â ← Â² (Smith 1968), which doubles the number of terms per step.
fn stein<const N: usize>(
    a: &SMatrix<f64, N, N>,
    c: &SMatrix<f64, N, N>,
) -> Option<SMatrix<f64, N, N>> {
    let mut x = sym(c);
    let mut ak = *a;
    for _ in 0..MAX_LYAP_ITER {
        let inc = ak.transpose() * x * ak;
        x += inc;
        ak = ak * ak;
        let (xn, incn, an) = (x.norm(), inc.norm(), ak.norm());
        if !(xn.is_finite() && an.is_finite()) {
            return None;
        }
        if incn <= f64::EPSILON * 0.1 * xn && (an < 1.0 || xn == 0.0) {
            return Some(sym(&x));
        }
    }
    None
}

/// CARE residual Res = AᵀX + XA − XGX + Q and its relative size (see `Diagnostics::residual`).
fn care_residual<const N: usize>(
    a: &SMatrix<f64, N, N>,
    g: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
    x: &SMatrix<f64, N, N>,
) -> (SMatrix<f64, N, N>, f64) {
    let atx = a.transpose() * x;
    let xgx = x * g * x;
    let res = atx + atx.transpose() - xgx + q;
    let denom = q.norm() + 2.0 * atx.norm() + xgx.norm();
    let rel = if denom > 0.0 { res.norm() / denom } else { 0.0 };
    (res, rel)
}

/// DARE residual Res = AᵀXA − AᵀXB(R + BᵀXB)⁻¹BᵀXA + Q − X, its relative size and the gain
/// K = (R + BᵀXB)⁻¹BᵀXA. None if R + BᵀXB is singular.
fn dare_residual<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    x: &SMatrix<f64, N, N>,
) -> Option<(SMatrix<f64, N, N>, f64, SMatrix<f64, M, N>)> {
    let btx = b.transpose() * x;
    let btxa = btx * a;
    let k = solve(&(r + btx * b), &btxa)?;
    let axa = a.transpose() * x * a;
    let corr = sym(&(btxa.transpose() * k));
    let res = sym(&(axa - corr + q - x));
    let denom = q.norm() + axa.norm() + corr.norm() + x.norm();
    let rel = if denom > 0.0 { res.norm() / denom } else { 0.0 };
    Some((res, rel, k))
}

fn closed_loop<const N: usize>(
    ac: &SMatrix<f64, N, N>,
) -> Result<([Complex<f64>; N], f64, f64), RiccatiError> {
    let eig = eigenvalues(ac).ok_or(RiccatiError::NoConvergence {
        stage: "closed-loop eigenvalues",
        iterations: 30 * N,
    })?;
    let abscissa = eig.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    let radius = eig.iter().map(|&l| modulus(l)).fold(0.0, f64::max);
    Ok((eig, abscissa, radius))
}

/// CARE with the argument names used in errors; also returns K = R⁻¹BᵀS.
pub(crate) fn care_named<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    names: &Names,
) -> Result<(RiccatiSolution<N>, SMatrix<f64, M, N>), RiccatiError> {
    let p = prepare(a, b, q, r, names, false)?;
    let sigma = balance_factor(p.q.norm(), p.g.norm(), a.norm());
    let (w, iterations) = hamiltonian_sign(a, &(p.g * sigma), &(p.q / sigma))?;

    // The stable invariant subspace of H is span [I; S̃] and sign(H) = −I on it, so
    // (W + I)[I; S̃] = 0: 2N equations for the N columns of S̃.
    let id = SMatrix::<f64, N, N>::identity();
    let mut lhs = Stack2 {
        b: [w.b[0][1], w.b[1][1] + id],
    };
    let mut rhs = Stack2 {
        b: [-(w.b[0][0] + id), -w.b[1][0]],
    };
    householder_lstsq(&mut lhs, &mut rhs).ok_or(RiccatiError::NoConvergence {
        stage: "stable invariant subspace of sign(H) (rank deficient)",
        iterations,
    })?;
    let raw = rhs.b[0];
    let symmetry_error = rel_asymmetry(&raw);
    let mut x = sym(&raw) * sigma;
    if !x.iter().all(|v| v.is_finite()) {
        return Err(RiccatiError::NoConvergence {
            stage: "Hamiltonian sign iteration",
            iterations,
        });
    }

    // Kleinman–Newton in correction form: (A − GX)ᵀΔ + Δ(A − GX) + Res(X) = 0.
    let (mut res, mut rel) = care_residual(a, &p.g, &p.q, &x);
    let mut newton_steps = 0;
    for _ in 0..MAX_NEWTON {
        if rel <= f64::EPSILON {
            break;
        }
        let ac = a - p.g * x;
        let Some(delta) = lyapunov(&ac, &res) else {
            break;
        };
        let next = sym(&(x + delta));
        let (next_res, next_rel) = care_residual(a, &p.g, &p.q, &next);
        // NaN counts as no improvement.
        if next_rel.is_nan() || next_rel >= rel {
            break;
        }
        (x, res, rel) = (next, next_res, next_rel);
        newton_steps += 1;
    }

    let k = p.rinv_bt * x;
    let stats = Polish {
        residual: rel,
        symmetry_error,
        iterations,
        newton_steps,
    };
    solution(a, b, x, k, stats, false)
}

/// DARE with the argument names used in errors; also returns K = (R + BᵀSB)⁻¹BᵀSA.
pub(crate) fn dare_named<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    names: &Names,
) -> Result<(RiccatiSolution<N>, SMatrix<f64, M, N>), RiccatiError> {
    let p = prepare(a, b, q, r, names, true)?;
    // Discrete time: X has the units of Q and GX is dimensionless, so σ = √(‖Q‖/‖G‖) balances
    // G̃ = σG against H̃ = Q/σ.
    let sigma = balance_factor(p.q.norm(), p.g.norm(), 0.0);
    let id = SMatrix::<f64, N, N>::identity();
    let (mut ak, mut gk, mut hk) = (*a, p.g * sigma, p.q / sigma);
    let mut symmetry_error = 0.0;
    let mut prev = f64::INFINITY;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_SDA_ITER {
        iterations += 1;
        // I + GH is invertible for G, H ⪰ 0: GH is similar to G^½ H G^½ ⪰ 0.
        let Some((winv, _)) = inverse(&(id + gk * hk)) else {
            break;
        };
        let wa = winv * ak;
        let wg = winv * gk;
        let next_h = hk + ak.transpose() * hk * wa;
        let next_g = gk + ak * wg * ak.transpose();
        ak *= wa;
        symmetry_error = rel_asymmetry(&next_h);
        let next_h = sym(&next_h);
        let diff = (next_h - hk).norm();
        let nrm = next_h.norm();
        hk = next_h;
        gk = sym(&next_g);
        if !(nrm.is_finite() && gk.norm().is_finite() && ak.norm().is_finite()) {
            break;
        }
        if diff <= ITER_TOL * nrm || (diff <= STAGNATION_TOL * nrm && diff >= 0.5 * prev) {
            converged = true;
            break;
        }
        prev = diff;
    }
    if !converged {
        return Err(RiccatiError::NoConvergence {
            stage: "structure-preserving doubling",
            iterations,
        });
    }
    let mut x = hk * sigma;

    // Hewer–Newton in correction form: A_cᵀ Δ A_c − Δ + Res(X) = 0.
    let (mut res, mut rel, mut k) =
        dare_residual(a, b, &p.q, &p.r, &x).ok_or(RiccatiError::NoConvergence {
            stage: "DARE residual (R + BᵀSB singular)",
            iterations,
        })?;
    let mut newton_steps = 0;
    for _ in 0..MAX_NEWTON {
        if rel <= f64::EPSILON {
            break;
        }
        let ac = a - b * k;
        let Some(delta) = stein(&ac, &res) else { break };
        let next = sym(&(x + delta));
        let Some((next_res, next_rel, next_k)) = dare_residual(a, b, &p.q, &p.r, &next) else {
            break;
        };
        // NaN counts as no improvement.
        if next_rel.is_nan() || next_rel >= rel {
            break;
        }
        (x, res, rel, k) = (next, next_res, next_rel, next_k);
        newton_steps += 1;
    }

    let stats = Polish {
        residual: rel,
        symmetry_error,
        iterations,
        newton_steps,
    };
    solution(a, b, x, k, stats, true)
}

/// What the solver reports about its own iterations.
struct Polish {
    residual: f64,
    symmetry_error: f64,
    iterations: usize,
    newton_steps: usize,
}

/// The solution with its diagnostics, or `NotStabilising` when A − BK is not Hurwitz
/// (continuous) or Schur (discrete): a non-stabilising matrix is never reported as a solution.
fn solution<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    x: SMatrix<f64, N, N>,
    k: SMatrix<f64, M, N>,
    stats: Polish,
    discrete: bool,
) -> Result<(RiccatiSolution<N>, SMatrix<f64, M, N>), RiccatiError> {
    let (eig, abscissa, radius) = closed_loop(&(a - b * k))?;
    let stable = if discrete {
        radius < 1.0
    } else {
        abscissa < 0.0
    };
    // NaN compares false, so it is not stable either.
    if !stable {
        return Err(RiccatiError::NotStabilising { abscissa, radius });
    }
    let diagnostics = Diagnostics {
        residual: stats.residual,
        symmetry_error: stats.symmetry_error,
        spectral_abscissa: abscissa,
        spectral_radius: radius,
        iterations: stats.iterations,
        newton_steps: stats.newton_steps,
    };
    Ok((
        RiccatiSolution {
            s: x,
            closed_loop_eigenvalues: eig,
            diagnostics,
        },
        k,
    ))
}

/// Stabilising solution S of the continuous-time algebraic Riccati equation
///
/// ```text
/// Aᵀ S + S A − S B R⁻¹ Bᵀ S + Q = 0,   A − B R⁻¹ Bᵀ S Hurwitz,
/// ```
///
/// for A (N×N), B (N×M), Q = Qᵀ ⪰ 0 (N×N) and R = Rᵀ ≻ 0 (M×M), by the Hamiltonian sign
/// function (Roberts 1971, Byers 1987) and Kleinman–Newton polishing (see the
/// [module documentation](super)). `diagnostics.spectral_abscissa` < 0 is guaranteed.
///
/// # Errors
///
/// Non-finite or non-symmetric input, R not positive definite, Q not positive semidefinite,
/// (A, B) not stabilisable, Hamiltonian eigenvalues on the imaginary axis, an iteration that
/// did not converge, or a computed solution that is not stabilising.
pub fn care<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
) -> Result<RiccatiSolution<N>, RiccatiError> {
    care_named(a, b, q, r, &NAMES).map(|(s, _)| s)
}

/// Stabilising solution S of the discrete-time algebraic Riccati equation
///
/// ```text
/// S = Aᵀ S A − Aᵀ S B (R + Bᵀ S B)⁻¹ Bᵀ S A + Q,   ρ(A − B (R + Bᵀ S B)⁻¹ Bᵀ S A) < 1,
/// ```
///
/// for A (N×N, may be singular), B (N×M), Q = Qᵀ ⪰ 0 and R = Rᵀ ≻ 0, by structure-preserving
/// doubling (Chu et al. 2004) and Hewer–Newton polishing (see the
/// [module documentation](super)). `diagnostics.spectral_radius` < 1 is guaranteed.
///
/// # Errors
///
/// As [`care`], with symplectic eigenvalues on the unit circle instead of the imaginary axis.
pub fn dare<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
) -> Result<RiccatiSolution<N>, RiccatiError> {
    dare_named(a, b, q, r, &NAMES).map(|(s, _)| s)
}
