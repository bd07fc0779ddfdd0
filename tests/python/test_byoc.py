"""Bring your own controller: a gain matrix (`kind = "state-feedback"`), a Python callable
(`susp.run(controller=...)`) and a Gymnasium environment (`susp.gym`), each checked against a
law the engine already has (sky-hook, the discrete LQR)."""

from __future__ import annotations

import importlib.util
import traceback
from typing import Any

import numpy as np
import pytest
import scipy.linalg

import susp
from support import SCENARIO_DIR

BUMP = """
name = "byoc"
[sim]
duration = 1.5
dt = 1e-3
[vehicle]
model = "{model}"
[road]
kind = "bump"
height = 0.05
length = 1.0
speed = 10.0
start = 0.2
[controller]
rate = 500.0
"""


def scenario(model: str = "quarter-car", controller: str = 'kind = "passive"') -> str:
    return BUMP.format(model=model) + controller + "\n"


def gain_toml(k: np.ndarray) -> str:
    rows = ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]" for row in k)
    return f"gain = [{rows}]"


def close(a: dict[str, Any], b: dict[str, Any], rtol: float) -> list[str]:
    """The float metrics of both `a` and `b` that differ by more than `rtol` relative."""
    bad = []
    for k, v in a.items():
        if k in b and isinstance(v, float) and abs(v - b[k]) > rtol * max(abs(v), abs(b[k]), 1e-300):
            bad.append(f"{k}: {v} vs {b[k]}")
    return bad


# --- state feedback ----------------------------------------------------------------------


def discrete_lq_gain(text: str, w: dict[str, float], period: float) -> np.ndarray:
    """The lqr law's problem built independently from `susp.linearize`'s open-loop model: exact
    ZOH of the force and the road velocity (scipy's expm), the stage cost on body acceleration
    (C, D rows of `sprung_accel`), travel and tyre deflection, its cross term removed, the DARE
    solved by `susp.dlqr`. The states are x − x_rest(r), the law's coordinates."""
    lin = susp.linearize(text, open_loop=True)
    a, b, c, d = lin.a, lin.b, lin.c, lin.d
    n = a.shape[0]
    f = lin.inputs.index("force")
    h = lin.inputs.index("road_height")
    bu = b[:, [f]]
    # The rest state per metre of road height, M = −A⁻¹ G; the road enters x̃ through its velocity.
    rest = -np.linalg.solve(a, b[:, [h]])
    aug = np.zeros((n + 2, n + 2))
    aug[:n, :n], aug[:n, [n]], aug[:n, [n + 1]] = a, bu, -rest
    e = scipy.linalg.expm(aug * period)
    ad, bd = e[:n, :n], e[:n, [n]]
    acc = lin.outputs.index("sprung_accel")
    ca, da = c[[acc], :], d[[acc]][:, [f]]
    # z_s − z_u and z_u − z_r on the car's first four states (a lag state after them: no term).
    travel, tyre = np.zeros((1, n)), np.zeros((1, n))
    travel[0, [0, 2]] = 1.0, -1.0
    tyre[0, 2] = 1.0
    q = w["accel"] * ca.T @ ca + w["travel"] * travel.T @ travel + w["tyre"] * tyre.T @ tyre
    nn = w["accel"] * ca.T @ da
    r = w["accel"] * da.T @ da + w["force"]
    nr = np.linalg.solve(r, nn.T)
    k, _, _ = susp.dlqr(ad - bd @ nr, bd, q - nn @ nr, r)
    return np.asarray(k + nr)


def test_dlqr_gain_on_the_linearisation_equals_kind_lqr() -> None:
    """The K of susp.dlqr on susp.linearize's model, run unchanged as `state-feedback`, gives
    the metrics of `kind = "lqr"` with the same weights. Not bit for bit: the two gains come
    from different matrix exponentials and Riccati solvers and the lqr law multiplies K by its
    own relative coordinates (ξ = T x̃), so the commands differ in the last bits."""
    w = {"accel": 1.0, "travel": 1e4, "tyre": 1e5, "force": 1e-8}
    lqr = (
        'kind = "lqr"\nw_accel = 1.0\nw_travel = 1e4\nw_tyre = 1e5\nw_force = 1e-8\n'
        "force_max = 1e6"
    )
    want = susp.run(scenario(controller=lqr)).metrics
    k = discrete_lq_gain(scenario(), w, 1.0 / 500.0)
    got = susp.run(scenario(controller=f'kind = "state-feedback"\n{gain_toml(k)}')).metrics
    assert close(want, got, 1e-9) == []


