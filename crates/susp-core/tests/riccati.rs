//! Riccati solvers and LQR/LQE: python-control's analytic scalar cases, CAREX/DAREX benchmark
//! examples (Benner, Laub & Mehrmann 1995, SPC 95_22 / 95_23), a quarter-car LQR, the LQE/LQR
//! duality and one test per precondition error.

use nalgebra::linalg::{Schur, SymmetricEigen};
use nalgebra::{Complex, DMatrix, SMatrix};
use susp_core::linalg::{self, RiccatiError, RiccatiSolution};
use susp_core::plant::params::HASHEMIPOUR_2014;
use susp_core::plant::{Plant, QuarterCar, RoadSample};

fn mat<const R: usize, const C: usize>(rows: [[f64; C]; R]) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| rows[i][j])
}

fn diag<const N: usize>(d: [f64; N]) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|i, j| if i == j { d[i] } else { 0.0 })
}

/// ‖AᵀS + SA − SBR⁻¹BᵀS + Q‖_F / (‖Q‖ + 2‖AᵀS‖ + ‖SGS‖), computed independently of the library.
fn care_rel_residual<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    s: &SMatrix<f64, N, N>,
) -> f64 {
    let rinv = r.try_inverse().unwrap();
    let g = b * rinv * b.transpose();
    let ats = a.transpose() * s;
    let sgs = s * g * s;
    let res = ats + ats.transpose() - sgs + q;
    res.norm() / (q.norm() + 2.0 * ats.norm() + sgs.norm())
}

/// ‖AᵀSA − AᵀSB(R + BᵀSB)⁻¹BᵀSA + Q − S‖_F / (sum of the term norms).
fn dare_rel_residual<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    s: &SMatrix<f64, N, N>,
) -> f64 {
    let asa = a.transpose() * s * a;
    let inner = (r + b.transpose() * s * b).try_inverse().unwrap();
    let corr = a.transpose() * s * b * inner * b.transpose() * s * a;
    let res = asa - corr + q - s;
    res.norm() / (q.norm() + asa.norm() + corr.norm() + s.norm())
}

/// Eigenvalues by nalgebra's (capped) Schur decomposition on a dynamic copy, sorted like
/// `linalg::eigenvalues`: an independent reference for the library's own QR algorithm.
fn reference_eigenvalues<const N: usize>(m: &SMatrix<f64, N, N>) -> Vec<Complex<f64>> {
    let d = DMatrix::from_fn(N, N, |i, j| m[(i, j)]);
    let schur = Schur::try_new(d, f64::EPSILON, 10_000).expect("reference Schur did not converge");
    let mut e: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    e
}

fn rel_err<const N: usize, const M: usize>(x: &SMatrix<f64, N, M>, y: &SMatrix<f64, N, M>) -> f64 {
    (x - y).norm() / y.norm()
}

/// Common checks on a CARE solution: exact symmetry, independent residual, reported residual,
/// stability of the closed loop.
fn check_care<const N: usize, const M: usize>(
    name: &str,
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    tol: f64,
) -> RiccatiSolution<N> {
    let sol = linalg::care(a, b, q, r).unwrap_or_else(|e| panic!("{name}: {e}"));
    let res = care_rel_residual(a, b, q, r, &sol.s);
    let d = sol.diagnostics;
    eprintln!(
        "{name}: residual {res:.2e} (reported {:.2e}), symmetry {:.2e}, abscissa {:.4e}, {} sign its, {} Newton",
        d.residual, d.symmetry_error, d.spectral_abscissa, d.iterations, d.newton_steps
    );
    assert_eq!(sol.s, sol.s.transpose(), "{name}: S not symmetric");
    assert!(res < tol, "{name}: residual {res:e} ≥ {tol:e}");
    assert!(
        d.residual < tol,
        "{name}: reported residual {:e} ≥ {tol:e}",
        d.residual
    );
    assert!(d.spectral_abscissa < 0.0, "{name}: not stabilising");
    // The reported abscissa belongs to A − BR⁻¹BᵀS.
    let k = r.try_inverse().unwrap() * b.transpose() * sol.s;
    let max_re = reference_eigenvalues(&(a - b * k))
        .iter()
        .map(|l| l.re)
        .fold(f64::MIN, f64::max);
    assert!(
        (max_re - d.spectral_abscissa).abs() <= 1e-8 * (1.0 + max_re.abs()),
        "{name}: abscissa"
    );
    sol
}

