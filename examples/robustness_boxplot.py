"""Robustness of the Hashemipour et al. (2014) controllers to plant-parameter change: a box plot
of the body-acceleration RMS per controller over the shipped corners studies (m_s ±30 %,
k_t ±40 %, 2^2 corners plus the nominal plant; the controllers keep their nominal model).

Runs each study with ``susp.sweep`` (on the Rust thread pool; pass ``--dask`` to spread the
samples over a local Dask cluster instead), draws every sample as a dot, marks the nominal plant
on each box and writes under each box how many samples reached the supply pressure and the
spool stroke (the studies give the spool a ±3 mm stroke; no sample stops there).

    pip install "./crates/susp-py[plot]"
    python examples/robustness_boxplot.py [OUT.png] [--monte-carlo] [--dask]

``--monte-carlo`` adds the 1 000-sample Monte Carlo study of the sliding controller on the ISO
8608 road as a fourth box (about a minute on two cores).
"""

from __future__ import annotations

import argparse
from concurrent.futures import Executor
from contextlib import ExitStack
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display needed

import matplotlib.pyplot as plt

import susp

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios" / "hashemipour-2014"
STUDIES: list[tuple[str, str]] = [
    ("PID", "pid-bump-corners.toml"),
    ("Lyapunov", "lyapunov-bump-corners.toml"),
    ("sliding mode", "sliding-bump-corners.toml"),
]
MONTE_CARLO = ("sliding mode,\nMonte Carlo (ISO C)", "sliding-random-montecarlo.toml")
METRIC = "sprung_accel_rms"


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("out", nargs="?", type=Path, default=Path("robustness_boxplot.png"))
    parser.add_argument("--monte-carlo", action="store_true", help="add the 1 000-sample study")
    parser.add_argument("--dask", action="store_true", help="run on a dask LocalCluster")
    args = parser.parse_args(argv)
    studies = STUDIES + ([MONTE_CARLO] if args.monte_carlo else [])
    with ExitStack() as stack:
        executor: Executor | None = None
        if args.dask:
            from distributed import Client, LocalCluster

            # distributed ships no type information.
            cluster = stack.enter_context(LocalCluster(dashboard_address=None))  # type: ignore[no-untyped-call]
            executor = stack.enter_context(Client(cluster)).get_executor()  # type: ignore[no-untyped-call]
        results = [(label, susp.sweep(SCENARIOS / f, executor=executor)) for label, f in studies]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    data = [r.metrics[METRIC][r.ok] for _, r in results]
    ax.boxplot(data, whis=(0, 100))
    ax.set_xticks(range(1, len(results) + 1), [label for label, _ in results])
    for i, (_, r) in enumerate(results, start=1):
        ax.plot(i, r.nominal[METRIC], "D", color="tab:red", label="nominal plant" if i == 1 else None)
        ax.plot([i] * int(r.ok.sum()), r.metrics[METRIC][r.ok], ".", color="tab:blue", alpha=0.4)
        if r.failed:
            ax.annotate(f"{r.failed} failed", (i, ax.get_ylim()[1]), ha="center", va="top")
        at = r.report.get("samples_at_limit", {})
        ax.annotate(
            f"{at.get('supply_pressure_time', 0)} at P_s\n{at.get('spool_saturation_time', 0)} at stroke",
            (i, 0.0),
            xycoords=("data", "axes fraction"),
            xytext=(0, 4),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=8,
        )
    ax.set_ylabel("body acceleration RMS (m/s²)")
    ax.set_title("Hashemipour 2014: plant m_s ±30 %, k_t ±40 % (whiskers: min–max)")
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    for label, r in results:
        s = r.statistics[METRIC]
        print(
            f"{label.replace(chr(10), ' ')}: nominal {s['nominal']:.4f}, "
            f"min {s['min']:.4f}, max {s['max']:.4f} m/s² over {s['count']} samples; "
            f"at a limit: {r.report.get('samples_at_limit', {})}"
        )
    out: Path = args.out
    return out


if __name__ == "__main__":
    main()
