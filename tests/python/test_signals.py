"""Signals: one float64 array per logged field at the log rate, with the documented units (every
shipped scenario's are checked by signal_checks.py in test_cli_parity.py, with its one run), and
the road `susp.road` gives."""

from __future__ import annotations

import numpy as np

import susp
from support import SCENARIOS


def test_hydraulic_states_and_command() -> None:
    r = susp.run(next(p for p in SCENARIOS if p.name == "hydraulic-open-loop-valve.toml"))
    assert {"p_l", "x_v", "valve_command"} <= set(r.signals)
    assert r.units["p_l"] == "Pa"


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