fn check_dare<const N: usize, const M: usize>(
    name: &str,
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
    tol: f64,
) -> RiccatiSolution<N> {
    let sol = linalg::dare(a, b, q, r).unwrap_or_else(|e| panic!("{name}: {e}"));
    let res = dare_rel_residual(a, b, q, r, &sol.s);
    let d = sol.diagnostics;
    eprintln!(
        "{name}: residual {res:.2e} (reported {:.2e}), symmetry {:.2e}, radius {:.6}, {} SDA its, {} Newton",
        d.residual, d.symmetry_error, d.spectral_radius, d.iterations, d.newton_steps
    );
    assert_eq!(sol.s, sol.s.transpose(), "{name}: S not symmetric");
    assert!(res < tol, "{name}: residual {res:e} ≥ {tol:e}");
    assert!(
        d.residual < tol,
        "{name}: reported residual {:e} ≥ {tol:e}",
        d.residual
    );
    assert!(d.spectral_radius < 1.0, "{name}: not stabilising");
    sol
}

// ---------------------------------------------------------------------------------------------
// python-control's analytic scalar cases
// ---------------------------------------------------------------------------------------------

#[test]
fn care_scalar_python_control() {
    // python-control test_mateqn / check_LQR: A = 0, B = 1, Q = 10, R = 2 ⇒ S = √(QR) = √20,
    // K = S/R = √5, closed-loop pole −√5.
    let (a, b, q, r) = (mat([[0.0]]), mat([[1.0]]), mat([[10.0]]), mat([[2.0]]));
    let sol = check_care("care scalar", &a, &b, &q, &r, 1e-15);
    assert!((sol.s[(0, 0)] - 20f64.sqrt()).abs() <= 1e-14 * 20f64.sqrt());
    let design = linalg::lqr(&a, &b, &q, &r).unwrap();
    assert!((design.k[(0, 0)] - 5f64.sqrt()).abs() <= 1e-14);
    assert!((design.e[0] - Complex::new(-(5f64.sqrt()), 0.0)).norm() <= 1e-14);
}

#[test]
fn dare_scalar_by_hand() {
    // S = A²S − A²S²/(R + S) + Q (B = 1) ⇔ S² + (R − A²R − Q) S − QR = 0; positive root.
    // A = 2, Q = 10, R = 2: S = 8 + √84, K = AS/(R + S), closed loop A − K.
    let (a, b, q, r) = (mat([[2.0]]), mat([[1.0]]), mat([[10.0]]), mat([[2.0]]));
    let s_exact = 8.0 + 84f64.sqrt();
    let sol = check_dare("dare scalar", &a, &b, &q, &r, 1e-15);
    assert!((sol.s[(0, 0)] - s_exact).abs() <= 1e-14 * s_exact);
    let design = linalg::dlqr(&a, &b, &q, &r).unwrap();
    let k_exact = 2.0 * s_exact / (2.0 + s_exact);
    assert!((design.k[(0, 0)] - k_exact).abs() <= 1e-14);
    assert!((design.e[0].re - (2.0 - k_exact)).abs() <= 1e-14);
    // python-control check_DLQR: A = 0 ⇒ S = Q, K = 0.
    let design = linalg::dlqr(&mat([[0.0]]), &b, &q, &r).unwrap();
    assert!((design.s[(0, 0)] - 10.0).abs() <= 1e-14 && design.k[(0, 0)].abs() <= 1e-15);
}

// ---------------------------------------------------------------------------------------------
// CAREX (Benner, Laub & Mehrmann 1995, SPC 95_22)
// ---------------------------------------------------------------------------------------------

#[test]
fn carex_1_1() {
    // Laub 1979, Ex. 1 (double integrator): X = [[2, 1], [1, 2]].
    let a = mat([[0.0, 1.0], [0.0, 0.0]]);
    let b = mat([[0.0], [1.0]]);
    let q = diag([1.0, 2.0]);
    let r = mat([[1.0]]);
    let sol = check_care("CAREX 1.1", &a, &b, &q, &r, 1e-14);
    let exact = mat([[2.0, 1.0], [1.0, 2.0]]);
    assert!(
        rel_err(&sol.s, &exact) < 1e-14,
        "{}",
        rel_err(&sol.s, &exact)
    );
}

