"""Type stubs and documentation of ``susp._susp``, the extension module behind ``susp``.

Units are SI everywhere: m, s, kg, N, Pa, Hz. Heights are measured up from static equilibrium.
"""

import builtins
import os
from collections.abc import Callable, Sequence
from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "FrequencyResponse",
    "HinfError",
    "LinearError",
    "LinearModel",
    "LogError",
    "Result",
    "RiccatiError",
    "RiccatiSolution",
    "ScenarioError",
    "SimulationError",
    "Stepper",
    "SuspError",
    "__version__",
    "_sweep_chunk",
    "_sweep_collect",
    "_sweep_plan",
    "_sweep_run",
    "care",
    "check",
    "controllers",
    "dare",
    "dlqr",
    "frequency_response",
    "hinfsyn",
    "linearize",
    "list",
    "load_log",
    "lqe",
    "lqr",
    "metrics",
    "models",
    "presets",
    "road",
    "roads",
    "run",
    "variants",
]

__version__: str
"""The susp version (the same as ``susp --version`` and the ``susp_version`` log metadata)."""

_Scenario = str | os.PathLike[str] | dict[str, Any]
"""What ``run`` and ``check`` accept.

* a path: an ``os.PathLike``, or a ``str`` without a line break that names an existing file or
  ends in ``.toml``;
* a ``str`` with a line break: TOML text of a scenario;
* any other one-line ``str`` without ``=``, or one that holds nothing as TOML (empty, a
  comment), is taken for a mistyped path (one line of TOML cannot hold a scenario) and raises
  ``FileNotFoundError`` ("no such file", ``.errno`` ENOENT, ``.filename`` the str); a one-line
  ``str`` with ``=`` is parsed as TOML and gets its located ``ScenarioError``;
* a ``dict``: the scenario's tables as nested dicts, with the same keys and values as the TOML
  files (numbers, strings, bools, lists, dicts; numpy scalars are accepted). A dict or list that
  contains itself, dicts and lists nested more than 64 levels deep, or more than 1 000 000
  values in all (counting every use of a shared list) raise ``ScenarioError`` naming the key
  path (e.g. ``description.x``).
"""

_FloatArray = npt.NDArray[np.float64]

