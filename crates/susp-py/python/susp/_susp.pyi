"""Type stubs and documentation of ``susp._susp``, the extension module behind ``susp``.

Units are SI everywhere: m, s, kg, N, Pa, Hz. Heights are measured up from static equilibrium.
"""

import builtins
import os
from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "Result",
    "ScenarioError",
    "SimulationError",
    "SuspError",
    "__version__",
    "check",
    "controllers",
    "list",
    "metrics",
    "models",
    "presets",
    "road",
    "roads",
    "run",
]

__version__: str
"""The susp version (the same as ``susp --version`` and the ``susp_version`` log metadata)."""

_Scenario = str | os.PathLike[str] | dict[str, Any]
"""What ``run`` and ``check`` accept.

* a path: an ``os.PathLike``, or a ``str`` without a newline that names an existing file or ends
  in ``.toml``;
* any other ``str``: TOML text of a scenario;
* a ``dict``: the scenario's tables as nested dicts, with the same keys and values as the TOML
  files (numbers, strings, bools, lists, dicts; numpy scalars are accepted).
"""

_FloatArray = npt.NDArray[np.float64]

class SuspError(Exception):
    """Base class of the errors susp raises itself.

    I/O problems are not SuspErrors: a scenario file that cannot be read, or a log that cannot be
    created or written, raises ``OSError`` (its errno subclass where the OS says which, e.g.
    ``FileNotFoundError``, ``PermissionError``, ``IsADirectoryError``; ``.filename`` is the path).
    A scenario argument of an unsupported type raises ``TypeError``. An internal error (a Rust
    panic, a bug) raises ``SuspError`` itself.
    """

class ScenarioError(SuspError):
    """An invalid scenario (or road spec): unknown or missing key, wrong type, value out of range.

    ``str(e)`` is the message the CLI prints: ``file:line:column: `key`: message`` and a help line.
    For TOML text, ``line``/``column`` locate the offending key or value in the text; for a dict
    they locate it in the dict's TOML rendering (``key`` is the reliable locator there; values the
    bindings cannot convert, e.g. ``None``, give line 0 and column 0).
    """

    file: str | None
    """The scenario file, or None for TOML text and dicts."""
    line: int
    """1-based line of the offending key or value (0 when there is no text)."""
    column: int
    """1-based column (0 when there is no text)."""
    key: str
    """Dotted key path, e.g. ``"sim.dt"`` (``""`` for a syntax error outside any key)."""
    message: str
    """What is wrong, including the allowed range or values."""
    help: str | None
    """A suggestion (nearest valid key, a valid value), or None."""

class SimulationError(SuspError):
    """The simulation stopped before its end: divergence, violated invariant, integrator failure.

    A run that was given ``log=`` leaves a partial log that ends with the error (``foxglove.Log``
    level ERROR on ``/log``).
    """

    time: float
    """Simulation time at which the run stopped, s."""
    state: str | None
    """Name of the offending state (e.g. ``"p_l"``), when the error concerns one."""
    kind: str
    """One of ``"non-finite"``, ``"invariant"``, ``"step-underflow"``, ``"too-many-steps"``,
    ``"controller"``, ``"interrupted"``."""