#[test]
fn carex_1_2() {
    // Laub 1979, Ex. 2: Aᵀc = c for Q = ccᵀ, c = (3, 2), so X = (1 + √2) Q.
    let a = mat([[4.0, 3.0], [-4.5, -3.5]]);
    let b = mat([[1.0], [-1.0]]);
    let q = mat([[9.0, 6.0], [6.0, 4.0]]);
    let r = mat([[1.0]]);
    let sol = check_care("CAREX 1.2", &a, &b, &q, &r, 1e-14);
    let exact = q * (1.0 + 2f64.sqrt());
    assert!(
        rel_err(&sol.s, &exact) < 1e-13,
        "{}",
        rel_err(&sol.s, &exact)
    );
}

#[test]
fn carex_1_3() {
    // Beale & Shafai 1989 (4 states, 2 inputs); no closed form, residual only. The Q printed to
    // three decimals is slightly indefinite (λ_min ≈ −5.1e-4), which the solver must reject, so
    // the equation is solved with its projection onto the positive semidefinite cone.
    let a = mat([
        [0.0, 1.0, 0.0, 0.0],
        [0.0, -1.89, 0.39, -5.53],
        [0.0, -0.034, -2.98, 2.43],
        [0.034, -0.0011, -0.99, -0.21],
    ]);
    let b = mat([[0.0, 0.0], [0.36, -1.6], [-0.95, -0.032], [0.03, 0.0]]);
    let q = mat([
        [2.313, 2.727, 0.688, 0.023],
        [2.727, 4.271, 1.148, 0.323],
        [0.688, 1.148, 0.313, 0.102],
        [0.023, 0.323, 0.102, 0.083],
    ]);
    let r = diag([1.0, 1.0]);
    match linalg::care(&a, &b, &q, &r) {
        Err(RiccatiError::QNotPositiveSemidefinite {
            matrix: "q",
            min_eigenvalue,
            ..
        }) => {
            assert!((min_eigenvalue + 5.133e-4).abs() < 1e-6, "{min_eigenvalue}")
        }
        other => panic!("{other:?}"),
    }
    let eig = SymmetricEigen::try_new(q, f64::EPSILON, 10_000).unwrap();
    let q_psd = eig.eigenvectors
        * SMatrix::<f64, 4, 4>::from_diagonal(&eig.eigenvalues.map(|l| l.max(0.0)))
        * eig.eigenvectors.transpose();
    let q_psd = (q_psd + q_psd.transpose()) * 0.5;
    check_care("CAREX 1.3 (Q projected)", &a, &b, &q_psd, &r, 1e-13);
}

/// CAREX 2.1 (Arnold & Laub 1984, Ex. 1): A = diag(1, −2), B = (ε, 0)ᵀ, R = 1, Q = [[1, 1], [1, 1]].
/// By hand: 2x₁ − ε²x₁² + 1 = 0, −x₂ − ε²x₁x₂ + 1 = 0, −4x₃ − ε²x₂² + 1 = 0.
fn carex_2_1(eps: f64, tol_res: f64, tol_x: f64) {
    let a = diag([1.0, -2.0]);
    let b = mat([[eps], [0.0]]);
    let q = mat([[1.0, 1.0], [1.0, 1.0]]);
    let r = mat([[1.0]]);
    let sol = check_care(&format!("CAREX 2.1 ε = {eps:e}"), &a, &b, &q, &r, tol_res);
    let root = (1.0 + eps * eps).sqrt();
    let x1 = (1.0 + root) / (eps * eps);
    let x2 = 1.0 / (2.0 + root);
    let x3 = (1.0 - eps * eps * x2 * x2) / 4.0;
    let exact = mat([[x1, x2], [x2, x3]]);
    let err = SMatrix::<f64, 2, 2>::from_fn(|i, j| (sol.s[(i, j)] - exact[(i, j)]) / exact[(i, j)]);
    eprintln!(
        "CAREX 2.1 ε = {eps:e}: max entrywise relative error {:.2e}",
        err.amax()
    );
    assert!(err.amax() < tol_x, "{}", err.amax());
}

#[test]
fn carex_2_1_eps_1() {
    carex_2_1(1.0, 1e-14, 1e-14);
}

#[test]
fn carex_2_1_eps_1e_6() {
    // x₁ ≈ 2e12: twelve orders of magnitude between the entries of S.
    carex_2_1(1e-6, 1e-13, 1e-12);
}

#[test]
fn carex_2_1_eps_1e_3() {
    // x₁ ≈ 2e6 against x₃ ≈ 0.25: the entrywise check needs the Newton polish.
    carex_2_1(1e-3, 1e-13, 1e-12);
}