def test_continuous_lqr_gain_runs_unchanged_and_beats_passive() -> None:
    """susp.lqr's K (continuous, 1 × 4 on the four states) is a valid gain as returned."""
    text = scenario()
    lin = susp.linearize(text, open_loop=True)
    f = lin.inputs.index("force")
    k, _, _ = susp.lqr(lin.a, lin.b[:, [f]], np.diag([1e4, 10.0, 1e5, 1.0]), np.eye(1) * 1e-6)
    got = susp.run(scenario(controller=f'kind = "state-feedback"\n{gain_toml(k)}')).metrics
    passive = susp.run(text).metrics
    assert got["susp_travel_peak"] < passive["susp_travel_peak"]


def test_skyhook_as_a_gain_on_the_full_car_equals_kind_skyhook() -> None:
    """f_i = −c z_si' on the full car is a gain on the heave, pitch and roll rates (corner
    velocity = z' − a θ' ± c φ' in the model's sign convention), read off the closed loop of
    `kind = "skyhook"` by susp.linearize; state-feedback with it gives the same metrics to the
    kinematics' nonlinearity (the kind's corner velocity has the sin θ, sin φ terms, the gain
    their linearisation at rest: up to 1.2e-5 relative on a 5 cm bump)."""
    text = scenario("full-car", 'kind = "skyhook"\nc_sky = 2000.0')
    closed = susp.linearize(text)
    opened = susp.linearize(text, open_loop=True)
    forces = [opened.inputs.index(f"force_{i}") for i in range(1, 5)]
    b = opened.b[:, forces]
    # A_closed = A − B K  ⇒  K = −B⁺ (A_closed − A).
    k = -np.linalg.lstsq(b, closed.a - opened.a, rcond=None)[0]
    k[np.abs(k) < 1e-6 * np.abs(k).max()] = 0.0
    got = susp.run(scenario("full-car", f'kind = "state-feedback"\n{gain_toml(k)}')).metrics
    want = susp.run(text).metrics
    assert close(want, got, 1e-4) == []


def test_gain_of_the_wrong_shape_is_a_located_error() -> None:
    text = scenario(controller='kind = "state-feedback"\ngain = [[0.0, 3000.0, 0.0]]')
    with pytest.raises(susp.ScenarioError) as e:
        susp.check(text)
    assert e.value.key == "controller.gain"
    assert "1 × 3" in e.value.message and "1 × 4" in e.value.message
    assert "z_s, z_s_dot, z_u, z_u_dot" in e.value.message
    assert e.value.line == text.splitlines().index("gain = [[0.0, 3000.0, 0.0]]") + 1


def test_feedforward_enters_the_closed_loop_on_the_road_inputs_of_linearize() -> None:
    """On the half car, u = −K x̃ − K_r ρ with ρ in the order of linearize's road inputs: the
    closed loop's A is A − B_u K and the feed-forward adds −B_u K_r to its road columns (both
    computed here from the open loop's B_u), so a K_r designed on linearize's B runs unchanged."""
    opened = susp.linearize(scenario("half-car"), open_loop=True)
    forces = [opened.inputs.index(f"force_{i}") for i in (1, 2)]
    road = [i for i, n in enumerate(opened.inputs) if n.startswith("road_")]
    assert [opened.inputs[i] for i in road] == [
        "road_height_1", "road_velocity_1", "road_height_2", "road_velocity_2"
    ]
    rng = np.random.default_rng(4)
    k = rng.normal(0.0, 500.0, (2, len(opened.states)))
    kr = rng.normal(0.0, 2000.0, (2, 4))
    feedforward = "feedforward" + gain_toml(kr).removeprefix("gain")
    text = scenario("half-car", f'kind = "state-feedback"\n{gain_toml(k)}\n{feedforward}')
    closed = susp.linearize(text)
    bu = opened.b[:, forces]
    assert np.allclose(closed.a, opened.a - bu @ k, rtol=1e-6, atol=1e-6 * np.abs(opened.a).max())
    # The feed-forward adds −B_u K_r to the road columns (x̃'s own road terms are K's).
    ff_free = susp.linearize(scenario("half-car", f'kind = "state-feedback"\n{gain_toml(k)}'))
    cols = [closed.inputs.index(n) for n in (opened.inputs[i] for i in road)]
    assert np.allclose(
        (closed.b - ff_free.b)[:, cols], -bu @ kr, rtol=1e-6, atol=1e-6 * np.abs(bu @ kr).max()
    )
    with pytest.raises(susp.ScenarioError) as e:
        susp.check(text.replace(feedforward, "feedforward" + gain_toml(np.ones((2, 5))).removeprefix("gain")))
    assert e.value.key == "controller.feedforward" and "needs 2 × 4" in e.value.message


