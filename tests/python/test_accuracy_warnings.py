"""From Python: accuracy warnings and finite roads.

A step that RK4 keeps stable but not accurate is a `UserWarning` from `run`, `check` and
`sweep` (the CLI prints the same text on stderr); `[sim] accuracy = "strict"` makes it a
`ScenarioError` at `sim.dt`. A filtered-noise grid too fine for the run is a `ScenarioError` at
`road.dx`, never a run with NaN metrics.
"""

from __future__ import annotations

import copy
import math
import warnings
from typing import Any

import pytest

import susp
from support import SCENARIO_DIR

COARSE: dict[str, Any] = {
    "name": "coarse",
    "sim": {"duration": 10.0, "dt": 0.04, "log_rate": 25.0},
    "vehicle": {"model": "quarter-car"},
    "road": {"kind": "sine", "amplitude": 0.0254, "frequency": 1.0},
}


def test_a_coarse_step_warns_and_still_runs() -> None:
    with pytest.warns(UserWarning, match="steps per period") as record:
        r = susp.run(COARSE)
    assert any("fastest mode" in str(w.message) for w in record)
    assert all(math.isfinite(float(v)) for v in r.metrics.values())
    with pytest.warns(UserWarning, match="use dt ≤"):
        susp.check(COARSE)


def test_the_warning_can_be_made_an_exception() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(UserWarning, match="steps per period"):
            susp.run(COARSE)


def test_strict_accuracy_is_a_scenario_error() -> None:
    strict = copy.deepcopy(COARSE)
    strict["sim"]["accuracy"] = "strict"
    with pytest.raises(susp.ScenarioError) as e:
        susp.run(strict)
    assert e.value.key == "sim.dt"
    assert "strict" in str(e.value)


def test_a_shipped_scenario_runs_without_warnings() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        susp.check(SCENARIO_DIR / "alleyne-hedrick" / "passive-sine-1hz.toml")


@pytest.mark.parametrize("dx", [1e-300, 1e-9])
def test_a_vanishing_noise_grid_is_a_scenario_error(dx: float) -> None:
    scn: dict[str, Any] = {
        "name": "noise",
        "sim": {"duration": 10.0, "dt": 1e-3},
        "vehicle": {"model": "quarter-car"},
        "road": {
            "kind": "iso8608",
            "class": "C",
            "speed": 20.0,
            "method": "filtered-noise",
            "dx": dx,
        },
    }
    # check, not run: the old code accepted it, and its run of dx = 1e-9 never finished.
    with pytest.raises(susp.ScenarioError) as e:
        susp.check(scn)
    assert e.value.key == "road.dx"
    assert "at most" in str(e.value)
