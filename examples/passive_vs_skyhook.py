"""Passive versus sky-hook on the Alleyne & Hedrick quarter car over a 1-inch, 1 Hz sine road.

Runs the two shipped scenarios with ``susp.run`` and saves a figure of the body (sprung-mass)
acceleration and the suspension travel against time for both controllers, with the RMS body
acceleration of each in the legend.

    pip install "./crates/susp-py[plot]"
    python examples/passive_vs_skyhook.py [OUT.png]      # default: passive_vs_skyhook.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display needed

import matplotlib.pyplot as plt

import susp

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios" / "alleyne-hedrick"
RUNS: list[tuple[str, str, str]] = [
    ("passive", "passive-sine-1hz.toml", "tab:gray"),
    ("sky-hook", "skyhook-sine-1hz.toml", "tab:blue"),
]


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument(
        "out",
        nargs="?",
        type=Path,
        default=Path("passive_vs_skyhook.png"),
        help="PNG file to write (default: %(default)s)",
    )
    args = parser.parse_args(argv)
    out: Path = args.out

    fig, (ax_acc, ax_travel) = plt.subplots(2, 1, sharex=True, figsize=(9.0, 6.5))
    for label, file, color in RUNS:
        result = susp.run(SCENARIOS / file)
        s = result.signals
        t = s["t"]  # s
        acc_rms = result.metrics["sprung_accel_rms"]  # m/s^2, over the [metrics] window
        ax_acc.plot(
            t, s["sprung_accel"], color=color, lw=1.2, label=f"{label} (RMS {acc_rms:.2f} m/s²)"
        )
        ax_travel.plot(t, 1e3 * s["susp_travel"], color=color, lw=1.2, label=label)  # m -> mm

    ax_acc.set_ylabel("body acceleration z̈ₛ (m/s²)")
    ax_acc.set_title("Quarter car (Alleyne & Hedrick) on a 2.54 cm, 1 Hz sine road")
    ax_acc.legend(loc="upper center", ncol=2)
    ax_travel.set_ylabel("suspension travel zₛ − zᵤ (mm)")
    ax_travel.set_xlabel("time (s)")
    ax_travel.legend(loc="upper center", ncol=2)
    for ax in (ax_acc, ax_travel):
        ax.grid(True, alpha=0.3)
        ax.margins(x=0.01, y=0.22)  # headroom for the legend
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    main()