def test_ragged_gain_names_the_row() -> None:
    text = scenario("half-car", 'kind = "state-feedback"\ngain = [[1.0, 2.0], [1.0]]')
    with pytest.raises(susp.ScenarioError) as e:
        susp.check(text)
    assert e.value.key == "controller.gain[1]"


def test_models_list_their_state_order() -> None:
    models = {m["name"]: m for m in susp.models()}
    assert [s["name"] for s in models["quarter-car"]["states"]] == ["z_s", "z_s_dot", "z_u", "z_u_dot"]
    assert [s["name"] for s in models["full-car"]["lag_states"]] == ["f_1", "f_2", "f_3", "f_4"]
    for m in models.values():
        lin = susp.linearize(scenario(m["name"]), open_loop=True)
        assert lin.states == [s["name"] for s in m["states"]], m["name"]


def test_cli_lists_a_models_states(cli: Any) -> None:
    out = cli("list", "--model", "quarter-car-hydraulic").stdout
    states = out.split("states (in order):\n")[1].split("\n\n")[0].splitlines()
    assert [s.split()[1] for s in states] == ["z_s", "z_s_dot", "z_u", "z_u_dot", "p_l", "x_v"]
    assert cli("list", "--model", "nope", check=False).returncode == 2


# --- Python controllers ------------------------------------------------------------------


SKY = scenario(controller='kind = "skyhook"\nc_sky = 3000.0')


def test_python_skyhook_equals_kind_skyhook() -> None:
    want = susp.run(SKY).metrics
    got = susp.run(SKY, controller=lambda t, m: -3000.0 * m["z_s_dot"]).metrics
    assert close(want, got, 1e-12) == []


class Counting:
    """The class form: `reset()` before each run, one call per controller sample."""

    def __init__(self) -> None:
        self.calls = 0
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1
        self.calls = 0

    def __call__(self, t: float, m: dict[str, float]) -> float:
        self.calls += 1
        return -3000.0 * m["z_s_dot"]


def test_class_controller_is_reset_and_called_at_the_controller_rate() -> None:
    c = Counting()
    susp.run(SKY, controller=c)
    susp.run(SKY, controller=c)
    assert (c.resets, c.calls) == (2, 751)  # 500 Hz over 1.5 s, both ends


def test_multi_corner_controller_returns_an_array() -> None:
    text = scenario("half-car", 'kind = "skyhook"\nc_sky = 2000.0')
    want = susp.run(text).metrics
    got = susp.run(text, controller=lambda t, m: np.zeros(2)).metrics
    passive = susp.run(scenario("half-car")).metrics
    assert close(passive, got, 0.0) == []
    assert want["sprung_accel_rms"] != got["sprung_accel_rms"]


def test_exception_propagates_with_its_traceback() -> None:
    def law(t: float, m: dict[str, float]) -> float:
        if t > 0.1:
            raise ZeroDivisionError("inside the law")
        return 0.0

    with pytest.raises(ZeroDivisionError, match="inside the law") as e:
        susp.run(SKY, controller=law)
    frames = traceback.extract_tb(e.value.__traceback__)
    assert frames[-1].name == "law"


def test_wrong_return_type_and_shape_are_typed_errors() -> None:
    with pytest.raises(TypeError, match="float"):
        susp.run(SKY, controller=lambda t, m: "3")
    with pytest.raises(ValueError, match="2 inputs"):
        susp.run(scenario("half-car"), controller=lambda t, m: [0.0, 0.0, 0.0])
    with pytest.raises(TypeError, match="callable"):
        susp.run(SKY, controller=3)  # type: ignore[arg-type]