/// CAREX 2.4 (Arnold & Laub 1984): two rotations with damping ∓ε, one input, Q = I. As ε → 0
/// the open-loop eigenvalues ±ε ± i approach the imaginary axis.
fn carex_2_4_a(eps: f64) -> SMatrix<f64, 4, 4> {
    mat([
        [-eps, 1.0, 0.0, 0.0],
        [-1.0, -eps, 0.0, 0.0],
        [0.0, 0.0, eps, 1.0],
        [0.0, 0.0, -1.0, eps],
    ])
}

#[test]
fn carex_2_4() {
    let b = mat([[1.0], [1.0], [1.0], [1.0]]);
    let q = SMatrix::<f64, 4, 4>::identity();
    let r = mat([[1.0]]);
    check_care("CAREX 2.4 ε = 1e-2", &carex_2_4_a(1e-2), &b, &q, &r, 1e-13);
    check_care("CAREX 2.4 ε = 1e-6", &carex_2_4_a(1e-6), &b, &q, &r, 1e-10);
}

#[test]
fn carex_4_1_string_of_vehicles() {
    // Laub 1979, Ex. 4 (Athans, Levine & Levis 1967): l = 3 vehicles, states
    // (v₁, d₁₂, v₂, d₂₃, v₃), v' = −v + u, d'₁₂ = v₁ − v₂; Q weights the distances by 10, R = I.
    let mut a = SMatrix::<f64, 5, 5>::zeros();
    let mut b = SMatrix::<f64, 5, 3>::zeros();
    let mut q = SMatrix::<f64, 5, 5>::zeros();
    for k in 0..3 {
        a[(2 * k, 2 * k)] = -1.0;
        b[(2 * k, k)] = 1.0;
    }
    for k in 0..2 {
        a[(2 * k + 1, 2 * k)] = 1.0;
        a[(2 * k + 1, 2 * k + 2)] = -1.0;
        q[(2 * k + 1, 2 * k + 1)] = 10.0;
    }
    check_care(
        "CAREX 4.1 (l = 3)",
        &a,
        &b,
        &q,
        &SMatrix::<f64, 3, 3>::identity(),
        1e-14,
    );
}

// ---------------------------------------------------------------------------------------------
// DAREX (Benner, Laub & Mehrmann 1995, SPC 95_23)
// ---------------------------------------------------------------------------------------------

#[test]
fn darex_1_1() {
    // Same data as CAREX 1.2; Aᵀc = c gives φ = φ − φ²/(1 + φ) + 1, the golden ratio:
    // X = (1 + √5)/2 · Q.
    let a = mat([[4.0, 3.0], [-4.5, -3.5]]);
    let b = mat([[1.0], [-1.0]]);
    let q = mat([[9.0, 6.0], [6.0, 4.0]]);
    let r = mat([[1.0]]);
    let sol = check_dare("DAREX 1.1", &a, &b, &q, &r, 1e-14);
    let exact = q * ((1.0 + 5f64.sqrt()) / 2.0);
    assert!(
        rel_err(&sol.s, &exact) < 1e-13,
        "{}",
        rel_err(&sol.s, &exact)
    );
}

#[test]
fn darex_1_2() {
    // Two inputs, diagonal stable A; residual only.
    let a = diag([0.9512, 0.9048]);
    let b = mat([[4.877, 4.877], [-1.1895, 3.569]]);
    let q = diag([0.005, 0.02]);
    let r = diag([1.0 / 3.0, 3.0]);
    check_dare("DAREX 1.2", &a, &b, &q, &r, 1e-14);
}

#[test]
fn darex_1_5() {
    // Nilpotent A: x₁ = 1, x₂ = 2, x₃ = 5 − 4/(1 + x₃) ⇒ X = [[1, 2], [2, 2 + √5]].
    let a = mat([[0.0, 1.0], [0.0, 0.0]]);
    let b = mat([[0.0], [1.0]]);
    let q = mat([[1.0, 2.0], [2.0, 4.0]]);
    let r = mat([[1.0]]);
    let sol = check_dare("DAREX 1.5", &a, &b, &q, &r, 1e-14);
    let exact = mat([[1.0, 2.0], [2.0, 2.0 + 5f64.sqrt()]]);
    assert!(
        rel_err(&sol.s, &exact) < 1e-14,
        "{}",
        rel_err(&sol.s, &exact)
    );
}

