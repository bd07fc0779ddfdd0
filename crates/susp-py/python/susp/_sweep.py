"""Parameter studies (``[perturbation]``) from Python: :func:`sweep` and :class:`SweepResult`.

Without an executor the study runs on the Rust thread pool. With any
:class:`concurrent.futures.Executor` the sample indices are cut into chunks of ``chunk`` samples;
each chunk is submitted as ``_run_chunk(text, file, start, stop)`` — the scenario's TOML text and
an index range, both picklable, and so are the results (tuples of floats, dicts and strings) —
so ``dask.distributed.Client(...).get_executor()`` or a ``ProcessPoolExecutor`` spreads a study
over processes or machines. Every sample is a deterministic function of (scenario, index) and
the statistics are folded in index order by the same Rust code either way, so the result is
identical whichever executor ran it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import Executor
from typing import Any

import numpy as np

from . import _susp
from ._progress import Progress, reporter

#: Samples per submitted task when ``chunk`` is not given: aims at a few tasks per worker.
_DEFAULT_TASKS = 64


def _run_chunk(text: str, file: str | None, start: int, stop: int) -> list[tuple[Any, ...]]:
    """Samples ``start..stop`` of the study in ``text`` (runs on an executor's worker)."""
    return _susp._sweep_chunk(text, file, start, stop)


class SweepResult:
    """The outcome of :func:`sweep`.

    Per-sample arrays, one entry per sample in index order: ``index``, ``parameters[name]`` (the
    parameter values, in the parameter's SI unit; for a choice key such as ``road.class`` an
    object array of its options, str), ``metrics[name]`` (NaN where the sample
    failed), ``status`` (``"ok"`` or ``"failed"``), ``ok`` (bool), ``errors`` (the error text or
    None), ``road_seeds`` (None unless the study varies the road seed).

    Statistics over the successful samples, as ``susp run`` prints them:
    ``statistics[metric]`` is a dict with ``nominal``, ``mean``, ``std`` (n − 1), ``min``,
    ``max``, ``p5``, ``p50``, ``p95``, ``count`` and ``unit``; ``nominal[metric]`` the
    unperturbed run; ``worst`` the sample with the largest ``worst_metric`` (a dict with
    ``index``, ``parameters``, ``metrics``). ``report`` is the raw report (the same document as
    ``susp run --json``).
    """

    def __init__(self, report: dict[str, Any]) -> None:
        self.report = report
        self.name: str = report["name"]
        self.sampling: str = report["sampling"]
        self.total: int = report["total"]
        self.completed: int = report["completed"]
        self.failed: int = report["failed"]
        self.cancelled: bool = report["cancelled"]
        self.worst_metric: str = report["worst_metric"]
        self.statistics: dict[str, dict[str, Any]] = report["statistics"]
        self.nominal: dict[str, float] = {
            k: _num(v.get("nominal")) for k, v in self.statistics.items()
        }
        self.worst: dict[str, Any] | None = report.get("worst")
        self.parameter_names: list[str] = [p["name"] for p in report["parameters"]]
        self.metric_names: list[str] = list(self.statistics)
        samples = report.get("samples", [])
        self.index = np.array([s["index"] for s in samples], dtype=np.int64)
        # A choice key's values are its options (str, an object array); a number's float64.
        choices = {p["name"] for p in report["parameters"] if "values" in p}
        self.parameters: dict[str, np.ndarray] = {
            n: (
                np.array([s["parameters"].get(n) for s in samples], dtype=object)
                if n in choices
                else np.array([_num(s["parameters"].get(n)) for s in samples], dtype=np.float64)
            )
            for n in self.parameter_names
        }
        self.metrics: dict[str, np.ndarray] = {
            n: np.array(
                [_num(s["metrics"].get(n)) if "metrics" in s else math.nan for s in samples],
                dtype=np.float64,
            )
            for n in self.metric_names
        }
        self.status = np.array([s["status"] for s in samples], dtype=object)
        self.ok = self.status == "ok"
        self.errors: list[str | None] = [s.get("error") for s in samples]
        seeds = [s.get("road_seed") for s in samples]
        self.road_seeds = (
            np.array(seeds, dtype=np.uint64) if samples and seeds[0] is not None else None
        )

    def __len__(self) -> int:
        return len(self.index)

    def __repr__(self) -> str:
        return (
            f"SweepResult({self.name!r}, {self.sampling}, {self.completed}/{self.total} samples, "
            f"{self.failed} failed)"
        )


def _num(v: Any) -> float:
    return math.nan if v is None else float(v)


def sweep(
    scenario: Any,
    *,
    executor: Executor | None = None,
    chunk: int | None = None,
    jobs: int = 0,
    variant: str | None = None,
    progress: Progress = None,
    controller: Callable[[float, dict[str, float]], Any] | None = None,
) -> SweepResult:
    """Runs the parameter study of a scenario with a ``[perturbation]`` table.

    ``scenario`` is a path, TOML text or a dict, as for :func:`susp.run`, and ``variant`` the
    ``[[variant]]`` whose study to run (required for a file with variants). Without ``executor``
    the samples run on ``jobs`` Rust threads (0: one per core; Ctrl-C raises KeyboardInterrupt).
    With an executor, chunks of ``chunk`` consecutive sample indices (default: the study in
    about 64 tasks) are submitted to it. Either way the result is identical.

    ``progress=True`` draws a tqdm bar of the samples done (ImportError when tqdm is not
    installed); a callable is called with the fraction of samples done (0 to 1) at most every
    50 ms, and with 1.0 at the end; an exception it raises stops the study and propagates.

    ``controller``: a Python law in place of the scenario's kind, as for :func:`susp.run`
    (``reset()`` of the class form before every sample and the nominal run); the samples then
    run one after another on this thread (no ``executor``, ``jobs`` unused), and an exception
    inside it stops the study and propagates (``progress`` is not reported then).
    """
    text, file, total, name = _susp._sweep_plan(scenario, variant)
    if chunk is not None and chunk < 1:
        raise ValueError(f"chunk must be at least 1, got {chunk}")
    if controller is not None:
        if executor is not None:
            raise ValueError("a Python controller runs the samples serially: give no executor")
        serial = _susp._sweep_chunk(text, file, 0, total, controller=controller)
        return SweepResult(_susp._sweep_collect(text, file, serial, controller=controller))
    report = reporter(progress, name, total)
    try:
        if executor is None:
            result = SweepResult(_susp._sweep_run(text, file, jobs, report))
        else:
            result = _on_executor(executor, text, file, total, chunk, report)
        if report is not None:
            report(1.0)
        return result
    finally:
        if report is not None:
            report.close()


def _on_executor(
    executor: Executor,
    text: str,
    file: str | None,
    total: int,
    chunk: int | None,
    report: Callable[[float], None] | None,
) -> SweepResult:
    """The study as chunks of ``chunk`` samples submitted to ``executor``, folded in order."""
    if chunk is None:
        chunk = max(1, math.ceil(total / _DEFAULT_TASKS))
    futures = [
        executor.submit(_run_chunk, text, file, a, min(a + chunk, total))
        for a in range(0, total, chunk)
    ]
    results: list[tuple[Any, ...]] = []
    for f in futures:
        results.extend(f.result())
        if report is not None:
            report(len(results) / max(total, 1))
    return SweepResult(_susp._sweep_collect(text, file, results))