def test_nan_command_is_a_simulation_error_with_its_time() -> None:
    with pytest.raises(susp.SimulationError) as e:
        susp.run(SKY, controller=lambda t, m: float("nan") if t >= 0.5 else 0.0)
    assert e.value.time == pytest.approx(0.5)
    assert e.value.state == "command"


# --- Gymnasium ---------------------------------------------------------------------------

needs_gym = pytest.mark.skipif(
    importlib.util.find_spec("gymnasium") is None, reason="gymnasium not installed ([gym] extra)"
)

ISO = """
name = "gym"
[sim]
duration = 0.4
dt = 1e-3
[vehicle]
model = "quarter-car"
[road]
kind = "iso8608"
class = "C"
speed = 20.0
[controller]
kind = "skyhook"
c_sky = 3000.0
rate = 100.0
"""


@needs_gym
def test_env_passes_the_gymnasium_checker() -> None:
    import warnings

    import susp.gym
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the checker's advice on unbounded boxes
        check_env(susp.gym.SuspensionEnv(ISO, action_limit=3000.0), skip_render_check=True)


def episode(env: Any, seed: int) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    obs, _ = env.reset(seed=seed)
    v = env.observed.index("z_s_dot")
    seen, rewards = [obs], []
    while True:
        obs, r, terminated, truncated, info = env.step([-3000.0 * obs[v]])
        seen.append(obs)
        rewards.append(r)
        if terminated or truncated:
            return np.array(seen), np.array(rewards), info


@needs_gym
def test_same_seed_same_episode_and_skyhook_actions_give_the_kinds_metrics() -> None:
    import susp.gym

    env = susp.gym.SuspensionEnv(ISO, action_limit=1e6)
    a, b, c = episode(env, 7), episode(env, 7), episode(env, 8)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert not np.array_equal(a[0], c[0])
    assert len(a[1]) == 41  # 100 Hz over 0.4 s, both ends
    want = susp.run(ISO.replace('speed = 20.0', 'speed = 20.0\nseed = 7')).metrics
    assert close(want, a[2]["metrics"], 0.0) == []


@needs_gym
def test_env_action_space_is_the_plants_limit() -> None:
    import susp.gym

    text = (
        "name = 'fc'\n[sim]\nduration = 0.2\ndt = 1e-3\n[vehicle]\nmodel = 'full-car'\n"
        "actuator_tau = 0.01\nactuator_force_max = 800.0\n[road]\nkind = 'flat'\n"
    )
    env = susp.gym.SuspensionEnv(text, observation=["heave_accel", "tyre_load_1"])
    assert env.action_space.shape == (4,) and env.action_space.high[0] == 800.0
    assert env.observation_space.shape == (2,)
    with pytest.raises(ValueError, match="action_limit"):
        susp.gym.SuspensionEnv(ISO)


def test_shipped_state_feedback_scenario_is_skyhook_bit_for_bit() -> None:
    from support import ROOT

    examples = ROOT / "scenarios" / "examples"
    got = susp.run(examples / "bump-state-feedback.toml").metrics
    want = susp.run(examples / "bump-skyhook.toml").metrics
    assert got == want


def test_sweep_with_a_python_controller_equals_the_kind() -> None:
    study = SKY + '[perturbation]\nsampling = "grid"\nlevels = 3\nms = { min = 250.0, max = 330.0 }\n'
    want = susp.sweep(study)
    got = susp.sweep(study, controller=lambda t, m: -3000.0 * m["z_s_dot"])
    for name in want.metric_names:
        a, b = want.metrics[name], got.metrics[name]
        assert np.allclose(a, b, rtol=1e-12, atol=0.0), name
    with pytest.raises(ValueError, match="executor"):
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(1) as ex:
            susp.sweep(study, executor=ex, controller=lambda t, m: 0.0)


# --- semi-active dampers -----------------------------------------------------------------
# On a model with semi-active dampers the callable returns each corner's damper command in the
# device's unit (N s/m of the CDC damper here), and the gym's action space is the device's range.