#[test]
fn darex_1_6() {
    // Pappas, Laub & Sandell 1980 (4 states, 2 inputs, two lightly damped rotations).
    let a = mat([
        [0.998, 0.067, 0.0, 0.0],
        [-0.067, 0.998, 0.0, 0.0],
        [0.0, 0.0, 0.998, 0.153],
        [0.0, 0.0, -0.153, 0.998],
    ]);
    let b = mat([
        [0.0033, 0.02],
        [0.1, -0.0007],
        [0.04, 0.0073],
        [-0.0028, 0.1],
    ]);
    let q = mat([
        [1.87, 0.0, 0.0, -0.244],
        [0.0, 0.744, 0.205, 0.0],
        [0.0, 0.205, 0.589, 0.0],
        [-0.244, 0.0, 0.0, 1.048],
    ]);
    let r = SMatrix::<f64, 2, 2>::identity();
    check_dare("DAREX 1.6", &a, &b, &q, &r, 1e-13);
}

#[test]
fn dare_agrees_with_care_for_small_steps() {
    // Euler discretisation with step h: the DARE for (I + hA, hB, hQ, hR) tends to the CARE
    // as h → 0 (error O(h)).
    let a = mat([[4.0, 3.0], [-4.5, -3.5]]);
    let b = mat([[1.0], [-1.0]]);
    let q = mat([[9.0, 6.0], [6.0, 4.0]]);
    let r = mat([[1.0]]);
    let h = 1e-4;
    let id = SMatrix::<f64, 2, 2>::identity();
    let s_d = check_dare(
        "DARE h = 1e-4",
        &(id + a * h),
        &(b * h),
        &(q * h),
        &(r * h),
        1e-12,
    )
    .s;
    let s_c = linalg::care(&a, &b, &q, &r).unwrap().s;
    assert!(rel_err(&s_d, &s_c) < 1e-3, "{}", rel_err(&s_d, &s_c));
}

// ---------------------------------------------------------------------------------------------
// Quarter car
// ---------------------------------------------------------------------------------------------

/// (A, B) of the linear quarter car, read off its own `derivative` (the model is linear, so one
/// difference per column is exact).
fn quarter_car_ab() -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 1>) {
    let plant = QuarterCar {
        p: HASHEMIPOUR_2014.car,
    };
    let road = RoadSample::default();
    let zero = SMatrix::<f64, 4, 1>::zeros();
    let f0 = plant.derivative(&zero, &0.0, &road);
    let a = SMatrix::<f64, 4, 4>::from_fn(|i, j| {
        let mut x = zero;
        x[j] = 1.0;
        plant.derivative(&x, &0.0, &road)[i] - f0[i]
    });
    let b = plant.derivative(&zero, &1.0, &road) - f0;
    (a, b)
}

#[test]
fn quarter_car_lqr() {
    let (a, b) = quarter_car_ab();
    let q = diag([1e3, 100.0, 1e5, 5e6]);
    let r = mat([[0.1]]);
    check_care("quarter car", &a, &b, &q, &r, 1e-13);
    let design = linalg::lqr(&a, &b, &q, &r).unwrap();
    eprintln!("quarter car K = {:?}\nE = {:?}", design.k, design.e);
    assert!(design.e.iter().all(|l| l.re < 0.0));
    // K = R⁻¹BᵀS by definition.
    let k = b.transpose() * design.s / 0.1;
    assert!(rel_err(&design.k, &k) < 1e-14);
    // E are the eigenvalues of A − BK (compared with nalgebra's Schur, which tests may use).
    let e_ref = reference_eigenvalues(&(a - b * design.k));
    for (x, y) in design.e.iter().zip(&e_ref) {
        assert!((x - y).norm() <= 1e-9 * y.norm(), "{x} vs {y}");
    }
}

