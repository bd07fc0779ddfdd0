#!/usr/bin/env python3
"""Figure of docs/mpc.md: body acceleration and suspension travel against time on the large
bump for passive, sky-hook, LQR, MPC and MPC with preview, with the travel limit drawn:
docs/mpc-bump.png.

Runs the release CLI (`cargo build --release -p susp-cli` first, or --susp / $SUSP_BIN) on
scenarios/mpc/bump-{passive,skyhook,lqr,mpc,mpc-preview}.toml and reads the `/plant` topic of the
MCAP logs (package `mcap`; messages are JSON). The travel limit is the scenarios' own
`[limits] travel`. Needs `pip install mcap matplotlib`.

Usage: scripts/reports/plot_mpc.py [--susp PATH] [--out PNG]
"""

import argparse
import json
import os
import pathlib
import subprocess
import tempfile
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mcap.reader import make_reader  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios" / "mpc"
CTRLS = [
    ("passive", "passive", "0.6", "-"),
    ("skyhook", "sky-hook", "tab:green", "-"),
    ("lqr", "LQR (clamped)", "tab:orange", "-"),
    ("mpc", "MPC", "tab:blue", "--"),
    ("mpc-preview", "MPC + preview", "tab:red", "-"),
]
WINDOW = (0.3, 1.5)  # s: the bump starts at 0.5 s and has decayed by 1.5 s


def plant_log(susp, scenario, out_dir):
    """Time (s), body acceleration (m/s²) and travel (m) of one run."""
    log = pathlib.Path(out_dir) / (scenario.stem + ".mcap")
    subprocess.run([susp, "run", str(scenario), "-o", str(log)], check=True, capture_output=True)
    t, accel, travel = [], [], []
    with open(log, "rb") as f:
        for _, _, message in make_reader(f).iter_messages(topics=["/plant"]):
            row = json.loads(message.data)
            t.append(message.log_time * 1e-9)
            accel.append(row["sprung_accel"])
            travel.append(row["susp_travel"])
    return t, accel, travel


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default = os.environ.get("SUSP_BIN", str(ROOT / "target" / "release" / "susp"))
    ap.add_argument("--susp", default=default)
    ap.add_argument("--out", default=str(ROOT / "docs" / "mpc-bump.png"))
    a = ap.parse_args()
    fig, (ax_a, ax_t) = plt.subplots(2, 1, figsize=(8.0, 6.0), sharex=True)
    limits = set()
    with tempfile.TemporaryDirectory() as tmp:
        for stem, label, colour, style in CTRLS:
            scenario = SCENARIOS / f"bump-{stem}.toml"
            limits.add(tomllib.loads(scenario.read_text())["limits"]["travel"])
            t, accel, travel = plant_log(a.susp, scenario, tmp)
            keep = [i for i, ti in enumerate(t) if WINDOW[0] <= ti <= WINDOW[1]]
            ts = [t[i] for i in keep]
            ax_a.plot(ts, [accel[i] for i in keep], style, color=colour, lw=1.1, label=label)
            ax_t.plot(ts, [100 * travel[i] for i in keep], style, color=colour, lw=1.1, label=label)
    (limit,) = limits  # the comparison shares one limit
    for sign in (1, -1):
        ax_t.axhline(sign * 100 * limit, color="k", ls=":", lw=1.0)
    ax_t.text(WINDOW[0] + 0.01, 100 * limit + 0.3, f"travel limit ±{100 * limit:g} cm", fontsize=8)
    ax_a.set_ylabel("body acceleration z̈_s (m/s²)")
    ax_t.set_ylabel("suspension travel z_s − z_u (cm)")
    ax_t.set_xlabel("t (s)")
    for ax in (ax_a, ax_t):
        ax.grid(alpha=0.3)
    ax_a.legend(fontsize=8, ncol=5, loc="upper center", bbox_to_anchor=(0.5, 1.18))
    fig.suptitle("10 cm, 2 m bump at 10 m/s (scenarios/mpc/bump-*.toml): linear quarter car, "
                 "controllers at 200 Hz", fontsize=9, y=0.995)
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
