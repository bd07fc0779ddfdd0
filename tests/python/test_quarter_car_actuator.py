"""The corner actuator (lag, saturation, rate limit) of the linear quarter car from Python: the
shipped scenario, the model list, a Python law and the gym stepper on the actuated car."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

import susp
from support import SCENARIO_DIR

SHIPPED = SCENARIO_DIR / "examples" / "bump-skyhook-actuator.toml"

TEXT = """
name = "qa"
[sim]
duration = 1.5
dt = 1e-3
[vehicle]
model = "quarter-car"
actuator_tau = 0.01
actuator_force_max = 600.0
[road]
kind = "bump"
height = 0.05
length = 1.0
speed = 10.0
start = 0.2
[controller]
kind = "skyhook"
c_sky = 3000.0
rate = 500.0
"""


def test_shipped_scenario_lags_and_saturates_the_skyhook_force() -> None:
    r = susp.run(SHIPPED)
    f, cmd = r.signals["actuator_force"], r.signals["force"]
    assert np.array_equal(r.signals["f_1"], f)
    assert np.abs(f).max() <= 500.0 < np.abs(cmd).max()
    # The 20 kN/s slew limit holds on the logged force (500 Hz log) and is reached.
    slew = np.abs(np.diff(f)).max() / 2e-3
    assert 0.95 * 2e4 < slew <= 2e4 * (1 + 1e-9)
    ideal = susp.run(SCENARIO_DIR / "examples" / "bump-skyhook.toml").metrics
    assert r.metrics["actuator_force_peak"] < ideal["actuator_force_peak"]


def test_models_list_the_quarter_cars_lag_state() -> None:
    models = {m["name"]: m for m in susp.models()}
    assert [s["name"] for s in models["quarter-car"]["lag_states"]] == ["f_1"]
    assert models["quarter-car-hydraulic"]["lag_states"] == []
    lin = susp.linearize(TEXT, open_loop=True)
    assert lin.states == ["z_s", "z_s_dot", "z_u", "z_u_dot", "f_1"]
    with pytest.raises(susp.LinearError) as e:
        susp.linearize(TEXT)
    assert e.value.reason == "not_linear"


def test_python_law_on_the_actuated_car_equals_the_kind() -> None:
    want = susp.run(TEXT).metrics
    seen: list[list[str]] = []

    def sky(t: float, m: dict[str, float]) -> float:
        if not seen:
            seen.append(list(m))
        return -3000.0 * m["z_s_dot"]

    got = susp.run(TEXT, controller=sky).metrics
    assert got == want
    assert seen[0][:5] == ["z_s", "z_s_dot", "z_u", "z_u_dot", "f_1"]


def test_lqr_on_the_lagged_car_is_the_dlqr_of_its_linearisation() -> None:
    """The lqr kind behind the 10 ms lag is the DLQR of the 5-state model (the lag state f_1
    included) built independently from susp.linearize with scipy's expm, run as
    state-feedback: the same metrics to 1e-9 (test_byoc.py's construction for the ideal car)."""
    from test_byoc import close, discrete_lq_gain, gain_toml

    text = TEXT.replace("actuator_force_max = 600.0\n", "")
    w = {"accel": 1.0, "travel": 1e4, "tyre": 1e5, "force": 1e-8}
    lqr = 'kind = "lqr"\nw_accel = 1.0\nw_travel = 1e4\nw_tyre = 1e5\nw_force = 1e-8\nforce_max = 1e6'
    sky = 'kind = "skyhook"\nc_sky = 3000.0'
    want = susp.run(text.replace(sky, lqr)).metrics
    k = discrete_lq_gain(text, w, 1.0 / 500.0)
    assert k.shape == (1, 5) and k[0, 4] != 0.0
    got = susp.run(text.replace(sky, f'kind = "state-feedback"\n{gain_toml(k)}')).metrics
    assert close(want, got, 1e-9) == []


@pytest.mark.skipif(importlib.util.find_spec("gymnasium") is None, reason="gymnasium not installed")
def test_env_acts_through_the_actuator() -> None:
    import susp.gym

    env = susp.gym.SuspensionEnv(TEXT, observation=["f_1", "actuator_force"])
    assert "f_1" in env.measured
    assert env.action_space.shape == (1,) and env.action_space.high[0] == 600.0
    env.reset(seed=0)
    for _ in range(20):
        obs, _, _, _, info = env.step([900.0])  # clipped to the actuator's 600 N
        # The held command through the 10 ms lag from rest: f = 600 (1 − e^(−t/τ)).
        want = 600.0 * (1.0 - np.exp(-info["t"] / 0.01))
        assert obs[0] == obs[1] and abs(obs[0] - want) < 1e-5 * 600.0, (info["t"], obs, want)