class SuspError(Exception):
    """Base class of the errors susp raises itself.

    I/O problems are not SuspErrors: a scenario file that cannot be read, or a log that cannot be
    created or written, raises ``OSError`` (its errno subclass where the OS says which, e.g.
    ``FileNotFoundError``, ``PermissionError``, ``IsADirectoryError``; ``.errno`` is the OS error
    code, e.g. ``errno.ENOSPC`` on a full disk, and ``.filename`` the path).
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

class LogError(SuspError):
    """A file :func:`load_log` cannot read back: not an MCAP file, truncated or damaged (a
    missing end, a chunk whose CRC does not match), not written by susp, or the log of a run that
    did not finish (it has no ``/metrics``; the message quotes the error the run stopped with).

    ``str(e)`` starts with the path: ``logs/a.mcap: truncated or damaged MCAP: ...``.
    """

@final
class Result:
    """The outcome of :func:`run` (or a log read back by :func:`load_log`)."""

    def to_pandas(self) -> Any:
        """The signals as a ``pandas.DataFrame`` indexed by time ``t`` (s), one column a signal
        (typed ``Any``: pandas is optional and ships no type information of its own).

        ``DataFrame.attrs`` holds ``"units"`` (column -> SI unit, ``"t"`` included),
        ``"metrics"`` and ``"metric_units"`` (as on this Result) and ``"name"``. pandas is
        optional: raises ``ImportError`` saying so when it is not installed.
        """
    def _repr_html_(self) -> str:
        """The Jupyter view: name, model, law and road, samples, duration, the metrics table
        (values as ``susp run`` prints them, with units); all text is HTML-escaped."""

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
          multi-corner models log them per corner (``susp_travel_1``, ...);
        * the total tyre load on the road (N, static + dynamic: what ``tyre_load_min`` takes the
          minimum of; 0 while a unilateral tyre is in flight): ``tyre_load``, or ``tyre_load_1``
          ... ``tyre_load_4`` per corner of a multi-corner model;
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

def run(
    scenario: _Scenario,
    *,
    log: str | os.PathLike[str] | None = None,
    variant: str | None = None,
    progress: bool | Callable[[float], object] | None = None,
    controller: Callable[[float, dict[str, float]], float | npt.ArrayLike] | None = None,
) -> Result:
    """Runs a scenario with the engine of ``susp run`` and returns its metrics and signals.

    ``scenario``: a path, TOML text or a dict (see ``_Scenario``); a file may ``extends`` another.
    ``variant``: the ``[[variant]]`` to run, required for a file with variants (one run, one
    ``Result``, named ``<name>-<variant>``; :func:`variants` lists them, so every run of a file is
    ``{v: susp.run(f, variant=v) for v in susp.variants(f)}``). ``log``: an MCAP file to write,
    the same log ``susp run -o LOG`` writes (channels ``/plant``, ``/road``, ``/control``,
    ``/metrics``, ``/log``). It is written atomically: a temporary file beside it is renamed into
    place when complete, so threads sharing one path leave one whole log, a symlink at the path is
    replaced (its target is never written), and a log that fails leaves the previous file as it
    was and no partial file.

    The interpreter lock is released while the engine runs, so other Python threads go on; Ctrl-C
    (SIGINT) stops the run within about 50 ms (wall clock) and raises ``KeyboardInterrupt``.

    ``progress=True`` draws a tqdm bar (in percent; ``ImportError`` when tqdm is not installed);
    a callable is called with the fraction of the run done (0 to 1) at most every 50 ms (wall
    clock), when the engine polls for Ctrl-C between thousands of steps (so it costs the run
    nothing measurable), and with 1.0 when the run finished; an exception it raises stops the
    run and propagates.

    Raises ``ScenarioError`` (invalid scenario), ``SimulationError`` (the run stopped early),
    ``OSError`` (unreadable scenario file, log not writable, with ``.errno`` and ``.filename``,
    e.g. ``errno.ENOSPC`` for a full disk; ``FileNotFoundError`` for a one-line str that names no
    file), ``TypeError`` (bad argument type).
    Warns with ``UserWarning`` (``warnings``) when the RK4 step is too coarse for accuracy: fewer
    than 10 steps per period of the plant's fastest mode or the road's highest frequency (an
    error with ``[sim] accuracy = "strict"``).

    ``controller``: a Python law in place of the scenario's ``[controller]`` kind (same plant,
    road, grid and ``[controller] rate``): ``f(t, measured)`` is called at each controller sample
    with the time (s) and a dict of floats, the measured signals by name — the ``/plant`` fields
    of the log (the states, the derived outputs, the tyre loads; the names of ``signals``) — and
    returns the command: a float (N of force, m of valve command) on the quarter cars, a
    sequence of one float per corner on the multi-corner models; on a model with semi-active
    dampers (``[vehicle] damper``) each corner's damper command, the coefficient in N s/m of a
    CDC damper or the coil current in A of an MR damper (the device clamps it to its range,
    ``Stepper.command_range``; the semi-active laws' inverse models are then the callable's
    to write). An object with ``__call__``
    and ``reset()`` has ``reset()`` called before the run. The interpreter lock is taken back
    for each call (about 1–2 µs of overhead on top of the function, bench/python_controller.py).
    An exception inside ``f`` propagates from ``run`` unchanged (its traceback included); a
    return of the wrong type raises ``TypeError``, of the wrong length ``ValueError``; a NaN or
    infinite command raises ``SimulationError`` (``.time``, ``.state == "command"``).
    """

@final
class Stepper:
    """A run stepped from Python, one controller sample at a time (the engine of
    ``susp.gym.SuspensionEnv``): the batch run of :func:`run` with its law at the caller."""

    def __new__(cls, scenario: _Scenario, *, seed: int | None = None) -> Stepper:
        """Starts ``scenario`` (its random road reseeded by ``seed`` when given) and runs to
        its first controller sample (t = 0)."""
    @property
    def measured(self) -> builtins.list[str]:
        """Names of the measured signals (the ``/plant`` fields), the order of ``values``."""
    @property
    def measured_units(self) -> builtins.list[str]:
        """Their SI units."""
    @property
    def inputs(self) -> builtins.list[str]:
        """Names of the commands ``step`` takes, in order."""
    @property
    def input_units(self) -> builtins.list[str]:
        """Their SI units."""
    @property
    def command_range(self) -> tuple[float, float] | None:
        """``(u_min, u_max)`` of every command on a model with semi-active dampers (the
        device's range in the commands' unit: [c_min, c_max] N s/m, [0, current_max] A); None
        for a force or valve command."""
    @property
    def time(self) -> float | None:
        """Time of the current sample, s (None once the run has ended)."""
    @property
    def values(self) -> _FloatArray | None:
        """The measured values at the current sample (None once the run has ended)."""
    def step(self, command: Sequence[float]) -> bool:
        """Holds ``command`` until the next sample and runs to it: True at a sample, False
        when the run has ended. Raises ``ValueError`` for a command of the wrong length or not
        finite."""
    @property
    def metrics(self) -> dict[str, float] | None:
        """The run's metrics once it has ended (None before); raises the ``SimulationError``
        that stopped it."""

def load_log(path: str | os.PathLike[str]) -> Result:
    """Reads an MCAP log written by susp (``susp run``, ``run(log=...)``) back into a Result.

    The name, the resolved scenario (from the log's ``susp`` metadata), the metrics (``/metrics``)
    and the signals (``/plant``, ``/road`` as ``road_*``, ``/control``, with their units from the
    schemas) equal those of the in-memory Result of the run that wrote it, bit for bit.

    Raises ``LogError`` (not an MCAP file, truncated or damaged, not written by susp, or of a
    run that did not finish), ``OSError`` (the file cannot be read, with ``.errno`` and
    ``.filename``).
    """

def check(scenario: _Scenario, *, variant: str | None = None) -> dict[str, Any]:
    """Validates a scenario (or its ``[[variant]]`` ``variant``) without running it, like
    ``susp check``.

    Returns the resolved scenario (as ``Result.scenario``). Raises ``ScenarioError``, ``OSError``
    or ``TypeError``, and warns with ``UserWarning``, as :func:`run` does.
    """

def variants(scenario: _Scenario) -> builtins.list[str]:
    """The names of a scenario's ``[[variant]]`` tables in file order (``[]`` for a file without
    variants), after validating every variant. Raises as :func:`check` does."""

def list() -> dict[str, Any]:
    """What ``susp list --json`` prints, as data.

    Keys ``models``, ``presets``, ``controllers``, ``roads``, ``metrics`` (see the functions of
    those names) and the keys of each table: ``sim``, ``vehicle``, ``controller``, ``limits``,
    ``metrics_table``, ``perturbation``, ``perturbation_range``, and of composition:
    ``composition`` (``extends``, ``variant``) and ``variant`` (a ``[[variant]]``'s own keys). A key
    is described as ``{"name", "unit", "type", "allowed", "default",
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
    Raises ``ScenarioError`` for an invalid spec (keys read ``road.<key>``); ``ValueError`` for a
    time that is not finite or outside [0, 1e6] s (0 to the longest ``sim.duration``: far beyond,
    float time cannot resolve the road's phase), and for a filtered-noise road that would need
    more than 1e10 grid values (t · speed / dx) for the latest time; ``SimulationError``
    (``.kind`` ``"non-finite"``, ``.state`` ``"road_height"`` or ``"road_velocity"``) if a sample
    is not finite, so every returned value is finite.

    The interpreter lock is released while sampling; Ctrl-C (SIGINT) stops it within about 50 ms
    and raises ``KeyboardInterrupt``, also while a filtered-noise road is generated up to a late
    time.
    """

# ---------------------------------------------------------------------------------------------
# Riccati equations, LQR and LQE (susp_core::linalg)

_ComplexArray = npt.NDArray[np.complex128]

class RiccatiError(SuspError):
    """No stabilising Riccati solution was computed (``str(e)`` says why, with the numbers).

    Raised by :func:`lqr`, :func:`dlqr`, :func:`lqe`, :func:`care` and :func:`dare` when a
    precondition fails or the solver cannot deliver a stabilising solution; a non-stabilising
    matrix is never returned. Wrong shapes raise ``ValueError``, non-numeric input ``TypeError``.
    """

    reason: str
    """Why, one of:

    * ``"non_finite"``: an argument has a NaN or infinite entry;
    * ``"not_symmetric"``: a weight matrix is not symmetric (to 100 machine epsilons, relative);
    * ``"r_not_positive_definite"``: R (RN for ``lqe``) is not positive definite;
    * ``"q_not_positive_semidefinite"``: Q (QN for ``lqe``) has a negative eigenvalue beyond
      1e-10 times its largest magnitude eigenvalue;
    * ``"not_stabilisable"``: (A, B) is not stabilisable (for ``lqe``: (C, A) not detectable);
    * ``"imaginary_axis"``: the Hamiltonian has eigenvalues on the imaginary axis (a mode of A
      on the axis unobservable from Q; continuous time);
    * ``"unit_circle"``: the symplectic pencil has eigenvalues on the unit circle (discrete
      time);
    * ``"no_convergence"``: an iteration reached its cap;
    * ``"not_stabilising"``: the computed matrix does not stabilise the closed loop (a problem
      too ill-conditioned for double precision).
    """
    matrix: str | None
    """The argument at fault (``"a"``, ``"b"``, ``"q"``, ``"r"``; ``"g"``, ``"c"``, ``"qn"``,
    ``"rn"`` for ``lqe``), or None when the error is not about one argument."""

@final
class RiccatiSolution:
    """The stabilising solution of a CARE or DARE, returned by :func:`care` and :func:`dare`."""

    @property
    def s(self) -> _FloatArray:
        """The symmetric stabilising solution S, n×n (exactly symmetric)."""
    @property
    def e(self) -> _ComplexArray:
        """Eigenvalues of the closed loop A − BK (K the optimal gain), sorted by real part then
        imaginary part; Re < 0 (CARE) or |e| < 1 (DARE)."""
    @property
    def residual(self) -> float:
        """Relative residual ‖Res(S)‖_F / (sum of the norms of the equation's terms): about
        1e-16 means S solves the equation to the rounding of its data."""
    @property
    def symmetry_error(self) -> float:
        """‖Ŝ − Ŝᵀ‖_F / ‖Ŝ‖_F of the raw solution before symmetrisation (a measure of the
        method's numerical error)."""
    @property
    def spectral_abscissa(self) -> float:
        """max Re e, 1/s for the CARE (negative)."""
    @property
    def spectral_radius(self) -> float:
        """max |e| (below 1 for the DARE)."""
    @property
    def iterations(self) -> int:
        """Sign-function (CARE) or doubling (DARE) iterations."""
    @property
    def newton_steps(self) -> int:
        """Newton polishing steps kept (0 to 3)."""

def lqr(
    a: npt.ArrayLike, b: npt.ArrayLike, q: npt.ArrayLike, r: npt.ArrayLike, /
) -> tuple[_FloatArray, _FloatArray, _ComplexArray]:
    """Continuous-time linear-quadratic regulator, as python-control's ``lqr(A, B, Q, R)``.

    For x' = A x + B u, the u = −K x minimising ∫ (xᵀQx + uᵀRu) dt. Returns ``(K, S, E)``:
    K = R⁻¹BᵀS (m×n), S the stabilising solution of AᵀS + SA − SBR⁻¹BᵀS + Q = 0 (n×n),
    E = eig(A − BK) (complex, sorted by real then imaginary part, Re E < 0).

    ``a`` n×n, ``b`` n×m, ``q`` n×n symmetric ⪰ 0, ``r`` m×m symmetric ≻ 0, real array-likes
    (a scalar is a 1×1 matrix), with n = 1..=14 states and m = 1..=4 inputs. Needs (A, B)
    stabilisable and no mode of A on the imaginary axis unobservable from Q.

    Raises ``RiccatiError`` (see ``.reason``), ``ValueError`` (shapes or unsupported sizes),
    ``TypeError`` (non-real dtype).
    """

def dlqr(
    a: npt.ArrayLike, b: npt.ArrayLike, q: npt.ArrayLike, r: npt.ArrayLike, /
) -> tuple[_FloatArray, _FloatArray, _ComplexArray]:
    """Discrete-time linear-quadratic regulator, as python-control's ``dlqr(A, B, Q, R)``.

    For x(k+1) = A x(k) + B u(k), the u(k) = −K x(k) minimising Σ (xᵀQx + uᵀRu). Returns
    ``(K, S, E)``: K = (R + BᵀSB)⁻¹BᵀSA, S the stabilising solution of
    S = AᵀSA − AᵀSB(R + BᵀSB)⁻¹BᵀSA + Q, E = eig(A − BK) (|E| < 1). Arguments, sizes and errors
    as :func:`lqr` (with the unit circle in place of the imaginary axis).
    """

def lqe(
    a: npt.ArrayLike,
    g: npt.ArrayLike,
    c: npt.ArrayLike,
    qn: npt.ArrayLike,
    rn: npt.ArrayLike,
    /,
) -> tuple[_FloatArray, _FloatArray, _ComplexArray]:
    """Steady-state Kalman–Bucy estimator, as python-control's ``lqe(A, G, C, QN, RN)``.

    For x' = A x + B u + G w, y = C x + v with uncorrelated white noises of intensities
    E(w wᵀ) = QN δ and E(v vᵀ) = RN δ. Returns ``(L, P, E)``: L = PCᵀRN⁻¹ (n×p), P the
    stabilising solution of AP + PAᵀ − PCᵀRN⁻¹CP + G QN Gᵀ = 0 (n×n), E = eig(A − LC). This is
    the dual regulator: ``lqe(A, G, C, QN, RN)`` gives L = Kᵀ, P = S of
    ``lqr(Aᵀ, Cᵀ, G QN Gᵀ, RN)``.

    ``a`` n×n, ``g`` n×w, ``c`` p×n, ``qn`` w×w symmetric ⪰ 0, ``rn`` p×p symmetric ≻ 0, with
    n = 1..=14, w = 1..=14, p = 1..=4. Errors as :func:`lqr`; ``.matrix`` names ``"qn"``,
    ``"rn"``, and reason ``"not_stabilisable"`` means (C, A) is not detectable.
    """

def care(a: npt.ArrayLike, b: npt.ArrayLike, q: npt.ArrayLike, r: npt.ArrayLike, /) -> RiccatiSolution:
    """Stabilising solution of the continuous-time algebraic Riccati equation
    AᵀS + SA − SBR⁻¹BᵀS + Q = 0 (A − BR⁻¹BᵀS Hurwitz), with its diagnostics.

    The same S as ``scipy.linalg.solve_continuous_are(a, b, q, r)``; arguments, sizes and errors
    as :func:`lqr`.
    """

def dare(a: npt.ArrayLike, b: npt.ArrayLike, q: npt.ArrayLike, r: npt.ArrayLike, /) -> RiccatiSolution:
    """Stabilising solution of the discrete-time algebraic Riccati equation
    S = AᵀSA − AᵀSB(R + BᵀSB)⁻¹BᵀSA + Q (spectral radius of the closed loop below 1), with its
    diagnostics.

    The same S as ``scipy.linalg.solve_discrete_are(a, b, q, r)``; arguments, sizes and errors
    as :func:`dlqr`.
    """

# Linear analysis (susp_core::linear): the same models as `susp linearize` and `susp frf`.

class LinearError(SuspError):
    """No linear model or frequency response.

    ``reason`` says why:

    * ``"not_linear"``: the scenario's law is not a static linear feedback (the closed loop is
      linearised for passive, skyhook, lqr, hinf and open-loop; ``open_loop=True`` gives the
      plant), or it closes the ``quarter-car`` behind a non-ideal actuator (``actuator_tau``,
      ``actuator_force_max``: only its plant is linearised, with the lag state ``f_1``);
    * ``"unknown_input"`` / ``"unknown_output"``: a name the model does not have (the message
      lists the allowed ones);
    * ``"frequency"``: a frequency that is not finite and positive;
    * ``"pole"``: a pole of the model on the imaginary axis at a requested frequency;
    * ``"law"``: the law failed at rest; ``"design"``: a stored design of the wrong size;
    * ``"sweep"``: a sine sweep that cannot run as asked (a multi-corner model, an amplitude
      that is not positive, fewer than 10 steps per period); ``"sweep_run"``: one of its runs
      failed (the message names the frequency).
    """

    reason: str

@final
class LinearModel:
    """A scenario linearised at rest on a flat road: x' = A x + B u, y = C x + D u.

    x is the deviation of the plant state from rest; u is every wheel's road height (m) and
    velocity (m/s), then the actuator command (added to the law's); y the plant's logged
    signals and the dynamic tyre force (N). Central differences of the plant's own equations:
    exact to rounding for the linear models.
    """

    @property
    def a(self) -> _FloatArray:
        """State matrix A, n×n."""
    @property
    def b(self) -> _FloatArray:
        """Input matrix B, n×m (columns in ``inputs`` order)."""
    @property
    def c(self) -> _FloatArray:
        """Output matrix C, p×n (rows in ``outputs`` order)."""
    @property
    def d(self) -> _FloatArray:
        """Feedthrough D, p×m."""
    @property
    def x0(self) -> _FloatArray:
        """The rest state (zero for heights from equilibrium), in the states' units."""
    @property
    def states(self) -> builtins.list[str]:
        """State names (``z_s``, ``z_s_dot``, …)."""
    @property
    def inputs(self) -> builtins.list[str]:
        """Input names: ``road_height``, ``road_velocity`` (``_i`` per wheel of a multi-corner
        model), then the actuator command (``force``, ``force_i``, ``valve_command``)."""
    @property
    def outputs(self) -> builtins.list[str]:
        """Output names (``sprung_accel``, ``susp_travel``, …, ``tyre_force``)."""
    @property
    def units(self) -> dict[str, builtins.list[str]]:
        """SI units: ``{"states": [...], "inputs": [...], "outputs": [...]}``."""
    @property
    def model(self) -> str:
        """The vehicle model (``"quarter-car"``, ``"full-car"``, …)."""
    @property
    def law(self) -> str | None:
        """The law closing the loop, or None for the plant alone."""
    def to_control(self) -> Any:
        """The model as a python-control ``StateSpace`` (``control.ss``) with the state, input
        and output names. Raises ImportError when python-control is not installed."""

def linearize(scenario: _Scenario, *, open_loop: bool = False) -> LinearModel:
    """Linearises a scenario (the inputs of :func:`run`) at rest on a flat road.

    The closed loop when the law is linear: passive, skyhook and lqr (the law's gains read off
    its own update, its sampling neglected: the continuous loop), hinf (the controller's states
    appended to the plant's, named ``hinf_1`` …), or open-loop (the plant with its command as an
    input). ``open_loop=True`` gives the ``[vehicle]`` plant alone for any law.

    Raises ``LinearError`` (``reason`` ``"not_linear"`` for another law), and
    ``ScenarioError``, ``OSError``, ``TypeError`` as :func:`run` does.
    """

@final
class FrequencyResponse:
    """The frequency response returned by :func:`frequency_response`."""

    @property
    def freqs(self) -> _FloatArray:
        """Frequencies, Hz."""
    @property
    def input(self) -> str:
        """The input's name."""
    @property
    def input_unit(self) -> str:
        """The input's unit (m for ``road_height``, m/s for ``road_velocity``)."""
    @property
    def outputs(self) -> builtins.list[str]:
        """Output names: the rows of the arrays."""
    @property
    def units(self) -> builtins.list[str]:
        """Output units."""
    @property
    def response(self) -> _ComplexArray:
        """Complex gain G(j2πf), outputs × freqs, output unit per input unit."""
    @property
    def gain(self) -> _FloatArray:
        """|G|, outputs × freqs."""
    @property
    def phase_deg(self) -> _FloatArray:
        """arg G in degrees, in (−180, 180] (``np.unwrap`` it for a Bode plot)."""
    @property
    def wk_weighted_gain(self) -> dict[str, _FloatArray]:
        """Output name -> |W_k(j2πf)| |G| (ISO 2631-1 comfort weighting), for the acceleration
        outputs (m/s²) only."""

def frequency_response(
    scenario: _Scenario | LinearModel,
    freqs: npt.ArrayLike,
    *,
    input: str = "road_height",
    outputs: builtins.list[str] | None = None,
    open_loop: bool = False,
    method: str = "analytic",
    amplitude: float = 0.01,
    settle: float | None = None,
    jobs: int = 0,
) -> FrequencyResponse:
    """G(jω) = C (jωI − A)⁻¹ B + D of a scenario's linear model (or of a :class:`LinearModel`)
    at ``freqs`` Hz, as ``susp frf``.

    ``input``: ``"road_height"`` (per m of a road profile, whose velocity is jω times its
    height; every wheel in phase), ``"road_velocity"`` (per m/s of it), ``"road_height_i"`` /
    ``"road_velocity_i"`` (wheel i of a multi-corner model alone), or an actuator command input
    (``"force"``). ``outputs``: names (default all). ``open_loop`` as :func:`linearize`.

    ``method="sine-sweep"`` estimates the response of any quarter-car scenario (any law:
    hydraulic, semi-active, MPC) by simulation instead: one run per frequency on the sine road
    of ``amplitude`` m, the first harmonic of each output fitted by least squares over whole
    periods after ``settle`` s (default max(5 s, 5 periods)), ``jobs`` threads (0: one per
    core; the result does not depend on it). Its inputs are ``road_height`` and
    ``road_velocity``, its outputs the logged ``/plant`` fields (default ``sprung_accel``,
    ``susp_travel``, ``tyre_deflection``, ``actuator_force``). A law sampled at the step lags
    the continuous linearisation by about half a step (sky-hook: 0.55 % in body acceleration at
    dt = 1 ms).

    Raises ``LinearError`` (``"unknown_input"``, ``"unknown_output"``, ``"frequency"``,
    ``"pole"``, ``"not_linear"``, ``"sweep"``: cannot be run as asked, ``"sweep_run"``: a run
    failed), ``ValueError`` (unknown ``method``), ``TypeError`` (a LinearModel or ``open_loop``
    for a sine sweep), and for a scenario the errors of :func:`linearize`.
    """

class HinfError(SuspError):
    """No H∞ controller from :func:`hinfsyn`.

    ``reason``: ``"shape"`` (the matrices do not fit, ``nmeas``/``ncon`` out of range, more than
    20 states), ``"assumption"`` (a DGKF assumption does not hold: ``assumption`` names it —
    ``"D11 = 0"``, ``"D22 = 0"``, ``"D12 full column rank"``, ``"D21 full row rank"``, or the
    stabilisability/detectability and imaginary-axis-zero conditions), ``"infeasible"`` (no γ
    up to 1e12 times the plant's scale).
    """

    reason: str
    assumption: str | None

_StateSpace = tuple[_FloatArray, _FloatArray, _FloatArray, _FloatArray]

def hinfsyn(p: Any, nmeas: int, ncon: int, /) -> tuple[_StateSpace, float, _StateSpace]:
    """H∞ output-feedback synthesis without MATLAB or Slycot, as python-control's
    ``hinfsyn(P, nmeas, ncon)``: γ-iteration on the two Riccati equations of Glover–Doyle /
    DGKF, solved by the engine's CARE solver (Hamiltonian sign function).

    ``p`` is a python-control ``StateSpace`` (anything with ``A``, ``B``, ``C``, ``D``), a
    :class:`LinearModel` or a sequence ``(A, B, C, D)``: x' = A x + B [w; u],
    [z; y] = C x + D [w; u], the last ``ncon`` inputs the controls u and the last ``nmeas``
    outputs the measurements y (n = 1..=20 states). Needs D11 = 0, D22 = 0, D12 of full column
    rank, D21 of full row rank, (A, B2) stabilisable, (C2, A) detectable and no invariant zeros
    of (A, B2, C1, D12) or (A, B1, C2, D21) on the imaginary axis.

    Returns ``(K, gamma, CL)``: the central controller u = K y and the closed loop w → z, each
    as ``(A, B, C, D)`` arrays, with ‖CL‖∞ < gamma and gamma within 1e-4 of the optimum.
    Raises ``HinfError``, ``TypeError`` (``p`` of another type).
    """

# Parameter studies: the Rust side of susp.sweep (python/susp/_sweep.py); private.
def _sweep_plan(scenario: _Scenario, variant: str | None = None) -> tuple[str, str | None, int, str]: ...
def _sweep_run(
    text: str, file: str | None, jobs: int = 0, progress: Callable[[float], object] | None = None
) -> dict[str, Any]: ...
def _sweep_chunk(
    text: str,
    file: str | None,
    start: int,
    stop: int,
    jobs: int = 1,
    controller: Callable[[float, dict[str, float]], Any] | None = None,
) -> builtins.list[tuple[Any, ...]]: ...
def _sweep_collect(
    text: str,
    file: str | None,
    results: builtins.list[tuple[Any, ...]],
    controller: Callable[[float, dict[str, float]], Any] | None = None,
) -> dict[str, Any]: ...