SEMI = SCENARIO_DIR / "semi-active"
C_MIN, C_MAX, C_SKY = 300.0, 3000.0, 3000.0


def skyhook_on_off(t: float, m: dict[str, float]) -> float:
    """Karnopp's two-state sky-hook: c_max when z_s' (z_s' − z_u') > 0, else c_min."""
    v = m["z_s_dot"]
    return C_MAX if C_SKY * v * (v - m["z_u_dot"]) > 0.0 else C_MIN


def skyhook_clipped(t: float, m: dict[str, float]) -> float:
    """The ideal strut force c_sky z_s' through the CDC damper's inverse model: the coefficient
    D*/r' clipped to [c_min, c_max] where D* r' > 0, c_min otherwise."""
    force, r = C_SKY * m["z_s_dot"], m["z_s_dot"] - m["z_u_dot"]
    return min(max(force / r, C_MIN), C_MAX) if force * r > 0.0 else C_MIN


@pytest.mark.parametrize(
    ("file", "law"),
    [
        ("quarter-iso-c-20ms-skyhook-semi.toml", skyhook_on_off),
        ("quarter-iso-c-20ms-skyhook-semi-continuous.toml", skyhook_clipped),
    ],
)
def test_a_python_semi_active_law_equals_the_kind(file: str, law: Any) -> None:
    want = susp.run(SEMI / file)
    got = susp.run(SEMI / file, controller=law)
    assert close(want.metrics, got.metrics, 1e-12) == []
    assert want.metrics["damper_coefficient_mean"] > C_MIN  # the law switched the damper
    assert np.allclose(want.signals["c_1"], got.signals["c_1"], rtol=1e-12, atol=0.0)


def test_a_constant_command_moves_every_corner_damper_as_its_first_order_lag() -> None:
    """The full car, four CDC commands: each coefficient follows c' = 2π f_b (u − c) from c_min,
    c(t) = c_max − (c_max − c_min) e^(−2π f_b t) for a held u = c_max."""
    text = (SEMI / "full-car-iso-c-20ms-sh-add.toml").read_text()
    text = text.replace("duration = 10.0", "duration = 0.5").replace("window = [1.0, 10.0]", "")
    r = susp.run(text, controller=lambda t, m: [C_MAX] * 4)
    t = r.signals["t"]
    f_b = susp.check(text)["vehicle"]["damper_bandwidth"]
    exact = C_MAX - (C_MAX - C_MIN) * np.exp(-2 * np.pi * f_b * t)
    for i in range(1, 5):
        # RK4 at ω dt = 0.063: a relative error below 1e-7 of c.
        assert np.allclose(r.signals[f"c_{i}"], exact, rtol=1e-6, atol=0.0), i
    with pytest.raises(ValueError, match="4 inputs"):
        susp.run(text, controller=lambda t, m: [C_MAX] * 2)


@needs_gym
def test_env_on_a_semi_active_model_acts_in_the_damper_range() -> None:
    import warnings

    import susp.gym
    from gymnasium.utils.env_checker import check_env

    file = SEMI / "quarter-iso-c-20ms-skyhook-semi.toml"
    env = susp.gym.SuspensionEnv(file)
    assert env.action_space.low.tolist() == [C_MIN] and env.action_space.high.tolist() == [C_MAX]
    assert env.inputs == ["c_cmd_1"] and env.input_units == ["N s/m"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the checker's advice on unbounded boxes
        check_env(env, skip_render_check=True)
    with pytest.raises(ValueError, match="action_limit does not apply"):
        susp.gym.SuspensionEnv(file, action_limit=1000.0)
    # Sky-hook actions over an episode give the kind's metrics (a shorter run of the file).
    short = file.read_text().replace("duration = 30.0", "duration = 2.0")
    short = short.replace("window = [2.0, 30.0]", "window = [0.5, 2.0]")
    env = susp.gym.SuspensionEnv(short)
    obs, _ = env.reset(seed=8608)
    while True:
        m = dict(zip(env.observed, obs.tolist()))
        obs, _, terminated, truncated, info = env.step([skyhook_on_off(0.0, m)])
        if terminated or truncated:
            break
    assert close(susp.run(short).metrics, info["metrics"], 1e-12) == []
