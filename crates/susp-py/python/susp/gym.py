"""A Gymnasium environment over a susp scenario (needs the ``gym`` extra: ``pip install susp[gym]``).

    import susp.gym
    env = susp.gym.SuspensionEnv("scenarios/examples/bump-skyhook.toml", action_limit=3000.0)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

One episode is one run of the scenario (its ``[sim] duration``), one step one controller sample
(``[controller] rate``, default every ``dt``): the observation is the measured signals at the
sample, the action the command held until the next one. The engine is the batch engine of
``susp.run``, stepped (``susp._susp.Stepper``): actions that reproduce a controller kind give that
kind's metrics. ``reset(seed=...)`` reseeds the random road (``[road] seed`` of an ISO 8608 road;
other roads draw nothing); the same seed gives the same episode bit for bit.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium
import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from . import _susp

__all__ = ["Reward", "SuspensionEnv"]

_FloatArray = npt.NDArray[np.float64]
_Scenario = str | os.PathLike[str] | dict[str, Any]
RewardFn = Callable[[Mapping[str, float], _FloatArray], float]


@dataclass(frozen=True)
class Reward:
    """The default reward: minus a weighted sum of squared, normalised penalties per step,

    r = −[ comfort (a / accel_scale)² + travel · mean_i (s_i / travel_scale)²
           + tyre · mean_i ((N_i − N_i,0) / N_i,0)² ],

    a the body acceleration (``sprung_accel``, or ``heave_accel`` on the multi-corner models,
    m/s²), s_i each corner's suspension travel (m), N_i each tyre's load (N) and N_i,0 its static
    load (at t = 0). Defaults: comfort 1, travel 1, tyre 1, accel_scale 1 m/s², travel_scale
    0.05 m.
    """

    comfort: float = 1.0
    travel: float = 1.0
    tyre: float = 1.0
    accel_scale: float = 1.0
    travel_scale: float = 0.05


def _limit(vehicle: Mapping[str, Any]) -> float | None:
    """The plant's command limit: the valve's ``command_max`` (m) or the corner actuators'
    ``actuator_force_max`` (N); None for an ideal force actuator."""
    for key in ("command_max", "actuator_force_max"):
        v = vehicle.get(key)
        if v is not None:
            return float(v)
    return None


class SuspensionEnv(gymnasium.Env[_FloatArray, _FloatArray]):
    """One scenario as a Gymnasium environment.

    ``observation``: the names of the measured signals to observe (default: all of them, the
    ``/plant`` fields of the log — states, derived outputs, tyre loads; see ``measured``).
    ``reward``: a :class:`Reward` (default ``Reward()``) or a callable ``f(measured, action)`` of
    the dict of every measured signal after the step and the action taken. ``action_limit``:
    the bound of the action space ±limit in the command's unit; default the plant's own
    limit (``[vehicle] command_max`` of the valve models, ``actuator_force_max`` of the corner
    actuators), and required for a model with an ideal force actuator. On a model with
    semi-active dampers (``[vehicle] damper``) the action is each corner's damper command and
    the action space its range (the coefficient in [c_min, c_max] N s/m of a CDC damper, the
    coil current in [0, current_max] A of an MR damper; ``action_limit`` does not apply). An
    action outside is clipped to the bounds (``action_low``, ``action_high``).

    One step per controller sample, both ends included: the action taken at the last sample
    (t = duration) ends the episode (``truncated``, the last observation repeated, reward 0,
    the run's metrics in ``info["metrics"]`` — those of ``susp.run`` for the same commands).
    A run that stops early (a diverging state) ends it with ``terminated`` and the error in
    ``info["error"]``.
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
        scenario: _Scenario,
        *,
        observation: Sequence[str] | None = None,
        reward: Reward | RewardFn | None = None,
        action_limit: float | None = None,
    ) -> None:
        self._scenario = scenario
        resolved = _susp.check(scenario)
        probe = _susp.Stepper(scenario)
        self.measured: list[str] = probe.measured
        """Every measured signal's name, in order."""
        self.inputs: list[str] = probe.inputs
        """The commands, in the action's order."""
        self.input_units: list[str] = probe.input_units
        """Their units."""
        device_range = probe.command_range
        del probe
        names = list(self.measured) if observation is None else list(observation)
        unknown = [n for n in names if n not in self.measured]
        if unknown or not names:
            raise ValueError(
                f"unknown observation {unknown}; the measured signals are {self.measured}"
            )
        self.observed = names
        """The observed signals, in the observation's order."""
        self._index = np.array([self.measured.index(n) for n in names])
        self.action_limit: float | None
        """The bound ±limit of a force or valve command (None on semi-active dampers)."""
        if device_range is not None:
            if action_limit is not None:
                raise ValueError(
                    f"action_limit does not apply to a model with semi-active dampers: the "
                    f"action is the damper command in [{device_range[0]}, {device_range[1]}] "
                    f"{self.input_units[0]}, its range"
                )
            self.action_limit = None
            self.action_low, self.action_high = (float(device_range[0]), float(device_range[1]))
        else:
            limit = action_limit if action_limit is not None else _limit(resolved["vehicle"])
            if limit is None or not (math.isfinite(limit) and limit > 0):
                raise ValueError(
                    f"model {resolved['vehicle']['model']!r} has no command limit: "
                    "give action_limit > 0 (in the command's unit)"
                )
            self.action_limit = float(limit)
            self.action_low, self.action_high = (-self.action_limit, self.action_limit)
        n = len(self.inputs)
        self.action_space = spaces.Box(self.action_low, self.action_high, (n,), np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, (len(names),), np.float64)
        self._reward = reward if reward is not None else Reward()
        self._stepper: _susp.Stepper | None = None
        self._static: _FloatArray = np.zeros(0)
        self._last: _FloatArray = np.zeros(len(names))

    def _observe(self, values: _FloatArray) -> _FloatArray:
        return np.asarray(values[self._index], dtype=np.float64)

    def _measured(self, values: _FloatArray) -> dict[str, float]:
        return dict(zip(self.measured, values.tolist()))

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[_FloatArray, dict[str, Any]]:
        """Starts an episode: the scenario from t = 0, its random road seeded by ``seed`` when
        given (else the scenario's own ``[road] seed``). Returns the first observation and
        ``{"t": 0.0}``."""
        super().reset(seed=seed)
        self.close()
        self._stepper = _susp.Stepper(self._scenario, seed=seed)
        values = self._stepper.values
        assert values is not None
        loads = [i for i, n in enumerate(self.measured) if n.startswith("tyre_load")]
        self._static = values[loads]
        self._last = self._observe(values)
        return self._last, {"t": self._stepper.time}

    def _default_reward(self, r: Reward, m: dict[str, float]) -> float:
        accel = m.get("sprung_accel", m.get("heave_accel", 0.0))
        travel = [v for k, v in m.items() if k.startswith("susp_travel")]
        loads = np.array([v for k, v in m.items() if k.startswith("tyre_load")])
        static = np.where(self._static > 0, self._static, 1.0)
        return -(
            r.comfort * (accel / r.accel_scale) ** 2
            + r.travel * float(np.mean(np.square(np.array(travel) / r.travel_scale)))
            + r.tyre * float(np.mean(np.square((loads - static) / static)))
        )

    def step(
        self, action: npt.ArrayLike
    ) -> tuple[_FloatArray, float, bool, bool, dict[str, Any]]:
        """Holds ``action`` (clipped to the action space) until the next controller sample."""
        if self._stepper is None:
            raise RuntimeError("call reset() before step()")
        u = np.clip(
            np.asarray(action, dtype=np.float64).reshape(-1), self.action_low, self.action_high
        )
        if u.shape != self.action_space.shape:
            raise ValueError(f"action of shape {u.shape}; expected {self.action_space.shape}")
        at_sample = self._stepper.step(u.tolist())
        info: dict[str, Any] = {}
        if not at_sample:
            try:
                info["metrics"] = self._stepper.metrics
            except _susp.SimulationError as e:
                info["error"] = str(e)
                return np.zeros(len(self.observed)), 0.0, True, False, info
            # The action at the run's last sample (t = duration) ends it: no time passes, no
            # new observation (the last is repeated), reward 0.
            return self._last, 0.0, False, True, info
        values = self._stepper.values
        t = self._stepper.time
        assert values is not None and t is not None
        m = self._measured(values)
        r = self._reward
        reward = self._default_reward(r, m) if isinstance(r, Reward) else float(r(m, u))
        info["t"] = t
        self._last = self._observe(values)
        return self._last, reward, False, False, info

    def close(self) -> None:
        """Stops a running episode."""
        self._stepper = None
