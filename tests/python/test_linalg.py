"""susp.lqr / dlqr / lqe / care / dare against independent truths: python-control's analytic
scalar cases, scipy's Schur-method solvers on random stabilisable systems, the defining
equations (K and E from S), the estimator/regulator duality, and one bad input per error."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

import susp

sl = pytest.importorskip("scipy.linalg")

EPS = float(np.finfo(float).eps)
CASES = 120
Arr = npt.NDArray[np.float64]


# ---------------------------------------------------------------------------------------------
# python-control's analytic scalar cases (statefbk_test.py: test_LQR_integrator, test_DLQR_3args,
# test_LQE): A = 0, B = 1, Q = 10, R = 2.


def test_lqr_integrator_is_sqrt_qr() -> None:
    k, s, e = susp.lqr(0.0, 1.0, 10.0, 2.0)
    assert s.shape == (1, 1) and k.shape == (1, 1) and e.shape == (1,)
    assert s[0, 0] == pytest.approx(np.sqrt(20.0), rel=1e-14)
    assert k[0, 0] == pytest.approx(np.sqrt(20.0) / 2.0, rel=1e-14)
    assert e.dtype == np.complex128 and e[0] == pytest.approx(-np.sqrt(20.0) / 2.0, rel=1e-14)


def test_dlqr_zero_dynamics_is_q() -> None:
    # x(k+1) = u(k): nothing to control, S = Q, K = 0, pole at 0.
    k, s, e = susp.dlqr(np.array([[0.0]]), [[1.0]], [[10.0]], [[2.0]])
    assert s[0, 0] == pytest.approx(10.0, rel=1e-14)
    assert k[0, 0] == pytest.approx(0.0, abs=1e-14)
    assert abs(e[0]) <= 1e-14


def test_lqe_scalar_is_sqrt_gqgr() -> None:
    g, qn, rn = 0.1, 10.0, 2.0
    l, p, e = susp.lqe(0.0, g, 1.0, qn, rn)
    p_expected = np.sqrt(g * qn * g * rn)
    assert p[0, 0] == pytest.approx(p_expected, rel=1e-14)
    assert l[0, 0] == pytest.approx(p_expected / rn, rel=1e-14)
    assert e[0] == pytest.approx(-p_expected / rn, rel=1e-14)


def test_scalar_care_closed_form() -> None:
    # a s² / r... : 2 a s − s² b² / r + q = 0 ⇒ s = r (a + √(a² + b² q / r)) / b².
    a, b, q, r = 1.5, 0.7, 3.0, 0.4
    sol = susp.care(a, b, q, r)
    s = r * (a + np.sqrt(a * a + b * b * q / r)) / (b * b)
    assert sol.s[0, 0] == pytest.approx(s, rel=1e-14)
    assert sol.e[0].real == pytest.approx(a - b * b * s / r, rel=1e-13)
    assert sol.residual < 1e-14 and sol.spectral_abscissa < 0


def test_python_control_care_example() -> None:
    # mateqn_test.py test_care (R = I): the residual of the equation is zero.
    a = np.array([[-2.0, -1.0], [-1.0, -1.0]])
    q = np.array([[0.0, 0.0], [0.0, 1.0]])
    b = np.array([[1.0, 0.0], [0.0, 4.0]])
    sol = susp.care(a, b, q, np.eye(2))
    x = sol.s
    np.testing.assert_allclose(a.T @ x + x @ a - x @ b @ b.T @ x + q, 0.0, atol=1e-14)
    assert "RiccatiSolution" in repr(sol)


# ---------------------------------------------------------------------------------------------
# Random stabilisable systems against scipy


def _system(rng: np.random.Generator, discrete: bool) -> tuple[Arr, Arr, Arr, Arr]:
    """A random (A, B, Q, R), n = 2..14, m = 1..min(4, n): A with modes on both sides of the
    stability boundary, (A, B) generically controllable, Q ⪰ 0 of random rank (generically
    detectable modes), R ≻ 0, weights over several decades."""
    n = int(rng.integers(2, 15))
    m = int(rng.integers(1, min(4, n) + 1))
    a = rng.standard_normal((n, n)) / np.sqrt(n)
    if discrete:
        a *= 1.2  # spectral radius ≈ 1.2: some unstable modes
    b = rng.standard_normal((n, m))
    x = rng.standard_normal((n, int(rng.integers(1, n + 1))))
    q = x @ x.T * 10.0 ** rng.uniform(-2, 3)
    y = rng.standard_normal((m, m))
    r = (y @ y.T + m * np.eye(m)) * 10.0 ** rng.uniform(-2, 2)
    return a, b, q, r


def _condition(a: Arr, b: Arr, q: Arr, r: Arr, s: Arr, discrete: bool) -> float:
    """Relative condition number estimate of the Riccati solution (Byers 1985, Sun 1998 style):
    the size of the equation's terms over ‖S‖ times the separation of the closed-loop Lyapunov
    (Stein) operator, sep = σ_min of its Kronecker matrix."""
    n = a.shape[0]
    eye = np.eye(n)
    if discrete:
        k = np.linalg.solve(r + b.T @ s @ b, b.T @ s @ a)
        ac = a - b @ k
        op = np.kron(ac.T, ac.T) - np.eye(n * n)
        terms = np.linalg.norm(q) + 2 * np.linalg.norm(a) ** 2 * np.linalg.norm(s)
    else:
        g = b @ np.linalg.solve(r, b.T)
        ac = a - g @ s
        op = np.kron(eye, ac.T) + np.kron(ac.T, eye)
        terms = (
            np.linalg.norm(q)
            + 2 * np.linalg.norm(a) * np.linalg.norm(s)
            + np.linalg.norm(g) * np.linalg.norm(s) ** 2
        )
    sep = float(np.linalg.svd(op, compute_uv=False)[-1])
    return float(terms / (sep * np.linalg.norm(s)))


def _tolerance(cond: float) -> float:
    """1e-8, loosened for a badly conditioned case: both solvers are backward stable at best,
    so each may be off by about κ ε; 1e4 κ ε leaves a margin for the κ estimate."""
    return max(1e-8, 1e4 * cond * EPS)


@pytest.mark.parametrize("discrete", [False, True], ids=["care", "dare"])
def test_agrees_with_scipy_on_random_systems(discrete: bool, capsys: Any) -> None:
    rng = np.random.default_rng(20140804 + discrete)
    worst = (0.0, 0.0, 0.0, 0)  # (error / tolerance, error, condition, n)
    worst_err = 0.0
    for _ in range(CASES):
        a, b, q, r = _system(rng, discrete)
        if discrete:
            ref = sl.solve_discrete_are(a, b, q, r)
            sol = susp.dare(a, b, q, r)
            assert sol.spectral_radius < 1
        else:
            ref = sl.solve_continuous_are(a, b, q, r)
            sol = susp.care(a, b, q, r)
            assert sol.spectral_abscissa < 0
        cond = _condition(a, b, q, r, ref, discrete)
        err = float(np.linalg.norm(sol.s - ref) / np.linalg.norm(ref))
        assert np.array_equal(sol.s, sol.s.T)
        # The backward error grows with the conditioning like the forward error does.
        assert sol.residual < max(1e-10, 1e3 * np.finfo(float).eps * cond), (sol, cond, a.shape)
        assert err <= _tolerance(cond), (err, cond, a.shape)
        worst_err = max(worst_err, err)
        if err / _tolerance(cond) > worst[0]:
            worst = (err / _tolerance(cond), err, cond, a.shape[0])
    with capsys.disabled():
        kind = "dare" if discrete else "care"
        print(
            f"\n{kind}: {CASES} random systems, worst relative error vs scipy {worst_err:.2e}; "
            f"closest to tolerance: error {worst[1]:.2e} at condition {worst[2]:.1e} (n = {worst[3]})"
        )


@pytest.mark.parametrize("discrete", [False, True], ids=["lqr", "dlqr"])
def test_gain_and_poles_follow_from_s(discrete: bool) -> None:
    rng = np.random.default_rng(7 + discrete)
    for _ in range(30):
        a, b, q, r = _system(rng, discrete)
        design = susp.dlqr if discrete else susp.lqr
        k, s, e = design(a, b, q, r)
        if discrete:
            k_ref = np.linalg.solve(r + b.T @ s @ b, b.T @ s @ a)
        else:
            k_ref = np.linalg.solve(r, b.T @ s)
        np.testing.assert_allclose(k, k_ref, rtol=1e-12, atol=1e-12 * np.abs(k_ref).max())
        sol = (susp.dare if discrete else susp.care)(a, b, q, r)
        np.testing.assert_array_equal(s, sol.s)
        np.testing.assert_array_equal(e, sol.e)
        # E = eig(A − BK), in susp's order (real part, then imaginary part).
        ref = np.linalg.eigvals(a - b @ k)
        ref = ref[np.lexsort((ref.imag, ref.real))]
        np.testing.assert_allclose(e, ref, rtol=1e-8, atol=1e-8 * np.abs(ref).max())
        assert list(e) == sorted(e, key=lambda z: (z.real, z.imag))
        if discrete:
            assert np.abs(e).max() < 1
        else:
            assert e.real.max() < 0


def test_lqe_is_lqr_of_the_dual() -> None:
    rng = np.random.default_rng(1960)
    for _ in range(30):
        a, b, q, r = _system(rng, False)
        c = b.T
        # G = I: the same computation, bit for bit.
        l, p, e = susp.lqe(a, np.eye(a.shape[0]), c, q, r)
        k, s, e_dual = susp.lqr(a.T, c.T, q, r)
        np.testing.assert_array_equal(l, k.T)
        np.testing.assert_array_equal(p, s)
        np.testing.assert_array_equal(e, e_dual)
        # A general G with w ≠ n noise inputs: the dual weight is G QN Gᵀ.
        w = int(rng.integers(1, 6))
        g = rng.standard_normal((a.shape[0], w))
        qn = np.diag(rng.uniform(0.5, 2.0, w))
        l, p, e = susp.lqe(a, g, c, qn, r)
        gqg = g @ qn @ g.T
        k, s, _ = susp.lqr(a.T, c.T, gqg, r)
        # Rounding in G QN Gᵀ differs between the two routes: a perturbation of the data.
        tol = _tolerance(_condition(a.T, c.T, gqg, r, s, False))
        assert np.linalg.norm(p - s) <= tol * np.linalg.norm(s)
        assert np.linalg.norm(l - k.T) <= tol * np.linalg.norm(k)
        ref = sl.solve_continuous_are(a.T, c.T, gqg, r)
        assert np.linalg.norm(p - ref) <= tol * np.linalg.norm(ref)
        ref = np.linalg.eigvals(a - l @ c)
        np.testing.assert_allclose(np.sort_complex(e), np.sort_complex(ref), rtol=1e-8,
                                   atol=1e-8 * np.abs(ref).max())


def test_every_supported_size_runs() -> None:
    # Each monomorphised instance is reached: n = 1..14, m = 1..min(4, n) (and p for lqe).
    rng = np.random.default_rng(3)
    for n in range(1, 15):
        for m in range(1, min(4, n) + 1):
            a = rng.standard_normal((n, n)) / np.sqrt(n)
            b = rng.standard_normal((n, m))
            k, s, e = susp.lqr(a, b, np.eye(n), np.eye(m))
            assert k.shape == (m, n) and s.shape == (n, n) and e.shape == (n,)
            k, s, e = susp.dlqr(a, b, np.eye(n), np.eye(m))
            assert k.shape == (m, n) and np.abs(e).max() < 1
            l, p, e = susp.lqe(a, np.eye(n), b.T, np.eye(n), np.eye(m))
            assert l.shape == (n, m) and p.shape == (n, n)


def test_accepts_integer_and_non_contiguous_input() -> None:
    a = np.asfortranarray(np.array([[0, 1], [0, 0]]))
    b = np.array([[0, 0], [1, 0]])[:, :1]
    k, s, _ = susp.lqr(a, b, np.eye(2, dtype=int), [[1]])
    # Double integrator with Q = I, R = 1: S = [[√3, 1], [1, √3]], K = [1, √3].
    np.testing.assert_allclose(s, [[np.sqrt(3), 1], [1, np.sqrt(3)]], rtol=1e-13)
    np.testing.assert_allclose(k, [[1, np.sqrt(3)]], rtol=1e-13)


# ---------------------------------------------------------------------------------------------
# Errors: one bad input per precondition

STABLE = np.array([[-1.0, 0.5], [0.0, -2.0]])
B1 = np.array([[0.0], [1.0]])
I2 = np.eye(2)


@pytest.mark.parametrize("func", ["lqr", "dlqr", "care", "dare"])
@pytest.mark.parametrize(
    ("args", "reason", "matrix"),
    [
        ((STABLE * 0.3, B1, I2, [[-1.0]]), "r_not_positive_definite", "r"),
        ((STABLE * 0.3, B1, I2, [[0.0]]), "r_not_positive_definite", "r"),
        ((STABLE * 0.3, B1, np.diag([1.0, -1.0]), 1.0), "q_not_positive_semidefinite", "q"),
        ((STABLE * 0.3, B1, [[1.0, 0.5], [0.0, 1.0]], 1.0), "not_symmetric", "q"),
        ((STABLE * 0.3, B1, I2, np.nan), "non_finite", "r"),
        ((STABLE * 0.3, [[np.inf], [1.0]], I2, 1.0), "non_finite", "b"),
        # An unstable mode (2 in continuous time, 2 in discrete time) that B does not reach.
        (([[2.0, 0.0], [0.0, 0.5]], B1, I2, 1.0), "not_stabilisable", None),
    ],
)
def test_precondition_errors(
    func: str, args: tuple[Any, ...], reason: str, matrix: str | None
) -> None:
    with pytest.raises(susp.RiccatiError) as info:
        getattr(susp, func)(*args)
    assert isinstance(info.value, susp.SuspError)
    assert info.value.reason == reason
    assert info.value.matrix == matrix
    assert str(info.value).startswith(f"{func}: ")


def test_boundary_modes_unobservable_from_q() -> None:
    # An undamped oscillator (eigenvalues ±i) that Q does not see: the Hamiltonian has
    # eigenvalues on the imaginary axis. A rotation (|λ| = 1) is the discrete-time analogue.
    osc = np.array([[0.0, 1.0], [-1.0, 0.0]])
    with pytest.raises(susp.RiccatiError, match="imaginary axis") as info:
        susp.lqr(osc, I2, np.zeros((2, 2)), I2)
    assert info.value.reason == "imaginary_axis"
    rot = np.array([[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]])
    with pytest.raises(susp.RiccatiError, match="unit circle") as info:
        susp.dare(rot, I2, np.zeros((2, 2)), I2)
    assert info.value.reason == "unit_circle"
    # Seen by Q, the same systems are fine.
    assert susp.care(osc, I2, I2, I2).spectral_abscissa < 0
    assert susp.dlqr(rot, I2, I2, I2)[1].shape == (2, 2)


def test_lqe_errors_name_the_estimator_arguments() -> None:
    with pytest.raises(susp.RiccatiError) as info:
        susp.lqe(STABLE, I2, B1.T, I2, [[-1.0]])
    assert (info.value.reason, info.value.matrix) == ("r_not_positive_definite", "rn")
    with pytest.raises(susp.RiccatiError) as info:
        susp.lqe(STABLE, I2, B1.T, np.diag([1.0, -1.0]), 1.0)
    assert (info.value.reason, info.value.matrix) == ("q_not_positive_semidefinite", "qn")
    with pytest.raises(susp.RiccatiError) as info:
        susp.lqe(STABLE, [[np.nan], [0.0]], B1.T, 1.0, 1.0)
    assert (info.value.reason, info.value.matrix) == ("non_finite", "g")
    # The unstable mode 2 is not seen by C = [0, 1]: (C, A) not detectable.
    with pytest.raises(susp.RiccatiError) as info:
        susp.lqe([[2.0, 0.0], [0.0, -1.0]], I2, B1.T, I2, 1.0)
    assert info.value.reason == "not_stabilisable"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((np.ones((2, 3)), B1, I2, 1.0), r"`a` must be square \(n, n\), got \(2, 3\)"),
        ((I2, np.ones((3, 1)), I2, 1.0), r"`b` must have shape \(n, m\) = \(2, 1\), got \(3, 1\)"),
        ((I2, B1, np.eye(3), 1.0), r"`q` must have shape \(n, n\) = \(2, 2\), got \(3, 3\)"),
        ((I2, B1, I2, I2), r"`r` must have shape \(m, m\) = \(1, 1\), got \(2, 2\)"),
        ((np.eye(15), np.ones((15, 1)), np.eye(15), 1.0), r"n = 15 .*supported: n = 1..=14"),
        ((np.eye(6), np.ones((6, 5)), np.eye(6), np.eye(5)), r"m = 5 .*supported: m = 1..=4"),
        ((np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((0, 0)), 1.0), r"n = 0 .*n = 1..=14"),
        (([1.0, 2.0], B1, I2, 1.0), r"`a` must be a 2-D array .* shape \(2,\)"),
        ((np.ones((1, 1, 1)), 1.0, 1.0, 1.0), r"`a` must be a 2-D array .*3-D"),
    ],
)
def test_shape_errors_are_value_errors(args: tuple[Any, ...], message: str) -> None:
    for func in (susp.lqr, susp.dlqr, susp.care, susp.dare):
        with pytest.raises(ValueError, match=message):
            func(*args)


def test_lqe_shape_errors() -> None:
    with pytest.raises(ValueError, match=r"`g` must have shape \(n, w\) = \(2, 1\), got \(3, 1\)"):
        susp.lqe(I2, np.ones((3, 1)), B1.T, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"`c` must have shape \(p, n\) = \(1, 2\), got \(1, 3\)"):
        susp.lqe(I2, I2, np.ones((1, 3)), I2, 1.0)
    with pytest.raises(ValueError, match=r"`qn` must have shape \(w, w\) = \(2, 2\)"):
        susp.lqe(I2, I2, B1.T, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"p = 5 .*p = 1..=4"):
        susp.lqe(np.eye(5), np.eye(5), np.eye(5), np.eye(5), np.eye(5))
    with pytest.raises(ValueError, match=r"w = 15 .*w = 1..=14"):
        susp.lqe(I2, np.ones((2, 15)), B1.T, np.eye(15), 1.0)


@pytest.mark.parametrize("bad", [np.array([[1j]]), "abc", np.array([[None]], dtype=object)])
def test_non_real_input_is_a_type_error(bad: Any) -> None:
    with pytest.raises(TypeError, match="`q` must be a real numeric array"):
        susp.lqr(1.0, 1.0, bad, 1.0)


def test_error_class_defaults() -> None:
    assert issubclass(susp.RiccatiError, susp.SuspError)
    e = susp.RiccatiError("raised from Python")
    assert e.reason == "" and e.matrix is None


# ---------------------------------------------------------------------------------------------
# Typing


@pytest.mark.skipif(importlib.util.find_spec("mypy") is None, reason="mypy not installed")
def test_mypy_strict_checks_linalg_use(tmp_path: Path) -> None:
    good = tmp_path / "good.py"
    good.write_text(
        "import numpy as np\n"
        "import numpy.typing as npt\n"
        "import susp\n"
        "k, s, e = susp.lqr(np.eye(2), [[0.0], [1.0]], np.eye(2), 1.0)\n"
        "kk: npt.NDArray[np.float64] = k\n"
        "ee: npt.NDArray[np.complex128] = e\n"
        "sol = susp.dare(0.5, 1.0, 1.0, 1.0)\n"
        "res: float = sol.residual\n"
        "it: int = sol.iterations\n"
        "l, p, _ = susp.lqe(np.eye(2), np.eye(2), [[1.0, 0.0]], np.eye(2), 1.0)\n"
        "try:\n"
        "    susp.care(1.0, 0.0, 1.0, 1.0)\n"
        "except susp.RiccatiError as err:\n"
        "    why: str = err.reason\n"
        "    arg: str | None = err.matrix\n"
    )
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import susp\n"
        "sol = susp.care(1.0, 1.0, 1.0, 1.0)\n"
        "n: int = sol.s\n"  # an array
        "k, s = susp.lqr(1.0, 1.0, 1.0, 1.0)\n"  # three values
        "susp.lqr(a=1.0, b=1.0, q=1.0, r=1.0)\n"  # positional only
    )
    for path, errors in ((good, 0), (bad, 3)):
        proc = subprocess.run(
            [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(path)],
            capture_output=True,
            text=True,
        )
        lines = {row.split(": error:")[0] for row in proc.stdout.splitlines() if ": error:" in row}
        assert len(lines) == errors, proc.stdout