@final
class Result:
    """The outcome of :func:`run`."""

    @property
    def name(self) -> str:
        """The scenario's ``name``."""
    @property
    def metrics(self) -> dict[str, float | bool]:
        """Metric name -> value, the names and values ``susp run --json`` prints.

        Reals are floats in the metric's unit (see ``metric_units`` or :func:`metrics`), yes/no
        metrics (``travel_limit_exceeded``) are bools, counts (if any) ints. Which metrics appear
        depends on the run (e.g. tracking metrics only for controllers that have a reference).
        """
    @property
    def metric_units(self) -> dict[str, str]:
        """Metric name -> unit (``"m/s^2"``, ``"m"``, ``"N"``, ...; ``""`` if dimensionless)."""
    @property
    def signals(self) -> dict[str, _FloatArray]:
        """Signal name -> 1-D float64 array, one value per log sample.

        Samples are at the log rate: ``t = 0, 1/log_rate, ..., duration``, so every array has
        ``round(duration * log_rate) + 1`` values. Keys, in order (units in ``units``):

        * ``t`` (s): simulation time;
        * the plant states: ``z_s`` (m) sprung-mass height, ``z_s_dot`` (m/s), ``z_u`` (m)
          unsprung-mass height, ``z_u_dot`` (m/s); the hydraulic model adds ``p_l`` (Pa) load
          pressure and ``x_v`` (m) spool displacement;
        * derived outputs: ``sprung_accel`` (m/s^2) body acceleration, ``susp_travel`` (m)
          z_s - z_u, ``tyre_deflection`` (m) z_u - z_r, ``actuator_force`` (N) on the body;
        * the road: ``road_height`` (m), ``road_velocity`` (m/s);
        * the command: ``force`` (N) on the quarter car, ``valve_command`` (m) on the hydraulic
          model; then the controller's internals, e.g. ``f_des`` (N) for sky-hook.

        These are the fields of the MCAP channels ``/plant``, ``/road`` (without the ``road_``
        prefix) and ``/control``.
        """
    @property
    def units(self) -> dict[str, str]:
        """Signal name -> SI unit, same keys as ``signals``."""
    @property
    def scenario(self) -> dict[str, Any]:
        """The resolved scenario: every default and preset value filled in (as in the log's
        ``scenario_resolved`` metadata)."""

def run(scenario: _Scenario, *, log: str | os.PathLike[str] | None = None) -> Result:
    """Runs a scenario with the engine of ``susp run`` and returns its metrics and signals.

    ``scenario``: a path, TOML text or a dict (see ``_Scenario``). ``log``: an MCAP file to write,
    the same log ``susp run -o LOG`` writes (channels ``/plant``, ``/road``, ``/control``,
    ``/metrics``, ``/log``).

    The interpreter lock is released while the engine runs, so other Python threads go on; Ctrl-C
    (SIGINT) stops the run within about 50 ms (wall clock) and raises ``KeyboardInterrupt``.

    Raises ``ScenarioError`` (invalid scenario), ``SimulationError`` (the run stopped early),
    ``OSError`` (unreadable scenario file, log not writable), ``TypeError`` (bad argument type).
    """

def check(scenario: _Scenario) -> dict[str, Any]:
    """Validates a scenario without running it, like ``susp check``.

    Returns the resolved scenario (as ``Result.scenario``). Raises ``ScenarioError``, ``OSError``
    or ``TypeError`` as :func:`run` does.
    """

def list() -> dict[str, Any]:
    """What ``susp list --json`` prints, as data.

    Keys ``models``, ``presets``, ``controllers``, ``roads``, ``metrics`` (see the functions of
    those names) and the keys of each table: ``sim``, ``vehicle``, ``controller``, ``limits``,
    ``metrics_table``. A key is described as ``{"name", "unit", "type", "allowed", "default",
    "doc"}``.
    """

def models() -> builtins.list[dict[str, Any]]:
    """Plant models: ``{"name", "doc", "keys"}`` each; ``keys`` are its parameters with units."""

def presets() -> builtins.list[dict[str, Any]]:
    """Parameter presets: ``{"name", "source", "parameters": [{"name", "value", "unit", "doc"}]}``."""

def controllers() -> builtins.list[dict[str, Any]]:
    """Controllers: ``{"name", "doc", "models", "keys"}`` each."""

def roads() -> builtins.list[dict[str, Any]]:
    """Road kinds: ``{"name", "doc", "keys"}`` each (the keys of a ``[road]`` table)."""

def metrics() -> builtins.list[dict[str, Any]]:
    """Every metric a run can report: ``{"name", "unit", "doc"}`` each."""

def road(spec: dict[str, Any], t: npt.ArrayLike) -> tuple[_FloatArray, _FloatArray]:
    """Samples a road outside a simulation.

    ``spec``: a dict with the keys of a scenario's ``[road]`` table, e.g.
    ``{"kind": "sine", "amplitude": 0.01, "frequency": 1.0}`` (amplitude m, frequency Hz).
    ``t``: 1-D array-like of times, s (any order). Returns ``(height, velocity)``: the road height
    z_r (m) and vertical velocity z_r' (m/s) under the wheel at each time, as float64 arrays.
    Raises ``ScenarioError`` for an invalid spec (keys read ``road.<key>``).
    """
