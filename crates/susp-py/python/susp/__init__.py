"""susp: the vehicle active-suspension simulator, from Python.

The same engine as the ``susp`` command line, with signals as numpy arrays::

    import susp
    r = susp.run("scenarios/alleyne-hedrick/skyhook-sine-1hz.toml")
    r.metrics["sprung_accel_rms"]          # m/s^2
    r.signals["t"], r.signals["sprung_accel"]  # s, m/s^2

Units are SI everywhere (m, s, kg, N, Pa); ``Result.units`` gives the unit of every signal and
``Result.metric_units`` that of every metric. See ``_susp.pyi`` (or ``help(susp.run)``) for the
full API.
"""

from ._susp import (
    Result,
    ScenarioError,
    SimulationError,
    SuspError,
    __version__,
    check,
    controllers,
    list,
    metrics,
    models,
    presets,
    road,
    roads,
    run,
)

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
