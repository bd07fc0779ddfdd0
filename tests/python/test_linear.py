"""susp.linearize and susp.frequency_response against independent truth: the closed-form
transfer functions of the passive and sky-hook quarter car (written out here in numpy), scipy's
state-space frequency response of the returned matrices, and the wheel-hop invariant point."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest
import scipy.signal

import susp
from support import SCENARIO_DIR

SKYHOOK = SCENARIO_DIR / "alleyne-hedrick" / "skyhook-sine-1hz.toml"
PASSIVE = SCENARIO_DIR / "alleyne-hedrick" / "passive-sine-1hz.toml"
LYAPUNOV = SCENARIO_DIR / "hashemipour-2014" / "lyapunov-bump.toml"
# Alleyne & Hedrick's car (the preset of both scenarios).
MS, MU, KS, BS, KT = 290.0, 59.0, 16_812.0, 1_000.0, 190_000.0


def closed_form(f: np.ndarray, c: float) -> dict[str, np.ndarray]:
    """Body acceleration, travel and tyre deflection per metre of road height of the quarter
    car with sky-hook damping c (0: passive) and an undamped tyre, by Cramer's rule on
    (m_s s² + P_s + c s) Z_s − P_s Z_u = 0, −(P_s + c s) Z_s + (m_u s² + P_s + k_t) Z_u = k_t Z_r."""
    s = 2j * np.pi * f
    ps = KS + BS * s
    det = (MS * s**2 + ps + c * s) * (MU * s**2 + ps + KT) - ps * (ps + c * s)
    zs = ps * KT / det
    zu = (MS * s**2 + ps + c * s) * KT / det
    return {"sprung_accel": s**2 * zs, "susp_travel": zs - zu, "tyre_deflection": zu - 1.0}


@pytest.mark.parametrize(("path", "c"), [(PASSIVE, 0.0), (SKYHOOK, 3000.0)])
def test_response_equals_the_closed_form(path: object, c: float) -> None:
    f = np.geomspace(0.1, 30.0, 300)
    want = closed_form(f, c)
    r = susp.frequency_response(path, f, outputs=list(want))
    assert r.outputs == list(want)
    assert r.input == "road_height" and r.input_unit == "m"
    for i, name in enumerate(r.outputs):
        np.testing.assert_allclose(r.response[i], want[name], rtol=1e-9, err_msg=name)
    np.testing.assert_allclose(r.gain, np.abs(r.response))
    np.testing.assert_allclose(r.phase_deg, np.degrees(np.angle(r.response)))
    assert set(r.wk_weighted_gain) == {"sprung_accel"}


def test_matrices_have_names_and_scipy_gives_the_same_response() -> None:
    m = susp.linearize(SKYHOOK)
    assert m.law == "skyhook" and m.model == "quarter-car"
    assert m.states == ["z_s", "z_s_dot", "z_u", "z_u_dot"]
    assert m.inputs == ["road_height", "road_velocity", "force"]
    assert m.units["inputs"] == ["m", "m/s", "N"]
    assert m.a.shape == (4, 4) and m.b.shape == (4, 3)
    assert m.c.shape == (len(m.outputs), 4) and m.d.shape == (len(m.outputs), 3)
    np.testing.assert_allclose(m.a[1], [-KS / MS, -(BS + 3000.0) / MS, KS / MS, BS / MS], rtol=1e-12)
    f = np.array([0.5, 1.0, 4.0, 12.0])
    k = m.inputs.index("force")
    r = susp.frequency_response(m, f, input="force")
    for j, w in enumerate(2 * np.pi * f):
        # LAPACK on the returned arrays: C (jωI − A)⁻¹ B + D.
        h = m.c @ np.linalg.solve(1j * w * np.eye(4) - m.a, m.b[:, k]) + m.d[:, k]
        np.testing.assert_allclose(r.response[:, j], h, rtol=1e-11, atol=1e-18)
    # scipy's single-output state-space response of the body acceleration agrees too (its
    # conversion to a transfer function costs it digits: 1e-7).
    i = m.outputs.index("sprung_accel")
    sys = scipy.signal.StateSpace(m.a, m.b[:, [k]], m.c[[i]], m.d[[i]][:, [k]])
    _, h = scipy.signal.freqresp(sys, 2 * np.pi * f)
    np.testing.assert_allclose(r.response[i], h, rtol=1e-7)
    assert susp.linearize(SKYHOOK, open_loop=True).law is None


def test_wheel_hop_invariant_point() -> None:
    """At ω² = k_t / m_u the body acceleration per road height is k_t / m_s for any force
    between body and wheel (Hrovat 1997): passive and sky-hook agree there, and only there."""
    f0 = np.sqrt(KT / MU) / (2 * np.pi)
    f = np.array([f0, 0.8 * f0])
    g = [susp.frequency_response(p, f, outputs=["sprung_accel"]).gain[0] for p in (PASSIVE, SKYHOOK)]
    np.testing.assert_allclose([g[0][0], g[1][0]], KT / MS, rtol=1e-9)
    assert abs(g[0][1] - g[1][1]) > 0.01 * g[0][1]


def test_errors_are_typed() -> None:
    with pytest.raises(susp.LinearError, match="`lyapunov` controller is not a linear law") as e:
        susp.linearize(LYAPUNOV)
    assert e.value.reason == "not_linear"
    plant = susp.linearize(LYAPUNOV, open_loop=True)
    assert plant.inputs[-1] == "valve_command"
    with pytest.raises(susp.LinearError, match="unknown output `body`") as e:
        susp.frequency_response(PASSIVE, [1.0], outputs=["body"])
    assert e.value.reason == "unknown_output"
    with pytest.raises(susp.LinearError) as e:
        susp.frequency_response(PASSIVE, [-1.0])
    assert e.value.reason == "frequency"
    assert isinstance(e.value, susp.SuspError)


@pytest.mark.skipif(importlib.util.find_spec("control") is None, reason="python-control not installed")
def test_to_control_keeps_the_names_and_the_response() -> None:
    import control

    m = susp.linearize(SKYHOOK)
    sys = m.to_control()
    assert list(sys.input_labels) == m.inputs
    assert list(sys.output_labels) == m.outputs
    w = 2 * np.pi * 3.0
    k = m.inputs.index("force")
    got = control.evalfr(sys, 1j * w)[:, k]
    want = susp.frequency_response(m, [3.0], input="force").response[:, 0]
    np.testing.assert_allclose(got, want, rtol=1e-10)


def test_sine_sweep_of_a_nonlinear_law_meets_the_invariant_point() -> None:
    """The hydraulic actuator under sliding force tracking is no linear law, but its force acts
    between body and wheel: by sine sweep its body acceleration at √(k_t/m_u) is k_t/m_s too,
    and on the passive car the sweep equals the analytic response (0.5 %, 1°)."""
    hydraulic = SCENARIO_DIR / "alleyne-hedrick" / "skyhook-force-tracking-sine-1hz.toml"
    with pytest.raises(susp.LinearError):
        susp.linearize(hydraulic)
    f0 = np.sqrt(KT / MU) / (2 * np.pi)
    r = susp.frequency_response(hydraulic, [f0], outputs=["sprung_accel"], method="sine-sweep", amplitude=0.005)
    np.testing.assert_allclose(r.gain[0, 0], KT / MS, rtol=5e-3)
    f = np.array([0.7, 6.0])
    sweep = susp.frequency_response(PASSIVE, f, method="sine-sweep", jobs=2)
    analytic = susp.frequency_response(PASSIVE, f, outputs=sweep.outputs)
    for i, name in enumerate(sweep.outputs):
        if name == "actuator_force":
            continue  # passive: zero
        np.testing.assert_allclose(sweep.gain[i], analytic.gain[i], rtol=5e-3, err_msg=name)
        np.testing.assert_allclose(sweep.phase_deg[i], analytic.phase_deg[i], atol=1.0, err_msg=name)
    with pytest.raises(ValueError, match="method must be"):
        susp.frequency_response(PASSIVE, f, method="bode")
    with pytest.raises(susp.LinearError) as e:
        susp.frequency_response(PASSIVE, [400.0], method="sine-sweep")
    assert e.value.reason == "sweep"