#[test]
fn quarter_car_dlqr() {
    // Zero-order-hold-like Euler discretisation at 1 kHz; the DARE residual stays small even
    // with Q spanning 6.7 orders of magnitude.
    let (a, b) = quarter_car_ab();
    let h = 1e-3;
    let ad = SMatrix::<f64, 4, 4>::identity() + a * h;
    let bd = b * h;
    let q = diag([1e3, 100.0, 1e5, 5e6]) * h;
    let r = mat([[0.1 * h]]);
    check_dare("quarter car (discrete)", &ad, &bd, &q, &r, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// LQE
// ---------------------------------------------------------------------------------------------

#[test]
fn lqe_is_dual_lqr() {
    let (a, _) = quarter_car_ab();
    // Measure suspension travel and sprung velocity; noise enters both accelerations.
    let c = mat([[1.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, 0.0]]);
    let g = mat([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 1.0]]);
    let qn = mat([[4.0, 0.5], [0.5, 9.0]]);
    let rn = diag([1e-6, 1e-4]);
    let est = linalg::lqe(&a, &g, &c, &qn, &rn).unwrap();
    let dual = linalg::lqr(
        &a.transpose(),
        &c.transpose(),
        &(g * qn * g.transpose()),
        &rn,
    )
    .unwrap();
    eprintln!(
        "lqe: residual {:.2e}, L = {:?}",
        est.diagnostics.residual, est.l
    );
    assert!(rel_err(&est.l, &dual.k.transpose()) < 1e-12);
    assert!(rel_err(&est.p, &dual.s) < 1e-12);
    for (x, y) in est.e.iter().zip(&dual.e) {
        assert!((x - y).norm() <= 1e-10 * y.norm());
    }
    // A P + P Aᵀ − P Cᵀ RN⁻¹ C P + G QN Gᵀ = 0, and A − LC is Hurwitz.
    let res = care_rel_residual(
        &a.transpose(),
        &c.transpose(),
        &(g * qn * g.transpose()),
        &rn,
        &est.p,
    );
    assert!(res < 1e-12, "{res:e}");
    assert!(est.e.iter().all(|l| l.re < 0.0));
    let l = est.p * c.transpose() * rn.try_inverse().unwrap();
    assert!(rel_err(&est.l, &l) < 1e-13);
}

#[test]
fn lqe_scalar() {
    // x' = w, y = x + v: P² / RN = QN ⇒ P = √(QN RN), L = P / RN = √(QN / RN).
    let est = linalg::lqe(
        &mat([[0.0]]),
        &mat([[1.0]]),
        &mat([[1.0]]),
        &mat([[4.0]]),
        &mat([[0.25]]),
    )
    .unwrap();
    assert!((est.p[(0, 0)] - 1.0).abs() < 1e-15);
    assert!((est.l[(0, 0)] - 4.0).abs() < 1e-14);
}

// ---------------------------------------------------------------------------------------------
// Eigenvalues
// ---------------------------------------------------------------------------------------------

#[test]
fn eigenvalues_match_nalgebra_schur() {
    // Deterministic pseudo-random matrices (64-bit LCG), a badly scaled one and a defective one.
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for trial in 0..50 {
        let mut m = SMatrix::<f64, 6, 6>::from_fn(|_, _| next());
        if trial % 5 == 0 {
            // Scale rows and columns by 10^±3 (a diagonal similarity; eigenvalues unchanged).
            let d = SMatrix::<f64, 6, 6>::from_diagonal(&nalgebra::SVector::from_fn(|i, _| {
                10f64.powi(i as i32 - 3)
            }));
            m = d * m * d.try_inverse().unwrap();
        }
        let ours = linalg::eigenvalues(&m).unwrap();
        let theirs = reference_eigenvalues(&m);
        let scale = m.norm();
        for (x, y) in ours.iter().zip(&theirs) {
            assert!((x - y).norm() <= 1e-10 * scale, "trial {trial}: {x} vs {y}");
        }
    }
    // Jordan block: eigenvalue 2 (triple), accurate only to ε^(1/3).
    let j = mat([[2.0, 1.0, 0.0], [0.0, 2.0, 1.0], [0.0, 0.0, 2.0]]);
    let p = mat([[1.0, 2.0, 0.0], [0.0, 1.0, 3.0], [1.0, 0.0, 1.0]]);
    let m = p * j * p.try_inverse().unwrap();
    for l in linalg::eigenvalues(&m).unwrap() {
        assert!((l - Complex::new(2.0, 0.0)).norm() < 1e-4, "{l}");
    }
    assert!(linalg::eigenvalues(&mat([[f64::NAN]])).is_none());
}

// ---------------------------------------------------------------------------------------------
// Precondition errors
// ---------------------------------------------------------------------------------------------

fn ok_2x2() -> (
    SMatrix<f64, 2, 2>,
    SMatrix<f64, 2, 1>,
    SMatrix<f64, 2, 2>,
    SMatrix<f64, 1, 1>,
) {
    (
        mat([[0.0, 1.0], [0.0, 0.0]]),
        mat([[0.0], [1.0]]),
        diag([1.0, 2.0]),
        mat([[1.0]]),
    )
}

#[test]
fn error_non_finite() {
    let (mut a, b, q, r) = ok_2x2();
    a[(0, 1)] = f64::NAN;
    assert_eq!(
        linalg::care(&a, &b, &q, &r),
        Err(RiccatiError::NonFinite { matrix: "a" })
    );
    let (a, mut b, q, r) = ok_2x2();
    b[(1, 0)] = f64::INFINITY;
    assert_eq!(
        linalg::dare(&a, &b, &q, &r),
        Err(RiccatiError::NonFinite { matrix: "b" })
    );
    let (a, b, q, _) = ok_2x2();
    assert_eq!(
        linalg::lqe(&a, &b, &b.transpose(), &mat([[1.0]]), &mat([[f64::NAN]])),
        Err(RiccatiError::NonFinite { matrix: "rn" })
    );
    let _ = q;
}

#[test]
fn error_not_symmetric() {
    let (a, b, _, r) = ok_2x2();
    let q = mat([[1.0, 0.5], [0.0, 1.0]]);
    assert!(matches!(
        linalg::care(&a, &b, &q, &r),
        Err(RiccatiError::NotSymmetric { matrix: "q", .. })
    ));
}

#[test]
fn error_r_not_positive_definite() {
    let (a, b, q, _) = ok_2x2();
    for r in [0.0, -1.0] {
        let e = linalg::care(&a, &b, &q, &mat([[r]]));
        assert_eq!(
            e,
            Err(RiccatiError::RNotPositiveDefinite {
                matrix: "r",
                min_eigenvalue: r
            })
        );
        assert!(matches!(
            linalg::dlqr(&a, &b, &q, &mat([[r]])),
            Err(RiccatiError::RNotPositiveDefinite { .. })
        ));
    }
    // Indefinite 2×2 R (eigenvalues 3, −1).
    let b2 = SMatrix::<f64, 2, 2>::identity();
    let r2 = mat([[1.0, 2.0], [2.0, 1.0]]);
    match linalg::care(&a, &b2, &q, &r2) {
        Err(RiccatiError::RNotPositiveDefinite {
            matrix: "r",
            min_eigenvalue,
        }) => {
            assert!((min_eigenvalue + 1.0).abs() < 1e-14)
        }
        other => panic!("{other:?}"),
    }
    // LQE names its noise intensity.
    assert!(matches!(
        linalg::lqe(&a, &b, &b.transpose(), &mat([[1.0]]), &mat([[0.0]])),
        Err(RiccatiError::RNotPositiveDefinite { matrix: "rn", .. })
    ));
}

#[test]
fn error_q_not_positive_semidefinite() {
    let (a, b, _, r) = ok_2x2();
    match linalg::care(&a, &b, &diag([1.0, -1.0]), &r) {
        Err(RiccatiError::QNotPositiveSemidefinite {
            matrix: "q",
            min_eigenvalue,
            ..
        }) => {
            assert_eq!(min_eigenvalue, -1.0)
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        linalg::dare(&a, &b, &diag([1.0, -1e-3]), &r),
        Err(RiccatiError::QNotPositiveSemidefinite { .. })
    ));
    // A rounding-size negative eigenvalue is tolerated.
    check_care("Q with λ = −1e-14", &a, &b, &diag([1.0, -1e-14]), &r, 1e-13);
    assert!(matches!(
        linalg::lqe(&a, &b, &b.transpose(), &mat([[-1.0]]), &mat([[1.0]])),
        Err(RiccatiError::QNotPositiveSemidefinite { matrix: "qn", .. })
    ));
}

#[test]
fn error_not_stabilisable() {
    // The unstable mode λ = 1 (λ = 1.5 in discrete time) is not reached by the input.
    let b = mat([[0.0], [1.0]]);
    let q = SMatrix::<f64, 2, 2>::identity();
    let r = mat([[1.0]]);
    match linalg::care(&diag([1.0, -1.0]), &b, &q, &r) {
        Err(RiccatiError::NotStabilisable { eigenvalue }) => {
            assert!((eigenvalue - Complex::new(1.0, 0.0)).norm() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        linalg::dare(&diag([1.5, 0.5]), &b, &q, &r),
        Err(RiccatiError::NotStabilisable { .. })
    ));
    // A marginal uncontrollable mode also fails (stabilisability needs Re λ < 0 for it).
    assert!(matches!(
        linalg::care(&diag([0.0, -1.0]), &b, &q, &r),
        Err(RiccatiError::NotStabilisable { .. })
    ));
    // CAREX 2.4 at ε = 0: two identical undamped rotations, one input.
    let b4 = mat([[1.0], [1.0], [1.0], [1.0]]);
    assert!(matches!(
        linalg::care(
            &carex_2_4_a(0.0),
            &b4,
            &SMatrix::<f64, 4, 4>::identity(),
            &r
        ),
        Err(RiccatiError::NotStabilisable { .. })
    ));
    // LQE: (C, A) not detectable — an unstable state the output does not see.
    assert!(matches!(
        linalg::lqe(&diag([1.0, -1.0]), &q, &mat([[0.0, 1.0]]), &q, &r),
        Err(RiccatiError::NotStabilisable { .. })
    ));
}

#[test]
fn error_imaginary_axis() {
    // Undamped oscillator, controllable, but Q = 0 does not see it: Hamiltonian eigenvalues ±i.
    let a = mat([[0.0, 1.0], [-1.0, 0.0]]);
    let b = mat([[0.0], [1.0]]);
    let r = mat([[1.0]]);
    match linalg::care(&a, &b, &SMatrix::zeros(), &r) {
        Err(RiccatiError::ImaginaryAxisEigenvalues { eigenvalue }) => {
            assert!((eigenvalue.norm() - 1.0).abs() < 1e-12 && eigenvalue.re.abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    // Double integrator with only the velocity weighted: the position mode λ = 0 is unobservable.
    assert!(matches!(
        linalg::care(&mat([[0.0, 1.0], [0.0, 0.0]]), &b, &diag([0.0, 1.0]), &r),
        Err(RiccatiError::ImaginaryAxisEigenvalues { .. })
    ));
    // Observed, the same oscillator is fine.
    check_care("oscillator, Q = I", &a, &b, &SMatrix::identity(), &r, 1e-14);
}

#[test]
fn error_unit_circle() {
    // Rotation by 0.3 rad, controllable, unobserved by Q = 0: symplectic eigenvalues e^{±0.3i}.
    let (s, c) = 0.3f64.sin_cos();
    let a = mat([[c, -s], [s, c]]);
    let b = mat([[0.0], [1.0]]);
    let r = mat([[1.0]]);
    match linalg::dare(&a, &b, &SMatrix::zeros(), &r) {
        Err(RiccatiError::UnitCircleEigenvalues { eigenvalue }) => {
            assert!((eigenvalue.norm() - 1.0).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    check_dare("rotation, Q = I", &a, &b, &SMatrix::identity(), &r, 1e-14);
}

#[test]
fn zero_q_with_stable_a_gives_zero() {
    // Q = 0 and A Hurwitz (Schur stable): S = 0, K = 0, no boundary modes.
    let a = mat([[-1.0, 2.0], [0.0, -3.0]]);
    let b = mat([[0.0], [1.0]]);
    let sol = linalg::care(&a, &b, &SMatrix::zeros(), &mat([[1.0]])).unwrap();
    assert!(sol.s.norm() < 1e-15, "{}", sol.s);
    let sol = linalg::dare(&(a * 0.2), &b, &SMatrix::zeros(), &mat([[1.0]])).unwrap();
    assert!(sol.s.norm() < 1e-15, "{}", sol.s);
}

#[test]
fn zero_q_with_unstable_a_mirrors_the_poles() {
    // Q = 0, A = 1, B = 1, R = 1: 2S − S² = 0 ⇒ stabilising S = 2, pole −1 (the mirror image).
    let sol = linalg::care(&mat([[1.0]]), &mat([[1.0]]), &mat([[0.0]]), &mat([[1.0]])).unwrap();
    assert!((sol.s[(0, 0)] - 2.0).abs() < 1e-14);
    assert!((sol.closed_loop_eigenvalues[0].re + 1.0).abs() < 1e-14);
}

/// A controllable 2-state system that a release build once reported as not stabilisable (a
/// wrong X Xᵀ in the PBH test); the dev profile compiles susp-core optimised, so `cargo test`
/// checks the release code.
#[test]
fn controllable_system_is_stabilisable_in_every_build() {
    let a = SMatrix::<f64, 2, 2>::new(
        1.0513971953134549,
        0.12844737921255336,
        -0.9036632440860151,
        0.1517390018662075,
    );
    let b = SMatrix::<f64, 2, 1>::new(-0.11776884419299946, -1.8282444640377475);
    let q = SMatrix::<f64, 2, 2>::identity();
    let r = SMatrix::<f64, 1, 1>::new(1.0);
    let sol = linalg::care(&a, &b, &q, &r).expect("(A, B) is controllable: det[B, AB] = -0.635");
    assert!(sol.diagnostics.residual < 1e-12, "{:?}", sol.diagnostics);
    assert!(sol.diagnostics.spectral_abscissa < 0.0);
}
