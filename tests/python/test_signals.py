"""Signals: one float64 array per logged field at the log rate, with the documented units."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import susp
from support import SCENARIOS, run_or_error, scenario_id

# The units the stubs document (python/susp/_susp.pyi, Result.signals).
DOCUMENTED_UNITS = {
    "t": "s",
    "z_s": "m",
    "z_s_dot": "m/s",
    "z_u": "m",
    "z_u_dot": "m/s",
    "p_l": "Pa",
    "x_v": "m",
    "sprung_accel": "m/s^2",
    "susp_travel": "m",
    "tyre_deflection": "m",
    "actuator_force": "N",
    "road_height": "m",
    "road_velocity": "m/s",
    "force": "N",
    "valve_command": "m",
    "f_des": "N",
}


@pytest.mark.parametrize("path", SCENARIOS, ids=scenario_id)
def test_lengths_dtype_and_units(path: Path) -> None:
    r = run_or_error(path)
    if isinstance(r, susp.SimulationError):
        assert r.time > 0.0 and r.state, "a run that stops names its time and state"
        return
    assert isinstance(r, susp.Result)
    sim = r.scenario["sim"]
    n = round(sim["duration"] * sim["log_rate"]) + 1
    assert list(r.signals)[0] == "t"
    assert list(r.units) == list(r.signals)
    for name, values in r.signals.items():
        assert isinstance(values, np.ndarray)
        assert values.dtype == np.float64 and values.ndim == 1, name
        assert values.shape == (n,), name
        assert np.all(np.isfinite(values)), name
        if name in DOCUMENTED_UNITS:
            assert r.units[name] == DOCUMENTED_UNITS[name], name
        else:  # controller internals and multi-corner fields document their own units
            assert isinstance(r.units[name], str), name
    t = r.signals["t"]
    np.testing.assert_allclose(t, np.arange(n) / sim["log_rate"], rtol=0, atol=1e-12)
    if "z_s" not in r.signals:  # multi-corner models log per-corner fields
        return
    z_s, z_u = r.signals["z_s"], r.signals["z_u"]
    np.testing.assert_allclose(r.signals["susp_travel"], z_s - z_u, rtol=0, atol=1e-15)
    np.testing.assert_allclose(
        r.signals["tyre_deflection"], z_u - r.signals["road_height"], rtol=0, atol=1e-15
    )


def test_hydraulic_states_and_command() -> None:
    r = susp.run(next(p for p in SCENARIOS if p.name == "hydraulic-open-loop-valve.toml"))
    assert {"p_l", "x_v", "valve_command"} <= set(r.signals)
    assert r.units["p_l"] == "Pa"


@pytest.mark.parametrize("path", SCENARIOS, ids=scenario_id)
def test_road_matches_the_run(path: Path) -> None:
    r = run_or_error(path)
    if not isinstance(r, susp.Result) or "road_height" not in r.signals:
        pytest.skip("the run stops by design, or the model has one road per wheel")
    h, v = susp.road(r.scenario["road"], r.signals["t"])
    assert h.dtype == np.float64 and h.shape == r.signals["t"].shape
    assert np.array_equal(h, r.signals["road_height"])
    assert np.array_equal(v, r.signals["road_velocity"])


def test_road_sine_values() -> None:
    t = np.linspace(0.0, 2.0, 401)
    a, f = 0.02, 1.5
    h, v = susp.road({"kind": "sine", "amplitude": a, "frequency": f}, t)
    np.testing.assert_allclose(h, a * np.sin(2 * np.pi * f * t), atol=1e-15)
    np.testing.assert_allclose(v, 2 * np.pi * f * a * np.cos(2 * np.pi * f * t), atol=1e-13)


def test_road_accepts_lists_ints_and_any_order() -> None:
    spec = {"kind": "iso8608", "class": "C", "speed": 20.0, "method": "filtered-noise"}
    h1, _ = susp.road(spec, [3, 0, 1])
    h2, _ = susp.road(spec, np.array([3.0, 0.0, 1.0]))
    assert np.array_equal(h1, h2)
    h3, _ = susp.road(spec, [0.0, 1.0, 3.0])
    assert np.array_equal(h1[[1, 2, 0]], h3)


def test_flat_road() -> None:
    h, v = susp.road({"kind": "flat"}, np.zeros(5))
    assert not h.any() and not v.any()
